/* scale.c: region-2 states scaled from the canonical wind speed to another
 * (ys__scale.h), and the envelope flags of a state. Arithmetic on states
 * only: the solves are case.c's. */
#include <math.h>
#include <string.h>

#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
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
  if (m->speed_mode != YS_SPEED_TORQUE)
    return 0;
  if (!full_controller(rt, m))
    return m->u_hub != YS__CANON_WIND_SPEED;
  ys_controller k = *ys_rotor_controller(rt);
  k.fine_pitch = fine_pitch(rt, m);
  return ys_controller_min_pitch(&k, m->u_hub, m->peak_shaving) == k.fine_pitch;
}

/* Betz's limit on C_p. */
#define BETZ_CP (16.0 / 27.0)

uint32_t ys__state_flags(const ys_rotor *rt, int full, const ys_state *s, size_t unsolved)
{
  double rated_power, rated_speed, min_speed, tsr_opt;
  ys_rotor_envelope(rt, &rated_power, &rated_speed, &min_speed, &tsr_opt);
  uint32_t f = 0;
  if (s->cp > BETZ_CP)
    f |= YS_FLAG_CP_ABOVE_BETZ;
  if (rated_speed > 0.0 && s->omega > rated_speed)
    f |= YS_FLAG_ABOVE_RATED_SPEED;
  if (rated_power > 0.0 && s->power > rated_power)
    f |= YS_FLAG_ABOVE_RATED_POWER;
  if (tsr_opt > 0.0 && s->tsr < YS_STALL_TSR_FRACTION * tsr_opt)
    f |= YS_FLAG_STALLED;
  if ((min_speed > 0.0 && s->omega < min_speed) || (rated_speed > 0.0 && s->omega > rated_speed))
    f |= YS_FLAG_OUTSIDE_REGION2;
  if (unsolved > 0)
    f |= YS_FLAG_MOMENTUM_UNSOLVED;
  if (full) {
    /* The controller keeps the rotor inside its envelope: what remains is
     * said by its own flags (cut-in, cut-out, pitch). */
    f &= ~(uint32_t)(YS_FLAG_ABOVE_RATED_SPEED | YS_FLAG_ABOVE_RATED_POWER |
                     YS_FLAG_OUTSIDE_REGION2);
    /* standing still, or pitched: a low tip-speed ratio is no stall */
    if (s->region == YS_REGION_1 || s->region == YS_REGION_3)
      f &= ~(uint32_t)YS_FLAG_STALLED;
  }
  return f;
}

void ys__point_ratios(ys_point *p)
{
  p->power_ratio = p->yawed.power / p->aligned.power;
  p->rotor_speed_ratio = p->yawed.omega / p->aligned.omega;
  p->torque_ratio = p->yawed.torque / p->aligned.torque;
  p->thrust_ratio = p->yawed.thrust / p->aligned.thrust;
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

/* Where a state at speed omega and gain K is at m's wind speed, by the
 * tests of ys__control_state() after its balance: below the minimum speed
 * (region 1.5, or no power), on the region-2 law, or above it. */
static int classify(const ys_rotor *rt, const ys_model *m, double omega, double gain)
{
  if (!full_controller(rt, m))
    return YS__CANON_REGION2;
  const ys_controller *k = ys_rotor_controller(rt);
  if (omega < k->min_speed)
    return YS__CANON_BELOW;
  const double om_b = fmin(k->rated_speed, sqrt(k->rated_torque / gain));
  return omega <= om_b ? YS__CANON_REGION2 : YS__CANON_ABOVE;
}

double ys__canon_pc_speed(const ys_rotor *rt, const ys_model *m)
{
  const ys_controller *k = ys_rotor_controller(rt);
  if (!full_controller(rt, m) || k->pitch_speed != k->rated_speed)
    return NAN;
  return k->pitch_speed / (m->u_hub / YS__CANON_WIND_SPEED);
}

int ys__canon_aligned(const ys_rotor *rt, const ys_model *m, double k0, const ys_state *ca,
                      size_t unsolved, double t_pc, ys_state *a, uint32_t *flags)
{
  const double s = m->u_hub / YS__CANON_WIND_SPEED;
  const ys_controller *k = ys_rotor_controller(rt);
  /* control.c tests region 3 first for the aligned state: the torque at
   * the pitch loop's speed, here the canonical torque at that speed over s
   * (ys__canon_pc_speed()) times s^2. */
  if (!isnan(ys__canon_pc_speed(rt, m)) && !(t_pc * (s * s) <= ys_controller_region3_torque(k)))
    return YS__CANON_OTHER;
  ys_state x;
  scaled(ca, s, k->gen_efficiency, &x);
  const int cls = classify(rt, m, x.omega, k0);
  if (cls == YS__CANON_REGION2) {
    *a = x;
    *flags = flags_at(rt, m, a, unsolved > 0);
  }
  return cls;
}

int ys__canon_point(const ys_rotor *rt, const ys_model *m, int st, const ys_point *cp, double gain,
                    const ys_state *a, int a_scaled, uint32_t a_flags, ys_point *out)
{
  if (st != YS_OK)
    return YS__CANON_OTHER;
  const double s = m->u_hub / YS__CANON_WIND_SPEED;
  ys_state y;
  scaled(&cp->yawed, s, ys_rotor_controller(rt)->gen_efficiency, &y);
  const int cls = classify(rt, m, y.omega, gain);
  if (cls == YS__CANON_REGION2 && a != NULL) {
    *out = *cp;
    out->aligned = *a;
    out->yawed = y;
    if (!a_scaled)
      ys__point_ratios(out); /* against an aligned state solved at m's wind speed */
    out->flags = flags_at(rt, m, &y, (cp->flags & YS_FLAG_MOMENTUM_UNSOLVED) != 0);
    if (a_flags)
      out->flags |= YS_FLAG_REFERENCE_FLAGGED;
  }
  return cls;
}
