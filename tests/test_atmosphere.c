/* The task 10 model (atmosphere) against the docs/tasks.md physics, computed
 * here independently of src/model/atmosphere.c.
 *
 * The reference integrates x' = vx, y' = vy, vx' = -k(y) v vx,
 * vy' = -g(y) - k(y) v vy, k(y) = cd rho(y) A / (2 m), with classical RK4
 * at a fixed step far finer than the model's, and finds the landing (y = 0
 * going down) and the apogee (vy = 0) by bisection on partial RK4 steps
 * from the start of the step that contains them. Its densities are its own:
 * rho0 exp(-y/H) with H = R T0 / (M g), and a U.S. Standard Atmosphere 1976
 * written here from the standard's defining constants (and itself checked
 * against the standard's tables below). It shares no code with the model.
 *
 * The ISA checks use the 1976 standard's TABULATED densities, not a formula:
 *  - Table I (geometric altitude, metric units) every 5 km, 0..85 km, as
 *    reproduced in the COESA.jl test suite (github.com/danielmatz/COESA.jl,
 *    test/runtests.jl: 5, 15, 25, 40, 50, 60, 75, 85 km) and in a 5-km
 *    density table of the standard (0..1000 km) found in public code; the
 *    two agree to the last digit where they overlap;
 *  - the standard's table of layer bases (geopotential H = 11, 20, 32, 47,
 *    51, 71 km at geometric Z = 11.019, 20.063, 32.162, 47.350, 51.413,
 *    71.802 km), as reproduced in poliastro's coesa76 documentation
 *    (docs.poliastro.space, poliastro.earth.atmosphere.coesa76), and
 *    6.958e-6 at 86 km (checked 1 cm below: at exactly 86 km the standard
 *    still tabulates it, "above 86 km" is where rho = 0).
 *
 * docs/tasks.md scales the standard by rho0 / rho_ISA(0), so that rho(0) is
 * rho0 itself (the standard to 7e-7 at rho0 = 1.225); the reference does that.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/atmosphere.h"
#include "model/ballistic.h"
#include "task/task.h"

#define N(a) (sizeof a / sizeof *a)

/* ---- an independent ISA (1976) from the standard's constants ---------- */

#define ISA_R0 6356766.0   /* m */
#define ISA_G0 9.80665     /* m/s^2 */
#define ISA_RSTAR 8.31432  /* J/(mol K) */
#define ISA_M0 0.0289644   /* kg/mol */

static double ref_isa(double y)
{
    static const double zb[8] = {0, 11000, 20000, 32000, 47000, 51000, 71000, 84852.0};
    static const double Lb[7] = {-6.5e-3, 0, 1.0e-3, 2.8e-3, 0, -2.8e-3, -2.0e-3};
    if (y > 86000)
        return 0;
    double z = ISA_R0 * y / (ISA_R0 + y);
    double T = 288.15, p = 101325, gmr = ISA_G0 * ISA_M0 / ISA_RSTAR;
    int b = 0;
    for (;;) {
        double top = b < 6 ? zb[b + 1] : INFINITY;
        double dz = (z < top ? z : top) - zb[b];
        if (b == 0 && z < 0)
            dz = z;
        double Tn = T + Lb[b] * dz;
        double pn = Lb[b] == 0 ? p * exp(-gmr * dz / T) : p * pow(T / Tn, gmr / Lb[b]);
        if (z < top || b == 6) {
            T = Tn;
            p = pn;
            break;
        }
        T = Tn;
        p = pn;
        b++;
    }
    return p * ISA_M0 / (ISA_RSTAR * T);
}

/* ---- the reference integrator ----------------------------------------- */

enum ref_air { AIR_NONE, AIR_CONST, AIR_ISO, AIR_ISA };

struct ref_cfg {
    double g, Rp;
    int inv_sq;
    enum ref_air air;
    double rho0, H, cd, A, m;
};

struct st {
    double x, y, vx, vy;
};

static double ref_rho(const struct ref_cfg *c, double y)
{
    switch (c->air) {
    case AIR_NONE: return 0;
    case AIR_CONST: return c->rho0;
    case AIR_ISO: return c->rho0 * exp(-y / c->H);
    case AIR_ISA: return ref_isa(y) * (c->rho0 / ref_isa(0));
    }
    return 0;
}

static struct st deriv(const struct ref_cfg *c, struct st s)
{
    double k = c->cd * ref_rho(c, s.y) * c->A / (2 * c->m);
    double v = hypot(s.vx, s.vy);
    double g = c->inv_sq ? c->g * c->Rp * c->Rp / ((c->Rp + s.y) * (c->Rp + s.y)) : c->g;
    struct st d = {s.vx, s.vy, -k * v * s.vx, -g - k * v * s.vy};
    return d;
}

