/* operating.c: a turbine's design point under a model (the power-optimal
 * tip-speed ratio and C_p in uniform aligned inflow), K_0 from a design
 * tip-speed ratio for controllers that track one, and the plausibility
 * check of the aligned operating point that catches, for example, a
 * generator-side gain given as the rotor's. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nlopt.h>

#include "ys__case.h"

/* Uniform aligned inflow is axisymmetric: a few azimuths give every value. */
#define AXI_AZIMUTHS 4
/* The optimum is scanned over these tip-speed ratios, then refined. */
#define OPT_TSR_LO   1.0
#define OPT_TSR_HI   25.0
#define OPT_TSR_STEP 0.25
/* Plausibility: the aligned point at K_0 within 30 % of the optimal
 * tip-speed ratio and 85 % of the optimal C_p. */
#define PLAUSIBLE_TSR 0.30
#define PLAUSIBLE_CP  0.85

/* m/s: the wind speed of the turbine's design-point solve (ys_model's
 * default u_hub, so a job at the default computes what it always did). */
#define YS__DESIGN_WIND_SPEED 8.0

typedef struct axi {
  ys_rotor *rotor;
  ys_case *c;
  double u_over_r; /* u_h / R */
  int failed;
} axi;

static int axi_open(const ys_turbine *t, const ys_model *m, axi *x)
{
  memset(x, 0, sizeof(*x));
  ys_model mm = *m;
  mm.n_azimuth = AXI_AZIMUTHS;
  mm.speed_mode = YS_SPEED_TORQUE;
  mm.controller = YS_CONTROLLER_REGION2; /* region 2's pitch, whatever the wind speed */
  /* K_0 and the design point are the turbine's, not the job's: solved at
   * one reference wind speed whatever the job's (in region 2 C_p(TSR) does
   * not depend on it, but its bits would, and a table over wind speeds
   * would then differ from the table of its one wind speed). */
  mm.u_hub = YS__DESIGN_WIND_SPEED;
  int rc = ys_rotor_create(t, mm.n_radial, mm.n_azimuth, &x->rotor);
  if (rc != YS_OK)
    return rc;
  const ys_profile p = ys_profile_power_law(0.0, 0.0);
  /* The gain is not used by ys_case_eval. */
  if ((rc = ys__case_new(x->rotor, 1.0, &mm, &p, &x->c)) != YS_OK) {
    ys_rotor_destroy(x->rotor);
    return rc;
  }
  x->u_over_r = mm.u_hub / t->r_tip;
  return YS_OK;
}

static void axi_close(axi *x)
{
  ys_case_destroy(x->c);
  ys_rotor_destroy(x->rotor);
}

static int axi_cp(axi *x, double tsr, double *cp)
{
  ys_state s;
  int rc = ys_case_eval(x->c, 0.0, tsr * x->u_over_r, &s);
  if (rc == YS_OK && !isfinite(s.cp))
    rc = YS_ERR_NONFINITE;
  if (rc == YS_OK)
    *cp = s.cp;
  return rc;
}

static double neg_cp(unsigned n, const double *x, double *grad, void *data)
{
  (void)n;
  (void)grad;
  axi *a = data;
  double cp;
  int rc = axi_cp(a, x[0], &cp);
  if (rc != YS_OK) {
    a->failed = rc;
    return HUGE_VAL;
  }
  return -cp;
}

int ys_turbine_cp_at(const ys_turbine *t, const ys_model *m, double tsr, double *cp)
{
  if (t == NULL || m == NULL || cp == NULL || !(tsr > 0.0) || !isfinite(tsr))
    return YS_ERR_INVAL;
  axi x;
  int rc = axi_open(t, m, &x);
  if (rc != YS_OK)
    return rc;
  rc = axi_cp(&x, tsr, cp);
  axi_close(&x);
  return rc;
}

