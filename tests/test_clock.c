/* An animation's clock (issue 14), from the command line's frames.
 *
 * For each animation below the frames' times are worked out here from the
 * keys (frames: evenly over the flight; duration: frames = round(D fps),
 * evenly; speed: every speed / fps seconds, the last frame at the landing)
 * and each frame's clock box is drawn here through the renderer: a white
 * box the size of the widest reading (at the end of the flight) in the top
 * left corner of the clock's panel, 0.4 em in, the text 0.3 em inside it,
 * "t = %.Nf s" with N decimals fixed per animation below (not computed
 * from the formula under test). Each frame's box region must be pixel
 * for pixel what is drawn here. The axis range puts the faint path and
 * the trail under the box, so a box of another size shows.
 *
 * clock = off: the frames' pixels differ from clock = on's only inside
 * that box, and the box region holds the path only (no text ink).
 * Also: a 64 x 64 animation with its clock renders; speed with frames
 * uses frames.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "figure/dlist.h"
#include "image.h"
#include "render/render.h"
#include "text/font.h"

enum pace { BY_FRAMES, BY_DURATION, BY_SPEED };

static const struct anim {
    const char *name;
    int task, width, height;
    enum pace pace;
    double value, fps; /* frames, duration (s) or speed, and fps */
    int decimals;      /* the clock's, as the issue gives them */
    const char *extra; /* more keys */
    int panel;         /* the clock's panel: the main one (0) unless given; -1 any (the
                        * main panel has no free corner: another one's) */
} anims[] = {
    /* speed = 1 at 30 fps: a step of 1/30 s, 2 decimals; T = 1.5 s: 46 frames. */
    {"speed30", 2, 480, 300, BY_SPEED, 1, 30, 2, "ylim = 0, 1.05\n", 0},
    /* 200 fps: a step of 0.005 s, 3 decimals; 301 frames, all readings differ. */
    {"speed200", 2, 480, 300, BY_SPEED, 1, 200, 3, "ylim = 0, 1.05\n", 0},
    /* 0.1 / 10 = a step of 0.01 s exactly: 2 decimals (not 3). */
    {"speed_step001", 2, 480, 300, BY_SPEED, 0.1, 10, 2, "ylim = 0, 1.05\n", 0},
    /* Task 8 at speed 2, 1 fps: t = 0, 2, 4, 6 and the landing at 7.897 s;
     * a step of 2 s: 0 decimals. */
    {"speed2_bounce", 8, 480, 300, BY_SPEED, 2, 1, 0, "", 0},
    /* 7 frames over 1.5 s: a step of 0.25 s, 1 decimal. */
    {"frames7", 2, 480, 300, BY_FRAMES, 7, 30, 1, "ylim = 0, 1.05\n", 0},
    /* 120 frames: a step of 0.0126 s, 2 decimals. */
    {"frames120", 2, 640, 400, BY_FRAMES, 120, 30, 2, "ylim = 0, 1.05\n", 0},
    /* One frame: no step, 2 decimals; it shows the end. */
    {"frames1", 2, 480, 300, BY_FRAMES, 1, 30, 2, "ylim = 0, 1.05\n", 0},
    /* duration 1 s at 10 fps: 10 frames, a step of T / 9 = 0.167 s, 1 decimal. */
    {"duration1", 2, 480, 300, BY_DURATION, 1, 10, 1, "ylim = 0, 1.05\n", 0},
    /* speed with frames: frames wins (12 frames, step T / 11 = 0.136 s, 1 decimal). */
    {"speed_frames", 2, 480, 300, BY_FRAMES, 12, 30, 1, "speed = 0.01\nylim = 0, 1.05\n", 0},
    /* Task 11: the clock in the globe panel's corner (panel 0); 5 frames
     * over T, a step of more than 1 s: 0 decimals. "t = 0 s" is narrower
     * than "t = 750 s": a box sized to the reading shows the globe. */
    {"planet", 11, 1600, 1000, BY_FRAMES, 5, 30, 0, "", 0},
    /* At 800x500 the globe panel is too small for the box: not there
     * (the altitude panel's corners hold the path, the map's one is free). */
    {"planet_small", 11, 800, 500, BY_FRAMES, 5, 30, 0, "", -1},
    /* Task 8 in a paper's column (85 x 60 mm at 300 dpi): the path starts
     * in the top-left corner, so the clock takes another. */
    {"bounce_column", 8, 1004, 709, BY_FRAMES, 6, 30, 0, "dpi = 300\n", 0},
    /* Task 9 (five panels): a free corner of one of them; 9 frames over
     * the free path's 2.22 s, a step of 0.28 s: 1 decimal. */
    {"drag", 9, 800, 500, BY_FRAMES, 9, 30, 1, "", -1},
};

