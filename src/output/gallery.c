/* --gallery: OUT/index.html (gallery.h).
 *
 * The page is built in memory from the scenes' summary.json files (and
 * compare/compare.json), then written to a temporary file in OUT and
 * renamed over index.html, so a reader never sees half a page. Everything
 * in the JSON is treated as untrusted text: escaped, cut to a length, and
 * every list shown only up to a count, so a hostile or damaged summary
 * makes a short page with notes, never a crash or an unbounded file. Only
 * a failure to write the page itself is an error.
 *
 * The page holds no date and no absolute path: the same run gives the same
 * bytes, and the folder can be moved or published as it is.
 */
#include "output/gallery.h"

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
#include "core/utf8.h"
#include "output/compare.h"
#include "output/summary.h"
#include "png/png_read.h"
#include "png/png_write.h"

/* A thumbnail fits this box; three cards side by side on a laptop screen. */
enum { THUMB_W = 360, THUMB_H = 260 };

/* What one summary can put on the page. apogee's own summaries stay far
 * below these; they bound what a damaged or hostile one costs. */
#define MAX_JSON_BYTES ((size_t)64 << 20)
enum {
    MAX_ITEMS = 500,    /* cards of one scene, items of the comparison */
    MAX_FILES = 200,    /* file links of one card */
    MAX_ROWS = 40,      /* parameters or quantities of one card */
    MAX_WARNINGS = 20,  /* warnings of one card */
    MAX_TEXT = 300,     /* bytes of one string shown */
    MAX_VALUE = 240,    /* bytes of one value shown */
    MAX_DIFFS = 4,      /* diff thumbnails of one changed item */
    MAX_DIFF_ROWS = 20, /* rows of one changed item's table of files */
};

/* ---- the page: a string that grows ---- */

struct page {
    char *s;
    size_t n, cap;
};

static void put_n(struct page *p, const char *s, size_t n)
{
    if (n >= p->cap - p->n) {
        size_t cap = p->cap ? p->cap : 1 << 16;
        while (n >= cap - p->n)
            cap *= 2;
        p->s = ap_realloc(p->s, cap);
        p->cap = cap;
    }
    memcpy(p->s + p->n, s, n);
    p->n += n;
    p->s[p->n] = '\0';
}

static void put(struct page *p, const char *s)
{
    put_n(p, s, strlen(s));
}

static void putf(struct page *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void putf(struct page *p, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    /* Only short, program-made strings come through here. */
    if (k > 0)
        put_n(p, buf, (size_t)k < sizeof buf ? (size_t)k : sizeof buf - 1);
}

/* The length of the longest start of s, at most max bytes, that does not
 * cut a UTF-8 sequence. */
static size_t utf8_cut(const char *s, size_t len, size_t max)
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
static void put_text(struct page *p, const char *s, size_t max)
{
    size_t len = strnlen(s, max + 8);
    char *raw = ap_malloc(len + 1);
    memcpy(raw, s, len);
    raw[len] = '\0';
    for (char *c = raw; *c; c++)
        if (*c == '\n' || *c == '\t' || *c == '\r')
            *c = ' '; /* a wrapped title's lines join with a space */
    char *t = ap_utf8_printable(raw, NULL);
    free(raw);
    size_t tl = strlen(t), keep = utf8_cut(t, tl, max);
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
            put(p, rep);
        else
            put_n(p, &c[i], 1);
    }
    if (keep < tl || len > max)
        put(p, "\xE2\x80\xA6"); /* … */
    free(t);
}

/* A path segment in a URL: every byte but the unreserved ones as %XX, so a
 * name with spaces, '#', '?', ':' or non-ASCII bytes links to itself and
 * can never become a scheme, a query or another folder. The result needs
 * no HTML escaping. */
static void put_url_segment(struct page *p, const char *s)
{
    static const char hex[] = "0123456789ABCDEF";
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
            *c == '-' || *c == '.' || *c == '_' || *c == '~') {
            put_n(p, (const char *)c, 1);
        } else {
            char e[3] = {'%', hex[*c >> 4], hex[*c & 15]};
            put_n(p, e, 3);
        }
    }
}

/* A relative path (segments joined by '/') as a URL. */
static void put_url_path(struct page *p, const char *path)
{
    char seg[1024];
    for (const char *s = path;;) {
        size_t k = strcspn(s, "/");
        snprintf(seg, sizeof seg, "%.*s", (int)(k < sizeof seg ? k : sizeof seg - 1), s);
        put_url_segment(p, seg);
        if (!s[k])
            break;
        put(p, "/");
        s += k + 1;
    }
}

static void put_base64(struct page *p, const unsigned char *d, size_t n)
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
        put_n(p, q, 4);
    }
}

/* ---- reading: files, JSON ---- */

/* The whole regular file dir/rel, NUL-terminated, if it is at most max
 * bytes; NULL with err (errno kept for a caller that asks about ENOENT). */
static char *read_file(int dir, const char *rel, const char *shown, size_t max,
                       struct ap_err *err)
{
    int fd = openat(dir, rel, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        ap_fail(err, "%s: cannot open: %s", shown, strerror(e));
        errno = e;
        return NULL;
    }
    struct stat sb;
    if (fstat(fd, &sb) || !S_ISREG(sb.st_mode) || (size_t)sb.st_size > max) {
        if (S_ISREG(sb.st_mode) && (size_t)sb.st_size > max)
            ap_fail(err, "%s: %lld bytes, more than the gallery reads (%zu MiB)", shown,
                    (long long)sb.st_size, max >> 20);
        else
            ap_fail(err, "%s: not a regular file", shown);
        close(fd);
        errno = EINVAL;
        return NULL;
    }
    size_t size = (size_t)sb.st_size, got = 0;
    char *text = ap_malloc(size + 1);
    while (got < size) {
        ssize_t k = read(fd, text + got, size - got);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            ap_fail(err, "%s: cannot read: %s", shown, k < 0 ? strerror(errno) : "it shrank");
            free(text);
            close(fd);
            errno = EIO;
            return NULL;
        }
        got += (size_t)k;
    }
    close(fd);
    text[size] = '\0';
    return text;
}

