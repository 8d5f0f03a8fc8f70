/* openfast_text.c: the text layer under the OpenFAST and ROSCO readers
 * (openfast.c): files split into lines, paths resolved against the file that
 * names them, Fortran-style tokens and numbers, scalars found by key, and
 * numeric tables counted by a key. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "yawsweep/angle.h"
#include "ys__openfast.h"
#include "ys__openfast_text.h"
#include "ys__sources.h"

/* Far above any OpenFAST deck (the largest, ElastoDyn, is ~30 kB) and far
 * below what a path mistakenly naming a data file could make us allocate. */
#define MAX_FILE_BYTES ((size_t)64 << 20)

/* ---------------------------------------------------------------- lines */

int ys__io_error(const char *path, const ys__ref *ref, int err, const char *what, ys_diag *d)
{
  char ebuf[128];
  if (strerror_r(err, ebuf, sizeof(ebuf)) != 0)
    snprintf(ebuf, sizeof(ebuf), "error %d", err);
  if (ref && ref->file)
    return ys_diag_set(d, YS_ERR_IO, ref->file, ref->line, ref->key, "%s '%s': %s", what, path,
                       ebuf);
  return ys_diag_set(d, YS_ERR_IO, path, 0, "", "%s: %s", what, ebuf);
}

/* Splits buf (n bytes, room for n + 1) in place; takes ownership of buf. */
static int lines_split(char *buf, size_t n, const char *path, ys__lines *out, ys_diag *d)
{
  const char *nul = memchr(buf, '\0', n);
  if (nul) {
    long line = 1;
    for (const char *p = buf; p < nul; p++)
      line += *p == '\n';
    free(buf);
    return ys_diag_set(d, YS_ERR_PARSE, path, line, "", "NUL byte: this is not a text file");
  }
  buf[n] = '\0';
  size_t count = 0;
  for (size_t i = 0; i < n; i++)
    count += buf[i] == '\n';
  if (n > 0 && buf[n - 1] != '\n')
    count++; /* a last line without its newline */
  char **line = malloc((count ? count : 1) * sizeof(*line));
  if (!line) {
    free(buf);
    return YS_ERR_NOMEM;
  }
  size_t k = 0;
  for (char *p = buf; k < count;) {
    char *e = strchr(p, '\n');
    if (e)
      *e = '\0';
    else
      e = p + strlen(p);
    if (e > p && e[-1] == '\r')
      e[-1] = '\0';
    line[k++] = p;
    p = e + 1;
  }
  out->buf = buf;
  out->line = line;
  out->n = count;
  return YS_OK;
}

int ys__lines_parse(const char *data, size_t n, const char *path, ys__lines *out, ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  if (n > MAX_FILE_BYTES)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "", "larger than %zu bytes", MAX_FILE_BYTES);
  char *buf = malloc(n + 1);
  if (!buf)
    return YS_ERR_NOMEM;
  if (n)
    memcpy(buf, data, n);
  return lines_split(buf, n, path, out, d);
}

int ys__lines_read(const char *path, const ys__ref *ref, ys__lines *out, ys_diag *d)
{
  int rc;
  memset(out, 0, sizeof(*out));
  FILE *f = fopen(path, "rb");
  if (!f)
    return ys__io_error(path, ref, errno, "cannot open", d);
  size_t cap = 16384, n = 0;
  char *buf = malloc(cap);
  if (!buf) {
    rc = YS_ERR_NOMEM;
    goto fail_alloc;
  }
  for (;;) {
    if (cap - n < 2) {
      if (cap > MAX_FILE_BYTES) {
        rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, "", "larger than %zu bytes", MAX_FILE_BYTES);
        goto fail_read;
      }
      char *nb = realloc(buf, cap * 2);
      if (!nb) {
        rc = YS_ERR_NOMEM;
        goto fail_read;
      }
      buf = nb;
      cap *= 2;
    }
    /* Keep one byte for the terminating NUL lines_split() writes. */
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0)
      break;
  }
  if (ferror(f)) {
    rc = ys__io_error(path, ref, errno, "cannot read", d);
    goto fail_read;
  }
  fclose(f);
  /* A turbine's loader records the file with the hash of these bytes. */
  if ((rc = ys__sources_note(path, buf, n, d)) != YS_OK) {
    free(buf);
    return rc;
  }
  return lines_split(buf, n, path, out, d);

