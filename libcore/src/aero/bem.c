/* bem.c: blade-element momentum theory at one blade element, and the
 * axisymmetric solution of the aligned rotor in uniform inflow built on it
 * (the "bem" induction model, whose a(r) is then held over azimuth and yaw).
 *
 * Method: Ning, "A simple solution method for the blade element momentum
 * equations with guaranteed convergence", Wind Energy 17 (2014), the method of
 * CCBlade: one residual in the inflow angle phi per element, bracketed and
 * solved with Brent's method (GSL). Prandtl tip and hub loss, Buhl's (2005)
 * high-induction branch, drag in the induction, all switchable; the
 * momentum closures of a skewed element (ys__kmom.h) in place of the axial
 * balance. The equations are written out in docs/model.md. */
#include <float.h>
#include <math.h>

#include <gsl/gsl_errno.h>

#include "ys__bem.h"
#include "ys__gsl.h"
#include "ys__kresid.h"

/* Angle offset from the bracket ends; Ning (2014) uses 1e-6 rad. */
#define BEM_PHI_EPS 1e-6
/* Brent stopping rule on phi, rad: far below anything a table can show
 * (1e-13 rad moves the torque by about 1e-12 relative), above rounding. */
#define BEM_PHI_ATOL 1e-13
#define BEM_PHI_RTOL (16.0 * DBL_EPSILON)
#define BEM_MAX_ITER 100
/* Brent also stops when |R| at its estimate is below this. */
#define BEM_RESID_TOL 1e-14
/* AeroDyn's zero-velocity threshold (m/s) and induction limits
 * (BEMT_MaxInduction, BEMT_MinInduction). */
#define BEM_V_ZERO 1e-3
#define BEM_A_MIN  (-1.0)
#define BEM_A_MAX  1.5
#define BEM_AP_MIN (-1.0)
#define BEM_AP_MAX 1.0

int ys__bem_scratch_init(ys__bem_scratch *w)
{
  ys__gsl_handler_off();
  w->sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  return w->sv ? YS_OK : YS_ERR_NOMEM;
}

void ys__bem_scratch_free(ys__bem_scratch *w)
{
  if (w && w->sv) {
    gsl_root_fsolver_free(w->sv);
    w->sv = NULL;
  }
}

typedef struct resid_ctx {
  const ys_rotor *rt;
  const ys__station *s;
  const ys__bem_cfg *cfg;
  double vx_vy; /* V_x / V_y */
  int n_eval;
  /* GSL's Brent evaluates the bracket ends again after they were checked:
   * the last evaluations are remembered so that it costs nothing. */
  double memo_phi[2], memo_r[2];
  int memo_next;
  double last_r; /* the residual of the last point Brent asked for */
  /* the induction at the last point actually evaluated */
  double eval_phi, eval_a, eval_ap;
} resid_ctx;

/* The two parts of Ning's (2014) residual R(phi) = c1 - (V_x/V_y) c2, which
 * depend on phi only: in the windmill region (phi > 0)
 *   c1 = sin(phi) / (1 - a),  c2 = cos(phi) (1 - k'),
 * in the propeller brake region (phi < 0) c1 = sin(phi) (1 - k), with a and
 * a' at phi too. */
static void residual_parts(const ys_rotor *rt, const ys__station *s, const ys__bem_cfg *cfg,
                           double phi, double *c1, double *c2, double *a_out, double *ap_out)
{
  (void)rt;
  ys__kstation ks;
  ys__station_kernel(s, cfg->pitch, &ks);
  /* The kernels' residual, so that an element gives the same bits whether a
   * kernel or this solver found its root. */
  double a, ap;
  const int hub = ys__khub_on(&ks, cfg->hub_loss);
  switch (cfg->momentum) {
  case YS_MOMENTUM_GLAUERT:
    ys__kresid_m(&ks, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_GLAUERT, &cfg->km,
                 cfg->umm, phi, c1, c2, &a, &ap);
    break;
  case YS_MOMENTUM_HECK:
    ys__kresid_m(&ks, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_HECK, &cfg->km,
                 cfg->umm, phi, c1, c2, &a, &ap);
    break;
  case YS_MOMENTUM_UNIFIED:
    ys__kresid_m(&ks, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_UNIFIED, &cfg->km,
                 cfg->umm, phi, c1, c2, &a, &ap);
    break;
  default: ys__kresid(&ks, cfg->drag, cfg->tangential, cfg->tip_loss, hub, phi, c1, c2, &a, &ap);
  }
  if (a_out)
    *a_out = a;
  if (ap_out)
    *ap_out = ap;
}

