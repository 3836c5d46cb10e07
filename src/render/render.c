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
#include "render/render.h"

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

struct renderer {
    struct glctx *ctx;
    struct program line, marker, solid, composite, text, sphere;
    GLuint vao, vbo;
    GLuint fbo, color_rb;               /* the image */
    GLuint base_fbo, base_rb;           /* an animation's still layer */
    int base_w, base_h;
    GLuint cov_fbo, cov_tex, cov_depth; /* coverage buffer + stencil */
    GLuint atlas;
    int width, height;                  /* current target size */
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

/* ---- setup ---- */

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

/* Mesa compiles apogee's shaders with LLVM on every start (0.3 s of CPU)
 * unless its disk cache has them: point the cache at apogee's own folder,
 * $XDG_CACHE_HOME/apogee/mesa (~/.cache/apogee/mesa), unless the user
 * chose one. Called before any thread starts: setenv is not thread-safe. */
static void shader_cache(void)
{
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
    shader_cache();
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
    shader_cache(); /* its setenv, before the thread */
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

/* ---- geometry ---- */

static void push_vtx(struct renderer *r, double x, double y, const float d0[4],
                     const float d1[4])
{
    struct vtx v = {(float)x, (float)y, {d0[0], d0[1], d0[2], d0[3]},
                    {d1[0], d1[1], d1[2], d1[3]}};
    vec_push(&r->verts, v);
}

/* Two triangles covering the rectangle [x0, x1] x [y0, y1]. */
static void push_rect(struct renderer *r, double x0, double y0, double x1, double y1,
                      const float d0[4], const float d1[4])
{
    push_vtx(r, x0, y0, d0, d1);
    push_vtx(r, x1, y0, d0, d1);
    push_vtx(r, x1, y1, d0, d1);
    push_vtx(r, x0, y0, d0, d1);
    push_vtx(r, x1, y1, d0, d1);
    push_vtx(r, x0, y1, d0, d1);
}

/* An oriented quad around segment a-b, extended by `pad` px on every side. */
static void push_segment(struct renderer *r, struct dlist_point a, struct dlist_point b, double pad,
                         const float d1[4])
{
    double dx = b.x - a.x, dy = b.y - a.y, len = sqrt(dx * dx + dy * dy);
    double ux = len > 0 ? dx / len : 1, uy = len > 0 ? dy / len : 0;
    double nx = -uy * pad, ny = ux * pad;
    ux *= pad;
    uy *= pad;
    float d0[4] = {(float)a.x, (float)a.y, (float)b.x, (float)b.y};
    struct dlist_point p0 = {a.x - ux + nx, a.y - uy + ny}, p1 = {b.x + ux + nx, b.y + uy + ny};
    struct dlist_point p2 = {b.x + ux - nx, b.y + uy - ny}, p3 = {a.x - ux - nx, a.y - uy - ny};
    push_vtx(r, p0.x, p0.y, d0, d1);
    push_vtx(r, p1.x, p1.y, d0, d1);
    push_vtx(r, p2.x, p2.y, d0, d1);
    push_vtx(r, p0.x, p0.y, d0, d1);
    push_vtx(r, p2.x, p2.y, d0, d1);
    push_vtx(r, p3.x, p3.y, d0, d1);
}

static void upload(struct renderer *r)
{
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(r->verts.n * sizeof *r->verts.v), r->verts.v,
                 GL_STREAM_DRAW);
}

static void draw(struct renderer *r, GLenum mode)
{
    if (!r->verts.n)
        return;
    upload(r);
    glDrawArrays(mode, 0, (GLsizei)r->verts.n);
    r->verts.n = 0;
}

static void use(struct renderer *r, const struct program *p, struct rgba color)
{
    glUseProgram(p->id);
    glUniform2f(p->u_size, (float)r->width, (float)r->height);
    if (p->u_color >= 0)
        glUniform4f(p->u_color, color.r, color.g, color.b, color.a);
}

/* ---- clipping ---- */

struct irect {
    int x0, y0, x1, y1; /* image pixels, y down, half-open */
};

/* v as a pixel index in 0..n (NaN: 0). */
static int pixel_clamp(double v, int n)
{
    return v > 0 ? (v < n ? (int)v : n) : 0;
}

static struct irect bounds_of(const struct dlist_point *pts, size_t n, double pad, int w, int h)
{
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (size_t i = 0; i < n; i++) {
        x0 = fmin(x0, pts[i].x);
        y0 = fmin(y0, pts[i].y);
        x1 = fmax(x1, pts[i].x);
        y1 = fmax(y1, pts[i].y);
    }
    /* Points far off the image (a narrow xlim maps data to 1e12 px) clamp
     * before they become ints: a double beyond INT_MAX is undefined. */
    struct irect r = {pixel_clamp(floor(x0 - pad), w), pixel_clamp(floor(y0 - pad), h),
                      pixel_clamp(ceil(x1 + pad), w), pixel_clamp(ceil(y1 + pad), h)};
    return r;
}

static struct irect clip_to(struct irect b, const struct dlist_item *it)
{
    if (!it->clipped)
        return b;
    int cx0 = pixel_clamp(floor(it->clip.x0), INT_MAX / 2);
    int cy0 = pixel_clamp(floor(it->clip.y0), INT_MAX / 2);
    int cx1 = pixel_clamp(ceil(it->clip.x1), INT_MAX / 2);
    int cy1 = pixel_clamp(ceil(it->clip.y1), INT_MAX / 2);
    if (b.x0 < cx0) b.x0 = cx0;
    if (b.y0 < cy0) b.y0 = cy0;
    if (b.x1 > cx1) b.x1 = cx1;
    if (b.y1 > cy1) b.y1 = cy1;
    return b;
}

/* Scissor to b (image coordinates); returns 0 when b is empty. */
static int scissor(struct renderer *r, struct irect b)
{
    if (b.x1 <= b.x0 || b.y1 <= b.y0)
        return 0;
    glScissor(b.x0, r->height - b.y1, b.x1 - b.x0, b.y1 - b.y0);
    return 1;
}

/* Draw what the batch holds. Every draw that is not batched flushes first,
 * so the order of items is kept. */
static void flush(struct renderer *r)
{
    struct batch *b = &r->batch;
    if (!b->prog)
        return;
    glScissor(b->sx, b->sy, b->sw, b->sh);
    use(r, b->prog, b->color);
    if (b->prog->u_edge >= 0)
        glUniform4f(b->prog->u_edge, b->edge.r, b->edge.g, b->edge.b, b->edge.a);
    if (b->prog->u_mode >= 0)
        glUniform1i(b->prog->u_mode, b->mode);
    if (b->prog->u_tex >= 0) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, r->atlas);
        glUniform1i(b->prog->u_tex, 0);
    }
    draw(r, GL_TRIANGLES);
    b->prog = NULL;
}

