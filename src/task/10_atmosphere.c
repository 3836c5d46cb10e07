/* Task 10 `atmosphere` (the challenge's first extension): quadratic drag in
 * air that thins with height. Three flights from one launch: no drag, drag
 * at the constant density rho0, drag in the thinning atmosphere. Panels:
 * the three trajectories; the density along the two drag paths against
 * altitude, their apogees marked; speed against time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/atmosphere.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

/* The model's inputs, then what the figure alone uses. */
struct args {
    struct atmosphere_params p;
    int energy;
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    KEYS_LAUNCH(300, 45, 0, T, p.launch),
    {.name = "cd", .kind = KEY_REAL, .def = 0.5, .min = 0, .max = 1e6, .unit = "",
         .help = "drag coefficient", TASK_FIELD(T, p.cd)},
    {.name = "A", .kind = KEY_REAL, .def = 0.01, .min = 0, .max = 1e6, .unit = "m^2",
         .unit_symbol = "m\xC2\xB2", .help = "cross-sectional area", TASK_FIELD(T, p.A)},
    {.name = "m", .kind = KEY_REAL, .def = 10, .min = 0, .max = 1e9, .flags = KEY_MIN_OPEN,
         .unit = "kg", .help = "mass", TASK_FIELD(T, p.m)},
    KEY_DT_METHOD(0.01, T, p.dt),
    KEY_METHOD(T, p.method),
    KEY_RTOL(T, p.rtol),
    KEY_OBJECT(T, p.object),
    {.name = "rho0", .kind = KEY_REAL, .def = 1.225, .min = 0, .max = 1e5, .unit = "kg/m^3",
         .unit_symbol = "kg/m\xC2\xB3", .symbol = "\xCF\x81\xE2\x82\x80",
         .help = "air density at the ground (y = 0); isa scales the standard to it",
         TASK_FIELD(T, p.rho0)},
    {.name = "atmosphere", .kind = KEY_CHOICE, .unit = "",
         .help = "density model: isothermal (rho0 exp(-y/H)) or isa (U.S. Standard Atmosphere "
             "1976 by geometric height, 0 above 86 km, with its own g0 = 9.80665)",
         .choices = "isothermal,isa", TASK_FIELD(T, p.model)},
    {.name = "T0", .kind = KEY_REAL, .def = 288.15, .min = 0, .max = 1e12,
         .flags = KEY_MIN_OPEN, .unit = "K", .symbol = "T\xE2\x82\x80",
         .help = "temperature of the isothermal atmosphere (isa ignores it)",
         TASK_FIELD(T, p.T0)},
    {.name = "gravity", .kind = KEY_CHOICE, .unit = "",
         .help = "uniform, or inverse_square: g R^2/(R+y)^2, R = R_planet, over flat ground",
         .choices = "uniform,inverse_square", TASK_FIELD(T, p.gravity)},
    {.name = "R_planet", .kind = KEY_REAL, .def = 6.371e6, .min = 0, .max = 1e12,
         .flags = KEY_MIN_OPEN, .unit = "m",
         .help = "planet radius, for inverse-square gravity", TASK_FIELD(T, p.R_planet)},
    KEY_ENERGY(T, energy),
};
#undef T
_Static_assert(sizeof(enum atmosphere_model) == sizeof(int) && sizeof(enum atmosphere_gravity) == sizeof(int),
               "choice keys fill ints");

static const char *const title_keys[] = {"u", "theta", "h", "object", "cd", "A", "m", "rho0",
                                         "atmosphere", NULL};

/* The three flights took more than the step budget at dt, and not
 * because drag shortened the steps: fly them with a coarser step to learn
 * how long they are, and name the dt that fits. */
