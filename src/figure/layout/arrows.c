/* `vectors`: arrows on the paths for velocity, its components, the
 * acceleration and the forces, each kind at one scale for the whole figure
 * (its frames included), shown by the legend's sample: the sample is the
 * scale bar, as long as the value its entry names.
 *
 * An arrow points where its vector points on screen: the vector's data
 * components are mapped through each axis's own pixels per unit, so a
 * velocity arrow lies along the drawn curve even when the axes differ in
 * scale. Its length is the scale's pixels per unit times the magnitude, the
 * same in every direction. A figure draws them at its time marks, or at
 * five evenly spaced times without them; an animation at the ball, in
 * every frame.
 */
#include "figure/layout/internal.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "core/mem.h"

#define ARROW_TIMES 5        /* a figure's arrows per path without time marks */
#define ARROW_OCC_TIMES 41   /* an animation's arrows, for what the legend avoids */
#define ARROW_SHARE 6.0      /* the longest arrow: this part of the plot's size */
#define PT_ARROW 1.1         /* shaft width, pt; components 0.75 of it */
#define PT_HEAD 6.0          /* head length, pt */
#define HEAD_MIN_PX 6.0      /* ... and px */
#define LABEL_TOUCH 3        /* occupancy cells a label may graze */

/* Legend sample length at the legend's size (legend.c: 2.2 em). */
static double sample_px(const struct ctx *c)
{
    return 2.2 * c->fs_legend;
}

/* The smallest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^n at least v. */
static double nice_at_least(double v)
{
    static const double steps[] = {1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10};
    double unit = pow(10, floor(log10(v)));
    for (size_t k = 0; k < sizeof steps / sizeof *steps; k++)
        if (steps[k] * unit >= v * (1 - 1e-12))
            return steps[k] * unit;
    return 10 * unit;
}

void layout_arrow_state(const struct plot_series *s, double tau, double st[8])
{
    layout_path_state(s, tau, st);
    st[4] = st[5] = st[6] = st[7] = 0;
    if (!s->gx)
        return;
    size_t lo = layout_path_index(s, tau), hi = s->n > 1 ? lo + 1 : lo;
    double h = s->t[hi] - s->t[lo];
    double u = h > 0 ? clampd((tau - s->t[lo]) / h, 0, 1) : 0;
    const double *a[4] = {s->gx, s->gy, s->dx, s->dy};
    for (int j = 0; j < 4; j++)
        if (a[j])
            st[4 + j] = a[j][lo] + (a[j][hi] - a[j][lo]) * u;
    if (!(h > 0) || !s->vx)
        return;
    /* The velocity on the cubic Hermite through both ends' velocities and
     * accelerations (fourth order, as RK4's interpolant), and the
     * acceleration its derivative: drag is what it adds to gravity. */
    double u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
           h11 = u3 - u2;
    double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d01 = (-6 * u2 + 6 * u) / h,
           d11 = 3 * u2 - 2 * u;
    const double *v[2] = {s->vx, s->vy}, *g[2] = {s->gx, s->gy}, *dr[2] = {s->dx, s->dy};
    for (int c = 0; c < 2; c++) {
        double a0 = g[c][lo] + (dr[c] ? dr[c][lo] : 0), a1 = g[c][hi] + (dr[c] ? dr[c][hi] : 0);
        st[2 + c] = h00 * v[c][lo] + h10 * h * a0 + h01 * v[c][hi] + h11 * h * a1;
        double acc = d00 * v[c][lo] + d10 * a0 + d01 * v[c][hi] + d11 * a1;
        if (dr[c])
            st[6 + c] = acc - st[4 + c];
    }
}

/* Whether series s draws arrow k in plot p. */
static int draws(const struct plot *p, const struct plot_series *s, enum plot_arrow k)
{
    if (!(p->vectors & plot_arrow_kinds[k].set) || !s->path || !s->t || !s->vx || s->n < 2)
        return 0;
    if (k == ARROW_ACCELERATION || k == ARROW_WEIGHT)
        return s->gx != NULL && (k == ARROW_ACCELERATION || s->mass > 0);
    if (k == ARROW_DRAG)
        return s->dx != NULL && s->mass > 0;
    return 1;
}

