/* workers.c: the coordinator's registry of workers and their liveness.
 * A worker is known by its WorkerStatus samples: each is checked for
 * plausible values before it counts; a worker that disposes its status (it
 * left), loses DDS liveliness (it died, or its host dropped off the
 * network) or stops beating for its heartbeat deadline (it hangs) is lost,
 * and its items go back to the queue. */
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ys__coord.h"

#define MAX_CAPACITY 256
#define MAX_WORKERS  4096    /* worker ids known at once; beyond, new ones are refused */
#define WORKER_REUSE 60.0    /* s after which the slot of a lost worker may be reused */
#define MAX_PERIOD   60.0    /* s, longest plausible heartbeat period */
#define MAX_QUEUED   1000000 /* items a worker may plausibly report as queued */

ys__cworker *ys__workers_find(ys__coord *c, const char *id)
{
  for (size_t i = 0; i < c->n_workers; i++)
    if (c->workers[i].used && strcmp(c->workers[i].id, id) == 0)
      return &c->workers[i];
  return NULL;
}

/* A slot for a new worker: a free one, one lost long ago with nothing in
 * flight, or a new one (up to MAX_WORKERS). NULL when full. */
static ys__cworker *worker_add(ys__coord *c, const char *id, double now)
{
  ys__cworker *w = NULL;
  for (size_t i = 0; i < c->n_workers && w == NULL; i++) {
    ys__cworker *x = &c->workers[i];
    if (!x->used || (!x->alive && x->in_flight == 0 && now - x->lost_at > WORKER_REUSE))
      w = x;
  }
  if (w == NULL) {
    if (c->n_workers >= MAX_WORKERS)
      return NULL;
    if (c->n_workers == c->cap_workers) {
      size_t cap = c->cap_workers ? 2 * c->cap_workers : 16;
      ys__cworker *nw = realloc(c->workers, cap * sizeof(*nw));
      if (nw == NULL)
        return NULL;
      c->workers = nw;
      c->cap_workers = cap;
    }
    w = &c->workers[c->n_workers++];
    memset(w, 0, sizeof(*w));
    w->refuse_until = calloc(c->n_jobs ? c->n_jobs : 1, sizeof(double));
    if (w->refuse_until == NULL) {
      c->n_workers--;
      return NULL;
    }
  }
  double *refuse = w->refuse_until;
  const uint32_t gen = w->gen + 1;
  memset(w, 0, sizeof(*w));
  w->refuse_until = refuse;
  w->gen = gen;
  for (size_t k = 0; k < c->n_jobs; k++)
    w->refuse_until[k] = 0;
  w->used = 1;
  ys__strlcpy(w->id, id, sizeof(w->id));
  return w;
}

size_t ys__workers_live(const ys__coord *c)
{
  size_t n = 0;
  for (size_t i = 0; i < c->n_workers; i++)
    n += c->workers[i].used && c->workers[i].alive;
  return n;
}

static void worker_lost(ys__coord *c, ys__cworker *w, const char *why)
{
  if (!w->alive)
    return;
  double now = ys__now();
  w->alive = 0;
  w->ready = 0;
  w->lost_at = now;
  c->workers_lost++;
  unsigned requeued = ys__dispatch_requeue_worker(c, w);
  YS__LOG(c, requeued ? 1 : 2,
          "worker %s lost (%s) %.2f s after its last heartbeat; %u item%s reassigned", w->id, why,
          now - w->last_seen, requeued, requeued == 1 ? "" : "s");
}

static int status_reason(const yawsweep_WorkerStatus *s)
{
  if (s->protocol != yawsweep_PROTOCOL_VERSION)
    return YS__RS_PROTOCOL;
  if (!ys__printable(s->worker_id))
    return YS__RS_ID;
  if (s->pid <= 0)
    return YS__RS_PID;
  if (!ys__printable(s->version) || (s->host[0] != '\0' && !ys__printable(s->host)))
    return YS__RS_TEXT;
  if (s->state != yawsweep_WORKER_READY && s->state != yawsweep_WORKER_STOPPING)
    return YS__RS_STATE;
  if (s->capacity < 1 || s->capacity > MAX_CAPACITY)
    return YS__RS_CAPACITY;
  if (s->load > s->capacity || s->queued > MAX_QUEUED)
    return YS__RS_LOAD;
  if (!(s->heartbeat_period > 0 && s->heartbeat_period <= MAX_PERIOD))
    return YS__RS_PERIOD;
  if (s->heartbeat == 0)
    return YS__RS_HEARTBEAT;
  if (!(isfinite(s->compute_seconds) && s->compute_seconds >= 0))
    return YS__RS_TOTALS;
  return -1;
}

