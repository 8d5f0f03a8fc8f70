/* run.c: `yawsweep run`, the embedded default: one coordinator and N
 * workers as separate processes of this same executable on the loopback DDS
 * configuration, on a domain id and discovery tag of their own so that
 * nothing else on the host (another run, a test) sees them. The coordinator
 * draws the progress bar; run waits for it, then stops the workers. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ys__cli.h"
#include "ys__participant.h"
#include "ys__preflight.h"

typedef struct run_opts {
  ys__dds_opts dds;
  const char *job_file; /* NULL = demo */
  const char *output;
  unsigned workers;          /* 0 = one per core */
  int progress;              /* -1 auto (on a terminal), 0 never, 1 always */
  const char *self;          /* the yawsweep executable, NULL = /proc/self/exe */
  uint64_t max_memory;       /* --max-memory bytes, 0 = what is available */
  const char *yaws_per_item; /* --yaws-per-item, passed to the coordinator; NULL = auto */
  /* the coordinator's journal, passed on (defaults as 'yawsweep coordinator' has them) */
  unsigned journal_group, journal_group_ms;
  int journal_sync_full;
  int no_speed_reuse; /* --no-speed-reuse, passed to the workers */
  /* the host-shared root-table cache, passed to the workers */
  const char *table_cache;
  uint64_t table_cache_max;
  int no_table_cache;
} run_opts;

#define WHO         "run"
#define STOP_GRACE  10.0 /* s for workers to leave after SIGTERM before SIGKILL */
#define MAX_WORKERS 512
#define DOMAIN_LO   1
#define DOMAIN_HI   229 /* highest id whose ports (7400 + 250 d + 2 * 120 + 11) fit */

typedef struct child {
  pid_t pid;
  int status;
  int done;
} child;

static pid_t spawn(const char *exe, char *const argv[])
{
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid != 0)
    return pid; /* parent, or -1 */
  /* The child: the signals run blocks must be deliverable again. */
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, NULL);
  /* When run dies (even by SIGKILL), its children are told to leave. The
   * getppid check closes the race of run dying before the prctl. */
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent)
    _exit(127);
  execv(exe, argv);
  fprintf(stderr, "yawsweep run: cannot start %s: %s\n", exe, strerror(errno));
  _exit(127);
}

/* Collects the children of c that have ended. Each is waited for by its own
 * pid (never waitpid(-1): that would take, and lose, the status of a child
 * of another set), so a pid is signalled only while it is still ours. */
static int reap(child *c, size_t n)
{
  int any = 0;
  for (size_t i = 0; i < n; i++) {
    if (c[i].pid <= 0 || c[i].done)
      continue;
    int st;
    pid_t pid = waitpid(c[i].pid, &st, WNOHANG);
    if (pid == c[i].pid || (pid < 0 && errno == ECHILD)) {
      c[i].done = 1;
      c[i].status = pid == c[i].pid ? st : 0;
      any = 1;
    }
  }
  return any;
}

static void signal_all(child *c, size_t n, int sig)
{
  for (size_t i = 0; i < n; i++)
    if (c[i].pid > 0 && !c[i].done)
      kill(c[i].pid, sig);
}

static size_t running(const child *c, size_t n)
{
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    k += c[i].pid > 0 && !c[i].done;
  return k;
}

/* The signals run handles (synchronously, with sigtimedwait). */
static void run_signals(sigset_t *s)
{
  sigemptyset(s);
  sigaddset(s, SIGCHLD);
  sigaddset(s, SIGTERM);
  sigaddset(s, SIGINT);
  sigaddset(s, SIGHUP);
}

/* Waits for the set of signals run handles, up to `timeout` seconds. */
static int wait_signal(double timeout)
{
  sigset_t s;
  run_signals(&s);
  struct timespec ts = {(time_t)timeout, (long)((timeout - (double)(time_t)timeout) * 1e9)};
  int sig = sigtimedwait(&s, NULL, &ts);
  return sig < 0 ? 0 : sig;
}

