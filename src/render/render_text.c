/* Text: glyphs rasterised by FreeType (src/text/font.c) into one atlas
 * texture, cached there by font, size and glyph, and drawn as textured
 * quads through the text program, batched like other simple items.
 */
#include "render/render_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"
#include "text/font.h"

static void atlas_reset(struct renderer *r)
{
    render_flush(r); /* queued glyphs point at texels about to be reused */
    memset(r->slots, 0, ATLAS_SLOTS * sizeof *r->slots);
    r->shelf_x = r->shelf_y = r->shelf_h = 0;
    r->atlas_generation++;
}

static size_t slot_hash(const struct font *f, long size_key, unsigned face, unsigned index)
{
    uint64_t h = (uint64_t)(uintptr_t)f * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)size_key * 0xC2B2AE3D27D4EB4Full;
    h ^= ((uint64_t)face << 32 | index) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    return (size_t)h & (ATLAS_SLOTS - 1);
}

/* The atlas entry of a glyph, rasterising and uploading it on first use. */
static const struct glyph_slot *glyph(struct renderer *r, struct font *f, double size,
                                      struct font_glyph tg)
{
    long key = font_size_key(size);
    unsigned face = tg.face, index = tg.index;
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t h = slot_hash(f, key, face, index), probes = 0;
        while (r->slots[h].used && probes < ATLAS_SLOTS / 2) {
            struct glyph_slot *s = &r->slots[h];
            if (s->font == f && s->size_key == key && s->face == face && s->index == index)
                return s;
            h = (h + 1) & (ATLAS_SLOTS - 1);
            probes++;
        }
        struct font_bitmap bm;
        if (font_glyph_bitmap(f, size, face, index, &bm))
            return NULL;
        if (r->shelf_x + bm.width + 1 > ATLAS_SIZE) {
            r->shelf_x = 0;
            r->shelf_y += r->shelf_h + 1;
            r->shelf_h = 0;
        }
        if (probes >= ATLAS_SLOTS / 2 || r->shelf_y + bm.rows + 1 > ATLAS_SIZE ||
            bm.width + 1 > ATLAS_SIZE) {
            atlas_reset(r); /* full: start over (earlier draws keep their texels) */
            continue;
        }
        struct glyph_slot *s = &r->slots[h];
        *s = (struct glyph_slot){f, key, face, index, 1, r->shelf_x, r->shelf_y, bm.width,
                                 bm.rows, bm.left, bm.top};
        if (bm.width > 0 && bm.rows > 0) {
            glBindTexture(GL_TEXTURE_2D, r->atlas);
            glPixelStorei(GL_UNPACK_ROW_LENGTH, bm.pitch);
            glTexSubImage2D(GL_TEXTURE_2D, 0, s->ax, s->ay, bm.width, bm.rows, GL_RED,
                            GL_UNSIGNED_BYTE, bm.buffer);
            glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        }
        r->shelf_x += bm.width + 1;
        if (bm.rows > r->shelf_h)
            r->shelf_h = bm.rows;
        return s;
    }
    return NULL;
}

/* A text item's run shaped, and its glyphs in the atlas (gs[i], NULL for
 * one that failed); free *gs and the run after. */
static void text_glyphs(struct renderer *r, const struct dlist_item *it, struct font_run *run,
                        const struct glyph_slot ***gs)
{
    font_shape(it->u.text.font, it->u.text.size, it->u.text.utf8, run);
    /* Rasterise first: uploading may reset the atlas, which must not happen
     * between queuing a glyph's quad and drawing it. */
    *gs = mem_malloc((run->n ? run->n : 1) * sizeof **gs);
    for (int attempt = 0; attempt < 2; attempt++) {
        unsigned gen = r->atlas_generation;
        for (size_t i = 0; i < run->n; i++)
            (*gs)[i] = glyph(r, it->u.text.font, it->u.text.size, run->glyphs[i]);
        if (gen == r->atlas_generation)
            break;
    }
}

/* Glyph g's quad, at pen position x of the run: the image box
 * [*x0, *x1] x [*y0, *y1]. Upright, the bitmap's rows run down; vertical
 * (a quarter turn, reading upwards: layout (u, v) goes to image
 * (ox + v, oy - u)), they run along +x and its columns along -y. */
