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
#include "core/fs.h"
#include "core/utf8.h"
#include "core/sha256.h"
#include "output/schema.h"
#include "output/stage.h"
#include "core/mem.h"

static cJSON *params_json(const struct item *it)
{
    cJSON *o = cJSON_CreateObject();
    const struct task *m = it->task;
    for (size_t i = 0; i < m->nkeys; i++) {
        const struct param_value *v = &it->params.v[i];
        if (m->keys[i].kind == KEY_LIST || (m->keys[i].kind == KEY_REAL && v->list))
            cJSON_AddItemToObject(o, m->keys[i].name,
                                  schema_numbers(v->list, (int)v->n));
        else if (m->keys[i].kind == KEY_CHOICE)
        {
            char word[KEY_WORD_MAX];
            cJSON_AddStringToObject(o, m->keys[i].name,
                                    task_key_choice(&m->keys[i], (int)v->x, word));
        }
        else if ((m->keys[i].flags & KEY_AUTO) && v->line == 0)
            cJSON_AddStringToObject(o, m->keys[i].name, schema_word(SW_AUTO));
        else
            cJSON_AddItemToObject(o, m->keys[i].name, schema_number(v->x));
    }
    return o;
}

static cJSON *quantity_json(const struct quantity *e)
{
    if (e->kind == Q_NUMBER)
        return schema_number(e->value);
    if (e->kind == Q_LIST)
        return schema_numbers(e->list, (int)e->n);
    cJSON *list = cJSON_CreateArray();
    for (size_t k = 0; k < e->n; k++) {
        cJSON *rec = cJSON_CreateObject();
        for (int f = 0; f < e->records[k].n; f++)
            cJSON_AddItemToObject(rec, e->records[k].names[f],
                                  schema_number(e->records[k].values[f]));
        cJSON_AddItemToArray(list, rec);
    }
    return list;
}

/* "error": the estimated absolute error of each integrated quantity, by
 * the quantity's name (an array of a sweep's); left out when none is. */
static void add_errors(cJSON *o, cJSON *errors)
{
    if (errors->child)
        schema_put(o, SK_ERROR, errors);
    else
        cJSON_Delete(errors);
}

/* "sweep": the mode, the swept keys, and each combination's values in the
 * order of the quantities' arrays. */
static cJSON *sweep_json(const struct item *it)
{
    cJSON *o = cJSON_CreateObject();
    schema_put_word(o, SK_MODE, (enum schema_word)(SW_OVERLAY + it->sweep.mode));
    cJSON *keys = schema_put_array(o, SK_KEYS);
    for (int j = 0; j < it->sweep.nkeys; j++)
        cJSON_AddItemToArray(keys, cJSON_CreateString(it->task->keys[it->sweep.key[j]].name));
    cJSON *vals = schema_put_array(o, SK_VALUES);
    for (size_t i = 0; i < it->sweep.count; i++) {
        double v[SWEEP_MAX_KEYS];
        for (int j = 0; j < it->sweep.nkeys; j++)
            v[j] = scene_sweep_value(it, i, j);
        cJSON_AddItemToArray(vals, it->sweep.nkeys == 1
                                       ? schema_number(v[0])
                                       : schema_numbers(v, it->sweep.nkeys));
    }
    return o;
}