static cJSON *read_json(int dir, const char *rel, const char *shown, struct ap_err *err)
{
    char *text = read_file(dir, rel, shown, MAX_JSON_BYTES, err);
    if (!text)
        return NULL;
    if (!summary_json_small(text, strlen(text))) {
        free(text);
        ap_fail(err, "%s: more than %d values: not a file that apogee wrote", shown,
                SUMMARY_NODES_MAX);
        return NULL;
    }
    cJSON *root = cJSON_Parse(text);
    free(text);
    if (!root) {
        errno = EINVAL;
        ap_fail(err, "%s: not valid JSON", shown);
    }
    return root;
}

static const char *json_str(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* A name that is one entry of its folder: no '/', not "." or "..", no
 * hidden file. Anything else in a summary's "files" is shown, not linked. */
static int plain_name(const char *s)
{
    return s && s[0] && s[0] != '.' && !strchr(s, '/') && strlen(s) < 256;
}

/* A relative path of plain names, as compare.json's diff images are. */
static int plain_path(const char *s)
{
    if (!s || !*s || strlen(s) >= 1024)
        return 0;
    char seg[1024];
    for (;;) {
        size_t k = strcspn(s, "/");
        snprintf(seg, sizeof seg, "%.*s", (int)k, s);
        if (!plain_name(seg))
            return 0;
        if (!s[k])
            return 1;
        s += k + 1;
    }
}

/* S_IFREG or S_IFDIR for dir/rel (never through a symlink), else 0. */
static int entry_type(int dir, const char *rel)
{
    struct stat sb;
    if (fstatat(dir, rel, &sb, AT_SYMLINK_NOFOLLOW))
        return 0;
    return S_ISREG(sb.st_mode) ? S_IFREG : S_ISDIR(sb.st_mode) ? S_IFDIR : 0;
}

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && strcmp(s + a - b, tail) == 0;
}

/* ---- thumbnails ---- */

/* img shrunk to fit THUMB_W x THUMB_H (never enlarged) as RGB, each
 * thumbnail pixel the mean of the source area it covers (a box filter:
 * a one-pixel plot line fades to a lighter line rather than vanishing or
 * aliasing into dashes), over white where the PNG is transparent. */
static unsigned char *shrink(const struct pngin_image *img, int *tw_out, int *th_out)
{
    int w = img->width, h = img->height;
    double s = fmin(1.0, fmin((double)THUMB_W / w, (double)THUMB_H / h));
    int tw = (int)lround(w * s), th = (int)lround(h * s);
    tw = tw < 1 ? 1 : tw;
    th = th < 1 ? 1 : th;
    /* Source pixel x covers [x * tw / w, (x + 1) * tw / w) of the
     * thumbnail's columns, at most two of them: col[x] the first, wx[x]
     * its share there, the rest going to col[x] + 1. Likewise rows. */
    int *col = ap_malloc((size_t)w * sizeof *col);
    float *wx = ap_malloc((size_t)w * sizeof *wx), *full = ap_malloc((size_t)w * sizeof *full);
    for (int x = 0; x < w; x++) {
        double a = (double)x * tw / w, b = (double)(x + 1) * tw / w;
        int c = (int)a < tw ? (int)a : tw - 1;
        col[x] = c;
        full[x] = (float)(b - a);
        wx[x] = c + 1 < tw && b > c + 1 ? (float)(c + 1 - a) : full[x];
    }
    float *acc = ap_calloc((size_t)tw * (size_t)th * 3, sizeof *acc);
    float *rgb = ap_malloc((size_t)w * 3 * sizeof *rgb);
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
    unsigned char *out = ap_malloc((size_t)tw * (size_t)th * 3);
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
    struct pngin_image img;
    if (pngin_read(dir, rel, shown, &img, err))
        return -1;
    unsigned char *rgb = shrink(&img, w, h);
    pngin_free(&img);
    struct pngout_pixels px = {rgb, *w, *h, 3, 0};
    struct pngout_meta meta = {96, "apogee " APOGEE_VERSION, shown, 9};
    struct ap_err e;
    int rc = pngout_encode_mem(&px, &meta, png, size, &e);
    free(rgb);
    if (rc)
        return ap_fail(err, "%s: encoding its thumbnail: %s", shown, e.msg);
    return 0;
}

/* A box where a thumbnail would be, saying why there is none. */
static void put_placeholder(struct page *p, const char *why)
{
    put(p, "<div class=\"ph\">");
    put_text(p, why, MAX_TEXT * 2);
    put(p, "</div>");
}

/* The thumbnail of dir/rel as an <img> inside a link to href (a URL
 * already encoded) or, when the image cannot be read, a placeholder with
 * the reason: never an <img> a browser would show broken. */
static void put_thumb(struct page *p, int dir, const char *rel, const char *shown,
                      const char *href, const char *alt)
{
    unsigned char *png;
    size_t size;
    int w, h;
    struct ap_err err;
    if (thumb_png(dir, rel, shown, &png, &size, &w, &h, &err)) {
        char why[AP_ERR_MSG + 32];
        snprintf(why, sizeof why, "No thumbnail: %s", err.msg);
        put_placeholder(p, why);
        return;
    }
    put(p, "<a href=\"");
    put(p, href);
    putf(p, "\"><img width=\"%d\" height=\"%d\" alt=\"", w, h);
    put_text(p, alt, MAX_TEXT);
    put(p, "\" src=\"data:image/png;base64,");
    put_base64(p, png, size);
    put(p, "\"></a>");
    free(png);
}

/* ---- values ---- */

/* v as short plain text into t (escaped later): numbers to 6 significant
 * digits, a list as its first few entries and its length, a record as its
 * first few fields. Depth and counts are capped, so any JSON gives a few
 * hundred bytes at most. */
