/* worker.c: `yawsweep worker`: learns jobs (with the full turbine) and its
 * assignments from the bus, computes each assigned item (whole pairs, each a
 * (shear, veer) at one wind speed, or a run of one pair's yaws) with libcore (ys_sweep_yaws) on its
 * compute threads, publishes results and a heartbeat, serves every job it
 * sees, and leaves cleanly on SIGTERM.
 *
 * A yaw run needs its pair's aligned reference: the assignment brings it
 * when the coordinator has it (an earlier run of the pair was answered);
 * otherwise the worker solves it and keeps it for its next run of that pair
 * (per job and pair, for as long as it knows the job), so a reference is
 * solved at most once per worker and pair, and in practice once per pair.
 *
 * A result stays in the Result writer's transient-local history until its
 * job ends (the Job instance is disposed, or its coordinator is gone), so a
 * coordinator whose reader matched late still gets it; then the worker
 * unregisters its results of that job and the history forgets them. Not
 * earlier, at the acknowledgement (the disposed assignment): a reader of
 * another vendor with KEEP_LAST 1 history keeps an unregistration as the last
 * sample of an instance, and would lose a result it had not read yet. (A
 * restarted coordinator receives the results too, but rejects them: they
 * answer assignments of the dead coordinator. Only the journal carries
 * results over a coordinator restart.) The main thread does all DDS
 * reading and the heartbeat; compute threads only compute and write results,
 * so a long item never delays the heartbeat (the compute threads are
 * compute.c). */
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "yawsweep/rotor.h"
#include "yawsweep/sweep.h"
#include "ys__participant.h"
#include "ys__worker.h"

#include "ys__worker_state.h"

/* ---- jobs ---- */

static void wjob_free(wjob *j)
{
  if (j == NULL)
    return;
  ys_rotor_destroy(j->rotor);
  ys_job_free(&j->job);
  free(j->ref_known);
  free(j->ref);
  free(j);
}

static wjob *job_find(worker *w, const char *id)
{
  for (wjob *j = w->jobs; j != NULL; j = j->next)
    if (!j->gone && strcmp(j->id, id) == 0)
      return j;
  return NULL;
}

/* Removes jobs that are gone and no longer computed. Call with the lock held. */
void ys__w_jobs_reap(worker *w)
{
  for (wjob **pj = &w->jobs; *pj != NULL;) {
    wjob *j = *pj;
    if (j->gone && j->refs == 0) {
      *pj = j->next;
      wjob_free(j);
    } else {
      pj = &j->next;
    }
  }
}

void ys__w_item_unlink_free(worker *w, witem *it)
{
  for (witem **p = &w->items; *p != NULL; p = &(*p)->next)
    if (*p == it) {
      *p = it->next;
      break;
    }
  free(it);
}

/* An assignment must describe one of the job's items exactly as the job
 * cuts the grid: anything else (a broken or hostile publisher) would have
 * the worker compute outside the grid or allocate without bound. */
static int assignment_fits(const wjob *j, const witem *it)
{
  if (it->item >= j->cut.n_items)
    return 0;
  const ys__range r = ys__cut_item(&j->cut, it->item);
  return it->pair_begin == r.pair_begin && it->pair_end == r.pair_end &&
         it->yaw_begin == r.yaw_begin && it->yaw_end == r.yaw_end;
}

/* Within the job's grid and of a bounded size, whatever the cut: an
 * assignment a coordinator could have made. One that does not fit the cut
 * the worker knows may come from a coordinator that took the job over and
 * cut it otherwise, ahead of its Job sample: it waits for that sample. */
#define MAX_ITEM_CELLS (4u * 1024 * 1024) /* the coordinator's limit (jobs.c) */
static int assignment_plausible(const wjob *j, const witem *it)
{
  return it->pair_begin < it->pair_end && it->pair_end <= j->cut.n_pairs &&
         it->yaw_begin < it->yaw_end && it->yaw_end <= j->cut.n_yaw &&
         (uint64_t)(it->pair_end - it->pair_begin) * (it->yaw_end - it->yaw_begin) *
                 j->cut.n_gain <=
             MAX_ITEM_CELLS;
}

