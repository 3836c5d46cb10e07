/* apogee: projectile-motion figures from declarative scene files.
 *
 * main() reads the command line (options.c), validates every scene before anything is
 * drawn (one bad scene renders nothing and exits 2), then hands the scenes
 * to the pipeline. It is the only place that prints errors or exits.
 */
#include <errno.h>
#include <limits.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apogee_config.h"
#include "core/err.h"
#include "core/mem.h"
#include "core/shortest.h"
#include "output/compare.h"
#include "output/gallery.h"
#include "output/merge.h"
#include "output/video.h"
#include "render/render.h"
#include "output/depfile.h"
#include "options.h"
#include "pipeline.h"
#include "scene/scene.h"
#include "task/task.h"

enum { EXIT_RENDER = 1, EXIT_USAGE = 2 };

/* The longest path apogee writes (the buffers it builds them in are 4096). */
#define PATH_BUDGET 4000

static void usage(FILE *f)
{
    fprintf(f,
        "usage: apogee [OPTIONS] SCENE...\n"
        "       apogee --merge OUT [--video]\n"
        "\n"
        "Render the figures of projectile-motion scene files (INI) to PNG (and PDF,\n"
        "SVG or EPS), with a summary.json of every number shown, under OUT/SCENE/.\n"
        "\n"
        "options:\n"
        "  -o, --out DIR     output root (default: out)\n"
        "  -j, --jobs N      PNG encoder threads (default: the number of CPUs)\n"
        "      --only NAME   render only the items named NAME (repeatable)\n"
        "      --check       parse and validate the scenes, render nothing\n"
        "      --video       also assemble each animation into OUT/SCENE/NAME.mp4\n"
        "                    (H.264, yuv420p, at its fps) with ffmpeg (must be on PATH);\n"
        "                    an animation's own video key (video = mp4, webm, gif)\n"
        "                    takes its place, and makes its videos without --video\n"
        "      --csv         also write NAME.csv of every figure's series (as csv = on)\n"
        "      --format LIST every figure in these formats, whatever its format key:\n"
        "                    png, pdf, svg, eps, e.g. --format png,pdf (animations stay\n"
        "                    PNG sequences)\n"
        "      --strict      exit 1 when there is any warning (a figure too small for\n"
        "                    its text, an unreachable target, a missing font ...); the\n"
        "                    files are still written\n"
        "      --no-wait     fail at once when another apogee run is writing a scene's\n"
        "                    output folder (by default the run waits for it)\n"
        "      --force       render every item, also those that are up to date (by\n"
        "                    default an item whose keys, scene path, font file and\n"
        "                    apogee version are those its summary.json records, and\n"
        "                    whose files are there with their recorded SHA-256, is not\n"
        "                    rendered again; -v says 'up to date')\n"
        "      --depfile FILE  write a make/ninja depfile: OUT and each\n"
        "                    OUT/SCENE/summary.json depend on the scene files and the\n"
        "                    font files they use (docs/meson/ is a meson example)\n"
        "      --shard K/N   render the K-th of N shares of the work (figures whole,\n"
        "                    animations' frames in contiguous ranges, balanced by\n"
        "                    pixels) into OUT/SCENE.shard-K-of-N/; the last shard to\n"
        "                    finish joins them into OUT/SCENE as one run would write it\n"
        "      --merge OUT   join the finished shard folders in OUT (copied together\n"
        "                    from several machines); with --video, also the videos;\n"
        "                    exit 0 when the last shard joined them already\n"
        "      --compare DIR compare the outputs with DIR, an earlier run's OUT: per\n"
        "                    item identical, within tolerance, changed, new or missing;\n"
        "                    OUT/compare/compare.json and NAME.diff.png for changed\n"
        "                    PNGs; exit 1 unless everything is within tolerance\n"
        "      --rtol X      relative tolerance of quantities for --compare (1e-9)\n"
        "      --image-tol X largest RMS difference (0..255) of a PNG that is still\n"
        "                    within tolerance for --compare (default 0: equal pixels)\n"
        "      --gallery     write OUT/index.html: every item's thumbnail, keys,\n"
        "                    quantities and files on one self-contained page (with\n"
        "                    --compare, the changed items first, with their diffs)\n"
        "  -q, --quiet       print errors only (and, with --strict, the warnings that\n"
        "                    fail the run; with --compare, the changed, new and\n"
        "                    missing items)\n"
        "  -v, --verbose     print per-item timings and RDP statistics\n"
        "  -h, --help        this help, with every scene key\n"
        "      --keys [TASK...]  every task's (or the TASKs': numbers or names) keys,\n"
        "                    defaults and ranges, and the quantities it reports with\n"
        "                    their units, as Markdown tables (docs/tasks.md's)\n"
        "  -V, --version     version\n"
        "\n");
    fprintf(f,
        "exit status: 0 all rendered; 1 a render or I/O failure; 2 a usage or scene\n"
        "error (then nothing is rendered).\n"
        "\n"
        "output: OUT/SCENE/NAME.png (and .pdf, .svg, .eps) for [figure NAME],\n"
        "OUT/SCENE/NAME/frame_00000.png ... for [animation NAME], and\n"
        "OUT/SCENE/summary.json; SCENE is the scene file's name without its\n"
        "extension. PDF, SVG and EPS pages have the figure's size (85mm is 240.9 pt),\n"
        "with fonts embedded (SVG names DejaVu Sans) and task 11's globe as an image\n"
        "at dpi; set SOURCE_DATE_EPOCH to date them (by default they carry no date).\n"
        "A run writes OUT/SCENE in a private folder\n"
        "beside it and swaps it in whole when every file is written, so OUT/SCENE\n"
        "always holds one complete run (a failed run leaves the old one). summary.json\n"
        "is the folder's manifest: a run removes the files of items the scene no longer\n"
        "has and keeps everything else (with --only, the other items; files put there\n"
        "by hand); a folder with files but no summary.json is refused.\n"
        "\n"
        "limits (checked at validation): 4 million integration steps an item, a figure\n"
        "8192x8192 px, an animation frame 40 Mpx and 2e10 pixels in all its frames.\n");
}

