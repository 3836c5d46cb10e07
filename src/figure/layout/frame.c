/* An animation's frames: over the still layer layout_figure drew, each frame
 * draws every timed curve's trail up to its time, a ball at its head, the
 * panel's moving content (plot_motion), what has been revealed, and the
 * clock.
 */
#include "figure/layout/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "core/mem.h"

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

double layout_time_end(const struct plot *p)
{
    double end = 0;
    for (size_t i = 0; i < p->series.n; i++)
        if (p->series.v[i].t && p->series.v[i].n)
            end = fmax(end, p->series.v[i].t[p->series.v[i].n - 1]);
    return end;
}

/* text on a white box b, at size px, 0.3 em in from its top-left. */
static void boxed_text(const struct layout_opts *o, double size, const char *text,
                       struct dlist_rect b, struct dlist *dl)
{
    double pad = 0.3 * size;
    int a, d;
    font_metrics(o->font, size, &a, &d);
    dlist_rect(dl, b, layout_white);
    double y = b.y0 + pad + a;
    for (const char *l = text; l; y += LAYOUT_BOX_LEADING * (a + d)) {
        const char *nl = strchr(l, '\n');
        char line[256];
        snprintf(line, sizeof line, "%.*s", nl ? (int)(nl - l) : (int)strlen(l), l);
        dlist_text(dl, o->font, size, line, (int)lround(b.x0 + pad), (int)lround(y), 0, layout_ink);
        l = nl ? nl + 1 : NULL;
    }
}

/* text boxed in the top-left corner of panel f, at size px. */
void layout_corner_text(const struct layout_opts *o, double size, const char *text,
                        const struct layout_panel *f, struct dlist *dl)
{
    boxed_text(o, size, text, layout_corner_box(o, size, text, f), dl);
}

/* "t = 1.25 s" in the clock's box (layout_report). */
static void frame_clock(const struct plot *p, const struct layout_report *rep,
                        const struct layout_opts *o, double tau, struct dlist *dl)
{
    char text[512];
    layout_clock_text(p, tau, text, sizeof text);
    boxed_text(o, rep->font_px, text, rep->clock_box, dl);
}

/* The moving content of a frame (plot_motion), drawn into dl: with
 * points 0, its backdrops and series (simplified like data); with points
 * 1, its points. */
static void frame_motion(const struct plot *p, const struct plot *fr,
                         const struct layout_report *rep, int points, struct dlist *dl)
{
    int pn = p->motion.panel;
    if (!p->motion.draw || pn < 0 || (size_t)pn >= rep->panels.n)
        return;
    const struct layout_panel *f = &rep->panels.v[pn];
    double sp = rep->style_px;
    for (size_t k = 0; !points && k < fr->backdrops.n; k++)
        if (fr->backdrops.v[k].panel == pn)
            layout_backdrop(dl, f, &fr->backdrops.v[k], sp);
    for (size_t k = 0; !points && k < fr->series.n; k++) {
        const struct plot_series *s = &fr->series.v[k];
        size_t m;
        struct dlist_point *q = layout_map_series(f, s, &m);
        if (s->panel == pn && s->style.width_pt > 0 && m >= 2) {
            /* Data, though not the report's. */
            layout_curve(p, pn, dl, q, m, &s->style, sp, layout_panel_rect(f),
                         (int)(p->series.n + k));
        }
        free(q);
    }
    for (size_t k = 0; points && k < fr->points.n; k++) {
        const struct plot_point *pt = &fr->points.v[k];
        if (pt->panel != pn || !layout_point_shown(f, pt))
            continue;
        struct dlist_point q = layout_map(f, pt->x, pt->y);
        dlist_clip(dlist_markers(dl, &q, 1, pt->style.shape, pt->style.marker_pt * sp,
                           pt->style.color, layout_white, 0.8 * sp), layout_panel_rect(f));
    }
}

void layout_trails_map(const struct plot *p, const struct layout_report *rep, struct layout_trails *tr)
{
    tr->n = p->series.n;
    tr->v = mem_calloc(tr->n ? tr->n : 1, sizeof *tr->v);
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->t || !s->n || s->marks || (size_t)s->panel >= rep->panels.n)
            continue;
        const struct layout_panel *fp = &rep->panels.v[s->panel];
        struct layout_trail *t = &tr->v[i];
        t->q = mem_malloc(s->n * sizeof *t->q);
        for (size_t j = 0; j < s->n; j++)
            t->q[j] = layout_map(fp, s->x[j], s->y[j]);
        t->n = s->n;
    }
}

