/* Models of tasks 3 to 9, and the shared integrator, against independent
 * computations over grids of inputs that include the docs/tasks.md defaults.
 *
 * No check re-evaluates the closed form a model uses. The references are
 * built here from the equations of motion alone:
 *   - drag-free motion x = u c t, y = h + u s t - g t^2 / 2 evaluated
 *     directly; landing times by bisection on y(t);
 *   - maxima over an angle or a distance by golden-section search, refined
 *     by parabolic steps where the location (not only the value) matters;
 *   - path lengths by adaptive Simpson quadrature of the speed;
 *   - flight with drag by classical RK4 with small steps, landing and apogee
 *     by bisection on partial RK4 steps.
 * Numbers quoted in docs/tasks.md appear only as sanity checks.
 *
 * Tolerances are the (1e-9 and so on). Where double precision alone
 * cannot reach them, because the quantity is ill-conditioned (an angle near
 * 90 degrees handed over in degrees, a difference of nearly equal terms),
 * the tolerance adds the rounding the inputs imply; each such term is a few
 * DBL_EPSILON times the size of what is rounded, and is named where used.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/arclength.h"
#include "model/ballistic.h"
#include "model/bounce.h"
#include "model/drag.h"
#include "model/envelope.h"
#include "model/integrate.h"
#include "model/maxrange.h"
#include "model/rangetime.h"
#include "model/target.h"

#define N(a) (sizeof(a) / sizeof *(a))
#define PI 3.14159265358979323846
#define EPS DBL_EPSILON

static double rad(double d) { return d * (PI / 180.0); }
static double deg(double r) { return r * (180.0 / PI); }

/* ------------------------------------------------------------------------ */
/* Numerical tools                                                          */
/* ------------------------------------------------------------------------ */

typedef double (*fn1)(double x, const void *ctx);

/* A zero of f in [a, b] (a < b) where f(a) and f(b) differ in sign:
 * bisection down to adjacent doubles. */
static double bisect(fn1 f, const void *ctx, double a, double b)
{
    int pa = f(a, ctx) > 0;
    for (int i = 0; i < 3000; i++) {
        double m = a + (b - a) / 2;
        if (m <= a || m >= b)
            break;
        if ((f(m, ctx) > 0) == pa)
            a = m;
        else
            b = m;
    }
    return a + (b - a) / 2;
}

/* Golden-section search for the maximum (sign = +1) or minimum (sign = -1)
 * of a unimodal f on [a, b], until the bracket is narrower than xtol (or
 * than rounding allows). Returns the best value, its abscissa in *xbest. */
static double golden(fn1 f, const void *ctx, double a, double b, double xtol, double sign,
                     double *xbest)
{
    const double r = 0.61803398874989484820;
    double c = b - r * (b - a), d = a + r * (b - a);
    double fc = sign * f(c, ctx), fd = sign * f(d, ctx);
    for (int i = 0; i < 500 && c < d && b - a > xtol; i++) {
        if (fc >= fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = sign * f(c, ctx);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = sign * f(d, ctx);
        }
    }
    if (fc >= fd) {
        *xbest = c;
        return sign * fc;
    }
    *xbest = d;
    return sign * fd;
}

/* Refine an interior maximum of a smooth f near x: move to the vertex of the
 * parabola through x - d, x, x + d, a few times. The result's bias is
 * O(d^2 f'''/f'') and its noise (rounding of f) / (f'' d), so the caller
 * picks d between the two. */
static double argmax_refine(fn1 f, const void *ctx, double x, double d)
{
    for (int i = 0; i < 5; i++) {
        double fm = f(x - d, ctx), f0 = f(x, ctx), fp = f(x + d, ctx);
        double curv = fp - 2 * f0 + fm;
        if (!(curv < 0))
            break;
        double step = d * (fm - fp) / (2 * curv);
        if (!(fabs(step) <= d))
            break;
        x += step;
    }
    return x;
}

