/* convert.c: libcore structs to and from the IDL samples. Doubles travel
 * bit for bit (CDR keeps IEEE 754), so a job rebuilt from its sample computes
 * the same table as the original; the job hash checks that it did. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__axis.h"
#include "ys__bus.h"
#include "ys__cell.h"
#include "ys__participant.h"
#include "ys__util.h"

int ys__job_to_sample(const ys_job *job, const char *coordinator_id, const ys__cut *cut,
                      yawsweep_Job *s)
{
  const ys_turbine *t = &job->turbine;
  memset(s, 0, sizeof(*s));
  if (ys_job_pairs(job) > UINT32_MAX / 2 || t->n_nodes > UINT32_MAX || t->n_polars > UINT32_MAX ||
      cut == NULL || cut->n_pairs != ys_job_pairs(job))
    return YS_ERR_RANGE;
  ys__strlcpy(s->job_id, job->name, sizeof(s->job_id));
  s->protocol = yawsweep_PROTOCOL_VERSION;
  s->job_hash = ys_job_hash(job);
  ys__strlcpy(s->coordinator_id, coordinator_id, sizeof(s->coordinator_id));
  s->state = yawsweep_JOB_RUNNING;

  yawsweep_TurbineSpec *st = &s->turbine;
  ys__strlcpy(st->name, t->name, sizeof(st->name));
  ys__strlcpy(st->source, t->source, sizeof(st->source));
  st->n_blades = t->n_blades;
  st->r_tip = t->r_tip;
  st->r_hub = t->r_hub;
  st->z_hub = t->z_hub;
  st->rho = t->rho;
  st->gearbox_ratio = t->gearbox_ratio;
  st->k0 = t->k0;
  st->pitch = t->pitch;
  st->precone = t->precone;
  st->tilt = t->tilt;
  st->rated_power = t->rated_power;
  st->rated_speed = t->rated_speed;
  st->min_speed = t->min_speed;
  st->tsr_opt = t->tsr_opt;
  st->gen_efficiency = t->gen_efficiency;
  st->rated_torque = t->rated_torque;
  st->pitch_speed = t->pitch_speed;
  st->max_pitch = t->max_pitch;
  st->const_power = t->const_power;
  st->cut_out = t->cut_out;
  /* the sample only reads them (it does not outlive the job) */
  YS__SEQ_REF(st->ps_wind, (double *)t->ps_wind, t->ps_n);
  YS__SEQ_REF(st->ps_pitch, (double *)t->ps_pitch, t->ps_n);
  ys__strlcpy(st->k0_source, t->k0_source, sizeof(st->k0_source));
  YS__SEQ_REF(st->node_r, t->node_r, t->n_nodes);
  YS__SEQ_REF(st->node_chord, t->node_chord, t->n_nodes);
  YS__SEQ_REF(st->node_twist, t->node_twist, t->n_nodes);
  if (ys_turbine_curved(t)) {
    YS__SEQ_REF(st->node_prebend, t->node_prebend, t->n_nodes);
    YS__SEQ_REF(st->node_sweep, t->node_sweep, t->n_nodes);
    if (t->node_crvang)
      YS__SEQ_REF(st->node_crvang, t->node_crvang, t->n_nodes);
  }
  uint32_t *np = calloc(t->n_nodes ? t->n_nodes : 1, sizeof(*np));
  yawsweep_Polar *pol = calloc(t->n_polars ? t->n_polars : 1, sizeof(*pol));
  if (np == NULL || pol == NULL) {
    free(np);
    free(pol);
    return YS_ERR_NOMEM;
  }
  for (size_t i = 0; i < t->n_nodes; i++)
    np[i] = (uint32_t)t->node_polar[i];
  for (size_t i = 0; i < t->n_polars; i++) {
    ys__strlcpy(pol[i].name, t->polars[i].name, sizeof(pol[i].name));
    YS__SEQ_REF(pol[i].alpha, t->polars[i].alpha, t->polars[i].n);
    YS__SEQ_REF(pol[i].cl, t->polars[i].cl, t->polars[i].n);
    YS__SEQ_REF(pol[i].cd, t->polars[i].cd, t->polars[i].n);
  }
  YS__SEQ_REF(st->node_polar, np, t->n_nodes);
  YS__SEQ_REF(st->polars, pol, t->n_polars);
  st->hash = ys_turbine_hash(t);
  if (t->n_sources > 0) {
    yawsweep_SourceFile *sf = ys__sources_to_sample(t->sources, t->n_sources);
    if (sf == NULL) {
      ys__job_sample_release(s);
      return YS_ERR_NOMEM;
    }
    YS__SEQ_REF(st->sources, sf, t->n_sources);
  }

  const ys_model *m = &job->model;
  s->model.induction = (int32_t)m->induction;
  s->model.induction_a = m->induction_a;
  s->model.bem_tangential = m->bem.tangential != 0;
  s->model.bem_drag = m->bem.drag != 0;
  s->model.bem_tip_loss = m->bem.tip_loss != 0;
  s->model.bem_hub_loss = m->bem.hub_loss != 0;
  s->model.skew = m->skew;
  s->model.momentum = m->bem.momentum;
  s->model.n_radial = (uint32_t)m->n_radial;
  s->model.n_azimuth = (uint32_t)m->n_azimuth;
  s->model.speed_mode = (int32_t)m->speed_mode;
  s->model.speed_value = m->speed_value;
  s->model.pitch = m->pitch;
  s->model.xtol_rel = m->xtol_rel;
  s->model.maxeval = m->maxeval;
  s->model.solver = (int32_t)m->solver;
  s->model.controller = (int32_t)m->controller;
  s->model.peak_shaving = m->peak_shaving != 0;
  s->model.geometry = (int32_t)m->geometry;

