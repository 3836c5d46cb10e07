/* Real objects for tasks 9 and 10 (`object = baseball`): mass, area and
 * drag coefficient of things a lesson throws, each with its source in
 * docs/tasks.md ("Real objects"). Sizes and masses are the middle of the sport's
 * rule-book range; drag coefficients a published measurement where there
 * is one, else the smooth sphere's below the drag crisis, 0.47. */
#ifndef AP_OBJECTS_H
#define AP_OBJECTS_H

#include <stddef.h>

struct object_spec {
    const char *name;  /* the scene's word: "golf_ball" */
    const char *label; /* for a title: "golf ball" */
    double m;          /* kg */
    double d;          /* diameter, m (0: not a ball, A is given) */
    double A;          /* cross-sectional area, m^2: pi d^2 / 4 for a ball */
    double cd;
};

/* The table; objects[0] is "none". */
extern const struct object_spec objects[];
extern const size_t objects_count;

/* The words of `object`, comma-separated, in the table's order. */
#define OBJECT_WORDS "none,baseball,softball,golf_ball,tennis_ball,table_tennis_ball," \
                     "football,basketball,shot_put,cannonball,pumpkin,raindrop,skydiver"

#endif
