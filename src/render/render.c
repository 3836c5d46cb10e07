/* Drawing a display list with OpenGL 3.3 core.
 *
 * Antialiasing is analytic, not multisampled: llvmpipe's 4x MSAA gives only
 * five coverage levels, while a fragment shader that knows its distance to
 * the ideal shape gives the exact box-filtered coverage. Strokes and fills
 * go through a one-channel coverage buffer first (segments MAX-blended, so
 * overlapping joins do not darken, and translucent curves stay even), then
 * one composite pass paints their colour through it. Markers and glyphs do
 * not self-overlap and are drawn straight into the image.
 *
 * A stroke touches only its own pixels: the coverage pass also marks them
 * in the stencil buffer (shared by the image and the coverage buffer), the
 * composite pass redraws the same quads where the mark is, once a pixel,
 * clearing it, and a last pass zeroes the coverage there again. The
 * coverage buffer is all zero between primitives, so nothing is cleared
 * per stroke: a long trail over a large plot costs its length, not its
 * bounding box.
 *
 * Items that draw straight into the image (text, rectangles, markers, lone
 * segments) are batched: consecutive ones with the same program, colours
 * and clip go out as one draw call, which is what llvmpipe's per-draw cost
 * rewards (a figure's sixty labels become a handful of draws).
 *
 * Blending is premultiplied (ONE, ONE_MINUS_SRC_ALPHA) throughout, over an
 * opaque background.
 */
#include "render/render_internal.h"

#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/vec.h"
#include "render/gl_api.h"
#include "render/glctx.h"
#include "text/font.h"
#include "core/mem.h"

extern const char apogee_shader_common_vert[], apogee_shader_line_frag[],
    apogee_shader_marker_frag[], apogee_shader_solid_frag[], apogee_shader_composite_frag[],
    apogee_shader_text_frag[], apogee_shader_sphere_frag[];


