/* ys__yaml.h: checks shared by the YAML readers (job and turbine files). */
#ifndef YS__YAML_H
#define YS__YAML_H

#include <stdio.h>

#include "yawsweep/status.h"

/* Largest YAML file read, bytes, and the deepest flow-collection nesting
 * ([ and {): libyaml's time grows with the square of the nesting depth, so a
 * hostile file of 80 kB of '[' would take seconds; real files nest 3 deep. */
#define YS__YAML_MAX_BYTES (4u << 20)
#define YS__YAML_MAX_DEPTH 32

/* Reads the open file once to check its size and nesting, then rewinds it.
 * @retval YS_OK, YS_ERR_RANGE (d names the file and line), YS_ERR_IO */
int ys__yaml_precheck(FILE *f, const char *path, ys_diag *d);

#endif
