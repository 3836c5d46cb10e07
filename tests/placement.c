/* Curve and marker placement checks (see placement.h). */
#include "placement.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define CELL CURVE_NEAR

static void cell_range(const struct curve_px *c, size_t i, int *cx0, int *cy0, int *cx1,
                       int *cy1)
{
    double x0 = fmin(c->x[i], c->x[i + 1]) - CELL, x1 = fmax(c->x[i], c->x[i + 1]) + CELL;
    double y0 = fmin(c->y[i], c->y[i + 1]) - CELL, y1 = fmax(c->y[i], c->y[i + 1]) + CELL;
    *cx0 = (int)floor((x0 - c->gx0) / CELL);
    *cx1 = (int)floor((x1 - c->gx0) / CELL);
    *cy0 = (int)floor((y0 - c->gy0) / CELL);
    *cy1 = (int)floor((y1 - c->gy0) / CELL);
}

/* Bucket every segment into the cells its bounding box, grown by CELL,
 * touches: a query then looks at one cell only. */
static void build_grid(struct curve_px *c)
{
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < c->n; i++) {
        x0 = fmin(x0, c->x[i]);
        x1 = fmax(x1, c->x[i]);
        y0 = fmin(y0, c->y[i]);
        y1 = fmax(y1, c->y[i]);
    }
    c->gx0 = x0 - 2 * CELL;
    c->gy0 = y0 - 2 * CELL;
    c->gw = (int)((x1 - x0) / CELL) + 5;
    c->gh = (int)((y1 - y0) / CELL) + 5;
    size_t cells = (size_t)c->gw * (size_t)c->gh;
    c->cell_start = calloc(cells + 1, sizeof *c->cell_start);
    for (int pass = 0; pass < 2; pass++) {
        size_t *fill = pass ? calloc(cells, sizeof *fill) : NULL;
        for (size_t i = 0; i + 1 < c->n; i++) {
            int a0, b0, a1, b1;
            cell_range(c, i, &a0, &b0, &a1, &b1);
            for (int gy = b0; gy <= b1; gy++)
                for (int gx = a0; gx <= a1; gx++) {
                    size_t k = (size_t)gy * (size_t)c->gw + (size_t)gx;
                    if (pass == 0)
                        c->cell_start[k + 1]++;
                    else
                        c->cell_seg[c->cell_start[k] + fill[k]++] = i;
                }
        }
        if (pass == 0) {
            for (size_t k = 0; k < cells; k++)
                c->cell_start[k + 1] += c->cell_start[k];
            c->cell_seg = malloc((c->cell_start[cells] + 1) * sizeof *c->cell_seg);
        }
        free(fill);
    }
}

void curve_map(struct curve_px *c, const struct mapping *m, const double *x, const double *y,
               size_t n)
{
    c->x = malloc(n * sizeof *c->x);
    c->y = malloc(n * sizeof *c->y);
    c->n = n;
    for (size_t i = 0; i < n; i++) {
        c->x[i] = map_x(m, x[i]);
        c->y[i] = map_y(m, y[i]);
    }
    build_grid(c);
}

void curve_free(struct curve_px *c)
{
    free(c->x);
    free(c->y);
    free(c->cell_start);
    free(c->cell_seg);
}

double curve_distance(const struct curve_px *c, double x, double y)
{
    double best = CURVE_NEAR;
    int gx = (int)floor((x - c->gx0) / CELL), gy = (int)floor((y - c->gy0) / CELL);
    if (gx < 0 || gy < 0 || gx >= c->gw || gy >= c->gh)
        return best;
    size_t k = (size_t)gy * (size_t)c->gw + (size_t)gx;
    for (size_t j = c->cell_start[k]; j < c->cell_start[k + 1]; j++) {
        size_t i = c->cell_seg[j];
        double ax = c->x[i], ay = c->y[i], bx = c->x[i + 1], by = c->y[i + 1];
        if (fmin(ax, bx) > x + best || fmax(ax, bx) < x - best || fmin(ay, by) > y + best ||
            fmax(ay, by) < y - best)
            continue;
        double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double d = hypot(ax + t * dx - x, ay + t * dy - y);
        if (d < best)
            best = d;
    }
    return best;
}

