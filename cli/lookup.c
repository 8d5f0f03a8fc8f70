/* lookup.c: `yawsweep lookup`, a finished table queried as a controller
 * would (one condition or a CSV of them, with the summaries and the gain in
 * the turbine's own units, and --check against the model), and
 * `yawsweep summarize`, which adds the per-pair summaries to a
 * table file. libcore only, except `lookup --bus`, which takes the table
 * from the bus (lookup_bus.c). Degrees here, radians in libcore. */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "yawsweep/angle.h"
#include "yawsweep/flags.h"
#include "yawsweep/job.h"
#include "yawsweep/lut.h"
#include "yawsweep/summary.h"
#include "yawsweep/table.h"
#include "ys__cli.h"
#include "ys__opt.h"
#include "ys__participant.h"
#include "ys__point_out.h"

enum { EXIT_INPUT = 1, EXIT_USAGE = 2, EXIT_FAILED = 3 };
enum { FMT_TEXT, FMT_CSV, FMT_JSON };

static void report(const char *verb, const ys_diag *d, int rc)
{
  char buf[1400];
  fprintf(stderr, "yawsweep %s: %s (%s)\n", verb, ys_diag_format(d, buf, sizeof(buf)),
          ys_strerror(rc));
}

/* Loads a job and checks that it made `t` (same hash): --check and
 * summarize solve on the model that made the table. */
static int load_job_for(const char *verb, const char *path, uint64_t job_hash, const char *job_name,
                        ys_job *job)
{
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys_job_load_yaml(path, job, &d);
  if (rc != YS_OK) {
    report(verb, &d, rc);
    return EXIT_INPUT;
  }
  if (ys_job_hash(job) != job_hash) {
    fprintf(stderr,
            "yawsweep %s: %s: job hash %016" PRIx64 " is not the table's %016" PRIx64
            " (job '%s'): give the job file that made the table\n",
            verb, path, ys_job_hash(job), job_hash, job_name);
    ys_job_free(job);
    return EXIT_INPUT;
  }
  return 0;
}

/* ---- lookup --------------------------------------------------------------- */

/* One lookup's condition, in ys_lut_eval's order (NaN gain: the nominal
 * one; NaN wind speed: the table's only one). */
typedef struct cond {
  double shear, veer_deg, yaw_deg, gain, wind_speed;
} cond;

/* Conditions from a CSV: a header naming shear, veer_deg (or veer), yaw_deg
 * (or yaw), gain and, optionally, wind_speed in any order; '#' lines and
 * blank lines skipped. */
