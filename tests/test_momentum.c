/* test_momentum.c: the skewed momentum closures: their families of root
 * tables against the bracketing solver and across kernels, built in any
 * order, and one uniform actuator disk against the papers' closed forms and
 * independent solutions. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

#include "ys_test.h"
#include "ys_test_model.h"

#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys__bem.h"
#include "ys__kresid.h"
#include "ys__rotor.h"

enum { KF_NT = 97 };

/* One random ring of check_kfamily: V_x, V_y over both flow regions, skews
 * s2 in [0, 0.6] (element 1 on the node s2 = 0) with their momentum terms. */
typedef struct kf_ring {
  double vx[KF_NT], vy[KF_NT], s2[KF_NT];
  ys__kmom km[KF_NT];
} kf_ring;

static void kf_ring_random(unsigned *seed, double r_over_R, kf_ring *g)
{
  for (int k = 0; k < KF_NT; k++) {
    double r[3];
    for (int q = 0; q < 3; q++) {
      *seed = *seed * 1103515245u + 12345u;
      r[q] = (double)(*seed >> 8) / (double)(1u << 24);
    }
    g->vx[k] = 2.0 + 10.0 * r[0];
    g->vy[k] = g->vx[k] * (-0.5 + 30.0 * r[1] * r[1]) * r_over_R;
    g->s2[k] = 0.6 * r[2] * r[2];
    ys__kmom_prep(g->s2[k], &g->km[k]);
  }
  g->s2[1] = 0.0; /* a node itself */
  ys__kmom_prep(g->s2[1], &g->km[1]);
}

/* What check_kfamily counts: elements at a running rotor's tip-speed ratios
 * (2 to 15), those the kernel solved, the worst |dphi| against Brent; and
 * the elements whose root Brent finds in the propeller brake (phi < 0, no
 * root in the momentum region), those the kernel solved. */
typedef struct kf_tally {
  size_t n, solved, n_brake, solved_brake;
  double worst, worst_a, worst_a_wc, worst_ap, worst_ap_wc;
  size_t n_iter, iters; /* solved elements of a running rotor and their residuals */
} kf_tally;

/* The kernel's roots of one ring (phi, a, todo, iters) against the
 * bracketing solver's, element by element, where the flow is not reversed. */
static void kf_against_brent(const ys_rotor *rotor, size_t j, ys__bem_cfg *bcfg,
                             ys__bem_scratch *bs, const kf_ring *g, const double *phi,
                             const double *a, const double *ap, const int32_t *todo,
                             const int32_t *it, kf_tally *tl)
{
  const ys__station *sj = &rotor->st[j];
  const char *mom = ys_momentum_name(bcfg->momentum);
  for (int k = 0; k < KF_NT; k++) {
    if (fabs(g->vy[k]) <= 1e-3 || g->vy[k] < 0.0)
      continue;
    bcfg->km = g->km[k];
    ys__bem_sol sol;
    const int rc = ys__bem_element(rotor, sj, bcfg, NULL, g->vx[k], g->vy[k], NAN, 0.0, bs, &sol);
    if (rc == YS_ERR_NO_ROOT && !todo[k])
      fail_msg("%s station %zu, V_x %g, V_y %g, s2 %g: the kernel found phi %.15g where no "
               "bracket holds a root",
               mom, j, g->vx[k], g->vy[k], g->s2[k], phi[k]);
    if (rc != YS_OK)
      continue;
    /* the share solved counts the tip-speed ratios a running rotor sees,
     * 2 to 15 */
    const double tsr = g->vy[k] / (g->vx[k] * sj->r_over_R);
    const int running = tsr >= 2.0 && tsr <= 15.0;
    tl->n += running;
    tl->n_brake += sol.phi < 0.0;
    tl->solved_brake += sol.phi < 0.0 && !todo[k];
    if (todo[k]) {
      if (getenv("YS_SHOW_TODO"))
        print_message("todo: %s station %zu r/R %.3f V_x %g V_y %g s2 %.4f u %.4f phi %.6f a "
                      "%.4f iters %d\n",
                      mom, j, sj->r_over_R, g->vx[k], g->vy[k], g->s2[k], atan2(g->vx[k], g->vy[k]),
                      sol.phi, sol.a, it[k]);
      continue;
    }
    tl->solved += running;
    const double e = fabs(phi[k] - sol.phi);
    tl->worst = fmax(tl->worst, e);
    if (e > 1e-9)
      fail_msg("%s station %zu, V_x %g, V_y %g, s2 %g: kernel phi %.15g, Brent %.15g", mom, j,
               g->vx[k], g->vy[k], g->s2[k], phi[k], sol.phi);
    ys_assert_near(a[k], sol.a, 1e-6 * (1.0 + fabs(sol.a)));
    tl->worst_a = fmax(tl->worst_a, fabs(a[k] - sol.a));
    tl->worst_ap = fmax(tl->worst_ap, fabs(ap[k] - sol.ap));
    tl->n_iter += running;
    tl->iters += running ? (size_t)it[k] : 0;
    /* where a follows phi gently (sin phi cos phi >= 0.1: every element of
     * a running rotor but the innermost at low speed) */
    if (sin(sol.phi) * cos(sol.phi) >= 0.1) {
      tl->worst_a_wc = fmax(tl->worst_a_wc, fabs(a[k] - sol.a));
      tl->worst_ap_wc = fmax(tl->worst_ap_wc, fabs(ap[k] - sol.ap));
    }
  }
}

