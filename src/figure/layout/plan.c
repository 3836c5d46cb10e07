/* Figure layout: a constrained layout, from a plot in data units to a
 * display list in pixels. This file holds the plan and the entry point;
 * the stages are the other files of this folder (internal.h says which).
 *
 * Every size derives from the base font (font_pt, in ems), so a figure
 * looks the same at 8 pt in an 85 mm column as at 11.5 pt on a 1600 px
 * screen, and only the arrangement reflows. Nothing is placed before it is
 * measured:
 *
 *   1. the title and note are wrapped (then shrunk) to the figure's width;
 *   2. the panels go in the grid (cols x rows) whose data rectangles are
 *      largest for the figure's aspect; each column and row gets the gutters
 *      its tick labels, axis labels, titles and outside legends need, so
 *      axes line up; tick counts come from measured label sizes;
 *   3. curves and markers are marked on an occupancy grid, and the legend
 *      goes where it covers none of them, else outside the plot (which
 *      reflows the grid once more);
 *   4. annotations go to the nearest free place around their point, with a
 *      leader when they had to move away;
 *   5. whatever still cannot fit (annotations, the info box, panel titles)
 *      is left out, and the report says so with the smallest size that fits.
 *
 * Lines that must be crisp (grid, frame, ticks) are snapped to the pixel
 * grid; data curves are not: they go exactly where the numbers put them.
 */
#include "figure/layout/internal.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "core/mem.h"

const struct rgba layout_ink = {0.13f, 0.13f, 0.13f, 1.0f};
const struct rgba layout_grid_ink = {0.0f, 0.0f, 0.0f, 0.11f};
const struct rgba layout_leader_ink = {0.35f, 0.35f, 0.35f, 1.0f};
const struct rgba layout_white = {1, 1, 1, 1};

const char *layout_text_role_name(enum layout_text_role r)
{
    static const char *const names[] = {"title", "panel_title", "tick",       "axis_label",
                                        "legend", "annotation",  "note",       "info",
                                        "subtitle", "vector_label"};
    return names[r];
}

/* The finite points of a series mapped to pixels (*m of them; caller frees):
 * what is drawn, what markers are spaced along, what legends avoid. */
struct dlist_point *layout_map_series(const struct layout_panel *f, const struct plot_series *s,
                                   size_t *m)
{
    struct dlist_point *q = mem_malloc((s->n ? s->n : 1) * sizeof *q);
    *m = 0;
    for (size_t j = 0; j < s->n; j++)
        if (isfinite(s->x[j]) && isfinite(s->y[j]))
            q[(*m)++] = layout_map(f, s->x[j], s->y[j]);
    return q;
}

void layout_drop(struct ctx *c, const char *what)
{
    for (size_t i = 0; i < c->dropped.n; i++)
        if (strcmp(c->dropped.v[i], what) == 0)
            return;
    vec_push(&c->dropped, mem_strdup(what));
}

