/* What pipeline.c shares with pipeline_item.c, pipeline_frames.c, pipeline_check.c and
 * pipeline_fonts.c: an
 * item's content, built as the render builds it, its result's release, and
 * the run's fonts.
 */
#ifndef AP_PIPELINE_INTERNAL_H
#define AP_PIPELINE_INTERNAL_H

#include <stdint.h>

#include "core/err.h"
#include "figure/dlist.h"
#include "render/render.h"
#include "output/summary.h"
#include "scene/scene.h"

struct plot;
struct run_opts;
struct font;

/* What a run keeps across items: its open fonts, and how many warnings it
 * printed (with --strict, any makes the run fail). */
struct run_state {
    char *pattern[16];
    struct font *font[16];
    char font_sha[16][65]; /* each font file's SHA-256 ("" until asked) */
    int n;
    int warnings;
};

/* Whether warnings are printed: not with -q, unless --strict makes them
 * the errors that fail the run. */
int pipeline_loud(const struct run_opts *o);

/* Item it's font (its pattern opened once a run, in fc); a font that is
 * not installed warns at the line of its font key. NULL with err. */
struct font *pipeline_font(struct run_state *fc, const struct scene *s,
                                const struct item *it, const struct run_opts *o,
                                struct ap_err *err);

/* The SHA-256 of font f's file (f from pipeline_font), or "unknown". */
const char *pipeline_font_digest(struct run_state *fc, const struct font *f);


/* The figures of it's sweep, one a combination, their quantities kept in
 * res; with shared 1 their panels span the same ranges. NULL on failure. */
struct plot *pipeline_sweep_plots(const struct item *it, int shared, struct item_result *res,
                                  struct ap_err *err);

/* The content of it's one figure: its task's, or its sweep's overlay or
 * panels. Returns 0 or -1. */
int pipeline_item_plot(const struct item *it, struct plot *plot, struct item_result *res,
                       struct ap_err *err);

/* The formats a figure of it is written in: --format's, or its own. */
unsigned pipeline_formats(const struct item *it, const struct run_opts *o);

/* Count a warning about item it, and print it unless the run is quiet. */
void pipeline_warn(const struct scene *s, const struct item *it, struct run_state *fc,
                   const struct run_opts *o, const char *what);

struct stage;
struct renderer;
struct writer;

/* Item it of scene s, rendered into stage st: its figure's files
 * (render_figure), each of a separate sweep's figures (render_each), or
 * its animation's frames (render_animation), queued to the encoders of wr;
 * res takes its file names and quantities. Returns 0 or -1 with err. */
int pipeline_render_figure(const struct scene *s, const struct item *it, struct stage *st,
                           struct renderer *rd, struct writer *wr, struct run_state *fc,
                           const struct run_opts *o, struct item_result *res, struct ap_err *err);
int pipeline_render_each(const struct scene *s, const struct item *it, struct stage *st,
                         struct renderer *rd, struct writer *wr, struct run_state *fc,
                         const struct run_opts *o, struct item_result *res, struct ap_err *err);
int pipeline_render_animation(const struct scene *s, const struct item *it, struct stage *st,
                              struct renderer *rd, struct writer *wr, struct run_state *fc,
                              const struct run_opts *o, struct item_result *res,
                              struct ap_err *err);

/* The videos of an unsharded run's animation r from its frames in st,
 * with ffmpeg (--video or the item's `video` key). Returns 0 or -1. */
int pipeline_make_videos(const struct scene *s, struct stage *st, const char *ffmpeg,
                         struct run_state *fc, const struct run_opts *o, struct item_result *r,
                         struct ap_err *err);

/* An animation's frames drawn in turn, each only where it changed
 * (pipeline_frames.c): what one frame leaves the next. */
#define PIPELINE_FRAME_HISTORY 8 /* frames whose changed boxes are kept */
struct pipeline_frames {
    struct renderer *rd;
    struct writer *wr;
    int width, height;
    uint64_t id;        /* its buffers' tags: id + frame + 1 */
    int first, last;    /* the frames drawn so far */
    struct dlist prev;  /* the last frame's list */
    int have_prev;
    struct render_damage hist[PIPELINE_FRAME_HISTORY]; /* frame j's changes at j % HISTORY */
    uint64_t *keys;     /* the last frame's PNG band keys, two words a band */
    int nbands;
    int whole;          /* APOGEE_WHOLE_FRAMES: every frame drawn and read whole */
};

/* A frame ready for the writer: its pixels, their tag and band keys,
 * for the job (which then owns them). */
struct pipeline_frame {
    unsigned char *rgba;
    uint64_t tag;
    uint64_t *band_keys;
};

void pipeline_frames_init(struct pipeline_frames *f, struct renderer *rd, struct writer *wr,
                          int width, int height);

/* Draw frame i, its list dl (which f takes, even on failure), over the
 * base layer; frames are drawn in order. Returns 0 with *out, or -1. */
int pipeline_frames_draw(struct pipeline_frames *f, int i, struct dlist *dl,
                         struct pipeline_frame *out, struct ap_err *err);

void pipeline_frames_free(struct pipeline_frames *f);

/* Release what a result holds. */
void pipeline_result_free(struct item_result *r);

#endif
