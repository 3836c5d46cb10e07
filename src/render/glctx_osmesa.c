/* The OSMesa backend of glctx.h: off-screen Mesa (llvmpipe on a machine
 * without a GPU). OSMesa insists on a client colour buffer; the renderer
 * never draws into it, so it is a token 16x16.
 *
 * libOSMesa is opened here, when the first item is drawn, not linked:
 * it brings libLLVM, which --version, --help and --check never need.
 */
#include "render/glctx.h"

#include <dlfcn.h>
#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/mem.h"
#include "render/gl_load.h"

/* The library's soname, as Debian's libosmesa6 installs it. */
#define OSMESA_LIB "libOSMesa.so.8"

static struct {
    void *lib;
    OSMesaContext (*create)(const int *attribs, OSMesaContext share);
    GLboolean (*make_current)(OSMesaContext c, void *buf, GLenum type, GLsizei w, GLsizei h);
    void (*destroy)(OSMesaContext c);
    OSMESAproc (*getproc)(const char *name);
} osm;

struct glctx {
    OSMesaContext osmesa;
    unsigned char dummy[16 * 16 * 4];
    char describe[256];
};

static void *getproc(const char *name)
{
    OSMESAproc p = osm.getproc(name);
    void *v;
    *(OSMESAproc *)&v = p; /* POSIX: function and object pointers convert */
    return v;
}

static int open_library(struct ap_err *err)
{
    if (osm.lib)
        return 0;
    void *lib = dlopen(OSMESA_LIB, RTLD_NOW | RTLD_LOCAL);
    if (!lib)
        return err_fail(err, "cannot open %s (apt-get install libosmesa6): %s", OSMESA_LIB,
                       dlerror());
    *(void **)&osm.create = dlsym(lib, "OSMesaCreateContextAttribs");
    *(void **)&osm.make_current = dlsym(lib, "OSMesaMakeCurrent");
    *(void **)&osm.destroy = dlsym(lib, "OSMesaDestroyContext");
    *(void **)&osm.getproc = dlsym(lib, "OSMesaGetProcAddress");
    if (!osm.create || !osm.make_current || !osm.destroy || !osm.getproc) {
        dlclose(lib);
        return err_fail(err, "%s lacks OSMesaCreateContextAttribs (Mesa 11.2 or later is "
                       "needed)", OSMESA_LIB);
    }
    osm.lib = lib; /* kept open: the process may make another context */
    return 0;
}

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
    if (open_library(err))
        return -1;
    struct glctx *c = mem_calloc(1, sizeof *c);
    c->osmesa = osm.create(attribs, NULL);
    if (!c->osmesa) {
        free(c);
        return err_fail(err, "OSMesa could not create an OpenGL 3.3 core context "
                            "(is libosmesa6 installed?)");
    }
    if (!osm.make_current(c->osmesa, c->dummy, GL_UNSIGNED_BYTE, 16, 16)) {
        osm.destroy(c->osmesa);
        free(c);
        return err_fail(err, "OSMesa could not make its context current");
    }
    if (gl_load_api(getproc, err)) {
        glctx_destroy(c);
        return -1;
    }
    char gl[200];
    gl_load_describe(gl, sizeof gl);
    snprintf(c->describe, sizeof c->describe, "OSMesa: %s", gl);
    *out = c;
    return 0;
}

void glctx_unbind(struct glctx *c)
{
    (void)c;
    osm.make_current(NULL, NULL, 0, 0, 0);
}

int glctx_bind(struct glctx *c, struct ap_err *err)
{
    if (!osm.make_current(c->osmesa, c->dummy, GL_UNSIGNED_BYTE, 16, 16))
        return err_fail(err, "OSMesa could not make its context current");
    return 0;
}

void glctx_destroy(struct glctx *c)
{
    if (!c)
        return;
    osm.make_current(NULL, NULL, 0, 0, 0);
    osm.destroy(c->osmesa);
    free(c);
}

const char *glctx_describe(const struct glctx *c)
{
    return c->describe;
}
