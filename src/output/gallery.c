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
#include "output/compare.h"
#include "output/schema.h"
#include "output/summary.h"
#include "png/pngread.h"
#include "png/pngwrite.h"
#include "core/mem.h"


/* ---- the comparison ---- */

struct compare {
    cJSON *root;  /* compare.json, or NULL */
    int dir;      /* OUT/compare, or -1 */
    struct ap_err note; /* why it is not shown, or "" */
};

static const cJSON *compare_items(const struct compare *c)
{
    const cJSON *items = schema_get(c->root, SK_ITEMS);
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
        const char *s = schema_get_string(e, SK_SCENE), *nm = schema_get_string(e, SK_NAME);
        if (s && nm && strcmp(s, stem) == 0 && strcmp(nm, name) == 0)
            return e;
    }
    return NULL;
}

/* A status as a badge; an unknown word is shown, escaped, unstyled. */
static void put_badge(struct strbuf *p, const char *status)
{
    const char *cls = "";
    for (int w = SW_IDENTICAL; w <= SW_MISSING; w++)
        if (schema_is_word(status, (enum schema_word)w))
            cls = schema_word((enum schema_word)w);
    strbuf_printf(p, " <span class=\"badge %s\">", cls);
    page_put_text(p, schema_is_word(status, SW_WITHIN) ? "within tolerance" : status, 40);
    strbuf_puts(p, "</span>");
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
        if (!fs_plain_name(name, 0))
            continue;
        int type = page_entry_type(dir, name);
        if (type == S_IFREG && fs_has_suffix(name, ".png")) {
            snprintf(rel, size, "%s", name);
            return 0;
        }
        if (type == S_IFDIR) {
            snprintf(rel, size, "%s/frame_00000.png", name);
            if (page_entry_type(dir, rel) == S_IFREG)
                return 0;
        }
    }
    return -1;
}

/* The link target of an item's thumbnail: its PNG, or an animation's
 * folder (where the frames are). */
static void thumb_href(struct strbuf *h, const char *stem, const char *rel)
{
    page_put_url_segment(h, stem);
    strbuf_puts(h, "/");
    const char *frame = strstr(rel, "/frame_00000.png");
    if (frame) {
        char folder[512];
        snprintf(folder, sizeof folder, "%.*s", (int)(frame - rel), rel);
        page_put_url_segment(h, folder);
        strbuf_puts(h, "/");
    } else {
        page_put_url_segment(h, rel);
    }
}

/* An item's thumbnail, or a placeholder naming the files it has. */
static void put_item_thumb(struct strbuf *p, int dir, const char *stem, const cJSON *item)
{
    const cJSON *files = schema_get(item, SK_FILES);
    const char *name = schema_get_string(item, SK_NAME);
    char rel[600];
    if (!cJSON_IsArray(files) || item_png(dir, files, rel, sizeof rel)) {
        struct strbuf t = {0};
        strbuf_puts(&t, "No PNG");
        const cJSON *f;
        int i = 0;
        cJSON_ArrayForEach(f, files) {
            if (!cJSON_IsString(f))
                continue;
            strbuf_puts(&t, i ? ", " : ": ");
            if (i++ == 5) {
                strbuf_puts(&t, "\xE2\x80\xA6");
                break;
            }
            strbuf_append(&t, f->valuestring, page_utf8_cut(f->valuestring, strlen(f->valuestring), 80));
        }
        page_put_placeholder(p, t.s);
        free(t.s);
        return;
    }
    char shown[1200], alt[MAX_ALT + 700];
    snprintf(shown, sizeof shown, "%s/%s", stem, rel);
    /* The figure's own alternative text (summary.json's), else its name. */
    const char *own = schema_get_string(item, SK_ALT);
    if (own)
        snprintf(alt, sizeof alt, "%s", own);
    else
        snprintf(alt, sizeof alt, "%s: %s", name ? name : "item", rel);
    struct strbuf h = {0};
    thumb_href(&h, stem, rel);
    page_put_thumb(p, dir, rel, shown, h.s, alt);
    free(h.s);
}