/* Make the batch take triangles for program p with these uniforms, inside
 * clip box c: keeps queuing when they match, else flushes and starts anew.
 * Returns 0 when c is empty (nothing to draw). */
static int batch(struct renderer *r, const struct program *p, struct rgba color,
                 struct rgba edge, int mode, struct irect c)
{
    if (c.x1 <= c.x0 || c.y1 <= c.y0)
        return 0;
    struct batch *b = &r->batch;
    int sx = c.x0, sy = r->height - c.y1, sw = c.x1 - c.x0, sh = c.y1 - c.y0;
    if (b->prog == p && dlist_same_rgba(b->color, color) && dlist_same_rgba(b->edge, edge) &&
        b->mode == mode && b->sx == sx && b->sy == sy && b->sw == sw && b->sh == sh)
        return 1;
    flush(r);
    *b = (struct batch){p, color, edge, mode, sx, sy, sw, sh};
    return 1;
}

/* ---- strokes and fills through the coverage buffer ---- */

static void begin_coverage(struct renderer *r)
{
    glBindFramebuffer(GL_FRAMEBUFFER, r->cov_fbo);
    glBlendEquation(GL_MAX);
    glBlendFunc(GL_ONE, GL_ONE);
}

static void composite_setup(struct renderer *r, struct rgba color)
{
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    use(r, &r->composite, color);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, r->cov_tex);
    glUniform1i(r->composite.u_tex, 0);
}

