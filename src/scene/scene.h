/* Scene files: parse and validate.
 *
 * A scene is an INI file (read with inih) listing figure and animation
 * items. Parsing is all-or-nothing: scene_load either returns a fully
 * validated scene, with every default filled in, or a list of errors of the
 * form "FILE:LINE: [section] key: message". Later stages never see a bad
 * value, so they never need to check one.
 */
#ifndef AP_SCENE_H
#define AP_SCENE_H

#include <stddef.h>

#include "core/err.h"
#include "task/task.h"

#define SCENE_NAME_MAX 40 /* a name and "animation " fit inih's 49-character header */
#define SCENE_TEXT_MAX 256
#define SCENE_ALT_MAX 2048 /* an alternative text is a paragraph */
#define SCENE_LABELS_MAX 32 /* legend_labels entries */

enum item_kind { ITEM_FIGURE, ITEM_ANIMATION };

/* Default zlib levels: the fast end, measured in bench/ (level 2 with the
 * run-length strategy encodes a 1600x1000 plot in half the time of level 6
 * for 15% more bytes); png_level = 9 asks for the smallest files. */
#define SCENE_PNG_LEVEL_FIGURE 2
#define SCENE_PNG_LEVEL_FRAMES 2

/* A length as written in a scene: a number and its unit. */
enum scene_unit { UNIT_PX, UNIT_MM, UNIT_CM, UNIT_IN };

struct scene_length {
    double value;
    enum scene_unit unit;
    int line; /* scene line that set it; 0 for the default */
};

/* The smallest figure side: 64 px and 1 inch. */
#define SCENE_MIN_PX 64
#define SCENE_MAX_PX 8192
/* The picture budget: pixels of a figure, of an animation frame, and of a
 * whole animation (frames x pixels). */
#define SCENE_MAX_FIGURE_PX (8192.0 * 8192.0)
#define SCENE_MAX_FRAME_PX 40e6
#define SCENE_MAX_ANIM_PX 2e10

/* A figure's file formats: bits (1 << enum scene_format) of a set. */
enum scene_format { FORMAT_PNG, FORMAT_PDF, FORMAT_SVG, FORMAT_EPS, FORMAT_COUNT };
#define SCENE_FORMAT_WORDS "png,pdf,svg,eps"

/* Each format's file extension, "png" ... */
extern const char *const scene_format_ext[FORMAT_COUNT];

/* Parse a format list ("png, pdf"; case is ignored) into *set. Returns 0,
 * or -1 with a message (without file or key) in err. */
int scene_parse_formats(const char *text, unsigned *set, struct ap_err *err);

/* An animation's videos: bits (1 << enum scene_video) of a set. */
enum scene_video { VIDEO_MP4, VIDEO_WEBM, VIDEO_GIF, VIDEO_COUNT };
#define SCENE_VIDEO_WORDS "mp4,webm,gif"

/* Each video's file extension, "mp4" ... */
extern const char *const scene_video_ext[VIDEO_COUNT];

/* Parse a `vectors` list ("velocity, forces") into *set (enum plot_vector
 * bits), like scene_parse_formats. */
int scene_parse_vectors(const char *text, unsigned *set, struct ap_err *err);

/* Parse a video list ("mp4, gif") into *set, like scene_parse_formats. */
int scene_parse_videos(const char *text, unsigned *set, struct ap_err *err);

/* How an item is drawn: size, resolution, simplification and the figure
 * options a user may set (legend, grid, markers, axis ranges and labels). */
struct render_opts {
    int width, height;        /* pixels, resolved from width_len/height_len and dpi */
    struct scene_length width_len, height_len;
    double dpi;               /* pixels per inch; sizes in points scale with it */
    int dpi_line;
    double tolerance;         /* RDP tolerance, pixels */
    int png_level;            /* zlib level 1..9; 0 picks the kind's default */
    char font[SCENE_TEXT_MAX]; /* fontconfig pattern */
    int font_line;            /* scene line that set it; 0 for the default */
    double font_size;         /* base text size, pt; 0: 10 for print units, 11.5 for px */
    int markers;              /* enum layout_markers (figure/layout.h) */
    double time_marks;        /* s between dots on paths; 0: off; < 0: auto */
    unsigned vectors;         /* arrows on the paths: enum plot_vector bits (plot.h) */
    int vectors_line;         /* the scene line that set them; 0 for none */
    int vector_labels;        /* 1: their magnitudes beside them */
    int legend;               /* enum layout_legend */
    int grid;                 /* 1: grid lines at the ticks */
    int csv;                  /* 1: also write NAME.csv of every series */
    unsigned formats;         /* a figure's files: a set of enum scene_format (PNG) */
    int has_xlim, has_ylim;
    double xlim[2], ylim[2];  /* the main panel's axis ranges, data units */
    char xlabel[SCENE_TEXT_MAX], ylabel[SCENE_TEXT_MAX]; /* "" keeps the task's */
    char alt[SCENE_ALT_MAX];  /* the alternative text; "" for the one plot_alt_text writes */
    int no_title;             /* title = none: no title block at all */
    /* legend_labels = A | - | C: the texts one after another, each ended by
     * a 0 ("-" keeps the plot's), at label_at[0..nlabels) in labels. */
    char labels[SCENE_TEXT_MAX];
    unsigned short label_at[SCENE_LABELS_MAX];
    int nlabels, labels_line;
};

