/* Drawing a display list's items into the image (render.c has the why):
 * geometry, clipping and batching, strokes and fills through the coverage
 * buffer, markers, rectangles, spheres.
 *
 * Nothing is drawn outside r->limit: every scissor box is cut to it, and a
 * primitive whose quad does not reach into it is not queued. An
 * animation's frame is redrawn box by box where it changed
 * (render_damage.c); a figure's limit is the whole image.
 */
#include "render/render_internal.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* ---- geometry ---- */

void render_push_vtx(struct renderer *r, double x, double y, const float d0[4],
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
    render_push_vtx(r, x0, y0, d0, d1);
    render_push_vtx(r, x1, y0, d0, d1);
    render_push_vtx(r, x1, y1, d0, d1);
    render_push_vtx(r, x0, y0, d0, d1);
    render_push_vtx(r, x1, y1, d0, d1);
    render_push_vtx(r, x0, y1, d0, d1);
}

int render_visible(const struct renderer *r, double x0, double y0, double x1, double y1)
{
    /* A pixel is drawn where its centre is inside a triangle: one pixel
     * of slack on every side is more than enough. */
    return x1 >= r->limit.x0 - 1 && x0 <= r->limit.x1 + 1 && y1 >= r->limit.y0 - 1 &&
           y0 <= r->limit.y1 + 1;
}

/* The corners of the oriented quad around segment a-b, extended by `pad`
 * px on every side. */
static void segment_quad(struct dlist_point a, struct dlist_point b, double pad,
                         struct dlist_point q[4])
{
    double dx = b.x - a.x, dy = b.y - a.y, len = sqrt(dx * dx + dy * dy);
    double ux = len > 0 ? dx / len : 1, uy = len > 0 ? dy / len : 0;
    double nx = -uy * pad, ny = ux * pad;
    ux *= pad;
    uy *= pad;
    q[0] = (struct dlist_point){a.x - ux + nx, a.y - uy + ny};
    q[1] = (struct dlist_point){b.x + ux + nx, b.y + uy + ny};
    q[2] = (struct dlist_point){b.x + ux - nx, b.y + uy - ny};
    q[3] = (struct dlist_point){a.x - ux - nx, a.y - uy - ny};
}

/* The box of n points (+-inf on NaN-free input, as fmin and fmax give). */
static void box_of(const struct dlist_point *q, size_t n, double *x0, double *y0, double *x1,
                   double *y1)
{
    *x0 = *y0 = 1e300;
    *x1 = *y1 = -1e300;
    for (size_t i = 0; i < n; i++) {
        *x0 = fmin(*x0, q[i].x);
        *y0 = fmin(*y0, q[i].y);
        *x1 = fmax(*x1, q[i].x);
        *y1 = fmax(*y1, q[i].y);
    }
}

