/* coordinator.c: `yawsweep coordinator`: publishes jobs, cuts each grid into
 * items of (shear, veer) pairs (one pair computes its aligned reference once
 * for all its yaw x gain points), hands items to live workers with flow
 * control, validates and de-duplicates every result, fills the table as
 * results arrive, publishes progress, and at the end writes the table files
 * and publishes the table (TRANSIENT_LOCAL) for controllers.
 *
 * Flow control: a worker advertises its capacity (compute threads); it gets at
 * most capacity + prefetch items in flight, so it always has the next item
 * at hand while computing one, and no worker idles while items remain. A
 * worker that disposes its status, loses liveliness or stops beating for
 * worker_timeout seconds is lost: its items go back to the queue and are
 * assigned again; a late result from it is still accepted once (results are
 * keyed by (job, item) and de-duplicated). */
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ys__service.h"

#define WHO          "coordinator"
#define N_ATTEMPTS   4    /* assignments remembered per item, for validating late results */
#define TAKE_BATCH   16   /* samples taken per dds_take */
#define TICK         0.1  /* s, waitset timeout: liveness checks, progress */
#define PROGRESS_DT  0.5  /* s between Progress samples */
#define BAR_DT       0.2  /* s between progress bar redraws */
#define RATE_WINDOW  10.0 /* s over which points/s is measured */
#define RATE_SAMPLES 64
#define MAX_CAPACITY 256

enum { ITEM_PENDING = 0, ITEM_ASSIGNED = 1, ITEM_DONE = 2 };

typedef struct citem {
  uint8_t state;
  uint8_t n_att;            /* attempts so far (att[] holds the last N_ATTEMPTS) */
  int32_t worker;           /* current assignee, -1 */
  dds_instance_handle_t ih; /* the current Assignment instance */
  struct {
    int32_t worker;
    uint64_t seq;
  } att[N_ATTEMPTS];
} citem;

typedef struct cjob {
  ys_job job;
  ys_table table;
  int have_table;
  char output[PATH_MAX];
  char csv[PATH_MAX];
  uint64_t hash;
  uint32_t ppi, n_pairs, n_items, points_per_pair;
  citem *items;
  ys_cell *scratch; /* one pair's cells, for ys_table_set_pair */
  uint32_t next_fresh;
  uint32_t *retry;
  uint32_t n_retry;
  uint32_t items_done, in_flight;
  uint64_t points_total, points_done, points_failed;
  uint64_t rejected, duplicate;
  double t_start, t_done, compute;
  int state; /* yawsweep_JOB_* */
  dds_instance_handle_t job_ih;
  double t_progress;
} cjob;

typedef struct cworker {
  char id[64];
  int alive, ready, warned;
  uint64_t refuses; /* bit i: the worker cannot compute job i (i < 64) */
  uint32_t capacity, in_flight;
  double last_seen;
  uint64_t heartbeat;
  uint64_t items, points;
  double compute;
} cworker;

typedef struct coord {
  const ys__coord_opts *o;
  ys__bus bus;
  dds_entity_t w_job, w_assign, w_progress, w_table, r_status, r_result;
  dds_entity_t ws, guard, rc_status, rc_result;
  cjob *jobs;
  size_t n_jobs, rr_job;
  cworker *workers;
  size_t n_workers, cap_workers, rr_worker;
  char id[64];
  uint64_t seq;
  uint64_t foreign; /* results for jobs of other coordinators */
  int bar, bar_drawn;
  double t_bar;
  double rate_t[RATE_SAMPLES];
  uint64_t rate_done[RATE_SAMPLES];
  size_t rate_n, rate_head;
  double t_rate;
} coord;

static void bar_clear(coord *c)
{
  if (c->bar_drawn) {
    fputs("\r\033[K", stderr);
    c->bar_drawn = 0;
  }
}

#define LOG(c, level, ...)                                                                         \
  do {                                                                                             \
    if ((level) <= ys__verbosity) {                                                                \
      bar_clear(c);                                                                                \
      ys__log((level), WHO, __VA_ARGS__);                                                          \
    }                                                                                              \
  } while (0)
#define ERR(c, ...)                                                                                \
  do {                                                                                             \
    bar_clear(c);                                                                                  \
    ys__err(WHO, __VA_ARGS__);                                                                     \
  } while (0)

/* ---- jobs ---- */

static int output_dir_writable(const char *path)
{
  char dir[PATH_MAX];
  ys__strlcpy(dir, path, sizeof(dir));
  char *slash = strrchr(dir, '/');
  if (slash == NULL)
    snprintf(dir, sizeof(dir), ".");
  else if (slash == dir)
    dir[1] = '\0';
  else
    *slash = '\0';
  return access(dir, W_OK) == 0;
}

