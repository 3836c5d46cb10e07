/* Checking where curves and markers landed in a rendered figure.
 *
 * A curve is given as dense samples in data space; it is mapped to pixels
 * with the panel mapping from summary.json. For each pixel column the
 * curve's colour is located; its coverage-weighted centre must lie within
 * 1 px of the expected curve, and no strongly covered pixel may stray
 * further than `stray_limit`. Columns where another curve, a marker or the
 * legend could take the pixels are skipped. */
#ifndef AP_TEST_PLACEMENT_H
#define AP_TEST_PLACEMENT_H

#include <stddef.h>

#include "image.h"

struct curve_px {
    double *x, *y;
    size_t n;
    /* A uniform grid over the segments, for fast nearby-distance queries. */
    double gx0, gy0;
    int gw, gh;
    size_t *cell_start, *cell_seg;
};

/* Map n data points into pixel space (allocates; free with curve_free). */
void curve_map(struct curve_px *c, const struct mapping *m, const double *x, const double *y,
               size_t n);
void curve_free(struct curve_px *c);

/* Distance from (x, y) to the polyline c, px, or a value >= CURVE_NEAR when
 * it is further than CURVE_NEAR. */
#define CURVE_NEAR 16.0
double curve_distance(const struct curve_px *c, double x, double y);

/* How a pixel's membership in the curve is measured, 0..1. */
enum colour_test {
    COLOUR_HUE,   /* a chromatic palette colour over a neutral background */
    COLOUR_BLACK, /* near-black ink */
};

struct placement_opts {
    enum colour_test test;
    int colour[3];
    double stray_limit;     /* px from the curve a pixel with coverage >= 0.5 may lie */
    int require_coverage;   /* 1: every checked column must show the curve */
    const struct curve_px *others; /* other curves: columns near them are skipped */
    size_t nothers;
    double (*marks)[2];     /* marker centres to keep clear of, px */
    size_t nmarks;
    double mark_radius;
    double x_from, x_to;    /* pixel columns to check */
    double min_alpha;       /* weaker pixels are ignored (default 0.05) */
    double centre_limit;    /* px; default 1. A dashed curve needs more: a column
                             * through a dash's end sees it lopsided. */
};

struct placement {
    int columns, gaps, centre_off, stray;
    double worst_centre, worst_stray;
};

struct placement check_curve(const struct image *im, const struct mapping *m,
                             const struct curve_px *c, const struct placement_opts *o);

/* Membership of pixel (x, y) per o's colour test. */
double pixel_alpha(const struct image *im, int x, int y, const struct placement_opts *o);

/* Coverage-weighted centre of pixels passing o's colour test (alpha >= 0.5)
 * within radius r of (cx, cy). Returns the weight found. */
double blob_centre(const struct image *im, const struct placement_opts *o, double cx, double cy,
                   double r, double *ox, double *oy);

#endif
