/* opt.c: the options of a verb as data (ys__opt.h): getopt_long's table,
 * each value parsed by its row's kind and range, the defaults and --help,
 * all from the rows; and the bus options every service verb takes. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ys__opt.h"
#include "ys__participant.h"

#define MAX_ROWS 64

int ys__usage_error(const char *verb, const char *fmt, const char *arg)
{
  fprintf(stderr, "yawsweep %s: ", verb);
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "\nTry 'yawsweep %s --help'.\n", verb);
  return 2;
}

int ys__parse_long(const char *verb, const char *opt, const char *s, long lo, long hi, long *out)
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

int ys__parse_double(const char *verb, const char *opt, const char *s, double lo, double hi,
                     double *out)
{
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || (errno == ERANGE && !isfinite(v))) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not a number\n", verb, opt, s);
    return 2;
  }
  if (!isfinite(v)) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not a finite number\n", verb, opt, s);
    return 2;
  }
  if (v < lo || v > hi) {
    fprintf(stderr, "yawsweep %s: %s: '%s' is not a number in [%g, %g]\n", verb, opt, s, lo, hi);
    return 2;
  }
  *out = v;
  return 0;
}

int ys__parse_size(const char *verb, const char *opt, const char *s, uint64_t *out)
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

const int ys__progress_values[3] = {-1, 1, 0};
const int ys__journal_sync_values[2] = {0, 1};

int ys__parse_yaws_per_item(const char *verb, const char *s, long *out)
{
  if (strcmp(s, "auto") == 0) {
    *out = -1;
    return 0;
  }
  if (strcmp(s, "off") == 0) {
    *out = 0;
    return 0;
  }
  char *end;
  errno = 0;
  const long v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < 1 || v > 100000)
    return ys__usage_error(verb,
                           "--yaws-per-item: '%s' is not auto, off or a number of yaws in "
                           "[1, 100000]",
                           s);
  *out = v;
  return 0;
}

/* ---- the bus options ---------------------------------------------------- */

static int set_quiet(void *dst, const char *arg, const char *verb)
{
  (void)dst, (void)arg, (void)verb;
  ys__verbosity = 0;
  return 0;
}

static int set_verbose(void *dst, const char *arg, const char *verb)
{
  (void)dst, (void)arg, (void)verb;
  ys__verbosity = 2;
  return 0;
}

/* The discovery tag goes into Cyclone's XML configuration: only characters
 * that need no escaping there (and in a file name or a log line). */
