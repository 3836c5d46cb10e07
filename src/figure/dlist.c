/* Display-list construction. */
#include "figure/dlist.h"

#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

void dlist_init(struct dlist *dl, int width, int height, struct rgba background)
{
    memset(dl, 0, sizeof *dl);
    dl->width = width;
    dl->height = height;
    dl->background = background;
}

void dlist_free(struct dlist *dl)
{
    for (size_t i = 0; i < dl->items.n; i++) {
        struct dlist_item *it = &dl->items.v[i];
        free(it->pts);
        if (it->kind == DLIST_TEXT)
            free(it->u.text.utf8);
    }
    vec_free(&dl->items);
}

void dlist_append(struct dlist *dl, const struct dlist *src)
{
    for (size_t i = 0; i < src->items.n; i++) {
        struct dlist_item it = src->items.v[i];
        if (it.n) {
            struct dlist_point *q = mem_malloc(it.n * sizeof *q);
            memcpy(q, it.pts, it.n * sizeof *q);
            it.pts = q;
        } else {
            it.pts = NULL;
        }
        if (it.kind == DLIST_TEXT)
            it.u.text.utf8 = mem_strdup(it.u.text.utf8);
        vec_push(&dl->items, it);
    }
}

static struct dlist_item *push(struct dlist *dl, enum dlist_kind kind, struct rgba color,
                            const struct dlist_point *pts, size_t n)
{
    struct dlist_item it;
    memset(&it, 0, sizeof it);
    it.kind = kind;
    it.color = color;
    it.series = -1;
    if (n) {
        it.pts = mem_malloc(n * sizeof *pts);
        memcpy(it.pts, pts, n * sizeof *pts);
        it.n = n;
    }
    vec_push(&dl->items, it);
    return &dl->items.v[dl->items.n - 1];
}

struct dlist_item *dlist_polyline(struct dlist *dl, const struct dlist_point *pts, size_t n,
                            struct rgba color, double width_px)
{
    struct dlist_item *it = push(dl, DLIST_POLYLINE, color, pts, n);
    it->u.line.width = width_px;
    return it;
}

struct dlist_item *dlist_markers(struct dlist *dl, const struct dlist_point *pts, size_t n,
                           enum dlist_marker shape, double radius_px, struct rgba fill,
                           struct rgba edge, double edge_px)
{
    struct dlist_item *it = push(dl, DLIST_MARKERS, fill, pts, n);
    it->u.marker.shape = shape;
    it->u.marker.radius = radius_px;
    it->u.marker.edge = edge;
    it->u.marker.edge_width = edge_px;
    return it;
}

struct dlist_item *dlist_fill(struct dlist *dl, const struct dlist_point *pts, size_t n,
                        struct rgba color)
{
    return push(dl, DLIST_FILL, color, pts, n);
}

struct dlist_item *dlist_rect(struct dlist *dl, struct dlist_rect r, struct rgba color)
{
    struct dlist_item *it = push(dl, DLIST_RECT, color, NULL, 0);
    it->u.rect = r;
    return it;
}

struct dlist_item *dlist_sphere(struct dlist *dl, struct dlist_point c, double px_per_unit,
                          double distance, double scale, struct rgba color)
{
    struct dlist_item *it = push(dl, DLIST_SPHERE, color, &c, 1);
    it->u.sphere.px_per_unit = px_per_unit;
    it->u.sphere.distance = distance;
    it->u.sphere.scale = scale;
    return it;
}

struct dlist_item *dlist_text(struct dlist *dl, struct font *font, double size_px,
                        const char *utf8, int x, int y, int vertical, struct rgba color)
{
    struct dlist_item *it = push(dl, DLIST_TEXT, color, NULL, 0);
    it->u.text.utf8 = mem_strdup(utf8);
    it->u.text.font = font;
    it->u.text.size = size_px;
    it->u.text.x = x;
    it->u.text.y = y;
    it->u.text.vertical = vertical;
    return it;
}

void dlist_clip(struct dlist_item *it, struct dlist_rect r)
{
    it->clipped = 1;
    it->clip = r;
}

int dlist_same_rgba(struct rgba a, struct rgba b)
{
    return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

int dlist_same_stroke(const struct dlist_item *a, const struct dlist_item *b)
{
    return b->kind == DLIST_POLYLINE && a->kind == DLIST_POLYLINE && a->n > 2 && b->n > 2 &&
           dlist_same_rgba(a->color, b->color) &&
           a->u.line.width == b->u.line.width && a->u.line.dash_on == b->u.line.dash_on &&
           a->u.line.dash_off == b->u.line.dash_off && a->clipped == b->clipped &&
           (!a->clipped || (a->clip.x0 == b->clip.x0 && a->clip.y0 == b->clip.y0 &&
                            a->clip.x1 == b->clip.x1 && a->clip.y1 == b->clip.y1));
}
