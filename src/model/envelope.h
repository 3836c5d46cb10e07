/* Task 5 `envelope`: the bounding parabola of all trajectories at speed u.
 *
 * y = h + u^2 / (2 g) - g x^2 / (2 u^2): every point reachable at speed u
 * lies on or under it, and it meets y = 0 at the maximum range.
 */
#ifndef AP_ENVELOPE_H
#define AP_ENVELOPE_H

#include <stddef.h>

#include "model/target.h"

/* Height of the bounding parabola at x. */
double envelope_y(double u, double h, double g, double x);

/* u_min, the low and high balls through (X, Y) (NaN when out of reach), the
 * maximum-range angle and range; angles in degrees. */
struct envelope_result {
    double u_min, theta_low_deg, theta_high_deg, theta_max_deg, R_max;
    int reachable;
};

void envelope_solve(const struct target_params *p, struct envelope_result *r);

/* The bounding parabola at n >= 2 equal steps of x from 0 to x_end (where
 * it meets the ground), the last point exactly on y = 0. */
void envelope_sample(double u, double h, double g, double x_end, size_t n, double *x,
                     double *y);

#endif
