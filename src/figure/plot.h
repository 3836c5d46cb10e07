/* What a figure shows, in data units: a task's description, layout's input.
 *
 * A task's `describe` (src/task/) turns model results into a struct plot:
 * panels with axis labels, curves, marked points, filled regions and legend
 * entries. It decides what is shown and in which style, never where in
 * pixels; that is layout's job. Sizes in styles are points (1/72 in), so a figure keeps its
 * proportions at any dpi.
 */
#ifndef AP_PLOT_H
#define AP_PLOT_H

#include <stddef.h>

#include "core/vec.h"
#include "figure/dlist.h"

/* The Okabe-Ito palette, its light four darkened to 3:1 against white:
 * distinguishable with every common colour-vision deficiency. */
extern const struct rgba palette_blue, palette_vermillion, palette_green, palette_orange,
    palette_sky, palette_purple, palette_yellow, palette_black, palette_grey;

/* How a curve or point is drawn. */
struct plot_style {
    struct rgba color;
    double width_pt;           /* line width; 0 for no line */
    double dash_on_pt, dash_off_pt; /* 0, 0: solid */
    int marker;                /* 1 to draw a marker at the point(s) */
    enum dlist_marker shape;
    double marker_pt;          /* marker radius */
};

/* A curve: x[i], y[i] in data units. */
struct plot_series {
    char *name;   /* short id for summary.json, e.g. "trajectory" */
    int panel;
    double *x, *y; /* owned */
    double *t;     /* time of each point (s), or NULL: animations move along it */
    size_t n;
    struct plot_style style;
    int steps;     /* 1: its markers are per-step and may be thinned (markers = auto) */
    int marks;     /* 1: its points are marks with times (a bounce's contacts): an
                    * animation shows each from its time on, with no trail or ball */
    int piece;     /* 1: a piece of a longer path (split where it crosses a map's edge or
                    * goes out of view): an animation's ball is on it only during its
                    * own span of time */
    int path;      /* 1: a path in space over time: time marks go on it */
    double *vx, *vy; /* with path: dx/dt and dy/dt at each point (data units per s), for
                      * time marks between the points exactly; NULL: straight lines */
    /* With path and velocities: the acceleration at each point (data units
     * per s^2) in two parts, gravity (gx, gy) and drag (dx, dy; NULL for
     * none), and the body's mass (kg): what `vectors` draws as arrows. */
    double *gx, *gy, *dx, *dy;
    double mass;
};

/* One marked point, with optional text beside it. */
struct plot_point {
    int panel;
    double x, y;
    struct plot_style style;
    char *annotation; /* drawn next to the point; NULL for none */
    double t;         /* when the motion reaches it (s), NAN for always: an animation
                       * with reveal shows it, and its annotation, from then on */
};

/* A filled region (polygon in data units). */
struct plot_fill {
    int panel;
    double *x, *y;
    size_t n;
    struct rgba color;
};

enum legend_kind { LEGEND_LINE, LEGEND_MARKER, LEGEND_FILL, LEGEND_ARROW };

/* The arrows `vectors` draws on paths (a set of these bits), each kind of
 * arrow its own entry in plot_vector_kinds. */
enum plot_vector {
    PLOT_VEC_VELOCITY = 1,
    PLOT_VEC_COMPONENTS = 2,   /* v_x and v_y, along the axes */
    PLOT_VEC_ACCELERATION = 4, /* the total */
    PLOT_VEC_FORCES = 8,       /* weight and drag, apart */
};
#define PLOT_VECTOR_WORDS "velocity,components,acceleration,forces"
/* The words of the bits, in order: plot_vector_words[b] names bit 1 << b. */
#define PLOT_VECTOR_COUNT 4
extern const char *const plot_vector_words[PLOT_VECTOR_COUNT];

/* The arrows, one kind each: what they show and the scale they share
 * (velocity and its components one scale, the forces another). */
enum plot_arrow { ARROW_VELOCITY, ARROW_VX, ARROW_VY, ARROW_ACCELERATION, ARROW_WEIGHT,
                  ARROW_DRAG, ARROW_COUNT };
