/* A view of a sphere from outside: an orthographic camera looking at its
 * centre, and what of a 3D polyline it shows.
 *
 * View coordinates: (u, v) across the screen (right, up), in units of
 * `half` metres, so the panel showing the view spans -1..1 on both axes,
 * and depth towards the viewer. Under an orthographic camera the sphere's
 * silhouette is the circle u^2 + v^2 = (R / half)^2, exactly. */
#ifndef AP_GLOBE_H
#define AP_GLOBE_H

#include <stddef.h>

#include "core/vec3.h"

struct globe_view {
    struct vec3 toward;    /* unit: from the centre towards the viewer */
    struct vec3 right, up; /* unit screen axes; up is north where it can be */
    double R;              /* the sphere's radius (m) */
    double half;           /* half the view's width (m) */
};

/* The view from above latitude lat, longitude lon (rad), half m across. */
void globe_view_at(struct globe_view *v, double R, double lat, double lon, double half);

/* The point on a sphere of radius r at lat, lon (rad), planet-fixed. */
struct vec3 globe_point(double r, double lat, double lon);

/* p in view coordinates: u, v (units of half) and depth (m). */
void globe_project(const struct globe_view *v, struct vec3 p, double *u, double *w,
                   double *depth);

/* Whether p is seen: not behind the sphere (points on it count when on the
 * near hemisphere). */
int globe_visible(const struct globe_view *v, struct vec3 p);

/* The runs of pts[0..n) the view shows, projected: fn(ctx, u, v, i0, m)
 * for each run of m >= 2 points starting at pts[i0]. */
typedef void (*globe_run_fn)(void *ctx, const double *u, const double *v, size_t i0,
                             size_t m);
void globe_runs(const struct globe_view *v, const struct vec3 *pts, size_t n, globe_run_fn fn,
                void *ctx);

#endif
