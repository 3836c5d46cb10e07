/* The layout's private header: the state every stage of the plan shares.
 *
 * layout_figure (plan.c) lays a figure out in stages, each in its own file:
 * text.c measures and wraps text, axes.c chooses ticks and the gutters
 * they need, grid.c arranges the panels, legend.c places the legends and
 * thins per-step markers, annotate.c places the annotations and the
 * Results box, plan.c decides what is given up when the size cannot hold
 * everything, draw.c turns the plan into a display list, and frame.c
 * draws an animation's moving parts over it. struct ctx carries what the
 * stages decide; a stage reads what earlier stages wrote and writes its
 * own fields, so the phase of each field is that of the file that sets it.
 */
#ifndef AP_LAYOUT_INTERNAL_H
#define AP_LAYOUT_INTERNAL_H

#include <math.h>

#include "figure/layout.h"
#include "figure/occupancy.h"
#include "figure/ticks.h"

/* Text sizes and spacing in ems of the base font. */
#define EM_TITLE 1.3
#define EM_LABEL 1.1
#define EM_PANEL_TITLE 1.1
#define EM_ANNOT 1.0
#define EM_NOTE 1.0
#define EM_PAD 0.5         /* outer margin */
#define EM_TICK_LEN 0.35
#define EM_TICK_PAD 0.3
#define EM_LABEL_PAD 0.45
#define EM_GAP_X 1.0       /* between grid columns, beyond their gutters */
#define EM_GAP_Y 0.7
#define EM_TITLE_GAP 0.45
#define INFO_LEADING 1.05  /* the Results box's lines, in line heights (matplotlib's 1.2 em) */
#define EM_INSET 0.4       /* legend and annotations keep this far inside the frame */
#define EM_MIN_W 5.0       /* the smallest useful data rectangle */
#define EM_MIN_H 3.5

/* plot_style sizes are points at this base size, and scale with the font:
 * at 11.5 pt a figure looks as apogee 0.1 drew it. */
#define STYLE_BASE_PT 11.5
#define PT_GRID 0.7
#define PT_FRAME 0.9
#define PT_LEADER 0.6
#define PT_BALL 5.5    /* radius of an animation's moving ball */
#define FAINT 0.22f    /* opacity of a path still to be travelled */
#define MAX_LINES 3

/* Colours of the figure's furniture (layout/plan.c). */
extern const struct rgba layout_ink, layout_grid_ink, layout_leader_ink, layout_white;

/* What the plan gives up to make room, in this order: a level gives up
 * its own element and every one before it (plan.c). Text is never shrunk:
 * before any of these, the legend moves inside into headroom or into a
 * free grid cell, and its entries lose their numbers (compact), which
 * summary.json and the annotations keep. A legend with no place at any
 * level is given up alone where that leaves out less (legend_off). */
enum concession {
    CONCEDE_NOTHING,
    CONCEDE_RESULTS_CELL,  /* the Results box's grid cell goes to the panels */
    CONCEDE_TITLE_INPUTS,  /* the default title's line of inputs */
    CONCEDE_TITLE,         /* the whole title */
    CONCEDE_AXIS_LABELS,   /* the axis labels, but for their ticks' scale */
    CONCEDE_LEGEND,        /* the legend */
    CONCEDE_PANEL_TITLES,  /* last: what tells panels apart */
};
#define CONCEDE_LAST CONCEDE_PANEL_TITLES

/* The per-step markers of a series: at[0..n) its point indices, ascending,
 * or, with at NULL, its first n points. */
struct layout_marks {
    size_t *at;
    size_t n;
};

/* A text wrapped onto lines at one size. */
struct lines {
    char *line[MAX_LINES];
    int n;
    double size; /* px */
    int w, h;    /* widest line, total height, px */
};

enum legend_where { LEG_NONE, LEG_INSIDE, LEG_RIGHT, LEG_BELOW, LEG_CELL };

