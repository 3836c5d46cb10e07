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
    int level;            /* zlib level, 0..9 */
};

/* Write rgb (w * h * 3 bytes, top row first) to path atomically. */
int png_write_file(const char *path, const unsigned char *rgb, int w, int h,
                   const struct png_meta *meta, struct ap_err *err);

#endif