enum plot_arrow_scale { SCALE_VELOCITY, SCALE_ACCELERATION, SCALE_FORCE, SCALE_COUNT };
struct plot_arrow_kind {
    const char *name;   /* summary.json's and the legend's word: "velocity" */
    const char *legend; /* "Velocity"; NULL: no entry of its own (v_y shares v_x's) */
    enum plot_vector set; /* the `vectors` word that draws it */
    enum plot_arrow_scale scale;
    struct rgba color;
};
extern const struct plot_arrow_kind plot_arrow_kinds[ARROW_COUNT];
/* The unit of each scale ("m/s", "m/s²", "N"), and its plain ASCII form. */
extern const char *const plot_scale_unit[SCALE_COUNT], *const plot_scale_unit_ascii[SCALE_COUNT];

/* Arrow k of series s at a state (x, y, vx, vy, gx, gy, dx, dy) of it:
 * the vector in data units (per second, or per second squared, or N). */
void plot_arrow_vector(const struct plot_series *s, enum plot_arrow k, const double st[8],
                       double v[2]);

/* A line behind the data (a map's coastlines): drawn under the series and
 * clipped to its panel; not an axis extent, not reported in summary.json or
 * the CSV, and no obstacle for the legend (like the grid). */
struct plot_backdrop {
    int panel;
    double *x, *y; /* owned */
    size_t n;
    struct plot_style style;
};

/* A lit sphere in a panel's view: centred at the data origin, seen through
 * a pinhole camera at `distance` radii with field of view `scale` (tan of
 * half of it) such that the panel's data units are the view's; drawn under
 * everything else of the panel. */
struct plot_sphere {
    int panel;
    double distance, scale;
    struct rgba color;
};

struct plot;

/* Content of one panel that changes from frame to frame of an animation
 * (a planet turning under the flight). In an animation, the panel's still
 * layer keeps only its spheres and timed series (those are drawn in the
 * frame of the panel's axes); for each frame, `draw` adds to `frame` (an
 * empty plot) the backdrops, untimed series and points of time t, for
 * this panel, and those are drawn under the trails. A figure ignores it
 * and draws the panel's own content. `release` frees ctx with the plot. */
struct plot_motion {
    int panel;
    void (*draw)(const void *ctx, int panel, double t, struct plot *frame);
    void (*release)(void *ctx);
    void *ctx;
};

/* A colour bar beside a panel: viridis from the value lo (bottom) to hi
 * (top), with nice ticks and a label; label NULL for none. */
struct plot_colorbar {
    char *label; /* owned */
    int panel;
    double lo, hi;
};

/* A legend entry: its text and a sample drawn in the entry's style;
 * `series` is the curve it names, or -1. */
struct plot_legend {
    int panel;
    char *text;
    enum legend_kind kind;
    struct plot_style style;
    int series;
    int point; /* the marked point it names (plot_point's), or -1 */
    int arrow; /* LEGEND_ARROW: its enum plot_arrow; the sample is its scale bar */
};

#define PLOT_INCLUDE_MAX 8

/* One set of axes. */
struct plot_panel {
    char *title;          /* NULL for none */
    char *xlabel, *ylabel;
    /* Ranges the axes must include besides the data (e.g. y = 0). */
    double include_x[PLOT_INCLUDE_MAX], include_y[PLOT_INCLUDE_MAX];
    int n_include_x, n_include_y;
    int exact_x;          /* 1: the x axis spans exactly the data (0..90 degrees) */
    int exact_y;          /* 1: likewise the y axis (latitudes -90..90) */
    int degrees;          /* 1: its exact axes are in degrees: ticks may step by 30,
                           * 45, 60, 90 or 180 (a map's -180..180) */
    int has_lim;          /* 1: the axes span lim exactly (x0, x1, y0, y1), as a user's
                           * xlim and ylim would; what lies outside is clipped */
    double lim[4];
    int bare;             /* 1: no frame, ticks, grid or axis labels (a globe's view) */
    int equal;            /* 1: a data unit is as long on x as on y, the rectangle
                           * centred in its cell */
    int no_headroom;      /* 1: the axes never grow for a legend (a sweep's frames,
                           * whose axes stay still from frame to frame) */
    int own_view;         /* 1: its coordinates are the figure's own camera's (a
                           * globe), so an overlay of several figures keeps only
                           * the first one's curves and points there */
};