#define AXIS_SEQ(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                       \
  YS__SEQ_REF(s->name, job->name.v, job->name.n);
  YS_AXIS_MAP(AXIS_SEQ)
#undef AXIS_SEQ
  s->gain_relative = job->gain_relative != 0;
  s->pairs_per_item = cut->pairs_per_item;
  s->n_items = cut->n_items;
  s->yaws_per_item = cut->yaws_per_item;
  return YS_OK;
}

void ys__job_sample_release(yawsweep_Job *s)
{
  free(s->turbine.node_polar._buffer);
  free(s->turbine.polars._buffer);
  free(s->turbine.sources._buffer);
  s->turbine.node_polar._buffer = NULL;
  s->turbine.polars._buffer = NULL;
  s->turbine.sources._buffer = NULL;
}

yawsweep_SourceFile *ys__sources_to_sample(const ys_source *v, size_t n)
{
  yawsweep_SourceFile *sf = calloc(n ? n : 1, sizeof(*sf));
  if (sf == NULL)
    return NULL;
  for (size_t i = 0; i < n; i++) {
    ys__strlcpy(sf[i].path, v[i].path, sizeof(sf[i].path));
    ys__strlcpy(sf[i].sha256, v[i].sha256, sizeof(sf[i].sha256));
  }
  return sf;
}

int ys__sources_from_sample(const dds_sequence_yawsweep_SourceFile *s, ys_source **out, size_t *n,
                            const char *where, const char *field, ys_diag *d)
{
  *out = NULL;
  *n = 0;
  if (s->_length == 0)
    return YS_OK;
  if (s->_length > YS_SOURCES_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, field, "%u files, at most %d",
                       (unsigned)s->_length, YS_SOURCES_MAX);
  if (s->_buffer == NULL)
    return ys_diag_set(d, YS_ERR_INVAL, where, 0, field, "%u files but no entries",
                       (unsigned)s->_length);
  ys_source *v = calloc(s->_length, sizeof(*v));
  if (v == NULL)
    return YS_ERR_NOMEM;
  for (uint32_t i = 0; i < s->_length; i++) {
    ys__strlcpy(v[i].path, s->_buffer[i].path, sizeof(v[i].path));
    ys__strlcpy(v[i].sha256, s->_buffer[i].sha256, sizeof(v[i].sha256));
    const int rc = ys_source_check(&v[i], i, where, field, d);
    if (rc != YS_OK) {
      free(v);
      return rc;
    }
  }
  *out = v;
  *n = s->_length;
  return YS_OK;
}

