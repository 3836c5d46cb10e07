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

double atmo_isa_density(double y)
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

double atmo_scale_height(double T0, double g)
{
    return ATMO_R * T0 / (ATMO_M * g);
}

double atmo_density(const struct atmo_params *p, double y)
{
    if (p->model == ATMO_ISA)
        return p->rho0 * (atmo_isa_density(y) / atmo_isa_density(0)); /* rho(0) = rho0 */
    if (y <= 0)
        return p->rho0; /* also when H underflows to 0 */
    return p->rho0 * exp(-y / atmo_scale_height(p->T0, p->launch.g));
}

double atmo_gravity_at(const struct atmo_params *p, double y)
{
    if (p->gravity == ATMO_G_UNIFORM)
        return p->launch.g;
    double R = p->R_planet, r = R + fmax(y, 0);
    return p->launch.g * (R / r) * (R / r);
}

/* What the acceleration needs: the parameters, and which flight. */
struct flight_ctx {
    const struct atmo_params *p;
    double k0; /* cd A / (2 m): k = k0 rho */
    enum { FLY_FREE, FLY_CONST, FLY_ALT } kind;
};

static double k_at(const struct flight_ctx *c, double y)
{
    switch (c->kind) {
    case FLY_FREE: return 0;
    case FLY_CONST: return c->k0 * c->p->rho0;
    default: return c->k0 * atmo_density(c->p, y);
    }
}

static void accel(const struct integ_state *s, const void *ctx, double *ax, double *ay)
{
    const struct flight_ctx *c = ctx;
    double kv = k_at(c, s->y) * hypot(s->vx, s->vy);
    *ax = -kv * s->vx;
    *ay = -atmo_gravity_at(c->p, s->y) - kv * s->vy;
}

static void drag_only(const struct integ_state *s, const void *ctx, double *ax, double *ay)
{
    const struct flight_ctx *c = ctx;
    double kv = k_at(c, s->y) * hypot(s->vx, s->vy);
    *ax = -kv * s->vx;
    *ay = -kv * s->vy;
}

void atmo_accel_along(const struct atmo_params *p, int flight, const struct trajectory *path,
                      double *gy, double *dx, double *dy)
{
    struct flight_ctx c = {p, p->cd * p->A / (2 * p->m), flight};
    for (size_t i = 0; i < path->n; i++) {
        struct integ_state s = {path->t[i], path->x[i], path->y[i], path->vx[i], path->vy[i]};
        drag_only(&s, &c, &dx[i], &dy[i]);
        gy[i] = -atmo_gravity_at(p, path->y[i]);
    }
}

static double rate(const struct integ_state *s, const void *ctx)
{
    return k_at(ctx, s->y) * hypot(s->vx, s->vy);
}

int atmo_run(const struct atmo_params *p, struct atmo_result *r, struct ap_err *err)
{
    const struct launch *l = &p->launch;
    memset(r, 0, sizeof *r);
    r->H = p->model == ATMO_ISOTHERMAL ? atmo_scale_height(p->T0, l->g) : 0;
    struct integ_state start = {0, 0, l->h, l->u * cos(l->theta), l->u * sin(l->theta)};
    struct flight_ctx ctx[3] = {{p, p->cd * p->A / (2 * p->m), FLY_FREE},
                                {p, p->cd * p->A / (2 * p->m), FLY_CONST},
                                {p, p->cd * p->A / (2 * p->m), FLY_ALT}};
    struct trajectory *path[3] = {&r->free, &r->cnst, &r->alt};
    struct integ_flight f[3];
    size_t used = 0;
    for (int i = 0; i < 3; i++) {
        struct integ_opts o = {.method = p->method, .dt = p->dt,
                               .max_steps = INTEG_BUDGET_STEPS - used, .accel = accel,
                               .accel_ctx = &ctx[i], .drag = p->work ? drag_only : NULL,
                               .rate = i && p->method != INTEG_RK45 ? rate : NULL,
                               .rtol = p->rtol};
        if (integ_fly(&o, start, path[i], &f[i], err)) {
            if (f[i].shortened) {
                r->over_budget_by_drag = 1;
                ap_fail(err, "drag is so strong (k = %.3g 1/m at the ground) that %s and the "
                        "flights take more than the %u million steps an item may take; a "
                        "larger dt does not help: less drag (cd, rho0 or A) or a heavier ball "
                        "(m) does", ctx[i].k0 * p->rho0, integ_shrink_text(p->method),
                        INTEG_BUDGET_STEPS / 1000000u);
            } else {
                ap_fail(err, "dt = %g s takes more than the %u million steps an item may take "
                        "for the three flights; use a larger dt", p->dt,
                        INTEG_BUDGET_STEPS / 1000000u);
            }
            atmo_free(r);
            return -1;
        }
        used += f[i].steps;
        r->shortened += f[i].shortened;
        if (integ_flight_error(&o, start, &f[i], &r->e[i], err)) {
            atmo_free(r);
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

void atmo_free(struct atmo_result *r)
{
    trajectory_free(&r->free);
    trajectory_free(&r->cnst);
    trajectory_free(&r->alt);
}

void atmo_density_along(const struct atmo_params *p, const struct trajectory *path,
                        double *rho)
{
    for (size_t i = 0; i < path->n; i++)
        rho[i] = atmo_density(p, path->y[i]);
}

double atmo_escape_speed(const struct atmo_params *p)
{
    if (p->gravity != ATMO_G_INVERSE_SQUARE)
        return INFINITY;
    double R = p->R_planet;
    return sqrt(2 * p->launch.g * R * (R / (R + p->launch.h)));
}
