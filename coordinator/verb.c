/* verb.c: `yawsweep coordinator`: its options, help and defaults; the
 * work is ys__coordinator_main() in coordinator.c. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/job.h"
#include "ys__coordinator.h"
#include "ys__participant.h"

/* The verb's options: the coordinator's, and the built-in demo job. */
typedef struct coord_cli {
  ys__coord_opts o;
  int demo;
} coord_cli;

#define C(m) offsetof(coord_cli, o.m)

_Static_assert(YS_MAX_AXIS_LEN == 100000, "--yaws-per-item's message names the limit");
_Static_assert(YS__SPLIT_ITEMS_PER_SLOT == 16, "--yaws-per-item's help names 16");

static int yaws_per_item(void *dst, const char *arg, const char *verb)
{
  long v;
  const int rc = ys__parse_yaws_per_item(verb, arg, &v);
  if (rc == 0)
    ((coord_cli *)dst)->o.yaws_per_item = v;
  return rc;
}

static const ys__opt COORD_ROWS[] = {
    {.name = "demo",
     .kind = YS__OPT_FLAG,
     .off = offsetof(coord_cli, demo),
     .help = "also run the built-in demo job"},
    {.name = "output",
     .short_name = 'o',
     .kind = YS__OPT_STRING,
     .off = C(output),
     .arg = "FILE",
     .help = "table file (one job only)",
     .dflt = "the job's output"},
    {.name = "pairs-per-item",
     .kind = YS__OPT_UINT,
     .off = C(pairs_per_item),
     .lo = 1,
     .hi = 1 << 20,
     .arg = "N",
     .help = "pairs ((shear, veer) at one wind speed) per work item",
     .dflt = "1; a job of several wind speeds with at least 16\nprofiles per compute thread: "
             "one profile at every wind speed"},
    {.name = "yaws-per-item",
     .kind = YS__OPT_FUNC,
     .fn = yaws_per_item,
     .arg = "N|auto|off",
     .help = "cut each pair into items of N yaws; auto (default): only\na job with fewer than 16 "
             "pairs per compute thread, into\nabout 16 items per thread; off: whole pairs"},
    {.name = "expect-workers",
     .kind = YS__OPT_UINT,
     .off = C(expect_workers),
     .lo = 1,
     .hi = 1 << 20,
     .arg = "N",
     .help = "compute threads the automatic cut plans for (default:\nthose of the workers that "
             "join within a second); a job's\nfirst item waits until workers whose readers have "
             "matched\nbring them, or --start-wait after a worker was ready"},
    {.name = "start-wait",
     .kind = YS__OPT_DOUBLE,
     .off = C(start_wait),
     .lo = 0,
     .hi = 86400,
     .arg = "S",
     .help = "that wait (0: start with the first worker)",
     .dflt = "2",
     .has_def = 1,
     .def = 2.0},
    {.name = "prefetch",
     .kind = YS__OPT_UINT,
     .off = C(prefetch),
     .lo = 0,
     .hi = 64,
     .arg = "N",
     .help = "items in flight per worker beyond its capacity",
     .dflt = "1",
     .has_def = 1,
     .def = 1},
    {.name = "worker-timeout",
     .kind = YS__OPT_DOUBLE,
     .off = C(worker_timeout),
     .lo = 0.1,
     .hi = 86400,
     .arg = "S",
     .help = "heartbeat silence before a worker counts as lost,\nat least 3 of the worker's "
             "heartbeat periods",
     .dflt = "2",
     .has_def = 1,
     .def = 2.0},
    {.name = "item-timeout",
     .kind = YS__OPT_DOUBLE,
     .off = C(item_timeout),
     .lo = 0.1,
     .hi = 1e7,
     .arg = "S",
     .help = "an item without a result after S seconds goes to another\nworker",
     .dflt = "10 x the slowest item seen, at least 60"},
    YS__OPT_PROGRESS_ROWS(coord_cli, o.progress),
    {.name = "serve",
     .kind = YS__OPT_FLAG,
     .off = C(serve),
     .help = "keep publishing the tables until stopped"},
    {.name = "id",
     .kind = YS__OPT_STRING,
     .off = C(id),
     .arg = "NAME",
     .help = "coordinator id on the bus",
     .dflt = "host/pid"},
    {.name = "journal",
     .kind = YS__OPT_STRING,
     .off = C(journal),
     .lo = 1,
     .arg = "FILE",
     .help = "crash journal (one job only): every accepted result is\ncommitted there (in groups) "
             "before it is acknowledged,\nand a coordinator restarted on the same job resumes "
             "from it",
     .dflt = "TABLE.journal.sqlite"},
    {.name = "no-journal",
     .kind = YS__OPT_FLAG,
     .off = C(no_journal),
     .help = "keep no journal (a restart computes everything again)"},
    {.name = "keep-journal",
     .kind = YS__OPT_FLAG,
     .off = C(keep_journal),
     .help = "keep the journal after the table is written"},
    YS__OPT_JOURNAL_ROWS(coord_cli, o.journal_sync_full, o.journal_group, o.journal_group_ms),
    {.name = "max-memory",
     .kind = YS__OPT_SIZE,
     .off = C(max_memory),
     .arg = "SIZE",
     .help = "refuse a job whose table needs more (e.g. 4G)",
     .dflt = "what\nis available: MemAvailable, cgroup and ulimit limits"},
    {.name = "no-standby",
     .kind = YS__OPT_FLAG,
     .off = C(no_standby),
     .help = "fail when another coordinator holds a job's journal\n(default: wait as standby and "
             "take over from the journal\nwhen that coordinator goes)"},
    {.name = "standby",
     .kind = YS__OPT_FLAG,
     .off = C(standby),
     .help = "hot standby without shared storage: follow the active\ncoordinator of each job on "
             "the bus (its Job, assignments\nand results) into this coordinator's own journal, and "
             "take\nover when it goes (docs/robustness.md)"},
};

