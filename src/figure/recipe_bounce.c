/* Task 8 figure: the bouncing path with every contact marked. */
#include <stdio.h>
#include <stdlib.h>

#include "figure/recipe.h"
#include "model/bounce.h"

int recipe_bounce(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err)
{
    const struct model_desc *m = it->model;
    struct bounce_params bp = {recipe_launch(it), params_get(m, &it->params, "e"),
                               (int)params_get(m, &it->params, "bounces"),
                               params_get(m, &it->params, "dt")};
    struct bounce_result r;
    if (bounce_run(&bp, &r, err))
        return -1;
    quantities_add_list(q, "contacts", r.contacts, r.ncontacts);
    quantities_add(q, "x_end", r.x_end);
    quantities_add(q, "t_end", r.t_end);

    static const char *const keys[] = {"u", "theta", "h", "e", "dt", NULL};
    char title[512], text[256], a[32], b[32];
    recipe_title(it, keys, title, sizeof title);
    plot_init(p, title);
    int pn = recipe_ground_panel(p);
    snprintf(text, sizeof text, "Path: e = %g, %zu rebound%s", bp.e, r.ncontacts - 1,
             r.ncontacts == 2 ? "" : "s");
    int id = plot_series(p, pn, "path", r.path.x, r.path.y, r.path.n,
                         plot_line(palette_blue, RECIPE_LINE_PT), text);
    plot_series_time(p, id, r.path.t);
    plot_format(a, sizeof a, r.t_end);
    plot_format(b, sizeof b, r.x_end);
    snprintf(text, sizeof text, "Contacts: %zu, the last at t = %s s, x = %s m", r.ncontacts,
             a, b);
    /* The contacts as a marker-only series: thinned like per-step markers
     * when many bounces crowd them. */
    struct plot_style st = plot_marker(palette_vermillion, DL_MARKER_CIRCLE, RECIPE_POINT_PT);
    double *zero = ap_calloc(r.ncontacts, sizeof *zero);
    int cid = plot_series(p, pn, "contacts", r.contact_x, zero, r.ncontacts, st, text);
    p->series.v[cid].steps = 1;
    free(zero);
    if (bp.e == 0)
        p->note = ap_strdup("e = 0: the ball does not rebound; it stops at its first contact");
    bounce_free(&r);
    return 0;
}
