/* Growth policy for AP_VEC arrays. */
#include "core/vec.h"
#include "core/err.h"
#include "core/mem.h"

void vec_reserve(void **v, size_t *cap, size_t n, size_t extra, size_t size)
{
    if (n + extra <= *cap)
        return;
    size_t c = *cap ? *cap : 8;
    while (c < n + extra)
        c *= 2;
    *v = mem_realloc(*v, c * size);
    *cap = c;
}
