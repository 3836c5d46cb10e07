/* Task 1: the fixed-step model.
 *
 * The challenge's update x += vx dt, y += vy dt - g dt^2/2, vy -= g dt is
 * velocity Verlet under constant gravity, so this is the shared integrator
 * with integrate_gravity: the last step is cut where the ball meets y = 0, so
 * the final point lies on the ground, never below it, and T is exact.
 */
#include "model/simple.h"

#include <math.h>
#include <string.h>

double simple_step_count(const struct simple_params *p)
{
    return ceil(ballistic_flight_time(&p->launch) / p->dt);
}

int simple_run(const struct simple_params *p, struct simple_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    memset(r, 0, sizeof *r);
    struct integrate_opts o = {.method = INTEGRATE_VERLET, .dt = p->dt, .max_steps = INTEGRATE_BUDGET_STEPS,
                          .accel = integrate_gravity, .accel_ctx = &l->g};
    struct integrate_state start = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    struct integrate_flight f;
    if (integrate_fly(&o, start, &r->path, &f, err)) {
        integrate_trajectory_free(&r->path);
        return -1;
    }
    r->steps = f.steps;
    r->T = f.landing.t;
    r->R = f.landing.x;
    return 0;
}

void simple_free(struct simple_result *r)
{
    integrate_trajectory_free(&r->path);
}
