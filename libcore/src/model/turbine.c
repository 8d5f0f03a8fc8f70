/* turbine.c: turbine storage, validation and hashing, and the dispatch
 * between the built-in turbine and a YAML file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "yawsweep/turbine.h"
#include "ys__util.h"

/* Largest gap, as a fraction of R, between the blade data and either end of
 * the blade span. */
#define BLADE_END_GAP 0.05

int ys_turbine_alloc(ys_turbine *t, size_t n_nodes, size_t n_polars)
{
  if (t == NULL || n_nodes < 2 || n_polars < 1)
    return YS_ERR_INVAL;
  t->node_r = calloc(n_nodes, sizeof(double));
  t->node_chord = calloc(n_nodes, sizeof(double));
  t->node_twist = calloc(n_nodes, sizeof(double));
  t->node_polar = calloc(n_nodes, sizeof(size_t));
  t->node_prebend = calloc(n_nodes, sizeof(double));
  t->node_sweep = calloc(n_nodes, sizeof(double));
  t->polars = calloc(n_polars, sizeof(ys_polar));
  if (!t->node_r || !t->node_chord || !t->node_twist || !t->node_polar || !t->node_prebend ||
      !t->node_sweep || !t->polars) {
    free(t->node_r);
    free(t->node_chord);
    free(t->node_twist);
    free(t->node_polar);
    free(t->node_prebend);
    free(t->node_sweep);
    free(t->polars);
    t->node_r = t->node_chord = t->node_twist = t->node_prebend = t->node_sweep = NULL;
    t->node_polar = NULL;
    t->polars = NULL;
    return YS_ERR_NOMEM;
  }
  t->n_nodes = n_nodes;
  t->n_polars = n_polars;
  return YS_OK;
}

void ys_turbine_free(ys_turbine *t)
{
  if (t == NULL)
    return;
  free(t->node_r);
  free(t->node_chord);
  free(t->node_twist);
  free(t->node_polar);
  free(t->node_prebend);
  free(t->node_sweep);
  free(t->node_crvang);
  if (t->polars)
    for (size_t i = 0; i < t->n_polars; i++)
      ys_polar_free(&t->polars[i]);
  free(t->polars);
  free(t->sources);
  memset(t, 0, sizeof(*t));
}

int ys_turbine_copy(ys_turbine *dst, const ys_turbine *src)
{
  *dst = *src;
  dst->node_r = dst->node_chord = dst->node_twist = dst->node_prebend = dst->node_sweep = NULL;
  dst->node_crvang = NULL;
  dst->node_polar = NULL;
  dst->polars = NULL;
  dst->n_nodes = dst->n_polars = 0;
  dst->sources = NULL;
  dst->n_sources = 0;
  int rc = ys_turbine_alloc(dst, src->n_nodes, src->n_polars);
  if (rc != YS_OK)
    return rc;
  if (src->n_sources > 0) {
    if ((dst->sources = malloc(src->n_sources * sizeof(ys_source))) == NULL) {
      ys_turbine_free(dst);
      return YS_ERR_NOMEM;
    }
    memcpy(dst->sources, src->sources, src->n_sources * sizeof(ys_source));
    dst->n_sources = src->n_sources;
  }
  memcpy(dst->node_r, src->node_r, src->n_nodes * sizeof(double));
  memcpy(dst->node_chord, src->node_chord, src->n_nodes * sizeof(double));
  memcpy(dst->node_twist, src->node_twist, src->n_nodes * sizeof(double));
  memcpy(dst->node_polar, src->node_polar, src->n_nodes * sizeof(size_t));
  if (src->node_prebend)
    memcpy(dst->node_prebend, src->node_prebend, src->n_nodes * sizeof(double));
  if (src->node_sweep)
    memcpy(dst->node_sweep, src->node_sweep, src->n_nodes * sizeof(double));
  if (src->node_crvang) {
    if ((dst->node_crvang = malloc(src->n_nodes * sizeof(double))) == NULL) {
      ys_turbine_free(dst);
      return YS_ERR_NOMEM;
    }
    memcpy(dst->node_crvang, src->node_crvang, src->n_nodes * sizeof(double));
  }
  for (size_t i = 0; i < src->n_polars; i++) {
    if ((rc = ys_polar_copy(&dst->polars[i], &src->polars[i])) != YS_OK) {
      ys_turbine_free(dst);
      return rc;
    }
  }
  return YS_OK;
}

