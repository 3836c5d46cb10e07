/* The task table's lookups and checks, typed arguments from scene values,
 * and task_build: run, then describe under the default or given title. */
#include "task/task.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/ballistic.h"
#include "task/table.h"
#include "core/mem.h"

const struct task *const *task_all(size_t *n)
{
    *n = task_table_count;
    return task_table;
}

const struct task *task_by_number(int number)
{
    for (size_t i = 0; i < task_table_count; i++)
        if (task_table[i]->number == number)
            return task_table[i];
    return NULL;
}

const struct task *task_by_name(const char *name)
{
    for (size_t i = 0; i < task_table_count; i++)
        if (strcmp(task_table[i]->name, name) == 0)
            return task_table[i];
    return NULL;
}

int task_key_index(const struct task *t, const char *name)
{
    for (size_t i = 0; i < t->nkeys; i++)
        if (strcmp(t->keys[i].name, name) == 0)
            return (int)i;
    return -1;
}

int task_key_at(const struct task *t, const void *args, const void *field)
{
    uintptr_t base = (uintptr_t)args, f = (uintptr_t)field;
    if (!field || f < base || f - base >= t->args_size)
        return -1;
    for (size_t i = 0; i < t->nkeys; i++)
        if (t->keys[i].offset == f - base)
            return (int)i;
    return -1;
}

const char *task_key_choice(const struct key_spec *k, int i, char buf[KEY_WORD_MAX])
{
    const char *c = k->choices;
    for (int w = 0; c && *c; w++) {
        size_t len = strcspn(c, ",");
        if (w == i) {
            snprintf(buf, KEY_WORD_MAX, "%.*s", (int)len, c);
            return buf;
        }
        c += len + (c[len] == ',');
    }
    return NULL;
}

static void parse_default_list(const char *s, struct param_value *v)
{
    v->n = 0;
    v->list = NULL;
    if (!s)
        return;
    size_t cap = 1;
    for (const char *c = s; *c; c++)
        cap += *c == ',';
    v->list = mem_malloc(cap * sizeof *v->list);
    char *end;
    for (const char *c = s; *c;) {
        v->list[v->n++] = strtod(c, &end);
        c = *end == ',' ? end + 1 : end + strlen(end);
    }
}

static size_t field_size(enum key_kind kind)
{
    switch (kind) {
    case KEY_REAL: return sizeof(double);
    case KEY_INT:
    case KEY_CHOICE: return sizeof(int);
    case KEY_LIST: return sizeof(struct key_list);
    }
    return 0;
}

static int in_range(const struct key_spec *k, double v)
{
    int lo = (k->flags & KEY_MIN_OPEN) ? v > k->min : v >= k->min;
    int hi = (k->flags & KEY_MAX_OPEN) ? v < k->max : v <= k->max;
    return lo && hi;
}

/* A scene's choice key offers at most this many words (scene/values.c). */
#define CHOICE_MAX 16

static int choices_fit(const struct key_spec *k)
{
    for (const char *c = k->choices; c && *c;) {
        size_t len = strcspn(c, ",");
        if (len == 0 || len >= KEY_WORD_MAX)
            return 0;
        c += len + (c[len] == ',');
    }
    return k->choices != NULL;
}

static int list_default_ok(const struct key_spec *k)
{
    struct param_value v;
    parse_default_list(k->def_list, &v);
    int ok = v.n > 0;
    for (size_t i = 0; i < v.n; i++)
        ok &= in_range(k, v.list[i]);
    free(v.list);
    return ok;
}