static int read_conditions(const char *path, cond **out, size_t *n_out)
{
  FILE *f = fopen(path, "r");
  if (f == NULL) {
    fprintf(stderr, "yawsweep lookup: %s: cannot open: %s\n", path, strerror(errno));
    return EXIT_INPUT;
  }
  char line[4096];
  int col[5] = {-1, -1, -1, -1, -1}, have_header = 0, ncols = 0;
  static const char *const names[5][2] = {{"shear", "shear"},
                                          {"veer_deg", "veer"},
                                          {"yaw_deg", "yaw"},
                                          {"gain", "gain"},
                                          {"wind_speed", "wind_speed"}};
  size_t n = 0, cap = 0;
  cond *c = NULL;
  long lineno = 0;
  int rc = 0;
  while (fgets(line, sizeof(line), f)) {
    lineno++;
    line[strcspn(line, "\r\n")] = '\0';
    const char *p = line;
    while (*p == ' ' || *p == '\t')
      p++;
    if (*p == '\0' || *p == '#')
      continue;
    char *save = NULL, *tok;
    int k = 0;
    double v[64];
    for (tok = strtok_r(line, ",", &save); tok && k < 64; tok = strtok_r(NULL, ",", &save), k++) {
      while (*tok == ' ')
        tok++;
      size_t len = strlen(tok);
      while (len && tok[len - 1] == ' ')
        tok[--len] = '\0';
      if (!have_header) {
        for (int a = 0; a < 5; a++)
          if (strcmp(tok, names[a][0]) == 0 || strcmp(tok, names[a][1]) == 0)
            col[a] = k;
        continue;
      }
      char *end;
      v[k] = strtod(tok, &end);
      if (end == tok || *end != '\0' || !isfinite(v[k])) {
        fprintf(stderr, "yawsweep lookup: %s:%ld: column %d: '%s' is not a finite number\n", path,
                lineno, k + 1, tok);
        rc = EXIT_INPUT;
        goto out;
      }
    }
    if (!have_header) {
      have_header = 1;
      ncols = k;
      for (int a = 0; a < 4; a++)
        if (col[a] < 0) {
          fprintf(stderr,
                  "yawsweep lookup: %s:%ld: %s: column missing (header needs shear, "
                  "veer_deg, yaw_deg, gain, and wind_speed unless the table has one)\n",
                  path, lineno, names[a][0]);
          rc = EXIT_INPUT;
          goto out;
        }
      continue;
    }
    if (k != ncols) {
      fprintf(stderr, "yawsweep lookup: %s:%ld: %d cells, the header has %d\n", path, lineno, k,
              ncols);
      rc = EXIT_INPUT;
      goto out;
    }
    if (n == cap) {
      cap = cap ? 2 * cap : 64;
      cond *nc = realloc(c, cap * sizeof(*c));
      if (nc == NULL) {
        rc = EXIT_INPUT;
        goto out;
      }
      c = nc;
    }
    c[n++] = (cond){v[col[0]], v[col[1]], v[col[2]], v[col[3]], col[4] >= 0 ? v[col[4]] : NAN};
  }
  if (!have_header) {
    fprintf(stderr, "yawsweep lookup: %s: no header line\n", path);
    rc = EXIT_INPUT;
  }
out:
  fclose(f);
  if (rc != 0) {
    free(c);
    return rc;
  }
  *out = c;
  *n_out = n;
  return 0;
}

/* The model at one condition for --check, reusing the case while the
 * profile and the wind speed stay the same. */
typedef struct checker {
  ys_job job;
  ys_rotor *rotor;
  ys_case *c;
  double shear, veer, wind_speed;
} checker;

static int check_point(checker *k, const cond *q, ys_point *pt)
{
  const double veer = ys_angle_rad(q->veer_deg);
  if (k->c == NULL || k->shear != q->shear || k->veer != veer || k->wind_speed != q->wind_speed) {
    ys_case_destroy(k->c);
    k->c = NULL;
    const ys_profile p = ys_profile_power_law(q->shear, veer);
    /* The model at the condition's wind speed, as the sweep made the
     * table's pairs. */
    ys_model m = k->job.model;
    m.u_hub = q->wind_speed;
    int rc = ys_profile_check(&p, "--check", NULL);
    if (rc == YS_OK)
      rc = ys_case_create(k->rotor, k->job.turbine.k0, &m, &p, &k->c, NULL);
    if (rc != YS_OK)
      return rc;
    k->shear = q->shear;
    k->veer = veer;
    k->wind_speed = q->wind_speed;
  }
  const double gain = k->job.gain_relative ? q->gain * k->job.turbine.k0 : q->gain;
  return ys_case_point(k->c, ys_angle_rad(q->yaw_deg), gain, pt);
}

static void jnum(double v)
{
  if (isfinite(v))
    printf("%.17g", v);
  else
    printf("null");
}

/* The columns of a lookup row: name and value. */
typedef struct row {
  const char *name[40];
  double v[40];
  int n;
} row;

static void put(row *r, const char *name, double v)
{
  r->name[r->n] = name;
  r->v[r->n++] = v;
}

/* ---- lookup --------------------------------------------------------------- */

typedef struct lookup_opts {
  ys__dds_opts dds;
  cond one;
  const char *cond_file, *job_file, *bus_job;
  double bus_timeout;
  int method, clamp, format, check;
} lookup_opts;

#define LK(m) offsetof(lookup_opts, m)

static const int METHODS[] = {YS_LUT_LINEAR, YS_LUT_CUBIC};
static const int FORMATS[] = {FMT_TEXT, FMT_CSV, FMT_JSON};

