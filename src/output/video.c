/* Frames into videos with ffmpeg (output/video.h).
 *
 * Every encode is one ffmpeg process reading the frames through its image2
 * pattern (frame_%05d.png); a GIF first gets its palette from a second,
 * short one. With a progress line, ffmpeg's -progress reports come through
 * a pipe on its stdout and are read to the end before it is waited for, so
 * an ffmpeg that dies never leaves apogee blocked. */
#include "output/video.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "core/fs.h"
#include "core/vec.h"
#include "core/mem.h"

extern char **environ;

/* The frames a GIF's palette is made from, at most: a plot's colours are
 * few and the same in every frame, so an even sample finds them all (on
 * tasks 2 and 11's animations the GIF is as close to the frames, by PSNR,
 * as with a palette of every frame: each frame 58 to 72 dB from its PNG),
 * and ffmpeg decodes the frames once, not twice. One pass (split, palettegen, paletteuse) would hold every frame
 * until the palette is done: 900 MB for 120 frames of 1600 x 1000. */
#define PALETTE_SAMPLES 16

/* WebM's crf when the item gives none: libvpx's own suggestion for VP9. */
#define WEBM_CRF 32

char *video_find_ffmpeg(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return NULL;
    for (const char *p = path; *p;) {
        size_t len = strcspn(p, ":");
        size_t n = len + sizeof "/ffmpeg";
        char *buf = mem_malloc(n);
        snprintf(buf, n, "%.*s/ffmpeg", (int)len, p);
        if (len && access(buf, X_OK) == 0)
            return buf;
        free(buf);
        p += len + (p[len] == ':');
    }
    return NULL;
}

unsigned video_wanted(const struct item *it, int flag)
{
    if (it->kind != ITEM_ANIMATION)
        return 0;
    if (it->video_line)
        return it->videos;
    return flag ? 1u << VIDEO_MP4 : 0;
}

/* An argument list being built, each string its own. */
struct args {
    AP_VEC(char *) v;
};

static void arg(struct args *a, const char *s)
{
    vec_push(&a->v, mem_strdup(s));
}

static void argf(struct args *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void argf(struct args *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = mem_malloc((size_t)(n > 0 ? n : 0) + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)(n > 0 ? n : 0) + 1, fmt, ap);
    va_end(ap);
    vec_push(&a->v, s);
}

static void args_free(struct args *a)
{
    for (size_t i = 0; i < a->v.n; i++)
        free(a->v.v[i]);
    vec_free(&a->v);
}

/* The image2 pattern of the frames in `folder`: a '%' of the folder's path
 * doubled, so that only frame_%05d is read as one. */
