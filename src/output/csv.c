/* The CSV of a figure: every series' model samples, before simplification,
 * for readers that want the numbers behind the curves (pandas, gnuplot,
 * pgfplots), written through the run's stage like every other file.
 */
#include "output/csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apogee_config.h"
#include "core/err.h"
#include "core/strbuf.h"
#include "figure/plot.h"
#include "output/stage.h"
#include "scene/scene.h"

/* A CSV field: as it is, or quoted when it holds a comma, quote or line
 * break (RFC 4180). */
static void csv_field(struct strbuf *b, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        strbuf_printf(b, "%s", s);
        return;
    }
    strbuf_putc(b, '"');
    for (; *s; s++)
        if (*s == '"')
            strbuf_puts(b, "\"\"");
        else
            strbuf_putc(b, *s);
    strbuf_putc(b, '"');
}

/* NAME.csv: every series' full model samples (before simplification), in
 * long form, one row a point: series,panel,t,x,y, t empty where a series
 * has no time. '#' lines first say what the columns of each panel are, in
 * which units (the axis labels). pandas (comment='#'), gnuplot and
 * pgfplots (comment chars={\#}) read it as it is. */
int csv_write(struct stage *st, const char *name, const char *task, const struct plot *p,
              const char *xlabel, const char *ylabel, struct ap_err *err)
{
    struct strbuf b = {0};
    strbuf_printf(&b, "# apogee %s: %s [%s]; every series, SI units (angles in "
               "degrees)\n", APOGEE_VERSION, name, task);
    for (size_t i = 0; i < p->panels.n; i++) {
        const struct plot_panel *pn = &p->panels.v[i];
        const char *xl = pn->xlabel ? pn->xlabel : "u (view)";
        const char *yl = pn->ylabel ? pn->ylabel : "v (view)";
        if ((int)i == p->main_panel && xlabel && *xlabel)
            xl = xlabel;
        if ((int)i == p->main_panel && ylabel && *ylabel)
            yl = ylabel;
        strbuf_printf(&b, "# panel %zu: x = %s, y = %s\n", i, xl, yl);
    }
    strbuf_printf(&b, "series,panel,t,x,y\n");
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *se = &p->series.v[i];
        for (size_t k = 0; k < se->n; k++) {
            if (!isfinite(se->x[k]) || !isfinite(se->y[k]))
                continue;
            csv_field(&b, se->name);
            strbuf_printf(&b, ",%d,", se->panel);
            if (se->t)
                strbuf_printf(&b, "%.17g", se->t[k]);
            strbuf_printf(&b, ",%.17g,%.17g\n", se->x[k], se->y[k]);
        }
    }
    char rel[SCENE_NAME_MAX + 8];
    snprintf(rel, sizeof rel, "%s.csv", name);
    int rc = stage_write(st, rel, b.s, b.n, err);
    strbuf_free(&b);
    return rc;
}