static void status_reject(ys__coord *c, int reason, const char *worker_id, double now)
{
  uint64_t more;
  if (ys__progress_count(&c->srej[reason], now, &more)) {
    char id[64];
    if (more > 0)
      YS__LOG(c, 1,
              "rejected status of worker '%s': %s (and %" PRIu64 " more since the last report)",
              ys__sanitize(worker_id, id, sizeof(id)), ys__rs_text[reason], more);
    else
      YS__LOG(c, 1, "rejected status of worker '%s': %s", ys__sanitize(worker_id, id, sizeof(id)),
              ys__rs_text[reason]);
  }
}

/* A worker's heartbeat deadline: --worker-timeout, but at least three of
 * its own periods, so a worker that beats slowly is not lost for that. */
static double worker_deadline(const ys__coord *c, const ys__cworker *w)
{
  double d = c->o->worker_timeout, p = 3 * w->period;
  return p > d ? p : d;
}

static int guid_cmp(const void *a, const void *b)
{
  return memcmp(a, b, sizeof(dds_guid_t));
}

/* The participants of the readers matched with writer wr, sorted, in *out
 * (malloc'ed; NULL when there are none). The number, or < 0: cannot tell. */
static dds_return_t matched_participants(dds_entity_t wr, dds_guid_t **out)
{
  *out = NULL;
  dds_instance_handle_t some[64], *hs = some;
  size_t cap = 64;
  dds_return_t n = dds_get_matched_subscriptions(wr, hs, cap);
  while (n > (dds_return_t)cap) { /* more readers than room: again, with room for them */
    if (hs != some)
      free(hs);
    cap = (size_t)n + 16;
    if ((hs = malloc(cap * sizeof(*hs))) == NULL)
      return -1;
    n = dds_get_matched_subscriptions(wr, hs, cap);
  }
  dds_guid_t *keys = n > 0 ? malloc((size_t)n * sizeof(*keys)) : NULL;
  if (n > 0 && keys == NULL)
    n = -1;
  dds_return_t k = 0;
  for (dds_return_t i = 0; i < n; i++) {
    dds_builtintopic_endpoint_t *ep = dds_get_matched_subscription_data(wr, hs[i]);
    if (ep == NULL)
      continue; /* unmatched since */
    keys[k++] = ep->participant_key;
    dds_builtintopic_free_endpoint(ep);
  }
  if (hs != some)
    free(hs);
  if (n < 0) {
    free(keys);
    return n;
  }
  if (k > 1)
    qsort(keys, (size_t)k, sizeof(*keys), guid_cmp);
  *out = keys;
  return k;
}

void ys__workers_update_reach(ys__coord *c)
{
  /* Reading the statuses resets them, and so the waitset's trigger. */
  dds_publication_matched_status_t sj, sa;
  /* Both read (each read resets its status), so no short circuit. */
  const int job_changed = dds_get_publication_matched_status(c->w_job, &sj) == DDS_RETCODE_OK &&
                          sj.total_count_change != 0;
  const int assign_changed =
      dds_get_publication_matched_status(c->w_assign, &sa) == DDS_RETCODE_OK &&
      sa.total_count_change != 0;
  const int changed = job_changed || assign_changed;
  if (!changed && !c->reach_dirty)
    return; /* no reader matched, and no worker joined, since the last look */
  c->reach_dirty = 0;
  int waiting = 0;
  for (size_t i = 0; i < c->n_workers && !waiting; i++) {
    const ys__cworker *w = &c->workers[i];
    waiting = w->used && w->alive && w->have_participant && !w->reachable;
  }
  if (!waiting)
    return;
  dds_guid_t *kj = NULL, *ka = NULL;
  const dds_return_t nj = matched_participants(c->w_job, &kj);
  const dds_return_t na = nj >= 0 ? matched_participants(c->w_assign, &ka) : -1;
  for (size_t i = 0; i < c->n_workers; i++) {
    ys__cworker *w = &c->workers[i];
    if (!w->used || !w->alive || !w->have_participant || w->reachable)
      continue;
    if (nj < 0 || na < 0)
      w->have_participant = 0; /* cannot tell: do not wait for it */
    else
      w->reachable = nj > 0 && na > 0 &&
                     bsearch(&w->participant, kj, (size_t)nj, sizeof(*kj), guid_cmp) &&
                     bsearch(&w->participant, ka, (size_t)na, sizeof(*ka), guid_cmp);
  }
  free(kj);
  free(ka);
}