/* Adaptive Simpson with the Richardson correction (Lyness). */
static double simpson_rec(fn1 f, const void *ctx, double a, double b, double fa, double fm,
                          double fb, double whole, double tol, int depth)
{
    double m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
    double flm = f(lm, ctx), frm = f(rm, ctx);
    double left = (m - a) / 6 * (fa + 4 * flm + fm);
    double right = (b - m) / 6 * (fm + 4 * frm + fb);
    double delta = left + right - whole;
    if (depth <= 0 || fabs(delta) <= 15 * tol)
        return left + right + delta / 15;
    return simpson_rec(f, ctx, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
           simpson_rec(f, ctx, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

/* Integral of f over [a, b] to about tol (absolute). Sixteen panels first,
 * so that no feature hides between the first samples. */
static double integrate(fn1 f, const void *ctx, double a, double b, double tol)
{
    double sum = 0;
    for (int i = 0; i < 16; i++) {
        double lo = a + (b - a) * i / 16, hi = a + (b - a) * (i + 1) / 16;
        double fl = f(lo, ctx), fh = f(hi, ctx), fmid = f((lo + hi) / 2, ctx);
        sum += simpson_rec(f, ctx, lo, hi, fl, fmid, fh, (hi - lo) / 6 * (fl + 4 * fmid + fh),
                           tol / 16, 50);
    }
    return sum;
}

/* Both NaN, or close. */
static int same_or_nan(double a, double b, double rel)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return check_close(a, b, rel, 1e-300);
}

/* ------------------------------------------------------------------------ */
/* Drag-free flight, straight from the equations of motion                  */
/* ------------------------------------------------------------------------ */

/* Height at time t of the launch l (from (0, h)). */
static double free_y(const struct launch *l, double t)
{
    return l->h + l->u * sin(l->theta) * t - 0.5 * l->g * t * t;
}

static double free_y_fn(double t, const void *ctx) { return free_y(ctx, t); }

/* Landing time: bisection on y(t) between the highest point (where v_y =
 * u s - g t = 0), or the launch when it goes down, and a time with y < 0.
 * Needs y > 0 at that start: h > 0, or h = 0 with theta > 0. */
static double land_time(const struct launch *l)
{
    double vy = l->u * sin(l->theta);
    double lo = vy > 0 ? vy / l->g : 0;
    double hi = lo + 2 * (fabs(vy) + sqrt(l->g * l->h)) / l->g + 1e-300;
    while (free_y(l, hi) > 0)
        hi = lo + 2 * (hi - lo);
    return bisect(free_y_fn, l, lo, hi);
}

/* Horizontal distance at landing. */
static double land_range(const struct launch *l)
{
    return l->u * cos(l->theta) * land_time(l);
}

/* Height of the path launched at (u, th) from (0, h) when it is at
 * horizontal distance X: the time X / v_x, then y(t). */
static double height_at(double u, double th, double h, double g, double X)
{
    double t = X / (u * cos(th));
    return h + u * sin(th) * t - 0.5 * g * t * t;
}

/* Size of the terms height_at sums (their rounding is ~EPS times this). */
static double height_terms(double u, double th, double h, double g, double X)
{
    double t = X / (u * cos(th));
    return fabs(h) + fabs(u * sin(th) * t) + 0.5 * g * t * t;
}

/* d(height_at)/d(theta): with t = X / (u c), dt/dtheta = t tan(theta). */
static double height_slope(double u, double th, double g, double X)
{
    double c = cos(th), t = X / (u * c);
    return X / (c * c) - g * t * t * tan(th);
}

struct at_x {
    double u, h, g, X;
};

static double height_at_fn(double th, const void *ctx)
{
    const struct at_x *a = ctx;
    return height_at(a->u, th, a->h, a->g, a->X);
}

/* Launch angles searched: all of (-90, 90) degrees but a sliver at each end. */
#define TH_LIM (PI / 2 - 1e-9)

/* The greatest height at X over every launch angle at speed u, and the
 * angle that gives it (golden section over theta: the height is a concave
 * quadratic in tan(theta), so unimodal in theta). */
static double best_height(double u, double h, double g, double X, double *th)
{
    struct at_x a = {u, h, g, X};
    double x;
    double y = golden(height_at_fn, &a, -TH_LIM, TH_LIM, 0, 1, &x);
    if (th)
        *th = x;
    return y;
}

struct reach {
    double h, g, X, Y;
};

static double reach_margin(double u, const void *ctx)
{
    const struct reach *r = ctx;
    return best_height(u, r->h, r->g, r->X, NULL) - r->Y;
}

/* The least speed that reaches (X, Y): bisection on the best height at X. */
static double least_speed(double X, double Y, double h, double g)
{
    struct reach r = {h, g, X, Y};
    double hi = 1;
    while (reach_margin(hi, &r) < 0)
        hi *= 2;
    double lo = hi;
    while (reach_margin(lo, &r) >= 0)
        lo /= 2;
    return bisect(reach_margin, &r, lo, hi);
}

struct aim {
    struct at_x a;
    double Y;
};

static double aim_fn(double th, const void *ctx)
{
    const struct aim *m = ctx;
    return height_at_fn(th, &m->a) - m->Y;
}

/* ------------------------------------------------------------------------ */
/* Reference integrator: classical RK4 of                                   */
/*   x'' = -k |v| v_x,   y'' = -g - k |v| v_y                                */
/* ------------------------------------------------------------------------ */

struct ref_state {
    double t, x, y, vx, vy;
};

struct ref_field {
    double g, k;
};

static void ref_accel(const struct ref_field *f, double vx, double vy, double *ax, double *ay)
{
    double v = sqrt(vx * vx + vy * vy);
    *ax = -f->k * v * vx;
    *ay = -f->g - f->k * v * vy;
}

static struct ref_state ref_step(const struct ref_field *f, struct ref_state s, double h)
{
    double ax1, ay1, ax2, ay2, ax3, ay3, ax4, ay4;
    ref_accel(f, s.vx, s.vy, &ax1, &ay1);
    double vx2 = s.vx + h / 2 * ax1, vy2 = s.vy + h / 2 * ay1;
    ref_accel(f, vx2, vy2, &ax2, &ay2);
    double vx3 = s.vx + h / 2 * ax2, vy3 = s.vy + h / 2 * ay2;
    ref_accel(f, vx3, vy3, &ax3, &ay3);
    double vx4 = s.vx + h * ax3, vy4 = s.vy + h * ay3;
    ref_accel(f, vx4, vy4, &ax4, &ay4);
    struct ref_state n = {
        s.t + h,
        s.x + h / 6 * (s.vx + 2 * vx2 + 2 * vx3 + vx4),
        s.y + h / 6 * (s.vy + 2 * vy2 + 2 * vy3 + vy4),
        s.vx + h / 6 * (ax1 + 2 * ax2 + 2 * ax3 + ax4),
        s.vy + h / 6 * (ay1 + 2 * ay2 + 2 * ay3 + ay4),
    };
    return n;
}

/* A partial RK4 step of length tau from s: its y (which = 0) or v_y (1). */
struct partial {
    const struct ref_field *f;
    struct ref_state s;
    int which;
};

static double partial_fn(double tau, const void *ctx)
{
    const struct partial *p = ctx;
    struct ref_state n = ref_step(p->f, p->s, tau);
    return p->which ? n.vy : n.y;
}

struct ref_flight {
    double T, R;    /* landing time and x */
    double xa, ya;  /* highest point (the start when v_y <= 0 there) */
};

/* Fly from s with steps of at most dt_max (and, with drag, at most
 * 0.02 / (k |v|), which keeps RK4 accurate when drag is strong). */
static struct ref_flight ref_fly(const struct ref_field *f, struct ref_state s, double dt_max)
{
    struct ref_flight r = {NAN, NAN, s.x, s.y};
    int rising = s.vy > 0;
    for (long i = 0; i < 50000000L; i++) {
        double dt = dt_max;
        if (f->k > 0)
            dt = fmin(dt_max, 0.02 / (f->k * sqrt(s.vx * s.vx + s.vy * s.vy) + 1e-300));
        struct ref_state n = ref_step(f, s, dt);
        if (rising && n.vy <= 0) {
            struct partial p = {f, s, 1};
            struct ref_state a = ref_step(f, s, bisect(partial_fn, &p, 0, dt));
            r.xa = a.x;
            r.ya = a.y;
            rising = 0;
        }
        if (n.y <= 0 && n.vy < 0) {
            struct partial p = {f, s, 0};
            double tau = bisect(partial_fn, &p, 0, dt);
            struct ref_state l = ref_step(f, s, tau);
            r.T = s.t + tau;
            r.R = l.x;
            return r;
        }
        s = n;
    }
    return r;
}

/* Drag-free reference flight of a launch, ~2000 steps over the flight. */
static struct ref_flight ref_free(const struct launch *l)
{
    struct ref_field f = {l->g, 0};
    struct ref_state s = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    double scale = (fabs(s.vy) + sqrt(s.vy * s.vy + 2 * l->g * l->h)) / l->g;
    return ref_fly(&f, s, scale / 2000);
}

/* ------------------------------------------------------------------------ */
/* The shared integrator under constant gravity                             */
/* ------------------------------------------------------------------------ */

static void test_integrator(void)
{
    static const struct integrate_state starts[] = {
        {0, 0, 2, 17.32, 10},    /* up from a height */
        {1.5, 3, 0, 5, 8},       /* up from the ground, clock not at 0 */
        {0, 0, 100, 3, -20},     /* thrown down */
        {0, -4, 5, 0, 0},        /* dropped from rest */
    };
    static const double dts[] = {10, 0.1, 0.01, 0.0037, 0.001};
    const double g = 9.81;
    for (int m = 0; m < 2; m++)
        for (size_t a = 0; a < N(starts); a++)
            for (size_t b = 0; b < N(dts); b++) {
                struct integrate_state s0 = starts[a];
                double dt = dts[b];
                const char *mn = m ? "RK4" : "Verlet";
                struct integrate_opts o = {.method = m ? INTEGRATE_RK4 : INTEGRATE_VERLET, .dt = dt,
                                       .max_steps = 100000000u, .accel = integrate_gravity,
                                       .accel_ctx = &g};
                struct trajectory path;
                memset(&path, 0, sizeof path);
                struct integrate_flight fl;
                struct ap_err err;
                int rc = integrate_fly(&o, s0, &path, &fl, &err);
                CHECK(rc == 0, "integrate_fly %s start %zu dt=%g: rc=%d", mn, a, dt, rc);
                if (rc != 0 || path.n == 0)
                    continue;
                /* Closed-form landing time, the root of y0 + vy t - g t^2/2
                 * written without cancellation for either sign of vy. */
                double root = sqrt(s0.vy * s0.vy + 2 * g * s0.y);
                double T = s0.vy >= 0 ? (s0.vy + root) / g : 2 * s0.y / (root - s0.vy);
                double len = s0.y + (s0.vx * s0.vx + s0.vy * s0.vy) / g;
                CHECK(check_close(fl.landing.t - s0.t, T, 1e-12, 0),
                      "integrate_fly %s start %zu dt=%g: flight time %.17g vs closed form %.17g", mn,
                      a, dt, fl.landing.t - s0.t, T);
                CHECK(fl.landing.y == 0, "integrate_fly %s start %zu dt=%g: landing y = %.3g", mn, a,
                      dt, fl.landing.y);
                CHECK(check_close(fl.landing.x, s0.x + s0.vx * T, 1e-12, 1e-12 * len),
                      "integrate_fly %s start %zu dt=%g: landing x %.17g vs %.17g", mn, a, dt,
                      fl.landing.x, s0.x + s0.vx * T);
                CHECK(check_close(fl.landing.vy, s0.vy - g * T, 1e-12, 1e-12 * (g * T)),
                      "integrate_fly %s start %zu dt=%g: landing vy %.17g vs %.17g", mn, a, dt,
                      fl.landing.vy, s0.vy - g * T);
                CHECK(check_close(fl.landing.vx, s0.vx, 1e-12, 1e-12),
                      "integrate_fly %s start %zu dt=%g: landing vx %.17g, launched with %.17g", mn, a,
                      dt, fl.landing.vx, s0.vx);
                /* Apogee: v_y = vy - g t = 0, or the start. */
                if (s0.vy > 0) {
                    double ta = s0.vy / g;
                    CHECK(check_close(fl.apogee.t - s0.t, ta, 1e-12, 0) &&
                              check_close(fl.apogee.y, s0.y + s0.vy * ta - 0.5 * g * ta * ta,
                                          1e-12, 0) &&
                              check_close(fl.apogee.x, s0.x + s0.vx * ta, 1e-12, 1e-12 * len),
                          "integrate_fly %s start %zu dt=%g: apogee (t %.17g, x %.17g, y %.17g) vs "
                          "(%.17g, %.17g, %.17g)",
                          mn, a, dt, fl.apogee.t, fl.apogee.x, fl.apogee.y, s0.t + ta,
                          s0.x + s0.vx * ta, s0.y + s0.vy * ta - 0.5 * g * ta * ta);
                } else {
                    CHECK(fl.apogee.t == s0.t && fl.apogee.x == s0.x && fl.apogee.y == s0.y,
                          "integrate_fly %s start %zu dt=%g: apogee (%g, %g, %g) not the start", mn,
                          a, dt, fl.apogee.t, fl.apogee.x, fl.apogee.y);
                }
                /* The path: start first, landing last, every state on the
                 * exact parabola (both methods are exact under constant
                 * gravity), never below ground. */
                size_t n = path.n;
                CHECK(path.t[0] == s0.t && path.x[0] == s0.x && path.y[0] == s0.y &&
                          path.vx[0] == s0.vx && path.vy[0] == s0.vy,
                      "integrate_fly %s start %zu dt=%g: path starts at (%g, %g, %g), not the start",
                      mn, a, dt, path.t[0], path.x[0], path.y[0]);
                CHECK(path.y[n - 1] == 0 && path.t[n - 1] == fl.landing.t &&
                          path.x[n - 1] == fl.landing.x,
                      "integrate_fly %s start %zu dt=%g: path ends at (t %.17g, x %.17g, y %.3g), "
                      "landing (t %.17g, x %.17g)",
                      mn, a, dt, path.t[n - 1], path.x[n - 1], path.y[n - 1], fl.landing.t,
                      fl.landing.x);
                CHECK(fl.steps == n - 1, "integrate_fly %s start %zu dt=%g: steps %zu, %zu points",
                      mn, a, dt, fl.steps, n);
                size_t off = 0, below = 0;
                for (size_t i = 0; i < n; i++) {
                    double tau = path.t[i] - s0.t;
                    double y = s0.y + s0.vy * tau - 0.5 * g * tau * tau;
                    if (!check_close(path.y[i], y, 1e-12, 1e-12 * len) ||
                        !check_close(path.vy[i], s0.vy - g * tau, 1e-12, 1e-12 * g * T))
                        off++;
                    below += path.y[i] < 0;
                }
                CHECK(off == 0, "integrate_fly %s start %zu dt=%g: %zu of %zu states off the parabola",
                      mn, a, dt, off, n);
                CHECK(below == 0, "integrate_fly %s start %zu dt=%g: %zu states below ground", mn, a,
                      dt, below);
                /* steps counts the final partial step: ceil(T / dt). */
                double q = T / dt;
                if (fabs(q - round(q)) > 1e-6)
                    CHECK(fl.steps == (size_t)ceil(q),
                          "integrate_fly %s start %zu dt=%g: %zu steps, expected ceil(%.6f)", mn, a,
                          dt, fl.steps, q);
                /* max_steps: exactly enough succeeds, one fewer is refused. */
                size_t need = fl.steps;
                integrate_trajectory_free(&path);
                o.max_steps = need;
                memset(&path, 0, sizeof path);
                rc = integrate_fly(&o, s0, &path, &fl, &err);
                CHECK(rc == 0, "integrate_fly %s start %zu dt=%g: max_steps = %zu (enough) gives %d",
                      mn, a, dt, need, rc);
                integrate_trajectory_free(&path);
                if (need > 1) {
                    o.max_steps = need - 1;
                    memset(&path, 0, sizeof path);
                    err.msg[0] = 0;
                    rc = integrate_fly(&o, s0, &path, &fl, &err);
                    CHECK(rc == -1 && err.msg[0] != 0,
                          "integrate_fly %s start %zu dt=%g: max_steps = %zu < %zu gives %d (msg '%s')",
                          mn, a, dt, need - 1, need, rc, rc ? err.msg : "");
                    integrate_trajectory_free(&path);
                }
            }
    /* A flight of ~2000 steps against a limit of 5. */
    struct integrate_opts o = {.method = INTEGRATE_VERLET, .dt = 0.001, .max_steps = 5,
                           .accel = integrate_gravity, .accel_ctx = &g};
    struct integrate_state s0 = {0, 0, 2, 17.32, 10};
    struct trajectory path;
    memset(&path, 0, sizeof path);
    struct integrate_flight fl;
    struct ap_err err;
    CHECK(integrate_fly(&o, s0, &path, &fl, &err) == -1, "max_steps = 5 for a 2200-step flight "
                                                      "is not refused");
    integrate_trajectory_free(&path);
}

/* ------------------------------------------------------------------------ */
/* Task 3: through a fixed point                                            */
/* ------------------------------------------------------------------------ */

/* One ball through (X, Y): its height at X, its time, and (an extra check)
 * its angle against a bisection root of height_at(theta) = Y. */
static void check_ball(const char *which, const struct target_params *p, double th_deg,
                       double T, double th_lo, double th_hi)
{
    double th = rad(th_deg);
    CHECK(isfinite(th_deg) && isfinite(T),
          "%s ball X=%g Y=%g u=%.17g h=%g: angle %g, time %g not finite", which, p->X, p->Y,
          p->u, p->h, th_deg, T);
    if (!isfinite(th_deg) || !isfinite(T))
        return;
    double y = height_at(p->u, th, p->h, p->g, p->X);
    double slope = height_slope(p->u, th, p->g, p->X);
    double terms = height_terms(p->u, th, p->h, p->g, p->X);
    /* 1e-9 m, plus the rounding of the sum, plus the angle's own rounding
     * (a few ulps from the degree conversions) times the slope dy/dtheta.
     * The last term matters only for near-vertical high balls at X = 1e-3:
     * at theta = 89.9999995 deg one ulp of the angle in degrees moves the
     * height at X by millimetres, which no double in degrees can avoid. */
    double tol = 1e-9 + 16 * EPS * terms + fabs(slope) * 4 * EPS * fabs(th);
    CHECK(fabs(y - p->Y) <= tol,
          "%s ball X=%g Y=%g u=%.17g h=%g g=%g: height at X %.17g (theta %.17g deg), |diff| "
          "%.3g > %.3g",
          which, p->X, p->Y, p->u, p->h, p->g, y, th_deg, fabs(y - p->Y), tol);
    double Tx = p->X / (p->u * cos(th));
    CHECK(check_close(T, Tx, 1e-9 + 8 * EPS * fabs(th * tan(th)), 0),
          "%s ball X=%g Y=%g u=%.17g h=%g: time %.17g vs X/(u cos theta) %.17g", which, p->X,
          p->Y, p->u, p->h, T, Tx);
    /* Extra: the angle itself, against the root in [th_lo, th_hi], to 1e-9
     * relative to its distance from 0 or from 90 degrees (whichever is
     * nearer: near 90 the path depends on 90 - theta), plus the ulps of the
     * degree conversions and the root's own uncertainty (rounding of the
     * height over its slope). */
    struct aim m = {{p->u, p->h, p->g, p->X}, p->Y};
    double root = bisect(aim_fn, &m, th_lo, th_hi);
    double rslope = fabs(height_slope(p->u, root, p->g, p->X));
    double rtol = 1e-9 * fmin(fabs(root), PI / 2 - fabs(root)) + 8 * EPS * fabs(root) +
                  64 * EPS * height_terms(p->u, root, p->h, p->g, p->X) / rslope;
    CHECK(fabs(th - root) <= rtol,
          "%s ball X=%g Y=%g u=%.17g h=%g: angle %.17g deg vs root %.17g deg (|diff| %.3g rad "
          "> %.3g)",
          which, p->X, p->Y, p->u, p->h, th_deg, deg(root), fabs(th - root), rtol);
}

/* Everything target_solve says for one set of inputs. my_umin is the least
 * speed found by least_speed(). */
static void check_target(const struct target_params *p, double my_umin)
{
    struct target_result r;
    target_solve(p, &r);
    int reach = p->u >= my_umin;
    /* Leave alone speeds within rounding of the least one. */
    if (fabs(p->u - my_umin) > 1e-12 * my_umin)
        CHECK(r.reachable == reach, "X=%g Y=%g h=%g u=%.17g: reachable %d, expected %d "
                                    "(least speed %.17g)",
              p->X, p->Y, p->h, p->u, r.reachable, reach, my_umin);
    CHECK(isfinite(r.u_min) && isfinite(r.theta_min_deg) && isfinite(r.T_min),
          "X=%g Y=%g h=%g u=%g: u_min %g theta_min %g T_min %g not all finite", p->X, p->Y,
          p->h, p->u, r.u_min, r.theta_min_deg, r.T_min);
    if (!reach) {
        CHECK(isnan(r.theta_low_deg) && isnan(r.theta_high_deg) && isnan(r.T_low) &&
                  isnan(r.T_high),
              "out of reach X=%g Y=%g h=%g u=%g (u_min %g): low %g high %g T_low %g T_high %g, "
              "expected NaN",
              p->X, p->Y, p->h, p->u, r.u_min, r.theta_low_deg, r.theta_high_deg, r.T_low,
              r.T_high);
        return;
    }
    /* The two roots lie either side of the best angle at this speed. */
    double thb;
    best_height(p->u, p->h, p->g, p->X, &thb);
    check_ball("low", p, r.theta_low_deg, r.T_low, -TH_LIM, thb);
    check_ball("high", p, r.theta_high_deg, r.T_high, thb, TH_LIM);
    CHECK(r.theta_low_deg <= r.theta_high_deg,
          "X=%g Y=%g h=%g u=%g: low %.17g above high %.17g", p->X, p->Y, p->h, p->u,
          r.theta_low_deg, r.theta_high_deg);
}

static void test_target(void)
{
    static const double Xs[] = {1e-3, 1, 100, 1000, 5000};
    static const double Yps[] = {-100, -1, 0, 1, 300, 2000}; /* Y - h */
    static const double hs[] = {0, 2, 100};
    static const double fs[] = {0.5, 0.999, 1.001, 1.5, 4}; /* u / least speed */
    static const double gs[] = {9.81, 1.62};
    for (size_t gi = 0; gi < N(gs); gi++)
        for (size_t a = 0; a < N(Xs); a++)
            for (size_t b = 0; b < N(Yps); b++)
                for (size_t c = 0; c < N(hs); c++) {
                    double X = Xs[a], h = hs[c], Y = h + Yps[b], Yp = Yps[b], g = gs[gi];
                    if (gi > 0 && (c != 1 || a == 0))
                        continue; /* the Moon on a smaller grid */
                    double mine = least_speed(X, Y, h, g);
                    /* u_min, whatever u is. */
                    struct target_params p = {X, Y, 150, g, h};
                    struct target_result r;
                    target_solve(&p, &r);
                    double um = r.u_min;
                    CHECK(check_close(um, mine, 1e-9, 0),
                          "u_min X=%g Y=%g h=%g g=%g: %.17g vs least speed by bisection %.17g", X,
                          Y, h, g, um, mine);
                    /* The discriminant vanishes at u_min, to the rounding of
                     * its own terms (it is a difference of terms that nearly
                     * cancel when X is small and Y' < 0). */
                    double u2 = um * um, u4 = u2 * u2;
                    double disc = u4 - g * (g * X * X + 2 * Yp * u2);
                    double dterm = u4 + g * g * X * X + 2 * g * fabs(Yp) * u2;
                    CHECK(fabs(disc) <= 1e-12 * dterm,
                          "discriminant at u_min X=%g Y=%g h=%g g=%g: %.3g, relative to u^4 "
                          "%.3g, to its terms %.3g",
                          X, Y, h, g, disc, disc / u4, disc / dterm);
                    /* Just below u_min nothing reaches; at u_min the best
                     * angle just reaches. */
                    double ybelow = best_height(um * (1 - 1e-6), h, g, X, NULL);
                    CHECK(ybelow < Y, "u_min X=%g Y=%g h=%g: at u_min*(1-1e-6) the best height "
                                      "at X is %.17g >= Y",
                          X, Y, h, ybelow);
                    double thbest;
                    double ybest = best_height(um, h, g, X, &thbest);
                    double L = um * um / g + fabs(Yp) + X;
                    double ytol = fmax(1e-9, 1e-12 * L);
                    CHECK(fabs(ybest - Y) <= ytol,
                          "u_min X=%g Y=%g h=%g: best height at X at u_min %.17g vs Y (|diff| "
                          "%.3g > %.3g)",
                          X, Y, h, ybest, fabs(ybest - Y), ytol);
                    /* theta_min is that best angle. Refine the golden-section
                     * angle with parabolic steps a little inside (-90, 90). */
                    struct at_x ax = {um, h, g, X};
                    double room = PI / 2 - fabs(thbest);
                    double thr = argmax_refine(height_at_fn, &ax, thbest, 1e-4 * fmin(1, room));
                    double thtol = 1e-6 * fmin(1, deg(room));
                    CHECK(fabs(r.theta_min_deg - deg(thr)) <= thtol,
                          "theta_min X=%g Y=%g h=%g: %.17g deg vs best angle %.17g deg", X, Y, h,
                          r.theta_min_deg, deg(thr));
                    double thm = rad(r.theta_min_deg);
                    double ymin = height_at(um, thm, h, g, X);
                    CHECK(fabs(ymin - Y) <= ytol + 16 * EPS * height_terms(um, thm, h, g, X),
                          "theta_min X=%g Y=%g h=%g: height at X %.17g vs Y", X, Y, h, ymin);
                    double Tm = X / (um * cos(thm));
                    CHECK(check_close(r.T_min, Tm, 1e-9 + 8 * EPS * fabs(thm * tan(thm)), 0),
                          "T_min X=%g Y=%g h=%g: %.17g vs X/(u cos theta) %.17g", X, Y, h,
                          r.T_min, Tm);
                    /* The default speed and speeds about the least one. */
                    check_target(&p, mine);
                    for (size_t f = 0; f < N(fs); f++) {
                        p.u = fs[f] * mine;
                        check_target(&p, mine);
                    }
                    /* Edge: u exactly the model's u_min is within reach and
                     * both balls are the minimum-speed one. */
                    p.u = um;
                    target_solve(&p, &r);
                    CHECK(r.reachable == 1 && fabs(r.theta_low_deg - r.theta_min_deg) < 1e-5 &&
                              fabs(r.theta_high_deg - r.theta_min_deg) < 1e-5,
                          "u = u_min X=%g Y=%g h=%g: reachable %d, low %.17g high %.17g vs "
                          "theta_min %.17g",
                          X, Y, h, r.reachable, r.theta_low_deg, r.theta_high_deg,
                          r.theta_min_deg);
                }
    /* The defaults: X=1000, Y=300, u=150, g=9.81, h=0 (within reach). */
    struct target_params p = {1000, 300, 150, 9.81, 0};
    double mine = least_speed(p.X, p.Y, p.h, p.g);
    struct target_result r;
    target_solve(&p, &r);
    CHECK(r.reachable == 1 && check_close(r.u_min, mine, 1e-9, 0),
          "defaults: reachable %d, u_min %.17g vs %.17g", r.reachable, r.u_min, mine);
    check_target(&p, mine);
}

/* ------------------------------------------------------------------------ */
/* Task 4: maximum range                                                    */
/* ------------------------------------------------------------------------ */

struct uhg {
    double u, h, g;
};

static double range_fn(double th, const void *ctx)
{
    const struct uhg *c = ctx;
    struct launch l = {c->u, th, c->h, c->g};
    return land_range(&l);
}

/* The maximum of R(theta) over (0, 90) degrees, numerically; its angle in
 * *th (radians). */
static double my_max_range(double u, double h, double g, double *th)
{
    struct uhg c = {u, h, g};
    double x;
    golden(range_fn, &c, 1e-6, PI / 2 - 1e-6, 1e-7, 1, &x);
    x = argmax_refine(range_fn, &c, x, 1e-4);
    *th = x;
    return range_fn(x, &c);
}

static void test_maxrange(void)
{
    static const double us[] = {1, 10, 150};
    static const double hs[] = {0, 2, 50, 1000};
    static const double gs[] = {9.81, 1.62};
    static const double thetas[] = {-30, 10, 45, 60, 85};
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(hs); b++)
            for (size_t c = 0; c < N(gs); c++) {
                double u = us[a], h = hs[b], g = gs[c];
                double thm;
                double Rm = my_max_range(u, h, g, &thm);
                double th_model = maxrange_theta(u, h, g), R_model = maxrange_range(u, h, g);
                CHECK(check_close(R_model, Rm, 1e-9, 0),
                      "maxrange_range u=%g h=%g g=%g: %.17g vs numerical maximum %.17g", u, h, g,
                      R_model, Rm);
                CHECK(fabs(deg(th_model) - deg(thm)) <= 1e-6,
                      "maxrange_theta u=%g h=%g g=%g: %.17g deg vs numerical %.17g deg", u, h, g,
                      deg(th_model), deg(thm));
                if (h == 0)
                    CHECK(fabs(deg(th_model) - 45) <= 1e-9,
                          "maxrange_theta u=%g h=0 g=%g: %.17g deg, not 45", u, g,
                          deg(th_model));
                /* R at the model's angle is the maximum too. */
                struct launch lm = {u, th_model, h, g};
                CHECK(check_close(land_range(&lm), Rm, 1e-9, 0),
                      "u=%g h=%g g=%g: R at theta_max %.17g vs maximum %.17g", u, h, g,
                      land_range(&lm), Rm);
                double Tm = land_time(&lm);
                for (size_t d = 0; d < N(thetas); d++) {
                    double thd = thetas[d];
                    if (h == 0 && thd <= 0)
                        continue;
                    struct launch l = {u, rad(thd), h, g};
                    struct maxrange_result r;
                    maxrange_solve(&l, &r);
                    CHECK(check_close(r.theta_max_deg, deg(th_model), 1e-12, 0) &&
                              check_close(r.R_max, R_model, 1e-12, 0),
                          "maxrange_solve u=%g theta=%g h=%g g=%g: theta_max %.17g R_max %.17g "
                          "vs the functions' %.17g %.17g",
                          u, thd, h, g, r.theta_max_deg, r.R_max, deg(th_model), R_model);
                    CHECK(check_close(r.T_max, Tm, 1e-9, 0),
                          "T_max u=%g theta=%g h=%g g=%g: %.17g vs landing time at theta_max "
                          "%.17g",
                          u, thd, h, g, r.T_max, Tm);
                    struct ref_flight ref = ref_free(&l);
                    double len = u * u / g + h;
                    CHECK(check_close(r.R, ref.R, 1e-9, 1e-12 * len),
                          "R u=%g theta=%g h=%g g=%g: %.17g vs integration %.17g", u, thd, h, g,
                          r.R, ref.R);
                    CHECK(check_close(r.T, ref.T, 1e-9, 0),
                          "T u=%g theta=%g h=%g g=%g: %.17g vs integration %.17g", u, thd, h, g,
                          r.T, ref.T);
                    CHECK(check_close(r.x_apogee, ref.xa, 1e-9, 1e-12 * len),
                          "x_apogee u=%g theta=%g h=%g g=%g: %.17g vs integration %.17g", u, thd,
                          h, g, r.x_apogee, ref.xa);
                    CHECK(check_close(r.y_apogee, ref.ya, 1e-9, 1e-12 * len),
                          "y_apogee u=%g theta=%g h=%g g=%g: %.17g vs integration %.17g", u, thd,
                          h, g, r.y_apogee, ref.ya);
                    CHECK(r.R <= r.R_max * (1 + 1e-12),
                          "u=%g theta=%g h=%g: R %.17g beyond R_max %.17g", u, thd, h, r.R,
                          r.R_max);
                }
            }
}

/* ------------------------------------------------------------------------ */
/* Task 5: the bounding parabola                                            */
/* ------------------------------------------------------------------------ */

struct gap {
    double u, th, h, g;
};

/* Trajectory height minus the envelope at x. */
static double gap_fn(double x, const void *ctx)
{
    const struct gap *c = ctx;
    return height_at(c->u, c->th, c->h, c->g, x) - envelope_y(c->u, c->h, c->g, x);
}

/* Size of the terms behind gap_fn(x), for its rounding. */
static double gap_terms(const struct gap *c, double x)
{
    return height_terms(c->u, c->th, c->h, c->g, x) + fabs(c->h) + c->u * c->u / (2 * c->g) +
           c->g * x * x / (2 * c->u * c->u);
}

static void test_envelope(void)
{
    static const double us[] = {1, 10, 150};
    static const double hs[] = {0, 2, 100};
    static const double gs[] = {9.81, 1.62};
    static const double thetas[] = {2, 5, 10, 20, 30, 40, 45, 50, 60, 70, 80, 85, 88};
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(hs); b++)
            for (size_t c = 0; c < N(gs); c++) {
                double u = us[a], h = hs[b], g = gs[c], L = u * u / g;
                /* Tangency: every trajectory stays under the envelope and
                 * touches it once (the touching point, for theta >= 2 deg,
                 * lies within 30 L). */
                for (size_t d = 0; d < N(thetas); d++) {
                    struct gap gp = {u, rad(thetas[d]), h, g};
                    double xt;
                    double top = golden(gap_fn, &gp, 0, 40 * L, 0, 1, &xt);
                    double rtol = 64 * EPS * gap_terms(&gp, xt);
                    CHECK(top <= rtol && fabs(top) <= 1e-9 * L,
                          "envelope u=%g h=%g g=%g theta=%g: max of path - envelope %.3g at x=%g "
                          "(rounding %.3g, length %g)",
                          u, h, g, thetas[d], top, xt, rtol, L);
                    int above = 0;
                    double worst = -INFINITY, xw = 0;
                    for (int i = 0; i <= 2000; i++) {
                        double x = 40 * L * i / 2000;
                        double v = gap_fn(x, &gp);
                        if (v > 64 * EPS * gap_terms(&gp, x)) {
                            above++;
                            if (v > worst) {
                                worst = v;
                                xw = x;
                            }
                        }
                    }
                    CHECK(above == 0,
                          "envelope u=%g h=%g g=%g theta=%g: path above it at %d samples, worst "
                          "%.3g at x=%g",
                          u, h, g, thetas[d], above, worst, xw);
                }
                /* The envelope is the best height over all angles, at every
                 * x, beyond the maximum range too. */
                for (int i = 0; i <= 20; i++) {
                    double x = 1.5 * L * i / 20 + 1e-3 * L;
                    double best = best_height(u, h, g, x, NULL);
                    double e = envelope_y(u, h, g, x);
                    CHECK(check_close(e, best, 1e-9, 1e-9 * (L + h)),
                          "envelope_y u=%g h=%g g=%g x=%.17g: %.17g vs best height %.17g", u, h,
                          g, x, e, best);
                }
                /* It meets the ground at the maximum range. */
                double thm;
                double Rm = my_max_range(u, h, g, &thm);
                double e0 = envelope_y(u, h, g, Rm);
                CHECK(fabs(e0) <= 1e-9 * L,
                      "envelope_y(R_max) u=%g h=%g g=%g: %.3g at the numerical R_max %.17g", u,
                      h, g, e0, Rm);
                /* Reachable (task 3) iff on or under the envelope, and
                 * envelope_solve agrees with target_solve and maxrange. */
                static const double Xf[] = {0.01, 0.3, 1, 2, 5};
                static const double Yf[] = {-3, -0.5, 0, 0.1, 0.3, 0.49, 0.6};
                for (size_t i = 0; i < N(Xf); i++)
                    for (size_t j = 0; j < N(Yf); j++) {
                        struct target_params p = {Xf[i] * L, h + Yf[j] * L, u, g, h};
                        struct target_result t;
                        struct envelope_result er;
                        target_solve(&p, &t);
                        envelope_solve(&p, &er);
                        double ey = envelope_y(u, h, g, p.X);
                        if (fabs(p.Y - ey) > 1e-9 * (L + h))
                            CHECK(t.reachable == (p.Y <= ey),
                                  "u=%g h=%g g=%g (X, Y) = (%g, %g): reachable %d but envelope "
                                  "there %.17g",
                                  u, h, g, p.X, p.Y, t.reachable, ey);
                        CHECK(er.reachable == t.reachable &&
                                  same_or_nan(er.u_min, t.u_min, 1e-12) &&
                                  same_or_nan(er.theta_low_deg, t.theta_low_deg, 1e-12) &&
                                  same_or_nan(er.theta_high_deg, t.theta_high_deg, 1e-12),
                              "envelope_solve u=%g h=%g (X, Y) = (%g, %g): reachable %d u_min "
                              "%.17g low %.17g high %.17g vs target_solve %d %.17g %.17g %.17g",
                              u, h, p.X, p.Y, er.reachable, er.u_min, er.theta_low_deg,
                              er.theta_high_deg, t.reachable, t.u_min, t.theta_low_deg,
                              t.theta_high_deg);
                        CHECK(check_close(er.theta_max_deg, deg(maxrange_theta(u, h, g)), 1e-12,
                                          0) &&
                                  check_close(er.R_max, Rm, 1e-9, 0),
                              "envelope_solve u=%g h=%g g=%g: theta_max %.17g R_max %.17g vs "
                              "%.17g and numerical %.17g",
                              u, h, g, er.theta_max_deg, er.R_max,
                              deg(maxrange_theta(u, h, g)), Rm);
                    }
            }
    /* The defaults: X=1000, Y=300, u=150, h=0 lie under the envelope. */
    struct target_params p = {1000, 300, 150, 9.81, 0};
    struct envelope_result er;
    envelope_solve(&p, &er);
    CHECK(er.reachable == 1 && 300 < envelope_y(150, 0, 9.81, 1000),
          "defaults: reachable %d, envelope at X %.17g", er.reachable,
          envelope_y(150, 0, 9.81, 1000));
}

