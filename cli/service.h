/* service.h: the service verbs of the yawsweep command line (run,
 * coordinator, worker, serve, listen, status), implemented in the
 * yawsweep_service library. Each takes the verb's argv (argv[0] is the verb),
 * handles --help, and returns the process exit code: 0 success, 1 failure,
 * 2 bad usage. */
#ifndef YAWSWEEP_CLI_SERVICE_H
#define YAWSWEEP_CLI_SERVICE_H

#ifdef __cplusplus
extern "C" {
#endif

/* yawsweep run [JOB.yaml] [--workers N] [--output FILE] */
int ys_cli_run(int argc, char **argv);
/* yawsweep coordinator JOB.yaml... | --demo */
int ys_cli_coordinator(int argc, char **argv);
/* yawsweep worker [--threads N] [--id NAME] */
int ys_cli_worker(int argc, char **argv);
/* yawsweep serve TABLE.nc... */
int ys_cli_serve(int argc, char **argv);
/* yawsweep listen [--output FILE] [--count N] */
int ys_cli_listen(int argc, char **argv);
/* yawsweep status [--wait S] [--workers N] */
int ys_cli_status(int argc, char **argv);

#ifdef __cplusplus
}
#endif
#endif
