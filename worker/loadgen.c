/* loadgen.c: `yawsweep loadgen`: a load generator for measuring a
 * coordinator. One process runs many simulated workers, each the real
 * worker (worker.c) with a DDS participant, heartbeat, readers and writers
 * of its own, so that a coordinator sees as many workers as there would be
 * on a cluster; each item takes the time asked for (a sleep) and is then
 * computed for real, so the results pass every check and the table is the
 * clean one (a cheap job keeps that computation small: docs/performance.md,
 * "A coordinator for a thousand cores"). At SIGTERM it prints what its
 * workers measured. Several load generators in network namespaces stand
 * for several hosts (scripts/loadgen.sh). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ys__opt.h"
#include "ys__participant.h"
#include "ys__worker.h"

#define WHO         "loadgen"
#define MAX_WORKERS 2000

typedef struct loadgen_opts {
  ys__worker_opts w; /* each worker's (its id is set per worker) */
  unsigned workers;
  const char *prefix;
  const char *samples;
  double item_seconds;
} loadgen_opts;

#define L(m) offsetof(loadgen_opts, m)

static const ys__opt ROWS[] = {
    {.name = "workers",
     .kind = YS__OPT_UINT,
     .off = L(workers),
     .lo = 1,
     .hi = MAX_WORKERS,
     .arg = "K",
     .help = "simulated workers in this process, each a DDS participant",
     .dflt = "10",
     .has_def = 1,
     .def = 10},
    {.name = "threads",
     .kind = YS__OPT_UINT,
     .off = L(w.threads),
     .lo = 1,
     .hi = 256,
     .arg = "N",
     .help = "capacity of each (items at once)",
     .dflt = "1",
     .has_def = 1,
     .def = 1},
    {.name = "item-seconds",
     .kind = YS__OPT_DOUBLE,
     .off = L(item_seconds),
     .lo = 0,
     .hi = 3600,
     .arg = "S",
     .help = "time an item takes (a sleep; the item is then computed):\neach worker answers "
             "up to N/S items a second",
     .dflt = "0.1",
     .has_def = 1,
     .def = 0.1},
    {.name = "id-prefix",
     .kind = YS__OPT_STRING,
     .off = L(prefix),
     .lo = 1,
     .hi = 50,
     .arg = "NAME",
     .help = "worker ids are NAME-0, NAME-1, ...",
     .dflt = "sim-host/pid"},
    {.name = "samples",
     .kind = YS__OPT_STRING,
     .off = L(samples),
     .arg = "FILE",
     .help = "also write every measurement there at the end, one a line:\n'gap S' and "
             "'delivery S' (seconds)"},
    {.name = "heartbeat",
     .kind = YS__OPT_DOUBLE,
     .off = L(w.heartbeat),
     .lo = 0.05,
     .hi = 60,
     .arg = "S",
     .help = "status period of each worker in seconds",
     .dflt = "0.5",
     .has_def = 1,
     .def = 0.5},
    {.name = "liveliness",
     .kind = YS__OPT_DOUBLE,
     .off = L(w.liveliness),
     .lo = 0.1,
     .hi = 3600,
     .arg = "S",
     .help = "DDS liveliness lease of each worker's status",
     .dflt = "1",
     .has_def = 1,
     .def = YS__STATUS_LEASE},
};

static const ys__verb_spec SPEC = {
    .verb = "loadgen",
    .usage = "Usage: yawsweep loadgen [--workers K] [--item-seconds S] [options]\n"
             "Simulated workers for measuring a coordinator: K real workers in one process, each\n"
             "a DDS participant of its own, whose items take S seconds (a sleep, then the\n"
             "computation). Serves every job on the domain until SIGTERM or SIGINT, then prints\n"
             "the results published, the time a compute slot waited for its next item and the\n"
             "time an assignment took from the coordinator's write to its receipt (p50, p99).\n\n",
    .after = "Give it cheap jobs (the paper's model at a low resolution) so that the\n"
             "computation stays small against S. scripts/loadgen.sh runs load generators in\n"
             "network namespaces against one coordinator (docs/performance.md).\n",
    .opts = YS__OPT_ROWS(ROWS),
    .bus = 1,
};

typedef struct sim {
  ys__worker_opts o;
  char id[64];
  pthread_t thread;
  int started;
  int rc;
} sim;

static void *sim_main(void *arg)
{
  sim *s = arg;
  s->rc = ys__worker_main(&s->o);
  return NULL;
}

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The q-quantile of the sorted v[0..n) (nearest rank), NAN when n = 0. */
static double quantile(const double *v, size_t n, double q)
{
  if (n == 0)
    return NAN;
  size_t k = (size_t)ceil(q * (double)n);
  return v[k == 0 ? 0 : k - 1];
}

/* The raw measurements into lo->samples. @retval 0, or 1 (said why) */
static int write_samples(const ys__wembed *e, const loadgen_opts *lo)
{
  FILE *f = fopen(lo->samples, "w");
  if (f == NULL) {
    ys__err(WHO, "%s: cannot write the samples: %s", lo->samples, strerror(errno));
    return 1;
  }
  for (size_t i = 0; i < e->gap.n; i++)
    fprintf(f, "gap %.9f\n", e->gap.v[i]);
  for (size_t i = 0; i < e->delivery.n; i++)
    fprintf(f, "delivery %.9f\n", e->delivery.v[i]);
  if (fclose(f) != 0) {
    ys__err(WHO, "%s: cannot write the samples: %s", lo->samples, strerror(errno));
    return 1;
  }
  return 0;
}

