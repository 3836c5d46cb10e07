/* PNG frames from reused compressed bands (pngframes.h). */
#include "png/pngframes.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "core/fs.h"
#include "core/utf8.h"
#include "png/adler32.h"
#include "png/deflate_rle.h"
#include "core/mem.h"

/* Versions of a band kept: the still layer's, the last frames'. */
#define KEEP 4

struct band {
    uint64_t key[2];
    unsigned char *z; /* its deflate bytes, ending in a sync flush */
    size_t zlen;
    uint32_t adler;   /* Adler-32 of its filtered rows */
    int used;
};

struct pngframes_cache {
    pthread_mutex_t lock;
    int width, height, nbands;
    struct band (*bands)[KEEP];
    unsigned *next;    /* each band's slot to replace next */
    int refs;
    uint64_t hits, misses;
};

/* ---- the hash: four lanes of 64-bit multiply-rotate rounds ---- */

static const uint64_t P1 = 0x9E3779B185EBCA87u, P2 = 0xC2B2AE3D27D4EB4Fu,
                      P3 = 0x165667B19E3779F9u, P4 = 0x85EBCA77C2B2AE63u;

static inline uint64_t rotl(uint64_t x, int r)
{
    return (x << r) | (x >> (64 - r));
}

static inline uint64_t load64(const unsigned char *p)
{
    uint64_t v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline uint64_t lane(uint64_t acc, uint64_t in)
{
    return rotl(acc + in * P2, 31) * P1;
}

static inline uint64_t fold(uint64_t h)
{
    h ^= h >> 33;
    h *= P2;
    h ^= h >> 29;
    h *= P3;
    return h ^ (h >> 32);
}

void pngframes_hash(const void *data, size_t n, uint64_t out[2])
{
    const unsigned char *p = data;
    uint64_t v[4] = {P1 + P2, P2, 0, (uint64_t)0 - P1};
    size_t i = 0;
    for (; i + 32 <= n; i += 32)
        for (int k = 0; k < 4; k++)
            v[k] = lane(v[k], load64(p + i + 8 * k));
    unsigned char tail[32] = {0};
    memcpy(tail, p + i, n - i);
    for (int k = 0; k < 4; k++)
        v[k] = lane(v[k], load64(tail + 8 * k) ^ (uint64_t)n);
    out[0] = fold(rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18) + n * P4);
    out[1] = fold((v[0] * P3) ^ rotl(v[1] * P4, 17) ^ rotl(v[2] * P1, 29) ^
                  rotl(v[3] * P2, 41) ^ n);
}

/* ---- the cache ---- */

struct pngframes_cache *pngframes_cache_new(int width, int height)
{
    struct pngframes_cache *c = mem_calloc(1, sizeof *c);
    pthread_mutex_init(&c->lock, NULL);
    c->width = width;
    c->height = height;
    c->nbands = pngframes_bands(height);
    c->bands = mem_calloc((size_t)c->nbands, sizeof *c->bands);
    c->next = mem_calloc((size_t)c->nbands, sizeof *c->next);
    c->refs = 1;
    return c;
}

struct pngframes_cache *pngframes_cache_hold(struct pngframes_cache *c)
{
    pthread_mutex_lock(&c->lock);
    c->refs++;
    pthread_mutex_unlock(&c->lock);
    return c;
}

void pngframes_cache_release(struct pngframes_cache *c)
{
    if (!c)
        return;
    pthread_mutex_lock(&c->lock);
    int last = --c->refs == 0;
    pthread_mutex_unlock(&c->lock);
    if (!last)
        return;
    for (int b = 0; b < c->nbands; b++)
        for (int k = 0; k < KEEP; k++)
            free(c->bands[b][k].z);
    free(c->bands);
    free(c->next);
    pthread_mutex_destroy(&c->lock);
    free(c);
}

void pngframes_cache_stats(struct pngframes_cache *c, uint64_t *hits, uint64_t *misses)
{
    pthread_mutex_lock(&c->lock);
    *hits = c->hits;
    *misses = c->misses;
    pthread_mutex_unlock(&c->lock);
}

/* ---- the file ---- */

struct out {
    unsigned char *v;
    size_t n, cap;
    int oom;
};

