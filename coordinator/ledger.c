/* ledger.c: the coordinator's ledger of accepted results in the job's
 * journal (ys__journal.h): the identity a journal must have been written
 * for, the record of one pair ((shear, veer) at one wind speed) or of a run of its yaws (bit for
 * bit, in a byte order fixed by the format), taking a journal's results back
 * into the table at start (whatever cut wrote them: what they cover becomes
 * done items once the job is cut), gathering accepted results into groups
 * committed in one transaction each (docs/robustness.md, "The journal's
 * groups"), acknowledging a result only once its group is committed, and
 * closing or removing the journal at the end. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "yawsweep/sweep.h"
#include "ys__axis.h"
#include "ys__cell.h"
#include "ys__coord.h"
#include "ys__util.h"

#define CELL_BYTES YS__CELL_BYTES /* a journal cell: ys__cell_encode() */
/* A run of one pair's yaws (a job cut into yaw runs) is a record of its own:
 * key RUN_KEY_BASE | pair << 34 | yaw_begin << 17 | yaw_end (pairs below
 * 2^28, yaw indices below 2^17: ys__cut_make's limits), data RUN_HEADER
 * bytes (pair, yaw_begin, yaw_end, n_gain, each a little-endian u32), the
 * reference and the run's cells. A whole pair keeps the record it always
 * had: key = pair, data the reference and all n_yaw x n_gain cells. */
#define RUN_KEY_BASE (UINT64_C(1) << 62)
#define RUN_HEADER   16

static void put_u32(unsigned char *p, uint32_t u)
{
  for (int i = 0; i < 4; i++)
    p[i] = (unsigned char)(u >> (8 * i));
}

static uint32_t get_u32(const unsigned char *p)
{
  uint32_t u = 0;
  for (int i = 0; i < 4; i++)
    u |= (uint32_t)p[i] << (8 * i);
  return u;
}

static uint64_t run_key(uint32_t pair, uint32_t yb, uint32_t ye)
{
  return RUN_KEY_BASE | (uint64_t)pair << 34 | (uint64_t)yb << 17 | (uint64_t)ye;
}

/* A record's cells are ys_cell records (ys__cell_encode: bit for bit, NaN
 * payloads included, in a byte order fixed by the format); they are
 * checked as a worker's sample is. */
static void cell_decode(const unsigned char *p, yawsweep_Cell *x)
{
  ys_cell c;
  ys__cell_decode(p, &c);
  ys__cell_to_sample(&c, x);
}

/* What a journal must have been written for: the job hash decides, the
 * parts are there to say what differs. */
typedef struct jident {
  char hash[32], turbine[256], model[512], axis[YS_N_AXES][160], key[YS_N_AXES][32], cells[96],
      name[160], version[64], table[PATH_MAX];
  ys__journal_field f[6 + YS_N_AXES];
} jident;

static void describe_axis(const ys_axis *a, int degrees, const char *unit, char *buf, size_t n)
{
  /* FNV-1a over the values' bytes: equal descriptions mean equal bits. */
  const uint64_t h = ys__fnv1a(YS__FNV_OFFSET, a->v, a->n * sizeof(double));
  double lo = a->n ? a->v[0] : NAN, hi = a->n ? a->v[a->n - 1] : NAN;
  if (degrees) {
    lo = ys_angle_deg(lo);
    hi = ys_angle_deg(hi);
  }
  snprintf(buf, n, "%zu values, %.17g to %.17g%s%s, bits %016" PRIx64, a->n, lo, hi,
           unit[0] ? " " : "", unit, h);
}