static void ctx_init(struct ctx *c, const struct plot *p, const struct layout_opts *o, int W,
                     int H, struct layout_report *rep)
{
    memset(c, 0, sizeof *c);
    c->text_t = NAN;
    c->p = p;
    c->o = o;
    c->rep = rep;
    c->clock_k = -1;
    c->W = W;
    c->H = H;
    c->px = o->dpi / 72.0;
    c->em = o->font_pt * c->px;
    c->sp = c->px * o->font_pt / STYLE_BASE_PT;
    c->fs_tick = c->em;
    c->fs_legend = c->em;
    c->fs_title = c->em * EM_TITLE;
    c->fs_label = c->em * EM_LABEL;
    c->fs_ptitle = c->em * EM_PANEL_TITLE;
    c->fs_annot = c->em * EM_ANNOT;
    c->fs_note = c->em * EM_NOTE;
    c->cap_tick = font_cap_height(o->font, c->fs_tick);
    c->np = (int)p->panels.n;
    c->ps = mem_calloc((size_t)c->np, sizeof *c->ps);
    c->fp = mem_calloc((size_t)c->np, sizeof *c->fp);
    int ncell = c->np + 1;
    c->colL = mem_calloc((size_t)ncell, sizeof *c->colL);
    c->colR = mem_calloc((size_t)ncell, sizeof *c->colR);
    c->rowT = mem_calloc((size_t)ncell, sizeof *c->rowT);
    c->rowB = mem_calloc((size_t)ncell, sizeof *c->rowB);
    c->legend_text = mem_calloc(p->legend.n + 1, sizeof *c->legend_text);
    c->marks = mem_calloc(p->series.n + 1, sizeof *c->marks);
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        const struct plot_panel *pn = &p->panels.v[i];
        layout_data_bounds(p, i, s->b0);
        memcpy(s->b, s->b0, sizeof s->b);
        s->xsrc = pn->xlabel;
        s->ysrc = pn->ylabel;
        if (pn->has_lim) {
            s->fixed_x = s->fixed_y = 1;
            for (int k = 0; k < 4; k++)
                s->lim[k] = pn->lim[k];
        }
        if (i == p->main_panel) {
            if (o->xlabel && *o->xlabel)
                s->xsrc = o->xlabel;
            if (o->ylabel && *o->ylabel)
                s->ysrc = o->ylabel;
            if (o->has_xlim) {
                s->fixed_x = 1;
                s->lim[0] = o->xlim[0];
                s->lim[1] = o->xlim[1];
            }
            if (o->has_ylim) {
                s->fixed_y = 1;
                s->lim[2] = o->ylim[0];
                s->lim[3] = o->ylim[1];
            }
        }
        s->every_x = s->every_y = 1;
        ticks_extended(s->b[0], s->b[1], 6, &s->tx);
        ticks_extended(s->b[2], s->b[3], 5, &s->ty);
    }
    layout_arrow_scales(c, NULL);
}

static void ctx_free(struct ctx *c)
{
    for (int i = 0; i < c->np; i++) {
        layout_lines_free(&c->ps[i].title);
        if (c->ps[i].has_occ)
            occupancy_free(&c->ps[i].occ);
    }
    layout_lines_free(&c->title);
    layout_lines_free(&c->subtitle);
    layout_lines_free(&c->note);
    for (size_t e = 0; e < c->p->legend.n; e++)
        free(c->legend_text[e]);
    for (size_t i = 0; i < c->dropped.n; i++)
        free(c->dropped.v[i]);
    free(c->legend_text);
    for (size_t k = 0; k < c->p->series.n; k++)
        free(c->marks[k].at);
    free(c->marks);
    free(c->ps);
    free(c->fp);
    free(c->colL);
    free(c->colR);
    free(c->rowT);
    free(c->rowB);
    layout_info_clear(c);
    vec_free(&c->info_lines);
    vec_free(&c->taken);
    vec_free(&c->ann_box);
    vec_free(&c->ann_ok);
    vec_free(&c->dropped);
    vec_free(&c->arrow_labels);
}

/* The box of text boxed in the top-left corner of panel f at size px. */
struct dlist_rect layout_corner_box(const struct layout_opts *o, double size, const char *text,
                                 const struct layout_panel *f)
{
    double pad = 0.3 * size;
    int a, d, w = 0, lines = 0;
    font_metrics(o->font, size, &a, &d);
    /* One line or several (a readout), each its own width. */
    for (const char *l = text; l; lines++) {
        const char *nl = strchr(l, '\n');
        char line[256];
        snprintf(line, sizeof line, "%.*s", nl ? (int)(nl - l) : (int)strlen(l), l);
        int lw = font_width(o->font, size, line);
        w = lw > w ? lw : w;
        l = nl ? nl + 1 : NULL;
    }
    double x0 = f->left + 0.4 * size, y0 = f->top + 0.4 * size;
    double h = a + d + (lines - 1) * LAYOUT_BOX_LEADING * (a + d);
    return (struct dlist_rect){x0, y0, x0 + w + 2 * pad, y0 + h + 2 * pad};
}

