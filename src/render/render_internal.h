/* What the renderer's files share: the renderer itself, and the drawing
 * helpers of one file that another calls.
 *
 *   render.c         the context, shaders, targets; the entry points
 *   render_draw.c    geometry, clipping, batching; strokes, fills, markers
 *   render_text.c    the glyph atlas and text
 *   render_damage.c  where two consecutive frames differ
 */
#ifndef AP_RENDER_INTERNAL_H
#define AP_RENDER_INTERNAL_H

#include <stddef.h>

#include "core/err.h"
#include "core/vec.h"
#include "figure/dlist.h"
#include "render/gl_api.h"
#include "render/render.h"

#define ATLAS_SIZE 2048
#define ATLAS_SLOTS 8192 /* hash slots for cached glyphs; a power of two */

struct vtx {
    float x, y;
    float d0[4], d1[4];
};

struct program {
    GLuint id;
    GLint u_size, u_color, u_edge, u_mode, u_tex;
};

struct glyph_slot {
    const struct font *font;
    long size_key;
    unsigned face, index; /* the glyph: its face in font, its index there */
    int used;
    int ax, ay, w, h, left, top; /* atlas position and bitmap metrics */
};

/* Image pixels, y down, half-open. */
struct irect {
    int x0, y0, x1, y1;
};

struct renderer {
    struct glctx *ctx;
    struct program line, marker, solid, composite, text, sphere;
    GLuint vao, vbo;
    GLuint fbo, color_rb;               /* the image */
    GLuint base_fbo, base_rb;           /* an animation's still layer */
    int base_w, base_h;
    int holds_frame;                    /* the image is the last render_frame's */
    GLuint cov_fbo, cov_tex, cov_depth; /* coverage buffer + stencil */
    GLuint atlas;
    int width, height;                  /* current target size */
    struct irect limit;                 /* nothing is drawn outside it */
    struct glyph_slot *slots;
    int shelf_x, shelf_y, shelf_h;      /* atlas packing cursor */
    unsigned atlas_generation;          /* bumped whenever the atlas is emptied */
    AP_VEC(struct vtx) verts;
    struct batch {                      /* simple items queued into one draw */
        const struct program *prog;     /* NULL: nothing queued */
        struct rgba color, edge;
        int mode;
        int sx, sy, sw, sh;             /* GL scissor box */
    } batch;
};

/* ---- render_draw.c ---- */

/* Draw dl's items into the image, inside r->limit. */
void render_draw_list(struct renderer *r, const struct dlist *dl);

/* Queue a vertex of the current batch or pass. */
void render_push_vtx(struct renderer *r, double x, double y, const float d0[4],
                     const float d1[4]);

/* Whether the box [x0, x1] x [y0, y1] (image pixels) reaches into r->limit:
 * a primitive that does not is not queued, as it could draw nothing. */
int render_visible(const struct renderer *r, double x0, double y0, double x1, double y1);

/* b cut to it's clip box, when it has one. */
struct irect render_clip_to(struct irect b, const struct dlist_item *it);

/* Make the batch take triangles for program p with these uniforms inside
 * clip box c (see render_draw.c); 0 when nothing there can be drawn. */
int render_batch(struct renderer *r, const struct program *p, struct rgba color,
                 struct rgba edge, int mode, struct irect c);

/* Draw what the batch holds. */
void render_flush(struct renderer *r);

/* The pixels one primitive of it can touch (it->kind's: segment i of a
 * polyline, marker i, the whole of anything else but text), before its
 * clip: the boxes the drawing code's quads cover. */
struct irect render_primitive_box(const struct renderer *r, const struct dlist_item *it,
                                  size_t i);

/* ---- render_text.c ---- */

/* Queue a text item's glyphs. */
void render_draw_text(struct renderer *r, const struct dlist_item *it);

/* The pixels a text item's glyphs cover, before its clip (empty for
 * none): its shaped run's glyph boxes. */
struct irect render_text_box(struct renderer *r, const struct dlist_item *it);

/* ---- render_damage.c ---- */

/* The boxes of cur's image that can differ from prev's, both drawn over
 * the same base layer, into d (at most RENDER_DAMAGE_RECTS; near boxes
 * merged). */
void render_damage_diff(struct renderer *r, const struct dlist *prev, const struct dlist *cur,
                        struct render_damage *d);

#endif
