/* Image tests for tasks 3, 5, 7 and 9: render the shipped scenes, decode
 * the PNGs, and check that curves and markers are where the numbers put
 * them, within 1 px, using each panel's mapping from summary.json. The
 * expected curves are computed here from the parameters (closed forms, and
 * an RK4 integration of our own for drag), not taken from the program. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "image.h"
#include "placement.h"

static const int BLUE[3] = {0, 114, 178}, VERMILLION[3] = {213, 94, 0},
                 GREEN[3] = {0, 158, 115}, ORANGE[3] = {230, 159, 0}, SKY[3] = {86, 180, 233},
                 PURPLE[3] = {204, 121, 167};
static const double D2R = M_PI / 180;

#define NS 4000

struct fig {
    cJSON *summary;
    const cJSON *item;
    struct image im;
};

static int load_fig(const char *dir, const char *scene, const char *name, struct fig *f)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s/summary.json", dir, scene);
    f->summary = json_load(path);
    f->item = f->summary ? summary_item(f->summary, name) : NULL;
    snprintf(path, sizeof path, "%s/%s/%s.png", dir, scene, name);
    int ok = f->item && image_load(path, &f->im) == 0;
    CHECK(ok, "%s/%s.png and its summary load", scene, name);
    return ok ? 0 : -1;
}

static void free_fig(struct fig *f)
{
    image_free(&f->im);
    cJSON_Delete(f->summary);
}

/* A drag-free flight from (0, h), sampled in time up to t_end (or landing). */
static void flight(const struct mapping *m, double u, double th, double h, double g,
                   double t_end, struct curve_px *c)
{
    double x[NS], y[NS];
    double T = (u * sin(th) + sqrt(pow(u * sin(th), 2) + 2 * g * h)) / g;
    if (t_end > 0)
        T = t_end;
    for (int i = 0; i < NS; i++) {
        double t = T * i / (NS - 1);
        x[i] = u * cos(th) * t;
        y[i] = h + u * sin(th) * t - 0.5 * g * t * t;
    }
    curve_map(c, m, x, y, NS);
}

static void report(const char *what, struct placement p, int need_columns)
{
    CHECK(p.columns >= need_columns, "%s: only %d columns could be checked", what, p.columns);
    CHECK(p.gaps == 0, "%s: %d columns without the curve", what, p.gaps);
    CHECK(p.centre_off == 0, "%s: %d columns off by more than 1 px (worst %.2f)", what,
          p.centre_off, p.worst_centre);
    CHECK(p.stray == 0, "%s: %d pixels stray (worst %.2f px)", what, p.stray, p.worst_stray);
    printf("%-28s %5d columns, worst centre %.3f px\n", what, p.columns, p.worst_centre);
}

static struct placement_opts hue(const int c[3], double from, double to)
{
    struct placement_opts o;
    memset(&o, 0, sizeof o);
    o.test = COLOUR_HUE;
    memcpy(o.colour, c, sizeof o.colour);
    o.stray_limit = 2.6;
    o.require_coverage = 1;
    o.x_from = from;
    o.x_to = to;
    o.mark_radius = 16;
    return o;
}

static void check_marker(const char *what, const struct image *im, enum colour_test t,
                         const int colour[3], double cx, double cy, double r)
{
    struct placement_opts o;
    memset(&o, 0, sizeof o);
    o.test = t;
    if (colour)
        memcpy(o.colour, colour, sizeof o.colour);
    double x, y;
    double w = blob_centre(im, &o, cx, cy, r, &x, &y);
    CHECK(w > 10, "%s: marker not found near (%.1f, %.1f)", what, cx, cy);
    CHECK(hypot(x - cx, y - cy) <= 1.0, "%s: marker at (%.2f, %.2f), expected (%.2f, %.2f)",
          what, x, y, cx, cy);
    printf("%-28s marker off by %.3f px\n", what, hypot(x - cx, y - cy));
}

