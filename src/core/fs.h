/* The file system as apogee touches what it did not make: a summary, a
 * part or a baseline names files, and a hostile one must not make a run
 * read outside its folder, follow a link or allocate without bound. So
 * every such file is opened relative to a folder's descriptor, never
 * through a symbolic link (O_NOFOLLOW), only when its name is a plain one,
 * and read whole only up to a cap. The one place those rules are written.
 */
#ifndef AP_FS_H
#define AP_FS_H

#include <dirent.h>
#include <stddef.h>

/* dir/rel for reading, or the folder dir/rel, never through a symbolic
 * link (ELOOP for one) and closed on exec: a descriptor, or -1 with errno. */
int fs_open_file(int dir, const char *rel);
int fs_open_folder(int dir, const char *rel);

/* The folder dir/rel (fs_open_folder) to read its entries: NULL with
 * errno when it cannot be opened. closedir closes it. */
DIR *fs_open_dir(int dir, const char *rel);

/* A new file dir/rel for writing (mode 0666 less the umask): never over
 * an existing file or link (EEXIST), never through a link. */
int fs_create(int dir, const char *rel);

/* The whole regular file dir/rel (fs_open_file), NUL-terminated, into
 * *out (malloc'd) and its length into *len. 0; -1 (*out NULL) when it
 * cannot be opened, errno the open's (ENOENT: there is none; ELOOP: a
 * symbolic link); -2 when it opened but was not read, errno EINVAL for
 * what is not a regular file, EFBIG for one of (or grown while read to)
 * more than max bytes (*len then its size), else the read's. */
int fs_slurp(int dir, const char *rel, size_t max, char **out, size_t *len);

/* What fs_plain_name allows besides the plain names. */
enum {
    FS_HIDDEN = 1, /* a name starting with '.' (not "." or "..") */
};

/* Whether s is one entry of its folder, safe to open in it: not empty, no
 * '/', not "." or "..", at most NAME_MAX bytes, and with FS_HIDDEN not in
 * flags not hidden (a run's temporary names are). */
int fs_plain_name(const char *s, unsigned flags);

/* A relative path of plain names (no hidden ones), at most 1023 bytes, as
 * compare.json's diff images are. */
int fs_plain_path(const char *s);

/* Whether file name s ends in suffix (".png"), ignoring ASCII case. */
int fs_has_suffix(const char *s, const char *suffix);

/* qsort's order of file names (char * elements), byte by byte. */
int fs_name_order(const void *a, const void *b);

#endif
