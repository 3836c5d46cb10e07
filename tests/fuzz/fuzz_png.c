/* libFuzzer harness: pngwrite_file round trip. Each input picks an image
 * (size, RGB or RGBA, top-down or bottom-up rows, dpi, zlib level, a Source
 * text) and its pixels; the harness encodes it into a private temp folder,
 * decodes the file back with libpng's classic API and abort()s unless the
 * decode succeeds without a warning, IHDR is 8-bit RGB of the same size,
 * every pixel equals the input's RGB, pHYs is lround(dpi / 0.0254) per metre
 * and the text chunks read back as given: Software and Source, Source as
 * tEXt when it is ASCII and iTXt otherwise. It also checks
 * utf8_sanitize, which the pipeline applies to every Source.
 *
 * Input layout (short inputs read as zeros past their end):
 *   0     width - 1              (1..256)
 *   1     bits 0-5 height - 1 (1..64), bit 6 RGBA, bit 7 bottom_up
 *   2     zlib level: 1 + byte % 9
 *   3-5   dpi: 10 + u24 (little-endian) * 2390 / 0xffffff (the scene's 10..2400)
 *   6-7   Source length: u16 (little-endian) % 1200; the text stops at a NUL
 *   8..   the Source bytes, then the pixel bytes, repeated to fill the
 *         image (zeros when there are none)
 *
 *   meson setup build-fuzz -Dfuzz=true && ninja -C build-fuzz
 *   build-fuzz/tests/fuzz/fuzz_png -max_total_time=60 tests/fuzz/corpus/png
 */
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/utf8.h"
#include "png/pngwrite.h"

#define HEADER 8
#define MAX_SOURCE 1200
#define SOFTWARE "apogee fuzz_png"
#define FILE_NAME "f.png"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[] = "/tmp/apogee-fuzz-png-XXXXXX";
static int dirfd_ = -1;

static void cleanup(void)
{
    if (dirfd_ >= 0) {
        unlinkat(dirfd_, FILE_NAME, 0);
        close(dirfd_);
        rmdir(dir);
    }
}

static void fail(const char *what)
{
    fprintf(stderr, "fuzz_png: %s\n", what);
    abort();
}

static void on_read_error(png_structp png, png_const_charp msg)
{
    fprintf(stderr, "fuzz_png: libpng read error: %s\n", msg);
    png_longjmp(png, 1);
}

static void on_read_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    /* A file pngwrite_file made must read back clean. */
    fprintf(stderr, "fuzz_png: libpng read warning: %s\n", msg);
    abort();
}

/* What the decoder found, filled by decode(). */
struct decoded {
    png_uint_32 w, h;
    int depth, color, interlace;
    int phys;
    png_uint_32 xppm, yppm;
    int unit;
    int has_time;
    int ntext;
    int software_ok, source_ok, source_compression;
    int trailing; /* bytes after IEND */
};

/* The setjmp is alone in this function: rows and out are the caller's, so
 * nothing local is live across a longjmp. */
static int decode(FILE *f, unsigned char *rgb, const char *source, struct decoded *d)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, on_read_error,
                                             on_read_warning);
    if (!png)
        return -1;
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    png_set_benign_errors(png, 0); /* benign errors are errors here */
    png_init_io(png, f);
    png_read_info(png, info);
    d->w = png_get_image_width(png, info);
    d->h = png_get_image_height(png, info);
    d->depth = png_get_bit_depth(png, info);
    d->color = png_get_color_type(png, info);
    d->interlace = png_get_interlace_type(png, info);
    if (d->depth != 8 || d->color != PNG_COLOR_TYPE_RGB || d->interlace != PNG_INTERLACE_NONE ||
        png_get_rowbytes(png, info) != (size_t)d->w * 3) {
        png_destroy_read_struct(&png, &info, NULL);
        return 0; /* the caller reports it */
    }
    for (png_uint_32 y = 0; y < d->h; y++)
        png_read_row(png, rgb + (size_t)y * d->w * 3, NULL);
    png_read_end(png, info);
    d->phys = png_get_pHYs(png, info, &d->xppm, &d->yppm, &d->unit) != 0;
    d->has_time = png_get_valid(png, info, PNG_INFO_tIME) != 0;
    png_textp text;
    d->ntext = png_get_text(png, info, &text, NULL);
    for (int i = 0; i < d->ntext; i++) {
        if (strcmp(text[i].key, "Software") == 0)
            d->software_ok = text[i].compression == PNG_TEXT_COMPRESSION_NONE &&
                             strcmp(text[i].text, SOFTWARE) == 0;
        if (strcmp(text[i].key, "Source") == 0) {
            d->source_compression = text[i].compression;
            d->source_ok = strcmp(text[i].text, source) == 0;
        }
    }
    d->trailing = getc(f) != EOF;
    png_destroy_read_struct(&png, &info, NULL);
    return 0;
}

