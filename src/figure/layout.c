/* Figure layout.
 *
 * Sizes are set in points and converted with the item's dpi, so a figure
 * keeps its proportions whatever its resolution. Layout runs twice: the
 * first pass guesses the plot rectangles to pick tick counts, the second
 * measures the real tick labels and fixes the margins around them. Panels
 * in a grid share their margins, so their axes line up.
 *
 * Lines that must be crisp (grid, frame, ticks) are snapped to the pixel
 * grid; data curves are not: they go exactly where the numbers put them.
 */
#include "figure/layout.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure/ticks.h"
#include "text/font.h"

/* Sizes in points. */
#define PT_TITLE 16.0
#define PT_LABEL 13.0
#define PT_TICK 11.5
#define PT_LEGEND 11.5
#define PT_ANNOT 11.0
#define PT_NOTE 12.0
#define PT_PAD 12.0       /* outer margin */
#define PT_TICK_LEN 4.0
#define PT_TICK_PAD 3.5
#define PT_LABEL_PAD 6.0
#define PT_PANEL_GAP 18.0
#define PT_GRID 0.7
#define PT_FRAME 0.9

#define PT_BALL 5.5    /* radius of an animation's moving ball */
#define FAINT 0.22f    /* opacity of a path still to be travelled */

static const struct rgba ink = {0.13f, 0.13f, 0.13f, 1.0f};
static const struct rgba grid_ink = {0.0f, 0.0f, 0.0f, 0.11f};
static const struct rgba white = {1, 1, 1, 1};

struct box {
    double x0, y0, x1, y1;
};

struct ctx {
    const struct plot *p;
    const struct fig_opts *o;
    struct dlist *dl;
    struct fig_report *rep;
    double px; /* pixels per point */
    double fs_title, fs_label, fs_tick, fs_legend, fs_annot, fs_note;
    int cap_tick, asc_tick, desc_tick;
    struct ticks *tx, *ty;
    AP_VEC(struct box) taken; /* text and legend boxes already placed */
};

static double pt(const struct ctx *c, double v)
{
    return v * c->px;
}

struct dl_point fig_map(const struct fig_panel *pn, double x, double y)
{
    struct dl_point q;
    q.x = pn->left + (x - pn->x0) / (pn->x1 - pn->x0) * (pn->right - pn->left);
    q.y = pn->bottom - (y - pn->y0) / (pn->y1 - pn->y0) * (pn->bottom - pn->top);
    return q;
}

/* ---- data ranges and ticks ---- */

static void grow(double v, double *lo, double *hi)
{
    if (!isfinite(v))
        return;
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

static void data_bounds(const struct plot *p, int panel, double b[4])
{
    b[0] = b[2] = DBL_MAX;
    b[1] = b[3] = -DBL_MAX;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (s->panel != panel)
            continue;
        for (size_t k = 0; k < s->n; k++) {
            grow(s->x[k], &b[0], &b[1]);
            grow(s->y[k], &b[2], &b[3]);
        }
    }
    for (size_t i = 0; i < p->points.n; i++)
        if (p->points.v[i].panel == panel) {
            grow(p->points.v[i].x, &b[0], &b[1]);
            grow(p->points.v[i].y, &b[2], &b[3]);
        }
    for (size_t i = 0; i < p->fills.n; i++) {
        const struct plot_fill *f = &p->fills.v[i];
        if (f->panel != panel)
            continue;
        for (size_t k = 0; k < f->n; k++) {
            grow(f->x[k], &b[0], &b[1]);
            grow(f->y[k], &b[2], &b[3]);
        }
    }
    const struct plot_panel *pn = &p->panels.v[panel];
    for (int i = 0; i < pn->n_include_x; i++)
        grow(pn->include_x[i], &b[0], &b[1]);
    for (int i = 0; i < pn->n_include_y; i++)
        grow(pn->include_y[i], &b[2], &b[3]);
    for (int a = 0; a < 4; a += 2) {
        if (b[a] > b[a + 1]) { /* no data at all */
            b[a] = 0;
            b[a + 1] = 1;
        }
        /* Headroom of 3% on each side, except at 0: ground and launch line
         * are physical limits, and an axis starting there reads best. */
        double r = b[a + 1] - b[a];
        if (r > 0) {
            if (b[a] != 0)
                b[a] -= 0.03 * r;
            if (b[a + 1] != 0)
                b[a + 1] += 0.03 * r;
        }
    }
}

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* ---- text ---- */

