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
#include "placement.h"

static const int BLUE[3] = {0, 114, 178}, VERMILLION[3] = {213, 94, 0};

static struct placement_opts blue_curve(double x_from, double x_to, double (*marks)[2])
{
    struct placement_opts o;
    memset(&o, 0, sizeof o);
    o.test = COLOUR_HUE;
    memcpy(o.colour, BLUE, sizeof o.colour);
    o.stray_limit = 2.5;
    o.require_coverage = 1;
    o.marks = marks;
    o.nmarks = 2;
    o.mark_radius = 14;
    o.x_from = x_from;
    o.x_to = x_to;
    return o;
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

    /* The analytic curve, computed here from the parameters, and the same
     * curve 2 px lower. */
    enum { NS = 20001 };
    double *x = malloc(NS * sizeof *x), *y = malloc(NS * sizeof *y), *y2 = malloc(NS * sizeof *y2);
    double px2 = 2 * (m.y1 - m.y0) / (m.bottom - m.top); /* 2 px in data units */
    for (int i = 0; i < NS; i++) {
        x[i] = R * i / (NS - 1);
        y[i] = h + x[i] * tan(th) - g * x[i] * x[i] / (2 * u * u * cos(th) * cos(th));
        y2[i] = y[i] - px2;
    }
    struct curve_px c, shifted;
    curve_map(&c, &m, x, y, NS);
    curve_map(&shifted, &m, x, y2, NS);
    double marks[2][2] = {{map_x(&m, xa), map_y(&m, ya)}, {map_x(&m, R), map_y(&m, 0)}};
    double x0 = map_x(&m, 0), x1 = map_x(&m, R);
    struct placement_opts o = blue_curve(x0, x1, marks);
    struct placement p = check_curve(&im, &m, &c, &o);
    CHECK(p.columns > 0.9 * (x1 - x0) - 40, "checked %d columns of %.0f", p.columns, x1 - x0);
    CHECK(p.gaps == 0, "%d columns without the curve", p.gaps);
    CHECK(p.centre_off == 0, "%d columns with the curve's centre more than 1 px off "
          "(worst %.2f px)", p.centre_off, p.worst_centre);
    CHECK(p.stray == 0, "%d curve pixels further than 2.5 px (worst %.2f)", p.stray,
          p.worst_stray);
    printf("placement: %d columns, worst centre offset %.3f px\n", p.columns, p.worst_centre);

    /* Sensitivity: the same check against the curve 2 px lower must fail. */
    struct placement q = check_curve(&im, &m, &shifted, &o);
    CHECK(q.centre_off > p.columns / 2, "a 2 px shift is detected (%d columns)", q.centre_off);

    /* Apogee marker: centroid of vermillion pixels near it. */
    struct placement_opts mo = o;
    memcpy(mo.colour, VERMILLION, sizeof mo.colour);
    double bx, by;
    double sw = blob_centre(&im, &mo, marks[0][0], marks[0][1], 20, &bx, &by);
    CHECK(sw > 20, "apogee marker found (%.0f px)", sw);
    double ex = bx - marks[0][0], ey = by - marks[0][1];
    CHECK(hypot(ex, ey) <= 1.0, "apogee marker off by (%.2f, %.2f) px", ex, ey);
    printf("apogee marker: off by (%.3f, %.3f) px\n", ex, ey);

    /* Antialiasing: intensity levels on the curve's edge over its rising
     * part (x from 5% to 30% of R). */
    int seen[256] = {0}, levels = 0;
    for (int X = (int)map_x(&m, 0.05 * R); X < (int)map_x(&m, 0.3 * R); X++)
        for (int Y = (int)m.top; Y < (int)m.bottom; Y++) {
            double a = colour_alpha(&im, X, Y, BLUE[0], BLUE[1], BLUE[2]);
            if (a > 0.04 && a < 0.96 && curve_distance(&c, X + 0.5, Y + 0.5) < 4) {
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

    curve_free(&c);
    curve_free(&shifted);
    free(x);
    free(y);
    free(y2);
    image_free(&im);
    cJSON_Delete(sum);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_figure_task2");
}
