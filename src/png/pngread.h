/* PNG input through libpng's simplified API: any PNG (palette, grey,
 * 16-bit, interlaced) decoded to 8-bit RGBA, rows top first. Used where
 * apogee reads images back: comparing a run with a baseline, thumbnails.
 */
#ifndef AP_PNGREAD_H
#define AP_PNGREAD_H

#include "core/err.h"

/* The largest image read: apogee's own limit for a figure (8192 x 8192). */
#define PNGREAD_MAX_PIXELS (8192.0 * 8192.0)

struct pngread_image {
    unsigned char *rgba; /* width * height * 4 bytes; malloc'd */
    int width, height;
};

/* Decode the PNG dirfd/rel (never through a symlink) into img. `shown`
 * names the file in messages. Returns 0, or -1 with err. */
int pngread_file(int dirfd, const char *rel, const char *shown, struct pngread_image *img,
               struct ap_err *err);

/* The width and height a PNG dirfd/rel declares in its IHDR chunk (the
 * first after the signature), read from its first 24 bytes without
 * decoding it. Returns 0, or -1 when it is not a PNG (err). */
int pngread_size(int dirfd, const char *rel, const char *shown, int *width, int *height,
               struct ap_err *err);

void pngread_free(struct pngread_image *img);

#endif
