/* Task 4: the maximum-range angle and range at a given speed and height. */
#include "model/maxrange.h"

#include <math.h>

double maxrange_theta(double u, double h, double g)
{
    return asin(1.0 / sqrt(2.0 + 2.0 * g * h / (u * u)));
}

double maxrange_range(double u, double h, double g)
{
    return u / g * sqrt(u * u + 2.0 * g * h);
}

void maxrange_solve(const struct launch *l, struct maxrange_result *r)
{
    r->T = ballistic_flight_time(l);
    r->R = ballistic_range(l);
    ballistic_apogee(l, &r->x_apogee, &r->y_apogee);
    struct launch m = *l;
    m.theta = maxrange_theta(l->u, l->h, l->g);
    r->theta_max_deg = ballistic_rad2deg(m.theta);
    r->R_max = maxrange_range(l->u, l->h, l->g);
    r->T_max = ballistic_flight_time(&m);
}
