/* summary.json, built with cJSON into the run's private folder.
 *
 * Numbers are printed by cJSON with enough digits to read back the same
 * double, so tests and downstream scripts get the unrounded values.
 */
#include "output/summary.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apogee_config.h"
#include "core/utf8.h"
#include "core/sha256.h"
#include "output/stage.h"
#include "core/mem.h"

/* v as JSON: the shortest decimal that reads back as the same double
 * (cJSON's own printing accepts one that is an ulp off), null when not
 * finite. */
cJSON *summary_json_number(double v)
{
    if (!isfinite(v))
        return cJSON_CreateNull();
    char buf[40];
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return cJSON_CreateRaw(buf);
}

static cJSON *json_numbers(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < n; i++)
        cJSON_AddItemToArray(a, summary_json_number(v[i]));
    return a;
}

static void json_add_number(cJSON *o, const char *name, double v)
{
    cJSON_AddItemToObject(o, name, summary_json_number(v));
}

static cJSON *params_json(const struct item *it)
{
    cJSON *o = cJSON_CreateObject();
    const struct task *m = it->task;
    for (size_t i = 0; i < m->nkeys; i++) {
        const struct param_value *v = &it->params.v[i];
        if (m->keys[i].kind == KEY_LIST || (m->keys[i].kind == KEY_REAL && v->list))
            cJSON_AddItemToObject(o, m->keys[i].name,
                                  json_numbers(v->list, (int)v->n));
        else if (m->keys[i].kind == KEY_CHOICE)
        {
            char word[KEY_WORD_MAX];
            cJSON_AddStringToObject(o, m->keys[i].name,
                                    task_key_choice(&m->keys[i], (int)v->x, word));
        }
        else if ((m->keys[i].flags & KEY_AUTO) && v->line == 0)
            cJSON_AddStringToObject(o, m->keys[i].name, "auto");
        else
            json_add_number(o, m->keys[i].name, v->x);
    }
    return o;
}

static cJSON *quantity_json(const struct quantity *e)
{
    if (e->kind == Q_NUMBER)
        return summary_json_number(e->value);
    if (e->kind == Q_LIST)
        return json_numbers(e->list, (int)e->n);
    cJSON *list = cJSON_CreateArray();
    for (size_t k = 0; k < e->n; k++) {
        cJSON *rec = cJSON_CreateObject();
        for (int f = 0; f < e->records[k].n; f++)
            json_add_number(rec, e->records[k].names[f], e->records[k].values[f]);
        cJSON_AddItemToArray(list, rec);
    }
    return list;
}

static const struct quantity *find_quantity(const struct quantities *q, const char *name)
{
    for (size_t k = 0; k < q->v.n; k++)
        if (strcmp(q->v.v[k].name, name) == 0)
            return &q->v.v[k];
    return NULL;
}

/* "error": the estimated absolute error of each integrated quantity, by
 * the quantity's name (an array of a sweep's); left out when none is. */
static void add_errors(cJSON *o, cJSON *errors)
{
    if (errors->child)
        cJSON_AddItemToObject(o, "error", errors);
    else
        cJSON_Delete(errors);
}

/* "sweep": the mode, the swept keys, and each combination's values in the
 * order of the quantities' arrays. */
static cJSON *sweep_json(const struct item *it)
{
    static const char *const modes[] = {"overlay", "panels", "separate", "frames"};
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "mode", modes[it->sweep.mode]);
    cJSON *keys = cJSON_AddArrayToObject(o, "keys");
    for (int j = 0; j < it->sweep.nkeys; j++)
        cJSON_AddItemToArray(keys, cJSON_CreateString(it->task->keys[it->sweep.key[j]].name));
    cJSON *vals = cJSON_AddArrayToObject(o, "values");
    for (size_t i = 0; i < it->sweep.count; i++) {
        double v[SWEEP_MAX_KEYS];
        for (int j = 0; j < it->sweep.nkeys; j++)
            v[j] = scene_sweep_value(it, i, j);
        cJSON_AddItemToArray(vals, it->sweep.nkeys == 1
                                       ? summary_json_number(v[0])
                                       : json_numbers(v, it->sweep.nkeys));
    }
    return o;
}

