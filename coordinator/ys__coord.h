/* ys__coord.h: the coordinator's state and the functions its files share,
 * in labelled sections as libuv's internal.h: jobs (jobs.c), the ledger of
 * accepted results in the journal (ledger.c), the worker registry and
 * liveness (workers.c), dispatch and flow control (dispatch.c), result
 * checks (results.c) and progress reporting (progress.c); coordinator.c
 * runs the loop. Used inside coordinator/ only: the rest of the service sees
 * ys__coordinator.h. */
#ifndef YS__COORD_H
#define YS__COORD_H

#include <limits.h>
#include <stdint.h>

#include "ys__bus.h"
#include "ys__coordinator.h"
#include "ys__journal.h"
#include "ys__participant.h"
#include "ys__rate.h"
#include "ys__service.h"
#include "ys__tablebus.h"

#define YS__COORD_WHO  "coordinator"
#define YS__N_ATTEMPTS 4  /* assignments remembered per item, for validating late results */
#define YS__TAKE_BATCH 16 /* samples taken per dds_take */

enum { YS__ITEM_PENDING = 0, YS__ITEM_ASSIGNED = 1, YS__ITEM_DONE = 2 };

/* Why a result was rejected, one row each: YS__RR_<SYM> and the phrase
 * that names it in the log, the Progress sample's rejections ("result:
 * ...") and the job's summary. */
#define YS__RR_MAP(X)                                                                              \
  X(HASH, "job hash differs from the job's")                                                       \
  X(ITEM, "item out of range")                                                                     \
  X(PAIRS, "pair range does not match the item")                                                   \
  X(YAWS, "yaw range does not match the item")                                                     \
  X(WORKER, "from an unknown worker")                                                              \
  X(NOT_ASSIGNED, "item was not assigned to that worker")                                          \
  X(STALE, "answers an assignment older than this coordinator")                                    \
  X(REF_LEN, "reference length does not match the pairs")                                          \
  X(CELL_LEN, "cell count does not match the pairs x yaw x gain")                                  \
  X(STATUS, "item status neither 0 nor a refusal")                                                 \
  X(TIME, "compute time not finite or negative")                                                   \
  X(REF_VALUE, "reference neither finite nor an explicit failure")                                 \
  X(REF_DIFFERS, "reference differs from the pair's, bit for bit")                                 \
  X(REF_NOT_SENT, "computed with a reference the assignment did not carry")                        \
  X(CELL_STATUS, "a cell has an unknown status code")                                              \
  X(CELL_VALUE, "a cell is neither finite nor an explicit failure")

/* Why a worker status was rejected ("status: ..."), the same way. */
#define YS__RS_MAP(X)                                                                              \
  X(PROTOCOL, "protocol version differs")                                                          \
  X(ID, "worker id empty or not printable")                                                        \
  X(PID, "pid not positive")                                                                       \
  X(TEXT, "version or host not printable")                                                         \
  X(STATE, "unknown state")                                                                        \
  X(CAPACITY, "capacity outside 1..256")                                                           \
  X(LOAD, "load or queue implausible")                                                             \
  X(PERIOD, "heartbeat period outside (0, 60] s")                                                  \
  X(HEARTBEAT, "heartbeat counter zero")                                                           \
  X(TOTALS, "totals not finite or negative")                                                       \
  X(BACKWARDS, "heartbeat counter went backwards")                                                 \
  X(CONFLICT, "worker id in use by another live process")                                          \
  X(TOO_MANY, "too many workers")

#define YS__RR_ENUM(sym, text) YS__RR_##sym,
#define YS__RS_ENUM(sym, text) YS__RS_##sym,
enum { YS__RR_MAP(YS__RR_ENUM) YS__RR_COUNT };
enum { YS__RS_MAP(YS__RS_ENUM) YS__RS_COUNT };
#undef YS__RR_ENUM
#undef YS__RS_ENUM
extern const char *const ys__rr_text[YS__RR_COUNT];
extern const char *const ys__rs_text[YS__RS_COUNT];

