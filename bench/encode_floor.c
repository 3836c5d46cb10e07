/* The encode floor: how long libpng alone takes to encode the frames apogee
 * wrote, through apogee's own pngout_write() with apogee's pngwrite_meta.
 *
 *   encode_floor FRAMES_DIR OUT_DIR [REPEATS]
 *
 * Decodes every FRAMES_DIR/frame_*.png to 8-bit RGB in memory (not timed),
 * then times encoding all of them, one after the other on one thread, into
 * OUT_DIR with pngwrite_file(); best of REPEATS (default 1) passes. Then the
 * same again from RGBA rows stored bottom up, the layout apogee's renderer
 * reads back from OpenGL and hands to pngwrite_file (libpng strips the
 * filler byte). Prints key=value lines for bench/run.sh:
 *
 *   frames= width= height= level= dpi= bytes=
 *   encode_s=...          RGB input: wall time of the best pass, one thread
 *   encode_rgba_s=...     RGBA bottom-up input, the same
 *   apogee_bytes=...      apogee's own files (bands reused, pngframes.c), in all
 *   identical=0           outputs byte-identical to apogee's files (none since
 *                         issue 14: apogee writes the same pixels in reused bands)
 *
 * The pngwrite_meta is filled as src/pipeline.c (frame_job) and
 * src/output/writer.c fill it: software "apogee " APOGEE_VERSION
 * (apogee_config.h in the build folder); level: the frames' default zlib
 * level, SCENE_PNG_LEVEL_FRAMES from src/scene/scene.h, unless run.sh passes
 * -DBENCH_PNG_LEVEL=N (when the bench scene sets png_level); dpi and source
 * as the item had them, read back from each frame's pHYs and tEXt Source.
 * Everything else (filter, zlib strategy, any environment variable it reads)
 * is inside pngwrite_file itself, linked from build/libapogee_core.a. The
 * byte-identity count checks all of that: it is 300/300 only when the
 * settings really are apogee's.
 */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "apogee_config.h"
#include "png/pngwrite.h"
#include "scene/scene.h"

#ifndef BENCH_PNG_LEVEL
#ifdef SCENE_PNG_LEVEL_FRAMES
#define BENCH_PNG_LEVEL SCENE_PNG_LEVEL_FRAMES
#else
#error "no SCENE_PNG_LEVEL_FRAMES in scene/scene.h: compile with -DBENCH_PNG_LEVEL=N"
#endif
#endif

struct frame {
    char *name;
    unsigned char *rgb;
    unsigned char *rgba; /* bottom row first, as glReadPixels gives it */
    int w, h;
    double dpi;
    char *source;
};

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

static int by_name(const struct dirent **a, const struct dirent **b)
{
    return strcmp((*a)->d_name, (*b)->d_name);
}

static int is_frame(const struct dirent *d)
{
    size_t n = strlen(d->d_name);
    return strncmp(d->d_name, "frame_", 6) == 0 && n > 4 && strcmp(d->d_name + n - 4, ".png") == 0;
}

static unsigned char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = malloc(n > 0 ? (size_t)n : 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* Decode an 8-bit RGB PNG with its pHYs and tEXt Source. */
static int decode(const char *path, struct frame *fr)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    png_bytep *rows = NULL;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(rows);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_read_info(png, info);
    fr->w = (int)png_get_image_width(png, info);
    fr->h = (int)png_get_image_height(png, info);
    if (png_get_bit_depth(png, info) != 8 || png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB)
        png_error(png, "not 8-bit RGB");
    png_uint_32 rx, ry;
    int unit;
    fr->dpi = 100;
    if (png_get_pHYs(png, info, &rx, &ry, &unit) && unit == PNG_RESOLUTION_METER)
        fr->dpi = rx * 0.0254;
    fr->rgb = malloc((size_t)fr->w * (size_t)fr->h * 3);
    rows = malloc((size_t)fr->h * sizeof *rows);
    for (int y = 0; y < fr->h; y++)
        rows[y] = fr->rgb + (size_t)y * (size_t)fr->w * 3;
    png_read_image(png, rows);
    png_read_end(png, info);
    png_textp text;
    int ntext = 0;
    fr->source = NULL;
    if (png_get_text(png, info, &text, &ntext))
        for (int i = 0; i < ntext; i++)
            if (strcmp(text[i].key, "Source") == 0)
                fr->source = strdup(text[i].text);
    if (!fr->source)
        fr->source = strdup("");
    png_destroy_read_struct(&png, &info, NULL);
    free(rows);
    fclose(f);
    return 0;
}

