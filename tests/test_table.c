/* The task table: its own checks, the typed arguments filled from scene
 * values, and every check's blame landing on a key of its task. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "task/common.h"
#include "task/task.h"

/* Set key `name` of t to v in p, if t has it; 1 when it does. */
static int set(const struct task *t, struct params *p, const char *name, double v)
{
    int k = task_key_index(t, name);
    if (k >= 0)
        p->v[k].x = v;
    return k >= 0;
}

/* Run t's check on p; the blamed key's name, "" when it passes, "?" when
 * the blame is no key. */
static const char *blamed(const struct task *t, const struct params *p)
{
    void *a = task_fill(t, p);
    const void *bad = NULL;
    struct ap_err e;
    const char *name = "";
    if (t->check && t->check(a, &bad, &e) != 0) {
        int k = task_key_at(t, a, bad);
        name = k >= 0 ? t->keys[k].name : "?";
    }
    free(a);
    return name;
}

static void check_blame(const struct task *t)
{
    struct params p;
    task_defaults(t, &p);
    CHECK(strcmp(blamed(t, &p), "") == 0, "task %s passes its check at its defaults", t->name);
    if (set(t, &p, "h", 0) && set(t, &p, "theta", 0))
        CHECK(strcmp(blamed(t, &p), "theta") == 0, "task %s: h = 0, theta = 0 blames theta, "
              "not %s", t->name, blamed(t, &p));
    task_params_free(&p);
    task_defaults(t, &p);
    if (t->check && set(t, &p, "g", 5e-324))
        CHECK(strcmp(blamed(t, &p), "g") == 0, "task %s: g = 5e-324 blames g, not %s", t->name,
              blamed(t, &p));
    task_params_free(&p);
    task_defaults(t, &p);
    if (set(t, &p, "dt", 1e-9))
        CHECK(strcmp(blamed(t, &p), "dt") == 0, "task %s: dt = 1e-9 blames dt, not %s",
              t->name, blamed(t, &p));
    task_params_free(&p);
    task_defaults(t, &p);
    if (task_key_index(t, "cd") >= 0 && set(t, &p, "m", 1e-300))
        CHECK(strcmp(blamed(t, &p), "m") == 0 || strcmp(blamed(t, &p), "cd") == 0,
              "task %s (drag): m = 1e-300 blames m or cd, not %s", t->name, blamed(t, &p));
    task_params_free(&p);
}

/* Every key's value reaches its field: reals (angles in radians), whole
 * numbers and choices as ints, lists by pointer. */
static void check_fill(const struct task *t)
{
    struct params p;
    task_defaults(t, &p);
    unsigned char *a = task_fill(t, &p);
    for (size_t i = 0; i < t->nkeys; i++) {
        const struct key_spec *k = &t->keys[i];
        const unsigned char *f = a + k->offset;
        if (k->kind == KEY_REAL) {
            double x;
            memcpy(&x, f, sizeof x);
            double want = (k->flags & KEY_ANGLE) ? k->def * M_PI / 180 : k->def;
            if (k->flags & KEY_AUTO)
                CHECK(isnan(x), "task %s key %s: auto unless set, NaN in its field", t->name,
                      k->name);
            else
                CHECK(check_close(x, want, 1e-15, 0), "task %s key %s: %g in its field, not %g",
                      t->name, k->name, x, want);
        } else if (k->kind == KEY_LIST) {
            struct key_list l;
            memcpy(&l, f, sizeof l);
            CHECK(l.v == p.v[i].list && l.n == p.v[i].n && l.n > 0, "task %s key %s: the list",
                  t->name, k->name);
        } else {
            int n;
            memcpy(&n, f, sizeof n);
            CHECK(n == (int)k->def, "task %s key %s: %d in its field, not %g", t->name, k->name,
                  n, k->def);
        }
        CHECK(k->kind != KEY_REAL || (k->flags & KEY_ANGLE) == (strcmp(k->unit, "deg") == 0 ?
                                                                 KEY_ANGLE : 0u),
              "task %s key %s: in degrees exactly when it is an angle", t->name, k->name);
    }
    free(a);
    task_params_free(&p);
}

