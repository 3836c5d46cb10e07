/* PDF and EPS through cairo.
 *
 * The page is the figure's physical size and user space is scaled to the
 * display list's pixels (72 / dpi points each), so every coordinate goes
 * in as the list has it. Text is shown as the glyphs our own shaping
 * placed (the same indices and pen positions as the PNG's), together with
 * its UTF-8 and one cluster a character: cairo embeds a subset of the
 * font file with a ToUnicode map, and pdftotext reads the labels back.
 *
 * cairo 1.16 dates every file with the clock. A PDF's /CreationDate is set
 * from the document's epoch or, without one, overwritten with spaces in
 * the finished file (the cross-reference offsets stay true); an EPS's
 * %%CreationDate comment is rewritten or dropped.
 */
#include "vector/backend.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-ps.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/utf8.h"
#include "text/font.h"
#include "core/mem.h"

/* A run opens at most 16 fonts (pipeline.c), each with its fallbacks. */
#define FACES_MAX (16 * FONT_FACES_MAX)

/* The cairo faces of a document's fonts, opened from the same files: face
 * k of font[i] is face[i]. */
struct faces {
    const struct font *font[FACES_MAX];
    unsigned k[FACES_MAX];
    cairo_font_face_t *face[FACES_MAX];
    int n;
};

struct painter {
    cairo_t *cr;
    const struct dlist *dl;
    struct faces faces;
    int opaque; /* PostScript: no translucency, colours mixed with the background */
};

/* A cairo face for face k of f: from its file and face index, not its
 * FT_Face, whose size the layout keeps set for its own measuring. */
static cairo_font_face_t *face_for(struct faces *fs, const struct font *f, unsigned k)
{
    for (int i = 0; i < fs->n; i++)
        if (fs->font[i] == f && fs->k[i] == k)
            return fs->face[i];
    if (fs->n == FACES_MAX)
        return NULL; /* unreachable: see FACES_MAX */
    FcPattern *pat = FcPatternCreate();
    FcPatternAddString(pat, FC_FILE, (const FcChar8 *)font_path(f, k));
    FcPatternAddInteger(pat, FC_INDEX, font_index(f, k));
    cairo_font_face_t *face = cairo_ft_font_face_create_for_pattern(pat);
    FcPatternDestroy(pat);
    fs->font[fs->n] = f;
    fs->k[fs->n] = k;
    fs->face[fs->n++] = face;
    return face;
}

/* PostScript cannot blend: cairo would paint every region with a
 * translucent colour as an image (at a grid of its own, a blurred and
 * shifted raster of all it covers). So for EPS a colour is mixed with the
 * background: exact over the background, and where a faint line crosses
 * a grid line the line hides it. */
static void set_rgba(const struct painter *p, struct rgba c)
{
    if (!p->opaque || c.a >= 1) {
        cairo_set_source_rgba(p->cr, c.r, c.g, c.b, c.a);
        return;
    }
    struct rgba bg = p->dl->background;
    double a = c.a > 0 ? c.a : 0;
    cairo_set_source_rgb(p->cr, c.r * a + bg.r * (1 - a), c.g * a + bg.g * (1 - a),
                         c.b * a + bg.b * (1 - a));
}

static void move_cb(void *cr, double x, double y)
{
    cairo_move_to(cr, x, y);
}

static void line_cb(void *cr, double x, double y)
{
    cairo_line_to(cr, x, y);
}

/* Polylines it[0..avail) drawn alike (dlist_same_stroke) as one stroke:
 * where they overlap a pixel is painted once, as the renderer's coverage
 * buffer does. Returns how many items it took. */
