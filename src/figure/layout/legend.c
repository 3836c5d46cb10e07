/* Legends and per-step markers: which markers stay apart, the
 * legend's texts and box, the occupancy grid of what a legend must not
 * cover, and where each legend goes (inside, in a free grid cell, or
 * outside the plots).
 */
#include "figure/layout/internal.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "core/mem.h"

void layout_marker_picks(struct ctx *c, size_t i, struct layout_marks *mk)
{
    const struct plot_series *s = &c->p->series.v[i];
    free(mk->at);
    mk->at = NULL;
    mk->n = 0;
    if (!s->style.marker || s->n == 0 || (s->steps && c->o->markers == LAYOUT_MARKERS_OFF))
        return;
    if (!s->steps || c->o->markers == LAYOUT_MARKERS_ON) {
        mk->n = s->n;
        return;
    }
    /* Apart by their diameter and a gap of a third of it: they never touch. */
    const struct layout_panel *f = &c->fp[s->panel];
    double r = layout_marker_px(c, &s->style), need = 2 * r + fmax(1.5, 0.6 * r);
    size_t n;
    struct dlist_point *q = layout_map_series(f, s, &n);
    mk->at = mem_malloc((n ? n : 1) * sizeof *mk->at);
    for (size_t j = 0; j < n; j++)
        if (!mk->n || hypot(q[j].x - q[mk->at[mk->n - 1]].x,
                            q[j].y - q[mk->at[mk->n - 1]].y) >= need)
            mk->at[mk->n++] = j;
    free(q);
    if (mk->n == n) { /* every one: no list */
        free(mk->at);
        mk->at = NULL;
    } else if (mk->n < 3 && n >= 3) {
        /* Fewer than three markers say nothing about the steps. */
        free(mk->at);
        mk->at = NULL;
        mk->n = 0;
    }
}

int layout_legend_shown(const struct ctx *c, size_t e)
{
    int k = c->p->legend.v[e].point;
    return k < 0 || (size_t)k >= c->p->points.n ||
           layout_point_shown(&c->fp[c->p->points.v[k].panel], &c->p->points.v[k]);
}

/* A legend text without its numbers, as the plan's compact entries show
 * it: the name before ": " ("Low ball: θ = 30.76°" is "Low ball"; "θ =
 * 60°: R = 9.862 m" is "θ = 60°"), else before " (" ("Apogee (5.069,
 * 3.282) m" is "Apogee") and then before " = " ("Range R = 11.15 m" is
 * "Range R"; a swept value, "u = 120 m/s", stays whole). */
void layout_compact_text(const char *text, char *buf, size_t n)
{
    size_t len = strlen(text);
    const char *colon = strstr(text, ": ");
    if (colon && colon > text) {
        len = (size_t)(colon - text);
    } else {
        const char *cuts[] = {" (", " = "};
        for (int k = 0; k < 2; k++) {
            const char *at = strstr(text, cuts[k]);
            /* A name of one word before " = " is the symbol of a swept
             * value ("u = 120 m/s"): the value is what it says. */
            if (k == 1 && at && !memchr(text, ' ', (size_t)(at - text)))
                continue;
            if (at && at > text && (size_t)(at - text) < len)
                len = (size_t)(at - text);
        }
    }
    snprintf(buf, n, "%.*s", (int)len, text);
}

/* Legend texts as drawn: the user's (legend_labels), or the plot's, compact
 * (without their numbers) when the plan asks; a per-step series says how
 * its markers were thinned. */
void layout_legend_texts(struct ctx *c)
{
    for (size_t e = 0; e < c->p->legend.n; e++) {
        const struct plot_legend *l = &c->p->legend.v[e];
        free(c->legend_text[e]);
        char buf[640];
        const char *own = e < c->o->n_legend_labels ? c->o->legend_labels[e] : NULL;
        if (own && strcmp(own, "-") != 0) {
            snprintf(buf, sizeof buf, "%s", own);
        } else if (c->compact) {
            layout_compact_text(l->text, buf, sizeof buf);
        } else {
            snprintf(buf, sizeof buf, "%s", l->text);
        }
        char scale[64];
        if (l->kind == LEGEND_ARROW && layout_arrow_scale_text(c, l, scale, sizeof scale)) {
            size_t len = strlen(buf);
            snprintf(buf + len, sizeof buf - len, "%s", scale);
        }
        if (l->series >= 0 && c->p->series.v[l->series].steps &&
            c->p->series.v[l->series].style.marker && c->o->markers == LAYOUT_MARKERS_AUTO) {
            size_t shown = c->marks[l->series].n, all = c->p->series.v[l->series].n;
            size_t len = strlen(buf);
            if (shown == 0)
                snprintf(buf + len, sizeof buf - len, " (too dense to mark)");
            else if (shown < all)
                snprintf(buf + len, sizeof buf - len, " (%zu of %zu marked)", shown, all);
        }
        c->legend_text[e] = mem_strdup(buf);
    }
}

