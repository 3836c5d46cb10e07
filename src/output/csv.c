/* The CSV of a figure: every series' model samples, before simplification,
 * for readers that want the numbers behind the curves (pandas, gnuplot,
 * pgfplots), written through the run's stage like every other file.
 */
#include "output/csv.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "apogee_config.h"
#include "core/err.h"
#include "core/mem.h"
#include "figure/plot.h"
#include "output/stage.h"
#include "scene/scene.h"

/* Append to a growing buffer, printf-style. */
static void buf_printf(char **buf, size_t *len, size_t *cap, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void buf_printf(char **buf, size_t *len, size_t *cap, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(*buf + *len, *cap - *len, fmt, ap);
        va_end(ap);
        if (k >= 0 && (size_t)k < *cap - *len) {
            *len += (size_t)k;
            return;
        }
        *buf = mem_realloc(*buf, *cap *= 2);
    }
}

/* A CSV field: as it is, or quoted when it holds a comma, quote or line
 * break (RFC 4180). */
static void csv_field(char **buf, size_t *len, size_t *cap, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        buf_printf(buf, len, cap, "%s", s);
        return;
    }
    buf_printf(buf, len, cap, "\"");
    for (; *s; s++)
        buf_printf(buf, len, cap, *s == '"' ? "\"\"" : "%c", *s);
    buf_printf(buf, len, cap, "\"");
}

/* NAME.csv: every series' full model samples (before simplification), in
 * long form, one row a point: series,panel,t,x,y, t empty where a series
 * has no time. '#' lines first say what the columns of each panel are, in
 * which units (the axis labels). pandas (comment='#'), gnuplot and
 * pgfplots (comment chars={\#}) read it as it is. */
int csv_write(struct stage *st, const char *name, const char *task, const struct plot *p,
              const char *xlabel, const char *ylabel, struct ap_err *err)
{
    size_t cap = 1 << 16, len = 0;
    char *buf = mem_malloc(cap);
    buf_printf(&buf, &len, &cap, "# apogee %s: %s [%s]; every series, SI units (angles in "
               "degrees)\n", APOGEE_VERSION, name, task);
    for (size_t i = 0; i < p->panels.n; i++) {
        const struct plot_panel *pn = &p->panels.v[i];
        const char *xl = pn->xlabel ? pn->xlabel : "u (view)";
        const char *yl = pn->ylabel ? pn->ylabel : "v (view)";
        if ((int)i == p->main_panel && xlabel && *xlabel)
            xl = xlabel;
        if ((int)i == p->main_panel && ylabel && *ylabel)
            yl = ylabel;
        buf_printf(&buf, &len, &cap, "# panel %zu: x = %s, y = %s\n", i, xl, yl);
    }
    buf_printf(&buf, &len, &cap, "series,panel,t,x,y\n");
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *se = &p->series.v[i];
        for (size_t k = 0; k < se->n; k++) {
            if (!isfinite(se->x[k]) || !isfinite(se->y[k]))
                continue;
            csv_field(&buf, &len, &cap, se->name);
            buf_printf(&buf, &len, &cap, ",%d,", se->panel);
            if (se->t)
                buf_printf(&buf, &len, &cap, "%.17g", se->t[k]);
            buf_printf(&buf, &len, &cap, ",%.17g,%.17g\n", se->x[k], se->y[k]);
        }
    }
    char rel[SCENE_NAME_MAX + 8];
    snprintf(rel, sizeof rel, "%s.csv", name);
    int rc = stage_write(st, rel, buf, len, err);
    free(buf);
    return rc;
}
