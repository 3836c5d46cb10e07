/* A growing string: printf onto its end. The one string builder new code
 * uses (compare's sbuf, vector's vbuf and the gallery's page are older
 * copies of it, to be moved onto this one). */
#ifndef AP_STRBUF_H
#define AP_STRBUF_H

#include <stddef.h>

struct strbuf {
    char *s;   /* NUL-terminated once anything is written; owned */
    size_t n, cap;
};

/* Append the formatted text. */
void strbuf_printf(struct strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The text (malloc'd, "" when nothing was written); b is empty after. */
char *strbuf_take(struct strbuf *b);

#endif
