/* kernel_block.h: the block functions of the kernels for one block width,
 * included by kernel_impl.h once per width KW (16, 8 and 24), so that a ring
 * of any size runs in full blocks with little padding (24 azimuths: one
 * block of 24). KB(name) is name_KW_SUFFIX. */
#define KB3(a, b, c) a##_##b##_##c
#define KB2(a, b, c) KB3(a, b, c)
#define KB(name)     KB2(name, KW, YS__KSUFFIX)

/* The state of KW element solves. */
typedef struct KB(kblock) {
  double phi[KW], prev[KW], rprev[KW], lo[KW], hi[KW], drho[KW], rho[KW], sg[KW], a[KW], ap[KW];
  int64_t live[KW], it[KW];
  /* the lanes' closure constants (ys__kmom, skewed closures only) */
  double m_s2[KW], m_c2[KW], m_hct[KW], m_hd[KW], m_gt2[KW], m_gkc[KW], m_gctc[KW], m_gsc[KW],
      m_gct1[KW], m_gs1[KW], m_uw0[KW], m_uw1[KW], m_uw2[KW], m_uw3[KW];
  int64_t m_urow[KW];
} KB(kblock);

/* Lane l's closure constants in and out of a block: those closure mom
 * reads (ys__kmom.h), so that a lane copies six or seven of them, not all. */
YS__INLINE void KB(kmom_put)(KB(kblock) * b, int l, const ys__kmom *m, int mom)
{
  if (mom == YS_MOMENTUM_GLAUERT) {
    b->m_gt2[l] = m->gl_t2;
    b->m_gkc[l] = m->gl_kc;
    b->m_gctc[l] = m->gl_ctc;
    b->m_gsc[l] = m->gl_sc;
    b->m_gct1[l] = m->gl_ct1;
    b->m_gs1[l] = m->gl_s1;
    return;
  }
  b->m_s2[l] = m->s2;
  b->m_c2[l] = m->c2;
  if (mom == YS_MOMENTUM_HECK) {
    b->m_hct[l] = m->hk_ct;
    b->m_hd[l] = m->hk_d;
    return;
  }
  b->m_uw0[l] = m->um_w0;
  b->m_uw1[l] = m->um_w1;
  b->m_uw2[l] = m->um_w2;
  b->m_uw3[l] = m->um_w3;
  b->m_urow[l] = m->um_row;
}

YS__INLINE void KB(kmom_get)(const KB(kblock) * b, int l, ys__kmom *m, int mom)
{
  if (mom == YS_MOMENTUM_GLAUERT) {
    m->gl_t2 = b->m_gt2[l];
    m->gl_kc = b->m_gkc[l];
    m->gl_ctc = b->m_gctc[l];
    m->gl_sc = b->m_gsc[l];
    m->gl_ct1 = b->m_gct1[l];
    m->gl_s1 = b->m_gs1[l];
    return;
  }
  m->s2 = b->m_s2[l];
  m->c2 = b->m_c2[l];
  if (mom == YS_MOMENTUM_HECK) {
    m->hk_ct = b->m_hct[l];
    m->hk_d = b->m_hd[l];
    return;
  }
  m->um_w0 = b->m_uw0[l];
  m->um_w1 = b->m_uw1[l];
  m->um_w2 = b->m_uw2[l];
  m->um_w3 = b->m_uw3[l];
  m->um_row = b->m_urow[l];
}

/* One iteration of every live lane: the residual at phi; Newton with the
 * guess's slope on a lane's first iteration (R' = c2 / (d phi/d rho) at the
 * root), secant steps after, safeguarded by the bracket the residual's
 * signs give (sg R < 0 below the root: sg = 1 in the momentum region, -1 in
 * the reversed-flow one). A lane stops when its step is small:
 * - with a skewed closure in the windmill region (phi > 0, solving
 *   elements: not secant_only), at a step below YS__KTAKE against tan phi
 *   (R / c1 below 1e-7) whose end stays in the bracket, it takes the step
 *   without evaluating there: phi - step, a' of phi and the axial
 *   induction of the kinematic relation at phi - step to first order,
 *   1 - a = (1 - a(phi)) (1 + R / c1) (1 - step / (sin phi cos phi))
 *   (ys__kresid_mx; docs/model.md, section 5);
 * - elsewhere at a step below tol, keeping phi and the inductions there.
 * A lane's arithmetic depends on its own state only.
 * @return the number of lanes still live */
