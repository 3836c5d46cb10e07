/* The animation frames' PNG encoder (src/png/pngframes.c) against libpng.
 *
 *   1. Every frame of a sequence through one warm cache (small rectangles
 *      changing, rows changing either side of a band edge, the first and
 *      last bands, identical frames, noise, flat images; heights 1 .. 1000
 *      that are and are not multiples of 16, widths 1 .. 4000; RGBA bottom
 *      up and RGB top down) decodes, with libpng and with an independent
 *      chunk walk + inflate + unfilter here, to exactly its pixels, as
 *      pngwrite_encode_mem's file does; the chunks other than IDAT are the
 *      same as libpng's file's.
 *   2. Determinism: a frame's bytes from a warm cache equal a fresh
 *      cache's, also when 2 threads share one cache and encode the frames
 *      in opposite orders; pngframes_write writes those bytes.
 *   3. pngcheck -q accepts a written frame (skipped without pngcheck).
 *   4. pngframes_hash: one flipped bit anywhere changes it (lengths 0..100),
 *      bytes past n are not read into it, and length counts.
 */
#include <fcntl.h>
#include <png.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "png/pngframes.h"
#include "png/pngwrite.h"

/* ---- a deterministic generator (splitmix64) ---- */

static uint64_t rng_state = 0x1234567;

static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* ---- images in memory ---- */

struct img {
    int w, h, ch, bottom_up;
    unsigned char *v; /* w * h * ch, in memory order */
};

static struct img img_new(int w, int h, int ch, int bottom_up)
{
    struct img m = {w, h, ch, bottom_up, calloc((size_t)w * h * ch, 1)};
    return m;
}

static struct img img_copy(const struct img *a)
{
    struct img m = *a;
    m.v = malloc((size_t)a->w * a->h * a->ch);
    memcpy(m.v, a->v, (size_t)a->w * a->h * a->ch);
    return m;
}

/* Pixel (x, y), y from the image's top, whichever way memory runs. */
static unsigned char *at(const struct img *m, int x, int y)
{
    int row = m->bottom_up ? m->h - 1 - y : y;
    return m->v + ((size_t)row * m->w + x) * m->ch;
}

static void fill_rect(struct img *m, int x0, int y0, int x1, int y1, unsigned char r,
                      unsigned char g, unsigned char b)
{
    for (int y = y0 < 0 ? 0 : y0; y < y1 && y < m->h; y++)
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < m->w; x++) {
            unsigned char *p = at(m, x, y);
            p[0] = r;
            p[1] = g;
            p[2] = b;
            if (m->ch == 4)
                p[3] = (unsigned char)rnd(); /* alpha is dropped: any value */
        }
}

/* A plot-like background: white, a grid, a gradient band. */
static void paint_background(struct img *m)
{
    fill_rect(m, 0, 0, m->w, m->h, 255, 255, 255);
    for (int y = 0; y < m->h; y++)
        for (int x = 0; x < m->w; x++) {
            unsigned char *p = at(m, x, y);
            if (x % 37 == 0 || y % 23 == 0)
                p[0] = p[1] = p[2] = 200;
            if (y > m->h / 3 && y < m->h / 2) {
                p[0] = (unsigned char)(x * 7);
                p[1] = (unsigned char)(y * 3);
            }
        }
}

static void paint_noise(struct img *m)
{
    size_t n = (size_t)m->w * m->h * m->ch;
    for (size_t i = 0; i < n; i++)
        m->v[i] = (unsigned char)(rnd() >> 17);
}

/* The image's RGB, rows top first. */
static unsigned char *rgb_of(const struct img *m)
{
    unsigned char *o = malloc((size_t)m->w * m->h * 3 + 1);
    for (int y = 0; y < m->h; y++)
        for (int x = 0; x < m->w; x++)
            memcpy(o + ((size_t)y * m->w + x) * 3, at(m, x, y), 3);
    return o;
}

static struct pngwrite_pixels pixels_of(const struct img *m)
{
    struct pngwrite_pixels px = {m->v, m->w, m->h, m->ch, m->bottom_up};
    return px;
}

static const struct pngwrite_meta META = {100, "apogee test", "tests/scenes/x.ini [animation a]",
                                        2, NULL};
