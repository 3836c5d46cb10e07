/* The gallery's page as it is built (gallery.c writes it) in a strbuf:
 * text and URLs escaped for HTML, the untrusted JSON read with
 * bounds, thumbnails as data: PNGs, and values as tables. Private to
 * src/output/gallery*.c.
 */
#ifndef AP_PAGE_H
#define AP_PAGE_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "core/err.h"
#include "core/strbuf.h"

/* A thumbnail fits this box; three cards side by side on a laptop screen. */
enum { THUMB_W = 360, THUMB_H = 260 };

/* What one summary can put on the page. apogee's own summaries stay far
 * below these; they bound what a damaged or hostile one costs. */
#define MAX_JSON_BYTES ((size_t)64 << 20)
enum {
    MAX_ITEMS = 500,    /* cards of one scene, items of the comparison */
    MAX_FILES = 200,    /* file links of one card */
    MAX_ROWS = 40,      /* parameters or quantities of one card */
    MAX_WARNINGS = 20,  /* warnings of one card */
    MAX_TEXT = 300,     /* bytes of one string shown */
    MAX_ALT = 2048,     /* ... and of an image's alternative text */
    MAX_VALUE = 240,    /* bytes of one value shown */
    MAX_DIFFS = 4,      /* diff thumbnails of one changed item */
    MAX_DIFF_ROWS = 20, /* rows of one changed item's table of files */
};

/* The length of the longest start of s, at most max bytes, that does not
 * cut a UTF-8 sequence. */
size_t page_utf8_cut(const char *s, size_t len, size_t max);

/* Text from JSON (or a file name) as HTML: invalid UTF-8, control
 * characters and noncharacters replaced (HTML allows none of them), cut to
 * max bytes with an ellipsis, and <>&"' escaped, so it is safe in element
 * content and in a quoted attribute alike. */
void page_put_text(struct strbuf *p, const char *s, size_t max);

/* A path segment in a URL: every byte but the unreserved ones as %XX, so a
 * name with spaces, '#', '?', ':' or non-ASCII bytes links to itself and
 * can never become a scheme, a query or another folder. The result needs
 * no HTML escaping. */
void page_put_url_segment(struct strbuf *p, const char *s);

/* A relative path (segments joined by '/') as a URL. */
void page_put_url_path(struct strbuf *p, const char *path);

cJSON *page_read_json(int dir, const char *rel, const char *shown, struct ap_err *err);

/* S_IFREG or S_IFDIR for dir/rel (never through a symlink), else 0. */
int page_entry_type(int dir, const char *rel);


/* A box where a thumbnail would be, saying why there is none. */
void page_put_placeholder(struct strbuf *p, const char *why);

/* The thumbnail of dir/rel as an <img> inside a link to href (a URL
 * already encoded) or, when the image cannot be read, a placeholder with
 * the reason: never an <img> a browser would show broken. */
void page_put_thumb(struct strbuf *p, int dir, const char *rel, const char *shown,
                      const char *href, const char *alt);

/* v as short plain text into t (escaped later): numbers to 6 significant
 * digits, a list as its first few entries and its length, a record as its
 * first few fields. Depth and counts are capped, so any JSON gives a few
 * hundred bytes at most. */
void page_value_text(struct strbuf *t, const cJSON *v, int depth);

/* A caption and a table of an object's members, or a note when it is not
 * an object. Short entries go two to a row, so a task of fifteen keys does
 * not make a card twice as tall as the rest. */
void page_put_table(struct strbuf *p, const char *caption, const cJSON *o);

#endif
