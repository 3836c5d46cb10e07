/* The grid of panels: columns and rows, each column and row with the
 * gutters its panels need so that axes line up, the data rectangles, and
 * the grid whose rectangles suit the figure's aspect best.
 */
#include "figure/layout/internal.h"
#include "core/mem.h"

#include <float.h>
#include <stdlib.h>

/* The passes of layout_arrange: three, and more while the gutters change
 * (an axis that ends past its data at one width and at a tick at another);
 * from the fourth on gutters only grow, so that they settle. */
#define ARRANGE_PASSES 3
#define ARRANGE_PASSES_MAX 8

/* The gutters of the last pass, to compare the next one's with; 1 when
 * they are the same (the rectangles and ticks are then those of the last
 * pass). From pass ARRANGE_PASSES on, each is at least its last value. */
static int gutters_settled(struct ctx *c, double *last, int pass)
{
    int n = c->cols + c->rows, same = pass > 0;
    for (int k = 0; k < 2 * n; k++) {
        double *g = k < c->cols ? &c->colL[k] : k < 2 * c->cols ? &c->colR[k - c->cols]
                  : k < 2 * c->cols + c->rows ? &c->rowT[k - 2 * c->cols]
                  : &c->rowB[k - 2 * c->cols - c->rows];
        if (pass >= ARRANGE_PASSES)
            *g = fmax(*g, last[k]);
        same &= fabs(*g - last[k]) < 0.5;
        last[k] = *g;
    }
    return same;
}

/* Lay the panels out in `cols` columns: gutters, rectangles and ticks, in
 * passes until they agree (ticks depend on the rectangles, gutters on the
 * tick labels). Returns a score (higher is better), or -1 when a rectangle
 * is too small. */
double layout_arrange(struct ctx *c, int cols)
{
    int ncell = c->np + c->use_info;
    c->cols = clampi(cols, 1, ncell);
    c->rows = (ncell + c->cols - 1) / c->cols;
    c->info_cell = c->use_info ? c->np : -1;
    for (int i = 0; i < c->np; i++) {
        c->ps[i].row = i / c->cols;
        c->ps[i].col = i % c->cols;
    }
    layout_share_labels(c);
    double pad = c->em * EM_PAD, gx = c->em * EM_GAP_X, gy = c->em * EM_GAP_Y;
    c->labels_cut = 0;
    double *last = mem_calloc((size_t)(2 * (c->cols + c->rows)), sizeof *last);
    for (int pass = 0; pass < ARRANGE_PASSES_MAX; pass++) {
        c->titles_dropped = c->titles_shortened = 0;
        for (int k = 0; k < c->cols; k++)
            c->colL[k] = c->colR[k] = 0;
        for (int r = 0; r < c->rows; r++)
            c->rowT[r] = c->rowB[r] = 0;
        double cellw = (c->W - 2 * pad - (c->cols - 1) * gx) / c->cols;
        for (int i = 0; i < c->np; i++) {
            struct pstate *s = &c->ps[i];
            const struct plot_panel *pn = &c->p->panels.v[i];
            /* Titles wrap to the cell: estimated at first, then measured. */
            double tw = cellw;
            if (pass > 0) {
                struct dlist_rect cr = layout_cell_rect(c, s->row, s->col);
                tw = cr.x1 - cr.x0;
            }
            layout_lines_free(&s->title);
            if (pn->title && c->level >= CONCEDE_PANEL_TITLES)
                c->titles_dropped = 1;
            else if (pn->title && !layout_fit_text(c, pn->title, c->fs_ptitle, tw, MAX_LINES,
                                                   &s->title))
                c->titles_shortened |= pass >= ARRANGE_PASSES - 1 &&
                                       layout_shorten(c, pn->title, c->fs_ptitle, tw, MAX_LINES,
                                                      &s->title);
            layout_panel_gutters(c, i);
            c->colL[s->col] = fmax(c->colL[s->col], s->gl);
            c->colR[s->col] = fmax(c->colR[s->col], s->gr);
            c->rowT[s->row] = fmax(c->rowT[s->row], s->gt);
            c->rowB[s->row] = fmax(c->rowB[s->row], s->gb);
        }
        if (gutters_settled(c, last, pass) && pass >= ARRANGE_PASSES - 1)
            break;
        double sw = 0, sh = 0;
        for (int k = 0; k < c->cols; k++)
            sw += c->colL[k] + c->colR[k];
        for (int r = 0; r < c->rows; r++)
            sh += c->rowT[r] + c->rowB[r];
        c->dw = (c->W - 2 * pad - sw - (c->cols - 1) * gx) / c->cols;
        c->footer_h = 0;
        for (int i = 0; i < c->np; i++)
            if (c->ps[i].leg.where == LEG_BELOW)
                c->footer_h += c->ps[i].leg.h + c->em * 0.5;
        c->dh = (c->H - 2 * pad - c->header_h - c->footer_h - sh - (c->rows - 1) * gy) /
                c->rows;
        double dw = fmax(c->dw, 8), dh = fmax(c->dh, 8);
        for (int i = 0; i < c->np; i++) {
            struct pstate *s = &c->ps[i];
            struct layout_panel *f = &c->fp[i];
            double x = pad, y = pad + c->header_h;
            for (int k = 0; k < s->col; k++)
                x += c->colL[k] + dw + c->colR[k] + gx;
            for (int r = 0; r < s->row; r++)
                y += c->rowT[r] + dh + c->rowB[r] + gy;
            f->left = (int)lround(x + c->colL[s->col]);
            f->right = (int)lround(x + c->colL[s->col] + dw);
            f->top = (int)lround(y + c->rowT[s->row]);
            f->bottom = (int)lround(y + c->rowT[s->row] + dh);
            layout_fit_ticks(c, s, 0, f->right - f->left);
            layout_fit_ticks(c, s, 1, f->bottom - f->top);
        }
    }
    free(last);
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        struct layout_panel *f = &c->fp[i];
        f->x0 = s->x0;
        f->x1 = s->x1;
        f->y0 = s->y0;
        f->y1 = s->y1;
        if (c->p->panels.v[i].equal)
            layout_equal_aspect(f);
        layout_axis_label(&s->tx, s->xsrc, s->x_scale_only, s->xlabel, sizeof s->xlabel);
        layout_axis_label(&s->ty, s->ysrc, s->y_scale_only, s->ylabel, sizeof s->ylabel);
        struct dlist_rect xr, yr;
        layout_label_rooms(c, i, &xr, &yr);
        layout_fit_label(c, s->xlabel, xr.x1 - xr.x0);
        layout_fit_label(c, s->ylabel, yr.y1 - yr.y0);
    }
    if (c->dw < c->em * EM_MIN_W || c->dh < c->em * EM_MIN_H)
        return fmin(c->dw / (c->em * EM_MIN_W), c->dh / (c->em * EM_MIN_H)) - 1e9;
    /* The largest 3:2 rectangle each data rectangle holds; the grid is as
     * good as its worst panel. */
    return fmin(c->dw, 1.5 * c->dh) * fmin(c->dw / 1.5, c->dh);
}

