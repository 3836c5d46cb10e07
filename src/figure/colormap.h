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

#endif
