/* Axes: data ranges with their headroom, ticks fitted to the measured
 * labels, the gutters a panel needs around its data rectangle, colour
 * bars, and which panels show their axis labels.
 */
#include "figure/layout/internal.h"

#include <string.h>

#include "text/font.h"

void layout_data_bounds(const struct plot *p, int panel, double b[4])
{
    plot_bounds(p, panel, b);
    const struct plot_panel *pn = &p->panels.v[panel];
    for (int a = 0; a < 4; a += 2)
        if (b[a] > b[a + 1]) { /* no data at all */
            b[a] = 0;
            b[a + 1] = 1;
        }
    /* Headroom of 3% above and below the data, except at 0: the ground and
     * the launch line are physical limits, and an axis reads best from
     * there; none on an exact axis. The x axis gets its margin when its
     * ticks are fitted (tight_axis). */
    double r = b[3] - b[2];
    if (r > 0 && !pn->exact_y) {
        if (b[2] != 0)
            b[2] -= 0.03 * r;
        if (b[3] != 0)
            b[3] += 0.03 * r;
    }
}

/* The widest tick label of t, px, and the labels' cap height. */
int layout_max_label_width(struct ctx *c, const struct ticks *t, int every)
{
    int w = 0;
    char buf[96];
    for (int i = 0; i < t->n; i += every) {
        ticks_label(t, i, buf, sizeof buf);
        int tw = font_width(c->o->font, c->fs_tick, buf);
        w = tw > w ? tw : w;
    }
    return w;
}

static void axis_ticks(int fixed, int exact, int degrees, const double *lim, double lo,
                       double hi, int m, struct ticks *t)
{
    if (fixed)
        ticks_within(lim[0], lim[1], m, t);
    else if (!exact || ticks_exact(lo, hi, m, degrees, t))
        ticks_extended(lo, hi, m, t);
}

/* An axis ends past the data by a margin (x: 5%, as matplotlib's; y: the data's
 * headroom; at least half an em, for a marker at the end; none at 0, where the
 * ground, a launch or a clock starts) rather than at the next nice tick,
 * when that tick would leave more than 5% of the axis empty (0..2500 for a
 * range of 2020 m): the ticks then lie inside, as matplotlib's margins put
 * them, and the data keep the room. Kept only with at least three ticks,
 * every one labelled. */
static void tight_axis(struct ctx *c, struct pstate *s, int axis, double len, double *a0,
                       double *a1)
{
    double lo = s->b[2 * axis], hi = s->b[2 * axis + 1], span = hi - lo;
    if (!(span > 0) || !(len > c->em * 4))
        return;
    double k = fmax(axis ? 0 : 0.05, 0.5 * c->em / len) * span;
    double e0 = lo == 0 ? lo : lo - k, e1 = hi == 0 ? hi : hi + k;
    if (*a1 - *a0 <= 1.05 * (e1 - e0))
        return;
    int m = clampi((int)floor(len / (c->em * (axis ? 3.2 : 5.5))) + 1, 3, 9);
    for (; m >= 3; m--) {
        struct ticks t;
        ticks_within(e0, e1, m, &t);
        double spacing = t.n > 1 ? len * t.step / (e1 - e0) : len;
        double need = axis ? c->cap_tick + 0.35 * c->em
                           : layout_max_label_width(c, &t, 1) + 0.7 * c->em;
        if (t.n >= 3 && t.n <= m + 1 && spacing >= need) {
            *(axis ? &s->ty : &s->tx) = t;
            *(axis ? &s->every_y : &s->every_x) = 1;
            *a0 = e0;
            *a1 = e1;
            return;
        }
    }
}

/* Ticks for a data rectangle of len px: the most that fit the measured
 * labels (x: widths side by side, y: cap heights), from a density of one
 * tick per 5.5 ems (x) or 3.2 ems (y) and at most 9, about what matplotlib
 * shows. */