/* The line under an item's name: kind, task, model, size; an animation's
 * frames; a sweep's keys and number of values. */
static void put_meta(struct strbuf *p, const cJSON *item)
{
    const char *kind = schema_get_string(item, SK_KIND), *model = schema_get_string(item, SK_MODEL);
    const cJSON *task = schema_get(item, SK_TASK);
    const cJSON *size = schema_get(item, SK_SIZE_PX);
    const cJSON *dpi = schema_get(item, SK_DPI);
    const cJSON *frames = schema_get(item, SK_FRAMES);
    const cJSON *fps = schema_get(item, SK_FPS);
    strbuf_puts(p, "<p class=\"meta\">");
    page_put_text(p, kind ? kind : "item", 40);
    if (cJSON_IsNumber(task))
        strbuf_printf(p, " \xC2\xB7 task %.6g", task->valuedouble);
    if (model) {
        strbuf_puts(p, " (");
        page_put_text(p, model, 60);
        strbuf_puts(p, ")");
    }
    if (cJSON_GetArraySize(size) == 2 && cJSON_IsNumber(size->child) &&
        cJSON_IsNumber(size->child->next))
        strbuf_printf(p, " \xC2\xB7 %.6g\xC3\x97%.6g px", size->child->valuedouble,
             size->child->next->valuedouble);
    if (cJSON_IsNumber(dpi))
        strbuf_printf(p, " \xC2\xB7 %.6g dpi", dpi->valuedouble);
    if (cJSON_IsNumber(frames)) {
        strbuf_printf(p, " \xC2\xB7 %.6g frames", frames->valuedouble);
        if (cJSON_IsNumber(fps))
            strbuf_printf(p, " at %.6g fps", fps->valuedouble);
    }
    const cJSON *sweep = schema_get(item, SK_SWEEP);
    if (cJSON_IsObject(sweep)) {
        const char *mode = schema_get_string(sweep, SK_MODE);
        const cJSON *keys = schema_get(sweep, SK_KEYS);
        const cJSON *values = schema_get(sweep, SK_VALUES);
        strbuf_puts(p, "<br>sweep");
        if (mode) {
            strbuf_puts(p, " (");
            page_put_text(p, mode, 20);
            strbuf_puts(p, ")");
        }
        const cJSON *k;
        int i = 0;
        cJSON_ArrayForEach(k, keys) {
            if (!cJSON_IsString(k))
                continue;
            if (i == 8) {
                strbuf_puts(p, ", \xE2\x80\xA6");
                break;
            }
            strbuf_puts(p, i++ ? ", " : " of ");
            page_put_text(p, k->valuestring, 40);
        }
        if (cJSON_IsArray(values)) {
            struct strbuf t = {0};
            page_value_text(&t, values, 0);
            strbuf_puts(p, ": ");
            page_put_text(p, t.s ? t.s : "", MAX_VALUE);
            free(t.s);
        }
    }
    strbuf_puts(p, "</p>");
}

/* The title as drawn: its lines (texts of role "title", then "subtitle") joined. */
static void put_title(struct strbuf *p, const cJSON *item)
{
    const cJSON *texts = schema_get(item, SK_TEXTS), *t;
    struct strbuf line = {0};
    int i = 0;
    cJSON_ArrayForEach(t, texts) {
        if (i++ >= 1000)
            break;
        const char *role = schema_get_string(t, SK_ROLE), *text = schema_get_string(t, SK_TEXT);
        if (role && text && (schema_is_word(role, SW_TITLE) || schema_is_word(role, SW_SUBTITLE)) &&
            line.n < MAX_TEXT) {
            if (line.n)
                strbuf_puts(&line, " ");
            strbuf_append(&line, text, strnlen(text, MAX_TEXT + 1));
        }
    }
    if (line.n) {
        strbuf_puts(p, "<p class=\"title\">");
        page_put_text(p, line.s, MAX_TEXT);
        strbuf_puts(p, "</p>");
    }
    free(line.s);
}

