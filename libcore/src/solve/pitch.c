/* pitch.c: region 3's blade pitch. At the pitch loop's speed the
 * aerodynamic torque falls as the blades pitch towards feather; the state
 * is the smallest pitch at or above the lowest pitch of the wind speed
 * where it comes down to the region-3 torque. The torque is sampled on the
 * pitch grid (whole degrees, ys__case.h), whose nodes have root tables of
 * their own that every state of the rotor shares; the bracket between two
 * nodes comes from a secant-guided search over the nodes, then the fast
 * path refines it (inverse cubic interpolation through four nodes for the
 * first point, then from each exact evaluation an inverse quadratic step,
 * taken unevaluated when short, else evaluated next, with a safeguarded
 * secant behind it), the reference path with NLopt. The search
 * assumes the torque falls with pitch between the lowest pitch and the
 * answer (attached flow); the nodes it visits are checked. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ys__case.h"

#define PITCH_TOL      1e-11 /* relative torque residual, as the fast speed path */
#define PITCH_MAX_ITER 40
/* An inverse quadratic step shorter than this (rad) is taken without
 * verifying it: its error is about the step times the node spacing
 * squared, 3e-10 rad. */
#define PITCH_IQI_STEP 1e-6

static double node_pitch(int i)
{
  return (double)(i - YS__PITCH_NODE0) * YS__PITCH_NODE;
}

/* The sector BEM's element solutions of a yaw's pitch solve. Each node's
 * evaluation keeps its roots, and so does each evaluation of the
 * refinement; an evaluation of the refinement (between two nodes) starts
 * its elements from the Lagrange interpolation in pitch, at its own pitch,
 * of the kept roots (and of the slopes their solves started from) at the
 * up to four nearest of: the nodes of the bracket and its neighbours (those
 * the first estimate reads; the bracket's two alone at the ends of the
 * pitch grid, its upper one alone above the lowest pitch), copied into
 * slots of their own when the refinement starts, and the refinement's
 * earlier evaluations. A
 * root moves smoothly with the pitch, so these guesses are far closer than
 * those of the nearest node's root table, half a degree away at worst
 * (on the built-in turbine at 14 and 20 m/s, 1.9-2.0 residuals an element
 * between the nodes instead of 2.7-3.1; 1.06-1.07 at the nodes). The points interpolated are fixed
 * by the bracket and the refinement, not by the nodes the search happened to visit (which depend on
 * where it started), so a cell's bits depend only on (case, yaw). */
void ys__pstore_free(ys__pstore *ps)
{
  if (ps == NULL)
    return;
  free(ps->phi);
  free(ps->drho);
  free(ps->g);
  free(ps->gd);
  free(ps);
}

/* @retval 1 the case keeps solutions, 0 it does not (no sector BEM), -1 out
 * of memory */
static int ps_ready(ys_case *c)
{
  if (c->sec == NULL)
    return 0;
  if (c->ps != NULL)
    return 1;
  const size_t n = ys_rotor_n_radial(c->rt) * ys_rotor_n_azimuth(c->rt);
  const size_t slots = YS__PS_SLOTS;
  ys__pstore *ps = calloc(1, sizeof(*ps));
  if (ps == NULL)
    return -1;
  ps->n = n;
  ps->phi = malloc(slots * n * sizeof(double));
  ps->drho = malloc(slots * n * sizeof(double));
  ps->g = malloc(n * sizeof(double));
  ps->gd = malloc(n * sizeof(double));
  if (!ps->phi || !ps->drho || !ps->g || !ps->gd) {
    ys__pstore_free(ps);
    return -1;
  }
  c->ps = ps;
  return 1;
}

/* The last evaluation's solution into slot k. */
static void ps_put(ys_case *c, int k)
{
  const double *phi, *drho;
  ys__sector_work_solution(c->sec, &phi, &drho);
  const size_t n = c->ps->n;
  memcpy(c->ps->phi + (size_t)k * n, phi, n * sizeof(double));
  memcpy(c->ps->drho + (size_t)k * n, drho, n * sizeof(double));
}

static void ps_put_node(ys_case *c, int i)
{
  ys__ycache *y = &c->yc;
  const int k = y->ps_nn % YS__PS_NODES;
  y->ps_nn++;
  y->ps_node[k] = i + 1;
  ps_put(c, k);
}

static int ps_node_slot(const ys_case *c, int i)
{
  for (int k = 0; k < YS__PS_NODES; k++)
    if (c->yc.ps_node[k] == i + 1)
      return k;
  return -1;
}

