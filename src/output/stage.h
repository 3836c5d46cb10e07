/* A scene's output folder, replaced whole.
 *
 * A run never writes into OUT/SCENE itself. It locks the scene (flock on
 * the folder OUT/SCENE, made empty when missing: no lock file), writes
 * everything into a fresh private folder beside it, OUT/.SCENE.tmp-PID,
 * and when every file of the run is in place swaps the two with one atomic
 * rename (renameat2 RENAME_EXCHANGE), then deletes the old one. A reader, a crash, a full disk or a SIGKILL
 * therefore only ever finds under OUT/SCENE one complete run: the old one
 * or the new one, never a mix, never a partial file.
 *
 * Every file is created with O_CREAT | O_EXCL | O_NOFOLLOW relative to a
 * descriptor of the private folder (mode 0700 until the swap), so no path
 * is resolved twice and no planted symlink is ever followed. A run holds a
 * flock on its private folder while it lives; the next run removes every
 * leftover whose flock it can take (its process is gone), and puts back an
 * old folder that a crash left moved aside.
 */
#ifndef AP_STAGE_H
#define AP_STAGE_H

#include <stddef.h>

#include "core/err.h"

struct stage {
    int root_fd;   /* OUT */
    int lock_fd;   /* OUT/.SCENE.lock, flock'd */
    int fd;        /* OUT/.SCENE.tmp-PID: where this run writes */
    int old_fd;    /* OUT/SCENE as it was, or -1 when there is none */
    int created;   /* OUT/SCENE was missing: this run made it (empty) */
    char *real;    /* "OUT/SCENE", for messages */
    char *stem;
    char tmp[280]; /* ".SCENE.tmp-PID" */
};

/* The longest scene file stem a stage can name (the temporary names add
 * ".", ".tmp-" and a process id to it within NAME_MAX). */
#define STAGE_STEM_MAX 230

/* Whether OUT/SCENE may be replaced: it does not exist, or it is a folder
 * that is empty or holds a summary.json (an earlier run's). Anything else
 * is somebody's folder and is refused with a message naming it. */
int stage_check(const char *root, const char *stem, struct ap_err *err);

/* Lock the scene (waiting unless no_wait; `quiet` hides the waiting
 * notice), remove dead runs' leftovers and create the private folder. */
int stage_open(struct stage *st, const char *root, const char *stem, int no_wait, int quiet,
               struct ap_err *err);

/* Create folder `rel` (one level) inside the stage. */
int stage_mkdir(struct stage *st, const char *rel, struct ap_err *err);

/* Write a whole file `rel` into the stage. */
int stage_write(struct stage *st, const char *rel, const void *data, size_t len,
                struct ap_err *err);

/* Carry over from the old folder the entries `keep` accepts, as hard links
 * (folders and all): nothing is copied, and the old folder stays whole
 * until the swap. keep is asked about every entry but summary.json, with
 * `taken` set when this run wrote one of that name (which is never
 * carried). Returns 0 (also without an old folder), -1 with err. */
int stage_carry(struct stage *st, int (*keep)(const char *name, int taken, void *ctx),
                void *ctx, struct ap_err *err);

/* The old folder's summary.json, NUL-terminated (malloc'd), or NULL when
 * there is none; "" when it is larger than max bytes (what a summary of
 * the scene can hold: a larger one is not apogee's, and is not parsed). */
char *stage_old_summary(struct stage *st, size_t max);

/* The real path of `rel` once committed ("OUT/SCENE/rel") into buf. */
const char *stage_shown(const struct stage *st, const char *rel, char *buf, size_t n);

/* The path of the private folder, for programs run on its files. */
const char *stage_path(const struct stage *st, const char *rel, char *buf, size_t n);

/* Swap the private folder in as OUT/SCENE and delete the old one. */
int stage_commit(struct stage *st, struct ap_err *err);

/* Delete OUT/name, a shard's folder of this scene (OUT/SCENE.shard-...),
 * once it is joined into OUT/SCENE; any other name is left alone. */
void stage_remove_beside(struct stage *st, const char *name);

/* Delete the private folder (after a failure: OUT/SCENE stays as it was). */
void stage_abort(struct stage *st);

/* Release the lock and every descriptor. */
void stage_close(struct stage *st);

#endif