/* Size panel i's legend box for ncol columns at the legend font size. */
static void legend_measure(struct ctx *c, int i, int ncol, double size)
{
    struct legend_box *L = &c->ps[i].leg;
    L->n = 0;
    L->size = size;
    double k = size / c->em;
    L->row = layout_line_height(c, size) * 1.25;
    L->sample = c->em * 2.2 * k;
    L->gap = c->em * 0.55 * k;
    L->padx = c->em * 0.55 * k;
    L->pady = c->em * 0.4 * k;
    L->colgap = c->em * 1.0 * k;
    for (size_t e = 0; e < c->p->legend.n; e++)
        L->n += c->p->legend.v[e].panel == i && layout_legend_shown(c, e);
    L->ncol = clampi(ncol, 1, L->n > 16 ? 16 : (L->n ? L->n : 1));
    int rows = (L->n + L->ncol - 1) / L->ncol;
    for (int k2 = 0; k2 < 16; k2++)
        L->colw[k2] = 0;
    int idx = 0;
    for (size_t e = 0; e < c->p->legend.n; e++) {
        if (c->p->legend.v[e].panel != i || !layout_legend_shown(c, e))
            continue;
        int col = idx / (rows ? rows : 1);
        int w = font_width(c->o->font, size, c->legend_text[e]);
        L->colw[col] = fmax(L->colw[col], w);
        idx++;
    }
    L->w = 2 * L->padx + (L->ncol - 1) * L->colgap;
    for (int k2 = 0; k2 < L->ncol; k2++)
        L->w += L->sample + L->gap + L->colw[k2];
    L->h = 2 * L->pady + rows * L->row;
    L->w = ceil(L->w);
    L->h = ceil(L->h);
}

/* Mark panel i's curves and markers, when it has a legend or annotation to
 * place (or the figure an animation's clock, which looks for a free corner
 * in every panel) and its geometry changed since the last time. */
void layout_build_occupancy(struct ctx *c, int i)
{
    struct pstate *s = &c->ps[i];
    const struct layout_panel *f = &c->fp[i];
    int needed = 0;
    for (size_t e = 0; e < c->p->legend.n && !needed; e++)
        needed = c->p->legend.v[e].panel == i;
    for (size_t k = 0; k < c->p->points.n && !needed; k++)
        needed = c->p->points.v[k].panel == i && c->p->points.v[k].annotation;
    if (!needed && !(c->o->animated && c->p->clock))
        return;
    double key[9] = {f->left, f->top, f->right, f->bottom, f->x0, f->x1, f->y0, f->y1, 0};
    for (size_t k = 0; k < c->p->series.n; k++)
        key[8] = key[8] * 31 + (double)c->marks[k].n;
    if (s->has_occ && memcmp(key, s->occupancy_key, sizeof key) == 0)
        return;
    if (s->has_occ)
        occupancy_free(&s->occ);
    memcpy(s->occupancy_key, key, sizeof key);
    struct dlist_rect r = {f->left, f->top, f->right, f->bottom};
    occupancy_init(&s->occ, r, fmax(1.5, c->em / 6) * (c->occupancy_scale > 0 ? c->occupancy_scale : 1));
    s->has_occ = 1;
    const struct plot *p = c->p;
    for (size_t k = 0; k < p->series.n; k++) {
        const struct plot_series *se = &p->series.v[k];
        if (se->panel != i || !se->n)
            continue;
        size_t m;
        struct dlist_point *q = layout_map_series(f, se, &m);
        double rad = se->style.width_pt > 0 ? se->style.width_pt * c->sp / 2 + 1.5 : 0;
        /* An animation's ball runs along a timed curve: keep its room. */
        if (c->o->animated && se->t)
            rad = fmax(rad, (PT_BALL + 1.2) * c->sp + 1.5);
        if (rad > 0)
            occupancy_stroke(&s->occ, q, m, rad);
        const struct layout_marks *mk = &c->marks[k];
        for (size_t j = 0; j < mk->n; j++) {
            size_t at = mk->at ? mk->at[j] : j;
            if (at < m)
                occupancy_disc(&s->occ, q[at], layout_marker_px(c, &se->style) + 1.5);
        }
        free(q);
    }
    for (size_t k = 0; k < p->points.n; k++)
        if (p->points.v[k].panel == i) {
            struct dlist_point pt = layout_map(f, p->points.v[k].x, p->points.v[k].y);
            occupancy_disc(&s->occ, pt, layout_marker_px(c, &p->points.v[k].style) + 1.5);
        }
    layout_occupy_arrows(c, i, &s->occ);
    occupancy_finish(&s->occ);
}