/* SHA-256 of the regular file rel in folder dir, as hex; 0, or -1. */
static int hash_file(int dir, const char *rel, char hex[65])
{
    int fd = openat(dir, rel, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return -1;
    struct sha256 s;
    sha256_init(&s);
    unsigned char buf[1 << 16];
    ssize_t k;
    while ((k = read(fd, buf, sizeof buf)) > 0 || (k < 0 && errno == EINTR))
        if (k > 0)
            sha256_update(&s, buf, (size_t)k);
    close(fd);
    if (k < 0)
        return -1;
    unsigned char d[32];
    sha256_final(&s, d);
    sha256_hex(d, hex);
    return 0;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* One line of `sha256sum` for file name with hash h: "HEX  NAME\n", or,
 * for a name with a backslash, newline or carriage return, GNU's escaped
 * form "\HEX  NAME" with those as \\, \n and \r: unambiguous, so a newline
 * in a name cannot forge the lines of two files. */
static void hash_line(struct sha256 *s, const char h[64], const char *name)
{
    int esc = strpbrk(name, "\\\n\r") != NULL;
    if (esc)
        sha256_update(s, "\\", 1);
    sha256_update(s, h, 64);
    sha256_update(s, "  ", 2);
    for (const char *p = name; *p; p++) {
        const char *e = *p == '\\' ? "\\\\" : *p == '\n' ? "\\n" : *p == '\r' ? "\\r" : NULL;
        if (esc && e)
            sha256_update(s, e, 2);
        else
            sha256_update(s, p, 1);
    }
    sha256_update(s, "\n", 1);
}

/* A folder's hash: SHA-256 of what `sha256sum *` prints in it (its files
 * in name order, "HEX  NAME" a line, names escaped as GNU's), so `cd NAME
 * && sha256sum * | sha256sum` checks it. A hidden file, which `*` leaves
 * out, is never apogee's: the folder has no hash (-1), and an item that
 * lists it is not up to date. */
static int hash_folder(int dir, const char *rel, char hex[65])
{
    int fd = openat(dir, rel, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    DIR *d = fd < 0 ? NULL : fdopendir(fd);
    if (!d) {
        if (fd >= 0)
            close(fd);
        return -1;
    }
    AP_VEC(char *) names = {0};
    int rc = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        if (e->d_name[0] == '.')
            rc = -1;
        else
            vec_push(&names, mem_strdup(e->d_name));
    }
    qsort(names.v, names.n, sizeof *names.v, by_name);
    struct sha256 s;
    sha256_init(&s);
    for (size_t i = 0; i < names.n; i++) {
        char h[65];
        if (!rc && hash_file(dirfd(d), names.v[i], h) == 0)
            hash_line(&s, h, names.v[i]);
        else
            rc = -1;
        free(names.v[i]);
    }
    vec_free(&names);
    closedir(d);
    unsigned char dg[32];
    sha256_final(&s, dg);
    sha256_hex(dg, hex);
    return rc;
}

int summary_hash(int dir, const char *rel, char hex[65])
{
    struct stat sb;
    if (fstatat(dir, rel, &sb, AT_SYMLINK_NOFOLLOW) != 0)
        return -1;
    if (S_ISREG(sb.st_mode))
        return hash_file(dir, rel, hex);
    return S_ISDIR(sb.st_mode) ? hash_folder(dir, rel, hex) : -1;
}

/* "sha256": each of the item's files (a folder: see hash_folder) by its
 * name, read back from the stage as written. */
static void add_hashes(cJSON *o, const cJSON *files, const struct stage *st)
{
    cJSON *h = cJSON_AddObjectToObject(o, "sha256");
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        char hex[65];
        const char *rel = f->valuestring;
        if (summary_hash(st->fd, rel, hex) == 0)
            cJSON_AddStringToObject(h, rel, hex);
    }
}

/* `vectors`: each scale drawn (its legend value, px per unit, unit) and a
 * figure's arrows (path, kind, time, base and tip in px, magnitude). */
static void add_vectors(cJSON *o, const struct layout_report *rep)
{
    static const char *const names[SCALE_COUNT] = {"velocity", "acceleration", "force"};
    cJSON *v = NULL, *scales = NULL;
    for (int k = 0; k < SCALE_COUNT; k++) {
        if (!(rep->arrow_value[k] > 0))
            continue;
        if (!v) {
            v = cJSON_AddObjectToObject(o, "vectors");
            scales = cJSON_AddObjectToObject(v, "scales");
        }
        cJSON *s = cJSON_AddObjectToObject(scales, names[k]);
        json_add_number(s, "value", rep->arrow_value[k]);
        json_add_number(s, "px_per_unit", rep->arrow_px[k]);
        cJSON_AddStringToObject(s, "unit", plot_scale_unit_ascii[k]);
    }
    if (!v)
        return;
    /* Each kind's colour. */
    cJSON *colors = cJSON_AddObjectToObject(v, "colors");
    for (int k = 0; k < ARROW_COUNT; k++) {
        const struct rgba *c = &plot_arrow_kinds[k].color;
        int rgb[3] = {(int)lround(c->r * 255), (int)lround(c->g * 255), (int)lround(c->b * 255)};
        cJSON_AddItemToObject(colors, plot_arrow_kinds[k].name, cJSON_CreateIntArray(rgb, 3));
    }
    cJSON *arrows = cJSON_AddArrayToObject(v, "arrows");
    for (size_t i = 0; i < rep->arrows.n; i++) {
        const struct layout_arrow *a = &rep->arrows.v[i];
        cJSON *aj = cJSON_CreateObject();
        cJSON_AddStringToObject(aj, "series", a->series);
        cJSON_AddStringToObject(aj, "kind", plot_arrow_kinds[a->kind].name);
        json_add_number(aj, "t", a->t);
        double from[2] = {a->x0, a->y0}, to[2] = {a->x1, a->y1};
        cJSON_AddItemToObject(aj, "from_px", json_numbers(from, 2));
        cJSON_AddItemToObject(aj, "to_px", json_numbers(to, 2));
        json_add_number(aj, "magnitude", a->magnitude);
        cJSON_AddItemToArray(arrows, aj);
    }
}

static cJSON *item_json(const struct item_result *r, const struct stage *st)
{
    const struct item *it = r->item;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", it->name);
    cJSON_AddStringToObject(o, "kind", it->kind == ITEM_FIGURE ? "figure" : "animation");
    json_add_number(o, "task", it->task->number);
    cJSON_AddStringToObject(o, "model", it->task->name);
    cJSON_AddStringToObject(o, "inputs", r->inputs);
    cJSON *files = cJSON_AddArrayToObject(o, "files");
    cJSON_AddItemToArray(files, cJSON_CreateString(r->file));
    for (size_t i = 0; i < r->more.n; i++)
        cJSON_AddItemToArray(files, cJSON_CreateString(r->more.v[i]));
    if (r->csv)
        cJSON_AddItemToArray(files, cJSON_CreateString(r->csv));
    add_hashes(o, files, st);
    if (r->alt)
        cJSON_AddStringToObject(o, "alt", r->alt);
    /* The picture: pixels, their resolution and the page of a vector file. */
    double size[2] = {it->opts.width, it->opts.height}, page[2];
    scene_page_pt(&it->opts, page);
    cJSON_AddItemToObject(o, "size_px", json_numbers(size, 2));
    json_add_number(o, "dpi", it->opts.dpi);
    cJSON_AddItemToObject(o, "page_pt", json_numbers(page, 2));
    if (it->kind == ITEM_ANIMATION) {
        int frames = it->sweep.nkeys && it->sweep.mode == SWEEP_FRAMES ? (int)it->sweep.count
                                                                       : it->frames;
        json_add_number(o, "frames", frames);
        json_add_number(o, "fps", it->fps);
        /* Frame i shows the motion at min(i frame_dt, t_end), the last at
         * t_end: what a text's or marker's reveal time "t" is read against. */
        if (it->sweep.mode != SWEEP_FRAMES && r->frame_dt > 0 && isfinite(r->t_end)) {
            json_add_number(o, "t_end", r->t_end);
            json_add_number(o, "frame_dt", r->frame_dt);
        }
        /* The video keys, where given: what a shard's join needs to make
         * the videos (without a video key, --merge --video makes MP4s). */
        if (it->video_line) {
            cJSON *v = cJSON_AddArrayToObject(o, "video");
            for (int k = 0; k < VIDEO_COUNT; k++)
                if (it->videos & (1u << k))
                    cJSON_AddItemToArray(v, cJSON_CreateString(scene_video_ext[k]));
        }
        if (it->crf >= 0)
            json_add_number(o, "crf", it->crf);
        if (!it->keep_frames)
            cJSON_AddFalseToObject(o, "keep_frames");
    }
    cJSON_AddItemToObject(o, "params", params_json(it));
    if (r->nswept) {
        /* Each quantity an array, one entry a combination (null where a
         * combination has none: a flight that does not land). */
        cJSON *q = cJSON_AddObjectToObject(o, "quantities");
        cJSON *errors = cJSON_CreateObject();
        for (size_t c = 0; c < r->nswept; c++)
            for (size_t i = 0; i < r->swept[c].v.n; i++) {
                const char *name = r->swept[c].v.v[i].name;
                if (cJSON_GetObjectItemCaseSensitive(q, name))
                    continue;
                cJSON *arr = cJSON_AddArrayToObject(q, name), *earr = cJSON_CreateArray();
                int any_error = 0;
                for (size_t d = 0; d < r->nswept; d++) {
                    const struct quantity *e = find_quantity(&r->swept[d], name);
                    cJSON_AddItemToArray(arr, e ? quantity_json(e) : cJSON_CreateNull());
                    int has = e && e->kind == Q_NUMBER && isfinite(e->error);
                    any_error |= has;
                    cJSON_AddItemToArray(earr, has ? summary_json_number(e->error)
                                                   : cJSON_CreateNull());
                }
                if (any_error)
                    cJSON_AddItemToObject(errors, name, earr);
                else
                    cJSON_Delete(earr);
            }
        add_errors(o, errors);
        cJSON_AddItemToObject(o, "sweep", sweep_json(it));
    } else {
        cJSON *q = cJSON_AddObjectToObject(o, "quantities");
        cJSON *errors = cJSON_CreateObject();
        for (size_t i = 0; i < r->quantities.v.n; i++) {
            const struct quantity *e = &r->quantities.v.v[i];
            cJSON_AddItemToObject(q, e->name, quantity_json(e));
            if (e->kind == Q_NUMBER && isfinite(e->error))
                cJSON_AddItemToObject(errors, e->name, summary_json_number(e->error));
        }
        add_errors(o, errors);
    }
    cJSON *panels = cJSON_AddArrayToObject(o, "panels");
    for (size_t i = 0; i < r->report.panels.n; i++) {
        const struct layout_panel *p = &r->report.panels.v[i];
        cJSON *pj = cJSON_CreateObject();
        double x[2] = {p->x0, p->x1}, y[2] = {p->y0, p->y1};
        int px[4] = {p->left, p->top, p->right, p->bottom};
        cJSON_AddItemToObject(pj, "x", json_numbers(x, 2));
        cJSON_AddItemToObject(pj, "y", json_numbers(y, 2));
        cJSON_AddItemToObject(pj, "plot_px", cJSON_CreateIntArray(px, 4));
        if (p->has_legend)
            cJSON_AddItemToObject(pj, "legend_px", cJSON_CreateIntArray(p->legend_px, 4));
        cJSON_AddItemToArray(panels, pj);
    }
    cJSON *legend = cJSON_AddArrayToObject(o, "legend");
    for (size_t i = 0; i < r->report.legend.n; i++)
        cJSON_AddItemToArray(legend, cJSON_CreateString(r->report.legend.v[i]));
    cJSON *series = cJSON_AddArrayToObject(o, "series");
    for (size_t i = 0; i < r->report.series.n; i++) {
        const struct layout_series *s = &r->report.series.v[i];
        cJSON *sj = cJSON_CreateObject();
        cJSON_AddStringToObject(sj, "label", s->name);
        json_add_number(sj, "panel", s->panel);
        json_add_number(sj, "points", (double)s->points);
        json_add_number(sj, "kept", (double)s->kept);
        json_add_number(sj, "max_dev_px", s->max_dev_px);
        int rgb[3] = {(int)lround(s->color.r * 255), (int)lround(s->color.g * 255),
                      (int)lround(s->color.b * 255)};
        cJSON_AddItemToObject(sj, "color", cJSON_CreateIntArray(rgb, 3));
        json_add_number(sj, "width_px", s->width_px);
        double dash[2] = {s->dash_on_px, s->dash_off_px};
        cJSON_AddItemToObject(sj, "dash_px", json_numbers(dash, 2));
        /* Per-step markers: how many, and which points where some are left
         * out to keep them apart (every point's marker otherwise). */
        json_add_number(sj, "marker_count", (double)s->n_markers);
        if (s->marker_at) {
            cJSON *at = cJSON_AddArrayToObject(sj, "markers_at");
            for (size_t j = 0; j < s->n_markers; j++)
                cJSON_AddItemToArray(at, cJSON_CreateNumber((double)s->marker_at[j]));
        }
        json_add_number(sj, "marker_px", s->marker_px);
        if (s->time_step > 0) {
            /* time_marks: the step and each dot's centre, px. */
            cJSON *tm = cJSON_AddObjectToObject(sj, "time_marks");
            json_add_number(tm, "step", s->time_step);
            json_add_number(tm, "r_px", s->time_mark_px);
            cJSON *px = cJSON_AddArrayToObject(tm, "px");
            for (size_t j = 0; j < s->n_time_marks; j++)
                cJSON_AddItemToArray(px, json_numbers(s->time_marks + 2 * j, 2));
        }
        cJSON_AddItemToArray(series, sj);
    }
    json_add_number(o, "font_px", r->report.font_px);
    cJSON *fonts = cJSON_AddArrayToObject(o, "fonts");
    for (size_t i = 0; i < r->report.fonts.n; i++)
        cJSON_AddItemToArray(fonts, cJSON_CreateString(r->report.fonts.v[i]));
    if (r->report.clock_panel >= 0) {
        const struct dlist_rect *b = &r->report.clock_box;
        cJSON *cj = cJSON_AddObjectToObject(o, "clock");
        json_add_number(cj, "panel", r->report.clock_panel);
        double box[4] = {b->x0, b->y0, b->x1, b->y1};
        cJSON_AddItemToObject(cj, "box_px", json_numbers(box, 4));
    }
    add_vectors(o, &r->report);
    cJSON *texts = cJSON_AddArrayToObject(o, "texts");
    for (size_t i = 0; i < r->report.texts.n; i++) {
        const struct layout_text *t = &r->report.texts.v[i];
        cJSON *tj = cJSON_CreateObject();
        cJSON_AddStringToObject(tj, "text", t->text);
        cJSON_AddStringToObject(tj, "role", layout_text_role_name(t->role));
        cJSON_AddItemToObject(tj, "box", cJSON_CreateIntArray(t->box, 4));
        if (isfinite(t->t))
            json_add_number(tj, "t", t->t);
        cJSON_AddItemToArray(texts, tj);
    }
    cJSON *marks = cJSON_AddArrayToObject(o, "markers");
    for (size_t i = 0; i < r->report.marks.n; i++) {
        const struct layout_mark *m = &r->report.marks.v[i];
        cJSON *mj = cJSON_CreateObject();
        json_add_number(mj, "panel", m->panel);
        double xy[2] = {m->x, m->y};
        cJSON_AddItemToObject(mj, "px", json_numbers(xy, 2));
        json_add_number(mj, "r", m->r);
        int rgb[3] = {(int)lround(m->color.r * 255), (int)lround(m->color.g * 255),
                      (int)lround(m->color.b * 255)};
        cJSON_AddItemToObject(mj, "color", cJSON_CreateIntArray(rgb, 3));
        if (isfinite(m->t))
            json_add_number(mj, "t", m->t);
        cJSON_AddItemToArray(marks, mj);
    }
    cJSON *warn = cJSON_AddArrayToObject(o, "warnings");
    for (size_t i = 0; i < r->report.warnings.n; i++)
        cJSON_AddItemToArray(warn, cJSON_CreateString(r->report.warnings.v[i]));
    return o;
}

struct summary_old {
    cJSON *root; /* NULL: no summary, or not one apogee can read */
};

/* Every number below o made raw again, printed as item_json prints it: an
 * entry carried over is then written back byte for byte (cJSON's printer
 * would give other digits). */
static void numbers_raw(cJSON *o)
{
    for (cJSON *c = o->child, *next; c; c = next) {
        next = c->next;
        if (cJSON_IsNumber(c)) {
            cJSON *raw = summary_json_number(c->valuedouble);
            raw->string = c->string; /* the member's name moves over */
            c->string = NULL;
            cJSON_ReplaceItemViaPointer(o, c, raw);
        } else {
            numbers_raw(c);
        }
    }
}

int summary_json_small(const char *text, size_t len)
{
    size_t nodes = 0;
    int in_str = 0;
    for (size_t i = 0; i < len && text[i]; i++) {
        char ch = text[i];
        if (in_str) {
            if (ch == '\\')
                i++;
            else if (ch == '"')
                in_str = 0;
        } else if (ch == '"') {
            in_str = 1;
        } else if (ch == ',' || ch == '[' || ch == '{') {
            if (++nodes > SUMMARY_NODES_MAX)
                return 0;
        }
    }
    return 1;
}

struct summary_old *summary_old_parse(const char *text)
{
    struct summary_old *old = mem_calloc(1, sizeof *old);
    /* A NUL inside a string (\u0000) cuts it short in C: never apogee's. */
    old->root = text && !strstr(text, "\\u0000") && summary_json_small(text, strlen(text))
                    ? cJSON_Parse(text)
                    : NULL;
    if (old->root && !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(old->root, "items"))) {
        cJSON_Delete(old->root);
        old->root = NULL;
    }
    if (old->root)
        numbers_raw(old->root);
    return old;
}

