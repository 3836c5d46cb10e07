/* Task 6: the length of the path, and the angle that makes it longest.
 *
 * With w = v_y = u sin(theta) - g t, ds = sqrt(vx^2 + w^2) dt and
 * dt = -dw / g, so s = (1/g) * integral of sqrt(vx^2 + w^2) dw from the
 * landing speed to the launch one: G below is its antiderivative. G is odd,
 * so for an upward launch the two ends add instead of cancelling.
 *
 * The longest path is where ds/dtheta = 0. Differentiating G (dG/dw =
 * sqrt(vx^2 + w^2), dG/dvx = vx asinh(w / vx)) with dvx/dtheta = -w0,
 * dw0/dtheta = vx and dw1/dtheta = -w0 vx / |w1| gives
 *
 *     g ds/dtheta = vx F(theta),
 *     F = u + v1 w0 / |w1| - w0 (asinh(w0 / vx) + asinh(|w1| / vx)),
 *
 * v1 = sqrt(u^2 + 2 g h) the landing speed. F falls from u > 0 at theta = 0
 * to -infinity at 90 degrees, once, so bisection on its sign finds the
 * angle to the last bit (a search on s itself, flat at its top, stops at
 * sqrt(eps)). With h = 0, F = 0 is sin(theta) asinh(tan(theta)) = 1:
 * 56.4658 degrees. See docs/tasks.md, task 6.
 */
#include "model/arclength.h"

#include <math.h>

#include "model/maxrange.h"

static double G(double w, double vx)
{
    double a = fabs(w);
    double r = a * sqrt(vx * vx + a * a) + (vx > 0 ? vx * vx * asinh(a / vx) : 0);
    return copysign(0.5 * r, w);
}

double arclength_of(const struct launch *l)
{
    double vx = l->u * cos(l->theta), w0 = l->u * sin(l->theta);
    double w1 = -sqrt(w0 * w0 + 2 * l->g * l->h);
    return (G(w0, vx) - G(w1, vx)) / l->g;
}

/* F(theta) above: positive below the longest path's angle, negative above. */
static double slope_factor(double theta, double u, double h, double g)
{
    double vx = u * cos(theta), w0 = u * sin(theta);
    double w1 = sqrt(w0 * w0 + 2 * g * h), v1 = sqrt(u * u + 2 * g * h);
    if (!(vx > 0))
        return -1;
    double lift = w1 > 0 ? v1 * w0 / w1 : u; /* w1 = 0 only with w0 = h = 0 */
    return u + lift - w0 * (asinh(w0 / vx) + asinh(w1 / vx));
}

double arclength_best_theta(double u, double h, double g)
{
    double a = 0, b = M_PI / 2;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (a + b);
        if (mid <= a || mid >= b)
            break;
        if (slope_factor(mid, u, h, g) > 0)
            a = mid;
        else
            b = mid;
    }
    return 0.5 * (a + b);
}

void arclength_solve(const struct launch *l, struct arclength_result *r)
{
    r->s = arclength_of(l);
    struct launch m = *l;
    m.theta = maxrange_theta(l->u, l->h, l->g);
    r->s_max_range = arclength_of(&m);

    m.theta = arclength_best_theta(l->u, l->h, l->g);
    r->theta_s_max_deg = ballistic_rad2deg(m.theta);
    r->s_max = arclength_of(&m);
}

void arclength_sweep(const struct launch *l, size_t n, double *th, double *s, double *R)
{
    for (size_t i = 0; i < n; i++) {
        th[i] = 90.0 * (double)i / (double)(n - 1);
        struct launch li = *l;
        li.theta = ballistic_deg2rad(th[i]);
        s[i] = arclength_of(&li);
        R[i] = ballistic_range(&li);
    }
    R[n - 1] = 0;
}
