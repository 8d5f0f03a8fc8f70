/* bench.c: `yawsweep bench`, the in-process half of the benchmark (the
 * end-to-end half, `yawsweep run` with 1 and 2 workers, is scripts/bench.sh):
 * its options (rows, ys__opt.h), time per blade-element evaluation, and time
 * per torque-balanced point for the fast and the reference path over one
 * work item with their agreement. The model comparison and the evidence
 * table are bench_models.c, the accuracy study bench_accuracy.c, the table
 * lookups bench_lookup.c (ys__bench.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys__bench.h"
#include "ys__cli.h"
#include "ys__opt.h"
#include "ys__runtime.h"

/* Nanoseconds per element of ys_rotor_loads at the default resolution. */
static double bench_kernel(const ys_turbine *t, ys_rotor *r)
{
  double *field = malloc(ys_rotor_field_len(r) * sizeof(double));
  double *a = malloc(ys_rotor_n_radial(r) * sizeof(double));
  if (!field || !a) {
    free(field);
    free(a);
    return NAN;
  }
  ys_profile p = ys_profile_power_law(0.2, ys_angle_rad(20));
  ys_rotor_field(r, &p, ys_angle_rad(20), field);
  for (size_t j = 0; j < ys_rotor_n_radial(r); j++)
    a[j] = 1.0 / 3.0;
  const double u = 8.0, om0 = 7.5 * u / t->r_tip;
  ys_loads l;
  double sink = 0.0;
  int reps = 0;
  const double t0 = ys__now();
  double t1 = t0;
  while (t1 - t0 < 1.0) {
    for (int k = 0; k < 100; k++) {
      ys_rotor_loads(r, field, u, om0 * (1.0 + 1e-3 * k), t->pitch, a, NULL, &l);
      sink += l.torque;
    }
    reps += 100;
    t1 = ys__now();
  }
  free(field);
  free(a);
  const double n_el = (double)(ys_rotor_n_radial(r) * ys_rotor_n_azimuth(r));
  if (sink == 0.0)
    printf("(sink)\n");
  return (t1 - t0) / ((double)reps * n_el) * 1e9;
}

/* Nanoseconds per element of the sector BEM's loads (a momentum solve per
 * element) at the default resolution, and residual evaluations per element. */
double ys__bench_element(const ys_turbine *t, ys_rotor *r, const ys_model *m, double *evals,
                         double *bracketed)
{
  *evals = NAN;
  *bracketed = NAN;
  double *field = malloc(ys_rotor_field_len(r) * sizeof(double));
  ys_sector_work *w = NULL;
  if (!field || ys_sector_work_create(r, &w) != YS_OK) {
    free(field);
    return NAN;
  }
  ys_profile p = ys_profile_power_law(0.2, ys_angle_rad(20));
  double skew;
  ys_rotor_field_sector(r, &p, ys_angle_rad(20), field, &skew);
  const double u = 8.0, om0 = 7.5 * u / t->r_tip;
  ys_loads l;
  double sink = 0.0;
  int reps = 0;
  /* The first call builds the rotor's solution tables: not timed. A call
   * that fails makes the figure NAN. */
  int rc = ys_rotor_loads_sector(r, field, skew, u, om0, t->pitch, &m->bem, m->skew, w, &l);
  size_t n0;
  const size_t e0 = ys_sector_work_evaluations(w), b0 = ys_sector_work_bracketed(w, &n0);
  const double t0 = ys__now();
  double t1 = t0;
  while (rc == YS_OK && t1 - t0 < 1.0) {
    for (int k = 0; k < 10 && rc == YS_OK; k++) {
      rc = ys_rotor_loads_sector(r, field, skew, u, om0 * (1.0 + 1e-3 * k), t->pitch, &m->bem,
                                 m->skew, w, &l);
      sink += rc == YS_OK ? l.torque : 0.0;
    }
    reps += 10;
    t1 = ys__now();
  }
  const double n_el = (double)(ys_rotor_n_radial(r) * ys_rotor_n_azimuth(r));
  *evals = (double)(ys_sector_work_evaluations(w) - e0) / ((double)reps * n_el);
  size_t n1;
  const size_t b1 = ys_sector_work_bracketed(w, &n1);
  *bracketed = n1 > n0 ? (double)(b1 - b0) / (double)(n1 - n0) : NAN;
  ys_sector_work_destroy(w);
  free(field);
  if (rc != YS_OK) {
    *evals = *bracketed = NAN;
    return NAN;
  }
  if (sink == 0.0)
    printf("(sink)\n");
  return (t1 - t0) / ((double)reps * n_el) * 1e9;
}

