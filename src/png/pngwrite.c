/* PNG encoding with libpng.
 *
 * libpng reports errors through longjmp; the setjmp lives in one small
 * function so no local state is live across it.
 */
#include "png/pngwrite.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <zlib.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/fs.h"
#include "core/utf8.h"

struct encode_err {
    char msg[256];
};

static void on_error(png_structp png, png_const_charp msg)
{
    struct encode_err *e = png_get_error_ptr(png);
    /* libpng's I/O failures say only "Write Error"; errno says why. */
    if (errno && strcmp(msg, "Write Error") == 0)
        snprintf(e->msg, sizeof e->msg, "cannot write: %s", strerror(errno));
    else
        snprintf(e->msg, sizeof e->msg, "%s", msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* An in-memory destination for encode(): a buffer that grows. */
struct mem_sink {
    unsigned char *data;
    size_t size, cap;
};

static void mem_write(png_structp png, png_bytep bytes, size_t n)
{
    struct mem_sink *s = png_get_io_ptr(png);
    if (n > s->cap - s->size) {
        size_t cap = s->cap ? s->cap : 4096;
        while (n > cap - s->size)
            cap *= 2;
        unsigned char *p = realloc(s->data, cap);
        if (!p)
            png_error(png, "out of memory");
        s->data = p;
        s->cap = cap;
    }
    memcpy(s->data + s->size, bytes, n);
    s->size += n;
}

static void mem_flush(png_structp png)
{
    (void)png;
}

/* Encode px into the file f or, when f is NULL, into mem. */
static int encode(FILE *f, struct mem_sink *mem, const struct pngwrite_pixels *px,
                  const struct pngwrite_meta *m, struct encode_err *e)
{
    int w = px->width, h = px->height;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, e, on_error, on_warning);
    if (!png)
        return -1;
    png_infop info = png_create_info_struct(png);
    /* One RGB row of scratch for RGBA input (rows[0]). */
    png_bytep *rows = malloc(sizeof *rows);
    if (rows)
        rows[0] = malloc((size_t)w * 3);
    if (!info || !rows || !rows[0]) {
        if (rows)
            free(rows[0]);
        free(rows);
        png_destroy_write_struct(&png, info ? &info : NULL);
        snprintf(e->msg, sizeof e->msg, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(rows[0]);
        free(rows);
        return -1;
    }
    if (f)
        png_init_io(png, f);
    else
        png_set_write_fn(png, mem, mem_write, mem_flush);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_uint_32 ppm = (png_uint_32)lround(m->dpi / 0.0254);
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
    png_text text[3];
    memset(text, 0, sizeof text);
    text[0].compression = PNG_TEXT_COMPRESSION_NONE;
    text[0].key = (png_charp) "Software";
    text[0].text = (png_charp)m->software;
    /* tEXt is Latin-1: a UTF-8 file name goes in iTXt. */
    text[1].compression = utf8_ascii(m->source) ? PNG_TEXT_COMPRESSION_NONE
                                              : PNG_ITXT_COMPRESSION_NONE;
    text[1].key = (png_charp) "Source";
    text[1].text = (png_charp)m->source;
    text[1].lang = (png_charp) "";
    text[1].lang_key = (png_charp) "";
    int ntext = 2;
    if (m->description) {
        /* iTXt, UTF-8, uncompressed: what a screen reader's tool reads. */
        text[2].compression = PNG_ITXT_COMPRESSION_NONE;
        text[2].key = (png_charp) "Description";
        text[2].text = (png_charp)m->description;
        text[2].lang = (png_charp) "en";
        text[2].lang_key = (png_charp) "";
        ntext = 3;
    }
    png_set_text(png, info, text, ntext);
    png_set_compression_level(png, m->level);
    /* UP suits plots: mostly rows like the row above, which it turns into
     * runs of zeros. At the fast levels zlib's run-length strategy is as
     * quick as the default and 10% smaller on plot frames (measured: 10.5 ms
     * and 80 KB against 10.8 ms and 90 KB for a 1600x1000 frame). */
    png_set_filter(png, 0, PNG_FILTER_UP);
    if (m->level <= 3)
        png_set_compression_strategy(png, Z_RLE);
    size_t stride = (size_t)w * (size_t)px->channels;
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        const unsigned char *src = px->data + (size_t)(px->bottom_up ? h - 1 - y : y) * stride;
        if (px->channels == 4) {
            /* Drop alpha here, in a loop the compiler vectorises: a third of
             * the cost of libpng's filler transform. */
            unsigned char *dst = rows[0];
            for (int x = 0; x < w; x++) {
                dst[3 * x] = src[4 * x];
                dst[3 * x + 1] = src[4 * x + 1];
                dst[3 * x + 2] = src[4 * x + 2];
            }
            src = dst;
        }
        png_write_row(png, (png_const_bytep)src);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    free(rows[0]);
    free(rows);
    return 0;
}

int pngwrite_file(int dirfd, const char *rel, const char *shown, const struct pngwrite_pixels *px,
                 const struct pngwrite_meta *meta, struct ap_err *err)
{
    int fd = fs_create(dirfd, rel);
    if (fd < 0)
        return err_fail(err, "%s: cannot create: %s", shown, strerror(errno));
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        close(fd);
        unlinkat(dirfd, rel, 0);
        return err_fail(err, "%s: cannot write: %s", shown, strerror(errno));
    }
    struct encode_err e = {""};
    errno = 0;
    int rc = encode(f, NULL, px, meta, &e);
    if (fclose(f) != 0 && rc == 0) {
        snprintf(e.msg, sizeof e.msg, "cannot write: %s", strerror(errno));
        rc = -1;
    }
    if (rc) {
        unlinkat(dirfd, rel, 0);
        return err_fail(err, "%s: %s", shown, e.msg[0] ? e.msg : "PNG encoding failed");
    }
    return 0;
}

int pngwrite_encode_mem(const struct pngwrite_pixels *px, const struct pngwrite_meta *meta,
                      unsigned char **data, size_t *size, struct ap_err *err)
{
    struct mem_sink mem = {0};
    struct encode_err e = {""};
    *data = NULL;
    *size = 0;
    if (encode(NULL, &mem, px, meta, &e)) {
        free(mem.data);
        return err_fail(err, "%s", e.msg[0] ? e.msg : "PNG encoding failed");
    }
    *data = mem.data;
    *size = mem.size;
    return 0;
}
