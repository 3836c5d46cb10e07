/* PNG encoding of animation frames, reusing what earlier frames compressed.
 *
 * Consecutive frames differ in a few rows (the ball, the trail's new end,
 * the clock). The image is cut into bands of rows; each band is filtered
 * (UP) and deflated on its own, and kept under a 128-bit hash of its
 * pixels and of the row above it (which UP reads). A band whose pixels a
 * frame shares with an earlier one reuses those bytes. The bands join into
 * one standard zlib stream in one IDAT chunk: every band ends with a sync
 * flush (byte aligned) and none refers to another's bytes (zlib's RLE
 * strategy matches only the byte before), so any decoder reads the file.
 *
 * A band's bytes depend on its pixels alone, never on which thread or
 * frame compressed it first: frames are the same bytes from run to run and
 * for any number of encoder threads. The cache keeps the last few versions
 * of each band, so memory does not grow with the frame count.
 */
#ifndef AP_PNGFRAMES_H
#define AP_PNGFRAMES_H

#include <stdint.h>

#include "core/err.h"
#include "png/pngwrite.h"

/* Rows of a band: small enough that a moving ball dirties few rows beyond
 * its own, large enough that a band's Huffman table costs little. */
#define PNGFRAMES_BAND_ROWS 16

struct pngframes_cache;

/* A cache for frames of width x height, shared by the threads that encode
 * them; it is freed when its owner and every frame holding it let go. */
struct pngframes_cache *pngframes_cache_new(int width, int height);
struct pngframes_cache *pngframes_cache_hold(struct pngframes_cache *c);
void pngframes_cache_release(struct pngframes_cache *c);

/* What a cache saved: bands found, bands compressed. */
void pngframes_cache_stats(struct pngframes_cache *c, uint64_t *hits, uint64_t *misses);

/* Write px (of the cache's size) as pngwrite_file does (an 8-bit RGB PNG
 * with pHYs, Software and Source; the same pixels, other bytes), to the
 * new file dirfd/rel; meta->level is not used. */
int pngframes_write(struct pngframes_cache *c, int dirfd, const char *rel, const char *shown,
               const struct pngwrite_pixels *px, const struct pngwrite_meta *meta,
               struct ap_err *err);

/* pngframes_write with the bands' keys given (band b's at keys + 2b, as
 * pngframes_band_keys computes them; NULL: computed here): the thread
 * that knows which rows a frame changed hashes only those bands. The
 * bytes are pngframes_write's. */
int pngframes_write_keyed(struct pngframes_cache *c, int dirfd, const char *rel,
                          const char *shown, const struct pngwrite_pixels *px,
                          const struct pngwrite_meta *meta, const uint64_t *keys,
                          struct ap_err *err);

/* The bands of an image height rows high. */
int pngframes_bands(int height);

/* The keys of px's bands that rows [y0, y1) (0 at the top) enter: the
 * bands holding them, and the one after (its UP filter reads the row
 * above it); keys has two words for each of pngframes_bands(px->height)
 * bands, and the others' are left alone. */
void pngframes_band_keys(const struct pngwrite_pixels *px, int y0, int y1, uint64_t *keys);

/* Encode px into memory (*data malloc'd, *size bytes), as pngframes_write writes it. */
int pngframes_encode_mem(struct pngframes_cache *c, const struct pngwrite_pixels *px,
                    const struct pngwrite_meta *meta, unsigned char **data, size_t *size,
                    struct ap_err *err);

/* The 128-bit hash the cache keys bands with, of n bytes (exported for
 * its test). */
void pngframes_hash(const void *data, size_t n, uint64_t out[2]);

#endif
