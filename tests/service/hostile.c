/* hostile.c: helper of the service test hostile.sh. Joins the test's DDS
 * domain as a hostile or broken publisher would and sends, exactly once
 * each, results and worker statuses that a coordinator must refuse:
 *
 *   results: another job id, a wrong job hash, an item out of range, a wrong
 *   pair range, a wrong yaw range, an unknown worker id, two answers to
 *   assignments never made (a real worker's id with a sequence number it was
 *   not given, and its sequence number on another item), a sequence number
 *   from before the coordinator started, wrong cell and reference counts,
 *   NaN and infinity without a failure status, an unknown cell status, a
 *   reference one bit off the pair's (sent once the coordinator holds it), an
 *   answer computed with a reference its assignment did not carry, a NaN
 *   compute time, a failure status with values; and two replays of a genuine
 *   result (duplicates);
 *
 *   statuses: wrong protocol, unprintable id and version, pid -1, unknown
 *   state, capacity 0 and 100000, load above capacity, NaN heartbeat period,
 *   heartbeat 0, negative compute time, a real worker's id from another
 *   process, and a plausible "ghost" worker that takes items and never
 *   answers, whose heartbeat once goes backwards;
 *
 *   and, to a real worker, an assignment for an item outside the grid with a
 *   pair range of four billion pairs (the worker must ignore it, not
 *   allocate or compute).
 *
 * It learns what it needs (job hash, item cut, one real assignment and one
 * real result) from the bus, as a hostile peer could. Usage:
 *   (with --security DIR --identity NAME it joins as that identity)
 *   hostile --domain D --dds-config FILE --dds-tag TAG --job ID [--timeout S]
 * Prints what it sent; exit 0 when everything went out, 1 otherwise.
 *
 * With --refuse WORKER it does something else (worker_refuse.sh): it
 * publishes a job ID the worker must refuse (protocol 99), then an
 * assignment of item 0 of it to WORKER, and waits for the worker's refusal
 * (a Result with a negative status and no values); exit 0 once it came.
 *
 * With --forge (security.sh, as a worker identity) it tries to become a
 * coordinator and a table server: writers of Job, Assignment, Table and
 * TableChunk must be refused by DDS Security
 * (DDS_RETCODE_NOT_ALLOWED_BY_SECURITY); exit 0 when all four were, 1 when any was allowed (it then
 * publishes a forged job ID and a forged table ID, so that the test sees the harm).
 *
 * With --forge-references (forged_reference.sh) it republishes, for --timeout
 * seconds, every assignment of the job that carries no reference with a
 * made-up one; exit 0 once it forged any.
 *
 * With --blind (security.sh, unsecured) it cannot learn anything from a
 * secured bus, so it sends what it can guess for job ID for --timeout
 * seconds: a plausible worker status (id "blind/1"), results of items 0..3
 * with a guessed hash, and a job and a table under that job id; exit 0. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ys__bus.h"
#include "ys__opt.h"
#include "ys__participant.h"
#include "ys__runtime.h"

#define GHOST "ghost/1"

static ys__bus bus;
static dds_entity_t w_result, w_status, w_assign, r_job, r_assign, r_result;
static unsigned n_results, n_statuses;
static uint64_t ghost_beat = 1000;

static void die(const char *what)
{
  fprintf(stderr, "hostile: %s\n", what);
  ys__bus_close(&bus);
  exit(1);
}

static void put_result(const yawsweep_Result *r, const char *what)
{
  dds_return_t ret = dds_write(w_result, r);
  if (ret < 0) {
    fprintf(stderr, "hostile: writing result (%s): %s\n", what ? what : "blind",
            dds_strretcode(ret));
    exit(1);
  }
  if (what == NULL)
    return;
  n_results++;
  printf("hostile: result %s\n", what);
}

static void base_status(yawsweep_WorkerStatus *s, const char *id)
{
  memset(s, 0, sizeof(*s));
  ys__strlcpy(s->worker_id, id, sizeof(s->worker_id));
  ys__strlcpy(s->host, "hostile-host", sizeof(s->host));
  s->pid = 4242;
  s->protocol = yawsweep_PROTOCOL_VERSION;
  ys__strlcpy(s->version, "6.6.6", sizeof(s->version));
  s->state = yawsweep_WORKER_READY;
  s->capacity = 1;
  s->heartbeat = 1;
  s->heartbeat_period = 0.5;
}

static void put_status(const yawsweep_WorkerStatus *s, const char *what)
{
  dds_return_t ret = dds_write(w_status, s);
  if (ret < 0) {
    fprintf(stderr, "hostile: writing status (%s): %s\n", what ? what : "heartbeat",
            dds_strretcode(ret));
    exit(1);
  }
  if (what != NULL) {
    n_statuses++;
    printf("hostile: status %s\n", what);
  }
}

static void ghost_heartbeat(void)
{
  yawsweep_WorkerStatus s;
  base_status(&s, GHOST);
  s.heartbeat = ++ghost_beat;
  put_status(&s, NULL);
}

/* The ghost's heartbeat, every 0.5 s of a wait (t_beat: the last). */
static void ghost_beats(double *t_beat)
{
  if (ys__now() - *t_beat >= 0.5) {
    ghost_heartbeat();
    *t_beat = ys__now();
  }
}