static void check_sanitize(const char *s)
{
    char *clean = utf8_sanitize(s);
    if (!utf8_valid(clean))
        fail("utf8_sanitize returned invalid UTF-8");
    if (utf8_valid(s) && strcmp(clean, s) != 0)
        fail("utf8_sanitize changed valid UTF-8");
    if (utf8_ascii(s) && !utf8_valid(s))
        fail("ASCII text is not valid UTF-8");
    free(clean);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (dirfd_ < 0) {
        if (!mkdtemp(dir) || (dirfd_ = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0)
            fail("cannot make a temp folder");
        atexit(cleanup);
    }
    uint8_t h[HEADER] = {0};
    memcpy(h, data, size < HEADER ? size : HEADER);
    size_t off = size < HEADER ? size : HEADER;

    int width = 1 + h[0];
    int height = 1 + (h[1] & 63);
    int channels = h[1] & 64 ? 4 : 3;
    int bottom_up = h[1] >> 7;
    int level = 1 + h[2] % 9;
    uint32_t dpi24 = (uint32_t)h[3] | (uint32_t)h[4] << 8 | (uint32_t)h[5] << 16;
    double dpi = 10.0 + dpi24 * (2390.0 / 0xffffff);
    size_t slen = ((size_t)h[6] | (size_t)h[7] << 8) % MAX_SOURCE;
    if (slen > size - off)
        slen = size - off;
    char source[MAX_SOURCE + 1];
    memcpy(source, data + off, slen);
    source[slen] = '\0'; /* and at any NUL inside it */
    off += slen;
    check_sanitize(source);

    size_t stride = (size_t)width * (size_t)channels;
    size_t bytes = stride * (size_t)height;
    /* Exactly the image, so ASan sees any read past it. */
    unsigned char *px = malloc(bytes);
    unsigned char *rgb = malloc((size_t)width * (size_t)height * 3);
    if (!px || !rgb)
        fail("out of memory");
    size_t npix = size - off;
    if (npix == 0) {
        memset(px, 0, bytes);
    } else {
        for (size_t i = 0; i < bytes; i += npix)
            memcpy(px + i, data + off, bytes - i < npix ? bytes - i : npix);
    }

    unlinkat(dirfd_, FILE_NAME, 0);
    struct pngwrite_pixels pp = {px, width, height, channels, bottom_up};
    struct pngwrite_meta meta = {dpi, SOFTWARE, source, level, NULL};
    struct ap_err err;
    if (pngwrite_file(dirfd_, FILE_NAME, FILE_NAME, &pp, &meta, &err) != 0) {
        fprintf(stderr, "fuzz_png: pngwrite_file: %s\n", err.msg);
        abort();
    }

    int fd = openat(dirfd_, FILE_NAME, O_RDONLY | O_CLOEXEC);
    FILE *f = fd >= 0 ? fdopen(fd, "rb") : NULL;
    if (!f)
        fail("cannot open the PNG just written");
    struct decoded d;
    memset(&d, 0, sizeof d);
    int rc = decode(f, rgb, source, &d);
    fclose(f);
    if (rc != 0)
        fail("libpng cannot decode the file");
    if (d.w != (png_uint_32)width || d.h != (png_uint_32)height)
        fail("the size differs");
    if (d.depth != 8 || d.color != PNG_COLOR_TYPE_RGB || d.interlace != PNG_INTERLACE_NONE)
        fail("not 8-bit non-interlaced RGB");
    for (int y = 0; y < height; y++) {
        const unsigned char *in = px + (size_t)(bottom_up ? height - 1 - y : y) * stride;
        const unsigned char *out = rgb + (size_t)y * (size_t)width * 3;
        for (int x = 0; x < width; x++)
            if (memcmp(in + (size_t)x * (size_t)channels, out + (size_t)x * 3, 3) != 0) {
                fprintf(stderr, "fuzz_png: pixel (%d, %d) of %dx%d differs\n", x, y, width,
                        height);
                abort();
            }
    }
    png_uint_32 ppm = (png_uint_32)lround(dpi / 0.0254);
    if (!d.phys || d.unit != PNG_RESOLUTION_METER || d.xppm != ppm || d.yppm != ppm)
        fail("pHYs differs from the dpi");
    if (d.has_time)
        fail("the file has a tIME chunk");
    if (d.ntext != 2 || !d.software_ok)
        fail("the Software text differs");
    if (!d.source_ok)
        fail("the Source text differs");
    int want = utf8_ascii(source) ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    if (d.source_compression != want)
        fail(utf8_ascii(source) ? "an ASCII Source is not tEXt" : "a non-ASCII Source is not iTXt");
    if (d.trailing)
        fail("bytes after IEND");
    free(px);
    free(rgb);
    return 0;
}
