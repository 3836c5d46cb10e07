/* Coastlines: Natural Earth's 1:110m land boundaries (public domain),
 * embedded into the binary from data/land-110m.txt (tools/coastlines.py). */
#ifndef AP_COAST_H
#define AP_COAST_H

#include <stddef.h>

/* One polyline of the coast, in degrees; none crosses the antimeridian. */
struct coast_line {
    const double *lon, *lat;
    size_t n;
};

/* The coastlines, parsed once (thread-safe) and shared for the run; *n
 * receives their count. */
const struct coast_line *coast_lines(size_t *n);

#endif
