/* Colours for the curves of a sweep: up to COLORMAP_CYCLE distinct ones
 * from the colour-blind-safe palette, and beyond that a perceptual
 * colormap (viridis: lightness rises evenly from dark violet to yellow, and
 * it stays ordered in greyscale and for the common colour-vision
 * deficiencies). */
#ifndef AP_COLORMAP_H
#define AP_COLORMAP_H

#include "figure/plot.h"

#define COLORMAP_CYCLE 8

/* Colour i of the cycle (Okabe-Ito, in an order that keeps neighbours
 * apart). */
struct rgba colormap_cycle(int i);

/* viridis at t in [0, 1] (clamped), interpolated from its published table. */
struct rgba colormap_viridis(double t);

/* The part of viridis that keeps 3:1 against white (WCAG 2.1, 1.4.11):
 * 0 to COLORMAP_SEQUENTIAL_END of it, from 15:1 (dark violet) to 3.3:1
 * (green), lightness rising all the way, so an ordered sweep reads in
 * order in greyscale too. t in [0, 1]. */
#define COLORMAP_SEQUENTIAL_END 0.56
struct rgba colormap_sequential(double t);

#endif