static int job_prepare(coord *c, cjob *j, const char *file)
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
      ERR(c, "the built-in demo job: %s", ys_strerror(rc));
    else
      ERR(c, "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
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
  if (!output_dir_writable(j->output)) {
    ERR(c, "job %s: cannot write the table %s: %s", job->name, j->output, strerror(errno));
    return YS_ERR_IO;
  }
  if (j->csv[0] != '\0' && !output_dir_writable(j->csv)) {
    ERR(c, "job %s: cannot write the CSV export %s: %s", job->name, j->csv, strerror(errno));
    return YS_ERR_IO;
  }

  size_t pairs = job->shear.n * job->veer.n;
  size_t ppp = job->yaw.n * job->gain.n;
  j->ppi = c->o->pairs_per_item ? c->o->pairs_per_item : 1;
  if (pairs == 0 || ppp == 0 || pairs > UINT32_MAX / 2 || ppp > UINT32_MAX / 2 ||
      (uint64_t)j->ppi * ppp > 4u * 1024 * 1024) {
    ERR(c, "job %s: grid of %zu pairs x %zu points per pair cannot be cut into items of %u pairs",
        job->name, pairs, ppp, (unsigned)j->ppi);
    return YS_ERR_RANGE;
  }
  j->n_pairs = (uint32_t)pairs;
  j->points_per_pair = (uint32_t)ppp;
  j->n_items = ys__job_items(job, j->ppi);
  j->points_total = (uint64_t)pairs * ppp;
  j->hash = ys_job_hash(job);
  j->items = calloc(j->n_items, sizeof(*j->items));
  j->retry = calloc(j->n_items, sizeof(*j->retry));
  j->scratch = calloc(ppp, sizeof(*j->scratch));
  if (j->items == NULL || j->retry == NULL || j->scratch == NULL)
    return YS_ERR_NOMEM;
  for (uint32_t k = 0; k < j->n_items; k++)
    j->items[k].worker = -1;
  if ((rc = ys_table_init(&j->table, job)) != YS_OK) {
    ERR(c, "job %s: cannot allocate the table: %s", job->name, ys_strerror(rc));
    return rc;
  }
  j->have_table = 1;
  j->state = yawsweep_JOB_RUNNING;
  return YS_OK;
}

static void job_free(cjob *j)
{
  if (j->have_table)
    ys_table_free(&j->table);
  ys_job_free(&j->job);
  free(j->items);
  free(j->retry);
  free(j->scratch);
}

static int job_publish(coord *c, cjob *j)
{
  yawsweep_Job s;
  int rc = ys__job_to_sample(&j->job, c->id, j->ppi, &s);
  if (rc != YS_OK) {
    ERR(c, "job %s: %s", j->job.name, ys_strerror(rc));
    return rc;
  }
  dds_return_t ret = dds_register_instance(c->w_job, &j->job_ih, &s);
  if (ret >= 0)
    ret = dds_write(c->w_job, &s);
  ys__job_sample_release(&s);
  if (ret < 0) {
    ERR(c, "job %s: cannot publish: %s", j->job.name, dds_strretcode(ret));
    return YS_ERR_DDS;
  }
  j->t_start = ys__now();
  LOG(c, 1, "job %s: %zu x %zu x %zu x %zu = %" PRIu64 " points in %u items, table %s", j->job.name,
      j->job.shear.n, j->job.veer.n, j->job.yaw.n, j->job.gain.n, j->points_total,
      (unsigned)j->n_items, j->output);
  return YS_OK;
}

/* ---- workers ---- */

static cworker *worker_find(coord *c, const char *id, int create)
{
  for (size_t i = 0; i < c->n_workers; i++)
    if (strcmp(c->workers[i].id, id) == 0)
      return &c->workers[i];
  if (!create)
    return NULL;
  if (c->n_workers == c->cap_workers) {
    size_t cap = c->cap_workers ? 2 * c->cap_workers : 16;
    cworker *w = realloc(c->workers, cap * sizeof(*w));
    if (w == NULL)
      return NULL;
    c->workers = w;
    c->cap_workers = cap;
  }
  cworker *w = &c->workers[c->n_workers++];
  memset(w, 0, sizeof(*w));
  ys__strlcpy(w->id, id, sizeof(w->id));
  return w;
}

static size_t live_workers(const coord *c)
{
  size_t n = 0;
  for (size_t i = 0; i < c->n_workers; i++)
    n += c->workers[i].alive != 0;
  return n;
}