/* A whole figure. */
struct plot {
    char *title;
    char *title_short; /* the default title without its shared defaults (g, h = 0), or NULL */
    char *note;  /* a warning shown on the figure, e.g. an unreachable target */
    int cols;    /* panels per row */
    int main_panel; /* the trajectory panel: xlim, ylim, xlabel, ylabel apply to it */
    char *stamp;    /* a text boxed in the main panel's top-left corner (a sweep frame's
                     * "θ = 30°"), or NULL */
    int clock;      /* 1: each animation frame shows "t = ... s" in clock_panel's corner */
    int readout;    /* 1: the clock's box also shows x, y, v_x, v_y and |v| of the main
                     * path (layout_clock_text), clock or not */
    int clock_panel;
    double clock_step; /* seconds between frames: the clock's decimals (0: two) */
    AP_VEC(struct plot_panel) panels;
    AP_VEC(struct plot_series) series;
    AP_VEC(struct plot_point) points;
    AP_VEC(struct plot_fill) fills;
    AP_VEC(struct plot_backdrop) backdrops;
    AP_VEC(struct plot_sphere) spheres;
    AP_VEC(struct plot_legend) legend;
    unsigned vectors;     /* enum plot_vector bits: arrows on the paths (plot_vectors) */
    unsigned vectors_asked; /* ... and those the scene asked for */
    int vector_labels;    /* 1: each arrow's magnitude written beside it */
    double time_step;     /* s between time marks on paths; 0: none (plot_time_marks) */
    AP_VEC(char *) info; /* result lines, shown in a free cell of the panel grid */
    struct plot_motion motion; /* draw NULL: nothing moves but the trails */
    struct plot_colorbar colorbar;
};

/* An empty plot with the given title (copied). */
void plot_init(struct plot *p, const char *title);

/* Release everything a plot owns. */
void plot_free(struct plot *p);

/* Add a panel with axis labels (copied); returns its index. */
int plot_panel(struct plot *p, const char *xlabel, const char *ylabel);

/* Make panel's axes include the value v on x (axis 0) or y (axis 1). */
void plot_include(struct plot *p, int panel, int axis, double v);

/* What panel's content spans, before any headroom: x0, x1, y0, y1 (finite
 * values of series, points and fills, and the included values); DBL_MAX
 * and -DBL_MAX on an axis with nothing. */
void plot_bounds(const struct plot *p, int panel, double b[4]);

/* Add a curve (arrays copied); legend text may be NULL. Returns its index. */
int plot_series(struct plot *p, int panel, const char *name, const double *x, const double *y,
                size_t n, struct plot_style style, const char *legend);

/* Give series `id` the time of each of its points (copied): an animation
 * then draws its trail and a moving ball along it. */
void plot_series_time(struct plot *p, int id, const double *t);

/* Series id, timed, is a path in space: time marks (plot_time_marks) go on
 * it. vx and vy (copied; NULL for none) are its velocity in data units per
 * second, which puts a mark between two points on the cubic through them
 * (exact for a parabola) instead of the chord. */
void plot_series_path(struct plot *p, int id, const double *vx, const double *vy);

/* Series id's acceleration (copied): gravity gx, gy and drag dx, dy (NULL
 * for none) at each point, and its mass m (kg), for `vectors`. */
void plot_series_accel(struct plot *p, int id, const double *gx, const double *gy,
                       const double *dx, const double *dy, double m);

/* The same under uniform gravity g (m/s^2, downwards) alone. */
void plot_series_gravity(struct plot *p, int id, double g, double m);

/* Arrows on every path with velocities (set: enum plot_vector bits), with
 * their magnitudes written beside them if labels: a legend entry for each
 * kind drawn, whose sample is the scale bar (layout adds its value).
 * Returns the bits that some path can draw (forces need an acceleration). */
unsigned plot_vectors(struct plot *p, unsigned set, int labels);

/* Time marks every `step` seconds on every path, the first at its start
 * (once: a plot that has them keeps its step):
 * step < 0 picks 1, 2 or 5 x 10^n so that the longest path has 8 to 25;
 * a legend entry says so ("Dots every 0.1 s"). Returns the step, 0 when no
 * path has time. */
