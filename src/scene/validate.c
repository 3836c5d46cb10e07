/* Validation: each [figure NAME] and [animation NAME] section becomes an
 * item, its task resolved, its keys checked against the task's table and
 * the common ones (unknown keys get the nearest valid one suggested), its
 * sweep found, its size resolved and bounded, its inputs digested. Errors
 * are collected, all of them, with their lines.
 */
#include "scene/internal.h"

#include <assert.h>
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/sha256.h"
#include "scene/suggest.h"
#include "core/mem.h"

/* Resolve width and height in pixels at the item's dpi, and check that the
 * figure is at least 64 px and 1 inch on a side and at most 8192 px. */
static int resolve_size(struct parse_ctx *c, const char *sec, int sec_line,
                        struct render_opts *o)
{
    int rc = 0;
    for (int side = 0; side < 2; side++) {
        const struct scene_length *l = side ? &o->height_len : &o->width_len;
        const char *key = side ? "height" : "width";
        int px = scene_length_px(l, o->dpi);
        int line = l->line ? l->line : o->dpi_line ? o->dpi_line : sec_line;
        int least = (int)ceil(fmax(SCENE_MIN_PX, o->dpi - 1e-9));
        char as[64] = "";
        if (l->unit != UNIT_PX)
            snprintf(as, sizeof as, " (%d px at %g dpi)", px, o->dpi);
        if (px < least) {
            ERR(c, line, "[%s] %s: %g%s%s is too small for a figure: a side needs at least "
                "64 px and 1 inch (%d px at %g dpi)%s", sec, key, l->value,
                (const char *[]){"px", "mm", "cm", "in"}[l->unit], as, least, o->dpi,
                side ? "; the launch height is the key 'h'" : "");
            rc = -1;
        } else if (px > SCENE_MAX_PX) {
            ERR(c, line, "[%s] %s: %g%s%s is too large: at most %d px a side", sec, key,
                l->value, (const char *[]){"px", "mm", "cm", "in"}[l->unit], as,
                SCENE_MAX_PX);
            rc = -1;
        }
        *(side ? &o->height : &o->width) = px;
    }
    return rc;
}

/* The picture budget (docs/cli.md, "Limits"): a frame's pixels bound the memory
 * (measured: about 15 bytes a pixel for a figure, 23 for an animation
 * frame with the encoders' buffers, so both stay under 1 GB), and frames x
 * pixels the time of an animation (about 100 Mpx/s on two cores). */
static int check_pictures(struct parse_ctx *c, const char *sec, int sec_line,
                          const struct item *it, int frames_line)
{
    const struct render_opts *o = &it->opts;
    double px = (double)o->width * o->height;
    int line = o->width_len.line ? o->width_len.line
                                 : o->height_len.line ? o->height_len.line : sec_line;
    int anim = it->kind == ITEM_ANIMATION;
    double most = anim ? SCENE_MAX_FRAME_PX : SCENE_MAX_FIGURE_PX;
    if (px > most) {
        ERR(c, line, "[%s] width, height: %d x %d px is %.1f Mpx, more than the %.0f Mpx %s "
            "may have (its memory would pass 1 GB)", sec, o->width, o->height, px / 1e6,
            most / 1e6, anim ? "an animation frame" : "a figure");
        return -1;
    }
    if (anim && px * it->frames > SCENE_MAX_ANIM_PX) {
        ERR(c, frames_line ? frames_line : sec_line, "[%s] frames: %d frames of %d x %d px are "
            "%.3g pixels to render and encode, more than the %.0f billion an animation may "
            "take (about four minutes): at most %.0f frames at this size", sec, it->frames,
            o->width, o->height, px * it->frames, SCENE_MAX_ANIM_PX / 1e9,
            floor(SCENE_MAX_ANIM_PX / px));
        return -1;
    }
    return 0;
}

/* The task a value names: "2" or "analytic", from the task registry (the
 * one place that lists them). Reports and returns NULL if none. */