/* Compute threads of the live, ready workers; with `reachable`, only of
 * those reachable (or whose participant is unknown). */
static uint32_t ready_slots(const ys__coord *c, int reachable)
{
  uint64_t slots = 0;
  for (size_t i = 0; i < c->n_workers; i++) {
    const ys__cworker *w = &c->workers[i];
    if (w->used && w->alive && w->ready && (!reachable || w->reachable || !w->have_participant))
      slots += w->capacity;
  }
  return slots > UINT32_MAX ? UINT32_MAX : (uint32_t)slots;
}

uint32_t ys__workers_reachable_slots(const ys__coord *c)
{
  return ready_slots(c, 1);
}

uint32_t ys__workers_cut_slots(const ys__coord *c)
{
  return c->o->expect_workers ? c->o->expect_workers : ready_slots(c, 0);
}

void ys__workers_status_sample(ys__coord *c, const yawsweep_WorkerStatus *s,
                               dds_instance_handle_t writer, double now)
{
  int reason = status_reason(s);
  if (reason >= 0) {
    status_reject(c, reason, s->worker_id, now);
    return;
  }
  ys__cworker *w = ys__workers_find(c, s->worker_id);
  int same = w != NULL && w->pid == s->pid && strcmp(w->host, s->host) == 0;
  if (w != NULL && w->alive && !same) {
    if (now - w->last_seen < worker_deadline(c, w)) {
      /* Two processes under one id: keep the one we know until it goes. */
      status_reject(c, YS__RS_CONFLICT, s->worker_id, now);
      return;
    }
    worker_lost(c, w, "restarted under the same id");
  }
  if (w != NULL && w->alive && same) {
    if (s->heartbeat < w->heartbeat) {
      status_reject(c, YS__RS_BACKWARDS, s->worker_id, now);
      return;
    }
    if (s->heartbeat == w->heartbeat)
      return; /* the same beat again (e.g. re-sent after a reconnection): no news */
  }
  if (w == NULL && (w = worker_add(c, s->worker_id, now)) == NULL) {
    status_reject(c, YS__RS_TOO_MANY, s->worker_id, now);
    return;
  }
  if (!w->alive) {
    int again = w->lost_at > 0;
    w->pid = s->pid;
    ys__strlcpy(w->host, s->host, sizeof(w->host));
    w->suspended = 0;
    /* The progress bar counts workers; the log need not. */
    YS__LOG(c, c->bar && !again ? 2 : 1, "worker %s %s (%s, capacity %u)", w->id,
            again ? "rejoined" : "joined", s->version, (unsigned)s->capacity);
    /* its participant, to tell when its readers have matched ours */
    dds_builtintopic_endpoint_t *ep = dds_get_matched_publication_data(c->r_status, writer);
    w->have_participant = ep != NULL;
    w->reachable = 0;
    if (ep != NULL) {
      w->participant = ep->participant_key;
      dds_builtintopic_free_endpoint(ep);
    }
    c->reach_dirty = 1; /* ys__workers_update_reach looks at it */
  }
  w->alive = 1;
  w->ready = s->state == yawsweep_WORKER_READY;
  w->capacity = s->capacity;
  w->heartbeat = s->heartbeat;
  w->period = s->heartbeat_period;
  w->last_seen = now;
}

/* One WorkerStatus sample: a heartbeat, or a worker leaving. */
static int status_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  ys__coord *c = arg;
  const yawsweep_WorkerStatus *s = sample;
  if (si->valid_data) {
    ys__workers_status_sample(c, s, si->publication_handle, ys__now());
    return 0;
  }
  /* A dispose or the loss of every writer of that worker id. */
  ys__cworker *w = ys__workers_find(c, s->worker_id);
  if (w == NULL)
    return 0;
  if (si->instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE)
    worker_lost(c, w, "left");
  else if (si->instance_state == DDS_NOT_ALIVE_NO_WRITERS_INSTANCE_STATE)
    worker_lost(c, w, "no longer alive");
  return 0;
}

void ys__workers_take_status(ys__coord *c)
{
  const int32_t n = ys__take_each(c->r_status, YS__TAKE_BATCH, status_taken, c);
  if (n < 0)
    YS__ERR(c, "reading worker status: %s", dds_strretcode(n));
  ys__workers_update_reach(c);
}

void ys__workers_check_deadlines(ys__coord *c)
{
  double now = ys__now();
  for (size_t i = 0; i < c->n_workers; i++) {
    ys__cworker *w = &c->workers[i];
    if (w->used && w->alive && now - w->last_seen > worker_deadline(c, w))
      worker_lost(c, w, "heartbeat deadline missed");
  }
}
