/* Building a plot description. */
#include "figure/plot.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

#define RGB(r, g, b) {(r) / 255.0f, (g) / 255.0f, (b) / 255.0f, 1.0f}
/* Okabe-Ito's bluish green, orange, sky blue, reddish purple and yellow
 * darkened (their linear RGB scaled, the hue kept) to 3.7:1 against white,
 * so that over a pale fill (task 5's region) they keep the 3:1 WCAG 2.1's
 * 1.4.11 asks of graphics a reader needs (230, 159, 0 was 2.25:1, 240,
 * 228, 66 1.3:1); blue, vermillion and black have it as they are (README,
 * "Figures everyone can read"). */
const struct rgba palette_blue = RGB(0, 114, 178);
const struct rgba palette_vermillion = RGB(213, 94, 0);
const struct rgba palette_green = RGB(0, 151, 110);
const struct rgba palette_orange = RGB(177, 122, 0);
const struct rgba palette_sky = RGB(66, 140, 183);
const struct rgba palette_purple = RGB(184, 109, 151);
const struct rgba palette_yellow = RGB(143, 135, 35);
const struct rgba palette_black = RGB(0, 0, 0);
const struct rgba palette_grey = RGB(110, 110, 110);

static char *dup_or_null(const char *s)
{
    return s ? mem_strdup(s) : NULL;
}

static double *dup_doubles(const double *v, size_t n)
{
    return memcpy(mem_malloc(n * sizeof *v), v, n * sizeof *v);
}

void plot_init(struct plot *p, const char *title)
{
    memset(p, 0, sizeof *p);
    p->title = dup_or_null(title);
    p->cols = 1;
}

void plot_free(struct plot *p)
{
    if (p->motion.release)
        p->motion.release(p->motion.ctx);
    free(p->title);
    free(p->title_short);
    free(p->note);
    free(p->colorbar.label);
    free(p->stamp);
    for (size_t i = 0; i < p->panels.n; i++) {
        free(p->panels.v[i].title);
        free(p->panels.v[i].xlabel);
        free(p->panels.v[i].ylabel);
    }
    for (size_t i = 0; i < p->series.n; i++) {
        free(p->series.v[i].name);
        free(p->series.v[i].x);
        free(p->series.v[i].y);
        free(p->series.v[i].t);
        free(p->series.v[i].vx);
        free(p->series.v[i].vy);
        free(p->series.v[i].gx);
        free(p->series.v[i].gy);
        free(p->series.v[i].dx);
        free(p->series.v[i].dy);
    }
    for (size_t i = 0; i < p->points.n; i++)
        free(p->points.v[i].annotation);
    for (size_t i = 0; i < p->fills.n; i++) {
        free(p->fills.v[i].x);
        free(p->fills.v[i].y);
    }
    for (size_t i = 0; i < p->backdrops.n; i++) {
        free(p->backdrops.v[i].x);
        free(p->backdrops.v[i].y);
    }
    vec_free(&p->backdrops);
    vec_free(&p->spheres);
    for (size_t i = 0; i < p->legend.n; i++)
        free(p->legend.v[i].text);
    vec_free(&p->panels);
    vec_free(&p->series);
    vec_free(&p->points);
    vec_free(&p->fills);
    vec_free(&p->legend);
    for (size_t i = 0; i < p->info.n; i++)
        free(p->info.v[i]);
    vec_free(&p->info);
    memset(p, 0, sizeof *p); /* freeing it again is harmless */
}

int plot_panel(struct plot *p, const char *xlabel, const char *ylabel)
{
    struct plot_panel pn;
    memset(&pn, 0, sizeof pn);
    pn.xlabel = dup_or_null(xlabel);
    pn.ylabel = dup_or_null(ylabel);
    vec_push(&p->panels, pn);
    return (int)p->panels.n - 1;
}

