/* Placeholder until the comparison is written (issue 13, part 3). */
#include "output/compare.h"

int compare_run(const char *out, const char *const *stems, size_t n,
                const struct compare_opts *o, struct ap_err *err)
{
    (void)out, (void)stems, (void)n, (void)o;
    return ap_fail(err, "--compare is not built yet");
}
