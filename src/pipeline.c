/* Running the stages for every item, in order, on one GL context. */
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

void pipeline_fig_opts(const struct render_opts *ro, struct font *font, int animated,
                       struct layout_opts *fo)
{
    *fo = (struct layout_opts){
        .width = ro->width, .height = ro->height, .dpi = ro->dpi, .font = font,
        .font_pt = scene_font_pt(ro), .animated = animated,
        .legend = (enum layout_legend)ro->legend, .markers = (enum layout_markers)ro->markers,
        .grid = ro->grid, .has_xlim = ro->has_xlim, .has_ylim = ro->has_ylim,
        .xlim = {ro->xlim[0], ro->xlim[1]}, .ylim = {ro->ylim[0], ro->ylim[1]},
        .xlabel = ro->xlabel, .ylabel = ro->ylabel, .no_title = ro->no_title,
    };
    for (int i = 0; i < ro->nlabels && i < LAYOUT_LABELS_MAX; i++)
        fo->legend_labels[fo->n_legend_labels++] = ro->labels + ro->label_at[i];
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
                          utf8_sanitize(source), it->opts.png_level, NULL, NULL};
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
static unsigned figure_formats(const struct item *it, const struct run_opts *o)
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
    unsigned formats = figure_formats(it, o);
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

static void warn(const struct scene *s, const struct item *it, struct run_state *fc,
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
        warn(s, it, fc, o, plot->note);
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
        warn(s, it, fc, o, rep->warnings.v[i]);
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
static int render_each(const struct scene *s, const struct item *it, struct stage *st,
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
                            : "an animation may take (README, Limits)");
                bad = 1;
                continue;
            }
            it->frames = (int)frames;
        }
    return bad ? -1 : 0;
}

/* An animation: the still layer is laid out and drawn once; each frame
 * draws only the trails and balls over it, and goes to the encoders. */