void plot_include(struct plot *p, int panel, int axis, double v)
{
    struct plot_panel *pn = &p->panels.v[panel];
    if (axis == 0 && pn->n_include_x < PLOT_INCLUDE_MAX)
        pn->include_x[pn->n_include_x++] = v;
    else if (axis == 1 && pn->n_include_y < PLOT_INCLUDE_MAX)
        pn->include_y[pn->n_include_y++] = v;
}

static void grow(double v, double *lo, double *hi)
{
    if (!isfinite(v))
        return;
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

void plot_bounds(const struct plot *p, int panel, double b[4])
{
    b[0] = b[2] = DBL_MAX;
    b[1] = b[3] = -DBL_MAX;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (s->panel != panel)
            continue;
        for (size_t k = 0; k < s->n; k++) {
            if (!isfinite(s->x[k]) || !isfinite(s->y[k]))
                continue;
            grow(s->x[k], &b[0], &b[1]);
            grow(s->y[k], &b[2], &b[3]);
        }
    }
    for (size_t i = 0; i < p->points.n; i++)
        if (p->points.v[i].panel == panel) {
            grow(p->points.v[i].x, &b[0], &b[1]);
            grow(p->points.v[i].y, &b[2], &b[3]);
        }
    for (size_t i = 0; i < p->fills.n; i++) {
        const struct plot_fill *f = &p->fills.v[i];
        if (f->panel != panel)
            continue;
        for (size_t k = 0; k < f->n; k++) {
            grow(f->x[k], &b[0], &b[1]);
            grow(f->y[k], &b[2], &b[3]);
        }
    }
    const struct plot_panel *pn = &p->panels.v[panel];
    for (int i = 0; i < pn->n_include_x; i++)
        grow(pn->include_x[i], &b[0], &b[1]);
    for (int i = 0; i < pn->n_include_y; i++)
        grow(pn->include_y[i], &b[2], &b[3]);
}

void plot_legend_entry(struct plot *p, int panel, const char *text, enum legend_kind kind,
                       struct plot_style style)
{
    if (!text)
        return;
    struct plot_legend e = {panel, mem_strdup(text), kind, style, -1, -1, 0};
    vec_push(&p->legend, e);
}

int plot_series(struct plot *p, int panel, const char *name, const double *x, const double *y,
                size_t n, struct plot_style style, const char *legend)
{
    struct plot_series s = {.name = mem_strdup(name), .panel = panel, .x = dup_doubles(x, n),
                            .y = dup_doubles(y, n), .n = n, .style = style, .mass = NAN};
    vec_push(&p->series, s);
    int id = (int)p->series.n - 1;
    if (legend) {
        plot_legend_entry(p, panel, legend, style.width_pt > 0 ? LEGEND_LINE : LEGEND_MARKER,
                          style);
        p->legend.v[p->legend.n - 1].series = id;
    }
    return id;
}

void plot_series_time(struct plot *p, int id, const double *t)
{
    struct plot_series *s = &p->series.v[id];
    free(s->t);
    s->t = dup_doubles(t, s->n);
}

void plot_series_path(struct plot *p, int id, const double *vx, const double *vy)
{
    struct plot_series *s = &p->series.v[id];
    s->path = 1;
    free(s->vx);
    free(s->vy);
    s->vx = vx && vy ? dup_doubles(vx, s->n) : NULL;
    s->vy = vx && vy ? dup_doubles(vy, s->n) : NULL;
}

const char *const plot_vector_words[PLOT_VECTOR_COUNT] = {"velocity", "components",
                                                          "acceleration", "forces"};

/* Black, grey and Tol's wine, green and indigo: 5.6:1 and more against white, and
 * apart from the curves' palette (the drag-free flight's orange). */