/* Paint color through the coverage buffer over the rectangle b. */
static void composite(struct renderer *r, struct irect b, struct rgba color)
{
    composite_setup(r, color);
    static const float z[4] = {0, 0, 0, 0};
    push_rect(r, b.x0, b.y0, b.x1, b.y1, z, z);
    draw(r, GL_TRIANGLES);
}

/* Queue one quad a segment (no draw yet). */
static void queue_segments(struct renderer *r, const struct dlist_point *pts, size_t n,
                           double half_width, double on, double off, int closed)
{
    double pad = half_width + 1.5;
    double s = 0;
    size_t segs = closed ? n : n - 1;
    for (size_t i = 0; i < segs; i++) {
        struct dlist_point a = pts[i], b = pts[(i + 1) % n];
        float d1[4] = {(float)half_width, (float)s, (float)on, (float)off};
        push_segment(r, a, b, pad, d1);
        s += hypot(b.x - a.x, b.y - a.y);
    }
}

/* Polylines it[0..n), drawn alike (dlist_same_stroke): their joins and crossings
 * take the most coverage of any, never coverage twice, so a line's own
 * overlaps and a map's touching coastlines show no darker knots; and one
 * set of passes serves them all (an animation redraws a globe's 200
 * coastlines every frame). Returns how many items it drew: the first, and
 * the ones after it that are drawn alike. */
static size_t draw_polylines(struct renderer *r, const struct dlist_item *it, size_t avail)
{
    if (it->n < 2)
        return 1;
    double hw = it->u.line.width / 2;
    if (it->n == 2) {
        /* One segment (grid lines, ticks): no joins, straight into the image. */
        struct irect full = {0, 0, r->width, r->height};
        static const struct rgba none = {0, 0, 0, 0};
        if (batch(r, &r->line, it->color, none, 2, clip_to(full, it)))
            queue_segments(r, it->pts, it->n, hw, it->u.line.dash_on, it->u.line.dash_off,
                           0);
        return 1;
    }
    size_t n = 1;
    while (n < avail && dlist_same_stroke(it, &it[n]))
        n++;
    flush(r);
    struct irect b = {r->width, r->height, 0, 0};
    for (size_t k = 0; k < n; k++) {
        struct irect e = clip_to(bounds_of(it[k].pts, it[k].n, hw + 2, r->width, r->height),
                                 &it[k]);
        if (e.x1 <= e.x0 || e.y1 <= e.y0)
            continue;
        b = (struct irect){e.x0 < b.x0 ? e.x0 : b.x0, e.y0 < b.y0 ? e.y0 : b.y0,
                           e.x1 > b.x1 ? e.x1 : b.x1, e.y1 > b.y1 ? e.y1 : b.y1};
        queue_segments(r, it[k].pts, it[k].n, hw, it->u.line.dash_on, it->u.line.dash_off, 0);
    }
    if (!scissor(r, b)) {
        r->verts.n = 0;
        return n;
    }
    GLsizei count = (GLsizei)r->verts.n;
    upload(r);
    r->verts.n = 0;

    /* 1: coverage, MAX-blended, every touched pixel marked in the stencil. */
    begin_coverage(r);
    use(r, &r->line, it->color);
    glUniform1i(r->line.u_mode, 0);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glDrawArrays(GL_TRIANGLES, 0, count);
    /* 2: colour through the coverage, once a marked pixel, unmarking it. */
    composite_setup(r, it->color);
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_ZERO);
    glDrawArrays(GL_TRIANGLES, 0, count);
    glDisable(GL_STENCIL_TEST);
    /* 3: back to zero coverage under the same quads. */
    glBindFramebuffer(GL_FRAMEBUFFER, r->cov_fbo);
    glDisable(GL_BLEND);
    use(r, &r->solid, (struct rgba){0, 0, 0, 0});
    glDrawArrays(GL_TRIANGLES, 0, count);
    glEnable(GL_BLEND);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    return n;
}

