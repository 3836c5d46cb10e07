/* A flight's energy along its samples (energy.h): kinetic m |v|^2 / 2 and
 * potential from the flight's own state, and what left the motion, from
 * the integrator's drag work or each contact's loss, so that their sum
 * staying put is a check on the numbers, not true by construction.
 */
#include "task/energy.h"

#include <math.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/mem.h"
#include "task/common.h"

static double potential(const struct energy_flight *f, double y)
{
    return f->R > 0 ? f->m * f->g * f->R * y / (f->R + y) : f->m * f->g * y;
}

/* The first apogee of a flight in space (task 11, whose velocity is not
 * along its height): the vertex of the parabola through the highest of the
 * first rise's samples and its neighbours (its time), or the launch. */
static double apogee_time(const struct energy_flight *f)
{
    size_t k = 0;
    while (k + 1 < f->n && f->y[k + 1] >= f->y[k] && f->t[k + 1] >= f->t[k])
        k++;
    if (k == 0 || k + 1 >= f->n)
        return f->t[k];
    double t0 = f->t[k - 1], t1 = f->t[k], t2 = f->t[k + 1];
    double y0 = f->y[k - 1], y1 = f->y[k], y2 = f->y[k + 1];
    double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1);
    double curv = (d12 - d01) / (t2 - t0);
    if (!(curv < 0) || !(t1 > t0) || !(t2 > t1))
        return t1;
    /* y = y0 + d01 (t - t0) + curv (t - t0)(t - t1): its slope is 0 at */
    double tau = 0.5 * (t0 + t1) - d01 / (2 * curv);
    return fmin(fmax(tau, t0), t2);
}

/* e's values at time tau, linearly between the samples around it. */
static void values_at(const struct energy_flight *f, const struct energy *e, double tau,
                      double out[5])
{
    size_t k = 0;
    while (k + 1 < f->n && f->t[k + 1] <= tau)
        k++;
    size_t j = k + 1 < f->n ? k + 1 : k;
    double h = f->t[j] - f->t[k], u = h > 0 ? (tau - f->t[k]) / h : 0;
    const double *v[4] = {e->kinetic, e->potential, e->total, e->lost};
    out[0] = tau;
    for (int i = 0; i < 4; i++)
        out[1 + i] = v[i] ? v[i][k] + (v[i][j] - v[i][k]) * u : 0;
}

/* v at time tau on the parabola through samples j0 < j0 + 1 < j0 + 2 of t
 * (Lagrange), or on the chord of the first two when there are only two. */
static double quadratic_at(const double *t, const double *v, size_t j0, size_t n, double tau)
{
    if (j0 + 2 >= n || !(t[j0 + 2] > t[j0 + 1]) || !(t[j0 + 1] > t[j0])) {
        double h = t[j0 + 1] - t[j0];
        return v[j0] + (h > 0 ? (v[j0 + 1] - v[j0]) * (tau - t[j0]) / h : 0);
    }
    double a = t[j0], b = t[j0 + 1], c = t[j0 + 2];
    return v[j0] * (tau - b) * (tau - c) / ((a - b) * (a - c)) +
           v[j0 + 1] * (tau - a) * (tau - c) / ((b - a) * (b - c)) +
           v[j0 + 2] * (tau - a) * (tau - b) / ((c - a) * (c - b));
}

/* A planar flight's first apogee, where v_y turns from up to down: on the
 * cubic Hermite of y through both samples' heights and v_y (exact for a
 * parabola), v_x and what was lost on the parabola through them and the
 * next sample. 0 when it has none inside (it starts going down: the launch
 * is its highest point). */
static int planar_apogee(const struct energy_flight *f, const struct energy *e, double out[5])
{
    size_t k = 0;
    while (k + 1 < f->n && !(f->vy[k] > 0 && f->vy[k + 1] <= 0 && f->t[k + 1] > f->t[k]))
        k++;
    if (k + 1 >= f->n)
        return 0;
    double h = f->t[k + 1] - f->t[k], y0 = f->y[k], y1 = f->y[k + 1];
    double m0 = h * f->vy[k], m1 = h * f->vy[k + 1];
    /* y'(u) = A u^2 + B u + m0, positive at 0 and not at 1: bisected. */
    double A = 6 * y0 + 3 * m0 - 6 * y1 + 3 * m1, B = -6 * y0 - 4 * m0 + 6 * y1 - 2 * m1;
    double lo = 0, hi = 1;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if ((A * mid + B) * mid + m0 > 0)
            lo = mid;
        else
            hi = mid;
    }
    double u = 0.5 * (lo + hi), u2 = u * u, u3 = u2 * u;
    double y = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 +
               (u3 - u2) * m1;
    double tau = f->t[k] + u * h;
    size_t j0 = k > 0 && k + 2 >= f->n ? k - 1 : k;
    double vx = quadratic_at(f->t, f->vx, j0, f->n, tau);
    out[0] = tau;
    out[1] = 0.5 * f->m * vx * vx;
    out[2] = potential(f, y);
    out[3] = out[1] + out[2];
    out[4] = e->lost ? quadratic_at(f->t, e->lost, j0, f->n, tau) : 0;
    return 1;
}

