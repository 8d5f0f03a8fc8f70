/* job.c: sweep jobs in memory: the built-in demo job, copy and release,
 * the point count, and the job hash that ties a table to the inputs that
 * made it. The job file is read by job_yaml.c, the axes by axis.c. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/job.h"
#include "ys__axis.h"
#include "ys__job.h"
#include "ys__util.h"

static int axis_set(ys_axis *a, size_t n, const double *v, int angle)
{
  a->v = malloc(n * sizeof(double));
  if (a->v == NULL)
    return YS_ERR_NOMEM;
  for (size_t i = 0; i < n; i++)
    a->v[i] = angle ? ys_angle_rad(v[i]) : v[i];
  a->n = n;
  return YS_OK;
}

int ys_job_demo(ys_job *out)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  memset(out, 0, sizeof(*out));
  snprintf(out->name, sizeof(out->name), "demo");
  snprintf(out->turbine_spec, sizeof(out->turbine_spec), "builtin");
  snprintf(out->output, sizeof(out->output), "demo.nc");
  ys_model_default(&out->model);
  out->gain_relative = 1;
  /* Fine enough for multilinear lookups within 1e-3 (yawsweep plan with no
   * job file measures it; controllers.plan_examples checks it). */
  static const double shear[] = {0.0, 0.075, 0.15, 0.225, 0.3};
  static const double veer[] = {0.0, 10.0, 20.0};
  static const double gain[] = {0.8, 0.84, 0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.12, 1.16, 1.2};
  double yaw[61];
  for (int i = 0; i < 61; i++)
    yaw[i] = -30.0 + (double)i;
  const double wind_speed[] = {out->model.u_hub};
  int rc;
  if ((rc = axis_set(&out->shear, 5, shear, 0)) != YS_OK ||
      (rc = axis_set(&out->veer, 3, veer, 1)) != YS_OK ||
      (rc = axis_set(&out->wind_speed, 1, wind_speed, 0)) != YS_OK ||
      (rc = axis_set(&out->yaw, 61, yaw, 1)) != YS_OK ||
      (rc = axis_set(&out->gain, 11, gain, 0)) != YS_OK ||
      (rc = ys_turbine_builtin(&out->turbine)) != YS_OK) {
    ys_job_free(out);
    return rc;
  }
  return YS_OK;
}

void ys_job_free(ys_job *job)
{
  if (job == NULL)
    return;
#define FREE_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  ys_axis_free(&job->name);
  YS_AXIS_MAP(FREE_AXIS)
#undef FREE_AXIS
  ys_turbine_free(&job->turbine);
  memset(job, 0, sizeof(*job));
}

int ys_job_copy(ys_job *dst, const ys_job *src)
{
  if (dst == NULL || src == NULL || dst == src)
    return YS_ERR_INVAL;
  *dst = *src;
#define FORGET_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                    \
  dst->name.v = NULL;                                                                              \
  dst->name.n = 0;
  YS_AXIS_MAP(FORGET_AXIS)
#undef FORGET_AXIS
  memset(&dst->turbine, 0, sizeof(dst->turbine));
  int rc = ys_turbine_copy(&dst->turbine, &src->turbine);
#define COPY_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  if (rc == YS_OK)                                                                                 \
    rc = ys__axis_copy(&dst->name, &src->name);
  YS_AXIS_MAP(COPY_AXIS)
#undef COPY_AXIS
  if (rc != YS_OK) {
    ys_job_free(dst);
    return YS_ERR_NOMEM;
  }
  return YS_OK;
}

ys_axis *ys__job_axis(const ys_job *job, int a)
{
  switch (a) {
#define AXIS_CASE(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  case YS_AXIS_ID_##name: return (ys_axis *)&job->name;
    YS_AXIS_MAP(AXIS_CASE)
#undef AXIS_CASE
  }
  return NULL;
}

size_t ys_job_points(const ys_job *job)
{
  return ys_job_pairs(job) * job->yaw.n * job->gain.n;
}

size_t ys_job_pairs(const ys_job *job)
{
  return job->shear.n * job->veer.n * job->wind_speed.n;
}