YS__INLINE int64_t KB(step)(const ys__kstation *st, int drag, int tang, int tip, int hub, int mom,
                            const ys__umm_table *umm, double tol, int secant_only, KB(kblock) * b)
{
  int64_t any = 0;
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    double c1, c2, a, ap, inv_c1, inv_sc;
    ys__kmom km;
    if (mom != YS_MOMENTUM_NORMAL)
      KB(kmom_get)(b, l, &km, mom);
    ys__kresid_mx(st, drag, tang, tip, hub, mom, &km, umm, b->phi[l], &c1, &c2, &a, &ap, &inv_c1,
                  &inv_sc);
    const double phi = b->phi[l];
    const double res = c1 - b->rho[l] * c2;
    const double dphi = phi - b->prev[l], dres = res - b->rprev[l];
    const int64_t secant = (b->it[l] > 0) & (dphi != 0.0) & (dres != 0.0);
    const double s_num = secant ? res * dphi : res * b->drho[l];
    const double s_den = secant ? dres : (c2 != 0.0 ? c2 : 1e-300);
    const double step = s_num / s_den;
    const double abs_step = step < 0.0 ? -step : step;
    const int64_t fin = (res == res) & (abs_step < 1e300);
    const int64_t was = b->live[l];
    const double sr = res * b->sg[l];
    const double nlo = (was & (sr < 0.0) & (phi > b->lo[l])) ? phi : b->lo[l];
    const double nhi = (was & (sr >= 0.0) & (phi < b->hi[l])) ? phi : b->hi[l];
    double next = phi - step;
    const int64_t inb = fin & (next > nlo) & (next < nhi);
    const int64_t here = fin & (abs_step <= tol) & (secant | (int64_t)(secant_only == 0));
    /* the step against tan phi, weighted by a' (kept from phi: its change
     * over the step, about a' (1 + a') rel_t, moves 1 - a by about a' rel_t) */
    const double apw = ap < 0.0 ? -ap : ap;
    const double rel_t = step * inv_sc * (1.0 + YS__KTAKE_AP * apw), rel_c = res * inv_c1;
    const int64_t taken = (int64_t)(mom != YS_MOMENTUM_NORMAL) & (int64_t)(secant_only == 0) & inb &
                          (phi > 0.0) & (rel_t <= YS__KTAKE) & (rel_t >= -YS__KTAKE) &
                          (rel_c <= 1e-7) & (rel_c >= -1e-7);
    const int64_t conv = here | taken;
    /* 1 - a at phi - step from the kinematic relation tan phi = rho (1 - a) / (1 + a') */
    const double a_t = 1.0 - (1.0 - a) * ((1.0 + rel_c) * (1.0 - step * inv_sc));
    b->a[l] = (was & conv) ? (taken ? a_t : a) : b->a[l];
    b->ap[l] = (was & conv) ? ap : b->ap[l];
    b->it[l] += was;
    next = inb ? next : 0.5 * (nlo + nhi);
    const int64_t go = was & (conv ^ 1);
    b->lo[l] = nlo;
    b->hi[l] = nhi;
    b->prev[l] = go ? phi : b->prev[l];
    b->rprev[l] = go ? res : b->rprev[l];
    b->phi[l] = go ? next : ((was & taken) ? phi - step : phi);
    b->live[l] = go;
    any += go;
  }
  return any;
}

/* One iteration with the switches as constants where they take the usual
 * values (drag, wake rotation, tip loss on; hub loss only at the stations
 * next to the hub) and the closure as a constant, so that the compiler
 * drops what they switch off and compiles each closure on its own. The
 * arithmetic of a lane is the same either way. */
#define KB_STEP_SW(MOM)                                                                            \
  do {                                                                                             \
    if (drag && tang && tip)                                                                       \
      return hub ? KB(step)(st, 1, 1, 1, 1, MOM, umm, tol, secant_only, b)                         \
                 : KB(step)(st, 1, 1, 1, 0, MOM, umm, tol, secant_only, b);                        \
    return KB(step)(st, drag, tang, tip, hub, MOM, umm, tol, secant_only, b);                      \
  } while (0)
YS__INLINE int64_t KB(step_sw)(const ys__kstation *st, int drag, int tang, int tip, int hub,
                               int mom, const ys__umm_table *umm, double tol, int secant_only,
                               KB(kblock) * b)
{
  switch (mom) {
  case YS_MOMENTUM_GLAUERT: KB_STEP_SW(YS_MOMENTUM_GLAUERT);
  case YS_MOMENTUM_HECK: KB_STEP_SW(YS_MOMENTUM_HECK);
  case YS_MOMENTUM_UNIFIED: KB_STEP_SW(YS_MOMENTUM_UNIFIED);
  default: KB_STEP_SW(YS_MOMENTUM_NORMAL);
  }
}
#undef KB_STEP_SW