static int copy_doubles(double **dst, const dds_sequence_double *src)
{
  *dst = malloc((src->_length ? src->_length : 1) * sizeof(double));
  if (*dst == NULL)
    return YS_ERR_NOMEM;
  if (src->_length)
    memcpy(*dst, src->_buffer, src->_length * sizeof(double));
  return YS_OK;
}

/* An axis of the sample: finite, increasing, in the range a job file
 * allows (a worker gets its job from the bus, not from a checked file). */
static int check_axis(int a, const char *name, const dds_sequence_double *s, ys_diag *d)
{
  char why[160];
  const int rc = ys__axis_check_range(a, s->_length, s->_buffer, why, sizeof(why));
  return rc == YS_OK ? YS_OK : ys_diag_set(d, rc, "<job>", 0, name, "%s", why);
}

/* Out of memory while rebuilding a job: the diagnostic says so. */
static int nomem(int rc, ys_diag *d)
{
  if (rc == YS_ERR_NOMEM)
    ys_diag_set(d, rc, "<job>", 0, "", "out of memory rebuilding the job");
  return rc;
}

/* The job's turbine from its sample, checked and hashed as the
 * coordinator's. */
static int turbine_from_sample(const yawsweep_TurbineSpec *st, ys_turbine *t, ys_diag *d)
{
  int rc;
  if ((rc = ys_turbine_alloc(t, st->node_r._length, st->polars._length)) != YS_OK)
    return nomem(rc, d);
  ys__strlcpy(t->name, st->name, sizeof(t->name));
  ys__strlcpy(t->source, st->source, sizeof(t->source));
  t->n_blades = st->n_blades;
  t->r_tip = st->r_tip;
  t->r_hub = st->r_hub;
  t->z_hub = st->z_hub;
  t->rho = st->rho;
  t->gearbox_ratio = st->gearbox_ratio;
  t->k0 = st->k0;
  t->pitch = st->pitch;
  t->precone = st->precone;
  t->tilt = st->tilt;
  t->rated_power = st->rated_power;
  t->rated_speed = st->rated_speed;
  t->min_speed = st->min_speed;
  t->tsr_opt = st->tsr_opt;
  t->gen_efficiency = st->gen_efficiency;
  t->rated_torque = st->rated_torque;
  t->pitch_speed = st->pitch_speed;
  t->max_pitch = st->max_pitch;
  t->const_power = (int)st->const_power;
  t->cut_out = st->cut_out;
  if (st->ps_wind._length != st->ps_pitch._length || st->ps_wind._length > YS_PS_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, "<job>", 0, "turbine.ps_wind",
                       "%u wind speeds and %u pitches in the minimum-pitch schedule (at most %d, "
                       "as many of each)",
                       (unsigned)st->ps_wind._length, (unsigned)st->ps_pitch._length, YS_PS_MAX);
  t->ps_n = st->ps_wind._length;
  for (size_t i = 0; i < t->ps_n; i++) {
    t->ps_wind[i] = st->ps_wind._buffer[i];
    t->ps_pitch[i] = st->ps_pitch._buffer[i];
  }
  ys__strlcpy(t->k0_source, st->k0_source, sizeof(t->k0_source));
  const uint32_t ncrv = st->node_prebend._length, nswp = st->node_sweep._length;
  if ((ncrv != 0 || nswp != 0) && (ncrv != t->n_nodes || nswp != t->n_nodes))
    return ys_diag_set(d, YS_ERR_RANGE, "<job>", 0, "turbine.node_prebend",
                       "%u prebend and %u sweep offsets for %zu blade nodes (none, or one of each "
                       "a node)",
                       (unsigned)ncrv, (unsigned)nswp, t->n_nodes);
  for (size_t i = 0; i < t->n_nodes && ncrv != 0; i++) {
    t->node_prebend[i] = st->node_prebend._buffer[i];
    t->node_sweep[i] = st->node_sweep._buffer[i];
  }
  const uint32_t nang = st->node_crvang._length;
  if (nang != 0 && (nang != t->n_nodes || ncrv == 0))
    return ys_diag_set(d, YS_ERR_RANGE, "<job>", 0, "turbine.node_crvang",
                       "%u curvature angles for %zu blade nodes and %u offsets (none, or one a "
                       "node with the offsets)",
                       (unsigned)nang, t->n_nodes, (unsigned)ncrv);
  if (nang != 0) {
    if ((t->node_crvang = malloc(nang * sizeof(double))) == NULL)
      return nomem(YS_ERR_NOMEM, d);
    memcpy(t->node_crvang, st->node_crvang._buffer, nang * sizeof(double));
  }
  for (size_t i = 0; i < t->n_nodes; i++) {
    t->node_r[i] = st->node_r._buffer[i];
    t->node_chord[i] = st->node_chord._buffer[i];
    t->node_twist[i] = st->node_twist._buffer[i];
    t->node_polar[i] = st->node_polar._buffer[i];
  }
  for (size_t i = 0; i < t->n_polars; i++) {
    const yawsweep_Polar *sp = &st->polars._buffer[i];
    ys_polar *p = &t->polars[i];
    if ((rc = ys_polar_alloc(p, sp->alpha._length)) != YS_OK)
      return nomem(rc, d);
    ys__strlcpy(p->name, sp->name, sizeof(p->name));
    memcpy(p->alpha, sp->alpha._buffer, p->n * sizeof(double));
    memcpy(p->cl, sp->cl._buffer, p->n * sizeof(double));
    memcpy(p->cd, sp->cd._buffer, p->n * sizeof(double));
  }
  if ((rc = ys__sources_from_sample(&st->sources, &t->sources, &t->n_sources, "<job>",
                                    "turbine.sources", d)) != YS_OK)
    return nomem(rc, d);
  if ((rc = ys_turbine_check(t, "<job turbine>", d)) != YS_OK)
    return rc;
  if (ys_turbine_hash(t) != st->hash) {
    return ys_diag_set(d, YS_ERR_MISMATCH, "<job>", 0, "turbine.hash",
                       "the turbine received hashes to %016llx, the coordinator's to %016llx",
                       (unsigned long long)ys_turbine_hash(t), (unsigned long long)st->hash);
  }
  return YS_OK;
}