/* Slot k's solution into slot to. */
static void ps_copy(ys_case *c, int k, int to)
{
  const size_t n = c->ps->n;
  memcpy(c->ps->phi + (size_t)to * n, c->ps->phi + (size_t)k * n, n * sizeof(double));
  memcpy(c->ps->drho + (size_t)to * n, c->ps->drho + (size_t)k * n, n * sizeof(double));
}

/* The refinement's start: the bracket's nodes[0 .. nn) into the bracket's
 * slots, from their node slots or evaluated again where a long search gave
 * those up (a node's solution is a function of (yaw, node)).
 * @retval YS_OK or the evaluation's failure */
static int ps_bracket(ys_case *c, double omega, const int *nodes, int nn)
{
  ys__ycache *y = &c->yc;
  y->ps_nb = 0;
  y->ps_nr = 0;
  for (int q = 0; q < nn; q++) {
    const int k = ps_node_slot(c, nodes[q]);
    if (k >= 0) {
      ps_copy(c, k, YS__PS_NODES + q);
    } else {
      ys_loads l;
      const int rc = ys__loads_pitch(c, omega, node_pitch(nodes[q]), &l);
      if (rc != YS_OK)
        return rc;
      ps_put(c, YS__PS_NODES + q);
    }
    y->ps_bnode[q] = nodes[q];
  }
  y->ps_nb = nn;
  return YS_OK;
}

/* The guesses at pitch x (ps->g, ps->gd) from the bracket's slots and the
 * refinement's. @retval 1 made, 0 fewer than two points */
static int ps_guess(ys_case *c, double x)
{
  const ys__ycache *y = &c->yc;
  const int nr = y->ps_nr < YS__PS_REFINE ? y->ps_nr : YS__PS_REFINE;
  double px[YS__PS_BRACKET + YS__PS_REFINE];
  int slot[YS__PS_BRACKET + YS__PS_REFINE], n = 0;
  for (int q = 0; q < y->ps_nb; q++) {
    px[n] = node_pitch(y->ps_bnode[q]);
    slot[n++] = YS__PS_NODES + q;
  }
  for (int q = 0; q < nr; q++) {
    px[n] = y->ps_rx[q];
    slot[n++] = YS__PS_NODES + YS__PS_BRACKET + q;
  }
  int pick[4], np = 0;
  while (np < 4) {
    int best = -1;
    for (int k = 0; k < n; k++) {
      int dup = 0;
      for (int q = 0; q < np; q++)
        dup |= px[k] == px[pick[q]];
      if (!dup && (best < 0 || fabs(px[k] - x) < fabs(px[best] - x)))
        best = k;
    }
    if (best < 0)
      break;
    pick[np++] = best;
  }
  if (np < 2)
    return 0;
  double w[4];
  for (int a = 0; a < np; a++) {
    w[a] = 1.0;
    for (int q = 0; q < np; q++)
      if (q != a)
        w[a] *= (x - px[pick[q]]) / (px[pick[a]] - px[pick[q]]);
  }
  const ys__pstore *ps = c->ps;
  const size_t ne = ps->n;
  for (size_t e = 0; e < ne; e++) {
    double g = 0.0, gd = 0.0;
    for (int a = 0; a < np; a++) {
      const size_t at = (size_t)slot[pick[a]] * ne + e;
      g += w[a] * ps->phi[at];
      gd += w[a] * ps->drho[at];
    }
    ps->g[e] = g;
    ps->gd[e] = gd;
  }
  return 1;
}

/* The torque, thrust (and induction) at node i at the pitch loop's speed,
 * once per yaw. */
static int node_at(ys_case *c, double omega, int i, double *t, double *f)
{
  ys__ycache *y = &c->yc;
  if (!y->pok[i]) {
    ys_loads l;
    int rc = ys__loads_pitch(c, omega, node_pitch(i), &l);
    if (rc != YS_OK)
      return rc;
    if (c->ps != NULL)
      ps_put_node(c, i);
    if (!isfinite(l.torque) || !isfinite(l.thrust))
      return YS_ERR_NONFINITE;
    y->pt[i] = l.torque;
    y->pf[i] = l.thrust;
    y->pa[i] = l.induction;
    y->pok[i] = 1;
  }
  *t = y->pt[i];
  *f = y->pf[i];
  return YS_OK;
}

/* A bracket of the root: x_a (the lowest pitch or node ia) with r > 0,
 * node ib with r <= 0. */
