/* Vector figures (format = pdf, svg, eps) rasterised by other programs and
 * compared with apogee's own PNG of the same figure.
 *
 * Every [figure] of the shipped scenes (task1 .. task11, column, sweeps
 * less any sweep = frames; a sweep's `separate` figures one by one; names
 * read from the scene files) and extremes of our own (60 mm at 600 dpi
 * with 6 pt text, 4000 x 2500 px at 300 dpi with five panels, task 11 at
 * 60 mm / 600 dpi with 6 pt text, 640 x 400 px at 72 dpi with 14 pt text,
 * a zoom of 1e-4 m across the plot, whose curve runs 1e8 px off the page)
 * are rendered once with --format png,pdf,svg,eps. Then each vector file
 * is rasterised at the item's summary.json "dpi":
 *
 *   PDF  pdftoppm -r DPI -png -singlefile            (poppler-utils)
 *   SVG  rsvg-convert -d DPI -p DPI                  (librsvg2-bin)
 *   EPS  gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -rDPI
 *        -dGraphicsAlphaBits=4 -dTextAlphaBits=4 -dGridFitTT=0 -dEPSCrop
 *        -c "0 0 .setfilladjust2" -f IN.eps           (ghostscript)
 *
 * Ghostscript's "0 0 .setfilladjust2": by default it fills every pixel
 * that any part of a path touches (the legacy "any part of pixel" rule,
 * fill adjust 0.3), which widens each antialiased stroke by about 0.3 px
 * to one side and so moves its centre; (0, 0) makes it sample pixel
 * centres like the other two rasterisers and apogee's renderer.
 * -dGridFitTT=0: Ghostscript hints TrueType glyphs with their bytecode by
 * default, which reshapes them at small sizes; pdftoppm and rsvg-convert
 * draw the outlines as they are, and so does this.
 *
 * Each raster is checked against the PNG:
 *
 *   1. It has exactly the PNG's size (a tool that makes it 1 px larger,
 *      as pdftoppm and rsvg-convert do where the page is a fraction of a
 *      pixel more than the PNG's whole pixels, is a NOTE, and the common
 *      area is compared).
 *   2. The mean absolute difference over the image, all three channels,
 *      is under MAD_MAX (3.5 levels of 255).
 *   3. Curve centres. Inside each panel's plot_px, in every pixel column,
 *      each vertical run of chromatic pixels of the PNG (chroma =
 *      max(r,g,b) - min(r,g,b) > CHROMA_MIN) that does not touch a text
 *      box of summary.json "texts" or a legend box (both grown by 2 px)
 *      gives a chroma-weighted row centroid over the run grown by 3 px, in
 *      both images. Each run's two centroids agree within CENTRE_MAX (0.5
 *      px), unless it is an edge case (edge_case: a stroke's end, the
 *      plot's clip, an antialiased fringe, two strokes touching; counted,
 *      reported, at most EDGE_SHARE_MAX of the runs). A run with no chroma
 *      in the vector render, nor in the columns beside, that is not an
 *      edge case is a missing curve. And the mean signed difference of the
 *      centroids is at most MEAN_MAX (0.15 px): every rasteriser here
 *      agrees with the PNG to 0.02 px on average, so more is a figure
 *      moved as a whole, which the per-run bound lets through up to 0.5
 *      px. Nothing here knows a task's colours: any chromatic ink is a
 *      curve, a marker or a fill.
 *   4. The vector files are vectors: no embedded image at all, except in
 *      task 11 (model "planet"), whose globe panel is exactly one image no
 *      larger than that panel, in each of the three formats (pdfimages
 *      -list for the PDF, <image> elements in the SVG, /ImageType in the
 *      EPS). A file that merely wrapped the PNG would pass 1-3; not this.
 *
 * A missing tool is a failure naming its Debian package (the tools are
 * hard dependencies of the test suite; tools/install-deps.sh installs
 * them). A failing comparison writes a diff image (white where equal,
 * darker by 8 x |PNG - raster|) beside the renders and keeps the folder;
 * KEEP=1 keeps it always, VECTOR_DEBUG=1 prints every run off by more than
 * 0.5 px with its class (=all: every run, each classified). Rasterisers run VECTOR_JOBS
 * (default 2) at a time. By hand, test_vector --compare PNG RASTER SUMMARY
 * ITEM compares one raster (see compare_by_hand). */
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "image.h"
#include "task/task.h"

#define MAD_MAX 3.5    /* levels of 255: text is rasterised by cairo there and by our
                        * FreeType path here, and a column figure is a third text */
#define CENTRE_MAX 0.5 /* px */
#define MEAN_MAX 0.15  /* px: the mean signed centre difference (a whole figure moved) */
#define CHROMA_MIN 60  /* of 255 */
#define DARK_MAX 96    /* of 255: every channel below it, unchromatic, is black ink */
#define TEXT_GROW 2    /* px around text and legend boxes */
#define RUN_GROW 3     /* px above and below a run */
#define MISSING_SHARE 0.25
#define EDGE_SHARE_MAX 0.05 /* of a figure's runs may be edge cases off by more */
#define FRINGE_SHARE 0.6
#define BREAK_ALPHA 0.35 /* ink along a stroke's axis below this is a break in it */

enum { F_PDF, F_SVG, F_EPS, NF };
static const char *const FMT[NF] = {"pdf", "svg", "eps"};

static char dir[] = "/tmp/apogee-vector-XXXXXX";
static int keep_dir, debug_runs;

/* ---- small helpers ---- */

