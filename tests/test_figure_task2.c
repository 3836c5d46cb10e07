/* Task 2 image test: render the shipped scene, decode the PNG, and check
 * with the panel mapping from summary.json that
 *  - the curve is where y(x) puts it: per column, the curve's centre lies
 *    within 1 px of the analytic curve, and no curve pixel strays further
 *    than the stroke's half width plus 1 px;
 *  - it covers its whole x span with no gap;
 *  - the apogee marker is centred on (x_a, y_a) within 1 px;
 *  - its edges are antialiased with many intensity levels (>= 8).
 * The same checks run against a deliberately shifted curve must fail, so
 * the test is known to be able to fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "image.h"

static const int BLUE[3] = {0, 114, 178}, VERMILLION[3] = {213, 94, 0};

struct curve {
    double *px, *py; /* dense samples of the analytic curve, in pixels */
    size_t n;
};

static double curve_distance(const struct curve *c, double x, double y)
{
    double best = INFINITY;
    for (size_t i = 0; i + 1 < c->n; i++) {
        if (fmin(c->px[i], c->px[i + 1]) > x + 8 || fmax(c->px[i], c->px[i + 1]) < x - 8)
            continue;
        double ax = c->px[i], ay = c->py[i], bx = c->px[i + 1], by = c->py[i + 1];
        double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double d = hypot(ax + t * dx - x, ay + t * dy - y);
        if (d < best)
            best = d;
    }
    return best;
}

struct placement {
    int columns, gaps, centre_off, stray;
    double worst_centre, worst_stray;
};

static int masked(const struct mapping *m, int x, int y, double marks[][2], int nm)
{
    if (in_legend(m, x, y, 3))
        return 1;
    for (int k = 0; k < nm; k++)
        if (hypot(x + 0.5 - marks[k][0], y + 0.5 - marks[k][1]) < 14)
            return 1;
    return 0;
}

