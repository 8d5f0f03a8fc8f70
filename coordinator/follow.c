/* follow.c: a hot standby without shared storage, and the rule for two
 * active coordinators of one job.
 *
 * A coordinator started with --standby follows each of its jobs on the bus
 * instead of running it: it adopts the cut of the active coordinator's Job
 * sample (the lead), records every Assignment the lead writes (worker and
 * sequence number, as its own assignments are recorded), and checks every
 * Result the workers answer with exactly the checks of an active
 * coordinator; a valid one is committed to this coordinator's own journal and
 * stored in its own table. Nothing is acknowledged: that is the lead's
 * business. It also writes the lead's Job sample itself (the same cut), so
 * that the Job instance stays alive for the workers when the lead dies and
 * they keep their work. When the lead goes (its ServiceStatus instance is
 * no longer alive: it died or left; no beat for LEAD_TIMEOUT: it hangs or is
 * cut off; or its Progress says the job failed or was cancelled), the standby
 * takes the job over from its journal: what the journal holds is done, an
 * answer to one of the lead's assignments it saw is still accepted (once),
 * and the rest is handed out with sequence numbers above every one it saw.
 * A Progress from the lead that says DONE ends the standby's job: the lead
 * wrote the table. A standby that sees no active coordinator of the job for
 * FOLLOW_WAIT runs the job itself.
 *
 * Two actives (a standby took over while cut off from a lead that lives on,
 * and the partition heals; or two coordinators started at once): each sees
 * the other's Progress. Both stop handing out items of the job while they
 * see each other (the hold), so that their counts stop moving, and the one
 * whose journal holds fewer results (points done) steps down (on a tie,
 * the one whose id is greater): it lets go of its assignments (unregistered, not disposed: the
 * other may have written the same instance) and follows the other. A job
 * whose last result comes in during the hold is finished only when the hold
 * ends with this coordinator still active, so at most one of the two writes
 * the table once they see each other. (Both cannot step down: a count in a
 * Progress is never above the writer's own count, so each would need the
 * other's count above its own.) A Progress is used only when it is
 * plausible (this job's point count, a printable id, DONE only with every
 * point done); a peer that forges plausible ones can make a coordinator
 * step down or end its job: on a bus you do not control, use DDS Security. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__coord.h"

#define FOLLOW_WAIT  2.0 /* s a standby waits for an active coordinator of its job */
#define LEAD_TIMEOUT 2.0 /* s without a new ServiceStatus beat of the lead */
#define LEFT_GRACE                                                                                 \
  0.25                    /* s after the lead went: for its final Progress (a clean exit), or for  \
                             its return (its liveliness lapsed while this process stood still) */
#define HELD_FOR     3.0  /* s a result waits for the assignment it answers */
#define HELD_MAX     4096 /* results held at once */
#define RIVAL_HOLD   1.6  /* s after the rival's last Progress that the hold lasts */
#define CONFLICT_MAX 30.0 /* s a coordinator that wins holds at most (the rival may not see it) */
#define OTHERS_DEPTH 8192 /* samples the readers of other coordinators' samples hold untaken */

typedef struct ys__held {
  double t;
  yawsweep_Result r; /* a deep copy: own reference and cell buffers */
} ys__held;

/* A reader of the other coordinators' samples of a topic: the topic's QoS
 * (reliable, transient-local), all samples kept until taken, none of our own. */
static dds_entity_t others_reader(ys__coord *c, ys__topic t)
{
  dds_entity_t tp = ys__topic_entity(&c->bus, t);
  if (tp < 0)
    return tp;
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, OTHERS_DEPTH, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
  dds_entity_t r = dds_create_reader(c->bus.participant, tp, q, NULL);
  dds_delete_qos(q);
  return r;
}

static int is_service_job(const yawsweep_ServiceStatus *p, const char *job)
{
  for (uint32_t i = 0; i < p->jobs._length && i < YS__SVC_MAX_JOBS; i++)
    if (strncmp(p->jobs._buffer[i], job, 127) == 0)
      return 1;
  return 0;
}

