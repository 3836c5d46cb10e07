/* Tasks: the one table of what apogee can compute and draw.
 *
 * A task is one `struct task` in its own file under src/task/: its number,
 * name and title, its scene keys (default, range, unit, help, and the field
 * of the task's typed argument struct each key fills), a check across keys,
 * `run`, which calls the model (src/model/, pure physics) and reports the
 * quantities it declares (docs/tasks.md), and `describe`, which turns the results into plot
 * content (src/figure/plot.h). The scene parser validates against the keys,
 * --help and docs/tasks.md's key and quantity tables are printed from them
 * (`apogee --keys`), and the task list is generated at build time from the
 * files in src/task/ (meson.build), so a new task is a model, one task
 * file, a scene and its docs.
 */
#ifndef AP_TASK_H
#define AP_TASK_H

#include <stddef.h>

#include "core/err.h"
#include "figure/plot.h"
#include "model/quantity.h"

#define TASK_MAX_KEYS 24

enum key_kind {
    KEY_REAL,   /* a finite real number; fills a double */
    KEY_INT,    /* a whole number; fills an int */
    KEY_LIST,   /* a comma-separated list of finite reals; fills a struct key_list */
    KEY_CHOICE, /* one word of `choices`; fills an int (or enum) with its index */
};

/* Range flags: by default min <= v <= max; these make a bound strict. */
#define KEY_MIN_OPEN 1u
#define KEY_MAX_OPEN 2u
/* Degrees in a scene, radians in the argument struct. */
#define KEY_ANGLE 4u
/* Chosen by the task unless the scene sets it: "auto" in help, NaN in the
 * argument struct when unset (a KEY_REAL only; def is unused). */
#define KEY_AUTO 8u

/* A KEY_LIST value in an argument struct; it points into the item's params. */
struct key_list {
    const double *v;
    size_t n;
};

/* Where a key's value goes in its task's argument struct: offset and size,
 * so the compiler checks the field exists and the table checks its type. */
#define TASK_FIELD(type, member) \
    .offset = offsetof(type, member), .size = sizeof(((type *)0)->member)

/* One scene key: name, kind, default, accepted range, unit, help, field,
 * and how a figure's title and axes write it. Entries use designated
 * initialisers (`.name = "u", ...`). */
struct key_spec {
    const char *name;
    enum key_kind kind;
    double def;           /* default; unused for lists */
    const char *def_list; /* default of a list key, as written in a scene */
    double min, max;
    unsigned flags;
    const char *unit;     /* SI unit as printed in help and errors, "" if none */
    const char *help;     /* one line for --help and docs/tasks.md */
    const char *choices;  /* KEY_CHOICE: the words, comma-separated; def is an index */
    size_t offset, size;  /* TASK_FIELD of the argument struct; unused outside tasks */
    const char *symbol;   /* UTF-8, as a title writes the key ("\xCE\xB8" for theta);
                           * NULL: its name */
    const char *unit_symbol; /* UTF-8, as a title writes the unit after a number
                              * ("\xC2\xB0", "m/s\xC2\xB2"); NULL: unit */
};

/* A key's value as written in the scene: a number, or a list of numbers.
 * A KEY_REAL key with a list is swept ("theta = 15, 30, 45" or "theta =
 * 10:80:5"): x is then its first value. */
struct param_value {
    double x;
    double *list; /* KEY_LIST, or a swept KEY_REAL: its values; owned */
    size_t n;
    double step;  /* a sweep written start:stop:step: the step; else 0 */
    int line;     /* scene line that set it; 0 when it is the default */
};

/* The values of one item, indexed like its task's keys[]. */
struct params {
    struct param_value v[TASK_MAX_KEYS];
};

/* The largest argument struct; the table check enforces it. */
#define TASK_ARGS_MAX 4096