static size_t paint_polylines(struct painter *p, const struct dlist_item *it, size_t avail)
{
    size_t n = 1;
    while (n < avail && dlist_same_stroke(it, &it[n]))
        n++;
    cairo_t *cr = p->cr;
    struct vector_path_sink sink = {move_cb, line_cb, cr};
    for (size_t k = 0; k < n; k++)
        vector_guarded_path(it[k].pts, it[k].n, p->dl->width, p->dl->height, &sink);
    cairo_set_line_width(cr, it->u.line.width);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (vector_dashed(it)) {
        double dash[2] = {it->u.line.dash_on, it->u.line.dash_off};
        cairo_set_dash(cr, dash, 2, 0);
    }
    set_rgba(p, it->color);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    return n;
}

static void shape_path(cairo_t *cr, enum dlist_marker shape, double r, struct dlist_point c)
{
    struct dlist_point v[VECTOR_MARKER_MAX];
    int m = vector_marker_shape(shape, r, v);
    if (!m) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, c.x, c.y, r, 0, 2 * M_PI);
        cairo_close_path(cr);
        return;
    }
    for (int i = 0; i < m; i++)
        (i ? cairo_line_to : cairo_move_to)(cr, c.x + v[i].x, c.y + v[i].y);
    cairo_close_path(cr);
}

/* Each marker filled, its outline ring (the shape grown by edge_width)
 * under it: the ring is a stroke twice as wide, whose inner half the
 * opaque fill covers, as the shader's ring lies outside the shape. */
static void paint_markers(struct painter *p, const struct dlist_item *it)
{
    cairo_t *cr = p->cr;
    double r = it->u.marker.radius, ew = it->u.marker.edge_width;
    int edged = ew > 0 && it->u.marker.edge.a > 0;
    /* The shader's diamond ring is at a distance from its edge lines, so
     * its corners are sharp; the other shapes' rings are round. */
    cairo_set_line_join(cr, it->u.marker.shape == DLIST_MARKER_DIAMOND ? CAIRO_LINE_JOIN_MITER
                                                                     : CAIRO_LINE_JOIN_ROUND);
    size_t n;
    struct dlist_point *c = vector_marker_points(it, p->dl->width, p->dl->height, &n);
    for (size_t i = 0; i < n; i++) {
        shape_path(cr, it->u.marker.shape, r, c[i]);
        if (edged) {
            set_rgba(p, it->u.marker.edge);
            cairo_set_line_width(cr, 2 * ew);
            cairo_stroke_preserve(cr);
        }
        set_rgba(p, it->color);
        cairo_fill(cr);
    }
    free(c);
}

static void paint_fill(struct painter *p, const struct dlist_item *it)
{
    size_t m;
    struct dlist_point *q = vector_guarded_polygon(it->pts, it->n, p->dl->width, p->dl->height, &m);
    if (!q)
        return;
    cairo_t *cr = p->cr;
    for (size_t i = 0; i < m; i++)
        (i ? cairo_line_to : cairo_move_to)(cr, q[i].x, q[i].y);
    cairo_close_path(cr);
    free(q);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    set_rgba(p, it->color);
    cairo_fill(cr);
}

static void paint_rect(struct painter *p, const struct dlist_item *it)
{
    struct dlist_rect r = vector_rect(it->u.rect);
    cairo_rectangle(p->cr, r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
    set_rgba(p, it->color);
    cairo_fill(p->cr);
}

/* The sphere as an image of the list's pixels, placed on them. */
static void paint_sphere(struct painter *p, const struct dlist_item *it)
{
    struct vector_image img;
    if (vector_sphere_image(it, p->dl->width, p->dl->height, &img))
        return;
    if (p->opaque)
        vector_image_flatten(&img, p->dl->background);
    /* cairo's own pixels: the document is written at finish, long after
     * this returns, and the surface is read then. */
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.w, img.h);
    unsigned char *data = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    for (int j = 0; data && j < img.h; j++)
        memcpy(data + (size_t)j * stride, img.argb + (size_t)j * img.w, (size_t)img.w * 4);
    cairo_surface_mark_dirty(s);
    cairo_set_source_surface(p->cr, s, img.x, img.y);
    cairo_pattern_set_filter(cairo_get_source(p->cr), CAIRO_FILTER_FAST);
    cairo_rectangle(p->cr, img.x, img.y, img.w, img.h);
    cairo_fill(p->cr);
    cairo_surface_destroy(s);
    free(img.argb);
}