/* Phase one for elements k0 .. k0 + nl - 1 (nl <= KW; the block padded
 * with copies of the last): the guess, one iteration, the results of the
 * lanes done, the others queued. */
static void KB(phase1)(const ys__kring *r, const ys__kstation *st_in, const ys__ktable *tb,
                       int drag, int tang, int tip, int hub, int mom, size_t k0, size_t nl,
                       size_t *n_queue)
{
  K_LOCAL_STATION(st_in);
  const double eps = K_PHI_EPS, half = 0.5 * KM_PI;
  KB(kblock) b;
  double vx[KW], vy[KW], gs[KW], gd[KW], u0[KW];
  int64_t ok[KW], zero[KW], good[KW], mixed[KW];
  const double *restrict rvx = r->vx, *restrict rvy = r->vy;
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
    vx[l] = rvx[e];
    vy[l] = rvy[e];
  }
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    /* in-plane speed below K_V_ZERO: no momentum balance, the undisturbed
     * inflow (as AeroDyn does below 1 mm/s) */
    const double avy = vy[l] < 0.0 ? -vy[l] : vy[l];
    const int64_t fin = (vx[l] > 0.0) & (vx[l] < 1e300) & (avy < 1e300);
    zero[l] = fin & (avy <= K_V_ZERO);
    good[l] = fin & (avy > K_V_ZERO);
    const int64_t rev = vy[l] < 0.0;
    const double x = good[l] | zero[l] ? vx[l] : 1.0, y = good[l] | zero[l] ? vy[l] : 1.0;
    u0[l] = km_atan2(x, y);
    b.rho[l] = x / (avy > K_V_ZERO ? y : 1.0);
    b.sg[l] = rev ? -1.0 : 1.0;
    b.lo[l] = rev ? half : eps;
    b.hi[l] = rev ? KM_PI - eps : half;
  }
  if (mom != YS_MOMENTUM_NORMAL)
    for (int l = 0; l < KW; l++)
      KB(kmom_put)(&b, l, &r->km[k0 + ((size_t)l < nl ? (size_t)l : nl - 1)], mom);
  if (r->guess) {
    const double *restrict rg = r->guess, *restrict rgd = r->guess_drho;
    _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
    {
      const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
      gs[l] = rg[e];
      gd[l] = rgd[e];
      mixed[l] = 0;
    }
  } else if (r->fam) {
    /* A skewed closure: the two skew nodes around each lane's skew, each
     * read as a normal table (its s2-derivative likewise, with the cross
     * derivative), then cubic Hermite in s2. */
    const ys__kfamily *fm = r->fam;
    const double inv_du = fm->inv_du;
    const ys__kidx m_top = 2 * (ys__kidx)fm->n - 1, nn = fm->nn;
    const double *restrict tphi = fm->phi, *restrict tdphi = fm->dphi, *restrict tds = fm->dphis,
                           *restrict tdsu = fm->dsu;
    const double *restrict rs2 = r->s2;
    _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
    {
      const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
      const double fu = u0[l] * inv_du;
      ys__kidx m = (ys__kidx)fu;
      m = m < m_top ? m : m_top;
      const double t = fu - (double)m, omt = 1.0 - t;
      const double h00 = (1.0 + 2.0 * t) * omt * omt, h10 = t * omt * omt,
                   h01 = t * t * (3.0 - 2.0 * t), h11 = t * t * (t - 1.0);
      double xi;
      const ys__kidx j = ys__kskew_at(rs2[e], &xi);
      const ys__kidx a0 = j * nn + m, a1 = a0 + nn;
      const double p00 = tphi[a0], p01 = tphi[a0 + 1], d00 = tdphi[a0], d01 = tdphi[a0 + 1];
      const double p10 = tphi[a1], p11 = tphi[a1 + 1], d10 = tdphi[a1], d11 = tdphi[a1 + 1];
      const double s0 = h00 * tds[a0] + h10 * tdsu[a0] + h01 * tds[a0 + 1] + h11 * tdsu[a0 + 1];
      const double s1 = h00 * tds[a1] + h10 * tdsu[a1] + h01 * tds[a1 + 1] + h11 * tdsu[a1 + 1];
      const double v0 = h00 * p00 + h10 * d00 + h01 * p01 + h11 * d01;
      const double v1 = h00 * p10 + h10 * d10 + h01 * p11 + h11 * d11;
      const double u_0 = omt * d00 + t * d01, u_1 = omt * d10 + t * d11;
      const double ox = 1.0 - xi;
      const double g00 = (1.0 + 2.0 * xi) * ox * ox, g10 = xi * ox * ox,
                   g01 = xi * xi * (3.0 - 2.0 * xi), g11 = xi * xi * (xi - 1.0);
      gs[l] = g00 * v0 + g10 * s0 + g01 * v1 + g11 * s1;
      /* nodes on both sides of zero: momentum and propeller-brake roots */
      mixed[l] = ((p00 < 0.0) | (p01 < 0.0) | (p10 < 0.0) | (p11 < 0.0)) &
                 ((p00 > 0.0) | (p01 > 0.0) | (p10 > 0.0) | (p11 > 0.0));
      /* d phi/du: the u-slopes of the two nodes, blended as the values */
      const double dgu = g00 * u_0 + g01 * u_1;
      const double rh = b.rho[l];
      gd[l] = dgu * inv_du / (1.0 + rh * rh);
    }
  } else {
    const double inv_du = tb->inv_du;
    const ys__kidx m_top = 2 * (ys__kidx)tb->n - 1;
    const double *restrict tphi = tb->phi, *restrict tdphi = tb->dphi;
    _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
    {
      const double fu = u0[l] * inv_du;
      ys__kidx m = (ys__kidx)fu;
      m = m < m_top ? m : m_top;
      const double t = fu - (double)m;
      const double p0 = tphi[m], p1 = tphi[m + 1], d0 = tdphi[m], d1 = tdphi[m + 1];
      const double omt = 1.0 - t;
      gs[l] = (1.0 + 2.0 * t) * omt * omt * p0 + t * omt * omt * d0 + t * t * (3.0 - 2.0 * t) * p1 +
              t * t * (t - 1.0) * d1;
      mixed[l] = ((p0 < 0.0) & (p1 > 0.0)) | ((p0 > 0.0) & (p1 < 0.0));
      /* d phi/d rho = (d phi/du) / (1 + rho^2) */
      const double rh = b.rho[l];
      gd[l] = (omt * d0 + t * d1) * inv_du / (1.0 + rh * rh);
    }
  }
  /* A negative guess where V_y > 0, or table nodes on both sides of zero:
   * the propeller brake (-pi/4, -eps) may hold the root, Ning's bracket
   * after the momentum region. Such a lane takes the bracketing solver's own
   * tests (the residual's signs at the ends of both brackets, with the
   * element's own closure): with a sign change in the momentum region, or
   * none in the brake, it is left to that solver; else it is solved in the
   * brake (a guess that is not negative there leaves it to that solver
   * too). */
  int64_t cand[KW], any_cand = 0;
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    cand[l] = good[l] & (b.sg[l] > 0.0) & ((gs[l] < 0.0) | mixed[l]);
    any_cand |= cand[l];
  }
  if (any_cand)
    for (int l = 0; l < KW; l++) {
      /* only the candidates: the others keep their state */
      if (!cand[l])
        continue;
      const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
      double tmp[YS__KENDS];
      double *c = r->ends ? r->ends + YS__KENDS * e : tmp;
      if (!r->ends || !r->ends_ok[e]) {
        ys__kmom km = {0};
        if (mom != YS_MOMENTUM_NORMAL)
          KB(kmom_get)(&b, l, &km, mom);
        const double ends[4] = {eps, half, -0.25 * KM_PI, -eps};
        for (int q = 0; q < 4; q++) {
          double ae, ape;
          ys__kresid_m(st, drag, tang, tip, hub, mom, &km, r->umm, ends[q], &c[q], &c[4 + q], &ae,
                       &ape);
        }
        if (r->ends)
          r->ends_ok[e] = 1;
      }
      double re[4];
      for (int q = 0; q < 4; q++)
        re[q] = c[q] - b.rho[l] * c[4 + q];
      const int64_t fin_m = (re[0] - re[0] == 0.0) & (re[1] - re[1] == 0.0);
      const int64_t fin_b = (re[2] - re[2] == 0.0) & (re[3] - re[3] == 0.0);
      const int64_t momentum = fin_m & ((re[0] < 0.0) != (re[1] < 0.0));
      const int64_t in_brake = (momentum ^ 1) & fin_b & ((re[2] < 0.0) != (re[3] < 0.0));
      good[l] = cand[l] & (in_brake ^ 1) ? 0 : good[l];
      b.lo[l] = cand[l] & in_brake ? -0.25 * KM_PI : b.lo[l];
      b.hi[l] = cand[l] & in_brake ? -eps : b.hi[l];
    }
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    const double g = gs[l], dg = gd[l];
    b.drho[l] = dg;
    /* NaN guess: a node without a unique root in the region */
    ok[l] = good[l] & (g > b.lo[l]) & (g < b.hi[l]) & (dg == dg);
    b.phi[l] = ok[l] ? g : 0.5 * (b.lo[l] + b.hi[l]);
    b.live[l] = ok[l];
    b.prev[l] = b.phi[l];
    b.rprev[l] = 0.0;
    b.a[l] = b.ap[l] = 0.0;
    b.it[l] = 0;
  }
  (void)KB(step_sw)(st, drag, tang, tip, hub, mom, r->umm, r->tol, r->secant_only, &b);
  ys__kring_state *q = r->state;
  for (size_t l = 0; l < nl; l++) {
    const size_t e = k0 + l;
    r->todo[e] = !(ok[l] | zero[l]);
    r->iters[e] = (int32_t)b.it[l];
    r->phi[e] = zero[l] ? u0[l] : b.phi[l];
    r->a[e] = ys__kclamp(b.a[l], YS__A_MIN, YS__A_MAX);
    r->ap[e] = ys__kclamp(b.ap[l], YS__AP_MIN, YS__AP_MAX);
    if (r->drho_out)
      r->drho_out[e] = gd[l];
    if (b.live[l]) {
      ys__kring_state *s = &q[(*n_queue)++];
      s->e = e;
      s->phi = b.phi[l];
      s->prev = b.prev[l];
      s->rprev = b.rprev[l];
      s->lo = b.lo[l];
      s->hi = b.hi[l];
      s->drho = b.drho[l];
      s->rho = b.rho[l];
      s->sg = b.sg[l];
    }
  }
}

