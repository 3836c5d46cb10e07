/* A figure's alternative text, from what it shows: the title (the task and
 * its inputs), the panels and their axes, every legend entry (the curves,
 * with the results their texts carry), the colour bar, the Results box and
 * the note. For screen readers (SVG <title>/<desc>, the PDF's Subject, the
 * PNG's Description, summary.json's `alt`, the gallery's alt). */
#include "figure/plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/strbuf.h"

/* s, less a trailing full stop (it is added). */
static void sentence(struct strbuf *t, const char *lead, const char *s)
{
    size_t len = strlen(s);
    while (len && (s[len - 1] == '.' || s[len - 1] == ' '))
        len--;
    strbuf_printf(t, "%s%s%.*s", t->n ? " " : "", lead, (int)len, s);
}

char *plot_alt_text(const struct plot *p)
{
    struct strbuf t = {0};
    if (p->title && *p->title) {
        sentence(&t, "", p->title);
        strbuf_printf(&t, ".");
    }
    if (p->panels.n == 1) {
        const struct plot_panel *pn = &p->panels.v[0];
        if (pn->ylabel && pn->xlabel && !pn->bare)
            strbuf_printf(&t, " A plot of %s against %s.", pn->ylabel, pn->xlabel);
    } else {
        strbuf_printf(&t, " %zu panels:", p->panels.n);
        for (size_t i = 0; i < p->panels.n; i++) {
            const struct plot_panel *pn = &p->panels.v[i];
            strbuf_printf(&t, "%s %s", i ? ";" : "", pn->title ? pn->title : "a panel");
            if (!pn->bare && pn->xlabel && pn->ylabel)
                strbuf_printf(&t, " (%s against %s)", pn->ylabel, pn->xlabel);
        }
        strbuf_printf(&t, ".");
    }
    if (p->legend.n) {
        strbuf_printf(&t, " It shows:");
        for (size_t e = 0; e < p->legend.n; e++)
            strbuf_printf(&t, "%s %s", e ? ";" : "", p->legend.v[e].text);
        strbuf_printf(&t, ".");
    }
    if (p->colorbar.label) {
        char lo[32], hi[32];
        plot_format_input(lo, sizeof lo, p->colorbar.lo);
        plot_format_input(hi, sizeof hi, p->colorbar.hi);
        strbuf_printf(&t, " Colour, dark to light, is %s from %s to %s.", p->colorbar.label, lo, hi);
    }
    if (p->info.n) {
        strbuf_printf(&t, " Results:");
        for (size_t k = 0; k < p->info.n; k++) {
            const char *l = p->info.v[k];
            while (*l == ' ')
                l++;
            strbuf_printf(&t, "%s %s", k ? ";" : "", l);
        }
        strbuf_printf(&t, ".");
    }
    if (p->note)
        sentence(&t, "Note: ", p->note), strbuf_printf(&t, ".");
    /* One space between words (the title's "  —  " too). */
    char *s = strbuf_take(&t), *w = s;
    for (const char *r = s; *r; r++)
        if (*r != ' ' || (w > s && w[-1] != ' '))
            *w++ = *r;
    *w = 0;
    return s;
}