void layout_arrow_scales(struct ctx *c, const double *plot_wh)
{
    const struct plot *p = c->p;
    struct layout_report *rep = c->rep;
    double most[SCALE_COUNT] = {0};
    int panel = -1;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        for (int k = 0; k < ARROW_COUNT; k++) {
            if (!draws(p, s, (enum plot_arrow)k))
                continue;
            if (panel < 0)
                panel = s->panel;
            double *m = &most[plot_arrow_kinds[k].scale];
            for (size_t j = 0; j < s->n; j++) {
                double st[8] = {s->x[j], s->y[j], s->vx[j], s->vy[j],
                                s->gx ? s->gx[j] : 0, s->gy ? s->gy[j] : 0,
                                s->dx ? s->dx[j] : 0, s->dy ? s->dy[j] : 0}, v[2];
                plot_arrow_vector(s, (enum plot_arrow)k, st, v);
                double len = hypot(v[0], v[1]);
                if (isfinite(len) && len > *m)
                    *m = len;
            }
        }
    }
    if (panel < 0)
        return;
    /* The plot's size as planned, or before the plan its grid cell less the
     * room ticks, labels and the title usually take. */
    int cols = p->cols > 0 ? p->cols : 1;
    int rows = (c->np + cols - 1) / cols;
    double w = fmax(c->W / cols - 6 * c->em, 2 * c->em);
    double h = fmax((c->H - 2.5 * c->em) / (rows > 0 ? rows : 1) - 4.5 * c->em, 2 * c->em);
    if (plot_wh && plot_wh[0] > 0 && plot_wh[1] > 0) {
        w = plot_wh[0];
        h = plot_wh[1];
    }
    double want = sqrt(w * h) / ARROW_SHARE;
    for (int k = 0; k < SCALE_COUNT; k++) {
        if (!(most[k] > 0) || !isfinite(most[k]) || !(most[k] < DBL_MAX / sample_px(c)))
            continue;
        rep->arrow_value[k] = nice_at_least(most[k] * sample_px(c) / want);
        rep->arrow_px[k] = sample_px(c) / rep->arrow_value[k];
    }
}

void layout_arrow_warnings(const struct plot *p, struct layout_report *rep)
{
    int paths = 0, accel = 0, mass = 0;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->path || !s->t || !s->vx || s->n < 2)
            continue;
        paths = 1;
        accel |= s->gx != NULL;
        mass |= s->gx && s->mass > 0;
    }
    for (int b = 0; b < 4; b++) {
        if (!(p->vectors_asked & ~p->vectors & (1u << b)))
            continue;
        const char *why = !paths ? "no curve of this figure is a flight with velocities"
                          : b == 3 && accel && !mass
                              ? "forces need a mass, and this task has none (no key m)"
                              : "no path of this figure has an acceleration";
        char msg[200];
        snprintf(msg, sizeof msg, "vectors = %s: nothing drawn, %s", plot_vector_words[b], why);
        vec_push(&rep->warnings, mem_strdup(msg));
    }
}

int layout_arrow_panel(const struct plot *p)
{
    for (size_t i = 0; i < p->series.n; i++)
        for (int k = 0; k < ARROW_COUNT; k++)
            if (draws(p, &p->series.v[i], (enum plot_arrow)k))
                return p->series.v[i].panel;
    return -1;
}

const char *layout_arrow_scale_text(const struct ctx *c, const struct plot_legend *l,
                                    char *buf, size_t n)
{
    enum plot_arrow_scale sc = plot_arrow_kinds[l->arrow].scale;
    /* The scale on the first entry of it. */
    for (size_t e = 0; e < c->p->legend.n; e++) {
        const struct plot_legend *o = &c->p->legend.v[e];
        if (o->kind == LEGEND_ARROW && plot_arrow_kinds[o->arrow].scale == sc) {
            if (o != l || !(c->rep->arrow_value[sc] > 0))
                return NULL;
            break;
        }
    }
    char v[32];
    plot_format(v, sizeof v, c->rep->arrow_value[sc]);
    snprintf(buf, n, " (%s %s)", v, plot_scale_unit[sc]);
    return buf;
}

int layout_arrow_px(const struct layout_report *rep, const struct layout_panel *f,
                    const struct plot_series *s, enum plot_arrow k, const double st[8],
                    double d[2], double *magnitude)
{
    double v[2];
    plot_arrow_vector(s, k, st, v);
    double len = hypot(v[0], v[1]), px = rep->arrow_px[plot_arrow_kinds[k].scale];
    double sx = (f->right - f->left) / (f->x1 - f->x0), sy = (f->bottom - f->top) / (f->y1 - f->y0);
    double ex = v[0] * sx, ey = -v[1] * sy, e = hypot(ex, ey);
    *magnitude = len;
    if (!(len > 0) || !(e > 0) || !isfinite(e) || !(px > 0) || !(len * px >= 1))
        return 0;
    d[0] = ex / e * len * px;
    d[1] = ey / e * len * px;
    return 1;
}

