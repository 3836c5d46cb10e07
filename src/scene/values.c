/* Values: the text of a key turned into what the key takes, each with an
 * error at its line: numbers in their ranges, lists, sweeps (lists and
 * start:stop:step ranges, decimal steps exact), choices among words,
 * lengths with units, axis ranges, texts (valid UTF-8), sets of formats.
 */
#include "scene/internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "core/utf8.h"
#include "figure/plot.h"
#include "scene/suggest.h"
#include "core/mem.h"

const char *const scene_format_ext[FORMAT_COUNT] = {"png", "pdf", "svg", "eps"};

const char *const scene_video_ext[VIDEO_COUNT] = {"mp4", "webm", "gif"};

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
int scene_value_number(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, double *out)
{
    char *vt = mem_strdup(text), *t = vt;
    scene_trim(&t);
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

/* Whether text is two runs of digits joined by a comma, "45,5": a number
 * with a decimal comma as much as a list of two (a longer list, or one
 * with a space or a point, cannot be a decimal comma). */
static int decimal_comma(const char *text)
{
    const char *p = text;
    while (*p == ' ')
        p++;
    if (*p == '-' || *p == '+')
        p++;
    const char *a = p;
    while (*p >= '0' && *p <= '9')
        p++;
    if (p == a || *p != ',')
        return 0;
    const char *b = ++p;
    while (*p >= '0' && *p <= '9')
        p++;
    if (p == b)
        return 0;
    while (*p == ' ')
        p++;
    return *p == 0;
}

int scene_value_list(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                      const char *text, int line, struct param_value *pv)
{
    if (decimal_comma(text)) {
        const char *a = text + strspn(text, " "), *comma = strchr(a, ',');
        int la = (int)(comma - a), lb = (int)strspn(comma + 1, "0123456789");
        ERR(c, line, "[%s] %s = %s: a decimal comma, or a list of two? Write %.*s.%.*s for "
            "the number, or %.*s, %.*s (a space after the comma) for two values", sec, k->name,
            text, la, a, lb, comma + 1, la, a, lb, comma + 1);
        return -1;
    }
    size_t cap = 1;
    for (const char *p = text; *p; p++)
        cap += *p == ',';
    double *list = mem_malloc(cap * sizeof *list);
    size_t n = 0;
    char *copy = mem_strdup(text), *save = NULL;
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
        if (scene_value_number(c, sec, &ek, tok, line, &list[n]))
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
int scene_is_sweep_text(const char *text)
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
    char *copy = mem_strdup(text), *part[3] = {NULL, NULL, NULL};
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
        scene_trim(&part[i]);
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
    double *list = ok ? mem_malloc(n * sizeof *list) : NULL;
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
int scene_value_sweep(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, struct param_value *pv)
{
    if (k->kind != KEY_REAL) {
        ERR(c, line, "[%s] %s: a whole-number key cannot sweep (it sets how the figure is "
            "built); give it one value, and sweep a key with real values", sec, k->name);
        return -1;
    }
    if (strchr(text, ':'))
        return value_sweep_range(c, sec, k, text, line, pv);
    if (scene_value_list(c, sec, k, text, line, pv))
        return -1;
    if (pv->n > SWEEP_MAX_VALUES) {
        ERR(c, line, "[%s] %s: %zu values; a sweep has at most %d", sec, k->name, pv->n,
            SWEEP_MAX_VALUES);
        return -1;
    }
    return 0;
}

int scene_value_choice(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct param_value *pv)
{
    char store[16][KEY_WORD_MAX];
    const char *words[16];
    int n = 0;
    for (; n < 16 && task_key_choice(k, n, store[n]); n++)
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

int scene_value_text(struct parse_ctx *c, const char *sec, const char *key, const char *text,
                      int line, char *out, size_t cap)
{
    if (strlen(text) >= cap) {
        ERR(c, line, "[%s] %s: text is too long (at most %zu bytes)", sec, key, cap - 1);
        return -1;
    }
    if (!utf8_valid(text)) {
        ERR(c, line, "[%s] %s: text is not valid UTF-8", sec, key);
        return -1;
    }
    snprintf(out, cap, "%s", text);
    return 0;
}

/* A length: a positive number with an optional unit (px, mm, cm, in). */
int scene_value_length(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                        const char *text, int line, struct scene_length *out)
{
    static const char *const units[] = {"px", "mm", "cm", "in"};
    char *vt = mem_strdup(text), *t = vt;
    scene_trim(&t);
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
        scene_trim(&t);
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
int scene_value_range(struct parse_ctx *c, const char *sec, const struct key_spec *k,
                       const char *text, int line, double out[2])
{
    struct param_value pv = {0};
    if (scene_value_list(c, sec, k, text, line, &pv))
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
            return err_fail(err, "'%s' needs one or more of %s, separated by commas (e.g. %s, "
                           "%s)", text, all, words[0], words[1]);
        int f = -1;
        for (int i = 0; i < n; i++)
            if (strlen(words[i]) == len && strncasecmp(p, words[i], len) == 0)
                f = i;
        if (f < 0)
            return err_fail(err, "'%.*s' is not a %s: use %s", (int)len, p, what, alt);
        if (got & (1u << f))
            return err_fail(err, "'%s' names %s twice", text, words[f]);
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

int scene_parse_vectors(const char *text, unsigned *set, struct ap_err *err)
{
    return parse_word_set(text, plot_vector_words, PLOT_VECTOR_COUNT, "vector", set, err);
}

int scene_parse_videos(const char *text, unsigned *set, struct ap_err *err)
{
    return parse_word_set(text, scene_video_ext, VIDEO_COUNT, "video format", set, err);
}