int task_check_keys(const struct task *t, struct ap_err *err)
{
    if (t->nkeys > TASK_MAX_KEYS || t->args_size > TASK_ARGS_MAX)
        return err_fail(err, "task %s: %zu keys or %zu bytes of arguments is too many",
                       t->name, t->nkeys, t->args_size);
    for (size_t i = 0; i < t->nkeys; i++) {
        const struct key_spec *k = &t->keys[i];
        char word[KEY_WORD_MAX];
        if (k->size != field_size(k->kind) || k->offset + k->size > t->args_size)
            return err_fail(err, "task %s: key %s fills %zu bytes at %zu, not a field of its "
                           "kind in the %zu-byte arguments", t->name, k->name, k->size,
                           k->offset, t->args_size);
        if ((k->flags & KEY_AUTO) && k->kind != KEY_REAL)
            return err_fail(err, "task %s: key %s is auto but not a real", t->name, k->name);
        if (k->kind == KEY_CHOICE ? !task_key_choice(k, (int)k->def, word)
                                  : k->kind != KEY_LIST && !(k->flags & KEY_AUTO) &&
                                        !in_range(k, k->def))
            return err_fail(err, "task %s: key %s has its default outside its range", t->name,
                           k->name);
        if (k->kind == KEY_INT && !(k->min >= INT_MIN && k->max <= INT_MAX))
            return err_fail(err, "task %s: whole-number key %s has a range beyond an int",
                           t->name, k->name);
        if (k->kind == KEY_CHOICE && (task_key_choice(k, CHOICE_MAX, word) || !choices_fit(k)))
            return err_fail(err, "task %s: choice key %s has more than %d words or one of "
                           "%d bytes or more", t->name, k->name, CHOICE_MAX, KEY_WORD_MAX);
        if (k->kind == KEY_LIST && !list_default_ok(k))
            return err_fail(err, "task %s: list key %s has an empty default or a value outside "
                           "its range", t->name, k->name);
        for (size_t j = 0; j < i; j++)
            if (strcmp(t->keys[j].name, k->name) == 0 ||
                (k->offset < t->keys[j].offset + t->keys[j].size &&
                 t->keys[j].offset < k->offset + k->size))
                return err_fail(err, "task %s: keys %s and %s share a name or a field", t->name,
                               t->keys[j].name, k->name);
    }
    for (size_t i = 0; t->title_keys && t->title_keys[i]; i++)
        if (task_key_index(t, t->title_keys[i]) < 0)
            return err_fail(err, "task %s: its title lists '%s', which is not one of its keys",
                           t->name, t->title_keys[i]);
    return 0;
}

/* Whether `when` ("NAME = VALUE") names one of t's keys, with one of its
 * words if a choice key, or another of t's quantities (not q). */
static int when_ok(const struct task *t, const struct quantity_spec *q, const char *when)
{
    char name[KEY_WORD_MAX], value[KEY_WORD_MAX], word[KEY_WORD_MAX];
    if (sscanf(when, "%31[A-Za-z0-9_] = %31s", name, value) != 2)
        return 0;
    int k = task_key_index(t, name);
    if (k >= 0) {
        if (t->keys[k].kind != KEY_CHOICE)
            return 1;
        for (int i = 0; task_key_choice(&t->keys[k], i, word); i++)
            if (strcmp(word, value) == 0)
                return 1;
        return 0;
    }
    return strcmp(name, q->name) != 0 &&
           quantity_spec_find(t->quantities, t->nquantities, name) != NULL;
}

int task_check_quantities(const struct task *t, struct ap_err *err)
{
    if (!t->quantities || t->nquantities == 0)
        return err_fail(err, "task %s declares no quantities: every task reports what it "
                        "computes (docs/tasks.md)", t->name);
    for (size_t i = 0; i < t->nquantities; i++) {
        const struct quantity_spec *q = &t->quantities[i];
        if (!q->name || !*q->name || strlen(q->name) >= QUANTITY_NAME_MAX)
            return err_fail(err, "task %s: quantity %zu has no name or one too long", t->name,
                            i + 1);
        if (!q->unit || !q->meaning || !*q->meaning)
            return err_fail(err, "task %s: quantity %s has no unit or meaning", t->name,
                            q->name);
        if ((q->kind == Q_RECORDS) != (q->fields && *q->fields))
            return err_fail(err, "task %s: quantity %s: a list of records, and only one, "
                            "declares its fields", t->name, q->name);
        if (q->when && !when_ok(t, q, q->when))
            return err_fail(err, "task %s: quantity %s is reported when '%s', which names no "
                            "key (and word) or other quantity of the task", t->name, q->name,
                            q->when);
        for (size_t j = 0; j < i; j++)
            if (strcmp(t->quantities[j].name, q->name) == 0)
                return err_fail(err, "task %s declares quantity %s twice", t->name, q->name);
    }
    return 0;
}

int task_table_check(struct ap_err *err)
{
    for (size_t i = 0; i < task_table_count; i++) {
        const struct task *t = task_table[i];
        if (t->number != (int)i + 1 || task_table_numbers[i] != t->number)
            return err_fail(err, "task %s is number %d in a file numbered %d, at place %zu of "
                           "the table: tasks are numbered 1..%zu in order", t->name, t->number,
                           task_table_numbers[i], i + 1, task_table_count);
        if (!t->run || !t->describe || !t->name || !t->title)
            return err_fail(err, "task %d has no name, title, run or describe", t->number);
        for (size_t j = 0; j < i; j++)
            if (strcmp(task_table[j]->name, t->name) == 0)
                return err_fail(err, "tasks %d and %d are both named '%s'", task_table[j]->number,
                               t->number, t->name);
        if (task_check_keys(t, err) || task_check_quantities(t, err))
            return -1;
    }
    return 0;
}

