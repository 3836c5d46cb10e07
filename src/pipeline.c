/* Running the stages for every item, in order, on one GL context. */
#include "pipeline.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "apogee_config.h"
#include "core/utf8.h"
#include "figure/layout.h"
#include "figure/recipe.h"
#include "output/atomic.h"
#include "output/summary.h"
#include "output/writer.h"
#include "render/render.h"
#include "simplify/rdp.h"
#include "text/font.h"

extern char **environ;

/* What a run keeps across items: its open fonts, and how many warnings it
 * printed (with --strict, any makes the run fail). */
struct run_state {
    char *pattern[16];
    struct text_font *font[16];
    int n;
    int warnings;
};

static struct text_font *font_for(struct run_state *fc, const char *pattern,
                                  const struct run_opts *o, struct ap_err *err)
{
    for (int i = 0; i < fc->n; i++)
        if (strcmp(fc->pattern[i], pattern) == 0)
            return fc->font[i];
    if (fc->n == 16) {
        ap_fail(err, "more than 16 different fonts in one run");
        return NULL;
    }
    struct text_font *f;
    char *sub = NULL;
    if (text_font_open(pattern, &f, &sub, err))
        return NULL;
    if (sub) {
        fc->warnings++;
        if (!o->quiet)
            fprintf(stderr, "apogee: warning: font '%s' is not installed; using '%s' (%s)\n",
                    pattern, sub, text_font_path(f));
    }
    free(sub);
    fc->pattern[fc->n] = ap_strdup(pattern);
    fc->font[fc->n++] = f;
    return f;
}

static int mkdir_p(const char *path, struct ap_err *err)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        char c = *p;
        if (c == '/' || c == 0) {
            *p = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return ap_fail(err, "%s: cannot create folder: %s", buf, strerror(errno));
            struct stat st;
            if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
                return ap_fail(err, "%s: exists and is not a folder", buf);
            *p = c;
        }
        if (!c)
            break;
    }
    return 0;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

void pipeline_fig_opts(const struct render_opts *ro, struct text_font *font, int animated,
                       struct fig_opts *fo)
{
    *fo = (struct fig_opts){
        .width = ro->width, .height = ro->height, .dpi = ro->dpi, .font = font,
        .font_pt = scene_font_pt(ro), .animated = animated,
        .legend = (enum fig_legend)ro->legend, .markers = (enum fig_markers)ro->markers,
        .grid = ro->grid, .has_xlim = ro->has_xlim, .has_ylim = ro->has_ylim,
        .xlim = {ro->xlim[0], ro->xlim[1]}, .ylim = {ro->ylim[0], ro->ylim[1]},
        .xlabel = ro->xlabel, .ylabel = ro->ylabel,
    };
}

int pipeline_check(const struct scene *scenes, size_t n, struct ap_diag *diag)
{
    int bad = 0;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            int seen = 0; /* each pattern once per scene */
            for (size_t j = 0; j < i && !seen; j++)
                seen = strcmp(scenes[si].items[j].opts.font, it->opts.font) == 0;
            if (seen)
                continue;
            struct text_font *f;
            char *sub = NULL;
            struct ap_err err;
            if (text_font_open(it->opts.font, &f, &sub, &err)) {
                ap_diag_add(diag, "%s:%d: [%s %s] font: %s", scenes[si].path,
                            it->opts.font_line ? it->opts.font_line : it->line,
                            it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name,
                            err.msg);
                bad = 1;
                continue;
            }
            free(sub);
            text_font_close(f);
        }
    return bad ? -1 : 0;
}

int pipeline_selected(const struct run_opts *o, const char *name)
{
    if (!o->nonly)
        return 1;
    for (size_t i = 0; i < o->nonly; i++)
        if (strcmp(o->only[i], name) == 0)
            return 1;
    return 0;
}

static struct png_job frame_job(const struct scene *s, const struct item *it, char *path,
                                unsigned char *rgba, const char *what, struct item_result *res)
{
    char source[1024];
    snprintf(source, sizeof source, "%s [%s %s]", s->path, what, it->name);
    struct png_job job = {&res->files, path, rgba, it->opts.width, it->opts.height,
                          it->opts.dpi, ap_utf8_sanitize(source), it->opts.png_level};
    return job;
}