/* snprintf into an array, which must hold it all. */
#define PRINT(buf, ...)                                                                            \
    do {                                                                                           \
        if (snprintf(buf, sizeof buf, __VA_ARGS__) >= (int)sizeof buf) {                           \
            fprintf(stderr, "%s:%d: a path longer than %zu\n", __FILE__, __LINE__, sizeof buf);    \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

static int sh(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int sh(const char *fmt, ...)
{
    char cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return st == -1 ? -1 : WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static double jnum(const cJSON *a, int i)
{
    const cJSON *v = cJSON_GetArrayItem(a, i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Run cmds[0..n) through sh -c, `par` at a time; st[i] their exit codes. */
static void run_parallel(char **cmds, int n, int par, int *st)
{
    pid_t *pids = calloc((size_t)n, sizeof *pids);
    int next = 0, running = 0;
    while (next < n || running > 0) {
        while (next < n && running < par) {
            pid_t p = fork();
            if (p == 0) {
                execl("/bin/sh", "sh", "-c", cmds[next], (char *)NULL);
                _exit(127);
            }
            if (p < 0) {
                st[next++] = 127;
                continue;
            }
            pids[next++] = p;
            running++;
        }
        if (running == 0)
            continue;
        int status;
        pid_t done = wait(&status);
        if (done < 0)
            break;
        for (int i = 0; i < next; i++)
            if (pids[i] == done) {
                st[i] = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
                pids[i] = 0;
            }
        running--;
    }
    free(pids);
}

static void save_png(const char *path, const unsigned char *rgb, int w, int h)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    img.width = (png_uint_32)w;
    img.height = (png_uint_32)h;
    img.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&img, path, 0, rgb, 0, NULL))
        fprintf(stderr, "could not write %s\n", path);
}

/* ---- the figures ---- */

/* The [figure NAME] sections of a scene file, less any with sweep = frames. */
static int scene_figures(const char *path, char names[][64], int max)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[1024];
    int n = 0, in_fig = 0;
    while (fgets(line, sizeof line, f)) {
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '[') {
            in_fig = n < max && sscanf(p, "[figure %63[^]]]", names[n]) == 1;
            if (in_fig)
                n++;
        } else if (in_fig) {
            char key[64], val[64];
            if (sscanf(p, "%63[a-z_] = %63[a-z]", key, val) == 2 && !strcmp(key, "sweep") &&
                !strcmp(val, "frames"))
                n--, in_fig = 0;
        }
    }
    fclose(f);
    return n;
}

/* One PNG of a figure item and its three vector siblings. */
struct shot {
    char scene[64], stem[128];
    const cJSON *item;
    int extreme;
    double dpi;
};

struct stats {
    int ok_size, w, h; /* common area */
    double mad;
    long runs, within, missing, skipped, ends, fringes, clips, overlaps, bad;
    double worst, worst_end; /* off-centre: of the runs that count; of stroke ends */
    double signed_sum, mean; /* vector - PNG, over the runs that count */
    long signed_n;
    int worst_x, worst_y, end_x, end_y;
    int miss_x, miss_y;
};

static int chroma_at(const struct image *im, int x, int y)
{
    int r = px(im, x, y, 0), g = px(im, x, y, 1), b = px(im, x, y, 2);
    int hi = r > g ? (r > b ? r : b) : (g > b ? g : b);
    int lo = r < g ? (r < b ? r : b) : (g < b ? g : b);
    return hi - lo;
}

/* Boxes to keep clear of: every text box and legend box, grown. */
struct box {
    int l, t, r, b;
};

static int boxes_of(const cJSON *item, struct box **out)
{
    int n = 0, cap = 16;
    struct box *b = malloc(sizeof *b * (size_t)cap);
    const cJSON *t;
    cJSON_ArrayForEach (t, cJSON_GetObjectItem(item, "texts")) {
        const cJSON *bx = cJSON_GetObjectItem(t, "box");
        if (cJSON_GetArraySize(bx) != 4)
            continue;
        if (n == cap)
            b = realloc(b, sizeof *b * (size_t)(cap *= 2));
        b[n++] =
            (struct box){(int)floor(jnum(bx, 0)) - TEXT_GROW, (int)floor(jnum(bx, 1)) - TEXT_GROW,
                         (int)ceil(jnum(bx, 2)) + TEXT_GROW, (int)ceil(jnum(bx, 3)) + TEXT_GROW};
    }
    const cJSON *p;
    cJSON_ArrayForEach (p, cJSON_GetObjectItem(item, "panels")) {
        const cJSON *l = cJSON_GetObjectItem(p, "legend_px");
        if (cJSON_GetArraySize(l) != 4)
            continue;
        if (n == cap)
            b = realloc(b, sizeof *b * (size_t)(cap *= 2));
        b[n++] = (struct box){(int)jnum(l, 0) - TEXT_GROW, (int)jnum(l, 1) - TEXT_GROW,
                              (int)jnum(l, 2) + TEXT_GROW, (int)jnum(l, 3) + TEXT_GROW};
    }
    *out = b;
    return n;
}

static int run_touches(const struct box *b, int nb, int x, int y0, int y1)
{
    for (int i = 0; i < nb; i++)
        if (x >= b[i].l && x <= b[i].r && y1 >= b[i].t && y0 <= b[i].b)
            return 1;
    return 0;
}

/* Whether the vector render r has any chromatic ink in rows g0..g1 of
 * columns x-2 .. x+2. */
static int ink_near(const struct image *r, int x, int g0, int g1)
{
    for (int i = x - 2; i <= x + 2; i++)
        for (int j = g0; j <= g1; j++)
            if (i >= 0 && i < r->width && j >= 0 && j < r->height &&
                chroma_at(r, i, j) > CHROMA_MIN / 2)
                return 1;
    return 0;
}

/* Why a run off by more than CENTRE_MAX is an edge case, not an
 * off-centre curve (EDGE_NONE: it is not). Generic, from the PNG a and the
 * panel alone, nothing of a task's colours:
 *
 *   CLIP: the run's window reaches the plot rectangle's edge (within the
 *     3 px it is grown by, or 2 px of the left/right edge), where the plot
 *     clips the curve and the frame is drawn over it: rasterisers round a
 *     clip's edge differently (pdftoppm lets a partly covered row through
 *     a clip on a pixel boundary, so a curve lying on the x axis shows a
 *     pale row below the frame).
 *   FRINGE: the run's strongest pixel has less than FRINGE_SHARE of the
 *     chroma of the strongest pixel within 3 px: it is an antialiased
 *     fringe beside stronger ink (a marker's corner, a dash's tip one pale
 *     row off the stroke), and its centroid is that fringe's coverage,
 *     which renderers round differently.
 *   OVERLAP: the run's window holds other ink: chromatic pixels of
 *     another hue than its strongest pixel's (colour_alpha 0), dark grey
 *     or black ones (a black dashed curve across it, whose dash hides a
 *     part of it that depends on where the dash ends), or chromatic pixels
 *     of another run within the 3 px it is grown by: two strokes touch, one
 *     runs half hidden under the other (a drag-free dashed curve under
 *     the drag curve at launch), or a marker's corner sits a pale row off
 *     the curve. The centroid then mixes both, and where the hidden one's
 *     dashes end or how a corner is antialiased (pdftoppm draws a marker's
 *     sharp corner paler than cairo and apogee).
 *   END: the run lies at an end of its own stroke: a dash's end or a
 *     curve's end. There a column's centroid follows where the end falls
 *     along the path, not where the curve's centre is, and renderers place
 *     ends differently: apogee's makes a dash that ends near a vertex of
 *     the polyline up to 1.4 px longer at 300 dpi (0.4 px at 100 dpi) than
 *     cairo, librsvg and Ghostscript, which agree among themselves, and
 *     can draw a sliver of the next dash just past a dashed curve's end. The run's
 *     colour is its most chromatic pixel; the stroke's direction the
 *     principal axis of that colour's ink (colour_alpha) within maxw + 1
 *     px; walking that axis both ways as far as an end could reach into
 *     this column (half the stroke width times 1 + the slope, plus 1.5 px
 *     for the round cap and antialiasing; at most half the run plus the
 *     3 px it is grown by, plus 1), the run is at an end when the ink,
 *     interpolated bilinearly, drops below BREAK_ALPHA somewhere.
 *
 * Edge cases are counted and reported and may be at most EDGE_SHARE_MAX of
 * a figure's runs; a curve that is off everywhere, or missing, still fails
 * in the runs between its ends. */
enum { EDGE_NONE, EDGE_CLIP, EDGE_FRINGE, EDGE_OVERLAP, EDGE_END };

static int edge_case(const struct image *a, const int plot[4], int x, int y0, int y1, double yc,
                     double maxw)
{
    if (y0 - plot[1] <= RUN_GROW || plot[3] - y1 <= RUN_GROW || x - plot[0] <= 2 ||
        plot[2] - x <= 2)
        return EDGE_CLIP;
    int best = y0;
    for (int y = y0; y <= y1; y++)
        if (chroma_at(a, x, y) > chroma_at(a, x, best))
            best = y;
    int peak = chroma_at(a, x, best), around = peak;
    for (int j = y0 - 3; j <= y1 + 3; j++)
        for (int i = x - 3; i <= x + 3; i++)
            if (i >= 0 && j >= 0 && i < a->width && j < a->height)
                around = chroma_at(a, i, j) > around ? chroma_at(a, i, j) : around;
    if (peak < FRINGE_SHARE * around)
        return EDGE_FRINGE;
    int c[3] = {px(a, x, best, 0), px(a, x, best, 1), px(a, x, best, 2)};
    for (int j = y0 - RUN_GROW; j <= y1 + RUN_GROW; j++) {
        if (j < 0 || j >= a->height)
            continue;
        if (chroma_at(a, x, j) > CHROMA_MIN &&
            (j < y0 || j > y1 || colour_alpha(a, x, j, c[0], c[1], c[2]) == 0))
            return EDGE_OVERLAP;
        /* Beside the run, the faint edge of another colour (a dash's end):
         * it weighs in the run's centre too. */
        if ((j < y0 || j > y1) && chroma_at(a, x, j) > CHROMA_MIN / 3 &&
            colour_alpha(a, x, j, c[0], c[1], c[2]) == 0)
            return EDGE_OVERLAP;
        if (chroma_at(a, x, j) <= CHROMA_MIN && px(a, x, j, 0) < DARK_MAX &&
            px(a, x, j, 1) < DARK_MAX && px(a, x, j, 2) < DARK_MAX)
            return EDGE_OVERLAP;
    }
    double rr = maxw + 1, sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (int j = (int)floor(yc - rr); j <= (int)ceil(yc + rr); j++)
        for (int i = (int)floor(x - rr); i <= (int)ceil(x + rr); i++) {
            if (i < 0 || j < 0 || i >= a->width || j >= a->height ||
                (i - x) * (i - x) + (j - yc) * (j - yc) > rr * rr)
                continue;
            double w = colour_alpha(a, i, j, c[0], c[1], c[2]);
            sw += w, sx += w * i, sy += w * j;
            sxx += w * i * i, sxy += w * i * j, syy += w * j * j;
        }
    if (sw <= 0)
        return EDGE_END;
    double mx = sx / sw, my = sy / sw;
    double cxx = sxx / sw - mx * mx, cxy = sxy / sw - mx * my, cyy = syy / sw - my * my;
    double ang = 0.5 * atan2(2 * cxy, cxx - cyy), dx = cos(ang), dy = sin(ang);
    double slope = fabs(dx) > 1e-6 ? fabs(dy / dx) : 1e6;
    double reach = fmin(maxw / 2 * (1 + slope) + 1.5, (y1 - y0 + 1) / 2.0 + RUN_GROW + 1);
    for (double t = -reach; t <= reach; t += 0.25) {
        double qx = x + t * dx, qy = yc + t * dy, fx = qx - floor(qx), fy = qy - floor(qy), v = 0;
        int i0 = (int)floor(qx), j0 = (int)floor(qy);
        for (int j = j0; j <= j0 + 1; j++)
            for (int i = i0; i <= i0 + 1; i++)
                if (i >= 0 && j >= 0 && i < a->width && j < a->height)
                    v += (i == i0 ? 1 - fx : fx) * (j == j0 ? 1 - fy : fy) *
                         colour_alpha(a, i, j, c[0], c[1], c[2]);
        if (v < BREAK_ALPHA)
            return EDGE_END;
    }
    return EDGE_NONE;
}

/* Compare the PNG a with the raster r of the same figure. */
static void compare(const struct image *a, const struct image *r, const cJSON *item,
                    const char *label, struct stats *s, unsigned char **diff_out)
{
    memset(s, 0, sizeof *s);
    s->ok_size = a->width == r->width && a->height == r->height;
    int w = a->width < r->width ? a->width : r->width;
    int h = a->height < r->height ? a->height : r->height;
    s->w = w;
    s->h = h;
    unsigned char *diff = malloc((size_t)w * (size_t)h * 3);
    double sum = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 3; c++) {
                int d = abs(px(a, x, y, c) - px(r, x, y, c));
                sum += d;
                diff[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
                    (unsigned char)(255 - (d * 8 > 255 ? 255 : d * 8));
            }
    s->mad = sum / (3.0 * w * h);

    struct box *boxes;
    int nb = boxes_of(item, &boxes);
    double maxw = 3;
    const cJSON *ser;
    cJSON_ArrayForEach (ser, cJSON_GetObjectItem(item, "series"))
        maxw = fmax(maxw, cJSON_GetNumberValue(cJSON_GetObjectItem(ser, "width_px")));
    const cJSON *p;
    cJSON_ArrayForEach (p, cJSON_GetObjectItem(item, "panels")) {
        const cJSON *pp = cJSON_GetObjectItem(p, "plot_px");
        int l = (int)floor(jnum(pp, 0)), t = (int)floor(jnum(pp, 1));
        int rr = (int)ceil(jnum(pp, 2)), b = (int)ceil(jnum(pp, 3));
        l = l < 0 ? 0 : l;
        t = t < 0 ? 0 : t;
        rr = rr > w - 1 ? w - 1 : rr;
        b = b > h - 1 ? h - 1 : b;
        const int plot[4] = {(int)floor(jnum(pp, 0)), (int)floor(jnum(pp, 1)),
                             (int)ceil(jnum(pp, 2)), (int)ceil(jnum(pp, 3))};
        for (int x = l; x <= rr; x++) {
            int y = t;
            while (y <= b) {
                if (chroma_at(a, x, y) <= CHROMA_MIN) {
                    y++;
                    continue;
                }
                int y0 = y;
                while (y <= b && chroma_at(a, x, y) > CHROMA_MIN)
                    y++;
                int y1 = y - 1;
                if (run_touches(boxes, nb, x, y0, y1)) {
                    s->skipped++;
                    continue;
                }
                int g0 = y0 - RUN_GROW < 0 ? 0 : y0 - RUN_GROW;
                int g1 = y1 + RUN_GROW > h - 1 ? h - 1 : y1 + RUN_GROW;
                double ca = 0, ma = 0, cr = 0, mr = 0;
                for (int k = g0; k <= g1; k++) {
                    int wa = chroma_at(a, x, k), wr = chroma_at(r, x, k);
                    ca += wa;
                    ma += (double)wa * k;
                    cr += wr;
                    mr += (double)wr * k;
                }
                s->runs++;
                double d = cr > 0 ? fabs(ma / ca - mr / cr) : INFINITY;
                if (cr < MISSING_SHARE * ca)
                    d = INFINITY; /* too little of it in this column to place */
                int edge = d > CENTRE_MAX || debug_runs > 1
                               ? edge_case(a, plot, x, y0, y1, ma / ca, maxw)
                               : EDGE_NONE;
                /* Nothing of it in the vector render, nor in the columns beside,
                 * and not at an edge: a missing curve. */
                int missing =
                    cr < MISSING_SHARE * ca && edge == EDGE_NONE && !ink_near(r, x, g0, g1);
                if (debug_runs && (debug_runs > 1 || d > CENTRE_MAX))
                    fprintf(stderr,
                            "%s: run x %d y %d..%d: PNG centre %.3f chroma %.0f, vector centre "
                            "%.3f chroma %.0f%s\n",
                            label, x, y0, y1, ma / ca, ca, cr > 0 ? mr / cr : -1.0, cr,
                            missing                ? " (MISSING)"
                            : edge == EDGE_END     ? " (stroke end)"
                            : edge == EDGE_CLIP    ? " (clip)"
                            : edge == EDGE_OVERLAP ? " (overlap)"
                            : edge == EDGE_FRINGE  ? " (fringe)"
                            : d > CENTRE_MAX       ? " (OFF)"
                                                   : "");
                if (missing) {
                    if (s->missing++ == 0)
                        s->miss_x = x, s->miss_y = (y0 + y1) / 2;
                    continue;
                }
                if (isfinite(d) && (d <= CENTRE_MAX || !edge)) {
                    s->signed_sum += mr / cr - ma / ca;
                    s->signed_n++;
                }
                if (d <= CENTRE_MAX) {
                    s->within++;
                } else if (edge) {
                    s->ends += edge == EDGE_END;
                    s->fringes += edge == EDGE_FRINGE;
                    s->clips += edge == EDGE_CLIP;
                    s->overlaps += edge == EDGE_OVERLAP;
                    if (d > s->worst_end || s->ends + s->fringes + s->clips + s->overlaps == 1)
                        s->worst_end = d, s->end_x = x, s->end_y = (y0 + y1) / 2;
                    continue;
                } else {
                    s->bad++;
                }
                if (d > s->worst)
                    s->worst = d, s->worst_x = x, s->worst_y = (y0 + y1) / 2;
            }
        }
    }
    s->mean = s->signed_n ? s->signed_sum / s->signed_n : 0;
    free(boxes);
    *diff_out = diff;
}

/* ---- images inside the vector files ---- */

static int count_in_file(const char *path, const char *needle)
{
    char *t = file_text(path);
    if (!t)
        return -1;
    int n = 0;
    for (const char *p = t; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    free(t);
    return n;
}

/* Images of a PDF (pdfimages -list): count, and the largest width/height. */
static int pdf_images(const char *pdf, int *maxw, int *maxh)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "pdfimages -list '%s' 2>&1", pdf);
    FILE *f = popen(cmd, "r");
    if (!f)
        return -1;
    char line[512];
    int n = 0;
    *maxw = *maxh = 0;
    while (fgets(line, sizeof line, f)) {
        int page, num, iw, ih;
        char type[32];
        /* An image's soft mask (type smask) is a row of its own. */
        if (sscanf(line, "%d %d %31s %d %d", &page, &num, type, &iw, &ih) == 5 &&
            !strcmp(type, "image")) {
            n++;
            *maxw = iw > *maxw ? iw : *maxw;
            *maxh = ih > *maxh ? ih : *maxh;
        }
    }
    return pclose(f) == 0 ? n : -1;
}

