/* umm.c: the momentum balance of a yawed actuator disk for every closure of
 * the sector BEM (ys_momentum_disk), and the unified momentum model of Liew,
 * Heck and Howland, "Unified momentum model for rotor aerodynamics across
 * operating regimes", Nature Communications 15, 6805 (2024): its five
 * equations, its near-wake pressure, and the table through which the
 * elements read it. The equations are written out in docs/model.md, 5.2. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_spline2d.h>
#include <gsl/gsl_vector.h>

#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "ys__bem.h"
#include "ys__gsl.h"
#include "ys__kmom.h"
#include "ys__umm.h"

static const char *const NAMES[YS_MOMENTUM_COUNT] = {"normal", "glauert", "heck", "unified"};

const char *ys_momentum_name(int kind)
{
  return kind >= 0 && kind < YS_MOMENTUM_COUNT ? NAMES[kind] : NULL;
}

int ys_momentum_by_name(const char *name)
{
  for (int i = 0; name && i < YS_MOMENTUM_COUNT; i++)
    if (strcmp(name, NAMES[i]) == 0)
      return i;
  return -1;
}

/* ---- the near-wake pressure ---- */

/* p_NL as a natural bicubic spline through the table (GSL's interp2d), so
 * that the model's solution, and with it the elements' closure, is smooth in
 * the thrust and the skew: the reference implementation interpolates
 * bilinearly, whose kinks along the table's lines would become kinks of the
 * induction wherever an element's (C_T/2, x0) crosses one. Outside the
 * table: dP held at its ends, x0 held below the first node and continued past
 * the last as the power law p(x_n) (x_n / x0)^e that matches the spline's
 * value and slope there. */
/* No accelerators (NULL: a binary search), so that concurrent callers
 * share nothing that changes. */
static gsl_spline2d *pnl_spline;
static double pnl_end_p[YS__UMM_P_NDP], pnl_end_e[YS__UMM_P_NDP];
static int pnl_ok;
static pthread_once_t pnl_once = PTHREAD_ONCE_INIT;
#define pnl_acc_x NULL
#define pnl_acc_y NULL

static int pnl_build(void)
{
  static double za[YS__UMM_P_NDP * YS__UMM_P_NX];
  ys__gsl_handler_off();
  pnl_spline = gsl_spline2d_alloc(gsl_interp2d_bicubic, YS__UMM_P_NX, YS__UMM_P_NDP);
  if (pnl_spline == NULL)
    return YS_ERR_NOMEM;
  for (int i = 0; i < YS__UMM_P_NDP; i++)
    for (int j = 0; j < YS__UMM_P_NX; j++)
      (void)gsl_spline2d_set(pnl_spline, za, (size_t)j, (size_t)i, ys__umm_p[i][j]);
  if (gsl_spline2d_init(pnl_spline, ys__umm_p_x, ys__umm_p_dp, za, YS__UMM_P_NX, YS__UMM_P_NDP) !=
      GSL_SUCCESS)
    return YS_ERR_SOLVER;
  const double xn = ys__umm_p_x[YS__UMM_P_NX - 1];
  for (int i = 0; i < YS__UMM_P_NDP; i++) {
    const double dp = ys__umm_p_dp[i];
    double p = 0.0, dpdx = 0.0;
    if (gsl_spline2d_eval_e(pnl_spline, xn, dp, pnl_acc_x, pnl_acc_y, &p) != GSL_SUCCESS ||
        gsl_spline2d_eval_deriv_x_e(pnl_spline, xn, dp, pnl_acc_x, pnl_acc_y, &dpdx) != GSL_SUCCESS)
      return YS_ERR_SOLVER;
    pnl_end_p[i] = p;
    /* p (xn/x)^e has slope -e p / xn at xn; a row that is not negative and
     * falling toward zero there ends at zero */
    pnl_end_e[i] = p < 0.0 && dpdx > 0.0 ? -dpdx * xn / p : 0.0;
    if (!(p < 0.0))
      pnl_end_p[i] = 0.0;
  }
  return YS_OK;
}

static void pnl_once_build(void)
{
  pnl_ok = pnl_build() == YS_OK;
}

static int pnl_init(void)
{
  pthread_once(&pnl_once, pnl_once_build);
  return pnl_ok ? YS_OK : YS_ERR_SOLVER;
}

/* The power-law continuation past the last x node, row by row in dP
 * (linear between rows). */
