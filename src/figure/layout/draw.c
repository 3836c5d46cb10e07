/* Drawing a planned figure into its display list: grid, spheres, fills,
 * backdrops, curves, points, frames with ticks and labels, colour bars,
 * legends, annotations, the title block and the Results box. An animation's
 * still layer is drawn here too, with what appears later kept aside for
 * the frames (layout_report.reveals).
 */
#include "figure/layout/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "figure/colormap.h"
#include "core/mem.h"

/* A polyline in style st (its colour, width and dashes; pt scaled by sp). */
struct dlist_item *layout_stroke(struct dlist *dl, const struct dlist_point *q, size_t n,
                              const struct plot_style *st, double sp)
{
    struct dlist_item *it = dlist_polyline(dl, q, n, st->color, st->width_pt * sp);
    it->u.line.dash_on = st->dash_on_pt * sp;
    it->u.line.dash_off = st->dash_off_pt * sp;
    return it;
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

/* An axis-aligned box outline, w px wide, drawn inside [x0, x1] x [y0, y1]. */
static void box_outline(struct ctx *c, double x0, double y0, double x1, double y1, double w,
                        struct rgba col)
{
    dlist_rect(c->dl, (struct dlist_rect){x0, y0, x1, y0 + w}, col);
    dlist_rect(c->dl, (struct dlist_rect){x0, y1 - w, x1, y1}, col);
    dlist_rect(c->dl, (struct dlist_rect){x0, y0 + w, x0 + w, y1 - w}, col);
    dlist_rect(c->dl, (struct dlist_rect){x1 - w, y0 + w, x1, y1 - w}, col);
}

static void segment(struct ctx *c, double x0, double y0, double x1, double y1, double w,
                    struct rgba col)
{
    struct dlist_point q[2] = {{x0, y0}, {x1, y1}};
    dlist_polyline(c->dl, q, 2, col, w);
}

void layout_draw_grid(struct ctx *c, int i)
{
    if (c->p->panels.v[i].bare)
        return;
    const struct layout_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    double w = snap_width(PT_GRID * c->sp);
    for (int k = 0; k < s->tx.n; k++) {
        double x = snap(layout_map(f, ticks_value(&s->tx, k), 0).x, w);
        if (x > f->left + 1 && x < f->right - 1)
            segment(c, x, f->top, x, f->bottom, w, layout_grid_ink);
    }
    for (int k = 0; k < s->ty.n; k++) {
        double y = snap(layout_map(f, 0, ticks_value(&s->ty, k)).y, w);
        if (y > f->top + 1 && y < f->bottom - 1)
            segment(c, f->left, y, f->right, y, w, layout_grid_ink);
    }
}

/* The title above panel i, centred on its rectangle, kept in its cell. */
static void draw_panel_title(struct ctx *c, int i)
{
    const struct layout_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    if (!s->title.n)
        return;
    struct dlist_rect cell = layout_cell_rect(c, s->row, s->col);
    int lh = layout_line_height(c, s->title.size), a, d;
    font_metrics(c->o->font, s->title.size, &a, &d);
    double y = f->top - c->em * 0.35 - s->title.h + a;
    double mid = clampd((f->left + f->right) / 2.0, cell.x0 + s->title.w / 2.0,
                        cell.x1 - s->title.w / 2.0);
    for (int k = 0; k < s->title.n; k++, y += lh)
        layout_put_text(c, s->title.size, s->title.line[k], mid, y, 0.5, 0, layout_ink,
                        TEXT_PANEL_TITLE);
}

void layout_draw_frame(struct ctx *c, int i)
{
    if (c->p->panels.v[i].bare) {
        draw_panel_title(c, i);
        return;
    }
    const struct layout_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    double w = snap_width(PT_FRAME * c->sp), h = w / 2;
    box_outline(c, f->left, f->top, f->right, f->bottom, w, layout_ink);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    char buf[96];
    for (int k = 0; k < s->tx.n; k++) {
        double v = ticks_value(&s->tx, k);
        if (v < f->x0 - 1e-9 * fabs(f->x1 - f->x0) || v > f->x1 + 1e-9 * fabs(f->x1 - f->x0))
            continue;
        double x = layout_map(f, v, 0).x;
        double sx = fmin(fmax(snap(x, w), f->left + h), f->right - h);
        segment(c, sx, f->bottom, sx, f->bottom + tl, w, layout_ink);
        if (!layout_tick_labelled(&s->tx, s->every_x, k))
            continue;
        ticks_label(&s->tx, k, buf, sizeof buf);
        layout_put_text(c, c->fs_tick, buf, x, f->bottom + tl + tp + c->cap_tick, 0.5, 0,
                        layout_ink,
                 TEXT_TICK);
    }
    for (int k = 0; k < s->ty.n; k++) {
        double v = ticks_value(&s->ty, k);
        if (v < f->y0 - 1e-9 * fabs(f->y1 - f->y0) || v > f->y1 + 1e-9 * fabs(f->y1 - f->y0))
            continue;
        double y = layout_map(f, 0, v).y;
        double sy = fmin(fmax(snap(y, w), f->top + h), f->bottom - h);
        segment(c, f->left - tl, sy, f->left, sy, w, layout_ink);
        if (!layout_tick_labelled(&s->ty, s->every_y, k))
            continue;
        ticks_label(&s->ty, k, buf, sizeof buf);
        layout_put_text(c, c->fs_tick, buf, f->left - tl - tp, y, 1.0, 1, layout_ink, TEXT_TICK);
    }
    int la, ld;
    font_metrics(c->o->font, c->fs_label, &la, &ld);
    /* Axis labels centre on the data rectangle, kept to their rooms. */
    struct dlist_rect xr, yr;
    layout_label_rooms(c, i, &xr, &yr);
    if (s->show_xlabel && *s->xlabel) {
        double y = f->bottom + tl + tp + c->cap_tick + 0.25 * c->em + c->em * EM_LABEL_PAD + la;
        double w2 = font_width(c->o->font, c->fs_label, s->xlabel) / 2.0;
        double x = clampd((f->left + f->right) / 2.0, xr.x0 + w2, xr.x1 - w2);
        layout_put_text(c, c->fs_label, s->xlabel, x, y, 0.5, 0, layout_ink, TEXT_AXIS_LABEL);
    }
    if (s->show_ylabel && *s->ylabel) {
        int yw = layout_max_label_width(c, &s->ty, s->every_y);
        double x = f->left - tl - tp - yw - c->em * EM_LABEL_PAD - ld;
        int w2 = font_width(c->o->font, c->fs_label, s->ylabel);
        double mid = clampd((f->top + f->bottom) / 2.0, yr.y0 + w2 / 2.0, yr.y1 - w2 / 2.0);
        int bx = (int)lround(x), by = (int)lround(mid + w2 / 2.0);
        layout_emit_text(c, c->fs_label, s->ylabel, bx, by, 1, layout_ink, TEXT_AXIS_LABEL);
    }
    draw_panel_title(c, i);
}

/* Panel i's colour bar: viridis in thin bands from lo (bottom) to hi,
 * outlined, ticks and labels on its right, its label beyond them. */
void layout_draw_colorbar(struct ctx *c, int i)
{
    if (!layout_has_colorbar(c, i))
        return;
    const struct plot_colorbar *b = &c->p->colorbar;
    const struct layout_panel *f = &c->fp[i];
    double x0 = round(f->right + c->ps[i].cb_x), x1 = round(x0 + c->em * 0.9);
    double top = f->top, bottom = f->bottom, h = bottom - top;
    int bands = clampi((int)h, 2, 256);
    for (int k = 0; k < bands; k++) {
        double y1 = bottom - h * k / bands, y0 = bottom - h * (k + 1) / bands;
        dlist_rect(c->dl, (struct dlist_rect){x0, floor(y0), x1, ceil(y1)},
                colormap_sequential((k + 0.5) / bands));
    }
    double w = snap_width(PT_FRAME * c->sp);
    box_outline(c, x0, top, x1, bottom, w, layout_ink);
    struct ticks t;
    layout_colorbar_ticks(c, h, &t);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    char buf[96];
    int widest = 0;
    for (int k = 0; k < t.n; k++) {
        double v = ticks_value(&t, k);
        if (v < b->lo - 1e-9 * (b->hi - b->lo) || v > b->hi + 1e-9 * (b->hi - b->lo))
            continue;
        double y = bottom - (v - b->lo) / (b->hi - b->lo) * h;
        double sy = fmin(fmax(snap(y, w), top + w / 2), bottom - w / 2);
        segment(c, x1, sy, x1 + tl, sy, w, layout_ink);
        ticks_label(&t, k, buf, sizeof buf);
        widest = (int)fmax(widest, font_width(c->o->font, c->fs_tick, buf));
        layout_put_text(c, c->fs_tick, buf, x1 + tl + tp, y, 0, 1, layout_ink, TEXT_TICK);
    }
    int la, ld;
    font_metrics(c->o->font, c->fs_label, &la, &ld);
    char label[sizeof c->ps[i].ylabel]; /* fit_label shortens it in place */
    snprintf(label, sizeof label, "%s", b->label);
    double size = c->fs_label;
    layout_fit_label(c, label, h);
    int tw = font_width(c->o->font, size, label);
    int bx = (int)lround(x1 + tl + tp + widest + c->em * EM_LABEL_PAD + la);
    int by = (int)lround((top + bottom) / 2.0 + tw / 2.0);
    layout_emit_text(c, size, label, bx, by, 1, layout_ink, TEXT_AXIS_LABEL);
}

void layout_draw_fills(struct ctx *c, int i)
{
    const struct layout_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->fills.n; k++) {
        const struct plot_fill *fl = &c->p->fills.v[k];
        if (fl->panel != i)
            continue;
        struct dlist_point *q = mem_malloc((fl->n ? fl->n : 1) * sizeof *q);
        for (size_t j = 0; j < fl->n; j++)
            q[j] = layout_map(f, fl->x[j], fl->y[j]);
        dlist_clip(dlist_fill(c->dl, q, fl->n, fl->color), layout_panel_rect(f));
        free(q);
    }
}