/* Draw s with its anchor at (x, y): halign 0 left, 0.5 centre, 1 right;
 * y is the baseline, or the middle of the capitals when vcentre. */
static struct box put_text(struct ctx *c, double size, const char *s, double x, double y,
                           double halign, int vcentre, struct rgba color)
{
    struct box b;
    int w = text_width(c->o->font, size, s);
    int asc, desc;
    text_metrics(c->o->font, size, &asc, &desc);
    int cap = text_cap_height(c->o->font, size);
    int bx = (int)lround(x - halign * w);
    int by = (int)lround(vcentre ? y + cap / 2.0 : y);
    dl_text(c->dl, c->o->font, size, s, bx, by, 0, color);
    b.x0 = bx;
    b.x1 = bx + w;
    b.y0 = by - cap;
    b.y1 = by + desc;
    return b;
}

/* Snap a line centre so a line of width w px covers whole pixels. */
static double snap(double v, double w)
{
    long iw = lround(w);
    return (iw % 2) ? floor(v) + 0.5 : round(v);
}

static double snap_width(double w)
{
    return w < 1 ? 1 : round(w);
}

/* An axis-aligned box outline, w px wide, drawn inside [x0, x1] x [y0, y1] as
 * four pixel-exact rectangles (the box is on whole pixels, w is whole). */
static void box_outline(struct ctx *c, double x0, double y0, double x1, double y1, double w,
                        struct rgba col)
{
    dl_rect(c->dl, (struct dl_rect){x0, y0, x1, y0 + w}, col);
    dl_rect(c->dl, (struct dl_rect){x0, y1 - w, x1, y1}, col);
    dl_rect(c->dl, (struct dl_rect){x0, y0 + w, x0 + w, y1 - w}, col);
    dl_rect(c->dl, (struct dl_rect){x1 - w, y0 + w, x1, y1 - w}, col);
}

static void hline(struct ctx *c, double x0, double x1, double y, double w, struct rgba col)
{
    struct dl_point q[2] = {{x0, y}, {x1, y}};
    dl_polyline(c->dl, q, 2, col, w);
}

static void vline(struct ctx *c, double x, double y0, double y1, double w, struct rgba col)
{
    struct dl_point q[2] = {{x, y0}, {x, y1}};
    dl_polyline(c->dl, q, 2, col, w);
}

/* ---- gutters: the space around a panel's data rectangle ---- */

struct gutters {
    double left, right, top, bottom;
};

static int max_tick_width(struct ctx *c, const struct ticks *t)
{
    int w = 0;
    char buf[64];
    for (int i = 0; i < t->n; i++) {
        ticks_label(t, i, buf, sizeof buf);
        int tw = text_width(c->o->font, c->fs_tick, buf);
        if (tw > w)
            w = tw;
    }
    return w;
}

static struct gutters panel_gutters(struct ctx *c, int panel)
{
    const struct plot_panel *pn = &c->p->panels.v[panel];
    struct gutters g;
    int la, ld;
    text_metrics(c->o->font, c->fs_label, &la, &ld);
    double ticks = pt(c, PT_TICK_LEN) + pt(c, PT_TICK_PAD);
    g.left = ticks + max_tick_width(c, &c->ty[panel]) + pt(c, PT_LABEL_PAD);
    if (pn->ylabel)
        g.left += la + ld;
    g.bottom = ticks + c->cap_tick + pt(c, PT_LABEL_PAD);
    if (pn->xlabel)
        g.bottom += la + ld;
    char buf[64];
    ticks_label(&c->tx[panel], c->tx[panel].n - 1, buf, sizeof buf);
    g.right = text_width(c->o->font, c->fs_tick, buf) / 2.0 + pt(c, 2);
    g.top = c->cap_tick / 2.0 + pt(c, 2);
    if (pn->title) {
        int ta, td;
        text_metrics(c->o->font, c->fs_label, &ta, &td);
        g.top = ta + td + pt(c, 4);
    }
    return g;
}

