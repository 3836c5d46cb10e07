/* Frames drawn only where they changed (src/render/render_damage.c) are
 * the frames drawn whole, to the byte.
 *
 * Random sequences of display lists, as an animation's frames make them
 * and worse: a trail growing a vertex a frame (at times with an earlier
 * vertex moved, or cut short), polylines of one stroke run together,
 * lines growing from one point to two to many, dashes, markers added and
 * moving, clock text changing (upright, vertical, clipped), translucent
 * rectangles and fills, a sphere, items appearing and going. Each
 * sequence is drawn twice over one base layer:
 *
 *   1. as the pipeline draws it (src/pipeline_frames.c): render_frame
 *      against the last list, and read back into a ring of buffers, each
 *      brought up to date with the boxes changed since the frame it held;
 *   2. every frame whole (render_frame with no previous list, read whole).
 *
 * Every frame's bytes must agree, at sizes from 100x100 to 1283x719. A
 * frame where only a trail's end and a ball moved must also be cheap: its
 * boxes cover under 4% of the image.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figure/dlist.h"
#include "render/render.h"
#include "text/font.h"

#define FRAMES 48
#define RING 3

static unsigned rng_state;

static double rnd(void) /* 0 <= rnd() < 1 */
{
    rng_state = rng_state * 1103515245u + 12345u;
    return (rng_state >> 8) / 16777216.0;
}

static const struct rgba black = {0, 0, 0, 1}, white = {1, 1, 1, 1},
                         blue = {0, 0.447f, 0.698f, 1}, orange = {0.902f, 0.624f, 0, 0.6f},
                         grey = {0.5f, 0.5f, 0.5f, 0.35f};

/* What a sequence's lists are made from, evolving frame by frame. */
struct world {
    int w, h;
    struct dlist_point trail[FRAMES * 3 + 4];
    int ntrail;
    double trail_width, dash;
    int clip_trail;
    struct dlist_point marks[FRAMES];
    int nmarks;
    int grow;         /* points of the line that grows from one */
    double t;
};

static struct dlist_point wander(const struct world *wd, struct dlist_point p, double step)
{
    p.x += (rnd() - 0.4) * step;
    p.y += (rnd() - 0.5) * step;
    if (p.x < -20 || p.x > wd->w + 20)
        p.x = wd->w * rnd();
    if (p.y < -20 || p.y > wd->h + 20)
        p.y = wd->h * rnd();
    return p;
}

static void base_list(const struct world *wd, struct font *font, struct dlist *dl)
{
    dlist_init(dl, wd->w, wd->h, white);
    for (int k = 0; k < 5; k++) {
        struct dlist_point g[2] = {{0, wd->h * (k + 0.5) / 5}, {wd->w, wd->h * (k + 0.5) / 5}};
        dlist_polyline(dl, g, 2, grey, 1);
    }
    struct dlist_point f[4] = {{wd->w * 0.1, wd->h * 0.1}, {wd->w * 0.4, wd->h * 0.15},
                               {wd->w * 0.3, wd->h * 0.5}, {wd->w * 0.05, wd->h * 0.4}};
    dlist_fill(dl, f, 4, (struct rgba){0.8f, 0.9f, 1, 1});
    dlist_text(dl, font, 13, "Height y (m)", 4, wd->h - 6, 0, black);
}

