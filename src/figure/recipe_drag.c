/* Task 9 figure: five panels, each with and without drag: y(x), y(t),
 * v_x(t), v_y(t) and v(t). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/drag.h"

struct panel_spec {
    const char *title, *xlabel, *ylabel;
};

static const struct panel_spec panels[5] = {
    {"Trajectory", RECIPE_X_LABEL, RECIPE_Y_LABEL},
    {"Height against time", "Time t (s)", RECIPE_Y_LABEL},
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

int recipe_drag(const struct item *it, struct plot *p, struct quantities *q,
                struct ap_err *err)
{
    const struct model_desc *m = it->model;
    struct drag_params dp = {recipe_launch(it),
                             params_get(m, &it->params, "cd"),
                             params_get(m, &it->params, "rho"),
                             params_get(m, &it->params, "A"),
                             params_get(m, &it->params, "m"),
                             params_get(m, &it->params, "dt"),
                             (enum integ_method)params_get(m, &it->params, "method")};
    struct drag_result r;
    if (drag_run(&dp, &r, err))
        return -1;
    quantities_add(q, "k", r.k);
    quantities_add(q, "R_drag", r.R_drag);
    quantities_add(q, "T_drag", r.T_drag);
    quantities_add(q, "x_apogee_drag", r.x_apogee_drag);
    quantities_add(q, "y_apogee_drag", r.y_apogee_drag);
    quantities_add(q, "R_free", r.R_free);
    quantities_add(q, "T_free", r.T_free);

    static const char *const keys[] = {"u", "theta", "h", "cd", "rho", "A", "m", NULL};
    char title[512], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    p->cols = 3;
    char line[160], c3[32], c4[32];
    plot_format(a, sizeof a, r.k);
    snprintf(line, sizeof line, "k = cd \xCF\x81 A / 2m = %s m\xE2\x81\xBB\xC2\xB9", a);
    plot_info(p, line);
    plot_format(a, sizeof a, r.R_drag);
    plot_format(b, sizeof b, r.T_drag);
    snprintf(line, sizeof line, "With drag: R = %s m, T = %s s", a, b);
    plot_info(p, line);
    plot_format(a, sizeof a, r.x_apogee_drag);
    plot_format(b, sizeof b, r.y_apogee_drag);
    snprintf(line, sizeof line, "    apogee (%s, %s) m", a, b);
    plot_info(p, line);
    plot_format(a, sizeof a, r.R_free);
    plot_format(b, sizeof b, r.T_free);
    snprintf(line, sizeof line, "Without drag: R = %s m, T = %s s", a, b);
    plot_info(p, line);
    plot_format(c3, sizeof c3, 100.0 * (1 - r.R_drag / r.R_free));
    snprintf(line, sizeof line, "Drag shortens the range by %s%%", c3);
    plot_info(p, line);
    char word[KEY_WORD_MAX];
    int mk = model_key_index(m, "method");
    plot_format(c4, sizeof c4, dp.dt);
    snprintf(line, sizeof line, "Integrator: %s, \xCE\x94t = %s s",
             key_choice(&m->keys[mk], (int)dp.method, word), c4);
    plot_info(p, line);
    if (r.shortened) {
        snprintf(line, sizeof line, "(%zu steps shortened: strong drag, k|v|\xCE\x94t > %g)",
                 r.shortened, INTEG_MAX_RATE_STEP);
        plot_info(p, line);
    }

    size_t n = r.drag.n > r.free.n ? r.drag.n : r.free.n;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    for (int c = 0; c < 5; c++) {
        int pn = plot_panel(p, panels[c].xlabel, panels[c].ylabel);
        p->panels.v[pn].title = ap_strdup(panels[c].title);
        plot_include(p, pn, 0, 0);
        plot_include(p, pn, 1, 0);
        char name[32];
        component(&r.free, c, x, y);
        snprintf(name, sizeof name, "free_%d", c);
        /* One legend for the five panels, on the first. */
        int id = plot_series(p, pn, name, x, y, r.free.n,
                             recipe_dashed(palette_orange, RECIPE_LINE_PT),
                             c == 0 ? "Without drag" : NULL);
        plot_series_time(p, id, r.free.t);
        component(&r.drag, c, x, y);
        snprintf(name, sizeof name, "drag_%d", c);
        id = plot_series(p, pn, name, x, y, r.drag.n, plot_line(palette_blue, RECIPE_LINE_PT),
                         c == 0 ? "With drag" : NULL);
        plot_series_time(p, id, r.drag.t);
    }
    free(x);
    free(y);
    drag_free(&r);
    return 0;
}
