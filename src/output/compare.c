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
#include "core/fs.h"
#include "core/vec.h"
#include "output/stage.h"
#include "output/summary.h"
#include "png/pngread.h"
#include "png/pngwrite.h"
#include "core/mem.h"



/* ---- small helpers ---- */

/* A deep copy of a parsed value whose numbers print round-trippably. */
cJSON *compare_json_copy(const cJSON *v)
{
    if (cJSON_IsNumber(v))
        return schema_number(v->valuedouble);
    if (cJSON_IsArray(v) || cJSON_IsObject(v)) {
        cJSON *c = cJSON_IsArray(v) ? cJSON_CreateArray() : cJSON_CreateObject();
        const cJSON *e;
        cJSON_ArrayForEach(e, v) {
            if (cJSON_IsArray(v))
                cJSON_AddItemToArray(c, compare_json_copy(e));
            else
                cJSON_AddItemToObject(c, e->string, compare_json_copy(e));
        }
        return c;
    }
    return cJSON_Duplicate(v, 1);
}

/* The whole regular file dirfd/rel (never through a symlink), NUL
 * terminated, into *out (malloc'd). 0, or -1 with err naming `shown` and
 * errno kept (ENOENT: there is none). */
int compare_slurp(int dirfd, const char *rel, const char *shown, char **out, size_t *len,
                 struct ap_err *err)
{
    int rc = fs_slurp(dirfd, rel, READ_MAX, out, len);
    if (rc == 0)
        return 0;
    int e = errno;
    if (rc == -1)
        err_fail(err, "%s: cannot open: %s", shown,
                 e == ELOOP ? "is a symbolic link, which is not followed" : strerror(e));
    else if (e == EINVAL || e == EFBIG)
        err_fail(err, "%s: %s", shown,
                 e == EINVAL ? "not a regular file" : "larger than the 512 MiB apogee reads");
    else
        err_fail(err, "%s: cannot read: %s", shown, strerror(e));
    errno = e;
    return -1;
}

/* Whether regular files a/name and b/name hold the same bytes: 1, 0, or -1
 * when either cannot be read (note says why). */