/* The rectangle of grid cell (row, col) including its gutters. */
struct dlist_rect layout_cell_rect(const struct ctx *c, int row, int col)
{
    double pad = c->em * EM_PAD, gx = c->em * EM_GAP_X, gy = c->em * EM_GAP_Y;
    double dw = fmax(c->dw, 8), dh = fmax(c->dh, 8);
    double x = pad, y = pad + c->header_h;
    for (int k = 0; k < col; k++)
        x += c->colL[k] + dw + c->colR[k] + gx;
    for (int r = 0; r < row; r++)
        y += c->rowT[r] + dh + c->rowB[r] + gy;
    return (struct dlist_rect){x, y, x + c->colL[col] + dw + c->colR[col],
                            y + c->rowT[row] + dh + c->rowB[row]};
}

/* The grid with the best score for the figure's aspect. */
int layout_choose_cols(struct ctx *c, double *score)
{
    int ncell = c->np + c->use_info;
    if (ncell <= 1) {
        *score = layout_arrange(c, 1);
        return 1;
    }
    int best = ncell;
    double bs = -DBL_MAX;
    for (int cols = 1; cols <= ncell; cols++) {
        int rows = (ncell + cols - 1) / cols;
        if (rows * cols - ncell >= cols || (cols > 1 && (ncell + cols - 2) / (cols - 1) == rows))
            continue; /* an empty row, or the same rows with fewer columns */
        double s = layout_arrange(c, cols);
        /* A grid whose free cell cannot hold the Results box counts half:
         * the plan would have to give the box up. */
        if (c->use_info && s > 0) {
            layout_fit_info(c);
            s *= c->info_ok ? 1 : 0.5;
            layout_info_clear(c);
            c->info_ok = 0;
        }
        if (s > bs) {
            bs = s;
            best = cols;
        }
    }
    *score = bs;
    return best;
}

int layout_plots_fit(const struct ctx *c)
{
    return c->dw >= c->em * EM_MIN_W && c->dh >= c->em * EM_MIN_H;
}