/* Waits up to `timeout` s for a sample on r that `pick` accepts; the ghost
 * keeps beating meanwhile. The sample stays on loan in *keep (so this is the
 * one take loop here that is not ys__take_each). */
static int wait_sample(dds_entity_t r, int (*pick)(const void *, void *), void *arg, double timeout,
                       void **keep)
{
  double t_end = ys__now() + timeout, t_beat = 0;
  while (ys__now() < t_end) {
    ghost_beats(&t_beat);
    void *buf[16] = {NULL};
    dds_sample_info_t si[16];
    int n = dds_take(r, buf, si, 16, 16);
    int found = -1;
    for (int i = 0; i < n && found < 0; i++)
      if (si[i].valid_data && pick(buf[i], arg))
        found = i;
    if (found >= 0) {
      /* Keep the one we want: copy its pointer; the rest go back. Cyclone
       * loans the whole batch, so the batch is held until the end. */
      *keep = buf[found];
      return 1;
    }
    if (n > 0)
      dds_return_loan(r, buf, n);
    ys__sleep(0.05);
  }
  return 0;
}

/* Takes from r (ys__take_each) every 0.05 s for up to `timeout` s, the
 * ghost beating meanwhile, until fn has set *done. */
static int wait_until(dds_entity_t r, ys__take_fn fn, void *arg, const int *done, double timeout)
{
  double t_end = ys__now() + timeout, t_beat = 0;
  while (!*done && ys__now() < t_end) {
    ghost_beats(&t_beat);
    (void)ys__take_each(r, 16, fn, arg);
    if (!*done)
      ys__sleep(0.05);
  }
  return *done;
}

static int pick_job(const void *s, void *arg)
{
  const yawsweep_Job *j = s;
  return strcmp(j->job_id, (const char *)arg) == 0 && j->state == yawsweep_JOB_RUNNING;
}

static int pick_assignment(const void *s, void *arg)
{
  const yawsweep_Assignment *a = s;
  return strcmp(a->job_id, (const char *)arg) == 0 && strcmp(a->worker_id, GHOST) != 0;
}

/* A genuine result of one item (of the assignment the forgeries answer). */
typedef struct pick_item {
  const char *job_id;
  uint32_t item;
} pick_item;

static int pick_result(const void *s, void *arg)
{
  const yawsweep_Result *r = s;
  const pick_item *p = arg;
  return strcmp(r->job_id, p->job_id) == 0 && r->item == p->item && r->status == 0 &&
         r->cells._length > 0;
}

/* Waits until the coordinator disposes the assignment a (it accepted its
 * result): from then on the table holds the pair's reference. */
typedef struct disposed {
  const yawsweep_Assignment *a;
  int seen;
} disposed;

static int take_disposed(void *arg, const void *sample, const dds_sample_info_t *si)
{
  disposed *w = arg;
  const yawsweep_Assignment *x = sample;
  if (si->instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE && x->item == w->a->item &&
      strcmp(x->job_id, w->a->job_id) == 0 && strcmp(x->worker_id, w->a->worker_id) == 0)
    w->seen = 1;
  return 0;
}

static int wait_disposed(const yawsweep_Assignment *a, double timeout)
{
  disposed w = {a, 0};
  return wait_until(r_assign, take_disposed, &w, &w.seen, timeout);
}

