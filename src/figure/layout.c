/* Figure layout: a constrained layout, from a plot in data units to a
 * display list in pixels.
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
#include "figure/layout.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure/colormap.h"
#include "figure/occupancy.h"
#include "figure/ticks.h"
#include "text/font.h"

/* Text sizes and spacing in ems of the base font. */
#define EM_TITLE 1.3
#define EM_LABEL 1.1
#define EM_PANEL_TITLE 1.1
#define EM_ANNOT 0.95
#define EM_NOTE 1.0
#define EM_MIN_TEXT 0.75   /* titles and notes shrink no further */
#define EM_PAD 0.6         /* outer margin */
#define EM_TICK_LEN 0.35
#define EM_TICK_PAD 0.3
#define EM_LABEL_PAD 0.45
#define EM_GAP_X 1.0       /* between grid columns, beyond their gutters */
#define EM_GAP_Y 0.7
#define EM_TITLE_GAP 0.45
#define EM_INSET 0.4       /* legend and annotations keep this far inside the frame */
#define EM_MIN_W 3.0       /* the smallest useful data rectangle */
#define EM_MIN_H 2.0

/* plot_style sizes are points at this base size, and scale with the font:
 * at 11.5 pt a figure looks as apogee 0.1 drew it. */
#define STYLE_BASE_PT 11.5
#define PT_GRID 0.7
#define PT_FRAME 0.9
#define PT_LEADER 0.6
#define PT_BALL 5.5    /* radius of an animation's moving ball */
#define FAINT 0.22f    /* opacity of a path still to be travelled */
#define MAX_LINES 3

static const struct rgba ink = {0.13f, 0.13f, 0.13f, 1.0f};
static const struct rgba grid_ink = {0.0f, 0.0f, 0.0f, 0.11f};
static const struct rgba leader_ink = {0.35f, 0.35f, 0.35f, 1.0f};
static const struct rgba white = {1, 1, 1, 1};

const char *fig_text_role_name(enum fig_text_role r)
{
    static const char *const names[] = {"title", "panel_title", "tick", "axis_label",
                                        "legend", "annotation", "note", "info"};
    return names[r];
}

/* A text wrapped onto lines at one size. */
struct lines {
    char *line[MAX_LINES];
    int n;
    double size; /* px */
    int w, h;    /* widest line, total height, px */
};

enum legend_where { LEG_NONE, LEG_INSIDE, LEG_RIGHT, LEG_BELOW, LEG_CELL };

struct legend_box {
    int n, ncol;
    double size, row, sample, gap, padx, pady, colgap;
    double colw[16];
    double w, h;
    enum legend_where where;
    struct dl_rect box;
};

/* Everything layout works out about one panel. */
struct pstate {
    double b[4];           /* data bounds, y with headroom */
    int fixed_x, fixed_y;  /* user limits */
    double lim[4];
    struct ticks tx, ty;
    int every_x, every_y;  /* label every n-th tick */
    double x0, x1, y0, y1; /* axis ranges */
    const char *xsrc, *ysrc; /* axis labels as the plot (or user) gives them */
    char xlabel[600], ylabel[600];
    double xl_size, yl_size; /* their font, px: smaller when the cell is narrow */
    int show_xlabel, show_ylabel;
    int x_scale_only, y_scale_only; /* the label is left out but for its ×10ⁿ */
    struct lines title;
    int row, col;
    double gl, gr, gt, gb;  /* gutters the panel needs, px */
    double gr_base, gb_base; /* the same without an outside legend */
    double cb_x;             /* a colour bar's left edge, from the data's right edge */
    struct legend_box leg;
    struct occupancy occ;
    int has_occ;
    double occ_key[9];     /* what occ was built for: rectangle, ranges, strides */
};

struct ctx {
    const struct plot *p;
    const struct fig_opts *o;
    struct dlist *dl;        /* NULL while planning */
    struct fig_report *rep;
    double W, H;
    double px;               /* pixels per point */
    double em, sp;           /* base font, px; px per plot_style point */
    double fs_title, fs_label, fs_ptitle, fs_tick, fs_legend, fs_annot, fs_note;
    int cap_tick;
    int np;
    struct pstate *ps;
    struct fig_panel *fp;    /* the rectangles, as reported */
    int cols, rows, info_cell;
    /* How much was given up to make room: 0 nothing; 1 the info box's cell;
     * 2 also the panel titles; 3 also the title's line of inputs; 4 the
     * whole title; 5 the axis labels; 6 the legend. */
    int level;
    int use_info;
    int titles_dropped;      /* the last arrange had no room for a panel title */
    struct lines title, subtitle, note;
    double header_h;
    double footer_h;         /* legends below the grid */
    double *colL, *colR, *rowT, *rowB, dw, dh;
    double fs_info;
    int info_ok;
    AP_VEC(char *) info_lines; /* the info box's lines as drawn: long ones wrapped */
    char **legend_text;      /* per legend entry, as drawn */
    size_t *stride;          /* per series: markers every stride-th point, 0 none */
    AP_VEC(struct dl_rect) taken;
    AP_VEC(struct dl_rect) ann_box;   /* per annotated point, if placed */
    AP_VEC(int) ann_ok;
    AP_VEC(char *) dropped;  /* what was left out */
    int clock_k;             /* an animation's clock: its panel (-1 none) and box */
    struct dl_rect clock_box;
    double occ_scale;        /* the occupancy grid's cells, in em / 6 (1; larger for the
                              * trial layouts of smallest_fit, which need no finer grid
                              * than the figure's own) */
};

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Data to pixel coordinates within a laid-out panel. */
static struct dl_point fig_map(const struct fig_panel *pn, double x, double y)
{
    struct dl_point q;
    q.x = pn->left + (x - pn->x0) / (pn->x1 - pn->x0) * (pn->right - pn->left);
    q.y = pn->bottom - (y - pn->y0) / (pn->y1 - pn->y0) * (pn->bottom - pn->top);
    return q;
}

/* The finite points of a series mapped to pixels (*m of them; caller frees):
 * what is drawn, what markers are spaced along, what legends avoid. */
static struct dl_point *map_series(const struct fig_panel *f, const struct plot_series *s,
                                   size_t *m)
{
    struct dl_point *q = ap_malloc((s->n ? s->n : 1) * sizeof *q);
    *m = 0;
    for (size_t j = 0; j < s->n; j++)
        if (isfinite(s->x[j]) && isfinite(s->y[j]))
            q[(*m)++] = fig_map(f, s->x[j], s->y[j]);
    return q;
}

static void drop(struct ctx *c, const char *what)
{
    for (size_t i = 0; i < c->dropped.n; i++)
        if (strcmp(c->dropped.v[i], what) == 0)
            return;
    ap_vec_push(&c->dropped, ap_strdup(what));
}

/* ---- text ---- */

/* Ink box of s at size with its baseline starting at (x, y). */
static struct dl_rect ink_box(struct ctx *c, double size, const char *s, int x, int y,
                              int vertical, int *width)
{
    struct text_run r;
    text_shape(c->o->font, size, s, &r);
    text_run_free(&r);
    if (width)
        *width = r.width;
    if (r.ink_right <= r.ink_left) /* no ink: a zero box at the pen */
        return (struct dl_rect){x, y, x, y};
    if (!vertical)
        return (struct dl_rect){x + r.ink_left, y + r.ink_top, x + r.ink_right,
                                y + r.ink_bottom};
    /* Reading upwards: run (u, v) goes to image (x + v, y - u). */
    return (struct dl_rect){x + r.ink_top, y - r.ink_right, x + r.ink_bottom, y - r.ink_left};
}

static void drop(struct ctx *c, const char *what);

/* Draw s with its baseline starting at (bx, by) and record it, unless its
 * ink would leave the image (2 px margin) or overlap a text already drawn:
 * the last guard of "nothing clipped, nothing overlaps", for sizes where
 * even the least figure does not fit. */
static int emit_text(struct ctx *c, double size, const char *s, int bx, int by, int vertical,
                     struct rgba color, enum fig_text_role role)
{
    if (!c->dl)
        return 0;
    struct dl_rect b = ink_box(c, size, s, bx, by, vertical, NULL);
    if (b.x1 <= b.x0)
        return 0;
    int box[4] = {(int)floor(b.x0), (int)floor(b.y0), (int)ceil(b.x1), (int)ceil(b.y1)};
    int fits = box[0] >= 2 && box[1] >= 2 && box[2] <= c->W - 2 && box[3] <= c->H - 2;
    for (size_t i = 0; fits && i < c->rep->texts.n; i++) {
        const int *o = c->rep->texts.v[i].box;
        fits = !(box[0] < o[2] && o[0] < box[2] && box[1] < o[3] && o[1] < box[3]);
    }
    if (!fits) {
        drop(c, "texts that did not fit");
        return 0;
    }
    dl_text(c->dl, c->o->font, size, s, bx, by, vertical, color);
    struct fig_text t = {ap_strdup(s), role, {box[0], box[1], box[2], box[3]}};
    ap_vec_push(&c->rep->texts, t);
    return 1;
}

/* Draw s with its anchor at (x, y): halign 0 left, 0.5 centre, 1 right; y
 * is the baseline, or the middle of the capitals when vcentre. Returns the
 * ink box. */
static struct dl_rect put_text(struct ctx *c, double size, const char *s, double x, double y,
                               double halign, int vcentre, struct rgba color,
                               enum fig_text_role role)
{
    int w = text_width(c->o->font, size, s);
    int cap = text_cap_height(c->o->font, size);
    int bx = (int)lround(x - halign * w);
    int by = (int)lround(vcentre ? y + cap / 2.0 : y);
    struct dl_rect b = ink_box(c, size, s, bx, by, 0, NULL);
    emit_text(c, size, s, bx, by, 0, color, role);
    return b;
}

static int line_height(struct ctx *c, double size)
{
    int a, d;
    text_metrics(c->o->font, size, &a, &d);
    return a + d;
}

static void lines_free(struct lines *l)
{
    for (int i = 0; i < l->n; i++)
        free(l->line[i]);
    memset(l, 0, sizeof *l);
}

/* Greedy word wrap of s into at most max lines of width <= wmax at size;
 * a break after the title's em dash drops the dash. Returns 1 if it fits. */
static int wrap(struct ctx *c, const char *s, double size, double wmax, int max,
                int by_commas, struct lines *out)
{
    lines_free(out);
    out->size = size;
    if (max >= 1 && text_width(c->o->font, size, s) <= wmax) {
        out->line[out->n++] = ap_strdup(s);
        out->w = text_width(c->o->font, size, s);
        out->h = line_height(c, size);
        return 1;
    }
    const char *dash = strstr(s, "  \xE2\x80\x94  ");
    char *buf = ap_strdup(s);
    char *words[256];
    int nw = 0;
    /* A list of inputs ("u = 20 m/s, θ = 30°, ...") breaks only after its
     * commas, so no "key = value unit" is split; other text at spaces. */
    if (by_commas && !dash) {
        for (char *t = buf; t && *t && nw < 256;) {
            words[nw++] = t;
            char *cm = strstr(t, ", ");
            if (cm) {
                cm[1] = 0;
                t = cm + 2;
            } else {
                t = NULL;
            }
        }
    } else {
        for (char *t = strtok(buf, " "); t && nw < 256; t = strtok(NULL, " "))
            words[nw++] = t;
    }
    int fits = 1, i = 0;
    if (dash && text_width(c->o->font, size, s) > wmax) {
        /* "Task N: title" on a line of its own, the inputs after it. */
        out->line[out->n++] = ap_strdup("");
        size_t head = (size_t)(dash - s);
        free(out->line[0]);
        out->line[0] = ap_malloc(head + 1);
        memcpy(out->line[0], s, head);
        out->line[0][head] = 0;
        if (text_width(c->o->font, size, out->line[0]) > wmax)
            fits = 0;
        while (i < nw && strcmp(words[i], "\xE2\x80\x94") != 0)
            i++;
        i++;
    }
    char cur[2048];
    while (i < nw) {
        cur[0] = 0;
        int k = 0;
        while (i < nw) {
            char next[2048];
            snprintf(next, sizeof next, "%s%s%s", cur, *cur ? " " : "", words[i]);
            if (k > 0 && text_width(c->o->font, size, next) > wmax)
                break;
            snprintf(cur, sizeof cur, "%s", next);
            i++;
            k++;
        }
        if (text_width(c->o->font, size, cur) > wmax)
            fits = 0;
        if (out->n == max) {
            fits = 0;
            break;
        }
        out->line[out->n++] = ap_strdup(cur);
    }
    free(buf);
    out->w = 0;
    for (int k = 0; k < out->n; k++) {
        int w = text_width(c->o->font, size, out->line[k]);
        out->w = w > out->w ? w : out->w;
    }
    out->h = out->n * line_height(c, size);
    return fits && out->n > 0;
}

/* Wrap s to wmax in at most max lines, shrinking from size to min_size
 * when it does not fit. Returns 1 if it fits; otherwise out holds nothing. */
static int fit_text(struct ctx *c, const char *s, double size, double min_size, double wmax,
                    int max, struct lines *out)
{
    for (double sz = size; sz >= min_size - 1e-9; sz *= 0.93)
        for (int n = 1; n <= max; n++)
            for (int commas = strstr(s, ", ") != NULL; commas >= 0; commas--)
                if (wrap(c, s, sz, wmax, n, commas, out))
                    return 1;
    lines_free(out);
    return 0;
}

