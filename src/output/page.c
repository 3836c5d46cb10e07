/* The gallery's page as it is built: the growing string and its escapes,
 * bounded reading of untrusted files and JSON, thumbnails, value tables
 * (page.h).
 */
#include "output/page.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apogee_config.h"
#include "core/fs.h"
#include "core/utf8.h"
#include "output/summary.h"
#include "png/pngread.h"
#include "png/pngwrite.h"
#include "core/mem.h"

/* The length of the longest start of s, at most max bytes, that does not
 * cut a UTF-8 sequence. */
size_t page_utf8_cut(const char *s, size_t len, size_t max)
{
    if (len <= max)
        return len;
    size_t k = max;
    while (k > 0 && ((unsigned char)s[k] & 0xC0) == 0x80)
        k--;
    return k;
}

/* Text from JSON (or a file name) as HTML: invalid UTF-8, control
 * characters and noncharacters replaced (HTML allows none of them), cut to
 * max bytes with an ellipsis, and <>&"' escaped, so it is safe in element
 * content and in a quoted attribute alike. */
void page_put_text(struct strbuf *p, const char *s, size_t max)
{
    size_t len = strnlen(s, max + 8);
    char *raw = mem_malloc(len + 1);
    memcpy(raw, s, len);
    raw[len] = '\0';
    for (char *c = raw; *c; c++)
        if (*c == '\n' || *c == '\t' || *c == '\r')
            *c = ' '; /* a wrapped title's lines join with a space */
    char *t = utf8_printable(raw, NULL);
    free(raw);
    size_t tl = strlen(t), keep = page_utf8_cut(t, tl, max);
    const char *c = t;
    for (size_t i = 0; i < keep; i++) {
        const char *rep = NULL;
        switch (c[i]) {
        case '&': rep = "&amp;"; break;
        case '<': rep = "&lt;"; break;
        case '>': rep = "&gt;"; break;
        case '"': rep = "&quot;"; break;
        case '\'': rep = "&#39;"; break;
        }
        if (rep)
            strbuf_puts(p, rep);
        else
            strbuf_append(p, &c[i], 1);
    }
    if (keep < tl || len > max)
        strbuf_puts(p, "\xE2\x80\xA6"); /* … */
    free(t);
}

/* A path segment in a URL: every byte but the unreserved ones as %XX, so a
 * name with spaces, '#', '?', ':' or non-ASCII bytes links to itself and
 * can never become a scheme, a query or another folder. The result needs
 * no HTML escaping. */
void page_put_url_segment(struct strbuf *p, const char *s)
{
    static const char hex[] = "0123456789ABCDEF";
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
            *c == '-' || *c == '.' || *c == '_' || *c == '~') {
            strbuf_append(p, (const char *)c, 1);
        } else {
            char e[3] = {'%', hex[*c >> 4], hex[*c & 15]};
            strbuf_append(p, e, 3);
        }
    }
}

/* A relative path (segments joined by '/') as a URL. */
void page_put_url_path(struct strbuf *p, const char *path)
{
    char seg[1024];
    for (const char *s = path;;) {
        size_t k = strcspn(s, "/");
        snprintf(seg, sizeof seg, "%.*s", (int)(k < sizeof seg ? k : sizeof seg - 1), s);
        page_put_url_segment(p, seg);
        if (!s[k])
            break;
        strbuf_puts(p, "/");
        s += k + 1;
    }
}

static void put_base64(struct strbuf *p, const unsigned char *d, size_t n)
{
    static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char q[4];
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)d[i] << 16;
        if (i + 1 < n)
            v |= (unsigned)d[i + 1] << 8;
        if (i + 2 < n)
            v |= d[i + 2];
        q[0] = a[v >> 18 & 63];
        q[1] = a[v >> 12 & 63];
        q[2] = i + 1 < n ? a[v >> 6 & 63] : '=';
        q[3] = i + 2 < n ? a[v & 63] : '=';
        strbuf_append(p, q, 4);
    }
}