int ys__bench_rotor(const char *spec, const ys_model *m, ys_turbine *t, ys_rotor **r, ys_diag *d)
{
  *t = (ys_turbine){0};
  *r = NULL;
  ys_diag_clear(d);
  int rc = ys_turbine_load(spec, t, d);
  if (rc == YS_OK)
    rc = ys_turbine_resolve(t, m, d, NULL);
  if (rc == YS_OK && (rc = ys_rotor_create(t, m->n_radial, m->n_azimuth, r)) != YS_OK)
    ys_diag_set(d, rc, spec, 0, "", "cannot discretise the rotor at %zu x %zu", m->n_radial,
                m->n_azimuth);
  if (rc != YS_OK) {
    ys_rotor_destroy(*r);
    *r = NULL;
    ys_turbine_free(t);
  }
  return rc;
}

int ys__bench_item(const ys_turbine *t, ys_rotor *r, const ys_model *model, ys_solver_method method,
                   int alone, size_t n_yaw, size_t n_gain, double *us_per_point,
                   double *evals_per_point, double *pr)
{
  ys_model m = *model;
  m.solver = method;
  ys_profile p = ys_profile_power_law(0.2, ys_angle_rad(20));
  const double t0 = ys__now();
  ys_case *c = NULL;
  ys_solve_info ri;
  int rc = ys_case_create(r, t->k0, &m, &p, &c, &ri);
  if (rc != YS_OK)
    return rc;
  long ev = alone ? 0 : ri.n_eval;
  for (size_t iy = 0; iy < n_yaw; iy++) {
    const double yaw = ys_angle_rad(-30.0 + 60.0 * (double)iy / (double)(n_yaw - 1));
    for (size_t ig = 0; ig < n_gain; ig++) {
      const double k = 0.7 + 0.6 * (double)ig / (double)(n_gain - 1);
      if (alone) {
        ys_case_destroy(c);
        if ((rc = ys_case_create(r, t->k0, &m, &p, &c, &ri)) != YS_OK)
          return rc;
        ev += ri.n_eval;
      }
      ys_point pt;
      ys_case_point(c, yaw, k * t->k0, &pt);
      pr[iy * n_gain + ig] = pt.power_ratio;
      ev += pt.info.n_eval;
    }
  }
  const double dt = ys__now() - t0;
  ys_case_destroy(c);
  const double n = (double)(n_yaw * n_gain);
  *us_per_point = dt / n * 1e6;
  *evals_per_point = (double)ev / n;
  return YS_OK;
}

/* Every kernel this CPU runs, the widest last (it stays in use): ns per
 * element of the paper's model and of the default. */
static void bench_kernels(const ys_turbine *t, ys_rotor *r, const ys_model *def)
{
  static const char *const kernels[] = {"generic", "avx2", "avx512"};
  const char *in_use = ys_kernel_name();
  double ns_first[2] = {NAN, NAN};
  for (size_t ik = 0; ik < sizeof(kernels) / sizeof(kernels[0]); ik++) {
    if (!ys_kernel_available(kernels[ik]))
      continue;
    ys_kernel_use(kernels[ik]);
    const double ns = bench_kernel(t, r);
    double sev, sbr;
    const double ns_sector = ys__bench_element(t, r, def, &sev, &sbr);
    if (isnan(ns_first[0])) {
      ns_first[0] = ns;
      ns_first[1] = ns_sector;
    }
    printf("blade-element evaluation, %-7s kernel: paper's model %6.1f ns, default (sector BEM + "
           "Pitt-Peters) %6.1f ns (%.2f residuals per element); %4.1f x and %4.1f x generic\n",
           kernels[ik], ns, ns_sector, sev, ns_first[0] / ns, ns_first[1] / ns_sector);
  }
  ys_kernel_use(in_use);
}

