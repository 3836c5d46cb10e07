/* Rendering one item: its figure (and each of a sweep's figures), or its
 * animation's frames, laid out, drawn and queued to the encoders; and the
 * videos made of the frames. pipeline.c runs these for every item of a
 * scene, in order. */
#include "pipeline.h"
#include "pipeline_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <stdarg.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "apogee_config.h"
#include "core/sha256.h"
#include "core/utf8.h"
#include "figure/layout.h"
#include "output/csv.h"
#include "output/depfile.h"
#include "output/merge.h"
#include "output/shares.h"
#include "output/stage.h"
#include "output/summary.h"
#include "output/video.h"
#include "output/writer.h"
#include "render/render.h"
#include "simplify/rdp.h"
#include "sweep/sweep.h"
#include "task/task.h"
#include "text/font.h"
#include "vector/vector.h"
#include "core/mem.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* A PNG job for file `rel` of the stage. */
static struct writer_job writer_job(const struct scene *s, const struct item *it, struct stage *st,
                              const char *rel, unsigned char *rgba, struct item_result *res)
{
    char source[1024], shown[4400];
    snprintf(source, sizeof source, "%s [%s %s]", s->source,
             it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name);
    struct writer_job job = {&res->files, st->fd, mem_strdup(rel),
                          mem_strdup(stage_shown(st, rel, shown, sizeof shown)), rgba,
                          it->opts.width, it->opts.height, it->opts.dpi,
                          utf8_sanitize(source), it->opts.png_level, NULL, NULL, 0, NULL};
    return job;
}

/* A job for an animation frame: with zlib's fast levels (png_level 1 to
 * 3, the frames' default) it reuses the bands the cache holds. */
static struct writer_job frame_job(const struct scene *s, const struct item *it,
                                   struct stage *st, const char *rel, unsigned char *rgba,
                                   struct item_result *res, struct pngframes_cache *cache)
{
    struct writer_job job = writer_job(s, it, st, rel, rgba, res);
    if (cache && it->opts.png_level <= 3)
        job.frames = pngframes_cache_hold(cache);
    return job;
}

/* The formats a figure of it is written in: --format's, or its own. */
unsigned pipeline_formats(const struct item *it, const struct run_opts *o)
{
    return o->formats ? o->formats : it->opts.formats;
}

/* A figure's files STEM.png, STEM.pdf, ... in its formats, from one laid
 * out and simplified list: the PNG rendered and queued to the encoders,
 * the vector files written whole into the stage. Each name goes to res
 * (the first as its file). */
static int write_figure(const struct scene *s, const struct item *it, struct stage *st,
                        struct renderer *rd, struct writer *wr, const struct run_opts *o,
                        const struct dlist *dl, const char *title, const char *alt,
                        const char *stem, struct item_result *res, struct ap_err *err)
{
    unsigned formats = pipeline_formats(it, o);
    for (int f = 0; f < FORMAT_COUNT; f++) {
        if (!(formats & (1u << f)))
            continue;
        char rel[SCENE_NAME_MAX + 200];
        snprintf(rel, sizeof rel, "%s.%s", stem, scene_format_ext[f]);
        if (f == FORMAT_PNG) {
            size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
            unsigned char *rgba = writer_buffer(wr, bytes);
            if (render_dlist(rd, dl, rgba, err)) {
                writer_release(wr, rgba);
                return -1;
            }
            struct writer_job job = writer_job(s, it, st, rel, rgba, res);
            job.description = alt ? utf8_sanitize(alt) : NULL;
            writer_submit(wr, job);
        } else {
            char source[1024];
            snprintf(source, sizeof source, "%s [figure %s]", s->source, it->name);
            char *subject = utf8_sanitize(source);
            double page[2];
            scene_page_pt(&it->opts, page);
            struct vector_doc doc = {page[0], page[1], it->opts.dpi, title, subject,
                                     "apogee " APOGEE_VERSION, o->epoch, alt};
            struct strbuf buf = {0};
            enum vector_format vf = f == FORMAT_PDF ? VECTOR_PDF
                                    : f == FORMAT_SVG ? VECTOR_SVG : VECTOR_EPS;
            int rc = vector_write(dl, vf, &doc, &buf, err);
            free(subject);
            if (!rc)
                rc = stage_write(st, rel, buf.s, buf.n, err);
            free(buf.s);
            if (rc)
                return -1;
        }
        if (!res->file)
            res->file = mem_strdup(rel);
        else
            vec_push(&res->more, mem_strdup(rel));
    }
    return 0;
}

