/* case.c: one turbine, model and inflow profile (ys_case): the inflow field
 * per yaw, the aligned reference and the yawed points with their ratios.
 * The loads, the speed grid and the root rule every solver shares are
 * curve.c; the torque balance itself is refined in solve_nlopt.c or
 * solve_fast.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__case.h"
#include "ys__case_ref.h"
#include "ys__kmath.h"
#include "ys__rotor.h"
#include "ys__scale.h"

static int set_yaw(ys_case *c, double yaw)
{
  if (c->field_valid && c->field_yaw == yaw)
    return YS_OK;
  c->field_valid = 0;
  ys__grid_forget(c);
  memset(&c->yc, 0, sizeof(c->yc));
  int rc = c->m.induction == YS_INDUCTION_SECTOR
               ? ys__rotor_field_sector_at(c->rt, c->prof_s, c->prof_da, yaw, &c->geom, c->field,
                                           &c->skew, c->pp_dir)
               : ys__rotor_field_at(c->rt, c->prof_s, c->prof_da, yaw, &c->geom, c->field);
  if (rc != YS_OK)
    return rc;
  c->field_yaw = yaw;
  c->field_valid = 1;
  return YS_OK;
}

static void fill_state(const ys_case *c, double omega, const ys_loads *l, double gain, double pitch,
                       int region, ys_state *s)
{
  const double q = 0.5 * ys_rotor_density(c->rt) * c->area;
  const double u = c->m.u_hub;
  s->omega = omega;
  s->tsr = omega * c->radius / u;
  s->torque = l->torque;
  s->thrust = l->thrust;
  s->power = l->power;
  s->cp = l->power / (q * u * u * u);
  s->ct = l->thrust / (q * u * u);
  s->gain = gain;
  s->pitch = pitch;
  s->power_el = c->ctrl->gen_efficiency * l->power;
  s->induction = l->induction;
  s->region = region;
}

int ys__case_new(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                 ys_case **out)
{
  *out = NULL;
  if (rotor == NULL || m == NULL || p == NULL || !(k0 > 0.0) || !isfinite(k0))
    return YS_ERR_INVAL;
  int rc = ys_model_check(m, NULL, NULL);
  if (rc != YS_OK)
    return rc;
  if (ys_rotor_n_radial(rotor) != m->n_radial || ys_rotor_n_azimuth(rotor) != m->n_azimuth)
    return YS_ERR_MISMATCH;
  ys_case *c = calloc(1, sizeof(*c));
  if (c == NULL)
    return YS_ERR_NOMEM;
  c->rt = rotor;
  c->m = *m;
  c->k0 = k0;
  c->radius = ys_rotor_tip_radius(rotor);
  c->bem_tsr = NAN;
  const size_t nr = ys_rotor_n_radial(rotor);
  const size_t ne = nr * ys_rotor_n_azimuth(rotor);
  c->field = malloc(ys_rotor_field_len(rotor) * sizeof(double));
  c->prof_s = malloc(ne * sizeof(double));
  c->prof_da = malloc(ne * sizeof(double));
  c->a = calloc(nr, sizeof(double));
  c->ap = calloc(nr, sizeof(double));
  if (!c->field || !c->prof_s || !c->prof_da || !c->a || !c->ap) {
    rc = YS_ERR_NOMEM;
    goto fail;
  }
  if (m->induction == YS_INDUCTION_SECTOR && (rc = ys_sector_work_create(rotor, &c->sec)) != YS_OK)
    goto fail;
  if ((rc = ys_profile_copy(&c->p, p)) != YS_OK)
    goto fail;
  ys__rotor_geom(rotor, m->geometry == YS_GEOMETRY_FULL, &c->geom);
  c->area = ys__rotor_swept_area(rotor, &c->geom);
  ys__rotor_samples(rotor, &c->p, &c->geom, c->prof_s, c->prof_da);
  if (m->induction == YS_INDUCTION_CONSTANT)
    for (size_t j = 0; j < nr; j++)
      c->a[j] = m->induction_a;
  /* The pitch is the model's override or, by default, the turbine's; under
   * the full controller the lowest pitch at this wind speed, which the
   * minimum-pitch schedule may raise. */
  c->ctrl = ys_rotor_controller(rotor);
  c->full = m->controller == YS_CONTROLLER_FULL && c->ctrl->full;
  c->bem_pitch = NAN;
  c->pitch = isnan(m->pitch) ? ys_rotor_pitch(rotor) : m->pitch;
  c->fine_pitch = c->pitch;
  if (c->full) {
    ys_controller k = *c->ctrl;
    k.fine_pitch = c->pitch;
    c->pitch = ys_controller_min_pitch(&k, m->u_hub, m->peak_shaving);
  }
  *out = c;
  return YS_OK;