/* Bytes of the UTF-8 character at s (valid UTF-8, as utf8_printable
 * makes it: its lead byte says). */
static int char_bytes(const unsigned char *s)
{
    return *s >= 0xF0 ? 4 : *s >= 0xE0 ? 3 : *s >= 0xC0 ? 2 : 1;
}

/* Glyphs [i, j) of run, one face's, with the text they stand for
 * (utf8, chars bytes[i..j)) when it is whole. */
static void show_glyphs(struct painter *p, const struct dlist_item *it, const struct font_run *run,
                        size_t i, size_t j, const char *utf8, const int *bytes)
{
    cairo_font_face_t *face = face_for(&p->faces, it->u.text.font, run->glyphs[i].face);
    if (!face)
        return;
    size_t n = j - i;
    cairo_glyph_t *g = cairo_glyph_allocate((int)n);
    cairo_text_cluster_t *cl = cairo_text_cluster_allocate((int)n);
    int len = 0;
    for (size_t q = 0; q < n; q++) {
        const struct font_glyph *tg = &run->glyphs[i + q];
        g[q] = (cairo_glyph_t){tg->index, tg->x, tg->y};
        if (utf8) {
            cl[q] = (cairo_text_cluster_t){bytes[i + q], 1};
            len += bytes[i + q];
        }
    }
    cairo_set_font_face(p->cr, face);
    cairo_set_font_size(p->cr, it->u.text.size);
    if (utf8)
        cairo_show_text_glyphs(p->cr, utf8, len, g, (int)n, cl, (int)n, 0);
    else
        cairo_show_glyphs(p->cr, g, (int)n);
    cairo_glyph_free(g);
    cairo_text_cluster_free(cl);
}

/* A text item: its glyphs in runs of one face each (the chosen face and
 * the fallbacks of characters it lacks), each with the text it shows so
 * that a PDF's text can be searched and copied. */
static void paint_text(struct painter *p, const struct dlist_item *it)
{
    cairo_t *cr = p->cr;
    struct font_run run;
    font_shape(it->u.text.font, it->u.text.size, it->u.text.utf8, &run);
    /* The text that goes with the glyphs, one character a glyph as
     * font_shape makes them; cairo refuses controls and noncharacters. */
    size_t chars;
    char *utf8 = utf8_printable(it->u.text.utf8, &chars);
    int whole = chars == run.n;
    int *bytes = mem_malloc((run.n ? run.n : 1) * sizeof *bytes);
    size_t *at = mem_malloc((run.n ? run.n : 1) * sizeof *at);
    const unsigned char *s = (const unsigned char *)utf8;
    for (size_t i = 0; i < run.n; i++) {
        at[i] = (size_t)(s - (const unsigned char *)utf8);
        bytes[i] = *s ? char_bytes(s) : 0;
        s += bytes[i];
    }
    cairo_save(cr);
    cairo_translate(cr, it->u.text.x, it->u.text.y);
    if (it->u.text.vertical)
        cairo_rotate(cr, -M_PI / 2);
    set_rgba(p, it->color);
    for (size_t i = 0, j; i < run.n; i = j) {
        for (j = i + 1; j < run.n && run.glyphs[j].face == run.glyphs[i].face; j++)
            ;
        show_glyphs(p, it, &run, i, j, whole ? utf8 + at[i] : NULL, bytes);
    }
    cairo_restore(cr);
    free(bytes);
    free(at);
    free(utf8);
    font_run_free(&run);
}

