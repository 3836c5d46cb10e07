/* A deflate encoder for filtered image rows: runs of the byte before
 * (distance 1, what zlib's Z_RLE strategy finds) and literals, in one block
 * with Huffman codes made for the data.
 *
 * PNG rows filtered with UP are mostly zeros; zlib looks at them a byte at
 * a time. This finds a run eight bytes at a time and writes the codes
 * through a 64-bit bit buffer: about four times zlib's speed on plot
 * frames, for files within a percent of its size (bench/run.sh, (c)).
 */
#ifndef AP_DEFLATE_RLE_H
#define AP_DEFLATE_RLE_H

#include <stddef.h>

/* The most bytes deflate_rle_encode writes for n bytes of input. */
size_t deflate_rle_bound(size_t n);

/* Deflate in[0, n) as one non-final block followed by an empty stored
 * block, so the output ends on a byte boundary (as zlib's sync flush) and
 * another call's output may follow it; out holds deflate_rle_bound(n)
 * bytes. The output refers to no byte before in. Returns the bytes
 * written, or 0 when out of memory. */
size_t deflate_rle_encode(const unsigned char *in, size_t n, unsigned char *out);

#endif