/* How much a box in panel i would hide: marked cells, plus a large cost for
 * every box already placed that it overlaps. */
double layout_box_cost(struct ctx *c, int i, struct dlist_rect b)
{
    double cost = occupancy_count(&c->ps[i].occ, b);
    for (size_t k = 0; k < c->taken.n; k++)
        if (layout_rects_overlap(c->taken.v[k], b))
            cost += 1e6;
    return cost;
}

/* The best place inside panel i for a w x h legend: the first free one in
 * matplotlib's order of preference, then a finer search; *cost gets what
 * the chosen place hides (0: nothing). */
static struct dlist_rect legend_inside(struct ctx *c, int i, double w, double h, double *cost)
{
    const struct layout_panel *f = &c->fp[i];
    double in = c->em * EM_INSET;
    double L = f->left + in, R = f->right - in - w, T = f->top + in, B = f->bottom - in - h;
    double MX = (L + R) / 2, MY = (T + B) / 2;
    double pref[][2] = {{R, T}, {L, T}, {L, B}, {R, B}, {R, MY}, {L, MY}, {MX, B}, {MX, T},
                        {MX, MY}};
    struct dlist_rect best = {L, T, L + w, T + h};
    double bc = DBL_MAX;
    size_t npref = sizeof pref / sizeof *pref;
    if (R < L || B < T) { /* larger than the panel: no place inside */
        *cost = DBL_MAX;
        return best;
    }
    for (size_t k = 0; k < npref + 81; k++) {
        double x, y;
        if (k < npref) {
            x = pref[k][0];
            y = pref[k][1];
        } else {
            int gi = (int)(k - npref) % 9, gj = (int)(k - npref) / 9;
            x = L + (R - L) * gi / 8.0;
            y = T + (B - T) * gj / 8.0;
        }
        struct dlist_rect b = {round(x), round(y), round(x) + w, round(y) + h};
        double cst = layout_box_cost(c, i, b);
        if (cst < bc) {
            bc = cst;
            best = b;
            if (cst == 0)
                break;
        }
    }
    *cost = bc;
    return best;
}

/* The legends laid out in columns: one, two or three, as many as fit. */
#define LEGEND_MAX_COLS 3

/* The best place inside panel i for its legend in one to three columns
 * (L is measured for the winner): the fewest columns with a free place,
 * else the place that hides least. */
static struct dlist_rect legend_inside_cols(struct ctx *c, int i, double *cost)
{
    struct legend_box *L = &c->ps[i].leg;
    struct dlist_rect best = {0, 0, 0, 0};
    double bc = DBL_MAX;
    int bn = 1;
    for (int ncol = 1; ncol <= LEGEND_MAX_COLS && ncol <= L->n; ncol++) {
        legend_measure(c, i, ncol, c->fs_legend);
        double cst;
        struct dlist_rect b = legend_inside(c, i, L->w, L->h, &cst);
        if (cst < bc) {
            bc = cst;
            best = b;
            bn = ncol;
        }
        if (cst == 0)
            break;
    }
    legend_measure(c, i, bn, c->fs_legend);
    *cost = bc;
    return best;
}

