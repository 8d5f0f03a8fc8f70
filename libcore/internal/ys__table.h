/* ys__table.h: a table shaped by hand (table.c), for what fills one without
 * a job: the table's files (table_netcdf.c) and the programs and tests of
 * this tree (bench's stand-in table). In-tree only, through
 * yawsweep::core_internal; not part of the public API. */
#ifndef YS__TABLE_H
#define YS__TABLE_H

#include <stddef.h>

#include "yawsweep/table.h"

/* Shapes an empty table of n[a] values along each axis a (YS_AXIS_MAP's
 * order): the axes allocated (values NAN), every cell NAN with status not
 * computed, every reference likewise, the turbine's values NAN.
 * @retval YS_OK, YS_ERR_INVAL (an axis of length 0), YS_ERR_NOMEM */
int ys__table_alloc(ys_table *t, const size_t n[YS_N_AXES]);

/* A table's source files as sha256sum prints them: one line
 * "<sha256>  <path>\n" each, in their order (the NetCDF attribute
 * turbine_sources, the CSV header; `sha256sum -c` checks the files
 * against it). malloc'd, "" for none; NULL when out of memory. */
char *ys__sources_format(const ys_source *v, size_t n);

/* The list that text holds (as ys__sources_format() writes it; a last
 * line without its line break is taken too). *v is malloc'd (NULL for
 * none). `where` names the input, `field` the attribute.
 * @retval YS_OK, YS_ERR_PARSE (d names the line and what is wrong),
 *         YS_ERR_NOMEM */
int ys__sources_parse(const char *text, ys_source **v, size_t *n, const char *where,
                      const char *field, ys_diag *d);

#endif