static void paint_items(struct painter *p)
{
    const struct dlist *dl = p->dl;
    cairo_t *cr = p->cr;
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        if (!vector_visible(it))
            continue;
        cairo_save(cr);
        if (it->clipped) {
            cairo_rectangle(cr, it->clip.x0, it->clip.y0, it->clip.x1 - it->clip.x0,
                            it->clip.y1 - it->clip.y0);
            cairo_clip(cr);
        }
        switch (it->kind) {
        case DLIST_POLYLINE: i += paint_polylines(p, it, dl->items.n - i) - 1; break;
        case DLIST_MARKERS: paint_markers(p, it); break;
        case DLIST_FILL: paint_fill(p, it); break;
        case DLIST_RECT: paint_rect(p, it); break;
        case DLIST_SPHERE: paint_sphere(p, it); break;
        case DLIST_TEXT: paint_text(p, it); break;
        }
        cairo_restore(cr);
    }
}

/* The PDF's /CreationDate, which cairo 1.16 always writes (from the clock
 * unless set, and without the "D:" the standard asks for when set; here
 * it is set to a placeholder of fixed length): rewritten in place from the
 * epoch, or blanked, spaces filling what is left, so every byte offset
 * stays true. */
static void pdf_date(struct strbuf *b, long long epoch)
{
    static const char key[] = "/CreationDate (";
    size_t kl = sizeof key - 1;
    for (size_t i = 0; i + kl <= b->n; i++) {
        if (memcmp(b->s + i, key, kl) != 0)
            continue;
        size_t j = i + kl;
        while (j < b->n && b->s[j] != ')' && b->s[j] != '\n')
            j++;
        if (j >= b->n || b->s[j] != ')')
            return;
        char field[64];
        vector_date(epoch, "/CreationDate (D:%Y%m%d%H%M%SZ)", field, sizeof field);
        size_t n = strlen(field), room = j + 1 - i;
        if (n > room)
            n = 0; /* cannot happen: the placeholder is longer */
        memset(b->s + i, ' ', room);
        memcpy(b->s + i, field, n);
        return;
    }
}

/* The EPS's %%CreationDate line rewritten from the epoch, or dropped. */
static void eps_date(struct strbuf *b, long long epoch)
{
    static const char key[] = "%%CreationDate:";
    size_t kl = sizeof key - 1;
    for (size_t i = 0; i + kl <= b->n; i++) {
        if ((i && b->s[i - 1] != '\n') || memcmp(b->s + i, key, kl) != 0)
            continue;
        size_t j = i;
        while (j < b->n && b->s[j] != '\n')
            j++;
        j += j < b->n;
        char line[96];
        vector_date(epoch, "%%%%CreationDate: %Y-%m-%dT%H:%M:%SZ\n", line, sizeof line);
        size_t nl = strlen(line), tail = b->n - j;
        if (nl > j - i)
            strbuf_append(b, line, nl - (j - i)); /* room at the end for the longer line */
        memmove(b->s + i + nl, b->s + j, tail);
        memcpy(b->s + i, line, nl);
        b->n = i + nl + tail;
        b->s[b->n] = '\0';
        return;
    }
}

