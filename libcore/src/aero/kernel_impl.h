/* kernel_impl.h: the block kernels, included by kernel_generic.c,
 * kernel_avx2.c and kernel_avx512.c, each of which defines YS__KSUFFIX and
 * is compiled for its instruction set. Each kernel works on blocks of
 * YS__LANES elements of one ring (one station, consecutive azimuths) as
 * loops over the lanes with no calls and no branches inside, which the
 * compiler turns into vector code; lanes never mix, so a lane's result does
 * not depend on the block it is in or on the vector width. */
#include <assert.h>
#include <math.h>

#include "yawsweep/status.h"
#include "ys__kresid.h"

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

/* The four coefficients of the rows ci[0 .. n - 1] (n a multiple of 8),
 * transposed into r0 .. r3: data movement only, the same values on every
 * path. With AVX-512, eight 32-byte loads and a transpose in registers
 * instead of four gathers. */
static inline void ys__krows(const double *restrict coef, const ys__kidx *ci, int n,
                             double *restrict r0, double *restrict r1, double *restrict r2,
                             double *restrict r3)
{
#if defined(__AVX512F__)
  const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int g = 0; g < n; g += 8) {
    const __m512d a0 = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(coef + ci[g])),
                                          _mm256_loadu_pd(coef + ci[g + 4]), 1);
    const __m512d a1 = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(coef + ci[g + 1])),
                                          _mm256_loadu_pd(coef + ci[g + 5]), 1);
    const __m512d a2 = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(coef + ci[g + 2])),
                                          _mm256_loadu_pd(coef + ci[g + 6]), 1);
    const __m512d a3 = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(coef + ci[g + 3])),
                                          _mm256_loadu_pd(coef + ci[g + 7]), 1);
    const __m512d t0 = _mm512_unpacklo_pd(a0, a1), t1 = _mm512_unpackhi_pd(a0, a1);
    const __m512d t2 = _mm512_unpacklo_pd(a2, a3), t3 = _mm512_unpackhi_pd(a2, a3);
    _mm512_storeu_pd(r0 + g, _mm512_permutex2var_pd(t0, lo, t2));
    _mm512_storeu_pd(r1 + g, _mm512_permutex2var_pd(t1, lo, t3));
    _mm512_storeu_pd(r2 + g, _mm512_permutex2var_pd(t0, hi, t2));
    _mm512_storeu_pd(r3 + g, _mm512_permutex2var_pd(t1, hi, t3));
  }
#elif defined(__AVX2__)
  for (int g = 0; g < n; g += 4) {
    const __m256d a0 = _mm256_loadu_pd(coef + ci[g]), a1 = _mm256_loadu_pd(coef + ci[g + 1]);
    const __m256d a2 = _mm256_loadu_pd(coef + ci[g + 2]), a3 = _mm256_loadu_pd(coef + ci[g + 3]);
    const __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);
    const __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
    _mm256_storeu_pd(r0 + g, _mm256_permute2f128_pd(t0, t2, 0x20));
    _mm256_storeu_pd(r1 + g, _mm256_permute2f128_pd(t1, t3, 0x20));
    _mm256_storeu_pd(r2 + g, _mm256_permute2f128_pd(t0, t2, 0x31));
    _mm256_storeu_pd(r3 + g, _mm256_permute2f128_pd(t1, t3, 0x31));
  }
#else
  for (int l = 0; l < n; l++) {
    r0[l] = coef[ci[l]];
    r1[l] = coef[ci[l] + 1];
    r2[l] = coef[ci[l] + 2];
    r3[l] = coef[ci[l] + 3];
  }
#endif
}

#define YS__KCAT2(a, b)    a##_##b
#define YS__KCAT(a, b)     YS__KCAT2(a, b)
#define KFN(name)          YS__KCAT(name, YS__KSUFFIX)
#define YS__KCAT4(a, b, c) a##_##b##_##c
#define YS__KCAT3(a, b, c) YS__KCAT4(a, b, c)
#define KBN(name, w)       YS__KCAT3(name, w, YS__KSUFFIX) /* a block function of width w */

