/* Overlays: the figures of one task for several values of a swept key,
 * made into one.
 *
 * The first figure gives the panels, backdrops and spheres. A curve that
 * is the same in every figure (the drag-free path of a sweep of the mass)
 * is drawn once, as it is, with its legend entry; every other curve is
 * drawn for each value in that value's colour, named "NAME[ID]". Points
 * likewise: shared ones once with their annotation, the others in the
 * value's colour without one (for more than COLORMAP_CYCLE values only the
 * first, middle and last value's). Up to COLORMAP_CYCLE values get a legend
 * entry each in the colour-blind-safe cycle; more get viridis and a colour
 * bar. When the values' curves are of several kinds (task 10's two drag
 * paths) each kind gets a grey legend entry in its style, its text
 * without numbers unless every value's reads the same. A panel drawn
 * through the figure's own camera (plot_panel.own_view: task 11's globe)
 * shows the first value only. Result lines shared by every value are
 * kept; the others are summary.json's. */
#ifndef AP_OVERLAY_H
#define AP_OVERLAY_H

#include <stddef.h>

#include "figure/plot.h"

struct overlay_spec {
    size_t n;                 /* values */
    const struct plot *plots; /* their figures */
    char *const *labels;      /* legend text of each: "θ = 30°" */
    char *const *ids;         /* each one's part of series names: "theta=30" */
    const double *pos;        /* each value's place 0..1 on the colour bar (of the first
                               * swept key), or NULL: not ordered numbers */
    const int *dash;          /* with a second swept key: each value's index of it, drawn
                               * as a line style (overlay_dash); NULL for none */
    const char *bar_label;    /* the colour bar's label: "θ (°)" */
    double bar_lo, bar_hi;    /* the values at its ends */
    const char *title;
};

/* The one figure (see above) into out, which plot_free releases. */
void overlay_plot(struct plot *out, const struct overlay_spec *o);

/* The colour of value v's curves: the sequential map at its place when the
 * values are ordered numbers, else the categorical cycle. */
struct rgba overlay_color(const struct overlay_spec *o, size_t v);

/* The line styles of a second swept key: at most this many values. */
#define OVERLAY_DASHES 5

/* Line style k of a second swept key (solid, dashed, dotted, ...), its
 * dash and gap lengths in points (0, 0: solid). */
void overlay_dash(int k, double *on_pt, double *off_pt);

#endif
