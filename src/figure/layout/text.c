/* Text for the layout: ink boxes, drawing with the overlap guard, word
 * wrap, the title block and the fitting of axis labels to their rooms.
 *
 * Every text is measured with the font it is drawn with (text/font.h), so
 * a box here is the ink a reader sees; emit_text is the last guard of
 * "nothing clipped, nothing overlaps".
 */
#include "figure/layout/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/font.h"
#include "core/mem.h"

/* Ink box of s at size with its baseline starting at (x, y). */
struct dlist_rect layout_ink_box(struct ctx *c, double size, const char *s, int x, int y,
                              int vertical, int *width)
{
    struct font_run r;
    font_shape(c->o->font, size, s, &r);
    font_run_free(&r);
    if (width)
        *width = r.width;
    if (r.ink_right <= r.ink_left) /* no layout_ink: a zero box at the pen */
        return (struct dlist_rect){x, y, x, y};
    if (!vertical)
        return (struct dlist_rect){x + r.ink_left, y + r.ink_top, x + r.ink_right,
                                y + r.ink_bottom};
    /* Reading upwards: run (u, v) goes to image (x + v, y - u). */
    return (struct dlist_rect){x + r.ink_top, y - r.ink_right, x + r.ink_bottom, y - r.ink_left};
}

/* Draw s with its baseline starting at (bx, by) and record it, unless its
 * ink would leave the image (2 px margin) or overlap a text already drawn:
 * the last guard of "nothing clipped, nothing overlaps", for sizes where
 * even the least figure does not fit. */
int layout_emit_text(struct ctx *c, double size, const char *s, int bx, int by, int vertical,
                     struct rgba color, enum layout_text_role role)
{
    if (!c->dl)
        return 0;
    struct dlist_rect b = layout_ink_box(c, size, s, bx, by, vertical, NULL);
    if (b.x1 <= b.x0)
        return 0;
    int box[4] = {(int)floor(b.x0), (int)floor(b.y0), (int)ceil(b.x1), (int)ceil(b.y1)};
    int fits = box[0] >= 2 && box[1] >= 2 && box[2] <= c->W - 2 && box[3] <= c->H - 2;
    for (size_t i = 0; fits && i < c->rep->texts.n; i++) {
        const int *o = c->rep->texts.v[i].box;
        fits = !(box[0] < o[2] && o[0] < box[2] && box[1] < o[3] && o[1] < box[3]);
    }
    if (!fits) {
        layout_drop(c, "texts that did not fit");
        return 0;
    }
    dlist_text(c->dl, c->o->font, size, s, bx, by, vertical, color);
    struct layout_text t = {mem_strdup(s), role, {box[0], box[1], box[2], box[3]}, c->text_t};
    vec_push(&c->rep->texts, t);
    return 1;
}

/* Draw s with its anchor at (x, y): halign 0 left, 0.5 centre, 1 right; y
 * is the baseline, or the middle of the capitals when vcentre. Returns the
 * ink box. */
struct dlist_rect layout_put_text(struct ctx *c, double size, const char *s, double x, double y,
                               double halign, int vcentre, struct rgba color,
                               enum layout_text_role role)
{
    int w = font_width(c->o->font, size, s);
    int cap = font_cap_height(c->o->font, size);
    int bx = (int)lround(x - halign * w);
    int by = (int)lround(vcentre ? y + cap / 2.0 : y);
    struct dlist_rect b = layout_ink_box(c, size, s, bx, by, 0, NULL);
    layout_emit_text(c, size, s, bx, by, 0, color, role);
    return b;
}

int layout_line_height(struct ctx *c, double size)
{
    int a, d;
    font_metrics(c->o->font, size, &a, &d);
    return a + d;
}

void layout_lines_free(struct lines *l)
{
    for (int i = 0; i < l->n; i++)
        free(l->line[i]);
    memset(l, 0, sizeof *l);
}

/* A byte that stands for a space no line may break at. */
#define KEEP '\x01'

