/* A scene's output folder, written privately and swapped in whole. */
#define _GNU_SOURCE /* renameat2, RENAME_EXCHANGE */
#include "output/stage.h"
#include "core/fs.h"
#include "core/mem.h"
#include "output/schema.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <linux/magic.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <unistd.h>

/* Folders apogee itself writes are two deep (OUT/SCENE/NAME/frame); a
 * user's folders inside OUT/SCENE are carried over to this depth, walked
 * without recursion, a descriptor a level. A run refuses a deeper tree at
 * its start, naming it, rather than lose what lies below. */
#define TREE_DEPTH 128

/* "a proc file system" (or sysfs) when folder dir is on one, where no
 * folder can be made; else NULL. */
static const char *no_folders_fs(const char *dir)
{
    struct statfs fs;
    if (statfs(dir, &fs) != 0)
        return NULL;
    return fs.f_type == PROC_SUPER_MAGIC ? "a proc file system"
         : fs.f_type == SYSFS_MAGIC      ? "a sysfs file system"
                                         : NULL;
}

/* Why folder path could not be made (mkdir said e): a parent that exists
 * but whose file system makes no folders (/proc, /sys: mkdir says "No
 * such file or directory") is named as such. */
static int mkdir_failed(const char *path, int e, struct ap_err *err)
{
    char *parent = mem_strdup(path);
    char *slash = strrchr(parent, '/');
    if (slash)
        slash[slash == parent] = 0;
    else
        snprintf(parent, strlen(path) + 1, ".");
    struct stat sb;
    int rc;
    if (e == ENOENT && stat(parent, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        const char *kind = no_folders_fs(parent);
        rc = err_fail(err, "%s: cannot create folder: %s is %s, where no folder can be made; "
                     "choose another --out", path, parent,
                     kind ? kind : "on a file system that refuses new folders");
    } else {
        rc = err_fail(err, "%s: cannot create folder: %s", path, strerror(e));
    }
    free(parent);
    return rc;
}

/* Create every missing folder of path, like mkdir -p. */
static int mkdir_p(const char *path, struct ap_err *err)
{
    size_t len = strlen(path);
    char *buf = mem_malloc(len + 1);
    memcpy(buf, path, len + 1);
    int rc = 0;
    for (char *p = buf + 1;; p++) {
        char c = *p;
        if (c != '/' && c != 0)
            continue;
        *p = 0;
        struct stat st;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            rc = mkdir_failed(buf, errno, err);
            break;
        }
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
            rc = err_fail(err, "%s: exists and is not a folder", buf);
            break;
        }
        *p = c;
        if (!c)
            break;
    }
    free(buf);
    return rc;
}

/* Folder dirfd/name (never through a symlink; "." for dirfd itself) as a
 * DIR with its own descriptor, or NULL. */
static int is_dot(const char *name)
{
    return strcmp(name, ".") == 0 || strcmp(name, "..") == 0;
}

/* The folders open on the way down a tree, without recursion: each
 * level's listing, its name in the level above, and (for keep_tree) the
 * folder it is copied to. */
struct walk {
    DIR *d[TREE_DEPTH + 1];
    int to[TREE_DEPTH + 1];
    char *name[TREE_DEPTH + 1];
    int n;
};

/* Push listing d (and copy target to, or -1) of folder `name`; 0, or -1
 * (d and to closed) when the walk is already TREE_DEPTH deep. */
static int walk_push(struct walk *w, DIR *d, int to, const char *name)
{
    if (w->n > TREE_DEPTH) {
        closedir(d);
        if (to >= 0)
            close(to);
        errno = ELOOP;
        return -1;
    }
    w->d[w->n] = d;
    w->to[w->n] = to;
    w->name[w->n] = mem_strdup(name);
    w->n++;
    return 0;
}

static void walk_pop(struct walk *w)
{
    w->n--;
    closedir(w->d[w->n]);
    if (w->to[w->n] >= 0)
        close(w->to[w->n]);
    free(w->name[w->n]);
}

/* unlink a tree below parent/name without following any symlink, at any
 * depth up to TREE_DEPTH (one descriptor a level). */