double plot_time_marks(struct plot *p, double step);

/* A time mark's radius, pt: at least this, and 1.2 line widths. */
#define PLOT_TIME_MARK_PT 1.8

/* Add a marked point; annotation and legend may be NULL. */
void plot_point(struct plot *p, int panel, double x, double y, struct plot_style style,
                const char *annotation, const char *legend);

/* When the motion reaches the point added last: t (s). */
void plot_point_time(struct plot *p, double t);

/* Add a filled polygon (arrays copied); legend may be NULL. */
void plot_fill(struct plot *p, int panel, const double *x, const double *y, size_t n,
               struct rgba color, const char *legend);

/* Add a backdrop line (copied). */
void plot_backdrop(struct plot *p, int panel, const double *x, const double *y, size_t n,
                   struct plot_style style);

/* Add a lit sphere (see struct plot_sphere). */
void plot_sphere(struct plot *p, int panel, double distance, double scale, struct rgba color);

/* Add a legend entry of its own (not tied to a curve or point). */
void plot_legend_entry(struct plot *p, int panel, const char *text, enum legend_kind kind,
                       struct plot_style style);

/* Give panel a plot_motion (ctx is owned by the plot from now on). */
void plot_motion(struct plot *p, int panel,
                 void (*draw)(const void *ctx, int panel, double t, struct plot *frame),
                 void (*release)(void *ctx), void *ctx);

/* A solid line style. */
struct plot_style plot_line(struct rgba color, double width_pt);

/* A marker style (no line). */
struct plot_style plot_marker(struct rgba color, enum dlist_marker shape, double radius_pt);

/* Format v for a legend, annotation or title as a careful author writes
 * it: PLOT_SIG significant figures (trailing zeros dropped), exactly whole
 * numbers (a key as typed) in full, runs of five digits or more grouped in threes by thin spaces
 * (12 345, 0.007 854; runs of four stay whole: 2574, 0.1332),
 * ×10ⁿ from 10^5 (whole numbers from 10^9) and below 10^-4, and the true
 * minus sign. */
#define PLOT_SIG 4
void plot_format(char *buf, size_t n, double v);

/* A key's value (a title's inputs, a sweep's legend) as plot_format writes
 * it, but with every digit of its whole part: period = 86 164 s, where a
 * result of four figures would be 86 160. */
void plot_format_input(char *buf, size_t n, double v);

/* v as plot_format writes it, but with no digit finer than its estimated
 * absolute error supports (2 error <= the last digit's unit): R = 1.137 m
 * with an error of 2e-4 m is "1.14". At least one figure. */
void plot_format_error(char *buf, size_t n, double v, double error);

/* v as plot_format writes it, but 0 when it is below 1e-9 of `scale` (the
 * size of what it is compared with: the other coordinate of a point, the
 * distance an offset is part of), where it is rounding, not a result:
 * "(0, 3.28) m", not "(1.247×10⁻¹³, 3.28) m". */
void plot_format_scaled(char *buf, size_t n, double v, double scale);

/* v with exactly `decimals` digits after the point, grouped and signed as
 * plot_format does (tick labels, lists that share their decimals). */
void plot_format_fixed(char *buf, size_t n, double v, int decimals);

/* The decimals that show every value of v[0..n) to PLOT_SIG significant
 * figures: one number of decimals for a list (30.0, 45.0, 70.5). */
int plot_list_decimals(const double *v, size_t n);

/* e as superscript digits, e.g. -3 as "⁻³". */
void plot_superscript(char *buf, size_t n, int e);

/* What a legend text names, without its numbers (malloc'd): "Apogee
 * (5.069, 3.282) m" is "Apogee", "Range R = 11.15 m" is "Range R", "Path:
 * e = 0.7" is "Path". */
char *plot_kind_text(const char *text);

/* The figure's alternative text (malloc'd), from what it shows: its title,
 * panels and axes, legend entries, colour bar, Results box and note. */
char *plot_alt_text(const struct plot *p);

/* Add a line of results to the figure's info box (copied). */
void plot_info(struct plot *p, const char *line);

#endif
