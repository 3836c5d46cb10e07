/* Files opened without following links, read whole with a cap, and the
 * plain-name checks (fs.h). */
#include "core/fs.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/mem.h"

int fs_open_file(int dir, const char *rel)
{
    return openat(dir, rel, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
}

int fs_open_folder(int dir, const char *rel)
{
    return openat(dir, rel, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

DIR *fs_open_dir(int dir, const char *rel)
{
    int fd = fs_open_folder(dir, rel);
    DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
    if (!d && fd >= 0) {
        int e = errno;
        close(fd);
        errno = e;
    }
    return d;
}

int fs_create(int dir, const char *rel)
{
    return openat(dir, rel, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
}

/* The rest of fd into buf (cap bytes allocated, n read so far), growing
 * it while the file grows, up to max bytes. 0, or an errno. */
static int read_rest(int fd, char **buf, size_t *cap, size_t *n, size_t max)
{
    for (;;) {
        if (*n + 1 >= *cap) {
            if (*n > max)
                return EFBIG;
            *buf = mem_realloc(*buf, *cap *= 2);
        }
        ssize_t k = read(fd, *buf + *n, *cap - *n - 1);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return errno;
        if (k == 0)
            return *n > max ? EFBIG : 0;
        *n += (size_t)k;
    }
}

int fs_slurp(int dir, const char *rel, size_t max, char **out, size_t *len)
{
    *out = NULL;
    *len = 0;
    int fd = fs_open_file(dir, rel);
    if (fd < 0)
        return -1;
    struct stat sb;
    int e = 0;
    if (fstat(fd, &sb) != 0)
        e = errno;
    else if (!S_ISREG(sb.st_mode))
        e = EINVAL;
    else if ((uintmax_t)sb.st_size > max)
        e = EFBIG;
    size_t cap = e ? 0 : (size_t)sb.st_size + 1, n = 0;
    char *buf = e ? NULL : mem_malloc(cap);
    if (!e)
        e = read_rest(fd, &buf, &cap, &n, max);
    close(fd);
    if (e) {
        free(buf);
        *len = e == EFBIG ? (n > (size_t)sb.st_size ? n : (size_t)sb.st_size) : 0;
        errno = e;
        return -2;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return 0;
}

int fs_plain_name(const char *s, unsigned flags)
{
    if (!s || !*s || strchr(s, '/') || strlen(s) > NAME_MAX)
        return 0;
    if (s[0] != '.')
        return 1;
    return (flags & FS_HIDDEN) && strcmp(s, ".") != 0 && strcmp(s, "..") != 0;
}

int fs_plain_path(const char *s)
{
    if (!s || !*s || strlen(s) >= 1024)
        return 0;
    char seg[1024];
    for (;;) {
        size_t k = strcspn(s, "/");
        memcpy(seg, s, k);
        seg[k] = '\0';
        if (!fs_plain_name(seg, 0))
            return 0;
        if (!s[k])
            return 1;
        s += k + 1;
    }
}

int fs_has_suffix(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcasecmp(s + n - k, suffix) == 0;
}

int fs_name_order(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}