static cairo_surface_t *make_surface(const struct dlist *dl, enum vector_format fmt,
                                     const struct vector_doc *doc, struct strbuf *out)
{
    if (fmt == VECTOR_PDF) {
        cairo_surface_t *s =
            cairo_pdf_surface_create_for_stream((cairo_write_func_t)vector_buf_write, out, doc->width_pt, doc->height_pt);
        /* The Subject is the alternative text (cairo 1.16 tags no /Alt on
         * a figure); where it came from goes in the Keywords. */
        static const cairo_pdf_metadata_t key[] = {
            CAIRO_PDF_METADATA_TITLE, CAIRO_PDF_METADATA_SUBJECT, CAIRO_PDF_METADATA_CREATOR,
            CAIRO_PDF_METADATA_KEYWORDS};
        const char *value[] = {doc->title, doc->alt ? doc->alt : doc->subject, doc->creator,
                               doc->alt ? doc->subject : NULL};
        for (int i = 0; i < 4; i++) {
            if (!value[i])
                continue;
            char *clean = utf8_printable(value[i], NULL); /* cairo refuses the rest */
            cairo_pdf_surface_set_metadata(s, key[i], clean);
            free(clean);
        }
        /* A date of cairo's longest form, not the clock's in the local
         * time zone (whose length varies): pdf_date writes the real one,
         * or none, over it. */
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE,
                                       "1970-01-01T00:00:00+00:00");
        return s;
    }
    /* An EPS bounding box is in whole points: the page is rounded up and
     * the figure hangs from its top-left corner, so it starts where the box
     * does. %%HiResBoundingBox is the list's pixels at dpi (within a pixel
     * of the page; nothing is drawn beyond them), so a viewer cropping to
     * it at dpi, as Ghostscript's -dEPSCrop does from the box's bottom,
     * puts the pixels where the PNG has them. */
    double w = ceil(doc->width_pt - 1e-9), h = ceil(doc->height_pt - 1e-9);
    cairo_surface_t *s = cairo_ps_surface_create_for_stream((cairo_write_func_t)vector_buf_write, out, w, h);
    cairo_ps_surface_set_eps(s, 1);
    char box[160];
    double pw = fmin(dl->width * 72.0 / doc->dpi, w), ph = fmin(dl->height * 72.0 / doc->dpi, h);
    snprintf(box, sizeof box, "%%%%HiResBoundingBox: 0 %.4f %.4f %.4f", h - ph, pw, h);
    cairo_ps_surface_dsc_comment(s, box);
    cairo_ps_surface_restrict_to_level(s, CAIRO_PS_LEVEL_3);
    /* DSC comments are printable ASCII of at most 255 bytes (cairo fails
     * the whole file on a longer one): a title that is not is left out. */
    char title[256];
    int printable = doc->title != NULL;
    for (const char *c = doc->title; printable && *c; c++)
        printable = *c >= 0x20 && *c <= 0x7E;
    if (printable && strlen(doc->title) <= sizeof title - 10) {
        snprintf(title, sizeof title, "%%%%Title: %s", doc->title);
        cairo_ps_surface_dsc_comment(s, title);
    }
    return s;
}

int vector_cairo(const struct dlist *dl, enum vector_format fmt, const struct vector_doc *doc,
                 struct strbuf *out, struct ap_err *err)
{
    cairo_surface_t *s = make_surface(dl, fmt, doc, out);
    /* Should anything still need cairo's raster fallback, at the
     * figure's own resolution, like the globe. */
    cairo_surface_set_fallback_resolution(s, doc->dpi, doc->dpi);
    cairo_t *cr = cairo_create(s);
    struct painter p = {.cr = cr, .dl = dl, .opaque = fmt == VECTOR_EPS};
    cairo_set_source_rgb(cr, dl->background.r, dl->background.g, dl->background.b);
    cairo_rectangle(cr, 0, 0, doc->width_pt, doc->height_pt);
    cairo_fill(cr);
    cairo_scale(cr, 72.0 / doc->dpi, 72.0 / doc->dpi);
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
    paint_items(&p);
    cairo_status_t st = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    if (st == CAIRO_STATUS_SUCCESS)
        st = cairo_surface_status(s);
    cairo_surface_destroy(s);
    for (int i = 0; i < p.faces.n; i++)
        cairo_font_face_destroy(p.faces.face[i]);
    if (st != CAIRO_STATUS_SUCCESS) {
        strbuf_reset(out);
        return err_fail(err, "cairo cannot write the %s: %s", fmt == VECTOR_PDF ? "PDF" : "EPS",
                       cairo_status_to_string(st));
    }
    if (fmt == VECTOR_PDF)
        pdf_date(out, doc->epoch);
    else if (fmt == VECTOR_EPS)
        eps_date(out, doc->epoch);
    return 0;
}