static int name_dt(const struct atmosphere_params *ap, const void **bad, struct ap_err *err)
{
    *bad = &ap->dt;
    struct atmosphere_params probe = *ap;
    struct atmosphere_result r;
    struct ap_err e;
    for (int i = 0; i < 6; i++) {
        probe.dt *= 16;
        if (atmosphere_run(&probe, &r, &e) != 0)
            continue;
        double span = r.T_free + r.T_const + r.T_alt;
        atmosphere_free(&r);
        /* The flights' length depends on dt near escape: a suggestion is
         * only made once it has been flown within the budget. */
        struct atmosphere_params try = *ap;
        try.dt = fmax(span / INTEGRATE_BUDGET_STEPS * 1.05, ap->dt * 1.5);
        for (int j = 0; j < 8 && try.dt < probe.dt; j++, try.dt *= 1.5) {
            if (atmosphere_run(&try, &r, &e) == 0) {
                atmosphere_free(&r);
                return err_fail(err, "dt = %g s takes more than the %u million steps an item "
                               "may take for the three flights (%.4g s in all): use dt >= "
                               "%.2g s", ap->dt, INTEGRATE_BUDGET_STEPS / 1000000u, span,
                               try.dt * 1.005);
            }
        }
        return err_fail(err, "dt = %g s takes more than the %u million steps an item may take "
                       "for the three flights; dt = %g s fits", ap->dt,
                       INTEGRATE_BUDGET_STEPS / 1000000u, probe.dt);
    }
    return err_fail(err, "dt = %g s takes more than the %u million steps an item may take for "
                   "the three flights; even dt = %g s does not fit", ap->dt,
                   INTEGRATE_BUDGET_STEPS / 1000000u, probe.dt);
}

/* As task 9, with the three flights on one step budget. */
static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct atmosphere_params *ap = args;
    const struct launch *l = &ap->launch;
    /* Drag makes a flight shorter, save a light ball sinking from h, so
     * three drag-free flights are the first estimate of the steps. */
    if (task_check_takes_off(l, bad, err) ||
        task_steps_fit(3 * ballistic_flight_time(l), &ap->dt, "the three flights", bad, err))
        return -1;
    double v_esc = atmosphere_escape_speed(ap), vy = l->u * sin(l->theta);
    if (!(vy < v_esc)) {
        *bad = &l->u;
        return err_fail(err, "the vertical launch speed u sin(theta) = %g m/s reaches the escape "
                       "speed, %.6g m/s from h = %g m with inverse-square gravity (g = %g "
                       "m/s^2, R_planet = %g m): the drag-free ball never comes down", vy,
                       v_esc, l->h, l->g, ap->R_planet);
    }
    /* Inverse-square gravity makes the drag-free flight longer than the
     * uniform estimate, and near the escape speed far longer than the drag
     * flights (days against minutes). When it alone is over the budget,
     * the item is refused without flying it at dt first (4 million steps
     * for nothing); name_dt flies coarser steps to name a dt that fits. */
    if (atmosphere_free_flight_time(ap) / ap->dt > INTEGRATE_BUDGET_STEPS)
        return name_dt(ap, bad, err);
    if (ap->model == ATMOSPHERE_ISOTHERMAL && !(atmosphere_scale_height(ap->T0, l->g) > 0)) {
        *bad = &ap->T0;
        return err_fail(err, "T0 = %g K gives a scale height H = R T0 / (M g) of %g m: the air "
                       "would vanish at the ground", ap->T0, atmosphere_scale_height(ap->T0, l->g));
    }
    double k0 = ap->cd * ap->rho0 * ap->A / (2 * ap->m);
    if (!(k0 * l->u * l->u < 1e300)) {
        *bad = &ap->m;
        return err_fail(err, "the drag constant k = cd rho0 A / (2 m) is too large (%g 1/m) "
                       "for numbers to hold: use a heavier ball (m) or less drag (cd, rho0, A)",
                       k0);
    }
    struct atmosphere_result r;
    if (atmosphere_run(ap, &r, err)) {
        if (!r.over_budget_by_drag)
            return name_dt(ap, bad, err);
        *bad = &ap->cd;
        return -1;
    }
    atmosphere_free(&r);
    return 0;
}

struct results {
    struct atmosphere_result r;
    /* The density at every step of the two drag paths. */
    double *rho_const, *rho_alt;
    double rho_apogee_alt;
};