void layout_clock_text(const struct plot *p, double t, char *buf, size_t size)
{
    /* As many decimals as tell one frame from the next, at most three. */
    double step = p->clock_step;
    int d = !(step > 0) ? 2 : step >= 1 ? 0 : (int)fmin(3, ceil(-log10(step) - 1e-9));
    snprintf(buf, size, "t = %.*f s", d, t);
    if (p->readout)
        layout_readout_text(p, t, 0, buf, size);
}

/* The clock's widest text: at the end of the flight (digits are equally
 * wide), so its box, fixed for every frame, holds every reading. */
static void clock_widest(const struct plot *p, char *buf, size_t size)
{
    struct plot bare = *p;
    bare.readout = 0;
    layout_clock_text(&bare, layout_time_end(p), buf, size);
    if (p->readout)
        layout_readout_text(p, layout_time_end(p), 1, buf, size);
}

/* The panel that shows the clock, or -1 for none: the one the task chose
 * (a globe's) where the clock's widest box fits inside it with room to
 * spare, else the main panel. The layout reserves and the frames draw
 * the same box. */
static int clock_panel(const struct plot *p, const struct layout_opts *o, double size,
                       const struct layout_panel *fp, int np)
{
    int k = p->clock_panel;
    if (k >= 0 && k < np && k != p->main_panel) {
        char text[512];
        clock_widest(p, text, sizeof text);
        struct dlist_rect b = layout_corner_box(o, size, text, &fp[k]);
        int fits = b.x1 + 0.4 * size <= fp[k].right &&
                   b.y1 - fp[k].top <= (fp[k].bottom - fp[k].top) / 4.0;
        if (!fits)
            k = p->main_panel;
    }
    return k >= 0 && k < np ? k : -1;
}

/* Keep the legends out of the corner a sweep frame's stamp takes. */
static void reserve_stamp(struct ctx *c)
{
    const struct plot *p = c->p;
    if (p->stamp && p->main_panel >= 0 && p->main_panel < c->np)
        vec_push(&c->taken, layout_corner_box(c->o, c->em, p->stamp, &c->fp[p->main_panel]));
}

/* The panel an animated figure's clock goes in, or -1. */
static int clock_of(const struct ctx *c)
{
    return c->o->animated && c->p->clock ? clock_panel(c->p, c->o, c->em, c->fp, c->np) : -1;
}

/* The clock's box: of the clock panel's four corners (0.4 em in), the
 * one whose box covers the fewest occupancy cells of curves and markers
 * (the whole path, which the trail will draw, a ball's radius wide), the
 * top-left first among equals; not the stamp's corner. Where each of
 * them covers some, a free corner of another panel that holds the box
 * (a small figure's trajectory panel is full; a neighbour's corner often
 * is not). The legends keep out of it. */
static void place_clock(struct ctx *c)
{
    int k0 = c->clock_k = clock_of(c);
    if (k0 < 0)
        return;
    char text[512];
    clock_widest(c->p, text, sizeof text);
    struct dlist_rect tl = layout_corner_box(c->o, c->em, text, &c->fp[k0]);
    double w = tl.x1 - tl.x0, h = tl.y1 - tl.y0, in = tl.x0 - c->fp[k0].left;
    unsigned best = UINT_MAX;
    for (int pass = 0; pass < 2 && best > 0; pass++)
        for (int k = pass ? 0 : k0; k < (pass ? c->np : k0 + 1) && best > 0; k++) {
            const struct layout_panel *f = &c->fp[k];
            const struct pstate *s = &c->ps[k];
            if (pass && (k == k0 || !s->has_occ || f->right - f->left < w + 2 * in ||
                         f->bottom - f->top < h + 2 * in))
                continue;
            for (int corner = 0; corner < 4; corner++) {
                if (corner == 0 && c->p->stamp && k == c->p->main_panel)
                    continue;
                double x0 = corner & 1 ? f->right - in - w : f->left + in;
                double y0 = corner & 2 ? f->bottom - in - h : f->top + in;
                struct dlist_rect b = {x0, y0, x0 + w, y0 + h};
                unsigned cost = s->has_occ ? occupancy_count(&s->occ, b) : 0;
                /* Another panel only for a free corner. */
                if (cost < best && (!pass || cost == 0)) {
                    best = cost;
                    c->clock_k = k;
                    c->clock_box = b;
                }
            }
        }
    vec_push(&c->taken, c->clock_box);
}