/* ---- data ranges and ticks ---- */

static void data_bounds(const struct plot *p, int panel, double b[4])
{
    plot_bounds(p, panel, b);
    const struct plot_panel *pn = &p->panels.v[panel];
    for (int a = 0; a < 4; a += 2)
        if (b[a] > b[a + 1]) { /* no data at all */
            b[a] = 0;
            b[a + 1] = 1;
        }
    /* Headroom of 3% above and below the data, except at 0: the ground and
     * the launch line are physical limits, and an axis reads best from
     * there; none on an exact axis. The x axis ends at the first nice tick
     * at or beyond the data. */
    double r = b[3] - b[2];
    if (r > 0 && !pn->exact_y) {
        if (b[2] != 0)
            b[2] -= 0.03 * r;
        if (b[3] != 0)
            b[3] += 0.03 * r;
    }
}

/* The widest tick label of t, px, and the labels' cap height. */
static int max_label_width(struct ctx *c, const struct ticks *t, int every)
{
    int w = 0;
    char buf[96];
    for (int i = 0; i < t->n; i += every) {
        ticks_label(t, i, buf, sizeof buf);
        int tw = text_width(c->o->font, c->fs_tick, buf);
        w = tw > w ? tw : w;
    }
    return w;
}

static void axis_ticks(int fixed, int exact, int degrees, const double *lim, double lo,
                       double hi, int m, struct ticks *t)
{
    if (fixed)
        ticks_within(lim[0], lim[1], m, t);
    else if (!exact || ticks_exact(lo, hi, m, degrees, t))
        ticks_extended(lo, hi, m, t);
}

/* Ticks for a data rectangle of len px: the most that fit the measured
 * labels (x: widths side by side, y: cap heights), from a density of one
 * tick per 5.5 ems (x) or 3.2 ems (y) and at most 9, about what matplotlib
 * shows. */
static void fit_ticks(struct ctx *c, struct pstate *s, int axis, double len)
{
    int fixed = axis ? s->fixed_y : s->fixed_x;
    const struct plot_panel *pn = &c->p->panels.v[s - c->ps];
    int exact = (axis ? pn->exact_y : pn->exact_x) && !fixed;
    const double *lim = axis ? s->lim + 2 : s->lim;
    double lo = axis ? s->b[2] : s->b[0], hi = axis ? s->b[3] : s->b[1];
    struct ticks *t = axis ? &s->ty : &s->tx;
    int *every = axis ? &s->every_y : &s->every_x;
    int m = clampi((int)floor(len / (c->em * (axis ? 3.2 : 5.5))) + 1, 2, 9);
    double need = 0;
    for (; m >= 2; m--) {
        axis_ticks(fixed, exact, pn->degrees, lim, lo, hi, m, t);
        double span = fixed ? lim[1] - lim[0] : t->hi - t->lo;
        double spacing = t->n > 1 ? len * t->step / span : len;
        need = axis ? c->cap_tick + 0.35 * c->em : max_label_width(c, t, 1) + 0.7 * c->em;
        if ((spacing >= need && t->n <= m + 2) || m == 2) {
            *every = spacing >= need ? 1 : (int)ceil(need / fmax(spacing, 1e-9));
            break;
        }
    }
    if (!fixed && !exact) {
        /* On a short axis Wilkinson's search can jump from too many ticks
         * to two, or to a range far wider than the data (0..2000 for data
         * to 1181): the finest plain step (1, 2, 2.5 or 5 x 10^z) whose
         * labels fit wins when it spans at least 10% less. */
        static const double q[] = {1, 2, 2.5, 5};
        double span = hi - lo, z = floor(log10(span > 0 ? span / 12 : 1));
        for (int k = 0; k < 12; k++) {
            double step = q[k % 4] * pow(10, z + k / 4);
            if (span / step > 12)
                continue; /* too many ticks: do not even format them */
            struct ticks cand;
            ticks_step(lo, hi, step, &cand);
            if (cand.n < 3)
                break;
            double spacing = len * cand.step / (cand.hi - cand.lo);
            double nd = axis ? c->cap_tick + 0.35 * c->em
                             : max_label_width(c, &cand, 1) + 0.7 * c->em;
            if (spacing >= nd && cand.n <= 12) {
                if (t->n < 3 || *every > 1 || cand.hi - cand.lo < 0.9 * (t->hi - t->lo)) {
                    *t = cand;
                    *every = 1;
                }
                break;
            }
        }
    }
    if (*every > t->n)
        *every = t->n;
    double a0 = fixed ? lim[0] : t->lo, a1 = fixed ? lim[1] : t->hi;
    if (axis) {
        s->y0 = a0;
        s->y1 = a1;
    } else {
        s->x0 = a0;
        s->x1 = a1;
    }
}

static int tick_labelled(const struct ticks *t, int every, int i)
{
    (void)t;
    return i % every == 0;
}

/* ---- the grid of panels ---- */

static int panel_line_height(struct ctx *c)
{
    return line_height(c, c->fs_label);
}

/* Ticks of a colour bar len px tall. */
static void colorbar_ticks(struct ctx *c, double len, struct ticks *t)
{
    const struct plot_colorbar *b = &c->p->colorbar;
    int m = clampi((int)floor(len / (c->em * 3.2)) + 1, 2, 6);
    ticks_within(b->lo, b->hi, m, t);
}

static int has_colorbar(const struct ctx *c, int i)
{
    const struct plot_colorbar *b = &c->p->colorbar;
    return b->label && b->panel == i && b->hi > b->lo;
}

/* The room a colour bar takes right of panel i's data: a gap, the bar,
 * ticks and their widest labels (of any count it may get), its label. */
static double colorbar_room(struct ctx *c, int i)
{
    if (!has_colorbar(c, i))
        return 0;
    double w = 0;
    for (int m = 2; m <= 6; m++) {
        struct ticks t;
        ticks_within(c->p->colorbar.lo, c->p->colorbar.hi, m, &t);
        w = fmax(w, max_label_width(c, &t, 1));
    }
    return c->em * (0.9 + 0.9 + EM_TICK_LEN + EM_TICK_PAD + EM_LABEL_PAD) + w +
           panel_line_height(c);
}

/* The gutters panel i needs around its data rectangle. */
static void panel_gutters(struct ctx *c, int i)
{
    struct pstate *s = &c->ps[i];
    if (c->p->panels.v[i].bare) {
        /* No ticks or labels: room for the title only. */
        s->gl = s->gr = s->gb = 2;
        s->gt = s->title.n ? s->title.h + c->em * 0.35 : 2;
        s->gr_base = s->gr;
        s->gb_base = s->gb;
        if (s->leg.where == LEG_RIGHT)
            s->gr += c->em * 0.6 + s->leg.w;
        return;
    }
    double ticks = c->em * (EM_TICK_LEN + EM_TICK_PAD);
    char buf[96];
    s->gl = ticks + max_label_width(c, &s->ty, s->every_y);
    if (s->show_ylabel)
        s->gl += c->em * EM_LABEL_PAD + panel_line_height(c);
    /* The first and last x labels hang half out of the rectangle. */
    ticks_label(&s->tx, 0, buf, sizeof buf);
    double half0 = text_width(c->o->font, c->fs_tick, buf) / 2.0;
    ticks_label(&s->tx, s->tx.n - 1, buf, sizeof buf);
    double half1 = text_width(c->o->font, c->fs_tick, buf) / 2.0;
    int last_labelled = tick_labelled(&s->tx, s->every_x, s->tx.n - 1);
    s->gl = fmax(s->gl, half0 + 1);
    s->gb = ticks + c->cap_tick + 0.25 * c->em;
    if (s->show_xlabel)
        s->gb += c->em * EM_LABEL_PAD + panel_line_height(c);
    s->gr = fmax(last_labelled ? half1 : 0, c->cap_tick * 0.5) + 1;
    s->gt = c->cap_tick * 0.5 + 2;
    if (s->title.n)
        s->gt = fmax(s->gt, s->title.h + c->em * 0.35);
    s->cb_x = s->gr + c->em * 0.9;
    s->gr += colorbar_room(c, i);
    s->gr_base = s->gr;
    s->gb_base = s->gb;
    if (s->leg.where == LEG_RIGHT)
        s->gr += c->em * 0.6 + s->leg.w;
}

/* The title, and the default title's inputs ("Task N: name  —  u = ...")
 * as a line of their own at the base size. */
static void header_fit(struct ctx *c)
{
    double wmax = c->W - 2 * c->em * EM_PAD;
    c->header_h = 0;
    lines_free(&c->title);
    lines_free(&c->subtitle);
    lines_free(&c->note);
    const char *t = c->p->title;
    const char *dash = t ? strstr(t, "  \xE2\x80\x94  ") : NULL;
    if (t && c->level < 4) {
        char *head = ap_strdup(t);
        if (dash && text_width(c->o->font, c->fs_title, t) > wmax)
            head[dash - t] = 0;
        else
            dash = NULL;
        if (!fit_text(c, head, c->fs_title, c->em * EM_MIN_TEXT, wmax, 2, &c->title))
            drop(c, "the title");
        else
            c->header_h += c->title.h;
        free(head);
        if (dash && c->level < 3) {
            const char *rest = dash + strlen("  \xE2\x80\x94  ");
            if (fit_text(c, rest, c->em, c->em * EM_MIN_TEXT, wmax, 2, &c->subtitle))
                c->header_h += c->subtitle.h + c->em * 0.1;
            else
                drop(c, "the title's inputs");
        } else if (dash) {
            drop(c, "the title's inputs");
        }
        if (c->title.n)
            c->header_h += c->em * EM_TITLE_GAP;
    } else if (t) {
        drop(c, "the title");
    }
    if (c->p->note) {
        if (!fit_text(c, c->p->note, c->fs_note, c->em * EM_MIN_TEXT, wmax, MAX_LINES,
                      &c->note))
            drop(c, "the note");
        else
            c->header_h += c->note.h + c->em * EM_TITLE_GAP;
    }
}

/* Whether an axis's tick labels will carry an offset or a power of ten
 * (which only its label shows), judged from its range before the ticks are
 * fitted. */
static int axis_scaled(const struct pstate *s, int axis)
{
    const double *r = axis ? ((s->fixed_y ? s->lim : s->b) + 2) : (s->fixed_x ? s->lim : s->b);
    struct ticks t;
    if ((axis ? s->fixed_y : s->fixed_x))
        ticks_within(r[0], r[1], 5, &t);
    else
        ticks_extended(r[0], r[1], 5, &t);
    return t.offset != 0 || t.exp10 != 0;
}

/* Which panels show their axis labels: a label is shared with the panel
 * below (x) or to the left (y) when both have the same label and range.
 * When the size leaves labels out, an axis whose ticks are scaled keeps
 * the scale alone, "(×10⁻¹² m)": without it the numbers would be wrong. */
static void share_labels(struct ctx *c)
{
    int dropped = 0, kept_scale = 0;
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        s->x_scale_only = s->xsrc && c->level >= 5 && axis_scaled(s, 0);
        s->y_scale_only = s->ysrc && c->level >= 5 && axis_scaled(s, 1);
        s->show_xlabel = s->xsrc != NULL && (c->level < 5 || s->x_scale_only);
        s->show_ylabel = s->ysrc != NULL && (c->level < 5 || s->y_scale_only);
        if (c->p->panels.v[i].bare)
            s->show_xlabel = s->show_ylabel = 0;
        dropped |= (s->xsrc || s->ysrc) && c->level >= 5;
        kept_scale |= s->x_scale_only || s->y_scale_only;
        for (int j = 0; j < c->np; j++) {
            const struct pstate *o = &c->ps[j];
            if (s->xsrc && o->xsrc && o->col == s->col && o->row == s->row + 1 &&
                strcmp(o->xsrc, s->xsrc) == 0 && o->b[0] == s->b[0] && o->b[1] == s->b[1] &&
                !s->fixed_x && !o->fixed_x)
                s->show_xlabel = 0;
            if (s->ysrc && o->ysrc && o->row == s->row && o->col == s->col - 1 &&
                strcmp(o->ysrc, s->ysrc) == 0 && o->b[2] == s->b[2] && o->b[3] == s->b[3] &&
                !s->fixed_y && !o->fixed_y)
                s->show_ylabel = 0;
        }
    }
    if (dropped)
        drop(c, kept_scale ? "axis labels (but their scale)" : "axis labels");
}

static struct dl_rect cell_rect(const struct ctx *c, int row, int col);

/* An axis label with its ticks' scale; with scale_only just the scale and
 * unit, "(×10⁻¹² m)" (empty when the ticks need none). */
static void axis_label(const struct ticks *t, const char *src, int scale_only, char *buf,
                       size_t n)
{
    if (!src)
        src = "";
    if (scale_only) {
        const char *open = strrchr(src, '(');
        size_t len = strlen(src);
        src = open && len && src[len - 1] == ')' ? open : "";
        if (!t->offset && !t->exp10) {
            buf[0] = 0;
            return;
        }
    }
    ticks_axis_label(t, src, buf, n);
    size_t lead = strspn(buf, " ");
    memmove(buf, buf + lead, strlen(buf + lead) + 1);
}