static void value_text(struct page *t, const cJSON *v, int depth)
{
    if (cJSON_IsNumber(v)) {
        putf(t, "%.6g", v->valuedouble);
    } else if (cJSON_IsNull(v)) {
        put(t, "\xE2\x80\x94"); /* —: none, e.g. a flight that never lands */
    } else if (cJSON_IsBool(v)) {
        put(t, cJSON_IsTrue(v) ? "true" : "false");
    } else if (cJSON_IsString(v)) {
        size_t len = strlen(v->valuestring), keep = utf8_cut(v->valuestring, len, 60);
        put_n(t, v->valuestring, keep);
        if (keep < len)
            put(t, "\xE2\x80\xA6");
    } else if (cJSON_IsArray(v) || cJSON_IsObject(v)) {
        int obj = cJSON_IsObject(v), n = cJSON_GetArraySize(v);
        /* Records show fewer entries: each is long. */
        int first = cJSON_IsObject(v->child) ? 2 : depth ? 3 : 6;
        if (obj)
            first = depth ? 4 : 8;
        if (depth >= 2) {
            putf(t, obj ? "{%d field%s}" : "[%d value%s]", n, n == 1 ? "" : "s");
            return;
        }
        put(t, obj ? "{" : "[");
        int i = 0;
        for (const cJSON *e = v->child; e && i < first; e = e->next, i++) {
            if (i)
                put(t, ", ");
            if (obj && e->string) {
                size_t len = strlen(e->string);
                put_n(t, e->string, utf8_cut(e->string, len, 30));
                put(t, " ");
            }
            value_text(t, e, depth + 1);
        }
        if (n > first)
            put(t, ", \xE2\x80\xA6");
        put(t, obj ? "}" : "]");
        if (n > first)
            putf(t, " (%d %s)", n,
                 obj ? "fields" : cJSON_IsObject(v->child) ? "records" : "values");
    } else {
        put(t, "?");
    }
}

/* A caption and a table of an object's members, or a note when it is not
 * an object. Short entries go two to a row, so a task of fifteen keys does
 * not make a card twice as tall as the rest. */
static void put_table(struct page *p, const char *caption, const cJSON *o)
{
    if (!o)
        return;
    if (!cJSON_IsObject(o)) {
        putf(p, "<p class=\"note\">%s: not an object in summary.json</p>", caption);
        return;
    }
    int n = cJSON_GetArraySize(o), shown = n < MAX_ROWS ? n : MAX_ROWS;
    if (!n)
        return;
    struct page *val = ap_calloc((size_t)shown, sizeof *val);
    const cJSON *e = o->child;
    int pairs = 2;
    for (int i = 0; i < shown && e; i++, e = e->next) {
        value_text(&val[i], e, 0);
        if (val[i].n > 12 || !e->string || strlen(e->string) > 12)
            pairs = 1;
    }
    putf(p, "<table class=\"kv\"><caption>%s</caption>", caption);
    e = o->child;
    for (int i = 0; i < shown && e; i++, e = e->next) {
        if (i % pairs == 0)
            put(p, "<tr>");
        put(p, "<th>");
        put_text(p, e->string ? e->string : "?", 60);
        put(p, "</th><td>");
        put_text(p, val[i].s ? val[i].s : "", MAX_VALUE);
        put(p, "</td>");
        if (i % pairs == pairs - 1 || i == shown - 1)
            put(p, "</tr>");
    }
    if (n > shown)
        putf(p, "<tr><th></th><td colspan=\"%d\">\xE2\x80\xA6 and %d more</td></tr>",
             2 * pairs - 1, n - shown);
    put(p, "</table>");
    for (int i = 0; i < shown; i++)
        free(val[i].s);
    free(val);
}

/* ---- the comparison ---- */

struct compare {
    cJSON *root;  /* compare.json, or NULL */
    int dir;      /* OUT/compare, or -1 */
    struct ap_err note; /* why it is not shown, or "" */
};

static const cJSON *compare_items(const struct compare *c)
{
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(c->root, "items");
    return cJSON_IsArray(items) ? items : NULL;
}

/* compare.json's entry for item `name` of scene `stem`, or NULL. */
static const cJSON *compare_find(const struct compare *c, const char *stem, const char *name)
{
    const cJSON *items = compare_items(c), *e;
    int i = 0;
    cJSON_ArrayForEach(e, items) {
        if (i++ >= 4 * MAX_ITEMS)
            break;
        const char *s = json_str(e, "scene"), *nm = json_str(e, "name");
        if (s && nm && strcmp(s, stem) == 0 && strcmp(nm, name) == 0)
            return e;
    }
    return NULL;
}

/* A status as a badge; an unknown word is shown, escaped, unstyled. */
static void put_badge(struct page *p, const char *status)
{
    static const char *const known[] = {"identical", "within", "changed", "new", "missing"};
    const char *cls = "";
    for (size_t i = 0; i < sizeof known / sizeof *known; i++)
        if (strcmp(status, known[i]) == 0)
            cls = known[i];
    putf(p, " <span class=\"badge %s\">", cls);
    put_text(p, strcmp(status, "within") == 0 ? "within tolerance" : status, 40);
    put(p, "</span>");
}

/* ---- cards ---- */

/* The PNG an item is shown by, relative to its scene's folder: its first
 * .png file, or for a folder (an animation) its first frame. 0, or -1 when
 * it has none. */
static int item_png(int dir, const cJSON *files, char *rel, size_t size)
{
    const cJSON *f;
    int i = 0;
    cJSON_ArrayForEach(f, files) {
        if (i++ >= MAX_FILES)
            break;
        const char *name = cJSON_IsString(f) ? f->valuestring : NULL;
        if (!plain_name(name))
            continue;
        int type = entry_type(dir, name);
        if (type == S_IFREG && ends_with(name, ".png")) {
            snprintf(rel, size, "%s", name);
            return 0;
        }
        if (type == S_IFDIR) {
            snprintf(rel, size, "%s/frame_00000.png", name);
            if (entry_type(dir, rel) == S_IFREG)
                return 0;
        }
    }
    return -1;
}

/* The link target of an item's thumbnail: its PNG, or an animation's
 * folder (where the frames are). */
static void thumb_href(struct page *h, const char *stem, const char *rel)
{
    put_url_segment(h, stem);
    put(h, "/");
    const char *frame = strstr(rel, "/frame_00000.png");
    if (frame) {
        char folder[512];
        snprintf(folder, sizeof folder, "%.*s", (int)(frame - rel), rel);
        put_url_segment(h, folder);
        put(h, "/");
    } else {
        put_url_segment(h, rel);
    }
}

