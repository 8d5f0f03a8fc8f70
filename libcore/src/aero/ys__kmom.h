/* ys__kmom.h: the momentum closures of a blade element (docs/model.md,
 * section 5.2) as inline functions of one lane, for the residual of
 * ys__kresid.h: given Ning's loading k = sigma' c_n / (4 F sin^2 phi) (so
 * that the element's thrust coefficient on its disk velocity is
 * C_T' = 4 k) and the element's skew, the rotor-normal induction a in the
 * windmill region. The constants that depend on the skew alone are made once
 * per element (ys__kmom_prep), outside the iterations. Every path (the
 * kernels, the bracketing solver, the tables) runs these same operations. */
#ifndef YS__KMOM_H
#define YS__KMOM_H

#include <math.h>
#include <stdint.h>

#include "yawsweep/rotor.h"
#include "ys__kmath.h"

#if defined(__GNUC__)
#define YS__KMOM_INLINE static inline __attribute__((always_inline))
#else
#define YS__KMOM_INLINE static inline
#endif

/* The start of every high-thrust branch: Buhl's a_c = 0.4. */
#define YS__KMOM_AC 0.4

/* A closure's tabulated part (umm.c) over t = k / (1 + k) (the axial
 * induction of that loading), YS__UMM_NT + 1 nodes over [0, YS__UMM_TMAX],
 * and s2 = sin^2 of the skew, YS__UMM_NS + 1 nodes over [0, 1], read as a
 * bicubic Hermite surface; row j (one s2) at j (YS__UMM_NT + 1):
 * a_unified - a_heck (the near-wake pressure's correction). */
#define YS__UMM_NT   512
#define YS__UMM_NS   64
#define YS__UMM_TMAX 0.99
typedef struct ys__umm_table {
  double inv_dt; /* YS__UMM_NT / YS__UMM_TMAX: nodes per unit of t */
  double *d;     /* the value */
  double *dd;    /* its slope in t times the t spacing */
  double *ds;    /* its slope in s2 times the s2 spacing */
  double *dts;   /* the slope in t of ds times the t spacing */
} ys__umm_table;

/* The table of closure `mom` (YS_MOMENTUM_UNIFIED: the only closure with
 * one), built on the first call (thread-safe); NULL for another closure, or
 * if that failed (out of memory, or the equations did not converge at a
 * node). */
const ys__umm_table *ys__kclosure_table(int mom);
#define ys__umm_get() ys__kclosure_table(YS_MOMENTUM_UNIFIED)

/* What an element's closure needs besides its loading. */
typedef struct ys__kmom {
  double s2, c2;                                     /* sin^2 and cos^2 of the element's skew */
  double hk_ct, hk_d;                                /* Heck at a_c: C_T and dC_T/da (per unit F) */
  double gl_t2, gl_kc, gl_ctc, gl_sc, gl_ct1, gl_s1; /* Glauert: tan^2, loading, C_T and slope at
                                                        a_c, C_T(1), sqrt(1 + tan^2) */
  int64_t um_row;                                    /* tables: the row at or below s2, j */
  double um_w0, um_w1, um_w2, um_w3; /* the Hermite weights in s2 of rows j, j + 1 */
} ys__kmom;