static int bus_timeout(void *dst, const char *arg, const char *verb)
{
  lookup_opts *o = dst;
  if (ys__parse_double(verb, "--timeout", arg, -INFINITY, INFINITY, &o->bus_timeout) != 0)
    return EXIT_INPUT;
  if (o->bus_timeout <= 0)
    return ys__usage_error(verb, "--timeout: '%s' must be positive", arg);
  return 0;
}

static const ys__opt LOOKUP_ROWS[] = {
    {.name = "shear",
     .kind = YS__OPT_DOUBLE,
     .off = LK(one.shear),
     .lo = -INFINITY,
     .hi = INFINITY,
     .arg = "A",
     .help = "power-law shear exponent",
     .dflt = "0"},
    {.name = "veer",
     .kind = YS__OPT_DOUBLE,
     .off = LK(one.veer_deg),
     .lo = -INFINITY,
     .hi = INFINITY,
     .arg = "DEG",
     .help = "veer across the rotor, + = veering",
     .dflt = "0"},
    {.name = "yaw",
     .kind = YS__OPT_DOUBLE,
     .off = LK(one.yaw_deg),
     .lo = -INFINITY,
     .hi = INFINITY,
     .arg = "DEG",
     .help = "gamma = alpha(z_h) - beta, + = nacelle counter-clockwise\nof the wind seen from "
             "above",
     .dflt = "0"},
    {.name = "gain",
     .kind = YS__OPT_DOUBLE,
     .off = LK(one.gain),
     .lo = -INFINITY,
     .hi = INFINITY,
     .arg = "K",
     .help = "yawed gain in the table's kind: relative k = K/K_0, or\nabsolute N m/(rad/s)^2 "
             "low-speed shaft",
     .dflt = "nominal",
     .has_def = 1,
     .def = NAN},
    {.name = "wind-speed",
     .kind = YS__OPT_DOUBLE,
     .off = LK(one.wind_speed),
     .lo = -INFINITY,
     .hi = INFINITY,
     .arg = "U",
     .help = "hub-height wind speed, m/s",
     .dflt = "the table's, when it has one",
     .has_def = 1,
     .def = NAN},
    {.name = "conditions",
     .kind = YS__OPT_STRING,
     .off = LK(cond_file),
     .arg = "FILE.csv",
     .help = "one lookup per row; header shear,veer_deg,yaw_deg,gain\nand wind_speed (unless "
             "the table has one)"},
    {.name = "method",
     .kind = YS__OPT_CHOICE,
     .off = LK(method),
     .choices = "linear|cubic",
     .values = METHODS,
     .arg = "linear|cubic",
     .help = "multilinear, or Steffen's monotone cubic per axis",
     .dflt = "linear"},
    {.name = "clamp",
     .kind = YS__OPT_FLAG,
     .off = LK(clamp),
     .help = "clamp conditions outside the grid to its edge (the row\nsays so) instead of failing"},
    {.name = "check",
     .kind = YS__OPT_FLAG,
     .off = LK(check),
     .help = "also compute the model at the same point and print the\ninterpolation error (needs "
             "--job)"},
    {.name = "job",
     .kind = YS__OPT_STRING,
     .off = LK(job_file),
     .arg = "JOB.yaml",
     .help = "the job that made the table (checked by its hash): for\n--check, and for the "
             "gearbox ratio of the turbine units"},
    {.name = "format",
     .kind = YS__OPT_CHOICE,
     .off = LK(format),
     .choices = "text|csv|json",
     .values = FORMATS,
     .arg = "text|csv|json",
     .help = "output format",
     .dflt = "text"},
    {.name = "bus",
     .kind = YS__OPT_STRING,
     .off = LK(bus_job),
     .lo = 1,
     .arg = "JOB",
     .help = "take job JOB's table from the bus instead of a file (then the\nDDS options below "
             "say how to join it, as for listen)"},
    {.name = "timeout",
     .kind = YS__OPT_FUNC,
     .fn = bus_timeout,
     .arg = "S",
     .help = "with --bus: fail when it has not arrived in S s",
     .dflt = "30"},
};

