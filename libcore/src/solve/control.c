/* control.c: the operating state under the turbine's steady-state
 * controller (docs/model.md, "The turbine's controller"). The generator
 * torque follows the rotor speed on a curve of four pieces, the blade
 * pitch stays at its lowest value for the wind speed until the torque
 * would pass rated:
 *
 *   region 1.5  Omega = Omega_min,  0 < T <= K Omega_min^2
 *   region 2    T = K Omega^2,      Omega_min <= Omega <= min(Omega_ref, Omega_k)
 *   region 2.5  Omega = Omega_ref,  K Omega_ref^2 <= T <= T_rated    (Omega_k >= Omega_ref)
 *            or T = T_rated,        Omega_k <= Omega <= Omega_pc     (Omega_k < Omega_ref,
 *                                                                     or Omega_pc > Omega_ref)
 *   region 3    Omega = Omega_pc,   T = T_3 (rated torque, or rated power / Omega_pc), pitch solved
 *
 * with Omega_k = sqrt(T_rated / K), where K Omega^2 reaches rated torque.
 * The state is where the aerodynamic torque at the lowest pitch meets that
 * curve (the highest-speed stable balance of the root rule), else region
 * 3. Which piece holds is decided by the aerodynamic torque at a few fixed
 * speeds, which every gain of a yaw shares (ys__ycache). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ys__case.h"

/* Loads at one of the fixed speeds at the lowest pitch, once per yaw. */
static int fixed_loads(ys_case *c, double omega, int *have, ys_loads *cache, ys_loads *l)
{
  if (!*have) {
    int rc = ys__loads_at(c, omega, cache);
    if (rc != YS_OK)
      return rc;
    if (!isfinite(cache->torque) || !isfinite(cache->thrust))
      return YS_ERR_NONFINITE;
    *have = 1;
  }
  *l = *cache;
  return YS_OK;
}

static int fail(ys_solve_info *info, int rc, const char *where)
{
  snprintf(info->reason, sizeof(info->reason), "%s %s",
           rc == YS_ERR_NONFINITE ? "non-finite torque" : ys_strerror(rc), where);
  return info->status = rc;
}

static int held(ys__op *op, ys_solve_info *info, int region, double omega, double pitch,
                const ys_loads *l, const char *why)
{
  op->region = region;
  op->omega = omega;
  op->pitch = pitch;
  op->l = *l;
  op->l.power = l->torque * omega;
  info->status = YS_OK;
  info->residual = 0.0;
  snprintf(info->reason, sizeof(info->reason), "%s", why);
  return YS_OK;
}

/* T(Omega) = T_rated on the rated-torque plateau, by the speed. */
typedef struct plateau {
  double target;
  ys_loads l;
} plateau;

static int plateau_resid(ys_case *c, double omega, void *data, double *r)
{
  plateau *p = data;
  int rc = ys__loads_at(c, omega, &p->l);
  if (rc != YS_OK)
    return rc;
  *r = (p->l.torque - p->target) / p->target;
  return isfinite(*r) ? YS_OK : YS_ERR_NONFINITE;
}

/* Region 2.5 at rated torque: the speed in [lo, hi] where the aerodynamic
 * torque falls to T_rated (T(lo) > T_rated >= T(hi), both known). NLopt
 * as the speed balance's reference path; the torque is T_rated by
 * construction (the residual is within the solver's tolerance). */
static int plateau_state(ys_case *c, double lo, double t_lo, double hi, double t_hi, ys__op *op,
                         ys_solve_info *info)
{
  const double tr = c->ctrl->rated_torque;
  plateau p = {.target = tr};
  double om = NAN;
  int rc =
      ys__nlopt_root(c, lo, hi, (t_lo - tr) / tr, (t_hi - tr) / tr, plateau_resid, &p, &om, info);
  if (rc != YS_OK)
    return rc;
  if ((rc = ys__loads_at(c, om, &p.l)) != YS_OK)
    return fail(info, rc, "at the rated-torque speed");
  p.l.torque = tr;
  char why[96];
  snprintf(why, sizeof(why), "region 2.5: rated torque at %.4g rpm (residual %.1e)",
           om * 30.0 / M_PI, info->residual);
  const double res = info->residual;
  held(op, info, YS_REGION_2_5, om, c->pitch, &p.l, why);
  info->residual = res;
  return YS_OK;
}

