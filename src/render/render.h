/* The OpenGL renderer: draws a display list and reads the image back.
 *
 * One renderer owns one GL context, its shaders and a glyph atlas, and is
 * reused for every image a process draws; it must be used from the thread
 * that created it. Output is 8-bit RGB, top row first.
 */
#ifndef AP_RENDER_H
#define AP_RENDER_H

#include "core/err.h"
#include "figure/dlist.h"

struct renderer;

/* Create the GL context and compile the shaders. Returns 0 or -1 with err. */
int render_create(struct renderer **out, struct ap_err *err);

/* render_create on a thread of its own, started now, so that loading
 * libLLVM and compiling the shaders overlap the caller's other start-up
 * work (fonts, scenes); the thread that calls render_start_finish gets
 * the renderer, its context current there. */
struct render_start;
struct render_start *render_start_async(void);
int render_start_finish(struct render_start *s, struct renderer **out, struct ap_err *err);

/* Destroy the renderer and its context. */
void render_destroy(struct renderer *r);

/* Draw dl and read it back into rgba (dl->width * dl->height * 4 bytes),
 * bottom row first, as OpenGL returns it: the PNG encoder flips the rows
 * and drops alpha as it goes, on its own thread. */
int render_dlist(struct renderer *r, const struct dlist *dl, unsigned char *rgba,
                 struct ap_err *err);

/* Draw dl into the base layer that render_frame starts from: an
 * animation's still parts (axes, labels, faint paths), drawn once. */
int render_base(struct renderer *r, const struct dlist *dl, struct ap_err *err);

/* A box of the image: pixels [x0, x1) x [y0, y1), row 0 at the top. */
struct render_box {
    int x0, y0, x1, y1;
};

/* Where a frame differs from the one before: a few boxes, which may
 * overlap. */
#define RENDER_DAMAGE_RECTS 6
struct render_damage {
    int n;
    struct render_box box[RENDER_DAMAGE_RECTS];
};

/* Draw dl over the base layer as an animation's next frame, into the
 * image, where render_read reads it. prev is the list the last
 * render_frame drew: only the boxes where dl's pixels can differ from
 * prev's are drawn again (src/render/render_damage.c), and *changed gets
 * them. With prev NULL, or after anything else was drawn, all of it is
 * drawn, and *changed is the whole image. The pixels are those
 * render_dlist would give for the base layer's list followed by dl. */
int render_frame(struct renderer *r, const struct dlist *prev, const struct dlist *dl,
                 struct render_damage *changed, struct ap_err *err);

/* Read the image back into rgba, laid out as render_dlist's (the whole
 * image, bottom row first): only the boxes of `boxes` (NULL: all of it),
 * leaving rgba's other bytes as they are. */
int render_read(struct renderer *r, const struct render_damage *boxes, unsigned char *rgba,
                struct ap_err *err);

/* The GL backend and renderer, for --verbose. */
const char *render_describe(const struct renderer *r);

#endif
