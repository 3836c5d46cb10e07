/* Task 10 `atmosphere`: quadratic drag in air that thins with height.
 *
 * As task 9 with k(y) = cd rho(y) A / (2 m), y the altitude above the
 * ground. Three flights from one launch: no drag, drag at the constant
 * density rho0, and drag in the thinning atmosphere, either isothermal,
 *
 *     rho(y) = rho0 exp(-y / H),  H = R T0 / (M g),
 *
 * or the U.S. Standard Atmosphere 1976 to 86 km (seven layers, the
 * barometric formula in each, geopotential height z = r0 y / (r0 + y)),
 * scaled so that rho(0) = rho0 exactly: rho0 rho_ISA(y) / rho_ISA(0), the
 * standard's own sea-level density being 1.2249992 (rho0 = 1.225 is the
 * standard to 7e-7); rho = 0 above 86 km. The ISA uses its own g0 =
 * 9.80665 and ignores T0 and the task's g. Gravity is uniform or
 * falls off as g R^2 / (R + y)^2 (all three flights alike).
 */
#ifndef AP_ATMOSPHERE_H
#define AP_ATMOSPHERE_H

#include "core/err.h"
#include "model/ballistic.h"
#include "model/integrate.h"

enum atmosphere_model { ATMOSPHERE_ISOTHERMAL, ATMOSPHERE_ISA };
enum atmosphere_gravity { ATMOSPHERE_G_UNIFORM, ATMOSPHERE_G_INVERSE_SQUARE };

/* The molar gas constant and the molar mass of dry air (docs/tasks.md). */
#define ATMOSPHERE_R 8.314462618
#define ATMOSPHERE_M 0.0289644

struct atmosphere_params {
    struct launch launch;
    double cd, A, m; /* drag coefficient, area (m^2), mass (kg) */
    double rho0;     /* density at y = 0 (kg/m^3) */
    double T0;       /* temperature of the isothermal model (K) */
    double R_planet; /* for inverse-square gravity (m) */
    enum atmosphere_model model;
    enum atmosphere_gravity gravity;
    double dt;    /* fixed-step methods: the step; rk45: the longest step */
    enum integrate_method method;
    double rtol;  /* rk45 */
    int object;   /* the task's `object` (objects.h): m, A and cd are filled already */
    int work;     /* 1: the paths keep drag's work (trajectory.w), for the energy panel */
};

struct atmosphere_result {
    struct trajectory free, cnst, alt; /* no drag, constant rho0, thinning */
    double R_free, R_const, R_alt;
    double T_free, T_const, T_alt;
    double x_apogee_const, y_apogee_const, x_apogee_alt, y_apogee_alt;
    double t_apogee_const, t_apogee_alt; /* when the apogees are reached (s) */
    struct integrate_errors e[3]; /* estimated errors of free, cnst, alt */
    double H;          /* scale height (m), isothermal only (else 0) */
    size_t shortened;  /* drag steps shortened for stability */
    int over_budget_by_drag; /* a failed run: shortened steps broke the budget */
};

/* The isothermal scale height R T0 / (M g) (m). */
double atmosphere_scale_height(double T0, double g);

/* The 1976 standard's density (kg/m^3) at geometric height y (m):
 * 1.2249992 at 0 from its own constants (it tabulates 1.2250), 0 above
 * 86 km. */
double atmosphere_isa_density(double y);

/* The density of p's atmosphere at altitude y (m). */
double atmosphere_density(const struct atmosphere_params *p, double y);

/* The density of p's atmosphere at each point of path, into rho (path->n). */
void atmosphere_density_along(const struct atmosphere_params *p, const struct trajectory *path,
                        double *rho);

/* The escape speed (m/s) from height h with inverse-square gravity: gravity
 * acts along y only, so a drag-free ball whose vertical launch speed
 * u sin(theta) is at least this never lands. Infinite for uniform gravity. */
double atmosphere_escape_speed(const struct atmosphere_params *p);

/* The drag-free flight time (s) from the launch to y = 0: the uniform
 * parabola's, or with inverse-square gravity that of the radial Kepler
 * orbit its vertical motion is (docs/tasks.md, task 10). Infinite when
 * launched upwards at or above the escape speed. */
double atmosphere_free_flight_time(const struct atmosphere_params *p);

/* Gravity (m/s^2, downwards) at altitude y. */
double atmosphere_gravity_at(const struct atmosphere_params *p, double y);

/* Fly the three flights; one step budget (INTEGRATE_BUDGET_STEPS) for all. */
int atmosphere_run(const struct atmosphere_params *p, struct atmosphere_result *r, struct ap_err *err);

void atmosphere_free(struct atmosphere_result *r);

/* Gravity (gy, downwards negative) and the drag part of the acceleration
 * (dx, dy) at each point of path (m/s^2; path->n each), for flight 0 (no
 * drag: 0), 1 (constant density) or 2 (thinning air). */
void atmosphere_accel_along(const struct atmosphere_params *p, int flight, const struct trajectory *path,
                      double *gy, double *dx, double *dy);

#endif
