/* --compare DIR: this run's outputs against a baseline run's.
 *
 * For each scene, OUT/SCENE/summary.json is read beside DIR/SCENE/summary.json
 * and every item is classed: identical (every file's SHA-256 and every
 * quantity equal), within tolerance (quantities within rtol, images equal
 * in pixels or within image_tol RMS), changed, new (only in this run) or
 * missing (only in the baseline). For a changed PNG (an animation: each
 * changed frame), NAME.diff.png shows the changed pixels highlighted over a
 * faded copy, with the RMS and largest difference in compare.json.
 *
 * Everything goes into OUT/compare/ (compare.json, SCENE/NAME.diff.png),
 * written in a private folder and swapped in whole, as a scene's folder is.
 *
 * compare.json: {"version", "baseline", "out", "rtol", "image_tol",
 * "diff_threshold", "diff_frames_max", "ok" (the exit status is 0),
 * "counts": {"identical", "within", "changed", "new", "missing"},
 * "items": [{"scene", "name", "kind", "status",
 *   "files": [{"file", "status", "by" ("sha256", "bytes", "image data",
 *     "pixels", "frames", "fields"), PNG: "rms", "max", "pixels" (how many
 *     differ), "diff" (relative to OUT/compare); folder: "frames",
 *     "frames_within|changed|new|missing", the worst "rms" and "max",
 *     "diffs", "diffs_capped", "diff" (the worst frame's), "frame_files"
 *     (every frame not identical, as a PNG's entry); CSV: "rows",
 *     "fields_differ", "max_rel", "at"; "note" when something could not be
 *     read}],
 *   "quantities": [{"name", "status", "base", "new", "rel", "at"}] (those
 *     that differ; "at" the first element that does, "R[3]"),
 *   "params": [{"name", "base", "new"}] (reported, not judged),
 *   "notes": [...] (fields of an unexpected type: the item is changed)}]}
 * Numbers are printed to read back as the same double, as in summary.json.
 */
#ifndef AP_COMPARE_H
#define AP_COMPARE_H

#include <stddef.h>

#include "core/err.h"

/* The folder under OUT that --compare writes; no scene may be named so. */
#define COMPARE_DIR "compare"

struct compare_opts {
    const char *base; /* the baseline: an earlier run's OUT */
    double rtol;      /* relative tolerance of quantities (--rtol, default 1e-9) */
    double image_tol; /* largest RMS difference of a PNG, 0..255, that is within (--image-tol, 0) */
    int quiet;        /* no table on stdout */
    int no_wait;      /* fail at once when another run holds OUT/compare (--no-wait) */
};

/* Compare the n scenes (their stems: OUT/STEM) of out with o->base.
 * Returns 0 when every item is identical or within tolerance, 1 when any
 * is changed, new or missing, -1 with err when the comparison could not be
 * made (unreadable summary, I/O error). */
int compare_run(const char *out, const char *const *stems, size_t n,
                const struct compare_opts *o, struct ap_err *err);

#endif
