/* Image tests for tasks 3, 5, 7, 9 and 10: render the shipped scenes, decode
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
                 GREEN[3] = {0, 151, 110}, ORANGE[3] = {177, 122, 0};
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
    o.require_coverage = 0; /* long dashes */
    o.centre_limit = 1.5;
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
        if (k == 1 || k == 3) { /* long dashes, dots */
            o.require_coverage = 0;
            o.centre_limit = 1.5;
        }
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
    /* Ordered angles: the sequential map's colours, as summary.json gives
     * them (the curves' places are what is checked). */
    int colour_of[6][3];
    const int *colours[6];
    for (int k = 0; k < n && k < 6; k++) {
        char label[16];
        snprintf(label, sizeof label, "y_%d", k);
        const cJSON *s, *series = cJSON_GetObjectItemCaseSensitive(f.item, "series");
        cJSON_ArrayForEach(s, series) {
            const cJSON *l = cJSON_GetObjectItemCaseSensitive(s, "label");
            if (cJSON_IsString(l) && strcmp(l->valuestring, label) == 0)
                for (int c = 0; c < 3; c++)
                    colour_of[k][c] = cJSON_GetArrayItem(
                        cJSON_GetObjectItemCaseSensitive(s, "color"), c)->valueint;
        }
        colours[k] = colour_of[k];
    }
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

/* The air of task 10, from docs/tasks.md: rho(y) / rho0 is exp(-y / H)
 * (isothermal), or the U.S. Standard Atmosphere 1976 over 1.225 (isa); NULL
 * air is constant. */
struct air {
    int isa;
    double H;
};

/* The 1976 standard's density at geometric height y, from its own
 * constants: seven layers in geopotential height, the barometric formula in
 * each (exponential where the lapse rate is 0), 0 above 86 km. */
static double isa_density(double y)
{
    static const double zb[7] = {0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3},
                        L[7] = {-6.5e-3, 0, 1e-3, 2.8e-3, 0, -2.8e-3, -2e-3};
    const double r0 = 6356.766e3, g0 = 9.80665, Rs = 8.31432, M = 0.0289644;
    if (y > 86e3)
        return 0;
    double z = r0 * fmax(y, 0) / (r0 + fmax(y, 0)), T = 288.15, p = 101325;
    for (int i = 0; i < 7; i++) {
        double top = i < 6 ? zb[i + 1] : INFINITY, dz = fmin(z, top) - zb[i];
        double Tn = T + L[i] * dz;
        p = L[i] == 0 ? p * exp(-g0 * M * dz / (Rs * T)) : p * pow(T / Tn, g0 * M / (Rs * L[i]));
        T = Tn;
        if (z <= top)
            break;
    }
    return p * M / (Rs * T);
}

static double air_ratio(const struct air *a, double y)
{
    if (!a)
        return 1;
    return a->isa ? isa_density(y) / 1.225 : exp(-fmax(y, 0) / a->H);
}

/* Our own RK4 of the drag equations with a small step; the drag constant
 * is k rho(y) / rho0. */