/* Where panel i's axis labels may run: the x label along the bottom band,
 * right of the y label's column; the y label up the left band, above the
 * x label's line. Both stay inside the panel's cell. */
static void label_rooms(struct ctx *c, int i, struct dl_rect *xr, struct dl_rect *yr)
{
    const struct pstate *s = &c->ps[i];
    const struct fig_panel *f = &c->fp[i];
    struct dl_rect cell = cell_rect(c, s->row, s->col);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    double xl_top = f->bottom + tl + tp + c->cap_tick + 0.25 * c->em;
    double yl_right = f->left - tl - tp - max_label_width(c, &s->ty, s->every_y) -
                      0.5 * c->em * EM_LABEL_PAD;
    *xr = (struct dl_rect){s->show_ylabel ? fmax(cell.x0, yl_right) : cell.x0, xl_top,
                           cell.x1, cell.y1};
    *yr = (struct dl_rect){cell.x0, cell.y0, yl_right, s->show_xlabel ? xl_top : cell.y1};
}

/* Fit an axis label to `room` px: first by dropping leading words of its
 * name ("Horizontal distance x (m)" -> "Distance x (m)" -> "X (m)" is not
 * done: the symbol and unit stay), then by shrinking to 0.8 em, then by the
 * symbol and unit alone, "x (×10⁶ m)" (or the last word, "Distance (m)"),
 * then by an ellipsis inside the name,
 * so that the unit and the ticks' scale stay; then by the unit alone; then
 * by an ellipsis. Returns the font size. */
static double fit_label(struct ctx *c, char *label, double room)
{
    double size = c->fs_label;
    const char *unit = strrchr(label, '(');
    for (;;) {
        if (text_width(c->o->font, size, label) <= room)
            return size;
        const char *sp = strchr(label, ' ');
        /* Keep at least "symbol (unit)": two words before the unit. */
        if (!sp || !unit || sp + 1 >= unit || !strchr(sp + 1, ' ') ||
            strchr(sp + 1, ' ') + 1 >= unit)
            break;
        memmove(label, sp + 1, strlen(sp + 1) + 1);
        if (*label >= 'a' && *label <= 'z')
            *label = (char)(*label - 'a' + 'A');
        unit = strrchr(label, '(');
    }
    while (size > 0.8 * c->em && text_width(c->o->font, size, label) > room)
        size *= 0.95;
    unit = strrchr(label, '(');
    if (unit && unit > label && text_width(c->o->font, size, label) > room) {
        /* The last word before the unit is the symbol. */
        size_t end = (size_t)(unit - label);
        while (end > 0 && label[end - 1] == ' ')
            end--;
        size_t start = end;
        while (start > 0 && label[start - 1] != ' ')
            start--;
        if (start > 0 && end > start) {
            char sym[600];
            snprintf(sym, sizeof sym, "%.*s %s", (int)(end - start), label + start, unit);
            /* A word rather than a symbol ("Downrange distance" ends in
             * one) starts the label now: capitalised. */
            if (end - start > 4 && sym[0] >= 'a' && sym[0] <= 'z')
                sym[0] = (char)(sym[0] - 'a' + 'A');
            snprintf(label, 600, "%s", sym);
            unit = strrchr(label, '(');
            /* Shorter now: at the full size again if it fits there. */
            size = c->fs_label;
            while (size > 0.8 * c->em && text_width(c->o->font, size, label) > room)
                size *= 0.95;
        }
    }
    if (unit && unit > label && text_width(c->o->font, size, label) > room) {
        char tail[300];
        snprintf(tail, sizeof tail, "%s", unit);
        size_t name = (size_t)(unit - label);
        while (name > 0 && label[name - 1] == ' ')
            name--;
        for (;;) {
            snprintf(label + name, 600 - name, "\xE2\x80\xA6 %s", tail);
            if (name == 0 || text_width(c->o->font, size, label) <= room)
                break;
            do
                name--;
            while (name > 0 && ((unsigned char)label[name] & 0xC0) == 0x80);
            while (name > 0 && label[name - 1] == ' ')
                name--;
        }
        if (text_width(c->o->font, size, label) > room)
            snprintf(label, 600, "%s", tail);
    }
    size_t len = strlen(label);
    while (len > 0 && text_width(c->o->font, size, label) > room) {
        do
            len--;
        while (len > 0 && ((unsigned char)label[len] & 0xC0) == 0x80);
        snprintf(label + len, 600 - len, "\xE2\x80\xA6");
    }
    return size;
}

/* Shrink f's rectangle about its centre so that a data unit is as long on
 * x as on y. */
static void equal_aspect(struct fig_panel *f)
{
    double w = f->right - f->left, h = f->bottom - f->top;
    double sx = fabs(f->x1 - f->x0), sy = fabs(f->y1 - f->y0);
    if (!(w > 0 && h > 0 && sx > 0 && sy > 0))
        return;
    double k = fmin(w / sx, h / sy), nw = k * sx, nh = k * sy;
    double cx = (f->left + f->right) / 2.0, cy = (f->top + f->bottom) / 2.0;
    f->left = (int)lround(cx - nw / 2);
    f->right = (int)lround(cx + nw / 2);
    f->top = (int)lround(cy - nh / 2);
    f->bottom = (int)lround(cy + nh / 2);
}

/* Lay the panels out in `cols` columns: gutters, rectangles and ticks, three
 * passes (ticks depend on the rectangles, gutters on the tick labels).
 * Returns a score (higher is better), or -1 when a rectangle is too small. */
static double arrange(struct ctx *c, int cols)
{
    int ncell = c->np + c->use_info;
    c->cols = clampi(cols, 1, ncell);
    c->rows = (ncell + c->cols - 1) / c->cols;
    c->info_cell = c->use_info ? c->np : -1;
    for (int i = 0; i < c->np; i++) {
        c->ps[i].row = i / c->cols;
        c->ps[i].col = i % c->cols;
    }
    share_labels(c);
    double pad = c->em * EM_PAD, gx = c->em * EM_GAP_X, gy = c->em * EM_GAP_Y;
    c->titles_dropped = 0;
    for (int pass = 0; pass < 3; pass++) {
        for (int k = 0; k < c->cols; k++)
            c->colL[k] = c->colR[k] = 0;
        for (int r = 0; r < c->rows; r++)
            c->rowT[r] = c->rowB[r] = 0;
        double cellw = (c->W - 2 * pad - (c->cols - 1) * gx) / c->cols;
        for (int i = 0; i < c->np; i++) {
            struct pstate *s = &c->ps[i];
            const struct plot_panel *pn = &c->p->panels.v[i];
            /* Titles wrap to the cell: estimated at first, then measured. */
            double tw = cellw;
            if (pass > 0) {
                struct dl_rect cr = cell_rect(c, s->row, s->col);
                tw = cr.x1 - cr.x0;
            }
            lines_free(&s->title);
            if (pn->title && (c->level >= 2 ||
                              !fit_text(c, pn->title, c->fs_ptitle, c->em * 0.8, tw, 2,
                                        &s->title)))
                c->titles_dropped = pass == 2 ? 1 : c->titles_dropped;
            panel_gutters(c, i);
            c->colL[s->col] = fmax(c->colL[s->col], s->gl);
            c->colR[s->col] = fmax(c->colR[s->col], s->gr);
            c->rowT[s->row] = fmax(c->rowT[s->row], s->gt);
            c->rowB[s->row] = fmax(c->rowB[s->row], s->gb);
        }
        double sw = 0, sh = 0;
        for (int k = 0; k < c->cols; k++)
            sw += c->colL[k] + c->colR[k];
        for (int r = 0; r < c->rows; r++)
            sh += c->rowT[r] + c->rowB[r];
        c->dw = (c->W - 2 * pad - sw - (c->cols - 1) * gx) / c->cols;
        c->footer_h = 0;
        for (int i = 0; i < c->np; i++)
            if (c->ps[i].leg.where == LEG_BELOW)
                c->footer_h += c->ps[i].leg.h + c->em * 0.5;
        c->dh = (c->H - 2 * pad - c->header_h - c->footer_h - sh - (c->rows - 1) * gy) /
                c->rows;
        double dw = fmax(c->dw, 8), dh = fmax(c->dh, 8);
        for (int i = 0; i < c->np; i++) {
            struct pstate *s = &c->ps[i];
            struct fig_panel *f = &c->fp[i];
            double x = pad, y = pad + c->header_h;
            for (int k = 0; k < s->col; k++)
                x += c->colL[k] + dw + c->colR[k] + gx;
            for (int r = 0; r < s->row; r++)
                y += c->rowT[r] + dh + c->rowB[r] + gy;
            f->left = (int)lround(x + c->colL[s->col]);
            f->right = (int)lround(x + c->colL[s->col] + dw);
            f->top = (int)lround(y + c->rowT[s->row]);
            f->bottom = (int)lround(y + c->rowT[s->row] + dh);
            fit_ticks(c, s, 0, f->right - f->left);
            fit_ticks(c, s, 1, f->bottom - f->top);
        }
    }
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        struct fig_panel *f = &c->fp[i];
        f->x0 = s->x0;
        f->x1 = s->x1;
        f->y0 = s->y0;
        f->y1 = s->y1;
        if (c->p->panels.v[i].equal)
            equal_aspect(f);
        axis_label(&s->tx, s->xsrc, s->x_scale_only, s->xlabel, sizeof s->xlabel);
        axis_label(&s->ty, s->ysrc, s->y_scale_only, s->ylabel, sizeof s->ylabel);
        struct dl_rect xr, yr;
        label_rooms(c, i, &xr, &yr);
        s->xl_size = fit_label(c, s->xlabel, xr.x1 - xr.x0);
        s->yl_size = fit_label(c, s->ylabel, yr.y1 - yr.y0);
    }
    if (c->dw < c->em * EM_MIN_W || c->dh < c->em * EM_MIN_H)
        return fmin(c->dw / (c->em * EM_MIN_W), c->dh / (c->em * EM_MIN_H)) - 1e9;
    /* The largest 3:2 rectangle each data rectangle holds; the grid is as
     * good as its worst panel. */
    return fmin(c->dw, 1.5 * c->dh) * fmin(c->dw / 1.5, c->dh);
}

/* The rectangle of grid cell (row, col) including its gutters. */
static struct dl_rect cell_rect(const struct ctx *c, int row, int col)
{
    double pad = c->em * EM_PAD, gx = c->em * EM_GAP_X, gy = c->em * EM_GAP_Y;
    double dw = fmax(c->dw, 8), dh = fmax(c->dh, 8);
    double x = pad, y = pad + c->header_h;
    for (int k = 0; k < col; k++)
        x += c->colL[k] + dw + c->colR[k] + gx;
    for (int r = 0; r < row; r++)
        y += c->rowT[r] + dh + c->rowB[r] + gy;
    return (struct dl_rect){x, y, x + c->colL[col] + dw + c->colR[col],
                            y + c->rowT[row] + dh + c->rowB[row]};
}

/* ---- per-step markers, legend sizes ---- */

/* A polyline in style st (its colour, width and dashes; pt scaled by sp). */
static struct dl_item *stroke(struct dlist *dl, const struct dl_point *q, size_t n,
                              const struct plot_style *st, double sp)
{
    struct dl_item *it = dl_polyline(dl, q, n, st->color, st->width_pt * sp);
    it->u.line.dash_on = st->dash_on_pt * sp;
    it->u.line.dash_off = st->dash_off_pt * sp;
    return it;
}

static double marker_px(const struct ctx *c, const struct plot_style *st)
{
    return st->marker_pt * c->sp;
}

/* The stride that keeps consecutive markers of series i two marker sizes
 * apart on screen (markers = auto), 1 for all (on), 0 for none. */
static size_t marker_stride(struct ctx *c, size_t i)
{
    const struct plot_series *s = &c->p->series.v[i];
    if (!s->style.marker || s->n == 0)
        return 0;
    if (!s->steps || c->o->markers == FIG_MARKERS_ON)
        return 1;
    if (c->o->markers == FIG_MARKERS_OFF)
        return 0;
    const struct fig_panel *f = &c->fp[s->panel];
    double need = 4 * marker_px(c, &s->style); /* two diameters */
    size_t n;
    struct dl_point *q = map_series(f, s, &n);
    size_t stride = 1;
    for (;;) {
        int ok = 1;
        for (size_t k = 0; k + stride < n && ok; k += stride)
            ok = hypot(q[k + stride].x - q[k].x, q[k + stride].y - q[k].y) >= need;
        if (ok || stride >= n)
            break;
        stride = stride < 8 ? stride + 1 : stride + stride / 8;
    }
    free(q);
    /* Fewer than three markers say nothing about the steps. */
    return n && (n - 1) / stride + 1 >= 3 ? stride : 0;
}

static const char *ordinal(size_t n)
{
    if (n % 100 >= 11 && n % 100 <= 13)
        return "th";
    return n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
}

