/* Layout: from a plot in data units to a display list in pixels.
 *
 * Layout chooses ticks, measures every label, sizes the margins so nothing
 * is clipped, aligns the panels of a multi-panel figure, places the legend
 * where it hides the least data and the annotations where they fit, and
 * records what it decided (data ranges, plot rectangles, legend text) in a
 * report for summary.json and for the tests that check pixels.
 */
#ifndef AP_LAYOUT_H
#define AP_LAYOUT_H

#include "core/err.h"
#include "core/vec.h"
#include "figure/dlist.h"
#include "figure/plot.h"

struct font;

/* Where the legend goes. The words are the scene key's values, in order. */
enum layout_legend {
    LAYOUT_LEGEND_AUTO,    /* inside where it hides nothing, else outside */
    LAYOUT_LEGEND_OFF,
    LAYOUT_LEGEND_INSIDE,  /* inside, where it hides least */
    LAYOUT_LEGEND_OUTSIDE, /* right of or below the plot */
    LAYOUT_LEGEND_TOP_LEFT, LAYOUT_LEGEND_TOP_RIGHT, LAYOUT_LEGEND_BOTTOM_LEFT, LAYOUT_LEGEND_BOTTOM_RIGHT,
};
#define LAYOUT_LEGEND_WORDS "auto,off,inside,outside,top-left,top-right,bottom-left,bottom-right"
#define LAYOUT_LEGEND_WORDS_LIST "auto", "off", "inside", "outside", "top-left", "top-right", \
                              "bottom-left", "bottom-right"

/* Per-step markers: thinned to stay apart, all of them, or none. */
enum layout_markers { LAYOUT_MARKERS_AUTO, LAYOUT_MARKERS_ON, LAYOUT_MARKERS_OFF };
#define LAYOUT_MARKERS_WORDS "auto,on,off"

#define LAYOUT_LABELS_MAX 32

/* Image size, resolution, font and the user's figure options. */
struct layout_opts {
    int width, height; /* px */
    double dpi;
    struct font *font;
    double font_pt;    /* base text size, pt: ticks and legend; the rest derive from it */
    int animated;      /* 1: the still layer of an animation (timed curves faint) */
    int reveal;        /* with animated: timed points, marks and the Results box go to
                        * rep->reveals, for the frames from their time on */
    enum layout_legend legend;
    enum layout_markers markers;
    int grid;          /* 1: grid lines at the ticks */
    int has_xlim, has_ylim;
    double xlim[2], ylim[2]; /* the main panel's axis ranges */
    const char *xlabel, *ylabel; /* the main panel's axis labels; NULL keeps the plot's */
    int no_title;      /* 1: no title block (title = none) */
    const char *legend_labels[LAYOUT_LABELS_MAX]; /* the legend's texts in order ("-": the
                                                * plot's); the first n_legend_labels */
    size_t n_legend_labels;
};

/* What an animation shows from time t on (layout_report.reveals). */
struct layout_reveal {
    double t;
    struct dlist dl;
};

/* Where a panel ended up: its data ranges and its data rectangle in pixels
 * (x0 maps to left, x1 to right, y0 to bottom, y1 to top). */
struct layout_panel {
    double x0, x1, y0, y1;
    int left, top, right, bottom;
    int has_legend;
    int legend_px[4]; /* the legend box, [left, top, right, bottom] */
};

/* A plotted curve's statistics and style; simplification fills kept and
 * max_dev_px. */
struct layout_series {
    char *name;
    int panel;
    size_t points, kept;
    double max_dev_px;
    struct rgba color;
    double width_px, dash_on_px, dash_off_px;
    size_t n_markers;     /* per-step markers drawn; 0: none */
    size_t *marker_at;    /* their points' indices, ascending; NULL: the first n_markers */
    double marker_px;            /* their radius */
    double time_step;     /* s between its time marks as drawn; 0: none */
    double *time_marks;   /* their centres, px: x0, y0, x1, y1 ... */
    size_t n_time_marks;
    double time_mark_px;  /* their radius */
};

/* What a drawn text is, for summary.json's `texts`. */
enum layout_text_role { TEXT_TITLE, TEXT_PANEL_TITLE, TEXT_TICK, TEXT_AXIS_LABEL, TEXT_LEGEND,
                     TEXT_ANNOTATION, TEXT_NOTE, TEXT_INFO, TEXT_SUBTITLE,
                     TEXT_VECTOR_LABEL };