static size_t drag_reference(double u, double th, double h, double g, double k,
                             const struct air *air, double *t, double *x, double *y, double *vx,
                             double *vy, size_t cap)
{
    double dt = 1e-4, s[4] = {0, h, u * cos(th), u * sin(th)};
    size_t n = 0, stride = 5;
    for (long i = 0; n < cap; i++) {
        /* Every stride-th step, and the first below ground (the last). */
        if (i % (long)stride == 0 || s[1] < 0) {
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
            double kv = k * air_ratio(air, tmp[1]) * hypot(tmp[2], tmp[3]);
            ks[st][0] = tmp[2];
            ks[st][1] = tmp[3];
            ks[st][2] = -kv * tmp[2];
            ks[st][3] = -g - kv * tmp[3];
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
    size_t n = drag_reference(u, th, h, g, k, NULL, t, x, y, vx, vy, cap);
    size_t nf = drag_reference(u, th, h, g, 0, NULL, ft, fx, fy, fvx, fvy, cap);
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

/* Our task 10 drag flights: at constant rho0 (c*), in thinning air (a*),
 * and their apogees. */
struct t10_ref {
    double *buf, *ct, *cx, *cy, *at, *ax, *ay;
    size_t nc, na;
    double ya_c, ya_a;
};

/* Keep about `keep` of n samples (every k-th, and the last): sub-pixel
 * spacing still, and the curve checks stay fast. */
static size_t thin_out(double *t, double *x, double *y, size_t n, size_t keep)
{
    size_t k = n / keep + 1, m = 0;
    for (size_t i = 0; i < n; i += k, m++) {
        t[m] = t[i];
        x[m] = x[i];
        y[m] = y[i];
    }
    if ((n - 1) % k) {
        t[m] = t[n - 1];
        x[m] = x[n - 1];
        y[m++] = y[n - 1];
    }
    return m;
}

/* Where the polyline's last segment, which ends below ground, crosses y = 0. */
static double landing_x(const double *x, const double *y, size_t n)
{
    double x0 = x[n - 2], y0 = y[n - 2], x1 = x[n - 1], y1 = y[n - 1];
    return x0 + (x1 - x0) * y0 / (y0 - y1);
}

/* Task 10's drag flights for an item of the shipped scene, with our RK4,
 * checked against the item's ranges, then thinned to curves without the
 * sample below ground. r->buf is allocated (the caller frees it). */
static int t10_reference(const cJSON *item, const struct air *air, struct t10_ref *r)
{
    double u = item_param(item, "u"), th = item_param(item, "theta") * D2R;
    double h = item_param(item, "h"), g = item_param(item, "g");
    double k = item_param(item, "cd") * item_param(item, "rho0") * item_param(item, "A") /
               (2 * item_param(item, "m"));
    size_t cap = 400000;
    double *b = r->buf = malloc(10 * cap * sizeof *b);
    r->ct = b, r->cx = b + cap, r->cy = b + 2 * cap, r->at = b + 5 * cap, r->ax = b + 6 * cap;
    r->ay = b + 7 * cap;
    r->nc = drag_reference(u, th, h, g, k, NULL, r->ct, r->cx, r->cy, b + 3 * cap, b + 4 * cap,
                           cap);
    r->na = drag_reference(u, th, h, g, k, air, r->at, r->ax, r->ay, b + 8 * cap, b + 9 * cap,
                           cap);
    int ok = r->cy[r->nc - 1] < 0 && r->ay[r->na - 1] < 0;
    CHECK(ok, "task 10 reference flights land within %zu samples", cap);
    if (!ok)
        return -1;
    /* The ranges against ours, landing between the last two samples
     * (0.5 ms apart): within a metre. */
    double Rc = item_quantity(item, "R_const"), Ra = item_quantity(item, "R_alt");
    double xc = landing_x(r->cx, r->cy, r->nc), xa = landing_x(r->ax, r->ay, r->na);
    CHECK(fabs(Rc - xc) < 1 && fabs(Ra - xa) < 1, "task 10 ranges %g, %g against ours %g, %g",
          Rc, Ra, xc, xa);
    printf("%-28s R_const off by %.2g m, R_alt by %.2g m\n", "task 10 ranges", fabs(Rc - xc),
           fabs(Ra - xa));
    r->ya_c = r->ya_a = -INFINITY;
    for (size_t i = 0; i < r->nc; i++)
        r->ya_c = fmax(r->ya_c, r->cy[i]);
    for (size_t i = 0; i < r->na; i++)
        r->ya_a = fmax(r->ya_a, r->ay[i]);
    /* The curves: without the sample below ground. */
    r->nc = thin_out(r->ct, r->cx, r->cy, r->nc - 1, 20000);
    r->na = thin_out(r->at, r->ax, r->ay, r->na - 1, 20000);
    return 0;
}

/* The density panel: rho0 along the constant path, rho0 air_ratio(y) along
 * the thinning one, each to its apogee, marked there. */
static void t10_density(const char *tag, struct fig *f, const struct air *air,
                        const struct t10_ref *r)
{
    struct mapping m;
    CHECK(panel_mapping(f->item, 1, &m) == 0, "%s: panel 2", tag);
    double rho0 = item_param(f->item, "rho0");
    enum { ND = 2000 };
    double dy[ND], dr[ND], cyc[2] = {0, r->ya_c}, cr[2] = {rho0, rho0};
    for (int i = 0; i < ND; i++) {
        dy[i] = r->ya_a * i / (ND - 1);
        dr[i] = rho0 * air_ratio(air, dy[i]);
    }
    struct curve_px dens, flat;
    curve_map(&dens, &m, dy, dr, ND);
    curve_map(&flat, &m, cyc, cr, 2);
    double marks[2][2] = {{map_x(&m, r->ya_c), map_y(&m, rho0)},
                          {map_x(&m, r->ya_a), map_y(&m, rho0 * air_ratio(air, r->ya_a))}};
    char what[64];
    struct placement_opts o = hue(VERMILLION, m.left, marks[1][0]);
    o.others = &flat;
    o.nothers = 1;
    o.marks = marks;
    o.nmarks = 2;
    o.require_coverage = 0; /* long dashes */
    o.centre_limit = 1.5;
    snprintf(what, sizeof what, "%s density, thinning", tag);
    report(what, check_curve(&f->im, &m, &dens, &o), 300);
    o = hue(BLUE, m.left, marks[0][0]);
    o.others = &dens;
    o.nothers = 1;
    o.marks = marks;
    o.nmarks = 2;
    snprintf(what, sizeof what, "%s density, constant", tag);
    report(what, check_curve(&f->im, &m, &flat, &o), 300);
    snprintf(what, sizeof what, "%s apogee, constant", tag);
    check_marker(what, &f->im, COLOUR_HUE, BLUE, marks[0][0], marks[0][1], 9);
    snprintf(what, sizeof what, "%s apogee, thinning", tag);
    check_marker(what, &f->im, COLOUR_HUE, VERMILLION, marks[1][0], marks[1][1], 9);
    curve_free(&dens);
    curve_free(&flat);
}

/* Task 10's trajectories panel: no drag (dashed), drag at rho0, drag in
 * thinning air; `solid` 0 checks the dashed drag-free curve alone (where
 * the drag curves run within a few pixels of each other, no column of
 * theirs is clear of the other). */
static void t10_trajectories(const char *tag, struct fig *f, const struct t10_ref *r,
                             int solid)
{
    struct mapping m;
    CHECK(panel_mapping(f->item, 0, &m) == 0, "%s: panel 1", tag);
    double u = item_param(f->item, "u"), th = item_param(f->item, "theta") * D2R;
    double h = item_param(f->item, "h"), g = item_param(f->item, "g");
    struct curve_px c[3];
    flight(&m, u, th, h, g, 0, &c[0]);
    curve_map(&c[1], &m, r->cx, r->cy, r->nc);
    curve_map(&c[2], &m, r->ax, r->ay, r->na);
    const int *colours[3] = {ORANGE, BLUE, VERMILLION};
    const char *names[3] = {"no drag", "rho0", "thinning"};
    for (int j = 0; j < (solid ? 3 : 1); j++) {
        struct curve_px others[2];
        size_t no = 0;
        for (int i = 0; i < 3; i++)
            if (i != j)
                others[no++] = c[i];
        struct placement_opts o = hue(colours[j], m.left, m.right);
        o.others = others;
        o.nothers = no;
        if (j == 0 || j == 2) { /* dashed, long dashes */
            o.require_coverage = 0;
            o.centre_limit = 1.5;
        }
        char what[64];
        snprintf(what, sizeof what, "%s %s", tag, names[j]);
        /* The constant-density path is short and shares its climb with
         * the others: few of its columns are clear of them. */
        report(what, check_curve(&f->im, &m, &c[j], &o), j == 0 ? 300 : j == 1 ? 15 : 100);
    }
    if (solid) {
        /* The same check against the thinning-air curve moved 2 px down
         * must fail. */
        struct curve_px others[2] = {c[0], c[1]};
        struct placement_opts o = hue(VERMILLION, m.left, m.right);
        o.others = others;
        o.nothers = 2;
        for (size_t i = 0; i < c[2].n; i++)
            c[2].y[i] += 2;
        struct placement shifted = check_curve(&f->im, &m, &c[2], &o);
        CHECK(shifted.centre_off > shifted.columns / 2, "%s: a 2 px shift goes unnoticed "
              "(%d of %d)", tag, shifted.centre_off, shifted.columns);
    }
    for (int i = 0; i < 3; i++)
        curve_free(&c[i]);
}

/* Task 10: the isothermal shell (H = R T0 / (M g) with docs/tasks.md's
 * constants) and the Paris gun in the 1976 standard atmosphere. */
static void task10(const char *dir)
{
    struct fig f;
    struct t10_ref r;
    if (load_fig(dir, "task10", "atmosphere", &f) == 0) {
        double H = 8.314462618 * item_param(f.item, "T0") / (0.0289644 * item_param(f.item, "g"));
        CHECK(fabs(item_quantity(f.item, "H") - H) < 1e-9 * H, "task 10 H");
        struct air air = {0, H};
        if (t10_reference(f.item, &air, &r) == 0) {
            t10_trajectories("task 10", &f, &r, 0);
            t10_density("task 10", &f, &air, &r);
        }
        free(r.buf);
        free_fig(&f);
    }
    if (load_fig(dir, "task10", "paris-gun", &f) == 0) {
        CHECK(fabs(isa_density(0) - 1.2249992) < 1e-7, "our ISA at 0: %.9f", isa_density(0));
        struct air air = {1, 0};
        if (t10_reference(f.item, &air, &r) == 0) {
            t10_trajectories("task 10 isa", &f, &r, 1);
            t10_density("task 10 isa", &f, &air, &r);
        }
        free(r.buf);
        free_fig(&f);
    }
}

int main(void)
{
    const char *root = getenv("SOURCE_ROOT");
    char dir[] = "/tmp/apogee-figs-XXXXXX", args[4096];
    CHECK(root && mkdtemp(dir), "SOURCE_ROOT and a temp folder");
    if (!root)
        return check_report("test_figures");
    snprintf(args, sizeof args, "-q -o '%s' '%s/scenes/task3.ini' '%s/scenes/task5.ini' "
             "'%s/scenes/task7.ini' '%s/scenes/task9.ini' '%s/scenes/task10.ini'", dir, root,
             root, root, root, root);
    CHECK(run_apogee(args) == 0, "apogee renders the scenes");
    task3(dir);
    task5(dir);
    task7(dir);
    task9(dir);
    task10(dir);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_figures");
}
