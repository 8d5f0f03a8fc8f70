/* fuzz_common.h: what every yawsweep libFuzzer target shares: a scratch
 * folder per fuzzing process holding small fixture files (so that a fuzzed
 * YAML or AeroDyn file naming "ad.dat" or "af.dat" reaches the readers behind
 * it), writing the fuzz input there under a fixed name, and the checks that
 * turn a broken parser contract into a crash libFuzzer reports. */
#ifndef YS_FUZZ_COMMON_H
#define YS_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/status.h"

/* The scratch folder, created under $TMPDIR (else /tmp) on first use with
 * the fixtures written into it; never NULL (aborts when it cannot). */
const char *yf_dir(void);

/* Writes the n bytes to <yf_dir()>/<name>, replacing the last input, and
 * returns the file's path (a static buffer). Aborts when it cannot. */
const char *yf_write_input(const char *name, const uint8_t *data, size_t n);

/* The parser contract every target checks after a call: a failure other
 * than YS_ERR_NOMEM carries a message, and formatting the diagnostic works.
 * Aborts (a libFuzzer finding) otherwise. With YS_FUZZ_VERBOSE set in the
 * environment it prints the status and diagnostic of every call. */
void yf_check_diag(int rc, const ys_diag *d);

/* Aborts with `what` on stderr when `ok` is false. */
void yf_require(int ok, const char *what);

#endif
