/* Task 11: a launch from a rotating spherical planet (planet.h).
 *
 * The flight is the inertial two-body problem from r0 with the launch
 * velocity plus the surface's, stepped by RK4 or velocity Verlet at a fixed
 * dt. Events (the landing, |r| = R; an apoapsis, r . v = 0) are located on
 * the method's own sub-step from the start of the step that contains them,
 * by safeguarded secant iterations, so the landing lies on the surface to
 * rounding whatever dt is. Fates are told in advance from the orbit's
 * energy and periapsis (planet_predict), which also gives the flight time
 * from Kepler's equation for the step budget.
 */
#include "model/planet.h"

#include "model/dopri.h"
#include "core/mem.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static struct vec3 v3(double x, double y, double z) { return (struct vec3){x, y, z}; }

double planet_omega(double period)
{
    return period == 0 ? 0 : 2 * M_PI / period;
}

void planet_launch(const struct planet_params *p, struct vec3 *r0, struct vec3 *v0)
{
    double cl = cos(p->lat), sl = sin(p->lat), co = cos(p->lon), so = sin(p->lon);
    struct vec3 up = v3(cl * co, cl * so, sl);
    struct vec3 e = v3(-so, co, 0), n = v3(-sl * co, -sl * so, cl);
    *r0 = vec3_scale(up, p->R + p->h);
    double ch = cos(p->theta), sh = sin(p->theta);
    struct vec3 v = vec3_add(vec3_add(vec3_scale(e, p->u * ch * sin(p->azimuth)),
                                  vec3_scale(n, p->u * ch * cos(p->azimuth))),
                           vec3_scale(up, p->u * sh));
    struct vec3 omega = v3(0, 0, planet_omega(p->period));
    *v0 = vec3_add(v, vec3_cross(omega, *r0));
}

/* Mean anomaly of eccentric anomaly E. */
static double mean_anomaly(double E, double e)
{
    return E - e * sin(E);
}

enum planet_fate planet_predict(const struct planet_params *p, double *span)
{
    struct vec3 r0, v0;
    planet_launch(p, &r0, &v0);
    double r = vec3_norm(r0), v2 = vec3_dot(v0, v0), energy = v2 / 2 - p->GM / r;
    *span = p->t_max;
    if (!(energy < 0))
        return PLANET_ESCAPES;
    double a = -p->GM / (2 * energy);
    struct vec3 hv = vec3_cross(r0, v0);
    struct vec3 ev = vec3_add(vec3_scale(vec3_cross(v0, hv), 1 / p->GM), vec3_scale(r0, -1 / r));
    double e = vec3_norm(ev), rp = a * (1 - e), n = sqrt(p->GM / (a * a * a));
    if (rp >= p->R) {
        *span = fmin(p->t_max, 2 * M_PI / n);
        return PLANET_ORBITS;
    }
    /* r = a (1 - e cos E): from the launch (E0 in [0, pi] moving out, else
     * in (pi, 2 pi)) to the surface on the way down (E1 in (pi, 2 pi)). */
    double c0 = fmax(-1, fmin(1, (1 - r / a) / e)), c1 = fmax(-1, fmin(1, (1 - p->R / a) / e));
    double E0 = vec3_dot(r0, v0) >= 0 ? acos(c0) : 2 * M_PI - acos(c0);
    double E1 = 2 * M_PI - acos(c1);
    double T = (mean_anomaly(E1, e) - mean_anomaly(E0, e)) / n;
    if (!(T >= 0 && T < p->t_max)) {
        *span = p->t_max;
        return isfinite(T) ? PLANET_T_MAX : PLANET_LANDS;
    }
    *span = T;
    return PLANET_LANDS;
}

struct state {
    struct vec3 r, v;
};

static struct vec3 accel(const struct planet_params *p, struct vec3 r)
{
    double d = vec3_norm(r);
    return vec3_scale(r, -p->GM / (d * d * d));
}

static void accel_of_dopri(double t, const double *x, const double *v, double *a,
                           const void *ctx)
{
    (void)t;
    (void)v;
    struct vec3 g = accel(ctx, (struct vec3){x[0], x[1], x[2]});
    a[0] = g.x;
    a[1] = g.y;
    a[2] = g.z;
}

static struct dopri dopri_of(const struct planet_params *p)
{
    return (struct dopri){.accel = accel_of_dopri, .ctx = p, .dim = 3, .rtol = p->rtol,
                          .h_max = p->dt};
}