static const struct pngwrite_meta META_UTF8 = {72, "apogee test", "sc\xc3\xa8ne.ini [animation b]",
                                             1, NULL};

/* ---- decoding ---- */

/* libpng's decoding of a PNG in memory to RGB, or NULL. */
static unsigned char *libpng_decode(const unsigned char *data, size_t size, int *w, int *h)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&im, data, size))
        return NULL;
    im.format = PNG_FORMAT_RGB;
    unsigned char *o = malloc(PNG_IMAGE_SIZE(im) + 1);
    if (!png_image_finish_read(&im, NULL, o, 0, NULL)) {
        free(o);
        return NULL;
    }
    *w = (int)im.width;
    *h = (int)im.height;
    return o;
}

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The file's chunks other than IDAT, concatenated (type + data), into
 * *meta (malloc'd), and the IDAT data joined into *idat. Checks the
 * signature, every CRC, IHDR first and IEND last with nothing after.
 * Returns 0, or -1 with a reason in why. */
static int walk_chunks(const unsigned char *d, size_t n, unsigned char **meta, size_t *nmeta,
                       unsigned char **idat, size_t *nidat, int *idat_chunks, const char **why)
{
    static const unsigned char sig[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    *meta = malloc(n);
    *idat = malloc(n);
    *nmeta = *nidat = 0;
    *idat_chunks = 0;
    if (n < 8 || memcmp(d, sig, 8)) {
        *why = "signature";
        return -1;
    }
    size_t p = 8;
    int first = 1, ended = 0;
    while (p < n) {
        if (ended) {
            *why = "bytes after IEND";
            return -1;
        }
        if (n - p < 12) {
            *why = "truncated chunk";
            return -1;
        }
        uint32_t len = be32(d + p);
        if (len > n - p - 12) {
            *why = "chunk length past the end";
            return -1;
        }
        const unsigned char *type = d + p + 4;
        uint32_t crc = (uint32_t)crc32(0, type, len + 4);
        if (crc != be32(d + p + 8 + len)) {
            *why = "bad CRC";
            return -1;
        }
        if (first && memcmp(type, "IHDR", 4)) {
            *why = "IHDR not first";
            return -1;
        }
        first = 0;
        if (!memcmp(type, "IDAT", 4)) {
            memcpy(*idat + *nidat, d + p + 8, len);
            *nidat += len;
            ++*idat_chunks;
        } else {
            memcpy(*meta + *nmeta, type, len + 4);
            *nmeta += len + 4;
        }
        if (!memcmp(type, "IEND", 4))
            ended = 1;
        p += 12 + len;
    }
    if (!ended) {
        *why = "no IEND";
        return -1;
    }
    return 0;
}

/* An independent decoding: inflate the zlib stream (it must end exactly at
 * the end of the IDAT data, with a right Adler-32) and undo the filters of
 * an 8-bit RGB image of w x h. Returns the RGB, or NULL with why. */
static unsigned char *own_decode(const unsigned char *d, size_t n, int w, int h,
                                 const char **why)
{
    unsigned char *meta, *idat;
    size_t nmeta, nidat;
    int chunks;
    unsigned char *out = NULL;
    if (walk_chunks(d, n, &meta, &nmeta, &idat, &nidat, &chunks, why))
        goto done;
    if ((int)be32(meta + 4) != w || (int)be32(meta + 8) != h || meta[12] != 8 ||
        meta[13] != 2 || meta[14] || meta[15] || meta[16]) {
        *why = "IHDR";
        goto done;
    }
    size_t rowlen = (size_t)w * 3 + 1, rawlen = rowlen * (size_t)h;
    unsigned char *raw = malloc(rawlen + 1);
    z_stream z;
    memset(&z, 0, sizeof z);
    inflateInit(&z);
    z.next_in = idat;
    z.avail_in = (uInt)nidat;
    z.next_out = raw;
    z.avail_out = (uInt)rawlen + 1; /* one byte more: a stream that is too long shows */
    int rc = inflate(&z, Z_FINISH);
    size_t got = rawlen + 1 - z.avail_out;
    inflateEnd(&z);
    if (rc != Z_STREAM_END || got != rawlen || z.avail_in != 0) {
        *why = rc != Z_STREAM_END ? "zlib stream does not end right (or bad Adler-32)"
               : got != rawlen    ? "wrong length of filtered data"
                                  : "bytes after the zlib stream";
        free(raw);
        goto done;
    }
    out = malloc((size_t)w * h * 3 + 1);
    for (int y = 0; y < h; y++) {
        const unsigned char *s = raw + (size_t)y * rowlen;
        unsigned char *o = out + (size_t)y * w * 3;
        const unsigned char *up = y ? o - (size_t)w * 3 : NULL;
        for (int i = 0; i < w * 3; i++) {
            int a = i >= 3 ? o[i - 3] : 0, b = up ? up[i] : 0, c = up && i >= 3 ? up[i - 3] : 0;
            int v = s[1 + i], pred;
            switch (s[0]) {
            case 0: pred = 0; break;
            case 1: pred = a; break;
            case 2: pred = b; break;
            case 3: pred = (a + b) / 2; break;
            case 4: {
                int pa = abs(b - c), pb = abs(a - c), pc = abs(a + b - 2 * c);
                pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
                break;
            }
            default:
                *why = "bad filter type";
                free(out);
                out = NULL;
                free(raw);
                goto done;
            }
            o[i] = (unsigned char)(v + pred);
        }
    }
    free(raw);
done:
    free(meta);
    free(idat);
    return out;
}

/* Whether a and b's chunks other than IDAT are the same (type and data). */
static int same_meta(const unsigned char *a, size_t na, const unsigned char *b, size_t nb)
{
    unsigned char *ma = NULL, *ia = NULL, *mb = NULL, *ib = NULL;
    size_t nma = 0, nia, nmb = 0, nib;
    int ca, cb;
    const char *why;
    int ok = !walk_chunks(a, na, &ma, &nma, &ia, &nia, &ca, &why) &&
             !walk_chunks(b, nb, &mb, &nmb, &ib, &nib, &cb, &why) && nma == nmb &&
             !memcmp(ma, mb, nma);
    free(ma);
    free(ia);
    free(mb);
    free(ib);
    return ok;
}

static int idat_count(const unsigned char *a, size_t na)
{
    unsigned char *m, *i;
    size_t nm, ni;
    int c = -1;
    const char *why;
    if (walk_chunks(a, na, &m, &nm, &i, &ni, &c, &why))
        c = -1;
    free(m);
    free(i);
    return c;
}

/* ---- the frame check ---- */

static int frames_checked;

/* Encode m with the warm cache, with a fresh one and with libpng; require
 * the decodings to be m's pixels and the two pngf files equal. */
static void check_frame(struct pngframes_cache *warm, const struct img *m,
                        const struct pngwrite_meta *meta, const char *what, int k)
{
    struct pngwrite_pixels px = pixels_of(m);
    struct ap_err err;
    unsigned char *a = NULL, *b = NULL, *ref = NULL;
    size_t na = 0, nb = 0, nref = 0;
    int ra = pngframes_encode_mem(warm, &px, meta, &a, &na, &err);
    CHECK(ra == 0, "%s frame %d: pngframes_encode_mem failed: %s", what, k, err.msg);
    struct pngframes_cache *fresh = pngframes_cache_new(m->w, m->h);
    int rb = pngframes_encode_mem(fresh, &px, meta, &b, &nb, &err);
    pngframes_cache_release(fresh);
    CHECK(rb == 0, "%s frame %d: pngframes_encode_mem (fresh cache) failed", what, k);
    int rr = pngwrite_encode_mem(&px, meta, &ref, &nref, &err);
    CHECK(rr == 0, "%s frame %d: pngwrite_encode_mem failed: %s", what, k, err.msg);
    if (ra || rb || rr)
        goto out;
    frames_checked++;
    CHECK(na == nb && !memcmp(a, b, na),
          "%s frame %d (%dx%d): warm and fresh caches give different bytes (%zu, %zu)", what,
          k, m->w, m->h, na, nb);
    unsigned char *want = rgb_of(m);
    size_t nbytes = (size_t)m->w * m->h * 3;
    int w, h;
    unsigned char *da = libpng_decode(a, na, &w, &h);
    CHECK(da && w == m->w && h == m->h && !memcmp(da, want, nbytes),
          "%s frame %d (%dx%d, %d ch, %s): libpng decodes pngf's file %s", what, k, m->w,
          m->h, m->ch, m->bottom_up ? "bottom up" : "top down",
          da ? "to other pixels" : "not at all");
    unsigned char *dr = libpng_decode(ref, nref, &w, &h);
    CHECK(dr && !memcmp(dr, want, nbytes), "%s frame %d: libpng's own file decodes wrong", what,
          k);
    const char *why = "";
    unsigned char *own = own_decode(a, na, m->w, m->h, &why);
    CHECK(own && !memcmp(own, want, nbytes), "%s frame %d (%dx%d): pngf's file: %s", what, k,
          m->w, m->h, own ? "other pixels (own inflate + unfilter)" : why);
    CHECK(idat_count(a, na) == 1, "%s frame %d: %d IDAT chunks, want 1", what, k,
          idat_count(a, na));
    CHECK(same_meta(a, na, ref, nref),
          "%s frame %d: chunks other than IDAT differ from libpng's file", what, k);
    free(want);
    free(da);
    free(dr);
    free(own);
out:
    free(a);
    free(b);
    free(ref);
}

/* A sequence of frames of w x h through one cache: what an animation's
 * frames do to bands, and what it never does. */
static void check_sequence(int w, int h, int ch, int bottom_up, const struct pngwrite_meta *meta)
{
    char what[64];
    snprintf(what, sizeof what, "%dx%d %s %s", w, h, ch == 4 ? "RGBA" : "RGB",
             bottom_up ? "bottom-up" : "top-down");
    struct pngframes_cache *c = pngframes_cache_new(w, h);
    struct img m = img_new(w, h, ch, bottom_up);
    paint_background(&m);
    int k = 0;
    check_frame(c, &m, meta, what, k++);
    check_frame(c, &m, meta, what, k++); /* identical: all bands found */
    /* A moving ball: small rectangles. */
    for (int i = 0; i < 6; i++) {
        int x = (int)(rnd() % (unsigned)w), y = (int)(rnd() % (unsigned)h);
        fill_rect(&m, x, y, x + 1 + (int)(rnd() % 9), y + 1 + (int)(rnd() % 9), 0, 114, 178);
        check_frame(c, &m, meta, what, k++);
    }
    /* One row either side of each band edge (15 | 16, 31 | 32 ...), and the
     * row just below one (the next band's row above). */
    for (int e = 16; e <= h && e <= 16 * 4; e += 16) {
        fill_rect(&m, 0, e - 1, w, e, 213, 94, 0);
        check_frame(c, &m, meta, what, k++);
        fill_rect(&m, 0, e, w, e + 1, 0, 158, 115);
        check_frame(c, &m, meta, what, k++);
    }
    /* The first row, the last row, the last band, one pixel. */
    fill_rect(&m, 0, 0, w, 1, 1, 2, 3);
    check_frame(c, &m, meta, what, k++);
    fill_rect(&m, 0, h - 1, w, h, 4, 5, 6);
    check_frame(c, &m, meta, what, k++);
    fill_rect(&m, w / 2, h - 1, w / 2 + 1, h, 250, 0, 0);
    check_frame(c, &m, meta, what, k++);
    /* Back to an earlier picture (the cache still may hold its bands),
     * then a one-bit change of one pixel in the middle band. */
    struct img keep = img_copy(&m);
    fill_rect(&m, 0, h / 2, w, h / 2 + 1, 9, 9, 9);
    check_frame(c, &m, meta, what, k++);
    memcpy(m.v, keep.v, (size_t)w * h * ch);
    check_frame(c, &m, meta, what, k++);
    at(&m, w - 1, h / 2)[2] ^= 1;
    check_frame(c, &m, meta, what, k++);
    /* Incompressible, flat (white, black), then noise again. */
    paint_noise(&m);
    check_frame(c, &m, meta, what, k++);
    fill_rect(&m, 0, 0, w, h, 255, 255, 255);
    check_frame(c, &m, meta, what, k++);
    fill_rect(&m, 0, 0, w, h, 0, 0, 0);
    check_frame(c, &m, meta, what, k++);
    paint_noise(&m);
    check_frame(c, &m, meta, what, k++);
    uint64_t hits, misses;
    pngframes_cache_stats(c, &hits, &misses);
    int nb = (h + PNGFRAMES_BAND_ROWS - 1) / PNGFRAMES_BAND_ROWS;
    /* Frame 1 repeats frame 0, so at least its bands are found. */
    CHECK(hits >= (uint64_t)nb, "%s: %llu cache hits, want at least %d", what,
          (unsigned long long)hits, nb);
    CHECK(hits + misses == (uint64_t)nb * (uint64_t)k, "%s: hits + misses = %llu, want %d", what,
          (unsigned long long)(hits + misses), nb * k);
    free(keep.v);
    free(m.v);
    pngframes_cache_release(c);
}

/* ---- two threads sharing one cache ---- */

#define NT_FRAMES 24

struct thread_job {
    struct pngframes_cache *cache;
    struct img *frames;
    unsigned char **ref;
    size_t *nref;
    int reverse, bad;
};

static void *thread_main(void *arg)
{
    struct thread_job *j = arg;
    for (int pass = 0; pass < 3; pass++)
        for (int i = 0; i < NT_FRAMES; i++) {
            int f = j->reverse ? NT_FRAMES - 1 - i : (i * 7 + pass) % NT_FRAMES;
            struct pngwrite_pixels px = pixels_of(&j->frames[f]);
            unsigned char *d;
            size_t n;
            struct ap_err err;
            if (pngframes_encode_mem(j->cache, &px, &META, &d, &n, &err)) {
                j->bad++;
                continue;
            }
            if (n != j->nref[f] || memcmp(d, j->ref[f], n))
                j->bad++;
            free(d);
        }
    return NULL;
}

static void check_threads(void)
{
    int w = 300, h = 200;
    struct img frames[NT_FRAMES];
    unsigned char *ref[NT_FRAMES];
    size_t nref[NT_FRAMES];
    struct img m = img_new(w, h, 4, 1);
    paint_background(&m);
    for (int f = 0; f < NT_FRAMES; f++) {
        /* A ball moving down the picture over band edges, a clock. */
        fill_rect(&m, 5 + 10 * f, 8 * f, 15 + 10 * f, 8 * f + 10, 0, 114, 178);
        fill_rect(&m, 2, 2, 40, 14, (unsigned char)(f * 10), 0, 0);
        frames[f] = img_copy(&m);
        struct pngframes_cache *fresh = pngframes_cache_new(w, h);
        struct pngwrite_pixels px = pixels_of(&frames[f]);
        struct ap_err err;
        if (pngframes_encode_mem(fresh, &px, &META, &ref[f], &nref[f], &err))
            ref[f] = NULL, nref[f] = 0;
        pngframes_cache_release(fresh);
    }
    struct pngframes_cache *c = pngframes_cache_new(w, h);
    struct thread_job j[2] = {{pngframes_cache_hold(c), frames, ref, nref, 0, 0},
                              {pngframes_cache_hold(c), frames, ref, nref, 1, 0}};
    pngframes_cache_release(c); /* the threads hold it now */
    pthread_t t[2];
    for (int i = 0; i < 2; i++)
        pthread_create(&t[i], NULL, thread_main, &j[i]);
    for (int i = 0; i < 2; i++) {
        pthread_join(t[i], NULL);
        CHECK(j[i].bad == 0, "thread %d (%s order): %d frames differ from a fresh cache's", i,
              j[i].reverse ? "reverse" : "shuffled", j[i].bad);
    }
    for (int i = 0; i < 2; i++)
        pngframes_cache_release(j[i].cache);
    for (int f = 0; f < NT_FRAMES; f++) {
        free(frames[f].v);
        free(ref[f]);
    }
    free(m.v);
}

/* ---- a written frame: pngframes_write's bytes, pngcheck ---- */

static unsigned char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *v = malloc((size_t)len + 1);
    *n = fread(v, 1, (size_t)len, f);
    fclose(f);
    return v;
}

static void check_write(void)
{
    char dir[] = "/tmp/apogee-pngf-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0, "mkdtemp");
        return;
    }
    int dfd = open(dir, O_RDONLY | O_DIRECTORY);
    int have_pngcheck = system("command -v pngcheck >/dev/null 2>&1") == 0;
    if (!have_pngcheck)
        printf("png-frames: pngcheck not installed: its checks skipped\n");
    static const int sizes[][2] = {{640, 400}, {1, 1}, {17, 33}, {1600, 1000}};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        int w = sizes[s][0], h = sizes[s][1];
        struct pngframes_cache *c = pngframes_cache_new(w, h);
        struct img m = img_new(w, h, 4, 1);
        paint_background(&m);
        for (int f = 0; f < 3; f++) {
            fill_rect(&m, 10 * f, 10 * f, 10 * f + 8, 10 * f + 8, 0, 114, 178);
            const struct pngwrite_meta *meta = f == 2 ? &META_UTF8 : &META;
            char rel[64], path[256];
            snprintf(rel, sizeof rel, "frame_%zu_%d.png", s, f);
            snprintf(path, sizeof path, "%s/%s", dir, rel);
            struct pngwrite_pixels px = pixels_of(&m);
            struct ap_err err;
            int rc = pngframes_write(c, dfd, rel, rel, &px, meta, &err);
            CHECK(rc == 0, "pngframes_write %s: %s", rel, err.msg);
            unsigned char *mem;
            size_t nmem, nfile = 0;
            struct pngframes_cache *fresh = pngframes_cache_new(w, h);
            int rm = pngframes_encode_mem(fresh, &px, meta, &mem, &nmem, &err);
            pngframes_cache_release(fresh);
            unsigned char *file = read_all(path, &nfile);
            CHECK(rm == 0 && file && nfile == nmem && !memcmp(file, mem, nmem),
                  "%s: pngframes_write's bytes are not pngframes_encode_mem's", rel);
            /* An existing file is not overwritten. */
            CHECK(pngframes_write(c, dfd, rel, rel, &px, meta, &err) != 0,
                  "pngframes_write over an existing %s succeeded", rel);
            if (have_pngcheck) {
                char cmd[512];
                snprintf(cmd, sizeof cmd, "pngcheck -q '%s' >&2", path);
                CHECK(system(cmd) == 0, "pngcheck -q rejects %s", path);
            }
            free(file);
            if (!rm)
                free(mem);
            unlinkat(dfd, rel, 0);
        }
        free(m.v);
        pngframes_cache_release(c);
    }
    close(dfd);
    rmdir(dir);
}

