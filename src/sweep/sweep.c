/* A sweep's runs and figures (sweep.h). */
#include "sweep/sweep.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure/overlay.h"
#include "task/task.h"
#include "core/mem.h"

void sweep_label(const struct item *it, size_t i, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = 0;
    for (int j = 0; j < it->sweep.nkeys && len < n; j++) {
        char one[96];
        const struct param_value *pv = &it->params.v[it->sweep.key[j]];
        task_value_label(it->task, it->sweep.key[j], scene_sweep_value(it, i, j),
                         plot_list_decimals(pv->list, pv->n), one, sizeof one);
        len += (size_t)snprintf(buf + len, n - len, "%s%s", j ? ", " : "", one);
    }
}

/* v in 15 significant digits, or 16 or 17 when those are needed to read
 * back as v (so two values have two names). */
static void exact_number(char *buf, size_t n, double v)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, n, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* key<sep>value for each swept key, joined by join. */
static void key_values(const struct item *it, size_t i, const char *sep, const char *join,
                       char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = 0;
    for (int j = 0; j < it->sweep.nkeys && len < n; j++) {
        char num[40];
        exact_number(num, sizeof num, scene_sweep_value(it, i, j));
        len += (size_t)snprintf(buf + len, n - len, "%s%s%s%s", j ? join : "",
                                it->task->keys[it->sweep.key[j]].name, sep, num);
    }
}

void sweep_file_part(const struct item *it, size_t i, char *buf, size_t n)
{
    key_values(it, i, "-", "_", buf, n);
}

void sweep_id(const struct item *it, size_t i, char *buf, size_t n)
{
    key_values(it, i, "=", ",", buf, n);
}

/* The item's params at combination i, each swept key a single value (so
 * the default title shows it). */
static struct params single(const struct item *it, size_t i)
{
    struct params p = it->params;
    for (int j = 0; j < it->sweep.nkeys; j++) {
        struct param_value *v = &p.v[it->sweep.key[j]];
        v->x = scene_sweep_value(it, i, j);
        v->list = NULL;
        v->n = 0;
        v->step = 0;
    }
    return p;
}

/* What panel (-1: each plot's main panel) spans in any of plots[0..n). */
static void union_bounds(const struct plot *plots, size_t n, int panel, double u[4])
{
    u[0] = u[2] = DBL_MAX;
    u[1] = u[3] = -DBL_MAX;
    for (size_t i = 0; i < n; i++) {
        int pn = panel < 0 ? plots[i].main_panel : panel;
        if ((size_t)pn >= plots[i].panels.n)
            continue;
        double b[4];
        plot_bounds(&plots[i], pn, b);
        u[0] = fmin(u[0], b[0]);
        u[1] = fmax(u[1], b[1]);
        u[2] = fmin(u[2], b[2]);
        u[3] = fmax(u[3], b[3]);
    }
}

/* Make panel of p span u on each axis that has anything. */
static void include_bounds(struct plot *p, int panel, const double u[4])
{
    for (int a = 0; a < 2; a++)
        if (u[2 * a] <= u[2 * a + 1]) {
            plot_include(p, panel, a, u[2 * a]);
            plot_include(p, panel, a, u[2 * a + 1]);
        }
}

int sweep_build(const struct item *it, int shared, struct plot *plots, struct quantities *q,
                struct ap_err *err)
{
    size_t n = it->sweep.count;
    for (size_t i = 0; i < n; i++) {
        struct params p = single(it, i);
        memset(&q[i], 0, sizeof q[i]);
        if (task_build(it->task, &p, it->sweep.args[i], it->title, &plots[i], &q[i], err)) {
            char what[160];
            sweep_label(it, i, what, sizeof what);
            char msg[sizeof err->msg];
            snprintf(msg, sizeof msg, "%.*s (at %s)", (int)(sizeof msg - sizeof what - 8),
                     err->msg, what);
            snprintf(err->msg, sizeof err->msg, "%s", msg);
            quantity_free(&q[i]);
            for (size_t k = 0; k < i; k++) {
                plot_free(&plots[k]);
                quantity_free(&q[k]);
            }
            return -1;
        }
    }
    if (!shared)
        return 0;
    /* Each panel spans, in every figure, what it spans in any. */
    for (size_t pn = 0; pn < plots[0].panels.n; pn++) {
        double u[4];
        union_bounds(plots, n, (int)pn, u);
        for (size_t i = 0; i < n; i++)
            if (pn < plots[i].panels.n)
                include_bounds(&plots[i], (int)pn, u);
    }
    return 0;
}

/* panels: each value's main panel, side by side with the same axes, each
 * titled with its value; the legend of the first. */