/* One attempt at the current level: grid, legends (which may reflow the
 * grid, or grow an axis for a legend's headroom), then the checks.
 * Returns 1 when the plots have room. */
static int plan_level(struct ctx *c)
{
    for (size_t i = 0; i < c->dropped.n; i++)
        free(c->dropped.v[i]);
    c->dropped.n = 0;
    c->use_info = c->p->info.n && c->level < CONCEDE_RESULTS_CELL;
    layout_header_fit(c);
    /* The grid is scored without the previous level's outside legends or
     * headroom. */
    for (int i = 0; i < c->np; i++) {
        c->ps[i].leg.where = LEG_NONE;
        memcpy(c->ps[i].b, c->ps[i].b0, sizeof c->ps[i].b);
    }
    double best;
    int cols = layout_choose_cols(c, &best), changed = 1;
    for (int iter = 0; iter < 8; iter++) {
        c->taken.n = 0;
        layout_arrange(c, cols);
        reserve_stamp(c);
        for (size_t k = 0; k < c->p->series.n; k++)
            layout_marker_picks(c, k, &c->marks[k]);
        layout_legend_texts(c);
        for (int i = 0; i < c->np; i++)
            layout_build_occupancy(c, i);
        place_clock(c);
        layout_fit_info(c);
        /* Annotations first: a legend keeps off them as off the data. */
        layout_place_annotations(c);
        if (!(changed = layout_place_legends(c)))
            break;
    }
    if (changed) {
        /* Still moving after eight rounds: the grid of the last decisions,
         * and the outside legends' boxes in it; only the last level takes
         * it (inside boxes may be those of the grid before). */
        layout_arrange(c, cols);
        for (int i = 0; i < c->np; i++)
            if (c->ps[i].leg.where == LEG_RIGHT || c->ps[i].leg.where == LEG_BELOW)
                c->ps[i].leg.box = layout_legend_outside_box(c, i);
        return c->level == CONCEDE_LAST && layout_plots_fit(c);
    }
    return layout_plots_fit(c);
}

/* How far the legends are from where they belong, though not asked to go
 * outside: 1 for each outside the plots, 2 for each with no place. */
static int legends_out(const struct ctx *c)
{
    int n = 0;
    for (int i = 0; i < c->np; i++) {
        const struct legend_box *L = &c->ps[i].leg;
        if (L->n && L->where != LEG_INSIDE && L->where != LEG_CELL)
            n += L->where == LEG_NONE ? 2 : 1;
    }
    return c->o->legend == LAYOUT_LEGEND_OFF || c->o->legend == LAYOUT_LEGEND_OUTSIDE ? 0 : n;
}

/* Whether a legend has no place at all. */
static int legends_unplaced(const struct ctx *c)
{
    for (int i = 0; i < c->np; i++)
        if (c->ps[i].leg.n && c->ps[i].leg.where == LEG_NONE && c->o->legend != LAYOUT_LEGEND_OFF &&
            c->level < CONCEDE_LEGEND && !c->legend_off)
            return 1;
    return 0;
}

/* The share of the figure that is data rectangles. */
static double plot_share(const struct ctx *c)
{
    double a = 0;
    for (int i = 0; i < c->np; i++)
        a += (double)(c->fp[i].right - c->fp[i].left) * (c->fp[i].bottom - c->fp[i].top);
    return a / (c->W * c->H);
}

/* Whether compact legend entries would say less: some entry has numbers
 * to leave out. */
static int compact_differs(const struct ctx *c)
{
    for (size_t e = 0; e < c->p->legend.n; e++) {
        char buf[640];
        layout_compact_text(c->p->legend.v[e].text, buf, sizeof buf);
        if (strcmp(buf, c->p->legend.v[e].text) != 0)
            return 1;
    }
    return 0;
}

