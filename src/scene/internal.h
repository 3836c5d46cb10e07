/* The scene parser's private header: what reading, values, the key table
 * and validation share.
 *
 * inih does the INI syntax (read.c). Two things it cannot tell its handler
 * are the line of each key and which sections exist when they are empty,
 * so the lines reach inih through our own reader, which counts them and
 * notes every "[section]" header as it passes. The handler only records
 * raw key/value pairs; validation (validate.c) runs once the whole file is
 * read, because a section's keys depend on its `task`, which may come last.
 * values.c turns a value's text into what a key takes, keys.c holds the
 * keys every item has, and every error goes through ERR with its line.
 */
#ifndef AP_SCENE_INTERNAL_H
#define AP_SCENE_INTERNAL_H

#include <stdio.h>

#include "core/err.h"
#include "core/vec.h"
#include "scene/scene.h"

struct raw_key {
    char *name, *value;
    int line;
};

/* inih keeps at most this many characters of a section header. */
#define INIH_SECTION_MAX 49

struct raw_section {
    char *name; /* the whole header text, trimmed, e.g. "figure trajectory" */
    char *raw;  /* the text between the brackets as inih sees it */
    int line;
    AP_VEC(struct raw_key) keys;
};

struct parse_ctx {
    const char *path;
    const char *buf;
    size_t len, pos;
    int lineno;
    AP_VEC(struct raw_section) sections;
    struct ap_diag *diag;
    int errors;
    /* A key line longer than inih's buffer: inih sees it cut short, the
     * handler takes the whole value from here. */
    int long_line;
    char *long_value;
};

/* Lines longer than this are an error; up to it, long values are whole. */
#define SCENE_LINE_MAX 4096

#define ERR(ctx, line, ...)                                                   \
    do {                                                                      \
        char msg_[2 * AP_ERR_MSG];                                                \
        snprintf(msg_, sizeof msg_, __VA_ARGS__);                             \
        err_diag_add((ctx)->diag, "%s:%d: %s", (ctx)->path, (line), msg_);     \
        (ctx)->errors++;                                                      \
    } while (0)

/* The keys every item and [scene] accept, in the order of scene_item_keys. */
enum common_key { CK_TASK, CK_WIDTH, CK_HEIGHT, CK_DPI, CK_TOLERANCE, CK_FONT, CK_TITLE,
                  CK_FPS, CK_FRAMES, CK_PNG_LEVEL, CK_FONT_SIZE, CK_MARKERS, CK_LEGEND,
                  CK_GRID, CK_XLIM, CK_YLIM, CK_XLABEL, CK_YLABEL, CK_CSV, CK_SWEEP,
                  CK_FORMAT, CK_CLOCK, CK_SPEED, CK_DURATION, CK_REVEAL, CK_READOUT, CK_VIDEO,
                  CK_KEEP_FRAMES, CK_CRF, CK_LEGEND_LABELS, CK_TIME_MARKS, CK_VECTORS,
                  CK_VECTOR_LABELS, CK_ALT, CK_COUNT };

#define ONOFF_WORDS "off,on"

/* Their specs (keys.c). */
extern const struct key_spec scene_common_specs[CK_COUNT];

/* ---- read.c: reading a scene file (inih, line by line) ---- */

void scene_trim(char **s);

/* ---- values.c: numbers, lists, sweeps, lengths, words and texts ---- */

/* Parse one number for key k; on error report it at line and return -1. */
int scene_value_number(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, double *out);

int scene_value_list(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                      const char *text, int line, struct param_value *pv);

/* Whether a value is written as a sweep: a list or a range. */
int scene_is_sweep_text(const char *text);

/* A swept key's values: a list or a range, each value in the key's range.
 * A whole-number key does not sweep: it counts something the figure is
 * built of (samples, bounces). */
int scene_value_sweep(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, struct param_value *pv);

int scene_value_choice(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct param_value *pv);

int scene_value_text(struct parse_ctx *c, const char *sec, const char *key, const char *text,
                      int line, char *out, size_t cap);

/* A length: a positive number with an optional unit (px, mm, cm, in). */
int scene_value_length(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct scene_length *out);

/* An axis range: two increasing finite numbers, "0, 12". */
int scene_value_range(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, double out[2]);

/* ---- keys.c: the keys every item and [scene] accept ---- */

int scene_common_index(const char *name);

/* The defaults of every render option (1600x1000 at 100 dpi, 0.25 px). */
void scene_default_opts(struct render_opts *o);

/* Pixels of a length at dpi (rounded), e.g. 85 mm at 300 dpi is 1004. */
int scene_length_px(const struct scene_length *l, double dpi);

/* Apply a render option key to o. */
int scene_apply_opt(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                     struct render_opts *o);

/* The keys of [animation] sections alone. */
int scene_is_anim_key(int ck);

int scene_is_opt_key(int ck);

/* An animation's key other than fps and frames, into it. */
int scene_anim_key(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                    struct item *it);

/* ---- validate.c: items from sections, checked against their task ---- */

void scene_item_free(struct item *it);

void scene_validate(struct parse_ctx *c, struct scene *s);

#endif
