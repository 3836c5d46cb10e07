/* Task 10: drag in an atmosphere that thins with height. */
#include "model/atmosphere.h"

#include <math.h>
#include <string.h>

/* ---- the U.S. Standard Atmosphere 1976, to 86 km ---- */

/* The standard's own constants (NOAA-S/T 76-1562, 1976). */
#define ISA_R_STAR 8.31432   /* J/(mol K) */
#define ISA_M0 0.0289644     /* kg/mol */
#define ISA_G0 9.80665       /* m/s^2 */
#define ISA_R0 6356766.0     /* m: the radius that defines geopotential height */
#define ISA_TOP_Y 86000.0    /* m, geometric: the top of the model */

/* Layer bases: geopotential height (m') and lapse rate (K/m'). */
static const double isa_base[7] = {0, 11000, 20000, 32000, 47000, 51000, 71000};
static const double isa_lapse[7] = {-0.0065, 0, 0.001, 0.0028, 0, -0.0028, -0.002};

/* Temperature and pressure at the base of layer i, carried up from sea
 * level through the layers below. */
static void isa_layer_base(int i, double *T, double *p)
{
    double Tb = 288.15, pb = 101325;
    for (int k = 0; k < i; k++) {
        double dz = isa_base[k + 1] - isa_base[k], L = isa_lapse[k];
        double Tt = Tb + L * dz;
        pb = L == 0 ? pb * exp(-ISA_G0 * ISA_M0 * dz / (ISA_R_STAR * Tb))
                    : pb * pow(Tb / Tt, ISA_G0 * ISA_M0 / (ISA_R_STAR * L));
        Tb = Tt;
    }
    *T = Tb;
    *p = pb;
}

double atmosphere_isa_density(double y)
{
    if (!(y >= 0))
        y = 0; /* the launch ground is sea level; nothing flies below it */
    if (y > ISA_TOP_Y)
        return 0;
    double z = ISA_R0 * y / (ISA_R0 + y);
    int i = 6;
    while (i > 0 && z < isa_base[i])
        i--;
    double Tb, pb;
    isa_layer_base(i, &Tb, &pb);
    double L = isa_lapse[i], dz = z - isa_base[i], T = Tb + L * dz;
    double p = L == 0 ? pb * exp(-ISA_G0 * ISA_M0 * dz / (ISA_R_STAR * Tb))
                      : pb * pow(Tb / T, ISA_G0 * ISA_M0 / (ISA_R_STAR * L));
    return p * ISA_M0 / (ISA_R_STAR * T);
}

/* ---- the model ---- */

double atmosphere_scale_height(double T0, double g)
{
    return ATMOSPHERE_R * T0 / (ATMOSPHERE_M * g);
}

double atmosphere_density(const struct atmosphere_params *p, double y)
{
    if (p->model == ATMOSPHERE_ISA)
        return p->rho0 * (atmosphere_isa_density(y) / atmosphere_isa_density(0)); /* rho(0) = rho0 */
    if (y <= 0)
        return p->rho0; /* also when H underflows to 0 */
    return p->rho0 * exp(-y / atmosphere_scale_height(p->T0, p->launch.g));
}

double atmosphere_gravity_at(const struct atmosphere_params *p, double y)
{
    if (p->gravity == ATMOSPHERE_G_UNIFORM)
        return p->launch.g;
    double R = p->R_planet, r = R + fmax(y, 0);
    return p->launch.g * (R / r) * (R / r);
}

/* What the acceleration needs: the parameters, and which flight. */
struct flight_ctx {
    const struct atmosphere_params *p;
    double k0; /* cd A / (2 m): k = k0 rho */
    enum { FLY_FREE, FLY_CONST, FLY_ALT } kind;
};

static double k_at(const struct flight_ctx *c, double y)
{
    switch (c->kind) {
    case FLY_FREE: return 0;
    case FLY_CONST: return c->k0 * c->p->rho0;
    default: return c->k0 * atmosphere_density(c->p, y);
    }
}

static void accel(const struct integrate_state *s, const void *ctx, double *ax, double *ay)
{
    const struct flight_ctx *c = ctx;
    double kv = k_at(c, s->y) * hypot(s->vx, s->vy);
    *ax = -kv * s->vx;
    *ay = -atmosphere_gravity_at(c->p, s->y) - kv * s->vy;
}

static void drag_only(const struct integrate_state *s, const void *ctx, double *ax, double *ay)
{
    const struct flight_ctx *c = ctx;
    double kv = k_at(c, s->y) * hypot(s->vx, s->vy);
    *ax = -kv * s->vx;
    *ay = -kv * s->vy;
}

void atmosphere_accel_along(const struct atmosphere_params *p, int flight, const struct trajectory *path,
                      double *gy, double *dx, double *dy)
{
    struct flight_ctx c = {p, p->cd * p->A / (2 * p->m), flight};
    for (size_t i = 0; i < path->n; i++) {
        struct integrate_state s = {path->t[i], path->x[i], path->y[i], path->vx[i], path->vy[i]};
        drag_only(&s, &c, &dx[i], &dy[i]);
        gy[i] = -atmosphere_gravity_at(p, path->y[i]);
    }
}

static double rate(const struct integrate_state *s, const void *ctx)
{
    return k_at(ctx, s->y) * hypot(s->vx, s->vy);
}

