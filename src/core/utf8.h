/* UTF-8 checks for text that leaves the program: JSON strings and PNG
 * text chunks must be valid UTF-8 (or Latin-1, for PNG tEXt). */
#ifndef AP_UTF8_H
#define AP_UTF8_H

/* 1 when s is valid UTF-8 (no overlongs of two bytes, no stray continuation). */
int ap_utf8_valid(const char *s);

/* 1 when s is plain ASCII. */
int ap_ascii(const char *s);

/* A copy of s (caller frees) with each invalid byte replaced by U+FFFD. */
char *ap_utf8_sanitize(const char *s);

#endif