/* Runs of the fast path's work item whose median the benchmark gives. */
#define BENCH_REPS 5
/* The yaws of the work item. */
#define BENCH_YAWS 61

/* The paths a work item is timed on, the first the one compared with. */
typedef struct bench_path {
  const char *name;
  ys_solver_method method;
  int alone;
} bench_path;

static const bench_path PATHS[] = {
    {"fast path (cached torque curve + secant)", YS_SOLVER_FAST, 0},
    {"NLopt BOBYQA per point, shared reference", YS_SOLVER_REFERENCE, 0},
    {"reference: NLopt Nelder-Mead per point, nothing reused, generic kernel", YS_SOLVER_NELDERMEAD,
     1},
};
enum { NPATH = sizeof(PATHS) / sizeof(PATHS[0]) };

/* The times of n runs in ascending order (a few: insertion sort). */
static void sort_runs(double *v, int n)
{
  for (int q = 1; q < n; q++)
    for (int a = q; a > 0 && v[a - 1] > v[a]; a--) {
      const double tmp = v[a];
      v[a] = v[a - 1];
      v[a - 1] = tmp;
    }
}

/* One path over the item (ny yaws), `reps` times: the median us per point
 * into *us, and its line. The nothing-reused path keeps its yardstick:
 * scalar, the generic kernel. The fast path's item takes a fraction of a
 * second: the median of BENCH_REPS runs of it, with their spread, so that one
 * slow moment of a shared machine does not make the figure. @retval 1 ran,
 * 0 failed */
static int time_path(const ys_turbine *t, ys_rotor *r, const ys_model *m, const bench_path *path,
                     size_t ny, size_t n_gain, int reps, double *us, double *ev, double *pv)
{
  const char *was = ys_kernel_name();
  if (path->alone)
    ys_kernel_use("generic");
  double ur[BENCH_REPS];
  int ok = 1;
  for (int q = 0; q < reps && ok; q++) {
    ok = pv &&
         ys__bench_item(t, r, m, path->method, path->alone, ny, n_gain, &ur[q], ev, pv) == YS_OK;
  }
  if (ok)
    sort_runs(ur, reps);
  *us = ok ? ur[reps / 2] : NAN;
  ys_kernel_use(was);
  if (ok && reps > 1)
    printf("  torque-balanced point, %-70s %8.1f us (%6.2f torque evaluations) [median of %d "
           "runs of the item: %.1f-%.1f]\n",
           path->name, *us, *ev, reps, ur[0], ur[reps - 1]);
  else if (ok)
    printf("  torque-balanced point, %-70s %8.1f us (%6.2f torque evaluations)%s\n", path->name,
           *us, *ev, ny < BENCH_YAWS ? " [7 yaws]" : "");
  return ok;
}

/* The fast path against the others: the speed-up and, over the points both
 * solved (the default model's nothing-reused path runs other yaws), the
 * largest difference in P_r. */
static void print_agreement(int is_default, const double *us, double *const *pv, size_t n)
{
  for (int k = 1; k < NPATH; k++) {
    if (is_default && k == 2)
      continue; /* other yaws */
    double worst = 0.0;
    for (size_t i = 0; i < n; i++)
      if (!(fabs(pv[0][i] - pv[k][i]) <= worst))
        worst = fabs(pv[0][i] - pv[k][i]);
    printf("  fast vs %-70s %6.1f x the points/s; max |dP_r| %.1e over %zu points\n", PATHS[k].name,
           us[k] / us[0], worst, n);
  }
  if (is_default)
    printf("  fast vs %-70s %6.1f x the points/s\n", PATHS[2].name, us[2] / us[0]);
}

/* A model's work item on every path, with the model's own K_0 where the
 * turbine derives it from the design point. */