static struct placement check_placement(const struct image *im, const struct mapping *m,
                                        const struct curve *c, double x_from, double x_to,
                                        double marks[][2], int nm, double stray_limit)
{
    struct placement r = {0};
    for (int X = (int)ceil(x_from) + 1; X < (int)floor(x_to) - 1; X++) {
        double sw = 0, sy = 0;
        int strong = 0, skip = 0;
        for (int Y = (int)m->top + 1; Y < (int)m->bottom - 1; Y++) {
            if (masked(m, X, Y, marks, nm)) {
                double a = colour_alpha(im, X, Y, BLUE[0], BLUE[1], BLUE[2]);
                if (a > 0)
                    skip = 1; /* the curve runs under a marker or the legend */
                continue;
            }
            double a = colour_alpha(im, X, Y, BLUE[0], BLUE[1], BLUE[2]);
            if (a <= 0.05)
                continue;
            double d = curve_distance(c, X + 0.5, Y + 0.5);
            if (a >= 0.5 && d > stray_limit) {
                r.stray++;
                if (d > r.worst_stray)
                    r.worst_stray = d;
            }
            if (d < 6) {
                sw += a;
                sy += a * (Y + 0.5);
                strong += a >= 0.5;
            }
        }
        /* Columns where the curve itself passes under a marker or the legend
         * are hidden there by design. */
        for (size_t i = 0; i + 1 < c->n && !skip; i++)
            if (fabs(c->px[i] - (X + 0.5)) < 1 && masked(m, X, (int)c->py[i], marks, nm))
                skip = 1;
        if (skip)
            continue;
        r.columns++;
        if (!strong) {
            r.gaps++;
            if (getenv("VERBOSE"))
                fprintf(stderr, "gap at column %d\n", X);
            continue;
        }
        double d = curve_distance(c, X + 0.5, sy / sw);
        if (d > r.worst_centre)
            r.worst_centre = d;
        if (d > 1.0)
            r.centre_off++;
    }
    return r;
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-test-XXXXXX", args[4096], path[4200];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT set and a temp folder");
    if (!root)
        return check_report("test_figure_task2");
    snprintf(args, sizeof args, "-q -o '%s' '%s/scenes/task2.ini'", dir, root);
    CHECK(run_apogee(args) == 0, "apogee renders scenes/task2.ini");

    snprintf(path, sizeof path, "%s/task2/summary.json", dir);
    cJSON *sum = json_load(path);
    CHECK(sum != NULL, "summary.json parses");
    const cJSON *item = sum ? summary_item(sum, "trajectory") : NULL;
    CHECK(item != NULL, "summary has item 'trajectory'");
    struct image im;
    snprintf(path, sizeof path, "%s/task2/trajectory.png", dir);
    int loaded = image_load(path, &im) == 0;
    CHECK(loaded, "PNG decodes");
    struct mapping m;
    if (!item || !loaded || panel_mapping(item, 0, &m))
        return check_report("test_figure_task2");

    double u = item_param(item, "u"), th = item_param(item, "theta") * M_PI / 180;
    double h = item_param(item, "h"), g = item_param(item, "g");
    double R = item_quantity(item, "R"), xa = item_quantity(item, "x_apogee"),
           ya = item_quantity(item, "y_apogee");

    /* The analytic curve, computed here from the parameters. */
    struct curve c = {malloc(20001 * sizeof(double)), malloc(20001 * sizeof(double)), 20001};
    for (size_t i = 0; i < c.n; i++) {
        double x = R * (double)i / (double)(c.n - 1);
        double y = h + x * tan(th) - g * x * x / (2 * u * u * cos(th) * cos(th));
        c.px[i] = map_x(&m, x);
        c.py[i] = map_y(&m, y);
    }
    double marks[2][2] = {{map_x(&m, xa), map_y(&m, ya)}, {map_x(&m, R), map_y(&m, 0)}};
    double x0 = map_x(&m, 0), x1 = map_x(&m, R);
    struct placement p = check_placement(&im, &m, &c, x0, x1, marks, 2, 2.5);
    CHECK(p.columns > 0.9 * (x1 - x0) - 40, "checked %d columns of %.0f", p.columns, x1 - x0);
    CHECK(p.gaps == 0, "%d columns without the curve", p.gaps);
    CHECK(p.centre_off == 0, "%d columns with the curve's centre more than 1 px off "
          "(worst %.2f px)", p.centre_off, p.worst_centre);
    CHECK(p.stray == 0, "%d curve pixels further than 2.5 px (worst %.2f)", p.stray,
          p.worst_stray);
    printf("placement: %d columns, worst centre offset %.3f px\n", p.columns, p.worst_centre);

    /* Sensitivity: the same check against a curve 2 px lower must fail. */
    for (size_t i = 0; i < c.n; i++)
        c.py[i] += 2;
    struct placement q = check_placement(&im, &m, &c, x0, x1, marks, 2, 2.5);
    CHECK(q.centre_off > p.columns / 2, "a 2 px shift is detected (%d columns)", q.centre_off);

    /* Apogee marker: centroid of vermillion pixels near it. */
    double sx = 0, sy = 0, sw = 0;
    for (int Y = (int)marks[0][1] - 20; Y < (int)marks[0][1] + 20; Y++)
        for (int X = (int)marks[0][0] - 20; X < (int)marks[0][0] + 20; X++) {
            double a = colour_alpha(&im, X, Y, VERMILLION[0], VERMILLION[1], VERMILLION[2]);
            if (a < 0.5)
                continue;
            sx += a * (X + 0.5);
            sy += a * (Y + 0.5);
            sw += a;
        }
    CHECK(sw > 20, "apogee marker found (%.0f px)", sw);
    double ex = sx / sw - marks[0][0], ey = sy / sw - marks[0][1];
    CHECK(hypot(ex, ey) <= 1.0, "apogee marker off by (%.2f, %.2f) px", ex, ey);
    printf("apogee marker: off by (%.3f, %.3f) px\n", ex, ey);

    /* Antialiasing: intensity levels on the curve's edge over its rising
     * part (x from 5% to 30% of R). */
    int seen[256] = {0}, levels = 0;
    for (int X = (int)map_x(&m, 0.05 * R); X < (int)map_x(&m, 0.3 * R); X++)
        for (int Y = (int)m.top; Y < (int)m.bottom; Y++) {
            double a = colour_alpha(&im, X, Y, BLUE[0], BLUE[1], BLUE[2]);
            if (a > 0.04 && a < 0.96 && curve_distance(&c, X + 0.5, Y + 0.5 - 2) < 4) {
                int v = px(&im, X, Y, 0);
                if (!seen[v]++)
                    levels++;
            }
        }
    CHECK(levels >= 8, "only %d intensity levels on the edge", levels);
    printf("antialiasing: %d distinct edge levels\n", levels);

    /* RDP on this curve at 0.25 px keeps at most a fifth of the points. */
    const cJSON *s0 = cJSON_GetArrayItem(cJSON_GetObjectItem(item, "series"), 0);
    double pts = cJSON_GetObjectItem(s0, "points")->valuedouble;
    double kept = cJSON_GetObjectItem(s0, "kept")->valuedouble;
    double dev = cJSON_GetObjectItem(s0, "max_dev_px")->valuedouble;
    CHECK(kept <= 0.2 * pts, "RDP kept %.0f of %.0f", kept, pts);
    CHECK(dev <= 0.25, "RDP deviation %.3f px", dev);

    free(c.px);
    free(c.py);
    image_free(&im);
    cJSON_Delete(sum);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_figure_task2");
}
