/* Joining shard folders into the folder of an unsharded run. */
#include "output/merge.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/fs.h"
#include "core/vec.h"
#include "output/schema.h"
#include "output/stage.h"
#include "output/summary.h"
#include "output/video.h"
#include "core/mem.h"

/* The largest part read: a summary of thousands of items is a few MB. */
#define PART_MAX (256u << 20)

/* One shard's folder and its parsed part. */
struct part {
    int fd;
    char folder[STAGE_STEM_MAX + 64];
    cJSON *root;
};

/* Link every entry of shard folder p (its part excepted) into the stage:
 * files as they are, an animation's folder frame by frame. A name two
 * shards both wrote is an error: the shards did not come from one plan. */
static int link_part(struct stage *st, const struct part *p, const char *part_name,
                     struct ap_err *err)
{
    DIR *d = fdopendir(dup(p->fd));
    if (!d)
        return err_fail(err, "%s/%s: cannot read: %s", st->real, p->folder, strerror(errno));
    int rc = 0;
    for (struct dirent *e; !rc && (e = readdir(d));) {
        const char *name = e->d_name;
        if (name[0] == '.' && (!name[1] || (name[1] == '.' && !name[2])))
            continue;
        if (!strcmp(name, part_name))
            continue;
        struct stat sb;
        if (fstatat(p->fd, name, &sb, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        if (S_ISREG(sb.st_mode)) {
            if (linkat(p->fd, name, st->fd, name, 0) != 0)
                rc = err_fail(err, "%s/%s/%s: cannot join it: %s", st->real, p->folder, name,
                             errno == EEXIST ? "another shard wrote it too" : strerror(errno));
            continue;
        }
        if (!S_ISDIR(sb.st_mode))
            continue;
        if (mkdirat(st->fd, name, 0777) != 0 && errno != EEXIST) {
            rc = err_fail(err, "%s/%s: cannot create: %s", st->real, name, strerror(errno));
            break;
        }
        DIR *sub = fs_open_dir(p->fd, name);
        int to = fs_open_folder(st->fd, name);
        if (!sub || to < 0) {
            rc = err_fail(err, "%s/%s/%s: cannot read: %s", st->real, p->folder, name,
                         strerror(errno));
        } else {
            for (struct dirent *f; !rc && (f = readdir(sub));)
                if (f->d_name[0] != '.' && linkat(dirfd(sub), f->d_name, to, f->d_name, 0) != 0)
                    rc = err_fail(err, "%s/%s/%s/%s: cannot join it: %s", st->real, p->folder,
                                 name, f->d_name,
                                 errno == EEXIST ? "another shard wrote it too"
                                                 : strerror(errno));
        }
        if (sub)
            closedir(sub);
        if (to >= 0)
            close(to);
    }
    closedir(d);
    return rc;
}

/* Whether the animation's frames [0, frames) are each in exactly one
 * part's range. */
static int frames_covered(struct part *parts, int n, const char *name, double frames)
{
    double next = 0;
    for (int pass = 0; pass < n; pass++) { /* ranges come in shard order */
        const cJSON *r = cJSON_GetObjectItemCaseSensitive(
            schema_get(parts[pass].root, SK_RANGES), name);
        if (!r)
            continue;
        const cJSON *a = cJSON_GetArrayItem(r, 0), *b = cJSON_GetArrayItem(r, 1);
        if (!cJSON_IsNumber(a) && !cJSON_IsRaw(a))
            return 0;
        double lo = strtod(cJSON_IsRaw(a) ? a->valuestring : "nan", NULL);
        double hi = strtod(cJSON_IsRaw(b) ? b->valuestring : "nan", NULL);
        if (lo != next || !(hi > lo))
            return 0;
        next = hi;
    }
    return next == frames;
}

/* The videos joined animation entry e asks for, a set of 1 << enum
 * scene_video: its "video" list (the scene's video key), or without one
 * an MP4 with --video. -1 with err for a word apogee does not know. */
static int entry_videos(struct stage *st, const cJSON *e, const char *name, int flag,
                        unsigned *want, struct ap_err *err)
{
    const cJSON *list = schema_get(e, SK_VIDEO), *v;
    *want = !list && flag ? 1u << VIDEO_MP4 : 0;
    if (!list)
        return 0;
    if (!cJSON_IsArray(list))
        return err_fail(err, "%s: animation %s: its \"video\" in the shards' summaries is not "
                       "a list; render the shards again", st->real, name);
    cJSON_ArrayForEach(v, list) {
        int k = 0;
        while (k < VIDEO_COUNT && !(cJSON_IsString(v) && !strcmp(v->valuestring,
                                                                 scene_video_ext[k])))
            k++;
        if (k == VIDEO_COUNT)
            return err_fail(err, "%s: animation %s: the shards' summaries name a video "
                           "format '%.40s' this apogee does not make", st->real, name,
                           cJSON_IsString(v) ? v->valuestring : "?");
        *want |= 1u << k;
    }
    return 0;
}

/* What a joined animation's videos are made from: its fps, frames and
 * crf as the entry records them, checked (a part is not trusted). */
static int entry_encoding(struct stage *st, const cJSON *e, const char *name, double *fps,
                          int *frames, int *crf, struct ap_err *err)
{
    double nf, q = -1;
    schema_get_number(e, SK_FPS, fps);
    schema_get_number(e, SK_FRAMES, &nf);
    if (schema_get(e, SK_CRF))
        schema_get_number(e, SK_CRF, &q);
    if (!(*fps > 0 && *fps <= 1000) || !(nf >= 1 && nf <= 100000) || nf != floor(nf) ||
        !(q >= -1 && q <= 63) || q != floor(q))
        return err_fail(err, "%s: animation %s: its fps (0 to 1000), frames (1 to 100000) or "
                       "crf (0 to 63) in the shards' summaries is out of range; render the "
                       "shards again", st->real, name);
    *frames = (int)nf;
    *crf = (int)q;
    return 0;
}

/* The entry's files without `rel`, and its sha256 without rel's. */
static void entry_drop_file(cJSON *e, const char *rel)
{
    cJSON *files = schema_get(e, SK_FILES), *f;
    int i = 0;
    cJSON_ArrayForEach(f, files) {
        if (cJSON_IsString(f) && !strcmp(f->valuestring, rel))
            break;
        i++;
    }
    if (f)
        cJSON_DeleteItemFromArray(files, i);
    cJSON_DeleteItemFromObjectCaseSensitive(schema_get(e, SK_SHA256), rel);
}

/* Make joined animation e's videos from its joined frames, as an
 * unsharded run makes them (pipeline.c's make_videos): each is added to
 * its files and, with keep_frames false, the frames then go from the
 * stage and the entry; without a video that is a warning in the entry.
 * flag_ffmpeg: --video's ffmpeg, or NULL; a video key's videos find
 * their own. */
static int join_videos(struct stage *st, cJSON *e, const char *name, const char *flag_ffmpeg,
                       int quiet, struct ap_err *err)
{
    unsigned want;
    if (entry_videos(st, e, name, flag_ffmpeg != NULL, &want, err))
        return -1;
    int keep = !cJSON_IsFalse(schema_get(e, SK_KEEP_FRAMES));
    if (!want) {
        static const char msg[] = "keep_frames = no needs a video (a video key or --video); "
                                  "the frames are kept";
        cJSON *w = schema_get(e, SK_WARNINGS);
        if (!keep && cJSON_IsArray(w)) {
            cJSON_AddItemToArray(w, cJSON_CreateString(msg));
            if (!quiet)
                fprintf(stderr, "%s: [animation %s] warning: %s\n", st->real, name, msg);
        }
        return 0;
    }
    double fps;
    int frames = 0, crf = -1;
    if (entry_encoding(st, e, name, &fps, &frames, &crf, err))
        return -1;
    char *found = flag_ffmpeg ? NULL : video_find_ffmpeg();
    const char *ffmpeg = flag_ffmpeg ? flag_ffmpeg : found;
    if (!ffmpeg)
        return err_fail(err, "%s: animation %s: video: ffmpeg is not on PATH (apt-get install "
                       "ffmpeg), and its video key asks for a video", st->real, name);
    char rel[300], folder[4400], outp[4400], shown[4400];
    stage_path(st, name, folder, sizeof folder);
    cJSON *files = schema_get(e, SK_FILES);
    cJSON *sums = schema_get(e, SK_SHA256);
    int rc = 0;
    for (int k = 0; k < VIDEO_COUNT && !rc; k++) {
        if (!(want & (1u << k)))
            continue;
        snprintf(rel, sizeof rel, "%s.%s", name, scene_video_ext[k]);
        struct video_job job = {ffmpeg, folder, frames, fps, (enum scene_video)k, crf,
                                stage_path(st, rel, outp, sizeof outp),
                                stage_shown(st, rel, shown, sizeof shown), NULL};
        rc = video_encode(&job, err);
        if (!rc) {
            cJSON_AddItemToArray(files, cJSON_CreateString(rel));
            cJSON_AddItemToObject(sums, rel, cJSON_CreateString(""));
        }
    }
    free(found);
    if (rc || keep)
        return rc;
    if (video_remove_frames(st->fd, name, stage_shown(st, name, shown, sizeof shown), err))
        return -1;
    entry_drop_file(e, name);
    return 0;
}

/* The joined entry of item `name`: the first part's that has it, with
 * each folder's SHA-256 taken over the joined folder, and an animation's
 * videos (join_videos). NULL with err when no part has it or its frames
 * are not all there. */
static cJSON *joined_entry(struct stage *st, struct part *parts, int n, const char *name,
                           const char *ffmpeg, int quiet, struct ap_err *err)
{
    if (!fs_plain_name(name, FS_HIDDEN)) {
        err_fail(err, "%s: the shards name an item '%s', which is not a plain name", st->real,
                name);
        return NULL;
    }
    cJSON *e = NULL;
    for (int k = 0; k < n && !e; k++) {
        cJSON *it;
        cJSON_ArrayForEach(it, schema_get(parts[k].root, SK_ITEMS))
            if (schema_get_string(it, SK_NAME) && !strcmp(schema_get_string(it, SK_NAME), name)) {
                e = cJSON_Duplicate(it, 1);
                break;
            }
    }
    if (!e) {
        err_fail(err, "%s: no shard rendered item %s", st->real, name);
        return NULL;
    }
    /* The entry as its shard wrote it, or nothing: a part edited since
     * (an extra member, another quantity) would carry into the joined
     * summary what no run wrote. */
    if (!summary_entry_intact(e)) {
        cJSON_Delete(e);
        err_fail(err, "%s: item %s: its entry in a shard's summary is not as the shard wrote "
                "it (its entry_sha256 does not match); render the shards again", st->real,
                name);
        return NULL;
    }
    int anim = schema_get_is_word(e, SK_KIND, SW_ANIMATION);
    double frames;
    schema_get_number(e, SK_FRAMES, &frames);
    if (anim && !frames_covered(parts, n, name, frames)) {
        cJSON_Delete(e);
        err_fail(err, "%s: the shards' frames of animation %s do not join up", st->real, name);
        return NULL;
    }
    cJSON *files = schema_get(e, SK_FILES);
    cJSON *sums = schema_get(e, SK_SHA256);
    if (anim && cJSON_IsArray(files) && cJSON_IsObject(sums) &&
        join_videos(st, e, name, ffmpeg, quiet, err)) {
        cJSON_Delete(e);
        return NULL;
    }
    if (!cJSON_IsArray(files) || !cJSON_IsObject(sums)) {
        cJSON_Delete(e);
        err_fail(err, "%s: item %s: its entry in the shards' summaries has no files or no "
                "sha256; render the shards again", st->real, name);
        return NULL;
    }
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        char hex[65];
        struct stat sb;
        if (!cJSON_IsString(f) || !fs_plain_name(f->valuestring, FS_HIDDEN) ||
            fstatat(st->fd, f->valuestring, &sb, AT_SYMLINK_NOFOLLOW) != 0) {
            err_fail(err, "%s: item %s: its file %.200s is in no shard", st->real, name,
                    cJSON_IsString(f) ? f->valuestring : "?");
            cJSON_Delete(e); /* after the message: f is e's */
            return NULL;
        }
        if (summary_hash(st->fd, f->valuestring, hex) == 0 &&
            cJSON_GetObjectItemCaseSensitive(sums, f->valuestring))
            cJSON_ReplaceItemInObjectCaseSensitive(sums, f->valuestring,
                                                   cJSON_CreateString(hex));
    }
    return e;
}

/* What the join keeps of the old OUT/SCENE: what apogee did not write. */
static int keep_unowned(const char *name, int taken, void *ctx)
{
    (void)taken;
    return !summary_old_owner(ctx, name);
}

/* Every file part p's entries list is in its folder with the SHA-256 the
 * shard recorded (an animation's folder: over the frames it wrote), so a
 * part copied short or damaged is refused, not joined and then taken as
 * up to date. */
static int check_part(struct stage *st, const struct part *p, struct ap_err *err)
{
    const cJSON *it;
    cJSON_ArrayForEach(it, schema_get(p->root, SK_ITEMS)) {
        const cJSON *sums = schema_get(it, SK_SHA256), *f;
        cJSON_ArrayForEach(f, schema_get(it, SK_FILES)) {
            const char *want = cJSON_GetStringValue(
                cJSON_GetObjectItemCaseSensitive(sums, cJSON_GetStringValue(f)));
            char hex[65];
            if (!cJSON_IsString(f) || !fs_plain_name(f->valuestring, FS_HIDDEN) || !want ||
                summary_hash(p->fd, f->valuestring, hex) != 0 || strcmp(hex, want) != 0)
                return err_fail(err, "%s/../%s/%.200s: missing, or not what its shard wrote "
                               "(its SHA-256 differs): copy the shard folder again or render "
                               "that shard again", st->real, p->folder,
                               cJSON_IsString(f) ? f->valuestring : "?");
        }
    }
    return 0;
}

/* Every item the parts share has the same inputs in each: shards on
 * machines with another font file, renderer or options do not join (their
 * frames would differ). One pass, each part against the first that had
 * the item. */
static int same_inputs(const struct part *parts, int n, struct ap_err *err)
{
    AP_VEC(const cJSON *) seen = {0}; /* the first entry of each item name */
    AP_VEC(int) from = {0};
    int rc = 0;
    for (int k = 0; k < n && !rc; k++) {
        const cJSON *it;
        cJSON_ArrayForEach(it, schema_get(parts[k].root, SK_ITEMS)) {
            const char *name = schema_get_string(it, SK_NAME);
            const char *in = schema_get_string(it, SK_INPUTS);
            size_t i = 0;
            while (name && i < seen.n && strcmp(schema_get_string(seen.v[i], SK_NAME), name) != 0)
                i++;
            if (!name)
                continue;
            if (i == seen.n) {
                vec_push(&seen, it);
                vec_push(&from, k);
                continue;
            }
            const char *first = schema_get_string(seen.v[i], SK_INPUTS);
            if (!in || !first || strcmp(in, first) != 0) {
                rc = err_fail(err, "%s and %s rendered item %s from other inputs (font file, "
                             "renderer, options or scene): render them again alike",
                             parts[from.v[i]].folder, parts[k].folder, name);
                break;
            }
        }
    }
    vec_free(&seen);
    vec_free(&from);
    return rc;
}

/* The parts of shards 1..n, or -1 when one is missing (0: all there). */
static int open_parts(struct stage *st, const char *stem, int n, struct part *parts)
{
    for (int k = 0; k < n; k++) {
        struct part *p = &parts[k];
        snprintf(p->folder, sizeof p->folder, "%s.shard-%d-of-%d", stem, k + 1, n);
        p->fd = fs_open_folder(st->root_fd, p->folder);
        char name[96];
        snprintf(name, sizeof name, "summary.shard-%d-of-%d.json", k + 1, n);
        char *text = NULL;
        size_t len;
        if (p->fd >= 0)
            fs_slurp(p->fd, name, PART_MAX, &text, &len);
        p->root = summary_parse(text);
        free(text);
        /* Reopened for each use: N may be more than the descriptors a
         * process may hold. */
        if (p->fd >= 0)
            close(p->fd);
        p->fd = -1;
        if (!p->root)
            return -1;
    }
    return 0;
}

/* The largest old summary a join reads (the joined folder's): its
 * entries are carried only where no shard wrote the item. */
#define MERGE_SUMMARY_MAX (64u << 20)

int merge_scene(const char *out, const char *stem, int n, const char *ffmpeg, int quiet,
                int lenient, struct ap_err *err)
{
    struct stage st;
    if (stage_open(&st, out, stem, 0, quiet, err)) {
        stage_abort(&st);
        stage_close(&st);
        return -1;
    }
    struct part *parts = mem_calloc((size_t)n, sizeof *parts);
    for (int k = 0; k < n; k++)
        parts[k].fd = -1;
    int rc = 0;
    if (open_parts(&st, stem, n, parts) != 0) {
        rc = 0; /* not all there (or joined already by another shard) */
        stage_abort(&st);
        goto done;
    }
    /* All parts must be of one run: one version, one scene, one list. */
    const cJSON *order = schema_get(parts[0].root, SK_ORDER);
    char *order0 = cJSON_PrintUnformatted(order);
    for (int k = 1; k < n && !rc; k++) {
        char *o = cJSON_PrintUnformatted(schema_get(parts[k].root, SK_ORDER));
        const cJSON *r0 = parts[0].root, *rk = parts[k].root;
        const char *v0 = schema_get_string(r0, SK_VERSION), *vk = schema_get_string(rk, SK_VERSION);
        const char *s0 = schema_get_string(r0, SK_SCENE), *sk = schema_get_string(rk, SK_SCENE);
        const char *p0 = schema_get_string(r0, SK_PLAN), *pk = schema_get_string(rk, SK_PLAN);
        if (!o || !order0 || strcmp(o, order0) || !v0 || !vk || strcmp(v0, vk) || !s0 || !sk ||
            strcmp(s0, sk) || !p0 || !pk || strcmp(p0, pk))
            rc = err_fail(err, "%s/%s and %s/%s are not shards of one run (other scene "
                         "files, keys, options or apogee version); render them again", out,
                         parts[0].folder, out, parts[k].folder);
        free(o);
    }
    free(order0);
    if (!rc)
        rc = same_inputs(parts, n, err);
    if (rc && lenient) {
        /* A shard finding parts of another run (a leftover folder): not
         * yet; the shard that replaces the leftover joins. */
        rc = 0;
        stage_abort(&st);
        goto done;
    }
    char name[96];
    for (int k = 0; k < n && !rc; k++) {
        snprintf(name, sizeof name, "summary.shard-%d-of-%d.json", k + 1, n);
        parts[k].fd = fs_open_folder(st.root_fd, parts[k].folder);
        if (parts[k].fd < 0)
            rc = err_fail(err, "%s/%s: cannot open: %s", out, parts[k].folder, strerror(errno));
        if (!rc)
            rc = check_part(&st, &parts[k], err);
        if (!rc)
            rc = link_part(&st, &parts[k], name, err);
        if (parts[k].fd >= 0)
            close(parts[k].fd);
        parts[k].fd = -1;
    }
    cJSON *root = NULL;
    if (!rc) {
        root = cJSON_CreateObject();
        static const enum schema_key head[] = {SK_VERSION, SK_SCENE, SK_SCENE_NOTE};
        for (int i = 0; i < 3; i++)
            if (schema_get_string(parts[0].root, head[i]))
                schema_put_string(root, head[i], schema_get_string(parts[0].root, head[i]));
        cJSON *items = schema_put_array(root, SK_ITEMS);
        const cJSON *nm;
        cJSON_ArrayForEach(nm, order) {
            cJSON *e = cJSON_IsString(nm) ? joined_entry(&st, parts, n, nm->valuestring, ffmpeg,
                                                         quiet, err)
                                          : NULL;
            if (!e) {
                rc = -1;
                break;
            }
            cJSON_AddItemToArray(items, summary_entry_digest(e));
        }
    }
    if (!rc) {
        char *old_text = stage_old_summary(&st, MERGE_SUMMARY_MAX);
        struct summary_old *old = summary_old_parse(old_text);
        free(old_text);
        rc = stage_carry(&st, keep_unowned, old, err);
        summary_old_free(old);
    }
    if (!rc) {
        rc = summary_write_json(&st, "summary.json", root, err);
        root = NULL;
    }
    cJSON_Delete(root);
    if (!rc)
        rc = stage_commit(&st, err);
    if (rc) {
        stage_abort(&st);
    } else {
        for (int k = 0; k < n; k++)
            stage_remove_beside(&st, parts[k].folder);
        rc = 1;
    }
done:
    for (int k = 0; k < n; k++) {
        if (parts[k].fd >= 0)
            close(parts[k].fd);
        cJSON_Delete(parts[k].root);
    }
    free(parts);
    stage_close(&st);
    return rc;
}

/* The scene folders of out (a folder with a summary.json, not a shard's),
 * their names listed in buf ("a, b, ..."); returns how many. */
static int joined_scenes(const char *out, char *buf, size_t n)
{
    DIR *d = opendir(out);
    int count = 0;
    size_t len = 0;
    buf[0] = 0;
    for (struct dirent *e; d && (e = readdir(d));) {
        if (e->d_name[0] == '.' || strstr(e->d_name, ".shard-"))
            continue;
        char path[4400];
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s/summary.json", out, e->d_name);
        if (lstat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
            continue;
        if (count < 8 && len < n)
            len += (size_t)snprintf(buf + len, n - len, "%s%s", count ? ", " : "", e->d_name);
        else if (count == 8 && len < n)
            len += (size_t)snprintf(buf + len, n - len, ", ...");
        count++;
    }
    if (d)
        closedir(d);
    return count;
}

int merge_all(const char *out, const char *ffmpeg, int quiet, struct ap_diag *diag)
{
    DIR *d = opendir(out);
    if (!d) {
        err_diag_add(diag, "apogee: --merge %s: %s", out, strerror(errno));
        return -1;
    }
    /* Every STEM.shard-K-of-N names a set (STEM, N) to join. */
    AP_VEC(char *) stems = {0};
    AP_VEC(int) counts = {0};
    int refused = 0;
    for (struct dirent *e; (e = readdir(d));) {
        const char *p = strstr(e->d_name, ".shard-");
        char *end = NULL, *end2 = NULL;
        long k = p ? strtol(p + 7, &end, 10) : 0, nn = 0;
        if (end && strncmp(end, "-of-", 4) == 0)
            nn = strtol(end + 4, &end2, 10);
        if (!p || p == e->d_name || !end2 || *end2 || k < 1 || nn < k || nn > 100000)
            continue;
        size_t len = (size_t)(p - e->d_name);
        int seen = 0;
        for (size_t i = 0; i < stems.n && !seen; i++)
            seen = counts.v[i] == nn && strlen(stems.v[i]) == len &&
                   strncmp(stems.v[i], e->d_name, len) == 0;
        if (seen)
            continue;
        char *stem = mem_strdup(e->d_name);
        stem[len] = 0;
        if (stem[0] == '.' || strstr(stem, ".shard-")) {
            /* "..shard-1-of-3" would make the scene "." (OUT itself). */
            err_diag_add(diag, "apogee: --merge %s: %s is not a shard folder of a scene (a scene's "
                        "name does not start with '.' or hold '.shard-'): left alone", out,
                        e->d_name);
            free(stem);
            refused = 1;
            continue;
        }
        vec_push(&stems, stem);
        vec_push(&counts, (int)nn);
    }
    closedir(d);
    int joined = 0, failed = 0;
    for (size_t i = 0; i < stems.n; i++) {
        struct ap_err err;
        int r = merge_scene(out, stems.v[i], counts.v[i], ffmpeg, quiet, 0, &err);
        if (r < 0) {
            err_diag_add(diag, "apogee: --merge: %s", err.msg);
            failed = 1;
        } else if (r == 0) {
            char missing[256] = "";
            int nmiss = 0;
            for (int k = 1; k <= counts.v[i]; k++) {
                char part[STAGE_STEM_MAX + 128];
                snprintf(part, sizeof part, "%s/%s.shard-%d-of-%d/summary.shard-%d-of-%d.json",
                         out, stems.v[i], k, counts.v[i], k, counts.v[i]);
                struct stat sb;
                if (stat(part, &sb) == 0)
                    continue;
                size_t len = strlen(missing);
                if (nmiss++ < 20 && len < sizeof missing - 16)
                    snprintf(missing + len, sizeof missing - len, "%s%d", len ? ", " : "", k);
            }
            err_diag_add(diag, "apogee: --merge: %s/%s: not every one of its %d shards has "
                        "finished: %d missing (%s%s), each writes %s/%s.shard-K-of-%d/", out,
                        stems.v[i], counts.v[i], nmiss, missing, nmiss > 20 ? ", ..." : "",
                        out, stems.v[i], counts.v[i]);
            failed = 1;
        } else {
            joined++;
            if (!quiet)
                printf("%s/%s: joined %d shard%s\n", out, stems.v[i], counts.v[i],
                       counts.v[i] == 1 ? "" : "s");
        }
        free(stems.v[i]);
    }
    vec_free(&stems);
    vec_free(&counts);
    if (refused)
        return -1;
    if (!joined && !failed) {
        /* A join job that runs after the last shard joined them: done. */
        char scenes[512];
        int n = joined_scenes(out, scenes, sizeof scenes);
        if (n > 0) {
            if (!quiet)
                printf("apogee: --merge %s: nothing to join: %s %s joined\n", out, scenes,
                       n == 1 ? "is" : "are");
            return 0;
        }
        err_diag_add(diag, "apogee: --merge %s: no shard folders (SCENE.shard-K-of-N) to join",
                    out);
    }
    return failed || !joined ? -1 : joined;
}
