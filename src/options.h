/* The command line: the option table, the values it sets, and the rules
 * of which options go together.
 *
 * Parsing is separate from main() so that the whole of the command line
 * reads as one table here and main() reads as the run: load, validate,
 * render, report. Errors are values: options_parse fills err with the
 * message main() prints after "apogee: ".
 */
#ifndef AP_OPTIONS_H
#define AP_OPTIONS_H

#include "core/err.h"
#include "output/compare.h"
#include "pipeline.h"

/* What the command line asks for besides rendering. */
enum options_action {
    OPTIONS_RUN,     /* render (or --check, or --merge) the scenes */
    OPTIONS_HELP,    /* --help: usage and every key, on stdout */
    OPTIONS_KEYS,    /* --keys [TASK...]: keys and quantities as Markdown tables */
    OPTIONS_VERSION, /* --version */
    OPTIONS_USAGE,   /* no scene files: usage on stderr, exit 2 */
};

struct options {
    enum options_action action;
    struct run_opts run;     /* what the pipeline takes */
    struct compare_opts cmp; /* --compare, --rtol, --image-tol */
    int check;               /* --check: validate only */
    int gallery;             /* --gallery */
    const char *depfile;     /* --depfile FILE, or NULL */
    const char *merge;       /* --merge OUT, or NULL */
    char **scenes;           /* the scene files named (with --keys, task names) */
    size_t nscenes;
};

/* Parse argv into o. only has room for argc + 1 names (the --only list;
 * o->run.only points into it). Returns 0, or -1 with err: the caller
 * prints it and exits 2. An unknown option's message from getopt has been
 * printed already; err then says how to get help. */
int options_parse(int argc, char **argv, char **only, struct options *o, struct ap_err *err);

#endif