/* Whether an animation keeps what happens at time t for the frames. */
static int revealed(const struct ctx *c, double t)
{
    return c->o->animated && c->o->reveal && isfinite(t);
}

/* The list of what the frames show from time t on. */
static struct dlist *reveal_at(struct ctx *c, double t)
{
    for (size_t i = 0; i < c->rep->reveals.n; i++)
        if (c->rep->reveals.v[i].t == t)
            return &c->rep->reveals.v[i].dl;
    static const struct rgba none = {0, 0, 0, 0};
    struct layout_reveal r = {t, {0}};
    dlist_init(&r.dl, c->dl->width, c->dl->height, none);
    vec_push(&c->rep->reveals, r);
    return &c->rep->reveals.v[c->rep->reveals.n - 1].dl;
}

/* Where a marker or its annotation, reached at time t, is drawn: in a
 * figure the page itself; in an animation a layer over the moving trails
 * and balls (a marker under a trail would vanish), from t on when the
 * animation reveals, else from the first frame. *shown is then t, or NaN
 * when it is always drawn. */
static struct dlist *layer_of(struct ctx *c, double t, double *shown)
{
    *shown = NAN;
    if (!c->o->animated || !c->dl)
        return c->dl;
    if (revealed(c, t)) {
        *shown = t;
        return reveal_at(c, t);
    }
    return reveal_at(c, -INFINITY);
}