/* An item's thumbnail, or a placeholder naming the files it has. */
static void put_item_thumb(struct page *p, int dir, const char *stem, const cJSON *item)
{
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(item, "files");
    const char *name = json_str(item, "name");
    char rel[600];
    if (!cJSON_IsArray(files) || item_png(dir, files, rel, sizeof rel)) {
        struct page t = {0};
        put(&t, "No PNG");
        const cJSON *f;
        int i = 0;
        cJSON_ArrayForEach(f, files) {
            if (!cJSON_IsString(f))
                continue;
            put(&t, i ? ", " : ": ");
            if (i++ == 5) {
                put(&t, "\xE2\x80\xA6");
                break;
            }
            put_n(&t, f->valuestring, utf8_cut(f->valuestring, strlen(f->valuestring), 80));
        }
        put_placeholder(p, t.s);
        free(t.s);
        return;
    }
    char shown[1200], alt[700];
    snprintf(shown, sizeof shown, "%s/%s", stem, rel);
    snprintf(alt, sizeof alt, "%s: %s", name ? name : "item", rel);
    struct page h = {0};
    thumb_href(&h, stem, rel);
    put_thumb(p, dir, rel, shown, h.s, alt);
    free(h.s);
}

/* The line under an item's name: kind, task, model, size; an animation's
 * frames; a sweep's keys and number of values. */
static void put_meta(struct page *p, const cJSON *item)
{
    const char *kind = json_str(item, "kind"), *model = json_str(item, "model");
    const cJSON *task = cJSON_GetObjectItemCaseSensitive(item, "task");
    const cJSON *size = cJSON_GetObjectItemCaseSensitive(item, "size_px");
    const cJSON *dpi = cJSON_GetObjectItemCaseSensitive(item, "dpi");
    const cJSON *frames = cJSON_GetObjectItemCaseSensitive(item, "frames");
    const cJSON *fps = cJSON_GetObjectItemCaseSensitive(item, "fps");
    put(p, "<p class=\"meta\">");
    put_text(p, kind ? kind : "item", 40);
    if (cJSON_IsNumber(task))
        putf(p, " \xC2\xB7 task %.6g", task->valuedouble);
    if (model) {
        put(p, " (");
        put_text(p, model, 60);
        put(p, ")");
    }
    if (cJSON_GetArraySize(size) == 2 && cJSON_IsNumber(size->child) &&
        cJSON_IsNumber(size->child->next))
        putf(p, " \xC2\xB7 %.6g\xC3\x97%.6g px", size->child->valuedouble,
             size->child->next->valuedouble);
    if (cJSON_IsNumber(dpi))
        putf(p, " \xC2\xB7 %.6g dpi", dpi->valuedouble);
    if (cJSON_IsNumber(frames)) {
        putf(p, " \xC2\xB7 %.6g frames", frames->valuedouble);
        if (cJSON_IsNumber(fps))
            putf(p, " at %.6g fps", fps->valuedouble);
    }
    const cJSON *sweep = cJSON_GetObjectItemCaseSensitive(item, "sweep");
    if (cJSON_IsObject(sweep)) {
        const char *mode = json_str(sweep, "mode");
        const cJSON *keys = cJSON_GetObjectItemCaseSensitive(sweep, "keys");
        const cJSON *values = cJSON_GetObjectItemCaseSensitive(sweep, "values");
        put(p, "<br>sweep");
        if (mode) {
            put(p, " (");
            put_text(p, mode, 20);
            put(p, ")");
        }
        const cJSON *k;
        int i = 0;
        cJSON_ArrayForEach(k, keys) {
            if (!cJSON_IsString(k))
                continue;
            if (i == 8) {
                put(p, ", \xE2\x80\xA6");
                break;
            }
            put(p, i++ ? ", " : " of ");
            put_text(p, k->valuestring, 40);
        }
        if (cJSON_IsArray(values)) {
            struct page t = {0};
            value_text(&t, values, 0);
            put(p, ": ");
            put_text(p, t.s ? t.s : "", MAX_VALUE);
            free(t.s);
        }
    }
    put(p, "</p>");
}

/* The title as drawn: its lines (texts of role "title", then "subtitle") joined. */
static void put_title(struct page *p, const cJSON *item)
{
    const cJSON *texts = cJSON_GetObjectItemCaseSensitive(item, "texts"), *t;
    struct page line = {0};
    int i = 0;
    cJSON_ArrayForEach(t, texts) {
        if (i++ >= 1000)
            break;
        const char *role = json_str(t, "role"), *text = json_str(t, "text");
        if (role && text && (strcmp(role, "title") == 0 || strcmp(role, "subtitle") == 0) &&
            line.n < MAX_TEXT) {
            if (line.n)
                put(&line, " ");
            put_n(&line, text, strnlen(text, MAX_TEXT + 1));
        }
    }
    if (line.n) {
        put(p, "<p class=\"title\">");
        put_text(p, line.s, MAX_TEXT);
        put(p, "</p>");
    }
    free(line.s);
}

static void put_warnings(struct page *p, const cJSON *item)
{
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(item, "warnings"), *e;
    int n = cJSON_IsArray(w) ? cJSON_GetArraySize(w) : 0, i = 0;
    if (!n)
        return;
    put(p, "<ul class=\"warn\">");
    cJSON_ArrayForEach(e, w) {
        if (i++ >= MAX_WARNINGS)
            break;
        put(p, "<li>");
        put_text(p, cJSON_IsString(e) ? e->valuestring : "(not a string)", MAX_TEXT);
        put(p, "</li>");
    }
    if (n > MAX_WARNINGS)
        putf(p, "<li>\xE2\x80\xA6 and %d more</li>", n - MAX_WARNINGS);
    put(p, "</ul>");
}

/* A link to every file the item lists that is there; the others named,
 * unlinked, with the reason. */
static void put_files(struct page *p, int dir, const char *stem, const cJSON *item)
{
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(item, "files"), *f;
    if (!cJSON_IsArray(files))
        return;
    int n = cJSON_GetArraySize(files), i = 0;
    put(p, "<p class=\"files\">");
    cJSON_ArrayForEach(f, files) {
        if (i++ >= MAX_FILES)
            break;
        const char *name = cJSON_IsString(f) ? f->valuestring : NULL;
        int type = plain_name(name) ? entry_type(dir, name) : 0;
        if (type) {
            put(p, "<a href=\"");
            put_url_segment(p, stem);
            put(p, "/");
            put_url_segment(p, name);
            put(p, type == S_IFDIR ? "/\">" : "\">");
            put_text(p, name, MAX_TEXT);
            put(p, type == S_IFDIR ? "/</a> " : "</a> ");
        } else {
            put(p, "<span class=\"missing\">");
            put_text(p, name ? name : "(not a string)", 80);
            put(p, !name ? "" : plain_name(name) ? " (missing)" : " (not a file name)");
            put(p, "</span> ");
        }
    }
    if (n > MAX_FILES)
        putf(p, "\xE2\x80\xA6 and %d more", n - MAX_FILES);
    put(p, "</p>");
}

