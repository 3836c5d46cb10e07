/* Renderer test: draw a display list with every primitive kind straight
 * through OSMesa and check the pixels: markers of all five shapes centred
 * where asked, dashes with gaps at the pattern's period, a translucent fill
 * blended to the expected value, round caps, text (horizontal and
 * vertical) whose ink lies where the layout said, and a lit sphere whose
 * limb is the circle it should be. Writes the image to
 * $TEST_OUT (if set) for a person to look at. */
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "figure/dlist.h"
#include "png/pngwrite.h"
#include "render/render.h"
#include "text/font.h"

#define W 640
#define H 400

static unsigned char *rgb;

/* The renderer returns RGBA rows bottom first, as OpenGL reads them. */
static int at(int x, int y, int c)
{
    return rgb[((size_t)(H - 1 - y) * W + (size_t)x) * 4 + (size_t)c];
}

/* Darkness of a pixel against white, 0..1 (mean of channels). */
static double ink(int x, int y)
{
    return 1.0 - (at(x, y, 0) + at(x, y, 1) + at(x, y, 2)) / (3.0 * 255.0);
}

static void centroid(int x0, int y0, int x1, int y1, double *cx, double *cy, double *area)
{
    double sx = 0, sy = 0, sw = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            double a = ink(x, y);
            sx += a * (x + 0.5);
            sy += a * (y + 0.5);
            sw += a;
        }
    *cx = sx / sw;
    *cy = sy / sw;
    *area = sw;
}

/* A lit sphere seen from 3 radii with tan(half fov) = 0.5 at 100 px a view
 * unit: its limb has radius 100 / (sqrt 8 * 0.5) = 70.71 px. The disc holds
 * pi r^2 of coverage, nothing past the limb, full cover inside it, and the
 * sun (upper left, towards the viewer) lights that side. */
