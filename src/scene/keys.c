/* The keys every item and [scene] accept: their table (defaults, ranges,
 * words), the render options they set, and the animation keys. A new
 * common key is a line in enum common_key (internal.h), scene_item_keys and
 * scene_common_specs, and its case in scene_apply_opt or scene_anim_key.
 */
#include "scene/internal.h"

#include <math.h>
#include <string.h>
#include <strings.h>

#include "figure/layout.h"

const char *const scene_item_keys[] = {"task", "width", "height", "dpi", "tolerance",
                                       "font", "title", "fps", "frames", "png_level",
                                       "font_size", "markers", "legend", "grid", "xlim",
                                       "ylim", "xlabel", "ylabel", "csv", "sweep",
                                       "format", "clock", "speed", "duration", "reveal",
                                       "readout", "video", "keep_frames", "crf", "legend_labels",
                                       "time_marks", "vectors", "vector_labels", "alt"};
const size_t scene_item_nkeys = CK_COUNT;

const struct key_spec scene_common_specs[CK_COUNT] = {
    [CK_WIDTH] = {.name = "width", .kind = KEY_REAL, .def = 1600, .min = 0, .max = 1e6,
        .flags = KEY_MIN_OPEN, .unit = "px",
        .help = "image width, with a unit px, mm, cm or in"},
    [CK_HEIGHT] = {.name = "height", .kind = KEY_REAL, .def = 1000, .min = 0, .max = 1e6,
        .flags = KEY_MIN_OPEN, .unit = "px",
        .help = "image height, with a unit px, mm, cm or in"},
    [CK_DPI] = {.name = "dpi", .kind = KEY_REAL, .def = 100, .min = 10, .max = 2400, .unit = "",
        .help = "pixels per inch: stored in the PNG, scales text and lines"},
    [CK_TOLERANCE] = {.name = "tolerance", .kind = KEY_REAL, .def = 0.25, .min = 0, .max = 100,
        .unit = "px", .help = "RDP simplification tolerance"},
    [CK_FPS] = {.name = "fps", .kind = KEY_REAL, .def = 30, .min = 0, .max = 1000,
        .flags = KEY_MIN_OPEN, .unit = "",
        .help = "frames per second of the intended video"},
    [CK_FRAMES] = {.name = "frames", .kind = KEY_INT, .def = 120, .min = 1, .max = 100000,
        .unit = "", .help = "number of frames"},
    [CK_PNG_LEVEL] = {.name = "png_level", .kind = KEY_INT, .def = 0, .min = 1, .max = 9,
        .unit = "", .help = "zlib level: 1 fastest, 9 smallest files"},
    [CK_FONT_SIZE] = {.name = "font_size", .kind = KEY_REAL, .def = 0, .min = 2, .max = 144,
        .unit = "pt", .help = "base text size"},
    [CK_MARKERS] = {.name = "markers", .kind = KEY_CHOICE, .unit = "",
        .help = "per-step markers", .choices = LAYOUT_MARKERS_WORDS},
    [CK_LEGEND] = {.name = "legend", .kind = KEY_CHOICE, .unit = "", .help = "legend placement",
        .choices = LAYOUT_LEGEND_WORDS},
    [CK_GRID] = {.name = "grid", .kind = KEY_CHOICE, .def = 1, .unit = "", .help = "grid lines",
        .choices = ONOFF_WORDS},
    [CK_XLIM] = {.name = "xlim", .kind = KEY_LIST, .min = -1e300, .max = 1e300, .unit = "",
        .help = "x axis range"},
    [CK_YLIM] = {.name = "ylim", .kind = KEY_LIST, .min = -1e300, .max = 1e300, .unit = "",
        .help = "y axis range"},
    [CK_CSV] = {.name = "csv", .kind = KEY_CHOICE, .unit = "", .help = "write NAME.csv",
        .choices = ONOFF_WORDS},
    [CK_SWEEP] = {.name = "sweep", .kind = KEY_CHOICE, .unit = "",
        .help = "how a swept key's values are shown", .choices = SWEEP_MODE_WORDS},
    [CK_FORMAT] = {.name = "format", .kind = KEY_CHOICE, .unit = "",
        .help = "a figure's file formats (a list)",
        .choices = SCENE_FORMAT_WORDS},
    [CK_CLOCK] = {.name = "clock", .kind = KEY_CHOICE, .def = 1, .unit = "",
        .help = "\"t = 1.25 s\" in a corner of every frame",
        .choices = ONOFF_WORDS},
    [CK_SPEED] = {.name = "speed", .kind = KEY_REAL, .def = 0, .min = 0, .max = 1e9,
        .flags = KEY_MIN_OPEN, .unit = "",
        .help = "seconds of motion a second of video: 1 real time, 0.5 slow "
        "motion"},
    [CK_DURATION] = {.name = "duration", .kind = KEY_REAL, .def = 0, .min = 0, .max = 86400,
        .flags = KEY_MIN_OPEN, .unit = "s",
        .help = "seconds of video (frames = duration x fps)"},
    [CK_REVEAL] = {.name = "reveal", .kind = KEY_CHOICE, .def = 1, .unit = "",
        .help = "markers and results appear when the motion reaches them",
        .choices = ONOFF_WORDS},
    [CK_READOUT] = {.name = "readout", .kind = KEY_CHOICE, .unit = "",
        .help = "t, x, y, vx, vy and |v| in a box on every frame, where the "
        "clock is",
        .choices = ONOFF_WORDS},
    [CK_VIDEO] = {.name = "video", .kind = KEY_CHOICE, .unit = "",
        .help = "videos made of the frames (a list; needs ffmpeg)",
        .choices = SCENE_VIDEO_WORDS},
    [CK_KEEP_FRAMES] = {.name = "keep_frames", .kind = KEY_CHOICE, .def = 1, .unit = "",
        .help = "no: delete the PNG frames once the videos are made",
        .choices = "no,yes,off,on"},
    [CK_TIME_MARKS] = {.name = "time_marks", .kind = KEY_REAL, .def = 0, .min = 0, .max = 1e9,
        .flags = KEY_MIN_OPEN, .unit = "s",
        .help = "a dot on every path every this many seconds; auto: 1, 2 "
        "or 5 x 10^n for 8 to 25 dots; off"},
    [CK_VECTORS] = {.name = "vectors", .kind = KEY_CHOICE, .unit = "",
        .help = "arrows on the paths (a list): velocity, components (vx, vy), "
        "acceleration, forces (weight and drag); off",
        .choices = "off," PLOT_VECTOR_WORDS},
    [CK_VECTOR_LABELS] = {.name = "vector_labels", .kind = KEY_CHOICE, .unit = "",
        .help = "each arrow's magnitude written beside it",
        .choices = ONOFF_WORDS},
    [CK_CRF] = {.name = "crf", .kind = KEY_INT, .def = -1, .min = 0, .max = 63, .unit = "",
        .help = "video quality: lower is better (x264 0..51, default 23; VP9 "
        "0..63, default 32)"},
};