struct task {
    int number;
    const char *name;  /* docs/tasks.md's short name, usable as `task = NAME` */
    const char *title; /* for the default figure title */
    const struct key_spec *keys;
    size_t nkeys;
    /* What run reports (summary.json's `quantities`, `apogee --keys`):
     * quantity_add refuses any other name, and task_build fails. */
    const struct quantity_spec *quantities;
    size_t nquantities;
    const char *const *title_keys; /* keys listed in the default title, NULL-ended */
    size_t args_size, results_size;
    /* Checks across keys, on filled arguments. On failure returns -1, fills
     * err (without file or line) and points *bad at the field to blame.
     * NULL when every key is independent. */
    int (*check)(const void *args, const void **bad, struct ap_err *err);
    /* Run the model into results (results_size zeroed bytes) and append
     * the task's quantities to q. Returns 0, or -1 with err. */
    int (*run)(const void *args, void *results, struct quantities *q, struct ap_err *err);
    /* The figure's content: panels, series, points, legend and notes. */
    void (*describe)(const void *args, const void *results, const char *title,
                     struct plot *p);
    /* Release what run allocated in results; NULL if nothing. */
    void (*release)(void *results);
    /* The samples its curves take (points, or steps of dt over the
     * predicted flights), for the work budget of an item over all its
     * sweep's combinations; *key gets the field to blame. NULL: the step
     * checks of `check` bound it. */
    double (*work)(const void *args, const void **key);
    /* A key that stands for others (task 9's `object` for m, A and cd):
     * preset_key's choice, when not its first ("none"), sets preset_keys
     * not given in the scene (task_preset), and the title shows it instead
     * of them. NULL: none. */
    const char *preset_key;
    const char *const *preset_keys;
    void (*preset)(const struct task *t, struct params *p);
};

/* The samples an item may take over all its curves and combinations,
 * counting a CSV's rows again: what INTEGRATE_BUDGET_STEPS is to one flight
 * (and, like it, smaller in a fuzzing build). */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define TASK_WORK_MAX 4e5
#else
#define TASK_WORK_MAX 8e6
#endif

/* All tasks, in number order (1, 2, ...); *n receives their count. */
const struct task *const *task_all(size_t *n);

/* The task numbered `number`, or NULL. */
const struct task *task_by_number(int number);

/* The task named `name` (e.g. "analytic"), or NULL. */
const struct task *task_by_name(const char *name);

/* Check the table: numbers 1..N in order, unique names, every key's field
 * inside the argument struct with the size of its kind, no two keys on one
 * field, defaults in range, title keys that exist, argument structs that
 * fit. Returns 0, or -1 with the first problem in err. */
int task_table_check(struct ap_err *err);

/* The per-task part of task_table_check: t's keys and title keys. */
int task_check_keys(const struct task *t, struct ap_err *err);

/* The rest of it: t declares quantities, each once, with a unit, a
 * meaning, a record's fields, and a `when` naming a key (and one of its
 * words) or another of its quantities. */
int task_check_quantities(const struct task *t, struct ap_err *err);

/* Index of key `name` in t->keys, or -1. */
int task_key_index(const struct task *t, const char *name);

/* The key whose field `field` points at inside args, or -1. */
int task_key_at(const struct task *t, const void *args, const void *field);

/* Fill p with t's defaults (lists are parsed from def_list). */
void task_defaults(const struct task *t, struct params *p);

/* The typed arguments from the values (angles to radians), in storage of
 * their own (so they take the types of the fields stored): free() them. */
void *task_fill(const struct task *t, const struct params *p);

/* Apply t's preset (if any) to p, before task_fill. */
void task_preset(const struct task *t, struct params *p);

/* Release the lists held by p. */
void task_params_free(struct params *p);

#define KEY_WORD_MAX 32

/* The i-th word of a choice key's list (e.g. "rk4") copied into buf, or NULL
 * when there is no such word. */
const char *task_key_choice(const struct key_spec *k, int i, char buf[KEY_WORD_MAX]);

/* The default figure title: "Task N: title — u = 10 m/s, θ = 42°, ..."
 * over t's title keys, a swept key's values as a range or list. */
void task_title(const struct task *t, const struct params *values, char *buf, size_t n);

/* p->title_short: p's default title without the inputs every task shares
 * at their defaults (g = 9.81 m/s² and h = 0 m, neither written in the
 * scene), for the layout to use when the full inputs need more lines;
 * NULL when p's title is the user's or has no such input. */
void task_set_title_short(const struct task *t, const struct params *values, struct plot *p);

/* "θ = 30°": key (an index) at value v (as written: degrees for angles),
 * with that many decimals (a list's shared ones), or -1 for plot_format's. */
void task_value_label(const struct task *t, int key, double v, int decimals, char *buf,
                      size_t n);

/* "θ (°)": key as an axis or colour bar labels it. */
void task_key_label(const struct task *t, int key, char *buf, size_t n);

/* Run t on args and describe the figure into p: the quantities go to q and
 * `title` (the scene's, or "" for "Task N: title — key = value, ...") heads
 * the figure. Returns 0, or -1 with err, also when run reported a quantity
 * t does not declare. */
int task_build(const struct task *t, const struct params *values, const void *args,
               const char *title, struct plot *p, struct quantities *q, struct ap_err *err);

#endif
