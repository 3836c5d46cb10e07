/* SVG, written directly.
 *
 * cairo's SVG surface draws text as glyph outlines; a figure for the web
 * or an editor wants strings. So the list becomes plain SVG 1.1: a path
 * a stroke, a path or circle a marker, <text> a label, pinned glyph by
 * glyph to the pen positions our shaping chose (an x list), so the text
 * sits where the PNG has it whatever the viewer's own shaping would do.
 * The font is named, not embedded (as matplotlib's svg.fonttype = none
 * does): DejaVu Sans is on every Linux and most other systems, and any
 * viewer falls back to a sans-serif.
 *
 * User units are the list's pixels: the viewBox is the figure's size in
 * them and width/height its physical size, so a pixel is 1/dpi inch.
 * Numbers have three decimals at most (1/1000 px), in the C locale.
 */
#include "vector/backend.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/utf8.h"
#include "text/font.h"

#define CLIPS_MAX 64

struct svg {
    struct strbuf *out;
    const struct dlist *dl;
    struct dlist_rect clip[CLIPS_MAX]; /* the latest clip paths: id "cN" at N % CLIPS_MAX */
    int nclip;                      /* ids handed out */
    struct strbuf d;            /* a path's d attribute, being built */
};

/* v with at most three decimals, no trailing zeros, no "-0". */
static void num(struct strbuf *b, double v)
{
    char s[48];
    if (!isfinite(v))
        v = 0;
    v = fmin(fmax(v, -1e15), 1e15); /* far outside any picture; keeps s whole */
    snprintf(s, sizeof s, "%.3f", v);
    char *e = s + strlen(s);
    while (e[-1] == '0')
        *--e = 0;
    if (e[-1] == '.')
        *--e = 0;
    strbuf_printf(b, "%s", strcmp(s, "-0") == 0 ? "0" : s);
}

/* " name="v"" with v a number. */
static void num_attr(struct strbuf *b, const char *name, double v)
{
    strbuf_printf(b, " %s=\"", name);
    num(b, v);
    strbuf_append(b, "\"", 1);
}

static unsigned byte_of(float v)
{
    return (unsigned)lround(fmin(fmax(v, 0.0), 1.0) * 255.0);
}

/* A paint attribute ("fill" or "stroke") with its opacity when not 1. */
static void paint_attr(struct strbuf *b, const char *what, struct rgba c)
{
    strbuf_printf(b, " %s=\"#%02x%02x%02x\"", what, byte_of(c.r), byte_of(c.g), byte_of(c.b));
    if (c.a < 1) {
        char name[24];
        snprintf(name, sizeof name, "%s-opacity", what);
        num_attr(b, name, c.a);
    }
}

/* One byte of text in XML, escaped where XML needs it. */
static void escaped_char(struct strbuf *b, char c)
{
    switch (c) {
    case '&': strbuf_printf(b, "&amp;"); break;
    case '<': strbuf_printf(b, "&lt;"); break;
    case '>': strbuf_printf(b, "&gt;"); break;
    case '"': strbuf_printf(b, "&quot;"); break;
    default: strbuf_append(b, &c, 1);
    }
}

/* Text as XML character data or an attribute value. What XML 1.0 cannot
 * hold (controls, U+FFFE, U+FFFF, invalid bytes) becomes U+FFFD, and so
 * do the other noncharacters, for all of apogee's formats alike. */
static void escaped(struct strbuf *b, const char *text)
{
    char *clean = utf8_printable(text, NULL);
    for (const char *s = clean; *s; s++)
        escaped_char(b, *s);
    free(clean);
}

static int same_rect(const struct dlist_rect *a, const struct dlist_rect *b)
{
    return a->x0 == b->x0 && a->y0 == b->y0 && a->x1 == b->x1 && a->y1 == b->y1;
}

/* The id of the item's clip path, defining it (before the element that
 * uses it, which the caller has not begun) when it is new. The last
 * CLIPS_MAX are remembered: a figure has a few panels. */
static int clip_id(struct svg *g, const struct dlist_item *it)
{
    int first = g->nclip > CLIPS_MAX ? g->nclip - CLIPS_MAX : 0;
    for (int i = g->nclip - 1; i >= first; i--)
        if (same_rect(&g->clip[i % CLIPS_MAX], &it->clip))
            return i;
    const struct dlist_rect *r = &it->clip;
    int id = g->nclip++;
    g->clip[id % CLIPS_MAX] = *r;
    strbuf_printf(g->out, "<clipPath id=\"c%d\"><rect", id);
    num_attr(g->out, "x", r->x0);
    num_attr(g->out, "y", r->y0);
    num_attr(g->out, "width", r->x1 - r->x0);
    num_attr(g->out, "height", r->y1 - r->y0);
    strbuf_printf(g->out, "/></clipPath>\n");
    return id;
}