static void verbose_series(const struct item_result *res)
{
    for (size_t i = 0; i < res->report.series.n; i++) {
        const struct layout_series *fs = &res->report.series.v[i];
        fprintf(stderr, "  series %-12s %7zu -> %5zu points (max deviation %.3f px)\n",
                fs->name, fs->points, fs->kept, fs->max_dev_px);
    }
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

void pipeline_warn(const struct scene *s, const struct item *it, struct run_state *fc,
                   const struct run_opts *o, const char *what)
{
    fc->warnings++;
    if (pipeline_loud(o))
        fprintf(stderr, "%s:%d: [%s %s] warning: %s\n", s->path, it->line,
                it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name, what);
}

/* The sweep's figures of it, one a combination, their quantities kept in
 * res; with shared 1 their panels span the same ranges. */
struct plot *pipeline_sweep_plots(const struct item *it, int shared, struct item_result *res,
                                  struct ap_err *err)
{
    size_t n = it->sweep.count;
    struct plot *plots = mem_calloc(n, sizeof *plots);
    res->swept = mem_calloc(n, sizeof *res->swept);
    if (sweep_build(it, shared, plots, res->swept, err)) {
        free(plots);
        free(res->swept);
        res->swept = NULL;
        return NULL;
    }
    res->nswept = n;
    return plots;
}

static void plots_free(struct plot *plots, size_t n)
{
    for (size_t i = 0; i < n; i++)
        plot_free(&plots[i]);
    free(plots);
}

/* The content of it's one figure: its task's, or its sweep's overlay or
 * panels. */
int pipeline_item_plot(const struct item *it, struct plot *plot, struct item_result *res,
                       struct ap_err *err)
{
    if (!it->sweep.nkeys)
        return task_build(it->task, &it->params, it->args, it->title, plot, &res->quantities,
                          err);
    struct plot *plots = pipeline_sweep_plots(it, 0, res, err);
    if (!plots)
        return -1;
    sweep_combine(it, plots, plot);
    plots_free(plots, it->sweep.count);
    return 0;
}

static int paced(const struct item *it);

/* The figures of a separate sweep with the same axes, to flip through:
 * each is planned once (nothing drawn), and every panel then spans the
 * union of what its plans chose (a legend's headroom included) exactly. */
static void same_axes(const struct item *it, struct font *font, struct plot *plots,
                      size_t n)
{
    size_t np = plots[0].panels.n;
    double *u = mem_malloc((np ? np : 1) * 4 * sizeof *u);
    for (size_t pn = 0; pn < np; pn++) {
        u[4 * pn] = u[4 * pn + 2] = DBL_MAX;
        u[4 * pn + 1] = u[4 * pn + 3] = -DBL_MAX;
    }
    for (size_t i = 0; i < n; i++) {
        struct layout_opts fo;
        struct layout_report rep;
        struct ap_err e;
        pipeline_fig_opts(&it->opts, font, 0, &fo);
        plot_time_marks(&plots[i], it->opts.time_marks);
        plot_vectors(&plots[i], it->opts.vectors, it->opts.vector_labels);
        if (layout_figure(&plots[i], &fo, NULL, &rep, &e) == 0) {
            for (size_t pn = 0; pn < np && pn < rep.panels.n; pn++) {
                const struct layout_panel *f = &rep.panels.v[pn];
                double *b = &u[4 * pn];
                b[0] = fmin(b[0], fmin(f->x0, f->x1));
                b[1] = fmax(b[1], fmax(f->x0, f->x1));
                b[2] = fmin(b[2], fmin(f->y0, f->y1));
                b[3] = fmax(b[3], fmax(f->y0, f->y1));
            }
        }
        layout_report_free(&rep);
    }
    for (size_t i = 0; i < n; i++)
        for (size_t pn = 0; pn < np && pn < plots[i].panels.n; pn++) {
            struct plot_panel *pp = &plots[i].panels.v[pn];
            const double *b = &u[4 * pn];
            if (pp->bare || pp->own_view || !(b[1] > b[0]) || !(b[3] > b[2]))
                continue;
            pp->has_lim = 1;
            memcpy(pp->lim, b, sizeof pp->lim);
        }
    free(u);
}

/* Layout of plot (its warnings printed) and simplification of the picture;
 * on failure plot is released. */
static int lay_out_plot(const struct scene *s, const struct item *it, struct run_state *fc,
                        const struct run_opts *o, struct font *font, int animated,
                        struct plot *plot, struct layout_opts *fo, struct dlist *dl,
                        struct layout_report *rep, struct ap_err *err)
{
    if (plot->note)
        pipeline_warn(s, it, fc, o, plot->note);
    plot_time_marks(plot, it->opts.time_marks);
    plot_vectors(plot, it->opts.vectors, it->opts.vector_labels);
    if (animated) {
        /* The clock: where the task put it (a globe's corner), else in
         * the main panel's; clock = off takes it away. */
        if (!plot->clock)
            plot->clock_panel = plot->main_panel;
        plot->clock = it->clock || it->readout;
        plot->readout = it->readout;
        double t_end = layout_time_end(plot);
        plot->clock_step = paced(it) ? it->speed / it->fps
                           : it->frames > 1 ? t_end / (it->frames - 1) : 0;
    }
    pipeline_fig_opts(&it->opts, font, animated, fo);
    fo->reveal = animated && it->reveal;
    if (layout_figure(plot, fo, dl, rep, err)) {
        plot_free(plot);
        return -1;
    }
    for (size_t i = 0; i < rep->warnings.n; i++)
        pipeline_warn(s, it, fc, o, rep->warnings.v[i]);
    rdp_dlist(dl, it->opts.tolerance, rep);
    return 0;
}

/* The alternative text of it's figure plot: the scene's `alt`, or one
 * from what the plot shows (after layout: its arrows' legend entries). */
static char *item_alt(const struct item *it, const struct plot *plot)
{
    return *it->opts.alt ? mem_strdup(it->opts.alt) : plot_alt_text(plot);
}

/* The stages every item shares: font, the task's run and figure content
 * (with its warning, if any), layout and simplification of the still
 * picture. On success the caller owns plot and dl. */
static int lay_out(const struct scene *s, const struct item *it, struct run_state *fc,
                   const struct run_opts *o, int animated, struct plot *plot,
                   struct layout_opts *fo, struct dlist *dl, struct item_result *res,
                   struct ap_err *err)
{
    struct font *font = pipeline_font(fc, s, it, o, err);
    if (!font || pipeline_item_plot(it, plot, res, err))
        return -1;
    if (lay_out_plot(s, it, fc, o, font, animated, plot, fo, dl, &res->report, err))
        return -1;
    free(res->alt);
    res->alt = item_alt(it, plot);
    return 0;
}

/* One figure a combination of a sweep, with the same axes: separate
 * figures (NAME_theta-30.png, and .pdf ... in its formats), or an animation's frames with the values boxed in
 * a corner (NAME/frame_00000.png ...). The first combination's layout is
 * the one summary.json reports. */
int pipeline_render_each(const struct scene *s, const struct item *it, struct stage *st,
                         struct renderer *rd, struct writer *wr, struct run_state *fc,
                         const struct run_opts *o, struct item_result *res, struct ap_err *err)
{
    struct font *font = pipeline_font(fc, s, it, o, err);
    if (!font)
        return -1;
    int frames = it->kind == ITEM_ANIMATION;
    if (frames && stage_mkdir(st, it->name, err))
        return -1;
    struct plot *plots = pipeline_sweep_plots(it, 1, res, err);
    if (!plots)
        return -1;
    size_t n = it->sweep.count, bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
    if (frames)
        for (size_t i = 0; i < n; i++)
            for (size_t pn = 0; pn < plots[i].panels.n; pn++)
                plots[i].panels.v[pn].no_headroom = 1; /* the axes stay still */
    else
        same_axes(it, font, plots, n);
    struct pngframes_cache *cache = frames ? pngframes_cache_new(it->opts.width, it->opts.height) : NULL;
    int rc = 0;
    for (size_t i = 0; i < n && !rc; i++) {
        /* A shard draws its frames only, but lays out the first for the
         * report every shard's summary gives. */
        int draw = !frames || (i >= res->first && i < res->last);
        if (!draw && i != 0)
            continue;
        char label[160], part[160], rel[SCENE_NAME_MAX + 200];
        if (frames) {
            sweep_label(it, i, label, sizeof label);
            plots[i].stamp = mem_strdup(label);
            snprintf(rel, sizeof rel, "%s/frame_%05zu.png", it->name, i);
        } else {
            sweep_file_part(it, i, part, sizeof part);
            snprintf(rel, sizeof rel, "%s_%s", it->name, part);
        }
        struct layout_opts fo;
        struct dlist dl;
        struct layout_report rep, *r = i == 0 ? &res->report : &rep;
        if (lay_out_plot(s, it, fc, o, font, 0, &plots[i], &fo, &dl, r, err)) {
            rc = -1;
            break;
        }
        char *alt = item_alt(it, &plots[i]);
        if (i == 0) {
            free(res->alt);
            res->alt = mem_strdup(alt);
        }
        if (!draw) {
            free(alt);
            dlist_free(&dl);
            continue;
        }
        if (frames) {
            unsigned char *rgba = writer_buffer(wr, bytes);
            rc = render_dlist(rd, &dl, rgba, err);
            if (rc)
                writer_release(wr, rgba);
            else
                writer_submit(wr, frame_job(s, it, st, rel, rgba, res, cache));
        } else {
            rc = write_figure(s, it, st, rd, wr, o, &dl, plots[i].title, alt, rel, res, err);
        }
        free(alt);
        dlist_free(&dl);
        if (i > 0)
            layout_report_free(&rep);
    }
    plots_free(plots, n);
    pngframes_cache_release(cache);
    if (!rc && frames)
        res->file = mem_strdup(it->name);
    return rc;
}


/* Whether the frames of it are paced by speed: seconds of motion a
 * second of video (neither frames nor duration given). */
static int paced(const struct item *it)
{
    return it->kind == ITEM_ANIMATION && it->speed > 0 && !it->frames_line &&
           !(it->duration > 0) && it->sweep.mode != SWEEP_FRAMES;
}

/* The time of frame i of it, whose flight ends at t_end: every speed / fps
 * seconds when paced, the last frame at t_end (the landing); else evenly
 * over the flight, the first frame the launch and the last the end. */
static double frame_time(const struct item *it, double t_end, int i)
{
    if (i >= it->frames - 1)
        return t_end;
    if (paced(it))
        return fmin(i * it->speed / it->fps, t_end);
    return t_end * i / (it->frames - 1);
}

int pipeline_resolve(struct scene *scenes, size_t n, struct ap_diag *diag)
{
    int bad = 0;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            struct item *it = &scenes[si].items[i];
            if (!paced(it))
                continue;
            struct plot plot;
            struct item_result res;
            struct ap_err err;
            memset(&res, 0, sizeof res);
            if (pipeline_item_plot(it, &plot, &res, &err)) {
                err_diag_add(diag, "%s:%d: [animation %s] %s", scenes[si].path, it->line,
                            it->name, err.msg);
                pipeline_result_free(&res);
                bad = 1;
                continue;
            }
            double t_end = layout_time_end(&plot);
            plot_free(&plot);
            pipeline_result_free(&res);
            /* A frame every speed / fps seconds; the last shows the landing
             * (less than a step after its slot), so the video lasts the
             * flight time to within one frame. */
            double frames = floor(t_end * it->fps / it->speed + 1e-9) + 1;
            double px = (double)it->opts.width * it->opts.height;
            if (frames > 100000 || px * frames > SCENE_MAX_ANIM_PX) {
                err_diag_add(diag, "%s:%d: [animation %s] speed: %g at %g fps makes %.0f frames "
                            "of the %.4g s flight, more than %s; raise speed or lower fps",
                            scenes[si].path, it->speed_line, it->name, it->speed, it->fps,
                            frames, t_end, frames > 100000 ? "100000"
                            : "an animation may take (docs/cli.md, Limits)");
                bad = 1;
                continue;
            }
            it->frames = (int)frames;
        }
    return bad ? -1 : 0;
}

