/* Task 7: the distance from the launch point over time, and its extrema. */
#include "model/rangetime.h"

#include <math.h>

#include "model/ballistic.h"

double rangetime_r(double u, double theta, double g, double t)
{
    double s = sin(theta);
    return fabs(t) * sqrt(fmax(u * u - g * u * s * t + 0.25 * g * g * t * t, 0));
}

int rangetime_extrema(double u, double theta, double g, double h, struct rt_extremum *e)
{
    double s = sin(theta), c = cos(theta);
    double disc = s * s - 8.0 / 9.0;
    if (!(s > 0 && disc > 0))
        return 0; /* a downward launch only ever moves away */
    double root = sqrt(disc), k = 1.5 * u / g;
    e->theta_deg = ballistic_rad2deg(theta);
    e->t_max = k * (s - root);
    e->t_min = k * (s + root);
    e->r_max = rangetime_r(u, theta, g, e->t_max);
    e->r_min = rangetime_r(u, theta, g, e->t_min);
    e->x_max = u * c * e->t_max;
    e->dy_max = u * s * e->t_max - 0.5 * g * e->t_max * e->t_max;
    e->x_min = u * c * e->t_min;
    e->dy_min = u * s * e->t_min - 0.5 * g * e->t_min * e->t_min;
    e->y_max = h + e->dy_max;
    e->y_min = h + e->dy_min;
    return 1;
}

void rangetime_sample(double u, double theta, double g, double h, double t_end, size_t n,
                      double *t, double *r, double *x, double *y)
{
    for (size_t i = 0; i < n; i++) {
        t[i] = t_end * (double)i / (double)(n - 1);
        r[i] = rangetime_r(u, theta, g, t[i]);
        x[i] = u * cos(theta) * t[i];
        y[i] = h + u * sin(theta) * t[i] - 0.5 * g * t[i] * t[i];
    }
}
