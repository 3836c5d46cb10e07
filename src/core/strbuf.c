/* A growing string (strbuf.h). */
#include "core/strbuf.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/err.h"
#include "core/mem.h"

void strbuf_printf(struct strbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0)
        return;
    if (!b->s || b->n + (size_t)k >= b->cap) {
        b->cap = (b->n + (size_t)k + 1) * 2;
        b->s = mem_realloc(b->s, b->cap);
        va_start(ap, fmt);
        vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
    }
    b->n += (size_t)k;
}

char *strbuf_take(struct strbuf *b)
{
    char *s = b->s ? b->s : mem_strdup("");
    b->s = NULL;
    b->n = b->cap = 0;
    return s;
}