/* The markers mk of q[0..n) (those with indices below n), without an outline: an outline
 * would paint the line under dense markers white. */
void layout_step_markers(struct dlist *dl, const struct dlist_point *q, size_t n,
                         const struct layout_marks *mk, const struct plot_style *st, double sp,
                         struct dlist_rect clip)
{
    size_t m = 0;
    while (m < mk->n && (mk->at ? mk->at[m] : m) < n)
        m++;
    if (!m)
        return;
    struct dlist_point *mq = mem_malloc(m * sizeof *mq);
    for (size_t j = 0; j < m; j++)
        mq[j] = q[mk->at ? mk->at[j] : j];
    static const struct rgba none = {0, 0, 0, 0};
    dlist_clip(dlist_markers(dl, mq, m, st->shape, st->marker_pt * sp, st->color, none, 0), clip);
    free(mq);
}

/* The spheres of panel i, under everything, clipped to the panel. */
void layout_draw_spheres(struct ctx *c, int i)
{
    const struct layout_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->spheres.n; k++) {
        const struct plot_sphere *s = &c->p->spheres.v[k];
        if (s->panel != i || !(f->x1 != f->x0))
            continue;
        double ppu = (f->right - f->left) / fabs(f->x1 - f->x0);
        dlist_clip(dlist_sphere(c->dl, layout_map(f, 0, 0), ppu, s->distance, s->scale, s->color),
                layout_panel_rect(f));
    }
}

