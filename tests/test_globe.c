/* The globe's pinhole view: projection, the hidden far side, the limb as
 * a circle, the view-projection matrix, and the runs of a polyline that
 * the sphere cuts. */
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

static struct vec3 mix(struct vec3 a, double ka, struct vec3 b, double kb)
{
    return (struct vec3){a.x * ka + b.x * kb, a.y * ka + b.y * kb, a.z * ka + b.z * kb};
}

static void check_view(int lat, int lon, double D)
{
    struct globe_view v;
    globe_view_at(&v, R, lat * D2R, lon * D2R, D);
    double u, w;
    struct vec3 c = globe_point(R, lat * D2R, lon * D2R);
    double z = globe_project(&v, c, &u, &w);
    CHECK(fabs(u) < 1e-12 && fabs(w) < 1e-12 && check_close(z, D - R, 1e-12, 0),
          "(%d, %d): the point below projects to the centre", lat, lon);
    CHECK(globe_visible(&v, c), "(%d, %d): the point below is seen", lat, lon);
    CHECK(!globe_visible(&v, globe_point(R, -lat * D2R, (lon + 180) * D2R)),
          "(%d, %d): its antipode is hidden", lat, lon);
    if (abs(lat) < 80) {
        globe_project(&v, globe_point(R, lat * D2R, (lon + 1) * D2R), &u, &w);
        CHECK(u > 0, "(%d, %d): east is right", lat, lon);
        globe_project(&v, globe_point(R, (lat + 1) * D2R, lon * D2R), &u, &w);
        CHECK(w > 0, "(%d, %d): north is up", lat, lon);
    }
    /* The limb: tangent points, acos(R/D) off the axis, in every direction
     * round it, project onto one circle of radius globe_limb; a little
     * nearer the axis they are seen, a little beyond hidden. */
    double a = acos(R / D);
    for (int k = 0; k < 12; k++) {
        double phi = 2 * M_PI * k / 12;
        struct vec3 side = mix(v.right, cos(phi), v.up, sin(phi));
        struct vec3 t = mix(v.toward, R * cos(a), side, R * sin(a));
        globe_project(&v, t, &u, &w);
        CHECK(check_close(hypot(u, w), globe_limb(&v), 1e-9, 0), "(%d, %d): limb radius %g, "
              "not %g", lat, lon, hypot(u, w), globe_limb(&v));
        CHECK(globe_visible(&v, mix(v.toward, R * cos(a - 0.01), side, R * sin(a - 0.01))),
              "(%d, %d): just inside the limb is seen", lat, lon);
        CHECK(!globe_visible(&v, mix(v.toward, R * cos(a + 0.01), side, R * sin(a + 0.01))),
              "(%d, %d): just past the limb is hidden", lat, lon);
        /* Above the far side: seen past the limb (twice as far as a point
         * just off the tangent, along the same ray), hidden behind it. */
        struct vec3 cam = mix(v.toward, D, side, 0);
        struct vec3 off = mix(t, 1.02, cam, 0);
        CHECK(globe_visible(&v, mix(cam, -1, off, 2)),
              "(%d, %d): a point past the limb is seen", lat, lon);
        CHECK(!globe_visible(&v, mix(v.toward, -1.2 * R, side, 0.3 * R)),
              "(%d, %d): a point behind the planet is hidden", lat, lon);
    }
    /* The matrix does what the projection does. */
    double m[16];
    globe_matrix(&v, m);
    for (int k = 0; k < 20; k++) {
        struct vec3 p = globe_point(R * (1 + 0.05 * k), (lat + 3 * k - 30) * D2R,
                                    (lon + 5 * k - 50) * D2R);
        if (!(globe_project(&v, p, &u, &w) > 0))
            continue;
        double x = m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3];
        double y = m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7];
        double ww = m[12] * p.x + m[13] * p.y + m[14] * p.z + m[15];
        CHECK(check_close(x / ww, u, 1e-10, 1e-12) && check_close(y / ww, w, 1e-10, 1e-12),
              "(%d, %d): the matrix maps to (%g, %g), the view to (%g, %g)", lat, lon, x / ww,
              y / ww, u, w);
    }
}

int main(void)
{
    for (int lat = -90; lat <= 90; lat += 15)
        for (int lon = -180; lon < 180; lon += 30)
            for (double D = 1.1 * R; D < 30 * R; D *= 2.5)
                check_view(lat, lon, D);

    /* The equator seen from above (0, 0) at 3 R: the facing part, within
     * acos(1/3) = 70.5 degrees of the view's centre, is one run. */
    struct globe_view v;
    globe_view_at(&v, R, 0, 0, 3 * R);
    struct vec3 eq[361];
    for (int i = 0; i <= 360; i++)
        eq[i] = globe_point(R, 0, (i - 180) * D2R);
    runs = points = 0;
    globe_runs(&v, eq, 361, count, NULL);
    CHECK(runs == 1 && points == 141, "the equator: %d runs, %d points (1, 141)", runs, points);
    /* Gibraltar (36 N, 5.6 W) from above (0, 0) at 3 R: up and a little
     * left, at right . p / (z s) and up . p / (z s), z = 3 R - toward . p. */
    double u, w;
    struct vec3 g = globe_point(R, 36 * D2R, -5.6 * D2R);
    double z = globe_project(&v, g, &u, &w);
    double z_want = 3 * R - R * cos(36 * D2R) * cos(-5.6 * D2R);
    CHECK(check_close(z, z_want, 1e-12, 0) &&
          check_close(u, R * cos(36 * D2R) * sin(-5.6 * D2R) / (z_want * GLOBE_SCALE), 1e-12, 0) &&
          check_close(w, R * sin(36 * D2R) / (z_want * GLOBE_SCALE), 1e-12, 0),
          "Gibraltar at (%g, %g)", u, w);
    return check_report("globe");
}