struct legend_box {
    int n, ncol;
    double size, row, sample, gap, padx, pady, colgap;
    double colw[16];
    double w, h;
    enum legend_where where;
    struct dlist_rect box;
};

/* Everything layout works out about one panel. */
struct pstate {
    double b0[4];          /* data bounds, y with headroom (axes.c) */
    double b[4];           /* the same with a legend's headroom (legend.c) */
    int fixed_x, fixed_y;  /* user limits */
    double lim[4];
    struct ticks tx, ty;
    int every_x, every_y;  /* label every n-th tick */
    double x0, x1, y0, y1; /* axis ranges */
    const char *xsrc, *ysrc; /* axis labels as the plot (or user) gives them */
    char xlabel[600], ylabel[600];
    int show_xlabel, show_ylabel;
    int x_scale_only, y_scale_only; /* the label is left out but for its ×10ⁿ */
    struct lines title;
    int row, col;
    double gl, gr, gt, gb;  /* gutters the panel needs, px */
    double gr_base, gb_base; /* the same without an outside legend */
    double cb_x;             /* a colour bar's left edge, from the data's right edge */
    struct legend_box leg;
    struct occupancy occ;
    int has_occ;
    double occupancy_key[9];     /* what occ was built for: rectangle, ranges, strides */
};

/* A `vector_labels` text waiting for the end of the drawing (arrows.c). */
struct arrow_label {
    char text[48];
    int bx[2], by[2]; /* its two places, either side of the arrow */
    int panel;
    struct rgba color;
};

struct ctx {
    double text_t;           /* the reveal time of the texts drawn now (NaN: always) */
    const struct plot *p;
    const struct layout_opts *o;
    struct dlist *dl;        /* NULL while planning */
    struct layout_report *rep;
    double W, H;
    double px;               /* pixels per point */
    double em, sp;           /* base font, px; px per plot_style point */
    double fs_title, fs_label, fs_ptitle, fs_tick, fs_legend, fs_annot, fs_note;
    int cap_tick;
    int np;
    struct pstate *ps;
    struct layout_panel *fp;    /* the rectangles, as reported */
    int cols, rows, info_cell;
    enum concession level;   /* what is given up (plan.c), this and all before it */
    int legend_off;          /* 1: the legend alone is given up, at any level (plan.c) */
    int compact;             /* 1: legend entries without their numbers (plan.c) */
    int corner_unmet;        /* the legend's corner, or inside, could not be freed (legend.c) */
    int use_info;
    int titles_dropped;      /* the last arrange had no room for a panel title */
    int titles_shortened;    /* ... or had to shorten one (grid.c) */
    int labels_cut;          /* the last arrange cut an axis label's name (text.c) */
    struct lines title, subtitle, note;
    double header_h;
    double footer_h;         /* legends below the grid */
    double *colL, *colR, *rowT, *rowB, dw, dh;
    int info_ok;
    AP_VEC(char *) info_lines; /* the info box's lines as drawn: long ones wrapped */
    char **legend_text;      /* per legend entry, as drawn */
    struct layout_marks *marks; /* per series: the per-step markers drawn (legend.c) */
    AP_VEC(struct dlist_rect) taken;
    AP_VEC(struct dlist_rect) ann_box;   /* per annotated point, if placed */
    AP_VEC(int) ann_ok;
    AP_VEC(char *) dropped;  /* what was left out */
    AP_VEC(struct arrow_label) arrow_labels; /* drawn last, where they fit (arrows.c) */
    int clock_k;             /* an animation's clock: its panel (-1 none) and box */
    struct dlist_rect clock_box;
    double occupancy_scale;        /* the occupancy grid's cells, in em / 6 (1; larger for the
                              * trial layouts of smallest_fit, which need no finer grid
                              * than the figure's own) */
};