/* A w x h box in corner k of panel f, EM_INSET in: 0 top-right, 1
 * top-left, 2 bottom-left, 3 bottom-right (matplotlib's order). */
static struct dlist_rect corner_rect(const struct ctx *c, const struct layout_panel *f, int k,
                                  double w, double h)
{
    double in = c->em * EM_INSET;
    double x = k == 1 || k == 2 ? f->left + in : f->right - in - w;
    double y = k < 2 ? f->top + in : f->bottom - in - h;
    return (struct dlist_rect){round(x), round(y), round(x) + w, round(y) + h};
}

/* The corner a legend = top-left ... asks for (corner_rect's k), or -1. */
static int asked_corner(enum layout_legend m)
{
    return m == LAYOUT_LEGEND_TOP_RIGHT ? 0 : m == LAYOUT_LEGEND_TOP_LEFT ? 1
         : m == LAYOUT_LEGEND_BOTTOM_LEFT ? 2 : m == LAYOUT_LEGEND_BOTTOM_RIGHT ? 3 : -1;
}

/* The least share of the grown axis the data's old range keeps: half;
 * down to HEADROOM_KEEP_FAR where the data keep more room so than beside
 * or under the legend outside (eight entries at 120x60 mm). */
#define HEADROOM_KEEP 0.5
#define HEADROOM_KEEP_FAR 0.35

/* The axis end (data units) that frees box b at panel i's top (top = 1)
 * or bottom edge of every curve, marker and annotation in the box's
 * columns, with a small gap: the range grows as a careful author adds
 * headroom for a legend. The band may be deep where the data under it are
 * low (a legend beside a high ball's descent, over the low ball): what
 * counts is how much the axis grows. The present end when the band is
 * free already; NAN when the axis is the user's or exact, or the old
 * range would keep less than min_keep of the new one. *keep gets that
 * share (1 when free already). */
static double headroom_end(const struct ctx *c, int i, struct dlist_rect b, int top,
                           double min_keep, double *keep)
{
    const struct layout_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    double H = f->bottom - f->top, span = f->y1 - f->y0;
    const struct plot_panel *pn = &c->p->panels.v[i];
    *keep = 1;
    if (s->fixed_y || pn->exact_y || pn->no_headroom || !s->has_occ || !(H > 0) || !(span > 0))
        return NAN;
    double gap = c->em * 0.3, yk;
    int any = occupancy_extent(&s->occ, b.x0, b.x1, top, &yk);
    /* What is taken in the panel (annotations, the clock) counts as ink. */
    struct dlist_rect pr = layout_panel_rect(f);
    for (size_t k = 0; k < c->taken.n; k++) {
        struct dlist_rect r = c->taken.v[k];
        if (!layout_rects_overlap(r, pr) || r.x1 <= b.x0 || r.x0 >= b.x1)
            continue;
        yk = !any ? (top ? r.y0 : r.y1) : top ? fmin(yk, r.y0) : fmax(yk, r.y1);
        any = 1;
    }
    if (!any)
        return top ? f->y1 : f->y0;
    if (top ? yk >= b.y1 + gap : yk <= b.y0 - gap)
        return top ? f->y1 : f->y0;
    double frac = (top ? b.y1 + gap - f->top : f->bottom - (b.y0 - gap)) / H;
    if (!(frac < 0.95))
        return NAN;
    /* v: the data value of the marked ink's edge; the new end puts it at
     * frac of the axis from the legend's edge. */
    double v = f->y1 - (yk - f->top) / H * span;
    double e = top ? (v - frac * f->y0) / (1 - frac) : (v - frac * f->y1) / (1 - frac);
    double grown = top ? e - f->y0 : f->y1 - e;
    *keep = grown > span ? span / grown : 1;
    return *keep >= min_keep ? e : NAN;
}

/* Room for panel i's legend by headroom: in the corner asked for (k >= 0)
 * or, for any, the top corner and column count that need the least
 * growth of the axis, the data's old range keeping at least min_keep of
 * it and more than min_area px² of the panel. Returns 0 when none can be
 * freed so; 1 when the legend sits there now (L->box; cost 0), 2 when the
 * axis grows for it (s->b: the grid changes, and the next round places
 * it). */
