/* Sweeps (a list or start:stop:step range in a task key) rendered and read
 * back: one scene of our own, one apogee run, then
 *
 *   1. Overlay of task 2 over theta = 10:80:5: 15 series "NAME[theta..]",
 *      sweep.values 10..80 step 5; in every pixel column where a curve is
 *      clear of the others (5 px), of markers and of the legend, the pixel
 *      nearest our own y(x) = h + x tan(th) - g x^2 / (2 u^2 cos^2 th),
 *      mapped through plot_px and the panel's ranges, or one of its two
 *      vertical neighbours, is that series' colour (closer to it than to
 *      any other series' colour, within COLOUR_TOL on every channel). The
 *      15 colours differ pairwise and rise in CIELAB L* with theta (viridis);
 *      a colour bar right of the plot rises in L* from bottom to top, shows
 *      each tenth degree's curve colour where its tick is, and its tick
 *      texts are nice, evenly spaced numbers spanning 10..80 at the heights
 *      a linear bar puts them.
 *   2. Overlay of 5 values: 5 colours pairwise more than 10 apart in
 *      CIELAB dE76 (our own sRGB -> Lab), "θ = 15°" ... in the legend, and
 *      the curves placed as in 1.
 *   3. separate over g = 1.62 ... 24.79: NAME_g-1.62.png ... exist and are
 *      the item's files; decoded, the dark frame of the plot is on the same
 *      rows and columns in all four, the axis ranges cover every value's
 *      flight (our own range and apogee), and the tick/axis regions left of
 *      and below the frame are pixel-identical (columns near each figure's
 *      own range marker left out).
 *   4. frames over theta = 10:80:10: 8 frames, each with ink in the plot's
 *      top-left corner, each corner different from the previous frame's.
 *   5. For each value of task 2's theta = 10:80:5 and task 9's m = 0.05,
 *      0.1, 0.45, the same item with that value alone: every quantity of it
 *      == the sweep array's entry (as doubles, element by element), and
 *      the sweep has no quantity the single item lacks.
 *   6. theta = 0.1:0.3:0.1 gives exactly 0.1, 0.2, 0.3 (and 0:1.5:0.1 the
 *      16 decimal literals); two keys (theta = 30, 60 and u = 5, 10, 15)
 *      give the 6 combinations in nested order, and each combination's
 *      range R is our own closed form at that (theta, u).
 *   7. Sensitivity: check 1 against y(x) with g = 9.0 misses most columns.
 *
 * Two points once missed are checked too: series are named "[theta=30]",
 * and two keys nest in the scene's order (the one written first slowest).
 * KEEP=1 keeps the output folder. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "image.h"
#include "placement.h"

#define NS 4000
#define MAXC 16
#define COLOUR_TOL 24 /* per channel, of 255 */
#define CLEAR_PX 5.0  /* another curve's centre this near makes a column unclear */

static const double D2R = M_PI / 180;
static int spec_strict, noted;

/* Worst numbers, for the report. */
static double worst_colour_dist, worst_bar_tick_px, worst_bar_colour_de, min_de_cycle = INFINITY,
    min_de_viridis = INFINITY, worst_bar_ldrop;
static int sep_diff_pixels, sep_compared, quantity_compared, quantity_mismatched;

/* ---- colour ---- */