/* The longest default, range or meaning the key tables print. */
#define KEY_TEXT_MAX 256

/* Append to the string in buf (n bytes), truncating; buf stays terminated. */
static void append(char *buf, size_t n, const char *a, const char *b, const char *c)
{
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s%s", a, b, c);
}

/* A key's default as a scene writes it: the number, the list's values with
 * `sep` between them, or the choice word between two `quote`s. */
static void key_default(const struct key_spec *k, const char *sep, const char *quote,
                        char *buf, size_t n)
{
    char word[KEY_WORD_MAX];
    if (k->kind == KEY_CHOICE) {
        const char *w = task_key_choice(k, (int)k->def, word);
        snprintf(buf, n, "%s%s%s", quote, w ? w : "", quote);
    } else if (k->flags & KEY_AUTO) {
        snprintf(buf, n, "%sauto%s", quote, quote);
    } else if (k->kind != KEY_LIST) {
        shortest_format(buf, n, k->def);
    } else {
        buf[0] = '\0';
        for (const char *c = k->def_list ? k->def_list : ""; *c;) {
            size_t len = strcspn(c, ",");
            snprintf(word, sizeof word, "%.*s", (int)len, c);
            append(buf, n, c == k->def_list ? "" : sep, word, "");
            c += len + (c[len] == ',');
        }
    }
}

/* A key's help line, with `unit` in parentheses when there is one. */
static void key_meaning(const struct key_spec *k, const char *unit, char *buf, size_t n)
{
    snprintf(buf, n, "%s%s%s%s", k->help, *unit ? " (" : "", unit, *unit ? ")" : "");
}

/* "  key = default      meaning", the meaning wrapped at 79 columns under
 * its own column; a long "key = default" puts the meaning on the next line. */
static void help_line(const char *def, const char *meaning)
{
    enum { COL = 21, WIDTH = 79 };
    int col = printf("  %-18s", def);
    if (col > COL - 1) {
        printf("\n%*s", COL - 1, "");
        col = COL - 1;
    }
    for (const char *w = meaning; *w;) {
        size_t len = strcspn(w, " ");
        if (col + 1 + (int)len > WIDTH && col > COL - 1) {
            printf("\n%*s", COL - 1, "");
            col = COL - 1;
        }
        col += printf(" %.*s", (int)len, w);
        w += len;
        w += strspn(w, " ");
    }
    putchar('\n');
}

