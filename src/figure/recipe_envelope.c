/* Task 5 figure: the bounding parabola (dashed) over the shaded reachable
 * region, with the maximum-range, high-ball, low-ball and minimum-speed
 * curves, the launch point and the target. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/envelope.h"
#include "model/maxrange.h"

int recipe_envelope(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err)
{
    struct target_params tp = recipe_target_params(it);
    struct envelope_result r;
    envelope_solve(&tp, &r);
    struct target_result t;
    target_solve(&tp, &t);
    quantities_add(q, "u_min", r.u_min);
    quantities_add(q, "reachable", r.reachable);
    if (r.reachable) {
        quantities_add(q, "theta_low", r.theta_low_deg);
        quantities_add(q, "theta_high", r.theta_high_deg);
    }
    quantities_add(q, "theta_max", r.theta_max_deg);
    quantities_add(q, "R_max", r.R_max);

    static const char *const keys[] = {"X", "Y", "u", "h", "g", NULL};
    char title[512], text[256], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);

    /* The bounding parabola from x = 0 to where it meets the ground, and
     * the region under it. */
    size_t n = 800;
    double *x = malloc((n + 2) * sizeof *x), *y = malloc((n + 2) * sizeof *y);
    for (size_t i = 0; i < n; i++) {
        x[i] = r.R_max * (double)i / (double)(n - 1);
        y[i] = envelope_y(tp.u, tp.h, tp.g, x[i]);
    }
    y[n - 1] = 0;
    x[n] = 0;
    y[n] = 0;
    struct rgba shade = palette_sky;
    shade.a = 0.16f;
    plot_format(a, sizeof a, tp.u);
    snprintf(text, sizeof text, "Reachable at u = %s m/s", a);
    plot_fill(p, pn, x, y, n + 1, shade, text);
    plot_series(p, pn, "bounding_parabola", x, y, n,
                recipe_dashed(palette_black, RECIPE_LINE_PT * 0.9), "Bounding parabola");
    free(x);
    free(y);

    struct launch l = {tp.u, deg2rad(r.theta_max_deg), tp.h, tp.g};
    plot_format(a, sizeof a, r.theta_max_deg);
    plot_format(b, sizeof b, r.R_max);
    snprintf(text, sizeof text, "Maximum range: " RECIPE_THETA " = %s" RECIPE_DEG ", R = %s m", a, b);
    recipe_flight(p, pn, "max_range", &l, 1200, plot_line(palette_green, RECIPE_LINE_PT), text);
    if (r.reachable) {
        l.theta = deg2rad(r.theta_high_deg);
        plot_format(a, sizeof a, r.theta_high_deg);
        snprintf(text, sizeof text, "High ball: " RECIPE_THETA " = %s" RECIPE_DEG, a);
        recipe_flight(p, pn, "high", &l, 1200, plot_line(palette_vermillion, RECIPE_LINE_PT),
                      text);
        l.theta = deg2rad(r.theta_low_deg);
        plot_format(a, sizeof a, r.theta_low_deg);
        snprintf(text, sizeof text, "Low ball: " RECIPE_THETA " = %s" RECIPE_DEG, a);
        recipe_flight(p, pn, "low", &l, 1200, plot_line(palette_blue, RECIPE_LINE_PT), text);
    } else {
        recipe_unreachable(p, tp.u, r.u_min);
    }
    l.u = r.u_min;
    l.theta = deg2rad(t.theta_min_deg);
    plot_format(a, sizeof a, t.theta_min_deg);
    plot_format(b, sizeof b, r.u_min);
    snprintf(text, sizeof text, "Minimum speed: " RECIPE_THETA " = %s" RECIPE_DEG ", u = %s m/s", a, b);
    recipe_flight(p, pn, "min_speed", &l, 1200, plot_line(palette_orange, RECIPE_LINE_PT * 0.8),
                  text);

    plot_format(a, sizeof a, tp.h);
    snprintf(text, sizeof text, "Launch (0, %s) m", a);
    plot_point(p, pn, 0, tp.h, plot_marker(palette_black, DL_MARKER_CIRCLE, RECIPE_POINT_PT),
               NULL, text);
    plot_format(a, sizeof a, tp.X);
    plot_format(b, sizeof b, tp.Y);
    snprintf(text, sizeof text, "Target (%s, %s) m", a, b);
    plot_point(p, pn, tp.X, tp.Y, plot_marker(palette_black, DL_MARKER_STAR, 6.0), NULL, text);
    (void)err;
    return 0;
}