static const struct rgba white = {1, 1, 1, 1}, ink = {0.13f, 0.13f, 0.13f, 1};

static char dir[] = "/tmp/apogee-clock-XXXXXX";

static int write_scene(const char *path, int clock)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (size_t i = 0; i < sizeof anims / sizeof *anims; i++) {
        const struct anim *a = &anims[i];
        fprintf(f, "[animation %s]\ntask = %d\nwidth = %d\nheight = %d\nfps = %g\n%s", a->name,
                a->task, a->width, a->height, a->fps, a->extra);
        if (a->pace == BY_FRAMES)
            fprintf(f, "frames = %d\n", (int)a->value);
        else if (a->pace == BY_DURATION)
            fprintf(f, "duration = %g\n", a->value);
        else
            fprintf(f, "speed = %g\n", a->value);
        if (!clock)
            fprintf(f, "clock = off\n");
        fprintf(f, "\n");
    }
    fprintf(f, "[animation tiny]\ntask = 8\nwidth = 64\nheight = 64\ndpi = 64\nframes = 3\n");
    return fclose(f);
}

/* The end of the flight from the item's quantities. */
static double flight_end(const cJSON *item, int task)
{
    if (task == 9) /* the free path lands last */
        return fmax(item_quantity(item, "T_drag"), item_quantity(item, "T_free"));
    return task == 8 ? item_quantity(item, "t_end") : item_quantity(item, "T");
}

/* The frame count and frame k's time, worked out from the keys. */
static int frame_count_for(const struct anim *a, double t_end)
{
    if (a->pace == BY_FRAMES)
        return (int)a->value;
    if (a->pace == BY_DURATION) {
        int n = (int)lround(a->value * a->fps);
        return n < 1 ? 1 : n;
    }
    return (int)floor(t_end * a->fps / a->value + 1e-9) + 1;
}

static double frame_t(const struct anim *a, double t_end, int n, int k)
{
    if (k == n - 1)
        return t_end;
    if (a->pace == BY_SPEED)
        return k * a->value / a->fps;
    return t_end * k / (n - 1);
}

static int files_in(const char *d)
{
    char p[4500];
    struct stat st;
    int n = 0;
    for (;; n++) {
        snprintf(p, sizeof p, "%s/frame_%05d.png", d, n);
        if (stat(p, &st))
            return n;
    }
}

struct box {
    int x0, y0, x1, y1; /* pixels [x0, x1) x [y0, y1) the box covers fully */
    double bx0, by0;    /* its corner, px */
};

/* The clock's box as summary.json gives it (clock.box_px), checked: in
 * the given panel, in one of its corners 0.4 em in, as wide as the widest
 * reading and 0.3 em of padding. *where gets the corner's name. */
static int clock_box(const cJSON *item, int panel, struct font *font, double em,
                     const char *widest, struct box *b, double *x1, double *y1,
                     const char **where)
{
    const cJSON *c = cJSON_GetObjectItem(item, "clock");
    const cJSON *bp = c ? cJSON_GetObjectItem(c, "box_px") : NULL;
    const cJSON *pn = c ? cJSON_GetObjectItem(c, "panel") : NULL;
    if (!cJSON_IsArray(bp) || cJSON_GetArraySize(bp) != 4 || !cJSON_IsNumber(pn))
        return -1;
    if (panel < 0) /* any panel with a free corner */
        panel = pn->valueint;
    double v[4];
    for (int i = 0; i < 4; i++)
        v[i] = cJSON_GetArrayItem(bp, i)->valuedouble;
    const cJSON *pp = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(item, "panels"),
                                                             panel),
                                          "plot_px");
    double l = cJSON_GetArrayItem(pp, 0)->valuedouble, t = cJSON_GetArrayItem(pp, 1)->valuedouble,
           r = cJSON_GetArrayItem(pp, 2)->valuedouble, bo = cJSON_GetArrayItem(pp, 3)->valuedouble;
    int asc, desc;
    font_metrics(font, em, &asc, &desc);
    double w = font_width(font, em, widest) + 0.6 * em, h = asc + desc + 0.6 * em;
    int left = fabs(v[0] - (l + 0.4 * em)) < 1e-6, right = fabs(v[2] - (r - 0.4 * em)) < 1e-6;
    int top = fabs(v[1] - (t + 0.4 * em)) < 1e-6, bottom = fabs(v[3] - (bo - 0.4 * em)) < 1e-6;
    CHECK(pn->valueint == panel, "the clock is in panel %d, want %d", pn->valueint, panel);
    CHECK((left || right) && (top || bottom),
          "the clock's box (%.2f, %.2f, %.2f, %.2f) is in no corner of (%g, %g, %g, %g)", v[0],
          v[1], v[2], v[3], l, t, r, bo);
    CHECK(fabs(v[2] - v[0] - w) < 1e-6 && fabs(v[3] - v[1] - h) < 1e-6,
          "the clock's box is %.3f x %.3f, want %.3f x %.3f for \"%s\"", v[2] - v[0],
          v[3] - v[1], w, h, widest);
    *where = top ? (left ? "top left" : "top right") : (left ? "bottom left" : "bottom right");
    *b = (struct box){(int)ceil(v[0]), (int)ceil(v[1]), (int)floor(v[2]), (int)floor(v[3]),
                      v[0], v[1]};
    *x1 = v[2];
    *y1 = v[3];
    return pn->valueint == panel ? 0 : -1;
}

