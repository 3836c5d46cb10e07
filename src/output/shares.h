/* Shares of a run: what one run, or one shard of a sharded run, renders
 * of each item (output/shares.c says how the work is cut). */
#ifndef AP_SHARES_H
#define AP_SHARES_H

#include <stddef.h>

struct scene;
struct item;

/* What one run (or one shard of it) renders of an item: all of a figure
 * or none, an animation's frames [first, last). */
struct share {
    int mine;
    size_t first, last;
};

/* The frames of an animation item (its own, or a frames sweep's); 0 for a
 * figure. */
size_t shares_frames(const struct item *it);

/* Every item's share, sh[scene][item], for shard shard_k of shard_n
 * (shard_n 0: everything), figures costed in `formats` (--format's; 0:
 * each figure's own). Free with shares_free. */
struct share **shares_plan(const struct scene *scenes, size_t n, int shard_k, int shard_n,
                           unsigned formats);

/* Release a plan of n scenes. */
void shares_free(struct share **sh, size_t n);

#endif
