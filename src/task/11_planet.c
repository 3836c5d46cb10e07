/* Task 11 `planet` (the challenge's second extension): a launch from a
 * rotating spherical planet. Panels: the ground track on a map of the
 * coastlines (planet-fixed, and the inertial path dashed), launch and
 * landing marked with their latitude and longitude; altitude against
 * downrange with the flat-ground parabola. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geo/coast.h"
#include "geo/globe.h"
#include "model/planet.h"
#include "task/common.h"
#include "task/energy.h"
#include "core/mem.h"

/* The model's inputs, and how the globe is seen. */
struct args {
    struct planet_params p;
    double view_lat, view_lon, view_distance; /* NaN: chosen from the flight */
    double m; /* kg: energy and forces */
    int energy;
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    {.name = "u", .kind = KEY_REAL, .def = 4000, .min = 0, .max = 1e6, .flags = KEY_MIN_OPEN,
         .unit = "m/s", .help = "launch speed relative to the ground", TASK_FIELD(T, p.u)},
    {.name = "theta", .kind = KEY_REAL, .def = 45, .min = 0, .max = 90, .flags = KEY_ANGLE,
         .unit = "deg", .unit_symbol = TASK_DEG, .symbol = "\xCE\xB8",
         .help = "elevation above the local horizontal", TASK_FIELD(T, p.theta)},
    {.name = "azimuth", .kind = KEY_REAL, .def = 90, .min = -360, .max = 360,
         .flags = KEY_ANGLE, .unit = "deg", .unit_symbol = TASK_DEG,
         .help = "direction, clockwise from north (90: east; at lat = +-90 from the lon "
             "meridian)",
         TASK_FIELD(T, p.azimuth)},
    {.name = "lat", .kind = KEY_REAL, .def = 51.5, .min = -90, .max = 90, .flags = KEY_ANGLE,
         .unit = "deg", .unit_symbol = TASK_DEG, .help = "launch latitude",
         TASK_FIELD(T, p.lat)},
    {.name = "lon", .kind = KEY_REAL, .def = 0, .min = -180, .max = 180, .flags = KEY_ANGLE,
         .unit = "deg", .unit_symbol = TASK_DEG, .help = "launch longitude",
         TASK_FIELD(T, p.lon)},
    KEY_H(0, T, p.h),
    {.name = "R_planet", .kind = KEY_REAL, .def = 6.371e6, .min = 0, .max = 1e12,
         .flags = KEY_MIN_OPEN, .unit = "m", .help = "planet radius", TASK_FIELD(T, p.R)},
    {.name = "GM", .kind = KEY_REAL, .def = 3.986004418e14, .min = 0, .max = 1e30,
         .flags = KEY_MIN_OPEN, .unit = "m^3/s^2",
         .help = "gravitational parameter G M of the planet", TASK_FIELD(T, p.GM)},
    {.name = "period", .kind = KEY_REAL, .def = 86164.0905, .min = -1e12, .max = 1e12,
         .unit = "s",
         .help = "sidereal rotation period (0: not rotating; negative: retrograde)",
         TASK_FIELD(T, p.period)},
    KEY_DT_METHOD(0.1, T, p.dt),
    KEY_METHOD(T, p.method),
    KEY_RTOL(T, p.rtol),
    {.name = "t_max", .kind = KEY_REAL, .def = 86400, .min = 0, .max = 1e9,
         .flags = KEY_MIN_OPEN, .unit = "s", .help = "the flight is followed no longer",
         TASK_FIELD(T, p.t_max)},
    {.name = "view_lat", .kind = KEY_REAL, .def = 0, .min = -90, .max = 90,
         .flags = KEY_ANGLE | KEY_AUTO, .unit = "deg", .unit_symbol = TASK_DEG,
         .help = "latitude the globe is seen from (auto: above the middle of the flight)",
         TASK_FIELD(T, view_lat)},
    {.name = "view_lon", .kind = KEY_REAL, .def = 0, .min = -180, .max = 180,
         .flags = KEY_ANGLE | KEY_AUTO, .unit = "deg", .unit_symbol = TASK_DEG,
         .help = "longitude the globe is seen from (auto: above the middle of the flight)",
         TASK_FIELD(T, view_lon)},
    {.name = "view_distance", .kind = KEY_REAL, .def = 0, .min = 0, .max = 1e15,
         .flags = KEY_MIN_OPEN | KEY_AUTO, .unit = "m",
         .help = "the camera's distance from the planet's centre (auto: the whole path in "
             "view)",
         TASK_FIELD(T, view_distance)},
    KEY_M(T, m),
    KEY_ENERGY(T, energy),
};
#undef T