/* Mark the spaces of s that hold a quantity together: after a number
 * ("38.49 m", "0.039 27") and around "=" and "/" ("R = 20.88 m",
 * "A / 2m"), so that a
 * wrapped line never leaves a unit or a value alone at a line's start. */
static void keep_together(char *s)
{
    for (char *p = s; *p; p++) {
        if (*p != ' ' || p == s || p[-1] == ' ' || p[-1] == KEEP || !p[1] || p[1] == ' ')
            continue;
        char *next_end = strchr(p + 1, ' ');
        size_t next_len = next_end ? (size_t)(next_end - p - 1) : strlen(p + 1);
        int after_eq = (p[-1] == '=' || p[-1] == '/') &&
                       (p - s == 1 || p[-2] == ' ' || p[-2] == KEEP);
        int before_eq = (p[1] == '=' || p[1] == '/') && next_len == 1;
        if ((p[-1] >= '0' && p[-1] <= '9') || after_eq || before_eq)
            *p = KEEP;
    }
}

/* Greedy word wrap of s into at most max lines of width <= wmax at size;
 * a break after the title's em dash drops the dash. Returns 1 if it fits. */
static int wrap(struct ctx *c, const char *s, double size, double wmax, int max,
                int by_commas, struct lines *out)
{
    layout_lines_free(out);
    out->size = size;
    if (max >= 1 && font_width(c->o->font, size, s) <= wmax) {
        out->line[out->n++] = mem_strdup(s);
        out->w = font_width(c->o->font, size, s);
        out->h = layout_line_height(c, size);
        return 1;
    }
    const char *dash = strstr(s, "  \xE2\x80\x94  ");
    char *buf = mem_strdup(s);
    char *words[256];
    int nw = 0;
    /* A list of inputs ("u = 20 m/s, θ = 30°, ...") breaks only after its
     * commas, so no "key = value unit" is split; other text at spaces. */
    if (by_commas && !dash) {
        for (char *t = buf; t && *t && nw < 256;) {
            words[nw++] = t;
            char *cm = strstr(t, ", ");
            if (cm) {
                cm[1] = 0;
                t = cm + 2;
            } else {
                t = NULL;
            }
        }
    } else {
        keep_together(buf);
        for (char *t = strtok(buf, " "); t && nw < 256; t = strtok(NULL, " ")) {
            for (char *q = t; *q; q++)
                if (*q == KEEP)
                    *q = ' ';
            words[nw++] = t;
        }
    }
    int fits = 1, i = 0;
    if (dash && font_width(c->o->font, size, s) > wmax) {
        /* "Task N: title" on a line of its own, the inputs after it. */
        out->line[out->n++] = mem_strdup("");
        size_t head = (size_t)(dash - s);
        free(out->line[0]);
        out->line[0] = mem_malloc(head + 1);
        memcpy(out->line[0], s, head);
        out->line[0][head] = 0;
        if (font_width(c->o->font, size, out->line[0]) > wmax)
            fits = 0;
        while (i < nw && strcmp(words[i], "\xE2\x80\x94") != 0)
            i++;
        i++;
    }
    char cur[2048];
    while (i < nw) {
        cur[0] = 0;
        int k = 0;
        while (i < nw) {
            char next[2048];
            snprintf(next, sizeof next, "%s%s%s", cur, *cur ? " " : "", words[i]);
            if (k > 0 && font_width(c->o->font, size, next) > wmax)
                break;
            snprintf(cur, sizeof cur, "%s", next);
            i++;
            k++;
        }
        if (font_width(c->o->font, size, cur) > wmax)
            fits = 0;
        if (out->n == max) {
            fits = 0;
            break;
        }
        out->line[out->n++] = mem_strdup(cur);
    }
    free(buf);
    out->w = 0;
    for (int k = 0; k < out->n; k++) {
        int w = font_width(c->o->font, size, out->line[k]);
        out->w = w > out->w ? w : out->w;
    }
    out->h = out->n * layout_line_height(c, size);
    return fits && out->n > 0;
}