/* Legend texts as drawn: a per-step series says how its markers were thinned. */
static void legend_texts(struct ctx *c)
{
    for (size_t e = 0; e < c->p->legend.n; e++) {
        const struct plot_legend *l = &c->p->legend.v[e];
        free(c->legend_text[e]);
        char buf[640];
        snprintf(buf, sizeof buf, "%s", l->text);
        if (l->series >= 0 && c->p->series.v[l->series].steps &&
            c->p->series.v[l->series].style.marker && c->o->markers == FIG_MARKERS_AUTO) {
            size_t st = c->stride[l->series];
            size_t len = strlen(buf);
            if (st == 0)
                snprintf(buf + len, sizeof buf - len, " (too dense to mark)");
            else if (st > 1)
                snprintf(buf + len, sizeof buf - len, " (every %zu%s marked)", st, ordinal(st));
        }
        c->legend_text[e] = ap_strdup(buf);
    }
}

/* Size panel i's legend box for ncol columns at the legend font size. */
static void legend_measure(struct ctx *c, int i, int ncol, double size)
{
    struct legend_box *L = &c->ps[i].leg;
    L->n = 0;
    L->size = size;
    double k = size / c->em;
    L->row = line_height(c, size) * 1.25;
    L->sample = c->em * 2.2 * k;
    L->gap = c->em * 0.55 * k;
    L->padx = c->em * 0.55 * k;
    L->pady = c->em * 0.4 * k;
    L->colgap = c->em * 1.0 * k;
    for (size_t e = 0; e < c->p->legend.n; e++)
        L->n += c->p->legend.v[e].panel == i;
    L->ncol = clampi(ncol, 1, L->n > 16 ? 16 : (L->n ? L->n : 1));
    int rows = (L->n + L->ncol - 1) / L->ncol;
    for (int k2 = 0; k2 < 16; k2++)
        L->colw[k2] = 0;
    int idx = 0;
    for (size_t e = 0; e < c->p->legend.n; e++) {
        if (c->p->legend.v[e].panel != i)
            continue;
        int col = idx / (rows ? rows : 1);
        int w = text_width(c->o->font, size, c->legend_text[e]);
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

/* ---- occupancy and placement ---- */

/* Mark panel i's curves and markers, when it has a legend or annotation to
 * place (or the figure an animation's clock, which looks for a free corner
 * in every panel) and its geometry changed since the last time. */
static void build_occupancy(struct ctx *c, int i)
{
    struct pstate *s = &c->ps[i];
    const struct fig_panel *f = &c->fp[i];
    int needed = 0;
    for (size_t e = 0; e < c->p->legend.n && !needed; e++)
        needed = c->p->legend.v[e].panel == i;
    for (size_t k = 0; k < c->p->points.n && !needed; k++)
        needed = c->p->points.v[k].panel == i && c->p->points.v[k].annotation;
    if (!needed && !(c->o->animated && c->p->clock))
        return;
    double key[9] = {f->left, f->top, f->right, f->bottom, f->x0, f->x1, f->y0, f->y1, 0};
    for (size_t k = 0; k < c->p->series.n; k++)
        key[8] = key[8] * 31 + (double)c->stride[k];
    if (s->has_occ && memcmp(key, s->occ_key, sizeof key) == 0)
        return;
    if (s->has_occ)
        occ_free(&s->occ);
    memcpy(s->occ_key, key, sizeof key);
    struct dl_rect r = {f->left, f->top, f->right, f->bottom};
    occ_init(&s->occ, r, fmax(1.5, c->em / 6) * (c->occ_scale > 0 ? c->occ_scale : 1));
    s->has_occ = 1;
    const struct plot *p = c->p;
    for (size_t k = 0; k < p->series.n; k++) {
        const struct plot_series *se = &p->series.v[k];
        if (se->panel != i || !se->n)
            continue;
        size_t m;
        struct dl_point *q = map_series(f, se, &m);
        double rad = se->style.width_pt > 0 ? se->style.width_pt * c->sp / 2 + 1.5 : 0;
        /* An animation's ball runs along a timed curve: keep its room. */
        if (c->o->animated && se->t)
            rad = fmax(rad, (PT_BALL + 1.2) * c->sp + 1.5);
        if (rad > 0)
            occ_stroke(&s->occ, q, m, rad);
        size_t st = c->stride[k];
        for (size_t j = 0; st && j < m; j += st)
            occ_disc(&s->occ, q[j], marker_px(c, &se->style) + 1.5);
        free(q);
    }
    for (size_t k = 0; k < p->points.n; k++)
        if (p->points.v[k].panel == i) {
            struct dl_point pt = fig_map(f, p->points.v[k].x, p->points.v[k].y);
            occ_disc(&s->occ, pt, marker_px(c, &p->points.v[k].style) + 1.5);
        }
    occ_finish(&s->occ);
}

static int rects_overlap(struct dl_rect a, struct dl_rect b)
{
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/* How much a box in panel i would hide: marked cells, plus a large cost for
 * every box already placed that it overlaps. */
static double box_cost(struct ctx *c, int i, struct dl_rect b)
{
    double cost = occ_count(&c->ps[i].occ, b);
    for (size_t k = 0; k < c->taken.n; k++)
        if (rects_overlap(c->taken.v[k], b))
            cost += 1e6;
    return cost;
}

static int rect_inside(struct dl_rect b, const struct fig_panel *f, double inset)
{
    return b.x0 >= f->left + inset && b.x1 <= f->right - inset && b.y0 >= f->top + inset &&
           b.y1 <= f->bottom - inset;
}

/* The best place inside panel i for a w x h legend: the first free one in
 * matplotlib's order of preference, then a finer search; *cost gets what
 * the chosen place hides (0: nothing). */
static struct dl_rect legend_inside(struct ctx *c, int i, double w, double h, double *cost)
{
    const struct fig_panel *f = &c->fp[i];
    double in = c->em * EM_INSET;
    double L = f->left + in, R = f->right - in - w, T = f->top + in, B = f->bottom - in - h;
    double MX = (L + R) / 2, MY = (T + B) / 2;
    double pref[][2] = {{R, T}, {L, T}, {L, B}, {R, B}, {R, MY}, {L, MY}, {MX, B}, {MX, T},
                        {MX, MY}};
    struct dl_rect best = {L, T, L + w, T + h};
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
        struct dl_rect b = {round(x), round(y), round(x) + w, round(y) + h};
        double cst = box_cost(c, i, b);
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

static struct dl_rect legend_corner(struct ctx *c, int i, double w, double h)
{
    const struct fig_panel *f = &c->fp[i];
    double in = c->em * EM_INSET;
    enum fig_legend m = c->o->legend;
    double x = (m == FIG_LEGEND_TOP_LEFT || m == FIG_LEGEND_BOTTOM_LEFT) ? f->left + in
                                                                         : f->right - in - w;
    double y = (m == FIG_LEGEND_TOP_LEFT || m == FIG_LEGEND_TOP_RIGHT) ? f->top + in
                                                                       : f->bottom - in - h;
    return (struct dl_rect){round(x), round(y), round(x) + w, round(y) + h};
}

/* Choose where panel i's legend goes outside, and its columns: right of
 * the plot in a wide figure, below it in a tall one, whichever fits. A
 * multi-panel figure puts it below the whole grid. */
static void legend_outside(struct ctx *c, int i)
{
    struct legend_box *L = &c->ps[i].leg;
    double cw = c->W - 2 * c->em * EM_PAD;
    int right_first = c->np == 1 && c->W >= 1.25 * c->H;
    /* Long entries (task 1's step count) may need a smaller font than the
     * base before an 85 mm column holds them on one line. */
    for (double size = c->fs_legend; size >= c->em * 0.6; size *= 0.92) {
        for (int side = 0; side < 2; side++) {
            int right = side == 0 ? right_first : !right_first;
            if (right && c->np > 1)
                continue;
            if (right) {
                legend_measure(c, i, 1, size);
                if (L->w <= 0.45 * (c->W - 2 * c->em) && L->h <= c->H - 2 * c->em - c->header_h) {
                    L->where = LEG_RIGHT;
                    return;
                }
            } else {
                for (int ncol = L->n; ncol >= 1; ncol--) {
                    legend_measure(c, i, ncol, size);
                    if (L->w <= cw && L->h <= 0.45 * c->H) {
                        L->where = LEG_BELOW;
                        return;
                    }
                }
            }
        }
    }
    legend_measure(c, i, 1, c->fs_legend);
    L->where = LEG_NONE; /* no room anywhere: plan() reports it */
}

/* Where the legend of an outside kind goes, once the grid is final. */
static struct dl_rect legend_outside_box(struct ctx *c, int i)
{
    const struct pstate *s = &c->ps[i];
    const struct fig_panel *f = &c->fp[i];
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
    return (struct dl_rect){round(x), round(y), round(x) + L->w, round(y) + L->h};
}

static void fit_info(struct ctx *c);
static double info_height(struct ctx *c);
static double info_left(const struct ctx *c);

/* The free cell of the grid (the info box's, or an empty one), for the
 * legends of panels ids[0..n) that have no room inside their panels:
 * stacked in panel order under the info box, or in the middle of an empty
 * cell, all at one size: the legend font's, or a little smaller before
 * they go outside (an 85 mm figure's free cell is narrow), to 6 pt. Each takes one
 * column, or two when one is wider than the cell. Returns 1 when all fit. */
static int legends_in_cell(struct ctx *c, const int *ids, int n)
{
    if (c->rows * c->cols <= c->np || n == 0)
        return 0;
    struct dl_rect cell = cell_rect(c, c->np / c->cols, c->np % c->cols);
    /* Under the info box the legends start where its text does. */
    double gap = c->em * 0.5, cw = cell.x1 - (c->info_ok ? info_left(c) : cell.x0);
    /* Down to 0.7 of the font, never below 6 pt (the smallest print text
     * journals take) unless the font itself is. */
    double least = fmin(c->fs_legend, fmax(0.7 * c->em, fmin(c->em, 6 * c->px)));
    for (double size = c->fs_legend;; size = size * 0.92 > least ? size * 0.92 : least) {
        double total = 0, widest = 0;
        int ok = 1;
        for (int k = 0; k < n && ok; k++) {
            struct legend_box *L = &c->ps[ids[k]].leg;
            legend_measure(c, ids[k], 1, size);
            if (L->w > cw)
                legend_measure(c, ids[k], 2, size);
            ok = L->w <= cw;
            total += L->h + (k ? gap : 0);
            widest = fmax(widest, L->w);
        }
        double top = c->info_ok ? cell.y0 + info_height(c) + c->em * 0.8
                                : (cell.y0 + cell.y1 - total) / 2;
        double x0 = c->info_ok ? info_left(c) : (cell.x0 + cell.x1 - widest) / 2;
        if (!ok || top < cell.y0 || top + total > cell.y1 || x0 + widest > cell.x1) {
            if (size <= least)
                break;
            continue;
        }
        for (int k = 0; k < n; k++) {
            struct legend_box *L = &c->ps[ids[k]].leg;
            L->where = LEG_CELL;
            L->box = (struct dl_rect){round(x0), round(top), round(x0) + L->w,
                                      round(top) + L->h};
            top += L->h + gap;
        }
        return 1;
    }
    for (int k = 0; k < n; k++)
        legend_measure(c, ids[k], 1, c->fs_legend);
    return 0;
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
        L->box = legend_outside_box(c, i);
    if (L->where == LEG_INSIDE || L->where == LEG_CELL)
        ap_vec_push(&c->taken, L->box);
}

/* Decide every legend; returns 1 when a decision changes the grid's gutters
 * (an outside legend appeared, went or changed size). Legends that would
 * hide data inside their panels go to the grid's free cell together, as
 * many as fit there in panel order; the rest outside. */
static int place_legends(struct ctx *c)
{
    int changed = 0, ncell = 0;
    int *cell = ap_malloc((size_t)c->np * sizeof *cell);
    enum legend_where *before = ap_malloc((size_t)c->np * sizeof *before);
    double *bw = ap_malloc((size_t)c->np * 2 * sizeof *bw), *bh = bw + c->np;
    for (int i = 0; i < c->np; i++) {
        struct legend_box *L = &c->ps[i].leg;
        before[i] = L->where;
        bw[i] = L->w;
        bh[i] = L->h;
        int was_outside = before[i] == LEG_RIGHT || before[i] == LEG_BELOW;
        legend_measure(c, i, 1, c->fs_legend);
        if (!L->n || c->o->legend == FIG_LEGEND_OFF || c->level >= 6) {
            L->where = LEG_NONE;
        } else if (c->o->legend >= FIG_LEGEND_TOP_LEFT) {
            L->where = LEG_INSIDE;
            L->box = legend_corner(c, i, L->w, L->h);
            /* A corner the legend is larger than: outside, never clipped. */
            if (!rect_inside(L->box, &c->fp[i], 0))
                legend_outside(c, i);
        } else if (c->o->legend == FIG_LEGEND_OUTSIDE) {
            legend_outside(c, i);
        } else {
            double cost;
            struct dl_rect b = legend_inside(c, i, L->w, L->h, &cost);
            if (cost > 0 && c->o->legend == FIG_LEGEND_AUTO && !was_outside &&
                c->rows * c->cols > c->np) {
                cell[ncell++] = i; /* decided below, with the others */
                L->where = LEG_NONE;
                continue;
            } else if ((cost == 0 || c->o->legend == FIG_LEGEND_INSIDE) &&
                       rect_inside(b, &c->fp[i], 0)) {
                if (was_outside) {
                    /* Inside became free only because the plot shrank; stay. */
                    legend_outside(c, i);
                } else {
                    L->where = LEG_INSIDE;
                    L->box = b;
                }
            } else {
                legend_outside(c, i);
            }
        }
        legend_decided(c, i, before[i], bw[i], bh[i], &changed);
    }
    int fit = ncell;
    while (fit > 0 && !legends_in_cell(c, cell, fit))
        fit--;
    for (int k = 0; k < ncell; k++) {
        int i = cell[k];
        if (k >= fit)
            legend_outside(c, i);
        legend_decided(c, i, before[i], bw[i], bh[i], &changed);
    }
    free(cell);
    free(before);
    free(bw);
    return changed;
}

/* Whether a marked point lies inside its panel's axis ranges (a user's
 * xlim or ylim can leave it out). */
static int point_shown(const struct fig_panel *f, const struct plot_point *pp)
{
    return pp->x >= fmin(f->x0, f->x1) && pp->x <= fmax(f->x0, f->x1) &&
           pp->y >= fmin(f->y0, f->y1) && pp->y <= fmax(f->y0, f->y1);
}

/* Whether the segment a-b passes through r (Liang-Barsky clipping). */
static int segment_hits(struct dl_rect r, struct dl_point a, struct dl_point b)
{
    double t0 = 0, t1 = 1, d[2] = {b.x - a.x, b.y - a.y};
    const double lo[2] = {r.x0 - a.x, r.y0 - a.y}, hi[2] = {r.x1 - a.x, r.y1 - a.y};
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0) {
            if (lo[k] > 0 || hi[k] < 0)
                return 0;
            continue;
        }
        double ta = lo[k] / d[k], tb = hi[k] / d[k];
        t0 = fmax(t0, fmin(ta, tb));
        t1 = fmin(t1, fmax(ta, tb));
    }
    return t0 < t1;
}

/* The leader a label at b would need from q (its marker's centre) to the
 * box's nearest point: whether it crosses a legend or another label. */
static int leader_blocked(const struct ctx *c, struct dl_point q, struct dl_rect b)
{
    struct dl_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    for (size_t k = 0; k < c->taken.n; k++)
        if (segment_hits(c->taken.v[k], q, n))
            return 1;
    return 0;
}

/* Distance from q to the nearest point of r. */
static double rect_dist(struct dl_rect r, struct dl_point q)
{
    return hypot(fmax(fmax(r.x0 - q.x, q.x - r.x1), 0), fmax(fmax(r.y0 - q.y, q.y - r.y1), 0));
}

/* Whether a label of point pp at b would read as another point's: nearer
 * another marked point of its panel than its own, or (far) with a leader
 * that passes over another marker. */
static int label_ambiguous(const struct ctx *c, const struct plot_point *pp, struct dl_rect b,
                           int far)
{
    const struct fig_panel *f = &c->fp[pp->panel];
    struct dl_point q = fig_map(f, pp->x, pp->y);
    struct dl_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    double own = rect_dist(b, q);
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *o = &c->p->points.v[k];
        if (o == pp || o->panel != pp->panel || !point_shown(f, o))
            continue;
        struct dl_point qo = fig_map(f, o->x, o->y);
        /* Points under one another's markers read as one place. */
        if (hypot(qo.x - q.x, qo.y - q.y) <= marker_px(c, &pp->style) + marker_px(c, &o->style))
            continue;
        if (rect_dist(b, qo) <= own)
            return 1;
        double r = marker_px(c, &o->style) + c->em * 0.15;
        struct dl_rect around = {qo.x - r, qo.y - r, qo.x + r, qo.y + r};
        if (far && segment_hits(around, q, n))
            return 1;
    }
    return 0;
}

/* The leaders placed so far, as thin boxes along them, so that a later
 * label does not sit on one. */
static void take_leader(struct ctx *c, struct dl_point q, struct dl_rect b)
{
    struct dl_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    double len = hypot(n.x - q.x, n.y - q.y), w = fmax(c->em * 0.15, len / 4096);
    int steps = (int)ceil(len / w);
    for (int i = 0; i <= steps; i++) {
        double t = steps ? (double)i / steps : 0;
        double x = q.x + (n.x - q.x) * t, y = q.y + (n.y - q.y) * t;
        ap_vec_push(&c->taken, ((struct dl_rect){x - w / 2, y - w / 2, x + w / 2, y + w / 2}));
    }
}

/* The annotation of point k: the nearest free place around it, inside the
 * frame, covering no curve, marker, legend, other annotation or leader, and
 * with a leader (when it sits away from its point) that crosses no legend
 * or other annotation. */
static int place_annotation(struct ctx *c, const struct plot_point *pp, struct dl_rect *out,
                            int *far)
{
    const struct fig_panel *f = &c->fp[pp->panel];
    struct dl_point q = fig_map(f, pp->x, pp->y);
    int w;
    struct dl_rect ib = ink_box(c, c->fs_annot, pp->annotation, 0, 0, 0, &w);
    double bw = ib.x1 - ib.x0, bh = ib.y1 - ib.y0;
    double r = marker_px(c, &pp->style);
    /* Candidate boxes on a grid of offsets around the point, nearest first:
     * the box is feasible when it lies inside the frame and covers nothing. */
    double step = c->em * 0.25;
    int reach = 48; /* 12 ems each way */
    double best_d = DBL_MAX;
    struct dl_rect best = {0, 0, 0, 0};
    for (int j = -reach; j <= reach; j++)
        for (int i = -reach; i <= reach; i++) {
            double cx = q.x + i * step, cy = q.y + j * step;
            struct dl_rect b = {round(cx - bw / 2), round(cy - bh / 2), 0, 0};
            b.x1 = b.x0 + bw;
            b.y1 = b.y0 + bh;
            double dx = fmax(fmax(b.x0 - q.x, q.x - b.x1), 0);
            double dy = fmax(fmax(b.y0 - q.y, q.y - b.y1), 0);
            double d = hypot(dx, dy);
            /* Above and to the right read first, as a label usually sits. */
            double score = d + (cy > q.y ? 0.3 * c->em : 0) + (cx < q.x ? 0.15 * c->em : 0);
            if (d < r + c->em * 0.2 || score >= best_d)
                continue;
            if (!rect_inside(b, f, c->em * 0.2) || box_cost(c, pp->panel, b) > 0)
                continue;
            int far_here = d > r + c->em * 0.9;
            if ((far_here && leader_blocked(c, q, b)) || label_ambiguous(c, pp, b, far_here))
                continue;
            best_d = score;
            best = b;
        }
    if (best_d == DBL_MAX)
        return 0;
    *out = best;
    double dx = fmax(fmax(best.x0 - q.x, q.x - best.x1), 0);
    double dy = fmax(fmax(best.y0 - q.y, q.y - best.y1), 0);
    *far = hypot(dx, dy) > r + c->em * 0.9;
    return 1;
}

static void place_annotations(struct ctx *c)
{
    c->ann_box.n = c->ann_ok.n = 0;
    int dropped = 0;
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *pp = &c->p->points.v[k];
        struct dl_rect b = {0, 0, 0, 0};
        int far = 0, ok = pp->annotation && point_shown(&c->fp[pp->panel], pp) &&
                               place_annotation(c, pp, &b, &far);
        if (pp->annotation && !ok && point_shown(&c->fp[pp->panel], pp))
            dropped = 1;
        if (ok)
            ap_vec_push(&c->taken, b);
        if (ok && far)
            take_leader(c, fig_map(&c->fp[pp->panel], pp->x, pp->y), b);
        ap_vec_push(&c->ann_box, b);
        ap_vec_push(&c->ann_ok, ok ? 1 + far : 0);
    }
    if (dropped)
        drop(c, "annotations");
}

