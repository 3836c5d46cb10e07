/* A bounded queue of PNG jobs and the threads that drain it. */
#include "output/writer.h"
#include "core/mem.h"

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct writer {
    pthread_mutex_t lock;
    pthread_cond_t not_empty, not_full, idle, freed;
    struct writer_job *queue;
    size_t cap, head, count;
    int stop;
    int busy;     /* jobs being encoded */
    size_t live;  /* pixel buffers handed out and not yet given back */
    int nthreads;
    pthread_t *threads;
    char *software;
    int failed;
    /* Finished jobs' pixel buffers, all of pool_bytes, for writer_buffer,
     * with the tags of what they hold. */
    unsigned char **pool;
    uint64_t *pool_tag;
    size_t pool_n, pool_cap, pool_bytes;
};

/* The most pixel buffers alive at once for images of `bytes`. */
static size_t writer_max_buffers(int threads, size_t bytes)
{
    /* One a thread encoding and one being drawn (or queued): the encoders
     * are faster than the drawing, so a deeper queue only holds more
     * memory (6.4 MB a 1600x1000 frame) and gains nothing (measured: the
     * same time for 300 frames and 20 figures with 7 buffers as with 3).
     * It also keeps a long animation's peak memory that of a short one,
     * which does not fill a deep queue in its time (bench/run.sh (d)). */
    size_t all = (threads > 0 ? (size_t)threads : 1) + 1;
    size_t fit = WRITER_MEMORY / (bytes ? bytes : 1);
    return fit < 2 ? 2 : fit < all ? fit : all;
}

static void recycle(struct writer *w, unsigned char *buf, size_t bytes, uint64_t tag)
{
    pthread_mutex_lock(&w->lock);
    w->live--;
    pthread_cond_signal(&w->freed);
    if (bytes != w->pool_bytes) {
        /* A new image size: the old buffers will not be asked for again. */
        for (size_t i = 0; i < w->pool_n; i++)
            free(w->pool[i]);
        w->pool_n = 0;
        w->pool_bytes = bytes;
    }
    if (w->pool_n < w->pool_cap) {
        w->pool_tag[w->pool_n] = tag;
        w->pool[w->pool_n++] = buf;
        buf = NULL;
    }
    pthread_mutex_unlock(&w->lock);
    free(buf);
}

unsigned char *writer_buffer_tagged(struct writer *w, size_t bytes, uint64_t *tag)
{
    unsigned char *buf = NULL;
    *tag = 0;
    pthread_mutex_lock(&w->lock);
    size_t max = writer_max_buffers(w->nthreads, bytes);
    while (w->live >= max && w->nthreads)
        pthread_cond_wait(&w->freed, &w->lock);
    w->live++;
    if (w->pool_n && w->pool_bytes == bytes) {
        buf = w->pool[--w->pool_n];
        *tag = w->pool_tag[w->pool_n];
    }
    pthread_mutex_unlock(&w->lock);
    return buf ? buf : mem_malloc(bytes);
}

unsigned char *writer_buffer(struct writer *w, size_t bytes)
{
    uint64_t tag;
    return writer_buffer_tagged(w, bytes, &tag);
}

void writer_reserve(struct writer *w, size_t bytes, size_t images)
{
    size_t n = writer_max_buffers(w->nthreads, bytes);
    if (n > w->pool_cap)
        n = w->pool_cap;
    if (n > images)
        n = images;
    pthread_mutex_lock(&w->lock);
    if (w->pool_n || w->live) {
        pthread_mutex_unlock(&w->lock);
        return;
    }
    w->pool_bytes = bytes;
    pthread_mutex_unlock(&w->lock);
    for (size_t i = 0; i < n; i++) {
        unsigned char *buf = malloc(bytes);
        if (!buf)
            break;
        memset(buf, 0, bytes); /* the page faults, now */
        pthread_mutex_lock(&w->lock);
        if (w->pool_bytes == bytes && w->pool_n < w->pool_cap) {
            w->pool_tag[w->pool_n] = 0;
            w->pool[w->pool_n++] = buf;
            buf = NULL;
        }
        pthread_mutex_unlock(&w->lock);
        free(buf);
    }
}

void writer_release(struct writer *w, unsigned char *buf)
{
    pthread_mutex_lock(&w->lock);
    w->live--;
    pthread_cond_signal(&w->freed);
    pthread_mutex_unlock(&w->lock);
    free(buf);
}

