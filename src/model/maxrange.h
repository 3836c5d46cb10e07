/* Task 4 `maxrange`: a trajectory against the maximum-range one.
 *
 * theta_max = asin(1 / sqrt(2 + 2 g h / u^2)) (45 degrees only when h = 0),
 * R_max = (u / g) sqrt(u^2 + 2 g h).
 */
#ifndef AP_MAXRANGE_H
#define AP_MAXRANGE_H

#include "model/ballistic.h"

/* The angle of maximum range for speed u, height h, gravity g (radians). */
double maxrange_theta(double u, double h, double g);

/* The maximum range (m). */
double maxrange_range(double u, double h, double g);

/* The given launch's R, T, apogee, and the maximum-range angle (degrees),
 * range and flight time. */
struct maxrange_result {
    double R, T, x_apogee, y_apogee;
    double theta_max_deg, R_max, T_max;
};

void maxrange_solve(const struct launch *l, struct maxrange_result *r);

#endif