static const struct task *resolve_task(struct parse_ctx *c, const char *sec,
                                             const struct raw_key *k)
{
    size_t nm;
    const struct task *const *all = task_all(&nm);
    const char *names[64];
    char list[1024] = "";
    size_t len = 0;
    for (size_t i = 0; i < nm && i < 64; i++) {
        names[i] = all[i]->name;
        len += (size_t)snprintf(list + len, len < sizeof list ? sizeof list - len : 0, "%s%s",
                                i ? ", " : "", all[i]->name);
    }
    int last = all[nm - 1]->number;
    const char *v = k->value;
    char *end;
    long t = strtol(v, &end, 10);
    const struct task *m = NULL;
    if (*v && !*end) {
        m = t >= 1 && t <= last ? task_by_number((int)t) : NULL;
        if (!m)
            ERR(c, k->line, "[%s] task: %s is out of range; tasks are numbered 1..%d", sec, v,
                last);
        return m;
    }
    m = task_by_name(v);
    if (m)
        return m;
    const char *sug = suggest_nearest(v, names, nm < 64 ? nm : 64);
    if (sug)
        ERR(c, k->line, "[%s] task: unknown task '%s'; did you mean '%s'?", sec, v, sug);
    else
        ERR(c, k->line, "[%s] task: unknown task '%s'; use 1..%d or a name (%s)", sec, v, last,
            list);
    return NULL;
}

/* Which other tasks have a key of this name, for "it belongs to task N". */
static const struct task *owner_of(const char *key)
{
    size_t n;
    const struct task *const *all = task_all(&n);
    for (size_t i = 0; i < n; i++)
        if (task_key_index(all[i], key) >= 0)
            return all[i];
    return NULL;
}

static void unknown_key(struct parse_ctx *c, const char *sec, const struct raw_key *k,
                        const struct task *m, int is_scene, int is_anim)
{
    const char *cands[CK_COUNT + TASK_MAX_KEYS];
    size_t n = 0;
    for (int i = 0; i < CK_COUNT; i++) {
        if (is_scene && !scene_is_opt_key(i))
            continue;
        if (!is_anim && scene_is_anim_key(i))
            continue;
        cands[n++] = scene_item_keys[i];
    }
    for (size_t i = 0; m && i < m->nkeys; i++)
        cands[n++] = m->keys[i].name;
    const char *s = suggest_nearest(k->name, cands, n);
    const struct task *owner = owner_of(k->name);
    int ck = scene_common_index(k->name);
    if (!is_scene && !is_anim && ck >= 0 && scene_is_anim_key(ck))
        ERR(c, k->line, "[%s] %s: only animations have this key; did you mean "
            "[animation ...]?", sec, k->name);
    else if (s)
        ERR(c, k->line, "[%s] %s: unknown key; did you mean '%s'?", sec, k->name, s);
    else if (is_scene && (owner || ck >= 0))
        ERR(c, k->line, "[%s] %s: not a [scene] key; [scene] sets the figure options "
            "(width, height, dpi, font, legend ...), not task, title, sweep or an animation's "
            "keys (fps, frames, clock, video ...); put "
            "'%s' in each item", sec, k->name, k->name);
    else if (owner && m)
        ERR(c, k->line, "[%s] %s: task %d (%s) has no such key; it is a key of task %d (%s)",
            sec, k->name, m->number, m->name, owner->number, owner->name);
    else
        ERR(c, k->line, "[%s] %s: unknown key", sec, k->name);
}

static int valid_name(const char *s)
{
    if (!*s || strlen(s) >= SCENE_NAME_MAX)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '-' && *s != '_')
            return 0;
    return 1;
}

void scene_item_free(struct item *it)
{
    task_params_free(&it->params);
    free(it->args);
    it->args = NULL;
    for (size_t i = 0; it->sweep.args && i < it->sweep.count; i++)
        free(it->sweep.args[i]);
    free(it->sweep.args);
    it->sweep.args = NULL;
}

double scene_sweep_value(const struct item *it, size_t i, int j)
{
    size_t stride = 1;
    for (int k = it->sweep.nkeys - 1; k > j; k--)
        stride *= it->params.v[it->sweep.key[k]].n;
    const struct param_value *pv = &it->params.v[it->sweep.key[j]];
    return pv->list[(i / stride) % pv->n];
}

