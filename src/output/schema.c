/* The summary.json and compare.json member names and words, and the typed
 * helpers over cJSON that write and read them (schema.h). */
#include "output/schema.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const keys[SK_COUNT] = {
#define SCHEMA_NAME_(id, name) name,
    SCHEMA_KEYS(SCHEMA_NAME_)
#undef SCHEMA_NAME_
};

static const char *const words[SW_COUNT] = {
#define SCHEMA_NAME_(id, name) name,
    SCHEMA_WORDS(SCHEMA_NAME_)
#undef SCHEMA_NAME_
};

const char *schema_key(enum schema_key k)
{
    return keys[k];
}

const char *schema_word(enum schema_word w)
{
    return words[w];
}

int schema_is_word(const char *s, enum schema_word w)
{
    return s && strcmp(s, words[w]) == 0;
}

/* ---- writing ---- */

cJSON *schema_number(double v)
{
    if (!isfinite(v))
        return cJSON_CreateNull();
    char buf[40];
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return cJSON_CreateRaw(buf);
}

cJSON *schema_numbers(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < n; i++)
        cJSON_AddItemToArray(a, schema_number(v[i]));
    return a;
}

void schema_put(cJSON *o, enum schema_key k, cJSON *item)
{
    cJSON_AddItemToObject(o, keys[k], item);
}

void schema_put_number(cJSON *o, enum schema_key k, double v)
{
    schema_put(o, k, schema_number(v));
}

void schema_put_count(cJSON *o, enum schema_key k, double v)
{
    cJSON_AddNumberToObject(o, keys[k], v);
}

cJSON *schema_put_string(cJSON *o, enum schema_key k, const char *s)
{
    return cJSON_AddStringToObject(o, keys[k], s);
}

void schema_put_word(cJSON *o, enum schema_key k, enum schema_word w)
{
    cJSON_AddStringToObject(o, keys[k], words[w]);
}

void schema_put_bool(cJSON *o, enum schema_key k, int b)
{
    cJSON_AddBoolToObject(o, keys[k], b);
}

void schema_put_numbers(cJSON *o, enum schema_key k, const double *v, int n)
{
    schema_put(o, k, schema_numbers(v, n));
}

void schema_put_ints(cJSON *o, enum schema_key k, const int *v, int n)
{
    schema_put(o, k, cJSON_CreateIntArray(v, n));
}

cJSON *schema_put_array(cJSON *o, enum schema_key k)
{
    return cJSON_AddArrayToObject(o, keys[k]);
}

cJSON *schema_put_object(cJSON *o, enum schema_key k)
{
    return cJSON_AddObjectToObject(o, keys[k]);
}

void schema_delete(cJSON *o, enum schema_key k)
{
    cJSON_DeleteItemFromObjectCaseSensitive(o, keys[k]);
}

/* ---- reading ---- */

cJSON *schema_get(const cJSON *o, enum schema_key k)
{
    return cJSON_GetObjectItemCaseSensitive(o, keys[k]);
}

const char *schema_get_string(const cJSON *o, enum schema_key k)
{
    return cJSON_GetStringValue(schema_get(o, k));
}

cJSON *schema_get_array(const cJSON *o, enum schema_key k)
{
    cJSON *v = schema_get(o, k);
    return cJSON_IsArray(v) ? v : NULL;
}

cJSON *schema_get_object(const cJSON *o, enum schema_key k)
{
    cJSON *v = schema_get(o, k);
    return cJSON_IsObject(v) ? v : NULL;
}

int schema_get_number(const cJSON *o, enum schema_key k, double *v)
{
    const cJSON *x = schema_get(o, k);
    *v = cJSON_IsNumber(x) ? x->valuedouble : cJSON_IsRaw(x) ? strtod(x->valuestring, NULL) : NAN;
    return cJSON_IsNumber(x) || cJSON_IsRaw(x) ? 0 : -1;
}

int schema_get_is_word(const cJSON *o, enum schema_key k, enum schema_word w)
{
    return schema_is_word(schema_get_string(o, k), w);
}