/* Lane l of a phase-two block takes queued element s. */
YS__INLINE void KB(lane_take)(const ys__kring *r, KB(kblock) * b, int l, const ys__kring_state *s,
                              int mom)
{
  b->phi[l] = s->phi;
  b->prev[l] = s->prev;
  b->rprev[l] = s->rprev;
  b->lo[l] = s->lo;
  b->hi[l] = s->hi;
  b->drho[l] = s->drho;
  b->rho[l] = s->rho;
  b->sg[l] = s->sg;
  b->a[l] = b->ap[l] = 0.0;
  b->live[l] = 1;
  b->it[l] = 1;
  if (mom != YS_MOMENTUM_NORMAL)
    KB(kmom_put)(b, l, &r->km[s->e], mom);
}

/* Phase two for the n queued elements: KW lanes iterate them to the
 * tolerance or K_MAX_ITER, each lane taking the next queued element as
 * soon as its own is done, so that no lane idles while the slowest of its
 * block goes on (before, a block of KW ran until all of them were done: a
 * third of the lane steps of Glauert's closure did nothing). A lane's
 * arithmetic depends on its own element only, so which lane takes an
 * element, and when, changes none of its bits. */
__attribute__((unused)) static void KB(phase2)(const ys__kring *r, const ys__kstation *st_in,
                                               int drag, int tang, int tip, int hub, int mom,
                                               size_t n)
{
  K_LOCAL_STATION(st_in);
  const ys__kring_state *q = r->state;
  KB(kblock) b;
  size_t el[KW], next = 0;
  int busy[KW], n_busy = 0;
  for (int l = 0; l < KW; l++) {
    /* an idle lane holds a copy of the last element, not live */
    busy[l] = next < n;
    el[l] = busy[l] ? next++ : n - 1;
    KB(lane_take)(r, &b, l, &q[el[l]], mom);
    b.live[l] = busy[l];
    n_busy += busy[l];
  }
  while (n_busy > 0) {
    (void)KB(step_sw)(st, drag, tang, tip, hub, mom, r->umm, r->tol, r->secant_only, &b);
    for (int l = 0; l < KW; l++) {
      if (!busy[l] || (b.live[l] && b.it[l] < K_MAX_ITER))
        continue;
      /* done (converged, or still live after K_MAX_ITER iterations: to the
       * bracketing solver) */
      const size_t e = q[el[l]].e;
      r->todo[e] = (int32_t)b.live[l];
      r->iters[e] = (int32_t)b.it[l];
      r->phi[e] = b.phi[l];
      r->a[e] = ys__kclamp(b.a[l], YS__A_MIN, YS__A_MAX);
      r->ap[e] = ys__kclamp(b.ap[l], YS__AP_MIN, YS__AP_MAX);
      if (next < n) {
        el[l] = next++;
        KB(lane_take)(r, &b, l, &q[el[l]], mom);
      } else {
        busy[l] = 0;
        b.live[l] = 0;
        n_busy--;
      }
    }
  }
}