static double residual_eval(resid_ctx *c, double phi, double *a_out, double *ap_out)
{
  double c1, c2;
  c->n_eval++;
  residual_parts(c->rt, c->s, c->cfg, phi, &c1, &c2, a_out, ap_out);
  return c1 - c->vx_vy * c2;
}

static void memo_put(resid_ctx *c, double phi, double r)
{
  c->memo_phi[c->memo_next] = phi;
  c->memo_r[c->memo_next] = r;
  c->memo_next ^= 1;
}

static double residual_gsl(double phi, void *v)
{
  resid_ctx *c = v;
  for (int i = 0; i < 2; i++)
    if (c->memo_phi[i] == phi)
      return c->last_r = c->memo_r[i];
  const double r = residual_eval(c, phi, &c->eval_a, &c->eval_ap);
  c->eval_phi = phi;
  memo_put(c, phi, r);
  return c->last_r = r;
}

/* Brent (GSL) on [lo, hi], whose ends' residuals are in the memo. Stops when
 * the bracket is below BEM_PHI_ATOL or the residual at Brent's estimate is
 * below BEM_RESID_TOL (|dR/dphi| is of order one, so that is a few 1e-14
 * rad), whichever comes first. */
static int brent(resid_ctx *c, gsl_root_fsolver *sv, double lo, double hi, double *phi)
{
  gsl_function f = {residual_gsl, c};
  if (gsl_root_fsolver_set(sv, &f, lo, hi) != GSL_SUCCESS)
    return YS_ERR_NO_ROOT;
  for (int it = 0; it < BEM_MAX_ITER; it++) {
    if (gsl_root_fsolver_iterate(sv) != GSL_SUCCESS)
      return YS_ERR_NONFINITE;
    const double x_lo = gsl_root_fsolver_x_lower(sv), x_hi = gsl_root_fsolver_x_upper(sv);
    if (fabs(c->last_r) <= BEM_RESID_TOL ||
        gsl_root_test_interval(x_lo, x_hi, BEM_PHI_ATOL, BEM_PHI_RTOL) == GSL_SUCCESS) {
      *phi = gsl_root_fsolver_root(sv);
      return YS_OK;
    }
  }
  return YS_ERR_MAXEVAL;
}

/* Residuals at both ends (memoised); 1 when they are finite with opposite
 * signs. */
static int brackets(resid_ctx *c, double lo, double hi)
{
  const double rlo = residual_gsl(lo, c), rhi = residual_gsl(hi, c);
  return isfinite(rlo) && isfinite(rhi) && ((rlo < 0.0) != (rhi < 0.0));
}

void ys__bem_ends_init(const ys_rotor *rt, const ys__station *s, const ys__bem_cfg *cfg,
                       ys__bem_ends *e)
{
  residual_parts(rt, s, cfg, BEM_PHI_EPS, &e->c1_lo, &e->c2_lo, NULL, NULL);
  residual_parts(rt, s, cfg, M_PI / 2, &e->c1_hi, &e->c2_hi, NULL, NULL);
}

