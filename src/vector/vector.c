/* Vector output: the backends' dispatch and what they share. */
#include "vector/backend.h"
#include "core/mem.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int vector_write(const struct dlist *dl, enum vector_format fmt, const struct vector_doc *doc,
                 struct strbuf *out, struct ap_err *err)
{
    if (!(doc->width_pt > 0 && doc->height_pt > 0 && doc->dpi > 0))
        return err_fail(err, "internal: a %gx%g pt page at %g dpi", doc->width_pt,
                       doc->height_pt, doc->dpi);
    return fmt == VECTOR_SVG ? vector_svg(dl, doc, out, err)
                             : vector_cairo(dl, fmt, doc, out, err);
}

/* ---- the buffer ---- */

int vector_buf_write(void *closure, const unsigned char *data, unsigned int length)
{
    strbuf_append(closure, data, length);
    return 0; /* CAIRO_STATUS_SUCCESS */
}

void vector_date(long long epoch, const char *fmt, char *out, size_t n)
{
    out[0] = 0;
    if (epoch < 0)
        return;
    time_t t = (time_t)epoch;
    struct tm tm;
    if (gmtime_r(&t, &tm) && !strftime(out, n, fmt, &tm))
        out[0] = 0;
}

/* ---- markers ---- */

/* A star polygon as shaders/marker.frag's sd_star walks it: `points` outer
 * vertices at radius r and as many inner ones at r * inner, the first
 * point straight up (y down). */
static int star(int points, double r, double inner, struct dlist_point out[])
{
    for (int i = 1; i <= 2 * points; i++) {
        double ang = M_PI * i / points - M_PI / 2, rad = i % 2 == 0 ? r : r * inner;
        out[i - 1] = (struct dlist_point){rad * cos(ang), rad * sin(ang)};
    }
    return 2 * points;
}

int vector_marker_shape(enum dlist_marker shape, double r, struct dlist_point out[])
{
    switch (shape) {
    case DLIST_MARKER_SQUARE: {
        double h = 0.80 * r;
        out[0] = (struct dlist_point){-h, -h};
        out[1] = (struct dlist_point){h, -h};
        out[2] = (struct dlist_point){h, h};
        out[3] = (struct dlist_point){-h, h};
        return 4;
    }
    case DLIST_MARKER_DIAMOND:
        out[0] = (struct dlist_point){0, -r};
        out[1] = (struct dlist_point){r, 0};
        out[2] = (struct dlist_point){0, r};
        out[3] = (struct dlist_point){-r, 0};
        return 4;
    case DLIST_MARKER_TRIANGLE: return star(3, r * 1.2, 0.5, out); /* inner = cos 60 degrees */
    case DLIST_MARKER_STAR: return star(5, r * 1.25, 0.42, out);
    default: return 0;
    }
}

/* ---- far-off geometry ---- */

struct guard {
    double x0, y0, x1, y1;
};

/* The image and as much again around it: anything a stroke there can
 * reach into the image, and well inside every format's number range. */
static struct guard guard_box(int w, int h)
{
    double g = (w > h ? w : h) + 64.0;
    return (struct guard){-g, -g, w + g, h + g};
}

static int near_image(struct guard g, struct dlist_point p)
{
    return vector_finite(p) && p.x >= g.x0 && p.x <= g.x1 && p.y >= g.y0 && p.y <= g.y1;
}

struct dlist_point *vector_marker_points(const struct dlist_item *it, int w, int h, size_t *n)
{
    struct guard g = guard_box(w, h);
    int opaque = it->color.a >= 1 && (it->u.marker.edge_width <= 0 || it->u.marker.edge.a >= 1 ||
                                      it->u.marker.edge.a <= 0);
    struct dlist_point *out = mem_malloc((it->n ? it->n : 1) * sizeof *out);
    size_t m = 0;
    for (size_t i = 0; i < it->n; i++) {
        struct dlist_point p = it->pts[i];
        if (!near_image(g, p))
            continue;
        if (opaque && m && fabs(p.x - out[m - 1].x) < 0.1 && fabs(p.y - out[m - 1].y) < 0.1)
            continue;
        out[m++] = p;
    }
    *n = m;
    return out;
}