/* energy = on: the thinning air's flight, into q or p (energy_add). */
static void energy(const struct atmosphere_params *ap, const struct atmosphere_result *r,
                   struct quantities *q, struct plot *p)
{
    struct energy_flight f = energy_flight_of(&r->alt, ap->m, ap->launch.g);
    if (ap->gravity == ATMOSPHERE_G_INVERSE_SQUARE)
        f.R = ap->R_planet;
    energy_add(&f, q, p);
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct atmosphere_params *ap = args;
    struct results *res = results;
    struct atmosphere_result *r = &res->r;
    struct atmosphere_params with = *ap;
    with.work = ((const struct args *)args)->energy; /* the panel's drag work */
    if (atmosphere_run(&with, r, err))
        return -1;
    quantity_add_error(q, "R_free", r->R_free, r->e[0].x_land);
    quantity_add_error(q, "R_const", r->R_const, r->e[1].x_land);
    quantity_add_error(q, "R_alt", r->R_alt, r->e[2].x_land);
    quantity_add_error(q, "T_free", r->T_free, r->e[0].t_land);
    quantity_add_error(q, "T_const", r->T_const, r->e[1].t_land);
    quantity_add_error(q, "T_alt", r->T_alt, r->e[2].t_land);
    quantity_add_error(q, "y_apogee_const", r->y_apogee_const, r->e[1].y_apogee);
    quantity_add_error(q, "y_apogee_alt", r->y_apogee_alt, r->e[2].y_apogee);
    if (ap->model == ATMOSPHERE_ISOTHERMAL)
        quantity_add(q, "H", r->H);
    res->rho_const = mem_malloc(r->cnst.n * sizeof *res->rho_const);
    for (size_t i = 0; i < r->cnst.n; i++)
        res->rho_const[i] = ap->rho0;
    res->rho_alt = mem_malloc(r->alt.n * sizeof *res->rho_alt);
    atmosphere_density_along(ap, &r->alt, res->rho_alt);
    res->rho_apogee_alt = atmosphere_density(ap, r->y_apogee_alt);
    if (((const struct args *)args)->energy)
        energy(args, r, q, NULL);
    return 0;
}

/* Speed against time of a path, into x and y (path->n each). */
static void speed(const struct trajectory *path, double *x, double *y)
{
    for (size_t i = 0; i < path->n; i++) {
        x[i] = path->t[i];
        y[i] = hypot(path->vx[i], path->vy[i]);
    }
}

