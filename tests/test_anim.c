/* Animation tests: frame count and numbering; the first frame shows the
 * launch and the last the final state (decoded pixels); the same scene
 * rendered with 1 and 2 encoder threads gives byte-identical frames; a
 * shorter rerun removes the frames a longer one left. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "image.h"
#include "placement.h"

static const int BLUE[3] = {0, 114, 178};

static int frame_count(const char *dir)
{
    char path[4400];
    int n = 0;
    struct stat st;
    for (;; n++) {
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, n);
        if (stat(path, &st) != 0)
            return n;
    }
}

static int same_file(const char *a, const char *b)
{
    char cmd[9000];
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", a, b);
    return system(cmd) == 0;
}

/* Blue pixels with alpha >= 0.5 further than r from (cx, cy). */
static int blue_outside(const struct image *im, const struct mapping *m, double cx, double cy,
                        double r)
{
    struct placement_opts o;
    memset(&o, 0, sizeof o);
    o.test = COLOUR_HUE;
    memcpy(o.colour, BLUE, sizeof o.colour);
    int n = 0;
    for (int y = (int)m->top; y < (int)m->bottom; y++)
        for (int x = (int)m->left; x < (int)m->right; x++)
            if (!in_legend(m, x, y, 2) && hypot(x + 0.5 - cx, y + 0.5 - cy) > r &&
                pixel_alpha(im, x, y, &o) >= 0.5)
                n++;
    return n;
}

/* Dark (text) pixels of im in [x0, x1) x [y0, y1), and how many differ
 * from im2's. */
static int dark_in(const struct image *im, const struct image *im2, int x0, int y0, int x1,
                   int y1, int *differ)
{
    int dark = 0;
    *differ = 0;
    for (int y = y0; y < y1 && y < im->height; y++)
        for (int x = x0; x < x1 && x < im->width; x++) {
            dark += px(im, x, y, 0) < 100 && px(im, x, y, 1) < 100 && px(im, x, y, 2) < 100;
            *differ += px(im, x, y, 0) != px(im2, x, y, 0);
        }
    return dark;
}

/* Task 11's frames carry a clock in the globe panel's top-left corner: text
 * there in every frame, a different time in the first and the last. */