static void help_keys(void)
{
    printf("\nscene file:\n"
           "  [scene]            optional defaults for the file's items: every key below\n"
           "                     except task, title, fps and frames\n"
           "  [figure NAME]      one PNG; NAME uses letters, digits, '-' and '_'\n"
           "  [animation NAME]   a PNG sequence: the projectile moving with its trail;\n"
           "                     also fps = 30, frames = 120 (1..100000), duration (s of\n"
           "                     video), speed (1 = real time), clock = on, reveal = on,\n"
           "                     readout = off (on: t, x, y, vx, vy, |v| in the clock's box),\n"
           "                     video = mp4, webm, gif, keep_frames = yes, crf (README)\n"
           "\n"
           "keys of every item:\n"
           "  task = N|NAME      the task: its number or name, listed below (required)\n"
           "  width = 1600       image width: px (the default unit), mm, cm or in, e.g.\n"
           "                     width = 85mm; at least 64 px and 1 in, at most 8192 px\n"
           "  height = 1000      image height, likewise (the launch height is h)\n"
           "  dpi = 100          pixels per inch: with a physical width or height it fixes\n"
           "                     the pixel size; text and lines are sized in points\n"
           "  font_size = 10     base text size, pt (ticks, legend; titles and labels are\n"
           "                     larger); default 10 when width or height is in mm, cm or\n"
           "                     in, else 11.5. Lines and markers scale with it\n"
           "  legend = auto      auto (inside where it hides nothing, else outside), off,\n"
           "                     inside, outside, top-left, top-right, bottom-left,\n"
           "                     bottom-right\n"
           "  markers = auto     per-step markers: auto (those that would touch the last\n"
           "                     one drawn are left out; the legend says how many are\n"
           "                     shown), on (every step), off\n"
           "  time_marks = off   a dot on every path every this many seconds (0.1), or\n"
           "                     auto (1, 2 or 5 x 10^n s: 8 to 25 dots), as PhET draws\n"
           "  vectors = off      arrows on the paths, a list of velocity, components,\n"
           "                     acceleration, forces: at the time marks (else at five\n"
           "                     times) in a figure, on the ball in every frame; the\n"
           "                     legend's sample of each is its scale bar (\"2 m/s\")\n"
           "  vector_labels = off  on: each arrow's magnitude beside it\n"
           "  alt = TEXT         the figure's alternative text (SVG desc, PDF Subject, PNG\n"
           "                     Description, summary.json, gallery); default: written\n"
           "                     from its title, axes, legend and results\n"
           "  grid = on          grid lines at the ticks: on or off\n"
           "  xlim = LO, HI      x axis range of the (main) panel; default: from the data\n"
           "  ylim = LO, HI      y axis range of the (main) panel\n"
           "  xlabel = TEXT      x axis label of the (main) panel\n"
           "  ylabel = TEXT      y axis label of the (main) panel\n"
           "  csv = off          on: also write NAME.csv (series,panel,t,x,y per point)\n"
           "  format = png       a figure's files, a list of png, pdf, svg, eps (e.g.\n"
           "                     format = png, pdf): vector files have the figure's\n"
           "                     physical size, real text and the same drawing as the PNG;\n"
           "                     in [scene] it sets the figures' (animations are PNG)\n"
           "  tolerance = 0.25   RDP simplification tolerance, px\n"
           "  font = DejaVu Sans a fontconfig pattern or a font file; characters it lacks\n"
           "                     (CJK, Arabic ...) come from fontconfig's fallbacks\n"
           "  title = TEXT       the figure title (default: task and inputs); none: no\n"
           "                     title block at all (for a caption in the paper)\n"
           "  legend_labels = A | - | C\n"
           "                     the legend's texts in order, one an entry ('-' keeps\n"
           "                     its own); another count is an error naming the entries\n"
           "  png_level = N      zlib level 1..9 (default 2: fast; 9: smallest files)\n"
           "  sweep = overlay    how a swept key is shown: overlay, panels, separate\n"
           "                     (one PNG a value, NAME_theta-30.png), frames (animations)\n"
           "\n"
           "sweeps: any real-valued task key takes a list or an inclusive range,\n"
           "  theta = 15, 30, 45   or   theta = 10:80:5   (at most two keys, 1000 values)\n");
    size_t n;
    const struct task *const *all = task_all(&n);
    for (size_t i = 0; i < n; i++) {
        const struct task *m = all[i];
        printf("\ntask %d '%s': %s\n", m->number, m->name, m->title);
        for (size_t k = 0; k < m->nkeys; k++) {
            const struct key_spec *s = &m->keys[k];
            char val[KEY_TEXT_MAX], def[KEY_TEXT_MAX + 40], meaning[KEY_TEXT_MAX];
            key_default(s, ",", "", val, sizeof val);
            snprintf(def, sizeof def, "%s = %s", s->name, val);
            key_meaning(s, s->unit, meaning, sizeof meaning);
            help_line(def, meaning);
        }
    }
    printf("\nangles are in degrees, everything else in SI units. Example:\n"
           "  [figure trajectory]\n  task = analytic\n  u = 10\n  theta = 42\n");
}

