/* The task 11 model (planet) against the two-body problem, computed here
 * independently of src/model/planet.c (written from planet.h, docs/tasks.md
 * section 11 and issue 10's "Acceptance 1" only).
 *
 * The reference is closed-form Kepler motion, no integrator:
 *  - the launch state r0, v0 = v_rel + omega x r0 from the docs/tasks.md
 *    formulas, written out again here;
 *  - the energy E = v^2/2 - mu/r gives a = -mu/(2E), n = sqrt(mu/a^3); the
 *    launch's eccentric anomaly from e cos E0 = 1 - r0/a and
 *    e sin E0 = (r0.v0)/sqrt(mu a) (valid for every e < 1, a radial e = 1
 *    shot included); the landing is the descending crossing of |r| = R:
 *    e cos E1 = 1 - R/a, e sin E1 = -sqrt(e^2 - (e cos E1)^2), and
 *    Kepler's equation gives T = ((E1 - E0) - (e sin E1 - e sin E0)) / n;
 *  - the position at any t from Lagrange's f and g with the eccentric-
 *    anomaly difference x solving n t = x - e cos E0 sin x
 *    + e sin E0 (1 - cos x) (safeguarded Newton):
 *    r(t) = (1 - a/r0 (1 - cos x)) r0 + (t - (x - sin x)/n) v0;
 *  - the range angle from the orbit's geometry: true anomalies from
 *    e cos f = p/r - 1, e sin f = |h| (r.v)/(mu r), p = |h|^2/mu, at the
 *    launch and at r = R descending; downrange = R times the great-circle
 *    angle (the range angle, or 2 pi less it past half way round);
 *  - y_max: the apoapsis altitude a(1 + e) - R when pi lies in [E0, E1],
 *    else the launch height;
 *  - the rotating planet: solve the inertial problem from v0 = v_rel +
 *    omega x r0, rotate the landing by -omega T about z, read lat/lon.
 * The reference checks itself: the f-g position at T is on |r| = R, and
 * the geometric range angle agrees with the angle between r0 and r(T).
 *
 * Energy and angular momentum over the flight: the path stores positions
 * only, so velocities are taken from the positions by the 7-point central
 * difference (-x[-3] + 9x[-2] - 45x[-1] + 45x[1] - 9x[2] + x[3]) / (60 dt)
 * at every sample with three uniformly spaced neighbours on either side
 * (the landing sample, at a partial step, is never a neighbour). Its
 * truncation error is dt^6 x^(7) / 140, relative (n dt)^6 / 140 with
 * n = sqrt(mu/r^3) ~ 1.2e-3 1/s: nothing at dt <= 1 s. Its rounding is
 * about 1.8 ulp(|r|) / dt in the velocity, ~2e-8 m/s at dt = 0.1 s
 * (ulp(6.4e6 m) = 9e-10 m): below 1e-9 relative of E and |L| only when
 * the speed is ~1 km/s or more, so the conservation check is run on the
 * launches of u >= 1000 m/s (the slow ones are covered by the position
 * check). E_i and L_i are compared with E and L of the reference launch
 * state (not only with each other), to 1e-9 relative. Independently every
 * path sample is compared with the Kepler position at its time: the path
 * IS the reference arc, which is the stronger form of the same statement.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/planet.h"

#define N(a) (sizeof a / sizeof *a)

static const double PI = 3.14159265358979323846;
#define DEG (PI / 180)

#define MU_E 3.986004418e14
#define R_E 6.371e6
#define P_E 86164.0905
#define MU_MARS 4.282837e13
#define R_MARS 3.3895e6
#define P_MARS 88642.66

/* ---- vectors ------------------------------------------------------------ */