static void put_warnings(struct strbuf *p, const cJSON *item)
{
    const cJSON *w = schema_get(item, SK_WARNINGS), *e;
    int n = cJSON_IsArray(w) ? cJSON_GetArraySize(w) : 0, i = 0;
    if (!n)
        return;
    strbuf_puts(p, "<ul class=\"warn\">");
    cJSON_ArrayForEach(e, w) {
        if (i++ >= MAX_WARNINGS)
            break;
        strbuf_puts(p, "<li>");
        page_put_text(p, cJSON_IsString(e) ? e->valuestring : "(not a string)", MAX_TEXT);
        strbuf_puts(p, "</li>");
    }
    if (n > MAX_WARNINGS)
        strbuf_printf(p, "<li>\xE2\x80\xA6 and %d more</li>", n - MAX_WARNINGS);
    strbuf_puts(p, "</ul>");
}

/* A link to every file the item lists that is there; the others named,
 * unlinked, with the reason. */
static void put_files(struct strbuf *p, int dir, const char *stem, const cJSON *item)
{
    const cJSON *files = schema_get(item, SK_FILES), *f;
    if (!cJSON_IsArray(files))
        return;
    int n = cJSON_GetArraySize(files), i = 0;
    strbuf_puts(p, "<p class=\"files\">");
    cJSON_ArrayForEach(f, files) {
        if (i++ >= MAX_FILES)
            break;
        const char *name = cJSON_IsString(f) ? f->valuestring : NULL;
        int type = fs_plain_name(name, 0) ? page_entry_type(dir, name) : 0;
        if (type) {
            strbuf_puts(p, "<a href=\"");
            page_put_url_segment(p, stem);
            strbuf_puts(p, "/");
            page_put_url_segment(p, name);
            strbuf_puts(p, type == S_IFDIR ? "/\">" : "\">");
            page_put_text(p, name, MAX_TEXT);
            strbuf_puts(p, type == S_IFDIR ? "/</a> " : "</a> ");
        } else {
            strbuf_puts(p, "<span class=\"missing\">");
            page_put_text(p, name ? name : "(not a string)", 80);
            strbuf_puts(p, !name ? "" : fs_plain_name(name, 0) ? " (missing)" : " (not a file name)");
            strbuf_puts(p, "</span> ");
        }
    }
    if (n > MAX_FILES)
        strbuf_printf(p, "\xE2\x80\xA6 and %d more", n - MAX_FILES);
    strbuf_puts(p, "</p>");
}

/* The anchor of an item's card: its scene and name, URL-encoded (no
 * spaces, so a valid id whatever the names). */
static void put_card_id(struct strbuf *p, const char *prefix, const char *stem, const char *name)
{
    strbuf_puts(p, prefix);
    page_put_url_segment(p, stem);
    strbuf_puts(p, "/");
    page_put_url_segment(p, name);
}

static void put_card(struct strbuf *p, int dir, const char *stem, const cJSON *item,
                     const struct compare *cmp)
{
    const char *name = schema_get_string(item, SK_NAME);
    if (!name)
        name = "(no name)";
    strbuf_puts(p, "<article class=\"card\" id=\"");
    put_card_id(p, "", stem, name);
    strbuf_puts(p, "\" data-scene=\"");
    page_put_text(p, stem, 1000);
    strbuf_puts(p, "\" data-name=\"");
    page_put_text(p, name, 1000);
    strbuf_puts(p, "\"><div class=\"thumb\">");
    put_item_thumb(p, dir, stem, item);
    strbuf_puts(p, "</div><h3>");
    page_put_text(p, name, 120);
    const cJSON *c = cmp->root ? compare_find(cmp, stem, name) : NULL;
    const char *status = schema_get_string(c, SK_STATUS);
    if (status) {
        int listed = schema_is_word(status, SW_CHANGED) || schema_is_word(status, SW_NEW);
        if (listed) {
            strbuf_puts(p, " <a href=\"#");
            put_card_id(p, "changed/", stem, name);
            strbuf_puts(p, "\">");
        }
        put_badge(p, status);
        if (listed)
            strbuf_puts(p, "</a>");
    }
    strbuf_puts(p, "</h3>");
    put_meta(p, item);
    put_title(p, item);
    page_put_table(p, "parameters", schema_get(item, SK_PARAMS));
    page_put_table(p, schema_key(SK_QUANTITIES), schema_get(item, SK_QUANTITIES));
    put_warnings(p, item);
    put_files(p, dir, stem, item);
    strbuf_puts(p, "</article>\n");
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
    const cJSON *items = schema_get(s->root, SK_ITEMS);
    return cJSON_IsArray(items) ? items : NULL;
}