/* Draw the clock reading text in box b over white into rgba (w x h, bottom
 * row first). */
static int draw_clock(struct renderer *r, struct font *font, double em, int w, int h,
                      const struct box *b, double bx1, double by1, const char *text,
                      unsigned char *rgba)
{
    struct dlist dl;
    dlist_init(&dl, w, h, white);
    dlist_rect(&dl, (struct dlist_rect){b->bx0, b->by0, bx1, by1}, white);
    int asc, desc;
    font_metrics(font, em, &asc, &desc);
    double pad = 0.3 * em;
    dlist_text(&dl, font, em, text, (int)lround(b->bx0 + pad), (int)lround(b->by0 + pad + asc), 0,
            ink);
    struct ap_err err;
    int rc = render_dlist(r, &dl, rgba, &err);
    if (rc)
        fprintf(stderr, "render: %s\n", err.msg);
    dlist_free(&dl);
    return rc;
}

/* Pixels of box b where im and the drawn rgba differ. */
static int box_diff(const struct image *im, const unsigned char *rgba, const struct box *b)
{
    int n = 0;
    for (int y = b->y0; y < b->y1; y++)
        for (int x = b->x0; x < b->x1; x++) {
            const unsigned char *q = rgba + ((size_t)(im->height - 1 - y) * im->width + x) * 4;
            for (int c = 0; c < 3; c++)
                if (px(im, x, y, c) != q[c]) {
                    n++;
                    break;
                }
        }
    return n;
}

/* Text-dark pixels (all channels under 100) of im in b. */
static int dark_in_box(const struct image *im, const struct box *b)
{
    int n = 0;
    for (int y = b->y0; y < b->y1; y++)
        for (int x = b->x0; x < b->x1; x++)
            n += px(im, x, y, 0) < 100 && px(im, x, y, 1) < 100 && px(im, x, y, 2) < 100;
    return n;
}

/* Pixels where a and b differ outside box b (grown by 1 px). */
static int diff_outside(const struct image *a, const struct image *b, const struct box *bx)
{
    int n = 0;
    for (int y = 0; y < a->height; y++)
        for (int x = 0; x < a->width; x++) {
            if (x >= bx->x0 - 1 && x <= bx->x1 && y >= bx->y0 - 1 && y <= bx->y1)
                continue;
            n += memcmp(&a->rgb[((size_t)y * a->width + x) * 3],
                        &b->rgb[((size_t)y * b->width + x) * 3], 3) != 0;
        }
    return n;
}

/* Non-white pixels of im in b: what the box hides when it is there. */
/* Pixels of a colour (a curve, its faint path, a marker: not white, grey
 * or black) in box b. */
static int coloured_in_box(const struct image *im, const struct box *b)
{
    int n = 0;
    for (int y = b->y0; y < b->y1; y++)
        for (int x = b->x0; x < b->x1; x++) {
            int r = px(im, x, y, 0), g = px(im, x, y, 1), bl = px(im, x, y, 2);
            int hi = r > g ? (r > bl ? r : bl) : (g > bl ? g : bl);
            int lo = r < g ? (r < bl ? r : bl) : (g < bl ? g : bl);
            n += hi - lo > 12;
        }
    return n;
}

/* An item's panels and legends as a string, to tell whether clock = off
 * laid the figure out as clock = on did. */
