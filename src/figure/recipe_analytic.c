/* Task 2 figure: the exact trajectory from an equally spaced x array, the
 * apogee marked and labelled with its coordinates, and the range marked. */
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/analytic.h"

int recipe_analytic(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err)
{
    struct launch l = recipe_launch(it);
    struct analytic_result r;
    analytic_run(&l, (size_t)params_get(it->model, &it->params, "points"), &r);
    quantities_add(q, "R", r.R);
    quantities_add(q, "T", r.T);
    quantities_add(q, "x_apogee", r.xa);
    quantities_add(q, "y_apogee", r.ya);

    static const char *const keys[] = {"u", "theta", "h", "g", NULL};
    char title[512], text[256], ann[128], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);

    int id = plot_series(p, pn, "trajectory", r.x, r.y, r.n,
                         plot_line(palette_blue, RECIPE_LINE_PT), "Trajectory");
    /* Equally spaced in x is equally spaced in time: t = x / (u cos theta). */
    double *t = ap_malloc(r.n * sizeof *t);
    for (size_t i = 0; i < r.n; i++)
        t[i] = r.x[i] / r.R * r.T;
    plot_series_time(p, id, t);
    free(t);

    plot_format(a, sizeof a, r.xa);
    plot_format(b, sizeof b, r.ya);
    snprintf(text, sizeof text, "Apogee (%s, %s) m", a, b);
    snprintf(ann, sizeof ann, "(%s, %s) m", a, b);
    plot_point(p, pn, r.xa, r.ya,
               plot_marker(palette_vermillion, DL_MARKER_CIRCLE, RECIPE_POINT_PT), ann, text);

    plot_format(a, sizeof a, r.R);
    plot_format(b, sizeof b, r.T);
    snprintf(text, sizeof text, "Range R = %s m (T = %s s)", a, b);
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r.R, 0,
               plot_marker(palette_green, DL_MARKER_DIAMOND, RECIPE_POINT_PT * 1.15), ann, text);
    (void)err;
    analytic_free(&r);
    return 0;
}
