/* Vector output: a display list as PDF, EPS or SVG.
 *
 * The second backend beside the OpenGL renderer, drawing the same display
 * list. PDF and EPS go through cairo, which embeds the fonts as subsets
 * with their text (pdftotext finds every label); SVG is written here as
 * plain elements, text as <text> naming the font's family, so a browser or
 * an editor sees real strings. Coordinates stay the list's pixels: a page
 * is the figure's physical size, and a pixel is 1/dpi inch of it, so a
 * label drawn at font_size points measures that many points on the page.
 *
 * A lit sphere (task 11's globe) is the one item without a vector form: it
 * goes in as an image of dl's resolution, under the coastlines and paths
 * drawn as vectors over it. The output is deterministic: no dates unless
 * the document asks for one (SOURCE_DATE_EPOCH), nothing taken from the
 * clock, the host or the order of threads.
 */
#ifndef AP_VECTOR_H
#define AP_VECTOR_H

#include <stddef.h>

#include "core/err.h"
#include "core/strbuf.h"
#include "figure/dlist.h"

enum vector_format { VECTOR_PDF, VECTOR_SVG, VECTOR_EPS };

/* The page and what the file says about itself. */
struct vector_doc {
    double width_pt, height_pt; /* page size, points (1/72 in) */
    double dpi;                 /* display-list pixels per inch */
    const char *title;          /* document title, UTF-8; may be NULL */
    const char *subject;        /* where it came from ("scene [figure NAME]"); may be NULL */
    const char *creator;        /* "apogee 0.1.0" */
    long long epoch;            /* creation date, s since 1970 UTC; < 0: none */
    const char *alt;            /* the figure's alternative text, UTF-8; may be NULL */
};

/* Draw dl as a document of format fmt into out (a whole file, written out
 * once it is complete), which must be empty (strbuf_free it after). Returns 0, or -1 with err. */
int vector_write(const struct dlist *dl, enum vector_format fmt, const struct vector_doc *doc,
                 struct strbuf *out, struct ap_err *err);

#endif
