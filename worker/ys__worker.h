/* ys__worker.h: the worker library (yawsweep_worker): `yawsweep worker` and
 * the standalone yawsweep-worker. It learns jobs and assignments from the
 * bus, computes them with libcore and answers; it links libcore and the bus
 * contract only (no journal, no SQLite, no NetCDF writer of its own). */
#ifndef YS__WORKER_H
#define YS__WORKER_H

#include <pthread.h>

#include "ys__bus.h"

/* What the simulated workers of a load generator (loadgen.c) measure,
 * together: the seconds a compute slot waited between the end of one item
 * and the start of the next (0 when the next was queued already), and the
 * seconds from a coordinator's write of an assignment to its receipt. */
typedef struct ys__wsamples {
  double *v;
  size_t n, cap;
} ys__wsamples;
typedef struct ys__wembed {
  pthread_mutex_t lock; /* guards everything below */
  pthread_cond_t cond;  /* broadcast when opened is set */
  int opened;           /* 1 the worker's bus is open, -1 it could not open it */
  dds_entity_t guard;   /* the worker's waitset guard: set it to stop the worker */
  ys__wsamples gap, delivery;
  uint64_t results;       /* results published */
  double t_first, t_last; /* ys__now() of the first and last */
} ys__wembed;

typedef struct ys__worker_opts {
  ys__dds_opts dds;
  const char *id;     /* NULL = host/pid */
  unsigned threads;   /* compute threads (capacity) */
  double heartbeat;   /* s */
  double liveliness;  /* s, AUTOMATIC liveliness lease offered on WorkerStatus */
  double item_delay;  /* s of sleep before each item (tests of late joiners) */
  double drain;       /* s to let running items finish on SIGTERM */
  int no_speed_reuse; /* 1: no ys_sweep_memo in the compute threads (the same cells) */
  /* the host-shared root-table cache (yawsweep/rotor.h): its folder (NULL:
   * ys_table_cache_default_dir), its budget in bytes (0: the default), or
   * off (the same tables) */
  const char *table_cache;
  uint64_t table_cache_max;
  int no_table_cache;
  /* NULL, or this worker is one of many in the process (the load
   * generator): no signal handling of its own (the process blocks the
   * signals and stops the worker by its guard; ys__stop_requested() still
   * says why) and its measurements go there (shared by all of them). */
  ys__wembed *embed;
} ys__worker_opts;

/* Runs the worker until SIGTERM, SIGINT or SIGHUP (worker.c).
 * @retval a process exit code: 0 left cleanly, 1 could not join the bus or
 *         start its threads */
int ys__worker_main(const ys__worker_opts *o);

/* Adds v to one of e's sample sets (takes e->lock). */
void ys__wembed_add(ys__wembed *e, ys__wsamples *set, double v);

/* The `loadgen` verb (loadgen.c): simulated workers for measuring a
 * coordinator (docs/performance.md). */
int ys_cli_loadgen(int argc, char **argv);

/* The `worker` verb (verb.c): argv[0] is the verb; handles --help.
 * @retval a process exit code: 0, 1 failure, 2 bad usage */
int ys_cli_worker(int argc, char **argv);

/* What the worker makes of an assignment's range under the cut it knows
 * (the checks of worker.c, for the DDS fuzz targets): 2 it fits (queued),
 * 1 plausible under another cut (waits for that Job sample), 0 dropped;
 * *ref_ok (NULL if not needed): the reference it carries is usable. */
int ys__worker_assignment_verdict(const ys__cut *cut, const yawsweep_Assignment *a, int *ref_ok);

#endif
