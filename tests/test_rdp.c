/* RDP: endpoints kept, every dropped point within the tolerance of the kept
 * polyline (by brute force), order kept, strong reduction on smooth
 * curves, and no stack overflow on a million points. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "simplify/rdp.h"

static unsigned long rng = 12345;
static double uniform(void)
{
    rng = rng * 6364136223846793005ul + 1442695040888963407ul;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* Brute force: distance from every original point to the kept polyline. */
static double max_distance(const struct dlist_point *orig, size_t n, const struct dlist_point *kept,
                           size_t m)
{
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double best = INFINITY;
        for (size_t k = 0; k + 1 < m; k++) {
            double d = rdp_segment_distance(orig[i], kept[k], kept[k + 1]);
            if (d < best)
                best = d;
        }
        if (m == 1)
            best = hypot(orig[i].x - kept[0].x, orig[i].y - kept[0].y);
        if (best > worst)
            worst = best;
    }
    return worst;
}

/* kept must be a subsequence of orig, in order. */
static int is_subsequence(const struct dlist_point *orig, size_t n, const struct dlist_point *kept,
                          size_t m)
{
    size_t j = 0;
    for (size_t i = 0; i < n && j < m; i++)
        if (orig[i].x == kept[j].x && orig[i].y == kept[j].y)
            j++;
    return j == m;
}

static void check_curve(const char *what, struct dlist_point *pts, size_t n, double tol)
{
    struct dlist_point *orig = malloc(n * sizeof *orig);
    memcpy(orig, pts, n * sizeof *orig);
    double dev;
    size_t m = rdp_simplify(pts, n, tol, &dev);
    CHECK(m >= 2 && m <= n, "%s: kept %zu of %zu", what, m, n);
    CHECK(pts[0].x == orig[0].x && pts[0].y == orig[0].y, "%s: first point kept", what);
    CHECK(pts[m - 1].x == orig[n - 1].x && pts[m - 1].y == orig[n - 1].y,
          "%s: last point kept", what);
    CHECK(is_subsequence(orig, n, pts, m), "%s: kept points are a subsequence", what);
    double worst = max_distance(orig, n, pts, m);
    CHECK(worst <= tol + 1e-9, "%s: a dropped point is %.4f px from the curve (tol %.3f)", what,
          worst, tol);
    /* The reported deviation is to the chord that replaced each point: an
     * upper bound of the distance to the whole kept polyline. */
    CHECK(dev <= tol + 1e-12 && worst <= dev + 1e-9 && dev >= 0,
          "%s: reported max deviation %.4f (brute force %.4f)", what, dev, worst);
    free(orig);
}

