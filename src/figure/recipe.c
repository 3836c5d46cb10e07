/* Recipe dispatch and the helpers recipes share. */
#include "figure/recipe.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/ballistic.h"

typedef int (*recipe_fn)(const struct item *, struct plot *, struct quantities *,
                         struct ap_err *);

static const recipe_fn recipes[] = {
    [1] = recipe_simple,   [2] = recipe_analytic, [3] = recipe_target,
    [4] = recipe_maxrange, [5] = recipe_envelope, [6] = recipe_arclength,
    [7] = recipe_rangetime, [8] = recipe_bounce,  [9] = recipe_drag,
};

int recipe_build(const struct item *it, struct plot *p, struct quantities *q,
                 struct ap_err *err)
{
    int t = it->model->task;
    if (t < 1 || (size_t)t >= sizeof recipes / sizeof *recipes || !recipes[t])
        return ap_fail(err, "task %d has no figure recipe", t);
    return recipes[t](it, p, q, err);
}

static const char *symbol_of(const char *key)
{
    if (strcmp(key, "theta") == 0)
        return "\xCE\xB8"; /* θ */
    if (strcmp(key, "dt") == 0)
        return "\xCE\x94t"; /* Δt */
    if (strcmp(key, "rho") == 0)
        return "\xCF\x81"; /* ρ */
    return key;
}

static const char *unit_of(const char *unit)
{
    if (strcmp(unit, "deg") == 0)
        return "\xC2\xB0"; /* ° */
    if (strcmp(unit, "m/s^2") == 0)
        return " m/s\xC2\xB2";
    if (strcmp(unit, "m^2") == 0)
        return " m\xC2\xB2";
    if (strcmp(unit, "kg/m^3") == 0)
        return " kg/m\xC2\xB3";
    return NULL;
}

void recipe_title(const struct item *it, const char *const *keys, char *buf, size_t n)
{
    if (it->title[0]) {
        snprintf(buf, n, "%s", it->title);
        return;
    }
    const struct model_desc *m = it->model;
    size_t len = (size_t)snprintf(buf, n, "Task %d: %s", m->task, m->title);
    for (size_t i = 0; keys && keys[i] && len < n; i++) {
        int k = model_key_index(m, keys[i]);
        if (k < 0)
            continue;
        const char *u = unit_of(m->keys[k].unit);
        char unit[32];
        if (u)
            snprintf(unit, sizeof unit, "%s", u);
        else
            snprintf(unit, sizeof unit, "%s%s", *m->keys[k].unit ? " " : "", m->keys[k].unit);
        char num[64];
        plot_format(num, sizeof num, it->params.v[k].x);
        len += (size_t)snprintf(buf + len, n - len, "%s%s = %s%s", i ? ", " : "  \xE2\x80\x94  ",
                                symbol_of(keys[i]), num, unit);
    }
}

struct launch recipe_launch(const struct item *it)
{
    const struct model_desc *m = it->model;
    struct launch l = {params_get(m, &it->params, "u"),
                       deg2rad(params_get(m, &it->params, "theta")),
                       params_get(m, &it->params, "h"), params_get(m, &it->params, "g")};
    return l;
}

int recipe_flight(struct plot *p, int panel, const char *name, const struct launch *l,
                  size_t n, struct plot_style style, const char *legend)
{
    /* Sampled in time, not x, so near-vertical launches keep their shape. */
    double T = ballistic_flight_time(l);
    double vx = l->u * cos(l->theta), vy = l->u * sin(l->theta);
    double *x = ap_malloc(n * sizeof *x), *y = ap_malloc(n * sizeof *y);
    double *ts = ap_malloc(n * sizeof *ts);
    for (size_t i = 0; i < n; i++) {
        double t = T * (double)i / (double)(n - 1);
        ts[i] = t;
        x[i] = vx * t;
        y[i] = l->h + vy * t - 0.5 * l->g * t * t;
    }
    y[n - 1] = 0;
    int id = plot_series(p, panel, name, x, y, n, style, legend);
    plot_series_time(p, id, ts);
    free(ts);
    free(x);
    free(y);
    return id;
}

struct plot_style recipe_dashed(struct rgba color, double width_pt)
{
    struct plot_style s = plot_line(color, width_pt);
    s.dash_on_pt = 5.5;
    s.dash_off_pt = 3.5;
    return s;
}

void recipe_unreachable(struct plot *p, double u, double u_min)
{
    char a[32], b[32], note[256];
    plot_format(a, sizeof a, u);
    plot_format(b, sizeof b, u_min);
    snprintf(note, sizeof note,
             "Target out of reach: u = %s m/s is below u\xE2\x82\x98\xE1\xB5\xA2\xE2\x82\x99 = "
             "%s m/s; the minimum-speed path is shown", a, b);
    p->note = ap_strdup(note);
}

struct target_params recipe_target_params(const struct item *it)
{
    const struct model_desc *m = it->model;
    struct target_params tp = {params_get(m, &it->params, "X"), params_get(m, &it->params, "Y"),
                               params_get(m, &it->params, "u"), params_get(m, &it->params, "g"),
                               params_get(m, &it->params, "h")};
    return tp;
}

int recipe_ground_panel(struct plot *p)
{
    int pn = plot_panel(p, RECIPE_X_LABEL, RECIPE_Y_LABEL);
    plot_include(p, pn, 0, 0);
    plot_include(p, pn, 1, 0);
    return pn;
}
