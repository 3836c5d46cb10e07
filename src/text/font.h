/* Text: fonts found by fontconfig, shaped and rasterised by FreeType.
 *
 * The figure stage measures strings with this module to lay them out; the
 * renderer asks it for glyph bitmaps. Both see the same shaping, so a label
 * is drawn exactly where it was measured. Sizes are in pixels (the figure
 * converts points with the item's dpi); positions are whole pixels, y down,
 * relative to the start of the baseline.
 */
#ifndef AP_FONT_H
#define AP_FONT_H

#include <stddef.h>

#include "core/err.h"

struct font;

/* The most faces a font draws from: the chosen one and its fallbacks. */
#define FONT_FACES_MAX 8

/* A glyph placed in a run: which of the font's faces draws it (0: the
 * chosen one, else a fallback for a character it lacks), the glyph's index
 * in that face and its pen position (px). */
struct font_glyph {
    unsigned index;
    unsigned face;
    int x, y;
};

/* A shaped string. ascent and descent are the font's line metrics at this
 * size (positive, px), not the ink of these glyphs, so labels align. */
struct font_run {
    struct font_glyph *glyphs;
    size_t n;
    int width;   /* advance width of the whole run, px */
    int ascent, descent;
    /* The ink's bounding box relative to the start of the baseline, px, y
     * down (ink_top < 0 above the baseline); all 0 for a run without ink. */
    int ink_left, ink_top, ink_right, ink_bottom;
    unsigned faces; /* bit k set: some glyph is face k's */
};

/* A glyph's coverage bitmap: rows of `pitch` bytes, 0..255; left/top place
 * its top-left corner relative to the pen position (top is up, positive). */
struct font_bitmap {
    int width, rows, pitch, left, top;
    const unsigned char *buffer;
};

/* Open the font that fontconfig matches for pattern (e.g. "DejaVu Sans",
 * "DejaVu Serif:bold"), or a font file when pattern is a path. When the
 * match is another family than asked for, *substituted receives that
 * family's name (caller frees); otherwise NULL. Characters the font lacks
 * are drawn from fallback faces, found as text needs them: the fonts of
 * fontconfig's FcFontSort list for pattern (sans-serif's for a file). */
int font_open(const char *pattern, struct font **out, char **substituted,
                   struct ap_err *err);

/* Close a font opened with font_open. */
void font_close(struct font *f);

/* How many faces the font has opened so far (1 until a fallback is used). */
unsigned font_faces(const struct font *f);

/* The file face k (0: the chosen one) was loaded from. */
const char *font_path(const struct font *f, unsigned face);

/* Face k's index in that file (0 but in a font collection). */
int font_index(const struct font *f, unsigned face);

/* How a face differs from the regular one of its family: what an SVG names
 * for its text, so a viewer picks the same face. */
struct font_style {
    int weight;          /* 100..900, 400 regular, 700 bold (OS/2 usWeightClass) */
    int width;           /* 1..9, 5 normal, 3 condensed (OS/2 usWidthClass) */
    int italic;          /* 1: italic or oblique */
    const char *generic; /* "sans-serif", "serif" or "monospace": the fallback */
};

/* Face k's family name ("DejaVu Sans") and its style. */
const char *font_family(const struct font *f, unsigned face, struct font_style *st);

/* Shape UTF-8 text at size_px into run (free with font_run_free). */
void font_shape(struct font *f, double size_px, const char *utf8, struct font_run *run);

/* Release a run's glyphs. */
void font_run_free(struct font_run *run);

/* Width of utf8 at size_px, px (shapes and frees). */
int font_width(struct font *f, double size_px, const char *utf8);

/* Line metrics at size_px: ascent and descent, px, both positive. */
void font_metrics(struct font *f, double size_px, int *ascent, int *descent);

/* Rasterise glyph `index` of face `face` at size_px; the bitmap stays
 * valid until the next call on f. Returns 0, or -1 when FreeType fails on
 * the glyph. */
int font_glyph_bitmap(struct font *f, double size_px, unsigned face, unsigned index,
                      struct font_bitmap *bm);

/* Size in 1/64 px as the font uses it: glyph caches key on this. */
long font_size_key(double size_px);

/* Height of capital letters and digits above the baseline at size_px (px). */
int font_cap_height(struct font *f, double size_px);
#endif