static void verbose_series(const struct item_result *res)
{
    for (size_t i = 0; i < res->report.series.n; i++) {
        const struct fig_series *fs = &res->report.series.v[i];
        fprintf(stderr, "  series %-12s %7zu -> %5zu points (max deviation %.3f px)\n",
                fs->name, fs->points, fs->kept, fs->max_dev_px);
    }
}

/* Delete frame_N.png for every N >= from (what a longer earlier run left,
 * gaps and all), and the hidden temporary files of runs whose process no
 * longer exists (a killed run's in-flight frames). */
static void remove_stale_frames(const char *dir, int from)
{
    if (from < 0)
        from = 0x7fffffff; /* temporary files only */
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        int n, len = 0;
        char path[4400];
        if (sscanf(e->d_name, "frame_%d.png%n", &n, &len) == 1 && e->d_name[len] == 0 &&
            n >= from) {
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
            continue;
        }
        const char *t = e->d_name[0] == '.' ? strstr(e->d_name, ".tmp-") : NULL;
        long pid = t ? strtol(t + 5, NULL, 10) : 0;
        if (pid > 0 && pid != (long)getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
    }
    closedir(d);
}

struct progress {
    double start, last;
    int shown;
};

static void show_progress(struct progress *p, const char *what, int done, int total, int final)
{
    double now = now_ms();
    if (!final && now - p->last < 100)
        return;
    p->last = now;
    double rate = done / fmax((now - p->start) / 1e3, 1e-9);
    fprintf(stderr, "\r%s: %d/%d frames, %.0f frames/s, %.1f s left   ", what, done, total,
            rate, (total - done) / fmax(rate, 1e-9));
    if (final)
        fputc('\n', stderr);
    p->shown = 1;
}

/* The stages every item shares: font, model and recipe (with its warning,
 * if any), layout and simplification of the still picture. On success the
 * caller owns plot and dl. */
static int lay_out(const struct scene *s, const struct item *it, struct run_state *fc,
                   const struct run_opts *o, int animated, struct plot *plot,
                   struct fig_opts *fo, struct dlist *dl, struct item_result *res,
                   struct ap_err *err)
{
    struct text_font *font = font_for(fc, it->opts.font, o, err);
    if (!font)
        return -1;
    if (recipe_build(it, plot, &res->quantities, err))
        return -1;
    const char *kind = it->kind == ITEM_ANIMATION ? "animation" : "figure";
    if (plot->note) {
        fc->warnings++;
        if (!o->quiet)
            fprintf(stderr, "%s:%d: [%s %s] warning: %s\n", s->path, it->line, kind, it->name,
                    plot->note);
    }
    pipeline_fig_opts(&it->opts, font, animated, fo);
    if (fig_layout(plot, fo, dl, &res->report, err)) {
        plot_free(plot);
        return -1;
    }
    for (size_t i = 0; i < res->report.warnings.n; i++) {
        fc->warnings++;
        if (!o->quiet)
            fprintf(stderr, "%s:%d: [%s %s] warning: %s\n", s->path, it->line, kind, it->name,
                    res->report.warnings.v[i]);
    }
    simplify_dlist(dl, it->opts.tolerance, &res->report);
    return 0;
}

/* An animation: the still layer is laid out and drawn once; each frame
 * draws only the trails and balls over it, and goes to the encoders. */
static int render_animation(const struct scene *s, const struct item *it, const char *dir,
                            struct renderer *rd, struct writer *wr, struct run_state *fc,
                            const struct run_opts *o, struct item_result *res,
                            struct ap_err *err)
{
    struct plot plot;
    struct fig_opts fo;
    struct dlist dl;
    if (lay_out(s, it, fc, o, 1, &plot, &fo, &dl, res, err))
        return -1;
    int rc = render_base(rd, &dl, err);
    dl_free(&dl);
    char fdir[4096];
    snprintf(fdir, sizeof fdir, "%s/%s", dir, it->name);
    if (rc || mkdir_p(fdir, err)) {
        plot_free(&plot);
        return -1;
    }
    remove_stale_frames(fdir, it->frames);
    double t_end = fig_time_end(&plot), t0 = now_ms();
    char what[256];
    snprintf(what, sizeof what, "%s/%s", s->stem, it->name);
    struct progress pr = {t0, 0, 0};
    size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
    for (int i = 0; i < it->frames; i++) {
        /* Evenly over the flight: the first frame is the launch, the last
         * the final state. */
        double tau = it->frames == 1 ? t_end : t_end * i / (it->frames - 1);
        fig_frame(&plot, &res->report, &fo, tau, &dl);
        simplify_dlist(&dl, it->opts.tolerance, NULL);
        unsigned char *rgba = writer_buffer(wr, bytes);
        rc = render_over_base(rd, &dl, rgba, err);
        dl_free(&dl);
        if (rc) {
            free(rgba);
            plot_free(&plot);
            remove_stale_frames(fdir, i); /* no old frames beside the new ones */
            return -1;
        }
        char path[4200];
        snprintf(path, sizeof path, "%s/frame_%05d.png", fdir, i);
        writer_submit(wr, frame_job(s, it, ap_strdup(path), rgba, "animation", res));
        if (o->progress)
            show_progress(&pr, what, i + 1, it->frames, i + 1 == it->frames);
    }
    plot_free(&plot);
    res->file = ap_strdup(it->name);
    if (o->verbose) {
        double ms = now_ms() - t0;
        fprintf(stderr, "%s: %d frames in %.0f ms (%.1f frames/s rendered; encoding "
                "continues on %d threads)\n", what, it->frames, ms, it->frames / (ms / 1e3),
                o->jobs);
        verbose_series(res);
    }
    return 0;
}