int scene_common_index(const char *name)
{
    for (int i = 0; i < CK_COUNT; i++)
        if (strcmp(scene_item_keys[i], name) == 0)
            return i;
    return -1;
}

/* The defaults of every render option (1600x1000 at 100 dpi, 0.25 px). */
void scene_default_opts(struct render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width_len = (struct scene_length){scene_common_specs[CK_WIDTH].def, UNIT_PX, 0};
    o->height_len = (struct scene_length){scene_common_specs[CK_HEIGHT].def, UNIT_PX, 0};
    o->width = (int)scene_common_specs[CK_WIDTH].def;
    o->height = (int)scene_common_specs[CK_HEIGHT].def;
    o->dpi = scene_common_specs[CK_DPI].def;
    o->tolerance = scene_common_specs[CK_TOLERANCE].def;
    o->png_level = 0;
    o->grid = 1;
    o->formats = 1u << FORMAT_PNG;
    snprintf(o->font, sizeof o->font, "DejaVu Sans");
}

double scene_font_pt(const struct render_opts *o)
{
    if (o->font_size > 0)
        return o->font_size;
    return (o->width_len.unit != UNIT_PX || o->height_len.unit != UNIT_PX) ? 10.0 : 11.5;
}

/* Pixels of a length at dpi (rounded), e.g. 85 mm at 300 dpi is 1004. */
int scene_length_px(const struct scene_length *l, double dpi)
{
    static const double per_inch[] = {[UNIT_PX] = 0, [UNIT_MM] = 25.4, [UNIT_CM] = 2.54,
                                      [UNIT_IN] = 1};
    double px = l->unit == UNIT_PX ? l->value : l->value / per_inch[l->unit] * dpi;
    return px > 1e9 ? 1000000000 : (int)lround(px);
}