/* The role's name in summary.json ("panel_title"). */
const char *layout_text_role_name(enum layout_text_role r);

/* A drawn text and the box that holds all of its ink: [l, t, r, b) px. */
struct layout_text {
    char *text;
    enum layout_text_role role;
    int box[4];
    double t; /* an animation with reveal shows it from this time on (s); NaN: always */
};

/* A marked point as drawn: its panel, centre and outer radius, px. */
struct layout_mark {
    int panel;
    double x, y, r;
    double t; /* shown from this time on in an animation with reveal (s); NaN: always */
    struct rgba color; /* its fill */
};

/* An arrow of a figure (`vectors`): its path, kind and time, from its base
 * to its tip (px), and the magnitude it stands for (its scale's unit). */
struct layout_arrow {
    char *series;
    int kind; /* enum plot_arrow */
    double t, x0, y0, x1, y1, magnitude;
};

/* What layout decided, for summary.json. */
struct layout_report {
    AP_VEC(struct layout_panel) panels;
    AP_VEC(char *) legend;
    AP_VEC(struct layout_series) series;
    AP_VEC(struct layout_text) texts;
    AP_VEC(char *) warnings; /* e.g. the figure is too small for its text */
    AP_VEC(struct layout_mark) marks;
    /* An animation's parts that appear when the motion reaches them: each
     * a time and what to draw from then on (layout_frame adds it). */
    AP_VEC(struct layout_reveal) reveals;
    /* The font files the texts draw from, the chosen font's first, then
     * the fallbacks of characters it lacks (src/text/font.h). */
    AP_VEC(char *) fonts;
    double font_px;          /* base text size, px */
    double style_px;         /* px per point of a plot_style size (lines, markers) */
    /* An animation's clock: its panel (-1: none) and its box, fixed for
     * every frame (the widest reading fits), in the panel's corner that
     * covers the least of the curves. */
    int clock_panel;
    struct dlist_rect clock_box;
    /* `vectors`: each scale's (enum plot_arrow_scale) legend value (0: no
     * arrows of it) and pixels per unit, and a figure's arrows. */
    double arrow_value[SCALE_COUNT], arrow_px[SCALE_COUNT];
    AP_VEC(struct layout_arrow) arrows;
};

/* Lay out p at o into dl (initialised here) and fill rep. Nothing drawn
 * overlaps: where the size cannot hold everything, the least important
 * elements are left out and rep->warnings says so, with the smallest size
 * that fits. With dl NULL only the plan is made: rep gets the panels, the
 * sizes and the warnings, but no texts, legend or series. Returns 0 or -1. */
int layout_figure(const struct plot *p, const struct layout_opts *o, struct dlist *dl,
               struct layout_report *rep, struct ap_err *err);

/* An animation's timed curves in pixels, once for all its frames: v[i]
 * is series i's (q NULL for an untimed one), with the indices of the
 * points simplification keeps (kept, ascending; NULL until simplified,
 * src/simplify). */
struct layout_trail {
    struct dlist_point *q;
    size_t n;
    size_t *kept, nkept;
};
struct layout_trails {
    struct layout_trail *v;
    size_t n;
};

/* Map each timed series of p, laid out in rep, to pixels. */
void layout_trails_map(const struct plot *p, const struct layout_report *rep, struct layout_trails *tr);
void layout_trails_free(struct layout_trails *tr);

/* The moving parts of an animation frame at time t (s), to draw over the
 * still layer layout_figure made with o->animated: each timed curve's trail up
 * to t, and a ball at its head. dl is initialised here. With trails
 * (simplified, or NULL), a trail is the kept points up to t and the
 * exact segment to the ball. The kept points up to t are a prefix of the
 * next frame's, so the pixels they drew stay as they are; only the last
 * segment, from the last kept point to the ball, is redrawn (it becomes
 * the segment between two kept points when the ball passes one). */
void layout_frame(const struct plot *p, const struct layout_report *rep, const struct layout_opts *o,
               const struct layout_trails *trails, double t, struct dlist *dl);

/* The clock's reading at time t, as an animation frame shows it
 * ("t = 1.25 s": as many decimals as the frame step p->clock_step needs,
 * at most three). */
void layout_clock_text(const struct plot *p, double t, char *buf, size_t size);

/* The end of the plot's time span: the latest time of any timed curve (s),
 * or 0 when nothing moves. */
double layout_time_end(const struct plot *p);

/* Release a report. */
void layout_report_free(struct layout_report *rep);

#endif
