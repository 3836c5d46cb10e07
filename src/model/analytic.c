/* Task 2: the exact trajectory, sampled on an equally spaced x array.
 *
 * R uses the flight-time form (range = u c T), which is the docs/tasks.md formula
 * R = (u^2/g)(s c + c sqrt(s^2 + 2gh/u^2)) rearranged to avoid cancellation
 * when theta < 0. The last sample is put on y = 0 exactly rather than
 * trusting y(R) to round to zero.
 */
#include "model/analytic.h"

#include <stdlib.h>

#include "core/err.h"
#include "core/mem.h"

void analytic_run(const struct launch *l, size_t n, struct analytic_result *r)
{
    r->T = ballistic_flight_time(l);
    r->R = ballistic_range(l);
    ballistic_apogee(l, &r->xa, &r->ya);
    r->n = n < 2 ? 2 : n;
    r->x = mem_malloc(r->n * sizeof *r->x);
    r->y = mem_malloc(r->n * sizeof *r->y);
    for (size_t i = 0; i < r->n; i++) {
        double x = r->R * (double)i / (double)(r->n - 1);
        r->x[i] = x;
        r->y[i] = ballistic_y_at_x(l, x);
    }
    r->x[r->n - 1] = r->R;
    r->y[r->n - 1] = 0;
    /* Equally spaced in x is equally spaced in time. */
    r->t = mem_malloc(r->n * sizeof *r->t);
    for (size_t i = 0; i < r->n; i++)
        r->t[i] = r->x[i] / r->R * r->T;
}

void analytic_free(struct analytic_result *r)
{
    free(r->x);
    free(r->y);
    free(r->t);
    r->x = r->y = r->t = NULL;
    r->n = 0;
}