static GLuint compile(GLenum type, const char *src, const char *name, struct ap_err *err)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    GLint ok;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        err_fail(err, "shader %s does not compile: %s", name, log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

static int link_program(struct program *p, const char *frag, const char *name,
                        struct ap_err *err)
{
    GLuint vs = compile(GL_VERTEX_SHADER, apogee_shader_common_vert, "common.vert", err);
    if (!vs)
        return -1;
    GLuint fs = compile(GL_FRAGMENT_SHADER, frag, name, err);
    if (!fs)
        return -1;
    p->id = glCreateProgram();
    glAttachShader(p->id, vs);
    glAttachShader(p->id, fs);
    glLinkProgram(p->id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok;
    glGetProgramiv(p->id, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetProgramInfoLog(p->id, sizeof log, NULL, log);
        return err_fail(err, "shader program %s does not link: %s", name, log);
    }
    p->u_size = glGetUniformLocation(p->id, "u_size");
    p->u_color = glGetUniformLocation(p->id, "u_color");
    p->u_edge = glGetUniformLocation(p->id, "u_edge");
    p->u_mode = glGetUniformLocation(p->id, "u_mode");
    p->u_tex = glGetUniformLocation(p->id, glGetUniformLocation(p->id, "u_atlas") >= 0
                                               ? "u_atlas" : "u_coverage");
    return 0;
}

/* mkdir -p of path (a copy is cut up); 0 when it is a folder at the end. */
static int make_dirs(const char *path)
{
    char buf[PATH_MAX];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return -1;
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0700) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(buf, 0700) != 0 && errno != EEXIST ? -1 : 0;
}

/* Mesa's settings, before any thread starts (setenv is not thread-safe).
 *
 * Mesa compiles apogee's shaders with LLVM on every start (0.3 s of CPU)
 * unless its disk cache has them: point the cache at apogee's own folder,
 * $XDG_CACHE_HOME/apogee/mesa (~/.cache/apogee/mesa), unless the user
 * chose one. */
static void mesa_env(void)
{
    /* llvmpipe rasterises on threads of its own, one a core, woken for
     * every read back. apogee's encoders keep the cores busy, and an
     * animation's frame redraws a few boxes (render_frame), so those
     * threads only add their waking: drawing on the GL thread is 20%
     * faster for 300 frames, 10% for 20 figures, the same pixels
     * (bench/run.sh). A user's LP_NUM_THREADS is kept. */
    setenv("LP_NUM_THREADS", "0", 0);
    if (getenv("MESA_SHADER_CACHE_DIR") || getenv("MESA_GLSL_CACHE_DIR"))
        return;
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    char dir[PATH_MAX];
    int n;
    if (xdg && xdg[0] == '/')
        n = snprintf(dir, sizeof dir, "%s/apogee/mesa", xdg);
    else if (home && home[0] == '/')
        n = snprintf(dir, sizeof dir, "%s/.cache/apogee/mesa", home);
    else
        return;
    if (n < (int)sizeof dir && make_dirs(dir) == 0)
        setenv("MESA_SHADER_CACHE_DIR", dir, 0);
}

static int create(struct renderer **out, struct ap_err *err);

int render_create(struct renderer **out, struct ap_err *err)
{
    mesa_env();
    return create(out, err);
}

struct render_start {
    pthread_t thread;
    int started, rc;
    struct renderer *r;
    struct ap_err err;
};

static void *start_main(void *arg)
{
    struct render_start *s = arg;
    s->rc = create(&s->r, &s->err);
    if (!s->rc)
        glctx_unbind(s->r->ctx);
    return NULL;
}

struct render_start *render_start_async(void)
{
    struct render_start *s = mem_calloc(1, sizeof *s);
    mesa_env(); /* its setenv, before the thread */
    s->started = pthread_create(&s->thread, NULL, start_main, s) == 0;
    return s;
}

int render_start_finish(struct render_start *s, struct renderer **out, struct ap_err *err)
{
    int rc;
    if (!s->started) { /* no thread to be had: here, then */
        rc = create(out, err);
    } else {
        pthread_join(s->thread, NULL);
        rc = s->rc;
        if (rc)
            *err = s->err;
        else if ((rc = glctx_bind(s->r->ctx, err)) != 0)
            render_destroy(s->r);
        else
            *out = s->r;
    }
    free(s);
    return rc;
}

static int create(struct renderer **out, struct ap_err *err)
{
    struct renderer *r = mem_calloc(1, sizeof *r);
    if (glctx_create(&r->ctx, err)) {
        free(r);
        return -1;
    }
    if (link_program(&r->line, apogee_shader_line_frag, "line.frag", err) ||
        link_program(&r->marker, apogee_shader_marker_frag, "marker.frag", err) ||
        link_program(&r->solid, apogee_shader_solid_frag, "solid.frag", err) ||
        link_program(&r->composite, apogee_shader_composite_frag, "composite.frag", err) ||
        link_program(&r->text, apogee_shader_text_frag, "text.frag", err)) {
        render_destroy(r);
        return -1;
    }
    glGenVertexArrays(1, &r->vao);
    glBindVertexArray(r->vao);
    glGenBuffers(1, &r->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(struct vtx), (void *)0);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(struct vtx),
                          (void *)offsetof(struct vtx, d0));
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(struct vtx),
                          (void *)offsetof(struct vtx, d1));

    glGenTextures(1, &r->atlas);
    glBindTexture(GL_TEXTURE_2D, r->atlas);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, ATLAS_SIZE, ATLAS_SIZE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    r->slots = mem_calloc(ATLAS_SLOTS, sizeof *r->slots);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (glGetError() != GL_NO_ERROR) {
        render_destroy(r);
        return err_fail(err, "OpenGL setup failed");
    }
    *out = r;
    return 0;
}

static void free_targets(struct renderer *r)
{
    if (!r->fbo)
        return;
    glDeleteFramebuffers(1, &r->fbo);
    glDeleteFramebuffers(1, &r->cov_fbo);
    glDeleteRenderbuffers(1, &r->color_rb);
    glDeleteRenderbuffers(1, &r->cov_depth);
    glDeleteTextures(1, &r->cov_tex);
    r->fbo = 0;
}

