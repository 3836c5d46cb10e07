/* PNG decoding with libpng's simplified (png_image) API, which keeps the
 * longjmp inside libpng. */
#include "png/pngread.h"
#include "core/fs.h"

#include <errno.h>
#include <fcntl.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int pngread_file(int dirfd, const char *rel, const char *shown, struct pngread_image *img,
               struct ap_err *err)
{
    *img = (struct pngread_image){0};
    int fd = fs_open_file(dirfd, rel);
    FILE *f = fd >= 0 ? fdopen(fd, "rb") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        return err_fail(err, "%s: cannot open: %s", shown, strerror(e));
    }
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    int rc = 0;
    if (!png_image_begin_read_from_stdio(&im, f)) {
        rc = err_fail(err, "%s: not a PNG apogee can read: %s", shown, im.message);
    } else if ((double)im.width * im.height > PNGREAD_MAX_PIXELS || !im.width || !im.height) {
        rc = err_fail(err, "%s: %ux%u pixels, more than apogee reads (8192x8192)", shown,
                     im.width, im.height);
        png_image_free(&im);
    } else {
        im.format = PNG_FORMAT_RGBA;
        size_t bytes = (size_t)im.width * im.height * 4;
        img->rgba = malloc(bytes);
        if (!img->rgba) {
            rc = err_fail(err, "%s: out of memory for %ux%u pixels", shown, im.width, im.height);
            png_image_free(&im);
        } else if (!png_image_finish_read(&im, NULL, img->rgba, (png_int_32)im.width * 4,
                                          NULL)) {
            rc = err_fail(err, "%s: cannot decode: %s", shown, im.message);
            free(img->rgba);
            img->rgba = NULL;
        } else {
            img->width = (int)im.width;
            img->height = (int)im.height;
        }
    }
    fclose(f);
    return rc;
}

int pngread_size(int dirfd, const char *rel, const char *shown, int *width, int *height,
               struct ap_err *err)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    int fd = fs_open_file(dirfd, rel);
    if (fd < 0)
        return err_fail(err, "%s: cannot open: %s", shown, strerror(errno));
    unsigned char h[24];
    size_t got = 0;
    while (got < sizeof h) {
        ssize_t k = read(fd, h + got, sizeof h - got);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    close(fd);
    if (got < sizeof h || memcmp(h, sig, 8) != 0 || memcmp(h + 12, "IHDR", 4) != 0)
        return err_fail(err, "%s: not a PNG apogee can read: no PNG header", shown);
    unsigned long w = (unsigned long)h[16] << 24 | (unsigned long)h[17] << 16 |
                      (unsigned long)h[18] << 8 | h[19];
    unsigned long hh = (unsigned long)h[20] << 24 | (unsigned long)h[21] << 16 |
                       (unsigned long)h[22] << 8 | h[23];
    if (w == 0 || hh == 0 || w > 0x7fffffffUL || hh > 0x7fffffffUL)
        return err_fail(err, "%s: not a PNG apogee can read: a size of %lux%lu", shown, w, hh);
    *width = (int)w;
    *height = (int)hh;
    return 0;
}

void pngread_free(struct pngread_image *img)
{
    free(img->rgba);
    *img = (struct pngread_image){0};
}