static void stop_workers(child *w, size_t n)
{
  signal_all(w, n, SIGTERM);
  double deadline = ys__now() + STOP_GRACE;
  while (running(w, n) > 0 && ys__now() < deadline) {
    wait_signal(0.1);
    reap(w, n);
  }
  if (running(w, n) > 0) {
    ys__log(1, WHO, "%zu worker%s did not stop; killing", running(w, n),
            running(w, n) == 1 ? "" : "s");
    signal_all(w, n, SIGKILL);
    while (running(w, n) > 0) {
      wait_signal(0.1);
      reap(w, n);
    }
  }
}

/* Reads and checks the job, names its table and runs the coordinator's
 * pre-flight, before any process starts: a bad job fails here.
 * @retval 0, 1 (logged) */
static int check_job(const run_opts *o, char *output, size_t n, size_t *points)
{
  ys_job job;
  ys_diag d;
  memset(&job, 0, sizeof(job));
  ys_diag_clear(&d);
  int rc = o->job_file ? ys_job_load_yaml(o->job_file, &job, &d) : ys_job_demo(&job);
  if (rc != YS_OK) {
    char msg[1400];
    ys__err(WHO, "%s", d.msg[0] ? ys_diag_format(&d, msg, sizeof(msg)) : ys_strerror(rc));
    return 1;
  }
  if (o->output != NULL)
    ys__strlcpy(output, o->output, n);
  else if (job.output[0] != '\0')
    ys__strlcpy(output, job.output, n);
  else
    snprintf(output, n, "%s.nc", job.name);
  *points = ys_job_points(&job);
  char journal[PATH_MAX + 32], msg[1400];
  snprintf(journal, sizeof(journal), "%s.journal.sqlite", output);
  ys_diag_clear(&d);
  rc = ys__preflight(&job, output, job.csv_output, journal, 1, o->max_memory, &d);
  ys_job_free(&job);
  if (rc != YS_OK) {
    ys__err(WHO, "%s", ys_diag_format(&d, msg, sizeof(msg)));
    return 1;
  }
  return 0;
}

/* The bus of the run: a fresh domain id and a discovery tag of its own,
 * the loopback configuration (or --dds-config), never the caller's.
 * @retval 0, 1 (logged) */
static int run_bus(const run_opts *o, ys__dds_opts *dds, char *tag, size_t ntag, char *desc,
                   size_t ndesc, char *cfg, size_t ncfg)
{
  *dds = o->dds;
  unsigned seed = (unsigned)getpid() ^ (unsigned)time(NULL);
  srand(seed);
  if (dds->domain < 0)
    dds->domain = DOMAIN_LO + rand() % (DOMAIN_HI - DOMAIN_LO + 1);
  if (dds->tag == NULL) {
    char host[40];
    ys__hostname(host, sizeof(host));
    snprintf(tag, ntag, "yawsweep-run-%s-%ld-%x", host, (long)getpid(), (unsigned)rand());
    dds->tag = tag;
  }
  dds->ignore_env = 1;
  /* Each child adds the Security section of its own role's identity. */
  dds->security = NULL;
  ys_diag d;
  ys_diag_clear(&d);
  if (ys__dds_configure(dds, desc, ndesc, cfg, ncfg, &d) != YS_OK) {
    char msg[1400];
    ys__err(WHO, "%s", ys_diag_format(&d, msg, sizeof(msg)));
    return 1;
  }
  return 0;
}

/* The number of workers (--workers, else one per core). Every worker and
 * the coordinator is a participant of this host in the run's domain: more
 * than the configuration admits would fail one by one after a discovery
 * timeout, so that is said now. @retval the count, 0 (logged) */
static unsigned worker_count(const run_opts *o, const char *cfg)
{
  unsigned n_workers = o->workers;
  if (n_workers == 0) {
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    n_workers = cores > 0 ? (unsigned)cores : 1;
  }
  if (n_workers > MAX_WORKERS)
    n_workers = MAX_WORKERS;
  long max_index = -1;
  long limit = ys__dds_participant_limit(cfg, &max_index);
  if (limit > 0 && (long)n_workers + 1 > limit) {
    ys__err(WHO,
            "--workers %u: the DDS configuration %s lets %ld processes of one host join a "
            "domain (Discovery/MaxAutoParticipantIndex %ld); %u workers and the coordinator "
            "need %u. Use at most %ld workers, or raise MaxAutoParticipantIndex in a copy of "
            "the file and pass it with --dds-config (each index takes two UDP ports: "
            "docs/dds.md, Ports)",
            n_workers, cfg[0] ? cfg : "(built in)", limit, max_index, n_workers, n_workers + 1,
            limit - 1);
    return 0;
  }
  return n_workers;
}