/* The item's params with combination i of its sweep (the lists shared). */
static struct params combination(const struct item *it, size_t i)
{
    struct params p = it->params;
    for (int j = 0; j < it->sweep.nkeys; j++)
        p.v[it->sweep.key[j]].x = scene_sweep_value(it, i, j);
    return p;
}

/* The task's check of args (combination i of a sweep); an error names the
 * key it blames, at its line, and the swept values of the combination. */
static void check_args(struct parse_ctx *c, const struct raw_section *sec,
                       const struct item *it, const void *args, size_t i)
{
    const void *bad = NULL;
    struct ap_err e;
    if (!it->task->check || !it->task->check(args, &bad, &e))
        return;
    int k = task_key_at(it->task, args, bad);
    assert(k >= 0 && "a task's check blames a field that is no key");
    int line = k >= 0 && it->params.v[k].line ? it->params.v[k].line : sec->line;
    char where[160] = "";
    size_t len = 0;
    for (int j = 0; j < it->sweep.nkeys; j++)
        len += (size_t)snprintf(where + len, len < sizeof where ? sizeof where - len : 0,
                                "%s%s = %.15g", j ? ", " : " (in the sweep, at ",
                                it->task->keys[it->sweep.key[j]].name, scene_sweep_value(it, i, j));
    if (it->sweep.nkeys && len < sizeof where)
        snprintf(where + len, sizeof where - len, ")");
    ERR(c, line, "[%s] %s%s: %s", sec->name, k >= 0 ? it->task->keys[k].name : "task", where,
        e.msg);
}

/* The most curves times frames an animation draws: a sweep of 700
 * angles over 2000 frames ran for minutes at 100 x 100 px. */
#define ANIM_CURVE_FRAMES_MAX 2e5

/* The work of the whole item, over every combination of its sweep: the
 * samples of its curves (points, or steps of dt), a CSV's rows counted
 * again, within TASK_WORK_MAX; an animation's curves times frames within
 * ANIM_CURVE_FRAMES_MAX. The first combination has passed its task's
 * check on its own (check_args), so the error names the sweep's size. */
static void check_work(struct parse_ctx *c, const struct raw_section *sec, const struct item *it,
                       int frames_line)
{
    size_t n = it->sweep.nkeys ? it->sweep.count : 1;
    int sweep_line = it->sweep.nkeys ? it->params.v[it->sweep.key[0]].line : 0;
    if (it->task->work) {
        double total = 0;
        const void *key = NULL, *args = it->args;
        for (size_t i = 0; i < n; i++) {
            args = it->sweep.nkeys ? it->sweep.args[i] : it->args;
            total += it->task->work(args, &key);
        }
        total *= it->opts.csv ? 2 : 1;
        if (total > TASK_WORK_MAX) {
            int k = task_key_at(it->task, args, key);
            int line = k >= 0 && it->params.v[k].line ? it->params.v[k].line
                     : sweep_line ? sweep_line : sec->line;
            /* The work is linear in points and in 1 / dt. */
            char fix[96] = "fewer samples";
            double over = total / TASK_WORK_MAX, v = key ? *(const double *)key : 0;
            if (k >= 0 && strcmp(it->task->keys[k].name, "dt") == 0)
                snprintf(fix, sizeof fix, "dt >= %.3g s", v * over * 1.001);
            else if (k >= 0 && strcmp(it->task->keys[k].name, "points") == 0)
                snprintf(fix, sizeof fix, "points <= %.0f",
                         floor(*(const int *)key / over));
            ERR(c, line, "[%s] %s: the item's %zu curve%s take %.3g million samples%s, more "
                "than the %.0f million an item may take: use %s, or fewer values in the "
                "sweep", sec->name, k >= 0 ? it->task->keys[k].name : "task", n,
                n == 1 ? "" : "s", total / 1e6, it->opts.csv ? " with the CSV's rows" : "",
                TASK_WORK_MAX / 1e6, fix);
            return;
        }
    }
    if (it->kind == ITEM_ANIMATION && (double)n * it->frames > ANIM_CURVE_FRAMES_MAX)
        ERR(c, frames_line ? frames_line : sweep_line ? sweep_line : sec->line,
            "[%s] frames: %d frames of %zu curves are %.3g curve frames to draw, more than "
            "%.0f: fewer frames (at most %.0f), or fewer values in the sweep", sec->name,
            it->frames, n, (double)n * it->frames, ANIM_CURVE_FRAMES_MAX,
            floor(ANIM_CURVE_FRAMES_MAX / (double)n));
}