/* The element constants for skew s2 = sin^2(gamma_z) in [0, 1]. */
YS__KMOM_INLINE void ys__kmom_prep(double s2, ys__kmom *m)
{
  s2 = s2 < 0.0 ? 0.0 : (s2 > 1.0 ? 1.0 : s2);
  const double c2 = 1.0 - s2, oc = 1.0 - YS__KMOM_AC;
  m->s2 = s2;
  m->c2 = c2;
  /* Heck: C_T(a) = 4 a (1 - a) / D, D = 1 + (1 - a)^2 s2 / 4, and
   * dC_T/da = (64 - 128 a + 16 (1 - a)^2 s2) / (4 + (1 - a)^2 s2)^2. */
  const double e = oc * oc * s2;
  m->hk_ct = 4.0 * YS__KMOM_AC * oc / (1.0 + 0.25 * e);
  m->hk_d = (64.0 - 128.0 * YS__KMOM_AC + 16.0 * e) / ((4.0 + e) * (4.0 + e));
  /* Glauert with tan^2 gamma_z (held finite where V_x vanishes, which no
   * momentum solution reaches). */
  const double t2 = c2 > 1e-300 ? s2 / c2 : 1e300;
  const double sc = sqrt(oc * oc + t2);
  m->gl_t2 = t2;
  m->gl_s1 = sqrt(1.0 + t2);
  m->gl_kc = YS__KMOM_AC * sc / (oc * oc);
  m->gl_ctc = 4.0 * YS__KMOM_AC * sc;
  m->gl_sc = 4.0 * (1.0 - 3.0 * YS__KMOM_AC + 2.0 * YS__KMOM_AC * YS__KMOM_AC + t2) / sc;
  m->gl_ct1 = 2.0 + 2.113 * km_pow(t2, 0.7635);
  /* the tables: rows j and j + 1 around s2 and the cubic Hermite weights in
   * s2 of their values and s2-slopes */
  const double fs = s2 * YS__UMM_NS;
  int64_t j = (int64_t)fs;
  j = j > YS__UMM_NS - 1 ? YS__UMM_NS - 1 : j;
  const double x = fs - (double)j, ox = 1.0 - x;
  m->um_row = j;
  m->um_w0 = (1.0 + 2.0 * x) * ox * ox;
  m->um_w1 = x * ox * ox;
  m->um_w2 = x * x * (3.0 - 2.0 * x);
  m->um_w3 = x * x * (x - 1.0);
}

/* Heck's cubic as e y^3 + y - 1 = 0 with y = q b, e = p / q^3 <= 1/27 (the
 * largest over k >= 0 and every skew, at k cos^2 = 1/2 and s2 = 1): its root
 * as y = 1 - e Y(e), Y a near-minimax polynomial (scripts/gen-kmath.py, max
 * error 1.4e-15 in Y, so below 1e-16 in y). */
static const double KM_HECK[11] = {
    0x1.ffffffffffff3p-1,  -0x1.7ffffffffaffbp+1,  0x1.7ffffffab3708p+3,  -0x1.b7fffdcd2f3c1p+5,
    0x1.10ffc3d61cd5ep+8,  -0x1.64f872d52288ap+10, 0x1.e3e75837de3f5p+12, -0x1.4e10bcde72d81p+15,
    0x1.bfb9fd2aa6482p+17, -0x1.f9ef3c66efae1p+19, 0x1.506b9a61c76abp+21};

/* Heck's momentum balance as a cubic in b = 1 - a: with p = k c2 s2 / 4,
 * q = 1 + k c2, p b^3 + q b - 1 = 0 (from a = k c2 (1 - a)(1 + (1 - a)^2 s2 / 4),
 * Heck et al. 2023 eqs. 2.15 with C_T' = 4 k), one positive root for k >= 0,
 * b = y / q with y from the polynomial above (Estrin's scheme): one division.
 * For k < 0 (negative loading) the axial balance, b = 1/(1 + k). */
YS__KMOM_INLINE double ys__kmom_heck_b(double k, const ys__kmom *m)
{
  const int neg = k < 0.0;
  const double kc2 = neg ? k : k * m->c2;
  const double q = 1.0 + kc2;
  const double iq = 1.0 / (q != 0.0 ? q : 1e-300);
  const double e = neg ? 0.0 : 0.25 * kc2 * m->s2 * iq * iq * iq;
  const double *c = KM_HECK;
  const double e2 = e * e, e4 = e2 * e2, e8 = e4 * e4;
  const double q0 = (c[0] + c[1] * e) + (c[2] + c[3] * e) * e2;
  const double q1 = (c[4] + c[5] * e) + (c[6] + c[7] * e) * e2;
  const double q2 = (c[8] + c[9] * e) + c[10] * e2;
  const double Y = (q0 + q1 * e4) + q2 * e8;
  return (1.0 - e * Y) * iq;
}

