/* scale.c: region-2 states scaled from the canonical wind speed to another
 * (ys__scale.h). It reads the case's inside (ys__case.h) and changes only
 * the canonical case's inflow field (a loads evaluation). */
#include <math.h>
#include <string.h>

#include "ys__case.h"
#include "ys__scale.h"

static double fine_pitch(const ys_rotor *rt, const ys_model *m)
{
  return isnan(m->pitch) ? ys_rotor_pitch(rt) : m->pitch;
}

static int full_controller(const ys_rotor *rt, const ys_model *m)
{
  return m->controller == YS_CONTROLLER_FULL && ys_rotor_controller(rt)->full;
}

int ys__canon_applies(const ys_rotor *rt, const ys_model *m)
{
  if (m->speed_mode != YS_SPEED_TORQUE || m->u_hub == YS__CANON_WIND_SPEED)
    return 0;
  if (!full_controller(rt, m))
    return 1;
  ys_controller k = *ys_rotor_controller(rt);
  k.fine_pitch = fine_pitch(rt, m);
  return ys_controller_min_pitch(&k, m->u_hub, m->peak_shaving) == k.fine_pitch;
}

int ys__canon_case(const ys_rotor *rt, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out)
{
  ys_model mc = *m;
  mc.u_hub = YS__CANON_WIND_SPEED;
  mc.controller = YS_CONTROLLER_REGION2;
  mc.pitch = fine_pitch(rt, m);
  return ys_case_create(rt, k0, &mc, p, out, NULL);
}

/* A canonical state at s = U / U_c times the canonical wind speed. */
static void scaled(const ys_state *c, double s, double eff, ys_state *x)
{
  *x = *c;
  x->omega = c->omega * s;
  x->torque = c->torque * (s * s);
  x->thrust = c->thrust * (s * s);
  x->power = c->power * (s * s * s);
  x->power_el = eff * x->power;
  x->region = YS_REGION_2;
}

/* The flags a solve at m's wind speed gives a region-2 state (case.c and
 * control.c: the state's, and the controller's cut-out). */
static uint32_t flags_at(const ys_rotor *rt, const ys_model *m, const ys_state *x, int unsolved)
{
  const int full = full_controller(rt, m);
  uint32_t f = ys__state_flags(rt, full, x, unsolved ? 1 : 0);
  const ys_controller *k = ys_rotor_controller(rt);
  if (full && k->cut_out > 0.0 && m->u_hub > k->cut_out)
    f |= YS_FLAG_ABOVE_CUT_OUT;
  return f;
}

/* Region 2 at m's wind speed for a state at speed omega and gain K: the
 * test of ys__control_state(). */
static int in_region2(const ys_rotor *rt, const ys_model *m, double omega, double gain)
{
  if (!full_controller(rt, m))
    return 1;
  const ys_controller *k = ys_rotor_controller(rt);
  const double om_b = fmin(k->rated_speed, sqrt(k->rated_torque / gain));
  return omega >= k->min_speed && omega <= om_b;
}

int ys__canon_aligned(ys_case *cc, const ys_model *m, double k0, ys_state *a, uint32_t *flags)
{
  const ys_rotor *rt = cc->rt;
  const double s = m->u_hub / YS__CANON_WIND_SPEED;
  const ys_controller *k = ys_rotor_controller(rt);
  scaled(&cc->aligned, s, k->gen_efficiency, a);
  if (!in_region2(rt, m, a->omega, k0))
    return 0;
  if (full_controller(rt, m) && k->pitch_speed == k->rated_speed) {
    /* control.c tests region 3 first for the aligned state: the torque at
     * the pitch loop's speed, here at that speed over s on the canonical
     * case, times s^2. */
    ys_state t;
    if (ys_case_eval(cc, 0.0, k->pitch_speed / s, &t) != YS_OK)
      return 0;
    if (!(t.torque * (s * s) <= ys_controller_region3_torque(k)))
      return 0;
  }
  *flags = flags_at(rt, m, a, cc->aligned_unsolved > 0);
  return 1;
}

int ys__canon_point(const ys_case *cc, const ys_model *m, int st, const ys_point *cp, double gain,
                    const ys_state *a, uint32_t a_flags, ys_point *out)
{
  if (st != YS_OK)
    return 0;
  const ys_rotor *rt = cc->rt;
  const double s = m->u_hub / YS__CANON_WIND_SPEED;
  ys_state y;
  scaled(&cp->yawed, s, ys_rotor_controller(rt)->gen_efficiency, &y);
  if (!in_region2(rt, m, y.omega, gain))
    return 0;
  *out = *cp;
  out->aligned = *a;
  out->yawed = y;
  out->flags = flags_at(rt, m, &y, (cp->flags & YS_FLAG_MOMENTUM_UNSOLVED) != 0);
  if (a_flags)
    out->flags |= YS_FLAG_REFERENCE_FLAGGED;
  return 1;
}