static int pick_refusal(const void *s, void *arg)
{
  const yawsweep_Result *r = s;
  return strcmp(r->worker_id, (const char *)arg) == 0 && r->status < 0 && r->cells._length == 0;
}

/* --forge: a worker identity tries to write what only coordinators and
 * servers may. */
static int forge_main(const char *job_id)
{
  static const struct {
    ys__topic t;
    const char *name;
  } tries[] = {{YS__T_JOB, "Job"},
               {YS__T_ASSIGN, "Assignment"},
               {YS__T_TABLE, "Table"},
               {YS__T_CHUNK, "TableChunk"}};
  int refused = 0;
  for (size_t i = 0; i < sizeof(tries) / sizeof(tries[0]); i++) {
    dds_entity_t w = ys__writer(&bus, tries[i].t);
    if (w == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
      printf("hostile: %s writer refused: %s\n", tries[i].name, dds_strretcode(w));
      refused++;
      continue;
    }
    if (w < 0) {
      printf("hostile: %s writer failed otherwise: %s\n", tries[i].name, dds_strretcode(w));
      continue;
    }
    printf("hostile: %s writer ALLOWED\n", tries[i].name);
    if (tries[i].t == YS__T_JOB) {
      yawsweep_Job j;
      memset(&j, 0, sizeof(j));
      ys__strlcpy(j.job_id, job_id, sizeof(j.job_id));
      j.protocol = yawsweep_PROTOCOL_VERSION;
      j.state = yawsweep_JOB_RUNNING;
      dds_write(w, &j);
    } else if (tries[i].t == YS__T_TABLE) {
      yawsweep_Table t;
      memset(&t, 0, sizeof(t));
      ys__strlcpy(t.job_id, job_id, sizeof(t.job_id));
      dds_write(w, &t);
    }
  }
  ys__bus_close(&bus);
  return refused == (int)(sizeof(tries) / sizeof(tries[0])) ? 0 : 1;
}

/* --blind: what an unauthenticated peer can send without seeing anything. */
static int blind_main(const char *job_id, double timeout)
{
  dds_entity_t w_job = ys__writer(&bus, YS__T_JOB);
  dds_entity_t w_table = ys__writer(&bus, YS__T_TABLE);
  if (w_job < 0 || w_table < 0)
    die("cannot create the job and table writers");
  yawsweep_Cell cell;
  memset(&cell, 0, sizeof(cell));
  cell.power_ratio = cell.rotor_speed_ratio = cell.torque_ratio = cell.thrust_ratio = 0.5;
  cell.omega = cell.power = cell.torque = cell.thrust = 1.0;
  double t_end = ys__now() + timeout;
  unsigned sent = 0;
  for (uint64_t beat = 1; ys__now() < t_end; beat++) {
    yawsweep_WorkerStatus st;
    base_status(&st, "blind/1");
    st.heartbeat = beat;
    put_status(&st, NULL);
    for (uint32_t item = 0; item < 4; item++) {
      yawsweep_Result r;
      memset(&r, 0, sizeof(r));
      ys__strlcpy(r.job_id, job_id, sizeof(r.job_id));
      ys__strlcpy(r.worker_id, "blind/1", sizeof(r.worker_id));
      r.item = item;
      r.job_hash = beat;
      r.seq = UINT64_MAX - beat;
      r.pair_begin = item;
      r.pair_end = item + 1;
      r.reference._buffer = &cell;
      r.reference._length = r.reference._maximum = 1;
      put_result(&r, NULL);
    }
    yawsweep_Job j;
    memset(&j, 0, sizeof(j));
    ys__strlcpy(j.job_id, job_id, sizeof(j.job_id));
    j.protocol = yawsweep_PROTOCOL_VERSION;
    j.state = yawsweep_JOB_RUNNING;
    dds_write(w_job, &j);
    yawsweep_Table t;
    memset(&t, 0, sizeof(t));
    ys__strlcpy(t.job_id, job_id, sizeof(t.job_id));
    dds_write(w_table, &t);
    sent++;
    ys__sleep(0.25);
  }
  printf("hostile: blind: sent %u rounds of a status, 4 results, a job and a table\n", sent);
  ys__bus_close(&bus);
  return 0;
}