int summary_old_readable(const struct summary_old *old)
{
    return old && old->root;
}

void summary_old_free(struct summary_old *old)
{
    if (old)
        cJSON_Delete(old->root);
    free(old);
}

/* The old summary's entry for item `name` and its index, or NULL. */
static cJSON *find_entry(const struct summary_old *old, const char *name, int *index)
{
    if (!old || !old->root)
        return NULL;
    int k = 0;
    cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(old->root, "items"))
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(e, "name");
        if (cJSON_IsString(nm) && strcmp(nm->valuestring, name) == 0) {
            if (index)
                *index = k;
            return e;
        }
        k++;
    }
    return NULL;
}

/* The old summary's entry for item `name`, detached from old, or NULL. */
static cJSON *old_entry(struct summary_old *old, const char *name)
{
    int k;
    if (!find_entry(old, name, &k))
        return NULL;
    return cJSON_DetachItemFromArray(cJSON_GetObjectItemCaseSensitive(old->root, "items"), k);
}

/* The SHA-256 of entry e as written, less its own "entry_sha256": a
 * summary's check of its items' entries, so that an entry edited by hand
 * (a quantity, a warning) is not taken for this run's. 0, or -1 when it
 * cannot be printed. */
static int entry_digest(const cJSON *e, char hex[65])
{
    cJSON *copy = cJSON_Duplicate(e, 1);
    if (!copy)
        return -1;
    cJSON_DeleteItemFromObjectCaseSensitive(copy, "entry_sha256");
    char *text = cJSON_PrintUnformatted(copy);
    cJSON_Delete(copy);
    if (!text)
        return -1;
    struct sha256 sh;
    unsigned char d[32];
    sha256_init(&sh);
    sha256_update(&sh, text, strlen(text));
    sha256_final(&sh, d);
    sha256_hex(d, hex);
    free(text);
    return 0;
}

