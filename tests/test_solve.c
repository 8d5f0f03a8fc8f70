/* test_solve.c: the torque balance and the BEM: convergence in resolution,
 * a published BEM C_p, the sector BEM on an aligned rotor against the
 * axisymmetric one, the balance against a bracketing check, the fast path
 * against the NLopt paths (one solver truth), and the solvers' failure
 * statuses. Runs on the built-in turbine and on the NREL 5 MW read from
 * ../shared/reference. */
#include <math.h>
#include <stdlib.h>

#include "ys_test.h"
#include "ys_test_model.h"

#include "yawsweep/inflow.h"
#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"

/* Convergence: the default resolution is within 1e-4 in P_r of a resolution
 * four times finer in both directions, for the paper's model and for the
 * default (on fewer points: the fine sector BEM is 16 times the work). */
static void check_convergence_model(which_turbine w, which_model wm)
{
  fixture lo, hi;
  fixture_init_model(&lo, w, 0, 0, wm);
  fixture_init_model(&hi, w, 4 * YS_DEFAULT_N_RADIAL, 4 * YS_DEFAULT_N_AZIMUTH, wm);
  /* The same turbine at both resolutions: where K_0 comes from the design
   * point it was resolved at each fixture's own resolution. */
  hi.t.k0 = lo.t.k0;
  hi.t.tsr_opt = lo.t.tsr_opt;
  ys_rotor_destroy(hi.rotor);
  assert_int_equal(ys_rotor_create(&hi.t, hi.m.n_radial, hi.m.n_azimuth, &hi.rotor), YS_OK);
  const double prof[][2] = {{0.3, 30.0}, {-0.3, 30.0}, {0.0, 0.0}};
  const int full = wm == M_PAPER;
  double worst = 0.0;
  for (size_t i = 0; i < (full ? 3u : 2u); i++) {
    ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
    points ql = points_open(&lo, &p), qh = points_open(&hi, &p);
    for (double yaw = -30.0; yaw <= 30.0; yaw += full ? 10.0 : 20.0) {
      for (double k = 0.8; k <= 1.21; k += 0.4) {
        const double e =
            fabs(point_at(&ql, yaw, k).power_ratio - point_at(&qh, yaw, k).power_ratio);
        if (e > worst)
          worst = e;
      }
    }
    points_close(&ql);
    points_close(&qh);
  }
  print_message("%s: max |P_r(%d x %d) - P_r(%d x %d)| = %.3e\n", MODEL_NAME[wm],
                YS_DEFAULT_N_RADIAL, YS_DEFAULT_N_AZIMUTH, 4 * YS_DEFAULT_N_RADIAL,
                4 * YS_DEFAULT_N_AZIMUTH, worst);
  assert_true(worst < 1e-4);
  fixture_fini(&lo);
  fixture_fini(&hi);
}

static void check_convergence(which_turbine w)
{
  check_convergence_model(w, M_PAPER);
  check_convergence_model(w, M_DEFAULT);
}

static void convergence_builtin(void **s)
{
  (void)s;
  check_convergence(T_BUILTIN);
}
static void convergence_nrel(void **s)
{
  (void)s;
  check_convergence(T_NREL);
}

/* NREL 5 MW, uniform 8 m/s, TSR 7.55, pitch 0, momentum induction: C_p
 * within 0.01 of the 0.48 that published BEM codes give, for the
 * axisymmetric BEM and for the sector BEM (the same thing on an aligned,
 * uniform rotor). Evaluated as those codes do (loads at the blade nodes,
 * trapezoid with zero load at hub and tip) and on their blade: the
 * aerodynamic-centre offsets of the AeroDyn file (BlCrvAC, BlSwpAC, up to
 * 0.57 m), which those codes leave out, are set to 0 here (the full
 * geometry models them: they add 0.4-0.6 % to C_p, mostly the rotation's
 * normal wind on the swept, coned elements); the converged midpoint value
 * is printed for the README. */