/* A rotor's family tables for one skewed closure, with the bracketing
 * solver's configuration of the same physics. */
typedef struct kf_setup {
  fixture f;
  ys__kcfg cfg;
  double pitch;
  const ys__kfamily *fams;
  ys__bem_cfg bcfg;
  ys__bem_scratch bs;
} kf_setup;

static void kf_setup_init(kf_setup *k, which_turbine wt, int mom)
{
  fixture_init_model(&k->f, wt, 0, 0, M_DEFAULT);
  k->cfg = (ys__kcfg){.drag = 1, .tangential = 1, .tip_loss = 1, .hub_loss = 1, .momentum = mom};
  k->pitch = ys_rotor_pitch(k->f.rotor);
  k->fams = ys__rotor_families_get(k->f.rotor, k->pitch, &k->cfg);
  assert_non_null(k->fams);
  k->bcfg = (ys__bem_cfg){.pitch = k->pitch,
                          .drag = 1,
                          .tip_loss = 1,
                          .hub_loss = 1,
                          .tangential = 1,
                          .momentum = mom,
                          .umm = ys__kclosure_table(mom)};
  assert_int_equal(ys__bem_scratch_init(&k->bs), YS_OK);
}

static void kf_setup_fini(kf_setup *k)
{
  ys__bem_scratch_free(&k->bs);
  fixture_fini(&k->f);
}

/* Elements e0 .. e0 + nt - 1 of ring g of station j (kernel constants ks),
 * as a ring of their own, solved by kernel kop, with the ring's bounds kept
 * in bd (or none); st holds nt states. */
static void kf_solve(const kf_setup *k, size_t j, const ys__kstation *ks, const ys__kernel_ops *kop,
                     const kf_ring *g, size_t e0, size_t nt, ys__kbounds *bd, double *phi,
                     double *a, double *ap, int32_t *todo, int32_t *it, ys__kring_state *st)
{
  const ys__kring ring = {.st = ks,
                          .fam = &k->fams[j],
                          .km = g->km + e0,
                          .s2 = g->s2 + e0,
                          .umm = k->bcfg.umm,
                          .bounds = bd,
                          .cfg = &k->cfg,
                          .tol = YS__KTOL,
                          .nt = nt,
                          .vx = g->vx + e0,
                          .vy = g->vy + e0,
                          .phi = phi,
                          .a = a,
                          .ap = ap,
                          .todo = todo,
                          .iters = it,
                          .state = st};
  kop->ring_solve(&ring);
}

/* The skewed closures' families of root tables (one table per skew node,
 * docs/model.md 5.1): for every skewed closure, random rings of random skews
 * (V_x/V_y over both flow regions, s2 in [0, 0.6]) on every station give
 *  - the bracketing solver's roots where the kernel solves (|dphi| <= 1e-9,
 *    and all but a few in a thousand of the momentum region solved),
 *  - the generic kernel's bits on every kernel this CPU runs (odd ring sizes,
 *    so that blocks are padded),
 *  - the same roots, inductions and iteration counts with a ring's bounds
 *    kept across calls as without,
 *  - and for each element alone (a ring of one) as in its ring, where the
 *    elements left after the first iteration share the lanes of phase two
 *    (which lane takes an element, and when, changes none of its bits). */
