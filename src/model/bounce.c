/* Task 8: bouncing, one integrated flight per rebound.
 *
 * The contacts come from the closed form of the whole sequence, so they
 * carry no error from one rebound to the next: the first at
 * t_1 = (w0 + V) / g with w0 = u sin(theta) and V = sqrt(w0^2 + 2 g h) the
 * vertical speed it lands with, each rebound leaving at e^k V and flying
 * 2 e^k V / g, so
 *
 *     t_(n+1) = t_1 + (2 V / g) e (1 - e^n) / (1 - e),
 *
 * with 1 - e^n as -expm1(n log1p(-(1 - e))), exact to rounding for e near 1
 * and n in the thousands. Each leg between contacts is sampled by the
 * integrator from its closed-form start. */
#include "model/bounce.h"
#include "core/mem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double bounce_contact_time(double w0, double V, double g, double e, size_t n)
{
    double t1 = (w0 + V) / g;
    if (n == 0 || e == 0)
        return t1;
    double one_minus_en = -expm1((double)n * log1p(-(1 - e)));
    return t1 + 2 * V / g * e * one_minus_en / (1 - e);
}

int bounce_run(const struct bounce_params *p, struct bounce_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    memset(r, 0, sizeof *r);
    size_t want = p->e > 0 ? (size_t)p->bounces + 1 : 1;
    r->contacts = mem_malloc(want * sizeof *r->contacts);
    r->contact_x = mem_malloc(want * sizeof *r->contact_x);
    struct integrate_opts o = {.method = INTEGRATE_VERLET, .dt = p->dt, .max_steps = INTEGRATE_BUDGET_STEPS,
                          .accel = integrate_gravity, .accel_ctx = &l->g};
    double vx = l->u * cos(l->theta), w0 = l->u * sin(l->theta);
    double V = sqrt(w0 * w0 + 2 * l->g * l->h);
    for (size_t n = 0; n < want; n++) {
        r->contacts[n] = bounce_contact_time(w0, V, l->g, p->e, n);
        r->contact_x[n] = vx * r->contacts[n];
    }
    struct integrate_state s = {0, 0, l->h, vx, w0};
    size_t steps = 0;
    while (r->ncontacts < want) {
        struct trajectory leg = {0};
        struct integrate_flight f;
        o.max_steps = INTEGRATE_BUDGET_STEPS - steps;
        if (integrate_fly(&o, s, &leg, &f, err)) {
            integrate_trajectory_free(&leg);
            bounce_free(r);
            return -1;
        }
        steps += f.steps;
        /* Append the leg; its first state repeats the previous contact. */
        for (size_t i = r->path.n ? 1 : 0; i < leg.n; i++)
            integrate_trajectory_push(&r->path, (struct integrate_state){leg.t[i], leg.x[i], leg.y[i],
                                                           leg.vx[i], leg.vy[i]});
        integrate_trajectory_free(&leg);
        /* The leg lands where the closed form says, within rounding. */
        size_t n = r->ncontacts++;
        r->path.t[r->path.n - 1] = r->contacts[n];
        r->path.x[r->path.n - 1] = r->contact_x[n];
        r->path.vy[r->path.n - 1] = -V * pow(p->e, (double)n);
        s = (struct integrate_state){r->contacts[n], r->contact_x[n], 0, vx,
                                 V * pow(p->e, (double)(n + 1))};
    }
    r->t_end = r->contacts[r->ncontacts - 1];
    r->x_end = r->contact_x[r->ncontacts - 1];
    return 0;
}

void bounce_free(struct bounce_result *r)
{
    integrate_trajectory_free(&r->path);
    free(r->contacts);
    free(r->contact_x);
    r->contacts = r->contact_x = NULL;
    r->ncontacts = 0;
}