static void draw_fill(struct renderer *r, const struct dlist_item *it)
{
    if (it->n < 3)
        return;
    flush(r);
    struct irect b = clip_to(bounds_of(it->pts, it->n, 2, r->width, r->height), it);
    if (!scissor(r, b))
        return;
    begin_coverage(r);
    /* Even-odd stencil: every pixel covered an odd number of times by the
     * fan is inside. */
    glEnable(GL_STENCIL_TEST);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
    use(r, &r->solid, (struct rgba){1, 1, 1, 1});
    static const float z[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < it->n; i++)
        push_vtx(r, it->pts[i].x, it->pts[i].y, z, z);
    draw(r, GL_TRIANGLE_FAN);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
    glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
    push_rect(r, b.x0, b.y0, b.x1, b.y1, z, z);
    draw(r, GL_TRIANGLES);
    glDisable(GL_STENCIL_TEST);
    /* Antialias the outline: pixels just outside get their partial cover. */
    use(r, &r->line, it->color);
    glUniform1i(r->line.u_mode, 1);
    queue_segments(r, it->pts, it->n, 0, 0, 0, 1);
    draw(r, GL_TRIANGLES);
    composite(r, b, it->color);
    /* Restore the all-zero coverage and stencil over the box. */
    glBindFramebuffer(GL_FRAMEBUFFER, r->cov_fbo);
    glClearColor(0, 0, 0, 0);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
}

/* ---- markers, rectangles ---- */

static void draw_markers(struct renderer *r, const struct dlist_item *it)
{
    double rad = it->u.marker.radius, ew = it->u.marker.edge_width;
    double pad = rad * 1.3 + ew + 1.5;
    struct irect b = {0, 0, r->width, r->height};
    if (!batch(r, &r->marker, it->color, it->u.marker.edge, 0, clip_to(b, it)))
        return;
    for (size_t i = 0; i < it->n; i++) {
        struct dlist_point c = it->pts[i];
        float d0[4] = {(float)c.x, (float)c.y, (float)rad, (float)it->u.marker.shape};
        float d1[4] = {(float)ew, 0, 0, 0};
        push_rect(r, c.x - pad, c.y - pad, c.x + pad, c.y + pad, d0, d1);
    }
}

static void draw_sphere(struct renderer *r, const struct dlist_item *it)
{
    double ppu = it->u.sphere.px_per_unit, d = it->u.sphere.distance, s = it->u.sphere.scale;
    if (!(d > 1 && s > 0 && ppu > 0))
        return;
    double limb = ppu / (sqrt(d * d - 1) * s) + 1.5;
    struct dlist_point c = it->pts[0];
    struct irect b = {0, 0, r->width, r->height};
    static const struct rgba none = {0, 0, 0, 0};
    if (!batch(r, &r->sphere, it->color, none, 0, clip_to(b, it)))
        return;
    /* The disc's box, no larger than the image (a near camera's limb is
     * far outside it). */
    double x0 = fmax(c.x - limb, 0), y0 = fmax(c.y - limb, 0);
    double x1 = fmin(c.x + limb, r->width), y1 = fmin(c.y + limb, r->height);
    if (x1 <= x0 || y1 <= y0)
        return;
    float d0[4] = {(float)c.x, (float)c.y, (float)ppu, (float)d};
    float d1[4] = {(float)s, 0, 0, 0};
    push_rect(r, x0, y0, x1, y1, d0, d1);
}