static void check_kfamily(which_turbine wt, int mom)
{
  kf_setup K;
  kf_setup_init(&K, wt, mom);
  static const char *const names[] = {"generic", "avx2", "avx512"};
  unsigned seed = 2718u + 17u * (unsigned)mom;
  size_t compared = 0, n_alone = 0, most_queued = 0;
  kf_tally tl = {0};
  for (size_t j = 0; j < ys_rotor_n_radial(K.f.rotor); j += 3) {
    const ys__station *sj = &K.f.rotor->st[j];
    ys__kstation ks;
    ys__station_kernel(sj, K.pitch, &ks);
    ys__kbounds bd = {0};
    for (int call = 0; call < 4; call++) {
      kf_ring g;
      double phi[3][KF_NT], a[3][KF_NT], ap[3][KF_NT];
      int32_t todo[3][KF_NT], it[3][KF_NT];
      ys__kring_state st[KF_NT];
      kf_ring_random(&seed, sj->r_over_R, &g);
      for (int v = 0; v < 3; v++) {
        const ys__kernel_ops *kop = ys__kernel_by_name(names[v]);
        if (!kop || !ys_kernel_available(names[v]))
          continue;
        kf_solve(&K, j, &ks, kop, &g, 0, KF_NT, v == 0 ? &bd : NULL, phi[v], a[v], ap[v], todo[v],
                 it[v], st);
        if (v == 0)
          continue;
        /* another kernel, and without the kept bounds: the same bits */
        assert_memory_equal(phi[v], phi[0], sizeof(phi[0]));
        assert_memory_equal(a[v], a[0], sizeof(a[0]));
        assert_memory_equal(ap[v], ap[0], sizeof(ap[0]));
        assert_memory_equal(todo[v], todo[0], sizeof(todo[0]));
        assert_memory_equal(it[v], it[0], sizeof(it[0]));
        compared++;
      }
      /* alone, on each kernel in turn */
      const char *an = names[call % 3];
      const ys__kernel_ops *alone = ys_kernel_available(an) ? ys__kernel_by_name(an) : NULL;
      if (!alone)
        alone = ys__kernel_by_name("generic");
      size_t queued = 0;
      for (size_t e = 0; e < KF_NT; e++) {
        double p1, a1, ap1;
        int32_t t1, i1;
        ys__kring_state st1[1];
        kf_solve(&K, j, &ks, alone, &g, e, 1, NULL, &p1, &a1, &ap1, &t1, &i1, st1);
        assert_memory_equal(&p1, &phi[0][e], sizeof(p1));
        assert_memory_equal(&a1, &a[0][e], sizeof(a1));
        assert_memory_equal(&ap1, &ap[0][e], sizeof(ap1));
        assert_int_equal(t1, todo[0][e]);
        assert_int_equal(i1, it[0][e]);
        n_alone += it[0][e] > 1;
        queued += it[0][e] > 1;
      }
      most_queued = queued > most_queued ? queued : most_queued;
      kf_against_brent(K.f.rotor, j, &K.bcfg, &K.bs, &g, phi[0], a[0], ap[0], todo[0], it[0], &tl);
    }
  }
  print_message(
      "%s: the kernel solved %zu of %zu elements at tip-speed ratios 2-15 (the rest by "
      "bracketing) and %zu of %zu propeller-brake roots, worst |dphi| %.1e, |da| %.1e (%.1e where "
      "sin phi cos phi >= 0.1), |da'| %.1e (%.1e), %.3f residuals per element solved; %zu rings "
      "compared across kernels and bounds; %zu elements of phase two solved alone as "
      "in their rings (at most %zu of a ring)\n",
      ys_momentum_name(mom), tl.solved, tl.n, tl.solved_brake, tl.n_brake, tl.worst, tl.worst_a,
      tl.worst_a_wc, tl.worst_ap, tl.worst_ap_wc, (double)tl.iters / (double)tl.n_iter, compared,
      n_alone, most_queued);
  /* phase two was exercised: many elements took more than one iteration,
   * and some ring queued more of them than a block has lanes (8), so that
   * lanes took new elements as others finished */
  assert_true(n_alone >= 50);
  assert_true(most_queued > 8);
  /* Every solved element against Brent's root (to 1e-13 rad): the roots
   * within the element tolerance, the inductions within 5e-10 for phi
   * between 5.8 and 84 deg (sin phi cos phi >= 0.1), and a within 1e-9, a'
   * within 1e-7 everywhere (the plain rule's own worst a' is 6e-8, next to
   * phi = pi/2), whether an element took its last step without a residual
   * at its end (YS__KTAKE) or not. */
  assert_true(tl.worst <= 2e-11);
  assert_true(tl.worst_a <= 1e-9);
  assert_true(tl.worst_a_wc <= 5e-10);
  assert_true(tl.worst_ap <= 1e-7);
  assert_true(tl.worst_ap_wc <= 5e-10);
  /* ... and the skewed closures' elements took such steps: on these rings
   * the plain rule alone needs 1.20 (Heck's), 1.23-1.25 (unified) and 1.46
   * (Glauert's) residuals per element, the take 1.10, 1.11-1.12 and 1.25 */
  assert_true((double)tl.iters <= (mom == YS_MOMENTUM_GLAUERT ? 1.35 : 1.15) * (double)tl.n_iter);
  /* Of a running rotor's elements all but a few in a thousand; the rest of
   * the random set (tip-speed ratios up to 30, where Glauert's continuation
   * puts many roots into the propeller brake, and below 2) may go to the
   * bracketing solver, which the comparison above covers. */
  assert_true((double)tl.solved >= 0.995 * (double)tl.n);
  /* The tables hold the propeller brake where the momentum region has no
   * root: Glauert's high tip-speed ratios put many roots there, and the
   * kernel solves nearly all of them (the others, next to the momentum
   * region's end, are bracketed). */
  if (mom == YS_MOMENTUM_GLAUERT) {
    assert_true(tl.n_brake >= 20);
    assert_true((double)tl.solved_brake >= 0.9 * (double)tl.n_brake);
  }
  kf_setup_fini(&K);
}

