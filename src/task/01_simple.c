/* Task 1 `simple`: the fixed-step model; its figure shows the stepped
 * points joined by the curve, launch and landing marked, T and R in the
 * legend. */
#include <stdio.h>

#include "model/simple.h"
#include "task/common.h"
#include "task/energy.h"

/* The model's inputs, then what the figure alone uses. */
struct args {
    struct simple_params p;
    double m; /* kg: energy and forces */
    int energy;
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    KEYS_LAUNCH(20, 45, 2, T, p.launch),
    KEY_DT(0.02, "time step of the fixed-step model", T, p.dt),
    KEY_M(T, m),
    KEY_ENERGY(T, energy),
};
#undef T

static const char *const title_keys[] = {"u", "theta", "h", "g", "dt", NULL};

/* A launch that takes off, in at most INTEGRATE_BUDGET_STEPS steps of dt. */
static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct simple_params *sp = args;
    if (task_check_takes_off(&sp->launch, bad, err))
        return -1;
    return task_steps_fit(ballistic_flight_time(&sp->launch), &sp->dt, "flight", bad, err);
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    struct simple_result *r = results;
    if (simple_run(args, r, err))
        return -1;
    quantity_add(q, "T", r->T);
    quantity_add(q, "R", r->R);
    quantity_add(q, "steps", (double)r->steps);
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&r->path, ((const struct args *)args)->m,
                                                  ((const struct args *)args)->p.launch.g);
        energy_add(&f, q, NULL);
    }
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct simple_params *sp = args;
    const struct simple_result *r = results;
    double m = ((const struct args *)args)->m;
    char text[256], a[32], b[32];
    plot_init(p, title);
    int pn = task_ground_panel(p);

    struct plot_style st = plot_line(palette_blue, TASK_LINE_PT * 0.8);
    st.marker = 1;
    st.shape = DLIST_MARKER_CIRCLE;
    st.marker_pt = TASK_STEP_PT;
    plot_format_input(a, sizeof a, sp->dt);
    snprintf(text, sizeof text, "Fixed-step model: \xCE\x94t = %s s, %zu steps", a, r->steps);
    int id = task_path(p, pn, "trajectory", &r->path, sp->launch.g, m, st, text);
    p->series.v[id].steps = 1;

    plot_format_input(a, sizeof a, sp->launch.h);
    snprintf(text, sizeof text, "Launch (0, %s) m", a);
    plot_point(p, pn, 0, sp->launch.h,
               plot_marker(palette_green, DLIST_MARKER_SQUARE, TASK_POINT_PT), NULL, text);

    plot_format(a, sizeof a, r->R);
    plot_format(b, sizeof b, r->T);
    snprintf(text, sizeof text, "Landing: R = %s m, T = %s s", a, b);
    char ann[64];
    snprintf(ann, sizeof ann, "R = %s m", a);
    plot_point(p, pn, r->R, 0, plot_marker(palette_vermillion, DLIST_MARKER_DIAMOND,
                                           TASK_POINT_PT * 1.15), ann, text);
    plot_point_time(p, r->T);
    if (((const struct args *)args)->energy) {
        struct energy_flight f = energy_flight_of(&r->path, m, sp->launch.g);
        energy_add(&f, NULL, p);
    }
}

static void release(void *results)
{
    simple_free(results);
}

static double work(const void *args, const void **key)
{
    const struct simple_params *sp = args;
    *key = &sp->dt;
    return ballistic_flight_time(&sp->launch) / sp->dt;
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "T", .kind = Q_NUMBER, .unit = "s", .meaning = "flight time"},
    {.name = "R", .kind = Q_NUMBER, .unit = "m", .meaning = "range"},
    {.name = "steps", .kind = Q_NUMBER, .unit = "",
     .meaning = "steps of dt taken (the last one cut at the ground)"},
    ENERGY_QUANTITIES(ENERGY_FIELDS),
};

const struct task task_simple = {
    .number = 1,
    .name = "simple",
    .title = "fixed-step model",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct simple_result),
    .check = check,
    .work = work,
    .run = run,
    .describe = describe,
    .release = release,
};
