/* Adler-32 (RFC 1950) with a vector path.
 *
 * Debian 12's zlib computes it a byte at a time; the frames' encoder
 * checksums every band it deflates, so on x86-64 with AVX2 this takes 32
 * bytes a step instead (the same value, checked against zlib's in
 * tests/test_adler32.c). Elsewhere, or with APOGEE_ADLER32_PORTABLE set in
 * the environment, it is zlib's. */
#ifndef APOGEE_PNG_ADLER32_H
#define APOGEE_PNG_ADLER32_H

#include <stddef.h>
#include <stdint.h>

/* The Adler-32 of p[0..n) continuing from adler (1 for a fresh start). */
uint32_t adler32_update(uint32_t adler, const unsigned char *p, size_t n);

/* Whether adler32_update takes the vector path on this machine. */
int adler32_vector(void);

#endif