int ys_source_check(const ys_source *s, size_t index, const char *where, const char *field,
                    ys_diag *d)
{
  char f[64];
  const size_t n = strnlen(s->path, sizeof(s->path));
  snprintf(f, sizeof(f), "%s[%zu].path", field, index);
  if (n == 0 || n == sizeof(s->path))
    return ys_diag_set(d, YS_ERR_INVAL, where, 0, f, "needs 1 to %zu bytes", sizeof(s->path) - 1);
  for (size_t i = 0; i < n; i++)
    if ((unsigned char)s->path[i] < 0x20 || s->path[i] == 0x7f)
      return ys_diag_set(d, YS_ERR_INVAL, where, 0, f, "holds a control character at byte %zu", i);
  snprintf(f, sizeof(f), "%s[%zu].sha256", field, index);
  for (size_t i = 0; i < 64; i++) {
    const char c = s->sha256[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')))
      return ys_diag_set(d, YS_ERR_INVAL, where, 0, f, "needs 64 lowercase hex digits");
  }
  if (s->sha256[64] != '\0')
    return ys_diag_set(d, YS_ERR_INVAL, where, 0, f, "needs 64 lowercase hex digits");
  return YS_OK;
}

static int check_scalar(ys_diag *d, const char *where, const char *field, double v, double lo,
                        int lo_open, double hi)
{
  if (!isfinite(v))
    return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, field, "must be a finite number");
  if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, field, "%g is outside %s%g, %g]", v,
                       lo_open ? "(" : "[", lo, hi);
  return YS_OK;
}

/* The blade nodes (at least two, the polars named): finite, inside the
 * hub and tip radii, strictly increasing, positive chords, and from near
 * the hub to near the tip. */
static int check_blade(const ys_turbine *t, const char *where, ys_diag *d)
{
  const double tol = 1e-6 * t->r_tip;
  for (size_t i = 0; i < t->n_nodes; i++) {
    const double r = t->node_r[i], c = t->node_chord[i], tw = t->node_twist[i];
    if (!isfinite(r) || !isfinite(c) || !isfinite(tw))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "blade",
                         "blade node %zu has a value that is not finite", i + 1);
    if (r < t->r_hub - tol || r > t->r_tip + tol)
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.r",
                         "blade node %zu at r = %g m is outside [%g, %g] m", i + 1, r, t->r_hub,
                         t->r_tip);
    if (i > 0 && !(r > t->node_r[i - 1]))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.r",
                         "blade node %zu: radii must be strictly increasing", i + 1);
    if (!(c > 0.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.chord",
                         "blade node %zu: chord must be positive, got %g m", i + 1, c);
    if (fabs(tw) > M_PI)
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.twist",
                         "blade node %zu: twist %g deg is outside [-180, 180]", i + 1,
                         ys_angle_deg(tw));
    if (t->node_polar[i] >= t->n_polars)
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.airfoil",
                         "blade node %zu names airfoil %zu of %zu", i + 1, t->node_polar[i] + 1,
                         t->n_polars);
    /* The curvature: offsets within a quarter of the radius, and the axis
     * at most 45 deg from the straight one between two nodes. */
    const double off[2] = {t->node_prebend ? t->node_prebend[i] : 0.0,
                           t->node_sweep ? t->node_sweep[i] : 0.0};
    static const char *const off_field[2] = {"blade.prebend", "blade.sweep"};
    if (t->node_crvang && !(fabs(t->node_crvang[i]) <= M_PI / 4))
      return ys_diag_set(d, isfinite(t->node_crvang[i]) ? YS_ERR_RANGE : YS_ERR_NONFINITE, where, 0,
                         "blade.curve_angle",
                         "blade node %zu: curvature angle %g deg is outside [-45, 45]", i + 1,
                         ys_angle_deg(t->node_crvang[i]));
    for (int q = 0; q < 2; q++) {
      if (!isfinite(off[q]))
        return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, off_field[q],
                           "blade node %zu: the offset is not finite", i + 1);
      if (!(fabs(off[q]) <= 0.25 * t->r_tip))
        return ys_diag_set(d, YS_ERR_RANGE, where, 0, off_field[q],
                           "blade node %zu: offset %g m is more than a quarter of the tip "
                           "radius %g m",
                           i + 1, off[q], t->r_tip);
      if (i > 0) {
        const double *v = q == 0 ? t->node_prebend : t->node_sweep;
        const double prev = v ? v[i - 1] : 0.0;
        if (fabs(off[q] - prev) > r - t->node_r[i - 1])
          return ys_diag_set(d, YS_ERR_RANGE, where, 0, off_field[q],
                             "blade nodes %zu to %zu: the offset changes by %g m over %g m of "
                             "span, more than 45 deg from the pitch axis",
                             i, i + 1, off[q] - prev, r - t->node_r[i - 1]);
      }
    }
  }
  /* Blade data that stop well short of the tip would be held constant out to
   * R and give a wrong rotor without any error. */
  const double last = t->node_r[t->n_nodes - 1];
  if (last < (1.0 - BLADE_END_GAP) * t->r_tip)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.r",
                       "blade data end at r = %g m, more than %g%% short of the tip radius %g m",
                       last, 100.0 * BLADE_END_GAP, t->r_tip);
  if (t->node_r[0] > t->r_hub + BLADE_END_GAP * t->r_tip)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade.r",
                       "blade data start at r = %g m, more than %g%% of R beyond the hub radius "
                       "%g m",
                       t->node_r[0], 100.0 * BLADE_END_GAP, t->r_hub);
  return YS_OK;
}

