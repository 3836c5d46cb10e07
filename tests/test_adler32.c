/* png/adler32.c against zlib's adler32: lengths 0 to 20000 and a few
 * megabytes, every alignment, random bytes, all 0xff (the sums' worst case
 * for overflow), all zeros, and continued from earlier sums. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "check.h"
#include "png/adler32.h"

static uint32_t seed = 2024;
static uint32_t rnd(void)
{
    seed = seed * 1103515245u + 12345u;
    return seed >> 8;
}

static uint32_t zlib_adler(uint32_t a, const unsigned char *p, size_t n)
{
    return (uint32_t)adler32(a, p, (uInt)n);
}

/* Every length in [lo, hi) at every offset of stride: 1 when all agree. */
static int sweep(const unsigned char *buf, size_t lo, size_t hi, size_t stride, const char *what)
{
    int bad = 0;
    for (size_t n = lo; n < hi && bad < 5; n++) {
        size_t off = (n * 7) % stride;
        uint32_t start = n % 3 == 0 ? 1 : zlib_adler(1, buf + off + n, 17 + n % 101);
        uint32_t want = zlib_adler(start, buf + off, n), got = adler32_update(start, buf + off, n);
        if (got != want) {
            CHECK(0, "%s: length %zu at offset %zu from 0x%08x: 0x%08x, zlib 0x%08x", what, n,
                  off, start, got, want);
            bad++;
        }
    }
    return bad == 0;
}

static void run(const char *path)
{
    enum { BIG = 5 << 20 };
    unsigned char *buf = malloc(BIG + 256);
    for (size_t i = 0; i < BIG + 256; i++)
        buf[i] = (unsigned char)rnd();
    CHECK(sweep(buf, 0, 20000, 64, path), "%s: random bytes", path);
    memset(buf, 0xff, BIG + 256);
    CHECK(sweep(buf, 0, 12000, 32, path), "%s: all 0xff", path);
    CHECK(adler32_update(1, buf, BIG) == zlib_adler(1, buf, BIG), "%s: 5 MiB of 0xff", path);
    CHECK(adler32_update(0xfff0fff0u, buf + 3, BIG - 3) == zlib_adler(0xfff0fff0u, buf + 3, BIG - 3),
          "%s: 5 MiB of 0xff from sums near the modulus", path);
    memset(buf, 0, BIG);
    CHECK(adler32_update(1, buf, BIG) == zlib_adler(1, buf, BIG), "%s: 5 MiB of zeros", path);
    /* Rows as the band encoder makes them: a filter byte, then mostly zeros. */
    for (size_t i = 0; i < BIG; i++)
        buf[i] = i % 4801 == 0 ? 2 : rnd() % 97 == 0 ? (unsigned char)rnd() : 0;
    CHECK(adler32_update(1, buf, BIG) == zlib_adler(1, buf, BIG), "%s: filtered rows", path);
    free(buf);
}

int main(void)
{
    run(adler32_vector() ? "vector" : "portable (no AVX2 here)");
    return check_report("adler32");
}
