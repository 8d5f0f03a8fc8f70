/* ktable.c: the sector BEM's solution tables (the root of the residual per
 * station over the inflow ratio, built lazily in chunks and shared by every
 * thread), the skew families of the momentum closures (one table per skew
 * node) and the pages they live in. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "ys__kcache.h"
#include "ys__kresid.h"

/* ---- the sector BEM's solution tables ---- */

/* The scan of the residual family: phi on a grid of this many intervals over
 * (0, pi/2]. */
#define KT_SCAN  1024
#define KT_EPS   1e-6
#define KT_SPEED 1e6
/* The step of the differences in the skew, 2^-20: s2 +- h exact at the nodes */
#define KT_SKEW_H (1.0 / 1048576.0)

static void parts(const ys__kstation *st, const ys__kcfg *cfg, const ys__kmom *km,
                  const ys__umm_table *umm, double phi, double *c1, double *c2)
{
  double a, ap;
  const int hub = ys__khub_on(st, cfg->hub_loss);
  switch (cfg->momentum) {
  case YS_MOMENTUM_GLAUERT:
    ys__kresid_m(st, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_GLAUERT, km, umm,
                 phi, c1, c2, &a, &ap);
    break;
  case YS_MOMENTUM_HECK:
    ys__kresid_m(st, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_HECK, km, umm, phi,
                 c1, c2, &a, &ap);
    break;
  case YS_MOMENTUM_UNIFIED:
    ys__kresid_m(st, cfg->drag, cfg->tangential, cfg->tip_loss, hub, YS_MOMENTUM_UNIFIED, km, umm,
                 phi, c1, c2, &a, &ap);
    break;
  default: ys__kresid(st, cfg->drag, cfg->tangential, cfg->tip_loss, hub, phi, c1, c2, &a, &ap);
  }
}

/* One region of a table, phi in (lo, hi), where R(phi; rho) = c2 (g - rho)
 * with g = c1/c2 and c2 of sign +1 (momentum) or -1 (reversed flow)
 * throughout, scanned once on a grid: a node gets a guess (the scan grid's
 * inverse) when g is increasing and finite on the whole grid of the region,
 * c2 keeps its sign, and rho lies between g's ends: then R has exactly one
 * sign change on the grid. For the momentum region (c2 > 0) the grid may go
 * on past the pole of a' (c2 crosses 0 near pi/2), where R > 0: only the
 * prefix where c2 > 0 holds the root, and rho must stay below g on the rest
 * of that prefix and above c1/c2 past it. */
typedef struct kt_region {
  int bad;        /* no node of the region gets a guess */
  int32_t i_mono; /* g increases on [0, i_mono) */
  double g_first, rho_max, rho_post;
  double gp[KT_SCAN + 1], g[KT_SCAN + 1];
} kt_region;

static void kt_scan(const ys__kernel_ops *k, const ys__kstation *st, const ys__kcfg *cfg,
                    const ys__kmom *km, const ys__umm_table *umm, double lo, double hi,
                    int momentum, kt_region *rg)
{
  double c1[KT_SCAN + 1], c2[KT_SCAN + 1];
  double *gp = rg->gp, *g = rg->g;
  for (int32_t i = 0; i <= KT_SCAN; i++)
    gp[i] = lo + (hi - lo) * (double)i / KT_SCAN;
  const ys__kparts pa = {
      .st = st, .cfg = cfg, .km = km, .umm = umm, .n = KT_SCAN + 1, .phi = gp, .c1 = c1, .c2 = c2};
  k->parts(&pa);
  for (int32_t i = 0; i <= KT_SCAN; i++)
    g[i] = c1[i] / c2[i];
  const double sgn = momentum ? 1.0 : -1.0;
  int32_t i_mono = 1;
  while (i_mono <= KT_SCAN && sgn * c2[i_mono] > 0.0 && sgn * c2[i_mono - 1] > 0.0 &&
         g[i_mono] > g[i_mono - 1] && isfinite(c1[i_mono]))
    i_mono++;
  double g_after = INFINITY, rho_post = -INFINITY;
  int bad = !(sgn * c2[0] > 0.0) || !isfinite(c1[0]) || (!momentum && i_mono <= KT_SCAN);
  for (int32_t i = i_mono; i <= KT_SCAN && !bad; i++) {
    if (!isfinite(c1[i]) || !isfinite(c2[i]))
      bad = 1;
    else if (c2[i] > 0.0)
      g_after = fmin(g_after, g[i]);
    else if (c2[i] < 0.0)
      rho_post = fmax(rho_post, g[i]);
    else if (!(c1[i] > 0.0))
      bad = 1;
  }
  rg->bad = bad;
  rg->i_mono = i_mono;
  rg->g_first = g[0];
  rg->rho_max = fmin(g[i_mono - 1], g_after);
  rg->rho_post = rho_post;
}

