/* What pipeline.c shares with pipeline_check.c and pipeline_fonts.c: an
 * item's content, built as the render builds it, its result's release, and
 * the run's fonts.
 */
#ifndef AP_PIPELINE_INTERNAL_H
#define AP_PIPELINE_INTERNAL_H

#include "core/err.h"
#include "output/summary.h"
#include "scene/scene.h"

struct plot;
struct run_opts;
struct font;

/* What a run keeps across items: its open fonts, and how many warnings it
 * printed (with --strict, any makes the run fail). */
struct run_state {
    char *pattern[16];
    struct font *font[16];
    char font_sha[16][65]; /* each font file's SHA-256 ("" until asked) */
    int n;
    int warnings;
};

/* Whether warnings are printed: not with -q, unless --strict makes them
 * the errors that fail the run. */
int pipeline_loud(const struct run_opts *o);

/* Item it's font (its pattern opened once a run, in fc); a font that is
 * not installed warns at the line of its font key. NULL with err. */
struct font *pipeline_font(struct run_state *fc, const struct scene *s,
                                const struct item *it, const struct run_opts *o,
                                struct ap_err *err);

/* The SHA-256 of font f's file (f from pipeline_font), or "unknown". */
const char *pipeline_font_digest(struct run_state *fc, const struct font *f);


/* The figures of it's sweep, one a combination, their quantities kept in
 * res; with shared 1 their panels span the same ranges. NULL on failure. */
struct plot *pipeline_sweep_plots(const struct item *it, int shared, struct item_result *res,
                                  struct ap_err *err);

/* The content of it's one figure: its task's, or its sweep's overlay or
 * panels. Returns 0 or -1. */
int pipeline_item_plot(const struct item *it, struct plot *plot, struct item_result *res,
                       struct ap_err *err);

/* Release what a result holds. */
void pipeline_result_free(struct item_result *r);

#endif