typedef struct bracket {
  int ia, ib; /* ia = -1: x_a is the lowest pitch itself */
  double xa, xb, ra, rb, fa, fb, aa, ab;
} bracket;

/* The next node to look at: the secant's prediction between the nearest
 * known values, kept strictly inside (ia, ib), or the next one up. */
static int next_node(const bracket *b, int i_first, int i_last, int have_b)
{
  int lo = b->ia < 0 ? i_first : b->ia + 1, hi = have_b ? b->ib - 1 : i_last;
  if (lo > hi)
    return -1;
  int j = lo;
  if (have_b && b->ra != b->rb) {
    const double x = b->xa + b->ra * (b->xb - b->xa) / (b->ra - b->rb);
    j = (int)floor(x / YS__PITCH_NODE) + YS__PITCH_NODE0;
  }
  return j < lo ? lo : j > hi ? hi : j;
}

/* Finds the bracket by the nodes. @retval YS_OK, YS_ERR_NO_ROOT (none up
 * to the maximum pitch: *b holds the highest node), or a loads failure */
static int search(ys_case *c, double omega, double target, double hint, bracket *b)
{
  const double lo_pitch = c->pitch;
  const int i_first = (int)floor(lo_pitch / YS__PITCH_NODE) + YS__PITCH_NODE0 + 1;
  int i_last = (int)floor(c->ctrl->max_pitch / YS__PITCH_NODE + 1e-9) + YS__PITCH_NODE0;
  if (i_last >= YS__PITCH_NODES)
    i_last = YS__PITCH_NODES - 1;
  int have_b = 0;
  b->ia = -1;
  b->xa = lo_pitch;
  b->ra = c->yc.at_pc.torque - target;
  b->fa = c->yc.at_pc.thrust;
  b->aa = c->yc.at_pc.induction;
  /* The first look: the hint's node, else the next node up; after it the
   * secant of the two nearest values. */
  int j = isfinite(hint) ? (int)floor(hint / YS__PITCH_NODE) + YS__PITCH_NODE0 : i_first;
  if (j < i_first)
    j = i_first;
  if (j > i_last)
    j = i_last;
  double prev_x = NAN, prev_r = NAN;
  while (j >= 0) {
    double t, f;
    int rc = node_at(c, omega, j, &t, &f);
    if (rc != YS_OK)
      return rc;
    const double x = node_pitch(j), r = t - target;
    if (r > 0.0) {
      b->ia = j;
      b->xa = x;
      b->ra = r;
      b->fa = f;
      b->aa = c->yc.pa[j];
    } else {
      b->ib = j;
      b->xb = x;
      b->rb = r;
      b->fb = f;
      b->ab = c->yc.pa[j];
      have_b = 1;
    }
    if (have_b && b->ib == (b->ia < 0 ? i_first : b->ia + 1))
      return YS_OK;
    if (!have_b && b->ia >= i_last)
      return YS_ERR_NO_ROOT;
    if (!have_b && isfinite(prev_r) && prev_r > r) {
      /* above the root still: jump to where the secant of the last two
       * nodes crosses it (one node further at least) */
      const double xs = x + r * (x - prev_x) / (prev_r - r);
      int k = (int)floor(xs / YS__PITCH_NODE) + YS__PITCH_NODE0;
      j = k <= j ? j + 1 : k > i_last ? i_last : k;
    } else {
      j = next_node(b, i_first, i_last, have_b);
    }
    prev_x = x;
    prev_r = r;
  }
  return have_b ? YS_OK : YS_ERR_NO_ROOT;
}

/* Lagrange interpolation through three points at x (x[] distinct). */
static double lagrange3(const double *xs, const double *ys, double x)
{
  double v = 0.0;
  for (int a = 0; a < 3; a++) {
    double la = 1.0;
    for (int k = 0; k < 3; k++)
      if (k != a)
        la *= (x - xs[k]) / (xs[a] - xs[k]);
    v += la * ys[a];
  }
  return v;
}

/* The first estimate: inverse cubic interpolation of the pitch against
 * the torque through the nodes ia-1 .. ib+1 where they exist and the
 * torque falls strictly; else regula falsi. */