/* Where the info box's lines start: a little into its cell's left gutter. */
static double info_left(const struct ctx *c)
{
    struct dl_rect cell = cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double x0 = cell.x0 + c->colL[c->info_cell % c->cols] * 0.25;
    return x0 + 1 > cell.x1 ? cell.x0 : x0;
}

static double info_height_at(struct ctx *c, double size, size_t nlines)
{
    double head = size * EM_LABEL;
    return line_height(c, head) * 1.3 + nlines * line_height(c, size) * 1.2;
}

static void info_clear(struct ctx *c)
{
    for (size_t i = 0; i < c->info_lines.n; i++)
        free(c->info_lines.v[i]);
    c->info_lines.n = 0;
}

static double info_height(struct ctx *c)
{
    return c->info_ok ? info_height_at(c, c->fs_info, c->info_lines.n) : 0;
}

/* The info box's font in its cell: the legend size, smaller if needed. */
static void fit_info(struct ctx *c)
{
    c->info_ok = 0;
    info_clear(c);
    if (!c->p->info.n || c->info_cell < 0)
        return;
    struct dl_rect cell = cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double cw = cell.x1 - info_left(c), ch = cell.y1 - cell.y0;
    for (double size = c->fs_legend; size >= c->em * 0.75; size *= 0.93) {
        /* Each line as it is, or wrapped onto two. */
        int ok = text_width(c->o->font, size * EM_LABEL, "Results") <= cw;
        info_clear(c);
        for (size_t i = 0; ok && i < c->p->info.n; i++) {
            struct lines l = {0};
            ok = fit_text(c, c->p->info.v[i], size, size, cw, 2, &l);
            for (int k = 0; k < l.n; k++)
                ap_vec_push(&c->info_lines, ap_strdup(l.line[k]));
            lines_free(&l);
        }
        if (ok && info_height_at(c, size, c->info_lines.n) <= ch) {
            c->fs_info = size;
            c->info_ok = 1;
            return;
        }
    }
    info_clear(c);
}

/* ---- the plan: everything decided, nothing drawn ---- */

static void ctx_init(struct ctx *c, const struct plot *p, const struct fig_opts *o, int W,
                     int H, struct fig_report *rep)
{
    memset(c, 0, sizeof *c);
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
    c->cap_tick = text_cap_height(o->font, c->fs_tick);
    c->np = (int)p->panels.n;
    c->ps = ap_calloc((size_t)c->np, sizeof *c->ps);
    c->fp = ap_calloc((size_t)c->np, sizeof *c->fp);
    int ncell = c->np + 1;
    c->colL = ap_calloc((size_t)ncell, sizeof *c->colL);
    c->colR = ap_calloc((size_t)ncell, sizeof *c->colR);
    c->rowT = ap_calloc((size_t)ncell, sizeof *c->rowT);
    c->rowB = ap_calloc((size_t)ncell, sizeof *c->rowB);
    c->legend_text = ap_calloc(p->legend.n + 1, sizeof *c->legend_text);
    c->stride = ap_calloc(p->series.n + 1, sizeof *c->stride);
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        const struct plot_panel *pn = &p->panels.v[i];
        data_bounds(p, i, s->b);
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
}

static void ctx_free(struct ctx *c)
{
    for (int i = 0; i < c->np; i++) {
        lines_free(&c->ps[i].title);
        if (c->ps[i].has_occ)
            occ_free(&c->ps[i].occ);
    }
    lines_free(&c->title);
    lines_free(&c->subtitle);
    lines_free(&c->note);
    for (size_t e = 0; e < c->p->legend.n; e++)
        free(c->legend_text[e]);
    for (size_t i = 0; i < c->dropped.n; i++)
        free(c->dropped.v[i]);
    free(c->legend_text);
    free(c->stride);
    free(c->ps);
    free(c->fp);
    free(c->colL);
    free(c->colR);
    free(c->rowT);
    free(c->rowB);
    info_clear(c);
    ap_vec_free(&c->info_lines);
    ap_vec_free(&c->taken);
    ap_vec_free(&c->ann_box);
    ap_vec_free(&c->ann_ok);
    ap_vec_free(&c->dropped);
}

/* The grid with the best score for the figure's aspect. */
static int choose_cols(struct ctx *c, double *score)
{
    int ncell = c->np + c->use_info;
    if (ncell <= 1) {
        *score = arrange(c, 1);
        return 1;
    }
    int best = ncell;
    double bs = -DBL_MAX;
    for (int cols = 1; cols <= ncell; cols++) {
        int rows = (ncell + cols - 1) / cols;
        if (rows * cols - ncell >= cols || (cols > 1 && (ncell + cols - 2) / (cols - 1) == rows))
            continue; /* an empty row, or the same rows with fewer columns */
        double s = arrange(c, cols);
        if (s > bs) {
            bs = s;
            best = cols;
        }
    }
    *score = bs;
    return best;
}

static int plots_fit(const struct ctx *c)
{
    return c->dw >= c->em * EM_MIN_W && c->dh >= c->em * EM_MIN_H;
}

/* The box of text boxed in the top-left corner of panel f at size px. */
static struct dl_rect corner_box(const struct fig_opts *o, double size, const char *text,
                                 const struct fig_panel *f)
{
    double pad = 0.3 * size;
    int a, d;
    text_metrics(o->font, size, &a, &d);
    int w = text_width(o->font, size, text);
    double x0 = f->left + 0.4 * size, y0 = f->top + 0.4 * size;
    return (struct dl_rect){x0, y0, x0 + w + 2 * pad, y0 + a + d + 2 * pad};
}

