/* service.c: option parsing and help for the service verbs of the yawsweep
 * command line; the work is done in the yawsweep_service library
 * (coordinator/, worker/). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "service.h"
#include "ys__service.h"

/* Options every service verb takes. */
enum {
  OPT_DOMAIN = 1000,
  OPT_DDS_CONFIG,
  OPT_DDS_TAG,
  OPT_WORKERS,
  OPT_OUTPUT,
  OPT_PROGRESS,
  OPT_NO_PROGRESS,
  OPT_DEMO,
  OPT_PAIRS,
  OPT_PREFETCH,
  OPT_TIMEOUT,
  OPT_SERVE,
  OPT_ID,
  OPT_THREADS,
  OPT_HEARTBEAT,
  OPT_ITEM_DELAY,
  OPT_DRAIN,
  OPT_DURATION,
  OPT_COUNT,
  OPT_CSV,
  OPT_JOB,
  OPT_WAIT,
  OPT_JOURNAL,
  OPT_NO_JOURNAL,
  OPT_KEEP_JOURNAL,
  OPT_JOURNAL_SYNC,
  OPT_ITEM_TIMEOUT,
  OPT_MAX_MEMORY,
  OPT_LIVELINESS,
};

#define COMMON_LONG_OPTS                                                                           \
  {"help", no_argument, NULL, 'h'}, {"quiet", no_argument, NULL, 'q'},                             \
      {"verbose", no_argument, NULL, 'v'}, {"domain", required_argument, NULL, OPT_DOMAIN},        \
      {"dds-config", required_argument, NULL, OPT_DDS_CONFIG},                                     \
  {                                                                                                \
    "dds-tag", required_argument, NULL, OPT_DDS_TAG                                                \
  }

static const char common_help[] =
    "  --domain ID        DDS domain id (default: the configuration's, 0)\n"
    "  --dds-config FILE  Cyclone DDS configuration (default: $CYCLONEDDS_URI, else the\n"
    "                     shipped deploy/cyclonedds-loopback.xml)\n"
    "  --dds-tag TAG      Cyclone discovery tag: only processes with the same tag meet\n"
    "  -q, --quiet        errors only\n"
    "  -v, --verbose      more detail\n"
    "  -h, --help         this help\n";

static int usage_error(const char *verb, const char *fmt, const char *arg)
{
  fprintf(stderr, "yawsweep %s: ", verb);
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "\nTry 'yawsweep %s --help'.\n", verb);
  return 2;
}

static int parse_long(const char *verb, const char *opt, const char *s, long lo, long hi, long *out)
{
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not an integer in [%ld, %ld]\n", verb, opt, s, lo,
            hi);
    return 2;
  }
  *out = v;
  return 0;
}

static int parse_double(const char *verb, const char *opt, const char *s, double lo, double hi,
                        double *out)
{
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !isfinite(v) || v < lo || v > hi) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not a number in [%g, %g]\n", verb, opt, s, lo, hi);
    return 2;
  }
  *out = v;
  return 0;
}

/* Handles an option common to every verb; 1 if it was one, -1 on error. */
static int common_opt(const char *verb, int c, ys__dds_opts *dds)
{
  long v;
  switch (c) {
  case 'q': ys__verbosity = 0; return 1;
  case 'v': ys__verbosity = 2; return 1;
  case OPT_DOMAIN:
    if (parse_long(verb, "--domain", optarg, 0, 229, &v) != 0)
      return -1;
    dds->domain = (int)v;
    return 1;
  case OPT_DDS_CONFIG: dds->config = optarg; return 1;
  case OPT_DDS_TAG:
    /* It goes into Cyclone's XML configuration: only characters that need
     * no escaping there (and in a file name or a log line). */
    if (optarg[0] == '\0' || strlen(optarg) > 100 ||
        strspn(optarg, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
            strlen(optarg)) {
      usage_error(verb,
                  "--dds-tag: '%s' must be 1 to 100 characters of A-Z, a-z, 0-9, '_', '.' and '-'",
                  optarg);
      return -1;
    }
    dds->tag = optarg;
    return 1;
  default: return 0;
  }
}

/* A size in bytes: a number with an optional K, M, G or T suffix (powers of
 * 1024), e.g. 512M, 1.5G. */
static int parse_size(const char *verb, const char *opt, const char *s, uint64_t *out)
{
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  double mult = 1;
  if (end != s && *end != '\0') {
    switch (*end) {
    case 'k':
    case 'K': mult = 1024.0; break;
    case 'm':
    case 'M': mult = 1024.0 * 1024; break;
    case 'g':
    case 'G': mult = 1024.0 * 1024 * 1024; break;
    case 't':
    case 'T': mult = 1024.0 * 1024 * 1024 * 1024; break;
    default: mult = 0;
    }
    if (mult > 0 && end[1] != '\0' && !((end[1] == 'B' || end[1] == 'b') && end[2] == '\0'))
      mult = 0;
  }
  if (errno != 0 || end == s || mult == 0 || !isfinite(v) || v * mult < 1 || v * mult > 9.0e18) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not a size (e.g. 512M, 2G)\n", verb, opt, s);
    return 2;
  }
  *out = (uint64_t)(v * mult);
  return 0;
}

