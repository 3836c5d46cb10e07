/* Scene stage: defaults, overrides, [scene] defaults, task by number or
 * name, and the edit distance behind "did you mean". (Bad input end to end
 * is in test_cli.sh.) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figure/layout.h"
#include "scene/scene.h"
#include "scene/suggest.h"

static int load(const char *text, struct scene *s, struct ap_diag *d)
{
    char path[] = "/tmp/apogee-scene-XXXXXX";
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    int rc = scene_load(path, s, d);
    remove(path);
    return rc;
}

/* The scene's value of key `name` of its task; the key must exist. */
static double value_of(const struct item *it, const char *name)
{
    int k = task_key_index(it->task, name);
    if (k < 0) {
        fprintf(stderr, "test_scene: task %s has no key %s\n", it->task->name, name);
        exit(1);
    }
    return it->params.v[k].x;
}

int main(void)
{
    struct scene s;
    struct ap_diag d = {0};
    int rc = load("[scene]\nwidth = 800\ndpi = 200\n"
                  "[figure a]\ntask = analytic\nu = 12 ; inline comment\n"
                  "# full-line comment\n[figure b]\ntask = 1\nheight = 300\ntitle = Fixed step: θ\n",
                  &s, &d);
    CHECK(rc == 0 && d.n == 0, "valid scene: %s", d.n ? d.msgs[0] : "");
    CHECK(s.nitems == 2, "two items");
    if (s.nitems == 2) {
        const struct item *a = &s.items[0], *b = &s.items[1];
        CHECK(a->task->number == 2 && b->task->number == 1, "tasks by name and number");
        CHECK(a->opts.width == 800 && a->opts.height == 1000 && a->opts.dpi == 200,
              "[scene] defaults apply: %d %d %g", a->opts.width, a->opts.height, a->opts.dpi);
        CHECK(b->opts.width == 800 && b->opts.height == 300, "item overrides");
        CHECK(value_of(a, "u") == 12, "u = 12 despite the comment");
        CHECK(value_of(a, "theta") == 42, "theta defaults to 42");
        CHECK(value_of(b, "dt") == 0.02, "dt defaults to 0.02");
        CHECK(strcmp(b->title, "Fixed step: θ") == 0, "UTF-8 title kept");
        CHECK(strcmp(a->opts.font, "DejaVu Sans") == 0, "default font");
        CHECK(a->opts.tolerance == 0.25, "default tolerance");
        CHECK(strcmp(s.stem, strrchr(s.path, '/') + 1) == 0 || strlen(s.stem) > 0, "stem");
    }
    scene_free(&s);

    /* Indented continuation lines are reported, not silently merged. */
    rc = load("[figure a]\ntask = 2\nu = 10\n  theta = 30\n", &s, &d);
    CHECK(rc == -1 && d.n == 1 && strstr(d.msgs[0], ":4: [figure a] u: given twice"),
          "continuation: %s", d.n ? d.msgs[0] : "");
    scene_free(&s);
    err_diag_free(&d);

    /* An over-long line is an error at its line, not a silent split. */
    char longline[400];
    memset(longline, 'x', sizeof longline);
    memcpy(longline, "title = ", 8);
    longline[sizeof longline - 1] = 0;
    char text[600];
    snprintf(text, sizeof text, "[figure a]\ntask = 2\n%s\n", longline);
    rc = load(text, &s, &d);
    CHECK(rc == -1 && d.n == 1 && strstr(d.msgs[0], ":3: [figure a] title: text is too long"),
          "long line: %s", d.n ? d.msgs[0] : "");
    scene_free(&s);
    err_diag_free(&d);
    /* A title longer than inih's line buffer but within 255 bytes is whole,
     * multibyte characters and a trailing comment included. */
    char title[300] = "title = ";
    for (int i = 0; i < 110; i++)
        strcat(title, "\xCE\xB8"); /* θ */
    snprintf(text, sizeof text, "[figure a]\ntask = 2\n%s ; why\n", title);
    rc = load(text, &s, &d);
    CHECK(rc == 0 && s.nitems == 1 && strlen(s.items[0].title) == 220, "228-byte title: %s (%zu)",
          d.n ? d.msgs[0] : "", s.nitems ? strlen(s.items[0].title) : 0);
    scene_free(&s);
    err_diag_free(&d);
    /* Lines longer than 4096 bytes are an error at their line. */
    static char huge[5100];
    memset(huge, 'x', 5000);
    memcpy(huge, "title = ", 8);
    huge[5000] = 0;
    static char htext[5200];
    snprintf(htext, sizeof htext, "[figure a]\ntask = 2\n%s\n", huge);
    rc = load(htext, &s, &d);
    CHECK(rc == -1 && d.n >= 1 && strstr(d.msgs[0], ":3: line is too long"), "huge line: %s",
          d.n ? d.msgs[0] : "");
    scene_free(&s);
    err_diag_free(&d);
    /* Old Mac line ends (a lone CR) are line ends. */
    rc = load("[figure a]\rtask = 2\ru = 12\r", &s, &d);
    CHECK(rc == 0 && s.nitems == 1 && value_of(&s.items[0], "u") == 12,
          "CR-only lines: %s", d.n ? d.msgs[0] : "");
    scene_free(&s);
    err_diag_free(&d);

    /* Sizes with units: resolved at the item's dpi, whichever comes first. */
    static const struct {
        const char *w, *h, *dpi;
        int pw, ph;
    } sizes[] = {
        {"85mm", "60mm", "300", 1004, 709},   {"8.5 cm", "6cm", "300", 1004, 709},
        {"3.35in", "2.5in", "100", 335, 250}, {"1600px", "1000", "100", 1600, 1000},
        {"170mm", "110mm", "300", 2008, 1299}, {"64", "64", "64", 64, 64},
        {"1in", "1in", "2400", 2400, 2400},
    };
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        snprintf(text, sizeof text, "[scene]\nwidth = %s\n[figure a]\ntask = 2\nheight = %s\n"
                 "dpi = %s\n", sizes[i].w, sizes[i].h, sizes[i].dpi);
        rc = load(text, &s, &d);
        CHECK(rc == 0 && s.nitems == 1 && s.items[0].opts.width == sizes[i].pw &&
                  s.items[0].opts.height == sizes[i].ph,
              "%s x %s at %s dpi: %dx%d (%s)", sizes[i].w, sizes[i].h, sizes[i].dpi,
              s.nitems ? s.items[0].opts.width : -1, s.nitems ? s.items[0].opts.height : -1,
              d.n ? d.msgs[0] : "");
        scene_free(&s);
        err_diag_free(&d);
    }
    /* The base font: 10 pt for print units, 11.5 pt for pixels, or as set. */
    rc = load("[figure a]\ntask = 2\nwidth = 85mm\n[figure b]\ntask = 2\n"
              "[figure c]\ntask = 2\nfont_size = 8\nlegend = top-left\nmarkers = off\n"
              "grid = off\nxlim = 0, 12\nylim = -1, 4.5\nxlabel = x (m)\ncsv = on\n", &s, &d);
    CHECK(rc == 0 && s.nitems == 3, "keys: %s", d.n ? d.msgs[0] : "");
    if (rc == 0 && s.nitems == 3) {
        const struct render_opts *c = &s.items[2].opts;
        CHECK(scene_font_pt(&s.items[0].opts) == 10 && scene_font_pt(&s.items[1].opts) == 11.5 &&
              scene_font_pt(c) == 8, "font defaults 10 / 11.5, set 8");
        CHECK(c->legend == LAYOUT_LEGEND_TOP_LEFT && c->markers == LAYOUT_MARKERS_OFF && c->grid == 0 &&
              c->csv == 1, "choice keys");
        CHECK(c->has_xlim && c->xlim[0] == 0 && c->xlim[1] == 12 && c->has_ylim &&
              c->ylim[0] == -1 && c->ylim[1] == 4.5 && !s.items[1].opts.has_xlim, "limits");
        CHECK(strcmp(c->xlabel, "x (m)") == 0 && !*c->ylabel, "label override");
    }
    scene_free(&s);
    err_diag_free(&d);
    /* Each bad value is an error at its line, naming the key. */
    static const struct {
        const char *line, *want;
    } bad[] = {
        {"height = 20", "height: 20px is too small"}, {"height = 20", "the key 'h'"},
        {"width = 20mm", "width: 20mm (79 px at 100 dpi) is too small"},
        {"width = 85 furlongs", "unknown unit 'furlongs'"}, {"width = mm", "width: '' is not"},
        {"width = -5mm", "width: -5 is out of range"}, {"width = 85MM", "unknown unit 'MM'"},
        {"width = 800.5", "not a whole number"}, {"width = 9000", "too large: at most 8192"},
        {"height = 90in", "too large"}, {"font_size = 1", "font_size: 1 is out of range"},
        {"legend = left", "legend: 'left' is not one of"}, {"markers = some", "markers:"},
        {"grid = yes", "grid: 'yes' is not one of off,on"},
        {"xlim = 1", "xlim: needs two numbers"}, {"xlim = 5, 1", "xlim: the high end"},
        {"ylim = 1, 2, 3", "ylim: needs two numbers"}, {"ylim = 0, nan", "not a finite number"},
        {"xlim = 1e300, 1e300", "the high end"}, {"csv = 1", "csv: '1' is not one of"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        snprintf(text, sizeof text, "[figure a]\ntask = 2\n%s\n", bad[i].line);
        rc = load(text, &s, &d);
        CHECK(rc == -1 && d.n >= 1 && strstr(d.msgs[0], ":3: [figure a] ") &&
                  strstr(d.msgs[0], bad[i].want),
              "'%s': %s", bad[i].line, d.n ? d.msgs[0] : "(accepted)");
        scene_free(&s);
        err_diag_free(&d);
    }
    /* [scene] sets the figure options too; a too-small width there is
     * reported at its own line. */
    rc = load("[scene]\nwidth = 20mm\nlegend = off\n[figure a]\ntask = 2\n", &s, &d);
    CHECK(rc == -1 && d.n >= 1 && strstr(d.msgs[0], ":2: [figure a] width:"), "[scene] width: %s",
          d.n ? d.msgs[0] : "(accepted)");
    scene_free(&s);
    err_diag_free(&d);

    CHECK(suggest_distance("theta", "theta") == 0, "distance 0");
    CHECK(suggest_distance("thta", "theta") == 1, "deletion");
    CHECK(suggest_distance("htiehgt", "height") >= 2, "far");
    CHECK(suggest_distance("widht", "width") == 1, "transposition counts once");
    const char *keys[] = {"u", "theta", "h", "g", "dt"};
    CHECK(suggest_nearest("Theta", keys, 5) == keys[1], "case-insensitive");
    CHECK(suggest_nearest("colour", keys, 5) == NULL, "no suggestion for a far word");
    CHECK(suggest_nearest("x", keys, 5) == NULL, "no suggestion for a 1-letter word");
    return check_report("test_scene");
}
