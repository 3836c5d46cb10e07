/* Growth policy for AP_VEC arrays. */
#include "core/vec.h"
#include "core/err.h"

void ap_vec_reserve(void **v, size_t *cap, size_t n, size_t extra, size_t size)
{
    if (n + extra <= *cap)
        return;
    size_t c = *cap ? *cap : 8;
    while (c < n + extra)
        c *= 2;
    *v = ap_realloc(*v, c * size);
    *cap = c;
}