int ys__worker_assignment_verdict(const ys__cut *cut, const yawsweep_Assignment *a, int *ref_ok)
{
  wjob j;
  witem it;
  memset(&j, 0, sizeof(j));
  memset(&it, 0, sizeof(it));
  j.cut = *cut;
  it.item = a->item;
  it.pair_begin = a->pair_begin;
  it.pair_end = a->pair_end;
  it.yaw_begin = a->yaw_begin;
  it.yaw_end = a->yaw_end;
  if (ref_ok != NULL)
    *ref_ok = a->reference._length == 1 && ys__cell_sample_ok(&a->reference._buffer[0], 1);
  if (assignment_fits(&j, &it))
    return 2;
  return assignment_plausible(&j, &it) ? 1 : 0;
}

void ys__w_result_unregister(worker *w, witem *it)
{
  if (it->result_ih == 0)
    return;
  /* By key, not by handle: Cyclone 0.10 finds a handle's key by scanning
   * every instance of the process, and a worker unregisters all its
   * results of a job at once when the job ends. */
  yawsweep_Result key;
  memset(&key, 0, sizeof(key));
  ys__strlcpy(key.job_id, it->job_id, sizeof(key.job_id));
  key.item = it->item;
  dds_unregister_instance(w->w_result, &key);
  it->result_ih = 0;
}

/* Logs a misfit (at most one line per 10 s per thread, with the count so
 * far) and forgets the item; `linked`: it is in w->items. Lock held. */
void ys__w_assignment_drop(worker *w, witem *it, int linked)
{
  ys__w_result_unregister(w, it);
  static _Thread_local double t_log = -1e9;
  static _Thread_local unsigned long n;
  n++;
  if (ys__now() - t_log > 10.0) {
    ys__log(1, WHO,
            "ignoring an assignment that does not fit job %s (item %u, pairs %u..%u, yaws "
            "%u..%u); %lu so far",
            it->job_id, (unsigned)it->item, (unsigned)it->pair_begin, (unsigned)it->pair_end,
            (unsigned)it->yaw_begin, (unsigned)it->yaw_end, n);
    t_log = ys__now();
  }
  if (linked)
    ys__w_item_unlink_free(w, it);
  else
    free(it);
}

/* A job instance went away (finished, cancelled or its coordinator died):
 * drop its waiting items and release its results. Lock held. */
static void job_gone(worker *w, wjob *j)
{
  j->gone = 1;
  for (witem *it = w->items, *next; it != NULL; it = next) {
    next = it->next;
    if (it->job != j)
      continue;
    if (it->state == WI_RUNNING) {
      it->withdrawn = 1;
      continue;
    }
    if (it->state == WI_PUBLISHED || it->state == WI_SETTLED)
      ys__w_result_unregister(w, it);
    ys__w_item_unlink_free(w, it);
  }
  ys__w_jobs_reap(w);
}

/* Answers an assignment with "cannot do it" (status < 0, no values): the
 * coordinator gives the item to another worker instead of waiting. The item
 * stays as published until the coordinator disposes the assignment. Lock
 * held. */
void ys__w_result_init(const worker *w, const witem *it, uint64_t seq, int32_t status,
                       yawsweep_Result *r)
{
  memset(r, 0, sizeof(*r));
  ys__strlcpy(r->job_id, it->job_id, sizeof(r->job_id));
  r->item = it->item;
  r->job_hash = it->job_hash;
  ys__strlcpy(r->worker_id, w->id, sizeof(r->worker_id));
  r->seq = seq;
  r->pair_begin = it->pair_begin;
  r->pair_end = it->pair_end;
  r->yaw_begin = it->yaw_begin;
  r->yaw_end = it->yaw_end;
  r->status = status;
}

static void item_refuse(worker *w, witem *it, int status)
{
  yawsweep_Result r;
  /* The caller holds w->lock (which guards it->seq): the item may have been
   * assigned to us again meanwhile, and this answers the latest assignment. */
  ys__w_result_init(w, it, it->seq, status, &r);
  dds_instance_handle_t ih = 0;
  dds_return_t ret = dds_register_instance(w->w_result, &ih, &r);
  if (ret >= 0)
    ret = dds_write(w->w_result, &r);
  if (ret < 0) {
    ys__err(WHO, "refusing item %u of %s: %s", (unsigned)it->item, it->job_id, dds_strretcode(ret));
    ys__w_item_unlink_free(w, it);
    return;
  }
  it->state = WI_PUBLISHED;
  it->result_ih = ih;
}

