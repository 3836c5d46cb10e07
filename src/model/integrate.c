/* Fixed-step Verlet and RK4 with events located inside the step.
 *
 * Positions, velocities and time are accumulated with compensated (Kahan)
 * summation, so ten million steps lose no more precision than ten: under
 * constant gravity a landing time is exact to rounding whatever dt is.
 *
 * Steps are dt long, except where an optional rate limit (strong drag)
 * shortens them to keep the explicit step stable.
 *
 * Velocity Verlet with a velocity-dependent force uses the usual predictor:
 *   x1 = x0 + v0 dt + a0 dt^2 / 2
 *   a1 = a(x1, v0 + a0 dt)
 *   v1 = v0 + (a0 + a1) dt / 2
 * which is exact for constant acceleration and second order with drag. Its
 * in-step interpolant is the same quadratic in position and linear in
 * velocity. RK4's is the cubic Hermite through both ends' positions and
 * velocities (and velocities and accelerations for v), fourth order.
 */
#include "model/integrate.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"
#include "model/dopri.h"

void integrate_gravity(const struct integrate_state *s, const void *ctx, double *ax, double *ay)
{
    (void)s;
    *ax = 0;
    *ay = -*(const double *)ctx;
}

void integrate_trajectory_push(struct trajectory *p, struct integrate_state s)
{
    if (!p)
        return; /* a flight flown for its numbers only */
    if (p->n == p->cap) {
        p->cap = p->cap ? 2 * p->cap : 256;
        p->t = mem_realloc(p->t, p->cap * sizeof *p->t);
        p->x = mem_realloc(p->x, p->cap * sizeof *p->x);
        p->y = mem_realloc(p->y, p->cap * sizeof *p->y);
        p->vx = mem_realloc(p->vx, p->cap * sizeof *p->vx);
        p->vy = mem_realloc(p->vy, p->cap * sizeof *p->vy);
        if (p->w)
            p->w = mem_realloc(p->w, p->cap * sizeof *p->w);
    }
    p->t[p->n] = s.t;
    p->x[p->n] = s.x;
    p->y[p->n] = s.y;
    p->vx[p->n] = s.vx;
    p->vy[p->n] = s.vy;
    p->n++;
}

void integrate_trajectory_free(struct trajectory *p)
{
    free(p->t);
    free(p->x);
    free(p->y);
    free(p->vx);
    free(p->vy);
    free(p->w);
    p->t = p->x = p->y = p->vx = p->vy = p->w = NULL;
    p->n = p->cap = 0;
}

/* A compensated accumulator. */
struct ksum {
    double v, c;
};

static void kadd(struct ksum *s, double d)
{
    double y = d - s->c, t = s->v + y;
    s->c = (t - s->v) - y;
    s->v = t;
}

/* One step's two ends and what the interpolants need. */
struct step {
    struct integrate_state a, b;
    double ax0, ay0, ax1, ay1; /* accelerations at both ends */
};

static void accel(const struct integrate_opts *o, const struct integrate_state *s, double *ax,
                  double *ay)
{
    o->accel(s, o->accel_ctx, ax, ay);
}

/* The state at a + tau on the cubic Hermite through both ends' positions
 * and velocities (and velocities and accelerations for v). */
static struct integrate_state hermite(const struct step *st, double tau)
{
    const struct integrate_state *a = &st->a, *b = &st->b;
    double h = b->t - a->t;
    struct integrate_state s;
    s.t = a->t + tau;
    double u = h > 0 ? tau / h : 0, u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
           h11 = u3 - u2;
    s.x = h00 * a->x + h10 * h * a->vx + h01 * b->x + h11 * h * b->vx;
    s.y = h00 * a->y + h10 * h * a->vy + h01 * b->y + h11 * h * b->vy;
    s.vx = h00 * a->vx + h10 * h * st->ax0 + h01 * b->vx + h11 * h * st->ax1;
    s.vy = h00 * a->vy + h10 * h * st->ay0 + h01 * b->vy + h11 * h * st->ay1;
    return s;
}

/* State inside the step at a + tau. */
static struct integrate_state interpolate(const struct integrate_opts *o, const struct step *st,
                                      double tau)
{
    const struct integrate_state *a = &st->a, *b = &st->b;
    double h = b->t - a->t;
    struct integrate_state s;
    s.t = a->t + tau;
    if (o->method == INTEGRATE_VERLET) {
        s.x = a->x + a->vx * tau + 0.5 * st->ax0 * tau * tau;
        s.y = a->y + a->vy * tau + 0.5 * st->ay0 * tau * tau;
        double f = h > 0 ? tau / h : 0;
        s.vx = a->vx + (b->vx - a->vx) * f;
        s.vy = a->vy + (b->vy - a->vy) * f;
        return s;
    }
    return hermite(st, tau);
}