static int first_estimate(ys_case *c, double omega, double target, const bracket *b, double *x)
{
  *x = b->xa + b->ra * (b->xb - b->xa) / (b->ra - b->rb);
  if (b->ia < 0 || b->ia - 1 < 0 || b->ib + 1 >= YS__PITCH_NODES)
    return YS_OK;
  double tn[4], xn[4], f;
  for (int j = 0; j < 4; j++) {
    int rc = node_at(c, omega, b->ia - 1 + j, &tn[j], &f);
    if (rc != YS_OK)
      return rc;
    xn[j] = node_pitch(b->ia - 1 + j);
  }
  if (!(tn[0] > tn[1] && tn[1] > tn[2] && tn[2] > tn[3]))
    return YS_OK;
  double v = 0.0;
  for (int j = 0; j < 4; j++) {
    double w = 1.0;
    for (int m = 0; m < 4; m++)
      if (m != j)
        w *= (target - tn[m]) / (tn[j] - tn[m]);
    v += w * xn[j];
  }
  if (v > b->xa && v < b->xb)
    *x = v;
  return YS_OK;
}

static void state(ys__op *op, double omega, double pitch, double target, double thrust,
                  double induction, size_t unsolved)
{
  op->region = YS_REGION_3;
  op->omega = omega;
  op->pitch = pitch;
  op->l.torque = target;
  op->l.thrust = thrust;
  op->l.power = target * omega;
  op->l.unsolved = unsolved;
  op->l.induction = induction;
}

/* The fast refinement inside the bracket. */
static int refine_fast(ys_case *c, double omega, double target, bracket b, ys__op *op,
                       ys_solve_info *info)
{
  double x;
  int rc = first_estimate(c, omega, target, &b, &x);
  if (rc != YS_OK)
    return rc;
  /* the nodes whose kept solutions start the refinement's elements: the
   * bracket's, and their neighbours' where the first estimate read them */
  if (c->ps != NULL) {
    int nodes[4], nn = 0;
    if (b.ia >= 1 && b.ib + 1 < YS__PITCH_NODES)
      for (int j = b.ia - 1; j <= b.ib + 1; j++)
        nodes[nn++] = j;
    else {
      if (b.ia >= 0)
        nodes[nn++] = b.ia;
      nodes[nn++] = b.ib;
    }
    if ((rc = ps_bracket(c, omega, nodes, nn)) != YS_OK)
      return rc;
  }
  double x_prev = NAN, r_prev = NAN;
  for (int it = 0; it < PITCH_MAX_ITER; it++) {
    ys_loads l;
    const int guessed = c->ps != NULL && ps_guess(c, x);
    rc = guessed ? ys__loads_pitch_g(c, omega, x, c->ps->g, c->ps->gd, &l)
                 : ys__loads_pitch(c, omega, x, &l);
    if (rc != YS_OK)
      return rc;
    if (c->ps != NULL) {
      ys__ycache *y = &c->yc;
      const int q = y->ps_nr % YS__PS_REFINE;
      y->ps_nr++;
      y->ps_rx[q] = x;
      ps_put(c, YS__PS_NODES + YS__PS_BRACKET + q);
    }
    const double r = l.torque - target;
    if (!isfinite(r) || !isfinite(l.thrust))
      return YS_ERR_NONFINITE;
    info->residual = r / target;
    if (fabs(info->residual) <= PITCH_TOL) {
      state(op, omega, x, target, l.thrust, l.induction, l.unsolved);
      snprintf(info->reason, sizeof(info->reason),
               "region 3: pitch %.4g deg, secant, residual %.1e", x * 180.0 / M_PI, info->residual);
      return YS_OK;
    }
    /* an inverse quadratic step through this point and the two bracket
     * ends: taken without an evaluation when it is short, else the next
     * point (from the second on, two of its three points lie near the
     * root, so the step is far more accurate than the secant's) */
    const double rr[3] = {b.ra, b.rb, r}, xx[3] = {b.xa, b.xb, x};
    const double star = lagrange3(rr, xx, 0.0);
    const int star_in = isfinite(star) && star > b.xa && star < b.xb;
    if (star_in && fabs(star - x) <= PITCH_IQI_STEP) {
      const double ff[3] = {b.fa, b.fb, l.thrust}, aa[3] = {b.aa, b.ab, l.induction};
      const double thrust = lagrange3(xx, ff, star), induction = lagrange3(xx, aa, star);
      state(op, omega, star, target, thrust, induction, l.unsolved);
      const double d = fmax(fabs(star - b.xa), fabs(star - b.xb));
      info->residual = fabs(star - x) * d * d;
      snprintf(info->reason, sizeof(info->reason),
               "region 3: pitch %.4g deg, inverse quadratic step, error %.1e rad",
               star * 180.0 / M_PI, info->residual);
      return YS_OK;
    }
    if (r > 0.0) {
      b.xa = x;
      b.ra = r;
      b.fa = l.thrust;
      b.aa = l.induction;
    } else {
      b.xb = x;
      b.rb = r;
      b.fb = l.thrust;
      b.ab = l.induction;
    }
    double next = star_in && star > b.xa && star < b.xb ? star : NAN;
    if (!(next > b.xa && next < b.xb) && isfinite(x_prev) && r != r_prev)
      next = x - r * (x - x_prev) / (r - r_prev);
    if (!(next > b.xa && next < b.xb))
      next = b.xa + b.ra * (b.xb - b.xa) / (b.ra - b.rb);
    if (!(next > b.xa && next < b.xb))
      next = 0.5 * (b.xa + b.xb);
    x_prev = x;
    r_prev = r;
    x = next;
  }
  snprintf(info->reason, sizeof(info->reason),
           "region 3: the pitch secant did not reach residual %.0e in %d steps", PITCH_TOL,
           PITCH_MAX_ITER);
  return YS_ERR_MAXEVAL;
}