/* The item's swept keys (at most two), how they are shown, and room for
 * the arguments of every combination. */
static void find_sweep(struct parse_ctx *c, const struct raw_section *sec, struct item *it)
{
    struct item_sweep *sw = &it->sweep;
    sw->count = 1;
    for (size_t k = 0; k < it->task->nkeys; k++) {
        const struct param_value *pv = &it->params.v[k];
        if (it->task->keys[k].kind != KEY_REAL || !pv->list)
            continue;
        if (sw->nkeys == SWEEP_MAX_KEYS) {
            ERR(c, pv->line, "[%s] %s: at most %d keys of an item sweep; %s (line %d) and %s "
                "(line %d) already do", sec->name, it->task->keys[k].name, SWEEP_MAX_KEYS,
                it->task->keys[sw->key[0]].name, it->params.v[sw->key[0]].line,
                it->task->keys[sw->key[1]].name, it->params.v[sw->key[1]].line);
            return;
        }
        sw->key[sw->nkeys++] = (int)k;
        sw->count *= pv->n;
        if (sw->count > SWEEP_MAX_VALUES) {
            ERR(c, pv->line, "[%s] %s: the sweep has %zu combinations; at most %d", sec->name,
                it->task->keys[k].name, sw->count, SWEEP_MAX_VALUES);
            return;
        }
    }
    /* In the scene's order: the key written first varies slowest. */
    if (sw->nkeys == 2 && it->params.v[sw->key[1]].line < it->params.v[sw->key[0]].line) {
        int t = sw->key[0];
        sw->key[0] = sw->key[1];
        sw->key[1] = t;
    }
    for (int j = 0; j < sw->nkeys; j++) {
        const struct param_value *pv = &it->params.v[sw->key[j]];
        for (size_t a = 0; a < pv->n; a++)
            for (size_t b = a + 1; b < pv->n; b++)
                if (pv->list[a] == pv->list[b]) {
                    ERR(c, pv->line, "[%s] %s: the value %.15g is in the sweep twice (values "
                        "%zu and %zu); each value once", sec->name,
                        it->task->keys[sw->key[j]].name, pv->list[a], a + 1, b + 1);
                    return;
                }
    }
    int ml = sw->mode_line ? sw->mode_line : sec->line;
    if (!sw->nkeys) {
        sw->count = 0;
        if (sw->mode_line)
            ERR(c, ml, "[%s] sweep: no key of this item has several values; write them as a "
                "list or a range, e.g. theta = 15, 30, 45 or theta = 10:80:5", sec->name);
        return;
    }
    if (it->kind == ITEM_FIGURE && sw->mode == SWEEP_FRAMES)
        ERR(c, ml, "[%s] sweep: frames (one frame a value) is for [animation ...] items; a "
            "figure shows a sweep as overlay, panels or separate", sec->name);
    else if (it->kind == ITEM_ANIMATION && (sw->mode == SWEEP_PANELS ||
                                            sw->mode == SWEEP_SEPARATE))
        ERR(c, ml, "[%s] sweep: an animation shows a sweep as frames (one frame a value) or "
            "overlay (every value's ball flies at once), not %s", sec->name,
            sw->mode == SWEEP_PANELS ? "panels" : "separate");
    else if (sw->nkeys == 2 && sw->mode == SWEEP_OVERLAY &&
             (it->params.v[sw->key[1]].n > SWEEP_LINE_STYLES || sw->count > 40))
        ERR(c, sw->mode_line ? ml : it->params.v[sw->key[1]].line,
            "[%s] sweep: an overlay of two swept keys draws the first's values in colour and "
            "the second's in line styles, of which there are %d, one legend entry a pair (40 "
            "at most); %s has %zu values and there are %zu pairs: swap the keys, use sweep = "
            "panels or separate, or fewer values", sec->name, SWEEP_LINE_STYLES,
            it->task->keys[sw->key[1]].name, it->params.v[sw->key[1]].n, sw->count);
    else
        sw->args = mem_calloc(sw->count, sizeof *sw->args);
}