double pixel_alpha(const struct image *im, int x, int y, const struct placement_opts *o)
{
    if (x < 0 || y < 0 || x >= im->width || y >= im->height)
        return 0;
    if (o->test == COLOUR_BLACK) {
        int mx = px(im, x, y, 0);
        for (int k = 1; k < 3; k++)
            if (px(im, x, y, k) > mx)
                mx = px(im, x, y, k);
        /* Over white, black at coverage a leaves every channel at 255 (1 - a). */
        double a = 1.0 - mx / 255.0;
        return a > 0.35 ? a : 0; /* the light grid and fills are not ink */
    }
    return colour_alpha(im, x, y, o->colour[0], o->colour[1], o->colour[2]);
}

static int near_mark(const struct placement_opts *o, double x, double y)
{
    for (size_t k = 0; k < o->nmarks; k++)
        if (hypot(x - o->marks[k][0], y - o->marks[k][1]) < o->mark_radius)
            return 1;
    return 0;
}

static int near_other(const struct placement_opts *o, double x, double y, double d)
{
    for (size_t k = 0; k < o->nothers; k++)
        if (curve_distance(&o->others[k], x, y) < d)
            return 1;
    return 0;
}

struct placement check_curve(const struct image *im, const struct mapping *m,
                             const struct curve_px *c, const struct placement_opts *o)
{
    struct placement r = {0, 0, 0, 0, 0, 0};
    /* Stay 4 px inside the curve's own x extent: round caps make the end
     * columns lopsided by design. */
    double cx0 = INFINITY, cx1 = -INFINITY;
    for (size_t i = 0; i < c->n; i++) {
        cx0 = fmin(cx0, c->x[i]);
        cx1 = fmax(cx1, c->x[i]);
    }
    int x0 = (int)ceil(fmax(fmax(o->x_from, m->left), cx0 + 4)) + 1;
    int x1 = (int)floor(fmin(fmin(o->x_to, m->right), cx1 - 4)) - 1;
    for (int X = x0; X < x1; X++) {
        double sw = 0, sy = 0;
        int strong = 0, skip = 0, any_curve = 0;
        for (int Y = (int)m->top - 8; Y < (int)m->bottom + 8 && !skip; Y++) {
            double d = curve_distance(c, X + 0.5, Y + 0.5);
            if (d > 8)
                continue;
            any_curve = 1;
            /* Anything that could put the same colour here, or hide the
             * curve, makes the column unreliable. */
            if (in_legend(m, X, Y, 4) || near_mark(o, X + 0.5, Y + 0.5) ||
                near_other(o, X + 0.5, Y + 0.5, 9) || Y < m->top + 2 || Y > m->bottom - 3) {
                skip = 1;
                break;
            }
            double a = pixel_alpha(im, X, Y, o);
            if (a <= fmax(o->min_alpha, 0.05))
                continue;
            if (a >= 0.5 && d > o->stray_limit) {
                r.stray++;
                r.worst_stray = fmax(r.worst_stray, d);
            }
            if (d < 6) {
                sw += a;
                sy += a * (Y + 0.5);
                strong += a >= 0.5;
            }
        }
        if (skip || !any_curve)
            continue;
        r.columns++;
        if (!strong) {
            r.gaps += o->require_coverage;
            continue;
        }
        double d = curve_distance(c, X + 0.5, sy / sw);
        r.worst_centre = fmax(r.worst_centre, d);
        if (d > (o->centre_limit > 0 ? o->centre_limit : 1.0)) {
            r.centre_off++;
            if (getenv("VERBOSE"))
                fprintf(stderr, "centre %.2f px off at column %d (y %.1f)\n", d, X, sy / sw);
        }
    }
    return r;
}

double blob_centre(const struct image *im, const struct placement_opts *o, double cx, double cy,
                   double r, double *ox, double *oy)
{
    double sx = 0, sy = 0, sw = 0;
    for (int Y = (int)floor(cy - r); Y <= (int)ceil(cy + r); Y++)
        for (int X = (int)floor(cx - r); X <= (int)ceil(cx + r); X++) {
            if (hypot(X + 0.5 - cx, Y + 0.5 - cy) > r)
                continue;
            double a = pixel_alpha(im, X, Y, o);
            if (a < 0.5)
                continue;
            sx += a * (X + 0.5);
            sy += a * (Y + 0.5);
            sw += a;
        }
    *ox = sw > 0 ? sx / sw : NAN;
    *oy = sw > 0 ? sy / sw : NAN;
    return sw;
}