static struct state state_of(const double *y)
{
    return (struct state){{y[0], y[1], y[2]}, {y[3], y[4], y[5]}};
}

/* One step of length s from x by p's method. */
static struct state step(const struct planet_params *p, struct state x, double s)
{
    if (p->method == INTEGRATE_RK45) {
        struct dopri d = dopri_of(p);
        double y0[6] = {x.r.x, x.r.y, x.r.z, x.v.x, x.v.y, x.v.z}, y1[6];
        dopri_substep(&d, 0, y0, s, y1);
        return state_of(y1);
    }
    if (p->method == INTEGRATE_VERLET) {
        struct vec3 a0 = accel(p, x.r);
        struct state y;
        y.r = vec3_add(vec3_add(x.r, vec3_scale(x.v, s)), vec3_scale(a0, 0.5 * s * s));
        y.v = vec3_add(x.v, vec3_scale(vec3_add(a0, accel(p, y.r)), 0.5 * s));
        return y;
    }
    struct vec3 k1r = x.v, k1v = accel(p, x.r);
    struct vec3 k2r = vec3_add(x.v, vec3_scale(k1v, s / 2)), k2v = accel(p, vec3_add(x.r, vec3_scale(k1r, s / 2)));
    struct vec3 k3r = vec3_add(x.v, vec3_scale(k2v, s / 2)), k3v = accel(p, vec3_add(x.r, vec3_scale(k2r, s / 2)));
    struct vec3 k4r = vec3_add(x.v, vec3_scale(k3v, s)), k4v = accel(p, vec3_add(x.r, vec3_scale(k3r, s)));
    struct state y;
    y.r = vec3_add(x.r, vec3_scale(vec3_add(vec3_add(k1r, vec3_scale(vec3_add(k2r, k3r), 2)), k4r), s / 6));
    y.v = vec3_add(x.v, vec3_scale(vec3_add(vec3_add(k1v, vec3_scale(vec3_add(k2v, k3v), 2)), k4v), s / 6));
    return y;
}

enum event { EV_SURFACE, EV_APSIS };

static double event_value(const struct planet_params *p, enum event ev, struct state x)
{
    return ev == EV_SURFACE ? vec3_norm(x.r) - p->R : vec3_dot(x.r, x.v);
}

/* The sub-step s in (0, dt] at which the event function, positive at x and
 * not at the end of the step, crosses zero: Illinois false position on the
 * method's own sub-step, bracketed, at most 100 evaluations. A start on the
 * surface itself (a launch from h = 0, whose |r| - R rounds to 0 or just
 * below) counts as above it: the step is the flight's first. */
static double locate(const struct planet_params *p, enum event ev, struct state x, double dt,
                     struct state *at)
{
    double a = 0, b = dt, fa = fmax(event_value(p, ev, x), DBL_MIN);
    struct state yb = step(p, x, b);
    double fb = event_value(p, ev, yb);
    int side = 0;
    *at = yb;
    for (int i = 0; i < 100 && b - a > 1e-15 * dt; i++) {
        double s = fa - fb != 0 ? b - fb * (b - a) / (fb - fa) : (a + b) / 2;
        if (!(s > a && s < b))
            s = (a + b) / 2;
        struct state y = step(p, x, s);
        double fs = event_value(p, ev, y);
        if (fs == 0) {
            *at = y;
            return s;
        }
        if ((fs > 0) == (fa > 0)) {
            a = s;
            fa = fs;
            if (side == -1)
                fb /= 2;
            side = -1;
        } else {
            b = s;
            fb = fs;
            *at = y;
            if (side == 1)
                fa /= 2;
            side = 1;
        }
    }
    return b;
}

static void path_push(struct planet_path *path, double t, struct vec3 r, struct vec3 v,
                      double omega)
{
    if (path->n == path->cap) {
        path->cap = path->cap ? path->cap * 2 : 1024;
        path->t = mem_realloc(path->t, path->cap * sizeof *path->t);
        path->inertial = mem_realloc(path->inertial, path->cap * sizeof *path->inertial);
        path->velocity = mem_realloc(path->velocity, path->cap * sizeof *path->velocity);
        path->fixed = mem_realloc(path->fixed, path->cap * sizeof *path->fixed);
    }
    /* Planet-fixed: rotated back by the angle the planet has turned. */
    path->t[path->n] = t;
    path->inertial[path->n] = r;
    path->velocity[path->n] = v;
    path->fixed[path->n] = vec3_rot_z(r, -omega * t);
    path->n++;
}