static const char TAG_CHARS[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-";

static const ys__opt DDS_ROWS[] = {
    {.name = "domain",
     .kind = YS__OPT_INT,
     .off = offsetof(ys__dds_opts, domain),
     .lo = 0,
     .hi = 229,
     .arg = "ID",
     .help = "DDS domain id",
     .dflt = "the configuration's, 0"},
    {.name = "dds-config",
     .kind = YS__OPT_STRING,
     .off = offsetof(ys__dds_opts, config),
     .arg = "FILE",
     .help = "Cyclone DDS configuration",
     .dflt = "$CYCLONEDDS_URI, else the\nshipped deploy/cyclonedds-loopback.xml"},
    {.name = "dds-tag",
     .kind = YS__OPT_STRING,
     .off = offsetof(ys__dds_opts, tag),
     .lo = 1,
     .hi = 100,
     .charset = TAG_CHARS,
     .arg = "TAG",
     .help = "Cyclone discovery tag: only processes with the same tag meet"},
    {.name = "security",
     .kind = YS__OPT_STRING,
     .off = offsetof(ys__dds_opts, security),
     .lo = 1,
     .arg = "DIR",
     .help = "join with DDS Security: identities, governance and permissions\nmade by 'yawsweep "
             "security init DIR'",
     .dflt = "$YAWSWEEP_SECURITY"},
    {.name = "identity",
     .kind = YS__OPT_STRING,
     .off = offsetof(ys__dds_opts, identity),
     .lo = 1,
     .hi = 63,
     .charset = "-",
     .arg = "NAME",
     .help = "the identity under DIR",
     .dflt = "this verb's role"},
    {.name = "quiet",
     .short_name = 'q',
     .kind = YS__OPT_FUNC,
     .fn = set_quiet,
     .help = "errors only"},
    {.name = "verbose",
     .short_name = 'v',
     .kind = YS__OPT_FUNC,
     .fn = set_verbose,
     .help = "more detail"},
};
#define N_DDS_ROWS (sizeof(DDS_ROWS) / sizeof(DDS_ROWS[0]))

/* ---- parsing ------------------------------------------------------------ */

static void *dest(void *base, const ys__opt *r)
{
  return (char *)base + r->off;
}

static void store_default(void *base, const ys__opt *r)
{
  if (!r->has_def)
    return;
  void *p = dest(base, r);
  switch (r->kind) {
  case YS__OPT_FLAG:
  case YS__OPT_SET:
  case YS__OPT_INT:
  case YS__OPT_CHOICE: *(int *)p = (int)r->def; break;
  case YS__OPT_UINT: *(unsigned *)p = (unsigned)r->def; break;
  case YS__OPT_LONG: *(long *)p = (long)r->def; break;
  case YS__OPT_DOUBLE: *(double *)p = r->def; break;
  case YS__OPT_STRING: *(const char **)p = r->def_s; break;
  case YS__OPT_SIZE: *(uint64_t *)p = (uint64_t)r->def; break;
  case YS__OPT_FUNC: break;
  }
}

/* The k-th word of "a|b|c" and its length; 0 past the last. */
static int choice(const char *choices, size_t k, const char **w, size_t *n)
{
  const char *p = choices;
  for (size_t i = 0; i < k; i++) {
    p = strchr(p, '|');
    if (p == NULL)
      return 0;
    p++;
  }
  const char *e = strchr(p, '|');
  *w = p;
  *n = e ? (size_t)(e - p) : strlen(p);
  return 1;
}

static int parse_choice(const char *verb, const ys__opt *r, const char *s, int *out)
{
  const char *w;
  size_t n;
  for (size_t k = 0; choice(r->choices, k, &w, &n); k++)
    if (strlen(s) == n && strncmp(s, w, n) == 0) {
      *out = r->values ? r->values[k] : (int)k;
      return 0;
    }
  char list[256];
  size_t used = 0;
  for (size_t k = 0; choice(r->choices, k, &w, &n) && used + n + 3 < sizeof(list); k++)
    used += (size_t)snprintf(list + used, sizeof(list) - used, "%s%.*s", k ? ", " : "", (int)n, w);
  fprintf(stderr, "yawsweep %s: --%s: '%s' is not one of %s\n", verb, r->name, s, list);
  return 2;
}

static int parse_string(const char *verb, const ys__opt *r, const char *s, const char **out)
{
  const size_t n = strlen(s);
  int ok = n >= (size_t)r->lo && (r->hi == 0 || n <= (size_t)r->hi);
  /* A charset of "-" means any character but '/'. */
  if (ok && r->charset != NULL)
    ok = strcmp(r->charset, "-") == 0 ? strchr(s, '/') == NULL : strspn(s, r->charset) == n;
  if (!ok) {
    char what[160];
    snprintf(what, sizeof(what), "--%s: '%%s' must be %g to %g characters%s", r->name, r->lo, r->hi,
             r->charset == NULL             ? ""
             : strcmp(r->charset, "-") == 0 ? " without '/'"
                                            : " of A-Z, a-z, 0-9, '_', '.' and '-'");
    if (r->hi == 0)
      snprintf(what, sizeof(what), "--%s: %s", r->name,
               n == 0 ? "empty value" : "'%s' is not a valid value");
    return ys__usage_error(verb, what, s);
  }
  *out = s;
  return 0;
}

static int parse_value(const char *verb, const ys__opt *r, const char *arg, void *base)
{
  char opt[80];
  snprintf(opt, sizeof(opt), "--%s", r->name);
  void *p = dest(base, r);
  long l;
  double d;
  int rc;
  switch (r->kind) {
  case YS__OPT_FLAG: *(int *)p = r->ival ? r->ival : 1; return 0;
  case YS__OPT_SET: *(int *)p = r->ival; return 0;
  case YS__OPT_INT:
  case YS__OPT_UINT:
  case YS__OPT_LONG:
    if ((rc = ys__parse_long(verb, opt, arg, (long)r->lo, (long)r->hi, &l)) != 0)
      return rc;
    if (r->kind == YS__OPT_INT)
      *(int *)p = (int)l;
    else if (r->kind == YS__OPT_UINT)
      *(unsigned *)p = (unsigned)l;
    else
      *(long *)p = l;
    return 0;
  case YS__OPT_DOUBLE:
    if ((rc = ys__parse_double(verb, opt, arg, r->lo, r->hi, &d)) != 0)
      return rc;
    *(double *)p = d;
    return 0;
  case YS__OPT_STRING: return parse_string(verb, r, arg, (const char **)p);
  case YS__OPT_CHOICE: return parse_choice(verb, r, arg, (int *)p);
  case YS__OPT_SIZE: return ys__parse_size(verb, opt, arg, (uint64_t *)p);
  case YS__OPT_FUNC: return r->fn(base, arg, verb);
  }
  return 2;
}

int ys__opts_parse(const ys__verb_spec *spec, int argc, char **argv, void *o, ys__dds_opts *dds,
                   int *first)
{
  const size_t n_dds = spec->bus ? N_DDS_ROWS : 0;
  const size_t n = spec->n_opts + n_dds;
  if (n + 2 > MAX_ROWS)
    return ys__usage_error(spec->verb, "%s", "too many options (opt.c MAX_ROWS)");
  struct option lo[MAX_ROWS + 1];
  /* ':' first: a missing value is told from an unknown option. */
  char shorts[2 * MAX_ROWS + 4] = ":h";
  size_t ns = 2;
  for (size_t k = 0; k < n; k++) {
    const ys__opt *r = k < spec->n_opts ? &spec->opts[k] : &DDS_ROWS[k - spec->n_opts];
    store_default(k < spec->n_opts ? o : (void *)dds, r);
    lo[k] = (struct option){r->name, r->arg ? required_argument : no_argument, NULL, 256 + (int)k};
    if (r->short_name) {
      shorts[ns++] = (char)r->short_name;
      if (r->arg)
        shorts[ns++] = ':';
    }
  }
  size_t m = n;
  lo[m++] = (struct option){"help", no_argument, NULL, 'h'};
  if (!spec->bus && spec->quiet) {
    lo[m++] = (struct option){"quiet", no_argument, NULL, 'q'};
    shorts[ns++] = 'q';
  }
  lo[m] = (struct option){NULL, 0, NULL, 0};
  shorts[ns] = '\0';
  const int bad = spec->bad_exit ? spec->bad_exit : 2;
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, shorts, lo, NULL)) != -1) {
    if (c == 'h') {
      ys__opts_help(spec, stdout);
      return -1;
    }
    if (c == 'q' && !spec->bus && spec->quiet) {
      ys__verbosity = 0;
      continue;
    }
    size_t k = n;
    if (c >= 256 && c < 256 + (int)n)
      k = (size_t)(c - 256);
    else
      for (size_t j = 0; j < n && k == n; j++) {
        const ys__opt *r = j < spec->n_opts ? &spec->opts[j] : &DDS_ROWS[j - spec->n_opts];
        if (r->short_name == c)
          k = j;
      }
    if (k == n) {
      if (c == ':')
        return ys__usage_error(spec->verb, "option '%s' needs a value", argv[optind - 1]);
      return ys__usage_error(spec->verb, "unknown option '%s'", argv[optind - 1]);
    }
    const ys__opt *r = k < spec->n_opts ? &spec->opts[k] : &DDS_ROWS[k - spec->n_opts];
    const int rc = parse_value(spec->verb, r, optarg, k < spec->n_opts ? o : (void *)dds);
    if (rc != 0)
      return rc == 2 ? bad : rc;
  }
  *first = optind;
  return 0;
}