/* SHA-256 of the regular file rel in folder dir, as hex; 0, or -1. */
static int hash_file(int dir, const char *rel, char hex[65])
{
    int fd = fs_open_file(dir, rel);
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
    DIR *d = fs_open_dir(dir, rel);
    if (!d)
        return -1;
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
    qsort(names.v, names.n, sizeof *names.v, fs_name_order);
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
    cJSON *h = schema_put_object(o, SK_SHA256);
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
    static const enum schema_key names[SCALE_COUNT] = {SK_VELOCITY, SK_ACCELERATION, SK_FORCE};
    cJSON *v = NULL, *scales = NULL;
    for (int k = 0; k < SCALE_COUNT; k++) {
        if (!(rep->arrow_value[k] > 0))
            continue;
        if (!v) {
            v = schema_put_object(o, SK_VECTORS);
            scales = schema_put_object(v, SK_SCALES);
        }
        cJSON *s = schema_put_object(scales, names[k]);
        schema_put_number(s, SK_VALUE, rep->arrow_value[k]);
        schema_put_number(s, SK_PX_PER_UNIT, rep->arrow_px[k]);
        schema_put_string(s, SK_UNIT, plot_scale_unit_ascii[k]);
    }
    if (!v)
        return;
    /* Each kind's colour. */
    cJSON *colors = schema_put_object(v, SK_COLORS);
    for (int k = 0; k < ARROW_COUNT; k++) {
        const struct rgba *c = &plot_arrow_kinds[k].color;
        int rgb[3] = {(int)lround(c->r * 255), (int)lround(c->g * 255), (int)lround(c->b * 255)};
        cJSON_AddItemToObject(colors, plot_arrow_kinds[k].name, cJSON_CreateIntArray(rgb, 3));
    }
    cJSON *arrows = schema_put_array(v, SK_ARROWS);
    for (size_t i = 0; i < rep->arrows.n; i++) {
        const struct layout_arrow *a = &rep->arrows.v[i];
        cJSON *aj = cJSON_CreateObject();
        schema_put_string(aj, SK_SERIES, a->series);
        schema_put_string(aj, SK_KIND, plot_arrow_kinds[a->kind].name);
        schema_put_number(aj, SK_T, a->t);
        double from[2] = {a->x0, a->y0}, to[2] = {a->x1, a->y1};
        schema_put_numbers(aj, SK_FROM_PX, from, 2);
        schema_put_numbers(aj, SK_TO_PX, to, 2);
        schema_put_number(aj, SK_MAGNITUDE, a->magnitude);
        cJSON_AddItemToArray(arrows, aj);
    }
}

/* An item's first members: what it is, its files and their hashes, its
 * alternative text, and the picture: pixels, their resolution and the
 * page of a vector file. */
static void item_head(cJSON *o, const struct item_result *r, const struct stage *st)
{
    const struct item *it = r->item;
    schema_put_string(o, SK_NAME, it->name);
    schema_put_word(o, SK_KIND, it->kind == ITEM_FIGURE ? SW_FIGURE : SW_ANIMATION);
    schema_put_number(o, SK_TASK, it->task->number);
    schema_put_string(o, SK_MODEL, it->task->name);
    schema_put_string(o, SK_INPUTS, r->inputs);
    cJSON *files = schema_put_array(o, SK_FILES);
    cJSON_AddItemToArray(files, cJSON_CreateString(r->file));
    for (size_t i = 0; i < r->more.n; i++)
        cJSON_AddItemToArray(files, cJSON_CreateString(r->more.v[i]));
    if (r->csv)
        cJSON_AddItemToArray(files, cJSON_CreateString(r->csv));
    add_hashes(o, files, st);
    if (r->alt)
        schema_put_string(o, SK_ALT, r->alt);
    double size[2] = {it->opts.width, it->opts.height}, page[2];
    scene_page_pt(&it->opts, page);
    schema_put_numbers(o, SK_SIZE_PX, size, 2);
    schema_put_number(o, SK_DPI, it->opts.dpi);
    schema_put_numbers(o, SK_PAGE_PT, page, 2);
}

/* An animation's members: frames, their rate and times, its videos. */
static void item_animation(cJSON *o, const struct item_result *r)
{
    const struct item *it = r->item;
    int frames = it->sweep.nkeys && it->sweep.mode == SWEEP_FRAMES ? (int)it->sweep.count
                                                                   : it->frames;
    schema_put_number(o, SK_FRAMES, frames);
    schema_put_number(o, SK_FPS, it->fps);
    /* Frame i shows the motion at min(i frame_dt, t_end), the last at
     * t_end: what a text's or marker's reveal time "t" is read against. */
    if (it->sweep.mode != SWEEP_FRAMES && r->frame_dt > 0 && isfinite(r->t_end)) {
        schema_put_number(o, SK_T_END, r->t_end);
        schema_put_number(o, SK_FRAME_DT, r->frame_dt);
    }
    /* The video keys, where given: what a shard's join needs to make
     * the videos (without a video key, --merge --video makes MP4s). */
    if (it->video_line) {
        cJSON *v = schema_put_array(o, SK_VIDEO);
        for (int k = 0; k < VIDEO_COUNT; k++)
            if (it->videos & (1u << k))
                cJSON_AddItemToArray(v, cJSON_CreateString(scene_video_ext[k]));
    }
    if (it->crf >= 0)
        schema_put_number(o, SK_CRF, it->crf);
    if (!it->keep_frames)
        schema_put_bool(o, SK_KEEP_FRAMES, 0);
}

