/* case_ref.c: a ys_case built around a given aligned reference
 * (ys__case_ref.h). A sweep that cuts a (shear, veer) pair into yaw
 * sub-ranges solves the reference once and gives it to every sub-range; this
 * file puts it into the case exactly where ys_case_create() puts a solved
 * one, so that the yawed points cannot tell the difference. It reads the
 * case's inside (ys__case.h) but changes nothing of case.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ys__case.h"
#include "ys__case_ref.h"

int ys__case_set_reference(ys_case *c, const ys_cell *ref)
{
  if (ref == NULL || ref->status != YS_OK || !isfinite(ref->omega) || !(ref->omega > 0.0) ||
      !isfinite(ref->power) || !isfinite(ref->torque) || !isfinite(ref->thrust) ||
      !isfinite(ref->pitch) || !isfinite(ref->region))
    return YS_ERR_INVAL;
  const long region = lround(10.0 * ref->region);
  if (region != YS_REGION_1_5 && region != YS_REGION_2 && region != YS_REGION_2_5 &&
      region != YS_REGION_3)
    return YS_ERR_INVAL;
  /* The aligned state as case.c's fill_state() writes it, from the same
   * values in the same operations: the points use omega, power, torque and
   * thrust; tsr, cp and ct are there for callers of ys_case_aligned(). */
  const double q = 0.5 * ys_rotor_density(c->rt) * c->area;
  const double u = c->m.u_hub;
  ys_state *s = &c->aligned;
  s->omega = ref->omega;
  s->tsr = ref->omega * c->radius / u;
  s->torque = ref->torque;
  s->thrust = ref->thrust;
  s->power = ref->power;
  s->cp = ref->power / (q * u * u * u);
  s->ct = ref->thrust / (q * u * u);
  s->gain = c->k0;
  s->pitch = ref->pitch;
  s->region = (int)region;
  s->power_el = ref->electrical_power;
  s->induction = ref->axial_induction;
  /* The controller's state, as ys_case_create() keeps it for the yawed
   * points (the region decides their shortcuts, the pitch their start). */
  memset(&c->aligned_op, 0, sizeof(c->aligned_op));
  c->aligned_op.omega = ref->omega;
  c->aligned_op.pitch = ref->pitch;
  c->aligned_op.region = (int)region;
  c->aligned_op.l.torque = ref->torque;
  c->aligned_op.l.thrust = ref->thrust;
  c->aligned_op.l.power = ref->power;
  c->aligned_op.l.induction = ref->axial_induction;
  c->aligned_flags = ref->flags;
  /* The element count is not in a cell; only "some" matters (the flag). */
  c->aligned_unsolved = (ref->flags & YS_FLAG_MOMENTUM_UNSOLVED) ? 1 : 0;
  memset(&c->aligned_info, 0, sizeof(c->aligned_info));
  c->aligned_info.residual = NAN;
  snprintf(c->aligned_info.reason, sizeof(c->aligned_info.reason),
           "given: solved by an earlier sweep of the pair");
  /* The yawed points' grid, anchored at the aligned speed as
   * ys_case_create() anchors it after its solve. */
  ys__grid_set(c, ref->omega);
  return YS_OK;
}