static struct st axpy(struct st s, double h, struct st d)
{
    struct st r = {s.x + h * d.x, s.y + h * d.y, s.vx + h * d.vx, s.vy + h * d.vy};
    return r;
}

static struct st rk4(const struct ref_cfg *c, struct st s, double h)
{
    struct st k1 = deriv(c, s);
    struct st k2 = deriv(c, axpy(s, h / 2, k1));
    struct st k3 = deriv(c, axpy(s, h / 2, k2));
    struct st k4 = deriv(c, axpy(s, h, k3));
    struct st r = {
        s.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
        s.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
        s.vx + h / 6 * (k1.vx + 2 * k2.vx + 2 * k3.vx + k4.vx),
        s.vy + h / 6 * (k1.vy + 2 * k2.vy + 2 * k3.vy + k4.vy),
    };
    return r;
}

/* The zero of y (which = 0) or vy (1) inside [0, h] from s. */
static double bisect(const struct ref_cfg *c, struct st s, double h, int which)
{
    double lo = 0, hi = h;
    for (int i = 0; i < 200 && hi - lo > 1e-16 * h; i++) {
        double mid = (lo + hi) / 2;
        struct st m = rk4(c, s, mid);
        double f = which == 0 ? m.y : m.vy;
        if (f > 0)
            lo = mid;
        else
            hi = mid;
    }
    return (lo + hi) / 2;
}

struct ref_out {
    double R, T, ya;
};

static struct ref_out ref_fly(const struct ref_cfg *c, double u, double theta_deg, double h0,
                              double dt)
{
    double th = theta_deg * acos(-1.0) / 180;
    struct st s = {0, h0, u * cos(th), u * sin(th)};
    struct ref_out o = {NAN, NAN, h0};
    double t = 0;
    int apogee_done = s.vy <= 0;
    for (long i = 0; i < 50000000; i++) {
        struct st n = rk4(c, s, dt);
        if (!apogee_done && n.vy <= 0) {
            o.ya = rk4(c, s, bisect(c, s, dt, 1)).y;
            apogee_done = 1;
        }
        if (n.y <= 0 && n.vy < 0) {
            double tl = bisect(c, s, dt, 0);
            o.R = rk4(c, s, tl).x;
            o.T = t + tl;
            return o;
        }
        s = n;
        t += dt;
    }
    return o;
}

/* ---- the model -------------------------------------------------------- */

static struct atmosphere_params defaults(enum atmosphere_model model, enum integrate_method method)
{
    struct atmosphere_params p = {
        .launch = {300, ballistic_deg2rad(45), 0, 9.81},
        .cd = 0.5, .A = 0.01, .m = 10,
        .rho0 = 1.225, .T0 = 288.15, .R_planet = 6.371e6,
        .model = model, .gravity = ATMOSPHERE_G_UNIFORM,
        .dt = 0.01, .method = method, .rtol = 1e-9,
    };
    return p;
}

static struct ref_cfg cfg_of(const struct atmosphere_params *p, enum ref_air air)
{
    struct ref_cfg c = {
        p->launch.g, p->R_planet, p->gravity == ATMOSPHERE_G_INVERSE_SQUARE, air, p->rho0,
        8.314462618 * p->T0 / (0.0289644 * p->launch.g), p->cd, p->A, p->m,
    };
    if (air == AIR_ISO && p->model == ATMOSPHERE_ISA)
        c.air = AIR_ISA;
    return c;
}