static void draw_rect(struct renderer *r, const struct dlist_item *it)
{
    struct irect b = {0, 0, r->width, r->height};
    static const struct rgba none = {0, 0, 0, 0};
    if (!batch(r, &r->solid, it->color, none, 0, clip_to(b, it)))
        return;
    static const float z[4] = {0, 0, 0, 0};
    push_rect(r, it->u.rect.x0, it->u.rect.y0, it->u.rect.x1, it->u.rect.y1, z, z);
}

/* ---- text ---- */

static void atlas_reset(struct renderer *r)
{
    flush(r); /* queued glyphs point at texels about to be reused */
    memset(r->slots, 0, ATLAS_SLOTS * sizeof *r->slots);
    r->shelf_x = r->shelf_y = r->shelf_h = 0;
    r->atlas_generation++;
}

static size_t slot_hash(const struct font *f, long size_key, unsigned face, unsigned index)
{
    uint64_t h = (uint64_t)(uintptr_t)f * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)size_key * 0xC2B2AE3D27D4EB4Full;
    h ^= ((uint64_t)face << 32 | index) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    return (size_t)h & (ATLAS_SLOTS - 1);
}

/* The atlas entry of a glyph, rasterising and uploading it on first use. */
static const struct glyph_slot *glyph(struct renderer *r, struct font *f, double size,
                                      struct font_glyph tg)
{
    long key = font_size_key(size);
    unsigned face = tg.face, index = tg.index;
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t h = slot_hash(f, key, face, index), probes = 0;
        while (r->slots[h].used && probes < ATLAS_SLOTS / 2) {
            struct glyph_slot *s = &r->slots[h];
            if (s->font == f && s->size_key == key && s->face == face && s->index == index)
                return s;
            h = (h + 1) & (ATLAS_SLOTS - 1);
            probes++;
        }
        struct font_bitmap bm;
        if (font_glyph_bitmap(f, size, face, index, &bm))
            return NULL;
        if (r->shelf_x + bm.width + 1 > ATLAS_SIZE) {
            r->shelf_x = 0;
            r->shelf_y += r->shelf_h + 1;
            r->shelf_h = 0;
        }
        if (probes >= ATLAS_SLOTS / 2 || r->shelf_y + bm.rows + 1 > ATLAS_SIZE ||
            bm.width + 1 > ATLAS_SIZE) {
            atlas_reset(r); /* full: start over (earlier draws keep their texels) */
            continue;
        }
        struct glyph_slot *s = &r->slots[h];
        *s = (struct glyph_slot){f, key, face, index, 1, r->shelf_x, r->shelf_y, bm.width,
                                 bm.rows, bm.left, bm.top};
        if (bm.width > 0 && bm.rows > 0) {
            glBindTexture(GL_TEXTURE_2D, r->atlas);
            glPixelStorei(GL_UNPACK_ROW_LENGTH, bm.pitch);
            glTexSubImage2D(GL_TEXTURE_2D, 0, s->ax, s->ay, bm.width, bm.rows, GL_RED,
                            GL_UNSIGNED_BYTE, bm.buffer);
            glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        }
        r->shelf_x += bm.width + 1;
        if (bm.rows > r->shelf_h)
            r->shelf_h = bm.rows;
        return s;
    }
    return NULL;
}

