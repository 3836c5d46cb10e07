/* Reported quantities, held to their task's declarations: an add of a name
 * the task did not declare is refused and remembered, for task_build to
 * return as an error (see quantity.h). */
#include "model/quantity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

void quantity_declare(struct quantities *q, const struct quantity_spec *decl, size_t n)
{
    q->decl = decl;
    q->ndecl = n;
}

const struct quantity_spec *quantity_spec_find(const struct quantity_spec *decl, size_t n,
                                               const char *name)
{
    for (size_t i = 0; decl && i < n; i++)
        if (strcmp(decl[i].name, name) == 0)
            return &decl[i];
    return NULL;
}

static const char *const kind_words[] = {"a number", "a list", "a list of records"};

/* Whether name of this kind is declared; else the refusal is noted. */
static int accepted(struct quantities *q, const char *name, enum quantity_kind kind)
{
    const struct quantity_spec *s = quantity_spec_find(q->decl, q->ndecl, name);
    if (s && s->kind == kind)
        return 1;
    if (!q->refused[0])
        snprintf(q->refused, sizeof q->refused, "'%.*s' (%s) %s", QUANTITY_NAME_MAX, name,
                 kind_words[kind], s ? "is declared of another kind" : "is not declared");
    return 0;
}

static struct quantity *add(struct quantities *q, const char *name, enum quantity_kind kind)
{
    if (!accepted(q, name, kind))
        return NULL;
    struct quantity e;
    memset(&e, 0, sizeof e);
    snprintf(e.name, sizeof e.name, "%s", name);
    e.kind = kind;
    e.error = NAN;
    vec_push(&q->v, e);
    return &q->v.v[q->v.n - 1];
}

int quantity_add(struct quantities *q, const char *name, double value)
{
    return quantity_add_error(q, name, value, NAN);
}

int quantity_add_error(struct quantities *q, const char *name, double value, double error)
{
    struct quantity *e = add(q, name, Q_NUMBER);
    if (!e)
        return -1;
    e->value = value;
    e->error = error;
    return 0;
}

int quantity_add_list(struct quantities *q, const char *name, const double *v, size_t n)
{
    struct quantity *e = add(q, name, Q_LIST);
    if (!e)
        return -1;
    e->list = mem_malloc((n ? n : 1) * sizeof *v);
    if (n)
        memcpy(e->list, v, n * sizeof *v);
    e->n = n;
    return 0;
}

const struct quantity *quantity_find(const struct quantities *q, const char *name)
{
    for (size_t i = 0; i < q->v.n; i++)
        if (strcmp(q->v.v[i].name, name) == 0)
            return &q->v.v[i];
    return NULL;
}

static struct quantity *records_of(struct quantities *q, const char *name)
{
    for (size_t i = 0; i < q->v.n; i++)
        if (strcmp(q->v.v[i].name, name) == 0 && q->v.v[i].kind == Q_RECORDS)
            return &q->v.v[i];
    return add(q, name, Q_RECORDS);
}

int quantity_add_records(struct quantities *q, const char *name)
{
    return records_of(q, name) ? 0 : -1;
}

struct quantity_record *quantity_add_record(struct quantities *q, const char *name)
{
    struct quantity *e = records_of(q, name);
    if (!e)
        return NULL;
    e->records = mem_realloc(e->records, (e->n + 1) * sizeof *e->records);
    struct quantity_record *r = &e->records[e->n++];
    memset(r, 0, sizeof *r);
    return r;
}

void quantity_record_set(struct quantity_record *r, const char *name, double value)
{
    if (!r || r->n == QUANTITY_RECORD_MAX_FIELDS)
        return;
    snprintf(r->names[r->n], sizeof r->names[r->n], "%s", name);
    r->values[r->n++] = value;
}

/* Whether word is one of the comma-separated list's. */
static int listed(const char *list, const char *word)
{
    size_t len = strlen(word);
    for (const char *c = list; c && *c;) {
        size_t n = strcspn(c, ",");
        if (n == len && strncmp(c, word, n) == 0)
            return 1;
        c += n + (c[n] == ',');
    }
    return 0;
}

int quantity_check(const struct quantities *q, struct ap_err *err)
{
    if (q->refused[0])
        return err_fail(err, "reported quantity %s by the task's table entry", q->refused);
    for (size_t i = 0; i < q->v.n; i++) {
        const struct quantity *e = &q->v.v[i];
        const struct quantity_spec *s = quantity_spec_find(q->decl, q->ndecl, e->name);
        for (size_t k = 0; e->kind == Q_RECORDS && k < e->n; k++)
            for (int f = 0; f < e->records[k].n; f++)
                if (!s || !listed(s->fields, e->records[k].names[f]))
                    return err_fail(err, "reported quantity '%s' has a field '%s' its table "
                                    "entry does not declare", e->name,
                                    e->records[k].names[f]);
    }
    return 0;
}

void quantity_free(struct quantities *q)
{
    for (size_t i = 0; i < q->v.n; i++) {
        free(q->v.v[i].list);
        free(q->v.v[i].records);
    }
    vec_free(&q->v);
    q->refused[0] = 0;
}
