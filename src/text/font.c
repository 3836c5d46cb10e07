/* Fonts through fontconfig and FreeType.
 *
 * Pen positions advance by the unhinted advance (linearHoriAdvance) plus
 * kerning, and each glyph is snapped to a whole pixel: spacing stays true to
 * the design while every glyph bitmap lands on the pixel grid, which keeps
 * text crisp and makes a run's rendering independent of where it starts.
 * Light hinting fits stems vertically only, as most desktop text does.
 */
#include "text/font.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct text_font {
    FT_Library lib;
    FT_Face face;
    char *path;
    long size_key; /* size currently set on face, 1/64 px; 0 for none */
};

long text_size_key(double size_px)
{
    return lround(size_px * 64.0);
}

static int set_size(struct text_font *f, double size_px)
{
    long key = text_size_key(size_px);
    if (key == f->size_key)
        return 0;
    if (FT_Set_Char_Size(f->face, 0, (FT_F26Dot6)key, 72, 72))
        return -1;
    f->size_key = key;
    return 0;
}

static char *match_font(const char *pattern, int *index, char **substituted,
                        struct ap_err *err)
{
    *substituted = NULL;
    if (strchr(pattern, '/')) {
        *index = 0;
        return ap_strdup(pattern);
    }
    if (!FcInit()) {
        ap_fail(err, "fontconfig failed to initialise");
        return NULL;
    }
    FcPattern *pat = FcNameParse((const FcChar8 *)pattern);
    if (!pat) {
        ap_fail(err, "'%s' is not a fontconfig font pattern", pattern);
        return NULL;
    }
    FcConfigSubstitute(NULL, pat, FcMatchPattern);
    FcDefaultSubstitute(pat);
    FcResult res;
    FcPattern *m = FcFontMatch(NULL, pat, &res);
    char *path = NULL;
    FcChar8 *file = NULL, *want = NULL, *got = NULL;
    if (m && FcPatternGetString(m, FC_FILE, 0, &file) == FcResultMatch) {
        path = ap_strdup((const char *)file);
        if (FcPatternGetInteger(m, FC_INDEX, 0, index) != FcResultMatch)
            *index = 0;
        if (FcPatternGetString(pat, FC_FAMILY, 0, &want) == FcResultMatch &&
            FcPatternGetString(m, FC_FAMILY, 0, &got) == FcResultMatch &&
            strcasecmp((const char *)want, (const char *)got) != 0 &&
            strcasecmp((const char *)want, "sans-serif") != 0 &&
            strcasecmp((const char *)want, "serif") != 0 &&
            strcasecmp((const char *)want, "monospace") != 0)
            *substituted = ap_strdup((const char *)got);
    } else {
        ap_fail(err, "fontconfig found no font for '%s'; install fonts-dejavu-core", pattern);
    }
    if (m)
        FcPatternDestroy(m);
    FcPatternDestroy(pat);
    return path;
}

int text_font_open(const char *pattern, struct text_font **out, char **substituted,
                   struct ap_err *err)
{
    int index = 0;
    char *path = match_font(pattern, &index, substituted, err);
    if (!path)
        return -1;
    struct text_font *f = ap_calloc(1, sizeof *f);
    f->path = path;
    if (FT_Init_FreeType(&f->lib)) {
        free(path);
        free(f);
        return ap_fail(err, "FreeType failed to initialise");
    }
    if (FT_New_Face(f->lib, path, index, &f->face)) {
        FT_Done_FreeType(f->lib);
        free(f);
        ap_fail(err, "cannot load font file '%s' (for font '%s')", path, pattern);
        free(path);
        return -1;
    }
    FT_Select_Charmap(f->face, FT_ENCODING_UNICODE);
    *out = f;
    return 0;
}

void text_font_close(struct text_font *f)
{
    if (!f)
        return;
    FT_Done_Face(f->face);
    FT_Done_FreeType(f->lib);
    free(f->path);
    free(f);
}