/* Drag work: the power drag takes from the motion at s, per kg. */
static double drag_power(const struct integrate_opts *o, const struct integrate_state *s)
{
    double dx, dy;
    o->drag(s, o->accel_ctx, &dx, &dy);
    return -(dx * s->vx + dy * s->vy);
}

/* Gauss-Legendre's three nodes on [0, 1] and their weights. */
static const double gl_node[3] = {0.11270166537925831, 0.5, 0.88729833462074169};
static const double gl_weight[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};

/* Start path->w at 0 when drag work is kept. */
static void work_begin(const struct integrate_opts *o, struct trajectory *path)
{
    if (!o->drag || !path)
        return;
    free(path->w);
    path->w = mem_malloc((path->cap ? path->cap : 1) * sizeof *path->w);
    if (path->n)
        path->w[path->n - 1] = 0;
}

/* Record w at the last point of path. */
static void work_put(const struct integrate_opts *o, struct trajectory *path, double w)
{
    if (o->drag && path && path->n && path->w)
        path->w[path->n - 1] = w;
}

/* The smallest root in (0, h] of A t^2 + B t + C (C >= 0), or -1. */
static double quadratic_first_root(double A, double B, double C, double h)
{
    double best = -1;
    if (A == 0) {
        if (B != 0) {
            double t = -C / B;
            if (t > 0 && t <= h)
                best = t;
        }
        return best;
    }
    double disc = B * B - 4 * A * C;
    if (disc < 0)
        return -1;
    double q = -0.5 * (B + copysign(sqrt(disc), B));
    double r1 = q / A, r2 = q != 0 ? C / q : r1;
    if (r1 > 0 && r1 <= h * (1 + 1e-12))
        best = r1;
    if (r2 > 0 && r2 <= h * (1 + 1e-12) && (best < 0 || r2 < best))
        best = r2;
    return best < 0 ? -1 : fmin(best, h);
}

/* Where in the step does component f (0: y, 1: v_y) fall through zero? */
static double locate(const struct integrate_opts *o, const struct step *st, int f)
{
    double h = st->b.t - st->a.t;
    if (o->method == INTEGRATE_VERLET) {
        if (f == 0) {
            double t = quadratic_first_root(0.5 * st->ay0, st->a.vy, st->a.y, h);
            return t < 0 ? h : t;
        }
        double d = st->a.vy - st->b.vy;
        return d > 0 ? h * st->a.vy / d : h;
    }
    /* RK4: bisection on the Hermite interpolant, to the last bit. */
    double lo = 0, hi = h;
    for (int i = 0; i < 200 && hi - lo > 0; i++) {
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        struct integrate_state s = interpolate(o, st, mid);
        double v = f == 0 ? s.y : s.vy;
        if (v > 0)
            lo = mid;
        else
            hi = mid;
    }
    return hi;
}

static void rk4(const struct integrate_opts *o, const struct integrate_state *s, double h,
                double *dx, double *dy, double *dvx, double *dvy)
{
    double k1x = s->vx, k1y = s->vy, k1vx, k1vy;
    accel(o, s, &k1vx, &k1vy);
    struct integrate_state s2 = {s->t + h / 2, s->x + h / 2 * k1x, s->y + h / 2 * k1y,
                             s->vx + h / 2 * k1vx, s->vy + h / 2 * k1vy};
    double k2x = s2.vx, k2y = s2.vy, k2vx, k2vy;
    accel(o, &s2, &k2vx, &k2vy);
    struct integrate_state s3 = {s->t + h / 2, s->x + h / 2 * k2x, s->y + h / 2 * k2y,
                             s->vx + h / 2 * k2vx, s->vy + h / 2 * k2vy};
    double k3x = s3.vx, k3y = s3.vy, k3vx, k3vy;
    accel(o, &s3, &k3vx, &k3vy);
    struct integrate_state s4 = {s->t + h, s->x + h * k3x, s->y + h * k3y, s->vx + h * k3vx,
                             s->vy + h * k3vy};
    double k4x = s4.vx, k4y = s4.vy, k4vx, k4vy;
    accel(o, &s4, &k4vx, &k4vy);
    *dx = h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    *dy = h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
    *dvx = h / 6 * (k1vx + 2 * k2vx + 2 * k3vx + k4vx);
    *dvy = h / 6 * (k1vy + 2 * k2vy + 2 * k3vy + k4vy);
}

/* ---- Dormand-Prince 5(4) with step control ---- */

static void accel_of_dopri(double t, const double *x, const double *v, double *a, const void *ctx)
{
    const struct integrate_opts *o = ctx;
    struct integrate_state s = {t, x[0], x[1], v[0], v[1]};
    accel(o, &s, &a[0], &a[1]);
}