/* Element solves: a root is accepted once the next step would move it by
 * less than the ring's tolerance (rad); the bracket never shrinks below
 * 1e-6 rad of the ends of Ning's momentum region. */
#define K_PHI_EPS  YS__KPHI_EPS
#define K_MAX_ITER 40
/* In-plane velocities below 1 mm/s have no momentum balance to speak of. */
#define K_V_ZERO 1e-3

/* Local copies of a station and its polar: their fields are loop
 * invariants the vectoriser sees. */
#define K_LOCAL_STATION(src)                                                                       \
  const ys__kpolar pol = *(src)->pol;                                                              \
  ys__kstation sto = *(src);                                                                       \
  sto.pol = &pol;                                                                                  \
  const ys__kstation *st = &sto

/* Blocks of 24 lanes (three AVX-512 registers, six AVX2 ones: independent
 * dependency chains that interleave, 11-14 % faster than blocks of 16 at
 * the default 24 azimuths), of 16, and of 8 for the rest of a ring. */
#define KW 16
#include "kernel_block.h"
#undef KW
#define KW 8
#include "kernel_block.h"
#undef KW
#define KW 24
#include "kernel_block.h"
#undef KW

/* Runs BODY24 over full blocks of 24, BODY16 over one of 16 if as many
 * remain, and BODY8 over the rest in blocks of 8 (the last padded): k0 and
 * nl name the block. A lane's result does not depend on the block. */
#define K_BLOCKS(n, BODY24, BODY16, BODY8)                                                         \
  do {                                                                                             \
    size_t k0 = 0;                                                                                 \
    for (; k0 + 24 <= (n); k0 += 24) {                                                             \
      const size_t nl = 24;                                                                        \
      BODY24;                                                                                      \
    }                                                                                              \
    for (; k0 + 16 <= (n); k0 += 16) {                                                             \
      const size_t nl = 16;                                                                        \
      BODY16;                                                                                      \
    }                                                                                              \
    for (; k0 < (n); k0 += 8) {                                                                    \
      const size_t nl = (n)-k0 < 8 ? (n)-k0 : 8;                                                   \
      BODY8;                                                                                       \
    }                                                                                              \
  } while (0)

/* Velocities whose products with each other neither overflow nor
 * underflow (magnitudes in [1e-100, 1e100], or V_y = 0), so that the
 * comparisons of V_y/V_x below by cross-multiplication are exact in sign. */
#define K_MODERATE(x, y)                                                                           \
  (((x) >= 1e-100) & ((x) <= 1e100) &                                                              \
   ((((y) >= 1e-100) & ((y) <= 1e100)) | (((y) <= -1e-100) & ((y) >= -1e100)) | ((y) == 0.0)))
/* Whether V_y/V_x of an element lies in the bounds' checked range (the
 * lesser end, c = cot u_hi, excluded). */
#define K_INSIDE(b, x, y)                                                                          \
  (((y) * (b)->ck_lo_x > (b)->ck_lo_y * (x)) & ((y) * (b)->ck_hi_x <= (b)->ck_hi_y * (x)))

/* The nodes an ensure of nodes lo .. hi builds: whole chunks, within 0 ..
 * top. */
static void KFN(built_range)(int64_t lo, int64_t hi, int64_t top, int64_t *b_lo, int64_t *b_hi)
{
  lo = lo < 0 ? 0 : lo;
  hi = hi > top ? top : hi;
  *b_lo = lo / YS__KCHUNK * YS__KCHUNK;
  const int64_t e = (hi / YS__KCHUNK + 1) * YS__KCHUNK - 1;
  *b_hi = e > top ? top : e;
}