int vector_visible(const struct dlist_item *it)
{
    if (it->kind == DLIST_POLYLINE && !(it->u.line.width > 0 && isfinite(it->u.line.width)))
        return 0;
    if (it->kind == DLIST_MARKERS && it->u.marker.edge_width > 0 && it->u.marker.edge.a > 0)
        return 1;
    return it->color.a > 0;
}

struct dlist_rect vector_rect(struct dlist_rect r)
{
    return (struct dlist_rect){fmin(r.x0, r.x1), fmin(r.y0, r.y1), fmax(r.x0, r.x1),
                            fmax(r.y0, r.y1)};
}

int vector_dashed(const struct dlist_item *it)
{
    double on = it->u.line.dash_on, off = it->u.line.dash_off;
    return off > 0 && on >= 0 && isfinite(on) && isfinite(off);
}

/* Liang-Barsky: the part [*t0, *t1] of a + t (b - a) inside g; 0 if none. */
static int clip_segment(struct guard g, struct dlist_point a, struct dlist_point b, double *t0,
                        double *t1)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    if (!isfinite(dx) || !isfinite(dy))
        return 0; /* ends near DBL_MAX apart: nothing of it can be in view */
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {a.x - g.x0, g.x1 - a.x, a.y - g.y0, g.y1 - a.y};
    *t0 = 0;
    *t1 = 1;
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;
            continue;
        }
        double r = q[i] / p[i];
        if (p[i] < 0 && r > *t0)
            *t0 = r;
        else if (p[i] > 0 && r < *t1)
            *t1 = r;
    }
    return *t0 <= *t1;
}

void vector_guarded_path(const struct dlist_point *pts, size_t n, int w, int h,
                         const struct vector_path_sink *sink)
{
    struct guard g = guard_box(w, h);
    int open = 0; /* a piece is open and ends at pts[i] */
    for (size_t i = 0; i + 1 < n; i++) {
        struct dlist_point a = pts[i], b = pts[i + 1];
        double t0, t1;
        if (!vector_finite(a) || !vector_finite(b) || !clip_segment(g, a, b, &t0, &t1)) {
            open = 0;
            continue;
        }
        if (!open || t0 > 0)
            sink->move(sink->ctx, a.x + t0 * (b.x - a.x), a.y + t0 * (b.y - a.y));
        sink->line(sink->ctx, a.x + t1 * (b.x - a.x), a.y + t1 * (b.y - a.y));
        open = t1 == 1;
    }
}

/* One Sutherland-Hodgman pass: the part of in[0..n) on the inside of the
 * line coordinate `axis` (0 x, 1 y) = v, inside being >= when keep_above. */
static size_t clip_polygon_edge(const struct dlist_point *in, size_t n, int axis, double v,
                                int keep_above, struct dlist_point *out)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        struct dlist_point a = in[i], b = in[(i + 1) % n];
        double ca = axis ? a.y : a.x, cb = axis ? b.y : b.x;
        int ia = keep_above ? ca >= v : ca <= v, ib = keep_above ? cb >= v : cb <= v;
        if (ia)
            out[m++] = a;
        if (ia != ib) {
            double t = (v - ca) / (cb - ca);
            out[m++] = (struct dlist_point){a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        }
    }
    return m;
}

struct dlist_point *vector_guarded_polygon(const struct dlist_point *pts, size_t n, int w, int h,
                                        size_t *out_n)
{
    struct guard g = guard_box(w, h);
    size_t m = 0;
    struct dlist_point *a = mem_malloc((n ? n : 1) * sizeof *a);
    for (size_t i = 0; i < n; i++)
        if (vector_finite(pts[i]))
            a[m++] = pts[i];
    /* A pass gives each input edge at most two vertices (its start and a
     * crossing), so its output is at most twice its input. */
    const struct {
        int axis, keep_above;
        double v;
    } pass[4] = {{0, 1, g.x0}, {0, 0, g.x1}, {1, 1, g.y0}, {1, 0, g.y1}};
    for (int k = 0; k < 4 && m; k++) {
        struct dlist_point *b = mem_malloc(2 * m * sizeof *b);
        m = clip_polygon_edge(a, m, pass[k].axis, pass[k].v, pass[k].keep_above, b);
        free(a);
        a = b;
    }
    if (m < 3) {
        free(a);
        *out_n = 0;
        return NULL;
    }
    *out_n = m;
    return a;
}

