/* Task 4 figure: the given trajectory against the maximum-range one, both
 * angles in the legend, both landings marked. */
#include <stdio.h>

#include "figure/recipe.h"
#include "model/maxrange.h"

int recipe_maxrange(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err)
{
    struct launch l = recipe_launch(it);
    struct maxrange_result r;
    maxrange_solve(&l, &r);
    quantities_add(q, "R", r.R);
    quantities_add(q, "T", r.T);
    quantities_add(q, "x_apogee", r.x_apogee);
    quantities_add(q, "y_apogee", r.y_apogee);
    quantities_add(q, "theta_max", r.theta_max_deg);
    quantities_add(q, "R_max", r.R_max);
    quantities_add(q, "T_max", r.T_max);

    static const char *const keys[] = {"u", "theta", "h", "g", NULL};
    char title[512], text[256], a[32], b[32], ann[64];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);

    plot_format(a, sizeof a, rad2deg(l.theta));
    plot_format(b, sizeof b, r.R);
    snprintf(text, sizeof text, RECIPE_THETA " = %s" RECIPE_DEG ": R = %s m", a, b);
    recipe_flight(p, pn, "trajectory", &l, 1200, plot_line(palette_blue, RECIPE_LINE_PT), text);

    struct launch lm = l;
    lm.theta = deg2rad(r.theta_max_deg);
    plot_format(a, sizeof a, r.theta_max_deg);
    plot_format(b, sizeof b, r.R_max);
    snprintf(text, sizeof text, "Maximum range: " RECIPE_THETA " = %s" RECIPE_DEG ", R\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", a, b);
    recipe_flight(p, pn, "max_range", &lm, 1200,
                  recipe_dashed(palette_vermillion, RECIPE_LINE_PT), text);

    snprintf(ann, sizeof ann, "R\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", b);
    plot_point(p, pn, r.R_max, 0,
               plot_marker(palette_vermillion, DL_MARKER_DIAMOND, RECIPE_POINT_PT * 1.15), ann,
               NULL);
    plot_format(a, sizeof a, r.R);
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r.R, 0,
               plot_marker(palette_blue, DL_MARKER_CIRCLE, RECIPE_POINT_PT), ann, NULL);
    (void)err;
    return 0;
}
