/* summary.json: what a run rendered, with its numbers (SPEC.md). */
#ifndef AP_SUMMARY_H
#define AP_SUMMARY_H

#include <stddef.h>

#include "core/err.h"
#include "figure/layout.h"
#include "model/quantity.h"
#include "output/writer.h"
#include "scene/scene.h"

/* One rendered item, as summary.json reports it. */
struct item_result {
    const struct item *item;
    struct quantities quantities;
    struct fig_report report;
    char *file; /* relative to the summary's folder: "NAME.png" or "NAME" */
    char *video; /* "NAME.mp4" when --video made one, else NULL */
    char *csv;   /* "NAME.csv" when csv = on, else NULL */
    AP_VEC(char *) more; /* a separate sweep's other files, in order */
    struct quantities *swept; /* a sweep's quantities, one set a combination */
    size_t nswept;
    struct job_status files; /* how writing its PNGs went */
    int render_failed;       /* the item failed before all its files were queued */
};

struct stage;

/* Write summary.json for scene s into the stage: the n results, and for
 * each item of s without one, its entry in old_text (the summary the folder
 * had; may be NULL), whose files the stage kept. */
int summary_write(struct stage *st, const struct scene *s, const struct item_result *res,
                  size_t n, const char *old_text, struct ap_err *err);

#endif