static void journal_identity(const ys__cjob *j, jident *id)
{
  const ys_job *job = &j->job;
  const ys_model *m = &job->model;
  char ind[64], spd[64];
  snprintf(id->hash, sizeof(id->hash), "%016" PRIx64, j->hash);
  snprintf(id->turbine, sizeof(id->turbine), "%s, hash %016" PRIx64, job->turbine.name,
           ys_turbine_hash(&job->turbine));
  snprintf(id->model, sizeof(id->model),
           "induction %s, rotor speed %s, resolution %zu x %zu, pitch %.17g rad, "
           "xtol_rel %.17g, maxeval %d, solver %d",
           ys_induction_describe(m, ind, sizeof(ind)), ys_speed_describe(m, spd, sizeof(spd)),
           m->n_radial, m->n_azimuth, isnan(m->pitch) ? job->turbine.pitch : m->pitch, m->xtol_rel,
           m->maxeval, (int)m->solver);
  /* Every axis of YS_AXIS_MAP as grid.<name>, in file units. */
  const struct {
    const char *name, *unit;
    int angle;
  } axes[YS_N_AXES] = {
#define AXIS_ROW(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                       \
  {#name, angle ? "deg" : strcmp(units, "1") == 0 ? "" : units, angle},
      YS_AXIS_MAP(AXIS_ROW)
#undef AXIS_ROW
  };
  for (int a = 0; a < YS_N_AXES; a++) {
    snprintf(id->key[a], sizeof(id->key[a]), "grid.%s", axes[a].name);
    describe_axis(ys__job_axis(job, a), axes[a].angle,
                  a != YS_AXIS_ID_gain ? axes[a].unit
                  : job->gain_relative ? "(relative)"
                                       : "(absolute)",
                  id->axis[a], sizeof(id->axis[a]));
  }
  snprintf(id->cells, sizeof(id->cells), "per pair 1 + %u cells of %d bytes, little-endian",
           (unsigned)j->points_per_pair, CELL_BYTES);
  ys__strlcpy(id->name, job->name, sizeof(id->name));
  ys__strlcpy(id->version, ys_version(), sizeof(id->version));
  ys__strlcpy(id->table, j->output, sizeof(id->table));
  size_t k = 0;
  id->f[k++] = (ys__journal_field){"job_hash", id->hash, 0};
  id->f[k++] = (ys__journal_field){"turbine", id->turbine, 0};
  id->f[k++] = (ys__journal_field){"model", id->model, 0};
  for (int a = 0; a < YS_N_AXES; a++)
    id->f[k++] = (ys__journal_field){id->key[a], id->axis[a], 0};
  id->f[k++] = (ys__journal_field){"record", id->cells, 0};
  id->f[k++] = (ys__journal_field){"job", id->name, 1};
  id->f[k++] = (ys__journal_field){"software", id->version, 1};
}

typedef struct restore {
  ys__coord *c;
  ys__cjob *j;
  ys_diag *d;
} restore;

/* One record: its cells into the table (and its reference, the same bits as
 * the pair's other records), what it covers into j->covered. */
static int restore_rec(void *arg, const ys__journal_rec *rec)
{
  restore *rs = arg;
  ys__cjob *j = rs->j;
  const uint32_t ny = (uint32_t)j->job.yaw.n, ng = (uint32_t)j->job.gain.n;
  const unsigned char *p = rec->data;
  uint32_t pair, yb, ye;
  if (rec->key < RUN_KEY_BASE) {
    pair = (uint32_t)(rec->key < UINT32_MAX ? rec->key : UINT32_MAX);
    yb = 0;
    ye = ny;
    if (rec->key >= j->n_pairs || rec->size != (1 + (size_t)ny * ng) * CELL_BYTES)
      return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: %s",
                         (unsigned long long)rec->key,
                         rec->key >= j->n_pairs ? "pair out of range" : "wrong size");
  } else {
    if (rec->size < RUN_HEADER)
      return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: wrong size",
                         (unsigned long long)rec->key);
    pair = get_u32(p);
    yb = get_u32(p + 4);
    ye = get_u32(p + 8);
    if (pair >= j->n_pairs || yb >= ye || ye > ny || get_u32(p + 12) != ng ||
        run_key(pair, yb, ye) != rec->key)
      return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: %s",
                         (unsigned long long)rec->key,
                         "a yaw run outside the grid, or not the run its key names");
    if (rec->size != RUN_HEADER + (1 + (size_t)(ye - yb) * ng) * CELL_BYTES)
      return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: wrong size",
                         (unsigned long long)rec->key);
    p += RUN_HEADER;
  }
  yawsweep_Cell x, known;
  ys_cell ref;
  cell_decode(p, &x);
  if (!ys__cell_sample_ok(&x, 1))
    return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: malformed reference",
                       (unsigned long long)rec->key);
  if (ys__jobs_ref(j, pair, &known) && !ys__cell_same_reference(&known, &x))
    return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: %s",
                       (unsigned long long)rec->key,
                       "the pair's reference differs from the one of its other records");
  ys__cell_from_sample(&x, &ref);
  const size_t n = (size_t)(ye - yb) * ng;
  for (size_t q = 0; q < n; q++) {
    cell_decode(p + (1 + q) * CELL_BYTES, &x);
    if (!ys__cell_sample_ok(&x, 0))
      return ys_diag_set(rs->d, YS_ERR_PARSE, "", 0, "", "record %llu: malformed cell %zu",
                         (unsigned long long)rec->key, q);
    ys__cell_from_sample(&x, &j->scratch[q]);
  }
  ys_table_set_yaws(&j->table, pair, yb, ye, j->scratch, &ref);
  if (j->covered == NULL && (j->covered = calloc((size_t)j->n_pairs * ny, 1)) == NULL)
    return ys_diag_set(rs->d, YS_ERR_NOMEM, "", 0, "", "out of memory");
  memset(&j->covered[(size_t)pair * ny + yb], 1, ye - yb);
  j->journal_records++;
  return 0;
}

