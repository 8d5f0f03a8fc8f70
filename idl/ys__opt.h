/* ys__opt.h: the options of a verb as data. One row per option (its name,
 * kind, range, destination, default and help) drives getopt_long, the
 * parsing of every value with its range check, the defaults and the --help
 * text, for every verb of the yawsweep program (cli/, worker/,
 * coordinator/). The bus options every service verb takes (--domain,
 * --dds-config, --dds-tag, --security, --identity, -q, -v) are rows here
 * too (ys__dds_opt_rows). Part of the programs' runtime (opt.c): it prints
 * its usage messages and the help. */
#ifndef YS__OPT_H
#define YS__OPT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "ys__bus.h"

typedef enum ys__opt_kind {
  YS__OPT_FLAG,   /* int: set to ival (1 when ival is 0) */
  YS__OPT_INT,    /* int in [lo, hi] */
  YS__OPT_UINT,   /* unsigned in [lo, hi] */
  YS__OPT_LONG,   /* long in [lo, hi] */
  YS__OPT_DOUBLE, /* double in [lo, hi] */
  YS__OPT_STRING, /* const char *, lo to hi characters (hi 0: any), of `charset` when given */
  YS__OPT_CHOICE, /* int: values[k] (or k) for the k-th word of `choices` ("a|b|c") */
  YS__OPT_SIZE,   /* uint64_t bytes: a number with K, M, G or T (powers of 1024) */
  YS__OPT_SET,    /* int: set to ival (a flag that stores any value, 0 too) */
  YS__OPT_FUNC    /* fn(destination struct, argument, verb): the verb's own parser */
} ys__opt_kind;

typedef struct ys__opt {
  const char *name; /* long name without "--" */
  int short_name;   /* 'n' for -n, 0 for none */
  ys__opt_kind kind;
  size_t off; /* destination in the verb's options (the bus's for ys__dds_opt_rows) */
  double lo, hi;
  const char *arg;  /* placeholder in the help ("N", "FILE"); NULL: takes no argument */
  const char *help; /* lines separated by '\n'; NULL hides the option from --help */
  const char *dflt; /* the default as --help shows it; NULL: none shown */
  int has_def;      /* 1: def (or def_s) is stored before parsing */
  double def;
  const char *def_s;
  const char *choices;
  const int *values;
  int ival;
  const char *charset;
  /* FUNC: 0 parsed, nonzero an exit code (the message printed) */
  int (*fn)(void *dst, const char *arg, const char *verb);
} ys__opt;

/* A verb: its help around the rows, and whether the bus options follow. */
typedef struct ys__verb_spec {
  const char *verb;
  const char *usage; /* the first lines of --help, up to the options */
  const char *after; /* text after the options (NULL: none) */
  const ys__opt *opts;
  size_t n_opts;
  int bus;      /* 1: ys__dds_opt_rows too, and -q, -v */
  int quiet;    /* without bus: 1 takes -q, --quiet (into *quiet_out) */
  int bad_exit; /* exit code of a bad option value (2 if 0) */
} ys__verb_spec;

#define YS__OPT_ROWS(a) (a), (sizeof(a) / sizeof((a)[0]))

/* The rows run and coordinator share: --progress WHEN and --no-progress
 * into an int (-1 auto, 1 always, 0 never). */
extern const int ys__progress_values[3];
#define YS__OPT_PROGRESS_ROWS(type, member)                                                        \
  {.name = "progress",                                                                             \
   .kind = YS__OPT_CHOICE,                                                                         \
   .off = offsetof(type, member),                                                                  \
   .choices = "auto|always|never",                                                                 \
   .values = ys__progress_values,                                                                  \
   .arg = "WHEN",                                                                                  \
   .help = "progress bar: auto (on a terminal), always or never",                                  \
   .dflt = "auto",                                                                                 \
   .has_def = 1,                                                                                   \
   .def = -1},                                                                                     \
  {                                                                                                \
    .name = "no-progress", .kind = YS__OPT_SET, .off = offsetof(type, member), .ival = 0,          \
    .help = "same as --progress never"                                                             \
  }

/* The rows run and coordinator share for the coordinator's journal:
 * --journal-sync normal|full into an int (0, 1), --journal-group N and
 * --journal-group-ms MS into unsigneds. */
extern const int ys__journal_sync_values[2];
#define YS__OPT_JOURNAL_ROWS(type, sync, group, group_ms)                                          \
  {.name = "journal-sync",                                                                         \
   .kind = YS__OPT_CHOICE,                                                                         \
   .off = offsetof(type, sync),                                                                    \
   .choices = "normal|full",                                                                       \
   .values = ys__journal_sync_values,                                                              \
   .arg = "MODE",                                                                                  \
   .help = "normal (survives a crash of the process) or full\n(fsync every commit: survives "      \
           "power loss too)",                                                                      \
   .dflt = "normal"},                                                                              \
      {.name = "journal-group",                                                                    \
       .kind = YS__OPT_UINT,                                                                       \
       .off = offsetof(type, group),                                                               \
       .lo = 1,                                                                                    \
       .hi = 1 << 16,                                                                              \
       .arg = "N",                                                                                 \
       .help = "results committed to the journal in one transaction at\nmost (1: each result "     \
               "its own); a crash loses at most\nthe open group, which is computed again",         \
       .dflt = "64",                                                                               \
       .has_def = 1,                                                                               \
       .def = 64},                                                                                 \
  {                                                                                                \
    .name = "journal-group-ms", .kind = YS__OPT_UINT, .off = offsetof(type, group_ms), .lo = 0,    \
    .hi = 600000, .arg = "MS",                                                                     \
    .help = "ms a journal group stays open at most (0: committed at\nevery turn of the loop)",     \
    .dflt = "200", .has_def = 1, .def = 200                                                        \
  }

/* --yaws-per-item N|auto|off: -1 auto, 0 off, else N in [1, 100000].
 * @retval 0, 2 bad (message printed) */
int ys__parse_yaws_per_item(const char *verb, const char *s, long *out);

/* Parses argv (argv[0] is the verb) by the spec's rows into o (and dds,
 * NULL unless spec->bus), after storing every row's default. Operands are
 * left at argv[*first .. argc). -h prints the help.
 * @retval 0 parsed, -1 the help was printed (exit 0), or the exit code of a
 *         usage error, whose message is printed */
int ys__opts_parse(const ys__verb_spec *spec, int argc, char **argv, void *o, ys__dds_opts *dds,
                   int *first /* out */);
/* The help: usage, a line (or more) per row, the bus options, after. */
void ys__opts_help(const ys__verb_spec *spec, FILE *f);

/* Prints "yawsweep VERB: <fmt with arg>" and the --help hint to stderr.
 * @retval 2 (the usage exit code) */
int ys__usage_error(const char *verb, const char *fmt, const char *arg);

/* The number, size and text rules of the rows, for a verb's own parser
 * (FUNC rows, operands). @retval 0 parsed, 2 bad (message printed) */
int ys__parse_long(const char *verb, const char *opt, const char *s, long lo, long hi, long *out);
int ys__parse_double(const char *verb, const char *opt, const char *s, double lo, double hi,
                     double *out);
int ys__parse_size(const char *verb, const char *opt, const char *s, uint64_t *out);

#endif