void layout_draw_arrow(struct dlist *dl, struct dlist_point base, const double d[2], struct rgba color,
                  double width, double sp, struct dlist_rect clip)
{
    double len = hypot(d[0], d[1]);
    if (!(len >= 1))
        return;
    double ux = d[0] / len, uy = d[1] / len;
    /* The head keeps its size (at least HEAD_MIN_PX, readable at 6 pt on a
     * screen), but never takes more than 0.6 of a short arrow; it is at
     * least twice the shaft wide. */
    double hl = fmin(fmax(PT_HEAD * sp, HEAD_MIN_PX), 0.6 * len), hw = fmax(0.42 * hl, width);
    struct dlist_point tip = {base.x + d[0], base.y + d[1]};
    struct dlist_point neck = {tip.x - ux * hl * 0.85, tip.y - uy * hl * 0.85};
    /* The shaft's round cap ends at the base, not half a width behind it. */
    struct dlist_point tail = {base.x + ux * width / 2, base.y + uy * width / 2};
    if (len - hl * 0.85 - width / 2 > 0.5) {
        struct plot_style st = plot_line(color, width / sp);
        dlist_clip(layout_stroke(dl, (struct dlist_point[2]){tail, neck}, 2, &st, sp), clip);
    }
    struct dlist_point head[3] = {
        tip,
        {tip.x - ux * hl - uy * hw, tip.y - uy * hl + ux * hw},
        {tip.x - ux * hl + uy * hw, tip.y - uy * hl - ux * hw},
    };
    dlist_clip(dlist_fill(dl, head, 3, color), clip);
}

double layout_arrow_width(enum plot_arrow k, double sp)
{
    return PT_ARROW * sp * (k == ARROW_VX || k == ARROW_VY ? 0.75 : 1);
}

size_t layout_arrow_times(const struct plot *p, const struct plot_series *s, int animated,
                          double **out)
{
    double t0 = s->t[0], t1 = s->t[s->n - 1], span = t1 - t0;
    *out = NULL;
    if (!(span > 0))
        return 0;
    size_t n;
    double step;
    if (animated) {
        n = ARROW_OCC_TIMES;
        step = span / (n - 1);
    } else if (p->time_step > 0) {
        /* At the time marks (at most their cap: draw.c's TIME_MARKS_MAX). */
        double count = floor(span / p->time_step * (1 + 1e-12)) + 1;
        size_t every = count > 2000 ? (size_t)ceil(count / 2000) : 1;
        step = p->time_step * (double)every;
        n = (size_t)floor(span / step * (1 + 1e-12)) + 1;
    } else {
        n = ARROW_TIMES;
        step = span / n; /* the middles of five equal parts */
        t0 += step / 2;
    }
    double *t = mem_malloc(n * sizeof *t);
    for (size_t j = 0; j < n; j++)
        t[j] = fmin(t0 + (double)j * step, t1);
    *out = t;
    return n;
}

/* Where a label of width w (ascent a) goes beside the middle of an arrow
 * from base along d, on side (+1: the normal that points up on screen, or
 * right for an upright arrow; -1 the other): the baseline's start. */
static void label_origin(struct dlist_point base, const double d[2], int side, double w,
                         double a, double gap, int *bx, int *by)
{
    double len = hypot(d[0], d[1]), ux = d[0] / len, uy = d[1] / len;
    double nx = uy, ny = -ux; /* a normal */
    if (ny > 0 || (fabs(ny) < 1e-9 && nx < 0)) {
        nx = -nx;
        ny = -ny;
    }
    nx *= side;
    ny *= side;
    double x = base.x + d[0] / 2 + nx * gap, y = base.y + d[1] / 2 + ny * gap;
    x += nx > 0.3 ? 0 : nx < -0.3 ? -w : -w / 2;
    y += ny > 0.3 ? a : ny < -0.3 ? 0 : a / 2;
    *bx = (int)lround(x);
    *by = (int)lround(y);
}

static void label_text(enum plot_arrow k, double magnitude, char *buf, size_t n)
{
    char v[32];
    plot_format(v, sizeof v, magnitude);
    snprintf(buf, n, "%s %s", v, plot_scale_unit[plot_arrow_kinds[k].scale]);
}

