/* Task 1: the fixed-step model.
 *
 * Under constant acceleration the update x += vx dt, y += vy dt - g dt^2/2,
 * vy -= g dt is exact, so after i steps the state is the closed form at
 * t = i dt. We evaluate it from the step index instead of accumulating the
 * sums: the points are the same, but a run of millions of steps keeps full
 * precision instead of drifting by one rounding error a step.
 *
 * The last step is cut short where the ball meets y = 0: solving
 * y + vy tau - g tau^2 / 2 = 0 inside the step puts the final point on the
 * ground, never below it.
 */
#include "model/simple.h"

#include <math.h>
#include <stdlib.h>

#include "core/err.h"

double simple_step_count(const struct simple_params *p)
{
    return ceil(ballistic_flight_time(&p->launch) / p->dt);
}

/* Time from height y >= 0 with vertical speed vy until y = 0 (stable form). */
static double time_to_ground(double y, double vy, double g)
{
    double root = sqrt(vy * vy + 2.0 * g * y);
    return vy >= 0 ? (vy + root) / g : 2.0 * y / (root - vy);
}

int simple_run(const struct simple_params *p, struct simple_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    double vx = l->u * cos(l->theta), vy0 = l->u * sin(l->theta), g = l->g;
    double steps = simple_step_count(p);

    if (!(steps <= SIMPLE_MAX_STEPS))
        return ap_fail(err, "dt = %g s would take %.0f steps (at most %u)", p->dt, steps,
                       SIMPLE_MAX_STEPS);

    size_t cap = (size_t)steps + 2;
    r->t = ap_malloc(cap * sizeof *r->t);
    r->x = ap_malloc(cap * sizeof *r->x);
    r->y = ap_malloc(cap * sizeof *r->y);

    size_t i = 0;
    r->t[0] = 0;
    r->x[0] = 0;
    r->y[0] = l->h;
    for (;;) {
        double t = (double)(i + 1) * p->dt;
        double y = l->h + vy0 * t - 0.5 * g * t * t;
        if (y <= 0 || i + 2 >= cap)
            break;
        i++;
        r->t[i] = t;
        r->x[i] = vx * t;
        r->y[i] = y;
    }
    /* Final, partial step from point i to the ground. */
    double ti = r->t[i];
    double tau = time_to_ground(r->y[i], vy0 - g * ti, g);
    i++;
    r->t[i] = ti + tau;
    r->x[i] = vx * r->t[i];
    r->y[i] = 0;
    r->n = i + 1;
    r->steps = i;
    r->T = r->t[i];
    r->R = r->x[i];
    return 0;
}

void simple_free(struct simple_result *r)
{
    free(r->t);
    free(r->x);
    free(r->y);
    r->t = r->x = r->y = NULL;
    r->n = 0;
}