int summary_entry_intact(const cJSON *e)
{
    const cJSON *dg = cJSON_GetObjectItemCaseSensitive(e, "entry_sha256");
    char hex[65];
    return cJSON_IsString(dg) && entry_digest(e, hex) == 0 && strcmp(hex, dg->valuestring) == 0;
}

cJSON *summary_entry_digest(cJSON *e)
{
    char hex[65];
    cJSON_DeleteItemFromObjectCaseSensitive(e, "entry_sha256");
    if (entry_digest(e, hex) == 0)
        cJSON_AddStringToObject(e, "entry_sha256", hex);
    return e;
}

static int compare_strp(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Whether the names in files are all different (a run never lists a file
 * twice; 5000 copies of one name made a run hash it 5000 times). */
static int names_distinct(const cJSON *files)
{
    int n = cJSON_GetArraySize(files), k = 0, ok = 1;
    const char **v = mem_malloc((size_t)(n ? n : 1) * sizeof *v);
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        if (!cJSON_IsString(f)) {
            free(v);
            return 0;
        }
        v[k++] = f->valuestring;
    }
    qsort(v, (size_t)k, sizeof *v, compare_strp);
    for (int i = 1; i < k && ok; i++)
        ok = strcmp(v[i - 1], v[i]) != 0;
    free(v);
    return ok;
}