const char *text_font_path(const struct text_font *f)
{
    return f->path;
}

/* Decode one UTF-8 code point at *s and advance; invalid bytes give U+FFFD. */
static unsigned long next_codepoint(const unsigned char **s)
{
    const unsigned char *p = *s;
    unsigned long c = *p++;
    int n = 0;
    if (c >= 0xF0) { c &= 0x07; n = 3; }
    else if (c >= 0xE0) { c &= 0x0F; n = 2; }
    else if (c >= 0xC0) { c &= 0x1F; n = 1; }
    else if (c >= 0x80) { *s = p; return 0xFFFD; }
    for (int i = 0; i < n; i++) {
        if ((*p & 0xC0) != 0x80) {
            *s = p;
            return 0xFFFD;
        }
        c = (c << 6) | (*p++ & 0x3F);
    }
    *s = p;
    return c;
}

void text_shape(struct text_font *f, double size_px, const char *utf8, struct text_run *run)
{
    memset(run, 0, sizeof *run);
    text_metrics(f, size_px, &run->ascent, &run->descent);
    size_t cap = strlen(utf8) + 1;
    run->glyphs = ap_malloc(cap * sizeof *run->glyphs);
    double pen = 0; /* px */
    unsigned prev = 0;
    int kern = FT_HAS_KERNING(f->face);
    for (const unsigned char *s = (const unsigned char *)utf8; *s;) {
        unsigned long cp = next_codepoint(&s);
        unsigned gi = FT_Get_Char_Index(f->face, cp);
        if (kern && prev && gi) {
            FT_Vector k;
            if (!FT_Get_Kerning(f->face, prev, gi, FT_KERNING_UNFITTED, &k))
                pen += k.x / 64.0;
        }
        struct text_glyph g = {gi, (int)lround(pen), 0};
        run->glyphs[run->n++] = g;
        if (!FT_Load_Glyph(f->face, gi, FT_LOAD_TARGET_LIGHT))
            pen += f->face->glyph->linearHoriAdvance / 65536.0;
        prev = gi;
    }
    run->width = (int)lround(pen);
}

void text_run_free(struct text_run *run)
{
    free(run->glyphs);
    run->glyphs = NULL;
    run->n = 0;
}

int text_width(struct text_font *f, double size_px, const char *utf8)
{
    struct text_run r;
    text_shape(f, size_px, utf8, &r);
    int w = r.width;
    text_run_free(&r);
    return w;
}

void text_metrics(struct text_font *f, double size_px, int *ascent, int *descent)
{
    set_size(f, size_px);
    const FT_Size_Metrics *m = &f->face->size->metrics;
    *ascent = (int)((m->ascender + 32) >> 6);
    *descent = (int)((-m->descender + 32) >> 6);
}

int text_glyph_bitmap(struct text_font *f, double size_px, unsigned index,
                      struct text_bitmap *bm)
{
    if (set_size(f, size_px))
        return -1;
    if (FT_Load_Glyph(f->face, index, FT_LOAD_TARGET_LIGHT))
        return -1;
    FT_GlyphSlot slot = f->face->glyph;
    if (FT_Render_Glyph(slot, FT_RENDER_MODE_NORMAL))
        return -1;
    bm->width = (int)slot->bitmap.width;
    bm->rows = (int)slot->bitmap.rows;
    bm->pitch = slot->bitmap.pitch;
    bm->left = slot->bitmap_left;
    bm->top = slot->bitmap_top;
    bm->buffer = slot->bitmap.buffer;
    return 0;
}

int text_cap_height(struct text_font *f, double size_px)
{
    set_size(f, size_px);
    unsigned gi = FT_Get_Char_Index(f->face, 'H');
    if (gi && !FT_Load_Glyph(f->face, gi, FT_LOAD_TARGET_LIGHT))
        return (int)((f->face->glyph->metrics.horiBearingY + 32) >> 6);
    return (int)lround(0.72 * size_px);
}