/* Validate one item section into it. */
/* Feed a section's pairs to a digest, each "name\0value\n" (a NUL cannot
 * be in a value: the reader refuses it). */
static void digest_keys(struct sha256 *h, const struct raw_section *sec)
{
    for (size_t i = 0; i < sec->keys.n; i++) {
        const struct raw_key *k = &sec->keys.v[i];
        sha256_update(h, k->name, strlen(k->name) + 1);
        sha256_update(h, k->value, strlen(k->value));
        sha256_update(h, "\n", 1);
    }
}

/* it->inputs: the digest of what the file says about the item. */
static void item_digest(const struct parse_ctx *c, const struct raw_section *sec,
                        struct item *it)
{
    struct sha256 h;
    sha256_init(&h);
    static const char tag[] = "apogee item inputs 1";
    sha256_update(&h, tag, sizeof tag);
    const char *kind = it->kind == ITEM_ANIMATION ? "animation" : "figure";
    sha256_update(&h, kind, strlen(kind) + 1);
    sha256_update(&h, it->name, strlen(it->name) + 1);
    for (size_t i = 0; i < c->sections.n; i++)
        if (strcmp(c->sections.v[i].name, "scene") == 0) {
            digest_keys(&h, &c->sections.v[i]);
            break;
        }
    sha256_update(&h, "[item]", 7);
    digest_keys(&h, sec);
    unsigned char d[32];
    sha256_final(&h, d);
    sha256_hex(d, it->inputs);
}

/* Every key of item section sec but `task` into it: its task's keys into
 * params, the render, sweep, title and animation keys into their fields,
 * unknown keys reported. The lines of `frames` and `format`, when given,
 * into *frames_line and *format_line. */
static void item_keys(struct parse_ctx *c, const struct raw_section *sec, enum item_kind kind,
                      struct item *it, int *frames_line, int *format_line)
{
    for (size_t i = 0; i < sec->keys.n; i++) {
        const struct raw_key *k = &sec->keys.v[i];
        int ck = scene_common_index(k->name);
        int mk = it->task ? task_key_index(it->task, k->name) : -1;
        if (ck == CK_TASK)
            continue;
        if (mk >= 0) {
            const struct key_spec *spec = &it->task->keys[mk];
            struct param_value *pv = &it->params.v[mk];
            if (spec->kind == KEY_LIST)
                scene_value_list(c, sec->name, spec, k->value, k->line, pv);
            else if (spec->kind == KEY_CHOICE)
                scene_value_choice(c, sec->name, spec, k->value, k->line, pv);
            else if (scene_is_sweep_text(k->value))
                scene_value_sweep(c, sec->name, spec, k->value, k->line, pv);
            else
                scene_value_number(c, sec->name, spec, k->value, k->line, &pv->x);
            pv->line = k->line;
        } else if (ck >= 0 && scene_is_opt_key(ck)) {
            scene_apply_opt(c, sec->name, ck, k, &it->opts);
            if (ck == CK_FORMAT)
                *format_line = k->line;
        } else if (ck == CK_SWEEP) {
            struct param_value pv = {0};
            if (!scene_value_choice(c, sec->name, &scene_common_specs[CK_SWEEP], k->value,
                                    k->line, &pv))
                it->sweep.mode = (enum sweep_mode)(int)pv.x;
            it->sweep.mode_line = k->line;
        } else if (ck == CK_TITLE && strcmp(k->value, "none") == 0) {
            it->opts.no_title = 1; /* for a caption in the paper instead */
        } else if (ck == CK_TITLE) {
            scene_value_text(c, sec->name, "title", k->value, k->line, it->title,
                             sizeof it->title);
        } else if (kind == ITEM_ANIMATION && ck == CK_FPS) {
            scene_value_number(c, sec->name, &scene_common_specs[CK_FPS], k->value, k->line,
                               &it->fps);
        } else if (kind == ITEM_ANIMATION && ck == CK_FRAMES) {
            double v;
            if (!scene_value_number(c, sec->name, &scene_common_specs[CK_FRAMES], k->value,
                                    k->line, &v))
                it->frames = (int)v;
            *frames_line = k->line;
        } else if (kind == ITEM_ANIMATION && ck >= 0 && scene_is_anim_key(ck)) {
            scene_anim_key(c, sec->name, ck, k, it);
        } else if (it->task || (ck < 0 && !owner_of(k->name))) {
            /* Without a valid task a task key cannot be judged: skip it. */
            unknown_key(c, sec->name, k, it->task, 0, kind == ITEM_ANIMATION);
        }
    }
}