int summary_plain_name(const char *rel)
{
    return rel && *rel && !strchr(rel, '/') && strcmp(rel, ".") != 0 && strcmp(rel, "..") != 0;
}

int summary_old_current(const struct summary_old *old, const char *name, const char *inputs,
                        int dir)
{
    const cJSON *e = find_entry(old, name, NULL);
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(e, "inputs");
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(e, "files");
    const cJSON *sums = cJSON_GetObjectItemCaseSensitive(e, "sha256");
    if (!cJSON_IsString(in) || strcmp(in->valuestring, inputs) != 0 || !cJSON_IsArray(files) ||
        !cJSON_GetArraySize(files) || !names_distinct(files) || !summary_entry_intact(e))
        return 0;
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        const cJSON *want = cJSON_GetObjectItemCaseSensitive(sums, cJSON_GetStringValue(f));
        char hex[65];
        if (!cJSON_IsString(f) || !cJSON_IsString(want) || !summary_plain_name(f->valuestring) ||
            summary_hash(dir, f->valuestring, hex) != 0 || strcmp(hex, want->valuestring) != 0)
            return 0;
    }
    return 1;
}

const char *summary_old_owner(const struct summary_old *old, const char *rel)
{
    if (!old || !old->root)
        return NULL;
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(old->root, "items"))
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(e, "name"), *f;
        cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(e, "files"))
            if (cJSON_IsString(nm) && cJSON_IsString(f) && strcmp(f->valuestring, rel) == 0)
                return nm->valuestring;
    }
    return NULL;
}