/* The region-3 state of this yaw, solved once for every gain. */
static int region3(ys_case *c, int fast, ys__op *op, ys_solve_info *info)
{
  ys__ycache *y = &c->yc;
  if (!y->have_r3) {
    const double hint = c->aligned_op.region == YS_REGION_3 ? c->aligned_op.pitch : NAN;
    ys_solve_info ri;
    memset(&ri, 0, sizeof(ri));
    ys__solve_pitch(c, c->ctrl->pitch_speed, ys_controller_region3_torque(c->ctrl), hint, fast,
                    &y->r3, &ri);
    y->r3_info = ri;
    y->have_r3 = 1;
  }
  *op = y->r3;
  const int n_eval = info->n_eval;
  *info = y->r3_info;
  info->n_eval = n_eval;
  return info->status;
}

/* Above region 2: region 2.5 or 3, from the torque at the fixed speeds. */
static int above(ys_case *c, double gain, int fast, ys__op *op, ys_solve_info *info)
{
  const ys_controller *k = c->ctrl;
  ys__ycache *y = &c->yc;
  const double tr = k->rated_torque, om_ref = k->rated_speed, om_pc = k->pitch_speed;
  const double om_k = sqrt(tr / gain);
  ys_loads l_pc, l_lo;
  int rc = fixed_loads(c, om_pc, &y->have_pc, &y->at_pc, &l_pc);
  if (rc != YS_OK)
    return fail(info, rc, "at the pitch loop's speed");
  if (l_pc.torque > ys_controller_region3_torque(k))
    return region3(c, fast, op, info);
  if (om_k >= om_ref && om_pc == om_ref)
    return held(op, info, YS_REGION_2_5, om_ref, c->pitch, &l_pc,
                "region 2.5: held at the rated speed below rated torque");
  if (l_pc.torque > tr)
    /* constant power whose region-3 torque is above rated torque: the
     * rotor at the pitch loop's speed with a torque between the two */
    return held(op, info, YS_REGION_2_5, om_pc, c->pitch, &l_pc,
                "region 2.5: held at the pitch loop's speed");
  /* The rated-torque plateau, from Omega_ref (or Omega_k below it) up to
   * the pitch loop's speed. */
  const double lo = om_k >= om_ref ? om_ref : om_k;
  rc = om_k >= om_ref ? fixed_loads(c, om_ref, &y->have_ref, &y->at_ref, &l_lo)
                      : ys__loads_at(c, lo, &l_lo);
  if (rc != YS_OK)
    return fail(info, rc, "at the start of the rated-torque plateau");
  if (om_k >= om_ref && l_lo.torque <= tr)
    return held(op, info, YS_REGION_2_5, om_ref, c->pitch, &l_lo,
                "region 2.5: held at the rated speed below rated torque");
  if (!(l_lo.torque > tr))
    return held(op, info, YS_REGION_2_5, lo, c->pitch, &l_lo,
                "region 2.5: at rated torque where K Omega^2 reaches it");
  return plateau_state(c, lo, l_lo.torque, om_pc, l_pc.torque, op, info);
}

/* Below region 2: the rotor held at its minimum speed, or no power. */
static int below(ys_case *c, ys__op *op, ys_solve_info *info)
{
  const ys_controller *k = c->ctrl;
  ys_loads l;
  int rc = k->min_speed > 0.0 ? fixed_loads(c, k->min_speed, &c->yc.have_min, &c->yc.at_min, &l)
                              : YS_ERR_NO_ROOT;
  if (rc != YS_OK && rc != YS_ERR_NO_ROOT)
    return fail(info, rc, "at the minimum speed");
  if (rc == YS_OK && l.torque > 0.0)
    return held(op, info, YS_REGION_1_5, k->min_speed, c->pitch, &l,
                "region 1.5: held at the minimum rotor speed");
  /* No positive torque at the minimum speed: the turbine does not run. */
  memset(&op->l, 0, sizeof(op->l));
  op->region = YS_REGION_1;
  op->omega = 0.0;
  op->pitch = c->pitch;
  op->flags |= YS_FLAG_BELOW_CUT_IN;
  info->status = YS_OK;
  info->residual = 0.0;
  snprintf(info->reason, sizeof(info->reason),
           "below cut-in: no positive torque at the minimum rotor speed");
  return YS_OK;
}