void fig_clock_text(const struct plot *p, double t, char *buf, size_t size)
{
    /* As many decimals as tell one frame from the next, at most three. */
    double step = p->clock_step;
    int d = !(step > 0) ? 2 : step >= 1 ? 0 : (int)fmin(3, ceil(-log10(step) - 1e-9));
    snprintf(buf, size, "t = %.*f s", d, t);
}

/* The clock's widest text: at the end of the flight (digits are equally
 * wide), so its box, fixed for every frame, holds every reading. */
static void clock_widest(const struct plot *p, char *buf, size_t size)
{
    fig_clock_text(p, fig_time_end(p), buf, size);
}

/* The panel that shows the clock, or -1 for none: the one the task chose
 * (a globe's) where the clock's widest box fits inside it with room to
 * spare, else the main panel. The layout reserves and the frames draw
 * the same box. */
static int clock_panel(const struct plot *p, const struct fig_opts *o, double size,
                       const struct fig_panel *fp, int np)
{
    int k = p->clock_panel;
    if (k >= 0 && k < np && k != p->main_panel) {
        char text[64];
        clock_widest(p, text, sizeof text);
        struct dl_rect b = corner_box(o, size, text, &fp[k]);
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
        ap_vec_push(&c->taken, corner_box(c->o, c->em, p->stamp, &c->fp[p->main_panel]));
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
    char text[64];
    clock_widest(c->p, text, sizeof text);
    struct dl_rect tl = corner_box(c->o, c->em, text, &c->fp[k0]);
    double w = tl.x1 - tl.x0, h = tl.y1 - tl.y0, in = tl.x0 - c->fp[k0].left;
    unsigned best = UINT_MAX;
    for (int pass = 0; pass < 2 && best > 0; pass++)
        for (int k = pass ? 0 : k0; k < (pass ? c->np : k0 + 1) && best > 0; k++) {
            const struct fig_panel *f = &c->fp[k];
            const struct pstate *s = &c->ps[k];
            if (pass && (k == k0 || !s->has_occ || f->right - f->left < w + 2 * in ||
                         f->bottom - f->top < h + 2 * in))
                continue;
            for (int corner = 0; corner < 4; corner++) {
                if (corner == 0 && c->p->stamp && k == c->p->main_panel)
                    continue;
                double x0 = corner & 1 ? f->right - in - w : f->left + in;
                double y0 = corner & 2 ? f->bottom - in - h : f->top + in;
                struct dl_rect b = {x0, y0, x0 + w, y0 + h};
                unsigned cost = s->has_occ ? occ_count(&s->occ, b) : 0;
                /* Another panel only for a free corner. */
                if (cost < best && (!pass || cost == 0)) {
                    best = cost;
                    c->clock_k = k;
                    c->clock_box = b;
                }
            }
        }
    ap_vec_push(&c->taken, c->clock_box);
}

/* One attempt at the current level: grid, legends (which may reflow the
 * grid), then the checks. Returns 1 when the plots have room. */
static int plan_level(struct ctx *c)
{
    for (size_t i = 0; i < c->dropped.n; i++)
        free(c->dropped.v[i]);
    c->dropped.n = 0;
    c->use_info = c->p->info.n && c->level < 1;
    header_fit(c);
    /* The grid is scored without the previous level's outside legends. */
    for (int i = 0; i < c->np; i++)
        c->ps[i].leg.where = LEG_NONE;
    double best;
    int cols = choose_cols(c, &best), changed = 1;
    for (int iter = 0; iter < 8; iter++) {
        c->taken.n = 0;
        arrange(c, cols);
        reserve_stamp(c);
        for (size_t k = 0; k < c->p->series.n; k++)
            c->stride[k] = marker_stride(c, k);
        legend_texts(c);
        for (int i = 0; i < c->np; i++)
            build_occupancy(c, i);
        place_clock(c);
        fit_info(c);
        if (!(changed = place_legends(c)))
            break;
    }
    if (changed) {
        /* Still moving after eight rounds: the grid of the last decisions,
         * and the outside legends' boxes in it; only the last level takes
         * it (inside boxes may be those of the grid before). */
        arrange(c, cols);
        for (int i = 0; i < c->np; i++)
            if (c->ps[i].leg.where == LEG_RIGHT || c->ps[i].leg.where == LEG_BELOW)
                c->ps[i].leg.box = legend_outside_box(c, i);
        return c->level >= 6 && plots_fit(c);
    }
    return plots_fit(c);
}

/* What a plan that fits left out, to compare two: the levels given up
 * (panel titles, the title's inputs, the title, axis labels), titles that
 * did not fit, legends with no place, thinned tick labels. */
static int plan_losses(const struct ctx *c)
{
    int n = c->level >= 2 ? c->level - 1 : 0;
    n += c->titles_dropped;
    for (int i = 0; i < c->np; i++) {
        const struct pstate *s = &c->ps[i];
        n += s->leg.n && s->leg.where == LEG_NONE && c->o->legend != FIG_LEGEND_OFF;
        n += s->every_x > 1 || s->every_y > 1;
    }
    return n;
}

/* Give up the least important elements until the plots have room. A
 * first plan that fits but has no room for the Results box is weighed
 * against the best plan without one (whose free cell may hold the
 * legends): the one that leaves out less wins, then the larger plots. */
static void plan(struct ctx *c)
{
    int soft = -1;
    double soft_area = 0;
    for (c->level = 0; c->level < 6; c->level++) {
        if (!plan_level(c))
            continue;
        if (c->level == 0 && c->use_info && !c->info_ok) {
            soft = plan_losses(c);
            soft_area = c->dw * c->dh;
            continue;
        }
        break;
    }
    if (soft >= 0 && (c->level == 6 || soft < plan_losses(c) ||
                      (soft == plan_losses(c) && soft_area >= c->dw * c->dh))) {
        c->level = 0;
        plan_level(c);
    } else if (c->level == 6) {
        plan_level(c); /* the least that can be shown, as large as it goes */
    }
    if (!plots_fit(c))
        drop(c, "room for the plots");
    if (c->titles_dropped)
        drop(c, "panel titles");
    if (c->p->info.n && !c->info_ok)
        drop(c, "the Results box");
    for (int i = 0; i < c->np; i++)
        if (c->ps[i].leg.n && c->ps[i].leg.where == LEG_NONE && c->o->legend != FIG_LEGEND_OFF)
            drop(c, "the legend");
    for (int i = 0; i < c->np; i++) {
        const struct pstate *s = &c->ps[i];
        if (s->every_x > 1 || s->every_y > 1)
            drop(c, "tick labels");
    }
    place_annotations(c);
}

/* ---- drawing ---- */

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
    dl_rect(c->dl, (struct dl_rect){x0, y0, x1, y0 + w}, col);
    dl_rect(c->dl, (struct dl_rect){x0, y1 - w, x1, y1}, col);
    dl_rect(c->dl, (struct dl_rect){x0, y0 + w, x0 + w, y1 - w}, col);
    dl_rect(c->dl, (struct dl_rect){x1 - w, y0 + w, x1, y1 - w}, col);
}

static void segment(struct ctx *c, double x0, double y0, double x1, double y1, double w,
                    struct rgba col)
{
    struct dl_point q[2] = {{x0, y0}, {x1, y1}};
    dl_polyline(c->dl, q, 2, col, w);
}

static struct dl_rect panel_rect(const struct fig_panel *fp)
{
    struct dl_rect r = {fp->left, fp->top, fp->right, fp->bottom};
    return r;
}

static void draw_grid(struct ctx *c, int i)
{
    if (c->p->panels.v[i].bare)
        return;
    const struct fig_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    double w = snap_width(PT_GRID * c->sp);
    for (int k = 0; k < s->tx.n; k++) {
        double x = snap(fig_map(f, ticks_value(&s->tx, k), 0).x, w);
        if (x > f->left + 1 && x < f->right - 1)
            segment(c, x, f->top, x, f->bottom, w, grid_ink);
    }
    for (int k = 0; k < s->ty.n; k++) {
        double y = snap(fig_map(f, 0, ticks_value(&s->ty, k)).y, w);
        if (y > f->top + 1 && y < f->bottom - 1)
            segment(c, f->left, y, f->right, y, w, grid_ink);
    }
}

/* The title above panel i, centred on its rectangle, kept in its cell. */
static void draw_panel_title(struct ctx *c, int i)
{
    const struct fig_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    if (!s->title.n)
        return;
    struct dl_rect cell = cell_rect(c, s->row, s->col);
    int lh = line_height(c, s->title.size), a, d;
    text_metrics(c->o->font, s->title.size, &a, &d);
    double y = f->top - c->em * 0.35 - s->title.h + a;
    double mid = clampd((f->left + f->right) / 2.0, cell.x0 + s->title.w / 2.0,
                        cell.x1 - s->title.w / 2.0);
    for (int k = 0; k < s->title.n; k++, y += lh)
        put_text(c, s->title.size, s->title.line[k], mid, y, 0.5, 0, ink, TEXT_PANEL_TITLE);
}

static void draw_frame(struct ctx *c, int i)
{
    if (c->p->panels.v[i].bare) {
        draw_panel_title(c, i);
        return;
    }
    const struct fig_panel *f = &c->fp[i];
    const struct pstate *s = &c->ps[i];
    double w = snap_width(PT_FRAME * c->sp), h = w / 2;
    box_outline(c, f->left, f->top, f->right, f->bottom, w, ink);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    char buf[96];
    for (int k = 0; k < s->tx.n; k++) {
        double v = ticks_value(&s->tx, k);
        if (v < f->x0 - 1e-9 * fabs(f->x1 - f->x0) || v > f->x1 + 1e-9 * fabs(f->x1 - f->x0))
            continue;
        double x = fig_map(f, v, 0).x;
        double sx = fmin(fmax(snap(x, w), f->left + h), f->right - h);
        segment(c, sx, f->bottom, sx, f->bottom + tl, w, ink);
        if (!tick_labelled(&s->tx, s->every_x, k))
            continue;
        ticks_label(&s->tx, k, buf, sizeof buf);
        put_text(c, c->fs_tick, buf, x, f->bottom + tl + tp + c->cap_tick, 0.5, 0, ink,
                 TEXT_TICK);
    }
    for (int k = 0; k < s->ty.n; k++) {
        double v = ticks_value(&s->ty, k);
        if (v < f->y0 - 1e-9 * fabs(f->y1 - f->y0) || v > f->y1 + 1e-9 * fabs(f->y1 - f->y0))
            continue;
        double y = fig_map(f, 0, v).y;
        double sy = fmin(fmax(snap(y, w), f->top + h), f->bottom - h);
        segment(c, f->left - tl, sy, f->left, sy, w, ink);
        if (!tick_labelled(&s->ty, s->every_y, k))
            continue;
        ticks_label(&s->ty, k, buf, sizeof buf);
        put_text(c, c->fs_tick, buf, f->left - tl - tp, y, 1.0, 1, ink, TEXT_TICK);
    }
    int la, ld;
    text_metrics(c->o->font, c->fs_label, &la, &ld);
    /* Axis labels centre on the data rectangle, kept to their rooms. */
    struct dl_rect xr, yr;
    label_rooms(c, i, &xr, &yr);
    if (s->show_xlabel && *s->xlabel) {
        double y = f->bottom + tl + tp + c->cap_tick + 0.25 * c->em + c->em * EM_LABEL_PAD + la;
        double w2 = text_width(c->o->font, s->xl_size, s->xlabel) / 2.0;
        double x = clampd((f->left + f->right) / 2.0, xr.x0 + w2, xr.x1 - w2);
        put_text(c, s->xl_size, s->xlabel, x, y, 0.5, 0, ink, TEXT_AXIS_LABEL);
    }
    if (s->show_ylabel && *s->ylabel) {
        int yw = max_label_width(c, &s->ty, s->every_y);
        double x = f->left - tl - tp - yw - c->em * EM_LABEL_PAD - ld;
        int w2 = text_width(c->o->font, s->yl_size, s->ylabel);
        double mid = clampd((f->top + f->bottom) / 2.0, yr.y0 + w2 / 2.0, yr.y1 - w2 / 2.0);
        int bx = (int)lround(x), by = (int)lround(mid + w2 / 2.0);
        emit_text(c, s->yl_size, s->ylabel, bx, by, 1, ink, TEXT_AXIS_LABEL);
    }
    draw_panel_title(c, i);
}

/* Panel i's colour bar: viridis in thin bands from lo (bottom) to hi,
 * outlined, ticks and labels on its right, its label beyond them. */
