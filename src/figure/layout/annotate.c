/* Annotations beside marked points, with leaders where they had to move
 * away, and the Results box in a free cell of the grid.
 */
#include "figure/layout/internal.h"

#include <float.h>
#include <stdlib.h>

#include "text/font.h"
#include "core/mem.h"

/* Whether a marked point lies inside its panel's axis ranges (a user's
 * xlim or ylim can leave it out). */
int layout_point_shown(const struct layout_panel *f, const struct plot_point *pp)
{
    return pp->x >= fmin(f->x0, f->x1) && pp->x <= fmax(f->x0, f->x1) &&
           pp->y >= fmin(f->y0, f->y1) && pp->y <= fmax(f->y0, f->y1);
}

/* Whether the segment a-b passes through r (Liang-Barsky clipping). */
static int segment_hits(struct dlist_rect r, struct dlist_point a, struct dlist_point b)
{
    double t0 = 0, t1 = 1, d[2] = {b.x - a.x, b.y - a.y};
    const double lo[2] = {r.x0 - a.x, r.y0 - a.y}, hi[2] = {r.x1 - a.x, r.y1 - a.y};
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0) {
            if (lo[k] > 0 || hi[k] < 0)
                return 0;
            continue;
        }
        double ta = lo[k] / d[k], tb = hi[k] / d[k];
        t0 = fmax(t0, fmin(ta, tb));
        t1 = fmin(t1, fmax(ta, tb));
    }
    return t0 < t1;
}

/* The leader a label at b would need from q (its marker's centre) to the
 * box's nearest point: whether it crosses a legend or another label. */
static int leader_blocked(const struct ctx *c, struct dlist_point q, struct dlist_rect b)
{
    struct dlist_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    for (size_t k = 0; k < c->taken.n; k++)
        if (segment_hits(c->taken.v[k], q, n))
            return 1;
    return 0;
}

/* Distance from q to the nearest point of r. */
static double rect_dist(struct dlist_rect r, struct dlist_point q)
{
    return hypot(fmax(fmax(r.x0 - q.x, q.x - r.x1), 0), fmax(fmax(r.y0 - q.y, q.y - r.y1), 0));
}

/* Whether a label of point pp at b would read as another point's: beside
 * it (no leader) but nearer another marked point of its panel than its
 * own, or (far, with a leader, which says whose it is) with a leader that
 * passes over another marker. */
static int label_ambiguous(const struct ctx *c, const struct plot_point *pp, struct dlist_rect b,
                           int far)
{
    const struct layout_panel *f = &c->fp[pp->panel];
    struct dlist_point q = layout_map(f, pp->x, pp->y);
    struct dlist_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    double own = rect_dist(b, q);
    for (size_t k = 0; k < c->p->points.n; k++) {
        const struct plot_point *o = &c->p->points.v[k];
        if (o == pp || o->panel != pp->panel || !layout_point_shown(f, o))
            continue;
        struct dlist_point qo = layout_map(f, o->x, o->y);
        /* Points under one another's markers read as one place. */
        if (hypot(qo.x - q.x, qo.y - q.y) <= layout_marker_px(c, &pp->style) + layout_marker_px(c, &o->style))
            continue;
        if (!far && rect_dist(b, qo) <= own)
            return 1;
        double r = layout_marker_px(c, &o->style) + c->em * 0.15;
        struct dlist_rect around = {qo.x - r, qo.y - r, qo.x + r, qo.y + r};
        if (far && segment_hits(around, q, n))
            return 1;
    }
    return 0;
}

/* The leaders placed so far, as thin boxes along them, so that a later
 * label does not sit on one. */
static void take_leader(struct ctx *c, struct dlist_point q, struct dlist_rect b)
{
    struct dlist_point n = {clampd(q.x, b.x0, b.x1), clampd(q.y, b.y0, b.y1)};
    double len = hypot(n.x - q.x, n.y - q.y), w = fmax(c->em * 0.15, len / 4096);
    int steps = (int)ceil(len / w);
    for (int i = 0; i <= steps; i++) {
        double t = steps ? (double)i / steps : 0;
        double x = q.x + (n.x - q.x) * t, y = q.y + (n.y - q.y) * t;
        vec_push(&c->taken, ((struct dlist_rect){x - w / 2, y - w / 2, x + w / 2, y + w / 2}));
    }
}

