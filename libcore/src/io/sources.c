/* sources.c: the recording of the files a turbine is read from
 * (ys__sources.h), with OpenSSL's SHA-256 (the EVP digest interface). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <openssl/evp.h>

#include "ys__sources.h"

static _Thread_local ys__sources *recording;

void ys__sources_begin(ys__sources *s)
{
  memset(s, 0, sizeof(*s));
  s->outer = recording;
  recording = s;
}

void ys__sources_end(ys__sources *s)
{
  if (recording == s)
    recording = s->outer;
  s->outer = NULL;
}

void ys__sources_free(ys__sources *s)
{
  free(s->v);
  s->v = NULL;
  s->n = s->cap = 0;
}

int ys__sha256_hex(const void *data, size_t n, char hex[65])
{
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  static const char digits[] = "0123456789abcdef";
  if (!EVP_Digest(data, n, md, &len, EVP_sha256(), NULL) || len != 32)
    return YS_ERR_NOMEM;
  for (unsigned i = 0; i < 32; i++) {
    hex[2 * i] = digits[md[i] >> 4];
    hex[2 * i + 1] = digits[md[i] & 15];
  }
  hex[64] = '\0';
  return YS_OK;
}

int ys__sources_note(const char *path, const void *data, size_t n, ys_diag *d)
{
  ys__sources *s = recording;
  if (s == NULL)
    return YS_OK;
  for (size_t i = 0; i < s->n; i++)
    if (strcmp(s->v[i].path, path) == 0)
      return YS_OK;
  if (s->n >= YS_SOURCES_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, path, 0, "", "the turbine reads more than %d files",
                       YS_SOURCES_MAX);
  if (s->n == s->cap) {
    const size_t cap = s->cap ? 2 * s->cap : 8;
    ys_source *v = realloc(s->v, cap * sizeof(*v));
    if (v == NULL)
      return YS_ERR_NOMEM;
    s->v = v;
    s->cap = cap;
  }
  ys_source *e = &s->v[s->n];
  memset(e, 0, sizeof(*e));
  /* The list names every file it can: a path longer than an entry holds
   * keeps its end behind "..." (the file's name), and a control character
   * (which sha256sum's lines cannot hold) becomes '?'. Neither refuses a
   * turbine that loads. */
  const size_t len = strlen(path), room = sizeof(e->path) - 1;
  if (len > room)
    snprintf(e->path, sizeof(e->path), "...%s", path + len - (room - 3));
  else
    snprintf(e->path, sizeof(e->path), "%s", path);
  for (char *p = e->path; *p; p++)
    if ((unsigned char)*p < 0x20 || *p == 0x7f)
      *p = '?';
  if (ys__sha256_hex(data, n, e->sha256) != YS_OK)
    return ys_diag_set(d, YS_ERR_NOMEM, path, 0, "", "cannot compute its SHA-256 (OpenSSL)");
  s->n++;
  return YS_OK;
}
