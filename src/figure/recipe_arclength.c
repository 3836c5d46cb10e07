/* Task 6 figure: panel 1 the trajectory and the maximum-range one with
 * their path lengths; panel 2 s(theta) and R(theta) from 0 to 90 degrees
 * with the longest path marked. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/arclength.h"
#include "model/maxrange.h"

int recipe_arclength(const struct item *it, struct plot *p, struct quantities *q,
                     struct ap_err *err)
{
    struct launch l = recipe_launch(it);
    struct arclength_result r;
    arclength_solve(&l, &r);
    quantities_add(q, "s", r.s);
    quantities_add(q, "s_max_range", r.s_max_range);
    quantities_add(q, "theta_s_max", r.theta_s_max_deg);
    quantities_add(q, "s_max", r.s_max);

    static const char *const keys[] = {"u", "theta", "h", "g", NULL};
    char title[512], text[256], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    p->cols = 2;
    int p1 = recipe_ground_panel(p);
    p->panels.v[p1].title = ap_strdup("Trajectories and their path lengths s");
    int p2 = plot_panel(p, "Launch angle " RECIPE_THETA " (" RECIPE_DEG ")", "Distance (m)");
    plot_include(p, p2, 1, 0);
    p->panels.v[p2].exact_x = 1; /* 0..90 degrees, ending at 90 */
    p->panels.v[p2].title = ap_strdup("Path length and range against launch angle");

    plot_format(a, sizeof a, rad2deg(l.theta));
    plot_format(b, sizeof b, r.s);
    snprintf(text, sizeof text, RECIPE_THETA " = %s" RECIPE_DEG ": s = %s m", a, b);
    recipe_flight(p, p1, "trajectory", &l, 1200, plot_line(palette_blue, RECIPE_LINE_PT), text);
    struct launch lm = l;
    lm.theta = maxrange_theta(l.u, l.h, l.g);
    plot_format(a, sizeof a, rad2deg(lm.theta));
    plot_format(b, sizeof b, r.s_max_range);
    snprintf(text, sizeof text, "Maximum range, " RECIPE_THETA " = %s" RECIPE_DEG ": s = %s m", a, b);
    recipe_flight(p, p1, "max_range", &lm, 1200,
                  recipe_dashed(palette_vermillion, RECIPE_LINE_PT), text);

    size_t n = 901;
    double *th = malloc(n * sizeof *th), *s = malloc(n * sizeof *s),
           *R = malloc(n * sizeof *R);
    for (size_t i = 0; i < n; i++) {
        th[i] = 90.0 * (double)i / (double)(n - 1);
        struct launch li = l;
        li.theta = deg2rad(th[i]);
        s[i] = arc_length(&li);
        R[i] = ballistic_range(&li);
    }
    R[n - 1] = 0; /* straight up lands where it left */
    plot_series(p, p2, "s_theta", th, s, n, plot_line(palette_blue, RECIPE_LINE_PT),
                "Path length s(" RECIPE_THETA ")");
    plot_series(p, p2, "R_theta", th, R, n, plot_line(palette_orange, RECIPE_LINE_PT),
                "Range R(" RECIPE_THETA ")");
    free(th);
    free(s);
    free(R);
    plot_format(a, sizeof a, r.theta_s_max_deg);
    plot_format(b, sizeof b, r.s_max);
    snprintf(text, sizeof text, "Longest path: " RECIPE_THETA " = %s" RECIPE_DEG ", s = %s m", a, b);
    char ann[96];
    snprintf(ann, sizeof ann, "s\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", b);
    plot_point(p, p2, r.theta_s_max_deg, r.s_max,
               plot_marker(palette_vermillion, DL_MARKER_CIRCLE, RECIPE_POINT_PT), ann, text);
    (void)err;
    return 0;
}