static int header_height(struct ctx *c)
{
    double h = 0;
    int a, d;
    if (c->p->title) {
        text_metrics(c->o->font, c->fs_title, &a, &d);
        h += a + d + pt(c, 6);
    }
    if (c->p->note) {
        text_metrics(c->o->font, c->fs_note, &a, &d);
        h += a + d + pt(c, 4);
    }
    return (int)ceil(h);
}

/* Place every panel's data rectangle from the current ticks. */
static void place_panels(struct ctx *c)
{
    const struct plot *p = c->p;
    int np = (int)p->panels.n;
    int cols = clampi(p->cols, 1, np);
    int rows = (np + cols - 1) / cols;
    struct gutters g = {0, 0, 0, 0};
    for (int i = 0; i < np; i++) {
        struct gutters gi = panel_gutters(c, i);
        g.left = fmax(g.left, gi.left);
        g.right = fmax(g.right, gi.right);
        g.top = fmax(g.top, gi.top);
        g.bottom = fmax(g.bottom, gi.bottom);
    }
    double pad = pt(c, PT_PAD), gap = pt(c, PT_PANEL_GAP);
    double x0 = pad, x1 = c->o->width - pad;
    double y0 = pad + header_height(c), y1 = c->o->height - pad;
    double cw = (x1 - x0 - (cols - 1) * gap) / cols;
    double ch = (y1 - y0 - (rows - 1) * gap) / rows;
    for (int i = 0; i < np; i++) {
        int r = i / cols, k = i % cols;
        struct fig_panel *fp = &c->rep->panels.v[i];
        double cx = x0 + k * (cw + gap), cy = y0 + r * (ch + gap);
        fp->left = (int)lround(cx + g.left);
        fp->right = (int)lround(cx + cw - g.right);
        fp->top = (int)lround(cy + g.top);
        fp->bottom = (int)lround(cy + ch - g.bottom);
        if (fp->right - fp->left < 8)
            fp->right = fp->left + 8;
        if (fp->bottom - fp->top < 8)
            fp->bottom = fp->top + 8;
    }
}

static void choose_ticks(struct ctx *c, int panel, const double b[4])
{
    struct fig_panel *fp = &c->rep->panels.v[panel];
    double in = c->o->dpi;
    int mx = clampi((int)lround((fp->right - fp->left) / (1.4 * in)) + 1, 3, 11);
    int my = clampi((int)lround((fp->bottom - fp->top) / (1.1 * in)) + 1, 3, 9);
    ticks_extended(b[0], b[1], mx, &c->tx[panel]);
    ticks_extended(b[2], b[3], my, &c->ty[panel]);
    fp->x0 = c->tx[panel].lo;
    fp->x1 = c->tx[panel].hi;
    fp->y0 = c->ty[panel].lo;
    fp->y1 = c->ty[panel].hi;
}

/* ---- drawing the axes ---- */

static struct dl_rect panel_rect(const struct fig_panel *fp)
{
    struct dl_rect r = {fp->left, fp->top, fp->right, fp->bottom};
    return r;
}

static void draw_grid(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    double w = snap_width(pt(c, PT_GRID));
    for (int i = 0; i < c->tx[panel].n; i++) {
        double x = snap(fig_map(fp, ticks_value(&c->tx[panel], i), 0).x, w);
        if (x > fp->left + 1 && x < fp->right - 1)
            vline(c, x, fp->top, fp->bottom, w, grid_ink);
    }
    for (int i = 0; i < c->ty[panel].n; i++) {
        double y = snap(fig_map(fp, 0, ticks_value(&c->ty[panel], i)).y, w);
        if (y > fp->top + 1 && y < fp->bottom - 1)
            hline(c, fp->left, fp->right, y, w, grid_ink);
    }
}

