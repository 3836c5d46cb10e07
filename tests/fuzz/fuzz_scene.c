/* libFuzzer harness: scene text -> parse -> validate -> model -> layout ->
 * simplification, everything a run does before OpenGL. Any crash, hang,
 * leak or sanitizer report on an input is a bug; so is a valid scene whose
 * layout fails.
 *
 *   meson setup build-fuzz -Dfuzz=true && ninja -C build-fuzz
 *   build-fuzz/tests/fuzz/fuzz_scene -max_total_time=60 tests/fuzz/corpus/scene
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "figure/layout.h"
#include "pipeline.h"
#include "scene/scene.h"
#include "simplify/rdp.h"
#include "task/task.h"
#include "text/font.h"

/* A harness run must stay fast: items larger than this are validated but
 * not laid out. */
#define FUZZ_MAX_PX 2048

static struct text_font *font;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!font) {
        struct ap_err err;
        char *sub = NULL;
        if (text_font_open("DejaVu Sans", &font, &sub, &err)) {
            fprintf(stderr, "fuzz_scene: %s\n", err.msg);
            abort();
        }
        free(sub);
    }
    char path[] = "/tmp/apogee-fuzz-XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        return 0;
    if (size && write(fd, data, size) != (ssize_t)size) {
        close(fd);
        unlink(path);
        return 0;
    }
    close(fd);
    struct scene s;
    struct ap_diag diag = {0};
    int rc = scene_load(path, &s, &diag);
    unlink(path);
    ap_diag_free(&diag);
    for (size_t i = 0; rc == 0 && i < s.nitems; i++) {
        const struct item *it = &s.items[i];
        if (it->opts.width > FUZZ_MAX_PX || it->opts.height > FUZZ_MAX_PX)
            continue;
        struct plot plot;
        struct quantities q;
        struct ap_err err;
        memset(&q, 0, sizeof q);
        if (task_build(it->task, &it->params, it->args, it->title, &plot, &q, &err) == 0) {
            const struct render_opts *ro = &it->opts;
            struct fig_opts fo;
            pipeline_fig_opts(ro, font, it->kind == ITEM_ANIMATION, &fo);
            struct dlist dl;
            struct fig_report rep;
            if (fig_layout(&plot, &fo, &dl, &rep, &err) == 0) {
                simplify_dlist(&dl, ro->tolerance, &rep);
                dl_free(&dl);
            } else {
                fprintf(stderr, "fuzz_scene: layout failed on a valid scene: %s\n", err.msg);
                abort();
            }
            fig_report_free(&rep);
            plot_free(&plot);
        }
        quantities_free(&q);
    }
    scene_free(&s);
    return 0;
}
