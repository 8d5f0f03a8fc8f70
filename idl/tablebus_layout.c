/* tablebus_layout.c: a table as the bus carries it (ys__tablebus.h): its
 * records cut into chunks and the content hash with its chain over them,
 * computed once by the publisher's plan; and the summaries' wire form read
 * back into a ys_summary. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__axis.h"
#include "ys__tablebus_layout.h"

/* The hash of what the header says the table is: the job hash, each axis
 * in YS_AXIS_MAP's order (its length, then its values), and whether the
 * gain is relative. */
uint64_t ys__tb_prefix_hash(uint64_t job_hash, const size_t n[YS_N_AXES],
                            const double *const ax[YS_N_AXES], int gain_relative)
{
  uint64_t h = ys__fnv_u64(YS__FNV_OFFSET, job_hash);
  for (int a = 0; a < YS_N_AXES; a++) {
    h = ys__fnv_u64(h, n[a]);
    h = fnv_f64s(h, n[a], ax[a]);
  }
  return ys__fnv_u64(h, (uint64_t)(gain_relative != 0));
}

size_t ys__tb_summary_values(const ys_summary *s)
{
  const size_t n2 = s->n_shear * s->n_veer * s->n_wind_speed;
  return s->n_yaw_abs + 5 * n2 + n2 * s->n_yaw_abs + 3 * n2 * s->n_yaw + 4;
}

/* The summaries after the values: |gamma| (length, values), the per-pair
 * arrays, the asymmetry, the per-yaw arrays, the four scalars. */
uint64_t ys__tb_hash_summary(uint64_t h, const ys_summary *s)
{
  const size_t n2 = s->n_shear * s->n_veer * s->n_wind_speed, n3 = n2 * s->n_yaw,
               na = n2 * s->n_yaw_abs;
  h = ys__fnv_u64(h, s->n_yaw_abs);
  h = fnv_f64s(h, s->n_yaw_abs, s->yaw_abs);
  h = fnv_f64s(h, n2, s->pp_neg);
  h = fnv_f64s(h, n2, s->pp_pos);
  h = fnv_f64s(h, n2, s->pp_all);
  h = fnv_f64s(h, n2, s->yaw_max);
  h = fnv_f64s(h, n2, s->power_ratio_max);
  h = fnv_f64s(h, na, s->asymmetry);
  h = fnv_f64s(h, n3, s->gain_opt);
  h = fnv_f64s(h, n3, s->power_gain_opt);
  for (size_t i = 0; i < n3; i++)
    h = ys__fnv_u64(h, (uint64_t)(uint32_t)s->gain_opt_status[i]);
  h = ys__fnv_f64(h, s->k0);
  h = ys__fnv_f64(h, s->gearbox_ratio);
  h = ys__fnv_f64(h, s->gain_lo);
  return ys__fnv_f64(h, s->gain_hi);
}

/* ---- the plan (publisher's side) ------------------------------------------- */

static void table_axes(const ys_table *t, size_t n[YS_N_AXES], const double *ax[YS_N_AXES])
{
  for (int a = 0; a < YS_N_AXES; a++)
    ax[a] = ys__table_axis(t, a, &n[a]);
}

static int summary_fits(const ys_table *t, const ys_summary *s, ys_diag *d)
{
  static const char *const names[4] = {"shear", "veer", "wind_speed", "yaw"};
  const size_t n[4] = {t->n_shear, t->n_veer, t->n_wind_speed, t->n_yaw},
               m[4] = {s->n_shear, s->n_veer, s->n_wind_speed, s->n_yaw};
  const double *const a[4] = {t->shear, t->veer, t->wind_speed, t->yaw}, *const b[4] = {
                                                                             s->shear, s->veer,
                                                                             s->wind_speed, s->yaw};
  for (int k = 0; k < 4; k++)
    if (n[k] != m[k] || memcmp(a[k], b[k], n[k] * sizeof(double)) != 0)
      return ys_diag_set(d, YS_ERR_RANGE, t->job_name, 0, names[k],
                         "the summaries' %s axis is not the table's", names[k]);
  if (ys__tb_summary_values(s) > YS__SUMMARY_MAX_VALUES)
    return ys_diag_set(d, YS_ERR_RANGE, t->job_name, 0, "gain_opt",
                       "the summaries hold %zu values, more than the %u a header carries",
                       ys__tb_summary_values(s), (unsigned)YS__SUMMARY_MAX_VALUES);
  return YS_OK;
}