/* "quantities" and "error" (add_errors), and a sweep's "sweep". */
static void item_quantities(cJSON *o, const struct item_result *r)
{
    cJSON *q = schema_put_object(o, SK_QUANTITIES);
    cJSON *errors = cJSON_CreateObject();
    if (!r->nswept) {
        for (size_t i = 0; i < r->quantities.v.n; i++) {
            const struct quantity *e = &r->quantities.v.v[i];
            cJSON_AddItemToObject(q, e->name, quantity_json(e));
            if (e->kind == Q_NUMBER && isfinite(e->error))
                cJSON_AddItemToObject(errors, e->name, schema_number(e->error));
        }
        add_errors(o, errors);
        return;
    }
    /* Each quantity an array, one entry a combination (null where a
     * combination has none: a flight that does not land). */
    for (size_t c = 0; c < r->nswept; c++)
        for (size_t i = 0; i < r->swept[c].v.n; i++) {
            const char *name = r->swept[c].v.v[i].name;
            if (cJSON_GetObjectItemCaseSensitive(q, name))
                continue;
            cJSON *arr = cJSON_AddArrayToObject(q, name), *earr = cJSON_CreateArray();
            int any_error = 0;
            for (size_t d = 0; d < r->nswept; d++) {
                const struct quantity *e = quantity_find(&r->swept[d], name);
                cJSON_AddItemToArray(arr, e ? quantity_json(e) : cJSON_CreateNull());
                int has = e && e->kind == Q_NUMBER && isfinite(e->error);
                any_error |= has;
                cJSON_AddItemToArray(earr, has ? schema_number(e->error) : cJSON_CreateNull());
            }
            if (any_error)
                cJSON_AddItemToObject(errors, name, earr);
            else
                cJSON_Delete(earr);
        }
    add_errors(o, errors);
    schema_put(o, SK_SWEEP, sweep_json(r->item));
}

/* A colour as [R, G, B], 0..255. */
static void put_rgb(cJSON *o, enum schema_key k, struct rgba c)
{
    int rgb[3] = {(int)lround(c.r * 255), (int)lround(c.g * 255), (int)lround(c.b * 255)};
    schema_put_ints(o, k, rgb, 3);
}

/* One entry of "series": its points, its line and its markers. */
static cJSON *series_json(const struct layout_series *s)
{
    cJSON *sj = cJSON_CreateObject();
    schema_put_string(sj, SK_LABEL, s->name);
    schema_put_number(sj, SK_PANEL, s->panel);
    schema_put_number(sj, SK_POINTS, (double)s->points);
    schema_put_number(sj, SK_KEPT, (double)s->kept);
    schema_put_number(sj, SK_MAX_DEV_PX, s->max_dev_px);
    put_rgb(sj, SK_COLOR, s->color);
    schema_put_number(sj, SK_WIDTH_PX, s->width_px);
    double dash[2] = {s->dash_on_px, s->dash_off_px};
    schema_put_numbers(sj, SK_DASH_PX, dash, 2);
    /* Per-step markers: how many, and which points where some are left
     * out to keep them apart (every point's marker otherwise). */
    schema_put_number(sj, SK_MARKER_COUNT, (double)s->n_markers);
    if (s->marker_at) {
        cJSON *at = schema_put_array(sj, SK_MARKERS_AT);
        for (size_t j = 0; j < s->n_markers; j++)
            cJSON_AddItemToArray(at, cJSON_CreateNumber((double)s->marker_at[j]));
    }
    schema_put_number(sj, SK_MARKER_PX, s->marker_px);
    if (s->time_step > 0) {
        /* time_marks: the step and each dot's centre, px. */
        cJSON *tm = schema_put_object(sj, SK_TIME_MARKS);
        schema_put_number(tm, SK_STEP, s->time_step);
        schema_put_number(tm, SK_R_PX, s->time_mark_px);
        cJSON *px = schema_put_array(tm, SK_PX);
        for (size_t j = 0; j < s->n_time_marks; j++)
            cJSON_AddItemToArray(px, schema_numbers(s->time_marks + 2 * j, 2));
    }
    return sj;
}