int ys_turbine_optimum(const ys_turbine *t, const ys_model *m, double *tsr_opt, double *cp_opt)
{
  if (t == NULL || m == NULL || tsr_opt == NULL || cp_opt == NULL)
    return YS_ERR_INVAL;
  axi x;
  int rc = axi_open(t, m, &x);
  if (rc != YS_OK)
    return rc;
  /* A scan first: C_p(lambda) can have more than one hump (stall), and a
   * local optimiser started anywhere could take the wrong one. */
  double best = -HUGE_VAL, best_tsr = NAN;
  for (double tsr = OPT_TSR_LO; tsr <= OPT_TSR_HI + 1e-9; tsr += OPT_TSR_STEP) {
    double cp;
    if ((rc = axi_cp(&x, tsr, &cp)) != YS_OK)
      goto out;
    if (cp > best) {
      best = cp;
      best_tsr = tsr;
    }
  }
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 1);
  if (opt == NULL) {
    rc = YS_ERR_NOMEM;
    goto out;
  }
  double lo = fmax(OPT_TSR_LO, best_tsr - OPT_TSR_STEP),
         hi = fmin(OPT_TSR_HI, best_tsr + OPT_TSR_STEP);
  double v = best_tsr, f = 0.0, step = 0.25 * OPT_TSR_STEP;
  nlopt_set_lower_bounds1(opt, lo);
  nlopt_set_upper_bounds1(opt, hi);
  nlopt_set_min_objective(opt, neg_cp, &x);
  nlopt_set_xtol_rel(opt, 1e-8);
  nlopt_set_maxeval(opt, 100);
  nlopt_set_initial_step(opt, &step);
  const nlopt_result nr = nlopt_optimize(opt, &v, &f);
  nlopt_destroy(opt);
  if (x.failed) {
    rc = x.failed;
    goto out;
  }
  if (nr < 0 && !(isfinite(f) && -f >= best)) {
    rc = YS_ERR_SOLVER;
    goto out;
  }
  if (isfinite(f) && -f >= best) {
    *tsr_opt = v;
    *cp_opt = -f;
  } else {
    *tsr_opt = best_tsr;
    *cp_opt = best;
  }
  rc = YS_OK;
out:
  axi_close(&x);
  return rc;
}