static void check_sphere(struct renderer *r)
{
    struct dlist dl;
    struct rgba white = {1, 1, 1, 1}, grey = {0.5f, 0.5f, 0.5f, 1};
    dlist_init(&dl, W, H, white);
    struct dlist_point c = {320.3, 200.6};
    dlist_sphere(&dl, c, 100, 3, 0.5, grey);
    struct ap_err err;
    CHECK(render_dlist(r, &dl, rgb, &err) == 0, "render sphere: %s", err.msg);
    double radius = 100 / (sqrt(8) * 0.5), cover = 0;
    int outside = 0, inside = 1;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double d = hypot(x + 0.5 - c.x, y + 0.5 - c.y);
            int bg = at(x, y, 0) == 255 && at(x, y, 1) == 255 && at(x, y, 2) == 255;
            if (d > radius + 1)
                outside += !bg;
            if (d < radius - 1)
                inside &= !bg;
            cover += !bg; /* painted pixels: the disc's area within its edge */
        }
    CHECK(outside == 0, "sphere: %d pixels painted past the limb", outside);
    CHECK(inside, "sphere: every pixel inside the limb painted");
    CHECK(fabs(cover - M_PI * radius * radius) < 2 * M_PI * radius,
          "sphere: %.0f px painted, disc %.0f", cover, M_PI * radius * radius);
    int lit = at((int)(c.x - 0.5 * radius), (int)(c.y - 0.5 * radius), 0);
    int dark = at((int)(c.x + 0.5 * radius), (int)(c.y + 0.5 * radius), 0);
    CHECK(lit > dark + 30, "sphere: the sunlit side (%d) brighter than the far one (%d)", lit,
          dark);
    dlist_free(&dl);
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
    CHECK(sub == NULL, "DejaVu Sans is installed (got %s)", sub ? sub : "");

    struct dlist dl;
    struct rgba white = {1, 1, 1, 1}, black = {0, 0, 0, 1};
    dlist_init(&dl, W, H, white);
    /* Five markers, radius 10 px, centres at fractional positions. */
    double mx[5] = {60.3, 160.5, 260.7, 360.25, 460.9}, my = 60.4;
    for (int k = 0; k < 5; k++) {
        struct dlist_point c = {mx[k], my};
        dlist_markers(&dl, &c, 1, (enum dlist_marker)k, 10, black, white, 0);
    }
    /* A dashed line: 4 px wide, 10 on, 10 off, from x = 40 to 600 at y = 150. */
    struct dlist_point dash[2] = {{40, 150}, {600, 150}};
    struct dlist_item *it = dlist_polyline(&dl, dash, 2, black, 4);
    it->u.line.dash_on = 10;
    it->u.line.dash_off = 10;
    /* A solid line with round caps, 8 px wide, ending at x = 300. */
    struct dlist_point solid[3] = {{40, 200}, {200, 200}, {300, 200}};
    dlist_polyline(&dl, solid, 3, black, 8);
    /* A 50% black square fill. */
    struct dlist_point sq[4] = {{400, 180}, {560, 180}, {560, 260}, {400, 260}};
    dlist_fill(&dl, sq, 4, (struct rgba){0, 0, 0, 0.5f});
    /* Text. */
    dlist_text(&dl, font, 24, "Height y (m) θ = 42°, v₀², Δt", 40, 320, 0, black);
    dlist_text(&dl, font, 20, "vertical", 610, 380, 1, black);
    /* Clipping: a line clipped to x < 100. */
    struct dlist_point cl[2] = {{40, 360}, {300, 360}};
    dlist_clip(dlist_polyline(&dl, cl, 2, black, 6), (struct dlist_rect){0, 0, 100, H});

    rgb = malloc((size_t)W * H * 4);
    CHECK(render_dlist(r, &dl, rgb, &err) == 0, "render: %s", err.msg);

    for (int k = 0; k < 5; k++) {
        double cx, cy, area;
        centroid((int)mx[k] - 20, (int)my - 20, (int)mx[k] + 20, (int)my + 20, &cx, &cy, &area);
        /* The triangle and star are not symmetric top to bottom: their area
         * centroid is at the centre for the triangle (by construction) and
         * near it for the star. */
        double tol = 0.6;
        CHECK(fabs(cx - mx[k]) < tol && fabs(cy - my) < (k >= 3 ? 1.5 : tol),
              "marker %d centred at (%.2f, %.2f), asked (%.2f, %.2f)", k, cx, cy, mx[k], my);
        CHECK(area > 80 && area < 500, "marker %d area %.1f px", k, area);
    }
    double circle_area, cx, cy;
    centroid(40, 40, 80, 80, &cx, &cy, &circle_area);
    CHECK(fabs(circle_area - M_PI * 100) < 3, "circle area %.2f vs %.2f", circle_area,
          M_PI * 100);

    /* Dashes: on at 45, 85; off at 55, 95 (pattern starts at x = 40). */
    CHECK(ink(45, 150) > 0.95 && ink(85, 150) > 0.95, "dash on");
    CHECK(ink(55, 150) < 0.05 && ink(95, 150) < 0.05, "dash off");
    CHECK(ink(45, 146) < 0.05 && ink(45, 153) < 0.05, "dash is 4 px thick");

    /* Round cap: 4 px past the end the line is gone, 2 px past on-axis it is there. */
    CHECK(ink(301, 200) > 0.9 && ink(305, 200) < 0.05, "round cap at the end");
    CHECK(ink(302, 196) < 0.6, "the cap is round, not square");
    CHECK(ink(200, 200) > 0.99 && ink(200, 196) > 0.99 && ink(200, 204) < 0.01, "joint solid");

    /* Fill at 50%: 127 or 128 inside, white outside, edge in between. */
    CHECK(abs(at(480, 220, 0) - 128) <= 1, "fill value %d", at(480, 220, 0));
    CHECK(at(398, 220, 0) == 255 && at(562, 220, 0) == 255, "fill stays inside");

    /* Text ink: inside its line box, none outside it. */
    double tink = 0, stray = 0;
    for (int y = 280; y < 345; y++)
        for (int x = 30; x < 560; x++) {
            double a = ink(x, y);
            if (y >= 294 && y <= 328 && x >= 40)
                tink += a;
            else
                stray += a;
        }
    CHECK(tink > 500 && stray < 1, "text ink %.0f inside, %.1f outside", tink, stray);
    /* Vertical text runs upward from (610, 380): ink left of x = 612 and
     * above y = 380, none below. */
    double vink = 0, vbelow = 0;
    for (int y = 250; y < 400; y++)
        for (int x = 590; x < 615; x++)
            *(y < 381 ? &vink : &vbelow) += ink(x, y);
    CHECK(vink > 100 && vbelow < 0.5, "vertical text ink %.0f, below start %.1f", vink, vbelow);

    /* Clipped line: drawn before x = 100, nothing after. */
    CHECK(ink(90, 360) > 0.99 && ink(101, 360) < 0.01, "clip at x = 100");

    check_sphere(r);

    const char *out = getenv("TEST_OUT");
    if (out) {
        struct pngwrite_meta meta = {100, "apogee test", "test_render", 6, NULL};
        struct pngwrite_pixels pxs = {rgb, W, H, 4, 1};
        unlink(out);
        CHECK(pngwrite_file(AT_FDCWD, out, out, &pxs, &meta, &err) == 0, "png: %s", err.msg);
    }
    free(rgb);
    dlist_free(&dl);
    font_close(font);
    render_destroy(r);
    return check_report("test_render");
}