/* Every ServiceStatus sample of another service (service.c calls it). */
void ys__follow_svc_peer(void *arg, const yawsweep_ServiceStatus *p, const dds_sample_info_t *si)
{
  ys__coord *c = arg;
  const double now = ys__now();
  const int alive = si->instance_state == DDS_ALIVE_INSTANCE_STATE;
  for (size_t i = 0; i < c->n_jobs; i++) {
    ys__cjob *j = &c->jobs[i];
    if (!j->follow || j->state != yawsweep_JOB_RUNNING)
      continue;
    const int is_lead = j->lead[0] != '\0' && strcmp(p->service_id, j->lead) == 0;
    if (is_lead && !alive) {
      if (!j->lead_gone)
        YS__LOG(c, 1, "standby: coordinator %s of job %s is gone (%s)", j->lead, j->job.name,
                si->instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE
                    ? "it left"
                    : "its DDS liveliness ended: it died, or its host is cut off");
      /* Taken over after LEFT_GRACE: a clean exit's final Progress may
       * still come, or a lapsed liveliness come back. */
      j->lead_gone = 1;
      j->t_lead_beat = now;
      continue;
    }
    if (!si->valid_data || !alive || p->role != yawsweep_ROLE_COORDINATOR ||
        p->protocol != yawsweep_PROTOCOL_VERSION)
      continue;
    if (is_lead) {
      if (j->lead_gone && p->state == yawsweep_SERVICE_ACTIVE) {
        /* Back within the grace: the lead's liveliness lapsed while this
         * process (or that one) stood still, e.g. stopped or descheduled. */
        YS__LOG(c, 1, "standby: coordinator %s of job %s is back", j->lead, j->job.name);
        j->lead_gone = 0;
      }
      if (p->heartbeat != j->lead_beat) {
        j->lead_beat = p->heartbeat;
        j->t_lead_beat = now;
      }
      if (p->state == yawsweep_SERVICE_STOPPING && !j->lead_gone) {
        YS__LOG(c, 1, "standby: coordinator %s of job %s is stopping", j->lead, j->job.name);
        j->lead_gone = 1;
        j->t_lead_beat = now;
      } else if (p->state == yawsweep_SERVICE_STANDBY && is_service_job(p, j->job.name)) {
        /* The lead stepped down for another: follow whoever runs it now. */
        YS__LOG(c, 1, "standby: coordinator %s stepped down from job %s", j->lead, j->job.name);
        j->lead[0] = '\0';
        j->t_follow = now;
      }
    } else if (p->state == yawsweep_SERVICE_ACTIVE && is_service_job(p, j->job.name)) {
      j->t_announced = now;
      if (j->lead[0] == '\0' && j->n_items > 0) {
        ys__strlcpy(j->lead, p->service_id, sizeof(j->lead));
        j->lead_beat = p->heartbeat;
        j->t_lead_beat = now;
        j->lead_gone = 0;
        YS__LOG(c, 1, "standby: following coordinator %s for job %s", j->lead, j->job.name);
      }
    }
  }
}

int ys__follow_open(ys__coord *c)
{
  /* Tables on the bus (a coordinator that finished with --serve, or
   * `yawsweep serve`): a followed job whose table is there is done. */
  c->r_table = ys__reader(&c->bus, YS__T_TABLE, 0);
  if (c->r_table < 0)
    c->r_table = 0;
  c->r_job = others_reader(c, YS__T_JOB);
  c->r_assign = others_reader(c, YS__T_ASSIGN);
  if (c->r_job < 0 || c->r_assign < 0) {
    dds_return_t e = c->r_job < 0 ? c->r_job : c->r_assign;
    if (c->r_job > 0)
      dds_delete(c->r_job);
    if (c->r_assign > 0)
      dds_delete(c->r_assign);
    c->r_job = c->r_assign = 0;
    if (c->o->standby) {
      YS__ERR(c,
              "--standby: cannot read the Job and Assignment topics (%s); under DDS Security the "
              "coordinator's permissions must allow subscribing to them (yawsweep security)",
              dds_strretcode(e));
      return YS_ERR_DDS;
    }
    YS__LOG(c, 2, "no Job and Assignment readers (%s): this coordinator cannot follow another",
            dds_strretcode(e));
  }
  c->svc.peer = ys__follow_svc_peer;
  c->svc.peer_arg = c;
  return YS_OK;
}

