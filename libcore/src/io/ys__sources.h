/* ys__sources.h: the files a turbine is read from, with their SHA-256
 * (sources.c). Not part of the public API.
 *
 * A turbine's loader reads through several layers of parsers (a YAML file,
 * an OpenFAST deck's .fst, ElastoDyn, AeroDyn, the blade and airfoil
 * files, ServoDyn, the DISCON; a windIO file) that know nothing of one
 * another. Rather than thread a list through each, the loader opens a
 * recording for its thread (ys__sources_begin) and the two functions that
 * read files for it, ys__lines_read() and ys__yaml_load(), note each file
 * they read there, with the hash of the very bytes they parse. Outside a
 * recording (a job file, a profile) nothing is noted. */
#ifndef YS__SOURCES_H
#define YS__SOURCES_H

#include <stddef.h>

#include "yawsweep/status.h"
#include "yawsweep/turbine.h"

typedef struct ys__sources {
  size_t n, cap;
  ys_source *v;
  struct ys__sources *outer; /* the recording this one interrupts, if any */
} ys__sources;

/* Starts recording this thread's file reads into *s (zeroed here). */
void ys__sources_begin(ys__sources *s);
/* Stops the recording *s (the one begun last on this thread). */
void ys__sources_end(ys__sources *s);
/* Frees what *s holds. */
void ys__sources_free(ys__sources *s);

/* Notes `path` read as data[0..n) in the thread's recording; a path noted
 * before is not noted again. A path longer than YS_SOURCE_PATH_LEN - 1 is
 * kept as "..." and its end, control characters as '?'. No recording:
 * nothing, YS_OK.
 * @retval YS_OK, YS_ERR_RANGE (more than YS_SOURCES_MAX files; d says so),
 *         YS_ERR_NOMEM (also a hash OpenSSL cannot compute) */
int ys__sources_note(const char *path, const void *data, size_t n, ys_diag *d);

/* Hex SHA-256 of data[0..n) into hex[65]. @retval YS_OK, YS_ERR_NOMEM */
int ys__sha256_hex(const void *data, size_t n, char hex[65]);

#endif
