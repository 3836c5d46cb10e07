/* The display list: everything a figure draws, in image pixels.
 *
 * Three backends draw it: the OpenGL renderer (src/render/render_draw.c
 * and shaders/) and the vector ones (src/vector/cairo.c, src/vector/svg.c);
 * a new kind of item needs all three, and tests/test_vector.c shows
 * whether they agree. The renderer also needs its pixels' box
 * (render_primitive_box) and when two of it draw alike
 * (src/render/render_damage.c), which tests/test_frame_damage.c checks.
 *
 * The figure stage decides where everything goes and records it here; a
 * renderer draws the list and knows nothing of axes or data. Coordinates
 * are pixels, origin at the top-left corner, y down; a pixel's centre is at
 * (i + 0.5, j + 0.5). Colours are straight (not premultiplied) RGBA.
 */
#ifndef AP_DLIST_H
#define AP_DLIST_H

#include <stddef.h>
#include <stdint.h>

#include "core/vec.h"

struct font;

/* Straight RGBA, 0..1 each. */
struct rgba {
    float r, g, b, a;
};

struct dlist_point {
    double x, y;
};

/* An axis-aligned rectangle in pixels: [x0, x1) x [y0, y1). */
struct dlist_rect {
    double x0, y0, x1, y1;
};

enum dlist_kind {
    DLIST_POLYLINE, /* a stroked open polyline: round joins and caps, optional dashes */
    DLIST_MARKERS,  /* one marker shape at many points */
    DLIST_FILL,     /* a filled polygon (any shape; even-odd rule), antialiased edge */
    DLIST_RECT,     /* a filled axis-aligned rectangle */
    DLIST_TEXT,     /* a run of text */
    DLIST_SPHERE,   /* a lit sphere through a pinhole camera, its centre at pts[0] */
};

enum dlist_marker {
    DLIST_MARKER_CIRCLE,
    DLIST_MARKER_SQUARE,
    DLIST_MARKER_DIAMOND,
    DLIST_MARKER_TRIANGLE,
    DLIST_MARKER_STAR,
    DLIST_MARKER_COUNT
};

/* One drawing command. Points are owned by the item. */
struct dlist_item {
    enum dlist_kind kind;
    struct rgba color;      /* stroke, marker fill, fill or text colour */
    int clipped;            /* draw only inside clip */
    struct dlist_rect clip;
    struct dlist_point *pts;   /* polyline vertices, marker centres or polygon */
    size_t n;
    int series;             /* index into the figure's series report, or -1 */
    union {
        struct {
            double width;           /* stroke width, px */
            double dash_on, dash_off; /* dash pattern, px; 0, 0 for solid */
        } line;
        struct {
            enum dlist_marker shape;
            double radius;          /* px: circumradius of the shape */
            struct rgba edge;       /* outline colour */
            double edge_width;      /* px; 0 for none */
        } marker;
        struct dlist_rect rect;
        struct {
            double px_per_unit; /* px a view unit (the view spans -1..1) */
            double distance;    /* the camera's distance from the centre, in radii */
            double scale;       /* tan of half the field of view */
        } sphere;
        struct {
            char *utf8;
            struct font *font;
            double size;            /* px */
            int x, y;               /* start of the baseline, whole px */
            int vertical;           /* 1: rotated 90 degrees, reading upwards */
        } text;
    } u;
};

/* A list of items in drawing order over a background colour. */
struct dlist {
    int width, height; /* px */
    struct rgba background;
    AP_VEC(struct dlist_item) items;
};

/* An empty list for a width x height image. */
void dlist_init(struct dlist *dl, int width, int height, struct rgba background);

/* Release the list and every item's points and text. */
void dlist_free(struct dlist *dl);

/* Append copies of src's items to dl. */
void dlist_append(struct dlist *dl, const struct dlist *src);

/* Append a polyline of n points (copied); returns the item for clipping. */
struct dlist_item *dlist_polyline(struct dlist *dl, const struct dlist_point *pts, size_t n,
                            struct rgba color, double width_px);

/* Append n markers (centres copied). */
struct dlist_item *dlist_markers(struct dlist *dl, const struct dlist_point *pts, size_t n,
                           enum dlist_marker shape, double radius_px, struct rgba fill,
                           struct rgba edge, double edge_px);

/* Append a filled polygon of n vertices (copied). */
struct dlist_item *dlist_fill(struct dlist *dl, const struct dlist_point *pts, size_t n,
                        struct rgba color);

/* Append a filled rectangle. */
struct dlist_item *dlist_rect(struct dlist *dl, struct dlist_rect r, struct rgba color);

/* Append a sphere centred at c seen from `distance` radii with field of
 * view scale; its limb has radius px_per_unit / (sqrt(distance^2 - 1)
 * scale) px. */
struct dlist_item *dlist_sphere(struct dlist *dl, struct dlist_point c, double px_per_unit,
                          double distance, double scale, struct rgba color);

/* Append a text run starting at baseline (x, y). */
struct dlist_item *dlist_text(struct dlist *dl, struct font *font, double size_px,
                        const char *utf8, int x, int y, int vertical, struct rgba color);

/* Whether two colours are the same, channel for channel. */
int dlist_same_rgba(struct rgba a, struct rgba b);

/* Whether polylines a and b, both of more than two points, are drawn
 * alike: colour, width, dashes and clip. Every backend draws a run of
 * them as one stroke, which paints each pixel once where they overlap,
 * however translucent; lone segments (grid lines, ticks) are each their
 * own stroke, so a grid's crossings are darker, in every format alike. */
int dlist_same_stroke(const struct dlist_item *a, const struct dlist_item *b);

/* Clip an item to r. */
void dlist_clip(struct dlist_item *it, struct dlist_rect r);

#endif