static void glyph_box(const struct dlist_item *it, const struct glyph_slot *g, int x,
                      double *x0, double *y0, double *x1, double *y1)
{
    int ox = it->u.text.x, oy = it->u.text.y;
    int u0 = x + g->left, v0 = -g->top; /* bitmap corner, layout space */
    if (!it->u.text.vertical) {
        *x0 = ox + u0;
        *y0 = oy + v0;
        *x1 = *x0 + g->w;
        *y1 = *y0 + g->h;
    } else {
        *x0 = ox + v0;
        *x1 = *x0 + g->h;
        *y1 = oy - u0;
        *y0 = *y1 - g->w;
    }
}

/* From glyph *i of the run on, the first that has ink: its slot and its
 * quad's box b (glyph_box's x0, y0, x1, y1); 0 past the last. */
static const struct glyph_slot *next_ink(const struct dlist_item *it, const struct font_run *run,
                                         const struct glyph_slot **gs, size_t *i, double b[4])
{
    for (; *i < run->n; ++*i) {
        const struct glyph_slot *g = gs[*i];
        if (g && g->w > 0 && g->h > 0) {
            glyph_box(it, g, run->glyphs[*i].x, &b[0], &b[1], &b[2], &b[3]);
            return g;
        }
    }
    return NULL;
}

void render_draw_text(struct renderer *r, const struct dlist_item *it)
{
    struct irect b = render_clip_to((struct irect){0, 0, r->width, r->height}, it);
    if (b.x1 <= b.x0 || b.y1 <= b.y0)
        return;
    static const struct rgba none = {0, 0, 0, 0};
    struct font_run run;
    const struct glyph_slot **gs;
    text_glyphs(r, it, &run, &gs);
    if (!render_batch(r, &r->text, it->color, none, 0, b))
        run.n = 0; /* outside the limit */
    static const float z[4] = {0, 0, 0, 0};
    const struct glyph_slot *g;
    double q[4];
    for (size_t i = 0; (g = next_ink(it, &run, gs, &i, q)); i++) {
        double x0 = q[0], y0 = q[1], x1 = q[2], y1 = q[3];
        if (!render_visible(r, x0, y0, x1, y1))
            continue;
        /* The bitmap's corners, top-left first and round: upright its
         * rows run down the image; vertical, (x0, y1) is its top-left
         * corner and its rows run along +x. */
        int v = it->u.text.vertical;
        double cx[4] = {x0, x1, x1, x0};
        double cy[4] = {v ? y1 : y0, v ? y1 : y0, v ? y0 : y1, v ? y0 : y1};
        float tx0 = (float)g->ax, tx1 = (float)(g->ax + g->w);
        float ty0 = (float)g->ay, ty1 = (float)(g->ay + g->h);
        float t[4][4] = {{tx0, ty0, 0, 0}, {v ? tx0 : tx1, v ? ty1 : ty0, 0, 0},
                         {tx1, ty1, 0, 0}, {v ? tx1 : tx0, v ? ty0 : ty1, 0, 0}};
        static const int tri[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; k++)
            render_push_vtx(r, cx[tri[k]], cy[tri[k]], t[tri[k]], z);
    }
    free(gs);
    font_run_free(&run);
}

struct irect render_text_box(struct renderer *r, const struct dlist_item *it)
{
    struct font_run run;
    const struct glyph_slot **gs;
    text_glyphs(r, it, &run, &gs);
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300, q[4];
    for (size_t i = 0; next_ink(it, &run, gs, &i, q); i++) {
        bx0 = fmin(bx0, q[0]);
        by0 = fmin(by0, q[1]);
        bx1 = fmax(bx1, q[2]);
        by1 = fmax(by1, q[3]);
    }
    free(gs);
    font_run_free(&run);
    if (bx1 < bx0)
        return (struct irect){0, 0, 0, 0};
    /* A pixel more on every side, within the image. */
    double w = r->width, h = r->height;
    struct irect b = {(int)fmin(fmax(floor(bx0) - 1, 0), w), (int)fmin(fmax(floor(by0) - 1, 0), h),
                      (int)fmin(fmax(ceil(bx1) + 1, 0), w), (int)fmin(fmax(ceil(by1) + 1, 0), h)};
    return b;
}

