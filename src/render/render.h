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

/* Draw dl into the base layer that render_over_base starts from: an
 * animation's still parts (axes, labels, faint paths), drawn once. */
int render_base(struct renderer *r, const struct dlist *dl, struct ap_err *err);

/* Copy the base layer, draw dl over it and read back as render_dlist does.
 * dl must have the base layer's size. */
int render_over_base(struct renderer *r, const struct dlist *dl, unsigned char *rgba,
                     struct ap_err *err);

/* The GL backend and renderer, for --verbose. */
const char *render_describe(const struct renderer *r);

#endif
