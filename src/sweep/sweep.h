/* Sweeps: an item's task run for every combination of its swept keys'
 * values (scene/scene.h's item_sweep), and the figures of its mode.
 *
 *   overlay   one figure, every value's curves in their colours
 *             (figure/overlay.h); an animation flies them all at once
 *   panels    one small panel a value, the same axes, one legend
 *   separate  one figure a value, the same axes in all (NAME_theta-30.png)
 *   frames    one animation frame a value, the same axes, the value on it
 */
#ifndef AP_SWEEP_H
#define AP_SWEEP_H

#include <stddef.h>

#include "core/err.h"
#include "figure/plot.h"
#include "model/quantity.h"
#include "scene/scene.h"

/* The figures of every combination of it's sweep, in order, into plots[]
 * (it->sweep.count of them) and their quantities into q[]; each titled
 * with its own values (or the item's title), and, when shared is 1, every
 * panel made to span what that panel spans in any of them (so separate
 * figures and frames share their axes). Returns 0, or -1 with err (the
 * plots and quantities built so far are released). */
int sweep_build(const struct item *it, int shared, struct plot *plots, struct quantities *q,
                struct ap_err *err);

/* The one figure of an overlay or panels sweep from its plots. */
void sweep_combine(const struct item *it, const struct plot *plots, struct plot *out);

/* Combination i's values as a legend or frame text: "θ = 30°, u = 10 m/s". */
void sweep_label(const struct item *it, size_t i, char *buf, size_t n);

/* Combination i's part of a file name, with nothing a shell needs quoted:
 * "theta-30" or "theta-30_u-10"; each value in 15 significant digits, or
 * the 16 or 17 that read back as it, so distinct values give distinct
 * names. */
void sweep_file_part(const struct item *it, size_t i, char *buf, size_t n);

/* Combination i as a series name's suffix: "theta=30" or "theta=30,u=10". */
void sweep_id(const struct item *it, size_t i, char *buf, size_t n);

#endif
