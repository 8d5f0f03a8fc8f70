/* dispatch.c: handing items to workers, with flow control. An item is a
 * run of whole pairs, or a run of one pair's yaws (with the pair's aligned
 * reference when the coordinator has it, ys__bus.h's ys__cut). A worker
 * advertises its capacity (compute threads); it gets at most capacity +
 * prefetch items in flight, so that it always has the next item at hand
 * while computing one, and no worker idles while items remain; jobs and
 * workers take turns. An item goes back to the queue when its worker is
 * lost, refuses it or keeps it past the item timeout (that worker then gets
 * nothing new until it answers). */
#include <string.h>

#include "ys__coord.h"

#define ITEM_TIMEOUT_MIN    60.0 /* the automatic item timeout is at least this, */
#define ITEM_TIMEOUT_FACTOR 10.0 /* and this many times the slowest turnaround seen */
#define SCAN_DT             0.25 /* s between item-timeout scans */

/* The key of item k's Assignment instance (worker, job, item), so that it
 * is disposed and unregistered by key: Cyclone 0.10 finds an instance
 * handle's key by scanning every instance of the process
 * (ddsi_tkmap_find_by_id), so a *_ih call costs time in proportion to the
 * results and assignments the coordinator holds, and a job's withdrawals
 * grew with the square of its items (docs/performance.md, "A coordinator
 * for a thousand cores"). 0: the slot holds another worker now (then the
 * handle is used). */
static int assign_key(const ys__coord *c, const ys__cjob *j, const ys__citem *it,
                      yawsweep_Assignment *key)
{
  if (it->ih_worker < 0 || (size_t)it->ih_worker >= c->n_workers)
    return 0;
  const ys__cworker *w = &c->workers[it->ih_worker];
  if (w->gen != it->ih_gen)
    return 0;
  memset(key, 0, sizeof(*key));
  ys__strlcpy(key->worker_id, w->id, sizeof(key->worker_id));
  ys__strlcpy(key->job_id, j->job.name, sizeof(key->job_id));
  key->item = (uint32_t)(it - j->items);
  return 1;
}

void ys__dispatch_unregister(ys__coord *c, const ys__cjob *j, ys__citem *it, int dispose)
{
  if (it->ih == 0)
    return;
  yawsweep_Assignment key;
  if (assign_key(c, j, it, &key)) {
    if (dispose)
      dds_dispose(c->w_assign, &key);
    dds_unregister_instance(c->w_assign, &key);
  } else {
    if (dispose)
      dds_dispose_ih(c->w_assign, it->ih);
    dds_unregister_instance_ih(c->w_assign, it->ih);
  }
  it->ih = 0;
}

void ys__dispatch_withdraw(ys__coord *c, const ys__cjob *j, ys__citem *it)
{
  /* Dispose, then unregister: the worker learns the item is settled, and
   * the writer's transient-local history forgets the instance. */
  ys__dispatch_unregister(c, j, it, 1);
}

void ys__dispatch_requeue(ys__coord *c, ys__cjob *j, uint32_t k)
{
  ys__citem *it = &j->items[k];
  if (it->state != YS__ITEM_ASSIGNED)
    return;
  if (it->worker >= 0 && c->workers[it->worker].in_flight > 0)
    c->workers[it->worker].in_flight--;
  ys__dispatch_withdraw(c, j, it);
  it->state = YS__ITEM_PENDING;
  it->worker = -1;
  j->in_flight--;
  j->reassigned++;
  j->retry[j->n_retry++] = k;
}

unsigned ys__dispatch_requeue_worker(ys__coord *c, ys__cworker *w)
{
  int32_t slot = (int32_t)(w - c->workers);
  unsigned requeued = 0;
  for (size_t jj = 0; jj < c->n_jobs; jj++) {
    ys__cjob *j = &c->jobs[jj];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    for (uint32_t k = 0; k < j->n_items && w->in_flight > 0; k++)
      if (j->items[k].state == YS__ITEM_ASSIGNED && j->items[k].worker == slot) {
        ys__dispatch_requeue(c, j, k);
        requeued++;
      }
  }
  w->in_flight = 0;
  return requeued;
}

static double item_timeout(const ys__coord *c, const ys__cjob *j)
{
  if (c->o->item_timeout > 0)
    return c->o->item_timeout;
  double t = ITEM_TIMEOUT_FACTOR * j->slowest;
  return t > ITEM_TIMEOUT_MIN ? t : ITEM_TIMEOUT_MIN;
}