static const cJSON *scene_item(const struct scene_page *s, const char *name)
{
    const cJSON *e;
    int i = 0;
    cJSON_ArrayForEach(e, scene_items(s)) {
        if (i++ >= MAX_ITEMS)
            break;
        const char *nm = schema_get_string(e, SK_NAME);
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
    s->dir = fs_open_folder(out, stem);
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/%s/summary.json", out_shown, stem);
    struct ap_err err;
    if (s->dir < 0) {
        err_fail(&s->note, "%s/%s: cannot open: %s", out_shown, stem,
                 strerror(errno));
    } else if (!(s->root = page_read_json(s->dir, "summary.json", shown, &err))) {
        err_fail(&s->note, "%s", err.msg);
    } else if (!scene_items(s)) {
        err_fail(&s->note, "%s: no \"items\" list", shown);
    }
}

static void scene_close(struct scene_page *s)
{
    if (s->dir >= 0)
        close(s->dir);
    cJSON_Delete(s->root);
}

static void put_scene(struct strbuf *p, const struct scene_page *s, size_t index,
                      const struct compare *cmp)
{
    strbuf_printf(p, "<section class=\"scene\" id=\"scene-%zu\"><h2>", index);
    page_put_text(p, s->stem, MAX_TEXT);
    const char *path = schema_get_string(s->root, SK_SCENE);
    if (path) {
        strbuf_puts(p, " <small>");
        page_put_text(p, path, MAX_TEXT);
        strbuf_puts(p, "</small>");
    }
    strbuf_puts(p, "</h2>\n");
    const char *note = schema_get_string(s->root, SK_SCENE_NOTE);
    if (note) {
        strbuf_puts(p, "<p class=\"note\">");
        page_put_text(p, note, MAX_TEXT);
        strbuf_puts(p, "</p>");
    }
    if (s->note.msg[0]) {
        strbuf_puts(p, "<p class=\"note\">");
        page_put_text(p, s->note.msg, AP_ERR_MSG);
        strbuf_puts(p, "</p>");
    }
    const cJSON *items = scene_items(s), *e;
    int n = cJSON_GetArraySize(items), i = 0;
    if (items && !n)
        strbuf_puts(p, "<p class=\"note\">No items.</p>");
    strbuf_puts(p, "<div class=\"grid\">\n");
    cJSON_ArrayForEach(e, items) {
        if (i++ >= MAX_ITEMS)
            break;
        if (cJSON_IsObject(e))
            put_card(p, s->dir, s->stem, e, cmp);
    }
    strbuf_puts(p, "</div>");
    if (n > MAX_ITEMS)
        strbuf_printf(p, "<p class=\"note\">\xE2\x80\xA6 and %d more items, not shown.</p>",
             n - MAX_ITEMS);
    strbuf_puts(p, "</section>\n");
}

/* ---- the comparison's section ---- */

/* A changed item's diff images, the first few, as thumbnails linked to
 * the full images (OUT/compare/...). */
static void put_diff_thumbs(struct strbuf *p, const struct compare *cmp, const cJSON *files)
{
    const cJSON *f;
    int shown = 0, i = 0;
    cJSON_ArrayForEach(f, files) {
        if (shown >= MAX_DIFFS || i++ >= MAX_FILES)
            break;
        const char *diff = schema_get_string(f, SK_DIFF), *file = schema_get_string(f, SK_FILE);
        if (!diff)
            continue;
        strbuf_puts(p, "<figure><div class=\"thumb\">");
        if (!fs_plain_path(diff)) {
            page_put_placeholder(p, "No thumbnail: the diff image's path is not a relative path");
        } else if (cmp->dir < 0) {
            page_put_placeholder(p, "No thumbnail: cannot open the folder " COMPARE_DIR);
        } else {
            char shown_path[1100];
            snprintf(shown_path, sizeof shown_path, COMPARE_DIR "/%s", diff);
            struct strbuf h = {0};
            strbuf_puts(&h, COMPARE_DIR "/");
            page_put_url_path(&h, diff);
            page_put_thumb(p, cmp->dir, diff, shown_path, h.s, shown_path);
            free(h.s);
        }
        strbuf_puts(p, "</div><figcaption>difference: ");
        page_put_text(p, file ? file : diff, 120);
        strbuf_puts(p, "</figcaption></figure>");
        shown++;
    }
}

/* Each file's status and differences, as compare.json gives them. */
static void put_diff_table(struct strbuf *p, const cJSON *files)
{
    int n = cJSON_GetArraySize(files), rows = 0;
    if (!n)
        return;
    strbuf_puts(p, "<table class=\"kv\"><caption>files</caption>");
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        if (rows++ >= MAX_DIFF_ROWS)
            break;
        const char *file = schema_get_string(f, SK_FILE), *status = schema_get_string(f, SK_STATUS);
        const char *note = schema_get_string(f, SK_NOTE);
        const cJSON *rms = schema_get(f, SK_RMS);
        const cJSON *max = schema_get(f, SK_MAX);
        const cJSON *frames = schema_get(f, SK_FRAMES);
        const cJSON *fch = schema_get(f, SK_FRAMES_CHANGED);
        strbuf_puts(p, "<tr><th>");
        page_put_text(p, file ? file : "?", 80);
        strbuf_puts(p, "</th><td>");
        page_put_text(p, status ? status : "", 40);
        if (cJSON_IsNumber(fch) && cJSON_IsNumber(frames))
            strbuf_printf(p, " \xC2\xB7 %.0f of %.0f frames changed", fch->valuedouble,
                 frames->valuedouble);
        if (cJSON_IsNumber(rms))
            strbuf_printf(p, " \xC2\xB7 RMS %.4g", rms->valuedouble);
        if (cJSON_IsNumber(max))
            strbuf_printf(p, " \xC2\xB7 max %.4g", max->valuedouble);
        if (note) {
            strbuf_puts(p, " \xC2\xB7 ");
            page_put_text(p, note, MAX_TEXT);
        }
        strbuf_puts(p, "</td></tr>");
    }
    if (n > MAX_DIFF_ROWS)
        strbuf_printf(p, "<tr><th></th><td>\xE2\x80\xA6 and %d more</td></tr>", n - MAX_DIFF_ROWS);
    strbuf_puts(p, "</table>");
}