void ys__follow_start(ys__coord *c)
{
  const double now = ys__now();
  for (size_t i = 0; i < c->n_jobs; i++) {
    ys__cjob *j = &c->jobs[i];
    if (j->state != yawsweep_JOB_RUNNING || j->n_items > 0)
      continue;
    j->follow = 1;
    j->t_follow = j->t_lead_beat = now;
    YS__LOG(c, 1,
            "standby: job %s: following its active coordinator on the bus into the journal %s; "
            "taking over when it goes",
            j->job.name, j->journal_path[0] ? j->journal_path : "(none: --no-journal)");
  }
}

int ys__follow_all(const ys__coord *c)
{
  int any = 0;
  for (size_t i = 0; i < c->n_jobs; i++) {
    if (c->jobs[i].state != yawsweep_JOB_RUNNING)
      continue;
    if (!c->jobs[i].follow)
      return 0;
    any = 1;
  }
  return any;
}

static void set_service_state(ys__coord *c)
{
  int32_t want = ys__follow_all(c) ? yawsweep_SERVICE_STANDBY : yawsweep_SERVICE_ACTIVE;
  if (c->svc.self.state != want) {
    ys__svc_set_state(&c->svc, want);
    ys__svc_beat(&c->svc, ys__now(), 1);
  }
}

/* ---- the lead's Job: its cut ---- */

/* The lead's list of the turbine's source files becomes this job's (its
 * table's and its own Job sample's), so that the table names the files
 * as the lead read them whichever coordinator writes it; the job hash,
 * which the lead's matched, covers the numbers only. */
static void adopt_sources(ys__coord *c, ys__cjob *j, const yawsweep_Job *s)
{
  ys_source *v = NULL;
  size_t n = 0;
  ys_diag d;
  ys_diag_clear(&d);
  if (ys__sources_from_sample(&s->turbine.sources, &v, &n, s->job_id, "turbine.sources", &d) !=
      YS_OK) {
    char msg[700];
    YS__LOG(c, 1,
            "standby: job %s: the lead's list of source files is refused (%s); this "
            "coordinator's own is kept",
            j->job.name, ys_diag_format(&d, msg, sizeof(msg)));
    return;
  }
  const ys_turbine *own = &j->job.turbine;
  const int same = n == own->n_sources && (n == 0 || memcmp(v, own->sources, n * sizeof(*v)) == 0);
  if (!same) {
    YS__LOG(c, 1,
            "standby: job %s: the lead read the turbine from %zu files as it names them, this "
            "coordinator from %zu: the table takes the lead's list",
            j->job.name, n, own->n_sources);
    if (ys_table_set_sources(&j->table, v, n) == YS_OK) {
      free(j->job.turbine.sources);
      j->job.turbine.sources = v;
      j->job.turbine.n_sources = n;
      v = NULL;
    }
  }
  free(v);
}

static void adopt(ys__coord *c, ys__cjob *j, const yawsweep_Job *s)
{
  if (s->pairs_per_item == 0 || s->n_items == 0)
    return;
  if (ys__jobs_cut_as(c, j, s->pairs_per_item, s->yaws_per_item) != YS_OK) {
    ys__jobs_fail(c, j, "the lead's cut cannot be made here");
    return;
  }
  if (j->n_items != s->n_items) {
    YS__ERR(c, "job %s: the cut of coordinator %s has %u items, the same cut here %u", j->job.name,
            s->coordinator_id, (unsigned)s->n_items, (unsigned)j->n_items);
    ys__jobs_fail(c, j, "the lead's cut differs from this coordinator's");
    return;
  }
  ys__strlcpy(j->lead, s->coordinator_id, sizeof(j->lead));
  adopt_sources(c, j, s);
  j->t_lead_beat = ys__now();
  j->lead_beat = 0;
  j->lead_gone = 0;
  YS__LOG(c, 1,
          "standby: following coordinator %s for job %s (%u items, %u already in the journal)",
          j->lead, j->job.name, (unsigned)j->n_items, (unsigned)j->items_done);
  if (ys__jobs_publish(c, j) != YS_OK)
    YS__LOG(c, 1, "job %s: cannot write the Job sample as standby", j->job.name);
}

