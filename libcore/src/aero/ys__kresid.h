/* ys__kresid.h: one blade element's polar lookup, Prandtl factor, Ning's
 * momentum residual and loads, as inline functions of one lane. The
 * kernels (kernel_impl.h) call them inside loops over the lanes of a block,
 * which the compiler vectorises; the bracketing solver (bem.c) calls them
 * one element at a time. Both run the same operations, so an element gives
 * the same bits whichever of them solved it. */
#ifndef YS__KRESID_H
#define YS__KRESID_H

#include <math.h>

#include "ys__kernel.h"
#include "ys__kmath.h"
#include "ys__kmom.h"

#if defined(__GNUC__)
#define YS__INLINE static inline __attribute__((always_inline))
#else
#define YS__INLINE static inline
#endif

/* Table indices: 64-bit where the CPU converts doubles to 64-bit integers
 * in vectors (AVX-512DQ), so that every lane of a loop is 64 bits wide;
 * the values are the same either way. */
#if defined(__AVX512DQ__)
typedef int64_t ys__kidx;
#else
typedef int32_t ys__kidx;
#endif

/* Above this exponent exp(-x) < 4e-18: Prandtl's factor is 1. */
#define YS__PRANDTL_X_MAX 40.0
/* Buhl's (2005) high-induction branch above this loading (a = 0.4). */
#define YS__BUHL_K (2.0 / 3.0)

/* The polar lookup in two halves, so that a kernel can fetch the rows of a
 * whole block between them (ys__krows): ys__kp_index gives the angle the
 * row is evaluated at (wrapped and held to the table) and the index of its
 * four coefficients; ys__kp_finish evaluates them. */
YS__INLINE ys__kidx ys__kp_index(const ys__kpolar *p, double aoa, double *x_out)
{
  double x = aoa < -KM_PI ? aoa + 2.0 * KM_PI : (aoa >= KM_PI ? aoa - 2.0 * KM_PI : aoa);
  x = x < -KM_PI ? x + 2.0 * KM_PI : (x >= KM_PI ? x - 2.0 * KM_PI : x);
  x = !(x == x) || x < p->a0 ? p->a0 : x;
  x = x > p->a1 ? p->a1 : x;
  /* x in [a0, a1]: the bin is in [0, n_bins] (clamped once more against
   * rounding). */
  ys__kidx b = (ys__kidx)((x - p->a0) * p->inv_h);
  b = b > p->n_bins ? p->n_bins : b;
  /* restrict: the tables are read only, so a gather from them never
   * depends on a lane's store (the vectoriser must know). The bin's split
   * angle picks the row (at most one row starts inside a bin), then its
   * four coefficients sit in one cache line. */
  const double *restrict split = p->split;
  *x_out = x;
  return 8 * b + 4 * (ys__kidx)(split[b] <= x);
}

YS__INLINE void ys__kp_finish(double aoa, double x, double l0, double l1, double d0, double d1,
                              double *cl, double *cd)
{
  const double c_l = l0 + x * l1, c_d = d0 + x * d1;
  /* 0, or NaN for a NaN (or infinite) angle: arithmetic, not a select,
   * so that no lane's lookup becomes conditional. */
  const double poison = aoa - aoa;
  *cl = c_l + poison;
  *cd = c_d + poison;
}

/* C_L, C_D at aoa (rad, any value: wrapped to [-pi, pi), then held at the
 * table's ends). Angles within one period of that range (the kernels' are) wrap exactly
 * as aoa -+ 2 pi. A NaN angle gives NaN coefficients and reads row 0. */
YS__INLINE void ys__kp_eval(const ys__kpolar *p, double aoa, double *cl, double *cd)
{
  double x;
  const ys__kidx ci = ys__kp_index(p, aoa, &x);
  const double *restrict coef = p->coef;
  ys__kp_finish(aoa, x, coef[ci], coef[ci + 1], coef[ci + 2], coef[ci + 3], cl, cd);
}