/* Whether panel i's content other than spheres and trails is drawn frame
 * by frame (plot_motion), not in the still layer. */
static int moves(const struct ctx *c, int i)
{
    return c->o->animated && c->p->motion.draw && c->p->motion.panel == i;
}

struct dlist_item *layout_curve(const struct plot *p, int panel, struct dlist *dl,
                                const struct dlist_point *q, size_t n,
                                const struct plot_style *st, double sp, struct dlist_rect clip,
                                int series)
{
    int on_sphere = 0;
    for (size_t k = 0; k < p->spheres.n && !on_sphere; k++)
        on_sphere = p->spheres.v[k].panel == panel;
    if (on_sphere && st->width_pt > 0 && n >= 2) {
        struct plot_style w = plot_line(layout_white, st->width_pt + 2 * PT_CASING);
        w.color.a = st->color.a;
        struct dlist_item *casing = layout_stroke(dl, q, n, &w, sp);
        casing->series = series;
        dlist_clip(casing, clip);
    }
    struct dlist_item *it = layout_stroke(dl, q, n, st, sp);
    it->series = series;
    dlist_clip(it, clip);
    return it;
}

/* Backdrop line b in panel f, clipped to it. */
void layout_backdrop(struct dlist *dl, const struct layout_panel *f, const struct plot_backdrop *b,
                     double sp)
{
    if (b->n < 2)
        return;
    struct dlist_point *q = mem_malloc(b->n * sizeof *q);
    size_t m = 0;
    for (size_t j = 0; j < b->n; j++)
        if (isfinite(b->x[j]) && isfinite(b->y[j]))
            q[m++] = layout_map(f, b->x[j], b->y[j]);
    if (m >= 2)
        dlist_clip(layout_stroke(dl, q, m, &b->style, sp), layout_panel_rect(f));
    free(q);
}

/* The backdrop lines of panel i, under the data, clipped to the panel. */
void layout_draw_backdrops(struct ctx *c, int i)
{
    if (moves(c, i))
        return;
    for (size_t k = 0; k < c->p->backdrops.n; k++)
        if (c->p->backdrops.v[k].panel == i)
            layout_backdrop(c->dl, &c->fp[i], &c->p->backdrops.v[k], c->sp);
}

/* The time marks of path s (series k, report entry fs) every time_step
 * seconds from its start: dots of its colour, over its line; in an
 * animation each from its time on. At most TIME_MARKS_MAX a path: a finer
 * step draws every n-th, and says so. */
#define TIME_MARKS_MAX 2000
static void panel_lines(struct ctx *c, int i);

