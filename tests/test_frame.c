/* What an animation frame holds (figure/layout/frame.c's layout_frame), and what
 * its still layer leaves to the frames, from display lists, without GL:
 *
 *   1. A timed series not started yet draws nothing: no trail, no ball
 *      (a path split where it goes out of view has pieces that start late;
 *      their balls once sat at their first point from frame 0).
 *   2. A piece (plot_series.piece) has its ball only during its own span;
 *      a whole path keeps its ball at its end after it (a ball that has
 *      landed stays where it landed).
 *   3. plot_motion: in an animation's still layer the moving panel keeps
 *      its timed series and spheres but not its backdrops, untimed series
 *      or points; a figure draws them all. Each frame gets the draw
 *      callback's backdrops and series at its time, under the trails, and
 *      its points over the balls; the callback sees the frame's time.
 *   4. Same-style polylines drawn as one by the renderer (src/render): two
 *      overlapping translucent strokes of one colour leave the overlap as
 *      dark as one stroke, never darker (checked through OSMesa).
 *   5. Over a globe every curve has a white casing: simplified with the
 *      curve (the same kept points), in the still layer and in the frames.
 *      Unsimplified, a 7500-point path's casing tripled the globe's frames.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figure/layout.h"
#include "figure/plot.h"
#include "render/render.h"
#include "simplify/rdp.h"
#include "text/font.h"

static const struct rgba red = {1, 0, 0, 1}, blue = {0, 0, 1, 1}, green = {0, 0.6f, 0, 1};

/* Items of dl of this kind and colour. */
static int count(const struct dlist *dl, enum dlist_kind kind, struct rgba c)
{
    int n = 0;
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        n += it->kind == kind && it->color.r == c.r && it->color.g == c.g &&
             it->color.b == c.b;
    }
    return n;
}

/* The index of the first item of this kind and colour, or -1. */
static long first(const struct dlist *dl, enum dlist_kind kind, struct rgba c)
{
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        if (it->kind == kind && it->color.r == c.r && it->color.g == c.g &&
            it->color.b == c.b)
            return (long)i;
    }
    return -1;
}

static double last_tau;

/* A moving panel's content: a green backdrop whose x is the time, a green
 * untimed series, and a green point. */
static void motion(const void *ctx, int panel, double t, struct plot *fr)
{
    (void)ctx;
    last_tau = t;
    double x[2] = {t, t}, y[2] = {0, 10};
    plot_backdrop(fr, panel, x, y, 2, plot_line(green, 1));
    double sx[3] = {1, 2, 3}, sy[3] = {1, 5, 1};
    plot_series(fr, panel, "moving", sx, sy, 3, plot_line(green, 1), NULL);
    plot_point(fr, panel, 5, 5, plot_marker(green, DLIST_MARKER_SQUARE, 3), NULL, NULL);
}

static int freed;
static void release(void *ctx)
{
    freed += ctx == &freed;
}

/* A plot: red path 0..10 timed 0..1 (whole), blue piece timed 2..3, one
 * panel 0..10 x 0..10; with motion when asked. */
static void build(struct plot *p, int with_motion)
{
    plot_init(p, "frames");
    int pn = plot_panel(p, "x", "y");
    p->panels.v[pn].has_lim = 1;
    p->panels.v[pn].lim[0] = p->panels.v[pn].lim[2] = 0;
    p->panels.v[pn].lim[1] = p->panels.v[pn].lim[3] = 10;
    double x[3] = {0, 2, 4}, y[3] = {0, 3, 0}, t[3] = {0, 0.5, 1};
    int a = plot_series(p, pn, "red", x, y, 3, plot_line(red, 1), NULL);
    plot_series_time(p, a, t);
    double bx[3] = {6, 7, 8}, by[3] = {0, 3, 0}, bt[3] = {2, 2.5, 3};
    int b = plot_series(p, pn, "blue", bx, by, 3, plot_line(blue, 1), NULL);
    plot_series_time(p, b, bt);
    p->series.v[b].piece = 1;
    if (with_motion) {
        double gx[2] = {0, 10}, gy[2] = {9, 9};
        plot_backdrop(p, pn, gx, gy, 2, plot_line(green, 1));
        double sx[3] = {1, 2, 3}, sy[3] = {8, 9, 8};
        plot_series(p, pn, "still-untimed", sx, sy, 3, plot_line(green, 1), NULL);
        plot_point(p, pn, 5, 5, plot_marker(green, DLIST_MARKER_SQUARE, 3), NULL, NULL);
        plot_motion(p, pn, motion, release, &freed);
    }
}

