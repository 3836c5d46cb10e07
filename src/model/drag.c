/* Task 9: quadratic drag against the drag-free flight. */
#include "model/drag.h"

#include <math.h>
#include <string.h>

struct drag_ctx {
    double g, k;
};

static void drag_accel(const struct integrate_state *s, const void *ctx, double *ax, double *ay)
{
    const struct drag_ctx *c = ctx;
    double v = hypot(s->vx, s->vy);
    *ax = -c->k * v * s->vx;
    *ay = -c->g - c->k * v * s->vy;
}

/* The drag part alone: -k |v| v. */
static void drag_only(const struct integrate_state *s, const void *ctx, double *ax, double *ay)
{
    const struct drag_ctx *c = ctx;
    double v = hypot(s->vx, s->vy);
    *ax = -c->k * v * s->vx;
    *ay = -c->k * v * s->vy;
}

void drag_accel_along(const struct drag_params *p, const struct trajectory *path, double *dx,
                      double *dy)
{
    struct drag_ctx c = {p->launch.g, drag_k(p)};
    for (size_t i = 0; i < path->n; i++) {
        struct integrate_state s = {path->t[i], path->x[i], path->y[i], path->vx[i], path->vy[i]};
        drag_only(&s, &c, &dx[i], &dy[i]);
    }
}

/* Quadratic drag relaxes the speed at a rate of about k |v| (1/s). */
static double drag_rate(const struct integrate_state *s, const void *ctx)
{
    const struct drag_ctx *c = ctx;
    return c->k * hypot(s->vx, s->vy);
}

double drag_k(const struct drag_params *p)
{
    return p->cd * p->rho * p->A / (2 * p->m);
}

int drag_run(const struct drag_params *p, struct drag_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    memset(r, 0, sizeof *r);
    r->k = drag_k(p);
    struct integrate_state start = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    struct drag_ctx with = {l->g, r->k}, without = {l->g, 0};
    /* One budget for both curves: the drag-free one first, its length
     * known, then the drag one with what is left. */
    struct integrate_opts o = {.method = p->method, .dt = p->dt, .max_steps = INTEGRATE_BUDGET_STEPS,
                           .accel = drag_accel, .accel_ctx = &without, .rtol = p->rtol,
                           .drag = p->work ? drag_only : NULL};
    struct integrate_flight f;
    if (integrate_fly(&o, start, &r->free, &f, err) ||
        integrate_flight_error(&o, start, &f, &r->e_free, err))
        goto fail;
    r->R_free = f.landing.x;
    r->T_free = f.landing.t;
    o.max_steps = INTEGRATE_BUDGET_STEPS - f.steps;
    o.accel_ctx = &with;
    o.rate = p->method == INTEGRATE_RK45 ? NULL : drag_rate;
    if (integrate_fly(&o, start, &r->drag, &f, err)) {
        if (f.shortened) {
            r->over_budget_by_drag = 1;
            err_fail(err, "drag is so strong (k = %.3g 1/m) that %s and the flight takes more "
                    "than the %u million steps an item may take; a larger dt does not help: "
                    "less drag (cd, rho or A) or a heavier ball (m) does", r->k,
                    integrate_shrink_text(p->method), INTEGRATE_BUDGET_STEPS / 1000000u);
        } else {
            err_fail(err, "dt = %g s takes more than the %u million steps an item may take for "
                    "the two curves (the drag-free one alone: %.3g million for %.4g s); use a "
                    "larger dt", p->dt, INTEGRATE_BUDGET_STEPS / 1000000u,
                    (double)(INTEGRATE_BUDGET_STEPS - o.max_steps) / 1e6, r->T_free);
        }
        goto fail;
    }
    if (integrate_flight_error(&o, start, &f, &r->e_drag, err))
        goto fail;
    r->shortened = f.shortened;
    r->R_drag = f.landing.x;
    r->T_drag = f.landing.t;
    r->x_apogee_drag = f.apogee.x;
    r->y_apogee_drag = f.apogee.y;
    return 0;
fail:
    drag_free(r);
    return -1;
}

void drag_free(struct drag_result *r)
{
    integrate_trajectory_free(&r->drag);
    integrate_trajectory_free(&r->free);
}