fail:
  ys_case_destroy(c);
  return rc;
}

/* The controller's state of the current field at gain K: where the
 * canonical solve put the balance below the minimum speed or above the
 * region-2 law (cls YS__CANON_BELOW or _ABOVE), made there without the
 * controller's search for it; else the controller's whole rule. */
static int control(ys_case *c, int cls, double gain, int fast, ys__op *op, ys_solve_info *info)
{
  if (cls == YS__CANON_BELOW || cls == YS__CANON_ABOVE)
    return ys__control_held(c, cls == YS__CANON_ABOVE, gain, fast, op, info);
  return ys__control_state(c, gain, fast, op, info);
}

/* The aligned reference of a fresh case: gamma = 0 with the nominal gain,
 * always refined with NLopt (Nelder-Mead for that method, else BOBYQA),
 * on a grid anchored at tip-speed ratio 1; cls: where the canonical solve
 * put it (YS__CANON_OTHER: nowhere known). */
static int solve_aligned(ys_case *c, int cls, ys_solve_info *ref_info)
{
  const ys_model *m = &c->m;
  const double k0 = c->k0;
  int rc;
  ys_solve_info info;
  memset(&info, 0, sizeof(info));
  double omega = 0.0;
  ys_loads l;
  if ((rc = set_yaw(c, 0.0)) != YS_OK) {
    info.status = rc;
    snprintf(info.reason, sizeof(info.reason), "inflow profile gave non-finite values");
    goto out;
  }
  ys__grid_set(c, m->u_hub / c->radius);
  ys__op op = {.pitch = c->pitch, .region = YS_REGION_2};
  if (c->full) {
    rc = control(c, cls, k0, 0, &op, &info);
    if (rc != YS_OK)
      goto out;
    if (op.region == YS_REGION_1) {
      rc = info.status = YS_ERR_NO_POWER;
      snprintf(info.reason, sizeof(info.reason),
               "the aligned turbine is below cut-in at %g m/s: no power to compare with", m->u_hub);
      goto out;
    }
    omega = op.omega;
    l = op.l;
  } else if ((rc = ys__balance(c, k0, 0, &omega, &l, &info)) != YS_OK) {
    goto out;
  }
  op.omega = omega;
  op.l = l;
  c->aligned_op = op;
  fill_state(c, omega, &l, k0, op.pitch, op.region, &c->aligned);
  c->aligned_unsolved = l.unsolved;
  c->aligned_flags = ys_case_state_flags(c, &c->aligned, l.unsolved) | op.flags;
  c->aligned_info = info;
  /* The yawed points' grid: anchored at the aligned speed, so that the
   * aligned state itself is node 0. What the reference's solve kept of yaw
   * 0 goes too: it was refined by the reference path (its region-3 pitch by
   * NLopt), and a yawed point at yaw 0 must be the same whether it is its
   * case's first point or comes after other yaws. */
  ys__grid_set(c, omega);
  memset(&c->yc, 0, sizeof(c->yc));
out:
  if (ref_info)
    *ref_info = info;
  return rc;
}

/* The aligned state from the canonical case cc: scaled from it where it
 * is in region 2 at the case's wind speed (YS__CANON_REGION2), or
 * YS__CANON_BELOW, YS__CANON_ABOVE or YS__CANON_OTHER (region 3 by the
 * canonical torque at the pitch loop's speed), the state then the
 * caller's to make. cc is kept for the yawed points in every one of these:
 * a yawed state that the canonical solve puts in region 2 at this wind
 * speed is scaled from it, whatever the aligned state's region, and one it
 * puts below or above the law is held there without the balance's search
 * (ys_case_point(): where the aligned state is past region 2 a yaw whose
 * torque at the pitch loop's speed is above the region-3 torque is region
 * 3 first, without the canonical point). A canonical torque that cannot be
 * had (a failure) leaves every point to its own wind speed. */
