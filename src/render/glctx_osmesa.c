/* The OSMesa backend of glctx.h: off-screen Mesa (llvmpipe on a machine
 * without a GPU). OSMesa insists on a client colour buffer; the renderer
 * never draws into it, so it is a token 16x16. */
#include "render/glctx.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/err.h"

struct glctx {
    OSMesaContext osmesa;
    unsigned char dummy[16 * 16 * 4];
    char describe[256];
};

int glctx_create(struct glctx **out, struct ap_err *err)
{
    static const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA,
        OSMESA_DEPTH_BITS, 0,
        OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0,
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3,
        OSMESA_CONTEXT_MINOR_VERSION, 3,
        0,
    };
    struct glctx *c = ap_calloc(1, sizeof *c);
    c->osmesa = OSMesaCreateContextAttribs(attribs, NULL);
    if (!c->osmesa) {
        free(c);
        return ap_fail(err, "OSMesa could not create an OpenGL 3.3 core context "
                            "(is libosmesa6 installed?)");
    }
    if (!OSMesaMakeCurrent(c->osmesa, c->dummy, GL_UNSIGNED_BYTE, 16, 16)) {
        OSMesaDestroyContext(c->osmesa);
        free(c);
        return ap_fail(err, "OSMesa could not make its context current");
    }
    snprintf(c->describe, sizeof c->describe, "OSMesa: %s, OpenGL %s",
             (const char *)glGetString(GL_RENDERER), (const char *)glGetString(GL_VERSION));
    *out = c;
    return 0;
}

void glctx_destroy(struct glctx *c)
{
    if (!c)
        return;
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(c->osmesa);
    free(c);
}

const char *glctx_describe(const struct glctx *c)
{
    return c->describe;
}