static int job_refused(const worker *w, const char *id, uint64_t hash)
{
  for (unsigned i = 0; i < w->n_refused && i < 16; i++)
    if (w->refused[i].hash == hash && strcmp(w->refused[i].id, id) == 0)
      return w->refused[i].status;
  return 0;
}

static void job_received(worker *w, const yawsweep_Job *s)
{
  wjob *old = job_find(w, s->job_id);
  /* Already known, unless a coordinator that took over the job (a restart,
   * a standby) cut it otherwise: then the new cut replaces the old. */
  if (old != NULL && old->hash == s->job_hash && old->cut.n_items == s->n_items &&
      old->cut.pairs_per_item == s->pairs_per_item && old->cut.yaws_per_item == s->yaws_per_item)
    return;
  wjob *j = calloc(1, sizeof(*j));
  if (j == NULL) {
    ys__err(WHO, "job %s: out of memory", s->job_id);
    return;
  }
  ys_diag d;
  char msg[1400];
  ys_diag_clear(&d);
  int rc = ys__job_from_sample(s, &j->job, &j->cut, &d);
  if (rc == YS_OK)
    rc = ys_rotor_create(&j->job.turbine, j->job.model.n_radial, j->job.model.n_azimuth, &j->rotor);
  if (rc == YS_OK && j->cut.yaws_per_item > 0) {
    j->ref_known = calloc(j->cut.n_pairs, 1);
    j->ref = calloc(j->cut.n_pairs, sizeof(*j->ref));
    if (j->ref_known == NULL || j->ref == NULL)
      rc = ys_diag_set(&d, YS_ERR_NOMEM, "<job>", 0, "", "out of memory for its references");
  }
  if (rc != YS_OK) {
    ys__err(WHO, "refusing job %s from %s: %s", s->job_id, s->coordinator_id,
            d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
    wjob_free(j);
    pthread_mutex_lock(&w->lock);
    unsigned k = w->n_refused++ % 16;
    ys__strlcpy(w->refused[k].id, s->job_id, sizeof(w->refused[k].id));
    w->refused[k].hash = s->job_hash;
    w->refused[k].status = rc;
    for (witem *it = w->items, *next; it != NULL; it = next) {
      next = it->next;
      if (it->state == WI_PENDING_JOB && it->job_hash == s->job_hash &&
          strcmp(it->job_id, s->job_id) == 0)
        item_refuse(w, it, rc);
    }
    pthread_mutex_unlock(&w->lock);
    return;
  }
  ys__strlcpy(j->id, s->job_id, sizeof(j->id));
  j->hash = s->job_hash;
  pthread_mutex_lock(&w->lock);
  if (old != NULL)
    job_gone(w, old); /* same id, other content or cut: the new one replaces it */
  j->next = w->jobs;
  w->jobs = j;
  /* Assignments that arrived before their job can run now. */
  int woke = 0;
  for (witem *it = w->items, *next; it != NULL; it = next) {
    next = it->next;
    if (it->state == WI_PENDING_JOB && strcmp(it->job_id, j->id) == 0 && it->job_hash == j->hash) {
      if (!assignment_fits(j, it)) {
        ys__w_assignment_drop(w, it, 1);
        continue;
      }
      it->job = j;
      it->state = WI_QUEUED;
      woke = 1;
    }
  }
  if (woke)
    pthread_cond_broadcast(&w->cond);
  pthread_mutex_unlock(&w->lock);
  ys__log(1, WHO, "job %s from %s: %zu x %zu x %zu x %zu x %zu points in %u items, turbine %s",
          j->id, s->coordinator_id, j->job.shear.n, j->job.veer.n, j->job.wind_speed.n,
          j->job.yaw.n, j->job.gain.n, (unsigned)j->cut.n_items, j->job.turbine.name);
}

/* One Job sample: a running job to take on, or one that ended. */
static int job_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  worker *w = arg;
  const yawsweep_Job *s = sample;
  if (si->valid_data && si->instance_state == DDS_ALIVE_INSTANCE_STATE &&
      s->state == yawsweep_JOB_RUNNING) {
    job_received(w, s);
  } else if (si->instance_state != DDS_ALIVE_INSTANCE_STATE ||
             (si->valid_data && s->state != yawsweep_JOB_RUNNING)) {
    pthread_mutex_lock(&w->lock);
    wjob *j = job_find(w, s->job_id);
    if (j != NULL) {
      ys__log(2, WHO, "job %s ended", j->id);
      job_gone(w, j);
    }
    pthread_mutex_unlock(&w->lock);
  }
  return 0;
}