void ys__follow_job_sample(ys__coord *c, const yawsweep_Job *s, int valid, int alive)
{
  if (!valid || !alive || s->protocol != yawsweep_PROTOCOL_VERSION ||
      s->state != yawsweep_JOB_RUNNING || strcmp(s->coordinator_id, c->id) == 0)
    return;
  ys__cjob *j = ys__jobs_find(c, s->job_id);
  if (j == NULL || j->hash != s->job_hash || !j->follow || j->state != yawsweep_JOB_RUNNING)
    return;
  if (j->n_items == 0)
    adopt(c, j, s);
  else if (j->lead[0] == '\0' && s->n_items == j->n_items &&
           s->yaws_per_item == j->cut.yaws_per_item && s->pairs_per_item == j->cut.pairs_per_item) {
    ys__strlcpy(j->lead, s->coordinator_id, sizeof(j->lead));
    adopt_sources(c, j, s);
    j->t_lead_beat = ys__now();
    j->lead_gone = 0;
    YS__LOG(c, 1, "standby: following coordinator %s for job %s", j->lead, j->job.name);
  }
}

static int job_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  ys__follow_job_sample(arg, sample, si->valid_data,
                        si->instance_state == DDS_ALIVE_INSTANCE_STATE);
  return 0;
}

static void take_jobs(ys__coord *c)
{
  ys__take_each(c->r_job, YS__TAKE_BATCH, job_taken, c);
}

/* ---- the other coordinators' assignments ---- */

void ys__follow_assignment_sample(ys__coord *c, const yawsweep_Assignment *a, int valid, int alive)
{
  if (!valid || !alive || strcmp(a->coordinator_id, c->id) == 0)
    return;
  ys__cjob *j = ys__jobs_find(c, a->job_id);
  if (j == NULL || j->hash != a->job_hash || j->state != yawsweep_JOB_RUNNING ||
      a->item >= j->n_items)
    return;
  const ys__range r = ys__cut_item(&j->cut, a->item);
  if (a->pair_begin != r.pair_begin || a->pair_end != r.pair_end || a->yaw_begin != r.yaw_begin ||
      a->yaw_end != r.yaw_end)
    return; /* another cut of the job: its answers do not fit ours */
  ys__cworker *w = ys__workers_find(c, a->worker_id);
  if (w == NULL)
    return; /* its status has not reached us: its answer is held, then dropped */
  ys__citem *it = &j->items[a->item];
  it->att[it->n_att % YS__N_ATTEMPTS].worker = (int32_t)(w - c->workers);
  it->att[it->n_att % YS__N_ATTEMPTS].seq = a->seq;
  it->att[it->n_att % YS__N_ATTEMPTS].ref_sent = a->reference._length == 1;
  if (it->n_att < UINT8_MAX)
    it->n_att++;
  if (a->seq > c->seq_seen)
    c->seq_seen = a->seq;
}

static int assignment_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  ys__follow_assignment_sample(arg, sample, si->valid_data,
                               si->instance_state == DDS_ALIVE_INSTANCE_STATE);
  return 0;
}

static void take_assignments(ys__coord *c)
{
  ys__take_each(c->r_assign, YS__TAKE_BATCH, assignment_taken, c);
}

/* ---- results that came before their assignment ---- */

static void held_free(ys__held *h)
{
  free(h->r.reference._buffer);
  free(h->r.cells._buffer);
}

void ys__follow_result(ys__coord *c, ys__cjob *j, const yawsweep_Result *r)
{
  if (c->n_held >= HELD_MAX) {
    ys__results_reject(c, j, YS__RR_NOT_ASSIGNED, r);
    return;
  }
  if (c->n_held == c->cap_held) {
    size_t cap = c->cap_held ? 2 * c->cap_held : 64;
    ys__held *h = realloc(c->held, cap * sizeof(*h));
    if (h == NULL) {
      ys__results_reject(c, j, YS__RR_NOT_ASSIGNED, r);
      return;
    }
    c->held = h;
    c->cap_held = cap;
  }
  ys__held *h = &c->held[c->n_held];
  h->t = ys__now();
  h->r = *r;
  const size_t nr = r->reference._length, nc = r->cells._length;
  h->r.reference._buffer = nr ? malloc(nr * sizeof(yawsweep_Cell)) : NULL;
  h->r.cells._buffer = nc ? malloc(nc * sizeof(yawsweep_Cell)) : NULL;
  if ((nr && h->r.reference._buffer == NULL) || (nc && h->r.cells._buffer == NULL)) {
    held_free(h);
    ys__results_reject(c, j, YS__RR_NOT_ASSIGNED, r);
    return;
  }
  if (nr)
    memcpy(h->r.reference._buffer, r->reference._buffer, nr * sizeof(yawsweep_Cell));
  if (nc)
    memcpy(h->r.cells._buffer, r->cells._buffer, nc * sizeof(yawsweep_Cell));
  h->r.reference._maximum = (uint32_t)nr;
  h->r.cells._maximum = (uint32_t)nc;
  h->r.reference._release = h->r.cells._release = false;
  c->n_held++;
}

