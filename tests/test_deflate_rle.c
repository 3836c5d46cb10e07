/* png/deflate_rle.c against zlib's inflate: every input comes back byte for
 * byte, through streams of several calls joined as the band encoder joins
 * them; inputs that force Huffman codes past 15 bits (Fibonacci counts);
 * the size against zlib's own Z_RLE. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "check.h"
#include "png/deflate_rle.h"

static uint32_t seed = 12345;
static uint32_t rnd(void)
{
    seed = seed * 1103515245u + 12345u;
    return seed >> 8;
}

/* Deflate each of the k pieces of in, join them, end the stream and
 * inflate it; 1 when it gives in back. *size gets the deflated bytes. */
static int round_trip(const unsigned char *in, size_t n, int k, size_t *size)
{
    unsigned char *z = malloc(deflate_rle_bound(n) * (size_t)k + 16);
    size_t at = 0;
    for (int i = 0; i < k; i++) {
        size_t a = n * (size_t)i / (size_t)k, b = n * (size_t)(i + 1) / (size_t)k;
        size_t len = deflate_rle_encode(in + a, b - a, z + at);
        if (!len) {
            free(z);
            return 0;
        }
        at += len;
    }
    z[at++] = 0x03; /* the final block: empty, fixed codes */
    z[at++] = 0x00;
    *size = at;
    unsigned char *back = malloc(n + 64);
    z_stream s;
    memset(&s, 0, sizeof s);
    inflateInit2(&s, -15);
    s.next_in = z;
    s.avail_in = (uInt)at;
    s.next_out = back;
    s.avail_out = (uInt)(n + 64);
    int rc = inflate(&s, Z_FINISH);
    int ok = rc == Z_STREAM_END && s.total_out == n && memcmp(back, in, n) == 0;
    inflateEnd(&s);
    free(back);
    free(z);
    return ok;
}

int main(void)
{
    for (int t = 0; t < 3000; t++) {
        size_t n = 1 + rnd() % 30000;
        unsigned char *in = malloc(n);
        int kind = t % 6;
        for (size_t i = 0; i < n; i++) {
            switch (kind) {
            case 0: in[i] = (unsigned char)rnd(); break;                      /* noise */
            case 1: in[i] = rnd() % 50 ? 0 : (unsigned char)rnd(); break;    /* UP rows */
            case 2: in[i] = rnd() % 400 ? (i ? in[i - 1] : 7) : rnd() % 4; break; /* long runs */
            case 3: in[i] = (unsigned char)(rnd() % (1 + t % 7)); break;     /* few symbols */
            case 4: in[i] = (unsigned char)((i / (1 + t % 300)) % 3 * 85); break;
            default: in[i] = (unsigned char)(i % 259 == 0 ? rnd() : 0); break; /* 258-runs */
            }
        }
        size_t size;
        CHECK(round_trip(in, n, 1 + t % 4, &size), "input %d (kind %d, %zu bytes, %d pieces)",
              t, kind, n, 1 + t % 4);
        free(in);
    }
    /* Symbol counts in the Fibonacci sequence: an optimal code would be
     * k - 1 bits deep; deflate allows 15. */
    for (int k = 16; k <= 30; k++) {
        size_t cnt[32], a = 1, b = 1, n = 0;
        for (int i = 0; i < k; i++) {
            cnt[i] = a;
            n += a;
            size_t c = a + b;
            a = b;
            b = c;
        }
        unsigned char *in = malloc(n);
        size_t at = 0;
        int last = -1;
        while (at < n) { /* the most left first, never twice in a row: no runs */
            int best = -1;
            for (int i = 0; i < k; i++)
                if (cnt[i] && i != last && (best < 0 || cnt[i] > cnt[best]))
                    best = i;
            if (best < 0)
                best = last;
            in[at++] = (unsigned char)(best * 5 + 1);
            cnt[best]--;
            last = best;
        }
        size_t size;
        CHECK(round_trip(in, n, 1, &size), "Fibonacci counts of %d symbols (%zu bytes)", k, n);
        free(in);
    }
    /* Plot-like rows: as small as zlib's RLE strategy, within 2%. */
    size_t n = 200000;
    unsigned char *in = malloc(n), *z = malloc(compressBound(n) + 64);
    for (size_t i = 0; i < n; i++)
        in[i] = i % 4801 == 0 ? 2 : (i % 97 < 3 || rnd() % 300 == 0) ? (unsigned char)(i % 5) : 0;
    size_t ours;
    CHECK(round_trip(in, n, 1, &ours), "plot-like rows");
    z_stream s;
    memset(&s, 0, sizeof s);
    deflateInit2(&s, 1, Z_DEFLATED, -15, 8, Z_RLE);
    s.next_in = in;
    s.avail_in = (uInt)n;
    s.next_out = z;
    s.avail_out = (uInt)(compressBound(n) + 64);
    deflate(&s, Z_FINISH);
    size_t theirs = s.total_out;
    deflateEnd(&s);
    CHECK(ours <= theirs * 1.02 + 64, "plot-like rows: %zu bytes against zlib's %zu", ours, theirs);
    free(in);
    free(z);
    return check_report("test_deflate_rle");
}
