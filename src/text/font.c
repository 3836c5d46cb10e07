/* Fonts through fontconfig and FreeType.
 *
 * Pen positions advance by the unhinted advance (linearHoriAdvance) plus
 * kerning, and each glyph is snapped to a whole pixel: spacing stays true to
 * the design while every glyph bitmap lands on the pixel grid, which keeps
 * text crisp and makes a run's rendering independent of where it starts.
 * Light hinting fits stems vertically only, as most desktop text does, and
 * only where it helps: below HINT_MAX_PX. Larger text (a 300 dpi figure's)
 * keeps its true outlines, as PDF viewers draw them, so a figure's PNG and
 * its PDF agree.
 *
 * A character the chosen face lacks (a Japanese title in DejaVu Sans) is
 * drawn from a fallback face: the first of fontconfig's FcFontSort list for
 * the chosen font whose character set holds it, as desktop text stacks do.
 * A font thus has faces 0 (the chosen one) to nfaces - 1, opened as the
 * text needs them, and each shaped glyph names its face.
 */
#include "text/font.h"
#include "core/mem.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_TRUETYPE_TABLES_H
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* What shaping needs of a glyph at one size, kept so that layout, which
 * measures the same labels many times, loads each glyph once. */
struct glyph_info {
    long size_key;
    unsigned long cp;
    unsigned index;
    unsigned face;           /* which of the font's faces has the glyph */
    double advance;          /* px, unhinted */
    int x0, y0, x1, y1;      /* ink box relative to the pen, px, y down; x0 == x1: none */
};

#define GLYPH_CACHE 2048 /* a power of two */

/* Text at least this large (px) is not hinted: 7 pt at 250 dpi. */
#define HINT_MAX_PX 24

/* The load flags of a size, decided on its key (1/64 px) as every cache
 * is, so the metrics and the bitmaps of one size always agree. */
static FT_Int32 load_flags(long size_key)
{
    return size_key < HINT_MAX_PX * 64 ? FT_LOAD_TARGET_LIGHT : FT_LOAD_NO_HINTING;
}

/* One face of a font: the chosen one or a fallback. */
struct face {
    FT_Face ft;
    char *path;
    int index;     /* face index in the file */
    long size_key; /* size currently set on ft, 1/64 px; 0 for none */
};

struct font {
    FT_Library lib;
    struct face face[FONT_FACES_MAX];
    unsigned nfaces;
    char *pattern;        /* what the font was opened for: the fallbacks' order */
    FcFontSet *fallbacks; /* FcFontSort's list for pattern, made on first need */
    int sorted;           /* fallbacks was asked for (it may be NULL) */
    struct glyph_info cache[GLYPH_CACHE];
};

long font_size_key(double size_px)
{
    return lround(size_px * 64.0);
}

static int set_size(struct face *fc, double size_px)
{
    long key = font_size_key(size_px);
    if (key == fc->size_key)
        return 0;
    if (FT_Set_Char_Size(fc->ft, 0, (FT_F26Dot6)key, 72, 72))
        return -1;
    fc->size_key = key;
    return 0;
}

/* Load face `index` of file path into fc (its charmap Unicode). */
static int open_face(FT_Library lib, const char *path, int index, struct face *fc)
{
    memset(fc, 0, sizeof *fc);
    if (FT_New_Face(lib, path, index, &fc->ft))
        return -1;
    FT_Select_Charmap(fc->ft, FT_ENCODING_UNICODE);
    fc->path = mem_strdup(path);
    fc->index = index;
    return 0;
}