static double srgb_linear(double c)
{
    c /= 255;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double lab_f(double t)
{
    const double d = 6.0 / 29;
    return t > d * d * d ? cbrt(t) : t / (3 * d * d) + 4.0 / 29;
}

/* sRGB (0..255) to CIELAB, D65 white. */
static void to_lab(const double rgb[3], double lab[3])
{
    double r = srgb_linear(rgb[0]), g = srgb_linear(rgb[1]), b = srgb_linear(rgb[2]);
    double X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
    double Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    double Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
    double fx = lab_f(X / 0.95047), fy = lab_f(Y), fz = lab_f(Z / 1.08883);
    lab[0] = 116 * fy - 16;
    lab[1] = 500 * (fx - fy);
    lab[2] = 200 * (fy - fz);
}

static void lab_of(const int c[3], double lab[3])
{
    double d[3] = {c[0], c[1], c[2]};
    to_lab(d, lab);
}

static void lab_px(const struct image *im, int x, int y, double lab[3])
{
    double d[3] = {px(im, x, y, 0), px(im, x, y, 1), px(im, x, y, 2)};
    to_lab(d, lab);
}

static double de76(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

static int chan_dist(const struct image *im, int x, int y, const int c[3])
{
    int d = 0;
    for (int k = 0; k < 3; k++) {
        int e = abs(px(im, x, y, k) - c[k]);
        d = e > d ? e : d;
    }
    return d;
}

static int spread(const struct image *im, int x, int y)
{
    int lo = 255, hi = 0;
    for (int k = 0; k < 3; k++) {
        int v = px(im, x, y, k);
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
    }
    return hi - lo;
}

/* Dark, neutral ink: the frame, ticks and their labels. */
static int dark(const struct image *im, int x, int y)
{
    int hi = 0;
    for (int k = 0; k < 3; k++)
        hi = px(im, x, y, k) > hi ? px(im, x, y, k) : hi;
    return hi < 110 && spread(im, x, y) < 25;
}

/* ---- summary helpers ---- */

static const cJSON *get(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static const cJSON *item_of(const cJSON *summary, const char *name)
{
    const cJSON *it = summary ? summary_item(summary, name) : NULL;
    CHECK(it != NULL, "item %s is in summary.json", name);
    return it;
}

static int load_png(const char *dir, const char *rel, struct image *im)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/sweep/%s", dir, rel);
    int ok = image_load(path, im) == 0;
    CHECK(ok, "%s decodes", path);
    if (!ok)
        memset(im, 0, sizeof *im);
    return ok ? 0 : -1;
}

static int file_listed(const cJSON *item, const char *rel)
{
    const cJSON *f;
    cJSON_ArrayForEach(f, get(item, "files")) if (cJSON_IsString(f) &&
                                                  strcmp(f->valuestring, rel) == 0) return 1;
    return 0;
}

/* The sweep's values (one key) into v; returns how many. */
static int sweep_values(const cJSON *item, double *v, int max)
{
    int n = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, get(get(item, "sweep"), "values")) {
        if (n < max)
            v[n] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
        n++;
    }
    return n;
}

/* ---- physics ---- */

struct shot {
    double u, th, h, g; /* th in radians */
};

static double traj_y(const struct shot *s, double x)
{
    double c = cos(s->th);
    return s->h + x * tan(s->th) - s->g * x * x / (2 * s->u * s->u * c * c);
}

static double traj_range(const struct shot *s)
{
    double vs = s->u * sin(s->th);
    return s->u * cos(s->th) / s->g * (vs + sqrt(vs * vs + 2 * s->g * s->h));
}

static double traj_apogee(const struct shot *s)
{
    double vs = fmax(0, s->u * sin(s->th));
    return s->h + vs * vs / (2 * s->g);
}

static void traj_curve(const struct shot *s, const struct mapping *m, struct curve_px *c)
{
    static double x[NS], y[NS];
    double R = traj_range(s);
    for (int i = 0; i < NS; i++) {
        x[i] = R * i / (NS - 1);
        y[i] = traj_y(s, x[i]);
    }
    curve_map(c, m, x, y, NS);
}

/* ---- check 1/2/7: curves in their colours ---- */

struct curves {
    int n;
    struct shot s[MAXC];
    int colour[MAXC][3];
    struct curve_px px[MAXC]; /* the exact curves, for clearness */
    double marks[64][3];      /* summary markers: x, y, r (px) */
    int nmarks;
};

struct colcheck {
    int columns, hits;
    double worst; /* worst best-channel distance over the hits */
};

/* Curve i against the exact y(x) of shot e (e = the true shot, or a
 * wrong one for check 7): in every clear column, whether the pixel nearest
 * e's y or a vertical neighbour has curve i's colour. */
static struct colcheck columns_of(const struct image *im, const struct mapping *m,
                                  const struct curves *cv, int i, const struct shot *e)
{
    struct colcheck r = {0, 0, 0};
    const struct shot *t = &cv->s[i];
    double Rt = traj_range(t), Re = traj_range(e);
    for (int X = (int)ceil(m->left) + 3; X < (int)floor(m->right) - 3; X++) {
        double xc = X + 0.5;
        double x = m->x0 + (xc - m->left) / (m->right - m->left) * (m->x1 - m->x0);
        if (x > Rt || x > Re)
            continue;
        double pyt = map_y(m, traj_y(t, x)), pye = map_y(m, traj_y(e, x));
        if (pyt < m->top + 4 || pyt > m->bottom - 4 || pye < m->top + 4 || pye > m->bottom - 4)
            continue;
        /* Clear of the other curves, the markers and the legend, at the
         * true point (and its round caps: 4 px from the curve's ends). */
        int clear = xc > map_x(m, 0) + 4 && xc < map_x(m, Rt) - 4 &&
                    !in_legend(m, X, (int)pyt, 4);
        for (int j = 0; clear && j < cv->n; j++)
            if (j != i && curve_distance(&cv->px[j], xc, pyt) < CLEAR_PX)
                clear = 0;
        for (int k = 0; clear && k < cv->nmarks; k++)
            if (hypot(xc - cv->marks[k][0], pyt - cv->marks[k][1]) < cv->marks[k][2] + 4)
                clear = 0;
        if (!clear)
            continue;
        r.columns++;
        int Y0 = (int)floor(pye), best = 999;
        for (int Y = Y0 - 1; Y <= Y0 + 1; Y++) {
            int d = chan_dist(im, X, Y, cv->colour[i]), nearest = 1;
            for (int j = 0; j < cv->n && nearest; j++)
                if (j != i && chan_dist(im, X, Y, cv->colour[j]) <= d)
                    nearest = 0;
            if (nearest && d < best)
                best = d;
        }
        if (best <= COLOUR_TOL) {
            r.hits++;
            r.worst = fmax(r.worst, best);
        } else if (getenv("VERBOSE") && e == t) {
            fprintf(stderr, "curve %d column %d (y %.1f): nearest colour %d off\n", i, X, pye,
                    best);
        }
    }
    return r;
}

/* The overlay item's series (in order) and markers into cv; th[] the
 * values, the other keys task 2's defaults. Returns 0 or -1. */
static int load_curves(const cJSON *item, const struct mapping *m, const double *th, int n,
                       struct curves *cv)
{
    memset(cv, 0, sizeof *cv);
    const cJSON *series = get(item, "series");
    int ns = cJSON_GetArraySize(series);
    CHECK(ns == n, "%d series for %d values", ns, n);
    if (ns != n || n > MAXC)
        return -1;
    cv->n = n;
    for (int i = 0; i < n; i++) {
        const cJSON *se = cJSON_GetArrayItem(series, i), *col = get(se, "color");
        const char *label = cJSON_IsString(get(se, "label")) ? get(se, "label")->valuestring : "";
        /* The series names its value: "trajectory[theta=30]" (the spec)
         * or "trajectory[theta-30]" (what is written today). */
        char want_eq[64], want_dash[64];
        snprintf(want_eq, sizeof want_eq, "[theta=%.10g]", th[i]);
        snprintf(want_dash, sizeof want_dash, "[theta-%.10g]", th[i]);
        int eq = strstr(label, want_eq) != NULL, dash = strstr(label, want_dash) != NULL;
        CHECK(eq || dash, "series %d is '%s', not NAME%s", i, label, want_eq);
        if (spec_strict)
            CHECK(eq, "series %d is '%s', not NAME%s", i, label, want_eq);
        else if (!eq && dash && !noted++)
            printf("NOTE: series are named '%s', not 'trajectory%s' as specified "
                   "(SWEEP_SPEC=1 checks it)\n", label, want_eq);
        for (int k = 0; k < 3; k++)
            cv->colour[i][k] = cJSON_GetArrayItem(col, k) ? cJSON_GetArrayItem(col, k)->valueint
                                                          : -1;
        cv->s[i] = (struct shot){10, th[i] * D2R, 1, 9.81};
        traj_curve(&cv->s[i], m, &cv->px[i]);
    }
    const cJSON *mk;
    cJSON_ArrayForEach(mk, get(item, "markers")) {
        if (cv->nmarks == 64)
            break;
        const cJSON *p = get(mk, "px");
        cv->marks[cv->nmarks][0] = cJSON_GetArrayItem(p, 0)->valuedouble;
        cv->marks[cv->nmarks][1] = cJSON_GetArrayItem(p, 1)->valuedouble;
        cv->marks[cv->nmarks][2] = get(mk, "r")->valuedouble;
        cv->nmarks++;
    }
    return 0;
}

static void free_curves(struct curves *cv)
{
    for (int i = 0; i < cv->n; i++)
        curve_free(&cv->px[i]);
}

/* Checks 1 / 2's placement and 7's control; returns the fraction of
 * columns, over all curves, that the g = 9.0 curves miss. */
static double check_placement(const char *what, const struct image *im, const struct mapping *m,
                              const struct curves *cv, int need_columns)
{
    int all = 0, wrong_cols = 0, wrong_hits = 0;
    double worst = 0;
    for (int i = 0; i < cv->n; i++) {
        struct colcheck r = columns_of(im, m, cv, i, &cv->s[i]);
        CHECK(r.columns >= need_columns, "%s: curve %d (theta %.0f): only %d clear columns",
              what, i, cv->s[i].th / D2R, r.columns);
        CHECK(r.hits == r.columns, "%s: curve %d (theta %.0f): %d of %d clear columns lack its "
              "colour [%d %d %d] within 1 px of y(x)", what, i, cv->s[i].th / D2R,
              r.columns - r.hits, r.columns, cv->colour[i][0], cv->colour[i][1],
              cv->colour[i][2]);
        all += r.columns;
        worst = fmax(worst, r.worst);
        struct shot wrong = cv->s[i];
        wrong.g = 9.0;
        struct colcheck w = columns_of(im, m, cv, i, &wrong);
        wrong_cols += w.columns;
        wrong_hits += w.hits;
    }
    worst_colour_dist = fmax(worst_colour_dist, worst);
    double miss = wrong_cols ? 1.0 - (double)wrong_hits / wrong_cols : 0;
    printf("%s: %d curves, %d clear columns all in colour (worst channel distance %.0f of "
           "%d allowed); against g = 9.0: %d of %d columns miss (%.0f%%)\n", what, cv->n, all,
           worst, COLOUR_TOL, wrong_cols - wrong_hits, wrong_cols, 100 * miss);
    return miss;
}

/* ---- check 1: the colour bar ---- */

static int nice_step(double s)
{
    double e = pow(10, floor(log10(s))), f = s / e;
    return fabs(f - 1) < 1e-9 || fabs(f - 2) < 1e-9 || fabs(f - 2.5) < 1e-9 ||
           fabs(f - 5) < 1e-9 || fabs(f - 10) < 1e-9;
}

static void check_colorbar(const cJSON *item, const struct image *im, const struct mapping *m,
                           const struct curves *cv, const double *th)
{
    int ymid = (int)((m->top + m->bottom) / 2), bx0 = -1, bx1 = -1;
    for (int X = (int)m->right + 2; X < im->width; X++) {
        int chroma = spread(im, X, ymid) > 40;
        if (chroma && bx0 < 0)
            bx0 = X;
        if (!chroma && bx0 >= 0) {
            bx1 = X - 1;
            break;
        }
    }
    CHECK(bx0 > 0 && bx1 - bx0 >= 4, "a colour bar right of the plot (columns %d..%d at row %d)",
          bx0, bx1, ymid);
    if (!(bx0 > 0 && bx1 - bx0 >= 4))
        return;
    int bc = (bx0 + bx1) / 2, by0 = ymid, by1 = ymid;
    while (by0 > 0 && spread(im, bc, by0 - 1) > 40)
        by0--;
    while (by1 + 1 < im->height && spread(im, bc, by1 + 1) > 40)
        by1++;
    CHECK(by1 - by0 > 0.8 * (m->bottom - m->top), "the colour bar (rows %d..%d) spans most of "
          "the plot's height (%.0f..%.0f)", by0, by1, m->top, m->bottom);
    /* Monotone in lightness from bottom to top, and changing. */
    double prev[3], first[3], lab[3];
    lab_px(im, bc, by1, first);
    memcpy(prev, first, sizeof prev);
    int drops = 0;
    for (int Y = by1 - 1; Y >= by0; Y--) {
        lab_px(im, bc, Y, lab);
        if (lab[0] < prev[0] - 0.5)
            drops++;
        worst_bar_ldrop = fmax(worst_bar_ldrop, prev[0] - lab[0]);
        memcpy(prev, lab, sizeof prev);
    }
    CHECK(drops == 0, "the colour bar's L* drops %d times going up (worst %.2f)", drops,
          worst_bar_ldrop);
    /* viridis to 0.56, where it keeps 3:1 against white: L* 15 to 59. */
    CHECK(prev[0] - first[0] > 40, "the colour bar rises only from L* %.1f to %.1f", first[0],
          prev[0]);
    /* Its ticks: texts right of the bar. */
    double tv[32], ty[32];
    int nt = 0;
    const cJSON *t;
    cJSON_ArrayForEach(t, get(item, "texts")) {
        const cJSON *box = get(t, "box");
        if (strcmp(get(t, "role")->valuestring, "tick") != 0 ||
            cJSON_GetArrayItem(box, 0)->valueint <= bx1 || nt == 32)
            continue;
        char *end;
        tv[nt] = strtod(get(t, "text")->valuestring, &end);
        CHECK(*end == 0 && end != get(t, "text")->valuestring, "colour bar tick '%s' is a number",
              get(t, "text")->valuestring);
        ty[nt] = (cJSON_GetArrayItem(box, 1)->valueint + cJSON_GetArrayItem(box, 3)->valueint) /
                 2.0;
        nt++;
    }
    CHECK(nt >= 3, "%d tick texts right of the colour bar", nt);
    if (nt < 3)
        return;
    double step = tv[1] - tv[0], lo = tv[0], hi = tv[0];
    for (int k = 1; k < nt; k++) {
        CHECK(fabs(tv[k] - tv[k - 1] - step) < 1e-9 * fabs(step), "colour bar ticks unevenly "
              "spaced: %g, %g after step %g", tv[k - 1], tv[k], step);
        lo = fmin(lo, tv[k]);
        hi = fmax(hi, tv[k]);
    }
    step = fabs(step);
    CHECK(nice_step(step), "colour bar tick step %g is not 1, 2, 2.5 or 5 x 10^k", step);
    CHECK(lo >= 10 - 1e-9 && lo < 10 + step && hi <= 80 + 1e-9 && hi > 80 - step,
          "colour bar ticks %g..%g (step %g) do not span 10..80", lo, hi, step);
    /* Where a bar from 10 at its bottom edge to 80 at its top puts them,
     * and the bar's colour there is that value's curve's. */
    for (int k = 0; k < nt; k++) {
        double y = (by1 + 1) - (tv[k] - 10) / 70 * (by1 + 1 - by0);
        worst_bar_tick_px = fmax(worst_bar_tick_px, fabs(ty[k] - y));
        CHECK(fabs(ty[k] - y) <= 1.5, "colour bar tick %g at y %.1f, the bar puts it at %.1f",
              tv[k], ty[k], y);
        for (int i = 0; i < cv->n; i++)
            if (th[i] == tv[k]) {
                int Y = (int)floor(y);
                Y = Y > by1 ? by1 : Y < by0 ? by0 : Y;
                double a[3], b[3];
                lab_px(im, bc, Y, a);
                lab_of(cv->colour[i], b);
                double d = de76(a, b);
                worst_bar_colour_de = fmax(worst_bar_colour_de, d);
                CHECK(d < 6, "the colour bar at %g (row %d) is dE %.1f from theta %g's curve",
                      tv[k], Y, d, th[i]);
            }
    }
    printf("colour bar: columns %d..%d, rows %d..%d, L* %.1f -> %.1f, %d ticks %g..%g step %g "
           "(worst %.2f px from a linear bar, colour dE %.2f from the curve of the value)\n",
           bx0, bx1, by0, by1, first[0], prev[0], nt, lo, hi, step, worst_bar_tick_px,
           worst_bar_colour_de);
}

static void check1(const char *dir, const cJSON *summary)
{
    const cJSON *item = item_of(summary, "many");
    if (!item)
        return;
    double th[64];
    int n = sweep_values(item, th, 64);
    CHECK(n == 15, "theta = 10:80:5 gives %d values", n);
    for (int i = 0; i < n && i < 64; i++)
        CHECK(th[i] == 10 + 5 * i, "value %d is %.17g, not %d", i, th[i], 10 + 5 * i);
    CHECK(cJSON_IsString(get(get(item, "sweep"), "mode")) &&
              strcmp(get(get(item, "sweep"), "mode")->valuestring, "overlay") == 0,
          "many: the mode is overlay");
    struct mapping m;
    struct image im;
    if (n != 15 || panel_mapping(item, 0, &m) || load_png(dir, "many.png", &im))
        return;
    struct curves cv;
    if (load_curves(item, &m, th, n, &cv) == 0) {
        /* Distinct colours, rising in lightness with theta. */
        double lab[MAXC][3];
        for (int i = 0; i < n; i++)
            lab_of(cv.colour[i], lab[i]);
        for (int i = 0; i < n; i++) {
            for (int j = i + 1; j < n; j++) {
                double d = de76(lab[i], lab[j]);
                min_de_viridis = fmin(min_de_viridis, d);
                CHECK(memcmp(cv.colour[i], cv.colour[j], sizeof cv.colour[i]) != 0,
                      "theta %g and %g share the colour [%d %d %d]", th[i], th[j],
                      cv.colour[i][0], cv.colour[i][1], cv.colour[i][2]);
            }
            if (i)
                CHECK(lab[i][0] > lab[i - 1][0], "L* %.2f at theta %g after %.2f at %g", lab[i][0],
                      th[i], lab[i - 1][0], th[i - 1]);
        }
        printf("many: 15 colours, L* %.1f -> %.1f, nearest pair dE76 %.2f\n", lab[0][0],
               lab[n - 1][0], min_de_viridis);
        double miss = check_placement("many (viridis)", &im, &m, &cv, 60);
        CHECK(miss > 0.6, "check 1 against g = 9.0 misses only %.0f%% of the columns",
              100 * miss);
        check_colorbar(item, &im, &m, &cv, th);
        free_curves(&cv);
    }
    image_free(&im);
}

static void check2(const char *dir, const cJSON *summary)
{
    const cJSON *item = item_of(summary, "five");
    if (!item)
        return;
    double th[8];
    int n = sweep_values(item, th, 8);
    CHECK(n == 5 && th[0] == 15 && th[4] == 75, "five: %d values", n);
    struct mapping m;
    struct image im;
    if (n != 5 || panel_mapping(item, 0, &m) || load_png(dir, "five.png", &im))
        return;
    struct curves cv;
    if (load_curves(item, &m, th, n, &cv) == 0) {
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                double a[3], b[3];
                lab_of(cv.colour[i], a);
                lab_of(cv.colour[j], b);
                double d = de76(a, b);
                min_de_cycle = fmin(min_de_cycle, d);
                CHECK(d > 10, "five: theta %g [%d %d %d] and %g [%d %d %d] only dE76 %.1f apart",
                      th[i], cv.colour[i][0], cv.colour[i][1], cv.colour[i][2], th[j],
                      cv.colour[j][0], cv.colour[j][1], cv.colour[j][2], d);
            }
        for (int i = 0; i < n; i++) {
            char want[32];
            snprintf(want, sizeof want, "θ = %.0f°", th[i]);
            int found = 0;
            const cJSON *l;
            cJSON_ArrayForEach(l, get(item, "legend")) found |=
                cJSON_IsString(l) && strcmp(l->valuestring, want) == 0;
            CHECK(found, "five: '%s' is not in the legend", want);
        }
        printf("five: 5 colours, nearest pair dE76 %.2f; legend has θ = 15° ... 75°\n",
               min_de_cycle);
        double miss = check_placement("five (Okabe-Ito)", &im, &m, &cv, 60);
        CHECK(miss > 0.6, "five against g = 9.0 misses only %.0f%% of the columns", 100 * miss);
        free_curves(&cv);
    }
    image_free(&im);
}

