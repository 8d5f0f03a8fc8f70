/* yaml.c: the one YAML reader of the job and turbine files: size and nesting
 * limits checked before libyaml sees a file, one document a file, the same
 * diagnostic for the same syntax error in either kind of file, and the
 * typed getters both schemas (job_yaml.c, turbine_yaml.c) read with, under
 * one rule for numbers (ys__yaml.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "ys__sources.h"
#include "ys__yaml.h"

int ys__yaml_precheck(FILE *f, const char *path, ys_diag *d)
{
  size_t n = 0;
  long line = 1;
  int depth = 0, c;
  char quote = 0;
  while ((c = getc(f)) != EOF) {
    if (++n > YS__YAML_MAX_BYTES)
      return ys_diag_set(d, YS_ERR_RANGE, path, 0, "", "the file is larger than %u bytes",
                         YS__YAML_MAX_BYTES);
    if (c == '\n') {
      line++;
      quote = 0; /* plain multi-line quoted scalars are not used in these files */
    } else if (quote) {
      if (c == quote)
        quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = (char)c;
    } else if (c == '#') {
      while ((c = getc(f)) != EOF && c != '\n')
        n++;
      line++;
    } else if (c == '[' || c == '{') {
      if (++depth > YS__YAML_MAX_DEPTH)
        return ys_diag_set(d, YS_ERR_RANGE, path, line, "",
                           "collections nest deeper than %d levels", YS__YAML_MAX_DEPTH);
    } else if ((c == ']' || c == '}') && depth > 0) {
      depth--;
    }
  }
  if (ferror(f))
    return ys_diag_set(d, YS_ERR_IO, path, 0, "", "read error");
  rewind(f);
  return YS_OK;
}

static int syntax_error(const yaml_parser_t *p, const char *path, ys_diag *d)
{
  if (p->error == YAML_MEMORY_ERROR)
    return ys_diag_set(d, YS_ERR_NOMEM, path, 0, "", "out of memory parsing YAML");
  if (p->error == YAML_READER_ERROR)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "", "%s at byte %zu",
                       p->problem ? p->problem : "unreadable text", p->problem_offset);
  if (p->context)
    return ys_diag_set(d, YS_ERR_PARSE, path, (long)p->problem_mark.line + 1, "",
                       "YAML syntax: %s (%s, line %ld)", p->problem ? p->problem : "error",
                       p->context, (long)p->context_mark.line + 1);
  return ys_diag_set(d, YS_ERR_PARSE, path, (long)p->problem_mark.line + 1, "", "YAML syntax: %s",
                     p->problem ? p->problem : "error");
}

int ys__yaml_load(const char *path, const char *what, yaml_document_t *doc, ys_diag *d)
{
  memset(doc, 0, sizeof(*doc));
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return ys_diag_set(d, YS_ERR_IO, path, 0, "", "cannot open: %s", strerror(errno));
  int rc = ys__yaml_precheck(f, path, d);
  if (rc != YS_OK)
    goto fail_precheck;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    rc = ys_diag_set(d, YS_ERR_NOMEM, path, 0, "", "out of memory parsing YAML");
    goto fail_precheck;
  }
  /* The bytes libyaml parses are the bytes hashed for a turbine's list of
   * sources: the file is read whole (precheck bounded its size). */
  struct stat st;
  size_t size = YS__YAML_MAX_BYTES;
  if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
      (uintmax_t)st.st_size < size)
    size = (size_t)st.st_size;
  unsigned char *buf = malloc(size + 1);
  if (buf == NULL) {
    rc = YS_ERR_NOMEM;
    goto fail_buf;
  }
  const size_t n = fread(buf, 1, size + 1, f);
  if (ferror(f) || n > size) {
    rc = ys_diag_set(d, YS_ERR_IO, path, 0, "", "read error (or the file grew while read)");
    goto fail_read;
  }
  if ((rc = ys__sources_note(path, buf, n, d)) != YS_OK)
    goto fail_read;
  yaml_parser_set_input_string(&parser, buf, n);
  if (!yaml_parser_load(&parser, doc)) {
    rc = syntax_error(&parser, path, d);
    goto fail_load;
  }
  if (yaml_document_get_root_node(doc) == NULL) {
    rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, "", "the file holds no YAML document");
    goto fail_doc;
  }
  /* One document a file: a second one would be silently ignored. */
  yaml_document_t extra;
  if (!yaml_parser_load(&parser, &extra)) {
    rc = syntax_error(&parser, path, d);
    goto fail_doc;
  }
  const yaml_node_t *extra_root = yaml_document_get_root_node(&extra);
  const long extra_line = extra_root ? (long)extra_root->start_mark.line + 1 : 0;
  yaml_document_delete(&extra);
  if (extra_root != NULL) {
    rc = ys_diag_set(d, YS_ERR_PARSE, path, extra_line, "",
                     "a second YAML document; a %s file holds one", what);
    goto fail_doc;
  }
  yaml_parser_delete(&parser);
  free(buf);
  fclose(f);
  return YS_OK;

