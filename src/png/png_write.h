/* PNG output through libpng.
 *
 * Images are 8-bit RGB with a pHYs chunk (from dpi) and tEXt Software and
 * Source, and no time stamp: the same pixels give the same bytes. A file is
 * written under a temporary name beside its target and renamed into place,
 * so no reader ever sees a partial PNG under the real name.
 */
#ifndef AP_PNG_WRITE_H
#define AP_PNG_WRITE_H

#include "core/err.h"

/* What goes into a PNG besides its pixels, and how hard to compress. */
struct png_meta {
    double dpi;
    const char *software; /* tEXt Software */
    const char *source;   /* tEXt Source: scene file and item */
    int level;            /* zlib level, 1..9; 1-3 also use zlib's RLE strategy */
};

/* Pixels to encode: 3 (RGB) or 4 (RGBA, alpha dropped) bytes a pixel, rows
 * top first, or bottom first as OpenGL reads them back. */
struct png_pixels {
    const unsigned char *data;
    int width, height;
    int channels;  /* 3 or 4 */
    int bottom_up; /* 1: the first row in memory is the image's last */
};

/* Write px as an 8-bit RGB PNG to path atomically. */
int png_write_file(const char *path, const struct png_pixels *px, const struct png_meta *meta,
                   struct ap_err *err);

#endif
