/* libFuzzer harness: scene text -> parse -> validate -> model -> layout ->
 * simplification, everything a run does before OpenGL, and the vector
 * files (into memory) of a figure whose `format` asks for them. Any crash,
 * hang, leak or sanitizer report on an input is a bug; so is a valid scene
 * whose layout or vector file fails.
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
#include "vector/vector.h"

/* A harness run must stay fast: items larger than this are validated but
 * not laid out. */
#define FUZZ_MAX_PX 2048

static struct font *font;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The PDF, SVG and EPS the item's format names, into memory: each must be
 * written, and an SVG must be one whole document. */
static void vector_files(const struct dlist *dl, const struct render_opts *ro)
{
    static const enum vector_format fmt[] = {[FORMAT_PDF] = VECTOR_PDF,
                                             [FORMAT_SVG] = VECTOR_SVG,
                                             [FORMAT_EPS] = VECTOR_EPS};
    for (int f = FORMAT_PDF; f < FORMAT_COUNT; f++) {
        if (!(ro->formats & (1u << f)))
            continue;
        double page[2];
        scene_page_pt(ro, page);
        struct vector_doc doc = {page[0], page[1], ro->dpi, "fuzz", "fuzz", "apogee", -1, NULL};
        struct strbuf buf = {0};
        struct ap_err err;
        if (vector_write(dl, fmt[f], &doc, &buf, &err)) {
            fprintf(stderr, "fuzz_scene: %s failed: %s\n", scene_format_ext[f], err.msg);
            abort();
        }
        static const char end[] = "</svg>\n";
        if (f == FORMAT_SVG && (buf.n < 40 || memcmp(buf.s, "<?xml", 5) != 0 ||
                                memcmp(buf.s + buf.n - 7, end, 7) != 0)) {
            fprintf(stderr, "fuzz_scene: the SVG is not one whole document\n");
            abort();
        }
        free(buf.s);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!font) {
        struct ap_err err;
        char *sub = NULL;
        if (font_open("DejaVu Sans", &font, &sub, &err)) {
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
    err_diag_free(&diag);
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
            struct layout_opts fo;
            pipeline_fig_opts(ro, font, it->kind == ITEM_ANIMATION, &fo);
            struct dlist dl;
            struct layout_report rep;
            if (layout_figure(&plot, &fo, &dl, &rep, &err) == 0) {
                rdp_dlist(&dl, ro->tolerance, &rep);
                vector_files(&dl, ro);
                dlist_free(&dl);
            } else {
                fprintf(stderr, "fuzz_scene: layout failed on a valid scene: %s\n", err.msg);
                abort();
            }
            layout_report_free(&rep);
            plot_free(&plot);
        }
        quantity_free(&q);
    }
    scene_free(&s);
    return 0;
}