/* A count with rate-limited logging. */
typedef struct ys__counter {
  uint64_t n;        /* total */
  uint64_t n_logged; /* total at the last report */
  double t_log;      /* when that was */
} ys__counter;

typedef struct ys__citem {
  uint8_t state;
  uint8_t n_att;            /* attempts so far (att[] holds the last YS__N_ATTEMPTS) */
  int32_t worker;           /* current assignee, -1 */
  uint64_t seq;             /* the current assignment's */
  double t_assigned;        /* when it was handed out */
  dds_instance_handle_t ih; /* the current Assignment instance */
  int32_t ih_worker;        /* the slot of the worker that instance names, */
  uint32_t ih_gen;          /* and that slot's generation then (ys__cworker.gen) */
  struct {
    int32_t worker;
    uint64_t seq;
    uint8_t ref_sent; /* the assignment carried the pair's reference */
  } att[YS__N_ATTEMPTS];
} ys__citem;

typedef struct ys__cjob {
  ys_job job;
  ys_table table;
  int have_table;
  char output[PATH_MAX];
  char csv[PATH_MAX];
  char journal_path[PATH_MAX];
  ys__journal *journal; /* NULL = none */
  unsigned char *jbuf;  /* encoding buffer for journal records */
  size_t jbuf_cap;
  /* The open journal group (ledger.c): results accepted into the table and
   * added to the journal's open transaction, not yet committed, so not yet
   * acknowledged (their assignments are disposed at the commit). */
  struct ys__gpend *group;
  size_t n_group, cap_group;
  double t_group;          /* when its first result came */
  uint64_t journal_groups; /* groups committed */
  uint64_t journal_puts;   /* results journaled (committed) */
  double journal_seconds;  /* wall time in the journal: adding and committing */
  double journal_cpu;      /* the coordinator thread's CPU time in it */
  uint64_t hash;
  uint32_t ppi; /* --pairs-per-item */
  uint32_t n_pairs, points_per_pair;
  ys__cut cut;      /* how the grid is cut into items: decided just before publication */
  uint32_t n_items; /* cut.n_items; 0 until the cut is made */
  ys__citem *items;
  ys_cell *scratch; /* one pair's cells, for ys_table_set_yaws */
  /* What the journal held when the coordinator started, per (pair, yaw), until
   * the cut turns it into done items; NULL when the journal held nothing. */
  uint8_t *covered;
  uint32_t journal_records;
  int journal_resumed; /* the journal existed: ys__jobs_cut says what it held */
  rate_window rate;    /* points computed by this run, for points/s and the ETA */
  uint32_t next_fresh;
  uint32_t *retry;
  uint32_t n_retry;
  uint32_t items_done, in_flight;
  uint32_t journaled;  /* items already done in the journal at start */
  uint32_t reassigned; /* items given back to the queue */
  uint32_t timed_out;  /* of which because of the item timeout */
  uint64_t points_total, points_done, points_failed, points_journaled, failed_journaled;
  uint64_t points_flagged, flagged_journaled; /* done, solved, with an envelope flag */
  uint64_t duplicate, late, refusals;
  int journal_created; /* this process made the journal file */
  int journal_busy;    /* another process holds the journal: this coordinator is standby */
  int done_elsewhere;  /* finished by another coordinator while this one stood by */
  ys__counter rej[YS__RR_COUNT];
  double t_start, t_done, compute;
  double t_drained;           /* when the last item to hand out was handed out (0: not yet) */
  double cpu_start, cpu_done; /* this process's CPU seconds at t_start and t_done */
  int clock_started;          /* t_start is the first assignment (until then, the publication) */
  double t_gate;              /* when it first had a ready worker while waiting to start */
  int start_logged;           /* it started without the expected workers, and said so */
  double slowest;             /* s, longest assignment-to-acceptance time seen */
  int state;                  /* yawsweep_JOB_* */
  dds_instance_handle_t job_ih;
  double t_progress;
  /* Hot standby without shared storage (follow.c). follow: this job is
   * followed, not run: the lead coordinator's results go into this
   * coordinator's own journal and table, nothing is handed out. */
  int follow;
  char lead[64];       /* the coordinator followed ("" = none seen yet) */
  int lead_gone;       /* its ServiceStatus went (died, left) or it gave the job up */
  double t_lead_beat;  /* when its last ServiceStatus beat came */
  uint64_t lead_beat;  /* and that beat's counter */
  double t_follow;     /* when following started */
  double t_announced;  /* last time an active coordinator announced this job */
  uint32_t followed;   /* results journaled while following */
  uint32_t unfollowed; /* results held for an assignment never seen, then dropped */
  /* Two active coordinators of the job (a partition healed): the rival's
   * id, its points done as its last Progress said, and when that came. */
  char rival[64];
  uint64_t rival_done; /* points */
  double t_rival, t_conflict;
  int finish_deferred; /* all items in, but a rival is active: not finished yet */
} ys__cjob;