/* UTF-8 for the less-than-or-equal sign of the key ranges. */
#define LESS_EQ "\xE2\x89\xA4"

/* The unit in words for docs/tasks.md: angles are in degrees. */
static const char *key_unit_words(const struct key_spec *k)
{
    return (k->flags & KEY_ANGLE) || strcmp(k->unit, "deg") == 0 ? "degrees" : k->unit;
}

/* A choice key's words: `a`, `b` or `c`. */
static void choice_words(const struct key_spec *k, char *buf, size_t n)
{
    char w[KEY_WORD_MAX], next[KEY_WORD_MAX];
    buf[0] = '\0';
    for (int i = 0; task_key_choice(k, i, w); i++) {
        append(buf, n, i == 0 ? "" : task_key_choice(k, i + 1, next) ? ", " : " or ", "`", w);
        append(buf, n, "`", "", "");
    }
}

/* The accepted values: `lo < key <= hi` with the table's bounds (a bound
 * that is infinite is left out), for a list each of its values. */
static void key_range(const struct key_spec *k, char *buf, size_t n)
{
    char lo[64] = "", hi[64] = "", num[32];
    if (k->kind == KEY_CHOICE) {
        choice_words(k, buf, n);
        return;
    }
    if (isfinite(k->min)) {
        shortest_format(num, sizeof num, k->min);
        snprintf(lo, sizeof lo, "%s %s ", num, (k->flags & KEY_MIN_OPEN) ? "<" : LESS_EQ);
    }
    if (isfinite(k->max)) {
        shortest_format(num, sizeof num, k->max);
        snprintf(hi, sizeof hi, " %s %s", (k->flags & KEY_MAX_OPEN) ? "<" : LESS_EQ, num);
    }
    snprintf(buf, n, "%s%s`%s`%s%s", k->kind == KEY_LIST ? "each value: " : "", lo, k->name,
             hi, k->kind == KEY_INT ? ", a whole number" : "");
}

/* One Markdown table cell; a '|' in the text is escaped. */
static void md_cell(const char *s)
{
    fputs("| ", stdout);
    for (; *s; s++) {
        if (*s == '|')
            putchar('\\');
        putchar(*s);
    }
    putchar(' ');
}

/* One key's row: name, default, range, and meaning with its unit. */
static void keys_row(const struct key_spec *k)
{
    char cell[KEY_TEXT_MAX];
    snprintf(cell, sizeof cell, "`%s`", k->name);
    md_cell(cell);
    key_default(k, ", ", "`", cell, sizeof cell);
    md_cell(cell);
    key_range(k, cell, sizeof cell);
    md_cell(cell);
    key_meaning(k, key_unit_words(k), cell, sizeof cell);
    md_cell(cell);
    puts("|");
}

/* The unit of a quantity in words: angles are in degrees. */
static const char *quantity_unit_words(const struct quantity_spec *q)
{
    return strcmp(q->unit, "deg") == 0 ? "degrees" : q->unit;
}

/* One reported quantity's row: name, unit, when it is reported, meaning
 * (with a list's or a record list's shape). */
static void quantity_row(const struct quantity_spec *q)
{
    char cell[2 * KEY_TEXT_MAX];
    snprintf(cell, sizeof cell, "`%s`", q->name);
    md_cell(cell);
    md_cell(quantity_unit_words(q));
    snprintf(cell, sizeof cell, q->when ? "when `%s`" : "always", q->when);
    md_cell(cell);
    if (q->kind == Q_LIST) {
        snprintf(cell, sizeof cell, "%s (a list)", q->meaning);
    } else if (q->kind == Q_RECORDS) {
        snprintf(cell, sizeof cell, "%s; a list of records of", q->meaning);
        for (const char *c = q->fields; *c;) {
            size_t len = strcspn(c, ",");
            char field[QUANTITY_NAME_MAX + 8];
            snprintf(field, sizeof field, " `%.*s`", (int)len, c);
            append(cell, sizeof cell, c == q->fields ? "" : ",", field, "");
            c += len + (c[len] == ',');
        }
    } else {
        snprintf(cell, sizeof cell, "%s", q->meaning);
    }
    md_cell(cell);
    puts("|");
}

