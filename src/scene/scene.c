/* Scene parsing and validation.
 *
 * inih does the INI syntax. Two things it cannot tell its handler are the
 * line of each key and which sections exist when they are empty, so the
 * lines reach inih through our own reader, which counts them and notes every
 * "[section]" header as it passes. The handler only records raw key/value
 * pairs; validation runs once the whole file is read, because a section's
 * keys depend on its `task`, which may come last.
 */
#include "scene/scene.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "core/sha256.h"
#include "core/utf8.h"
#include "core/vec.h"
#include "figure/layout.h"
#include "scene/suggest.h"

struct raw_key {
    char *name, *value;
    int line;
};

/* inih keeps at most this many characters of a section header. */
#define INIH_SECTION_MAX 49

struct raw_section {
    char *name; /* the whole header text, trimmed, e.g. "figure trajectory" */
    char *raw;  /* the text between the brackets as inih sees it */
    int line;
    AP_VEC(struct raw_key) keys;
};

struct parse_ctx {
    const char *path;
    const char *buf;
    size_t len, pos;
    int lineno;
    AP_VEC(struct raw_section) sections;
    struct ap_diag *diag;
    int errors;
    /* A key line longer than inih's buffer: inih sees it cut short, the
     * handler takes the whole value from here. */
    int long_line;
    char *long_value;
};

/* Lines longer than this are an error; up to it, long values are whole. */
#define SCENE_LINE_MAX 4096

#define ERR(ctx, line, ...)                                                   \
    do {                                                                      \
        char msg_[2 * AP_ERR_MSG];                                                \
        snprintf(msg_, sizeof msg_, __VA_ARGS__);                             \
        ap_diag_add((ctx)->diag, "%s:%d: %s", (ctx)->path, (line), msg_);     \
        (ctx)->errors++;                                                      \
    } while (0)

/* ---- reading: the reader inih calls, one line a call ---- */

static void trim(char **s)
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
    char *raw = ap_malloc(n + 1);
    memcpy(raw, line + 1, n);
    raw[n] = 0;
    char *name = ap_strdup(raw), *t = name;
    trim(&t);
    memmove(name, t, strlen(t) + 1);
    struct raw_section sec = {name, raw, c->lineno, {0}};
    ap_vec_push(&c->sections, sec);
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
            char *v = ap_malloc(vl + 1);
            memcpy(v, eq + 1, vl);
            v[vl] = 0;
            for (char *q = v; *q; q++)
                if (*q == ';' && (q == v || isspace((unsigned char)q[-1]))) {
                    *q = 0;
                    break;
                }
            char *t = v;
            trim(&t);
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
    struct raw_key k = {ap_strdup(name), ap_strdup(value), c->lineno};
    ap_vec_push(&sec->keys, k);
    return 1;
}

/* ---- values ---- */

static int parse_real(const char *s, double *out)
{
    if (!*s)
        return -1;
    for (const char *p = s; *p; p++)
        if (!strchr("0123456789+-.eE", *p))
            return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end || end == s)
        return -1;
    *out = v;
    return errno == ERANGE && isinf(v) ? -2 : 0;
}

static const char *kind_word(enum key_kind k)
{
    return k == KEY_INT ? "a whole number" : "a number";
}

static int range_ok(const struct key_spec *k, double v)
{
    if ((k->flags & KEY_MIN_OPEN) ? !(v > k->min) : !(v >= k->min))
        return 0;
    if ((k->flags & KEY_MAX_OPEN) ? !(v < k->max) : !(v <= k->max))
        return 0;
    return 1;
}

static void describe_range(const struct key_spec *k, char *buf, size_t n)
{
    snprintf(buf, n, "%s%g..%g%s%s%s", (k->flags & KEY_MIN_OPEN) ? "(" : "[", k->min, k->max,
             (k->flags & KEY_MAX_OPEN) ? ")" : "]", *k->unit ? " " : "", k->unit);
}

/* Parse one number for key k; on error report it at line and return -1. */
static int value_number_in(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                           const char *t, int line, double *out)
{
    double v;
    int rc = parse_real(t, &v);
    if (rc == -1 || (rc == 0 && !isfinite(v))) {
        const char *low = t;
        int special = strncasecmp(low, "nan", 3) == 0 || strncasecmp(low, "inf", 3) == 0 ||
                      strncasecmp(low, "-inf", 4) == 0 || strncasecmp(low, "+inf", 4) == 0;
        if (special)
            ERR(c, line, "[%s] %s: '%s' is not a finite number", sec, k->name, t);
        else
            ERR(c, line, "[%s] %s: '%s' is not %s", sec, k->name, t, kind_word(k->kind));
        return -1;
    }
    if (rc == -2) {
        ERR(c, line, "[%s] %s: '%s' is too large to be a finite number", sec, k->name, t);
        return -1;
    }
    if (k->kind == KEY_INT && v != floor(v)) {
        ERR(c, line, "[%s] %s: '%s' is not a whole number", sec, k->name, t);
        return -1;
    }
    if (!range_ok(k, v)) {
        char r[96];
        describe_range(k, r, sizeof r);
        ERR(c, line, "[%s] %s: %s is out of range; it must lie in %s", sec, k->name, t, r);
        return -1;
    }
    *out = v;
    return 0;
}

/* Parse one number for key k; on error report it at line and return -1. */
static int value_number(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, double *out)
{
    char *vt = ap_strdup(text), *t = vt;
    trim(&t);
    int rc = value_number_in(c, sec, k, t, line, out);
    free(vt);
    return rc;
}

/* Give pv the n values of list (ok), or free them (not ok: -1). */
static int take_list(struct param_value *pv, double *list, size_t n, double step, int ok)
{
    if (!ok) {
        free(list);
        return -1;
    }
    free(pv->list);
    pv->list = list;
    pv->n = n;
    pv->x = list[0];
    pv->step = step;
    return 0;
}

static int value_list(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                      const char *text, int line, struct param_value *pv)
{
    size_t cap = 1;
    for (const char *p = text; *p; p++)
        cap += *p == ',';
    double *list = ap_malloc(cap * sizeof *list);
    size_t n = 0;
    char *copy = ap_strdup(text), *save = NULL;
    int ok = 1;
    char *tok = strtok_r(copy, ",", &save);
    size_t pos = 1;
    for (const char *p = text; *p; p++)
        if (*p == ',' && (p[1] == ',' || p[1] == 0 || p == text))
            ok = 0;
    if (!ok)
        ERR(c, line, "[%s] %s: empty element in the list '%s'", sec, k->name, text);
    for (; ok && tok; tok = strtok_r(NULL, ",", &save), pos++) {
        char elt[96];
        snprintf(elt, sizeof elt, "%s (element %zu)", k->name, pos);
        struct key_spec ek = *k;
        ek.name = elt;
        ek.kind = KEY_REAL;
        if (value_number(c, sec, &ek, tok, line, &list[n]))
            ok = 0;
        else
            n++;
    }
    free(copy);
    if (ok && n == 0) {
        ERR(c, line, "[%s] %s: the list is empty", sec, k->name);
        ok = 0;
    }
    return take_list(pv, list, n, 0, ok);
}

