/* summary.json: what a run rendered, with its numbers (docs/output.md). */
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
    struct layout_report report;
    char *file; /* relative to the summary's folder: "NAME.png" or "NAME"
                 * (keep_frames = no: its first video) */
    char *csv;   /* "NAME.csv" when csv = on, else NULL */
    char *alt;   /* its alternative text (plot_alt_text, or the scene's `alt`) */
    AP_VEC(char *) more; /* a separate sweep's other files, or an animation's
                          * videos (NAME.mp4, NAME.webm, NAME.gif), in order */
    struct quantities *swept; /* a sweep's quantities, one set a combination */
    size_t nswept;
    struct job_status files; /* how writing its PNGs went */
    int render_failed;       /* the item failed before all its files were queued */
    char inputs[65];         /* the digest of what the outputs depend on (pipeline.c) */
    size_t first, last;      /* an animation's frames this run renders: [first, last) */
    double t_end, frame_dt;  /* an animation's last frame time and frame spacing (s) */
};

struct stage;

/* The summary.json a folder had: what a run carries over from it. */
struct summary_old;

/* Parse an old summary's text (NULL or unreadable: an empty one). */
struct summary_old *summary_old_parse(const char *text);
/* The most values (JSON nodes) a summary apogee reads may hold: about 64
 * bytes of memory each once parsed; a real summary of a thousand-value
 * sweep holds some tens of thousands. */
#define SUMMARY_NODES_MAX 2000000

/* Whether JSON text (len bytes) has at most SUMMARY_NODES_MAX values,
 * counted from its commas and brackets outside strings without parsing:
 * a 60 MB array of zeros appended to a summary (3.6 GB parsed) is not
 * read. */
int summary_json_small(const char *text, size_t len);

/* Whether the old summary was read: 0 when its text is not JSON with an
 * "items" array (or there was none). */
int summary_old_readable(const struct summary_old *old);

void summary_old_free(struct summary_old *old);

/* Whether old's entry for item `name` records `inputs`, and every file it
 * lists is in folder dir with the SHA-256 it records: then the files are
 * what a render would write, and the item need not be rendered. */
int summary_old_current(const struct summary_old *old, const char *name, const char *inputs,
                        int dir);

/* The item whose entry in old lists file (or folder) `rel`, or NULL: a
 * file apogee wrote, not one somebody put in the folder. */
const char *summary_old_owner(const struct summary_old *old, const char *rel);

/* The warnings old's entry for `name` records: their number, the first
 * `max` into out (pointers into old). */
size_t summary_old_warnings(const struct summary_old *old, const char *name, const char **out,
                            size_t max);

/* SHA-256 of dir/rel as summary.json records it: a file's bytes, or for a
 * folder the digest of what `sha256sum *` prints in it. 0, or -1. */
int summary_hash(int dir, const char *rel, char hex[65]);

/* Write summary.json for scene s into the stage: the n results, and for
 * each item of s without one, its entry in old (may be NULL), whose files
 * the stage kept. Takes old's entries: free it after. */
int summary_write(struct stage *st, const struct scene *s, const struct item_result *res,
                  size_t n, struct summary_old *old, struct ap_err *err);

/* A shard's part of the summary (rel: summary.shard-K-of-N.json): the
 * entries of the items it rendered, as summary_write gives them, and
 * besides them the shard, the plan's digest (the same in every shard of
 * one run), every item's name in scene order and each
 * animation's frames [first, last) in this shard. */
int summary_write_part(struct stage *st, const char *rel, const struct scene *s,
                       const struct item_result *res, size_t n, int k, int nshards,
                       const char *plan, struct ap_err *err);

/* For joining parts (output/merge.c): a summary's text parsed so that it
 * prints back byte for byte, and a tree written as summary_write writes
 * (taking it). */
struct cJSON;
struct cJSON *summary_parse(const char *text);

/* Item entry e with its "entry_sha256" (re)computed, as its last member:
 * the SHA-256 of the entry printed without it, which a later run checks
 * before it takes the entry as up to date (an entry edited by hand is
 * not). Returns e. */
struct cJSON *summary_entry_digest(struct cJSON *e);

/* Whether entry e's "entry_sha256" is the digest of the rest of it: the
 * entry is as apogee wrote it. */
int summary_entry_intact(const struct cJSON *e);

/* root printed (and freed) as apogee's JSON files are, cJSON_Print's
 * layout and a final newline, into file rel of the stage: summary.json,
 * a shard's part, compare.json. 0, or -1 with err. */
int summary_write_json(struct stage *st, const char *rel, struct cJSON *root,
                       struct ap_err *err);

#endif