static char *layout_of(const cJSON *item)
{
    const cJSON *p = item ? cJSON_GetObjectItem(item, "panels") : NULL;
    return p ? cJSON_PrintUnformatted(p) : NULL;
}

static void check_anim(struct renderer *r, struct font *font, const cJSON *sum_on,
                       const cJSON *sum_off, const struct anim *a)
{
    const cJSON *item = summary_item(sum_on, a->name);
    char *lay_on = layout_of(item), *lay_off = layout_of(summary_item(sum_off, a->name));
    /* Without the clock the legend may take its corner (layout keeps
     * the clock's corner free): then the frames differ elsewhere too. */
    int same_layout = lay_on && lay_off && strcmp(lay_on, lay_off) == 0;
    free(lay_on);
    free(lay_off);
    if (!same_layout)
        printf("%s: clock = off lays the figure out otherwise (the legend moves): its frames "
               "are compared in the box only\n", a->name);
    CHECK(item != NULL, "%s: in summary.json", a->name);
    if (!item)
        return;
    double t_end = flight_end(item, a->task);
    int n = frame_count_for(a, t_end);
    char on_dir[4400], off_dir[4400], path[4500];
    snprintf(on_dir, sizeof on_dir, "%s/on/clock/%s", dir, a->name);
    snprintf(off_dir, sizeof off_dir, "%s/off/clock/%s", dir, a->name);
    int got = files_in(on_dir);
    CHECK(got == n, "%s: %d frames, want %d (t_end %.6g s)", a->name, got, n, t_end);
    const cJSON *fr = cJSON_GetObjectItem(item, "frames");
    CHECK(fr && fr->valueint == n, "%s: summary.json frames %d, want %d", a->name,
          fr ? fr->valueint : -1, n);
    if (got != n)
        return;
    /* The clock's panel: the globe (panel 0) for task 11 where it fits,
     * else the main panel. */
    double em = cJSON_GetObjectItem(item, "font_px")->valuedouble;
    char widest[64], text[64], prev_text[64] = "";
    snprintf(widest, sizeof widest, "t = %.*f s", a->decimals, t_end);
    struct box b;
    double bx1, by1;
    const char *corner = "";
    if (clock_box(item, a->panel, font, em, widest, &b, &bx1, &by1, &corner)) {
        CHECK(0, "%s: summary.json has no clock in panel %d", a->name, a->panel);
        return;
    }
    int w = cJSON_GetArrayItem(cJSON_GetObjectItem(item, "size_px"), 0)->valueint;
    int h = cJSON_GetArrayItem(cJSON_GetObjectItem(item, "size_px"), 1)->valueint;
    unsigned char *rgba = malloc((size_t)w * h * 4);
    struct image prev = {0, 0, NULL};
    int bad = 0, hidden = 0, same_bad = 0, changed = 0;
    for (int k = 0; k < n; k++) {
        double t = frame_t(a, t_end, n, k);
        snprintf(text, sizeof text, "t = %.*f s", a->decimals, t);
        struct image on, off;
        snprintf(path, sizeof path, "%s/frame_%05d.png", on_dir, k);
        int ok = image_load(path, &on) == 0;
        snprintf(path, sizeof path, "%s/frame_%05d.png", off_dir, k);
        ok = (image_load(path, &off) == 0) && ok;
        CHECK(ok && on.width == w && on.height == h, "%s frame %d: decodes at %dx%d", a->name,
              k, w, h);
        if (!ok)
            return;
        if (draw_clock(r, font, em, w, h, &b, bx1, by1, text, rgba) == 0) {
            int d = box_diff(&on, rgba, &b);
            if (d && bad++ < 5)
                CHECK(0, "%s frame %d (t = %.6f s): the clock box differs from \"%s\" drawn "
                      "here in %d px", a->name, k, t, text, d);
        }
        /* clock = off: the same frame but inside the box; no text there. */
        if (same_layout) {
            int out = diff_outside(&on, &off, &b);
            CHECK(out == 0, "%s frame %d: clock = on and off differ in %d px outside the box",
                  a->name, k, out);
        }
        /* Task 2's corner holds only the faint path and the trail (no
         * dark ink) when the legend stays where it is. */
        if (a->task == 2 && same_layout)
            CHECK(dark_in_box(&off, &b) == 0, "%s frame %d: clock = off has text in the corner",
                  a->name, k);
        CHECK(box_diff(&off, rgba, &b) > 0, "%s frame %d: clock = off shows the clock",
              a->name, k);
        /* Tasks 2 and 8 have a corner free of the path: the clock takes
         * one, so it hides nothing of the motion. */
        hidden += coloured_in_box(&off, &b) > 0;
        /* Equal readings: equal boxes; other readings: other pixels. */
        if (prev.rgb) {
            int differs = 0;
            for (int y = b.y0; y < b.y1 && !differs; y++)
                differs = memcmp(&prev.rgb[((size_t)y * w + b.x0) * 3],
                              &on.rgb[((size_t)y * w + b.x0) * 3], (size_t)(b.x1 - b.x0) * 3);
            int equal_text = strcmp(prev_text, text) == 0;
            if (equal_text == differs && same_bad++ < 3)
                CHECK(0, "%s frames %d, %d: readings \"%s\", \"%s\" but the boxes are %s",
                      a->name, k - 1, k, prev_text, text, differs ? "different" : "the same");
            changed += !equal_text;
        }
        image_free(&prev);
        prev = on;
        image_free(&off);
        snprintf(prev_text, sizeof prev_text, "%s", text);
    }
    CHECK(bad == 0, "%s: %d of %d frames' clock boxes differ", a->name, bad, n);
    if (same_layout && (a->task == 2 || a->task == 8))
        CHECK(hidden == 0, "%s: the clock's box (%s) covers a curve in %d of %d frames",
              a->name, corner, hidden, n);
    int in_panel = cJSON_GetObjectItem(cJSON_GetObjectItem(item, "clock"), "panel")->valueint;
    if (strcmp(a->name, "planet_small") == 0)
        CHECK(in_panel != 0, "%s: the clock in the globe's panel, too small for it", a->name);
    if (strcmp(a->name, "bounce_column") == 0)
        CHECK(strcmp(corner, "top left") != 0, "%s: the clock in the top left, over the path's "
              "start", a->name);
    char first[64];
    snprintf(first, sizeof first, "t = %.*f s", a->decimals, frame_t(a, t_end, n, 0));
    printf("%s: %d frames, %d reading changes, clock \"%s\" .. \"%s\" in the %s corner of "
           "panel %d\n", a->name, n, changed, first, widest, corner, in_panel);
    image_free(&prev);
    free(rgba);
}

