/* One figure from the figures of several values of a swept key
 * (overlay.h). */
#include "figure/overlay.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"
#include "figure/colormap.h"

static const struct plot_series *find_series(const struct plot *p, const char *name)
{
    for (size_t i = 0; i < p->series.n; i++)
        if (strcmp(p->series.v[i].name, name) == 0)
            return &p->series.v[i];
    return NULL;
}

static int same_doubles(const double *a, const double *b, size_t n)
{
    return (!a && !b) || (a && b && memcmp(a, b, n * sizeof *a) == 0);
}

static int same_series(const struct plot_series *a, const struct plot_series *b)
{
    return b && a->panel == b->panel && a->n == b->n && same_doubles(a->x, b->x, a->n) &&
           same_doubles(a->y, b->y, a->n);
}

/* Whether series s of the first plot is the same in every plot (the
 * drag-free path of a sweep of the mass): then it is drawn once, as is. */
static int series_invariant(const struct overlay_spec *o, const struct plot_series *s)
{
    for (size_t v = 1; v < o->n; v++)
        if (!same_series(s, find_series(&o->plots[v], s->name)))
            return 0;
    return 1;
}

static int own_view(const struct plot *p, int panel)
{
    return panel >= 0 && (size_t)panel < p->panels.n && p->panels.v[panel].own_view;
}

/* Whether legend entry e of the first plot reads the same in every plot
 * (then it is kept whole: "θ = 60°" of a sweep of u). */
static int legend_invariant(const struct overlay_spec *o, size_t e)
{
    const char *t = o->plots[0].legend.v[e].text;
    for (size_t v = 1; v < o->n; v++)
        if (e >= o->plots[v].legend.n || strcmp(o->plots[v].legend.v[e].text, t) != 0)
            return 0;
    return 1;
}

static int same_rgb(struct rgba a, struct rgba b)
{
    return a.r == b.r && a.g == b.g && a.b == b.b;
}

static int same_point(const struct plot_point *a, const struct plot_point *b)
{
    return a->panel == b->panel && a->x == b->x && a->y == b->y &&
           a->style.shape == b->style.shape && same_rgb(a->style.color, b->style.color);
}

static int point_invariant(const struct overlay_spec *o, size_t j)
{
    const struct plot_point *a = &o->plots[0].points.v[j];
    for (size_t v = 1; v < o->n; v++)
        if (j >= o->plots[v].points.n || !same_point(a, &o->plots[v].points.v[j]))
            return 0;
    return 1;
}

static int fill_invariant(const struct overlay_spec *o, size_t j)
{
    const struct plot_fill *a = &o->plots[0].fills.v[j];
    for (size_t v = 1; v < o->n; v++) {
        if (j >= o->plots[v].fills.n)
            return 0;
        const struct plot_fill *b = &o->plots[v].fills.v[j];
        if (a->n != b->n || !same_doubles(a->x, b->x, a->n) || !same_doubles(a->y, b->y, a->n))
            return 0;
    }
    return 1;
}

static int same_style(struct plot_style a, struct plot_style b)
{
    return same_rgb(a.color, b.color) && a.shape == b.shape && a.marker == b.marker &&
           a.width_pt == b.width_pt;
}

static int line_seen(const struct overlay_spec *o, const char *line)
{
    for (size_t v = 1; v < o->n; v++) {
        int found = 0;
        for (size_t k = 0; k < o->plots[v].info.n && !found; k++)
            found = strcmp(o->plots[v].info.v[k], line) == 0;
        if (!found)
            return 0;
    }
    return 1;
}

struct rgba overlay_color(const struct overlay_spec *o, size_t v)
{
    if (o->pos)
        return colormap_sequential(o->pos[v]);
    return colormap_cycle((int)v);
}