/* ---- help --------------------------------------------------------------- */

#define HELP_COL 21

static void help_row(FILE *f, const ys__opt *r)
{
  if (r->help == NULL)
    return;
  char left[96];
  if (r->short_name)
    snprintf(left, sizeof(left), "  -%c, --%s%s%s", r->short_name, r->name, r->arg ? " " : "",
             r->arg ? r->arg : "");
  else
    snprintf(left, sizeof(left), "  --%s%s%s", r->name, r->arg ? " " : "", r->arg ? r->arg : "");
  /* The default after the text, on a line of its own when it would make
   * the last line longer than 79 columns. */
  char text[1024];
  const char *last = strrchr(r->help, '\n');
  const size_t last_len = strlen(last ? last + 1 : r->help);
  const char *first_dl = r->dflt ? strchr(r->dflt, '\n') : NULL;
  const size_t dlen = r->dflt ? (first_dl ? (size_t)(first_dl - r->dflt) : strlen(r->dflt)) : 0;
  if (r->dflt != NULL)
    snprintf(text, sizeof(text), "%s%s(default %s)", r->help,
             HELP_COL + last_len + dlen + 11 > 79 ? "\n" : " ", r->dflt);
  else
    snprintf(text, sizeof(text), "%s", r->help);
  if (strlen(left) + 1 > HELP_COL)
    fprintf(f, "%s\n%*s", left, HELP_COL, "");
  else
    fprintf(f, "%-*s", HELP_COL, left);
  for (const char *p = text; *p; p++) {
    fputc(*p, f);
    if (*p == '\n')
      fprintf(f, "%*s", HELP_COL, "");
  }
  fputc('\n', f);
}

void ys__opts_help(const ys__verb_spec *spec, FILE *f)
{
  fputs(spec->usage, f);
  for (size_t k = 0; k < spec->n_opts; k++)
    help_row(f, &spec->opts[k]);
  if (spec->bus)
    for (size_t k = 0; k < N_DDS_ROWS; k++)
      help_row(f, &DDS_ROWS[k]);
  else if (spec->quiet)
    fprintf(f, "%-*s%s\n", HELP_COL, "  -q, --quiet", "errors only");
  fprintf(f, "%-*s%s\n", HELP_COL, "  -h, --help", "this help");
  if (spec->after != NULL)
    fputs(spec->after, f);
}
