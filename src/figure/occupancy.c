/* Occupancy grid with a summed-area table.
 *
 * A stroke is marked segment by segment, row by row: each row gets the x
 * extent of the segment's capsule there, widened to whole cells, so no
 * pixel the stroke touches is left unmarked; a disc (a marker) marks the
 * cells within its radius plus half a cell diagonal.
 */
#include "figure/occupancy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

void occupancy_init(struct occupancy *o, struct dlist_rect r, double cell)
{
    memset(o, 0, sizeof *o);
    o->cell = cell > 0.5 ? cell : 0.5;
    o->x0 = r.x0;
    o->y0 = r.y0;
    double w = (r.x1 - r.x0) / o->cell, h = (r.y1 - r.y0) / o->cell;
    o->w = w > 1 ? (int)ceil(w) : 1;
    o->h = h > 1 ? (int)ceil(h) : 1;
    o->mark = mem_calloc((size_t)o->w * (size_t)o->h, 1);
}

/* floor(v) as a cell index, clamped to [-1, n]: points far off the grid
 * (a curve mapped through a user's tiny xlim) must not overflow an int. */
static int cell_floor(double v, int n)
{
    return !(v >= -1) ? -1 : v > n ? n : (int)floor(v); /* NaN too */
}

static int cell_ceil(double v, int n)
{
    return !(v >= -1) ? -1 : v > n ? n : (int)ceil(v);
}

static void mark_near(struct occupancy *o, double x, double y, double radius)
{
    double r = radius + o->cell * 0.7072;
    double gx = (x - o->x0) / o->cell - 0.5, gy = (y - o->y0) / o->cell - 0.5;
    double rc = r / o->cell;
    int i0 = cell_floor(gx - rc, o->w), i1 = cell_ceil(gx + rc, o->w);
    int j0 = cell_floor(gy - rc, o->h), j1 = cell_ceil(gy + rc, o->h);
    if (i1 < 0 || j1 < 0 || i0 >= o->w || j0 >= o->h)
        return;
    i0 = i0 < 0 ? 0 : i0;
    j0 = j0 < 0 ? 0 : j0;
    i1 = i1 >= o->w ? o->w - 1 : i1;
    j1 = j1 >= o->h ? o->h - 1 : j1;
    for (int j = j0; j <= j1; j++)
        for (int i = i0; i <= i1; i++)
            if ((i - gx) * (i - gx) + (j - gy) * (j - gy) <= rc * rc)
                o->mark[(size_t)j * (size_t)o->w + (size_t)i] = 1;
}

void occupancy_disc(struct occupancy *o, struct dlist_point c, double radius)
{
    if (isfinite(c.x) && isfinite(c.y))
        mark_near(o, c.x, c.y, radius);
}

/* Clip the segment a-b to the grid grown by m on every side (Liang-Barsky);
 * returns 0 when nothing of it is left. */
static int clip_segment(const struct occupancy *o, double m, struct dlist_point *a,
                        struct dlist_point *b)
{
    double xmin = o->x0 - m, ymin = o->y0 - m;
    double xmax = o->x0 + o->w * o->cell + m, ymax = o->y0 + o->h * o->cell + m;
    double dx = b->x - a->x, dy = b->y - a->y, t0 = 0, t1 = 1;
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {a->x - xmin, xmax - a->x, a->y - ymin, ymax - a->y};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;
            continue;
        }
        double t = q[i] / p[i];
        if (p[i] < 0) {
            if (t > t1)
                return 0;
            if (t > t0)
                t0 = t;
        } else {
            if (t < t0)
                return 0;
            if (t < t1)
                t1 = t;
        }
    }
    struct dlist_point a2 = {a->x + t0 * dx, a->y + t0 * dy}, b2 = {a->x + t1 * dx, a->y + t1 * dy};
    *a = a2;
    *b = b2;
    return 1;
}

/* Mark the cells of columns i0..i1 in row j (clamped). */
static void mark_span(struct occupancy *o, int j, double x0, double x1)
{
    if (j < 0 || j >= o->h)
        return;
    int i0 = cell_floor((x0 - o->x0) / o->cell, o->w);
    int i1 = cell_floor((x1 - o->x0) / o->cell, o->w);
    if (i1 < 0 || i0 >= o->w)
        return;
    i0 = i0 < 0 ? 0 : i0;
    i1 = i1 >= o->w ? o->w - 1 : i1;
    memset(o->mark + (size_t)j * (size_t)o->w + (size_t)i0, 1, (size_t)(i1 - i0 + 1));
}

