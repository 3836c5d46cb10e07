/* Closed forms of drag-free projectile motion.
 *
 * Written to stay accurate at the edges: theta near 0 or 90 degrees, h = 0,
 * very large h. The flight time avoids the cancellation of
 * (u s + sqrt(...)) when u s < 0 by using the conjugate form.
 */
#include "model/ballistic.h"

#include <math.h>

double ballistic_deg2rad(double deg) { return deg * (M_PI / 180.0); }
double ballistic_rad2deg(double rad) { return rad * (180.0 / M_PI); }

double ballistic_flight_time(const struct launch *l)
{
    double vy = l->u * sin(l->theta);
    double root = sqrt(vy * vy + 2.0 * l->g * l->h);
    if (vy >= 0)
        return (vy + root) / l->g;
    /* vy < 0: (vy + root)/g = 2h / (root - vy), no cancellation. */
    return 2.0 * l->h / (root - vy);
}

double ballistic_range(const struct launch *l)
{
    return l->u * cos(l->theta) * ballistic_flight_time(l);
}

double ballistic_y_at_x(const struct launch *l, double x)
{
    double c = cos(l->theta);
    return l->h + x * tan(l->theta) - l->g * x * x / (2.0 * l->u * l->u * c * c);
}

void ballistic_apogee(const struct launch *l, double *xa, double *ya)
{
    double s = sin(l->theta), c = cos(l->theta);
    if (s <= 0) {
        *xa = 0;
        *ya = l->h;
        return;
    }
    *xa = l->u * l->u * s * c / l->g;
    *ya = l->h + l->u * l->u * s * s / (2.0 * l->g);
}

void ballistic_sample(const struct launch *l, size_t n, struct trajectory *path)
{
    double T = ballistic_flight_time(l);
    double vx = l->u * cos(l->theta), vy = l->u * sin(l->theta);
    for (size_t i = 0; i < n; i++) {
        double t = T * (double)i / (double)(n - 1);
        struct integrate_state s = {t, vx * t, l->h + vy * t - 0.5 * l->g * t * t, vx,
                                vy - l->g * t};
        if (i == n - 1)
            s.y = 0;
        integrate_trajectory_push(path, s);
    }
}
