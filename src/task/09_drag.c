/* Task 9 `drag`: quadratic air resistance against the drag-free flight;
 * five panels, each with and without drag: y(x), y(t), v_x(t), v_y(t) and
 * v(t). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/drag.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

/* The model's inputs, then what the figure alone uses. */
struct args {
    struct drag_params p;
    int energy;
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    KEYS_LAUNCH(20, 30, 2, T, p.launch),
    {.name = "cd", .kind = KEY_REAL, .def = 1, .min = 0, .max = 1e6, .unit = "",
         .help = "drag coefficient", TASK_FIELD(T, p.cd)},
    {.name = "rho", .kind = KEY_REAL, .def = 1, .min = 0, .max = 1e5, .unit = "kg/m^3",
         .unit_symbol = "kg/m\xC2\xB3", .symbol = "\xCF\x81", .help = "air density",
         TASK_FIELD(T, p.rho)},
    {.name = "A", .kind = KEY_REAL, .def = 0.007854, .min = 0, .max = 1e6, .unit = "m^2",
         .unit_symbol = "m\xC2\xB2", .help = "cross-sectional area", TASK_FIELD(T, p.A)},
    {.name = "m", .kind = KEY_REAL, .def = 0.1, .min = 0, .max = 1e9, .flags = KEY_MIN_OPEN,
         .unit = "kg", .help = "mass", TASK_FIELD(T, p.m)},
    KEY_DT_METHOD(0.01, T, p.dt),
    KEY_METHOD(T, p.method),
    KEY_RTOL(T, p.rtol),
    KEY_OBJECT(T, p.object),
    KEY_ENERGY(T, energy),
};
#undef T

static const char *const title_keys[] = {"u", "theta", "h", "object", "cd", "rho", "A", "m",
                                         NULL};

/* Drag can make a flight much longer than the drag-free one (a light ball
 * sinking at its terminal speed), so the step budget is checked by flying
 * it: milliseconds for sensible inputs, and the error names dt either way. */
/* A floor on the drag flight's steps, found without flying it. Above
 * twice the terminal speed v_t = sqrt(g / k) drag slows the ball at least
 * as fast as d|v|/ds = -3/4 k |v|, so it is below 2 v_t after ln(u / 2 v_t)
 * 4 / (3 k) metres at most; the rest of the fall from h takes at least
 * (h - that) / (2 v_t) seconds, in steps of dt at most. A drag that needs
 * billions of steps is refused at once (flying it to find out took 0.8 s
 * and 300 MB, 6 s under ASan). 0 when nothing is known. */
static double drag_steps_floor(const struct drag_params *dp)
{
    double k = drag_k(dp), g = dp->launch.g, u = dp->launch.u, h = dp->launch.h;
    if (!(k > 0) || !(h > 0) || !(g > 0))
        return 0;
    double vt = sqrt(g / k);
    double slowing = u > 2 * vt ? log(u / (2 * vt)) * 4 / (3 * k) : 0;
    if (!(h > slowing))
        return 0;
    /* Falling, the speed passes vt / 2 within 0.55 / (k vt) s of the top
     * (v = vt tanh(g t / vt)) and stays above it, where drag's rate 2 k |v|
     * holds a step below stability's: rk45's 3.3 / (2 k |v|) (Dormand-
     * Prince's real stability interval), or a fixed step's rate limit
     * INTEGRATE_MAX_RATE_STEP / (k |v|). */
    double fall = (h - slowing) / (2 * vt) - 1 / (k * vt);
    double stable = (dp->method == INTEGRATE_RK45 ? 4.0 : 2 * INTEGRATE_MAX_RATE_STEP) / (k * vt);
    return fmax(fall, 0) / fmin(dp->dt, stable);
}