static double pnl_tail(double dp, double x0)
{
  const double *d = ys__umm_p_dp, xn = ys__umm_p_x[YS__UMM_P_NX - 1];
  const int n = YS__UMM_P_NDP;
  const double h = (d[n - 1] - d[0]) / (n - 1);
  const double q = dp <= d[0] ? 0.0 : (dp >= d[n - 1] ? (double)(n - 1) : (dp - d[0]) / h);
  int i = (int)q;
  i = i > n - 2 ? n - 2 : i;
  const double w = q - (double)i;
  const double a = pnl_end_p[i] * pow(xn / x0, pnl_end_e[i]);
  const double b = pnl_end_p[i + 1] * pow(xn / x0, pnl_end_e[i + 1]);
  return a + w * (b - a);
}

double ys__umm_pnl(double dp, double x0)
{
  if (pnl_init() != YS_OK)
    return NAN;
  const double d0 = ys__umm_p_dp[0], d1 = ys__umm_p_dp[YS__UMM_P_NDP - 1];
  const double x_lo = ys__umm_p_x[0], x_hi = ys__umm_p_x[YS__UMM_P_NX - 1];
  dp = dp < d0 ? d0 : (dp > d1 ? d1 : dp);
  if (!(x0 >= x_lo))
    x0 = x_lo;
  if (x0 > x_hi)
    return pnl_tail(dp, x0);
  double p;
  if (gsl_spline2d_eval_e(pnl_spline, x0, dp, pnl_acc_x, pnl_acc_y, &p) != GSL_SUCCESS)
    return NAN;
  return p;
}

/* ---- the five equations ---- */

/* Residuals e = f(x) - x of the model's equations (Liew et al. 2024, eqs.
 * 1-5): the rotor-normal induction from the energy balance with the outlet
 * pressure, the streamwise and lateral outlet velocities from momentum, the
 * near-wake length from the mixing-layer growth, and the outlet pressure as
 * the linear actuator-strip pressure at x0 plus the nonlinear part. */
static int umm_residual(double ctp, double c, double s, const ys__umm_state *x, ys__umm_state *e)
{
  const double c2 = c * c, om = 1.0 - x->an;
  const double ct = ctp * om * om * c2;
  const double pg = ys__umm_pnl(0.5 * ct, x->x0);
  const double one_u = 1.0 - x->u4, pl_u = 1.0 + x->u4;
  if (!(pl_u > 0.0) || one_u == 0.0 || !(om * c / pl_u >= 0.0))
    return YS_ERR_SOLVER;
  e->x0 = c / (2.0 * YS__UMM_BETA) * pl_u / fabs(one_u) * sqrt(om * c / pl_u) - x->x0;
  const double ea = -x->dp / (0.5 * ctp * c2) + (1.0 - x->u4 * x->u4 - x->v4 * x->v4) / (ctp * c2);
  if (!(ea >= 0.0))
    return YS_ERR_SOLVER;
  e->an = 1.0 - sqrt(ea) - x->an;
  const double h = 0.5 * ctp * om * c2 - 1.0, eu = h * h - 4.0 * x->dp;
  if (!(eu >= 0.0))
    return YS_ERR_SOLVER;
  e->u4 = -0.25 * ctp * om * c2 + 0.5 + 0.5 * sqrt(eu) - x->u4;
  e->v4 = -0.25 * ctp * om * om * s * c2 - x->v4;
  e->dp = -ctp * om * om * c2 * atan(1.0 / (2.0 * x->x0)) / (2.0 * M_PI) + pg - x->dp;
  return YS_OK;
}

#define UMM_RELAX    0.25
#define UMM_TOL      1e-14
#define UMM_MAX_ITER 20000

int ys__umm_solve(double ctp, double c, double s, int start, ys__umm_state *x)
{
  if (!(ctp >= 0.0) || !isfinite(ctp))
    return YS_ERR_SOLVER;
  if (ctp == 0.0) {
    *x = (ys__umm_state){.an = 0.0, .u4 = 1.0, .v4 = 0.0, .x0 = INFINITY, .dp = 0.0};
    return YS_OK;
  }
  if (!start) {
    /* the limiting Heck solution (v4 << u4), Heck et al. 2023 eqs. 2.19-2.20 */
    const double q = ctp * c * c;
    x->an = q / (4.0 + q);
    x->u4 = (4.0 - q) / (4.0 + q);
    x->v4 = -4.0 * ctp * s * c * c / ((4.0 + q) * (4.0 + q));
    x->dp = 0.0;
    x->x0 = c / (2.0 * YS__UMM_BETA) * (1.0 + x->u4) / fabs(1.0 - x->u4) *
            sqrt((1.0 - x->an) * c / (1.0 + x->u4));
  }
  for (int it = 0; it < UMM_MAX_ITER; it++) {
    ys__umm_state e;
    if (umm_residual(ctp, c, s, x, &e) != YS_OK)
      return YS_ERR_SOLVER;
    const double big = fmax(fmax(fabs(e.an), fabs(e.u4)),
                            fmax(fmax(fabs(e.v4), fabs(e.dp)), fabs(e.x0) / fmax(1.0, x->x0)));
    x->an += (1.0 - UMM_RELAX) * e.an;
    x->u4 += (1.0 - UMM_RELAX) * e.u4;
    x->v4 += (1.0 - UMM_RELAX) * e.v4;
    x->x0 += (1.0 - UMM_RELAX) * e.x0;
    x->dp += (1.0 - UMM_RELAX) * e.dp;
    if (!isfinite(big))
      return YS_ERR_SOLVER;
    if (big <= UMM_TOL)
      return YS_OK;
  }
  return YS_ERR_SOLVER;
}