/* The guess of the node with V_x/V_y = rho and its slope d phi/d rho, or
 * NaN where the region holds no unique root for it. */
static void kt_guess(const kt_region *rg, double rho, double *guess, double *gd)
{
  *guess = *gd = NAN;
  if (rg->bad || !(rho > rg->g_first && rho < rg->rho_max && rho > rg->rho_post))
    return;
  const double *gp = rg->gp, *g = rg->g;
  const int32_t i_mono = rg->i_mono;
  /* the last cell of the increasing part that starts at or below rho */
  int32_t lo = 0, hi = i_mono - 1;
  while (lo < hi) {
    const int32_t mid = lo + (hi - lo + 1) / 2;
    if (g[mid] <= rho)
      lo = mid;
    else
      hi = mid - 1;
  }
  const int32_t cell = lo;
  if (cell + 1 >= i_mono)
    return;
  const double g0 = g[cell], g1 = g[cell + 1];
  const double h = gp[cell + 1] - gp[cell];
  double t = (rho - g0) / (g1 - g0), slope = (g1 - g0) / h;
  /* The cell's cubic Hermite with slopes from central differences of g on
   * the grid, inverted by Newton from the linear inverse: a guess good to
   * about h^4 where g is smooth (the kernel then needs two iterations).
   * Kept only when it stays in the cell and increasing. */
  if (cell >= 1 && cell + 2 < i_mono) {
    const double m0s = 0.5 * (g1 - g[cell - 1]), m1s = 0.5 * (g[cell + 2] - g0); /* times h */
    double tc = t, dc = 0.0;
    for (int it = 0; it < 8; it++) {
      const double om = 1.0 - tc;
      const double val = (1.0 + 2.0 * tc) * om * om * g0 + tc * om * om * m0s +
                         tc * tc * (3.0 - 2.0 * tc) * g1 + tc * tc * (tc - 1.0) * m1s;
      dc = 6.0 * tc * om * (g1 - g0) + om * (1.0 - 3.0 * tc) * m0s + tc * (3.0 * tc - 2.0) * m1s;
      if (!(dc > 0.0))
        break;
      const double dt = (val - rho) / dc;
      tc -= dt;
      if (fabs(dt) < 1e-13)
        break;
    }
    if (tc > 0.0 && tc < 1.0 && dc > 0.0) {
      t = tc;
      slope = dc / h;
    }
  }
  double gu = gp[cell] + t * h;
  if (!(gu > gp[cell] && gu < gp[cell + 1]))
    gu = 0.5 * (gp[cell] + gp[cell + 1]);
  *guess = gu;
  *gd = 1.0 / slope;
}

/* A chunk's nodes with the two neighbours on each side that their slopes
 * read. */
#define KT_SPAN (YS__KCHUNK + 4)

struct ys__ktable_lazy {
  const ys__kernel_ops *k; /* the kernel that builds the nodes (any gives the same bits) */
  ys__kstation st;
  ys__kcfg cfg;
  ys__kmom km;              /* the closure constants of cfg.s2 */
  const ys__umm_table *umm; /* the unified model's table */
  ys__kmom kms[KT_SPAN];    /* km for every node of a chunk's ring */
  /* a family's node table: the closure at s2 + h, s2 - h (or s2 + 2h at
   * s2 = 0, where the derivative in s2 is one-sided) */
  ys__kmom km_p, km_m;
  int one_sided;
  double fp0[KT_SPAN], fq0[KT_SPAN], fp1[KT_SPAN], fq1[KT_SPAN], fp2[KT_SPAN], fq2[KT_SPAN];
  /* the span's slopes, derivatives in s2 and whether each has them */
  double sd[KT_SPAN], sds[KT_SPAN];
  uint8_t sok[KT_SPAN];
  kt_region reg[3];     /* momentum, reversed flow, propeller brake */
  int momentum_scanned; /* reg[0] is scanned when the first chunk is built */
  int reversed_scanned; /* reg[1] is scanned when a chunk first needs it */
  int brake_scanned;    /* reg[2] likewise */
  pthread_mutex_t lock;
  _Atomic uint8_t *built; /* KT_CHUNKS */
  /* one chunk's work, under the lock */
  double vx[KT_SPAN], vy[KT_SPAN], guess[KT_SPAN], gd[KT_SPAN], phi[KT_SPAN], a[KT_SPAN],
      ap[KT_SPAN];
  int32_t todo[KT_SPAN], iters[KT_SPAN];
  uint8_t ok[KT_SPAN];
  ys__kring_state state[KT_SPAN];
  /* the host-shared store of built chunks (NULL: off) and this table's
   * index in its slot's file */
  ys__kcache *cache;
  size_t cache_table;
};

