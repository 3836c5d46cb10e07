/* The vector backends' geometry (src/vector/vector.c), without files:
 *
 * - vector_guarded_polygon on random polygons, convex and self-crossing,
 *   with vertices up to 40 image sizes away (and the pattern a review
 *   found that grows at every clipping pass: under the sanitizer build a
 *   buffer too small is a crash): every vertex it returns lies in the
 *   guard box, and every sample point inside the box is inside the result
 *   (even-odd) exactly when it is inside the original;
 * - vector_guarded_path: every piece inside the box, every point of the
 *   input inside the image on one of the pieces, NaN breaks the path;
 * - vector_marker_shape: the star and triangle polygons circumscribe the
 *   radii of shaders/marker.frag, first vertex straight up;
 * - vector_marker_points: culled far away, near duplicates of opaque
 *   markers dropped, translucent ones kept.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "vector/backend.h"

static uint64_t rng = 88172645463325252ull;

static double uniform(double lo, double hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return lo + (hi - lo) * (double)(rng >> 11) / 9007199254740992.0;
}

static int inside(const struct dlist_point *p, size_t n, double x, double y)
{
    int in = 0;
    for (size_t i = 0, j = n - 1; i < n; j = i++)
        if ((p[i].y > y) != (p[j].y > y) &&
            x < p[j].x + (y - p[j].y) * (p[i].x - p[j].x) / (p[i].y - p[j].y))
            in = !in;
    return in;
}

/* The guard box of a w x h image, as vector.c makes it. */
static void box(int w, int h, double b[4])
{
    double g = (w > h ? w : h) + 64.0;
    b[0] = -g, b[1] = -g, b[2] = w + g, b[3] = h + g;
}

static void check_polygon(const struct dlist_point *p, size_t n, int w, int h, const char *what)
{
    double b[4];
    box(w, h, b);
    size_t m;
    struct dlist_point *q = vector_guarded_polygon(p, n, w, h, &m);
    int outside = 0, differ = 0;
    for (size_t i = 0; q && i < m; i++)
        outside += q[i].x < b[0] - 1e-6 || q[i].x > b[2] + 1e-6 || q[i].y < b[1] - 1e-6 ||
                   q[i].y > b[3] + 1e-6;
    for (int k = 0; k < 400; k++) {
        double x = uniform(b[0] + 1, b[2] - 1), y = uniform(b[1] + 1, b[3] - 1);
        differ += inside(p, n, x, y) != (q ? inside(q, m, x, y) : 0);
    }
    CHECK(!outside, "%s: %d of %zu vertices outside the guard box", what, outside, m);
    CHECK(differ <= 1, "%s: %d of 400 points change sides", what, differ);
    free(q);
}

static void polygons(void)
{
    /* The review's pattern: four far vertices whose edges cross the image,
     * repeated with a little jitter. */
    static const double pat[4][2] = {{-13671, -15450}, {9672, 10014}, {-17557, -11502},
                                     {20011, 16106}};
    for (size_t reps = 10; reps <= 50; reps += 40) {
        size_t n = 4 * reps;
        struct dlist_point *p = malloc(n * sizeof *p);
        for (size_t i = 0; i < n; i++)
            p[i] = (struct dlist_point){pat[i % 4][0] + uniform(-1, 1), pat[i % 4][1] + uniform(-1, 1)};
        check_polygon(p, n, 1000, 1000, "the growing pattern");
        free(p);
    }
    for (int t = 0; t < 300; t++) {
        size_t n = 3 + (size_t)uniform(0, 60);
        double spread = t % 3 == 0 ? 2 : t % 3 == 1 ? 10 : 40;
        int w = 64 + (int)uniform(0, 2000), h = 64 + (int)uniform(0, 2000);
        struct dlist_point *p = malloc(n * sizeof *p);
        if (t % 2) { /* convex: a star-shaped regular-ish polygon */
            double cx = uniform(-spread, spread) * w, cy = uniform(-spread, spread) * h;
            double r = uniform(0.1, spread) * w;
            for (size_t i = 0; i < n; i++)
                p[i] = (struct dlist_point){cx + r * cos(2 * M_PI * i / n), cy + r * sin(2 * M_PI * i / n)};
        } else { /* anything, crossing itself */
            for (size_t i = 0; i < n; i++)
                p[i] = (struct dlist_point){uniform(-spread, spread) * w, uniform(-spread, spread) * h};
        }
        check_polygon(p, n, w, h, t % 2 ? "a convex polygon" : "a random polygon");
        free(p);
    }
    size_t m = 7;
    struct dlist_point tiny[2] = {{0, 0}, {1, 1}};
    CHECK(vector_guarded_polygon(tiny, 2, 100, 100, &m) == NULL && m == 0,
          "two points are no polygon");
}

