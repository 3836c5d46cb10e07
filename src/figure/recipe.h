/* Figure recipes: one a task, from model results to a plot.
 *
 * A recipe runs its task's model on the item's parameters, reports the
 * task's quantities, and describes the figure: which curves, markers and
 * legend entries, in which style. It never decides pixels.
 */
#ifndef AP_RECIPE_H
#define AP_RECIPE_H

#include <stddef.h>

#include "core/err.h"
#include "figure/plot.h"
#include "model/ballistic.h"
#include "model/target.h"
#include "model/quantity.h"
#include "scene/scene.h"

/* Build item's plot and quantities. Returns 0, or -1 with err. */
int recipe_build(const struct item *it, struct plot *p, struct quantities *q,
                 struct ap_err *err);

/* The recipes, one a task; each has recipe_build's contract. */
int recipe_simple(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err);
int recipe_analytic(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err);
int recipe_target(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err);
int recipe_maxrange(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err);
int recipe_envelope(const struct item *it, struct plot *p, struct quantities *q,
                    struct ap_err *err);
int recipe_arclength(const struct item *it, struct plot *p, struct quantities *q,
                     struct ap_err *err);
int recipe_rangetime(const struct item *it, struct plot *p, struct quantities *q,
                     struct ap_err *err);
int recipe_bounce(const struct item *it, struct plot *p, struct quantities *q,
                  struct ap_err *err);
int recipe_drag(const struct item *it, struct plot *p, struct quantities *q,
                struct ap_err *err);

/* Shared by recipes: the item's title, or "Task N: title (key = value, ...)"
 * listing the keys named in `keys` (NULL-terminated) with their units. */
void recipe_title(const struct item *it, const char *const *keys, char *buf, size_t n);

/* The launch (u, theta in radians, h, g) of an item that has those keys. */
struct launch recipe_launch(const struct item *it);

/* The target inputs (X, Y, u, g, h) of a task 3 or 5 item. */
struct target_params recipe_target_params(const struct item *it);

/* UTF-8 for the degree sign and theta, for legends. */
#define RECIPE_DEG "\xC2\xB0"
#define RECIPE_THETA "\xCE\xB8"

/* Add the drag-free flight of l, launch to landing, sampled at n times, as
 * a curve on panel; returns the series index. */
int recipe_flight(struct plot *p, int panel, const char *name, const struct launch *l,
                  size_t n, struct plot_style style, const char *legend);

/* Note on the figure (and stderr) that a target at u_min is out of reach at u. */
void recipe_unreachable(struct plot *p, double u, double u_min);

/* Add the trajectory panel every flight figure has: distance and height
 * axes that include the launch line x = 0 and the ground y = 0. */
int recipe_ground_panel(struct plot *p);

/* A dashed line style. */
struct plot_style recipe_dashed(struct rgba color, double width_pt);

/* The x and y axis labels every trajectory panel uses. */
#define RECIPE_X_LABEL "Horizontal distance x (m)"
#define RECIPE_Y_LABEL "Height y (m)"

/* Line widths and marker sizes shared by every recipe, in points. */
#define RECIPE_LINE_PT 1.9
#define RECIPE_POINT_PT 4.2
#define RECIPE_STEP_PT 2.3

#endif
