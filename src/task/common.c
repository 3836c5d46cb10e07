/* The checks and figure pieces the task files share. */
#include "task/common.h"
#include "core/mem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int task_check_reach(const double *u_key, double h, const double *g, const double *theta,
                     const void **bad, struct ap_err *err)
{
    double u = *u_key;
    double R_max = (u / *g) * sqrt(u * u + 2 * *g * h), y_max = h + u * u / (2 * *g);
    double T = theta ? ballistic_flight_time(&(struct launch){u, *theta, h, *g}) : 0;
    /* A speed so small (u = 1e-320) that the reach is below any scale an
     * axis can label, or not a normal number at all. */
    if (!(u >= 1e-100) || !(R_max >= 1e-100)) {
        *bad = u_key;
        return err_fail(err, "u = %g m/s is too slow: the flight's reach (%g m) is below any "
                            "length a figure can show; use u >= 1e-100 m/s (speeds in m/s: "
                            "0.5 is a gentle toss)", u, R_max);
    }
    if (isfinite(R_max) && isfinite(y_max) && isfinite(T) && R_max < 1e100 && T < 1e100)
        return 0;
    *bad = g;
    return err_fail(err, "g = %g m/s^2 is too weak for u = %g m/s: the flight's reach "
                        "(%g m) or time (%g s) is not a number a figure can show", *g, u, R_max,
                   T);
}

int task_check_takes_off(const struct launch *l, const void **bad, struct ap_err *err)
{
    if (l->h == 0 && l->theta <= 0) {
        *bad = &l->theta;
        return err_fail(err, "with h = 0 the ball must be launched upwards (theta > 0); "
                            "it lands the moment it leaves otherwise");
    }
    return task_check_reach(&l->u, l->h, &l->g, &l->theta, bad, err);
}

int task_check_launch(const void *args, const void **bad, struct ap_err *err)
{
    return task_check_takes_off(args, bad, err);
}

int task_check_target(const void *args, const void **bad, struct ap_err *err)
{
    const struct target_params *tp = args;
    return task_check_reach(&tp->u, tp->h, &tp->g, NULL, bad, err);
}

int task_steps_fit(double span, const double *dt, const char *what, const void **bad,
                   struct ap_err *err)
{
    double steps = ceil(span / *dt);
    if (steps <= INTEGRATE_BUDGET_STEPS)
        return 0;
    *bad = dt;
    return err_fail(err, "dt = %g s takes %.3g million steps for %.4g s of %s, more than the "
                   "%u million an item may take: use dt >= %.2g s", *dt, steps / 1e6, span,
                   what, INTEGRATE_BUDGET_STEPS / 1000000u, span / INTEGRATE_BUDGET_STEPS * 1.005);
}

const char *task_method_name(enum integrate_method m)
{
    return m == INTEGRATE_RK4 ? "rk4" : m == INTEGRATE_RK45 ? "rk45" : "verlet";
}

void task_method_line(char *buf, size_t n, enum integrate_method m, double dt, double rtol)
{
    char v[32];
    plot_format_input(v, sizeof v, m == INTEGRATE_RK45 ? rtol : dt);
    snprintf(buf, n, "Integrator: %s, %s = %s%s", task_method_name(m),
             m == INTEGRATE_RK45 ? "rtol" : "\xCE\x94t", v, m == INTEGRATE_RK45 ? "" : " s");
}

int task_ground_panel(struct plot *p)
{
    int pn = plot_panel(p, TASK_X_LABEL, TASK_Y_LABEL);
    plot_include(p, pn, 0, 0);
    plot_include(p, pn, 1, 0);
    return pn;
}

struct plot_style task_dashed(struct rgba color, double width_pt)
{
    struct plot_style s = plot_line(color, width_pt);
    s.dash_on_pt = 5.5;
    s.dash_off_pt = 3.5;
    return s;
}

struct plot_style task_long_dashed(struct rgba color, double width_pt)
{
    struct plot_style s = plot_line(color, width_pt);
    s.dash_on_pt = 10;
    s.dash_off_pt = 3.5;
    return s;
}

struct plot_style task_dotted(struct rgba color, double width_pt)
{
    struct plot_style s = plot_line(color, width_pt);
    s.dash_on_pt = 0.1; /* a round cap's dot */
    s.dash_off_pt = 2.4 + width_pt;
    return s;
}

int task_path(struct plot *p, int panel, const char *name, const struct trajectory *path,
              double g, double m, struct plot_style style, const char *legend)
{
    int id = plot_series(p, panel, name, path->x, path->y, path->n, style, legend);
    plot_series_time(p, id, path->t);
    plot_series_path(p, id, path->vx, path->vy);
    plot_series_gravity(p, id, g, m);
    return id;
}

void task_target_point(struct plot *p, int panel, double X, double Y)
{
    char a[32], b[32], text[96];
    plot_format(a, sizeof a, X);
    plot_format(b, sizeof b, Y);
    snprintf(text, sizeof text, "Target (%s, %s) m", a, b);
    plot_point(p, panel, X, Y, plot_marker(palette_black, DLIST_MARKER_STAR, 6.0), NULL, text);
}

void task_unreachable(struct plot *p, double u, double u_min)
{
    char a[32], b[32], note[256];
    plot_format(a, sizeof a, u);
    plot_format(b, sizeof b, u_min);
    snprintf(note, sizeof note,
             "Target out of reach: u = %s m/s is below u\xE2\x82\x98\xE1\xB5\xA2\xE2\x82\x99 = "
             "%s m/s; the minimum-speed path is shown", a, b);
    p->note = mem_strdup(note);
}

const char *const task_object_keys[] = {"m", "A", "cd", NULL};

void task_object_preset(const struct task *t, struct params *p)
{
    int ko = task_key_index(t, "object");
    int o = ko >= 0 ? (int)p->v[ko].x : 0;
    if (o <= 0 || (size_t)o >= objects_count)
        return;
    const double value[] = {objects[o].m, objects[o].A, objects[o].cd};
    for (int i = 0; task_object_keys[i]; i++) {
        int k = task_key_index(t, task_object_keys[i]);
        if (k >= 0 && p->v[k].line == 0 && !p->v[k].list)
            p->v[k].x = value[i];
    }
}

struct task_forces task_forces_new(size_t n)
{
    size_t m = n ? n : 1;
    return (struct task_forces){mem_calloc(m, sizeof(double)), mem_calloc(m, sizeof(double)),
                                mem_calloc(m, sizeof(double)), mem_calloc(m, sizeof(double)), n};
}

void task_forces_put(struct plot *p, int id, struct task_forces *f, int with_drag, double m)
{
    plot_series_accel(p, id, f->gx, f->gy, with_drag ? f->dx : NULL, with_drag ? f->dy : NULL, m);
    free(f->gx);
    free(f->gy);
    free(f->dx);
    free(f->dy);
    *f = (struct task_forces){0};
}