static int parse_progress(const char *verb, const char *s, int *out)
{
  if (strcmp(s, "auto") == 0)
    *out = -1;
  else if (strcmp(s, "always") == 0)
    *out = 1;
  else if (strcmp(s, "never") == 0)
    *out = 0;
  else
    return usage_error(verb, "--progress: '%s' is not auto, always or never", s);
  return 0;
}

/* ---- run ---- */

int ys_cli_run(int argc, char **argv)
{
  static const struct option opts[] = {COMMON_LONG_OPTS,
                                       {"workers", required_argument, NULL, 'n'},
                                       {"output", required_argument, NULL, 'o'},
                                       {"progress", required_argument, NULL, OPT_PROGRESS},
                                       {"no-progress", no_argument, NULL, OPT_NO_PROGRESS},
                                       {"max-memory", required_argument, NULL, OPT_MAX_MEMORY},
                                       {NULL, 0, NULL, 0}};
  ys__run_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.progress = -1;
  optind = 1;
  int c, r;
  long v;
  while ((c = getopt_long(argc, argv, "hqvn:o:", opts, NULL)) != -1) {
    if ((r = common_opt("run", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep run [JOB.yaml] [--workers N] [--output FILE]\n"
             "Computes a job's table with a coordinator and N worker processes on this\n"
             "host, over DDS on the loopback interface (deploy/cyclonedds-loopback.xml) with\n"
             "a fresh domain id and discovery tag. Without JOB.yaml, the built-in demo job.\n"
             "On a terminal it shows progress; at the end it prints where the table is.\n\n"
             "  -n, --workers N    worker processes (default: one per core)\n"
             "  -o, --output FILE  NetCDF table (default: the job's output, else NAME.nc)\n"
             "  --progress WHEN    auto (on a terminal), always or never\n"
             "  --no-progress      same as --progress never\n"
             "  --max-memory SIZE  refuse a job whose table needs more (default: what is\n"
             "                     available: MemAvailable, cgroup and ulimit limits)\n"
             "The table's journal (TABLE.journal.sqlite) lets a rerun of an interrupted job\n"
             "resume; see 'yawsweep coordinator --help'.\n"
             "%s",
             common_help);
      return 0;
    case OPT_MAX_MEMORY:
      if (parse_size("run", "--max-memory", optarg, &o.max_memory) != 0)
        return 2;
      break;
    case 'n':
      if (parse_long("run", "--workers", optarg, 1, 512, &v) != 0)
        return 2;
      o.workers = (unsigned)v;
      break;
    case 'o': o.output = optarg; break;
    case OPT_PROGRESS:
      if (parse_progress("run", optarg, &o.progress) != 0)
        return 2;
      break;
    case OPT_NO_PROGRESS: o.progress = 0; break;
    default: return usage_error("run", "%s", "unknown option");
    }
  }
  if (argc - optind > 1)
    return usage_error("run", "one job file at most, got '%s' too", argv[optind + 1]);
  o.job_file = optind < argc ? argv[optind] : NULL;
  return ys__run_main(&o);
}

/* ---- coordinator ---- */

int ys_cli_coordinator(int argc, char **argv)
{
  static const struct option opts[] = {COMMON_LONG_OPTS,
                                       {"demo", no_argument, NULL, OPT_DEMO},
                                       {"output", required_argument, NULL, 'o'},
                                       {"pairs-per-item", required_argument, NULL, OPT_PAIRS},
                                       {"prefetch", required_argument, NULL, OPT_PREFETCH},
                                       {"worker-timeout", required_argument, NULL, OPT_TIMEOUT},
                                       {"progress", required_argument, NULL, OPT_PROGRESS},
                                       {"no-progress", no_argument, NULL, OPT_NO_PROGRESS},
                                       {"serve", no_argument, NULL, OPT_SERVE},
                                       {"id", required_argument, NULL, OPT_ID},
                                       {"journal", required_argument, NULL, OPT_JOURNAL},
                                       {"no-journal", no_argument, NULL, OPT_NO_JOURNAL},
                                       {"keep-journal", no_argument, NULL, OPT_KEEP_JOURNAL},
                                       {"journal-sync", required_argument, NULL, OPT_JOURNAL_SYNC},
                                       {"item-timeout", required_argument, NULL, OPT_ITEM_TIMEOUT},
                                       {"max-memory", required_argument, NULL, OPT_MAX_MEMORY},
                                       {NULL, 0, NULL, 0}};
  ys__coord_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.pairs_per_item = 1;
  o.prefetch = 1;
  o.worker_timeout = 2.0;
  o.progress = -1;
  int demo = 0, c, r;
  long v;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqvo:", opts, NULL)) != -1) {
    if ((r = common_opt("coordinator", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep coordinator JOB.yaml... [--demo] [options]\n"
             "Publishes the jobs on the DDS bus, hands their items to the workers that join\n"
             "(yawsweep worker, on any host of the domain), checks and collects the results,\n"
             "and writes and publishes each table when it is complete. Several jobs run at\n"
             "once on the same workers.\n\n"
             "  --demo               also run the built-in demo job\n"
             "  -o, --output FILE    table file (one job only; default: the job's output)\n"
             "  --pairs-per-item N   (shear, veer) pairs per work item (default 1)\n"
             "  --prefetch N         items in flight per worker beyond its capacity (default 1)\n"
             "  --worker-timeout S   heartbeat silence before a worker counts as lost (default 2,\n"
             "                       at least 3 of the worker's heartbeat periods)\n"
             "  --item-timeout S     an item without a result after S seconds goes to another\n"
             "                       worker (default: 10 x the slowest item seen, at least 60)\n"
             "  --progress WHEN      progress bar: auto (on a terminal), always, never\n"
             "  --no-progress        same as --progress never\n"
             "  --serve              keep publishing the tables until stopped\n"
             "  --id NAME            coordinator id on the bus (default host/pid)\n"
             "  --journal FILE       crash journal (one job only; default TABLE.journal.sqlite):\n"
             "                       every accepted result is committed there first, and a\n"
             "                       coordinator restarted on the same job resumes from it\n"
             "  --no-journal         keep no journal (a restart computes everything again)\n"
             "  --keep-journal       keep the journal after the table is written\n"
             "  --journal-sync MODE  normal (survives a crash of the process; default) or full\n"
             "                       (fsync every commit: survives power loss too)\n"
             "  --max-memory SIZE    refuse a job whose table needs more (e.g. 4G; default: what\n"
             "                       is available: MemAvailable, cgroup and ulimit limits)\n"
             "%s",
             common_help);
      return 0;
    case OPT_DEMO: demo = 1; break;
    case 'o': o.output = optarg; break;
    case OPT_PAIRS:
      if (parse_long("coordinator", "--pairs-per-item", optarg, 1, 1 << 20, &v) != 0)
        return 2;
      o.pairs_per_item = (uint32_t)v;
      break;
    case OPT_PREFETCH:
      if (parse_long("coordinator", "--prefetch", optarg, 0, 64, &v) != 0)
        return 2;
      o.prefetch = (uint32_t)v;
      break;
    case OPT_TIMEOUT:
      if (parse_double("coordinator", "--worker-timeout", optarg, 0.1, 86400, &o.worker_timeout) !=
          0)
        return 2;
      break;
    case OPT_PROGRESS:
      if (parse_progress("coordinator", optarg, &o.progress) != 0)
        return 2;
      break;
    case OPT_NO_PROGRESS: o.progress = 0; break;
    case OPT_SERVE: o.serve = 1; break;
    case OPT_ID: o.id = optarg; break;
    case OPT_JOURNAL:
      if (optarg[0] == '\0')
        return usage_error("coordinator", "%s", "--journal: empty file name");
      o.journal = optarg;
      break;
    case OPT_NO_JOURNAL: o.no_journal = 1; break;
    case OPT_KEEP_JOURNAL: o.keep_journal = 1; break;
    case OPT_JOURNAL_SYNC:
      if (strcmp(optarg, "normal") == 0)
        o.journal_sync_full = 0;
      else if (strcmp(optarg, "full") == 0)
        o.journal_sync_full = 1;
      else
        return usage_error("coordinator", "--journal-sync: '%s' is not normal or full", optarg);
      break;
    case OPT_ITEM_TIMEOUT:
      if (parse_double("coordinator", "--item-timeout", optarg, 0.1, 1e7, &o.item_timeout) != 0)
        return 2;
      break;
    case OPT_MAX_MEMORY:
      if (parse_size("coordinator", "--max-memory", optarg, &o.max_memory) != 0)
        return 2;
      break;
    default: return usage_error("coordinator", "%s", "unknown option");
    }
  }
  size_t n = (size_t)(argc - optind) + (size_t)demo;
  if (n == 0)
    return usage_error("coordinator", "%s", "no job: give JOB.yaml files or --demo");
  if (o.output != NULL && n > 1)
    return usage_error("coordinator", "%s", "--output needs exactly one job");
  if (o.journal != NULL && n > 1)
    return usage_error("coordinator", "%s", "--journal needs exactly one job");
  if (o.journal != NULL && o.no_journal)
    return usage_error("coordinator", "%s", "--journal and --no-journal are exclusive");
  const char **files = calloc(n, sizeof(*files));
  if (files == NULL)
    return 1;
  for (int i = optind; i < argc; i++)
    files[i - optind] = argv[i];
  /* The demo job is the NULL entry. */
  o.job_files = files;
  o.n_jobs = n;
  int rc = ys__coordinator_main(&o);
  free(files);
  return rc;
}

/* ---- worker ---- */

int ys_cli_worker(int argc, char **argv)
{
  static const struct option opts[] = {COMMON_LONG_OPTS,
                                       {"id", required_argument, NULL, OPT_ID},
                                       {"threads", required_argument, NULL, OPT_THREADS},
                                       {"heartbeat", required_argument, NULL, OPT_HEARTBEAT},
                                       {"item-delay", required_argument, NULL, OPT_ITEM_DELAY},
                                       {"drain", required_argument, NULL, OPT_DRAIN},
                                       {"liveliness", required_argument, NULL, OPT_LIVELINESS},
                                       {NULL, 0, NULL, 0}};
  ys__worker_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.threads = 1;
  o.heartbeat = 0.5;
  o.liveliness = YS__STATUS_LEASE;
  o.drain = 10.0;
  int c, r;
  long v;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqv", opts, NULL)) != -1) {
    if ((r = common_opt("worker", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep worker [--threads N] [--id NAME] [options]\n"
             "Joins the DDS domain, learns jobs and its assignments from the coordinators\n"
             "there, computes with libcore and publishes results and a heartbeat. Serves\n"
             "every job on the domain until SIGTERM. Run one per core (or --threads).\n\n"
             "  --threads N      items computed at once (default 1)\n"
             "  --id NAME        worker id on the bus (default host/pid; at most 63 chars)\n"
             "  --heartbeat S    status period in seconds (default 0.5)\n"
             "  --liveliness S   DDS liveliness lease on the status: a killed worker is noticed\n"
             "                   within about S seconds (default 1)\n"
             "  --drain S        on SIGTERM, time to finish running items (default 10)\n"
             "  --item-delay S   sleep before each item (for testing late joiners)\n"
             "%s",
             common_help);
      return 0;
    case OPT_ID:
      if (strlen(optarg) == 0 || strlen(optarg) > 63)
        return usage_error("worker", "--id: '%s' must have 1 to 63 characters", optarg);
      o.id = optarg;
      break;
    case OPT_THREADS:
      if (parse_long("worker", "--threads", optarg, 1, 256, &v) != 0)
        return 2;
      o.threads = (unsigned)v;
      break;
    case OPT_HEARTBEAT:
      if (parse_double("worker", "--heartbeat", optarg, 0.05, 60, &o.heartbeat) != 0)
        return 2;
      break;
    case OPT_ITEM_DELAY:
      if (parse_double("worker", "--item-delay", optarg, 0, 3600, &o.item_delay) != 0)
        return 2;
      break;
    case OPT_DRAIN:
      if (parse_double("worker", "--drain", optarg, 0, 86400, &o.drain) != 0)
        return 2;
      break;
    case OPT_LIVELINESS:
      if (parse_double("worker", "--liveliness", optarg, 0.1, 3600, &o.liveliness) != 0)
        return 2;
      break;
    default: return usage_error("worker", "%s", "unknown option");
    }
  }
  if (optind < argc)
    return usage_error("worker", "unexpected argument '%s'", argv[optind]);
  return ys__worker_main(&o);
}

/* ---- serve ---- */

int ys_cli_serve(int argc, char **argv)
{
  static const struct option opts[] = {
      COMMON_LONG_OPTS, {"duration", required_argument, NULL, OPT_DURATION}, {NULL, 0, NULL, 0}};
  ys__serve_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  int c, r;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqv", opts, NULL)) != -1) {
    if ((r = common_opt("serve", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep serve TABLE.nc... [--duration S] [options]\n"
             "Publishes finished tables on the DDS topic yawsweep/Table (RELIABLE,\n"
             "TRANSIENT_LOCAL: a controller that subscribes later still gets them) until\n"
             "SIGTERM, as a SCADA-side table server would.\n\n"
             "  --duration S   stop after S seconds (default: run until stopped)\n"
             "%s",
             common_help);
      return 0;
    case OPT_DURATION:
      if (parse_double("serve", "--duration", optarg, 0, 1e9, &o.duration) != 0)
        return 2;
      break;
    default: return usage_error("serve", "%s", "unknown option");
    }
  }
  if (optind >= argc)
    return usage_error("serve", "%s", "no table: give one or more TABLE.nc files");
  o.files = (const char **)(argv + optind);
  o.n_files = (size_t)(argc - optind);
  return ys__serve_main(&o);
}

/* ---- listen ---- */

int ys_cli_listen(int argc, char **argv)
{
  static const struct option opts[] = {COMMON_LONG_OPTS,
                                       {"output", required_argument, NULL, 'o'},
                                       {"csv", required_argument, NULL, OPT_CSV},
                                       {"count", required_argument, NULL, OPT_COUNT},
                                       {"job", required_argument, NULL, OPT_JOB},
                                       {"timeout", required_argument, NULL, OPT_TIMEOUT},
                                       {NULL, 0, NULL, 0}};
  ys__listen_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  int c, r;
  long v;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqvo:", opts, NULL)) != -1) {
    if ((r = common_opt("listen", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep listen [--output FILE] [--count N] [options]\n"
             "Subscribes to yawsweep/Table as a controller would (RELIABLE,\n"
             "TRANSIENT_LOCAL, so tables published before it started arrive too) and prints\n"
             "a summary of each table received; saves them on request.\n\n"
             "  -o, --output FILE  save each table as NetCDF (%%j in FILE = the job id)\n"
             "  --csv FILE         save each table as CSV ('-' = standard output)\n"
             "  --count N          exit after N tables (default: until stopped)\n"
             "  --job ID           only the table of this job\n"
             "  --timeout S        fail if the tables have not arrived within S seconds\n"
             "%s",
             common_help);
      return 0;
    case 'o': o.output = optarg; break;
    case OPT_CSV: o.csv = optarg; break;
    case OPT_COUNT:
      if (parse_long("listen", "--count", optarg, 0, 1000000, &v) != 0)
        return 2;
      o.count = v;
      break;
    case OPT_JOB: o.job = optarg; break;
    case OPT_TIMEOUT:
      if (parse_double("listen", "--timeout", optarg, 0, 1e9, &o.timeout) != 0)
        return 2;
      break;
    default: return usage_error("listen", "%s", "unknown option");
    }
  }
  if (optind < argc)
    return usage_error("listen", "unexpected argument '%s'", argv[optind]);
  return ys__listen_main(&o);
}

/* ---- status ---- */

int ys_cli_status(int argc, char **argv)
{
  static const struct option opts[] = {COMMON_LONG_OPTS,
                                       {"wait", required_argument, NULL, OPT_WAIT},
                                       {"workers", required_argument, NULL, 'n'},
                                       {NULL, 0, NULL, 0}};
  ys__status_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.wait = 2.0;
  int c, r, wait_given = 0;
  long v;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqvn:", opts, NULL)) != -1) {
    if ((r = common_opt("status", c, &o.dds)) == 1)
      continue;
    if (r < 0)
      return 2;
    switch (c) {
    case 'h':
      printf("Usage: yawsweep status [--wait S] [--workers N] [options]\n"
             "Shows the live workers (yawsweep/WorkerStatus) and the jobs\n"
             "(yawsweep/Progress) on the DDS domain.\n\n"
             "  --wait S         listen this long before printing (default 2)\n"
             "  -n, --workers N  wait until N workers are live (up to --wait, default 30),\n"
             "                   fail if they are not\n"
             "%s",
             common_help);
      return 0;
    case OPT_WAIT:
      if (parse_double("status", "--wait", optarg, 0, 86400, &o.wait) != 0)
        return 2;
      wait_given = 1;
      break;
    case 'n':
      if (parse_long("status", "--workers", optarg, 1, 100000, &v) != 0)
        return 2;
      o.want_workers = (unsigned)v;
      break;
    default: return usage_error("status", "%s", "unknown option");
    }
  }
  if (optind < argc)
    return usage_error("status", "unexpected argument '%s'", argv[optind]);
  if (o.want_workers > 0 && !wait_given)
    o.wait = 30.0;
  return ys__status_main(&o);
}