static void retry_held(ys__coord *c, double now)
{
  size_t k = 0;
  for (size_t i = 0; i < c->n_held; i++) {
    ys__held *h = &c->held[i];
    ys__cjob *j = ys__jobs_find(c, h->r.job_id);
    int why = 0;
    if (j != NULL && j->state == yawsweep_JOB_RUNNING)
      why = ys__results_one(c, j, &h->r, 1);
    if (why != 0 && now - h->t <= HELD_FOR) {
      c->held[k++] = *h; /* still waiting */
      continue;
    }
    if (why != 0 && j != NULL) {
      /* Never matched: an answer to an assignment made before this
       * coordinator joined (in the lead's journal, not in ours; computed
       * again if this one takes over), or garbage. Counted apart from the
       * rejections: it is normal for a standby that joined late. */
      char id[64];
      ys__sanitize(h->r.worker_id, id, sizeof(id));
      if (j->unfollowed++ == 0)
        YS__LOG(c, 1,
                "job %s: a result for item %u from '%s' answers an assignment this standby did not "
                "see (made before it joined?): not journaled here",
                j->job.name, (unsigned)h->r.item, id);
    }
    held_free(h);
  }
  c->n_held = k;
}

void ys__follow_free(ys__coord *c)
{
  for (size_t i = 0; i < c->n_held; i++)
    held_free(&c->held[i]);
  free(c->held);
  c->held = NULL;
  c->n_held = c->cap_held = 0;
}

/* ---- taking over, stepping down ---- */

static void takeover(ys__coord *c, ys__cjob *j, double now, const char *why)
{
  char lead[64];
  ys__strlcpy(lead, j->lead[0] ? j->lead : "none", sizeof(lead));
  /* What was followed is committed before this coordinator acts on it. */
  if (ys__ledger_flush(c, j) != YS_OK) {
    ys__jobs_fail(c, j, "the journal cannot be written");
    return;
  }
  j->follow = 0;
  j->lead[0] = '\0';
  j->lead_gone = 0;
  /* Every assignment from here on is numbered above every one seen. */
  if (c->seq < c->seq_seen)
    c->seq = c->seq_seen;
  YS__LOG(c, 1,
          "active: took over job %s after %.2f s as standby (%s; lead %s): %u of %u items in the "
          "journal %s",
          j->job.name, now - j->t_follow, why, lead, (unsigned)j->items_done, (unsigned)j->n_items,
          j->journal_path[0] ? j->journal_path : "(none)");
  if (j->n_items == 0) {
    /* Never saw the lead's cut: cut it here, as an active coordinator does. */
    uint32_t slots = ys__workers_cut_slots(c);
    if (ys__jobs_cut(c, j, slots) != YS_OK) {
      ys__jobs_fail(c, j, "it cannot be cut");
      return;
    }
    if (ys__jobs_publish(c, j) != YS_OK) {
      ys__jobs_fail(c, j, "its Job sample cannot be published");
      return;
    }
  } else {
    j->t_start = now;
    /* The Job sample is ours now: under this coordinator's id. */
    if (ys__jobs_rewrite(c, j) != YS_OK)
      YS__LOG(c, 1, "job %s: cannot write the Job sample", j->job.name);
  }
  j->next_fresh = 0;
  j->n_retry = 0;
  j->t_progress = 0;
  set_service_state(c);
  if (j->items_done == j->n_items)
    ys__jobs_finish(c, j);
}

