/* A minimal test harness: CHECK counts failures and prints where they are;
 * a test program ends with `return check_report("name");`. */
#ifndef AP_CHECK_H
#define AP_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures, check_count;

#define CHECK(cond, ...)                                                      \
    do {                                                                      \
        check_count++;                                                        \
        if (!(cond)) {                                                        \
            check_failures++;                                                 \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__,  \
                    #cond);                                                   \
            fprintf(stderr, __VA_ARGS__);                                     \
            fputc('\n', stderr);                                              \
        }                                                                     \
    } while (0)

/* |a - b| <= rel * |b|, or <= abs_floor when b is (near) zero. */
static inline int check_close(double a, double b, double rel, double abs_floor)
{
    double tol = fmax(rel * fabs(b), abs_floor);
    return fabs(a - b) <= tol;
}

static inline int check_report(const char *name)
{
    printf("%s: %d checks, %d passed, %d failed\n", name, check_count,
           check_count - check_failures, check_failures);
    return check_failures ? 1 : 0;
}

#endif
