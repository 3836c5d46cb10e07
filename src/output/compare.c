/* --compare DIR: this run's summary.json files against a baseline run's.
 *
 * The summaries are the comparison's source of truth: two files whose
 * recorded SHA-256 agree are identical without being read, so a baseline
 * may be summaries alone (a CI artefact). Only where the hashes differ (or
 * one is not recorded) are the files opened: PNGs decoded and compared in
 * pixels, an animation's folder frame by frame, a CSV field by field, and
 * anything else (PDF, SVG, EPS, MP4) is changed. Every file is opened
 * relative to a descriptor of its scene folder with O_NOFOLLOW, and every
 * name taken from a summary must be a plain file name, so a baseline can
 * never make the comparison read outside BASE/SCENE or follow a link.
 */
#include "output/compare.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "apogee_config.h"
#include "core/vec.h"
#include "output/stage.h"
#include "output/summary.h"
#include "png/png_read.h"
#include "png/png_write.h"

/* The largest summary.json or CSV read: far above what apogee writes, and
 * a bound on what a damaged baseline can make this process allocate. */
#define READ_MAX ((size_t)512 << 20)

/* A pixel is highlighted in a diff image when one of its channels differs
 * by more than this (0..255): 0, so a change of a single level still shows
 * (the diff image is only drawn for a PNG beyond --image-tol). */
#define DIFF_THRESHOLD 0

/* Diff images written for one animation: the frames with the largest RMS
 * difference. A changed animation of 100000 frames should not make 100000
 * more files; compare.json still lists every changed frame. */
#define DIFF_FRAMES_MAX 50

/* The highlight of a changed pixel: magenta, a colour apogee's plots do
 * not use and that the faded grey copy can never take. */
static const unsigned char HIGHLIGHT[3] = {255, 0, 255};

/* Ordered: an item or file takes the worst of its parts (identical <
 * within < changed); new and missing are changes of their own. */
enum status { ST_IDENTICAL, ST_WITHIN, ST_CHANGED, ST_NEW, ST_MISSING, ST_COUNT };

static const char *const status_name[ST_COUNT] = {"identical", "within", "changed", "new",
                                                  "missing"};

static enum status worse(enum status a, enum status b)
{
    if (a >= ST_CHANGED || b >= ST_CHANGED)
        return ST_CHANGED;
    return a > b ? a : b;
}

/* ---- small helpers ---- */

/* printf into a new malloc'd string. */
static char *strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *strf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = ap_malloc((size_t)(n < 0 ? 0 : n) + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)(n < 0 ? 0 : n) + 1, fmt, ap);
    va_end(ap);
    return s;
}

/* A growing string, for the table's detail column. */
struct sbuf {
    char *s;
    size_t n, cap;
};

static void sb_printf(struct sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(struct sbuf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0)
            return;
        if (b->s && (size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        b->cap = (b->cap + (size_t)k + 1) * 2;
        b->s = ap_realloc(b->s, b->cap);
    }
}

static void sb_putc(struct sbuf *b, char ch)
{
    if (b->n + 2 > b->cap) {
        b->cap = (b->cap + 2) * 2;
        b->s = ap_realloc(b->s, b->cap);
    }
    b->s[b->n++] = ch;
    b->s[b->n] = 0;
}

/* A deep copy of a parsed value whose numbers print round-trippably. */
static cJSON *json_copy(const cJSON *v)
{
    if (cJSON_IsNumber(v))
        return summary_json_number(v->valuedouble);
    if (cJSON_IsArray(v) || cJSON_IsObject(v)) {
        cJSON *c = cJSON_IsArray(v) ? cJSON_CreateArray() : cJSON_CreateObject();
        const cJSON *e;
        cJSON_ArrayForEach(e, v) {
            if (cJSON_IsArray(v))
                cJSON_AddItemToArray(c, json_copy(e));
            else
                cJSON_AddItemToObject(c, e->string, json_copy(e));
        }
        return c;
    }
    return cJSON_Duplicate(v, 1);
}

/* Whether s is a plain file name, safe to open in a scene folder: no
 * folder part, no "." or "..", not hidden (a run's temporary names are). */
static int plain_name(const char *s)
{
    size_t n = strlen(s);
    return n > 0 && n < NAME_MAX && s[0] != '.' && !strchr(s, '/');
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcasecmp(s + n - k, suffix) == 0;
}

/* The whole regular file dirfd/rel (never through a symlink), NUL
 * terminated, into *out (malloc'd). 0, or -1 with err naming `shown` and
 * errno kept (ENOENT: there is none). */
static int slurp(int dirfd, const char *rel, const char *shown, char **out, size_t *len,
                 struct ap_err *err)
{
    *out = NULL;
    *len = 0;
    int fd = openat(dirfd, rel, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        ap_fail(err, "%s: cannot open: %s", shown,
                e == ELOOP ? "is a symbolic link, which is not followed" : strerror(e));
        errno = e;
        return -1;
    }
    struct stat sb;
    int e = 0;
    if (fstat(fd, &sb) != 0)
        e = errno;
    else if (!S_ISREG(sb.st_mode))
        e = EINVAL;
    else if ((uintmax_t)sb.st_size > READ_MAX)
        e = EFBIG;
    if (e) {
        close(fd);
        ap_fail(err, "%s: %s", shown,
                e == EINVAL ? "not a regular file"
                : e == EFBIG ? "larger than the 512 MiB apogee reads" : strerror(e));
        errno = e;
        return -1;
    }
    size_t cap = (size_t)sb.st_size + 1, n = 0;
    char *buf = ap_malloc(cap);
    for (;;) {
        if (n + 1 >= cap) { /* the file grew while it was read */
            if (cap > READ_MAX)
                break;
            buf = ap_realloc(buf, cap *= 2);
        }
        ssize_t k = read(fd, buf + n, cap - n - 1);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0) {
            e = errno;
            break;
        }
        if (k == 0)
            break;
        n += (size_t)k;
    }
    close(fd);
    if (e) {
        free(buf);
        ap_fail(err, "%s: cannot read: %s", shown, strerror(e));
        errno = e;
        return -1;
    }
    buf[n] = 0;
    *out = buf;
    *len = n;
    return 0;
}

/* Whether regular files a/name and b/name hold the same bytes: 1, 0, or -1
 * when either cannot be read (note says why). */