/* The job's model from its sample (u_hub: the first wind speed of the
 * sample's axis, which the caller has checked): known kinds only, then
 * checked. */
static int model_from_sample(const yawsweep_ModelSpec *sm, double u_hub, ys_model *m, ys_diag *d)
{
  int rc;
  ys_model_default(m);
  m->induction = (ys_induction_kind)sm->induction;
  m->induction_a = sm->induction_a;
  m->bem.tangential = sm->bem_tangential ? 1 : 0;
  m->bem.drag = sm->bem_drag ? 1 : 0;
  m->bem.tip_loss = sm->bem_tip_loss ? 1 : 0;
  m->bem.hub_loss = sm->bem_hub_loss ? 1 : 0;
  m->skew = sm->skew;
  m->bem.momentum = sm->momentum;
  m->n_radial = sm->n_radial;
  m->n_azimuth = sm->n_azimuth;
  m->speed_mode = (ys_speed_mode)sm->speed_mode;
  m->speed_value = sm->speed_value;
  m->u_hub = u_hub;
  m->pitch = sm->pitch;
  m->xtol_rel = sm->xtol_rel;
  m->maxeval = sm->maxeval;
  m->solver = (ys_solver_method)sm->solver;
  m->controller = (ys_controller_kind)sm->controller;
  m->peak_shaving = sm->peak_shaving ? 1 : 0;
  m->geometry = (ys_geometry_kind)sm->geometry;
  if (sm->induction != yawsweep_INDUCTION_CONSTANT && sm->induction != yawsweep_INDUCTION_BEM &&
      sm->induction != yawsweep_INDUCTION_SECTOR) {
    return ys_diag_set(d, YS_ERR_UNSUPPORTED, "<job>", 0, "model.induction", "unknown kind %d",
                       (int)sm->induction);
  }
  if (sm->speed_mode < yawsweep_SPEED_TORQUE || sm->speed_mode > yawsweep_SPEED_MEASURED) {
    return ys_diag_set(d, YS_ERR_UNSUPPORTED, "<job>", 0, "model.speed_mode", "unknown mode %d",
                       (int)sm->speed_mode);
  }
  if ((rc = ys_model_check(m, "<job model>", d)) != YS_OK)
    return rc;
  return YS_OK;
}