static void bench_paths(const char *spec, const ys_model *m, int is_default, size_t n_gain)
{
  ys_turbine tm;
  ys_rotor *rm;
  ys_diag d;
  if (ys__bench_rotor(spec, m, &tm, &rm, &d) != YS_OK)
    return;
  printf("%s model:\n", is_default ? "default" : "paper's");
  /* A new rotor builds the nodes of its momentum root tables that its
   * elements read, on first use (a worker: once per job, for all its
   * items): the first points are timed apart, so that the figures below
   * are what each item costs. */
  double pw[4], usw, evw;
  const double tw0 = ys__now();
  if (ys__bench_item(&tm, rm, m, YS_SOLVER_FAST, 0, 2, 2, &usw, &evw, pw) == YS_OK)
    printf("  first 4 points on a new rotor (the root-table nodes they read built, on first "
           "use: per worker and job)  %8.1f ms\n",
           (ys__now() - tw0) * 1e3);
  const size_t n = BENCH_YAWS * n_gain;
  double *pv[NPATH] = {0}, us[NPATH], ev[NPATH];
  int ok = 1;
  /* The nothing-reused path of the sector BEM takes minutes: on the
   * default model it runs over one yaw in ten. */
  for (int k = 0; k < NPATH && ok; k++) {
    const size_t ny = is_default && k == 2 ? 7 : BENCH_YAWS;
    pv[k] = calloc(n, sizeof(double));
    ok = time_path(&tm, rm, m, &PATHS[k], ny, n_gain, k == 0 ? BENCH_REPS : 1, &us[k], &ev[k],
                   pv[k]);
  }
  if (ok)
    print_agreement(is_default, us, pv, n);
  for (int k = 0; k < NPATH; k++)
    free(pv[k]);
  ys_rotor_destroy(rm);
  ys_turbine_free(&tm);
}

/* The default model's work item at hub wind speeds across the power curve
 * (the full controller): the first item at each wind speed (the pitch
 * nodes' root tables it reads built on first use) apart, then the median of
 * BENCH_REPS items; the time of each against region 2's. */
static void bench_regions(const char *spec, const ys_model *def, size_t n_gain)
{
  ys_turbine t;
  ys_rotor *r;
  ys_diag d;
  if (ys__bench_rotor(spec, def, &t, &r, &d) != YS_OK)
    return;
  static const double winds[] = {8.0, 4.0, 11.0, 14.0, 20.0};
  const size_t n = BENCH_YAWS * n_gain;
  double *pr = calloc(n, sizeof(double));
  double us2 = NAN;
  printf("default model over the power curve (the turbine's controller; the aligned rotor's "
         "region):\n");
  for (size_t iw = 0; pr && iw < sizeof(winds) / sizeof(winds[0]); iw++) {
    ys_model m = *def;
    m.u_hub = winds[iw];
    const ys_profile p = ys_profile_power_law(0.2, ys_angle_rad(20));
    ys_case *c = NULL;
    if (ys_case_create(r, t.k0, &m, &p, &c, NULL) != YS_OK)
      continue;
    const int region = ys_case_aligned(c)->region;
    ys_case_destroy(c);
    double us_first, ev, us[BENCH_REPS], evs = 0.0;
    if (ys__bench_item(&t, r, &m, YS_SOLVER_FAST, 0, BENCH_YAWS, n_gain, &us_first, &ev, pr) !=
        YS_OK)
      continue;
    int ok = 1;
    for (int k = 0; k < BENCH_REPS && ok; k++)
      ok = ys__bench_item(&t, r, &m, YS_SOLVER_FAST, 0, BENCH_YAWS, n_gain, &us[k], &evs, pr) ==
           YS_OK;
    if (!ok)
      continue;
    sort_runs(us, BENCH_REPS);
    const double med = us[BENCH_REPS / 2];
    if (region == YS_REGION_2)
      us2 = med;
    printf("  %5.1f m/s, region %-3g %8.1f us per point (%6.2f torque evaluations), %.2f x "
           "region 2's; first item %8.1f us per point\n",
           winds[iw], region / 10.0, med, evs, med / us2, us_first);
  }
  free(pr);
  ys_rotor_destroy(r);
  ys_turbine_free(&t);
}

typedef struct bench_opts {
  const char *turbine;
  int accuracy, models, evidence, lookup;
  long gains;
} bench_opts;

#define BO(m) offsetof(bench_opts, m)

