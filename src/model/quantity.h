/* Quantities: the numbers a task reports, by the names of TASKS.md. */
#ifndef AP_QUANTITY_H
#define AP_QUANTITY_H

#include "core/vec.h"

#define QUANTITY_NAME_MAX 32

/* A named number in SI units (angles in degrees), unrounded. */
struct quantity {
    char name[QUANTITY_NAME_MAX];
    double value;
};

struct quantities {
    AP_VEC(struct quantity) v;
};

/* Append name = value. */
void quantities_add(struct quantities *q, const char *name, double value);

/* Release the list. */
void quantities_free(struct quantities *q);

#endif