static void info(const struct atmosphere_params *ap, const struct results *res, struct plot *p)
{
    const struct atmosphere_result *r = &res->r;
    char line[200], a[32], b[32], c[32];
    if (ap->model == ATMOSPHERE_ISOTHERMAL) {
        plot_format(a, sizeof a, r->H);
        /* T0 as typed (288.15 K), unless it needs a power of ten. */
        if (ap->T0 < 1e5)
            snprintf(b, sizeof b, "%g", ap->T0);
        else
            plot_format(b, sizeof b, ap->T0);
        snprintf(line, sizeof line, "\xCF\x81(y) = \xCF\x81\xE2\x82\x80 exp(\xE2\x88\x92y/H), "
                 "H = %s m (T\xE2\x82\x80 = %s K)", a, b);
    } else {
        snprintf(line, sizeof line, "\xCF\x81(y): US Standard Atmosphere 1976, "
                 "\xCF\x81(0) = \xCF\x81\xE2\x82\x80");
    }
    plot_info(p, line);
    const double R[3] = {r->R_free, r->R_const, r->R_alt}, Tf[3] = {r->T_free, r->T_const,
                                                                    r->T_alt};
    const double ya[3] = {NAN, r->y_apogee_const, r->y_apogee_alt};
    static const char *const what[3] = {"No drag", "Constant \xCF\x81\xE2\x82\x80",
                                        "Thinning air"};
    for (int i = 0; i < 3; i++) {
        plot_format_error(a, sizeof a, R[i], r->e[i].x_land);
        plot_format_error(b, sizeof b, Tf[i], r->e[i].t_land);
        int n = snprintf(line, sizeof line, "%s: R = %s m, T = %s s", what[i], a, b);
        if (i) {
            plot_format_error(c, sizeof c, ya[i], r->e[i].y_apogee);
            snprintf(line + n, sizeof line - (size_t)n, ", apogee %s m", c);
        }
        plot_info(p, line);
    }
    if (r->R_const > 0) {
        double ratio = r->R_alt / r->R_const;
        double e = ratio * (r->e[2].x_land / r->R_alt + r->e[1].x_land / r->R_const);
        plot_format_error(a, sizeof a, 100.0 * (ratio - 1), 100.0 * e);
        snprintf(line, sizeof line, "Thinning air adds %s%% to the range", a);
        plot_info(p, line);
    }
    task_method_line(line, sizeof line, ap->method, ap->dt, ap->rtol);
    plot_info(p, line);
    if (ap->gravity == ATMOSPHERE_G_INVERSE_SQUARE) {
        plot_format(a, sizeof a, ap->R_planet / 1e3);
        snprintf(line, sizeof line, "g(y) = g R\xC2\xB2 / (R + y)\xC2\xB2, R = %s km", a);
        plot_info(p, line);
    }
    if (r->shortened && ap->method != INTEGRATE_RK45) {
        snprintf(line, sizeof line, "(%zu steps shortened: strong drag, k|v|\xCE\x94t > %g)",
                 r->shortened, INTEGRATE_MAX_RATE_STEP);
        plot_info(p, line);
    }
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct atmosphere_params *ap = args;
    const struct results *res = results;
    const struct atmosphere_result *r = &res->r;
    plot_init(p, title);
    p->cols = 2;
    info(ap, res, p);
    /* Gravity falls off with height but the ground stays flat: a range past
     * the planet's circumference is no flight over it (task 11 is). */
    double around = 2 * M_PI * ap->R_planet;
    if (ap->gravity == ATMOSPHERE_G_INVERSE_SQUARE && r->R_free > around) {
        char a[32], b[32], note[320];
        plot_format(a, sizeof a, r->R_free / 1e3);
        plot_format(b, sizeof b, around / 1e3);
        snprintf(note, sizeof note, "the drag-free range, %s km, passes the planet's "
                 "circumference, %s km: with gravity = inverse_square the ground is still "
                 "flat here, so this is no flight over a planet (task 11 flies one)", a, b);
        p->note = mem_strdup(note);
    }

    const struct trajectory *paths[3] = {&r->free, &r->cnst, &r->alt};
    static const char *const names[3] = {"free", "const", "alt"};
    static const char *const legends[3] = {"No drag", "Drag, constant \xCF\x81\xE2\x82\x80",
                                           "Drag, thinning air"};
    const struct plot_style styles[3] = {task_dashed(palette_orange, TASK_LINE_PT),
                                         plot_line(palette_blue, TASK_LINE_PT),
                                         task_long_dashed(palette_vermillion, TASK_LINE_PT)};
    int p1 = task_ground_panel(p);
    p->panels.v[p1].title = mem_strdup("Trajectories");
    for (int i = 0; i < 3; i++) {
        int id = task_path(p, p1, names[i], paths[i], ap->launch.g, ap->m, styles[i],
                           legends[i]);
        struct task_forces f = task_forces_new(paths[i]->n);
        atmosphere_accel_along(ap, i, paths[i], f.gy, f.dx, f.dy);
        task_forces_put(p, id, &f, i > 0, ap->m);
    }

    int p2 = plot_panel(p, "Altitude y (m)", "Air density \xCF\x81 (kg/m\xC2\xB3)");
    p->panels.v[p2].title = mem_strdup("Density along the drag paths");
    plot_include(p, p2, 0, 0);
    plot_include(p, p2, 1, 0);
    /* Up to the apogee and back down the same curve: the balls of the
     * animation climb and fall along it. */
    int id = plot_series(p, p2, "rho_const", r->cnst.y, res->rho_const, r->cnst.n, styles[1],
                         NULL);
    plot_series_time(p, id, r->cnst.t);
    id = plot_series(p, p2, "rho_alt", r->alt.y, res->rho_alt, r->alt.n, styles[2], NULL);
    plot_series_time(p, id, r->alt.t);
    char text[96], a[32];
    plot_format_error(a, sizeof a, r->y_apogee_const, r->e[1].y_apogee);
    snprintf(text, sizeof text, "apogee %s m", a);
    plot_point(p, p2, r->y_apogee_const, ap->rho0,
               plot_marker(palette_blue, DLIST_MARKER_CIRCLE, TASK_POINT_PT), text, NULL);
    plot_point_time(p, r->t_apogee_const);
    plot_format_error(a, sizeof a, r->y_apogee_alt, r->e[2].y_apogee);
    snprintf(text, sizeof text, "apogee %s m", a);
    plot_point(p, p2, r->y_apogee_alt, res->rho_apogee_alt,
               plot_marker(palette_vermillion, DLIST_MARKER_DIAMOND, TASK_POINT_PT * 1.15), text,
               NULL);
    plot_point_time(p, r->t_apogee_alt);

    int p3 = plot_panel(p, "Time t (s)", "Speed |v| (m/s)");
    p->panels.v[p3].title = mem_strdup("Speed against time");
    plot_include(p, p3, 0, 0);
    plot_include(p, p3, 1, 0);
    size_t n = 0;
    for (int i = 0; i < 3; i++)
        n = paths[i]->n > n ? paths[i]->n : n;
    double *x = mem_malloc(n * sizeof *x), *y = mem_malloc(n * sizeof *y);
    for (int i = 0; i < 3; i++) {
        char name[32];
        snprintf(name, sizeof name, "speed_%s", names[i]);
        speed(paths[i], x, y);
        plot_series_time(p, plot_series(p, p3, name, x, y, paths[i]->n, styles[i], NULL),
                         paths[i]->t);
    }
    free(x);
    free(y);
    if (((const struct args *)args)->energy)
        energy(ap, r, NULL, p);
}