static void put(struct out *o, const void *p, size_t n)
{
    if (o->oom)
        return;
    if (n > o->cap - o->n) {
        size_t cap = o->cap ? o->cap : 1 << 16;
        while (n > cap - o->n)
            cap *= 2;
        unsigned char *v = realloc(o->v, cap);
        if (!v) {
            o->oom = 1;
            return;
        }
        o->v = v;
        o->cap = cap;
    }
    memcpy(o->v + o->n, p, n);
    o->n += n;
}

static void put32(struct out *o, uint32_t x)
{
    unsigned char b[4] = {(unsigned char)(x >> 24), (unsigned char)(x >> 16),
                          (unsigned char)(x >> 8), (unsigned char)x};
    put(o, b, 4);
}

/* A chunk of type `type` whose data are the last `len` bytes of o, after
 * a 4-byte gap left for the length: fill the length and append the CRC. */
static void end_chunk(struct out *o, size_t start)
{
    if (o->oom)
        return;
    size_t len = o->n - start - 8;
    unsigned char *p = o->v + start;
    p[0] = (unsigned char)(len >> 24);
    p[1] = (unsigned char)(len >> 16);
    p[2] = (unsigned char)(len >> 8);
    p[3] = (unsigned char)len;
    uLong crc = crc32(0, p + 4, (uInt)(len + 4));
    put32(o, (uint32_t)crc);
}

static size_t begin_chunk(struct out *o, const char type[4])
{
    size_t start = o->n;
    put32(o, 0);
    put(o, type, 4);
    return start;
}

/* Software as tEXt; Source as tEXt when ASCII, else uncompressed iTXt;
 * with lang (the Description's "en"), iTXt in that language. */
static void text_chunk(struct out *o, const char *key, const char *text, const char *lang)
{
    int latin = !lang && utf8_ascii(text);
    size_t at = begin_chunk(o, latin ? "tEXt" : "iTXt");
    put(o, key, strlen(key) + 1);
    if (!latin) {
        put(o, "\0\0", 2); /* not compressed, method 0 */
        put(o, lang ? lang : "", strlen(lang ? lang : "") + 1);
        put(o, "", 1);       /* no translated keyword */
    }
    put(o, text, strlen(text));
    end_chunk(o, at);
}

/* Row y (0 top) of px, as RGB into dst (w pixels). */
static void row_rgb(const struct pngwrite_pixels *px, int y, unsigned char *dst)
{
    int w = px->width, h = px->height;
    size_t stride = (size_t)w * (size_t)px->channels;
    const unsigned char *src = px->data + (size_t)(px->bottom_up ? h - 1 - y : y) * stride;
    if (px->channels == 3) {
        memcpy(dst, src, (size_t)w * 3);
        return;
    }
    for (int x = 0; x < w; x++) {
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
    }
}

/* The key of band b: its rows and the row above, which UP filters against.
 * In memory those rows are one span whichever way up the image is. */
static void band_key(const struct pngwrite_pixels *px, int b, uint64_t key[2])
{
    int y0 = b * PNGFRAMES_BAND_ROWS, y1 = y0 + PNGFRAMES_BAND_ROWS;
    if (y1 > px->height)
        y1 = px->height;
    int top = y0 > 0 ? y0 - 1 : 0;
    size_t stride = (size_t)px->width * (size_t)px->channels;
    int first = px->bottom_up ? px->height - y1 : top;
    size_t rows = (size_t)(y1 - top);
    pngframes_hash(px->data + (size_t)first * stride, rows * stride, key);
    /* The first band has no row above; the same bytes read the other way
     * up, or as RGB instead of RGBA, are other pixels. */
    key[1] ^= (uint64_t)y0 | (uint64_t)px->bottom_up << 40 | (uint64_t)px->channels << 48;
}

