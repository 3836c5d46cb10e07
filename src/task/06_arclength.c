/* Task 6 `arclength`: the distance travelled along the path. Panel 1 shows
 * the trajectory and the maximum-range one with their path lengths; panel
 * 2 s(theta) and R(theta) from 0 to 90 degrees, the longest path marked. */
#include <stdio.h>

#include "model/arclength.h"
#include "model/maxrange.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

struct args {
    struct launch launch;
    double m; /* kg: energy and forces */
    int energy;
};
_Static_assert(offsetof(struct args, launch) == 0, "task_check_launch reads the launch first");

#define T struct args
static const struct key_spec keys[] = {
    KEYS_LAUNCH(10, 60, 2, T, launch),
    KEY_M(T, m),
    KEY_ENERGY(T, energy),
};
#undef T

static const char *const title_keys[] = {"u", "theta", "h", "g", NULL};

#define FLIGHT_SAMPLES 1200
#define SWEEP_ANGLES 901 /* every 0.1 degree */

struct results {
    struct arclength_result r;
    double theta_max; /* rad, of the maximum range */
    struct trajectory given, max_range;
    double th[SWEEP_ANGLES], s[SWEEP_ANGLES], R[SWEEP_ANGLES];
};

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct launch *l = &((const struct args *)args)->launch;
    struct results *res = results;
    struct arclength_result *r = &res->r;
    arclength_solve(l, r);
    quantity_add(q, "s", r->s);
    quantity_add(q, "s_max_range", r->s_max_range);
    quantity_add(q, "theta_s_max", r->theta_s_max_deg);
    quantity_add(q, "s_max", r->s_max);
    ballistic_sample(l, FLIGHT_SAMPLES, &res->given);
    struct launch lm = *l;
    lm.theta = res->theta_max = maxrange_theta(l->u, l->h, l->g);
    ballistic_sample(&lm, FLIGHT_SAMPLES, &res->max_range);
    arclength_sweep(l, SWEEP_ANGLES, res->th, res->s, res->R);
    (void)err;
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&res->given, ((const struct args *)args)->m,
                                                  l->g);
        energy_add(&f, q, NULL);
    }
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct launch *l = &((const struct args *)args)->launch;
    double m = ((const struct args *)args)->m;
    const struct results *res = results;
    const struct arclength_result *r = &res->r;
    char text[256], a[32], b[32];
    plot_init(p, title);
    p->cols = 2;
    int p1 = task_ground_panel(p);
    p->panels.v[p1].title = mem_strdup("Trajectories and their path lengths s");
    int p2 = plot_panel(p, "Launch angle " TASK_THETA " (" TASK_DEG ")", "Distance (m)");
    plot_include(p, p2, 1, 0);
    p->panels.v[p2].exact_x = p->panels.v[p2].degrees = 1; /* 0..90 degrees, ending at 90 */
    p->panels.v[p2].title = mem_strdup("Path length and range against launch angle");

    plot_format(a, sizeof a, ballistic_rad2deg(l->theta));
    plot_format(b, sizeof b, r->s);
    snprintf(text, sizeof text, TASK_THETA " = %s" TASK_DEG ": s = %s m", a, b);
    task_path(p, p1, "trajectory", &res->given, l->g, m,
              plot_line(palette_blue, TASK_LINE_PT), text);
    plot_format(a, sizeof a, ballistic_rad2deg(res->theta_max));
    plot_format(b, sizeof b, r->s_max_range);
    snprintf(text, sizeof text, "Maximum range, " TASK_THETA " = %s" TASK_DEG ": s = %s m", a,
             b);
    task_path(p, p1, "max_range", &res->max_range, l->g, m,
              task_dashed(palette_vermillion, TASK_LINE_PT), text);

    plot_series(p, p2, "s_theta", res->th, res->s, SWEEP_ANGLES,
                plot_line(palette_blue, TASK_LINE_PT), "Path length s(" TASK_THETA ")");
    plot_series(p, p2, "R_theta", res->th, res->R, SWEEP_ANGLES,
                plot_line(palette_orange, TASK_LINE_PT), "Range R(" TASK_THETA ")");
    plot_format(a, sizeof a, r->theta_s_max_deg);
    plot_format(b, sizeof b, r->s_max);
    snprintf(text, sizeof text, "Longest path: " TASK_THETA " = %s" TASK_DEG ", s = %s m", a,
             b);
    char ann[96];
    snprintf(ann, sizeof ann, "s\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", b);
    plot_point(p, p2, r->theta_s_max_deg, r->s_max,
               plot_marker(palette_vermillion, DLIST_MARKER_CIRCLE, TASK_POINT_PT), ann, text);
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&res->given, m, l->g);
        energy_add(&f, NULL, p);
    }
}

static void release(void *results)
{
    struct results *res = results;
    integrate_trajectory_free(&res->given);
    integrate_trajectory_free(&res->max_range);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "s", .kind = Q_NUMBER, .unit = "m", .meaning = "path length at theta"},
    {.name = "s_max_range", .kind = Q_NUMBER, .unit = "m",
     .meaning = "path length of the maximum-range trajectory"},
    {.name = "theta_s_max", .kind = Q_NUMBER, .unit = "deg",
     .meaning = "the launch angle of the longest path"},
    {.name = "s_max", .kind = Q_NUMBER, .unit = "m", .meaning = "the longest path length"},
    ENERGY_QUANTITIES(ENERGY_FIELDS),
};

const struct task task_arclength = {
    .number = 6,
    .name = "arclength",
    .title = "distance travelled along the path",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct results),
    .check = task_check_launch,
    .run = run,
    .describe = describe,
    .release = release,
};
