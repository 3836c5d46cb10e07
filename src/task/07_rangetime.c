/* Task 7 `rangetime`: the distance from the launch point against time.
 * Panel 1 shows r(t) for every angle, panel 2 y(x) for every angle,
 * continued below the launch height; local maxima of r are marked with
 * triangles and minima with squares on both. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figure/colormap.h"
#include "model/rangetime.h"
#include "task/common.h"
#include "core/mem.h"

struct args {
    double u, g, h;
    struct key_list angles; /* degrees */
    double t_end;
};

#define T struct args
static const struct key_spec keys[] = {
    KEY_U(10, T, u),
    KEY_G(10, T, g),
    KEY_H(0, T, h),
    {.name = "angles", .kind = KEY_LIST, .def_list = "30,45,60,70.5,78,85", .min = 0, .max = 90,
         .unit = "deg", .unit_symbol = TASK_DEG,
         .help = "launch angles, a comma-separated list", TASK_FIELD(T, angles)},
    {.name = "t_end", .kind = KEY_REAL, .def = 2.5, .min = 0, .max = 1e6, .flags = KEY_MIN_OPEN,
         .unit = "s", .help = "time span plotted", TASK_FIELD(T, t_end)},
};
#undef T

static const char *const title_keys[] = {"u", "g", "h", "t_end", NULL};

#define SAMPLES 1000