/* ---- the elements' table ---- */

/* The unified model's table (the only closure with one). */
static ys__umm_table ktab;
static int ktab_ok;
static pthread_once_t ktab_once = PTHREAD_ONCE_INIT;

/* Heck's induction at loading k (C_T' = 4 k) and skew s2, exactly as the
 * elements compute it. */
static double heck_a(double k, double s2)
{
  ys__kmom m;
  ys__kmom_prep(s2, &m);
  return 1.0 - ys__kmom_heck_b(k, &m);
}

/* The nodal derivatives, times the node spacing, of the cubic spline through
 * n_line lines of n >= 5 equally spaced values of v (line l's value q at
 * v[l * stride_l + q * stride_q]), into out at the same places: the slopes m
 * of the spline solve m[q-1] + 4 m[q] + m[q+1] = 3 (y[q+1] - y[q-1]) inside
 * (GSL's tridiagonal solver) with the end slopes clamped to fourth-order
 * one-sided differences, so that the spline is twice continuously
 * differentiable and as accurate at its ends as inside (a natural spline's
 * zero curvature at the ends would cost two orders there, where s2 = 0 is). */
static int spline_slopes(const double *v, double *out, size_t n_lines, size_t n, size_t stride_l,
                         size_t stride_q)
{
  const size_t ni = n - 2;
  gsl_vector *diag = gsl_vector_alloc(ni), *e = gsl_vector_alloc(ni - 1);
  gsl_vector *rhs = gsl_vector_alloc(ni), *m = gsl_vector_alloc(ni);
  double *y = malloc(n * sizeof(double));
  int rc = diag && e && rhs && m && y ? YS_OK : YS_ERR_NOMEM;
  for (size_t l = 0; l < n_lines && rc == YS_OK; l++) {
    for (size_t q = 0; q < n; q++)
      y[q] = v[l * stride_l + q * stride_q];
    const double m0 = (-25.0 * y[0] + 48.0 * y[1] - 36.0 * y[2] + 16.0 * y[3] - 3.0 * y[4]) / 12.0;
    const double mn =
        (25.0 * y[n - 1] - 48.0 * y[n - 2] + 36.0 * y[n - 3] - 16.0 * y[n - 4] + 3.0 * y[n - 5]) /
        12.0;
    gsl_vector_set_all(diag, 4.0);
    gsl_vector_set_all(e, 1.0);
    for (size_t q = 1; q + 1 < n; q++)
      gsl_vector_set(rhs, q - 1, 3.0 * (y[q + 1] - y[q - 1]));
    gsl_vector_set(rhs, 0, gsl_vector_get(rhs, 0) - m0);
    gsl_vector_set(rhs, ni - 1, gsl_vector_get(rhs, ni - 1) - mn);
    if (gsl_linalg_solve_symm_tridiag(diag, e, rhs, m) != GSL_SUCCESS) {
      rc = YS_ERR_SOLVER;
      break;
    }
    out[l * stride_l] = m0;
    out[l * stride_l + (n - 1) * stride_q] = mn;
    for (size_t q = 1; q + 1 < n; q++) {
      const double d = gsl_vector_get(m, q - 1);
      if (!isfinite(d)) {
        rc = YS_ERR_SOLVER;
        break;
      }
      out[l * stride_l + q * stride_q] = d;
    }
  }
  gsl_vector_free(diag);
  gsl_vector_free(e);
  gsl_vector_free(rhs);
  gsl_vector_free(m);
  free(y);
  return rc;
}

/* The tabulated part of the unified closure at loading k and skew s2 < 1
 * (of which s, c are the sine and cosine), the previous node's model state
 * in *x when have is set. */
static int node_value(double k, double s2, double s, double c, int have, ys__umm_state *x,
                      double *v)
{
  /* continuation along t: each node starts from the one before */
  if (ys__umm_solve(4.0 * k, c, s, have, x) != YS_OK && ys__umm_solve(4.0 * k, c, s, 0, x) != YS_OK)
    return YS_ERR_SOLVER;
  *v = x->an - heck_a(k, s2);
  return YS_OK;
}