static int scale_aligned(ys_case *c, ys_case *cc, ys_solve_info *ref_info)
{
  ys_state a;
  uint32_t flags;
  if (cc == NULL)
    return YS__CANON_OTHER;
  const double w = ys__canon_pc_speed(c->rt, &c->m);
  double t_pc = NAN;
  if (!isnan(w)) {
    ys_state t;
    const int rc = ys_case_eval(cc, 0.0, w, &t);
    if (rc == YS_ERR_NOMEM)
      return rc;
    if (rc != YS_OK)
      return YS__CANON_OTHER;
    t_pc = t.torque;
  }
  const int cls =
      ys__canon_aligned(c->rt, &c->m, c->k0, &cc->aligned, cc->aligned_unsolved, t_pc, &a, &flags);
  c->cc = cc;
  c->canon = 1;
  if (cls != YS__CANON_REGION2)
    return cls;
  c->aligned = a;
  memset(&c->aligned_op, 0, sizeof(c->aligned_op));
  c->aligned_op.omega = a.omega;
  c->aligned_op.pitch = a.pitch;
  c->aligned_op.region = YS_REGION_2;
  c->aligned_op.l.torque = a.torque;
  c->aligned_op.l.thrust = a.thrust;
  c->aligned_op.l.power = a.power;
  c->aligned_op.l.induction = a.induction;
  c->aligned_op.l.unsolved = cc->aligned_unsolved;
  c->aligned_unsolved = cc->aligned_unsolved;
  c->aligned_flags = flags;
  c->aligned_info = cc->aligned_info;
  if (ref_info)
    *ref_info = cc->aligned_info;
  ys__grid_set(c, a.omega);
  c->scaled = 1;
  return cls;
}

int ys__case_create_canon(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                          ys_case *cc, const ys_cell *ref, ys_case **out, ys_solve_info *ref_info)
{
  ys_case *c;
  int rc = ys__case_new(rotor, k0, m, p, &c);
  *out = NULL;
  if (rc != YS_OK)
    return rc;
  const int cls = scale_aligned(c, cc, ref_info);
  if (cls < 0) {
    ys_case_destroy(c);
    return cls;
  }
  if (cls != YS__CANON_REGION2) {
    if (ref != NULL) {
      rc = ys__case_set_reference(c, ref);
      if (ref_info)
        *ref_info = c->aligned_info;
    } else {
      rc = solve_aligned(c, cls, ref_info);
    }
    if (rc != YS_OK) {
      ys_case_destroy(c);
      return rc;
    }
  }
  *out = c;
  return YS_OK;
}

int ys_case_create(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out, ys_solve_info *ref_info)
{
  /* Region 2 at another wind speed comes from the canonical case
   * (ys__scale.h), which this case owns when it uses it. */
  ys_case *cc = NULL;
  if (out != NULL && rotor != NULL && m != NULL && p != NULL && ys__canon_applies(rotor, m)) {
    /* Without one (no balance at 8 m/s, say) every point is solved at its
     * own speed; out of memory is a failure (the rule must not depend on
     * the memory a process has). */
    const int rc = ys__canon_case(rotor, k0, m, p, &cc);
    if (rc == YS_ERR_NOMEM) {
      *out = NULL;
      return rc;
    }
    if (rc != YS_OK)
      cc = NULL;
  }
  int rc = ys__case_create_canon(rotor, k0, m, p, cc, NULL, out, ref_info);
  if (rc == YS_OK && (*out)->canon)
    (*out)->cc_owned = 1;
  else
    ys_case_destroy(cc);
  return rc;
}

int ys__canon_case(const ys_rotor *rt, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out)
{
  ys_model mc = *m;
  mc.u_hub = YS__CANON_WIND_SPEED;
  mc.controller = YS_CONTROLLER_REGION2;
  mc.pitch = isnan(m->pitch) ? ys_rotor_pitch(rt) : m->pitch;
  return ys_case_create(rt, k0, &mc, p, out, NULL);
}

int ys__case_scaled(const ys_case *c)
{
  return c->scaled;
}

int ys__case_canon(const ys_case *c)
{
  return c->canon;
}

void ys_case_destroy(ys_case *c)
{
  if (c == NULL)
    return;
  if (c->cc_owned)
    ys_case_destroy(c->cc);
  ys_profile_free(&c->p);
  ys_sector_work_destroy(c->sec);
  ys__pstore_free(c->ps);
  free(c->field);
  free(c->prof_s);
  free(c->prof_da);
  free(c->a);
  free(c->ap);
  free(c);
}

