/* What a context (glctx_*.c) needs of gl_api.h without OpenGL's headers,
 * which its platform header (osmesa.h, egl.h) would clash with. */
#ifndef AP_GL_LOAD_H
#define AP_GL_LOAD_H

#include "core/err.h"

/* Fill the renderer's table of OpenGL functions through getproc (the
 * library's GetProcAddress, the context current): 0, or -1 naming the
 * first function it lacks. */
int gl_load_api(void *(*getproc)(const char *name), struct ap_err *err);

/* "RENDERER, OpenGL VERSION" of the current context, into buf. */
void gl_load_describe(char *buf, size_t size);

#endif