static const ys__verb_spec LOOKUP_SPEC = {
    .verb = "lookup",
    .usage = "usage: yawsweep lookup TABLE.nc [--shear A --veer DEG --yaw DEG --gain K\n"
             "                       --wind-speed U | --conditions FILE.csv] [options]\n"
             "       yawsweep lookup --bus JOB [--timeout S] [DDS options] [the same]\n"
             "\n"
             "P_r, Omega_r, T_r and F_r of a finished table at any condition, as a controller\n"
             "gets them (libcore's yawsweep/lut.h), with the table's summaries there when it has\n"
             "them (yawsweep summarize) and the gain in the turbine's own units. With --bus the\n"
             "table comes from the DDS bus (yawsweep/Table and its chunks, as yawsweep serve or\n"
             "a coordinator publish it), reassembled and checked into the lookup table.\n"
             "\n",
    .after =
        "\n"
        "A lookup whose cells failed or were never computed gives no numbers (status\n"
        "failed); one that used flagged cells says flagged. Gains: gain_Nm_s2 is K on the\n"
        "low-speed shaft; vs_rgn2k_discon = K/N^3 (ROSCO DISCON.IN VS_Rgn2K, N m/(rad/s)^2\n"
        "generator side); vs_rgn2k_servodyn = K/N^3 (pi/30)^2 (ServoDyn VS_Rgn2K, N m/rpm^2).\n"
        "Exit: 0 every lookup answered, 1 bad input, 2 usage, 3 some lookup failed.\n",
    .opts = YS__OPT_ROWS(LOOKUP_ROWS),
    .bus = 1,
    .bad_exit = EXIT_INPUT,
};

/* What every lookup of a run shares. */
typedef struct lookup_run {
  const lookup_opts *o;
  const ys_lut *lut;
  const ys_lut_info *info;
  const ys_summary *sum;
  ys_lut_work *w;
  checker *k;
  double gearbox;
} lookup_run;

/* The first lines (text) or the opening (JSON) of the output. */
static void print_head(const lookup_run *x)
{
  const lookup_opts *o = x->o;
  const ys_lut_info *info = x->info;
  if (o->format == FMT_TEXT) {
    printf("# table %s (job hash %016" PRIx64 "): turbine %s, model %s (induction %s), "
           "%zu shear x %zu veer x %zu wind speed x %zu yaw x %zu gain, %zu failed, %zu flagged "
           "cells; %s lookup%s%s\n",
           info->job_name, info->job_hash, info->turbine_name, info->model_name, info->induction,
           info->n[YS_LUT_AXIS_SHEAR], info->n[YS_LUT_AXIS_VEER], info->n[YS_LUT_AXIS_WIND_SPEED],
           info->n[YS_LUT_AXIS_YAW], info->n[YS_LUT_AXIS_GAIN], info->n_failed, info->n_flagged,
           o->method == YS_LUT_LINEAR ? "multilinear" : "monotone cubic",
           o->clamp ? ", clamped" : "", o->bus_job != NULL ? "; from the bus" : "");
    printf("# wind speed %g to %g m/s; turbine: rotor diameter %g m, hub height %g m, rated power "
           "%g W, gearbox ratio %g, tilt %g deg, cone %g deg (nan: the table does not say)\n",
           info->lo[YS_LUT_AXIS_WIND_SPEED], info->hi[YS_LUT_AXIS_WIND_SPEED], info->rotor_diameter,
           info->hub_height, info->rated_power, info->gearbox_ratio, ys_angle_deg(info->tilt),
           ys_angle_deg(info->cone));
    double kd, ks;
    ys_gain_units(info->k0, x->gearbox, &kd, &ks);
    printf("# K_0 %.6g N m/(rad/s)^2 low-speed shaft; gearbox ratio %g: DISCON VS_Rgn2K %.6g "
           "N m/(rad/s)^2, ServoDyn VS_Rgn2K %.6g N m/rpm^2 (generator side)%s\n",
           info->k0, x->gearbox, kd, ks,
           isnan(x->gearbox) ? "; give --job or summarize the table for the gearbox ratio" : "");
    if (info->n_sources == 0)
      printf("# turbine sources: none recorded (the built-in turbine, or a table from before "
             "they were kept)\n");
    for (size_t i = 0; i < info->n_sources; i++)
      printf("# turbine source: %s  %s\n", info->sources[i].sha256, info->sources[i].path);
    if (x->sum == NULL)
      printf("# no summaries in this table (yawsweep summarize TABLE --job JOB adds them)\n");
  } else if (o->format == FMT_JSON) {
    printf("{\"table\": \"%s\", \"job_hash\": \"%016" PRIx64 "\", \"method\": \"%s\", "
           "\"turbine_k0\": ",
           info->job_name, info->job_hash, o->method == YS_LUT_LINEAR ? "linear" : "cubic");
    jnum(info->k0);
    printf(", \"gearbox_ratio\": ");
    jnum(x->gearbox);
    printf(", \"turbine\": {\"rotor_diameter\": ");
    jnum(info->rotor_diameter);
    printf(", \"hub_height\": ");
    jnum(info->hub_height);
    printf(", \"rated_power\": ");
    jnum(info->rated_power);
    printf(", \"tilt_deg\": ");
    jnum(ys_angle_deg(info->tilt));
    printf(", \"cone_deg\": ");
    jnum(ys_angle_deg(info->cone));
    printf(", \"sources\": [");
    for (size_t i = 0; i < info->n_sources; i++) {
      printf("%s{\"path\": ", i ? ", " : "");
      ys__pt_json_str(stdout, info->sources[i].path);
      printf(", \"sha256\": \"%s\"}", info->sources[i].sha256);
    }
    printf("]}, \"lookups\": [");
  }
}