/* Task t's keys, then the quantities it reports, as Markdown tables. */
static void print_task_tables(const struct task *t)
{
    puts("| key | default | range | meaning |\n| --- | --- | --- | --- |");
    for (size_t k = 0; k < t->nkeys; k++)
        keys_row(&t->keys[k]);
    puts("\n| reports | unit | when | meaning |\n| --- | --- | --- | --- |");
    for (size_t k = 0; k < t->nquantities; k++)
        quantity_row(&t->quantities[k]);
}

/* The task a word names: its number or its name; NULL if none. */
static const struct task *task_named(const char *word)
{
    char *end;
    long number = strtol(word, &end, 10);
    return *end || end == word ? task_by_name(word) : task_by_number((int)number);
}

/* --keys: every task's tables under its heading; --keys TASK...: those
 * tasks' tables alone (docs/tasks.md has one a section). */
static int print_keys_markdown(int argc, char **argv)
{
    size_t n;
    const struct task *const *all = task_all(&n);
    if (argc == 0) {
        for (size_t i = 0; i < n; i++) {
            const struct task *t = all[i];
            printf("%s#### Task %d `%s`: %s\n\n", i ? "\n" : "", t->number, t->name, t->title);
            print_task_tables(t);
        }
        return 0;
    }
    for (int i = 0; i < argc; i++) {
        if (!task_named(argv[i])) {
            fprintf(stderr, "apogee: --keys: no task '%s' (a number from 1 to %zu, or a "
                    "name: apogee --keys lists them)\n", argv[i], n);
            return EXIT_USAGE;
        }
    }
    for (int i = 0; i < argc; i++) {
        printf("%s", i ? "\n" : "");
        print_task_tables(task_named(argv[i]));
    }
    return 0;
}

/* --compare DIR must name a folder, and not OUT itself (the run would
 * replace the baseline before comparing with it). */
static int compare_check(const char *base, const char *out, struct ap_diag *diag)
{
    struct stat b, o;
    if (stat(base, &b) != 0) {
        err_diag_add(diag, "apogee: --compare %s: %s", base, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(b.st_mode)) {
        err_diag_add(diag, "apogee: --compare %s: not a folder (give an earlier run's -o folder)",
                    base);
        return -1;
    }
    if (stat(out, &o) == 0 && o.st_dev == b.st_dev && o.st_ino == b.st_ino) {
        err_diag_add(diag, "apogee: --compare %s: is the output folder itself (-o %s); compare "
                    "with a copy of an earlier run, e.g. cp -al %s baseline", base, out, out);
        return -1;
    }
    return 0;
}

/* --merge OUT: join the shards in OUT (with --video, their animations'
 * videos too). */
static int merge_run(const char *out, const struct run_opts *o)
{
    char *ffmpeg = o->video ? video_find_ffmpeg() : NULL;
    if (o->video && !ffmpeg) {
        fprintf(stderr, "apogee: --video: ffmpeg is not on PATH (apt-get install ffmpeg)\n");
        return EXIT_USAGE;
    }
    struct ap_diag diag = {0};
    int r = merge_all(out, ffmpeg, o->quiet, &diag);
    for (size_t i = 0; i < diag.n; i++)
        fprintf(stderr, "%s\n", diag.msgs[i]);
    err_diag_free(&diag);
    free(ffmpeg);
    return r < 0 ? EXIT_RENDER : 0;
}

static int run(const struct options *op);

/* Page faults are dear on a virtual machine (a 1600x1000 image is 1,600
 * of them, a few ms), and a run touches hundreds of MB: its images, and
 * Mesa's targets and textures. glibc backs the heap with 2 MB pages when
 * its tunable glibc.malloc.hugetlb=1 is set, which only the environment
 * at start-up can do: set it and start again (before anything is loaded
 * or any thread runs), unless it is set already or APOGEE_HUGEPAGES=0.
 * Measured: 20 figures 0.66 s against 0.80 s, half the page faults. */
static void prefer_huge_pages(char **argv)
{
    const char *t = getenv("GLIBC_TUNABLES"), *opt = getenv("APOGEE_HUGEPAGES");
    if ((t && strstr(t, "glibc.malloc.hugetlb")) || (opt && strcmp(opt, "0") == 0))
        return;
    char buf[1024];
    int n = snprintf(buf, sizeof buf, "%s%sglibc.malloc.hugetlb=1", t ? t : "",
                     t && *t ? ":" : "");
    if (n < 0 || n >= (int)sizeof buf || setenv("GLIBC_TUNABLES", buf, 1) != 0)
        return;
    /* By its own path, so that ps and top name it apogee, not exe. */
    char self[PATH_MAX];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len > 0) {
        self[len] = 0;
        execv(self, argv);
    }
    execv("/proc/self/exe", argv);
    /* No /proc, or no exec: run as we are, without the tunable in children. */
    if (t)
        setenv("GLIBC_TUNABLES", t, 1);
    else
        unsetenv("GLIBC_TUNABLES");
}