/* ------------------------------------------------------------------------ */
/* Task 6: arc length                                                       */
/* ------------------------------------------------------------------------ */

struct speed_ctx {
    double vx, vy0, g;
};

static double speed_fn(double t, const void *ctx)
{
    const struct speed_ctx *c = ctx;
    double vy = c->vy0 - c->g * t;
    return sqrt(c->vx * c->vx + vy * vy);
}

/* Path length by quadrature of the speed over the flight, split at the
 * top (v_y = 0), where the speed has its sharpest bend. */
static double arc_numeric(const struct launch *l, double rel)
{
    double T = land_time(l);
    struct speed_ctx c = {l->u * cos(l->theta), l->u * sin(l->theta), l->g};
    double tol = rel * sqrt(l->u * l->u + 2 * l->g * l->h) * T;
    double ta = c.vy0 / l->g;
    if (ta > 0 && ta < T)
        return integrate(speed_fn, &c, 0, ta, tol / 2) + integrate(speed_fn, &c, ta, T, tol / 2);
    return integrate(speed_fn, &c, 0, T, tol);
}

static double arc_fn(double th, const void *ctx)
{
    const struct uhg *c = ctx;
    struct launch l = {c->u, th, c->h, c->g};
    return arc_numeric(&l, 1e-15);
}