static void ktab_build(void)
{
  ys__gsl_handler_off();
  const size_t nt = YS__UMM_NT + 1, ns = YS__UMM_NS + 1;
  double *d = malloc(nt * ns * sizeof(double)), *dd = malloc(nt * ns * sizeof(double));
  double *ds = malloc(nt * ns * sizeof(double)), *dts = malloc(nt * ns * sizeof(double));
  if (d == NULL || dd == NULL || ds == NULL || dts == NULL)
    goto fail;
  for (size_t j = 0; j < ns; j++) {
    const double s2 = (double)j / YS__UMM_NS;
    /* the disk's skew from s2; at s2 = 1 (edge-on) the disk has no
     * thrust: held at the row below */
    const double s2x = j + 1 < ns ? s2 : (double)(YS__UMM_NS - 1) / YS__UMM_NS;
    const double s = sqrt(s2x), c = sqrt(1.0 - s2x);
    ys__umm_state x;
    int have = 0;
    for (size_t i = 0; i < nt; i++) {
      const double t = YS__UMM_TMAX * (double)i / YS__UMM_NT;
      const double k = t / (1.0 - t);
      if (i == 0) {
        d[j * nt] = 0.0;
        continue;
      }
      if (node_value(k, s2x, s, c, have, &x, &d[j * nt + i]) != YS_OK)
        goto fail;
      have = 1;
    }
  }
  /* The table as a bicubic Hermite surface with the nodal derivatives of
   * clamped cubic splines: along t on every row (dt), along s2 at every t
   * node (ds), and along t of ds (dts), each times its spacing, so that it is
   * twice continuously differentiable along each axis (a root table's
   * slopes, taken by differences, see no kinks in it). */
  if (spline_slopes(d, dd, ns, nt, nt, 1) != YS_OK ||
      spline_slopes(d, ds, nt, ns, 1, nt) != YS_OK ||
      spline_slopes(ds, dts, ns, nt, nt, 1) != YS_OK)
    goto fail;
  ktab.inv_dt = YS__UMM_NT / YS__UMM_TMAX;
  ktab.d = d;
  ktab.dd = dd;
  ktab.ds = ds;
  ktab.dts = dts;
  ktab_ok = 1;
  return;
fail:
  free(d);
  free(dd);
  free(ds);
  free(dts);
}

const ys__umm_table *ys__kclosure_table(int mom)
{
  switch (mom) {
  case YS_MOMENTUM_UNIFIED: pthread_once(&ktab_once, ktab_build); return ktab_ok ? &ktab : NULL;
  default: return NULL;
  }
}

/* ---- one disk ---- */

int ys_momentum_disk(int kind, double ct_prime, double yaw, int exact, double *a, double *ct)
{
  if (kind < 0 || kind >= YS_MOMENTUM_COUNT || !(ct_prime >= 0.0) || !isfinite(ct_prime) ||
      !(fabs(yaw) < 0.5 * M_PI))
    return YS_ERR_INVAL;
  const double s = sin(yaw), c = cos(yaw);
  const double k = 0.25 * ct_prime;
  ys__kmom m;
  ys__kmom_prep(s * s, &m);
  double an;
  switch (kind) {
  case YS_MOMENTUM_NORMAL:
    /* the axial balance of the rotor-normal inflow: C_T' is the thrust on
     * the normal velocity, so a = k / (1 + k), then Buhl */
    if (k <= 2.0 / 3.0)
      an = k / (1.0 + k);
    else {
      const double g1 = 2.0 * k - 1.0 / 9.0, g2 = 2.0 * k - 1.0 / 3.0, g3 = 2.0 * k - 7.0 / 9.0;
      an = fabs(g3) < 1e-6 ? 1.0 - 1.0 / (2.0 * sqrt(g2)) : (g1 - sqrt(g2)) / g3;
    }
    break;
  case YS_MOMENTUM_GLAUERT:
    an = exact
             ? (k <= m.gl_kc ? ys__kmom_glauert_root(k, m.gl_t2) : ys__kmom_glauert_hi(k, 1.0, &m))
             : ys__kmom_glauert(k, 1.0, &m);
    break;
  case YS_MOMENTUM_HECK: an = ys__kmom_heck(k, 1.0, &m); break;
  default:
    if (exact) {
      ys__umm_state x;
      if (ys__umm_solve(ct_prime, c, fabs(s), 0, &x) != YS_OK)
        return YS_ERR_SOLVER;
      an = x.an;
    } else {
      const ys__umm_table *u = ys__umm_get();
      if (u == NULL)
        return YS_ERR_SOLVER;
      an = ys__kmom_unified(u, k, &m);
    }
    break;
  }
  *a = an;
  if (ct)
    *ct = ct_prime * (1.0 - an) * (1.0 - an) * c * c;
  return YS_OK;
}
