/* Task 3 `target`: the launch angles through a fixed point (X, Y); its
 * figure draws the low ball, the high ball and the minimum-speed curve
 * through the target, each angle and speed in the legend. An unreachable
 * target gets a note and still its minimum-speed curve. */
#include <math.h>
#include <stdio.h>

#include "model/target.h"
#include "task/common.h"

#define T struct target_params
static const struct key_spec keys[] = {
    KEY_X(T, X), KEY_Y(T, Y),
    KEY_U(150, T, u), KEY_G(9.81, T, g), KEY_H(0, T, h),
};
#undef T

static const char *const title_keys[] = {"X", "Y", "u", "h", "g", NULL};

/* The samples of each drawn flight. */
#define FLIGHT_SAMPLES 1200

struct results {
    struct target_result r;
    struct trajectory low, high, min_speed;
};

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct target_params *tp = args;
    struct results *res = results;
    struct target_result *r = &res->r;
    target_solve(tp, r);
    quantity_add(q, "u_min", r->u_min);
    quantity_add(q, "theta_min", r->theta_min_deg);
    quantity_add(q, "T_min", r->T_min);
    quantity_add(q, "reachable", r->reachable);
    if (r->reachable) {
        quantity_add(q, "theta_low", r->theta_low_deg);
        quantity_add(q, "theta_high", r->theta_high_deg);
        quantity_add(q, "T_low", r->T_low);
        quantity_add(q, "T_high", r->T_high);
        ballistic_sample(&(struct launch){tp->u, ballistic_deg2rad(r->theta_low_deg), tp->h, tp->g},
                         FLIGHT_SAMPLES, &res->low);
        ballistic_sample(&(struct launch){tp->u, ballistic_deg2rad(r->theta_high_deg), tp->h, tp->g},
                         FLIGHT_SAMPLES, &res->high);
    }
    ballistic_sample(&(struct launch){r->u_min, ballistic_deg2rad(r->theta_min_deg), tp->h, tp->g},
                     FLIGHT_SAMPLES, &res->min_speed);
    (void)err;
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct target_params *tp = args;
    const struct results *res = results;
    const struct target_result *r = &res->r;
    char text[256], a[32], b[32], c[32];
    plot_init(p, title);
    int pn = task_ground_panel(p);

    if (r->reachable) {
        plot_format(a, sizeof a, r->theta_low_deg);
        plot_format(b, sizeof b, r->T_low);
        snprintf(text, sizeof text, "Low ball: " TASK_THETA " = %s" TASK_DEG ", T = %s s", a, b);
        task_path(p, pn, "low", &res->low, tp->g, NAN,
                  plot_line(palette_blue, TASK_LINE_PT), text);
        plot_format(a, sizeof a, r->theta_high_deg);
        plot_format(b, sizeof b, r->T_high);
        snprintf(text, sizeof text, "High ball: " TASK_THETA " = %s" TASK_DEG ", T = %s s", a,
                 b);
        task_path(p, pn, "high", &res->high, tp->g, NAN,
                  task_long_dashed(palette_vermillion, TASK_LINE_PT), text);
    } else {
        task_unreachable(p, tp->u, r->u_min);
    }
    plot_format(a, sizeof a, r->theta_min_deg);
    plot_format(b, sizeof b, r->u_min);
    plot_format(c, sizeof c, r->T_min);
    snprintf(text, sizeof text,
             "Minimum speed: " TASK_THETA " = %s" TASK_DEG ", u = %s m/s, T = %s s", a, b, c);
    task_path(p, pn, "min_speed", &res->min_speed, tp->g, NAN,
              task_dotted(palette_green, TASK_LINE_PT),
              text);

    task_target_point(p, pn, tp->X, tp->Y);
}

static void release(void *results)
{
    struct results *res = results;
    integrate_trajectory_free(&res->low);
    integrate_trajectory_free(&res->high);
    integrate_trajectory_free(&res->min_speed);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "u_min", .kind = Q_NUMBER, .unit = "m/s",
     .meaning = "the least launch speed that reaches (X, Y)"},
    {.name = "theta_min", .kind = Q_NUMBER, .unit = "deg", .meaning = "its launch angle"},
    {.name = "T_min", .kind = Q_NUMBER, .unit = "s",
     .meaning = "its time to the target"},
    {.name = "reachable", .kind = Q_NUMBER, .unit = "",
     .meaning = "1 when u reaches the target, else 0"},
    {.name = "theta_low", .kind = Q_NUMBER, .unit = "deg", .when = "reachable = 1",
     .meaning = "launch angle of the low ball through the target"},
    {.name = "theta_high", .kind = Q_NUMBER, .unit = "deg", .when = "reachable = 1",
     .meaning = "launch angle of the high ball"},
    {.name = "T_low", .kind = Q_NUMBER, .unit = "s", .when = "reachable = 1",
     .meaning = "the low ball's time to the target"},
    {.name = "T_high", .kind = Q_NUMBER, .unit = "s", .when = "reachable = 1",
     .meaning = "the high ball's time to the target"},
};

const struct task task_target = {
    .number = 3,
    .name = "target",
    .title = "through a fixed point (X, Y)",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct target_params),
    .results_size = sizeof(struct results),
    .check = task_check_target,
    .run = run,
    .describe = describe,
    .release = release,
};