void overlay_dash(int k, double *on_pt, double *off_pt)
{
    static const double dash[][2] = {{0, 0}, {6, 3}, {1.5, 2.5}, {10, 3}, {3, 4.5}};
    const double *d = dash[k % (int)(sizeof dash / sizeof *dash)];
    *on_pt = d[0];
    *off_pt = d[1];
}

/* A curve of a second kind (dashed in a figure of one value, as the
 * drag-free flight) in an overlay of two keys, whose dashes are the second
 * key's: this much thinner instead. */
#define OTHER_KIND_WIDTH 0.5

/* Value v's line style on st: the second swept key's dash; a curve with a
 * dash of its own (another kind) is drawn thinner instead. */
static void value_dash(const struct overlay_spec *o, size_t v, struct plot_style *st)
{
    if (!o->dash || !(st->width_pt > 0))
        return;
    if (st->dash_on_pt > 0)
        st->width_pt *= OTHER_KIND_WIDTH;
    overlay_dash(o->dash[v], &st->dash_on_pt, &st->dash_off_pt);
}

/* Whether value v's markers are drawn: all of them for a few values, the
 * first, middle and last of many. */
static int marks_value(const struct overlay_spec *o, size_t v)
{
    return o->n <= COLORMAP_CYCLE || v == 0 || v == o->n / 2 || v + 1 == o->n;
}

static void copy_panels(struct plot *out, const struct plot *in)
{
    for (size_t i = 0; i < in->panels.n; i++) {
        const struct plot_panel *a = &in->panels.v[i];
        int k = plot_panel(out, a->xlabel, a->ylabel);
        struct plot_panel *b = &out->panels.v[k];
        char *xl = b->xlabel, *yl = b->ylabel;
        *b = *a;
        b->xlabel = xl;
        b->ylabel = yl;
        b->title = a->title ? mem_strdup(a->title) : NULL;
    }
}

/* A copy of series s in out, named name, in style st; returns its index. */
static int copy_series(struct plot *out, const struct plot_series *s, const char *name,
                       struct plot_style st)
{
    int k = plot_series(out, s->panel, name, s->x, s->y, s->n, st, NULL);
    if (s->t)
        plot_series_time(out, k, s->t);
    out->series.v[k].steps = s->steps;
    out->series.v[k].piece = s->piece;
    out->series.v[k].marks = s->marks;
    if (s->path)
        plot_series_path(out, k, s->vx, s->vy);
    if (s->gx)
        plot_series_accel(out, k, s->gx, s->gy, s->dx, s->dy, s->mass);
    return k;
}

/* What the first plot has that every value shares: panels, notes (each
 * different one once), spheres, backdrops and the fills that do not vary. */
static void overlay_shared(struct plot *out, const struct overlay_spec *o)
{
    const struct plot *p0 = &o->plots[0];
    plot_init(out, o->title);
    out->cols = p0->cols;
    out->main_panel = p0->main_panel;
    out->clock = p0->clock;
    out->clock_panel = p0->clock_panel;
    copy_panels(out, p0);
    for (size_t v = 0; v < o->n; v++) {
        const char *nt = o->plots[v].note;
        if (!nt || (out->note && strstr(out->note, nt)))
            continue;
        size_t len = (out->note ? strlen(out->note) + 2 : 0) + strlen(nt) + 1;
        char *s = mem_malloc(len);
        snprintf(s, len, "%s%s%s", out->note ? out->note : "", out->note ? "; " : "", nt);
        free(out->note);
        out->note = s;
    }
    for (size_t i = 0; i < p0->spheres.n; i++) {
        const struct plot_sphere *s = &p0->spheres.v[i];
        plot_sphere(out, s->panel, s->distance, s->scale, s->color);
    }
    for (size_t i = 0; i < p0->backdrops.n; i++) {
        const struct plot_backdrop *b = &p0->backdrops.v[i];
        plot_backdrop(out, b->panel, b->x, b->y, b->n, b->style);
    }
    for (size_t i = 0; i < p0->fills.n; i++)
        if (fill_invariant(o, i)) {
            const struct plot_fill *f = &p0->fills.v[i];
            plot_fill(out, f->panel, f->x, f->y, f->n, f->color, NULL);
        }
}