fail_doc:
  yaml_document_delete(doc);
  memset(doc, 0, sizeof(*doc));
fail_load:
fail_read:
  free(buf);
fail_buf:
  yaml_parser_delete(&parser);
fail_precheck:
  fclose(f);
  return rc;
}

/* ---- the schema reader -------------------------------------------------- */

long ys__yaml_line(const yaml_node_t *n)
{
  return n ? (long)n->start_mark.line + 1 : 0;
}

const char *ys__yaml_kind(const yaml_node_t *n)
{
  switch (n ? n->type : YAML_NO_NODE) {
  case YAML_SCALAR_NODE: return "a single value";
  case YAML_SEQUENCE_NODE: return "a list";
  case YAML_MAPPING_NODE: return "a mapping";
  default: return "nothing";
  }
}

static const char *scalar(const yaml_node_t *n)
{
  return (const char *)n->data.scalar.value;
}

int ys__yaml_is_null(const yaml_node_t *n)
{
  if (n == NULL)
    return 1;
  if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
    return 0;
  const char *s = scalar(n);
  return !*s || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") || !strcmp(s, "NULL");
}

size_t ys__yaml_len(const yaml_node_t *n)
{
  return (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
}

yaml_node_t *ys__yaml_node(const ys__yaml_reader *r, int id)
{
  return yaml_document_get_node(r->doc, id);
}

int ys__yaml_error(const ys__yaml_reader *r, int status, const yaml_node_t *n, const char *field,
                   const char *fmt, ...)
{
  char msg[sizeof(((ys_diag *)0)->msg)];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof(msg), fmt, ap);
  va_end(ap);
  return ys_diag_set(r->d, status, r->path, ys__yaml_line(n), field, "%s", msg);
}

static const char *got(const yaml_node_t *n)
{
  return ys__yaml_is_null(n) ? "nothing" : ys__yaml_kind(n);
}

int ys__yaml_text(const ys__yaml_reader *r, const yaml_node_t *n, const char *field, const char **s)
{
  if (n == NULL || n->type != YAML_SCALAR_NODE)
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected a single value, got %s", got(n));
  *s = scalar(n);
  /* A "\0" escape would cut the text short without anyone seeing it. */
  if (strlen(*s) != n->data.scalar.length)
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "contains a NUL character");
  return YS_OK;
}

int ys__yaml_string(const ys__yaml_reader *r, const yaml_node_t *n, const char *field, char *buf,
                    size_t len)
{
  if (n == NULL || n->type != YAML_SCALAR_NODE || ys__yaml_is_null(n))
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected a string, got %s", got(n));
  const char *s;
  int rc = ys__yaml_text(r, n, field, &s);
  if (rc != YS_OK)
    return rc;
  if (n->data.scalar.length >= len)
    return ys__yaml_error(r, YS_ERR_RANGE, n, field, "longer than %zu characters", len - 1);
  memcpy(buf, s, n->data.scalar.length + 1);
  return YS_OK;
}