/* plan_level, then, where a legend ended outside and took so much room
 * that the data keep less than half the figure (35% with several
 * panels), or had no place (also with legend = outside), the same with
 * compact legend entries, kept when it brings a legend inside or gives it
 * a place: the numbers stay in the annotations and summary.json. */
static int plan_level_data_first(struct ctx *c)
{
    c->compact = 0;
    int ok = plan_level(c), out = legends_out(c), unplaced = legends_unplaced(c);
    double want = c->np > 1 ? 0.35 : 0.5;
    if (ok && ((out && plot_share(c) < want) || unplaced) && compact_differs(c)) {
        c->compact = 1;
        int better = plan_level(c) && (unplaced ? !legends_unplaced(c) : legends_out(c) < out);
        if (!better) {
            c->compact = 0;
            ok = plan_level(c);
        }
    }
    /* A legend with no place is given up only at its own level. */
    return ok && !(legends_unplaced(c) && c->level < CONCEDE_LEGEND);
}

/* What a plan that fits left out, to compare two: the concessions made
 * beyond the Results box's cell, titles that did not fit, legends with no
 * place, thinned tick labels. */
static int plan_losses(const struct ctx *c)
{
    int n = c->level > CONCEDE_RESULTS_CELL ? (int)c->level - CONCEDE_RESULTS_CELL : 0;
    n += c->titles_dropped;
    for (int i = 0; i < c->np; i++) {
        const struct pstate *s = &c->ps[i];
        n += s->leg.n && s->leg.where == LEG_NONE && c->o->legend != LAYOUT_LEGEND_OFF;
        n += s->every_x > 1 || s->every_y > 1;
    }
    return n;
}

/* A plan that reached the legend's level, or gave up, because a legend
 * had no place anywhere, also gave up the title and axis labels, to no
 * avail when they were not what the legend lacked: the plan that gives up
 * the legend alone, and from the levels before `at` only what the figure
 * then still needs, where it leaves out less. Returns 1 when it is taken
 * (c holds it); else c->level is back at `at`, planned again unless it is
 * the last. */
static int plan_legend_alone(struct ctx *c, enum concession at)
{
    int losses = at < CONCEDE_LAST ? plan_losses(c) : INT_MAX;
    c->legend_off = 1;
    for (c->level = CONCEDE_NOTHING; c->level < at; c->level++)
        if (plan_level_data_first(c) && plan_losses(c) < losses)
            return 1;
    c->legend_off = 0;
    c->level = at;
    if (at < CONCEDE_LAST)
        plan_level_data_first(c);
    return 0;
}

/* Give up the least important elements, in the order of enum concession,
 * until the plots have room. A first plan that fits but has no room for
 * the Results box is weighed against the best plan without one (whose
 * free cell may hold the legends): the one that leaves out less wins,
 * then the larger plots.
 *
 * A plan that had to give up the legend is weighed against the plans
 * that give up the legend alone (plan_legend_alone).
 *
 * Why it ends: the levels are finite, tried at most twice, and each
 * plan_level is bounded (eight rounds of arrange and legends at most, each
 * arrange at most ARRANGE_PASSES_MAX passes). Within a level, an
 * outside legend stays outside once there, and headroom only grows, so
 * the legends' decisions move one way and settle; a level whose rounds
 * still move is taken only as the last resort. */
