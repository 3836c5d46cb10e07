/* Helpers for image tests: run apogee, decode its PNG, read summary.json,
 * map data to pixels, and classify pixels by palette colour. */
#ifndef AP_TEST_IMAGE_H
#define AP_TEST_IMAGE_H

#include <cjson/cJSON.h>
#include <stddef.h>

struct image {
    int width, height;
    unsigned char *rgb;
};

/* Decode a PNG to 8-bit RGB with libpng; returns 0 or -1. */
int image_load(const char *path, struct image *im);
void image_free(struct image *im);

/* Pixel (x, y) of im, channel c (0 R, 1 G, 2 B). */
static inline int px(const struct image *im, int x, int y, int c)
{
    return im->rgb[((size_t)y * (size_t)im->width + (size_t)x) * 3 + (size_t)c];
}

/* A whole file as a NUL-terminated string (caller frees), or NULL. */
char *file_text(const char *path);

/* Parse a JSON file (caller cJSON_Delete's it), or NULL. */
cJSON *json_load(const char *path);

/* Run `$APOGEE args...` through the shell; returns its exit status. */
int run_apogee(const char *args);

/* Item `name` of a summary, or NULL. */
const cJSON *summary_item(const cJSON *summary, const char *name);

/* A quantity of an item. */
double item_quantity(const cJSON *item, const char *name);
double item_param(const cJSON *item, const char *name);

/* A panel's data-to-pixel mapping, from summary.json. */
struct mapping {
    double x0, x1, y0, y1;
    double left, top, right, bottom;
    int legend[4], has_legend;
};
int panel_mapping(const cJSON *item, int panel, struct mapping *m);
double map_x(const struct mapping *m, double x);
double map_y(const struct mapping *m, double y);
int in_legend(const struct mapping *m, int x, int y, int margin);

/* How strongly a pixel shows colour (r, g, b) over a light neutral
 * background, 0..1 (0 for pixels of another hue). */
double colour_alpha(const struct image *im, int x, int y, int r, int g, int b);

#endif