/* The nodes a .. b of a chunk and its stencil: their velocities and, in the
 * momentum or reversed-flow region, the roots' guesses (else NaN). Where
 * V_y > 0 and the momentum region holds no root because V_x/V_y lies at or
 * below g at its lower end (R(eps) >= 0: at high local speed ratios, e.g.
 * with Glauert's tangential balance, whose a' vanishes as a -> 1), Ning's
 * next bracket, the propeller brake (-pi/4, -eps), as the bracketing solver
 * takes it (the kernels check that order at each element). */
static void kt_nodes(const ys__ktable *t, ys__ktable_lazy *z, int32_t a, int32_t b)
{
  const int32_t n = t->n, n2 = 2 * n;
  for (int32_t m = a; m <= b; m++) {
    const size_t i = (size_t)(m - a);
    /* Node velocities: only V_x/V_y matters; the scale keeps V_y far above
     * the kernels' 1 mm/s floor even at the node next to u = pi/2. */
    km_sincos((double)m / t->inv_du, &z->vx[i], &z->vy[i]);
    z->vx[i] *= KT_SPEED;
    z->vy[i] *= KT_SPEED;
    z->guess[i] = z->gd[i] = NAN;
    /* the momentum region for u in (0, pi/2), the reversed-flow region for
     * u in (pi/2, pi) */
    const kt_region *rg = m >= 1 && m < n ? &z->reg[0] : (m > n && m < n2 ? &z->reg[1] : NULL);
    const double rho = z->vx[i] / z->vy[i];
    if (rg)
      kt_guess(rg, rho, &z->guess[i], &z->gd[i]);
    if (rg == &z->reg[0] && !z->reg[0].bad && rho <= z->reg[0].g_first) {
      if (!z->brake_scanned) {
        kt_scan(z->k, &z->st, &z->cfg, &z->km, z->umm, -0.25 * KM_PI, -KT_EPS, 1, &z->reg[2]);
        z->brake_scanned = 1;
      }
      kt_guess(&z->reg[2], rho, &z->guess[i], &z->gd[i]);
    }
  }
}

/* A family's node: the residual's parts at the roots with the closure
 * of the neighbouring skews, for the derivative in s2. */
static void kt_family_parts(ys__ktable_lazy *z, size_t nb)
{
  const ys__kernel_ops *k = z->k;
  ys__kparts pa = {.st = &z->st, .cfg = &z->cfg, .umm = z->umm, .n = nb, .phi = z->phi};
  pa.km = &z->km_p;
  pa.c1 = z->fp1;
  pa.c2 = z->fq1;
  k->parts(&pa);
  pa.km = &z->km_m;
  pa.c1 = z->fp2;
  pa.c2 = z->fq2;
  k->parts(&pa);
  if (z->one_sided) {
    pa.km = &z->km;
    pa.c1 = z->fp0;
    pa.c2 = z->fq0;
    k->parts(&pa);
  }
}

/* The nodes of chunk c: each node's root by the kernel itself from its
 * guess, to the last bits (those it leaves are NaN: no guess), then its
 * slope d phi/du times du: fourth-order differences where the four
 * neighbours have roots and agree with the second-order ones (no polar
 * kink nearby); else (1 + rho^2) / g'(phi) with g' from central differences
 * of g. Every value depends on the node and its neighbours only. */