static char *match_font(const char *pattern, int *index, char **substituted,
                        struct ap_err *err)
{
    *substituted = NULL;
    if (strchr(pattern, '/')) {
        *index = 0;
        return mem_strdup(pattern);
    }
    if (!FcInit()) {
        err_fail(err, "fontconfig failed to initialise");
        return NULL;
    }
    FcPattern *pat = FcNameParse((const FcChar8 *)pattern);
    if (!pat) {
        err_fail(err, "'%s' is not a fontconfig font pattern", pattern);
        return NULL;
    }
    FcConfigSubstitute(NULL, pat, FcMatchPattern);
    FcDefaultSubstitute(pat);
    FcResult res;
    FcPattern *m = FcFontMatch(NULL, pat, &res);
    char *path = NULL;
    FcChar8 *file = NULL, *want = NULL, *got = NULL;
    if (m && FcPatternGetString(m, FC_FILE, 0, &file) == FcResultMatch) {
        path = mem_strdup((const char *)file);
        if (FcPatternGetInteger(m, FC_INDEX, 0, index) != FcResultMatch)
            *index = 0;
        if (FcPatternGetString(pat, FC_FAMILY, 0, &want) == FcResultMatch &&
            FcPatternGetString(m, FC_FAMILY, 0, &got) == FcResultMatch &&
            strcasecmp((const char *)want, (const char *)got) != 0 &&
            strcasecmp((const char *)want, "sans-serif") != 0 &&
            strcasecmp((const char *)want, "serif") != 0 &&
            strcasecmp((const char *)want, "monospace") != 0)
            *substituted = mem_strdup((const char *)got);
    } else {
        err_fail(err, "fontconfig found no font for '%s'; install fonts-dejavu-core", pattern);
    }
    if (m)
        FcPatternDestroy(m);
    FcPatternDestroy(pat);
    return path;
}

int font_open(const char *pattern, struct font **out, char **substituted,
                   struct ap_err *err)
{
    int index = 0;
    char *path = match_font(pattern, &index, substituted, err);
    if (!path)
        return -1;
    struct font *f = mem_calloc(1, sizeof *f);
    if (FT_Init_FreeType(&f->lib)) {
        free(path);
        free(f);
        return err_fail(err, "FreeType failed to initialise");
    }
    if (open_face(f->lib, path, index, &f->face[0])) {
        FT_Done_FreeType(f->lib);
        free(f);
        err_fail(err, "cannot load font file '%s' (for font '%s')", path, pattern);
        free(path);
        return -1;
    }
    free(path);
    f->nfaces = 1;
    /* A file's fallbacks are those of the default sans-serif font. */
    f->pattern = mem_strdup(strchr(pattern, '/') ? "sans-serif" : pattern);
    *out = f;
    return 0;
}

void font_close(struct font *f)
{
    if (!f)
        return;
    for (unsigned k = 0; k < f->nfaces; k++) {
        FT_Done_Face(f->face[k].ft);
        free(f->face[k].path);
    }
    FT_Done_FreeType(f->lib);
    if (f->fallbacks)
        FcFontSetDestroy(f->fallbacks);
    free(f->pattern);
    free(f);
}

unsigned font_faces(const struct font *f)
{
    return f->nfaces;
}

const char *font_path(const struct font *f, unsigned face)
{
    return f->face[face < f->nfaces ? face : 0].path;
}

int font_index(const struct font *f, unsigned face)
{
    return f->face[face < f->nfaces ? face : 0].index;
}