static const char *const title_keys[] = {"u", "theta", "azimuth", "lat", "lon", "period",
                                         NULL};

/* The most turns of the planet under one flight that a figure shows. */
#define PLANET_TURNS_MAX 1000

/* The spans (s) of the flight and of the same launch on a planet that does
 * not turn, each followed until it lands, finishes an orbit or t_max. */
static void spans(const struct planet_params *pp, double *span, double *span0)
{
    struct planet_params still = *pp;
    still.period = 0;
    planet_predict(pp, span);
    planet_predict(&still, span0);
}

static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct args *a = args;
    const struct planet_params *pp = &a->p;
    if (!(a->view_distance > pp->R) && !isnan(a->view_distance)) {
        *bad = &a->view_distance;
        return err_fail(err, "view_distance = %g m puts the camera inside the planet "
                       "(R_planet = %g m); it is measured from the centre", a->view_distance,
                       pp->R);
    }
    if (pp->h == 0 && pp->theta == 0) {
        *bad = &pp->theta;
        return err_fail(err, "with h = 0 the ball must be launched above the horizontal (theta "
                       "> 0): at theta = 0 it starts on the surface moving along it, and below "
                       "orbital speed it is under the ground at once");
    }
    /* The flight and its twin, each followed for its span in steps of dt. */
    double span, span0;
    spans(pp, &span, &span0);
    /* A planet that turns a thousand times under the flight winds its
     * ground track round the globe as often: hundreds of thousands of
     * points to draw for a blot of ink (period = 1 s: 86 400 turns). */
    if (pp->period != 0 && span / fabs(pp->period) > PLANET_TURNS_MAX) {
        *bad = &pp->period;
        return err_fail(err, "period = %g s turns the planet %.3g times in the %.4g s the "
                       "flight is followed, winding its ground track round the globe as "
                       "often; at most %d turns: use |period| >= %.3g s, or a shorter t_max",
                       pp->period, span / fabs(pp->period), span, PLANET_TURNS_MAX,
                       span / PLANET_TURNS_MAX * 1.001);
    }
    return task_steps_fit(span + span0, &pp->dt, "the flight and its non-rotating twin", bad,
                          err);
}

/* The steps of the flight and its twin: rk45's are at most dt long, so
 * this is also its fewest (a sweep's work budget). */
static double work(const void *args, const void **key)
{
    const struct planet_params *pp = &((const struct args *)args)->p;
    double span, span0;
    spans(pp, &span, &span0);
    *key = &pp->dt;
    return (span + span0) / pp->dt;
}

struct results {
    struct planet_result r;
    double *lon, *lat;         /* planet-fixed ground track (deg) */
    double *ilon, *ilat;       /* the inertial path's (deg) */
    struct trajectory flat;    /* the flat-ground parabola */
    struct globe_view view;    /* the globe panel's camera */
};

/* Latitude and longitude (deg) of the points of path. */
static void lat_lon(const struct vec3 *v, size_t n, double *lat, double *lon)
{
    for (size_t i = 0; i < n; i++) {
        lat[i] = ballistic_rad2deg(vec3_lat(v[i]));
        lon[i] = ballistic_rad2deg(vec3_lon(v[i]));
    }
}

static void frame_view(const struct args *a, const struct planet_result *r,
                       struct globe_view *v);

/* energy = on: the inertial flight, kinetic m |v|^2 / 2 and potential
 * G M m (1/R - 1/r), into q or p (energy_add). */
