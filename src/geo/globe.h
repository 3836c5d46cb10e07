/* A view of a sphere from outside: a pinhole camera at distance D from the
 * centre, looking at it, and what of a 3D polyline it shows.
 *
 * View coordinates: (u, v) across the screen (right, up), the tangents of
 * the angles off the view axis divided by `scale`, so the panel showing the
 * view spans -1..1 on both axes. The sphere's silhouette is the circle of
 * radius R / sqrt(D^2 - R^2) / scale about the centre, exactly. */
#ifndef AP_GLOBE_H
#define AP_GLOBE_H

#include <stddef.h>

#include "core/vec3.h"

struct globe_view {
    struct vec3 toward;    /* unit: from the centre towards the camera */
    struct vec3 right, up; /* unit screen axes; up is north where it can be */
    double R;              /* the sphere's radius (m) */
    double D;              /* the camera's distance from the centre (m), > R */
    double scale;          /* tan of half the field of view */
};

/* The view from above latitude lat, longitude lon (rad), at distance D,
 * with the field of view of GLOBE_SCALE. */
void globe_view_at(struct globe_view *v, double R, double lat, double lon, double D);

/* The same camera once the planet has turned by angle (rad, about +z) under
 * it: planet-fixed points then look as the fixed camera sees them. */
void globe_view_turn(struct globe_view *v, double angle);

#define GLOBE_SCALE 0.5 /* tan(26.6 degrees) */

/* The point on a sphere of radius r at lat, lon (rad), planet-fixed. */
struct vec3 globe_point(double r, double lat, double lon);

/* p in view coordinates (u, v); returns its distance in front of the
 * camera along the view axis (m; <= 0 behind it). */
double globe_project(const struct globe_view *v, struct vec3 p, double *u, double *w);

/* Whether the camera sees p: in front of it, and the sphere not in the way
 * (a point on the sphere is seen when it is the first the ray meets). */
int globe_visible(const struct globe_view *v, struct vec3 p);

/* The silhouette's radius in view coordinates. */
double globe_limb(const struct globe_view *v);

/* The 4x4 view-projection matrix, row-major, from planet-fixed metres to
 * clip coordinates: x/w = u, y/w = v (depth between 0.5 R and 2 D). */
void globe_matrix(const struct globe_view *v, double m[16]);

/* The runs of pts[0..n) the view shows, projected: fn(ctx, u, v, i0, m)
 * for each run of m >= 2 points starting at pts[i0]. */
typedef void (*globe_run_fn)(void *ctx, const double *u, const double *v, size_t i0,
                             size_t m);
void globe_runs(const struct globe_view *v, const struct vec3 *pts, size_t n, globe_run_fn fn,
                void *ctx);

#endif
