/* Placeholder until the gallery is written (issue 13, part 8). */
#include "output/gallery.h"

int gallery_write(const char *out, const char *const *stems, size_t n, int with_compare,
                  struct ap_err *err)
{
    (void)out, (void)stems, (void)n, (void)with_compare;
    return ap_fail(err, "--gallery is not built yet");
}