static void kfamily_kernels_builtin(void **s)
{
  (void)s;
  check_kfamily(T_BUILTIN, YS_MOMENTUM_HECK);
  check_kfamily(T_BUILTIN, YS_MOMENTUM_UNIFIED);
  check_kfamily(T_BUILTIN, YS_MOMENTUM_GLAUERT);
}

static void kfamily_kernels_nrel(void **s)
{
  (void)s;
  check_kfamily(T_NREL, YS_MOMENTUM_UNIFIED);
}

/* A sector work keeps the propeller-brake test's bracket-end parts per
 * element (sector.c), valid while the skews, the pitch and the element
 * options stay. After every call of a sequence that changes one of them at
 * a time, each part it holds equals the residual's parts computed afresh
 * for the state of that call, bit for bit, and the loads equal a new work's. */
static void brake_ends_kept(void **s)
{
  (void)s;
  fixture f;
  fixture_init_model(&f, T_BUILTIN, 0, 0, M_NORMAL);
  const size_t nr = ys_rotor_n_radial(f.rotor), nt = ys_rotor_n_azimuth(f.rotor);
  double *field = malloc(ys_rotor_field_len(f.rotor) * sizeof(double));
  ys_profile p = ys_profile_power_law(0.2, 15.0 * DEG);
  ys_sector_work *kept;
  assert_int_equal(ys_sector_work_create(f.rotor, &kept), YS_OK);
  const double u = 8.0, pitch0 = ys_rotor_pitch(f.rotor);
  /* each case changes one thing from the one before: the skews, tip loss,
   * back, drag, hub loss, wake rotation, all back, the pitch, the closure */
  enum { NC = 10 };
  static const int moms[NC] = {YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT,
                               YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT,
                               YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT, YS_MOMENTUM_GLAUERT,
                               YS_MOMENTUM_NORMAL};
  static const double yaws[NC] = {30.0,  -20.0, -20.0, -20.0, -20.0,
                                  -20.0, -20.0, -20.0, -20.0, -20.0};
  static const double pitches[NC] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -2.0, -2.0};
  static const int tips[NC] = {1, 1, 0, 1, 1, 1, 1, 1, 1, 1};
  static const int drags[NC] = {1, 1, 1, 1, 0, 0, 0, 1, 1, 1};
  static const int hubs[NC] = {1, 1, 1, 1, 1, 0, 0, 1, 1, 1};
  static const int tangs[NC] = {1, 1, 1, 1, 1, 1, 0, 1, 1, 1};
  const double ends[4] = {YS__KPHI_EPS, 0.5 * M_PI, -0.25 * M_PI, -YS__KPHI_EPS};
  size_t checked = 0, calls = 0, in_case[NC] = {0};
  for (int c = 0; c < NC; c++) {
    ys_bem_options bo = f.m.bem;
    bo.momentum = moms[c];
    bo.tip_loss = tips[c];
    bo.drag = drags[c];
    bo.hub_loss = hubs[c];
    bo.tangential = tangs[c];
    double skew;
    assert_int_equal(ys_rotor_field_sector(f.rotor, &p, yaws[c] * DEG, field, &skew), YS_OK);
    const double pitch = pitch0 + pitches[c] * DEG;
    const ys__umm_table *umm = ys__kclosure_table(moms[c]);
    for (double tsr = 4.0; tsr <= 40.0; tsr *= 1.25, calls++) {
      const double om = tsr * u / f.t.r_tip;
      ys_sector_work *fresh;
      assert_int_equal(ys_sector_work_create(f.rotor, &fresh), YS_OK);
      ys_loads l0, l1;
      assert_int_equal(ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &bo,
                                             YS_SKEW_PITT_PETERS, kept, &l0),
                       YS_OK);
      assert_int_equal(ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &bo,
                                             YS_SKEW_PITT_PETERS, fresh, &l1),
                       YS_OK);
      assert_memory_equal(&l0.torque, &l1.torque, sizeof(double));
      assert_memory_equal(&l0.thrust, &l1.thrust, sizeof(double));
      ys_sector_work_destroy(fresh);
      const uint8_t *ok;
      const double *kp = ys__sector_work_ends(kept, &ok);
      for (size_t j = 0; j < nr; j++) {
        ys__kstation ks;
        ys__station_kernel(&f.rotor->st[j], pitch, &ks);
        const int hub = ys__khub_on(&ks, bo.hub_loss);
        for (size_t k = 0; k < nt; k++) {
          const size_t e = j * nt + k;
          if (!ok[e])
            continue;
          ys__kmom km = {0};
          ys__kmom_prep(field[2 * nr * nt + e], &km);
          for (int q = 0; q < 4; q++) {
            double c1, c2, a, ap;
            ys__kresid_m(&ks, bo.drag, bo.tangential, bo.tip_loss, hub, bo.momentum, &km, umm,
                         ends[q], &c1, &c2, &a, &ap);
            assert_memory_equal(&kp[YS__KENDS * e + q], &c1, sizeof(c1));
            assert_memory_equal(&kp[YS__KENDS * e + 4 + q], &c2, sizeof(c2));
          }
          checked++;
          in_case[c]++;
        }
      }
    }
  }
  for (int c = 0; c < NC; c++)
    print_message("case %d: %zu element ends checked\n", c, in_case[c]);
  print_message("%zu calls with a kept work: the loads of a new one, and %zu element ends kept, "
                "each as computed afresh\n",
                calls, checked);
  /* Glauert's closure put elements into the brake test in every case (the
   * normal one's, in none here: it only shows that nothing kept survived) */
  for (int c = 0; c < NC; c++)
    if (moms[c] == YS_MOMENTUM_GLAUERT)
      assert_true(in_case[c] > 1000);
  ys_sector_work_destroy(kept);
  free(field);
  fixture_fini(&f);
}

