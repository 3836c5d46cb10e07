/* Models of tasks 1 and 2 against the closed forms and against an
 * independent numerical integration, over a grid of inputs that includes
 * h = 0, very large h, theta near 0 and near 90 degrees, and theta < 0.
 *
 * The independent reference integrates the equations of motion
 * (x' = vx, y' = vy, vy' = -g) with classical RK4 and finds events (landing,
 * apogee) by bisection on partial RK4 steps. It shares no code with the
 * models and uses none of the closed forms.
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "model/analytic.h"
#include "model/ballistic.h"
#include "model/simple.h"

struct state {
    double x, y, vx, vy;
};

static struct state rk4_step(struct state s, double g, double h)
{
    /* f(s) = (vx, vy, 0, -g) */
    struct state k1 = {s.vx, s.vy, 0, -g};
    struct state s2 = {s.x + h / 2 * k1.x, s.y + h / 2 * k1.y, s.vx, s.vy + h / 2 * k1.vy};
    struct state k2 = {s2.vx, s2.vy, 0, -g};
    struct state s3 = {s.x + h / 2 * k2.x, s.y + h / 2 * k2.y, s.vx, s.vy + h / 2 * k2.vy};
    struct state k3 = {s3.vx, s3.vy, 0, -g};
    struct state s4 = {s.x + h * k3.x, s.y + h * k3.y, s.vx, s.vy + h * k3.vy};
    struct state k4 = {s4.vx, s4.vy, 0, -g};
    struct state r = {
        s.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
        s.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
        s.vx,
        s.vy + h / 6 * (k1.vy + 2 * k2.vy + 2 * k3.vy + k4.vy),
    };
    return r;
}

/* Bisect inside [0, h] from s for the zero of f (which changes sign). */
static double bisect(struct state s, double g, double h, int which)
{
    double lo = 0, hi = h;
    for (int i = 0; i < 200; i++) {
        double mid = (lo + hi) / 2;
        struct state m = rk4_step(s, g, mid);
        double f = which == 0 ? m.y : m.vy;
        if (f > 0)
            lo = mid;
        else
            hi = mid;
        if (hi - lo <= 1e-17 * hi)
            break;
    }
    return (lo + hi) / 2;
}

struct reference {
    double T, R, xa, ya;
};

static struct reference integrate(double u, double theta_deg, double h0, double g)
{
    double th = theta_deg * acos(-1.0) / 180.0;
    struct state s = {0, h0, u * cos(th), u * sin(th)};
    struct reference ref = {0, 0, 0, h0};
    /* Step size: a fraction of the time scale of the flight. */
    double scale = (fabs(s.vy) + sqrt(s.vy * s.vy + 2 * g * h0)) / g;
    double dt = scale / 1000;
    double t = 0;
    int apogee_done = s.vy <= 0;
    for (long i = 0; i < 100000; i++) {
        struct state n = rk4_step(s, g, dt);
        if (!apogee_done && n.vy <= 0) {
            double ta = bisect(s, g, dt, 1);
            struct state a = rk4_step(s, g, ta);
            ref.xa = a.x;
            ref.ya = a.y;
            apogee_done = 1;
        }
        if (n.y <= 0 && (n.vy < 0)) {
            double tl = bisect(s, g, dt, 0);
            struct state l = rk4_step(s, g, tl);
            ref.T = t + tl;
            ref.R = l.x;
            return ref;
        }
        s = n;
        t += dt;
    }
    ref.T = ref.R = NAN;
    return ref;
}

static const double us[] = {0.5, 10, 150, 3000};
static const double thetas[] = {-89.9, -45, -5, 0, 1e-4, 30, 42, 45, 60, 89, 89.999};
static const double hs[] = {0, 1, 2, 1000, 1e6};
static const double gs[] = {9.81, 1.62};

#define N(a) (sizeof a / sizeof *a)

static void grid_analytic(void)
{
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(thetas); b++)
            for (size_t c = 0; c < N(hs); c++)
                for (size_t d = 0; d < N(gs); d++) {
                    double u = us[a], th = thetas[b], h = hs[c], g = gs[d];
                    if (h == 0 && th <= 0)
                        continue; /* rejected by the scene check: no flight */
                    struct reference ref = integrate(u, th, h, g);
                    struct launch l = {u, ballistic_deg2rad(th), h, g};
                    struct analytic_result r;
                    analytic_run(&l, 101, &r);
                    double len = u * u / g + h; /* length scale for zero values */
                    CHECK(check_close(r.T, ref.T, 1e-9, 1e-300),
                          "T u=%g theta=%g h=%g g=%g: %.17g vs %.17g", u, th, h, g, r.T, ref.T);
                    CHECK(check_close(r.R, ref.R, 1e-9, 1e-12 * len),
                          "R u=%g theta=%g h=%g g=%g: %.17g vs %.17g", u, th, h, g, r.R, ref.R);
                    CHECK(check_close(r.xa, ref.xa, 1e-9, 1e-12 * len),
                          "x_a u=%g theta=%g h=%g: %.17g vs %.17g", u, th, h, r.xa, ref.xa);
                    CHECK(check_close(r.ya, ref.ya, 1e-9, 1e-12 * len),
                          "y_a u=%g theta=%g h=%g: %.17g vs %.17g", u, th, h, r.ya, ref.ya);
                    /* The docs/tasks.md range formula, evaluated as written. */
                    double s = sin(l.theta), co = cos(l.theta);
                    double R2 = u * u / g * (s * co + co * sqrt(s * s + 2 * g * h / (u * u)));
                    CHECK(check_close(r.R, R2, 1e-9, 1e-9 * len), "R formula: %.17g vs %.17g",
                          r.R, R2);
                    /* Every sample lies on y(x); the curve ends on the ground at R. */
                    CHECK(r.x[0] == 0 && r.y[0] == h, "starts at (0, h)");
                    CHECK(r.x[r.n - 1] == r.R && r.y[r.n - 1] == 0, "ends at (R, 0)");
                    int off = 0;
                    for (size_t i = 1; i + 1 < r.n; i++) {
                        /* y at x from the parametric motion x = vx t */
                        double t = r.x[i] / (u * co);
                        double yt = h + u * s * t - 0.5 * g * t * t;
                        if (!check_close(r.y[i], yt, 1e-9, 1e-9 * len))
                            off++;
                    }
                    CHECK(off == 0, "%d samples off y(x), u=%g theta=%g h=%g", off, u, th, h);
                    analytic_free(&r);
                }
}