/* The bounds of nodes b_lo .. b_hi built (and, for a family, the skew
 * intervals j_lo .. j_hi, whose skew nodes j and j + 1 are built over
 * them; -1 for a table): what the check admits is an element whose
 * interval m keeps the ensure's margin inside them (b_lo + 2 <= m <=
 * b_hi - 3), so that it reads nodes m and m + 1 inside them with a node to
 * spare and, had it missed, would have built nothing outside them (so that
 * what is built does not depend on which evaluation missed, to the last
 * rounding of m): u from (b_lo + 3) du to below (b_hi - 2) du, the
 * directions (sin u, cos u), K_INSIDE's strict end; every u from 0, or up to
 * pi, where the nodes reach the table's ends, whose elements' intervals are
 * clamped to them; and a skew whose interval lies in j_lo .. j_hi, a
 * millionth of a node inside. */
static void KFN(bounds_set)(ys__kbounds *bd, uint64_t id, double inv_du, int64_t top, int64_t b_lo,
                            int64_t b_hi, int32_t j_lo, int32_t j_hi)
{
  bd->tab_id = id;
  bd->b_lo = b_lo;
  bd->b_hi = b_hi;
  bd->j_lo = j_lo;
  bd->j_hi = j_hi;
  double sn = 0.0, cs = 1.0;
  if (b_lo > 0)
    km_sincos((double)(b_lo + 3) / inv_du, &sn, &cs);
  bd->ck_hi_x = sn;
  bd->ck_hi_y = cs;
  sn = 0.0;
  cs = -1.0;
  if (b_hi < top)
    km_sincos((double)(b_hi - 2) / inv_du, &sn, &cs);
  bd->ck_lo_x = sn;
  bd->ck_lo_y = cs;
  bd->ck_s2_lo = j_lo <= 0 ? -INFINITY : ((double)j_lo + 1e-6) / YS__KSKEW_N;
  bd->ck_s2_hi = j_hi >= YS__KSKEW_N - 1 ? INFINITY : ((double)j_hi + 1.0 - 1e-6) / YS__KSKEW_N;
}

/* Whether node m (of skew node j, for a family) is built. */
static int KFN(tab_built)(const void *o, int32_t j, int64_t m)
{
  (void)j;
  return ys__ktable_built(o, m);
}

static int KFN(fam_built)(const void *o, int32_t j, int64_t m)
{
  return ys__kfamily_built(o, j, m);
}

/* At most this many chunk marks are read to join two ranges. */
#define K_JOIN_MARKS 2048

/* After an ensure built nodes b_lo .. b_hi (skew intervals j_lo .. j_hi;
 * -1 for a table): the bounds become the smallest range holding those and
 * the ones known before, where every chunk of it is built (read from the
 * chunks' marks, `built`), else the new ones alone. Nothing is built for
 * the join, so what a case builds is what its evaluations read, whatever
 * it evaluated before: a later run of the same job cut or ordered
 * otherwise (a reference given instead of solved, say) finds every chunk
 * it reads in a host's cache that the first run filled. */
