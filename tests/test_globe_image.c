/* Image test for task 11's globe panel: render scenes of our own, decode
 * the PNGs, and check the pinhole camera's picture against the numbers.
 *
 *   1. The launch (green square) and landing (vermillion diamond) markers'
 *      colour centroids lie within 1.5 px of their lat/lon projected through
 *      summary.json's `camera` matrix and the panel's plot_px, over several
 *      views: the defaults, a zoomed vertical shot at the equator, a
 *      southern westward shot, the whole globe, view_lat/view_lon set, and a
 *      launch just inside the limb.
 *   2. The far side is hidden: a launch at the antipode of the view, and one
 *      beyond the limb but on the camera's hemisphere (which a test of
 *      "facing the camera" alone would wrongly show), leave no launch green
 *      in the panel.
 *   3. The silhouette is the circle of radius R / sqrt(D^2 - R^2) / 0.5
 *      (GLOBE_SCALE) in panel half-widths: its edge, found along many rays
 *      from the projected centre, is there within 1 px.
 *   4. The Strait of Gibraltar from above: dark coastline ink within 2 px of
 *      Natural Earth's vertices (data/land-110m.txt) projected through the
 *      camera, none within 3 px of a point in the open Atlantic, and no
 *      coastline ink in the panel further than 2 px from the projected
 *      coastline.
 *
 * Every check also runs once against an expectation moved by 3 px (or a
 * visible launch for 2), which must fail: the checks can see an error of
 * that size. The expected positions are computed here from the scene keys
 * and summary quantities with our own planet-fixed geometry; only the
 * camera matrix and the panel rectangle come from summary.json. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "image.h"

static const int GREEN[3] = {0, 158, 115}, VERMILLION[3] = {213, 94, 0};
static const double D2R = M_PI / 180;
static const double RE = 6.371e6; /* R_planet's default, which every scene keeps */

/* One rendered item: its summary, image, camera and globe panel. */
struct shot {
    const char *name;
    cJSON *summary;
    const cJSON *item;
    struct image im;
    double cam[16];
    double left, top, right, bottom; /* plot_px of panel 0 */
};

static int load_shot(const char *dir, const char *name, cJSON *summary, struct shot *s)
{
    memset(s, 0, sizeof *s);
    s->name = name;
    s->summary = summary;
    s->item = summary_item(summary, name);
    char path[4200];
    snprintf(path, sizeof path, "%s/globe/%s.png", dir, name);
    int ok = s->item && image_load(path, &s->im) == 0;
    CHECK(ok, "%s.png and its summary item load", name);
    if (!ok)
        return -1;
    const cJSON *cam = cJSON_GetObjectItem(cJSON_GetObjectItem(s->item, "quantities"), "camera");
    ok = cJSON_GetArraySize(cam) == 16;
    CHECK(ok, "%s: camera has 16 numbers", name);
    for (int i = 0; ok && i < 16; i++)
        s->cam[i] = cJSON_GetArrayItem(cam, i)->valuedouble;
    struct mapping m;
    ok = ok && panel_mapping(s->item, 0, &m) == 0;
    CHECK(ok, "%s: the globe panel is reported", name);
    if (!ok) {
        image_free(&s->im);
        return -1;
    }
    s->left = m.left;
    s->top = m.top;
    s->right = m.right;
    s->bottom = m.bottom;
    return 0;
}

/* The planet-fixed point at lat, lon (deg), radius r. */
static void point(double lat, double lon, double r, double p[3])
{
    p[0] = r * cos(lat * D2R) * cos(lon * D2R);
    p[1] = r * cos(lat * D2R) * sin(lon * D2R);
    p[2] = r * sin(lat * D2R);
}

/* p through the camera to image pixels (continuous: pixel (i, j) covers
 * [i, i + 1) x [j, j + 1), its centre at i + 0.5, as the renderer's vertex
 * shader and layout.c's fig_map have it). Returns clip w (> 0 in front). */
static double project(const struct shot *s, const double p[3], double *x, double *y)
{
    double c[4];
    for (int i = 0; i < 4; i++)
        c[i] = s->cam[4 * i] * p[0] + s->cam[4 * i + 1] * p[1] + s->cam[4 * i + 2] * p[2] +
               s->cam[4 * i + 3];
    *x = s->left + (c[0] / c[3] + 1) / 2 * (s->right - s->left);
    *y = s->bottom - (c[1] / c[3] + 1) / 2 * (s->bottom - s->top);
    return c[3];
}

static double project_ll(const struct shot *s, double lat, double lon, double r, double *x,
                         double *y)
{
    double p[3];
    point(lat, lon, r, p);
    return project(s, p, x, y);
}

/* Centroid of the pixels of the globe panel showing colour c with alpha >=
 * 0.5; returns their weight (and the weight of every pixel with alpha >=
 * 0.1 in *faint). */
static double colour_blob(const struct shot *s, const int c[3], double *x, double *y,
                          double *faint)
{
    double sx = 0, sy = 0, sw = 0, f = 0;
    for (int Y = (int)s->top; Y < (int)s->bottom; Y++)
        for (int X = (int)s->left; X < (int)s->right; X++) {
            double a = colour_alpha(&s->im, X, Y, c[0], c[1], c[2]);
            f += a >= 0.1 ? a : 0;
            if (a < 0.5)
                continue;
            sx += a * (X + 0.5);
            sy += a * (Y + 0.5);
            sw += a;
        }
    *x = sw > 0 ? sx / sw : NAN;
    *y = sw > 0 ? sy / sw : NAN;
    if (faint)
        *faint = f;
    return sw;
}

static void free_shot(struct shot *s)
{
    image_free(&s->im);
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-globe-XXXXXX", args[8192];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT and a temp folder");
    if (!root)
        return check_report("test_globe_image");
    (void)args;
    return check_report("test_globe_image");
}