void scene_page_pt(const struct render_opts *o, double page[2])
{
    static const double pt_per[] = {[UNIT_PX] = 0, [UNIT_MM] = 72 / 25.4,
                                    [UNIT_CM] = 72 / 2.54, [UNIT_IN] = 72};
    for (int side = 0; side < 2; side++) {
        const struct scene_length *l = side ? &o->height_len : &o->width_len;
        int px = side ? o->height : o->width;
        page[side] = l->unit == UNIT_PX ? px * 72.0 / o->dpi : l->value * pt_per[l->unit];
    }
}

/* legend_labels = Path | - | Range: the texts split at '|' and trimmed
 * into o->labels; an empty one is an error (write "-" to keep one). */
static int legend_labels(struct parse_ctx *c, const char *sec, const struct raw_key *k,
                         struct render_opts *o)
{
    if (scene_value_text(c, sec, "legend_labels", k->value, k->line, o->labels,
                         sizeof o->labels))
        return -1;
    o->nlabels = 0;
    o->labels_line = k->line;
    for (char *s = o->labels;;) {
        char *bar = strchr(s, '|');
        if (bar)
            *bar = 0;
        scene_trim(&s);
        if (!*s) {
            ERR(c, k->line, "[%s] legend_labels: label %d is empty; '-' keeps the plot's own",
                sec, o->nlabels + 1);
            return -1;
        }
        if (o->nlabels == SCENE_LABELS_MAX) {
            ERR(c, k->line, "[%s] legend_labels: more than %d labels", sec, SCENE_LABELS_MAX);
            return -1;
        }
        o->label_at[o->nlabels++] = (unsigned short)(s - o->labels);
        if (!bar)
            return 0;
        s = bar + 1;
    }
}