/* What changed in an item's parameters or quantities: a row each,
 * baseline -> this run (compare.json's "params" and "quantities": lists of
 * {name, base, new, rel}). */
static void put_value_changes(struct strbuf *p, const char *caption, const cJSON *list)
{
    int n = cJSON_IsArray(list) ? cJSON_GetArraySize(list) : 0, rows = 0;
    if (!n)
        return;
    strbuf_printf(p, "<table class=\"kv\"><caption>%s</caption>", caption);
    const cJSON *e;
    cJSON_ArrayForEach(e, list) {
        if (rows++ >= MAX_ROWS)
            break;
        const char *name = schema_get_string(e, SK_NAME);
        const cJSON *base = schema_get(e, SK_BASE);
        const cJSON *now = schema_get(e, SK_NEW);
        const cJSON *rel = schema_get(e, SK_REL);
        struct strbuf t = {0};
        if (base)
            page_value_text(&t, base, 1);
        else
            strbuf_puts(&t, "(none)");
        strbuf_puts(&t, " \xE2\x86\x92 "); /* → */
        if (now)
            page_value_text(&t, now, 1);
        else
            strbuf_puts(&t, "(none)");
        if (cJSON_IsNumber(rel))
            strbuf_printf(&t, " (relative %.3g)", rel->valuedouble);
        strbuf_puts(p, "<tr><th>");
        page_put_text(p, name ? name : "?", 60);
        strbuf_puts(p, "</th><td>");
        page_put_text(p, t.s, MAX_VALUE);
        strbuf_puts(p, "</td></tr>");
        free(t.s);
    }
    if (n > MAX_ROWS)
        strbuf_printf(p, "<tr><th></th><td>\xE2\x80\xA6 and %d more</td></tr>", n - MAX_ROWS);
    strbuf_puts(p, "</table>");
}

