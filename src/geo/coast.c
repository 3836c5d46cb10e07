/* The embedded coastlines, parsed on first use. */
#include "geo/coast.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

extern const char apogee_data_land_110m_txt[];

static struct coast_line *lines;
static size_t nlines;
static double *coords; /* lon, then lat, of every point, line after line */
static pthread_once_t once = PTHREAD_ONCE_INIT;

/* Parse "lon lat" lines; a blank line ends a polyline, '#' a comment. */
static void parse(void)
{
    const char *s = apogee_data_land_110m_txt;
    size_t points = 0, blocks = 1;
    for (const char *c = s; *c; c++)
        points += *c == '\n', blocks += *c == '\n' && c[1] == '\n';
    coords = mem_malloc((2 * points + 2) * sizeof *coords);
    lines = mem_calloc(blocks + 1, sizeof *lines);
    double *lon = coords, *lat = coords + points + 1;
    size_t start = 0, k = 0;
    while (*s) {
        const char *end = strchr(s, '\n');
        char *after;
        double x = strtod(s, &after);
        if (*s != '#' && *s != '\n' && after != s) {
            lon[k] = x;
            lat[k] = strtod(after, NULL);
            k++;
        } else if (k > start) {
            lines[nlines++] = (struct coast_line){lon + start, lat + start, k - start};
            start = k;
        }
        s = end ? end + 1 : s + strlen(s);
    }
    if (k > start)
        lines[nlines++] = (struct coast_line){lon + start, lat + start, k - start};
}

const struct coast_line *coast_lines(size_t *n)
{
    pthread_once(&once, parse);
    *n = nlines;
    return lines;
}