static void step_down(ys__coord *c, ys__cjob *j, const char *rival, uint64_t their_done, double now)
{
  YS__LOG(c, 1,
          "job %s: stepping down for coordinator %s (%" PRIu64 " points done there, %" PRIu64
          " here): following it as standby; the journal %s keeps this coordinator's results",
          j->job.name, rival, their_done, j->points_done,
          j->journal_path[0] ? j->journal_path : "(none)");
  /* This coordinator's results are committed (and acknowledged) before it
   * follows: its journal keeps them. */
  if (ys__ledger_flush(c, j) != YS_OK) {
    ys__jobs_fail(c, j, "the journal cannot be written");
    return;
  }
  for (uint32_t k = 0; k < j->n_items; k++) {
    ys__citem *it = &j->items[k];
    if (it->state != YS__ITEM_ASSIGNED)
      continue;
    if (it->worker >= 0 && c->workers[it->worker].in_flight > 0)
      c->workers[it->worker].in_flight--;
    /* Unregistered, not disposed: the other may have written the same
     * instance (worker, job, item), and its assignment stands. */
    ys__dispatch_unregister(c, j, it, 0);
    it->state = YS__ITEM_PENDING;
    it->worker = -1;
  }
  j->in_flight = 0;
  j->n_retry = 0;
  j->next_fresh = 0;
  j->follow = 1;
  ys__strlcpy(j->lead, rival, sizeof(j->lead));
  j->lead_gone = 0;
  j->lead_beat = 0;
  j->t_lead_beat = j->t_follow = now;
  j->rival[0] = '\0';
  j->finish_deferred = 0;
  set_service_state(c);
}

/* The lead (or, for a job this coordinator runs, a rival) finished the job:
 * its table is written; this coordinator writes none. */
static void done_there(ys__coord *c, ys__cjob *j, const char *who)
{
  YS__LOG(c, 1, "job %s: finished by %s; this coordinator writes no table", j->job.name, who);
  if (!j->follow) {
    /* A rival that finished while this one ran the job too. */
    for (uint32_t k = 0; k < j->n_items; k++)
      if (j->items[k].state == YS__ITEM_ASSIGNED)
        ys__dispatch_unregister(c, j, &j->items[k], 0);
    j->follow = 1;
  }
  if (j->job_ih != 0) {
    dds_unregister_instance_ih(c->w_job, j->job_ih);
    j->job_ih = 0;
  }
  j->done_elsewhere = 1;
  j->state = yawsweep_JOB_DONE;
  ys__ledger_close(c, j, !c->o->keep_journal);
}

void ys__follow_progress_sample(ys__coord *c, const yawsweep_Progress *p, int valid, double now)
{
  if (!valid || strcmp(p->coordinator_id, c->id) == 0)
    return;
  ys__cjob *j = ys__jobs_find(c, p->job_id);
  if (j == NULL || j->hash != p->job_hash || j->state != yawsweep_JOB_RUNNING)
    return;
  /* Garbage is not a rival: a printable id, this job's point count, no more
   * done than there are, and DONE only with every point done. (Counts are
   * compared as points: two coordinators may cut the job otherwise.) */
  if (!ys__printable(p->coordinator_id) || p->points_total != j->points_total ||
      p->points_done > p->points_total ||
      (p->state == yawsweep_JOB_DONE && p->points_done != p->points_total))
    return;
  if (j->follow) {
    if (j->lead[0] == '\0' || strcmp(p->coordinator_id, j->lead) != 0)
      return;
    if (p->state == yawsweep_JOB_DONE) {
      char who[96];
      snprintf(who, sizeof(who), "coordinator %s", p->coordinator_id);
      done_there(c, j, who);
    } else if (p->state != yawsweep_JOB_RUNNING && !j->lead_gone) {
      YS__LOG(c, 1, "standby: coordinator %s gave job %s up (%s)", j->lead, j->job.name,
              p->state == yawsweep_JOB_FAILED ? "failed" : "cancelled");
      j->lead_gone = 1;
    }
    return;
  }
  /* A job this coordinator runs, run by another active one too. */
  if (p->state == yawsweep_JOB_DONE) {
    {
      char who[96];
      snprintf(who, sizeof(who), "coordinator %s", p->coordinator_id);
      done_there(c, j, who);
    }
    return;
  }
  if (p->state != yawsweep_JOB_RUNNING)
    return;
  if (j->rival[0] == '\0' || strcmp(j->rival, p->coordinator_id) != 0) {
    YS__LOG(c, 1,
            "job %s: coordinator %s runs it too (%" PRIu64 " points done there, %" PRIu64
            " here): no new assignments until one of the two steps down",
            j->job.name, p->coordinator_id, p->points_done, j->points_done);
    ys__strlcpy(j->rival, p->coordinator_id, sizeof(j->rival));
    j->t_conflict = now;
  }
  j->rival_done = p->points_done;
  j->t_rival = now;
  if (p->points_done > j->points_done ||
      (p->points_done == j->points_done && strcmp(p->coordinator_id, c->id) < 0))
    step_down(c, j, p->coordinator_id, p->points_done, now);
}

