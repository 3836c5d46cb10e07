/* Occupancy: which parts of a panel already hold ink that must stay seen.
 *
 * Layout marks every curve (thickened by half its stroke plus antialiasing)
 * and every marker on a grid of small cells, then asks how many marked
 * cells a candidate legend or annotation box would cover. A summed-area
 * table answers each question in constant time, so the placement search can
 * try hundreds of boxes against curves of a million points. Marking is
 * conservative: a box that covers no marked cell covers no curve pixel.
 */
#ifndef AP_OCCUPANCY_H
#define AP_OCCUPANCY_H

#include <stddef.h>

#include "figure/dlist.h"

struct occupancy {
    double x0, y0, cell; /* image px of the grid's corner; cell size, px */
    int w, h;            /* cells */
    unsigned char *mark;
    unsigned *sat;       /* (w + 1) x (h + 1) prefix sums, after occupancy_finish */
};

/* A grid covering r with cells of about `cell` px. */
void occupancy_init(struct occupancy *o, struct dlist_rect r, double cell);

/* Mark every cell within radius px of the polyline pts[0..n). */
void occupancy_stroke(struct occupancy *o, const struct dlist_point *pts, size_t n, double radius);

/* Mark every cell within radius px of c. */
void occupancy_disc(struct occupancy *o, struct dlist_point c, double radius);

/* Build the summed-area table; no marking after this. */
void occupancy_finish(struct occupancy *o);

/* Marked cells that r touches (r clamped to the grid). */
unsigned occupancy_count(const struct occupancy *o, struct dlist_rect r);

/* The highest (top = 1: the top edge of its topmost cell) or lowest (the
 * bottom edge of its lowest cell) marked ink in the columns that [x0, x1)
 * touches, px, into *y; returns 0 when those columns hold none. After
 * occupancy_finish. */
int occupancy_extent(const struct occupancy *o, double x0, double x1, int top, double *y);

/* Release the grid. */
void occupancy_free(struct occupancy *o);

#endif