static void kt_build_chunk(const ys__ktable *t, ys__ktable_lazy *z, int32_t c)
{
  const int32_t n = t->n, n2 = 2 * n;
  const int32_t c0 = c * YS__KCHUNK, c1 = c0 + YS__KCHUNK - 1 < n2 ? c0 + YS__KCHUNK - 1 : n2;
  const int32_t a = c0 - 2 > 0 ? c0 - 2 : 0, b = c1 + 2 < n2 ? c1 + 2 : n2;
  const size_t nb = (size_t)(b - a + 1);
  if (!z->momentum_scanned) {
    kt_scan(z->k, &z->st, &z->cfg, &z->km, z->umm, KT_EPS, 0.5 * KM_PI, 1, &z->reg[0]);
    z->momentum_scanned = 1;
  }
  if (b > n && !z->reversed_scanned) {
    /* reversed in-plane flow: the elements of few cases reach it */
    kt_scan(z->k, &z->st, &z->cfg, &z->km, z->umm, 0.5 * KM_PI + KT_EPS, KM_PI - KT_EPS, 0,
            &z->reg[1]);
    z->reversed_scanned = 1;
  }
  kt_nodes(t, z, a, b);
  const ys__kring ring = {.st = &z->st,
                          .tab = NULL,
                          .km = z->kms,
                          .umm = z->umm,
                          .guess = z->guess,
                          .guess_drho = z->gd,
                          .cfg = &z->cfg,
                          .tol = 1e-13,
                          .secant_only = 1,
                          .nt = nb,
                          .vx = z->vx,
                          .vy = z->vy,
                          .phi = z->phi,
                          .a = z->a,
                          .ap = z->ap,
                          .todo = z->todo,
                          .iters = z->iters,
                          .state = z->state};
  z->k->ring_solve(&ring);
  for (size_t i = 0; i < nb; i++)
    z->ok[i] = isfinite(z->guess[i]) && !z->todo[i] && isfinite(z->phi[i]);
  if (t->dphis)
    kt_family_parts(z, nb);
  /* Slopes: of the chunk's nodes, and for a family's node table also of
   * the two neighbours each side (with the differences of the closure's
   * parts, which their stencil reaches past the span), whose derivatives in
   * s2 the cross derivative of the chunk's nodes reads. */
  const int fam = t->dphis != NULL;
  const int32_t s0 = fam ? a : c0, s1 = fam ? b : c1;
  for (int32_t m = s0; m <= s1; m++) {
    const size_t i = (size_t)(m - a);
    int ok = z->ok[i];
    double d = NAN;
    const int inside = m >= c0 && m <= c1;
    if (ok && m >= 1 && m < n2) {
      const double *ph = z->phi;
      if (inside && m >= 2 && m <= n2 - 2 && z->ok[i - 1] && z->ok[i - 2] && z->ok[i + 1] &&
          z->ok[i + 2]) {
        const double d2 = 0.5 * (ph[i + 1] - ph[i - 1]);
        const double d4 = (8.0 * (ph[i + 1] - ph[i - 1]) - (ph[i + 2] - ph[i - 2])) / 12.0;
        if (fabs(d4 - d2) <= 1e-4 * fabs(d4))
          d = d4;
      }
      if (isnan(d)) {
        const double rho = z->vx[i] / z->vy[i], hh = 1e-6;
        double a1, b1, a2, b2;
        parts(&z->st, &z->cfg, &z->km, z->umm, ph[i] + hh, &a1, &b1);
        parts(&z->st, &z->cfg, &z->km, z->umm, ph[i] - hh, &a2, &b2);
        const double dg = (a1 / b1 - a2 / b2) / (2.0 * hh);
        if (!(dg > 0.0) || !isfinite(dg))
          ok = 0;
        else
          d = (1.0 + rho * rho) / dg / t->inv_du;
      }
    } else {
      ok = 0;
    }
    double ds = NAN;
    if (ok && fam) {
      /* The root's derivative in the skew at fixed V_x/V_y (a family's
       * node): d phi/d s2 = -(dg/ds2) / (dg/dphi), g = c1/c2, with
       * dg/dphi = (1 + rho^2) / (d phi/du) and dg/ds2 by differences of
       * the closure at fixed phi (central; second-order one-sided at
       * s2 = 0, from the parts above), times the skew spacing. */
      const double rho = z->vx[i] / z->vy[i];
      const double g1 = z->fp1[i] / z->fq1[i], g2 = z->fp2[i] / z->fq2[i];
      const double dgs = z->one_sided
                             ? (-3.0 * (z->fp0[i] / z->fq0[i]) + 4.0 * g1 - g2) / (2.0 * KT_SKEW_H)
                             : (g1 - g2) / (2.0 * KT_SKEW_H);
      const double dgp = (1.0 + rho * rho) / (d * t->inv_du);
      ds = -dgs / dgp / YS__KSKEW_N;
      if (!isfinite(ds))
        ok = 0;
    }
    z->sok[i] = (uint8_t)ok;
    z->sd[i] = d;
    z->sds[i] = ds;
  }
  for (int32_t m = c0; m <= c1; m++) {
    const size_t i = (size_t)(m - a);
    const int ok = z->sok[i];
    /* The kernels read a node without a unique root as NaN. */
    t->ok[m] = (uint8_t)ok;
    t->phi[m] = ok ? z->phi[i] : NAN;
    t->dphi[m] = ok ? z->sd[i] : NAN;
    if (fam) {
      /* d^2 phi / (du ds2) times both spacings, by central differences of
       * the neighbours' derivatives in s2 (0 at an end or next to a node
       * without a root: the guess is then a little less good, never wrong) */
      const int both = m > a && m < b && z->sok[i - 1] && z->sok[i + 1];
      t->dphis[m] = ok ? z->sds[i] : NAN;
      t->dsu[m] = ok ? (both ? 0.5 * (z->sds[i + 1] - z->sds[i - 1]) : 0.0) : NAN;
    }
  }
}