static void report(const ys__wembed *e, const loadgen_opts *lo, unsigned started, double cpu)
{
  qsort(e->gap.v, e->gap.n, sizeof(double), cmp_double);
  qsort(e->delivery.v, e->delivery.n, sizeof(double), cmp_double);
  /* From about the first assignment (the first result less one item's
   * time) to the last result: N / (span + S); (N - 1) / span would count
   * the first wave of K results as if they took no time. */
  const double span = e->results > 0 ? e->t_last - e->t_first : 0;
  const double rate = e->results > 0 && span + lo->item_seconds > 0
                          ? (double)e->results / (span + lo->item_seconds)
                          : 0;
  /* One line a reader can take apart (scripts/loadgen.sh does). */
  printf("loadgen: workers %u threads %u item_seconds %g results %" PRIu64
         " t_first %.6f t_last %.6f span_s %.3f results_per_s %.1f gap_p50_ms %.3f gap_p99_ms %.3f "
         "gaps %zu "
         "delivery_p50_ms %.3f delivery_p99_ms %.3f deliveries %zu cpu_s %.3f\n",
         started, lo->w.threads, lo->item_seconds, e->results, e->t_first, e->t_last, span, rate,
         1e3 * quantile(e->gap.v, e->gap.n, 0.5), 1e3 * quantile(e->gap.v, e->gap.n, 0.99),
         e->gap.n, 1e3 * quantile(e->delivery.v, e->delivery.n, 0.5),
         1e3 * quantile(e->delivery.v, e->delivery.n, 0.99), e->delivery.n, cpu);
  fflush(stdout);
}

int ys_cli_loadgen(int argc, char **argv)
{
  loadgen_opts lo;
  memset(&lo, 0, sizeof(lo));
  ys__dds_opts_init(&lo.w.dds);
  lo.w.dds.role = "worker";
  int first, rc = ys__opts_parse(&SPEC, argc, argv, &lo, &lo.w.dds, &first);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if (first < argc)
    return ys__usage_error("loadgen", "unexpected argument '%s'", argv[first]);

  char prefix[52];
  if (lo.prefix != NULL) {
    ys__strlcpy(prefix, lo.prefix, sizeof(prefix));
  } else {
    char host[32];
    ys__hostname(host, sizeof(host));
    snprintf(prefix, sizeof(prefix), "sim-%s/%ld", host, (long)getpid());
  }
  lo.w.item_delay = lo.item_seconds;
  lo.w.drain = 2;

  ys__wembed e;
  memset(&e, 0, sizeof(e));
  pthread_mutex_init(&e.lock, NULL);
  pthread_cond_init(&e.cond, NULL);
  lo.w.embed = &e;

  sim *sims = calloc(lo.workers, sizeof(*sims));
  dds_entity_t *guards = calloc(lo.workers, sizeof(*guards));
  if (sims == NULL || guards == NULL) {
    ys__err(WHO, "out of memory for %u workers", lo.workers);
    free(sims);
    free(guards);
    return 1;
  }
  /* The signals go to a thread of the process's own (the workers have
   * none); the main thread polls for them. */
  ys__signals_block();
  if (ys__signals_start(0) != YS_OK) {
    ys__err(WHO, "cannot start the signal thread");
    free(sims);
    free(guards);
    return 1;
  }
  /* Quiet workers: K of them would say "ready" K times. */
  const int verbosity = ys__verbosity;
  if (ys__verbosity < 2)
    ys__verbosity = 0;
  /* One at a time: a worker's bus setup writes the process's environment
   * (CYCLONEDDS_URI), which must not race. */
  unsigned started = 0;
  int join_failed = 0;
  for (unsigned i = 0; i < lo.workers && !ys__stop_requested(); i++) {
    sim *s = &sims[i];
    s->o = lo.w;
    snprintf(s->id, sizeof(s->id), "%s-%u", prefix, i);
    s->o.id = s->id;
    pthread_mutex_lock(&e.lock);
    e.opened = 0;
    pthread_mutex_unlock(&e.lock);
    if (pthread_create(&s->thread, NULL, sim_main, s) != 0) {
      ys__err(WHO, "cannot start worker %u", i);
      break;
    }
    s->started = 1;
    pthread_mutex_lock(&e.lock);
    while (e.opened == 0)
      pthread_cond_wait(&e.cond, &e.lock);
    const int ok = e.opened > 0;
    guards[i] = e.guard;
    pthread_mutex_unlock(&e.lock);
    if (!ok) {
      ys__err(WHO, "worker %s could not join the bus", s->id);
      join_failed = 1;
      break;
    }
    started++;
  }
  const int failed = join_failed;
  if (verbosity >= 1 && !failed)
    fprintf(stderr,
            "yawsweep loadgen: %u simulated workers (%s-0 ...), items of %g s, capacity %u each\n",
            started, prefix, lo.item_seconds, lo.w.threads);
  if (failed) /* a worker could not join: stop the others as a signal would */
    kill(getpid(), SIGTERM);
  while (!ys__stop_requested())
    ys__sleep(0.05);
  /* Stop them all at once: each drains its running items and leaves. */
  for (unsigned i = 0; i < lo.workers; i++)
    if (sims[i].started && guards[i] > 0)
      dds_set_guardcondition(guards[i], true);
  int worst = 0;
  for (unsigned i = 0; i < lo.workers; i++)
    if (sims[i].started) {
      pthread_join(sims[i].thread, NULL);
      if (sims[i].rc > worst)
        worst = sims[i].rc;
    }
  ys__signals_stop();
  ys__verbosity = verbosity;
  if (!failed) {
    report(&e, &lo, started, ys__cpu_seconds());
    if (lo.samples != NULL && write_samples(&e, &lo) != 0 && worst == 0)
      worst = 1;
  }
  free(e.gap.v);
  free(e.delivery.v);
  pthread_mutex_destroy(&e.lock);
  pthread_cond_destroy(&e.cond);
  free(sims);
  free(guards);
  return failed ? 1 : worst;
}