/* dir/NAME.csv: every series' points in data units, one row a point. */
static int write_csv(const char *dir, const struct item *it, const struct plot *p,
                     struct item_result *res, struct ap_err *err)
{
    size_t cap = 64, len = 0;
    for (size_t i = 0; i < p->series.n; i++)
        cap += p->series.v[i].n * (strlen(p->series.v[i].name) + 56);
    char *buf = ap_malloc(cap);
    len += (size_t)snprintf(buf, cap, "series,panel,x,y\n");
    for (size_t i = 0; i < p->series.n; i++) {
        const struct plot_series *se = &p->series.v[i];
        for (size_t k = 0; k < se->n; k++)
            if (isfinite(se->x[k]) && isfinite(se->y[k]))
                len += (size_t)snprintf(buf + len, cap - len, "%s,%d,%.17g,%.17g\n", se->name,
                                        se->panel, se->x[k], se->y[k]);
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.csv", dir, it->name);
    int rc = atomic_write(path, buf, len, err);
    free(buf);
    if (!rc) {
        size_t n = strlen(it->name) + 5;
        res->csv = ap_malloc(n);
        snprintf(res->csv, n, "%s.csv", it->name);
    }
    return rc;
}

/* Model, layout, simplification and rendering of one figure; the PNG goes
 * to the writer. */
static int render_figure(const struct scene *s, const struct item *it, const char *dir,
                         struct renderer *rd, struct writer *wr, struct run_state *fc,
                         const struct run_opts *o, struct item_result *res, struct ap_err *err)
{
    double t0 = now_ms();
    struct plot plot;
    struct fig_opts fo;
    struct dlist dl;
    if (lay_out(s, it, fc, o, 0, &plot, &fo, &dl, res, err))
        return -1;
    if (it->opts.csv && write_csv(dir, it, &plot, res, err)) {
        plot_free(&plot);
        dl_free(&dl);
        return -1;
    }
    plot_free(&plot);
    double t2 = now_ms();
    size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
    unsigned char *rgba = writer_buffer(wr, bytes);
    int rc = render_dlist(rd, &dl, rgba, err);
    dl_free(&dl);
    if (rc) {
        free(rgba);
        return -1;
    }
    double t3 = now_ms();
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.png", dir, it->name);
    writer_submit(wr, frame_job(s, it, ap_strdup(path), rgba, "figure", res));
    size_t len = strlen(it->name) + 5;
    res->file = ap_malloc(len);
    snprintf(res->file, len, "%s.png", it->name);
    if (o->verbose) {
        fprintf(stderr, "%s: %s.png: model and layout %.1f ms, render %.1f ms\n", s->stem,
                it->name, t2 - t0, t3 - t2);
        verbose_series(res);
    }
    return 0;
}

static void result_free(struct item_result *r)
{
    quantities_free(&r->quantities);
    fig_report_free(&r->report);
    free(r->file);
    free(r->video);
    free(r->csv);
}

/* Lock a scene's output folder for this run (flock on the folder itself,
 * so no lock file is left behind): a second run on the same folder waits,
 * or with --no-wait fails at once. Returns the descriptor, or -1. */
static int lock_folder(const char *dir, const struct run_opts *o, struct ap_err *err)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        ap_fail(err, "%s: cannot open the folder: %s", dir, strerror(errno));
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) == 0)
        return fd;
    if (errno != EWOULDBLOCK) {
        ap_fail(err, "%s: cannot lock the folder: %s", dir, strerror(errno));
        close(fd);
        return -1;
    }
    if (o->no_wait) {
        ap_fail(err, "%s: another apogee run is writing this folder (--no-wait: not waiting)",
                dir);
        close(fd);
        return -1;
    }
    if (!o->quiet)
        fprintf(stderr, "apogee: %s: another apogee run is writing this folder; waiting\n", dir);
    if (flock(fd, LOCK_EX) != 0) {
        ap_fail(err, "%s: cannot lock the folder: %s", dir, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

/* Where ffmpeg is on PATH, or NULL. */
static char *find_program(const char *name)
{
    const char *path = getenv("PATH");
    if (!path)
        return NULL;
    char buf[4096];
    for (const char *p = path; *p;) {
        size_t len = strcspn(p, ":");
        snprintf(buf, sizeof buf, "%.*s/%s", (int)len, p, name);
        if (len && access(buf, X_OK) == 0)
            return ap_strdup(buf);
        p += len + (p[len] == ':');
    }
    return NULL;
}

/* Assemble dir/NAME/frame_*.png into dir/NAME.mp4 (H.264, yuv420p) through
 * a temporary file, so a failed ffmpeg leaves no broken video behind. */
static int make_video(const char *ffmpeg, const char *dir, const struct item *it,
                      struct ap_err *err)
{
    char in[4200], out[4200], tmp[4300], rate[32];
    snprintf(in, sizeof in, "%s/%s/frame_%%05d.png", dir, it->name);
    snprintf(out, sizeof out, "%s/%s.mp4", dir, it->name);
    snprintf(tmp, sizeof tmp, "%s/.%s.mp4.tmp-%ld", dir, it->name, (long)getpid());
    snprintf(rate, sizeof rate, "%.9g", it->fps);
    char *argv[] = {(char *)ffmpeg, "-y", "-loglevel", "error", "-framerate", rate,
                    "-i", in, "-c:v", "libx264", "-pix_fmt", "yuv420p",
                    "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-r", rate, "-f", "mp4",
                    tmp, NULL};
    pid_t pid;
    if (posix_spawn(&pid, ffmpeg, NULL, NULL, argv, environ) != 0)
        return ap_fail(err, "%s: cannot run %s: %s", out, ffmpeg, strerror(errno));
    int st;
    if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        unlink(tmp);
        return ap_fail(err, "%s: ffmpeg failed (see its message above)", out);
    }
    if (rename(tmp, out) != 0) {
        unlink(tmp);
        return ap_fail(err, "%s: cannot rename into place: %s", out, strerror(errno));
    }
    return 0;
}

int pipeline_run(const struct scene *scenes, size_t n, const struct run_opts *o,
                 struct ap_diag *diag)
{
    struct ap_err err;
    struct renderer *rd;
    if (render_create(&rd, &err)) {
        ap_diag_add(diag, "apogee: %s", err.msg);
        return -1;
    }
    if (o->verbose)
        fprintf(stderr, "apogee: %s\n", render_describe(rd));
    struct writer *wr;
    if (writer_start(&wr, o->jobs, "apogee " APOGEE_VERSION, &err)) {
        ap_diag_add(diag, "apogee: %s", err.msg);
        render_destroy(rd);
        return -1;
    }
    struct run_state fc = {0};
    int failed = 0;
    struct item_result **results = ap_calloc(n ? n : 1, sizeof *results);
    size_t *counts = ap_calloc(n ? n : 1, sizeof *counts);
    char (*dirs)[4096] = ap_calloc(n ? n : 1, sizeof *dirs);
    int *locks = ap_calloc(n ? n : 1, sizeof *locks);
    for (size_t si = 0; si < n; si++)
        locks[si] = -1;
    for (size_t si = 0; si < n; si++) {
        const struct scene *s = &scenes[si];
        snprintf(dirs[si], sizeof dirs[si], "%s/%s", o->out, s->stem);
        results[si] = ap_calloc(s->nitems ? s->nitems : 1, sizeof **results);
        int any = 0;
        for (size_t i = 0; i < s->nitems; i++)
            any |= pipeline_selected(o, s->items[i].name);
        if (!any)
            continue;
        if (mkdir_p(dirs[si], &err)) {
            ap_diag_add(diag, "apogee: %s", err.msg);
            failed = 1;
            continue;
        }
        if ((locks[si] = lock_folder(dirs[si], o, &err)) < 0) {
            ap_diag_add(diag, "apogee: %s", err.msg);
            failed = 1;
            continue;
        }
        remove_stale_frames(dirs[si], -1); /* a killed run's temporary figures */
        for (size_t i = 0; i < s->nitems; i++) {
            const struct item *it = &s->items[i];
            if (!pipeline_selected(o, it->name))
                continue;
            struct item_result *res = &results[si][counts[si]];
            memset(res, 0, sizeof *res);
            res->item = it;
            int rc = it->kind == ITEM_ANIMATION
                         ? render_animation(s, it, dirs[si], rd, wr, &fc, o, res, &err)
                         : render_figure(s, it, dirs[si], rd, wr, &fc, o, res, &err);
            if (rc) {
                ap_diag_add(diag, "%s:%d: [%s %s] %s", s->path, it->line,
                            it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name,
                            err.msg);
                /* Its slot stays: queued frames still point at its status. */
                res->render_failed = 1;
                failed = 1;
            }
            counts[si]++;
        }
    }
    /* Videos and summaries last: they use and describe files now in place.
     * An item whose files could not all be written is reported once, and
     * left out of its summary. */
    if (writer_finish(wr))
        failed = 1;
    for (size_t si = 0; si < n; si++) {
        size_t kept = 0;
        for (size_t i = 0; i < counts[si]; i++) {
            struct item_result *res = &results[si][i];
            const struct item *it = res->item;
            if (res->render_failed) {
                result_free(res);
                continue;
            }
            if (res->files.failed) {
                const char *kind = it->kind == ITEM_ANIMATION ? "animation" : "figure";
                if (res->files.failed > 1)
                    ap_diag_add(diag, "%s:%d: [%s %s] %s (and %d more files)", scenes[si].path,
                                it->line, kind, it->name, res->files.first,
                                res->files.failed - 1);
                else
                    ap_diag_add(diag, "%s:%d: [%s %s] %s", scenes[si].path, it->line, kind,
                                it->name, res->files.first);
                result_free(res);
                continue;
            }
            if (!o->quiet && !o->verbose)
                printf("%s/%s\n", dirs[si], res->file);
            results[si][kept++] = *res;
        }
        counts[si] = kept;
    }
    char *ffmpeg = o->video ? find_program("ffmpeg") : NULL;
    int told = 0;
    for (size_t si = 0; o->video && si < n; si++)
        for (size_t i = 0; i < counts[si]; i++) {
            struct item_result *res = &results[si][i];
            if (res->item->kind != ITEM_ANIMATION)
                continue;
            if (!ffmpeg) {
                if (!told)
                    fc.warnings++;
                if (!told++)
                    fprintf(stderr, "apogee: --video: ffmpeg is not installed (apt-get install "
                            "ffmpeg); the frames are written as usual\n");
                continue;
            }
            if (make_video(ffmpeg, dirs[si], res->item, &err)) {
                ap_diag_add(diag, "apogee: %s", err.msg);
                failed = 1;
                continue;
            }
            size_t len = strlen(res->item->name) + 5;
            res->video = ap_malloc(len);
            snprintf(res->video, len, "%s.mp4", res->item->name);
            if (!o->quiet)
                printf("%s/%s\n", dirs[si], res->video);
        }
    free(ffmpeg);
    for (size_t si = 0; si < n; si++) {
        if (counts[si] && summary_write(dirs[si], &scenes[si], results[si], counts[si], &err)) {
            ap_diag_add(diag, "apogee: %s", err.msg);
            failed = 1;
        }
        for (size_t i = 0; i < counts[si]; i++)
            result_free(&results[si][i]);
        free(results[si]);
    }
    free(results);
    free(counts);
    free(dirs);
    for (size_t si = 0; si < n; si++)
        if (locks[si] >= 0)
            close(locks[si]); /* releases the lock */
    free(locks);
    for (int i = 0; i < fc.n; i++) {
        text_font_close(fc.font[i]);
        free(fc.pattern[i]);
    }
    render_destroy(rd);
    if (fc.warnings && o->strict) {
        ap_diag_add(diag, "apogee: --strict: %d warning%s (above) make%s this run fail",
                    fc.warnings, fc.warnings == 1 ? "" : "s", fc.warnings == 1 ? "s" : "");
        failed = 1;
    }
    return failed ? -1 : 0;
}
