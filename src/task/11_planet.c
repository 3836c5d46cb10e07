/* Task 11 `planet` (the challenge's second extension): a launch from a
 * rotating spherical planet. Panels: the ground track on a map of the
 * coastlines (planet-fixed, and the inertial path dashed), launch and
 * landing marked with their latitude and longitude; altitude against
 * downrange with the flat-ground parabola. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "geo/coast.h"
#include "geo/globe.h"
#include "model/planet.h"
#include "task/common.h"

/* The model's inputs, and how the globe is seen. */
struct args {
    struct planet_params p;
    double view_lat, view_lon, view_distance; /* NaN: chosen from the flight */
};
_Static_assert(offsetof(struct args, p) == 0, "the model reads its inputs first");

#define T struct args
static const struct key_spec keys[] = {
    {"u", KEY_REAL, 4000, NULL, 0, 1e6, KEY_MIN_OPEN, "m/s", "launch speed relative to the ground",
     NULL, TASK_FIELD(T, p.u)},
    {"theta", KEY_REAL, 45, NULL, 0, 90, KEY_ANGLE, "deg",
     "elevation above the local horizontal", NULL, TASK_FIELD(T, p.theta)},
    {"azimuth", KEY_REAL, 90, NULL, -360, 360, KEY_ANGLE, "deg",
     "direction, clockwise from north (90: east)", NULL, TASK_FIELD(T, p.azimuth)},
    {"lat", KEY_REAL, 51.5, NULL, -90, 90, KEY_ANGLE, "deg", "launch latitude", NULL,
     TASK_FIELD(T, p.lat)},
    {"lon", KEY_REAL, 0, NULL, -180, 180, KEY_ANGLE, "deg", "launch longitude", NULL,
     TASK_FIELD(T, p.lon)},
    KEY_H(0, T, p.h),
    {"R_planet", KEY_REAL, 6.371e6, NULL, 0, 1e12, KEY_MIN_OPEN, "m", "planet radius", NULL,
     TASK_FIELD(T, p.R)},
    {"GM", KEY_REAL, 3.986004418e14, NULL, 0, 1e30, KEY_MIN_OPEN, "m^3/s^2",
     "gravitational parameter G M of the planet", NULL, TASK_FIELD(T, p.GM)},
    {"period", KEY_REAL, 86164.0905, NULL, -1e12, 1e12, 0, "s",
     "sidereal rotation period (0: not rotating; negative: retrograde)", NULL,
     TASK_FIELD(T, p.period)},
    KEY_DT(0.1, "time step", T, p.dt),
    {"method", KEY_CHOICE, 1, NULL, 0, 0, 0, "", "integrator: verlet or rk4", "verlet,rk4",
     TASK_FIELD(T, p.method)},
    {"t_max", KEY_REAL, 86400, NULL, 0, 1e9, KEY_MIN_OPEN, "s", "the flight is followed no longer",
     NULL, TASK_FIELD(T, p.t_max)},
    {"view_lat", KEY_REAL, 0, NULL, -90, 90, KEY_ANGLE | KEY_AUTO, "deg",
     "latitude the globe is seen from (auto: above the middle of the flight)", NULL,
     TASK_FIELD(T, view_lat)},
    {"view_lon", KEY_REAL, 0, NULL, -180, 180, KEY_ANGLE | KEY_AUTO, "deg",
     "longitude the globe is seen from (auto: above the middle of the flight)", NULL,
     TASK_FIELD(T, view_lon)},
    {"view_distance", KEY_REAL, 0, NULL, 0, 1e15, KEY_MIN_OPEN | KEY_AUTO, "m",
     "the camera's distance from the planet's centre (auto: the whole path in view)", NULL,
     TASK_FIELD(T, view_distance)},
};
#undef T

static const char *const title_keys[] = {"u", "theta", "azimuth", "lat", "lon", "period",
                                         NULL};