/* Starts the workers. The children find the configuration (and tag) in
 * CYCLONEDDS_URI, which ys__dds_configure set in our environment.
 * @retval 0, 1 (logged) */
static int start_workers(const run_opts *o, char *exe, char *dom, child *w, unsigned n)
{
  for (unsigned i = 0; i < n; i++) {
    char id[64];
    snprintf(id, sizeof(id), "run%ld-w%u", (long)getpid(), i + 1);
    char *argv[24];
    char cmax[32];
    int n_arg = 0;
    argv[n_arg++] = exe;
    argv[n_arg++] = "worker";
    argv[n_arg++] = "--domain";
    argv[n_arg++] = dom;
    argv[n_arg++] = "--id";
    argv[n_arg++] = id;
    argv[n_arg++] = "--quiet";
    argv[n_arg++] = "--drain";
    argv[n_arg++] = "2";
    if (o->no_speed_reuse)
      argv[n_arg++] = "--no-speed-reuse";
    if (o->no_table_cache)
      argv[n_arg++] = "--no-table-cache";
    if (o->table_cache) {
      argv[n_arg++] = "--table-cache";
      argv[n_arg++] = (char *)o->table_cache;
    }
    if (o->table_cache_max) {
      snprintf(cmax, sizeof(cmax), "%llu", (unsigned long long)o->table_cache_max);
      argv[n_arg++] = "--table-cache-max";
      argv[n_arg++] = cmax;
    }
    if (o->dds.security) {
      argv[n_arg++] = "--security";
      argv[n_arg++] = (char *)o->dds.security;
    }
    argv[n_arg] = NULL;
    w[i].pid = spawn(exe, argv);
    if (w[i].pid < 0) {
      ys__err(WHO, "cannot start worker %u: %s", i + 1, strerror(errno));
      return 1;
    }
  }
  return 0;
}

/* Starts the coordinator on the job. @retval 0, 1 (logged) */
static int start_coordinator(const run_opts *o, char *exe, char *dom, char *output,
                             unsigned n_workers, child *coord)
{
  const char *progress = o->progress > 0 ? "always" : o->progress == 0 ? "never" : "auto";
  char mem[32];
  snprintf(mem, sizeof(mem), "%llu", (unsigned long long)o->max_memory);
  char *argv[32];
  int k = 0;
  argv[k++] = exe;
  argv[k++] = "coordinator";
  if (o->job_file != NULL)
    argv[k++] = (char *)o->job_file;
  else
    argv[k++] = "--demo";
  argv[k++] = "--domain";
  argv[k++] = dom;
  argv[k++] = "--output";
  argv[k++] = output;
  argv[k++] = "--progress";
  argv[k++] = (char *)progress;
  if (o->max_memory > 0) {
    argv[k++] = "--max-memory";
    argv[k++] = mem;
  }
  if (o->dds.security != NULL) {
    argv[k++] = "--security";
    argv[k++] = (char *)o->dds.security;
  }
  /* The coordinator cuts a small job for the workers run starts, without
   * waiting to see them join. */
  char expect[16];
  snprintf(expect, sizeof(expect), "%u", n_workers);
  argv[k++] = "--expect-workers";
  argv[k++] = expect;
  if (o->yaws_per_item != NULL) {
    argv[k++] = "--yaws-per-item";
    argv[k++] = (char *)o->yaws_per_item;
  }
  char jg[16], jgms[16];
  snprintf(jg, sizeof(jg), "%u", o->journal_group);
  snprintf(jgms, sizeof(jgms), "%u", o->journal_group_ms);
  argv[k++] = "--journal-group";
  argv[k++] = jg;
  argv[k++] = "--journal-group-ms";
  argv[k++] = jgms;
  argv[k++] = "--journal-sync";
  argv[k++] = o->journal_sync_full ? "full" : "normal";
  if (ys__verbosity == 0)
    argv[k++] = "--quiet";
  else if (ys__verbosity >= 2)
    argv[k++] = "--verbose";
  argv[k] = NULL;
  coord->pid = spawn(exe, argv);
  if (coord->pid < 0) {
    ys__err(WHO, "cannot start the coordinator: %s", strerror(errno));
    return 1;
  }
  return 0;
}

