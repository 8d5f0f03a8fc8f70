/* tablebus_pub.c: publishing a finished table (ys__tablebus.h): the Table
 * header and the TableChunk samples of a plan, packed from the table's
 * cells (YS_CELL_MAP), written with patience for slow readers. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__participant.h"
#include "ys__tablebus_layout.h"

/* ---- samples ---------------------------------------------------------------- */

static void summary_fill(const ys_summary *s, yawsweep_TableSummary *o)
{
  memset(o, 0, sizeof(*o));
  if (s == NULL)
    return;
  const size_t n2 = s->n_shear * s->n_veer * s->n_wind_speed, n3 = n2 * s->n_yaw,
               na = n2 * s->n_yaw_abs;
  o->present = true;
  o->k0 = s->k0;
  o->gearbox_ratio = s->gearbox_ratio;
  o->gain_lo = s->gain_lo;
  o->gain_hi = s->gain_hi;
  YS__SEQ_REF(o->yaw_abs, s->yaw_abs, s->n_yaw_abs);
  YS__SEQ_REF(o->pp_neg, s->pp_neg, n2);
  YS__SEQ_REF(o->pp_pos, s->pp_pos, n2);
  YS__SEQ_REF(o->pp_all, s->pp_all, n2);
  YS__SEQ_REF(o->yaw_max, s->yaw_max, n2);
  YS__SEQ_REF(o->power_ratio_max, s->power_ratio_max, n2);
  YS__SEQ_REF(o->asymmetry, s->asymmetry, na);
  YS__SEQ_REF(o->gain_opt, s->gain_opt, n3);
  YS__SEQ_REF(o->power_gain_opt, s->power_gain_opt, n3);
  YS__SEQ_REF(o->gain_opt_status, s->gain_opt_status, n3);
}

