/* bench_models.c: `yawsweep bench --models` and `--evidence`, the two
 * tables of docs/model.md section 11 that compare the induction models and
 * momentum closures: P_r at fixed speed and under torque control, the best
 * gains, the cosine exponent and the time per point of each. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys__bench.h"

/* A row of either table: the physics, as a job file or `point` spells it. */
typedef struct model_row {
  const char *name, *induction, *momentum, *skew;
} model_row;

/* The default model with the row's induction, momentum closure and skew
 * correction (every spelling here is valid). */
static void row_model(const model_row *row, ys_model *m)
{
  ys_model_default(m);
  char why[128];
  ys_model_set_induction(m, row->induction, why, sizeof(why));
  ys_model_set_momentum(m, row->momentum, why, sizeof(why));
  ys_model_set_skew(m, row->skew, why, sizeof(why));
}

/* us per point of the benchmark's work item (61 yaws x 30 gains, fast
 * path) on the rotor, run twice: the second run's figure (NAN if either run
 * failed), the first's, which builds the root-table nodes, in *first (NAN
 * if it failed). */
static double item_twice(const ys_turbine *t, ys_rotor *r, const ys_model *m, double *first,
                         double *evals)
{
  double us = NAN, ev = NAN, *pv = malloc(61 * 30 * sizeof(double));
  *first = NAN;
  int rc = pv ? ys__bench_item(t, r, m, YS_SOLVER_FAST, 0, 61, 30, first, &ev, pv) : YS_ERR_NOMEM;
  if (rc == YS_OK)
    rc = ys__bench_item(t, r, m, YS_SOLVER_FAST, 0, 61, 30, &us, &ev, pv);
  free(pv);
  *evals = rc == YS_OK ? ev : NAN;
  return rc == YS_OK ? us : NAN;
}

/* The gain k that maximises P_r at a yaw: a scan over [0.2, 4] (log steps)
 * refined by golden section on the best interval. The paper's model has no
 * maximum inside (lower gains keep giving more): *at_edge says so. */
static double best_gain(ys_case *c, double k0, double yaw, double *pr, int *at_edge)
{
  const int n = 41;
  double ks[41], ps[41];
  int best = -1;
  for (int i = 0; i < n; i++) {
    ks[i] = 0.2 * pow(20.0, (double)i / (double)(n - 1));
    ys_point pt;
    ps[i] = ys_case_point(c, yaw, ks[i] * k0, &pt) == YS_OK ? pt.power_ratio : -HUGE_VAL;
    if (best < 0 || ps[i] > ps[best])
      best = i;
  }
  *at_edge = best == 0 || best == n - 1;
  if (*at_edge) {
    *pr = ps[best];
    return ks[best];
  }
  double a = ks[best - 1], b = ks[best + 1];
  const double g = 0.5 * (sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1, f2;
  ys_point pt;
  ys_case_point(c, yaw, x1 * k0, &pt);
  f1 = pt.power_ratio;
  ys_case_point(c, yaw, x2 * k0, &pt);
  f2 = pt.power_ratio;
  for (int it = 0; it < 40; it++) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      ys_case_point(c, yaw, x1 * k0, &pt);
      f1 = pt.power_ratio;
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      ys_case_point(c, yaw, x2 * k0, &pt);
      f2 = pt.power_ratio;
    }
  }
  *pr = fmax(f1, f2);
  return f1 > f2 ? x1 : x2;
}

/* One line of the model comparison: the case is uniform inflow at the
 * model's wind speed. */
static void model_line(const char *label, ys_case *c, const ys_turbine *t, ys_rotor *r,
                       const ys_model *m)
{
  const ys_state *a = ys_case_aligned(c);
  const double yaws[] = {-30.0, -15.0, 15.0, 30.0};
  double fix[4], k1[4];
  for (int y = 0; y < 4; y++) {
    ys_state st;
    ys_case_eval(c, ys_angle_rad(yaws[y]), a->omega, &st);
    fix[y] = st.power / a->power;
    ys_point pt;
    ys_case_point(c, ys_angle_rad(yaws[y]), t->k0, &pt);
    k1[y] = pt.power_ratio;
  }
  double pr0, pr20;
  int e0, e20;
  const double kb0 = best_gain(c, t->k0, 0.0, &pr0, &e0);
  const double kb20 = best_gain(c, t->k0, ys_angle_rad(20.0), &pr20, &e20);
  /* The item twice: the first builds the root-table nodes its elements
   * read (with a skewed closure, of every skew node its yaws reach), the
   * second is what an item costs once they are built. */
  double us0, ev;
  const double us = item_twice(t, r, m, &us0, &ev);
  double res = NAN, br = NAN;
  const double ns =
      m->induction == YS_INDUCTION_SECTOR ? ys__bench_element(t, r, m, &res, &br) : NAN;
  char b0[32], b20[32];
  snprintf(b0, sizeof(b0), "%s%.3f (%.3f)", e0 ? "<=" : "", kb0, pr0);
  snprintf(b20, sizeof(b20), "%s%.3f (%.3f)", e20 ? "<=" : "", kb20, pr20);
  printf("  %-36s %8.4f %8.4f %8.4f %8.4f | %8.4f %8.4f %8.4f %8.4f | %-14s %-14s | %8.1f "
         "(%6.1f) %5.2f | %6.1f %5.2f %7.5f\n",
         label, fix[0], fix[1], fix[2], fix[3], k1[0], k1[1], k1[2], k1[3], b0, b20, us, us0, ev,
         ns, res, br);
}