static void assignment_withdraw(coord *c, citem *it)
{
  if (it->ih != 0) {
    /* Dispose, then unregister: the worker learns the item is settled, and
     * the writer's transient-local history forgets the instance. */
    dds_dispose_ih(c->w_assign, it->ih);
    dds_unregister_instance_ih(c->w_assign, it->ih);
    it->ih = 0;
  }
}

static void item_requeue(coord *c, cjob *j, uint32_t k)
{
  citem *it = &j->items[k];
  if (it->state != ITEM_ASSIGNED)
    return;
  if (it->worker >= 0 && c->workers[it->worker].in_flight > 0)
    c->workers[it->worker].in_flight--;
  assignment_withdraw(c, it);
  it->state = ITEM_PENDING;
  it->worker = -1;
  j->in_flight--;
  j->retry[j->n_retry++] = k;
}

static void worker_lost(coord *c, cworker *w, const char *why)
{
  if (!w->alive)
    return;
  w->alive = 0;
  w->ready = 0;
  int32_t slot = (int32_t)(w - c->workers);
  unsigned requeued = 0;
  for (size_t jj = 0; jj < c->n_jobs; jj++) {
    cjob *j = &c->jobs[jj];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    for (uint32_t k = 0; k < j->n_items && w->in_flight > 0; k++)
      if (j->items[k].state == ITEM_ASSIGNED && j->items[k].worker == slot) {
        item_requeue(c, j, k);
        requeued++;
      }
  }
  w->in_flight = 0;
  LOG(c, requeued ? 1 : 2, "worker %s lost (%s); %u item%s reassigned", w->id, why, requeued,
      requeued == 1 ? "" : "s");
}

static void take_status(coord *c)
{
  void *buf[TAKE_BATCH];
  dds_sample_info_t si[TAKE_BATCH];
  int n;
  do {
    memset(buf, 0, sizeof(buf));
    n = dds_take(c->r_status, buf, si, TAKE_BATCH, TAKE_BATCH);
    if (n < 0) {
      ERR(c, "reading worker status: %s", dds_strretcode(n));
      return;
    }
    double now = ys__now();
    for (int i = 0; i < n; i++) {
      const yawsweep_WorkerStatus *s = buf[i];
      cworker *w = worker_find(c, s->worker_id, si[i].valid_data);
      if (w == NULL)
        continue;
      if (si[i].valid_data) {
        if (s->protocol != yawsweep_PROTOCOL_VERSION) {
          if (!w->warned)
            LOG(c, 1, "ignoring worker %s: protocol %d, this coordinator speaks %d", w->id,
                (int)s->protocol, yawsweep_PROTOCOL_VERSION);
          w->warned = 1;
          continue;
        }
        if (!w->alive) /* the progress bar counts workers; the log need not */
          LOG(c, c->bar ? 2 : 1, "worker %s joined (%s, capacity %u)", w->id, s->version,
              (unsigned)s->capacity);
        w->alive = 1;
        w->ready = s->state == yawsweep_WORKER_READY;
        w->capacity = s->capacity < 1 ? 1 : s->capacity > MAX_CAPACITY ? MAX_CAPACITY : s->capacity;
        w->heartbeat = s->heartbeat;
        w->last_seen = now;
      }
      if (si[i].instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE)
        worker_lost(c, w, "left");
      else if (si[i].instance_state == DDS_NOT_ALIVE_NO_WRITERS_INSTANCE_STATE)
        worker_lost(c, w, "no longer alive");
    }
    if (n > 0)
      dds_return_loan(c->r_status, buf, n);
  } while (n == TAKE_BATCH);
}

static void check_timeouts(coord *c)
{
  double now = ys__now();
  for (size_t i = 0; i < c->n_workers; i++) {
    cworker *w = &c->workers[i];
    if (w->alive && now - w->last_seen > c->o->worker_timeout)
      worker_lost(c, w, "heartbeat timed out");
  }
}

/* ---- assignment ---- */

static int job_next_item(cjob *j, uint32_t *k)
{
  while (j->n_retry > 0) {
    uint32_t r = j->retry[--j->n_retry];
    if (j->items[r].state == ITEM_PENDING) {
      *k = r;
      return 1;
    }
  }
  while (j->next_fresh < j->n_items) {
    uint32_t r = j->next_fresh++;
    if (j->items[r].state == ITEM_PENDING) {
      *k = r;
      return 1;
    }
  }
  return 0;
}