static int legend_headroom(struct ctx *c, int i, int k, double min_keep, double min_area)
{
    struct pstate *s = &c->ps[i];
    struct legend_box *L = &s->leg;
    const struct layout_panel *f = &c->fp[i];
    double best = DBL_MAX, end = NAN;
    int bcorner = 0, bcols = 1;
    for (int ncol = 1; ncol <= LEGEND_MAX_COLS && ncol <= L->n; ncol++) {
        legend_measure(c, i, ncol, c->fs_legend);
        for (int corner = 0; corner < 4; corner++) {
            if (k >= 0 ? corner != k : corner >= 2)
                continue;
            struct dlist_rect b = corner_rect(c, f, corner, L->w, L->h);
            if (!layout_rect_inside(b, f, 0))
                continue;
            int top = corner < 2;
            double keep;
            double e = headroom_end(c, i, b, top, min_keep, &keep);
            if (isnan(e) || keep * (f->right - f->left) * (f->bottom - f->top) <= min_area)
                continue;
            double grow = (top ? e - f->y1 : f->y0 - e) / (f->y1 - f->y0);
            /* A free band that another box takes (the clock) is no room. */
            if (grow <= 0 && layout_box_cost(c, i, b) > 0)
                continue;
            if (grow < best - 1e-9) {
                best = grow;
                end = e;
                bcorner = corner;
                bcols = ncol;
            }
        }
    }
    legend_measure(c, i, bcols, c->fs_legend);
    if (isnan(end))
        return 0;
    L->where = LEG_INSIDE;
    L->box = corner_rect(c, f, bcorner, L->w, L->h);
    if (best <= 0)
        return 1;
    /* Past the end, so that the ticks' rounding adds to it, never takes. */
    double pad = 1e-6 * (f->y1 - f->y0);
    if (bcorner < 2)
        s->b[3] = fmax(s->b[3], end + pad);
    else
        s->b[2] = fmin(s->b[2], end - pad);
    return 2;
}

/* Where panel i's legend would go outside, and in how many columns: right
 * of the plot (one panel only) in one to three columns, or below it in as
 * many columns as fit, whichever leaves the data rectangle the larger
 * area (returned, px²; -1 when neither has room), at the legend's size
 * (text is never shrunk). L is left measured for one column. */
static double outside_choice(struct ctx *c, int i, int *right, int *cols)
{
    struct legend_box *L = &c->ps[i].leg;
    double cw = c->W - 2 * c->em * EM_PAD, size = c->fs_legend;
    /* The data rectangle as it is without an outside legend of panel i. */
    double dw = c->fp[i].right - c->fp[i].left, dh = c->fp[i].bottom - c->fp[i].top;
    if (L->where == LEG_RIGHT)
        dw += L->w + c->em * 0.6;
    if (L->where == LEG_BELOW)
        dh += L->h + c->em * 0.5;
    double right_area = -1, below_area = -1;
    int below_cols = 0, right_cols = 0;
    /* Right: in one column, or two or three where one is too tall. */
    for (int ncol = 1; c->np == 1 && ncol <= 3 && ncol <= L->n; ncol++) {
        legend_measure(c, i, ncol, size);
        if (L->w <= 0.5 * (c->W - 2 * c->em) && L->h <= c->H - 2 * c->em - c->header_h &&
            fmax(dw - L->w - c->em * 0.6, 0) * dh > right_area) {
            right_area = fmax(dw - L->w - c->em * 0.6, 0) * dh;
            right_cols = ncol;
        }
    }
    for (int ncol = L->n; ncol >= 1 && !below_cols; ncol--) {
        legend_measure(c, i, ncol, size);
        if (L->w <= cw && L->h <= 0.45 * c->H) {
            below_cols = ncol;
            below_area = dw * fmax(dh - L->h - c->em * 0.5, 0);
        }
    }
    legend_measure(c, i, 1, size);
    *right = right_area > below_area;
    *cols = *right ? right_cols : below_cols;
    return fmax(right_area, below_area);
}

/* Put panel i's legend outside, as outside_choice() chooses; LEG_NONE
 * when there is no room anywhere (layout_plan() reports it). A
 * multi-panel figure puts it below the whole grid. */
