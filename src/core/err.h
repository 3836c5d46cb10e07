/* Errors as values.
 *
 * Every stage reports failure by returning -1 and filling a struct ap_err
 * with a message meant for a person: it already names the file, line,
 * section and key where those are known. Nothing below main() prints or
 * exits on its own.
 */
#ifndef AP_ERR_H
#define AP_ERR_H

#include <stddef.h>

#define AP_ERR_MSG 1024

struct ap_err {
    char msg[AP_ERR_MSG];
};

/* Format a message into err (may be NULL) and return -1, for `return err_fail(...)`. */
int err_fail(struct ap_err *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif

#ifndef AP_DIAG_H
#define AP_DIAG_H
/* A list of diagnostics: validation reports every error it finds, not only
 * the first, so a user fixes a scene in one pass. */
struct ap_diag {
    char **msgs;
    size_t n, cap;
};

/* Append a formatted message to d. */
void err_diag_add(struct ap_diag *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Release every message of d. */
void err_diag_free(struct ap_diag *d);
#endif
