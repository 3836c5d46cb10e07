/* PNG encoding on worker threads.
 *
 * The GL thread renders; encoding, the slow part, runs on a pool of workers
 * fed through a bounded queue, so memory stays flat however many images a
 * run makes: when the queue is full, the renderer waits for a free slot.
 */
#ifndef AP_WRITER_H
#define AP_WRITER_H

#include <stdint.h>

#include "core/err.h"
#include "png/pngframes.h"
#include "png/pngwrite.h"

struct writer;

/* How an item's files fared: shared by all its jobs, written under the
 * writer's lock, read after writer_finish. */
struct job_status {
    int failed;                /* files that could not be written */
    char first[AP_ERR_MSG];    /* the first failure's message */
    int encoded;               /* files written */
    double encode_ms;          /* CPU time the workers took to encode and write them */
};

/* One image to write; the writer takes ownership of the pixels (malloc'd,
 * RGBA, bottom row first: as the renderer reads them back). */
struct writer_job {
    struct job_status *status; /* the item's; failures are counted here */
    int dirfd;                 /* the folder the file is created in */
    char *rel;                 /* its name there */
    char *shown;               /* its path in messages */
    unsigned char *rgba;
    int width, height;
    double dpi;
    char *source;
    int level;
    struct pngframes_cache *frames; /* an animation's band cache (held by the job), or NULL */
    char *description;         /* iTXt Description (a figure's alt text), or NULL; owned */
    uint64_t tag;              /* what rgba holds, for writer_buffer_tagged (0: nothing known) */
    uint64_t *band_keys;       /* the frame's band keys (pngframes_band_keys), or NULL; owned */
};

/* Start a pool of `threads` workers (0: encode in writer_submit itself). */
int writer_start(struct writer **out, int threads, const char *software, struct ap_err *err);

/* A pixel buffer of `bytes` for a job: a recycled one when a finished job
 * left one of that size, else a new one. Recycling keeps the pages mapped,
 * which saves the kernel a page fault for every 4 KiB of every image.
 * Buffers alive at once (being drawn, queued, encoding) are one more than
 * the threads, fewer where WRITER_MEMORY does not hold that many, and at
 * least two (the largest images): this waits for one. */
unsigned char *writer_buffer(struct writer *w, size_t bytes);

/* writer_buffer, and *tag, the tag of the job that last used the buffer:
 * an animation tags its frames, so that a recycled buffer that held an
 * earlier frame is brought up to date where frames changed since, not
 * read back whole. 0 for a new buffer, or one whose job had no tag. */
unsigned char *writer_buffer_tagged(struct writer *w, size_t bytes, uint64_t *tag);

/* Fill the pool with as many buffers of `bytes` as can be in flight (no
 * more than `images`, the images of that size the run will make),
 * their pages touched: a new page costs a fault (on a virtual machine,
 * about 2 ms a MB), so this is done while the GL context starts rather
 * than when the first figures wait. Does nothing once buffers are used. */
void writer_reserve(struct writer *w, size_t bytes, size_t images);

/* Give back a buffer that will not be submitted (a render that failed). */
void writer_release(struct writer *w, unsigned char *buf);

/* The memory buffers in flight may take (bytes), beyond two images. */
#define WRITER_MEMORY (192u << 20)

/* Wait until every job queued so far is written. */
void writer_wait(struct writer *w);

/* Queue a job, waiting while the queue is full. The job's strings and
 * pixels now belong to the writer. */
void writer_submit(struct writer *w, struct writer_job job);

/* Wait for every queued job, stop the workers and free the writer. Each
 * failure was recorded in its job's status. Returns the number of failed
 * jobs. */
int writer_finish(struct writer *w);

#endif
