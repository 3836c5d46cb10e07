/* The schema of the JSON files apogee writes and reads back: summary.json
 * (summary.c writes it; merge.c, the incremental run, compare*.c and the
 * gallery read it) and compare/compare.json (compare*.c writes it, the
 * gallery reads it). Every member name is here once, as an enum with its
 * string, and so are the words some members take as values (an item's
 * kind, a sweep's mode, a comparison's status); the writers and readers
 * go through the typed helpers below, so no other file spells a key, and
 * a reader cannot ask for a member under another name than the writer's.
 *
 * The README's summary.json section says what each member means.
 */
#ifndef AP_SCHEMA_H
#define AP_SCHEMA_H

#include <cjson/cJSON.h>

/* E(ID, "name"): the member names, SK_ID. */
#define SCHEMA_KEYS(E)                                                                       \
    /* summary.json: the run */                                                              \
    E(VERSION, "version") E(SCENE, "scene") E(SCENE_NOTE, "scene_note") E(ITEMS, "items")    \
    E(SHARD, "shard") E(PLAN, "plan") E(ORDER, "order") E(RANGES, "ranges")                  \
    /* an item */                                                                            \
    E(NAME, "name") E(KIND, "kind") E(TASK, "task") E(MODEL, "model") E(INPUTS, "inputs")   \
    E(FILES, "files") E(SHA256, "sha256") E(ALT, "alt") E(SIZE_PX, "size_px") E(DPI, "dpi") \
    E(PAGE_PT, "page_pt") E(FRAMES, "frames") E(FPS, "fps") E(T_END, "t_end")                \
    E(FRAME_DT, "frame_dt") E(VIDEO, "video") E(CRF, "crf") E(KEEP_FRAMES, "keep_frames")    \
    E(PARAMS, "params") E(QUANTITIES, "quantities") E(ERROR, "error") E(SWEEP, "sweep")      \
    E(PANELS, "panels") E(LEGEND, "legend") E(SERIES, "series") E(FONT_PX, "font_px")        \
    E(FONTS, "fonts") E(CLOCK, "clock") E(VECTORS, "vectors") E(TEXTS, "texts")              \
    E(MARKERS, "markers") E(WARNINGS, "warnings") E(ENTRY_SHA256, "entry_sha256")            \
    /* an item's sweep */                                                                    \
    E(MODE, "mode") E(KEYS, "keys") E(VALUES, "values")                                      \
    /* a panel */                                                                            \
    E(X, "x") E(Y, "y") E(PLOT_PX, "plot_px") E(LEGEND_PX, "legend_px")                      \
    /* a series */                                                                           \
    E(LABEL, "label") E(PANEL, "panel") E(POINTS, "points") E(KEPT, "kept")                  \
    E(MAX_DEV_PX, "max_dev_px") E(COLOR, "color") E(WIDTH_PX, "width_px")                    \
    E(DASH_PX, "dash_px") E(MARKER_COUNT, "marker_count") E(MARKERS_AT, "markers_at")        \
    E(MARKER_PX, "marker_px") E(TIME_MARKS, "time_marks") E(STEP, "step") E(R_PX, "r_px")    \
    E(PX, "px")                                                                              \
    /* the clock, the vectors, texts and markers */                                          \
    E(BOX_PX, "box_px") E(SCALES, "scales") E(COLORS, "colors") E(ARROWS, "arrows")          \
    E(VELOCITY, "velocity") E(ACCELERATION, "acceleration") E(FORCE, "force")                \
    E(VALUE, "value") E(PX_PER_UNIT, "px_per_unit") E(UNIT, "unit") E(T, "t")                \
    E(FROM_PX, "from_px") E(TO_PX, "to_px") E(MAGNITUDE, "magnitude") E(TEXT, "text")        \
    E(ROLE, "role") E(BOX, "box") E(R, "r")                                                  \
    /* compare.json */                                                                       \
    E(BASELINE, "baseline") E(OUT, "out") E(RTOL, "rtol") E(IMAGE_TOL, "image_tol")          \
    E(DIFF_THRESHOLD, "diff_threshold") E(DIFF_FRAMES_MAX, "diff_frames_max") E(OK, "ok")    \
    E(COUNTS, "counts") E(STATUS, "status") E(NOTES, "notes") E(FILE, "file") E(BY, "by")    \
    E(RMS, "rms") E(MAX, "max") E(PIXELS, "pixels") E(NOTE, "note") E(DIFF, "diff")          \
    /* frames_STATUS, in the order of the statuses from SW_WITHIN */                         \
    E(FRAMES_WITHIN, "frames_within") E(FRAMES_CHANGED, "frames_changed")                    \
    E(FRAMES_NEW, "frames_new") E(FRAMES_MISSING, "frames_missing")                          \
    E(DIFFS, "diffs") E(DIFFS_CAPPED, "diffs_capped") E(FRAME_FILES, "frame_files")          \
    E(ROWS, "rows") E(FIELDS_DIFFER, "fields_differ") E(MAX_REL, "max_rel") E(AT, "at")      \
    E(BASE, "base") E(NEW, "new") E(REL, "rel")