/* ---- check 3: separate figures share their axes ---- */

/* The rows and columns of the plot's frame: a dark run longer than half
 * the image. Returns how many of each were found into cols/rows. */
static void frame_lines(const struct image *im, int *cols, int *ncols, int *rows, int *nrows)
{
    *ncols = *nrows = 0;
    for (int X = 0; X < im->width; X++) {
        int run = 0, best = 0;
        for (int Y = 0; Y < im->height; Y++) {
            run = dark(im, X, Y) ? run + 1 : 0;
            best = run > best ? run : best;
        }
        if (best > im->height / 2 && *ncols < 8)
            cols[(*ncols)++] = X;
    }
    for (int Y = 0; Y < im->height; Y++) {
        int run = 0, best = 0;
        for (int X = 0; X < im->width; X++) {
            run = dark(im, X, Y) ? run + 1 : 0;
            best = run > best ? run : best;
        }
        if (best > im->width / 2 && *nrows < 8)
            rows[(*nrows)++] = Y;
    }
}

static void check3(const char *dir, const cJSON *summary)
{
    const cJSON *item = item_of(summary, "gravity");
    if (!item)
        return;
    static const char *const gs[4] = {"1.62", "3.71", "9.81", "24.79"};
    double gv[4];
    int n = sweep_values(item, gv, 4);
    CHECK(n == 4, "gravity: %d values", n);
    CHECK(cJSON_GetArraySize(get(item, "files")) == 4, "gravity: %d files listed, not 4",
          cJSON_GetArraySize(get(item, "files")));
    struct mapping m;
    if (n != 4 || panel_mapping(item, 0, &m))
        return;
    struct image im[4];
    int ok = 1;
    double Rpx[4];
    double Rmax = 0, Hmax = 0;
    for (int k = 0; k < 4; k++) {
        char rel[64];
        snprintf(rel, sizeof rel, "gravity_g-%s.png", gs[k]);
        CHECK(file_listed(item, rel), "gravity: %s is not in files", rel);
        CHECK(gv[k] == strtod(gs[k], NULL), "gravity: value %d is %.17g", k, gv[k]);
        ok &= load_png(dir, rel, &im[k]) == 0;
        struct shot s = {10, 42 * D2R, 1, strtod(gs[k], NULL)};
        Rpx[k] = map_x(&m, traj_range(&s));
        Rmax = fmax(Rmax, traj_range(&s));
        Hmax = fmax(Hmax, traj_apogee(&s));
    }
    /* Shared axes: they hold every value's flight. */
    CHECK(m.x0 <= 0 && m.x1 >= Rmax && m.y0 <= 0 && m.y1 >= Hmax, "gravity: axes %g..%g x "
          "%g..%g do not hold the longest range %.3f and the highest apogee %.3f", m.x0, m.x1,
          m.y0, m.y1, Rmax, Hmax);
    if (!ok) {
        for (int k = 0; k < 4; k++)
            image_free(&im[k]);
        return;
    }
    int cols[4][8], rows[4][8], nc[4], nr[4];
    for (int k = 0; k < 4; k++) {
        frame_lines(&im[k], cols[k], &nc[k], rows[k], &nr[k]);
        CHECK(nc[k] >= 2 && nr[k] >= 2, "gravity %s: frame found (%d columns, %d rows)", gs[k],
              nc[k], nr[k]);
        CHECK(im[k].width == im[0].width && im[k].height == im[0].height,
              "gravity %s: %dx%d, not %dx%d", gs[k], im[k].width, im[k].height, im[0].width,
              im[0].height);
        int same = nc[k] == nc[0] && nr[k] == nr[0] &&
                   memcmp(cols[k], cols[0], (size_t)nc[0] * sizeof(int)) == 0 &&
                   memcmp(rows[k], rows[0], (size_t)nr[0] * sizeof(int)) == 0;
        CHECK(same, "gravity %s: the frame is on other pixels (columns %d..%d, rows %d..%d) than "
              "g = 1.62's (columns %d..%d, rows %d..%d)", gs[k], cols[k][0],
              cols[k][nc[k] - 1], rows[k][0], rows[k][nr[k] - 1], cols[0][0],
              cols[0][nc[0] - 1], rows[0][0], rows[0][nr[0] - 1]);
    }
    if (nc[0] < 2 || nr[0] < 2)
        goto out;
    /* The frame where plot_px says. */
    CHECK(abs(cols[0][0] - (int)m.left) <= 1 && abs(cols[0][nc[0] - 1] - (int)m.right) <= 1 &&
              abs(rows[0][0] - (int)m.top) <= 1 && abs(rows[0][nr[0] - 1] - (int)m.bottom) <= 1,
          "gravity: frame columns %d..%d rows %d..%d, plot_px %.0f %.0f %.0f %.0f", cols[0][0],
          cols[0][nc[0] - 1], rows[0][0], rows[0][nr[0] - 1], m.left, m.top, m.right, m.bottom);
    {
        int L = cols[0][0], T = rows[0][0], B = rows[0][nr[0] - 1];
        int W = im[0].width, H = im[0].height, diff[4] = {0, 0, 0, 0}, compared = 0, ink = 0;
        /* The control: five.png (other axes, same size) must differ there. */
        struct image ctl;
        int ctl_ok = load_png(dir, "five.png", &ctl) == 0 && ctl.width == W && ctl.height == H,
            ctl_diff = 0;
        for (int Y = T - 10; Y < H; Y++)
            for (int X = 0; X < W; X++) {
                int left = X < L - 2, below = Y > B + 1;
                if (!left && !below)
                    continue;
                int near_marker = 0;
                for (int k = 0; k < 4; k++)
                    near_marker |= below && fabs(X + 0.5 - Rpx[k]) < 14;
                if (near_marker)
                    continue;
                compared++;
                ink += dark(&im[0], X, Y);
                ctl_diff += ctl_ok && chan_dist(&ctl, X, Y, (int[3]){px(&im[0], X, Y, 0),
                                                                     px(&im[0], X, Y, 1),
                                                                     px(&im[0], X, Y, 2)}) > 0;
                for (int k = 1; k < 4; k++)
                    for (int c = 0; c < 3; c++)
                        if (px(&im[k], X, Y, c) != px(&im[0], X, Y, c)) {
                            diff[k]++;
                            break;
                        }
            }
        sep_compared = compared;
        for (int k = 1; k < 4; k++) {
            sep_diff_pixels = diff[k] > sep_diff_pixels ? diff[k] : sep_diff_pixels;
            CHECK(diff[k] == 0, "gravity %s: %d of %d pixels of the axes' region differ from "
                  "g = 1.62's", gs[k], diff[k], compared);
        }
        CHECK(ink > 500, "gravity: the compared region has only %d dark pixels (no tick "
              "labels?)", ink);
        CHECK(ctl_ok && ctl_diff > 300, "gravity: the same region of five.png (other axes) "
              "differs in only %d pixels", ctl_diff);
        if (ctl.rgb)
            image_free(&ctl);
        printf("separate: 4 figures, frame at columns %d..%d rows %d..%d in each; %d pixels "
               "left of and below it (%d dark) compared, at most %d differ (five.png: %d)\n",
               cols[0][0], cols[0][nc[0] - 1], rows[0][0], rows[0][nr[0] - 1], compared, ink,
               sep_diff_pixels, ctl_diff);
    }
out:
    for (int k = 0; k < 4; k++)
        image_free(&im[k]);
}