void layout_draw_arrows(struct ctx *c, int i)
{
    const struct plot *p = c->p;
    if (!p->vectors || c->o->animated)
        return;
    const struct layout_panel *f = &c->fp[i];
    struct dlist_rect clip = layout_panel_rect(f);
    for (size_t si = 0; si < p->series.n; si++) {
        const struct plot_series *s = &p->series.v[si];
        if (s->panel != i || !s->vx)
            continue;
        double *times;
        size_t n = s->t && s->n >= 2 ? layout_arrow_times(p, s, 0, &times) : 0;
        for (size_t j = 0; j < n; j++) {
            double st[8];
            layout_arrow_state(s, times[j], st);
            struct dlist_point base = layout_map(f, st[0], st[1]);
            if (!(base.x >= clip.x0 && base.x <= clip.x1 && base.y >= clip.y0 &&
                  base.y <= clip.y1))
                continue; /* outside a user's axis range */
            for (int k = 0; k < ARROW_COUNT; k++) {
                double d[2], mag;
                if (!draws(p, s, (enum plot_arrow)k) ||
                    !layout_arrow_px(c->rep, f, s, (enum plot_arrow)k, st, d, &mag))
                    continue;
                struct rgba col = plot_arrow_kinds[k].color;
                layout_draw_arrow(c->dl, base, d, col, layout_arrow_width((enum plot_arrow)k, c->sp),
                             c->sp, clip);
                struct layout_arrow a = {mem_strdup(s->name), k, times[j], base.x, base.y,
                                      base.x + d[0], base.y + d[1], mag};
                vec_push(&c->rep->arrows, a);
                if (!p->vector_labels)
                    continue;
                struct arrow_label l = {.panel = i, .color = col};
                label_text((enum plot_arrow)k, mag, l.text, sizeof l.text);
                int w;
                struct dlist_rect ink = layout_ink_box(c, c->fs_annot, l.text, 0, 0, 0, &w);
                for (int side = 0; side < 2; side++)
                    label_origin(base, d, side ? -1 : 1, w, -ink.y0, 0.45 * c->em,
                                 &l.bx[side], &l.by[side]);
                vec_push(&c->arrow_labels, l);
            }
        }
        free(times);
    }
}

void layout_draw_arrow_labels(struct ctx *c)
{
    size_t left = 0;
    for (size_t j = 0; j < c->arrow_labels.n; j++) {
        const struct arrow_label *l = &c->arrow_labels.v[j];
        /* The side free of text and the legend that touches the least data:
         * at most LABEL_TOUCH cells of the occupancy grid (a corner grazing
         * a curve's margin), none for a label over a line. */
        int best = -1;
        unsigned best_occ = LABEL_TOUCH + 1;
        for (int side = 0; side < 2; side++) {
            struct dlist_rect b = layout_ink_box(c, c->fs_annot, l->text, l->bx[side],
                                              l->by[side], 0, NULL);
            const struct layout_panel *f = &c->fp[l->panel];
            int ok = b.x0 >= f->left + 1 && b.x1 <= f->right - 1 && b.y0 >= f->top + 1 &&
                     b.y1 <= f->bottom - 1;
            for (size_t i = 0; ok && i < c->rep->texts.n; i++) {
                const int *o = c->rep->texts.v[i].box;
                ok = !(b.x0 < o[2] && o[0] < b.x1 && b.y0 < o[3] && o[1] < b.y1);
            }
            if (ok && f->has_legend)
                ok = !(b.x0 < f->legend_px[2] && f->legend_px[0] < b.x1 &&
                       b.y0 < f->legend_px[3] && f->legend_px[1] < b.y1);
            const struct pstate *s = &c->ps[l->panel];
            unsigned occ = s->has_occ ? occupancy_count(&s->occ, b) : 0;
            if (ok && occ < best_occ) {
                best = side;
                best_occ = occ;
            }
        }
        int ok = best >= 0 && layout_emit_text(c, c->fs_annot, l->text, l->bx[best],
                                               l->by[best], 0, l->color, TEXT_VECTOR_LABEL);
        left += !ok;
    }
    if (left) {
        char msg[160];
        snprintf(msg, sizeof msg, "vector_labels: %zu of %zu arrow labels left out, where "
                 "they would overlap text or data, or leave the plot", left, c->arrow_labels.n);
        vec_push(&c->rep->warnings, mem_strdup(msg));
    }
}