/* ---- the sphere ---- */

/* A straight 0..1 channel as 8 bits, rounded as OpenGL stores it. */
static uint32_t unorm8(double v)
{
    return (uint32_t)lround(fmin(fmax(v, 0.0), 1.0) * 255.0);
}

int vector_sphere_image(const struct dlist_item *it, int w, int h, struct vector_image *img)
{
    memset(img, 0, sizeof *img);
    double ppu = it->u.sphere.px_per_unit, d = it->u.sphere.distance, s = it->u.sphere.scale;
    if (!(d > 1 && s > 0 && ppu > 0) || !it->n)
        return -1;
    double limb = 1.0 / (sqrt(d * d - 1.0) * s), reach = ppu * limb + 1.5;
    struct dlist_point c = it->pts[0];
    double x0 = fmax(c.x - reach, 0), y0 = fmax(c.y - reach, 0);
    double x1 = fmin(c.x + reach, w), y1 = fmin(c.y + reach, h);
    if (it->clipped) {
        x0 = fmax(x0, it->clip.x0);
        y0 = fmax(y0, it->clip.y0);
        x1 = fmin(x1, it->clip.x1);
        y1 = fmin(y1, it->clip.y1);
    }
    if (!(x1 > x0 && y1 > y0))
        return -1;
    img->x = (int)floor(x0);
    img->y = (int)floor(y0);
    img->w = (int)ceil(x1) - img->x;
    img->h = (int)ceil(y1) - img->y;
    img->argb = mem_calloc((size_t)img->w * (size_t)img->h, sizeof *img->argb);
    /* shaders/sphere.frag, pixel by pixel: the ray through the pixel's
     * centre meets the sphere, the fixed sun lights the normal there, and
     * the distance to the limb gives the edge its coverage. */
    const double sl = sqrt(0.45 * 0.45 + 0.55 * 0.55 + 0.70 * 0.70);
    const double sun[3] = {-0.45 / sl, 0.55 / sl, 0.70 / sl};
    struct rgba col = it->color;
    for (int j = 0; j < img->h; j++)
        for (int i = 0; i < img->w; i++) {
            double u = (img->x + i + 0.5 - c.x) / ppu, v = (c.y - (img->y + j + 0.5)) / ppu;
            double cover = fmin(fmax((limb - hypot(u, v)) * ppu + 0.5, 0.0), 1.0);
            if (cover <= 0)
                continue;
            double ray[3] = {u * s, v * s, -1.0};
            double rl = sqrt(ray[0] * ray[0] + ray[1] * ray[1] + 1.0);
            for (int k = 0; k < 3; k++)
                ray[k] /= rl;
            double b = -ray[2] * d, disc = fmax(b * b - (d * d - 1.0), 0.0), t = b - sqrt(disc);
            double nrm[3] = {ray[0] * t, ray[1] * t, ray[2] * t + d};
            double nl = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            double lit = nl > 0 ? (nrm[0] * sun[0] + nrm[1] * sun[1] + nrm[2] * sun[2]) / nl : 0;
            double light = 0.6 + 0.4 * fmax(lit, 0.0), a = col.a * cover;
            img->argb[(size_t)j * img->w + i] = unorm8(a) << 24 |
                                                 unorm8(col.r * light * a) << 16 |
                                                 unorm8(col.g * light * a) << 8 |
                                                 unorm8(col.b * light * a);
        }
    return 0;
}

void vector_image_flatten(struct vector_image *img, struct rgba bg)
{
    uint32_t b[3] = {unorm8(bg.r), unorm8(bg.g), unorm8(bg.b)};
    for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++) {
        uint32_t v = img->argb[i], a = v >> 24, out = 0xFFu << 24;
        if (!a)
            continue; /* outside the limb: left clear (cairo masks it, no blending) */
        for (int k = 0; k < 3; k++) {
            uint32_t c = (v >> (16 - 8 * k)) & 0xFF; /* premultiplied */
            out |= (c + (b[k] * (255 - a) + 127) / 255) << (16 - 8 * k);
        }
        img->argb[i] = out;
    }
}