static inline double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static inline int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Data to pixel coordinates within a laid-out panel. */
static inline struct dlist_point layout_map(const struct layout_panel *pn, double x, double y)
{
    struct dlist_point q;
    q.x = pn->left + (x - pn->x0) / (pn->x1 - pn->x0) * (pn->right - pn->left);
    q.y = pn->bottom - (y - pn->y0) / (pn->y1 - pn->y0) * (pn->bottom - pn->top);
    return q;
}

static inline double layout_marker_px(const struct ctx *c, const struct plot_style *st)
{
    return st->marker_pt * c->sp;
}

static inline int layout_rects_overlap(struct dlist_rect a, struct dlist_rect b)
{
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

static inline int layout_rect_inside(struct dlist_rect b, const struct layout_panel *f, double inset)
{
    return b.x0 >= f->left + inset && b.x1 <= f->right - inset && b.y0 >= f->top + inset &&
           b.y1 <= f->bottom - inset;
}

static inline struct dlist_rect layout_panel_rect(const struct layout_panel *fp)
{
    struct dlist_rect r = {fp->left, fp->top, fp->right, fp->bottom};
    return r;
}

/* ---- text.c: measuring, wrapping and drawing text ---- */

/* Ink box of s at size with its baseline starting at (x, y). */
struct dlist_rect layout_ink_box(struct ctx *c, double size, const char *s, int x, int y,
                              int vertical, int *width);

/* Draw s with its baseline starting at (bx, by) and record it, unless its
 * ink would leave the image (2 px margin) or overlap a text already drawn:
 * the last guard of "nothing clipped, nothing overlaps", for sizes where
 * even the least figure does not fit. */
int layout_emit_text(struct ctx *c, double size, const char *s, int bx, int by, int vertical,
                     struct rgba color, enum layout_text_role role);

/* Draw s with its anchor at (x, y): halign 0 left, 0.5 centre, 1 right; y
 * is the baseline, or the middle of the capitals when vcentre. Returns the
 * ink box. */
struct dlist_rect layout_put_text(struct ctx *c, double size, const char *s, double x, double y,
                               double halign, int vcentre, struct rgba color,
                               enum layout_text_role role);

int layout_line_height(struct ctx *c, double size);

void layout_lines_free(struct lines *l);

/* Wrap s to wmax in at most max lines at size (never smaller). Returns 1
 * if it fits; otherwise out holds nothing. */
int layout_fit_text(struct ctx *c, const char *s, double size, double wmax, int max,
                    struct lines *out);

/* s shortened with an ellipsis at its end until it fits wmax in max lines
 * at size. Returns 1 when it had to be shortened. */
int layout_shorten(struct ctx *c, const char *s, double size, double wmax, int max,
                   struct lines *out);

/* The title, and the default title's inputs ("Task N: name  —  u = ...")
 * as a line of their own at the base size. */
void layout_header_fit(struct ctx *c);

/* Fit an axis label to `room` px: first by dropping leading words of its
 * name ("Horizontal distance x (m)" -> "Distance x (m)" -> "X (m)" is not
 * done: the symbol and unit stay), then by shrinking to 0.8 em, then by the
 * symbol and unit alone, "x (×10⁶ m)" (or the last word, "Distance (m)"),
 * then by an ellipsis inside the name,
 * so that the unit and the ticks' scale stay; then by the unit alone; then
 * by an ellipsis. Returns the font size. */
void layout_fit_label(struct ctx *c, char *label, double room);

/* ---- axes.c: data ranges, ticks, gutters and axis labels ---- */

void layout_data_bounds(const struct plot *p, int panel, double b[4]);

/* The widest tick label of t, px, and the labels' cap height. */
int layout_max_label_width(struct ctx *c, const struct ticks *t, int every);

/* Ticks for a data rectangle of len px: the most that fit the measured
 * labels (x: widths side by side, y: cap heights), from a density of one
 * tick per 5.5 ems (x) or 3.2 ems (y) and at most 9, about what matplotlib
 * shows. */
void layout_fit_ticks(struct ctx *c, struct pstate *s, int axis, double len);

int layout_tick_labelled(const struct ticks *t, int every, int i);

/* Ticks of a colour bar len px tall. */
void layout_colorbar_ticks(struct ctx *c, double len, struct ticks *t);

int layout_has_colorbar(const struct ctx *c, int i);

/* The gutters panel i needs around its data rectangle. */
void layout_panel_gutters(struct ctx *c, int i);

/* Which panels show their axis labels: a label is shared with the panel
 * below (x) or to the left (y) when both have the same label and range.
 * When the size leaves labels out, an axis whose ticks are scaled keeps
 * the scale alone, "(×10⁻¹² m)": without it the numbers would be wrong. */
void layout_share_labels(struct ctx *c);

/* An axis label with its ticks' scale; with scale_only just the scale and
 * unit, "(×10⁻¹² m)" (empty when the ticks need none). */
void layout_axis_label(const struct ticks *t, const char *src, int scale_only, char *buf,
                       size_t n);

/* Where panel i's axis labels may run: the x label along the bottom band,
 * right of the y label's column; the y label up the left band, above the
 * x label's line. Both stay inside the panel's cell. */
void layout_label_rooms(struct ctx *c, int i, struct dlist_rect *xr, struct dlist_rect *yr);

/* Shrink f's rectangle about its centre so that a data unit is as long on
 * x as on y. */
void layout_equal_aspect(struct layout_panel *f);

/* ---- grid.c: the grid of panels ---- */

/* Lay the panels out in `cols` columns: gutters, rectangles and ticks, three
 * passes (ticks depend on the rectangles, gutters on the tick labels).
 * Returns a score (higher is better), or -1 when a rectangle is too small. */
double layout_arrange(struct ctx *c, int cols);

/* The rectangle of grid cell (row, col) including its gutters. */
struct dlist_rect layout_cell_rect(const struct ctx *c, int row, int col);

/* The grid with the best score for the figure's aspect. */
int layout_choose_cols(struct ctx *c, double *score);

int layout_plots_fit(const struct ctx *c);

/* ---- legend.c: per-step markers and legend placement ---- */

/* Series i's per-step markers into *mk (its old list freed): with markers
 * = auto every point whose marker would not touch the last one kept, on
 * screen; all with on; none with off. */
void layout_marker_picks(struct ctx *c, size_t i, struct layout_marks *mk);

/* Legend texts as drawn: a per-step series says how its markers were thinned. */
void layout_legend_texts(struct ctx *c);

/* Whether legend entry e is drawn: not when it names a marked point that
 * a user's xlim or ylim leaves out of view. */
int layout_legend_shown(const struct ctx *c, size_t e);

/* text without its numbers, as compact legend entries show it ("Apogee
 * (5.069, 3.282) m" is "Apogee"), into buf. */
void layout_compact_text(const char *text, char *buf, size_t n);

/* Mark panel i's curves and markers, when it has a legend or annotation to
 * place (or the figure an animation's clock, which looks for a free corner
 * in every panel) and its geometry changed since the last time. */
void layout_build_occupancy(struct ctx *c, int i);

/* How much a box in panel i would hide: marked cells, plus a large cost for
 * every box already placed that it overlaps. */
double layout_box_cost(struct ctx *c, int i, struct dlist_rect b);

/* Where the legend of an outside kind goes, once the grid is final. */
struct dlist_rect layout_legend_outside_box(struct ctx *c, int i);

/* Decide every legend; returns 1 when a decision changes the grid's gutters
 * (an outside legend appeared, went or changed size). Legends that would
 * hide data inside their panels go to the grid's free cell together, as
 * many as fit there in panel order; the rest outside. */
int layout_place_legends(struct ctx *c);

/* ---- annotate.c: annotations beside marked points, and the Results box ---- */

/* Whether a marked point lies inside its panel's axis ranges (a user's
 * xlim or ylim can leave it out). */
int layout_point_shown(const struct layout_panel *f, const struct plot_point *pp);

void layout_place_annotations(struct ctx *c);

/* Where the info box's lines start: a little into its cell's left gutter. */
double layout_info_left(const struct ctx *c);

void layout_info_clear(struct ctx *c);

double layout_info_height(struct ctx *c);

/* The info box's font in its cell: the legend size, smaller if needed. */
void layout_fit_info(struct ctx *c);

/* A boxed text of several lines (the readout) steps this many line heights
 * (ascent + descent) from one line to the next. */
#define LAYOUT_BOX_LEADING 1.2

/* ---- readout.c: where a path is at a time, and an animation's readout ---- */

/* Path s (timed) at time tau: x, y, v_x, v_y in data units (per second),
 * on the cubic Hermite through the samples around tau where s has
 * velocities, else on their chord. */
void layout_path_state(const struct plot_series *s, double tau, double st[4]);

/* The last sample of s (timed, n >= 1) at or before tau, and never its
 * last when it has two or more: the interval [lo, lo + 1] holds tau. */
size_t layout_path_index(const struct plot_series *s, double tau);

/* Append the readout's lines ("\nx = 1.23 m" ... "|v| = 12.3 m/s") of p's
 * main path at time tau to buf; widest 1: the widest text they take over
 * the flight, for the box. Nothing without a path. */
void layout_readout_text(const struct plot *p, double tau, int widest, char *buf, size_t n);

/* ---- arrows.c: `vectors`, arrows on the paths ---- */

/* Each scale's value and pixels per unit (rep->arrow_value, arrow_px), from
 * the largest magnitude of its arrows and the plot's size: plot_wh (w, h
 * px, as a first plan made it), or NULL for an estimate from the grid. */
void layout_arrow_scales(struct ctx *c, const double *plot_wh);

/* A warning for each `vectors` word the scene asked that drew nothing. */
void layout_arrow_warnings(const struct plot *p, struct layout_report *rep);

/* The panel of the first path with arrows, or -1. */
int layout_arrow_panel(const struct plot *p);

/* " (10 m/s)" for the legend entry l of an arrow, into buf, on the first
 * entry of its scale; NULL for the others. */
const char *layout_arrow_scale_text(const struct ctx *c, const struct plot_legend *l,
                                    char *buf, size_t n);

/* Path s at tau (x, y, vx, vy as layout_path_state, then gx, gy, dx, dy
 * between its samples). */
void layout_arrow_state(const struct plot_series *s, double tau, double st[8]);

/* Arrow k of s at state st in panel f, in pixels (d), and its magnitude;
 * 0 when it is shorter than a pixel or has no direction. */
int layout_arrow_px(const struct layout_report *rep, const struct layout_panel *f,
                    const struct plot_series *s, enum plot_arrow k, const double st[8],
                    double d[2], double *magnitude);

/* An arrow from base along d (px), its shaft `width` px, clipped. */
void layout_draw_arrow(struct dlist *dl, struct dlist_point base, const double d[2], struct rgba color,
                  double width, double sp, struct dlist_rect clip);

/* The shaft width of arrow k, px. */
double layout_arrow_width(enum plot_arrow k, double sp);

/* The times a path's arrows are drawn at (malloc'd into *out; the count):
 * a figure's time marks or five, an animation's (for the legend to avoid)
 * 41 over the flight. */
size_t layout_arrow_times(const struct plot *p, const struct plot_series *s, int animated,
                          double **out);

/* A figure's arrows in panel i, recorded in rep->arrows. */
void layout_draw_arrows(struct ctx *c, int i);

/* The arrows of series si riding its ball at (px) in an animation frame. */
void layout_frame_arrows(const struct plot *p, const struct layout_report *rep,
                         const struct layout_opts *o, size_t si, double tau, struct dlist_point ball,
                         struct dlist *dl);

/* Grow the data bounds b (x0, x1, y0, y1) of panel i to hold its arrows'
 * tips, mapped through f (a first plan's panel) at c's scales. */
void layout_arrow_extent(const struct ctx *c, int i, const struct layout_panel *f, double b[4]);

/* The arrows' labels, over everything else, each where it overlaps no
 * text and stays in its plot; a warning counts those left out. */
void layout_draw_arrow_labels(struct ctx *c);

/* Panel i's arrows marked in occ, for the legend and annotations to avoid. */
void layout_occupy_arrows(const struct ctx *c, int i, struct occupancy *occ);

/* ---- plan.c: the plan (what is shown, what is given up), the clock, the entry point ---- */

/* The finite points of a series mapped to pixels (*m of them; caller frees):
 * what is drawn, what markers are spaced along, what legends avoid. */
struct dlist_point *layout_map_series(const struct layout_panel *f, const struct plot_series *s,
                                   size_t *m);

void layout_drop(struct ctx *c, const char *what);

/* The box of text boxed in the top-left corner of panel f at size px. */
struct dlist_rect layout_corner_box(const struct layout_opts *o, double size, const char *text,
                                 const struct layout_panel *f);

/* Give up the least important elements until the plots have room. A
 * first plan that fits but has no room for the Results box is weighed
 * against the best plan without one (whose free cell may hold the
 * legends): the one that leaves out less wins, then the larger plots. */
void layout_plan(struct ctx *c);

/* ---- draw.c: the display list of a planned figure ---- */

/* A polyline in style st (its colour, width and dashes; pt scaled by sp). */
struct dlist_item *layout_stroke(struct dlist *dl, const struct dlist_point *q, size_t n,
                              const struct plot_style *st, double sp);

/* Curve q[0..n) of style st, clipped to clip, as dlist_item.series
 * `series` (-1: not simplified): the stroke, returned, and under it in a
 * panel with a sphere (a globe) a white casing, so that the curve has its
 * contrast against white whatever the shading under it. The casing has the
 * curve's series, so the simplifier keeps the same points of both (an
 * unsimplified casing of a 7500-point path tripled the globe animation's
 * time). */
#define PT_CASING 0.9
struct dlist_item *layout_curve(const struct plot *p, int panel, struct dlist *dl,
                                const struct dlist_point *q, size_t n,
                                const struct plot_style *st, double sp, struct dlist_rect clip,
                                int series);

void layout_draw_grid(struct ctx *c, int i);

void layout_draw_frame(struct ctx *c, int i);

/* Panel i's colour bar: viridis in thin bands from lo (bottom) to hi,
 * outlined, ticks and labels on its right, its label beyond them. */
void layout_draw_colorbar(struct ctx *c, int i);

void layout_draw_fills(struct ctx *c, int i);

void layout_step_markers(struct dlist *dl, const struct dlist_point *q, size_t n,
                         const struct layout_marks *mk, const struct plot_style *st, double sp,
                         struct dlist_rect clip);

/* The spheres of panel i, under everything, clipped to the panel. */
void layout_draw_spheres(struct ctx *c, int i);

/* Backdrop line b in panel f, clipped to it. */
void layout_backdrop(struct dlist *dl, const struct layout_panel *f, const struct plot_backdrop *b,
                     double sp);

/* The backdrop lines of panel i, under the data, clipped to the panel. */
void layout_draw_backdrops(struct ctx *c, int i);

void layout_draw_series(struct ctx *c, int i);

void layout_draw_points(struct ctx *c, int i);

void layout_draw_legend(struct ctx *c, int i);

void layout_draw_annotations(struct ctx *c);

/* The info box: result lines in the free cell of the panel grid. */
void layout_draw_info(struct ctx *c);

void layout_draw_header(struct ctx *c);

/* ---- frame.c: an animation's moving parts, frame by frame ---- */

/* text boxed in the top-left corner of panel f, at size px. */
void layout_corner_text(const struct layout_opts *o, double size, const char *text,
                        const struct layout_panel *f, struct dlist *dl);

#endif