/* Heck's closure: the cubic up to a_c, then (a > a_c) the quadratic
 * Q(a) = c0 + c1 a + c2 a^2 that matches F C_T and its slope at a_c and
 * reaches 2 at a = 1 (with no skew, Buhl's branch), solved from
 * 4 F k c2 (1 - a)^2 = Q(a) as 2 g / (b + sqrt(b^2 - 4 al g)). */
YS__KMOM_INLINE double ys__kmom_heck(double k, double F, const ys__kmom *m)
{
  const double ah = 1.0 - ys__kmom_heck_b(k, m);
  const double oc = 1.0 - YS__KMOM_AC;
  const double fc = F * m->hk_ct, fd = F * m->hk_d;
  const double cq = (2.0 - fc - oc * fd) * (1.0 / (oc * oc));
  const double C2 = cq, C1 = fd - 2.0 * cq * YS__KMOM_AC,
               C0 = fc - fd * YS__KMOM_AC + cq * YS__KMOM_AC * YS__KMOM_AC;
  const double A = 4.0 * F * k * m->c2;
  const double al = A - C2, be = 2.0 * A + C1, ga = A - C0;
  const double disc = be * be - 4.0 * al * ga;
  const double sq = sqrt(disc > 0.0 ? disc : 0.0);
  const double den = be + sq;
  const double ahi = 2.0 * ga / (den != 0.0 ? den : 1e-300);
  return ah > YS__KMOM_AC ? ahi : ah;
}

/* A closure's tabulated part at t = k/(1 + k) for the element's skew: the
 * bicubic Hermite surface of the table, held at the last node above
 * t = YS__UMM_TMAX. */
YS__KMOM_INLINE double ys__kmom_table(const ys__umm_table *restrict u, double t, const ys__kmom *m)
{
  double ft = t * u->inv_dt;
  ft = ft < (double)YS__UMM_NT ? ft : (double)YS__UMM_NT;
  int64_t i = (int64_t)ft;
  i = i < YS__UMM_NT - 1 ? i : YS__UMM_NT - 1;
  const double x = ft - (double)i, ox = 1.0 - x;
  const int64_t r0 = m->um_row * (YS__UMM_NT + 1) + i, r1 = r0 + (YS__UMM_NT + 1);
  const double *restrict d = u->d, *restrict dd = u->dd, *restrict ds = u->ds,
                         *restrict dts = u->dts;
  const double h00 = (1.0 + 2.0 * x) * ox * ox, h10 = x * ox * ox, h01 = x * x * (3.0 - 2.0 * x),
               h11 = x * x * (x - 1.0);
  const double v0 = h00 * d[r0] + h10 * dd[r0] + h01 * d[r0 + 1] + h11 * dd[r0 + 1];
  const double v1 = h00 * d[r1] + h10 * dd[r1] + h01 * d[r1 + 1] + h11 * dd[r1 + 1];
  const double s0 = h00 * ds[r0] + h10 * dts[r0] + h01 * ds[r0 + 1] + h11 * dts[r0 + 1];
  const double s1 = h00 * ds[r1] + h10 * dts[r1] + h01 * ds[r1 + 1] + h11 * dts[r1 + 1];
  return m->um_w0 * v0 + m->um_w1 * s0 + m->um_w2 * v1 + m->um_w3 * s1;
}

/* The unified model: Heck's cubic at every loading (its own high-thrust
 * behaviour, no empirical branch) plus the table's correction for the
 * near-wake pressure (at t = k/(1 + k) and s2). Negative loading: the axial
 * balance. */
YS__KMOM_INLINE double ys__kmom_unified(const ys__umm_table *restrict u, double k,
                                        const ys__kmom *m)
{
  const double ah = 1.0 - ys__kmom_heck_b(k, m);
  const double kk = k > 0.0 ? k : 0.0;
  const double delta = ys__kmom_table(u, kk / (1.0 + kk), m);
  return k > 0.0 ? ah + delta : ah;
}

/* Glauert's high-thrust continuation (AeroDyn's), for k > gl_kc: the
 * quadratic C_T(a) = c0 + c1 a + c2 a^2 matching the skewed-momentum
 * thrust's value and slope at a_c with C_T(1) = max(2 + 2.113 t2^0.7635,
 * ...), solved from 4 F k (1 - a)^2 = C_T(a); with no skew, Buhl's branch. */