/* The values of lookup q into rw: the condition, the ratios, the gain in
 * the turbine's units, the summaries, and with --check the model's. */
static void fill_row(const lookup_run *x, const cond *q, const ys_lut_result *res, row *rw,
                     int *check_rc)
{
  const ys_lut_info *info = x->info;
  put(rw, "shear", q->shear);
  put(rw, "veer_deg", q->veer_deg);
  put(rw, "yaw_deg", q->yaw_deg);
  put(rw, "gain", q->gain);
  put(rw, "wind_speed", q->wind_speed);
  put(rw, "power_ratio", res->power_ratio);
  put(rw, "rotor_speed_ratio", res->rotor_speed_ratio);
  put(rw, "torque_ratio", res->torque_ratio);
  put(rw, "thrust_ratio", res->thrust_ratio);
  const double k_abs = info->gain_relative ? q->gain * info->k0 : q->gain;
  double kd, ks;
  ys_gain_units(k_abs, x->gearbox, &kd, &ks);
  put(rw, "gain_Nm_s2", k_abs);
  put(rw, "vs_rgn2k_discon", kd);
  put(rw, "vs_rgn2k_servodyn", ks);
  if (x->sum != NULL) {
    ys_summary_point sp;
    ys_lut_summary_at(x->lut, q->shear, ys_angle_rad(q->veer_deg), ys_angle_rad(q->yaw_deg),
                      q->wind_speed, &sp);
    put(rw, "pp_neg", sp.pp_neg);
    put(rw, "pp_pos", sp.pp_pos);
    put(rw, "pp_all", sp.pp_all);
    put(rw, "asymmetry", sp.asymmetry);
    put(rw, "gain_opt", sp.gain_opt);
    ys_gain_units(sp.gain_opt * x->sum->k0, x->gearbox, &kd, &ks);
    put(rw, "gain_opt_discon", kd);
    put(rw, "power_gain_opt", sp.power_gain_opt);
    put(rw, "yaw_max_deg", ys_angle_deg(sp.yaw_max));
  }
  *check_rc = YS_OK;
  if (x->o->check) {
    static const char *const model_cols[4] = {"model_power_ratio", "model_rotor_speed_ratio",
                                              "model_torque_ratio", "model_thrust_ratio"};
    static const char *const err_cols[4] = {"error_power_ratio", "error_rotor_speed_ratio",
                                            "error_torque_ratio", "error_thrust_ratio"};
    ys_point pt;
    *check_rc = check_point(x->k, q, &pt);
    const double m[4] = {pt.power_ratio, pt.rotor_speed_ratio, pt.torque_ratio, pt.thrust_ratio};
    const double l4[4] = {res->power_ratio, res->rotor_speed_ratio, res->torque_ratio,
                          res->thrust_ratio};
    for (int j = 0; j < 4; j++)
      put(rw, model_cols[j], *check_rc == YS_OK ? m[j] : NAN);
    for (int j = 0; j < 4; j++)
      put(rw, err_cols[j], *check_rc == YS_OK ? l4[j] - m[j] : NAN);
  }
}