/* Wrap s to wmax in at most max lines at size (never smaller: text is
 * drawn at its role's size or not at all). Returns 1 if it fits;
 * otherwise out holds nothing. */
int layout_fit_text(struct ctx *c, const char *s, double size, double wmax, int max,
                    struct lines *out)
{
    for (int n = 1; n <= max; n++)
        for (int commas = strstr(s, ", ") != NULL; commas >= 0; commas--)
            if (wrap(c, s, size, wmax, n, commas, out))
                return 1;
    layout_lines_free(out);
    return 0;
}

/* s shortened with an ellipsis at its end until it fits wmax in max lines
 * at size (a panel title too long for its cell: it stays, shortened).
 * Returns 1 when it had to be shortened. */
int layout_shorten(struct ctx *c, const char *s, double size, double wmax, int max,
                   struct lines *out)
{
    if (layout_fit_text(c, s, size, wmax, max, out))
        return 0;
    char *buf = mem_malloc(strlen(s) + 4);
    size_t len = strlen(s);
    while (len > 0) {
        do
            len--;
        while (len > 0 && ((unsigned char)s[len] & 0xC0) == 0x80);
        while (len > 0 && s[len - 1] == ' ')
            len--;
        memcpy(buf, s, len);
        memcpy(buf + len, "\xE2\x80\xA6", 4); /* … and the terminator */
        if (layout_fit_text(c, buf, size, wmax, max, out))
            break;
    }
    free(buf);
    return 1;
}

#define TITLE_DASH "  \xE2\x80\x94  "

/* The inputs line of the default title at the base size into c->subtitle:
 * the full one, or the short title's (without g and h = 0 at their
 * defaults) where that takes fewer lines. Returns 0 when neither fits. */
static int inputs_fit(struct ctx *c, const char *full, const char *brief, double wmax)
{
    int ok = layout_fit_text(c, full, c->em, wmax, MAX_LINES, &c->subtitle);
    if (!brief || (ok && c->subtitle.n == 1))
        return ok;
    struct lines b = {0};
    if (!layout_fit_text(c, brief, c->em, wmax, MAX_LINES, &b))
        return ok;
    if (ok && b.n >= c->subtitle.n) {
        layout_lines_free(&b);
        return ok;
    }
    layout_lines_free(&c->subtitle);
    c->subtitle = b;
    return 1;
}

/* The title, and the default title's inputs ("Task N: name  —  u = ...")
 * as a line of their own at the base size; on a line or lines of their
 * own, the inputs drop g and h = 0 at their defaults when that saves a
 * line (the short title; summary.json keeps every input). */
void layout_header_fit(struct ctx *c)
{
    double wmax = c->W - 2 * c->em * EM_PAD;
    c->header_h = 0;
    layout_lines_free(&c->title);
    layout_lines_free(&c->subtitle);
    layout_lines_free(&c->note);
    const char *t = c->o->no_title ? NULL : c->p->title;
    const char *brief = t ? c->p->title_short : NULL;
    const char *dash = t ? strstr(t, TITLE_DASH) : NULL;
    const char *bdash = brief ? strstr(brief, TITLE_DASH) : NULL;
    if (t && c->level < CONCEDE_TITLE) {
        /* The short title on one line, where the full one needs two. */
        if (dash && bdash && font_width(c->o->font, c->fs_title, t) > wmax &&
            font_width(c->o->font, c->fs_title, brief) <= wmax) {
            t = brief;
            dash = NULL;
        }
        char *head = mem_strdup(t);
        if (dash && font_width(c->o->font, c->fs_title, t) > wmax)
            head[dash - t] = 0;
        else
            dash = NULL;
        if (!layout_fit_text(c, head, c->fs_title, wmax, MAX_LINES, &c->title))
            layout_drop(c, "the title");
        else
            c->header_h += c->title.h;
        free(head);
        if (dash && c->level < CONCEDE_TITLE_INPUTS) {
            if (inputs_fit(c, dash + strlen(TITLE_DASH),
                           bdash ? bdash + strlen(TITLE_DASH) : NULL, wmax))
                c->header_h += c->subtitle.h + c->em * 0.1;
            else
                layout_drop(c, "the title's inputs");
        } else if (dash) {
            layout_drop(c, "the title's inputs");
        }
        if (c->title.n)
            c->header_h += c->em * EM_TITLE_GAP;
    } else if (t) {
        layout_drop(c, "the title");
    }
    if (c->p->note) {
        if (!layout_fit_text(c, c->p->note, c->fs_note, wmax, MAX_LINES, &c->note))
            layout_drop(c, "the note");
        else
            c->header_h += c->note.h + c->em * EM_TITLE_GAP;
    }
}