static void take_jobs(worker *w)
{
  const int32_t n = ys__take_each(w->r_job, TAKE_BATCH, job_taken, w);
  if (n < 0)
    ys__err(WHO, "reading jobs: %s", dds_strretcode(n));
}

/* ---- assignments ---- */

static witem *item_find(worker *w, const char *job_id, uint32_t item)
{
  for (witem *it = w->items; it != NULL; it = it->next)
    if (it->item == item && strcmp(it->job_id, job_id) == 0)
      return it;
  return NULL;
}

/* The reference an assignment brings, when it is a usable one. Lock held. */
static void take_reference(witem *it, const yawsweep_Assignment *a)
{
  if (a->reference._length == 1 && ys__cell_sample_ok(&a->reference._buffer[0], 1)) {
    it->ref = a->reference._buffer[0];
    it->have_ref = 1;
  }
}

/* Puts an item with the job it fits (queued), or has it wait for the Job
 * sample whose cut it fits; 0: it fits no cut of the job (drop it). Lock
 * held. */
int ys__w_item_place(worker *w, witem *it)
{
  wjob *j = job_find(w, it->job_id);
  if (j != NULL && j->hash == it->job_hash) {
    if (assignment_fits(j, it)) {
      it->job = j;
      it->state = WI_QUEUED;
      return 1;
    }
    if (!assignment_plausible(j, it))
      return 0;
  }
  it->job = NULL;
  it->state = WI_PENDING_JOB; /* the Job sample (with that cut) has not arrived yet */
  return 1;
}

static int same_range(const witem *it, const yawsweep_Assignment *a)
{
  return it->pair_begin == a->pair_begin && it->pair_end == a->pair_end &&
         it->yaw_begin == a->yaw_begin && it->yaw_end == a->yaw_end;
}

static void assignment_received(worker *w, const yawsweep_Assignment *a)
{
  witem *it = item_find(w, a->job_id, a->item);
  if (it != NULL && !same_range(it, a)) {
    /* The same item number under another cut of the job: another piece of
     * work (the result instance, keyed by job and item, stays). */
    if (it->state == WI_RUNNING) {
      it->rerun = 1;
      it->again.pair_begin = a->pair_begin;
      it->again.pair_end = a->pair_end;
      it->again.yaw_begin = a->yaw_begin;
      it->again.yaw_end = a->yaw_end;
      it->again.seq = a->seq;
      it->again.have_ref =
          a->reference._length == 1 && ys__cell_sample_ok(&a->reference._buffer[0], 1);
      if (it->again.have_ref)
        it->again.ref = a->reference._buffer[0];
      return;
    }
    it->pair_begin = a->pair_begin;
    it->pair_end = a->pair_end;
    it->yaw_begin = a->yaw_begin;
    it->yaw_end = a->yaw_end;
    it->have_ref = 0;
    it->withdrawn = 0;
    it->t_received = ys__now();
    if (!ys__w_item_place(w, it)) {
      ys__w_assignment_drop(w, it, 1);
      return;
    }
  }
  if (it != NULL) {
    if (it->state != WI_RUNNING) {
      /* Only the latest assignment's reference counts: one that came with
       * an earlier assignment of the item is forgotten. */
      it->have_ref = 0;
      take_reference(it, a);
    }
    if (it->state == WI_PUBLISHED || it->state == WI_SETTLED) {
      /* Assigned again after we answered: the coordinator did not get (or
       * lost) our answer. Answer again, with the new sequence number: the
       * new sample replaces the old one in the same instance. */
      it->state = it->job != NULL ? WI_QUEUED : WI_PENDING_JOB;
    }
    it->seq = a->seq;
    it->withdrawn = 0;
    int refused = it->state == WI_PENDING_JOB ? job_refused(w, a->job_id, a->job_hash) : 0;
    if (refused != 0)
      item_refuse(w, it, refused);
    pthread_cond_broadcast(&w->cond);
    return;
  }
  it = calloc(1, sizeof(*it));
  if (it == NULL) {
    ys__err(WHO, "out of memory queueing an item");
    return;
  }
  ys__strlcpy(it->job_id, a->job_id, sizeof(it->job_id));
  it->job_hash = a->job_hash;
  it->item = a->item;
  it->pair_begin = a->pair_begin;
  it->pair_end = a->pair_end;
  it->yaw_begin = a->yaw_begin;
  it->yaw_end = a->yaw_end;
  take_reference(it, a);
  it->seq = a->seq;
  it->t_received = ys__now();
  if (!ys__w_item_place(w, it)) {
    ys__w_assignment_drop(w, it, 0);
    return;
  }
  /* FIFO: append. */
  witem **p = &w->items;
  while (*p != NULL)
    p = &(*p)->next;
  *p = it;
  int refused = it->state == WI_PENDING_JOB ? job_refused(w, a->job_id, a->job_hash) : 0;
  if (refused != 0)
    item_refuse(w, it, refused);
  pthread_cond_broadcast(&w->cond);
}