static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct drag_params *dp = args;
    if (task_check_takes_off(&dp->launch, bad, err) ||
        task_steps_fit(ballistic_flight_time(&dp->launch), &dp->dt, "flight", bad, err))
        return -1;
    /* k near DBL_MAX overflows k |v|^2 at the first step. */
    if (!(drag_k(dp) * dp->launch.u * dp->launch.u < 1e300)) {
        *bad = &dp->m;
        return err_fail(err, "the drag constant k = cd rho A / (2 m) is too large (%g 1/m) for "
                       "numbers to hold: use a heavier ball (m) or less drag (cd, rho, A)",
                       drag_k(dp));
    }
    if (drag_steps_floor(dp) > INTEGRATE_BUDGET_STEPS) {
        *bad = &dp->cd;
        return err_fail(err, "drag is so strong (k = %.3g 1/m) that the ball falls at its "
                       "terminal speed, %.3g m/s: the fall from h = %g m alone takes at least "
                       "%.3g steps, more than the %u million an item may take (and drag "
                       "shrinks the steps to %g/(k |v|), so a larger dt does not help): less "
                       "drag (cd, rho or A) or a heavier ball (m) does", drag_k(dp),
                       sqrt(dp->launch.g / drag_k(dp)), dp->launch.h, drag_steps_floor(dp),
                       INTEGRATE_BUDGET_STEPS / 1000000u, INTEGRATE_MAX_RATE_STEP);
    }
    struct drag_result r;
    if (drag_run(dp, &r, err)) {
        *bad = r.over_budget_by_drag ? &dp->cd : &dp->dt;
        return -1;
    }
    drag_free(&r);
    return 0;
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    struct drag_result *r = results;
    struct drag_params dp = ((const struct args *)args)->p;
    dp.work = ((const struct args *)args)->energy; /* the panel's drag work */
    if (drag_run(&dp, r, err))
        return -1;
    quantity_add(q, "k", r->k);
    quantity_add_error(q, "R_drag", r->R_drag, r->e_drag.x_land);
    quantity_add_error(q, "T_drag", r->T_drag, r->e_drag.t_land);
    quantity_add_error(q, "x_apogee_drag", r->x_apogee_drag, r->e_drag.x_apogee);
    quantity_add_error(q, "y_apogee_drag", r->y_apogee_drag, r->e_drag.y_apogee);
    quantity_add_error(q, "R_free", r->R_free, r->e_free.x_land);
    quantity_add_error(q, "T_free", r->T_free, r->e_free.t_land);
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&r->drag, dp.m, dp.launch.g);
        energy_add(&f, q, NULL);
    }
    return 0;
}

struct panel_spec {
    const char *title, *xlabel, *ylabel;
};

static const struct panel_spec panels[5] = {
    {"Trajectory", TASK_X_LABEL, TASK_Y_LABEL},
    {"Height against time", "Time t (s)", TASK_Y_LABEL},
    {"Horizontal velocity", "Time t (s)", "vx (m/s)"},
    {"Vertical velocity", "Time t (s)", "vy (m/s)"},
    {"Speed", "Time t (s)", "|v| (m/s)"},
};

/* Component c of a trajectory: 0 y(x), 1 y(t), 2 vx(t), 3 vy(t), 4 v(t). */
static void component(const struct trajectory *tr, int c, double *x, double *y)
{
    for (size_t i = 0; i < tr->n; i++) {
        x[i] = c == 0 ? tr->x[i] : tr->t[i];
        y[i] = c <= 1 ? tr->y[i] : c == 2 ? tr->vx[i] : c == 3 ? tr->vy[i]
             : hypot(tr->vx[i], tr->vy[i]);
    }
}