/* Segment a-b's quad, queued when it reaches into the limit. */
static void push_segment(struct renderer *r, struct dlist_point a, struct dlist_point b, double pad,
                         const float d1[4])
{
    struct dlist_point q[4];
    segment_quad(a, b, pad, q);
    double x0, y0, x1, y1;
    box_of(q, 4, &x0, &y0, &x1, &y1);
    if (!render_visible(r, x0, y0, x1, y1))
        return;
    float d0[4] = {(float)a.x, (float)a.y, (float)b.x, (float)b.y};
    struct dlist_point p0 = q[0], p1 = q[1], p2 = q[2], p3 = q[3];
    render_push_vtx(r, p0.x, p0.y, d0, d1);
    render_push_vtx(r, p1.x, p1.y, d0, d1);
    render_push_vtx(r, p2.x, p2.y, d0, d1);
    render_push_vtx(r, p0.x, p0.y, d0, d1);
    render_push_vtx(r, p2.x, p2.y, d0, d1);
    render_push_vtx(r, p3.x, p3.y, d0, d1);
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


/* ---- clipping ---- */

/* v as a pixel index in 0..n (NaN: 0). */
static int pixel_clamp(double v, int n)
{
    return v > 0 ? (v < n ? (int)v : n) : 0;
}

static struct irect bounds_of(const struct dlist_point *pts, size_t n, double pad, int w, int h)
{
    double x0, y0, x1, y1;
    box_of(pts, n, &x0, &y0, &x1, &y1);
    /* Points far off the image (a narrow xlim maps data to 1e12 px) clamp
     * before they become ints: a double beyond INT_MAX is undefined. */
    struct irect r = {pixel_clamp(floor(x0 - pad), w), pixel_clamp(floor(y0 - pad), h),
                      pixel_clamp(ceil(x1 + pad), w), pixel_clamp(ceil(y1 + pad), h)};
    return r;
}

struct irect render_clip_to(struct irect b, const struct dlist_item *it)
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

static struct irect meet(struct irect a, struct irect b)
{
    return (struct irect){a.x0 > b.x0 ? a.x0 : b.x0, a.y0 > b.y0 ? a.y0 : b.y0,
                          a.x1 < b.x1 ? a.x1 : b.x1, a.y1 < b.y1 ? a.y1 : b.y1};
}

/* Scissor to b (image coordinates) within the limit; returns 0 when that
 * is empty. */
static int scissor(struct renderer *r, struct irect b)
{
    b = meet(b, r->limit);
    if (b.x1 <= b.x0 || b.y1 <= b.y0)
        return 0;
    glScissor(b.x0, r->height - b.y1, b.x1 - b.x0, b.y1 - b.y0);
    return 1;
}

/* Draw what the batch holds. Every draw that is not batched flushes first,
 * so the order of items is kept. */
void render_flush(struct renderer *r)
{
    struct batch *b = &r->batch;
    if (!b->prog)
        return;
    if (!r->verts.n) { /* all of it outside the limit */
        b->prog = NULL;
        return;
    }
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
int render_batch(struct renderer *r, const struct program *p, struct rgba color,
                 struct rgba edge, int mode, struct irect c)
{
    c = meet(c, r->limit);
    if (c.x1 <= c.x0 || c.y1 <= c.y0)
        return 0;
    struct batch *b = &r->batch;
    int sx = c.x0, sy = r->height - c.y1, sw = c.x1 - c.x0, sh = c.y1 - c.y0;
    if (b->prog == p && dlist_same_rgba(b->color, color) && dlist_same_rgba(b->edge, edge) &&
        b->mode == mode && b->sx == sx && b->sy == sy && b->sw == sw && b->sh == sh)
        return 1;
    render_flush(r);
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
        if (render_batch(r, &r->line, it->color, none, 2, render_clip_to(full, it)))
            queue_segments(r, it->pts, it->n, hw, it->u.line.dash_on, it->u.line.dash_off,
                           0);
        return 1;
    }
    size_t n = 1;
    while (n < avail && dlist_same_stroke(it, &it[n]))
        n++;
    render_flush(r);
    struct irect b = {r->width, r->height, 0, 0};
    for (size_t k = 0; k < n; k++) {
        struct irect e = render_clip_to(bounds_of(it[k].pts, it[k].n, hw + 2, r->width, r->height),
                                 &it[k]);
        if (e.x1 <= e.x0 || e.y1 <= e.y0)
            continue;
        b = (struct irect){e.x0 < b.x0 ? e.x0 : b.x0, e.y0 < b.y0 ? e.y0 : b.y0,
                           e.x1 > b.x1 ? e.x1 : b.x1, e.y1 > b.y1 ? e.y1 : b.y1};
        queue_segments(r, it[k].pts, it[k].n, hw, it->u.line.dash_on, it->u.line.dash_off, 0);
    }
    if (!r->verts.n || !scissor(r, b)) {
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
    render_flush(r);
    struct irect b = render_clip_to(bounds_of(it->pts, it->n, 2, r->width, r->height), it);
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
        render_push_vtx(r, it->pts[i].x, it->pts[i].y, z, z);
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

/* How far a marker's quad reaches from its centre. */
static double marker_pad(const struct dlist_item *it)
{
    return it->u.marker.radius * 1.3 + it->u.marker.edge_width + 1.5;
}

static void draw_markers(struct renderer *r, const struct dlist_item *it)
{
    double rad = it->u.marker.radius, ew = it->u.marker.edge_width;
    double pad = marker_pad(it);
    struct irect b = {0, 0, r->width, r->height};
    if (!render_batch(r, &r->marker, it->color, it->u.marker.edge, 0, render_clip_to(b, it)))
        return;
    for (size_t i = 0; i < it->n; i++) {
        struct dlist_point c = it->pts[i];
        if (!render_visible(r, c.x - pad, c.y - pad, c.x + pad, c.y + pad))
            continue;
        float d0[4] = {(float)c.x, (float)c.y, (float)rad, (float)it->u.marker.shape};
        float d1[4] = {(float)ew, 0, 0, 0};
        push_rect(r, c.x - pad, c.y - pad, c.x + pad, c.y + pad, d0, d1);
    }
}

/* A sphere's quad: the disc's box, no larger than the image (a near
 * camera's limb is far outside it); 0 when there is none. */
static int sphere_quad(const struct renderer *r, const struct dlist_item *it, double *x0,
                       double *y0, double *x1, double *y1)
{
    double ppu = it->u.sphere.px_per_unit, d = it->u.sphere.distance, s = it->u.sphere.scale;
    if (!(d > 1 && s > 0 && ppu > 0))
        return 0;
    double limb = ppu / (sqrt(d * d - 1) * s) + 1.5;
    struct dlist_point c = it->pts[0];
    *x0 = fmax(c.x - limb, 0);
    *y0 = fmax(c.y - limb, 0);
    *x1 = fmin(c.x + limb, r->width);
    *y1 = fmin(c.y + limb, r->height);
    return *x1 > *x0 && *y1 > *y0;
}

static void draw_sphere(struct renderer *r, const struct dlist_item *it)
{
    double ppu = it->u.sphere.px_per_unit, d = it->u.sphere.distance, s = it->u.sphere.scale;
    double x0, y0, x1, y1;
    if (!(d > 1 && s > 0 && ppu > 0))
        return;
    struct dlist_point c = it->pts[0];
    struct irect b = {0, 0, r->width, r->height};
    static const struct rgba none = {0, 0, 0, 0};
    if (!render_batch(r, &r->sphere, it->color, none, 0, render_clip_to(b, it)))
        return;
    if (!sphere_quad(r, it, &x0, &y0, &x1, &y1) || !render_visible(r, x0, y0, x1, y1))
        return;
    float d0[4] = {(float)c.x, (float)c.y, (float)ppu, (float)d};
    float d1[4] = {(float)s, 0, 0, 0};
    push_rect(r, x0, y0, x1, y1, d0, d1);
}

static void draw_rect(struct renderer *r, const struct dlist_item *it)
{
    struct irect b = {0, 0, r->width, r->height};
    static const struct rgba none = {0, 0, 0, 0};
    if (!render_batch(r, &r->solid, it->color, none, 0, render_clip_to(b, it)))
        return;
    static const float z[4] = {0, 0, 0, 0};
    const struct dlist_rect *q = &it->u.rect;
    if (render_visible(r, q->x0, q->y0, q->x1, q->y1))
        push_rect(r, q->x0, q->y0, q->x1, q->y1, z, z);
}

/* ---- what a primitive can touch ---- */

/* The pixels whose centres can fall in the box [x0, x1] x [y0, y1], and a
 * pixel more on every side. */
static struct irect pixels_of(const struct renderer *r, double x0, double y0, double x1,
                              double y1)
{
    return (struct irect){pixel_clamp(floor(x0) - 1, r->width), pixel_clamp(floor(y0) - 1, r->height),
                          pixel_clamp(ceil(x1) + 1, r->width), pixel_clamp(ceil(y1) + 1, r->height)};
}

struct irect render_primitive_box(const struct renderer *r, const struct dlist_item *it,
                                  size_t i)
{
    static const struct irect none = {0, 0, 0, 0};
    double x0, y0, x1, y1;
    switch (it->kind) {
    case DLIST_POLYLINE: {
        if (it->n < 2 || i + 1 >= it->n)
            return none;
        struct dlist_point q[4];
        segment_quad(it->pts[i], it->pts[i + 1], it->u.line.width / 2 + 1.5, q);
        box_of(q, 4, &x0, &y0, &x1, &y1);
        return pixels_of(r, x0, y0, x1, y1);
    }
    case DLIST_MARKERS: {
        if (i >= it->n)
            return none;
        double pad = marker_pad(it);
        struct dlist_point c = it->pts[i];
        return pixels_of(r, c.x - pad, c.y - pad, c.x + pad, c.y + pad);
    }
    case DLIST_FILL:
        /* Its scissor box: the stencil passes cover all of it. */
        return it->n < 3 ? none : bounds_of(it->pts, it->n, 3, r->width, r->height);
    case DLIST_RECT:
        return pixels_of(r, it->u.rect.x0, it->u.rect.y0, it->u.rect.x1, it->u.rect.y1);
    case DLIST_SPHERE:
        return sphere_quad(r, it, &x0, &y0, &x1, &y1) ? pixels_of(r, x0, y0, x1, y1) : none;
    case DLIST_TEXT:
        break;
    }
    return none;
}

/* ---- a whole list ---- */

void render_draw_list(struct renderer *r, const struct dlist *dl)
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
        case DLIST_TEXT: render_draw_text(r, it); break;
        }
    }
    render_flush(r);
    glDisable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
}
