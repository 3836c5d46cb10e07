/* "Did you mean": the nearest valid word to a misspelt one. */
#ifndef AP_SUGGEST_H
#define AP_SUGGEST_H

#include <stddef.h>

/* Optimal-string-alignment distance between a and b, case-insensitive
 * (a transposition of two neighbours counts as one edit). */
size_t suggest_distance(const char *a, const char *b);

/* The candidate nearest to word, or NULL when none is close enough to be a
 * plausible misspelling (at most 2 edits, and fewer than word's length). */
const char *suggest_nearest(const char *word, const char *const *cands, size_t n);

#endif