int ys_turbine_check(const ys_turbine *t, const char *where, ys_diag *d)
{
  int rc;
  /* The name goes into file headers, logs and the bus as a line of text. */
  for (size_t i = 0; i < sizeof(t->name) && t->name[i]; i++)
    if ((unsigned char)t->name[i] < 0x20 || t->name[i] == 0x7f)
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "name",
                         "the turbine's name holds a control character at byte %zu", i);
  if (t->n_blades < 1 || t->n_blades > 20)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blades", "blade count %d is outside [1, 20]",
                       t->n_blades);
  if ((rc = check_scalar(d, where, "tip_radius", t->r_tip, 0.0, 1, 1000.0)) ||
      (rc = check_scalar(d, where, "hub_radius", t->r_hub, 0.0, 0, t->r_tip)) ||
      (rc = check_scalar(d, where, "hub_height", t->z_hub, t->r_tip, 1, 2000.0)) ||
      (rc = check_scalar(d, where, "air_density", t->rho, 0.0, 1, 10.0)) ||
      (!(t->k0_from_tsr && t->k0 == 0.0) &&
       (rc = check_scalar(d, where, "gain", t->k0, 0.0, 1, 1e15))) ||
      (rc = check_scalar(d, where, "pitch_deg", t->pitch, -M_PI / 2, 0, M_PI / 2)) ||
      (rc = check_scalar(d, where, "gearbox_ratio", t->gearbox_ratio, 0.0, 1, 1e4)))
    return rc;
  /* The rotor's geometry (ElastoDyn's signs), in degrees as the files give it. */
  const struct {
    const char *field;
    double v, lim;
  } geo[] = {{"tilt_deg", t->tilt, 60.0}, {"precone_deg", t->precone, 45.0}};
  for (size_t i = 0; i < 2; i++) {
    if (!isfinite(geo[i].v))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, geo[i].field, "must be a finite number");
    if (!(fabs(geo[i].v) <= geo[i].lim * M_PI / 180.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, geo[i].field, "%g deg is outside [-%g, %g]",
                         geo[i].v * 180.0 / M_PI, geo[i].lim, geo[i].lim);
  }
  /* The envelope: 0 is unknown, anything else a positive finite number. */
  if ((t->rated_power != 0.0 &&
       (rc = check_scalar(d, where, "rated_power", t->rated_power, 0.0, 1, 1e10))) ||
      (t->rated_speed != 0.0 &&
       (rc = check_scalar(d, where, "rated_rotor_speed_rpm", t->rated_speed, 0.0, 1, 100.0))) ||
      (t->min_speed != 0.0 &&
       (rc = check_scalar(d, where, "min_rotor_speed_rpm", t->min_speed, 0.0, 1, 100.0))) ||
      (t->tsr_opt != 0.0 && (rc = check_scalar(d, where, "tsr_opt", t->tsr_opt, 0.0, 1, 100.0))))
    return rc;
  if ((t->gen_efficiency != 0.0 &&
       (rc = check_scalar(d, where, "generator_efficiency", t->gen_efficiency, 0.0, 1, 1.0))) ||
      (t->rated_torque != 0.0 &&
       (rc = check_scalar(d, where, "rated_torque", t->rated_torque, 0.0, 1, 1e12))) ||
      (t->pitch_speed != 0.0 &&
       (rc = check_scalar(d, where, "pitch_rotor_speed_rpm", t->pitch_speed, 0.0, 1, 100.0))) ||
      (t->max_pitch != 0.0 &&
       (rc = check_scalar(d, where, "max_pitch_deg", t->max_pitch, t->pitch, 1, M_PI / 2))) ||
      (t->cut_out != 0.0 &&
       (rc = check_scalar(d, where, "cut_out_wind_speed", t->cut_out, 0.0, 1, 100.0))))
    return rc;
  if (t->const_power != 0 && t->const_power != 1)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "constant_power", "must be 0 or 1, got %d",
                       t->const_power);
  if (t->pitch_speed != 0.0 && t->rated_speed != 0.0 && t->pitch_speed < t->rated_speed)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "pitch_rotor_speed_rpm",
                       "%g rpm must not be below the rated rotor speed %g rpm",
                       t->pitch_speed * 30.0 / M_PI, t->rated_speed * 30.0 / M_PI);
  if (t->ps_n > YS_PS_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "peak_shaving", "%zu points, at most %d", t->ps_n,
                       YS_PS_MAX);
  for (size_t i = 0; i < t->ps_n; i++) {
    if (!isfinite(t->ps_wind[i]) || !isfinite(t->ps_pitch[i]))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "peak_shaving", "point %zu is not finite",
                         i + 1);
    if (!(t->ps_wind[i] >= 0.0) || (i > 0 && !(t->ps_wind[i] > t->ps_wind[i - 1])))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "peak_shaving.wind_speeds",
                         "point %zu: wind speeds must be non-negative and strictly increasing",
                         i + 1);
    if (fabs(t->ps_pitch[i]) > M_PI / 2)
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "peak_shaving.min_pitch_deg",
                         "point %zu: %g deg is outside [-90, 90]", i + 1,
                         ys_angle_deg(t->ps_pitch[i]));
  }
  if (t->min_speed != 0.0 && t->rated_speed != 0.0 && !(t->min_speed < t->rated_speed))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "min_rotor_speed_rpm",
                       "%g rpm must be below the rated rotor speed %g rpm",
                       t->min_speed * 30.0 / M_PI, t->rated_speed * 30.0 / M_PI);
  if (!(t->r_hub < t->r_tip))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "hub_radius",
                       "hub radius %g must be below the tip radius %g", t->r_hub, t->r_tip);
  if (t->n_nodes < 2 || !t->node_r)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "blade", "at least 2 blade nodes needed");
  if (t->n_polars < 1 || !t->polars)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "airfoils", "at least one polar needed");
  if ((rc = check_blade(t, where, d)) != YS_OK)
    return rc;
  for (size_t i = 0; i < t->n_polars; i++)
    if ((rc = ys_polar_check(&t->polars[i], where, d)) != YS_OK)
      return rc;
  if (t->n_sources > YS_SOURCES_MAX || (t->n_sources > 0 && t->sources == NULL))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "sources", "%zu files, at most %d", t->n_sources,
                       YS_SOURCES_MAX);
  for (size_t i = 0; i < t->n_sources; i++)
    if ((rc = ys_source_check(&t->sources[i], i, where, "sources", d)) != YS_OK)
      return rc;
  return YS_OK;
}