/* The band where a station's momentum roots give way to propeller-brake
 * roots (Glauert's closure, high tip-speed ratio, skews next to zero, whose
 * skew node s2 = 0 still holds a momentum root while s2 = 1/128 holds a
 * brake root): every kernel's root is the bracketing solver's, in the same
 * bracket, on a sweep of V_y across the band at skews 1e-4 .. 4e-4. */
static void kfamily_brake_band_nrel(void **s)
{
  (void)s;
  kf_setup K;
  kf_setup_init(&K, T_NREL, YS_MOMENTUM_GLAUERT);
  const size_t n_r = ys_rotor_n_radial(K.f.rotor);
  const size_t j = 36 < n_r ? 36 : n_r - 1;
  ys__kstation ks;
  ys__station_kernel(&K.f.rotor->st[j], K.pitch, &ks);
  static const char *const names[] = {"generic", "avx2", "avx512"};
  kf_tally tl = {0};
  for (int sweep = 0; sweep < 40; sweep++) {
    kf_ring g;
    for (int k = 0; k < KF_NT; k++) {
      g.vx[k] = 9.53;
      g.vy[k] = 236.0 + 0.5 * (double)sweep + 0.3 * (double)k / KF_NT;
      g.s2[k] = 1e-4 + 3e-4 * (double)k / (KF_NT - 1);
      ys__kmom_prep(g.s2[k], &g.km[k]);
    }
    double phi[3][KF_NT], a[3][KF_NT], ap[3][KF_NT];
    int32_t todo[3][KF_NT], it[3][KF_NT];
    ys__kring_state st[KF_NT];
    int first = -1;
    for (int v = 0; v < 3; v++) {
      if (!ys_kernel_available(names[v]))
        continue;
      kf_solve(&K, j, &ks, ys__kernel_by_name(names[v]), &g, 0, KF_NT, NULL, phi[v], a[v], ap[v],
               todo[v], it[v], st);
      if (first < 0) {
        first = v;
        continue;
      }
      assert_memory_equal(phi[v], phi[first], sizeof(phi[0]));
      assert_memory_equal(todo[v], todo[first], sizeof(todo[0]));
    }
    kf_against_brent(K.f.rotor, j, &K.bcfg, &K.bs, &g, phi[first], a[first], ap[first], todo[first],
                     it[first], &tl);
  }
  print_message("glauert band, NREL 5 MW station %zu: %zu propeller-brake roots of %zu by the "
                "kernel (%zu by Brent), worst |dphi| %.1e\n",
                j, tl.solved_brake, (size_t)(40 * KF_NT), tl.n_brake, tl.worst);
  /* the sweep crosses the band: both kinds of root occur */
  assert_true(tl.n_brake > 0 && tl.n_brake < (size_t)(40 * KF_NT));
  kf_setup_fini(&K);
}