static int check(const void *args, const void **bad, struct ap_err *err)
{
    const struct args *a = args;
    const struct planet_params *pp = &a->p;
    if (!(a->view_distance > pp->R) && !isnan(a->view_distance)) {
        *bad = &a->view_distance;
        return ap_fail(err, "view_distance = %g m puts the camera inside the planet "
                       "(R_planet = %g m); it is measured from the centre", a->view_distance,
                       pp->R);
    }
    if (pp->h == 0 && pp->theta == 0) {
        *bad = &pp->theta;
        return ap_fail(err, "with h = 0 the ball must be launched above the horizontal (theta "
                       "> 0): at theta = 0 it starts on the surface moving along it, and below "
                       "orbital speed it is under the ground at once");
    }
    /* The flight and the same launch on a planet that does not turn, each
     * followed for its predicted span, in steps of dt. */
    struct planet_params still = *pp;
    still.period = 0;
    double span, span0;
    planet_predict(pp, &span);
    planet_predict(&still, &span0);
    return task_steps_fit(span + span0, &pp->dt, "the flight and its non-rotating twin", bad,
                          err);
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
        lat[i] = rad2deg(v3_lat(v[i]));
        lon[i] = rad2deg(v3_lon(v[i]));
    }
}

static void frame_view(const struct args *a, const struct planet_result *r,
                       struct globe_view *v);

static int run(const void *args, void *results, struct quantities *q, struct ap_err *err)
{
    const struct planet_params *pp = args;
    struct results *res = results;
    struct planet_result *r = &res->r;
    if (planet_run(pp, r, err))
        return -1;
    int lands = r->fate == PLANET_LANDS;
    quantities_add(q, "lands", lands);
    quantities_add(q, "T", r->T);
    if (lands) {
        quantities_add(q, "lat_land", rad2deg(r->lat_land));
        quantities_add(q, "lon_land", rad2deg(r->lon_land));
        quantities_add(q, "downrange", r->downrange);
    }
    quantities_add(q, "y_max", r->y_max);
    if (isfinite(r->east_offset)) {
        quantities_add(q, "east_offset", r->east_offset);
        quantities_add(q, "north_offset", r->north_offset);
    }
    quantities_add(q, "R_flat", r->R_flat);
    size_t n = r->path.n;
    res->lon = ap_malloc(n * sizeof *res->lon);
    res->lat = ap_malloc(n * sizeof *res->lat);
    res->ilon = ap_malloc(n * sizeof *res->ilon);
    res->ilat = ap_malloc(n * sizeof *res->ilat);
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
    quantities_add_list(q, "camera", m, 16);
    return 0;
}

/* "(lat°, lon°)" to 0.01 degree (about 1 km). */
static void place_text(char *buf, size_t n, const char *what, double lat, double lon)
{
    char a[32], b[32];
    plot_format(a, sizeof a, round(rad2deg(lat) * 100) / 100);
    plot_format(b, sizeof b, round(rad2deg(lon) * 100) / 100);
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
};

static void add_run(void *ctx, const double *u, const double *v, size_t i0, size_t m)
{
    struct run_sink *k = ctx;
    if (!k->name) {
        plot_backdrop(k->p, k->panel, u, v, m, k->style);
        return;
    }
    char id[48];
    snprintf(id, sizeof id, k->count ? "%s_%d" : "%s", k->name, k->count);
    int s = plot_series(k->p, k->panel, id, u, v, m, k->style, k->count ? NULL : k->legend);
    if (k->t)
        plot_series_time(k->p, s, k->t + i0);
    k->count++;
}

/* Points on the sphere along a line of latitude or longitude (deg), every
 * 2 degrees, into pts (up to 181). */
static size_t graticule_line(double R, int is_lat, double at, struct vec3 *pts)
{
    size_t n = 0;
    for (int a = is_lat ? -180 : -90; a <= (is_lat ? 180 : 90); a += 2) {
        double lat = is_lat ? at : a, lon = is_lat ? a : at;
        pts[n++] = globe_point(R, lat * (M_PI / 180), lon * (M_PI / 180));
    }
    return n;
}

