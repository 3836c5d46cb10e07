/* What the vector backends share: the buffer, the geometry of markers,
 * the clipping of far-off lines, and the sphere as an image. Private to
 * src/vector. */
#ifndef AP_VECTOR_BACKEND_H
#define AP_VECTOR_BACKEND_H

#include <stdint.h>

#include "vector/vector.h"

/* A cairo_write_func_t appending to the struct strbuf at closure. */
int vector_buf_write(void *closure, const unsigned char *data, unsigned int length);

/* Whether a point has finite coordinates. */
static inline int vector_finite(struct dlist_point p)
{
    return p.x - p.x == 0 && p.y - p.y == 0;
}

/* The date of epoch (s since 1970 UTC) by strftime format fmt into out,
 * or "" when epoch < 0 (no date). */
void vector_date(long long epoch, const char *fmt, char *out, size_t n);

/* A marker's outline as a polygon around its centre, px, y down, the
 * shapes of shaders/marker.frag: returns the vertex count (at most
 * VECTOR_MARKER_MAX), or 0 for a circle, which is drawn as one. */
#define VECTOR_MARKER_MAX 10
int vector_marker_shape(enum dlist_marker shape, double radius, struct dlist_point out[]);

/* Where vector_guarded_path sends a path: move starts a piece, line
 * continues it. */
struct vector_path_sink {
    void (*move)(void *ctx, double x, double y);
    void (*line)(void *ctx, double x, double y);
    void *ctx;
};

/* The polyline pts[0..n) cut to a guard box around the w x h image (a
 * narrow xlim maps data to 1e12 px, where cairo's fixed point overflows
 * and no viewer draws right) and broken at non-finite points, into sink.
 * A piece that starts at the box's edge restarts a dash pattern there. */
void vector_guarded_path(const struct dlist_point *pts, size_t n, int w, int h,
                         const struct vector_path_sink *sink);

/* The centres of a markers item worth drawing (malloc'd, *n of them):
 * those in the guard box, less each opaque marker within 0.1 px of the
 * one before it, which adds nothing a viewer could see (task 1 at
 * dt = 1e-5 with markers = on puts 300 000 on one curve). */
struct dlist_point *vector_marker_points(const struct dlist_item *it, int w, int h, size_t *n);

/* Whether an item shows at all: some opacity (a marker's outline counts),
 * and a stroke of positive width (PDF would draw width 0 as a hairline,
 * where the renderer draws nothing). */
int vector_visible(const struct dlist_item *it);

/* r with its corners in order (x0 <= x1, y0 <= y1), as the renderer fills
 * a rectangle whichever way it was given. */
struct dlist_rect vector_rect(struct dlist_rect r);

/* Whether an item's dash pattern is one to draw: a gap, and finite
 * non-negative lengths (0 on: dots, as round caps make them). */
int vector_dashed(const struct dlist_item *it);

/* The polygon pts[0..n) cut to the same guard box (Sutherland-Hodgman):
 * a malloc'd array of *out_n vertices, or NULL when none are left. */
struct dlist_point *vector_guarded_polygon(const struct dlist_point *pts, size_t n, int w, int h,
                                        size_t *out_n);

/* An image placed on the display list's pixels: premultiplied ARGB in
 * native 32-bit words (cairo's CAIRO_FORMAT_ARGB32), row after row. */
struct vector_image {
    int x, y, w, h; /* its box in image pixels */
    uint32_t *argb; /* malloc'd, w * h words, rows of w */
};

/* A sphere item drawn as the renderer's shader draws it, over the pixels
 * of its limb's box inside the w x h image and its clip. Returns 0, or -1
 * when nothing of it is visible (img empty). */
int vector_sphere_image(const struct dlist_item *it, int w, int h, struct vector_image *img);

/* Paint img's partly covered pixels over an opaque colour, leaving the
 * clear ones clear: alpha only 0 or 1, which PostScript can draw (as a
 * mask) without blending. */
void vector_image_flatten(struct vector_image *img, struct rgba bg);

/* The two backends of vector_write. */
int vector_cairo(const struct dlist *dl, enum vector_format fmt, const struct vector_doc *doc,
                 struct strbuf *out, struct ap_err *err);
int vector_svg(const struct dlist *dl, const struct vector_doc *doc, struct strbuf *out,
               struct ap_err *err);

#endif