/* Open element `tag` for item it, with its clip path (defined first when
 * new). */
static void open_tag(struct svg *g, const char *tag, const struct dlist_item *it)
{
    int id = it->clipped ? clip_id(g, it) : -1;
    strbuf_printf(g->out, "<%s", tag);
    if (id >= 0)
        strbuf_printf(g->out, " clip-path=\"url(#c%d)\"", id);
}

static void d_point(struct svg *g, const char *op, double x, double y)
{
    strbuf_append(&g->d, op, 1);
    num(&g->d, x);
    strbuf_append(&g->d, " ", 1);
    num(&g->d, y);
}

static void d_move(void *ctx, double x, double y)
{
    d_point(ctx, "M", x, y);
}

static void d_line(void *ctx, double x, double y)
{
    d_point(ctx, "L", x, y);
}

/* Open a <path> for it with the d attribute built in g->d (then emptied);
 * nothing when d is empty: returns 0 then. */
static int open_path(struct svg *g, const struct dlist_item *it, const char *close)
{
    if (!g->d.n)
        return 0;
    open_tag(g, "path", it);
    strbuf_printf(g->out, " d=\"");
    strbuf_append(g->out, g->d.s, g->d.n);
    strbuf_printf(g->out, "%s\"", close);
    strbuf_reset(&g->d);
    return 1;
}

/* Polylines drawn alike (dlist_same_stroke) as one path: one stroke paints
 * each pixel once where they overlap, as the renderer does. */
static size_t svg_polylines(struct svg *g, const struct dlist_item *it, size_t avail)
{
    size_t n = 1;
    while (n < avail && dlist_same_stroke(it, &it[n]))
        n++;
    struct strbuf *b = g->out;
    struct vector_path_sink sink = {d_move, d_line, g};
    for (size_t k = 0; k < n; k++)
        vector_guarded_path(it[k].pts, it[k].n, g->dl->width, g->dl->height, &sink);
    if (!open_path(g, it, ""))
        return n; /* nothing of it inside */
    strbuf_printf(b, " fill=\"none\"");
    paint_attr(b, "stroke", it->color);
    num_attr(b, "stroke-width", it->u.line.width);
    strbuf_printf(b, " stroke-linecap=\"round\" stroke-linejoin=\"round\"");
    if (vector_dashed(it)) {
        strbuf_printf(b, " stroke-dasharray=\"");
        num(b, it->u.line.dash_on);
        strbuf_append(b, " ", 1);
        num(b, it->u.line.dash_off);
        strbuf_append(b, "\"", 1);
    }
    strbuf_printf(b, "/>\n");
    return n;
}

/* One marker's outline: a circle element or a closed path. */
static void marker_shape(struct strbuf *b, enum dlist_marker shape, double r, struct dlist_point c)
{
    struct dlist_point v[VECTOR_MARKER_MAX];
    int m = vector_marker_shape(shape, r, v);
    if (!m) {
        strbuf_printf(b, "<circle");
        num_attr(b, "cx", c.x);
        num_attr(b, "cy", c.y);
        num_attr(b, "r", r);
        return;
    }
    strbuf_printf(b, "<path d=\"");
    for (int i = 0; i < m; i++) {
        strbuf_append(b, i ? "L" : "M", 1);
        num(b, c.x + v[i].x);
        strbuf_append(b, " ", 1);
        num(b, c.y + v[i].y);
    }
    strbuf_printf(b, "Z\"");
}

/* Markers as the cairo backend draws them: the outline ring a stroke of
 * twice the edge width under the opaque fill. */
static void svg_markers(struct svg *g, const struct dlist_item *it)
{
    struct strbuf *b = g->out;
    double r = it->u.marker.radius, ew = it->u.marker.edge_width;
    int edged = ew > 0 && it->u.marker.edge.a > 0;
    size_t n;
    struct dlist_point *c = vector_marker_points(it, g->dl->width, g->dl->height, &n);
    if (!n) {
        free(c);
        return;
    }
    open_tag(g, "g", it);
    strbuf_printf(b, ">\n");
    for (size_t i = 0; i < n; i++) {
        if (edged) {
            marker_shape(b, it->u.marker.shape, r, c[i]);
            paint_attr(b, "fill", it->u.marker.edge);
            paint_attr(b, "stroke", it->u.marker.edge);
            num_attr(b, "stroke-width", 2 * ew);
            /* sharp corners for the diamond, as the shader's ring has */
            strbuf_printf(b, " stroke-linejoin=\"%s\"/>\n",
                        it->u.marker.shape == DLIST_MARKER_DIAMOND ? "miter" : "round");
        }
        marker_shape(b, it->u.marker.shape, r, c[i]);
        paint_attr(b, "fill", it->color);
        strbuf_printf(b, "/>\n");
    }
    free(c);
    strbuf_printf(b, "</g>\n");
}

