/* yawsweep/status.h: the project's one status type and the diagnostic that
 * parsers fill in so that an error can name the input, the line and the field. */
#ifndef YAWSWEEP_STATUS_H
#define YAWSWEEP_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0 is success, every error is negative (Cyclone's dds_return_t style). */
typedef enum ys_status {
  YS_OK = 0,
  YS_ERR_NOMEM = -1,        /* allocation failed */
  YS_ERR_INVAL = -2,        /* bad argument from the caller */
  YS_ERR_IO = -3,           /* a file could not be opened, read or written */
  YS_ERR_PARSE = -4,        /* a file is malformed */
  YS_ERR_RANGE = -5,        /* a value is outside its valid range */
  YS_ERR_NONFINITE = -6,    /* NaN or infinity where a number was needed */
  YS_ERR_NO_ROOT = -7,      /* the torque balance has no root in range */
  YS_ERR_MAXEVAL = -8,      /* the solver hit its evaluation limit */
  YS_ERR_SOLVER = -9,       /* the solver failed (NLopt's reason is kept) */
  YS_ERR_UNSUPPORTED = -10, /* a valid input this version cannot handle */
  YS_ERR_MISMATCH = -11,    /* two inputs that must agree do not */
  YS_ERR_DDS = -12,         /* a Cyclone DDS call failed */
  YS_ERR_NOT_FOUND = -13    /* a named item does not exist */
} ys_status;

/* Short English text for a status; never NULL. */
const char *ys_strerror(int status);

/* Where and why an input was rejected. Parsers fill it in; callers print it
 * with ys_diag_format(). Every field is optional ("" or 0 when unknown). */
typedef struct ys_diag {
  char file[512];  /* the input: a path, "builtin", "--option" or "<job>" */
  long line;       /* 1-based line in file, 0 if not applicable */
  char field[128]; /* the key, column or option that is wrong */
  char msg[512];   /* what is wrong with it, a full sentence */
} ys_diag;

/* Clears a diagnostic; NULL is allowed. */
void ys_diag_clear(ys_diag *d);

/* Records a diagnostic (printf-style message) and returns `status`, so that
 * parsers can write `return ys_diag_set(d, YS_ERR_PARSE, path, line, "chord",
 * "must be positive, got %g", c);`. `d` may be NULL. */
int ys_diag_set(ys_diag *d, int status, const char *file, long line, const char *field,
                const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* Formats "file:line: field: msg" into buf (always NUL-terminated).
 * Returns buf. */
char *ys_diag_format(const ys_diag *d, char *buf, size_t n);

/* The library version, "MAJOR.MINOR.PATCH". */
const char *ys_version(void);

#ifdef __cplusplus
}
#endif
#endif
