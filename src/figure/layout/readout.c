/* An animation's readout (`readout = on`): t, x, y, v_x, v_y and |v| of the
 * main path at the frame's time, in the clock's box, each number with the
 * decimals its largest size over the flight needs, so the box keeps its
 * width from frame to frame. Also where a path is between its samples,
 * for time marks.
 */
#include "figure/layout/internal.h"

#include <stdio.h>
#include <string.h>

size_t layout_path_index(const struct plot_series *s, double tau)
{
    size_t lo = 0, hi = s->n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->t[mid] <= tau)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void layout_path_state(const struct plot_series *s, double tau, double st[4])
{
    size_t lo = layout_path_index(s, tau), hi = s->n > 1 ? lo + 1 : lo;
    double h = s->t[hi] - s->t[lo], u = h > 0 ? (tau - s->t[lo]) / h : 0;
    if (u < 0)
        u = 0;
    if (u > 1)
        u = 1;
    if (!s->vx) {
        st[0] = s->x[lo] + (s->x[hi] - s->x[lo]) * u;
        st[1] = s->y[lo] + (s->y[hi] - s->y[lo]) * u;
        st[2] = h > 0 ? (s->x[hi] - s->x[lo]) / h : 0;
        st[3] = h > 0 ? (s->y[hi] - s->y[lo]) / h : 0;
        return;
    }
    /* The cubic Hermite through both ends' positions and velocities. */
    double u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
           h11 = u3 - u2;
    st[0] = h00 * s->x[lo] + h10 * h * s->vx[lo] + h01 * s->x[hi] + h11 * h * s->vx[hi];
    st[1] = h00 * s->y[lo] + h10 * h * s->vy[lo] + h01 * s->y[hi] + h11 * h * s->vy[hi];
    st[2] = s->vx[lo] + (s->vx[hi] - s->vx[lo]) * u;
    st[3] = s->vy[lo] + (s->vy[hi] - s->vy[lo]) * u;
}

/* The path the readout reads: the main panel's first solid path with
 * velocities (a dashed one is a comparison: the drag-free flight), else
 * the best of the others by those three; -1 for none. */
static int readout_path(const struct plot *p)
{
    int best = -1, rank = 0;
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *s = &p->series.v[i];
        if (!s->path || !s->t || s->n < 2)
            continue;
        int r = 1 + (s->panel == p->main_panel) * 4 + (s->style.dash_on_pt == 0) * 2 +
                (s->vx != NULL);
        if (r > rank) {
            rank = r;
            best = (int)i;
        }
    }
    return best;
}

/* Decimals for three significant figures of the largest |v| can be. */
static int decimals_for(double largest)
{
    if (!(largest > 0) || !isfinite(largest))
        return 1;
    int d = 2 - (int)floor(log10(largest));
    return d < 0 ? 0 : d > 6 ? 6 : d;
}

/* "-1.25" with the true minus sign, into buf. */
static void number(char *buf, size_t n, double v, int decimals)
{
    char num[48];
    snprintf(num, sizeof num, "%.*f", decimals, fabs(v));
    int zero = strspn(num, "0.") == strlen(num);
    snprintf(buf, n, "%s%s", v < 0 && !zero ? "\xE2\x88\x92" : "", num);
}

void layout_readout_text(const struct plot *p, double tau, int widest, char *buf, size_t n)
{
    int k = readout_path(p);
    if (k < 0)
        return;
    const struct plot_series *s = &p->series.v[k];
    /* The largest size (and whether negative) of each, over the flight:
     * at the samples themselves (a chord's velocity without velocities),
     * one pass, no search (this runs for every frame). */
    double big[5] = {0}, st[4];
    int neg[5] = {0};
    for (size_t i = 0; i < s->n; i++) {
        size_t hi = i + 1 < s->n ? i + 1 : i, lo = i + 1 < s->n ? i : i - 1;
        double h = s->t[hi] - s->t[lo];
        double vx = s->vx ? s->vx[i] : h > 0 ? (s->x[hi] - s->x[lo]) / h : 0;
        double vy = s->vy ? s->vy[i] : h > 0 ? (s->y[hi] - s->y[lo]) / h : 0;
        double q[5] = {s->x[i], s->y[i], vx, vy, hypot(vx, vy)};
        for (int j = 0; j < 5; j++) {
            big[j] = fmax(big[j], fabs(q[j]));
            neg[j] |= q[j] < 0;
        }
    }
    layout_path_state(s, fmin(fmax(tau, s->t[0]), s->t[s->n - 1]), st);
    double q[5] = {st[0], st[1], st[2], st[3], hypot(st[2], st[3])};
    static const char *const name[5] = {"x", "y", "vx", "vy", "|v|"};
    static const char *const unit[5] = {"m", "m", "m/s", "m/s", "m/s"};
    size_t len = strlen(buf);
    for (int j = 0; j < 5 && len < n; j++) {
        char v[64];
        /* The widest: the largest size, with a sign where one is needed. */
        number(v, sizeof v, widest ? (neg[j] ? -big[j] : big[j]) : q[j], decimals_for(big[j]));
        if (widest && neg[j] && !(big[j] > 0))
            snprintf(v, sizeof v, "%s", "0");
        len += (size_t)snprintf(buf + len, n - len, "\n%s = %s %s", name[j], v, unit[j]);
    }
}