static int assign(coord *c, cjob *j, uint32_t k, int32_t slot)
{
  cworker *w = &c->workers[slot];
  citem *it = &j->items[k];
  yawsweep_Assignment a;
  memset(&a, 0, sizeof(a));
  ys__strlcpy(a.worker_id, w->id, sizeof(a.worker_id));
  ys__strlcpy(a.job_id, j->job.name, sizeof(a.job_id));
  a.item = k;
  a.job_hash = j->hash;
  ys__strlcpy(a.coordinator_id, c->id, sizeof(a.coordinator_id));
  a.seq = ++c->seq;
  a.pair_begin = k * j->ppi;
  a.pair_end = a.pair_begin + j->ppi > j->n_pairs ? j->n_pairs : a.pair_begin + j->ppi;

  dds_instance_handle_t ih = 0;
  dds_return_t ret = dds_register_instance(c->w_assign, &ih, &a);
  if (ret >= 0)
    ret = dds_write(c->w_assign, &a);
  if (ret < 0) {
    ERR(c, "assigning %s item %u to %s: %s", j->job.name, (unsigned)k, w->id, dds_strretcode(ret));
    j->retry[j->n_retry++] = k;
    return YS_ERR_DDS;
  }
  it->state = ITEM_ASSIGNED;
  it->worker = slot;
  it->ih = ih;
  it->att[it->n_att % N_ATTEMPTS].worker = slot;
  it->att[it->n_att % N_ATTEMPTS].seq = a.seq;
  if (it->n_att < UINT8_MAX)
    it->n_att++;
  w->in_flight++;
  j->in_flight++;
  return YS_OK;
}

static void schedule(coord *c)
{
  if (c->n_workers == 0 || c->n_jobs == 0)
    return;
  for (int progress = 1; progress;) {
    progress = 0;
    for (size_t n = 0; n < c->n_workers; n++) {
      size_t i = (c->rr_worker + n) % c->n_workers;
      cworker *w = &c->workers[i];
      if (!w->alive || !w->ready || w->in_flight >= w->capacity + c->o->prefetch)
        continue;
      /* Round-robin over the jobs that still have items to hand out. */
      int found = 0;
      for (size_t m = 0; m < c->n_jobs && !found; m++) {
        size_t ji = (c->rr_job + m) % c->n_jobs;
        cjob *j = &c->jobs[ji];
        uint32_t k;
        if (j->state != yawsweep_JOB_RUNNING || (ji < 64 && (w->refuses >> ji) & 1) ||
            !job_next_item(j, &k))
          continue;
        c->rr_job = (c->rr_job + m + 1) % c->n_jobs;
        if (assign(c, j, k, (int32_t)i) == YS_OK)
          progress = found = 1;
      }
      if (!found)
        continue; /* nothing this worker may take; others may still */
    }
    c->rr_worker = (c->rr_worker + 1) % c->n_workers;
  }
}

/* ---- results ---- */

static cjob *job_by_id(coord *c, const char *id)
{
  for (size_t i = 0; i < c->n_jobs; i++)
    if (strcmp(c->jobs[i].job.name, id) == 0)
      return &c->jobs[i];
  return NULL;
}

static int cell_ok(const yawsweep_Cell *x, int reference)
{
  if (!ys__status_known(x->status))
    return 0;
  if (x->status != YS_OK)
    return 1; /* an explicit failure: the values are not used */
  if (!isfinite(x->omega) || !isfinite(x->power) || !isfinite(x->torque) || !isfinite(x->thrust))
    return 0;
  if (reference)
    return 1;
  return isfinite(x->power_ratio) && isfinite(x->rotor_speed_ratio) && isfinite(x->torque_ratio) &&
         isfinite(x->thrust_ratio);
}

static const char REFUSED[] = "refused";

/* Every check a result must pass before it touches the table. Returns NULL
 * when it is acceptable, REFUSED for a worker's "cannot do it" answer (status
 * < 0, no values), else the reason. */
static const char *result_invalid(coord *c, cjob *j, const yawsweep_Result *r, cworker **wout)
{
  if (r->job_hash != j->hash)
    return "job hash differs from the job's";
  if (r->item >= j->n_items)
    return "item out of range";
  uint32_t pb = r->item * j->ppi;
  uint32_t pe = pb + j->ppi > j->n_pairs ? j->n_pairs : pb + j->ppi;
  if (r->pair_begin != pb || r->pair_end != pe)
    return "pair range does not match the item";
  cworker *w = worker_find(c, r->worker_id, 0);
  if (w == NULL)
    return "from an unknown worker";
  const citem *it = &j->items[r->item];
  int32_t slot = (int32_t)(w - c->workers);
  int assigned = 0;
  for (int a = 0; a < N_ATTEMPTS && a < it->n_att; a++)
    if (it->att[a].worker == slot && it->att[a].seq == r->seq)
      assigned = 1;
  if (!assigned)
    return "item was not assigned to that worker";
  uint32_t npairs = pe - pb;
  if (r->status != YS_OK && r->reference._length == 0 && r->cells._length == 0 &&
      ys__status_known(r->status)) {
    *wout = w;
    return REFUSED; /* the worker cannot compute this job: not an error of the data */
  }
  if (r->reference._length != npairs)
    return "reference length does not match the pairs";
  if (r->cells._length != (uint64_t)npairs * j->points_per_pair)
    return "cell count does not match the pairs x yaw x gain";
  if (!ys__status_known(r->status))
    return "unknown item status";
  if (!isfinite(r->compute_seconds) || r->compute_seconds < 0)
    return "compute time is not a finite non-negative number";
  for (uint32_t p = 0; p < npairs; p++)
    if (!cell_ok(&r->reference._buffer[p], 1))
      return "reference is neither finite nor an explicit failure";
  for (uint32_t i = 0; i < r->cells._length; i++)
    if (!cell_ok(&r->cells._buffer[i], 0))
      return "a cell is neither finite nor an explicit failure";
  *wout = w;
  return NULL;
}