const char *font_family(const struct font *f, unsigned k, struct font_style *st)
{
    const FT_Face face = f->face[k < f->nfaces ? k : 0].ft;
    const TT_OS2 *os2 = FT_Get_Sfnt_Table(face, FT_SFNT_OS2);
    int bold = (face->style_flags & FT_STYLE_FLAG_BOLD) != 0;
    st->weight = os2 && os2->usWeightClass >= 100 && os2->usWeightClass <= 900
                     ? os2->usWeightClass / 100 * 100 : bold ? 700 : 400;
    st->width = os2 && os2->usWidthClass >= 1 && os2->usWidthClass <= 9 ? os2->usWidthClass : 5;
    st->italic = (face->style_flags & FT_STYLE_FLAG_ITALIC) != 0;
    const char *family = face->family_name ? face->family_name : "";
    st->generic = FT_IS_FIXED_WIDTH(face) ? "monospace"
                  : strstr(family, "Serif") && !strstr(family, "Sans") ? "serif" : "sans-serif";
    return *family ? family : st->generic;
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

/* Whether a missing cp is worth a fallback: not a control, a space or a
 * noncharacter, which no font draws. */
static int drawable(unsigned long cp)
{
    return cp > 0x20 && !(cp >= 0x7F && cp <= 0xA0) && cp != 0xFFFD && cp != 0xFFFE &&
           cp != 0xFFFF && cp <= 0x10FFFF;
}

/* The face that has cp when face 0 does not: an open fallback, else the
 * first font of FcFontSort's list with cp in its character set, opened now
 * (at most FONT_FACES_MAX faces). 0 (the chosen face's missing glyph) when
 * no installed font has cp. */
static unsigned fallback_face(struct font *f, unsigned long cp)
{
    if (!drawable(cp))
        return 0;
    for (unsigned k = 1; k < f->nfaces; k++)
        if (FT_Get_Char_Index(f->face[k].ft, cp))
            return k;
    if (f->nfaces == FONT_FACES_MAX)
        return 0;
    if (!f->sorted) {
        f->sorted = 1;
        FcPattern *pat = FcInit() ? FcNameParse((const FcChar8 *)f->pattern) : NULL;
        if (pat) {
            FcConfigSubstitute(NULL, pat, FcMatchPattern);
            FcDefaultSubstitute(pat);
            FcResult res;
            f->fallbacks = FcFontSort(NULL, pat, FcFalse, NULL, &res);
            FcPatternDestroy(pat);
        }
    }
    for (int i = 0; f->fallbacks && i < f->fallbacks->nfont; i++) {
        FcPattern *m = f->fallbacks->fonts[i];
        FcCharSet *cs;
        FcChar8 *file;
        FcBool scalable = FcTrue, color = FcFalse;
        int index = 0;
        if (FcPatternGetCharSet(m, FC_CHARSET, 0, &cs) != FcResultMatch ||
            !FcCharSetHasChar(cs, (FcChar32)cp) ||
            FcPatternGetString(m, FC_FILE, 0, &file) != FcResultMatch)
            continue;
        /* Outlines only: colour and bitmap faces do not scale with the text
         * or go into a PDF as the rest does. */
        FcPatternGetBool(m, FC_SCALABLE, 0, &scalable);
        FcPatternGetBool(m, FC_COLOR, 0, &color);
        if (!scalable || color)
            continue;
        FcPatternGetInteger(m, FC_INDEX, 0, &index);
        struct face *fc = &f->face[f->nfaces];
        if (open_face(f->lib, (const char *)file, index, fc))
            continue;
        if (!FT_Get_Char_Index(fc->ft, cp)) { /* fontconfig's set promised more */
            FT_Done_Face(fc->ft);
            free(fc->path);
            continue;
        }
        return f->nfaces++;
    }
    return 0;
}

static const struct glyph_info *glyph_of(struct font *f, long key, unsigned long cp)
{
    size_t h = ((size_t)cp * 2654435761u ^ (size_t)key * 40503u) & (GLYPH_CACHE - 1);
    struct glyph_info *g = &f->cache[h];
    if (g->size_key == key && g->cp == cp)
        return g;
    memset(g, 0, sizeof *g);
    g->size_key = key;
    g->cp = cp;
    g->index = FT_Get_Char_Index(f->face[0].ft, cp);
    if (!g->index && (g->face = fallback_face(f, cp)) != 0)
        g->index = FT_Get_Char_Index(f->face[g->face].ft, cp);
    struct face *fc = &f->face[g->face];
    if (!set_size(fc, key / 64.0) && !FT_Load_Glyph(fc->ft, g->index, load_flags(key))) {
        const FT_Glyph_Metrics *m = &fc->ft->glyph->metrics;
        g->advance = fc->ft->glyph->linearHoriAdvance / 65536.0;
        if (m->width > 0 && m->height > 0) {
            g->x0 = (int)floor(m->horiBearingX / 64.0);
            g->x1 = (int)ceil((m->horiBearingX + m->width) / 64.0);
            g->y0 = (int)floor(-m->horiBearingY / 64.0);
            g->y1 = (int)ceil((m->height - m->horiBearingY) / 64.0);
        }
    }
    return g;
}

void font_shape(struct font *f, double size_px, const char *utf8, struct font_run *run)
{
    memset(run, 0, sizeof *run);
    font_metrics(f, size_px, &run->ascent, &run->descent);
    long key = font_size_key(size_px);
    size_t cap = strlen(utf8) + 1;
    run->glyphs = mem_malloc(cap * sizeof *run->glyphs);
    double pen = 0; /* px */
    unsigned prev = 0, prev_face = 0;
    int inked = 0;
    for (const unsigned char *s = (const unsigned char *)utf8; *s;) {
        unsigned long cp = next_codepoint(&s);
        const struct glyph_info *g = glyph_of(f, key, cp);
        FT_Face ft = f->face[g->face].ft;
        if (prev && g->index && g->face == prev_face && FT_HAS_KERNING(ft)) {
            FT_Vector k;
            set_size(&f->face[g->face], size_px);
            if (!FT_Get_Kerning(ft, prev, g->index, FT_KERNING_UNFITTED, &k))
                pen += k.x / 64.0;
        }
        int gx = (int)lround(pen);
        struct font_glyph tg = {g->index, g->face, gx, 0};
        run->glyphs[run->n++] = tg;
        run->faces |= 1u << g->face;
        if (g->x1 > g->x0) {
            if (!inked || gx + g->x0 < run->ink_left)
                run->ink_left = gx + g->x0;
            if (!inked || gx + g->x1 > run->ink_right)
                run->ink_right = gx + g->x1;
            if (!inked || g->y0 < run->ink_top)
                run->ink_top = g->y0;
            if (!inked || g->y1 > run->ink_bottom)
                run->ink_bottom = g->y1;
            inked = 1;
        }
        pen += g->advance;
        prev = g->index;
        prev_face = g->face;
    }
    run->width = (int)lround(pen);
}

void font_run_free(struct font_run *run)
{
    free(run->glyphs);
    run->glyphs = NULL;
    run->n = 0;
}

int font_width(struct font *f, double size_px, const char *utf8)
{
    struct font_run r;
    font_shape(f, size_px, utf8, &r);
    int w = r.width;
    font_run_free(&r);
    return w;
}

void font_metrics(struct font *f, double size_px, int *ascent, int *descent)
{
    set_size(&f->face[0], size_px);
    const FT_Size_Metrics *m = &f->face[0].ft->size->metrics;
    *ascent = (int)((m->ascender + 32) >> 6);
    *descent = (int)((-m->descender + 32) >> 6);
}

int font_glyph_bitmap(struct font *f, double size_px, unsigned face, unsigned index,
                      struct font_bitmap *bm)
{
    if (face >= f->nfaces)
        return -1;
    struct face *fc = &f->face[face];
    if (set_size(fc, size_px))
        return -1;
    if (FT_Load_Glyph(fc->ft, index, load_flags(font_size_key(size_px))))
        return -1;
    FT_GlyphSlot slot = fc->ft->glyph;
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

int font_cap_height(struct font *f, double size_px)
{
    struct face *fc = &f->face[0];
    set_size(fc, size_px);
    unsigned gi = FT_Get_Char_Index(fc->ft, 'H');
    if (gi && !FT_Load_Glyph(fc->ft, gi, load_flags(font_size_key(size_px))))
        return (int)((fc->ft->glyph->metrics.horiBearingY + 32) >> 6);
    return (int)lround(0.72 * size_px);
}