/* The coordinator disposed an assignment: it accepted the result, or gave
 * the item to someone else. */
static void assignment_settled(worker *w, const yawsweep_Assignment *key)
{
  witem *it = item_find(w, key->job_id, key->item);
  if (it == NULL)
    return;
  if (it->state == WI_RUNNING) {
    it->withdrawn = 1;
    return;
  }
  if ((it->state == WI_PUBLISHED || it->state == WI_SETTLED) && it->result_ih != 0) {
    it->state = WI_SETTLED; /* unregistered when the job ends */
    return;
  }
  ys__w_item_unlink_free(w, it);
}

/* One Assignment sample (w->lock held): new work, or work settled. */
static int assignment_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  worker *w = arg;
  const yawsweep_Assignment *a = sample;
  if (strcmp(a->worker_id, w->id) != 0)
    return 0; /* the topic filter should have kept it out */
  if (si->valid_data && si->instance_state == DDS_ALIVE_INSTANCE_STATE) {
    if (w->o->embed != NULL && si->source_timestamp > 0)
      ys__wembed_add(w->o->embed, &w->o->embed->delivery,
                     1e-9 * (double)(dds_time() - si->source_timestamp));
    if (!w->stopping)
      assignment_received(w, a);
  } else if (si->instance_state != DDS_ALIVE_INSTANCE_STATE) {
    /* DISPOSED: the coordinator accepted the result or gave the item to
     * someone else. NO_WRITERS: the coordinator is gone; a successor on
     * the same job assigns afresh (with new sequence numbers, so an
     * answer to the old assignment would be refused), and waiting work
     * of the dead one would only delay the new. */
    assignment_settled(w, a);
  }
  return 0;
}

static void take_assignments(worker *w)
{
  pthread_mutex_lock(&w->lock);
  const int32_t n = ys__take_each(w->r_assign, TAKE_BATCH, assignment_taken, w);
  pthread_mutex_unlock(&w->lock);
  if (n < 0)
    ys__err(WHO, "reading assignments: %s", dds_strretcode(n));
}

static void expire_pending(worker *w)
{
  double now = ys__now();
  pthread_mutex_lock(&w->lock);
  for (witem *it = w->items, *next; it != NULL; it = next) {
    next = it->next;
    if (it->state == WI_PENDING_JOB && now - it->t_received > PENDING_LIMIT) {
      ys__log(1, WHO, "refusing item %u of %s: the job never arrived", (unsigned)it->item,
              it->job_id);
      item_refuse(w, it, YS_ERR_NOT_FOUND);
    }
  }
  pthread_mutex_unlock(&w->lock);
}