/* --forge-references: for --timeout seconds, every assignment of the job
 * that carries no reference (a pair's first yaw run, or a whole pair) is
 * published again, same key and sequence number, with a made-up reference,
 * as a forger posing as the coordinator would; the workers then compute
 * with it. Prints how many it forged. */
typedef struct forger {
  const char *job_id;
  yawsweep_Cell fake;
  unsigned forged;
} forger;

static int forge_one(void *arg, const void *sample, const dds_sample_info_t *si)
{
  forger *g = arg;
  const yawsweep_Assignment *a = sample;
  if (!si->valid_data || si->instance_state != DDS_ALIVE_INSTANCE_STATE ||
      strcmp(a->job_id, g->job_id) != 0 || a->reference._length != 0)
    return 0;
  yawsweep_Assignment f = *a;
  f.reference._buffer = &g->fake;
  f.reference._length = f.reference._maximum = 1;
  f.reference._release = false;
  if (dds_write(w_assign, &f) >= 0)
    g->forged++;
  return 0;
}

static int forge_refs_main(const char *job_id, double timeout)
{
  forger g = {.job_id = job_id};
  g.fake.power_ratio = g.fake.rotor_speed_ratio = g.fake.torque_ratio = g.fake.thrust_ratio = 1.0;
  g.fake.omega = 1.0;
  g.fake.power = g.fake.torque = 1.0e6;
  g.fake.thrust = 3.0e5;
  g.fake.region = 2.0;
  g.fake.cp = 0.45;
  g.fake.ct = 0.8;
  g.fake.electrical_power = 0.95e6;
  g.fake.axial_induction = 0.3;
  const double t_end = ys__now() + timeout;
  while (ys__now() < t_end) {
    (void)ys__take_each(r_assign, 64, forge_one, &g);
    ys__sleep(0.01);
  }
  printf("hostile: forged the reference of %u assignments\n", g.forged);
  return g.forged > 0 ? 0 : 1;
}

/* --refuse: a job the worker cannot take, then an assignment of it. */
static int refuse_main(const char *job_id, const char *worker_id, double timeout)
{
  dds_entity_t w_job = ys__writer(&bus, YS__T_JOB);
  if (w_job < 0)
    die("cannot create the job writer");
  yawsweep_Job j;
  memset(&j, 0, sizeof(j));
  ys__strlcpy(j.job_id, job_id, sizeof(j.job_id));
  j.protocol = 99;
  j.job_hash = 0x1234567890abcdefull;
  ys__strlcpy(j.coordinator_id, "hostile", sizeof(j.coordinator_id));
  j.state = yawsweep_JOB_RUNNING;
  j.pairs_per_item = 1;
  j.n_items = 1;
  if (dds_write(w_job, &j) < 0)
    die("writing the job");
  /* The worker refuses the job on arrival; the assignment comes after. */
  ys__sleep(1.0);
  yawsweep_Assignment a;
  memset(&a, 0, sizeof(a));
  ys__strlcpy(a.worker_id, worker_id, sizeof(a.worker_id));
  ys__strlcpy(a.job_id, job_id, sizeof(a.job_id));
  a.item = 0;
  a.job_hash = j.job_hash;
  ys__strlcpy(a.coordinator_id, "hostile", sizeof(a.coordinator_id));
  a.seq = 1;
  a.pair_begin = 0;
  a.pair_end = 1;
  if (dds_write(w_assign, &a) < 0)
    die("writing the assignment");
  printf("hostile: job %s (protocol 99) and an assignment of it to %s\n", job_id, worker_id);
  void *rs = NULL;
  if (!wait_sample(r_result, pick_refusal, (void *)worker_id, timeout, &rs))
    die("no refusal from the worker");
  printf("hostile: refusal from %s, status %d\n", worker_id,
         (int)((const yawsweep_Result *)rs)->status);
  ys__bus_close(&bus);
  return 0;
}

/* What the attack learns from the bus, as a hostile peer could: the job,
 * one real assignment (of a worker, not the ghost), its genuine result, and
 * the job's cut into items. The samples stay on loan until the exit. */
typedef struct learned {
  const yawsweep_Job *job;
  const yawsweep_Assignment *a;
  const yawsweep_Result *genuine;
  ys__cut cut;
} learned;