void layout_fit_ticks(struct ctx *c, struct pstate *s, int axis, double len)
{
    int fixed = axis ? s->fixed_y : s->fixed_x;
    const struct plot_panel *pn = &c->p->panels.v[s - c->ps];
    int exact = (axis ? pn->exact_y : pn->exact_x) && !fixed;
    const double *lim = axis ? s->lim + 2 : s->lim;
    double lo = axis ? s->b[2] : s->b[0], hi = axis ? s->b[3] : s->b[1];
    struct ticks *t = axis ? &s->ty : &s->tx;
    int *every = axis ? &s->every_y : &s->every_x;
    /* Three ticks at least: an axis with two labels says little. */
    int m = clampi((int)floor(len / (c->em * (axis ? 3.2 : 5.5))) + 1, 3, 9), m_max = m;
    double need = 0;
    for (; m >= 3; m--) {
        axis_ticks(fixed, exact, pn->degrees, lim, lo, hi, m, t);
        double span = fixed ? lim[1] - lim[0] : t->hi - t->lo;
        double spacing = t->n > 1 ? len * t->step / span : len;
        need = axis ? c->cap_tick + 0.35 * c->em : layout_max_label_width(c, t, 1) + 0.7 * c->em;
        if ((spacing >= need && t->n <= m + 2) || m == 3) {
            *every = spacing >= need ? 1 : (int)ceil(need / fmax(spacing, 1e-9));
            break;
        }
    }
    if (!fixed && !exact) {
        /* On a short axis Wilkinson's search can jump from too many ticks
         * to two, or to a range far wider than the data (0..2000 for data
         * to 1181): the finest plain step (1, 2, 2.5 or 5 x 10^z) whose
         * labels fit wins when it spans at least 10% less. */
        static const double q[] = {1, 2, 2.5, 5};
        double span = hi - lo, z = floor(log10(span > 0 ? span / 12 : 1));
        for (int k = 0; k < 12; k++) {
            double step = q[k % 4] * pow(10, z + k / 4);
            if (span / step > 12)
                continue; /* too many ticks: do not even format them */
            struct ticks cand;
            ticks_step(lo, hi, step, &cand);
            if (cand.n < 3)
                break;
            double spacing = len * cand.step / (cand.hi - cand.lo);
            double nd = axis ? c->cap_tick + 0.35 * c->em
                             : layout_max_label_width(c, &cand, 1) + 0.7 * c->em;
            if (spacing >= nd && cand.n <= m_max + 2) {
                if (t->n < 3 || *every > 1 || cand.hi - cand.lo < 0.9 * (t->hi - t->lo)) {
                    *t = cand;
                    *every = 1;
                }
                break;
            }
        }
    }
    if (t->n < 3 && !fixed && !exact) {
        /* Still two ticks (a short axis): the coarsest plain step that
         * gives three, labels thinned where they do not fit (and the plan
         * says so). */
        static const double q[] = {5, 2.5, 2, 1};
        double span = hi - lo, z = floor(log10(span > 0 ? span : 1));
        for (int k = 0; k < 8 && t->n < 3; k++) {
            struct ticks cand;
            ticks_step(lo, hi, q[k % 4] * pow(10, z - k / 4), &cand);
            if (cand.n >= 3) {
                *t = cand;
                double spacing = len * t->step / (t->hi - t->lo);
                double nd = axis ? c->cap_tick + 0.35 * c->em
                                 : layout_max_label_width(c, t, 1) + 0.7 * c->em;
                *every = spacing >= nd ? 1 : (int)ceil(nd / fmax(spacing, 1e-9));
            }
        }
    }
    if (*every > t->n)
        *every = t->n;
    double a0 = fixed ? lim[0] : t->lo, a1 = fixed ? lim[1] : t->hi;
    if (!fixed && !exact && !pn->degrees)
        tight_axis(c, s, axis, len, &a0, &a1);
    if (axis) {
        s->y0 = a0;
        s->y1 = a1;
    } else {
        s->x0 = a0;
        s->x1 = a1;
    }
}

int layout_tick_labelled(const struct ticks *t, int every, int i)
{
    (void)t;
    return i % every == 0;
}

static int panel_line_height(struct ctx *c)
{
    return layout_line_height(c, c->fs_label);
}

/* Ticks of a colour bar len px tall. */
void layout_colorbar_ticks(struct ctx *c, double len, struct ticks *t)
{
    const struct plot_colorbar *b = &c->p->colorbar;
    int m = clampi((int)floor(len / (c->em * 3.2)) + 1, 2, 6);
    ticks_within(b->lo, b->hi, m, t);
}

int layout_has_colorbar(const struct ctx *c, int i)
{
    const struct plot_colorbar *b = &c->p->colorbar;
    return b->label && b->panel == i && b->hi > b->lo;
}

/* The room a colour bar takes right of panel i's data: a gap, the bar,
 * ticks and their widest labels (of any count it may get), its label. */
static double colorbar_room(struct ctx *c, int i)
{
    if (!layout_has_colorbar(c, i))
        return 0;
    double w = 0;
    for (int m = 2; m <= 6; m++) {
        struct ticks t;
        ticks_within(c->p->colorbar.lo, c->p->colorbar.hi, m, &t);
        w = fmax(w, layout_max_label_width(c, &t, 1));
    }
    return c->em * (0.9 + 0.9 + EM_TICK_LEN + EM_TICK_PAD + EM_LABEL_PAD) + w +
           panel_line_height(c);
}