static int build_item(struct parse_ctx *c, const struct raw_section *sec, enum item_kind kind,
                      const char *name, const struct render_opts *defaults, struct item *it)
{
    int before = c->errors;
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->line = sec->line;
    snprintf(it->name, sizeof it->name, "%s", name);
    it->opts = *defaults;
    it->fps = scene_common_specs[CK_FPS].def;
    it->frames = (int)scene_common_specs[CK_FRAMES].def;
    it->clock = (int)scene_common_specs[CK_CLOCK].def;
    it->reveal = (int)scene_common_specs[CK_REVEAL].def;
    it->keep_frames = 1;
    it->crf = -1;

    const struct raw_key *task = NULL;
    for (size_t i = 0; i < sec->keys.n; i++)
        if (strcmp(sec->keys.v[i].name, "task") == 0)
            task = &sec->keys.v[i];
    if (!task) {
        size_t nm;
        const struct task *const *all = task_all(&nm);
        ERR(c, sec->line, "[%s] task: missing; every item names its task (1..%d or a name "
            "such as 'analytic')", sec->name, all[nm - 1]->number);
        return -1;
    }
    it->task = resolve_task(c, sec->name, task);
    if (it->task)
        task_defaults(it->task, &it->params);

    int frames_line = 0, format_line = 0;
    item_keys(c, sec, kind, it, &frames_line, &format_line);
    if (kind == ITEM_ANIMATION && it->opts.formats != 1u << FORMAT_PNG) {
        /* Frames are PNGs; a [scene] format list is for the file's figures. */
        if (format_line)
            ERR(c, format_line, "[%s] format: an animation is a PNG sequence; pdf, svg and "
                "eps are for figures (remove the key, or make this a [figure])", sec->name);
        it->opts.formats = 1u << FORMAT_PNG;
    }
    it->frames_line = frames_line;
    if (kind == ITEM_ANIMATION && !frames_line && it->duration > 0) {
        /* frames wins when given; else duration sets it, and speed is
         * resolved from the flight time when the item runs. */
        double n = round(it->duration * it->fps);
        if (n > scene_common_specs[CK_FRAMES].max)
            ERR(c, it->duration_line, "[%s] duration: %g s at %g fps is %.0f frames, more than "
                "%.0f", sec->name, it->duration, it->fps, n, scene_common_specs[CK_FRAMES].max);
        it->frames = n < 1 ? 1 : n > scene_common_specs[CK_FRAMES].max ? 1 : (int)n;
        frames_line = it->duration_line;
    }
    if (c->errors == before && resolve_size(c, sec->name, sec->line, &it->opts) == 0)
        check_pictures(c, sec->name, sec->line, it, frames_line);
    if (!it->opts.png_level)
        it->opts.png_level = kind == ITEM_ANIMATION ? SCENE_PNG_LEVEL_FRAMES
                                                    : SCENE_PNG_LEVEL_FIGURE;
    if (c->errors == before && it->task)
        find_sweep(c, sec, it);
    if (c->errors == before && it->task) {
        task_preset(it->task, &it->params);
        it->args = task_fill(it->task, &it->params);
        for (size_t i = 0; i < it->sweep.count; i++) {
            struct params pc = combination(it, i);
            it->sweep.args[i] = task_fill(it->task, &pc);
        }
        /* A task's check may fly the ball (task 9's drag flight), so the
         * item's work, which is predicted, comes before the rest of a
         * sweep's checks: 71 values at dt = 1e-5 took 29 s to be refused.
         * The first combination goes first, so that a value too much on
         * its own is blamed for itself rather than the sweep's size. */
        check_args(c, sec, it, it->sweep.nkeys ? it->sweep.args[0] : it->args, 0);
        if (c->errors == before)
            check_work(c, sec, it, frames_line);
        for (size_t i = 1; i < it->sweep.count && c->errors == before; i++)
            check_args(c, sec, it, it->sweep.args[i], i);
    }
    item_digest(c, sec, it);
    return c->errors == before ? 0 : -1;
}