static struct integrate_state state_of(double t, const double *y)
{
    return (struct integrate_state){t, y[0], y[1], y[2], y[3]};
}

/* Where in (0, h] component c of the state (1: y, 3: v_y), positive at
 * (t0, y0) and not at the step's end, crosses zero: Illinois false position
 * on the method's own sub-step, at most 100 sub-steps. *at is the state
 * there. */
static double locate_substep(const struct dopri *d, double t0, const double *y0,
                             const double *y1, double h, int c, double *at)
{
    double a = 0, b = h, fa = fmax(y0[c], DBL_MIN), fb = y1[c];
    memcpy(at, y1, 4 * sizeof *at);
    int side = 0;
    for (int i = 0; i < 100 && b - a > 4 * DBL_EPSILON * (fabs(t0) + h); i++) {
        double s = fa != fb ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
        if (!(s > a && s < b))
            s = 0.5 * (a + b);
        double y[4];
        dopri_substep(d, t0, y0, s, y);
        if (y[c] == 0) {
            memcpy(at, y, sizeof y);
            return s;
        }
        if (y[c] > 0) {
            a = s;
            fa = y[c];
            if (side == -1)
                fb /= 2;
            side = -1;
        } else {
            b = s;
            fb = y[c];
            memcpy(at, y, sizeof y);
            if (side == 1)
                fa /= 2;
            side = 1;
        }
    }
    return b;
}

static int fly_rk45(const struct integrate_opts *o, struct integrate_state start,
                    struct trajectory *path, struct integrate_flight *out, struct ap_err *err)
{
    struct dopri d = {.accel = accel_of_dopri, .ctx = o, .dim = 2, .rtol = o->rtol,
                      .h_max = o->dt};
    double y0[4] = {start.x, start.y, start.vx, start.vy};
    dopri_begin(&d, start.t, y0);
    out->shortened = 0;
    int apogee_found = start.vy <= 0;
    out->apogee = start;
    integrate_trajectory_push(path, start);
    work_begin(o, path);
    struct ksum work = {0, 0};
    for (;;) {
        if (d.steps >= o->max_steps)
            return err_fail(err, "dt = %g s would take more than %zu steps", o->dt,
                           o->max_steps);
        double ta = d.t, ya[4];
        memcpy(ya, d.y, sizeof ya);
        double h = dopri_advance(&d, INFINITY);
        if (h == 0)
            return err_fail(err, "rtol = %g asks for steps below the rounding of t = %g s",
                           o->rtol, d.t);
        if (h < 0.5 * o->dt)
            out->shortened++; /* the control, not dt, sets the step */
        struct integrate_state b = state_of(d.t, d.y);
        double at[4];
        if (!apogee_found && b.vy <= 0) {
            double tau = locate_substep(&d, ta, ya, d.y, h, 3, at);
            out->apogee = state_of(ta + tau, at);
            out->apogee.vy = 0;
            apogee_found = 1;
        }
        int lands = b.y <= 0 && (ya[1] > 0 || b.vy < 0);
        double tau = lands ? locate_substep(&d, ta, ya, d.y, h, 1, at) : h;
        if (o->drag && path) {
            /* The nodes' states on the method's own sub-steps: fifth order,
             * as the flight (the cubic Hermite through the ends costs
             * nothing but is fourth order: 7e-8 of strong drag's work, and
             * Simpson's rule 1e-7, against 1e-10 so). */
            for (int j = 0; j < 3; j++) {
                double y[4];
                dopri_substep(&d, ta, ya, gl_node[j] * tau, y);
                struct integrate_state s = state_of(ta + gl_node[j] * tau, y);
                kadd(&work, tau * gl_weight[j] * drag_power(o, &s));
            }
        }
        if (lands) {
            struct integrate_state land = state_of(ta + tau, at);
            land.y = 0;
            out->landing = land;
            out->steps = d.steps;
            integrate_trajectory_push(path, land);
            work_put(o, path, work.v);
            return 0;
        }
        integrate_trajectory_push(path, b);
        work_put(o, path, work.v);
    }
}

/* ---- fixed steps ---- */