/* An animation: the still layer is laid out and drawn once; each frame
 * draws only the trails and balls over it, and goes to the encoders. */
int pipeline_render_animation(const struct scene *s, const struct item *it, struct stage *st,
                              struct renderer *rd, struct writer *wr, struct run_state *fc,
                              const struct run_opts *o, struct item_result *res,
                              struct ap_err *err)
{
    struct plot plot;
    struct layout_opts fo;
    struct dlist dl;
    if (lay_out(s, it, fc, o, 1, &plot, &fo, &dl, res, err))
        return -1;
    int rc = render_base(rd, &dl, err);
    dlist_free(&dl);
    if (rc || stage_mkdir(st, it->name, err)) {
        plot_free(&plot);
        return -1;
    }
    struct layout_trails trails;
    layout_trails_map(&plot, &res->report, &trails);
    rdp_trails(&trails, it->opts.tolerance);
    double t_end = layout_time_end(&plot), t0 = now_ms();
    /* A sweep's frames are its combinations, not times. */
    res->t_end = it->sweep.mode == SWEEP_FRAMES ? NAN : t_end;
    res->frame_dt = paced(it) ? it->speed / it->fps
                  : it->frames > 1 ? t_end / (it->frames - 1) : 0;
    char what[256];
    snprintf(what, sizeof what, "%s/%s", s->stem, it->name);
    struct progress pr = {t0, 0, 0};
    struct pngframes_cache *cache = pngframes_cache_new(it->opts.width, it->opts.height);
    struct pipeline_frames frames;
    pipeline_frames_init(&frames, rd, wr, it->opts.width, it->opts.height);
    for (int i = (int)res->first; i < (int)res->last; i++) {
        double tau = frame_time(it, t_end, i);
        layout_frame(&plot, &res->report, &fo, &trails, tau, &dl);
        rdp_dlist(&dl, it->opts.tolerance, NULL);
        struct pipeline_frame fr;
        if (pipeline_frames_draw(&frames, i, &dl, &fr, err)) {
            pipeline_frames_free(&frames);
            layout_trails_free(&trails);
            pngframes_cache_release(cache);
            plot_free(&plot);
            return -1;
        }
        char rel[SCENE_NAME_MAX + 32];
        snprintf(rel, sizeof rel, "%s/frame_%05d.png", it->name, i);
        struct writer_job job = frame_job(s, it, st, rel, fr.rgba, res, cache);
        job.tag = fr.tag;
        job.band_keys = fr.band_keys;
        writer_submit(wr, job);
        int done = i + 1 - (int)res->first, total = (int)(res->last - res->first);
        if (o->progress)
            show_progress(&pr, what, done, total, done == total);
    }
    pipeline_frames_free(&frames);
    layout_trails_free(&trails);
    pngframes_cache_release(cache);
    plot_free(&plot);
    res->file = mem_strdup(it->name);
    if (o->verbose) {
        double ms = now_ms() - t0;
        fprintf(stderr, "%s: %d frames in %.0f ms (%.1f frames/s rendered; encoding "
                "continues on %d threads)\n", what, (int)(res->last - res->first), ms,
                (double)(res->last - res->first) / (ms / 1e3),
                o->jobs);
        verbose_series(res);
    }
    return 0;
}