/* The differences of a journal written for another job, as one line:
 * "KEY: journal 'A', job 'B'; ...". */
typedef struct mismatch {
  char text[3072];
} mismatch;

static void mismatch_add(void *arg, const char *key, const char *journal_value,
                         const char *job_value)
{
  mismatch *m = arg;
  char line[1024];
  if (key == NULL)
    snprintf(line, sizeof(line), "the journal records identity fields this version does not know");
  else if (journal_value == NULL)
    snprintf(line, sizeof(line), "%s: not in the journal, job '%s'", key, job_value);
  else
    snprintf(line, sizeof(line), "%s: journal '%s', job '%s'", key, journal_value, job_value);
  size_t used = strlen(m->text);
  if (used + 1 < sizeof(m->text))
    snprintf(m->text + used, sizeof(m->text) - used, "%s%s", used ? "; " : "", line);
}

int ys__ledger_open(ys__coord *c, ys__cjob *j)
{
  const ys__coord_opts *o = c->o;
  char msg[1400];
  ys_diag d;
  jident id;
  mismatch diff;
  journal_identity(j, &id);
  diff.text[0] = '\0';
  ys_diag_clear(&d);
  int created = 0;
  int rc = ys__journal_open(j->journal_path, sizeof(id.f) / sizeof(id.f[0]), id.f,
                            o->journal_sync_full ? YS__JOURNAL_SYNC_FULL : YS__JOURNAL_SYNC_NORMAL,
                            mismatch_add, &diff, &j->journal, &created, &d);
  if (rc == YS_ERR_MISMATCH) {
    YS__ERR(
        c,
        "job %s: %s was written for another job: %s. Refusing to mix its results into this job: "
        "remove the file to start afresh, or give --journal another path",
        j->job.name, j->journal_path, diff.text);
    return rc;
  }
  if (rc == YS_ERR_IO && strncmp(d.msg, YS__JOURNAL_IN_USE, strlen(YS__JOURNAL_IN_USE)) == 0) {
    if (c->o->no_standby)
      YS__ERR(c, "job %s: journal %s", j->job.name, ys_diag_format(&d, msg, sizeof(msg)));
    return YS__LEDGER_BUSY;
  }
  if (rc != YS_OK) {
    YS__ERR(c, "job %s: journal %s", j->job.name, ys_diag_format(&d, msg, sizeof(msg)));
    return rc;
  }
  if (created) {
    j->journal_created = 1;
    YS__LOG(c, 2, "job %s: new journal %s", j->job.name, j->journal_path);
    return YS_OK;
  }
  j->journal_resumed = 1;
  restore rs = {c, j, &d};
  ys_diag_clear(&d);
  rc = ys__journal_scan(j->journal, restore_rec, &rs, &d);
  if (rc == YS_ERR_NOMEM) {
    YS__ERR(c, "job %s: out of memory reading the journal %s", j->job.name, j->journal_path);
    return rc;
  }
  if (rc != YS_OK) {
    YS__ERR(c, "job %s: journal %s is damaged (%s); refusing to use it: remove it to start afresh",
            j->job.name, j->journal_path, ys_diag_format(&d, msg, sizeof(msg)));
    return YS_ERR_PARSE;
  }
  /* ys__jobs_cut marks the items these records cover as done. */
  YS__LOG(c, 2, "job %s: %u records in the journal %s", j->job.name, (unsigned)j->journal_records,
          j->journal_path);
  return YS_OK;
}

