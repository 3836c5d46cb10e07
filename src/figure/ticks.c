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

static const double Q[] = {1, 5, 2, 2.5, 4, 3};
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
    if (!(dmax > dmin)) {
        /* A degenerate range: open it around the value. */
        double c = dmin, w = fabs(c) > 0 ? fabs(c) * 0.1 : 1.0;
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
                for (int z = (int)ceil(log10(delta)); z < 400; z++) {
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
    t->decimals = 0;
    for (int i = 0; i < t->n; i++) {
        int d = decimals_for(ticks_value(t, i));
        if (d > t->decimals)
            t->decimals = d;
    }
}

double ticks_value(const struct ticks *t, int i)
{
    double v = t->lo + i * t->step;
    if (fabs(v) < 1e-9 * t->step)
        v = 0;
    return v;
}

void ticks_label(const struct ticks *t, int i, char *buf, size_t n)
{
    double v = ticks_value(t, i);
    char num[64];
    snprintf(num, sizeof num, "%.*f", t->decimals, fabs(v));
    snprintf(buf, n, "%s%s", v < 0 ? "\xE2\x88\x92" : "", num);
}