const ys_state *ys_case_aligned(const ys_case *c)
{
  return &c->aligned;
}

uint32_t ys_case_aligned_flags(const ys_case *c)
{
  return c->aligned_flags;
}

uint32_t ys_case_state_flags(const ys_case *c, const ys_state *s, size_t unsolved)
{
  return ys__state_flags(c->rt, c->full, s, unsolved);
}

int ys_case_eval(ys_case *c, double yaw, double omega, ys_state *state)
{
  int rc = set_yaw(c, yaw);
  if (rc != YS_OK)
    return rc;
  ys_loads l;
  if ((rc = ys__loads_at(c, omega, &l)) != YS_OK)
    return rc;
  fill_state(c, omega, &l, 0.0, c->pitch, YS_REGION_2, state);
  return YS_OK;
}

static int point_direct(ys_case *c, double yaw, double gain, int cls, ys_point *out);

/* A failed point carries no number that could pass for a result. */
static void fail_yawed(ys_point *out, double gain)
{
  out->yawed.omega = out->yawed.tsr = out->yawed.torque = out->yawed.thrust = NAN;
  out->yawed.power = out->yawed.cp = out->yawed.ct = NAN;
  out->yawed.pitch = out->yawed.power_el = out->yawed.induction = NAN;
  out->yawed.gain = gain;
}

/* A point before its solve: the aligned state, every ratio NaN. */
static void point_start(const ys_case *c, double yaw, ys_point *out)
{
  memset(out, 0, sizeof(*out));
  out->yaw = yaw;
  out->aligned = c->aligned;
  out->power_ratio = out->rotor_speed_ratio = out->torque_ratio = out->thrust_ratio = NAN;
}

/* YS_OK if a point at (yaw, gain) can be solved, else the status and, in
 * why (may be NULL), the reason. */
static int check_input(const ys_case *c, double yaw, double gain, char *why, size_t n)
{
  if (!isfinite(yaw) || !(fabs(yaw) < M_PI / 2)) {
    if (why)
      snprintf(why, n, "yaw must be inside (-90, 90) deg");
    return isfinite(yaw) ? YS_ERR_RANGE : YS_ERR_NONFINITE;
  }
  if (c->m.speed_mode == YS_SPEED_TORQUE && (!isfinite(gain) || !(gain > 0.0))) {
    if (why)
      snprintf(why, n, "torque gain must be positive and finite");
    return isfinite(gain) ? YS_ERR_RANGE : YS_ERR_NONFINITE;
  }
  return YS_OK;
}

int ys_case_point(ys_case *c, double yaw, double gain, ys_point *out)
{
  if (c->canon) {
    int rc;
    if (ys__case_point_own(c, yaw, gain, out, &rc))
      return rc;
    ys_point cp;
    const int cst = ys_case_point(c->cc, yaw, gain, &cp);
    int scaled;
    return ys__case_point_from(c, yaw, gain, cst, &cp, out, &scaled);
  }
  return point_direct(c, yaw, gain, YS__CANON_OTHER, out);
}

int ys__case_point_own(ys_case *c, double yaw, double gain, ys_point *out, int *rc)
{
  /* a bad yaw or gain fails in point_direct(), before anything is
   * evaluated */
  const int valid = check_input(c, yaw, gain, NULL, 0) == YS_OK;
  if (c->canon && valid && (c->scaled || c->aligned_op.region < YS_REGION_2_5))
    return 0;
  const int eval0 = c->n_eval;
  int region3 = 0, trc = YS_ERR_INVAL;
  if (c->canon && valid && (trc = set_yaw(c, yaw)) == YS_OK &&
      (trc = ys__control_region3_first(c, &region3)) == YS_OK && !region3) {
    c->pending_eval = c->n_eval - eval0; /* counted with the canonical point */
    return 0;
  }
  if (trc == YS_ERR_NOMEM) {
    /* a failed point, not one solved by the other rule (the rule must not
     * depend on the memory a process has) */
    point_start(c, yaw, out);
    fail_yawed(out, gain);
    snprintf(out->info.reason, sizeof(out->info.reason), "%s at the pitch loop's speed",
             ys_strerror(trc));
    out->info.n_eval = c->n_eval - eval0;
    *rc = out->info.status = YS_ERR_NOMEM;
    return 1;
  }
  /* region 3 at this yaw, else a bad input or a failure that the solve at
   * this wind speed reports as its own */
  *rc = point_direct(c, yaw, gain, region3 ? YS__CANON_ABOVE : YS__CANON_OTHER, out);
  out->info.n_eval = c->n_eval - eval0; /* the test's evaluation too */
  return 1;
}