int ys__control_held(ys_case *c, int above_law, double gain, int fast, ys__op *op,
                     ys_solve_info *info)
{
  const ys_controller *k = c->ctrl;
  const int eval0 = c->n_eval;
  memset(op, 0, sizeof(*op));
  op->pitch = c->pitch;
  memset(info, 0, sizeof(*info));
  /* above: ys__control_state()'s region-3 test before its balance is
   * above()'s first, so the state is the same either way */
  int rc = above_law ? above(c, gain, fast, op, info) : below(c, op, info);
  if (rc == YS_OK && k->cut_out > 0.0 && c->m.u_hub > k->cut_out)
    op->flags |= YS_FLAG_ABOVE_CUT_OUT;
  info->n_eval = c->n_eval - eval0;
  return info->status = rc;
}

/* ys__control_state()'s first test: near or above rated (the aligned state,
 * or a yaw of an aligned state past region 2) with the pitch loop at the
 * torque loop's speed. */
static int pc_first(const ys_case *c)
{
  const ys_controller *k = c->ctrl;
  const int aligned = c->aligned_op.region == 0;
  return k->pitch_speed == k->rated_speed && (aligned || c->aligned_op.region >= YS_REGION_2_5);
}

int ys__control_region3_first(ys_case *c, int *region3)
{
  *region3 = 0;
  if (!pc_first(c))
    return YS_OK;
  ys_loads l_pc;
  const int rc = fixed_loads(c, c->ctrl->pitch_speed, &c->yc.have_pc, &c->yc.at_pc, &l_pc);
  if (rc == YS_OK)
    *region3 = l_pc.torque > ys_controller_region3_torque(c->ctrl);
  return rc;
}

int ys__control_state(ys_case *c, double gain, int fast, ys__op *op, ys_solve_info *info)
{
  const ys_controller *k = c->ctrl;
  const int eval0 = c->n_eval;
  memset(op, 0, sizeof(*op));
  op->pitch = c->pitch;
  double om = NAN;
  ys_loads l;
  int rc;
  /* Near or above rated (the aligned state, or a yaw of an aligned state
   * past region 2), region 3 first: when the torque at the pitch loop's
   * speed is above the region-3 torque no balance on K Omega^2 holds
   * below it (the root rule's balance has q <= K above it), so the
   * answer is the same and the search for one is saved. */
  if (pc_first(c)) {
    ys_loads l_pc;
    if ((rc = fixed_loads(c, k->pitch_speed, &c->yc.have_pc, &c->yc.at_pc, &l_pc)) != YS_OK) {
      info->n_eval = c->n_eval - eval0;
      return fail(info, rc, "at the pitch loop's speed");
    }
    if (l_pc.torque > ys_controller_region3_torque(k)) {
      rc = region3(c, fast, op, info);
      goto out;
    }
  }
  rc = ys__balance(c, gain, fast, &om, &l, info);
  const double om_b = fmin(k->rated_speed, sqrt(k->rated_torque / gain));
  if (rc == YS_OK && om >= k->min_speed && om <= om_b) {
    op->region = YS_REGION_2;
    op->omega = om;
    op->l = l;
  } else if ((rc == YS_OK && om < k->min_speed) ||
             (rc == YS_ERR_NO_ROOT && c->no_root == YS__NO_ROOT_STOP)) {
    memset(info, 0, sizeof(*info));
    rc = below(c, op, info);
  } else if (rc == YS_OK || (rc == YS_ERR_NO_ROOT && c->no_root == YS__NO_ROOT_RUNAWAY)) {
    memset(info, 0, sizeof(*info));
    rc = above(c, gain, fast, op, info);
  }
out:
  if (rc == YS_OK && k->cut_out > 0.0 && c->m.u_hub > k->cut_out)
    op->flags |= YS_FLAG_ABOVE_CUT_OUT;
  info->n_eval = c->n_eval - eval0;
  return info->status = rc;
}