/* A family's skew nodes are made, and their nodes built, on first use: in
 * whatever order and from whichever thread, the same bits. Rotor a builds
 * chosen skew nodes of every fifth station over a band of u front to back,
 * rotor b the same in reverse order of skew node and chunk, rotor c from four
 * threads at once; phi, dphi and both derivatives in s2 compare bitwise. */
typedef struct kf_thread {
  const ys__kfamily *fams;
  size_t n;
  unsigned seed;
} kf_thread;

static const int32_t KF_NODES[] = {0, 1, 7, 8, 31};
enum { KF_NN = 5 };

static void *kf_thread_main(void *arg)
{
  kf_thread *t = arg;
  for (int rep = 0; rep < 60; rep++)
    for (size_t j = 0; j < t->n; j += 5) {
      t->seed = t->seed * 1103515245u + 12345u;
      const int32_t q = KF_NODES[(t->seed >> 8) % KF_NN];
      const int64_t m = 512 + (int64_t)(t->seed >> 12) % 1024;
      ys__kfamily_ensure(&t->fams[j], q, q, m - 30, m + 30);
    }
  for (size_t j = 0; j < t->n; j += 5)
    for (int q = 0; q < KF_NN; q++)
      ys__kfamily_ensure(&t->fams[j], KF_NODES[q], KF_NODES[q], 512, 1536);
  return NULL;
}

static void kfamily_order(void **s)
{
  (void)s;
  fixture fa, fb, fc;
  fixture_init_model(&fa, T_BUILTIN, 0, 0, M_DEFAULT);
  fixture_init_model(&fb, T_BUILTIN, 0, 0, M_DEFAULT);
  fixture_init_model(&fc, T_BUILTIN, 0, 0, M_DEFAULT);
  const ys__kcfg cfg = {
      .drag = 1, .tangential = 1, .tip_loss = 1, .hub_loss = 1, .momentum = YS_MOMENTUM_UNIFIED};
  const double pitch = ys_rotor_pitch(fa.rotor);
  const ys__kfamily *ta = ys__rotor_families_get(fa.rotor, pitch, &cfg);
  const ys__kfamily *tb = ys__rotor_families_get(fb.rotor, pitch, &cfg);
  const ys__kfamily *tc = ys__rotor_families_get(fc.rotor, pitch, &cfg);
  assert_non_null(ta);
  assert_non_null(tb);
  assert_non_null(tc);
  const size_t nr = ys_rotor_n_radial(fa.rotor);
  kf_thread th[4];
  pthread_t tid[4];
  for (int i = 0; i < 4; i++) {
    th[i] = (kf_thread){.fams = tc, .n = nr, .seed = 77u + 104729u * (unsigned)i};
    assert_int_equal(pthread_create(&tid[i], NULL, kf_thread_main, &th[i]), 0);
  }
  for (size_t j = 0; j < nr; j += 5) {
    for (int q = 0; q < KF_NN; q++)
      assert_int_equal(ys__kfamily_ensure(&ta[j], KF_NODES[q], KF_NODES[q], 512, 1536), YS_OK);
    for (int q = KF_NN - 1; q >= 0; q--)
      for (int64_t m = 1536; m >= 512; m -= YS__KCHUNK)
        assert_int_equal(ys__kfamily_ensure(&tb[j], KF_NODES[q], KF_NODES[q], m, m), YS_OK);
  }
  for (int i = 0; i < 4; i++)
    assert_int_equal(pthread_join(tid[i], NULL), 0);
  size_t n_ok = 0, n_nodes = 0;
  for (size_t j = 0; j < nr; j += 5)
    for (int q = 0; q < KF_NN; q++) {
      const size_t at = (size_t)KF_NODES[q] * (size_t)ta[j].nn;
      for (int64_t m = 512; m <= 1536; m++) {
        n_nodes++;
        n_ok += ta[j].ok[at + m];
        for (int v = 0; v < 2; v++) {
          const ys__kfamily *o = v ? &tc[j] : &tb[j];
          assert_int_equal(ta[j].ok[at + m], o->ok[at + m]);
          assert_memory_equal(&ta[j].phi[at + m], &o->phi[at + m], sizeof(double));
          assert_memory_equal(&ta[j].dphi[at + m], &o->dphi[at + m], sizeof(double));
          assert_memory_equal(&ta[j].dphis[at + m], &o->dphis[at + m], sizeof(double));
          assert_memory_equal(&ta[j].dsu[at + m], &o->dsu[at + m], sizeof(double));
        }
      }
    }
  print_message("%zu of %zu family nodes with a root, the same bits in every order\n", n_ok,
                n_nodes);
  assert_true(n_ok > n_nodes / 2);
  fixture_fini(&fa);
  fixture_fini(&fb);
  fixture_fini(&fc);
}