static void draw_time_marks(struct ctx *c, int i, const struct plot_series *s,
                            struct layout_series *fs)
{
    double step = c->p->time_step;
    if (!(step > 0) || !s->path || !s->t || s->n < 2)
        return;
    double t0 = s->t[0], t1 = s->t[s->n - 1];
    if (!(t1 > t0))
        return;
    double count = floor((t1 - t0) / step * (1 + 1e-12)) + 1;
    size_t every = count > TIME_MARKS_MAX ? (size_t)ceil(count / TIME_MARKS_MAX) : 1;
    if (every > 1) {
        char msg[256];
        snprintf(msg, sizeof msg, "time_marks = %g s puts %.0f dots on '%s': every %zu-th is "
                 "drawn (%g s apart)", step, count, s->name, every, step * (double)every);
        vec_push(&c->rep->warnings, mem_strdup(msg));
    }
    const struct layout_panel *f = &c->fp[i];
    struct dlist_rect box = layout_panel_rect(f);
    struct plot_style dot = plot_marker(s->style.color, DLIST_MARKER_CIRCLE,
                                        fmax(PLOT_TIME_MARK_PT, 1.2 * s->style.width_pt));
    double r = layout_marker_px(c, &dot);
    fs->time_step = step * (double)every;
    fs->time_marks = mem_malloc(2 * (size_t)ceil(count / (double)every) * sizeof *fs->time_marks);
    for (size_t k = 0; (double)k < count; k += every) {
        double tau = fmin(t0 + (double)k * step, t1), st[4];
        layout_path_state(s, tau, st);
        struct dlist_point q = layout_map(f, st[0], st[1]);
        if (!(q.x >= box.x0 - r && q.x <= box.x1 + r && q.y >= box.y0 - r &&
              q.y <= box.y1 + r))
            continue; /* outside a user's axis range */
        double shown;
        struct dlist *dl = layer_of(c, tau, &shown);
        dlist_markers(dl, &q, 1, DLIST_MARKER_CIRCLE, r, dot.color, layout_white, 0.6 * c->sp);
        fs->time_marks[2 * fs->n_time_marks] = q.x;
        fs->time_marks[2 * fs->n_time_marks + 1] = q.y;
        fs->n_time_marks++;
    }
    fs->time_mark_px = r;
}

void layout_draw_series(struct ctx *c, int i)
{
    size_t first = c->rep->series.n;
    panel_lines(c, i);
    /* Dots over every line of the panel, not only their own. */
    for (size_t k = 0, id = first; k < c->p->series.n && c->dl; k++)
        if (c->p->series.v[k].panel == i)
            draw_time_marks(c, i, &c->p->series.v[k], &c->rep->series.v[id++]);
}

/* Panel i's series, each reported in summary.json's order. */
static void panel_lines(struct ctx *c, int i)
{
    const struct layout_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->series.n; k++) {
        const struct plot_series *s = &c->p->series.v[k];
        if (s->panel != i)
            continue;
        size_t m;
        struct dlist_point *q = layout_map_series(f, s, &m);
        struct layout_series fs = {mem_strdup(s->name), i, m, m, 0, s->style.color,
                                s->style.width_pt * c->sp, s->style.dash_on_pt * c->sp,
                                s->style.dash_off_pt * c->sp, c->marks[k].n, NULL,
                                s->style.marker ? layout_marker_px(c, &s->style) : 0, 0, NULL, 0, 0};
        if (c->marks[k].at) {
            fs.marker_at = mem_malloc(c->marks[k].n * sizeof *fs.marker_at);
            memcpy(fs.marker_at, c->marks[k].at, c->marks[k].n * sizeof *fs.marker_at);
        }
        vec_push(&c->rep->series, fs);
        int id = (int)c->rep->series.n - 1;
        if (moves(c, i) && !s->t) {
            free(q); /* the frames draw it */
            continue;
        }
        struct plot_style st = s->style;
        if (s->marks && s->t && c->o->animated) {
            /* Each mark from its time on (or from the first frame), over
             * the trails as every marker; thinned as in a figure. */
            static const struct layout_marks one = {NULL, 1};
            const struct layout_marks *mk = &c->marks[k];
            for (size_t u = 0; u < mk->n; u++) {
                size_t j = mk->at ? mk->at[u] : u;
                if (j < m && j < s->n) {
                    double shown;
                    layout_step_markers(layer_of(c, s->t[j], &shown), &q[j], 1, &one, &st,
                                        c->sp, layout_panel_rect(f));
                    /* summary.json's markers: each revealed one, with its time. */
                    struct layout_mark rm = {i, q[j].x, q[j].y,
                                          layout_marker_px(c, &st) + 0.8 * c->sp, shown, st.color};
                    if (isfinite(shown))
                        vec_push(&c->rep->marks, rm);
                }
            }
            free(q);
            continue;
        }
        if (c->o->animated && s->t && !s->marks) {
            /* The whole path, faint: the frames draw the trail over it. */
            st.color.a *= FAINT;
            st.marker = 0;
        }
        if (st.width_pt > 0 && m >= 2) {
            layout_curve(c->p, i, c->dl, q, m, &st, c->sp, layout_panel_rect(f), id);
        }
        if (st.marker)
            layout_step_markers(c->dl, q, m, &c->marks[k], &st, c->sp, layout_panel_rect(f));
        free(q);
    }
}