YS__KMOM_INLINE double ys__kmom_glauert_hi(double kk, double F, const ys__kmom *m)
{
  const double oc = 1.0 - YS__KMOM_AC;
  const double ct_c = F * m->gl_ctc, s_c = F * m->gl_sc;
  const double ct_min = ct_c + s_c * oc + 0.001;
  const double ct_1 = m->gl_ct1 > ct_min ? m->gl_ct1 : ct_min;
  const double c2q = (ct_1 - ct_c - s_c * oc) * (1.0 / (oc * oc));
  const double c1q = s_c - 2.0 * c2q * YS__KMOM_AC;
  const double c0q = ct_c - c1q * YS__KMOM_AC - c2q * YS__KMOM_AC * YS__KMOM_AC;
  const double A = 4.0 * F * kk;
  const double al = A - c2q, be = 2.0 * A + c1q, ga = A - c0q;
  const double disc = be * be - 4.0 * al * ga;
  const double sq = sqrt(disc > 0.0 ? disc : 0.0);
  const double den = be + sq;
  return 2.0 * ga / (den != 0.0 ? den : 1e-300);
}

/* Glauert's skewed momentum with the element's tan^2 gamma_z: the root a of
 * g(a) = a S - k (1 - a)^2, S = sqrt((1 - a)^2 + t2), in [0, a_c] by four
 * Newton steps on the quartic P(a) = a^2 ((1 - a)^2 + t2) - k^2 (1 - a)^4
 * (the same roots for a >= 0, where P' > 0; one division a step and no
 * square root) from a = k / (k + sqrt(1 + t2)), the root without skew and
 * as k -> 0. Against a 300-bit root they leave up to 2.2e-16 (4 ulp, at s2
 * near 0.6 with k just below the branch; a fifth step would leave 5e-17 and
 * cost 2 % of the closure's time); over s2 = 0 .. 0.999 and loadings up to
 * the branch the result is within 3e-16 of ys__kmom_glauert_root's, itself
 * rounded (test_momentum.momentum_disk). Above a_c the continuation.
 * Negative loading: the axial balance. */
YS__KMOM_INLINE double ys__kmom_glauert(double k, double F, const ys__kmom *m)
{
  const double kk = k > 0.0 ? k : 0.0;
  /* the axial balance of a negative loading */
  const double ka = k / (1.0 + k != 0.0 ? 1.0 + k : 1e-300);
  const double t2 = m->gl_t2, k2 = kk * kk;
  double a = kk / (kk + m->gl_s1);
  for (int it = 0; it < 4; it++) {
    const double b = 1.0 - a, b2 = b * b, q = b2 + t2;
    const double P = a * a * q - k2 * b2 * b2;
    const double dP = 2.0 * a * q - 2.0 * a * a * b + 4.0 * k2 * b2 * b;
    a = a - P / (dP != 0.0 ? dP : 1e-300);
  }
  const double ahi = ys__kmom_glauert_hi(kk, F, m);
  return k < 0.0 ? ka : (kk > m->gl_kc ? ahi : a);
}

/* The root of Glauert's g(a) = a S - k (1 - a)^2 in [0, 1) for k >= 0 by
 * Newton's method kept inside the bracket [0, 1) (g(0) = -k <= 0 < g(1)),
 * to convergence: ys_momentum_disk's exact form, against which the
 * elements' four steps are checked. */
static inline double ys__kmom_glauert_root(double k, double t2)
{
  double lo = 0.0, hi = 1.0, a = k / (k + sqrt(1.0 + t2));
  for (int it = 0; it < 200; it++) {
    const double om = 1.0 - a, S = sqrt(om * om + t2);
    const double g = a * S - k * om * om;
    if (g == 0.0)
      return a;
    if (g < 0.0)
      lo = a;
    else
      hi = a;
    const double dg = S - a * om / S + 2.0 * k * om;
    double next = a - g / dg;
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    if (fabs(next - a) <= 2e-16 * (a > 1e-300 ? a : 1e-300) || hi - lo <= 4e-16)
      return next;
    a = next;
  }
  return a;
}

#endif
