/* yawsweep/job.h: a sweep job: turbine, model settings, hub wind speed and the
 * grid axes shear x veer x yaw x gain, read from a YAML job file. */
#ifndef YAWSWEEP_JOB_H
#define YAWSWEEP_JOB_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/solve.h"
#include "yawsweep/status.h"
#include "yawsweep/turbine.h"

#ifdef __cplusplus
extern "C" {
#endif

#define YS_MAX_AXIS_LEN 100000

/* One grid axis: strictly increasing, finite values in SI/radians inside
 * (degrees in files). */
typedef struct ys_axis {
  size_t n;
  double *v;
} ys_axis;

typedef struct ys_job {
  char name[128];          /* job id on the bus, [A-Za-z0-9_.-]+ */
  char turbine_spec[1024]; /* "builtin" or the turbine YAML path as resolved */
  ys_turbine turbine;      /* loaded */
  ys_model model;          /* induction, resolution, rotor-speed mode, u_hub */
  ys_axis shear;           /* power-law exponent, - */
  ys_axis veer;            /* veer across the rotor, rad */
  ys_axis yaw;             /* hub-height yaw misalignment, rad, in (-pi/2, pi/2) */
  ys_axis gain;            /* yawed gain: relative k, or absolute N m/(rad/s)^2 */
  int gain_relative;       /* 1: gain axis holds k = K_gamma/K_0 */
  char output[1024];       /* NetCDF table path ("" = <name>.nc) */
  char csv_output[1024];   /* CSV export path, "" = none */
} ys_job;

/* Reads and validates a job file; relative paths (turbine, outputs) are
 * resolved against the job file's folder. Every key is checked; an unknown
 * key, a malformed value, an axis out of range or a grid over `max_points`
 * points (0 = no limit) is an error naming the key and line.
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM */
int ys_job_load_yaml(const char *path, ys_job *out, ys_diag *d);

/* The built-in demo job (builtin turbine, a small paper-like grid). */
int ys_job_demo(ys_job *out);

void ys_job_free(ys_job *job);

/* Number of grid points n_shear * n_veer * n_yaw * n_gain. */
size_t ys_job_points(const ys_job *job);

/* Hash of everything that determines the table's values: turbine hash,
 * model settings and the four axes. Two jobs with equal hashes make equal
 * tables; a journal or table from a different hash must not be mixed in. */
uint64_t ys_job_hash(const ys_job *job);

/* Absolute yawed gain K_gamma for gain index ig. */
double ys_job_gain_abs(const ys_job *job, size_t ig);

#ifdef __cplusplus
}
#endif
#endif