static void draw_frame(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    const struct plot_panel *pn = &c->p->panels.v[panel];
    double w = snap_width(pt(c, PT_FRAME));
    double h = w / 2;
    box_outline(c, fp->left, fp->top, fp->right, fp->bottom, w, ink);

    double tl = pt(c, PT_TICK_LEN), tp = pt(c, PT_TICK_PAD);
    char buf[64];
    for (int i = 0; i < c->tx[panel].n; i++) {
        double x = fig_map(fp, ticks_value(&c->tx[panel], i), 0).x;
        double sx = snap(x, w);
        sx = fmin(fmax(sx, fp->left + h), fp->right - h);
        vline(c, sx, fp->bottom, fp->bottom + tl, w, ink);
        ticks_label(&c->tx[panel], i, buf, sizeof buf);
        put_text(c, c->fs_tick, buf, x, fp->bottom + tl + tp + c->cap_tick, 0.5, 0, ink);
    }
    for (int i = 0; i < c->ty[panel].n; i++) {
        double y = fig_map(fp, 0, ticks_value(&c->ty[panel], i)).y;
        double sy = snap(y, w);
        sy = fmin(fmax(sy, fp->top + h), fp->bottom - h);
        hline(c, fp->left - tl, fp->left, sy, w, ink);
        ticks_label(&c->ty[panel], i, buf, sizeof buf);
        put_text(c, c->fs_tick, buf, fp->left - tl - tp, y, 1.0, 1, ink);
    }

    int la, ld;
    text_metrics(c->o->font, c->fs_label, &la, &ld);
    if (pn->xlabel) {
        double y = fp->bottom + tl + tp + c->cap_tick + pt(c, PT_LABEL_PAD) + la;
        put_text(c, c->fs_label, pn->xlabel, (fp->left + fp->right) / 2.0, y, 0.5, 0, ink);
    }
    if (pn->ylabel) {
        int yw = max_tick_width(c, &c->ty[panel]);
        double x = fp->left - tl - tp - yw - pt(c, PT_LABEL_PAD) - ld;
        int w2 = text_width(c->o->font, c->fs_label, pn->ylabel);
        int by = (int)lround((fp->top + fp->bottom) / 2.0 + w2 / 2.0);
        dl_text(c->dl, c->o->font, c->fs_label, pn->ylabel, (int)lround(x), by, 1, ink);
    }
    if (pn->title) {
        int ta, td;
        text_metrics(c->o->font, c->fs_label, &ta, &td);
        put_text(c, c->fs_label, pn->title, (fp->left + fp->right) / 2.0,
                 fp->top - td - pt(c, 4), 0.5, 0, ink);
    }
}

/* ---- data ---- */

static struct rgba with_alpha(struct rgba c, float a)
{
    c.a = a;
    return c;
}

static void marker_at(struct ctx *c, const struct dl_point *q, size_t n,
                      const struct plot_style *st, struct dl_rect clip, int clipped)
{
    struct dl_item *it = dl_markers(c->dl, q, n, st->shape, pt(c, st->marker_pt), st->color,
                                    white, pt(c, 0.8));
    if (clipped)
        dl_clip(it, clip);
}

static void draw_fills(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    for (size_t i = 0; i < c->p->fills.n; i++) {
        const struct plot_fill *f = &c->p->fills.v[i];
        if (f->panel != panel)
            continue;
        struct dl_point *q = ap_malloc(f->n * sizeof *q);
        for (size_t k = 0; k < f->n; k++)
            q[k] = fig_map(fp, f->x[k], f->y[k]);
        dl_clip(dl_fill(c->dl, q, f->n, f->color), panel_rect(fp));
        free(q);
    }
}