static double model_arc_fn(double th, const void *ctx)
{
    const struct uhg *c = ctx;
    struct launch l = {c->u, th, c->h, c->g};
    return arclength_of(&l);
}

static double peak_eq(double th, const void *ctx)
{
    (void)ctx;
    return sin(th) * atanh(sin(th)) - 1;
}

static void test_arclength(void)
{
    static const double us[] = {10, 150};
    static const double hs[] = {0, 2, 50};
    static const double gs[] = {9.81, 1.62};
    static const double thetas[] = {1, 5, 15, 30, 45, 56.47, 60, 75, 85, 89, 89.9};
    /* The h = 0 peak: sin(theta) atanh(sin(theta)) = 1, by bisection. */
    double th0 = bisect(peak_eq, NULL, 0.1, 1.5);
    CHECK(fabs(deg(th0) - 56.47) < 0.005, "peak equation root %.17g deg, not 56.47", deg(th0));
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(hs); b++)
            for (size_t c = 0; c < N(gs); c++) {
                double u = us[a], h = hs[b], g = gs[c];
                if (c > 0 && a > 0)
                    continue;
                for (size_t d = 0; d < N(thetas); d++) {
                    struct launch l = {u, rad(thetas[d]), h, g};
                    double s = arclength_of(&l), sn = arc_numeric(&l, 1e-13);
                    CHECK(check_close(s, sn, 1e-9, 0),
                          "arclength_of u=%g theta=%g h=%g g=%g: %.17g vs quadrature %.17g", u,
                          thetas[d], h, g, s, sn);
                    if (h == 0) {
                        double si = sin(l.theta), co = cos(l.theta);
                        double s0 = u * u / g * (si + co * co * log((1 + si) / co));
                        CHECK(check_close(s, s0, 1e-9, 0),
                              "arclength_of u=%g theta=%g h=0 g=%g: %.17g vs h = 0 form %.17g", u,
                              thetas[d], g, s, s0);
                    }
                    struct arclength_result r;
                    arclength_solve(&l, &r);
                    CHECK(check_close(r.s, s, 1e-12, 0),
                          "arclength_solve u=%g theta=%g h=%g: s %.17g vs arclength_of %.17g", u,
                          thetas[d], h, r.s, s);
                }
                /* The longest path, at the default theta = 60. */
                struct launch l = {u, rad(60), h, g};
                struct arclength_result r;
                arclength_solve(&l, &r);
                struct uhg ctx = {u, h, g};
                double ts = rad(r.theta_s_max_deg);
                double sm = model_arc_fn(ts, &ctx);
                double sp = model_arc_fn(ts + rad(1e-4), &ctx);
                double sq = model_arc_fn(ts - rad(1e-4), &ctx);
                CHECK(sp <= sm * (1 + 4 * EPS) && sq <= sm * (1 + 4 * EPS),
                      "theta_s_max u=%g h=%g g=%g: s(%.10g deg) = %.17g, but s(+1e-4) = %.17g, "
                      "s(-1e-4) = %.17g",
                      u, h, g, r.theta_s_max_deg, sm, sp, sq);
                CHECK(check_close(r.s_max, sm, 1e-12, 0),
                      "s_max u=%g h=%g g=%g: %.17g vs arclength_of at theta_s_max %.17g", u, h, g,
                      r.s_max, sm);
                double smn = arc_numeric(&(struct launch){u, ts, h, g}, 1e-13);
                CHECK(check_close(r.s_max, smn, 1e-9, 0),
                      "s_max u=%g h=%g g=%g: %.17g vs quadrature %.17g", u, h, g, r.s_max, smn);
                /* The peak of the numerical s(theta). */
                double x;
                golden(arc_fn, &ctx, rad(30), rad(89), 1e-6, 1, &x);
                x = argmax_refine(arc_fn, &ctx, x, 3e-5);
                CHECK(fabs(r.theta_s_max_deg - deg(x)) <= 1e-6,
                      "theta_s_max u=%g h=%g g=%g: %.17g deg vs numerical peak %.17g deg", u, h,
                      g, r.theta_s_max_deg, deg(x));
                if (h == 0)
                    CHECK(fabs(r.theta_s_max_deg - deg(th0)) <= 1e-6,
                          "theta_s_max u=%g h=0 g=%g: %.17g deg vs root %.17g deg", u, g,
                          r.theta_s_max_deg, deg(th0));
                /* s of the maximum-range path. */
                double thR = maxrange_theta(u, h, g), thm;
                my_max_range(u, h, g, &thm);
                double sR = model_arc_fn(thR, &ctx);
                double sRn = arc_numeric(&(struct launch){u, thm, h, g}, 1e-13);
                CHECK(check_close(r.s_max_range, sR, 1e-12, 0) &&
                          check_close(r.s_max_range, sRn, 1e-9, 0),
                      "s_max_range u=%g h=%g g=%g: %.17g vs arclength_of at theta_max %.17g, "
                      "quadrature at the numerical maximum-range angle %.17g",
                      u, h, g, r.s_max_range, sR, sRn);
                CHECK(r.s_max >= r.s_max_range * (1 - 4 * EPS) && r.s_max >= r.s * (1 - 4 * EPS),
                      "s_max u=%g h=%g: %.17g below s %.17g or s_max_range %.17g", u, h,
                      r.s_max, r.s, r.s_max_range);
            }
}