int compare_same_bytes(int a, int b, const char *name, char *note, size_t nn)
{
    int fa = fs_open_file(a, name);
    int fb = fa < 0 ? -1 : fs_open_file(b, name);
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


/* "OUT/STEM/rel" or "BASE/STEM/rel", for messages (malloc'd). */
char *compare_shown_new(const struct cmp *c, const char *rel)
{
    return strbuf_strf("%s/%s/%s", c->out, c->stem, rel);
}

char *compare_shown_base(const struct cmp *c, const char *rel)
{
    return strbuf_strf("%s/%s/%s", c->base, c->stem, rel);
}

/* ---- items ---- */

static const char *string_of(const cJSON *e, enum schema_key key, const char *dflt)
{
    const char *v = schema_get_string(e, key);
    return v ? v : dflt;
}

/* The file names an entry lists (only plain names, not hidden: fs_plain_name). */
static void files_of(const cJSON *e, names_t *out, cJSON *notes, const char *side)
{
    const cJSON *f = schema_get(e, SK_FILES);
    if (!f)
        return;
    if (!cJSON_IsArray(f)) {
        char *n = strbuf_strf("%s's files: not a list", side);
        cJSON_AddItemToArray(notes, cJSON_CreateString(n));
        free(n);
        return;
    }
    const cJSON *x;
    cJSON_ArrayForEach(x, f) {
        if (cJSON_IsString(x) && fs_plain_name(x->valuestring, 0)) {
            int dup = 0;
            for (size_t i = 0; i < out->n && !dup; i++)
                dup = strcmp(out->v[i], x->valuestring) == 0;
            if (!dup)
                vec_push(out, mem_strdup(x->valuestring));
            continue;
        }
        char *n = strbuf_strf("%s's files: an entry that is not a plain file name is ignored", side);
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
static void file_detail(struct strbuf *b, const char *name, const cJSON *fo)
{
    const char *st = string_of(fo, SK_STATUS, "");
    const cJSON *rms = schema_get(fo, SK_RMS);
    const cJSON *max = schema_get(fo, SK_MAX);
    const cJSON *frames = schema_get(fo, SK_FRAMES);
    strbuf_printf(b, "%s%s", b->n ? "; " : "", name);
    if (schema_is_word(st, SW_NEW) || schema_is_word(st, SW_MISSING)) {
        strbuf_printf(b, " %s", schema_is_word(st, SW_NEW) ? "only in this run"
                                                            : "only in the baseline");
        return;
    }
    if (cJSON_IsNumber(frames)) {
        int k = 0;
        static const enum schema_key keys[] = {SK_FRAMES_CHANGED, SK_FRAMES_NEW,
                                               SK_FRAMES_MISSING};
        for (int i = 0; i < 3; i++) {
            const cJSON *v = schema_get(fo, keys[i]);
            k += cJSON_IsNumber(v) ? v->valueint : 0;
        }
        const cJSON *w = schema_get(fo, SK_FRAMES_WITHIN);
        if (k)
            strbuf_printf(b, " %d of %d frames changed,", k, frames->valueint);
        else
            strbuf_printf(b, " %d of %d frames within%s", cJSON_IsNumber(w) ? w->valueint : 0,
                      frames->valueint, cJSON_IsNumber(max) && max->valueint ? "," : "");
        if (!k && cJSON_IsNumber(max) && max->valueint == 0)
            strbuf_printf(b, ", same pixels");
        else if (cJSON_IsRaw(rms) && cJSON_IsNumber(max))
            strbuf_printf(b, " rms %.3g max %d", strtod(rms->valuestring, NULL), max->valueint);
    } else if (cJSON_IsNumber(max) && max->valueint == 0) {
        strbuf_printf(b, " same pixels, other bytes");
    } else if (cJSON_IsRaw(rms) && cJSON_IsNumber(max)) {
        strbuf_printf(b, " rms %.3g max %d", strtod(rms->valuestring, NULL), max->valueint);
    } else if (schema_get_is_word(fo, SK_BY, SW_BY_FIELDS) && !schema_is_word(st, SW_WITHIN)) {
        strbuf_printf(b, " at %s", string_of(fo, SK_AT, "?"));
    } else if (schema_get_is_word(fo, SK_BY, SW_BY_FIELDS)) {
        const cJSON *rel = schema_get(fo, SK_MAX_REL);
        strbuf_printf(b, " within (rel %.2g)", cJSON_IsRaw(rel) ? strtod(rel->valuestring, NULL) : 0);
    } else {
        strbuf_printf(b, " %s", strcmp(st, "within") == 0 ? "within" : "differs");
    }
    const char *note = string_of(fo, SK_NOTE, NULL);
    if (note)
        strbuf_printf(b, " (%.80s)", note);
}

/* Compare entry nw (this run's, may be NULL: missing) with bs (the
 * baseline's, NULL: new) and add its report. */
static int compare_item(struct cmp *c, const cJSON *nw, const cJSON *bs, struct ap_err *err)
{
    const cJSON *e = nw ? nw : bs;
    const char *name = string_of(e, SK_NAME, "?");
    cJSON *io = cJSON_CreateObject();
    schema_put_string(io, SK_SCENE, c->stem);
    schema_put_string(io, SK_NAME, name);
    schema_put_string(io, SK_KIND, string_of(e, SK_KIND, "?"));
    cJSON *ist = schema_put_string(io, SK_STATUS, ""); /* set at the end */
    cJSON *files = cJSON_CreateArray(), *quant = cJSON_CreateArray();
    cJSON *params = cJSON_CreateArray(), *notes = cJSON_CreateArray();
    const cJSON *dpi = schema_get(e, SK_DPI);
    c->dpi = cJSON_IsNumber(dpi) && dpi->valuedouble > 0 && dpi->valuedouble < 1e5
                 ? dpi->valuedouble : 72;
    names_t fn = {0}, fb = {0};
    for (int side = 0; side < 2; side++) {
        const cJSON *h = schema_get(side ? bs : nw, SK_SHA256);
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
    struct strbuf detail = {0};
    int rc = 0;
    /* Files: this run's in order, then the baseline's it no longer has. */
    for (int pass = 0; pass < 2 && !rc; pass++)
        for (size_t i = 0; i < (pass ? fb.n : fn.n) && !rc; i++) {
            const char *f = pass ? fb.v[i] : fn.v[i];
            if (pass && has_name(&fn, f))
                continue;
            cJSON *fo = cJSON_CreateObject();
            schema_put_string(fo, SK_FILE, f);
            cJSON *fst = schema_put_string(fo, SK_STATUS, ""); /* first; set below */
            enum status fs = pass ? ST_MISSING : !has_name(&fb, f) ? ST_NEW : ST_IDENTICAL;
            if (fs == ST_IDENTICAL)
                rc = compare_file(c, f, compare_hash_of(nw, f), compare_hash_of(bs, f), fo, &fs, err);
            cJSON_SetValuestring(fst, compare_status_name(fs));
            cJSON_AddItemToArray(files, fo);
            if (nw && bs) {
                s = worse(s, fs);
                if (fs != ST_IDENTICAL)
                    file_detail(&detail, f, fo);
            }
        }
    compare_free_names(&fn);
    compare_free_names(&fb);
    if (nw && bs) {
        const char *kn = string_of(nw, SK_KIND, "?"), *kb = string_of(bs, SK_KIND, "?");
        if (strcmp(kn, kb) != 0) {
            char *n = strbuf_strf("kind: %s, the baseline's %s", kn, kb);
            cJSON_AddItemToArray(notes, cJSON_CreateString(n));
            strbuf_printf(&detail, "%s%s", detail.n ? "; " : "", n);
            free(n);
            s = ST_CHANGED;
        }
        cJSON *empty = cJSON_CreateObject();
        int bad = 0;
        const cJSON *qn = compare_object_of(nw, SK_QUANTITIES, empty, &bad);
        const cJSON *qb = compare_object_of(bs, SK_QUANTITIES, empty, &bad);
        struct strbuf qnames = {0};
        if (bad) { /* compared with nothing, every quantity would be listed */
            cJSON_AddItemToArray(notes, cJSON_CreateString("quantities: not an object"));
            strbuf_printf(&detail, "%squantities unreadable", detail.n ? "; " : "");
            s = ST_CHANGED;
        } else {
            s = worse(s, compare_values(qn, qb, c->o->rtol, quant, 1, &qnames));
        }
        if (qnames.n)
            strbuf_printf(&detail, "%squantities %s", detail.n ? "; " : "", qnames.s);
        free(qnames.s);
        /* Params are reported, not judged: the files and quantities say
         * whether a different input made a different figure. */
        bad = 0;
        const cJSON *pn = compare_object_of(nw, SK_PARAMS, empty, &bad);
        const cJSON *pb = compare_object_of(bs, SK_PARAMS, empty, &bad);
        struct strbuf pnames = {0};
        if (bad)
            cJSON_AddItemToArray(notes, cJSON_CreateString("params: not an object"));
        else
            compare_values(pn, pb, 0, params, 0, &pnames);
        if (pnames.n)
            strbuf_printf(&detail, "%sparams %s", detail.n ? "; " : "", pnames.s);
        free(pnames.s);
        cJSON_Delete(empty);
    } else {
        strbuf_printf(&detail, "%s", nw ? "only in this run" : "only in the baseline");
    }
    /* A field of the wrong type (noted) is a change, whatever else agrees. */
    if (cJSON_GetArraySize(notes) && s < ST_CHANGED)
        s = ST_CHANGED;
    cJSON_SetValuestring(ist, compare_status_name(s));
    schema_put(io, SK_FILES, files);
    schema_put(io, SK_QUANTITIES, quant);
    schema_put(io, SK_PARAMS, params);
    schema_put(io, SK_NOTES, notes);
    cJSON_AddItemToArray(c->items, io);
    c->count[s]++;
    if (s != ST_IDENTICAL)
        vec_push(&c->rows, (struct row){s, strbuf_strf("%s/%s", c->stem, name),
                                           detail.s ? detail.s : mem_strdup("")});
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
    if (compare_slurp(dir, "summary.json", shown, &text, &len, err))
        return errno == ENOENT ? 0 : -1;
    if (!summary_json_small(text, len)) {
        free(text);
        return err_fail(err, "%s: more than %d values: not a summary.json that apogee wrote",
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
        return err_fail(err, "%s: not valid JSON (line %d, byte %zu): not a summary.json that "
                       "apogee wrote, or damaged", shown, line, at);
    }
    free(text);
    const cJSON *items = schema_get(root, SK_ITEMS);
    int rc = 0;
    if (!cJSON_IsObject(root) || !cJSON_IsArray(items)) {
        rc = err_fail(err, "%s: not an apogee summary (no \"items\" list)", shown);
    } else {
        int i = 0;
        const cJSON *it;
        cJSON_ArrayForEach(it, items) {
            if (!cJSON_IsObject(it) || !cJSON_IsString(schema_get(it, SK_NAME))) {
                rc = err_fail(err, "%s: item %d of \"items\" has no \"name\": not an apogee "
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
    const cJSON *ni = schema_get(nj, SK_ITEMS);
    const cJSON *bi = bj ? schema_get(bj, SK_ITEMS) : NULL;
    int nb = bi ? cJSON_GetArraySize(bi) : 0, rc = 0;
    char *used = mem_calloc((size_t)nb + 1, 1); /* a baseline entry matches once */
    const cJSON *it;
    cJSON_ArrayForEach(it, ni) {
        const char *name = string_of(it, SK_NAME, "");
        const cJSON *match = NULL;
        int k = 0;
        for (const cJSON *x = bi ? bi->child : NULL; x && !match; x = x->next, k++)
            if (!used[k] && strcmp(string_of(x, SK_NAME, ""), name) == 0) {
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

/* Open OUT/STEM and BASE/STEM (c->base_fd -1 when there is none) and read
 * their summaries (*bj NULL: the baseline has none). */
static int open_scene(struct cmp *c, int out_fd, int base_root, cJSON **nj, cJSON **bj,
                      struct ap_err *err)
{
    char *sn = compare_shown_new(c, "summary.json"), *sb = compare_shown_base(c, "summary.json");
    int rc = -1;
    struct stat a, b;
    c->new_fd = fs_open_folder(out_fd, c->stem);
    c->base_fd = c->new_fd < 0 ? -1 : fs_open_folder(base_root, c->stem);
    if (c->new_fd < 0)
        err_fail(err, "%s/%s: cannot open this run's folder: %s", c->out, c->stem,
                strerror(errno));
    else if (c->base_fd < 0 && errno != ENOENT)
        err_fail(err, "%s/%s: cannot open the baseline's folder: %s", c->base, c->stem,
                errno == ELOOP || errno == ENOTDIR
                    ? "not a folder (a symbolic link is not followed)" : strerror(errno));
    else if (c->base_fd >= 0 && fstat(c->base_fd, &b) == 0 && fstat(c->new_fd, &a) == 0 &&
             a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        err_fail(err, "%s/%s is this run's own folder %s/%s: compare with a copy of an "
                "earlier run", c->base, c->stem, c->out, c->stem);
    else if (load_summary(c->new_fd, sn, nj, err))
        ;
    else if (!*nj)
        err_fail(err, "%s: this run wrote no summary", sn);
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
    schema_put_string(root, SK_VERSION, APOGEE_VERSION);
    schema_put_string(root, SK_BASELINE, c->base);
    schema_put_string(root, SK_OUT, c->out);
    schema_put(root, SK_RTOL, schema_number(c->o->rtol));
    schema_put(root, SK_IMAGE_TOL, schema_number(c->o->image_tol));
    schema_put_count(root, SK_DIFF_THRESHOLD, DIFF_THRESHOLD);
    schema_put_count(root, SK_DIFF_FRAMES_MAX, DIFF_FRAMES_MAX);
    schema_put_bool(root, SK_OK, c->count[ST_CHANGED] + c->count[ST_NEW] +
                                          c->count[ST_MISSING] == 0);
    cJSON *counts = schema_put_object(root, SK_COUNTS);
    for (int s = 0; s < ST_COUNT; s++)
        cJSON_AddNumberToObject(counts, compare_status_name(s), (double)c->count[s]);
    schema_put(root, SK_ITEMS, c->items);
    c->items = NULL;
    return summary_write_json(&c->st, "compare.json", root, err);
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
            printf("%-9s ", compare_status_name(r->s));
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
        return err_fail(err, "no baseline folder given");
    int base_root = open(o->base, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (base_root < 0)
        return err_fail(err, "%s: cannot open the baseline folder: %s", o->base, strerror(errno));
    int out_fd = open(out, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (out_fd < 0) {
        close(base_root);
        return err_fail(err, "%s: cannot open the folder: %s", out, strerror(errno));
    }
    struct stat a, b;
    if (fstat(base_root, &b) == 0 && fstat(out_fd, &a) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
        close(base_root);
        close(out_fd);
        return err_fail(err, "%s: is this run's output folder (-o %s), whose files the run has "
                       "just replaced; compare with a copy of an earlier run", o->base, out);
    }
    struct cmp c = {.o = o, .out = out, .items = cJSON_CreateArray(), .new_fd = -1,
                    .base_fd = -1, .base = mem_strdup(o->base)};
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
    vec_free(&c.rows);
    free(c.base);
    if (rc)
        return -1;
    return c.count[ST_CHANGED] + c.count[ST_NEW] + c.count[ST_MISSING] ? 1 : 0;
}
