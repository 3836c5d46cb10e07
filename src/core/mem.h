/* Checked allocation.
 *
 * Out of memory is not a condition a plotting batch can recover from, so
 * these wrappers print what they failed to allocate and abort; callers
 * never test for NULL.
 */
#ifndef AP_MEM_H
#define AP_MEM_H

#include <stddef.h>

/* malloc/calloc/realloc that abort with a message when memory runs out: an
 * out-of-memory plot is not a condition this program can recover from. */
void *mem_malloc(size_t n);
void *mem_calloc(size_t n, size_t size);
void *mem_realloc(void *p, size_t n);
char *mem_strdup(const char *s);

#endif