void layout_frame_arrows(const struct plot *p, const struct layout_report *rep,
                         const struct layout_opts *o, size_t si, double tau, struct dlist_point ball,
                         struct dlist *dl)
{
    const struct plot_series *s = &p->series.v[si];
    if (!p->vectors || !s->vx || !s->t || s->n < 2 || (size_t)s->panel >= rep->panels.n)
        return;
    const struct layout_panel *f = &rep->panels.v[s->panel];
    double st[8];
    layout_arrow_state(s, fmin(fmax(tau, s->t[0]), s->t[s->n - 1]), st);
    for (int k = 0; k < ARROW_COUNT; k++) {
        double d[2], mag;
        if (!draws(p, s, (enum plot_arrow)k) ||
            !layout_arrow_px(rep, f, s, (enum plot_arrow)k, st, d, &mag))
            continue;
        struct rgba col = plot_arrow_kinds[k].color;
        layout_draw_arrow(dl, ball, d, col, layout_arrow_width((enum plot_arrow)k, rep->style_px),
                     rep->style_px, layout_panel_rect(f));
        if (!p->vector_labels)
            continue;
        char text[64];
        label_text((enum plot_arrow)k, mag, text, sizeof text);
        double size = rep->font_px * EM_ANNOT;
        int a, dsc, bx, by;
        font_metrics(o->font, size, &a, &dsc);
        label_origin(ball, d, 1, font_width(o->font, size, text), a, 0.45 * rep->font_px, &bx,
                     &by);
        dlist_text(dl, o->font, size, text, bx, by, 0, col);
    }
}

/* fn(u, st, d) for each arrow k of panel i's paths at their times (a
 * figure's, or an animation's 41), st the path's state, d the arrow in the
 * pixels of panel f (which may be a first plan's). */
static void each_arrow(const struct ctx *c, int i, const struct layout_panel *f,
                       void (*fn)(void *u, const double st[8], const double d[2]), void *u)
{
    const struct plot *p = c->p;
    if (!p->vectors)
        return;
    for (size_t si = 0; si < p->series.n; si++) {
        const struct plot_series *s = &p->series.v[si];
        if (s->panel != i || !s->vx || !s->t || s->n < 2)
            continue;
        double *times;
        size_t n = layout_arrow_times(p, s, c->o->animated, &times);
        for (size_t j = 0; j < n; j++) {
            double st[8];
            layout_arrow_state(s, times[j], st);
            for (int k = 0; k < ARROW_COUNT; k++) {
                double d[2], mag;
                if (draws(p, s, (enum plot_arrow)k) &&
                    layout_arrow_px(c->rep, f, s, (enum plot_arrow)k, st, d, &mag))
                    fn(u, st, d);
            }
        }
        free(times);
    }
}

struct extent {
    double *b, keep[4], sx, sy;
};

static void extend(void *u, const double st[8], const double d[2])
{
    struct extent *e = u;
    double *b = e->b;
    if (!(st[0] >= e->keep[0] && st[0] <= e->keep[1] && st[1] >= e->keep[2] &&
          st[1] <= e->keep[3]))
        return; /* its base is not shown */
    double x = st[0] + d[0] / e->sx, y = st[1] - d[1] / e->sy;
    /* The ground and the launch line stay the axes' ends: an arrow into
     * the ground is cut there, as the ball is. */
    b[0] = e->keep[0] == 0 ? 0 : fmin(b[0], x);
    b[1] = fmax(b[1], x);
    b[2] = e->keep[2] == 0 ? 0 : fmin(b[2], y);
    b[3] = fmax(b[3], y);
}

void layout_arrow_extent(const struct ctx *c, int i, const struct layout_panel *f, double b[4])
{
    struct extent e = {b, {b[0], b[1], b[2], b[3]}, (f->right - f->left) / (f->x1 - f->x0),
                       (f->bottom - f->top) / (f->y1 - f->y0)};
    if (e.sx > 0 && e.sy > 0 && isfinite(e.sx) && isfinite(e.sy))
        each_arrow(c, i, f, extend, &e);
}

struct occupy {
    const struct layout_panel *f;
    struct occupancy *occ;
    double r;
};

static void occupy(void *u, const double st[8], const double d[2])
{
    const struct occupy *o = u;
    struct dlist_point base = layout_map(o->f, st[0], st[1]);
    struct dlist_point seg[2] = {base, {base.x + d[0], base.y + d[1]}};
    occupancy_stroke(o->occ, seg, 2, o->r);
}

void layout_occupy_arrows(const struct ctx *c, int i, struct occupancy *occ)
{
    struct occupy o = {&c->fp[i], occ, PT_HEAD * c->sp * 0.4 + 1.5};
    each_arrow(c, i, &c->fp[i], occupy, &o);
}