/* The next frame's list: wd moved on a step. */
static void frame_list(struct world *wd, struct font *font, int frame, struct dlist *dl)
{
    dlist_init(dl, wd->w, wd->h, (struct rgba){0, 0, 0, 0});
    wd->t += 0.0173;
    /* The trail grows; now and then an earlier vertex moves, or it is cut. */
    for (int k = (int)(rnd() * 3); k > 0; k--) {
        wd->trail[wd->ntrail] = wander(wd, wd->trail[wd->ntrail - 1], 14);
        wd->ntrail++;
    }
    double u = rnd();
    if (u < 0.08 && wd->ntrail > 3)
        wd->trail[(int)(rnd() * (wd->ntrail - 1))].y += 2.5;
    else if (u < 0.12 && wd->ntrail > 6)
        wd->ntrail -= 2;
    struct dlist_item *tr = dlist_polyline(dl, wd->trail, (size_t)wd->ntrail, blue, wd->trail_width);
    tr->u.line.dash_on = tr->u.line.dash_off = wd->dash;
    if (wd->clip_trail)
        dlist_clip(tr, (struct dlist_rect){wd->w * 0.2, 0, wd->w * 0.9, wd->h * 0.8});
    /* A second polyline of the same stroke, run together with the trail. */
    if (frame % 7 < 5) {
        struct dlist_point q[3] = {{wd->w * 0.5, 10}, wd->trail[wd->ntrail / 2], {wd->w - 8, wd->h * 0.3}};
        struct dlist_item *tw = dlist_polyline(dl, q, 3, blue, wd->trail_width);
        tw->u.line.dash_on = tw->u.line.dash_off = wd->dash;
        if (wd->clip_trail)
            dlist_clip(tw, tr->clip);
    }
    /* A line that grows from one point: a lone segment, then a stroke. */
    struct dlist_point g[FRAMES + 1];
    for (int k = 0; k < wd->grow; k++)
        g[k] = (struct dlist_point){wd->w * 0.6 + 9 * k, wd->h * 0.7 - 4 * k * (k % 3)};
    dlist_polyline(dl, g, (size_t)wd->grow, orange, 3);
    if (wd->grow < FRAMES && rnd() < 0.5)
        wd->grow++;
    /* Markers: step marks added, a translucent rectangle that grows. */
    if (rnd() < 0.4 && wd->nmarks < FRAMES)
        wd->marks[wd->nmarks++] = wd->trail[wd->ntrail - 1];
    if (wd->nmarks)
        dlist_markers(dl, wd->marks, (size_t)wd->nmarks, DLIST_MARKER_DIAMOND, 3.5, black, white, 0.8);
    dlist_rect(dl, (struct dlist_rect){wd->w - 30, wd->h - 10 - frame * 0.77, wd->w - 18, wd->h - 10},
               orange);
    if (frame % 11 == 3) { /* a fill now and then */
        struct dlist_point f[3] = {{30, 30}, {30 + frame, 35}, {40, 30 + frame * 0.5}};
        dlist_fill(dl, f, 3, grey);
    }
    if (frame > 20 && frame < 30) { /* a planet, turning */
        struct dlist_point c = {wd->w * 0.7 + frame * 0.3, wd->h * 0.4};
        dlist_sphere(dl, c, wd->h * 0.2, 3.5, 0.5 + 0.01 * frame, (struct rgba){0.2f, 0.4f, 0.8f, 1});
    }
    /* The ball over everything, then the clock. */
    struct dlist_point ball = wd->trail[wd->ntrail - 1];
    dlist_markers(dl, &ball, 1, DLIST_MARKER_CIRCLE, 6, blue, white, 1.2);
    char clock[64];
    snprintf(clock, sizeof clock, "t = %.2f s", wd->t);
    dlist_rect(dl, (struct dlist_rect){6, 4, 90, 24}, white);
    dlist_text(dl, font, 12, clock, 10, 19, 0, black);
    if (frame % 5 != 0)
        dlist_text(dl, font, 11, clock + 4, wd->w - 6, wd->h / 2 + frame, 1, blue);
    struct dlist_item *ct = dlist_text(dl, font, 16, "Δt·v₀²", (int)(wd->w * 0.45), 40 + frame, 0, black);
    dlist_clip(ct, (struct dlist_rect){0, 0, wd->w, 48});
}

static size_t image_bytes(const struct world *wd)
{
    return (size_t)wd->w * (size_t)wd->h * 4;
}

