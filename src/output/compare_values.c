/* --compare: an item's quantities and params against the baseline's,
 * number by number under the relative tolerance (compare_internal.h).
 */
#include "output/compare_internal.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "apogee_config.h"
#include "output/summary.h"
#include "png/pngwrite.h"

/* ---- quantities and params ---- */


static void note_at(struct vdiff *d, enum status s, const char *path)
{
    if (s == ST_CHANGED && d->s != ST_CHANGED)
        snprintf(d->at, sizeof d->at, "%s", path);
    else if (s == ST_WITHIN && d->s == ST_IDENTICAL)
        snprintf(d->at, sizeof d->at, "%s", path);
    d->s = worse(d->s, s);
}

/* Compare a (this run) with b (the baseline) under rtol, recursing into
 * arrays and records: a type, length or key that differs is a change. */
static void value_cmp(const cJSON *a, const cJSON *b, double rtol, const char *path,
                      struct vdiff *d)
{
    if (cJSON_IsNumber(a) && cJSON_IsNumber(b)) {
        double rel;
        enum status s = compare_num_cmp(a->valuedouble, b->valuedouble, rtol, &rel);
        if (s != ST_IDENTICAL)
            d->rel = fmax(d->rel, rel);
        note_at(d, s, path);
    } else if ((a->type & 0xff) != (b->type & 0xff)) {
        d->rel = INFINITY;
        note_at(d, ST_CHANGED, path);
    } else if (cJSON_IsString(a)) {
        note_at(d, strcmp(a->valuestring, b->valuestring) ? ST_CHANGED : ST_IDENTICAL, path);
    } else if (cJSON_IsArray(a)) {
        int n = cJSON_GetArraySize(a), m = cJSON_GetArraySize(b);
        const cJSON *x = a->child, *y = b->child;
        for (int i = 0; x && y; i++, x = x->next, y = y->next) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s[%d]", path, i);
            value_cmp(x, y, rtol, sub, d);
        }
        if (n != m) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s: %d values, the baseline's %d", path, n, m);
            d->rel = INFINITY;
            note_at(d, ST_CHANGED, sub);
        }
    } else if (cJSON_IsObject(a)) {
        const cJSON *x;
        cJSON_ArrayForEach(x, a) {
            char sub[sizeof d->at];
            snprintf(sub, sizeof sub, "%s.%s", path, x->string);
            const cJSON *y = cJSON_GetObjectItemCaseSensitive(b, x->string);
            if (y) {
                value_cmp(x, y, rtol, sub, d);
            } else {
                d->rel = INFINITY;
                note_at(d, ST_CHANGED, sub);
            }
        }
        cJSON_ArrayForEach(x, b)
            if (!cJSON_GetObjectItemCaseSensitive(a, x->string)) {
                char sub[sizeof d->at];
                snprintf(sub, sizeof sub, "%s.%s", path, x->string);
                d->rel = INFINITY;
                note_at(d, ST_CHANGED, sub);
            }
    }
    /* null, true, false: equal when their types are */
}

/* The object `key` of item entry e; an empty one when absent, and a note
 * (a change) when it is something else. */
const cJSON *compare_object_of(const cJSON *e, enum schema_key key, const cJSON *empty,
                              int *bad)
{
    const cJSON *o = schema_get(e, key);
    if (!o)
        return empty;
    if (!cJSON_IsObject(o)) {
        *bad = 1;
        return empty;
    }
    return o;
}


/* Every quantity (with rtol) or param (exactly: rtol 0) of the two
 * entries that differs, into list; the worst status, and the first
 * TABLE_NAMES names that differ (quantities with their relative
 * difference) into *names. */
enum status compare_values(const cJSON *a, const cJSON *b, double rtol, cJSON *list,
                                  int with_status, struct strbuf *names)
{
    enum status s = ST_IDENTICAL;
    int listed = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cJSON *x;
        cJSON_ArrayForEach(x, (pass ? b : a)) {
            const cJSON *y = cJSON_GetObjectItemCaseSensitive(pass ? a : b, x->string);
            if (pass && y)
                continue; /* compared in the first pass */
            const cJSON *nw = pass ? NULL : x, *bs = pass ? x : y;
            struct vdiff d = {ST_IDENTICAL, 0, ""};
            if (nw && bs) {
                value_cmp(nw, bs, rtol, x->string, &d);
            } else {
                d.s = ST_CHANGED;
                d.rel = INFINITY;
                snprintf(d.at, sizeof d.at, "%s: only in %s", x->string,
                         nw ? "this run" : "the baseline");
            }
            if (d.s == ST_IDENTICAL)
                continue;
            s = worse(s, d.s);
            cJSON *o = cJSON_CreateObject();
            schema_put_string(o, SK_NAME, x->string);
            if (with_status)
                schema_put_string(o, SK_STATUS, compare_status_name(d.s));
            if (bs)
                schema_put(o, SK_BASE, compare_json_copy(bs));
            if (nw)
                schema_put(o, SK_NEW, compare_json_copy(nw));
            if (with_status) {
                schema_put(o, SK_REL, schema_number(d.rel));
                schema_put_string(o, SK_AT, d.at);
            }
            cJSON_AddItemToArray(list, o);
            if (listed++ < TABLE_NAMES) {
                strbuf_printf(names, "%s%.40s", names->n ? ", " : "", x->string);
                if (with_status && isfinite(d.rel))
                    strbuf_printf(names, " (rel %.2g)", d.rel);
            }
        }
    }
    if (listed > TABLE_NAMES)
        strbuf_printf(names, " and %d more", listed - TABLE_NAMES);
    return s;
}