int main(int argc, char **argv)
{
    prefer_huge_pages(argv);
    /* Images of a few MB are allocated and freed again for every figure
     * and frame: glibc would map and unmap each (and trim its heap), and
     * the kernel fault every page in anew, a fifth of a figure's time.
     * Keep them in the heap instead; the largest images (over 64 MB) are
     * still mapped on their own. */
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    /* The --only names; freed here whatever way run() returns. */
    char **only = calloc((size_t)argc + 1, sizeof *only);
    if (!only) {
        fprintf(stderr, "apogee: out of memory\n");
        return EXIT_RENDER;
    }
    /* The task table is checked once at start-up: a key whose field is
     * missing or of another type stops every run, not just one figure. */
    struct ap_err e;
    if (task_table_check(&e)) {
        fprintf(stderr, "apogee: internal error in the task table: %s\n", e.msg);
        free(only);
        return EXIT_RENDER;
    }
    struct options op;
    int status;
    if (options_parse(argc, argv, only, &op, &e)) {
        fprintf(stderr, "apogee: %s\n", e.msg);
        status = EXIT_USAGE;
    } else {
        status = run(&op);
    }
    free(only);
    return status;
}

/* The checks of a run that need the scenes loaded but nothing drawn: two
 * scenes into one folder, paths too long, --only names that match
 * nothing, a scene named like --compare's folder, the baseline. Appends
 * to diag; returns 0 or -1. */
static int run_validate(const struct options *op, const struct scene *scenes, size_t n,
                        struct ap_diag *diag)
{
    const struct run_opts *o = &op->run;
    /* Every path apogee builds is OUT/STEM/NAME plus at most
     * "/frame_00000.png" or a temporary suffix: refuse a root that would
     * make one longer than the system allows, rather than cut it. */
    for (size_t i = 0; i < n; i++) {
        size_t len = strlen(o->out) + 1 + strlen(scenes[i].stem) + 1 + SCENE_NAME_MAX + 48;
        if (len >= PATH_BUDGET) {
            err_diag_add(diag, "apogee: --out %.60s...: the output paths would be %zu bytes "
                         "long, more than apogee's limit of %d (PATH_MAX is 4096); use a shorter folder",
                         o->out, len, PATH_BUDGET);
            return -1;
        }
    }
    for (size_t i = 0; i < o->nonly; i++) {
        int found = 0;
        for (size_t s = 0; s < n; s++)
            for (size_t k = 0; k < scenes[s].nitems; k++)
                found |= strcmp(scenes[s].items[k].name, o->only[i]) == 0;
        if (!found) {
            err_diag_add(diag, "apogee: --only %s: no item of that name in the scenes given",
                         o->only[i]);
            return -1;
        }
    }
    for (size_t i = 0; i < n && (op->cmp.base || op->gallery); i++)
        if (strcmp(scenes[i].stem, COMPARE_DIR) == 0) {
            err_diag_add(diag, "%s:0: --compare and --gallery write %s/%s/, the folder this "
                         "scene renders into; rename the scene", scenes[i].path, o->out,
                         COMPARE_DIR);
            return -1;
        }
    if (op->cmp.base && compare_check(op->cmp.base, o->out, diag))
        return -1;
    return 0;
}

/* Load every scene named; two that render into one folder are an error.
 * Returns 0, or -1 with the errors in diag (every scene is still read, so
 * that one run reports them all). */