static void cp_bem_nrel(void **s)
{
  (void)s;
  ys_turbine t;
  load_turbine(T_NREL, &t);
  assert_int_equal(ys_turbine_curved(&t), 1);
  for (size_t i = 0; i < t.n_nodes; i++)
    t.node_prebend[i] = t.node_sweep[i] = t.node_crvang[i] = 0.0;
  const ys_induction_kind kinds[] = {YS_INDUCTION_BEM, YS_INDUCTION_SECTOR};
  for (size_t ik = 0; ik < 2; ik++) {
    ys_model m;
    ys_model_default(&m);
    set_model(&m, kinds[ik] == YS_INDUCTION_BEM ? M_BEM : M_SECTOR);
    m.u_hub = 8.0;
    m.pitch = 0.0;
    const double tsr = 7.55;
    ys_profile p = ys_profile_power_law(0.0, 0.0);
    double cp[2];
    for (int conv = 0; conv < 2; conv++) {
      ys_rotor *r = NULL;
      if (conv == 0)
        assert_int_equal(ys_rotor_create_at_nodes(&t, 8, &r), YS_OK);
      else
        assert_int_equal(ys_rotor_create(&t, 256, 8, &r), YS_OK);
      m.n_radial = ys_rotor_n_radial(r);
      m.n_azimuth = ys_rotor_n_azimuth(r);
      ys_case *c = NULL;
      /* K_0 does not enter a fixed-speed evaluation; any positive value. */
      assert_int_equal(ys_case_create(r, 2.1e6, &m, &p, &c, NULL), YS_OK);
      ys_state st;
      assert_int_equal(ys_case_eval(c, 0.0, tsr * m.u_hub / t.r_tip, &st), YS_OK);
      cp[conv] = st.cp;
      ys_case_destroy(c);
      ys_rotor_destroy(r);
    }
    print_message("%s: C_p(7.55): at the blade nodes %.4f, converged midpoint (256 elements) "
                  "%.4f\n",
                  kinds[ik] == YS_INDUCTION_BEM ? "bem" : "sector", cp[0], cp[1]);
    ys_assert_near(cp[0], 0.48, 0.01);
  }
  ys_turbine_free(&t);
}

/* The NLopt torque balance agrees with a bracketing check: the residual
 * T_aero - K Omega^2 changes sign from + to - across the answer. */
static void check_bracket(which_turbine w)
{
  fixture f;
  fixture_init(&f, w, 0, 0);
  const double prof[][2] = {{0.3, 30.0}, {-0.3, 30.0}, {0.0, 0.0}};
  for (size_t i = 0; i < 6; i++) {
    f.m.solver = i < 3 ? YS_SOLVER_REFERENCE : YS_SOLVER_FAST;
    ys_profile p = ys_profile_power_law(prof[i % 3][0], prof[i % 3][1] * DEG);
    ys_case *c = NULL;
    assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c, NULL), YS_OK);
    for (double yaw = -30.0; yaw <= 30.0; yaw += 15.0) {
      for (double k = 0.7; k <= 1.31; k += 0.3) {
        const double K = k * f.t.k0;
        ys_point pt;
        assert_int_equal(ys_case_point(c, yaw * DEG, K, &pt), YS_OK);
        assert_int_equal(pt.info.status, YS_OK);
        if (f.m.solver == YS_SOLVER_REFERENCE)
          assert_true(pt.info.nlopt_result > 0); /* NLopt said why it stopped */
        const double om = pt.yawed.omega, eps = 1e-6;
        ys_state lo, hi;
        assert_int_equal(ys_case_eval(c, yaw * DEG, om * (1 - eps), &lo), YS_OK);
        assert_int_equal(ys_case_eval(c, yaw * DEG, om * (1 + eps), &hi), YS_OK);
        const double rlo = lo.torque - K * lo.omega * lo.omega;
        const double rhi = hi.torque - K * hi.omega * hi.omega;
        assert_true(rlo > 0.0);
        assert_true(rhi < 0.0);
      }
    }
    ys_case_destroy(c);
  }
  fixture_fini(&f);
}

static void torque_balance_bracket_builtin(void **s)
{
  (void)s;
  check_bracket(T_BUILTIN);
}
static void torque_balance_bracket_nrel(void **s)
{
  (void)s;
  check_bracket(T_NREL);
}

/* A gain so high that no tip-speed ratio balances it is reported as no
 * root, with NAN ratios, never as a number that looks valid (on the
 * region-2 law: the full controller holds such a rotor at its minimum
 * speed, test_envelope.c). */