static void draw_series(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    for (size_t i = 0; i < c->p->series.n; i++) {
        const struct plot_series *s = &c->p->series.v[i];
        if (s->panel != panel)
            continue;
        struct dl_point *q = ap_malloc((s->n ? s->n : 1) * sizeof *q);
        size_t m = 0;
        for (size_t k = 0; k < s->n; k++)
            if (isfinite(s->x[k]) && isfinite(s->y[k]))
                q[m++] = fig_map(fp, s->x[k], s->y[k]);
        struct fig_series fs = {ap_strdup(s->name), panel, m, m, 0};
        ap_vec_push(&c->rep->series, fs);
        int id = (int)c->rep->series.n - 1;
        struct plot_style st = s->style;
        if (c->o->animated && s->t) {
            /* The whole path, faint: the frames draw the trail over it. */
            st.color.a *= FAINT;
            st.marker = 0;
        }
        if (st.width_pt > 0 && m >= 2) {
            struct dl_item *it = dl_polyline(c->dl, q, m, st.color, pt(c, st.width_pt));
            it->u.line.dash_on = pt(c, s->style.dash_on_pt);
            it->u.line.dash_off = pt(c, s->style.dash_off_pt);
            it->series = id;
            dl_clip(it, panel_rect(fp));
        }
        if (st.marker && m)
            marker_at(c, q, m, &st, panel_rect(fp), 1);
        free(q);
    }
}

static void draw_points(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    for (size_t i = 0; i < c->p->points.n; i++) {
        const struct plot_point *pp = &c->p->points.v[i];
        if (pp->panel != panel)
            continue;
        struct dl_point q = fig_map(fp, pp->x, pp->y);
        marker_at(c, &q, 1, &pp->style, panel_rect(fp), 0);
    }
}

/* ---- placement of legend and annotations ---- */

static int box_inside(struct box b, const struct fig_panel *fp)
{
    return b.x0 >= fp->left + 2 && b.x1 <= fp->right - 2 && b.y0 >= fp->top + 2 &&
           b.y1 <= fp->bottom - 2;
}

static int boxes_overlap(struct box a, struct box b)
{
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/* How much data a box would hide: curve points, markers and placed boxes. */
static double box_cost(struct ctx *c, int panel, struct box b)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    double cost = 0;
    for (size_t i = 0; i < c->p->series.n; i++) {
        const struct plot_series *s = &c->p->series.v[i];
        if (s->panel != panel || s->n == 0)
            continue;
        /* Sample each curve densely enough along its length. */
        size_t stride = s->n > 4000 ? s->n / 4000 : 1;
        double per = (double)stride;
        for (size_t k = 0; k < s->n; k += stride) {
            struct dl_point q = fig_map(fp, s->x[k], s->y[k]);
            if (q.x >= b.x0 && q.x <= b.x1 && q.y >= b.y0 && q.y <= b.y1)
                cost += per;
        }
    }
    for (size_t i = 0; i < c->p->points.n; i++) {
        const struct plot_point *pp = &c->p->points.v[i];
        if (pp->panel != panel)
            continue;
        struct dl_point q = fig_map(fp, pp->x, pp->y);
        double r = pt(c, pp->style.marker_pt) + 2;
        struct box mb = {q.x - r, q.y - r, q.x + r, q.y + r};
        if (boxes_overlap(mb, b))
            cost += 1000;
    }
    for (size_t i = 0; i < c->taken.n; i++)
        if (boxes_overlap(c->taken.v[i], b))
            cost += 1000;
    return cost;
}

