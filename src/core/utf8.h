/* UTF-8 checks for text that leaves the program: JSON strings and PNG
 * text chunks must be valid UTF-8 (or Latin-1, for PNG tEXt). */
#ifndef AP_UTF8_H
#define AP_UTF8_H

#include <stddef.h>

/* 1 when s is valid UTF-8 (RFC 3629: no overlong forms, no stray
 * continuation, no surrogates, nothing above U+10FFFF). */
int utf8_valid(const char *s);

/* 1 when s is plain ASCII. */
int utf8_ascii(const char *s);

/* A copy of s (caller frees) with each invalid byte replaced by U+FFFD. */
char *utf8_sanitize(const char *s);

/* A copy of s for a document's text (caller frees): each invalid byte,
 * control character and Unicode noncharacter (which XML and PDF text
 * cannot hold) replaced by U+FFFD. *chars (when not NULL) receives its
 * number of characters. */
char *utf8_printable(const char *s, size_t *chars);

#endif
