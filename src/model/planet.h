/* Task 11 `planet`: a launch from a rotating spherical planet.
 *
 * Inertial frame at the planet's centre, rotation axis +z, the launch
 * meridian at longitude lon measured from +x at t = 0:
 *
 *     r0 = (R + h)(cos lat cos lon, cos lat sin lon, sin lat)
 *     e = (-sin lon, cos lon, 0), n = (-sin lat cos lon, -sin lat sin lon,
 *     cos lat), up = r0 / |r0|
 *     v_rel = u (cos theta (sin az e + cos az n) + sin theta up)
 *     v0 = v_rel + omega x r0,  omega = (0, 0, 2 pi / period)
 *     r'' = -GM r / |r|^3  until |r| = R
 *
 * The landing is located inside its step (on the method's own sub-step, to
 * the surface within rounding), and read in the planet-fixed frame: the
 * inertial point rotated by -omega T about z. Angles in radians here.
 */
#ifndef AP_PLANET_H
#define AP_PLANET_H

#include <stddef.h>

#include "core/err.h"
#include "core/vec3.h"
#include "model/integrate.h"

struct planet_params {
    double u;       /* launch speed relative to the ground (m/s) */
    double theta;   /* elevation above the local horizontal */
    double azimuth; /* clockwise from north */
    double lat, lon;
    double h;       /* launch height above the surface (m) */
    double R, GM;   /* planet radius (m), gravitational parameter (m^3/s^2) */
    double period;  /* sidereal rotation period (s); 0: not rotating; < 0 retrograde */
    double dt;      /* s: fixed-step methods' step, rk45's longest */
    enum integrate_method method;
    double rtol;    /* rk45 (dopri.h) */
    double t_max;   /* s: the flight is followed no longer */
};

/* How the flight ends. */
enum planet_fate {
    PLANET_LANDS,   /* back on the surface at T */
    PLANET_ESCAPES, /* at or above escape speed: drawn to t_max */
    PLANET_ORBITS,  /* bound, periapsis above the surface: one revolution drawn */
    PLANET_T_MAX,   /* still flying at t_max */
};

/* Estimated absolute errors of a flight's numbers (s, m, rad), from the
 * same flight flown more finely (integrate.h's rule); NaN where the number
 * is. */
struct planet_errors {
    double T, y_max, lat, lon, downrange, east, north;
};

/* A sampled 3D path: time, inertial and planet-fixed positions, and the
 * inertial velocity. */
struct planet_path {
    double *t;
    struct vec3 *inertial, *fixed, *velocity;
    size_t n, cap;
};

struct planet_result {
    struct planet_path path;   /* every step, the landing (or the end) last */
    enum planet_fate fate;
    double T;                  /* flight time, or the time followed (s) */
    double lat_land, lon_land; /* planet-fixed landing point (rad); NaN if none */
    double downrange;          /* great circle, launch to landing, on the surface (m) */
    double y_max;              /* greatest altitude above the surface (m) */
    double east_offset, north_offset; /* landing against the non-rotating planet's (m) */
    double R_flat;             /* u^2 sin 2 theta / g0, g0 = GM / R^2 (m) */
    double *altitude, *ground; /* along path: |r| - R, and the distance along the
                                * ground track from the launch (m; an orbit's keeps
                                * growing past the antipode) */
    struct planet_errors error;
    size_t steps;
};

/* omega (rad/s) of a sidereal period: 2 pi / period, 0 for period 0. */
double planet_omega(double period);

/* The launch point r0 and inertial velocity v0 of p. */
void planet_launch(const struct planet_params *p, struct vec3 *r0, struct vec3 *v0);

/* The fate of the launch from its orbit (energy and periapsis), and for a
 * landing its flight time from Kepler's equation: how long the integration
 * will run (t_max at most), for the step budget. */
enum planet_fate planet_predict(const struct planet_params *p, double *span);

/* Fly the launch. Returns 0, or -1 with err when the steps exceed
 * INTEGRATE_BUDGET_STEPS. */
int planet_run(const struct planet_params *p, struct planet_result *r, struct ap_err *err);

void planet_free(struct planet_result *r);

#endif