/* One result of the open group: its item, the slot of the worker that sent
 * it, whether it answers an earlier assignment, and whether it was
 * followed (a standby's copy: nothing to acknowledge). */
typedef struct ys__gpend {
  uint32_t item;
  int32_t worker;
  uint8_t late, follow;
} ys__gpend;

/* This thread's CPU seconds: the journal's own cost, apart from the time
 * the coordinator waits for a core the workers hold. */
static double thread_cpu(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0)
    return 0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The sender's id, for the log. */
static const char *sender(const ys__coord *c, int32_t slot)
{
  return slot >= 0 && (size_t)slot < c->n_workers ? c->workers[slot].id : "?";
}

/* A result is journaled and acknowledged: the log line, and the
 * assignment disposed (the worker may forget it). */
static void acknowledge(ys__coord *c, ys__cjob *j, const ys__gpend *g)
{
  if (g->follow) {
    YS__LOG(c, 2, "job %s item %u from %s: journaled (following %s)", j->job.name,
            (unsigned)g->item, sender(c, g->worker), j->lead[0] ? j->lead : "?");
    return;
  }
  if (g->item < j->n_items && j->items[g->item].state == YS__ITEM_DONE)
    ys__dispatch_withdraw(c, j, &j->items[g->item]);
  YS__LOG(c, 2, "job %s item %u from %s%s: journaled and accepted", j->job.name, (unsigned)g->item,
          sender(c, g->worker), g->late ? " (an earlier assignment)" : "");
}

int ys__ledger_put(ys__coord *c, ys__cjob *j, const yawsweep_Result *r, int32_t worker, int late)
{
  const ys__gpend g = {r->item, worker, (uint8_t)(late != 0), (uint8_t)(j->follow != 0)};
  if (j->journal == NULL) {
    acknowledge(c, j, &g);
    return YS_OK;
  }
  if (j->n_group == j->cap_group) {
    size_t cap = j->cap_group ? 2 * j->cap_group : 64;
    ys__gpend *p = realloc(j->group, cap * sizeof(*p));
    if (p == NULL)
      return YS_ERR_NOMEM;
    j->group = p;
    j->cap_group = cap;
  }
  const double t0 = ys__now(), cpu0 = thread_cpu();
  const int run = j->cut.yaws_per_item > 0;
  const uint32_t npairs = r->pair_end - r->pair_begin;
  const uint32_t ppp = (r->yaw_end - r->yaw_begin) * j->cut.n_gain;
  const size_t head = run ? RUN_HEADER : 0, rec = head + (1 + (size_t)ppp) * CELL_BYTES;
  const size_t need = rec * npairs;
  if (need > j->jbuf_cap) {
    unsigned char *b = realloc(j->jbuf, need);
    if (b == NULL)
      return YS_ERR_NOMEM;
    j->jbuf = b;
    j->jbuf_cap = need;
  }
  ys__journal_rec recs[64], *rp = npairs <= 64 ? recs : malloc(npairs * sizeof(*rp));
  if (rp == NULL)
    return YS_ERR_NOMEM;
  for (uint32_t k = 0; k < npairs; k++) {
    unsigned char *p = j->jbuf + rec * k;
    const uint32_t pair = r->pair_begin + k;
    if (run) {
      put_u32(p, pair);
      put_u32(p + 4, r->yaw_begin);
      put_u32(p + 8, r->yaw_end);
      put_u32(p + 12, j->cut.n_gain);
    }
    ys_cell c;
    ys__cell_from_sample(&r->reference._buffer[k], &c);
    ys__cell_as_reference(&c);
    ys__cell_encode(&c, p + head);
    for (uint32_t q = 0; q < ppp; q++) {
      ys__cell_from_sample(&r->cells._buffer[(size_t)k * ppp + q], &c);
      ys__cell_encode(&c, p + head + (1 + q) * CELL_BYTES);
    }
    rp[k].key = run ? run_key(pair, r->yaw_begin, r->yaw_end) : pair;
    rp[k].data = p;
    rp[k].size = rec;
    rp[k].seconds = r->compute_seconds / npairs;
    rp[k].source = r->worker_id;
  }
  char msg[1400];
  ys_diag d;
  ys_diag_clear(&d);
  /* SQLite copies the records (SQLITE_STATIC holds only during the call):
   * the encoding buffer is free for the next result. */
  int rc = ys__journal_add(j->journal, npairs, rp, &d);
  if (rp != recs)
    free(rp);
  j->journal_seconds += ys__now() - t0;
  j->journal_cpu += thread_cpu() - cpu0;
  if (rc != YS_OK) {
    /* The whole open group is dropped with the failed one: never durable,
     * never acknowledged. */
    YS__ERR(c, "job %s: cannot journal item %u: %s", j->job.name, (unsigned)r->item,
            ys_diag_format(&d, msg, sizeof(msg)));
    j->n_group = 0;
    return rc;
  }
  if (j->n_group == 0)
    j->t_group = t0;
  j->group[j->n_group++] = g;
  YS__LOG(c, 2, "job %s item %u from %s: accepted into the open journal group (%zu result%s)",
          j->job.name, (unsigned)r->item, sender(c, worker), j->n_group,
          j->n_group == 1 ? "" : "s");
  return YS_OK;
}