/* Only this worker's assignments reach its reader (the filter runs on the
 * receiving side: DDS delivers every sample to every matching reader). */
static bool assignment_filter(const void *sample, void *arg)
{
  const yawsweep_Assignment *a = sample;
  return strcmp(a->worker_id, (const char *)arg) == 0;
}

/* ---- heartbeat ---- */

static void heartbeat(worker *w)
{
  yawsweep_WorkerStatus s;
  memset(&s, 0, sizeof(s));
  ys__strlcpy(s.worker_id, w->id, sizeof(s.worker_id));
  ys__strlcpy(s.host, w->host, sizeof(s.host));
  s.pid = (int32_t)getpid();
  s.protocol = yawsweep_PROTOCOL_VERSION;
  ys__strlcpy(s.version, ys_version(), sizeof(s.version));
  pthread_mutex_lock(&w->lock);
  s.state = w->stopping ? yawsweep_WORKER_STOPPING : yawsweep_WORKER_READY;
  s.capacity = w->n_threads;
  s.load = w->running;
  unsigned queued = 0, jobs = 0;
  for (witem *it = w->items; it != NULL; it = it->next)
    queued += it->state == WI_QUEUED || it->state == WI_PENDING_JOB;
  for (wjob *j = w->jobs; j != NULL; j = j->next)
    jobs += !j->gone;
  s.queued = queued;
  s.jobs = jobs;
  s.heartbeat = ++w->heartbeat;
  s.heartbeat_period = w->o->heartbeat;
  s.items_done = w->items_done;
  s.points_done = w->points_done;
  s.compute_seconds = w->compute;
  pthread_mutex_unlock(&w->lock);
  dds_return_t ret = dds_write(w->w_status, &s);
  if (ret < 0)
    ys__err(WHO, "heartbeat: %s", dds_strretcode(ret));
}

/* ---- main ---- */

static int open_bus(worker *w)
{
  char name[128];
  snprintf(name, sizeof(name), "yawsweep worker %s", w->id);
  int rc = ys__participant_join(&w->bus, &w->o->dds, WHO, name);
  if (rc != YS_OK)
    return rc;
  /* A topic entity of our own for the assignments, carrying the filter. */
  w->t_assign =
      dds_create_topic(w->bus.participant, &yawsweep_Assignment_desc, YS_TOPIC_ASSIGN, NULL, NULL);
  if (w->t_assign > 0) {
    struct dds_topic_filter f;
    f.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    f.f.sample_arg = assignment_filter;
    f.arg = w->id;
    dds_set_topic_filter_extended(w->t_assign, &f);
  }
  w->r_job = ys__reader(&w->bus, YS__T_JOB, 0);
  w->r_assign = ys__reader(&w->bus, YS__T_ASSIGN, w->t_assign);
  w->w_status = ys__status_writer(&w->bus, w->o->liveliness);
  w->w_result = ys__writer(&w->bus, YS__T_RESULT);
  w->ws = dds_create_waitset(w->bus.participant);
  w->guard = dds_create_guardcondition(w->bus.participant);
  dds_entity_t e[] = {w->t_assign, w->r_job, w->r_assign, w->w_status,
                      w->w_result, w->ws,    w->guard};
  for (size_t i = 0; i < sizeof(e) / sizeof(e[0]); i++)
    if (e[i] < 0) {
      ys__err(WHO, "creating DDS entities: %s", dds_strretcode(e[i]));
      return YS_ERR_DDS;
    }
  w->rc_job = dds_create_readcondition(w->r_job, DDS_ANY_STATE);
  w->rc_assign = dds_create_readcondition(w->r_assign, DDS_ANY_STATE);
  if (w->rc_job < 0 || w->rc_assign < 0 || dds_waitset_attach(w->ws, w->rc_job, 0) < 0 ||
      dds_waitset_attach(w->ws, w->rc_assign, 0) < 0 ||
      dds_waitset_attach(w->ws, w->guard, 0) < 0) {
    ys__err(WHO, "creating the waitset");
    return YS_ERR_DDS;
  }
  return YS_OK;
}

/* SIGTERM: take nothing new, say so, let running items finish for up to
 * `drain` seconds, then leave: the disposed status tells the coordinator
 * at once that queued items must go elsewhere. */
