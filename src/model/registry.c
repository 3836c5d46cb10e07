/* The task registry: each task's keys, defaults and ranges.
 *
 * This table is what the scene parser validates every key against, what
 * --help lists, and what summary.json reports as `params`. A new task is a
 * model file, an entry here and a figure recipe.
 */
#include "model/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/ballistic.h"
#include "model/simple.h"

#define KEY_U(d)     {"u", KEY_REAL, d, NULL, 0, 1e6, KEY_MIN_OPEN, "m/s", "launch speed"}
#define KEY_THETA(d) {"theta", KEY_REAL, d, NULL, -90, 90, KEY_MIN_OPEN | KEY_MAX_OPEN, \
                      "deg", "launch angle above the horizontal"}
#define KEY_H(d)     {"h", KEY_REAL, d, NULL, 0, 1e7, 0, "m", "launch height"}
#define KEY_G        {"g", KEY_REAL, 9.81, NULL, 0, 1e4, KEY_MIN_OPEN, "m/s^2", \
                      "gravitational acceleration"}

static struct launch launch_of(const struct model_desc *m, const struct params *p)
{
    struct launch l = {
        .u = params_get(m, p, "u"),
        .theta = deg2rad(params_get(m, p, "theta")),
        .h = params_get(m, p, "h"),
        .g = params_get(m, p, "g"),
    };
    return l;
}

/* With h = 0 a launch at or below the horizontal lands at once: no figure. */
static int check_takes_off(const struct model_desc *m, const struct params *p, size_t *key,
                           struct ap_err *err)
{
    if (params_get(m, p, "h") == 0 && params_get(m, p, "theta") <= 0) {
        *key = (size_t)model_key_index(m, "theta");
        return ap_fail(err, "with h = 0 the ball must be launched upwards (theta > 0); "
                            "it lands the moment it leaves otherwise");
    }
    return 0;
}

static const struct key_spec simple_keys[] = {
    KEY_U(20), KEY_THETA(45), KEY_H(2), KEY_G,
    {"dt", KEY_REAL, 0.02, NULL, 0, 1e3, KEY_MIN_OPEN, "s", "time step of the fixed-step model"},
};

static const struct model_desc simple_desc;

static int simple_check(const struct params *p, size_t *key, struct ap_err *err)
{
    const struct model_desc *m = &simple_desc;
    if (check_takes_off(m, p, key, err))
        return -1;
    struct simple_params sp = {launch_of(m, p), params_get(m, p, "dt")};
    double steps = simple_step_count(&sp);
    if (!(steps <= SIMPLE_MAX_STEPS)) {
        *key = (size_t)model_key_index(m, "dt");
        return ap_fail(err, "dt is too small for a %.3g s flight: %.0f steps, at most %u",
                       ballistic_flight_time(&sp.launch), steps, SIMPLE_MAX_STEPS);
    }
    return 0;
}

static const struct model_desc simple_desc = {
    1, "simple", "fixed-step model", simple_keys, sizeof simple_keys / sizeof *simple_keys,
    simple_check,
};

static const struct key_spec analytic_keys[] = {
    KEY_U(10), KEY_THETA(42), KEY_H(1), KEY_G,
    {"points", KEY_INT, 2000, NULL, 2, 1e6, 0, "", "samples of the equally spaced x array"},
};

static const struct model_desc analytic_desc;

static int analytic_check(const struct params *p, size_t *key, struct ap_err *err)
{
    return check_takes_off(&analytic_desc, p, key, err);
}

static const struct model_desc analytic_desc = {
    2, "analytic", "exact trajectory and apogee", analytic_keys,
    sizeof analytic_keys / sizeof *analytic_keys, analytic_check,
};

static const struct model_desc *const models[] = {&simple_desc, &analytic_desc};

const struct model_desc *const *model_all(size_t *n)
{
    *n = sizeof models / sizeof *models;
    return models;
}

const struct model_desc *model_by_task(int task)
{
    for (size_t i = 0; i < sizeof models / sizeof *models; i++)
        if (models[i]->task == task)
            return models[i];
    return NULL;
}

const struct model_desc *model_by_name(const char *name)
{
    for (size_t i = 0; i < sizeof models / sizeof *models; i++)
        if (strcmp(models[i]->name, name) == 0)
            return models[i];
    return NULL;
}

int model_key_index(const struct model_desc *m, const char *name)
{
    for (size_t i = 0; i < m->nkeys; i++)
        if (strcmp(m->keys[i].name, name) == 0)
            return (int)i;
    return -1;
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
    v->list = ap_malloc(cap * sizeof *v->list);
    char *end;
    for (const char *c = s; *c;) {
        v->list[v->n++] = strtod(c, &end);
        c = *end == ',' ? end + 1 : end + strlen(end);
    }
}

void model_defaults(const struct model_desc *m, struct params *p)
{
    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < m->nkeys; i++) {
        p->v[i].x = m->keys[i].def;
        if (m->keys[i].kind == KEY_LIST)
            parse_default_list(m->keys[i].def_list, &p->v[i]);
    }
}

void params_free(struct params *p)
{
    for (size_t i = 0; i < MODEL_MAX_KEYS; i++) {
        free(p->v[i].list);
        p->v[i].list = NULL;
        p->v[i].n = 0;
    }
}

void params_copy(struct params *dst, const struct params *src)
{
    *dst = *src;
    for (size_t i = 0; i < MODEL_MAX_KEYS; i++) {
        if (!src->v[i].list)
            continue;
        size_t bytes = src->v[i].n * sizeof *src->v[i].list;
        dst->v[i].list = memcpy(ap_malloc(bytes), src->v[i].list, bytes);
    }
}

double params_get(const struct model_desc *m, const struct params *p, const char *name)
{
    int i = model_key_index(m, name);
    return i < 0 ? NAN : p->v[i].x;
}