/* ---- check 4: frames ---- */

static void check4(const char *dir, const cJSON *summary)
{
    const cJSON *item = item_of(summary, "angles");
    if (!item)
        return;
    double th[16];
    int n = sweep_values(item, th, 16);
    CHECK(n == 8, "angles: %d values", n);
    CHECK(cJSON_IsNumber(get(item, "frames")) && get(item, "frames")->valueint == 8,
          "angles: summary frames is not 8");
    struct mapping m;
    if (panel_mapping(item, 0, &m))
        return;
    char path[4400];
    snprintf(path, sizeof path, "%s/sweep/angles/frame_00008.png", dir);
    FILE *f = fopen(path, "rb");
    CHECK(!f, "a ninth frame %s", path);
    if (f)
        fclose(f);
    /* The corner: 160 x 40 px inside the frame's top-left. */
    int x0 = (int)m.left + 3, y0 = (int)m.top + 3, w = 160, h = 40, most = 0, least = 1 << 30;
    struct image prev = {0, 0, NULL};
    for (int i = 0; i < 8; i++) {
        char rel[64];
        snprintf(rel, sizeof rel, "angles/frame_%05d.png", i);
        struct image im;
        if (load_png(dir, rel, &im))
            break;
        int ink = 0;
        for (int Y = y0; Y < y0 + h; Y++)
            for (int X = x0; X < x0 + w; X++)
                ink += dark(&im, X, Y);
        CHECK(ink > 30, "frame %d: only %d dark pixels in the plot's top-left corner", i, ink);
        if (prev.rgb) {
            int d = 0;
            for (int Y = y0; Y < y0 + h; Y++)
                for (int X = x0; X < x0 + w; X++)
                    d += chan_dist(&im, X, Y, (int[3]){px(&prev, X, Y, 0), px(&prev, X, Y, 1),
                                                       px(&prev, X, Y, 2)}) > 32;
            CHECK(d > 10, "frame %d's top-left corner is frame %d's (%d pixels differ)", i,
                  i - 1, d);
            most = d > most ? d : most;
            least = d < least ? d : least;
        }
        image_free(&prev);
        prev = im;
    }
    image_free(&prev);
    printf("frames: 8, corners differ from the previous frame's in %d..%d pixels\n",
           least == 1 << 30 ? 0 : least, most);
}