static int same_bytes(int a, int b, const char *name, char *note, size_t nn)
{
    int fa = openat(a, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    int fb = fa < 0 ? -1 : openat(b, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fa < 0 || fb < 0) {
        snprintf(note, nn, "cannot read %s's file: %s", fa < 0 ? "this run" : "the baseline",
                 strerror(errno));
        if (fa >= 0)
            close(fa);
        return -1;
    }
    struct stat sa, sb;
    int same = fstat(fa, &sa) == 0 && fstat(fb, &sb) == 0 && S_ISREG(sa.st_mode) &&
               S_ISREG(sb.st_mode) && sa.st_size == sb.st_size;
    unsigned char ba[1 << 14], bb[1 << 14];
    while (same) {
        ssize_t ka = read(fa, ba, sizeof ba);
        if (ka <= 0) {
            same = ka == 0;
            break;
        }
        ssize_t kb = 0;
        while (kb < ka) { /* regular files read in full, short reads aside */
            ssize_t k = read(fb, bb + kb, (size_t)(ka - kb));
            if (k <= 0)
                break;
            kb += k;
        }
        same = kb == ka && memcmp(ba, bb, (size_t)ka) == 0;
    }
    close(fa);
    close(fb);
    return same;
}

/* ---- the comparison's state ---- */

/* One line of the table: an item that is not identical. */
struct row {
    enum status s;
    char *what;   /* SCENE/NAME */
    char *detail; /* what differs, short */
};

struct cmp {
    const struct compare_opts *o;
    const char *out;
    char *base;        /* o->base without trailing slashes, for messages */
    struct stage st;   /* OUT/compare, written privately */
    cJSON *items;      /* compare.json's "items" */
    size_t count[ST_COUNT];
    AP_VEC(struct row) rows;
    /* The scene being compared. */
    const char *stem;
    int new_fd, base_fd; /* OUT/STEM and BASE/STEM (-1: no baseline folder) */
    int stem_made;       /* OUT/compare/STEM exists */
    double dpi;          /* the item's, for its diff images' pHYs */
};

/* "OUT/STEM/rel" or "BASE/STEM/rel", for messages (malloc'd). */
static char *shown_new(const struct cmp *c, const char *rel)
{
    return strf("%s/%s/%s", c->out, c->stem, rel);
}

static char *shown_base(const struct cmp *c, const char *rel)
{
    return strf("%s/%s/%s", c->base, c->stem, rel);
}

/* ---- pixels ---- */

struct pixdiff {
    int decoded;  /* both read and the same size: rms, max and pixels hold */
    double rms;   /* over every R, G and B difference, 0..255 */
    int max;      /* the largest channel difference */
    size_t pixels; /* pixels with a channel beyond DIFF_THRESHOLD */
    const char *by; /* what told: "bytes", "image data" or "pixels" */
    char note[AP_ERR_MSG];
};

/* Chunks that leave the decoded pixels as they are: text (the Source
 * names the scene file's path, the Software the version), time stamps and
 * the resolution. */
static int cosmetic_chunk(const unsigned char *type)
{
    static const char *const names[] = {"tEXt", "zTXt", "iTXt", "tIME", "pHYs"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (memcmp(type, names[i], 4) == 0)
            return 1;
    return 0;
}

/* The next chunk of the PNG p (n bytes) from *pos that is not cosmetic,
 * its CRC checked: *chunk and *len span its type and data. 1, 0 at IEND,
 * -1 when the file is not well formed. */
static int next_chunk(const unsigned char *p, size_t n, size_t *pos, const unsigned char **chunk,
                      size_t *len)
{
    for (;;) {
        if (n - *pos < 12)
            return -1;
        const unsigned char *c = p + *pos;
        size_t l = (size_t)c[0] << 24 | (size_t)c[1] << 16 | (size_t)c[2] << 8 | c[3];
        if (l > n - *pos - 12)
            return -1;
        *pos += 12 + l;
        if (cosmetic_chunk(c + 4))
            continue;
        const unsigned char *crc = c + 8 + l;
        unsigned long want = (unsigned long)crc[0] << 24 | (unsigned long)crc[1] << 16 |
                             (unsigned long)crc[2] << 8 | crc[3];
        if (crc32(crc32(0, NULL, 0), c + 4, (uInt)(l + 4)) != want)
            return -1;
        *chunk = c + 4;
        *len = l + 4;
        return memcmp(c + 4, "IEND", 4) == 0 ? 0 : 1;
    }
}

/* Whether two PNGs hold the same image without decoding them: every chunk
 * but the cosmetic ones equal, in order (the same pixels at the same zlib
 * level give the same IDAT). 0 when they differ or it cannot tell. */
static int png_same_image(const unsigned char *a, size_t na, const unsigned char *b, size_t nb)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (na < 8 || nb < 8 || memcmp(a, sig, 8) || memcmp(b, sig, 8))
        return 0;
    size_t pa = 8, pb = 8;
    for (;;) {
        const unsigned char *ca, *cb;
        size_t la, lb;
        int ka = next_chunk(a, na, &pa, &ca, &la), kb = next_chunk(b, nb, &pb, &cb, &lb);
        if (ka < 0 || kb < 0 || ka != kb || la != lb || memcmp(ca, cb, la) != 0)
            return 0;
        if (ka == 0)
            return 1;
    }
}

/* Make OUT/compare/STEM (once a scene) and, with sub, STEM/sub. */
static int diff_folder(struct cmp *c, const char *sub, struct ap_err *err)
{
    if (!c->stem_made) {
        if (stage_mkdir(&c->st, c->stem, err))
            return -1;
        c->stem_made = 1;
    }
    if (!sub)
        return 0;
    char *rel = strf("%s/%s", c->stem, sub);
    int rc = stage_mkdir(&c->st, rel, err);
    free(rel);
    return rc;
}

/* The diff image: changed pixels in HIGHLIGHT, the rest a grey copy of the
 * new image faded 75% toward white, so the highlight stands out and the
 * plot's shapes still say where it is. */
static int write_diff(struct cmp *c, const struct pngin_image *nw, const struct pngin_image *bs,
                      const char *diff_rel, struct ap_err *err)
{
    size_t npx = (size_t)nw->width * (size_t)nw->height;
    unsigned char *rgb = ap_malloc(npx * 3);
    for (size_t i = 0; i < npx; i++) {
        const unsigned char *a = nw->rgba + 4 * i, *b = bs->rgba + 4 * i;
        int d = 0;
        for (int k = 0; k < 3; k++)
            d = abs(a[k] - b[k]) > d ? abs(a[k] - b[k]) : d;
        unsigned char *p = rgb + 3 * i;
        if (d > DIFF_THRESHOLD) {
            memcpy(p, HIGHLIGHT, 3);
        } else {
            int luma = (299 * a[0] + 587 * a[1] + 114 * a[2] + 500) / 1000;
            p[0] = p[1] = p[2] = (unsigned char)((luma + 3 * 255 + 2) / 4);
        }
    }
    char shown[4400];
    stage_shown(&c->st, diff_rel, shown, sizeof shown);
    char *source = strf("compare: %s/%s against %s", c->out, c->stem, c->base);
    struct pngout_pixels px = {rgb, nw->width, nw->height, 3, 0};
    struct pngout_meta meta = {c->dpi, "apogee " APOGEE_VERSION, source, 6};
    int rc = pngout_write(c->st.fd, diff_rel, shown, &px, &meta, err);
    free(source);
    free(rgb);
    return rc;
}

/* Compare the PNGs new_dir/name and base_dir/name into d: identical when
 * the same bytes; within when the same image data (png_same_image), the
 * same pixels decoded, or an RMS within --image-tol; else changed. With
 * diff_rel a changed pair of the same size also gets its diff image there.
 * -1 when the diff image cannot be written (an I/O error of this run). */
static int png_compare(struct cmp *c, int new_dir, int base_dir, const char *name,
                       const char *shown_n, const char *shown_b, const char *diff_rel,
                       struct pixdiff *d, enum status *s, struct ap_err *err)
{
    memset(d, 0, sizeof *d);
    *s = ST_CHANGED;
    struct ap_err e;
    /* The sizes first, from the headers: a pair of other sizes is changed
     * without reading either whole (200 frames of 8192 x 8192 took 104 s). */
    int wa, ha, wb, hb;
    if (pngin_size(new_dir, name, shown_n, &wa, &ha, &e) ||
        pngin_size(base_dir, name, shown_b, &wb, &hb, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        return 0;
    }
    if (wa != wb || ha != hb) {
        d->by = "pixels";
        snprintf(d->note, sizeof d->note, "size %dx%d, the baseline's %dx%d", wa, ha, wb, hb);
        return 0;
    }
    /* Read whole first: most pairs are the same bytes, or differ only in
     * their text (a scene file at another path), and need no decoding. */
    char *fa, *fb = NULL;
    size_t la, lb;
    if (slurp(new_dir, name, shown_n, &fa, &la, &e) ||
        slurp(base_dir, name, shown_b, &fb, &lb, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        free(fa);
        return 0;
    }
    int same = la == lb && memcmp(fa, fb, la) == 0;
    int image = same || png_same_image((unsigned char *)fa, la, (unsigned char *)fb, lb);
    free(fa);
    free(fb);
    if (image) {
        d->decoded = 1;
        d->by = same ? "bytes" : "image data";
        *s = same ? ST_IDENTICAL : ST_WITHIN;
        return 0;
    }
    d->by = "pixels";
    struct pngin_image a, b;
    if (pngin_read(new_dir, name, shown_n, &a, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        return 0;
    }
    if (pngin_read(base_dir, name, shown_b, &b, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        pngin_free(&a);
        return 0;
    }
    int rc = 0;
    if (a.width != b.width || a.height != b.height) {
        snprintf(d->note, sizeof d->note, "size %dx%d, the baseline's %dx%d", a.width,
                 a.height, b.width, b.height);
    } else {
        size_t npx = (size_t)a.width * (size_t)a.height;
        uint64_t sq = 0; /* at most 8192^2 * 3 * 255^2 < 2^64 */
        for (size_t i = 0; i < npx; i++) {
            int m = 0;
            for (int k = 0; k < 3; k++) {
                int v = abs(a.rgba[4 * i + k] - b.rgba[4 * i + k]);
                sq += (uint64_t)(v * v);
                m = v > m ? v : m;
            }
            d->max = m > d->max ? m : d->max;
            d->pixels += m > DIFF_THRESHOLD;
        }
        d->decoded = 1;
        d->rms = sqrt((double)sq / ((double)npx * 3));
        *s = d->max == 0 || d->rms <= c->o->image_tol ? ST_WITHIN : ST_CHANGED;
        if (*s == ST_CHANGED && diff_rel)
            rc = diff_folder(c, NULL, err) ? -1 : write_diff(c, &a, &b, diff_rel, err);
    }
    pngin_free(&a);
    pngin_free(&b);
    return rc;
}

static void add_pixdiff(cJSON *o, const struct pixdiff *d)
{
    if (d->decoded) {
        cJSON_AddItemToObject(o, "rms", summary_json_number(d->rms));
        cJSON_AddNumberToObject(o, "max", d->max);
        cJSON_AddNumberToObject(o, "pixels", (double)d->pixels);
    }
    if (d->note[0])
        cJSON_AddStringToObject(o, "note", d->note);
}

/* ---- CSV ---- */

/* A cursor over RFC 4180 text: fields, quoted or not, and '#' lines (the
 * header comments apogee writes), each a single field. */
struct csv {
    const char *p, *end;
    int line;     /* of the record being read, from 1 */
    int fresh;    /* at the start of a record */
    struct sbuf field;
};

enum { CSV_END, CSV_FIELD, CSV_LAST, CSV_COMMENT };

/* The next field into cur->field: CSV_FIELD (a comma follows), CSV_LAST
 * (it ends its record), CSV_COMMENT (a whole '#' line) or CSV_END. */
static int csv_next(struct csv *cur)
{
    cur->field.n = 0;
    sb_printf(&cur->field, "%s", ""); /* an empty field, NUL-terminated */
    if (cur->p >= cur->end)
        return CSV_END;
    if (cur->fresh && *cur->p == '#') {
        const char *nl = memchr(cur->p, '\n', (size_t)(cur->end - cur->p));
        const char *stop = nl ? nl : cur->end;
        sb_printf(&cur->field, "%.*s", (int)(stop - cur->p), cur->p);
        cur->p = nl ? nl + 1 : cur->end;
        cur->line++;
        return CSV_COMMENT;
    }
    cur->fresh = 0;
    int quoted = cur->p < cur->end && *cur->p == '"';
    if (quoted)
        cur->p++;
    while (cur->p < cur->end) {
        char ch = *cur->p;
        if (quoted && ch == '"') {
            if (cur->p + 1 < cur->end && cur->p[1] == '"') {
                sb_putc(&cur->field, '"');
                cur->p += 2;
                continue;
            }
            quoted = 0;
            cur->p++;
            continue;
        }
        if (!quoted && (ch == ',' || ch == '\n' || ch == '\r'))
            break;
        if (ch == '\n')
            cur->line++;
        sb_putc(&cur->field, ch);
        cur->p++;
    }
    if (cur->p < cur->end && *cur->p == ',') {
        cur->p++;
        return CSV_FIELD;
    }
    if (cur->p < cur->end && *cur->p == '\r')
        cur->p++;
    if (cur->p < cur->end && *cur->p == '\n')
        cur->p++;
    cur->line++;
    cur->fresh = 1;
    return CSV_LAST;
}

/* A whole field that is a number, into *v. */
static int csv_number(const char *s, double *v)
{
    char *end;
    if (!*s)
        return 0;
    errno = 0;
    *v = strtod(s, &end);
    return *end == 0;
}

/* A comment line without the program's version ("# apogee 0.1.0: ..."):
 * a newer apogee writing the same samples is not a change. */
static const char *unversioned(const char *s)
{
    if (strncmp(s, "# apogee ", 9) != 0)
        return s;
    size_t n = strcspn(s + 9, ": "); /* the version: one word, then the colon */
    return s[9 + n] == ':' ? s + 9 + n : s;
}

/* |a - b| <= rtol * max(|a|, |b|): the relative difference into *rel (0
 * when equal, infinity when one is not finite). */
static enum status num_cmp(double a, double b, double rtol, double *rel)
{
    *rel = 0;
    if (a == b || (isnan(a) && isnan(b)))
        return ST_IDENTICAL;
    if (!isfinite(a) || !isfinite(b)) {
        *rel = INFINITY;
        return ST_CHANGED;
    }
    double m = fmax(fabs(a), fabs(b)); /* > 0: a != b */
    double d = fabs(a - b);            /* may overflow to inf: changed */
    *rel = d / m;
    return d <= rtol * m ? ST_WITHIN : ST_CHANGED;
}

/* Two CSVs whose bytes differ, field by field: numbers within rtol are
 * within, any other difference (text, a field or record more or less) is
 * changed; fo gets rows, differing fields, the largest relative difference
 * and where the first change is. */
static enum status csv_compare(const char *a, size_t na, const char *b, size_t nb, double rtol,
                               cJSON *fo)
{
    struct csv x = {a, a + na, 1, 1, {0}}, y = {b, b + nb, 1, 1, {0}};
    enum status s = ST_IDENTICAL;
    size_t rows = 0, differ = 0;
    double worst = 0;
    char at[128] = "";
    for (int field = 1;;) {
        int line = x.line;
        int kx = csv_next(&x), ky = csv_next(&y);
        if (kx == CSV_END && ky == CSV_END)
            break;
        enum status f = ST_IDENTICAL;
        double rel = 0, vx, vy;
        if (kx != ky) {
            f = ST_CHANGED;
        } else if (kx == CSV_COMMENT) {
            f = strcmp(unversioned(x.field.s), unversioned(y.field.s)) ? ST_CHANGED
                                                                       : ST_IDENTICAL;
        } else if (csv_number(x.field.s, &vx) && csv_number(y.field.s, &vy)) {
            f = num_cmp(vx, vy, rtol, &rel);
        } else if (strcmp(x.field.s, y.field.s) != 0) {
            f = ST_CHANGED;
        }
        if (f != ST_IDENTICAL) {
            differ++;
            if (f == ST_CHANGED && s != ST_CHANGED)
                snprintf(at, sizeof at, "line %d, field %d%s", line, field,
                         kx == ky ? ""
                         : kx == CSV_END || ky == CSV_END ? ": one file ends first"
                                                          : ": the records have different fields");
            if (isfinite(rel) && rel > worst)
                worst = rel;
            s = worse(s, f);
        }
        if (kx != ky)
            break; /* the two no longer line up: nothing further is meaningful */
        if (kx == CSV_LAST || kx == CSV_COMMENT) {
            rows++;
            field = 1;
        } else {
            field++;
        }
    }
    free(x.field.s);
    free(y.field.s);
    cJSON_AddNumberToObject(fo, "rows", (double)rows);
    cJSON_AddNumberToObject(fo, "fields_differ", (double)differ);
    cJSON_AddItemToObject(fo, "max_rel", summary_json_number(worst));
    if (at[0])
        cJSON_AddStringToObject(fo, "at", at);
    /* The bytes differ, so equal fields are at best within. */
    return s == ST_IDENTICAL ? ST_WITHIN : s;
}

/* ---- one file of an item ---- */

/* A recorded SHA-256 of item entry e for file name, when it looks like one. */
static const char *hash_of(const cJSON *e, const char *name)
{
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(e,
                                                                                    "sha256"),
                                                      name);
    return cJSON_IsString(h) && strlen(h->valuestring) == 64 ? h->valuestring : NULL;
}

/* The regular-file names of folder dir/name (not hidden), sorted; -1 with
 * errno when it cannot be opened as a folder. */
typedef AP_VEC(char *) names_t;

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int list_folder(int dir, const char *name, names_t *out, int *fd_out)
{
    int fd = dir < 0 ? -1 : openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (dir < 0)
        errno = ENOENT;
    if (fd < 0)
        return -1;
    int lfd = dup(fd);
    DIR *d = lfd < 0 ? NULL : fdopendir(lfd);
    if (!d) {
        int e = errno;
        if (lfd >= 0)
            close(lfd);
        close(fd);
        errno = e;
        return -1;
    }
    for (struct dirent *e; (e = readdir(d));)
        if (e->d_name[0] != '.')
            ap_vec_push(out, ap_strdup(e->d_name));
    closedir(d);
    if (out->n)
        qsort(out->v, out->n, sizeof *out->v, by_name);
    *fd_out = fd;
    return 0;
}

static void free_names(names_t *v)
{
    for (size_t i = 0; i < v->n; i++)
        free(v->v[i]);
    ap_vec_free(v);
}

/* A frame of an animation that is not identical. */
struct frame {
    char *name;
    enum status s;
    struct pixdiff d;
    char *diff; /* its diff image, relative to OUT/compare, or NULL */
};

/* Most different first: the frames that get diff images. */
static int by_rms(const void *a, const void *b)
{
    const struct frame *x = *(const struct frame *const *)a, *y = *(const struct frame *const *)b;
    if (x->d.rms != y->d.rms)
        return x->d.rms < y->d.rms ? 1 : -1;
    return strcmp(x->name, y->name);
}

/* An animation's folder, frame by frame (by name: a frame on one side only
 * is a change). The DIFF_FRAMES_MAX most different changed frames get diff
 * images in OUT/compare/STEM/NAME/. */
static int compare_folder(struct cmp *c, const char *name, cJSON *fo, enum status *out,
                          struct ap_err *err)
{
    names_t na = {0}, nb = {0};
    int fa = -1, fb = -1;
    *out = ST_CHANGED;
    cJSON_AddStringToObject(fo, "by", "frames");
    if (list_folder(c->new_fd, name, &na, &fa) || list_folder(c->base_fd, name, &nb, &fb)) {
        char *note = strf("cannot read %s's folder: %s", fa < 0 ? "this run" : "the baseline",
                          errno == ELOOP || errno == ENOTDIR ? "not a folder (or a link)"
                                                             : strerror(errno));
        cJSON_AddStringToObject(fo, "note", note);
        free(note);
        free_names(&na);
        free_names(&nb);
        if (fa >= 0)
            close(fa);
        return 0;
    }
    AP_VEC(struct frame) fr = {0};
    size_t i = 0, j = 0, total = 0, counts[ST_COUNT] = {0};
    enum status s = ST_IDENTICAL;
    char *sn = shown_new(c, name), *sb = shown_base(c, name);
    while (i < na.n || j < nb.n) {
        int k = i == na.n ? 1 : j == nb.n ? -1 : strcmp(na.v[i], nb.v[j]);
        struct frame f = {.name = k <= 0 ? na.v[i] : nb.v[j], .s = ST_IDENTICAL};
        if (k < 0) {
            f.s = ST_NEW;
        } else if (k > 0) {
            f.s = ST_MISSING;
        } else {
            if (ends_with(f.name, ".png")) {
                char *a = strf("%s/%s", sn, f.name), *b = strf("%s/%s", sb, f.name);
                png_compare(c, fa, fb, f.name, a, b, NULL, &f.d, &f.s, err);
                free(a);
                free(b);
            } else if (same_bytes(fa, fb, f.name, f.d.note, sizeof f.d.note) != 1) {
                f.s = ST_CHANGED;
            }
        }
        i += k <= 0;
        j += k >= 0;
        total++;
        counts[f.s]++;
        s = worse(s, f.s);
        if (f.s != ST_IDENTICAL) {
            f.name = ap_strdup(f.name);
            ap_vec_push(&fr, f);
        }
    }
    /* Diff images for the worst changed frames. */
    struct frame **worst = ap_calloc(fr.n, sizeof *worst);
    size_t nw = 0;
    for (size_t k = 0; k < fr.n; k++)
        if (fr.v[k].s == ST_CHANGED && fr.v[k].d.decoded)
            worst[nw++] = &fr.v[k];
    if (nw)
        qsort(worst, nw, sizeof *worst, by_rms);
    size_t ndiff = nw < DIFF_FRAMES_MAX ? nw : DIFF_FRAMES_MAX;
    int rc = ndiff ? diff_folder(c, name, err) : 0;
    for (size_t k = 0; k < ndiff && !rc; k++) {
        struct frame *f = worst[k];
        size_t stem_len = strlen(f->name) - 4; /* ".png" */
        f->diff = strf("%s/%s/%.*s.diff.png", c->stem, name, (int)stem_len, f->name);
        char *a = strf("%s/%s", sn, f->name), *b = strf("%s/%s", sb, f->name);
        enum status again;
        rc = png_compare(c, fa, fb, f->name, a, b, f->diff, &f->d, &again, err);
        free(a);
        free(b);
    }
    /* The folder's own "diff": its most different frame's, so a reader
     * that shows one image an item finds one. */
    if (ndiff && !rc)
        cJSON_AddStringToObject(fo, "diff", worst[0]->diff);
    free(worst);
    /* The report: counts, the worst difference, every frame not identical. */
    double rms = 0;
    int max = 0;
    cJSON *list = cJSON_CreateArray();
    for (size_t k = 0; k < fr.n; k++) {
        struct frame *f = &fr.v[k];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "file", f->name);
        cJSON_AddStringToObject(o, "status", status_name[f->s]);
        add_pixdiff(o, &f->d);
        if (f->diff)
            cJSON_AddStringToObject(o, "diff", f->diff);
        cJSON_AddItemToArray(list, o);
        if (f->d.decoded) {
            rms = fmax(rms, f->d.rms);
            max = f->d.max > max ? f->d.max : max;
        }
        free(f->name);
        free(f->diff);
    }
    cJSON_AddNumberToObject(fo, "frames", (double)total);
    for (int k = ST_WITHIN; k < ST_COUNT; k++) {
        char key[32];
        snprintf(key, sizeof key, "frames_%s", status_name[k]);
        cJSON_AddNumberToObject(fo, key, (double)counts[k]);
    }
    cJSON_AddItemToObject(fo, "rms", summary_json_number(rms));
    cJSON_AddNumberToObject(fo, "max", max);
    cJSON_AddNumberToObject(fo, "diffs", (double)ndiff);
    cJSON_AddBoolToObject(fo, "diffs_capped", nw > ndiff);
    cJSON_AddItemToObject(fo, "frame_files", list);
    ap_vec_free(&fr);
    free(sn);
    free(sb);
    free_names(&na);
    free_names(&nb);
    close(fa);
    close(fb);
    *out = s;
    return rc;
}

/* File `name` that both runs list, into fo: identical by the recorded
 * hashes without reading it; else by its content. */
static int compare_file(struct cmp *c, const char *name, const char *hn, const char *hb,
                        cJSON *fo, enum status *out, struct ap_err *err)
{
    *out = ST_IDENTICAL;
    if (hn && hb && strcasecmp(hn, hb) == 0) {
        cJSON_AddStringToObject(fo, "by", "sha256");
        return 0;
    }
    struct stat sb;
    if (fstatat(c->new_fd, name, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(sb.st_mode))
        return compare_folder(c, name, fo, out, err);
    char note[AP_ERR_MSG] = "";
    int same = -1, png = ends_with(name, ".png");
    if (c->base_fd < 0)
        snprintf(note, sizeof note, "the baseline has no folder %s/%s", c->base, c->stem);
    else if ((hn && hb) || png) /* the hashes differ, or png_compare reads it */
        same = 0;
    else
        same = same_bytes(c->new_fd, c->base_fd, name, note, sizeof note);
    int rc = 0;
    if (same == 1) {
        cJSON_AddStringToObject(fo, "by", "bytes");
    } else if (same < 0) {
        *out = ST_CHANGED;
        cJSON_AddStringToObject(fo, "by", "bytes");
        cJSON_AddStringToObject(fo, "note", note);
    } else if (png) {
        struct pixdiff d;
        char *sn = shown_new(c, name), *sbase = shown_base(c, name);
        char *diff = strf("%s/%.*s.diff.png", c->stem, (int)strlen(name) - 4, name);
        rc = png_compare(c, c->new_fd, c->base_fd, name, sn, sbase, diff, &d, out, err);
        cJSON_AddStringToObject(fo, "by", d.by ? d.by : "pixels");
        add_pixdiff(fo, &d);
        if (!rc && *out == ST_CHANGED && d.decoded)
            cJSON_AddStringToObject(fo, "diff", diff);
        free(diff);
        free(sn);
        free(sbase);
    } else if (ends_with(name, ".csv")) {
        cJSON_AddStringToObject(fo, "by", "fields");
        char *a, *b, *sn = shown_new(c, name), *sbase = shown_base(c, name);
        size_t la, lb;
        struct ap_err e;
        if (slurp(c->new_fd, name, sn, &a, &la, &e) || slurp(c->base_fd, name, sbase, &b, &lb, &e)) {
            *out = ST_CHANGED;
            cJSON_AddStringToObject(fo, "note", e.msg);
        } else {
            *out = csv_compare(a, la, b, lb, c->o->rtol, fo);
            free(b);
        }
        free(a);
        free(sn);
        free(sbase);
    } else {
        *out = ST_CHANGED; /* PDF, SVG, EPS, MP4: their bytes are what is compared */
        cJSON_AddStringToObject(fo, "by", "bytes");
    }
    return rc;
}

/* ---- quantities and params ---- */

/* The worst difference found inside two values. */
struct vdiff {
    enum status s;
    double rel;   /* the largest relative difference of two numbers */
    char at[160]; /* where the first change is: "R", "extrema[0].t_max" */
};

static void note_at(struct vdiff *d, enum status s, const char *path)
{
    if (s == ST_CHANGED && d->s != ST_CHANGED)
        snprintf(d->at, sizeof d->at, "%s", path);
    else if (s == ST_WITHIN && d->s == ST_IDENTICAL)
        snprintf(d->at, sizeof d->at, "%s", path);
    d->s = worse(d->s, s);
}

/* Compare a (this run) with b (the baseline) under rtol, recursing into
 * arrays and records: a type, length or key that differs is a change. */
static void value_cmp(const cJSON *a, const cJSON *b, double rtol, const char *path,
                      struct vdiff *d)
{
    if (cJSON_IsNumber(a) && cJSON_IsNumber(b)) {
        double rel;
        enum status s = num_cmp(a->valuedouble, b->valuedouble, rtol, &rel);
        if (s != ST_IDENTICAL)
            d->rel = fmax(d->rel, rel);
        note_at(d, s, path);
    } else if ((a->type & 0xff) != (b->type & 0xff)) {
        d->rel = INFINITY;
        note_at(d, ST_CHANGED, path);
    } else if (cJSON_IsString(a)) {
        note_at(d, strcmp(a->valuestring, b->valuestring) ? ST_CHANGED : ST_IDENTICAL, path);
    } else if (cJSON_IsArray(a)) {
        int n = cJSON_GetArraySize(a), m = cJSON_GetArraySize(b);
        const cJSON *x = a->child, *y = b->child;
        for (int i = 0; x && y; i++, x = x->next, y = y->next) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s[%d]", path, i);
            value_cmp(x, y, rtol, sub, d);
        }
        if (n != m) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s: %d values, the baseline's %d", path, n, m);
            d->rel = INFINITY;
            note_at(d, ST_CHANGED, sub);
        }
    } else if (cJSON_IsObject(a)) {
        const cJSON *x;
        cJSON_ArrayForEach(x, a) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s.%s", path, x->string);
            const cJSON *y = cJSON_GetObjectItemCaseSensitive(b, x->string);
            if (y) {
                value_cmp(x, y, rtol, sub, d);
            } else {
                d->rel = INFINITY;
                note_at(d, ST_CHANGED, sub);
            }
        }
        cJSON_ArrayForEach(x, b)
            if (!cJSON_GetObjectItemCaseSensitive(a, x->string)) {
                char sub[sizeof d->at];
                snprintf(sub, sizeof sub, "%s.%s", path, x->string);
                d->rel = INFINITY;
                note_at(d, ST_CHANGED, sub);
            }
    }
    /* null, true, false: equal when their types are */
}

/* The object `key` of item entry e; an empty one when absent, and a note
 * (a change) when it is something else. */
static const cJSON *object_of(const cJSON *e, const char *key, const cJSON *empty, int *bad)
{
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(e, key);
    if (!o)
        return empty;
    if (!cJSON_IsObject(o)) {
        *bad = 1;
        return empty;
    }
    return o;
}

/* Names the table lists of the quantities or params that differ. */
#define TABLE_NAMES 4

/* Every quantity (with rtol) or param (exactly: rtol 0) of the two
 * entries that differs, into list; the worst status, and the first
 * TABLE_NAMES names that differ (quantities with their relative
 * difference) into *names. */
static enum status compare_values(const cJSON *a, const cJSON *b, double rtol, cJSON *list,
                                  int with_status, struct sbuf *names)
{
    enum status s = ST_IDENTICAL;
    int listed = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cJSON *x;
        cJSON_ArrayForEach(x, (pass ? b : a)) {
            const cJSON *y = cJSON_GetObjectItemCaseSensitive(pass ? a : b, x->string);
            if (pass && y)
                continue; /* compared in the first pass */
            const cJSON *nw = pass ? NULL : x, *bs = pass ? x : y;
            struct vdiff d = {ST_IDENTICAL, 0, ""};
            if (nw && bs) {
                value_cmp(nw, bs, rtol, x->string, &d);
            } else {
                d.s = ST_CHANGED;
                d.rel = INFINITY;
                snprintf(d.at, sizeof d.at, "%s: only in %s", x->string,
                         nw ? "this run" : "the baseline");
            }
            if (d.s == ST_IDENTICAL)
                continue;
            s = worse(s, d.s);
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "name", x->string);
            if (with_status)
                cJSON_AddStringToObject(o, "status", status_name[d.s]);
            if (bs)
                cJSON_AddItemToObject(o, "base", json_copy(bs));
            if (nw)
                cJSON_AddItemToObject(o, "new", json_copy(nw));
            if (with_status) {
                cJSON_AddItemToObject(o, "rel", summary_json_number(d.rel));
                cJSON_AddStringToObject(o, "at", d.at);
            }
            cJSON_AddItemToArray(list, o);
            if (listed++ < TABLE_NAMES) {
                sb_printf(names, "%s%.40s", names->n ? ", " : "", x->string);
                if (with_status && isfinite(d.rel))
                    sb_printf(names, " (rel %.2g)", d.rel);
            }
        }
    }
    if (listed > TABLE_NAMES)
        sb_printf(names, " and %d more", listed - TABLE_NAMES);
    return s;
}

