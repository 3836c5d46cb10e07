/* The physics models: registry of tasks and their keys.
 *
 * A model is pure C: it takes numbers and returns numbers, and includes no
 * GL, PNG or file header, so every formula is tested with no display. This
 * header is the registry the scene parser validates against: each task's
 * name, its keys with defaults and ranges, and a check across keys.
 */
#ifndef AP_MODEL_H
#define AP_MODEL_H

#include <stddef.h>

#include "core/err.h"

#define MODEL_MAX_KEYS 16

enum key_kind {
    KEY_REAL, /* a finite real number */
    KEY_INT,  /* a whole number */
    KEY_LIST, /* a comma-separated list of finite reals */
    KEY_CHOICE, /* one word of `choices`; the value is its index */
};

/* Range flags: by default min <= v <= max; these make a bound strict. */
#define KEY_MIN_OPEN 1u
#define KEY_MAX_OPEN 2u

/* One scene key of a task: name, kind, default, accepted range, unit. */
struct key_spec {
    const char *name;
    enum key_kind kind;
    double def;           /* default; unused for lists */
    const char *def_list; /* default of a list key, as written in a scene */
    double min, max;
    unsigned flags;
    const char *unit;     /* SI unit as printed in help and errors, "" if none */
    const char *help;     /* one line for --help and the README */
    const char *choices;  /* KEY_CHOICE: the words, comma-separated; def is an index */
};

/* A key's value after parsing: a number, or a list of numbers. */
struct param_value {
    double x;
    double *list; /* KEY_LIST only; owned */
    size_t n;
    int line;     /* scene line that set it; 0 when it is the default */
};

/* The parameters of one item, indexed like the model's keys[]. */
struct params {
    struct param_value v[MODEL_MAX_KEYS];
};

/* A task: its number, short name (TASKS.md), title and keys. */
struct model_desc {
    int task;
    const char *name;
    const char *title;
    const struct key_spec *keys;
    size_t nkeys;
    /* Checks that need several keys at once. On failure returns -1, fills
     * err (without file or line) and sets *key to the index of the key to
     * blame. NULL when every key is independent. */
    int (*check)(const struct model_desc *m, const struct params *p, size_t *key,
                 struct ap_err *err);
};

/* The model with task number `task` (1..9), or NULL. */
const struct model_desc *model_by_task(int task);

/* The model named `name` (e.g. "analytic"), or NULL. */
const struct model_desc *model_by_name(const char *name);

/* All registered models, in task order; *n receives the count. */
const struct model_desc *const *model_all(size_t *n);

/* Index of key `name` in m->keys, or -1. */
int model_key_index(const struct model_desc *m, const char *name);

/* Fill p with m's defaults (lists are parsed from def_list). */
void model_defaults(const struct model_desc *m, struct params *p);

/* Release the lists held by p. */
void params_free(struct params *p);

/* Deep copy of src into dst. */
void params_copy(struct params *dst, const struct params *src);

#define KEY_WORD_MAX 32

/* The i-th word of a choice key's list (e.g. "rk4") copied into buf, or NULL
 * when there is no such word. */
const char *key_choice(const struct key_spec *k, int i, char buf[KEY_WORD_MAX]);

/* Value of key `name` in p under model m; the key must exist. */
double params_get(const struct model_desc *m, const struct params *p, const char *name);

#endif
