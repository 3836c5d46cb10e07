/* Task 9 `drag`: flight with quadratic air resistance, and without.
 *
 * k = cd rho A / (2 m); a_x = -k v v_x, a_y = -g - k v v_y, v = |v|. Both
 * flights use the shared integrator with the chosen method: rk45 to rtol
 * (the default), or a fixed dt, where drag so strong that k |v| dt would
 * make the explicit step unstable shortens the step there (and the count is
 * reported). Each flight's numbers come with their estimated errors.
 */
#ifndef AP_DRAG_H
#define AP_DRAG_H

#include "core/err.h"
#include "model/ballistic.h"
#include "model/integrate.h"

struct drag_params {
    struct launch launch;
    double cd, rho, A, m; /* drag coefficient, air density (kg/m^3), area (m^2), mass (kg) */
    double dt;    /* fixed-step methods: the step; rk45: the longest step */
    enum integrate_method method;
    double rtol;  /* rk45 */
    int object;   /* the task's `object` (objects.h): m, A and cd are filled already */
    int work;     /* 1: the paths keep drag's work (trajectory.w), for the energy panel */
};

struct drag_result {
    double k; /* 1/m */
    struct trajectory drag, free;
    double R_drag, T_drag, x_apogee_drag, y_apogee_drag;
    double R_free, T_free;
    struct integrate_errors e_drag, e_free; /* estimated errors (integrate.h) */
    size_t shortened; /* drag steps shortened for stability (see integrate.h) */
    int over_budget_by_drag; /* a failed run: the shortened steps broke the budget */
};

/* The drag constant k = cd rho A / (2 m). */
double drag_k(const struct drag_params *p);

int drag_run(const struct drag_params *p, struct drag_result *r, struct ap_err *err);

void drag_free(struct drag_result *r);

/* The drag part of the acceleration, -k |v| v, at each point of path
 * (m/s^2), into dx and dy (path->n each). */
void drag_accel_along(const struct drag_params *p, const struct trajectory *path, double *dx,
                      double *dy);

#endif