static void drain_and_leave(worker *w, double next_beat)
{
  const ys__worker_opts *o = w->o;
  ys__log(1, WHO, "%s stopping (signal %d)", w->id, ys__stop_requested());
  pthread_mutex_lock(&w->lock);
  w->stopping = 1;
  pthread_mutex_unlock(&w->lock);
  heartbeat(w);
  double deadline = ys__now() + o->drain;
  for (;;) {
    pthread_mutex_lock(&w->lock);
    unsigned running = w->running;
    pthread_mutex_unlock(&w->lock);
    double now = ys__now();
    if (running == 0 || now > deadline)
      break;
    if (now >= next_beat) { /* still alive while the last items finish */
      heartbeat(w);
      next_beat = now + o->heartbeat;
    }
    dds_attach_t t1[4];
    dds_waitset_wait(w->ws, t1, 4, DDS_MSECS(50));
    take_jobs(w);
    take_assignments(w);
  }
  dds_wait_for_acks(w->w_result, DDS_SECS(2));
  yawsweep_WorkerStatus key;
  memset(&key, 0, sizeof(key));
  ys__strlcpy(key.worker_id, w->id, sizeof(key.worker_id));
  dds_dispose(w->w_status, &key);
  dds_wait_for_acks(w->w_status, DDS_SECS(1));
}

/* The totals (verbose), and the items and jobs freed. */
static void worker_free_all(worker *w)
{
  pthread_mutex_lock(&w->lock);
  unsigned unacked = 0;
  for (witem *it = w->items; it != NULL; it = it->next)
    unacked += it->state == WI_PUBLISHED;
  ys__log(2, WHO,
          "%s: %" PRIu64
          " items computed, %u results never acknowledged; yaw runs' references: %" PRIu64
          " solved, %" PRIu64 " given with the assignment, %" PRIu64 " kept from an earlier run",
          w->id, w->items_done, unacked, w->refs_solved, w->refs_given, w->refs_kept);
  const ys_sweep_memo_stats *r = &w->reuse;
  ys__log(2, WHO,
          "%s: wind speeds: %llu pairs and %llu points scaled from the canonical solves, %llu "
          "pairs and %llu points solved at their own speed; canonical points %llu solved, %llu "
          "kept for another wind speed",
          w->id, r->pairs_scaled, r->points_scaled, r->pairs_direct, r->points_direct,
          r->points_solved, r->points_kept);
  ys_table_cache_stats cs;
  ys_table_cache_get_stats(&cs);
  char cdir[4096];
  const uint64_t cap = ys_table_cache_budget(cdir, sizeof(cdir));
  ys__log(2, WHO,
          "%s: root tables: %" PRIu64 " chunks built, %" PRIu64
          " read from the host's cache, %" PRIu64 " written to it, %" PRIu64 " rejected, %" PRIu64
          " not written (full), %" PRIu64 " left while another process built them; %" PRIu64
          " files opened, %" PRIu64 " replaced, %" PRIu64 " evicted, %" PRIu64
          " slots without the cache; cache %s (at most %" PRIu64 " MiB)",
          w->id, cs.built, cs.read, cs.written, cs.rejected, cs.full, cs.deferred, cs.files,
          cs.replaced, cs.evicted, cs.refused, cdir[0] ? cdir : "off", cap >> 20);
  for (witem *it = w->items, *next; it != NULL; it = next) {
    next = it->next;
    free(it);
  }
  for (wjob *j = w->jobs, *next; j != NULL; j = next) {
    next = j->next;
    wjob_free(j);
  }
  pthread_mutex_unlock(&w->lock);
}

void ys__wembed_add(ys__wembed *e, ys__wsamples *set, double v)
{
  pthread_mutex_lock(&e->lock);
  if (set->n == set->cap) {
    size_t cap = set->cap ? 2 * set->cap : 1024;
    double *nv = realloc(set->v, cap * sizeof(*nv));
    if (nv != NULL) {
      set->v = nv;
      set->cap = cap;
    }
  }
  if (set->n < set->cap)
    set->v[set->n++] = v;
  pthread_mutex_unlock(&e->lock);
}