/* E(ID, "word"): the words members take as values, SW_ID. */
#define SCHEMA_WORDS(E)                                                                      \
    /* an item's kind, an automatic param */                                                 \
    E(FIGURE, "figure") E(ANIMATION, "animation") E(AUTO, "auto")                            \
    /* a sweep's mode, in the order of enum sweep_mode */                                    \
    E(OVERLAY, "overlay") E(MODE_PANELS, "panels") E(SEPARATE, "separate")                   \
    E(MODE_FRAMES, "frames")                                                                 \
    /* a text's roles the gallery shows as the title */                                      \
    E(TITLE, "title") E(SUBTITLE, "subtitle")                                                \
    /* a comparison's status, in the order of compare's enum status */                       \
    E(IDENTICAL, "identical") E(WITHIN, "within") E(CHANGED, "changed") E(NEW, "new")        \
    E(MISSING, "missing")                                                                    \
    /* how a file was compared */                                                            \
    E(BY_SHA256, "sha256") E(BY_BYTES, "bytes") E(BY_IMAGE_DATA, "image data")               \
    E(BY_PIXELS, "pixels") E(BY_FIELDS, "fields") E(BY_FRAMES, "frames")

enum schema_key {
#define SCHEMA_ENUM_(id, name) SK_##id,
    SCHEMA_KEYS(SCHEMA_ENUM_)
#undef SCHEMA_ENUM_
    SK_COUNT
};

enum schema_word {
#define SCHEMA_ENUM_(id, name) SW_##id,
    SCHEMA_WORDS(SCHEMA_ENUM_)
#undef SCHEMA_ENUM_
    SW_COUNT
};

/* The member name of k, the word w. */
const char *schema_key(enum schema_key k);
const char *schema_word(enum schema_word w);

/* Whether s is the word w (s may be NULL). */
int schema_is_word(const char *s, enum schema_word w);

/* ---- writing ---- */

/* v as JSON: the shortest decimal that reads back as the same double
 * (cJSON's own printing accepts one that is an ulp off), null when not
 * finite. */
cJSON *schema_number(double v);

/* v[0..n) as an array of schema_number. */
cJSON *schema_numbers(const double *v, int n);

/* Member k of o: a number (schema_number), one printed by cJSON (a count),
 * a string, a word, a bool, any item (o takes it), numbers or ints as an
 * array. schema_put_string returns the new member. */
void schema_put_number(cJSON *o, enum schema_key k, double v);
void schema_put_count(cJSON *o, enum schema_key k, double v);
cJSON *schema_put_string(cJSON *o, enum schema_key k, const char *s);
void schema_put_word(cJSON *o, enum schema_key k, enum schema_word w);
void schema_put_bool(cJSON *o, enum schema_key k, int b);
void schema_put(cJSON *o, enum schema_key k, cJSON *item);
void schema_put_numbers(cJSON *o, enum schema_key k, const double *v, int n);
void schema_put_ints(cJSON *o, enum schema_key k, const int *v, int n);

/* A new empty array or object as member k of o. */
cJSON *schema_put_array(cJSON *o, enum schema_key k);
cJSON *schema_put_object(cJSON *o, enum schema_key k);

/* Member k of o removed (and freed), if there is one. */
void schema_delete(cJSON *o, enum schema_key k);

/* ---- reading (o may be NULL or of any type: then there is no member) ---- */

/* Member k of o, whatever it is, or NULL. */
cJSON *schema_get(const cJSON *o, enum schema_key k);

/* Member k of o when it is a string (its text), an array or an object;
 * else NULL. */
const char *schema_get_string(const cJSON *o, enum schema_key k);
cJSON *schema_get_array(const cJSON *o, enum schema_key k);
cJSON *schema_get_object(const cJSON *o, enum schema_key k);

/* Member k of o when it is a number, parsed or raw (summary_parse makes
 * numbers raw), into *v: 0, or -1 (*v NaN) when it is none. */
int schema_get_number(const cJSON *o, enum schema_key k, double *v);

/* Whether member k of o is the string word w. */
int schema_get_is_word(const cJSON *o, enum schema_key k, enum schema_word w);

#endif