static void frame_checks(struct font *font)
{
    struct layout_opts o = {.width = 400, .height = 300, .dpi = 100, .font = font,
                         .font_pt = 10, .animated = 1};
    struct plot p;
    build(&p, 0);
    struct dlist dl;
    struct layout_report rep;
    struct ap_err err;
    CHECK(layout_figure(&p, &o, &dl, &rep, &err) == 0, "layout: %s", err.msg);
    dlist_free(&dl);
    static const struct {
        double tau;
        int red_ball, blue_ball, blue_line;
    } want[] = {
        {0, 1, 0, 0},   /* blue not started: nothing of it */
        {0.5, 1, 0, 0},
        {1.5, 1, 0, 0}, /* red over: its ball stays at its end */
        {2.5, 1, 1, 1},
        {3, 1, 1, 1},   /* the piece's last moment */
        {3.5, 1, 0, 1}, /* after its span: trail, no ball */
    };
    for (size_t i = 0; i < sizeof want / sizeof *want; i++) {
        layout_frame(&p, &rep, &o, NULL, want[i].tau, &dl);
        int rb = count(&dl, DLIST_MARKERS, red), bb = count(&dl, DLIST_MARKERS, blue);
        int bl = count(&dl, DLIST_POLYLINE, blue);
        CHECK(rb == want[i].red_ball && bb == want[i].blue_ball && bl == want[i].blue_line,
              "t = %g: red balls %d (want %d), blue balls %d (want %d), blue trails %d "
              "(want %d)", want[i].tau, rb, want[i].red_ball, bb, want[i].blue_ball, bl,
              want[i].blue_line);
        dlist_free(&dl);
    }
    layout_report_free(&rep);
    plot_free(&p);

    /* 3: motion. */
    build(&p, 1);
    o.animated = 0;
    CHECK(layout_figure(&p, &o, &dl, &rep, &err) == 0, "figure layout: %s", err.msg);
    CHECK(count(&dl, DLIST_POLYLINE, green) == 2 && count(&dl, DLIST_MARKERS, green) == 1,
          "a figure draws the moving panel's backdrop, untimed series and point (%d lines, "
          "%d markers)", count(&dl, DLIST_POLYLINE, green), count(&dl, DLIST_MARKERS, green));
    dlist_free(&dl);
    layout_report_free(&rep);
    o.animated = 1;
    CHECK(layout_figure(&p, &o, &dl, &rep, &err) == 0, "animation layout: %s", err.msg);
    CHECK(count(&dl, DLIST_POLYLINE, green) == 0 && count(&dl, DLIST_MARKERS, green) == 0,
          "the still layer leaves them to the frames (%d lines, %d markers)",
          count(&dl, DLIST_POLYLINE, green), count(&dl, DLIST_MARKERS, green));
    CHECK(count(&dl, DLIST_POLYLINE, red) == 1 && count(&dl, DLIST_POLYLINE, blue) == 1,
          "the still layer keeps the timed series, faint");
    dlist_free(&dl);
    layout_frame(&p, &rep, &o, NULL, 2.5, &dl);
    long line = first(&dl, DLIST_POLYLINE, green), trail = first(&dl, DLIST_POLYLINE, red);
    long mark = first(&dl, DLIST_MARKERS, green), ball = first(&dl, DLIST_MARKERS, red);
    CHECK(last_tau == 2.5, "the motion callback sees the frame's time (%g)", last_tau);
    CHECK(count(&dl, DLIST_POLYLINE, green) == 2 && count(&dl, DLIST_MARKERS, green) == 1,
          "the frame draws the callback's backdrop and series (%d) and point (%d)",
          count(&dl, DLIST_POLYLINE, green), count(&dl, DLIST_MARKERS, green));
    CHECK(line >= 0 && trail > line && ball >= 0 && mark > ball,
          "lines under the trails (%ld < %ld), points over the balls (%ld > %ld)", line, trail,
          mark, ball);
    /* The backdrop's x is the time: 2.5 of 0..10 across the plot. */
    const struct layout_panel *f = &rep.panels.v[0];
    double want_x = f->left + 0.25 * (f->right - f->left);
    CHECK(line >= 0 && fabs(dl.items.v[line].pts[0].x - want_x) < 1e-9,
          "the moving backdrop at x = %.3f px, expected %.3f", line >= 0 ?
          dl.items.v[line].pts[0].x : NAN, want_x);
    dlist_free(&dl);
    layout_report_free(&rep);
    plot_free(&p);
    CHECK(freed == 1, "plot_free releases the motion's context once (%d)", freed);
}

/* Every polyline of dl: at most max_n points, and a casing (white, the
 * item right before a curve) with its curve's points. */