int ys__table_plan_make(const ys_table *t, const ys_summary *s, uint32_t chunk_records,
                        ys__table_plan *p, ys_diag *d)
{
  memset(p, 0, sizeof(*p));
  if (t == NULL || t->cells == NULL || ys_table_points(t) == 0)
    return ys_diag_set(d, YS_ERR_INVAL, "<table>", 0, "table", "the table is empty");
  if (chunk_records == 0)
    chunk_records = YS__CHUNK_RECORDS_DEFAULT;
  if (chunk_records > YS__CHUNK_RECORDS_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, t->job_name, 0, "chunk_records",
                       "%u records per chunk, more than %u", (unsigned)chunk_records,
                       (unsigned)YS__CHUNK_RECORDS_MAX);
  int rc;
  if (s != NULL && (rc = summary_fits(t, s, d)) != YS_OK)
    return rc;
  p->points = ys_table_points(t);
  p->pairs = ys_table_pairs(t);
  p->chunk_records = chunk_records;
  const uint64_t nch = ys__tb_chunks_for(p->points, p->pairs, chunk_records);
  if (nch > UINT32_MAX)
    return ys_diag_set(d, YS_ERR_RANGE, t->job_name, 0, "chunk_records",
                       "%u records per chunk make too many chunks", (unsigned)chunk_records);
  p->n_chunks = (uint32_t)nch;
  p->hash_out = malloc(p->n_chunks * sizeof(uint64_t));
  if (p->hash_out == NULL)
    return ys_diag_set(d, YS_ERR_NOMEM, t->job_name, 0, "table", "out of memory");
  size_t n[YS_N_AXES];
  const double *ax[YS_N_AXES];
  table_axes(t, n, ax);
  p->prefix_hash = ys__tb_prefix_hash(t->job_hash, n, ax, t->gain_relative);
  uint64_t h = p->prefix_hash;
  for (uint32_t k = 0; k < p->n_chunks; k++) {
    uint64_t c0, nc, r0, nr;
    ys__tb_chunk_range(p->points, p->pairs, chunk_records, k, &c0, &nc, &r0, &nr);
    for (uint64_t i = c0; i < c0 + nc; i++)
      h = ys__tb_hash_cell(h, &t->cells[i]);
    for (uint64_t r = r0; r < r0 + nr; r++)
      h = ys__tb_hash_ref(h, &t->ref[r]);
    p->hash_out[k] = h;
  }
  p->values_hash = h;
  p->content_hash = s != NULL ? ys__tb_hash_summary(h, s) : h;
  if (t->n_sources > YS_SOURCES_MAX) {
    ys__table_plan_free(p);
    return ys_diag_set(d, YS_ERR_RANGE, t->job_name, 0, "turbine_sources", "%zu files, at most %d",
                       t->n_sources, YS_SOURCES_MAX);
  }
  if (t->n_sources > 0) {
    if ((p->sources = ys__sources_to_sample(t->sources, t->n_sources)) == NULL) {
      ys__table_plan_free(p);
      return ys_diag_set(d, YS_ERR_NOMEM, t->job_name, 0, "table", "out of memory");
    }
    p->n_sources = (uint32_t)t->n_sources;
  }
  return YS_OK;
}

void ys__table_plan_free(ys__table_plan *p)
{
  free(p->hash_out);
  free(p->sources);
  memset(p, 0, sizeof(*p));
}

uint64_t ys__table_content_hash(const ys_table *t, const ys_summary *s)
{
  ys__table_plan p;
  /* One chunk: the hash does not depend on the cut. */
  if (ys__table_plan_make(t, s, YS__CHUNK_RECORDS_MAX, &p, NULL) != YS_OK)
    return 0;
  const uint64_t h = p.content_hash;
  ys__table_plan_free(&p);
  return h;
}

/* Reference r of a chunk sample as a cell. */
void ys__tb_chunk_ref(const yawsweep_TableChunk *c, uint64_t r, ys_cell *x)
{
  memset(x, 0, sizeof(*x));
#define UNPACK_REF(name, kind, ref, csv, check, units, ln, aln)                                    \
  YS__CELL_IF_##ref(x->name = c->ref_##name._buffer[r];)
  YS_CELL_MAP(UNPACK_REF)
#undef UNPACK_REF
  ys__cell_as_reference(x);
}

