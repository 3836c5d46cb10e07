/* Reported quantities. */
#include "model/quantity.h"

#include <stdio.h>
#include <stdlib.h>

void quantities_add(struct quantities *q, const char *name, double value)
{
    struct quantity e;
    snprintf(e.name, sizeof e.name, "%s", name);
    e.value = value;
    ap_vec_push(&q->v, e);
}

void quantities_free(struct quantities *q)
{
    ap_vec_free(&q->v);
}
