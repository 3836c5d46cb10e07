/* Scene stage: defaults, overrides, [scene] defaults, task by number or
 * name, and the edit distance behind "did you mean". (Bad input end to end
 * is in test_cli.sh.) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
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
        CHECK(a->model->task == 2 && b->model->task == 1, "tasks by name and number");
        CHECK(a->opts.width == 800 && a->opts.height == 1000 && a->opts.dpi == 200,
              "[scene] defaults apply: %d %d %g", a->opts.width, a->opts.height, a->opts.dpi);
        CHECK(b->opts.width == 800 && b->opts.height == 300, "item overrides");
        CHECK(params_get(a->model, &a->params, "u") == 12, "u = 12 despite the comment");
        CHECK(params_get(a->model, &a->params, "theta") == 42, "theta defaults to 42");
        CHECK(params_get(b->model, &b->params, "dt") == 0.02, "dt defaults to 0.02");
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
    ap_diag_free(&d);

    /* An over-long line is an error at its line, not a silent split. */
    char longline[400];
    memset(longline, 'x', sizeof longline);
    memcpy(longline, "title = ", 8);
    longline[sizeof longline - 1] = 0;
    char text[600];
    snprintf(text, sizeof text, "[figure a]\ntask = 2\n%s\n", longline);
    rc = load(text, &s, &d);
    CHECK(rc == -1 && d.n >= 1 && strstr(d.msgs[0], ":3: line is too long"), "long line: %s",
          d.n ? d.msgs[0] : "");
    scene_free(&s);
    ap_diag_free(&d);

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
