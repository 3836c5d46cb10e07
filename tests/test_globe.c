/* The orthographic globe view: projection, the hidden far side, the limb,
 * and the runs of a polyline that the sphere cuts. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "geo/globe.h"

#define R 6.371e6
#define D2R (M_PI / 180)

static int runs, points;

static void count(void *ctx, const double *u, const double *v, size_t i0, size_t m)
{
    (void)ctx;
    (void)u;
    (void)v;
    (void)i0;
    runs++;
    points += (int)m;
}

int main(void)
{
    /* Over many views: the point below the camera projects to the centre,
     * its antipode is hidden, east is to the right and north up. */
    for (int lat = -90; lat <= 90; lat += 15)
        for (int lon = -180; lon < 180; lon += 30) {
            struct globe_view v;
            globe_view_at(&v, R, lat * D2R, lon * D2R, 2 * R);
            double u, w, d;
            struct vec3 c = globe_point(R, lat * D2R, lon * D2R);
            globe_project(&v, c, &u, &w, &d);
            CHECK(fabs(u) < 1e-12 && fabs(w) < 1e-12 && check_close(d, R, 1e-12, 0),
                  "(%d, %d): the point below projects to the centre", lat, lon);
            CHECK(globe_visible(&v, c), "(%d, %d): the point below is seen", lat, lon);
            struct vec3 a = globe_point(R, -lat * D2R, (lon + 180) * D2R);
            CHECK(!globe_visible(&v, a), "(%d, %d): its antipode is hidden", lat, lon);
            if (abs(lat) < 80) {
                globe_project(&v, globe_point(R, lat * D2R, (lon + 1) * D2R), &u, &w, &d);
                CHECK(u > 0, "(%d, %d): east is right", lat, lon);
                globe_project(&v, globe_point(R, (lat + 1) * D2R, lon * D2R), &u, &w, &d);
                CHECK(w > 0, "(%d, %d): north is up", lat, lon);
            }
            /* The limb: points 90 degrees away project onto the circle of
             * radius R / half, and a satellite above the far side beyond
             * the limb is seen, one just behind the planet is not. */
            struct vec3 side = {v.right.x * R, v.right.y * R, v.right.z * R};
            globe_project(&v, side, &u, &w, &d);
            CHECK(check_close(hypot(u, w), R / v.half, 1e-12, 0), "limb radius");
            struct vec3 beyond = {v.right.x * 1.01 * R - v.toward.x * R,
                                  v.right.y * 1.01 * R - v.toward.y * R,
                                  v.right.z * 1.01 * R - v.toward.z * R};
            CHECK(globe_visible(&v, beyond), "a point past the limb is seen");
            struct vec3 behind = {v.right.x * 0.5 * R - v.toward.x * 1.1 * R,
                                  v.right.y * 0.5 * R - v.toward.y * 1.1 * R,
                                  v.right.z * 0.5 * R - v.toward.z * 1.1 * R};
            CHECK(!globe_visible(&v, behind), "a point behind the planet is hidden");
        }

    /* The equator seen from above (0, 0): the half facing the camera is one
     * run (longitudes -90..90), split nowhere else. */
    struct globe_view v;
    globe_view_at(&v, R, 0, 0, R);
    struct vec3 eq[361];
    for (int i = 0; i <= 360; i++)
        eq[i] = globe_point(R, 0, (i - 180) * D2R);
    runs = points = 0;
    globe_runs(&v, eq, 361, count, NULL);
    CHECK(runs == 1 && points == 181, "the equator: %d runs, %d points (1, 181)", runs, points);
    /* Gibraltar (36 N, 5.6 W) from above (36, -5.6) sits at the centre;
     * from above (0, 0) it is up and a little left, at (R cos 36 sin -5.6,
     * R sin 36) / half. */
    double u, w, d;
    globe_project(&v, globe_point(R, 36 * D2R, -5.6 * D2R), &u, &w, &d);
    CHECK(check_close(u, cos(36 * D2R) * sin(-5.6 * D2R), 1e-12, 1e-15) &&
          check_close(w, sin(36 * D2R), 1e-12, 0), "Gibraltar at (%g, %g)", u, w);
    return check_report("globe");
}
