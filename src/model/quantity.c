/* Reported quantities. */
#include "model/quantity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <string.h>

#include "core/err.h"
#include "core/mem.h"

static struct quantity *add(struct quantities *q, const char *name, enum quantity_kind kind)
{
    struct quantity e;
    memset(&e, 0, sizeof e);
    snprintf(e.name, sizeof e.name, "%s", name);
    e.kind = kind;
    e.error = NAN;
    vec_push(&q->v, e);
    return &q->v.v[q->v.n - 1];
}

void quantity_add(struct quantities *q, const char *name, double value)
{
    add(q, name, Q_NUMBER)->value = value;
}

void quantity_add_error(struct quantities *q, const char *name, double value, double error)
{
    struct quantity *e = add(q, name, Q_NUMBER);
    e->value = value;
    e->error = error;
}

void quantity_add_list(struct quantities *q, const char *name, const double *v, size_t n)
{
    struct quantity *e = add(q, name, Q_LIST);
    e->list = mem_malloc((n ? n : 1) * sizeof *v);
    if (n)
        memcpy(e->list, v, n * sizeof *v);
    e->n = n;
}

static struct quantity *find(struct quantities *q, const char *name)
{
    for (size_t i = 0; i < q->v.n; i++)
        if (strcmp(q->v.v[i].name, name) == 0)
            return &q->v.v[i];
    return NULL;
}

void quantity_add_records(struct quantities *q, const char *name)
{
    if (!find(q, name))
        add(q, name, Q_RECORDS);
}

struct quantity_record *quantity_add_record(struct quantities *q, const char *name)
{
    struct quantity *e = find(q, name);
    if (!e)
        e = add(q, name, Q_RECORDS);
    e->records = mem_realloc(e->records, (e->n + 1) * sizeof *e->records);
    struct quantity_record *r = &e->records[e->n++];
    memset(r, 0, sizeof *r);
    return r;
}

void quantity_record_set(struct quantity_record *r, const char *name, double value)
{
    if (r->n == QUANTITY_RECORD_MAX_FIELDS)
        return;
    snprintf(r->names[r->n], sizeof r->names[r->n], "%s", name);
    r->values[r->n++] = value;
}

void quantity_free(struct quantities *q)
{
    for (size_t i = 0; i < q->v.n; i++) {
        free(q->v.v[i].list);
        free(q->v.v[i].records);
    }
    vec_free(&q->v);
}