void task_defaults(const struct task *t, struct params *p)
{
    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < t->nkeys; i++) {
        p->v[i].x = t->keys[i].def;
        if (t->keys[i].kind == KEY_LIST)
            parse_default_list(t->keys[i].def_list, &p->v[i]);
    }
}

void *task_fill(const struct task *t, const struct params *p)
{
    unsigned char *a = mem_calloc(1, t->args_size ? t->args_size : 1);
    for (size_t i = 0; i < t->nkeys; i++) {
        const struct key_spec *k = &t->keys[i];
        unsigned char *f = a + k->offset;
        const struct param_value *v = &p->v[i];
        if (k->kind == KEY_REAL) {
            double x = (k->flags & KEY_ANGLE) ? ballistic_deg2rad(v->x) : v->x;
            if ((k->flags & KEY_AUTO) && v->line == 0)
                x = NAN;
            memcpy(f, &x, sizeof x);
        } else if (k->kind == KEY_LIST) {
            struct key_list l = {v->list, v->n};
            memcpy(f, &l, sizeof l);
        } else {
            int n = (int)v->x;
            memcpy(f, &n, sizeof n);
        }
    }
    return a;
}

void task_preset(const struct task *t, struct params *p)
{
    if (t->preset)
        t->preset(t, p);
}

/* Whether key k is one the title leaves out for t's preset: the preset key
 * at "none", or a key it set (not given in the scene). */
static int preset_hides(const struct task *t, const struct params *values, size_t k)
{
    if (!t->preset_key)
        return 0;
    int kp = task_key_index(t, t->preset_key);
    if (kp < 0)
        return 0;
    int on = (int)values->v[kp].x != 0;
    if ((int)k == kp)
        return !on;
    for (size_t i = 0; t->preset_keys && t->preset_keys[i]; i++)
        if (strcmp(t->preset_keys[i], t->keys[k].name) == 0)
            return on && values->v[k].line == 0 && !values->v[k].list;
    return 0;
}

void task_params_free(struct params *p)
{
    for (size_t i = 0; i < TASK_MAX_KEYS; i++) {
        free(p->v[i].list);
        p->v[i].list = NULL;
        p->v[i].n = 0;
    }
}

/* key's symbol as a title writes it: θ, Δt, ρ; else its name. */
static const char *symbol_of(const struct key_spec *k)
{
    return k->symbol ? k->symbol : k->name;
}

/* key's unit as a figure writes it, without the space before it. */
static const char *unit_of(const struct key_spec *k)
{
    return k->unit_symbol ? k->unit_symbol : k->unit;
}

/* key's unit as a title writes it after a number: "°", " m/s²", " kg"
 * (a space before a unit but the degree sign). */
static void unit_text(const struct key_spec *k, char *buf, size_t n)
{
    const char *u = unit_of(k);
    snprintf(buf, n, "%s%s", *u && strcmp(u, "\xC2\xB0") != 0 ? " " : "", u);
}

/* A swept key's values as a title writes them: "10 … 80° (step 5°)" for a
 * range, "15, 30, 45°" for a list (at most 6 shown). */
static void sweep_text(const struct key_spec *k, const struct param_value *v, char *buf,
                       size_t n)
{
    char unit[32], a[32], b[32];
    unit_text(k, unit, sizeof unit);
    if (v->step != 0 && v->n > 1) {
        plot_format_input(a, sizeof a, v->list[0]);
        plot_format_input(b, sizeof b, v->list[v->n - 1]);
        char st[32];
        plot_format_input(st, sizeof st, fabs(v->step));
        snprintf(buf, n, "%s \xE2\x80\xA6 %s%s (step %s%s)", a, b, unit, st, unit);
        return;
    }
    int dec = plot_list_decimals(v->list, v->n);
    size_t len = 0;
    buf[0] = 0;
    for (size_t i = 0; i < v->n && len < n; i++) {
        if (i == 5 && v->n > 6) {
            plot_format_fixed(a, sizeof a, v->list[v->n - 1], dec);
            len += (size_t)snprintf(buf + len, n - len, ", \xE2\x80\xA6, %s", a);
            break;
        }
        plot_format_fixed(a, sizeof a, v->list[i], dec);
        len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "", a);
    }
    if (len < n)
        snprintf(buf + len, n - len, "%s", unit);
}

