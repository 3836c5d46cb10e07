/* PNG output through libpng.
 *
 * Images are 8-bit RGB with a pHYs chunk (from dpi) and tEXt Software and
 * Source (iTXt when it is not ASCII), and no time stamp: the same pixels
 * give the same bytes. Files are created new, never through a symlink; a
 * run writes them into its private folder (output/stage.h), which is what
 * keeps partial files from real names.
 */
#ifndef AP_PNGWRITE_H
#define AP_PNGWRITE_H

#include "core/err.h"

/* What goes into a PNG besides its pixels, and how hard to compress. */
struct pngwrite_meta {
    double dpi;
    const char *software; /* tEXt Software */
    const char *source;   /* tEXt Source: scene file and item */
    int level;            /* zlib level, 1..9; 1-3 also use zlib's RLE strategy */
    const char *description; /* iTXt Description: the alternative text, UTF-8; NULL: none */
};

/* Pixels to encode: 3 (RGB) or 4 (RGBA, alpha dropped) bytes a pixel, rows
 * top first, or bottom first as OpenGL reads them back. */
struct pngwrite_pixels {
    const unsigned char *data;
    int width, height;
    int channels;  /* 3 or 4 */
    int bottom_up; /* 1: the first row in memory is the image's last */
};

/* Write px as an 8-bit RGB PNG to the new file dirfd/rel (O_EXCL,
 * O_NOFOLLOW: an existing file or link there is an error); a failure
 * removes it. `shown` names the file in messages. */
int pngwrite_file(int dirfd, const char *rel, const char *shown, const struct pngwrite_pixels *px,
                 const struct pngwrite_meta *meta, struct ap_err *err);

/* Encode px as pngwrite_file does (the same bytes), into memory: *data
 * (malloc'd; the caller frees it) of *size bytes. Returns 0, or -1 with err
 * (which names no file: the caller says what was being encoded). */
int pngwrite_encode_mem(const struct pngwrite_pixels *px, const struct pngwrite_meta *meta,
                      unsigned char **data, size_t *size, struct ap_err *err);

#endif
