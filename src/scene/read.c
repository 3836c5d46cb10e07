/* Reading a scene file: the file whole (a BOM, CRLF and over-long lines
 * handled), fed to inih line by line through our reader so that every key
 * keeps its line and empty sections are seen, then validated
 * (validate.c). Also the scene's stem and the name it is known by.
 */
#include "scene/internal.h"
#include "core/mem.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdlib.h>
#include <string.h>

void scene_trim(char **s)
{
    while (isspace((unsigned char)**s))
        (*s)++;
    char *e = *s + strlen(*s);
    while (e > *s && isspace((unsigned char)e[-1]))
        *--e = 0;
}

static void note_section(struct parse_ctx *c, const char *line)
{
    int indented = isspace((unsigned char)*line);
    while (isspace((unsigned char)*line))
        line++;
    if (*line != '[')
        return;
    const char *end = strchr(line, ']');
    if (!end)
        return; /* inih reports the syntax error */
    size_t n = (size_t)(end - line - 1);
    if (indented && c->sections.n && c->sections.v[c->sections.n - 1].keys.n) {
        /* inih reads it as more of the value above, not as a section. */
        ERR(c, c->lineno, "an indented line continues the value above it; start '[%.*s]' "
            "at the beginning of the line", (int)n, line + 1);
        return;
    }
    if (n > INIH_SECTION_MAX) {
        ERR(c, c->lineno, "section header is too long (%zu characters between the brackets, "
            "at most %d)", n, INIH_SECTION_MAX);
        n = INIH_SECTION_MAX;
    }
    char *raw = mem_malloc(n + 1);
    memcpy(raw, line + 1, n);
    raw[n] = 0;
    char *name = mem_strdup(raw), *t = name;
    scene_trim(&t);
    memmove(name, t, strlen(t) + 1);
    struct raw_section sec = {name, raw, c->lineno, {0}};
    vec_push(&c->sections, sec);
}

static char *reader(char *str, int num, void *stream)
{
    struct parse_ctx *c = stream;
    if (c->pos >= c->len)
        return NULL;
    const char *start = c->buf + c->pos;
    /* A line ends at LF, CRLF or a lone CR (old Mac files). */
    size_t n = 0, left = c->len - c->pos;
    while (n < left && start[n] != '\n' && start[n] != '\r')
        n++;
    if (n < left)
        n += (start[n] == '\r' && n + 1 < left && start[n + 1] == '\n') ? 2 : 1;
    c->pos += n;
    c->lineno++;
    if (c->lineno == 1 && n >= 3 && memcmp(start, "\xEF\xBB\xBF", 3) == 0) {
        start += 3; /* a UTF-8 byte order mark */
        n -= 3;
    }
    if (memchr(start, 0, n)) {
        ERR(c, c->lineno, "the file holds a NUL byte: a scene is UTF-8 text");
        n = (size_t)((const char *)memchr(start, 0, n) - start);
    }
    if (n >= (size_t)num) {
        size_t chars = n;
        while (chars > 0 && (start[chars - 1] == '\n' || start[chars - 1] == '\r'))
            chars--;
        const char *eq = memchr(start, '=', chars);
        if (chars > SCENE_LINE_MAX || !eq || eq - start > num / 2) {
            ERR(c, c->lineno, "line is too long (%zu characters, at most %d)", chars,
                SCENE_LINE_MAX);
        } else {
            /* The value as inih would give it: trimmed, without a ';' comment. */
            size_t vl = chars - (size_t)(eq + 1 - start);
            char *v = mem_malloc(vl + 1);
            memcpy(v, eq + 1, vl);
            v[vl] = 0;
            for (char *q = v; *q; q++)
                if (*q == ';' && (q == v || isspace((unsigned char)q[-1]))) {
                    *q = 0;
                    break;
                }
            char *t = v;
            scene_trim(&t);
            memmove(v, t, strlen(t) + 1);
            free(c->long_value);
            c->long_value = v;
            c->long_line = c->lineno;
        }
        n = (size_t)num - 1;
        while (n > 0 && ((unsigned char)start[n] & 0xC0) == 0x80)
            n--; /* cut on a character boundary */
    }
    memcpy(str, start, n);
    str[n] = 0;
    note_section(c, str);
    return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    struct parse_ctx *c = user;
    if (!*section) {
        ERR(c, c->lineno,
            "key '%s' comes before any section; put it under [scene], "
            "[figure NAME] or [animation NAME]", name);
        return 1;
    }
    struct raw_section *sec = c->sections.n ? &c->sections.v[c->sections.n - 1] : NULL;
    if (!sec || strcmp(sec->raw, section) != 0) {
        ERR(c, c->lineno, "[%s] %s: the key's section was not understood; write the header "
            "on a line of its own, as [figure NAME]", section, name);
        return 1;
    }
    for (size_t i = 0; i < sec->keys.n; i++) {
        if (strcmp(sec->keys.v[i].name, name) == 0) {
            ERR(c, c->lineno,
                "[%s] %s: given twice (first at line %d); note that an indented line "
                "continues the value above it", section, name, sec->keys.v[i].line);
            return 1;
        }
    }
    if (c->long_line == c->lineno && c->long_value)
        value = c->long_value;
    struct raw_key k = {mem_strdup(name), mem_strdup(value), c->lineno};
    vec_push(&sec->keys, k);
    return 1;
}