/* Prandtl's factor (2/pi) acos(exp(-x)), x >= 0, with
 * acos(q) = atan2(sqrt((1 - q)(1 + q)), q). */
YS__INLINE double ys__kprandtl(double x)
{
  const double q = km_exp_neg(x > YS__PRANDTL_X_MAX ? 0.0 : -x);
  const double f = (2.0 / KM_PI) * km_atan2(sqrt((1.0 - q) * (1.0 + q)), q);
  return x > YS__PRANDTL_X_MAX ? 1.0 : f;
}

/* Whether a station's hub-loss factor can differ from 1: its exponent
 * f_hub / |sin phi| is at least f_hub, and above YS__PRANDTL_X_MAX the
 * factor is exactly 1. Decided once per station, so that the kernels skip
 * it where it cannot matter (every station but those next to the hub). */
YS__INLINE int ys__khub_on(const ys__kstation *st, int hub_loss)
{
  return hub_loss && st->f_hub > 0.0 && st->f_hub <= YS__PRANDTL_X_MAX;
}

/* ys__kresid_mx: the parts of Ning's (2014) residual R(phi) = c1 - (V_x/V_y) c2 that
 * depend on phi alone (and, for the skewed closures, on the element's
 * skew), with the momentum closure `mom` (ys_momentum_kind; km its element
 * constants, unused for the axial balance; umm the unified closure's table
 * (ys__kclosure_table), read by that closure only) in the windmill region phi > 0 and the propeller
 * brake below: c1 = sin(phi) / (1 - a)  (phi > 0),  sin(phi) (1 - k)  (phi < 0), c2 = cos(phi) (1 -
 * k'), k = sigma' c_n / (4 F sin^2 phi), k' = sigma' c_t / (4 F sin phi cos phi), a' = k' / (1 -
 * k'), hub_on from ys__khub_on(). The axial balance is written with five divisions (the costliest
 * vector operation): 1/(sin phi cos phi), sigma'/(4F), the induction's, 1/((1 - a)(1 - k')) and
 * Prandtl's; `mom` is a constant where the kernels call it, so each closure compiles to its own
 * code and the axial one is the same as without closures. Two more outputs, for a lane that takes a
 * small step (kernel_block.h): 1 / c1 = (1 - a) / sin phi in the windmill region, and 1 / (sin phi
 * cos phi). */
