/* --gallery: OUT/index.html, one self-contained page of a run.
 *
 * A card per item of every scene's summary.json: a thumbnail (a figure's
 * PNG, an animation's first frame) embedded as a data: URI, so the page
 * needs no network and no script, its parameters and quantities, and links
 * to its files (relative, so the folder can be published as it is). With
 * a comparison (OUT/compare/compare.json), the changed items come first,
 * each with its diff image. Written to a temporary name and renamed.
 */
#ifndef AP_GALLERY_H
#define AP_GALLERY_H

#include <stddef.h>

#include "core/err.h"

/* Write OUT/index.html for the n scenes (stems) of out; with_compare reads
 * OUT/compare/compare.json. Returns 0, or -1 with err. */
int gallery_write(const char *out, const char *const *stems, size_t n, int with_compare,
                  struct ap_err *err);

#endif
