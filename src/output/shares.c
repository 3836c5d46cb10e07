/* The plan of a sharded run (--shard K/N): which figures and which frames
 * of each animation a shard renders, computed alike by every shard with
 * no coordination, from the scenes and the options alone.
 */
#include "output/shares.h"

#include <stdint.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/mem.h"
#include "scene/scene.h"

/* The frames of an animation item (its own, or a frames sweep's). */
size_t shares_frames(const struct item *it)
{
    if (it->kind != ITEM_ANIMATION)
        return 0;
    return it->sweep.nkeys && it->sweep.mode == SWEEP_FRAMES ? it->sweep.count
                                                             : (size_t)it->frames;
}

/* A length on the plan's line: costs are exact integers (pixels x files
 * or frames), and products of them and of N need more than 64 bits. */
__extension__ typedef unsigned __int128 plan_len;

/* The cost of a figure's files: its pixels for each format (a separate
 * sweep: for each combination); of an animation: its pixels a frame. */
static uint64_t item_cost(const struct item *it, unsigned formats)
{
    uint64_t px = (uint64_t)it->opts.width * (uint64_t)it->opts.height;
    if (it->kind == ITEM_ANIMATION)
        return px;
    unsigned files = (unsigned)__builtin_popcount(formats ? formats : it->opts.formats);
    size_t each = it->sweep.nkeys && it->sweep.mode == SWEEP_SEPARATE ? it->sweep.count : 1;
    return px * (files ? files : 1) * (uint64_t)each;
}

/* The shard (0-based) of n whose length of the line [0, total) holds the
 * point mid2 / 2: exact in integers, so every shard, on any machine and
 * compiler, computes the same plan. */
static int shard_of(plan_len mid2, plan_len total, int n)
{
    if (!total)
        return 0;
    plan_len k = mid2 * (unsigned)n / (2 * total);
    return k >= (unsigned)n ? n - 1 : (int)k;
}

/* --shard K/N: lay the run's work (every figure whole, every frame of
 * every animation) end to end in scene order, each piece as long as its
 * cost, cut the line into N equal lengths, and give each piece to the
 * length its middle falls in. Shards agree without talking: each computes
 * the same line. An animation's frames stay contiguous, so one long
 * animation spreads over many shards; a figure never splits. */
struct share **shares_plan(const struct scene *scenes, size_t n, int shard_k, int shard_n,
                           unsigned formats)
{
    struct share **sh = mem_calloc(n ? n : 1, sizeof *sh);
    plan_len total = 0;
    for (size_t si = 0; si < n; si++) {
        sh[si] = mem_calloc(scenes[si].nitems ? scenes[si].nitems : 1, sizeof **sh);
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            size_t frames = shares_frames(it);
            total += (plan_len)item_cost(it, formats) * (frames ? frames : 1);
        }
    }
    int k = shard_k - 1, nshard = shard_n;
    plan_len at = 0;
    for (size_t si = 0; si < n; si++)
        for (size_t i = 0; i < scenes[si].nitems; i++) {
            const struct item *it = &scenes[si].items[i];
            struct share *s = &sh[si][i];
            size_t frames = shares_frames(it);
            uint64_t c = item_cost(it, formats);
            if (!nshard) {
                *s = (struct share){1, 0, frames};
                continue;
            }
            if (!frames) {
                s->mine = shard_of(2 * at + c, total, nshard) == k;
                at += c;
                continue;
            }
            s->first = s->last = 0;
            int found = 0;
            for (size_t f = 0; f < frames; f++) {
                int mine = shard_of(2 * at + (plan_len)(2 * f + 1) * c, total,
                                    nshard) == k;
                if (mine && !found)
                    s->first = f, found = 1;
                if (mine)
                    s->last = f + 1;
            }
            s->mine = found;
            at += (plan_len)c * frames;
        }
    return sh;
}

void shares_free(struct share **sh, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(sh[i]);
    free(sh);
}