static void energy(const struct args *a, const struct planet_result *r, struct quantities *q,
                   struct plot *p)
{
    size_t n = r->path.n ? r->path.n : 1;
    double *v = mem_malloc(3 * n * sizeof *v);
    for (size_t i = 0; i < r->path.n; i++) {
        v[i] = r->path.velocity[i].x;
        v[n + i] = r->path.velocity[i].y;
        v[2 * n + i] = r->path.velocity[i].z;
    }
    struct energy_flight f = {.t = r->path.t, .y = r->altitude, .vx = v, .vy = v + n,
                              .vz = v + 2 * n, .n = r->path.n, .m = a->m,
                              .g = a->p.GM / (a->p.R * a->p.R), .R = a->p.R};
    energy_add(&f, q, p);
    free(v);
}

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct planet_params *pp = args;
    struct results *res = results;
    struct planet_result *r = &res->r;
    if (planet_run(pp, r, err))
        return -1;
    int lands = r->fate == PLANET_LANDS;
    quantity_add(q, "lands", lands);
    const struct planet_errors *e = &r->error;
    if (lands)
        quantity_add_error(q, "T", r->T, e->T);
    else
        quantity_add(q, "T", r->T); /* the time followed: not a result */
    if (lands) {
        quantity_add_error(q, "lat_land", ballistic_rad2deg(r->lat_land), ballistic_rad2deg(e->lat));
        quantity_add_error(q, "lon_land", ballistic_rad2deg(r->lon_land), ballistic_rad2deg(e->lon));
        quantity_add_error(q, "downrange", r->downrange, e->downrange);
    }
    quantity_add_error(q, "y_max", r->y_max, e->y_max);
    if (isfinite(r->east_offset)) {
        quantity_add_error(q, "east_offset", r->east_offset, e->east);
        quantity_add_error(q, "north_offset", r->north_offset, e->north);
    }
    quantity_add(q, "R_flat", r->R_flat);
    size_t n = r->path.n;
    res->lon = mem_malloc(n * sizeof *res->lon);
    res->lat = mem_malloc(n * sizeof *res->lat);
    res->ilon = mem_malloc(n * sizeof *res->ilon);
    res->ilat = mem_malloc(n * sizeof *res->ilat);
    lat_lon(r->path.fixed, n, res->lat, res->lon);
    lat_lon(r->path.inertial, n, res->ilat, res->ilon);
    if (pp->theta < M_PI / 2) {
        struct launch flat = {pp->u, pp->theta, pp->h, pp->GM / (pp->R * pp->R)};
        ballistic_sample(&flat, 600, &res->flat);
    }
    /* The globe's camera: its view-projection matrix (row-major, planet-
     * fixed metres to clip coordinates) maps a point to the globe panel's
     * -1..1 square, which summary.json's panel plot_px puts on the image. */
    frame_view(args, r, &res->view);
    double m[16];
    globe_matrix(&res->view, m);
    quantity_add_list(q, "camera", m, 16);
    if (((const struct args *)args)->energy)
        energy(args, r, q, NULL);
    return 0;
}

/* An offset of the landing: 0 where it is within 1e-9 of the flight's size
 * (rounding, on a planet that does not turn), else to the digits its error
 * supports. */
static void offset_text(char *buf, size_t n, double v, double error, double scale)
{
    if (fabs(v) <= 1e-9 * scale)
        plot_format(buf, n, 0);
    else
        plot_format_error(buf, n, v, error);
}

/* "(lat°, lon°)" to 0.01 degree (about 1 km). */
static void place_text(char *buf, size_t n, const char *what, double lat, double lon)
{
    char a[32], b[32];
    plot_format(a, sizeof a, round(ballistic_rad2deg(lat) * 100) / 100);
    plot_format(b, sizeof b, round(ballistic_rad2deg(lon) * 100) / 100);
    snprintf(buf, n, "%s (%s" TASK_DEG ", %s" TASK_DEG ")", what, a, b);
}

/* A track in degrees as series, split where it crosses the antimeridian. */
static void track(struct plot *p, int pn, const char *name, const double *lon,
                  const double *lat, const double *t, size_t n, struct plot_style st,
                  const char *legend)
{
    size_t start = 0;
    for (size_t i = 1; i <= n; i++) {
        if (i < n && fabs(lon[i] - lon[i - 1]) <= 180)
            continue;
        if (i - start >= 2) {
            char id[48];
            snprintf(id, sizeof id, start ? "%s_%zu" : "%s", name, start);
            int s = plot_series(p, pn, id, lon + start, lat + start, i - start, st,
                                start ? NULL : legend);
            plot_series_time(p, s, t + start);
            p->series.v[s].piece = i < n; /* the last piece keeps its ball at the end */
        }
        start = i;
    }
}

/* What globe_runs hands on: each run becomes a backdrop line, or a series
 * (with its times, so the animation's ball flies along it). */
struct run_sink {
    struct plot *p;
    int panel;
    struct plot_style style;
    const char *name, *legend; /* name NULL: backdrop */
    const double *t;
    int count;
    size_t n; /* the whole path's points */
};