static void job_finish(coord *c, cjob *j);

static void result_accept(coord *c, cjob *j, const yawsweep_Result *r, cworker *w)
{
  citem *it = &j->items[r->item];
  ys_table *t = &j->table;
  uint32_t ppp = j->points_per_pair;
  uint64_t failed = 0;
  for (uint32_t p = r->pair_begin; p < r->pair_end; p++) {
    uint32_t k = p - r->pair_begin;
    ys_cell ref;
    ys__cell_from_sample(&r->reference._buffer[k], &ref);
    for (uint32_t q = 0; q < ppp; q++) {
      const yawsweep_Cell *x = &r->cells._buffer[(size_t)k * ppp + q];
      ys__cell_from_sample(x, &j->scratch[q]);
      failed += x->status != YS_OK;
    }
    /* The same store as ys_table_compute_local, so both make the same table. */
    ys_table_set_pair(t, p / t->n_veer, p % t->n_veer, j->scratch, &ref);
  }
  uint64_t npts = (uint64_t)(r->pair_end - r->pair_begin) * ppp;
  if (it->state == ITEM_ASSIGNED) {
    if (it->worker >= 0 && c->workers[it->worker].in_flight > 0)
      c->workers[it->worker].in_flight--;
    j->in_flight--;
  }
  assignment_withdraw(c, it);
  it->state = ITEM_DONE;
  it->worker = -1;
  j->items_done++;
  j->points_done += npts;
  j->points_failed += failed;
  j->compute += r->compute_seconds;
  w->items++;
  w->points += npts;
  w->compute += r->compute_seconds;
  if (j->items_done == j->n_items)
    job_finish(c, j);
}

/* A worker that cannot compute a job (it refused the job's data, e.g. a
 * different software version, or ran out of memory) answers with a
 * refusal: its item goes back to the queue and to other workers. */
static void result_refused(coord *c, cjob *j, const yawsweep_Result *r, cworker *w)
{
  citem *it = &j->items[r->item];
  size_t ji = (size_t)(j - c->jobs);
  int32_t slot = (int32_t)(w - c->workers);
  if (ji < 64 && !((w->refuses >> ji) & 1)) {
    w->refuses |= UINT64_C(1) << ji;
    LOG(c, 1, "worker %s cannot compute job %s (%s); its items go to other workers", w->id,
        j->job.name, ys_strerror(r->status));
  }
  j->rejected++;
  if (it->state == ITEM_ASSIGNED && it->worker == slot)
    item_requeue(c, j, r->item);
}

static void take_results(coord *c)
{
  void *buf[TAKE_BATCH];
  dds_sample_info_t si[TAKE_BATCH];
  int n;
  do {
    memset(buf, 0, sizeof(buf));
    n = dds_take(c->r_result, buf, si, TAKE_BATCH, TAKE_BATCH);
    if (n < 0) {
      ERR(c, "reading results: %s", dds_strretcode(n));
      return;
    }
    for (int i = 0; i < n; i++) {
      const yawsweep_Result *r = buf[i];
      if (!si[i].valid_data)
        continue; /* a worker unregistering a result we already hold */
      cjob *j = job_by_id(c, r->job_id);
      if (j == NULL) {
        c->foreign++; /* another coordinator's job on the same bus */
        continue;
      }
      if (r->item < j->n_items && j->items[r->item].state == ITEM_DONE) {
        j->duplicate++;
        continue;
      }
      if (j->state != yawsweep_JOB_RUNNING)
        continue;
      cworker *w = NULL;
      const char *why = result_invalid(c, j, r, &w);
      if (why == REFUSED) {
        result_refused(c, j, r, w);
        continue;
      }
      if (why != NULL) {
        j->rejected++;
        LOG(c, 1, "rejected result for %s item %u from %s: %s", r->job_id, (unsigned)r->item,
            r->worker_id, why);
        continue;
      }
      result_accept(c, j, r, w);
    }
    if (n > 0)
      dds_return_loan(c->r_result, buf, n);
  } while (n == TAKE_BATCH);
}