static void draw_legend(struct ctx *c, int panel)
{
    const struct plot *p = c->p;
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    size_t n = 0;
    int wmax = 0;
    for (size_t i = 0; i < p->legend.n; i++) {
        if (p->legend.v[i].panel != panel)
            continue;
        n++;
        int w = text_width(c->o->font, c->fs_legend, p->legend.v[i].text);
        if (w > wmax)
            wmax = w;
    }
    if (!n)
        return;
    int asc, desc;
    text_metrics(c->o->font, c->fs_legend, &asc, &desc);
    double row = (asc + desc) * 1.3, padx = pt(c, 7), pady = pt(c, 5);
    double sample = pt(c, 26), gap = pt(c, 7);
    double bw = padx * 2 + sample + gap + wmax, bh = pady * 2 + row * n;
    double inset = pt(c, 8);

    /* Candidates, best first when they hide equally little (matplotlib's order). */
    double L = fp->left + inset, R = fp->right - inset - bw;
    double T = fp->top + inset, B = fp->bottom - inset - bh;
    double MX = (fp->left + fp->right - bw) / 2, MY = (fp->top + fp->bottom - bh) / 2;
    double cand[][2] = {{R, T}, {L, T}, {L, B}, {R, B}, {R, MY}, {L, MY},
                        {MX, B}, {MX, T}, {MX, MY}};
    struct box best = {0};
    double best_cost = DBL_MAX;
    for (size_t k = 0; k < sizeof cand / sizeof *cand; k++) {
        struct box b = {round(cand[k][0]), round(cand[k][1]), round(cand[k][0] + bw),
                        round(cand[k][1] + bh)};
        double cost = box_cost(c, panel, b);
        if (cost < best_cost) {
            best_cost = cost;
            best = b;
        }
    }
    ap_vec_push(&c->taken, best);
    struct fig_panel *rp = &c->rep->panels.v[panel];
    rp->has_legend = 1;
    rp->legend_px[0] = (int)best.x0;
    rp->legend_px[1] = (int)best.y0;
    rp->legend_px[2] = (int)best.x1;
    rp->legend_px[3] = (int)best.y1;

    struct dl_rect r = {best.x0, best.y0, best.x1, best.y1};
    dl_rect(c->dl, r, with_alpha(white, 0.92f));
    double fw = snap_width(pt(c, 0.8));
    box_outline(c, best.x0, best.y0, best.x1, best.y1, fw, (struct rgba){0, 0, 0, 0.25f});

    double y = best.y0 + pady + row / 2;
    for (size_t i = 0; i < p->legend.n; i++) {
        const struct plot_legend *e = &p->legend.v[i];
        if (e->panel != panel)
            continue;
        double sx0 = best.x0 + padx, sx1 = sx0 + sample, sc = (sx0 + sx1) / 2;
        if (e->kind == LEGEND_FILL) {
            struct dl_rect fr = {sx0, round(y - row * 0.3), sx1, round(y + row * 0.3)};
            dl_rect(c->dl, fr, e->style.color);
        }
        if (e->kind == LEGEND_LINE) {
            struct dl_point lq[2] = {{sx0, y}, {sx1, y}};
            struct dl_item *it = dl_polyline(c->dl, lq, 2, e->style.color,
                                             pt(c, e->style.width_pt));
            it->u.line.dash_on = pt(c, e->style.dash_on_pt);
            it->u.line.dash_off = pt(c, e->style.dash_off_pt);
        }
        if (e->style.marker) {
            struct dl_point mq = {sc, y};
            marker_at(c, &mq, 1, &e->style, r, 0);
        }
        put_text(c, c->fs_legend, e->text, sx1 + gap, y, 0, 1, ink);
        ap_vec_push(&c->rep->legend, ap_strdup(e->text));
        y += row;
    }
}

static void draw_annotations(struct ctx *c, int panel)
{
    const struct fig_panel *fp = &c->rep->panels.v[panel];
    for (size_t i = 0; i < c->p->points.n; i++) {
        const struct plot_point *pp = &c->p->points.v[i];
        if (pp->panel != panel || !pp->annotation)
            continue;
        struct dl_point q = fig_map(fp, pp->x, pp->y);
        int w = text_width(c->o->font, c->fs_annot, pp->annotation);
        int cap = text_cap_height(c->o->font, c->fs_annot);
        double r = pt(c, pp->style.marker_pt) + pt(c, 5);
        double m = pt(c, 2); /* halo margin */
        /* Anchor candidates (x of left edge, baseline), nearest first, then
         * the same directions further out. */
        double cand[12][2];
        size_t nc = 0;
        for (int ring = 1; ring <= 2; ring++) {
            double d = r * (ring == 1 ? 1.0 : 2.6);
            double dy = d * 0.7;
            double dirs[6][2] = {
                {q.x - w / 2.0, q.y - d - m},            /* above */
                {q.x + d * 0.8, q.y - dy},               /* above right */
                {q.x - d * 0.8 - w, q.y - dy},           /* above left */
                {q.x + d + m, q.y + cap / 2.0},          /* right */
                {q.x - d - m - w, q.y + cap / 2.0},      /* left */
                {q.x - w / 2.0, q.y + d + cap + m},      /* below */
            };
            for (int k = 0; k < 6; k++) {
                cand[nc][0] = dirs[k][0];
                cand[nc][1] = dirs[k][1];
                nc++;
            }
        }
        size_t pick = 0;
        double best_cost = DBL_MAX;
        for (size_t k = 0; k < nc; k++) {
            struct box b = {cand[k][0] - m, cand[k][1] - cap - m, cand[k][0] + w + m,
                            cand[k][1] + m + cap * 0.25};
            double cost = box_cost(c, panel, b) + (box_inside(b, fp) ? 0 : 1e6) + k * 0.01;
            if (cost < best_cost) {
                best_cost = cost;
                pick = k;
            }
        }
        double bx = round(cand[pick][0]), by = round(cand[pick][1]);
        struct box b = {bx - m, by - cap - m, bx + w + m, by + m + cap * 0.25};
        struct dl_rect halo = {b.x0, b.y0, b.x1, b.y1};
        dl_rect(c->dl, halo, with_alpha(white, 0.8f));
        dl_text(c->dl, c->o->font, c->fs_annot, pp->annotation, (int)bx, (int)by, 0, ink);
        ap_vec_push(&c->taken, b);
    }
}

