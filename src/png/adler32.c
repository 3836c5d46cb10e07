/* Adler-32 a vector at a time: see adler32.h.
 *
 * For a block of n bytes b[0..n) starting from sums (s1, s2):
 *   s1' = s1 + sum b[i]
 *   s2' = s2 + n s1 + sum (n - i) b[i].
 * Cut the block into 32-byte chunks j = 0..J-1 with byte sums S_j; byte k
 * of chunk j has n - i = 32 (J - 1 - j) + (32 - k), so
 *   sum (n - i) b[i] = 32 sum_j P_j + sum_j sum_k (32 - k) b[32 j + k],
 * where P_j = S_0 + ... + S_(j-1). The loop keeps the running S (vs1), the
 * running sum of the P_j (vps) and the weighted sums (vs2) in 32-bit lanes;
 * blocks are short enough (NMAX) that none of them overflows before the
 * reduction modulo 65521. */
#include "png/adler32.h"

#include <stdlib.h>
#include <zlib.h>

enum { BASE = 65521, NMAX = 5536 }; /* 5536 = 173 chunks, under zlib's 5552 */

static uint32_t portable(uint32_t adler, const unsigned char *p, size_t n)
{
    while (n) { /* zlib takes a uInt */
        uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
        adler = (uint32_t)adler32(adler, p, k);
        p += k;
        n -= k;
    }
    return adler;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

__attribute__((target("avx2"))) static uint64_t hsum32(__m256i v)
{
    __m128i s = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    uint64_t t = 0;
    uint32_t lane[4];
    _mm_storeu_si128((__m128i *)lane, s);
    for (int i = 0; i < 4; i++)
        t += lane[i];
    return t;
}

__attribute__((target("avx2"))) static uint32_t vector(uint32_t adler, const unsigned char *p,
                                                       size_t n)
{
    uint64_t s1 = adler & 0xffff, s2 = adler >> 16;
    const __m256i weights = _mm256_setr_epi8(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21,
                                             20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8,
                                             7, 6, 5, 4, 3, 2, 1);
    const __m256i ones = _mm256_set1_epi16(1), zero = _mm256_setzero_si256();
    while (n >= 32) {
        size_t block = n < NMAX ? n & ~(size_t)31 : NMAX;
        __m256i vs1 = zero, vps = zero, vs2 = zero;
        for (size_t j = 0; j < block; j += 32) {
            __m256i b = _mm256_loadu_si256((const __m256i *)(p + j));
            vps = _mm256_add_epi32(vps, vs1);
            vs1 = _mm256_add_epi32(vs1, _mm256_sad_epu8(b, zero));
            vs2 = _mm256_add_epi32(vs2,
                                   _mm256_madd_epi16(_mm256_maddubs_epi16(b, weights), ones));
        }
        s2 += block * s1 + 32 * hsum32(vps) + hsum32(vs2);
        s1 += hsum32(vs1);
        s1 %= BASE;
        s2 %= BASE;
        p += block;
        n -= block;
    }
    for (size_t i = 0; i < n; i++) {
        s1 += p[i];
        s2 += s1;
    }
    return (uint32_t)((s2 % BASE) << 16 | (s1 % BASE));
}

int adler32_vector(void)
{
    static int have = -1; /* a race writes the same value */
    if (have < 0)
        have = !getenv("APOGEE_ADLER32_PORTABLE") && __builtin_cpu_supports("avx2");
    return have;
}

uint32_t adler32_update(uint32_t adler, const unsigned char *p, size_t n)
{
    return adler32_vector() ? vector(adler, p, n) : portable(adler, p, n);
}
#else
int adler32_vector(void)
{
    return 0;
}

uint32_t adler32_update(uint32_t adler, const unsigned char *p, size_t n)
{
    return portable(adler, p, n);
}
#endif