static void put_notes(struct strbuf *p, const cJSON *notes)
{
    const cJSON *e;
    int i = 0;
    if (!cJSON_IsArray(notes) || !cJSON_GetArraySize(notes))
        return;
    strbuf_puts(p, "<ul class=\"warn\">");
    cJSON_ArrayForEach(e, notes) {
        if (i++ >= MAX_WARNINGS)
            break;
        if (cJSON_IsString(e)) {
            strbuf_puts(p, "<li>");
            page_put_text(p, e->valuestring, MAX_TEXT);
            strbuf_puts(p, "</li>");
        }
    }
    strbuf_puts(p, "</ul>");
}

static void put_change(struct strbuf *p, const struct compare *cmp, const cJSON *e,
                       const struct scene_page *scenes, size_t n)
{
    const char *stem = schema_get_string(e, SK_SCENE), *name = schema_get_string(e, SK_NAME);
    const char *status = schema_get_string(e, SK_STATUS), *kind = schema_get_string(e, SK_KIND);
    if (!stem || !name || !status)
        return;
    const struct scene_page *s = NULL;
    for (size_t i = 0; i < n && !s; i++)
        if (strcmp(scenes[i].stem, stem) == 0)
            s = &scenes[i];
    const cJSON *item = s ? scene_item(s, name) : NULL;
    strbuf_puts(p, "<article class=\"card change\" id=\"");
    put_card_id(p, "changed/", stem, name);
    strbuf_puts(p, "\" data-scene=\"");
    page_put_text(p, stem, 1000);
    strbuf_puts(p, "\" data-name=\"");
    page_put_text(p, name, 1000);
    strbuf_puts(p, "\"><h3>");
    if (item) {
        strbuf_puts(p, "<a href=\"#");
        put_card_id(p, "", stem, name);
        strbuf_puts(p, "\">");
    }
    page_put_text(p, stem, 120);
    strbuf_puts(p, " / ");
    page_put_text(p, name, 120);
    if (item)
        strbuf_puts(p, "</a>");
    put_badge(p, status);
    strbuf_puts(p, "</h3>");
    if (kind) {
        strbuf_puts(p, "<p class=\"meta\">");
        page_put_text(p, kind, 40);
        strbuf_puts(p, "</p>");
    }
    strbuf_puts(p, "<div class=\"body\"><div class=\"pair\"><figure><div class=\"thumb\">");
    if (item)
        put_item_thumb(p, s->dir, stem, item);
    else
        page_put_placeholder(p, schema_is_word(status, SW_MISSING)
                               ? "Only in the baseline: this run has no such item"
                               : "Not in this run's summary.json");
    strbuf_puts(p, "</div><figcaption>");
    strbuf_puts(p, schema_is_word(status, SW_MISSING) ? "baseline only" : "this run");
    strbuf_puts(p, "</figcaption></figure>");
    const cJSON *files = schema_get(e, SK_FILES);
    if (!cJSON_IsArray(files))
        files = NULL;
    put_diff_thumbs(p, cmp, files);
    strbuf_puts(p, "</div><div class=\"details\">");
    put_value_changes(p, "parameters changed", schema_get(e, SK_PARAMS));
    put_value_changes(p, "quantities changed",
                      schema_get(e, SK_QUANTITIES));
    put_diff_table(p, files);
    put_notes(p, schema_get(e, SK_NOTES));
    strbuf_puts(p, "</div></div></article>\n");
}