/* The hash of a chunk sample's records, from hash_in. */
uint64_t ys__tb_chunk_hash(const yawsweep_TableChunk *c, uint64_t nc, uint64_t nr)
{
  uint64_t h = c->hash_in;
  for (uint64_t i = 0; i < nc; i++) {
#define HASH_SEQ(name, kind, ref, csv, check, units, ln, aln)                                      \
  h = HASH_##kind(h, c->name._buffer[i]);
    YS_CELL_MAP(HASH_SEQ)
#undef HASH_SEQ
  }
  for (uint64_t r = 0; r < nr; r++) {
    ys_cell x;
    ys__tb_chunk_ref(c, r, &x);
    h = ys__tb_hash_ref(h, &x);
  }
  return h;
}

/* The header's summaries back as a ys_summary (the assembler's), each
 * array's length checked against the header's axes. */
int ys__tb_summary_take(const yawsweep_Table *h, ys_summary *s, char *msg, size_t n)
{
  const yawsweep_TableSummary *o = &h->summary;
  const size_t ns = h->shear._length, nv = h->veer._length, nw = h->wind_speed._length,
               ny = h->yaw._length;
  const size_t na = o->yaw_abs._length, n2 = ns * nv * nw, n3 = n2 * ny;
  const struct {
    const char *name;
    size_t have, want;
  } len[] = {
      {"summary.pp_neg", o->pp_neg._length, n2},
      {"summary.pp_pos", o->pp_pos._length, n2},
      {"summary.pp_all", o->pp_all._length, n2},
      {"summary.yaw_max", o->yaw_max._length, n2},
      {"summary.power_ratio_max", o->power_ratio_max._length, n2},
      {"summary.asymmetry", o->asymmetry._length, n2 * na},
      {"summary.gain_opt", o->gain_opt._length, n3},
      {"summary.power_gain_opt", o->power_gain_opt._length, n3},
      {"summary.gain_opt_status", o->gain_opt_status._length, n3},
  };
  if (na > ny) {
    snprintf(msg, n, "summary.yaw_abs: %zu values, more than the %zu yaws", na, ny);
    return YS_ERR_RANGE;
  }
  for (size_t k = 0; k < sizeof(len) / sizeof(len[0]); k++)
    if (len[k].have != len[k].want) {
      snprintf(msg, n, "%s: %zu values, the axes make %zu", len[k].name, len[k].have, len[k].want);
      return YS_ERR_RANGE;
    }
  for (size_t i = 0; i < na; i++)
    if (!isfinite(o->yaw_abs._buffer[i]) || o->yaw_abs._buffer[i] <= 0 ||
        (i > 0 && !(o->yaw_abs._buffer[i] > o->yaw_abs._buffer[i - 1]))) {
      snprintf(msg, n, "summary.yaw_abs: value %zu is not positive, finite and increasing", i + 1);
      return YS_ERR_RANGE;
    }
  if (ys_summary_init(s, ns, nv, nw, ny, na) != YS_OK)
    return YS_ERR_NOMEM;
  memcpy(s->shear, h->shear._buffer, ns * sizeof(double));
  memcpy(s->veer, h->veer._buffer, nv * sizeof(double));
  memcpy(s->wind_speed, h->wind_speed._buffer, nw * sizeof(double));
  memcpy(s->yaw, h->yaw._buffer, ny * sizeof(double));
  if (na)
    memcpy(s->yaw_abs, o->yaw_abs._buffer, na * sizeof(double));
  memcpy(s->pp_neg, o->pp_neg._buffer, n2 * sizeof(double));
  memcpy(s->pp_pos, o->pp_pos._buffer, n2 * sizeof(double));
  memcpy(s->pp_all, o->pp_all._buffer, n2 * sizeof(double));
  memcpy(s->yaw_max, o->yaw_max._buffer, n2 * sizeof(double));
  memcpy(s->power_ratio_max, o->power_ratio_max._buffer, n2 * sizeof(double));
  if (n2 * na > 0)
    memcpy(s->asymmetry, o->asymmetry._buffer, n2 * na * sizeof(double));
  memcpy(s->gain_opt, o->gain_opt._buffer, n3 * sizeof(double));
  memcpy(s->power_gain_opt, o->power_gain_opt._buffer, n3 * sizeof(double));
  memcpy(s->gain_opt_status, o->gain_opt_status._buffer, n3 * sizeof(int32_t));
  s->k0 = o->k0;
  s->gearbox_ratio = o->gearbox_ratio;
  s->gain_lo = o->gain_lo;
  s->gain_hi = o->gain_hi;
  return YS_OK;
}