/* Filter and deflate band b of px into *z, *zlen; *adler of its raw bytes. */
static int band_compress(struct pngframes_cache *c, const struct pngwrite_pixels *px, int b,
                         unsigned char **zout, size_t *zlen, uint32_t *adler)
{
    int w = px->width;
    int y0 = b * PNGFRAMES_BAND_ROWS, y1 = y0 + PNGFRAMES_BAND_ROWS;
    if (y1 > px->height)
        y1 = px->height;
    size_t rowlen = (size_t)w * 3 + 1, rawlen = rowlen * (size_t)(y1 - y0);
    (void)c;
    unsigned char *raw = malloc(rawlen + 2 * (size_t)w * 3);
    if (!raw)
        return -1;
    unsigned char *prev = raw + rawlen, *cur = prev + (size_t)w * 3;
    if (y0 > 0)
        row_rgb(px, y0 - 1, prev);
    else
        memset(prev, 0, (size_t)w * 3);
    for (int y = y0; y < y1; y++) {
        unsigned char *dst = raw + (size_t)(y - y0) * rowlen;
        row_rgb(px, y, cur);
        dst[0] = 2; /* UP: mostly rows like the one above, so runs of zeros */
        for (size_t i = 0; i < (size_t)w * 3; i++)
            dst[1 + i] = (unsigned char)(cur[i] - prev[i]);
        unsigned char *t = prev;
        prev = cur;
        cur = t;
    }
    *adler = adler32_update(1, raw, rawlen);
    /* Ends on a byte with an empty stored block, as zlib's sync flush, so
     * the next band's bytes can follow it as they are. */
    unsigned char *out = malloc(deflate_rle_bound(rawlen));
    size_t len = out ? deflate_rle_encode(raw, rawlen, out) : 0;
    free(raw);
    if (!len) {
        free(out);
        return -1;
    }
    unsigned char *fit = realloc(out, len);
    *zout = fit ? fit : out;
    *zlen = len;
    return 0;
}

int pngframes_bands(int height)
{
    return height > 0 ? (height + PNGFRAMES_BAND_ROWS - 1) / PNGFRAMES_BAND_ROWS : 0;
}

void pngframes_band_keys(const struct pngwrite_pixels *px, int y0, int y1, uint64_t *keys)
{
    int nbands = pngframes_bands(px->height);
    /* Row y is in band y / ROWS, and the next band's key reads it too
     * when it is its band's last. */
    int b0 = y0 > 0 ? y0 / PNGFRAMES_BAND_ROWS : 0;
    int b1 = y1 / PNGFRAMES_BAND_ROWS;
    for (int b = b0; b <= b1 && b < nbands; b++)
        band_key(px, b, keys + 2 * b);
}

/* Band b's bytes appended to o: the cache's when it has them, else made
 * and kept. *adler gets its Adler-32. key is the band's, or NULL to
 * compute it here. */
static int band_put(struct pngframes_cache *c, const struct pngwrite_pixels *px, int b, struct out *o,
                    uint32_t *adler, const uint64_t *given)
{
    uint64_t key[2];
    if (given) {
        key[0] = given[0];
        key[1] = given[1];
    } else {
        band_key(px, b, key);
    }
    pthread_mutex_lock(&c->lock);
    for (int k = 0; k < KEEP; k++) {
        struct band *e = &c->bands[b][k];
        if (e->used && e->key[0] == key[0] && e->key[1] == key[1]) {
            put(o, e->z, e->zlen);
            *adler = e->adler;
            c->hits++;
            pthread_mutex_unlock(&c->lock);
            return 0;
        }
    }
    c->misses++;
    pthread_mutex_unlock(&c->lock);
    unsigned char *z;
    size_t zlen;
    if (band_compress(c, px, b, &z, &zlen, adler))
        return -1;
    put(o, z, zlen);
    pthread_mutex_lock(&c->lock);
    int have = 0; /* another thread may have made it meanwhile */
    for (int k = 0; k < KEEP && !have; k++)
        have = c->bands[b][k].used && c->bands[b][k].key[0] == key[0] &&
               c->bands[b][k].key[1] == key[1];
    if (!have) {
        struct band *e = &c->bands[b][c->next[b]];
        c->next[b] = (c->next[b] + 1) % KEEP;
        free(e->z);
        *e = (struct band){{key[0], key[1]}, z, zlen, *adler, 1};
        z = NULL;
    }
    pthread_mutex_unlock(&c->lock);
    free(z);
    return 0;
}