void ys_turbine_controller(const ys_turbine *t, ys_controller *c)
{
  memset(c, 0, sizeof(*c));
  c->min_speed = t->min_speed;
  c->rated_speed = t->rated_speed;
  c->pitch_speed = t->pitch_speed > 0.0 ? t->pitch_speed : t->rated_speed;
  c->rated_torque = t->rated_torque;
  c->rated_power = t->rated_power;
  if (!(c->rated_torque > 0.0) && c->rated_power > 0.0 && c->rated_speed > 0.0)
    c->rated_torque = c->rated_power / c->rated_speed;
  if (!(c->rated_power > 0.0) && c->rated_torque > 0.0 && c->rated_speed > 0.0)
    c->rated_power = c->rated_torque * c->rated_speed;
  c->gen_efficiency = t->gen_efficiency > 0.0 ? t->gen_efficiency : 1.0;
  c->fine_pitch = t->pitch;
  c->max_pitch = t->max_pitch > 0.0 ? t->max_pitch : 0.5 * M_PI;
  c->const_power = t->const_power;
  c->cut_out = t->cut_out;
  c->ps_n = t->ps_n;
  c->ps_wind = t->ps_wind;
  c->ps_pitch = t->ps_pitch;
  c->full = c->rated_speed > 0.0 && c->rated_torque > 0.0 && c->pitch_speed >= c->rated_speed &&
            c->min_speed < c->rated_speed;
}

