/* Axis ticks: Talbot, Lin and Hanrahan's extended Wilkinson algorithm.
 *
 * "An Extension of Wilkinson's Algorithm for Positioning Tick Labels on
 * Axes" (InfoVis 2010) scores every candidate labelling for simplicity
 * (nice steps 1, 5, 2, 2.5, 4, 3 and including zero), coverage of the data,
 * density against a target count, and picks the best. Only labellings that
 * cover the data are accepted here, so the axis limits are the outer ticks,
 * and steps do not skip (step = q x 10^z, q in {1, 2, 2.5, 3, 4, 5}).
 */
#ifndef AP_TICKS_H
#define AP_TICKS_H

#include <stddef.h>

/* n ticks at lo, lo + step, ..., hi. */
struct ticks {
    double lo, hi, step;
    int n;
    int decimals; /* digits after the point that every label needs */
};

/* Choose ticks covering [dmin, dmax] with about m of them (m >= 2). */
void ticks_extended(double dmin, double dmax, int m, struct ticks *t);

/* Value of tick i. */
double ticks_value(const struct ticks *t, int i);

/* Label of tick i ("2.5", "−10" with a true minus sign, UTF-8). */
void ticks_label(const struct ticks *t, int i, char *buf, size_t n);

#endif