struct bad_args {
    double x;
    int n;
};

/* task_check_keys refuses each kind of broken entry. */
static void check_refusals(void)
{
    static const struct key_spec ok = {.name = "x", .kind = KEY_REAL, .def = 1, .min = 0,
                                       .max = 2, .unit = "", .help = "",
                                       TASK_FIELD(struct bad_args, x)};
    static const char *const no_title[] = {"y", NULL};
    struct key_spec keys[2] = {ok, ok};
    struct task t = {.number = 1, .name = "bad", .title = "", .keys = keys, .nkeys = 1,
                     .args_size = sizeof(struct bad_args)};
    struct ap_err e;
    CHECK(task_check_keys(&t, &e) == 0, "a sound entry passes: %s", e.msg);
    keys[0].kind = KEY_INT; /* an int key on a double field */
    CHECK(task_check_keys(&t, &e) != 0, "a key of the wrong size is refused");
    keys[0] = ok;
    keys[0].offset = sizeof(struct bad_args); /* past the end */
    CHECK(task_check_keys(&t, &e) != 0, "a field outside the arguments is refused");
    keys[0] = ok;
    keys[0].def = 3;
    CHECK(task_check_keys(&t, &e) != 0, "a default out of range is refused");
    keys[0] = ok;
    keys[1].name = "y";
    t.nkeys = 2; /* two keys on one field */
    CHECK(task_check_keys(&t, &e) != 0, "two keys on one field are refused");
    keys[1] = (struct key_spec){.name = "x", .kind = KEY_INT, .def = 1, .min = 0, .max = 2,
                                .unit = "", .help = "", TASK_FIELD(struct bad_args, n)};
    CHECK(task_check_keys(&t, &e) != 0, "two keys of one name are refused");
    t.nkeys = 1;
    t.title_keys = no_title;
    CHECK(task_check_keys(&t, &e) != 0 && strstr(e.msg, "'y'"),
          "a title key that is no key is refused");
    t.title_keys = NULL;
    keys[0] = (struct key_spec){.name = "c", .kind = KEY_CHOICE, .def = 2, .unit = "",
                                .help = "", .choices = "a,b", TASK_FIELD(struct bad_args, n)};
    CHECK(task_check_keys(&t, &e) != 0, "a choice default past its words is refused");
}

int main(void)
{
    struct ap_err e;
    CHECK(task_table_check(&e) == 0, "the task table is sound: %s", e.msg);
    size_t n;
    const struct task *const *all = task_all(&n);
    CHECK(n >= 10, "at least the ten tasks: %zu", n);
    for (size_t i = 0; i < n; i++) {
        const struct task *t = all[i];
        CHECK(t->number == (int)i + 1, "task %s is number %zu", t->name, i + 1);
        CHECK(task_by_number(t->number) == t && task_by_name(t->name) == t,
              "task %s found by number and name", t->name);
        check_fill(t);
        check_blame(t);
        int mk = task_key_index(t, "method");
        if (mk >= 0) {
            char word[KEY_WORD_MAX];
            CHECK(strcmp(task_key_choice(&t->keys[mk], INTEGRATE_RK4, word),
                         task_method_name(INTEGRATE_RK4)) == 0 &&
                  strcmp(task_key_choice(&t->keys[mk], INTEGRATE_VERLET, word),
                         task_method_name(INTEGRATE_VERLET)) == 0,
                  "task %s: the method words are the enum's", t->name);
        }
    }
    CHECK(task_by_number(0) == NULL && task_by_number((int)n + 1) == NULL &&
          task_by_name("vacuum") == NULL, "no task outside the table");
    check_refusals();
    return check_report("table");
}