static void remove_tree(int parent, const char *name)
{
    if (unlinkat(parent, name, 0) == 0 || (errno != EISDIR && errno != EPERM))
        return;
    struct walk w = {.n = 0};
    DIR *d = fs_open_dir(parent, name);
    if (!d || walk_push(&w, d, -1, name))
        return;
    while (w.n) {
        DIR *top = w.d[w.n - 1];
        struct dirent *e = readdir(top);
        if (!e) {
            char *done = mem_strdup(w.name[w.n - 1]);
            walk_pop(&w);
            unlinkat(w.n ? dirfd(w.d[w.n - 1]) : parent, done, AT_REMOVEDIR);
            free(done);
            continue;
        }
        if (is_dot(e->d_name) || unlinkat(dirfd(top), e->d_name, 0) == 0 ||
            (errno != EISDIR && errno != EPERM))
            continue;
        DIR *c = fs_open_dir(dirfd(top), e->d_name);
        if (c)
            walk_push(&w, c, -1, e->d_name);
    }
}

/* Whether the tree below folder fd goes deeper than TREE_DEPTH: 1, with
 * the first too deep folder's path (relative to fd) in buf; 0; -1 when a
 * folder cannot be read (errno). */
static int tree_too_deep(int fd, char *buf, size_t n)
{
    struct walk w = {.n = 0};
    DIR *d = fs_open_dir(fd, ".");
    if (!d)
        return -1;
    walk_push(&w, d, -1, ".");
    int rc = 0;
    while (w.n && !rc) {
        struct dirent *e = readdir(w.d[w.n - 1]);
        if (!e) {
            walk_pop(&w);
            continue;
        }
        struct stat sb;
        if (is_dot(e->d_name) ||
            fstatat(dirfd(w.d[w.n - 1]), e->d_name, &sb, AT_SYMLINK_NOFOLLOW) != 0 ||
            !S_ISDIR(sb.st_mode))
            continue;
        if (w.n > TREE_DEPTH) {
            size_t len = 0;
            buf[0] = 0;
            for (int k = 1; k < w.n && len < n; k++)
                len += (size_t)snprintf(buf + len, n - len, "%s/", w.name[k]);
            if (len < n)
                snprintf(buf + len, n - len, "%s", e->d_name);
            rc = 1;
            break;
        }
        DIR *c = fs_open_dir(dirfd(w.d[w.n - 1]), e->d_name);
        if (!c)
            rc = -1;
        else
            walk_push(&w, c, -1, e->d_name);
    }
    int saved = errno;
    while (w.n)
        walk_pop(&w);
    errno = saved;
    return rc;
}

/* The process id of a hidden leftover ".STEM.tmp-PID" or ".STEM.old-PID"
 * of this stem, else 0; *old says which. */
static long leftover_pid(const char *entry, const char *stem, int *old)
{
    size_t sl = strlen(stem);
    if (entry[0] != '.' || strncmp(entry + 1, stem, sl) != 0)
        return 0;
    const char *t = entry + 1 + sl;
    if (strncmp(t, ".tmp-", 5) == 0)
        *old = 0;
    else if (strncmp(t, ".old-", 5) == 0)
        *old = 1;
    else
        return 0;
    char *end;
    long pid = strtol(t + 5, &end, 10);
    return *end == 0 && pid > 0 ? pid : 0;
}

/* Whether leftover folder fd is one a run of stem made: it has no
 * summary.json yet (a run killed while writing), or its summary.json
 * names a scene of that stem. A finished folder of another scene (one
 * named like a leftover, ".s.tmp-424242.ini", from before such names were
 * refused) is not, and stays. The scene's name is the summary's second
 * member; one written with JSON escapes is not compared, and stays. */
static int leftover_ours(int fd, const char *stem)
{
    int in = fs_open_file(fd, "summary.json");
    if (in < 0)
        return errno == ENOENT;
    char buf[8192];
    ssize_t n = read(in, buf, sizeof buf - 1);
    close(in);
    if (n <= 0)
        return 1; /* empty: not a finished run's */
    buf[n] = 0;
    char key[32];
    snprintf(key, sizeof key, "\"%s\"", schema_key(SK_SCENE));
    char *p = strstr(buf, key);
    if (!p)
        return 0;
    p += strlen(key);
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == ':')
        p++;
    if (*p++ != '"')
        return 0;
    char *end = strchr(p, '"');
    if (!end || memchr(p, '\\', (size_t)(end - p)))
        return 0;
    *end = 0;
    const char *base = strrchr(p, '/');
    base = base ? base + 1 : p;
    const char *dot = strrchr(base, '.');
    size_t len = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    return len == strlen(stem) && strncmp(base, stem, len) == 0;
}