static void KFN(bounds_join)(ys__kbounds *bd, int known, uint64_t id, double inv_du, int64_t top,
                             int64_t b_lo, int64_t b_hi, int32_t j_lo, int32_t j_hi,
                             int (*built)(const void *, int32_t, int64_t), const void *obj)
{
  if (known) {
    const int64_t B_lo = b_lo < bd->b_lo ? b_lo : bd->b_lo,
                  B_hi = b_hi > bd->b_hi ? b_hi : bd->b_hi;
    const int32_t J_lo = j_lo < bd->j_lo ? j_lo : bd->j_lo,
                  J_hi = j_hi > bd->j_hi ? j_hi : bd->j_hi;
    /* the skew nodes of the intervals (one row for a table) */
    const int32_t r_lo = J_lo, r_hi = j_lo < 0 ? J_lo : J_hi + 1;
    const int64_t c_lo = B_lo / YS__KCHUNK, c_hi = B_hi / YS__KCHUNK;
    int all = (c_hi - c_lo + 1) * (int64_t)(r_hi - r_lo + 1) <= K_JOIN_MARKS;
    for (int32_t q = r_lo; all && q <= r_hi; q++)
      for (int64_t c = c_lo; all && c <= c_hi; c++) {
        const int64_t m = c * YS__KCHUNK;
        const int in_old =
            (j_lo < 0 || (q >= bd->j_lo && q <= bd->j_hi + 1)) && m >= bd->b_lo && m <= bd->b_hi;
        const int in_new = (j_lo < 0 || (q >= j_lo && q <= j_hi + 1)) && m >= b_lo && m <= b_hi;
        all = in_old || in_new || built(obj, q, m);
      }
    if (all) {
      b_lo = B_lo;
      b_hi = B_hi;
      j_lo = J_lo;
      j_hi = J_hi;
    }
  }
  KFN(bounds_set)(bd, id, inv_du, top, b_lo, b_hi, j_lo, j_hi);
}

/* Interval m of u = atan2(x, y) as phase one computes it. */
static inline int64_t KFN(interval)(const ys__ktable *tb, double x, double y)
{
  const ys__kidx m_top = 2 * (ys__kidx)tb->n - 1;
  const ys__kidx m = (ys__kidx)(km_atan2(x, y) * tb->inv_du);
  return (int64_t)(m < m_top ? m : m_top);
}

/* The table nodes the ring's elements will read, built before phase one
 * reads them. An element with V_x > 0 (finite) reads intervals m and m + 1
 * of u = atan2(V_x, V_y), which decreases with c = V_y/V_x; the others read
 * the node at u = pi/4, which the table builds first. With the ring's
 * bounds (those of this table), nothing is done while every element's c
 * lies, by exact comparisons, in the range already built; otherwise every
 * element's interval is computed as phase one will, the nodes from the
 * least to the greatest (a margin of two nodes below and three above) are
 * built, and the bounds become theirs, joined with the earlier ones where
 * every chunk between is built (bounds_join). So what
 * a case builds is what its evaluations read (the chunks that hold them),
 * whatever it evaluated before: a later run of the same job whose items
 * are cut or ordered otherwise (a reference given instead of solved, say)
 * reads nothing a host's cache lacks. */
static int KFN(ring_ensure)(const ys__kring *r, const ys__ktable *tb)
{
  ys__kbounds *bd = r->bounds;
  const int known = bd != NULL && bd->tab_id == tb->id;
  if (known) {
    int64_t in = 1;
    _Pragma("GCC unroll 1") for (size_t k = 0; k < r->nt; k++)
    {
      const double x = r->vx[k], y = r->vy[k];
      const double ay = y < 0.0 ? -y : y;
      const int64_t fin = (x > 0.0) & (x < 1e300) & (ay < 1e300);
      in &= (int64_t)(fin == 0) | ((int64_t)K_MODERATE(x, y) & (int64_t)K_INSIDE(bd, x, y));
    }
    if (in)
      return YS_OK;
  }
  /* the elements' intervals: of the moderate ones from those of least and
   * greatest c (the interval falls as c grows), of the others one by one */
  int64_t m_lo = INT64_MAX, m_hi = -1;
  double lx = NAN, ly = NAN, hx = NAN, hy = NAN;
  for (size_t k = 0; k < r->nt; k++) {
    const double x = r->vx[k], y = r->vy[k];
    if (!(x > 0.0 && x < 1e300 && y < 1e300 && y > -1e300))
      continue;
    if (!K_MODERATE(x, y)) {
      const int64_t m = KFN(interval)(tb, x, y);
      m_lo = m < m_lo ? m : m_lo;
      m_hi = m > m_hi ? m : m_hi;
      continue;
    }
    if (!(lx == lx) || y * lx < ly * x) {
      lx = x;
      ly = y;
    }
    if (!(hx == hx) || y * hx > hy * x) {
      hx = x;
      hy = y;
    }
  }
  if (lx == lx) {
    const int64_t a = KFN(interval)(tb, hx, hy), b = KFN(interval)(tb, lx, ly);
    m_lo = a < m_lo ? a : m_lo;
    m_hi = b > m_hi ? b : m_hi;
  }
  if (m_hi < 0)
    return YS_OK; /* no element in the table's range */
  const int rc = ys__ktable_ensure(r->tab, m_lo - 2, m_hi + 3);
  if (rc == YS_OK && bd) {
    const int64_t top = 2 * (int64_t)tb->n;
    int64_t b_lo, b_hi;
    KFN(built_range)(m_lo - 2, m_hi + 3, top, &b_lo, &b_hi);
    KFN(bounds_join)
    (bd, known, tb->id, tb->inv_du, top, b_lo, b_hi, -1, -1, KFN(tab_built), r->tab);
  }
  return rc;
}