static void legend_outside(struct ctx *c, int i)
{
    struct legend_box *L = &c->ps[i].leg;
    int right, cols;
    if (outside_choice(c, i, &right, &cols) < 0) {
        L->where = LEG_NONE;
        return;
    }
    legend_measure(c, i, cols, c->fs_legend);
    L->where = right ? LEG_RIGHT : LEG_BELOW;
}

/* Where the legend of an outside kind goes, once the grid is final. */
struct dlist_rect layout_legend_outside_box(struct ctx *c, int i)
{
    const struct pstate *s = &c->ps[i];
    const struct layout_panel *f = &c->fp[i];
    const struct legend_box *L = &s->leg;
    double x, y;
    if (L->where == LEG_RIGHT) {
        x = f->right + s->gr_base + c->em * 0.6;
        y = f->top;
    } else {
        /* In the footer, stacked in panel order, under the data when there
         * is one panel, under the figure's middle when there are more. */
        double pad = c->em * EM_PAD;
        y = c->H - pad - c->footer_h + c->em * 0.5;
        for (int k = 0; k < i; k++)
            if (c->ps[k].leg.where == LEG_BELOW)
                y += c->ps[k].leg.h + c->em * 0.5;
        double mid = c->np == 1 ? (f->left + f->right) / 2.0 : c->W / 2.0;
        x = clampd(mid - L->w / 2, pad, c->W - pad - L->w);
    }
    return (struct dlist_rect){round(x), round(y), round(x) + L->w, round(y) + L->h};
}

/* The free cell of the grid (the info box's, or an empty one), for the
 * legends of panels ids[0..n) that have no room inside their panels:
 * stacked in panel order under the info box, or in the middle of an empty
 * cell, at the legend's size. Each takes one column, or two when one is
 * wider than the cell. Returns 1 when all fit. */
static int legends_in_cell(struct ctx *c, const int *ids, int n)
{
    if (c->rows * c->cols <= c->np || n == 0)
        return 0;
    struct dlist_rect cell = layout_cell_rect(c, c->np / c->cols, c->np % c->cols);
    /* Under the info box the legends start where its text does. */
    double gap = c->em * 0.5, cw = cell.x1 - (c->info_ok ? layout_info_left(c) : cell.x0);
    double total = 0, widest = 0;
    int ok = 1;
    for (int k = 0; k < n && ok; k++) {
        struct legend_box *L = &c->ps[ids[k]].leg;
        legend_measure(c, ids[k], 1, c->fs_legend);
        if (L->w > cw)
            legend_measure(c, ids[k], 2, c->fs_legend);
        ok = L->w <= cw;
        total += L->h + (k ? gap : 0);
        widest = fmax(widest, L->w);
    }
    double top = c->info_ok ? cell.y0 + layout_info_height(c) + c->em * 0.8
                            : (cell.y0 + cell.y1 - total) / 2;
    double x0 = c->info_ok ? layout_info_left(c) : (cell.x0 + cell.x1 - widest) / 2;
    if (!ok || top < cell.y0 || top + total > cell.y1 || x0 + widest > cell.x1) {
        for (int k = 0; k < n; k++)
            legend_measure(c, ids[k], 1, c->fs_legend);
        return 0;
    }
    for (int k = 0; k < n; k++) {
        struct legend_box *L = &c->ps[ids[k]].leg;
        L->where = LEG_CELL;
        L->box = (struct dlist_rect){round(x0), round(top), round(x0) + L->w, round(top) + L->h};
        top += L->h + gap;
    }
    return 1;
}

/* What a legend's decision means for the grid: *changed is set when it
 * changes the grid's gutters (an outside legend appeared, went or changed
 * size); an outside legend's box is found when nothing has changed yet,
 * and an inside one's is taken. */
static void legend_decided(struct ctx *c, int i, enum legend_where before, double bw, double bh,
                           int *changed)
{
    struct legend_box *L = &c->ps[i].leg;
    int outside = L->where == LEG_RIGHT || L->where == LEG_BELOW;
    int was_out = before == LEG_RIGHT || before == LEG_BELOW;
    if (outside != was_out || (outside && (L->where != before || L->w > bw || L->h > bh)))
        *changed = 1;
    if (outside && !*changed)
        L->box = layout_legend_outside_box(c, i);
    if (L->where == LEG_INSIDE || L->where == LEG_CELL)
        vec_push(&c->taken, L->box);
}