/* Each value's own series, in its colour (and dashes); returns the first
 * plot's first such series, whose style the value legend takes. */
static const struct plot_series *overlay_own_series(struct plot *out, const struct overlay_spec *o,
                                                    const char *inv)
{
    const struct plot *p0 = &o->plots[0];
    const struct plot_series *first_own = NULL;
    for (size_t v = 0; v < o->n; v++) {
        const struct plot *pv = &o->plots[v];
        for (size_t i = 0; i < pv->series.n; i++) {
            const struct plot_series *s = &pv->series.v[i];
            const struct plot_series *s0 = find_series(p0, s->name);
            if ((s0 && inv[s0 - p0->series.v]) || (v > 0 && own_view(p0, s->panel)))
                continue;
            struct plot_style st = s->style;
            float a = st.color.a;
            st.color = overlay_color(o, v);
            st.color.a = a;
            value_dash(o, v, &st);
            char name[160];
            snprintf(name, sizeof name, "%s[%s]", s->name, o->ids[v]);
            copy_series(out, s, name, st);
            if (!first_own)
                first_own = s;
        }
    }
    return first_own;
}

/* Points: shared ones once with their annotation (pinv[j] set for them);
 * each value's own in its colour, unannotated (the first, middle and
 * last of many). */
static void overlay_points(struct plot *out, const struct overlay_spec *o, char *pinv)
{
    const struct plot *p0 = &o->plots[0];
    size_t np0 = p0->points.n;
    for (size_t j = 0; j < np0; j++) {
        pinv[j] = (char)point_invariant(o, j);
        if (pinv[j]) {
            const struct plot_point *pt = &p0->points.v[j];
            plot_point(out, pt->panel, pt->x, pt->y, pt->style, pt->annotation, NULL);
            plot_point_time(out, pt->t);
        }
    }
    for (size_t v = 0; v < o->n; v++) {
        const struct plot *pv = &o->plots[v];
        for (size_t j = 0; marks_value(o, v) && j < pv->points.n; j++) {
            if ((j < np0 && pinv[j]) || (v > 0 && own_view(p0, pv->points.v[j].panel)))
                continue;
            struct plot_style st = pv->points.v[j].style;
            st.color = overlay_color(o, v);
            plot_point(out, pv->points.v[j].panel, pv->points.v[j].x, pv->points.v[j].y, st,
                       NULL, NULL);
            plot_point_time(out, pv->points.v[j].t);
        }
    }
}

/* The legend of what is shared: the first plot's entries for the shared
 * series (inv, moved: where copy_series put them), points (pinv), fills
 * and its own lines; one grey entry for each kind of value-dependent
 * curve or point when there are several kinds. */