/* ---- items ---- */

static const char *string_of(const cJSON *e, const char *key, const char *dflt)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(e, key);
    return cJSON_IsString(v) ? v->valuestring : dflt;
}

/* The file names an entry lists (only plain names: see plain_name). */
static void files_of(const cJSON *e, names_t *out, cJSON *notes, const char *side)
{
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(e, "files");
    if (!f)
        return;
    if (!cJSON_IsArray(f)) {
        char *n = strf("%s's files: not a list", side);
        cJSON_AddItemToArray(notes, cJSON_CreateString(n));
        free(n);
        return;
    }
    const cJSON *x;
    cJSON_ArrayForEach(x, f) {
        if (cJSON_IsString(x) && plain_name(x->valuestring)) {
            int dup = 0;
            for (size_t i = 0; i < out->n && !dup; i++)
                dup = strcmp(out->v[i], x->valuestring) == 0;
            if (!dup)
                ap_vec_push(out, ap_strdup(x->valuestring));
            continue;
        }
        char *n = strf("%s's files: an entry that is not a plain file name is ignored", side);
        cJSON_AddItemToArray(notes, cJSON_CreateString(n));
        free(n);
    }
}

static int has_name(const names_t *v, const char *s)
{
    for (size_t i = 0; i < v->n; i++)
        if (strcmp(v->v[i], s) == 0)
            return 1;
    return 0;
}

