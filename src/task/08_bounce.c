/* Task 8 `bounce`: the bouncing ball; its figure draws the path with every
 * contact marked. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/bounce.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

/* The model's inputs, then what the figure alone uses. */
struct args {
    struct bounce_params p;
    double m; /* kg: energy and forces */
    int energy;
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    KEYS_LAUNCH(5, 45, 10, T, p.launch),
    {.name = "e", .kind = KEY_REAL, .def = 0.7, .min = 0, .max = 1, .flags = KEY_MAX_OPEN,
         .unit = "", .help = "coefficient of restitution", TASK_FIELD(T, p.e)},
    {.name = "bounces", .kind = KEY_INT, .def = 6, .min = 0, .max = 10000, .unit = "",
         .help = "rebounds before the run stops", TASK_FIELD(T, p.bounces)},
    KEY_DT(0.01, "time step", T, p.dt),
    KEY_M(T, m),
    KEY_ENERGY(T, energy),
};
#undef T

static const char *const title_keys[] = {"u", "theta", "h", "e", "dt", NULL};

/* The time of the whole run: the first flight plus the rebounds, 2 e^n
 * v1 / g each for n = 1..bounces (a finite geometric sum: e close to 1
 * with few bounces is short). Each leg ends with one partial step. */
static double bouncing_time(const struct bounce_params *bp)
{
    const struct launch *l = &bp->launch;
    double e = bp->e, g = l->g, n = bp->bounces;
    double v1 = sqrt(pow(l->u * sin(l->theta), 2) + 2 * g * l->h);
    double rebounds = e > 0 ? 2 * v1 / g * e * (1 - pow(e, n)) / (1 - e) : 0;
    double legs = e > 0 ? n + 1 : 1;
    return ballistic_flight_time(l) + rebounds + legs * bp->dt;
}

static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct bounce_params *bp = args;
    if (task_check_takes_off(&bp->launch, bad, err))
        return -1;
    return task_steps_fit(bouncing_time(bp), &bp->dt, "bouncing", bad, err);
}

static double work(const void *args, const void **key)
{
    const struct bounce_params *bp = args;
    *key = &bp->dt;
    return bouncing_time(bp) / bp->dt;
}

/* The path with each contact twice, arriving and leaving (v_y turned
 * round and scaled by e), so that what lies between two points (time
 * marks, arrows) is always on one parabola. */
static void path_twice(const struct bounce_params *bp, const struct bounce_result *r,
                       struct trajectory *twice)
{
    memset(twice, 0, sizeof *twice);
    for (size_t i = 0, n = 0; i < r->path.n; i++) {
        struct integrate_state s = {r->path.t[i], r->path.x[i], r->path.y[i], r->path.vx[i],
                                r->path.vy[i]};
        integrate_trajectory_push(twice, s);
        if (n < r->ncontacts && s.t == r->contacts[n] && ++n < r->ncontacts) {
            s.vy = -s.vy * bp->e;
            integrate_trajectory_push(twice, s);
        }
    }
}

/* energy = on: into q or p (energy_add), with each bounce's loss. */
static void energy(const struct args *a, const struct bounce_result *r, struct quantities *q,
                   struct plot *p)
{
    struct trajectory twice;
    path_twice(&a->p, r, &twice);
    struct energy_flight f = energy_flight_of(&twice, a->m, a->p.launch.g);
    f.e = a->p.e > 0 ? a->p.e : 1e-300; /* a stop at the first contact loses nothing after */
    energy_add(&f, q, p);
    if (q) {
        /* Each contact's loss, (1 - e^2) of its vertical kinetic energy. */
        double *loss = mem_malloc((r->ncontacts ? r->ncontacts : 1) * sizeof *loss);
        size_t n = 0;
        for (size_t i = 1; i < twice.n; i++)
            if (twice.t[i] == twice.t[i - 1])
                loss[n++] = 0.5 * a->m * twice.vy[i - 1] * twice.vy[i - 1] *
                            (1 - a->p.e * a->p.e);
        quantity_add_list(q, "bounce_losses", loss, n);
        free(loss);
    }
    integrate_trajectory_free(&twice);
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    struct bounce_result *r = results;
    if (bounce_run(args, r, err))
        return -1;
    quantity_add_list(q, "contacts", r->contacts, r->ncontacts);
    quantity_add(q, "x_end", r->x_end);
    quantity_add(q, "t_end", r->t_end);
    if (((const struct args *)args)->energy)
        energy(args, r, q, NULL);
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct bounce_params *bp = args;
    const struct bounce_result *r = results;
    char text[256], a[32], b[32];
    plot_init(p, title);
    int pn = task_ground_panel(p);
    snprintf(text, sizeof text, "Path: e = %g, %zu rebound%s", bp->e, r->ncontacts - 1,
             r->ncontacts == 2 ? "" : "s");
    struct trajectory twice;
    path_twice(bp, r, &twice);
    task_path(p, pn, "path", &twice, bp->launch.g, ((const struct args *)args)->m,
              plot_line(palette_blue, TASK_LINE_PT), text);
    integrate_trajectory_free(&twice);
    plot_format(a, sizeof a, r->t_end);
    plot_format(b, sizeof b, r->x_end);
    snprintf(text, sizeof text, "Contacts: %zu, the last at t = %s s, x = %s m", r->ncontacts,
             a, b);
    /* The contacts as a marker-only series: thinned like per-step markers
     * when many bounces crowd them. */
    struct plot_style st = plot_marker(palette_vermillion, DLIST_MARKER_CIRCLE, TASK_POINT_PT);
    double *zero = mem_calloc(r->ncontacts, sizeof *zero);
    int cid = plot_series(p, pn, "contacts", r->contact_x, zero, r->ncontacts, st, text);
    p->series.v[cid].steps = 1;
    plot_series_time(p, cid, r->contacts);
    p->series.v[cid].marks = 1;
    free(zero);
    if (bp->e == 0)
        p->note = mem_strdup("e = 0: the ball does not rebound; it stops at its first contact");
    if (((const struct args *)args)->energy)
        energy(args, r, NULL, p);
}

static void release(void *results)
{
    bounce_free(results);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "contacts", .kind = Q_LIST, .unit = "s",
     .meaning = "the times of the contacts with the ground"},
    {.name = "x_end", .kind = Q_NUMBER, .unit = "m", .meaning = "distance at the last contact"},
    {.name = "t_end", .kind = Q_NUMBER, .unit = "s", .meaning = "time of the last contact"},
    ENERGY_QUANTITIES(ENERGY_FIELDS ",bounce_loss"),
    {.name = "bounce_losses", .kind = Q_LIST, .unit = "J", .when = "energy = on",
     .meaning = "the energy each contact takes, (1 - e^2) m v_y^2 / 2"},
};

const struct task task_bounce = {
    .number = 8,
    .name = "bounce",
    .title = "bouncing ball",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct bounce_result),
    .check = check,
    .work = work,
    .run = run,
    .describe = describe,
    .release = release,
};