typedef struct ys__cworker {
  int used;     /* the slot holds a worker */
  uint32_t gen; /* counts the workers this slot has held */
  char id[64];
  char host[64];
  int32_t pid;
  int alive, ready, suspended;
  double t_suspended;   /* when it was suspended (an item of it timed out) */
  double *refuse_until; /* per job: no items of it before this time */
  uint32_t capacity, in_flight;
  double last_seen, lost_at, period;
  uint64_t heartbeat;
  uint64_t items, points, timeouts;
  double compute;
  double t_last_result; /* when its last result was accepted, */
  size_t last_job;      /* and for which job (index in ys__coord.jobs) */
  /* Its participant (that of its status writer), and whether that has
   * readers matched with this coordinator's Job and Assignment writers: an
   * item handed to it now reaches it with the job. */
  dds_guid_t participant;
  int have_participant, reachable;
} ys__cworker;

typedef struct ys__coord {
  const ys__coord_opts *o;
  ys__bus bus;
  ys__svc svc;         /* our ServiceStatus, and the other services' */
  int standby;         /* waiting for a journal another coordinator holds */
  double t_wall_start; /* s since the epoch when this coordinator started */
  dds_entity_t w_job, w_assign, w_progress, r_status, r_result, r_progress;
  ys__table_pub table_pub; /* the Table header and TableChunk writers */
  dds_entity_t ws, guard, rc_status, rc_result;
  ys__cjob *jobs;
  size_t n_jobs, rr_job;
  ys__cworker *workers;
  size_t n_workers, cap_workers, rr_worker;
  char id[64];
  uint64_t seq, seq_base;
  uint64_t other_job; /* results for jobs this coordinator does not run */
  uint32_t workers_lost;
  uint64_t mem_committed; /* memory estimates of the jobs read so far, bytes */
  ys__counter srej[YS__RS_COUNT];
  int bar, bar_drawn;
  double t_bar, t_scan;
  rate_window rate; /* all jobs together, for the progress bar */
  int reach_dirty;  /* a worker joined: ys__workers_update_reach looks again */
  /* follow.c: the other coordinators' Jobs and Assignments (never our own),
   * the highest assignment sequence number seen from them, and results that
   * came before the assignment they answer (held for a moment). */
  dds_entity_t r_job, r_assign, r_table;
  uint64_t seq_seen;
  struct ys__held *held;
  size_t n_held, cap_held;
} ys__coord;

/* Log lines and errors of the coordinator: the progress bar is cleared
 * first, so that a line never lands in the middle of it. */
#define YS__LOG(c, level, ...)                                                                     \
  do {                                                                                             \
    if ((level) <= ys__verbosity) {                                                                \
      ys__progress_bar_clear(c);                                                                   \
      ys__log((level), YS__COORD_WHO, __VA_ARGS__);                                                \
    }                                                                                              \
  } while (0)
