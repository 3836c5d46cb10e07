/* The table of gl_api.h. */
#define AP_GL_API_IMPL
#include "render/gl_api.h"

#include <stdio.h>

struct ap_gl_api ap_gl;

int gl_load_api(void *(*getproc)(const char *name), struct ap_err *err)
{
    struct ap_gl_api t;
#define X(type, name)                                                                         \
    if (!(*(void **)&t.name = getproc(#name)))                                                \
        return err_fail(err, "the OpenGL library has no %s", #name);
    AP_GL_FUNCTIONS
#undef X
    ap_gl = t;
    return 0;
}

void gl_load_describe(char *buf, size_t size)
{
    snprintf(buf, size, "%s, OpenGL %s", (const char *)ap_gl.glGetString(GL_RENDERER),
             (const char *)ap_gl.glGetString(GL_VERSION));
}
