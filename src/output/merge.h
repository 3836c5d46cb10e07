/* Joining a sharded run: OUT/SCENE.shard-K-of-N (K = 1..N), each with its
 * files and summary.shard-K-of-N.json, become OUT/SCENE with the files and
 * the summary.json an unsharded run writes, byte for byte.
 *
 * The files are hard-linked (an animation's frames from every shard into
 * one folder), the entries taken from the parts, and a folder's SHA-256
 * computed over the joined folder. It runs under the scene's lock and
 * through a stage like any run, so OUT/SCENE is replaced whole, files put
 * there by hand survive, and of several shards finishing at once exactly
 * one joins. The shard folders are removed once the join is in place.
 */
#ifndef AP_MERGE_H
#define AP_MERGE_H

#include "core/err.h"

/* Join the n shards of scene `stem` in out when all n parts are there.
 * Each animation's joined frames become the videos its video key names
 * (found on PATH), or without the key, with ffmpeg (--video's), NAME.mp4;
 * keep_frames = no then deletes the frames. Returns 1
 * joined, 0 some part is not there yet (nothing done), -1 with err. A
 * part's file that is not what its shard recorded is an error; parts of
 * different runs (plan, scene, version, an item's inputs) are an error
 * unless `lenient` (a shard's own attempt: a leftover folder of an older
 * run is then "not there yet"). */
int merge_scene(const char *out, const char *stem, int n, const char *ffmpeg, int quiet,
                int lenient, struct ap_err *err);

/* --merge OUT: join every complete set of shard folders in out. Prints
 * what it joined unless quiet; errors go to diag. Returns the number of
 * scenes joined, or -1 when one failed or there was nothing to join. */
int merge_all(const char *out, const char *ffmpeg, int quiet, struct ap_diag *diag);

#endif
