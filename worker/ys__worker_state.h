/* ys__worker_state.h: the worker's state (worker.c: jobs, assignments,
 * heartbeat, the main loop) as its compute threads (compute.c) see it. Not
 * for other folders: they have ys__worker.h. */
#ifndef YS__WORKER_STATE_H
#define YS__WORKER_STATE_H

#include <pthread.h>
#include <stdint.h>

#include "yawsweep/rotor.h"
#include "yawsweep/sweep.h"
#include "ys__participant.h"
#include "ys__worker.h"

#define WHO           "worker"
#define TAKE_BATCH    16
#define PENDING_LIMIT 60.0 /* s an assignment may wait for its job to arrive */
#define MAX_THREADS   256

/* WI_SETTLED: the result was acknowledged (or the item withdrawn); it stays
 * registered until the job ends. */
enum { WI_PENDING_JOB, WI_QUEUED, WI_RUNNING, WI_PUBLISHED, WI_SETTLED };

typedef struct wjob {
  struct wjob *next;
  char id[128];
  uint64_t hash;
  ys_job job;
  ys_rotor *rotor;
  ys__cut cut; /* how the coordinator cuts the grid */
  /* A job cut into yaw runs: each pair's aligned reference once known (from
   * an assignment, or solved here for the first run of the pair this worker
   * got), so that it is solved at most once per worker and pair. Guarded by
   * the worker's lock. NULL for a job of whole pairs. */
  uint8_t *ref_known;
  yawsweep_Cell *ref;
  int refs; /* compute threads using it */
  int gone; /* the job instance went away: free when refs reaches 0 */
} wjob;

typedef struct witem {
  struct witem *next;
  int state;
  int withdrawn;
  char job_id[128];
  uint64_t job_hash;
  wjob *job; /* NULL while WI_PENDING_JOB */
  uint32_t item, pair_begin, pair_end, yaw_begin, yaw_end;
  int have_ref;      /* a yaw run's assignment brought the pair's reference */
  yawsweep_Cell ref; /* (guarded by the worker's lock, as seq) */
  /* Assigned again while computing, under another cut of the job (a
   * coordinator that took the job over cut it otherwise): the range, seq and
   * reference to compute next. */
  int rerun;
  struct {
    uint32_t pair_begin, pair_end, yaw_begin, yaw_end;
    uint64_t seq;
    int have_ref;
    yawsweep_Cell ref;
  } again;
  uint64_t seq;
  double t_received;
  dds_instance_handle_t result_ih;
} witem;

typedef struct worker {
  const ys__worker_opts *o;
  ys__bus bus;
  char id[64], host[64];
  dds_entity_t r_job, r_assign, w_status, w_result, t_assign;
  dds_entity_t ws, guard, rc_job, rc_assign;
  pthread_mutex_t lock;
  pthread_cond_t cond;
  wjob *jobs;
  witem *items;
  int quit, stopping;
  unsigned running;
  uint64_t heartbeat, items_done, points_done;
  /* Aligned references of yaw runs: solved here, given with the assignment,
   * kept from an earlier run of the same pair. */
  uint64_t refs_solved, refs_given, refs_kept;
  /* The compute threads' ys_sweep_memo figures, summed as each thread ends. */
  ys_sweep_memo_stats reuse;
  double compute;
  pthread_t *threads;
  unsigned n_threads;
  /* Jobs this worker could not take (bad turbine, hash mismatch, other
   * protocol), so that their assignments are answered with a refusal
   * instead of waiting forever. */
  struct {
    char id[128];
    uint64_t hash;
    int status;
  } refused[16];
  unsigned n_refused;
} worker;

/* (w->lock held) Unlinks and frees an item; places an item in the queue
 * (0: it does not fit its job); drops an assignment (linked: it is in the
 * list); frees the jobs that are over and no longer used. */
void ys__w_item_unlink_free(worker *w, witem *it);
int ys__w_item_place(worker *w, witem *it);
void ys__w_assignment_drop(worker *w, witem *it, int linked);
void ys__w_jobs_reap(worker *w);
/* (w->lock held) Unregisters the item's Result instance, if it has one. */
void ys__w_result_unregister(worker *w, witem *it);

/* The head of item it's Result: which item, job and worker, answering
 * assignment seq, with the item's ranges and status (no values). */
void ys__w_result_init(const worker *w, const witem *it, uint64_t seq, int32_t status,
                       yawsweep_Result *r);

/* A compute thread: takes queued items until the worker quits (compute.c). */
void *ys__w_compute_main(void *arg);

#endif
