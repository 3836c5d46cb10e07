/* The orthographic view of a sphere (globe.h). */
#include "geo/globe.h"

#include <math.h>
#include <stdlib.h>

#include "core/err.h"

static double dot(struct vec3 a, struct vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static struct vec3 unit(struct vec3 a)
{
    double n = sqrt(dot(a, a));
    return (struct vec3){a.x / n, a.y / n, a.z / n};
}

static struct vec3 cross(struct vec3 a, struct vec3 b)
{
    return (struct vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct vec3 globe_point(double r, double lat, double lon)
{
    return (struct vec3){r * cos(lat) * cos(lon), r * cos(lat) * sin(lon), r * sin(lat)};
}

void globe_view_at(struct globe_view *v, double R, double lat, double lon, double half)
{
    v->R = R;
    v->half = half;
    v->toward = globe_point(1, lat, lon);
    /* East is right and north up; over a pole, the lon meridian is up. */
    struct vec3 east = {-sin(lon), cos(lon), 0};
    v->right = fabs(cos(lat)) > 1e-9 ? unit(cross((struct vec3){0, 0, 1}, v->toward)) : east;
    v->up = cross(v->toward, v->right);
}

void globe_project(const struct globe_view *v, struct vec3 p, double *u, double *w,
                   double *depth)
{
    *u = dot(p, v->right) / v->half;
    *w = dot(p, v->up) / v->half;
    *depth = dot(p, v->toward);
}

int globe_visible(const struct globe_view *v, struct vec3 p)
{
    double u, w, d;
    globe_project(v, p, &u, &w, &d);
    double s2 = (u * u + w * w) * v->half * v->half, R2 = v->R * v->R;
    if (s2 >= R2)
        return 1; /* beside the sphere, seen past its limb */
    /* On or in front of the near surface at the same (u, v): a point on the
     * sphere is seen on the near hemisphere (rounding allowed). */
    return d >= sqrt(R2 - s2) - 1e-6 * v->R;
}

void globe_runs(const struct globe_view *v, const struct vec3 *pts, size_t n, globe_run_fn fn,
                void *ctx)
{
    double *u = ap_malloc((n ? n : 1) * sizeof *u), *w = ap_malloc((n ? n : 1) * sizeof *w);
    size_t start = 0;
    for (size_t i = 0; i <= n; i++) {
        int seen = i < n && globe_visible(v, pts[i]);
        if (seen) {
            double d;
            globe_project(v, pts[i], &u[i], &w[i], &d);
            continue;
        }
        if (i - start >= 2)
            fn(ctx, u + start, w + start, start, i - start);
        start = i + 1;
    }
    free(u);
    free(w);
}