/* Lookup i (condition q), printed in the run's format. @retval its status */
static int one_lookup(const lookup_run *x, size_t i, const cond *q)
{
  const lookup_opts *o = x->o;
  ys_lut_result res;
  const int st = ys_lut_eval(x->lut, (ys_lut_method)o->method, o->clamp ? YS_LUT_CLAMP : 0,
                             q->shear, ys_angle_rad(q->veer_deg), ys_angle_rad(q->yaw_deg), q->gain,
                             q->wind_speed, x->w, &res);
  row rw = {.n = 0};
  int check_rc;
  fill_row(x, q, &res, &rw, &check_rc);
  char where[128], fl[256];
  ys_lut_where_describe(res.where, where, sizeof(where));
  ys_flags_describe(res.flags, fl, sizeof(fl));
  const char *status =
      st == YS_OK ? "ok" : (ys_status_name(st) != NULL ? ys_status_name(st) : "failed");
  if (o->format == FMT_CSV) {
    if (i == 0) {
      for (int j = 0; j < rw.n; j++)
        printf("%s,", rw.name[j]);
      printf("where,flags,status\n");
    }
    for (int j = 0; j < rw.n; j++)
      printf("%.17g,", rw.v[j]);
    for (char *c = fl; *c; c++)
      if (*c == ',')
        *c = '|';
    printf("%s,%s,%s\n", where, fl, status);
  } else if (o->format == FMT_JSON) {
    printf("%s{", i ? ", " : "");
    for (int j = 0; j < rw.n; j++) {
      printf("\"%s\": ", rw.name[j]);
      jnum(rw.v[j]);
      printf(", ");
    }
    printf("\"where\": \"%s\", \"flags\": \"%s\", \"status\": \"%s\"}", where, fl, status);
  } else {
    printf("shear %g  veer %g deg  yaw %g deg  gain %g  wind %g m/s: P_r %.6f  Omega_r %.6f  "
           "T_r %.6f  F_r %.6f  [%s%s%s]\n",
           q->shear, q->veer_deg, q->yaw_deg, q->gain, q->wind_speed, res.power_ratio,
           res.rotor_speed_ratio, res.torque_ratio, res.thrust_ratio, where, res.flags ? ": " : "",
           res.flags ? fl : "");
    if (st != YS_OK)
      printf("  no value: %s\n", ys_strerror(st));
    for (int j = 9; j < rw.n; j++)
      printf("  %-24s %.6g\n", rw.name[j], rw.v[j]);
    if (o->check && check_rc != YS_OK)
      printf("  model: %s\n", ys_strerror(check_rc));
  }
  return st;
}

/* The conditions: the file's rows, or the one of the options; a gain not
 * given is the nominal one, a wind speed not given the table's only one
 * (a table of several needs it). @retval 0, or an exit code (message
 * printed) */
static int conditions(const lookup_opts *o, const ys_lut_info *info, cond **out, size_t *n)
{
  const double nominal = info->gain_relative ? 1.0 : info->k0;
  const size_t nw = info->n[YS_LUT_AXIS_WIND_SPEED];
  if (o->cond_file != NULL) {
    if (read_conditions(o->cond_file, out, n) != 0)
      return EXIT_INPUT;
  } else {
    if ((*out = malloc(sizeof(cond))) == NULL)
      return EXIT_INPUT;
    (*out)[0] = o->one;
    *n = 1;
  }
  for (size_t i = 0; i < *n; i++) {
    cond *q = &(*out)[i];
    if (isnan(q->gain))
      q->gain = nominal;
    if (isnan(q->wind_speed)) {
      if (nw != 1) {
        fprintf(stderr,
                "yawsweep lookup: %s: the table has %zu wind speeds (%g to %g m/s): give "
                "--wind-speed, or a wind_speed column in --conditions\n",
                o->cond_file != NULL ? o->cond_file : "--wind-speed", nw,
                info->lo[YS_LUT_AXIS_WIND_SPEED], info->hi[YS_LUT_AXIS_WIND_SPEED]);
        free(*out);
        *out = NULL;
        return EXIT_INPUT;
      }
      q->wind_speed = info->lo[YS_LUT_AXIS_WIND_SPEED];
    }
  }
  return 0;
}