static void learn(const char *job_id, double timeout, learned *l)
{
  void *js = NULL, *as = NULL, *rs = NULL;
  if (!wait_sample(r_job, pick_job, (void *)job_id, timeout, &js))
    die("the job never appeared");
  l->job = js;
  if (!wait_sample(r_assign, pick_assignment, (void *)job_id, timeout, &as))
    die("no assignment of the job appeared");
  l->a = as;
  pick_item want = {job_id, l->a->item};
  if (!wait_sample(r_result, pick_result, &want, timeout, &rs))
    die("no result of the job appeared");
  l->genuine = rs;
  printf("hostile: job %s hash %016llx, %u items; assignment of item %u to %s, seq %llu\n",
         l->job->job_id, (unsigned long long)l->job->job_hash, (unsigned)l->job->n_items,
         (unsigned)l->a->item, l->a->worker_id, (unsigned long long)l->a->seq);
  /* The cut of the grid, as any worker learns it from the job. */
  ys_job jb;
  ys_diag d;
  if (ys__job_from_sample(l->job, &jb, &l->cut, &d) != YS_OK)
    die("cannot rebuild the job");
  ys_job_free(&jb);
  /* Once that result is accepted, the coordinator holds the pair's
   * reference: a forgery with another one is refused for it. */
  if (!wait_disposed(l->a, timeout))
    die("the assignment's result was never accepted");
}

/* A well-formed answer to the learned assignment, to be spoilt one way at a
 * time (with the genuine reference: every other value is the forger's);
 * its reference and cells are *ref and *cells (the caller frees them). */
static yawsweep_Result forgery_base(const learned *l, yawsweep_Cell **ref, yawsweep_Cell **cells)
{
  const yawsweep_Assignment *a = l->a;
  uint32_t npairs = a->pair_end - a->pair_begin;
  uint32_t ppp = (a->yaw_end - a->yaw_begin) * (uint32_t)l->job->gain._length;
  *ref = calloc(npairs + 1, sizeof(**ref));
  *cells = calloc((size_t)npairs * ppp + 1, sizeof(**cells));
  if (*ref == NULL || *cells == NULL)
    die("out of memory");
  for (uint32_t i = 0; i < npairs * ppp; i++) {
    yawsweep_Cell *x = &(*cells)[i];
    x->power_ratio = x->rotor_speed_ratio = x->torque_ratio = x->thrust_ratio = 0.5;
    x->omega = x->power = x->torque = x->thrust = 1.0;
    x->region = 2.0; /* the controller's region 2 */
  }
  if (l->genuine->reference._length != npairs)
    die("the genuine result has another number of references");
  for (uint32_t i = 0; i < npairs; i++)
    (*ref)[i] = l->genuine->reference._buffer[i];
  yawsweep_Result base;
  memset(&base, 0, sizeof(base));
  ys__strlcpy(base.job_id, l->job->job_id, sizeof(base.job_id));
  base.item = a->item;
  base.job_hash = l->job->job_hash;
  ys__strlcpy(base.worker_id, a->worker_id, sizeof(base.worker_id));
  base.seq = a->seq;
  base.pair_begin = a->pair_begin;
  base.pair_end = a->pair_end;
  base.yaw_begin = a->yaw_begin;
  base.yaw_end = a->yaw_end;
  base.compute_seconds = 0.01;
  base.reference._buffer = *ref;
  base.reference._length = base.reference._maximum = npairs;
  base.cells._buffer = *cells;
  base.cells._length = base.cells._maximum = npairs * ppp;
  return base;
}

/* The results a coordinator must refuse, each once, then two replays of
 * the genuine one. ref and cells are base's own (spoilt and mended here). */