fail_read:
  free(buf);
fail_alloc:
  fclose(f);
  return rc;
}

void ys__lines_free(ys__lines *l)
{
  if (l == NULL)
    return;
  free(l->line);
  free(l->buf);
  memset(l, 0, sizeof(*l));
}

/* ---------------------------------------------------------------- paths */

char *ys__path_resolve(const char *base_file, const char *rel)
{
  const size_t nr = strlen(rel);
  const char *slash = base_file ? strrchr(base_file, '/') : NULL;
  const int absolute = rel[0] == '/' || rel[0] == '\\';
  const size_t nb = (!absolute && slash) ? (size_t)(slash - base_file) + 1 : 0;
  char *s = malloc(nb + nr + 1);
  if (!s)
    return NULL;
  memcpy(s, base_file, nb);
  memcpy(s + nb, rel, nr + 1);
  for (char *p = s + nb; *p; p++)
    if (*p == '\\')
      *p = '/';
  return s;
}

void ys__path_stem(const char *path, char *out, size_t n)
{
  if (n == 0)
    return;
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  const char *dot = strrchr(b, '.');
  size_t len = (dot && dot != b) ? (size_t)(dot - b) : strlen(b);
  if (len >= n)
    len = n - 1;
  memcpy(out, b, len);
  out[len] = '\0';
}

/* --------------------------------------------------------------- tokens */

static int is_blank_char(char c)
{
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r';
}

int ys__line_blank(const char *s)
{
  while (is_blank_char(*s))
    s++;
  return *s == '\0';
}

/* OpenFAST comment lines start with '!' (after blanks). */
int ys__line_comment(const char *s)
{
  while (is_blank_char(*s))
    s++;
  return *s == '!';
}

/* Splits s into at most max tokens. Blanks and commas separate tokens
 * (Fortran list-directed input allows both), '!' outside quotes starts a
 * comment, and a quoted token runs to its closing quote so that a quoted path
 * may hold blanks. Returns the number of tokens stored. */
size_t ys__tok_split(const char *s, ys__tok *t, size_t max)
{
  size_t k = 0;
  while (k < max) {
    while (is_blank_char(*s) || *s == ',')
      s++;
    if (*s == '\0' || *s == '!')
      break;
    const char *b = s;
    if (*s == '"' || *s == '\'') {
      const char q = *s++;
      while (*s && *s != q)
        s++;
      if (*s)
        s++;
    } else {
      while (*s && !is_blank_char(*s) && *s != ',' && *s != '!')
        s++;
    }
    t[k].p = b;
    t[k].n = (size_t)(s - b);
    k++;
  }
  return k;
}

int ys__tok_is(const ys__tok *t, const char *s)
{
  const size_t n = strlen(s);
  return t->n == n && strncasecmp(t->p, s, n) == 0;
}

int ys__tok_quoted(const ys__tok *t)
{
  return t->n >= 2 && (t->p[0] == '"' || t->p[0] == '\'') && t->p[t->n - 1] == t->p[0];
}

/* The text of a quoted token without its quotes, malloc'd (NULL: no memory). */
char *ys__tok_unquote(const ys__tok *t)
{
  const size_t n = t->n - 2;
  char *s = malloc(n + 1);
  if (s) {
    memcpy(s, t->p + 1, n);
    s[n] = '\0';
  }
  return s;
}

int ys__parse_number(const char *s, size_t n, double *v)
{
  char tmp[64];
  if (n == 0 || n >= sizeof(tmp))
    return YS__NUM_SYNTAX;
  memcpy(tmp, s, n);
  tmp[n] = '\0';
  /* strtod skips leading blanks; a token never has them, a caller's text
   * might, and " 1" is not the whole text being a number. */
  if (is_blank_char(tmp[0]) || tmp[0] == '\n')
    return YS__NUM_SYNTAX;
  char *end;
  double x = strtod(tmp, &end);
  if (end != tmp && (*end == 'd' || *end == 'D')) {
    /* Fortran writes double-precision exponents as 1.0D+00. */
    *end = 'e';
    x = strtod(tmp, &end);
  }
  if (end == tmp || *end != '\0')
    return YS__NUM_SYNTAX;
  if (!isfinite(x))
    return YS__NUM_NONFINITE;
  *v = x;
  return 0;
}