/* The anchor of an item's card: its scene and name, URL-encoded (no
 * spaces, so a valid id whatever the names). */
static void put_card_id(struct page *p, const char *prefix, const char *stem, const char *name)
{
    put(p, prefix);
    put_url_segment(p, stem);
    put(p, "/");
    put_url_segment(p, name);
}

static void put_card(struct page *p, int dir, const char *stem, const cJSON *item,
                     const struct compare *cmp)
{
    const char *name = json_str(item, "name");
    if (!name)
        name = "(no name)";
    put(p, "<article class=\"card\" id=\"");
    put_card_id(p, "", stem, name);
    put(p, "\" data-scene=\"");
    put_text(p, stem, 1000);
    put(p, "\" data-name=\"");
    put_text(p, name, 1000);
    put(p, "\"><div class=\"thumb\">");
    put_item_thumb(p, dir, stem, item);
    put(p, "</div><h3>");
    put_text(p, name, 120);
    const cJSON *c = cmp->root ? compare_find(cmp, stem, name) : NULL;
    const char *status = json_str(c, "status");
    if (status) {
        int listed = strcmp(status, "changed") == 0 || strcmp(status, "new") == 0;
        if (listed) {
            put(p, " <a href=\"#");
            put_card_id(p, "changed/", stem, name);
            put(p, "\">");
        }
        put_badge(p, status);
        if (listed)
            put(p, "</a>");
    }
    put(p, "</h3>");
    put_meta(p, item);
    put_title(p, item);
    put_table(p, "parameters", cJSON_GetObjectItemCaseSensitive(item, "params"));
    put_table(p, "quantities", cJSON_GetObjectItemCaseSensitive(item, "quantities"));
    put_warnings(p, item);
    put_files(p, dir, stem, item);
    put(p, "</article>\n");
}

/* ---- scenes ---- */

struct scene_page {
    const char *stem;
    int dir;       /* OUT/STEM, or -1 */
    cJSON *root;   /* its summary.json, or NULL */
    struct ap_err note;    /* why there is none, or "" */
};

static const cJSON *scene_items(const struct scene_page *s)
{
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(s->root, "items");
    return cJSON_IsArray(items) ? items : NULL;
}

static const cJSON *scene_item(const struct scene_page *s, const char *name)
{
    const cJSON *e;
    int i = 0;
    cJSON_ArrayForEach(e, scene_items(s)) {
        if (i++ >= MAX_ITEMS)
            break;
        const char *nm = json_str(e, "name");
        if (nm && strcmp(nm, name) == 0)
            return e;
    }
    return NULL;
}

static void scene_open(struct scene_page *s, int out, const char *out_shown, const char *stem)
{
    s->stem = stem;
    s->root = NULL;
    s->note.msg[0] = '\0';
    s->dir = openat(out, stem, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/%s/summary.json", out_shown, stem);
    struct ap_err err;
    if (s->dir < 0) {
        ap_fail(&s->note, "%s/%s: cannot open: %s", out_shown, stem,
                 strerror(errno));
    } else if (!(s->root = read_json(s->dir, "summary.json", shown, &err))) {
        ap_fail(&s->note, "%s", err.msg);
    } else if (!scene_items(s)) {
        ap_fail(&s->note, "%s: no \"items\" list", shown);
    }
}

static void scene_close(struct scene_page *s)
{
    if (s->dir >= 0)
        close(s->dir);
    cJSON_Delete(s->root);
}

static void put_scene(struct page *p, const struct scene_page *s, size_t index,
                      const struct compare *cmp)
{
    putf(p, "<section class=\"scene\" id=\"scene-%zu\"><h2>", index);
    put_text(p, s->stem, MAX_TEXT);
    const char *path = json_str(s->root, "scene");
    if (path) {
        put(p, " <small>");
        put_text(p, path, MAX_TEXT);
        put(p, "</small>");
    }
    put(p, "</h2>\n");
    const char *note = json_str(s->root, "scene_note");
    if (note) {
        put(p, "<p class=\"note\">");
        put_text(p, note, MAX_TEXT);
        put(p, "</p>");
    }
    if (s->note.msg[0]) {
        put(p, "<p class=\"note\">");
        put_text(p, s->note.msg, AP_ERR_MSG);
        put(p, "</p>");
    }
    const cJSON *items = scene_items(s), *e;
    int n = cJSON_GetArraySize(items), i = 0;
    if (items && !n)
        put(p, "<p class=\"note\">No items.</p>");
    put(p, "<div class=\"grid\">\n");
    cJSON_ArrayForEach(e, items) {
        if (i++ >= MAX_ITEMS)
            break;
        if (cJSON_IsObject(e))
            put_card(p, s->dir, s->stem, e, cmp);
    }
    put(p, "</div>");
    if (n > MAX_ITEMS)
        putf(p, "<p class=\"note\">\xE2\x80\xA6 and %d more items, not shown.</p>",
             n - MAX_ITEMS);
    put(p, "</section>\n");
}

/* ---- the comparison's section ---- */

/* A changed item's diff images, the first few, as thumbnails linked to
 * the full images (OUT/compare/...). */
static void put_diff_thumbs(struct page *p, const struct compare *cmp, const cJSON *files)
{
    const cJSON *f;
    int shown = 0, i = 0;
    cJSON_ArrayForEach(f, files) {
        if (shown >= MAX_DIFFS || i++ >= MAX_FILES)
            break;
        const char *diff = json_str(f, "diff"), *file = json_str(f, "file");
        if (!diff)
            continue;
        put(p, "<figure><div class=\"thumb\">");
        if (!plain_path(diff)) {
            put_placeholder(p, "No thumbnail: the diff image's path is not a relative path");
        } else if (cmp->dir < 0) {
            put_placeholder(p, "No thumbnail: cannot open the folder " COMPARE_DIR);
        } else {
            char shown_path[1100];
            snprintf(shown_path, sizeof shown_path, COMPARE_DIR "/%s", diff);
            struct page h = {0};
            put(&h, COMPARE_DIR "/");
            put_url_path(&h, diff);
            put_thumb(p, cmp->dir, diff, shown_path, h.s, shown_path);
            free(h.s);
        }
        put(p, "</div><figcaption>difference: ");
        put_text(p, file ? file : diff, 120);
        put(p, "</figcaption></figure>");
        shown++;
    }
}

/* Each file's status and differences, as compare.json gives them. */
static void put_diff_table(struct page *p, const cJSON *files)
{
    int n = cJSON_GetArraySize(files), rows = 0;
    if (!n)
        return;
    put(p, "<table class=\"kv\"><caption>files</caption>");
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        if (rows++ >= MAX_DIFF_ROWS)
            break;
        const char *file = json_str(f, "file"), *status = json_str(f, "status");
        const char *note = json_str(f, "note");
        const cJSON *rms = cJSON_GetObjectItemCaseSensitive(f, "rms");
        const cJSON *max = cJSON_GetObjectItemCaseSensitive(f, "max");
        const cJSON *frames = cJSON_GetObjectItemCaseSensitive(f, "frames");
        const cJSON *fch = cJSON_GetObjectItemCaseSensitive(f, "frames_changed");
        put(p, "<tr><th>");
        put_text(p, file ? file : "?", 80);
        put(p, "</th><td>");
        put_text(p, status ? status : "", 40);
        if (cJSON_IsNumber(fch) && cJSON_IsNumber(frames))
            putf(p, " \xC2\xB7 %.0f of %.0f frames changed", fch->valuedouble,
                 frames->valuedouble);
        if (cJSON_IsNumber(rms))
            putf(p, " \xC2\xB7 RMS %.4g", rms->valuedouble);
        if (cJSON_IsNumber(max))
            putf(p, " \xC2\xB7 max %.4g", max->valuedouble);
        if (note) {
            put(p, " \xC2\xB7 ");
            put_text(p, note, MAX_TEXT);
        }
        put(p, "</td></tr>");
    }
    if (n > MAX_DIFF_ROWS)
        putf(p, "<tr><th></th><td>\xE2\x80\xA6 and %d more</td></tr>", n - MAX_DIFF_ROWS);
    put(p, "</table>");
}