/* Apply a render option key to o. */
int scene_apply_opt(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                     struct render_opts *o)
{
    double v;
    struct param_value pv = {0};
    const struct key_spec *spec = &scene_common_specs[ck];
    switch (ck) {
    case CK_FONT:
        if (!*k->value) {
            ERR(c, k->line, "[%s] font: needs a font name, e.g. 'DejaVu Serif'", sec);
            return -1;
        }
        o->font_line = k->line;
        return scene_value_text(c, sec, "font", k->value, k->line, o->font, sizeof o->font);
    case CK_XLABEL:
        return scene_value_text(c, sec, "xlabel", k->value, k->line, o->xlabel, sizeof o->xlabel);
    case CK_ALT:
        if (!*k->value) {
            ERR(c, k->line, "[%s] alt: needs a text (leave the key out for the generated one)",
                sec);
            return -1;
        }
        return scene_value_text(c, sec, "alt", k->value, k->line, o->alt, sizeof o->alt);
    case CK_LEGEND_LABELS:
        return legend_labels(c, sec, k, o);
    case CK_YLABEL:
        return scene_value_text(c, sec, "ylabel", k->value, k->line, o->ylabel, sizeof o->ylabel);
    case CK_WIDTH:
        return scene_value_length(c, sec, spec, k->value, k->line, &o->width_len);
    case CK_HEIGHT:
        return scene_value_length(c, sec, spec, k->value, k->line, &o->height_len);
    case CK_XLIM:
        if (scene_value_range(c, sec, spec, k->value, k->line, o->xlim))
            return -1;
        o->has_xlim = 1;
        return 0;
    case CK_YLIM:
        if (scene_value_range(c, sec, spec, k->value, k->line, o->ylim))
            return -1;
        o->has_ylim = 1;
        return 0;
    case CK_FORMAT: {
        struct ap_err e;
        if (scene_parse_formats(k->value, &o->formats, &e)) {
            ERR(c, k->line, "[%s] format: %s", sec, e.msg);
            return -1;
        }
        return 0;
    }
    case CK_VECTORS: {
        struct ap_err e;
        if (strcasecmp(k->value, "off") == 0 || strcasecmp(k->value, "none") == 0) {
            o->vectors = 0;
        } else if (scene_parse_vectors(k->value, &o->vectors, &e)) {
            ERR(c, k->line, "[%s] vectors: %s (or off)", sec, e.msg);
            return -1;
        }
        o->vectors_line = k->line;
        return 0;
    }
    case CK_TIME_MARKS:
        if (strcasecmp(k->value, "off") == 0) {
            o->time_marks = 0;
            return 0;
        }
        if (strcasecmp(k->value, "auto") == 0) {
            o->time_marks = -1;
            return 0;
        }
        if (scene_value_number(c, sec, spec, k->value, k->line, &v))
            return -1;
        o->time_marks = v;
        return 0;
    case CK_MARKERS: case CK_LEGEND: case CK_GRID: case CK_CSV: case CK_VECTOR_LABELS:
        if (scene_value_choice(c, sec, spec, k->value, k->line, &pv))
            return -1;
        *(ck == CK_MARKERS ? &o->markers : ck == CK_LEGEND ? &o->legend
          : ck == CK_GRID ? &o->grid : ck == CK_CSV ? &o->csv : &o->vector_labels) = (int)pv.x;
        return 0;
    default:
        break;
    }
    if (scene_value_number(c, sec, spec, k->value, k->line, &v))
        return -1;
    switch (ck) {
    case CK_DPI: o->dpi = v; o->dpi_line = k->line; break;
    case CK_TOLERANCE: o->tolerance = v; break;
    case CK_PNG_LEVEL: o->png_level = (int)v; break;
    case CK_FONT_SIZE: o->font_size = v; break;
    default: break;
    }
    return 0;
}

/* The keys of [animation] sections alone. */
int scene_is_anim_key(int ck)
{
    return ck == CK_FPS || ck == CK_FRAMES || (ck >= CK_CLOCK && ck <= CK_CRF);
}

int scene_is_opt_key(int ck)
{
    return ck != CK_TASK && ck != CK_TITLE && ck != CK_SWEEP && !scene_is_anim_key(ck);
}

/* An animation's key other than fps and frames, into it. */
int scene_anim_key(struct parse_ctx *c, const char *sec, int ck, const struct raw_key *k,
                    struct item *it)
{
    const struct key_spec *spec = &scene_common_specs[ck];
    struct param_value pv = {0};
    double v;
    switch (ck) {
    case CK_CLOCK: case CK_REVEAL: case CK_KEEP_FRAMES: case CK_READOUT:
        if (scene_value_choice(c, sec, spec, k->value, k->line, &pv))
            return -1;
        *(ck == CK_CLOCK ? &it->clock : ck == CK_REVEAL ? &it->reveal
          : ck == CK_READOUT ? &it->readout : &it->keep_frames) = (int)pv.x % 2;
        return 0;
    case CK_VIDEO: {
        struct ap_err e;
        if (!strcasecmp(k->value, "none") || !strcasecmp(k->value, "off")) {
            it->videos = 0;
        } else if (scene_parse_videos(k->value, &it->videos, &e)) {
            ERR(c, k->line, "[%s] video: %s (or none)", sec, e.msg);
            return -1;
        }
        it->video_line = k->line;
        return 0;
    }
    default:
        break;
    }
    if (scene_value_number(c, sec, spec, k->value, k->line, &v))
        return -1;
    if (ck == CK_SPEED) {
        it->speed = v;
        it->speed_line = k->line;
    } else if (ck == CK_DURATION) {
        it->duration = v;
        it->duration_line = k->line;
    } else {
        it->crf = (int)v;
    }
    return 0;
}