int main(void)
{
    /* Random walks and random clouds at several tolerances. */
    for (int trial = 0; trial < 40; trial++) {
        size_t n = 2 + (size_t)(uniform() * 600);
        struct dlist_point *p = malloc(n * sizeof *p);
        double x = 0, y = 0;
        for (size_t i = 0; i < n; i++) {
            if (trial % 2) {
                x += uniform() * 3 - 1;
                y += uniform() * 3 - 1.5;
            } else {
                x = uniform() * 100;
                y = uniform() * 100;
            }
            p[i] = (struct dlist_point){x, y};
        }
        double tol = trial % 4 == 0 ? 0.0 : 0.05 + uniform() * 3;
        check_curve(trial % 2 ? "random walk" : "random cloud", p, n, tol);
        free(p);
    }
    /* Smooth curves: a parabola, a spiral, a curve that doubles back. */
    size_t n = 5000, m;
    struct dlist_point *p = malloc(n * sizeof *p);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (n - 1);
        p[i] = (struct dlist_point){100 + 1400 * t, 900 - 3200 * t * (1 - t)};
    }
    check_curve("parabola", p, n, 0.25);
    for (size_t i = 0; i < n; i++) {
        double t = 20.0 * i / (n - 1);
        p[i] = (struct dlist_point){800 + 30 * t * cos(t), 500 + 30 * t * sin(t)};
    }
    check_curve("spiral", p, n, 0.25);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (n - 1);
        p[i] = (struct dlist_point){500 + 400 * sin(6.283 * t), 500 + 300 * t};
    }
    check_curve("doubling back", p, n, 0.5);
    /* Degenerate input: repeated points and 2-point lines. */
    for (size_t i = 0; i < 100; i++)
        p[i] = (struct dlist_point){7, 7};
    check_curve("repeated point", p, 100, 0.25);
    p[0] = (struct dlist_point){0, 0};
    p[1] = (struct dlist_point){1, 1};
    CHECK(rdp_simplify(p, 2, 0.25, NULL) == 2, "two points stay two");
    free(p);

    /* Longer than a piece (4096 points): pieces share their ends, every
     * dropped point still within the tolerance, the kept points in order,
     * nothing kept twice (the brute force of check_curve), for lengths
     * round the pieces' seams. */
    size_t lens[] = {4096, 4097, 8191, 8192, 12289};
    for (size_t L = 0; L < sizeof lens / sizeof *lens; L++) {
        n = lens[L];
        p = malloc(n * sizeof *p);
        double wx = 0, wy = 0;
        for (size_t i = 0; i < n; i++) {
            wx += uniform() * 2;
            wy += uniform() * 4 - 2;
            p[i] = (struct dlist_point){wx, wy};
        }
        check_curve("random walk across pieces", p, n, 1.0);
        for (size_t i = 0; i < n; i++) {
            double t = 400.0 * i / (n - 1); /* 64 turns */
            p[i] = (struct dlist_point){800 + 300 * cos(t), 500 + 300 * sin(t) + 0.01 * t};
        }
        check_curve("wound spiral across pieces", p, n, 0.25);
        free(p);
    }
    /* A path wound a thousand times round one circle (task 11's ground
     * track on a globe that turns fast), 860 001 points: every turn keeps
     * its own points; in pieces this takes linear time. */
    n = 860001;
    p = malloc(n * sizeof *p);
    for (size_t i = 0; i < n; i++) {
        double t = 6283.0 * i / (n - 1);
        p[i] = (struct dlist_point){800 + 300 * cos(t), 500 + 300 * sin(t) + 1e-4 * t};
    }
    m = rdp_simplify(p, n, 0.25, NULL);
    CHECK(m > 1000 && m <= n, "a thousand turns kept %zu of %zu", m, n);
    free(p);

    /* A smooth 2000-point trajectory at 0.25 px keeps at most 20%. */
    n = 2000;
    p = malloc(n * sizeof *p);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (n - 1);
        p[i] = (struct dlist_point){82 + 1400 * t, 930 - 790 * 4 * t * (1 - t)};
    }
    m = rdp_simplify(p, n, 0.25, NULL);
    CHECK(m * 5 <= n, "trajectory: kept %zu of %zu", m, n);
    free(p);

    /* One million points: a random walk keeps most of them, so the split
     * tree is as large as it gets in practice; then a smooth sine. */
    n = 1000000;
    p = malloc(n * sizeof *p);
    double wx = 0, wy = 0;
    for (size_t i = 0; i < n; i++) {
        wx += uniform() * 2;
        wy += uniform() * 4 - 2;
        p[i] = (struct dlist_point){wx, wy};
    }
    m = rdp_simplify(p, n, 0.25, NULL);
    CHECK(m > n / 4 && m <= n, "1M-point random walk kept %zu", m);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (n - 1);
        p[i] = (struct dlist_point){1600 * t, 500 + 400 * sin(12 * t)};
    }
    m = rdp_simplify(p, n, 0.25, NULL);
    CHECK(m > 10 && m < 2000, "1M-point sine kept %zu", m);
    free(p);
    return check_report("test_rdp");
}