void ys__dispatch_check_items(ys__coord *c)
{
  double now = ys__now();
  if (now - c->t_scan < SCAN_DT)
    return;
  c->t_scan = now;
  /* An item that stays too long with one worker: that worker may be alive
   * but stuck (a hung compute thread), or not a worker at all. */
  for (size_t jj = 0; jj < c->n_jobs; jj++) {
    ys__cjob *j = &c->jobs[jj];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    double limit = item_timeout(c, j);
    for (uint32_t k = 0; k < j->n_items; k++) {
      ys__citem *it = &j->items[k];
      if (it->state != YS__ITEM_ASSIGNED || now - it->t_assigned <= limit)
        continue;
      ys__cworker *w = it->worker >= 0 ? &c->workers[it->worker] : NULL;
      if (w != NULL) {
        w->timeouts++;
        if (!w->suspended)
          YS__LOG(c, 1,
                  "worker %s: item %u of %s without a result for %.1f s (item timeout); "
                  "reassigning, and no new items for that worker until it answers",
                  w->id, (unsigned)k, j->job.name, now - it->t_assigned);
        w->suspended = 1;
        w->t_suspended = now;
      }
      j->timed_out++;
      ys__dispatch_requeue(c, j, k);
    }
  }
}

static int job_next_item(ys__cjob *j, uint32_t *k)
{
  while (j->n_retry > 0) {
    uint32_t r = j->retry[--j->n_retry];
    if (j->items[r].state == YS__ITEM_PENDING) {
      *k = r;
      return 1;
    }
  }
  while (j->next_fresh < j->n_items) {
    uint32_t r = j->next_fresh++;
    if (j->items[r].state == YS__ITEM_PENDING) {
      *k = r;
      return 1;
    }
  }
  return 0;
}

static int assign(ys__coord *c, ys__cjob *j, uint32_t k, int32_t slot)
{
  ys__cworker *w = &c->workers[slot];
  ys__citem *it = &j->items[k];
  yawsweep_Assignment a;
  memset(&a, 0, sizeof(a));
  ys__strlcpy(a.worker_id, w->id, sizeof(a.worker_id));
  ys__strlcpy(a.job_id, j->job.name, sizeof(a.job_id));
  a.item = k;
  a.job_hash = j->hash;
  ys__strlcpy(a.coordinator_id, c->id, sizeof(a.coordinator_id));
  a.seq = ++c->seq;
  const ys__range r = ys__cut_item(&j->cut, k);
  a.pair_begin = r.pair_begin;
  a.pair_end = r.pair_end;
  a.yaw_begin = r.yaw_begin;
  a.yaw_end = r.yaw_end;
  /* A yaw run gets its pair's reference when an earlier run of the pair
   * brought it (or the journal held it): the worker does not solve it again. */
  yawsweep_Cell ref;
  const int ref_sent = j->cut.yaws_per_item > 0 && ys__jobs_ref(j, r.pair_begin, &ref);
  if (ref_sent) {
    a.reference._buffer = &ref;
    a.reference._length = a.reference._maximum = 1;
    a.reference._release = false;
  }

  dds_instance_handle_t ih = 0;
  dds_return_t ret = dds_register_instance(c->w_assign, &ih, &a);
  if (ret >= 0)
    ret = dds_write(c->w_assign, &a);
  if (ret < 0) {
    YS__ERR(c, "assigning %s item %u to %s: %s", j->job.name, (unsigned)k, w->id,
            dds_strretcode(ret));
    j->retry[j->n_retry++] = k;
    return YS_ERR_DDS;
  }
  it->state = YS__ITEM_ASSIGNED;
  it->worker = slot;
  it->ih = ih;
  it->ih_worker = slot;
  it->ih_gen = w->gen;
  it->seq = a.seq;
  it->t_assigned = ys__now();
  /* The job's clock starts with its first assignment, not its publication:
   * time spent waiting for the first worker is not computing time, and
   * would only lower points/s. */
  if (!j->clock_started) {
    YS__LOG(c, 2, "job %s: first assignment %.3f s after publication, %u compute threads reachable",
            j->job.name, it->t_assigned - j->t_start, (unsigned)ys__workers_reachable_slots(c));
    j->clock_started = 1;
    j->t_start = it->t_assigned;
    j->cpu_start = ys__cpu_seconds();
    ys__rate_start(&j->rate, it->t_assigned);
    ys__rate_start(&c->rate, it->t_assigned);
  }
  it->att[it->n_att % YS__N_ATTEMPTS].worker = slot;
  it->att[it->n_att % YS__N_ATTEMPTS].seq = a.seq;
  it->att[it->n_att % YS__N_ATTEMPTS].ref_sent = (uint8_t)ref_sent;
  if (it->n_att < UINT8_MAX)
    it->n_att++;
  w->in_flight++;
  j->in_flight++;
  if (j->n_retry == 0 && j->next_fresh == j->n_items)
    j->t_drained = it->t_assigned; /* from now on a worker that runs dry idles */
  return YS_OK;
}