static void KB(loads)(const ys__kloads *p, const ys__kstation *st_in, size_t k0, size_t nl)
{
  K_LOCAL_STATION(st_in);
  double vx[KW], vy[KW], a[KW], ap[KW], sn[KW], t[KW], x[KW];
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
    vx[l] = p->vx[e];
    vy[l] = p->vy[e];
    a[l] = p->a[e];
    ap[l] = p->ap[e];
    sn[l] = p->sin_th[e];
  }
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    const double app = ys__kpitt_peters(a[l], p->skew, p->r_over_R, sn[l]);
    a[l] = p->pitt_peters ? app : a[l];
    ys__kloads_el(st, vx[l] * (1.0 - a[l]), vy[l] * (1.0 + ap[l]), &t[l], &x[l]);
  }
  for (size_t l = 0; l < nl; l++) {
    p->a[k0 + l] = a[l];
    p->t[k0 + l] = t[l];
    p->x[k0 + l] = x[l];
  }
}

static void KB(frozen)(const ys__kfrozen *f, const ys__kstation *st_in, size_t k0, size_t nl)
{
  K_LOCAL_STATION(st_in);
  double ax[KW], tg[KW], t[KW], x[KW], uax[KW], ut[KW], w[KW], aoa[KW], xa[KW];
  double r0[KW], r1[KW], r2[KW], r3[KW];
  ys__kidx ci[KW];
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    const size_t e = k0 + ((size_t)l < nl ? (size_t)l : nl - 1);
    ax[l] = f->ax[e];
    tg[l] = f->tg[e];
  }
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
  {
    uax[l] = f->u * ax[l];
    ut[l] = f->vrot - f->u * tg[l];
    ci[l] = ys__kloads_row(st, uax[l], ut[l], &w[l], &aoa[l], &xa[l]);
  }
  ys__krows(st->pol->coef, ci, KW, r0, r1, r2, r3);
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)
      ys__kloads_rest(uax[l], ut[l], w[l], aoa[l], xa[l], r0[l], r1[l], r2[l], r3[l], &t[l], &x[l]);
  for (size_t l = 0; l < nl; l++) {
    f->t[k0 + l] = t[l];
    f->x[k0 + l] = x[l];
  }
}