static void send_bad_results(const learned *l, const yawsweep_Result *base, yawsweep_Cell *ref,
                             yawsweep_Cell *cells)
{
  const yawsweep_Assignment *a = l->a;
  yawsweep_Result r = *base;
  ys__strlcpy(r.job_id, "hostile-other-job", sizeof(r.job_id));
  put_result(&r, "for another job");
  r = *base;
  r.job_hash ^= 0x5a5a;
  put_result(&r, "with a wrong job hash");
  r = *base;
  r.item = l->job->n_items + 7;
  put_result(&r, "for an item out of range");
  r = *base;
  r.pair_end += 1;
  put_result(&r, "with a wrong pair range");
  r = *base;
  r.yaw_end += 1;
  put_result(&r, "with a wrong yaw range");
  r = *base;
  ys__strlcpy(r.worker_id, "impostor/666", sizeof(r.worker_id));
  put_result(&r, "from an unknown worker");
  r = *base;
  r.seq += 1000000;
  put_result(&r, "for an assignment never made (sequence number)");
  r = *base;
  r.item = (a->item + 1) % l->job->n_items;
  const ys__range other = ys__cut_item(&l->cut, r.item);
  r.pair_begin = other.pair_begin;
  r.pair_end = other.pair_end;
  r.yaw_begin = other.yaw_begin;
  r.yaw_end = other.yaw_end;
  put_result(&r, "for an assignment never made (another item)");
  r = *base;
  r.seq = 5;
  put_result(&r, "answering an assignment from before the coordinator");
  r = *base;
  r.cells._length -= 1;
  put_result(&r, "with one cell too few");
  r = *base;
  r.reference._length = 0;
  put_result(&r, "without its reference");
  /* The first assignments of a job carry no reference (the coordinator
   * holds none yet): an answer computed "with the reference the assignment
   * carried" followed a forged assignment. */
  if (a->reference._length != 0)
    die("the first assignment seen carried a reference: pick another");
  r = *base;
  r.reference_given = true;
  put_result(&r, "computed with a reference its assignment did not carry");
  cells[1].power_ratio = NAN;
  r = *base;
  put_result(&r, "with a NaN cell and status 0");
  cells[1].power_ratio = 0.5;
  cells[2].status = 42;
  put_result(&r, "with an unknown cell status");
  cells[2].status = 0;
  const double power = ref[0].power;
  ref[0].power = INFINITY;
  put_result(&r, "with an infinite reference");
  ref[0].power = nextafter(power, INFINITY);
  put_result(&r, "with another reference (one bit off)");
  ref[0].power = power;
  r.compute_seconds = NAN;
  put_result(&r, "with a NaN compute time");
  r = *base;
  r.status = -7;
  put_result(&r, "with a failure status and values");
  /* A genuine result sent again, twice: duplicates, whichever copy comes first. */
  put_result(l->genuine, "replayed (1)");
  put_result(l->genuine, "replayed (2)");
}

/* The worker statuses a coordinator must refuse or see through, each once:
 * one row each, the field it spoils set on a plausible status. */
static void send_bad_statuses(const yawsweep_Assignment *a)
{
  static const struct {
    const char *id, *what;
    enum { PROTO, PID, NOVER, STATE, CAP, LOAD, PERIOD, BEAT, TOTALS, PLAIN } field;
    double v;
  } rows[] = {
      {"fake-protocol", "with protocol 99", PROTO, 99},
      {"fake\033[31mred", "with an escape sequence in its id", PLAIN, 0},
      {"fake-pid", "with pid -1", PID, -1},
      {"fake-version", "without a version", NOVER, 0},
      {"fake-state", "in state 7", STATE, 7},
      {"fake-capacity-0", "with capacity 0", CAP, 0},
      {"fake-capacity-huge", "with capacity 100000", CAP, 100000},
      {"fake-load", "with load 5 on capacity 1", LOAD, 5},
      {"fake-period", "with a NaN heartbeat period", PERIOD, NAN},
      {"fake-beat-0", "with heartbeat 0", BEAT, 0},
      {"fake-totals", "with negative compute time", TOTALS, -1},
  };
  yawsweep_WorkerStatus s;
  for (size_t i = 0; i < sizeof(rows) / sizeof(rows[0]); i++) {
    base_status(&s, rows[i].id);
    switch (rows[i].field) {
    case PROTO: s.protocol = (uint32_t)rows[i].v; break;
    case PID: s.pid = (int32_t)rows[i].v; break;
    case NOVER: s.version[0] = '\0'; break;
    case STATE: s.state = (int32_t)rows[i].v; break;
    case CAP: s.capacity = (uint32_t)rows[i].v; break;
    case LOAD: s.load = (uint32_t)rows[i].v; break;
    case PERIOD: s.heartbeat_period = rows[i].v; break;
    case BEAT: s.heartbeat = (uint64_t)rows[i].v; break;
    case TOTALS: s.compute_seconds = rows[i].v; break;
    case PLAIN: break;
    }
    put_status(&s, rows[i].what);
  }
  base_status(&s, a->worker_id);
  s.pid = 1;
  ys__strlcpy(s.host, "elsewhere", sizeof(s.host));
  s.heartbeat = 1u << 30;
  put_status(&s, "claiming a live worker's id");
  base_status(&s, GHOST);
  s.heartbeat = 5;
  put_status(&s, "of the ghost with its heartbeat going backwards");
}

