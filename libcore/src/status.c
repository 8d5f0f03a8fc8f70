/* status.c: status texts and the parser diagnostic. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "yawsweep/status.h"

#ifndef YS_VERSION_STRING
#define YS_VERSION_STRING "0.0.0"
#endif

const char *ys_strerror(int status)
{
  switch (status) {
  case YS_OK: return "success";
  case YS_ERR_NOMEM: return "out of memory";
  case YS_ERR_INVAL: return "invalid argument";
  case YS_ERR_IO: return "input/output error";
  case YS_ERR_PARSE: return "malformed input";
  case YS_ERR_RANGE: return "value out of range";
  case YS_ERR_NONFINITE: return "value not finite";
  case YS_ERR_NO_ROOT: return "no torque balance in range";
  case YS_ERR_MAXEVAL: return "solver evaluation limit reached";
  case YS_ERR_SOLVER: return "solver failed";
  case YS_ERR_UNSUPPORTED: return "not supported";
  case YS_ERR_MISMATCH: return "inputs do not match";
  case YS_ERR_DDS: return "DDS error";
  case YS_ERR_NOT_FOUND: return "not found";
  }
  return "unknown status";
}

void ys_diag_clear(ys_diag *d)
{
  if (d)
    memset(d, 0, sizeof(*d));
}

int ys_diag_set(ys_diag *d, int status, const char *file, long line, const char *field,
                const char *fmt, ...)
{
  if (d == NULL)
    return status;
  snprintf(d->file, sizeof(d->file), "%s", file ? file : "");
  d->line = line;
  snprintf(d->field, sizeof(d->field), "%s", field ? field : "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(d->msg, sizeof(d->msg), fmt, ap);
  va_end(ap);
  return status;
}

char *ys_diag_format(const ys_diag *d, char *buf, size_t n)
{
  if (n == 0)
    return buf;
  buf[0] = '\0';
  if (d == NULL)
    return buf;
  size_t k = 0;
  int w;
  if (d->file[0]) {
    w = d->line > 0 ? snprintf(buf, n, "%s:%ld: ", d->file, d->line)
                    : snprintf(buf, n, "%s: ", d->file);
    k = w > 0 ? (size_t)w : 0;
  }
  if (k < n && d->field[0]) {
    w = snprintf(buf + k, n - k, "%s: ", d->field);
    k += w > 0 ? (size_t)w : 0;
  }
  if (k < n)
    snprintf(buf + k, n - k, "%s", d->msg[0] ? d->msg : "error");
  return buf;
}

const char *ys_version(void)
{
  return YS_VERSION_STRING;
}
