/* Every task reports what its table entry declares, and only that: each
 * task runs through task_build at its defaults, at every word of each of
 * its choice keys and at a few inputs that turn a condition off, and each
 * run's quantities are held to the declarations (an undeclared name fails
 * task_build; a declared one must be there exactly when its `when` holds,
 * of its kind, a record with exactly its fields, in a unit of the set
 * docs/tasks.md uses). quantity_add's refusals and task_check_quantities'
 * are checked on entries made broken on purpose. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figure/plot.h"
#include "model/quantity.h"
#include "task/task.h"

/* The units a reported number or list may have (SI, angles in degrees). */
static int unit_known(const char *u)
{
    static const char *const units[] = {"", "s", "m", "m/s", "deg", "J", "1/m"};
    for (size_t i = 0; i < sizeof units / sizeof *units; i++)
        if (strcmp(u, units[i]) == 0)
            return 1;
    return 0;
}

/* Whether q's `when` holds for the run with values p and quantities got. */
static int when_holds(const struct task *t, const struct quantity_spec *q,
                      const struct params *p, const struct quantities *got)
{
    char name[32], value[32], word[KEY_WORD_MAX];
    if (!q->when)
        return 1;
    if (sscanf(q->when, "%31[A-Za-z0-9_] = %31s", name, value) != 2)
        return 0;
    int k = task_key_index(t, name);
    if (k >= 0) {
        if (t->keys[k].kind == KEY_CHOICE)
            return task_key_choice(&t->keys[k], (int)p->v[k].x, word) &&
                   strcmp(word, value) == 0;
        return p->v[k].x == atof(value);
    }
    const struct quantity *e = quantity_find(got, name);
    return e && e->kind == Q_NUMBER && e->value == atof(value);
}

/* Whether record r has exactly the comma-separated fields. */
static int record_fields_are(const struct quantity_record *r, const char *fields)
{
    int n = 0;
    for (const char *c = fields; *c; n++) {
        size_t len = strcspn(c, ",");
        int found = 0;
        for (int f = 0; f < r->n; f++)
            found |= strlen(r->names[f]) == len && strncmp(r->names[f], c, len) == 0;
        if (!found)
            return 0;
        c += len + (c[len] == ',');
    }
    return n == r->n;
}

/* Run t at values p (preset applied) and hold its quantities to its
 * declarations; seen[i] counts the runs that reported declaration i. */
static void run_one(const struct task *t, struct params *p, const char *what, int *seen)
{
    task_preset(t, p);
    void *args = task_fill(t, p);
    const void *bad = NULL;
    struct ap_err err;
    if (t->check && t->check(args, &bad, &err)) {
        CHECK(0, "task %s (%s): its check refuses the inputs: %s", t->name, what, err.msg);
        free(args);
        return;
    }
    struct plot plot;
    struct quantities q;
    memset(&q, 0, sizeof q);
    memset(&plot, 0, sizeof plot);
    int rc = task_build(t, p, args, "", &plot, &q, &err);
    CHECK(rc == 0, "task %s (%s): task_build: %s", t->name, what, err.msg);
    if (rc == 0) {
        for (size_t i = 0; i < q.v.n; i++)
            CHECK(quantity_spec_find(t->quantities, t->nquantities, q.v.v[i].name),
                  "task %s (%s) reports %s undeclared", t->name, what, q.v.v[i].name);
        for (size_t i = 0; i < t->nquantities; i++) {
            const struct quantity_spec *s = &t->quantities[i];
            const struct quantity *e = quantity_find(&q, s->name);
            int want = when_holds(t, s, p, &q);
            CHECK(!e == !want, "task %s (%s): %s is %s though its when (%s) %s", t->name,
                  what, s->name, e ? "reported" : "missing", s->when ? s->when : "always",
                  want ? "holds" : "does not hold");
            if (!e)
                continue;
            seen[i]++;
            CHECK(e->kind == s->kind, "task %s: %s of another kind", t->name, s->name);
            for (size_t r = 0; e->kind == Q_RECORDS && r < e->n; r++)
                CHECK(record_fields_are(&e->records[r], s->fields),
                      "task %s (%s): a record of %s lacks or adds to its fields %s", t->name,
                      what, s->name, s->fields);
        }
    }
    plot_free(&plot);
    quantity_free(&q);
    free(args);
}

/* Inputs that turn a condition off: a target out of reach, an orbit. */
static const struct {
    int task;
    const char *key[3];
    double v[3];
} CASES[] = {
    {3, {"u", NULL, NULL}, {50, 0, 0}},
    {5, {"u", NULL, NULL}, {50, 0, 0}},
    {11, {"u", "theta", "h"}, {7900, 0, 1000}},
};

