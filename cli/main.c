/* main.c: the yawsweep command line: the verb table. Each verb lives with
 * the library it drives: point and curve (point.c), bench (bench*.c), turbine
 * (turbine.c), lookup,
 * summarize, plan, run, listen, status and security (this folder,
 * ys__cli.h), worker (worker/), coordinator and serve (coordinator/). The
 * table gives each verb its group and line of the overview, so the list is
 * written once. */
#include <stdio.h>
#include <string.h>

#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "ys__cli.h"
#include "ys__coordinator.h"
#include "ys__worker.h"

enum { EXIT_USAGE = 2 };

static const struct verb {
  const char *group; /* starts a group of the overview; NULL: the one before */
  const char *name;
  int (*fn)(int, char **);
  const char *what;
} VERBS[] = {
    {"model", "point", ys_cli_point,
     "one condition: P_r, Omega_r, T_r, F_r and the states behind them"},
    {NULL, "curve", ys_cli_point, "the same over a range of yaw angles"},
    {NULL, "bench", ys_cli_bench,
     "in-process benchmark and accuracy study (scripts/bench.sh: all)"},
    {NULL, "turbine", ys_cli_turbine,
     "what a turbine file (YAML, .fst) gives the model, and from where"},
    {"tables (controllers)", "lookup", ys_cli_lookup,
     "P_r, Omega_r, T_r, F_r of a table at any condition, --check"},
    {NULL, "summarize", ys_cli_summarize,
     "add cosine exponents, asymmetry, optimal gains to a table"},
    {NULL, "plan", ys_cli_plan, "is a job's grid fine enough for lookups within a tolerance?"},
    {"service (Cyclone DDS)", "run", ys_cli_run,
     "coordinator + one worker per core on loopback: a whole sweep"},
    {NULL, "coordinator", ys_cli_coordinator, "publish a job's work and collect its table"},
    {NULL, "worker", ys_cli_worker, "compute work items for any coordinator on the domain"},
    {NULL, "loadgen", ys_cli_loadgen,
     "simulated workers for measuring a coordinator (many per process)"},
    {NULL, "serve", ys_cli_serve, "publish finished tables on the bus"},
    {NULL, "listen", ys_cli_listen, "receive tables as a controller would"},
    {NULL, "status", ys_cli_status,
     "show jobs, workers, coordinators and table servers on the bus"},
    {NULL, "security", ys_cli_security,
     "make the CA, identities and permissions of a secured farm"},
};
#define N_VERBS (sizeof(VERBS) / sizeof(VERBS[0]))

static void main_usage(FILE *f)
{
  fprintf(f, "usage: yawsweep VERB [options]   (yawsweep VERB --help for each)\n");
  for (size_t i = 0; i < N_VERBS; i++) {
    if (VERBS[i].group != NULL)
      fprintf(f, "%s%s:\n", i ? "" : "\n", VERBS[i].group);
    fprintf(f, "  %-12s %s\n", VERBS[i].name, VERBS[i].what);
  }
  fprintf(f, "  %-12s %s\n", "--version", "print the version");
}

static int version(void)
{
  printf("yawsweep %s\n", ys_version());
  /* The blade-element kernel (the same bits on every one). */
  printf("kernel %s (this CPU runs:", ys_kernel_name());
  static const char *const kernels[] = {"generic", "avx2", "avx512"};
  for (size_t i = 0; i < sizeof(kernels) / sizeof(kernels[0]); i++)
    if (ys_kernel_available(kernels[i]))
      printf(" %s", kernels[i]);
  printf("; YAWSWEEP_KERNEL picks one)\n");
  return 0;
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    main_usage(stderr);
    return EXIT_USAGE;
  }
  const char *verb = argv[1];
  const char *refused = ys_kernel_refused();
  if (refused != NULL)
    fprintf(stderr,
            "yawsweep: YAWSWEEP_KERNEL=%s: not a kernel this CPU runs (generic, avx2, avx512); "
            "using generic\n",
            refused);
  for (size_t i = 0; i < N_VERBS; i++)
    if (strcmp(verb, VERBS[i].name) == 0)
      return VERBS[i].fn(argc - 1, argv + 1);
  if (strcmp(verb, "--version") == 0)
    return version();
  if (strcmp(verb, "--help") == 0 || strcmp(verb, "-h") == 0 || strcmp(verb, "help") == 0) {
    main_usage(stdout);
    return 0;
  }
  fprintf(stderr, "yawsweep: unknown verb '%s'\n", verb);
  main_usage(stderr);
  return EXIT_USAGE;
}
