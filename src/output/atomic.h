/* Writing a whole file or nothing.
 *
 * Every file apogee writes goes to a hidden temporary name in its folder
 * and is renamed into place, so a crash, a full disk or an error never
 * leaves a partial file under a real name.
 */
#ifndef AP_ATOMIC_H
#define AP_ATOMIC_H

#include <stddef.h>

#include "core/err.h"

/* Write len bytes of data to path through a temporary file and rename(). */
int atomic_write(const char *path, const void *data, size_t len, struct ap_err *err);

#endif
