/* bench.c: `yawsweep bench`, the in-process half of the benchmark (the
 * end-to-end half, `yawsweep run` with 1 and 2 workers, is scripts/bench.sh):
 * time per blade-element evaluation, time per torque-balanced point for the
 * fast and the reference path over one work item, their agreement, and the
 * accuracy study of P_r against resolution and solver tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "yawsweep/job.h"
#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/table.h"
#include "yawsweep/turbine.h"

#define DEG (M_PI / 180.0)

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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
  ys_profile p = ys_profile_power_law(0.2, 20 * DEG);
  ys_rotor_field(r, &p, 20 * DEG, field);
  for (size_t j = 0; j < ys_rotor_n_radial(r); j++)
    a[j] = 1.0 / 3.0;
  const double u = 8.0, om0 = 7.5 * u / t->r_tip;
  ys_loads l;
  double sink = 0.0;
  int reps = 0;
  const double t0 = now();
  double t1 = t0;
  while (t1 - t0 < 1.0) {
    for (int k = 0; k < 100; k++) {
      ys_rotor_loads(r, field, u, om0 * (1.0 + 1e-3 * k), t->pitch, a, NULL, &l);
      sink += l.torque;
    }
    reps += 100;
    t1 = now();
  }
  free(field);
  free(a);
  const double n_el = (double)(ys_rotor_n_radial(r) * ys_rotor_n_azimuth(r));
  if (sink == 0.0)
    printf("(sink)\n");
  return (t1 - t0) / ((double)reps * n_el) * 1e9;
}

/* One work item: one (shear, veer) pair, n_yaw x n_gain points. With
 * `alone`, every point is solved on its own as the paper did: a new case
 * (inflow field, aligned reference solve) per point, nothing reused. */
