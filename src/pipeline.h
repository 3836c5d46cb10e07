/* The batch pipeline: validated scenes in, PNGs and summary.json out.
 *
 *   scene -> task (model + plot content) -> layout -> simplify -> render -> png
 *
 * One renderer (one GL context) serves the whole run on the calling
 * thread; PNG encoding runs on `jobs` worker threads.
 */
#ifndef AP_PIPELINE_H
#define AP_PIPELINE_H

#include <stddef.h>

#include "core/err.h"
#include "scene/scene.h"

struct run_opts {
    const char *out;      /* output root */
    int jobs;             /* encoder threads */
    char *const *only;    /* render only items with these names (nonly > 0) */
    size_t nonly;
    int quiet, verbose;
    int video;            /* also assemble each animation into an MP4 with ffmpeg */
    int progress;         /* show progress on stderr (a terminal) */
    int strict;           /* any warning makes the run fail */
    int no_wait;          /* fail at once when another run holds a scene's folder */
    int csv;              /* --csv: every figure writes NAME.csv, as with csv = on */
    unsigned formats;     /* --format: every figure's formats (enum scene_format set); 0: its own */
    long long epoch;      /* SOURCE_DATE_EPOCH: vector files' creation date; -1: none */
    int force;            /* --force: render even the items that are up to date */
    int shard_k, shard_n; /* --shard K/N: render the K-th of N shares (n = 0: all) */
    /* The renderer being made (render_start_async), or NULL: pipeline_run
     * takes it (and sets this to NULL), else makes its own. */
    struct render_start *gl_start;
};

struct layout_opts;
struct font;

/* The layout options of an item's render options, with its font. */
void pipeline_fig_opts(const struct render_opts *ro, struct font *font, int animated,
                       struct layout_opts *fo);

/* Whether item `name` is selected by opts' --only list. */
int pipeline_selected(const struct run_opts *o, const char *name);

/* What an item's frames need of its model before anything is planned: an
 * animation paced by `speed` gets its frame count from its flight time
 * (checked against the limits, naming the key). Returns 0 or -1. */
int pipeline_resolve(struct scene *scenes, size_t n, struct ap_diag *diag);

/* Checks that need no rendering but can fail: every selected item's font
 * opens, each scene's output folder may be replaced and its root written,
 * and ffmpeg is on PATH for --video. Errors (FILE:LINE: naming the key)
 * are appended to diag; returns 0 or -1. */
int pipeline_check(const struct scene *scenes, size_t n, const struct run_opts *o,
                   struct ap_diag *diag);

/* Render every selected item of the scenes. Errors are appended to diag;
 * returns 0 when everything was written, -1 otherwise. */
int pipeline_run(const struct scene *scenes, size_t n, struct run_opts *o,
                 struct ap_diag *diag);

#endif