static void casings_simplified(const struct dlist *dl, size_t max_n, const char *what)
{
    int casings = 0;
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        if (it->kind != DLIST_POLYLINE)
            continue;
        CHECK(it->n <= max_n, "%s: a polyline of %zu points after RDP (a colour %.2f %.2f "
              "%.2f), want at most %zu", what, it->n, it->color.r, it->color.g, it->color.b,
              max_n);
        const struct dlist_item *next = i + 1 < dl->items.n ? it + 1 : NULL;
        if (it->color.r == 1 && it->color.g == 1 && it->color.b == 1 && next &&
            next->kind == DLIST_POLYLINE) {
            casings++;
            CHECK(next->n == it->n && memcmp(next->pts, it->pts, it->n * sizeof *it->pts) == 0,
                  "%s: the casing keeps %zu points, its curve %zu", what, it->n, next->n);
        }
    }
    CHECK(casings >= 1, "%s: no casing under the curve over the globe", what);
}

/* 5: a smooth 7500-point timed path over a sphere. */
static void globe_casing(struct font *font)
{
    enum { N = 7500 };
    struct plot p;
    plot_init(&p, "casing");
    int pn = plot_panel(&p, "u", "v");
    p.panels.v[pn].has_lim = 1;
    p.panels.v[pn].lim[0] = p.panels.v[pn].lim[2] = -1;
    p.panels.v[pn].lim[1] = p.panels.v[pn].lim[3] = 1;
    plot_sphere(&p, pn, 3, 0.8, (struct rgba){0.7f, 0.8f, 0.9f, 1});
    static double x[N], y[N], t[N];
    for (int i = 0; i < N; i++) {
        t[i] = i / (double)(N - 1);
        x[i] = -0.8 + 1.6 * t[i];
        y[i] = 0.5 * sin(3 * t[i]);
    }
    int s = plot_series(&p, pn, "path", x, y, N, plot_line(blue, 1.5), NULL);
    plot_series_time(&p, s, t);
    struct layout_opts o = {.width = 400, .height = 400, .dpi = 100, .font = font,
                            .font_pt = 10};
    for (o.animated = 0; o.animated <= 1; o.animated++) {
        struct dlist dl;
        struct layout_report rep;
        struct ap_err err;
        CHECK(layout_figure(&p, &o, &dl, &rep, &err) == 0, "layout: %s", err.msg);
        rdp_dlist(&dl, 0.25, &rep);
        casings_simplified(&dl, 200, o.animated ? "the still layer" : "the figure");
        dlist_free(&dl);
        if (o.animated) {
            struct layout_trails tr;
            layout_trails_map(&p, &rep, &tr);
            rdp_trails(&tr, 0.25);
            for (int k = 1; k <= 3; k++) {
                layout_frame(&p, &rep, &o, &tr, k / 3.0, &dl);
                rdp_dlist(&dl, 0.25, NULL);
                casings_simplified(&dl, 200, "a frame");
                dlist_free(&dl);
            }
            layout_trails_free(&tr);
        }
        layout_report_free(&rep);
    }
    plot_free(&p);
}

/* 4: two overlapping strokes of one translucent colour. */
static void merged_strokes(void)
{
    struct ap_err err;
    struct renderer *r;
    if (render_create(&r, &err)) {
        CHECK(0, "render_create: %s", err.msg);
        return;
    }
    enum { W = 200, H = 100 };
    struct dlist dl;
    dlist_init(&dl, W, H, (struct rgba){1, 1, 1, 1});
    struct rgba half = {0, 0, 0, 0.5f};
    struct dlist_point a[3] = {{20, 50}, {100, 50}, {180, 50}};
    struct dlist_point b[3] = {{100, 10}, {100, 50}, {100, 90}};
    dlist_polyline(&dl, a, 3, half, 10);
    dlist_polyline(&dl, b, 3, half, 10);
    unsigned char *px = malloc((size_t)W * H * 4);
    CHECK(render_dlist(r, &dl, px, &err) == 0, "render: %s", err.msg);
    /* Rows come bottom first. */
    int cross = px[((size_t)(H - 1 - 50) * W + 100) * 4];
    int one = px[((size_t)(H - 1 - 50) * W + 40) * 4];
    CHECK(abs(cross - one) <= 1 && abs(one - 128) <= 2,
          "the crossing of two strokes of one colour is as dark as one (%d vs %d; 128 "
          "expected, 64 if drawn twice)", cross, one);
    printf("merged strokes: one stroke %d, crossing %d\n", one, cross);
    free(px);
    dlist_free(&dl);
    render_destroy(r);
}

int main(void)
{
    struct font *font;
    char *sub = NULL;
    struct ap_err err;
    CHECK(font_open("DejaVu Sans", &font, &sub, &err) == 0, "font: %s", err.msg);
    free(sub);
    frame_checks(font);
    globe_casing(font);
    font_close(font);
    merged_strokes();
    return check_report("test_frame");
}
