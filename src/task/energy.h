/* `energy = on`: a flight's kinetic and potential energy, their total, and
 * what drag (or the bounces) took, along its samples; the panel that draws
 * them against time and the quantities at launch, apogee and landing. Only
 * src/task/ includes it.
 */
#ifndef AP_TASK_ENERGY_H
#define AP_TASK_ENERGY_H

#include <stddef.h>

#include "figure/plot.h"
#include "model/quantity.h"

/* A flight's samples. The potential is m g y under uniform gravity (R = 0)
 * and m g R y / (R + y) = G M m (1/R - 1/r) under inverse-square gravity of
 * surface strength g on a planet of radius R: -G M m / r less its value on
 * the surface, so both are 0 on the ground. */
struct energy_flight {
    const double *t, *y;       /* time (s), height above the ground (m) */
    const double *vx, *vy, *vz; /* velocity (m/s); vz NULL for a flight in a plane */
    const double *w;           /* drag's work so far, J/kg (integrate.h's path->w), or NULL */
    size_t n;
    double m, g, R;            /* kg, m/s^2 at the ground, m (0: uniform gravity) */
    double e;                  /* > 0: bounces (task 8) with this restitution: each
                                * contact is two samples at one time, arriving and
                                * leaving, and takes (1 - e^2) m v_y^2 / 2 */
};

/* Its energies (J) at every sample: what is lost (drag's work or the
 * bounces') is NULL when nothing is. */
struct energy {
    size_t n;
    double *kinetic, *potential, *total, *lost;
    int bounces;   /* lost is the bounces' (else drag's) */
    double drift;  /* the largest departure of total + lost from its start (J) */
    /* At launch, the (first) apogee and the landing: t, kinetic,
     * potential, total, lost. */
    double at[3][5];
};

struct trajectory;

/* The quantities energy_add reports, for the table entry of a task with
 * `energy = on`; fields: ENERGY_FIELDS and what is lost, if anything. */
#define ENERGY_FIELDS "t,kinetic,potential,total"
#define ENERGY_QUANTITIES(record_fields)                                                  \
    {.name = "energy", .kind = Q_RECORDS, .unit = "s (t), J", .fields = record_fields,   \
     .when = "energy = on",                                                               \
     .meaning = "at launch, the first apogee and the landing: the time and the energies"}, \
    {.name = "energy_drift", .kind = Q_NUMBER, .unit = "J", .when = "energy = on",        \
     .meaning = "the largest departure of the total plus what was lost from its launch "  \
                "value"}

/* A planar path of the integrator (its drag work too, if kept) under
 * uniform gravity g, of a body of mass m. */
struct energy_flight energy_flight_of(const struct trajectory *tr, double m, double g);

/* energy = on in a task: f's energies reported into q (run) or drawn into
 * p (describe), whichever is not NULL. */
void energy_add(const struct energy_flight *f, struct quantities *q, struct plot *p);

/* The energies of flight f. */
void energy_of(const struct energy_flight *f, struct energy *e);

void energy_free(struct energy *e);

/* Report e: `energy` (records at launch, apogee and landing: t,
 * kinetic, potential, total, drag_work or bounce_loss), `energy_drift`. */
void energy_quantities(const struct energy *e, struct quantities *q);

/* A panel "Energy" against time with e's curves (timed, so an
 * animation's balls ride them), series named kinetic, potential, total
 * and drag_work (bounce_loss). Returns the panel. */
int energy_panel(struct plot *p, const struct energy_flight *f, const struct energy *e);

#endif