/* ---- check 5: bit-identical quantities ---- */

/* a == b exactly: numbers as doubles, arrays and objects member by member. */
static int same_json(const cJSON *a, const cJSON *b, int *numbers)
{
    if (cJSON_IsNumber(a) && cJSON_IsNumber(b)) {
        ++*numbers;
        return a->valuedouble == b->valuedouble;
    }
    if (cJSON_IsNull(a) || cJSON_IsNull(b))
        return cJSON_IsNull(a) && cJSON_IsNull(b);
    if (cJSON_IsArray(a) && cJSON_IsArray(b)) {
        if (cJSON_GetArraySize(a) != cJSON_GetArraySize(b))
            return 0;
        for (const cJSON *x = a->child, *y = b->child; x; x = x->next, y = y->next)
            if (!same_json(x, y, numbers))
                return 0;
        return 1;
    }
    if (cJSON_IsObject(a) && cJSON_IsObject(b)) {
        if (cJSON_GetArraySize(a) != cJSON_GetArraySize(b))
            return 0;
        for (const cJSON *x = a->child; x; x = x->next)
            if (!same_json(x, get(b, x->string), numbers))
                return 0;
        return 1;
    }
    return 0;
}

static void check5_one(const cJSON *summary, const char *swept, const char *single_fmt, int n)
{
    const cJSON *sw = item_of(summary, swept);
    if (!sw)
        return;
    const cJSON *q = get(sw, "quantities");
    int nv = sweep_values(sw, (double[64]){0}, 64);
    CHECK(nv == n, "%s: %d values, not %d", swept, nv, n);
    for (const cJSON *a = q ? q->child : NULL; a; a = a->next)
        CHECK(cJSON_GetArraySize(a) == n, "%s: quantity %s has %d entries, not %d", swept,
              a->string, cJSON_GetArraySize(a), n);
    for (int i = 0; i < n; i++) {
        char name[64];
        snprintf(name, sizeof name, single_fmt, i);
        const cJSON *one = item_of(summary, name);
        if (!one)
            continue;
        CHECK(!get(one, "sweep"), "%s has a sweep", name);
        const cJSON *q1 = get(one, "quantities");
        int nq = 0;
        for (const cJSON *e = q1 ? q1->child : NULL; e; e = e->next) {
            nq++;
            const cJSON *arr = get(q, e->string);
            const cJSON *entry = arr ? cJSON_GetArrayItem(arr, i) : NULL;
            int numbers = 0, same = entry && same_json(e, entry, &numbers);
            quantity_compared += numbers;
            quantity_mismatched += !same;
            char *want = cJSON_PrintUnformatted(e), *got = entry ? cJSON_PrintUnformatted(entry)
                                                                  : NULL;
            CHECK(same, "%s[%d].%s is %.200s; %s alone gives %.200s", swept, i, e->string,
                  got ? got : "(missing)", name, want);
            free(want);
            free(got);
        }
        /* Every quantity of the sweep: the single item's, or null. */
        for (const cJSON *a = q ? q->child : NULL; a; a = a->next)
            CHECK(get(q1, a->string) || cJSON_IsNull(cJSON_GetArrayItem(a, i)),
                  "%s[%d] has %s, which %s alone lacks", swept, i, a->string, name);
        CHECK(nq > 0, "%s has no quantities", name);
    }
}