static char *frame_pattern(const char *folder)
{
    char *p = mem_malloc(2 * strlen(folder) + sizeof "/frame_%05d.png"), *q = p;
    for (const char *c = folder; *c; c++) {
        if (*c == '%')
            *q++ = '%';
        *q++ = *c;
    }
    strcpy(q, "/frame_%05d.png");
    return p;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

/* The progress line of one encode, as the frames' own (pipeline.c). The
 * rate is counted from ffmpeg's first report, not from its start: its
 * start-up (probing the first PNG, opening the encoder) would make the
 * first estimates of the time left far too long. */
struct progress {
    const char *what;
    int total, done;
    double spawn, first, last; /* seconds; first < 0: no report yet */
    int first_done, shown;
};

static void progress_show(struct progress *p, int final)
{
    if (!p->what)
        return; /* no line: ffmpeg's reports only show that it is alive */
    double now = now_s();
    if (!final && p->first < 0) {
        p->first = now;
        p->first_done = p->done;
        return;
    }
    if (!final && (now - p->last < 0.1 || p->done <= p->first_done))
        return;
    p->last = now;
    double rate = final ? p->done / fmax(now - p->spawn, 1e-9)
                        : (p->done - p->first_done) / fmax(now - p->first, 1e-9);
    fprintf(stderr, "\r%s: %d/%d frames, %.0f frames/s, %.1f s left   ", p->what, p->done,
            p->total, rate, (p->total - p->done) / fmax(rate, 1e-9));
    if (final)
        fputc('\n', stderr);
    p->shown = 1;
}

/* How long ffmpeg may go without a word on its -progress pipe (it reports
 * twice a second while it works) before it is taken for hung and ended:
 * FFMPEG_STALL_S, or APOGEE_FFMPEG_STALL seconds (for the tests). */
#define FFMPEG_STALL_S 60

static int stall_ms(void)
{
    const char *e = getenv("APOGEE_FFMPEG_STALL");
    double s = e && *e ? strtod(e, NULL) : FFMPEG_STALL_S;
    return s > 0 && s < 86400 ? (int)(s * 1000) : FFMPEG_STALL_S * 1000;
}

/* ffmpeg's -progress report from fd, to its end: blocks of key=value
 * lines, of which "frame=N" counts the frames encoded. Returns 1 when
 * nothing came for stall_ms(): ffmpeg (pid) is then killed. */
static int read_progress(int fd, struct progress *p, pid_t pid)
{
    char buf[4096];
    size_t len = 0;
    int wait_ms = stall_ms();
    for (;;) {
        struct pollfd pf = {fd, POLLIN, 0};
        int r = poll(&pf, 1, wait_ms);
        if (r < 0 && errno == EINTR)
            continue;
        if (r == 0) {
            kill(pid, SIGKILL);
            return 1;
        }
        ssize_t k = read(fd, buf + len, sizeof buf - 1 - len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return 0;
        len += (size_t)k;
        buf[len] = 0;
        char *line = buf, *nl;
        while ((nl = memchr(line, '\n', (size_t)(buf + len - line)))) {
            *nl = 0;
            if (strncmp(line, "frame=", 6) == 0) {
                long n = strtol(line + 6, NULL, 10);
                p->done = n < 0 ? 0 : n > p->total ? p->total : (int)n;
                progress_show(p, 0);
            }
            line = nl + 1;
        }
        len -= (size_t)(line - buf);
        memmove(buf, line, len);
        if (len == sizeof buf - 1) /* a line longer than any ffmpeg writes */
            len = 0;
    }
}

/* Run ffmpeg with argv (NULL-terminated, with -progress pipe:1) and wait
 * for it; its report (its stdout, a pipe) drives p's line (none without
 * p->what) and shows that it is alive: one silent for stall_ms() is
 * ended, and the encode fails. */
static int run_ffmpeg(const struct video_job *job, char **argv, struct progress *p,
                      struct ap_err *err)
{
    int fds[2] = {-1, -1}, stalled = 0;
    if (p && (pipe(fds) != 0 || fcntl(fds[0], F_SETFD, FD_CLOEXEC) != 0 ||
              fcntl(fds[1], F_SETFD, FD_CLOEXEC) != 0)) {
        int e = errno;
        if (fds[0] >= 0) {
            close(fds[0]);
            close(fds[1]);
        }
        return err_fail(err, "%s: cannot make a pipe for ffmpeg: %s", job->shown, strerror(e));
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (p)
        posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    pid_t pid;
    int rc = posix_spawn(&pid, job->ffmpeg, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (p) {
        close(fds[1]); /* ffmpeg's end: EOF comes when ffmpeg exits */
        if (rc == 0) {
            p->spawn = now_s();
            p->first = -1;
            stalled = read_progress(fds[0], p, pid);
        }
        close(fds[0]);
    }
    if (rc != 0)
        return err_fail(err, "%s: cannot run %s: %s", job->shown, job->ffmpeg, strerror(rc));
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return err_fail(err, "%s: ffmpeg: %s", job->shown, strerror(errno));
    if (p && p->shown && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))
        fputc('\n', stderr);
    if (stalled)
        return err_fail(err, "%s: ffmpeg made no progress for %.0f s and was stopped",
                       job->shown, stall_ms() / 1000.0);
    if (WIFSIGNALED(status))
        return err_fail(err, "%s: ffmpeg was killed by signal %d", job->shown,
                       WTERMSIG(status));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return err_fail(err, "%s: ffmpeg failed (exit status %d; see its message above)",
                       job->shown, WEXITSTATUS(status));
    return 0;
}

/* Every ffmpeg run reports its progress on its stdout (run_ffmpeg). */
static void args_start(struct args *a, const struct video_job *job)
{
    arg(a, job->ffmpeg);
    arg(a, "-nostdin");
    arg(a, "-loglevel");
    arg(a, "error");
    arg(a, "-nostats");
    arg(a, "-progress");
    arg(a, "pipe:1");
}

/* The GIF's palette (16 x 16 pixels) from PALETTE_SAMPLES frames spread
 * evenly over the animation, the first and the last among them. Each is
 * its own input (image2 with -pattern_type none: the path as it is). */
static int make_palette(const struct video_job *job, const char *palette, struct ap_err *err)
{
    int n = job->nframes, k = n < PALETTE_SAMPLES ? n : PALETTE_SAMPLES;
    struct args a = {0};
    args_start(&a, job);
    char filter[64 * PALETTE_SAMPLES] = "";
    for (int i = 0; i < k; i++) {
        long long frame = k == 1 ? 0 : (long long)i * (n - 1) / (k - 1);
        const char *reader[] = {"-f", "image2", "-pattern_type", "none"};
        for (size_t r = 0; r < sizeof reader / sizeof *reader; r++)
            arg(&a, reader[r]);
        arg(&a, "-i");
        argf(&a, "%s/frame_%05lld.png", job->frames, frame);
        snprintf(filter + strlen(filter), sizeof filter - strlen(filter), "[%d:v]", i);
    }
    snprintf(filter + strlen(filter), sizeof filter - strlen(filter),
             "concat=n=%d:v=1:a=0,palettegen=stats_mode=full", k);
    arg(&a, "-filter_complex");
    arg(&a, filter);
    /* -update 1: one picture, its name not a pattern. */
    const char *tail[] = {"-frames:v", "1", "-update", "1", "-f", "image2", palette};
    for (size_t i = 0; i < sizeof tail / sizeof *tail; i++)
        arg(&a, tail[i]);
    vec_push(&a.v, NULL);
    struct progress p = {NULL, 1, 0, 0, -1, 0, 0, 0}; /* no line: the watchdog */
    int rc = run_ffmpeg(job, a.v.v, &p, err);
    args_free(&a);
    return rc;
}

/* The encoder's options for job's format, between the inputs and the
 * output file; `rate` is the fps as ffmpeg reads it. */
static void codec_args(struct args *a, const struct video_job *job, const char *rate)
{
    /* yuv420p (what every player plays) needs even sizes. */
    static const char pad[] = "pad=ceil(iw/2)*2:ceil(ih/2)*2";
    switch (job->kind) {
    case VIDEO_MP4: {
        const char *v[] = {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", pad, "-r", rate};
        for (size_t i = 0; i < sizeof v / sizeof *v; i++)
            arg(a, v[i]);
        if (job->crf >= 0) {
            arg(a, "-crf");
            argf(a, "%d", job->crf);
        }
        arg(a, "-f");
        arg(a, "mp4");
        break;
    }
    case VIDEO_WEBM: {
        /* Constant quality (-b:v 0 lifts the bitrate cap). libvpx's
         * default deadline takes 4 to 10 times x264's time on a plot;
         * the realtime one at cpu-used 6 with row threads 1.0 to 1.4
         * times (90 frames of task 2 at 1600 x 1000: 22.1 s, 5.9 s, x264
         * 5.9 s; 120 of task 11's globe: 57.1 s, 8.3 s, x264 5.7 s, on
         * two busy cores), for an SSIM of 0.9994 against 0.9995 (task 11:
         * 0.9977 against 0.9985) and 1.3 to 1.4 times the bytes.
         * cpu-used 8 is no faster and its files are larger still. */
        const char *v[] = {"-c:v", "libvpx-vp9", "-pix_fmt", "yuv420p", "-b:v", "0",
                           "-deadline", "realtime", "-cpu-used", "6", "-row-mt", "1",
                           "-vf", pad, "-r", rate, "-crf"};
        for (size_t i = 0; i < sizeof v / sizeof *v; i++)
            arg(a, v[i]);
        argf(a, "%d", job->crf >= 0 ? job->crf : WEBM_CRF);
        arg(a, "-f");
        arg(a, "webm");
        break;
    }
    case VIDEO_GIF:
    default:
        /* No dithering: a plot is flat colours and antialiased edges,
         * which the palette holds; dithering only adds noise (and bytes)
         * to the flat areas. */
        arg(a, "-lavfi");
        arg(a, "[0:v][1:v]paletteuse=dither=none");
        arg(a, "-f");
        arg(a, "gif");
        break;
    }
}

int video_encode(const struct video_job *job, struct ap_err *err)
{
    char rate[32];
    snprintf(rate, sizeof rate, "%.9g", job->fps);
    char *palette = NULL;
    if (job->kind == VIDEO_GIF) {
        size_t n = strlen(job->out) + sizeof ".palette.png";
        palette = mem_malloc(n);
        snprintf(palette, n, "%s.palette.png", job->out);
        if (make_palette(job, palette, err)) {
            unlink(palette);
            free(palette);
            return -1;
        }
    }
    struct args a = {0};
    args_start(&a, job);
    char *pattern = frame_pattern(job->frames);
    const char *in[] = {"-framerate", rate, "-i", pattern};
    for (size_t i = 0; i < sizeof in / sizeof *in; i++)
        arg(&a, in[i]);
    free(pattern);
    if (palette) {
        arg(&a, "-i");
        arg(&a, palette);
    }
    codec_args(&a, job, rate);
    /* No muxer version or random id in the file: the same frames give the
     * same bytes on every run. */
    arg(&a, "-fflags");
    arg(&a, "+bitexact");
    arg(&a, job->out);
    vec_push(&a.v, NULL);
    struct progress p = {job->what, job->nframes, 0, 0, -1, 0, 0, 0};
    int rc = run_ffmpeg(job, a.v.v, &p, err);
    if (!rc && job->what) {
        p.done = p.total;
        progress_show(&p, 1);
    }
    args_free(&a);
    if (palette) {
        unlink(palette);
        free(palette);
    }
    return rc;
}

int video_remove_frames(int dir, const char *name, const char *shown, struct ap_err *err)
{
    DIR *d = fs_open_dir(dir, name);
    if (!d)
        return err_fail(err, "%s: cannot read: %s", shown, strerror(errno));
    /* The names first: what readdir returns once entries go is unspecified. */
    AP_VEC(char *) names = {0};
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            vec_push(&names, mem_strdup(e->d_name));
    int rc = 0;
    for (size_t i = 0; i < names.n; i++) {
        if (!rc && unlinkat(dirfd(d), names.v[i], 0) != 0)
            rc = err_fail(err, "%s/%s: cannot delete: %s", shown, names.v[i], strerror(errno));
        free(names.v[i]);
    }
    vec_free(&names);
    closedir(d);
    if (!rc && unlinkat(dir, name, AT_REMOVEDIR) != 0)
        rc = err_fail(err, "%s: cannot delete: %s", shown, strerror(errno));
    return rc;
}