/* The first and last grid offsets (in steps, within +-reach) at or after,
 * and at or before, a distance d in pixels. */
static int offset_from(double d, double step, int reach)
{
    double k = ceil(d / step);
    return k > -reach ? (k < reach ? (int)k : reach + 1) : -reach;
}

static int offset_to(double d, double step, int reach)
{
    double k = floor(d / step);
    return k < reach ? (k > -reach ? (int)k : -reach - 1) : reach;
}

/* The annotation of point k: the nearest free place around it, inside the
 * frame, covering no curve, marker, legend, other annotation or leader, and
 * with a leader (when it sits away from its point) that crosses no legend
 * or other annotation. */
static int place_annotation(struct ctx *c, const struct plot_point *pp, int allow_far,
                            struct dlist_rect *out, int *far)
{
    const struct layout_panel *f = &c->fp[pp->panel];
    struct dlist_point q = layout_map(f, pp->x, pp->y);
    int w;
    struct dlist_rect ib = layout_ink_box(c, c->fs_annot, pp->annotation, 0, 0, 0, &w);
    double bw = ib.x1 - ib.x0, bh = ib.y1 - ib.y0;
    double r = layout_marker_px(c, &pp->style);
    /* Candidate boxes on a grid of offsets around the point, nearest first:
     * the box is feasible when it lies inside the frame and covers nothing.
     * The grid reaches 12 ems each way; where nothing is free that near, a
     * coarser one reaches across the whole plot (a label with a leader). */
    const double steps[2] = {c->em * 0.25, fmax(f->right - f->left, f->bottom - f->top) / 48};
    const int reach = 48;
    double best_d = DBL_MAX;
    struct dlist_rect best = {0, 0, 0, 0};
    for (int pass = 0; pass < (allow_far ? 2 : 1) && best_d == DBL_MAX; pass++) {
        double step = steps[pass];
        if (pass == 1 && !(step > steps[0]))
            break; /* the first grid covered the plot already */
        /* Only the offsets whose box can lie inside the frame (a pixel
         * wider each way than the inside test below, which is exact): in
         * a small plot most of the grid is outside, and each candidate
         * inside costs an occupancy query. */
        const double in = c->em * 0.2;
        int i0 = offset_from(f->left + in + bw / 2 - 1 - q.x, step, reach);
        int i1 = offset_to(f->right - in - bw / 2 + 1 - q.x, step, reach);
        int j0 = offset_from(f->top + in + bh / 2 - 1 - q.y, step, reach);
        int j1 = offset_to(f->bottom - in - bh / 2 + 1 - q.y, step, reach);
        for (int j = j0; j <= j1; j++)
            for (int i = i0; i <= i1; i++) {
                double cx = q.x + i * step, cy = q.y + j * step;
                struct dlist_rect b = {round(cx - bw / 2), round(cy - bh / 2), 0, 0};
                b.x1 = b.x0 + bw;
                b.y1 = b.y0 + bh;
                double dx = fmax(fmax(b.x0 - q.x, q.x - b.x1), 0);
                double dy = fmax(fmax(b.y0 - q.y, q.y - b.y1), 0);
                double d = hypot(dx, dy);
                /* Above and to the right read first, as a label usually sits. */
                double score = d + (cy > q.y ? 0.3 * c->em : 0) + (cx < q.x ? 0.15 * c->em : 0);
                if (d < r + c->em * 0.2 || score >= best_d)
                    continue;
                if (!layout_rect_inside(b, f, c->em * 0.2) || layout_box_cost(c, pp->panel, b) > 0)
                    continue;
                int far_here = d > r + c->em * 0.9;
                if ((far_here && (!allow_far || leader_blocked(c, q, b))) ||
                    label_ambiguous(c, pp, b, far_here))
                    continue;
                best_d = score;
                best = b;
            }
    }
    if (best_d == DBL_MAX)
        return 0;
    *out = best;
    double dx = fmax(fmax(best.x0 - q.x, q.x - best.x1), 0);
    double dy = fmax(fmax(best.y0 - q.y, q.y - best.y1), 0);
    *far = hypot(dx, dy) > r + c->em * 0.9;
    return 1;
}