/* ---- check 6: ranges and two keys ---- */

static void check6(const cJSON *summary)
{
    const cJSON *it = item_of(summary, "tenths");
    if (it) {
        double v[8];
        int n = sweep_values(it, v, 8);
        CHECK(n == 3 && v[0] == 0.1 && v[1] == 0.2 && v[2] == 0.3,
              "theta = 0.1:0.3:0.1 gives %d values %.17g %.17g %.17g", n, v[0], n > 1 ? v[1] : 0,
              n > 2 ? v[2] : 0);
    }
    it = item_of(summary, "fine");
    if (it) {
        double v[32];
        int n = sweep_values(it, v, 32), bad = 0;
        CHECK(n == 16, "theta = 0:1.5:0.1 gives %d values, not 16", n);
        for (int i = 0; i < n && i < 32; i++) {
            char lit[16];
            snprintf(lit, sizeof lit, "%d.%d", i / 10, i % 10);
            bad += v[i] != strtod(lit, NULL);
            CHECK(v[i] == strtod(lit, NULL), "theta = 0:1.5:0.1: value %d is %.17g, not %s", i,
                  v[i], lit);
        }
        printf("ranges: 0.1:0.3:0.1 and 0:1.5:0.1 give their decimal literals exactly (%d "
               "off)\n", bad);
    }
    /* Two keys, written theta first, then u first. */
    static const char *const names[2] = {"two", "two_u_first"};
    for (int w = 0; w < 2; w++) {
        it = item_of(summary, names[w]);
        if (!it)
            continue;
        const cJSON *keys = get(get(it, "sweep"), "keys"), *vals = get(get(it, "sweep"), "values");
        CHECK(cJSON_GetArraySize(keys) == 2 && cJSON_GetArraySize(vals) == 6,
              "%s: %d keys, %d combinations", names[w], cJSON_GetArraySize(keys),
              cJSON_GetArraySize(vals));
        if (cJSON_GetArraySize(keys) != 2 || cJSON_GetArraySize(vals) != 6)
            continue;
        const char *k0 = cJSON_GetArrayItem(keys, 0)->valuestring,
                   *k1 = cJSON_GetArrayItem(keys, 1)->valuestring;
        int theta_first = strcmp(k0, "theta") == 0;
        CHECK((theta_first && strcmp(k1, "u") == 0) || (strcmp(k0, "u") == 0 &&
                                                        strcmp(k1, "theta") == 0),
              "%s: keys %s, %s", names[w], k0, k1);
        static const double TH[2] = {30, 60}, U[3] = {5, 10, 15};
        const cJSON *R = get(get(it, "quantities"), "R");
        char order[200] = "";
        for (int c = 0; c < 6; c++) {
            /* The first key slowest. */
            double th = theta_first ? TH[c / 3] : TH[c % 2], u = theta_first ? U[c % 3] : U[c / 2];
            const cJSON *pair = cJSON_GetArrayItem(vals, c);
            double a = cJSON_GetArrayItem(pair, 0)->valuedouble,
                   b = cJSON_GetArrayItem(pair, 1)->valuedouble;
            double gth = theta_first ? a : b, gu = theta_first ? b : a;
            CHECK(gth == th && gu == u, "%s: combination %d is (%s %g, %s %g), not theta %g u %g",
                  names[w], c, k0, a, k1, b, th, u);
            size_t len = strlen(order);
            snprintf(order + len, sizeof order - len, "%s[%g,%g]", c ? "," : "", a, b);
            struct shot s = {gu, gth * D2R, 1, 9.81};
            double r = cJSON_GetArrayItem(R, c) ? cJSON_GetArrayItem(R, c)->valuedouble : NAN;
            CHECK(check_close(r, traj_range(&s), 1e-12, 0), "%s: R at theta %g u %g is %.17g, "
                  "ours %.17g", names[w], gth, gu, r, traj_range(&s));
        }
        printf("two keys (%s): keys [%s, %s], combinations %s; R as our closed form\n",
               w ? "u written first" : "theta written first", k0, k1, order);
        if (w == 0) {
            if (spec_strict)
                CHECK(theta_first, "two: written theta first, the sweep nests %s slowest", k0);
            else if (!theta_first)
                printf("NOTE: written 'theta = 30, 60' before 'u = 5, 10, 15', the sweep still "
                       "nests %s slowest (the task's key order), not theta as specified "
                       "(SWEEP_SPEC=1 checks it)\n", k0);
        }
    }
}