void layout_plan(struct ctx *c)
{
    int soft = -1;
    double soft_area = 0;
    for (c->level = CONCEDE_NOTHING; c->level < CONCEDE_LAST; c->level++) {
        if (!plan_level_data_first(c))
            continue;
        if (c->level == CONCEDE_NOTHING && c->use_info && !c->info_ok) {
            soft = plan_losses(c);
            soft_area = c->dw * c->dh;
            continue;
        }
        break;
    }
    if (soft < 0 && c->p->legend.n && c->o->legend != LAYOUT_LEGEND_OFF &&
        c->level >= CONCEDE_LEGEND && plan_legend_alone(c, c->level)) {
        /* the legend alone is left out, and what the figure still needs */
    } else if (soft >= 0 && (c->level == CONCEDE_LAST || soft < plan_losses(c) ||
                      (soft == plan_losses(c) && soft_area >= c->dw * c->dh))) {
        c->level = CONCEDE_NOTHING;
        plan_level_data_first(c);
    } else if (c->level == CONCEDE_LAST) {
        plan_level_data_first(c); /* the least that can be shown, as large as it goes */
    }
    if (!layout_plots_fit(c))
        layout_drop(c, "room for the plots");
    if (c->titles_dropped)
        layout_drop(c, "panel titles");
    if (c->titles_shortened)
        layout_drop(c, "the end of long panel titles");
    if (c->labels_cut)
        layout_drop(c, "words of long axis labels");
    if (c->p->info.n && !c->info_ok)
        layout_drop(c, "the Results box");
    for (int i = 0; i < c->np; i++)
        if (c->ps[i].leg.n && c->ps[i].leg.where == LEG_NONE && c->o->legend != LAYOUT_LEGEND_OFF)
            layout_drop(c, "the legend");
    for (int i = 0; i < c->np; i++) {
        const struct pstate *s = &c->ps[i];
        if (s->every_x > 1 || s->every_y > 1)
            layout_drop(c, "tick labels");
    }
    /* The annotations again, in the final grid, around what is taken:
     * where the grid settled they land where the legends avoided. */
    c->taken.n = 0;
    reserve_stamp(c);
    if (c->clock_k >= 0)
        vec_push(&c->taken, c->clock_box);
    for (int i = 0; i < c->np; i++)
        if (c->ps[i].leg.where == LEG_INSIDE || c->ps[i].leg.where == LEG_CELL)
            vec_push(&c->taken, c->ps[i].leg.box);
    layout_place_annotations(c);
}

/* Whether p at W x H leaves nothing out; its occupancy grid has as many
 * cells as at the given size, so a trial at 5x costs what one at 1x does. */
static int fits_at(const struct plot *p, const struct layout_opts *o, int W, int H)
{
    struct layout_report scratch;
    memset(&scratch, 0, sizeof scratch);
    struct ctx c;
    ctx_init(&c, p, o, W, H, &scratch);
    c.occupancy_scale = fmax(1, fmin((double)W / o->width, (double)H / o->height));
    layout_plan(&c);
    int ok = c.dropped.n == 0;
    ctx_free(&c);
    return ok;
}

/* Which sides smallest_fit may grow. */
enum grow { GROW_HEIGHT = 1, GROW_WIDTH = 2, GROW_BOTH = 3 };

/* The figure's size at step k of 10%: the sides in `which` grown by 1.1^k. */
static void grown(const struct layout_opts *o, enum grow which, int k, int *w, int *h)
{
    double f = pow(1.1, k);
    *w = which & GROW_WIDTH ? (int)ceil(o->width * f) : o->width;
    *h = which & GROW_HEIGHT ? (int)ceil(o->height * f) : o->height;
}

/* The smallest size, in steps of 10% of the given sides in `which`, at
 * which nothing is left out: found by bisection over the steps up to
 * 8192 px (a larger figure only has more room), six layouts instead of up
 * to forty. *w = 0 when none fits. */
static void smallest_fit(const struct plot *p, const struct layout_opts *o, enum grow which,
                         int *w, int *h)
{
    int hi = 0, gw, gh;
    for (int k = 1; k <= 40; k++) {
        grown(o, which, k, &gw, &gh);
        if (gw > 8192 || gh > 8192)
            break;
        hi = k;
    }
    *w = *h = 0;
    grown(o, which, hi, &gw, &gh);
    if (!hi || !fits_at(p, o, gw, gh))
        return;
    int lo = 0; /* lo does not fit (the given size), hi does */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        grown(o, which, mid, &gw, &gh);
        if (fits_at(p, o, gw, gh))
            hi = mid;
        else
            lo = mid;
    }
    grown(o, which, hi, w, h);
}