/* One sequence at w x h, drawn both ways. */
static void sequence(struct renderer *r, struct font *font, int w, int h, unsigned seed)
{
    rng_state = seed;
    struct world wd;
    memset(&wd, 0, sizeof wd);
    wd.w = w;
    wd.h = h;
    wd.trail[0] = (struct dlist_point){w * 0.1, h * 0.9};
    wd.trail[1] = (struct dlist_point){w * 0.12, h * 0.85};
    wd.ntrail = 2;
    wd.trail_width = 0.6 + 5 * rnd();
    wd.dash = rnd() < 0.3 ? 6 : 0;
    wd.clip_trail = rnd() < 0.5;
    wd.grow = 1;
    struct ap_err err;
    struct dlist base;
    base_list(&wd, font, &base);
    CHECK(render_base(r, &base, &err) == 0, "render_base: %s", err.msg);

    struct dlist lists[FRAMES];
    unsigned char *got[FRAMES];
    unsigned char *ring[RING];
    int held[RING];
    struct render_damage hist[FRAMES];
    for (int k = 0; k < RING; k++) {
        ring[k] = malloc(image_bytes(&wd));
        memset(ring[k], 0x5a, image_bytes(&wd));
        held[k] = -1;
    }
    int cheap = 0;
    for (int i = 0; i < FRAMES; i++) {
        frame_list(&wd, font, i, &lists[i]);
        CHECK(render_frame(r, i ? &lists[i - 1] : NULL, &lists[i], &hist[i], &err) == 0,
              "render_frame: %s", err.msg);
        for (int k = 0; k < hist[i].n; k++) {
            const struct render_box *b = &hist[i].box[k];
            CHECK(b->x0 >= 0 && b->y0 >= 0 && b->x1 <= w && b->y1 <= h && b->x0 < b->x1 &&
                      b->y0 < b->y1, "%dx%d frame %d: box %d,%d-%d,%d", w, h, i, b->x0, b->y0,
                  b->x1, b->y1);
        }
        unsigned char *buf = ring[i % RING];
        int k = held[i % RING];
        if (k < 0) {
            CHECK(render_read(r, NULL, buf, &err) == 0, "render_read: %s", err.msg);
        } else {
            for (int j = k + 1; j <= i; j++)
                CHECK(render_read(r, &hist[j], buf, &err) == 0, "render_read: %s", err.msg);
        }
        held[i % RING] = i;
        got[i] = malloc(image_bytes(&wd));
        memcpy(got[i], buf, image_bytes(&wd));
        long px = 0;
        for (int b = 0; b < hist[i].n; b++)
            px += (long)(hist[i].box[b].x1 - hist[i].box[b].x0) *
                  (hist[i].box[b].y1 - hist[i].box[b].y0);
        if (i > 0 && px < 0.04 * w * h)
            cheap++;
    }
    unsigned char *whole = malloc(image_bytes(&wd));
    int differ = 0;
    for (int i = 0; i < FRAMES; i++) {
        struct render_damage d;
        CHECK(render_frame(r, NULL, &lists[i], &d, &err) == 0, "render_frame: %s", err.msg);
        CHECK(d.n == 1 && d.box[0].x1 == w && d.box[0].y1 == h, "no previous list: all of it");
        CHECK(render_read(r, NULL, whole, &err) == 0, "render_read: %s", err.msg);
        if (memcmp(whole, got[i], image_bytes(&wd)) != 0) {
            size_t n = 0, first = 0;
            for (size_t b = 0; b < image_bytes(&wd); b++)
                if (whole[b] != got[i][b] && !n++)
                    first = b / 4;
            if (differ++ < 3)
                fprintf(stderr, "%dx%d seed %u frame %d: %zu bytes differ, the first at x %zu, y %zu\n",
                        w, h, seed, i, n, first % (size_t)w, (size_t)h - 1 - first / (size_t)w);
        }
    }
    CHECK(differ == 0, "%dx%d seed %u: %d of %d frames differ from the whole frames", w, h,
          seed, differ, FRAMES);
    /* A big enough image, where a trail's end is a small part. */
    if (w * h >= 400000)
        CHECK(cheap >= FRAMES / 4, "%dx%d seed %u: only %d frames changed under 4%% of the image",
              w, h, seed, cheap);
    for (int i = 0; i < FRAMES; i++) {
        dlist_free(&lists[i]);
        free(got[i]);
    }
    for (int k = 0; k < RING; k++)
        free(ring[k]);
    free(whole);
    dlist_free(&base);
}

int main(void)
{
    struct ap_err err;
    struct renderer *r;
    if (render_create(&r, &err)) {
        fprintf(stderr, "render_create: %s\n", err.msg);
        return 1;
    }
    struct font *font;
    char *sub = NULL;
    CHECK(font_open("DejaVu Sans", &font, &sub, &err) == 0, "font: %s", err.msg);
    free(sub);
    static const int sizes[][2] = {{100, 100}, {257, 131}, {640, 400}, {1283, 719}, {333, 777}};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++)
        for (unsigned seed = 1; seed <= 3; seed++)
            sequence(r, font, sizes[s][0], sizes[s][1], seed * 7919u + (unsigned)s);
    /* Nothing changed: no boxes, and the image is left as it is. */
    struct dlist base, a, b;
    dlist_init(&base, 200, 150, white);
    dlist_init(&a, 200, 150, (struct rgba){0, 0, 0, 0});
    dlist_init(&b, 200, 150, (struct rgba){0, 0, 0, 0});
    struct dlist_point p[3] = {{10, 10}, {100, 80}, {190, 20}};
    dlist_polyline(&a, p, 3, blue, 2);
    dlist_polyline(&b, p, 3, blue, 2);
    struct render_damage d;
    CHECK(render_base(r, &base, &err) == 0, "render_base: %s", err.msg);
    CHECK(render_frame(r, NULL, &a, &d, &err) == 0, "render_frame: %s", err.msg);
    CHECK(render_frame(r, &a, &b, &d, &err) == 0 && d.n == 0, "an unchanged frame: %d boxes", d.n);
    /* After anything else is drawn, the next frame is drawn whole. */
    unsigned char *px = malloc(200 * 150 * 4);
    CHECK(render_dlist(r, &base, px, &err) == 0, "render_dlist: %s", err.msg);
    CHECK(render_frame(r, &a, &b, &d, &err) == 0 && d.n == 1 && d.box[0].x1 == 200 &&
              d.box[0].y1 == 150, "a frame after a figure: %d boxes", d.n);
    free(px);
    dlist_free(&a);
    dlist_free(&b);
    dlist_free(&base);
    font_close(font);
    render_destroy(r);
    return check_report("frame_damage");
}