/* The table's words for a file's difference. */
static void file_detail(struct sbuf *b, const char *name, const cJSON *fo)
{
    const char *st = string_of(fo, "status", "");
    const cJSON *rms = cJSON_GetObjectItemCaseSensitive(fo, "rms");
    const cJSON *max = cJSON_GetObjectItemCaseSensitive(fo, "max");
    const cJSON *frames = cJSON_GetObjectItemCaseSensitive(fo, "frames");
    sb_printf(b, "%s%s", b->n ? "; " : "", name);
    if (strcmp(st, "new") == 0 || strcmp(st, "missing") == 0) {
        sb_printf(b, " %s", strcmp(st, "new") == 0 ? "only in this run" : "only in the baseline");
        return;
    }
    if (cJSON_IsNumber(frames)) {
        int k = 0;
        static const char *const keys[] = {"frames_changed", "frames_new", "frames_missing"};
        for (int i = 0; i < 3; i++) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(fo, keys[i]);
            k += cJSON_IsNumber(v) ? v->valueint : 0;
        }
        const cJSON *w = cJSON_GetObjectItemCaseSensitive(fo, "frames_within");
        if (k)
            sb_printf(b, " %d of %d frames changed,", k, frames->valueint);
        else
            sb_printf(b, " %d of %d frames within%s", cJSON_IsNumber(w) ? w->valueint : 0,
                      frames->valueint, cJSON_IsNumber(max) && max->valueint ? "," : "");
        if (!k && cJSON_IsNumber(max) && max->valueint == 0)
            sb_printf(b, ", same pixels");
        else if (cJSON_IsRaw(rms) && cJSON_IsNumber(max))
            sb_printf(b, " rms %.3g max %d", strtod(rms->valuestring, NULL), max->valueint);
    } else if (cJSON_IsNumber(max) && max->valueint == 0) {
        sb_printf(b, " same pixels, other bytes");
    } else if (cJSON_IsRaw(rms) && cJSON_IsNumber(max)) {
        sb_printf(b, " rms %.3g max %d", strtod(rms->valuestring, NULL), max->valueint);
    } else if (strcmp(string_of(fo, "by", ""), "fields") == 0 && strcmp(st, "within")) {
        sb_printf(b, " at %s", string_of(fo, "at", "?"));
    } else if (strcmp(string_of(fo, "by", ""), "fields") == 0) {
        const cJSON *rel = cJSON_GetObjectItemCaseSensitive(fo, "max_rel");
        sb_printf(b, " within (rel %.2g)", cJSON_IsRaw(rel) ? strtod(rel->valuestring, NULL) : 0);
    } else {
        sb_printf(b, " %s", strcmp(st, "within") == 0 ? "within" : "differs");
    }
    const char *note = string_of(fo, "note", NULL);
    if (note)
        sb_printf(b, " (%.80s)", note);
}