static int render_animation(const struct scene *s, const struct item *it, struct stage *st,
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
    size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
    struct pngframes_cache *cache = pngframes_cache_new(it->opts.width, it->opts.height);
    for (int i = (int)res->first; i < (int)res->last; i++) {
        double tau = frame_time(it, t_end, i);
        layout_frame(&plot, &res->report, &fo, &trails, tau, &dl);
        rdp_dlist(&dl, it->opts.tolerance, NULL);
        unsigned char *rgba = writer_buffer(wr, bytes);
        rc = render_over_base(rd, &dl, rgba, err);
        dlist_free(&dl);
        if (rc) {
            writer_release(wr, rgba);
            layout_trails_free(&trails);
            pngframes_cache_release(cache);
            plot_free(&plot);
            return -1;
        }
        char rel[SCENE_NAME_MAX + 32];
        snprintf(rel, sizeof rel, "%s/frame_%05d.png", it->name, i);
        writer_submit(wr, frame_job(s, it, st, rel, rgba, res, cache));
        int done = i + 1 - (int)res->first, total = (int)(res->last - res->first);
        if (o->progress)
            show_progress(&pr, what, done, total, done == total);
    }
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
static int render_figure(const struct scene *s, const struct item *it, struct stage *st,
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
static int make_videos(const struct scene *s, struct stage *st, const char *ffmpeg,
                       struct run_state *fc, const struct run_opts *o, struct item_result *r,
                       struct ap_err *err)
{
    const struct item *it = r->item;
    unsigned want = ffmpeg ? video_wanted(it, o->video) : 0;
    if (!want) {
        if (!it->keep_frames) {
            const char *msg = "keep_frames = no needs a video (a video key or --video); "
                              "the frames are kept";
            warn(s, it, fc, o, msg);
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

/* What a run shares across its scenes. */
struct run_ctx {
    const struct run_opts *o;
    struct renderer *rd;
    struct writer *wr;
    struct run_state fc;
    char *ffmpeg;
    char plan[65]; /* --shard: the digest of the plan every shard computes */
};

static const char *kind_of(const struct item *it)
{
    return it->kind == ITEM_ANIMATION ? "animation" : "figure";
}

/* The digest of everything item it's files depend on: what the scene file
 * says of it (it->inputs), where the file is (the PNG Source and the
 * summary name it), apogee's version, the font file's bytes, the GL
 * renderer that draws the pixels, and the options of this run that change
 * a figure's files. */
static void item_inputs(const struct scene *s, const struct item *it, const struct run_opts *o,
                        const char *font_sha, const char *gl, char hex[65])
{
    char buf[1024];
    int n = snprintf(buf, sizeof buf, "%s\n%s\n%s\n%s\n", it->inputs, APOGEE_VERSION, font_sha,
                     gl);
    if (it->kind == ITEM_FIGURE && n > 0 && (size_t)n < sizeof buf)
        snprintf(buf + n, sizeof buf - (size_t)n, "formats %u csv %d epoch %lld\n",
                 figure_formats(it, o), it->opts.csv || o->csv, o->epoch);
    struct sha256 h;
    sha256_init(&h);
    sha256_update(&h, buf, strlen(buf));
    sha256_update(&h, s->source, strlen(s->source) + 1);
    unsigned char d[32];
    sha256_final(&h, d);
    sha256_hex(d, hex);
}

/* What draws the pixels: the renderer and its version, without the
 * context's API ("OSMesa: " or "EGL: "), which gives the same pixels. */
static const char *gl_pixels(const struct renderer *rd)
{
    const char *d = render_describe(rd), *colon = strstr(d, ": ");
    return colon ? colon + 2 : d;
}

/* Whether the old run's files of it are what this run would write: the
 * inputs it recorded are r's, and every file is there as it recorded it.
 * With --video an animation also needs its video. Its recorded warnings
 * count as this run's, for --strict. */
static int up_to_date(const struct scene *s, const struct item *it, struct run_ctx *rc,
                      const struct summary_old *old, int old_dir, const char *inputs)
{
    const struct run_opts *o = rc->o;
    if (o->force || old_dir < 0 || !summary_old_current(old, it->name, inputs, old_dir))
        return 0;
    /* A video this run makes must be one the old run made for it (--video
     * is not among the inputs). */
    unsigned want = rc->ffmpeg ? video_wanted(it, o->video) : 0;
    for (int v = 0; v < VIDEO_COUNT; v++) {
        char video[SCENE_NAME_MAX + 8];
        snprintf(video, sizeof video, "%s.%s", it->name, scene_video_ext[v]);
        const char *owner = (want & (1u << v)) ? summary_old_owner(old, video) : it->name;
        if (!owner || strcmp(owner, it->name) != 0)
            return 0;
    }
    const char *w[8];
    size_t nw = summary_old_warnings(old, it->name, w, 8);
    for (size_t i = 0; i < nw && i < 8; i++)
        warn(s, it, &rc->fc, o, w[i]);
    rc->fc.warnings += nw > 8 ? (int)(nw - 8) : 0;
    if (o->verbose)
        fprintf(stderr, "%s/%s: up to date\n", s->stem, it->name);
    return 1;
}

/* What stage_carry asks of a run: which of the old folder's entries stay. */
struct carry {
    const struct scene *s;
    const struct summary_old *old;
    const unsigned char *rendered; /* by item index: this run wrote its files */
    struct run_state *fc;
    const struct run_opts *o;
    const char *real;
};

/* An entry of the old folder stays unless apogee wrote it (the old summary
 * lists it) for an item this run rendered again or that the scene no
 * longer has. Everything else stays: other items' files (--only, up to
 * date) and whatever somebody put in the folder. */
static int carry_entry(const char *name, int taken, void *ctx)
{
    struct carry *c = ctx;
    const char *owner = summary_old_owner(c->old, name);
    if (!owner) {
        if (taken) {
            c->fc->warnings++;
            if (pipeline_loud(c->o))
                fprintf(stderr, "apogee: warning: %s/%s was not written by apogee; this "
                        "run's file of that name replaces it\n", c->real, name);
        }
        return 1;
    }
    for (size_t i = 0; i < c->s->nitems; i++)
        if (strcmp(c->s->items[i].name, owner) == 0)
            return !c->rendered[i];
    return 0;
}

/* The most bytes a summary.json of scene s holds: some kB an item and an
 * item's combination, with room to spare (16 MB more: a real one is a few
 * hundred kB; a 60 MB array appended to one cost 3.6 GB to parse, and a
 * larger file is not read; the parse is bounded by SUMMARY_NODES_MAX
 * too). */
static size_t summary_cap(const struct scene *s)
{
    size_t cap = 16u << 20;
    for (size_t i = 0; i < s->nitems; i++)
        cap += 64u * 1024 + (s->items[i].sweep.count + 1) * 8u * 1024;
    return cap;
}

/* Render the selected items of one scene that are not up to date into a
 * stage, carry over the rest of the folder, and swap it in only when every
 * file is written: any failure leaves OUT/SCENE as it was. */
static int run_scene(struct run_ctx *rc, const struct scene *s, const struct share *sh,
                     struct ap_diag *diag)
{
    const struct run_opts *o = rc->o;
    int any = 0;
    for (size_t i = 0; i < s->nitems; i++)
        any |= pipeline_selected(o, s->items[i].name);
    if (!any)
        return 0;
    /* A shard writes a folder of its own, with its part of the summary;
     * the last to finish joins them all into OUT/SCENE (output/merge.h). */
    char stem[STAGE_STEM_MAX + 64], part[STAGE_STEM_MAX + 64];
    int sharded = o->shard_n > 0;
    snprintf(stem, sizeof stem, "%s", s->stem);
    if (sharded) {
        snprintf(stem, sizeof stem, "%s.shard-%d-of-%d", s->stem, o->shard_k, o->shard_n);
        snprintf(part, sizeof part, "summary.shard-%d-of-%d.json", o->shard_k, o->shard_n);
    }
    struct stage st;
    struct ap_err err;
    if (stage_open(&st, o->out, stem, o->no_wait, o->quiet, &err)) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        stage_abort(&st);
        stage_close(&st);
        return -1;
    }
    char *old_text = sharded ? NULL : stage_old_summary(&st, summary_cap(s));
    struct summary_old *old = summary_old_parse(old_text);
    int unreadable = old_text && !summary_old_readable(old);
    free(old_text);
    if (unreadable && o->nonly) {
        /* The items --only leaves out would lose their entries. */
        err_diag_add(diag, "%s:0: %s/summary.json cannot be read (not a summary apogee "
                    "wrote: invalid JSON, a NUL or a lone surrogate), so the items --only "
                    "leaves out cannot keep their entries; run without --only to render "
                    "them all", s->path, st.real);
        summary_old_free(old);
        stage_abort(&st);
        stage_close(&st);
        return -1;
    }
    if (unreadable) {
        rc->fc.warnings++;
        if (pipeline_loud(o))
            fprintf(stderr, "%s:0: warning: %s/summary.json cannot be read (not a summary "
                    "apogee wrote); every item is rendered again\n", s->path, st.real);
    }
    struct item_result *res = mem_calloc(s->nitems, sizeof *res);
    unsigned char *rendered = mem_calloc(s->nitems ? s->nitems : 1, 1);
    size_t n = 0;
    int failed = 0;
    for (size_t i = 0; i < s->nitems; i++) {
        const struct item *it = &s->items[i];
        if (!pipeline_selected(o, it->name) || !sh[i].mine)
            continue;
        struct item_result *r = &res[n];
        r->item = it;
        r->first = sh[i].first;
        r->last = sh[i].last;
        const struct font *font = pipeline_font(&rc->fc, s, it, o, &err);
        if (font) {
            item_inputs(s, it, o, pipeline_font_digest(&rc->fc, font), gl_pixels(rc->rd), r->inputs);
            if (!sharded && up_to_date(s, it, rc, old, st.old_fd, r->inputs)) {
                r->item = NULL;
                continue;
            }
        }
        n++;
        rendered[i] = 1;
        int each = it->sweep.nkeys && (it->sweep.mode == SWEEP_SEPARATE ||
                                       it->sweep.mode == SWEEP_FRAMES);
        int bad = !font ? -1
                  : each ? render_each(s, it, &st, rc->rd, rc->wr, &rc->fc, o, r, &err)
                  : it->kind == ITEM_ANIMATION
                      ? render_animation(s, it, &st, rc->rd, rc->wr, &rc->fc, o, r, &err)
                      : render_figure(s, it, &st, rc->rd, rc->wr, &rc->fc, o, r, &err);
        if (bad) {
            err_diag_add(diag, "%s:%d: [%s %s] %s", s->path, it->line, kind_of(it), it->name,
                        err.msg);
            /* Its slot stays: queued frames still point at its status. */
            r->render_failed = 1;
            failed = 1;
        }
    }
    writer_wait(rc->wr);
    for (size_t i = 0; i < n; i++) {
        const struct item_result *r = &res[i];
        if (r->files.failed > 1)
            err_diag_add(diag, "%s:%d: [%s %s] %s (and %d more files)", s->path, r->item->line,
                        kind_of(r->item), r->item->name, r->files.first, r->files.failed - 1);
        else if (r->files.failed)
            err_diag_add(diag, "%s:%d: [%s %s] %s", s->path, r->item->line, kind_of(r->item),
                        r->item->name, r->files.first);
        failed |= r->files.failed > 0;
        if (o->verbose && r->item->kind == ITEM_ANIMATION && r->files.encoded)
            fprintf(stderr, "%s/%s: %d frames encoded in %.1f ms of CPU a frame\n", s->stem,
                    r->item->name, r->files.encoded, r->files.encode_ms / r->files.encoded);
    }
    /* A shard makes no video: the join does, from all the frames. */
    for (size_t i = 0; i < n && !failed && !sharded; i++) {
        struct item_result *r = &res[i];
        if (r->item->kind != ITEM_ANIMATION)
            continue;
        if (make_videos(s, &st, rc->ffmpeg, &rc->fc, o, r, &err)) {
            err_diag_add(diag, "%s:%d: [animation %s] %s", s->path, r->item->line,
                        r->item->name, err.msg);
            failed = 1;
            break;
        }
    }
    struct carry carry = {s, old, rendered, &rc->fc, o, st.real};
    if (!failed && !sharded && stage_carry(&st, carry_entry, &carry, &err)) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        failed = 1;
    }
    if (!failed && (sharded ? summary_write_part(&st, part, s, res, n, o->shard_k, o->shard_n,
                                                 rc->plan, &err)
                            : summary_write(&st, s, res, n, old, &err))) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        failed = 1;
    }
    if (!failed && stage_commit(&st, &err)) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        failed = 1;
    }
    if (failed) {
        stage_abort(&st);
        err_diag_add(diag, "%s:0: %s is left as it was: nothing of this run was put in place",
                    s->path, st.real);
    }
    for (size_t i = 0; i < n; i++) {
        if (!failed && !o->quiet && !o->verbose) {
            if (res[i].file)
                printf("%s/%s\n", st.real, res[i].file);
            for (size_t k = 0; k < res[i].more.n; k++)
                printf("%s/%s\n", st.real, res[i].more.v[k]);
        }
        pipeline_result_free(&res[i]);
    }
    free(res);
    free(rendered);
    summary_old_free(old);
    stage_close(&st);
    if (!failed && sharded) {
        int m = merge_scene(o->out, s->stem, o->shard_n, o->video ? rc->ffmpeg : NULL,
                            o->quiet, 1, &err);
        if (m < 0) {
            err_diag_add(diag, "%s:0: %s", s->path, err.msg);
            failed = 1;
        } else if (m > 0 && !o->quiet) {
            printf("%s/%s: joined %d shard%s\n", o->out, s->stem, o->shard_n,
                   o->shard_n == 1 ? "" : "s");
        }
    }
    return failed ? -1 : 0;
}

int pipeline_run(const struct scene *scenes, size_t n, struct run_opts *o,
                 struct ap_diag *diag)
{
    struct ap_err err;
    struct run_ctx rc = {.o = o};
    struct render_start *gl = o->gl_start;
    o->gl_start = NULL;
    if (writer_start(&rc.wr, o->jobs, "apogee " APOGEE_VERSION, &err)) {
        err_diag_add(diag, "apogee: %s", err.msg);
        if (gl && !render_start_finish(gl, &rc.rd, &err))
            render_destroy(rc.rd);
        return -1;
    }
    /* While the context starts on its thread: the first PNG's buffers. */
    for (size_t si = 0, done = 0; si < n && !done; si++)
        for (size_t i = 0; i < scenes[si].nitems && !done; i++) {
            const struct item *it = &scenes[si].items[i];
            if (pipeline_selected(o, it->name) &&
                (it->kind == ITEM_ANIMATION || (figure_formats(it, o) & (1u << FORMAT_PNG)))) {
                writer_reserve(rc.wr, (size_t)it->opts.width * (size_t)it->opts.height * 4);
                done = 1;
            }
        }
    if (gl ? render_start_finish(gl, &rc.rd, &err) : render_create(&rc.rd, &err)) {
        err_diag_add(diag, "apogee: %s", err.msg);
        writer_finish(rc.wr);
        return -1;
    }
    if (o->verbose)
        fprintf(stderr, "apogee: %s\n", render_describe(rc.rd));
    /* ffmpeg when a selected animation makes a video (pipeline_check has
     * made sure it is there). */
    int videos = 0;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++)
            videos |= pipeline_selected(o, scenes[si].items[i].name) &&
                      video_wanted(&scenes[si].items[i], o->video);
    rc.ffmpeg = videos ? video_find_ffmpeg() : NULL;
    int failed = 0;
    struct share **sh = shares_plan(scenes, n, o->shard_k, o->shard_n, o->formats);
    /* The plan's digest: shards join only when they cut the same line. */
    struct sha256 h;
    sha256_init(&h);
    char buf[64];
    snprintf(buf, sizeof buf, "%d shards formats %u", o->shard_n, o->formats);
    sha256_update(&h, buf, strlen(buf) + 1);
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++)
            sha256_update(&h, scenes[si].items[i].inputs, 64);
    unsigned char d[32];
    sha256_final(&h, d);
    sha256_hex(d, rc.plan);
    for (size_t si = 0; si < n; si++)
        failed |= run_scene(&rc, &scenes[si], sh[si], diag) != 0;
    shares_free(sh, n);
    writer_finish(rc.wr);
    free(rc.ffmpeg);
    for (int i = 0; i < rc.fc.n; i++) {
        font_close(rc.fc.font[i]);
        free(rc.fc.pattern[i]);
    }
    render_destroy(rc.rd);
    if (rc.fc.warnings && o->strict) {
        err_diag_add(diag, "apogee: --strict: %d warning%s (above) make%s this run fail",
                    rc.fc.warnings, rc.fc.warnings == 1 ? "" : "s",
                    rc.fc.warnings == 1 ? "s" : "");
        failed = 1;
    }
    return failed ? -1 : 0;
}