static void svg_fill(struct svg *g, const struct dlist_item *it)
{
    size_t m;
    struct dlist_point *q = vector_guarded_polygon(it->pts, it->n, g->dl->width, g->dl->height, &m);
    if (!q)
        return;
    for (size_t i = 0; i < m; i++)
        (i ? d_line : d_move)(g, q[i].x, q[i].y);
    free(q);
    if (!open_path(g, it, "Z"))
        return;
    strbuf_printf(g->out, " fill-rule=\"evenodd\"");
    paint_attr(g->out, "fill", it->color);
    strbuf_printf(g->out, "/>\n");
}

static void svg_rect(struct svg *g, const struct dlist_item *it)
{
    struct dlist_rect r = vector_rect(it->u.rect);
    if (!(r.x1 > r.x0 && r.y1 > r.y0))
        return; /* empty: shows nothing */
    struct strbuf *b = g->out;
    open_tag(g, "rect", it);
    num_attr(b, "x", r.x0);
    num_attr(b, "y", r.y0);
    num_attr(b, "width", r.x1 - r.x0);
    num_attr(b, "height", r.y1 - r.y0);
    paint_attr(b, "fill", it->color);
    strbuf_printf(b, "/>\n");
}

/* base64 of data[0..n), RFC 4648, no line breaks. */
static void base64(struct strbuf *b, const unsigned char *data, size_t n)
{
    static const char abc[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)data[i] << 16 | (i + 1 < n ? (unsigned)data[i + 1] << 8 : 0) |
                     (i + 2 < n ? data[i + 2] : 0);
        char q[4] = {abc[v >> 18 & 63], abc[v >> 12 & 63],
                     i + 1 < n ? abc[v >> 6 & 63] : '=', i + 2 < n ? abc[v & 63] : '='};
        strbuf_append(b, q, 4);
    }
}

/* The sphere as an embedded PNG of the list's pixels (cairo encodes it).
 * Returns 0, or -1 with err. */
static int svg_sphere(struct svg *g, const struct dlist_item *it, struct ap_err *err)
{
    struct vector_image img;
    if (vector_sphere_image(it, g->dl->width, g->dl->height, &img))
        return 0; /* nothing of it in view */
    cairo_surface_t *s = cairo_image_surface_create_for_data(
        (unsigned char *)img.argb, CAIRO_FORMAT_ARGB32, img.w, img.h, img.w * 4);
    struct strbuf png = {0};
    cairo_status_t st = cairo_surface_write_to_png_stream(s, (cairo_write_func_t)vector_buf_write, &png);
    cairo_surface_destroy(s);
    free(img.argb);
    if (st == CAIRO_STATUS_SUCCESS) {
        struct strbuf *b = g->out;
        open_tag(g, "image", it);
        strbuf_printf(b, " x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" "
                    "image-rendering=\"optimizeSpeed\" xlink:href=\"data:image/png;base64,", img.x, img.y, img.w, img.h);
        base64(b, (const unsigned char *)png.s, png.n);
        strbuf_printf(b, "\"/>\n");
    }
    free(png.s);
    return st == CAIRO_STATUS_SUCCESS
               ? 0 : err_fail(err, "cannot encode the globe's image: %s", cairo_status_to_string(st));
}

/* A family name as a CSS string (no quote or backslash in it). */
static void font_name(struct strbuf *b, const char *family)
{
    strbuf_printf(b, "'");
    for (const char *c = family; *c; c++)
        if (*c != '\'' && *c != '\\')
            escaped_char(b, *c);
    strbuf_printf(b, "'");
}