static void KB(parts)(const ys__kparts *p, const ys__kstation *st_in, int hub, size_t k0, size_t nl)
{
  K_LOCAL_STATION(st_in);
  const int drag = p->cfg->drag, tang = p->cfg->tangential, tip = p->cfg->tip_loss;
  const int mom = p->cfg->momentum;
  const ys__umm_table *umm = p->umm;
  const ys__kmom km = mom != YS_MOMENTUM_NORMAL ? *p->km : (ys__kmom){0};
  double phi[KW], c1[KW], c2[KW];
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++) phi[l] =
      p->phi[k0 + ((size_t)l < nl ? (size_t)l : nl - 1)];
#define KB_PARTS(MOM)                                                                              \
  _Pragma("GCC unroll 1") for (int l = 0; l < KW; l++)                                             \
  {                                                                                                \
    double a, ap;                                                                                  \
    ys__kresid_m(st, drag, tang, tip, hub, MOM, &km, umm, phi[l], &c1[l], &c2[l], &a, &ap);        \
  }
  switch (mom) {
  case YS_MOMENTUM_GLAUERT: KB_PARTS(YS_MOMENTUM_GLAUERT) break;
  case YS_MOMENTUM_HECK: KB_PARTS(YS_MOMENTUM_HECK) break;
  case YS_MOMENTUM_UNIFIED: KB_PARTS(YS_MOMENTUM_UNIFIED) break;
  default: KB_PARTS(YS_MOMENTUM_NORMAL) break;
  }
#undef KB_PARTS
  for (size_t l = 0; l < nl; l++) {
    p->c1[k0 + l] = c1[l];
    p->c2[k0 + l] = c2[l];
  }
}

#undef KB
#undef KB2
#undef KB3