static void check_images(const struct shot *sh_, const char *base)
{
    const cJSON *model = cJSON_GetObjectItem(sh_->item, "model");
    int globe = cJSON_IsString(model) && strcmp(model->valuestring, "planet") == 0;
    const cJSON *pp = cJSON_GetObjectItem(
        cJSON_GetArrayItem(cJSON_GetObjectItem(sh_->item, "panels"), 0), "plot_px");
    double pw = jnum(pp, 2) - jnum(pp, 0), ph = jnum(pp, 3) - jnum(pp, 1);
    char path[4096];
    int iw = 0, ih = 0;
    snprintf(path, sizeof path, "%s.pdf", base);
    int n = pdf_images(path, &iw, &ih);
    if (globe) {
        CHECK(n == 1, "%s: %d images in the PDF, want the globe alone", path, n);
        CHECK(iw >= 16 && ih >= 16 && iw <= pw + 2 && ih <= ph + 2,
              "%s: the globe image is %d x %d px, its panel %.0f x %.0f", path, iw, ih, pw, ph);
    } else {
        CHECK(n == 0, "%s: %d images in the PDF of a figure that is all vectors", path, n);
    }
    snprintf(path, sizeof path, "%s.svg", base);
    n = count_in_file(path, "<image");
    CHECK(n == (globe ? 1 : 0), "%s: %d <image> elements, want %d", path, n, globe ? 1 : 0);
    snprintf(path, sizeof path, "%s.eps", base);
    /* A masked image (the globe, clear outside its limb) is one
     * /ImageType 3 dictionary holding an /ImageType 1 for its data and
     * one for its mask. */
    n = count_in_file(path, "/ImageType") - 2 * count_in_file(path, "/ImageType 3");
    CHECK(n == (globe ? 1 : 0), "%s: %d images (/ImageType), want %d", path, n, globe ? 1 : 0);
}

