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
                 pipeline_formats(it, o), it->opts.csv || o->csv, o->epoch);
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
        pipeline_warn(s, it, &rc->fc, o, w[i]);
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

/* The summary of the scene's previous run, for the items --only leaves
 * out and for up-to-date checks (NULL for a shard, which starts afresh).
 * Returns -1 when it cannot be read and --only needs it. */
static int scene_old_summary(struct run_ctx *rc, const struct scene *s, struct stage *st,
                             struct summary_old **old, struct ap_diag *diag)
{
    const struct run_opts *o = rc->o;
    char *old_text = o->shard_n ? NULL : stage_old_summary(st, summary_cap(s));
    *old = summary_old_parse(old_text);
    int unreadable = old_text && !summary_old_readable(*old);
    free(old_text);
    if (unreadable && o->nonly) {
        /* The items --only leaves out would lose their entries. */
        err_diag_add(diag, "%s:0: %s/summary.json cannot be read (not a summary apogee "
                    "wrote: invalid JSON, a NUL or a lone surrogate), so the items --only "
                    "leaves out cannot keep their entries; run without --only to render "
                    "them all", s->path, st->real);
        return -1;
    }
    if (unreadable) {
        rc->fc.warnings++;
        if (pipeline_loud(o))
            fprintf(stderr, "%s:0: warning: %s/summary.json cannot be read (not a summary "
                    "apogee wrote); every item is rendered again\n", s->path, st->real);
    }
    return 0;
}

/* Render each selected item of s that is not up to date (and is this
 * shard's) into st: res[0..*n) their results, rendered[i] set for item i.
 * Returns -1 when any failed (each error in diag), else 0. */
static int scene_items(struct run_ctx *rc, const struct scene *s, const struct share *sh,
                       struct stage *st, const struct summary_old *old, struct item_result *res,
                       unsigned char *rendered, size_t *nres, struct ap_diag *diag)
{
    const struct run_opts *o = rc->o;
    struct ap_err err;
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
            if (!o->shard_n && up_to_date(s, it, rc, old, st->old_fd, r->inputs)) {
                r->item = NULL;
                continue;
            }
        }
        n++;
        rendered[i] = 1;
        int each = it->sweep.nkeys && (it->sweep.mode == SWEEP_SEPARATE ||
                                       it->sweep.mode == SWEEP_FRAMES);
        int bad = !font ? -1
                  : each ? pipeline_render_each(s, it, st, rc->rd, rc->wr, &rc->fc, o, r, &err)
                  : it->kind == ITEM_ANIMATION
                      ? pipeline_render_animation(s, it, st, rc->rd, rc->wr, &rc->fc, o, r, &err)
                      : pipeline_render_figure(s, it, st, rc->rd, rc->wr, &rc->fc, o, r, &err);
        if (bad) {
            err_diag_add(diag, "%s:%d: [%s %s] %s", s->path, it->line, kind_of(it), it->name,
                        err.msg);
            /* Its slot stays: queued frames still point at its status. */
            r->render_failed = 1;
            failed = 1;
        }
    }
    *nres = n;
    return failed ? -1 : 0;
}

/* Wait for the encoders and report the files they could not write.
 * Returns -1 when any failed. */
static int scene_files(struct run_ctx *rc, const struct scene *s, const struct item_result *res,
                       size_t n, struct ap_diag *diag)
{
    int failed = 0;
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
        if (rc->o->verbose && r->item->kind == ITEM_ANIMATION && r->files.encoded)
            fprintf(stderr, "%s/%s: %d frames encoded in %.1f ms of CPU a frame\n", s->stem,
                    r->item->name, r->files.encoded, r->files.encode_ms / r->files.encoded);
    }
    return failed ? -1 : 0;
}

/* Complete the stage of a scene whose items were all written: videos,
 * the files carried over from the last run, the summary, the swap into
 * place. Returns -1 at the first failure. */
static int scene_complete(struct run_ctx *rc, const struct scene *s, struct stage *st,
                          struct item_result *res, size_t n, struct summary_old *old,
                          const unsigned char *rendered, struct ap_diag *diag)
{
    const struct run_opts *o = rc->o;
    int sharded = o->shard_n > 0;
    struct ap_err err;
    /* A shard makes no video: the join does, from all the frames. */
    for (size_t i = 0; i < n && !sharded; i++) {
        struct item_result *r = &res[i];
        if (r->item->kind == ITEM_ANIMATION && pipeline_make_videos(s, st, rc->ffmpeg, &rc->fc, o, r, &err)) {
            err_diag_add(diag, "%s:%d: [animation %s] %s", s->path, r->item->line,
                        r->item->name, err.msg);
            return -1;
        }
    }
    char part[STAGE_STEM_MAX + 64];
    snprintf(part, sizeof part, "summary.shard-%d-of-%d.json", o->shard_k, o->shard_n);
    struct carry carry = {s, old, rendered, &rc->fc, o, st->real};
    if ((!sharded && stage_carry(st, carry_entry, &carry, &err)) ||
        (sharded ? summary_write_part(st, part, s, res, n, o->shard_k, o->shard_n, rc->plan, &err)
                 : summary_write(st, s, res, n, old, &err)) ||
        stage_commit(st, &err)) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        return -1;
    }
    return 0;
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
    char stem[STAGE_STEM_MAX + 64];
    int sharded = o->shard_n > 0;
    snprintf(stem, sizeof stem, "%s", s->stem);
    if (sharded)
        snprintf(stem, sizeof stem, "%s.shard-%d-of-%d", s->stem, o->shard_k, o->shard_n);
    struct stage st;
    struct ap_err err;
    struct summary_old *old = NULL;
    if (stage_open(&st, o->out, stem, o->no_wait, o->quiet, &err)) {
        err_diag_add(diag, "%s:0: %s", s->path, err.msg);
        stage_abort(&st);
        stage_close(&st);
        return -1;
    }
    if (scene_old_summary(rc, s, &st, &old, diag)) {
        summary_old_free(old);
        stage_abort(&st);
        stage_close(&st);
        return -1;
    }
    struct item_result *res = mem_calloc(s->nitems, sizeof *res);
    unsigned char *rendered = mem_calloc(s->nitems ? s->nitems : 1, 1);
    size_t n = 0;
    int failed = scene_items(rc, s, sh, &st, old, res, rendered, &n, diag) != 0;
    failed |= scene_files(rc, s, res, n, diag) != 0;
    failed = failed || scene_complete(rc, s, &st, res, n, old, rendered, diag);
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
    /* While the context starts on its thread: buffers of the first PNG's
     * size, no more than the run has images of it (a figure alone needs
     * one: 6.4 MB at 1600x1000, where three were faulted in). */
    size_t first = 0, images = 0;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            if (!pipeline_selected(o, it->name) ||
                !(it->kind == ITEM_ANIMATION || (pipeline_formats(it, o) & (1u << FORMAT_PNG))))
                continue;
            size_t bytes = (size_t)it->opts.width * (size_t)it->opts.height * 4;
            if (!first)
                first = bytes;
            /* Counted up to more than the pool holds: an animation or a
             * sweep's figures fill it. */
            if (bytes == first && images < 64)
                images += it->kind == ITEM_ANIMATION || it->sweep.mode == SWEEP_SEPARATE
                              ? 64 : 1;
        }
    if (first)
        writer_reserve(rc.wr, first, images);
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
