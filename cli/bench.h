/* bench.h: the `yawsweep bench` verb (cli/bench.c). */
#ifndef YS_CLI_BENCH_H
#define YS_CLI_BENCH_H

int ys_cli_bench(int argc, char **argv);

#endif