int atmosphere_run(const struct atmosphere_params *p, struct atmosphere_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    memset(r, 0, sizeof *r);
    r->H = p->model == ATMOSPHERE_ISOTHERMAL ? atmosphere_scale_height(p->T0, l->g) : 0;
    struct integrate_state start = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    struct flight_ctx ctx[3] = {{p, p->cd * p->A / (2 * p->m), FLY_FREE},
                                {p, p->cd * p->A / (2 * p->m), FLY_CONST},
                                {p, p->cd * p->A / (2 * p->m), FLY_ALT}};
    struct trajectory *path[3] = {&r->free, &r->cnst, &r->alt};
    struct integrate_flight f[3];
    size_t used = 0;
    for (int i = 0; i < 3; i++) {
        struct integrate_opts o = {.method = p->method, .dt = p->dt,
                               .max_steps = INTEGRATE_BUDGET_STEPS - used, .accel = accel,
                               .accel_ctx = &ctx[i], .drag = p->work ? drag_only : NULL,
                               .rate = i && p->method != INTEGRATE_RK45 ? rate : NULL,
                               .rtol = p->rtol};
        if (integrate_fly(&o, start, path[i], &f[i], err)) {
            if (f[i].shortened) {
                r->over_budget_by_drag = 1;
                err_fail(err, "drag is so strong (k = %.3g 1/m at the ground) that %s and the "
                        "flights take more than the %u million steps an item may take; a "
                        "larger dt does not help: less drag (cd, rho0 or A) or a heavier ball "
                        "(m) does", ctx[i].k0 * p->rho0, integrate_shrink_text(p->method),
                        INTEGRATE_BUDGET_STEPS / 1000000u);
            } else {
                err_fail(err, "dt = %g s takes more than the %u million steps an item may take "
                        "for the three flights; use a larger dt", p->dt,
                        INTEGRATE_BUDGET_STEPS / 1000000u);
            }
            atmosphere_free(r);
            return -1;
        }
        used += f[i].steps;
        r->shortened += f[i].shortened;
        if (integrate_flight_error(&o, start, &f[i], &r->e[i], err)) {
            atmosphere_free(r);
            return -1;
        }
    }
    r->R_free = f[0].landing.x;
    r->T_free = f[0].landing.t;
    r->R_const = f[1].landing.x;
    r->T_const = f[1].landing.t;
    r->x_apogee_const = f[1].apogee.x;
    r->y_apogee_const = f[1].apogee.y;
    r->t_apogee_const = f[1].apogee.t;
    r->R_alt = f[2].landing.x;
    r->T_alt = f[2].landing.t;
    r->x_apogee_alt = f[2].apogee.x;
    r->y_apogee_alt = f[2].apogee.y;
    r->t_apogee_alt = f[2].apogee.t;
    return 0;
}

void atmosphere_free(struct atmosphere_result *r)
{
    integrate_trajectory_free(&r->free);
    integrate_trajectory_free(&r->cnst);
    integrate_trajectory_free(&r->alt);
}

void atmosphere_density_along(const struct atmosphere_params *p, const struct trajectory *path,
                        double *rho)
{
    for (size_t i = 0; i < path->n; i++)
        rho[i] = atmosphere_density(p, path->y[i]);
}

/* eta - sin(eta) (sign -1) or sinh(eta) - eta (sign +1), without the
 * cancellation of small eta. */
static double eta_minus(double eta, double sign)
{
    if (eta > 0.5)
        return sign < 0 ? eta - sin(eta) : sinh(eta) - eta;
    double e2 = eta * eta, term = eta * e2 / 6, sum = 0;
    for (int k = 1; k < 12 && term != 0; k++) {
        sum += term;
        term *= sign * e2 / ((2 * k + 2) * (2 * k + 3));
    }
    return sum;
}

double atmosphere_free_flight_time(const struct atmosphere_params *p)
{
    const struct launch *l = &p->launch;
    if (p->gravity != ATMOSPHERE_G_INVERSE_SQUARE)
        return ballistic_flight_time(l);
    /* Radial Kepler motion, r = R + y, GM = g R^2, energy E. Bound (E < 0):
     * with a = GM / (-2E), r = 2a sin^2(eta / 2) and t = sqrt(a^3 / GM)
     * (eta - sin eta) from r = 0, so the time from r to the top (eta = pi)
     * is sqrt(a^3 / GM) (pi - eta + sin eta). Unbound (E >= 0, launched
     * downwards, else it escapes): a = GM / 2E, r = 2a sinh^2(eta / 2),
     * t = sqrt(a^3 / GM) (sinh eta - eta); at E = 0, t = sqrt(2 / 9GM) r^1.5.
     * (The half-angle forms are stable for small eta.) */
    double R = p->R_planet, GM = l->g * R * R, r0 = R + l->h, vy = l->u * sin(l->theta);
    double E = vy * vy / 2 - GM / r0;
    if (!(E < 0) && vy >= 0)
        return INFINITY;
    if (E == 0)
        return sqrt(2 / (9 * GM)) * (r0 * sqrt(r0) - R * sqrt(R));
    double a = GM / (2 * fabs(E)), scale = sqrt(a / GM) * a;
    if (E > 0) {
        double eta0 = 2 * asinh(sqrt(r0 / (2 * a))), etaR = 2 * asinh(sqrt(R / (2 * a)));
        return scale * (eta_minus(eta0, 1) - eta_minus(etaR, 1));
    }
    double eta0 = 2 * asin(fmin(1, sqrt(r0 / (2 * a)))), etaR = 2 * asin(fmin(1, sqrt(R / (2 * a))));
    double up = M_PI - eta_minus(eta0, -1), ground = M_PI - eta_minus(etaR, -1);
    return scale * (vy >= 0 ? up + ground : ground - up);
}

double atmosphere_escape_speed(const struct atmosphere_params *p)
{
    if (p->gravity != ATMOSPHERE_G_INVERSE_SQUARE)
        return INFINITY;
    double R = p->R_planet;
    return sqrt(2 * p->launch.g * R * (R / (R + p->launch.h)));
}