/* The gutters panel i needs around its data rectangle. */
void layout_panel_gutters(struct ctx *c, int i)
{
    struct pstate *s = &c->ps[i];
    if (c->p->panels.v[i].bare) {
        /* No ticks or labels: room for the title only. */
        s->gl = s->gr = s->gb = 2;
        s->gt = s->title.n ? s->title.h + c->em * 0.35 : 2;
        s->gr_base = s->gr;
        s->gb_base = s->gb;
        if (s->leg.where == LEG_RIGHT)
            s->gr += c->em * 0.6 + s->leg.w;
        return;
    }
    double ticks = c->em * (EM_TICK_LEN + EM_TICK_PAD);
    char buf[96];
    s->gl = ticks + layout_max_label_width(c, &s->ty, s->every_y);
    if (s->show_ylabel)
        s->gl += c->em * EM_LABEL_PAD + panel_line_height(c);
    /* The first and last x labels hang half out of the rectangle, less
     * how far inside its ends they are (at the rectangle's last width). */
    const struct layout_panel *f = &c->fp[i];
    double fw = f->right - f->left, xspan = s->x1 - s->x0;
    double in0 = 0, in1 = 0;
    if (fw > 0 && xspan > 0) {
        in0 = fmax(0, (ticks_value(&s->tx, 0) - s->x0) / xspan * fw);
        in1 = fmax(0, (s->x1 - ticks_value(&s->tx, s->tx.n - 1)) / xspan * fw);
    }
    ticks_label(&s->tx, 0, buf, sizeof buf);
    double half0 = fmax(0, font_width(c->o->font, c->fs_tick, buf) / 2.0 - in0);
    ticks_label(&s->tx, s->tx.n - 1, buf, sizeof buf);
    double half1 = fmax(0, font_width(c->o->font, c->fs_tick, buf) / 2.0 - in1);
    int last_labelled = layout_tick_labelled(&s->tx, s->every_x, s->tx.n - 1);
    s->gl = fmax(s->gl, half0 + 1);
    s->gb = ticks + c->cap_tick + 0.25 * c->em;
    if (s->show_xlabel)
        s->gb += c->em * EM_LABEL_PAD + panel_line_height(c);
    s->gr = fmax(last_labelled ? half1 : 0, 1) + 1;
    /* The top y label hangs half its cap height above, less how far
     * below the top it is. */
    double fh = f->bottom - f->top, yspan = s->y1 - s->y0, in_top = 0;
    if (fh > 0 && yspan > 0)
        in_top = fmax(0, (s->y1 - ticks_value(&s->ty, s->ty.n - 1)) / yspan * fh);
    s->gt = fmax(0, c->cap_tick * 0.5 - in_top) + 2;
    /* Under the title, the top label may reach 0.3 em into the title's
     * gap: its ink keeps 0.15 em and the line's descent from the title's. */
    if (s->row == 0 && c->header_h > 0)
        s->gt = fmax(2, s->gt - 0.3 * c->em);
    if (s->title.n)
        s->gt = fmax(s->gt, s->title.h + c->em * 0.35);
    s->cb_x = s->gr + c->em * 0.9;
    s->gr += colorbar_room(c, i);
    s->gr_base = s->gr;
    s->gb_base = s->gb;
    if (s->leg.where == LEG_RIGHT)
        s->gr += c->em * 0.6 + s->leg.w;
}

/* Whether an axis's tick labels will carry an offset or a power of ten
 * (which only its label shows), judged from its range before the ticks are
 * fitted. */
static int axis_scaled(const struct pstate *s, int axis)
{
    const double *r = axis ? ((s->fixed_y ? s->lim : s->b) + 2) : (s->fixed_x ? s->lim : s->b);
    struct ticks t;
    if ((axis ? s->fixed_y : s->fixed_x))
        ticks_within(r[0], r[1], 5, &t);
    else
        ticks_extended(r[0], r[1], 5, &t);
    return t.offset != 0 || t.exp10 != 0;
}

/* Which panels show their axis labels: a label is shared with the panel
 * below (x) or to the left (y) when both have the same label and range.
 * When the size leaves labels out, an axis whose ticks are scaled keeps
 * the scale alone, "(×10⁻¹² m)": without it the numbers would be wrong. */
