/* What the files of --compare share (compare.c: the run, its items and
 * the report; compare_files.c: one file of an item, a PNG, a CSV or a
 * folder of frames; compare_values.c: quantities and params): the
 * statuses, the comparison's state and its small helpers. Private to
 * src/output/compare*.c.
 */
#ifndef AP_COMPARE_INTERNAL_H
#define AP_COMPARE_INTERNAL_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "core/err.h"
#include "core/strbuf.h"
#include "core/vec.h"
#include "output/compare.h"
#include "output/schema.h"
#include "output/stage.h"
#include "png/pngread.h"

/* The largest summary.json or CSV read: far above what apogee writes, and
 * a bound on what a damaged baseline can make this process allocate. */
#define READ_MAX ((size_t)512 << 20)

/* A pixel is highlighted in a diff image when one of its channels differs
 * by more than this (0..255): 0, so a change of a single level still shows
 * (the diff image is only drawn for a PNG beyond --image-tol). */
#define DIFF_THRESHOLD 0

/* Diff images written for one animation: the frames with the largest RMS
 * difference. A changed animation of 100000 frames should not make 100000
 * more files; compare.json still lists every changed frame. */
#define DIFF_FRAMES_MAX 50

/* The highlight of a changed pixel: magenta, a colour apogee's plots do
 * not use and that the faded grey copy can never take. */
static const unsigned char HIGHLIGHT[3] = {255, 0, 255};

/* Ordered: an item or file takes the worst of its parts (identical <
 * within < changed); new and missing are changes of their own. */
enum status { ST_IDENTICAL, ST_WITHIN, ST_CHANGED, ST_NEW, ST_MISSING, ST_COUNT };

/* A status's word in compare.json and the table. */
static inline const char *compare_status_name(enum status s)
{
    return schema_word((enum schema_word)(SW_IDENTICAL + (int)s));
}

static inline enum status worse(enum status a, enum status b)
{
    if (a >= ST_CHANGED || b >= ST_CHANGED)
        return ST_CHANGED;
    return a > b ? a : b;
}

/* ---- the comparison's state ---- */

/* One line of the table: an item that is not identical. */
struct row {
    enum status s;
    char *what;   /* SCENE/NAME */
    char *detail; /* what differs, short */
};

struct cmp {
    const struct compare_opts *o;
    const char *out;
    char *base;        /* o->base without trailing slashes, for messages */
    struct stage st;   /* OUT/compare, written privately */
    cJSON *items;      /* compare.json's "items" */
    size_t count[ST_COUNT];
    AP_VEC(struct row) rows;
    /* The scene being compared. */
    const char *stem;
    int new_fd, base_fd; /* OUT/STEM and BASE/STEM (-1: no baseline folder) */
    int stem_made;       /* OUT/compare/STEM exists */
    double dpi;          /* the item's, for its diff images' pHYs */
};

struct pixdiff {
    int decoded;  /* both read and the same size: rms, max and pixels hold */
    double rms;   /* over every R, G and B difference, 0..255 */
    int max;      /* the largest channel difference */
    size_t pixels; /* pixels with a channel beyond DIFF_THRESHOLD */
    const char *by; /* what told: "bytes", "image data" or "pixels" */
    char note[AP_ERR_MSG];
};

/* The regular-file names of folder dir/name (not hidden), sorted; -1 with
 * errno when it cannot be opened as a folder. */
typedef AP_VEC(char *) names_t;

/* The worst difference found inside two values. */
struct vdiff {
    enum status s;
    double rel;   /* the largest relative difference of two numbers */
    char at[160]; /* where the first change is: "R", "extrema[0].t_max" */
};

/* Names the table lists of the quantities or params that differ. */
#define TABLE_NAMES 4

/* A deep copy of a parsed value whose numbers print round-trippably. */
cJSON *compare_json_copy(const cJSON *v);


/* The whole regular file dirfd/rel (never through a symlink), NUL
 * terminated, into *out (malloc'd). 0, or -1 with err naming `shown` and
 * errno kept (ENOENT: there is none). */
int compare_slurp(int dirfd, const char *rel, const char *shown, char **out, size_t *len,
                 struct ap_err *err);

/* Whether regular files a/name and b/name hold the same bytes: 1, 0, or -1
 * when either cannot be read (note says why). */
int compare_same_bytes(int a, int b, const char *name, char *note, size_t nn);

/* "OUT/STEM/rel" or "BASE/STEM/rel", for messages (malloc'd). */
char *compare_shown_new(const struct cmp *c, const char *rel);

char *compare_shown_base(const struct cmp *c, const char *rel);

/* |a - b| <= rtol * max(|a|, |b|): the relative difference into *rel (0
 * when equal, infinity when one is not finite). */
enum status compare_num_cmp(double a, double b, double rtol, double *rel);

/* A recorded SHA-256 of item entry e for file name, when it looks like one. */
const char *compare_hash_of(const cJSON *e, const char *name);

void compare_free_names(names_t *v);

/* File `name` that both runs list, into fo: identical by the recorded
 * hashes without reading it; else by its content. */
int compare_file(struct cmp *c, const char *name, const char *hn, const char *hb,
                        cJSON *fo, enum status *out, struct ap_err *err);

/* The object `key` of item entry e; an empty one when absent, and a note
 * (a change) when it is something else. */
const cJSON *compare_object_of(const cJSON *e, enum schema_key key, const cJSON *empty,
                              int *bad);

/* Every quantity (with rtol) or param (exactly: rtol 0) of the two
 * entries that differs, into list; the worst status, and the first
 * TABLE_NAMES names that differ (quantities with their relative
 * difference) into *names. */
enum status compare_values(const cJSON *a, const cJSON *b, double rtol, cJSON *list,
                                  int with_status, struct strbuf *names);

#endif
