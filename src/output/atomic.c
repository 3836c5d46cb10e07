/* Whole-file writes through a temporary name. */
#include "output/atomic.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int atomic_write(const char *path, const void *data, size_t len, struct ap_err *err)
{
    char tmp[4200];
    const char *slash = strrchr(path, '/');
    int dir = slash ? (int)(slash - path + 1) : 0;
    if (snprintf(tmp, sizeof tmp, "%.*s.%s.tmp-%ld", dir, path, path + dir,
                 (long)getpid()) >= (int)sizeof tmp)
        return ap_fail(err, "%s: the path is too long", path);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return ap_fail(err, "%s: cannot create: %s", path, strerror(errno));
    int ok = fwrite(data, 1, len, f) == len;
    int e = errno;
    if (fclose(f) != 0 && ok) {
        ok = 0;
        e = errno;
    }
    if (ok && rename(tmp, path) == 0)
        return 0;
    if (ok)
        e = errno;
    unlink(tmp);
    return ap_fail(err, "%s: cannot write: %s", path, strerror(e));
}