/* Whether a value is written as a sweep: a list or a range. */
static int is_sweep_text(const char *text)
{
    return strchr(text, ',') || strchr(text, ':');
}

/* Digits after the decimal point of a plain decimal number ("0.25": 2),
 * or -1 when it has an exponent or is not plain. */
static int decimals_of(const char *t)
{
    const char *dot = strchr(t, '.');
    if (strpbrk(t, "eE"))
        return -1;
    return dot ? (int)strlen(dot + 1) : 0;
}

/* start:stop:step, inclusive, into pv->list. Plain decimals step exactly:
 * each value is (A + i S) / 10^d with A and S whole, so 0.1:0.3:0.1 gives
 * 0.1, 0.2 and 0.3 as typed. */
static int value_sweep_range(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                             const char *text, int line, struct param_value *pv)
{
    char *copy = ap_strdup(text), *part[3] = {NULL, NULL, NULL};
    int np = 0, ok = 1;
    for (char *p = copy, *save = NULL, *tok; (tok = strtok_r(p, ":", &save)); p = NULL)
        if (np < 3)
            part[np++] = tok;
        else
            np = 4;
    double v[3] = {0, 0, 0};
    if (np != 3 || text[0] == ':' || text[strlen(text) - 1] == ':' || strstr(text, "::")) {
        ERR(c, line, "[%s] %s: a range is start:stop:step, e.g. %s = 10:80:5; '%s' is not",
            sec, k->name, k->name, text);
        ok = 0;
    }
    static const char *const what[3] = {"start", "stop", "step"};
    int dec = 0;
    for (int i = 0; ok && i < 3; i++) {
        trim(&part[i]);
        char name[64];
        snprintf(name, sizeof name, "%s (the range's %s)", k->name, what[i]);
        struct key_spec ek = *k;
        ek.name = name;
        ek.kind = KEY_REAL;
        ek.min = -1e300;
        ek.max = 1e300;
        ek.flags = 0;
        if (value_number_in(c, sec, &ek, part[i], line, &v[i]))
            ok = 0;
        int d = decimals_of(part[i]);
        dec = d < 0 || dec < 0 ? -1 : d > dec ? d : dec;
    }
    size_t n = 0;
    if (ok && !(v[2] != 0)) {
        ERR(c, line, "[%s] %s: the range's step is 0; it must move from %g towards %g", sec,
            k->name, v[0], v[1]);
        ok = 0;
    } else if (ok && (v[1] - v[0]) * v[2] < 0) {
        ERR(c, line, "[%s] %s: from %g to %g the step must be %s, not %g", sec, k->name,
            v[0], v[1], v[1] > v[0] ? "positive" : "negative", v[2]);
        ok = 0;
    } else if (ok) {
        double span = (v[1] - v[0]) / v[2];
        if (!(span <= SWEEP_MAX_VALUES)) {
            ERR(c, line, "[%s] %s: %s gives more than %d values", sec, k->name, text,
                SWEEP_MAX_VALUES);
            ok = 0;
        } else {
            n = (size_t)floor(span + 1e-9 * fmax(1, span)) + 1;
        }
    }
    if (ok && dec > 15)
        dec = -1; /* too many digits to scale exactly */
    double *list = ok ? ap_malloc(n * sizeof *list) : NULL;
    double scale = dec >= 0 ? pow(10, dec) : 1;
    double A = round(v[0] * scale), S = round(v[2] * scale);
    for (size_t i = 0; ok && i < n; i++) {
        list[i] = dec >= 0 ? (A + (double)i * S) / scale : v[0] + (double)i * v[2];
        if (!range_ok(k, list[i])) {
            char r[96], num[32];
            describe_range(k, r, sizeof r);
            snprintf(num, sizeof num, "%.15g", list[i]);
            ERR(c, line, "[%s] %s: the range's value %s is out of range; every value must lie "
                "in %s", sec, k->name, num, r);
            ok = 0;
        }
    }
    free(copy);
    return take_list(pv, list, n, v[2], ok);
}

/* A swept key's values: a list or a range, each value in the key's range.
 * A whole-number key does not sweep: it counts something the figure is
 * built of (samples, bounces). */
static int value_sweep(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, struct param_value *pv)
{
    if (k->kind != KEY_REAL) {
        ERR(c, line, "[%s] %s: a whole-number key cannot sweep (it sets how the figure is "
            "built); give it one value, and sweep a key with real values", sec, k->name);
        return -1;
    }
    if (strchr(text, ':'))
        return value_sweep_range(c, sec, k, text, line, pv);
    if (value_list(c, sec, k, text, line, pv))
        return -1;
    if (pv->n > SWEEP_MAX_VALUES) {
        ERR(c, line, "[%s] %s: %zu values; a sweep has at most %d", sec, k->name, pv->n,
            SWEEP_MAX_VALUES);
        return -1;
    }
    return 0;
}

static int value_choice(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct param_value *pv)
{
    char store[16][KEY_WORD_MAX];
    const char *words[16];
    int n = 0;
    for (; n < 16 && key_choice(k, n, store[n]); n++)
        words[n] = store[n];
    for (int i = 0; i < n; i++)
        if (strcmp(words[i], text) == 0) {
            pv->x = i;
            return 0;
        }
    const char *s = suggest_nearest(text, words, (size_t)n);
    if (s)
        ERR(c, line, "[%s] %s: '%s' is not one of %s; did you mean '%s'?", sec, k->name, text,
            k->choices, s);
    else
        ERR(c, line, "[%s] %s: '%s' is not one of %s", sec, k->name, text, k->choices);
    return -1;
}

/* ---- the keys every item and [scene] accept ---- */

enum common_key { CK_TASK, CK_WIDTH, CK_HEIGHT, CK_DPI, CK_TOLERANCE, CK_FONT, CK_TITLE,
                  CK_FPS, CK_FRAMES, CK_PNG_LEVEL, CK_FONT_SIZE, CK_MARKERS, CK_LEGEND,
                  CK_GRID, CK_XLIM, CK_YLIM, CK_XLABEL, CK_YLABEL, CK_CSV, CK_SWEEP,
                  CK_FORMAT, CK_CLOCK, CK_SPEED, CK_DURATION, CK_REVEAL, CK_VIDEO,
                  CK_KEEP_FRAMES, CK_CRF, CK_COUNT };

const char *const scene_item_keys[] = {"task", "width", "height", "dpi", "tolerance",
                                       "font", "title", "fps", "frames", "png_level",
                                       "font_size", "markers", "legend", "grid", "xlim",
                                       "ylim", "xlabel", "ylabel", "csv", "sweep",
                                       "format", "clock", "speed", "duration", "reveal",
                                       "video", "keep_frames", "crf"};
const size_t scene_item_nkeys = CK_COUNT;

#define ONOFF_WORDS "off,on"