/* ------------------------------------------------------------------------ */
/* Task 7: distance from the launch point against time                      */
/* ------------------------------------------------------------------------ */

struct rt {
    double u, th, g;
};

static double rt_x(const struct rt *c, double t) { return c->u * cos(c->th) * t; }
static double rt_y(const struct rt *c, double t)
{
    return c->u * sin(c->th) * t - 0.5 * c->g * t * t;
}

static double rt_r(const struct rt *c, double t) { return hypot(rt_x(c, t), rt_y(c, t)); }

/* d(r^2)/dt = 2 (x v_x + y v_y), from the motion itself. */
static double rt_dr2(const struct rt *c, double t)
{
    double vx = c->u * cos(c->th), vy = c->u * sin(c->th) - c->g * t;
    return 2 * (rt_x(c, t) * vx + rt_y(c, t) * vy);
}

/* d(r^2)/dt / t: removes the trivial zero at t = 0. */
static double rt_q(double t, const void *ctx) { return rt_dr2(ctx, t) / t; }

/* The zeros of d(r^2)/dt for t > 0, by golden-section search for the
 * lowest value of rt_q over (0, 4u/g] and bisection either side. Returns
 * the number found (0 or 2). */
static int rt_zeros(const struct rt *c, double *t1, double *t2, double *qmin)
{
    double hi = 4 * c->u / c->g, tm;
    *qmin = golden(rt_q, c, 1e-9 * hi, hi, 0, -1, &tm);
    if (!(*qmin < 0))
        return 0;
    *t1 = bisect(rt_q, c, 1e-9 * hi, tm);
    *t2 = bisect(rt_q, c, tm, hi);
    return 2;
}