/* Inside panel i with nothing hidden, by headroom if need be, else
 * outside (stays outside once there: inside became free only because an
 * outside legend shrank the plot). Sets *changed when the axis grew. */
static void legend_inside_or_out(struct ctx *c, int i, int was_outside, int *changed)
{
    if (!was_outside) {
        int r = legend_headroom(c, i, -1, HEADROOM_KEEP, 0);
        if (!r) {
            int right, cols;
            double out = outside_choice(c, i, &right, &cols);
            r = legend_headroom(c, i, -1, HEADROOM_KEEP_FAR, out);
        }
        if (r) {
            *changed |= r == 2;
            return;
        }
    }
    legend_outside(c, i);
}

/* Decide panel i's legend (alone; a legend for the free grid cell
 * returns 1 and is decided with the others). */
static int legend_decide(struct ctx *c, int i, int was_outside, int *changed)
{
    struct legend_box *L = &c->ps[i].leg;
    enum layout_legend m = c->o->legend;
    legend_measure(c, i, 1, c->fs_legend);
    if (!L->n || m == LAYOUT_LEGEND_OFF || c->level >= CONCEDE_LEGEND || c->legend_off) {
        L->where = LEG_NONE;
        return 0;
    }
    if (m == LAYOUT_LEGEND_OUTSIDE) {
        legend_outside(c, i);
        return 0;
    }
    int k = asked_corner(m);
    if (k >= 0) {
        /* The corner asked for, with headroom; else as auto, and say so. */
        int r = legend_headroom(c, i, k, HEADROOM_KEEP, 0);
        if (r) {
            *changed |= r == 2;
            return 0;
        }
        c->corner_unmet = 1;
    }
    double cost;
    struct dlist_rect b = legend_inside_cols(c, i, &cost);
    if (cost == 0 && !was_outside) {
        L->where = LEG_INSIDE;
        L->box = b;
        return 0;
    }
    if (cost > 0 && m != LAYOUT_LEGEND_INSIDE && k < 0 && !was_outside && c->rows * c->cols > c->np) {
        L->where = LEG_NONE;
        return 1;
    }
    legend_inside_or_out(c, i, was_outside, changed);
    if (m == LAYOUT_LEGEND_INSIDE && L->where != LEG_INSIDE)
        c->corner_unmet = 1;
    return 0;
}

/* Decide every legend; returns 1 when a decision changes the grid (an
 * outside legend appeared, went or changed size, or an axis grew for a
 * legend's headroom). Each goes inside its panel where it hides nothing,
 * in up to three columns; else, in a figure with a free grid cell, to
 * that cell, together with the others, as many as fit there in panel
 * order; else inside with headroom (the axis grows until a top corner is
 * free); else outside. A corner asked for is that corner with headroom,
 * else as auto. */
int layout_place_legends(struct ctx *c)
{
    int changed = 0, ncell = 0;
    int *cell = mem_malloc((size_t)c->np * sizeof *cell);
    enum legend_where *before = mem_malloc((size_t)c->np * sizeof *before);
    double *bw = mem_malloc((size_t)c->np * 2 * sizeof *bw), *bh = bw + c->np;
    c->corner_unmet = 0;
    for (int i = 0; i < c->np; i++) {
        struct legend_box *L = &c->ps[i].leg;
        before[i] = L->where;
        bw[i] = L->w;
        bh[i] = L->h;
        int was_outside = before[i] == LEG_RIGHT || before[i] == LEG_BELOW;
        if (legend_decide(c, i, was_outside, &changed)) {
            cell[ncell++] = i;
            continue;
        }
        legend_decided(c, i, before[i], bw[i], bh[i], &changed);
    }
    int fit = ncell;
    while (fit > 0 && !legends_in_cell(c, cell, fit))
        fit--;
    for (int k = 0; k < ncell; k++) {
        int i = cell[k];
        if (k >= fit)
            legend_inside_or_out(c, i, 0, &changed);
        legend_decided(c, i, before[i], bw[i], bh[i], &changed);
    }
    free(cell);
    free(before);
    free(bw);
    return changed;
}