static void check_clock(const cJSON *sum, const char *dir)
{
    const cJSON *item = summary_item(sum, "planet");
    CHECK(item != NULL, "summary lists the planet animation");
    if (!item)
        return;
    const cJSON *box = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(item,
                                                                                   "panels"), 0),
                                           "plot_px");
    double em = cJSON_GetObjectItem(item, "font_px")->valuedouble;
    int x0 = cJSON_GetArrayItem(box, 0)->valueint, y0 = cJSON_GetArrayItem(box, 1)->valueint;
    struct image first, last;
    char a[4300];
    snprintf(a, sizeof a, "%s/j1/anim/planet/frame_00000.png", dir);
    int ok = image_load(a, &first) == 0;
    snprintf(a, sizeof a, "%s/j1/anim/planet/frame_00002.png", dir);
    ok = ok && image_load(a, &last) == 0;
    CHECK(ok, "planet frames decode");
    if (!ok)
        return;
    int differ, x1 = x0 + (int)(8 * em), y1 = y0 + (int)(2 * em);
    int d0 = dark_in(&first, &last, x0, y0, x1, y1, &differ);
    int d1 = dark_in(&last, &first, x0, y0, x1, y1, &differ);
    CHECK(d0 > 10 && d1 > 10, "the clock's text in the corner: %d and %d dark px", d0, d1);
    CHECK(differ > 10, "the clock shows another time in the last frame (%d px differ)",
          differ);
    image_free(&first);
    image_free(&last);
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-anim-XXXXXX", args[9000], a[4300], b[4300];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT and a temp folder");
    if (!root)
        return check_report("test_anim");
    snprintf(args, sizeof args, "-q -j 1 -o '%s/j1' '%s/tests/scenes/anim.ini'", dir, root);
    CHECK(run_apogee(args) == 0, "render with 1 thread");
    snprintf(args, sizeof args, "-q -j 2 -o '%s/j2' '%s/tests/scenes/anim.ini'", dir, root);
    CHECK(run_apogee(args) == 0, "render with 2 threads");

    static const struct { const char *name; int frames; } anims[] = {
        {"bounce", 12}, {"simple", 5}, {"analytic", 4}, {"drag", 6}, {"rangetime", 7},
        {"one", 1}, {"planet", 3},
    };
    for (size_t i = 0; i < sizeof anims / sizeof *anims; i++) {
        snprintf(a, sizeof a, "%s/j1/anim/%s", dir, anims[i].name);
        int n = frame_count(a);
        CHECK(n == anims[i].frames, "%s: %d frames, expected %d", anims[i].name, n,
              anims[i].frames);
        for (int k = 0; k < n; k++) {
            snprintf(a, sizeof a, "%s/j1/anim/%s/frame_%05d.png", dir, anims[i].name, k);
            snprintf(b, sizeof b, "%s/j2/anim/%s/frame_%05d.png", dir, anims[i].name, k);
            CHECK(same_file(a, b), "%s frame %d differs between 1 and 2 threads",
                  anims[i].name, k);
        }
    }

    /* First and last frames of the bouncing ball. */
    snprintf(a, sizeof a, "%s/j1/anim/summary.json", dir);
    cJSON *sum = json_load(a);
    const cJSON *item = sum ? summary_item(sum, "bounce") : NULL;
    CHECK(item != NULL, "summary lists the animation");
    if (item) {
        const cJSON *files = cJSON_GetObjectItem(item, "files");
        CHECK(strcmp(cJSON_GetArrayItem(files, 0)->valuestring, "bounce") == 0,
              "files lists the folder");
        CHECK(cJSON_GetObjectItem(item, "frames")->valueint == 12, "frames in summary");
        struct mapping m;
        panel_mapping(item, 0, &m);
        double h = item_param(item, "h");
        double x_end = item_quantity(item, "x_end");
        struct image im;
        snprintf(a, sizeof a, "%s/j1/anim/bounce/frame_00000.png", dir);
        CHECK(image_load(a, &im) == 0, "first frame decodes");
        struct placement_opts o;
        memset(&o, 0, sizeof o);
        o.test = COLOUR_HUE;
        memcpy(o.colour, BLUE, sizeof o.colour);
        double bx, by;
        double lx = map_x(&m, 0), ly = map_y(&m, h);
        double w = blob_centre(&im, &o, lx, ly, 10, &bx, &by);
        CHECK(w > 5 && hypot(bx - lx, by - ly) <= 1.0,
              "first frame: ball at (%.2f, %.2f), launch at (%.2f, %.2f)", bx, by, lx, ly);
        CHECK(blue_outside(&im, &m, lx, ly, 10) == 0, "first frame: no trail yet (%d px)",
              blue_outside(&im, &m, lx, ly, 10));
        image_free(&im);

        snprintf(a, sizeof a, "%s/j1/anim/bounce/frame_00011.png", dir);
        CHECK(image_load(a, &im) == 0, "last frame decodes");
        double ex = map_x(&m, x_end), ey = map_y(&m, 0);
        /* The ball sits at the last contact: its disc is solid blue. */
        int solid = 0, total = 0;
        for (int y = (int)ey - 4; y <= (int)ey + 4; y++)
            for (int x = (int)ex - 4; x <= (int)ex + 4; x++)
                if (hypot(x + 0.5 - ex, y + 0.5 - ey) <= 3.5) {
                    total++;
                    solid += pixel_alpha(&im, x, y, &o) >= 0.85;
                }
        CHECK(total > 0 && solid == total, "last frame: ball at the last contact (%d/%d px)",
              solid, total);
        /* The whole path is drawn: the top of the first arc is solid blue. */
        double u = item_param(item, "u"), th = item_param(item, "theta") * M_PI / 180;
        double g = item_param(item, "g");
        double xa = u * u * sin(th) * cos(th) / g, ya = h + pow(u * sin(th), 2) / (2 * g);
        int X = (int)map_x(&m, xa), Y = (int)map_y(&m, ya);
        /* A thin line straddles two pixel rows: add up the column's coverage. */
        double seen = 0;
        for (int y = Y - 2; y <= Y + 2; y++)
            seen += pixel_alpha(&im, X, y, &o);
        CHECK(seen >= 0.85, "last frame: the trail covers the first apogee (%.2f)", seen);
        image_free(&im);
    }
    check_clock(sum, dir);
    cJSON_Delete(sum);

    /* A shorter rerun leaves exactly its own frames. */
    char scene[4096];
    snprintf(scene, sizeof scene, "%s/short.ini", dir);
    FILE *f = fopen(scene, "w");
    fputs("[scene]\nwidth = 320\nheight = 200\n[animation bounce]\ntask = bounce\nframes = 3\n",
          f);
    fclose(f);
    snprintf(args, sizeof args, "-q -o '%s/re' '%s'", dir, scene);
    CHECK(run_apogee(args) == 0, "first run");
    f = fopen(scene, "w");
    fputs("[scene]\nwidth = 320\nheight = 200\n[animation bounce]\ntask = bounce\nframes = 2\n",
          f);
    fclose(f);
    CHECK(run_apogee(args) == 0, "shorter rerun");
    snprintf(a, sizeof a, "%s/re/short/bounce", dir);
    CHECK(frame_count(a) == 2, "stale frames removed: %d left", frame_count(a));

    /* A rerun replaces the folder whole: frames beyond a gap go too (a
     * killed run renames frames out of order), and so does anything else a
     * run did not write. A dead run's hidden leftovers beside the folder
     * are removed; a live run's (it holds a flock on its folder) are kept,
     * and so is anything that is not a run's. Render 20, delete frame 15,
     * plant leftovers, render 10. */
    f = fopen(scene, "w");
    fputs("[scene]\nwidth = 320\nheight = 200\n[animation bounce]\ntask = bounce\nframes = 20\n",
          f);
    fclose(f);
    CHECK(run_apogee(args) == 0, "20 frames");
    char p15[4500], dead[4400], live[4400], stray[4400];
    snprintf(p15, sizeof p15, "%s/frame_00015.png", a);
    CHECK(unlink(p15) == 0, "delete frame 15");
    snprintf(stray, sizeof stray, "%s/.frame_00003.png.tmp-4194305-7", a);
    fclose(fopen(stray, "w"));
    /* PID 2^22 + 1 is above Linux's pid_max limit: no process has it. */
    snprintf(dead, sizeof dead, "%s/re/.short.tmp-4194305", dir);
    snprintf(live, sizeof live, "%s/re/.short.tmp-%ld", dir, (long)getpid());
    CHECK(mkdir(dead, 0700) == 0 && mkdir(live, 0700) == 0, "plant leftovers");
    int live_fd = open(live, O_RDONLY | O_DIRECTORY);
    CHECK(live_fd >= 0 && flock(live_fd, LOCK_EX) == 0, "lock the live one");
    snprintf(p15, sizeof p15, "%s/frame_00000.png", dead);
    fclose(fopen(p15, "w"));
    f = fopen(scene, "w");
    fputs("[scene]\nwidth = 320\nheight = 200\n[animation bounce]\ntask = bounce\nframes = 10\n",
          f);
    fclose(f);
    CHECK(run_apogee(args) == 0, "10 frames after a gap");
    struct stat st;
    int beyond = 0;
    for (int k = 10; k < 20; k++) {
        char pk[4400];
        snprintf(pk, sizeof pk, "%s/frame_%05d.png", a, k);
        beyond += stat(pk, &st) == 0;
    }
    CHECK(frame_count(a) == 10 && beyond == 0, "frames beyond the gap removed: %d left, %d "
          "beyond frame 9", frame_count(a), beyond);
    CHECK(stat(stray, &st) != 0, "an old run's temporary file is gone");
    CHECK(stat(dead, &st) != 0, "a dead run's private folder is removed");
    CHECK(stat(live, &st) == 0, "a live process's private folder is kept");
    close(live_fd);
    rmdir(live);

    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_anim");
}