static void add_run(void *ctx, const double *u, const double *v, size_t i0, size_t m)
{
    struct run_sink *k = ctx;
    if (!k->name) {
        /* Only the stretches near the panel (its view spans -1..1): a close
         * view sees a small part of the hemisphere it could draw, and an
         * animation draws these every frame. */
        const double in = 1.05;
        size_t start = 0;
        for (size_t j = 1; j <= m; j++) {
            int near = j < m && fmin(u[j - 1], u[j]) <= in && fmax(u[j - 1], u[j]) >= -in &&
                       fmin(v[j - 1], v[j]) <= in && fmax(v[j - 1], v[j]) >= -in;
            if (near)
                continue;
            if (j - start >= 2)
                plot_backdrop(k->p, k->panel, u + start, v + start, j - start, k->style);
            start = j;
        }
        return;
    }
    char id[48];
    snprintf(id, sizeof id, k->count ? "%s_%d" : "%s", k->name, k->count);
    int s = plot_series(k->p, k->panel, id, u, v, m, k->style, k->count ? NULL : k->legend);
    if (k->t)
        plot_series_time(k->p, s, k->t + i0);
    /* A run that stops before the path's end: the path goes on out of
     * view, and so does its ball; the last one keeps it where it ends. */
    k->p->series.v[s].piece = i0 + m < k->n;
    k->count++;
}

/* The planet's surface as 3D polylines (planet-fixed, m): the graticule
 * every 15 degrees (points every 2 degrees), then the coastlines. Built
 * once; a view only projects them. */
struct surface {
    struct vec3 *pts;
    size_t *start; /* line k is pts[start[k] .. start[k + 1]) */
    size_t nlines, ngrid; /* the first ngrid lines are the graticule */
};

static void surface_line(struct surface *s, size_t *cap, size_t *lcap, size_t n)
{
    if (s->nlines + 2 > *lcap)
        s->start = mem_realloc(s->start, (*lcap = 2 * *lcap + 64) * sizeof *s->start);
    if (s->nlines == 0)
        s->start[0] = 0;
    size_t end = s->start[s->nlines] + n;
    if (end > *cap)
        s->pts = mem_realloc(s->pts, (*cap = 2 * end) * sizeof *s->pts);
    s->start[++s->nlines] = end;
}

static void surface_build(struct surface *s, double R)
{
    memset(s, 0, sizeof *s);
    size_t cap = 0, lcap = 0;
    for (int is_lat = 1; is_lat >= 0; is_lat--)
        for (int at = is_lat ? -75 : -180; at <= (is_lat ? 75 : 165); at += 15) {
            size_t n = is_lat ? 181 : 91;
            surface_line(s, &cap, &lcap, n);
            struct vec3 *q = s->pts + s->start[s->nlines - 1];
            for (size_t i = 0; i < n; i++) {
                double a = (is_lat ? -180.0 : -90.0) + 2.0 * (double)i;
                q[i] = globe_point(R, (is_lat ? at : a) * (M_PI / 180),
                                   (is_lat ? a : at) * (M_PI / 180));
            }
        }
    s->ngrid = s->nlines;
    size_t nc;
    const struct coast_line *coast = coast_lines(&nc);
    for (size_t i = 0; i < nc; i++) {
        surface_line(s, &cap, &lcap, coast[i].n);
        struct vec3 *q = s->pts + s->start[s->nlines - 1];
        for (size_t k = 0; k < coast[i].n; k++)
            q[k] = globe_point(R, coast[i].lat[k] * (M_PI / 180),
                               coast[i].lon[k] * (M_PI / 180));
    }
}

static void surface_free(struct surface *s)
{
    free(s->pts);
    free(s->start);
}

/* The largest |u| or |v| of the path in view v, relative to the ground
 * and inertial (the figure draws both; an animation flies the latter). */
static double path_extent(const struct globe_view *v, const struct planet_result *r)
{
    double ext = 0, u, w;
    for (size_t i = 0; i < 2 * r->path.n; i++) {
        struct vec3 at = i % 2 ? r->path.inertial[i / 2] : r->path.fixed[i / 2];
        if (!(globe_project(v, at, &u, &w) > 0))
            return INFINITY; /* behind the camera */
        ext = fmax(ext, fmax(fabs(u), fabs(w)));
    }
    return ext;
}

/* Whether the path's extent seen from distance D is at most fit. */
static int fits_at(struct globe_view *v, double lat, double lon, double D,
                   const struct planet_result *r, double fit)
{
    globe_view_at(v, v->R, lat, lon, D);
    return path_extent(v, r) <= fit;
}

/* The nearest camera distance in [lo, hi] from which the path's extent is
 * at most fit, by bisection (the extent only shrinks as the camera backs
 * away): lo when it fits already, hi when even hi does not. */
static double nearest_fit(struct globe_view *v, double lat, double lon,
                          const struct planet_result *r, double fit, double lo, double hi)
{
    if (fits_at(v, lat, lon, lo, r, fit))
        return lo;
    if (!fits_at(v, lat, lon, hi, r, fit))
        return hi;
    for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; i++) {
        double mid = sqrt(lo * hi);
        *(fits_at(v, lat, lon, mid, r, fit) ? &hi : &lo) = mid;
    }
    return hi;
}