static void combine_panels(const struct item *it, const struct plot *plots, const char *title,
                           struct plot *out)
{
    size_t n = it->sweep.count;
    plot_init(out, title);
    out->cols = n <= 3 ? (int)n : n <= 4 ? 2 : n <= 9 ? 3 : (int)ceil(sqrt((double)n));
    double u[4];
    union_bounds(plots, n, -1, u);
    for (size_t i = 0; i < n; i++) {
        const struct plot *p = &plots[i];
        int m = p->main_panel;
        const struct plot_panel *src = &p->panels.v[m];
        int k = plot_panel(out, src->xlabel, src->ylabel);
        struct plot_panel *dst = &out->panels.v[k];
        dst->exact_x = src->exact_x;
        dst->exact_y = src->exact_y;
        dst->equal = src->equal;
        char label[160];
        sweep_label(it, i, label, sizeof label);
        dst->title = mem_strdup(label);
        include_bounds(out, k, u);
        for (size_t s = 0; s < p->series.n; s++) {
            const struct plot_series *se = &p->series.v[s];
            if (se->panel != m)
                continue;
            char name[200], idv[160];
            sweep_id(it, i, idv, sizeof idv);
            snprintf(name, sizeof name, "%s[%s]", se->name, idv);
            int id = plot_series(out, k, name, se->x, se->y, se->n, se->style, NULL);
            if (se->t)
                plot_series_time(out, id, se->t);
            out->series.v[id].steps = se->steps;
            out->series.v[id].marks = se->marks;
            for (size_t e = 0; i == 0 && e < p->legend.n; e++)
                if (p->legend.v[e].series == (int)s) {
                    plot_legend_entry(out, k, p->legend.v[e].text, p->legend.v[e].kind,
                                      p->legend.v[e].style);
                    out->legend.v[out->legend.n - 1].series = id;
                }
        }
        for (size_t j = 0; j < p->points.n; j++)
            if (p->points.v[j].panel == m)
            {
                plot_point(out, k, p->points.v[j].x, p->points.v[j].y, p->points.v[j].style,
                           NULL, NULL);
                plot_point_time(out, p->points.v[j].t);
            }
        /* The first panel's legend names the kinds of points too. */
        for (size_t e = 0; i == 0 && e < p->legend.n; e++) {
            const struct plot_legend *le = &p->legend.v[e];
            if (le->panel != m || le->series >= 0)
                continue;
            char *kind = plot_kind_text(le->text);
            plot_legend_entry(out, k, kind, le->kind, le->style);
            free(kind);
        }
        for (size_t b = 0; b < p->backdrops.n; b++)
            if (p->backdrops.v[b].panel == m)
                plot_backdrop(out, k, p->backdrops.v[b].x, p->backdrops.v[b].y,
                              p->backdrops.v[b].n, p->backdrops.v[b].style);
        if (p->note && !out->note)
            out->note = mem_strdup(p->note);
    }
    out->main_panel = 0;
}

void sweep_combine(const struct item *it, const struct plot *plots, struct plot *out)
{
    size_t n = it->sweep.count;
    char title[512];
    if (*it->title)
        snprintf(title, sizeof title, "%s", it->title);
    else
        task_title(it->task, &it->params, title, sizeof title);
    if (it->sweep.mode == SWEEP_PANELS) {
        combine_panels(it, plots, title, out);
        task_set_title_short(it->task, &it->params, out);
        return;
    }
    char **labels = mem_malloc(n * sizeof *labels), **ids = mem_malloc(n * sizeof *ids);
    double *pos = mem_malloc(n * sizeof *pos);
    const struct param_value *v0 = &it->params.v[it->sweep.key[0]];
    double lo = v0->list[0], hi = v0->list[0];
    for (size_t k = 1; k < v0->n; k++) {
        lo = fmin(lo, v0->list[k]);
        hi = fmax(hi, v0->list[k]);
    }
    for (size_t i = 0; i < n; i++) {
        char buf[160];
        sweep_label(it, i, buf, sizeof buf);
        labels[i] = mem_strdup(buf);
        sweep_id(it, i, buf, sizeof buf);
        ids[i] = mem_strdup(buf);
        pos[i] = hi > lo ? (scene_sweep_value(it, i, 0) - lo) / (hi - lo) : 0;
    }
    char bar[96];
    task_key_label(it->task, it->sweep.key[0], bar, sizeof bar);
    _Static_assert(SWEEP_LINE_STYLES == OVERLAY_DASHES, "validation knows the line styles");
    /* A second key: its value's index, as a line style. */
    int *dash = it->sweep.nkeys == 2 ? mem_malloc(n * sizeof *dash) : NULL;
    const struct param_value *v1 = dash ? &it->params.v[it->sweep.key[1]] : NULL;
    for (size_t i = 0; dash && i < n; i++)
        dash[i] = (int)(i % v1->n); /* the second key varies fastest */
    struct overlay_spec o = {n, plots, labels, ids, pos, dash, bar, lo, hi, title};
    overlay_plot(out, &o);
    task_set_title_short(it->task, &it->params, out);
    for (size_t i = 0; i < n; i++) {
        free(labels[i]);
        free(ids[i]);
    }
    free(labels);
    free(ids);
    free(pos);
    free(dash);
}