static void task3(const char *dir)
{
    struct fig f;
    if (load_fig(dir, "task3", "target", &f))
        return;
    struct mapping m;
    panel_mapping(f.item, 0, &m);
    double X = item_param(f.item, "X"), Y = item_param(f.item, "Y"), u = item_param(f.item, "u");
    double g = item_param(f.item, "g"), h = item_param(f.item, "h");
    struct curve_px low, high, minc;
    flight(&m, u, item_quantity(f.item, "theta_low") * D2R, h, g, 0, &low);
    flight(&m, u, item_quantity(f.item, "theta_high") * D2R, h, g, 0, &high);
    flight(&m, item_quantity(f.item, "u_min"), item_quantity(f.item, "theta_min") * D2R, h, g,
           0, &minc);
    double marks[1][2] = {{map_x(&m, X), map_y(&m, Y)}};
    struct curve_px others[2];

    struct placement_opts o = hue(BLUE, m.left, m.right);
    others[0] = high;
    others[1] = minc;
    o.others = others;
    o.nothers = 2;
    o.marks = marks;
    o.nmarks = 1;
    report("task 3 low ball", check_curve(&f.im, &m, &low, &o), 600);
    /* The same check against the curve moved 2 px down must fail. */
    for (size_t i = 0; i < low.n; i++)
        low.y[i] += 2;
    struct placement shifted = check_curve(&f.im, &m, &low, &o);
    CHECK(shifted.centre_off > shifted.columns / 2, "a 2 px shift goes unnoticed (%d of %d)",
          shifted.centre_off, shifted.columns);
    for (size_t i = 0; i < low.n; i++)
        low.y[i] -= 2;

    o = hue(VERMILLION, m.left, m.right);
    others[0] = low;
    others[1] = minc;
    o.others = others;
    o.nothers = 2;
    o.marks = marks;
    o.nmarks = 1;
    report("task 3 high ball", check_curve(&f.im, &m, &high, &o), 300);

    o = hue(GREEN, m.left, m.right);
    others[0] = low;
    others[1] = high;
    o.others = others;
    o.nothers = 2;
    o.marks = marks;
    o.nmarks = 1;
    o.require_coverage = 0; /* dashed */
    o.centre_limit = 1.5;
    report("task 3 minimum speed", check_curve(&f.im, &m, &minc, &o), 300);

    check_marker("task 3 target", &f.im, COLOUR_BLACK, NULL, marks[0][0], marks[0][1], 10);
    curve_free(&low);
    curve_free(&high);
    curve_free(&minc);
    free_fig(&f);
}

static void task5(const char *dir)
{
    struct fig f;
    if (load_fig(dir, "task5", "envelope", &f))
        return;
    struct mapping m;
    panel_mapping(f.item, 0, &m);
    double X = item_param(f.item, "X"), Y = item_param(f.item, "Y"), u = item_param(f.item, "u");
    double g = item_param(f.item, "g"), h = item_param(f.item, "h");
    double Rmax = u / g * sqrt(u * u + 2 * g * h);
    /* Expected curves from the closed forms. */
    struct curve_px c[5];
    flight(&m, u, item_quantity(f.item, "theta_max") * D2R, h, g, 0, &c[0]);
    flight(&m, u, item_quantity(f.item, "theta_high") * D2R, h, g, 0, &c[1]);
    flight(&m, u, item_quantity(f.item, "theta_low") * D2R, h, g, 0, &c[2]);
    double Yp = Y - h, umin = sqrt(g * (Yp + hypot(X, Yp)));
    flight(&m, umin, atan(umin * umin / (g * X)), h, g, 0, &c[3]);
    double ex[NS], ey[NS];
    for (int i = 0; i < NS; i++) {
        ex[i] = Rmax * i / (NS - 1);
        ey[i] = h + u * u / (2 * g) - g * ex[i] * ex[i] / (2 * u * u);
    }
    curve_map(&c[4], &m, ex, ey, NS);
    CHECK(fabs(item_quantity(f.item, "R_max") - Rmax) < 1e-9 * Rmax, "R_max");

    double marks[2][2] = {{map_x(&m, X), map_y(&m, Y)}, {map_x(&m, 0), map_y(&m, h)}};
    const int *colours[4] = {GREEN, VERMILLION, BLUE, ORANGE};
    const char *names[4] = {"task 5 maximum range", "task 5 high ball", "task 5 low ball",
                            "task 5 minimum speed"};
    for (int k = 0; k < 4; k++) {
        struct curve_px others[4];
        size_t n = 0;
        for (int j = 0; j < 5; j++)
            if (j != k)
                others[n++] = c[j];
        struct placement_opts o = hue(colours[k], m.left, m.right);
        o.others = others;
        o.nothers = n;
        o.marks = marks;
        o.nmarks = 2;
        o.min_alpha = 0.25; /* the shaded region tints the background */
        report(names[k], check_curve(&f.im, &m, &c[k], &o), 150);
    }
    /* The dashed bounding parabola, in black, clear of the ground line. */
    struct curve_px others[4] = {c[0], c[1], c[2], c[3]};
    struct placement_opts o = hue(BLUE, m.left, map_x(&m, 0.95 * Rmax));
    o.test = COLOUR_BLACK;
    o.require_coverage = 0;
    o.centre_limit = 1.5;
    o.others = others;
    o.nothers = 4;
    o.marks = marks;
    o.nmarks = 2;
    report("task 5 bounding parabola", check_curve(&f.im, &m, &c[4], &o), 400);
    check_marker("task 5 target", &f.im, COLOUR_BLACK, NULL, marks[0][0], marks[0][1], 10);
    for (int k = 0; k < 5; k++)
        curve_free(&c[k]);
    free_fig(&f);
}