struct results {
    double t[SAMPLES];
    double *r, *x, *y;        /* SAMPLES a launch angle */
    struct rt_extremum *ext;  /* one a launch angle */
    int *has_ext;             /* 0 when r only grows (no extrema) */
};

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct args *a = args;
    struct results *res = results;
    size_t na = a->angles.n;
    res->r = mem_malloc(na * SAMPLES * sizeof *res->r);
    res->x = mem_malloc(na * SAMPLES * sizeof *res->x);
    res->y = mem_malloc(na * SAMPLES * sizeof *res->y);
    res->ext = mem_calloc(na, sizeof *res->ext);
    res->has_ext = mem_calloc(na, sizeof *res->has_ext);
    quantity_add_records(q, "extrema");
    for (size_t k = 0; k < na; k++) {
        double th = ballistic_deg2rad(a->angles.v[k]);
        rangetime_sample(a->u, th, a->g, a->h, a->t_end, SAMPLES, res->t, res->r + k * SAMPLES,
                         res->x + k * SAMPLES, res->y + k * SAMPLES);
        const struct rt_extremum *e = &res->ext[k];
        if (!(res->has_ext[k] = rangetime_extrema(a->u, th, a->g, a->h, &res->ext[k])))
            continue;
        struct quantity_record *rec = quantity_add_record(q, "extrema");
        quantity_record_set(rec, "theta", e->theta_deg);
        quantity_record_set(rec, "t_max", e->t_max);
        quantity_record_set(rec, "r_max", e->r_max);
        quantity_record_set(rec, "x_max", e->x_max);
        quantity_record_set(rec, "y_max", e->y_max);
        quantity_record_set(rec, "dy_max", e->dy_max);
        quantity_record_set(rec, "t_min", e->t_min);
        quantity_record_set(rec, "r_min", e->r_min);
        quantity_record_set(rec, "x_min", e->x_min);
        quantity_record_set(rec, "y_min", e->y_min);
        quantity_record_set(rec, "dy_min", e->dy_min);
    }
    (void)err;
    return 0;
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct args *a = args;
    const struct results *res = results;
    char text[256], num[32];
    double vx[SAMPLES], vy[SAMPLES];
    plot_init(p, title);
    p->cols = 2;
    int p1 = plot_panel(p, "Time t (s)", "Distance r (m)");
    p->panels.v[p1].title = mem_strdup("Distance from the launch point against time");
    plot_include(p, p1, 0, 0);
    plot_include(p, p1, 1, 0);
    p->panels.v[p1].exact_x = 1; /* 0..t_end */
    int p2 = plot_panel(p, TASK_X_LABEL, TASK_Y_LABEL);
    p->panels.v[p2].title = mem_strdup("Trajectories, continued below the launch height");
    plot_include(p, p2, 0, 0);
    p->main_panel = p2; /* the user's xlim/ylim/labels mean the trajectories */

    struct plot_style maxs = plot_marker(palette_black, DLIST_MARKER_TRIANGLE, TASK_POINT_PT);
    struct plot_style mins = plot_marker(palette_black, DLIST_MARKER_SQUARE, TASK_POINT_PT * 0.9);
    int any = 0;
    int decimals = plot_list_decimals(a->angles.v, a->angles.n);
    double lo = a->angles.v[0], hi = a->angles.v[0];
    for (size_t k = 1; k < a->angles.n; k++) {
        lo = fmin(lo, a->angles.v[k]);
        hi = fmax(hi, a->angles.v[k]);
    }
    for (size_t k = 0; k < a->angles.n; k++) {
        /* Ordered values: the sequential map by angle, darkest the lowest,
         * so a greyscale print keeps their order. */
        struct rgba col = colormap_sequential(hi > lo ? (a->angles.v[k] - lo) / (hi - lo) : 0);
        struct plot_style st = plot_line(col, TASK_LINE_PT * 0.9);
        plot_format_fixed(num, sizeof num, a->angles.v[k], decimals);
        snprintf(text, sizeof text, TASK_THETA " = %s" TASK_DEG, num);
        char name[32];
        snprintf(name, sizeof name, "r_%zu", k);
        plot_series_time(p, plot_series(p, p1, name, res->t, res->r + k * SAMPLES, SAMPLES, st,
                                        text), res->t);
        snprintf(name, sizeof name, "y_%zu", k);
        int id = plot_series(p, p2, name, res->x + k * SAMPLES, res->y + k * SAMPLES, SAMPLES,
                             st, NULL);
        plot_series_time(p, id, res->t);
        double th = ballistic_deg2rad(a->angles.v[k]);
        for (size_t i = 0; i < SAMPLES; i++) {
            vx[i] = a->u * cos(th);
            vy[i] = a->u * sin(th) - a->g * res->t[i];
        }
        plot_series_path(p, id, vx, vy);
        plot_series_gravity(p, id, a->g, NAN);
        if (!res->has_ext[k])
            continue;
        /* Marked where they fall inside the plotted time span. */
        const struct rt_extremum *e = &res->ext[k];
        if (e->t_max <= a->t_end) {
            plot_point(p, p1, e->t_max, e->r_max, maxs, NULL, NULL);
            plot_point_time(p, e->t_max);
            plot_point(p, p2, e->x_max, e->y_max, maxs, NULL, NULL);
            plot_point_time(p, e->t_max);
            any |= 1;
        }
        if (e->t_min <= a->t_end) {
            plot_point(p, p1, e->t_min, e->r_min, mins, NULL, NULL);
            plot_point_time(p, e->t_min);
            plot_point(p, p2, e->x_min, e->y_min, mins, NULL, NULL);
            plot_point_time(p, e->t_min);
            any |= 2;
        }
    }
    if (any & 1)
        plot_legend_entry(p, p1, "Local maximum of r", LEGEND_MARKER, maxs);
    if (any & 2)
        plot_legend_entry(p, p1, "Local minimum of r", LEGEND_MARKER, mins);
}

static void release(void *results)
{
    struct results *res = results;
    free(res->r);
    free(res->x);
    free(res->y);
    free(res->ext);
    free(res->has_ext);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "extrema", .kind = Q_RECORDS, .unit = "degrees (theta), s (t_max, t_min), m",
     .fields = "theta,t_max,r_max,x_max,y_max,dy_max,t_min,r_min,x_min,y_min,dy_min",
     .meaning = "one record per angle whose r(t) has a local maximum and minimum: the "
                "angle, and at each the time, r, x from the launch, y above the ground "
                "and dy = y - h"},
};

const struct task task_rangetime = {
    .number = 7,
    .name = "rangetime",
    .title = "range against time",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct results),
    .run = run,
    .describe = describe,
    .release = release,
};
