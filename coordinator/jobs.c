/* jobs.c: the coordinator's jobs from file to table: reading and checking
 * a job with its pre-flight, table and journal before anything goes on the
 * bus, publishing it, and its end: finished (table files written, journal
 * removed, table published), failed or cancelled (journal kept, so that a
 * rerun resumes). */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>

#include "ys__coord.h"
#include "ys__preflight.h"

int ys__jobs_prepare(ys__coord *c, ys__cjob *j, const char *file)
{
  ys_diag d;
  int rc;

  ys_diag_clear(&d);
  if (file == NULL)
    rc = ys_job_demo(&j->job);
  else
    rc = ys_job_load_yaml(file, &j->job, &d);
  if (rc != YS_OK) {
    char msg[1400];
    if (file == NULL)
      YS__ERR(c, "the built-in demo job: %s", ys_strerror(rc));
    else
      YS__ERR(c, "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
    return rc;
  }
  const ys_job *job = &j->job;
  if (c->o->output != NULL)
    ys__strlcpy(j->output, c->o->output, sizeof(j->output));
  else if (job->output[0] != '\0')
    ys__strlcpy(j->output, job->output, sizeof(j->output));
  else
    snprintf(j->output, sizeof(j->output), "%s.nc", job->name);
  ys__strlcpy(j->csv, job->csv_output, sizeof(j->csv));
  if (!c->o->no_journal) {
    if (c->o->journal != NULL)
      ys__strlcpy(j->journal_path, c->o->journal, sizeof(j->journal_path));
    else if ((size_t)snprintf(j->journal_path, sizeof(j->journal_path), "%s.journal.sqlite",
                              j->output) >= sizeof(j->journal_path)) {
      YS__ERR(c, "job %s: table path too long for its journal", job->name);
      return YS_ERR_RANGE;
    }
  }

  size_t pairs = ys_job_pairs(job);
  size_t ppp = job->yaw.n * job->gain.n;
  j->ppi = c->o->pairs_per_item ? c->o->pairs_per_item : 1;
  if (pairs == 0 || ppp == 0 || pairs > UINT32_MAX / 2 || ppp > UINT32_MAX / 2 ||
      (uint64_t)j->ppi * ppp > 4u * 1024 * 1024) {
    YS__ERR(c,
            "job %s: grid of %zu pairs x %zu points per pair cannot be cut into items of %u pairs",
            job->name, pairs, ppp, (unsigned)j->ppi);
    return YS_ERR_RANGE;
  }
  /* Pre-flight: every file we will write, and the memory, before any work. */
  char msg[1400];
  /* --max-memory is for all the jobs together (the jobs read before this
   * one have already taken theirs from MemAvailable). */
  uint64_t limit = c->o->max_memory;
  if (limit > 0)
    limit = limit > c->mem_committed ? limit - c->mem_committed : 1;
  ys_diag_clear(&d);
  rc = ys__preflight(job, j->output, j->csv, j->journal_path, j->ppi, limit, &d);
  if (rc != YS_OK) {
    YS__ERR(c, "%s", ys_diag_format(&d, msg, sizeof(msg)));
    return rc;
  }
  c->mem_committed += ys__job_memory_estimate(job, j->ppi);
  j->n_pairs = (uint32_t)pairs;
  j->points_per_pair = (uint32_t)ppp;
  j->points_total = (uint64_t)pairs * ppp;
  j->hash = ys_job_hash(job);
  /* The items are made by ys__jobs_cut, once the workers are known. */
  j->scratch = calloc(ppp, sizeof(*j->scratch));
  if (j->scratch == NULL) {
    YS__ERR(c, "job %s: out of memory", job->name);
    return YS_ERR_NOMEM;
  }
  if ((rc = ys_table_init(&j->table, job)) != YS_OK) {
    YS__ERR(c, "job %s: cannot allocate the table: %s", job->name, ys_strerror(rc));
    return rc;
  }
  j->have_table = 1;
  j->state = yawsweep_JOB_RUNNING;
  if (j->journal_path[0] != '\0') {
    rc = ys__ledger_open(c, j);
    if (rc == YS__LEDGER_BUSY && !c->o->no_standby) {
      j->journal_busy = 1; /* standby: opened again when it is released */
      return YS_OK;
    }
    if (rc != YS_OK)
      return rc == YS__LEDGER_BUSY ? YS_ERR_IO : rc;
  }
  return YS_OK;
}

/* Yaws per run for `slots` compute threads: a job with fewer than
 * YS__SPLIT_ITEMS_PER_SLOT pairs per slot has its pairs cut into yaw runs,
 * so that it has about that many items per slot and no slot idles at the
 * end while another finishes a long item (9 whole pairs on 2 workers are 5
 * against 4: at most 1.8x). One slot, or items of several pairs, are never
 * cut: there is nothing to balance. 0: whole pairs. */
static uint32_t auto_yaws_per_item(const ys__cjob *j, uint32_t slots)
{
  const uint64_t pairs = j->n_pairs, ny = j->job.yaw.n;
  const uint64_t target = (uint64_t)YS__SPLIT_ITEMS_PER_SLOT * slots;
  if (slots < 2 || j->ppi > 1 || ny < 2 || pairs >= target || pairs >= YS__CUT_MAX_SPLIT_PAIRS)
    return 0;
  uint64_t runs = (target + pairs - 1) / pairs;
  if (runs > ny)
    runs = ny;
  const uint64_t ypi = (ny + runs - 1) / runs;
  return ypi < ny ? (uint32_t)ypi : 0;
}

int ys__jobs_cut_wants_slots(const ys__coord *c, const ys__cjob *j)
{
  return c->o->yaws_per_item < 0 && c->o->expect_workers == 0 && j->ppi == 1 && j->job.yaw.n >= 2 &&
         j->state == yawsweep_JOB_RUNNING;
}

/* The largest item the automatic grouping makes (a lost item is computed
 * again whole; the Result sample and the worker's buffers grow with it):
 * 12 wind speeds of a pair of 61 yaws x 100 gains. */
#define YS__AUTO_ITEM_MAX_POINTS (12u * 61 * 100)

/* Pairs per item when --pairs-per-item was not given: a job of several
 * wind speeds with at least YS__SPLIT_ITEMS_PER_SLOT profiles ((shear,
 * veer) pairs) per slot has items of one profile at all its wind speeds,
 * so that the worker solves each region-2 point once for all of them
 * (yawsweep/sweep.h, ys_sweep_memo) whatever the number of workers; else
 * one pair (and always when the yaw runs are given). */
static uint32_t auto_pairs_per_item(const ys__coord *c, const ys__cjob *j, uint32_t slots)
{
  const uint64_t nw = j->job.wind_speed.n;
  if (c->o->pairs_per_item != 0 || c->o->yaws_per_item > 0 || j->ppi != 1 || nw < 2)
    return j->ppi;
  const uint64_t profiles = j->n_pairs / nw;
  if (profiles < (uint64_t)YS__SPLIT_ITEMS_PER_SLOT * (slots > 0 ? slots : 1) ||
      nw * j->points_per_pair > YS__AUTO_ITEM_MAX_POINTS)
    return 1;
  return (uint32_t)nw;
}

int ys__jobs_cut(ys__coord *c, ys__cjob *j, uint32_t slots)
{
  const uint32_t ppi = auto_pairs_per_item(c, j, slots);
  if (ppi != j->ppi) {
    j->ppi = ppi;
    YS__LOG(c, 1, "job %s: items of %u pairs (one profile at every wind speed)", j->job.name,
            (unsigned)ppi);
  }
  const uint32_t ypi = c->o->yaws_per_item < 0            ? auto_yaws_per_item(j, slots)
                       : c->o->yaws_per_item > UINT32_MAX ? 0
                                                          : (uint32_t)c->o->yaws_per_item;
  return ys__jobs_cut_as(c, j, j->ppi, ypi);
}

int ys__jobs_cut_as(ys__coord *c, ys__cjob *j, uint32_t ppi, uint32_t ypi)
{
  const ys_job *job = &j->job;
  j->ppi = ppi;
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys__cut_make(job, j->ppi, ypi, &j->cut, &d);
  if (rc != YS_OK) {
    char msg[1400];
    YS__ERR(c, "job %s: %s", job->name, ys_diag_format(&d, msg, sizeof(msg)));
    return rc;
  }
  j->n_items = j->cut.n_items;
  j->items = calloc(j->n_items, sizeof(*j->items));
  j->retry = calloc(j->n_items, sizeof(*j->retry));
  if (j->items == NULL || j->retry == NULL) {
    YS__ERR(c, "job %s: out of memory", job->name);
    return YS_ERR_NOMEM;
  }
  for (uint32_t k = 0; k < j->n_items; k++)
    j->items[k].worker = -1;
  if (!j->journal_resumed)
    return YS_OK;
  /* What the journal holds: an item is done when it covers every one of its
   * (pair, yaw); a partly covered one (the journal was cut differently) is
   * computed again, to the same bits. */
  const uint32_t ny = j->cut.n_yaw, ng = j->cut.n_gain;
  for (uint32_t k = 0; k < j->n_items; k++) {
    const ys__range r = ys__cut_item(&j->cut, k);
    int all = j->covered != NULL;
    for (uint32_t p = r.pair_begin; p < r.pair_end && all; p++)
      for (uint32_t y = r.yaw_begin; y < r.yaw_end && all; y++)
        all = j->covered[(size_t)p * ny + y];
    if (!all)
      continue;
    const uint64_t npts = ys__range_points(&j->cut, &r);
    j->items[k].state = YS__ITEM_DONE;
    j->items_done++;
    j->journaled++;
    j->points_done += npts;
    j->points_journaled += npts;
    for (uint32_t p = r.pair_begin; p < r.pair_end; p++) {
      const size_t base = ((size_t)p * j->table.n_yaw + r.yaw_begin) * ng;
      for (size_t q = 0; q < (size_t)(r.yaw_end - r.yaw_begin) * ng; q++) {
        const ys_cell *cell = &j->table.cells[base + q];
        j->failed_journaled += cell->status != YS_OK;
        j->flagged_journaled += cell->status == YS_OK && cell->flags != 0;
      }
    }
  }
  j->points_failed += j->failed_journaled;
  uint32_t pairs = 0;
  for (uint32_t p = 0; p < j->n_pairs && j->covered != NULL; p++) {
    int all = 1;
    for (uint32_t y = 0; y < ny && all; y++)
      all = j->covered[(size_t)p * ny + y];
    pairs += all;
  }
  YS__LOG(c, 1,
          "job %s: resuming from journal %s: %u of %u items (%u pairs) already done, %u to compute",
          job->name, j->journal_path, (unsigned)j->journaled, (unsigned)j->n_items, (unsigned)pairs,
          (unsigned)(j->n_items - j->journaled));
  free(j->covered);
  j->covered = NULL;
  return YS_OK;
}

void ys__jobs_free(ys__coord *c, ys__cjob *j)
{
  ys__ledger_close(c, j, 0);
  if (j->have_table)
    ys_table_free(&j->table);
  ys_job_free(&j->job);
  free(j->items);
  free(j->retry);
  free(j->scratch);
  free(j->jbuf);
  free(j->group);
  free(j->covered);
}

int ys__jobs_publish(ys__coord *c, ys__cjob *j)
{
  yawsweep_Job s;
  /* A standby writes a copy of its lead's sample, under the lead's id: the
   * workers see one coordinator, and a standby that starts later follows
   * the lead, never another standby. */
  int rc = ys__job_to_sample(&j->job, j->follow && j->lead[0] ? j->lead : c->id, &j->cut, &s);
  if (rc != YS_OK) {
    YS__ERR(c, "job %s: %s", j->job.name, ys_strerror(rc));
    return rc;
  }
  dds_return_t ret = dds_register_instance(c->w_job, &j->job_ih, &s);
  if (ret >= 0)
    ret = dds_write(c->w_job, &s);
  ys__job_sample_release(&s);
  if (ret < 0) {
    YS__ERR(c, "job %s: cannot publish: %s", j->job.name, dds_strretcode(ret));
    return YS_ERR_DDS;
  }
  j->t_start = ys__now();
  if (j->follow) {
    /* A standby's copy of the lead's sample (the same cut): the instance
     * stays alive for the workers when the lead dies, so they keep their
     * work for the takeover. */
    YS__LOG(c, 2, "job %s: following %s (%u items)", j->job.name, j->lead, (unsigned)j->n_items);
    return YS_OK;
  }
  char runs[96] = "";
  if (j->cut.yaws_per_item > 0)
    snprintf(runs, sizeof(runs), " (each pair in %u runs of up to %u yaws)",
             (unsigned)j->cut.yaw_runs, (unsigned)j->cut.yaws_per_item);
  YS__LOG(c, 1, "job %s: %zu x %zu x %zu x %zu x %zu = %" PRIu64 " points in %u items%s, table %s",
          j->job.name, j->job.shear.n, j->job.veer.n, j->job.wind_speed.n, j->job.yaw.n,
          j->job.gain.n, j->points_total, (unsigned)j->n_items, runs, j->output);
  return YS_OK;
}

int ys__jobs_rewrite(ys__coord *c, ys__cjob *j)
{
  if (j->job_ih == 0)
    return YS_OK;
  yawsweep_Job s;
  /* A standby writes a copy of its lead's sample, under the lead's id: the
   * workers see one coordinator, and a standby that starts later follows
   * the lead, never another standby. */
  int rc = ys__job_to_sample(&j->job, j->follow && j->lead[0] ? j->lead : c->id, &j->cut, &s);
  if (rc != YS_OK)
    return rc;
  dds_return_t ret = dds_write(c->w_job, &s);
  ys__job_sample_release(&s);
  return ret < 0 ? YS_ERR_DDS : YS_OK;
}

ys__cjob *ys__jobs_find(ys__coord *c, const char *id)
{
  for (size_t i = 0; i < c->n_jobs; i++)
    if (strcmp(c->jobs[i].job.name, id) == 0)
      return &c->jobs[i];
  return NULL;
}

static void job_stop_bus(ys__coord *c, ys__cjob *j)
{
  for (uint32_t k = 0; k < j->n_items; k++)
    ys__dispatch_withdraw(c, j, &j->items[k]);
  /* The job instance goes: workers drop it and release its results. A
   * standby only lets go of it: the lead still runs it, or ended it. */
  if (j->job_ih != 0) {
    if (!j->follow)
      dds_dispose_ih(c->w_job, j->job_ih);
    dds_unregister_instance_ih(c->w_job, j->job_ih);
    j->job_ih = 0;
  }
}

void ys__jobs_fail(ys__coord *c, ys__cjob *j, const char *why)
{
  /* What is accepted is kept (nothing to do after a failed commit: that
   * group is gone), then the assignments go. */
  if (ys__ledger_flush(c, j) != YS_OK)
    why = "the journal cannot be written";
  YS__ERR(c, "job %s failed: %s; %u items are safe in the journal %s", j->job.name, why,
          j->journal_path[0] ? (unsigned)(j->journaled + j->journal_puts) : 0u,
          j->journal_path[0] ? j->journal_path : "(none)");
  j->t_done = ys__now();
  job_stop_bus(c, j);
  j->state = yawsweep_JOB_FAILED;
  ys__ledger_close(c, j, 0);
  ys__progress_publish(c, j);
}

/* The folder of a file, for statvfs. */
static void dir_of(const char *path, char *dir, size_t n)
{
  ys__strlcpy(dir, path, n);
  char *slash = strrchr(dir, '/');
  if (slash != NULL)
    *(slash == dir ? slash + 1 : slash) = '\0';
  else
    ys__strlcpy(dir, ".", n);
}

/* Whether the table's file system has room for it (its NetCDF size, a
 * cell's values per point and at most as much per pair, 120 bytes each
 * today, and 64 kB of HDF5 structure, a quarter more for slack), and is writable: HDF5 can crash
 * the process at exit after a write that ran out of space, so a disk that is already full is
 * refused before it is tried. */
static int table_room(ys__coord *c, ys__cjob *j)
{
  char dir[PATH_MAX];
  dir_of(j->output, dir, sizeof(dir));
  struct statvfs sv;
  if (statvfs(dir, &sv) != 0)
    return YS_OK; /* the write says what is wrong */
  const uint64_t need = (ys_table_points(&j->table) * sizeof(ys_cell) +
                         (uint64_t)j->n_pairs * sizeof(ys_cell) + 65536) *
                        5 / 4;
  const uint64_t have = (uint64_t)sv.f_bavail * sv.f_frsize;
  if (sv.f_flag & ST_RDONLY) {
    YS__ERR(c, "job %s: cannot write the table %s: its file system (%s) is read-only", j->job.name,
            j->output, dir);
    return YS_ERR_IO;
  }
  if (have < need) {
    YS__ERR(c,
            "job %s: no room for the table %s: it needs about %" PRIu64 " kB, %s has %" PRIu64
            " kB free",
            j->job.name, j->output, need / 1024, dir, have / 1024);
    return YS_ERR_IO;
  }
  return YS_OK;
}

void ys__jobs_finish(ys__coord *c, ys__cjob *j)
{
  ys_diag d;
  char msg[1400];
  int rc;

  /* The open group is committed before anything depends on the journal
   * (the table written, then the journal removed): a table that cannot be
   * written leaves a journal that holds every result. */
  if (ys__ledger_flush(c, j) != YS_OK) {
    ys__jobs_fail(c, j, "the journal cannot be written");
    return;
  }
  j->t_done = ys__now();
  j->cpu_done = ys__cpu_seconds();
  job_stop_bus(c, j);
  ys_diag_clear(&d);
  rc = table_room(c, j);
  if (rc == YS_OK)
    rc = ys_table_write_netcdf(&j->table, j->output, &d);
  if (rc == YS_OK && j->csv[0] != '\0')
    rc = ys_table_write_csv(&j->table, j->csv, &d);
  if (rc != YS_OK) {
    /* The file layers' own words may not say that the disk is full. */
    char room[PATH_MAX + 96] = "";
    char dir[PATH_MAX];
    dir_of(d.file[0] ? d.file : j->output, dir, sizeof(dir));
    struct statvfs sv;
    if (rc != YS_ERR_IO || d.msg[0] == '\0')
      ; /* table_room said it */
    else if (statvfs(dir, &sv) == 0)
      snprintf(room, sizeof(room), " (%s: %llu kB free%s)", dir,
               (unsigned long long)sv.f_bavail * sv.f_frsize / 1024,
               (sv.f_flag & ST_RDONLY) ? ", read-only" : "");
    if (d.msg[0])
      YS__ERR(c, "job %s: %s%s", j->job.name, ys_diag_format(&d, msg, sizeof(msg)), room);
    YS__ERR(c,
            "job %s: no table written; the journal %s is kept: run the same command again to write "
            "the table",
            j->job.name, j->journal_path[0] ? j->journal_path : "(none)");
    j->state = yawsweep_JOB_FAILED;
    ys__ledger_close(c, j, 0); /* kept: a rerun resumes from it */
    ys__progress_publish(c, j);
    return;
  }
  /* The table is in place (written to a temporary name, renamed): the
   * journal has done its work. */
  ys__ledger_close(c, j, !c->o->keep_journal);
  uint64_t hash = 0;
  if (j->table.created[0] == '\0')
    ys__iso_time(j->table.created, sizeof(j->table.created));
  ys_diag_clear(&d);
  rc = ys__table_publish(&c->table_pub, &j->table, NULL, 0, &hash, &d);
  if (rc == YS_OK)
    ys__svc_add_table(&c->svc, j->table.job_name, j->table.job_hash, hash,
                      ys_table_points(&j->table), j->table.created);
  else
    YS__ERR(c, "job %s: cannot publish the table: %s", j->job.name,
            ys_diag_format(&d, msg, sizeof(msg)));
  j->state = yawsweep_JOB_DONE;
  ys__progress_publish(c, j);
  ys__progress_job_summary(c, j);
}

int ys__jobs_all_finished(const ys__coord *c)
{
  for (size_t i = 0; i < c->n_jobs; i++)
    if (c->jobs[i].state == yawsweep_JOB_RUNNING)
      return 0;
  return 1;
}

void ys__jobs_cancel_all(ys__coord *c)
{
  for (size_t i = 0; i < c->n_jobs; i++) {
    ys__cjob *j = &c->jobs[i];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    if (ys__ledger_flush(c, j) != YS_OK) {
      ys__jobs_fail(c, j, "the journal cannot be written");
      continue;
    }
    job_stop_bus(c, j);
    j->t_done = ys__now();
    j->state = yawsweep_JOB_CANCELLED;
    if (j->journal != NULL)
      YS__LOG(c, 1,
              "job %s: %u of %u items are in the journal %s; run the same job again to resume",
              j->job.name, (unsigned)(j->journaled + j->journal_puts), (unsigned)j->n_items,
              j->journal_path);
    ys__ledger_close(c, j, 0);
    ys__progress_publish(c, j);
  }
}

int ys__jobs_ref(const ys__cjob *j, uint32_t pair, yawsweep_Cell *out)
{
  const ys_table *t = &j->table;
  if (pair >= j->n_pairs || t->ref[pair].status == YS_CELL_NOT_COMPUTED)
    return 0;
  /* The table keeps a reference as a cell (ys__cell_as_reference). */
  ys__cell_to_sample(&t->ref[pair], out);
  return 1;
}