static void point_marker(struct ctx *c, struct dlist_point q, const struct plot_style *st)
{
    dlist_markers(c->dl, &q, 1, st->shape, layout_marker_px(c, st), st->color, layout_white, 0.8 * c->sp);
}

void layout_draw_points(struct ctx *c, int i)
{
    const struct layout_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *pp = &c->p->points.v[k];
        if (pp->panel != i || moves(c, i))
            continue;
        if (!layout_point_shown(f, pp))
            continue; /* outside a user's axis range */
        struct dlist_point q = layout_map(f, pp->x, pp->y);
        struct dlist *still = c->dl;
        double shown;
        c->dl = layer_of(c, pp->t, &shown);
        point_marker(c, q, &pp->style);
        c->dl = still;
        struct layout_mark mk = {i, q.x, q.y, layout_marker_px(c, &pp->style) + 0.8 * c->sp, shown,
                              pp->style.color};
        vec_push(&c->rep->marks, mk);
    }
}

void layout_draw_legend(struct ctx *c, int i)
{
    const struct legend_box *L = &c->ps[i].leg;
    if (L->where == LEG_NONE)
        return;
    struct layout_panel *rp = &c->fp[i];
    struct dlist_rect b = L->box;
    rp->has_legend = 1;
    rp->legend_px[0] = (int)b.x0;
    rp->legend_px[1] = (int)b.y0;
    rp->legend_px[2] = (int)b.x1;
    rp->legend_px[3] = (int)b.y1;
    /* Opaque: nothing shows through a legend drawn over the data area. */
    dlist_rect(c->dl, b, layout_white);
    double fw = snap_width(0.8 * c->sp);
    box_outline(c, b.x0, b.y0, b.x1, b.y1, fw, (struct rgba){0.75f, 0.75f, 0.75f, 1});
    int rows = (L->n + L->ncol - 1) / L->ncol, idx = 0;
    for (size_t e = 0; e < c->p->legend.n; e++) {
        const struct plot_legend *le = &c->p->legend.v[e];
        if (le->panel != i || !layout_legend_shown(c, e))
            continue;
        int col = idx / rows, row = idx % rows;
        idx++;
        double x = b.x0 + L->padx;
        for (int k = 0; k < col; k++)
            x += L->sample + L->gap + L->colw[k] + L->colgap;
        double y = b.y0 + L->pady + L->row * (row + 0.5);
        double sx0 = x, sx1 = x + L->sample, sc = (sx0 + sx1) / 2;
        struct plot_style st = le->style;
        if (le->kind == LEGEND_FILL)
            dlist_rect(c->dl, (struct dlist_rect){sx0, round(y - L->row * 0.3), sx1,
                                            round(y + L->row * 0.3)}, st.color);
        if (le->kind == LEGEND_LINE)
            layout_stroke(c->dl, (struct dlist_point[2]){{sx0, y}, {sx1, y}}, 2, &st, c->sp);
        if (le->kind == LEGEND_ARROW) {
            /* The scale bar: as long as its value, at the arrows' scale. */
            enum plot_arrow_scale k = plot_arrow_kinds[le->arrow].scale;
            double d[2] = {c->rep->arrow_value[k] * c->rep->arrow_px[k], 0};
            layout_draw_arrow(c->dl, (struct dlist_point){sx0, y}, d, st.color,
                         layout_arrow_width((enum plot_arrow)le->arrow, c->sp), c->sp, b);
        }
        int marked = st.marker && (le->series < 0 || c->marks[le->series].n);
        if (marked && le->series >= 0)
            layout_step_markers(c->dl, &(struct dlist_point){sc, y}, 1,
                                &(struct layout_marks){NULL, 1}, &st, c->sp, b);
        else if (marked)
            point_marker(c, (struct dlist_point){sc, y}, &st);
        layout_put_text(c, L->size, c->legend_text[e], sx1 + L->gap, y, 0, 1, layout_ink,
                        TEXT_LEGEND);
        vec_push(&c->rep->legend, mem_strdup(c->legend_text[e]));
    }
}