/* A skewed closure's ring: the skew nodes and the nodes in u its elements
 * will read (as phase one computes them), built before phase one reads
 * them. With the ring's bounds (those of this family), nothing is done while
 * every element's skew and c = V_y/V_x lie in the ranges already built;
 * otherwise the ring's own ranges are built and joined to the bounds, as
 * ring_ensure does (what a case builds is what its evaluations read). */
static int KFN(ring_ensure_family)(const ys__kring *r)
{
  const ys__kfamily *fm = r->fam;
  ys__kbounds *bd = r->bounds;
  const int known = bd != NULL && bd->tab_id == fm->id;
  const ys__kidx m_top = 2 * (ys__kidx)fm->n - 1;
  if (known) {
    int64_t in = 1;
    _Pragma("GCC unroll 1") for (size_t k = 0; k < r->nt; k++)
    {
      const double x = r->vx[k], y = r->vy[k], s2 = r->s2[k];
      const double ay = y < 0.0 ? -y : y;
      const int64_t fin = (x > 0.0) & (x < 1e300) & (ay < 1e300);
      /* an element outside the tables (V_x <= 0 or not finite) still
       * reads its skew nodes at u = pi/4: its skew must be made too */
      const int64_t s_in = (int64_t)(s2 >= bd->ck_s2_lo) & (int64_t)(s2 <= bd->ck_s2_hi);
      in &= ((int64_t)(fin == 0) & s_in) |
            ((int64_t)K_MODERATE(x, y) & (int64_t)K_INSIDE(bd, x, y) & s_in);
    }
    if (in)
      return YS_OK;
  }
  int64_t m_lo = INT64_MAX, m_hi = -1;
  double lx = NAN, ly = NAN, hx = NAN, hy = NAN;
  double s_lo = INFINITY, s_hi = -INFINITY;
  for (size_t k = 0; k < r->nt; k++) {
    const double x = r->vx[k], y = r->vy[k], s2 = r->s2[k];
    /* every element reads its skew nodes (one outside the tables at
     * u = pi/4, built when a node is made) */
    s_lo = s2 < s_lo ? s2 : s_lo;
    s_hi = s2 > s_hi ? s2 : s_hi;
    if (!(x > 0.0 && x < 1e300 && y < 1e300 && y > -1e300))
      continue;
    if (!K_MODERATE(x, y)) {
      const ys__kidx m0 = (ys__kidx)(km_atan2(x, y) * fm->inv_du);
      const int64_t m = m0 < m_top ? m0 : m_top;
      m_lo = m < m_lo ? m : m_lo;
      m_hi = m > m_hi ? m : m_hi;
      continue;
    }
    if (!(lx == lx) || y * lx < ly * x) {
      lx = x;
      ly = y;
    }
    if (!(hx == hx) || y * hx > hy * x) {
      hx = x;
      hy = y;
    }
  }
  if (lx == lx) {
    const ys__kidx a0 = (ys__kidx)(km_atan2(hx, hy) * fm->inv_du),
                   b0 = (ys__kidx)(km_atan2(lx, ly) * fm->inv_du);
    const int64_t a = a0 < m_top ? a0 : m_top, b = b0 < m_top ? b0 : m_top;
    m_lo = a < m_lo ? a : m_lo;
    m_hi = b > m_hi ? b : m_hi;
  }
  if (!(s_lo <= s_hi))
    return YS_OK; /* no element with a skew (all NaN) */
  double xi;
  const ys__kidx j_lo = ys__kskew_at(s_lo, &xi), j_hi = ys__kskew_at(s_hi, &xi);
  /* with no element in the tables' range, only the skew nodes (and their
   * nodes at u = pi/4, which making a node builds) */
  const int64_t n2 = (int64_t)fm->n / 2;
  const int rc = m_hi < 0
                     ? ys__kfamily_ensure(fm, (int32_t)j_lo, (int32_t)j_hi + 1, n2, n2)
                     : ys__kfamily_ensure(fm, (int32_t)j_lo, (int32_t)j_hi + 1, m_lo - 2, m_hi + 3);
  if (m_hi < 0)
    return rc;
  if (rc == YS_OK && bd) {
    const int64_t top = 2 * (int64_t)fm->n;
    int64_t b_lo, b_hi;
    KFN(built_range)(m_lo - 2, m_hi + 3, top, &b_lo, &b_hi);
    KFN(bounds_join)
    (bd, known, fm->id, fm->inv_du, top, b_lo, b_hi, (int32_t)j_lo, (int32_t)j_hi, KFN(fam_built),
     fm);
  }
  return rc;
}

