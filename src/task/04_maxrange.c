/* Task 4 `maxrange`: a trajectory against the maximum-range one; both
 * angles in the legend, both landings marked. */
#include <stdio.h>

#include "model/maxrange.h"
#include "task/common.h"
#include "task/energy.h"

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

struct results {
    struct maxrange_result r;
    struct trajectory given, max_range;
};

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct launch *l = &((const struct args *)args)->launch;
    struct results *res = results;
    struct maxrange_result *r = &res->r;
    maxrange_solve(l, r);
    quantity_add(q, "R", r->R);
    quantity_add(q, "T", r->T);
    quantity_add(q, "x_apogee", r->x_apogee);
    quantity_add(q, "y_apogee", r->y_apogee);
    quantity_add(q, "theta_max", r->theta_max_deg);
    quantity_add(q, "R_max", r->R_max);
    quantity_add(q, "T_max", r->T_max);
    ballistic_sample(l, FLIGHT_SAMPLES, &res->given);
    struct launch lm = *l;
    lm.theta = ballistic_deg2rad(r->theta_max_deg);
    ballistic_sample(&lm, FLIGHT_SAMPLES, &res->max_range);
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
    const struct maxrange_result *r = &res->r;
    char text[256], a[32], b[32], ann[64];
    plot_init(p, title);
    int pn = task_ground_panel(p);

    plot_format(a, sizeof a, ballistic_rad2deg(l->theta));
    plot_format(b, sizeof b, r->R);
    snprintf(text, sizeof text, TASK_THETA " = %s" TASK_DEG ": R = %s m", a, b);
    task_path(p, pn, "trajectory", &res->given, l->g, m,
              plot_line(palette_blue, TASK_LINE_PT), text);

    plot_format(a, sizeof a, r->theta_max_deg);
    plot_format(b, sizeof b, r->R_max);
    snprintf(text, sizeof text,
             "Maximum range: " TASK_THETA " = %s" TASK_DEG
             ", R\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", a, b);
    task_path(p, pn, "max_range", &res->max_range, l->g, m,
              task_dashed(palette_vermillion, TASK_LINE_PT), text);

    snprintf(ann, sizeof ann, "R\xE2\x82\x98\xE2\x82\x90\xE2\x82\x93 = %s m", b);
    plot_point(p, pn, r->R_max, 0,
               plot_marker(palette_vermillion, DLIST_MARKER_DIAMOND, TASK_POINT_PT * 1.15), ann,
               NULL);
    if (res->max_range.n)
        plot_point_time(p, res->max_range.t[res->max_range.n - 1]);
    plot_format(a, sizeof a, r->R);
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r->R, 0, plot_marker(palette_blue, DLIST_MARKER_CIRCLE, TASK_POINT_PT), ann,
               NULL);
    if (res->given.n)
        plot_point_time(p, res->given.t[res->given.n - 1]);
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
    {.name = "R", .kind = Q_NUMBER, .unit = "m", .meaning = "range at theta"},
    {.name = "T", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time at theta"},
    {.name = "x_apogee", .kind = Q_NUMBER, .unit = "m",
     .meaning = "distance of the apogee at theta"},
    {.name = "y_apogee", .kind = Q_NUMBER, .unit = "m",
     .meaning = "height of the apogee at theta"},
    {.name = "theta_max", .kind = Q_NUMBER, .unit = "deg",
     .meaning = "the launch angle of greatest range"},
    {.name = "R_max", .kind = Q_NUMBER, .unit = "m", .meaning = "the greatest range"},
    {.name = "T_max", .kind = Q_NUMBER, .unit = "s",
     .meaning = "the flight time at theta_max"},
    ENERGY_QUANTITIES(ENERGY_FIELDS),
};

const struct task task_maxrange = {
    .number = 4,
    .name = "maxrange",
    .title = "a trajectory against the maximum-range one",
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