#define YS__ERR(c, ...)                                                                            \
  do {                                                                                             \
    ys__progress_bar_clear(c);                                                                     \
    ys__err(YS__COORD_WHO, __VA_ARGS__);                                                           \
  } while (0)

/* ---- jobs (jobs.c) ---- */

/* Reads and checks a job (NULL file: the demo), runs the pre-flight, makes
 * its table and opens its journal, taking back what the journal holds.
 * Logs why it fails. @retval YS_OK or the failure's ys_status */
int ys__jobs_prepare(ys__coord *c, ys__cjob *j, const char *file);
/* Cuts the job into items for `slots` compute threads (--yaws-per-item, or
 * the automatic rule: pairs cut into yaw runs when the job has fewer than
 * YS__SPLIT_ITEMS_PER_SLOT pairs per slot) and marks done the items the
 * journal holds. Logs why it fails. @retval YS_OK, YS_ERR_RANGE, YS_ERR_NOMEM */
int ys__jobs_cut(ys__coord *c, ys__cjob *j, uint32_t slots);
/* The same with the cut given (pairs and yaws per item, 0 = whole pairs):
 * a standby adopts the cut of the coordinator it follows. */
int ys__jobs_cut_as(ys__coord *c, ys__cjob *j, uint32_t ppi, uint32_t ypi);
/* Whether a job needs the number of compute slots to be cut (then the
 * coordinator waits a moment for the workers' statuses before cutting). */
int ys__jobs_cut_wants_slots(const ys__coord *c, const ys__cjob *j);
void ys__jobs_free(ys__coord *c, ys__cjob *j);
/* Publishes the Job sample. @retval YS_OK, YS_ERR_NOMEM, YS_ERR_RANGE, YS_ERR_DDS */
int ys__jobs_publish(ys__coord *c, ys__cjob *j);
/* Writes the Job sample again (no log, the job's clock untouched).
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_RANGE, YS_ERR_DDS */
int ys__jobs_rewrite(ys__coord *c, ys__cjob *j);
/* The job of that id, NULL if this coordinator does not run it. */
ys__cjob *ys__jobs_find(ys__coord *c, const char *id);
/* Every item is in: writes the table files, removes the journal, publishes
 * the table and the final progress. */
void ys__jobs_finish(ys__coord *c, ys__cjob *j);
/* The job cannot go on (e.g. the journal cannot be written). */
void ys__jobs_fail(ys__coord *c, ys__cjob *j, const char *why);
/* Stopped by a signal: every running job is withdrawn, its journal kept. */
void ys__jobs_cancel_all(ys__coord *c);
int ys__jobs_all_finished(const ys__coord *c);
/* The pair's reference as the job's table holds it, as a Cell (ratios 1
 * when solved, NaN when not); 0 when the table has none yet. */
int ys__jobs_ref(const ys__cjob *j, uint32_t pair, yawsweep_Cell *out);

/* ---- the ledger: accepted results in the journal (ledger.c) ---- */

/* Opens (or creates) the job's journal and takes back what it holds: the
 * table gets every record, j->covered what they cover (ys__jobs_cut turns
 * that into done items).
 * @retval YS_OK, YS_ERR_MISMATCH, YS_ERR_IO, YS_ERR_NOMEM, YS_ERR_PARSE
 * @retval YS__LEDGER_BUSY another process holds it (logged only with
 *         --no-standby; otherwise this coordinator waits as standby) */
#define YS__LEDGER_BUSY 1
int ys__ledger_open(ys__coord *c, ys__cjob *j);
/* Adds an accepted result to the job's open journal group: one record per
 * pair (per yaw run for a job cut into yaw runs). It is durable, and its
 * assignment is disposed (the worker told), only when the group is
 * committed (ys__ledger_flush); `worker` is the sender's slot, `late` whether
 * it answers an earlier assignment. Without a journal the result is
 * acknowledged at once.
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_IO */
int ys__ledger_put(ys__coord *c, ys__cjob *j, const yawsweep_Result *r, int32_t worker, int late);
/* Whether the open group is due: --journal-group results, or
 * --journal-group-ms since its first result. */