static void torque_balance_no_root(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, 16, 16);
  f.m.controller = YS_CONTROLLER_REGION2;
  ys_profile p = ys_profile_power_law(0.0, 0.0);
  ys_case *c = NULL;
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c, NULL), YS_OK);
  ys_point pt;
  assert_int_equal(ys_case_point(c, 10 * DEG, 1e6 * f.t.k0, &pt), YS_ERR_NO_ROOT);
  assert_int_equal(pt.info.status, YS_ERR_NO_ROOT);
  assert_true(isnan(pt.power_ratio));
  assert_non_null(strstr(pt.info.reason, "no root"));
  assert_int_equal(ys_case_point(c, 95 * DEG, f.t.k0, &pt), YS_ERR_RANGE);
  assert_int_equal(ys_case_point(c, NAN, f.t.k0, &pt), YS_ERR_NONFINITE);
  ys_case_destroy(c);
  fixture_fini(&f);
}

/* The solver's failure reasons: an evaluation limit too small to converge,
 * and a non-finite inflow, each reported with its status and NAN values. */
static void solver_failure_statuses(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, 16, 16);
  ys_profile p = ys_profile_power_law(0.2, 10 * DEG);
  ys_case *c = NULL;
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c, NULL), YS_OK);
  ys_case_destroy(c);
  f.m.maxeval = 10;
  f.m.xtol_rel = 1e-15;
  f.m.solver = YS_SOLVER_NELDERMEAD;
  ys_solve_info ri;
  /* 10 Nelder-Mead steps inside the 3 % bracket cannot reach the residual
   * tolerance (measured: 2.1e-4; BOBYQA gets to 1e-8 in 10). */
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c, &ri), YS_ERR_MAXEVAL);
  assert_null(c);
  assert_int_equal(ri.status, YS_ERR_MAXEVAL);
  assert_int_equal(ri.nlopt_result, 5 /* NLOPT_MAXEVAL_REACHED */);
  assert_non_null(strstr(ri.reason, "evaluation limit"));
  f.m.maxeval = 200;
  ys_profile bad = ys_profile_power_law(NAN, 0.0);
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &bad, &c, &ri), YS_ERR_NONFINITE);
  assert_int_equal(ri.status, YS_ERR_NONFINITE);
  fixture_fini(&f);
}

/* The fast path (cached torque curve + secant) agrees with the reference
 * path (each point on its own, NLopt on the squared residual) to 1e-6 in
 * P_r over the benchmark grid, and needs far fewer evaluations; for the
 * paper's model and (on fewer points) the default. */
static void check_fast_vs_reference_model(which_turbine w, which_model wm)
{
  fixture f;
  fixture_init_model(&f, w, 0, 0, wm);
  const double prof[][2] = {{-0.3, 0.0}, {0.0, 30.0}, {0.3, 30.0}, {0.3, -20.0}};
  const double gains[] = {0.7, 0.85, 1.0, 1.15, 1.3};
  const int full = wm == M_PAPER;
  double worst = 0.0;
  long ev[2] = {0, 0}, n = 0;
  for (size_t i = 0; i < (full ? 4u : 2u); i++) {
    ys_profile p =
        ys_profile_power_law(prof[i + (full ? 0 : 2)][0], prof[i + (full ? 0 : 2)][1] * DEG);
    ys_case *c[2];
    for (int m = 0; m < 2; m++) {
      f.m.solver = m ? YS_SOLVER_REFERENCE : YS_SOLVER_FAST;
      assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c[m], NULL), YS_OK);
    }
    for (double yaw = -30.0; yaw <= 30.0; yaw += full ? 5.0 : 10.0) {
      for (size_t g = 0; g < 5; g += full ? 1 : 2) {
        ys_point pt[2];
        for (int m = 0; m < 2; m++) {
          assert_int_equal(ys_case_point(c[m], yaw * DEG, gains[g] * f.t.k0, &pt[m]), YS_OK);
          ev[m] += pt[m].info.n_eval;
        }
        n++;
        const double e = fabs(pt[0].power_ratio - pt[1].power_ratio);
        if (e > worst)
          worst = e;
        ys_assert_near(pt[0].thrust_ratio, pt[1].thrust_ratio, 1e-6);
      }
    }
    ys_case_destroy(c[0]);
    ys_case_destroy(c[1]);
  }
  print_message("%s: fast vs reference over %ld points: max |dP_r| %.2e; torque evaluations per "
                "point: fast %.2f, reference %.2f\n",
                MODEL_NAME[wm], n, worst, (double)ev[0] / (double)n, (double)ev[1] / (double)n);
  assert_true(worst < 1e-6);
  assert_true(ev[0] * 3 < ev[1]);
  fixture_fini(&f);
}