static const struct key_spec common_specs[CK_COUNT] = {
    [CK_WIDTH] = {"width", KEY_REAL, 1600, NULL, 0, 1e6, KEY_MIN_OPEN, "px",
                  "image width, with a unit px, mm, cm or in", NULL},
    [CK_HEIGHT] = {"height", KEY_REAL, 1000, NULL, 0, 1e6, KEY_MIN_OPEN, "px",
                   "image height, with a unit px, mm, cm or in", NULL},
    [CK_DPI] = {"dpi", KEY_REAL, 100, NULL, 10, 2400, 0, "",
                "pixels per inch: stored in the PNG, scales text and lines", NULL},
    [CK_TOLERANCE] = {"tolerance", KEY_REAL, 0.25, NULL, 0, 100, 0, "px",
                      "RDP simplification tolerance", NULL},
    [CK_FPS] = {"fps", KEY_REAL, 30, NULL, 0, 1000, KEY_MIN_OPEN, "",
                "frames per second of the intended video", NULL},
    [CK_FRAMES] = {"frames", KEY_INT, 120, NULL, 1, 100000, 0, "", "number of frames", NULL},
    [CK_PNG_LEVEL] = {"png_level", KEY_INT, 0, NULL, 1, 9, 0, "",
                      "zlib level: 1 fastest, 9 smallest files", NULL},
    [CK_FONT_SIZE] = {"font_size", KEY_REAL, 0, NULL, 2, 144, 0, "pt",
                      "base text size", NULL},
    [CK_MARKERS] = {"markers", KEY_CHOICE, 0, NULL, 0, 0, 0, "", "per-step markers",
                    FIG_MARKERS_WORDS},
    [CK_LEGEND] = {"legend", KEY_CHOICE, 0, NULL, 0, 0, 0, "", "legend placement",
                   FIG_LEGEND_WORDS},
    [CK_GRID] = {"grid", KEY_CHOICE, 1, NULL, 0, 0, 0, "", "grid lines", ONOFF_WORDS},
    [CK_XLIM] = {"xlim", KEY_LIST, 0, NULL, -1e300, 1e300, 0, "", "x axis range", NULL},
    [CK_YLIM] = {"ylim", KEY_LIST, 0, NULL, -1e300, 1e300, 0, "", "y axis range", NULL},
    [CK_CSV] = {"csv", KEY_CHOICE, 0, NULL, 0, 0, 0, "", "write NAME.csv", ONOFF_WORDS},
    [CK_SWEEP] = {"sweep", KEY_CHOICE, 0, NULL, 0, 0, 0, "",
                  "how a swept key's values are shown", SWEEP_MODE_WORDS},
    [CK_FORMAT] = {"format", KEY_CHOICE, 0, NULL, 0, 0, 0, "",
                   "a figure's file formats (a list)", SCENE_FORMAT_WORDS},
    [CK_CLOCK] = {"clock", KEY_CHOICE, 1, NULL, 0, 0, 0, "",
                  "\"t = 1.25 s\" in a corner of every frame", ONOFF_WORDS},
    [CK_SPEED] = {"speed", KEY_REAL, 0, NULL, 0, 1e9, KEY_MIN_OPEN, "",
                  "seconds of motion a second of video: 1 real time, 0.5 slow motion", NULL},
    [CK_DURATION] = {"duration", KEY_REAL, 0, NULL, 0, 86400, KEY_MIN_OPEN, "s",
                     "seconds of video (frames = duration x fps)", NULL},
    [CK_REVEAL] = {"reveal", KEY_CHOICE, 1, NULL, 0, 0, 0, "",
                   "markers and results appear when the motion reaches them", ONOFF_WORDS},
    [CK_VIDEO] = {"video", KEY_CHOICE, 0, NULL, 0, 0, 0, "",
                  "videos made of the frames (a list; needs ffmpeg)", SCENE_VIDEO_WORDS},
    [CK_KEEP_FRAMES] = {"keep_frames", KEY_CHOICE, 1, NULL, 0, 0, 0, "",
                        "no: delete the PNG frames once the videos are made",
                        "no,yes,off,on"},
    [CK_CRF] = {"crf", KEY_INT, -1, NULL, 0, 63, 0, "",
                "video quality: lower is better (x264 0..51, default 23; VP9 0..63, "
                "default 32)", NULL},
};

static int common_index(const char *name)
{
    for (int i = 0; i < CK_COUNT; i++)
        if (strcmp(scene_item_keys[i], name) == 0)
            return i;
    return -1;
}

/* The defaults of every render option (1600x1000 at 100 dpi, 0.25 px). */
static void scene_default_opts(struct render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width_len = (struct scene_length){common_specs[CK_WIDTH].def, UNIT_PX, 0};
    o->height_len = (struct scene_length){common_specs[CK_HEIGHT].def, UNIT_PX, 0};
    o->width = (int)common_specs[CK_WIDTH].def;
    o->height = (int)common_specs[CK_HEIGHT].def;
    o->dpi = common_specs[CK_DPI].def;
    o->tolerance = common_specs[CK_TOLERANCE].def;
    o->png_level = 0;
    o->grid = 1;
    o->formats = 1u << FORMAT_PNG;
    snprintf(o->font, sizeof o->font, "DejaVu Sans");
}

double scene_font_pt(const struct render_opts *o)
{
    if (o->font_size > 0)
        return o->font_size;
    return (o->width_len.unit != UNIT_PX || o->height_len.unit != UNIT_PX) ? 10.0 : 11.5;
}

/* Pixels of a length at dpi (rounded), e.g. 85 mm at 300 dpi is 1004. */
static int scene_length_px(const struct scene_length *l, double dpi)
{
    static const double per_inch[] = {[UNIT_PX] = 0, [UNIT_MM] = 25.4, [UNIT_CM] = 2.54,
                                      [UNIT_IN] = 1};
    double px = l->unit == UNIT_PX ? l->value : l->value / per_inch[l->unit] * dpi;
    return px > 1e9 ? 1000000000 : (int)lround(px);
}

void scene_page_pt(const struct render_opts *o, double page[2])
{
    static const double pt_per[] = {[UNIT_PX] = 0, [UNIT_MM] = 72 / 25.4,
                                    [UNIT_CM] = 72 / 2.54, [UNIT_IN] = 72};
    for (int side = 0; side < 2; side++) {
        const struct scene_length *l = side ? &o->height_len : &o->width_len;
        int px = side ? o->height : o->width;
        page[side] = l->unit == UNIT_PX ? px * 72.0 / o->dpi : l->value * pt_per[l->unit];
    }
}

static int value_text(struct parse_ctx *c, const char *sec, const char *key, const char *text,
                      int line, char *out, size_t cap)
{
    if (strlen(text) >= cap) {
        ERR(c, line, "[%s] %s: text is too long (at most %zu bytes)", sec, key, cap - 1);
        return -1;
    }
    if (!ap_utf8_valid(text)) {
        ERR(c, line, "[%s] %s: text is not valid UTF-8", sec, key);
        return -1;
    }
    snprintf(out, cap, "%s", text);
    return 0;
}