/* Every label that fits beside its point first, then, for those left,
 * places away from it with a leader: a label that could sit by its point
 * is not pushed away by another's leader. */
void layout_place_annotations(struct ctx *c)
{
    c->ann_box.n = c->ann_ok.n = 0;
    for (size_t k = 0; k < c->p->points.n; k++) {
        struct dlist_rect none = {0, 0, 0, 0};
        vec_push(&c->ann_box, none);
        vec_push(&c->ann_ok, 0);
    }
    int dropped = 0;
    for (int allow_far = 0; allow_far < 2; allow_far++)
        for (size_t k = 0; k < c->p->points.n; k++) {
            const struct plot_point *pp = &c->p->points.v[k];
            if (c->ann_ok.v[k] || !pp->annotation || !layout_point_shown(&c->fp[pp->panel], pp))
                continue;
            struct dlist_rect b = {0, 0, 0, 0};
            int far = 0;
            if (!place_annotation(c, pp, allow_far, &b, &far)) {
                dropped |= allow_far;
                continue;
            }
            vec_push(&c->taken, b);
            if (far)
                take_leader(c, layout_map(&c->fp[pp->panel], pp->x, pp->y), b);
            c->ann_box.v[k] = b;
            c->ann_ok.v[k] = 1 + far;
        }
    if (dropped)
        layout_drop(c, "annotations");
}

/* Where the info box's lines start: a little into its cell's left gutter. */
double layout_info_left(const struct ctx *c)
{
    struct dlist_rect cell = layout_cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double x0 = cell.x0 + c->colL[c->info_cell % c->cols] * 0.25;
    return x0 + 1 > cell.x1 ? cell.x0 : x0;
}

static double info_height_at(struct ctx *c, double size, size_t nlines)
{
    double head = size * EM_LABEL;
    return layout_line_height(c, head) * 1.3 + nlines * layout_line_height(c, size) * INFO_LEADING;
}

void layout_info_clear(struct ctx *c)
{
    for (size_t i = 0; i < c->info_lines.n; i++)
        free(c->info_lines.v[i]);
    c->info_lines.n = 0;
}

double layout_info_height(struct ctx *c)
{
    return c->info_ok ? info_height_at(c, c->fs_legend, c->info_lines.n) : 0;
}

/* The Results box in its cell, at the legend's size (its heading at the
 * axis labels'): each line as it is, or wrapped onto two; info_ok 0 when
 * the cell cannot hold it. */
void layout_fit_info(struct ctx *c)
{
    c->info_ok = 0;
    layout_info_clear(c);
    if (!c->p->info.n || c->info_cell < 0)
        return;
    struct dlist_rect cell = layout_cell_rect(c, c->info_cell / c->cols, c->info_cell % c->cols);
    double cw = cell.x1 - layout_info_left(c), ch = cell.y1 - cell.y0, size = c->fs_legend;
    int ok = font_width(c->o->font, size * EM_LABEL, "Results") <= cw;
    for (size_t i = 0; ok && i < c->p->info.n; i++) {
        struct lines l = {0};
        ok = layout_fit_text(c, c->p->info.v[i], size, cw, MAX_LINES, &l);
        for (int k = 0; k < l.n; k++)
            vec_push(&c->info_lines, mem_strdup(l.line[k]));
        layout_lines_free(&l);
    }
    if (ok && info_height_at(c, size, c->info_lines.n) <= ch) {
        c->info_ok = 1;
        return;
    }
    layout_info_clear(c);
}