int ys__yaml_number(const ys__yaml_reader *r, const yaml_node_t *n, const char *field, double *out)
{
  if (n == NULL || n->type != YAML_SCALAR_NODE || ys__yaml_is_null(n))
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected a number, got %s", got(n));
  const char *s = scalar(n);
  if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
    return ys__yaml_error(r, YS_ERR_PARSE, n, field,
                          "expected a number, got the quoted string '%.60s' (write a number "
                          "without quotes)",
                          s);
  const char *t = (*s == '+' || *s == '-') ? s + 1 : s;
  if (!strcasecmp(t, ".nan") || !strcasecmp(t, ".inf"))
    return ys__yaml_error(r, YS_ERR_NONFINITE, n, field, "'%.60s' is not a finite number", s);
  char *end;
  errno = 0;
  const double v = strtod(s, &end);
  if (end == s || *end != '\0')
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected a number, got '%.60s'", s);
  if (!isfinite(v))
    return ys__yaml_error(r, YS_ERR_NONFINITE, n, field, "'%.60s' is not a finite number", s);
  if (errno == ERANGE && fabs(v) > 1.0)
    return ys__yaml_error(r, YS_ERR_RANGE, n, field, "'%.60s' is outside the range of a double", s);
  *out = v == 0.0 ? 0.0 : v;
  return YS_OK;
}

int ys__yaml_int(const ys__yaml_reader *r, const yaml_node_t *n, const char *field, long lo,
                 long hi, long *out)
{
  if (n == NULL || n->type != YAML_SCALAR_NODE || ys__yaml_is_null(n) ||
      n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected an integer, got %s",
                          n != NULL && n->type == YAML_SCALAR_NODE && !ys__yaml_is_null(n)
                              ? "a quoted string"
                              : got(n));
  const char *s = scalar(n);
  char *end;
  errno = 0;
  const long v = strtol(s, &end, 10);
  if (end == s || *end != '\0')
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected an integer, got '%.60s'", s);
  if (errno == ERANGE || v < lo || v > hi)
    return ys__yaml_error(r, YS_ERR_RANGE, n, field, "%.60s is outside [%ld, %ld]", s, lo, hi);
  *out = v;
  return YS_OK;
}

int ys__yaml_list(const ys__yaml_reader *r, const yaml_node_t *n, const char *field,
                  const char *what)
{
  if (n == NULL || n->type != YAML_SEQUENCE_NODE)
    return ys__yaml_error(r, YS_ERR_PARSE, n, field, "expected a list (%s), got %s", what, got(n));
  return YS_OK;
}

int ys__yaml_keys(const ys__yaml_reader *r, yaml_node_t *n, const char *prefix, const char *what,
                  ys__yaml_key *keys, size_t nkeys)
{
  if (n == NULL || n->type != YAML_MAPPING_NODE)
    return ys__yaml_error(r, YS_ERR_PARSE, n, prefix[0] ? prefix : what,
                          "expected a mapping of keys, got %s", got(n));
  char field[160];
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    yaml_node_t *k = ys__yaml_node(r, pr->key);
    yaml_node_t *v = ys__yaml_node(r, pr->value);
    if (k == NULL || v == NULL || k->type != YAML_SCALAR_NODE)
      return ys__yaml_error(r, YS_ERR_PARSE, k, prefix, "a key must be a plain name");
    snprintf(field, sizeof(field), "%s%s%s", prefix, prefix[0] ? "." : "", scalar(k));
    size_t i = 0;
    while (i < nkeys && strcmp(keys[i].name, scalar(k)) != 0)
      i++;
    if (i == nkeys) {
      char known[512];
      size_t used = 0;
      for (size_t j = 0; j < nkeys && used < sizeof(known); j++) {
        const int w =
            snprintf(known + used, sizeof(known) - used, "%s%s", j ? ", " : "", keys[j].name);
        used += w > 0 ? (size_t)w : 0;
      }
      return ys__yaml_error(r, YS_ERR_PARSE, k, field, "unknown key (known: %s)", known);
    }
    if (keys[i].value)
      return ys__yaml_error(r, YS_ERR_PARSE, k, field, "duplicate key (first on line %ld)",
                            keys[i].line);
    keys[i].value = v;
    keys[i].line = ys__yaml_line(k);
  }
  return YS_OK;
}