int ys__ledger_due(const ys__coord *c, const ys__cjob *j, double now);
/* Commits the open group in one transaction, then acknowledges its results
 * (disposes their assignments) and logs each one as journaled. A failure is
 * logged (naming the journal) and drops the group: the caller fails the job.
 * @retval YS_OK (also: nothing open), YS_ERR_IO, YS_ERR_NOMEM */
int ys__ledger_flush(ys__coord *c, ys__cjob *j);
/* Commits every running job's group that is due; a job whose journal
 * cannot be written fails. */
void ys__ledger_tick(ys__coord *c, double now);
/* Closes the journal, committing the open group first;
 * removes the file when remove_it (or when this run created it and never
 * wrote a record). */
void ys__ledger_close(ys__coord *c, ys__cjob *j, int remove_it);

/* ---- hot standby without shared storage (follow.c) ---- */

/* Creates the Job and Assignment readers of other coordinators' samples
 * and hooks the ServiceStatus peers. @retval YS_OK, YS_ERR_DDS */
int ys__follow_open(ys__coord *c);
/* Puts every running job in follow mode (--standby). */
void ys__follow_start(ys__coord *c);
/* One turn of the loop: takes the other coordinators' Jobs, Assignments and
 * Progress, journals what a followed job's lead has assigned and its
 * workers answer, takes over a job whose lead has gone, and for a job this
 * coordinator runs, applies the rule for two actives (ys__follow_hold). */
void ys__follow_tick(ys__coord *c, double now);
/* Whether a job this coordinator runs must not hand out items or finish
 * now: another active coordinator runs it too, and the two have not yet
 * settled which one steps down. */
int ys__follow_hold(const ys__coord *c, const ys__cjob *j, double now);
/* A Result for a followed job: checked like any other, journaled and
 * stored when it answers an assignment of the lead (or of this
 * coordinator, before it stepped down); held for a moment when that
 * assignment has not been seen yet. */
void ys__follow_result(ys__coord *c, ys__cjob *j, const yawsweep_Result *r);
/* What ys__follow_tick does with one sample of each kind (also the entry
 * points of the DDS fuzz targets, fuzz/fuzz_dds_*.c): valid and alive are
 * the sample's valid_data and whether its instance is alive. */
void ys__follow_job_sample(ys__coord *c, const yawsweep_Job *s, int valid, int alive);
void ys__follow_assignment_sample(ys__coord *c, const yawsweep_Assignment *a, int valid, int alive);
void ys__follow_progress_sample(ys__coord *c, const yawsweep_Progress *p, int valid, double now);
/* A Table header: a followed job whose table (same job hash and points) is
 * on the bus was finished elsewhere. */
void ys__follow_table_sample(ys__coord *c, const yawsweep_Table *t, int valid);
/* A ServiceStatus sample of another service (the ys__svc peer hook; arg is
 * the ys__coord). */
void ys__follow_svc_peer(void *arg, const yawsweep_ServiceStatus *p, const dds_sample_info_t *si);
/* Every job follows: the ServiceStatus says standby. */
int ys__follow_all(const ys__coord *c);
void ys__follow_free(ys__coord *c);

/* ---- workers: registry and liveness (workers.c) ---- */

ys__cworker *ys__workers_find(ys__coord *c, const char *id);
size_t ys__workers_live(const ys__coord *c);
/* Takes the WorkerStatus samples: joins, beats, departures and deaths. */
void ys__workers_take_status(ys__coord *c);
/* One WorkerStatus sample with valid data: checked, then a join, a beat
 * or a rejection (writer: its publication handle, for the participant). */
void ys__workers_status_sample(ys__coord *c, const yawsweep_WorkerStatus *s,
                               dds_instance_handle_t writer, double now);