static void draw_colorbar(struct ctx *c, int i)
{
    if (!has_colorbar(c, i))
        return;
    const struct plot_colorbar *b = &c->p->colorbar;
    const struct fig_panel *f = &c->fp[i];
    double x0 = round(f->right + c->ps[i].cb_x), x1 = round(x0 + c->em * 0.9);
    double top = f->top, bottom = f->bottom, h = bottom - top;
    int bands = clampi((int)h, 2, 256);
    for (int k = 0; k < bands; k++) {
        double y1 = bottom - h * k / bands, y0 = bottom - h * (k + 1) / bands;
        dl_rect(c->dl, (struct dl_rect){x0, floor(y0), x1, ceil(y1)},
                colormap_viridis((k + 0.5) / bands));
    }
    double w = snap_width(PT_FRAME * c->sp);
    box_outline(c, x0, top, x1, bottom, w, ink);
    struct ticks t;
    colorbar_ticks(c, h, &t);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    char buf[96];
    int widest = 0;
    for (int k = 0; k < t.n; k++) {
        double v = ticks_value(&t, k);
        if (v < b->lo - 1e-9 * (b->hi - b->lo) || v > b->hi + 1e-9 * (b->hi - b->lo))
            continue;
        double y = bottom - (v - b->lo) / (b->hi - b->lo) * h;
        double sy = fmin(fmax(snap(y, w), top + w / 2), bottom - w / 2);
        segment(c, x1, sy, x1 + tl, sy, w, ink);
        ticks_label(&t, k, buf, sizeof buf);
        widest = (int)fmax(widest, text_width(c->o->font, c->fs_tick, buf));
        put_text(c, c->fs_tick, buf, x1 + tl + tp, y, 0, 1, ink, TEXT_TICK);
    }
    int la, ld;
    text_metrics(c->o->font, c->fs_label, &la, &ld);
    char label[sizeof c->ps[i].ylabel]; /* fit_label shortens it in place */
    snprintf(label, sizeof label, "%s", b->label);
    double size = fit_label(c, label, h);
    int tw = text_width(c->o->font, size, label);
    int bx = (int)lround(x1 + tl + tp + widest + c->em * EM_LABEL_PAD + la);
    int by = (int)lround((top + bottom) / 2.0 + tw / 2.0);
    emit_text(c, size, label, bx, by, 1, ink, TEXT_AXIS_LABEL);
}

static void draw_fills(struct ctx *c, int i)
{
    const struct fig_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->fills.n; k++) {
        const struct plot_fill *fl = &c->p->fills.v[k];
        if (fl->panel != i)
            continue;
        struct dl_point *q = ap_malloc((fl->n ? fl->n : 1) * sizeof *q);
        for (size_t j = 0; j < fl->n; j++)
            q[j] = fig_map(f, fl->x[j], fl->y[j]);
        dl_clip(dl_fill(c->dl, q, fl->n, fl->color), panel_rect(f));
        free(q);
    }
}

/* Markers every stride-th point of q[0..n), without an outline: an outline
 * would paint the line under dense markers white. */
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
    struct fig_reveal r = {t, {0}};
    dl_init(&r.dl, c->dl->width, c->dl->height, none);
    ap_vec_push(&c->rep->reveals, r);
    return &c->rep->reveals.v[c->rep->reveals.n - 1].dl;
}

static void step_markers(struct dlist *dl, const struct dl_point *q, size_t n, size_t stride,
                         const struct plot_style *st, double sp, struct dl_rect clip)
{
    if (!stride || !n)
        return;
    size_t m = (n - 1) / stride + 1;
    struct dl_point *mq = ap_malloc(m * sizeof *mq);
    for (size_t j = 0; j < m; j++)
        mq[j] = q[j * stride];
    static const struct rgba none = {0, 0, 0, 0};
    dl_clip(dl_markers(dl, mq, m, st->shape, st->marker_pt * sp, st->color, none, 0), clip);
    free(mq);
}

/* The spheres of panel i, under everything, clipped to the panel. */
static void draw_spheres(struct ctx *c, int i)
{
    const struct fig_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->spheres.n; k++) {
        const struct plot_sphere *s = &c->p->spheres.v[k];
        if (s->panel != i || !(f->x1 != f->x0))
            continue;
        double ppu = (f->right - f->left) / fabs(f->x1 - f->x0);
        dl_clip(dl_sphere(c->dl, fig_map(f, 0, 0), ppu, s->distance, s->scale, s->color),
                panel_rect(f));
    }
}

/* Whether panel i's content other than spheres and trails is drawn frame
 * by frame (plot_motion), not in the still layer. */
static int moves(const struct ctx *c, int i)
{
    return c->o->animated && c->p->motion.draw && c->p->motion.panel == i;
}

/* Backdrop line b in panel f, clipped to it. */
static void backdrop(struct dlist *dl, const struct fig_panel *f, const struct plot_backdrop *b,
                     double sp)
{
    if (b->n < 2)
        return;
    struct dl_point *q = ap_malloc(b->n * sizeof *q);
    size_t m = 0;
    for (size_t j = 0; j < b->n; j++)
        if (isfinite(b->x[j]) && isfinite(b->y[j]))
            q[m++] = fig_map(f, b->x[j], b->y[j]);
    if (m >= 2)
        dl_clip(stroke(dl, q, m, &b->style, sp), panel_rect(f));
    free(q);
}

/* The backdrop lines of panel i, under the data, clipped to the panel. */
static void draw_backdrops(struct ctx *c, int i)
{
    if (moves(c, i))
        return;
    for (size_t k = 0; k < c->p->backdrops.n; k++)
        if (c->p->backdrops.v[k].panel == i)
            backdrop(c->dl, &c->fp[i], &c->p->backdrops.v[k], c->sp);
}

static void draw_series(struct ctx *c, int i)
{
    const struct fig_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->series.n; k++) {
        const struct plot_series *s = &c->p->series.v[k];
        if (s->panel != i)
            continue;
        size_t m;
        struct dl_point *q = map_series(f, s, &m);
        struct fig_series fs = {ap_strdup(s->name), i, m, m, 0, s->style.color,
                                s->style.width_pt * c->sp, s->style.dash_on_pt * c->sp,
                                s->style.dash_off_pt * c->sp, c->stride[k],
                                s->style.marker ? marker_px(c, &s->style) : 0};
        ap_vec_push(&c->rep->series, fs);
        int id = (int)c->rep->series.n - 1;
        if (moves(c, i) && !s->t) {
            free(q); /* the frames draw it */
            continue;
        }
        struct plot_style st = s->style;
        if (s->marks && s->t && revealed(c, 0)) {
            /* Each mark from its time on; thinned as in a figure. */
            size_t stride = c->stride[k] ? c->stride[k] : 1;
            for (size_t j = 0; j < m && j < s->n; j += stride)
                step_markers(reveal_at(c, s->t[j]), &q[j], 1, 1, &st, c->sp, panel_rect(f));
            free(q);
            continue;
        }
        if (c->o->animated && s->t && !s->marks) {
            /* The whole path, faint: the frames draw the trail over it. */
            st.color.a *= FAINT;
            st.marker = 0;
        }
        if (st.width_pt > 0 && m >= 2) {
            struct dl_item *it = stroke(c->dl, q, m, &st, c->sp);
            it->series = id;
            dl_clip(it, panel_rect(f));
        }
        if (st.marker)
            step_markers(c->dl, q, m, c->stride[k], &st, c->sp, panel_rect(f));
        free(q);
    }
}

static void point_marker(struct ctx *c, struct dl_point q, const struct plot_style *st)
{
    dl_markers(c->dl, &q, 1, st->shape, marker_px(c, st), st->color, white, 0.8 * c->sp);
}

static void draw_points(struct ctx *c, int i)
{
    const struct fig_panel *f = &c->fp[i];
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *pp = &c->p->points.v[k];
        if (pp->panel != i || moves(c, i))
            continue;
        if (!point_shown(f, pp))
            continue; /* outside a user's axis range */
        struct dl_point q = fig_map(f, pp->x, pp->y);
        struct dlist *still = c->dl;
        if (revealed(c, pp->t))
            c->dl = reveal_at(c, pp->t);
        point_marker(c, q, &pp->style);
        c->dl = still;
        struct fig_mark mk = {i, q.x, q.y, marker_px(c, &pp->style) + 0.8 * c->sp};
        ap_vec_push(&c->rep->marks, mk);
    }
}

static void draw_legend(struct ctx *c, int i)
{
    const struct legend_box *L = &c->ps[i].leg;
    if (L->where == LEG_NONE)
        return;
    struct fig_panel *rp = &c->fp[i];
    struct dl_rect b = L->box;
    rp->has_legend = 1;
    rp->legend_px[0] = (int)b.x0;
    rp->legend_px[1] = (int)b.y0;
    rp->legend_px[2] = (int)b.x1;
    rp->legend_px[3] = (int)b.y1;
    /* Opaque: nothing shows through a legend drawn over the data area. */
    dl_rect(c->dl, b, white);
    double fw = snap_width(0.8 * c->sp);
    box_outline(c, b.x0, b.y0, b.x1, b.y1, fw, (struct rgba){0.75f, 0.75f, 0.75f, 1});
    int rows = (L->n + L->ncol - 1) / L->ncol, idx = 0;
    for (size_t e = 0; e < c->p->legend.n; e++) {
        const struct plot_legend *le = &c->p->legend.v[e];
        if (le->panel != i)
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
            dl_rect(c->dl, (struct dl_rect){sx0, round(y - L->row * 0.3), sx1,
                                            round(y + L->row * 0.3)}, st.color);
        if (le->kind == LEGEND_LINE)
            stroke(c->dl, (struct dl_point[2]){{sx0, y}, {sx1, y}}, 2, &st, c->sp);
        int marked = st.marker && (le->series < 0 || c->stride[le->series]);
        if (marked && le->series >= 0)
            step_markers(c->dl, &(struct dl_point){sc, y}, 1, 1, &st, c->sp, b);
        else if (marked)
            point_marker(c, (struct dl_point){sc, y}, &st);
        put_text(c, L->size, c->legend_text[e], sx1 + L->gap, y, 0, 1, ink, TEXT_LEGEND);
        ap_vec_push(&c->rep->legend, ap_strdup(c->legend_text[e]));
    }
}

static void draw_annotations(struct ctx *c)
{
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *pp = &c->p->points.v[k];
        if (!c->ann_ok.v[k])
            continue;
        struct dl_rect b = c->ann_box.v[k];
        const struct fig_panel *f = &c->fp[pp->panel];
        struct dlist *still = c->dl;
        if (revealed(c, pp->t))
            c->dl = reveal_at(c, pp->t);
        int w;
        struct dl_rect ink0 = ink_box(c, c->fs_annot, pp->annotation, 0, 0, 0, &w);
        int bx = (int)lround(b.x0 - ink0.x0), by = (int)lround(b.y0 - ink0.y0);
        if (emit_text(c, c->fs_annot, pp->annotation, bx, by, 0, ink, TEXT_ANNOTATION) &&
            c->ann_ok.v[k] == 2) {
            /* A leader from the marker's edge to the box's nearest point. */
            struct dl_point q = fig_map(f, pp->x, pp->y);
            double nx = clampd(q.x, b.x0, b.x1), ny = clampd(q.y, b.y0, b.y1);
            double dx = nx - q.x, dy = ny - q.y, d = hypot(dx, dy);
            double r = marker_px(c, &pp->style) + 0.15 * c->em;
            double gap = 0.15 * c->em;
            if (d > r + gap)
                segment(c, q.x + dx / d * r, q.y + dy / d * r, nx - dx / d * gap,
                        ny - dy / d * gap, PT_LEADER * c->sp, leader_ink);
        }
        c->dl = still;
    }
}

/* The info box: result lines in the free cell of the panel grid. */
static void draw_info(struct ctx *c)
{
    if (!c->info_ok)
        return;
    /* An animation's results, when the motion has ended. */
    struct dlist *still = c->dl;
    if (revealed(c, fig_time_end(c->p)))
        c->dl = reveal_at(c, fig_time_end(c->p));
    struct dl_rect cell = cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double head = c->fs_info * EM_LABEL;
    int a, d;
    text_metrics(c->o->font, head, &a, &d);
    double x0 = info_left(c);
    double y = cell.y0 + a;
    put_text(c, head, "Results", x0, y, 0, 0, ink, TEXT_INFO);
    y += line_height(c, head) * 0.3 + line_height(c, c->fs_info) * 1.2;
    for (size_t i = 0; i < c->info_lines.n; i++, y += line_height(c, c->fs_info) * 1.2)
        put_text(c, c->fs_info, c->info_lines.v[i], x0, y, 0, 0, ink, TEXT_INFO);
    c->dl = still;
}

static void draw_lines(struct ctx *c, const struct lines *l, double *y, struct rgba col,
                       enum fig_text_role role)
{
    int a, d;
    text_metrics(c->o->font, l->size, &a, &d);
    for (int k = 0; k < l->n; k++) {
        put_text(c, l->size, l->line[k], c->W / 2.0, *y + a, 0.5, 0, col, role);
        *y += a + d;
    }
}

static void draw_header(struct ctx *c)
{
    double y = c->em * EM_PAD;
    if (c->title.n) {
        draw_lines(c, &c->title, &y, ink, TEXT_TITLE);
        if (c->subtitle.n) {
            y += c->em * 0.1;
            draw_lines(c, &c->subtitle, &y, ink, TEXT_TITLE);
        }
        y += c->em * EM_TITLE_GAP;
    }
    if (c->note.n)
        draw_lines(c, &c->note, &y, palette_vermillion, TEXT_NOTE);
}

/* ---- the public entry ---- */

/* Whether p at W x H leaves nothing out; its occupancy grid has as many
 * cells as at the given size, so a trial at 5x costs what one at 1x does. */
static int fits_at(const struct plot *p, const struct fig_opts *o, int W, int H)
{
    struct fig_report scratch;
    memset(&scratch, 0, sizeof scratch);
    struct ctx c;
    ctx_init(&c, p, o, W, H, &scratch);
    c.occ_scale = fmax(1, fmin((double)W / o->width, (double)H / o->height));
    plan(&c);
    int ok = c.dropped.n == 0;
    ctx_free(&c);
    return ok;
}