const struct plot_arrow_kind plot_arrow_kinds[ARROW_COUNT] = {
    [ARROW_VELOCITY] = {"velocity", "Velocity", PLOT_VEC_VELOCITY, SCALE_VELOCITY,
                        RGB(0, 0, 0)},
    [ARROW_VX] = {"vx", "Components v\xE2\x82\x93, v\xE1\xB5\xA7", PLOT_VEC_COMPONENTS,
                  SCALE_VELOCITY, RGB(100, 100, 100)},
    [ARROW_VY] = {"vy", NULL, PLOT_VEC_COMPONENTS, SCALE_VELOCITY, RGB(100, 100, 100)},
    [ARROW_ACCELERATION] = {"acceleration", "Acceleration", PLOT_VEC_ACCELERATION,
                            SCALE_ACCELERATION, RGB(136, 34, 85)},
    [ARROW_WEIGHT] = {"weight", "Weight", PLOT_VEC_FORCES, SCALE_FORCE, RGB(17, 119, 51)},
    [ARROW_DRAG] = {"drag", "Drag", PLOT_VEC_FORCES, SCALE_FORCE, RGB(51, 34, 136)},
};
const char *const plot_scale_unit[SCALE_COUNT] = {"m/s", "m/s\xC2\xB2", "N"};
const char *const plot_scale_unit_ascii[SCALE_COUNT] = {"m/s", "m/s^2", "N"};

void plot_arrow_vector(const struct plot_series *s, enum plot_arrow k, const double st[8],
                       double v[2])
{
    double m = s->mass;
    switch (k) {
    case ARROW_VELOCITY: v[0] = st[2]; v[1] = st[3]; return;
    case ARROW_VX: v[0] = st[2]; v[1] = 0; return;
    case ARROW_VY: v[0] = 0; v[1] = st[3]; return;
    case ARROW_ACCELERATION: v[0] = st[4] + st[6]; v[1] = st[5] + st[7]; return;
    case ARROW_WEIGHT: v[0] = m * st[4]; v[1] = m * st[5]; return;
    case ARROW_DRAG: v[0] = m * st[6]; v[1] = m * st[7]; return;
    default: v[0] = v[1] = 0; return;
    }
}

void plot_series_accel(struct plot *p, int id, const double *gx, const double *gy,
                       const double *dx, const double *dy, double m)
{
    struct plot_series *s = &p->series.v[id];
    free(s->gx);
    free(s->gy);
    free(s->dx);
    free(s->dy);
    s->gx = gx && gy ? dup_doubles(gx, s->n) : NULL;
    s->gy = gx && gy ? dup_doubles(gy, s->n) : NULL;
    s->dx = s->gx && dx && dy ? dup_doubles(dx, s->n) : NULL;
    s->dy = s->gx && dx && dy ? dup_doubles(dy, s->n) : NULL;
    s->mass = m;
}

void plot_series_gravity(struct plot *p, int id, double g, double m)
{
    size_t n = p->series.v[id].n;
    double *gx = mem_calloc(n ? n : 1, sizeof *gx), *gy = mem_malloc((n ? n : 1) * sizeof *gy);
    for (size_t i = 0; i < n; i++)
        gy[i] = -g;
    plot_series_accel(p, id, gx, gy, NULL, NULL, m);
    free(gx);
    free(gy);
}

/* Whether series s can draw arrow k. */
static int draws_arrow(const struct plot_series *s, enum plot_arrow k)
{
    if (!s->path || !s->t || !s->vx || s->n < 2)
        return 0;
    if (k == ARROW_ACCELERATION)
        return s->gx != NULL;
    if (k == ARROW_WEIGHT)
        return s->gx && s->mass > 0;
    if (k == ARROW_DRAG)
        return s->dx && s->mass > 0;
    return 1;
}