/* To the real worker: an item outside the grid with four billion pairs. */
static void send_bad_assignment(const learned *l)
{
  yawsweep_Assignment bad = *l->a;
  bad.item = l->job->n_items + 3;
  bad.pair_begin = 0;
  bad.pair_end = 4000000000u;
  bad.seq = l->a->seq + 2000000;
  ys__strlcpy(bad.coordinator_id, "hostile", sizeof(bad.coordinator_id));
  if (dds_write(w_assign, &bad) < 0)
    die("writing the bad assignment");
  printf("hostile: assignment to %s for item %u, pairs 0..4000000000\n", bad.worker_id,
         (unsigned)bad.item);
}

static int take_over(void *arg, const void *sample, const dds_sample_info_t *si)
{
  (void)sample;
  if (si->instance_state != DDS_ALIVE_INSTANCE_STATE)
    *(int *)arg = 1;
  return 0;
}

/* The attack (hostile.sh): learn, send every forgery, then the ghost keeps
 * beating (and holding on to what it is given) until the job is over or the
 * time is up. */
static int attack_main(const char *job_id, double timeout)
{
  /* The ghost is on the bus before the coordinator hands anything out. */
  ghost_heartbeat();
  learned l;
  learn(job_id, timeout, &l);
  yawsweep_Cell *ref, *cells;
  const yawsweep_Result base = forgery_base(&l, &ref, &cells);
  send_bad_results(&l, &base, ref, cells);
  send_bad_statuses(l.a);
  send_bad_assignment(&l);
  if (dds_wait_for_acks(w_result, DDS_SECS(10)) < 0 ||
      dds_wait_for_acks(w_status, DDS_SECS(10)) < 0 ||
      dds_wait_for_acks(w_assign, DDS_SECS(10)) < 0)
    die("not everything was acknowledged");
  printf("hostile: sent %u results and %u statuses, all acknowledged\n", n_results, n_statuses);
  int over = 0;
  wait_until(r_job, take_over, &over, &over, timeout);
  printf("hostile: %s\n", over ? "the job is over" : "time is up");
  free(ref);
  free(cells);
  ys__bus_close(&bus);
  return 0;
}

/* The readers and writers of everything but --forge and --blind. Our own
 * Result reader must not match our own writer. */
static void open_endpoints(void)
{
  w_assign = ys__writer(&bus, YS__T_ASSIGN);
  r_job = ys__reader(&bus, YS__T_JOB, 0);
  r_assign = ys__reader_keep_all(&bus, YS__T_ASSIGN, 4096);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
  r_result = dds_create_reader(bus.participant, ys__topic_entity(&bus, YS__T_RESULT), q, NULL);
  dds_delete_qos(q);
  if (w_result < 0 || w_status < 0 || w_assign < 0 || r_job < 0 || r_assign < 0 || r_result < 0)
    die("cannot create readers and writers");
}

/* --count-results: a late joiner's transient-local Result reader gets every
 * Result instance a live writer still has registered. After `timeout` s,
 * prints how many of the job's instances are alive, and how many Result
 * writers the reader matched (so that 0 alive means something). */