/* ---- reading: files, JSON ---- */

cJSON *page_read_json(int dir, const char *rel, const char *shown, struct ap_err *err)
{
    char *text;
    size_t len;
    int rc = fs_slurp(dir, rel, MAX_JSON_BYTES, &text, &len);
    if (rc) {
        int e = errno;
        if (rc == -1)
            err_fail(err, "%s: cannot open: %s", shown, strerror(e));
        else if (e == EFBIG)
            err_fail(err, "%s: %zu bytes, more than the gallery reads (%zu MiB)", shown, len,
                     MAX_JSON_BYTES >> 20);
        else if (e == EINVAL)
            err_fail(err, "%s: not a regular file", shown);
        else
            err_fail(err, "%s: cannot read: %s", shown, strerror(e));
        errno = rc == -1 ? e : e == EFBIG || e == EINVAL ? EINVAL : EIO;
        return NULL;
    }
    if (!summary_json_small(text, strlen(text))) {
        free(text);
        err_fail(err, "%s: more than %d values: not a file that apogee wrote", shown,
                SUMMARY_NODES_MAX);
        return NULL;
    }
    cJSON *root = cJSON_Parse(text);
    free(text);
    if (!root) {
        errno = EINVAL;
        err_fail(err, "%s: not valid JSON", shown);
    }
    return root;
}

/* S_IFREG or S_IFDIR for dir/rel (never through a symlink), else 0. */
int page_entry_type(int dir, const char *rel)
{
    struct stat sb;
    if (fstatat(dir, rel, &sb, AT_SYMLINK_NOFOLLOW))
        return 0;
    return S_ISREG(sb.st_mode) ? S_IFREG : S_ISDIR(sb.st_mode) ? S_IFDIR : 0;
}

/* ---- thumbnails ---- */

/* img shrunk to fit THUMB_W x THUMB_H (never enlarged) as RGB, each
 * thumbnail pixel the mean of the source area it covers (a box filter:
 * a one-pixel plot line fades to a lighter line rather than vanishing or
 * aliasing into dashes), over white where the PNG is transparent. */
