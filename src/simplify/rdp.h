/* Ramer-Douglas-Peucker polyline simplification, in pixel space.
 *
 * Curves are simplified after they are mapped to pixels, so the tolerance
 * is what a reader can see: a dropped point is never further than
 * `tolerance` pixels from the drawn polyline. The implementation is
 * iterative with an explicit stack, so a curve of millions of points cannot
 * overflow the call stack.
 */
#ifndef AP_RDP_H
#define AP_RDP_H

#include <stddef.h>

#include "figure/dlist.h"
#include "figure/layout.h"

/* Simplify pts[0..n) in place, keeping the first and last points and the
 * order. Returns the number kept; *max_dev (may be NULL) receives the
 * largest distance, px, from a dropped point to the segment that replaced
 * it (0 when nothing is dropped). */
size_t rdp_simplify(struct dlist_point *pts, size_t n, double tolerance, double *max_dev);

/* Distance from p to the segment [a, b], px. */
double rdp_segment_distance(struct dlist_point p, struct dlist_point a, struct dlist_point b);

/* Simplify every data polyline of dl (items with a series) and record the
 * counts and deviations in rep->series (rep may be NULL: an animation
 * frame's trails are simplified without being reported). */
void rdp_dlist(struct dlist *dl, double tolerance, struct layout_report *rep);

/* Simplify an animation's trails once, at the still layer's tolerance:
 * each trail's kept indices (layout_trails). */
void rdp_trails(struct layout_trails *tr, double tolerance);

#endif
