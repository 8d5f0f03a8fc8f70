/* verb.c: `yawsweep worker` (and yawsweep-worker): its options as data
 * (ys__opt.h), help and defaults; the work is ys__worker_main() in worker.c. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "ys__opt.h"
#include "ys__participant.h"
#include "ys__worker.h"

#define W(m) offsetof(ys__worker_opts, m)

static const ys__opt ROWS[] = {
    {.name = "threads",
     .kind = YS__OPT_UINT,
     .off = W(threads),
     .lo = 1,
     .hi = 256,
     .arg = "N",
     .help = "items computed at once",
     .dflt = "1",
     .has_def = 1,
     .def = 1},
    {.name = "id",
     .kind = YS__OPT_STRING,
     .off = W(id),
     .lo = 1,
     .hi = 63,
     .arg = "NAME",
     .help = "worker id on the bus",
     .dflt = "host/pid; at most 63 chars"},
    {.name = "heartbeat",
     .kind = YS__OPT_DOUBLE,
     .off = W(heartbeat),
     .lo = 0.05,
     .hi = 60,
     .arg = "S",
     .help = "status period in seconds",
     .dflt = "0.5",
     .has_def = 1,
     .def = 0.5},
    {.name = "liveliness",
     .kind = YS__OPT_DOUBLE,
     .off = W(liveliness),
     .lo = 0.1,
     .hi = 3600,
     .arg = "S",
     .help = "DDS liveliness lease on the status: a killed worker is noticed\nwithin about S "
             "seconds",
     .dflt = "1",
     .has_def = 1,
     .def = YS__STATUS_LEASE},
    {.name = "drain",
     .kind = YS__OPT_DOUBLE,
     .off = W(drain),
     .lo = 0,
     .hi = 86400,
     .arg = "S",
     .help = "on SIGTERM, time to finish running items",
     .dflt = "10",
     .has_def = 1,
     .def = 10},
    {.name = "no-speed-reuse",
     .kind = YS__OPT_FLAG,
     .off = W(no_speed_reuse),
     .help = "solve the canonical 8 m/s points again for every pair, not\nkept for the "
             "profile's other wind speeds (the same table; for checking)"},
    {.name = "table-cache",
     .kind = YS__OPT_STRING,
     .off = W(table_cache),
     .arg = "DIR",
     .help = "the folder of the root tables shared by the host's workers\n(made if missing, "
             "mode 0700)",
     .dflt = "$YAWSWEEP_TABLE_CACHE (off: none), else\n/dev/shm/yawsweep-UID"},
    {.name = "table-cache-max",
     .kind = YS__OPT_SIZE,
     .off = W(table_cache_max),
     .arg = "SIZE",
     .help = "the most the folder's files may take",
     .dflt = "a quarter of its file system"},
    {.name = "no-table-cache",
     .kind = YS__OPT_FLAG,
     .off = W(no_table_cache),
     .help = "build every root table in this process (the same table; for\nchecking and "
             "measuring)"},
    {.name = "item-delay",
     .kind = YS__OPT_DOUBLE,
     .off = W(item_delay),
     .lo = 0,
     .hi = 3600,
     .arg = "S",
     .help = "sleep before each item (for testing late joiners)"},
};

static const ys__verb_spec SPEC = {
    .verb = "worker",
    .usage = "Usage: yawsweep worker [--threads N] [--id NAME] [options]\n"
             "Joins the DDS domain, learns jobs and its assignments from the coordinators\n"
             "there, computes with libcore and publishes results and a heartbeat. Serves\n"
             "every job on the domain until SIGTERM. Run one per core (or --threads).\n\n",
    .opts = YS__OPT_ROWS(ROWS),
    .bus = 1,
};

int ys_cli_worker(int argc, char **argv)
{
  ys__worker_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.dds.role = "worker";
  int first, rc = ys__opts_parse(&SPEC, argc, argv, &o, &o.dds, &first);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if (first < argc)
    return ys__usage_error("worker", "unexpected argument '%s'", argv[first]);
  return ys__worker_main(&o);
}
