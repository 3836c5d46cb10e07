/* Task 6 `arclength`: distance travelled along the path, launch to landing.
 *
 * s = (1/g) [G(u s_th) - G(v_land)], G(w) = (w sqrt(vx^2 + w^2) + vx^2 asinh(w/vx)) / 2,
 * with vx = u cos(theta) and v_land the (negative) vertical speed at landing:
 * the docs/tasks.md form (u^2 c^2 / g)(F(tan theta) - F(z2)) written in velocities,
 * which stays accurate as theta approaches 90 degrees.
 */
#ifndef AP_ARCLENGTH_H
#define AP_ARCLENGTH_H

#include <stddef.h>

#include "model/ballistic.h"

/* Path length (m) from launch to landing. */
double arclength_of(const struct launch *l);

/* s of the launch, s of the maximum-range trajectory, and the angle
 * (degrees) and value of the longest path at this u, h, g. */
struct arclength_result {
    double s, s_max_range, theta_s_max_deg, s_max;
};

/* The launch angle (rad) of the longest path at u, h, g: the root of
 * ds/dtheta, to the last bit. */
double arclength_best_theta(double u, double h, double g);

void arclength_solve(const struct launch *l, struct arclength_result *r);

/* Path length s and range R of l's launch at n >= 2 equal angles from 0 to
 * 90 degrees (th in degrees); straight up lands where it left, R = 0. */
void arclength_sweep(const struct launch *l, size_t n, double *th, double *s, double *R);

#endif