/* ---- main ---- */

struct tool {
    const char *cmd, *package;
};

static const struct tool TOOLS[] = {
    {"pdftoppm", "poppler-utils"},
    {"pdfimages", "poppler-utils"},
    {"rsvg-convert", "librsvg2-bin"},
    {"gs", "ghostscript"},
};

/* The shipped scenes rendered: scenes/taskN.ini of every task of the
 * table (task_all), then these. */
static const char *const SHIPPED_MORE[] = {"column", "sweeps"};
#define SCENES_MAX 64

/* Extremes of our own: physical sizes at high dpi, small and large text. */
static const char EXTREME_INI[] =
    "; test_vector's extremes\n"
    "[figure tiny600]\n"
    "task = analytic\nu = 10\ntheta = 42\nh = 1\n"
    "width = 60mm\nheight = 45mm\ndpi = 600\nfont_size = 6\n"
    "\n[figure wide4000]\n"
    "task = drag\nwidth = 4000\nheight = 2500\ndpi = 300\n"
    "\n[figure globe600]\n"
    "task = planet\nu = 4000\ntheta = 45\nazimuth = 90\nlat = 51.5\n"
    "width = 60mm\nheight = 60mm\ndpi = 600\nfont_size = 6\n"
    "\n[figure low72]\n"
    "task = bounce\nwidth = 640\nheight = 400\ndpi = 72\nfont_size = 14\n"
    /* 1e-4 m of x across 1455 px: the curve's far ends lie ~1e8 px out. */
    "\n[figure zoom]\n"
    "task = 2\nxlim = 5.0689, 5.0690\nylim = 3.28203, 3.28204\n";