static struct vec3 v3(double x, double y, double z)
{
    struct vec3 r = {x, y, z};
    return r;
}
static struct vec3 add(struct vec3 a, struct vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static struct vec3 sub(struct vec3 a, struct vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static struct vec3 scl(double s, struct vec3 a) { return v3(s * a.x, s * a.y, s * a.z); }
static double dot(struct vec3 a, struct vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static struct vec3 cross(struct vec3 a, struct vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static double norm(struct vec3 a) { return sqrt(dot(a, a)); }
/* The angle between a and b, accurate at small and large angles. */
static double angle(struct vec3 a, struct vec3 b) { return atan2(norm(cross(a, b)), dot(a, b)); }
/* Rotate a by phi about +z. */
static struct vec3 rotz(struct vec3 a, double phi)
{
    double c = cos(phi), s = sin(phi);
    return v3(c * a.x - s * a.y, s * a.x + c * a.y, a.z);
}
/* a - b wrapped into (-pi, pi]. */
static double wrap(double d)
{
    while (d > PI)
        d -= 2 * PI;
    while (d <= -PI)
        d += 2 * PI;
    return d;
}

/* ---- the reference ------------------------------------------------------ */

static double ref_omega(double period) { return period == 0 ? 0 : 2 * PI / period; }

static void ref_launch(const struct planet_params *p, struct vec3 *r0, struct vec3 *v0)
{
    double cl = cos(p->lat), sl = sin(p->lat), co = cos(p->lon), so = sin(p->lon);
    struct vec3 up = v3(cl * co, cl * so, sl);
    struct vec3 e = v3(-so, co, 0), n = v3(-sl * co, -sl * so, cl);
    *r0 = scl(p->R + p->h, up);
    struct vec3 hor = add(scl(sin(p->azimuth), e), scl(cos(p->azimuth), n));
    struct vec3 vrel = scl(p->u, add(scl(cos(p->theta), hor), scl(sin(p->theta), up)));
    double w = ref_omega(p->period);
    *v0 = add(vrel, v3(-w * r0->y, w * r0->x, 0)); /* + omega x r0 */
}

struct kep {
    double mu, r0, a, n, ec0, es0, e2, E;
    struct vec3 r, v;
};

/* 0 for a bound orbit (E < 0), -1 otherwise. */
static int kep_init(struct kep *k, struct vec3 r, struct vec3 v, double mu)
{
    k->mu = mu;
    k->r = r;
    k->v = v;
    k->r0 = norm(r);
    k->E = dot(v, v) / 2 - mu / k->r0;
    if (!(k->E < 0))
        return -1;
    k->a = -mu / (2 * k->E);
    k->n = sqrt(mu / (k->a * k->a * k->a));
    k->ec0 = 1 - k->r0 / k->a;
    k->es0 = dot(r, v) / sqrt(mu * k->a);
    k->e2 = k->ec0 * k->ec0 + k->es0 * k->es0;
    return 0;
}

/* Time of the descending crossing of |r| = R (NaN if the orbit never gets
 * there), with the launch's and the landing's eccentric anomalies. */
static double kep_land(const struct kep *k, double R, double *E0, double *E1)
{
    /* e^2 - (e cos E1)^2 = (e sin E0)^2 + (e cos E0 - e cos E1)(e cos E0 + e cos E1),
     * e cos E0 - e cos E1 = (R - r0)/a: no cancellation when r0 ~ R */
    double ec1 = 1 - R / k->a;
    double s2 = k->es0 * k->es0 + (R - k->r0) / k->a * (k->ec0 + ec1);
    if (s2 < 0)
        return NAN;
    double es1 = -sqrt(s2);
    *E0 = atan2(k->es0, k->ec0);
    *E1 = atan2(es1, ec1);
    while (*E1 <= *E0)
        *E1 += 2 * PI;
    return ((*E1 - *E0) - (es1 - k->es0)) / k->n;
}

static double one_minus_cos(double x)
{
    double s = sin(x / 2);
    return 2 * s * s;
}

static double x_minus_sin(double x)
{
    if (fabs(x) > 0.5)
        return x - sin(x);
    double x2 = x * x, term = x * x2 / 6, sum = 0; /* x^3/3! - x^5/5! + ... */
    for (int i = 0; i < 12; i++) {
        sum += term;
        term *= -x2 / ((2 * i + 4) * (2 * i + 5));
    }
    return sum;
}

/* Position at time t after the launch state. */
static struct vec3 kep_at(const struct kep *k, double t)
{
    double M = k->n * t, lo = M - 2.5, hi = M + 2.5, x = M;
    for (int i = 0; i < 200; i++) {
        double F = x - k->ec0 * sin(x) + k->es0 * one_minus_cos(x) - M;
        double dF = 1 - k->ec0 * cos(x) + k->es0 * sin(x);
        if (F > 0)
            hi = x;
        else
            lo = x;
        double xn = dF > 0 ? x - F / dF : (lo + hi) / 2;
        if (!(xn > lo && xn < hi))
            xn = (lo + hi) / 2;
        double d = fabs(xn - x);
        x = xn;
        if (d <= 1e-16 * (1 + fabs(x)))
            break;
    }
    double f = 1 - k->a / k->r0 * one_minus_cos(x), g = t - x_minus_sin(x) / k->n;
    return add(scl(f, k->r), scl(g, k->v));
}

/* The range angle, launch to the descending crossing of R, from the
 * orbit's true anomalies (0 for a radial orbit). */
static double kep_range_angle(const struct kep *k, double R)
{
    struct vec3 h = cross(k->r, k->v);
    double hm = norm(h);
    if (hm < 1e-9 * k->r0 * norm(k->v))
        return 0;
    double p = hm * hm / k->mu;
    double ecf0 = p / k->r0 - 1, esf0 = hm * dot(k->r, k->v) / (k->mu * k->r0);
    double ecf1 = p / R - 1; /* (e sin f1)^2 = e^2 - ecf1^2, as in kep_land */
    double esf1 = -sqrt(fmax(0, esf0 * esf0 + p * (R - k->r0) / (k->r0 * R) * (ecf0 + ecf1)));
    double f0 = atan2(esf0, ecf0), f1 = atan2(esf1, ecf1);
    while (f1 <= f0)
        f1 += 2 * PI;
    return f1 - f0;
}

struct ref {
    int bound, lands;
    double T, lat, lon, downrange, y_max, range_angle, E;
    struct vec3 r0, v0, land_in, land_fixed, L;
    struct kep k;
};

static struct ref ref_solve(const struct planet_params *p)
{
    struct ref o;
    memset(&o, 0, sizeof o);
    o.T = o.lat = o.lon = o.downrange = o.y_max = NAN;
    ref_launch(p, &o.r0, &o.v0);
    o.L = cross(o.r0, o.v0);
    o.E = dot(o.v0, o.v0) / 2 - p->GM / norm(o.r0);
    if (kep_init(&o.k, o.r0, o.v0, p->GM) != 0)
        return o;
    o.bound = 1;
    double E0, E1;
    o.T = kep_land(&o.k, p->R, &E0, &E1);
    if (!isfinite(o.T))
        return o;
    o.lands = 1;
    o.land_in = kep_at(&o.k, o.T);
    o.land_fixed = rotz(o.land_in, -ref_omega(p->period) * o.T);
    o.lat = atan2(o.land_fixed.z, hypot(o.land_fixed.x, o.land_fixed.y));
    o.lon = atan2(o.land_fixed.y, o.land_fixed.x);
    o.downrange = p->R * angle(o.r0, o.land_fixed);
    o.range_angle = kep_range_angle(&o.k, p->R);
    double e = sqrt(o.k.e2);
    o.y_max = (E0 < PI && E1 >= PI) ? o.k.a * (1 + e) - p->R : fmax(o.k.r0, p->R) - p->R;
    return o;
}

/* ---- the model ---------------------------------------------------------- */

static struct planet_params params(double u, double th, double az, double lat, double lon,
                                   double h, double period, double dt, enum integrate_method m)
{
    struct planet_params p = {
        .u = u, .theta = th * DEG, .azimuth = az * DEG, .lat = lat * DEG, .lon = lon * DEG,
        .h = h, .R = R_E, .GM = MU_E, .period = period, .dt = dt, .method = m,
        .t_max = 86400,
    };
    return p;
}

static const char *mname(enum integrate_method m) { return m == INTEGRATE_RK4 ? "rk4" : "verlet"; }

static void describe(char *buf, size_t n, const struct planet_params *p)
{
    snprintf(buf, n,
             "u=%g theta=%g az=%g lat=%g lon=%g h=%g R=%g GM=%g period=%g dt=%g %s t_max=%g",
             p->u, p->theta / DEG, p->azimuth / DEG, p->lat / DEG, p->lon / DEG, p->h, p->R,
             p->GM, p->period, p->dt, mname(p->method), p->t_max);
}

static int run(const struct planet_params *p, struct planet_result *r)
{
    struct ap_err err;
    memset(&err, 0, sizeof err);
    memset(r, 0, sizeof *r);
    int rc = planet_run(p, r, &err);
    if (rc != 0) {
        char d[512];
        describe(d, sizeof d, p);
        fprintf(stderr, "planet_run failed (%s): %s\n", d, err.msg);
    }
    return rc;
}

static double relerr(double a, double b, double floor)
{
    return fabs(a - b) / fmax(fabs(b), floor);
}

enum {
    W_KEP_T, W_KEP_D, W_KEP_Y, W_KEP_POS, W_KEP_E, W_KEP_L,
    W_KEP_T_V, W_KEP_D_V, W_KEP_Y_V, W_KEP_POS_V, W_KEP_E_V, W_KEP_L_V,
    W_FLAT_T, W_FLAT_D, W_ROT_T, W_ROT_ANG, W_ROT_D, W_ROT_T_V, W_ROT_ANG_V,
    W_VERT_E, W_VERT_N, W_VERT_REF, W_SURF, W_DT_RK4, W_DT_VERLET, W_LAUNCH, W_PREDICT,
    W_ORBIT_CLOSE, W_SELF, W_FIRST_T, W_FIRST_ANG,
};

static const char *const worst_name[] = {
    [W_KEP_T] = "kepler T (rk4 dt 0.1)",
    [W_KEP_D] = "kepler downrange (rk4)",
    [W_KEP_Y] = "kepler y_max (rk4)",
    [W_KEP_POS] = "kepler path position (rk4, rel)",
    [W_KEP_E] = "energy (rk4 dt 0.1, rel)",
    [W_KEP_L] = "angular momentum (rk4, rel)",
    [W_KEP_T_V] = "kepler T (verlet dt 0.01)",
    [W_KEP_D_V] = "kepler downrange (verlet)",
    [W_KEP_Y_V] = "kepler y_max (verlet)",
    [W_KEP_POS_V] = "kepler path position (verlet, rel)",
    [W_KEP_E_V] = "energy (verlet dt 0.01, rel)",
    [W_KEP_L_V] = "angular momentum (verlet, rel)",
    [W_FLAT_T] = "flat T (u = 10)",
    [W_FLAT_D] = "flat downrange (u = 10)",
    [W_ROT_T] = "rotating T (rk4 dt 0.1)",
    [W_ROT_ANG] = "rotating lat/lon (rk4, rad)",
    [W_ROT_D] = "rotating downrange (rk4, rel)",
    [W_ROT_T_V] = "rotating T (verlet dt 0.01)",
    [W_ROT_ANG_V] = "rotating lat/lon (verlet, rad)",
    [W_VERT_E] = "vertical east vs (4/3) w cos(lat) u^3/g0^2 (rel)",
    [W_VERT_N] = "vertical north vs -2 w^2 R sin cos u^2/g^2 (rel)",
    [W_VERT_REF] = "vertical offsets vs the Kepler reference (m)",
    [W_SURF] = "landing off the surface (m)",
    [W_DT_RK4] = "landing vs exact, rk4 dt <= 1 (rad)",
    [W_DT_VERLET] = "landing vs exact, verlet dt <= 1 (rad)",
    [W_LAUNCH] = "planet_launch r0/v0 (rel)",
    [W_PREDICT] = "planet_predict span vs Kepler T (rel)",
    [W_ORBIT_CLOSE] = "orbit: end vs start after one revolution (rel)",
    [W_SELF] = "reference self-consistency (m)",
    [W_FIRST_T] = "T, flights shorter than dt (rel)",
    [W_FIRST_ANG] = "landing vs exact, flights shorter than dt (rad)",
};

static double worst[N(worst_name)];
static int worst_seen[N(worst_name)];

/* The worst error of check class i so far (a NaN sticks). */
static void note(int i, double e)
{
    worst_seen[i] = 1;
    if (!(e <= worst[i]))
        worst[i] = e;
}

/* Max relative energy and angular-momentum error over the interior samples,
 * velocities by the 7-point difference (see the head comment). */
static size_t conservation(const struct planet_result *r, double dt, double mu,
                           enum integrate_method m, const struct ref *ref, double *dE, double *dL)
{
    const struct planet_path *P = &r->path;
    size_t used = 0;
    /* relative to |L|, or to 1e-2 |r0||v0| for a (near) radial shot whose L
     * is ~0 (theta = 89 has |L| = 0.017 |r0||v0|) */
    double Ln = fmax(norm(ref->L), 1e-2 * norm(ref->r0) * norm(ref->v0));
    *dE = *dL = 0;
    for (size_t i = 3; i + 4 < P->n; i++) {
        int uniform = 1;
        for (size_t j = i - 3; j < i + 3; j++)
            if (fabs(P->t[j + 1] - P->t[j] - dt) > 1e-9 * dt)
                uniform = 0;
        if (!uniform)
            continue;
        const struct vec3 *x = P->inertial + i;
        struct vec3 v = add(add(sub(x[3], x[-3]), scl(9, sub(x[-2], x[2]))),
                            scl(45, sub(x[1], x[-1])));
        v = scl(1 / (60 * dt), v);
        double E = dot(v, v) / 2 - mu / norm(x[0]);
        struct vec3 L = cross(x[0], v);
        /* Verlet: its discrete angular momentum x_n x (x_{n+1} - x_n) / dt,
         * = x_n x v_n (a_n is along x_n), is what it conserves exactly; the
         * difference velocity of its positions carries an O((n dt)^2 |r||v|)
         * wobble that is no drift (velocity Verlet follows a modified
         * Hamiltonian whose canonical momentum is not x'), and which is
         * ~1e-9 of a small |L| (theta near 90) at dt = 0.01. Its rounding
         * floor is ~ulp(|r|) |r| / dt: 1e-9 of |L| at theta = 89 and
         * dt = 0.01, so the caller measures it at dt = 0.1 (it is exact at
         * any dt). */
        if (m == INTEGRATE_VERLET)
            L = cross(x[0], scl(1 / dt, sub(x[1], x[0])));
        double eE = fabs(E - ref->E) / fabs(ref->E), eL = norm(sub(L, ref->L)) / Ln;
        if (!(eE <= *dE))
            *dE = eE;
        if (!(eL <= *dL))
            *dL = eL;
        used++;
    }
    return used;
}

/* Every sample of the inertial path against the Kepler position at its
 * time, relative to |r|. */
static double path_vs_kepler(const struct planet_result *r, const struct ref *ref)
{
    double w = 0;
    for (size_t i = 0; i < r->path.n; i++) {
        struct vec3 k = kep_at(&ref->k, r->path.t[i]);
        double e = norm(sub(r->path.inertial[i], k)) / norm(k);
        if (!(e <= w))
            w = e;
    }
    return w;
}

/* The derived arrays against the inertial path: fixed = Rz(-omega t)
 * inertial, altitude = |r| - R, ground = R times the sum of the planet-
 * fixed angles between consecutive samples (the distance along the ground
 * track), never less than the great-circle distance from the launch.
 * Returns the number of bad samples. */
static size_t path_consistency(const struct planet_params *p, const struct planet_result *r,
                               struct vec3 r0)
{
    size_t bad = 0;
    double w = ref_omega(p->period);
    for (size_t i = 0; i < r->path.n; i++) {
        struct vec3 in = r->path.inertial[i], fx = r->path.fixed[i];
        struct vec3 want = rotz(in, -w * r->path.t[i]);
        double rn = norm(in);
        if (!(norm(sub(fx, want)) <= 1e-12 * rn + 1e-9))
            bad++;
        if (r->altitude && !(fabs(r->altitude[i] - (rn - p->R)) <= 1e-6))
            bad++;
        if (r->ground) {
            double along = i ? r->ground[i - 1] + p->R * angle(r->path.fixed[i - 1], fx) : 0;
            if (!(fabs(r->ground[i] - along) <= 1e-6 + 1e-12 * p->R))
                bad++;
            if (!(r->ground[i] >= p->R * angle(r0, fx) - 1e-6 - 1e-12 * p->R))
                bad++;
            if (i && !(r->ground[i] >= r->ground[i - 1]))
                bad++;
        }
    }
    return bad;
}

/* ---- 0. the reference against itself and the API basics ----------------- */

static void test_reference_self(void)
{
    /* Kepler's T lands the f-g position on |r| = R, and the geometric range
     * angle is the angle between r0 and r(T) (non-rotating). */
    static const double cases[][6] = {
        {10, 45, 90, 51.5, 0, 0},     {1000, 60, 180, 10, -45, 0},
        {4000, 45, 90, 51.5, 0, 0},   {7800, 5, 90, 20, 0, 0},
        {7800, 80, 300, -60, 45, 1e5}, {5000, 30, 200, 35, 75, 2e5},
    };
    for (size_t i = 0; i < N(cases); i++) {
        const double *c = cases[i];
        struct planet_params p = params(c[0], c[1], c[2], c[3], c[4], c[5], 0, 0.1, INTEGRATE_RK4);
        struct ref o = ref_solve(&p);
        CHECK(o.lands, "reference case %zu lands", i);
        double er = fabs(norm(o.land_in) - p.R);
        double a = angle(o.r0, o.land_in);
        double ea = fabs(p.R * fmin(o.range_angle, 2 * PI - o.range_angle) - p.R * a);
        note(W_SELF, fmax(er, ea));
        CHECK(er < 1e-6, "reference: |r(T)| - R = %g m (case %zu)", er, i);
        CHECK(ea < 1e-5, "reference: range angle vs angle(r0, r(T)): %g m (case %zu)", ea, i);
        /* and at t = 0 the f-g position is r0 */
        CHECK(norm(sub(kep_at(&o.k, 0), o.r0)) < 1e-9, "reference: r(0) = r0 (case %zu)", i);
    }
    /* u = 10 m/s: Kepler reduces to the flat formulas to O(u^2/(g R)). */
    struct planet_params p = params(10, 45, 90, 0, 0, 0, 0, 0.1, INTEGRATE_RK4);
    struct ref o = ref_solve(&p);
    double g0 = MU_E / (R_E * R_E);
    CHECK(check_close(o.T, 2 * 10 * sin(45 * DEG) / g0, 1e-5, 0), "reference T vs flat: %.12g",
          o.T);
    CHECK(check_close(o.downrange, 100 / g0, 1e-5, 0), "reference range vs flat: %.12g",
          o.downrange);
}

static void test_api_basics(void)
{
    CHECK(planet_omega(0) == 0, "omega(0) = %g", planet_omega(0));
    CHECK(check_close(planet_omega(P_E), 2 * PI / P_E, 1e-15, 0), "omega(P_E) = %.17g",
          planet_omega(P_E));
    CHECK(check_close(planet_omega(-P_E), -2 * PI / P_E, 1e-15, 0), "omega(-P_E) = %.17g",
          planet_omega(-P_E));

    static const double cases[][7] = {
        {4000, 45, 90, 51.5, 0, 0, P_E},     {10, 1, 0, -89, 179, 0, 0},
        {7800, 3, 270, 0, -120, 1000, P_E},  {2500, 70, 123.4, 33, 60, 5e5, -P_E},
        {300, 90, 0, 89, -45, 0, 3600},
    };
    for (size_t i = 0; i < N(cases); i++) {
        const double *c = cases[i];
        struct planet_params p =
            params(c[0], c[1], c[2], c[3], c[4], c[5], c[6], 0.1, INTEGRATE_RK4);
        struct vec3 r0, v0, mr, mv;
        ref_launch(&p, &r0, &v0);
        planet_launch(&p, &mr, &mv);
        double er = norm(sub(mr, r0)) / norm(r0), ev = norm(sub(mv, v0)) / norm(v0);
        note(W_LAUNCH, fmax(er, ev));
        CHECK(er < 1e-14 && ev < 1e-13, "planet_launch case %zu: r0 err %g, v0 err %g", i, er,
              ev);
    }
}

/* ---- 1. period = 0: a Kepler ellipse arc --------------------------------- */

static void test_kepler(void)
{
    /* {u, theta, azimuth, lat, lon, h} (deg, m/s, m); rk4 at dt = 0.1 s, and
     * verlet at dt = 0.01 s. At n dt = 1.2e-4 RK4's global error is ~1e-13
     * relative, Verlet's ~(n dt)^2 ~ 1e-8 (the landing moves by ~1 cm): both
     * well inside 1e-7. */
    static const double cases[][6] = {
        /* {10, 1, ...} flies 0.036 s: the whole flight inside the first step */
        {10, 45, 90, 51.5, 0, 0},          {10, 1, 0, 0, 0, 0},
        {100, 30, 0, -30, 120, 0},         {1000, 60, 180, 10, -45, 0},
        {2000, 1, 37, 89, 170, 0},         {4000, 45, 90, 51.5, 0, 0},
        {6000, 20, 270, -89, -100, 5000},  {7000, 10, 123.4, 0, 33, 0},
        {7800, 5, 90, 20, 0, 0},           {7800, 80, 300, -60, 45, 1e5},
        {3000, 90, 0, 45, 0, 0},           {5000, 30, 200, 35, 75, 2e5},
        {7000, 0, 45, 10, 10, 1000}, /* horizontal from 1 km, sub-circular: starts at apoapsis */
        {7500, 89, 10, -20, -170, 0},
    };
    for (int mi = 0; mi < 2; mi++) {
        enum integrate_method m = mi ? INTEGRATE_VERLET : INTEGRATE_RK4;
        double dt = mi ? 0.01 : 0.1;
        for (size_t i = 0; i < N(cases); i++) {
            const double *c = cases[i];
            struct planet_params p = params(c[0], c[1], c[2], c[3], c[4], c[5], 0, dt, m);
            char d[512];
            describe(d, sizeof d, &p);
            struct ref o = ref_solve(&p);
            CHECK(o.lands, "reference lands: %s", d);
            struct planet_result r;
            if (run(&p, &r) != 0) {
                CHECK(0, "planet_run: %s", d);
                continue;
            }
            CHECK(r.fate == PLANET_LANDS, "fate %d, want LANDS: %s", r.fate, d);
            double dr_ref = p.R * fmin(o.range_angle, 2 * PI - o.range_angle);
            double eT = relerr(r.T, o.T, 0), eD = relerr(r.downrange, dr_ref, 1e4);
            double eY = relerr(r.y_max, o.y_max, 10);
            if (o.T < p.dt) { /* the whole flight inside the first step: reported apart */
                note(W_FIRST_T, eT);
            } else {
                note(mi ? W_KEP_T_V : W_KEP_T, eT);
                note(mi ? W_KEP_D_V : W_KEP_D, eD);
            }
            note(mi ? W_KEP_Y_V : W_KEP_Y, eY);
            /* downrange: relative, with a 1 mm floor (1e4 m x 1e-7) for the
             * radial shot whose downrange is 0; y_max with a 1 um floor */
            CHECK(eT <= 1e-7, "T = %.15g, Kepler %.15g (rel %.3g): %s", r.T, o.T, eT, d);
            CHECK(eD <= 1e-7, "downrange = %.15g, Kepler %.15g (rel %.3g): %s", r.downrange,
                  dr_ref, eD, d);
            CHECK(eY <= 1e-7, "y_max = %.15g, Kepler %.15g (rel %.3g): %s", r.y_max, o.y_max, eY,
                  d);
            double ep = path_vs_kepler(&r, &o);
            if (o.T >= p.dt)
                note(mi ? W_KEP_POS_V : W_KEP_POS, ep);
            CHECK(ep <= (mi ? 1e-8 : 1e-10), "path off the Kepler arc by %.3g relative: %s", ep,
                  d);
            CHECK(r.path.n >= 2 && r.path.t[0] == 0 &&
                      norm(sub(r.path.inertial[0], o.r0)) <= 1e-6,
                  "path starts at the launch: %s", d);
            CHECK(r.path.n >= 2 && r.path.t[r.path.n - 1] == r.T,
                  "path ends at T: t = %.15g, T = %.15g: %s", r.path.t[r.path.n - 1], r.T, d);
            CHECK(path_consistency(&p, &r, o.r0) == 0, "fixed/altitude/ground arrays: %s", d);
            /* Not turning, the ground track is one great circle: the distance
             * along it ends at the Kepler downrange (below half way round). */
            if (dr_ref < 3 * p.R && r.ground)
                CHECK(fabs(r.ground[r.path.n - 1] - dr_ref) <= 1e-7 * fmax(dr_ref, 1),
                      "ground distance at landing %.15g, Kepler downrange %.15g: %s",
                      r.ground[r.path.n - 1], dr_ref, d);
            if (p.u >= 1000) {
                double dE, dL;
                size_t used = conservation(&r, dt, p.GM, m, &o, &dE, &dL);
                if (m == INTEGRATE_VERLET) {
                    struct planet_params q = p;
                    q.dt = 0.1;
                    struct planet_result rq;
                    double dE1;
                    if (run(&q, &rq) == 0) {
                        conservation(&rq, q.dt, q.GM, m, &o, &dE1, &dL);
                        planet_free(&rq);
                    } else {
                        dL = NAN;
                    }
                }
                note(mi ? W_KEP_E_V : W_KEP_E, dE);
                note(mi ? W_KEP_L_V : W_KEP_L, dL);
                CHECK(used + 8 >= r.path.n, "conservation: %zu of %zu samples usable: %s", used,
                      r.path.n, d);
                CHECK(dE <= 1e-9, "energy drifts %.3g relative: %s", dE, d);
                CHECK(dL <= 1e-9, "angular momentum drifts %.3g relative: %s", dL, d);
            }
            CHECK(isfinite(r.lat_land) && isfinite(r.lon_land), "lat/lon finite: %s", d);
            /* non-rotating: no offsets */
            CHECK(fabs(r.east_offset) < 1e-6 && fabs(r.north_offset) < 1e-6,
                  "offsets %g, %g on a planet that does not turn: %s", r.east_offset,
                  r.north_offset, d);
            planet_free(&r);
        }
    }
}

/* ---- 2. u = 10 m/s: the flat formulas with g0 = GM/R^2 ------------------- */

static void test_flat_limit(void)
{
    static const double cases[][4] = {
        /* theta, azimuth, lat, lon */
        {45, 90, 51.5, 0}, {1, 0, 0, 0}, {30, 200, -70, 100}, {60, 270, 89, -10},
        {89, 45, -30, 170}, {15, 123, 10, -60},
    };
    static const struct {
        double R, GM;
    } planets[] = {{R_E, MU_E}, {R_MARS, MU_MARS}};
    for (size_t pl = 0; pl < N(planets); pl++)
        for (size_t i = 0; i < N(cases); i++)
            for (int mi = 0; mi < 2; mi++) {
                const double *c = cases[i];
                struct planet_params p =
                    params(10, c[0], c[1], c[2], c[3], 0, 0, mi ? 0.001 : 0.01,
                           mi ? INTEGRATE_VERLET : INTEGRATE_RK4);
                p.R = planets[pl].R;
                p.GM = planets[pl].GM;
                char d[512];
                describe(d, sizeof d, &p);
                double g0 = p.GM / (p.R * p.R);
                double Tf = 2 * p.u * sin(p.theta) / g0, Rf = p.u * p.u * sin(2 * p.theta) / g0;
                struct planet_result r;
                if (run(&p, &r) != 0) {
                    CHECK(0, "planet_run: %s", d);
                    continue;
                }
                double eT = relerr(r.T, Tf, 0), eD = relerr(r.downrange, Rf, 0);
                note(W_FLAT_T, eT);
                note(W_FLAT_D, eD);
                CHECK(r.fate == PLANET_LANDS, "fate %d: %s", r.fate, d);
                CHECK(eT <= 1e-5, "T = %.12g, flat %.12g (rel %.3g): %s", r.T, Tf, eT, d);
                CHECK(eD <= 1e-5, "downrange = %.12g, flat %.12g (rel %.3g): %s", r.downrange, Rf,
                      eD, d);
                CHECK(check_close(r.R_flat, Rf, 1e-12, 0), "R_flat = %.15g, want %.15g: %s",
                      r.R_flat, Rf, d);
                planet_free(&r);
            }
}

/* ---- 3. the rotating planet = the inertial problem rotated back ---------- */

static double ang_err(double lat_m, double lon_m, double lat_r, double lon_r)
{
    /* the surface angle between the two points: lat and lon errors, lon
     * weighted by cos lat (ill-conditioned near a pole otherwise) */
    double a = fabs(lat_m - lat_r), b = fabs(wrap(lon_m - lon_r)) * cos(lat_r);
    return fmax(a, b);
}

static void test_rotating(void)
{
    /* {u, theta, az, lat, lon, h, period, R, GM} */
    static const double cases[][9] = {
        {4000, 45, 90, 51.5, 0, 0, P_E, R_E, MU_E},
        {10, 45, 0, 0, 0, 0, P_E, R_E, MU_E},
        {100, 90, 0, 0, 0, 0, P_E, R_E, MU_E},
        {7400, 5, 90, 5, -70, 0, P_E, R_E, MU_E},
        {7800, 5, 270, 5, 110, 0, P_E, R_E, MU_E},
        {2500, 70, 200, -45, 150, 2000, -P_E, R_E, MU_E},
        {3000, 30, 315, 30, 10, 0, 20000, R_E, MU_E},
        {500, 85, 45, -89, -179, 0, P_E, R_E, MU_E},
        {6000, 60, 180, 89, 60, 0, P_E, R_E, MU_E},
        {1500, 15, 0, -60, -30, 1e4, P_E, R_E, MU_E},
        {3000, 40, 160, -20, 60, 0, P_MARS, R_MARS, MU_MARS},
        {1000, 89, 33.3, 75, -150, 0, -P_MARS, R_MARS, MU_MARS},
    };
    for (int mi = 0; mi < 2; mi++) {
        enum integrate_method m = mi ? INTEGRATE_VERLET : INTEGRATE_RK4;
        double dt = mi ? 0.01 : 0.1;
        for (size_t i = 0; i < N(cases); i++) {
            const double *c = cases[i];
            struct planet_params p = params(c[0], c[1], c[2], c[3], c[4], c[5], c[6], dt, m);
            p.R = c[7];
            p.GM = c[8];
            char d[512];
            describe(d, sizeof d, &p);
            struct ref o = ref_solve(&p);
            CHECK(o.lands, "reference lands: %s", d);
            struct planet_result r;
            if (run(&p, &r) != 0) {
                CHECK(0, "planet_run: %s", d);
                continue;
            }
            CHECK(r.fate == PLANET_LANDS, "fate %d, want LANDS: %s", r.fate, d);
            double eT = relerr(r.T, o.T, 0);
            double ea = ang_err(r.lat_land, r.lon_land, o.lat, o.lon);
            double eD = relerr(r.downrange, o.downrange, 1e4);
            note(mi ? W_ROT_T_V : W_ROT_T, eT);
            note(mi ? W_ROT_ANG_V : W_ROT_ANG, ea);
            if (!mi)
                note(W_ROT_D, eD);
            CHECK(eT <= 1e-7, "T = %.15g, reference %.15g (rel %.3g): %s", r.T, o.T, eT, d);
            /* 1e-9 rad = 6 mm on Earth: tighter than 1e-7 relative of any
             * latitude or longitude but a few */
            CHECK(ea <= 1e-9 || ea <= 1e-7 * fmax(fabs(o.lat), fabs(o.lon)),
                  "lat/lon = %.15g/%.15g deg, reference %.15g/%.15g (%.3g rad): %s",
                  r.lat_land / DEG, r.lon_land / DEG, o.lat / DEG, o.lon / DEG, ea, d);
            CHECK(eD <= 1e-7, "downrange = %.15g, reference %.15g (rel %.3g): %s", r.downrange,
                  o.downrange, eD, d);
            double ep = path_vs_kepler(&r, &o);
            CHECK(ep <= (mi ? 1e-8 : 1e-10), "inertial path off the Kepler arc by %.3g: %s", ep,
                  d);
            CHECK(path_consistency(&p, &r, o.r0) == 0, "fixed/altitude/ground arrays: %s", d);
            /* the last fixed sample is the landing, as lat/lon say */
            if (r.path.n) {
                struct vec3 f = r.path.fixed[r.path.n - 1];
                double la = atan2(f.z, hypot(f.x, f.y)), lo = atan2(f.y, f.x);
                CHECK(ang_err(la, lo, r.lat_land, r.lon_land) < 1e-12,
                      "last fixed sample vs lat/lon_land: %s", d);
            }
            double span;
            enum planet_fate pf = planet_predict(&p, &span);
            double es = relerr(span, o.T, 0);
            note(W_PREDICT, es);
            CHECK(pf == PLANET_LANDS && es <= 1e-9, "predict: fate %d span %.15g, T %.15g: %s",
                  pf, span, o.T, d);
            planet_free(&r);
        }
    }
}

/* ---- 4. the vertical shot, and east against west ------------------------ */

static void test_vertical(void)
{
    /* Rotating frame, launch straight up at u along the local radial:
     *  - Coriolis -2 omega x v with v = u_z up: -2 omega cos(lat) v_z east,
     *    integrated over the flight up and down (v_z = u - g t,
     *    T = 2u/g): x_east = -(4/3) omega cos(lat) u^3 / g^2 (west);
     *  - centrifugal omega^2 R cos(lat) away from the axis, whose local
     *    north component is -omega^2 R sin(lat) cos(lat) (toward the
     *    equator), constant over the flight: x_north = -(1/2) omega^2 R
     *    sin(lat) cos(lat) T^2 = -2 omega^2 R sin(lat) cos(lat) u^2 / g^2,
     *    about -3.0 m at 60 N for u = 100 m/s. Its vertical component makes
     *    g = g0 - omega^2 R cos^2(lat) there (0.35 % at the equator).
     * The formulas are first order in omega (east) / omega^2 (north) and
     * flat; the neglected terms are u^2/(g R) ~ 2e-4, the second-order
     * Coriolis ~ omega u / g ~ 1e-3: within 2 %. The exact value is the
     * reference's (the Kepler problem from v0 = v_rel + omega x r0); the
     * non-rotating landing is the launch point itself, so the offsets are
     * R cos(lat) dlon east and R dlat north to far better than 1 mm. */
    static const double lats[] = {0, 60, -60, 30, 45};
    double w = 2 * PI / P_E, u = 100, g0 = MU_E / (R_E * R_E);
    for (size_t i = 0; i < N(lats); i++)
        for (int mi = 0; mi < 2; mi++) {
            struct planet_params p = params(u, 90, 0, lats[i], 20.0 * i - 40, 0, P_E, 0.01,
                                            mi ? INTEGRATE_VERLET : INTEGRATE_RK4);
            char d[512];
            describe(d, sizeof d, &p);
            struct planet_result r;
            if (run(&p, &r) != 0) {
                CHECK(0, "planet_run: %s", d);
                continue;
            }
            double cl = cos(p.lat), sl = sin(p.lat);
            double east_f = -(4.0 / 3) * w * cl * u * u * u / (g0 * g0);
            double gv = g0 - w * w * R_E * cl * cl;
            double north_f = -2 * w * w * R_E * sl * cl * u * u / (gv * gv);
            struct ref o = ref_solve(&p);
            double east_r = R_E * cl * wrap(o.lon - p.lon), north_r = R_E * (o.lat - p.lat);
            double ee = relerr(r.east_offset, east_f, 0);
            note(W_VERT_E, ee);
            CHECK(r.east_offset < 0, "east_offset %g not west: %s", r.east_offset, d);
            CHECK(ee <= 0.02, "east_offset = %.6g m, formula %.6g (rel %.3g): %s", r.east_offset,
                  east_f, ee, d);
            if (fabs(sl) > 0.1) {
                double en = relerr(r.north_offset, north_f, 0);
                note(W_VERT_N, en);
                CHECK(en <= 0.02, "north_offset = %.6g m, formula %.6g (rel %.3g): %s",
                      r.north_offset, north_f, en, d);
            } else {
                CHECK(fabs(r.north_offset) < 1e-3, "north_offset %g at the equator: %s",
                      r.north_offset, d);
            }
            /* exact: against the reference, to 1 mm */
            double ex = fmax(fabs(r.east_offset - east_r), fabs(r.north_offset - north_r));
            note(W_VERT_REF, ex);
            CHECK(ex <= 1e-3, "offsets %.9g/%.9g m, reference %.9g/%.9g: %s", r.east_offset,
                  r.north_offset, east_r, north_r, d);
            /* the same shot on a planet that does not turn lands where it left */
            struct planet_params q = p;
            q.period = 0;
            struct planet_result s;
            if (run(&q, &s) == 0) {
                double back = R_E * ang_err(s.lat_land, s.lon_land, p.lat, p.lon);
                CHECK(back < 1e-3, "non-rotating vertical shot lands %g m away: %s", back, d);
                /* and its T is the Kepler one; the turning planet's
                 * centrifugal term lowers the vertical g to g0 - w^2 R cos^2
                 * lat, so that T is longer by g0 / (that) to ~1e-3 of the
                 * effect */
                struct ref oq = ref_solve(&q);
                CHECK(relerr(s.T, oq.T, 0) <= 1e-7, "non-rotating T %.15g, Kepler %.15g: %s",
                      s.T, oq.T, d);
                double ratio = r.T / s.T, want = g0 / gv;
                CHECK(fabs(ratio - want) <= 1e-3 * (want - 1) + 1e-6,
                      "T rotating / not = %.9g, g0 / (g0 - w^2 R cos^2 lat) = %.9g: %s", ratio,
                      want, d);
                planet_free(&s);
            }
            planet_free(&r);
        }
    /* lat 60: the west offset is cos 60 of the equator's */
    {
        struct planet_params p0 = params(u, 90, 0, 0, 0, 0, P_E, 0.01, INTEGRATE_RK4);
        struct planet_params p6 = params(u, 90, 0, 60, 0, 0, P_E, 0.01, INTEGRATE_RK4);
        struct planet_result a, b;
        if (run(&p0, &a) == 0 && run(&p6, &b) == 0) {
            double ratio = b.east_offset / a.east_offset;
            CHECK(fabs(ratio - 0.5) <= 0.01, "east offset 60N / equator = %.6g, want cos 60",
                  ratio);
            CHECK(fabs(a.east_offset + 1.0) < 0.05, "equator west offset %.6g m, about 1.0",
                  a.east_offset);
            CHECK(fabs(b.north_offset + 3.0) < 0.1, "60N north offset %.6g m, about -3",
                  b.north_offset);
            planet_free(&a);
            planet_free(&b);
        }
    }

    /* East lands farther than west on a prograde planet, and the reverse on
     * a retrograde one; both match the reference. */
    static const double ew[][4] = {
        /* u, theta, lat, period */
        {4000, 45, 51.5, P_E}, {1000, 45, 0, P_E}, {300, 30, -40, P_E}, {6000, 20, 10, P_E},
        {4000, 45, 51.5, -P_E},
    };
    for (size_t i = 0; i < N(ew); i++) {
        struct planet_params pe = params(ew[i][0], ew[i][1], 90, ew[i][2], 0, 0, ew[i][3], 0.1,
                                         INTEGRATE_RK4);
        struct planet_params pw = pe;
        pw.azimuth = 270 * DEG;
        char d[512];
        describe(d, sizeof d, &pe);
        struct planet_result a, b;
        if (run(&pe, &a) != 0 || run(&pw, &b) != 0) {
            CHECK(0, "planet_run: %s", d);
            continue;
        }
        struct ref re = ref_solve(&pe), rw = ref_solve(&pw);
        int prograde = pe.period > 0;
        CHECK(prograde ? a.downrange > b.downrange : a.downrange < b.downrange,
              "east %.9g m vs west %.9g m: %s", a.downrange, b.downrange, d);
        CHECK(prograde == (re.downrange > rw.downrange), "reference east/west order: %s", d);
        CHECK(relerr(a.downrange, re.downrange, 1) <= 1e-7 &&
                  relerr(b.downrange, rw.downrange, 1) <= 1e-7,
              "east %.12g (ref %.12g), west %.12g (ref %.12g): %s", a.downrange, re.downrange,
              b.downrange, rw.downrange, d);
        planet_free(&a);
        planet_free(&b);
    }
}

/* ---- 5. the landing is on the surface, whatever dt ---------------------- */

static void test_surface(void)
{
    /* |landing| = R to 1 mm at dt = 0.01, 0.1, 1 s, both methods, and the
     * landing point against the exact one: RK4's error ~ (n dt)^4 per unit
     * of n T (n = sqrt(GM/R^3) = 1.2e-3 1/s: 2e-12 at dt = 1, nothing on
     * the surface): tolerance 1e-9 rad (6 mm). Verlet is second order: its
     * phase error is ~ (n dt)^2 n T / 2 (1.3e-6 rad measured at dt = 1 s for
     * n T = 1.65, 1.3e-8 at 0.1: exactly dt^2): tolerance
     * (n dt)^2 max(1, n T) + 1e-9 rad, T to that relative (+ 1e-7). The
     * three dt agree to the sum of their tolerances. The u = 10, theta = 5
     * case flies 0.18 s: inside the first step at dt = 1 s. */
    static const double cases[][7] = {
        {4000, 45, 90, 51.5, 0, 0, P_E},
        {7000, 10, 123.4, -35, 20, 0, P_E},
        {100, 90, 0, 0, 0, 0, P_E},
        {1500, 60, 250, 80, -100, 3000, -P_E},
        {10, 30, 0, 0, 0, 0, P_E},
        {10, 5, 45, 40, 0, 0, P_E},
    };
    static const double dts[] = {0.01, 0.1, 1};
    for (size_t i = 0; i < N(cases); i++)
        for (int mi = 0; mi < 2; mi++) {
            const double *c = cases[i];
            double lat[3], lon[3], tols[3] = {0, 0, 0};
            struct ref o;
            for (size_t k = 0; k < N(dts); k++) {
                struct planet_params p = params(c[0], c[1], c[2], c[3], c[4], c[5], c[6],
                                                dts[k], mi ? INTEGRATE_VERLET : INTEGRATE_RK4);
                char d[512];
                describe(d, sizeof d, &p);
                o = ref_solve(&p);
                struct planet_result r;
                lat[k] = lon[k] = NAN;
                if (run(&p, &r) != 0) {
                    CHECK(0, "planet_run: %s", d);
                    continue;
                }
                CHECK(r.fate == PLANET_LANDS && r.path.n > 0, "lands: %s", d);
                if (r.path.n == 0)
                    continue;
                double es = fabs(norm(r.path.inertial[r.path.n - 1]) - p.R);
                double ef = fabs(norm(r.path.fixed[r.path.n - 1]) - p.R);
                note(W_SURF, fmax(es, ef));
                CHECK(es <= 1e-3 && ef <= 1e-3,
                      "landing |r| - R = %.3g m (inertial), %.3g m (fixed): %s", es, ef, d);
                double nn = sqrt(p.GM / (p.R * p.R * p.R)), ndt2 = nn * dts[k] * nn * dts[k];
                double tol = mi ? ndt2 * fmax(1, nn * o.T) + 1e-9 : 1e-9;
                tols[k] = tol;
                double ea = ang_err(r.lat_land, r.lon_land, o.lat, o.lon);
                if (o.T < p.dt) {
                    note(W_FIRST_ANG, ea);
                    note(W_FIRST_T, relerr(r.T, o.T, 0));
                } else
                    note(mi ? W_DT_VERLET : W_DT_RK4, ea);
                CHECK(ea <= tol, "landing %.12g/%.12g deg, exact %.12g/%.12g (%.3g rad > %.3g): %s",
                      r.lat_land / DEG, r.lon_land / DEG, o.lat / DEG, o.lon / DEG, ea, tol, d);
                double tolT = ((mi ? ndt2 * fmax(1, nn * o.T) : 0) + 1e-7) * o.T;
                CHECK(r.T > 0 && fabs(r.T - o.T) <= tolT, "T = %.12g, exact %.12g: %s", r.T,
                      o.T, d);
                lat[k] = r.lat_land;
                lon[k] = r.lon_land;
                planet_free(&r);
            }
            for (size_t k = 1; k < N(dts); k++)
                CHECK(ang_err(lat[k], lon[k], lat[0], lon[0]) <= tols[k] + tols[0],
                      "dt %g vs %g (%s): %.3g rad apart (case %zu)", dts[k], dts[0],
                      mi ? "verlet" : "rk4", ang_err(lat[k], lon[k], lat[0], lon[0]), i);
        }
}

/* ---- 6. fates ------------------------------------------------------------ */

static void expect_no_landing(const struct planet_result *r, const struct planet_params *p,
                              const char *d)
{
    CHECK(isnan(r->lat_land) && isnan(r->lon_land), "lat/lon_land %g/%g, want NaN: %s",
          r->lat_land, r->lon_land, d);
    CHECK(r->path.n > 1 && r->path.t[r->path.n - 1] == r->T,
          "path ends at T = %.12g (last t %.12g): %s", r->T,
          r->path.n ? r->path.t[r->path.n - 1] : NAN, d);
    (void)p;
}

static void test_fates(void)
{
    double v_esc = sqrt(2 * MU_E / R_E);
    /* above escape speed (in the inertial frame): ESCAPES, drawn to t_max */
    static const double esc[][7] = {
        /* u, theta, az, lat, h, period, t_max */
        {12000, 90, 0, 0, 0, 0, 3000},       {11300, 45, 90, 51.5, 0, P_E, 2000},
        {20000, 10, 200, -30, 1e5, -P_E, 1000}, {11186.2, 60, 0, 89, 0, 0, 500},
    };
    for (size_t i = 0; i < N(esc); i++) {
        struct planet_params p =
            params(esc[i][0], esc[i][1], esc[i][2], esc[i][3], 0, esc[i][4], esc[i][5], 0.1,
                   i % 2 ? INTEGRATE_VERLET : INTEGRATE_RK4);
        p.t_max = esc[i][6];
        char d[512];
        describe(d, sizeof d, &p);
        struct ref o = ref_solve(&p);
        CHECK(o.E >= 0, "reference: escape case %zu is unbound (E = %g)", i, o.E);
        struct planet_result r;
        if (run(&p, &r) != 0) {
            CHECK(0, "planet_run: %s", d);
            continue;
        }
        CHECK(r.fate == PLANET_ESCAPES, "fate %d, want ESCAPES: %s", r.fate, d);
        CHECK(r.T == p.t_max, "T = %.12g, want t_max %.12g: %s", r.T, p.t_max, d);
        expect_no_landing(&r, &p, d);
        double span;
        CHECK(planet_predict(&p, &span) == PLANET_ESCAPES && span == p.t_max,
              "predict: span %g: %s", span, d);
        planet_free(&r);
    }
    CHECK(11186.2 > v_esc, "the last escape case is above v_esc = %.6f", v_esc);

    /* horizontal from h = 1000 m at circular speed or a bit more: ORBITS */
    static const double orb[][4] = {
        /* factor on the inertial circular speed, azimuth, lat, period */
        {1.0, 90, 0, 0},    {1.0, 0, 45, 0},     {1.02, 123, -30, 0},
        {1.05, 90, 0, P_E}, {1.0, 90, 28.5, P_E}, {1.1, 270, -10, -P_E},
    };
    for (size_t i = 0; i < N(orb); i++) {
        double r0 = R_E + 1000, vc = sqrt(MU_E / r0);
        double lat = orb[i][2] * DEG, az = orb[i][1] * DEG;
        double w = ref_omega(orb[i][3]);
        /* ground-relative speed that gives factor * vc inertially: the
         * surface moves east at w r0 cos(lat); along the azimuth its
         * component is w r0 cos(lat) sin(az), and across it nothing when
         * az is 90/270; for other azimuths the rotation case is not used */
        double u = orb[i][0] * vc - w * r0 * cos(lat) * sin(az);
        struct planet_params p = params(u, 0, orb[i][1], orb[i][2], 30, 1000, orb[i][3], 1,
                                        i % 2 ? INTEGRATE_VERLET : INTEGRATE_RK4);
        char d[512];
        describe(d, sizeof d, &p);
        struct ref o = ref_solve(&p);
        double rp = o.k.a * (1 - sqrt(o.k.e2)), P = 2 * PI / o.k.n;
        CHECK(o.bound && rp > R_E, "reference: orbit case %zu periapsis %.9g", i, rp);
        struct planet_result r;
        if (run(&p, &r) != 0) {
            CHECK(0, "planet_run: %s", d);
            continue;
        }
        CHECK(r.fate == PLANET_ORBITS, "fate %d, want ORBITS: %s", r.fate, d);
        expect_no_landing(&r, &p, d);
        /* one revolution drawn: the path closes on itself */
        CHECK(fabs(r.T - P) <= p.dt + 1e-9 * P, "T = %.12g, orbital period %.12g: %s", r.T, P, d);
        if (r.path.n) {
            double close = norm(sub(r.path.inertial[r.path.n - 1], o.r0)) / r0;
            note(W_ORBIT_CLOSE, close);
            CHECK(close <= (i % 2 ? 1e-5 : 1e-8), "orbit does not close: %.3g: %s", close, d);
        }
        planet_free(&r);
    }
    /* just below circular speed the periapsis is under the surface: lands */
    {
        double r0 = R_E + 1000, vc = sqrt(MU_E / r0);
        struct planet_params p = params(0.99 * vc, 0, 90, 0, 0, 1000, 0, 0.1, INTEGRATE_RK4);
        char d[512];
        describe(d, sizeof d, &p);
        struct ref o = ref_solve(&p);
        struct planet_result r;
        if (run(&p, &r) == 0) {
            CHECK(r.fate == PLANET_LANDS, "fate %d, want LANDS: %s", r.fate, d);
            CHECK(relerr(r.T, o.T, 0) <= 1e-7, "T %.12g vs %.12g: %s", r.T, o.T, d);
            CHECK(fabs(r.y_max - 1000) <= 1e-6, "y_max %.12g, want h: %s", r.y_max, d);
            planet_free(&r);
        }
    }
    /* a long bound flight (0.95 v_esc straight up: ~16 h) lands on time */
    {
        struct planet_params p = params(0.95 * v_esc, 90, 0, 0, 0, 0, 0, 1, INTEGRATE_RK4);
        char d[512];
        describe(d, sizeof d, &p);
        struct ref o = ref_solve(&p);
        struct planet_result r;
        if (run(&p, &r) == 0) {
            CHECK(r.fate == PLANET_LANDS, "fate %d: %s", r.fate, d);
            CHECK(relerr(r.T, o.T, 0) <= 1e-7, "T %.12g vs Kepler %.12g: %s", r.T, o.T, d);
            CHECK(relerr(r.y_max, o.y_max, 0) <= 1e-7, "y_max %.12g vs %.12g: %s", r.y_max,
                  o.y_max, d);
            planet_free(&r);
        }
    }
    /* short t_max: T_MAX, T = t_max, the end where Kepler puts it */
    static const double tm[][3] = {{10, 0.1, 0}, {10.05, 0.1, 0}, {123.4, 1, 1}, {0.5, 0.01, 1}};
    for (size_t i = 0; i < N(tm); i++) {
        struct planet_params p = params(4000, 45, 90, 51.5, 0, 0, i < 2 ? 0 : P_E, tm[i][1],
                                        tm[i][2] ? INTEGRATE_VERLET : INTEGRATE_RK4);
        p.t_max = tm[i][0];
        char d[512];
        describe(d, sizeof d, &p);
        struct ref o = ref_solve(&p);
        struct planet_result r;
        if (run(&p, &r) != 0) {
            CHECK(0, "planet_run: %s", d);
            continue;
        }
        CHECK(r.fate == PLANET_T_MAX, "fate %d, want T_MAX: %s", r.fate, d);
        CHECK(r.T == p.t_max, "T = %.12g, want %.12g: %s", r.T, p.t_max, d);
        expect_no_landing(&r, &p, d);
        if (r.path.n) {
            struct vec3 k = kep_at(&o.k, p.t_max);
            double e = norm(sub(r.path.inertial[r.path.n - 1], k)) / norm(k);
            /* RK4: exact to rounding; Verlet: (n dt)^2 max(1, n t) as above */
            double nn = sqrt(MU_E / (R_E * R_E * R_E)), ndt = nn * p.dt;
            double tol = tm[i][2] ? ndt * ndt * fmax(1, nn * p.t_max) : 1e-12;
            CHECK(e <= tol, "end at t_max off Kepler by %.3g: %s", e, d);
        }
        double span;
        /* a landing later than t_max: predicted as T_MAX (or LANDS), run to t_max */
        enum planet_fate pf = planet_predict(&p, &span);
        CHECK((pf == PLANET_T_MAX || pf == PLANET_LANDS) && span == p.t_max,
              "predict: fate %d span %.12g: %s", pf, span, d);
        planet_free(&r);
    }
    /* just under escape speed: bound, but the flight is far longer than
     * t_max (~1e7 s): T_MAX */
    {
        struct planet_params p = params(0.999 * v_esc, 90, 0, 0, 0, 0, 0, 1, INTEGRATE_RK4);
        p.t_max = 20000;
        struct planet_result r;
        if (run(&p, &r) == 0) {
            CHECK(r.fate == PLANET_T_MAX, "0.999 v_esc: fate %d, want T_MAX", r.fate);
            CHECK(r.T == p.t_max, "0.999 v_esc: T %.12g", r.T);
            planet_free(&r);
        }
    }
}

int main(void)
{
    test_reference_self();
    test_api_basics();
    test_kepler();
    test_flat_limit();
    test_rotating();
    test_vertical();
    test_surface();
    test_fates();
    for (size_t i = 0; i < N(worst); i++)
        if (worst_seen[i])
            printf("  worst %-52s %.3g\n", worst_name[i], worst[i]);
    return check_report("planet");
}