/* A cache is for one size: another size is an error, not a bad file. */
static void check_wrong_size(void)
{
    struct pngframes_cache *c = pngframes_cache_new(32, 32);
    struct img m = img_new(32, 31, 3, 0);
    struct pngwrite_pixels px = pixels_of(&m);
    unsigned char *d = NULL;
    size_t n;
    struct ap_err err;
    CHECK(pngframes_encode_mem(c, &px, &META, &d, &n, &err) != 0,
          "a 32x31 frame through a 32x32 cache was encoded");
    free(m.v);
    pngframes_cache_release(c);
}

/* One cache fed the same bytes in memory as a top-down and as a bottom-up
 * frame: different pictures, so neither may get the other's bands. With a
 * height of 32 b + 15 band b's memory span is the same in both. */
static void check_orientations(void)
{
    int w = 20, h = 47;
    struct img a = img_new(w, h, 4, 0);
    paint_noise(&a);
    struct img b = a;
    b.bottom_up = 1; /* the same memory, the picture upside down */
    struct pngframes_cache *c = pngframes_cache_new(w, h);
    check_frame(c, &a, &META, "47-row top-down then the same memory bottom-up", 0);
    check_frame(c, &b, &META, "47-row top-down then the same memory bottom-up", 1);
    pngframes_cache_release(c);
    free(a.v);
}