/* docs/model.md's model comparison: uniform inflow at the model's wind
 * speed, every induction model: P_r at +-15 and +-30 deg at the aligned
 * rotor speed and under torque control with k = 1, the gain that maximises
 * power at yaw 0 and 20 deg, and the time per torque-balanced point over a
 * work item. Each model gets its own K_0 where the turbine asks for it from
 * the design point. */
void ys__bench_models(const char *spec)
{
  static const model_row rows[] = {
      {"paper (constant a = 1/3)", "constant:1/3", "normal", "none"},
      {"axisymmetric BEM, held in yaw", "bem", "normal", "none"},
      {"sector BEM, normal", "sector", "normal", "none"},
      {"sector BEM, normal + Pitt-Peters", "sector", "normal", "pitt-peters"},
      {"sector BEM, glauert", "sector", "glauert", "none"},
      {"sector BEM, glauert + Pitt-Peters", "sector", "glauert", "pitt-peters"},
      {"sector BEM, heck", "sector", "heck", "none"},
      {"sector BEM, heck + Pitt-Peters", "sector", "heck", "pitt-peters"},
      {"sector BEM, unified", "sector", "unified", "none"},
      {"sector BEM, unified + Pitt-Peters", "sector", "unified", "pitt-peters"},
  };
  printf("\nmodels: uniform inflow, 8 m/s; P_r at the aligned speed (fixed) and with k = 1\n");
  printf("  %-36s %8s %8s %8s %8s | %8s %8s %8s %8s | %-14s %-14s | %17s %5s | %6s %5s %7s\n",
         "model", "fix-30", "fix-15", "fix+15", "fix+30", "k1-30", "k1-15", "k1+15", "k1+30",
         "best k yaw 0", "best k yaw 20", "us/point (first)", "T/pt", "ns/el", "R/el", "brack");
  for (size_t i = 0; i < sizeof(rows) / sizeof(rows[0]); i++) {
    ys_model m;
    row_model(&rows[i], &m);
    const int is_default = strcmp(ys_model_name(&m), "default") == 0;
    ys_turbine t;
    ys_diag d;
    ys_rotor *r;
    ys_case *c = NULL;
    ys_profile p = ys_profile_power_law(0.0, 0.0);
    if (ys__bench_rotor(spec, &m, &t, &r, &d) != YS_OK ||
        ys_case_create(r, t.k0, &m, &p, &c, NULL) != YS_OK) {
      printf("  %-36s (failed)\n", rows[i].name);
      ys_case_destroy(c);
      ys_rotor_destroy(r);
      ys_turbine_free(&t);
      continue;
    }
    char label[64];
    snprintf(label, sizeof(label), "%s%s", rows[i].name, is_default ? " (default)" : "");
    model_line(label, c, &t, r, &m);
    ys_case_destroy(c);
    ys_rotor_destroy(r);
    ys_turbine_free(&t);
  }
  printf("  (best k: the gain k = K/K_0 that maximises P_r, with that P_r; <= marks the edge of "
         "the scanned 0.2-4, where the paper's model keeps gaining; us/point: one work item of "
         "61 yaws x 30 gains at shear 0.2, veer 20 deg, run twice on a new rotor, the second "
         "(the first, which builds the root-table nodes, in brackets); T/pt: torque evaluations "
         "per point; ns/el, R/el, brack: the sector BEM's ns and residuals per blade element and "
         "the fraction of elements left to bracketing, at yaw 20 deg of that inflow)\n");
}

/* The cosine exponent pP of the least-squares fit ln P_r = pP ln cos(gamma)
 * over the yaws given (gamma = 0 and P_r <= 0 left out). */
static double fit_pp(const double *yaw_deg, const double *pr, size_t n)
{
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double x = log(cos(ys_angle_rad(yaw_deg[i])));
    if (x == 0.0 || !(pr[i] > 0.0))
      continue;
    num += x * log(pr[i]);
    den += x * x;
  }
  return den > 0.0 ? num / den : NAN;
}

/* The yaws of the fit, and those the table shows. */
enum { NFIT = 12, NSHOW = 6 };
static const double FIT_YAW[NFIT] = {-30.0, -25.0, -20.0, -15.0, -10.0, -5.0,
                                     5.0,   10.0,  15.0,  20.0,  25.0,  30.0};