/* The info box: result lines in the first free cell of the panel grid, or,
 * when the grid is full, under the title. */
static void draw_info(struct ctx *c)
{
    const struct plot *p = c->p;
    if (!p->info.n)
        return;
    int np = (int)p->panels.n, cols = clampi(p->cols, 1, np);
    int rows = (np + cols - 1) / cols;
    if (np >= rows * cols)
        return;
    /* The first free cell is number np in reading order: in the last row,
     * under panel np - cols, level with the last panel. */
    const struct fig_panel *last = &c->rep->panels.v[np - 1];
    double x0 = c->rep->panels.v[np - cols].left;
    int asc, desc;
    text_metrics(c->o->font, c->fs_legend, &asc, &desc);
    double row = (asc + desc) * 1.45;
    double y = last->top + asc;
    put_text(c, c->fs_label, "Results", x0, y, 0, 0, ink);
    y += row * 1.3;
    for (size_t i = 0; i < p->info.n; i++, y += row)
        put_text(c, c->fs_legend, p->info.v[i], x0, y, 0, 0, ink);
}

static void draw_header(struct ctx *c)
{
    double y = pt(c, PT_PAD);
    int a, d;
    if (c->p->title) {
        text_metrics(c->o->font, c->fs_title, &a, &d);
        put_text(c, c->fs_title, c->p->title, c->o->width / 2.0, y + a, 0.5, 0, ink);
        y += a + d + pt(c, 6);
    }
    if (c->p->note) {
        text_metrics(c->o->font, c->fs_note, &a, &d);
        put_text(c, c->fs_note, c->p->note, c->o->width / 2.0, y + a, 0.5, 0,
                 palette_vermillion);
    }
}

int fig_layout(const struct plot *p, const struct fig_opts *o, struct dlist *dl,
               struct fig_report *rep, struct ap_err *err)
{
    memset(rep, 0, sizeof *rep);
    if (p->panels.n == 0)
        return ap_fail(err, "internal: a figure without panels");
    dl_init(dl, o->width, o->height, white);
    struct ctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.o = o;
    c.dl = dl;
    c.rep = rep;
    c.px = o->dpi / 72.0;
    c.fs_title = pt(&c, PT_TITLE);
    c.fs_label = pt(&c, PT_LABEL);
    c.fs_tick = pt(&c, PT_TICK);
    c.fs_legend = pt(&c, PT_LEGEND);
    c.fs_annot = pt(&c, PT_ANNOT);
    c.fs_note = pt(&c, PT_NOTE);
    c.cap_tick = text_cap_height(o->font, c.fs_tick);
    text_metrics(o->font, c.fs_tick, &c.asc_tick, &c.desc_tick);