int integrate_fly(const struct integrate_opts *o, struct integrate_state start, struct trajectory *path,
              struct integrate_flight *out, struct ap_err *err)
{
    if (o->method == INTEGRATE_RK45)
        return fly_rk45(o, start, path, out, err);
    struct ksum x = {start.x, 0}, y = {start.y, 0}, vx = {start.vx, 0}, vy = {start.vy, 0};
    struct ksum t = {start.t, 0};
    out->shortened = 0;
    int apogee_found = start.vy <= 0;
    out->apogee = start;
    integrate_trajectory_push(path, start);
    work_begin(o, path);
    struct ksum work = {0, 0};
    struct step st;
    st.a = start;
    accel(o, &st.a, &st.ax0, &st.ay0);
    for (size_t k = 1;; k++) {
        if (k > o->max_steps)
            return err_fail(err, "dt = %g s would take more than %zu steps", o->dt,
                           o->max_steps);
        double h = o->dt;
        if (o->rate) {
            double lim = (o->rate_step > 0 ? o->rate_step : INTEGRATE_MAX_RATE_STEP) /
                         o->rate(&st.a, o->accel_ctx);
            if (lim < h) {
                h = lim;
                out->shortened++;
            }
        }
        double dx, dy, dvx, dvy;
        if (o->method == INTEGRATE_VERLET) {
            dx = st.a.vx * h + 0.5 * st.ax0 * h * h;
            dy = st.a.vy * h + 0.5 * st.ay0 * h * h;
            struct integrate_state pred = {st.a.t + h, st.a.x + dx, st.a.y + dy,
                                       st.a.vx + st.ax0 * h, st.a.vy + st.ay0 * h};
            double ax1, ay1;
            accel(o, &pred, &ax1, &ay1);
            dvx = 0.5 * (st.ax0 + ax1) * h;
            dvy = 0.5 * (st.ay0 + ay1) * h;
        } else {
            rk4(o, &st.a, h, &dx, &dy, &dvx, &dvy);
        }
        kadd(&x, dx);
        kadd(&y, dy);
        kadd(&vx, dvx);
        kadd(&vy, dvy);
        kadd(&t, h);
        st.b = (struct integrate_state){t.v, x.v, y.v, vx.v, vy.v};
        accel(o, &st.b, &st.ax1, &st.ay1);

        if (!apogee_found && st.b.vy <= 0) {
            out->apogee = interpolate(o, &st, locate(o, &st, 1));
            apogee_found = 1;
        }
        int lands = st.b.y <= 0 && (st.a.y > 0 || st.b.vy < 0);
        double tau = lands ? locate(o, &st, 0) : h;
        if (o->drag && path)
            for (int j = 0; j < 3; j++) {
                struct integrate_state s = interpolate(o, &st, gl_node[j] * tau);
                kadd(&work, tau * gl_weight[j] * drag_power(o, &s));
            }
        if (lands) {
            struct integrate_state land = interpolate(o, &st, tau);
            land.y = 0;
            out->landing = land;
            out->steps = k;
            integrate_trajectory_push(path, land);
            work_put(o, path, work.v);
            return 0;
        }
        integrate_trajectory_push(path, st.b);
        work_put(o, path, work.v);
        st.a = st.b;
        st.ax0 = st.ax1;
        st.ay0 = st.ay1;
    }
}

double integrate_refine(enum integrate_method m, double *dt, double *rtol)
{
    /* rk45 finer in both: a step capped by dt is often more accurate than
     * rtol asks, and crossing a kink of the air (the 1976 layers) is an
     * error the controller does not see. */
    *dt /= 2;
    if (m == INTEGRATE_RK45) {
        *rtol = fmax(*rtol * 1e-3, 1e-15);
        return 1;
    }
    return m == INTEGRATE_VERLET ? 4.0 / 3 : 16.0 / 15;
}

/* q's error from a finer ref: the difference times factor, never below q's
 * own rounding. */
static double error_of(double q, double ref, double factor)
{
    return fmax(fabs(q - ref) * factor, 2 * DBL_EPSILON * fabs(q));
}

int integrate_flight_error(const struct integrate_opts *o, struct integrate_state start,
                       const struct integrate_flight *f, struct integrate_errors *e,
                       struct ap_err *err)
{
    struct integrate_opts fine = *o;
    double factor = integrate_refine(o->method, &fine.dt, &fine.rtol);
    if (o->method != INTEGRATE_RK45)
        fine.rate_step = (o->rate_step > 0 ? o->rate_step : INTEGRATE_MAX_RATE_STEP) / 2;
    fine.max_steps = o->max_steps < SIZE_MAX / 4 ? 2 * o->max_steps + 16 : SIZE_MAX / 2;
    struct integrate_flight g;
    if (integrate_fly(&fine, start, NULL, &g, err))
        return -1;
    e->t_land = error_of(f->landing.t, g.landing.t, factor);
    e->x_land = error_of(f->landing.x, g.landing.x, factor);
    e->x_apogee = error_of(f->apogee.x, g.apogee.x, factor);
    e->y_apogee = error_of(f->apogee.y, g.apogee.y, factor);
    return 0;
}

const char *integrate_shrink_text(enum integrate_method m)
{
    return m == INTEGRATE_RK45 ? "rk45's step control shrinks its steps"
                           : "its steps shrink to 0.1/(k |v|)";
}