static void task7(const char *dir)
{
    struct fig f;
    if (load_fig(dir, "task7", "rangetime", &f))
        return;
    struct mapping m0, m1;
    panel_mapping(f.item, 0, &m0);
    panel_mapping(f.item, 1, &m1);
    double u = item_param(f.item, "u"), g = item_param(f.item, "g"), h = item_param(f.item, "h");
    double t_end = item_param(f.item, "t_end");
    const cJSON *angles = cJSON_GetObjectItem(cJSON_GetObjectItem(f.item, "params"), "angles");
    int n = cJSON_GetArraySize(angles);
    CHECK(n == 6, "six angles");
    if (n != 6) {
        free_fig(&f);
        return;
    }
    const int *colours[6] = {BLUE, VERMILLION, GREEN, ORANGE, SKY, PURPLE};
    struct curve_px yx[6], rt[6];
    for (int k = 0; k < n; k++) {
        double th = cJSON_GetArrayItem(angles, k)->valuedouble * D2R;
        flight(&m1, u, th, h, g, t_end, &yx[k]);
        double t[NS], r[NS];
        for (int i = 0; i < NS; i++) {
            t[i] = t_end * i / (NS - 1);
            double x = u * cos(th) * t[i], y = u * sin(th) * t[i] - 0.5 * g * t[i] * t[i];
            r[i] = hypot(x, y);
        }
        curve_map(&rt[k], &m0, t, r, NS);
    }
    /* Extrema markers, from the closed form computed here. */
    double marks0[12][2], marks1[12][2];
    size_t nm = 0;
    for (int k = 0; k < n; k++) {
        double th = cJSON_GetArrayItem(angles, k)->valuedouble * D2R, s = sin(th);
        double disc = s * s - 8.0 / 9.0;
        if (disc <= 0)
            continue;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double t = 1.5 * u / g * (s + sgn * sqrt(disc));
            double x = u * cos(th) * t, y = u * s * t - 0.5 * g * t * t;
            marks0[nm][0] = map_x(&m0, t);
            marks0[nm][1] = map_y(&m0, hypot(x, y));
            marks1[nm][0] = map_x(&m1, x);
            marks1[nm][1] = map_y(&m1, h + y);
            nm++;
        }
    }
    CHECK(nm == 4, "two angles with extrema (78 and 85 degrees): %zu markers", nm);
    for (int k = 0; k < n; k++) {
        struct curve_px others[5];
        size_t no = 0;
        for (int j = 0; j < n; j++)
            if (j != k)
                others[no++] = yx[j];
        struct placement_opts o = hue(colours[k], m1.left, m1.right);
        o.others = others;
        o.nothers = no;
        o.marks = marks1;
        o.nmarks = nm;
        char what[64];
        snprintf(what, sizeof what, "task 7 y(x), angle %d", k + 1);
        /* The steepest curves run close to their neighbours all the way:
         * fewer columns are clear of them. */
        report(what, check_curve(&f.im, &m1, &yx[k], &o), k < 5 ? 20 : 0);
        no = 0;
        for (int j = 0; j < n; j++)
            if (j != k)
                others[no++] = rt[j];
        o = hue(colours[k], m0.left, m0.right);
        o.others = others;
        o.nothers = no;
        o.marks = marks0;
        o.nmarks = nm;
        snprintf(what, sizeof what, "task 7 r(t), angle %d", k + 1);
        report(what, check_curve(&f.im, &m0, &rt[k], &o), 20);
    }
    for (size_t i = 0; i < nm; i++) {
        check_marker("task 7 r(t) extremum", &f.im, COLOUR_BLACK, NULL, marks0[i][0],
                     marks0[i][1], 9);
        check_marker("task 7 y(x) extremum", &f.im, COLOUR_BLACK, NULL, marks1[i][0],
                     marks1[i][1], 9);
    }
    for (int k = 0; k < n; k++) {
        curve_free(&yx[k]);
        curve_free(&rt[k]);
    }
    free_fig(&f);
}