/* The momentum balance of one uniform actuator disk (no tip loss) for every
 * closure, against the papers' closed forms and independent solutions:
 *  - normal: a = k / (1 + k) whatever the yaw, C_T = 4 a (1 - a) cos^2;
 *  - heck: C_T = 4 a (1 - a) / (1 + (1 - a)^2 sin^2 / 4) (Heck et al. 2023),
 *    and a from a direct fixed-point solution of their three equations (in
 *    Python, 20000 damped sweeps) to 1e-12; no skew: the normal closure;
 *  - glauert: C_T = 4 a cos sqrt(cos^2 (1 - a)^2 + sin^2) below a_c, and the
 *    elements' four Newton steps within 3e-16 (a few ulp) of the root
 *    solved to convergence, over skews s2 = 0 .. 0.999 and loadings up to
 *    the branch k = k_c (as fractions of it, so that every skew reaches
 *    it);
 *  - unified: the tabulated form within 2e-6 of the five equations over
 *    C_T' 0.1-12 and yaw 0-40 deg; the equations' solution within 1e-3 of an
 *    independent one (the reference code's algorithm in Python, which reads
 *    the near-wake pressure bilinearly where yawsweep reads it by a bicubic
 *    spline); below Heck's induction at moderate and high thrust (the
 *    near-wake pressure deficit), equal to it at no thrust. */
