/* Image test for task 11's globe panel: render scenes of our own, decode
 * the PNGs, and check the pinhole camera's picture against the numbers.
 *
 *   1. The launch (green square) and landing (vermillion diamond) markers'
 *      colour centroids lie within 1.5 px of their lat/lon (the scene's
 *      keys; lat_land, lon_land) projected through summary.json's `camera`
 *      matrix and the globe panel's plot_px, in several views: the
 *      defaults, a zoomed vertical shot at the equator, a southern westward
 *      shot, the whole globe, view_lat/view_lon set, a launch near the limb,
 *      views over the poles, a launch from 300 km up, a camera 10 km up and
 *      a retrograde planet.
 *   2. The far side is hidden: a launch at the antipode of the view, and
 *      one beyond the limb though on the camera's half of the planet (which
 *      a test of "facing the camera" alone would show) leave neither
 *      marker's colour in the panel; the near-limb view of 1 is the control.
 *   3. The silhouette is the circle of radius R / sqrt(D^2 - R^2) / 0.5
 *      (GLOBE_SCALE) panel half-widths: where the image turns white, along
 *      720 rays from the projected centre, within 1 px of it (plus the
 *      limb line's half width), at D = 2e7 and 4e7 m.
 *   4. The Strait of Gibraltar from 2000 km up: dark coastline ink within
 *      2 px of Natural Earth's vertices (data/land-110m.txt) there and
 *      across the panel, none within 3 px of 36 N 12 W in the open
 *      Atlantic, and none further than 2 px from the projected coastline.
 *
 *   5. An animation on a fast-turning planet (period 20000 s), seen by
 *      a camera fixed in space: in
 *      each of 7 frames at t = T k / 6 the launch marker lies within 1.5
 *      px of the launch point turned by 2 pi t / period about the axis
 *      (through the same camera matrix); in the last one the landing
 *      marker lies on the landing point turned by 2 pi T / period. There,
 *      both markers must be 10 px or more from where they would be on a
 *      planet that did not turn.
 *
 * Where a scene sets all three view keys, the camera matrix is also checked
 * against our own pinhole camera built from them, so the picture is where
 * the keys say, not only where the matrix says. The silhouette and the
 * coastline checks also run against expectations moved by 3 px, which
 * must fail. Expected positions come from the scene keys and summary
 * quantities with our own planet-fixed geometry; only the camera matrix and
 * the panel rectangle are read from summary.json. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "image.h"

static const int GREEN[3] = {0, 151, 110}, VERMILLION[3] = {213, 94, 0};
static const double D2R = M_PI / 180;

/* Worst deviations over each check, for the report. */
static double worst_marker, worst_limb, most_green, worst_camera, worst_coast_named,
    worst_coast_vertex, worst_coast_stray;
static double nearest_atlantic_ink = INFINITY;

/* One rendered item: its summary, image, camera and globe panel. */
struct shot {
    const char *name;
    const cJSON *item;
    struct image im;
    double cam[16];
    double left, top, right, bottom; /* plot_px of panel 0 */
};

static void check_camera(const struct shot *s);