void scene_validate(struct parse_ctx *c, struct scene *s)
{
    struct render_opts defaults;
    scene_default_opts(&defaults);
    static const char *const section_words[] = {"scene", "figure", "animation"};

    /* [scene] first, wherever it stands: it sets the defaults of every item. */
    int scene_line = 0;
    for (size_t i = 0; i < c->sections.n; i++) {
        const struct raw_section *sec = &c->sections.v[i];
        if (strcmp(sec->name, "scene") != 0)
            continue;
        if (scene_line) {
            ERR(c, sec->line, "[scene]: a scene has one [scene] section (the first is at "
                "line %d)", scene_line);
            continue;
        }
        scene_line = sec->line;
        for (size_t j = 0; j < sec->keys.n; j++) {
            const struct raw_key *k = &sec->keys.v[j];
            int ck = scene_common_index(k->name);
            if (ck >= 0 && scene_is_opt_key(ck))
                scene_apply_opt(c, "scene", ck, k, &defaults);
            else
                unknown_key(c, "scene", k, NULL, 1, 0);
        }
    }

    s->items = mem_calloc(c->sections.n ? c->sections.n : 1, sizeof *s->items);
    for (size_t i = 0; i < c->sections.n; i++) {
        const struct raw_section *sec = &c->sections.v[i];
        if (strcmp(sec->name, "scene") == 0)
            continue;
        char word[32] = "", rest[SCENE_TEXT_MAX] = "";
        const char *sp = sec->name;
        size_t wl = strcspn(sp, " \t");
        snprintf(word, sizeof word, "%.*s", (int)(wl < 31 ? wl : 31), sp);
        const char *nm = sp + wl;
        while (isspace((unsigned char)*nm))
            nm++;
        snprintf(rest, sizeof rest, "%s", nm);
        enum item_kind kind;
        if (strcmp(word, "figure") == 0)
            kind = ITEM_FIGURE;
        else if (strcmp(word, "animation") == 0)
            kind = ITEM_ANIMATION;
        else {
            const char *sug = suggest_nearest(word, section_words, 3);
            if (sug && strcmp(sug, "scene") != 0)
                ERR(c, sec->line, "[%s]: unknown section; did you mean [%s %s]?", sec->name,
                    sug, *rest ? rest : "NAME");
            else if (sug)
                ERR(c, sec->line, "[%s]: unknown section; did you mean [scene]?", sec->name);
            else
                ERR(c, sec->line, "[%s]: unknown section; sections are [scene], "
                    "[figure NAME] and [animation NAME]", sec->name);
            continue;
        }
        if (!*rest) {
            ERR(c, sec->line, "[%s]: the item needs a name, e.g. [%s trajectory]; it "
                "becomes the file name", sec->name, word);
            continue;
        }
        if (!valid_name(rest)) {
            ERR(c, sec->line, "[%s]: item name '%s' may use only letters, digits, '-' and "
                "'_' (at most %d), since it becomes a file name", sec->name, rest,
                SCENE_NAME_MAX - 1);
            continue;
        }
        int dup = 0;
        for (size_t j = 0; j < s->nitems; j++) {
            if (strcmp(s->items[j].name, rest) == 0) {
                ERR(c, sec->line, "[%s]: item name '%s' is already used at line %d",
                    sec->name, rest, s->items[j].line);
                dup = 1;
            }
        }
        if (dup)
            continue;
        if (build_item(c, sec, kind, rest, &defaults, &s->items[s->nitems]) == 0)
            s->nitems++;
        else
            scene_item_free(&s->items[s->nitems]);
    }
    if (c->errors == 0 && s->nitems == 0)
        ERR(c, c->lineno ? 1 : 0, "the scene has no [figure NAME] or [animation NAME] items");
}