unsigned plot_vectors(struct plot *p, unsigned set, int labels)
{
    if (p->vectors)
        return p->vectors; /* planned already */
    unsigned drawn = 0;
    int panel = -1;
    for (int k = 0; k < ARROW_COUNT; k++) {
        const struct plot_arrow_kind *a = &plot_arrow_kinds[k];
        for (size_t i = 0; i < p->series.n; i++) {
            if (!(set & a->set) || !draws_arrow(&p->series.v[i], (enum plot_arrow)k))
                continue;
            if (panel < 0)
                panel = p->series.v[i].panel;
            drawn |= a->set;
            if (a->legend) {
                struct plot_style st = plot_line(a->color, 1.1);
                plot_legend_entry(p, panel, a->legend, LEGEND_ARROW, st);
                p->legend.v[p->legend.n - 1].arrow = k;
            }
            break;
        }
    }
    p->vectors = drawn;
    p->vectors_asked = set;
    p->vector_labels = labels && drawn;
    return drawn;
}

double plot_time_marks(struct plot *p, double step)
{
    if (p->time_step > 0)
        return p->time_step; /* planned already: one legend entry */
    double longest = 0;
    int first = -1;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->path || !s->t || s->n < 2)
            continue;
        double span = s->t[s->n - 1] - s->t[0];
        if (isfinite(span) && span > longest)
            longest = span;
        if (first < 0)
            first = (int)i;
    }
    p->time_step = 0;
    if (first < 0 || !(longest > 0) || step == 0)
        return 0;
    if (step < 0) {
        /* The smallest of 1, 2, 5 x 10^n that leaves at most 25 marks:
         * then at least 25 / 2.5 = 10. */
        double unit = pow(10, floor(log10(longest / 25)));
        static const double nice[] = {1, 2, 5, 10};
        step = 10 * unit;
        for (int k = 0; k < 4; k++)
            if (longest / (nice[k] * unit) <= 25 + 1e-9) {
                step = nice[k] * unit;
                break;
            }
    }
    p->time_step = step;
    char num[32], text[64];
    plot_format_input(num, sizeof num, step);
    snprintf(text, sizeof text, "Dots every %s s", num);
    struct plot_style dot = plot_marker(palette_black, DLIST_MARKER_CIRCLE, PLOT_TIME_MARK_PT);
    plot_legend_entry(p, p->series.v[first].panel, text, LEGEND_MARKER, dot);
    return step;
}

void plot_point(struct plot *p, int panel, double x, double y, struct plot_style style,
                const char *annotation, const char *legend)
{
    struct plot_point pt = {panel, x, y, style, dup_or_null(annotation), NAN};
    vec_push(&p->points, pt);
    size_t before = p->legend.n;
    plot_legend_entry(p, panel, legend, LEGEND_MARKER, style);
    if (p->legend.n > before)
        p->legend.v[before].point = (int)p->points.n - 1;
}

void plot_point_time(struct plot *p, double t)
{
    if (p->points.n)
        p->points.v[p->points.n - 1].t = t;
}

void plot_fill(struct plot *p, int panel, const double *x, const double *y, size_t n,
               struct rgba color, const char *legend)
{
    struct plot_fill f = {panel, dup_doubles(x, n), dup_doubles(y, n), n, color};
    vec_push(&p->fills, f);
    struct plot_style st = {.color = color};
    plot_legend_entry(p, panel, legend, LEGEND_FILL, st);
}

void plot_backdrop(struct plot *p, int panel, const double *x, const double *y, size_t n,
                   struct plot_style style)
{
    struct plot_backdrop b = {panel, dup_doubles(x, n), dup_doubles(y, n), n, style};
    vec_push(&p->backdrops, b);
}

void plot_sphere(struct plot *p, int panel, double distance, double scale, struct rgba color)
{
    struct plot_sphere s = {panel, distance, scale, color};
    vec_push(&p->spheres, s);
}

void plot_motion(struct plot *p, int panel,
                 void (*draw)(const void *ctx, int panel, double t, struct plot *frame),
                 void (*release)(void *ctx), void *ctx)
{
    if (p->motion.release)
        p->motion.release(p->motion.ctx);
    p->motion = (struct plot_motion){panel, draw, release, ctx};
}

