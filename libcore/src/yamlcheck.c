/* yamlcheck.c: size and nesting limits checked before libyaml sees a file. */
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