static void check_task(const struct task *t)
{
    int seen[64] = {0};
    CHECK(t->nquantities > 0 && t->nquantities <= 64, "task %s declares 1 to 64 quantities",
          t->name);
    for (size_t i = 0; i < t->nquantities; i++) {
        const struct quantity_spec *s = &t->quantities[i];
        CHECK(s->kind == Q_RECORDS ? *s->unit != 0 : unit_known(s->unit),
              "task %s: quantity %s has the unit '%s', not one of docs/tasks.md's", t->name,
              s->name, s->unit);
    }
    struct params p;
    task_defaults(t, &p);
    run_one(t, &p, "defaults", seen);
    task_params_free(&p);
    for (size_t k = 0; k < t->nkeys; k++) {
        char word[KEY_WORD_MAX];
        for (int w = 0; t->keys[k].kind == KEY_CHOICE && task_key_choice(&t->keys[k], w, word);
             w++) {
            char what[96];
            snprintf(what, sizeof what, "%s = %s", t->keys[k].name, word);
            task_defaults(t, &p);
            p.v[k].x = w;
            p.v[k].line = 1;
            run_one(t, &p, what, seen);
            task_params_free(&p);
        }
    }
    for (size_t c = 0; c < sizeof CASES / sizeof *CASES; c++) {
        if (CASES[c].task != t->number)
            continue;
        task_defaults(t, &p);
        for (int i = 0; i < 3 && CASES[c].key[i]; i++) {
            int k = task_key_index(t, CASES[c].key[i]);
            CHECK(k >= 0, "task %s has a key %s", t->name, CASES[c].key[i]);
            if (k >= 0)
                p.v[k].x = CASES[c].v[i], p.v[k].line = 1;
        }
        run_one(t, &p, "a condition off", seen);
        task_params_free(&p);
    }
    for (size_t i = 0; i < t->nquantities; i++)
        CHECK(seen[i] > 0, "task %s never reports its declared %s", t->name,
              t->quantities[i].name);
}

/* quantity_add and its kin refuse what is not declared. */
static void check_refusals(void)
{
    static const struct quantity_spec decl[] = {
        {.name = "a", .kind = Q_NUMBER, .unit = "m", .meaning = "a"},
        {.name = "l", .kind = Q_LIST, .unit = "s", .meaning = "l"},
        {.name = "r", .kind = Q_RECORDS, .unit = "s", .meaning = "r", .fields = "t,x"},
    };
    struct quantities q;
    struct ap_err e;
    double v[2] = {1, 2};
    memset(&q, 0, sizeof q);
    CHECK(quantity_add(&q, "a", 1) == -1, "nothing is accepted before quantity_declare");
    quantity_free(&q);
    quantity_declare(&q, decl, 3);
    CHECK(quantity_add(&q, "a", 1) == 0 && quantity_add_list(&q, "l", v, 2) == 0,
          "declared names are accepted");
    struct quantity_record *r = quantity_add_record(&q, "r");
    CHECK(r != NULL, "a declared record list is accepted");
    quantity_record_set(r, "t", 0);
    quantity_record_set(r, "x", 1);
    CHECK(quantity_check(&q, &e) == 0, "a sound report passes: %s", e.msg);
    quantity_record_set(r, "y", 2);
    CHECK(quantity_check(&q, &e) != 0 && strstr(e.msg, "'y'"), "an undeclared field fails");
    quantity_free(&q);
    quantity_declare(&q, decl, 3);
    CHECK(quantity_add(&q, "b", 1) == -1 && q.v.n == 0, "an undeclared name is refused");
    CHECK(quantity_check(&q, &e) != 0 && strstr(e.msg, "'b'"), "and fails the check: %s",
          e.msg);
    quantity_free(&q);
    quantity_declare(&q, decl, 3);
    CHECK(quantity_add(&q, "l", 1) == -1 && quantity_add_list(&q, "a", v, 2) == -1 &&
              quantity_add_record(&q, "a") == NULL && quantity_add_records(&q, "l") == -1,
          "a declared name of another kind is refused");
    CHECK(quantity_check(&q, &e) != 0, "and fails the check");
    quantity_free(&q);

    /* task_check_quantities on a copy of task 1 with broken declarations. */
    const struct task *t1 = task_by_number(1);
    struct task t = *t1;
    struct quantity_spec bad[2] = {decl[0], decl[0]};
    t.quantities = NULL;
    t.nquantities = 0;
    CHECK(task_check_quantities(&t, &e) != 0, "a task without quantities is refused");
    t.quantities = bad;
    t.nquantities = 2;
    CHECK(task_check_quantities(&t, &e) != 0, "a quantity declared twice is refused");
    t.nquantities = 1;
    CHECK(task_check_quantities(&t, &e) == 0, "one sound declaration passes: %s", e.msg);
    bad[0].when = "energy = maybe";
    CHECK(task_check_quantities(&t, &e) != 0, "a when of no word of its key is refused");
    bad[0].when = "nothing = 1";
    CHECK(task_check_quantities(&t, &e) != 0, "a when naming nothing is refused");
    bad[0].when = "energy = on";
    CHECK(task_check_quantities(&t, &e) == 0, "a when on a key's word passes: %s", e.msg);
    bad[0].when = NULL;
    bad[0].meaning = "";
    CHECK(task_check_quantities(&t, &e) != 0, "a quantity without a meaning is refused");
    bad[0] = decl[2];
    bad[0].fields = NULL;
    CHECK(task_check_quantities(&t, &e) != 0, "records without fields are refused");
}

int main(void)
{
    size_t n;
    const struct task *const *all = task_all(&n);
    for (size_t i = 0; i < n; i++)
        check_task(all[i]);
    check_refusals();
    return check_report("task-quantities");
}
