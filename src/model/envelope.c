/* Task 5: the bounding parabola and what it bounds. */
#include "model/envelope.h"

#include "model/ballistic.h"
#include "model/maxrange.h"

double envelope_y(double u, double h, double g, double x)
{
    return h + u * u / (2 * g) - g * x * x / (2 * u * u);
}

void envelope_solve(const struct target_params *p, struct envelope_result *r)
{
    struct target_result t;
    target_solve(p, &t);
    r->u_min = t.u_min;
    r->theta_low_deg = t.theta_low_deg;
    r->theta_high_deg = t.theta_high_deg;
    r->reachable = t.reachable;
    r->theta_max_deg = ballistic_rad2deg(maxrange_theta(p->u, p->h, p->g));
    r->R_max = maxrange_range(p->u, p->h, p->g);
}

void envelope_sample(double u, double h, double g, double x_end, size_t n, double *x,
                     double *y)
{
    for (size_t i = 0; i < n; i++) {
        x[i] = x_end * (double)i / (double)(n - 1);
        y[i] = envelope_y(u, h, g, x[i]);
    }
    y[n - 1] = 0;
}