#ifndef NDEBUG
/* Debug builds: every node phase one will read (as it computes them) is
 * built, so that a node of an unbuilt chunk (zero, not NaN) never gives a
 * guess. */
static void KFN(ring_check_built)(const ys__kring *r, const ys__ktable *tb)
{
  const ys__kidx m_top = 2 * (ys__kidx)tb->n - 1;
  for (size_t k = 0; k < r->nt; k++) {
    const double vx = r->vx[k], vy = r->vy[k], avy = vy < 0.0 ? -vy : vy;
    const int fin = vx > 0.0 && vx < 1e300 && avy < 1e300;
    const ys__kidx m0 = (ys__kidx)(km_atan2(fin ? vx : 1.0, fin ? vy : 1.0) * tb->inv_du);
    const ys__kidx m = m0 < m_top ? m0 : m_top;
    assert(ys__ktable_built(r->tab, m) && ys__ktable_built(r->tab, m + 1));
    /* and a node each side of them (of the ensure's margin: 2 below, 3
     * above), so that a check admitting elements a node outside what was
     * built fails here */
    for (ys__kidx q = -1; fin && q <= 2; q++)
      assert(m + q < 0 || m + q > m_top + 1 || ys__ktable_built(r->tab, m + q));
  }
}

static void KFN(ring_check_family)(const ys__kring *r)
{
  const ys__kfamily *fm = r->fam;
  const ys__kidx m_top = 2 * (ys__kidx)fm->n - 1;
  for (size_t k = 0; k < r->nt; k++) {
    const double vx = r->vx[k], vy = r->vy[k], avy = vy < 0.0 ? -vy : vy;
    const int fin = vx > 0.0 && vx < 1e300 && avy < 1e300;
    if (!fin)
      continue;
    const ys__kidx m0 = (ys__kidx)(km_atan2(vx, vy) * fm->inv_du);
    const ys__kidx m = m0 < m_top ? m0 : m_top;
    double xi;
    const ys__kidx j0 = ys__kskew_at(r->s2[k], &xi);
    for (int q = 0; q < 2; q++)
      for (ys__kidx p = -1; p <= 2; p++) /* the interval, and a node each side */
        assert(m + p < 0 || m + p > m_top + 1 || ys__kfamily_built(fm, (int32_t)(j0 + q), m + p));
  }
}
#endif