static double rt_qmin(double th, const void *ctx)
{
    const struct rt *c0 = ctx;
    struct rt c = {c0->u, th, c0->g};
    double a, b, q;
    rt_zeros(&c, &a, &b, &q);
    return q;
}

static void check_extrema(double u, double thd, double g)
{
    double th = rad(thd);
    struct rt c = {u, th, g};
    struct rt_extremum e;
    double t1 = NAN, t2 = NAN, qmin;
    int mine = rt_zeros(&c, &t1, &t2, &qmin);
    memset(&e, 0, sizeof e);
    int got = rangetime_extrema(u, th, g, 7.5, &e);
    CHECK(got == (mine == 2), "rangetime_extrema u=%g theta=%.10g g=%g: returns %d (t_max %.6g, "
                              "t_min %.6g), but the least d(r^2)/dt / t over t > 0 is %.3g",
          u, thd, g, got, e.t_max, e.t_min, qmin);
    if (!got || mine != 2)
        return;
    double L = u * u / g;
    CHECK(check_close(e.theta_deg, thd, 1e-12, 0), "u=%g theta=%g: theta_deg %.17g", u, thd,
          e.theta_deg);
    CHECK(check_close(e.t_max, t1, 1e-9, 0) && check_close(e.t_min, t2, 1e-9, 0),
          "rangetime u=%g theta=%.10g g=%g: t_max %.17g t_min %.17g vs zeros of d(r^2)/dt "
          "%.17g %.17g",
          u, thd, g, e.t_max, e.t_min, t1, t2);
    /* d(r^2)/dt vanishes there, relative to the size of its terms (u^2 t). */
    CHECK(fabs(rt_dr2(&c, e.t_max)) <= 1e-9 * u * u * e.t_max &&
              fabs(rt_dr2(&c, e.t_min)) <= 1e-9 * u * u * e.t_min,
          "rangetime u=%g theta=%g: d(r^2)/dt at t_max %.3g, at t_min %.3g", u, thd,
          rt_dr2(&c, e.t_max), rt_dr2(&c, e.t_min));
    /* r^2 rises to t_max and falls after; falls to t_min and rises after. */
    double dl = 1e-3 * (e.t_min - e.t_max);
    CHECK(rt_dr2(&c, e.t_max - dl) > 0 && rt_dr2(&c, e.t_max + dl) < 0 &&
              rt_dr2(&c, e.t_min - dl) < 0 && rt_dr2(&c, e.t_min + dl) > 0,
          "rangetime u=%g theta=%g: wrong signs of d(r^2)/dt about t_max %.17g (%.3g, %.3g) "
          "and t_min %.17g (%.3g, %.3g)",
          u, thd, e.t_max, rt_dr2(&c, e.t_max - dl), rt_dr2(&c, e.t_max + dl), e.t_min,
          rt_dr2(&c, e.t_min - dl), rt_dr2(&c, e.t_min + dl));
    /* Values at those times, from x = u c t, y = u s t - g t^2/2. */
    CHECK(check_close(e.r_max, rt_r(&c, e.t_max), 1e-9, 1e-12 * L) &&
              check_close(e.x_max, rt_x(&c, e.t_max), 1e-9, 1e-12 * L) &&
              check_close(e.dy_max, rt_y(&c, e.t_max), 1e-9, 1e-12 * L) &&
              e.y_max == 7.5 + e.dy_max,
          "rangetime u=%g theta=%g max: r %.17g x %.17g y %.17g vs %.17g %.17g %.17g", u, thd,
          e.r_max, e.x_max, e.y_max, rt_r(&c, e.t_max), rt_x(&c, e.t_max), rt_y(&c, e.t_max));
    CHECK(check_close(e.r_min, rt_r(&c, e.t_min), 1e-9, 1e-12 * L) &&
              check_close(e.x_min, rt_x(&c, e.t_min), 1e-9, 1e-12 * L) &&
              check_close(e.dy_min, rt_y(&c, e.t_min), 1e-9, 1e-12 * L) &&
              e.y_min == 7.5 + e.dy_min,
          "rangetime u=%g theta=%g min: r %.17g x %.17g y %.17g vs %.17g %.17g %.17g", u, thd,
          e.r_min, e.x_min, e.y_min, rt_r(&c, e.t_min), rt_x(&c, e.t_min), rt_y(&c, e.t_min));
    CHECK(e.t_max < e.t_min && e.r_max > e.r_min,
          "rangetime u=%g theta=%g: t_max %g t_min %g r_max %g r_min %g out of order", u, thd,
          e.t_max, e.t_min, e.r_max, e.r_min);
}

