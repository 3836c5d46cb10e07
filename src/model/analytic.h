/* Task 2 `analytic`: the exact trajectory y(x) and its apogee. */
#ifndef AP_ANALYTIC_H
#define AP_ANALYTIC_H

#include <stddef.h>

#include "model/ballistic.h"

/* The curve y(x) on n equally spaced x in [0, R], with R, T and the apogee. */
struct analytic_result {
    double *x, *y, *t; /* t: the time of each sample, x / (u cos theta) */
    size_t n;
    double R, T;   /* range (m), flight time (s) */
    double xa, ya; /* apogee (m) */
};

/* Evaluate the trajectory of l at n >= 2 equally spaced points. */
void analytic_run(const struct launch *l, size_t n, struct analytic_result *r);

/* Release the arrays of r. */
void analytic_free(struct analytic_result *r);

#endif