/* The largest |u| or |v| of the path in view v. */
static double path_extent(const struct globe_view *v, const struct planet_result *r)
{
    double ext = 0, u, w;
    for (size_t i = 0; i < r->path.n; i++)
        if (globe_project(v, r->path.fixed[i], &u, &w) > 0)
            ext = fmax(ext, fmax(fabs(u), fabs(w)));
        else
            return INFINITY; /* behind the camera */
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
    double lat = isnan(a->view_lat) ? v3_lat(r->path.fixed[mid]) : a->view_lat;
    double lon = isnan(a->view_lon) ? v3_lon(r->path.fixed[mid]) : a->view_lon;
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

/* Panel: the globe seen from outside, the ground track over the
 * coastlines and a graticule every 15 degrees, the inertial path dashed. */
static void globe_panel(struct plot *p, const struct planet_params *pp,
                        const struct planet_result *r, const struct globe_view *view)
{
    int pn = plot_panel(p, NULL, NULL);
    struct plot_panel *panel = &p->panels.v[pn];
    panel->title = ap_strdup("The flight over the planet");
    panel->bare = panel->equal = panel->has_lim = 1;
    panel->lim[0] = panel->lim[2] = -1;
    panel->lim[1] = panel->lim[3] = 1;
    struct globe_view v = *view;

    /* The disc, then its limb. */
    enum { LIMB = 361 };
    double du[LIMB], dv[LIMB], rad = globe_limb(&v);
    for (int i = 0; i < LIMB; i++) {
        du[i] = rad * cos(2 * M_PI * i / (LIMB - 1));
        dv[i] = rad * sin(2 * M_PI * i / (LIMB - 1));
    }
    struct rgba ocean = {0.84f, 0.91f, 0.99f, 1};
    plot_sphere(p, pn, v.D / v.R, v.scale, ocean);
    struct vec3 pts[200];
    struct run_sink grid = {p, pn, plot_line(palette_grey, TASK_LINE_PT * 0.25), NULL, NULL,
                            NULL, 0};
    grid.style.color.a = 0.6f;
    for (int lat = -75; lat <= 75; lat += 15)
        globe_runs(&v, pts, graticule_line(pp->R, 1, lat, pts), add_run, &grid);
    for (int lon = -180; lon < 180; lon += 15)
        globe_runs(&v, pts, graticule_line(pp->R, 0, lon, pts), add_run, &grid);
    size_t nc;
    const struct coast_line *coast = coast_lines(&nc);
    struct run_sink land = {p, pn, plot_line(palette_black, TASK_LINE_PT * 0.35), NULL, NULL,
                            NULL, 0};
    land.style.color.a = 0.7f;
    struct vec3 *cp = NULL;
    size_t cap = 0;
    for (size_t i = 0; i < nc; i++) {
        if (coast[i].n > cap)
            cp = ap_realloc(cp, (cap = coast[i].n) * sizeof *cp);
        for (size_t k = 0; k < coast[i].n; k++)
            cp[k] = globe_point(pp->R, coast[i].lat[k] * (M_PI / 180),
                                coast[i].lon[k] * (M_PI / 180));
        globe_runs(&v, cp, coast[i].n, add_run, &land);
    }
    free(cp);
    plot_backdrop(p, pn, du, dv, LIMB, plot_line(palette_grey, TASK_LINE_PT * 0.5));

    struct run_sink inertial = {p, pn, task_dashed(palette_orange, TASK_LINE_PT * 0.8),
                                "globe_inertial", NULL, r->path.t, 0};
    globe_runs(&v, r->path.inertial, r->path.n, add_run, &inertial);
    struct run_sink track = {p, pn, plot_line(palette_blue, TASK_LINE_PT),
                             "globe_track", NULL, r->path.t, 0};
    globe_runs(&v, r->path.fixed, r->path.n, add_run, &track);
    double u, w;
    if (globe_visible(&v, r->path.fixed[0])) {
        globe_project(&v, r->path.fixed[0], &u, &w);
        plot_point(p, pn, u, w, plot_marker(palette_green, DL_MARKER_SQUARE, TASK_POINT_PT),
                   NULL, NULL);
    }
    if (r->fate == PLANET_LANDS && globe_visible(&v, r->path.fixed[r->path.n - 1])) {
        globe_project(&v, r->path.fixed[r->path.n - 1], &u, &w);
        plot_point(p, pn, u, w,
                   plot_marker(palette_vermillion, DL_MARKER_DIAMOND, TASK_POINT_PT * 1.15),
                   NULL, NULL);
    }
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
        p->note = ap_strdup(fate_note(r->fate));

    globe_panel(p, pp, r, &res->view);
    int p1 = plot_panel(p, "Longitude (" TASK_DEG ")", "Latitude (" TASK_DEG ")");
    p->panels.v[p1].title = ap_strdup("Ground track");
    plot_include(p, p1, 0, -180);
    plot_include(p, p1, 0, 180);
    plot_include(p, p1, 1, -90);
    plot_include(p, p1, 1, 90);
    p->panels.v[p1].exact_x = p->panels.v[p1].exact_y = 1;
    size_t nc;
    const struct coast_line *coast = coast_lines(&nc);
    struct plot_style land = plot_line(palette_grey, TASK_LINE_PT * 0.35);
    for (size_t i = 0; i < nc; i++)
        plot_backdrop(p, p1, coast[i].lon, coast[i].lat, coast[i].n, land);
    plot_legend_entry(p, p1, "Coastlines (Natural Earth)", LEGEND_LINE, land);
    size_t n = r->path.n;
    track(p, p1, "inertial", res->ilon, res->ilat, r->path.t, n,
          task_dashed(palette_orange, TASK_LINE_PT * 0.8), "Inertial path");
    track(p, p1, "track", res->lon, res->lat, r->path.t, n,
          plot_line(palette_blue, TASK_LINE_PT), "Ground track (planet-fixed)");
    place_text(text, sizeof text, "Launch", pp->lat, pp->lon);
    plot_point(p, p1, rad2deg(pp->lon), rad2deg(pp->lat),
               plot_marker(palette_green, DL_MARKER_SQUARE, TASK_POINT_PT), NULL, text);
    if (r->fate == PLANET_LANDS) {
        place_text(text, sizeof text, "Landing", r->lat_land, r->lon_land);
        plot_point(p, p1, rad2deg(r->lon_land), rad2deg(r->lat_land),
                   plot_marker(palette_vermillion, DL_MARKER_DIAMOND, TASK_POINT_PT * 1.15),
                   NULL, text);
    }

    int p2 = plot_panel(p, "Downrange distance (m)", "Altitude (m)");
    p->main_panel = p2; /* the user's xlim/ylim/labels mean this one */
    p->panels.v[p2].title = ap_strdup("Altitude against downrange");
    plot_include(p, p2, 0, 0);
    plot_include(p, p2, 1, 0);
    int s = plot_series(p, p2, "altitude", r->ground, r->altitude, n,
                        plot_line(palette_blue, TASK_LINE_PT), "On the rotating sphere");
    plot_series_time(p, s, r->path.t);
    if (res->flat.n)
        task_path(p, p2, "flat", &res->flat, task_dashed(palette_black, TASK_LINE_PT * 0.9),
                  "Flat ground, g\xE2\x82\x80 = GM/R\xC2\xB2");

    if (r->fate == PLANET_LANDS) {
        plot_format(a, sizeof a, r->T);
        plot_format(b, sizeof b, r->downrange);
        snprintf(text, sizeof text, "T = %s s, downrange %s m", a, b);
        plot_info(p, text);
    } else {
        plot_format(a, sizeof a, r->T);
        snprintf(text, sizeof text, "Followed for %s s: no landing", a);
        plot_info(p, text);
    }
    plot_format(a, sizeof a, r->y_max);
    snprintf(text, sizeof text, "Highest: %s m above the surface", a);
    plot_info(p, text);
    if (isfinite(r->east_offset)) {
        plot_format(a, sizeof a, r->east_offset);
        plot_format(b, sizeof b, r->north_offset);
        snprintf(text, sizeof text, "Against a planet that does not turn: %s m east, %s m "
                 "north", a, b);
        plot_info(p, text);
    }
    plot_format(a, sizeof a, r->R_flat);
    snprintf(text, sizeof text, "Flat-ground range u\xC2\xB2 sin 2" TASK_THETA " / g\xE2\x82\x80 = %s m",
             a);
    plot_info(p, text);
    plot_format(a, sizeof a, pp->dt);
    snprintf(text, sizeof text, "Integrator: %s, \xCE\x94t = %s s", task_method_name(pp->method),
             a);
    plot_info(p, text);
}

static void release(void *results)
{
    struct results *res = results;
    planet_free(&res->r);
    free(res->lon);
    free(res->lat);
    free(res->ilon);
    free(res->ilat);
    trajectory_free(&res->flat);
}

const struct task task_planet = {
    .number = 11,
    .name = "planet",
    .title = "a launch from a rotating planet",
    .keys = keys,
    .nkeys = TASK_NKEYS(keys),
    .title_keys = title_keys,
    .args_size = sizeof(struct args),
    .results_size = sizeof(struct results),
    .check = check,
    .run = run,
    .describe = describe,
    .release = release,
};
