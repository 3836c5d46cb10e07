/* Task 7 figure: panel 1 r(t) for every angle, panel 2 y(x) for every
 * angle, continued below the launch height; local maxima of r marked with
 * triangles and minima with squares on both panels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/rangetime.h"

int recipe_rangetime(const struct item *it, struct plot *p, struct quantities *q,
                     struct ap_err *err)
{
    const struct model_desc *m = it->model;
    double u = params_get(m, &it->params, "u"), g = params_get(m, &it->params, "g");
    double h = params_get(m, &it->params, "h"), t_end = params_get(m, &it->params, "t_end");
    const struct param_value *angles = &it->params.v[model_key_index(m, "angles")];

    static const char *const keys[] = {"u", "g", "h", "t_end", NULL};
    char title[512], text[256], a[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    p->cols = 2;
    int p1 = plot_panel(p, "Time t (s)", "Distance r (m)");
    p->panels.v[p1].title = ap_strdup("Distance from the launch point against time");
    plot_include(p, p1, 0, 0);
    plot_include(p, p1, 1, 0);
    p->panels.v[p1].exact_x = 1; /* 0..t_end */
    int p2 = plot_panel(p, RECIPE_X_LABEL, RECIPE_Y_LABEL);
    p->panels.v[p2].title = ap_strdup("Trajectories, continued below the launch height");
    plot_include(p, p2, 0, 0);
    p->main_panel = p2; /* the user's xlim/ylim/labels mean the trajectories */

    static const struct rgba *const colours[] = {&palette_blue, &palette_vermillion,
                                                 &palette_green, &palette_orange,
                                                 &palette_sky, &palette_purple, &palette_black,
                                                 &palette_grey};
    struct plot_style maxs = plot_marker(palette_black, DL_MARKER_TRIANGLE, RECIPE_POINT_PT);
    struct plot_style mins = plot_marker(palette_black, DL_MARKER_SQUARE, RECIPE_POINT_PT * 0.9);
    size_t n = 1000;
    double *t = malloc(n * sizeof *t), *r = malloc(n * sizeof *r), *x = malloc(n * sizeof *x),
           *y = malloc(n * sizeof *y);
    int any = 0;
    int decimals = plot_list_decimals(angles->list, angles->n);
    quantities_add_records(q, "extrema");
    for (size_t k = 0; k < angles->n; k++) {
        double th = deg2rad(angles->list[k]);
        for (size_t i = 0; i < n; i++) {
            t[i] = t_end * (double)i / (double)(n - 1);
            r[i] = rangetime_r(u, th, g, t[i]);
            x[i] = u * cos(th) * t[i];
            y[i] = h + u * sin(th) * t[i] - 0.5 * g * t[i] * t[i];
        }
        struct plot_style st = plot_line(*colours[k % 8], RECIPE_LINE_PT * 0.9);
        plot_format_fixed(a, sizeof a, angles->list[k], decimals);
        snprintf(text, sizeof text, RECIPE_THETA " = %s" RECIPE_DEG, a);
        char name[32];
        snprintf(name, sizeof name, "r_%zu", k);
        plot_series_time(p, plot_series(p, p1, name, t, r, n, st, text), t);
        snprintf(name, sizeof name, "y_%zu", k);
        plot_series_time(p, plot_series(p, p2, name, x, y, n, st, NULL), t);

        struct rt_extremum e;
        if (!rangetime_extrema(u, th, g, &e))
            continue;
        struct qrecord *rec = quantities_add_record(q, "extrema");
        qrecord_set(rec, "theta", e.theta_deg);
        qrecord_set(rec, "t_max", e.t_max);
        qrecord_set(rec, "r_max", e.r_max);
        qrecord_set(rec, "x_max", e.x_max);
        qrecord_set(rec, "y_max", e.y_max);
        qrecord_set(rec, "t_min", e.t_min);
        qrecord_set(rec, "r_min", e.r_min);
        qrecord_set(rec, "x_min", e.x_min);
        qrecord_set(rec, "y_min", e.y_min);
        /* Marked where they fall inside the plotted time span. */
        if (e.t_max <= t_end) {
            plot_point(p, p1, e.t_max, e.r_max, maxs, NULL, NULL);
            plot_point(p, p2, e.x_max, h + e.y_max, maxs, NULL, NULL);
            any |= 1;
        }
        if (e.t_min <= t_end) {
            plot_point(p, p1, e.t_min, e.r_min, mins, NULL, NULL);
            plot_point(p, p2, e.x_min, h + e.y_min, mins, NULL, NULL);
            any |= 2;
        }
    }
    free(t);
    free(r);
    free(x);
    free(y);
    if (any & 1)
        plot_legend_entry(p, p1, "Local maximum of r", LEGEND_MARKER, maxs);
    if (any & 2)
        plot_legend_entry(p, p1, "Local minimum of r", LEGEND_MARKER, mins);
    (void)err;
    return 0;
}
