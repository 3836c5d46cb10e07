/* Extended Wilkinson tick selection (Talbot, Lin, Hanrahan 2010).
 *
 * The search loops are the paper's: outer loops over skip j, nice number q,
 * tick count k and power of ten z, each pruned once an upper bound on the
 * score it could reach falls below the best found so far.
 */
#include "figure/ticks.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "figure/plot.h"

static void ticks_format(struct ticks *t);

/* The nice numbers, simplest first: the steps people write (matplotlib's
 * MaxNLocator takes the same); the paper's 4 and 3 give 0, 3, 6, 9 m. */
static const double Q[] = {1, 5, 2, 2.5};
#define NQ ((int)(sizeof Q / sizeof *Q))
static const double W[4] = {0.25, 0.2, 0.5, 0.05}; /* simplicity, coverage, density, legibility */

static double fmod_pos(double a, double b)
{
    return a - b * floor(a / b);
}

static double simplicity(int qi, int j, double lmin, double lmax, double step)
{
    double eps = 1e-10;
    double r = fmod_pos(lmin, step);
    int v = (r < eps || step - r < eps) && lmin <= 0 && lmax >= 0;
    return 1.0 - qi / (NQ - 1.0) - j + v;
}

static double simplicity_max(int qi, int j)
{
    return 1.0 - qi / (NQ - 1.0) - j + 1.0;
}

static double coverage(double dmin, double dmax, double lmin, double lmax)
{
    double range = dmax - dmin;
    return 1.0 - 0.5 * (pow(dmax - lmax, 2) + pow(dmin - lmin, 2)) / pow(0.1 * range, 2);
}

static double coverage_max(double dmin, double dmax, double span)
{
    double range = dmax - dmin;
    if (span > range) {
        double half = (span - range) / 2;
        return 1.0 - 0.5 * (2 * half * half) / pow(0.1 * range, 2);
    }
    return 1.0;
}

static double density(int k, int m, double dmin, double dmax, double lmin, double lmax)
{
    double r = (k - 1.0) / (lmax - lmin);
    double rt = (m - 1.0) / (fmax(lmax, dmax) - fmin(dmin, lmin));
    return 2.0 - fmax(r / rt, rt / r);
}

static double density_max(int k, int m)
{
    return k >= m ? 2.0 - (k - 1.0) / (m - 1.0) : 1.0;
}

static int decimals_for(double v)
{
    for (int d = 0; d < 12; d++) {
        double s = v * pow(10, d);
        if (fabs(s - round(s)) < 1e-6 * fmax(1.0, fabs(s)))
            return d;
    }
    return 12;
}