size_t summary_old_warnings(const struct summary_old *old, const char *name, const char **out,
                            size_t max)
{
    size_t n = 0;
    const cJSON *w;
    cJSON_ArrayForEach(w, cJSON_GetObjectItemCaseSensitive(find_entry(old, name, NULL),
                                                           "warnings"))
        if (cJSON_IsString(w) && n++ < max)
            out[n - 1] = w->valuestring;
    return n;
}

/* A summary's first members: the version and the scene. */
static cJSON *summary_root(const struct scene *s)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "version", APOGEE_VERSION);
    /* A file name need not be UTF-8; JSON must be. */
    char *scene = utf8_sanitize(s->source);
    cJSON_AddStringToObject(root, "scene", scene);
    if (strcmp(scene, s->source) != 0)
        cJSON_AddStringToObject(root, "scene_note",
                                "the scene's file name is not UTF-8: invalid bytes are U+FFFD");
    free(scene);
    return root;
}

int summary_write_json(struct stage *st, const char *rel, cJSON *root, struct ap_err *err)
{
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    char shown[4400];
    if (!text)
        return err_fail(err, "%s: out of memory", stage_shown(st, rel, shown, sizeof shown));
    size_t len = strlen(text);
    text[len] = '\n'; /* cJSON_Print leaves room: its buffer ends in the NUL */
    int rc = stage_write(st, rel, text, len + 1, err);
    free(text);
    return rc;
}