static int run(const struct atmosphere_params *p, struct atmosphere_result *r)
{
    struct ap_err err = {{0}};
    int rc = atmosphere_run(p, r, &err);
    if (rc != 0)
        fprintf(stderr, "atmosphere_run: %s\n", err.msg);
    return rc;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

static const char *mname(enum atmosphere_model m)
{
    return m == ATMOSPHERE_ISA ? "isa" : "isothermal";
}

/* 1. A vanishing atmosphere: all three flights are the drag-free one. */
static void check_vacuum(void)
{
    for (int model = 0; model < 2; model++)
        for (int meth = 0; meth < 2; meth++) {
            struct atmosphere_params p = defaults(model, meth);
            p.rho0 = 1e-12;
            struct atmosphere_result r;
            if (run(&p, &r) != 0) {
                CHECK(0, "vacuum run failed");
                continue;
            }
            double e1 = rel(r.R_const, r.R_free), e2 = rel(r.R_alt, r.R_free);
            printf("1. rho0=1e-12 %s %s: |R_const/R_free-1| = %.2e, |R_alt/R_free-1| = %.2e\n",
                   mname(model), meth ? "rk4" : "verlet", e1, e2);
            CHECK(e1 <= 1e-9, "R_const %.17g vs R_free %.17g", r.R_const, r.R_free);
            CHECK(e2 <= 1e-9, "R_alt %.17g vs R_free %.17g", r.R_alt, r.R_free);
            /* and R_free is the closed form */
            CHECK(rel(r.R_free, ballistic_range(&p.launch)) <= 1e-9, "R_free %.17g vs %.17g",
                  r.R_free, ballistic_range(&p.launch));
            atmosphere_free(&r);
        }
}

/* 2. An isothermal atmosphere of huge scale height is the constant one. */
static void check_huge_H(void)
{
    for (int meth = 0; meth < 2; meth++) {
        struct atmosphere_params p = defaults(ATMOSPHERE_ISOTHERMAL, meth);
        p.T0 = 1e9;
        struct atmosphere_result r;
        if (run(&p, &r) != 0) {
            CHECK(0, "huge-H run failed");
            continue;
        }
        double e = rel(r.R_alt, r.R_const);
        printf("2. T0=1e9 (H=%.3g m) %s: |R_alt/R_const-1| = %.2e\n", r.H,
               meth ? "rk4" : "verlet", e);
        CHECK(e <= 1e-7, "R_alt %.17g vs R_const %.17g", r.R_alt, r.R_const);
        CHECK(r.R_alt >= r.R_const, "R_alt below R_const");
        atmosphere_free(&r);
    }
}

/* 3. Order of convergence and agreement with the reference. */
static double R_alt_at(struct atmosphere_params p, double dt)
{
    p.dt = dt;
    struct atmosphere_result r;
    if (run(&p, &r) != 0)
        return NAN;
    double R = r.R_alt;
    atmosphere_free(&r);
    return R;
}

static void check_convergence(void)
{
    for (int model = 0; model < 2; model++)
        for (int meth = 0; meth < 2; meth++) {
            struct atmosphere_params p = defaults(model, meth);
            /* RK4 at dt = 0.01 is already at rounding level; measure its
             * order on coarser steps (all below the drag stability limit
             * k v dt <= 0.1, so no step is shortened). */
            double dt0 = meth == INTEGRATE_RK4 ? 0.8 : 0.04;
            double R[4];
            for (int i = 0; i < 4; i++)
                R[i] = R_alt_at(p, dt0 / (1 << i));
            double q1 = (R[0] - R[1]) / (R[1] - R[2]), q2 = (R[1] - R[2]) / (R[2] - R[3]);
            double lo = meth == INTEGRATE_RK4 ? 13 : 3.5, hi = meth == INTEGRATE_RK4 ? 19 : 4.5;
            printf("3. order %s %s: dt %g..%g R_alt %.10f %.10f %.10f %.10f, ratios %.4f %.4f\n",
                   mname(model), meth ? "rk4" : "verlet", dt0, dt0 / 8, R[0], R[1], R[2], R[3],
                   q1, q2);
            CHECK(q1 >= lo && q1 <= hi, "ratio %g not in [%g, %g]", q1, lo, hi);
            CHECK(q2 >= lo && q2 <= hi, "ratio %g not in [%g, %g]", q2, lo, hi);
        }
    for (int model = 0; model < 2; model++) {
        struct atmosphere_params p = defaults(model, INTEGRATE_RK4);
        struct atmosphere_result r;
        if (run(&p, &r) != 0) {
            CHECK(0, "rk4 run failed");
            continue;
        }
        struct ref_cfg ca = cfg_of(&p, AIR_ISO), cc = cfg_of(&p, AIR_CONST);
        struct ref_out a = ref_fly(&ca, 300, 45, 0, 1e-3);
        struct ref_out a2 = ref_fly(&ca, 300, 45, 0, 2e-3);
        struct ref_out c = ref_fly(&cc, 300, 45, 0, 1e-3);
        printf("3. rk4 dt=0.01 %s: R_alt %.10f ref %.10f (ref self-check %.1e) rel %.2e; "
               "T_alt rel %.2e; y_apogee_alt rel %.2e; R_const rel %.2e; T_const rel %.2e\n",
               mname(model), r.R_alt, a.R, rel(a2.R, a.R), rel(r.R_alt, a.R), rel(r.T_alt, a.T),
               rel(r.y_apogee_alt, a.ya), rel(r.R_const, c.R), rel(r.T_const, c.T));
        CHECK(rel(r.R_alt, a.R) <= 1e-6, "R_alt %.17g vs ref %.17g", r.R_alt, a.R);
        CHECK(rel(r.T_alt, a.T) <= 1e-6, "T_alt %.17g vs ref %.17g", r.T_alt, a.T);
        CHECK(rel(r.y_apogee_alt, a.ya) <= 1e-6, "y_apogee_alt %.17g vs ref %.17g",
              r.y_apogee_alt, a.ya);
        CHECK(rel(r.R_const, c.R) <= 1e-6, "R_const %.17g vs ref %.17g", r.R_const, c.R);
        CHECK(rel(r.T_const, c.T) <= 1e-6, "T_const %.17g vs ref %.17g", r.T_const, c.T);
        CHECK(rel(r.y_apogee_const, c.ya) <= 1e-6, "y_apogee_const %.17g vs ref %.17g",
              r.y_apogee_const, c.ya);
        atmosphere_free(&r);
    }
}

/* 4. The ISA against the standard's tables. */
static void check_isa_table(void)
{
    /* Table I, geometric altitude, every 5 km (kg/m^3). */
    static const double table5[18] = {
        1.2250e+00, 7.3643e-01, 4.1351e-01, 1.9476e-01, 8.8910e-02, 4.0084e-02,
        1.8410e-02, 8.4634e-03, 3.9957e-03, 1.9663e-03, 1.0269e-03, 5.6810e-04,
        3.0968e-04, 1.6321e-04, 8.2829e-05, 3.9921e-05, 1.8458e-05, 8.2195e-06,
    };
    /* The layer bases: geopotential H (m) and the tabulated density there;
     * the geometric height is Z = r0 H / (r0 - H). Last: Z = 86 km. */
    static const double Hb[] = {11000, 20000, 32000, 47000, 51000, 71000, 84852};
    static const double rb[] = {3.6392e-1, 8.8035e-2, 1.3225e-2, 1.4275e-3,
                                8.6160e-4, 6.4211e-5, 6.958e-6};
    double worst = 0, worst_ref = 0;
    for (size_t i = 0; i < N(table5); i++) {
        double y = 5000.0 * i, d = atmosphere_isa_density(y);
        double e = rel(d, table5[i]), eref = rel(ref_isa(y), table5[i]);
        worst = fmax(worst, e);
        worst_ref = fmax(worst_ref, eref);
        CHECK(e <= 1e-3, "isa at %g m: %.6e vs table %.5e (%.2e)", y, d, table5[i], e);
        CHECK(eref <= 1e-3, "reference isa at %g m: %.6e vs %.5e", y, ref_isa(y), table5[i]);
    }
    printf("4. isa vs Table I every 5 km, 0..85 km: worst rel %.2e (the test's own ISA %.2e)\n",
           worst, worst_ref);
    worst = worst_ref = 0;
    for (size_t i = 0; i < N(Hb); i++) {
        double y = ISA_R0 * Hb[i] / (ISA_R0 - Hb[i]);
        if (i == N(Hb) - 1)
            y = 86000 - 0.01; /* tabulated at 86 km (H = 84.852 km) */
        double d = atmosphere_isa_density(y);
        double e = rel(d, rb[i]), eref = rel(ref_isa(y), rb[i]);
        printf("4.   Z = %9.1f m (H = %5.0f m): %.6e vs table %.5e, rel %.2e\n", y, Hb[i], d,
               rb[i], e);
        worst = fmax(worst, e);
        worst_ref = fmax(worst_ref, eref);
        CHECK(e <= 1e-3, "isa at %g m: %.6e vs table %.5e (%.2e)", y, d, rb[i], e);
        CHECK(eref <= 1e-3, "reference isa at %g m: %.6e vs %.5e", y, ref_isa(y), rb[i]);
        /* just below and just above a boundary: no jump */
        double dm = atmosphere_isa_density(y - 1e-3), dp = atmosphere_isa_density(y + 1e-3);
        if (i < N(Hb) - 1)
            CHECK(rel(dm, d) < 1e-6 && rel(dp, d) < 1e-6, "isa jumps at %g m: %.9e %.9e %.9e",
                  y, dm, d, dp);
    }
    printf("4. isa vs the layer-base table: worst rel %.2e (the test's own ISA %.2e)\n", worst,
           worst_ref);
    /* Everywhere 0..86 km the model's ISA is the standard's equations. */
    double wf = 0;
    for (double y = 0; y < 86000; y += 25)
        wf = fmax(wf, rel(atmosphere_isa_density(y), ref_isa(y)));
    printf("4. isa vs the test's own ISA every 25 m, 0..86 km: worst rel %.2e; at 86 km - 1 mm "
           "%.5e, at 86 km %.5e\n", wf, atmosphere_isa_density(86000 - 1e-3), atmosphere_isa_density(86000));
    CHECK(wf <= 1e-6, "isa differs from the standard's equations by %.2e", wf);
    /* Above 86 km: nothing. */
    static const double above[] = {86000.001, 86001, 90000, 100000, 1e6, 1e9};
    for (size_t i = 0; i < N(above); i++)
        CHECK(atmosphere_isa_density(above[i]) == 0, "isa at %.17g m: %g", above[i],
              atmosphere_isa_density(above[i]));
    /* Sea level exactly, and the scaling by rho0. */
    CHECK(fabs(atmosphere_isa_density(0) - 1.225) <= 1.225 * 1e-4, "isa(0) %.17g",
          atmosphere_isa_density(0));
    struct atmosphere_params p = defaults(ATMOSPHERE_ISA, INTEGRATE_RK4);
    p.rho0 = 2.45;
    double w2 = 0;
    for (size_t i = 0; i < N(table5); i++) {
        double y = 5000.0 * i;
        double e = rel(atmosphere_density(&p, y), 2 * table5[i]);
        w2 = fmax(w2, e);
        CHECK(e <= 1e-3, "rho0=2.45 at %g m: %.6e vs 2 x table %.5e", y, atmosphere_density(&p, y),
              2 * table5[i]);
    }
    /* The scaling is rho0 / atmosphere_isa_density(0) (docs/tasks.md): rho(0) is
     * rho0 itself, the key's meaning. */
    static const double rho0s[] = {1.225, 2.45, 0.1};
    for (size_t j = 0; j < N(rho0s); j++) {
        struct atmosphere_params q = defaults(ATMOSPHERE_ISA, INTEGRATE_RK4);
        q.rho0 = rho0s[j];
        double ws = 0;
        for (double y = 0; y < 86000; y += 500)
            ws = fmax(ws, rel(atmosphere_density(&q, y),
                              rho0s[j] * atmosphere_isa_density(y) / atmosphere_isa_density(0)));
        printf("4. atmosphere_density isa rho0=%g vs rho0 x isa(y)/isa(0): worst rel %.2e\n",
               rho0s[j], ws);
        CHECK(ws <= 1e-12 && rel(atmosphere_density(&q, 0), rho0s[j]) <= 1e-15,
              "isa rho0=%g: atmosphere_density is not rho0 x isa(y) / isa(0) (off by %.3e; rho(0) = "
              "%.17g)", rho0s[j], ws, atmosphere_density(&q, 0));
    }
    CHECK(atmosphere_density(&p, 87000) == 0, "rho0=2.45 at 87 km: %g", atmosphere_density(&p, 87000));
    printf("4. atmosphere_density isa rho0=2.45 vs twice Table I: worst rel %.2e\n", w2);
    /* the isothermal density, for completeness */
    struct atmosphere_params q = defaults(ATMOSPHERE_ISOTHERMAL, INTEGRATE_RK4);
    double H = 8.314462618 * 288.15 / (0.0289644 * 9.81), wi = 0;
    for (double y = 0; y <= 1e5; y += 1000)
        wi = fmax(wi, rel(atmosphere_density(&q, y), 1.225 * exp(-y / H)));
    printf("4. isothermal density vs rho0 exp(-y/H), 0..100 km: worst rel %.2e\n", wi);
    CHECK(wi <= 1e-12, "isothermal density off by %.2e", wi);
}

/* 5. Thinner air never shortens the range. */
static void check_monotone(void)
{
    for (int model = 0; model < 2; model++)
        for (int meth = 0; meth < 2; meth++) {
            double margin = INFINITY;
            int worst = 0;
            for (int th = 5; th <= 85; th += 5) {
                struct atmosphere_params p = defaults(model, meth);
                p.launch.theta = ballistic_deg2rad(th);
                struct atmosphere_result r;
                if (run(&p, &r) != 0) {
                    CHECK(0, "run failed at theta %d", th);
                    continue;
                }
                CHECK(r.R_alt >= r.R_const, "%s theta=%d: R_alt %.17g < R_const %.17g",
                      mname(model), th, r.R_alt, r.R_const);
                CHECK(r.R_free >= r.R_alt, "%s theta=%d: R_alt %.17g > R_free %.17g",
                      mname(model), th, r.R_alt, r.R_free);
                double m = (r.R_alt - r.R_const) / r.R_const;
                if (m < margin) {
                    margin = m;
                    worst = th;
                }
                atmosphere_free(&r);
            }
            printf("5. %s %s: min (R_alt-R_const)/R_const over theta 5..85 = %.3e (theta %d)\n",
                   mname(model), meth ? "rk4" : "verlet", margin, worst);
        }
}

/* 6. Scale height; inverse-square gravity against the reference. */
static void check_H_gravity(void)
{
    double H = atmosphere_scale_height(288.15, 9.81);
    printf("6. H(288.15 K, 9.81) = %.4f m\n", H);
    CHECK(fabs(H - 8432) <= 1, "H = %.6f", H);
    CHECK(rel(H, 8.314462618 * 288.15 / (0.0289644 * 9.81)) <= 1e-12, "H = %.17g", H);
    struct atmosphere_params p = defaults(ATMOSPHERE_ISOTHERMAL, INTEGRATE_RK4);
    struct atmosphere_result r;
    if (run(&p, &r) == 0) {
        CHECK(fabs(r.H - 8432) <= 1, "result H = %.6f", r.H);
        atmosphere_free(&r);
    }
    p = defaults(ATMOSPHERE_ISA, INTEGRATE_RK4);
    if (run(&p, &r) == 0) {
        CHECK(r.H == 0, "isa result H = %g, should be 0", r.H);
        atmosphere_free(&r);
    }
    /* gravity_at */
    p.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
    static const double ys[] = {0, 1000, 1e5, 6.371e6};
    for (size_t i = 0; i < N(ys); i++) {
        double gw = 9.81 * 6.371e6 * 6.371e6 / ((6.371e6 + ys[i]) * (6.371e6 + ys[i]));
        CHECK(rel(atmosphere_gravity_at(&p, ys[i]), gw) <= 1e-14, "g(%g) = %.17g vs %.17g", ys[i],
              atmosphere_gravity_at(&p, ys[i]), gw);
    }
    p.gravity = ATMOSPHERE_G_UNIFORM;
    CHECK(atmosphere_gravity_at(&p, 1e5) == 9.81, "uniform g(1e5) = %.17g", atmosphere_gravity_at(&p, 1e5));

    /* A steep shot at 3000 m/s: no drag (rho0 tiny), then full drag. */
    for (int meth = 0; meth < 2; meth++) {
        struct atmosphere_params q = defaults(ATMOSPHERE_ISOTHERMAL, meth);
        q.launch.u = 3000;
        q.launch.theta = ballistic_deg2rad(80);
        q.rho0 = 1e-12;
        q.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
        if (run(&q, &r) != 0) {
            CHECK(0, "inverse-square run failed");
            continue;
        }
        struct ref_cfg c = cfg_of(&q, AIR_NONE);
        struct ref_out f = ref_fly(&c, 3000, 80, 0, 2e-3);
        struct ref_out f2 = ref_fly(&c, 3000, 80, 0, 4e-3);
        printf("6. inverse square u=3000 theta=80 no drag %s: R_free %.6f ref %.6f (self %.1e) "
               "rel %.2e; T_free rel %.2e; closed-form uniform R would be %.1f\n",
               meth ? "rk4" : "verlet", r.R_free, f.R, rel(f2.R, f.R), rel(r.R_free, f.R),
               rel(r.T_free, f.T), ballistic_range(&q.launch));
        CHECK(rel(r.R_free, f.R) <= 1e-6, "R_free %.17g vs ref %.17g", r.R_free, f.R);
        CHECK(rel(r.T_free, f.T) <= 1e-6, "T_free %.17g vs ref %.17g", r.T_free, f.T);
        CHECK(rel(r.R_alt, f.R) <= 1e-6, "R_alt %.17g vs ref %.17g", r.R_alt, f.R);
        atmosphere_free(&r);
    }
    for (int model = 0; model < 2; model++) {
        struct atmosphere_params q = defaults(model, INTEGRATE_RK4);
        q.launch.u = 3000;
        q.launch.theta = ballistic_deg2rad(60);
        q.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
        if (run(&q, &r) != 0) {
            CHECK(0, "inverse-square drag run failed");
            continue;
        }
        struct ref_cfg ca = cfg_of(&q, AIR_ISO), cc = cfg_of(&q, AIR_CONST);
        struct ref_out a = ref_fly(&ca, 3000, 60, 0, 1e-3);
        struct ref_out a2 = ref_fly(&ca, 3000, 60, 0, 2e-3);
        struct ref_out c = ref_fly(&cc, 3000, 60, 0, 1e-3);
        printf("6. inverse square u=3000 theta=60 %s rk4: R_alt %.6f ref %.6f (self %.1e) "
               "rel %.2e; y_apogee_alt %.1f rel %.2e; R_const rel %.2e\n",
               mname(model), r.R_alt, a.R, rel(a2.R, a.R), rel(r.R_alt, a.R), r.y_apogee_alt,
               rel(r.y_apogee_alt, a.ya), rel(r.R_const, c.R));
        CHECK(rel(r.R_alt, a.R) <= 1e-6, "R_alt %.17g vs ref %.17g", r.R_alt, a.R);
        CHECK(rel(r.y_apogee_alt, a.ya) <= 1e-6, "y_apogee_alt %.17g vs %.17g", r.y_apogee_alt,
              a.ya);
        CHECK(rel(r.R_const, c.R) <= 1e-6, "R_const %.17g vs ref %.17g", r.R_const, c.R);
        CHECK(r.R_alt >= r.R_const, "R_alt < R_const");
        atmosphere_free(&r);
    }
}

/* Extreme inputs: finite results or a clean error. */
static void check_extremes(void)
{
    static const double us[] = {0.5, 300, 3000};
    static const double dts[] = {1e-4, 0.01, 0.5};
    static const double ms[] = {0.01, 10, 1e4};
    int ok = 0, refused = 0;
    for (size_t a = 0; a < N(us); a++)
        for (size_t b = 0; b < N(dts); b++)
            for (size_t c = 0; c < N(ms); c++)
                for (int model = 0; model < 2; model++)
                    for (int meth = 0; meth < 2; meth++) {
                        /* dt = 1e-4 is slow (and refused at 3000 m/s only
                         * after a second's work): fewer combinations there. */
                        if (dts[b] == 1e-4 && (model != meth ||
                                               (us[a] == 3000 && (ms[c] != 10 || model))))
                            continue;
                        struct atmosphere_params p = defaults(model, meth);
                        p.launch.u = us[a];
                        p.dt = dts[b];
                        p.m = ms[c];
                        struct atmosphere_result r;
                        struct ap_err err = {{0}};
                        int rc = atmosphere_run(&p, &r, &err);
                        if (rc != 0) {
                            refused++;
                            CHECK(err.msg[0] != 0, "refused without a message");
                            printf("   extreme u=%g dt=%g m=%g %s %s: refused: %s\n", us[a],
                                   dts[b], ms[c], mname(model), meth ? "rk4" : "verlet",
                                   err.msg);
                            continue;
                        }
                        ok++;
                        int fin = isfinite(r.R_free) && isfinite(r.R_const) &&
                                  isfinite(r.R_alt) && isfinite(r.T_const) &&
                                  isfinite(r.T_alt) && isfinite(r.y_apogee_alt) &&
                                  isfinite(r.y_apogee_const);
                        CHECK(fin, "u=%g dt=%g m=%g: non-finite result", us[a], dts[b], ms[c]);
                        CHECK(r.R_alt > 0 && r.R_const > 0, "u=%g dt=%g m=%g: R %g %g", us[a],
                              dts[b], ms[c], r.R_alt, r.R_const);
                        /* (Only where the flight takes some steps: with dt
                         * beyond the flight time the one step's own error,
                         * percent-level, swamps the 1e-9 physical gap.) */
                        CHECK(r.alt.n < 20 || (r.R_const <= r.R_alt * (1 + 1e-9) &&
                                                 r.R_alt <= r.R_free * (1 + 1e-9)),
                              "u=%g dt=%g m=%g %s %s: R_const %.9g R_alt %.9g R_free %.9g",
                              us[a], dts[b], ms[c], mname(model), meth ? "rk4" : "verlet",
                              r.R_const, r.R_alt, r.R_free);
                        CHECK(r.alt.n >= 2 && r.alt.y[r.alt.n - 1] == 0 &&
                                  r.cnst.y[r.cnst.n - 1] == 0,
                              "u=%g dt=%g m=%g: path does not end on the ground", us[a],
                              dts[b], ms[c]);
                        int below = 0;
                        for (size_t i = 0; i < r.alt.n; i++)
                            below += r.alt.y[i] < 0 || !isfinite(r.alt.x[i]);
                        CHECK(below == 0, "u=%g dt=%g m=%g: %d bad points", us[a], dts[b],
                              ms[c], below);
                        /* Strong drag: compare with the reference too. */
                        if (us[a] >= 300 && ms[c] == 0.01 && dts[b] == 0.01 &&
                            meth == INTEGRATE_RK4) {
                            struct ref_cfg ca = cfg_of(&p, AIR_ISO);
                            struct ref_out o = ref_fly(&ca, us[a], 45, 0, 1e-5);
                            printf("   extreme u=%g m=0.01 %s rk4: R_alt %.9g ref %.9g rel "
                                   "%.2e (shortened %zu)\n",
                                   us[a], mname(model), r.R_alt, o.R, rel(r.R_alt, o.R),
                                   r.shortened);
                            CHECK(rel(r.R_alt, o.R) <= 1e-5, "R_alt %.17g vs ref %.17g",
                                  r.R_alt, o.R);
                        }
                        atmosphere_free(&r);
                    }
    printf("   extremes: %d runs finished, %d refused\n", ok, refused);
}

/* The defaults these checks use are task 10's: the scene's defaults, filled
 * into the model's arguments as a run gets them. */
static void check_task_defaults(void)
{
    const struct task *t = task_by_name("atmosphere");
    CHECK(t != NULL, "task 10 is in the table");
    if (!t)
        return;
    struct params v;
    task_defaults(t, &v);
    void *a = task_fill(t, &v);
    struct atmosphere_params d, mine = defaults(ATMOSPHERE_ISOTHERMAL, INTEGRATE_RK45);
    memcpy(&d, a, sizeof d);
    free(a);
    CHECK(d.launch.u == mine.launch.u && d.launch.theta == mine.launch.theta &&
          d.launch.h == mine.launch.h && d.launch.g == mine.launch.g && d.cd == mine.cd &&
          d.A == mine.A && d.m == mine.m && d.rho0 == mine.rho0 && d.T0 == mine.T0 &&
          d.R_planet == mine.R_planet && d.dt == mine.dt && d.model == mine.model &&
          d.gravity == mine.gravity && d.method == mine.method && d.rtol == mine.rtol,
          "the task's defaults are the ones checked here");
    task_params_free(&v);
}

/* The closed-form drag-free flight time with inverse-square gravity (the
 * radial Kepler orbit) against this file's own RK4 flight, up, down, from
 * a height, on a small planet, and near the escape speed; and the uniform
 * parabola's where gravity is uniform or the planet huge. */
static void check_free_flight_time(void)
{
    static const struct {
        double u, theta, h, R, step;
    } cases[] = {
        {300, 45, 0, 6.371e6, 1e-3},  {3000, 80, 0, 6.371e6, 2e-3}, {50, -30, 2000, 6.371e6, 1e-3},
        {8000, 85, 0, 6.371e6, 0.02}, {900, 60, 5e4, 1e6, 5e-3},    {10, 90, 1, 6.371e6, 1e-4},
        {10900, 89, 0, 6.371e6, 0.5}, {3000, -30, 100, 1e5, 1e-6},  {9000, -60, 5e4, 1e5, 1e-5},
    };
    for (size_t i = 0; i < N(cases); i++) {
        struct atmosphere_params p = defaults(ATMOSPHERE_ISOTHERMAL, INTEGRATE_RK4);
        p.launch.u = cases[i].u;
        p.launch.theta = ballistic_deg2rad(cases[i].theta);
        p.launch.h = cases[i].h;
        p.R_planet = cases[i].R;
        p.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
        struct ref_cfg c = cfg_of(&p, AIR_NONE);
        struct ref_out f = ref_fly(&c, cases[i].u, cases[i].theta, cases[i].h, cases[i].step);
        double T = atmosphere_free_flight_time(&p);
        printf("6. drag-free flight time, inverse square, u=%g theta=%g h=%g R=%g: %.10g s, "
               "RK4 %.10g s, rel %.1e\n", cases[i].u, cases[i].theta, cases[i].h, cases[i].R, T,
               f.T, rel(T, f.T));
        CHECK(rel(T, f.T) <= 1e-7, "free flight time %.17g vs RK4 %.17g", T, f.T);
        p.gravity = ATMOSPHERE_G_UNIFORM;
        CHECK(atmosphere_free_flight_time(&p) == ballistic_flight_time(&p.launch),
              "uniform gravity: %.17g", atmosphere_free_flight_time(&p));
        p.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
        /* On a planet of 1e9 m, gravity changes by 2 y / R over the flight. */
        p.R_planet = 1e9;
        double vy = p.launch.u * sin(p.launch.theta), top = p.launch.h + vy * vy / (2 * 9.81);
        CHECK(rel(atmosphere_free_flight_time(&p), ballistic_flight_time(&p.launch)) <=
                  4 * top / p.R_planet + 1e-7,
              "R = 1e9: %.17g vs %.17g", atmosphere_free_flight_time(&p),
              ballistic_flight_time(&p.launch));
    }
    struct atmosphere_params p = defaults(ATMOSPHERE_ISOTHERMAL, INTEGRATE_RK4);
    p.gravity = ATMOSPHERE_G_INVERSE_SQUARE;
    p.launch.u = 12000;
    p.launch.theta = ballistic_deg2rad(90);
    CHECK(isinf(atmosphere_free_flight_time(&p)), "12 km/s straight up: %g s",
          atmosphere_free_flight_time(&p));
    /* Straight down at exactly the escape speed from 1 km: the parabolic
     * fall, t = sqrt(2 / 9GM) (r0^1.5 - R^1.5), against RK4. */
    p.launch.h = 1000;
    p.launch.theta = ballistic_deg2rad(-90);
    p.launch.u = atmosphere_escape_speed(&p);
    struct ref_cfg c = cfg_of(&p, AIR_NONE);
    struct ref_out f = ref_fly(&c, p.launch.u, -90, 1000, 1e-6);
    CHECK(rel(atmosphere_free_flight_time(&p), f.T) <= 1e-6, "down at the escape speed: %.17g vs "
          "RK4 %.17g", atmosphere_free_flight_time(&p), f.T);
}

int main(void)
{
    check_free_flight_time();
    check_task_defaults();
    check_vacuum();
    check_huge_H();
    check_convergence();
    check_isa_table();
    check_monotone();
    check_H_gravity();
    check_extremes();
    return check_report("atmosphere");
}