void layout_share_labels(struct ctx *c)
{
    int dropped = 0, kept_scale = 0;
    for (int i = 0; i < c->np; i++) {
        struct pstate *s = &c->ps[i];
        s->x_scale_only = s->xsrc && c->level >= 5 && axis_scaled(s, 0);
        s->y_scale_only = s->ysrc && c->level >= 5 && axis_scaled(s, 1);
        s->show_xlabel = s->xsrc != NULL && (c->level < 5 || s->x_scale_only);
        s->show_ylabel = s->ysrc != NULL && (c->level < 5 || s->y_scale_only);
        if (c->p->panels.v[i].bare)
            s->show_xlabel = s->show_ylabel = 0;
        dropped |= (s->xsrc || s->ysrc) && c->level >= 5;
        kept_scale |= s->x_scale_only || s->y_scale_only;
        /* A label hidden under a panel whose own x label differs would
         * read as that one's (task 9's horizontal velocity under the
         * trajectory): shared only where the panel above agrees. */
        int above_differs = 0;
        for (int j = 0; j < c->np; j++) {
            const struct pstate *o = &c->ps[j];
            if (o->col == s->col && o->row == s->row - 1 && s->xsrc &&
                (!o->xsrc || strcmp(o->xsrc, s->xsrc) != 0))
                above_differs = 1;
        }
        for (int j = 0; j < c->np; j++) {
            const struct pstate *o = &c->ps[j];
            if (s->xsrc && o->xsrc && !above_differs && o->col == s->col && o->row == s->row + 1 &&
                strcmp(o->xsrc, s->xsrc) == 0 && o->b[0] == s->b[0] && o->b[1] == s->b[1] &&
                !s->fixed_x && !o->fixed_x)
                s->show_xlabel = 0;
            if (s->ysrc && o->ysrc && o->row == s->row && o->col == s->col - 1 &&
                strcmp(o->ysrc, s->ysrc) == 0 && o->b[2] == s->b[2] && o->b[3] == s->b[3] &&
                !s->fixed_y && !o->fixed_y)
                s->show_ylabel = 0;
        }
    }
    if (dropped)
        layout_drop(c, kept_scale ? "axis labels (but their scale)" : "axis labels");
}

/* An axis label with its ticks' scale; with scale_only just the scale and
 * unit, "(×10⁻¹² m)" (empty when the ticks need none). */
void layout_axis_label(const struct ticks *t, const char *src, int scale_only, char *buf,
                       size_t n)
{
    if (!src)
        src = "";
    if (scale_only) {
        const char *open = strrchr(src, '(');
        size_t len = strlen(src);
        src = open && len && src[len - 1] == ')' ? open : "";
        if (!t->offset && !t->exp10) {
            buf[0] = 0;
            return;
        }
    }
    ticks_axis_label(t, src, buf, n);
    size_t lead = strspn(buf, " ");
    memmove(buf, buf + lead, strlen(buf + lead) + 1);
}

/* Where panel i's axis labels may run: the x label along the bottom band,
 * right of the y label's column; the y label up the left band, above the
 * x label's line. Both stay inside the panel's cell. */
void layout_label_rooms(struct ctx *c, int i, struct dlist_rect *xr, struct dlist_rect *yr)
{
    const struct pstate *s = &c->ps[i];
    const struct layout_panel *f = &c->fp[i];
    struct dlist_rect cell = layout_cell_rect(c, s->row, s->col);
    double tl = c->em * EM_TICK_LEN, tp = c->em * EM_TICK_PAD;
    double xl_top = f->bottom + tl + tp + c->cap_tick + 0.25 * c->em;
    double yl_right = f->left - tl - tp - layout_max_label_width(c, &s->ty, s->every_y) -
                      0.5 * c->em * EM_LABEL_PAD;
    *xr = (struct dlist_rect){s->show_ylabel ? fmax(cell.x0, yl_right) : cell.x0, xl_top,
                           cell.x1, cell.y1};
    *yr = (struct dlist_rect){cell.x0, cell.y0, yl_right, s->show_xlabel ? xl_top : cell.y1};
}

/* Shrink f's rectangle about its centre so that a data unit is as long on
 * x as on y. */
void layout_equal_aspect(struct layout_panel *f)
{
    double w = f->right - f->left, h = f->bottom - f->top;
    double sx = fabs(f->x1 - f->x0), sy = fabs(f->y1 - f->y0);
    if (!(w > 0 && h > 0 && sx > 0 && sy > 0))
        return;
    double k = fmin(w / sx, h / sy), nw = k * sx, nh = k * sy;
    double cx = (f->left + f->right) / 2.0, cy = (f->top + f->bottom) / 2.0;
    f->left = (int)lround(cx - nw / 2);
    f->right = (int)lround(cx + nw / 2);
    f->top = (int)lround(cy - nh / 2);
    f->bottom = (int)lround(cy + nh / 2);
}
