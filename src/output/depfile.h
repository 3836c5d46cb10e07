/* --depfile: a make/ninja depfile of a run (output/depfile.c). */
#ifndef AP_DEPFILE_H
#define AP_DEPFILE_H

#include <stddef.h>

#include "core/err.h"

struct scene;

/* Write `file`: the outputs (the root `out` and each scene's summary.json)
 * depend on the scene files and the font files their items use; written
 * to a temporary name and renamed. Returns 0 or -1. */
int depfile_write(const struct scene *scenes, size_t n, const char *out, const char *file,
                  struct ap_err *err);

#endif
