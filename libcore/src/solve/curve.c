/* curve.c: the torque curve every solver shares: rotor loads at a speed and
 * pitch for each induction model, the speed grid and its nodes, the root
 * rule (ys__bracket) that picks the balance all solvers refine. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ys__case.h"
#include "ys__kmath.h"
#include "ys__rotor.h"

int ys__loads_at(ys_case *c, double omega, ys_loads *l)
{
  return ys__loads_pitch(c, omega, c->pitch, l);
}

/* The pitch whose root tables start the sector BEM's element solves: the
 * below-rated (fine) pitch for it, else the nearest node of the pitch grid,
 * so that the rotor keeps tables for the fine pitch and the nodes the
 * region-3 solves visit only (at most YS__PITCH_NODES + 1 sets, which the
 * rotor's slots hold: the choice never depends on what was asked before),
 * and the choice depends on the pitch alone. */
static double table_pitch(const ys_case *c, double pitch)
{
  if (pitch == c->fine_pitch)
    return pitch;
  return YS__PITCH_NODE * round(pitch / YS__PITCH_NODE);
}

int ys__loads_pitch(ys_case *c, double omega, double pitch, ys_loads *l)
{
  return ys__loads_pitch_g(c, omega, pitch, NULL, NULL, l);
}

int ys__loads_pitch_g(ys_case *c, double omega, double pitch, const double *guess,
                      const double *guess_drho, ys_loads *l)
{
  c->n_eval++;
  int rc;
  switch (c->m.induction) {
  case YS_INDUCTION_SECTOR:
    rc = ys__rotor_loads_sector_g(c->rt, &c->geom, c->pp_dir, c->field, c->skew, c->m.u_hub, omega,
                                  pitch, table_pitch(c, pitch), guess_drho ? guess : NULL,
                                  guess ? guess_drho : NULL, &c->m.bem, c->m.skew, c->sec, l);
    break;
  case YS_INDUCTION_BEM: {
    /* The axisymmetric induction follows the tip-speed ratio and pitch, so
     * it is solved again whenever either changes; it is always solved with
     * wake rotation, and a' enters the loads when the model says so. */
    const double tsr = omega * c->radius / c->m.u_hub;
    if (!(tsr == c->bem_tsr) || !(pitch == c->bem_pitch)) {
      ys_bem_options o = c->m.bem;
      o.tangential = 1;
      rc = ys__rotor_bem_g(c->rt, &c->geom, tsr, pitch, &o, c->a, c->ap);
      if (rc != YS_OK) {
        c->bem_tsr = NAN;
        return rc;
      }
      c->bem_tsr = tsr;
      c->bem_pitch = pitch;
    }
    rc = ys__rotor_loads_g(c->rt, &c->geom, c->field, c->m.u_hub, omega, pitch, c->a,
                           c->m.bem.tangential ? c->ap : NULL, l);
    break;
  }
  default:
    rc = ys__rotor_loads_g(c->rt, &c->geom, c->field, c->m.u_hub, omega, pitch, c->a, NULL, l);
    break;
  }
  if (rc == YS_OK)
    c->unsolved = l->unsolved;
  return rc;
}

void ys__grid_forget(ys_case *c)
{
  memset(c->grid.ok, 0, sizeof(c->grid.ok));
}

void ys__grid_set(ys_case *c, double base)
{
  ys__grid *g = &c->grid;
  const double tsr_base = base * c->radius / c->m.u_hub;
  const double lr = km_log(YS__GRID_RATIO);
  g->base = base;
  g->i_min = (int)ceil(km_log(YS__TSR_MIN / tsr_base) / lr);
  g->i_max = (int)floor(km_log(YS__TSR_MAX / tsr_base) / lr);
  if (g->i_max - g->i_min + 1 > YS__GRID_MAX) /* cannot happen: the range is fixed */
    g->i_max = g->i_min + YS__GRID_MAX - 1;
  ys__grid_forget(c);
}

double ys__node_omega(const ys_case *c, int i)
{
  return c->grid.base * km_pow(YS__GRID_RATIO, (double)i);
}

int ys__node_q(ys_case *c, int i, double *q)
{
  ys__grid *g = &c->grid;
  const int k = i - g->i_min;
  if (!g->ok[k]) {
    const double om = ys__node_omega(c, i);
    ys_loads l;
    int rc = ys__loads_at(c, om, &l);
    if (rc != YS_OK)
      return rc;
    g->q[k] = l.torque / (om * om);
    g->f[k] = l.thrust / (om * om);
    g->ai[k] = l.induction;
    if (!isfinite(g->q[k]) || !isfinite(g->f[k]))
      return YS_ERR_NONFINITE;
    g->ok[k] = 1;
  }
  *q = g->q[k];
  return YS_OK;
}

int ys__bracket(ys_case *c, double gain, int *i_lo, char *why, size_t n)
{
  const ys__grid *g = &c->grid;
  const double u_over_r = c->m.u_hub / c->radius;
  int rc;
  double q;
  int prev = g->i_max;
  c->no_root = YS__NO_ROOT_NONE;
  if ((rc = ys__node_q(c, prev, &q)) != YS_OK)
    return rc;
  if (q > gain) {
    c->no_root = YS__NO_ROOT_RUNAWAY;
    snprintf(why, n,
             "no root: aerodynamic torque exceeds K Omega^2 up to tip-speed ratio %.3g (the rotor "
             "would run away)",
             ys__node_omega(c, g->i_max) / u_over_r);
    return YS_ERR_NO_ROOT;
  }
  int lo;
  for (;;) {
    lo = prev - YS__GRID_COARSE;
    if (lo < g->i_min)
      lo = g->i_min;
    if ((rc = ys__node_q(c, lo, &q)) != YS_OK)
      return rc;
    if (q > gain)
      break;
    if (lo == g->i_min) {
      c->no_root = YS__NO_ROOT_STOP;
      snprintf(why, n,
               "no root: aerodynamic torque below K Omega^2 down to tip-speed ratio %.3g (the "
               "rotor would stop)",
               ys__node_omega(c, g->i_min) / u_over_r);
      return YS_ERR_NO_ROOT;
    }
    prev = lo;
  }
  /* q(lo) > K >= q(prev): the highest node below prev with q > K. */
  for (int i = prev - 1; i > lo; i--) {
    if ((rc = ys__node_q(c, i, &q)) != YS_OK)
      return rc;
    if (q > gain) {
      *i_lo = i;
      return YS_OK;
    }
  }
  *i_lo = lo;
  return YS_OK;
}