static int encode(struct pngframes_cache *c, const struct pngwrite_pixels *px,
                  const struct pngwrite_meta *m, const uint64_t *keys, struct out *o,
                  struct ap_err *err)
{
    if (px->width != c->width || px->height != c->height)
        return err_fail(err, "internal: a %dx%d frame for a cache of %dx%d", px->width,
                       px->height, c->width, c->height);
    static const unsigned char sig[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    put(o, sig, 8);
    size_t at = begin_chunk(o, "IHDR");
    put32(o, (uint32_t)px->width);
    put32(o, (uint32_t)px->height);
    put(o, "\x08\x02\x00\x00\x00", 5); /* 8-bit RGB, deflate, adaptive filters, no interlace */
    end_chunk(o, at);
    at = begin_chunk(o, "pHYs");
    uint32_t ppm = (uint32_t)lround(m->dpi / 0.0254);
    put32(o, ppm);
    put32(o, ppm);
    put(o, "\x01", 1); /* per metre */
    end_chunk(o, at);
    text_chunk(o, "Software", m->software, NULL);
    text_chunk(o, "Source", m->source, NULL);
    if (m->description)
        text_chunk(o, "Description", m->description, "en");
    at = begin_chunk(o, "IDAT");
    put(o, "\x78\x01", 2); /* deflate, 32 KiB window, fastest; 0x7801 % 31 == 0 */
    uLong adler = adler32(0, NULL, 0);
    size_t rowlen = (size_t)px->width * 3 + 1;
    for (int b = 0; b < c->nbands; b++) {
        uint32_t a;
        if (band_put(c, px, b, o, &a, keys ? keys + 2 * b : NULL))
            return err_fail(err, "out of memory");
        int rows = b == c->nbands - 1 ? px->height - b * PNGFRAMES_BAND_ROWS : PNGFRAMES_BAND_ROWS;
        adler = adler32_combine(adler, a, (z_off_t)(rowlen * (size_t)rows));
    }
    put(o, "\x03\x00", 2); /* the last block: empty, fixed codes, final */
    put32(o, (uint32_t)adler);
    end_chunk(o, at);
    at = begin_chunk(o, "IEND");
    end_chunk(o, at);
    if (o->oom)
        return err_fail(err, "out of memory");
    return 0;
}

int pngframes_encode_mem(struct pngframes_cache *c, const struct pngwrite_pixels *px,
                    const struct pngwrite_meta *meta, unsigned char **data, size_t *size,
                    struct ap_err *err)
{
    struct out o = {0};
    if (encode(c, px, meta, NULL, &o, err)) {
        free(o.v);
        return -1;
    }
    *data = o.v;
    *size = o.n;
    return 0;
}

int pngframes_write(struct pngframes_cache *c, int dirfd, const char *rel, const char *shown,
               const struct pngwrite_pixels *px, const struct pngwrite_meta *meta,
               struct ap_err *err)
{
    return pngframes_write_keyed(c, dirfd, rel, shown, px, meta, NULL, err);
}

int pngframes_write_keyed(struct pngframes_cache *c, int dirfd, const char *rel,
                          const char *shown, const struct pngwrite_pixels *px,
                          const struct pngwrite_meta *meta, const uint64_t *keys,
                          struct ap_err *err)
{
    struct out o = {0};
    struct ap_err e;
    if (encode(c, px, meta, keys, &o, &e)) {
        free(o.v);
        return err_fail(err, "%s: %s", shown, e.msg);
    }
    int fd = fs_create(dirfd, rel);
    if (fd < 0) {
        free(o.v);
        return err_fail(err, "%s: cannot create: %s", shown, strerror(errno));
    }
    size_t done = 0;
    while (done < o.n) {
        ssize_t k = write(fd, o.v + done, o.n - done);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            int saved = k < 0 ? errno : ENOSPC;
            close(fd);
            unlinkat(dirfd, rel, 0);
            free(o.v);
            return err_fail(err, "%s: cannot write: %s", shown, strerror(saved));
        }
        done += (size_t)k;
    }
    free(o.v);
    if (close(fd) != 0) {
        int saved = errno;
        unlinkat(dirfd, rel, 0);
        return err_fail(err, "%s: cannot write: %s", shown, strerror(saved));
    }
    return 0;
}