int ys__ledger_due(const ys__coord *c, const ys__cjob *j, double now)
{
  if (j->n_group == 0)
    return 0;
  const uint32_t n = c->o->journal_group > 1 ? c->o->journal_group : 1;
  return j->n_group >= n || (now - j->t_group) * 1000.0 >= (double)c->o->journal_group_ms;
}

int ys__ledger_flush(ys__coord *c, ys__cjob *j)
{
  if (j->n_group == 0 || j->journal == NULL)
    return YS_OK;
  const double t0 = ys__now(), cpu0 = thread_cpu();
  char msg[1400];
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys__journal_commit(j->journal, &d);
  const double t1 = ys__now();
  j->journal_seconds += t1 - t0;
  j->journal_cpu += thread_cpu() - cpu0;
  if (rc != YS_OK) {
    uint32_t lo = UINT32_MAX, hi = 0;
    for (size_t i = 0; i < j->n_group; i++) {
      lo = j->group[i].item < lo ? j->group[i].item : lo;
      hi = j->group[i].item > hi ? j->group[i].item : hi;
    }
    YS__ERR(c,
            "job %s: cannot journal item %u (a group of %zu results, items %u to %u, none of them "
            "acknowledged): %s",
            j->job.name, (unsigned)j->group[0].item, j->n_group, (unsigned)lo, (unsigned)hi,
            ys_diag_format(&d, msg, sizeof(msg)));
    j->n_group = 0;
    return rc;
  }
  YS__LOG(c, 2, "job %s: journal group of %zu results committed (open %.1f ms, commit %.2f ms)",
          j->job.name, j->n_group, (t0 - j->t_group) * 1e3, (t1 - t0) * 1e3);
  j->journal_groups++;
  j->journal_puts += j->n_group;
  /* Durable: now, and only now, the workers are told. */
  for (size_t i = 0; i < j->n_group; i++)
    acknowledge(c, j, &j->group[i]);
  j->n_group = 0;
  return YS_OK;
}

void ys__ledger_tick(ys__coord *c, double now)
{
  for (size_t i = 0; i < c->n_jobs; i++) {
    ys__cjob *j = &c->jobs[i];
    if (j->state == yawsweep_JOB_RUNNING && ys__ledger_due(c, j, now) &&
        ys__ledger_flush(c, j) != YS_OK)
      ys__jobs_fail(c, j, "the journal cannot be written");
  }
}

void ys__ledger_close(ys__coord *c, ys__cjob *j, int remove_it)
{
  if (j->journal == NULL)
    return;
  /* What is kept holds every result accepted so far (and every accepted
   * result is acknowledged, even when the journal goes). */
  if (ys__ledger_flush(c, j) != YS_OK && !remove_it)
    YS__ERR(c, "job %s: the journal %s keeps only the results committed before", j->job.name,
            j->journal_path);
  j->n_group = 0;
  /* A journal made by this run that never got a record is no use to anyone. */
  if (j->journal_created && ys__journal_count(j->journal) == 0)
    remove_it = 1;
  ys__journal_close(j->journal);
  j->journal = NULL;
  if (remove_it) {
    if (ys__journal_remove(j->journal_path) != YS_OK)
      YS__LOG(c, 1, "job %s: cannot remove the journal %s: %s", j->job.name, j->journal_path,
              strerror(errno));
    else
      YS__LOG(c, 2, "job %s: journal %s removed (the table is written)", j->job.name,
              j->journal_path);
  }
}