static void check_fast_vs_reference(which_turbine w)
{
  const which_model models[] = {M_PAPER, M_DEFAULT, M_NORMAL, M_HECK, M_GLAUERT};
  for (size_t i = 0; i < sizeof(models) / sizeof(models[0]); i++)
    check_fast_vs_reference_model(w, models[i]);
}

static void fast_matches_reference_builtin(void **s)
{
  (void)s;
  check_fast_vs_reference(T_BUILTIN);
}
static void fast_matches_reference_nrel(void **s)
{
  (void)s;
  check_fast_vs_reference(T_NREL);
}

/* One solver truth: the fast path and the NLopt path (BOBYQA) bracket the
 * same root by the same rule and agree to 1e-6 in P_r and F_r with the same
 * status everywhere, from a gain of 0.02 to 5 and yaw up to 85 deg, for the
 * paper's model and the default. Nelder-Mead, the paper's fminsearch, may
 * stop at a local minimum of the squared residual where the stalled torque
 * curve is not monotone in the bracket: it then says so (a failed status),
 * and where it succeeds it agrees too. At 32 x 16 to keep the 2 x 88 x 3
 * solves short; the rule does not depend on the resolution. */
static void check_solver_parity(which_turbine w)
{
  const which_model models[] = {M_PAPER, M_DEFAULT, M_NORMAL};
  const double ks[] = {0.02, 0.5, 3.2, 5.0};
  for (size_t im = 0; im < 3; im++) {
    fixture f;
    fixture_init_model(&f, w, 32, 16, models[im]);
    const double prof[][2] = {{0.0, 0.0}, {0.2, 20.0}};
    int n = 0, nm_failed = 0, failed = 0;
    for (size_t i = 0; i < 2; i++) {
      ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
      ys_case *c[3];
      for (int sv = 0; sv < 3; sv++) {
        f.m.solver = (ys_solver_method)sv;
        assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c[sv], NULL), YS_OK);
      }
      for (double yaw = -85.0; yaw <= 85.0; yaw += 17.0)
        for (size_t ik = 0; ik < 4; ik++) {
          ys_point pt[3];
          for (int sv = 0; sv < 3; sv++)
            (void)ys_case_point(c[sv], yaw * DEG, ks[ik] * f.t.k0, &pt[sv]);
          n++;
          if (pt[0].info.status != pt[1].info.status)
            fail_msg("%s yaw %g k %g: fast says %s (%s), BOBYQA %s (%s)", MODEL_NAME[models[im]],
                     yaw, ks[ik], ys_status_name(pt[0].info.status), pt[0].info.reason,
                     ys_status_name(pt[1].info.status), pt[1].info.reason);
          if (pt[0].info.status != YS_OK) {
            failed++;
            assert_true(isnan(pt[0].power_ratio) && isnan(pt[1].power_ratio));
            continue;
          }
          ys_assert_near(pt[0].power_ratio, pt[1].power_ratio, 1e-6);
          ys_assert_near(pt[0].thrust_ratio, pt[1].thrust_ratio, 1e-6);
          assert_int_equal(pt[0].flags, pt[1].flags);
          if (pt[2].info.status == YS_OK)
            ys_assert_near(pt[2].power_ratio, pt[1].power_ratio, 1e-6);
          else
            nm_failed++, assert_true(isnan(pt[2].power_ratio));
        }
      for (int sv = 0; sv < 3; sv++)
        ys_case_destroy(c[sv]);
    }
    print_message("%s: %d points, %d without a balance in range (both paths), Nelder-Mead "
                  "stuck at %d\n",
                  MODEL_NAME[models[im]], n, failed, nm_failed);
    fixture_fini(&f);
  }
}