/* Declares lost every worker past its heartbeat deadline. */
void ys__workers_check_deadlines(ys__coord *c);
/* After a change of the Job or Assignment writer's matched readers (a
 * status the waitset wakes on; reading it here resets it): which workers are
 * reachable (ys__cworker.reachable). ys__workers_take_status calls it. */
void ys__workers_update_reach(ys__coord *c);
/* Compute threads of the live, ready workers that are reachable (or whose
 * participant is unknown). */
uint32_t ys__workers_reachable_slots(const ys__coord *c);
/* The compute threads a job is cut for: --expect-workers, else those of
 * the live, ready workers. */
uint32_t ys__workers_cut_slots(const ys__coord *c);

/* ---- dispatch and flow control (dispatch.c) ---- */

/* Disposes and unregisters the item's current Assignment instance (by its
 * key, not its handle: see dispatch.c). */
void ys__dispatch_withdraw(ys__coord *c, const ys__cjob *j, ys__citem *it);
/* Unregisters it (and disposes it first when dispose is 1). */
void ys__dispatch_unregister(ys__coord *c, const ys__cjob *j, ys__citem *it, int dispose);
/* Puts an assigned item back in the queue. */
void ys__dispatch_requeue(ys__coord *c, ys__cjob *j, uint32_t k);
/* Puts every item of worker w back in the queue; returns how many. */
unsigned ys__dispatch_requeue_worker(ys__coord *c, ys__cworker *w);
/* Gives back the items that stayed too long with one worker. */
void ys__dispatch_check_items(ys__coord *c);
/* Hands out items to the workers with room for them. */
void ys__dispatch_schedule(ys__coord *c);

/* ---- result checks (results.c) ---- */

/* Takes the Result samples: checks, accepts, counts duplicates and refusals. */
void ys__results_take(ys__coord *c);
/* What ys__results_take does with one sample of a job this coordinator
 * runs or follows (for a followed job: journaled and stored, nothing
 * acknowledged). held: a second look at a sample that came before its
 * assignment: 1 returns YS__RR_NOT_ASSIGNED / YS__RR_WORKER instead of counting
 * them. @retval 0 used or counted, or that reason */
int ys__results_one(ys__coord *c, ys__cjob *j, const yawsweep_Result *r, int held);
/* Counts and logs a rejected result (rate-limited). */
void ys__results_reject(ys__coord *c, ys__cjob *j, int reason, const yawsweep_Result *r);
/* A cell is a known status and, when solved, finite values (a reference
 * cell has no ratios). */
int ys__results_cell_ok(const yawsweep_Cell *x, int reference);
/* The pair's reference as the table holds it, as a Cell (ratios 1 when
 * solved, NaN when not); 0 when the table has none yet. */
int ys__results_table_ref(const ys__cjob *j, uint32_t pair, yawsweep_Cell *out);

/* ---- progress (progress.c) ---- */

/* Counts one and says whether to log it now: the first few of a reason,
 * then one report every few seconds; *more gets the number counted since
 * the previous report. */
int ys__progress_count(ys__counter *k, double now, uint64_t *more);
uint64_t ys__progress_sum(const ys__counter *k, size_t n);
void ys__progress_publish(ys__coord *c, ys__cjob *j);
/* Redraws the progress bar (at most every BAR_DT). */
void ys__progress_bar(ys__coord *c, double now);
/* The bar's text: "[####----]  45% 380/837 points  830.1 points/s  ETA 0:01
 * 2 workers", with "--" for a rate and "--:--" for an ETA not known (NaN). */
void ys__progress_line(char *buf, size_t n, uint64_t done, uint64_t total, double rate, double eta,
                       size_t live, uint64_t rejected);
void ys__progress_bar_clear(ys__coord *c);
/* The summary of a finished job, and the per-reason rejection counts. */
void ys__progress_job_summary(ys__coord *c, const ys__cjob *j);
void ys__progress_log_status_rejections(ys__coord *c);

#endif