static void svg_text(struct svg *g, const struct dlist_item *it)
{
    struct strbuf *b = g->out;
    struct font_run run;
    font_shape(it->u.text.font, it->u.text.size, it->u.text.utf8, &run);
    struct font_style st;
    const char *family = font_family(it->u.text.font, 0, &st);
    /* A clip on a rotated <text> would be taken in its rotated space: the
     * clip goes on a group around it. */
    int group = it->clipped && it->u.text.vertical;
    if (group) {
        open_tag(g, "g", it);
        strbuf_printf(b, ">");
        strbuf_printf(b, "<text");
    } else {
        open_tag(g, "text", it);
    }
    if (it->u.text.vertical)
        strbuf_printf(b, " transform=\"translate(%d %d) rotate(-90)\" y=\"0\"", it->u.text.x,
                    it->u.text.y);
    else
        strbuf_printf(b, " y=\"%d\"", it->u.text.y);
    int ox = it->u.text.vertical ? 0 : it->u.text.x;
    strbuf_printf(b, " x=\"");
    for (size_t i = 0; i < run.n; i++)
        strbuf_printf(b, i ? " %d" : "%d", ox + run.glyphs[i].x);
    if (!run.n)
        strbuf_printf(b, "%d", ox);
    strbuf_printf(b, "\" font-family=\"");
    font_name(b, family);
    /* The fallbacks the run draws characters from, in the order it uses
     * them: a viewer with those fonts draws the same glyphs. */
    for (unsigned k = 1; k < FONT_FACES_MAX; k++)
        if (run.faces & 1u << k) {
            struct font_style fst;
            strbuf_printf(b, ", ");
            font_name(b, font_family(it->u.text.font, k, &fst));
        }
    strbuf_printf(b, ", %s\"", st.generic);
    num_attr(b, "font-size", it->u.text.size);
    static const char *const stretch[] = {"", "ultra-condensed", "extra-condensed", "condensed",
                                          "semi-condensed", "normal", "semi-expanded",
                                          "expanded", "extra-expanded", "ultra-expanded"};
    if (st.weight != 400)
        strbuf_printf(b, " font-weight=\"%d\"", st.weight);
    if (st.width != 5)
        strbuf_printf(b, " font-stretch=\"%s\"", stretch[st.width]);
    if (st.italic)
        strbuf_printf(b, " font-style=\"italic\"");
    paint_attr(b, "fill", it->color);
    strbuf_printf(b, ">");
    escaped(b, it->u.text.utf8);
    strbuf_printf(b, group ? "</text></g>\n" : "</text>\n");
    font_run_free(&run);
}

int vector_svg(const struct dlist *dl, const struct vector_doc *doc, struct strbuf *out,
               struct ap_err *err)
{
    struct svg g = {.out = out, .dl = dl};
    double vw = doc->width_pt * doc->dpi / 72, vh = doc->height_pt * doc->dpi / 72;
    strbuf_printf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                "<svg xmlns=\"http://www.w3.org/2000/svg\" "
                "xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\"");
    strbuf_printf(out, " width=\"");
    num(out, doc->width_pt);
    strbuf_printf(out, "pt\" height=\"");
    num(out, doc->height_pt);
    strbuf_printf(out, "pt\" viewBox=\"0 0 ");
    num(out, vw);
    strbuf_append(out, " ", 1);
    num(out, vh);
    strbuf_printf(out, "\" xml:space=\"preserve\"");
    /* An image to a screen reader, named by its title and described by
     * the alternative text; where it came from is metadata. */
    if (doc->alt)
        strbuf_printf(out, " role=\"img\" aria-labelledby=\"%s\"",
                    doc->title ? "apogee-title apogee-desc" : "apogee-desc");
    strbuf_printf(out, ">\n");
    if (doc->title) {
        strbuf_printf(out, "<title id=\"apogee-title\">");
        escaped(out, doc->title);
        strbuf_printf(out, "</title>\n");
    }
    if (doc->alt) {
        strbuf_printf(out, "<desc id=\"apogee-desc\">");
        escaped(out, doc->alt);
        strbuf_printf(out, "</desc>\n");
    }
    strbuf_printf(out, doc->alt ? "<metadata>" : "<desc>");
    if (doc->subject) {
        escaped(out, doc->subject);
        strbuf_printf(out, "; ");
    }
    escaped(out, doc->creator);
    char date[40];
    vector_date(doc->epoch, "; %Y-%m-%dT%H:%M:%SZ", date, sizeof date);
    strbuf_printf(out, "%s", date);
    strbuf_printf(out, doc->alt ? "</metadata>\n" : "</desc>\n");
    strbuf_printf(out, "<rect x=\"0\" y=\"0\"");
    num_attr(out, "width", vw);
    num_attr(out, "height", vh);
    paint_attr(out, "fill", (struct rgba){dl->background.r, dl->background.g,
                                          dl->background.b, 1});
    strbuf_printf(out, "/>\n");
    for (size_t i = 0; i < dl->items.n; i++) {
        const struct dlist_item *it = &dl->items.v[i];
        if (!vector_visible(it))
            continue;
        switch (it->kind) {
        case DLIST_POLYLINE: i += svg_polylines(&g, it, dl->items.n - i) - 1; break;
        case DLIST_MARKERS: svg_markers(&g, it); break;
        case DLIST_FILL: svg_fill(&g, it); break;
        case DLIST_RECT: svg_rect(&g, it); break;
        case DLIST_SPHERE:
            if (svg_sphere(&g, it, err)) {
                free(g.d.s);
                return -1;
            }
            break;
        case DLIST_TEXT: svg_text(&g, it); break;
        }
    }
    strbuf_printf(out, "</svg>\n");
    free(g.d.s);
    return 0;
}