/* The root of every element of a ring: in the momentum region (0, pi/2)
 * where V_y > 0 (or in the propeller brake (-pi/4, -eps) where the momentum
 * region holds none, as the bracketing solver decides), in the reversed-flow
 * region (pi/2, pi) where V_y < 0 (Ning's first bracket there). Phase one takes every element
 * through one iteration from its guess (most are done then); phase two gathers the rest and
 * iterates them to the tolerance. Elements without a guess in the region, or that do not converge
 * in K_MAX_ITER iterations, are left to the bracketing solver (todo = 1). */
static void KFN(ring_solve)(const ys__kring *r)
{
  const ys__kstation *st = r->st;
  const int drag = r->cfg->drag, tang = r->cfg->tangential, tip = r->cfg->tip_loss,
            hub = ys__khub_on(r->st, r->cfg->hub_loss), mom = r->cfg->momentum;
  const ys__ktable tab0 = r->tab ? *r->tab : (ys__ktable){0}, *tb = &tab0;
  size_t n_queue = 0;
  if (r->fam && !r->guess && KFN(ring_ensure_family)(r) != YS_OK) {
    /* a skew node's table could not be made: everything to the bracketing
     * solver */
    for (size_t k = 0; k < r->nt; k++) {
      r->todo[k] = 1;
      r->iters[k] = 0;
    }
    return;
  }
#ifndef NDEBUG
  if (r->fam && !r->guess)
    KFN(ring_check_family)(r);
#endif
  if (r->tab && !r->fam && !r->guess && r->tab->lazy && KFN(ring_ensure)(r, tb) != YS_OK) {
    /* a chunk of the table could not be had (out of memory): everything
     * to the bracketing solver */
    for (size_t k = 0; k < r->nt; k++) {
      r->todo[k] = 1;
      r->iters[k] = 0;
    }
    return;
  }
  if (r->tab && !r->fam && !r->guess && r->tab->lazy) {
#ifndef NDEBUG
    KFN(ring_check_built)(r, tb);
#endif
  }
  K_BLOCKS(r->nt, KBN(phase1, 24)(r, st, tb, drag, tang, tip, hub, mom, k0, nl, &n_queue),
           KBN(phase1, 16)(r, st, tb, drag, tang, tip, hub, mom, k0, nl, &n_queue),
           KBN(phase1, 8)(r, st, tb, drag, tang, tip, hub, mom, k0, nl, &n_queue));
  if (n_queue > 0)
    KBN(phase2, 8)(r, st, drag, tang, tip, hub, mom, n_queue);
}

static void KFN(ring_loads)(const ys__kloads *p)
{
  const ys__kstation *st = p->st;
  K_BLOCKS(p->nt, KBN(loads, 24)(p, st, k0, nl), KBN(loads, 16)(p, st, k0, nl),
           KBN(loads, 8)(p, st, k0, nl));
}

static void KFN(ring_frozen)(const ys__kfrozen *f)
{
  const ys__kstation *st = f->st;
  K_BLOCKS(f->nt, KBN(frozen, 24)(f, st, k0, nl), KBN(frozen, 16)(f, st, k0, nl),
           KBN(frozen, 8)(f, st, k0, nl));
}

static void KFN(parts)(const ys__kparts *p)
{
  const ys__kstation *st = p->st;
  const int hub = ys__khub_on(st, p->cfg->hub_loss);
  K_BLOCKS(p->n, KBN(parts, 24)(p, st, hub, k0, nl), KBN(parts, 16)(p, st, hub, k0, nl),
           KBN(parts, 8)(p, st, hub, k0, nl));
}

const ys__kernel_ops KFN(ys__kernel) = {YS__KNAME, KFN(ring_solve), KFN(ring_loads),
                                        KFN(ring_frozen), KFN(parts)};