void layout_trails_free(struct layout_trails *tr)
{
    for (size_t i = 0; i < tr->n; i++) {
        free(tr->v[i].q);
        free(tr->v[i].kept);
    }
    free(tr->v);
    memset(tr, 0, sizeof *tr);
}

/* The number of kept indices of t at or before sample k. */
static size_t kept_through(const struct layout_trail *t, size_t k)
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
static size_t trail_points(const struct plot_series *s, const struct layout_panel *fp,
                           const struct layout_trail *t, size_t k, struct dlist_point h,
                           int has_head, struct dlist_point *q)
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
            q[m++] = t && t->q ? t->q[j] : layout_map(fp, s->x[j], s->y[j]);
    }
    if (has_head)
        q[m++] = h;
    return m;
}

void layout_frame(const struct plot *p, const struct layout_report *rep, const struct layout_opts *o,
               const struct layout_trails *tr, double tau, struct dlist *dl)
{
    static const struct rgba none = {0, 0, 0, 0};
    dlist_init(dl, o->width, o->height, none);
    double sp = rep->style_px;
    struct plot fr; /* what moves besides the trails: under them, its points over */
    plot_init(&fr, NULL);
    if (p->motion.draw)
        p->motion.draw(p->motion.ctx, p->motion.panel, tau, &fr);
    frame_motion(p, &fr, rep, 0, dl);
    /* The balls go over everything else of the frame: kept until then. */
    struct dlist_point *balls = mem_malloc((p->series.n ? p->series.n : 1) * sizeof *balls);
    const struct plot_series **ball_of = mem_malloc((p->series.n ? p->series.n : 1) *
                                                   sizeof *ball_of);
    size_t nballs = 0;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->t || s->n == 0 || tau < s->t[0] || s->marks)
            continue; /* not started yet, or marks (the still layer's, or revealed) */
        const struct layout_panel *fp = &rep->panels.v[s->panel];
        const struct layout_trail *t = tr && i < tr->n && tr->v[i].q ? &tr->v[i] : NULL;
        struct dlist_rect clip = layout_panel_rect(fp);
        size_t k = tau >= s->t[s->n - 1] ? s->n - 1 : sample_before(s->t, s->n, tau);
        struct dlist_point head = {0, 0};
        int has_head = k + 1 < s->n && s->t[k + 1] > s->t[k] && tau > s->t[k];
        if (has_head) {
            /* The head, between two samples. */
            double f = (tau - s->t[k]) / (s->t[k + 1] - s->t[k]);
            head = layout_map(fp, s->x[k] + f * (s->x[k + 1] - s->x[k]),
                           s->y[k] + f * (s->y[k + 1] - s->y[k]));
        }
        struct dlist_point *q = mem_malloc((k + 2) * sizeof *q);
        size_t m = trail_points(s, fp, t, k, head, has_head, q);
        if (s->style.width_pt > 0 && m >= 2) {
            /* Data: simplified like a figure's curves, unless it already is. */
            layout_curve(p, s->panel, dl, q, m, &s->style, sp, clip, t && t->kept ? -1 : (int)i);
        }
        if (s->style.marker && i < rep->series.n) {
            struct layout_marks mk = {rep->series.v[i].marker_at, rep->series.v[i].n_markers};
            layout_step_markers(dl, t ? t->q : q, k + 1, &mk, &s->style, sp, clip);
        }
        if (!s->piece || tau <= s->t[s->n - 1]) {
            ball_of[nballs] = s;
            balls[nballs++] = q[m - 1];
        }
        free(q);
    }
    for (size_t i = 0; i < rep->reveals.n; i++)
        if (tau >= rep->reveals.v[i].t)
            dlist_append(dl, &rep->reveals.v[i].dl);
    for (size_t i = 0; i < nballs; i++)
        dlist_markers(dl, &balls[i], 1, DLIST_MARKER_CIRCLE, PT_BALL * sp, ball_of[i]->style.color,
                   layout_white, 1.2 * sp);
    for (size_t i = 0; i < nballs; i++)
        layout_frame_arrows(p, rep, o, (size_t)(ball_of[i] - p->series.v), tau, balls[i], dl);
    free(balls);
    free(ball_of);
    frame_motion(p, &fr, rep, 1, dl);
    plot_free(&fr);
    if (p->clock && rep->clock_panel >= 0)
        frame_clock(p, rep, o, tau, dl);
}