YS__INLINE void ys__kresid_mx(const ys__kstation *st, int drag, int tangential, int tip_loss,
                              int hub_on, int mom, const ys__kmom *km, const ys__umm_table *umm,
                              double phi, double *c1_out, double *c2_out, double *a_out,
                              double *ap_out, double *inv_c1_out, double *inv_sc_out)
{
  double sphi, cphi, cl, cd;
  km_sincos(phi, &sphi, &cphi);
  ys__kp_eval(st->pol, phi - st->psi, &cl, &cd);
  const double cn = drag ? cl * cphi + cd * sphi : cl * cphi;
  const double ct = drag ? cl * sphi - cd * cphi : cl * sphi;
  const double sc = sphi * cphi;
  const double inv_sc = 1.0 / (sc != 0.0 ? sc : 1e-300);
  const double inv_s = cphi * inv_sc, inv_c = sphi * inv_sc; /* 1/sin, 1/cos */
  const double inv_as = inv_s < 0.0 ? -inv_s : inv_s;
  double F = tip_loss ? ys__kprandtl(st->f_tip * inv_as) : 1.0;
  F = hub_on ? F * ys__kprandtl(st->f_hub * inv_as) : F;
  F = F > 1e-300 ? F : 1e-300;
  const double q = st->sigma / (4.0 * F);
  const double k = q * cn * inv_s * inv_s;
  double kp = tangential ? q * ct * inv_s * inv_c : 0.0;
  const int wind = phi > 0.0, brake = k > 1.0;
  double a;
  if (mom == YS_MOMENTUM_NORMAL) {
    /* a = num / den: axial momentum k/(1 + k) up to k = 2/3, then Buhl
     * (2005) as Ning (2014) Eq. (A.9) writes it, (g1 - sqrt(g2)) / g3, or
     * 1 - 1/(2 sqrt(g2)) where g3 vanishes; the propeller brake k/(k - 1)
     * above k = 1, else 0. */
    const double g1 = 2.0 * F * k - (10.0 / 9.0 - F);
    const double g2 = 2.0 * F * k - F * (4.0 / 3.0 - F);
    const double g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F);
    const double sg2 = sqrt(g2 > 0.0 ? g2 : 0.0);
    const int g3_zero = (g3 < 1e-6) & (g3 > -1e-6);
    const double b_num = g3_zero ? 2.0 * sg2 - 1.0 : g1 - sg2;
    const double b_den = g3_zero ? 2.0 * sg2 : g3;
    const int axial = k <= YS__BUHL_K;
    const double num = wind ? (axial ? k : b_num) : (brake ? k : 0.0);
    const double den = wind ? (axial ? 1.0 + k : b_den) : (brake ? k - 1.0 : 1.0);
    a = num / (den != 0.0 ? den : 1e-300);
  } else {
    const double aw = mom == YS_MOMENTUM_HECK      ? ys__kmom_heck(k, F, km)
                      : mom == YS_MOMENTUM_UNIFIED ? ys__kmom_unified(umm, k, km)
                                                   : ys__kmom_glauert(k, F, km);
    const double ab = brake ? k / (k - 1.0) : 0.0;
    a = wind ? aw : ab;
    if (mom == YS_MOMENTUM_GLAUERT) {
      /* the tangential balance with the same total disk velocity (AeroDyn):
       * k' / sqrt(1 + tan^2 gamma_z / (1 - a)^2), as k' (1 - a) /
       * sqrt((1 - a)^2 + tan^2 gamma_z) for a < 1 */
      const double om = 1.0 - a;
      const double sq = sqrt(om * om + km->gl_t2);
      const double kpg = kp * om / (sq != 0.0 ? sq : 1e-300);
      kp = (wind & (a < 1.0)) ? kpg : kp;
    }
  }
  const double one_a = 1.0 - a, one_kp = 1.0 - kp;
  const double d2 = one_a * one_kp;
  const double inv_d = 1.0 / (d2 != 0.0 ? d2 : 1e-300);
  *c1_out = wind ? sphi * one_kp * inv_d : sphi * (1.0 - k);
  *c2_out = cphi * one_kp;
  *a_out = a;
  *ap_out = kp * one_a * inv_d;
  *inv_c1_out = one_a * inv_s;
  *inv_sc_out = inv_sc;
}

/* ys__kresid_mx without its last two outputs. */
YS__INLINE void ys__kresid_m(const ys__kstation *st, int drag, int tangential, int tip_loss,
                             int hub_on, int mom, const ys__kmom *km, const ys__umm_table *umm,
                             double phi, double *c1_out, double *c2_out, double *a_out,
                             double *ap_out)
{
  double u1, u2;
  ys__kresid_mx(st, drag, tangential, tip_loss, hub_on, mom, km, umm, phi, c1_out, c2_out, a_out,
                ap_out, &u1, &u2);
}

/* The axial balance of ys__kresid_m. */
YS__INLINE void ys__kresid(const ys__kstation *st, int drag, int tangential, int tip_loss,
                           int hub_on, double phi, double *c1_out, double *c2_out, double *a_out,
                           double *ap_out)
{
  ys__kresid_m(st, drag, tangential, tip_loss, hub_on, YS_MOMENTUM_NORMAL, NULL, NULL, phi, c1_out,
               c2_out, a_out, ap_out);
}

/* The skew interval of a family (ys__kfamily) that holds s2 in [0, 1]: its
 * first node j in [0, YS__KSKEW_N - 1] and the position xi in [0, 1] in it. */