/* An array member k of o holding each string of v[0..n). */
static void put_strings(cJSON *o, enum schema_key k, char *const *v, size_t n)
{
    cJSON *a = schema_put_array(o, k);
    for (size_t i = 0; i < n; i++)
        cJSON_AddItemToArray(a, cJSON_CreateString(v[i]));
}

/* The layout: "panels", "legend", "series", the fonts and the clock. */
static void item_layout(cJSON *o, const struct layout_report *rep)
{
    cJSON *panels = schema_put_array(o, SK_PANELS);
    for (size_t i = 0; i < rep->panels.n; i++) {
        const struct layout_panel *p = &rep->panels.v[i];
        cJSON *pj = cJSON_CreateObject();
        double x[2] = {p->x0, p->x1}, y[2] = {p->y0, p->y1};
        int px[4] = {p->left, p->top, p->right, p->bottom};
        schema_put_numbers(pj, SK_X, x, 2);
        schema_put_numbers(pj, SK_Y, y, 2);
        schema_put_ints(pj, SK_PLOT_PX, px, 4);
        if (p->has_legend)
            schema_put_ints(pj, SK_LEGEND_PX, p->legend_px, 4);
        cJSON_AddItemToArray(panels, pj);
    }
    put_strings(o, SK_LEGEND, rep->legend.v, rep->legend.n);
    cJSON *series = schema_put_array(o, SK_SERIES);
    for (size_t i = 0; i < rep->series.n; i++)
        cJSON_AddItemToArray(series, series_json(&rep->series.v[i]));
    schema_put_number(o, SK_FONT_PX, rep->font_px);
    put_strings(o, SK_FONTS, rep->fonts.v, rep->fonts.n);
    if (rep->clock_panel >= 0) {
        const struct dlist_rect *b = &rep->clock_box;
        cJSON *cj = schema_put_object(o, SK_CLOCK);
        schema_put_number(cj, SK_PANEL, rep->clock_panel);
        double box[4] = {b->x0, b->y0, b->x1, b->y1};
        schema_put_numbers(cj, SK_BOX_PX, box, 4);
    }
}

/* What is drawn over the plot: "texts" and "markers". */
static void item_marks(cJSON *o, const struct layout_report *rep)
{
    cJSON *texts = schema_put_array(o, SK_TEXTS);
    for (size_t i = 0; i < rep->texts.n; i++) {
        const struct layout_text *t = &rep->texts.v[i];
        cJSON *tj = cJSON_CreateObject();
        schema_put_string(tj, SK_TEXT, t->text);
        schema_put_string(tj, SK_ROLE, layout_text_role_name(t->role));
        schema_put_ints(tj, SK_BOX, t->box, 4);
        if (isfinite(t->t))
            schema_put_number(tj, SK_T, t->t);
        cJSON_AddItemToArray(texts, tj);
    }
    cJSON *marks = schema_put_array(o, SK_MARKERS);
    for (size_t i = 0; i < rep->marks.n; i++) {
        const struct layout_mark *m = &rep->marks.v[i];
        cJSON *mj = cJSON_CreateObject();
        schema_put_number(mj, SK_PANEL, m->panel);
        double xy[2] = {m->x, m->y};
        schema_put_numbers(mj, SK_PX, xy, 2);
        schema_put_number(mj, SK_R, m->r);
        put_rgb(mj, SK_COLOR, m->color);
        if (isfinite(m->t))
            schema_put_number(mj, SK_T, m->t);
        cJSON_AddItemToArray(marks, mj);
    }
}

