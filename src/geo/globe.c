/* The pinhole view of a sphere (globe.h). */
#include "geo/globe.h"

#include <math.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/mem.h"

struct vec3 globe_point(double r, double lat, double lon)
{
    return (struct vec3){r * cos(lat) * cos(lon), r * cos(lat) * sin(lon), r * sin(lat)};
}

void globe_view_at(struct globe_view *v, double R, double lat, double lon, double D)
{
    v->R = R;
    v->D = D;
    v->scale = GLOBE_SCALE;
    v->toward = globe_point(1, lat, lon);
    /* East is right and north up; over a pole, the lon meridian is up. */
    struct vec3 east = {-sin(lon), cos(lon), 0};
    v->right = fabs(cos(lat)) > 1e-9 ? vec3_unit(vec3_cross((struct vec3){0, 0, 1}, v->toward)) : east;
    v->up = vec3_cross(v->toward, v->right);
}

void globe_view_turn(struct globe_view *v, double angle)
{
    /* The planet turning by angle is the camera turning by -angle. */
    v->toward = vec3_rot_z(v->toward, -angle);
    v->right = vec3_rot_z(v->right, -angle);
    v->up = vec3_rot_z(v->up, -angle);
}

double globe_project(const struct globe_view *v, struct vec3 p, double *u, double *w)
{
    struct vec3 rel = {p.x - v->D * v->toward.x, p.y - v->D * v->toward.y,
                       p.z - v->D * v->toward.z};
    double z = -vec3_dot(rel, v->toward);
    *u = vec3_dot(rel, v->right) / (z * v->scale);
    *w = vec3_dot(rel, v->up) / (z * v->scale);
    return z;
}

int globe_visible(const struct globe_view *v, struct vec3 p)
{
    double u, w;
    if (!(globe_project(v, p, &u, &w) > 0))
        return 0;
    /* The ray c + t (p - c): the sphere in the way when it meets it at
     * t < 1 (rounding allowed for points on the sphere). */
    struct vec3 c = {v->D * v->toward.x, v->D * v->toward.y, v->D * v->toward.z};
    struct vec3 d = {p.x - c.x, p.y - c.y, p.z - c.z};
    double a = vec3_dot(d, d), b = 2 * vec3_dot(c, d), cc = vec3_dot(c, c) - v->R * v->R;
    double disc = b * b - 4 * a * cc;
    if (disc <= 0)
        return 1;
    double t1 = (-b - sqrt(disc)) / (2 * a);
    return t1 >= 1 - 1e-7 || t1 < 0;
}

double globe_limb(const struct globe_view *v)
{
    return v->R / sqrt(v->D * v->D - v->R * v->R) / v->scale;
}

void globe_matrix(const struct globe_view *v, double m[16])
{
    /* p's distance in front of the camera is D - toward . p; right and up
     * are square to toward, so x = right . p / s and y = up . p / s; the
     * depth maps [n, f] to [-1, 1] as OpenGL's perspective does. */
    double n = 0.5 * v->R, f = 2 * v->D, s = v->scale;
    double A = (f + n) / (f - n), B = -2 * f * n / (f - n);
    const struct vec3 *r = &v->right, *u = &v->up, *t = &v->toward;
    const double w[4] = {-t->x, -t->y, -t->z, v->D};
    const double rows[4][4] = {
        {r->x / s, r->y / s, r->z / s, 0},
        {u->x / s, u->y / s, u->z / s, 0},
        {A * w[0], A * w[1], A * w[2], A * w[3] + B},
        {w[0], w[1], w[2], w[3]},
    };
    for (int i = 0; i < 16; i++)
        m[i] = rows[i / 4][i % 4];
}

void globe_runs(const struct globe_view *v, const struct vec3 *pts, size_t n, globe_run_fn fn,
                void *ctx)
{
    double *u = mem_malloc((n ? n : 1) * sizeof *u), *w = mem_malloc((n ? n : 1) * sizeof *w);
    size_t start = 0;
    for (size_t i = 0; i <= n; i++) {
        if (i < n && globe_visible(v, pts[i])) {
            globe_project(v, pts[i], &u[i], &w[i]);
            continue;
        }
        if (i - start >= 2)
            fn(ctx, u + start, w + start, start, i - start);
        start = i + 1;
    }
    free(u);
    free(w);
}