static void draw_text(struct renderer *r, const struct dlist_item *it)
{
    struct irect b = clip_to((struct irect){0, 0, r->width, r->height}, it);
    if (b.x1 <= b.x0 || b.y1 <= b.y0)
        return;
    struct font_run run;
    font_shape(it->u.text.font, it->u.text.size, it->u.text.utf8, &run);
    /* Rasterise first: uploading may reset the atlas, which must not happen
     * between queuing a glyph's quad and drawing it. */
    const struct glyph_slot **gs = mem_malloc((run.n ? run.n : 1) * sizeof *gs);
    for (int attempt = 0; attempt < 2; attempt++) {
        unsigned gen = r->atlas_generation;
        for (size_t i = 0; i < run.n; i++)
            gs[i] = glyph(r, it->u.text.font, it->u.text.size, run.glyphs[i]);
        if (gen == r->atlas_generation)
            break;
    }
    static const struct rgba none = {0, 0, 0, 0};
    batch(r, &r->text, it->color, none, 0, b);
    static const float z[4] = {0, 0, 0, 0};
    int ox = it->u.text.x, oy = it->u.text.y;
    for (size_t i = 0; i < run.n; i++) {
        const struct glyph_slot *g = gs[i];
        if (!g || g->w == 0 || g->h == 0)
            continue;
        int u0 = run.glyphs[i].x + g->left, v0 = -g->top; /* bitmap corner, layout space */
        float t00[4] = {(float)g->ax, (float)g->ay, 0, 0};
        float t10[4] = {(float)(g->ax + g->w), (float)g->ay, 0, 0};
        float t01[4] = {(float)g->ax, (float)(g->ay + g->h), 0, 0};
        float t11[4] = {(float)(g->ax + g->w), (float)(g->ay + g->h), 0, 0};
        if (!it->u.text.vertical) {
            double x0 = ox + u0, y0 = oy + v0, x1 = x0 + g->w, y1 = y0 + g->h;
            push_vtx(r, x0, y0, t00, z);
            push_vtx(r, x1, y0, t10, z);
            push_vtx(r, x1, y1, t11, z);
            push_vtx(r, x0, y0, t00, z);
            push_vtx(r, x1, y1, t11, z);
            push_vtx(r, x0, y1, t01, z);
        } else {
            /* Rotated a quarter turn to read upwards: layout (u, v) goes to
             * image (ox + v, oy - u). */
            double xa = ox + v0, xb = xa + g->h; /* bitmap rows run along +x */
            double ya = oy - u0, yb = ya - g->w; /* bitmap columns run along -y */
            push_vtx(r, xa, ya, t00, z);
            push_vtx(r, xb, ya, t01, z);
            push_vtx(r, xb, yb, t11, z);
            push_vtx(r, xa, ya, t00, z);
            push_vtx(r, xb, yb, t11, z);
            push_vtx(r, xa, yb, t10, z);
        }
    }
    free(gs);
    font_run_free(&run);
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

static void draw_list(struct renderer *r, const struct dlist *dl)
{
    glEnable(GL_BLEND);
    glEnable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        switch (it->kind) {
        case DLIST_POLYLINE: i += draw_polylines(r, it, dl->items.n - i) - 1; break;
        case DLIST_FILL: draw_fill(r, it); break;
        case DLIST_MARKERS: draw_markers(r, it); break;
        case DLIST_RECT: draw_rect(r, it); break;
        case DLIST_SPHERE: draw_sphere(r, it); break;
        case DLIST_TEXT: draw_text(r, it); break;
        }
    }
    flush(r);
    glDisable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
}

static void clear_to(struct renderer *r, const struct dlist *dl)
{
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
    draw_list(r, dl);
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
    draw_list(r, dl);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->base_fbo);
    glBlitFramebuffer(0, 0, dl->width, dl->height, 0, 0, dl->width, dl->height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    GLenum e = glGetError();
    return e == GL_NO_ERROR ? 0 : err_fail(err, "OpenGL error 0x%04x in the base layer", e);
}

int render_over_base(struct renderer *r, const struct dlist *dl, unsigned char *rgba,
                     struct ap_err *err)
{
    if (!r->base_fbo || r->base_w != dl->width || r->base_h != dl->height)
        return err_fail(err, "internal: no %dx%d base layer to draw over", dl->width,
                       dl->height);
    glDisable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->base_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo);
    glBlitFramebuffer(0, 0, dl->width, dl->height, 0, 0, dl->width, dl->height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glViewport(0, 0, dl->width, dl->height);
    if (need_programs(r, dl, err))
        return -1;
    draw_list(r, dl);
    return read_back(r, rgba, err);
}