struct pieces {
    struct dlist_point p[4096];
    int start[4096];
    size_t n;
};

static void sink_move(void *ctx, double x, double y)
{
    struct pieces *s = ctx;
    if (s->n < 4096)
        s->start[s->n] = 1, s->p[s->n++] = (struct dlist_point){x, y};
}

static void sink_line(void *ctx, double x, double y)
{
    struct pieces *s = ctx;
    if (s->n < 4096)
        s->start[s->n] = 0, s->p[s->n++] = (struct dlist_point){x, y};
}

static void paths(void)
{
    static struct pieces s;
    struct vector_path_sink sink = {sink_move, sink_line, &s};
    double b[4];
    box(800, 600, b);
    for (int t = 0; t < 200; t++) {
        struct dlist_point p[40];
        for (int i = 0; i < 40; i++)
            p[i] = (struct dlist_point){uniform(-30, 30) * 800, uniform(-30, 30) * 600};
        if (t % 4 == 0)
            p[20].x = NAN;
        s.n = 0;
        vector_guarded_path(p, 40, 800, 600, &sink);
        int outside = 0, lone = 0;
        for (size_t i = 0; i < s.n; i++) {
            outside += s.p[i].x < b[0] - 1e-6 || s.p[i].x > b[2] + 1e-6 ||
                       s.p[i].y < b[1] - 1e-6 || s.p[i].y > b[3] + 1e-6;
            lone += s.start[i] && (i + 1 == s.n || s.start[i + 1]);
        }
        CHECK(!outside && !lone, "path %d: %d points outside the box, %d pieces of one point", t,
              outside, lone);
        /* Each segment's midpoint, when inside the image, is on a piece. */
        for (int i = 0; i + 1 < 40; i++) {
            double mx = (p[i].x + p[i + 1].x) / 2, my = (p[i].y + p[i + 1].y) / 2;
            if (!(mx >= 0 && mx <= 800 && my >= 0 && my <= 600))
                continue;
            double best = 1e300;
            for (size_t k = 1; k < s.n; k++) {
                if (s.start[k])
                    continue;
                struct dlist_point a = s.p[k - 1], c = s.p[k];
                double dx = c.x - a.x, dy = c.y - a.y, l2 = dx * dx + dy * dy;
                double u = l2 > 0 ? fmax(0, fmin(1, ((mx - a.x) * dx + (my - a.y) * dy) / l2)) : 0;
                best = fmin(best, hypot(a.x + u * dx - mx, a.y + u * dy - my));
            }
            CHECK(best < 1e-6, "path %d: segment %d's midpoint is %g px from every piece", t, i,
                  best);
        }
    }
}

static void markers(void)
{
    struct dlist_point v[VECTOR_MARKER_MAX];
    int n = vector_marker_shape(DLIST_MARKER_STAR, 10, v);
    CHECK(n == 10 && fabs(v[n - 1].x) < 1e-9 && fabs(v[n - 1].y + 12.5) < 1e-9,
          "the star's outer point straight up at 1.25 r (%d vertices)", n);
    n = vector_marker_shape(DLIST_MARKER_TRIANGLE, 10, v);
    CHECK(n == 6 && fabs(hypot(v[1].x, v[1].y) - 12) < 1e-9,
          "the triangle's corners at 1.2 r (%d vertices)", n);
    CHECK(vector_marker_shape(DLIST_MARKER_CIRCLE, 10, v) == 0, "a circle is no polygon");

    struct dlist_point pts[6] = {{10, 10}, {10.05, 10.02}, {30, 10}, {1e9, 5}, {NAN, 1}, {30.2, 10}};
    struct dlist_item it = {.kind = DLIST_MARKERS, .color = {1, 0, 0, 1}, .pts = pts, .n = 6};
    size_t m;
    struct dlist_point *c = vector_marker_points(&it, 100, 100, &m);
    CHECK(m == 3, "opaque: the near duplicate, the far and the NaN one dropped (%zu kept)", m);
    free(c);
    it.color.a = 0.5;
    c = vector_marker_points(&it, 100, 100, &m);
    CHECK(m == 4, "translucent: every marker in view kept, duplicates darken (%zu kept)", m);
    free(c);
}

int main(void)
{
    polygons();
    paths();
    markers();
    return check_report("test_vector_geom");
}