/* What one flight found. */
struct flight {
    int landed;
    double T, y_max;
    struct vec3 landing_fixed;
    size_t steps;
};

/* Fly p from its launch until the surface or t_end; record into path when
 * it is not NULL. Returns -1 with err past the step budget (max_steps, 0:
 * INTEGRATE_BUDGET_STEPS). */
static int fly(const struct planet_params *p, double t_end, size_t max_steps,
               struct planet_path *path, struct flight *f, struct ap_err *err)
{
    struct state x;
    planet_launch(p, &x.r, &x.v);
    double omega = planet_omega(p->period), t = 0;
    memset(f, 0, sizeof *f);
    f->y_max = vec3_norm(x.r) - p->R;
    if (path)
        path_push(path, 0, x.r, x.v, omega);
    if (!max_steps)
        max_steps = INTEGRATE_BUDGET_STEPS;
    struct dopri d = dopri_of(p);
    if (p->method == INTEGRATE_RK45) {
        double y0[6] = {x.r.x, x.r.y, x.r.z, x.v.x, x.v.y, x.v.z};
        dopri_begin(&d, 0, y0);
    }
    double total = ceil(t_end / p->dt);
    size_t nsteps = total < (double)SIZE_MAX / 2 ? (size_t)total : SIZE_MAX / 2;
    for (size_t i = 0; t < t_end && (p->method == INTEGRATE_RK45 || i < nsteps); i++) {
        if (f->steps >= max_steps)
            return err_fail(err, "dt = %g s takes more than the %zu million steps an item may "
                           "take (%.4g s of flight followed so far)", p->dt,
                           max_steps / 1000000u, t);
        double t1, s;
        struct state y;
        if (p->method == INTEGRATE_RK45) {
            s = dopri_advance(&d, t_end - t);
            if (s == 0)
                return err_fail(err, "rtol = %g asks for steps below the rounding of t = %g s",
                               p->rtol, t);
            t1 = d.t;
            y = state_of(d.y);
        } else {
            t1 = i + 1 == nsteps ? t_end : (double)(i + 1) * p->dt;
            s = t1 - t;
            y = step(p, x, s);
        }
        f->steps++;
        if (event_value(p, EV_APSIS, x) > 0 && event_value(p, EV_APSIS, y) <= 0) {
            struct state top;
            locate(p, EV_APSIS, x, s, &top);
            f->y_max = fmax(f->y_max, vec3_norm(top.r) - p->R);
        }
        if (vec3_norm(y.r) < p->R) {
            struct state land;
            double sl = locate(p, EV_SURFACE, x, s, &land);
            /* On the surface exactly: the located point, rescaled by the
             * last rounding's worth. */
            land.r = vec3_scale(land.r, p->R / vec3_norm(land.r));
            f->landed = 1;
            f->T = t + sl;
            f->landing_fixed = vec3_rot_z(land.r, -omega * f->T);
            if (path)
                path_push(path, f->T, land.r, land.v, omega);
            return 0;
        }
        x = y;
        t = t1;
        f->y_max = fmax(f->y_max, vec3_norm(x.r) - p->R);
        if (path)
            path_push(path, t, x.r, x.v, omega);
    }
    f->T = t_end;
    return 0;
}

static double wrap_pi(double a)
{
    return a - 2 * M_PI * floor((a + M_PI) / (2 * M_PI));
}

/* What a flight reports, path or not: planet_run's numbers, and what
 * planet_run compares with a finer flight for their errors. */
struct numbers {
    enum planet_fate fate;
    double T, y_max, lat, lon, downrange, east, north;
    size_t steps;
};