/* "Changed since the baseline": the changed items, then the new, then the
 * missing, each in compare.json's order. */
static void put_changes(struct strbuf *p, const struct compare *cmp,
                        const struct scene_page *scenes, size_t n)
{
    strbuf_puts(p, "<section class=\"changes\" id=\"changes\"><h2>Changed since the baseline");
    const char *base = schema_get_string(cmp->root, SK_BASELINE);
    if (base) {
        strbuf_puts(p, " <small>");
        page_put_text(p, base, MAX_TEXT);
        strbuf_puts(p, "</small>");
    }
    strbuf_puts(p, "</h2>\n");
    if (cmp->note.msg[0]) {
        strbuf_puts(p, "<p class=\"note\">");
        page_put_text(p, cmp->note.msg, AP_ERR_MSG);
        strbuf_puts(p, "</p></section>\n");
        return;
    }
    strbuf_puts(p, "<p class=\"meta\">");
    const cJSON *counts = schema_get(cmp->root, SK_COUNTS), *c;
    if (!cJSON_IsObject(counts))
        counts = NULL;
    int i = 0;
    cJSON_ArrayForEach(c, counts) {
        if (i >= 10 || !cJSON_IsNumber(c) || !c->string)
            continue;
        strbuf_puts(p, i++ ? " \xC2\xB7 " : "");
        strbuf_printf(p, "%.6g ", c->valuedouble);
        page_put_text(p, c->string, 30);
    }
    const cJSON *rtol = schema_get(cmp->root, SK_RTOL);
    const cJSON *itol = schema_get(cmp->root, SK_IMAGE_TOL);
    if (cJSON_IsNumber(rtol))
        strbuf_printf(p, "%srtol %.3g", i++ ? " \xC2\xB7 " : "", rtol->valuedouble);
    if (cJSON_IsNumber(itol))
        strbuf_printf(p, "%simage tolerance %.3g RMS", i++ ? " \xC2\xB7 " : "", itol->valuedouble);
    strbuf_puts(p, "</p><div class=\"grid\">\n");
    static const enum schema_word order[] = {SW_CHANGED, SW_NEW, SW_MISSING};
    int listed = 0;
    for (int k = 0; k < 3; k++) {
        const cJSON *e;
        int j = 0;
        cJSON_ArrayForEach(e, compare_items(cmp)) {
            if (j++ >= 4 * MAX_ITEMS || listed >= MAX_ITEMS)
                break;
            const char *status = schema_get_string(e, SK_STATUS);
            if (schema_is_word(status, order[k])) {
                put_change(p, cmp, e, scenes, n);
                listed++;
            }
        }
    }
    strbuf_puts(p, "</div>");
    if (!listed)
        strbuf_puts(p, "<p class=\"note\">Nothing changed: every item is identical or within "
               "tolerance.</p>");
    strbuf_puts(p, "</section>\n");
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
    c->dir = fs_open_folder(out, COMPARE_DIR);
    if (c->dir < 0)
        return;
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/" COMPARE_DIR "/compare.json", out_shown);
    struct ap_err err;
    c->root = page_read_json(c->dir, "compare.json", shown, &err);
    if (!c->root && errno == ENOENT)
        return;
    long long newest = -1, at = mtime_ns(c->dir, "compare.json");
    for (size_t i = 0; i < n; i++) {
        long long t = mtime_ns(scenes[i].dir, "summary.json");
        newest = t > newest ? t : newest;
    }
    if (!c->root) {
        err_fail(&c->note, "%s", err.msg);
    } else if (at >= 0 && at < newest) {
        err_fail(&c->note, "%s is older than this run's summary.json files: it is an earlier "
                "run's comparison (this run's did not finish), so it is not shown", shown);
    } else if (!compare_items(c)) {
        err_fail(&c->note, "%s: no \"items\" list", shown);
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

static void put_page(struct strbuf *p, const struct scene_page *scenes, size_t n,
                     const struct compare *cmp)
{
    size_t items = 0;
    for (size_t i = 0; i < n; i++)
        items += (size_t)cJSON_GetArraySize(scene_items(&scenes[i]));
    strbuf_puts(p, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
           "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
           "<meta name=\"generator\" content=\"apogee " APOGEE_VERSION "\">\n"
           "<title>apogee gallery</title>\n<style>\n");
    strbuf_puts(p, css);
    strbuf_puts(p, "</style>\n</head>\n<body>\n<header><h1>apogee gallery</h1>");
    strbuf_printf(p, "<p>%zu scene%s, %zu item%s \xC2\xB7 apogee " APOGEE_VERSION "</p><nav>", n,
         n == 1 ? "" : "s", items, items == 1 ? "" : "s");
    if (cmp->root)
        strbuf_puts(p, "<a href=\"#changes\">Changed since the baseline</a>");
    for (size_t i = 0; i < n; i++) {
        strbuf_printf(p, "<a href=\"#scene-%zu\">", i);
        page_put_text(p, scenes[i].stem, 80);
        strbuf_puts(p, "</a>");
    }
    strbuf_puts(p, "</nav></header>\n");
    if (cmp->root)
        put_changes(p, cmp, scenes, n);
    for (size_t i = 0; i < n; i++)
        put_scene(p, &scenes[i], i, cmp);
    strbuf_puts(p, "</body>\n</html>\n");
}

/* p as out/index.html: a new temporary file beside it (never through a
 * link), renamed over it, so the page is the old one or the new one. */
static int write_page(int out, const char *out_shown, const struct strbuf *p, struct ap_err *err)
{
    char tmp[64];
    snprintf(tmp, sizeof tmp, ".index.html.tmp-%ld", (long)getpid());
    int fd = fs_create(out, tmp);
    if (fd < 0 && errno == EEXIST) {
        /* Left by a killed run that had this process id: only a run with
         * this id writes that name, and no other is running now. */
        unlinkat(out, tmp, 0);
        fd = fs_create(out, tmp);
    }
    if (fd < 0)
        return err_fail(err, "%s/%s: cannot create: %s", out_shown, tmp, strerror(errno));
    size_t done = 0;
    while (done < p->n) {
        ssize_t k = write(fd, p->s + done, p->n - done);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0) {
            int e = errno;
            close(fd);
            unlinkat(out, tmp, 0);
            return err_fail(err, "%s/%s: cannot write: %s", out_shown, tmp, strerror(e));
        }
        done += (size_t)k;
    }
    if (close(fd)) {
        int e = errno;
        unlinkat(out, tmp, 0);
        return err_fail(err, "%s/%s: cannot write: %s", out_shown, tmp, strerror(e));
    }
    if (renameat(out, tmp, out, "index.html")) {
        int e = errno;
        unlinkat(out, tmp, 0);
        return err_fail(err, "%s/index.html: cannot replace it: %s", out_shown, strerror(e));
    }
    return 0;
}

int gallery_write(const char *out, const char *const *stems, size_t n, int with_compare,
                  struct ap_err *err)
{
    int dir = open(out, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0)
        return err_fail(err, "%s: cannot open the output folder: %s", out, strerror(errno));
    struct scene_page *scenes = mem_calloc(n ? n : 1, sizeof *scenes);
    for (size_t i = 0; i < n; i++)
        scene_open(&scenes[i], dir, out, stems[i]);
    struct compare cmp = {NULL, -1, {""}};
    if (with_compare)
        compare_open(&cmp, dir, out, scenes, n);
    struct strbuf p = {0};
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