int summary_write(struct stage *st, const struct scene *s, const struct item_result *res,
                  size_t n, struct summary_old *old, struct ap_err *err)
{
    cJSON *root = summary_root(s);
    /* In scene order: what this run rendered, and for the items it did not
     * (--only, up to date), what the folder keeps of the last run that did. */
    cJSON *items = cJSON_AddArrayToObject(root, "items");
    for (size_t k = 0; k < s->nitems; k++) {
        const struct item_result *r = NULL;
        for (size_t i = 0; i < n && !r; i++)
            if (res[i].item == &s->items[k])
                r = &res[i];
        cJSON *e = r ? item_json(r, st) : old_entry(old, s->items[k].name);
        if (e)
            cJSON_AddItemToArray(items, summary_entry_digest(e));
    }
    return summary_write_json(st, "summary.json", root, err);
}

int summary_write_part(struct stage *st, const char *rel, const struct scene *s,
                       const struct item_result *res, size_t n, int k, int nshards,
                       const char *plan, struct ap_err *err)
{
    cJSON *root = summary_root(s);
    int shard[2] = {k, nshards};
    cJSON_AddItemToObject(root, "shard", cJSON_CreateIntArray(shard, 2));
    cJSON_AddStringToObject(root, "plan", plan);
    cJSON *order = cJSON_AddArrayToObject(root, "order");
    for (size_t i = 0; i < s->nitems; i++)
        cJSON_AddItemToArray(order, cJSON_CreateString(s->items[i].name));
    cJSON *ranges = cJSON_AddObjectToObject(root, "ranges");
    cJSON *items = cJSON_AddArrayToObject(root, "items");
    for (size_t i = 0; i < n; i++) {
        cJSON_AddItemToArray(items, summary_entry_digest(item_json(&res[i], st)));
        if (res[i].item->kind == ITEM_ANIMATION) {
            double r[2] = {(double)res[i].first, (double)res[i].last};
            cJSON_AddItemToObject(ranges, res[i].item->name, json_numbers(r, 2));
        }
    }
    return summary_write_json(st, rel, root, err);
}

cJSON *summary_parse(const char *text)
{
    cJSON *root = text && summary_json_small(text, strlen(text)) ? cJSON_Parse(text) : NULL;
    if (root)
        numbers_raw(root);
    return root;
}