static void release(void *results)
{
    struct results *res = results;
    atmosphere_free(&res->r);
    free(res->rho_const);
    free(res->rho_alt);
}

/* The three flights, each at most a drag-free one's length (the check's
 * first estimate too). */
static double work(const void *args, const void **key)
{
    const struct atmosphere_params *ap = args;
    *key = &ap->dt;
    return 3 * ballistic_flight_time(&ap->launch) / ap->dt;
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "R_free", .kind = Q_NUMBER, .unit = "m", .meaning = "range without drag"},
    {.name = "R_const", .kind = Q_NUMBER, .unit = "m",
     .meaning = "range with drag at the constant density rho0"},
    {.name = "R_alt", .kind = Q_NUMBER, .unit = "m",
     .meaning = "range with drag in the thinning air"},
    {.name = "T_free", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time without drag"},
    {.name = "T_const", .kind = Q_NUMBER, .unit = "s",
     .meaning = "flight time at the constant density"},
    {.name = "T_alt", .kind = Q_NUMBER, .unit = "s",
     .meaning = "flight time in the thinning air"},
    {.name = "y_apogee_const", .kind = Q_NUMBER, .unit = "m",
     .meaning = "height of the apogee at the constant density"},
    {.name = "y_apogee_alt", .kind = Q_NUMBER, .unit = "m",
     .meaning = "height of the apogee in the thinning air"},
    {.name = "H", .kind = Q_NUMBER, .unit = "m", .when = "atmosphere = isothermal",
     .meaning = "the scale height R T0 / (M g)"},
    ENERGY_QUANTITIES(ENERGY_FIELDS ",drag_work"),
};

const struct task task_atmosphere = {
    .number = 10,
    .name = "atmosphere",
    .title = "drag in air that thins with height",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct results),
    .check = check,
    .work = work,
    .preset_key = "object",
    .preset_keys = task_object_keys,
    .preset = task_object_preset,
    .run = run,
    .describe = describe,
    .release = release,
};
