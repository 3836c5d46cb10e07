/* Quantities: the numbers a task reports, by the names its table entry
 * declares (src/task/, docs/tasks.md). A name is accepted only when the
 * running task declared it, so a quantity that summary.json writes is one
 * `apogee --keys` documents: a typo or an undeclared report is a
 * programming error that task_build returns and the tests catch. */
#ifndef AP_QUANTITY_H
#define AP_QUANTITY_H

#include <stddef.h>

#include "core/err.h"
#include "core/vec.h"

#define QUANTITY_NAME_MAX 32

#define QUANTITY_RECORD_MAX_FIELDS 12

/* One record of a list of records (task 7's extrema, say). */
struct quantity_record {
    char names[QUANTITY_RECORD_MAX_FIELDS][QUANTITY_NAME_MAX];
    double values[QUANTITY_RECORD_MAX_FIELDS];
    int n;
};

enum quantity_kind { Q_NUMBER, Q_LIST, Q_RECORDS };

/* One quantity a task declares it reports: what quantity_add accepts, and
 * what `apogee --keys` prints. */
struct quantity_spec {
    const char *name;
    enum quantity_kind kind;
    const char *unit;    /* SI as --keys prints it ("m", "s", "deg", "J"; "" for a
                          * pure number); a list of records: its fields' units */
    const char *meaning; /* one line for --keys and docs/tasks.md */
    const char *fields;  /* Q_RECORDS: its records' field names, comma-separated */
    /* NULL: reported by every run. Else "NAME = VALUE": only when the
     * scene key NAME has the value VALUE (a choice key's word) or the
     * task's quantity NAME is VALUE; the tests hold the task to it. */
    const char *when;
};

/* A named number, list of numbers or list of records, in SI units (angles in
 * degrees), unrounded. */
struct quantity {
    char name[QUANTITY_NAME_MAX];
    enum quantity_kind kind;
    double value;
    double error; /* estimated absolute error of an integrated number; NaN: none */
    double *list;
    struct quantity_record *records;
    size_t n; /* list or records length */
};

struct quantities {
    AP_VEC(struct quantity) v;
    /* The names accepted (quantity_declare); none when NULL. */
    const struct quantity_spec *decl;
    size_t ndecl;
    /* The first name refused, with why; "" when none was. */
    char refused[QUANTITY_NAME_MAX + 64];
};

/* Accept the n quantities of decl (a task's declarations) into q from now on. */
void quantity_declare(struct quantities *q, const struct quantity_spec *decl, size_t n);

/* The declaration called name among decl's n, or NULL. */
const struct quantity_spec *quantity_spec_find(const struct quantity_spec *decl, size_t n,
                                               const char *name);

/* The quantity called name in q, or NULL. */
const struct quantity *quantity_find(const struct quantities *q, const char *name);

/* The adds below return 0, or -1 when q's declarations have no such name
 * of that kind: then nothing is added and q->refused says why. */

/* Append name = value. */
int quantity_add(struct quantities *q, const char *name, double value);

/* Append name = value with its estimated absolute error (an integrated
 * quantity: summary.json's `error`). */
int quantity_add_error(struct quantities *q, const char *name, double value, double error);

/* Append name = [v[0], ..., v[n-1]]. */
int quantity_add_list(struct quantities *q, const char *name, const double *v, size_t n);

/* Make sure a (possibly empty) list of records called name exists. */
int quantity_add_records(struct quantities *q, const char *name);

/* Append a record to the list called name (created if needed); NULL when
 * refused. */
struct quantity_record *quantity_add_record(struct quantities *q, const char *name);

/* Set a field of a record (quantity_check holds it to the declared fields). */
void quantity_record_set(struct quantity_record *r, const char *name, double value);

/* 0 when every add was accepted and every record's fields are declared;
 * else -1 with the first problem in err. */
int quantity_check(const struct quantities *q, struct ap_err *err);

/* Release the list (the declarations are not q's). */
void quantity_free(struct quantities *q);

#endif
