/* CSV output: NAME.csv beside a figure (csv = on, --csv). */
#ifndef AP_CSV_H
#define AP_CSV_H

#include "core/err.h"

struct plot;
struct stage;

/* Write NAME.csv of plot p (an item `name` of task `task`) into the stage:
 * every series' full model samples in long form, one row a point,
 * series,panel,t,x,y (t empty where a series has no time), after '#' lines
 * that say what each panel's columns are: the axis labels, the user's
 * xlabel and ylabel (NULL or "" for the plot's) on the main panel, as the
 * figure shows them. Returns 0 or -1. */
int csv_write(struct stage *st, const char *name, const char *task, const struct plot *p,
              const char *xlabel, const char *ylabel, struct ap_err *err);

#endif