/* A length: a positive number with an optional unit (px, mm, cm, in). */
static int value_length(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct scene_length *out)
{
    static const char *const units[] = {"px", "mm", "cm", "in"};
    char *vt = ap_strdup(text), *t = vt;
    trim(&t);
    size_t len = strlen(t), num = len;
    while (num > 0 && isalpha((unsigned char)t[num - 1]))
        num--;
    int unit = UNIT_PX, rc = 0;
    if (num < len) {
        unit = -1;
        for (int i = 0; i < 4; i++)
            if (strcmp(t + num, units[i]) == 0)
                unit = i;
        if (unit < 0) {
            ERR(c, line, "[%s] %s: unknown unit '%s' in '%s'; use px, mm, cm or in (e.g. "
                "%s = 85mm)", sec, k->name, t + num, t, k->name);
            rc = -1;
        }
        t[num] = 0;
        trim(&t);
    }
    double v = 0;
    if (!rc) {
        struct key_spec ks = *k;
        ks.kind = unit == UNIT_PX ? KEY_INT : KEY_REAL;
        rc = value_number_in(c, sec, &ks, t, line, &v);
    }
    free(vt);
    if (rc)
        return -1;
    *out = (struct scene_length){v, (enum scene_unit)unit, line};
    return 0;
}

/* An axis range: two increasing finite numbers, "0, 12". */
static int value_range(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, double out[2])
{
    struct param_value pv = {0};
    if (value_list(c, sec, k, text, line, &pv))
        return -1;
    int rc = 0;
    if (pv.n != 2) {
        ERR(c, line, "[%s] %s: needs two numbers, low and high (e.g. %s = 0, 12), not %zu",
            sec, k->name, k->name, pv.n);
        rc = -1;
    } else if (!(pv.list[1] > pv.list[0]) ||
               !isfinite(pv.list[1] - pv.list[0])) {
        ERR(c, line, "[%s] %s: the high end must be above the low end (%g, %g)", sec,
            k->name, pv.list[0], pv.list[1]);
        rc = -1;
    } else if ((pv.list[1] - pv.list[0]) < 1e-9 * fmax(fabs(pv.list[0]), fabs(pv.list[1])) ||
               pv.list[1] - pv.list[0] < 1e-200) {
        ERR(c, line, "[%s] %s: the range %g .. %g is too narrow to draw", sec, k->name,
            pv.list[0], pv.list[1]);
        rc = -1;
    } else {
        out[0] = pv.list[0];
        out[1] = pv.list[1];
    }
    free(pv.list);
    return rc;
}

/* Apply a render option key to o. */
static int apply_opt(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                     struct render_opts *o)
{
    double v;
    struct param_value pv = {0};
    const struct key_spec *spec = &common_specs[ck];
    switch (ck) {
    case CK_FONT:
        if (!*k->value) {
            ERR(c, k->line, "[%s] font: needs a font name, e.g. 'DejaVu Serif'", sec);
            return -1;
        }
        o->font_line = k->line;
        return value_text(c, sec, "font", k->value, k->line, o->font, sizeof o->font);
    case CK_XLABEL:
        return value_text(c, sec, "xlabel", k->value, k->line, o->xlabel, sizeof o->xlabel);
    case CK_YLABEL:
        return value_text(c, sec, "ylabel", k->value, k->line, o->ylabel, sizeof o->ylabel);
    case CK_WIDTH:
        return value_length(c, sec, spec, k->value, k->line, &o->width_len);
    case CK_HEIGHT:
        return value_length(c, sec, spec, k->value, k->line, &o->height_len);
    case CK_XLIM:
        if (value_range(c, sec, spec, k->value, k->line, o->xlim))
            return -1;
        o->has_xlim = 1;
        return 0;
    case CK_YLIM:
        if (value_range(c, sec, spec, k->value, k->line, o->ylim))
            return -1;
        o->has_ylim = 1;
        return 0;
    case CK_FORMAT: {
        struct ap_err e;
        if (scene_parse_formats(k->value, &o->formats, &e)) {
            ERR(c, k->line, "[%s] format: %s", sec, e.msg);
            return -1;
        }
        return 0;
    }
    case CK_MARKERS: case CK_LEGEND: case CK_GRID: case CK_CSV:
        if (value_choice(c, sec, spec, k->value, k->line, &pv))
            return -1;
        *(ck == CK_MARKERS ? &o->markers : ck == CK_LEGEND ? &o->legend
          : ck == CK_GRID ? &o->grid : &o->csv) = (int)pv.x;
        return 0;
    default:
        break;
    }
    if (value_number(c, sec, spec, k->value, k->line, &v))
        return -1;
    switch (ck) {
    case CK_DPI: o->dpi = v; o->dpi_line = k->line; break;
    case CK_TOLERANCE: o->tolerance = v; break;
    case CK_PNG_LEVEL: o->png_level = (int)v; break;
    case CK_FONT_SIZE: o->font_size = v; break;
    default: break;
    }
    return 0;
}

const char *const scene_format_ext[FORMAT_COUNT] = {"png", "pdf", "svg", "eps"};

const char *const scene_video_ext[VIDEO_COUNT] = {"mp4", "webm", "gif"};

/* A comma-separated list of words (case ignored) into a set of their
 * indices; what names the kind of word in messages. */
static int parse_word_set(const char *text, const char *const *words, int n, const char *what,
                          unsigned *set, struct ap_err *err)
{
    char all[64] = "", alt[64] = "";
    for (int i = 0; i < n; i++) {
        snprintf(all + strlen(all), sizeof all - strlen(all), "%s%s", i ? ", " : "", words[i]);
        snprintf(alt + strlen(alt), sizeof alt - strlen(alt), "%s%s",
                 i == 0 ? "" : i == n - 1 ? " or " : ", ", words[i]);
    }
    unsigned got = 0;
    const char *p = text;
    for (;;) {
        while (*p == ' ' || *p == '\t')
            p++;
        size_t len = strcspn(p, ",");
        while (len && (p[len - 1] == ' ' || p[len - 1] == '\t'))
            len--;
        if (!len)
            return ap_fail(err, "'%s' needs one or more of %s, separated by commas (e.g. %s, "
                           "%s)", text, all, words[0], words[1]);
        int f = -1;
        for (int i = 0; i < n; i++)
            if (strlen(words[i]) == len && strncasecmp(p, words[i], len) == 0)
                f = i;
        if (f < 0)
            return ap_fail(err, "'%.*s' is not a %s: use %s", (int)len, p, what, alt);
        if (got & (1u << f))
            return ap_fail(err, "'%s' names %s twice", text, words[f]);
        got |= 1u << f;
        p += strcspn(p, ",");
        if (!*p)
            break;
        p++;
    }
    *set = got;
    return 0;
}

int scene_parse_formats(const char *text, unsigned *set, struct ap_err *err)
{
    return parse_word_set(text, scene_format_ext, FORMAT_COUNT, "format", set, err);
}

int scene_parse_videos(const char *text, unsigned *set, struct ap_err *err)
{
    return parse_word_set(text, scene_video_ext, VIDEO_COUNT, "video format", set, err);
}