static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void run_job(struct writer *w, struct writer_job *j)
{
    struct pngwrite_meta meta = {j->dpi, w->software, j->source, j->level, j->description};
    struct pngwrite_pixels px = {j->rgba, j->width, j->height, 4, 1};
    struct ap_err err;
    double t0 = cpu_ms();
    /* At zlib's fast levels (the default) a figure goes through the band
     * encoder too, for its fast deflate; levels 4 to 9 are libpng's. */
    if (!j->frames && j->level <= 3)
        j->frames = pngframes_cache_new(j->width, j->height);
    int rc = j->frames ? pngframes_write_keyed(j->frames, j->dirfd, j->rel, j->shown, &px, &meta,
                                               j->band_keys, &err)
                       : pngwrite_file(j->dirfd, j->rel, j->shown, &px, &meta, &err);
    double ms = cpu_ms() - t0;
    pngframes_cache_release(j->frames);
    free(j->band_keys);
    recycle(w, j->rgba, (size_t)j->width * (size_t)j->height * 4, j->tag);
    free(j->rel);
    free(j->shown);
    free(j->source);
    free(j->description);
    pthread_mutex_lock(&w->lock);
    j->status->encoded += !rc;
    j->status->encode_ms += ms;
    if (rc) {
        if (!j->status->failed++)
            snprintf(j->status->first, sizeof j->status->first, "%s", err.msg);
        w->failed++;
    }
    pthread_mutex_unlock(&w->lock);
}

static void *worker(void *arg)
{
    struct writer *w = arg;
    for (;;) {
        pthread_mutex_lock(&w->lock);
        while (!w->count && !w->stop)
            pthread_cond_wait(&w->not_empty, &w->lock);
        if (!w->count && w->stop) {
            pthread_mutex_unlock(&w->lock);
            return NULL;
        }
        struct writer_job j = w->queue[w->head];
        w->head = (w->head + 1) % w->cap;
        w->count--;
        w->busy++;
        pthread_cond_signal(&w->not_full);
        pthread_mutex_unlock(&w->lock);
        run_job(w, &j);
        pthread_mutex_lock(&w->lock);
        if (!--w->busy && !w->count)
            pthread_cond_broadcast(&w->idle);
        pthread_mutex_unlock(&w->lock);
    }
}

int writer_start(struct writer **out, int threads, const char *software, struct ap_err *err)
{
    struct writer *w = mem_calloc(1, sizeof *w);
    pthread_mutex_init(&w->lock, NULL);
    pthread_cond_init(&w->not_empty, NULL);
    pthread_cond_init(&w->not_full, NULL);
    pthread_cond_init(&w->idle, NULL);
    pthread_cond_init(&w->freed, NULL);
    w->software = mem_strdup(software);
    w->cap = threads > 0 ? (size_t)threads * 2 : 1;
    w->queue = mem_calloc(w->cap, sizeof *w->queue);
    /* Enough for every buffer in flight: queued, encoding, being drawn. */
    w->pool_cap = w->cap + (size_t)(threads > 0 ? threads : 1) + 1;
    w->pool = mem_calloc(w->pool_cap, sizeof *w->pool);
    w->pool_tag = mem_calloc(w->pool_cap, sizeof *w->pool_tag);
    w->threads = mem_calloc(threads > 0 ? (size_t)threads : 1, sizeof *w->threads);
    for (int i = 0; i < threads; i++) {
        if (pthread_create(&w->threads[i], NULL, worker, w) != 0) {
            err_fail(err, "cannot start encoder thread %d", i + 1);
            break;
        }
        w->nthreads++;
    }
    if (threads > 0 && w->nthreads == 0) {
        writer_finish(w);
        return -1;
    }
    *out = w;
    return 0;
}

void writer_submit(struct writer *w, struct writer_job job)
{
    if (w->nthreads == 0) {
        run_job(w, &job);
        return;
    }
    pthread_mutex_lock(&w->lock);
    while (w->count == w->cap)
        pthread_cond_wait(&w->not_full, &w->lock);
    w->queue[(w->head + w->count) % w->cap] = job;
    w->count++;
    pthread_cond_signal(&w->not_empty);
    pthread_mutex_unlock(&w->lock);
}

void writer_wait(struct writer *w)
{
    pthread_mutex_lock(&w->lock);
    while (w->count || w->busy)
        pthread_cond_wait(&w->idle, &w->lock);
    pthread_mutex_unlock(&w->lock);
}

int writer_finish(struct writer *w)
{
    pthread_mutex_lock(&w->lock);
    w->stop = 1;
    pthread_cond_broadcast(&w->not_empty);
    pthread_mutex_unlock(&w->lock);
    for (int i = 0; i < w->nthreads; i++)
        pthread_join(w->threads[i], NULL);
    int failed = w->failed;
    pthread_mutex_destroy(&w->lock);
    pthread_cond_destroy(&w->not_empty);
    pthread_cond_destroy(&w->not_full);
    pthread_cond_destroy(&w->idle);
    pthread_cond_destroy(&w->freed);
    free(w->queue);
    for (size_t i = 0; i < w->pool_n; i++)
        free(w->pool[i]);
    free(w->pool);
    free(w->pool_tag);
    free(w->threads);
    free(w->software);
    free(w);
    return failed;
}