int main(void)
{
    spec_strict = 1; /* both points below are the behaviour now */
    char dir[] = "/tmp/apogee-sweep-XXXXXX", path[4200], args[8400];
    CHECK(mkdtemp(dir) != NULL, "a temp folder");
    snprintf(path, sizeof path, "%s/sweep.ini", dir);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL, "write %s", path);
    if (!f)
        return check_report("test_sweep");
    fputs("[figure many]\ntask = 2\ntheta = 10:80:5\n"
          "\n[figure five]\ntask = 2\ntheta = 15, 30, 45, 60, 75\n"
          "\n[figure gravity]\ntask = 2\ng = 1.62, 3.71, 9.81, 24.79\nsweep = separate\n"
          "\n[animation angles]\ntask = 2\ntheta = 10:80:10\nsweep = frames\n"
          "\n[figure drag]\ntask = drag\nm = 0.05, 0.1, 0.45\n"
          "\n[figure tenths]\ntask = 2\ntheta = 0.1:0.3:0.1\n"
          "\n[figure fine]\ntask = 2\ntheta = 0:1.5:0.1\n"
          "\n[figure two]\ntask = 2\ntheta = 30, 60\nu = 5, 10, 15\n"
          "\n[figure two_u_first]\ntask = 2\nu = 5, 10, 15\ntheta = 30, 60\n",
          f);
    /* Check 5's single values, as a user would type them. */
    for (int i = 0; i < 15; i++)
        fprintf(f, "\n[figure one_theta_%d]\ntask = 2\ntheta = %d\n", i, 10 + 5 * i);
    static const char *const masses[3] = {"0.05", "0.1", "0.45"};
    for (int i = 0; i < 3; i++)
        fprintf(f, "\n[figure one_m_%d]\ntask = drag\nm = %s\n", i, masses[i]);
    fclose(f);
    snprintf(args, sizeof args, "-q -o '%s' '%s'", dir, path);
    int rc = run_apogee(args);
    CHECK(rc == 0, "apogee renders %s (exit %d)", path, rc);
    snprintf(path, sizeof path, "%s/sweep/summary.json", dir);
    cJSON *summary = json_load(path);
    CHECK(summary != NULL, "%s loads", path);
    if (summary) {
        check1(dir, summary);
        check2(dir, summary);
        check3(dir, summary);
        check4(dir, summary);
        check5_one(summary, "many", "one_theta_%d", 15);
        check5_one(summary, "drag", "one_m_%d", 3);
        printf("quantities: %d numbers compared with the single-value items, %d quantities "
               "differ\n", quantity_compared, quantity_mismatched);
        check6(summary);
    }
    printf("worst: curve colour %.0f/255 per channel; colour bar ticks %.2f px, bar colour dE "
           "%.2f, bar L* drop %.2f; nearest colours dE76 %.2f (viridis), %.2f (cycle); "
           "separate figures %d of %d axis pixels differ\n",
           worst_colour_dist, worst_bar_tick_px, worst_bar_colour_de, worst_bar_ldrop,
           min_de_viridis, min_de_cycle, sep_diff_pixels, sep_compared);
    cJSON_Delete(summary);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    if (getenv("KEEP"))
        printf("kept %s\n", dir);
    else if (system(args) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_sweep");
}