static int run_load(const struct options *op, struct scene *scenes, struct ap_diag *diag)
{
    int bad = 0;
    for (size_t i = 0; i < op->nscenes; i++) {
        if (scene_load(op->scenes[i], &scenes[i], diag))
            bad = 1;
        for (size_t j = 0; j < i && !bad; j++)
            if (strcmp(scenes[i].stem, scenes[j].stem) == 0) {
                err_diag_add(diag, "%s:0: renders into the same folder '%s/%s' as %s; "
                             "rename one of them", scenes[i].path, op->run.out, scenes[i].stem,
                             scenes[j].path);
                bad = 1;
            }
    }
    return bad ? -1 : 0;
}

/* Render the valid scenes, then what comes after: the depfile, the
 * comparison with a baseline, the gallery. Returns the exit status. */
static int run_render(const struct options *op, struct run_opts *o, const struct scene *scenes,
                      size_t n, struct ap_diag *diag)
{
    int status = 0;
    if (pipeline_run(scenes, n, o, diag))
        status = EXIT_RENDER;
    struct ap_err e;
    if (!status && op->depfile && depfile_write(scenes, n, o->out, op->depfile, &e)) {
        err_diag_add(diag, "apogee: --depfile: %s", e.msg);
        status = EXIT_RENDER;
    }
    const char **stems = mem_calloc(n, sizeof *stems);
    for (size_t i = 0; i < n; i++)
        stems[i] = scenes[i].stem;
    int compared = 0;
    if (!status && op->cmp.base) {
        struct compare_opts cmp = op->cmp;
        cmp.quiet = o->quiet;
        cmp.no_wait = o->no_wait;
        int r = compare_run(o->out, stems, n, &cmp, &e);
        if (r < 0)
            err_diag_add(diag, "apogee: --compare %s: %s", cmp.base, e.msg);
        if (r)
            status = EXIT_RENDER;
        compared = r >= 0;
    }
    if (op->gallery && gallery_write(o->out, stems, n, compared, &e)) {
        err_diag_add(diag, "apogee: --gallery: %s", e.msg);
        status = EXIT_RENDER;
    } else if (op->gallery && !o->quiet) {
        printf("%s/index.html\n", o->out);
    }
    free(stems);
    return status;
}

static int run(const struct options *op)
{
    switch (op->action) {
    case OPTIONS_HELP: usage(stdout); help_keys(); return 0;
    case OPTIONS_KEYS: return print_keys_markdown((int)op->nscenes, op->scenes);
    case OPTIONS_VERSION: printf("apogee %s\n", APOGEE_VERSION); return 0;
    case OPTIONS_USAGE: usage(stderr); return EXIT_USAGE;
    case OPTIONS_RUN: break;
    }
    struct run_opts o = op->run;
    if (op->merge)
        return merge_run(op->merge, &o);
    size_t n = op->nscenes;
    struct scene *scenes = mem_calloc(n, sizeof *scenes);
    struct ap_diag diag = {0};
    int bad = run_load(op, scenes, &diag) != 0;
    /* The GL context (libLLVM, the shaders: 0.1 s and 70 MB) starts now,
     * on a thread of its own, while the fonts are read and the folders
     * checked; not before the scenes are valid, so that a refusal at
     * validation costs nothing of it. --check draws nothing. */
    if (!op->check && !bad)
        o.gl_start = render_start_async();
    bad = bad || run_validate(op, scenes, n, &diag) || pipeline_resolve(scenes, n, &diag) ||
          pipeline_check(scenes, n, &o, &diag);
    int status = 0;
    if (bad) {
        status = EXIT_USAGE;
    } else if (!op->check) {
        status = run_render(op, &o, scenes, n, &diag);
    } else if (!o.quiet) {
        size_t items = 0;
        for (size_t i = 0; i < n; i++)
            items += scenes[i].nitems;
        printf("%zu scene%s, %zu item%s: valid\n", n, n == 1 ? "" : "s", items,
               items == 1 ? "" : "s");
    }
    if (o.gl_start) { /* never used: the run stopped before it drew */
        struct renderer *rd;
        struct ap_err e;
        if (!render_start_finish(o.gl_start, &rd, &e))
            render_destroy(rd);
    }
    for (size_t i = 0; i < diag.n; i++)
        fprintf(stderr, "%s\n", diag.msgs[i]);
    err_diag_free(&diag);
    for (size_t i = 0; i < n; i++)
        scene_free(&scenes[i]);
    free(scenes);
    return status;
}
