/* Deflate of filtered rows: runs at distance 1 and literals, one dynamic
 * Huffman block (RFC 1951, 3.2.7), written a word at a time. */
#include "png/deflate_rle.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NLIT 286 /* literal/length symbols */
#define NCL 19   /* code length symbols */
#define MAXBITS 15
#define MAXCLBITS 7
#define MAXRUN 258

/* Length symbols 257..285: the first length of each and its extra bits. */
static const uint16_t len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                      31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
/* The order the code length code's lengths are sent in. */
static const uint8_t cl_order[NCL] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

/* The length symbol (index into len_base) of a run of n, 3..258. */
static int len_index(unsigned n)
{
    int lo = 0, hi = 28; /* len_base[lo] <= n */
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (len_base[mid] <= n)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

size_t deflate_rle_bound(size_t n)
{
    /* Literals take at most 15 bits; the header under 400 bytes. */
    return n * 2 + 1024;
}

/* ---- Huffman code lengths, limited to `limit` bits ---- */

struct sym {
    uint32_t freq;
    uint16_t id;
};

static int by_freq(const void *a, const void *b)
{
    const struct sym *x = a, *y = b;
    if (x->freq != y->freq)
        return x->freq < y->freq ? -1 : 1;
    return x->id < y->id ? -1 : x->id > y->id;
}

/* Code lengths of the n symbols for freq into len (0 for the unused):
 * Huffman's, the longest cut to limit and the code made complete again. A lone used symbol gets a partner so the code is complete,
 * which the code length code must be. */
static void huff_lengths(const uint32_t *freq, int n, int limit, uint8_t *len)
{
    struct sym s[NLIT];
    int m = 0;
    memset(len, 0, (size_t)n);
    for (int i = 0; i < n; i++)
        if (freq[i])
            s[m++] = (struct sym){freq[i], (uint16_t)i};
    if (m == 0)
        return;
    if (m == 1) {
        len[s[0].id] = 1;
        len[s[0].id == 0 ? 1 : 0] = 1;
        return;
    }
    qsort(s, (size_t)m, sizeof *s, by_freq);
    /* Two queues: the sorted leaves, and internal nodes made in order of
     * weight; parent[] links every node to its parent. */
    uint64_t w[2 * NLIT];
    int parent[2 * NLIT];
    for (int i = 0; i < m; i++)
        w[i] = s[i].freq;
    int leaf = 0, node = m, made = m;
    for (int k = 0; k < m - 1; k++) {
        int pick[2];
        for (int j = 0; j < 2; j++) {
            if (leaf < m && (node >= made || w[leaf] <= w[node]))
                pick[j] = leaf++;
            else
                pick[j] = node++;
        }
        w[made] = w[pick[0]] + w[pick[1]];
        parent[pick[0]] = parent[pick[1]] = made;
        made++;
    }
    int depth[2 * NLIT];
    depth[made - 1] = 0;
    for (int i = made - 2; i >= 0; i--)
        depth[i] = depth[parent[i]] + 1;
    int count[MAXBITS + 2] = {0};
    for (int i = 0; i < m; i++)
        count[depth[i] > limit ? limit : depth[i]]++;
    /* Leaves cut to `limit` over-subscribe the code: until the Kraft sum
     * is whole again, take a leaf from the deepest level and move one up
     * there from the deepest level above that has one (each step lowers
     * the sum by one and keeps the number of leaves). */
    uint32_t total = 0;
    for (int bits = 1; bits <= limit; bits++)
        total += (uint32_t)count[bits] << (limit - bits);
    while (total > (1u << limit)) {
        count[limit]--;
        for (int bits = limit - 1; bits > 0; bits--)
            if (count[bits]) {
                count[bits]--;
                count[bits + 1] += 2;
                break;
            }
        total--;
    }
    /* The least frequent symbols get the longest codes. */
    int at = 0;
    for (int bits = limit; bits >= 1; bits--)
        for (int k = 0; k < count[bits]; k++)
            len[s[at++].id] = (uint8_t)bits;
}

/* Canonical codes for the lengths, bit-reversed as deflate sends them. */
static void huff_codes(const uint8_t *len, int n, uint16_t *code)
{
    int count[MAXBITS + 1] = {0};
    for (int i = 0; i < n; i++)
        count[len[i]]++;
    count[0] = 0;
    unsigned next[MAXBITS + 2];
    unsigned c = 0;
    for (int bits = 1; bits <= MAXBITS; bits++) {
        c = (c + (unsigned)count[bits - 1]) << 1;
        next[bits] = c;
    }
    for (int i = 0; i < n; i++) {
        if (!len[i]) {
            code[i] = 0;
            continue;
        }
        unsigned v = next[len[i]]++, r = 0;
        for (int b = 0; b < len[i]; b++)
            r |= ((v >> b) & 1u) << (len[i] - 1 - b);
        code[i] = (uint16_t)r;
    }
}

/* ---- bits out, least significant first ---- */

struct bits {
    unsigned char *p;
    uint64_t acc;
    int n;
};

static inline void put(struct bits *b, uint32_t v, int k)
{
    b->acc |= (uint64_t)v << b->n;
    b->n += k;
    if (b->n >= 32) {
        uint32_t lo = (uint32_t)b->acc;
        b->p[0] = (unsigned char)lo;
        b->p[1] = (unsigned char)(lo >> 8);
        b->p[2] = (unsigned char)(lo >> 16);
        b->p[3] = (unsigned char)(lo >> 24);
        b->p += 4;
        b->acc >>= 32;
        b->n -= 32;
    }
}

/* Pad to a byte and write out what is left. */
static void align(struct bits *b)
{
    while (b->n > 0) {
        *b->p++ = (unsigned char)b->acc;
        b->acc >>= 8;
        b->n -= 8;
    }
    b->n = 0;
    b->acc = 0;
}

/* How many bytes from p[0] on equal c, at most max. */
static size_t run_of(const unsigned char *p, size_t max, unsigned char c)
{
    uint64_t pat = 0x0101010101010101u * c;
    size_t k = 0;
    while (k + 8 <= max) {
        uint64_t v;
        memcpy(&v, p + k, 8);
        v ^= pat;
        if (v)
            return k + (size_t)__builtin_ctzll(v) / 8; /* little-endian: first byte lowest */
        k += 8;
    }
    while (k < max && p[k] == c)
        k++;
    return k;
}

size_t deflate_rle_encode(const unsigned char *in, size_t n, unsigned char *out)
{
    /* Tokens: a literal (< 256) or 256 + the length of a run at distance 1. */
    uint16_t *tok = malloc((n ? n : 1) * sizeof *tok);
    if (!tok)
        return 0;
    uint32_t freq[NLIT] = {0};
    size_t nt = 0;
    for (size_t i = 0; i < n;) {
        if (i > 0) {
            size_t max = n - i < MAXRUN ? n - i : MAXRUN;
            size_t r = run_of(in + i, max, in[i - 1]);
            if (r >= 3) {
                tok[nt++] = (uint16_t)(256 + r);
                freq[257 + len_index((unsigned)r)]++;
                i += r;
                continue;
            }
        }
        tok[nt++] = in[i];
        freq[in[i]]++;
        i++;
    }
    freq[256] = 1; /* end of block */

    uint8_t len[NLIT];
    uint16_t code[NLIT];
    huff_lengths(freq, NLIT, MAXBITS, len);
    huff_codes(len, NLIT, code);
    int nlit = NLIT;
    while (nlit > 257 && !len[nlit - 1])
        nlit--;

    /* The code lengths (literal/length, then the one distance code: 1 bit)
     * run-length coded with symbols 16, 17 and 18. */
    uint8_t lens[NLIT + 1];
    memcpy(lens, len, (size_t)nlit);
    lens[nlit] = 1;
    int nl = nlit + 1;
    uint8_t cls[NLIT + 1], clx[NLIT + 1];
    int ncl = 0;
    uint32_t clf[NCL] = {0};
    for (int i = 0; i < nl;) {
        int r = 1;
        while (i + r < nl && lens[i + r] == lens[i])
            r++;
        if (lens[i] == 0 && r >= 3) {
            int k = r > 138 ? 138 : r;
            cls[ncl] = k >= 11 ? 18 : 17;
            clx[ncl] = (uint8_t)(k >= 11 ? k - 11 : k - 3);
            clf[cls[ncl++]]++;
            i += k;
        } else if (lens[i] != 0 && r >= 4) {
            cls[ncl] = lens[i]; /* the length once, then repeats of it */
            clx[ncl] = 0;
            clf[cls[ncl++]]++;
            int k = r - 1 > 6 ? 6 : r - 1;
            cls[ncl] = 16;
            clx[ncl] = (uint8_t)(k - 3);
            clf[16]++;
            ncl++;
            i += 1 + k;
        } else {
            cls[ncl] = lens[i];
            clx[ncl] = 0;
            clf[cls[ncl++]]++;
            i++;
        }
    }
    uint8_t cl_len[NCL];
    uint16_t cl_code[NCL];
    huff_lengths(clf, NCL, MAXCLBITS, cl_len);
    huff_codes(cl_len, NCL, cl_code);
    int hclen = NCL;
    while (hclen > 4 && !cl_len[cl_order[hclen - 1]])
        hclen--;

    struct bits b = {out, 0, 0};
    put(&b, 0, 1); /* not the last block */
    put(&b, 2, 2); /* dynamic Huffman codes */
    put(&b, (uint32_t)(nlit - 257), 5);
    put(&b, 0, 5); /* one distance code */
    put(&b, (uint32_t)(hclen - 4), 4);
    for (int i = 0; i < hclen; i++)
        put(&b, cl_len[cl_order[i]], 3);
    static const uint8_t cl_extra[3] = {2, 3, 7};
    for (int i = 0; i < ncl; i++) {
        put(&b, cl_code[cls[i]], cl_len[cls[i]]);
        if (cls[i] >= 16)
            put(&b, clx[i], cl_extra[cls[i] - 16]);
    }
    /* The distance code is the one-bit code 0: a run is its length's code,
     * its extra bits, and a 0. */
    for (size_t t = 0; t < nt; t++) {
        unsigned v = tok[t];
        if (v < 256) {
            put(&b, code[v], len[v]);
        } else {
            unsigned r = v - 256;
            int li = len_index(r);
            put(&b, code[257 + li], len[257 + li]);
            put(&b, r - len_base[li], len_extra[li]);
            put(&b, 0, 1);
        }
    }
    put(&b, code[256], len[256]);
    /* An empty stored block: the end on a byte boundary, as a sync flush. */
    put(&b, 0, 3);
    align(&b);
    static const unsigned char empty[4] = {0, 0, 0xff, 0xff};
    memcpy(b.p, empty, 4);
    b.p += 4;
    free(tok);
    return (size_t)(b.p - out);
}