/* The smallest size, in steps of 10% of the given one, at which nothing is
 * left out: found by bisection over the steps up to 8192 px (a larger
 * figure only has more room), six layouts instead of up to forty. */
static void smallest_fit(const struct plot *p, const struct fig_opts *o, int *w, int *h)
{
    *w = *h = 0;
    int hi = 0;
    for (int k = 1; k <= 40; k++) {
        double f = pow(1.1, k);
        if (ceil(o->width * f) > 8192 || ceil(o->height * f) > 8192)
            break;
        hi = k;
    }
    if (!hi)
        return;
    double fh = pow(1.1, hi);
    if (!fits_at(p, o, (int)ceil(o->width * fh), (int)ceil(o->height * fh)))
        return;
    int lo = 0; /* lo does not fit (the given size), hi does */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        double f = pow(1.1, mid);
        if (fits_at(p, o, (int)ceil(o->width * f), (int)ceil(o->height * f)))
            hi = mid;
        else
            lo = mid;
    }
    double f = pow(1.1, hi);
    *w = (int)ceil(o->width * f);
    *h = (int)ceil(o->height * f);
}

static void warn_dropped(const struct ctx *c, const struct plot *p, const struct fig_opts *o)
{
    char what[512] = "";
    size_t len = 0;
    for (size_t i = 0; i < c->dropped.n; i++)
        len += (size_t)snprintf(what + len, len < sizeof what ? sizeof what - len : 0, "%s%s",
                                i == 0 ? "" : i + 1 == c->dropped.n ? " and " : ", ",
                                c->dropped.v[i]);
    int w, h;
    smallest_fit(p, o, &w, &h);
    char fits[160];
    if (w)
        snprintf(fits, sizeof fits, "%dx%d px (%.0fx%.0f mm at %g dpi) fits", w, h,
                 w / o->dpi * 25.4, h / o->dpi * 25.4, o->dpi);
    else
        snprintf(fits, sizeof fits, "a smaller font_size would help");
    char msg[900];
    snprintf(msg, sizeof msg, "%dx%d px is too small for this figure at %g pt: left out %s; %s",
             o->width, o->height, o->font_pt, what, fits);
    ap_vec_push(&c->rep->warnings, ap_strdup(msg));
}

static void corner_text(const struct fig_opts *o, double size, const char *text,
                        const struct fig_panel *f, struct dlist *dl);

int fig_layout(const struct plot *p, const struct fig_opts *o, struct dlist *dl,
               struct fig_report *rep, struct ap_err *err)
{
    memset(rep, 0, sizeof *rep);
    if (p->panels.n == 0)
        return ap_fail(err, "internal: a figure without panels");
    if (!(o->font_pt > 0) || !(o->dpi > 0))
        return ap_fail(err, "internal: font size and dpi must be positive");
    struct ctx c;
    ctx_init(&c, p, o, o->width, o->height, rep);
    plan(&c);
    rep->font_px = c.em;
    rep->style_px = c.sp;
    rep->clock_panel = c.clock_k;
    rep->clock_box = c.clock_box;
    dl_init(dl, o->width, o->height, white);
    c.dl = dl;
    for (int i = 0; i < c.np; i++) {
        if (o->grid)
            draw_grid(&c, i);
        draw_spheres(&c, i);
        draw_fills(&c, i);
        draw_backdrops(&c, i);
        draw_series(&c, i);
        draw_points(&c, i);
        draw_frame(&c, i);
        draw_colorbar(&c, i);
    }
    for (int i = 0; i < c.np; i++)
        draw_legend(&c, i);
    draw_annotations(&c);
    draw_header(&c);
    draw_info(&c);
    if (p->stamp && p->main_panel >= 0 && p->main_panel < c.np)
        corner_text(o, c.em, p->stamp, &c.fp[p->main_panel], dl);
    for (int i = 0; i < c.np; i++)
        ap_vec_push(&rep->panels, c.fp[i]);
    if (c.dropped.n)
        warn_dropped(&c, p, o);
    ctx_free(&c);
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

/* text on a white box b, at size px, 0.3 em in from its top-left. */
static void boxed_text(const struct fig_opts *o, double size, const char *text,
                       struct dl_rect b, struct dlist *dl)
{
    double pad = 0.3 * size;
    int a, d;
    text_metrics(o->font, size, &a, &d);
    dl_rect(dl, b, white);
    dl_text(dl, o->font, size, text, (int)lround(b.x0 + pad), (int)lround(b.y0 + pad + a), 0,
            ink);
}

/* text boxed in the top-left corner of panel f, at size px. */
static void corner_text(const struct fig_opts *o, double size, const char *text,
                        const struct fig_panel *f, struct dlist *dl)
{
    boxed_text(o, size, text, corner_box(o, size, text, f), dl);
}

/* "t = 1.25 s" in the clock's box (fig_report). */
static void frame_clock(const struct plot *p, const struct fig_report *rep,
                        const struct fig_opts *o, double tau, struct dlist *dl)
{
    char text[64];
    fig_clock_text(p, tau, text, sizeof text);
    boxed_text(o, rep->font_px, text, rep->clock_box, dl);
}

/* The moving content of a frame (plot_motion), drawn into dl: with
 * points 0, its backdrops and series (simplified like data); with points
 * 1, its points. */
static void frame_motion(const struct plot *p, const struct plot *fr,
                         const struct fig_report *rep, int points, struct dlist *dl)
{
    int pn = p->motion.panel;
    if (!p->motion.draw || pn < 0 || (size_t)pn >= rep->panels.n)
        return;
    const struct fig_panel *f = &rep->panels.v[pn];
    double sp = rep->style_px;
    for (size_t k = 0; !points && k < fr->backdrops.n; k++)
        if (fr->backdrops.v[k].panel == pn)
            backdrop(dl, f, &fr->backdrops.v[k], sp);
    for (size_t k = 0; !points && k < fr->series.n; k++) {
        const struct plot_series *s = &fr->series.v[k];
        size_t m;
        struct dl_point *q = map_series(f, s, &m);
        if (s->panel == pn && s->style.width_pt > 0 && m >= 2) {
            struct dl_item *it = stroke(dl, q, m, &s->style, sp);
            it->series = (int)(p->series.n + k); /* data, though not the report's */
            dl_clip(it, panel_rect(f));
        }
        free(q);
    }
    for (size_t k = 0; points && k < fr->points.n; k++) {
        const struct plot_point *pt = &fr->points.v[k];
        if (pt->panel != pn || !point_shown(f, pt))
            continue;
        struct dl_point q = fig_map(f, pt->x, pt->y);
        dl_clip(dl_markers(dl, &q, 1, pt->style.shape, pt->style.marker_pt * sp,
                           pt->style.color, white, 0.8 * sp), panel_rect(f));
    }
}

void fig_trails_map(const struct plot *p, const struct fig_report *rep, struct fig_trails *tr)
{
    tr->n = p->series.n;
    tr->v = ap_calloc(tr->n ? tr->n : 1, sizeof *tr->v);
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->t || !s->n || s->marks || (size_t)s->panel >= rep->panels.n)
            continue;
        const struct fig_panel *fp = &rep->panels.v[s->panel];
        struct fig_trail *t = &tr->v[i];
        t->q = ap_malloc(s->n * sizeof *t->q);
        for (size_t j = 0; j < s->n; j++)
            t->q[j] = fig_map(fp, s->x[j], s->y[j]);
        t->n = s->n;
    }
}

void fig_trails_free(struct fig_trails *tr)
{
    for (size_t i = 0; i < tr->n; i++) {
        free(tr->v[i].q);
        free(tr->v[i].kept);
    }
    free(tr->v);
    memset(tr, 0, sizeof *tr);
}

/* The number of kept indices of t at or before sample k. */
static size_t kept_through(const struct fig_trail *t, size_t k)
{
    size_t lo = 0, hi = t->nkept; /* kept[0, lo) <= k < kept[hi, ...) */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->kept[mid] <= k)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Series i's trail at sample k with its head h into q (room for k + 2
 * points); returns the count. With a simplified trail t it is the kept
 * points through k and the head, so a frame's trail is a prefix of the
 * next one's and its pixels stay put; else every sample through k. */
static size_t trail_points(const struct plot_series *s, const struct fig_panel *fp,
                           const struct fig_trail *t, size_t k, struct dl_point h,
                           int has_head, struct dl_point *q)
{
    size_t m = 0;
    if (t && t->kept) {
        size_t nk = kept_through(t, k);
        for (size_t j = 0; j < nk; j++)
            q[m++] = t->q[t->kept[j]];
        if (!has_head && (m == 0 || t->kept[nk - 1] != k))
            q[m++] = t->q[k];
    } else {
        for (size_t j = 0; j <= k; j++)
            q[m++] = t && t->q ? t->q[j] : fig_map(fp, s->x[j], s->y[j]);
    }
    if (has_head)
        q[m++] = h;
    return m;
}

void fig_frame(const struct plot *p, const struct fig_report *rep, const struct fig_opts *o,
               const struct fig_trails *tr, double tau, struct dlist *dl)
{
    static const struct rgba none = {0, 0, 0, 0};
    dl_init(dl, o->width, o->height, none);
    double sp = rep->style_px;
    struct plot fr; /* what moves besides the trails: under them, its points over */
    plot_init(&fr, NULL);
    if (p->motion.draw)
        p->motion.draw(p->motion.ctx, p->motion.panel, tau, &fr);
    frame_motion(p, &fr, rep, 0, dl);
    /* The balls go over everything else of the frame: kept until then. */
    struct dl_point *balls = ap_malloc((p->series.n ? p->series.n : 1) * sizeof *balls);
    const struct plot_series **ball_of = ap_malloc((p->series.n ? p->series.n : 1) *
                                                   sizeof *ball_of);
    size_t nballs = 0;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->t || s->n == 0 || tau < s->t[0] || s->marks)
            continue; /* not started yet, or marks (the still layer's, or revealed) */
        const struct fig_panel *fp = &rep->panels.v[s->panel];
        const struct fig_trail *t = tr && i < tr->n && tr->v[i].q ? &tr->v[i] : NULL;
        struct dl_rect clip = panel_rect(fp);
        size_t k = tau >= s->t[s->n - 1] ? s->n - 1 : sample_before(s->t, s->n, tau);
        struct dl_point head = {0, 0};
        int has_head = k + 1 < s->n && s->t[k + 1] > s->t[k] && tau > s->t[k];
        if (has_head) {
            /* The head, between two samples. */
            double f = (tau - s->t[k]) / (s->t[k + 1] - s->t[k]);
            head = fig_map(fp, s->x[k] + f * (s->x[k + 1] - s->x[k]),
                           s->y[k] + f * (s->y[k + 1] - s->y[k]));
        }
        struct dl_point *q = ap_malloc((k + 2) * sizeof *q);
        size_t m = trail_points(s, fp, t, k, head, has_head, q);
        if (s->style.width_pt > 0 && m >= 2) {
            struct dl_item *it = stroke(dl, q, m, &s->style, sp);
            /* Data: simplified like a figure's curves, unless it already is. */
            it->series = t && t->kept ? -1 : (int)i;
            dl_clip(it, clip);
        }
        if (s->style.marker && i < rep->series.n) {
            if (t)
                step_markers(dl, t->q, k + 1, rep->series.v[i].marker_stride, &s->style, sp,
                             clip);
            else
                step_markers(dl, q, k + 1, rep->series.v[i].marker_stride, &s->style, sp,
                             clip);
        }
        if (!s->piece || tau <= s->t[s->n - 1]) {
            ball_of[nballs] = s;
            balls[nballs++] = q[m - 1];
        }
        free(q);
    }
    for (size_t i = 0; i < rep->reveals.n; i++)
        if (tau >= rep->reveals.v[i].t)
            dl_append(dl, &rep->reveals.v[i].dl);
    for (size_t i = 0; i < nballs; i++)
        dl_markers(dl, &balls[i], 1, DL_MARKER_CIRCLE, PT_BALL * sp, ball_of[i]->style.color,
                   white, 1.2 * sp);
    free(balls);
    free(ball_of);
    frame_motion(p, &fr, rep, 1, dl);
    plot_free(&fr);
    if (p->clock && rep->clock_panel >= 0)
        frame_clock(p, rep, o, tau, dl);
}

void fig_report_free(struct fig_report *rep)
{
    for (size_t i = 0; i < rep->legend.n; i++)
        free(rep->legend.v[i]);
    for (size_t i = 0; i < rep->series.n; i++)
        free(rep->series.v[i].name);
    for (size_t i = 0; i < rep->texts.n; i++)
        free(rep->texts.v[i].text);
    for (size_t i = 0; i < rep->warnings.n; i++)
        free(rep->warnings.v[i]);
    ap_vec_free(&rep->panels);
    ap_vec_free(&rep->legend);
    ap_vec_free(&rep->series);
    ap_vec_free(&rep->texts);
    ap_vec_free(&rep->warnings);
    ap_vec_free(&rep->marks);
    for (size_t i = 0; i < rep->reveals.n; i++)
        dl_free(&rep->reveals.v[i].dl);
    ap_vec_free(&rep->reveals);
}
