/* induction.c: axial (and tangential) induction of the aligned rotor in
 * uniform inflow from classic blade-element momentum theory, used by the
 * "bem" induction model: a(r) is solved at the tip-speed ratio of interest and
 * then held fixed over azimuth and yaw (MODEL.md).
 *
 * Method: Ning, "A simple solution method for the blade element momentum
 * equations with guaranteed convergence", Wind Energy 17 (2014), the method of
 * CCBlade: one residual in the inflow angle phi per station, bracketed and
 * solved with Brent's method (GSL). Prandtl tip and hub loss, Buhl's (2005)
 * empirical high-induction correction, drag included in the induction. */
#include <float.h>
#include <math.h>
#include <pthread.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "ys__rotor.h"

/* Angle offset from the bracket ends; Ning (2014) uses 1e-6 rad. */
#define BEM_PHI_EPS 1e-6
/* Brent stopping rule on phi: relative and absolute, rad. */
#define BEM_PHI_RTOL (64.0 * DBL_EPSILON)
#define BEM_PHI_ATOL 1e-14
#define BEM_MAX_ITER 200

typedef struct bem_ctx {
  const ys_rotor *rt;
  const ys__station *s;
  double lambda_r; /* local speed ratio Omega r / U */
  double pitch;
  /* outputs of the last residual evaluation */
  double a, ap;
} bem_ctx;

/* Prandtl loss factor for a distance ratio `x` = B/2 (d / (r |sin phi|)). */
static double prandtl(double x)
{
  return 2.0 / M_PI * acos(exp(-x));
}

/* Ning (2014) Eq. (residual): R(phi) = sin(phi)/(1 - a) - cos(phi)/lambda_r
 * (1 + a'), with a and a' from the momentum balance at that phi. */
static double bem_residual(double phi, void *vctx)
{
  bem_ctx *c = vctx;
  const ys_rotor *rt = c->rt;
  const ys__station *s = c->s;
  const double B = rt->n_blades, r = s->r;
  const double sphi = sin(phi), cphi = cos(phi);
  double cl, cd;
  ys__station_coeffs(rt, s, phi - s->twist - c->pitch, &cl, &cd);
  const double cn = cl * cphi + cd * sphi;
  const double ct = cl * sphi - cd * cphi;
  const double sigma = B * s->chord / (2.0 * M_PI * r);
  const double asphi = fabs(sphi);
  double F = prandtl(B / 2.0 * (rt->r_tip - r) / (r * asphi));
  if (rt->r_hub > 0.0)
    F *= prandtl(B / 2.0 * (r - rt->r_hub) / (rt->r_hub * asphi));
  if (!(F > 1e-300))
    F = 1e-300;
  const double k = sigma * cn / (4.0 * F * sphi * sphi);
  const double kp = sigma * ct / (4.0 * F * sphi * cphi);
  double a;
  if (phi > 0.0) {
    if (k <= 2.0 / 3.0) {
      a = k / (1.0 + k);
    } else {
      /* Buhl (2005) correction, as written by Ning (2014) Eq. (A.9). */
      const double g1 = 2.0 * F * k - (10.0 / 9.0 - F);
      const double g2 = 2.0 * F * k - F * (4.0 / 3.0 - F);
      const double g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F);
      a = fabs(g3) < 1e-6 ? 1.0 - 1.0 / (2.0 * sqrt(g2)) : (g1 - sqrt(g2)) / g3;
    }
  } else {
    /* Propeller-brake region. */
    a = k > 1.0 ? k / (k - 1.0) : 0.0;
  }
  const double ap = kp / (1.0 - kp);
  c->a = a;
  c->ap = ap;
  /* 1/(1 + a') = 1 - kp. */
  if (phi > 0.0)
    return sphi / (1.0 - a) - cphi / c->lambda_r * (1.0 - kp);
  return sphi * (1.0 - k) - cphi / c->lambda_r * (1.0 - kp);
}

static int brent(gsl_root_fsolver *sv, bem_ctx *c, double lo, double hi, double *phi)
{
  gsl_function f = {bem_residual, c};
  int rc = YS_ERR_NO_ROOT;
  if (gsl_root_fsolver_set(sv, &f, lo, hi) != GSL_SUCCESS)
    goto out;
  for (int it = 0; it < BEM_MAX_ITER; it++) {
    if (gsl_root_fsolver_iterate(sv) != GSL_SUCCESS) {
      rc = YS_ERR_NONFINITE;
      goto out;
    }
    const double x_lo = gsl_root_fsolver_x_lower(sv), x_hi = gsl_root_fsolver_x_upper(sv);
    if (gsl_root_test_interval(x_lo, x_hi, BEM_PHI_ATOL, BEM_PHI_RTOL) == GSL_SUCCESS) {
      *phi = gsl_root_fsolver_root(sv);
      rc = YS_OK;
      goto out;
    }
  }
  rc = YS_ERR_MAXEVAL;
out:
  return rc;
}

/* GSL's default handler aborts the process; the library reports instead.
 * Brackets are checked before GSL sees them, but a non-finite residual inside
 * an iteration would still reach the handler. Turned off once per process:
 * saving and restoring it per call would race between worker threads. */
static pthread_once_t gsl_handler_once = PTHREAD_ONCE_INIT;
static void gsl_handler_off(void)
{
  (void)gsl_set_error_handler_off();
}

int ys_rotor_bem(const ys_rotor *rt, double tsr, double pitch, double *a, double *ap)
{
  if (!(tsr > 0.0) || !isfinite(tsr) || !isfinite(pitch))
    return YS_ERR_INVAL;
  pthread_once(&gsl_handler_once, gsl_handler_off);
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (sv == NULL)
    return YS_ERR_NOMEM;
  int rc = YS_OK;
  for (size_t j = 0; j < rt->n_radial; j++) {
    bem_ctx c = {.rt = rt, .s = &rt->st[j], .pitch = pitch};
    c.lambda_r = tsr * rt->st[j].r / rt->r_tip;
    const double eps = BEM_PHI_EPS;
    double phi = 0.0;
    /* Ning's bracketing: the momentum region first, then the propeller
     * brake, then the far side of pi/2. */
    if (bem_residual(eps, &c) * bem_residual(M_PI / 2, &c) < 0.0)
      rc = brent(sv, &c, eps, M_PI / 2, &phi);
    else if (bem_residual(-M_PI / 4, &c) * bem_residual(-eps, &c) < 0.0)
      rc = brent(sv, &c, -M_PI / 4, -eps, &phi);
    else if (bem_residual(M_PI / 2, &c) * bem_residual(M_PI - eps, &c) < 0.0)
      rc = brent(sv, &c, M_PI / 2, M_PI - eps, &phi);
    else
      rc = YS_ERR_NO_ROOT;
    if (rc != YS_OK)
      break;
    (void)bem_residual(phi, &c);
    if (!isfinite(c.a) || !isfinite(c.ap)) {
      rc = YS_ERR_NONFINITE;
      break;
    }
    a[j] = c.a;
    if (ap)
      ap[j] = c.ap;
  }
  gsl_root_fsolver_free(sv);
  return rc;
}