/* The view: from above the middle of the flight (or view_lat, view_lon),
 * at a distance (or view_distance) that shows the whole path, and never
 * farther than shows the whole globe, unless the path needs it. */
static void frame_view(const struct args *a, const struct planet_result *r,
                       struct globe_view *v)
{
    double R = a->p.R;
    size_t mid = 0;
    while (mid + 1 < r->path.n && r->path.t[mid] < r->T / 2)
        mid++;
    struct vec3 at = r->path.fixed[mid];
    double wide = 0; /* the path's greatest angle from the launch */
    for (size_t i = 0; i < r->path.n; i++)
        wide = fmax(wide, vec3_angle(r->path.fixed[0], r->path.fixed[i]));
    if (wide > M_PI / 2) {
        /* Seen from above its middle, a path that goes far round (an
         * orbit) would be edge-on: look from half-way between the launch
         * site and the pole of the flight's plane instead. */
        struct vec3 n = vec3_cross(r->path.inertial[0], r->path.inertial[r->path.n / 4]);
        if (vec3_norm(n) > 0)
            at = vec3_add(vec3_unit(n), vec3_unit(r->path.fixed[0]));
    }
    double lat = isnan(a->view_lat) ? vec3_lat(at) : a->view_lat;
    double lon = isnan(a->view_lon) ? vec3_lon(at) : a->view_lon;
    v->R = R;
    double D = a->view_distance;
    if (isnan(D)) {
        /* The path in 80% of the view, the nearest first; from D_globe on
         * (the globe in 92% of it) in 92%, backing away as far as needed. */
        double k = 0.92 * GLOBE_SCALE, D_globe = R * sqrt(1 + 1 / (k * k));
        double D0 = R * 1.05 + 2 * fmax(r->y_max, 0);
        D = nearest_fit(v, lat, lon, r, 0.8, D0, fmax(D0, D_globe));
        if (D >= D_globe) {
            double hi = D;
            while (!fits_at(v, lat, lon, hi, r, 0.92) && hi < 1e12 * R)
                hi *= 4;
            D = nearest_fit(v, lat, lon, r, 0.92, D, hi);
        }
    }
    globe_view_at(v, R, lat, lon, D);
}

/* Surface s in view v, as backdrops of panel pn: the graticule, the
 * coastlines and the limb. */
static void globe_surface(struct plot *p, int pn, const struct globe_view *v,
                          const struct surface *s)
{
    enum { LIMB = 361 };
    double du[LIMB], dv[LIMB], rad = globe_limb(v);
    for (int i = 0; i < LIMB; i++) {
        du[i] = rad * cos(2 * M_PI * i / (LIMB - 1));
        dv[i] = rad * sin(2 * M_PI * i / (LIMB - 1));
    }
    struct run_sink grid = {p, pn, plot_line(palette_grey, TASK_LINE_PT * 0.25), NULL, NULL,
                            NULL, 0, 0};
    grid.style.color.a = 0.6f;
    struct run_sink land = {p, pn, plot_line(palette_black, TASK_LINE_PT * 0.35), NULL, NULL,
                            NULL, 0, 0};
    land.style.color.a = 0.7f;
    for (size_t k = 0; k < s->nlines; k++)
        globe_runs(v, s->pts + s->start[k], s->start[k + 1] - s->start[k], add_run,
                   k < s->ngrid ? &grid : &land);
    plot_backdrop(p, pn, du, dv, LIMB, plot_line(palette_grey, TASK_LINE_PT * 0.5));
}

/* A planet-fixed point as a marker of panel pn, when view v sees it. */
static void globe_mark(struct plot *p, int pn, const struct globe_view *v, struct vec3 at,
                       struct plot_style st)
{
    double u, w;
    if (globe_visible(v, at)) {
        globe_project(v, at, &u, &w);
        plot_point(p, pn, u, w, st, NULL, NULL);
    }
}

static struct plot_style launch_marker(void)
{
    return plot_marker(palette_green, DLIST_MARKER_SQUARE, TASK_POINT_PT);
}

static struct plot_style landing_marker(void)
{
    return plot_marker(palette_vermillion, DLIST_MARKER_DIAMOND, TASK_POINT_PT * 1.15);
}

/* What an animation's globe needs after the results are gone: the view at
 * t = 0, the planet's turn rate, and the path relative to the ground. */
struct turning {
    struct globe_view view;
    struct surface surface;
    double omega;    /* rad/s */
    size_t n;
    struct vec3 *fixed;
    double *t;
    int lands;
};