static int numbers_of(const struct planet_params *p, size_t max_steps, struct planet_path *path,
                      struct numbers *n, struct ap_err *err)
{
    double span;
    enum planet_fate fate = planet_predict(p, &span);
    double t_end = fate == PLANET_ORBITS ? span : p->t_max;
    struct flight f;
    if (fly(p, t_end, max_steps, path, &f, err))
        return -1;
    n->steps = f.steps;
    n->fate = f.landed ? PLANET_LANDS : fate == PLANET_LANDS ? PLANET_T_MAX : fate;
    n->T = f.T;
    n->y_max = f.y_max;
    n->lat = n->lon = n->downrange = n->east = n->north = NAN;
    if (!f.landed)
        return 0;
    struct vec3 r0, v0, L = f.landing_fixed;
    planet_launch(p, &r0, &v0);
    n->lat = vec3_lat(L);
    n->lon = vec3_lon(L);
    n->downrange = p->R * vec3_angle(r0, L);
    /* Against the same launch on a planet that does not turn. */
    struct planet_params still = *p;
    still.period = 0;
    struct flight f0;
    double span0;
    enum planet_fate fate0 = planet_predict(&still, &span0);
    if (fate0 == PLANET_LANDS && fly(&still, p->t_max, max_steps, NULL, &f0, err) == 0 &&
        f0.landed) {
        struct vec3 L0 = f0.landing_fixed;
        double lat0 = vec3_lat(L0), lon0 = vec3_lon(L0);
        n->north = p->R * (n->lat - lat0);
        n->east = p->R * cos(lat0) * wrap_pi(n->lon - lon0);
    }
    return 0;
}

/* q's error against a finer flight's: the difference times factor, never
 * below `floor` (what rounding alone leaves); NaN where q is. */
static double error_of(double q, double d, double factor, double floor)
{
    return isfinite(q) ? fmax(fabs(d) * factor, fmax(floor, 2 * DBL_EPSILON * fabs(q))) : NAN;
}

/* The flight again, more finely and with no path (integrate.h's rule:
 * rk45 at rtol / 1000 and dt / 2, a fixed step at dt / 2 with Richardson's
 * factor). */
static int errors_of(const struct planet_params *p, const struct numbers *n,
                     struct planet_errors *e, struct ap_err *err)
{
    struct planet_params fine = *p;
    double factor = integrate_refine(p->method, &fine.dt, &fine.rtol);
    struct numbers m;
    if (numbers_of(&fine, 2 * INTEGRATE_BUDGET_STEPS + 16, NULL, &m, err))
        return -1;
    /* Positions are held 6371 km from the centre: a metre's rounding there
     * is 1e-9 m, whatever the hop, and the time it takes to fly that. */
    double at = 4 * DBL_EPSILON * (p->R + p->h), when = at / fmax(p->u, 1e-3);
    int same = m.fate == n->fate;
    e->T = n->fate == PLANET_LANDS ? error_of(n->T, same ? n->T - m.T : INFINITY, factor, when)
                                   : 0;
    e->y_max = error_of(n->y_max, n->y_max - m.y_max, factor, at);
    e->lat = error_of(n->lat, n->lat - m.lat, factor, at / p->R);
    e->lon = error_of(n->lon, wrap_pi(n->lon - m.lon), factor, at / p->R);
    e->downrange = error_of(n->downrange, n->downrange - m.downrange, factor, at);
    e->east = error_of(n->east, n->east - m.east, factor, at);
    e->north = error_of(n->north, n->north - m.north, factor, at);
    return 0;
}

int planet_run(const struct planet_params *p, struct planet_result *r, struct ap_err *err)
{
    memset(r, 0, sizeof *r);
    struct numbers n;
    if (numbers_of(p, 0, &r->path, &n, err) || errors_of(p, &n, &r->error, err)) {
        planet_free(r);
        return -1;
    }
    r->steps = n.steps;
    r->fate = n.fate;
    r->T = n.T;
    r->y_max = n.y_max;
    r->lat_land = n.lat;
    r->lon_land = n.lon;
    r->downrange = n.downrange;
    r->east_offset = n.east;
    r->north_offset = n.north;
    double g0 = p->GM / (p->R * p->R);
    r->R_flat = p->u * p->u * sin(2 * p->theta) / g0;
    r->altitude = mem_malloc(r->path.n * sizeof *r->altitude);
    r->ground = mem_malloc(r->path.n * sizeof *r->ground);
    for (size_t i = 0; i < r->path.n; i++) {
        r->altitude[i] = vec3_norm(r->path.fixed[i]) - p->R;
        r->ground[i] = i ? r->ground[i - 1] + p->R * vec3_angle(r->path.fixed[i - 1],
                                                              r->path.fixed[i])
                         : 0;
    }
    return 0;
}

void planet_free(struct planet_result *r)
{
    free(r->path.t);
    free(r->path.inertial);
    free(r->path.velocity);
    free(r->path.fixed);
    free(r->altitude);
    free(r->ground);
    memset(r, 0, sizeof *r);
}