typedef struct progress_at {
  ys__coord *c;
  double now;
} progress_at;

static int progress_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  const progress_at *pa = arg;
  ys__follow_progress_sample(pa->c, sample, si->valid_data, pa->now);
  return 0;
}

static void take_progress(ys__coord *c, double now)
{
  progress_at pa = {c, now};
  ys__take_each(c->r_progress, YS__TAKE_BATCH, progress_taken, &pa);
}

int ys__follow_hold(const ys__coord *c, const ys__cjob *j, double now)
{
  (void)c;
  return !j->follow && j->rival[0] != '\0' && now - j->t_rival < RIVAL_HOLD &&
         now - j->t_conflict < CONFLICT_MAX;
}

void ys__follow_table_sample(ys__coord *c, const yawsweep_Table *t, int valid)
{
  if (!valid)
    return;
  ys__cjob *j = ys__jobs_find(c, t->job_id);
  if (j == NULL || !j->follow || j->state != yawsweep_JOB_RUNNING || t->job_hash != j->hash ||
      t->points != j->points_total)
    return;
  done_there(c, j, "the coordinator or server that publishes its table");
}

static int table_taken(void *arg, const void *sample, const dds_sample_info_t *si)
{
  ys__follow_table_sample(arg, sample, si->valid_data);
  return 0;
}

static void take_tables(ys__coord *c)
{
  ys__take_each(c->r_table, 4, table_taken, c);
}

void ys__follow_tick(ys__coord *c, double now)
{
  int following = 0;
  for (size_t i = 0; i < c->n_jobs; i++)
    following |= c->jobs[i].follow && c->jobs[i].state == yawsweep_JOB_RUNNING;
  if (c->r_table > 0 && following)
    take_tables(c);
  if (c->r_job > 0)
    take_jobs(c);
  if (c->r_assign > 0)
    take_assignments(c);
  take_progress(c, now);
  if (c->n_held > 0)
    retry_held(c, now);
  for (size_t i = 0; i < c->n_jobs; i++) {
    ys__cjob *j = &c->jobs[i];
    if (j->state != yawsweep_JOB_RUNNING)
      continue;
    if (j->follow) {
      if (j->lead_gone && now - j->t_lead_beat >= LEFT_GRACE)
        takeover(c, j, now, "its lead is gone");
      else if (j->lead[0] != '\0' && !j->lead_gone && now - j->t_lead_beat > LEAD_TIMEOUT)
        takeover(c, j, now, "no beat from its lead");
      else if (j->lead[0] == '\0' && now - j->t_follow > FOLLOW_WAIT &&
               now - j->t_announced > FOLLOW_WAIT)
        takeover(c, j, now, "no active coordinator of the job");
      continue;
    }
    if (j->rival[0] != '\0' && now - j->t_rival >= RIVAL_HOLD) {
      YS__LOG(c, 1, "job %s: coordinator %s no longer runs it; going on", j->job.name, j->rival);
      j->rival[0] = '\0';
      /* Our Job sample again: the workers may have kept the other's. */
      if (ys__jobs_rewrite(c, j) != YS_OK)
        YS__LOG(c, 1, "job %s: cannot write the Job sample again", j->job.name);
    }
    if (j->finish_deferred && !ys__follow_hold(c, j, now) && j->items_done == j->n_items) {
      j->finish_deferred = 0;
      ys__jobs_finish(c, j);
    }
  }
}
