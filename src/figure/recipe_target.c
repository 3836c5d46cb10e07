/* Task 3 figure: low ball, high ball and minimum-speed curves through the
 * target, with each angle and speed in the legend. An unreachable target
 * gets a note and still its minimum-speed curve. */
#include <math.h>
#include <stdio.h>

#include "figure/recipe.h"
#include "model/target.h"

int recipe_target(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err)
{
    struct target_params tp = recipe_target_params(it);
    struct target_result r;
    target_solve(&tp, &r);
    quantities_add(q, "u_min", r.u_min);
    quantities_add(q, "theta_min", r.theta_min_deg);
    quantities_add(q, "T_min", r.T_min);
    quantities_add(q, "reachable", r.reachable);
    if (r.reachable) {
        quantities_add(q, "theta_low", r.theta_low_deg);
        quantities_add(q, "theta_high", r.theta_high_deg);
        quantities_add(q, "T_low", r.T_low);
        quantities_add(q, "T_high", r.T_high);
    }

    static const char *const keys[] = {"X", "Y", "u", "h", "g", NULL};
    char title[512], text[256], a[32], b[32], c[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);

    struct launch l = {tp.u, 0, tp.h, tp.g};
    if (r.reachable) {
        l.theta = deg2rad(r.theta_low_deg);
        plot_format(a, sizeof a, r.theta_low_deg);
        plot_format(b, sizeof b, r.T_low);
        snprintf(text, sizeof text, "Low ball: " RECIPE_THETA " = %s" RECIPE_DEG ", T = %s s", a, b);
        recipe_flight(p, pn, "low", &l, 1200, plot_line(palette_blue, RECIPE_LINE_PT), text);
        l.theta = deg2rad(r.theta_high_deg);
        plot_format(a, sizeof a, r.theta_high_deg);
        plot_format(b, sizeof b, r.T_high);
        snprintf(text, sizeof text, "High ball: " RECIPE_THETA " = %s" RECIPE_DEG ", T = %s s", a, b);
        recipe_flight(p, pn, "high", &l, 1200, plot_line(palette_vermillion, RECIPE_LINE_PT),
                      text);
    } else {
        recipe_unreachable(p, tp.u, r.u_min);
    }
    l.u = r.u_min;
    l.theta = deg2rad(r.theta_min_deg);
    plot_format(a, sizeof a, r.theta_min_deg);
    plot_format(b, sizeof b, r.u_min);
    plot_format(c, sizeof c, r.T_min);
    snprintf(text, sizeof text, "Minimum speed: " RECIPE_THETA " = %s" RECIPE_DEG ", u = %s m/s, T = %s s", a,
             b, c);
    recipe_flight(p, pn, "min_speed", &l, 1200, recipe_dashed(palette_green, RECIPE_LINE_PT),
                  text);

    plot_format(a, sizeof a, tp.X);
    plot_format(b, sizeof b, tp.Y);
    snprintf(text, sizeof text, "Target (%s, %s) m", a, b);
    plot_point(p, pn, tp.X, tp.Y, plot_marker(palette_black, DL_MARKER_STAR, 6.0), NULL, text);
    (void)err;
    return 0;
}