/* Model, layout, simplification and rendering of one figure; the PNG goes
 * to the writer. */
int pipeline_render_figure(const struct scene *s, const struct item *it, struct stage *st,
                           struct renderer *rd, struct writer *wr, struct run_state *fc,
                           const struct run_opts *o, struct item_result *res, struct ap_err *err)
{
    double t0 = now_ms();
    struct plot plot;
    struct layout_opts fo;
    struct dlist dl;
    if (lay_out(s, it, fc, o, 0, &plot, &fo, &dl, res, err))
        return -1;
    if ((it->opts.csv || o->csv) && csv_write(st, it->name, it->task->name, &plot,
                                              it->opts.xlabel, it->opts.ylabel, err)) {
        plot_free(&plot);
        dlist_free(&dl);
        return -1;
    }
    if (it->opts.csv || o->csv) {
        char rel[SCENE_NAME_MAX + 8];
        snprintf(rel, sizeof rel, "%s.csv", it->name);
        res->csv = mem_strdup(rel);
    }
    double t2 = now_ms();
    int rc = write_figure(s, it, st, rd, wr, o, &dl, plot.title, res->alt, it->name, res, err);
    plot_free(&plot);
    dlist_free(&dl);
    if (rc)
        return -1;
    double t3 = now_ms();
    if (o->verbose) {
        fprintf(stderr, "%s: %s: model and layout %.1f ms, render %.1f ms\n", s->stem,
                res->file, t2 - t0, t3 - t2);
        verbose_series(res);
    }
    return 0;
}

