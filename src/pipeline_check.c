/* The checks a run makes before it renders anything (pipeline_check):
 * fonts open, output folders may be replaced, ffmpeg is there for the
 * videos asked for, and legend_labels has a text for every legend entry.
 * Each error names the scene file, line and key; with any, nothing is
 * rendered.
 */
#include "pipeline.h"
#include "pipeline_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure/plot.h"
#include "output/stage.h"
#include "output/summary.h"
#include "output/video.h"
#include "text/font.h"

/* ffmpeg for every selected animation that makes a video (one message for
 * --video's, one naming the line of each video key), and an MP4's crf
 * within x264's range. */
static int check_videos(const struct scene *scenes, size_t n, const struct run_opts *o,
                        struct ap_diag *diag)
{
    int bad = 0, by_flag = 0, looked = 0;
    char *ffmpeg = NULL;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            unsigned want = pipeline_selected(o, it->name) ? video_wanted(it, o->video) : 0;
            if (!want)
                continue;
            if ((want & (1u << VIDEO_MP4)) && it->crf > VIDEO_CRF_MAX_MP4) {
                err_diag_add(diag, "%s:%d: [animation %s] crf: %d is more than %d, the most "
                            "x264 takes for an mp4 (webm takes up to 63)", scenes[si].path,
                            it->line, it->name, it->crf, VIDEO_CRF_MAX_MP4);
                bad = 1;
            }
            if (!looked++)
                ffmpeg = video_find_ffmpeg();
            if (ffmpeg)
                continue;
            if (it->video_line) {
                err_diag_add(diag, "%s:%d: [animation %s] video: ffmpeg is not on PATH "
                            "(apt-get install ffmpeg); with video = none the frames are "
                            "written alone", scenes[si].path, it->video_line, it->name);
                bad = 1;
            } else {
                by_flag = 1;
            }
        }
    if (by_flag) {
        err_diag_add(diag, "apogee: --video: ffmpeg is not on PATH (apt-get install ffmpeg); "
                    "without --video the frames are written alone");
        bad = 1;
    }
    free(ffmpeg);
    return bad;
}

/* legend_labels gives one text for each legend entry of the item's
 * figure (the plot's entries, in order: a sweep's combined figure, or a
 * separate sweep's first): any other count is an error at its line that
 * lists the entries. Builds the item's content, so only for items with the
 * key. Returns 1 when it reported an error. */
static int check_labels(const struct scene *s, const struct item *it, struct ap_diag *diag)
{
    if (!it->opts.nlabels)
        return 0;
    struct item_result res = {0};
    struct plot plot;
    struct ap_err err;
    int split = it->sweep.nkeys &&
                (it->sweep.mode == SWEEP_SEPARATE || it->sweep.mode == SWEEP_FRAMES);
    if (split) {
        struct plot *plots = pipeline_sweep_plots(it, 0, &res, &err);
        if (!plots) {
            pipeline_result_free(&res);
            return 0; /* the render reports it */
        }
        plot = plots[0];
        for (size_t i = 1; i < it->sweep.count; i++)
            plot_free(&plots[i]);
        free(plots);
    } else if (pipeline_item_plot(it, &plot, &res, &err)) {
        pipeline_result_free(&res);
        return 0;
    }
    int bad = (size_t)it->opts.nlabels != plot.legend.n;
    if (bad) {
        char list[1024] = "";
        size_t len = 0;
        for (size_t e = 0; e < plot.legend.n && len < sizeof list; e++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", e ? " | " : "",
                                    plot.legend.v[e].text);
        err_diag_add(diag, "%s:%d: [%s %s] legend_labels: %d label%s for %zu legend entr%s: %s",
                    s->path, it->opts.labels_line,
                    it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name, it->opts.nlabels,
                    it->opts.nlabels == 1 ? "" : "s", plot.legend.n,
                    plot.legend.n == 1 ? "y" : "ies", plot.legend.n ? list : "(none)");
    }
    plot_free(&plot);
    pipeline_result_free(&res);
    return bad;
}

int pipeline_check(const struct scene *scenes, size_t n, const struct run_opts *o,
                   struct ap_diag *diag)
{
    int bad = 0;
    for (size_t si = 0; si < n; si++) {
        int any = 0;
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            if (!pipeline_selected(o, it->name))
                continue;
            any = 1;
            bad |= check_labels(&scenes[si], it, diag);
            int seen = 0; /* each pattern once per scene */
            for (size_t j = 0; j < i && !seen; j++)
                seen = strcmp(scenes[si].items[j].opts.font, it->opts.font) == 0;
            if (seen)
                continue;
            struct font *f;
            char *sub = NULL;
            struct ap_err err;
            if (font_open(it->opts.font, &f, &sub, &err)) {
                err_diag_add(diag, "%s:%d: [%s %s] font: %s", scenes[si].path,
                            it->opts.font_line ? it->opts.font_line : it->line,
                            it->kind == ITEM_ANIMATION ? "animation" : "figure", it->name,
                            err.msg);
                bad = 1;
                continue;
            }
            free(sub);
            font_close(f);
        }
        struct ap_err err;
        if (any && stage_check(o->out, scenes[si].stem, &err)) {
            err_diag_add(diag, "%s:0: %s", scenes[si].path, err.msg);
            bad = 1;
        }
    }
    bad |= check_videos(scenes, n, o, diag);
    return bad ? -1 : 0;
}