static char *stem_of(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    char *s = mem_strdup(b);
    char *dot = strrchr(s, '.');
    if (dot && dot != s)
        *dot = 0;
    return s;
}

/* Whether stem is one of the names apogee gives its own entries in OUT: a
 * hidden name (a run's .NAME.tmp-PID and .NAME.old-PID), a shard's
 * NAME.shard-..., --compare's compare, --gallery's index.html. */
static int reserved_stem(const char *stem)
{
    return stem[0] == '.' || strstr(stem, ".shard-") != NULL || strcmp(stem, "compare") == 0 ||
           strcmp(stem, "index.html") == 0;
}

static char *read_file(const char *path, size_t *len, struct ap_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        err_fail(err, "cannot open the scene file: %s", strerror(errno));
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *buf = mem_malloc(cap);
    size_t got;
    while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap)
            buf = mem_realloc(buf, cap *= 2);
        if (n > (16u << 20)) {
            fclose(f);
            free(buf);
            err_fail(err, "the scene file is larger than 16 MiB");
            return NULL;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        err_fail(err, "cannot read the scene file: %s", strerror(errno));
        return NULL;
    }
    *len = n;
    return buf;
}

/* The scene's name in its outputs: its real path relative to the real
 * current folder when it lies below it (no "./", "//", "..", symlinks
 * resolved), else its file name. */
static char *source_name(const char *path)
{
    char *file = realpath(path, NULL), *cwd = realpath(".", NULL);
    char *out;
    size_t cl = cwd ? strlen(cwd) : 0;
    size_t skip = cl + (cl > 1); /* the folder and its '/' ("/" is both) */
    if (file && cwd && strncmp(file, cwd, cl) == 0 && (cl == 1 || file[cl] == '/') &&
        file[skip])
        out = mem_strdup(file + skip);
    else {
        const char *p = file ? file : path, *slash = strrchr(p, '/');
        out = mem_strdup(slash && slash[1] ? slash + 1 : p);
    }
    free(file);
    free(cwd);
    return out;
}

int scene_load(const char *path, struct scene *s, struct ap_diag *diag)
{
    memset(s, 0, sizeof *s);
    s->path = mem_strdup(path);
    s->source = source_name(path);
    s->stem = stem_of(path);

    struct parse_ctx c = {.path = path, .diag = diag};
    struct ap_err err;
    char *buf = read_file(path, &c.len, &err);
    if (!buf) {
        err_diag_add(diag, "%s:0: %s", path, err.msg);
        return -1;
    }
    c.buf = buf;
    int rc = ini_parse_stream(reader, &c, handler, &c);
    if (rc > 0)
        ERR(&c, rc, "syntax error: expected '[section]', 'key = value' or a comment");
    else if (rc < 0)
        ERR(&c, 0, "out of memory while parsing");
    if (rc >= 0)
        scene_validate(&c, s);

    for (size_t i = 0; i < c.sections.n; i++) {
        struct raw_section *sec = &c.sections.v[i];
        for (size_t j = 0; j < sec->keys.n; j++) {
            free(sec->keys.v[j].name);
            free(sec->keys.v[j].value);
        }
        vec_free(&sec->keys);
        free(sec->name);
        free(sec->raw);
    }
    vec_free(&c.sections);
    free(c.long_value);
    free(buf);
    if (!*s->stem || strcmp(s->stem, ".") == 0 || strcmp(s->stem, "..") == 0)
        ERR(&c, 0, "the file name '%s' cannot name an output folder; rename the scene",
            s->stem);
    else if (reserved_stem(s->stem))
        ERR(&c, 0, "the name '%s' is reserved for apogee's own folders and files in OUT "
            "(.NAME.tmp-PID and .NAME.old-PID of a run in progress, NAME.shard-K-of-N of a "
            "shard, compare of --compare, index.html of --gallery): a run of another scene "
            "would replace or delete its folder; rename the scene", s->stem);
    return c.errors ? -1 : 0;
}

void scene_free(struct scene *s)
{
    for (size_t i = 0; i < s->nitems; i++)
        scene_item_free(&s->items[i]);
    free(s->items);
    free(s->path);
    free(s->source);
    free(s->stem);
    memset(s, 0, sizeof *s);
}