void energy_of(const struct energy_flight *f, struct energy *e)
{
    size_t n = f->n ? f->n : 1;
    e->n = f->n;
    e->kinetic = mem_malloc(n * sizeof *e->kinetic);
    e->potential = mem_malloc(n * sizeof *e->potential);
    e->total = mem_malloc(n * sizeof *e->total);
    e->bounces = f->e > 0;
    e->lost = f->w || e->bounces ? mem_malloc(n * sizeof *e->lost) : NULL;
    double lost = 0;
    e->drift = 0;
    for (size_t i = 0; i < f->n; i++) {
        double v2 = f->vx[i] * f->vx[i] + f->vy[i] * f->vy[i] +
                    (f->vz ? f->vz[i] * f->vz[i] : 0);
        e->kinetic[i] = 0.5 * f->m * v2;
        e->potential[i] = potential(f, f->y[i]);
        e->total[i] = e->kinetic[i] + e->potential[i];
        if (e->bounces && i > 0 && f->t[i] == f->t[i - 1])
            lost += 0.5 * f->m * f->vy[i - 1] * f->vy[i - 1] * (1 - f->e * f->e);
        if (e->lost)
            e->lost[i] = f->w ? f->m * f->w[i] : lost;
        double sum = e->total[i] + (e->lost ? e->lost[i] : 0);
        double start = e->total[0] + (e->lost ? e->lost[0] : 0);
        e->drift = fmax(e->drift, fabs(sum - start));
    }
    if (f->n == 0)
        return;
    values_at(f, e, f->t[0], e->at[0]);
    if (f->vz || !planar_apogee(f, e, e->at[1]))
        values_at(f, e, apogee_time(f), e->at[1]);
    values_at(f, e, f->t[f->n - 1], e->at[2]);
}

struct energy_flight energy_flight_of(const struct trajectory *tr, double m, double g)
{
    return (struct energy_flight){.t = tr->t, .y = tr->y, .vx = tr->vx, .vy = tr->vy,
                                  .w = tr->w, .n = tr->n, .m = m, .g = g};
}

void energy_add(const struct energy_flight *f, struct quantities *q, struct plot *p)
{
    struct energy e;
    energy_of(f, &e);
    if (q)
        energy_quantities(&e, q);
    if (p)
        energy_panel(p, f, &e);
    energy_free(&e);
}

void energy_free(struct energy *e)
{
    free(e->kinetic);
    free(e->potential);
    free(e->total);
    free(e->lost);
    e->kinetic = e->potential = e->total = e->lost = NULL;
}

void energy_quantities(const struct energy *e, struct quantities *q)
{
    quantity_add_records(q, "energy");
    for (int k = 0; k < 3 && e->n; k++) {
        struct quantity_record *r = quantity_add_record(q, "energy");
        quantity_record_set(r, "t", e->at[k][0]);
        quantity_record_set(r, "kinetic", e->at[k][1]);
        quantity_record_set(r, "potential", e->at[k][2]);
        quantity_record_set(r, "total", e->at[k][3]);
        if (e->lost)
            quantity_record_set(r, e->bounces ? "bounce_loss" : "drag_work", e->at[k][4]);
    }
    quantity_add(q, "energy_drift", e->drift);
}

int energy_panel(struct plot *p, const struct energy_flight *f, const struct energy *e)
{
    int pn = plot_panel(p, "Time t (s)", "Energy (J)");
    p->panels.v[pn].title = mem_strdup("Energy");
    plot_include(p, pn, 0, 0);
    plot_include(p, pn, 1, 0);
    struct series {
        const char *name, *legend;
        const double *v;
        struct plot_style style;
    } s[4] = {
        {"kinetic", "Kinetic \xC2\xBD" "mv\xC2\xB2", e->kinetic,
         plot_line(palette_vermillion, TASK_LINE_PT * 0.9)},
        {"potential", f->R > 0 ? "Potential GMm(1/R \xE2\x88\x92 1/r)" : "Potential mgy",
         e->potential, task_long_dashed(palette_blue, TASK_LINE_PT * 0.9)},
        {"total", "Total", e->total, plot_line(palette_black, TASK_LINE_PT)},
        {e->bounces ? "bounce_loss" : "drag_work",
         e->bounces ? "Lost in the bounces" : "Work done by drag", e->lost,
         task_dotted(palette_green, TASK_LINE_PT)},
    };
    for (int k = 0; k < 4; k++) {
        if (!s[k].v || !f->n)
            continue;
        int id = plot_series(p, pn, s[k].name, f->t, s[k].v, f->n, s[k].style, s[k].legend);
        plot_series_time(p, id, f->t);
    }
    return pn;
}
