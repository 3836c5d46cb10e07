/* --depfile: what a run's outputs depend on, in the make syntax that make
 * and ninja read, so a build system starts apogee only when a scene or a
 * font changed. Written to a temporary name and renamed into place.
 */
#include "output/depfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/fs.h"
#include "core/vec.h"
#include "scene/scene.h"
#include "text/font.h"
#include "core/mem.h"

/* A path in a depfile: make and ninja read a space as the end of a name
 * unless escaped, '$' as a variable and '#' as a comment. */
static void dep_path(FILE *f, const char *path)
{
    for (const char *c = path; *c; c++) {
        if (*c == ' ' || *c == '#' || *c == '\\')
            fputc('\\', f);
        if (*c == '$')
            fputc('$', f);
        fputc(*c, f);
    }
}

int depfile_write(const struct scene *scenes, size_t n, const char *out, const char *file,
                  struct ap_err *err)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", file, (long)getpid());
    int fd = fs_create(AT_FDCWD, tmp);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        if (fd >= 0)
            close(fd);
        return err_fail(err, "%s: cannot create: %s", tmp, strerror(errno));
    }
    /* The targets: the output root (what a build system's rule names) and
     * each scene's summary.json; the prerequisites: the scene files and
     * the font files their items use. */
    dep_path(f, out);
    for (size_t i = 0; i < n; i++) {
        fputc(' ', f);
        char path[4400];
        snprintf(path, sizeof path, "%s/%s/summary.json", out, scenes[i].stem);
        dep_path(f, path);
    }
    fputc(':', f);
    AP_VEC(char *) seen = {0};
    int rc = 0;
    for (size_t i = 0; i < n && !rc; i++) {
        fputs(" \\\n  ", f);
        dep_path(f, scenes[i].path);
        for (size_t k = 0; k < scenes[i].nitems && !rc; k++) {
            const char *pattern = scenes[i].items[k].opts.font;
            int dup = 0;
            for (size_t j = 0; j < seen.n && !dup; j++)
                dup = strcmp(seen.v[j], pattern) == 0;
            if (dup)
                continue;
            vec_push(&seen, mem_strdup(pattern));
            struct font *font;
            char *sub = NULL;
            if (font_open(pattern, &font, &sub, err)) {
                rc = -1;
                break;
            }
            fputs(" \\\n  ", f);
            dep_path(f, font_path(font, 0));
            free(sub);
            font_close(font);
        }
    }
    fputc('\n', f);
    for (size_t j = 0; j < seen.n; j++)
        free(seen.v[j]);
    vec_free(&seen);
    if (fflush(f) != 0 || ferror(f))
        rc = rc ? rc : err_fail(err, "%s: cannot write: %s", tmp, strerror(errno));
    if (fclose(f) != 0 && !rc)
        rc = err_fail(err, "%s: cannot write: %s", tmp, strerror(errno));
    if (!rc && rename(tmp, file) != 0)
        rc = err_fail(err, "%s: cannot put the depfile in place: %s", file, strerror(errno));
    if (rc)
        unlink(tmp);
    return rc;
}