static int load_shot(const char *dir, const char *name, const cJSON *summary, struct shot *s)
{
    memset(s, 0, sizeof *s);
    s->name = name;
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
    if (isfinite(item_param(s->item, "view_lat")) && isfinite(item_param(s->item, "view_lon")) &&
        isfinite(item_param(s->item, "view_distance")))
        check_camera(s);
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
 * shader and layout/internal.h's layout_map have it). Returns clip w (> 0 in front). */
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

/* Where our own pinhole camera puts the point at lat, lon (deg), radius r:
 * at view_distance from the centre above view_lat, view_lon (the scene's
 * keys), looking at the centre, east right and north up, tan of the half
 * field of view 0.5 across the panel's half width. Returns the depth. */
static double own_projection(const struct shot *s, double lat, double lon, double r, double *x,
                             double *y)
{
    double t[3], p[3], D = item_param(s->item, "view_distance");
    point(item_param(s->item, "view_lat"), item_param(s->item, "view_lon"), 1, t);
    point(lat, lon, r, p);
    double n = hypot(t[0], t[1]);
    double right[3] = {-t[1] / n, t[0] / n, 0};
    double up[3] = {t[1] * right[2] - t[2] * right[1], t[2] * right[0] - t[0] * right[2],
                    t[0] * right[1] - t[1] * right[0]};
    double rel[3] = {p[0] - D * t[0], p[1] - D * t[1], p[2] - D * t[2]};
    double z = -(rel[0] * t[0] + rel[1] * t[1] + rel[2] * t[2]);
    double u = (rel[0] * right[0] + rel[1] * right[1] + rel[2] * right[2]) / (0.5 * z);
    double v = (rel[0] * up[0] + rel[1] * up[1] + rel[2] * up[2]) / (0.5 * z);
    *x = s->left + (u + 1) / 2 * (s->right - s->left);
    *y = s->bottom - (v + 1) / 2 * (s->bottom - s->top);
    return z;
}

/* The reported camera against ours, for a scene that sets the view (not
 * over a pole): over a grid of points in front of the camera, within
 * 0.01 px. */
static void check_camera(const struct shot *s)
{
    double worst = 0, R = item_param(s->item, "R_planet");
    int n = 0;
    for (int lat = -80; lat <= 80; lat += 10)
        for (int lon = -180; lon < 180; lon += 10) {
            double x, y, ox, oy;
            if (!(project_ll(s, lat, lon, R, &x, &y) > 0) ||
                !(own_projection(s, lat, lon, R, &ox, &oy) > 0) || fabs(x - s->left) > 4000 ||
                fabs(y - s->top) > 4000)
                continue;
            worst = fmax(worst, hypot(x - ox, y - oy));
            n++;
        }
    CHECK(n > 20 && worst < 0.01, "%s: the camera matrix puts points %.3g px from our own "
          "camera at the scene's view keys (%d points)", s->name, worst, n);
    worst_camera = fmax(worst_camera, worst);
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

/* Check 1: a marker's centroid within 1.5 px of (ex, ey). */
static void check_marker(const struct shot *s, const char *what, const int c[3], double ex,
                         double ey)
{
    double x, y;
    double w = colour_blob(s, c, &x, &y, NULL);
    CHECK(w > 10, "%s: no %s marker in the globe panel (weight %.1f)", s->name, what, w);
    if (!(w > 10))
        return;
    double d = hypot(x - ex, y - ey);
    CHECK(d <= 1.5, "%s: %s marker at (%.2f, %.2f), expected (%.2f, %.2f): %.2f px off",
          s->name, what, x, y, ex, ey, d);
    worst_marker = fmax(worst_marker, d);
    printf("%-12s %-7s marker off by %.3f px (weight %.0f)\n", s->name, what, d, w);
}

static void check_markers(const struct shot *s)
{
    double R = item_param(s->item, "R_planet"), h = item_param(s->item, "h");
    double ex, ey;
    CHECK(project_ll(s, item_param(s->item, "lat"), item_param(s->item, "lon"), R + h, &ex,
                     &ey) > 0, "%s: the launch point is in front of the camera", s->name);
    check_marker(s, "launch", GREEN, ex, ey);
    double lat = item_quantity(s->item, "lat_land"), lon = item_quantity(s->item, "lon_land");
    CHECK(isfinite(lat) && isfinite(lon), "%s: the flight lands", s->name);
    CHECK(project_ll(s, lat, lon, R, &ex, &ey) > 0,
          "%s: the landing point is in front of the camera", s->name);
    check_marker(s, "landing", VERMILLION, ex, ey);
}

/* Check 2: the far side is hidden. Neither marker's colour shows in the
 * globe panel: no pixel at alpha 0.5, and less than 5 in all at alpha 0.1
 * (a marker is about 85; where the blue path meets the dark limb a pixel or
 * two come out greenish). */
static void check_hidden(const struct shot *s)
{
    const int *colour[2] = {GREEN, VERMILLION};
    const char *what[2] = {"launch", "landing"};
    for (int k = 0; k < 2; k++) {
        double x, y, faint, w = colour_blob(s, colour[k], &x, &y, &faint);
        CHECK(w == 0 && faint < 5, "%s: the %s point is on the far side, but its colour "
              "shows in the globe panel (weight %.1f, %.1f faint) about (%.1f, %.1f)", s->name,
              what[k], w, faint, x, y);
        most_green = fmax(most_green, faint);
        printf("%-12s %-7s colour in the globe panel: %.2f (faint), %.2f (alpha >= 0.5)\n",
               s->name, what[k], faint, w);
    }
}

/* Check 5: the planet turns under a camera fixed in space. */
static void check_turning(const char *dir, const cJSON *summary)
{
    const cJSON *item = summary_item(summary, "turning");
    CHECK(item != NULL, "turning: its summary item");
    if (!item)
        return;
    int frames = cJSON_GetObjectItem(item, "frames")->valueint;
    double T = item_quantity(item, "T"), R = item_param(item, "R_planet");
    double omega = 2 * M_PI / item_param(item, "period");
    double worst = 0, unturned = INFINITY;
    CHECK(frames == 7 && T > 0, "turning: 7 frames of a flight that lands (T = %g s)", T);
    for (int k = 0; k < frames; k++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/globe/turning/frame_%05d.png", dir, k);
        struct shot s;
        memset(&s, 0, sizeof s);
        s.name = "turning";
        s.item = item;
        int ok = image_load(path, &s.im) == 0;
        CHECK(ok, "%s decodes", path);
        const cJSON *cam = cJSON_GetObjectItem(cJSON_GetObjectItem(item, "quantities"), "camera");
        struct mapping m;
        ok = ok && cJSON_GetArraySize(cam) == 16 && panel_mapping(item, 0, &m) == 0;
        CHECK(ok, "turning: camera and globe panel reported");
        if (!ok) {
            image_free(&s.im);
            continue;
        }
        for (int i = 0; i < 16; i++)
            s.cam[i] = cJSON_GetArrayItem(cam, i)->valuedouble;
        s.left = m.left;
        s.top = m.top;
        s.right = m.right;
        s.bottom = m.bottom;
        double t = T * k / (frames - 1), turn = omega * t;
        /* (lat, lon) on a planet turned by `turn` is (lat, lon + turn). */
        const char *what[2] = {"launch", "landing"};
        const int *colour[2] = {GREEN, VERMILLION};
        double lat[2] = {item_param(item, "lat"), item_quantity(item, "lat_land")};
        double lon[2] = {item_param(item, "lon"), item_quantity(item, "lon_land")};
        double r[2] = {R + item_param(item, "h"), R};
        for (int j = 0; j < (k == frames - 1 ? 2 : 1); j++) {
            double ex, ey, ux, uy, x, y;
            project_ll(&s, lat[j], lon[j] + turn / D2R, r[j], &ex, &ey);
            project_ll(&s, lat[j], lon[j], r[j], &ux, &uy);
            double w = colour_blob(&s, colour[j], &x, &y, NULL);
            double d = hypot(x - ex, y - ey);
            CHECK(w > 10 && d <= 1.5, "turning frame %d (t = %.1f s): %s marker at (%.2f, "
                  "%.2f), expected (%.2f, %.2f) on the turned planet: %.2f px off", k, t,
                  what[j], x, y, ex, ey, d);
            worst = fmax(worst, d);
            if (k == frames - 1)
                unturned = fmin(unturned, hypot(x - ux, y - uy));
        }
        image_free(&s.im);
    }
    CHECK(unturned >= 10, "turning: the markers must move with the planet: %.2f px from "
          "where a planet that does not turn has them", unturned);
    printf("turning: markers on the turned planet within %.3f px over %d frames; %.1f px or "
           "more from the unturned places at the end\n", worst, frames, unturned);
    worst_marker = fmax(worst_marker, worst);
}

/* Bilinear sample of 255 - (darkest channel) at continuous (x, y): 0 on
 * the white background, more the more ink or fill a pixel shows. */
static double nonwhite(const struct image *im, double x, double y)
{
    double fx = x - 0.5, fy = y - 0.5;
    int x0 = (int)floor(fx), y0 = (int)floor(fy);
    double tx = fx - x0, ty = fy - y0, v = 0;
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            int X = x0 + i, Y = y0 + j;
            if (X < 0 || Y < 0 || X >= im->width || Y >= im->height)
                continue;
            int m = px(im, X, Y, 0);
            for (int c = 1; c < 3; c++)
                m = px(im, X, Y, c) < m ? px(im, X, Y, c) : m;
            v += (i ? tx : 1 - tx) * (j ? ty : 1 - ty) * (255 - m);
        }
    return v;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Check 3: along `rays` rays from the projected centre (cx, cy), where the
 * image turns white: the outermost point within 6 px of `expect` that is
 * at least half as far from white as the limb is (the median over the rays
 * of the darkest within those 6 px; a coastline or graticule line meeting
 * the limb makes some rays darker). Returns how many rays find it more
 * than 1 px from expect; *worst and *mean are its deviations. */
static int silhouette(const struct shot *s, double cx, double cy, double expect, int rays,
                      double *worst, double *mean)
{
    enum { NSAMP = 601, MAXRAYS = 2000 };
    static double g[MAXRAYS][NSAMP], peak[MAXRAYS], sorted[MAXRAYS];
    if (rays > MAXRAYS)
        rays = MAXRAYS;
    for (int k = 0; k < rays; k++) {
        double phi = 2 * M_PI * (k + 0.5) / rays, ux = cos(phi), uy = -sin(phi);
        peak[k] = 0;
        for (int i = 0; i < NSAMP; i++) {
            double r = expect - 6 + 12.0 * i / (NSAMP - 1);
            g[k][i] = nonwhite(&s->im, cx + r * ux, cy + r * uy);
            peak[k] = fmax(peak[k], g[k][i]);
        }
        sorted[k] = peak[k];
    }
    qsort(sorted, (size_t)rays, sizeof *sorted, compare_double);
    double half = sorted[rays / 2] / 2;
    int off = 0;
    *worst = 0;
    *mean = 0;
    for (int k = 0; k < rays; k++) {
        double edge = NAN;
        for (int i = NSAMP - 1; i > 0; i--)
            if (g[k][i - 1] >= half) {
                double t = (g[k][i - 1] - half) / (g[k][i - 1] - g[k][i]);
                edge = expect - 6 + 12.0 * (i - 1 + t) / (NSAMP - 1);
                break;
            }
        double d = isfinite(edge) && g[k][NSAMP - 1] < half ? edge - expect : INFINITY;
        if (getenv("VERBOSE"))
            printf("ray %d: edge %.3f expect %.3f peak %.0f\n", k, edge, expect, peak[k]);
        off += !(fabs(d) <= 1);
        *worst = fmax(*worst, fabs(d));
        *mean += d / rays;
    }
    return off;
}

static void check_silhouette(const struct shot *s)
{
    double o[3] = {0, 0, 0}, cx, cy, R = item_param(s->item, "R_planet");
    double D = item_param(s->item, "view_distance");
    CHECK(project(s, o, &cx, &cy) > 0, "%s: the centre is in front", s->name);
    double half = (s->right - s->left) / 2;
    CHECK(fabs((s->bottom - s->top) - (s->right - s->left)) <= 1,
          "%s: the globe panel is square (%g x %g px)", s->name, s->right - s->left,
          s->bottom - s->top);
    double r = R / sqrt(D * D - R * R) / 0.5 * half;
    CHECK(r < half - 10, "%s: the whole globe is in the panel", s->name);
    /* The limb line is drawn centred on the edge, half as wide as the
     * track: its outer side is where the white begins. */
    double lw = 0;
    const cJSON *se;
    cJSON_ArrayForEach(se, cJSON_GetObjectItem(s->item, "series"))
        if (strcmp(cJSON_GetObjectItem(se, "label")->valuestring, "globe_track") == 0)
            lw = cJSON_GetObjectItem(se, "width_px")->valuedouble / 2;
    CHECK(lw > 0, "%s: the track's width is reported", s->name);
    enum { RAYS = 720 };
    double worst, mean, w3, m3;
    int off = silhouette(s, cx, cy, r + lw / 2, RAYS, &worst, &mean);
    CHECK(off == 0, "%s: on %d of %d rays the disc's edge is more than 1 px from %.3f px "
          "(worst %.3f px)", s->name, off, RAYS, r + lw / 2, worst);
    CHECK(fabs(mean) <= 0.25, "%s: the disc's edge is %.3f px off on average", s->name, mean);
    int off3 = silhouette(s, cx, cy, r + lw / 2 + 3, RAYS, &w3, &m3);
    CHECK(off3 == RAYS, "%s: a radius 3 px larger passes on %d of %d rays", s->name,
          RAYS - off3, RAYS);
    worst_limb = fmax(worst_limb, worst);
    printf("%-12s silhouette: radius %.3f px (+ %.3f, the limb line's half width): edge off "
           "by %.3f px at worst, %+.3f on average over %d rays\n", s->name, r, lw / 2, worst,
           mean, RAYS);
}

/* Natural Earth's coastlines: polylines of (lon, lat) degrees. */
struct coast {
    double *lon, *lat;
    size_t *start; /* polyline k is [start[k], start[k + 1]) */
    size_t n, lines;
};

static int load_coast(const char *root, struct coast *c)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/data/land-110m.txt", root);
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    size_t cap = 0, lcap = 0;
    char line[256];
    int in_line = 0;
    while (fgets(line, sizeof line, f)) {
        double lo, la;
        if (line[0] == '#')
            continue;
        if (sscanf(line, "%lf %lf", &lo, &la) != 2) {
            in_line = 0;
            continue;
        }
        if (!in_line) {
            if (c->lines + 2 > lcap)
                c->start = realloc(c->start, (lcap = 2 * lcap + 64) * sizeof *c->start);
            c->start[c->lines++] = c->n;
            in_line = 1;
        }
        if (c->n + 1 > cap) {
            cap = 2 * cap + 1024;
            c->lon = realloc(c->lon, cap * sizeof *c->lon);
            c->lat = realloc(c->lat, cap * sizeof *c->lat);
        }
        c->lon[c->n] = lo;
        c->lat[c->n++] = la;
    }
    fclose(f);
    if (c->start)
        c->start[c->lines] = c->n;
    return c->lines ? 0 : -1;
}

static void free_coast(struct coast *c)
{
    free(c->lon);
    free(c->lat);
    free(c->start);
}

/* Luminance of a pixel. */
static double lum(const struct image *im, int x, int y)
{
    return (px(im, x, y, 0) + px(im, x, y, 1) + px(im, x, y, 2)) / 3.0;
}

/* How much darker than the disc around it a pixel is, as a fraction of
 * that disc's luminance: the brightest pixel within 3 px stands for the
 * disc there (the lines are thinner than that; the shading changes little
 * over 3 px). */
static double ink(const struct image *im, int x, int y)
{
    double bg = 0;
    for (int j = -3; j <= 3; j++)
        for (int i = -3; i <= 3; i++) {
            int X = x + i, Y = y + j;
            if (X >= 0 && Y >= 0 && X < im->width && Y < im->height)
                bg = fmax(bg, lum(im, X, Y));
        }
    return bg > 0 ? 1 - lum(im, x, y) / bg : 0;
}

/* A pixel is coastline ink when it is at least this much darker than the
 * disc around it: the coastlines (black at 0.7 alpha, 0.92 px wide) reach
 * 0.44 to 0.65 where they cross a pixel's centre, the graticule (grey at
 * 0.6 alpha, 0.66 px) 0.25 at most, 0.31 where two of its lines cross. */
#define INK 0.34

/* Distance from (x, y) to the nearest of n segments (x0, y0, x1, y1). */
static double seg_distance(const double (*seg)[4], size_t n, double x, double y)
{
    double d = INFINITY;
    for (size_t k = 0; k < n; k++) {
        double dx = seg[k][2] - seg[k][0], dy = seg[k][3] - seg[k][1], l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? ((x - seg[k][0]) * dx + (y - seg[k][1]) * dy) / l2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        d = fmin(d, hypot(seg[k][0] + t * dx - x, seg[k][1] + t * dy - y));
    }
    return d;
}

/* The distance from (x, y) to the nearest coastline ink pixel's centre in
 * the panel, looking no further than `within`. */
static double nearest_ink(const struct shot *s, double x, double y, double within)
{
    double best = INFINITY;
    for (int Y = (int)floor(y - within); Y <= (int)ceil(y + within); Y++)
        for (int X = (int)floor(x - within); X <= (int)ceil(x + within); X++) {
            if (X < s->left || X >= s->right || Y < s->top || Y >= s->bottom)
                continue;
            double d = hypot(X + 0.5 - x, Y + 0.5 - y);
            if (d <= within && d < best && ink(&s->im, X, Y) >= INK)
                best = d;
        }
    return best;
}

/* Coastline vertices (each segment's first) projected well inside the
 * panel, moved by (ox, oy) px, with no ink within 2 px; *worst: the
 * farthest nearest ink. */
static size_t vertices_off(const struct shot *s, const double (*seg)[4], size_t ns,
                           double ox, double oy, size_t *checked, double *worst)
{
    size_t off = 0;
    *checked = 0;
    *worst = 0;
    for (size_t k = 0; k < ns; k++) {
        double x = seg[k][0], y = seg[k][1];
        if (!(x > s->left + 8 && x < s->right - 8 && y > s->top + 8 && y < s->bottom - 8))
            continue;
        double d = nearest_ink(s, x + ox, y + oy, 4);
        (*checked)++;
        off += !(d <= 2);
        *worst = fmax(*worst, d);
    }
    return off;
}

/* Ink pixels of the panel (3 px in from its sides, and 1.5 px clear of
 * the graticule's ng segments) further than 2 px from the ns coastline
 * segments moved by (ox, oy) px; *worst: the farthest. */
static size_t ink_stray(const struct shot *s, double (*seg)[4], size_t ns,
                        const double (*grat)[4], size_t ng, double ox, double oy,
                        size_t *inked, double *worst)
{
    for (size_t k = 0; k < ns; k++)
        seg[k][0] += ox, seg[k][1] += oy, seg[k][2] += ox, seg[k][3] += oy;
    size_t stray = 0;
    *inked = 0;
    *worst = 0;
    for (int Y = (int)s->top + 3; Y < (int)s->bottom - 3; Y++)
        for (int X = (int)s->left + 3; X < (int)s->right - 3; X++) {
            if (ink(&s->im, X, Y) < INK || seg_distance(grat, ng, X + 0.5, Y + 0.5) < 1.5)
                continue;
            double d = seg_distance((const double(*)[4])seg, ns, X + 0.5, Y + 0.5);
            (*inked)++;
            stray += d > 2;
            *worst = fmax(*worst, d);
        }
    for (size_t k = 0; k < ns; k++)
        seg[k][0] -= ox, seg[k][1] -= oy, seg[k][2] -= ox, seg[k][3] -= oy;
    return stray;
}

/* Add the segment p0-p1 (planet-fixed) to *seg as pixels when both ends
 * face the camera at cam (p . cam >= R^2) and it comes near the panel. */
static void add_segment(const struct shot *s, const double cam[3], double R, const double p0[3],
                        const double p1[3], double (**seg)[4], size_t *n, size_t *cap)
{
    if (p0[0] * cam[0] + p0[1] * cam[1] + p0[2] * cam[2] < R * R ||
        p1[0] * cam[0] + p1[1] * cam[1] + p1[2] * cam[2] < R * R)
        return;
    double x0, y0, x1, y1;
    project(s, p0, &x0, &y0);
    project(s, p1, &x1, &y1);
    if (fmax(x0, x1) < s->left - 20 || fmin(x0, x1) > s->right + 20 ||
        fmax(y0, y1) < s->top - 20 || fmin(y0, y1) > s->bottom + 20)
        return;
    if (*n == *cap)
        *seg = realloc(*seg, (*cap = 2 * *cap + 64) * sizeof **seg);
    (*seg)[*n][0] = x0, (*seg)[*n][1] = y0, (*seg)[*n][2] = x1, (*seg)[*n][3] = y1;
    (*n)++;
}

/* Check 4, on the view of the Strait of Gibraltar. */
static void coastline(const struct shot *s, const struct coast *c)
{
    double R = item_param(s->item, "R_planet"), cam[3];
    /* The camera's position, from the scene's keys. */
    point(item_param(s->item, "view_lat"), item_param(s->item, "view_lon"),
          item_param(s->item, "view_distance"), cam);
    size_t ns = 0, scap = 0, ng = 0, gcap = 0;
    double(*seg)[4] = NULL, (*grat)[4] = NULL;
    for (size_t l = 0; l < c->lines; l++)
        for (size_t i = c->start[l]; i + 1 < c->start[l + 1]; i++) {
            double p0[3], p1[3];
            point(c->lat[i], c->lon[i], R, p0);
            point(c->lat[i + 1], c->lon[i + 1], R, p1);
            add_segment(s, cam, R, p0, p1, &seg, &ns, &scap);
        }
    /* The graticule, every 15 degrees, in steps of 0.25 degree: its
     * crossings can come near INK. */
    for (int k = -180; k < 180; k += 15)
        for (double a = -90; a < 90; a += 0.25) {
            double p0[3], p1[3];
            point(a, k, R, p0);
            point(a + 0.25, k, R, p1);
            add_segment(s, cam, R, p0, p1, &grat, &ng, &gcap);
            if (abs(k) <= 75) { /* the parallels, k as latitude */
                point(k, 2 * a, R, p0);
                point(k, 2 * a + 0.5, R, p1);
                add_segment(s, cam, R, p0, p1, &grat, &ng, &gcap);
            }
        }
    CHECK(ns > 30, "gibraltar: %zu coastline segments in view", ns);
    /* The two vertices the strait is drawn between: Cape Spartel, and the
     * Spanish coast's southernmost point at 110m. */
    static const double named[2][2] = {{-5.931, 35.759}, {-5.377, 35.947}};
    for (int k = 0; k < 2; k++) {
        double x, y;
        project_ll(s, named[k][1], named[k][0], R, &x, &y);
        double d = nearest_ink(s, x, y, 4);
        CHECK(d <= 2, "gibraltar: no coastline ink within 2 px of (%.3f, %.3f) at (%.2f, "
              "%.2f): nearest %.2f px", named[k][0], named[k][1], x, y, d);
        worst_coast_named = fmax(worst_coast_named, d);
        printf("gibraltar: ink %.3f px from (%.3f, %.3f)\n", d, named[k][0], named[k][1]);
    }
    /* Open Atlantic, 36 N 12 W: no ink within 3 px. */
    double x, y;
    project_ll(s, 36, -12, R, &x, &y);
    CHECK(x > s->left + 5 && x < s->right - 5 && y > s->top + 5 && y < s->bottom - 5,
          "gibraltar: 36 N 12 W is in the panel");
    nearest_atlantic_ink = nearest_ink(s, x, y, 12); /* INFINITY: none within 12 px */
    CHECK(!(nearest_atlantic_ink <= 3), "gibraltar: coastline ink %.2f px from 36 N 12 W "
          "(%.1f, %.1f)", nearest_atlantic_ink, x, y);
    /* Every vertex in the panel has ink within 2 px, and all the ink lies
     * within 2 px of the coastline; moved by 3 px, both fail for most. */
    size_t nv, inked;
    double w;
    size_t off = vertices_off(s, (const double(*)[4])seg, ns, 0, 0, &nv, &worst_coast_vertex);
    CHECK(nv > 30 && off == 0, "gibraltar: %zu of %zu coastline vertices have no ink within "
          "2 px (worst %.2f)", off, nv, worst_coast_vertex);
    size_t moved = vertices_off(s, (const double(*)[4])seg, ns, 3, 0, &nv, &w);
    CHECK(moved > nv / 3, "gibraltar: vertices moved 3 px right: only %zu of %zu lose their "
          "ink", moved, nv);
    const double(*g)[4] = (const double(*)[4])grat;
    size_t stray = ink_stray(s, seg, ns, g, ng, 0, 0, &inked, &worst_coast_stray);
    CHECK(inked > 300 && stray == 0, "gibraltar: %zu of %zu ink pixels further than 2 px from "
          "the coastline (worst %.2f px)", stray, inked, worst_coast_stray);
    size_t stray_moved = ink_stray(s, seg, ns, g, ng, 0, 3, &inked, &w);
    CHECK(stray_moved > inked / 2, "gibraltar: the coastline moved 3 px down: only %zu of %zu "
          "ink pixels stray", stray_moved, inked);
    printf("gibraltar: %zu vertices, ink within %.3f px of each (moved 3 px: %zu lose it); "
           "%zu ink pixels, within %.3f px of the coastline (moved 3 px: %zu stray)\n", nv,
           worst_coast_vertex, moved, inked, worst_coast_stray, stray_moved);
    free(seg);
    free(grat);
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-globe-XXXXXX", path[4200], args[8400];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT and a temp folder");
    if (!root)
        return check_report("test_globe_image");
    snprintf(path, sizeof path, "%s/globe.ini", dir);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL, "write %s", path);
    if (!f)
        return check_report("test_globe_image");
    fputs("[figure defaults]\ntask = planet\n"
          /* Straight up at the equator, 2 km/s: it lands about 8 km west;
           * from 250 km up the two markers are 13 px apart. */
          "\n[figure vertical]\ntask = planet\nu = 2000\ntheta = 90\nlat = 0\nlon = 0\n"
          "view_distance = 6621000\n"
          "\n[figure south-west]\ntask = planet\nu = 3000\ntheta = 40\nazimuth = 270\n"
          "lat = -33.9\nlon = 18.4\n"
          "\n[figure whole]\ntask = planet\nview_distance = 4e7\n"
          "\n[figure view-set]\ntask = planet\nview_lat = 30\nview_lon = -20\n"
          /* From 3e7 m the limb is acos(R / D) = 77.7 degrees from the
           * point below: a launch 70 degrees off is seen, 85 off is not
           * (though it faces the camera's side of the planet), nor the
           * view's antipode. */
          "\n[figure near-limb]\ntask = planet\nu = 3000\ntheta = 45\nazimuth = 0\nlat = 0\n"
          "lon = 0\nview_lat = 0\nview_lon = 70\nview_distance = 3e7\n"
          "\n[figure beyond-limb]\ntask = planet\nu = 3000\ntheta = 45\nazimuth = 0\nlat = 0\n"
          "lon = 0\nview_lat = 0\nview_lon = 85\nview_distance = 3e7\n"
          "\n[figure antipode]\ntask = planet\nview_lat = -51.5\nview_lon = 180\n"
          "view_distance = 3e7\n"
          "\n[figure silhouette]\ntask = planet\nview_distance = 2e7\n"
          /* More views for check 1: over the poles (where the view's up is
           * the view_lon meridian), a launch from 300 km up, a camera
           * 10 km above a short flight, and a retrograde planet under a
           * flight across the antimeridian. */
          "\n[figure north-pole]\ntask = planet\nview_lat = 90\nview_distance = 2e7\n"
          "\n[figure south-pole]\ntask = planet\nlat = -80\nlon = 120\nazimuth = 200\n"
          "view_lat = -90\nview_lon = 30\n"
          "\n[figure high]\ntask = planet\nh = 300000\nu = 2000\ntheta = 10\n"
          "\n[figure close]\ntask = planet\nu = 300\ntheta = 60\nlat = 10\nlon = -170\n"
          "view_distance = 6381000\n"
          "\n[figure retrograde]\ntask = planet\nperiod = -20000\nlat = -20\nlon = 179\n"
          /* The Strait of Gibraltar from 2000 km up; the flight on the far
           * side. */
          "\n[figure gibraltar]\ntask = planet\nlat = -36\nlon = 174.4\nview_lat = 36\n"
          "view_lon = -5.6\nview_distance = 8371000\n"
          "\n[animation turning]\ntask = planet\nperiod = 20000\nview_distance = 3e7\n"
          "frames = 7\n",
          f);
    fclose(f);
    snprintf(args, sizeof args, "-q -o '%s' '%s'", dir, path);
    CHECK(run_apogee(args) == 0, "apogee renders %s", path);
    snprintf(path, sizeof path, "%s/globe/summary.json", dir);
    cJSON *summary = json_load(path);
    CHECK(summary != NULL, "%s loads", path);

    static const char *const marked[] = {"defaults",   "vertical",   "south-west", "whole",
                                         "view-set",   "near-limb",  "north-pole", "south-pole",
                                         "high",       "close",      "retrograde"};
    for (size_t i = 0; summary && i < sizeof marked / sizeof *marked; i++) {
        struct shot s;
        if (load_shot(dir, marked[i], summary, &s) == 0) {
            check_markers(&s);
            free_shot(&s);
        }
    }
    /* The far side (near-limb, whose markers check 1 found, is the
     * control). */
    static const char *const hidden[] = {"antipode", "beyond-limb"};
    for (size_t i = 0; summary && i < 2; i++) {
        struct shot s;
        if (load_shot(dir, hidden[i], summary, &s) == 0) {
            double x, y;
            double z = project_ll(&s, item_param(s.item, "lat"), item_param(s.item, "lon"),
                                  item_param(s.item, "R_planet"), &x, &y);
            CHECK(z > 0 && x > s.left && x < s.right && y > s.top && y < s.bottom,
                  "%s: the launch point projects into the panel (behind the globe)", s.name);
            check_hidden(&s);
            free_shot(&s);
        }
    }
    static const char *const whole[] = {"silhouette", "whole"};
    for (size_t i = 0; summary && i < 2; i++) {
        struct shot s;
        if (load_shot(dir, whole[i], summary, &s) == 0) {
            check_silhouette(&s);
            free_shot(&s);
        }
    }
    {
        struct shot s;
        struct coast c;
        CHECK(load_coast(root, &c) == 0, "data/land-110m.txt loads");
        if (summary && c.lines && load_shot(dir, "gibraltar", summary, &s) == 0) {
            coastline(&s, &c);
            free_shot(&s);
        }
        free_coast(&c);
    }
    if (summary)
        check_turning(dir, summary);
    char atl[32] = "none within 12";
    if (isfinite(nearest_atlantic_ink))
        snprintf(atl, sizeof atl, "%.2f", nearest_atlantic_ink);
    printf("worst: camera against the view keys %.2g px; markers %.3f px; far-side colour "
           "%.2f; silhouette %.3f px; coastline: named vertices %.3f px, all vertices %.3f px, "
           "ink from the coastline %.3f px; nearest ink to the Atlantic point: %s px\n",
           worst_camera, worst_marker, most_green, worst_limb, worst_coast_named,
           worst_coast_vertex, worst_coast_stray, atl);
    cJSON_Delete(summary);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (!getenv("KEEP") && system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    else if (getenv("KEEP"))
        printf("kept %s\n", dir);
    return check_report("test_globe_image");
}