/* The job's axes from its sample, and its cut into items, which must be
 * the one the coordinator announced. */
static int axes_from_sample(const yawsweep_Job *s, ys_job *job, ys__cut *cut, ys_diag *d)
{
  int rc = YS_OK;
#define AXIS_COPY(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  if (rc == YS_OK && (rc = copy_doubles(&job->name.v, &s->name)) == YS_OK)                         \
    job->name.n = s->name._length;
  YS_AXIS_MAP(AXIS_COPY)
#undef AXIS_COPY
  if (rc != YS_OK)
    return nomem(rc, d);
  job->gain_relative = s->gain_relative ? 1 : 0;
  ys__cut k;
  if (s->yaws_per_item >= s->yaw._length) {
    return ys_diag_set(d, YS_ERR_RANGE, "<job>", 0, "yaws_per_item",
                       "%u is not below the %u yaws of the grid", (unsigned)s->yaws_per_item,
                       (unsigned)s->yaw._length);
  }
  if ((rc = ys__cut_make(job, s->pairs_per_item, s->yaws_per_item, &k, d)) != YS_OK)
    return rc;
  if (k.n_items != s->n_items) {
    return ys_diag_set(d, YS_ERR_MISMATCH, "<job>", 0, "n_items",
                       "%u items announced, the grid makes %u", (unsigned)s->n_items,
                       (unsigned)k.n_items);
  }
  if (cut != NULL)
    *cut = k;
  if (ys_job_hash(job) != s->job_hash) {
    return ys_diag_set(d, YS_ERR_MISMATCH, "<job>", 0, "job_hash",
                       "the job received hashes to %016llx, the coordinator's to %016llx "
                       "(different software versions?)",
                       (unsigned long long)ys_job_hash(job), (unsigned long long)s->job_hash);
  }
  return YS_OK;
}