/* The globe at time t, seen by a camera fixed in space: the planet (its
 * surface, the launch site, the path relative to the ground, faint ahead
 * of the ball, and the landing point once it lands) turned by omega t.
 * The path's head is the ball: R(omega t) fixed(t) = inertial(t). */
static void turning_draw(const void *ctx, int pn, double t, struct plot *p)
{
    const struct turning *g = ctx;
    /* After the flight (another panel's curve may run longer) the planet
     * stays as it was at the end. */
    if (t > g->t[g->n - 1])
        t = g->t[g->n - 1];
    struct globe_view v = g->view;
    globe_view_turn(&v, g->omega * t);
    globe_surface(p, pn, &v, &g->surface);
    struct run_sink ahead = {p, pn, plot_line(palette_blue, TASK_LINE_PT), "ahead", NULL, NULL, 0, 0};
    ahead.style.color.a *= 0.3f;
    globe_runs(&v, g->fixed, g->n, add_run, &ahead);
    size_t k = 0;
    while (k + 1 < g->n && g->t[k + 1] <= t)
        k++;
    struct vec3 *pre = mem_malloc((k + 2) * sizeof *pre);
    memcpy(pre, g->fixed, (k + 1) * sizeof *pre);
    size_t m = k + 1;
    if (k + 1 < g->n && g->t[k + 1] > g->t[k] && t > g->t[k]) {
        double f = (t - g->t[k]) / (g->t[k + 1] - g->t[k]);
        pre[m++] = vec3_add(g->fixed[k], vec3_scale(vec3_add(g->fixed[k + 1],
                                                       vec3_scale(g->fixed[k], -1)), f));
    }
    struct run_sink done = {p, pn, plot_line(palette_blue, TASK_LINE_PT), "track", NULL, NULL, 0, 0};
    globe_runs(&v, pre, m, add_run, &done);
    free(pre);
    globe_mark(p, pn, &v, g->fixed[0], launch_marker());
    if (g->lands && t >= g->t[g->n - 1])
        globe_mark(p, pn, &v, g->fixed[g->n - 1], landing_marker());
}

static void turning_free(void *ctx)
{
    struct turning *g = ctx;
    surface_free(&g->surface);
    free(g->fixed);
    free(g->t);
    free(g);
}

/* Panel: the globe seen from outside, the path relative to the ground
 * over the coastlines and a graticule, the inertial path dashed. In an
 * animation the camera stays fixed in space and the planet turns under
 * the flight (turning_draw); the ball flies the inertial path. */
static void globe_panel(struct plot *p, const struct planet_params *pp,
                        const struct planet_result *r, const struct globe_view *view)
{
    int pn = plot_panel(p, NULL, NULL);
    struct plot_panel *panel = &p->panels.v[pn];
    panel->title = mem_strdup("The flight over the planet");
    panel->bare = panel->equal = panel->has_lim = panel->own_view = 1;
    panel->lim[0] = panel->lim[2] = -1;
    panel->lim[1] = panel->lim[3] = 1;
    struct rgba ocean = {0.84f, 0.91f, 0.99f, 1};
    plot_sphere(p, pn, view->D / view->R, view->scale, ocean);
    struct turning *g = mem_malloc(sizeof *g);
    *g = (struct turning){*view, {0}, planet_omega(pp->period), r->path.n,
                          mem_malloc(r->path.n * sizeof *g->fixed),
                          mem_malloc(r->path.n * sizeof *g->t), r->fate == PLANET_LANDS};
    surface_build(&g->surface, pp->R);
    globe_surface(p, pn, view, &g->surface);

    struct run_sink inertial = {p, pn, task_dashed(palette_orange, TASK_LINE_PT * 0.8),
                                "globe_inertial", NULL, r->path.t, 0, r->path.n};
    globe_runs(view, r->path.inertial, r->path.n, add_run, &inertial);
    struct run_sink track = {p, pn, plot_line(palette_blue, TASK_LINE_PT), "globe_track", NULL, NULL, 0, 0};
    globe_runs(view, r->path.fixed, r->path.n, add_run, &track);
    globe_mark(p, pn, view, r->path.fixed[0], launch_marker());
    if (r->fate == PLANET_LANDS)
        globe_mark(p, pn, view, r->path.fixed[r->path.n - 1], landing_marker());

    memcpy(g->fixed, r->path.fixed, r->path.n * sizeof *g->fixed);
    memcpy(g->t, r->path.t, r->path.n * sizeof *g->t);
    plot_motion(p, pn, turning_draw, turning_free, g);
}