void ys_job_pair_split(const ys_job *job, size_t p, size_t *is, size_t *iv, size_t *iw)
{
  const size_t nw = job->wind_speed.n, nv = job->veer.n;
  *iw = p % nw;
  *iv = p / nw % nv;
  *is = p / nw / nv;
}

ys_model ys_job_pair_model(const ys_job *job, size_t p)
{
  ys_model m = job->model;
  m.u_hub = job->wind_speed.v[p % job->wind_speed.n];
  return m;
}

double ys_job_gain_abs(const ys_job *job, size_t ig)
{
  return job->gain_relative ? job->gain.v[ig] * job->turbine.k0 : job->gain.v[ig];
}

static uint64_t fnv_i64(uint64_t h, int64_t v)
{
  return ys__fnv1a(h, &v, sizeof(v));
}

static uint64_t fnv_f64(uint64_t h, double v)
{
  return ys__fnv1a(h, &v, sizeof(v));
}

/* Bumped whenever what the hash covers changes, so old and new hashes never
 * collide by accident. 5: the wind speed is an axis (and the model's u_hub,
 * its first value, is no longer hashed on its own). 6: the controller
 * (model.controller, and model.peak_shaving under the full one) and the
 * rotor's geometry (model.geometry). 7: region 2 at a wind speed other
 * than 8 m/s is scaled from the canonical solve (docs/model.md 6.2), which
 * changes those cells in their last bits: a journal, a worker or a table of
 * format 6 must not mix with them. 8: Glauert's closure solved by Newton's
 * method on the elements instead of read from a table: its cells change by
 * about 1e-10 in an element's induction at moderate skew (up to 5e-8 next
 * to its high-thrust branch), and by much more above 70 deg of element
 * skew, where the table was wrong (its last row was held at s2 = 63/64).
 * 9: with a skewed closure, an element of the sector BEM whose last step
 * is small against tan phi takes it without evaluating at its end
 * (ys__kernel.h YS__KTAKE), which moves those closures' cells by about
 * 1e-12 of themselves (the normal closure's are unchanged). */
#define JOB_HASH_FORMAT 9

uint64_t ys_job_hash(const ys_job *job)
{
  const ys_model *m = &job->model;
  uint64_t h = YS__FNV_OFFSET;
  h = fnv_i64(h, JOB_HASH_FORMAT);
  h = fnv_i64(h, (int64_t)ys_turbine_hash(&job->turbine));
  /* Only the settings that change values: a field a mode does not read is
   * left out, so e.g. "cos" with a stale speed_value hashes as plain "cos". */
  h = fnv_i64(h, m->induction);
  if (m->induction == YS_INDUCTION_CONSTANT)
    h = fnv_f64(h, m->induction_a);
  else {
    h = fnv_i64(h, m->bem.tangential);
    h = fnv_i64(h, m->bem.drag);
    h = fnv_i64(h, m->bem.tip_loss);
    h = fnv_i64(h, m->bem.hub_loss);
    h = fnv_i64(h, m->skew);
    h = fnv_i64(h, m->bem.momentum);
  }
  h = fnv_i64(h, (int64_t)m->n_radial);
  h = fnv_i64(h, (int64_t)m->n_azimuth);
  h = fnv_i64(h, m->speed_mode);
  if (m->speed_mode == YS_SPEED_RATIO || m->speed_mode == YS_SPEED_MEASURED)
    h = fnv_f64(h, m->speed_value);
  h = fnv_f64(h, isnan(m->pitch) ? job->turbine.pitch : m->pitch);
  h = fnv_f64(h, m->xtol_rel);
  h = fnv_i64(h, m->maxeval);
  h = fnv_i64(h, m->solver);
  h = fnv_i64(h, m->controller);
  if (m->controller == YS_CONTROLLER_FULL)
    h = fnv_i64(h, m->peak_shaving);
  h = fnv_i64(h, m->geometry);
  h = fnv_i64(h, job->gain_relative);
  /* The axes in YS_AXIS_MAP's order: each its length, then its values. */
#define HASH_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  h = fnv_i64(h, (int64_t)job->name.n);                                                            \
  if (job->name.n)                                                                                 \
    h = ys__fnv1a(h, job->name.v, job->name.n * sizeof(double));
  YS_AXIS_MAP(HASH_AXIS)
#undef HASH_AXIS
  return h;
}
