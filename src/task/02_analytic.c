/* Task 2 `analytic`: the exact trajectory from an equally spaced x array;
 * its figure marks the apogee, labelled with its coordinates, and the
 * range. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/analytic.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

struct analytic_args {
    struct launch launch;
    int points;
    double m; /* kg: energy and forces */
    int energy;
};
_Static_assert(offsetof(struct analytic_args, launch) == 0, "task_check_launch reads the launch first");

static const struct key_spec keys[] = {
    KEYS_LAUNCH(10, 42, 1, struct analytic_args, launch),
    {.name = "points", .kind = KEY_INT, .def = 2000, .min = 2, .max = 1e6, .unit = "",
         .help = "samples of the equally spaced x array",
         TASK_FIELD(struct analytic_args, points)},
    KEY_M(struct analytic_args, m),
    KEY_ENERGY(struct analytic_args, energy),
};

static const char *const title_keys[] = {"u", "theta", "h", "g", NULL};

/* The velocity at each sample (malloc'd into *vx, *vy). */
static void velocities(const struct launch *l, const struct analytic_result *r, double **vx,
                       double **vy)
{
    *vx = mem_malloc((r->n ? r->n : 1) * sizeof **vx);
    *vy = mem_malloc((r->n ? r->n : 1) * sizeof **vy);
    for (size_t i = 0; i < r->n; i++) {
        (*vx)[i] = l->u * cos(l->theta);
        (*vy)[i] = l->u * sin(l->theta) - l->g * r->t[i];
    }
}

/* energy = on: into q or p (energy_add). */
static void energy(const struct analytic_args *a, const struct analytic_result *r,
                   struct quantities *q, struct plot *p)
{
    double *vx, *vy;
    velocities(&a->launch, r, &vx, &vy);
    struct energy_flight f = {.t = r->t, .y = r->y, .vx = vx, .vy = vy, .n = r->n, .m = a->m,
                              .g = a->launch.g};
    energy_add(&f, q, p);
    free(vx);
    free(vy);
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct analytic_args *a = args;
    struct analytic_result *r = results;
    analytic_run(&a->launch, (size_t)a->points, r);
    quantity_add(q, "R", r->R);
    quantity_add(q, "T", r->T);
    quantity_add(q, "x_apogee", r->xa);
    quantity_add(q, "y_apogee", r->ya);
    if (a->energy)
        energy(a, r, q, NULL);
    (void)err;
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct analytic_result *r = results;
    char text[256], ann[128], a[32], b[32];
    plot_init(p, title);
    int pn = task_ground_panel(p);

    int id = plot_series(p, pn, "trajectory", r->x, r->y, r->n,
                         plot_line(palette_blue, TASK_LINE_PT), "Trajectory");
    plot_series_time(p, id, r->t);
    const struct launch *l = &((const struct analytic_args *)args)->launch;
    double *vx, *vy;
    velocities(l, r, &vx, &vy);
    plot_series_path(p, id, vx, vy);
    plot_series_gravity(p, id, l->g, ((const struct analytic_args *)args)->m);
    free(vx);
    free(vy);

    double scale = fmax(fabs(r->xa), fabs(r->ya));
    plot_format_scaled(a, sizeof a, r->xa, scale);
    plot_format_scaled(b, sizeof b, r->ya, scale);
    snprintf(text, sizeof text, "Apogee (%s, %s) m", a, b);
    snprintf(ann, sizeof ann, "(%s, %s) m", a, b);
    plot_point(p, pn, r->xa, r->ya,
               plot_marker(palette_vermillion, DLIST_MARKER_CIRCLE, TASK_POINT_PT), ann, text);
    /* x grows evenly with time: the apogee is reached at T xa / R. */
    plot_point_time(p, r->R > 0 ? r->T * r->xa / r->R : 0);

    plot_format(a, sizeof a, r->R);
    plot_format(b, sizeof b, r->T);
    snprintf(text, sizeof text, "Range R = %s m (T = %s s)", a, b);
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r->R, 0,
               plot_marker(palette_green, DLIST_MARKER_DIAMOND, TASK_POINT_PT * 1.15), ann, text);
    plot_point_time(p, r->T);
    if (((const struct analytic_args *)args)->energy)
        energy(args, r, NULL, p);
}

static void release(void *results)
{
    analytic_free(results);
}

static double work(const void *args, const void **key)
{
    const struct analytic_args *a = args;
    *key = &a->points;
    return a->points;
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "R", .kind = Q_NUMBER, .unit = "m", .meaning = "range"},
    {.name = "T", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time"},
    {.name = "x_apogee", .kind = Q_NUMBER, .unit = "m", .meaning = "distance of the apogee"},
    {.name = "y_apogee", .kind = Q_NUMBER, .unit = "m", .meaning = "height of the apogee"},
    ENERGY_QUANTITIES(ENERGY_FIELDS),
};

const struct task task_analytic = {
    .number = 2,
    .name = "analytic",
    .title = "exact trajectory and apogee",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct analytic_args),
    .results_size = sizeof(struct analytic_result),
    .check = task_check_launch,
    .work = work,
    .run = run,
    .describe = describe,
    .release = release,
};