int ys__case_point_from(ys_case *c, double yaw, double gain, int cst, const ys_point *cp,
                        ys_point *out, int *scaled)
{
  const int pending = c->pending_eval;
  c->pending_eval = 0;
  if (cst == YS_ERR_NOMEM) {
    /* a failed point, not one solved by the other rule (the canonical
     * point's failure, with this case's aligned state) */
    *scaled = 0;
    *out = *cp;
    out->aligned = c->aligned;
    out->info.n_eval += pending;
    return cst;
  }
  const int cls =
      ys__canon_point(c->rt, &c->m, cst, cp, gain, &c->aligned, c->scaled, c->aligned_flags, out);
  *scaled = cls == YS__CANON_REGION2;
  const int rc = *scaled ? YS_OK : point_direct(c, yaw, gain, cls, out);
  out->info.n_eval += pending;
  return rc;
}

/* The point solved at the case's own wind speed; cls: where the canonical
 * solve put its balance (control(): below the minimum speed or above the
 * region-2 law, under the full controller, that search is not made
 * again). */
static int point_direct(ys_case *c, double yaw, double gain, int cls, ys_point *out)
{
  point_start(c, yaw, out);
  ys_solve_info *info = &out->info;
  int rc = check_input(c, yaw, gain, info->reason, sizeof(info->reason));
  if (rc != YS_OK)
    goto out;
  if ((rc = set_yaw(c, yaw)) != YS_OK) {
    snprintf(info->reason, sizeof(info->reason), "inflow profile gave non-finite values");
    goto out;
  }
  const double omega0 = c->aligned.omega;
  double omega = omega0;
  ys_loads l;
  ys__op op = {.pitch = c->aligned_op.pitch, .region = YS_REGION_2};
  if (c->m.speed_mode == YS_SPEED_TORQUE) {
    /* Every value depends only on (case, yaw, gain): the fast path's nodes
     * are functions of (case, yaw, node), and the other solvers start each
     * point from nothing. */
    const int fast = c->m.solver == YS_SOLVER_FAST;
    if (!fast) {
      ys__grid_forget(c);
      memset(&c->yc, 0, sizeof(c->yc));
    }
    if (c->full) {
      rc = control(c, cls, gain, fast, &op, info);
      if (rc != YS_OK)
        goto out;
      omega = op.omega;
      l = op.l;
    } else if ((rc = ys__balance(c, gain, fast, &omega, &l, info)) != YS_OK) {
      goto out;
    }
  } else {
    switch (c->m.speed_mode) {
    case YS_SPEED_COS: {
      double sy, cy;
      km_sincos(yaw, &sy, &cy);
      omega = omega0 * cy;
      break;
    }
    case YS_SPEED_RATIO: omega = omega0 * c->m.speed_value; break;
    default: omega = c->m.speed_value; break;
    }
    const int eval0 = c->n_eval;
    if ((rc = ys__loads_pitch(c, omega, op.pitch, &l)) != YS_OK) {
      snprintf(info->reason, sizeof(info->reason), "non-finite loads at the operating speed");
      goto out;
    }
    info->n_eval = c->n_eval - eval0;
    snprintf(info->reason, sizeof(info->reason), "prescribed rotor speed");
    gain = l.torque / (omega * omega);
  }
  fill_state(c, omega, &l, gain, op.pitch, op.region, &out->yawed);
  out->flags = ys_case_state_flags(c, &out->yawed, l.unsolved) | op.flags;
  if (c->aligned_flags)
    out->flags |= YS_FLAG_REFERENCE_FLAGGED;
  /* below cut-in the rotor stands: no torque, no thrust, every ratio 0 */
  ys__point_ratios(out);
  rc = YS_OK;
out:
  info->status = rc;
  if (rc != YS_OK)
    fail_yawed(out, gain);
  return rc;
}