/* Stops the coordinator with SIGTERM and waits for it. */
static void stop_coordinator(child *coord)
{
  signal_all(coord, 1, SIGTERM);
  while (!coord->done) {
    wait_signal(0.1);
    reap(coord, 1);
  }
}

/* Waits for the coordinator to finish (or a signal, or every worker gone).
 * @retval the run's exit code */
static int supervise(child *coord, child *w, unsigned n_workers)
{
  for (;;) {
    int sig = wait_signal(0.5);
    reap(coord, 1);
    reap(w, n_workers);
    if (sig == SIGTERM || sig == SIGINT || sig == SIGHUP) {
      ys__log(1, WHO, "stopping (signal %d)", sig);
      stop_coordinator(coord);
      break;
    }
    if (coord->done)
      break;
    if (running(w, n_workers) == 0) {
      ys__err(WHO, "every worker has exited; stopping the coordinator");
      stop_coordinator(coord);
      coord->status = 1 << 8;
      break;
    }
  }
  if (coord->done && WIFEXITED(coord->status) &&
      (WEXITSTATUS(coord->status) == 0 || WEXITSTATUS(coord->status) == YS__EXIT_POINTS_FAILED))
    return WEXITSTATUS(coord->status);
  return 1;
}

static int run_main(const run_opts *o)
{
  char exe[PATH_MAX], output[PATH_MAX], tag[128], dom[16], desc[PATH_MAX + 64];
  char cfg[PATH_MAX];
  size_t points;
  if (check_job(o, output, sizeof(output), &points) != 0)
    return 1;
  ssize_t len = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (o->self != NULL)
    ys__strlcpy(exe, o->self, sizeof(exe));
  else if (len > 0)
    exe[len] = '\0';
  else {
    ys__err(WHO, "cannot find this executable: %s", strerror(errno));
    return 1;
  }
  ys__dds_opts dds;
  if (run_bus(o, &dds, tag, sizeof(tag), desc, sizeof(desc), cfg, sizeof(cfg)) != 0)
    return 1;
  snprintf(dom, sizeof(dom), "%d", dds.domain);
  const unsigned n_workers = worker_count(o, cfg);
  if (n_workers == 0)
    return 1;
  ys__log(1, WHO, "%zu points, %u worker%s, DDS domain %s on %s", points, n_workers,
          n_workers == 1 ? "" : "s", dom, desc);

  /* run takes its signals synchronously (sigtimedwait), children get the
   * default dispositions back before exec. */
  sigset_t s;
  run_signals(&s);
  sigprocmask(SIG_BLOCK, &s, NULL);

  child *w = calloc(n_workers, sizeof(*w));
  child coord = {0, 0, 0};
  int exit_code = 1;
  if (w == NULL)
    return 1;
  if (start_workers(o, exe, dom, w, n_workers) == 0 &&
      start_coordinator(o, exe, dom, output, n_workers, &coord) == 0)
    exit_code = supervise(&coord, w, n_workers);
  stop_workers(w, n_workers);
  if (!coord.done && coord.pid > 0)
    stop_coordinator(&coord);
  for (unsigned i = 0; i < n_workers; i++)
    if (w[i].done && !(WIFEXITED(w[i].status) && WEXITSTATUS(w[i].status) == 0) &&
        !(WIFSIGNALED(w[i].status) && WTERMSIG(w[i].status) == SIGTERM))
      ys__log(1, WHO, "worker %u ended with status %d", i + 1, w[i].status);
  free(w);
  if (exit_code == 0 || exit_code == YS__EXIT_POINTS_FAILED) {
    char abs[PATH_MAX];
    printf("table: %s\n", realpath(output, abs) != NULL ? abs : output);
    if (exit_code != 0)
      ys__err(WHO, "the table is written, but some points did not solve (their status says why)");
  } else {
    ys__err(WHO, "the sweep did not complete");
  }
  return exit_code;
}