static void solver_parity_builtin(void **s)
{
  (void)s;
  check_solver_parity(T_BUILTIN);
}
static void solver_parity_nrel(void **s)
{
  (void)s;
  check_solver_parity(T_NREL);
}

/* The sector BEM on an aligned rotor in uniform inflow is the axisymmetric
 * BEM at every azimuth: the same induction per element to the solver's
 * tolerance, and the same torque. */
static void check_sector_is_bem_aligned(which_turbine w)
{
  fixture f;
  fixture_init_model(&f, w, 0, 0, M_SECTOR);
  const size_t nr = ys_rotor_n_radial(f.rotor), nt = ys_rotor_n_azimuth(f.rotor);
  double *field = malloc(ys_rotor_field_len(f.rotor) * sizeof(double));
  double *a = malloc(nr * sizeof(double)), *ap = malloc(nr * sizeof(double));
  ys_profile p = ys_profile_power_law(0.0, 0.0);
  double skew = 1.0;
  assert_int_equal(ys_rotor_field_sector(f.rotor, &p, 0.0, field, &skew), YS_OK);
  assert_true(skew == 0.0);
  ys_sector_work *sw;
  assert_int_equal(ys_sector_work_create(f.rotor, &sw), YS_OK);
  const double pitch = ys_rotor_pitch(f.rotor);
  for (double tsr = 5.0; tsr <= 11.0; tsr += 3.0) {
    const double u = 8.0, om = tsr * u / f.t.r_tip;
    ys_loads ls, lb;
    assert_int_equal(
        ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &f.m.bem, YS_SKEW_NONE, sw, &ls),
        YS_OK);
    assert_int_equal(ys_rotor_bem(f.rotor, tsr, pitch, &f.m.bem, a, ap), YS_OK);
    const double *sa, *sap;
    sa = ys_sector_work_induction(sw, &sap);
    double worst = 0.0;
    for (size_t j = 0; j < nr; j++)
      for (size_t k = 0; k < nt; k++) {
        worst = fmax(worst, fabs(sa[j * nt + k] - a[j]));
        worst = fmax(worst, fabs(sap[j * nt + k] - ap[j]));
      }
    double *field_p = malloc(ys_rotor_field_len(f.rotor) * sizeof(double));
    assert_int_equal(ys_rotor_field(f.rotor, &p, 0.0, field_p), YS_OK);
    assert_int_equal(ys_rotor_loads(f.rotor, field_p, u, om, pitch, a, ap, &lb), YS_OK);
    free(field_p);
    print_message("TSR %g: max |a_sector - a_bem| over %zu x %zu elements %.2e; torque %.12e vs "
                  "%.12e\n",
                  tsr, nr, nt, worst, ls.torque, lb.torque);
    assert_true(worst < 1e-10);
    ys_assert_near(ls.torque / lb.torque, 1.0, 1e-10);
    ys_assert_near(ls.thrust / lb.thrust, 1.0, 1e-10);
  }
  ys_sector_work_destroy(sw);
  free(field);
  free(a);
  free(ap);
  fixture_fini(&f);
}

static void sector_is_bem_aligned_builtin(void **s)
{
  (void)s;
  check_sector_is_bem_aligned(T_BUILTIN);
}
static void sector_is_bem_aligned_nrel(void **s)
{
  (void)s;
  check_sector_is_bem_aligned(T_NREL);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(solver_parity_builtin),
    cmocka_unit_test(solver_parity_nrel),
    cmocka_unit_test(sector_is_bem_aligned_builtin),
    cmocka_unit_test(sector_is_bem_aligned_nrel),
    cmocka_unit_test(fast_matches_reference_builtin),
    cmocka_unit_test(fast_matches_reference_nrel),
    cmocka_unit_test(solver_failure_statuses),
    cmocka_unit_test(convergence_builtin),
    cmocka_unit_test(convergence_nrel),
    cmocka_unit_test(cp_bem_nrel),
    cmocka_unit_test(torque_balance_bracket_builtin),
    cmocka_unit_test(torque_balance_bracket_nrel),
    cmocka_unit_test(torque_balance_no_root),
};

YS_TEST_MAIN(tests)
