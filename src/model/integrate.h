/* The shared integrator of tasks 1, 8, 9 and 10.
 *
 * Steps a point mass under an acceleration a(state) with a fixed dt, by
 * velocity Verlet (second order) or classical RK4 (fourth order), or with
 * step control by Dormand-Prince 5(4) to a relative tolerance (dopri.h; dt
 * is then the longest step, so curves are still sampled that often), and
 * locates events inside the step that contains them: the landing (y falls
 * through 0) and the apogee (v_y falls through 0). Fixed-step events are
 * found on the method's own in-step interpolant (Verlet's quadratic, RK4's
 * cubic Hermite), so under constant gravity, where both are exact, landing
 * and contact times are exact whatever dt is, and with drag they converge
 * at the method's order; step-controlled ones on the method's own sub-step.
 *
 * integrate_flight_error estimates how far a flight's landing and apogee are
 * from the exact ones by flying it again more finely.
 */
#ifndef AP_INTEGRATE_H
#define AP_INTEGRATE_H

#include <stddef.h>

#include "core/err.h"

enum integrate_method { INTEGRATE_VERLET, INTEGRATE_RK4, INTEGRATE_RK45 };

/* Time (s), position (m) and velocity (m/s). */
struct integrate_state {
    double t, x, y, vx, vy;
};

/* Acceleration (m/s^2) at state s; ctx is the integrator's accel_ctx. */
typedef void (*integrate_accel)(const struct integrate_state *s, const void *ctx, double *ax,
                            double *ay);

/* How fast the state relaxes at s (1/s), e.g. k |v| under quadratic drag:
 * a step is shortened so that rate * step <= INTEGRATE_MAX_RATE_STEP, which
 * keeps an explicit method stable when drag is strong. */
typedef double (*integrate_rate)(const struct integrate_state *s, const void *ctx);

#define INTEGRATE_MAX_RATE_STEP 0.1 /* integrate_shrink_text says 0.1 */

/* The work budget of one item: at most this many integration steps over
 * all of its curves (about 100 bytes and 0.5 us a step through the whole
 * pipeline: 4 million steps stay under 0.5 GB and a few seconds). Inputs
 * that need more are refused at validation, naming the key to change.
 * A fuzzing build (meson -Dfuzz=true) has a smaller budget, so that every
 * valid input runs in well under libFuzzer's timeout with the sanitizers'
 * 10-30x slowdown: a day-long escape from task 11 took 25 s. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define INTEGRATE_BUDGET_STEPS 100000u
#else
#define INTEGRATE_BUDGET_STEPS 4000000u
#endif

struct integrate_opts {
    enum integrate_method method;
    double dt;            /* s, > 0 */
    size_t max_steps;     /* refuse to take more */
    integrate_accel accel;
    const void *accel_ctx;
    integrate_rate rate;      /* NULL: every step is dt (fixed-step methods only) */
    double rate_step;     /* the limit on rate * step; 0: INTEGRATE_MAX_RATE_STEP */
    double rtol;          /* INTEGRATE_RK45's tolerance (dopri.h) */
    /* The part of accel that is drag, or NULL. With it, integrate_fly keeps the
     * work drag has done on the path (path->w), by three-point Gauss-Legendre
     * quadrature of its power over each step, on the method's in-step states
     * (Verlet's quadratic, RK4's cubic Hermite, rk45's own sub-steps: three
     * more steps' work each step, so only when asked). */
    integrate_accel drag;
};

/* A sampled path: parallel arrays of n states. */
struct trajectory {
    double *t, *x, *y, *vx, *vy;
    double *w;  /* with integrate_opts.drag: the work done against drag since the
                 * start, per kg (J/kg, >= 0), at each point; else NULL */
    size_t n, cap;
};

/* What a flight ended with. */
struct integrate_flight {
    struct integrate_state landing; /* on y = 0 */
    struct integrate_state apogee;  /* highest point (the start if v_y <= 0 there) */
    size_t steps;               /* steps taken, the final partial one included */
    size_t shortened;           /* steps the rate limit made shorter than dt (rk45:
                                 * steps its control kept below dt / 2) */
};

/* Fly from `start` (y >= 0) until the path reaches y = 0 going down,
 * appending every step's state to path (start first, landing last, exactly
 * on y = 0; path may be NULL). A start on the ground moving up does not
 * count as a landing.
 * Returns 0, or -1 with err when max_steps would be exceeded. */
int integrate_fly(const struct integrate_opts *o, struct integrate_state start, struct trajectory *path,
              struct integrate_flight *out, struct ap_err *err);

/* The estimated absolute errors of a flight's landing and apogee. */
struct integrate_errors {
    double t_land, x_land, x_apogee, y_apogee;
};

/* The finer settings of an error estimate for method m: dt halved, and
 * rk45's rtol / 1000 (at least 1e-15). Returns the factor on the
 * difference: 1 for rk45, Richardson's 2^p / (2^p - 1) for a fixed step of
 * order p. */
double integrate_refine(enum integrate_method m, double *dt, double *rtol);

/* Fly `start` again more finely, path not kept: RK45 at rtol / 1000 and
 * dt / 2 (its error is then the difference), a fixed step at dt / 2 (and half the rate
 * limit) with Richardson's factor 2^p / (2^p - 1) on the difference, p the
 * method's order. Never below the rounding of the value (2 eps |q|). */
int integrate_flight_error(const struct integrate_opts *o, struct integrate_state start,
                       const struct integrate_flight *f, struct integrate_errors *e,
                       struct ap_err *err);

/* How strong drag shortens method m's steps, for an error message: "its
 * steps shrink to 0.1/(k |v|)", or rk45's "its step control shrinks the
 * steps". */
const char *integrate_shrink_text(enum integrate_method m);

/* Constant gravity: ctx points to g (m/s^2, downwards). */
void integrate_gravity(const struct integrate_state *s, const void *ctx, double *ax, double *ay);

/* Append one state to path. */
void integrate_trajectory_push(struct trajectory *path, struct integrate_state s);

/* Release the arrays of path. */
void integrate_trajectory_free(struct trajectory *path);

#endif