/* ---- the hash ---- */

static int same_hash(const uint64_t a[2], const uint64_t b[2])
{
    return a[0] == b[0] && a[1] == b[1];
}

static void check_hash(void)
{
    unsigned char buf[160], buf2[160];
    uint64_t base[2], h[2];
    int collisions = 0, bits = 0;
    for (size_t n = 0; n <= 100; n++) {
        for (size_t i = 0; i < sizeof buf; i++)
            buf[i] = (unsigned char)rnd();
        pngframes_hash(buf, n, base);
        /* Bytes past n are not part of it. */
        memcpy(buf2, buf, sizeof buf);
        for (size_t i = n; i < sizeof buf2; i++)
            buf2[i] ^= 0xA5;
        pngframes_hash(buf2, n, h);
        CHECK(same_hash(base, h), "pngframes_hash of %zu bytes depends on the bytes after them", n);
        /* Deterministic. */
        pngframes_hash(buf, n, h);
        CHECK(same_hash(base, h), "pngframes_hash of %zu bytes differs between calls", n);
        for (size_t i = 0; i < n; i++)
            for (int bit = 0; bit < 8; bit++) {
                buf[i] ^= (unsigned char)(1u << bit);
                pngframes_hash(buf, n, h);
                buf[i] ^= (unsigned char)(1u << bit);
                bits++;
                /* Both halves must change: band_key xors y0 into the
                 * second, so the first alone would not tell bands apart. */
                if (h[0] == base[0] || h[1] == base[1])
                    collisions++;
            }
    }
    CHECK(collisions == 0, "pngframes_hash: %d of %d one-bit flips leave a half of it unchanged",
          collisions, bits);
    /* Zeros of every length 0..100, and all-0xFF: all different. */
    uint64_t seen[202][2];
    int dup = 0;
    memset(buf, 0, sizeof buf);
    for (int n = 0; n <= 100; n++)
        pngframes_hash(buf, (size_t)n, seen[n]);
    memset(buf, 0xFF, sizeof buf);
    for (int n = 0; n <= 100; n++)
        pngframes_hash(buf, (size_t)n, seen[101 + n]);
    for (int i = 0; i < 202; i++)
        for (int j = i + 1; j < 202; j++)
            if (i != 101 && j != 101 && same_hash(seen[i], seen[j])) /* n = 0 twice */
                dup++;
    CHECK(dup == 0, "pngframes_hash: %d equal hashes among runs of 0s and 1s of lengths 0..100", dup);
    CHECK(same_hash(seen[0], seen[101]), "pngframes_hash of 0 bytes depends on the pointer's bytes");
    /* Bands-sized input: a one-bit flip at many positions in a 17-row
     * band of a 1600-pixel RGBA frame. */
    size_t big = 17 * 1600 * 4;
    unsigned char *v = malloc(big);
    for (size_t i = 0; i < big; i++)
        v[i] = (unsigned char)(i % 251 ? 255 : 0);
    pngframes_hash(v, big, base);
    int bad = 0;
    for (size_t i = 0; i < big; i += 997) {
        v[i] ^= 0x80;
        pngframes_hash(v, big, h);
        v[i] ^= 0x80;
        bad += same_hash(base, h);
    }
    CHECK(bad == 0, "pngframes_hash of a band: %d one-bit flips not seen", bad);
    /* Swapping two 8-byte words of one lane or of two lanes changes it. */
    unsigned char s[64];
    for (int i = 0; i < 64; i++)
        s[i] = (unsigned char)i;
    pngframes_hash(s, 64, base);
    unsigned char t[64];
    memcpy(t, s, 64);
    memcpy(t, s + 32, 8);
    memcpy(t + 32, s, 8);
    pngframes_hash(t, 64, h);
    CHECK(!same_hash(base, h), "pngframes_hash: swapping words 0 and 4 (one lane) is not seen");
    memcpy(t, s, 64);
    memcpy(t, s + 8, 8);
    memcpy(t + 8, s, 8);
    pngframes_hash(t, 64, h);
    CHECK(!same_hash(base, h), "pngframes_hash: swapping words 0 and 1 (two lanes) is not seen");
    free(v);
}

int main(void)
{
    check_hash();
    /* Heights around the band size, widths 1 .. 4000. */
    static const int sizes[][2] = {{1, 1},    {1, 16},    {16, 1},   {7, 15},   {33, 17},
                                   {64, 32},  {100, 47},  {5, 64},   {640, 400}, {123, 1000},
                                   {4000, 17}, {4000, 3}, {1600, 1000}};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        check_sequence(sizes[s][0], sizes[s][1], 4, 1, &META);
        check_sequence(sizes[s][0], sizes[s][1], 3, 0, s % 2 ? &META_UTF8 : &META);
    }
    check_threads();
    check_write();
    check_wrong_size();
    check_orientations();
    printf("png-frames: %d frames compared with libpng\n", frames_checked);
    return check_report("png-frames");
}