int main(void)
{
    char scene[4400], args[9000];
    CHECK(mkdtemp(dir) != NULL, "a temp folder");
    snprintf(scene, sizeof scene, "%s/on/clock.ini", dir);
    snprintf(args, sizeof args, "mkdir -p '%s/on' '%s/off'", dir, dir);
    CHECK(system(args) == 0, "mkdir");
    CHECK(write_scene(scene, 1) == 0, "write the scene");
    snprintf(args, sizeof args, "-q -o '%s/on' '%s'", dir, scene);
    CHECK(run_apogee(args) == 0, "render clock = on (includes a 64x64 animation)");
    snprintf(scene, sizeof scene, "%s/off/clock.ini", dir);
    CHECK(write_scene(scene, 0) == 0, "write the scene");
    snprintf(args, sizeof args, "-q -o '%s/off' '%s'", dir, scene);
    CHECK(run_apogee(args) == 0, "render clock = off");
    snprintf(scene, sizeof scene, "%s/on/clock/tiny", dir);
    CHECK(files_in(scene) == 3, "the 64x64 animation has its 3 frames");

    struct renderer *r;
    struct ap_err err;
    if (render_create(&r, &err)) {
        CHECK(0, "render_create: %s", err.msg);
        return check_report("clock");
    }
    struct font *font;
    char *sub = NULL;
    CHECK(font_open("DejaVu Sans", &font, &sub, &err) == 0, "font: %s", err.msg);
    free(sub);
    snprintf(scene, sizeof scene, "%s/on/clock/summary.json", dir);
    cJSON *sum = json_load(scene);
    snprintf(scene, sizeof scene, "%s/off/clock/summary.json", dir);
    cJSON *sum_off = json_load(scene);
    CHECK(sum != NULL && sum_off != NULL, "summary.json");
    if (sum && sum_off)
        for (size_t i = 0; i < sizeof anims / sizeof *anims; i++)
            check_anim(r, font, sum, sum_off, &anims[i]);
    cJSON_Delete(sum);
    cJSON_Delete(sum_off);
    font_close(font);
    render_destroy(r);
    if (check_failures == 0) {
        snprintf(args, sizeof args, "rm -rf '%s'", dir);
        if (system(args) != 0)
            fprintf(stderr, "could not remove %s\n", dir);
    } else {
        fprintf(stderr, "clock: the frames are kept in %s\n", dir);
    }
    return check_report("clock");
}