int ys_turbine_resolve(ys_turbine *t, const ys_model *m, ys_diag *d, ys_diag *notice)
{
  ys_diag_clear(notice);
  if (t == NULL || m == NULL)
    return ys_diag_set(d, YS_ERR_INVAL, "", 0, "", "no turbine or no model");
  const char *where = t->source[0] ? t->source : "turbine";
  /* The design point is the rotor's, found with momentum theory whatever
   * the model: a model without momentum (constant a) has no C_p optimum
   * (its C_p keeps rising past Betz at high tip-speed ratios). */
  ys_model mo = *m;
  mo.induction = YS_INDUCTION_BEM;
  mo.skew = YS_SKEW_NONE;
  mo.bem.tangential = 1;
  double tsr_star, cp_star;
  int rc = ys_turbine_optimum(t, &mo, &tsr_star, &cp_star);
  if (rc != YS_OK)
    return ys_diag_set(d, rc, where, 0, "tsr_opt",
                       "cannot find the rotor's optimal tip-speed ratio: %s", ys_strerror(rc));
  /* On the aligned rotor in uniform inflow the sector BEM is the
   * axisymmetric BEM (every azimuth sees the same inflow, and neither skew
   * correction acts without skew): the checks below use that, which needs
   * no solution tables. */
  ys_model ma = *m;
  if (ma.induction == YS_INDUCTION_SECTOR) {
    ma.induction = YS_INDUCTION_BEM;
    ma.skew = YS_SKEW_NONE;
  }
  if (t->k0_from_tsr) {
    /* K_0 = 1/2 rho pi R^5 C_p(lambda*) / lambda*^3 at the rotor's optimum
     * lambda* with the model's own C_p there, so that the model's aligned
     * rotor runs at lambda* in uniform inflow, as a tip-speed-ratio tracking
     * controller holds it. */
    double cp;
    if ((rc = ys_turbine_cp_at(t, &ma, tsr_star, &cp)) != YS_OK)
      return ys_diag_set(d, rc, where, 0, "gain", "C_p at tip-speed ratio %g: %s", tsr_star,
                         ys_strerror(rc));
    if (!(cp > 0.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "gain",
                         "the model's C_p at the optimal tip-speed ratio %g is %g, so no K_0 "
                         "follows from it",
                         tsr_star, cp);
    const double l3 = tsr_star * tsr_star * tsr_star;
    const double r2 = t->r_tip * t->r_tip;
    /* C_p is of the swept area, pi (R cos(cone))^2 with the geometry, pi
     * z_a(R)^2 for a curved blade */
    const int full = m->geometry == YS_GEOMETRY_FULL;
    const double ck = full && t->precone != 0.0 ? cos(t->precone) : 1.0;
    if (full && ys_turbine_curved(t)) {
      const double rs = ys_turbine_swept_radius(t, 1);
      t->k0 = 0.5 * t->rho * M_PI * (rs * rs) * (r2 * t->r_tip) * cp / l3;
    } else {
      t->k0 = ck == 1.0 ? 0.5 * t->rho * M_PI * (r2 * r2 * t->r_tip) * cp / l3
                        : 0.5 * t->rho * M_PI * (ck * ck * r2) * (r2 * t->r_tip) * cp / l3;
    }
    /* k0_source names the file and key that asked for this; the rule
     * follows it. */
    const size_t used = strnlen(t->k0_source, sizeof(t->k0_source) - 1);
    snprintf(t->k0_source + used, sizeof(t->k0_source) - used,
             " (K_0 = 1/2 rho pi R^5 C_p / TSR^3 at the optimum TSR %.4g, C_p %.4f)", tsr_star, cp);
    t->k0_from_tsr = 0;
    t->tsr_opt = tsr_star;
  }
  /* The aligned operating point at K_0 in uniform inflow, on the region-2
   * law (the check is of K_0, not of where the controller would go). */
  ys_model mm = ma;
  mm.n_azimuth = AXI_AZIMUTHS;
  mm.speed_mode = YS_SPEED_TORQUE;
  mm.controller = YS_CONTROLLER_REGION2;
  mm.u_hub = YS__DESIGN_WIND_SPEED;
  ys_rotor *rotor;
  if ((rc = ys_rotor_create(t, mm.n_radial, mm.n_azimuth, &rotor)) != YS_OK)
    return ys_diag_set(d, rc, where, 0, "", "%s", ys_strerror(rc));
  const ys_profile p = ys_profile_power_law(0.0, 0.0);
  ys_case *c = NULL;
  ys_solve_info ri;
  rc = ys_case_create(rotor, t->k0, &mm, &p, &c, &ri);
  if (rc != YS_OK) {
    ys_diag_set(notice, YS_OK, "", 0, "",
                "%s: K_0 = %.6g N m s^2/rad^2 gives no aligned operating point in uniform "
                "inflow at %g m/s (%s); the model's optimum is tip-speed ratio %.2f, C_p %.3f",
                t->k0_source, t->k0, mm.u_hub, ri.reason, tsr_star, cp_star);
  } else {
    const ys_state *a = ys_case_aligned(c);
    if (fabs(a->tsr / tsr_star - 1.0) > PLAUSIBLE_TSR || a->cp < PLAUSIBLE_CP * cp_star)
      ys_diag_set(notice, YS_OK, "", 0, "",
                  "%s: K_0 = %.6g N m s^2/rad^2 puts the aligned rotor at tip-speed ratio "
                  "%.2f (C_p %.3f) in uniform inflow, far from the model's optimum at %.2f (C_p "
                  "%.3f); is it a generator-side gain? The rotor's is K_gen N^3 "
                  "(gain_generator: with gearbox_ratio:)",
                  t->k0_source, t->k0, a->tsr, a->cp, tsr_star, cp_star);
  }
  ys_case_destroy(c);
  ys_rotor_destroy(rotor);
  return YS_OK;
}