/* "85x73 mm (1004x862 px)" of a size at o's dpi, after `lead`. */
static size_t put_size(char *buf, size_t n, const char *lead, const struct layout_opts *o, int w,
                       int h)
{
    int k = snprintf(buf, n, "%s%.0fx%.0f mm (%dx%d px)", lead, w / o->dpi * 25.4,
                     h / o->dpi * 25.4, w, h);
    return k > 0 ? (size_t)k : 0;
}

/* The warning of a plan that left something out: what, and the smallest
 * size that holds everything at the figure's own width (a column's), at
 * its own height, or, where neither side alone is enough, both grown. */
static void warn_dropped(const struct ctx *c, const struct plot *p, const struct layout_opts *o)
{
    char what[512] = "";
    size_t len = 0;
    for (size_t i = 0; i < c->dropped.n; i++)
        len += (size_t)snprintf(what + len, len < sizeof what ? sizeof what - len : 0, "%s%s",
                                i == 0 ? "" : i + 1 == c->dropped.n ? " and " : ", ",
                                c->dropped.v[i]);
    int w, h;
    char fits[320];
    size_t n = 0;
    smallest_fit(p, o, GROW_HEIGHT, &w, &h);
    if (w)
        n += put_size(fits + n, sizeof fits - n, "at this width ", o, w, h);
    smallest_fit(p, o, GROW_WIDTH, &w, &h);
    if (w && n < sizeof fits)
        n += put_size(fits + n, sizeof fits - n, n ? ", at this height " : "at this height ",
                      o, w, h);
    if (!n) {
        smallest_fit(p, o, GROW_BOTH, &w, &h);
        if (w)
            n += put_size(fits, sizeof fits, "", o, w, h);
    }
    if (n && n < sizeof fits)
        snprintf(fits + n, sizeof fits - n, " fits");
    else if (!n)
        snprintf(fits, sizeof fits, "a smaller font_size would help");
    char msg[900];
    snprintf(msg, sizeof msg, "%dx%d px is too small for this figure at %g pt: left out %s; %s",
             o->width, o->height, o->font_pt, what, fits);
    vec_push(&c->rep->warnings, mem_strdup(msg));
}

/* Draw the planned figure into dl (initialised here). */
static void draw(struct ctx *c, struct dlist *dl)
{
    const struct plot *p = c->p;
    const struct layout_opts *o = c->o;
    dlist_init(dl, o->width, o->height, layout_white);
    c->dl = dl;
    for (int i = 0; i < c->np; i++) {
        if (o->grid)
            layout_draw_grid(c, i);
        layout_draw_spheres(c, i);
        layout_draw_fills(c, i);
        layout_draw_backdrops(c, i);
        layout_draw_series(c, i);
        layout_draw_arrows(c, i);
        layout_draw_points(c, i);
        layout_draw_frame(c, i);
        layout_draw_colorbar(c, i);
    }
    for (int i = 0; i < c->np; i++)
        layout_draw_legend(c, i);
    layout_draw_annotations(c);
    layout_draw_header(c);
    layout_draw_info(c);
    layout_draw_arrow_labels(c);
    if (p->stamp && p->main_panel >= 0 && p->main_panel < c->np)
        layout_corner_text(o, c->em, p->stamp, &c->fp[p->main_panel], dl);
}

/* Add the files of the faces dl's texts draw from to rep->fonts. */
static void fonts_used(const struct dlist *dl, struct layout_report *rep)
{
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        if (it->kind != DLIST_TEXT)
            continue;
        struct font_run run;
        font_shape(it->u.text.font, it->u.text.size, it->u.text.utf8, &run);
        for (unsigned k = 0; k < FONT_FACES_MAX; k++) {
            if (!(run.faces & 1u << k))
                continue;
            const char *path = font_path(it->u.text.font, k);
            size_t j = 0;
            while (j < rep->fonts.n && strcmp(rep->fonts.v[j], path) != 0)
                j++;
            if (j == rep->fonts.n)
                vec_push(&rep->fonts, mem_strdup(path));
        }
        font_run_free(&run);
    }
}