/* Mark every cell the capsule of radius r around a-b touches: row by row,
 * the x extent of the part of the segment within r of the row's band,
 * widened by r (a superset of the capsule's cells, never a subset). */
static void mark_capsule(struct occupancy *o, struct dlist_point a, struct dlist_point b, double r)
{
    double ylo = fmin(a.y, b.y) - r, yhi = fmax(a.y, b.y) + r;
    int j0 = cell_floor((ylo - o->y0) / o->cell, o->h);
    int j1 = cell_floor((yhi - o->y0) / o->cell, o->h);
    j0 = j0 < 0 ? 0 : j0;
    j1 = j1 >= o->h ? o->h - 1 : j1;
    double dy = b.y - a.y;
    for (int j = j0; j <= j1; j++) {
        double Y0 = o->y0 + j * o->cell - r, Y1 = o->y0 + (j + 1) * o->cell + r;
        double t0 = 0, t1 = 1;
        if (fabs(dy) > 1e-12) {
            double ta = (Y0 - a.y) / dy, tb = (Y1 - a.y) / dy;
            t0 = fmax(0, fmin(ta, tb));
            t1 = fmin(1, fmax(ta, tb));
            if (t0 > t1)
                continue;
        } else if (a.y < Y0 || a.y > Y1) {
            continue;
        }
        double xa = a.x + t0 * (b.x - a.x), xb = a.x + t1 * (b.x - a.x);
        mark_span(o, j, fmin(xa, xb) - r, fmax(xa, xb) + r);
    }
}

void occupancy_stroke(struct occupancy *o, const struct dlist_point *pts, size_t n, double radius)
{
    if (n == 1)
        occupancy_disc(o, pts[0], radius);
    for (size_t k = 0; k + 1 < n; k++) {
        struct dlist_point a = pts[k], b = pts[k + 1];
        if (!isfinite(a.x) || !isfinite(a.y) || !isfinite(b.x) || !isfinite(b.y))
            continue;
        if (!clip_segment(o, radius + o->cell, &a, &b))
            continue;
        mark_capsule(o, a, b, radius);
    }
}

void occupancy_finish(struct occupancy *o)
{
    size_t W = (size_t)o->w + 1;
    o->sat = mem_calloc(W * ((size_t)o->h + 1), sizeof *o->sat);
    for (int j = 0; j < o->h; j++) {
        unsigned row = 0;
        for (int i = 0; i < o->w; i++) {
            row += o->mark[(size_t)j * (size_t)o->w + (size_t)i];
            o->sat[(size_t)(j + 1) * W + (size_t)i + 1] = o->sat[(size_t)j * W + (size_t)i + 1] + row;
        }
    }
}

unsigned occupancy_count(const struct occupancy *o, struct dlist_rect r)
{
    int i0 = cell_floor((r.x0 - o->x0) / o->cell, o->w);
    int i1 = cell_ceil((r.x1 - o->x0) / o->cell, o->w);
    int j0 = cell_floor((r.y0 - o->y0) / o->cell, o->h);
    int j1 = cell_ceil((r.y1 - o->y0) / o->cell, o->h);
    i0 = i0 < 0 ? 0 : i0 > o->w ? o->w : i0;
    i1 = i1 < 0 ? 0 : i1 > o->w ? o->w : i1;
    j0 = j0 < 0 ? 0 : j0 > o->h ? o->h : j0;
    j1 = j1 < 0 ? 0 : j1 > o->h ? o->h : j1;
    if (i1 <= i0 || j1 <= j0)
        return 0;
    size_t W = (size_t)o->w + 1;
    return o->sat[(size_t)j1 * W + (size_t)i1] - o->sat[(size_t)j0 * W + (size_t)i1] -
           o->sat[(size_t)j1 * W + (size_t)i0] + o->sat[(size_t)j0 * W + (size_t)i0];
}

int occupancy_extent(const struct occupancy *o, double x0, double x1, int top, double *y)
{
    double row = o->cell;
    for (int k = 0; k < o->h; k++) {
        int j = top ? k : o->h - 1 - k;
        double y0 = o->y0 + j * row;
        /* A band inside row j: occupancy_count takes the cells r touches. */
        struct dlist_rect r = {x0, y0 + 0.25 * row, x1, y0 + 0.75 * row};
        if (occupancy_count(o, r)) {
            *y = top ? y0 : y0 + row;
            return 1;
        }
    }
    return 0;
}

void occupancy_free(struct occupancy *o)
{
    free(o->mark);
    free(o->sat);
    memset(o, 0, sizeof *o);
}