static const char *fate_note(enum planet_fate f)
{
    switch (f) {
    case PLANET_ESCAPES: return "at or above escape speed: the ball never comes down; "
                                "its path is drawn to t_max";
    case PLANET_ORBITS: return "the ball goes into orbit (its periapsis is above the surface); "
                               "one revolution is drawn";
    case PLANET_T_MAX: return "still flying at t_max; the path is drawn to t_max";
    default: return NULL;
    }
}

/* The altitude series s moves at (d ground / dt, d altitude / dt): the
 * speed over the ground, scaled from |r| down to R, and the climb, from
 * the velocity relative to the turning planet; its acceleration is
 * gravity, GM / r^2 down the local vertical. For `vectors`. */
static void altitude_motion(struct plot *p, int s, const struct planet_params *pp,
                            const struct planet_result *r, double m)
{
    size_t n = r->path.n ? r->path.n : 1;
    double *vx = mem_malloc(n * sizeof *vx), *vy = mem_malloc(n * sizeof *vy);
    double *gx = mem_calloc(n, sizeof *gx), *gy = mem_malloc(n * sizeof *gy);
    struct vec3 w = {0, 0, planet_omega(pp->period)};
    for (size_t i = 0; i < r->path.n; i++) {
        struct vec3 x = r->path.inertial[i];
        double d = vec3_norm(x);
        struct vec3 up = vec3_scale(x, 1 / d);
        struct vec3 rel = vec3_add(r->path.velocity[i], vec3_scale(vec3_cross(w, x), -1));
        double climb = vec3_dot(rel, up);
        vx[i] = pp->R / d * vec3_norm(vec3_add(rel, vec3_scale(up, -climb)));
        vy[i] = climb;
        gy[i] = -pp->GM / (d * d);
    }
    plot_series_path(p, s, vx, vy);
    plot_series_accel(p, s, gx, gy, NULL, NULL, m);
    free(vx);
    free(vy);
    free(gx);
    free(gy);
}

static void describe(const void *args, const void *results, const char *title, struct plot *p)
{
    const struct planet_params *pp = args;
    const struct results *res = results;
    const struct planet_result *r = &res->r;
    char text[160], a[32], b[32];
    plot_init(p, title);
    p->cols = 2;
    p->clock = 1; /* on the globe, panel 0 */
    if (fate_note(r->fate))
        p->note = mem_strdup(fate_note(r->fate));

    globe_panel(p, pp, r, &res->view);
    int p1 = plot_panel(p, "Longitude (" TASK_DEG ")", "Latitude (" TASK_DEG ")");
    p->panels.v[p1].title = mem_strdup("Ground track");
    plot_include(p, p1, 0, -180);
    plot_include(p, p1, 0, 180);
    plot_include(p, p1, 1, -90);
    plot_include(p, p1, 1, 90);
    p->panels.v[p1].exact_x = p->panels.v[p1].exact_y = p->panels.v[p1].degrees = 1;
    size_t nc;
    const struct coast_line *coast = coast_lines(&nc);
    struct plot_style land = plot_line(palette_grey, TASK_LINE_PT * 0.35);
    for (size_t i = 0; i < nc; i++)
        plot_backdrop(p, p1, coast[i].lon, coast[i].lat, coast[i].n, land);
    size_t n = r->path.n;
    track(p, p1, "inertial", res->ilon, res->ilat, r->path.t, n,
          task_dashed(palette_orange, TASK_LINE_PT * 0.8), "Inertial path");
    track(p, p1, "track", res->lon, res->lat, r->path.t, n,
          plot_line(palette_blue, TASK_LINE_PT), "Ground track (planet-fixed)");
    place_text(text, sizeof text, "Launch", pp->lat, pp->lon);
    plot_point(p, p1, ballistic_rad2deg(pp->lon), ballistic_rad2deg(pp->lat), launch_marker(), NULL, text);
    if (r->fate == PLANET_LANDS) {
        place_text(text, sizeof text, "Landing", r->lat_land, r->lon_land);
        plot_point(p, p1, ballistic_rad2deg(r->lon_land), ballistic_rad2deg(r->lat_land), landing_marker(), NULL,
                   text);
        if (r->path.n)
            plot_point_time(p, r->path.t[r->path.n - 1]);
    }

    int p2 = plot_panel(p, "Ground distance (m)", "Altitude (m)");
    p->main_panel = p2; /* the user's xlim/ylim/labels mean this one */
    p->panels.v[p2].title = mem_strdup("Altitude along the flight");
    plot_include(p, p2, 0, 0);
    plot_include(p, p2, 1, 0);
    int s = plot_series(p, p2, "altitude", r->ground, r->altitude, n,
                        plot_line(palette_blue, TASK_LINE_PT), "On the rotating sphere");
    plot_series_time(p, s, r->path.t);
    altitude_motion(p, s, pp, r, ((const struct args *)args)->m);
    if (res->flat.n)
        task_path(p, p2, "flat", &res->flat, pp->GM / (pp->R * pp->R), ((const struct args *)args)->m,
                  task_dashed(palette_black, TASK_LINE_PT * 0.9),
                  "Flat ground, g\xE2\x82\x80 = GM/R\xC2\xB2");

    const struct planet_errors *e = &r->error;
    if (r->fate == PLANET_LANDS) {
        plot_format_error(a, sizeof a, r->T, e->T);
        plot_format_error(b, sizeof b, r->downrange, e->downrange);
        snprintf(text, sizeof text, "T = %s s, downrange %s m", a, b);
        plot_info(p, text);
    } else {
        plot_format(a, sizeof a, r->T);
        snprintf(text, sizeof text, "Followed for %s s: no landing", a);
        plot_info(p, text);
    }
    plot_format_error(a, sizeof a, r->y_max, e->y_max);
    snprintf(text, sizeof text, "Highest: %s m above the surface", a);
    plot_info(p, text);
    if (isfinite(r->east_offset)) {
        /* Offsets are parts of the flight's own length: what is 1e-9 of it
         * is the integrator's rounding (a planet that does not turn). */
        double scale = fmax(fmax(fabs(r->east_offset), fabs(r->north_offset)), r->downrange);
        offset_text(a, sizeof a, r->east_offset, e->east, scale);
        offset_text(b, sizeof b, r->north_offset, e->north, scale);
        snprintf(text, sizeof text, "Against a planet that does not turn: %s m east, %s m "
                 "north", a, b);
        plot_info(p, text);
    }
    plot_format(a, sizeof a, r->R_flat);
    snprintf(text, sizeof text, "Flat-ground range u\xC2\xB2 sin 2" TASK_THETA " / g\xE2\x82\x80 = %s m",
             a);
    plot_info(p, text);
    task_method_line(text, sizeof text, pp->method, pp->dt, pp->rtol);
    plot_info(p, text);
    if (((const struct args *)args)->energy)
        energy(args, r, NULL, p);
}