/* Resolve width and height in pixels at the item's dpi, and check that the
 * figure is at least 64 px and 1 inch on a side and at most 8192 px. */
static int resolve_size(struct parse_ctx *c, const char *sec, int sec_line,
                        struct render_opts *o)
{
    int rc = 0;
    for (int side = 0; side < 2; side++) {
        const struct scene_length *l = side ? &o->height_len : &o->width_len;
        const char *key = side ? "height" : "width";
        int px = scene_length_px(l, o->dpi);
        int line = l->line ? l->line : o->dpi_line ? o->dpi_line : sec_line;
        int least = (int)ceil(fmax(SCENE_MIN_PX, o->dpi - 1e-9));
        char as[64] = "";
        if (l->unit != UNIT_PX)
            snprintf(as, sizeof as, " (%d px at %g dpi)", px, o->dpi);
        if (px < least) {
            ERR(c, line, "[%s] %s: %g%s%s is too small for a figure: a side needs at least "
                "64 px and 1 inch (%d px at %g dpi)%s", sec, key, l->value,
                (const char *[]){"px", "mm", "cm", "in"}[l->unit], as, least, o->dpi,
                side ? "; the launch height is the key 'h'" : "");
            rc = -1;
        } else if (px > SCENE_MAX_PX) {
            ERR(c, line, "[%s] %s: %g%s%s is too large: at most %d px a side", sec, key,
                l->value, (const char *[]){"px", "mm", "cm", "in"}[l->unit], as,
                SCENE_MAX_PX);
            rc = -1;
        }
        *(side ? &o->height : &o->width) = px;
    }
    return rc;
}

/* The picture budget (README, "Limits"): a frame's pixels bound the memory
 * (measured: about 15 bytes a pixel for a figure, 23 for an animation
 * frame with the encoders' buffers, so both stay under 1 GB), and frames x
 * pixels the time of an animation (about 100 Mpx/s on two cores). */
static int check_pictures(struct parse_ctx *c, const char *sec, int sec_line,
                          const struct item *it, int frames_line)
{
    const struct render_opts *o = &it->opts;
    double px = (double)o->width * o->height;
    int line = o->width_len.line ? o->width_len.line
                                 : o->height_len.line ? o->height_len.line : sec_line;
    int anim = it->kind == ITEM_ANIMATION;
    double most = anim ? SCENE_MAX_FRAME_PX : SCENE_MAX_FIGURE_PX;
    if (px > most) {
        ERR(c, line, "[%s] width, height: %d x %d px is %.1f Mpx, more than the %.0f Mpx %s "
            "may have (its memory would pass 1 GB)", sec, o->width, o->height, px / 1e6,
            most / 1e6, anim ? "an animation frame" : "a figure");
        return -1;
    }
    if (anim && px * it->frames > SCENE_MAX_ANIM_PX) {
        ERR(c, frames_line ? frames_line : sec_line, "[%s] frames: %d frames of %d x %d px are "
            "%.3g pixels to render and encode, more than the %.0f billion an animation may "
            "take (about four minutes): at most %.0f frames at this size", sec, it->frames,
            o->width, o->height, px * it->frames, SCENE_MAX_ANIM_PX / 1e9,
            floor(SCENE_MAX_ANIM_PX / px));
        return -1;
    }
    return 0;
}

/* The keys of [animation] sections alone. */
static int is_anim_key(int ck)
{
    return ck == CK_FPS || ck == CK_FRAMES || (ck >= CK_CLOCK && ck <= CK_CRF);
}

static int is_opt_key(int ck)
{
    return ck != CK_TASK && ck != CK_TITLE && ck != CK_SWEEP && !is_anim_key(ck);
}

/* The task a value names: "2" or "analytic", from the task registry (the
 * one place that lists them). Reports and returns NULL if none. */
static const struct task *resolve_task(struct parse_ctx *c, const char *sec,
                                             const struct raw_key *k)
{
    size_t nm;
    const struct task *const *all = task_all(&nm);
    const char *names[64];
    char list[1024] = "";
    size_t len = 0;
    for (size_t i = 0; i < nm && i < 64; i++) {
        names[i] = all[i]->name;
        len += (size_t)snprintf(list + len, len < sizeof list ? sizeof list - len : 0, "%s%s",
                                i ? ", " : "", all[i]->name);
    }
    int last = all[nm - 1]->number;
    const char *v = k->value;
    char *end;
    long t = strtol(v, &end, 10);
    const struct task *m = NULL;
    if (*v && !*end) {
        m = t >= 1 && t <= last ? task_by_number((int)t) : NULL;
        if (!m)
            ERR(c, k->line, "[%s] task: %s is out of range; tasks are numbered 1..%d", sec, v,
                last);
        return m;
    }
    m = task_by_name(v);
    if (m)
        return m;
    const char *sug = suggest_nearest(v, names, nm < 64 ? nm : 64);
    if (sug)
        ERR(c, k->line, "[%s] task: unknown task '%s'; did you mean '%s'?", sec, v, sug);
    else
        ERR(c, k->line, "[%s] task: unknown task '%s'; use 1..%d or a name (%s)", sec, v, last,
            list);
    return NULL;
}

/* Which other tasks have a key of this name, for "it belongs to task N". */
static const struct task *owner_of(const char *key)
{
    size_t n;
    const struct task *const *all = task_all(&n);
    for (size_t i = 0; i < n; i++)
        if (task_key_index(all[i], key) >= 0)
            return all[i];
    return NULL;
}

static void unknown_key(struct parse_ctx *c, const char *sec, const struct raw_key *k,
                        const struct task *m, int is_scene, int is_anim)
{
    const char *cands[CK_COUNT + TASK_MAX_KEYS];
    size_t n = 0;
    for (int i = 0; i < CK_COUNT; i++) {
        if (is_scene && !is_opt_key(i))
            continue;
        if (!is_anim && is_anim_key(i))
            continue;
        cands[n++] = scene_item_keys[i];
    }
    for (size_t i = 0; m && i < m->nkeys; i++)
        cands[n++] = m->keys[i].name;
    const char *s = suggest_nearest(k->name, cands, n);
    const struct task *owner = owner_of(k->name);
    int ck = common_index(k->name);
    if (!is_scene && !is_anim && ck >= 0 && is_anim_key(ck))
        ERR(c, k->line, "[%s] %s: only animations have this key; did you mean "
            "[animation ...]?", sec, k->name);
    else if (s)
        ERR(c, k->line, "[%s] %s: unknown key; did you mean '%s'?", sec, k->name, s);
    else if (is_scene && (owner || ck >= 0))
        ERR(c, k->line, "[%s] %s: not a [scene] key; [scene] sets the figure options "
            "(width, height, dpi, font, legend ...), not task, title, sweep or an animation's "
            "keys (fps, frames, clock, video ...); put "
            "'%s' in each item", sec, k->name, k->name);
    else if (owner && m)
        ERR(c, k->line, "[%s] %s: task %d (%s) has no such key; it is a key of task %d (%s)",
            sec, k->name, m->number, m->name, owner->number, owner->name);
    else
        ERR(c, k->line, "[%s] %s: unknown key", sec, k->name);
}

