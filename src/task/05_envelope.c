/* Task 5 `envelope`: the bounding parabola. Its figure draws it dashed over
 * the shaded reachable region, with the maximum-range, high-ball, low-ball
 * and minimum-speed curves, the launch point and the target. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/envelope.h"
#include "model/maxrange.h"
#include "model/target.h"
#include "task/common.h"

#define T struct target_params
static const struct key_spec keys[] = {
    KEY_X(T, X), KEY_Y(T, Y),
    KEY_U(150, T, u), KEY_H(0, T, h), KEY_G(9.81, T, g),
};
#undef T

static const char *const title_keys[] = {"X", "Y", "u", "h", "g", NULL};

#define FLIGHT_SAMPLES 1200
#define PARABOLA_SAMPLES 800

struct results {
    struct envelope_result r;
    struct target_result t;
    /* The parabola from x = 0 to the ground, then (0, 0): the region's outline. */
    double x[PARABOLA_SAMPLES + 1], y[PARABOLA_SAMPLES + 1];
    struct trajectory max_range, high, low, min_speed;
};

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct target_params *tp = args;
    struct results *res = results;
    struct envelope_result *r = &res->r;
    envelope_solve(tp, r);
    target_solve(tp, &res->t);
    quantity_add(q, "u_min", r->u_min);
    quantity_add(q, "reachable", r->reachable);
    if (r->reachable) {
        quantity_add(q, "theta_low", r->theta_low_deg);
        quantity_add(q, "theta_high", r->theta_high_deg);
    }
    quantity_add(q, "theta_max", r->theta_max_deg);
    quantity_add(q, "R_max", r->R_max);

    envelope_sample(tp->u, tp->h, tp->g, r->R_max, PARABOLA_SAMPLES, res->x, res->y);
    res->x[PARABOLA_SAMPLES] = 0;
    res->y[PARABOLA_SAMPLES] = 0;
    struct launch l = {tp->u, ballistic_deg2rad(r->theta_max_deg), tp->h, tp->g};
    ballistic_sample(&l, FLIGHT_SAMPLES, &res->max_range);
    if (r->reachable) {
        l.theta = ballistic_deg2rad(r->theta_high_deg);
        ballistic_sample(&l, FLIGHT_SAMPLES, &res->high);
        l.theta = ballistic_deg2rad(r->theta_low_deg);
        ballistic_sample(&l, FLIGHT_SAMPLES, &res->low);
    }
    l.u = r->u_min;
    l.theta = ballistic_deg2rad(res->t.theta_min_deg);
    ballistic_sample(&l, FLIGHT_SAMPLES, &res->min_speed);
    (void)err;
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct target_params *tp = args;
    const struct results *res = results;
    const struct envelope_result *r = &res->r;
    char text[256], a[32], b[32];
    plot_init(p, title);
    int pn = task_ground_panel(p);

    struct rgba shade = palette_sky;
    shade.a = 0.12f; /* pale enough that every curve over it keeps 3:1 */
    plot_format_input(a, sizeof a, tp->u);
    snprintf(text, sizeof text, "Reachable at u = %s m/s", a);
    plot_fill(p, pn, res->x, res->y, PARABOLA_SAMPLES + 1, shade, text);
    plot_series(p, pn, "bounding_parabola", res->x, res->y, PARABOLA_SAMPLES,
                task_dashed(palette_black, TASK_LINE_PT * 0.9), "Bounding parabola");

    plot_format(a, sizeof a, r->theta_max_deg);
    plot_format(b, sizeof b, r->R_max);
    snprintf(text, sizeof text, "Maximum range: " TASK_THETA " = %s" TASK_DEG ", R = %s m", a,
             b);
    task_path(p, pn, "max_range", &res->max_range, tp->g, NAN,
              plot_line(palette_green, TASK_LINE_PT),
              text);
    if (r->reachable) {
        plot_format(a, sizeof a, r->theta_high_deg);
        snprintf(text, sizeof text, "High ball: " TASK_THETA " = %s" TASK_DEG, a);
        task_path(p, pn, "high", &res->high, tp->g, NAN,
                  task_long_dashed(palette_vermillion, TASK_LINE_PT), text);
        plot_format(a, sizeof a, r->theta_low_deg);
        snprintf(text, sizeof text, "Low ball: " TASK_THETA " = %s" TASK_DEG, a);
        task_path(p, pn, "low", &res->low, tp->g, NAN,
                  plot_line(palette_blue, TASK_LINE_PT), text);
    } else {
        task_unreachable(p, tp->u, r->u_min);
    }
    plot_format(a, sizeof a, res->t.theta_min_deg);
    plot_format(b, sizeof b, r->u_min);
    snprintf(text, sizeof text, "Minimum speed: " TASK_THETA " = %s" TASK_DEG ", u = %s m/s", a,
             b);
    task_path(p, pn, "min_speed", &res->min_speed, tp->g, NAN,
              task_dotted(palette_orange, TASK_LINE_PT), text);

    plot_format_input(a, sizeof a, tp->h);
    snprintf(text, sizeof text, "Launch (0, %s) m", a);
    plot_point(p, pn, 0, tp->h, plot_marker(palette_black, DLIST_MARKER_CIRCLE, TASK_POINT_PT),
               NULL, text);
    task_target_point(p, pn, tp->X, tp->Y);
}

static void release(void *results)
{
    struct results *res = results;
    integrate_trajectory_free(&res->max_range);
    integrate_trajectory_free(&res->high);
    integrate_trajectory_free(&res->low);
    integrate_trajectory_free(&res->min_speed);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "u_min", .kind = Q_NUMBER, .unit = "m/s",
     .meaning = "the least launch speed that reaches (X, Y)"},
    {.name = "reachable", .kind = Q_NUMBER, .unit = "",
     .meaning = "1 when u reaches the target, else 0"},
    {.name = "theta_low", .kind = Q_NUMBER, .unit = "deg", .when = "reachable = 1",
     .meaning = "launch angle of the low ball through the target"},
    {.name = "theta_high", .kind = Q_NUMBER, .unit = "deg", .when = "reachable = 1",
     .meaning = "launch angle of the high ball"},
    {.name = "theta_max", .kind = Q_NUMBER, .unit = "deg",
     .meaning = "the launch angle of greatest range"},
    {.name = "R_max", .kind = Q_NUMBER, .unit = "m",
     .meaning = "the greatest range, where the bounding parabola meets the ground"},
};

const struct task task_envelope = {
    .number = 5,
    .name = "envelope",
    .title = "the bounding parabola",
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