int ys__job_from_sample(const yawsweep_Job *s, ys_job *job, ys__cut *cut, ys_diag *d)
{
  const yawsweep_TurbineSpec *st = &s->turbine;
  int rc;

  memset(job, 0, sizeof(*job));
  if (s->protocol != yawsweep_PROTOCOL_VERSION)
    return ys_diag_set(d, YS_ERR_UNSUPPORTED, "<job>", 0, "protocol",
                       "job uses protocol %d, this worker speaks %d", (int)s->protocol,
                       yawsweep_PROTOCOL_VERSION);
  rc = YS_OK;
#define AXIS_CHECK(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                     \
  if (rc == YS_OK)                                                                                 \
    rc = check_axis(YS_AXIS_ID_##name, #name, &s->name, d);
  YS_AXIS_MAP(AXIS_CHECK)
#undef AXIS_CHECK
  if (rc != YS_OK)
    return rc;
  if (st->node_chord._length != st->node_r._length ||
      st->node_twist._length != st->node_r._length || st->node_polar._length != st->node_r._length)
    return ys_diag_set(d, YS_ERR_MISMATCH, "<job>", 0, "turbine", "node arrays differ in length");
  for (uint32_t i = 0; i < st->polars._length; i++) {
    const yawsweep_Polar *p = &st->polars._buffer[i];
    if (p->cl._length != p->alpha._length || p->cd._length != p->alpha._length ||
        p->alpha._length < 2)
      return ys_diag_set(d, YS_ERR_MISMATCH, "<job>", 0, "turbine.polars",
                         "polar %u: arrays differ in length or hold fewer than 2 points",
                         (unsigned)i);
  }
  if (s->pairs_per_item == 0)
    return ys_diag_set(d, YS_ERR_RANGE, "<job>", 0, "pairs_per_item", "must be positive");

  ys__strlcpy(job->name, s->job_id, sizeof(job->name));
  ys__strlcpy(job->turbine_spec, st->source, sizeof(job->turbine_spec));
  if ((rc = turbine_from_sample(st, &job->turbine, d)) != YS_OK ||
      (rc = model_from_sample(&s->model, s->wind_speed._buffer[0], &job->model, d)) != YS_OK ||
      (rc = axes_from_sample(s, job, cut, d)) != YS_OK) {
    ys_job_free(job);
    memset(job, 0, sizeof(*job));
    return rc;
  }
  return YS_OK;
}

/* A Cell sample has ys_cell's members (test_table's cell_list checks the
 * IDL against YS_CELL_MAP). */
void ys__cell_to_sample(const ys_cell *c, yawsweep_Cell *s)
{
#define TO_SAMPLE(name, kind, ref, csv, check, units, ln, aln) s->name = c->name;
  YS_CELL_MAP(TO_SAMPLE)
#undef TO_SAMPLE
}

void ys__cell_from_sample(const yawsweep_Cell *s, ys_cell *c)
{
  memset(c, 0, sizeof(*c)); /* padding too: tables compare cells as bytes */
#define FROM_SAMPLE(name, kind, ref, csv, check, units, ln, aln) c->name = s->name;
  YS_CELL_MAP(FROM_SAMPLE)
#undef FROM_SAMPLE
  c->flags &= YS_FLAGS_KNOWN;
  /* A failed cell has no values, whatever the sample carried: the same NaNs
   * as libcore's own failed cells (sweep.c), so the table stays the same
   * bits as an in-process one and nobody reads a failed cell as a result. */
  if (c->status != YS_OK)
    ys__cell_set_failed(c, c->status);
}

int ys__cell_sample_ok(const yawsweep_Cell *x, int reference)
{
  if (!ys_status_known(x->status) || (x->flags & ~YS_FLAGS_KNOWN))
    return 0;
  if (x->status != YS_OK)
    return x->flags == 0; /* an explicit failure: the values are not used */
  /* The state values, then (not for a reference, whose ratios are 1 by
   * definition) the ratios. */
  ys_cell c;
  ys__cell_from_sample(x, &c);
  for (size_t k = 0; k < YS__CELL_N_FIELDS; k++) {
    const ys__cell_field *f = &ys__cell_fields[k];
    if (f->kind == YS__CELL_DOUBLE && (f->ref >= 0 || !reference) && !isfinite(ys__cell_f64(&c, f)))
      return 0;
  }
  /* A region is one of the controller's (a reference is never below
   * cut-in: its pair would have failed). */
  const double g = 10.0 * c.region;
  if (!(g == 15.0 || g == 20.0 || g == 25.0 || g == 30.0 || (!reference && g == 10.0)))
    return 0;
  return 1;
}

int ys__cell_same_reference(const yawsweep_Cell *a, const yawsweep_Cell *b)
{
  if (a->status != b->status || a->flags != b->flags)
    return 0;
  if (a->status != YS_OK)
    return 1; /* a failed reference has no values */
  /* Bit for bit, as memcmp of the values would. */
  ys_cell ca, cb;
  ys__cell_from_sample(a, &ca);
  ys__cell_from_sample(b, &cb);
  for (size_t k = 0; k < YS__CELL_N_FIELDS; k++) {
    const ys__cell_field *f = &ys__cell_fields[k];
    if (f->kind == YS__CELL_DOUBLE && f->ref >= 0 &&
        memcmp((const char *)&ca + f->offset, (const char *)&cb + f->offset, sizeof(double)) != 0)
      return 0;
  }
  return 1;
}
