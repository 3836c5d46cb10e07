/* The EGL backend of glctx.h: a desktop OpenGL 3.3 core context with no
 * surface at all, for systems whose Mesa no longer has OSMesa (25.1 and
 * later). The renderer draws into its own framebuffer objects, so EGL's
 * surfaceless platform (EGL_MESA_platform_surfaceless: no display server,
 * no GPU needed, llvmpipe as with OSMesa) and EGL_KHR_surfaceless_context
 * are all it takes; where the surfaceless platform is missing, the
 * default display is tried. GL entry points come from eglGetProcAddress
 * (glvnd's libEGL is linked: it loads Mesa, and libLLVM, only when a
 * display is opened, so --version and --help never do).
 */
#include "render/glctx.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"
#include "render/gl_load.h"

struct glctx {
    EGLDisplay display;
    EGLContext context;
    char describe[256];
};

static void *getproc(const char *name)
{
    void (*p)(void) = eglGetProcAddress(name);
    void *v;
    *(void (**)(void)) & v = p; /* POSIX: function and object pointers convert */
    return v;
}

/* The surfaceless platform's display, or the default one. */
static EGLDisplay open_display(void)
{
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (client && strstr(client, "EGL_MESA_platform_surfaceless") && get_platform_display) {
        EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                            NULL);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, NULL, NULL))
            return d;
    }
    EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, NULL, NULL))
        return d;
    return EGL_NO_DISPLAY;
}

int glctx_create(struct glctx **out, struct ap_err *err)
{
    EGLDisplay d = open_display();
    if (d == EGL_NO_DISPLAY)
        return err_fail(err, "EGL has no display (neither the surfaceless platform nor the "
                            "default one; is libegl-mesa0 installed?)");
    const char *ext = eglQueryString(d, EGL_EXTENSIONS);
    if (!ext || !strstr(ext, "EGL_KHR_surfaceless_context")) {
        eglTerminate(d);
        return err_fail(err, "EGL lacks EGL_KHR_surfaceless_context, which apogee needs");
    }
    /* Any surface type: there is no surface (the default asks for windows). */
    static const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE,
                                            EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglBindAPI(EGL_OPENGL_API) || !eglChooseConfig(d, config_attribs, &config, 1, &n) ||
        n < 1) {
        eglTerminate(d);
        return err_fail(err, "EGL offers no configuration for desktop OpenGL");
    }
    static const EGLint context_attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = eglCreateContext(d, config, EGL_NO_CONTEXT, context_attribs);
    if (ctx == EGL_NO_CONTEXT) {
        eglTerminate(d);
        return err_fail(err, "EGL could not create an OpenGL 3.3 core context (error 0x%04x)",
                       (unsigned)eglGetError());
    }
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        eglDestroyContext(d, ctx);
        eglTerminate(d);
        return err_fail(err, "EGL could not make its context current (error 0x%04x)",
                       (unsigned)eglGetError());
    }
    struct glctx *c = mem_calloc(1, sizeof *c);
    c->display = d;
    c->context = ctx;
    if (gl_load_api(getproc, err)) {
        glctx_destroy(c);
        return -1;
    }
    char gl[200];
    gl_load_describe(gl, sizeof gl);
    snprintf(c->describe, sizeof c->describe, "EGL: %s", gl);
    *out = c;
    return 0;
}

void glctx_unbind(struct glctx *c)
{
    eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

int glctx_bind(struct glctx *c, struct ap_err *err)
{
    if (!eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, c->context))
        return err_fail(err, "EGL could not make its context current (error 0x%04x)",
                       (unsigned)eglGetError());
    return 0;
}

void glctx_destroy(struct glctx *c)
{
    if (!c)
        return;
    eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(c->display, c->context);
    /* The display stays initialised (EGL ends it with the process):
     * eglTerminate makes glvnd unload Mesa's driver, whose few bytes of
     * state LeakSanitizer then reports from an unknown module, unsuppressible. */
    eglReleaseThread();
    free(c);
}

const char *glctx_describe(const struct glctx *c)
{
    return c->describe;
}