typedef struct pitch_ctx {
  double omega, target;
  ys_loads l;
} pitch_ctx;

static int pitch_resid(ys_case *c, double pitch, void *data, double *r)
{
  pitch_ctx *p = data;
  int rc = ys__loads_pitch(c, p->omega, pitch, &p->l);
  if (rc != YS_OK)
    return rc;
  *r = (p->l.torque - p->target) / p->target;
  return isfinite(*r) ? YS_OK : YS_ERR_NONFINITE;
}

/* The reference refinement: NLopt inside the bracket. */
static int refine_nlopt(ys_case *c, double omega, double target, const bracket *b, ys__op *op,
                        ys_solve_info *info)
{
  pitch_ctx p = {.omega = omega, .target = target};
  double x = NAN;
  int rc =
      ys__nlopt_root(c, b->xa, b->xb, b->ra / target, b->rb / target, pitch_resid, &p, &x, info);
  if (rc != YS_OK)
    return rc;
  if ((rc = ys__loads_pitch(c, omega, x, &p.l)) != YS_OK)
    return rc;
  state(op, omega, x, target, p.l.thrust, p.l.induction, p.l.unsolved);
  char why[sizeof(info->reason) + 32];
  snprintf(why, sizeof(why), "region 3: pitch %.4g deg, %s", x * 180.0 / M_PI, info->reason);
  snprintf(info->reason, sizeof(info->reason), "%.*s", (int)sizeof(info->reason) - 1, why);
  return YS_OK;
}

int ys__solve_pitch(ys_case *c, double omega, double target, double hint, int fast, ys__op *op,
                    ys_solve_info *info)
{
  memset(op, 0, sizeof(*op));
  info->status = YS_OK;
  bracket b;
  memset(&b, 0, sizeof(b));
  if (fast && ps_ready(c) < 0) {
    snprintf(info->reason, sizeof(info->reason),
             "out of memory for the pitch solve's element solutions");
    return info->status = YS_ERR_NOMEM;
  }
  int rc = search(c, omega, target, hint, &b);
  if (rc == YS_ERR_NO_ROOT) {
    /* Even the highest pitch leaves the torque above the region-3 torque:
     * the state at that pitch, flagged. */
    ys_loads l;
    const double x = b.ia >= 0 ? node_pitch(b.ia) : c->pitch;
    if ((rc = ys__loads_pitch(c, omega, x, &l)) == YS_OK) {
      op->region = YS_REGION_3;
      op->omega = omega;
      op->pitch = x;
      op->l = l;
      op->flags |= YS_FLAG_PITCH_UNSOLVED;
      info->residual = (l.torque - target) / target;
      snprintf(info->reason, sizeof(info->reason),
               "region 3: torque above rated at the maximum pitch %.4g deg", x * 180.0 / M_PI);
      return info->status = YS_OK;
    }
  }
  if (rc == YS_OK)
    rc = fast ? refine_fast(c, omega, target, b, op, info)
              : refine_nlopt(c, omega, target, &b, op, info);
  if (rc != YS_OK && info->reason[0] == '\0')
    snprintf(info->reason, sizeof(info->reason), "%s during the pitch solve",
             rc == YS_ERR_NONFINITE ? "non-finite torque" : ys_strerror(rc));
  return info->status = rc;
}
