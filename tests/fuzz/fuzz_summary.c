/* libFuzzer harness: the summaries apogee reads back. Each input is the
 * text of a summary.json (an earlier run's, which an incremental run and
 * --only trust no further than they check) or of a shard's part. The
 * harness
 *   - parses it as an old summary and asks it what a run asks: whether
 *     items are up to date against a folder holding a.png and d/frame,
 *     which item owns a.png, d, "../x" and "", and each item's warnings;
 *   - puts it as the part of a one-shard run, beside a.png and d/, and
 *     joins it (merge_scene), then deletes what the join made.
 * It must never crash, leak or read outside the folders; a join that
 * succeeds must leave a summary.json that parses back.
 *
 *   meson setup build-fuzz -Dfuzz=true && ninja -C build-fuzz
 *   build-fuzz/tests/fuzz/fuzz_summary -max_total_time=60 tests/fuzz/corpus/summary
 */
#define _XOPEN_SOURCE 700 /* nftw */
#include <cjson/cJSON.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output/merge.h"
#include "output/summary.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[] = "/tmp/apogee-fuzz-summary-XXXXXX";
static char out[sizeof dir + 8];

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb, (void)flag, (void)ftw;
    remove(path);
    return 0;
}

/* rm -rf path, without following links. */
static void remove_tree(const char *path)
{
    nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void cleanup(void)
{
    remove_tree(dir);
}

static void make_dir(const char *path)
{
    if (mkdir(path, 0700) != 0)
        abort();
}

static void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, n, f) != n || fclose(f) != 0)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!out[0]) {
        /* A part may ask the join for videos: no ffmpeg is ever found. */
        setenv("PATH", "/nonexistent", 1);
        if (!mkdtemp(dir))
            abort();
        snprintf(out, sizeof out, "%s/out", dir);
        atexit(cleanup);
    }
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = 0;

    /* An earlier run's folder: a file and an animation's frames. */
    remove_tree(out);
    char path[256];
    make_dir(out);
    snprintf(path, sizeof path, "%s/s.shard-1-of-1", out);
    make_dir(path);
    snprintf(path, sizeof path, "%s/s.shard-1-of-1/d", out);
    make_dir(path);
    snprintf(path, sizeof path, "%s/s.shard-1-of-1/a.png", out);
    write_file(path, "x", 1);
    snprintf(path, sizeof path, "%s/s.shard-1-of-1/d/frame_00000.png", out);
    write_file(path, "y", 1);

    struct summary_old *old = summary_old_parse(text);
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    snprintf(path, sizeof path, "%s/s.shard-1-of-1", out);
    int folder = open(path, O_RDONLY | O_DIRECTORY);
    cJSON *doc = cJSON_Parse(text);
    const cJSON *it;
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(doc, "items")) {
        const char *name = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(it, "name"));
        const char *in = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(it, "inputs"));
        if (!name)
            continue;
        summary_old_current(old, name, in ? in : "", folder);
        const char *w[4];
        size_t nw = summary_old_warnings(old, name, w, 4);
        for (size_t i = 0; i < nw && i < 4; i++)
            if (!w[i])
                abort();
    }
    static const char *const rels[] = {"a.png", "d", "../x", "", "summary.json"};
    for (size_t i = 0; i < sizeof rels / sizeof *rels; i++)
        summary_old_owner(old, rels[i]);
    summary_old_free(old);
    cJSON_Delete(doc);
    if (fd >= 0)
        close(fd);
    if (folder >= 0)
        close(folder);

    /* The same text as a one-shard part, joined. */
    snprintf(path, sizeof path, "%s/s.shard-1-of-1/summary.shard-1-of-1.json", out);
    write_file(path, data, size);
    struct ap_err err;
    int r = merge_scene(out, "s", 1, NULL, 1, 0, &err);
    if (r == 1) {
        snprintf(path, sizeof path, "%s/s/summary.json", out);
        FILE *f = fopen(path, "rb");
        char buf[1 << 16];
        size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
        if (f)
            fclose(f);
        buf[n] = 0;
        cJSON *back = n < sizeof buf - 1 ? cJSON_Parse(buf) : NULL;
        if (n < sizeof buf - 1 && !back) {
            fprintf(stderr, "fuzz_summary: the joined summary.json does not parse\n");
            abort();
        }
        cJSON_Delete(back);
    }
    free(text);
    return 0;
}
