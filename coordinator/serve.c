/* serve.c: the controller side of the bus. `yawsweep serve` publishes
 * finished tables (TRANSIENT_LOCAL, so a controller that subscribes later
 * still gets them) for as long as it runs, as a SCADA-side table server
 * would; `yawsweep listen` subscribes as a controller would and prints or
 * saves what it receives; `yawsweep status` shows the workers and jobs on the
 * bus. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ys__service.h"

#define MAX_READ 1024

static int open_bus(ys__bus *b, const ys__dds_opts *o, const char *who, dds_entity_t *ws,
                    dds_entity_t *guard)
{
  ys_diag d;
  char msg[1400], name[128];
  snprintf(name, sizeof(name), "yawsweep %s", who);
  ys_diag_clear(&d);
  if (ys__bus_open(b, o, name, &d) != YS_OK) {
    ys__err(who, "%s", ys_diag_format(&d, msg, sizeof(msg)));
    return YS_ERR_DDS;
  }
  *ws = dds_create_waitset(b->participant);
  *guard = dds_create_guardcondition(b->participant);
  if (*ws < 0 || *guard < 0 || dds_waitset_attach(*ws, *guard, 0) < 0 ||
      ys__signals_start(*guard) != YS_OK) {
    ys__err(who, "creating the waitset");
    return YS_ERR_DDS;
  }
  return YS_OK;
}

/* ---- serve ---- */

