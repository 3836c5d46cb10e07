/* An animation's frames into videos with ffmpeg: MP4 (H.264), WebM (VP9)
 * and GIF, asked for by an animation's `video` key or by --video (an MP4).
 *
 * ffmpeg runs as a child process on the frames already in the stage and
 * writes its file there too, so a failed encode leaves nothing under a
 * real name (output/stage.h). A new format is a word in scene.h's
 * SCENE_VIDEO_WORDS and a case in video.c's codec_args.
 */
#ifndef AP_VIDEO_H
#define AP_VIDEO_H

#include "core/err.h"
#include "scene/scene.h"

/* The path of ffmpeg on PATH (malloc'd), or NULL. */
char *video_find_ffmpeg(void);

/* The videos animation `it` makes, a set of 1 << enum scene_video: those
 * its video key names (none for `video = none`), or without the key an
 * MP4 when `flag` (--video) is set. 0 for a figure. */
unsigned video_wanted(const struct item *it, int flag);

/* The largest crf x264 takes (an MP4's); VP9's is 63, the key's limit. */
#define VIDEO_CRF_MAX_MP4 51

/* One video to encode from a folder of frames. */
struct video_job {
    const char *ffmpeg;    /* the program (video_find_ffmpeg) */
    const char *frames;    /* the folder of frame_00000.png ... */
    int nframes;           /* how many frames it holds */
    double fps;            /* frames per second of the video */
    enum scene_video kind; /* MP4, WebM or GIF */
    int crf;               /* the encoder's quality, -1: its default (MP4 23, WebM 32) */
    const char *out;       /* the file to write (in the stage) */
    const char *shown;     /* the file's name in messages (its real path) */
    const char *what;      /* the progress line's name ("SCENE/NAME.webm"); NULL: none */
};

/* Encode job->frames into job->out: MP4 H.264 and WebM VP9 in yuv420p
 * (odd sizes padded to even), GIF with a palette made from the frames.
 * Shows "WHAT: k/N frames, F frames/s, S s left" on stderr while ffmpeg
 * works when job->what is set; ffmpeg prints its own errors. */
int video_encode(const struct video_job *job, struct ap_err *err);

/* Delete folder `name` of dirfd and the frames in it (keep_frames = no,
 * once every video is made); `shown` names it in messages. */
int video_remove_frames(int dirfd, const char *name, const char *shown, struct ap_err *err);

#endif