static void overlay_shared_legend(struct plot *out, const struct overlay_spec *o, const char *inv,
                                  const int *moved, const char *pinv)
{
    const struct plot *p0 = &o->plots[0];
    size_t np0 = p0->points.n;
    int own_kinds = 0;
    for (size_t e = 0; e < p0->legend.n; e++) {
        const struct plot_legend *le = &p0->legend.v[e];
        own_kinds += le->series >= 0 && !inv[le->series];
    }
    char *used = mem_calloc(np0 ? np0 : 1, 1);
    for (size_t e = 0; e < p0->legend.n; e++) {
        const struct plot_legend *le = &p0->legend.v[e];
        if (le->series >= 0) {
            if (inv[le->series]) {
                plot_legend_entry(out, le->panel, le->text, le->kind, le->style);
                out->legend.v[out->legend.n - 1].series = moved[le->series];
            } else if (own_kinds >= 2) {
                struct plot_style st = le->style;
                st.color = palette_grey;
                if (o->dash && st.dash_on_pt > 0) {
                    /* Thin and solid: the dashes are the second key's. */
                    st.width_pt *= OTHER_KIND_WIDTH;
                    st.dash_on_pt = st.dash_off_pt = 0;
                }
                char *k = legend_invariant(o, e) ? mem_strdup(le->text)
                                                 : plot_kind_text(le->text);
                plot_legend_entry(out, le->panel, k, le->kind, st);
                free(k);
            }
            continue;
        }
        if (le->kind == LEGEND_MARKER) {
            /* The point it names: the first unnamed one of its style. */
            size_t j = 0;
            while (j < np0 && (used[j] || !same_style(p0->points.v[j].style, le->style)))
                j++;
            if (j < np0)
                used[j] = 1;
            struct plot_style st = le->style;
            char *k = NULL;
            if (j < np0 && !pinv[j]) {
                st.color = palette_grey;
                k = legend_invariant(o, e) ? mem_strdup(le->text) : plot_kind_text(le->text);
            }
            plot_legend_entry(out, le->panel, k ? k : le->text, le->kind, st);
            free(k);
            continue;
        }
        int keep = 1;
        for (size_t j = 0; le->kind == LEGEND_FILL && j < p0->fills.n; j++)
            if (same_rgb(p0->fills.v[j].color, le->style.color) && !fill_invariant(o, j))
                keep = 0;
        if (keep)
            plot_legend_entry(out, le->panel, le->text, le->kind, le->style);
    }
    free(used);
}

/* One legend entry a value (a colour swatch, with the second key's line
 * style), or a colour bar for many ordered values. */
static void overlay_values_legend(struct plot *out, const struct overlay_spec *o,
                                  const struct plot_series *first_own)
{
    if (o->n <= COLORMAP_CYCLE || !o->pos || o->dash) {
        struct plot_style st = first_own ? first_own->style : plot_line(palette_black, 1.5);
        if (!(st.width_pt > 0))
            st.width_pt = 1.5;
        st.marker = 0;
        for (size_t v = 0; v < o->n; v++) {
            /* A colour swatch, whatever the curve's dashes, but for the
             * line style of a second swept key. */
            st.dash_on_pt = st.dash_off_pt = 0;
            value_dash(o, v, &st);
            st.color = overlay_color(o, v);
            plot_legend_entry(out, out->main_panel, o->labels[v], LEGEND_LINE, st);
        }
    } else {
        out->colorbar.label = mem_strdup(o->bar_label);
        out->colorbar.panel = out->main_panel;
        out->colorbar.lo = o->bar_lo;
        out->colorbar.hi = o->bar_hi;
    }
}

void overlay_plot(struct plot *out, const struct overlay_spec *o)
{
    const struct plot *p0 = &o->plots[0];
    overlay_shared(out, o);
    /* Series: the ones every value shares once, as they are, with their
     * legend; then each value's own in its colour. */
    size_t n0 = p0->series.n;
    char *inv = mem_calloc(n0 ? n0 : 1, 1);
    int *moved = mem_malloc((n0 ? n0 : 1) * sizeof *moved);
    for (size_t i = 0; i < n0; i++) {
        inv[i] = (char)series_invariant(o, &p0->series.v[i]);
        moved[i] = inv[i] ? copy_series(out, &p0->series.v[i], p0->series.v[i].name,
                                        p0->series.v[i].style)
                          : -1;
    }
    const struct plot_series *first_own = overlay_own_series(out, o, inv);
    char *pinv = mem_calloc(p0->points.n ? p0->points.n : 1, 1);
    overlay_points(out, o, pinv);
    overlay_shared_legend(out, o, inv, moved, pinv);
    overlay_values_legend(out, o, first_own);
    for (size_t k = 0; k < p0->info.n; k++)
        if (line_seen(o, p0->info.v[k]))
            plot_info(out, p0->info.v[k]);
    free(inv);
    free(moved);
    free(pinv);
}