int ys__serve_main(const ys__serve_opts *o)
{
  ys__bus bus;
  dds_entity_t ws = 0, guard = 0;
  ys_table *tables = calloc(o->n_files ? o->n_files : 1, sizeof(*tables));
  size_t n_read = 0;
  int exit_code = 1;
  char msg[1400];

  memset(&bus, 0, sizeof(bus));
  ys__signals_block();
  if (tables == NULL)
    return 1;
  /* Read every file before publishing any: a bad file fails the command. */
  for (; n_read < o->n_files; n_read++) {
    ys_diag d;
    ys_diag_clear(&d);
    int rc = ys_table_read_netcdf(o->files[n_read], &tables[n_read], &d);
    if (rc != YS_OK) {
      ys__err("serve", "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
      goto out;
    }
    for (size_t k = 0; k < n_read; k++)
      if (strcmp(tables[k].job_name, tables[n_read].job_name) == 0)
        ys__log(1, "serve", "%s: table %s is also in %s; the later file wins", o->files[n_read],
                tables[n_read].job_name, o->files[k]);
  }
  if (open_bus(&bus, &o->dds, "serve", &ws, &guard) != YS_OK)
    goto out;
  dds_entity_t wr = ys__writer(&bus, YS__T_TABLE);
  if (wr < 0) {
    ys__err("serve", "creating the table writer: %s", dds_strretcode(wr));
    goto out;
  }
  for (size_t i = 0; i < n_read; i++) {
    /* A table named again in a later file: only the later one is served. */
    int later = 0;
    for (size_t k = i + 1; k < n_read; k++)
      later |= strcmp(tables[k].job_name, tables[i].job_name) == 0;
    if (later)
      continue;
    yawsweep_Table s;
    int rc = ys__table_to_sample(&tables[i], &s);
    if (rc != YS_OK) {
      ys__err("serve", "%s: %s", o->files[i], ys_strerror(rc));
      goto out;
    }
    dds_return_t ret = dds_write(wr, &s);
    ys__table_sample_free(&s);
    if (ret < 0) {
      ys__err("serve", "publishing %s: %s", o->files[i], dds_strretcode(ret));
      goto out;
    }
    ys__log(1, "serve", "serving table %s (%zu points) from %s", tables[i].job_name,
            ys_table_points(&tables[i]), o->files[i]);
  }
  double t_end = o->duration > 0 ? ys__now() + o->duration : INFINITY;
  while (!ys__stop_requested() && ys__now() < t_end) {
    dds_attach_t trig[2];
    double left = t_end - ys__now();
    dds_waitset_wait(ws, trig, 2, isfinite(left) ? DDS_SECS(left > 0 ? left : 0) : DDS_INFINITY);
  }
  /* The writer does not dispose on deletion: controllers keep the table and
   * see NOT_ALIVE_NO_WRITERS, i.e. "no server", not "withdrawn". */
  exit_code = 0;
out:
  ys__signals_stop();
  ys__bus_close(&bus);
  for (size_t i = 0; i < n_read; i++)
    ys_table_free(&tables[i]);
  free(tables);
  return exit_code;
}

/* ---- listen ---- */

static void output_name(char *buf, size_t n, const char *pattern, const char *job_id)
{
  size_t k = 0;
  for (const char *p = pattern; *p != '\0' && k + 1 < n; p++) {
    if (p[0] == '%' && p[1] == 'j') {
      for (const char *q = job_id; *q != '\0' && k + 1 < n; q++)
        buf[k++] = *q;
      p++;
    } else {
      buf[k++] = *p;
    }
  }
  buf[k] = '\0';
}

/* The CSV writer writes beside its path and renames into place, which must
 * never happen to /dev/stdout: write into a private temporary folder and
 * copy from there. */
static int csv_to_stdout(const ys_table *t, ys_diag *d)
{
  const char *tmp = getenv("TMPDIR");
  char dir[4096], path[4200];
  snprintf(dir, sizeof(dir), "%s/yawsweep-listen-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (mkdtemp(dir) == NULL)
    return ys_diag_set(d, YS_ERR_IO, dir, 0, "", "cannot create a temporary folder: %s",
                       strerror(errno));
  snprintf(path, sizeof(path), "%s/table.csv", dir);
  int rc = ys_table_write_csv(t, path, d);
  if (rc == YS_OK) {
    FILE *f = fopen(path, "r");
    char buf[65536];
    size_t n;
    if (f == NULL) {
      rc = ys_diag_set(d, YS_ERR_IO, path, 0, "", "cannot read back: %s", strerror(errno));
    } else {
      while ((n = fread(buf, 1, sizeof(buf), f)) > 0)
        if (fwrite(buf, 1, n, stdout) != n) {
          rc = ys_diag_set(d, YS_ERR_IO, "<stdout>", 0, "", "write failed");
          break;
        }
      fclose(f);
      fflush(stdout);
    }
  }
  unlink(path);
  rmdir(dir);
  return rc;
}

static void table_summary(const ys_table *t, const yawsweep_Table *s)
{
  size_t n = ys_table_points(t), failed = 0;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    if (t->cells[i].status != YS_OK) {
      failed++;
      continue;
    }
    double v = t->cells[i].power_ratio;
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
  printf("table %s: turbine %s, %zu shear x %zu veer x %zu yaw x %zu gain = %zu points, "
         "%zu failed, power_ratio %.6g..%.6g, model %s/%s %zux%zu, job hash %016" PRIx64
         ", created %s by yawsweep %s\n",
         t->job_name, t->turbine_name, t->n_shear, t->n_veer, t->n_yaw, t->n_gain, n, failed, lo,
         hi, t->induction, t->rotor_speed, t->n_radial, t->n_azimuth, t->job_hash, s->created,
         s->software_version);
  fflush(stdout);
}

int ys__listen_main(const ys__listen_opts *o)
{
  ys__bus bus;
  dds_entity_t ws = 0, guard = 0;
  int exit_code = 1;
  long got = 0;
  char msg[1400];

  memset(&bus, 0, sizeof(bus));
  ys__signals_block();
  if (open_bus(&bus, &o->dds, "listen", &ws, &guard) != YS_OK)
    goto out;
  dds_entity_t rd = ys__reader(&bus, YS__T_TABLE, 0);
  dds_entity_t rc = rd > 0 ? dds_create_readcondition(rd, DDS_ANY_STATE) : rd;
  if (rd < 0 || rc < 0 || dds_waitset_attach(ws, rc, 0) < 0) {
    ys__err("listen", "creating the table reader: %s", dds_strretcode(rd < 0 ? rd : rc));
    goto out;
  }
  ys__log(2, "listen", "waiting for tables on domain %d", bus.domain);
  double t_end = o->timeout > 0 ? ys__now() + o->timeout : INFINITY;
  while (!ys__stop_requested() && (o->count <= 0 || got < o->count)) {
    double left = t_end - ys__now();
    if (left <= 0) {
      ys__err("listen", "%ld of %ld table%s received within %g s", got, o->count,
              o->count == 1 ? "" : "s", o->timeout);
      goto out;
    }
    dds_attach_t trig[2];
    dds_waitset_wait(ws, trig, 2, isfinite(left) ? DDS_SECS(left) : DDS_INFINITY);
    void *buf[4] = {NULL};
    dds_sample_info_t si[4];
    int n = dds_take(rd, buf, si, 4, 4);
    for (int i = 0; i < n; i++) {
      const yawsweep_Table *s = buf[i];
      if (!si[i].valid_data) {
        ys__log(2, "listen", "table %s: %s", s->job_id,
                si[i].instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE ? "withdrawn"
                                                                              : "server gone");
        continue;
      }
      if (o->job != NULL && strcmp(o->job, s->job_id) != 0)
        continue;
      ys_table t;
      ys_diag d;
      ys_diag_clear(&d);
      int r = ys__table_from_sample(s, &t, &d);
      if (r != YS_OK) {
        ys__err("listen", "ignoring a malformed table: %s", ys_diag_format(&d, msg, sizeof(msg)));
        continue;
      }
      table_summary(&t, s);
      int ok = 1;
      if (o->output != NULL) {
        char path[4096];
        output_name(path, sizeof(path), o->output, s->job_id);
        ys_diag_clear(&d);
        if ((r = ys_table_write_netcdf(&t, path, &d)) != YS_OK) {
          ys__err("listen", "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(r));
          ok = 0;
        } else {
          ys__log(1, "listen", "table %s saved to %s", s->job_id, path);
        }
      }
      if (o->csv != NULL) {
        char path[4096];
        ys_diag_clear(&d);
        if (strcmp(o->csv, "-") == 0) {
          r = csv_to_stdout(&t, &d);
        } else {
          output_name(path, sizeof(path), o->csv, s->job_id);
          r = ys_table_write_csv(&t, path, &d);
        }
        if (r != YS_OK) {
          ys__err("listen", "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(r));
          ok = 0;
        }
      }
      ys_table_free(&t);
      if (!ok) {
        dds_return_loan(rd, buf, n);
        goto out;
      }
      got++;
    }
    if (n > 0)
      dds_return_loan(rd, buf, n);
  }
  exit_code = (o->count <= 0 || got >= o->count) ? 0 : 1;
out:
  ys__signals_stop();
  ys__bus_close(&bus);
  return exit_code;
}

/* ---- status ---- */

static const char *job_state_name(int32_t s)
{
  switch (s) {
  case yawsweep_JOB_RUNNING: return "running";
  case yawsweep_JOB_DONE: return "done";
  case yawsweep_JOB_FAILED: return "failed";
  case yawsweep_JOB_CANCELLED: return "cancelled";
  default: return "?";
  }
}

static int count_live_workers(dds_entity_t rd)
{
  void *buf[MAX_READ] = {NULL};
  dds_sample_info_t si[MAX_READ];
  int n = dds_read_mask(rd, buf, si, MAX_READ, MAX_READ,
                        DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  int live = 0;
  for (int i = 0; i < n; i++)
    live += si[i].valid_data;
  if (n > 0)
    dds_return_loan(rd, buf, n);
  return live;
}

int ys__status_main(const ys__status_opts *o)
{
  ys__bus bus;
  dds_entity_t ws = 0, guard = 0;
  int exit_code = 1;

  memset(&bus, 0, sizeof(bus));
  ys__signals_block();
  if (open_bus(&bus, &o->dds, "status", &ws, &guard) != YS_OK)
    goto out;
  dds_entity_t r_status = ys__reader(&bus, YS__T_STATUS, 0);
  dds_entity_t r_progress = ys__reader(&bus, YS__T_PROGRESS, 0);
  if (r_status < 0 || r_progress < 0) {
    ys__err("status", "creating readers");
    goto out;
  }
  double t_end = ys__now() + o->wait;
  int live = 0;
  while (!ys__stop_requested() && ys__now() < t_end) {
    ys__sleep(0.1);
    live = count_live_workers(r_status);
    if (o->want_workers > 0 && live >= (int)o->want_workers)
      break;
  }

  void *buf[MAX_READ] = {NULL};
  dds_sample_info_t si[MAX_READ];
  int n = dds_read_mask(r_status, buf, si, MAX_READ, MAX_READ,
                        DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  live = 0;
  int stale = 0;
  dds_time_t t_now = dds_time();
  printf("%-40s %-8s %8s %5s %6s %10s %12s %10s %7s\n", "worker", "state", "capacity", "load",
         "queued", "items", "points", "compute_s", "beat_s");
  for (int i = 0; i < n; i++) {
    const yawsweep_WorkerStatus *s = buf[i];
    if (!si[i].valid_data)
      continue;
    live++;
    /* Heartbeat age: since the writer stamped its last status (the clocks
     * of two hosts may differ by their skew). Stale: more than three of the
     * worker's own periods (the coordinator's shortest deadline) and 0.5 s:
     * alive for DDS, but not beating (stopped, hung, or a slow link). */
    double age = (double)(t_now - si[i].source_timestamp) / 1e9;
    double limit = 3 * s->heartbeat_period;
    int is_stale = age > (limit > 0.5 ? limit : 0.5);
    stale += is_stale;
    char id[64];
    size_t m = 0;
    for (const char *q = s->worker_id; *q && m + 1 < sizeof(id); q++)
      id[m++] = (unsigned char)*q < 0x20 || (unsigned char)*q >= 0x7f ? '?' : *q;
    id[m] = '\0';
    printf("%-40s %-8s %8u %5u %6u %10" PRIu64 " %12" PRIu64 " %10.1f %7.1f%s\n", id,
           s->state == yawsweep_WORKER_READY ? "ready" : "stopping", (unsigned)s->capacity,
           (unsigned)s->load, (unsigned)s->queued, s->items_done, s->points_done,
           s->compute_seconds, age, is_stale ? " STALE" : "");
  }
  if (n > 0)
    dds_return_loan(r_status, buf, n);
  if (stale > 0)
    printf("%d live worker%s, %d stale (no heartbeat for more than 3 periods)\n", live,
           live == 1 ? "" : "s", stale);
  else
    printf("%d live worker%s\n", live, live == 1 ? "" : "s");

  memset(buf, 0, sizeof(buf));
  n = dds_read(r_progress, buf, si, MAX_READ, MAX_READ);
  for (int i = 0; i < n; i++) {
    const yawsweep_Progress *p = buf[i];
    if (!si[i].valid_data)
      continue;
    printf("job %s (%s): %s, %" PRIu64 "/%" PRIu64 " points, %.1f points/s, %u/%u items, "
           "%u in flight, %" PRIu64 " rejected, %" PRIu64 " duplicate%s%s\n",
           p->job_id, p->coordinator_id, job_state_name(p->state), p->points_done, p->points_total,
           p->points_per_second, (unsigned)p->items_done, (unsigned)p->items_total,
           (unsigned)p->items_in_flight, p->results_rejected, p->results_duplicate,
           p->output[0] ? ", table " : "", p->output);
    printf("  %u item%s from the journal%s%s, %u reassigned, %" PRIu64 " late result%s accepted, "
           "%u worker loss%s, %" PRIu64 " status%s rejected, %" PRIu64 " result%s for other jobs\n",
           (unsigned)p->items_journaled, p->items_journaled == 1 ? "" : "s",
           p->journal[0] ? " " : "", p->journal, (unsigned)p->items_reassigned, p->results_late,
           p->results_late == 1 ? "" : "s", (unsigned)p->workers_lost,
           p->workers_lost == 1 ? "" : "es", p->statuses_rejected,
           p->statuses_rejected == 1 ? "" : "es", p->results_other_job,
           p->results_other_job == 1 ? "" : "s");
    for (uint32_t k = 0; k < p->rejections._length; k++) {
      char reason[64];
      size_t m = 0;
      /* The reasons come off the bus: print them harmlessly. */
      for (const char *q = p->rejections._buffer[k].reason; *q && m + 1 < sizeof(reason); q++)
        reason[m++] = (unsigned char)*q < 0x20 || (unsigned char)*q >= 0x7f ? '?' : *q;
      reason[m] = '\0';
      printf("  rejected %" PRIu64 " %s\n", p->rejections._buffer[k].n, reason);
    }
  }
  if (n > 0)
    dds_return_loan(r_progress, buf, n);
  exit_code = o->want_workers > 0 && live < (int)o->want_workers ? 1 : 0;
  if (exit_code != 0)
    ys__err("status", "%d of %u workers seen within %g s", live, o->want_workers, o->wait);
out:
  ys__signals_stop();
  ys__bus_close(&bus);
  return exit_code;
}