/* ---- progress ---- */

static void progress_publish(coord *c, cjob *j)
{
  yawsweep_Progress p;
  memset(&p, 0, sizeof(p));
  double now = ys__now();
  ys__strlcpy(p.job_id, j->job.name, sizeof(p.job_id));
  p.job_hash = j->hash;
  ys__strlcpy(p.coordinator_id, c->id, sizeof(p.coordinator_id));
  p.state = j->state;
  p.points_total = j->points_total;
  p.points_done = j->points_done;
  p.points_failed = j->points_failed;
  p.items_total = j->n_items;
  p.items_done = j->items_done;
  p.items_in_flight = j->in_flight;
  p.live_workers = (uint32_t)live_workers(c);
  p.results_rejected = j->rejected;
  p.results_duplicate = j->duplicate;
  double end = j->state == yawsweep_JOB_RUNNING ? now : j->t_done;
  p.elapsed_seconds = end - j->t_start;
  p.points_per_second = p.elapsed_seconds > 0 ? (double)j->points_done / p.elapsed_seconds : 0;
  p.eta_seconds = j->state != yawsweep_JOB_RUNNING ? 0
                  : p.points_per_second > 0
                      ? (double)(j->points_total - j->points_done) / p.points_per_second
                      : NAN;
  p.compute_seconds = j->compute;
  if (j->state == yawsweep_JOB_DONE)
    ys__strlcpy(p.output, j->output, sizeof(p.output));
  dds_return_t ret = dds_write(c->w_progress, &p);
  if (ret < 0)
    LOG(c, 1, "publishing progress of %s: %s", j->job.name, dds_strretcode(ret));
  j->t_progress = now;
}

static void rate_sample(coord *c, double now, uint64_t done)
{
  c->rate_t[c->rate_head] = now;
  c->rate_done[c->rate_head] = done;
  c->rate_head = (c->rate_head + 1) % RATE_SAMPLES;
  if (c->rate_n < RATE_SAMPLES)
    c->rate_n++;
}

/* Points per second over the last RATE_WINDOW seconds. */
static double rate_now(const coord *c, double now, uint64_t done)
{
  double t0 = now, best = 0;
  uint64_t d0 = done;
  for (size_t i = 0; i < c->rate_n; i++) {
    size_t k = (c->rate_head + RATE_SAMPLES - 1 - i) % RATE_SAMPLES;
    if (now - c->rate_t[k] > RATE_WINDOW)
      break;
    t0 = c->rate_t[k];
    d0 = c->rate_done[k];
  }
  if (now - t0 > 0.5)
    best = (double)(done - d0) / (now - t0);
  return best;
}

static void fmt_duration(char *buf, size_t n, double s)
{
  if (!isfinite(s) || s < 0)
    snprintf(buf, n, "--:--");
  else if (s < 3600)
    snprintf(buf, n, "%d:%02d", (int)s / 60, (int)s % 60);
  else
    snprintf(buf, n, "%d:%02d:%02d", (int)s / 3600, ((int)s / 60) % 60, (int)s % 60);
}

static void bar_draw(coord *c, double now)
{
  uint64_t total = 0, done = 0;
  for (size_t i = 0; i < c->n_jobs; i++) {
    total += c->jobs[i].points_total;
    done += c->jobs[i].points_done;
  }
  if (now - c->t_rate >= 0.5) {
    rate_sample(c, now, done);
    c->t_rate = now;
  }
  if (!c->bar || now - c->t_bar < BAR_DT)
    return;
  c->t_bar = now;
  double rate = rate_now(c, now, done);
  char eta[32];
  fmt_duration(eta, sizeof(eta), rate > 0 ? (double)(total - done) / rate : NAN);
  const int width = 24;
  int fill = total ? (int)((double)width * (double)done / (double)total) : 0;
  char bar[32];
  for (int i = 0; i < width; i++)
    bar[i] = i < fill ? '#' : '-';
  bar[width] = '\0';
  size_t live = live_workers(c);
  fprintf(stderr,
          "\r\033[K[%s] %3d%% %" PRIu64 "/%" PRIu64 " points  %.1f points/s  ETA %s  %zu worker%s",
          bar, total ? (int)(100.0 * (double)done / (double)total) : 0, done, total, rate, eta,
          live, live == 1 ? "" : "s");
  if (live == 0)
    fputs(" (waiting for workers)", stderr);
  fflush(stderr);
  c->bar_drawn = 1;
}