/* By hand: test_vector --compare PNG RASTER SUMMARY ITEM compares one
 * raster with one PNG of item ITEM of a summary.json, as the test does,
 * and exits 1 when the comparison fails (for checking the comparison
 * itself: a shifted PNG, a curve taken out of a vector file). */
static int compare_by_hand(const char *png, const char *raster, const char *summary,
                           const char *name)
{
    struct image a, r;
    cJSON *sum = json_load(summary);
    const cJSON *item = sum ? summary_item(sum, name) : NULL;
    if (!item || image_load(png, &a) || image_load(raster, &r)) {
        fprintf(stderr, "cannot read %s, %s or item %s of %s\n", png, raster, name, summary);
        return 2;
    }
    struct stats t;
    unsigned char *diff;
    compare(&a, &r, item, name, &t, &diff);
    long edges = t.ends + t.fringes + t.clips + t.overlaps;
    printf(
        "%dx%d vs %dx%d: MAD %.3f, %ld runs, %ld within %.1f px, mean %+.3f px, %ld off (worst "
        "%.3f px at %d,%d), "
        "%ld missing (first at %d,%d), %ld edge cases (ends %ld, fringes %ld, clip %ld, overlaps "
        "%ld)\n",
        r.width, r.height, a.width, a.height, t.mad, t.runs, t.within, CENTRE_MAX, t.mean, t.bad,
        t.worst, t.worst_x, t.worst_y, t.missing, t.miss_x, t.miss_y, edges, t.ends, t.fringes,
        t.clips, t.overlaps);
    int dw = r.width - a.width, dh = r.height - a.height;
    int fail = dw < 0 || dh < 0 || dw > 1 || dh > 1 || t.mad >= MAD_MAX || t.bad || t.missing ||
               edges > EDGE_SHARE_MAX * t.runs || fabs(t.mean) > MEAN_MAX;
    free(diff);
    image_free(&a);
    image_free(&r);
    cJSON_Delete(sum);
    return fail;
}