static const ys__verb_spec COORD_SPEC = {
    .verb = "coordinator",
    .usage = "Usage: yawsweep coordinator JOB.yaml... [--demo] [options]\n"
             "Publishes the jobs on the DDS bus, hands their items to the workers that join\n"
             "(yawsweep worker, on any host of the domain), checks and collects the results,\n"
             "and writes and publishes each table when it is complete. Several jobs run at\n"
             "once on the same workers.\n\n",
    .opts = YS__OPT_ROWS(COORD_ROWS),
    .bus = 1,
};

int ys_cli_coordinator(int argc, char **argv)
{
  coord_cli cl;
  memset(&cl, 0, sizeof(cl));
  ys__coord_opts *op = &cl.o;
  ys__dds_opts_init(&op->dds);
  op->dds.role = "coordinator";
  op->yaws_per_item = -1;
  int first, rc = ys__opts_parse(&COORD_SPEC, argc, argv, &cl, &op->dds, &first);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  const size_t n = (size_t)(argc - first) + (size_t)cl.demo;
  if (n == 0)
    return ys__usage_error("coordinator", "%s", "no job: give JOB.yaml files or --demo");
  if (op->output != NULL && n > 1)
    return ys__usage_error("coordinator", "%s", "--output needs exactly one job");
  if (op->journal != NULL && n > 1)
    return ys__usage_error("coordinator", "%s", "--journal needs exactly one job");
  if (op->journal != NULL && op->no_journal)
    return ys__usage_error("coordinator", "%s", "--journal and --no-journal are exclusive");
  const char **files = calloc(n, sizeof(*files));
  if (files == NULL)
    return 1;
  for (int i = first; i < argc; i++)
    files[i - first] = argv[i];
  /* The demo job is the NULL entry. */
  op->job_files = files;
  op->n_jobs = n;
  rc = ys__coordinator_main(op);
  free(files);
  return rc;
}