/* Chunk c's nodes, under the table's lock. With the host's cache, the
 * table's arrays are the cache file's mapping: the chunk is there when
 * another process (or an earlier run) wrote it and it passes its check;
 * else it is built in place and marked there (the same bits either way).
 * While another process of the host builds it (its claim), nothing is done
 * unless `wait`: then its claim is waited for, for a while, and the chunk
 * built here if it is still not there.
 * @retval 1 the chunk is filled, 0 left for later, -1 out of memory */
static int kt_fill_chunk(const ys__ktable *t, ys__ktable_lazy *z, int32_t c, int32_t top, int wait)
{
  if (z->cache == NULL) {
    kt_build_chunk(t, z, c);
    ys__kcache_count_built();
    return 1;
  }
  const int32_t c0 = c * YS__KCHUNK;
  const int32_t cnt = c0 + YS__KCHUNK - 1 < top ? YS__KCHUNK : top + 1 - c0;
  const size_t tb = z->cache_table;
  int got = ys__kcache_check(z->cache, tb, c, c0, cnt);
  if (got == 1)
    return 1;
  /* Not there, or failing its check: take the claim (waiting when another
   * process holds it, in the second pass) and look again. */
  uint64_t token = 0;
  const int claim = got < 0 ? -1 : ys__kcache_claim(z->cache, tb, c, wait, &token);
  if (claim == 0)
    return 0;
  if (claim >= 1) {
    got = ys__kcache_check(z->cache, tb, c, c0, cnt);
    if (got == 1) {
      if (claim == 1)
        ys__kcache_release(z->cache, tb, c, token);
      return 1;
    }
  }
  if (got < 0)
    ys__kcache_count_rejected(); /* damaged: built again over it */
  const int shared = ys__kcache_prepare(z->cache, tb, c, c0, cnt);
  if (shared >= 0) {
    kt_build_chunk(t, z, c);
    ys__kcache_count_built();
    ys__kcache_built(z->cache, tb, c, c0, cnt, shared);
  }
  if (claim == 1)
    ys__kcache_release(z->cache, tb, c, token);
  return shared >= 0 ? 1 : -1;
}

int ys__ktable_ensure(const ys__ktable *t, int64_t m_lo, int64_t m_hi)
{
  ys__ktable_lazy *z = t->lazy;
  if (z == NULL)
    return YS_OK;
  const int64_t top = 2 * (int64_t)t->n;
  m_lo = m_lo < 0 ? 0 : m_lo;
  m_hi = m_hi > top ? top : m_hi;
  /* The pages of the chunks to build, mapped in one call per array first:
   * on a virtual machine a page mapped by a write's fault can cost ten
   * times as much. */
  int64_t first = -1, last = -1;
  for (int64_t c = m_lo / YS__KCHUNK; c <= m_hi / YS__KCHUNK && m_lo <= m_hi; c++)
    if (!atomic_load_explicit(&z->built[c], memory_order_acquire)) {
      first = first < 0 ? c : first;
      last = c;
    }
  if (first < 0)
    return YS_OK;
  if (z->cache != NULL) {
    ys__kcache_prepare_range(z->cache, z->cache_table, (int32_t)first, (int32_t)last);
  } else {
    const int64_t n0 = first * YS__KCHUNK;
    int64_t n1 = (last + 1) * YS__KCHUNK;
    n1 = n1 > top + 1 ? top + 1 : n1;
    const size_t cnt = (size_t)(n1 - n0);
    ys__kpages_populate(t->phi + n0, cnt * sizeof(double));
    ys__kpages_populate(t->dphi + n0, cnt * sizeof(double));
    if (t->dphis) {
      ys__kpages_populate(t->dphis + n0, cnt * sizeof(double));
      ys__kpages_populate(t->dsu + n0, cnt * sizeof(double));
    }
    ys__kpages_populate(t->ok + n0, cnt);
  }
  /* Twice over the chunks: first those no other process of the host is
   * building (those are left for the second pass, by when they are
   * usually in the store), then the rest, waiting a little for their
   * builders. */
  int rc = YS_OK;
  for (int pass = 0; pass < 2; pass++)
    for (int64_t c = first; c <= last; c++) {
      if (atomic_load_explicit(&z->built[c], memory_order_acquire))
        continue;
      pthread_mutex_lock(&z->lock);
      if (!atomic_load_explicit(&z->built[c], memory_order_relaxed)) {
        const int f = kt_fill_chunk(t, z, (int32_t)c, (int32_t)top, pass);
        if (f == 1)
          atomic_store_explicit(&z->built[c], 1, memory_order_release);
        else if (f < 0)
          rc = YS_ERR_NOMEM;
      }
      pthread_mutex_unlock(&z->lock);
    }
  return rc;
}