static int bench_item(const ys_turbine *t, ys_rotor *r, ys_solver_method method, int alone,
                      size_t n_yaw, size_t n_gain, double *us_per_point, double *evals_per_point,
                      double *pr /* out, n_yaw * n_gain */)
{
  ys_model m;
  ys_model_default(&m);
  m.solver = method;
  ys_profile p = ys_profile_power_law(0.2, 20 * DEG);
  const double t0 = now();
  ys_case *c = NULL;
  ys_solve_info ri;
  int rc = ys_case_create(r, t->k0, &m, &p, &c, &ri);
  if (rc != YS_OK)
    return rc;
  long ev = alone ? 0 : ri.n_eval;
  for (size_t iy = 0; iy < n_yaw; iy++) {
    const double yaw = (-30.0 + 60.0 * (double)iy / (double)(n_yaw - 1)) * DEG;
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
  const double dt = now() - t0;
  ys_case_destroy(c);
  const double n = (double)(n_yaw * n_gain);
  *us_per_point = dt / n * 1e6;
  *evals_per_point = (double)ev / n;
  return YS_OK;
}

/* Accuracy study: worst |P_r - P_r,converged| over a set of conditions on
 * the NREL-like turbine given, for several resolutions and tolerances. */
static void accuracy_study(const ys_turbine *t)
{
  const double prof[][2] = {{0.3, 30.0}, {-0.3, 30.0}, {0.0, 0.0}, {0.2, -15.0}};
  const double yaws[] = {-30.0, -20.0, -10.0, 10.0, 20.0, 30.0};
  const double gains[] = {0.8, 1.0, 1.2};
  enum { NP = 4, NY = 6, NG = 3 };
  static double ref[NP][NY][NG];
  const size_t nr_ref = 512, nt_ref = 256;
  ys_model m;
  ys_model_default(&m);
  m.solver = YS_SOLVER_REFERENCE;
  m.xtol_rel = 1e-13;

  /* P_r for the whole condition set at a resolution and tolerance; returns
   * the worst deviation from ref (or fills ref when fill is set). */
  for (int pass = 0; pass < 2; pass++) {
    static const size_t nrs[] = {16, 24, 32, 48, 64, 96};
    static const size_t nts[] = {16, 24, 32, 48, 64};
    if (pass == 1) {
      printf("\naccuracy: max |P_r - P_r(%zu x %zu)| over 4 profiles x 6 yaws x 3 gains\n", nr_ref,
             nt_ref);
      printf("  n_radial \\ n_azimuth");
      for (size_t b = 0; b < sizeof(nts) / sizeof(nts[0]); b++)
        printf("  %8zu", nts[b]);
      printf("\n");
    }
    const size_t na = pass == 0 ? 1 : sizeof(nrs) / sizeof(nrs[0]);
    const size_t nb = pass == 0 ? 1 : sizeof(nts) / sizeof(nts[0]);
    for (size_t ia = 0; ia < na; ia++) {
      if (pass == 1)
        printf("  %20zu", nrs[ia]);
      for (size_t ib = 0; ib < nb; ib++) {
        m.n_radial = pass == 0 ? nr_ref : nrs[ia];
        m.n_azimuth = pass == 0 ? nt_ref : nts[ib];
        ys_rotor *r = NULL;
        if (ys_rotor_create(t, m.n_radial, m.n_azimuth, &r) != YS_OK)
          return;
        double worst = 0.0;
        for (int i = 0; i < NP; i++) {
          ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
          ys_case *c = NULL;
          if (ys_case_create(r, t->k0, &m, &p, &c, NULL) != YS_OK)
            continue;
          for (int y = 0; y < NY; y++)
            for (int g = 0; g < NG; g++) {
              ys_point pt;
              ys_case_point(c, yaws[y] * DEG, gains[g] * t->k0, &pt);
              if (pass == 0)
                ref[i][y][g] = pt.power_ratio;
              else if (fabs(pt.power_ratio - ref[i][y][g]) > worst)
                worst = fabs(pt.power_ratio - ref[i][y][g]);
            }
          ys_case_destroy(c);
        }
        ys_rotor_destroy(r);
        if (pass == 1)
          printf("  %8.1e", worst);
      }
      if (pass == 1)
        printf("\n");
    }
  }

  /* Solver tolerance at the default resolution (reference path). */
  printf("\naccuracy: reference path, max |P_r(xtol_rel) - P_r(1e-13)| at %d x %d\n",
         YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH);
  ys_rotor *r = NULL;
  if (ys_rotor_create(t, YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH, &r) != YS_OK)
    return;
  static const double tols[] = {1e-13, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10};
  for (size_t it = 0; it < sizeof(tols) / sizeof(tols[0]); it++) {
    m.n_radial = YS_DEFAULT_N_RADIAL;
    m.n_azimuth = YS_DEFAULT_N_AZIMUTH;
    m.xtol_rel = tols[it];
    double worst = 0.0;
    long ev = 0, n = 0;
    for (int i = 0; i < NP; i++) {
      ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
      ys_case *c = NULL;
      if (ys_case_create(r, t->k0, &m, &p, &c, NULL) != YS_OK)
        continue;
      for (int y = 0; y < NY; y++)
        for (int g = 0; g < NG; g++) {
          ys_point pt;
          ys_case_point(c, yaws[y] * DEG, gains[g] * t->k0, &pt);
          if (it == 0)
            ref[i][y][g] = pt.power_ratio;
          else if (fabs(pt.power_ratio - ref[i][y][g]) > worst || isnan(pt.power_ratio))
            worst = isnan(pt.power_ratio) ? INFINITY : fabs(pt.power_ratio - ref[i][y][g]);
          ev += pt.info.n_eval;
          n++;
        }
      ys_case_destroy(c);
    }
    if (it > 0)
      printf("  xtol_rel %7.0e: max error %8.1e, %5.1f torque evaluations per point\n", tols[it],
             worst, (double)ev / (double)n);
  }
  ys_rotor_destroy(r);
}

static void bench_usage(FILE *f)
{
  fprintf(f, "Usage: yawsweep bench [--turbine PATH|builtin] [--accuracy] [--gains N]\n"
             "In-process benchmark of the model: ns per blade-element evaluation, us per\n"
             "torque-balanced point over one work item (61 yaws x N gains, default 30) for\n"
             "the fast and the reference path, and their agreement. --accuracy adds the\n"
             "accuracy study (P_r error against resolution and solver tolerance).\n"
             "scripts/bench.sh adds the end-to-end runs over DDS.\n");
}

int ys_cli_bench(int argc, char **argv)
{
  const char *turbine = "builtin";
  int accuracy = 0;
  size_t n_gain = 30;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--turbine") == 0 && i + 1 < argc)
      turbine = argv[++i];
    else if (strcmp(argv[i], "--accuracy") == 0)
      accuracy = 1;
    else if (strcmp(argv[i], "--gains") == 0 && i + 1 < argc) {
      n_gain = (size_t)strtoul(argv[++i], NULL, 10);
      if (n_gain < 2 || n_gain > 1000) {
        fprintf(stderr, "yawsweep bench: --gains: must be in [2, 1000]\n");
        return 1;
      }
    } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      bench_usage(stdout);
      return 0;
    } else {
      fprintf(stderr, "yawsweep bench: unknown option '%s'\n", argv[i]);
      bench_usage(stderr);
      return 2;
    }
  }
  ys_turbine t = {0};
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys_turbine_load(turbine, &t, &d);
  if (rc != YS_OK) {
    char buf[1400];
    fprintf(stderr, "yawsweep bench: %s\n", ys_diag_format(&d, buf, sizeof(buf)));
    return 1;
  }
  ys_rotor *r = NULL;
  if ((rc = ys_rotor_create(&t, YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH, &r)) != YS_OK) {
    ys_turbine_free(&t);
    return 1;
  }
  printf("turbine %s; resolution %d x %d; one work item: shear 0.2, veer 20 deg, 61 yaws "
         "x %zu gains\n",
         t.name, YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH, n_gain);
  const double ns = bench_kernel(&t, r);
  printf("blade-element evaluation: %.1f ns (scalar double, libm atan2/sqrt, no FMA)\n", ns);
  const size_t n_yaw = 61, n = n_yaw * n_gain;
  static const struct {
    const char *name;
    ys_solver_method method;
    int alone;
  } paths[] = {
      {"fast path (cached torque curve + secant)", YS_SOLVER_FAST, 0},
      {"NLopt BOBYQA per point, shared reference", YS_SOLVER_REFERENCE, 0},
      {"reference: NLopt Nelder-Mead per point, nothing reused", YS_SOLVER_NELDERMEAD, 1},
  };
  enum { NPATH = 3 };
  double *pv[NPATH] = {0}, us[NPATH], ev[NPATH];
  int ok = 1;
  for (int k = 0; k < NPATH && ok; k++) {
    pv[k] = malloc(n * sizeof(double));
    ok = pv[k] && bench_item(&t, r, paths[k].method, paths[k].alone, n_yaw, n_gain, &us[k], &ev[k],
                             pv[k]) == YS_OK;
    if (ok)
      printf("torque-balanced point, %-55s %8.1f us (%6.2f torque evaluations)\n", paths[k].name,
             us[k], ev[k]);
  }
  if (ok) {
    for (int k = 1; k < NPATH; k++) {
      double worst = 0.0;
      for (size_t i = 0; i < n; i++)
        if (!(fabs(pv[0][i] - pv[k][i]) <= worst))
          worst = fabs(pv[0][i] - pv[k][i]);
      printf("fast vs %-55s %6.1f x the points/s; max |dP_r| %.1e over %zu points\n", paths[k].name,
             us[k] / us[0], worst, n);
    }
  }
  for (int k = 0; k < NPATH; k++)
    free(pv[k]);

  if (accuracy)
    accuracy_study(&t);
  ys_rotor_destroy(r);
  ys_turbine_free(&t);
  return 0;
}