int ys__tok_number(const ys__tok *t, const char *path, long line, const char *key, double *v,
                   ys_diag *d)
{
  switch (ys__parse_number(t->p, t->n, v)) {
  case 0: return YS_OK;
  case YS__NUM_NONFINITE:
    return ys_diag_set(d, YS_ERR_NONFINITE, path, line, key, "'%.*s' is not a finite number",
                       YS__TOKF(t));
  default:
    return ys_diag_set(d, YS_ERR_PARSE, path, line, key, "'%.*s' is not a number", YS__TOKF(t));
  }
}

/* A table length or index: an integer in [lo, hi]. */
int ys__tok_count(const ys__tok *t, const char *path, long line, const char *key, long lo, long hi,
                  long *out, ys_diag *d)
{
  double x;
  int rc = ys__tok_number(t, path, line, key, &x, d);
  if (rc != YS_OK)
    return rc;
  if (x != floor(x))
    return ys_diag_set(d, YS_ERR_PARSE, path, line, key, "'%.*s' is not an integer", YS__TOKF(t));
  if (x < (double)lo || x > (double)hi)
    return ys_diag_set(d, YS_ERR_RANGE, path, line, key, "%g is outside [%ld, %ld]", x, lo, hi);
  *out = (long)x;
  return YS_OK;
}

/* ------------------------------------------------------------ key lookup */

/* OpenFAST layout "value  Key  - description": the key is the second token. */
long ys__find_openfast_key(const ys__lines *l, const char *key, ys__tok *value, size_t *nval)
{
  for (size_t i = 0; i < l->n; i++) {
    if (ys__line_comment(l->line[i]))
      continue;
    ys__tok t[2];
    if (ys__tok_split(l->line[i], t, 2) == 2 && ys__tok_is(&t[1], key)) {
      *value = t[0];
      *nval = 1;
      return (long)i;
    }
  }
  return -1;
}

/* ROSCO layout "value [value...]  ! Key  - description". */
long ys__find_discon_key(const ys__lines *l, const char *key, ys__tok *value, size_t *nval)
{
  for (size_t i = 0; i < l->n; i++) {
    const char *s = l->line[i];
    if (ys__line_comment(s))
      continue;
    const char *bang = NULL;
    char q = 0;
    for (const char *p = s; *p && !bang; p++) {
      if (q)
        q = *p == q ? 0 : q;
      else if (*p == '"' || *p == '\'')
        q = *p;
      else if (*p == '!')
        bang = p;
    }
    ys__tok k;
    if (!bang || ys__tok_split(bang + 1, &k, 1) != 1 || !ys__tok_is(&k, key))
      continue;
    ys__tok v[2];
    *nval = ys__tok_split(s, v, 2);
    *value = v[0];
    return (long)i;
  }
  return -1;
}

int ys__need_key(const ys__lines *l, const char *path, const char *key, ys__tok *value, long *line,
                 ys_diag *d)
{
  size_t nval;
  const long i = ys__find_openfast_key(l, key, value, &nval);
  /* Set on every path: callers read *line only on success, but the
   * compiler cannot see that ys_diag_set() never returns YS_OK here. */
  *line = 0;
  if (i < 0)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, key, "no line with the key '%s'", key);
  *line = i + 1;
  return YS_OK;
}

int ys__read_keys(const ys__lines *l, const char *path, ys__key_finder find, const ys__key_spec *ks,
                  size_t n, void *base, ys_diag *d)
{
  for (size_t k = 0; k < n; k++, ks++) {
    ys__value *out = (ys__value *)((char *)base + ks->offset);
    out->v = 0.0;
    out->line = 0;
    ys__tok t;
    size_t nval = 0;
    const long i = find(l, ks->key, &t, &nval);
    if (i < 0) {
      if (ks->flags & YS__KS_OPTIONAL)
        continue;
      return ys_diag_set(d, YS_ERR_PARSE, path, 0, ks->key, "no line with the key '%s'", ks->key);
    }
    const long line = i + 1;
    if (nval != 1)
      return ys_diag_set(d, YS_ERR_PARSE, path, line, ks->key, "expected one value, found %zu",
                         nval);
    double x;
    int rc = ys__tok_number(&t, path, line, ks->key, &x, d);
    if (rc != YS_OK)
      return rc;
    if ((ks->flags & YS__KS_INT) && x != floor(x))
      return ys_diag_set(d, YS_ERR_PARSE, path, line, ks->key, "'%.*s' is not an integer",
                         YS__TOKF(&t));
    const int lo_ok = (ks->flags & YS__KS_LO_OPEN) ? x > ks->lo : x >= ks->lo;
    if (!lo_ok || !(x <= ks->hi))
      return ys_diag_set(d, YS_ERR_RANGE, path, line, ks->key, "%g is outside %s%g, %g]", x,
                         (ks->flags & YS__KS_LO_OPEN) ? "(" : "[", ks->lo, ks->hi);
    out->v = (ks->flags & YS__KS_DEGREES) ? ys_angle_rad(x) : x;
    out->line = line;
  }
  return YS_OK;
}

