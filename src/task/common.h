/* What the task files share: the launch keys, the checks on a launch, and
 * the figure pieces every flight figure has. Only src/task/ includes it. */
#ifndef AP_TASK_COMMON_H
#define AP_TASK_COMMON_H

#include "figure/plot.h"
#include "model/ballistic.h"
#include "model/dopri.h"
#include "model/integrate.h"
#include "model/objects.h"
#include "model/target.h"
#include "task/task.h"

/* UTF-8 for the degree sign and theta, for legends and key entries. */
#define TASK_DEG "\xC2\xB0"
#define TASK_THETA "\xCE\xB8"

/* The launch keys, filling fields of the argument struct T. */
#define KEY_U(d, T, f)                                                                    \
    {.name = "u", .kind = KEY_REAL, .def = d, .min = 0, .max = 1e6, .flags = KEY_MIN_OPEN, \
     .unit = "m/s", .help = "launch speed", TASK_FIELD(T, f)}
#define KEY_THETA(d, T, f)                                                                \
    {.name = "theta", .kind = KEY_REAL, .def = d, .min = -90, .max = 90,                  \
     .flags = KEY_MIN_OPEN | KEY_MAX_OPEN | KEY_ANGLE, .unit = "deg",                     \
     .unit_symbol = TASK_DEG, .symbol = TASK_THETA,                                       \
     .help = "launch angle above the horizontal", TASK_FIELD(T, f)}
#define KEY_H(d, T, f)                                                                    \
    {.name = "h", .kind = KEY_REAL, .def = d, .min = 0, .max = 1e7, .unit = "m",          \
     .help = "launch height", TASK_FIELD(T, f)}
#define KEY_G(d, T, f)                                                                    \
    {.name = "g", .kind = KEY_REAL, .def = d, .min = 0, .max = 1e4, .flags = KEY_MIN_OPEN, \
     .unit = "m/s^2", .unit_symbol = "m/s\xC2\xB2", .help = "gravitational acceleration", \
     TASK_FIELD(T, f)}
#define KEY_DT(d, helptext, T, f)                                                         \
    {.name = "dt", .kind = KEY_REAL, .def = d, .min = 0, .max = 1e3, .flags = KEY_MIN_OPEN, \
     .unit = "s", .symbol = "\xCE\x94t", .help = helptext, TASK_FIELD(T, f)}
/* The integrator of tasks that step a flight (enum integrate_method), rk45 by
 * default, and its tolerance. */
#define KEY_METHOD(T, f)                                                                  \
    {.name = "method", .kind = KEY_CHOICE, .def = INTEGRATE_RK45, .unit = "",             \
     .help = "integrator: rk45 (step-controlled to rtol), or verlet or rk4 at the fixed " \
             "step dt",                                                                   \
     .choices = "verlet,rk4,rk45", TASK_FIELD(T, f)}
#define KEY_RTOL(T, f)                                                                    \
    {.name = "rtol", .kind = KEY_REAL, .def = DOPRI_RTOL_DEFAULT, .min = DOPRI_RTOL_MIN,  \
     .max = DOPRI_RTOL_MAX, .unit = "",                                                   \
     .help = "rk45's relative tolerance: each step's error against the flight's size",    \
     TASK_FIELD(T, f)}
/* dt of a task with a method key. */
#define KEY_DT_METHOD(d, T, f) KEY_DT(d, "time step of verlet and rk4; rk45's longest step", \
                                      T, f)
/* u, theta, h and g of a struct launch member `f` of T. */
#define KEYS_LAUNCH(u0, theta0, h0, T, f) \
    KEY_U(u0, T, f.u), KEY_THETA(theta0, T, f.theta), KEY_H(h0, T, f.h), KEY_G(9.81, T, f.g)

/* The mass of a task whose model needs none, for its energy and forces. */
#define KEY_M(T, f)                                                                       \
    {.name = "m", .kind = KEY_REAL, .def = 1, .min = 0, .max = 1e9, .flags = KEY_MIN_OPEN, \
     .unit = "kg", .help = "mass, for the energy panel and the forces", TASK_FIELD(T, f)}
/* `energy = on`: the energy panel (task_energy_panel). */
#define KEY_ENERGY(T, f)                                                                  \
    {.name = "energy", .kind = KEY_CHOICE, .unit = "",                                    \
     .help = "a panel of kinetic, potential and total energy against time (and the work " \
             "done by drag)",                                                             \
     .choices = "off,on", TASK_FIELD(T, f)}

/* The target point (X, Y) of tasks 3 and 5. */
#define KEY_X(T, f)                                                                       \
    {.name = "X", .kind = KEY_REAL, .def = 1000, .min = 0, .max = 1e7,                    \
     .flags = KEY_MIN_OPEN, .unit = "m", .help = "target distance", TASK_FIELD(T, f)}
