/* The OpenGL context, behind the smallest interface that works.
 *
 * The renderer draws into its own framebuffer objects and reads pixels
 * back, so all it needs from a platform is an OpenGL 3.3 core context made
 * current on the calling thread. Two files implement these three
 * functions: glctx_osmesa.c (OSMesa, which Mesa 25.1 removed) and
 * glctx_egl.c (EGL with no surface); meson's -Dgl picks one, OSMesa where
 * it exists. A third platform would be a third file.
 */
#ifndef AP_GLCTX_H
#define AP_GLCTX_H

#include "core/err.h"

struct glctx;

/* Create a GL 3.3 core context and make it current on this thread. */
int glctx_create(struct glctx **out, struct ap_err *err);

/* Make the context current on no thread / on this one (0, or -1 with
 * err): how a context made on one thread moves to another. */
void glctx_unbind(struct glctx *ctx);
int glctx_bind(struct glctx *ctx, struct ap_err *err);

/* Release the context (current on this thread). */
void glctx_destroy(struct glctx *ctx);

/* One line naming the backend and GL renderer, for --verbose. */
const char *glctx_describe(const struct glctx *ctx);

#endif
