/* An animation's frames, each drawn, read back and hashed only where it
 * differs from the one before.
 *
 * Consecutive frames share all but a few hundred pixels (a trail's new
 * segment, the ball, the clock). render_frame draws a frame again only in
 * the boxes where it changed, and says which. The pixel buffer a frame is
 * read into is a recycled one that held an earlier frame of the same
 * animation (the writer tags buffers): only the boxes changed since that
 * frame are read into it, not the 6.4 MB of a 1600x1000 frame. And the
 * PNG bands' keys are kept from frame to frame, those of changed rows
 * hashed again here, so the encoders hash nothing.
 *
 * The pixels and the files' bytes are those of drawing and encoding every
 * frame whole: tests/test_frame_damage.c draws frames both ways, and
 * APOGEE_WHOLE_FRAMES=1 in the environment draws and reads every frame
 * whole (tests/test_shard.sh and test_frames.sh compare the files).
 */
#include "pipeline_internal.h"

#include <stdlib.h>
#include <string.h>

#include "core/mem.h"
#include "output/writer.h"
#include "png/pngframes.h"

void pipeline_frames_init(struct pipeline_frames *f, struct renderer *rd, struct writer *wr,
                          int width, int height)
{
    static uint64_t animations; /* on the GL thread only */
    memset(f, 0, sizeof *f);
    f->rd = rd;
    f->wr = wr;
    f->width = width;
    f->height = height;
    f->id = ++animations << 32;
    f->nbands = pngframes_bands(height);
    const char *whole = getenv("APOGEE_WHOLE_FRAMES");
    f->whole = whole && *whole && strcmp(whole, "0") != 0;
    f->keys = mem_calloc(2 * (size_t)(f->nbands ? f->nbands : 1), sizeof *f->keys);
}

void pipeline_frames_free(struct pipeline_frames *f)
{
    if (f->have_prev)
        dlist_free(&f->prev);
    free(f->keys);
    memset(f, 0, sizeof *f);
}

/* Bring rgba, which holds frame k of this animation when *tag says so,
 * up to frame i, the image's now: the boxes of frames k + 1 .. i, when
 * they are all remembered, else all of it. */
static int read_into(struct pipeline_frames *f, int i, uint64_t tag, unsigned char *rgba,
                     struct ap_err *err)
{
    uint64_t k = tag - f->id - 1; /* the frame it holds, if it is ours */
    if (tag > f->id && k < (uint64_t)i && (uint64_t)i - k <= PIPELINE_FRAME_HISTORY &&
        k >= (uint64_t)f->first) {
        for (uint64_t j = k + 1; j <= (uint64_t)i; j++)
            if (render_read(f->rd, &f->hist[j % PIPELINE_FRAME_HISTORY], rgba, err))
                return -1;
        return 0;
    }
    return render_read(f->rd, NULL, rgba, err);
}

int pipeline_frames_draw(struct pipeline_frames *f, int i, struct dlist *dl,
                         struct pipeline_frame *out, struct ap_err *err)
{
    if (!f->have_prev)
        f->first = i;
    else if (i != f->last + 1)
        return err_fail(err, "internal: frame %d drawn after frame %d", i, f->last);
    struct render_damage d;
    int rc = render_frame(f->rd, f->have_prev && !f->whole ? &f->prev : NULL, dl, &d, err);
    if (f->have_prev)
        dlist_free(&f->prev);
    f->prev = *dl; /* the next frame's to compare with */
    f->have_prev = 1;
    f->last = i;
    if (rc) {
        dlist_free(&f->prev);
        f->have_prev = 0;
        return -1;
    }
    f->hist[i % PIPELINE_FRAME_HISTORY] = d;
    size_t bytes = (size_t)f->width * (size_t)f->height * 4;
    uint64_t tag;
    unsigned char *rgba = writer_buffer_tagged(f->wr, bytes, &tag);
    if (f->whole)
        tag = 0;
    if (read_into(f, i, tag, rgba, err)) {
        writer_release(f->wr, rgba);
        return -1;
    }
    struct pngwrite_pixels px = {rgba, f->width, f->height, 4, 1};
    for (int k = 0; k < d.n; k++)
        if (d.box[k].y1 > d.box[k].y0)
            pngframes_band_keys(&px, d.box[k].y0, d.box[k].y1, f->keys);
    out->rgba = rgba;
    out->tag = f->id + (uint64_t)i + 1;
    size_t words = 2 * (size_t)(f->nbands ? f->nbands : 1);
    out->band_keys = mem_malloc(words * sizeof *f->keys);
    memcpy(out->band_keys, f->keys, words * sizeof *f->keys);
    return 0;
}