int ys__bem_element(const ys_rotor *rt, const ys__station *s, const ys__bem_cfg *cfg,
                    const ys__bem_ends *ends, double vx, double vy, double phi_guess,
                    double half_width, ys__bem_scratch *w, ys__bem_sol *sol)
{
  resid_ctx c = {.rt = rt, .s = s, .cfg = cfg, .memo_phi = {NAN, NAN}, .eval_phi = NAN};
  sol->phi = km_atan2(vx, vy);
  sol->a = sol->ap = 0.0;
  sol->n_eval = 0;
  if (!(vx > 0.0) || !isfinite(vx) || !isfinite(vy))
    return YS_ERR_NO_ROOT;
  /* An element whose blade speed just cancels the cross-flow has no
   * momentum balance to speak of (a' has a pole there): it keeps its
   * undisturbed inflow, as AeroDyn does below 1 mm/s. */
  if (fabs(vy) <= BEM_V_ZERO)
    return YS_OK;
  c.vx_vy = vx / vy;
  const double eps = BEM_PHI_EPS;
  double phi = 0.0;
  int rc = YS_ERR_NO_ROOT;

  /* Reversed in-plane flow (V_y < 0: root sections at large yaw, where the
   * cross-flow outruns the blade) puts the inflow angle beyond pi/2: that
   * side first, then Ning's order. */
  if (vy < 0.0 && brackets(&c, M_PI / 2, M_PI - eps)) {
    rc = brent(&c, w->sv, M_PI / 2, M_PI - eps, &phi);
    if (rc == YS_OK)
      goto solved;
  }

  /* Ning's first bracket, the momentum region (0, pi/2]: its ends'
   * residuals are affine in V_x/V_y, so with `ends` they cost nothing. */
  double r_eps, r_half;
  if (ends) {
    r_eps = ends->c1_lo - c.vx_vy * ends->c2_lo;
    r_half = ends->c1_hi - c.vx_vy * ends->c2_hi;
  } else {
    r_eps = residual_eval(&c, eps, NULL, NULL);
    r_half = residual_eval(&c, M_PI / 2, NULL, NULL);
  }
  memo_put(&c, eps, r_eps);
  memo_put(&c, M_PI / 2, r_half);
  const int momentum = isfinite(r_eps) && isfinite(r_half) && ((r_eps < 0.0) != (r_half < 0.0));

  if (momentum) {
    /* A guess (the previous element of the caller's chain) narrows the
     * bracket: from the guess toward the root, which lies above it when
     * R(guess) < 0 (R rises through its root in this region), by half_width,
     * then once by four times that, inside the momentum region. The root is
     * the one Ning's bracket holds unless that bracket holds three or more
     * (then the one next to the guess). */
    if (isfinite(phi_guess) && phi_guess > eps && phi_guess < M_PI / 2 && half_width > 0.0) {
      const double r0 = residual_gsl(phi_guess, &c);
      const double dir = r0 < 0.0 ? 1.0 : -1.0;
      double near = phi_guess, r_near = r0;
      for (int widen = 0; widen < 2 && isfinite(r0) && rc != YS_OK; widen++) {
        double far = phi_guess + dir * half_width * (widen ? 4.0 : 1.0);
        if (far < eps)
          far = eps;
        if (far > M_PI / 2)
          far = M_PI / 2;
        const double r_far = residual_gsl(far, &c);
        if (!isfinite(r_far))
          break;
        if ((r_far < 0.0) != (r_near < 0.0)) {
          memo_put(&c, near, r_near); /* both ends in the memo for Brent */
          memo_put(&c, far, r_far);
          rc = brent(&c, w->sv, fmin(near, far), fmax(near, far), &phi);
        } else {
          near = far;
          r_near = r_far;
        }
        if (far == eps || far == M_PI / 2)
          break;
      }
    }
    if (rc != YS_OK) {
      /* The whole bracket, with the end residuals already decided on. */
      memo_put(&c, eps, r_eps);
      memo_put(&c, M_PI / 2, r_half);
      rc = brent(&c, w->sv, eps, M_PI / 2, &phi);
    }
  } else if (brackets(&c, -M_PI / 4, -eps)) {
    /* Then the propeller brake, then the far side of pi/2. */
    rc = brent(&c, w->sv, -M_PI / 4, -eps, &phi);
  } else if (vy > 0.0 && brackets(&c, M_PI / 2, M_PI - eps)) {
    rc = brent(&c, w->sv, M_PI / 2, M_PI - eps, &phi);
  }
solved:
  if (rc != YS_OK) {
    sol->n_eval = c.n_eval;
    return rc;
  }
  double a = c.eval_a, ap = c.eval_ap;
  if (!(phi == c.eval_phi))
    (void)residual_eval(&c, phi, &a, &ap);
  sol->n_eval = c.n_eval;
  if (!isfinite(a) || !isfinite(ap))
    return YS_ERR_NONFINITE;
  /* AeroDyn's limits on the induction factors: a in [-1, 1.5], a' in
   * [-1, 1]. They bound the loads near the poles of a' = k'/(1 - k') and
   * a = k/(k - 1), where a root of the residual can sit. */
  a = fmin(fmax(a, BEM_A_MIN), BEM_A_MAX);
  ap = fmin(fmax(ap, BEM_AP_MIN), BEM_AP_MAX);
  sol->phi = phi;
  sol->a = a;
  sol->ap = ap;
  return YS_OK;
}