static int valid_name(const char *s)
{
    if (!*s || strlen(s) >= SCENE_NAME_MAX)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '-' && *s != '_')
            return 0;
    return 1;
}

static void item_free(struct item *it)
{
    params_free(&it->params);
    free(it->args);
    it->args = NULL;
    for (size_t i = 0; it->sweep.args && i < it->sweep.count; i++)
        free(it->sweep.args[i]);
    free(it->sweep.args);
    it->sweep.args = NULL;
}

double sweep_value(const struct item *it, size_t i, int j)
{
    size_t stride = 1;
    for (int k = it->sweep.nkeys - 1; k > j; k--)
        stride *= it->params.v[it->sweep.key[k]].n;
    const struct param_value *pv = &it->params.v[it->sweep.key[j]];
    return pv->list[(i / stride) % pv->n];
}

/* The item's params with combination i of its sweep (the lists shared). */
static struct params combination(const struct item *it, size_t i)
{
    struct params p = it->params;
    for (int j = 0; j < it->sweep.nkeys; j++)
        p.v[it->sweep.key[j]].x = sweep_value(it, i, j);
    return p;
}

/* The task's check of args (combination i of a sweep); an error names the
 * key it blames, at its line, and the swept values of the combination. */
static void check_args(struct parse_ctx *c, const struct raw_section *sec,
                       const struct item *it, const void *args, size_t i)
{
    const void *bad = NULL;
    struct ap_err e;
    if (!it->task->check || !it->task->check(args, &bad, &e))
        return;
    int k = task_key_at(it->task, args, bad);
    assert(k >= 0 && "a task's check blames a field that is no key");
    int line = k >= 0 && it->params.v[k].line ? it->params.v[k].line : sec->line;
    char where[160] = "";
    size_t len = 0;
    for (int j = 0; j < it->sweep.nkeys; j++)
        len += (size_t)snprintf(where + len, len < sizeof where ? sizeof where - len : 0,
                                "%s%s = %.15g", j ? ", " : " (in the sweep, at ",
                                it->task->keys[it->sweep.key[j]].name, sweep_value(it, i, j));
    if (it->sweep.nkeys && len < sizeof where)
        snprintf(where + len, sizeof where - len, ")");
    ERR(c, line, "[%s] %s%s: %s", sec->name, k >= 0 ? it->task->keys[k].name : "task", where,
        e.msg);
}

/* The item's swept keys (at most two), how they are shown, and room for
 * the arguments of every combination. */
static void find_sweep(struct parse_ctx *c, const struct raw_section *sec, struct item *it)
{
    struct item_sweep *sw = &it->sweep;
    sw->count = 1;
    for (size_t k = 0; k < it->task->nkeys; k++) {
        const struct param_value *pv = &it->params.v[k];
        if (it->task->keys[k].kind != KEY_REAL || !pv->list)
            continue;
        if (sw->nkeys == SWEEP_MAX_KEYS) {
            ERR(c, pv->line, "[%s] %s: at most %d keys of an item sweep; %s (line %d) and %s "
                "(line %d) already do", sec->name, it->task->keys[k].name, SWEEP_MAX_KEYS,
                it->task->keys[sw->key[0]].name, it->params.v[sw->key[0]].line,
                it->task->keys[sw->key[1]].name, it->params.v[sw->key[1]].line);
            return;
        }
        sw->key[sw->nkeys++] = (int)k;
        sw->count *= pv->n;
        if (sw->count > SWEEP_MAX_VALUES) {
            ERR(c, pv->line, "[%s] %s: the sweep has %zu combinations; at most %d", sec->name,
                it->task->keys[k].name, sw->count, SWEEP_MAX_VALUES);
            return;
        }
    }
    /* In the scene's order: the key written first varies slowest. */
    if (sw->nkeys == 2 && it->params.v[sw->key[1]].line < it->params.v[sw->key[0]].line) {
        int t = sw->key[0];
        sw->key[0] = sw->key[1];
        sw->key[1] = t;
    }
    for (int j = 0; j < sw->nkeys; j++) {
        const struct param_value *pv = &it->params.v[sw->key[j]];
        for (size_t a = 0; a < pv->n; a++)
            for (size_t b = a + 1; b < pv->n; b++)
                if (pv->list[a] == pv->list[b]) {
                    ERR(c, pv->line, "[%s] %s: the value %.15g is in the sweep twice (values "
                        "%zu and %zu); each value once", sec->name,
                        it->task->keys[sw->key[j]].name, pv->list[a], a + 1, b + 1);
                    return;
                }
    }
    int ml = sw->mode_line ? sw->mode_line : sec->line;
    if (!sw->nkeys) {
        sw->count = 0;
        if (sw->mode_line)
            ERR(c, ml, "[%s] sweep: no key of this item has several values; write them as a "
                "list or a range, e.g. theta = 15, 30, 45 or theta = 10:80:5", sec->name);
        return;
    }
    if (it->kind == ITEM_FIGURE && sw->mode == SWEEP_FRAMES)
        ERR(c, ml, "[%s] sweep: frames (one frame a value) is for [animation ...] items; a "
            "figure shows a sweep as overlay, panels or separate", sec->name);
    else if (it->kind == ITEM_ANIMATION && (sw->mode == SWEEP_PANELS ||
                                            sw->mode == SWEEP_SEPARATE))
        ERR(c, ml, "[%s] sweep: an animation shows a sweep as frames (one frame a value) or "
            "overlay (every value's ball flies at once), not %s", sec->name,
            sw->mode == SWEEP_PANELS ? "panels" : "separate");
    else if (sw->nkeys == 2 && sw->mode == SWEEP_OVERLAY && sw->count > 8)
        ERR(c, sw->mode_line ? ml : it->params.v[sw->key[1]].line, "[%s] sweep: an overlay of two swept keys tells its %zu curves apart by "
            "legend colours, of which there are 8; use sweep = panels or separate, or "
            "fewer values", sec->name, sw->count);
    else
        sw->args = ap_calloc(sw->count, sizeof *sw->args);
}

/* Validate one item section into it. */
/* Feed a section's pairs to a digest, each "name\0value\n" (a NUL cannot
 * be in a value: the reader refuses it). */
static void digest_keys(struct sha256 *h, const struct raw_section *sec)
{
    for (size_t i = 0; i < sec->keys.n; i++) {
        const struct raw_key *k = &sec->keys.v[i];
        sha256_update(h, k->name, strlen(k->name) + 1);
        sha256_update(h, k->value, strlen(k->value));
        sha256_update(h, "\n", 1);
    }
}