static int lookup_main(const lookup_opts *o, const char *path)
{
  const char *V = "lookup";
  ys_diag d;
  ys_diag_clear(&d);
  ys_lut *lut = NULL;
  int rc;
  if (o->bus_job != NULL) {
    if (ys__lookup_lut_from_bus(&o->dds, o->bus_job, o->bus_timeout, &lut) != 0)
      return EXIT_INPUT;
  } else if ((rc = ys_lut_open_netcdf(path, &lut, &d)) != YS_OK) {
    report(V, &d, rc);
    return EXIT_INPUT;
  }
  lookup_run x = {.o = o, .lut = lut, .info = ys_lut_get_info(lut), .sum = ys_lut_get_summary(lut)};
  cond *conds = NULL;
  size_t n_cond = 0;
  int exit_code = EXIT_INPUT;
  checker k = {0};
  int have_job = 0;
  x.k = &k;
  if (ys_lut_work_create(&x.w) != YS_OK)
    goto out;
  if (o->job_file != NULL) {
    if (load_job_for(V, o->job_file, x.info->job_hash, x.info->job_name, &k.job) != 0)
      goto out;
    have_job = 1;
    if (o->check && (rc = ys_rotor_create(&k.job.turbine, k.job.model.n_radial,
                                          k.job.model.n_azimuth, &k.rotor)) != YS_OK) {
      fprintf(stderr, "yawsweep lookup: cannot discretise the rotor: %s\n", ys_strerror(rc));
      goto out;
    }
  }
  if (conditions(o, x.info, &conds, &n_cond) != 0)
    goto out;
  x.gearbox = isfinite(x.info->gearbox_ratio) ? x.info->gearbox_ratio
              : x.sum != NULL                 ? x.sum->gearbox_ratio
              : have_job                      ? k.job.turbine.gearbox_ratio
                                              : NAN;
  print_head(&x);
  int failed = 0;
  for (size_t i = 0; i < n_cond; i++)
    failed += one_lookup(&x, i, &conds[i]) != YS_OK;
  if (o->format == FMT_JSON)
    printf("]}\n");
  if (failed)
    fprintf(stderr, "yawsweep lookup: %d of %zu lookups gave no value (see status)\n", failed,
            n_cond);
  exit_code = failed ? EXIT_FAILED : 0;
out:
  free(conds);
  ys_case_destroy(k.c);
  ys_rotor_destroy(k.rotor);
  if (have_job)
    ys_job_free(&k.job);
  ys_lut_work_destroy(x.w);
  ys_lut_destroy(lut);
  return exit_code;
}

int ys_cli_lookup(int argc, char **argv)
{
  const char *V = "lookup";
  lookup_opts o;
  memset(&o, 0, sizeof(o));
  ys__dds_opts_init(&o.dds);
  o.dds.role = "controller";
  o.bus_timeout = 30.0;
  int optind_, rc = ys__opts_parse(&LOOKUP_SPEC, argc, argv, &o, &o.dds, &optind_);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if (o.bus_job == NULL && optind_ + 1 != argc)
    return ys__usage_error(V, "%s", optind_ >= argc ? "no table: give TABLE.nc" : "one table only");
  if (o.bus_job != NULL && optind_ != argc)
    return ys__usage_error(V, "%s", "--bus takes the table from the bus: give no TABLE.nc");
  if (o.check && o.job_file == NULL)
    return ys__usage_error(V, "%s", "--check needs --job JOB.yaml (the job that made the table)");
  return lookup_main(&o, o.bus_job != NULL ? NULL : argv[optind_]);
}

/* ---- summarize ------------------------------------------------------------ */

typedef struct summarize_opts {
  const char *job_file;
} summarize_opts;

static const ys__opt SUMMARIZE_ROWS[] = {
    {.name = "job",
     .kind = YS__OPT_STRING,
     .off = offsetof(summarize_opts, job_file),
     .arg = "JOB.yaml",
     .help = "the job that made the table (its hash is checked)"},
};