/* Compare entry nw (this run's, may be NULL: missing) with bs (the
 * baseline's, NULL: new) and add its report. */
static int compare_item(struct cmp *c, const cJSON *nw, const cJSON *bs, struct ap_err *err)
{
    const cJSON *e = nw ? nw : bs;
    const char *name = string_of(e, "name", "?");
    cJSON *io = cJSON_CreateObject();
    cJSON_AddStringToObject(io, "scene", c->stem);
    cJSON_AddStringToObject(io, "name", name);
    cJSON_AddStringToObject(io, "kind", string_of(e, "kind", "?"));
    cJSON *ist = cJSON_AddStringToObject(io, "status", ""); /* set at the end */
    cJSON *files = cJSON_CreateArray(), *quant = cJSON_CreateArray();
    cJSON *params = cJSON_CreateArray(), *notes = cJSON_CreateArray();
    const cJSON *dpi = cJSON_GetObjectItemCaseSensitive(e, "dpi");
    c->dpi = cJSON_IsNumber(dpi) && dpi->valuedouble > 0 && dpi->valuedouble < 1e5
                 ? dpi->valuedouble : 72;
    names_t fn = {0}, fb = {0};
    for (int side = 0; side < 2; side++) {
        const cJSON *h = cJSON_GetObjectItemCaseSensitive(side ? bs : nw, "sha256");
        if (h && !cJSON_IsObject(h))
            cJSON_AddItemToArray(notes, cJSON_CreateString(side ? "the baseline's sha256: not "
                                                                  "an object"
                                                                : "this run's sha256: not an "
                                                                  "object"));
    }
    if (nw)
        files_of(nw, &fn, notes, "this run");
    if (bs)
        files_of(bs, &fb, notes, "the baseline");
    enum status s = !bs ? ST_NEW : !nw ? ST_MISSING : cJSON_GetArraySize(notes) ? ST_CHANGED
                                                                               : ST_IDENTICAL;
    struct sbuf detail = {0};
    int rc = 0;
    /* Files: this run's in order, then the baseline's it no longer has. */
    for (int pass = 0; pass < 2 && !rc; pass++)
        for (size_t i = 0; i < (pass ? fb.n : fn.n) && !rc; i++) {
            const char *f = pass ? fb.v[i] : fn.v[i];
            if (pass && has_name(&fn, f))
                continue;
            cJSON *fo = cJSON_CreateObject();
            cJSON_AddStringToObject(fo, "file", f);
            cJSON *fst = cJSON_AddStringToObject(fo, "status", ""); /* first; set below */
            enum status fs = pass ? ST_MISSING : !has_name(&fb, f) ? ST_NEW : ST_IDENTICAL;
            if (fs == ST_IDENTICAL)
                rc = compare_file(c, f, hash_of(nw, f), hash_of(bs, f), fo, &fs, err);
            cJSON_SetValuestring(fst, status_name[fs]);
            cJSON_AddItemToArray(files, fo);
            if (nw && bs) {
                s = worse(s, fs);
                if (fs != ST_IDENTICAL)
                    file_detail(&detail, f, fo);
            }
        }
    free_names(&fn);
    free_names(&fb);
    if (nw && bs) {
        const char *kn = string_of(nw, "kind", "?"), *kb = string_of(bs, "kind", "?");
        if (strcmp(kn, kb) != 0) {
            char *n = strf("kind: %s, the baseline's %s", kn, kb);
            cJSON_AddItemToArray(notes, cJSON_CreateString(n));
            sb_printf(&detail, "%s%s", detail.n ? "; " : "", n);
            free(n);
            s = ST_CHANGED;
        }
        cJSON *empty = cJSON_CreateObject();
        int bad = 0;
        const cJSON *qn = object_of(nw, "quantities", empty, &bad);
        const cJSON *qb = object_of(bs, "quantities", empty, &bad);
        struct sbuf qnames = {0};
        if (bad) { /* compared with nothing, every quantity would be listed */
            cJSON_AddItemToArray(notes, cJSON_CreateString("quantities: not an object"));
            sb_printf(&detail, "%squantities unreadable", detail.n ? "; " : "");
            s = ST_CHANGED;
        } else {
            s = worse(s, compare_values(qn, qb, c->o->rtol, quant, 1, &qnames));
        }
        if (qnames.n)
            sb_printf(&detail, "%squantities %s", detail.n ? "; " : "", qnames.s);
        free(qnames.s);
        /* Params are reported, not judged: the files and quantities say
         * whether a different input made a different figure. */
        bad = 0;
        const cJSON *pn = object_of(nw, "params", empty, &bad);
        const cJSON *pb = object_of(bs, "params", empty, &bad);
        struct sbuf pnames = {0};
        if (bad)
            cJSON_AddItemToArray(notes, cJSON_CreateString("params: not an object"));
        else
            compare_values(pn, pb, 0, params, 0, &pnames);
        if (pnames.n)
            sb_printf(&detail, "%sparams %s", detail.n ? "; " : "", pnames.s);
        free(pnames.s);
        cJSON_Delete(empty);
    } else {
        sb_printf(&detail, "%s", nw ? "only in this run" : "only in the baseline");
    }
    /* A field of the wrong type (noted) is a change, whatever else agrees. */
    if (cJSON_GetArraySize(notes) && s < ST_CHANGED)
        s = ST_CHANGED;
    cJSON_SetValuestring(ist, status_name[s]);
    cJSON_AddItemToObject(io, "files", files);
    cJSON_AddItemToObject(io, "quantities", quant);
    cJSON_AddItemToObject(io, "params", params);
    cJSON_AddItemToObject(io, "notes", notes);
    cJSON_AddItemToArray(c->items, io);
    c->count[s]++;
    if (s != ST_IDENTICAL)
        ap_vec_push(&c->rows, (struct row){s, strf("%s/%s", c->stem, name),
                                           detail.s ? detail.s : ap_strdup("")});
    else
        free(detail.s);
    return rc;
}