void ticks_extended(double dmin, double dmax, int m, struct ticks *t)
{
    if (m < 2)
        m = 2;
    double mag = fmax(fabs(dmin), fabs(dmax));
    if (!(dmax - dmin > 1e-12 * mag) || !(dmax - dmin > 1e-290)) {
        /* A degenerate range (one value, or a span of a few ulps or
         * denormals): open it around the value. */
        double c = (dmin + dmax) / 2, w = fmax(fabs(c) * 0.1, 1e-290);
        if (!(fabs(c) > 1e-290))
            w = 1.0;
        dmin = c - w;
        dmax = c + w;
    }
    double best = -DBL_MAX;
    double blo = dmin, bhi = dmax, bstep = dmax - dmin;
    int found = 0;
    /* The paper lets a labelling skip j nice steps (steps like 4 x 4 =
     * 16); such steps read badly on a physics axis, so j stays 1. */
    for (int j = 1; j <= 1; j++) {
        int stop_j = 0;
        for (int qi = 0; qi < NQ; qi++) {
            double q = Q[qi];
            double sm = simplicity_max(qi, j);
            if (W[0] * sm + W[1] + W[2] + W[3] < best) {
                stop_j = 1;
                break;
            }
            for (int k = 2; k < 100; k++) {
                double dm = density_max(k, m);
                if (W[0] * sm + W[1] + W[2] * dm + W[3] < best)
                    break;
                double delta = (dmax - dmin) / (k + 1) / j / q;
                /* A span of a few ulps still has a power of ten: never take
                 * the log of 0 or of a denormal's quotient. */
                int z0 = delta > 1e-300 ? (int)ceil(log10(delta)) : -300;
                for (int z = z0; z < z0 + 40 && z < 308; z++) {
                    double step = j * q * pow(10, z);
                    double cm = coverage_max(dmin, dmax, step * (k - 1));
                    if (W[0] * sm + W[1] * cm + W[2] * dm + W[3] < best)
                        break;
                    double min_start = floor(dmax / step) * j - (k - 1.0) * j;
                    double max_start = ceil(dmin / step) * j;
                    if (min_start > max_start)
                        continue;
                    for (double start = min_start; start <= max_start; start++) {
                        double lmin = start * (step / j), lmax = lmin + step * (k - 1);
                        double s = simplicity(qi, j, lmin, lmax, step);
                        double c = coverage(dmin, dmax, lmin, lmax);
                        double g = density(k, m, dmin, dmax, lmin, lmax);
                        double score = W[0] * s + W[1] * c + W[2] * g + W[3];
                        double slack = 1e-9 * step;
                        if (score > best && lmin <= dmin + slack && lmax >= dmax - slack) {
                            best = score;
                            blo = lmin;
                            bhi = lmax;
                            bstep = step;
                            found = 1;
                        }
                    }
                }
            }
        }
        if (stop_j)
            break;
    }
    if (!found) {
        bstep = (dmax - dmin);
        blo = dmin;
        bhi = dmax;
    }
    t->lo = blo;
    t->hi = bhi;
    t->step = bstep;
    t->n = (int)lround((bhi - blo) / bstep) + 1;
    ticks_format(t);
}

/* The nice step nearest to span / (m - 1), from q x 10^z. */
static double nice_step(double span, int m, const double *q, int nq)
{
    double raw = span / (m > 2 ? m - 1 : 1);
    double z = floor(log10(raw));
    double best = 0, bestd = DBL_MAX;
    for (int dz = -1; dz <= 1; dz++)
        for (int i = 0; i < nq; i++) {
            double st = q[i] * pow(10, z + dz);
            double d = fabs(log(st / raw));
            if (d < bestd) {
                bestd = d;
                best = st;
            }
        }
    return best;
}

void ticks_step(double dmin, double dmax, double step, struct ticks *t)
{
    double a = floor(dmin / step + 1e-9) * step, b = ceil(dmax / step - 1e-9) * step;
    if (!(b > a))
        b = a + step;
    t->lo = a;
    t->hi = b;
    t->step = step;
    t->n = (int)lround((b - a) / step) + 1;
    ticks_format(t);
}

void ticks_within(double lo, double hi, int m, struct ticks *t)
{
    static const double q[] = {1, 2, 2.5, 5};
    if (m < 2)
        m = 2;
    double step = nice_step(hi - lo, m, q, 4);
    double first = ceil(lo / step - 1e-9) * step;
    int n = (int)floor((hi - first) / step + 1e-9) + 1;
    t->lo = first;
    t->step = step;
    t->n = n < 1 ? 1 : n > 200 ? 200 : n;
    t->hi = first + (t->n - 1) * step;
    ticks_format(t);
}

int ticks_exact(double lo, double hi, int m, int degrees, struct ticks *t)
{
    /* The usual steps times a power of ten; a degree axis also takes the
     * steps of a protractor, 15, 30, 45 and 90 degrees (a map's -180..180
     * with room for three labels: 90, labels thinned). */
    static const double q[] = {1, 2, 2.5, 5};
    static const double deg[] = {15, 30, 45, 90};
    enum { USUAL = 4 };
    double span = hi - lo;
    if (!(span > 0))
        return -1;
    double cand[3 * USUAL + 4];
    int nc = 0;
    double z0 = floor(log10(span));
    for (int dz = -2; dz <= 0; dz++)
        for (int i = 0; i < USUAL; i++)
            cand[nc++] = q[i] * pow(10, z0 + dz);
    for (int i = 0; degrees && i < 4; i++)
        cand[nc++] = deg[i];
    int best_n = 0;
    double best_step = 0, best_cost = 0;
    for (int i = 0; i < nc; i++) {
        double st = cand[i], k = span / st, s0 = lo / st;
        if (fabs(k - round(k)) > 1e-9 * k || fabs(s0 - round(s0)) > 1e-9 * fmax(1, fabs(s0)))
            continue;
        int n = (int)lround(k) + 1;
        if (n < 3 || n > 2 * m + 1)
            continue; /* three ticks at least: never an end alone */
        /* Nearest to m ticks, and not above it when there is a choice. */
        double cost = n > m ? 2.0 * (n - m) : m - n;
        if (!best_n || cost < best_cost) {
            best_n = n;
            best_step = st;
            best_cost = cost;
        }
    }
    if (!best_n)
        return -1;
    t->lo = lo;
    t->hi = hi;
    t->step = best_step;
    t->n = best_n;
    ticks_format(t);
    return 0;
}