static void grid_simple(void)
{
    static const double dts[] = {0.02, 0.1, 1e-3, 7};
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(thetas); b++)
            for (size_t c = 0; c < N(hs); c++)
                for (size_t e = 0; e < N(dts); e++) {
                    double u = us[a], th = thetas[b], h = hs[c], g = 9.81;
                    if (h == 0 && th <= 0)
                        continue;
                    struct simple_params p = {{u, ballistic_deg2rad(th), h, g}, dts[e]};
                    if (simple_step_count(&p) > 2e5)
                        continue; /* keep the test quick; large counts below */
                    struct reference ref = integrate(u, th, h, g);
                    struct simple_result r;
                    struct ap_err err;
                    CHECK(simple_run(&p, &r, &err) == 0, "simple_run failed");
                    double len = u * u / g + h;
                    CHECK(check_close(r.T, ref.T, 1e-9, 1e-300), "T u=%g th=%g h=%g dt=%g: "
                          "%.17g vs %.17g", u, th, h, dts[e], r.T, ref.T);
                    CHECK(check_close(r.R, ref.R, 1e-9, 1e-12 * len), "R u=%g th=%g h=%g dt=%g: "
                          "%.17g vs %.17g", u, th, h, dts[e], r.R, ref.R);
                    CHECK(r.path.y[r.path.n - 1] == 0, "last point on the ground");
                    CHECK(r.steps == r.path.n - 1, "steps = points - 1");
                    int below = 0;
                    for (size_t i = 0; i < r.path.n; i++)
                        below += r.path.y[i] < 0;
                    CHECK(below == 0, "%d points below ground", below);
                    /* Same points as the literal update x += vx dt,
                     * y += vy dt - g dt^2/2, vy -= g dt (checked where its
                     * accumulated rounding stays far below the tolerance). */
                    if (r.path.n < 5000) {
                        double x = 0, y = h, vx = u * cos(p.launch.theta),
                               vy = u * sin(p.launch.theta);
                        int diff = 0;
                        for (size_t i = 1; i + 1 < r.path.n; i++) {
                            x += vx * p.dt;
                            y += vy * p.dt - 0.5 * g * p.dt * p.dt;
                            vy -= g * p.dt;
                            if (!check_close(r.path.x[i], x, 1e-9, 1e-9 * len) ||
                                !check_close(r.path.y[i], y, 1e-9, 1e-9 * len))
                                diff++;
                        }
                        CHECK(diff == 0, "%d points differ from the literal update", diff);
                    }
                    simple_free(&r);
                }
    /* Four million steps, the budget: no drift, no overflow. */
    struct simple_params p = {{20, ballistic_deg2rad(45), 2, 9.81}, 7.6e-7};
    struct simple_result r;
    struct ap_err err;
    CHECK(simple_run(&p, &r, &err) == 0, "4M-step run: %s", err.msg);
    CHECK(r.steps > 3900000 && r.steps <= INTEGRATE_BUDGET_STEPS, "4M-step run: %zu steps",
          r.steps);
    CHECK(check_close(r.T, ballistic_flight_time(&p.launch), 1e-12, 0), "4M-step T");
    simple_free(&r);
    p.dt = 1e-8;
    CHECK(simple_run(&p, &r, &err) == -1, "too many steps is refused");
}

int main(void)
{
    grid_analytic();
    grid_simple();
    /* The challenge's numbers for task 2's defaults (docs/tasks.md check). */
    struct launch l = {10, ballistic_deg2rad(42), 1, 9.81};
    struct analytic_result r;
    analytic_run(&l, 2000, &r);
    CHECK(fabs(r.R - 11.15) < 0.005 && fabs(r.xa - 5.07) < 0.005 && fabs(r.ya - 3.28) < 0.005 &&
          fabs(r.T - 1.50) < 0.005, "defaults: R=%g xa=%g ya=%g T=%g", r.R, r.xa, r.ya, r.T);
    analytic_free(&r);
    return check_report("test_model");
}