struct plot_style plot_line(struct rgba color, double width_pt)
{
    struct plot_style s = {.color = color, .width_pt = width_pt};
    return s;
}

struct plot_style plot_marker(struct rgba color, enum dlist_marker shape, double radius_pt)
{
    struct plot_style s = {.color = color, .marker = 1, .shape = shape, .marker_pt = radius_pt};
    return s;
}

#define MINUS "\xE2\x88\x92"
#define THIN "\xE2\x80\x89"

void plot_superscript(char *buf, size_t n, int e)
{
    static const char *const digit[] = {"\xE2\x81\xB0", "\xC2\xB9", "\xC2\xB2", "\xC2\xB3",
                                        "\xE2\x81\xB4", "\xE2\x81\xB5", "\xE2\x81\xB6",
                                        "\xE2\x81\xB7", "\xE2\x81\xB8", "\xE2\x81\xB9"};
    char num[16];
    snprintf(num, sizeof num, "%d", e < 0 ? -e : e);
    size_t len = (size_t)snprintf(buf, n, "%s", e < 0 ? "\xE2\x81\xBB" : "");
    for (const char *d = num; *d && len < n; d++)
        len += (size_t)snprintf(buf + len, n - len, "%s", digit[*d - '0']);
}

/* Copy the plain digits in `num` ("-12345.00621") to buf with the true
 * minus and thin spaces between groups of three, as the SI brochure has
 * it: runs of five digits or more are grouped (12 345, 0.007 854), runs
 * of four are not (2574, 0.1332). */
static void group_digits(char *buf, size_t n, const char *num)
{
    size_t len = 0;
    const char *p = num;
    if (*p == '-') {
        len += (size_t)snprintf(buf + len, n - len, MINUS);
        p++;
    }
    size_t ni = strcspn(p, ".");
    for (size_t i = 0; i < ni && len < n; i++) {
        if (ni >= 5 && i > 0 && (ni - i) % 3 == 0)
            len += (size_t)snprintf(buf + len, n - len, THIN);
        if (len < n)
            len += (size_t)snprintf(buf + len, n - len, "%c", p[i]);
    }
    if (p[ni] == '.') {
        const char *d = p + ni + 1;
        size_t nd = strlen(d);
        if (len < n)
            len += (size_t)snprintf(buf + len, n - len, ".");
        for (size_t i = 0; i < nd && len < n; i++) {
            if (nd >= 5 && i > 0 && i % 3 == 0)
                len += (size_t)snprintf(buf + len, n - len, THIN);
            if (len < n)
                len += (size_t)snprintf(buf + len, n - len, "%c", d[i]);
        }
    }
}

void plot_format_fixed(char *buf, size_t n, double v, int decimals)
{
    char num[400];
    if (decimals < 0)
        decimals = 0;
    snprintf(num, sizeof num, "%.*f", decimals > 17 ? 17 : decimals, v);
    if (strspn(num, "-0.") == strlen(num) && num[0] == '-')
        memmove(num, num + 1, strlen(num)); /* no "-0.0" */
    group_digits(buf, n, num);
}

/* Decimals that show v to `sig` significant figures, trailing zeros
 * dropped; -1 when v needs a power of ten. `whole`: an exactly whole v is
 * shown in full (a key as typed). */
static int sig_decimals(double v, int sig, int whole_as_typed)
{
    double a = fabs(v);
    if (a == 0)
        return 0;
    /* Exactly whole: as typed (a key's value, a count). A result that is
     * whole only to within rounding (127 346 426.0000001) is not. */
    int whole = whole_as_typed && v == nearbyint(v);
    if ((a >= 1e5 && !(whole && a < 1e9)) || a < 1e-4)
        return -1; /* 8.003×10⁵: no more digits than the figures it has */
    if (whole)
        return 0;
    char num[64];
    int d = sig - 1 - (int)floor(log10(a));
    if (d < 0)
        d = 0;
    snprintf(num, sizeof num, "%.*f", d, a);
    size_t len = strlen(num);
    while (d > 0 && num[len - 1] == '0') {
        num[--len] = 0;
        d--;
    }
    return d;
}

