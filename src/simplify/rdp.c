/* Iterative Ramer-Douglas-Peucker.
 *
 * A range [first, last] whose farthest interior point lies within the
 * tolerance of the chord first-last is replaced by that chord; otherwise it
 * is split at the farthest point and both halves are pushed. Distances are
 * to the chord as a segment, not as an infinite line, so a curve that
 * doubles back is not flattened through its turn.
 */
#include "simplify/rdp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

double rdp_segment_distance(struct dlist_point p, struct dlist_point a, struct dlist_point b)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
    return sqrt(ex * ex + ey * ey);
}

struct range {
    size_t first, last;
};

/* RDP of pts[0..n) in place, one piece (rdp_simplify's). */
static size_t rdp_piece(struct dlist_point *pts, size_t n, double tolerance, double *max_dev)
{
    double dev = 0;
    if (n < 3) {
        if (max_dev)
            *max_dev = 0;
        return n;
    }
    unsigned char *keep = mem_calloc(n, 1);
    keep[0] = keep[n - 1] = 1;
    /* Each push splits a range into two disjoint ones, so the stack never
     * holds more ranges than there are points. */
    struct range *stack = mem_malloc(n * sizeof *stack);
    size_t top = 0;
    stack[top++] = (struct range){0, n - 1};
    while (top) {
        struct range r = stack[--top];
        if (r.last <= r.first + 1)
            continue;
        double dmax = -1;
        size_t imax = r.first;
        for (size_t i = r.first + 1; i < r.last; i++) {
            double d = rdp_segment_distance(pts[i], pts[r.first], pts[r.last]);
            if (d > dmax) {
                dmax = d;
                imax = i;
            }
        }
        if (dmax > tolerance) {
            keep[imax] = 1;
            stack[top++] = (struct range){r.first, imax};
            stack[top++] = (struct range){imax, r.last};
        } else if (dmax > dev) {
            dev = dmax;
        }
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (keep[i])
            pts[m++] = pts[i];
    free(stack);
    free(keep);
    if (max_dev)
        *max_dev = dev;
    return m;
}

/* RDP's split is quadratic when the farthest point keeps falling next to
 * an end (a path that spirals round a globe a thousand times: 860 000
 * points took 30 s). A longer curve is simplified in pieces of this many
 * points, each keeping its ends: linear in the curve's length, each piece
 * within the tolerance, a few more points kept where pieces meet. */
#define RDP_PIECE 4096

size_t rdp_simplify(struct dlist_point *pts, size_t n, double tolerance, double *max_dev)
{
    if (n <= RDP_PIECE)
        return rdp_piece(pts, n, tolerance, max_dev);
    size_t m = 0;
    double dev = 0;
    for (size_t start = 0; start + 1 < n; start += RDP_PIECE - 1) {
        size_t len = n - start < RDP_PIECE ? n - start : RDP_PIECE;
        double d;
        /* Pieces share their end points; the compaction below never
         * reaches the next piece's first point (pts[start + len - 1])
         * before it is read, but where every point is kept, and then it
         * writes the same point. */
        size_t kept = rdp_piece(pts + start, len, tolerance, &d);
        dev = d > dev ? d : dev;
        size_t from = start == 0 ? 0 : 1; /* the shared point, once */
        memmove(pts + m, pts + start + from, (kept - from) * sizeof *pts);
        m += kept - from;
    }
    if (max_dev)
        *max_dev = dev;
    return m;
}

void rdp_dlist(struct dlist *dl, double tolerance, struct layout_report *rep)
{
    for (size_t i = 0; i < dl->items.n; i++) {
        struct dlist_item *it = &dl->items.v[i];
        if (it->kind != DLIST_POLYLINE || it->series < 0)
            continue;
        if (!rep) {
            it->n = rdp_simplify(it->pts, it->n, tolerance, NULL);
            continue;
        }
        if ((size_t)it->series >= rep->series.n)
            continue;
        struct layout_series *s = &rep->series.v[it->series];
        s->points = it->n;
        it->n = rdp_simplify(it->pts, it->n, tolerance, &s->max_dev_px);
        s->kept = it->n;
    }
}

void rdp_trails(struct layout_trails *tr, double tolerance)
{
    for (size_t i = 0; i < tr->n; i++) {
        struct layout_trail *t = &tr->v[i];
        if (!t->q || !t->n)
            continue;
        struct dlist_point *pts = mem_malloc(t->n * sizeof *pts);
        memcpy(pts, t->q, t->n * sizeof *pts);
        size_t m = rdp_simplify(pts, t->n, tolerance, NULL);
        /* The kept points are a subsequence of the path, bit for bit: walk
         * the two together for their indices. */
        t->kept = mem_malloc(m * sizeof *t->kept);
        size_t j = 0;
        for (size_t k = 0; k < t->n && j < m; k++)
            if (memcmp(&t->q[k], &pts[j], sizeof *pts) == 0)
                t->kept[j++] = k;
        t->nkept = j;
        free(pts);
    }
}