YS__INLINE ys__kidx ys__kskew_at(double s2, double *xi)
{
  const double x = (s2 > 0.0 ? (s2 < 1.0 ? s2 : 1.0) : 0.0) * YS__KSKEW_N;
  ys__kidx j = (ys__kidx)x;
  j = j > YS__KSKEW_N - 1 ? YS__KSKEW_N - 1 : j;
  *xi = x - (double)j;
  return j;
}

YS__INLINE double ys__ktan(double x)
{
  double s, c;
  km_sincos(x, &s, &c);
  return s / c;
}

/* AeroDyn's limits on the induction factors: a in [-1, 1.5], a' in [-1, 1].
 * They bound the loads near the poles of a' = k'/(1 - k') and a = k/(k - 1),
 * where a root of the residual can sit. */
#define YS__A_MIN  (-1.0)
#define YS__A_MAX  1.5
#define YS__AP_MIN (-1.0)
#define YS__AP_MAX 1.0
YS__INLINE double ys__kclamp(double x, double lo, double hi)
{
  x = x < lo ? lo : x;
  return x > hi ? hi : x;
}

/* Pitt and Peters' (1981) first-harmonic inflow as AeroDyn v15 applies it
 * (Skew_Mod = 1): a <- a [1 + (15 pi / 32) (r / R) tan(chi / 2) sin(psi)],
 * chi = (0.6 a + 1) chi_0, tan(chi/2) held at +-1 beyond +-90 deg. */
#define YS__PITT_PETERS_FACTOR (15.0 * KM_PI / 32.0)
YS__INLINE double ys__kpitt_peters(double a, double skew, double r_over_R, double sin_th)
{
  const double chi = (0.6 * a + 1.0) * skew;
  double s, c;
  km_sincos(0.5 * chi, &s, &c);
  const int big = chi > 0.5 * KM_PI || chi < -0.5 * KM_PI;
  const double th = big ? (chi > 0.0 ? 1.0 : -1.0) : s / (c != 0.0 ? c : 1.0);
  return a * (1.0 + YS__PITT_PETERS_FACTOR * r_over_R * th * sin_th);
}

/* The element's loads in two halves around the polar's row, so that a
 * kernel can fetch the rows of a block at once (ys__krows): W, the angle of
 * attack, the angle the row is read at and the row; then the loads from the
 * row's coefficients. */
YS__INLINE ys__kidx ys__kloads_row(const ys__kstation *st, double uax, double ut, double *w,
                                   double *aoa, double *xa)
{
  *w = sqrt(uax * uax + ut * ut);
  *aoa = km_atan2(uax, ut) - st->psi;
  return ys__kp_index(st->pol, *aoa, xa);
}

YS__INLINE void ys__kloads_rest(double uax, double ut, double w, double aoa, double xa, double l0,
                                double l1, double d0, double d1, double *t, double *x)
{
  double cl, cd;
  ys__kp_finish(aoa, xa, l0, l1, d0, d1, &cl, &cd);
  *t = w * (cl * uax - cd * ut);
  *x = w * (cl * ut + cd * uax);
}

/* The element's loads per unit of the station's load constant: with
 * U_ax, U_t the axial and tangential relative velocities, W^2 = U_ax^2 +
 * U_t^2 and phi = atan2(U_ax, U_t),
 *   t = W (C_L U_ax - C_D U_t)  (torque / r),   x = W (C_L U_t + C_D U_ax)
 * (W^2 [C_L sin phi - C_D cos phi] and W^2 [C_L cos phi + C_D sin phi]). */
YS__INLINE void ys__kloads_el(const ys__kstation *st, double uax, double ut, double *t, double *x)
{
  double w, aoa, xa;
  const ys__kidx ci = ys__kloads_row(st, uax, ut, &w, &aoa, &xa);
  const double *restrict coef = st->pol->coef;
  ys__kloads_rest(uax, ut, w, aoa, xa, coef[ci], coef[ci + 1], coef[ci + 2], coef[ci + 3], t, x);
}

#endif