/* it->inputs: the digest of what the file says about the item. */
static void item_digest(const struct parse_ctx *c, const struct raw_section *sec,
                        struct item *it)
{
    struct sha256 h;
    sha256_init(&h);
    static const char tag[] = "apogee item inputs 1";
    sha256_update(&h, tag, sizeof tag);
    const char *kind = it->kind == ITEM_ANIMATION ? "animation" : "figure";
    sha256_update(&h, kind, strlen(kind) + 1);
    sha256_update(&h, it->name, strlen(it->name) + 1);
    for (size_t i = 0; i < c->sections.n; i++)
        if (strcmp(c->sections.v[i].name, "scene") == 0) {
            digest_keys(&h, &c->sections.v[i]);
            break;
        }
    sha256_update(&h, "[item]", 7);
    digest_keys(&h, sec);
    unsigned char d[32];
    sha256_final(&h, d);
    sha256_hex(d, it->inputs);
}

/* An animation's key other than fps and frames, into it. */
static int anim_key(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                    struct item *it)
{
    const struct key_spec *spec = &common_specs[ck];
    struct param_value pv = {0};
    double v;
    switch (ck) {
    case CK_CLOCK: case CK_REVEAL: case CK_KEEP_FRAMES:
        if (value_choice(c, sec, spec, k->value, k->line, &pv))
            return -1;
        *(ck == CK_CLOCK ? &it->clock : ck == CK_REVEAL ? &it->reveal : &it->keep_frames) =
            (int)pv.x % 2;
        return 0;
    case CK_VIDEO: {
        struct ap_err e;
        if (!strcasecmp(k->value, "none") || !strcasecmp(k->value, "off")) {
            it->videos = 0;
        } else if (scene_parse_videos(k->value, &it->videos, &e)) {
            ERR(c, k->line, "[%s] video: %s (or none)", sec, e.msg);
            return -1;
        }
        it->video_line = k->line;
        return 0;
    }
    default:
        break;
    }
    if (value_number(c, sec, spec, k->value, k->line, &v))
        return -1;
    if (ck == CK_SPEED) {
        it->speed = v;
        it->speed_line = k->line;
    } else if (ck == CK_DURATION) {
        it->duration = v;
        it->duration_line = k->line;
    } else {
        it->crf = (int)v;
    }
    return 0;
}

static int build_item(struct parse_ctx *c, const struct raw_section *sec, enum item_kind kind,
                      const char *name, const struct render_opts *defaults, struct item *it)
{
    int before = c->errors;
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->line = sec->line;
    snprintf(it->name, sizeof it->name, "%s", name);
    it->opts = *defaults;
    it->fps = common_specs[CK_FPS].def;
    it->frames = (int)common_specs[CK_FRAMES].def;
    it->clock = (int)common_specs[CK_CLOCK].def;
    it->reveal = (int)common_specs[CK_REVEAL].def;
    it->keep_frames = 1;
    it->crf = -1;

    const struct raw_key *task = NULL;
    int frames_line = 0, format_line = 0;
    for (size_t i = 0; i < sec->keys.n; i++)
        if (strcmp(sec->keys.v[i].name, "task") == 0)
            task = &sec->keys.v[i];
    if (!task) {
        size_t nm;
        const struct task *const *all = task_all(&nm);
        ERR(c, sec->line, "[%s] task: missing; every item names its task (1..%d or a name "
            "such as 'analytic')", sec->name, all[nm - 1]->number);
        return -1;
    }
    it->task = resolve_task(c, sec->name, task);
    if (it->task)
        task_defaults(it->task, &it->params);

    for (size_t i = 0; i < sec->keys.n; i++) {
        const struct raw_key *k = &sec->keys.v[i];
        int ck = common_index(k->name);
        int mk = it->task ? task_key_index(it->task, k->name) : -1;
        if (ck == CK_TASK)
            continue;
        if (mk >= 0) {
            const struct key_spec *spec = &it->task->keys[mk];
            struct param_value *pv = &it->params.v[mk];
            if (spec->kind == KEY_LIST)
                value_list(c, sec->name, spec, k->value, k->line, pv);
            else if (spec->kind == KEY_CHOICE)
                value_choice(c, sec->name, spec, k->value, k->line, pv);
            else if (is_sweep_text(k->value))
                value_sweep(c, sec->name, spec, k->value, k->line, pv);
            else
                value_number(c, sec->name, spec, k->value, k->line, &pv->x);
            pv->line = k->line;
        } else if (ck >= 0 && is_opt_key(ck)) {
            apply_opt(c, sec->name, ck, k, &it->opts);
            if (ck == CK_FORMAT)
                format_line = k->line;
        } else if (ck == CK_SWEEP) {
            struct param_value pv = {0};
            if (!value_choice(c, sec->name, &common_specs[CK_SWEEP], k->value, k->line, &pv))
                it->sweep.mode = (enum sweep_mode)(int)pv.x;
            it->sweep.mode_line = k->line;
        } else if (ck == CK_TITLE) {
            value_text(c, sec->name, "title", k->value, k->line, it->title, sizeof it->title);
        } else if (kind == ITEM_ANIMATION && ck == CK_FPS) {
            value_number(c, sec->name, &common_specs[CK_FPS], k->value, k->line, &it->fps);
        } else if (kind == ITEM_ANIMATION && ck == CK_FRAMES) {
            double v;
            if (!value_number(c, sec->name, &common_specs[CK_FRAMES], k->value, k->line, &v))
                it->frames = (int)v;
            frames_line = k->line;
        } else if (kind == ITEM_ANIMATION && ck >= 0 && is_anim_key(ck)) {
            anim_key(c, sec->name, ck, k, it);
        } else if (it->task || (ck < 0 && !owner_of(k->name))) {
            /* Without a valid task a task key cannot be judged: skip it. */
            unknown_key(c, sec->name, k, it->task, 0, kind == ITEM_ANIMATION);
        }
    }
    if (kind == ITEM_ANIMATION && it->opts.formats != 1u << FORMAT_PNG) {
        /* Frames are PNGs; a [scene] format list is for the file's figures. */
        if (format_line)
            ERR(c, format_line, "[%s] format: an animation is a PNG sequence; pdf, svg and "
                "eps are for figures (remove the key, or make this a [figure])", sec->name);
        it->opts.formats = 1u << FORMAT_PNG;
    }
    it->frames_line = frames_line;
    if (kind == ITEM_ANIMATION && !frames_line && it->duration > 0) {
        /* frames wins when given; else duration sets it, and speed is
         * resolved from the flight time when the item runs. */
        double n = round(it->duration * it->fps);
        if (n > common_specs[CK_FRAMES].max)
            ERR(c, it->duration_line, "[%s] duration: %g s at %g fps is %.0f frames, more than "
                "%.0f", sec->name, it->duration, it->fps, n, common_specs[CK_FRAMES].max);
        it->frames = n < 1 ? 1 : n > common_specs[CK_FRAMES].max ? 1 : (int)n;
        frames_line = it->duration_line;
    }
    if (c->errors == before && resolve_size(c, sec->name, sec->line, &it->opts) == 0)
        check_pictures(c, sec->name, sec->line, it, frames_line);
    if (!it->opts.png_level)
        it->opts.png_level = kind == ITEM_ANIMATION ? SCENE_PNG_LEVEL_FRAMES
                                                    : SCENE_PNG_LEVEL_FIGURE;
    if (c->errors == before && it->task)
        find_sweep(c, sec, it);
    if (c->errors == before && it->task) {
        it->args = task_fill(it->task, &it->params);
        if (!it->sweep.nkeys)
            check_args(c, sec, it, it->args, 0);
        for (size_t i = 0; i < it->sweep.count && c->errors == before; i++) {
            struct params pc = combination(it, i);
            it->sweep.args[i] = task_fill(it->task, &pc);
            check_args(c, sec, it, it->sweep.args[i], i);
        }
    }
    item_digest(c, sec, it);
    return c->errors == before ? 0 : -1;
}