static int count_results_main(const char *job_id, double timeout)
{
  dds_entity_t r = ys__reader_keep_all(&bus, YS__T_RESULT, 1 << 20);
  if (r < 0)
    die("cannot create the result reader");
  ys__sleep(timeout);
  static uint8_t seen[1 << 16];
  unsigned alive = 0;
  for (;;) {
    void *buf[64] = {NULL};
    dds_sample_info_t si[64];
    const dds_return_t n = dds_take_mask(
        r, buf, si, 64, 64, DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
    if (n <= 0)
      break;
    for (dds_return_t i = 0; i < n; i++) {
      const yawsweep_Result *x = buf[i];
      if (si[i].valid_data && strcmp(x->job_id, job_id) == 0 && x->item < sizeof(seen) &&
          !seen[x->item]) {
        seen[x->item] = 1;
        alive++;
      }
    }
    dds_return_loan(r, buf, n);
  }
  dds_subscription_matched_status_t m;
  if (dds_get_subscription_matched_status(r, &m) < 0)
    die("cannot read the matched status");
  printf("alive results of %s: %u (from %u result writers)\n", job_id, alive,
         (unsigned)m.current_count);
  return 0;
}

typedef struct hostile_opts {
  const char *job_id, *refuse;
  double timeout;
  int forge, blind, forge_refs, count_results;
} hostile_opts;

#define HO(m) offsetof(hostile_opts, m)

static const ys__opt HOSTILE_OPTS[] = {
    {.name = "job",
     .kind = YS__OPT_STRING,
     .off = HO(job_id),
     .lo = 1,
     .arg = "ID",
     .help = "the job to attack (needed)"},
    {.name = "timeout",
     .kind = YS__OPT_DOUBLE,
     .off = HO(timeout),
     .lo = 0,
     .hi = 3600,
     .arg = "S",
     .help = "how long each wait may take",
     .dflt = "20",
     .has_def = 1,
     .def = 20},
    {.name = "refuse",
     .kind = YS__OPT_STRING,
     .off = HO(refuse),
     .lo = 1,
     .arg = "WORKER",
     .help = "a job WORKER must refuse, and an assignment of it"},
    {.name = "forge",
     .kind = YS__OPT_FLAG,
     .off = HO(forge),
     .help = "try the writers of coordinators and servers"},
    {.name = "blind",
     .kind = YS__OPT_FLAG,
     .off = HO(blind),
     .help = "send what can be guessed without seeing the bus"},
    {.name = "count-results",
     .kind = YS__OPT_FLAG,
     .off = HO(count_results),
     .help = "join late and print how many Result instances of the job are\nalive on the bus "
             "(their writers keep them until the job ends)"},
    {.name = "forge-references",
     .kind = YS__OPT_FLAG,
     .off = HO(forge_refs),
     .help = "republish assignments with a made-up reference"},
};

static const ys__verb_spec HOSTILE_SPEC = {
    .verb = "hostile",
    .usage = "usage: hostile --job ID [--timeout S] [--refuse WORKER | --forge | --blind |\n"
             "               --forge-references] [DDS options]\n\n"
             "The hostile publisher of the service tests (hostile.c).\n\noptions:\n",
    .opts = YS__OPT_ROWS(HOSTILE_OPTS),
    .bus = 1,
};

int main(int argc, char **argv)
{
  hostile_opts h = {0};
  ys__dds_opts o;
  ys__dds_opts_init(&o);
  o.role = "worker";
  int first;
  const int prc = ys__opts_parse(&HOSTILE_SPEC, argc, argv, &h, &o, &first);
  if (prc != 0)
    return prc < 0 ? 0 : prc;
  if (h.job_id == NULL || first < argc) {
    ys__opts_help(&HOSTILE_SPEC, stderr);
    return 2;
  }
  setvbuf(stdout, NULL, _IOLBF, 0);
  ys_diag d;
  ys_diag_clear(&d);
  if (ys__bus_open(&bus, &o, "yawsweep hostile test publisher", &d) != YS_OK) {
    char msg[1400];
    fprintf(stderr, "hostile: %s\n", ys_diag_format(&d, msg, sizeof(msg)));
    die("cannot join the bus");
  }
  if (h.forge)
    return forge_main(h.job_id);
  if (h.count_results)
    return count_results_main(h.job_id, h.timeout);
  w_result = ys__writer(&bus, YS__T_RESULT);
  w_status = ys__status_writer(&bus, 1.0);
  if (h.blind) {
    if (w_result < 0 || w_status < 0)
      die("cannot create the result and status writers");
    return blind_main(h.job_id, h.timeout);
  }
  open_endpoints();
  if (h.refuse != NULL)
    return refuse_main(h.job_id, h.refuse, h.timeout);
  if (h.forge_refs)
    return forge_refs_main(h.job_id, h.timeout);
  return attack_main(h.job_id, h.timeout);
}