int main(int argc, char **argv)
{
    if (argc == 6 && strcmp(argv[1], "--compare") == 0) {
        debug_runs = !getenv("VECTOR_DEBUG") ? 0 : strcmp(getenv("VECTOR_DEBUG"), "all") ? 1 : 2;
        return compare_by_hand(argv[2], argv[3], argv[4], argv[5]);
    }
    const char *root = getenv("SOURCE_ROOT");
    root = root ? root : ".";
    keep_dir = getenv("KEEP") != NULL;
    debug_runs = !getenv("VECTOR_DEBUG") ? 0 : strcmp(getenv("VECTOR_DEBUG"), "all") ? 1 : 2;
    setvbuf(stdout, NULL, _IOLBF, 0);
    const char *jobs = getenv("VECTOR_JOBS");
    int par = jobs && atoi(jobs) > 0 ? atoi(jobs) : 2;

    int have_tools = 1;
    for (size_t i = 0; i < sizeof TOOLS / sizeof TOOLS[0]; i++) {
        int ok = sh("command -v %s >/dev/null 2>&1", TOOLS[i].cmd) == 0;
        CHECK(ok,
              "'%s' is not installed: it is a dependency of the test suite, install the "
              "Debian package %s (tools/install-deps.sh does)",
              TOOLS[i].cmd, TOOLS[i].package);
        have_tools &= ok;
    }
    if (!have_tools)
        return check_report("vector");

    CHECK(mkdtemp(dir) != NULL, "a temp folder");
    char out[512], ras[512], path[4096];
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(ras, sizeof ras, "%s/raster", dir);
    mkdir(ras, 0755);

    /* Render: every scene once, its figures only. */
    size_t ntasks;
    const struct task *const *tasks = task_all(&ntasks);
    int nmore = (int)(sizeof SHIPPED_MORE / sizeof SHIPPED_MORE[0]);
    int nscenes = (int)ntasks + nmore + 1;
    CHECK(nscenes <= SCENES_MAX, "%d scenes fit in %d", nscenes, SCENES_MAX);
    if (nscenes > SCENES_MAX)
        return check_report("vector");
    static char scene_path[SCENES_MAX][512], scene_name[SCENES_MAX][64];
    for (int s = 0; s < nscenes; s++) {
        if (s < nscenes - 1) {
            if (s < (int)ntasks)
                snprintf(scene_name[s], sizeof scene_name[s], "task%d", tasks[s]->number);
            else
                snprintf(scene_name[s], sizeof scene_name[s], "%s",
                         SHIPPED_MORE[s - (int)ntasks]);
            snprintf(scene_path[s], sizeof scene_path[s], "%s/scenes/%s.ini", root,
                     scene_name[s]);
        } else {
            snprintf(scene_path[s], sizeof scene_path[s], "%s/extreme.ini", dir);
            snprintf(scene_name[s], sizeof scene_name[s], "extreme");
            FILE *f = fopen(scene_path[s], "w");
            fputs(EXTREME_INI, f);
            fclose(f);
        }
        char names[32][64], args[4096];
        int n = scene_figures(scene_path[s], names, 32);
        CHECK(n > 0, "%s: no figures found", scene_path[s]);
        int len = snprintf(args, sizeof args, "-q -o '%s' --format png,pdf,svg,eps", out);
        for (int i = 0; i < n; i++)
            len += snprintf(args + len, sizeof args - (size_t)len, " --only %s", names[i]);
        snprintf(args + len, sizeof args - (size_t)len, " '%s'", scene_path[s]);
        int rc = run_apogee(args);
        CHECK(rc == 0, "apogee %s: exit %d", args, rc);
    }

    /* Every figure PNG with its three vector siblings. */
    struct shot shots[128];
    cJSON *summaries[SCENES_MAX] = {0};
    int nshots = 0;
    for (int s = 0; s < nscenes; s++) {
        snprintf(path, sizeof path, "%s/%s/summary.json", out, scene_name[s]);
        summaries[s] = json_load(path);
        CHECK(summaries[s] != NULL, "%s: no summary", path);
        if (!summaries[s])
            continue;
        const cJSON *it;
        cJSON_ArrayForEach (it, cJSON_GetObjectItem(summaries[s], "items")) {
            const cJSON *kind = cJSON_GetObjectItem(it, "kind");
            if (!cJSON_IsString(kind) || strcmp(kind->valuestring, "figure") != 0)
                continue;
            const cJSON *name = cJSON_GetObjectItem(it, "name"),
                        *files = cJSON_GetObjectItem(it, "files");
            double dpi = cJSON_GetNumberValue(cJSON_GetObjectItem(it, "dpi"));
            CHECK(dpi > 0, "%s [figure %s]: no dpi in summary.json", scene_name[s],
                  name->valuestring);
            int pngs = 0;
            const cJSON *f;
            cJSON_ArrayForEach (f, files) {
                if (!cJSON_IsString(f) || !ends_with(f->valuestring, ".png"))
                    continue;
                pngs++;
                struct shot *sh_ = &shots[nshots];
                snprintf(sh_->scene, sizeof sh_->scene, "%s", scene_name[s]);
                snprintf(sh_->stem, sizeof sh_->stem, "%.*s", (int)strlen(f->valuestring) - 4,
                         f->valuestring);
                sh_->item = it;
                sh_->dpi = dpi;
                sh_->extreme = s == nscenes - 1;
                /* The three vector files must be listed and exist. */
                for (int k = 0; k < NF; k++) {
                    char want[160];
                    snprintf(want, sizeof want, "%s.%s", sh_->stem, FMT[k]);
                    int listed = 0;
                    const cJSON *g;
                    cJSON_ArrayForEach (g, files)
                        listed |= cJSON_IsString(g) && !strcmp(g->valuestring, want);
                    snprintf(path, sizeof path, "%s/%s/%s", out, sh_->scene, want);
                    CHECK(listed && access(path, R_OK) == 0, "%s: %s (listed in files: %d)", path,
                          access(path, R_OK) ? strerror(errno) : "present", listed);
                }
                if (nshots < 127)
                    nshots++;
            }
            CHECK(pngs > 0, "%s [figure %s]: no PNG in files", scene_name[s], name->valuestring);
        }
    }

    /* Rasterise, VECTOR_JOBS at a time. */
    int ncmd = nshots * NF;
    char **cmds = calloc((size_t)ncmd, sizeof *cmds);
    int *st = calloc((size_t)ncmd, sizeof *st);
    for (int i = 0; i < nshots; i++) {
        const struct shot *s = &shots[i];
        char src[2048], dst[2048];
        for (int k = 0; k < NF; k++) {
            cmds[i * NF + k] = malloc(8192);
            PRINT(src, "%s/%s/%s.%s", out, s->scene, s->stem, FMT[k]);
            PRINT(dst, "%s/%s_%s.%s", ras, s->scene, s->stem, FMT[k]);
            if (k == F_PDF)
                snprintf(cmds[i * NF + k], 8192, "pdftoppm -r %g -png -singlefile '%s' '%s'",
                         s->dpi, src, dst);
            else if (k == F_SVG)
                snprintf(cmds[i * NF + k], 8192, "rsvg-convert -d %g -p %g -o '%s.png' '%s'",
                         s->dpi, s->dpi, dst, src);
            else /* see the top: .setfilladjust2 turns off "any part of pixel" */
                snprintf(
                    cmds[i * NF + k], 8192,
                    "gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -r%g -dGraphicsAlphaBits=4 "
                    "-dTextAlphaBits=4 -dGridFitTT=0 -dEPSCrop -sOutputFile='%s.png' -c \"0 0 .setfilladjust2\" "
                    "-f '%s'",
                    s->dpi, dst, src);
        }
    }
    run_parallel(cmds, ncmd, par, st);

    /* Compare. */
    double worst_mad[2][NF] = {{0}}, worst_centre[2][NF] = {{0}};
    long runs[2][NF] = {{0}}, within[2][NF] = {{0}};
    long ends[2][NF] = {{0}};
    double worst_end[2][NF] = {{0}};
    printf("%-28s %-4s %10s %6s %6s %8s %8s %-11s %6s %5s %8s\n", "figure", "fmt", "size", "MAD",
           "runs", "worst px", "<=0.5", "at", "mean", "edges", "worst edge");
    for (int i = 0; i < nshots; i++) {
        const struct shot *s = &shots[i];
        char label[256], base[1024];
        PRINT(label, "%s/%s", s->scene, s->stem);
        PRINT(base, "%s/%s/%s", out, s->scene, s->stem);
        check_images(s, base);
        struct image a;
        snprintf(path, sizeof path, "%s.png", base);
        if (image_load(path, &a)) {
            CHECK(0, "%s: cannot decode", path);
            continue;
        }
        for (int k = 0; k < NF; k++) {
            CHECK(st[i * NF + k] == 0, "%s: exit %d", cmds[i * NF + k], st[i * NF + k]);
            struct image r;
            PRINT(path, "%s/%s_%s.%s.png", ras, s->scene, s->stem, FMT[k]);
            if (image_load(path, &r)) {
                CHECK(0, "%s: cannot decode the %s raster", path, FMT[k]);
                continue;
            }
            struct stats t;
            unsigned char *diff;
            char tag[300];
            snprintf(tag, sizeof tag, "%s %s", label, FMT[k]);
            compare(&a, &r, s->item, tag, &t, &diff);
            char size[32];
            snprintf(size, sizeof size, "%dx%d", r.width, r.height);
            char at[32];
            snprintf(at, sizeof at, "(%d,%d)", t.worst_x, t.worst_y);
            printf("%-28s %-4s %10s %6.3f %6ld %8.3f %7.2f%% %-11s %+6.3f %5ld %8.3f\n", label,
                   FMT[k], size, t.mad, t.runs, t.worst, t.runs ? 100.0 * t.within / t.runs : 100.0,
                   at, t.mean, t.ends + t.fringes + t.clips + t.overlaps, t.worst_end);
            /* Size: exact; a tool's extra pixel is a note, the common area compared. */
            int dw = r.width - a.width, dh = r.height - a.height;
            int size_ok = t.ok_size || (dw >= 0 && dh >= 0 && dw <= 1 && dh <= 1);
            if (!t.ok_size && size_ok)
                printf("NOTE: %s %s: the %s raster is %dx%d, the PNG %dx%d; common area compared\n",
                       label, FMT[k], FMT[k], r.width, r.height, a.width, a.height);
            else
                CHECK(t.ok_size, "%s %s: raster %dx%d, PNG %dx%d", label, FMT[k], r.width, r.height,
                      a.width, a.height);
            CHECK(t.mad < MAD_MAX, "%s %s: mean absolute difference %.3f (limit %.1f)", label,
                  FMT[k], t.mad, MAD_MAX);
            CHECK(t.runs > 0, "%s %s: no chromatic run in any panel (nothing compared)", label,
                  FMT[k]);
            CHECK(t.missing == 0,
                  "%s %s: %ld chromatic runs of the PNG have no chroma in the %s "
                  "render (a missing curve), the first at column %d row %d",
                  label, FMT[k], t.missing, FMT[k], t.miss_x, t.miss_y);
            CHECK(t.bad == 0,
                  "%s %s: %ld runs' curve centres off by more than %.1f px, the worst "
                  "%.3f px at column %d row %d (%ld of %ld runs within)",
                  label, FMT[k], t.bad, CENTRE_MAX, t.worst, t.worst_x, t.worst_y, t.within,
                  t.runs);
            CHECK(fabs(t.mean) <= MEAN_MAX,
                  "%s %s: the curve centres are %+.3f px off on average (limit "
                  "%.2f): the whole figure is moved",
                  label, FMT[k], t.mean, MEAN_MAX);
            long edges = t.ends + t.fringes + t.clips + t.overlaps;
            CHECK(edges <= EDGE_SHARE_MAX * t.runs,
                  "%s %s: %ld of %ld runs off by more than %.1f px at "
                  "stroke ends (%ld), fringes (%ld), the clip (%ld) or overlaps (%ld) (limit "
                  "%.0f%%), the "
                  "worst %.3f px at column %d row %d",
                  label, FMT[k], edges, t.runs, CENTRE_MAX, t.ends, t.fringes, t.clips, t.overlaps,
                  100 * EDGE_SHARE_MAX, t.worst_end, t.end_x, t.end_y);
            if (t.mad >= MAD_MAX || t.missing || t.bad || edges > EDGE_SHARE_MAX * t.runs ||
                !size_ok || fabs(t.mean) > MEAN_MAX) {
                PRINT(path, "%s/%s_%s.%s.diff.png", ras, s->scene, s->stem, FMT[k]);
                save_png(path, diff, t.w, t.h);
                fprintf(stderr, "diff image: %s\n", path);
                keep_dir = 1;
            }
            int e = s->extreme;
            worst_mad[e][k] = fmax(worst_mad[e][k], t.mad);
            worst_centre[e][k] = fmax(worst_centre[e][k], t.worst);
            runs[e][k] += t.runs;
            within[e][k] += t.within;
            ends[e][k] += edges;
            worst_end[e][k] = fmax(worst_end[e][k], t.worst_end);
            free(diff);
            image_free(&r);
        }
        image_free(&a);
    }
    for (int e = 0; e < 2; e++)
        for (int k = 0; k < NF; k++)
            printf("%s %s: worst MAD %.3f, worst curve centre %.3f px, %ld runs, %.3f%% within "
                   "%.1f px; %ld edge-case runs off by more (worst %.3f px)\n",
                   e ? "extremes" : "shipped ", FMT[k], worst_mad[e][k], worst_centre[e][k],
                   runs[e][k], runs[e][k] ? 100.0 * within[e][k] / runs[e][k] : 0.0, CENTRE_MAX,
                   ends[e][k], worst_end[e][k]);
    CHECK(nshots >= 30, "%d figure PNGs compared, expected every shipped figure and the extremes",
          nshots);

    for (int i = 0; i < ncmd; i++)
        free(cmds[i]);
    free(cmds);
    free(st);
    for (int s = 0; s < nscenes; s++)
        cJSON_Delete(summaries[s]);
    if (keep_dir || check_failures)
        printf("output kept in %s\n", dir);
    else
        sh("rm -rf '%s'", dir);
    return check_report("vector");
}