/* What changed in an item's parameters or quantities: a row each,
 * baseline -> this run (compare.json's "params" and "quantities": lists of
 * {name, base, new, rel}). */
static void put_value_changes(struct page *p, const char *caption, const cJSON *list)
{
    int n = cJSON_IsArray(list) ? cJSON_GetArraySize(list) : 0, rows = 0;
    if (!n)
        return;
    putf(p, "<table class=\"kv\"><caption>%s</caption>", caption);
    const cJSON *e;
    cJSON_ArrayForEach(e, list) {
        if (rows++ >= MAX_ROWS)
            break;
        const char *name = json_str(e, "name");
        const cJSON *base = cJSON_GetObjectItemCaseSensitive(e, "base");
        const cJSON *now = cJSON_GetObjectItemCaseSensitive(e, "new");
        const cJSON *rel = cJSON_GetObjectItemCaseSensitive(e, "rel");
        struct page t = {0};
        if (base)
            value_text(&t, base, 1);
        else
            put(&t, "(none)");
        put(&t, " \xE2\x86\x92 "); /* → */
        if (now)
            value_text(&t, now, 1);
        else
            put(&t, "(none)");
        if (cJSON_IsNumber(rel))
            putf(&t, " (relative %.3g)", rel->valuedouble);
        put(p, "<tr><th>");
        put_text(p, name ? name : "?", 60);
        put(p, "</th><td>");
        put_text(p, t.s, MAX_VALUE);
        put(p, "</td></tr>");
        free(t.s);
    }
    if (n > MAX_ROWS)
        putf(p, "<tr><th></th><td>\xE2\x80\xA6 and %d more</td></tr>", n - MAX_ROWS);
    put(p, "</table>");
}

static void put_notes(struct page *p, const cJSON *notes)
{
    const cJSON *e;
    int i = 0;
    if (!cJSON_IsArray(notes) || !cJSON_GetArraySize(notes))
        return;
    put(p, "<ul class=\"warn\">");
    cJSON_ArrayForEach(e, notes) {
        if (i++ >= MAX_WARNINGS)
            break;
        if (cJSON_IsString(e)) {
            put(p, "<li>");
            put_text(p, e->valuestring, MAX_TEXT);
            put(p, "</li>");
        }
    }
    put(p, "</ul>");
}

static void put_change(struct page *p, const struct compare *cmp, const cJSON *e,
                       const struct scene_page *scenes, size_t n)
{
    const char *stem = json_str(e, "scene"), *name = json_str(e, "name");
    const char *status = json_str(e, "status"), *kind = json_str(e, "kind");
    if (!stem || !name || !status)
        return;
    const struct scene_page *s = NULL;
    for (size_t i = 0; i < n && !s; i++)
        if (strcmp(scenes[i].stem, stem) == 0)
            s = &scenes[i];
    const cJSON *item = s ? scene_item(s, name) : NULL;
    put(p, "<article class=\"card change\" id=\"");
    put_card_id(p, "changed/", stem, name);
    put(p, "\" data-scene=\"");
    put_text(p, stem, 1000);
    put(p, "\" data-name=\"");
    put_text(p, name, 1000);
    put(p, "\"><h3>");
    if (item) {
        put(p, "<a href=\"#");
        put_card_id(p, "", stem, name);
        put(p, "\">");
    }
    put_text(p, stem, 120);
    put(p, " / ");
    put_text(p, name, 120);
    if (item)
        put(p, "</a>");
    put_badge(p, status);
    put(p, "</h3>");
    if (kind) {
        put(p, "<p class=\"meta\">");
        put_text(p, kind, 40);
        put(p, "</p>");
    }
    put(p, "<div class=\"body\"><div class=\"pair\"><figure><div class=\"thumb\">");
    if (item)
        put_item_thumb(p, s->dir, stem, item);
    else
        put_placeholder(p, strcmp(status, "missing") == 0
                               ? "Only in the baseline: this run has no such item"
                               : "Not in this run's summary.json");
    put(p, "</div><figcaption>");
    put(p, strcmp(status, "missing") == 0 ? "baseline only" : "this run");
    put(p, "</figcaption></figure>");
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(e, "files");
    if (!cJSON_IsArray(files))
        files = NULL;
    put_diff_thumbs(p, cmp, files);
    put(p, "</div><div class=\"details\">");
    put_value_changes(p, "parameters changed", cJSON_GetObjectItemCaseSensitive(e, "params"));
    put_value_changes(p, "quantities changed",
                      cJSON_GetObjectItemCaseSensitive(e, "quantities"));
    put_diff_table(p, files);
    put_notes(p, cJSON_GetObjectItemCaseSensitive(e, "notes"));
    put(p, "</div></div></article>\n");
}