static cJSON *item_json(const struct item_result *r, const struct stage *st)
{
    cJSON *o = cJSON_CreateObject();
    item_head(o, r, st);
    if (r->item->kind == ITEM_ANIMATION)
        item_animation(o, r);
    schema_put(o, SK_PARAMS, params_json(r->item));
    item_quantities(o, r);
    item_layout(o, &r->report);
    add_vectors(o, &r->report);
    item_marks(o, &r->report);
    put_strings(o, SK_WARNINGS, r->report.warnings.v, r->report.warnings.n);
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
            cJSON *raw = schema_number(c->valuedouble);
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
    if (old->root && !schema_get_array(old->root, SK_ITEMS)) {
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
    cJSON_ArrayForEach(e, schema_get(old->root, SK_ITEMS))
    {
        const char *nm = schema_get_string(e, SK_NAME);
        if (nm && strcmp(nm, name) == 0) {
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
    return cJSON_DetachItemFromArray(schema_get(old->root, SK_ITEMS), k);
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
    schema_delete(copy, SK_ENTRY_SHA256);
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
    const char *dg = schema_get_string(e, SK_ENTRY_SHA256);
    char hex[65];
    return dg && entry_digest(e, hex) == 0 && strcmp(hex, dg) == 0;
}

cJSON *summary_entry_digest(cJSON *e)
{
    char hex[65];
    schema_delete(e, SK_ENTRY_SHA256);
    if (entry_digest(e, hex) == 0)
        schema_put_string(e, SK_ENTRY_SHA256, hex);
    return e;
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
    qsort(v, (size_t)k, sizeof *v, fs_name_order);
    for (int i = 1; i < k && ok; i++)
        ok = strcmp(v[i - 1], v[i]) != 0;
    free(v);
    return ok;
}

int summary_old_current(const struct summary_old *old, const char *name, const char *inputs,
                        int dir)
{
    const cJSON *e = find_entry(old, name, NULL);
    const char *in = schema_get_string(e, SK_INPUTS);
    const cJSON *files = schema_get_array(e, SK_FILES);
    const cJSON *sums = schema_get(e, SK_SHA256);
    if (!in || strcmp(in, inputs) != 0 || !files ||
        !cJSON_GetArraySize(files) || !names_distinct(files) || !summary_entry_intact(e))
        return 0;
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        const cJSON *want = cJSON_GetObjectItemCaseSensitive(sums, cJSON_GetStringValue(f));
        char hex[65];
        if (!cJSON_IsString(f) || !cJSON_IsString(want) ||
            !fs_plain_name(f->valuestring, FS_HIDDEN) ||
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
    cJSON_ArrayForEach(e, schema_get(old->root, SK_ITEMS))
    {
        const char *nm = schema_get_string(e, SK_NAME);
        const cJSON *f;
        cJSON_ArrayForEach(f, schema_get(e, SK_FILES))
            if (nm && cJSON_IsString(f) && strcmp(f->valuestring, rel) == 0)
                return nm;
    }
    return NULL;
}

size_t summary_old_warnings(const struct summary_old *old, const char *name, const char **out,
                            size_t max)
{
    size_t n = 0;
    const cJSON *w;
    cJSON_ArrayForEach(w, schema_get(find_entry(old, name, NULL), SK_WARNINGS))
        if (cJSON_IsString(w) && n++ < max)
            out[n - 1] = w->valuestring;
    return n;
}

/* A summary's first members: the version and the scene. */
static cJSON *summary_root(const struct scene *s)
{
    cJSON *root = cJSON_CreateObject();
    schema_put_string(root, SK_VERSION, APOGEE_VERSION);
    /* A file name need not be UTF-8; JSON must be. */
    char *scene = utf8_sanitize(s->source);
    schema_put_string(root, SK_SCENE, scene);
    if (strcmp(scene, s->source) != 0)
        schema_put_string(root, SK_SCENE_NOTE,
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
    cJSON *items = schema_put_array(root, SK_ITEMS);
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
    schema_put_ints(root, SK_SHARD, shard, 2);
    schema_put_string(root, SK_PLAN, plan);
    cJSON *order = schema_put_array(root, SK_ORDER);
    for (size_t i = 0; i < s->nitems; i++)
        cJSON_AddItemToArray(order, cJSON_CreateString(s->items[i].name));
    cJSON *ranges = schema_put_object(root, SK_RANGES);
    cJSON *items = schema_put_array(root, SK_ITEMS);
    for (size_t i = 0; i < n; i++) {
        cJSON_AddItemToArray(items, summary_entry_digest(item_json(&res[i], st)));
        if (res[i].item->kind == ITEM_ANIMATION) {
            double r[2] = {(double)res[i].first, (double)res[i].last};
            cJSON_AddItemToObject(ranges, res[i].item->name, schema_numbers(r, 2));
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