static void validate(struct parse_ctx *c, struct scene *s)
{
    struct render_opts defaults;
    scene_default_opts(&defaults);
    static const char *const section_words[] = {"scene", "figure", "animation"};

    /* [scene] first, wherever it stands: it sets the defaults of every item. */
    int scene_line = 0;
    for (size_t i = 0; i < c->sections.n; i++) {
        const struct raw_section *sec = &c->sections.v[i];
        if (strcmp(sec->name, "scene") != 0)
            continue;
        if (scene_line) {
            ERR(c, sec->line, "[scene]: a scene has one [scene] section (the first is at "
                "line %d)", scene_line);
            continue;
        }
        scene_line = sec->line;
        for (size_t j = 0; j < sec->keys.n; j++) {
            const struct raw_key *k = &sec->keys.v[j];
            int ck = common_index(k->name);
            if (ck >= 0 && is_opt_key(ck))
                apply_opt(c, "scene", ck, k, &defaults);
            else
                unknown_key(c, "scene", k, NULL, 1, 0);
        }
    }

    s->items = ap_calloc(c->sections.n ? c->sections.n : 1, sizeof *s->items);
    for (size_t i = 0; i < c->sections.n; i++) {
        const struct raw_section *sec = &c->sections.v[i];
        if (strcmp(sec->name, "scene") == 0)
            continue;
        char word[32] = "", rest[SCENE_TEXT_MAX] = "";
        const char *sp = sec->name;
        size_t wl = strcspn(sp, " \t");
        snprintf(word, sizeof word, "%.*s", (int)(wl < 31 ? wl : 31), sp);
        const char *nm = sp + wl;
        while (isspace((unsigned char)*nm))
            nm++;
        snprintf(rest, sizeof rest, "%s", nm);
        enum item_kind kind;
        if (strcmp(word, "figure") == 0)
            kind = ITEM_FIGURE;
        else if (strcmp(word, "animation") == 0)
            kind = ITEM_ANIMATION;
        else {
            const char *sug = suggest_nearest(word, section_words, 3);
            if (sug && strcmp(sug, "scene") != 0)
                ERR(c, sec->line, "[%s]: unknown section; did you mean [%s %s]?", sec->name,
                    sug, *rest ? rest : "NAME");
            else if (sug)
                ERR(c, sec->line, "[%s]: unknown section; did you mean [scene]?", sec->name);
            else
                ERR(c, sec->line, "[%s]: unknown section; sections are [scene], "
                    "[figure NAME] and [animation NAME]", sec->name);
            continue;
        }
        if (!*rest) {
            ERR(c, sec->line, "[%s]: the item needs a name, e.g. [%s trajectory]; it "
                "becomes the file name", sec->name, word);
            continue;
        }
        if (!valid_name(rest)) {
            ERR(c, sec->line, "[%s]: item name '%s' may use only letters, digits, '-' and "
                "'_' (at most %d), since it becomes a file name", sec->name, rest,
                SCENE_NAME_MAX - 1);
            continue;
        }
        int dup = 0;
        for (size_t j = 0; j < s->nitems; j++) {
            if (strcmp(s->items[j].name, rest) == 0) {
                ERR(c, sec->line, "[%s]: item name '%s' is already used at line %d",
                    sec->name, rest, s->items[j].line);
                dup = 1;
            }
        }
        if (dup)
            continue;
        if (build_item(c, sec, kind, rest, &defaults, &s->items[s->nitems]) == 0)
            s->nitems++;
        else
            item_free(&s->items[s->nitems]);
    }
    if (c->errors == 0 && s->nitems == 0)
        ERR(c, c->lineno ? 1 : 0, "the scene has no [figure NAME] or [animation NAME] items");
}

static char *stem_of(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    char *s = ap_strdup(b);
    char *dot = strrchr(s, '.');
    if (dot && dot != s)
        *dot = 0;
    return s;
}

static char *read_file(const char *path, size_t *len, struct ap_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        ap_fail(err, "cannot open the scene file: %s", strerror(errno));
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *buf = ap_malloc(cap);
    size_t got;
    while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap)
            buf = ap_realloc(buf, cap *= 2);
        if (n > (16u << 20)) {
            fclose(f);
            free(buf);
            ap_fail(err, "the scene file is larger than 16 MiB");
            return NULL;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        ap_fail(err, "cannot read the scene file: %s", strerror(errno));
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
        out = ap_strdup(file + skip);
    else {
        const char *p = file ? file : path, *slash = strrchr(p, '/');
        out = ap_strdup(slash && slash[1] ? slash + 1 : p);
    }
    free(file);
    free(cwd);
    return out;
}

int scene_load(const char *path, struct scene *s, struct ap_diag *diag)
{
    memset(s, 0, sizeof *s);
    s->path = ap_strdup(path);
    s->source = source_name(path);
    s->stem = stem_of(path);

    struct parse_ctx c = {.path = path, .diag = diag};
    struct ap_err err;
    char *buf = read_file(path, &c.len, &err);
    if (!buf) {
        ap_diag_add(diag, "%s:0: %s", path, err.msg);
        return -1;
    }
    c.buf = buf;
    int rc = ini_parse_stream(reader, &c, handler, &c);
    if (rc > 0)
        ERR(&c, rc, "syntax error: expected '[section]', 'key = value' or a comment");
    else if (rc < 0)
        ERR(&c, 0, "out of memory while parsing");
    if (rc >= 0)
        validate(&c, s);

    for (size_t i = 0; i < c.sections.n; i++) {
        struct raw_section *sec = &c.sections.v[i];
        for (size_t j = 0; j < sec->keys.n; j++) {
            free(sec->keys.v[j].name);
            free(sec->keys.v[j].value);
        }
        ap_vec_free(&sec->keys);
        free(sec->name);
        free(sec->raw);
    }
    ap_vec_free(&c.sections);
    free(c.long_value);
    free(buf);
    if (!*s->stem || strcmp(s->stem, ".") == 0 || strcmp(s->stem, "..") == 0)
        ERR(&c, 0, "the file name '%s' cannot name an output folder; rename the scene",
            s->stem);
    return c.errors ? -1 : 0;
}

void scene_free(struct scene *s)
{
    for (size_t i = 0; i < s->nitems; i++)
        item_free(&s->items[i]);
    free(s->items);
    free(s->path);
    free(s->source);
    free(s->stem);
    memset(s, 0, sizeof *s);
}