/* Series id's gravity and drag, for `vectors`. */
static void drag_forces(struct plot *p, int id, const struct drag_params *dp,
                        const struct trajectory *tr)
{
    struct task_forces f = task_forces_new(tr->n);
    for (size_t i = 0; i < tr->n; i++)
        f.gy[i] = -dp->launch.g;
    drag_accel_along(dp, tr, f.dx, f.dy);
    task_forces_put(p, id, &f, 1, dp->m);
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct drag_params *dp = args;
    const struct drag_result *r = results;
    char a[32], b[32];
    plot_init(p, title);
    p->cols = 3;
    char line[160], c3[32];
    plot_format(a, sizeof a, r->k);
    snprintf(line, sizeof line, "k = cd \xCF\x81 A / 2m = %s m\xE2\x81\xBB\xC2\xB9", a);
    plot_info(p, line);
    plot_format_error(a, sizeof a, r->R_drag, r->e_drag.x_land);
    plot_format_error(b, sizeof b, r->T_drag, r->e_drag.t_land);
    snprintf(line, sizeof line, "With drag: R = %s m, T = %s s", a, b);
    plot_info(p, line);
    double scale = fmax(fabs(r->x_apogee_drag), fabs(r->y_apogee_drag));
    if (fabs(r->x_apogee_drag) <= 1e-9 * scale)
        plot_format(a, sizeof a, 0);
    else
        plot_format_error(a, sizeof a, r->x_apogee_drag, r->e_drag.x_apogee);
    plot_format_error(b, sizeof b, r->y_apogee_drag, r->e_drag.y_apogee);
    snprintf(line, sizeof line, "    apogee (%s, %s) m", a, b);
    plot_info(p, line);
    plot_format_error(a, sizeof a, r->R_free, r->e_free.x_land);
    plot_format_error(b, sizeof b, r->T_free, r->e_free.t_land);
    snprintf(line, sizeof line, "Without drag: R = %s m, T = %s s", a, b);
    plot_info(p, line);
    if (r->R_free > 0) {
        /* The share's error from both ranges' (relative errors add). */
        double share = 1 - r->R_drag / r->R_free;
        double e = (r->R_drag / r->R_free) *
                   (r->e_drag.x_land / fabs(r->R_drag) + r->e_free.x_land / r->R_free);
        plot_format_error(c3, sizeof c3, 100.0 * share, 100.0 * e);
        snprintf(line, sizeof line, "Drag shortens the range by %s%%", c3);
        plot_info(p, line);
    }
    task_method_line(line, sizeof line, dp->method, dp->dt, dp->rtol);
    plot_info(p, line);
    if (r->shortened && dp->method != INTEGRATE_RK45) {
        snprintf(line, sizeof line, "(%zu steps shortened: strong drag, k|v|\xCE\x94t > %g)",
                 r->shortened, INTEGRATE_MAX_RATE_STEP);
        plot_info(p, line);
    }

    size_t n = r->drag.n > r->free.n ? r->drag.n : r->free.n;
    double *x = mem_malloc(n * sizeof *x), *y = mem_malloc(n * sizeof *y);
    for (int c = 0; c < 5; c++) {
        int pn = plot_panel(p, panels[c].xlabel, panels[c].ylabel);
        p->panels.v[pn].title = mem_strdup(panels[c].title);
        plot_include(p, pn, 0, 0);
        plot_include(p, pn, 1, 0);
        char name[32];
        component(&r->free, c, x, y);
        snprintf(name, sizeof name, "free_%d", c);
        /* One legend for the five panels, on the first. */
        int id = plot_series(p, pn, name, x, y, r->free.n,
                             task_dashed(palette_orange, TASK_LINE_PT),
                             c == 0 ? "Without drag" : NULL);
        plot_series_time(p, id, r->free.t);
        if (c == 0) {
            plot_series_path(p, id, r->free.vx, r->free.vy);
            plot_series_gravity(p, id, dp->launch.g, dp->m);
        }
        component(&r->drag, c, x, y);
        snprintf(name, sizeof name, "drag_%d", c);
        id = plot_series(p, pn, name, x, y, r->drag.n, plot_line(palette_blue, TASK_LINE_PT),
                         c == 0 ? "With drag" : NULL);
        plot_series_time(p, id, r->drag.t);
        if (c == 0) {
            plot_series_path(p, id, r->drag.vx, r->drag.vy);
            drag_forces(p, id, dp, &r->drag);
        }
    }
    free(x);
    free(y);
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&r->drag, dp->m, dp->launch.g);
        energy_add(&f, NULL, p);
    }
}

static void release(void *results)
{
    drag_free(results);
}

/* The drag-free flight and the (shorter) drag flight. */
static double work(const void *args, const void **key)
{
    const struct drag_params *dp = args;
    *key = &dp->dt;
    return 2 * ballistic_flight_time(&dp->launch) / dp->dt;
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "k", .kind = Q_NUMBER, .unit = "1/m",
     .meaning = "the drag factor c_d rho A / 2m"},
    {.name = "R_drag", .kind = Q_NUMBER, .unit = "m", .meaning = "range with drag"},
    {.name = "T_drag", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time with drag"},
    {.name = "x_apogee_drag", .kind = Q_NUMBER, .unit = "m",
     .meaning = "distance of the apogee with drag"},
    {.name = "y_apogee_drag", .kind = Q_NUMBER, .unit = "m",
     .meaning = "height of the apogee with drag"},
    {.name = "R_free", .kind = Q_NUMBER, .unit = "m", .meaning = "range without drag"},
    {.name = "T_free", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time without drag"},
    ENERGY_QUANTITIES(ENERGY_FIELDS ",drag_work"),
};

const struct task task_drag = {
    .number = 9,
    .name = "drag",
    .title = "quadratic air resistance",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct drag_result),
    .check = check,
    .work = work,
    .preset_key = "object",
    .preset_keys = task_object_keys,
    .preset = task_object_preset,
    .run = run,
    .describe = describe,
    .release = release,
};