static void release(void *results)
{
    struct results *res = results;
    planet_free(&res->r);
    free(res->lon);
    free(res->lat);
    free(res->ilon);
    free(res->ilat);
    integrate_trajectory_free(&res->flat);
}

/* What run reports (docs/tasks.md), in its order. */
static const struct quantity_spec quantities[] = {
    {.name = "lands", .kind = Q_NUMBER, .unit = "",
     .meaning = "1 when the flight comes back to the surface, 0 for an orbit or an escape"},
    {.name = "T", .kind = Q_NUMBER, .unit = "s",
     .meaning = "flight time (the time followed when it does not land)"},
    {.name = "lat_land", .kind = Q_NUMBER, .unit = "deg", .when = "lands = 1",
     .meaning = "latitude of the landing (planet-fixed)"},
    {.name = "lon_land", .kind = Q_NUMBER, .unit = "deg", .when = "lands = 1",
     .meaning = "longitude of the landing (planet-fixed)"},
    {.name = "downrange", .kind = Q_NUMBER, .unit = "m", .when = "lands = 1",
     .meaning = "R times the angle between launch and landing: the great circle"},
    {.name = "y_max", .kind = Q_NUMBER, .unit = "m", .meaning = "the greatest altitude"},
    {.name = "east_offset", .kind = Q_NUMBER, .unit = "m", .when = "lands = 1",
     .meaning = "R cos(lat0) (lon - lon0) from the landing (lat0, lon0) on a planet that "
                "does not turn"},
    {.name = "north_offset", .kind = Q_NUMBER, .unit = "m", .when = "lands = 1",
     .meaning = "R (lat - lat0) from that landing"},
    {.name = "R_flat", .kind = Q_NUMBER, .unit = "m",
     .meaning = "the flat-ground range u^2 sin 2theta / g0, g0 = GM/R^2"},
    {.name = "camera", .kind = Q_LIST, .unit = "",
     .meaning = "the globe's 4x4 view-projection matrix, row-major: planet-fixed metres to "
                "clip coordinates"},
    ENERGY_QUANTITIES(ENERGY_FIELDS),
};

const struct task task_planet = {
    .number = 11,
    .name = "planet",
    .title = "a launch from a rotating planet",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .quantities = quantities,
    .nquantities = TASK_NKEYS(quantities),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct results),
    .check = check,
    .work = work,
    .run = run,
    .describe = describe,
    .release = release,
};
