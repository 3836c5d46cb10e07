/* What pipeline.c shares with pipeline_check.c: an item's content, built
 * as the render builds it, and its result's release.
 */
#ifndef AP_PIPELINE_INTERNAL_H
#define AP_PIPELINE_INTERNAL_H

#include "core/err.h"
#include "output/summary.h"
#include "scene/scene.h"

struct plot;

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