/* Encode every frame into out, best wall time of `repeats` passes. */
static double encode_all(const struct frame *fr, int n, const char *out, int repeats, int rgba)
{
    const char *software = "apogee " APOGEE_VERSION;
    char path[4096];
    double best = INFINITY;
    for (int r = 0; r < repeats; r++) {
        double t0 = now_s();
        for (int i = 0; i < n; i++) {
            struct pngwrite_meta meta = {fr[i].dpi, software, fr[i].source, BENCH_PNG_LEVEL};
            struct pngwrite_pixels px = {rgba ? fr[i].rgba : fr[i].rgb, fr[i].w, fr[i].h,
                                    rgba ? 4 : 3, rgba ? 1 : 0};
            struct ap_err err;
            snprintf(path, sizeof path, "%s/%s", out, fr[i].name);
            unlink(path);
            if (pngwrite_file(AT_FDCWD, path, path, &px, &meta, &err)) {
                fprintf(stderr, "encode_floor: %s\n", err.msg);
                return -1;
            }
        }
        double t = now_s() - t0;
        if (t < best)
            best = t;
    }
    return best;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: encode_floor FRAMES_DIR OUT_DIR [REPEATS]\n");
        return 2;
    }
    const char *in = argv[1], *out = argv[2];
    int repeats = argc > 3 ? atoi(argv[3]) : 1;
    if (repeats < 1)
        repeats = 1;
    struct dirent **ents;
    int n = scandir(in, &ents, is_frame, by_name);
    if (n <= 0) {
        fprintf(stderr, "encode_floor: no frame_*.png in %s\n", in);
        return 1;
    }
    struct frame *fr = calloc((size_t)n, sizeof *fr);
    char path[4096];
    for (int i = 0; i < n; i++) {
        fr[i].name = strdup(ents[i]->d_name);
        snprintf(path, sizeof path, "%s/%s", in, fr[i].name);
        if (decode(path, &fr[i])) {
            fprintf(stderr, "encode_floor: %s: cannot decode\n", path);
            return 1;
        }
        free(ents[i]);
    }
    free(ents);

    for (int i = 0; i < n; i++) {
        size_t stride = (size_t)fr[i].w * 4;
        fr[i].rgba = malloc(stride * (size_t)fr[i].h);
        for (int y = 0; y < fr[i].h; y++) {
            const unsigned char *src = fr[i].rgb + (size_t)y * (size_t)fr[i].w * 3;
            unsigned char *dst = fr[i].rgba + (size_t)(fr[i].h - 1 - y) * stride;
            for (int x = 0; x < fr[i].w; x++) {
                dst[4 * x] = src[3 * x];
                dst[4 * x + 1] = src[3 * x + 1];
                dst[4 * x + 2] = src[3 * x + 2];
                dst[4 * x + 3] = 255;
            }
        }
    }
    double rgba_s = encode_all(fr, n, out, repeats, 1);
    double best = encode_all(fr, n, out, repeats, 0);
    if (best < 0 || rgba_s < 0)
        return 1;

    /* Same settings, same pixels: the bytes should be apogee's. */
    int identical = 0;
    size_t bytes = 0, apogee_bytes = 0;
    for (int i = 0; i < n; i++) {
        size_t la, lb;
        snprintf(path, sizeof path, "%s/%s", in, fr[i].name);
        unsigned char *a = slurp(path, &la);
        snprintf(path, sizeof path, "%s/%s", out, fr[i].name);
        unsigned char *b = slurp(path, &lb);
        bytes += lb;
        apogee_bytes += la;
        identical += a && b && la == lb && memcmp(a, b, la) == 0;
        free(a);
        free(b);
    }
    printf("frames=%d\nwidth=%d\nheight=%d\nlevel=%d\ndpi=%g\nbytes=%zu\nencode_s=%.3f\n"
           "encode_rgba_s=%.3f\nidentical=%d\napogee_bytes=%zu\n",
           n, fr[0].w, fr[0].h, BENCH_PNG_LEVEL, fr[0].dpi, bytes, best, rgba_s, identical,
           apogee_bytes);
    for (int i = 0; i < n; i++) {
        free(fr[i].name);
        free(fr[i].rgb);
        free(fr[i].rgba);
        free(fr[i].source);
    }
    free(fr);
    return 0;
}