/* ---- scenes ---- */

/* The summary.json of folder dir (shown: its path), parsed and checked to
 * be one: an object with an "items" list of objects each with a string
 * "name". *out NULL when the file does not exist. */
static int load_summary(int dir, const char *shown, cJSON **out, struct ap_err *err)
{
    *out = NULL;
    char *text;
    size_t len;
    if (slurp(dir, "summary.json", shown, &text, &len, err))
        return errno == ENOENT ? 0 : -1;
    if (!summary_json_small(text, len)) {
        free(text);
        return ap_fail(err, "%s: more than %d values: not a summary.json that apogee wrote",
                       shown, SUMMARY_NODES_MAX);
    }
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &end, 0);
    if (!root) {
        size_t at = end && end >= text && end <= text + len ? (size_t)(end - text) : 0;
        int line = 1;
        for (size_t i = 0; i < at; i++)
            line += text[i] == '\n';
        free(text);
        return ap_fail(err, "%s: not valid JSON (line %d, byte %zu): not a summary.json that "
                       "apogee wrote, or damaged", shown, line, at);
    }
    free(text);
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(root, "items");
    int rc = 0;
    if (!cJSON_IsObject(root) || !cJSON_IsArray(items)) {
        rc = ap_fail(err, "%s: not an apogee summary (no \"items\" list)", shown);
    } else {
        int i = 0;
        const cJSON *it;
        cJSON_ArrayForEach(it, items) {
            if (!cJSON_IsObject(it) || !cJSON_IsString(cJSON_GetObjectItemCaseSensitive(it, "name"))) {
                rc = ap_fail(err, "%s: item %d of \"items\" has no \"name\": not an apogee "
                             "summary, or damaged", shown, i);
                break;
            }
            i++;
        }
    }
    if (rc)
        cJSON_Delete(root);
    else
        *out = root;
    return rc;
}