/* With --expect-workers N, a job's first assignment waits until the
 * workers whose readers of the job and of its assignments this
 * coordinator's writers have matched bring N compute threads (a worker whose
 * participant is unknown counts at once), or --start-wait s after the job
 * first had a ready worker: every expected worker then starts with the job
 * (a worker's Job reader can match a few tens of ms after its status
 * reached us, and its first item would wait there for the job while the
 * others compute), and the job's clock does not run while DDS discovery
 * ends. A matter of timing only: a worker's reachability is what discovery
 * says, not a check of who it is. */
static int start_ok(ys__coord *c, ys__cjob *j, double now)
{
  if (j->clock_started || c->o->expect_workers == 0)
    return 1;
  if (j->t_gate == 0)
    j->t_gate = now; /* the first ready worker asks for the job's first item */
  const uint32_t slots = ys__workers_reachable_slots(c);
  if (slots >= c->o->expect_workers)
    return 1;
  if (now - j->t_gate < c->o->start_wait)
    return 0;
  if (!j->start_logged) {
    j->start_logged = 1;
    YS__LOG(c, 1, "job %s: starting with %u of the %u compute threads expected (waited %.1f s)",
            j->job.name, (unsigned)slots, (unsigned)c->o->expect_workers, now - j->t_gate);
  }
  return 1;
}

/* A suspended worker that holds nothing gets items again one item timeout
 * after it was suspended: it may have lost an assignment rather than hung
 * (a restarted coordinator's assignment that reached it before the job's
 * new cut did), and when every worker is suspended nothing else would ever
 * compute the items left. */
static void end_suspensions(ys__coord *c, double now)
{
  double limit = 0;
  for (size_t jj = 0; jj < c->n_jobs; jj++)
    if (c->jobs[jj].state == yawsweep_JOB_RUNNING && item_timeout(c, &c->jobs[jj]) > limit)
      limit = item_timeout(c, &c->jobs[jj]);
  for (size_t i = 0; i < c->n_workers; i++) {
    ys__cworker *w = &c->workers[i];
    if (w->used && w->alive && w->suspended && w->in_flight == 0 && now - w->t_suspended > limit) {
      YS__LOG(c, 1, "worker %s: suspended for %.1f s with nothing in flight; giving it items again",
              w->id, now - w->t_suspended);
      w->suspended = 0;
    }
  }
}

void ys__dispatch_schedule(ys__coord *c)
{
  if (c->n_workers == 0 || c->n_jobs == 0)
    return;
  double now = ys__now();
  end_suspensions(c, now);
  for (int progress = 1; progress;) {
    progress = 0;
    for (size_t n = 0; n < c->n_workers; n++) {
      size_t i = (c->rr_worker + n) % c->n_workers;
      ys__cworker *w = &c->workers[i];
      if (!w->used || !w->alive || !w->ready || w->suspended ||
          w->in_flight >= w->capacity + c->o->prefetch)
        continue;
      /* Round-robin over the jobs that still have items to hand out. */
      int found = 0;
      for (size_t m = 0; m < c->n_jobs && !found; m++) {
        size_t ji = (c->rr_job + m) % c->n_jobs;
        ys__cjob *j = &c->jobs[ji];
        uint32_t k;
        if (j->state != yawsweep_JOB_RUNNING || j->follow || ys__follow_hold(c, j, now) ||
            w->refuse_until[ji] > now || !start_ok(c, j, now) || !job_next_item(j, &k))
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
