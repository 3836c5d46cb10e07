/* The display list: everything a figure draws, in image pixels.
 *
 * Three backends draw it: the OpenGL renderer (src/render/render.c and
 * shaders/) and the vector ones (src/vector/cairo.c, src/vector/svg.c);
 * a new kind of item needs all three, and tests/test_vector.c shows
 * whether they agree.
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

struct text_font;

/* Straight RGBA, 0..1 each. */
struct rgba {
    float r, g, b, a;
};

struct dl_point {
    double x, y;
};

/* An axis-aligned rectangle in pixels: [x0, x1) x [y0, y1). */
struct dl_rect {
    double x0, y0, x1, y1;
};

enum dl_kind {
    DL_POLYLINE, /* a stroked open polyline: round joins and caps, optional dashes */
    DL_MARKERS,  /* one marker shape at many points */
    DL_FILL,     /* a filled polygon (any shape; even-odd rule), antialiased edge */
    DL_RECT,     /* a filled axis-aligned rectangle */
    DL_TEXT,     /* a run of text */
    DL_SPHERE,   /* a lit sphere through a pinhole camera, its centre at pts[0] */
};

enum dl_marker {
    DL_MARKER_CIRCLE,
    DL_MARKER_SQUARE,
    DL_MARKER_DIAMOND,
    DL_MARKER_TRIANGLE,
    DL_MARKER_STAR,
    DL_MARKER_COUNT
};

/* One drawing command. Points are owned by the item. */
struct dl_item {
    enum dl_kind kind;
    struct rgba color;      /* stroke, marker fill, fill or text colour */
    int clipped;            /* draw only inside clip */
    struct dl_rect clip;
    struct dl_point *pts;   /* polyline vertices, marker centres or polygon */
    size_t n;
    int series;             /* index into the figure's series report, or -1 */
    union {
        struct {
            double width;           /* stroke width, px */
            double dash_on, dash_off; /* dash pattern, px; 0, 0 for solid */
        } line;
        struct {
            enum dl_marker shape;
            double radius;          /* px: circumradius of the shape */
            struct rgba edge;       /* outline colour */
            double edge_width;      /* px; 0 for none */
        } marker;
        struct dl_rect rect;
        struct {
            double px_per_unit; /* px a view unit (the view spans -1..1) */
            double distance;    /* the camera's distance from the centre, in radii */
            double scale;       /* tan of half the field of view */
        } sphere;
        struct {
            char *utf8;
            struct text_font *font;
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
    AP_VEC(struct dl_item) items;
};

/* An empty list for a width x height image. */
void dl_init(struct dlist *dl, int width, int height, struct rgba background);

/* Release the list and every item's points and text. */
void dl_free(struct dlist *dl);

/* Append copies of src's items to dl. */
void dl_append(struct dlist *dl, const struct dlist *src);

/* Append a polyline of n points (copied); returns the item for clipping. */
struct dl_item *dl_polyline(struct dlist *dl, const struct dl_point *pts, size_t n,
                            struct rgba color, double width_px);

/* Append n markers (centres copied). */
struct dl_item *dl_markers(struct dlist *dl, const struct dl_point *pts, size_t n,
                           enum dl_marker shape, double radius_px, struct rgba fill,
                           struct rgba edge, double edge_px);

/* Append a filled polygon of n vertices (copied). */
struct dl_item *dl_fill(struct dlist *dl, const struct dl_point *pts, size_t n,
                        struct rgba color);

/* Append a filled rectangle. */
struct dl_item *dl_rect(struct dlist *dl, struct dl_rect r, struct rgba color);

/* Append a sphere centred at c seen from `distance` radii with field of
 * view scale; its limb has radius px_per_unit / (sqrt(distance^2 - 1)
 * scale) px. */
struct dl_item *dl_sphere(struct dlist *dl, struct dl_point c, double px_per_unit,
                          double distance, double scale, struct rgba color);

/* Append a text run starting at baseline (x, y). */
struct dl_item *dl_text(struct dlist *dl, struct text_font *font, double size_px,
                        const char *utf8, int x, int y, int vertical, struct rgba color);

/* Whether two colours are the same, channel for channel. */
int dl_same_rgba(struct rgba a, struct rgba b);

/* Whether polylines a and b, both of more than two points, are drawn
 * alike: colour, width, dashes and clip. Every backend draws a run of
 * them as one stroke, which paints each pixel once where they overlap,
 * however translucent; lone segments (grid lines, ticks) are each their
 * own stroke, so a grid's crossings are darker, in every format alike. */
int dl_same_stroke(const struct dl_item *a, const struct dl_item *b);

/* Clip an item to r. */
void dl_clip(struct dl_item *it, struct dl_rect r);

#endif