/* Fit an axis label to `room` px at its size (never smaller): first by
 * dropping leading words of its name ("Horizontal distance x (m)" ->
 * "Distance x (m)"; the symbol and unit stay), then by the symbol and unit
 * alone, "x (×10⁶ m)" (or the last word, "Distance (m)"), then by an
 * ellipsis inside the name, so that the unit and the ticks' scale stay;
 * then by the unit alone; then by an ellipsis. */
void layout_fit_label(struct ctx *c, char *label, double room)
{
    double size = c->fs_label;
    const char *unit = strrchr(label, '(');
    for (;;) {
        if (font_width(c->o->font, size, label) <= room)
            return;
        const char *sp = strchr(label, ' ');
        /* Keep at least "symbol (unit)": two words before the unit. */
        if (!sp || !unit || sp + 1 >= unit || !strchr(sp + 1, ' ') ||
            strchr(sp + 1, ' ') + 1 >= unit)
            break;
        memmove(label, sp + 1, strlen(sp + 1) + 1);
        if (*label >= 'a' && *label <= 'z')
            *label = (char)(*label - 'a' + 'A');
        unit = strrchr(label, '(');
    }
    unit = strrchr(label, '(');
    if (unit && unit > label && font_width(c->o->font, size, label) > room) {
        /* The last word before the unit is the symbol. */
        size_t end = (size_t)(unit - label);
        while (end > 0 && label[end - 1] == ' ')
            end--;
        size_t start = end;
        while (start > 0 && label[start - 1] != ' ')
            start--;
        if (start > 0 && end > start) {
            char sym[600];
            snprintf(sym, sizeof sym, "%.*s %s", (int)(end - start), label + start, unit);
            /* A word rather than a symbol ("Downrange distance" ends in
             * one) starts the label now: capitalised. */
            if (end - start > 4 && sym[0] >= 'a' && sym[0] <= 'z')
                sym[0] = (char)(sym[0] - 'a' + 'A');
            snprintf(label, 600, "%s", sym);
            unit = strrchr(label, '(');
        }
    }
    if (unit && unit > label && font_width(c->o->font, size, label) > room) {
        char tail[300];
        snprintf(tail, sizeof tail, "%s", unit);
        size_t name = (size_t)(unit - label);
        while (name > 0 && label[name - 1] == ' ')
            name--;
        for (;;) {
            snprintf(label + name, 600 - name, "\xE2\x80\xA6 %s", tail);
            if (name == 0 || font_width(c->o->font, size, label) <= room)
                break;
            do
                name--;
            while (name > 0 && ((unsigned char)label[name] & 0xC0) == 0x80);
            while (name > 0 && label[name - 1] == ' ')
                name--;
        }
        if (font_width(c->o->font, size, label) > room)
            snprintf(label, 600, "%s", tail);
        c->labels_cut = 1;
    }
    /* The unit and the ticks' scale stay whole, room or not: the numbers
     * mean nothing without them (the guard of emit_text still keeps them
     * off other text). */
    if (unit)
        return;
    size_t len = strlen(label);
    if (font_width(c->o->font, size, label) > room)
        c->labels_cut = 1;
    while (len > 0 && font_width(c->o->font, size, label) > room) {
        do
            len--;
        while (len > 0 && ((unsigned char)label[len] & 0xC0) == 0x80);
        snprintf(label + len, 600 - len, "\xE2\x80\xA6");
    }
}