/* Every item of this run's summary nj matched by name with the baseline's
 * bj (NULL: none), then the baseline's items this run does not have. */
static int compare_items(struct cmp *c, const cJSON *nj, const cJSON *bj, struct ap_err *err)
{
    const cJSON *ni = cJSON_GetObjectItemCaseSensitive(nj, "items");
    const cJSON *bi = bj ? cJSON_GetObjectItemCaseSensitive(bj, "items") : NULL;
    int nb = bi ? cJSON_GetArraySize(bi) : 0, rc = 0;
    char *used = ap_calloc((size_t)nb + 1, 1); /* a baseline entry matches once */
    const cJSON *it;
    cJSON_ArrayForEach(it, ni) {
        const char *name = string_of(it, "name", "");
        const cJSON *match = NULL;
        int k = 0;
        for (const cJSON *x = bi ? bi->child : NULL; x && !match; x = x->next, k++)
            if (!used[k] && strcmp(string_of(x, "name", ""), name) == 0) {
                match = x;
                used[k] = 1;
            }
        if ((rc = compare_item(c, it, match, err)))
            break;
    }
    int k = 0;
    for (const cJSON *x = bi ? bi->child : NULL; x && !rc; x = x->next, k++)
        if (!used[k])
            rc = compare_item(c, NULL, x, err);
    free(used);
    return rc;
}