/* A sweep: at most two keys of an item given several values (their
 * params hold the lists); the item is rendered for every combination, the
 * first key's values varying slowest. */
#define SWEEP_MAX_KEYS 2
#define SWEEP_MAX_VALUES 1000
/* An overlay of two keys: the second's values as line styles, of which
 * there are this many (figure/overlay.h's OVERLAY_DASHES). */
#define SWEEP_LINE_STYLES 5
enum sweep_mode { SWEEP_OVERLAY, SWEEP_PANELS, SWEEP_SEPARATE, SWEEP_FRAMES };
#define SWEEP_MODE_WORDS "overlay,panels,separate,frames"

struct item_sweep {
    int nkeys;                 /* 0: no sweep */
    int key[SWEEP_MAX_KEYS];   /* indices into the task's keys */
    enum sweep_mode mode;
    int mode_line;             /* scene line of `sweep`, 0 for the default */
    size_t count;              /* combinations: the product of the keys' values */
    void **args;               /* typed arguments of each combination; owned */
};

/* One [figure NAME] or [animation NAME] section. */
struct item {
    enum item_kind kind;
    char name[SCENE_NAME_MAX];
    int line;                       /* line of its section header */
    const struct task *task;
    struct params params;           /* the task's keys as written, defaults filled in */
    void *args;                     /* the same, typed, for the task's run; owned */
    struct render_opts opts;
    char title[SCENE_TEXT_MAX];     /* "" for the task's default title */
    double fps;                     /* animations only */
    int frames;                     /* animations only */
    int frames_line;                /* its line; 0: not given */
    /* Animations only: the frames' clock and reveal (1 = on, the default);
     * speed (seconds of motion a second of video) or duration (seconds of
     * video), 0 where not given: frames wins, then duration, then speed;
     * the videos to make (0: none but --video's mp4), whether the frames
     * stay after them, and the encoder's crf (-1: its default). */
    int clock, reveal;
    int readout;              /* 1: t, x, y, v in a box on every frame (default off) */
    double speed, duration;
    int speed_line, duration_line;
    unsigned videos;
    int video_line;
    int keep_frames, crf;
    struct item_sweep sweep;
    /* SHA-256 (hex) of everything in the file that defines the item: its
     * kind, name and key = value pairs, and those of [scene], in order;
     * not line numbers or comments. An incremental run compares it. */
    char inputs[65];
};

/* The value (as written: degrees for angles) of swept key j of it in
 * combination i. */
double scene_sweep_value(const struct item *it, size_t i, int j);

/* A parsed scene file. */
struct scene {
    char *path;   /* as given on the command line: what messages name */
    char *source; /* what the outputs name (PNG Source, summary.json "scene"): the
                   * path relative to the current folder when the file is below
                   * it, else its file name, so every spelling gives one bytes */
    char *stem;   /* file name without folder and extension: the output folder */
    struct item *items;
    size_t nitems;
};

/* The page of a vector file of o, points: its physical size where width
 * or height was given in mm, cm or in (85mm is 240.94 pt, whatever the
 * pixels round to), else its pixels at dpi. */
void scene_page_pt(const struct render_opts *o, double page[2]);

/* The base text size of o in points: font_size, or its default. */
double scene_font_pt(const struct render_opts *o);

/* Parse and validate the scene at path. Returns 0, or -1 with one message a
 * problem appended to diag (each starting "path:line: "). */
int scene_load(const char *path, struct scene *s, struct ap_diag *diag);

/* Release everything scene_load allocated. */
void scene_free(struct scene *s);

/* Keys every item accepts besides its task's (for --help and suggestions). */
extern const char *const scene_item_keys[];
extern const size_t scene_item_nkeys;

#endif