static void test_rangetime(void)
{
    static const struct uhg ugs[] = {{10, 0, 10}, {20, 0, 9.81}, {3, 0, 1.62}};
    static const double below[] = {-89, -80, -71, -60, 0, 30, 45, 60, 70, 70.5, 70.52,
                                   70.528};
    static const double above[] = {70.53, 71, 78, 85, 89, 89.9};
    for (size_t a = 0; a < N(ugs); a++) {
        double u = ugs[a].u, g = ugs[a].g;
        /* rangetime_r is the distance from the launch point. */
        for (int i = 0; i <= 12; i++) {
            double th = rad(-80 + 14 * i);
            struct rt c = {u, th, g};
            for (int j = 0; j <= 10; j++) {
                double t = 3 * u / g * j / 10;
                double r = rangetime_r(u, th, g, t);
                CHECK(check_close(r, rt_r(&c, t), 1e-12, 1e-12 * u * t),
                      "rangetime_r u=%g theta=%g g=%g t=%g: %.17g vs %.17g", u, deg(th), g, t, r,
                      rt_r(&c, t));
            }
        }
        for (size_t i = 0; i < N(below); i++) {
            struct rt_extremum e;
            CHECK(rangetime_extrema(u, rad(below[i]), g, 0, &e) == 0,
                  "rangetime_extrema u=%g theta=%g g=%g: extrema reported below 70.53 deg", u,
                  below[i], g);
            check_extrema(u, below[i], g);
        }
        for (size_t i = 0; i < N(above); i++) {
            struct rt_extremum e;
            CHECK(rangetime_extrema(u, rad(above[i]), g, 0, &e) == 1,
                  "rangetime_extrema u=%g theta=%g g=%g: no extrema reported", u, above[i], g);
            check_extrema(u, above[i], g);
        }
        /* A fine sweep of angles, each against the reference. */
        for (double thd = -89.5; thd < 90; thd += 0.5)
            check_extrema(u, thd, g);
        /* The threshold angle, found by bisection on the sign of the
         * lowest d(r^2)/dt / t; the model agrees on either side of it. */
        struct rt c = {u, 0, g};
        double thc = bisect(rt_qmin, &c, rad(60), rad(80));
        CHECK(fabs(deg(thc) - 70.5288) < 1e-4, "threshold %.17g deg, not 70.5288", deg(thc));
        struct rt_extremum e;
        CHECK(rangetime_extrema(u, thc - 1e-7, g, 0, &e) == 0 &&
                  rangetime_extrema(u, thc + 1e-7, g, 0, &e) == 1,
              "rangetime_extrema u=%g g=%g: wrong about the threshold %.17g deg +- 1e-7 rad", u,
              g, deg(thc));
        check_extrema(u, deg(thc + 1e-7), g);
        check_extrema(u, deg(thc - 1e-7), g);
    }
}

/* ------------------------------------------------------------------------ */
/* Task 8: bouncing                                                         */
/* ------------------------------------------------------------------------ */

static void test_bounce(void)
{
    struct bcase {
        double u, th, h, e;
        int bounces;
    };
    static const struct bcase cases[] = {
        {5, 45, 10, 0.7, 6},   /* the defaults */
        {5, 45, 10, 0, 6},     {5, 45, 10, 0.95, 6}, {5, 45, 10, 0.95, 20},
        {5, 45, 0, 0.7, 6},    {20, 80, 0, 0.7, 6},  {5, 45, 0, 0, 3},
        {5, 45, 0, 0.95, 10},  {5, -30, 10, 0.7, 6}, {5, 0, 10, 0.7, 6},
        {20, 30, 2, 0.5, 1},
    };
    static const double dts[] = {0.01, 0.003, 0.0517, 0.1};
    for (size_t a = 0; a < N(cases); a++)
        for (size_t b = 0; b < N(dts); b++) {
            const struct bcase *k = &cases[a];
            double g = 9.81, dt = dts[b];
            struct bounce_params p = {{k->u, rad(k->th), k->h, g}, k->e, k->bounces, dt};
            struct bounce_result r;
            struct ap_err err;
            memset(&r, 0, sizeof r);
            int rc = bounce_run(&p, &r, &err);
            CHECK(rc == 0, "bounce_run u=%g theta=%g h=%g e=%g dt=%g: rc %d", k->u, k->th, k->h,
                  k->e, dt, rc);
            if (rc)
                continue;
            /* The contact sequence: t1, then 2 e^n v1 / g between contacts. */
            double s = sin(p.launch.theta), c = cos(p.launch.theta), vy0 = k->u * s;
            double v1 = sqrt(k->u * k->u * s * s + 2 * g * k->h);
            double t1 = (vy0 + v1) / g;
            CHECK(check_close(t1, land_time(&p.launch), 1e-12, 0),
                  "bounce reference: t1 %.17g vs bisection %.17g", t1, land_time(&p.launch));
            size_t want = k->e == 0 ? 1 : (size_t)k->bounces + 1;
            CHECK(r.ncontacts == want, "bounce u=%g theta=%g h=%g e=%g bounces=%d dt=%g: %zu "
                                       "contacts, expected %zu",
                  k->u, k->th, k->h, k->e, k->bounces, dt, r.ncontacts, want);
            double *tc = malloc((want + 1) * sizeof *tc);
            tc[0] = t1;
            for (size_t i = 1; i <= want; i++)
                tc[i] = tc[i - 1] + 2 * pow(k->e, (double)i) * v1 / g;
            size_t n = r.ncontacts < want ? r.ncontacts : want;
            for (size_t i = 0; i < n; i++) {
                CHECK(fabs(r.contacts[i] - tc[i]) <= 1e-9,
                      "bounce u=%g theta=%g h=%g e=%g dt=%g: contact %zu at %.17g vs %.17g", k->u,
                      k->th, k->h, k->e, dt, i + 1, r.contacts[i], tc[i]);
                double vx = k->u * c;
                CHECK(check_close(r.contact_x[i], vx * r.contacts[i], 1e-12, 1e-12) &&
                          fabs(r.contact_x[i] - vx * tc[i]) <= 1e-9 * fmax(1, vx),
                      "bounce u=%g theta=%g h=%g e=%g dt=%g: contact %zu x %.17g vs u c t = %.17g "
                      "(model t), %.17g (exact t)",
                      k->u, k->th, k->h, k->e, dt, i + 1, r.contact_x[i], vx * r.contacts[i],
                      vx * tc[i]);
            }
            if (r.ncontacts > 0)
                CHECK(r.x_end == r.contact_x[r.ncontacts - 1] &&
                          r.t_end == r.contacts[r.ncontacts - 1],
                      "bounce u=%g theta=%g e=%g dt=%g: end (%.17g, %.17g) vs last contact "
                      "(%.17g, %.17g)",
                      k->u, k->th, k->e, dt, r.x_end, r.t_end,
                      r.contact_x[r.ncontacts - 1], r.contacts[r.ncontacts - 1]);
            /* The path: from the launch, in time order, never below ground,
             * every point on the exact piecewise path, ending at the last
             * contact. */
            const struct trajectory *tr = &r.path;
            CHECK(tr->n > 1 && tr->t[0] == 0 && tr->x[0] == 0 && tr->y[0] == k->h,
                  "bounce u=%g theta=%g h=%g dt=%g: path does not start at (0, h)", k->u, k->th,
                  k->h, dt);
            size_t below = 0, back = 0, off = 0;
            double lowest = 0, len = k->h + k->u * k->u / g;
            for (size_t i = 0; i < tr->n; i++) {
                if (tr->y[i] < -1e-12)
                    below++;
                lowest = fmin(lowest, tr->y[i]);
                if (i > 0 && tr->t[i] < tr->t[i - 1])
                    back++;
                double t = tr->t[i], y;
                size_t j = 0;
                while (j < want && t > tc[j])
                    j++;
                if (j == 0) {
                    y = k->h + vy0 * t - 0.5 * g * t * t;
                } else {
                    double tau = t - tc[j - 1], vr = pow(k->e, (double)j) * v1;
                    y = vr * tau - 0.5 * g * tau * tau;
                }
                if (fabs(tr->y[i] - y) > 1e-9 * len || fabs(tr->x[i] - k->u * c * t) > 1e-9 * len)
                    off++;
            }
            CHECK(below == 0, "bounce u=%g theta=%g h=%g e=%g dt=%g: %zu points below -1e-12, "
                              "lowest %.3g",
                  k->u, k->th, k->h, k->e, dt, below, lowest);
            CHECK(back == 0, "bounce u=%g theta=%g e=%g dt=%g: time goes back %zu times", k->u,
                  k->th, k->e, dt, back);
            CHECK(off == 0, "bounce u=%g theta=%g h=%g e=%g dt=%g: %zu of %zu points off the "
                            "exact path",
                  k->u, k->th, k->h, k->e, dt, off, tr->n);
            if (tr->n > 0)
                CHECK(fabs(tr->t[tr->n - 1] - r.t_end) <= 1e-12 && fabs(tr->y[tr->n - 1]) <= 1e-12,
                      "bounce u=%g theta=%g e=%g dt=%g: path ends at t=%.17g y=%.3g, t_end %.17g",
                      k->u, k->th, k->e, dt, tr->t[tr->n - 1], tr->y[tr->n - 1], r.t_end);
            free(tc);
            bounce_free(&r);
        }
}

/* ------------------------------------------------------------------------ */
/* Task 9: quadratic drag                                                   */
/* ------------------------------------------------------------------------ */

static struct drag_params drag_defaults(void)
{
    struct drag_params p = {{20, rad(30), 2, 9.81}, 1, 1, 0.007854, 0.1, 0.01, INTEGRATE_VERLET, 1e-9, 0, 0};
    return p;
}

/* The reference flight with drag: RK4 with steps of 1e-4 s (or shorter). */
static struct ref_flight drag_reference(const struct drag_params *p)
{
    const struct launch *l = &p->launch;
    struct ref_field f = {l->g, p->cd * p->rho * p->A / (2 * p->m)};
    struct ref_state s = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    return ref_fly(&f, s, 1e-4);
}

/* Every state of a trajectory is finite and none is below ground; it ends
 * on y = 0. Returns 1 when all is well. */
static int path_ok(const struct trajectory *t)
{
    if (t->n == 0)
        return 0;
    for (size_t i = 0; i < t->n; i++)
        if (!isfinite(t->t[i]) || !isfinite(t->x[i]) || !isfinite(t->y[i]) ||
            !isfinite(t->vx[i]) || !isfinite(t->vy[i]) || t->y[i] < 0)
            return 0;
    return t->y[t->n - 1] == 0;
}

