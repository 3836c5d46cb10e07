/* Image-test helpers (see image.h). */
#include "image.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int image_load(const char *path, struct image *im)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return -1;
    img.format = PNG_FORMAT_RGB;
    im->width = (int)img.width;
    im->height = (int)img.height;
    im->rgb = malloc(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, NULL, im->rgb, 0, NULL)) {
        free(im->rgb);
        return -1;
    }
    return 0;
}

void image_free(struct image *im)
{
    free(im->rgb);
    im->rgb = NULL;
}

char *file_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)(n > 0 ? n : 0) + 1);
    size_t got = buf ? fread(buf, 1, (size_t)(n > 0 ? n : 0), f) : 0;
    if (buf)
        buf[got] = 0;
    fclose(f);
    return buf;
}

cJSON *json_load(const char *path)
{
    char *buf = file_text(path);
    if (!buf)
        return NULL;
    cJSON *j = cJSON_Parse(buf);
    free(buf);
    return j;
}

int run_apogee(const char *args)
{
    const char *bin = getenv("APOGEE");
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "'%s' %s", bin ? bin : "apogee", args);
    int st = system(cmd);
    return st == -1 ? -1 : (st >> 8) & 0xff;
}

const cJSON *summary_item(const cJSON *summary, const char *name)
{
    const cJSON *items = cJSON_GetObjectItem(summary, "items"), *it;
    cJSON_ArrayForEach(it, items) {
        const cJSON *n = cJSON_GetObjectItem(it, "name");
        if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0)
            return it;
    }
    return NULL;
}

double item_quantity(const cJSON *item, const char *name)
{
    const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(item, "quantities"), name);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

double item_param(const cJSON *item, const char *name)
{
    const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(item, "params"), name);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

int panel_mapping(const cJSON *item, int panel, struct mapping *m)
{
    const cJSON *p = cJSON_GetArrayItem(cJSON_GetObjectItem(item, "panels"), panel);
    if (!p)
        return -1;
    const cJSON *x = cJSON_GetObjectItem(p, "x"), *y = cJSON_GetObjectItem(p, "y");
    const cJSON *r = cJSON_GetObjectItem(p, "plot_px");
    m->x0 = cJSON_GetArrayItem(x, 0)->valuedouble;
    m->x1 = cJSON_GetArrayItem(x, 1)->valuedouble;
    m->y0 = cJSON_GetArrayItem(y, 0)->valuedouble;
    m->y1 = cJSON_GetArrayItem(y, 1)->valuedouble;
    m->left = cJSON_GetArrayItem(r, 0)->valuedouble;
    m->top = cJSON_GetArrayItem(r, 1)->valuedouble;
    m->right = cJSON_GetArrayItem(r, 2)->valuedouble;
    m->bottom = cJSON_GetArrayItem(r, 3)->valuedouble;
    const cJSON *l = cJSON_GetObjectItem(p, "legend_px");
    m->has_legend = l != NULL;
    for (int i = 0; l && i < 4; i++)
        m->legend[i] = cJSON_GetArrayItem(l, i)->valueint;
    return 0;
}

double map_x(const struct mapping *m, double x)
{
    return m->left + (x - m->x0) / (m->x1 - m->x0) * (m->right - m->left);
}

double map_y(const struct mapping *m, double y)
{
    return m->bottom - (y - m->y0) / (m->y1 - m->y0) * (m->bottom - m->top);
}

int in_legend(const struct mapping *m, int x, int y, int margin)
{
    return m->has_legend && x >= m->legend[0] - margin && x < m->legend[2] + margin &&
           y >= m->legend[1] - margin && y < m->legend[3] + margin;
}

double colour_alpha(const struct image *im, int x, int y, int r, int g, int b)
{
    /* Over white or light grey, a pixel is (1-a) * bg + a * colour. Solve a
     * from the channel spread (max - min), which a neutral background does
     * not have, and check the hue agrees. */
    double p[3] = {px(im, x, y, 0), px(im, x, y, 1), px(im, x, y, 2)};
    double c[3] = {r, g, b};
    double cmax = fmax(c[0], fmax(c[1], c[2])), cmin = fmin(c[0], fmin(c[1], c[2]));
    double pmax = fmax(p[0], fmax(p[1], p[2])), pmin = fmin(p[0], fmin(p[1], p[2]));
    double a = (pmax - pmin) / (cmax - cmin);
    if (a < 0.02)
        return 0;
    /* Hue check: the pixel's deviation from neutral must point the same way
     * as the colour's. */
    double pm = (p[0] + p[1] + p[2]) / 3, cm = (c[0] + c[1] + c[2]) / 3, dot = 0, np = 0, nc = 0;
    for (int i = 0; i < 3; i++) {
        dot += (p[i] - pm) * (c[i] - cm);
        np += (p[i] - pm) * (p[i] - pm);
        nc += (c[i] - cm) * (c[i] - cm);
    }
    if (dot / sqrt(np * nc + 1e-9) < 0.97)
        return 0;
    return fmin(a, 1.0);
}