static const double SHOWN[NSHOW] = {-30.0, -20.0, -10.0, 10.0, 20.0, 30.0};

/* One markdown row of the evidence: a model in one inflow, torque-balanced
 * with the nominal gain or at the aligned rotor speed. */
static void evidence_line(const char *label, const char *inflow, ys_case *c, double k0, int fixed,
                          double us)
{
  const ys_state *a = ys_case_aligned(c);
  double pr_fit[NFIT], pr_show[NSHOW], om30 = NAN;
  for (int y = 0; y < NFIT; y++) {
    const double g = ys_angle_rad(FIT_YAW[y]);
    if (fixed) {
      ys_state st;
      pr_fit[y] = ys_case_eval(c, g, a->omega, &st) == YS_OK ? st.power / a->power : NAN;
    } else {
      ys_point pt;
      pr_fit[y] = ys_case_point(c, g, k0, &pt) == YS_OK ? pt.power_ratio : NAN;
      if (FIT_YAW[y] == 30.0)
        om30 = pt.rotor_speed_ratio;
    }
  }
  for (int y = 0; y < NSHOW; y++)
    for (int q = 0; q < NFIT; q++)
      if (FIT_YAW[q] == SHOWN[y])
        pr_show[y] = pr_fit[q];
  printf("| %s | %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | ", label, inflow,
         fixed ? "fixed" : "torque", pr_show[0], pr_show[1], pr_show[2], pr_show[3], pr_show[4],
         pr_show[5]);
  if (fixed)
    printf("1 | ");
  else
    printf("%.4f | ", om30);
  printf("%.2f | %.1f |\n", fit_pp(FIT_YAW, pr_fit, NFIT), us);
}

/* docs/model.md's evidence table: for every momentum closure with and
 * without Pitt-Peters, and the paper's model, P_r at +-10, +-20, +-30 deg in
 * uniform inflow and at shear 0.2 / veer 10 deg, under torque control with
 * the nominal gain and at the aligned rotor speed, with Omega_r(30) and the
 * cosine exponent pP (fit_pp) over
 * yaw -30 .. 30 deg in steps of 5 (0 left out). One markdown row per model
 * and condition. */
void ys__bench_evidence(const char *spec)
{
  static const model_row rows[] = {
      {"paper (a = 1/3)", "constant:1/3", "normal", "none"},
      {"normal", "sector", "normal", "none"},
      {"normal + PP", "sector", "normal", "pitt-peters"},
      {"glauert", "sector", "glauert", "none"},
      {"glauert + PP", "sector", "glauert", "pitt-peters"},
      {"heck", "sector", "heck", "none"},
      {"heck + PP", "sector", "heck", "pitt-peters"},
      {"unified", "sector", "unified", "none"},
      {"unified + PP", "sector", "unified", "pitt-peters"},
  };
  static const struct {
    const char *name;
    double shear, veer_deg;
  } profiles[] = {{"uniform", 0.0, 0.0}, {"shear 0.2, veer 10", 0.2, 10.0}};
  printf("\nevidence: %s, 8 m/s; torque: K = K_0 (k = 1), fixed: rotor at the aligned speed\n",
         spec);
  printf("| model | inflow | speed | P_r(-30) | P_r(-20) | P_r(-10) | P_r(+10) | P_r(+20) | "
         "P_r(+30) | Omega_r(30) | pP | us/point |\n");
  printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < sizeof(rows) / sizeof(rows[0]); i++) {
    ys_model m;
    row_model(&rows[i], &m);
    ys_turbine t;
    ys_diag d;
    ys_rotor *r;
    if (ys__bench_rotor(spec, &m, &t, &r, &d) != YS_OK) {
      printf("| %s | (failed) |\n", rows[i].name);
      continue;
    }
    char label[64];
    snprintf(label, sizeof(label), "%s%s", rows[i].name,
             strcmp(ys_model_name(&m), "default") == 0 ? " (default)" : "");
    double us0, ev;
    const double us = item_twice(&t, r, &m, &us0, &ev);
    for (size_t j = 0; j < sizeof(profiles) / sizeof(profiles[0]); j++) {
      ys_profile p = ys_profile_power_law(profiles[j].shear, ys_angle_rad(profiles[j].veer_deg));
      ys_case *c = NULL;
      if (ys_case_create(r, t.k0, &m, &p, &c, NULL) != YS_OK) {
        printf("| %s | %s | (no aligned reference) |\n", rows[i].name, profiles[j].name);
        continue;
      }
      for (int fixed = 0; fixed < 2; fixed++)
        evidence_line(label, profiles[j].name, c, t.k0, fixed, us);
      ys_case_destroy(c);
    }
    ys_rotor_destroy(r);
    ys_turbine_free(&t);
  }
}
