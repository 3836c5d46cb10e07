/* Axis ticks: Talbot, Lin and Hanrahan's extended Wilkinson algorithm.
 *
 * "An Extension of Wilkinson's Algorithm for Positioning Tick Labels on
 * Axes" (InfoVis 2010) scores every candidate labelling for simplicity
 * (nice steps and including zero), coverage of the data, density against a
 * target count, and picks the best. Only labellings that cover the data are
 * accepted here, so the outer ticks can be the axis limits (the layout
 * ends an axis past the data instead, ticks within, where the outer tick
 * would leave much of it empty: layout/axes.c), and steps do not skip.
 * The nice steps are those people write, 1, 2, 2.5 and 5 x 10^n (the
 * paper's 3 and 4 give 0, 3, 6, 9 m); a degree axis also takes 15, 30, 45
 * and 90.
 */
#ifndef AP_TICKS_H
#define AP_TICKS_H

#include <stddef.h>

/* n ticks at lo, lo + step, ..., hi. A label shows (v - offset) / 10^exp10
 * with `decimals` digits after the point; offset and exp10 go on the axis
 * label (ticks_axis_label), as matplotlib's ScalarFormatter does. */
struct ticks {
    double lo, hi, step;
    int n;
    int decimals; /* digits after the point that every label needs */
    double offset;
    int exp10;
};

/* Choose ticks covering [dmin, dmax] with about m of them (m >= 2). */
void ticks_extended(double dmin, double dmax, int m, struct ticks *t);

/* Ticks every `step` from the last multiple at or below dmin to the first
 * at or above dmax. */
void ticks_step(double dmin, double dmax, double step, struct ticks *t);

/* Ticks inside the fixed axis range [lo, hi] (a user's xlim): nice values,
 * about m of them; lo and hi need not be ticks. */
void ticks_within(double lo, double hi, int m, struct ticks *t);

/* Ticks that start at lo and end at hi exactly (a range such as 0..90
 * degrees), at least three, with a step that divides it (1, 2, 2.5 or 5
 * times a power of ten; on a degree axis also 15, 30, 45 or 90) and about m
 * ticks. Returns 0, or -1 when no step divides. */
int ticks_exact(double lo, double hi, int m, int degrees, struct ticks *t);

/* The axis label with the ticks' offset and power of ten written into it:
 * "Height y (m)" becomes "Height y (×10³ m)" or "Height y − 10 000 (m)". */
void ticks_axis_label(const struct ticks *t, const char *label, char *buf, size_t n);

/* Value of tick i. */
double ticks_value(const struct ticks *t, int i);

/* Label of tick i ("2.5", "−10" with a true minus sign, UTF-8). */
void ticks_label(const struct ticks *t, int i, char *buf, size_t n);

#endif