static unsigned char *shrink(const struct pngread_image *img, int *tw_out, int *th_out)
{
    int w = img->width, h = img->height;
    double s = fmin(1.0, fmin((double)THUMB_W / w, (double)THUMB_H / h));
    int tw = (int)lround(w * s), th = (int)lround(h * s);
    tw = tw < 1 ? 1 : tw;
    th = th < 1 ? 1 : th;
    /* Source pixel x covers [x * tw / w, (x + 1) * tw / w) of the
     * thumbnail's columns, at most two of them: col[x] the first, wx[x]
     * its share there, the rest going to col[x] + 1. Likewise rows. */
    int *col = mem_malloc((size_t)w * sizeof *col);
    float *wx = mem_malloc((size_t)w * sizeof *wx), *full = mem_malloc((size_t)w * sizeof *full);
    for (int x = 0; x < w; x++) {
        double a = (double)x * tw / w, b = (double)(x + 1) * tw / w;
        int c = (int)a < tw ? (int)a : tw - 1;
        col[x] = c;
        full[x] = (float)(b - a);
        wx[x] = c + 1 < tw && b > c + 1 ? (float)(c + 1 - a) : full[x];
    }
    float *acc = mem_calloc((size_t)tw * (size_t)th * 3, sizeof *acc);
    float *rgb = mem_malloc((size_t)w * 3 * sizeof *rgb);
    for (int y = 0; y < h; y++) {
        double a = (double)y * th / h, b = (double)(y + 1) * th / h;
        int r0 = (int)a < th ? (int)a : th - 1;
        float wy0 = r0 + 1 < th && b > r0 + 1 ? (float)(r0 + 1 - a) : (float)(b - a);
        float wy1 = (float)(b - a) - wy0;
        const unsigned char *src = img->rgba + (size_t)y * (size_t)w * 4;
        for (int x = 0; x < w; x++) {
            float al = src[4 * x + 3] / 255.0f;
            for (int k = 0; k < 3; k++)
                rgb[3 * x + k] = src[4 * x + k] * al + 255.0f * (1.0f - al);
        }
        for (int r = 0; r < 2; r++) {
            float wy = r ? wy1 : wy0;
            if (wy <= 0)
                continue;
            float *dst = acc + (size_t)(r0 + r) * (size_t)tw * 3;
            for (int x = 0; x < w; x++) {
                float w0 = wx[x] * wy, w1 = (full[x] - wx[x]) * wy;
                float *d = dst + 3 * col[x];
                for (int k = 0; k < 3; k++)
                    d[k] += rgb[3 * x + k] * w0;
                if (w1 > 0)
                    for (int k = 0; k < 3; k++)
                        d[3 + k] += rgb[3 * x + k] * w1;
            }
        }
    }
    unsigned char *out = mem_malloc((size_t)tw * (size_t)th * 3);
    for (size_t i = 0; i < (size_t)tw * (size_t)th * 3; i++) {
        long v = lroundf(acc[i]);
        out[i] = (unsigned char)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
    free(col);
    free(wx);
    free(full);
    free(acc);
    free(rgb);
    *tw_out = tw;
    *th_out = th;
    return out;
}

/* The thumbnail of the PNG dir/rel, encoded as a PNG in memory. */
static int thumb_png(int dir, const char *rel, const char *shown, unsigned char **png,
                     size_t *size, int *w, int *h, struct ap_err *err)
{
    struct pngread_image img;
    if (pngread_file(dir, rel, shown, &img, err))
        return -1;
    unsigned char *rgb = shrink(&img, w, h);
    pngread_free(&img);
    struct pngwrite_pixels px = {rgb, *w, *h, 3, 0};
    struct pngwrite_meta meta = {96, "apogee " APOGEE_VERSION, shown, 9, NULL};
    struct ap_err e;
    int rc = pngwrite_encode_mem(&px, &meta, png, size, &e);
    free(rgb);
    if (rc)
        return err_fail(err, "%s: encoding its thumbnail: %s", shown, e.msg);
    return 0;
}

/* A box where a thumbnail would be, saying why there is none. */
void page_put_placeholder(struct strbuf *p, const char *why)
{
    strbuf_puts(p, "<div class=\"ph\">");
    page_put_text(p, why, MAX_TEXT * 2);
    strbuf_puts(p, "</div>");
}

/* The thumbnail of dir/rel as an <img> inside a link to href (a URL
 * already encoded) or, when the image cannot be read, a placeholder with
 * the reason: never an <img> a browser would show broken. */
void page_put_thumb(struct strbuf *p, int dir, const char *rel, const char *shown,
                      const char *href, const char *alt)
{
    unsigned char *png;
    size_t size;
    int w, h;
    struct ap_err err;
    if (thumb_png(dir, rel, shown, &png, &size, &w, &h, &err)) {
        char why[AP_ERR_MSG + 32];
        snprintf(why, sizeof why, "No thumbnail: %s", err.msg);
        page_put_placeholder(p, why);
        return;
    }
    strbuf_puts(p, "<a href=\"");
    strbuf_puts(p, href);
    strbuf_printf(p, "\"><img width=\"%d\" height=\"%d\" alt=\"", w, h);
    page_put_text(p, alt, MAX_ALT);
    strbuf_puts(p, "\" src=\"data:image/png;base64,");
    put_base64(p, png, size);
    strbuf_puts(p, "\"></a>");
    free(png);
}

/* ---- values ---- */

/* v as short plain text into t (escaped later): numbers to 6 significant
 * digits, a list as its first few entries and its length, a record as its
 * first few fields. Depth and counts are capped, so any JSON gives a few
 * hundred bytes at most. */
void page_value_text(struct strbuf *t, const cJSON *v, int depth)
{
    if (cJSON_IsNumber(v)) {
        strbuf_printf(t, "%.6g", v->valuedouble);
    } else if (cJSON_IsNull(v)) {
        strbuf_puts(t, "\xE2\x80\x94"); /* —: none, e.g. a flight that never lands */
    } else if (cJSON_IsBool(v)) {
        strbuf_puts(t, cJSON_IsTrue(v) ? "true" : "false");
    } else if (cJSON_IsString(v)) {
        size_t len = strlen(v->valuestring), keep = page_utf8_cut(v->valuestring, len, 60);
        strbuf_append(t, v->valuestring, keep);
        if (keep < len)
            strbuf_puts(t, "\xE2\x80\xA6");
    } else if (cJSON_IsArray(v) || cJSON_IsObject(v)) {
        int obj = cJSON_IsObject(v), n = cJSON_GetArraySize(v);
        /* Records show fewer entries: each is long. */
        int first = cJSON_IsObject(v->child) ? 2 : depth ? 3 : 6;
        if (obj)
            first = depth ? 4 : 8;
        if (depth >= 2) {
            strbuf_printf(t, obj ? "{%d field%s}" : "[%d value%s]", n, n == 1 ? "" : "s");
            return;
        }
        strbuf_puts(t, obj ? "{" : "[");
        int i = 0;
        for (const cJSON *e = v->child; e && i < first; e = e->next, i++) {
            if (i)
                strbuf_puts(t, ", ");
            if (obj && e->string) {
                size_t len = strlen(e->string);
                strbuf_append(t, e->string, page_utf8_cut(e->string, len, 30));
                strbuf_puts(t, " ");
            }
            page_value_text(t, e, depth + 1);
        }
        if (n > first)
            strbuf_puts(t, ", \xE2\x80\xA6");
        strbuf_puts(t, obj ? "}" : "]");
        if (n > first)
            strbuf_printf(t, obj ? " (%d fields)" : cJSON_IsObject(v->child) ? " (%d records)"
                                                                           : " (%d values)", n);
    } else {
        strbuf_puts(t, "?");
    }
}

/* A caption and a table of an object's members, or a note when it is not
 * an object. Short entries go two to a row, so a task of fifteen keys does
 * not make a card twice as tall as the rest. */
void page_put_table(struct strbuf *p, const char *caption, const cJSON *o)
{
    if (!o)
        return;
    if (!cJSON_IsObject(o)) {
        strbuf_printf(p, "<p class=\"note\">%s: not an object in summary.json</p>", caption);
        return;
    }
    int n = cJSON_GetArraySize(o), shown = n < MAX_ROWS ? n : MAX_ROWS;
    if (!n)
        return;
    struct strbuf *val = mem_calloc((size_t)shown, sizeof *val);
    const cJSON *e = o->child;
    int pairs = 2;
    for (int i = 0; i < shown && e; i++, e = e->next) {
        page_value_text(&val[i], e, 0);
        if (val[i].n > 12 || !e->string || strlen(e->string) > 12)
            pairs = 1;
    }
    strbuf_printf(p, "<table class=\"kv\"><caption>%s</caption>", caption);
    e = o->child;
    for (int i = 0; i < shown && e; i++, e = e->next) {
        if (i % pairs == 0)
            strbuf_puts(p, "<tr>");
        strbuf_puts(p, "<th>");
        page_put_text(p, e->string ? e->string : "?", 60);
        strbuf_puts(p, "</th><td>");
        page_put_text(p, val[i].s ? val[i].s : "", MAX_VALUE);
        strbuf_puts(p, "</td>");
        if (i % pairs == pairs - 1 || i == shown - 1)
            strbuf_puts(p, "</tr>");
    }
    if (n > shown)
        strbuf_printf(p, "<tr><th></th><td colspan=\"%d\">\xE2\x80\xA6 and %d more</td></tr>",
             2 * pairs - 1, n - shown);
    strbuf_puts(p, "</table>");
    for (int i = 0; i < shown; i++)
        free(val[i].s);
    free(val);
}

