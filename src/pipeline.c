/* Running the stages for every item, in order, on one GL context. */
#include "pipeline.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "apogee_config.h"
#include "figure/layout.h"
#include "figure/recipe.h"
#include "output/summary.h"
#include "output/writer.h"
#include "render/render.h"
#include "simplify/rdp.h"
#include "text/font.h"

#define PNG_LEVEL 6

struct font_cache {
    char *pattern[16];
    struct text_font *font[16];
    int n;
};

static struct text_font *font_for(struct font_cache *fc, const char *pattern,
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
    if (sub && !o->quiet)
        fprintf(stderr, "apogee: warning: font '%s' is not installed; using '%s' (%s)\n",
                pattern, sub, text_font_path(f));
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

int pipeline_selected(const struct run_opts *o, const char *name)
{
    if (!o->nonly)
        return 1;
    for (size_t i = 0; i < o->nonly; i++)
        if (strcmp(o->only[i], name) == 0)
            return 1;
    return 0;
}

/* Model, layout, simplification and rendering of one figure; the PNG goes
 * to the writer. */
static int render_figure(const struct scene *s, const struct item *it, const char *dir,
                         struct renderer *rd, struct writer *wr, struct font_cache *fc,
                         const struct run_opts *o, struct item_result *res, struct ap_err *err)
{
    double t0 = now_ms();
    struct text_font *font = font_for(fc, it->opts.font, o, err);
    if (!font)
        return -1;
    struct plot plot;
    if (recipe_build(it, &plot, &res->quantities, err))
        return -1;
    if (plot.note && !o->quiet)
        fprintf(stderr, "%s:%d: [%s %s] warning: %s\n", s->path, it->line, "figure", it->name,
                plot.note);
    double t1 = now_ms();
    struct fig_opts fo = {it->opts.width, it->opts.height, it->opts.dpi, font};
    struct dlist dl;
    int rc = fig_layout(&plot, &fo, &dl, &res->report, err);
    plot_free(&plot);
    if (rc)
        return -1;
    simplify_dlist(&dl, it->opts.tolerance, &res->report);
    double t2 = now_ms();
    size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 3;
    unsigned char *rgb = ap_malloc(bytes);
    rc = render_dlist(rd, &dl, rgb, err);
    dl_free(&dl);
    if (rc) {
        free(rgb);
        return -1;
    }
    double t3 = now_ms();
    char path[4096], source[1024];
    snprintf(path, sizeof path, "%s/%s.png", dir, it->name);
    snprintf(source, sizeof source, "%s [figure %s]", s->path, it->name);
    struct png_job job = {ap_strdup(path), rgb, it->opts.width, it->opts.height, it->opts.dpi,
                          ap_strdup(source), PNG_LEVEL};
    writer_submit(wr, job);
    size_t len = strlen(it->name) + 5;
    res->file = ap_malloc(len);
    snprintf(res->file, len, "%s.png", it->name);
    if (o->verbose) {
        fprintf(stderr, "%s: %s.png: model %.1f ms, layout+rdp %.1f ms, render %.1f ms\n",
                s->stem, it->name, t1 - t0, t2 - t1, t3 - t2);
        for (size_t i = 0; i < res->report.series.n; i++) {
            const struct fig_series *fs = &res->report.series.v[i];
            fprintf(stderr, "  series %-12s %7zu -> %5zu points (max deviation %.3f px)\n",
                    fs->name, fs->points, fs->kept, fs->max_dev_px);
        }
    }
    return 0;
}

static void result_free(struct item_result *r)
{
    quantities_free(&r->quantities);
    fig_report_free(&r->report);
    free(r->file);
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
    struct font_cache fc = {0};
    int failed = 0;
    struct item_result **results = ap_calloc(n ? n : 1, sizeof *results);
    size_t *counts = ap_calloc(n ? n : 1, sizeof *counts);
    char (*dirs)[4096] = ap_calloc(n ? n : 1, sizeof *dirs);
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
        for (size_t i = 0; i < s->nitems; i++) {
            const struct item *it = &s->items[i];
            if (!pipeline_selected(o, it->name))
                continue;
            struct item_result *res = &results[si][counts[si]];
            memset(res, 0, sizeof *res);
            res->item = it;
            if (render_figure(s, it, dirs[si], rd, wr, &fc, o, res, &err)) {
                ap_diag_add(diag, "%s:%d: [figure %s] %s", s->path, it->line, it->name,
                            err.msg);
                result_free(res);
                failed = 1;
                continue;
            }
            counts[si]++;
            if (!o->quiet && !o->verbose)
                printf("%s/%s\n", dirs[si], res->file);
        }
    }
    /* Summaries last: they describe files that are now in place. */
    if (writer_finish(wr, diag))
        failed = 1;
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
    for (int i = 0; i < fc.n; i++) {
        text_font_close(fc.font[i]);
        free(fc.pattern[i]);
    }
    render_destroy(rd);
    return failed ? -1 : 0;
}