/* Open folder `stem` of dir (never through a link); -1 with errno. */
static int open_folder(int dir, const char *stem)
{
    return openat(dir, stem, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

/* Open OUT/STEM and BASE/STEM (c->base_fd -1 when there is none) and read
 * their summaries (*bj NULL: the baseline has none). */
static int open_scene(struct cmp *c, int out_fd, int base_root, cJSON **nj, cJSON **bj,
                      struct ap_err *err)
{
    char *sn = shown_new(c, "summary.json"), *sb = shown_base(c, "summary.json");
    int rc = -1;
    struct stat a, b;
    c->new_fd = open_folder(out_fd, c->stem);
    c->base_fd = c->new_fd < 0 ? -1 : open_folder(base_root, c->stem);
    if (c->new_fd < 0)
        ap_fail(err, "%s/%s: cannot open this run's folder: %s", c->out, c->stem,
                strerror(errno));
    else if (c->base_fd < 0 && errno != ENOENT)
        ap_fail(err, "%s/%s: cannot open the baseline's folder: %s", c->base, c->stem,
                errno == ELOOP || errno == ENOTDIR
                    ? "not a folder (a symbolic link is not followed)" : strerror(errno));
    else if (c->base_fd >= 0 && fstat(c->base_fd, &b) == 0 && fstat(c->new_fd, &a) == 0 &&
             a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        ap_fail(err, "%s/%s is this run's own folder %s/%s: compare with a copy of an "
                "earlier run", c->base, c->stem, c->out, c->stem);
    else if (load_summary(c->new_fd, sn, nj, err))
        ;
    else if (!*nj)
        ap_fail(err, "%s: this run wrote no summary", sn);
    else if (c->base_fd < 0 || !load_summary(c->base_fd, sb, bj, err))
        rc = 0;
    free(sn);
    free(sb);
    return rc;
}

/* One scene's items into the report. */
static int compare_scene(struct cmp *c, int out_fd, int base_root, struct ap_err *err)
{
    c->stem_made = 0;
    cJSON *nj = NULL, *bj = NULL;
    int rc = open_scene(c, out_fd, base_root, &nj, &bj, err);
    if (!rc)
        rc = compare_items(c, nj, bj, err);
    cJSON_Delete(nj);
    cJSON_Delete(bj);
    if (c->new_fd >= 0)
        close(c->new_fd);
    if (c->base_fd >= 0)
        close(c->base_fd);
    c->new_fd = c->base_fd = -1;
    return rc;
}

/* compare.json, into the stage. */
static int write_report(struct cmp *c, struct ap_err *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "version", APOGEE_VERSION);
    cJSON_AddStringToObject(root, "baseline", c->base);
    cJSON_AddStringToObject(root, "out", c->out);
    cJSON_AddItemToObject(root, "rtol", summary_json_number(c->o->rtol));
    cJSON_AddItemToObject(root, "image_tol", summary_json_number(c->o->image_tol));
    cJSON_AddNumberToObject(root, "diff_threshold", DIFF_THRESHOLD);
    cJSON_AddNumberToObject(root, "diff_frames_max", DIFF_FRAMES_MAX);
    cJSON_AddBoolToObject(root, "ok", c->count[ST_CHANGED] + c->count[ST_NEW] +
                                          c->count[ST_MISSING] == 0);
    cJSON *counts = cJSON_AddObjectToObject(root, "counts");
    for (int s = 0; s < ST_COUNT; s++)
        cJSON_AddNumberToObject(counts, status_name[s], (double)c->count[s]);
    cJSON_AddItemToObject(root, "items", c->items);
    c->items = NULL;
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    char shown[4400];
    if (!text)
        return ap_fail(err, "%s: out of memory", stage_shown(&c->st, "compare.json", shown,
                                                             sizeof shown));
    size_t len = strlen(text);
    char *file = ap_malloc(len + 1);
    memcpy(file, text, len);
    file[len] = '\n';
    free(text);
    int rc = stage_write(&c->st, "compare.json", file, len + 1, err);
    free(file);
    return rc;
}

/* The table: one line per item that is not identical, then the counts. */
/* s (at most max bytes of it) for a terminal or a CI log: control
 * characters, C0 and C1 and DEL, as \xNN, so that a baseline's names
 * cannot move the cursor or rewrite lines (an ESC in a "kind"). */
static void put_safe(const char *s, size_t max, int width)
{
    int shown = 0;
    for (size_t i = 0; s[i] && i < max; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (ch < 0x20 || ch == 0x7f) {
            shown += printf("\\x%02x", ch);
        } else if (ch == 0xc2 && (unsigned char)s[i + 1] >= 0x80 &&
                   (unsigned char)s[i + 1] <= 0x9f) {
            shown += printf("\\u%04x", (unsigned char)s[++i]);
        } else {
            putchar(ch);
            shown += (ch & 0xc0) != 0x80;
        }
    }
    for (; shown < width; shown++)
        putchar(' ');
}

/* Whether a row is a reason for exit 1: shown even with -q. */
static int row_fails(const struct row *r)
{
    return r->s == ST_CHANGED || r->s == ST_NEW || r->s == ST_MISSING;
}

/* The table of rows; with quiet only the rows that fail the comparison. */
static void print_table(const struct cmp *c, int quiet)
{
    size_t w = 4;
    for (size_t i = 0; i < c->rows.n; i++)
        w = strlen(c->rows.v[i].what) > w ? strlen(c->rows.v[i].what) : w;
    w = w > 40 ? 40 : w;
    for (size_t i = 0; i < c->rows.n; i++) {
        const struct row *r = &c->rows.v[i];
        if (!quiet || row_fails(r)) {
            printf("%-9s ", status_name[r->s]);
            put_safe(r->what, 4096, (int)w);
            printf("  ");
            put_safe(r->detail, 300, 0);
            putchar('\n');
        }
    }
    if (quiet) {
        fflush(stdout);
        return;
    }
    if (c->count[ST_CHANGED] + c->count[ST_WITHIN])
        printf("compare: report %s/%s/compare.json, diff images beside it\n", c->out,
               COMPARE_DIR);
    printf("compare: %zu identical, %zu within tolerance, %zu changed, %zu new, %zu missing "
           "(baseline %s)\n", c->count[ST_IDENTICAL], c->count[ST_WITHIN],
           c->count[ST_CHANGED], c->count[ST_NEW], c->count[ST_MISSING], c->base);
    fflush(stdout);
}

int compare_run(const char *out, const char *const *stems, size_t n,
                const struct compare_opts *o, struct ap_err *err)
{
    if (!o->base || !*o->base)
        return ap_fail(err, "no baseline folder given");
    int base_root = open(o->base, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (base_root < 0)
        return ap_fail(err, "%s: cannot open the baseline folder: %s", o->base, strerror(errno));
    int out_fd = open(out, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (out_fd < 0) {
        close(base_root);
        return ap_fail(err, "%s: cannot open the folder: %s", out, strerror(errno));
    }
    struct stat a, b;
    if (fstat(base_root, &b) == 0 && fstat(out_fd, &a) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
        close(base_root);
        close(out_fd);
        return ap_fail(err, "%s: is this run's output folder (-o %s), whose files the run has "
                       "just replaced; compare with a copy of an earlier run", o->base, out);
    }
    struct cmp c = {.o = o, .out = out, .items = cJSON_CreateArray(), .new_fd = -1,
                    .base_fd = -1, .base = ap_strdup(o->base)};
    for (size_t k = strlen(c.base); k > 1 && c.base[k - 1] == '/'; k--)
        c.base[k - 1] = 0;
    int rc = stage_open(&c.st, out, COMPARE_DIR, o->no_wait, o->quiet, err);
    for (size_t i = 0; i < n && !rc; i++) {
        c.stem = stems[i];
        rc = compare_scene(&c, out_fd, base_root, err);
    }
    if (!rc)
        rc = write_report(&c, err);
    if (!rc)
        rc = stage_commit(&c.st, err);
    if (rc)
        stage_abort(&c.st);
    stage_close(&c.st);
    close(base_root);
    close(out_fd);
    cJSON_Delete(c.items);
    if (!rc)
        print_table(&c, o->quiet);
    for (size_t i = 0; i < c.rows.n; i++) {
        free(c.rows.v[i].what);
        free(c.rows.v[i].detail);
    }
    ap_vec_free(&c.rows);
    free(c.base);
    if (rc)
        return -1;
    return c.count[ST_CHANGED] + c.count[ST_NEW] + c.count[ST_MISSING] ? 1 : 0;
}