static const ys__opt BENCH_OPTS[] = {
    {.name = "turbine",
     .kind = YS__OPT_STRING,
     .off = BO(turbine),
     .arg = "PATH|builtin",
     .help = "turbine YAML file or the built-in turbine",
     .dflt = "builtin",
     .has_def = 1,
     .def_s = "builtin"},
    {.name = "accuracy",
     .kind = YS__OPT_FLAG,
     .off = BO(accuracy),
     .help = "adds the accuracy study (P_r error against\nresolution and solver tolerance)"},
    {.name = "models",
     .kind = YS__OPT_FLAG,
     .off = BO(models),
     .help = "adds the model comparison (P_r at +-15 and +-30\ndeg, best gains, time per point for "
             "every\ninduction model and momentum closure)"},
    {.name = "evidence",
     .kind = YS__OPT_FLAG,
     .off = BO(evidence),
     .help = "adds the evidence table of docs/model.md (every\nclosure, with and without "
             "Pitt-Peters, and the\npaper's model: P_r at +-10/20/30 deg, Omega_r(30),\nthe "
             "cosine exponent pP, in uniform inflow and at\nshear 0.2 / veer 10 deg, "
             "torque-balanced and at\nfixed speed)"},
    {.name = "gains",
     .kind = YS__OPT_LONG,
     .off = BO(gains),
     .lo = 2,
     .hi = 1000,
     .arg = "N",
     .help = "gains per work item (61 yaws x N gains)",
     .dflt = "30",
     .has_def = 1,
     .def = 30},
    {.name = "lookup",
     .kind = YS__OPT_FLAG,
     .off = BO(lookup),
     .help = "only the table lookups (no turbine, no model)"},
};

static const ys__verb_spec BENCH_SPEC = {
    .verb = "bench",
    .usage = "usage: yawsweep bench [options]\n\n"
             "In-process benchmark of the model: ns per blade-element evaluation, us per\n"
             "torque-balanced point over one work item (61 yaws x N gains) for the default\n"
             "model and the paper's, for the fast and the reference path, and their\n"
             "agreement; ns per table lookup (multilinear and cubic, small and million-point\n"
             "tables).\n\noptions:\n",
    .after = "\nscripts/bench.sh adds the end-to-end runs over DDS.\n",
    .opts = YS__OPT_ROWS(BENCH_OPTS),
    .bad_exit = 1,
};

int ys_cli_bench(int argc, char **argv)
{
  bench_opts o = {0};
  int first;
  const int prc = ys__opts_parse(&BENCH_SPEC, argc, argv, &o, NULL, &first);
  if (prc != 0)
    return prc < 0 ? 0 : prc;
  if (first < argc)
    return ys__usage_error("bench", "unexpected argument '%s'", argv[first]);
  if (o.lookup) {
    ys__bench_lookup(); /* alone: no turbine, no model */
    return 0;
  }
  const size_t n_gain = (size_t)o.gains;
  ys_model def, paper;
  ys_model_default(&def);
  ys_model_default(&paper);
  char why[64];
  ys_model_preset(&paper, "paper", why, sizeof(why));
  ys_turbine t;
  ys_rotor *r;
  ys_diag d;
  if (ys__bench_rotor(o.turbine, &def, &t, &r, &d) != YS_OK) {
    char buf[1400];
    fprintf(stderr, "yawsweep bench: %s\n", ys_diag_format(&d, buf, sizeof(buf)));
    return 1;
  }
  printf("turbine %s; resolution %d x %d; kernel %s; one work item: shear 0.2, veer 20 deg, 61 "
         "yaws x %zu gains\n",
         t.name, YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH, ys_kernel_name(), n_gain);
  bench_kernels(&t, r, &def);
  bench_paths(o.turbine, &def, 1, n_gain);
  bench_paths(o.turbine, &paper, 0, n_gain);
  bench_regions(o.turbine, &def, n_gain);
  ys__bench_lookup();
  if (o.models)
    ys__bench_models(o.turbine);
  if (o.evidence)
    ys__bench_evidence(o.turbine);
  if (o.accuracy)
    ys__bench_accuracy(&t);
  ys_rotor_destroy(r);
  ys_turbine_free(&t);
  return 0;
}
