/* A growing string (strbuf.h). */
#include "core/strbuf.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"

/* Room for `more` bytes and the NUL after them. */
static void reserve(struct strbuf *b, size_t more)
{
    if (b->s && more < b->cap - b->n)
        return;
    size_t cap = b->cap ? b->cap : 64;
    while (more >= cap - b->n)
        cap *= 2;
    b->s = mem_realloc(b->s, cap);
    b->cap = cap;
}

void strbuf_vprintf(struct strbuf *b, const char *fmt, va_list ap)
{
    va_list again;
    va_copy(again, ap);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    if (k >= 0 && (!b->s || (size_t)k >= b->cap - b->n)) {
        reserve(b, (size_t)k);
        vsnprintf(b->s + b->n, b->cap - b->n, fmt, again);
    }
    va_end(again);
    if (k > 0)
        b->n += (size_t)k;
}

void strbuf_printf(struct strbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    strbuf_vprintf(b, fmt, ap);
    va_end(ap);
}

void strbuf_append(struct strbuf *b, const void *data, size_t n)
{
    reserve(b, n);
    if (n)
        memcpy(b->s + b->n, data, n);
    b->n += n;
    b->s[b->n] = '\0';
}

void strbuf_puts(struct strbuf *b, const char *s)
{
    strbuf_append(b, s, strlen(s));
}

void strbuf_putc(struct strbuf *b, char ch)
{
    strbuf_append(b, &ch, 1);
}

void strbuf_reset(struct strbuf *b)
{
    reserve(b, 0);
    b->n = 0;
    b->s[0] = '\0';
}

char *strbuf_take(struct strbuf *b)
{
    char *s = b->s ? b->s : mem_strdup("");
    b->s = NULL;
    b->n = b->cap = 0;
    return s;
}

void strbuf_free(struct strbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->n = b->cap = 0;
}

char *strbuf_strf(const char *fmt, ...)
{
    struct strbuf b = {0};
    va_list ap;
    va_start(ap, fmt);
    strbuf_vprintf(&b, fmt, ap);
    va_end(ap);
    return strbuf_take(&b);
}
