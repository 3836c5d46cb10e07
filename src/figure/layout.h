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

struct text_font;

/* Image size, resolution and font for a layout. */
struct fig_opts {
    int width, height; /* px */
    double dpi;
    struct text_font *font;
    int animated;      /* 1: the still layer of an animation (timed curves faint) */
};

/* Where a panel ended up: its data ranges and its data rectangle in pixels
 * (x0 maps to left, x1 to right, y0 to bottom, y1 to top). */
struct fig_panel {
    double x0, x1, y0, y1;
    int left, top, right, bottom;
    int has_legend;
    int legend_px[4]; /* the legend box, [left, top, right, bottom] */
};

/* A plotted curve's statistics; simplification fills kept and max_dev_px. */
struct fig_series {
    char *name;
    int panel;
    size_t points, kept;
    double max_dev_px;
};

/* What layout decided, for summary.json. */
struct fig_report {
    AP_VEC(struct fig_panel) panels;
    AP_VEC(char *) legend;
    AP_VEC(struct fig_series) series;
};

/* Lay out p at o into dl (initialised here) and fill rep. Returns 0 or -1. */
int fig_layout(const struct plot *p, const struct fig_opts *o, struct dlist *dl,
               struct fig_report *rep, struct ap_err *err);

/* The moving parts of an animation frame at time t (s), to draw over the
 * still layer fig_layout made with o->animated: each timed curve's trail up
 * to t, and a ball at its head. dl is initialised here. */
void fig_frame(const struct plot *p, const struct fig_report *rep, const struct fig_opts *o,
               double t, struct dlist *dl);

/* The end of the plot's time span: the latest time of any timed curve (s),
 * or 0 when nothing moves. */
double fig_time_end(const struct plot *p);

/* Data to pixel coordinates within a laid-out panel. */
struct dl_point fig_map(const struct fig_panel *pn, double x, double y);

/* Release a report. */
void fig_report_free(struct fig_report *rep);

#endif