/* "Changed since the baseline": the changed items, then the new, then the
 * missing, each in compare.json's order. */
static void put_changes(struct page *p, const struct compare *cmp,
                        const struct scene_page *scenes, size_t n)
{
    put(p, "<section class=\"changes\" id=\"changes\"><h2>Changed since the baseline");
    const char *base = json_str(cmp->root, "baseline");
    if (base) {
        put(p, " <small>");
        put_text(p, base, MAX_TEXT);
        put(p, "</small>");
    }
    put(p, "</h2>\n");
    if (cmp->note.msg[0]) {
        put(p, "<p class=\"note\">");
        put_text(p, cmp->note.msg, AP_ERR_MSG);
        put(p, "</p></section>\n");
        return;
    }
    put(p, "<p class=\"meta\">");
    const cJSON *counts = cJSON_GetObjectItemCaseSensitive(cmp->root, "counts"), *c;
    if (!cJSON_IsObject(counts))
        counts = NULL;
    int i = 0;
    cJSON_ArrayForEach(c, counts) {
        if (i >= 10 || !cJSON_IsNumber(c) || !c->string)
            continue;
        put(p, i++ ? " \xC2\xB7 " : "");
        putf(p, "%.6g ", c->valuedouble);
        put_text(p, c->string, 30);
    }
    const cJSON *rtol = cJSON_GetObjectItemCaseSensitive(cmp->root, "rtol");
    const cJSON *itol = cJSON_GetObjectItemCaseSensitive(cmp->root, "image_tol");
    if (cJSON_IsNumber(rtol))
        putf(p, "%srtol %.3g", i++ ? " \xC2\xB7 " : "", rtol->valuedouble);
    if (cJSON_IsNumber(itol))
        putf(p, "%simage tolerance %.3g RMS", i++ ? " \xC2\xB7 " : "", itol->valuedouble);
    put(p, "</p><div class=\"grid\">\n");
    static const char *const order[] = {"changed", "new", "missing"};
    int listed = 0;
    for (int k = 0; k < 3; k++) {
        const cJSON *e;
        int j = 0;
        cJSON_ArrayForEach(e, compare_items(cmp)) {
            if (j++ >= 4 * MAX_ITEMS || listed >= MAX_ITEMS)
                break;
            const char *status = json_str(e, "status");
            if (status && strcmp(status, order[k]) == 0) {
                put_change(p, cmp, e, scenes, n);
                listed++;
            }
        }
    }
    put(p, "</div>");
    if (!listed)
        put(p, "<p class=\"note\">Nothing changed: every item is identical or within "
               "tolerance.</p>");
    put(p, "</section>\n");
}

/* The modification time of dir/rel in nanoseconds, or -1. */
static long long mtime_ns(int dir, const char *rel)
{
    struct stat sb;
    if (dir < 0 || fstatat(dir, rel, &sb, AT_SYMLINK_NOFOLLOW))
        return -1;
    return (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec;
}

/* compare/compare.json, if there is one: missing, it is no section at all;
 * unreadable, or older than a summary.json this run wrote (left by an
 * earlier run: this run's comparison failed before writing its own), a
 * section saying why, with no items. */
static void compare_open(struct compare *c, int out, const char *out_shown,
                         const struct scene_page *scenes, size_t n)
{
    c->root = NULL;
    c->note.msg[0] = '\0';
    c->dir = openat(out, COMPARE_DIR, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (c->dir < 0)
        return;
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/" COMPARE_DIR "/compare.json", out_shown);
    struct ap_err err;
    c->root = read_json(c->dir, "compare.json", shown, &err);
    if (!c->root && errno == ENOENT)
        return;
    long long newest = -1, at = mtime_ns(c->dir, "compare.json");
    for (size_t i = 0; i < n; i++) {
        long long t = mtime_ns(scenes[i].dir, "summary.json");
        newest = t > newest ? t : newest;
    }
    if (!c->root) {
        ap_fail(&c->note, "%s", err.msg);
    } else if (at >= 0 && at < newest) {
        ap_fail(&c->note, "%s is older than this run's summary.json files: it is an earlier "
                "run's comparison (this run's did not finish), so it is not shown", shown);
    } else if (!compare_items(c)) {
        ap_fail(&c->note, "%s: no \"items\" list", shown);
    }
    if (c->note.msg[0]) {
        cJSON_Delete(c->root);
        c->root = cJSON_CreateObject(); /* the section, with the note alone */
    }
}

/* ---- the page ---- */

static const char css[] =
    "body{margin:0;padding:16px 24px 40px;background:#f4f5f7;color:#1d232b;"
    "font:14px/1.4 system-ui,-apple-system,\"Segoe UI\",Roboto,\"Noto Sans\",\"DejaVu Sans\","
    "\"Helvetica Neue\",Arial,sans-serif}\n"
    "a{color:#0b57b0;text-decoration:none}a:hover{text-decoration:underline}\n"
    "h1{font-size:22px;margin:0 0 2px}header p{color:#555;margin:0 0 6px}\n"
    "nav a{display:inline-block;margin:0 12px 2px 0}\n"
    "section{margin:26px 0 0}\n"
    "h2{font-size:18px;margin:0 0 12px;padding-bottom:4px;border-bottom:1px solid #d3d7dd}\n"
    "h2 small{font-weight:normal;font-size:13px;color:#666;margin-left:8px}\n"
    ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,382px),1fr));"
    "gap:16px;align-items:start}\n"
    ".changes .grid{grid-template-columns:repeat(auto-fill,minmax(min(100%,770px),1fr))}\n"
    ".card{background:#fff;border:1px solid #dde1e6;border-radius:6px;padding:10px;"
    "overflow-wrap:anywhere;min-width:0}\n"
    ".change{border-left:4px solid #d0453a}\n"
    ".thumb{display:flex;align-items:center;justify-content:center;min-height:262px}\n"
    ".thumb img{display:block;max-width:100%;height:auto;outline:1px solid #e4e7eb}\n"
    ".ph{box-sizing:border-box;width:340px;max-width:100%;height:200px;padding:12px;"
    "display:flex;align-items:center;justify-content:center;text-align:center;color:#555;"
    "font-size:13px;border:1px dashed #c3c8cf;background:#f6f7f9}\n"
    "h3{font-size:15px;margin:8px 0 2px}\n"
    ".meta{color:#555;font-size:12px;margin:0 0 4px}\n"
    ".title{font-style:italic;margin:0 0 6px}\n"
    ".note{color:#8a4b00}\n"
    "table.kv{border-collapse:collapse;width:100%;margin:6px 0 0;font-size:12px}\n"
    "table.kv caption{text-align:left;font-weight:600;color:#444;padding:2px 0}\n"
    "table.kv th{text-align:left;font-weight:normal;color:#555;padding:1px 10px 1px 2px;"
    "vertical-align:top;width:1%;white-space:nowrap}\n"
    "table.kv td{padding:1px 2px;font-family:ui-monospace,\"DejaVu Sans Mono\",Menlo,"
    "Consolas,monospace}\n"
    "table.kv tr:nth-child(odd){background:#f6f7f9}\n"
    ".warn{margin:8px 0 0;padding:4px 8px 4px 24px;font-size:12px;color:#7a4300;"
    "background:#fff5e0;border-left:3px solid #f0a020}\n"
    ".files{margin:8px 0 0;font-size:12px}.files a{margin-right:6px}\n"
    ".missing{color:#999;margin-right:6px}\n"
    ".badge{display:inline-block;padding:0 7px;border-radius:9px;font-size:11px;"
    "font-weight:normal;vertical-align:1px;background:#e6e8eb;color:#333}\n"
    ".badge.changed{background:#fde1df;color:#a3261c}.badge.new{background:#dcecff;"
    "color:#0b4f94}.badge.within{background:#e4f4e4;color:#256325}\n"
    ".badge.identical{background:#eef0f2;color:#666}\n"
    ".body{display:flex;flex-wrap:wrap;gap:8px 20px}\n"
    ".pair{display:flex;flex-wrap:wrap;gap:12px}.pair .thumb{min-height:0}\n"
    ".details{flex:1 1 300px;min-width:0}\n"
    "figure{margin:0}figcaption{font-size:12px;color:#555;text-align:center}\n";