#define KEY_Y(T, f)                                                                       \
    {.name = "Y", .kind = KEY_REAL, .def = 300, .min = 0, .max = 1e7, .unit = "m",        \
     .help = "target height", TASK_FIELD(T, f)}

#define TASK_NKEYS(keys) (sizeof keys / sizeof *keys)

/* A flight the numbers can hold: a gravity so weak (g = 5e-324) that the
 * reach or flight time overflow is refused at g, a speed so small (u =
 * 1e-320) that the reach is below 1e-100 m at u. theta is NULL for tasks
 * that have no launch angle. */
int task_check_reach(const double *u, double h, const double *g, const double *theta,
                     const void **bad, struct ap_err *err);

/* A launch that leaves the ground (with h = 0, theta > 0) and that the
 * numbers can hold. */
int task_check_takes_off(const struct launch *l, const void **bad, struct ap_err *err);

/* The check of a task whose arguments start with a struct launch. */
int task_check_launch(const void *args, const void **bad, struct ap_err *err);

/* The check of a task whose arguments are a struct target_params. */
int task_check_target(const void *args, const void **bad, struct ap_err *err);

/* The step budget (integrate.h): `span` seconds of `what` in steps of *dt
 * fit in INTEGRATE_BUDGET_STEPS, or the error blames dt and names the smallest
 * dt that fits. */
int task_steps_fit(double span, const double *dt, const char *what, const void **bad,
                   struct ap_err *err);

/* KEY_CHOICE fills an int: the enums it fills must be one. */
_Static_assert(sizeof(enum integrate_method) == sizeof(int), "an integrator is an int");

/* `object` (objects.h): m, A and cd of a real object, for tasks 9 and 10. */
#define KEY_OBJECT(T, f)                                                                  \
    {.name = "object", .kind = KEY_CHOICE, .unit = "",                                    \
     .help = "a real object, setting m, A and cd (those given beside it win)",            \
     .choices = OBJECT_WORDS, TASK_FIELD(T, f)}
extern const char *const task_object_keys[]; /* m, A, cd */

/* The preset of `object`: the object's m, A and cd where not given. */
void task_object_preset(const struct task *t, struct params *p);

/* The word a scene writes for integrator m ("verlet", "rk4", "rk45"). */
const char *task_method_name(enum integrate_method m);

/* "Integrator: rk45, rtol = 1e-09" or "Integrator: verlet, Δt = 0.01 s",
 * for a figure's information lines. */
void task_method_line(char *buf, size_t n, enum integrate_method m, double dt, double rtol);


/* The x and y axis labels every trajectory panel uses. */
#define TASK_X_LABEL "Horizontal distance x (m)"
#define TASK_Y_LABEL "Height y (m)"

/* Line widths and marker sizes shared by every figure, in points. */
#define TASK_LINE_PT 1.9
#define TASK_POINT_PT 4.2
#define TASK_STEP_PT 2.3

/* The trajectory panel every flight figure has: distance and height axes
 * that include the launch line x = 0 and the ground y = 0. */
int task_ground_panel(struct plot *p);

/* A dashed line style. Curves of different kinds in one panel differ in
 * line style as well as colour, so a greyscale print tells them apart:
 * solid, dashed, long-dashed, dotted. */
struct plot_style task_dashed(struct rgba color, double width_pt);
struct plot_style task_long_dashed(struct rgba color, double width_pt);
struct plot_style task_dotted(struct rgba color, double width_pt);

/* The forces on a path of n points, per unit mass, for `vectors`: gravity
 * (gx, gy) and drag (dx, dy), each an array of n, zeroed. A task fills
 * them from its model, then task_forces_put hands them to series id. */
struct task_forces {
    double *gx, *gy, *dx, *dy;
    size_t n;
};
struct task_forces task_forces_new(size_t n);
/* Series id's forces (drag only when with_drag) on a body of mass m (kg);
 * frees f. */
void task_forces_put(struct plot *p, int id, struct task_forces *f, int with_drag, double m);

/* A sampled path as a series of y against x, with its times for the
 * animation, under uniform gravity g of a body of mass m (kg; NaN: none,
 * no forces drawn); returns the series index. */
int task_path(struct plot *p, int panel, const char *name, const struct trajectory *path,
              double g, double m, struct plot_style style, const char *legend);

/* The target (X, Y) as a star, "Target (X, Y) m" in the legend. */
void task_target_point(struct plot *p, int panel, double X, double Y);

/* Note on the figure (and stderr) that a target at u_min is out of reach at u. */
void task_unreachable(struct plot *p, double u, double u_min);

#endif
