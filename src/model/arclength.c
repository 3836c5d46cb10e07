/* Task 6: the length of the path, and the angle that makes it longest.
 *
 * With w = v_y = u sin(theta) - g t, ds = sqrt(vx^2 + w^2) dt and
 * dt = -dw / g, so s = (1/g) * integral of sqrt(vx^2 + w^2) dw from the
 * landing speed to the launch one: G below is its antiderivative. G is odd,
 * so for an upward launch the two ends add instead of cancelling.
 *
 * The longest path is found by golden-section search on (0, 90) degrees,
 * polished by parabolic steps: s(theta) has one maximum there (at 56.47
 * degrees when h = 0).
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

double arc_length(const struct launch *l)
{
    double vx = l->u * cos(l->theta), w0 = l->u * sin(l->theta);
    double w1 = -sqrt(w0 * w0 + 2 * l->g * l->h);
    return (G(w0, vx) - G(w1, vx)) / l->g;
}

void arclength_solve(const struct launch *l, struct arclength_result *r)
{
    r->s = arc_length(l);
    struct launch m = *l;
    m.theta = maxrange_theta(l->u, l->h, l->g);
    r->s_max_range = arc_length(&m);

    const double phi = (sqrt(5.0) - 1) / 2;
    double a = 0, b = M_PI / 2;
    double c = b - phi * (b - a), d = a + phi * (b - a);
    m.theta = c;
    double fc = arc_length(&m);
    m.theta = d;
    double fd = arc_length(&m);
    for (int i = 0; i < 200 && b - a > 1e-15; i++) {
        if (fc > fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            m.theta = c;
            fc = arc_length(&m);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            m.theta = d;
            fd = arc_length(&m);
        }
    }
    /* Golden section stops at sqrt(eps) in theta on a flat peak; a few
     * parabolic steps through three nearby values of s finish the job. */
    double t0 = 0.5 * (a + b);
    for (int i = 0; i < 3; i++) {
        double step = 1e-4 / (i * 30 + 1);
        m.theta = t0 - step;
        double fm = arc_length(&m);
        m.theta = t0;
        double f0 = arc_length(&m);
        m.theta = t0 + step;
        double fp = arc_length(&m);
        double curv = fp - 2 * f0 + fm;
        if (!(curv < 0))
            break;
        t0 -= step * (fp - fm) / (2 * curv);
    }
    m.theta = t0;
    r->theta_s_max_deg = rad2deg(m.theta);
    r->s_max = arc_length(&m);
}

void arclength_sweep(const struct launch *l, size_t n, double *th, double *s, double *R)
{
    for (size_t i = 0; i < n; i++) {
        th[i] = 90.0 * (double)i / (double)(n - 1);
        struct launch li = *l;
        li.theta = deg2rad(th[i]);
        s[i] = arc_length(&li);
        R[i] = ballistic_range(&li);
    }
    R[n - 1] = 0;
}