void ys_bem_options_default(ys_bem_options *o)
{
  o->drag = 1;
  o->tip_loss = 1;
  o->hub_loss = 1;
  o->tangential = 1;
  o->momentum = YS_MOMENTUM_NORMAL;
}

int ys_rotor_bem(const ys_rotor *rt, double tsr, double pitch, const ys_bem_options *opt, double *a,
                 double *ap)
{
  return ys__rotor_bem_g(rt, NULL, tsr, pitch, opt, a, ap);
}

int ys__rotor_bem_g(const ys_rotor *rt, const ys__geom *g, double tsr, double pitch,
                    const ys_bem_options *opt, double *a, double *ap)
{
  if (!(tsr > 0.0) || !isfinite(tsr) || !isfinite(pitch))
    return YS_ERR_INVAL;
  ys_bem_options def;
  if (opt == NULL) {
    ys_bem_options_default(&def);
    opt = &def;
  }
  ys__bem_scratch w;
  if (ys__bem_scratch_init(&w) != YS_OK)
    return YS_ERR_NOMEM;
  /* The aligned rotor in uniform inflow: V_x = U, V_y = Omega r. */
  ys__bem_cfg cfg = {.pitch = pitch,
                     .drag = opt->drag,
                     .tip_loss = opt->tip_loss,
                     .hub_loss = opt->hub_loss,
                     .tangential = opt->tangential,
                     .momentum = opt->momentum};
  /* no skew: the closures' constants of s2 = 0 */
  ys__kmom_prep(0.0, &cfg.km);
  int rc = YS_OK;
  if (cfg.momentum == YS_MOMENTUM_UNIFIED && (cfg.umm = ys__kclosure_table(cfg.momentum)) == NULL)
    rc = YS_ERR_SOLVER;
  /* A curved blade on the full geometry: each element's own speeds, the
   * wind along its leaning normal and the rotation's part of it, V_x / U =
   * cos(kappa_e) - (Omega / U) y_a sin(kappa_e), and V_y / U = (Omega / U)
   * z_a (docs/model.md, "Rotor geometry"; the aligned rotor, the tilt
   * aside as for a straight blade). A straight coned blade's ratio is the
   * flat one's: it keeps the flat speeds and bits. */
  const ys__gstation *gst = g != NULL && g->on ? g->st : NULL;
  const double w_per_u = tsr / rt->r_tip;
  for (size_t j = 0; j < rt->n_radial && rc == YS_OK; j++) {
    ys__bem_sol sol;
    const double vx = gst ? gst[j].cos_k + w_per_u * gst[j].vxr : 1.0;
    const double vy = gst ? w_per_u * gst[j].za : tsr * rt->st[j].r / rt->r_tip;
    rc = ys__bem_element(rt, &rt->st[j], &cfg, NULL, vx, vy, NAN, 0.0, &w, &sol);
    if (rc != YS_OK)
      break;
    a[j] = sol.a;
    if (ap)
      ap[j] = sol.ap;
  }
  ys__bem_scratch_free(&w);
  return rc;
}
