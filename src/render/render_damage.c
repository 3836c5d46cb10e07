/* Where an animation's frame can differ from the one before.
 *
 * Both frames are the base layer with a list drawn over it, and a pixel's
 * colour is made only by the primitives that cover it (segments, markers,
 * glyphs, ...), in their order. Walk the two lists side by side: an item
 * drawn alike in both (same kind, colour, clip and style) shares its
 * leading primitives, a polyline's segments up to its first moved vertex,
 * a marker item's markers up to its first moved centre; everything else
 * (the rest of those, items that changed, items only one list has) is a
 * primitive of one frame alone. A pixel none of those can touch is covered
 * by the same primitives in the same order in both frames, so it has the
 * same colour, to the bit: the boxes of those primitives are all that
 * needs drawing again. A trail that grows by a segment a frame changes a
 * few hundred pixels, not the plot.
 *
 * The boxes are the drawing code's own quads (render_primitive_box,
 * render_text_box) with a pixel to spare, cut to each item's clip.
 */
#include "render/render_internal.h"

#include <string.h>

/* Boxes nearer than this are merged: a box costs a pass over the list. */
#define MERGE_GAP 24

static int bits_same(const void *a, const void *b, size_t n)
{
    return memcmp(a, b, n) == 0;
}

static long area(struct irect b)
{
    return (long)(b.x1 - b.x0) * (long)(b.y1 - b.y0);
}

static struct irect join(struct irect a, struct irect b)
{
    return (struct irect){a.x0 < b.x0 ? a.x0 : b.x0, a.y0 < b.y0 ? a.y0 : b.y0,
                          a.x1 > b.x1 ? a.x1 : b.x1, a.y1 > b.y1 ? a.y1 : b.y1};
}

static int empty(struct irect b)
{
    return b.x1 <= b.x0 || b.y1 <= b.y0;
}

static int near(struct irect a, struct irect b)
{
    return a.x0 - MERGE_GAP < b.x1 && b.x0 - MERGE_GAP < a.x1 && a.y0 - MERGE_GAP < b.y1 &&
           b.y0 - MERGE_GAP < a.y1;
}

static struct irect box_at(const struct render_damage *d, int k)
{
    return (struct irect){d->box[k].x0, d->box[k].y0, d->box[k].x1, d->box[k].y1};
}

static void box_set(struct render_damage *d, int k, struct irect b)
{
    d->box[k] = (struct render_box){b.x0, b.y0, b.x1, b.y1};
}

/* Add b to d: joined with the boxes near it, or, when d is full, with the
 * one it grows least. */
static void add(struct render_damage *d, struct irect b)
{
    if (empty(b))
        return;
    for (;;) {
        int k;
        for (k = 0; k < d->n && !near(box_at(d, k), b); k++)
            ;
        if (k == d->n)
            break;
        b = join(b, box_at(d, k)); /* take it out, and look again */
        d->box[k] = d->box[--d->n];
    }
    if (d->n == RENDER_DAMAGE_RECTS) {
        int best = 0;
        long grow = -1;
        for (int k = 0; k < d->n; k++) {
            struct irect c = box_at(d, k);
            long g = area(join(c, b)) - area(c);
            if (grow < 0 || g < grow) {
                grow = g;
                best = k;
            }
        }
        b = join(b, box_at(d, best));
        d->box[best] = d->box[--d->n];
        add(d, b);
        return;
    }
    box_set(d, d->n++, b);
}

/* Whether a and b are drawn alike, apart from the points of a polyline or
 * of markers (compared primitive by primitive). */
static int same_style(const struct dlist_item *a, const struct dlist_item *b)
{
    if (a->kind != b->kind || !bits_same(&a->color, &b->color, sizeof a->color) ||
        a->clipped != b->clipped || (a->clipped && !bits_same(&a->clip, &b->clip, sizeof a->clip)))
        return 0;
    switch (a->kind) {
    case DLIST_POLYLINE:
        /* A lone segment goes straight into the image, longer lines
         * through the coverage buffer. */
        return bits_same(&a->u.line, &b->u.line, sizeof a->u.line) &&
               (a->n > 2) == (b->n > 2) && (a->n >= 2) == (b->n >= 2);
    case DLIST_MARKERS:
        return a->u.marker.shape == b->u.marker.shape &&
               bits_same(&a->u.marker.radius, &b->u.marker.radius, sizeof(double)) &&
               bits_same(&a->u.marker.edge, &b->u.marker.edge, sizeof a->u.marker.edge) &&
               bits_same(&a->u.marker.edge_width, &b->u.marker.edge_width, sizeof(double));
    case DLIST_FILL:
        return a->n == b->n && bits_same(a->pts, b->pts, a->n * sizeof *a->pts);
    case DLIST_RECT:
        return bits_same(&a->u.rect, &b->u.rect, sizeof a->u.rect);
    case DLIST_SPHERE:
        return a->n == b->n && bits_same(a->pts, b->pts, a->n * sizeof *a->pts) &&
               bits_same(&a->u.sphere, &b->u.sphere, sizeof a->u.sphere);
    case DLIST_TEXT:
        return a->u.text.font == b->u.text.font &&
               bits_same(&a->u.text.size, &b->u.text.size, sizeof(double)) &&
               a->u.text.x == b->u.text.x && a->u.text.y == b->u.text.y &&
               a->u.text.vertical == b->u.text.vertical &&
               strcmp(a->u.text.utf8, b->u.text.utf8) == 0;
    }
    return 0;
}

/* The box of it's primitives from the first'th on, cut to its clip. */
static struct irect tail_box(struct renderer *r, const struct dlist_item *it, size_t first)
{
    struct irect b = {r->width, r->height, 0, 0};
    if (it->kind == DLIST_TEXT) {
        if (first == 0)
            b = render_text_box(r, it);
    } else if (it->kind == DLIST_POLYLINE || it->kind == DLIST_MARKERS) {
        for (size_t i = first; i < it->n; i++) {
            struct irect p = render_primitive_box(r, it, i);
            if (!empty(p))
                b = join(b, p);
        }
    } else if (first == 0) {
        b = render_primitive_box(r, it, 0);
    }
    return empty(b) ? (struct irect){0, 0, 0, 0} : render_clip_to(b, it);
}

/* The primitives a and b (drawn alike) share: the leading ones. */
static size_t shared(const struct dlist_item *a, const struct dlist_item *b)
{
    if (a->kind != DLIST_POLYLINE && a->kind != DLIST_MARKERS)
        return SIZE_MAX; /* compared whole by same_style */
    size_t n = a->n < b->n ? a->n : b->n, m = 0;
    while (m < n && bits_same(&a->pts[m], &b->pts[m], sizeof a->pts[m]))
        m++;
    if (a->kind == DLIST_MARKERS)
        return m;
    return m > 0 ? m - 1 : 0; /* segment i joins points i and i + 1 */
}

void render_damage_diff(struct renderer *r, const struct dlist *prev, const struct dlist *cur,
                        struct render_damage *d)
{
    d->n = 0;
    size_t n = prev->items.n > cur->items.n ? prev->items.n : cur->items.n;
    for (size_t i = 0; i < n; i++) {
        const struct dlist_item *a = i < prev->items.n ? &prev->items.v[i] : NULL;
        const struct dlist_item *b = i < cur->items.n ? &cur->items.v[i] : NULL;
        size_t keep = 0;
        if (a && b && same_style(a, b)) {
            keep = shared(a, b);
            if (keep == SIZE_MAX)
                continue;
        }
        if (a)
            add(d, tail_box(r, a, keep));
        if (b)
            add(d, tail_box(r, b, keep));
    }
}