static void test_drag(void)
{
    const char *names[] = {"Verlet", "RK4"};
    /* Convergence at the method's order, at the defaults and at one more
     * launch: err(dt) / err(dt/2) about 4 for Verlet, 16 for RK4. */
    struct drag_params conv[2];
    conv[0] = drag_defaults();
    conv[1] = drag_defaults();
    conv[1].launch.u = 35;
    conv[1].launch.theta = rad(60);
    conv[1].launch.h = 0;
    static const double cdts[] = {0.04, 0.02, 0.01, 0.005};
    for (size_t c = 0; c < N(conv); c++) {
        struct ref_flight ref = drag_reference(&conv[c]);
        for (int m = 0; m < 2; m++) {
            double errs[N(cdts)];
            for (size_t i = 0; i < N(cdts); i++) {
                struct drag_params p = conv[c];
                p.method = m ? INTEGRATE_RK4 : INTEGRATE_VERLET;
                p.dt = cdts[i];
                struct drag_result r;
                struct ap_err err;
                memset(&r, 0, sizeof r);
                int rc = drag_run(&p, &r, &err);
                CHECK(rc == 0, "drag_run %s dt=%g: rc %d", names[m], p.dt, rc);
                errs[i] = rc ? NAN : fabs(r.R_drag - ref.R);
                if (rc == 0)
                    drag_free(&r);
            }
            for (size_t i = 0; i + 1 < N(cdts); i++) {
                double ratio = errs[i] / errs[i + 1];
                double lo = m ? 10 : 3, hi = m ? 22 : 5;
                CHECK(ratio >= lo && ratio <= hi,
                      "drag %s u=%g theta=%g h=%g: err(%g)/err(%g) = %.3g/%.3g = %.4g, not in "
                      "[%g, %g]",
                      names[m], conv[c].launch.u, deg(conv[c].launch.theta), conv[c].launch.h,
                      cdts[i], cdts[i + 1], errs[i], errs[i + 1], ratio, lo, hi);
            }
        }
    }
    /* Accuracy at the default dt over a grid of launches. */
    struct dcase {
        double u, th, h, cd;
    };
    static const struct dcase cases[] = {
        {20, 30, 2, 1}, {20, 60, 2, 1},  {20, 85, 2, 1},    {50, 30, 2, 1},
        {50, 45, 0, 0.47}, {20, 30, 0, 1}, {20, -10, 2, 1}, {5, 20, 10, 0.3},
    };
    for (size_t a = 0; a < N(cases); a++)
        for (int m = 0; m < 2; m++) {
            struct drag_params p = drag_defaults();
            p.launch.u = cases[a].u;
            p.launch.theta = rad(cases[a].th);
            p.launch.h = cases[a].h;
            p.cd = cases[a].cd;
            p.method = m ? INTEGRATE_RK4 : INTEGRATE_VERLET;
            const struct launch *l = &p.launch;
            double k = p.cd * p.rho * p.A / (2 * p.m);
            CHECK(check_close(drag_k(&p), k, 1e-15, 0), "drag_k cd=%g: %.17g vs %.17g", p.cd,
                  drag_k(&p), k);
            struct drag_result r;
            struct ap_err err;
            memset(&r, 0, sizeof r);
            int rc = drag_run(&p, &r, &err);
            CHECK(rc == 0, "drag_run %s u=%g theta=%g: rc %d", names[m], l->u, cases[a].th, rc);
            if (rc)
                continue;
            struct ref_flight ref = drag_reference(&p);
            double L = l->u * l->u / l->g + l->h;
            CHECK(check_close(r.k, k, 1e-15, 0), "drag k %.17g vs %.17g", r.k, k);
            CHECK(check_close(r.R_drag, ref.R, 1e-4, 0) && check_close(r.T_drag, ref.T, 1e-4, 0),
                  "drag %s u=%g theta=%g h=%g cd=%g dt=0.01: R %.17g T %.17g vs reference %.17g "
                  "%.17g",
                  names[m], l->u, cases[a].th, l->h, p.cd, r.R_drag, r.T_drag, ref.R, ref.T);
            CHECK(check_close(r.x_apogee_drag, ref.xa, 1e-4, 1e-4 * L) &&
                      check_close(r.y_apogee_drag, ref.ya, 1e-4, 1e-4 * L),
                  "drag %s u=%g theta=%g h=%g: apogee (%.17g, %.17g) vs reference (%.17g, %.17g)",
                  names[m], l->u, cases[a].th, l->h, r.x_apogee_drag, r.y_apogee_drag, ref.xa,
                  ref.ya);
            /* Without drag: the closed forms and a bisection landing. */
            double s = sin(l->theta), c = cos(l->theta);
            double Tf = (l->u * s + sqrt(l->u * l->u * s * s + 2 * l->g * l->h)) / l->g;
            CHECK(check_close(r.T_free, Tf, 1e-9, 0) &&
                      check_close(r.R_free, l->u * c * Tf, 1e-9, 0) &&
                      check_close(r.T_free, land_time(l), 1e-9, 0),
                  "drag %s u=%g theta=%g h=%g: free T %.17g R %.17g vs %.17g %.17g", names[m],
                  l->u, cases[a].th, l->h, r.T_free, r.R_free, Tf, l->u * c * Tf);
            /* Drag lowers the top, brings it nearer and shortens the range (it
             * may lengthen the flight: it slows the fall too). */
            double vy = l->u * s, ta = vy > 0 ? vy / l->g : 0;
            double ya_free = l->h + vy * ta - 0.5 * l->g * ta * ta;
            CHECK(r.y_apogee_drag <= ya_free && r.y_apogee_drag >= l->h &&
                      (vy <= 0 || r.y_apogee_drag < ya_free) && r.R_drag < r.R_free &&
                      r.x_apogee_drag <= (vy > 0 ? l->u * c * ta : 0),
                  "drag %s u=%g theta=%g h=%g: apogee (%.17g, %.17g) (free (%.17g, %.17g)), R "
                  "%.17g (free %.17g)",
                  names[m], l->u, cases[a].th, l->h, r.x_apogee_drag, r.y_apogee_drag,
                  l->u * c * ta, ya_free, r.R_drag, r.R_free);
            CHECK(path_ok(&r.drag) && path_ok(&r.free),
                  "drag %s u=%g theta=%g: a path has a non-finite or below-ground state or does "
                  "not end on y = 0",
                  names[m], l->u, cases[a].th);
            if (r.drag.n > 0)
                CHECK(r.drag.x[0] == 0 && r.drag.y[0] == l->h &&
                          r.drag.t[r.drag.n - 1] == r.T_drag &&
                          r.drag.x[r.drag.n - 1] == r.R_drag,
                      "drag %s u=%g theta=%g: the drag path runs (%g, %g) to t=%.17g x=%.17g, "
                      "not launch to landing (T %.17g R %.17g)",
                      names[m], l->u, cases[a].th, r.drag.x[0], r.drag.y[0],
                      r.drag.t[r.drag.n - 1], r.drag.x[r.drag.n - 1], r.T_drag, r.R_drag);
            drag_free(&r);
        }
    /* Drag so strong the ball barely moves (k = 3927 /m): finite answers, no
     * NaN. Then, separately, sanity: the ball goes about 1.6 mm forward and
     * sinks at its terminal speed sqrt(g / k) = 5 cm/s for about 40 s (the
     * reference, which shortens its steps to 0.02 / (k |v|)); within 50%. */
    for (int m = 0; m < 2; m++) {
        struct drag_params p = drag_defaults();
        p.cd = 1000;
        p.m = 0.001;
        p.method = m ? INTEGRATE_RK4 : INTEGRATE_VERLET;
        struct drag_result r;
        struct ap_err err;
        memset(&r, 0, sizeof r);
        err.msg[0] = 0;
        int rc = drag_run(&p, &r, &err);
        CHECK(rc == 0, "strong drag %s: rc %d (%s)", names[m], rc, rc ? err.msg : "");
        if (rc)
            continue;
        struct ref_flight ref = drag_reference(&p);
        CHECK(isfinite(r.k) && isfinite(r.R_drag) && isfinite(r.T_drag) &&
                  isfinite(r.x_apogee_drag) && isfinite(r.y_apogee_drag) &&
                  isfinite(r.R_free) && isfinite(r.T_free),
              "strong drag %s: R %g T %g apogee (%g, %g) R_free %g T_free %g", names[m],
              r.R_drag, r.T_drag, r.x_apogee_drag, r.y_apogee_drag, r.R_free, r.T_free);
        CHECK(check_close(r.R_drag, ref.R, 0.5, 0) && check_close(r.T_drag, ref.T, 0.5, 0) &&
                  r.y_apogee_drag >= p.launch.h && r.y_apogee_drag < p.launch.h + 0.05,
              "strong drag %s: R %.6g m (reference %.6g), T %.6g s (reference %.6g), apogee y "
              "%.6g (reference %.6g)",
              names[m], r.R_drag, ref.R, r.T_drag, ref.T, r.y_apogee_drag, ref.ya);
        CHECK(path_ok(&r.drag), "strong drag %s: the drag path has a non-finite or "
                                "below-ground state, or does not end on y = 0",
              names[m]);
        drag_free(&r);
    }
}

int main(void)
{
    test_integrator();
    test_target();
    test_maxrange();
    test_envelope();
    test_arclength();
    test_rangetime();
    test_bounce();
    test_drag();
    return check_report("test_tasks");
}
