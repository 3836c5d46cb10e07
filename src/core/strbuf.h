/* A growing string: the one string builder of apogee (compare's table
 * details and CSV fields, the gallery's page, csv.c's file, the vector
 * backends' PDF/EPS/SVG bytes, the alternative text). It holds bytes, so a
 * binary file (a PDF) builds in one as well as text; s is NUL-terminated
 * after every write, which text readers rely on and bytes ignore.
 */
#ifndef AP_STRBUF_H
#define AP_STRBUF_H

#include <stdarg.h>
#include <stddef.h>

struct strbuf {
    char *s;   /* s[0..n), NUL-terminated once anything is written; owned */
    size_t n, cap;
};

/* Append the formatted text. */
void strbuf_printf(struct strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void strbuf_vprintf(struct strbuf *b, const char *fmt, va_list ap)
    __attribute__((format(printf, 2, 0)));

/* Append n bytes of data (which may hold NULs). */
void strbuf_append(struct strbuf *b, const void *data, size_t n);

/* Append the string s, or the one byte ch. */
void strbuf_puts(struct strbuf *b, const char *s);
void strbuf_putc(struct strbuf *b, char ch);

/* Empty b, keeping its memory: b->s is "" after (never NULL). */
void strbuf_reset(struct strbuf *b);

/* The text (malloc'd, "" when nothing was written); b is empty after. */
char *strbuf_take(struct strbuf *b);

/* Release b's memory; b is empty after. */
void strbuf_free(struct strbuf *b);

/* printf into a new malloc'd string. */
char *strbuf_strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
