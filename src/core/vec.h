/* Growable arrays.
 *
 * AP_VEC(T) declares an anonymous struct {T *v; size_t n, cap;}; vec_push
 * appends one element, growing geometrically. Used for point lists and
 * display-list items alike, so there is one growth policy in the program.
 */
#ifndef AP_VEC_H
#define AP_VEC_H

#include <stddef.h>

#define AP_VEC(T) struct { T *v; size_t n, cap; }

/* Make room for `extra` more elements of `size` bytes in the array at *v. */
void vec_reserve(void **v, size_t *cap, size_t n, size_t extra, size_t size);

#define vec_push(vec, ...)                                                 \
    do {                                                                      \
        vec_reserve((void **)&(vec)->v, &(vec)->cap, (vec)->n, 1,          \
                       sizeof *(vec)->v);                                     \
        (vec)->v[(vec)->n++] = (__VA_ARGS__);                                 \
    } while (0)

#define vec_free(vec)                                                      \
    do {                                                                      \
        free((vec)->v);                                                       \
        (vec)->v = NULL;                                                      \
        (vec)->n = (vec)->cap = 0;                                            \
    } while (0)

#endif