void pipeline_result_free(struct item_result *r)
{
    quantity_free(&r->quantities);
    for (size_t i = 0; i < r->nswept; i++)
        quantity_free(&r->swept[i]);
    free(r->swept);
    for (size_t i = 0; i < r->more.n; i++)
        free(r->more.v[i]);
    vec_free(&r->more);
    layout_report_free(&r->report);
    free(r->file);
    free(r->csv);
    free(r->alt);
}

/* The frames of an unsharded run's animation r, NAME/frame_*.png in the
 * stage, into the videos it asks for (video_wanted), NAME.mp4 ... beside
 * them in the stage: a failed ffmpeg leaves nothing in the real folder.
 * Each video goes to r's files; with keep_frames = no the frames then go,
 * and the videos are all its files. Without a video the frames stay, with
 * a warning that summary.json records (an up-to-date rerun repeats it). */
int pipeline_make_videos(const struct scene *s, struct stage *st, const char *ffmpeg,
                         struct run_state *fc, const struct run_opts *o, struct item_result *r,
                         struct ap_err *err)
{
    const struct item *it = r->item;
    unsigned want = ffmpeg ? video_wanted(it, o->video) : 0;
    if (!want) {
        if (!it->keep_frames) {
            const char *msg = "keep_frames = no needs a video (a video key or --video); "
                              "the frames are kept";
            pipeline_warn(s, it, fc, o, msg);
            vec_push(&r->report.warnings, mem_strdup(msg));
        }
        return 0;
    }
    char frames[4400], out[4400], shown[4400], what[STAGE_STEM_MAX + SCENE_NAME_MAX + 16];
    char rel[SCENE_NAME_MAX + 16];
    stage_path(st, it->name, frames, sizeof frames);
    for (int v = 0; v < VIDEO_COUNT; v++) {
        if (!(want & (1u << v)))
            continue;
        snprintf(rel, sizeof rel, "%s.%s", it->name, scene_video_ext[v]);
        snprintf(what, sizeof what, "%s/%s", s->stem, rel);
        struct video_job job = {ffmpeg, frames, (int)r->last, it->fps, (enum scene_video)v,
                                it->crf, stage_path(st, rel, out, sizeof out),
                                stage_shown(st, rel, shown, sizeof shown),
                                o->progress ? what : NULL};
        if (video_encode(&job, err))
            return -1;
        vec_push(&r->more, mem_strdup(rel));
    }
    if (it->keep_frames)
        return 0;
    if (video_remove_frames(st->fd, it->name, stage_shown(st, it->name, shown, sizeof shown),
                            err))
        return -1;
    /* The first video in the folder's place: r's files are the videos. */
    free(r->file);
    r->file = r->more.v[0];
    memmove(r->more.v, r->more.v + 1, --r->more.n * sizeof *r->more.v);
    return 0;
}
