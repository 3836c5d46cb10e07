/* --compare: one file of an item against the baseline's: a PNG in its
 * pixels (and its diff image), a CSV field by field, an animation's
 * folder frame by frame (compare_internal.h).
 */
#include "output/compare_internal.h"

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
#include "output/summary.h"
#include "png/pngwrite.h"
#include "core/fs.h"
#include "core/mem.h"

/* ---- pixels ---- */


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
    char *rel = strbuf_strf("%s/%s", c->stem, sub);
    int rc = stage_mkdir(&c->st, rel, err);
    free(rel);
    return rc;
}

/* The diff image: changed pixels in HIGHLIGHT, the rest a grey copy of the
 * new image faded 75% toward white, so the highlight stands out and the
 * plot's shapes still say where it is. */
static int write_diff(struct cmp *c, const struct pngread_image *nw, const struct pngread_image *bs,
                      const char *diff_rel, struct ap_err *err)
{
    size_t npx = (size_t)nw->width * (size_t)nw->height;
    unsigned char *rgb = mem_malloc(npx * 3);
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
    char *source = strbuf_strf("compare: %s/%s against %s", c->out, c->stem, c->base);
    struct pngwrite_pixels px = {rgb, nw->width, nw->height, 3, 0};
    struct pngwrite_meta meta = {c->dpi, "apogee " APOGEE_VERSION, source, 6, NULL};
    int rc = pngwrite_file(c->st.fd, diff_rel, shown, &px, &meta, err);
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
    if (pngread_size(new_dir, name, shown_n, &wa, &ha, &e) ||
        pngread_size(base_dir, name, shown_b, &wb, &hb, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        return 0;
    }
    if (wa != wb || ha != hb) {
        d->by = schema_word(SW_BY_PIXELS);
        snprintf(d->note, sizeof d->note, "size %dx%d, the baseline's %dx%d", wa, ha, wb, hb);
        return 0;
    }
    /* Read whole first: most pairs are the same bytes, or differ only in
     * their text (a scene file at another path), and need no decoding. */
    char *fa, *fb = NULL;
    size_t la, lb;
    if (compare_slurp(new_dir, name, shown_n, &fa, &la, &e) ||
        compare_slurp(base_dir, name, shown_b, &fb, &lb, &e)) {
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
        d->by = schema_word(same ? SW_BY_BYTES : SW_BY_IMAGE_DATA);
        *s = same ? ST_IDENTICAL : ST_WITHIN;
        return 0;
    }
    d->by = schema_word(SW_BY_PIXELS);
    struct pngread_image a, b;
    if (pngread_file(new_dir, name, shown_n, &a, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        return 0;
    }
    if (pngread_file(base_dir, name, shown_b, &b, &e)) {
        snprintf(d->note, sizeof d->note, "%s", e.msg);
        pngread_free(&a);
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
    pngread_free(&a);
    pngread_free(&b);
    return rc;
}

static void add_pixdiff(cJSON *o, const struct pixdiff *d)
{
    if (d->decoded) {
        schema_put(o, SK_RMS, schema_number(d->rms));
        schema_put_count(o, SK_MAX, d->max);
        schema_put_count(o, SK_PIXELS, (double)d->pixels);
    }
    if (d->note[0])
        schema_put_string(o, SK_NOTE, d->note);
}

/* ---- CSV ---- */

/* A cursor over RFC 4180 text: fields, quoted or not, and '#' lines (the
 * header comments apogee writes), each a single field. */
struct csv {
    const char *p, *end;
    int line;     /* of the record being read, from 1 */
    int fresh;    /* at the start of a record */
    struct strbuf field;
};

enum { CSV_END, CSV_FIELD, CSV_LAST, CSV_COMMENT };

/* The next field into cur->field: CSV_FIELD (a comma follows), CSV_LAST
 * (it ends its record), CSV_COMMENT (a whole '#' line) or CSV_END. */
static int csv_next(struct csv *cur)
{
    strbuf_reset(&cur->field); /* an empty field, NUL-terminated */
    if (cur->p >= cur->end)
        return CSV_END;
    if (cur->fresh && *cur->p == '#') {
        const char *nl = memchr(cur->p, '\n', (size_t)(cur->end - cur->p));
        const char *stop = nl ? nl : cur->end;
        strbuf_printf(&cur->field, "%.*s", (int)(stop - cur->p), cur->p);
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
                strbuf_putc(&cur->field, '"');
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
        strbuf_putc(&cur->field, ch);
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
enum status compare_num_cmp(double a, double b, double rtol, double *rel)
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
            f = compare_num_cmp(vx, vy, rtol, &rel);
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
    schema_put_count(fo, SK_ROWS, (double)rows);
    schema_put_count(fo, SK_FIELDS_DIFFER, (double)differ);
    schema_put(fo, SK_MAX_REL, schema_number(worst));
    if (at[0])
        schema_put_string(fo, SK_AT, at);
    /* The bytes differ, so equal fields are at best within. */
    return s == ST_IDENTICAL ? ST_WITHIN : s;
}

/* ---- one file of an item ---- */

/* A recorded SHA-256 of item entry e for file name, when it looks like one. */
const char *compare_hash_of(const cJSON *e, const char *name)
{
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(schema_get(e, SK_SHA256), name);
    return cJSON_IsString(h) && strlen(h->valuestring) == 64 ? h->valuestring : NULL;
}

static int list_folder(int dir, const char *name, names_t *out, int *fd_out)
{
    int fd = dir < 0 ? -1 : fs_open_folder(dir, name);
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
            vec_push(out, mem_strdup(e->d_name));
    closedir(d);
    if (out->n)
        qsort(out->v, out->n, sizeof *out->v, fs_name_order);
    *fd_out = fd;
    return 0;
}

void compare_free_names(names_t *v)
{
    for (size_t i = 0; i < v->n; i++)
        free(v->v[i]);
    vec_free(v);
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
    schema_put_word(fo, SK_BY, SW_BY_FRAMES);
    if (list_folder(c->new_fd, name, &na, &fa) || list_folder(c->base_fd, name, &nb, &fb)) {
        char *note = strbuf_strf("cannot read %s's folder: %s", fa < 0 ? "this run" : "the baseline",
                          errno == ELOOP || errno == ENOTDIR ? "not a folder (or a link)"
                                                             : strerror(errno));
        schema_put_string(fo, SK_NOTE, note);
        free(note);
        compare_free_names(&na);
        compare_free_names(&nb);
        if (fa >= 0)
            close(fa);
        return 0;
    }
    AP_VEC(struct frame) fr = {0};
    size_t i = 0, j = 0, total = 0, counts[ST_COUNT] = {0};
    enum status s = ST_IDENTICAL;
    char *sn = compare_shown_new(c, name), *sb = compare_shown_base(c, name);
    while (i < na.n || j < nb.n) {
        int k = i == na.n ? 1 : j == nb.n ? -1 : strcmp(na.v[i], nb.v[j]);
        struct frame f = {.name = k <= 0 ? na.v[i] : nb.v[j], .s = ST_IDENTICAL};
        if (k < 0) {
            f.s = ST_NEW;
        } else if (k > 0) {
            f.s = ST_MISSING;
        } else {
            if (fs_has_suffix(f.name, ".png")) {
                char *a = strbuf_strf("%s/%s", sn, f.name), *b = strbuf_strf("%s/%s", sb, f.name);
                png_compare(c, fa, fb, f.name, a, b, NULL, &f.d, &f.s, err);
                free(a);
                free(b);
            } else if (compare_same_bytes(fa, fb, f.name, f.d.note, sizeof f.d.note) != 1) {
                f.s = ST_CHANGED;
            }
        }
        i += k <= 0;
        j += k >= 0;
        total++;
        counts[f.s]++;
        s = worse(s, f.s);
        if (f.s != ST_IDENTICAL) {
            f.name = mem_strdup(f.name);
            vec_push(&fr, f);
        }
    }
    /* Diff images for the worst changed frames. */
    struct frame **worst = mem_calloc(fr.n, sizeof *worst);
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
        f->diff = strbuf_strf("%s/%s/%.*s.diff.png", c->stem, name, (int)stem_len, f->name);
        char *a = strbuf_strf("%s/%s", sn, f->name), *b = strbuf_strf("%s/%s", sb, f->name);
        enum status again;
        rc = png_compare(c, fa, fb, f->name, a, b, f->diff, &f->d, &again, err);
        free(a);
        free(b);
    }
    /* The folder's own "diff": its most different frame's, so a reader
     * that shows one image an item finds one. */
    if (ndiff && !rc)
        schema_put_string(fo, SK_DIFF, worst[0]->diff);
    free(worst);
    /* The report: counts, the worst difference, every frame not identical. */
    double rms = 0;
    int max = 0;
    cJSON *list = cJSON_CreateArray();
    for (size_t k = 0; k < fr.n; k++) {
        struct frame *f = &fr.v[k];
        cJSON *o = cJSON_CreateObject();
        schema_put_string(o, SK_FILE, f->name);
        schema_put_string(o, SK_STATUS, compare_status_name(f->s));
        add_pixdiff(o, &f->d);
        if (f->diff)
            schema_put_string(o, SK_DIFF, f->diff);
        cJSON_AddItemToArray(list, o);
        if (f->d.decoded) {
            rms = fmax(rms, f->d.rms);
            max = f->d.max > max ? f->d.max : max;
        }
        free(f->name);
        free(f->diff);
    }
    schema_put_count(fo, SK_FRAMES, (double)total);
    for (int k = ST_WITHIN; k < ST_COUNT; k++)
        schema_put_count(fo, (enum schema_key)(SK_FRAMES_WITHIN + (k - ST_WITHIN)),
                         (double)counts[k]);
    schema_put(fo, SK_RMS, schema_number(rms));
    schema_put_count(fo, SK_MAX, max);
    schema_put_count(fo, SK_DIFFS, (double)ndiff);
    schema_put_bool(fo, SK_DIFFS_CAPPED, nw > ndiff);
    schema_put(fo, SK_FRAME_FILES, list);
    vec_free(&fr);
    free(sn);
    free(sb);
    compare_free_names(&na);
    compare_free_names(&nb);
    close(fa);
    close(fb);
    *out = s;
    return rc;
}

/* File `name` that both runs list, into fo: identical by the recorded
 * hashes without reading it; else by its content. */
int compare_file(struct cmp *c, const char *name, const char *hn, const char *hb,
                        cJSON *fo, enum status *out, struct ap_err *err)
{
    *out = ST_IDENTICAL;
    if (hn && hb && strcasecmp(hn, hb) == 0) {
        schema_put_word(fo, SK_BY, SW_BY_SHA256);
        return 0;
    }
    struct stat sb;
    if (fstatat(c->new_fd, name, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(sb.st_mode))
        return compare_folder(c, name, fo, out, err);
    char note[AP_ERR_MSG] = "";
    int same = -1, png = fs_has_suffix(name, ".png");
    if (c->base_fd < 0)
        snprintf(note, sizeof note, "the baseline has no folder %s/%s", c->base, c->stem);
    else if ((hn && hb) || png) /* the hashes differ, or png_compare reads it */
        same = 0;
    else
        same = compare_same_bytes(c->new_fd, c->base_fd, name, note, sizeof note);
    int rc = 0;
    if (same == 1) {
        schema_put_word(fo, SK_BY, SW_BY_BYTES);
    } else if (same < 0) {
        *out = ST_CHANGED;
        schema_put_word(fo, SK_BY, SW_BY_BYTES);
        schema_put_string(fo, SK_NOTE, note);
    } else if (png) {
        struct pixdiff d;
        char *sn = compare_shown_new(c, name), *sbase = compare_shown_base(c, name);
        char *diff = strbuf_strf("%s/%.*s.diff.png", c->stem, (int)strlen(name) - 4, name);
        rc = png_compare(c, c->new_fd, c->base_fd, name, sn, sbase, diff, &d, out, err);
        schema_put_string(fo, SK_BY, d.by ? d.by : schema_word(SW_BY_PIXELS));
        add_pixdiff(fo, &d);
        if (!rc && *out == ST_CHANGED && d.decoded)
            schema_put_string(fo, SK_DIFF, diff);
        free(diff);
        free(sn);
        free(sbase);
    } else if (fs_has_suffix(name, ".csv")) {
        schema_put_word(fo, SK_BY, SW_BY_FIELDS);
        char *a, *b, *sn = compare_shown_new(c, name), *sbase = compare_shown_base(c, name);
        size_t la, lb;
        struct ap_err e;
        if (compare_slurp(c->new_fd, name, sn, &a, &la, &e) || compare_slurp(c->base_fd, name, sbase, &b, &lb, &e)) {
            *out = ST_CHANGED;
            schema_put_string(fo, SK_NOTE, e.msg);
        } else {
            *out = csv_compare(a, la, b, lb, c->o->rtol, fo);
            free(b);
        }
        free(a);
        free(sn);
        free(sbase);
    } else {
        *out = ST_CHANGED; /* PDF, SVG, EPS, MP4: their bytes are what is compared */
        schema_put_word(fo, SK_BY, SW_BY_BYTES);
    }
    return rc;
}