static void free_base(struct renderer *r)
{
    if (!r->base_fbo)
        return;
    glDeleteFramebuffers(1, &r->base_fbo);
    glDeleteRenderbuffers(1, &r->base_rb);
    r->base_fbo = 0;
}

void render_destroy(struct renderer *r)
{
    if (!r)
        return;
    free_base(r);
    free_targets(r);
    vec_free(&r->verts);
    free(r->slots);
    glctx_destroy(r->ctx);
    free(r);
}

const char *render_describe(const struct renderer *r)
{
    return glctx_describe(r->ctx);
}

static int make_targets(struct renderer *r, int w, int h, struct ap_err *err);

/* Image and coverage targets of w x h; a failure leaves none, so the next
 * item tries afresh instead of drawing into a broken one. */
static int ensure_targets(struct renderer *r, int w, int h, struct ap_err *err)
{
    if (r->fbo && r->width == w && r->height == h)
        return 0;
    r->holds_frame = 0;
    free_targets(r);
    if (make_targets(r, w, h, err) == 0)
        return 0;
    free_targets(r);
    r->width = r->height = 0;
    return -1;
}

static int make_targets(struct renderer *r, int w, int h, struct ap_err *err)
{
    glGenFramebuffers(1, &r->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glGenRenderbuffers(1, &r->color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, r->color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              r->color_rb);
    /* Only the stencil is used: 8 bits a pixel where the driver has them
     * alone (llvmpipe does), else depth and stencil together (32 bits). */
    static const GLenum formats[2] = {GL_STENCIL_INDEX8, GL_DEPTH24_STENCIL8};
    static const GLenum points[2] = {GL_STENCIL_ATTACHMENT, GL_DEPTH_STENCIL_ATTACHMENT};
    int kind;
    for (kind = 0; kind < 2; kind++) {
        glGenRenderbuffers(1, &r->cov_depth);
        glBindRenderbuffer(GL_RENDERBUFFER, r->cov_depth);
        glRenderbufferStorage(GL_RENDERBUFFER, formats[kind], w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, points[kind], GL_RENDERBUFFER,
                                  r->cov_depth);
        if (glGetError() == GL_NO_ERROR &&
            glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE)
            break;
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, points[kind], GL_RENDERBUFFER, 0);
        glDeleteRenderbuffers(1, &r->cov_depth);
        r->cov_depth = 0;
    }
    if (kind == 2)
        return err_fail(err, "OpenGL cannot make a %dx%d image target", w, h);

    glGenFramebuffers(1, &r->cov_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->cov_fbo);
    glGenTextures(1, &r->cov_tex);
    glBindTexture(GL_TEXTURE_2D, r->cov_tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, w, h);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, r->cov_tex, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, points[kind], GL_RENDERBUFFER,
                              r->cov_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return err_fail(err, "OpenGL cannot make a %dx%d coverage buffer", w, h);
    /* The invariant every primitive keeps: coverage and stencil all zero. */
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0, 0, 0, 0);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    r->width = w;
    r->height = h;
    return 0;
}

/* ---- a whole list ---- */

/* The programs a list needs that are not linked yet: the sphere's, which
 * only globes use, waits for the first (a figure without one starts
 * 6 ms sooner). */
static int need_programs(struct renderer *r, const struct dlist *dl, struct ap_err *err)
{
    if (r->sphere.id)
        return 0;
    for (size_t i = 0; i < dl->items.n; i++)
        if (dl->items.v[i].kind == DLIST_SPHERE)
            return link_program(&r->sphere, apogee_shader_sphere_frag, "sphere.frag", err);
    return 0;
}

static void clear_to(struct renderer *r, const struct dlist *dl)
{
    r->holds_frame = 0;
    r->limit = (struct irect){0, 0, r->width, r->height};
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glViewport(0, 0, dl->width, dl->height);
    glDisable(GL_SCISSOR_TEST);
    struct rgba bg = dl->background;
    glClearColor(bg.r, bg.g, bg.b, 1);
    glClear(GL_COLOR_BUFFER_BIT);
}