double ys_controller_min_pitch(const ys_controller *c, double u, int peak_shaving)
{
  double p = c->fine_pitch;
  if (!peak_shaving || c->ps_n == 0)
    return p;
  const size_t n = c->ps_n;
  double s;
  if (n == 1 || u <= c->ps_wind[0]) {
    s = c->ps_pitch[0];
  } else if (u >= c->ps_wind[n - 1]) {
    s = c->ps_pitch[n - 1];
  } else {
    size_t i = 0;
    while (i + 2 < n && c->ps_wind[i + 1] <= u)
      i++;
    const double w = (u - c->ps_wind[i]) / (c->ps_wind[i + 1] - c->ps_wind[i]);
    s = c->ps_pitch[i] + w * (c->ps_pitch[i + 1] - c->ps_pitch[i]);
  }
  return s > p ? s : p;
}

double ys_controller_region3_torque(const ys_controller *c)
{
  return c->const_power ? c->rated_power / c->pitch_speed : c->rated_torque;
}

/* The prebend at r: linear between nodes, held beyond the end nodes. */
static double prebend_at(const ys_turbine *t, double r)
{
  const size_t n = t->n_nodes;
  if (t->node_prebend == NULL || n == 0)
    return 0.0;
  if (r <= t->node_r[0])
    return t->node_prebend[0];
  if (r >= t->node_r[n - 1])
    return t->node_prebend[n - 1];
  size_t i = 0;
  while (i + 2 < n && t->node_r[i + 1] <= r)
    i++;
  const double w = (r - t->node_r[i]) / (t->node_r[i + 1] - t->node_r[i]);
  return t->node_prebend[i] + w * (t->node_prebend[i + 1] - t->node_prebend[i]);
}

double ys_turbine_swept_radius(const ys_turbine *t, int full_geometry)
{
  if (!full_geometry)
    return t->r_tip;
  const double k = -t->precone;
  return t->r_tip * cos(k) + prebend_at(t, t->r_tip) * sin(k);
}

int ys_turbine_curved(const ys_turbine *t)
{
  for (size_t i = 0; i < t->n_nodes; i++)
    if ((t->node_prebend && t->node_prebend[i] != 0.0) ||
        (t->node_sweep && t->node_sweep[i] != 0.0) || (t->node_crvang && t->node_crvang[i] != 0.0))
      return 1;
  return 0;
}

/* FNV-1a over the bytes of each value, in a fixed order. */
uint64_t ys_turbine_hash(const ys_turbine *t)
{
  uint64_t h = YS__FNV_OFFSET;
  int64_t nb = t->n_blades;
  h = ys__fnv1a(h, &nb, sizeof(nb));
  const double s[] = {t->r_tip, t->r_hub,       t->z_hub,       t->rho,       t->k0,
                      t->pitch, t->rated_power, t->rated_speed, t->min_speed, t->tsr_opt};
  h = ys__fnv1a(h, s, sizeof(s));
  /* the controller beyond region 2 and the rotor's geometry */
  const double cx[] = {t->gen_efficiency,      t->rated_torque, t->pitch_speed, t->max_pitch,
                       (double)t->const_power, t->cut_out,      t->precone,     t->tilt};
  h = ys__fnv1a(h, cx, sizeof(cx));
  uint64_t nps = t->ps_n;
  h = ys__fnv1a(h, &nps, sizeof(nps));
  h = ys__fnv1a(h, t->ps_wind, t->ps_n * sizeof(double));
  h = ys__fnv1a(h, t->ps_pitch, t->ps_n * sizeof(double));
  for (size_t i = 0; i < t->n_nodes; i++) {
    uint64_t pi = t->node_polar[i];
    h = ys__fnv1a(h, &t->node_r[i], sizeof(double));
    h = ys__fnv1a(h, &t->node_chord[i], sizeof(double));
    h = ys__fnv1a(h, &t->node_twist[i], sizeof(double));
    h = ys__fnv1a(h, &pi, sizeof(pi));
  }
  /* A curved blade's offsets (a straight one's hash is as before them). */
  if (ys_turbine_curved(t)) {
    h = ys__fnv1a(h, t->node_prebend, t->n_nodes * sizeof(double));
    h = ys__fnv1a(h, t->node_sweep, t->n_nodes * sizeof(double));
    if (t->node_crvang)
      h = ys__fnv1a(h, t->node_crvang, t->n_nodes * sizeof(double));
  }
  for (size_t i = 0; i < t->n_polars; i++) {
    const ys_polar *p = &t->polars[i];
    h = ys__fnv1a(h, p->alpha, p->n * sizeof(double));
    h = ys__fnv1a(h, p->cl, p->n * sizeof(double));
    h = ys__fnv1a(h, p->cd, p->n * sizeof(double));
  }
  return h;
}
