/* Task 1 figure: the fixed-step points joined by the curve, launch and
 * landing marked, T and R in the legend. */
#include <stdio.h>

#include "figure/recipe.h"
#include "model/simple.h"

int recipe_simple(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err)
{
    struct simple_params sp = {recipe_launch(it),
                               params_get(it->model, &it->params, "dt")};
    struct simple_result r;
    if (simple_run(&sp, &r, err))
        return -1;
    quantities_add(q, "T", r.T);
    quantities_add(q, "R", r.R);
    quantities_add(q, "steps", (double)r.steps);

    static const char *const keys[] = {"u", "theta", "h", "g", "dt", NULL};
    char title[512], text[256], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);

    struct plot_style st = plot_line(palette_blue, RECIPE_LINE_PT * 0.8);
    st.marker = 1;
    st.shape = DL_MARKER_CIRCLE;
    st.marker_pt = RECIPE_STEP_PT;
    plot_format(a, sizeof a, sp.dt);
    snprintf(text, sizeof text, "Fixed-step model: \xCE\x94t = %s s, %zu steps", a, r.steps);
    int id = plot_series(p, pn, "trajectory", r.path.x, r.path.y, r.path.n, st, text);
    p->series.v[id].steps = 1;
    plot_series_time(p, id, r.path.t);

    plot_format(a, sizeof a, sp.launch.h);
    snprintf(text, sizeof text, "Launch (0, %s) m", a);
    plot_point(p, pn, 0, sp.launch.h,
               plot_marker(palette_green, DL_MARKER_SQUARE, RECIPE_POINT_PT), NULL, text);

    plot_format(a, sizeof a, r.R);
    plot_format(b, sizeof b, r.T);
    snprintf(text, sizeof text, "Landing: R = %s m, T = %s s", a, b);
    char ann[64];
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r.R, 0, plot_marker(palette_vermillion, DL_MARKER_DIAMOND,
                                          RECIPE_POINT_PT * 1.15), ann, text);
    simple_free(&r);
    return 0;
}
