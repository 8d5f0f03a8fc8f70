/* table.c: the lookup table a sweep fills, in memory: shape, the cells of
 * a pair (one inflow: shear, veer and wind speed), the count of filled cells. Its files are written
 * and read by table_netcdf.c (NetCDF-4) and table_csv.c (the CSV export). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/table.h"
#include "ys__axis.h"
#include "ys__cell.h"
#include "ys__table.h"

size_t ys_table_points(const ys_table *t)
{
  return ys_table_pairs(t) * t->n_yaw * t->n_gain;
}

void ys_table_free(ys_table *t)
{
  if (t == NULL)
    return;
#define FREE_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm) free(t->name);
  YS_AXIS_MAP(FREE_AXIS)
#undef FREE_AXIS
  free(t->cells);
  free(t->filled);
  free(t->ref);
  free(t->sources);
  memset(t, 0, sizeof(*t));
}

double *ys__table_axis(const ys_table *t, int a, size_t *n)
{
  switch (a) {
#define AXIS_CASE(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  case YS_AXIS_ID_##name: *n = t->n_##name; return t->name;
    YS_AXIS_MAP(AXIS_CASE)
#undef AXIS_CASE
  }
  *n = 0;
  return NULL;
}

/* Shapes an empty table: every value NAN, every status not computed. */
int ys__table_alloc(ys_table *t, const size_t n[YS_N_AXES])
{
  memset(t, 0, sizeof(*t));
  size_t pairs = 1, points = 1;
  for (int a = 0; a < YS_N_AXES; a++) {
    if (n[a] == 0)
      return YS_ERR_INVAL;
    points *= n[a];
    if (a < YS_AXIS_ID_yaw)
      pairs *= n[a];
  }
  int ok = 1;
#define ALLOC_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                     \
  t->n_##name = n[YS_AXIS_ID_##name];                                                              \
  if ((t->name = malloc(t->n_##name * sizeof(double))) == NULL)                                    \
    ok = 0;                                                                                        \
  else                                                                                             \
    for (size_t i = 0; i < t->n_##name; i++)                                                       \
      t->name[i] = NAN;
  YS_AXIS_MAP(ALLOC_AXIS)
#undef ALLOC_AXIS
  t->cells = malloc(points * sizeof(ys_cell));
  t->filled = calloc(points, 1);
  t->ref = malloc(pairs * sizeof(ys_cell));
  if (!ok || !t->cells || !t->filled || !t->ref) {
    ys_table_free(t);
    return YS_ERR_NOMEM;
  }
  for (size_t i = 0; i < points; i++)
    ys__cell_set_empty(&t->cells[i]);
  for (size_t i = 0; i < pairs; i++)
    ys__cell_set_empty(&t->ref[i]);
  t->rotor_diameter = t->hub_height = t->rated_power = t->gearbox_ratio = t->tilt = t->cone = NAN;
  return YS_OK;
}

int ys_table_init(ys_table *t, const ys_job *job)
{
  if (t == NULL || job == NULL)
    return YS_ERR_INVAL;
  const size_t n[YS_N_AXES] = {
#define AXIS_LEN(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm) job->name.n,
      YS_AXIS_MAP(AXIS_LEN)
#undef AXIS_LEN
  };
  int rc = ys__table_alloc(t, n);
  if (rc != YS_OK)
    return rc;
#define COPY_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  memcpy(t->name, job->name.v, t->n_##name * sizeof(double));
  YS_AXIS_MAP(COPY_AXIS)
#undef COPY_AXIS
  t->gain_relative = job->gain_relative;
  snprintf(t->job_name, sizeof(t->job_name), "%s", job->name);
  snprintf(t->turbine_name, sizeof(t->turbine_name), "%s", job->turbine.name);
  t->turbine_hash = ys_turbine_hash(&job->turbine);
  t->job_hash = ys_job_hash(job);
  ys_induction_describe(&job->model, t->induction, sizeof(t->induction));
  ys_speed_describe(&job->model, t->rotor_speed, sizeof(t->rotor_speed));
  snprintf(t->model_name, sizeof(t->model_name), "%s", ys_model_name(&job->model));
  ys_skew_describe(&job->model, t->skew, sizeof(t->skew));
  snprintf(t->momentum, sizeof(t->momentum), "%s", ys_momentum_describe(&job->model));
  snprintf(t->controller, sizeof(t->controller), "%s%s", ys_controller_describe(&job->model),
           job->model.controller == YS_CONTROLLER_FULL && !job->model.peak_shaving ? ":no_ps" : "");
  snprintf(t->geometry, sizeof(t->geometry), "%s", ys_geometry_describe(&job->model));
  ys_bem_describe(&job->model, t->bem, sizeof(t->bem));
  t->n_radial = job->model.n_radial;
  t->n_azimuth = job->model.n_azimuth;
  t->k0 = job->turbine.k0;
  t->pitch = isnan(job->model.pitch) ? job->turbine.pitch : job->model.pitch;
  t->xtol_rel = job->model.xtol_rel;
  t->maxeval = job->model.maxeval;
  const ys_turbine *tu = &job->turbine;
  t->rotor_diameter = 2.0 * tu->r_tip;
  t->hub_height = tu->z_hub;
  t->rated_power = tu->rated_power > 0.0 ? tu->rated_power : NAN; /* 0: unknown */
  t->gearbox_ratio = tu->gearbox_ratio > 0.0 ? tu->gearbox_ratio : NAN;
  t->tilt = tu->tilt;
  t->cone = tu->precone;
  if ((rc = ys_table_set_sources(t, tu->sources, tu->n_sources)) != YS_OK) {
    ys_table_free(t);
    return rc;
  }
  return YS_OK;
}

int ys_table_set_sources(ys_table *t, const ys_source *src, size_t n)
{
  if (t == NULL || (n > 0 && src == NULL) || n > YS_SOURCES_MAX)
    return YS_ERR_INVAL;
  ys_source *v = NULL;
  if (n > 0) {
    if ((v = malloc(n * sizeof(*v))) == NULL)
      return YS_ERR_NOMEM;
    memcpy(v, src, n * sizeof(*v));
  }
  free(t->sources);
  t->sources = v;
  t->n_sources = n;
  return YS_OK;
}

int ys_table_set_pair(ys_table *t, size_t p, const ys_cell *cells, const ys_cell *ref)
{
  /* The whole run of the pair's yaws (cells may be the table's own). */
  return t == NULL ? YS_ERR_INVAL : ys_table_set_yaws(t, p, 0, t->n_yaw, cells, ref);
}

int ys_table_set_yaws(ys_table *t, size_t p, size_t yaw_begin, size_t yaw_end, const ys_cell *cells,
                      const ys_cell *ref)
{
  if (t == NULL || cells == NULL || ref == NULL)
    return YS_ERR_INVAL;
  if (p >= ys_table_pairs(t) || yaw_begin >= yaw_end || yaw_end > t->n_yaw)
    return YS_ERR_RANGE;
  const size_t i0 = (p * t->n_yaw + yaw_begin) * t->n_gain;
  const size_t n = (yaw_end - yaw_begin) * t->n_gain;
  memmove(&t->cells[i0], cells, n * sizeof(ys_cell)); /* cells may be the table's own */
  memset(&t->filled[i0], 1, n);
  /* ys_table_set_pair() is the whole run: a pair stored in pieces is the
   * table a pair stored whole is. */
  ys_cell *r = &t->ref[p];
  *r = *ref;
  ys__cell_as_reference(r);
  return YS_OK;
}

size_t ys_table_filled_count(const ys_table *t)
{
  size_t k = 0;
  const size_t n = ys_table_points(t);
  for (size_t i = 0; i < n; i++)
    k += t->filled[i] != 0;
  return k;
}

char *ys__sources_format(const ys_source *v, size_t n)
{
  size_t len = 1;
  for (size_t i = 0; i < n; i++)
    len += 64 + 2 + strlen(v[i].path) + 1;
  char *s = malloc(len), *p = s;
  if (s == NULL)
    return NULL;
  *p = '\0';
  for (size_t i = 0; i < n; i++)
    p += sprintf(p, "%s  %s\n", v[i].sha256, v[i].path);
  return s;
}

int ys__sources_parse(const char *text, ys_source **out, size_t *n_out, const char *where,
                      const char *field, ys_diag *d)
{
  *out = NULL;
  *n_out = 0;
  size_t n = 0;
  for (const char *p = text; *p; p++)
    n += *p == '\n' || p[1] == '\0';
  if (n == 0)
    return YS_OK;
  if (n > YS_SOURCES_MAX)
    return ys_diag_set(d, YS_ERR_PARSE, where, 0, field, "%zu lines, at most %d", n,
                       YS_SOURCES_MAX);
  ys_source *v = calloc(n, sizeof(*v));
  if (v == NULL)
    return YS_ERR_NOMEM;
  const char *p = text;
  for (size_t i = 0; i < n; i++) {
    const char *e = strchr(p, '\n');
    const size_t len = e ? (size_t)(e - p) : strlen(p);
    char f[64];
    snprintf(f, sizeof(f), "%s line %zu", field, i + 1);
    if (len < 67 || p[64] != ' ' || p[65] != ' ' || len - 66 >= sizeof(v[i].path)) {
      free(v);
      return ys_diag_set(d, YS_ERR_PARSE, where, 0, f,
                         "needs '<64 hex digits of SHA-256>  <path>' with a path of at most "
                         "%zu bytes",
                         sizeof(v[i].path) - 1);
    }
    memcpy(v[i].sha256, p, 64);
    v[i].sha256[64] = '\0';
    memcpy(v[i].path, p + 66, len - 66);
    v[i].path[len - 66] = '\0';
    int rc = ys_source_check(&v[i], i, where, field, d);
    if (rc != YS_OK) {
      free(v);
      return ys_diag_set(d, YS_ERR_PARSE, where, 0, f,
                         "needs '<64 lowercase hex digits>  <path without control characters>'");
    }
    p = e ? e + 1 : p + len;
  }
  *out = v;
  *n_out = n;
  return YS_OK;
}