static void put_page(struct page *p, const struct scene_page *scenes, size_t n,
                     const struct compare *cmp)
{
    size_t items = 0;
    for (size_t i = 0; i < n; i++)
        items += (size_t)cJSON_GetArraySize(scene_items(&scenes[i]));
    put(p, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
           "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
           "<meta name=\"generator\" content=\"apogee " APOGEE_VERSION "\">\n"
           "<title>apogee gallery</title>\n<style>\n");
    put(p, css);
    put(p, "</style>\n</head>\n<body>\n<header><h1>apogee gallery</h1>");
    putf(p, "<p>%zu scene%s, %zu item%s \xC2\xB7 apogee " APOGEE_VERSION "</p><nav>", n,
         n == 1 ? "" : "s", items, items == 1 ? "" : "s");
    if (cmp->root)
        put(p, "<a href=\"#changes\">Changed since the baseline</a>");
    for (size_t i = 0; i < n; i++) {
        putf(p, "<a href=\"#scene-%zu\">", i);
        put_text(p, scenes[i].stem, 80);
        put(p, "</a>");
    }
    put(p, "</nav></header>\n");
    if (cmp->root)
        put_changes(p, cmp, scenes, n);
    for (size_t i = 0; i < n; i++)
        put_scene(p, &scenes[i], i, cmp);
    put(p, "</body>\n</html>\n");
}

/* p as out/index.html: a new temporary file beside it (never through a
 * link), renamed over it, so the page is the old one or the new one. */
static int write_page(int out, const char *out_shown, const struct page *p, struct ap_err *err)
{
    char tmp[64];
    snprintf(tmp, sizeof tmp, ".index.html.tmp-%ld", (long)getpid());
    int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
    int fd = openat(out, tmp, flags, 0666);
    if (fd < 0 && errno == EEXIST) {
        /* Left by a killed run that had this process id: only a run with
         * this id writes that name, and no other is running now. */
        unlinkat(out, tmp, 0);
        fd = openat(out, tmp, flags, 0666);
    }
    if (fd < 0)
        return ap_fail(err, "%s/%s: cannot create: %s", out_shown, tmp, strerror(errno));
    size_t done = 0;
    while (done < p->n) {
        ssize_t k = write(fd, p->s + done, p->n - done);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0) {
            int e = errno;
            close(fd);
            unlinkat(out, tmp, 0);
            return ap_fail(err, "%s/%s: cannot write: %s", out_shown, tmp, strerror(e));
        }
        done += (size_t)k;
    }
    if (close(fd)) {
        int e = errno;
        unlinkat(out, tmp, 0);
        return ap_fail(err, "%s/%s: cannot write: %s", out_shown, tmp, strerror(e));
    }
    if (renameat(out, tmp, out, "index.html")) {
        int e = errno;
        unlinkat(out, tmp, 0);
        return ap_fail(err, "%s/index.html: cannot replace it: %s", out_shown, strerror(e));
    }
    return 0;
}

int gallery_write(const char *out, const char *const *stems, size_t n, int with_compare,
                  struct ap_err *err)
{
    int dir = open(out, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0)
        return ap_fail(err, "%s: cannot open the output folder: %s", out, strerror(errno));
    struct scene_page *scenes = ap_calloc(n ? n : 1, sizeof *scenes);
    for (size_t i = 0; i < n; i++)
        scene_open(&scenes[i], dir, out, stems[i]);
    struct compare cmp = {NULL, -1, {""}};
    if (with_compare)
        compare_open(&cmp, dir, out, scenes, n);
    struct page p = {0};
    put_page(&p, scenes, n, &cmp);
    int rc = write_page(dir, out, &p, err);
    free(p.s);
    for (size_t i = 0; i < n; i++)
        scene_close(&scenes[i]);
    free(scenes);
    if (cmp.dir >= 0)
        close(cmp.dir);
    cJSON_Delete(cmp.root);
    close(dir);
    return rc;
}