/* The storage of one table, ys__ktable_bytes() in all: the build state,
 * then phi, dphi, the chunks' flags and ok, each 64-byte aligned. */
#define KT_ROUND(x) (((x) + 63) & ~(size_t)63)
#define KT_NN       ((size_t)2 * YS__KTABLE_N + 1)
#define KT_CHUNKS   ((KT_NN + YS__KCHUNK - 1) / YS__KCHUNK)
#define KT_AT_PHI   KT_ROUND(sizeof(ys__ktable_lazy))
#define KT_AT_DPHI  (KT_AT_PHI + KT_ROUND(KT_NN * sizeof(double)))
#define KT_AT_BUILT (KT_AT_DPHI + KT_ROUND(KT_NN * sizeof(double)))
#define KT_AT_OK    (KT_AT_BUILT + KT_ROUND(KT_CHUNKS * sizeof(_Atomic uint8_t)))
#define KT_BYTES    (KT_AT_OK + KT_ROUND(KT_NN))

size_t ys__ktable_bytes(void)
{
  return KT_BYTES;
}

/* A table in mem (ys__ktable_bytes(), zeroed), its nodes in phi, dphi, ok
 * (2n + 1 each, zeroed) or, when phi is NULL, in mem too. */
static int kt_build_at(ys__ktable *t, const ys__kernel_ops *k, const ys__kstation *st,
                       const ys__kcfg *cfg, void *mem, double *phi, double *dphi, double *dphis,
                       double *dsu, uint8_t *ok, _Atomic uint8_t *marks, ys__kcache *cache,
                       size_t cache_table)
{
  memset(t, 0, sizeof(*t));
  const int32_t n = YS__KTABLE_N;
  unsigned char *b = mem;
  ys__ktable_lazy *z = mem;
  /* the build state up to the reversed-flow region, which few tables need */
  ys__kpages_populate(z, offsetof(ys__ktable_lazy, reg) + sizeof(kt_region));
  if (pthread_mutex_init(&z->lock, NULL) != 0)
    return YS_ERR_NOMEM;
  t->n = n;
  t->inv_du = (double)n / (0.5 * KM_PI);
  t->phi = phi ? phi : (double *)(void *)(b + KT_AT_PHI);
  t->dphi = phi ? dphi : (double *)(void *)(b + KT_AT_DPHI);
  /* Zeroed: ok is 0 and phi, dphi are 0 at the nodes of a chunk not built
   * yet, which no kernel reads (they build the nodes their elements read
   * first, ys__ktable_ensure). Not filled with NaN: writing all of a
   * table's pages would cost more than building the nodes a job needs. */
  t->ok = phi ? ok : b + KT_AT_OK;
  t->dphis = phi ? dphis : NULL;
  t->dsu = phi ? dsu : NULL;
  z->built = marks ? marks : (_Atomic uint8_t *)(void *)(b + KT_AT_BUILT);
  for (size_t c = 0; c < KT_CHUNKS; c++)
    atomic_init(&z->built[c], 0);
  static _Atomic uint64_t next_id = 1;
  t->id = atomic_fetch_add_explicit(&next_id, 1, memory_order_relaxed);
  z->k = k;
  z->st = *st;
  z->cfg = *cfg;
  ys__kmom_prep(cfg->s2, &z->km);
  for (size_t i = 0; i < KT_SPAN; i++)
    z->kms[i] = z->km;
  z->one_sided = cfg->s2 < KT_SKEW_H;
  ys__kmom_prep(cfg->s2 + KT_SKEW_H, &z->km_p);
  ys__kmom_prep(z->one_sided ? cfg->s2 + 2.0 * KT_SKEW_H : cfg->s2 - KT_SKEW_H, &z->km_m);
  if (cfg->momentum == YS_MOMENTUM_UNIFIED &&
      (z->umm = ys__kclosure_table(cfg->momentum)) == NULL) {
    pthread_mutex_destroy(&z->lock);
    return YS_ERR_SOLVER;
  }
  z->cache = cache;
  z->cache_table = cache_table;
  t->lazy = z;
  /* The nodes at u = pi/4 now: elements with a non-finite or non-positive
   * V_x read them (without using them). The rest when elements need them. */
  const int rc = ys__ktable_ensure(t, (int64_t)n / 2 - 1, (int64_t)n / 2 + 2);
  if (rc != YS_OK) {
    /* (out of memory) the table is not made: a family tries again later */
    pthread_mutex_destroy(&z->lock);
    t->lazy = NULL;
  }
  return rc;
}