/* What killed runs left beside OUT/SCENE. A run holds a flock on its
 * private folder, and (through the scene lock) on the old folder it swaps
 * out, for as long as it lives, so a leftover whose flock can be taken is
 * abandoned: a process id could be reused or belong to a zombie, a lock
 * cannot. An old folder moved aside by a swap that did not finish goes back
 * when OUT/SCENE is missing, if it is a real folder; with `locked` (under
 * the scene lock) every other abandoned leftover is deleted, and anything
 * that is not a folder (never a run's: a planted link) is unlinked. */
static void clean_leftovers(struct stage *st, int locked)
{
    DIR *d = fs_open_dir(st->root_fd, ".");
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        int old;
        if (!leftover_pid(e->d_name, st->stem, &old) || strcmp(e->d_name, st->tmp) == 0)
            continue;
        struct stat sb;
        if (fstatat(st->root_fd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        if (!S_ISDIR(sb.st_mode)) {
            if (locked)
                unlinkat(st->root_fd, e->d_name, 0);
            continue;
        }
        int fd = fs_open_folder(st->root_fd, e->d_name);
        if (fd < 0)
            continue;
        if (leftover_ours(fd, st->stem) && flock(fd, LOCK_EX | LOCK_NB) == 0) {
            if (old && fstatat(st->root_fd, st->stem, &sb, AT_SYMLINK_NOFOLLOW) != 0 &&
                errno == ENOENT && renameat(st->root_fd, e->d_name, st->root_fd, st->stem) == 0)
                ; /* put back */
            else if (locked)
                remove_tree(st->root_fd, e->d_name);
        }
        close(fd);
    }
    closedir(d);
}

/* Whether folder fd is one a run may replace: empty, or with a summary.json
 * (a scene's) or a compare.json (--compare's OUT/compare). */
static int replaceable(int fd)
{
    struct stat sb;
    if (fstatat(fd, "summary.json", &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(sb.st_mode))
        return 1;
    if (fstatat(fd, "compare.json", &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(sb.st_mode))
        return 1;
    DIR *d = fs_open_dir(fd, ".");
    if (!d)
        return 0;
    int empty = 1, part = 0;
    struct dirent *e;
    while (!part && (e = readdir(d))) {
        /* A shard's folder holds summary.shard-K-of-N.json instead. */
        part = strncmp(e->d_name, "summary.shard-", 14) == 0 &&
               fstatat(fd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(sb.st_mode);
        empty &= is_dot(e->d_name);
    }
    closedir(d);
    return empty || part;
}

void stage_remove_beside(struct stage *st, const char *name)
{
    size_t sl = strlen(st->stem);
    if (strncmp(name, st->stem, sl) == 0 && strncmp(name + sl, ".shard-", 7) == 0)
        remove_tree(st->root_fd, name);
}

/* Refuse folder fd (OUT/SCENE, shown) when it holds folders deeper than
 * a run carries over. */
static int check_depth(int fd, const char *shown, struct ap_err *err)
{
    char deep[4096];
    int r = tree_too_deep(fd, deep, sizeof deep);
    if (r < 0)
        return err_fail(err, "%s: cannot read the folder: %s", shown, strerror(errno));
    if (r > 0)
        return err_fail(err, "%s/%.200s%s: folders more than %d deep; a run carries over the "
                       "files kept in %s to %d folders deep and would lose these: move them "
                       "out", shown, deep, strlen(deep) > 200 ? "..." : "", TREE_DEPTH, shown,
                       TREE_DEPTH);
    return 0;
}

/* Open OUT/SCENE as it is now (-1 when absent), refusing what is not ours. */
static int open_real(int dirfd, const char *stem, const char *shown, int *out,
                     struct ap_err *err)
{
    *out = -1;
    struct stat sb;
    if (fstatat(dirfd, stem, &sb, AT_SYMLINK_NOFOLLOW) != 0) {
        if (errno == ENOENT)
            return 0;
        return err_fail(err, "%s: %s", shown, strerror(errno));
    }
    if (S_ISLNK(sb.st_mode))
        return err_fail(err, "%s: is a symbolic link; a run replaces its output folder whole "
                       "and does not follow or replace links: remove it or choose another "
                       "--out", shown);
    if (!S_ISDIR(sb.st_mode))
        return err_fail(err, "%s: exists and is not a folder; move it away or choose another "
                       "--out", shown);
    int fd = fs_open_folder(dirfd, stem);
    if (fd < 0)
        return err_fail(err, "%s: cannot open the folder: %s", shown, strerror(errno));
    if (!replaceable(fd)) {
        close(fd);
        return err_fail(err, "%s: holds files but no summary.json, so it is not an earlier "
                       "run's; a run replaces its output folder whole, so it leaves this one "
                       "alone: move it away or choose another --out", shown);
    }
    *out = fd;
    return 0;
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = mem_malloc(n);
    snprintf(s, n, "%s/%s", a, b);
    return s;
}

/* Whether a folder can be made at path: its nearest existing ancestor is
 * a folder this process may write into. */
static int can_make(const char *path, struct ap_err *err)
{
    char *buf = mem_strdup(path);
    int rc = 0;
    for (;;) {
        char *slash = strrchr(buf, '/');
        while (slash && slash > buf && slash[1] == 0) { /* trailing slashes */
            *slash = 0;
            slash = strrchr(buf, '/');
        }
        if (!slash) {
            buf[0] = '.', buf[1] = 0;
        } else {
            slash[slash == buf] = 0; /* "/x" -> "/" */
        }
        struct stat sb;
        if (stat(buf, &sb) == 0) {
            if (!S_ISDIR(sb.st_mode))
                rc = err_fail(err, "%s: cannot create the folder: %s exists and is not a folder",
                             path, buf);
            else if (access(buf, W_OK | X_OK) != 0)
                rc = err_fail(err, "%s: cannot create folder: %s: %s", path, buf,
                             strerror(errno));
            else if (no_folders_fs(buf))
                rc = err_fail(err, "%s: cannot create folder: %s is %s, where no folder can be "
                             "made; choose another --out", path, buf, no_folders_fs(buf));
            break;
        }
        if (errno != ENOENT && errno != ENOTDIR) {
            rc = err_fail(err, "%s: %s", buf, strerror(errno));
            break;
        }
        if (!strcmp(buf, ".") || !strcmp(buf, "/"))
            break;
    }
    free(buf);
    return rc;
}

int stage_check(const char *root, const char *stem, struct ap_err *err)
{
    char *shown = join(root, stem);
    int dirfd = open(root, O_RDONLY | O_DIRECTORY | O_CLOEXEC), rc = 0, fd = -1;
    if (dirfd < 0) {
        rc = errno == ENOENT || errno == ENOTDIR ? can_make(root, err)
                                                 : err_fail(err, "%s: %s", root, strerror(errno));
    } else {
        rc = open_real(dirfd, stem, shown, &fd, err);
        if (!rc && fd >= 0)
            rc = check_depth(fd, shown, err);
        if (!rc && faccessat(dirfd, ".", W_OK | X_OK, AT_EACCESS) != 0)
            rc = err_fail(err, "%s: cannot write into the folder: %s", root, strerror(errno));
        if (fd >= 0)
            close(fd);
        close(dirfd);
    }
    free(shown);
    return rc;
}

/* Lock OUT/SCENE itself (flock on the folder: no lock file), creating it
 * empty when it is missing. A commit swaps a new folder in under the name,
 * so a run that waited may hold the lock of a folder that is no longer
 * OUT/SCENE: it checks, and locks the new one. */
static int lock_scene(struct stage *st, int no_wait, int quiet, struct ap_err *err)
{
    for (int tries = 0;; tries++) {
        if (mkdirat(st->root_fd, st->stem, 0777) == 0)
            st->created = 1;
        else if (errno != EEXIST)
            return err_fail(err, "%s: cannot create folder: %s", st->real, strerror(errno));
        if (open_real(st->root_fd, st->stem, st->real, &st->lock_fd, err))
            return -1;
        if (st->lock_fd < 0) /* removed between the two calls */
            continue;
        if (flock(st->lock_fd, LOCK_EX | LOCK_NB) != 0) {
            if (errno != EWOULDBLOCK)
                return err_fail(err, "%s: cannot lock: %s", st->real, strerror(errno));
            if (no_wait)
                return err_fail(err, "%s: another apogee run is writing this folder (--no-wait: "
                               "not waiting)", st->real);
            if (!quiet && !tries)
                fprintf(stderr, "apogee: %s: another apogee run is writing this folder; "
                        "waiting\n", st->real);
            if (flock(st->lock_fd, LOCK_EX) != 0)
                return err_fail(err, "%s: cannot lock: %s", st->real, strerror(errno));
        }
        struct stat held, now;
        if (fstat(st->lock_fd, &held) == 0 &&
            fstatat(st->root_fd, st->stem, &now, AT_SYMLINK_NOFOLLOW) == 0 &&
            held.st_dev == now.st_dev && held.st_ino == now.st_ino)
            return 0;
        close(st->lock_fd); /* a finished run swapped a new folder in: lock that */
        st->lock_fd = -1;
        if (tries > 1000)
            return err_fail(err, "%s: the folder keeps being replaced; cannot lock it",
                           st->real);
    }
}

int stage_open(struct stage *st, const char *root, const char *stem, int no_wait, int quiet,
               struct ap_err *err)
{
    *st = (struct stage){.root_fd = -1, .lock_fd = -1, .fd = -1, .old_fd = -1};
    st->real = join(root, stem);
    st->stem = mem_strdup(stem);
    if (strlen(stem) > STAGE_STEM_MAX)
        return err_fail(err, "%s: the scene's file name is longer than %d bytes, too long to "
                       "name the temporary folder beside it", st->real, STAGE_STEM_MAX);
    snprintf(st->tmp, sizeof st->tmp, ".%s.tmp-%ld", stem, (long)getpid());
    if (mkdir_p(root, err))
        return -1;
    st->root_fd = open(root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (st->root_fd < 0)
        return err_fail(err, "%s: cannot open the folder: %s", root, strerror(errno));
    clean_leftovers(st, 0); /* before the lock: may put OUT/SCENE back */
    if (lock_scene(st, no_wait, quiet, err))
        return -1;
    clean_leftovers(st, 1);
    if (check_depth(st->lock_fd, st->real, err))
        return -1;
    /* Close-on-exec, like every descriptor here: ffmpeg must not hold the lock. */
    st->old_fd = fcntl(st->lock_fd, F_DUPFD_CLOEXEC, 0);
    remove_tree(st->root_fd, st->tmp); /* this pid's, from a run long gone */
    if (mkdirat(st->root_fd, st->tmp, 0700) != 0)
        return err_fail(err, "%s/%s: cannot create folder: %s", root, st->tmp, strerror(errno));
    st->fd = fs_open_folder(st->root_fd, st->tmp);
    if (st->fd < 0)
        return err_fail(err, "%s/%s: cannot open the folder: %s", root, st->tmp,
                       strerror(errno));
    /* Held until the run ends: a cleaner that can take it knows the run is
     * gone (clean_leftovers). Nobody else knows the folder yet. */
    flock(st->fd, LOCK_EX | LOCK_NB);
    return 0;
}

const char *stage_shown(const struct stage *st, const char *rel, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", st->real, rel);
    return buf;
}

const char *stage_path(const struct stage *st, const char *rel, char *buf, size_t n)
{
    size_t root = strlen(st->real) - strlen(st->stem);
    snprintf(buf, n, "%.*s%s/%s", (int)root, st->real, st->tmp, rel);
    return buf;
}

int stage_mkdir(struct stage *st, const char *rel, struct ap_err *err)
{
    if (mkdirat(st->fd, rel, 0777) == 0)
        return 0;
    char shown[4400];
    return err_fail(err, "%s: cannot create folder: %s", stage_shown(st, rel, shown, sizeof shown),
                   strerror(errno));
}

/* Create file `rel` inside the stage (it must not exist) for writing; a
 * descriptor, or -1 with err naming the file's real path. */
static int stage_create(struct stage *st, const char *rel, struct ap_err *err)
{
    int fd = fs_create(st->fd, rel);
    if (fd < 0) {
        char shown[4400];
        err_fail(err, "%s: cannot create: %s", stage_shown(st, rel, shown, sizeof shown),
                strerror(errno));
    }
    return fd;
}

int stage_write(struct stage *st, const char *rel, const void *data, size_t len,
                struct ap_err *err)
{
    int fd = stage_create(st, rel, err);
    if (fd < 0)
        return -1;
    const char *p = data;
    int e = 0;
    while (len) {
        ssize_t k = write(fd, p, len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            e = k < 0 ? errno : ENOSPC;
            break;
        }
        p += k;
        len -= (size_t)k;
    }
    if (close(fd) != 0 && !e)
        e = errno;
    if (!e)
        return 0;
    unlinkat(st->fd, rel, 0);
    char shown[4400];
    return err_fail(err, "%s: cannot write: %s", stage_shown(st, rel, shown, sizeof shown),
                   strerror(e));
}

/* Copy src_dir/name to dst_dir/name byte for byte (where links fail). */
static int copy_file(int src_dir, int dst_dir, const char *name)
{
    int in = fs_open_file(src_dir, name);
    if (in < 0)
        return -1;
    int out = fs_create(dst_dir, name);
    int rc = out < 0 ? -1 : 0;
    char buf[65536];
    ssize_t k;
    while (!rc && (k = read(in, buf, sizeof buf)) != 0) {
        if (k < 0 || write(out, buf, (size_t)k) != k)
            rc = -1;
    }
    close(in);
    if (out >= 0 && close(out) != 0)
        rc = -1;
    return rc;
}

/* src_dir/name into dst_dir/name: a hard link, or a copy where links fail. */
static int keep_file(int src_dir, int dst_dir, const char *name)
{
    return linkat(src_dir, name, dst_dir, name, 0) == 0 ? 0 : copy_file(src_dir, dst_dir, name);
}

/* Hard-link (or copy) src_dir/name into dst_dir, folders and all, at any
 * depth up to TREE_DEPTH (stage_open refuses deeper trees); symlinks are
 * not carried. */
static int keep_tree(int src_dir, int dst_dir, const char *name)
{
    struct stat sb;
    if (fstatat(src_dir, name, &sb, AT_SYMLINK_NOFOLLOW) != 0)
        return -1;
    if (S_ISREG(sb.st_mode))
        return keep_file(src_dir, dst_dir, name);
    if (!S_ISDIR(sb.st_mode))
        return 0;
    struct walk w = {.n = 0};
    int rc = 0;
    const char *at = name;
    int from = src_dir, into = dst_dir;
    do {
        if (mkdirat(into, at, 0777) != 0) {
            rc = -1;
            break;
        }
        DIR *d = fs_open_dir(from, at);
        int to = fs_open_folder(into, at);
        if (!d || to < 0) {
            if (d)
                closedir(d);
            if (to >= 0)
                close(to);
            rc = -1;
            break;
        }
        if (walk_push(&w, d, to, at)) {
            rc = -1;
            break;
        }
        /* The next folder down, files on the way linked. */
        at = NULL;
        while (w.n && !at && !rc) {
            struct dirent *e = readdir(w.d[w.n - 1]);
            if (!e) {
                walk_pop(&w);
                continue;
            }
            from = dirfd(w.d[w.n - 1]);
            into = w.to[w.n - 1];
            if (is_dot(e->d_name) || fstatat(from, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) != 0)
                continue;
            if (S_ISREG(sb.st_mode))
                rc = keep_file(from, into, e->d_name);
            else if (S_ISDIR(sb.st_mode))
                at = e->d_name;
        }
    } while (at && !rc);
    int saved = errno;
    while (w.n)
        walk_pop(&w);
    errno = saved;
    return rc;
}

int stage_carry(struct stage *st, int (*keep)(const char *name, int taken, void *ctx),
                void *ctx, struct ap_err *err)
{
    if (st->old_fd < 0)
        return 0;
    DIR *d = fs_open_dir(st->old_fd, ".");
    if (!d)
        return err_fail(err, "%s: cannot read the folder: %s", st->real, strerror(errno));
    int rc = 0;
    struct dirent *e;
    while (!rc && (e = readdir(d))) {
        if (is_dot(e->d_name) || strcmp(e->d_name, "summary.json") == 0)
            continue;
        struct stat sb;
        int taken = fstatat(st->fd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) == 0;
        if (keep(e->d_name, taken, ctx) && !taken &&
            keep_tree(st->old_fd, st->fd, e->d_name)) {
            char shown[4400];
            rc = err_fail(err, "%s: cannot keep it in the new run: %s",
                         stage_shown(st, e->d_name, shown, sizeof shown), strerror(errno));
        }
    }
    closedir(d);
    return rc;
}

char *stage_old_summary(struct stage *st, size_t max)
{
    if (st->old_fd < 0)
        return NULL;
    char *text;
    size_t len;
    int rc = fs_slurp(st->old_fd, "summary.json", max, &text, &len);
    if (rc == -1)
        return NULL;
    return rc ? mem_strdup("") : text; /* "": not a summary this scene writes */
}

/* The process's umask from /proc (Linux 4.7 and later), else 022. */
static mode_t process_umask(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    unsigned mask = 022;
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "Umask: %o", &mask) == 1)
            break;
    if (f)
        fclose(f);
    return (mode_t)mask;
}

int stage_commit(struct stage *st, struct ap_err *err)
{
    /* The folder was private while it was written; now it gets the mode a
     * new folder gets: 0777 less the umask, read without changing it (the
     * encoder threads may be creating files). */
    if (fchmod(st->fd, 0777 & ~process_umask()) != 0)
        return err_fail(err, "%s: cannot set the folder's mode: %s", st->real, strerror(errno));
    int exists = st->old_fd >= 0;
    if (renameat2(st->root_fd, st->tmp, st->root_fd, st->stem,
                  exists ? RENAME_EXCHANGE : RENAME_NOREPLACE) == 0) {
        if (exists)
            remove_tree(st->root_fd, st->tmp); /* now the old run */
        return 0;
    }
    if (errno != EINVAL && errno != ENOSYS)
        return err_fail(err, "%s: cannot put the new run in place: %s", st->real,
                       strerror(errno));
    /* A file system without atomic exchange: move the old run aside first.
     * A crash between the two renames leaves OUT/SCENE missing and the old
     * run aside, which the next run puts back. */
    char old[STAGE_STEM_MAX + 32];
    snprintf(old, sizeof old, ".%s.old-%ld", st->stem, (long)getpid());
    if (exists && renameat(st->root_fd, st->stem, st->root_fd, old) != 0)
        return err_fail(err, "%s: cannot move the old run aside: %s", st->real, strerror(errno));
    if (renameat(st->root_fd, st->tmp, st->root_fd, st->stem) != 0) {
        int e = errno;
        if (exists)
            renameat(st->root_fd, old, st->root_fd, st->stem);
        return err_fail(err, "%s: cannot put the new run in place: %s", st->real, strerror(e));
    }
    if (exists)
        remove_tree(st->root_fd, old);
    return 0;
}

void stage_abort(struct stage *st)
{
    if (st->root_fd >= 0 && st->fd >= 0)
        remove_tree(st->root_fd, st->tmp);
    if (st->created && st->root_fd >= 0)
        unlinkat(st->root_fd, st->stem, AT_REMOVEDIR); /* the empty folder it locked */
}

void stage_close(struct stage *st)
{
    if (st->fd >= 0)
        close(st->fd);
    if (st->old_fd >= 0)
        close(st->old_fd);
    if (st->lock_fd >= 0)
        close(st->lock_fd); /* releases the lock */
    if (st->root_fd >= 0)
        close(st->root_fd);
    free(st->real);
    free(st->stem);
    *st = (struct stage){.root_fd = -1, .lock_fd = -1, .fd = -1, .old_fd = -1};
}
