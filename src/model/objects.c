/* The real objects' numbers (objects.h); docs/tasks.md's "Real objects" table
 * gives each one's source. */
#include "model/objects.h"

#include <math.h>

/* A ball of diameter d: its area. */
#define BALL(d) (d), (M_PI * (d) * (d) / 4)

const struct object_spec objects[] = {
    {"none", "", 0, 0, 0, 0},
    /* MLB rule 3.01: 5 to 5.25 oz, 9 to 9.25 in round; cd Nathan (2008). */
    {"baseball", "baseball", 0.145, BALL(0.0737), 0.35},
    /* 12 in softball: 6.25 to 7 oz, 11.88 to 12.13 in round; smooth sphere. */
    {"softball", "softball", 0.187, BALL(0.0970), 0.47},
    /* Rules of Golf: at most 45.93 g, at least 42.67 mm; cd Bearman and
     * Harvey (1976). */
    {"golf_ball", "golf ball", 0.04593, BALL(0.04267), 0.25},
    /* ITF: 56.0 to 59.4 g, 6.54 to 6.86 cm; cd Cross and Lindsey (2014). */
    {"tennis_ball", "tennis ball", 0.0577, BALL(0.0670), 0.507},
    /* ITTF: 2.7 g, 40 mm; a smooth sphere. */
    {"table_tennis_ball", "table-tennis ball", 0.0027, BALL(0.040), 0.47},
    /* FIFA Law 2, size 5: 410 to 450 g, 68 to 70 cm round; cd about 0.25
     * above the drag crisis (Goff and Carre 2009). */
    {"football", "football", 0.43, BALL(0.2196), 0.25},
    /* FIBA size 7: 567 to 650 g, 749 to 780 mm round; smooth sphere. */
    {"basketball", "basketball", 0.61, BALL(0.2434), 0.47},
    /* World Athletics, men: 7.26 kg, 110 to 130 mm; smooth sphere. */
    {"shot_put", "shot put", 7.26, BALL(0.120), 0.47},
    /* 6 kg of iron (7870 kg/m^3): 113.3 mm; smooth sphere. */
    {"cannonball", "cannonball", 6.0, BALL(0.1133), 0.47},
    /* No rule book: a 5 kg pumpkin 0.25 m across, a rough sphere. */
    {"pumpkin", "pumpkin", 5.0, BALL(0.25), 0.5},
    /* 2 mm of water; cd from Gunn and Kinzer's (1949) terminal speed of a
     * 2.0 mm drop, 6.49 m/s, at 1.225 kg/m^3. */
    {"raindrop", "raindrop", 4.18879e-6, BALL(0.002), 0.51},
    /* 80 kg spread flat, 0.7 m^2, cd for the usual 54 m/s (120 mph) terminal
     * speed belly down at sea level. */
    {"skydiver", "skydiver", 80, 0, 0.7, 0.63},
};

const size_t objects_count = sizeof objects / sizeof *objects;