/* Our own RK4 of the drag equations with a small step. */
static size_t drag_reference(double u, double th, double h, double g, double k, double *t,
                             double *x, double *y, double *vx, double *vy, size_t cap)
{
    double dt = 1e-4, s[4] = {0, h, u * cos(th), u * sin(th)};
    size_t n = 0, stride = 5;
    for (long i = 0; n < cap; i++) {
        if (i % (long)stride == 0) {
            t[n] = i * dt;
            x[n] = s[0];
            y[n] = s[1];
            vx[n] = s[2];
            vy[n] = s[3];
            n++;
        }
        if (s[1] < 0)
            break;
        double k1[4], k2[4], k3[4], k4[4], tmp[4];
        double *ks[4] = {k1, k2, k3, k4};
        for (int st = 0; st < 4; st++) {
            const double *base = s;
            double f = st == 0 ? 0 : st == 3 ? 1 : 0.5;
            for (int j = 0; j < 4; j++)
                tmp[j] = base[j] + (st ? f * dt * ks[st - 1][j] : 0);
            double v = hypot(tmp[2], tmp[3]);
            ks[st][0] = tmp[2];
            ks[st][1] = tmp[3];
            ks[st][2] = -k * v * tmp[2];
            ks[st][3] = -g - k * v * tmp[3];
        }
        for (int j = 0; j < 4; j++)
            s[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return n;
}

static void task9(const char *dir)
{
    struct fig f;
    if (load_fig(dir, "task9", "drag", &f))
        return;
    double u = item_param(f.item, "u"), th = item_param(f.item, "theta") * D2R;
    double h = item_param(f.item, "h"), g = item_param(f.item, "g");
    double k = item_param(f.item, "cd") * item_param(f.item, "rho") * item_param(f.item, "A") /
               (2 * item_param(f.item, "m"));
    CHECK(fabs(item_quantity(f.item, "k") - k) < 1e-12, "k");
    size_t cap = 20000;
    double *buf = malloc(10 * cap * sizeof *buf);
    double *t = buf, *x = buf + cap, *y = buf + 2 * cap, *vx = buf + 3 * cap, *vy = buf + 4 * cap;
    double *ft = buf + 5 * cap, *fx = buf + 6 * cap, *fy = buf + 7 * cap, *fvx = buf + 8 * cap,
           *fvy = buf + 9 * cap;
    size_t n = drag_reference(u, th, h, g, k, t, x, y, vx, vy, cap);
    size_t nf = drag_reference(u, th, h, g, 0, ft, fx, fy, fvx, fvy, cap);
    /* Trim the last sample below ground to keep curves within the data. */
    n--;
    nf--;
    double *v = malloc(n * sizeof *v), *fv = malloc(nf * sizeof *fv);
    for (size_t i = 0; i < n; i++)
        v[i] = hypot(vx[i], vy[i]);
    for (size_t i = 0; i < nf; i++)
        fv[i] = hypot(fvx[i], fvy[i]);
    const double *dxs[5] = {x, t, t, t, t}, *dys[5] = {y, y, vx, vy, v};
    const double *fxs[5] = {fx, ft, ft, ft, ft}, *fys[5] = {fy, fy, fvx, fvy, fv};
    for (int p = 0; p < 5; p++) {
        struct mapping m;
        CHECK(panel_mapping(f.item, p, &m) == 0, "panel %d", p);
        struct curve_px drag, free_c;
        curve_map(&drag, &m, dxs[p], dys[p], n);
        curve_map(&free_c, &m, fxs[p], fys[p], nf);
        struct placement_opts o = hue(BLUE, m.left, m.right);
        o.others = &free_c;
        o.nothers = 1;
        char what[64];
        snprintf(what, sizeof what, "task 9 panel %d with drag", p + 1);
        report(what, check_curve(&f.im, &m, &drag, &o), 60);
        curve_free(&drag);
        curve_free(&free_c);
    }
    free(v);
    free(fv);
    free(buf);
    free_fig(&f);
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-figs-XXXXXX", args[4096];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT and a temp folder");
    if (!root)
        return check_report("test_figures");
    snprintf(args, sizeof args, "-q -o '%s' '%s/scenes/task3.ini' '%s/scenes/task5.ini' "
             "'%s/scenes/task7.ini' '%s/scenes/task9.ini'", dir, root, root, root, root);
    CHECK(run_apogee(args) == 0, "apogee renders the scenes");
    task3(dir);
    task5(dir);
    task7(dir);
    task9(dir);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_figures");
}