    size_t np = p->panels.n;
    c.tx = ap_calloc(np, sizeof *c.tx);
    c.ty = ap_calloc(np, sizeof *c.ty);
    double (*bounds)[4] = ap_malloc(np * sizeof *bounds);
    for (size_t i = 0; i < np; i++) {
        struct fig_panel fp;
        memset(&fp, 0, sizeof fp);
        ap_vec_push(&rep->panels, fp);
        data_bounds(p, (int)i, bounds[i]);
        ticks_extended(bounds[i][0], bounds[i][1], 8, &c.tx[i]);
        ticks_extended(bounds[i][2], bounds[i][3], 6, &c.ty[i]);
    }
    /* Two passes: tick counts depend on the rectangles, margins on the labels. */
    for (int pass = 0; pass < 2; pass++) {
        place_panels(&c);
        for (size_t i = 0; i < np; i++)
            choose_ticks(&c, (int)i, bounds[i]);
    }
    place_panels(&c);

    for (size_t i = 0; i < np; i++) {
        draw_grid(&c, (int)i);
        draw_fills(&c, (int)i);
        draw_series(&c, (int)i);
        draw_points(&c, (int)i);
        draw_frame(&c, (int)i);
    }
    for (size_t i = 0; i < np; i++) {
        draw_legend(&c, (int)i);
        draw_annotations(&c, (int)i);
    }
    draw_header(&c);
    draw_info(&c);

    free(bounds);
    free(c.tx);
    free(c.ty);
    ap_vec_free(&c.taken);
    return 0;
}

/* Index of the last sample at or before t (t[] ascending). */
static size_t sample_before(const double *t, size_t n, double tau)
{
    size_t lo = 0, hi = n; /* t[lo] <= tau < t[hi] */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t[mid] <= tau)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double fig_time_end(const struct plot *p)
{
    double end = 0;
    for (size_t i = 0; i < p->series.n; i++)
        if (p->series.v[i].t && p->series.v[i].n)
            end = fmax(end, p->series.v[i].t[p->series.v[i].n - 1]);
    return end;
}

void fig_frame(const struct plot *p, const struct fig_report *rep, const struct fig_opts *o,
               double tau, struct dlist *dl)
{
    static const struct rgba none = {0, 0, 0, 0};
    dl_init(dl, o->width, o->height, none);
    double px = o->dpi / 72.0;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->t || s->n == 0)
            continue;
        const struct fig_panel *fp = &rep->panels.v[s->panel];
        struct dl_rect clip = panel_rect(fp);
        size_t k = tau >= s->t[s->n - 1] ? s->n - 1 : sample_before(s->t, s->n, tau);
        struct dl_point *q = ap_malloc((k + 2) * sizeof *q);
        for (size_t j = 0; j <= k; j++)
            q[j] = fig_map(fp, s->x[j], s->y[j]);
        size_t m = k + 1;
        if (k + 1 < s->n && s->t[k + 1] > s->t[k]) {
            /* The head, between two samples. */
            double f = (tau - s->t[k]) / (s->t[k + 1] - s->t[k]);
            q[m++] = fig_map(fp, s->x[k] + f * (s->x[k + 1] - s->x[k]),
                             s->y[k] + f * (s->y[k + 1] - s->y[k]));
        }
        if (s->style.width_pt > 0 && m >= 2) {
            struct dl_item *it = dl_polyline(dl, q, m, s->style.color, s->style.width_pt * px);
            it->u.line.dash_on = s->style.dash_on_pt * px;
            it->u.line.dash_off = s->style.dash_off_pt * px;
            it->series = (int)i; /* data: simplified like a figure's curves */
            dl_clip(it, clip);
        }
        if (s->style.marker)
            dl_clip(dl_markers(dl, q, k + 1, s->style.shape, s->style.marker_pt * px,
                               s->style.color, white, 0.8 * px), clip);
        dl_markers(dl, &q[m - 1], 1, DL_MARKER_CIRCLE, PT_BALL * px, s->style.color, white,
                   1.2 * px);
        free(q);
    }
}

void fig_report_free(struct fig_report *rep)
{
    for (size_t i = 0; i < rep->legend.n; i++)
        free(rep->legend.v[i]);
    for (size_t i = 0; i < rep->series.n; i++)
        free(rep->series.v[i].name);
    ap_vec_free(&rep->panels);
    ap_vec_free(&rep->legend);
    ap_vec_free(&rep->series);
}