/* v to `sig` significant figures in plot_format's style; `whole_as_typed`
 * keeps an exactly whole v in full, and with 2 every digit of the whole
 * part of an input (86 164 s, not 86 160). */
static void format_sig(char *buf, size_t n, double v, int sig, int whole_as_typed)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "%s", isnan(v) ? "n/a" : v > 0 ? "\xE2\x88\x9E" : MINUS "\xE2\x88\x9E");
        return;
    }
    int d = sig_decimals(v, sig, whole_as_typed);
    if (d >= 0) {
        /* Fewer figures than the whole part has: 1234 to two is 1200. */
        int lead = v != 0 ? (int)floor(log10(fabs(v))) : 0;
        if (!(whole_as_typed && v == nearbyint(v)) && whole_as_typed != 2 && lead + 1 > sig) {
            double unit = pow(10, lead + 1 - sig);
            plot_format_fixed(buf, n, nearbyint(v / unit) * unit, 0);
            return;
        }
        plot_format_fixed(buf, n, v, d);
        return;
    }
    /* m x 10^e with sig significant figures. */
    char num[64], mant[64], sup[32];
    snprintf(num, sizeof num, "%.*e", sig - 1, v);
    char *e = strchr(num, 'e');
    int ex = atoi(e + 1);
    *e = 0;
    size_t len = strlen(num);
    while (len > 1 && num[len - 1] == '0')
        num[--len] = 0;
    if (num[len - 1] == '.')
        num[--len] = 0;
    group_digits(mant, sizeof mant, num);
    plot_superscript(sup, sizeof sup, ex);
    snprintf(buf, n, "%s\xC3\x97" "10%s", mant, sup);
}

void plot_format(char *buf, size_t n, double v)
{
    format_sig(buf, n, v, PLOT_SIG, 1);
}

void plot_format_input(char *buf, size_t n, double v)
{
    format_sig(buf, n, v, PLOT_SIG, 2);
}

void plot_format_error(char *buf, size_t n, double v, double error)
{
    double a = fabs(v);
    if (!(error > 0) || !isfinite(error) || !isfinite(v) || a == 0) {
        plot_format(buf, n, v);
        return;
    }
    /* The finest place 10^k the error supports: 2 error <= 10^k, so the
     * printed value is within one unit of its last digit. */
    int k = (int)ceil(log10(2 * error));
    int sig = (int)floor(log10(a)) - k + 1;
    if (sig >= PLOT_SIG) {
        format_sig(buf, n, v, PLOT_SIG, 0);
        return;
    }
    format_sig(buf, n, v, sig < 1 ? 1 : sig, 0);
}

void plot_format_scaled(char *buf, size_t n, double v, double scale)
{
    plot_format(buf, n, isfinite(v) && isfinite(scale) && fabs(v) <= 1e-9 * fabs(scale) ? 0 : v);
}

int plot_list_decimals(const double *v, size_t n)
{
    int d = 0;
    for (size_t i = 0; i < n; i++) {
        int di = sig_decimals(v[i], PLOT_SIG, 1);
        if (di > d)
            d = di;
    }
    return d;
}

char *plot_kind_text(const char *text)
{
    size_t n = strlen(text);
    static const char *const cuts[] = {" (", " =", ": "};
    for (size_t k = 0; k < sizeof cuts / sizeof *cuts; k++) {
        const char *c = strstr(text, cuts[k]);
        if (c && c > text && (size_t)(c - text) < n)
            n = (size_t)(c - text);
    }
    char *s = mem_malloc(n + 1);
    memcpy(s, text, n);
    s[n] = 0;
    return s;
}

void plot_info(struct plot *p, const char *line)
{
    vec_push(&p->info, mem_strdup(line));
}
