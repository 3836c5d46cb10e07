/* The command line's option table, its value checks, and the rules of
 * which options go together (see options.h). */
#include "options.h"

#include <getopt.h>
#include <stdlib.h>
#include <unistd.h>

#include "scene/scene.h"

enum {
    OPT_ONLY = 256, OPT_CHECK, OPT_VIDEO, OPT_STRICT, OPT_NO_WAIT, OPT_KEYS, OPT_CSV, OPT_FORMAT,
    OPT_COMPARE, OPT_RTOL, OPT_IMAGE_TOL, OPT_GALLERY, OPT_FORCE, OPT_DEPFILE, OPT_SHARD, OPT_MERGE
};

static const struct option options_table[] = {
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'j'},
    {"only", required_argument, NULL, OPT_ONLY},
    {"check", no_argument, NULL, OPT_CHECK},
    {"video", no_argument, NULL, OPT_VIDEO},
    {"strict", no_argument, NULL, OPT_STRICT},
    {"no-wait", no_argument, NULL, OPT_NO_WAIT},
    {"keys", no_argument, NULL, OPT_KEYS},
    {"csv", no_argument, NULL, OPT_CSV},
    {"format", required_argument, NULL, OPT_FORMAT},
    {"compare", required_argument, NULL, OPT_COMPARE},
    {"rtol", required_argument, NULL, OPT_RTOL},
    {"image-tol", required_argument, NULL, OPT_IMAGE_TOL},
    {"gallery", no_argument, NULL, OPT_GALLERY},
    {"force", no_argument, NULL, OPT_FORCE},
    {"depfile", required_argument, NULL, OPT_DEPFILE},
    {"shard", required_argument, NULL, OPT_SHARD},
    {"merge", required_argument, NULL, OPT_MERGE},
    {"quiet", no_argument, NULL, 'q'},
    {"verbose", no_argument, NULL, 'v'},
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, 'V'},
    {NULL, 0, NULL, 0},
};

static int parse_jobs(const char *s, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < 1 || v > 256)
        return -1;
    *out = (int)v;
    return 0;
}

/* --shard K/N: 1 <= K <= N <= 100000. */
static int parse_shard(const char *s, int *k, int *n)
{
    char *end, *end2;
    long a = strtol(s, &end, 10);
    if (end == s || *end != '/' || !(end[1] >= '0' && end[1] <= '9'))
        return -1;
    long b = strtol(end + 1, &end2, 10);
    if (*end2 || a < 1 || b < a || b > 100000)
        return -1;
    *k = (int)a;
    *n = (int)b;
    return 0;
}

/* A tolerance: a finite number from 0 to max. */
static int parse_tolerance(const char *s, double max, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (!*s || *end || !(v >= 0 && v <= max))
        return -1;
    *out = v;
    return 0;
}

/* One option c with its argument arg into o. Returns 0 or -1 with err. */
static int options_one(int c, const char *arg, char **only, struct options *o, struct ap_err *err)
{
    struct run_opts *r = &o->run;
    switch (c) {
    case 'o': r->out = arg; break;
    case 'j':
        if (parse_jobs(arg, &r->jobs))
            return err_fail(err, "--jobs takes a whole number from 1 to 256, not '%s'", arg);
        break;
    case OPT_ONLY: only[r->nonly++] = (char *)arg; break;
    case OPT_CHECK: o->check = 1; break;
    case OPT_VIDEO: r->video = 1; break;
    case OPT_STRICT: r->strict = 1; break;
    case OPT_CSV: r->csv = 1; break;
    case OPT_FORMAT: {
        struct ap_err e;
        if (scene_parse_formats(arg, &r->formats, &e))
            return err_fail(err, "--format: %s", e.msg);
        break;
    }
    case OPT_NO_WAIT: r->no_wait = 1; break;
    case OPT_COMPARE: o->cmp.base = arg; break;
    case OPT_RTOL:
        if (parse_tolerance(arg, 1, &o->cmp.rtol))
            return err_fail(err, "--rtol takes a number from 0 to 1, not '%s'", arg);
        break;
    case OPT_IMAGE_TOL:
        if (parse_tolerance(arg, 255, &o->cmp.image_tol))
            return err_fail(err, "--image-tol takes a number from 0 to 255, not '%s'", arg);
        break;
    case OPT_GALLERY: o->gallery = 1; break;
    case OPT_FORCE: r->force = 1; break;
    case OPT_DEPFILE: o->depfile = arg; break;
    case OPT_SHARD:
        if (parse_shard(arg, &r->shard_k, &r->shard_n))
            return err_fail(err, "--shard takes K/N, this shard's number K from 1 to N of N "
                            "shards (N at most 100000), e.g. --shard 2/8; not '%s'", arg);
        break;
    case OPT_MERGE: o->merge = arg; break;
    case 'q': r->quiet = 1; break;
    case 'v': r->verbose = 1; break;
    case 'h': o->action = OPTIONS_HELP; break;
    case OPT_KEYS: o->action = OPTIONS_KEYS; break;
    case 'V': o->action = OPTIONS_VERSION; break;
    default: return err_fail(err, "try 'apogee --help'");
    }
    return 0;
}

/* SOURCE_DATE_EPOCH, when set: whole seconds since 1970 up to year 9999. */
static int options_epoch(long long *epoch, struct ap_err *err)
{
    *epoch = -1;
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (!sde || !*sde)
        return 0;
    char *end;
    long long v = strtoll(sde, &end, 10);
    if (*end || !(*sde >= '0' && *sde <= '9') || v < 0 || v > 253402300799LL)
        return err_fail(err, "SOURCE_DATE_EPOCH='%s' is not a date: it takes whole seconds "
                        "since 1970-01-01 UTC, e.g. $(git log -1 --format=%%ct)", sde);
    *epoch = v;
    return 0;
}

/* The options that cannot go together. */
static int options_combine(const struct options *o, struct ap_err *err)
{
    if (o->merge && (o->nscenes || o->run.shard_n || o->cmp.base || o->gallery))
        return err_fail(err, "--merge OUT takes no scene files and no --shard, --compare or "
                        "--gallery: it joins the shard folders in OUT");
    if (o->merge)
        return 0;
    if (o->run.shard_n && (o->run.nonly || o->depfile || o->cmp.base || o->gallery))
        return err_fail(err, "--shard renders its share of every item: it cannot be combined "
                        "with --only, --depfile, --compare or --gallery (run those on the "
                        "joined folder)");
    return 0;
}

int options_parse(int argc, char **argv, char **only, struct options *o, struct ap_err *err)
{
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    *o = (struct options){.run = {.out = "out", .jobs = ncpu > 0 ? (int)ncpu : 1},
                          .cmp = {.rtol = 1e-9}};
    int c;
    while ((c = getopt_long(argc, argv, "o:j:qvhV", options_table, NULL)) != -1) {
        if (options_one(c, optarg, only, o, err))
            return -1;
        if (o->action == OPTIONS_HELP || o->action == OPTIONS_VERSION)
            return 0;
    }
    o->run.only = only;
    o->scenes = argv + optind;
    o->nscenes = (size_t)(argc - optind);
    if (o->action == OPTIONS_KEYS) /* the arguments are task names */
        return 0;
    if (options_epoch(&o->run.epoch, err))
        return -1;
    o->run.progress = !o->run.quiet && isatty(STDERR_FILENO);
    if (options_combine(o, err))
        return -1;
    if (!o->merge && !o->nscenes)
        o->action = OPTIONS_USAGE;
    else if (!o->merge && !*o->run.out)
        return err_fail(err, "--out needs a folder name");
    return 0;
}
