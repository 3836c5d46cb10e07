/* Quantities: the numbers a task reports, by the names of docs/tasks.md. */
#ifndef AP_QUANTITY_H
#define AP_QUANTITY_H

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
};

/* Append name = value. */
void quantity_add(struct quantities *q, const char *name, double value);

/* Append name = value with its estimated absolute error (an integrated
 * quantity: summary.json's `error`). */
void quantity_add_error(struct quantities *q, const char *name, double value, double error);

/* Append name = [v[0], ..., v[n-1]]. */
void quantity_add_list(struct quantities *q, const char *name, const double *v, size_t n);

/* Make sure a (possibly empty) list of records called name exists. */
void quantity_add_records(struct quantities *q, const char *name);

/* Append a record to the list called name (created if needed). */
struct quantity_record *quantity_add_record(struct quantities *q, const char *name);

/* Set a field of a record. */
void quantity_record_set(struct quantity_record *r, const char *name, double value);

/* Release the list. */
void quantity_free(struct quantities *q);

#endif