static const ys__verb_spec SUMMARIZE_SPEC = {
    .verb = "summarize",
    .usage = "usage: yawsweep summarize TABLE.nc --job JOB.yaml [-q]\n"
             "\n"
             "Adds the per-(shear, veer, wind speed) quantities controllers want to the table file "
             "(the\n"
             "table's own variables stay as they are): cosine exponents pp_neg, pp_pos,\n"
             "pp_all (least squares of ln P_r on ln cos gamma), the asymmetry Delta P_r over\n"
             "|gamma|, the gain that maximises power at each yaw (gain_opt, NLopt on the model)\n"
             "and what it gains over K_0 (power_gain_opt), the yaw of maximum power (yaw_max),\n"
             "and the gain in the turbine's units (gearbox_ratio, turbine_k0_discon,\n"
             "turbine_k0_servodyn attributes). JOB.yaml must be the job that made the table\n"
             "(its hash is checked). Costs about 25 model points per (shear, veer, yaw).\n\n",
    .opts = YS__OPT_ROWS(SUMMARIZE_ROWS),
    .quiet = 1,
};

int ys_cli_summarize(int argc, char **argv)
{
  const char *V = "summarize";
  summarize_opts so = {NULL};
  ys__verbosity = 1;
  int optind_, prc = ys__opts_parse(&SUMMARIZE_SPEC, argc, argv, &so, NULL, &optind_);
  if (prc != 0)
    return prc < 0 ? 0 : prc;
  const char *job_file = so.job_file;
  const int quiet = ys__verbosity == 0;
  if (optind_ + 1 != argc)
    return ys__usage_error(V, "%s", "give one TABLE.nc");
  if (job_file == NULL)
    return ys__usage_error(V, "%s", "--job JOB.yaml is required (the job that made the table)");
  const char *path = argv[optind_];
  ys_diag d;
  ys_diag_clear(&d);
  ys_table t;
  int rc = ys_table_read_netcdf(path, &t, &d);
  if (rc != YS_OK) {
    report(V, &d, rc);
    return EXIT_INPUT;
  }
  ys_job job;
  if (load_job_for(V, job_file, t.job_hash, t.job_name, &job) != 0) {
    ys_table_free(&t);
    return EXIT_INPUT;
  }
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  ys_summary s;
  int exit_code = EXIT_INPUT;
  if ((rc = ys_summary_compute(&t, &job, &s, &d)) != YS_OK) {
    report(V, &d, rc);
    goto out;
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if ((rc = ys_summary_write_netcdf(&s, path, &d)) != YS_OK) {
    report(V, &d, rc);
    ys_summary_free(&s);
    goto out;
  }
  if (!quiet) {
    printf("%s: summaries of %zu (shear, veer, wind speed) pairs x %zu yaws in %.2f s\n", path,
           ys_table_pairs(&t), t.n_yaw,
           (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
    printf("%8s %9s %8s %8s %8s %8s %11s %12s %10s\n", "shear", "veer_deg", "wind_m_s", "pp_neg",
           "pp_pos", "pp_all", "yaw_max_deg", "dPr(max|g|)", "k_opt(y_hi)");
    for (size_t p2 = 0; p2 < ys_table_pairs(&t); p2++) {
      const size_t iw = p2 % s.n_wind_speed, iv = p2 / s.n_wind_speed % s.n_veer,
                   is = p2 / s.n_wind_speed / s.n_veer;
      const double asym = s.n_yaw_abs ? s.asymmetry[p2 * s.n_yaw_abs + s.n_yaw_abs - 1] : NAN;
      printf("%8.4g %9.4g %8.4g %8.4f %8.4f %8.4f %11.3f %12.5f %10.4f\n", s.shear[is],
             ys_angle_deg(s.veer[iv]), s.wind_speed[iw], s.pp_neg[p2], s.pp_pos[p2], s.pp_all[p2],
             ys_angle_deg(s.yaw_max[p2]), asym, s.gain_opt[p2 * s.n_yaw + s.n_yaw - 1]);
    }
  }
  ys_summary_free(&s);
  exit_code = 0;
out:
  ys_job_free(&job);
  ys_table_free(&t);
  return exit_code;
}