double ticks_value(const struct ticks *t, int i)
{
    double v = t->lo + i * t->step;
    if (fabs(v) < 1e-9 * t->step)
        v = 0;
    return v;
}

/* The offset and power of ten the labels need, then their decimals. An
 * offset when labels would need five or more significant digits to differ
 * (10 000.5, 10 001.0 ...); a power of ten, a multiple of 3, when the
 * values reach 10^4 or stay under 10^-2. */
static void ticks_format(struct ticks *t)
{
    t->offset = 0;
    t->exp10 = 0;
    double vmax = fmax(fabs(t->lo), fabs(t->hi));
    if (t->n >= 2 && vmax > 0 && t->step > 0 &&
        floor(log10(vmax)) - floor(log10(t->step)) >= 4 && t->lo * t->hi > 0) {
        double k = pow(10, ceil(log10(t->hi - t->lo + t->step * 0.5)));
        t->offset = t->lo > 0 ? floor(t->lo / k) * k : ceil(t->hi / k) * k;
    }
    double rmax = fmax(fabs(t->lo - t->offset), fabs(t->hi - t->offset));
    if (rmax > 0) {
        int p = (int)floor(log10(rmax) + 1e-12);
        if (p >= 4 || p <= -3)
            t->exp10 = 3 * (int)floor(p / 3.0);
    }
    double scale = pow(10, -t->exp10);
    t->decimals = 0;
    for (int i = 0; i < t->n; i++) {
        int d = decimals_for((ticks_value(t, i) - t->offset) * scale);
        if (d > t->decimals)
            t->decimals = d;
    }
    if (t->decimals > 12)
        t->decimals = 12;
}

void ticks_label(const struct ticks *t, int i, char *buf, size_t n)
{
    double v = (ticks_value(t, i) - t->offset) * pow(10, -t->exp10);
    if (fabs(v) < 0.5 * pow(10, -t->decimals))
        v = 0;
    plot_format_fixed(buf, n, v, t->decimals);
}

void ticks_axis_label(const struct ticks *t, const char *label, char *buf, size_t n)
{
    if (!t->offset && !t->exp10) {
        snprintf(buf, n, "%s", label);
        return;
    }
    /* Split "Name symbol (unit)" at its unit. */
    size_t len = strlen(label), head = len;
    const char *unit = NULL;
    if (len >= 2 && label[len - 1] == ')') {
        const char *open = strrchr(label, '(');
        if (open) {
            unit = open + 1;
            head = (size_t)(open - label);
            while (head > 0 && label[head - 1] == ' ')
                head--;
        }
    }
    char off[64] = "", power[64] = "";
    if (t->offset) {
        char num[48];
        plot_format(num, sizeof num, fabs(t->offset));
        snprintf(off, sizeof off, " %s %s", t->offset > 0 ? "\xE2\x88\x92" : "+", num);
    }
    if (t->exp10) {
        char e[32];
        plot_superscript(e, sizeof e, t->exp10);
        snprintf(power, sizeof power, "\xC3\x97" "10%s", e); /* ×10ⁿ */
    }
    if (unit)
        snprintf(buf, n, "%.*s%s (%s%s%.*s)", (int)head, label, off, power, *power ? " " : "",
                 (int)(len - 1 - (size_t)(unit - label)), unit);
    else if (*power)
        snprintf(buf, n, "%s%s (%s)", label, off, power);
    else
        snprintf(buf, n, "%s%s", label, off);
}