void ys__table_header_fill(const ys_table *t, const ys_summary *s, const ys__table_plan *p,
                           yawsweep_Table *h)
{
  memset(h, 0, sizeof(*h));
  ys__strlcpy(h->job_id, t->job_name, sizeof(h->job_id));
  h->content_hash = p->content_hash;
  h->job_hash = t->job_hash;
  ys__strlcpy(h->turbine_name, t->turbine_name, sizeof(h->turbine_name));
  h->turbine_hash = t->turbine_hash;
  ys__strlcpy(h->model, t->model_name, sizeof(h->model));
  ys__strlcpy(h->induction, t->induction, sizeof(h->induction));
  ys__strlcpy(h->skew, t->skew, sizeof(h->skew));
  ys__strlcpy(h->momentum, t->momentum, sizeof(h->momentum));
  ys__strlcpy(h->controller, t->controller, sizeof(h->controller));
  ys__strlcpy(h->geometry, t->geometry, sizeof(h->geometry));
  ys__strlcpy(h->bem, t->bem, sizeof(h->bem));
  ys__strlcpy(h->rotor_speed, t->rotor_speed, sizeof(h->rotor_speed));
  h->n_radial = (uint32_t)t->n_radial;
  h->n_azimuth = (uint32_t)t->n_azimuth;
  h->k0 = t->k0;
  h->pitch = t->pitch;
  h->xtol_rel = t->xtol_rel;
  h->maxeval = t->maxeval;
  h->absent = t->absent;
  /* A table read from a file keeps its own origin. */
  ys__strlcpy(h->software_version, t->software_version[0] ? t->software_version : ys_version(),
              sizeof(h->software_version));
  if (t->created[0] != '\0')
    ys__strlcpy(h->created, t->created, sizeof(h->created));
  else
    ys__iso_time(h->created, sizeof(h->created));
  h->rotor_diameter = t->rotor_diameter;
  h->hub_height = t->hub_height;
  h->rated_power = t->rated_power;
  h->gearbox_ratio = t->gearbox_ratio;
  h->tilt = t->tilt;
  h->cone = t->cone;
  YS__SEQ_REF(h->turbine_sources, p->sources, p->n_sources);
#define AXIS_SEQ(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                       \
  YS__SEQ_REF(h->name, t->name, t->n_##name);
  YS_AXIS_MAP(AXIS_SEQ)
#undef AXIS_SEQ
  h->gain_relative = t->gain_relative != 0;
  h->points = p->points;
  h->pairs = p->pairs;
  h->chunk_records = p->chunk_records;
  h->n_chunks = p->n_chunks;
  h->values_hash = p->values_hash;
  summary_fill(s, &h->summary);
}

int ys__chunk_buf_init(ys__chunk_buf *b, uint32_t records)
{
  memset(b, 0, sizeof(*b));
  const size_t n = records ? records : 1;
  int ok = 1;
#define BUF_ALLOC(name, kind, ref, csv, check, units, ln, aln)                                     \
  ok &= (b->name = malloc(n * sizeof(YS_CELL_CTYPE_##kind))) != NULL;                              \
  YS__CELL_IF_##ref(ok &= (b->ref_##name = malloc(n * sizeof(YS_CELL_CTYPE_##kind))) != NULL;)
  YS_CELL_MAP(BUF_ALLOC)
#undef BUF_ALLOC
  if (!ok) {
    ys__chunk_buf_free(b);
    return YS_ERR_NOMEM;
  }
  b->records = records;
  return YS_OK;
}

void ys__chunk_buf_free(ys__chunk_buf *b)
{
#define BUF_FREE(name, kind, ref, csv, check, units, ln, aln)                                      \
  free(b->name);                                                                                   \
  YS__CELL_IF_##ref(free(b->ref_##name);)
  YS_CELL_MAP(BUF_FREE)
#undef BUF_FREE
  memset(b, 0, sizeof(*b));
}

void ys__table_chunk_fill(const ys_table *t, const ys__table_plan *p, uint32_t k, ys__chunk_buf *b,
                          yawsweep_TableChunk *c)
{
  memset(c, 0, sizeof(*c));
  ys__strlcpy(c->job_id, t->job_name, sizeof(c->job_id));
  c->content_hash = p->content_hash;
  c->index = k;
  c->n_chunks = p->n_chunks;
  c->points = p->points;
  c->pairs = p->pairs;
  c->chunk_records = p->chunk_records;
  c->hash_in = k == 0 ? p->prefix_hash : p->hash_out[k - 1];
  c->hash_out = p->hash_out[k];
  uint64_t c0, nc, r0, nr;
  ys__tb_chunk_range(p->points, p->pairs, p->chunk_records, k, &c0, &nc, &r0, &nr);
  for (uint64_t i = 0; i < nc; i++) {
    const ys_cell *x = &t->cells[c0 + i];
#define PACK_CELL(name, kind, ref, csv, check, units, ln, aln) b->name[i] = x->name;
    YS_CELL_MAP(PACK_CELL)
#undef PACK_CELL
  }
  for (uint64_t r = 0; r < nr; r++) {
    const ys_cell *x = &t->ref[r0 + r];
#define PACK_REF(name, kind, ref, csv, check, units, ln, aln)                                      \
  YS__CELL_IF_##ref(b->ref_##name[r] = x->name;)
    YS_CELL_MAP(PACK_REF)
#undef PACK_REF
  }
  c->first_point = c0;
  c->first_pair = r0;
#define SEQ_SET(name, kind, ref, csv, check, units, ln, aln)                                       \
  YS__SEQ_REF(c->name, b->name, nc);                                                               \
  YS__CELL_IF_##ref(YS__SEQ_REF(c->ref_##name, b->ref_##name, nr);)
  YS_CELL_MAP(SEQ_SET)
#undef SEQ_SET
}

/* ---- publishing ------------------------------------------------------------- */

int ys__table_pub_open(ys__bus *b, ys__table_pub *p, ys_diag *d)
{
  memset(p, 0, sizeof(*p));
  p->header = ys__writer(b, YS__T_TABLE);
  if (p->header < 0)
    return ys_diag_set(d, YS_ERR_DDS, YS_TOPIC_TABLE, 0, "writer", "creating the table writer: %s",
                       dds_strretcode(p->header));
  p->chunk = ys__writer(b, YS__T_CHUNK);
  if (p->chunk < 0)
    return ys_diag_set(d, YS_ERR_DDS, YS_TOPIC_CHUNK, 0, "writer",
                       "creating the table chunk writer: %s", dds_strretcode(p->chunk));
  return YS_OK;
}

/* Writes, trying again while Cyclone holds the write back for a reader that
 * has not acknowledged (each try waits up to the topic's 30 s). */
#define WRITE_TRIES 10
static dds_return_t write_patiently(dds_entity_t w, const void *sample)
{
  dds_return_t ret = DDS_RETCODE_TIMEOUT;
  for (int i = 0; i < WRITE_TRIES && ret == DDS_RETCODE_TIMEOUT; i++)
    ret = dds_write(w, sample);
  return ret;
}

int ys__table_publish(ys__table_pub *p, const ys_table *t, const ys_summary *s,
                      uint32_t chunk_records, uint64_t *content_hash, ys_diag *d)
{
  ys__table_plan plan;
  int rc = ys__table_plan_make(t, s, chunk_records, &plan, d);
  if (rc != YS_OK)
    return rc;
  if (p->buf.records < plan.chunk_records) {
    ys__chunk_buf_free(&p->buf);
    if (ys__chunk_buf_init(&p->buf, plan.chunk_records) != YS_OK) {
      ys__table_plan_free(&plan);
      return ys_diag_set(d, YS_ERR_NOMEM, t->job_name, 0, "table", "out of memory");
    }
  }
  yawsweep_Table h;
  ys__table_header_fill(t, s, &plan, &h);
  dds_return_t ret = write_patiently(p->header, &h);
  if (ret < 0) {
    rc = ys_diag_set(d, YS_ERR_DDS, t->job_name, 0, "Table", "writing the table header: %s",
                     dds_strretcode(ret));
    goto out;
  }
  for (uint32_t k = 0; k < plan.n_chunks; k++) {
    yawsweep_TableChunk c;
    ys__table_chunk_fill(t, &plan, k, &p->buf, &c);
    ret = write_patiently(p->chunk, &c);
    if (ret < 0) {
      rc = ys_diag_set(d, YS_ERR_DDS, t->job_name, 0, "TableChunk",
                       "writing chunk %u of %u: %s (a reader that does not take chunks holds "
                       "the writer back)",
                       (unsigned)k, (unsigned)plan.n_chunks, dds_strretcode(ret));
      goto out;
    }
  }
  if (content_hash != NULL)
    *content_hash = plan.content_hash;
  rc = YS_OK;
out:
  ys__table_plan_free(&plan);
  return rc;
}

void ys__table_pub_close(ys__table_pub *p)
{
  ys__chunk_buf_free(&p->buf);
}