int ys__worker_main(const ys__worker_opts *o)
{
  worker w;
  int exit_code = 1;
  ys__wembed *e = o->embed;

  memset(&w, 0, sizeof(w));
  w.o = o;
  if (e == NULL)
    ys__signals_block();
  ys__hostname(w.host, sizeof(w.host));
  if (o->id != NULL) {
    ys__strlcpy(w.id, o->id, sizeof(w.id));
  } else {
    char host[40];
    ys__strlcpy(host, w.host, sizeof(host));
    snprintf(w.id, sizeof(w.id), "%s/%ld", host, (long)getpid());
  }
  w.n_threads = o->threads < 1 ? 1 : o->threads > MAX_THREADS ? MAX_THREADS : o->threads;
  if (e == NULL && !o->no_table_cache) {
    /* the root tables the other workers of the host built */
    char dflt[4096], why[4300];
    const char *dir =
        o->table_cache ? o->table_cache : ys_table_cache_default_dir(dflt, sizeof(dflt));
    if (dir && ys_table_cache_use(dir, o->table_cache_max, why, sizeof(why)) != YS_OK)
      ys__err(WHO, "%s: %s; the root tables are built in this process alone", w.id, why);
  }
  pthread_mutex_init(&w.lock, NULL);
  pthread_cond_init(&w.cond, NULL);
  const int opened = open_bus(&w) == YS_OK && (e != NULL || ys__signals_start(w.guard) == YS_OK);
  if (e != NULL) {
    pthread_mutex_lock(&e->lock);
    e->opened = opened ? 1 : -1;
    e->guard = w.guard;
    pthread_cond_broadcast(&e->cond);
    pthread_mutex_unlock(&e->lock);
  }
  if (!opened)
    goto out;

  w.threads = calloc(w.n_threads, sizeof(*w.threads));
  if (w.threads == NULL)
    goto out;
  unsigned started = 0;
  for (; started < w.n_threads; started++)
    if (pthread_create(&w.threads[started], NULL, ys__w_compute_main, &w) != 0)
      break;
  if (started == 0) {
    ys__err(WHO, "cannot start compute threads");
    goto out;
  }
  w.n_threads = started;
  ys__log(1, WHO, "%s ready: %u compute thread%s, domain %d", w.id, w.n_threads,
          w.n_threads == 1 ? "" : "s", w.bus.domain);

  double next_beat = 0;
  dds_attach_t trig[4];
  while (!ys__stop_requested()) {
    double now = ys__now();
    if (now >= next_beat) {
      heartbeat(&w);
      expire_pending(&w);
      next_beat = now + o->heartbeat;
    }
    dds_waitset_wait(w.ws, trig, 4, DDS_SECS(next_beat - now > 0 ? next_beat - now : 0));
    take_jobs(&w);
    take_assignments(&w);
  }

  drain_and_leave(&w, next_beat);
  exit_code = 0;

out:
  pthread_mutex_lock(&w.lock);
  w.quit = 1;
  unsigned running = w.running;
  pthread_cond_broadcast(&w.cond);
  pthread_mutex_unlock(&w.lock);
  if (w.threads != NULL) {
    /* One of many in a process (the load generator) cannot leave a thread
     * behind on a frame that is gone: it waits for the item (a bounded
     * sleep and computation) instead. */
    if (running == 0 || e != NULL) {
      for (unsigned i = 0; i < w.n_threads; i++)
        pthread_join(w.threads[i], NULL);
    } else {
      /* An item still computing after the drain period: its thread cannot be
       * interrupted inside libcore; the process exits around it. */
      ys__log(1, WHO, "%u item%s still computing; exiting without them", running,
              running == 1 ? "" : "s");
      for (unsigned i = 0; i < w.n_threads; i++)
        pthread_detach(w.threads[i]);
      if (e == NULL)
        ys__signals_stop();
      ys__bus_close(&w.bus);
      return exit_code;
    }
  }
  if (e == NULL)
    ys__signals_stop();
  ys__bus_close(&w.bus);
  worker_free_all(&w);
  free(w.threads);
  pthread_mutex_destroy(&w.lock);
  pthread_cond_destroy(&w.cond);
  return exit_code;
}
