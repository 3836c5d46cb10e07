/* Display-list construction. */
#include "figure/dlist.h"

#include <stdlib.h>
#include <string.h>

#include "core/err.h"

void dl_init(struct dlist *dl, int width, int height, struct rgba background)
{
    memset(dl, 0, sizeof *dl);
    dl->width = width;
    dl->height = height;
    dl->background = background;
}

void dl_free(struct dlist *dl)
{
    for (size_t i = 0; i < dl->items.n; i++) {
        struct dl_item *it = &dl->items.v[i];
        free(it->pts);
        if (it->kind == DL_TEXT)
            free(it->u.text.utf8);
    }
    ap_vec_free(&dl->items);
}

void dl_append(struct dlist *dl, const struct dlist *src)
{
    for (size_t i = 0; i < src->items.n; i++) {
        struct dl_item it = src->items.v[i];
        if (it.n) {
            struct dl_point *q = ap_malloc(it.n * sizeof *q);
            memcpy(q, it.pts, it.n * sizeof *q);
            it.pts = q;
        } else {
            it.pts = NULL;
        }
        if (it.kind == DL_TEXT)
            it.u.text.utf8 = ap_strdup(it.u.text.utf8);
        ap_vec_push(&dl->items, it);
    }
}

static struct dl_item *push(struct dlist *dl, enum dl_kind kind, struct rgba color,
                            const struct dl_point *pts, size_t n)
{
    struct dl_item it;
    memset(&it, 0, sizeof it);
    it.kind = kind;
    it.color = color;
    it.series = -1;
    if (n) {
        it.pts = ap_malloc(n * sizeof *pts);
        memcpy(it.pts, pts, n * sizeof *pts);
        it.n = n;
    }
    ap_vec_push(&dl->items, it);
    return &dl->items.v[dl->items.n - 1];
}

struct dl_item *dl_polyline(struct dlist *dl, const struct dl_point *pts, size_t n,
                            struct rgba color, double width_px)
{
    struct dl_item *it = push(dl, DL_POLYLINE, color, pts, n);
    it->u.line.width = width_px;
    return it;
}

struct dl_item *dl_markers(struct dlist *dl, const struct dl_point *pts, size_t n,
                           enum dl_marker shape, double radius_px, struct rgba fill,
                           struct rgba edge, double edge_px)
{
    struct dl_item *it = push(dl, DL_MARKERS, fill, pts, n);
    it->u.marker.shape = shape;
    it->u.marker.radius = radius_px;
    it->u.marker.edge = edge;
    it->u.marker.edge_width = edge_px;
    return it;
}

struct dl_item *dl_fill(struct dlist *dl, const struct dl_point *pts, size_t n,
                        struct rgba color)
{
    return push(dl, DL_FILL, color, pts, n);
}

struct dl_item *dl_rect(struct dlist *dl, struct dl_rect r, struct rgba color)
{
    struct dl_item *it = push(dl, DL_RECT, color, NULL, 0);
    it->u.rect = r;
    return it;
}

struct dl_item *dl_sphere(struct dlist *dl, struct dl_point c, double px_per_unit,
                          double distance, double scale, struct rgba color)
{
    struct dl_item *it = push(dl, DL_SPHERE, color, &c, 1);
    it->u.sphere.px_per_unit = px_per_unit;
    it->u.sphere.distance = distance;
    it->u.sphere.scale = scale;
    return it;
}

struct dl_item *dl_text(struct dlist *dl, struct text_font *font, double size_px,
                        const char *utf8, int x, int y, int vertical, struct rgba color)
{
    struct dl_item *it = push(dl, DL_TEXT, color, NULL, 0);
    it->u.text.utf8 = ap_strdup(utf8);
    it->u.text.font = font;
    it->u.text.size = size_px;
    it->u.text.x = x;
    it->u.text.y = y;
    it->u.text.vertical = vertical;
    return it;
}

void dl_clip(struct dl_item *it, struct dl_rect r)
{
    it->clipped = 1;
    it->clip = r;
}

int dl_same_rgba(struct rgba a, struct rgba b)
{
    return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

int dl_same_stroke(const struct dl_item *a, const struct dl_item *b)
{
    return b->kind == DL_POLYLINE && a->kind == DL_POLYLINE && a->n > 2 && b->n > 2 &&
           dl_same_rgba(a->color, b->color) &&
           a->u.line.width == b->u.line.width && a->u.line.dash_on == b->u.line.dash_on &&
           a->u.line.dash_off == b->u.line.dash_off && a->clipped == b->clipped &&
           (!a->clipped || (a->clip.x0 == b->clip.x0 && a->clip.y0 == b->clip.y0 &&
                            a->clip.x1 == b->clip.x1 && a->clip.y1 == b->clip.y1));
}