void task_value_label(const struct task *t, int key, double v, int decimals, char *buf,
                      size_t n)
{
    char unit[32], num[32];
    unit_text(&t->keys[key], unit, sizeof unit);
    if (decimals >= 0)
        plot_format_fixed(num, sizeof num, v, decimals);
    else
        plot_format_input(num, sizeof num, v);
    snprintf(buf, n, "%s = %s%s", symbol_of(&t->keys[key]), num, unit);
}

void task_key_label(const struct task *t, int key, char *buf, size_t n)
{
    const struct key_spec *k = &t->keys[key];
    const char *unit = unit_of(k);
    if (*unit)
        snprintf(buf, n, "%s (%s)", symbol_of(k), unit);
    else
        snprintf(buf, n, "%s", symbol_of(k));
}

/* One "key = value" of a title at buf + *len. */
static void title_key(const struct task *t, const struct params *values, int k, int first,
                      char *buf, size_t n, size_t *len)
{
    char unit[32], num[256];
    unit_text(&t->keys[k], unit, sizeof unit);
    const struct param_value *v = &values->v[k];
    if (t->keys[k].kind == KEY_REAL && v->list) {
        sweep_text(&t->keys[k], v, num, sizeof num);
        unit[0] = 0;
    } else if (t->keys[k].kind == KEY_CHOICE) {
        task_key_choice(&t->keys[k], (int)v->x, num);
    } else {
        plot_format_input(num, sizeof num, v->x);
    }
    if (*len < n)
        *len += (size_t)snprintf(buf + *len, n - *len, "%s%s = %s%s",
                                 first ? "  \xE2\x80\x94  " : ", ", symbol_of(&t->keys[k]),
                                 num, unit);
}

/* Whether key k is one the short title leaves out: Earth's gravity and
 * level ground (g and h = 0) as the defaults give them, not written in the
 * scene and not swept. */
static int ambient_default(const struct task *t, const struct params *values, size_t k)
{
    const struct param_value *v = &values->v[k];
    const char *name = t->keys[k].name;
    if (v->line != 0 || v->list || t->keys[k].kind != KEY_REAL)
        return 0;
    return strcmp(name, "g") == 0 || (strcmp(name, "h") == 0 && v->x == 0);
}

static void title_of(const struct task *t, const struct params *values, int brief, char *buf,
                     size_t n)
{
    size_t len = (size_t)snprintf(buf, n, "Task %d: %s", t->number, t->title);
    int first = 1;
    for (size_t i = 0; t->title_keys && t->title_keys[i]; i++) {
        int k = task_key_index(t, t->title_keys[i]);
        if ((brief && ambient_default(t, values, (size_t)k)) || preset_hides(t, values, (size_t)k))
            continue;
        title_key(t, values, k, first, buf, n, &len);
        first = 0;
    }
    /* A swept key the title does not list. */
    for (size_t k = 0; k < t->nkeys; k++) {
        int listed = 0;
        for (size_t i = 0; t->title_keys && t->title_keys[i] && !listed; i++)
            listed = strcmp(t->title_keys[i], t->keys[k].name) == 0;
        if (!listed && t->keys[k].kind == KEY_REAL && values->v[k].list) {
            title_key(t, values, (int)k, first, buf, n, &len);
            first = 0;
        }
    }
}

void task_title(const struct task *t, const struct params *values, char *buf, size_t n)
{
    title_of(t, values, 0, buf, n);
}

void task_set_title_short(const struct task *t, const struct params *values, struct plot *p)
{
    char full[512], brief[512];
    title_of(t, values, 0, full, sizeof full);
    title_of(t, values, 1, brief, sizeof brief);
    free(p->title_short);
    p->title_short = NULL;
    if (p->title && strcmp(p->title, full) == 0 && strcmp(brief, full) != 0)
        p->title_short = mem_strdup(brief);
}

int task_build(const struct task *t, const struct params *values, const void *args,
               const char *title, struct plot *p, struct quantities *q, struct ap_err *err)
{
    void *results = mem_calloc(1, t->results_size ? t->results_size : 1);
    quantity_declare(q, t->quantities, t->nquantities);
    int rc = t->run(args, results, q, err);
    if (rc == 0 && quantity_check(q, err)) {
        char why[AP_ERR_MSG];
        snprintf(why, sizeof why, "%s", err->msg);
        rc = err_fail(err, "task %d '%s' %s (src/task/%02d_%s.c)", t->number, t->name, why,
                      t->number, t->name);
    }
    if (rc == 0) {
        char buf[512];
        if (title && *title)
            snprintf(buf, sizeof buf, "%s", title);
        else
            task_title(t, values, buf, sizeof buf);
        t->describe(args, results, buf, p);
        task_set_title_short(t, values, p);
    }
    if (t->release)
        t->release(results);
    free(results);
    return rc;
}