void layout_draw_annotations(struct ctx *c)
{
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *pp = &c->p->points.v[k];
        if (!c->ann_ok.v[k])
            continue;
        struct dlist_rect b = c->ann_box.v[k];
        const struct layout_panel *f = &c->fp[pp->panel];
        struct dlist *still = c->dl;
        c->dl = layer_of(c, pp->t, &c->text_t);
        int w;
        struct dlist_rect ink0 = layout_ink_box(c, c->fs_annot, pp->annotation, 0, 0, 0, &w);
        int bx = (int)lround(b.x0 - ink0.x0), by = (int)lround(b.y0 - ink0.y0);
        if (layout_emit_text(c, c->fs_annot, pp->annotation, bx, by, 0, layout_ink,
                             TEXT_ANNOTATION) &&
            c->ann_ok.v[k] == 2) {
            /* A leader from the marker's edge to the box's nearest point. */
            struct dlist_point q = layout_map(f, pp->x, pp->y);
            double nx = clampd(q.x, b.x0, b.x1), ny = clampd(q.y, b.y0, b.y1);
            double dx = nx - q.x, dy = ny - q.y, d = hypot(dx, dy);
            double r = layout_marker_px(c, &pp->style) + 0.15 * c->em;
            double gap = 0.15 * c->em;
            if (d > r + gap)
                segment(c, q.x + dx / d * r, q.y + dy / d * r, nx - dx / d * gap,
                        ny - dy / d * gap, PT_LEADER * c->sp, layout_leader_ink);
        }
        c->dl = still;
        c->text_t = NAN;
    }
}

/* The info box: result lines in the free cell of the panel grid. */
void layout_draw_info(struct ctx *c)
{
    if (!c->info_ok)
        return;
    /* An animation's results, when the motion has ended. */
    struct dlist *still = c->dl;
    if (revealed(c, layout_time_end(c->p))) {
        c->dl = reveal_at(c, layout_time_end(c->p));
        c->text_t = layout_time_end(c->p);
    }
    struct dlist_rect cell = layout_cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double head = c->fs_legend * EM_LABEL;
    int a, d;
    font_metrics(c->o->font, head, &a, &d);
    double x0 = layout_info_left(c);
    double y = cell.y0 + a;
    layout_put_text(c, head, "Results", x0, y, 0, 0, layout_ink, TEXT_INFO);
    double lead = layout_line_height(c, c->fs_legend) * INFO_LEADING;
    y += layout_line_height(c, head) * 0.3 + lead;
    for (size_t i = 0; i < c->info_lines.n; i++, y += lead)
        layout_put_text(c, c->fs_legend, c->info_lines.v[i], x0, y, 0, 0, layout_ink, TEXT_INFO);
    c->dl = still;
    c->text_t = NAN;
}

static void draw_lines(struct ctx *c, const struct lines *l, double *y, struct rgba col,
                       enum layout_text_role role)
{
    int a, d;
    font_metrics(c->o->font, l->size, &a, &d);
    for (int k = 0; k < l->n; k++) {
        layout_put_text(c, l->size, l->line[k], c->W / 2.0, *y + a, 0.5, 0, col, role);
        *y += a + d;
    }
}

void layout_draw_header(struct ctx *c)
{
    double y = c->em * EM_PAD;
    if (c->title.n) {
        draw_lines(c, &c->title, &y, layout_ink, TEXT_TITLE);
        if (c->subtitle.n) {
            y += c->em * 0.1;
            draw_lines(c, &c->subtitle, &y, layout_ink, TEXT_SUBTITLE);
        }
        y += c->em * EM_TITLE_GAP;
    }
    if (c->note.n)
        draw_lines(c, &c->note, &y, palette_vermillion, TEXT_NOTE);
}