int layout_figure(const struct plot *p, const struct layout_opts *o, struct dlist *dl,
               struct layout_report *rep, struct ap_err *err)
{
    memset(rep, 0, sizeof *rep);
    if (p->panels.n == 0)
        return err_fail(err, "internal: a figure without panels");
    if (!(o->font_pt > 0) || !(o->dpi > 0))
        return err_fail(err, "internal: font size and dpi must be positive");
    struct ctx c;
    ctx_init(&c, p, o, o->width, o->height, rep);
    layout_arrow_warnings(p, rep);
    int ap = layout_arrow_panel(p);
    if (ap >= 0 && ap < c.np) {
        /* Arrows: their scales from the plot's size in a first plan (its
         * legend says the estimate's values; the real one may differ). */
        struct layout_report scratch;
        memset(&scratch, 0, sizeof scratch);
        struct ctx t;
        ctx_init(&t, p, o, o->width, o->height, &scratch);
        layout_plan(&t);
        double wh[2] = {t.fp[ap].right - t.fp[ap].left, t.fp[ap].bottom - t.fp[ap].top};
        layout_arrow_scales(&c, wh);
        /* ... and the axes hold their tips, as the first plan maps them. */
        for (int i = 0; i < c.np; i++) {
            struct pstate *s = &c.ps[i];
            if (p->panels.v[i].exact_x || p->panels.v[i].exact_y || p->panels.v[i].bare)
                continue;
            layout_arrow_extent(&c, i, &t.fp[i], s->b0);
            memcpy(s->b, s->b0, sizeof s->b);
            ticks_extended(s->b[0], s->b[1], 6, &s->tx);
            ticks_extended(s->b[2], s->b[3], 5, &s->ty);
        }
        ctx_free(&t);
        layout_report_free(&scratch);
    }
    layout_plan(&c);
    rep->font_px = c.em;
    rep->style_px = c.sp;
    rep->clock_panel = c.clock_k;
    rep->clock_box = c.clock_box;
    if (dl) {
        draw(&c, dl);
        fonts_used(dl, rep);
        for (size_t i = 0; i < rep->reveals.n; i++)
            fonts_used(&rep->reveals.v[i].dl, rep);
    }
    for (int i = 0; i < c.np; i++)
        vec_push(&rep->panels, c.fp[i]);
    if (c.dropped.n)
        warn_dropped(&c, p, o);
    if (c.corner_unmet) {
        static const char *const words[] = {LAYOUT_LEGEND_WORDS_LIST};
        char msg[300];
        snprintf(msg, sizeof msg, "legend = %s: no room there free of the data (the y "
                 "axis is fixed, or the legend would take more than half of it); placed as "
                 "legend = auto places it", words[o->legend]);
        vec_push(&rep->warnings, mem_strdup(msg));
    }
    ctx_free(&c);
    return 0;
}

void layout_report_free(struct layout_report *rep)
{
    for (size_t i = 0; i < rep->legend.n; i++)
        free(rep->legend.v[i]);
    for (size_t i = 0; i < rep->series.n; i++) {
        free(rep->series.v[i].name);
        free(rep->series.v[i].marker_at);
        free(rep->series.v[i].time_marks);
    }
    for (size_t i = 0; i < rep->arrows.n; i++)
        free(rep->arrows.v[i].series);
    vec_free(&rep->arrows);
    for (size_t i = 0; i < rep->texts.n; i++)
        free(rep->texts.v[i].text);
    for (size_t i = 0; i < rep->warnings.n; i++)
        free(rep->warnings.v[i]);
    for (size_t i = 0; i < rep->fonts.n; i++)
        free(rep->fonts.v[i]);
    vec_free(&rep->fonts);
    vec_free(&rep->panels);
    vec_free(&rep->legend);
    vec_free(&rep->series);
    vec_free(&rep->texts);
    vec_free(&rep->warnings);
    vec_free(&rep->marks);
    for (size_t i = 0; i < rep->reveals.n; i++)
        dlist_free(&rep->reveals.v[i].dl);
    vec_free(&rep->reveals);
}