#define R(m) offsetof(run_opts, m)

/* Checked here, passed on to the coordinator as given. */
static int yaws_per_item(void *dst, const char *arg, const char *verb)
{
  long v;
  const int rc = ys__parse_yaws_per_item(verb, arg, &v);
  if (rc == 0)
    ((run_opts *)dst)->yaws_per_item = arg;
  return rc;
}

static const ys__opt RUN_ROWS[] = {
    {.name = "workers",
     .short_name = 'n',
     .kind = YS__OPT_UINT,
     .off = R(workers),
     .lo = 1,
     .hi = MAX_WORKERS,
     .arg = "N",
     .help = "worker processes",
     .dflt = "one per core"},
    {.name = "output",
     .short_name = 'o',
     .kind = YS__OPT_STRING,
     .off = R(output),
     .arg = "FILE",
     .help = "NetCDF table",
     .dflt = "the job's output, else NAME.nc"},
    YS__OPT_PROGRESS_ROWS(run_opts, progress),
    {.name = "max-memory",
     .kind = YS__OPT_SIZE,
     .off = R(max_memory),
     .arg = "SIZE",
     .help = "refuse a job whose table needs more",
     .dflt = "what is\navailable: MemAvailable, cgroup and ulimit limits"},
    YS__OPT_JOURNAL_ROWS(run_opts, journal_sync_full, journal_group, journal_group_ms),
    {.name = "no-speed-reuse",
     .kind = YS__OPT_FLAG,
     .off = R(no_speed_reuse),
     .help = "the workers solve the canonical 8 m/s points again for every\npair (the same "
             "table; see 'yawsweep worker --help')"},
    {.name = "table-cache",
     .kind = YS__OPT_STRING,
     .off = R(table_cache),
     .arg = "DIR",
     .help = "the workers' shared root tables (see 'yawsweep worker --help')",
     .dflt = "$YAWSWEEP_TABLE_CACHE (off: none), else\n/dev/shm/yawsweep-UID"},
    {.name = "table-cache-max",
     .kind = YS__OPT_SIZE,
     .off = R(table_cache_max),
     .arg = "SIZE",
     .help = "the most the cache's files may take",
     .dflt = "a quarter of its file system"},
    {.name = "no-table-cache",
     .kind = YS__OPT_FLAG,
     .off = R(no_table_cache),
     .help = "each worker builds its own root tables (the same table)"},
    {.name = "yaws-per-item",
     .kind = YS__OPT_FUNC,
     .fn = yaws_per_item,
     .arg = "N|auto|off",
     .help = "cut each pair into items of N yaws; auto\n(default): only a job with "
             "few pairs for the workers;\noff: whole pairs (see 'yawsweep coordinator --help')"},
};

static const ys__verb_spec RUN_SPEC = {
    .verb = "run",
    .usage = "Usage: yawsweep run [JOB.yaml] [--workers N] [--output FILE]\n"
             "Computes a job's table with a coordinator and N worker processes on this\n"
             "host, over DDS on the loopback interface (deploy/cyclonedds-loopback.xml) with\n"
             "a fresh domain id and discovery tag. Without JOB.yaml, the built-in demo job.\n"
             "On a terminal it shows progress; at the end it prints where the table is.\n\n",
    .after = "With --security DIR the coordinator and the workers join with their roles'\n"
             "identities under DIR (yawsweep security init DIR).\n"
             "The table's journal (TABLE.journal.sqlite) lets a rerun of an interrupted job\n"
             "resume; see 'yawsweep coordinator --help'.\n",
    .opts = YS__OPT_ROWS(RUN_ROWS),
    .bus = 1,
};

int ys_cli_run(int argc, char **argv)
{
  run_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  int first, rc = ys__opts_parse(&RUN_SPEC, argc, argv, &o, &o.dds, &first);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if (argc - first > 1)
    return ys__usage_error("run", "one job file at most, got '%s' too", argv[first + 1]);
  o.job_file = first < argc ? argv[first] : NULL;
  return run_main(&o);
}