/* --------------------------------------------------------------- tables */

/* Moves *i to the next table row at or after *i. Comment lines are skipped
 * anywhere and blank lines before the first row; a blank line inside the
 * table or the end of the file before n rows means the count is wrong, so the
 * diagnostic names the count key on its line. */
int ys__next_row(const ys__lines *l, const char *path, size_t *i, size_t k, size_t n,
                 const char *count_key, long count_line, ys_diag *d)
{
  for (; *i < l->n; (*i)++) {
    const char *s = l->line[*i];
    if (ys__line_comment(s))
      continue;
    if (!ys__line_blank(s))
      return YS_OK;
    if (k > 0)
      return ys_diag_set(d, YS_ERR_PARSE, path, count_line, count_key,
                         "the table has %zu rows, not %zu: line %zu is blank", k, n, *i + 1);
  }
  return ys_diag_set(d, YS_ERR_PARSE, path, count_line, count_key,
                     "the table has %zu rows, not %zu: the file ends", k, n);
}

/* Parses the first ncol numbers of table row k (0-based, of n) at line index
 * i; extra columns are ignored. */
int ys__row_numbers(const ys__lines *l, const char *path, size_t i, size_t ncol,
                    const char *const *col, size_t k, size_t n, const char *count_key, double *v,
                    ys_diag *d)
{
  ys__tok t[YS__MAX_COLS];
  const long line = (long)i + 1;
  const size_t nt = ys__tok_split(l->line[i], t, ncol);
  for (size_t c = 0; c < ncol; c++) {
    if (c >= nt)
      return ys_diag_set(d, YS_ERR_PARSE, path, line, col[c],
                         "row %zu of %zu has %zu columns, %zu needed", k + 1, n, nt, ncol);
    switch (ys__parse_number(t[c].p, t[c].n, &v[c])) {
    case 0: break;
    case YS__NUM_NONFINITE:
      return ys_diag_set(d, YS_ERR_NONFINITE, path, line, col[c],
                         "'%.*s' is not a finite number (row %zu of %zu)", YS__TOKF(&t[c]), k + 1,
                         n);
    default:
      return ys_diag_set(d, YS_ERR_PARSE, path, line, col[c],
                         "'%.*s' is not a number (row %zu of the %zu that %s asks for)",
                         YS__TOKF(&t[c]), k + 1, n, count_key);
    }
  }
  return YS_OK;
}

/* A count that is too small leaves numeric rows after the table, which the
 * model would silently lose. What follows a full table in AirfoilInfo is a
 * comment, the end of the file or the next table's "value Key" lines. */
int ys__check_no_extra_row(const ys__lines *l, const char *path, size_t i, size_t ncol, size_t n,
                           const char *count_key, long count_line, ys_diag *d)
{
  for (; i < l->n; i++) {
    const char *s = l->line[i];
    if (ys__line_comment(s) || ys__line_blank(s))
      continue;
    ys__tok t[YS__MAX_COLS];
    if (ys__tok_split(s, t, ncol) < ncol)
      return YS_OK;
    for (size_t c = 0; c < ncol; c++) {
      double x;
      if (ys__parse_number(t[c].p, t[c].n, &x) == YS__NUM_SYNTAX)
        return YS_OK;
    }
    return ys_diag_set(d, YS_ERR_PARSE, path, count_line, count_key,
                       "the table has more than %zu rows: line %zu is another row", n, i + 1);
  }
  return YS_OK;
}