static void momentum_disk(void **s)
{
  (void)s;
  const double deg = M_PI / 180.0;
  double a, ct, gworst = 0.0;
  for (double g = 0.0; g <= 40.0; g += 10.0) {
    const double c = cos(g * deg), sn = sin(g * deg);
    assert_int_equal(ys_momentum_disk(YS_MOMENTUM_NORMAL, 2.0, g * deg, 0, &a, &ct), YS_OK);
    ys_assert_near(a, 1.0 / 3.0, 1e-15);
    ys_assert_near(ct, 4.0 * a * (1.0 - a) * c * c, 1e-14);
    for (double ctp = 0.25; ctp <= 2.5; ctp += 0.25) {
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_HECK, ctp, g * deg, 0, &a, &ct), YS_OK);
      const double b = 1.0 - a;
      ys_assert_near(ct, 4.0 * a * b / (1.0 + 0.25 * b * b * sn * sn), 1e-13);
      if (g == 0.0)
        ys_assert_near(a, ctp / (4.0 + ctp), 1e-15);
      double ae, ce;
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_GLAUERT, ctp, g * deg, 1, &ae, &ce), YS_OK);
      if (ae <= 0.4)
        ys_assert_near(ce, 4.0 * ae * c * sqrt(c * c * (1.0 - ae) * (1.0 - ae) + sn * sn), 1e-13);
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_GLAUERT, ctp, g * deg, 0, &a, &ct), YS_OK);
      gworst = fmax(gworst, fabs(a - ae));
    }
  }
  /* the elements' form over the whole skew range, to the branch */
  size_t n_g = 0;
  for (double s2 = 0.0; s2 <= 0.9995; s2 += s2 < 0.95 ? 0.025 : 0.007) {
    ys__kmom m;
    ys__kmom_prep(s2, &m);
    const double yaw = asin(sqrt(s2));
    for (double f = 1e-4; f < 1.0; f = f < 0.9 ? f * 1.3 : 1.0 - 0.1 * (1.0 - f)) {
      const double k = f * m.gl_kc;
      double ae, ce;
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_GLAUERT, 4.0 * k, yaw, 1, &ae, &ce), YS_OK);
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_GLAUERT, 4.0 * k, yaw, 0, &a, &ct), YS_OK);
      if (ae > 0.4)
        continue;
      gworst = fmax(gworst, fabs(a - ae));
      n_g++;
      if (f > 1.0 - 1e-9)
        break;
    }
  }
  print_message("glauert: the elements' Newton steps within %.2e of the exact root (%zu disks)\n",
                gworst, n_g);
  assert_true(n_g > 1000);
  assert_true(gworst <= 3e-16);
  static const struct {
    double ctp, yaw, a;
  } heck[] = {{2.0, 30.0, 0.279112997163762},
              {1.0, 20.0, 0.183711635904096},
              {0.5, 40.0, 0.073946139444683}};
  for (size_t i = 0; i < sizeof(heck) / sizeof(heck[0]); i++) {
    assert_int_equal(
        ys_momentum_disk(YS_MOMENTUM_HECK, heck[i].ctp, heck[i].yaw * deg, 0, &a, NULL), YS_OK);
    ys_assert_near(a, heck[i].a, 1e-12);
  }
  static const struct {
    double ctp, yaw, a;
  } umm[] = {{2.0, 0.0, 0.3314074004},
             {4.0, 0.0, 0.4851277116},
             {2.0, 30.0, 0.2782167543},
             {1.0, 20.0, 0.1836596063},
             {8.0, 20.0, 0.5998319930}};
  for (size_t i = 0; i < sizeof(umm) / sizeof(umm[0]); i++) {
    assert_int_equal(
        ys_momentum_disk(YS_MOMENTUM_UNIFIED, umm[i].ctp, umm[i].yaw * deg, 1, &a, NULL), YS_OK);
    print_message(
        "unified C_T' %g yaw %g: a %.10f (the reference algorithm, bilinear p_NL: %.10f)\n",
        umm[i].ctp, umm[i].yaw, a, umm[i].a);
    ys_assert_near(a, umm[i].a, 1e-3);
  }
  double worst = 0.0;
  for (double g = 0.0; g <= 40.0; g += 5.0)
    for (double ctp = 0.1; ctp <= 12.0; ctp *= 1.37) {
      double ae, at, ah;
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_UNIFIED, ctp, g * deg, 1, &ae, NULL), YS_OK);
      assert_int_equal(ys_momentum_disk(YS_MOMENTUM_UNIFIED, ctp, g * deg, 0, &at, NULL), YS_OK);
      worst = fmax(worst, fabs(at - ae));
      /* pure Heck (below a_c its closure is the cubic itself) */
      if (ctp <= 1.5) {
        assert_int_equal(ys_momentum_disk(YS_MOMENTUM_HECK, ctp, g * deg, 0, &ah, NULL), YS_OK);
        assert_true(ae <= ah + 1e-9);
      }
    }
  print_message("unified: the elements' table within %.2e of the five equations\n", worst);
  assert_true(worst < 2e-6);
  assert_int_equal(ys_momentum_disk(YS_MOMENTUM_UNIFIED, 0.0, 0.2, 1, &a, NULL), YS_OK);
  assert_true(a == 0.0);
  assert_int_equal(ys_momentum_disk(YS_MOMENTUM_HECK, -1.0, 0.0, 0, &a, NULL), YS_ERR_INVAL);
  assert_int_equal(ys_momentum_disk(7, 1.0, 0.0, 0, &a, NULL), YS_ERR_INVAL);
  assert_int_equal(ys_momentum_disk(YS_MOMENTUM_HECK, 1.0, M_PI / 2, 0, &a, NULL), YS_ERR_INVAL);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(kfamily_kernels_builtin), cmocka_unit_test(kfamily_kernels_nrel),
    cmocka_unit_test(kfamily_brake_band_nrel), cmocka_unit_test(brake_ends_kept),
    cmocka_unit_test(kfamily_order),           cmocka_unit_test(momentum_disk),
};

YS_TEST_MAIN(tests)
