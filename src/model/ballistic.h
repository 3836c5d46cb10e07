/* Closed forms for drag-free flight from (0, h) at speed u and angle theta.
 *
 * Shared by every task that has them; all lengths in m, times in s, angles
 * in radians here (the scene's degrees are converted at the edge).
 */
#ifndef AP_BALLISTIC_H
#define AP_BALLISTIC_H

#include <stddef.h>

#include "model/integrate.h"

/* A launch: speed u (m/s), angle theta (rad), height h (m), gravity g (m/s^2). */
struct launch {
    double u, theta, h, g;
};

/* Time of flight until y = 0: T = (u s + sqrt(u^2 s^2 + 2 g h)) / g. */
double ballistic_flight_time(const struct launch *l);

/* Horizontal range at landing, R = u cos(theta) T. */
double ballistic_range(const struct launch *l);

/* Height y(x) = h + x tan(theta) - g x^2 / (2 u^2 cos^2 theta). */
double ballistic_y_at_x(const struct launch *l, double x);

/* Apogee (x_a, y_a) = (u^2 s c / g, h + u^2 s^2 / 2g). For theta <= 0 the
 * highest point is the launch point itself, which is what is returned. */
void ballistic_apogee(const struct launch *l, double *xa, double *ya);

/* The flight from launch to landing sampled at n >= 2 equal times into
 * path (appended; the last sample exactly on y = 0). Sampled in time, not
 * x, so near-vertical launches keep their shape. */
void ballistic_sample(const struct launch *l, size_t n, struct trajectory *path);

/* Degrees to radians and back. */
double ballistic_deg2rad(double deg);
double ballistic_rad2deg(double rad);

#endif