int ys__ktable_build(ys__ktable *t, const ys__kernel_ops *k, const ys__kstation *st,
                     const ys__kcfg *cfg, void *mem, ys__kcache *cache, size_t cache_table)
{
  if (cache == NULL)
    return kt_build_at(t, k, st, cfg, mem, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0);
  /* the nodes in the cache file's mapping (station cache_table's block) */
  double *phi, *dphi;
  uint8_t *ok;
  ys__kcache_arrays(cache, cache_table, &phi, &dphi, NULL, NULL, &ok);
  return kt_build_at(t, k, st, cfg, mem, phi, dphi, NULL, NULL, ok, NULL, cache, cache_table);
}

/* ---- the skew families ---- */

static _Atomic uint64_t next_family_id = (uint64_t)1 << 62;

int ys__kfamily_init(ys__kfamily *f, const ys__kernel_ops *k, const ys__kstation *st,
                     const ys__kcfg *cfg, ys__kcache *cache, size_t cache_table)
{
  memset(f, 0, sizeof(*f));
  const size_t nsk = YS__KSKEW_N + 1, nn = KT_NN;
  f->n = YS__KTABLE_N;
  f->nn = (int32_t)nn;
  f->inv_du = (double)YS__KTABLE_N / (0.5 * KM_PI);
  f->st = *st;
  f->cfg = *cfg;
  f->k = k;
  f->cache = cache;
  f->cache_table = cache_table;
  f->tab = calloc(nsk, sizeof(*f->tab));
  if (cache) {
    /* the nodes in the cache file's mapping: station cache_table / nsk's block */
    ys__kcache_arrays(cache, cache_table / nsk, &f->phi, &f->dphi, &f->dphis, &f->dsu, &f->ok);
  } else {
    f->phi = ys__kpages_alloc(nsk * nn * sizeof(double));
    f->dphi = ys__kpages_alloc(nsk * nn * sizeof(double));
    f->dphis = ys__kpages_alloc(nsk * nn * sizeof(double));
    f->dsu = ys__kpages_alloc(nsk * nn * sizeof(double));
    f->ok = ys__kpages_alloc(nsk * nn);
  }
  f->lazy_mem = ys__kpages_alloc(nsk * KT_BYTES);
  f->marks = calloc(nsk * KT_CHUNKS, sizeof(*f->marks));
  for (size_t j = 0; j < nsk; j++)
    atomic_init(&f->ready[j], 0);
  f->lock_ok = pthread_mutex_init(&f->lock, NULL) == 0;
  f->id = atomic_fetch_add_explicit(&next_family_id, 1, memory_order_relaxed);
  if (!f->tab || !f->phi || !f->dphi || !f->dphis || !f->dsu || !f->ok || !f->lazy_mem ||
      !f->marks || !f->lock_ok) {
    ys__kfamily_free(f);
    return YS_ERR_NOMEM;
  }
  return YS_OK;
}

void ys__kfamily_free(ys__kfamily *f)
{
  if (f == NULL)
    return;
  const size_t nsk = YS__KSKEW_N + 1, nn = KT_NN;
  if (f->tab)
    for (size_t j = 0; j < nsk; j++)
      if (atomic_load(&f->ready[j]))
        ys__ktable_free(&f->tab[j]);
  free(f->tab);
  if (f->cache == NULL) { /* else the cache's mapping, unmapped with it */
    ys__kpages_free(f->phi, nsk * nn * sizeof(double));
    ys__kpages_free(f->dphi, nsk * nn * sizeof(double));
    ys__kpages_free(f->dphis, nsk * nn * sizeof(double));
    ys__kpages_free(f->dsu, nsk * nn * sizeof(double));
    ys__kpages_free(f->ok, nsk * nn);
  }
  ys__kpages_free(f->lazy_mem, nsk * KT_BYTES);
  free(f->marks);
  if (f->lock_ok)
    pthread_mutex_destroy(&f->lock);
  memset(f, 0, sizeof(*f));
}

