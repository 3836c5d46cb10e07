/* The fonts of a run: each pattern opened once, its file's SHA-256 for
 * the items' inputs, and a warning where a font is not installed. */
#include "pipeline.h"
#include "pipeline_internal.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"
#include "text/font.h"

/* Whether warnings are printed: not with -q, unless --strict makes them
 * the errors that fail the run. */
int pipeline_loud(const struct run_opts *o)
{
    return !o->quiet || o->strict;
}

/* Item it's font, opened once a run; a font not installed warns at the
 * line that names it (or the item's). */
struct font *pipeline_font(struct run_state *fc, const struct scene *s,
                                  const struct item *it, const struct run_opts *o,
                                  struct ap_err *err)
{
    const char *pattern = it->opts.font;
    for (int i = 0; i < fc->n; i++)
        if (strcmp(fc->pattern[i], pattern) == 0)
            return fc->font[i];
    if (fc->n == 16) {
        err_fail(err, "more than 16 different fonts in one run");
        return NULL;
    }
    struct font *f;
    char *sub = NULL;
    if (font_open(pattern, &f, &sub, err))
        return NULL;
    if (sub) {
        fc->warnings++;
        if (pipeline_loud(o))
            fprintf(stderr, "%s:%d: [%s %s] warning: font '%s' is not installed; using '%s' "
                    "(%s)\n", s->path, it->opts.font_line ? it->opts.font_line : it->line,
                    it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name, pattern, sub,
                    font_path(f, 0));
    }
    free(sub);
    fc->pattern[fc->n] = mem_strdup(pattern);
    fc->font_sha[fc->n][0] = 0;
    fc->font[fc->n++] = f;
    return f;
}

/* The SHA-256 of the file of font f (opened by pipeline_font), or "unknown". */
const char *pipeline_font_digest(struct run_state *fc, const struct font *f)
{
    int i = 0;
    while (i < fc->n && fc->font[i] != f)
        i++;
    if (i == fc->n)
        return "unknown";
    if (!fc->font_sha[i][0]) {
        char *real = realpath(font_path(f, 0), NULL);
        if (!real || summary_hash(AT_FDCWD, real, fc->font_sha[i]) != 0)
            snprintf(fc->font_sha[i], sizeof fc->font_sha[i], "unknown");
        free(real);
    }
    return fc->font_sha[i];
}