/* ---- the end of a job ---- */

static void job_finish(coord *c, cjob *j)
{
  ys_diag d;
  char msg[1400];
  int rc;

  j->t_done = ys__now();
  /* The job instance goes: workers drop it and release its results. */
  if (j->job_ih != 0) {
    dds_dispose_ih(c->w_job, j->job_ih);
    dds_unregister_instance_ih(c->w_job, j->job_ih);
    j->job_ih = 0;
  }
  ys_diag_clear(&d);
  rc = ys_table_write_netcdf(&j->table, j->output, &d);
  if (rc == YS_OK && j->csv[0] != '\0')
    rc = ys_table_write_csv(&j->table, j->csv, &d);
  if (rc != YS_OK) {
    ERR(c, "job %s: %s", j->job.name,
        d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
    j->state = yawsweep_JOB_FAILED;
    progress_publish(c, j);
    return;
  }
  yawsweep_Table ts;
  rc = ys__table_to_sample(&j->table, &ts);
  if (rc == YS_OK) {
    dds_return_t ret = dds_write(c->w_table, &ts);
    ys__table_sample_free(&ts);
    if (ret < 0)
      ERR(c, "job %s: cannot publish the table: %s", j->job.name, dds_strretcode(ret));
  } else {
    ERR(c, "job %s: cannot publish the table: %s", j->job.name, ys_strerror(rc));
  }
  j->state = yawsweep_JOB_DONE;
  progress_publish(c, j);

  double wall = j->t_done - j->t_start;
  size_t contributors = 0;
  for (size_t i = 0; i < c->n_workers; i++)
    contributors += c->workers[i].items > 0;
  bar_clear(c);
  LOG(c, 1,
      "job %s done: %" PRIu64 " points (%" PRIu64 " failed) in %.2f s, %.1f points/s; "
      "compute %.2f s on %zu worker%s (%.1f%% of their wall time); %" PRIu64 " duplicate, %" PRIu64
      " rejected; table %s",
      j->job.name, j->points_done, j->points_failed, wall,
      wall > 0 ? (double)j->points_done / wall : 0.0, j->compute, contributors,
      contributors == 1 ? "" : "s",
      wall > 0 && contributors ? 100.0 * j->compute / (wall * (double)contributors) : 0.0,
      j->duplicate, j->rejected, j->output);
}

static int all_finished(const coord *c)
{
  for (size_t i = 0; i < c->n_jobs; i++)
    if (c->jobs[i].state == yawsweep_JOB_RUNNING)
      return 0;
  return 1;
}

static void cancel_jobs(coord *c)
{
  for (size_t i = 0; i < c->n_jobs; i++) {
    cjob *j = &c->jobs[i];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    for (uint32_t k = 0; k < j->n_items; k++)
      assignment_withdraw(c, &j->items[k]);
    if (j->job_ih != 0) {
      dds_dispose_ih(c->w_job, j->job_ih);
      dds_unregister_instance_ih(c->w_job, j->job_ih);
      j->job_ih = 0;
    }
    j->t_done = ys__now();
    j->state = yawsweep_JOB_CANCELLED;
    progress_publish(c, j);
  }
}

/* ---- main ---- */

static int open_bus(coord *c)
{
  ys_diag d;
  char name[128], msg[1400];
  snprintf(name, sizeof(name), "yawsweep coordinator %s", c->id);
  ys_diag_clear(&d);
  int rc = ys__bus_open(&c->bus, &c->o->dds, name, &d);
  if (rc != YS_OK) {
    ERR(c, "%s", ys_diag_format(&d, msg, sizeof(msg)));
    return rc;
  }
  c->w_job = ys__writer(&c->bus, YS__T_JOB);
  c->w_assign = ys__writer(&c->bus, YS__T_ASSIGN);
  c->w_progress = ys__writer(&c->bus, YS__T_PROGRESS);
  c->w_table = ys__writer(&c->bus, YS__T_TABLE);
  c->r_status = ys__reader(&c->bus, YS__T_STATUS, 0);
  c->r_result = ys__reader(&c->bus, YS__T_RESULT, 0);
  c->ws = dds_create_waitset(c->bus.participant);
  c->guard = dds_create_guardcondition(c->bus.participant);
  dds_entity_t e[] = {c->w_job,    c->w_assign, c->w_progress, c->w_table,
                      c->r_status, c->r_result, c->ws,         c->guard};
  for (size_t i = 0; i < sizeof(e) / sizeof(e[0]); i++)
    if (e[i] < 0) {
      ERR(c, "creating DDS entities: %s", dds_strretcode(e[i]));
      return YS_ERR_DDS;
    }
  c->rc_status = dds_create_readcondition(c->r_status, DDS_ANY_STATE);
  c->rc_result = dds_create_readcondition(c->r_result, DDS_ANY_STATE);
  if (c->rc_status < 0 || c->rc_result < 0 ||
      dds_waitset_attach(c->ws, c->rc_status, c->rc_status) < 0 ||
      dds_waitset_attach(c->ws, c->rc_result, c->rc_result) < 0 ||
      dds_waitset_attach(c->ws, c->guard, c->guard) < 0) {
    ERR(c, "creating the waitset");
    return YS_ERR_DDS;
  }
  return YS_OK;
}

int ys__coordinator_main(const ys__coord_opts *o)
{
  coord c;
  int rc, exit_code = 1;

  memset(&c, 0, sizeof(c));
  c.o = o;
  ys__signals_block();
  if (o->id != NULL) {
    ys__strlcpy(c.id, o->id, sizeof(c.id));
  } else {
    char host[40];
    ys__hostname(host, sizeof(host));
    snprintf(c.id, sizeof(c.id), "%s/%ld", host, (long)getpid());
  }
  c.bar = o->progress > 0 || (o->progress < 0 && isatty(STDERR_FILENO));

  /* Every job is read and checked before anything goes on the bus. */
  c.jobs = calloc(o->n_jobs, sizeof(*c.jobs));
  if (c.jobs == NULL)
    return 1;
  for (size_t i = 0; i < o->n_jobs; i++) {
    if ((rc = job_prepare(&c, &c.jobs[i], o->job_files[i])) != YS_OK) {
      c.n_jobs = i + 1;
      goto out;
    }
    c.n_jobs = i + 1;
    for (size_t k = 0; k < i; k++)
      if (strcmp(c.jobs[k].job.name, c.jobs[i].job.name) == 0) {
        ERR(&c, "two jobs are named %s: job names are their keys on the bus", c.jobs[i].job.name);
        goto out;
      }
  }

  if (open_bus(&c) != YS_OK || ys__signals_start(c.guard) != YS_OK)
    goto out;
  for (size_t i = 0; i < c.n_jobs; i++)
    if (job_publish(&c, &c.jobs[i]) != YS_OK)
      goto out;

  dds_attach_t trig[4];
  while (!ys__stop_requested() && !all_finished(&c)) {
    dds_waitset_wait(c.ws, trig, 4, DDS_SECS(TICK));
    take_status(&c);
    take_results(&c);
    check_timeouts(&c);
    schedule(&c);
    double now = ys__now();
    for (size_t i = 0; i < c.n_jobs; i++)
      if (c.jobs[i].state == yawsweep_JOB_RUNNING && now - c.jobs[i].t_progress >= PROGRESS_DT)
        progress_publish(&c, &c.jobs[i]);
    bar_draw(&c, now);
  }
  bar_clear(&c);

  int failed = 0;
  for (size_t i = 0; i < c.n_jobs; i++)
    failed += c.jobs[i].state != yawsweep_JOB_DONE;
  if (ys__stop_requested() && !all_finished(&c)) {
    LOG(&c, 1, "interrupted: cancelling %d unfinished job%s", failed, failed == 1 ? "" : "s");
    cancel_jobs(&c);
  }
  for (size_t i = 0; i < c.n_workers && ys__verbosity >= 1; i++)
    if (c.workers[i].items > 0)
      LOG(&c, 1, "  worker %s: %" PRIu64 " items, %" PRIu64 " points, compute %.2f s",
          c.workers[i].id, c.workers[i].items, c.workers[i].points, c.workers[i].compute);

  if (o->serve && failed == 0) {
    LOG(&c, 1, "serving %zu table%s until stopped", c.n_jobs, c.n_jobs == 1 ? "" : "s");
    while (!ys__stop_requested()) {
      dds_attach_t t1[4];
      dds_waitset_wait(c.ws, t1, 4, DDS_SECS(1));
      take_status(&c);
      take_results(&c);
    }
  }
  /* Let matched readers (a listening controller, `yawsweep run`'s view of
   * progress) have the last samples before the writers go. */
  dds_wait_for_acks(c.w_table, DDS_SECS(10));
  dds_wait_for_acks(c.w_progress, DDS_SECS(2));
  exit_code = failed == 0 ? 0 : 1;

out:
  ys__signals_stop();
  ys__bus_close(&c.bus);
  for (size_t i = 0; i < c.n_jobs; i++)
    job_free(&c.jobs[i]);
  free(c.jobs);
  free(c.workers);
  return exit_code;
}