int ys__kfamily_ensure(const ys__kfamily *cf, int32_t j_lo, int32_t j_hi, int64_t m_lo,
                       int64_t m_hi)
{
  /* The family is a cache: logically const. */
  ys__kfamily *f = (ys__kfamily *)cf;
  j_lo = j_lo < 0 ? 0 : j_lo;
  j_hi = j_hi > YS__KSKEW_N ? YS__KSKEW_N : j_hi;
  int rc = YS_OK;
  for (int32_t j = j_lo; j <= j_hi && rc == YS_OK; j++) {
    if (!atomic_load_explicit(&f->ready[j], memory_order_acquire)) {
      pthread_mutex_lock(&f->lock);
      if (!atomic_load_explicit(&f->ready[j], memory_order_relaxed)) {
        ys__kcfg c = f->cfg;
        c.s2 = (double)j / YS__KSKEW_N;
        const size_t at = (size_t)j * (size_t)f->nn;
        rc = kt_build_at(&f->tab[j], f->k, &f->st, &c, f->lazy_mem + (size_t)j * KT_BYTES,
                         f->phi + at, f->dphi + at, f->dphis + at, f->dsu + at, f->ok + at,
                         f->marks + (size_t)j * KT_CHUNKS, f->cache, f->cache_table + (size_t)j);
        if (rc == YS_OK)
          atomic_store_explicit(&f->ready[j], 1, memory_order_release);
      }
      pthread_mutex_unlock(&f->lock);
      if (rc != YS_OK)
        break;
    }
    /* the node's marks first: most ensures find every chunk built */
    const _Atomic uint8_t *mk = f->marks + (size_t)j * KT_CHUNKS;
    const int64_t top = 2 * (int64_t)f->n, lo = m_lo < 0 ? 0 : m_lo, hi = m_hi > top ? top : m_hi;
    int all = 1;
    for (int64_t c = lo / YS__KCHUNK; all && c <= hi / YS__KCHUNK && lo <= hi; c++)
      all = atomic_load_explicit(&mk[c], memory_order_acquire) != 0;
    if (!all)
      rc = ys__ktable_ensure(&f->tab[j], m_lo, m_hi);
  }
  return rc;
}

int ys__kfamily_built(const ys__kfamily *f, int32_t j, int64_t m)
{
  if (j < 0 || j > YS__KSKEW_N || !atomic_load_explicit(&f->ready[j], memory_order_acquire))
    return 0;
  if (m < 0 || m > 2 * (int64_t)f->n)
    return 0;
  return atomic_load_explicit(&f->marks[(size_t)j * KT_CHUNKS + (size_t)(m / YS__KCHUNK)],
                              memory_order_acquire) != 0;
}

void ys__ktable_free(ys__ktable *t)
{
  if (t == NULL)
    return;
  if (t->lazy)
    pthread_mutex_destroy(&t->lazy->lock);
  memset(t, 0, sizeof(*t));
}

int ys__ktable_built(const ys__ktable *t, int64_t m)
{
  if (t->lazy == NULL)
    return 1;
  if (m < 0 || m > 2 * (int64_t)t->n)
    return 0;
  return atomic_load_explicit(&t->lazy->built[m / YS__KCHUNK], memory_order_acquire) != 0;
}

void *ys__kpages_alloc(size_t n)
{
  if (n == 0)
    return NULL;
#if defined(__linux__)
  /* Anonymous pages: zero, and mapped only when first written. */
  void *p = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  return p == MAP_FAILED ? NULL : p;
#else
  return calloc(1, n);
#endif
}

void ys__kpages_populate(void *p, size_t n)
{
#if defined(__linux__)
  /* MADV_POPULATE_WRITE (Linux 5.14): where the kernel has it not, the
   * writes map the pages as before */
  const uintptr_t pg = 4096, a = (uintptr_t)p & ~(pg - 1);
  const uintptr_t b = ((uintptr_t)p + n + pg - 1) & ~(pg - 1);
  if (n > 0)
    (void)madvise((void *)a, (size_t)(b - a), 23 /* MADV_POPULATE_WRITE */);
#else
  (void)p;
  (void)n;
#endif
}

void ys__kpages_free(void *p, size_t n)
{
  if (p == NULL)
    return;
#if defined(__linux__)
  munmap(p, n);
#else
  (void)n;
  free(p);
#endif
}