static int read_back(struct renderer *r, unsigned char *rgba, struct ap_err *err)
{
    glReadPixels(0, 0, r->width, r->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return err_fail(err, "OpenGL error 0x%04x while drawing", e);
    return 0;
}

int render_dlist(struct renderer *r, const struct dlist *dl, unsigned char *rgba,
                 struct ap_err *err)
{
    if (ensure_targets(r, dl->width, dl->height, err))
        return -1;
    clear_to(r, dl);
    if (need_programs(r, dl, err))
        return -1;
    render_draw_list(r, dl);
    return read_back(r, rgba, err);
}

int render_base(struct renderer *r, const struct dlist *dl, struct ap_err *err)
{
    if (ensure_targets(r, dl->width, dl->height, err))
        return -1;
    if (!r->base_fbo || r->base_w != dl->width || r->base_h != dl->height) {
        free_base(r);
        glGenFramebuffers(1, &r->base_fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, r->base_fbo);
        glGenRenderbuffers(1, &r->base_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, r->base_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, dl->width, dl->height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  r->base_rb);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return err_fail(err, "OpenGL cannot make a %dx%d base layer", dl->width,
                           dl->height);
        r->base_w = dl->width;
        r->base_h = dl->height;
    }
    clear_to(r, dl);
    if (need_programs(r, dl, err))
        return -1;
    render_draw_list(r, dl);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->base_fbo);
    glBlitFramebuffer(0, 0, dl->width, dl->height, 0, 0, dl->width, dl->height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    GLenum e = glGetError();
    return e == GL_NO_ERROR ? 0 : err_fail(err, "OpenGL error 0x%04x in the base layer", e);
}

/* Copy the base layer's box b (image coordinates) into the image. */
static void restore_base(struct renderer *r, struct irect b)
{
    int y0 = r->height - b.y1, y1 = r->height - b.y0; /* GL's rows run up */
    glBlitFramebuffer(b.x0, y0, b.x1, y1, b.x0, y0, b.x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

int render_frame(struct renderer *r, const struct dlist *prev, const struct dlist *dl,
                 struct render_damage *changed, struct ap_err *err)
{
    if (!r->base_fbo || r->base_w != dl->width || r->base_h != dl->height ||
        r->width != dl->width || r->height != dl->height)
        return err_fail(err, "internal: no %dx%d base layer to draw over", dl->width,
                       dl->height);
    if (need_programs(r, dl, err))
        return -1;
    struct render_damage d;
    if (prev && r->holds_frame && prev->width == dl->width && prev->height == dl->height)
        render_damage_diff(r, prev, dl, &d);
    else
        d = (struct render_damage){1, {{0, 0, dl->width, dl->height}}};
    glDisable(GL_SCISSOR_TEST);
    glViewport(0, 0, dl->width, dl->height);
    for (int k = 0; k < d.n; k++) {
        struct irect b = {d.box[k].x0, d.box[k].y0, d.box[k].x1, d.box[k].y1};
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r->base_fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo);
        restore_base(r, b);
        r->limit = b;
        render_draw_list(r, dl);
    }
    r->limit = (struct irect){0, 0, r->width, r->height};
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        r->holds_frame = 0;
        return err_fail(err, "OpenGL error 0x%04x while drawing", e);
    }
    r->holds_frame = 1;
    *changed = d;
    return 0;
}

int render_read(struct renderer *r, const struct render_damage *boxes, unsigned char *rgba,
                struct ap_err *err)
{
    if (!boxes)
        return read_back(r, rgba, err);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glPixelStorei(GL_PACK_ROW_LENGTH, r->width);
    for (int k = 0; k < boxes->n; k++) {
        const struct render_box *b = &boxes->box[k];
        if (b->x1 <= b->x0 || b->y1 <= b->y0)
            continue;
        /* rgba is bottom row first, as glReadPixels writes it. */
        int gy = r->height - b->y1;
        size_t at = ((size_t)gy * (size_t)r->width + (size_t)b->x0) * 4;
        glReadPixels(b->x0, gy, b->x1 - b->x0, b->y1 - b->y0, GL_RGBA, GL_UNSIGNED_BYTE,
                     rgba + at);
    }
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return err_fail(err, "OpenGL error 0x%04x while reading back", e);
    return 0;
}
