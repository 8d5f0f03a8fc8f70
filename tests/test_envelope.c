/* test_envelope.c: the turbine's whole controller (regions 1.5, 2, 2.5 and
 * 3, blade pitch, the cuts) on the built-in turbine, which has an envelope
 * of its own so that none of this needs the reference data; the NREL 5 MW's
 * published power curve where the reference data is there.
 *
 * What is asserted and why:
 * - the aligned and yawed powers are continuous in the wind speed across the
 *   region boundaries (a step of the controller would show as a jump far
 *   above the power curve's own slope);
 * - in region 3, P_r = 1 exactly wherever the yawed rotor at fine pitch and
 *   the pitch loop's speed makes more than the region-3 torque: checked with
 *   ys_case_eval (the aerodynamics alone), not with the controller's code;
 *   where it makes less, P_r < 1 and the yawed rotor is not in region 3;
 * - the pitch rises with the wind speed in region 3, and the yawed rotor
 *   needs less of it than the aligned one;
 * - in region 2 the full controller gives the region-2 law's numbers bit for
 *   bit; region 1.5 holds the minimum speed, region 2.5 the rated speed;
 * - below cut-in the aligned reference fails with YS_ERR_NO_POWER, a yawed
 *   rotor that cannot turn is flagged below_cut_in with zero power; above
 *   cut-out the point is flagged; a pitch range too small for the wind is
 *   flagged pitch_unsolved. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "yawsweep/flags.h"
#include "yawsweep/inflow.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys_test.h"
#include "ys_test_model.h"

#define NR 24
#define NA 12

/* A case at hub wind speed u (shear 0.2, no veer) under the full
 * controller, peak shaving as given; NULL when the aligned reference
 * fails (its status in *rc). */
static ys_case *case_at(const fixture *f, double u, int peak_shaving, int *rc)
{
  ys_model m = f->m;
  m.controller = YS_CONTROLLER_FULL;
  m.peak_shaving = peak_shaving;
  m.u_hub = u;
  const ys_profile p = ys_profile_power_law(0.2, 0.0);
  ys_case *c = NULL;
  ys_solve_info info;
  *rc = ys_case_create(f->rotor, f->t.k0, &m, &p, &c, &info);
  return *rc == YS_OK ? c : NULL;
}

static ys_point point_ok(ys_case *c, double yaw_deg, double k0)
{
  ys_point pt;
  const int rc = ys_case_point(c, yaw_deg * DEG, k0, &pt);
  if (rc != YS_OK)
    fail_msg("yaw %g: %s (%s)", yaw_deg, pt.info.reason, ys_strerror(rc));
  return pt;
}

/* Aligned and yawed (20 deg) power from 3 to 16 m/s in steps of 0.05 m/s:
 * no step between neighbours larger than 1.5 times the largest region-2
 * slope (dP/dU = 3 P / U) allows, and every region met in order. */
static void power_continuous(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  const double du = 0.05, slope = 3.0 * k.rated_power / 11.0;
  double prev[2] = {NAN, NAN}, prev_pr = NAN;
  int seen[4] = {0}, last_region = 0;
  for (double u = 3.0; u <= 16.0 + 1e-9; u += du) {
    int rc;
    ys_case *c = case_at(&f, u, 0, &rc);
    if (c == NULL)
      fail_msg("%.2f m/s: no aligned reference (%s)", u, ys_strerror(rc));
    const ys_point pt = point_ok(c, 20.0, f.t.k0);
    const double pw[2] = {pt.aligned.power, pt.yawed.power};
    for (int i = 0; i < 2; i++) {
      if (isfinite(prev[i]) && fabs(pw[i] - prev[i]) > 1.5 * slope * du)
        fail_msg("%s power jumps by %.0f W between %.2f and %.2f m/s (region %d)",
                 i ? "yawed" : "aligned", pw[i] - prev[i], u - du, u, pt.aligned.region);
      prev[i] = pw[i];
    }
    /* From 5 m/s on, P_r moves at most as fast as a yawed rotor below
     * rated against an aligned one at rated: (3 / U) P_r per m/s, 1.5 times
     * that per step. Near cut-in it is a ratio of two small powers and
     * moves fast (but continuously, as the powers do). */
    if (u >= 5.0 && isfinite(prev_pr) &&
        fabs(pt.power_ratio - prev_pr) > 1.5 * 3.0 / u * du * fmax(prev_pr, 1.0))
      fail_msg("P_r jumps from %.4f to %.4f at %.2f m/s", prev_pr, pt.power_ratio, u);
    prev_pr = pt.power_ratio;
    /* The aligned regions come in order: 1.5, 2, 2.5, 3. */
    const int r = pt.aligned.region;
    assert_true(r == YS_REGION_1_5 || r == YS_REGION_2 || r == YS_REGION_2_5 || r == YS_REGION_3);
    if (r < last_region)
      fail_msg("aligned region %d after %d at %.2f m/s", r, last_region, u);
    last_region = r;
    seen[r == YS_REGION_1_5 ? 0 : r == YS_REGION_2 ? 1 : r == YS_REGION_2_5 ? 2 : 3] = 1;
    ys_case_destroy(c);
  }
  for (int i = 0; i < 4; i++)
    assert_true(seen[i]);
  fixture_fini(&f);
}

/* Region 3: the independent check of P_r = 1, over wind speeds and yaws. */
static void region3_keeps_rated(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  /* rated torque (the built-in turbine holds constant power: the same at
   * the pitch loop's speed, which is its rated speed) */
  const double t3 = k.rated_power / k.pitch_speed;
  static const double winds[] = {12.0, 14.0, 18.0, 24.0}, yaws[] = {10.0, 20.0, 30.0, 45.0};
  int kept = 0, lost = 0;
  for (size_t iu = 0; iu < sizeof(winds) / sizeof(winds[0]); iu++) {
    int rc;
    ys_case *c = case_at(&f, winds[iu], 0, &rc);
    assert_non_null(c);
    assert_int_equal(ys_case_aligned(c)->region, YS_REGION_3);
    for (size_t iy = 0; iy < sizeof(yaws) / sizeof(yaws[0]); iy++) {
      ys_state fine;
      assert_int_equal(ys_case_eval(c, yaws[iy] * DEG, k.pitch_speed, &fine), YS_OK);
      assert_true(fine.pitch == k.fine_pitch);
      const ys_point pt = point_ok(c, yaws[iy], f.t.k0);
      if (fine.torque > t3 * (1.0 + 1e-6)) {
        if (pt.power_ratio != 1.0)
          fail_msg("%g m/s, yaw %g: the yawed rotor makes %.4g N m > %.4g at fine pitch, "
                   "P_r %.17g",
                   winds[iu], yaws[iy], fine.torque, t3, pt.power_ratio);
        assert_int_equal(pt.yawed.region, YS_REGION_3);
        assert_true(pt.yawed.pitch >= k.fine_pitch && pt.yawed.pitch < pt.aligned.pitch);
        assert_true(pt.rotor_speed_ratio == 1.0);
        assert_int_equal(pt.flags & (YS_FLAG_ABOVE_RATED_POWER | YS_FLAG_ABOVE_RATED_SPEED), 0);
        kept++;
      } else if (fine.torque < t3 * (1.0 - 1e-6)) {
        assert_true(pt.power_ratio < 1.0);
        assert_true(pt.yawed.region != YS_REGION_3);
        lost++;
      }
    }
    ys_case_destroy(c);
  }
  /* both sides met: 12 m/s at 45 deg cannot make rated, 24 m/s at 10 can */
  assert_true(kept > 0 && lost > 0);
  fixture_fini(&f);
}

/* The torque of the rotor at pitch p, the pitch loop's speed and yaw
 * (deg): a case of its own at that pitch and measured speed, so that the
 * controller's pitch solve is checked by the aerodynamics alone. */
static double torque_at_pitch(const fixture *f, double u, double yaw_deg, double p, double omega)
{
  ys_model m = f->m;
  m.u_hub = u;
  m.pitch = p;
  m.speed_mode = YS_SPEED_MEASURED;
  m.speed_value = omega;
  const ys_profile pr = ys_profile_power_law(0.2, 0.0);
  ys_case *c = NULL;
  assert_int_equal(ys_case_create(f->rotor, f->t.k0, &m, &pr, &c, NULL), YS_OK);
  ys_state st;
  assert_int_equal(ys_case_eval(c, yaw_deg * DEG, omega, &st), YS_OK);
  ys_case_destroy(c);
  return st.torque;
}

/* A region-3 state's pitch makes the region-3 torque: the rotor evaluated
 * afresh at the pitch the controller found (a case of its own whose lowest
 * pitch it is, its elements started from root tables built at that pitch)
 * gives it within
 * 1e-9 of itself. Two evaluations of one state differ by up to about 4e-10
 * here (the elements' tolerance of 1e-11 rad moves a torque by about
 * 1e-10), before and after the refinement started its elements from the
 * solutions kept at the nodes and took its last step by inverse quadratic
 * interpolation from its second point on; a last step taken too long (1e-4
 * rad instead of 1e-6) would be off by about 1e-7. */
static void region3_pitch_balances(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  const double t3 = k.rated_power / k.pitch_speed;
  static const double winds[] = {13.0, 16.0, 21.0}, yaws[] = {-27.0, -9.0, 0.0, 6.0, 22.0};
  double worst_t = 0.0;
  int n = 0;
  for (size_t iu = 0; iu < sizeof(winds) / sizeof(winds[0]); iu++) {
    int rc;
    ys_case *c = case_at(&f, winds[iu], 0, &rc);
    assert_non_null(c);
    for (size_t iy = 0; iy < sizeof(yaws) / sizeof(yaws[0]); iy++) {
      const ys_point pt = point_ok(c, yaws[iy], f.t.k0);
      if (pt.yawed.region != YS_REGION_3)
        continue;
      assert_true(pt.yawed.pitch > k.fine_pitch);
      const double tq = torque_at_pitch(&f, winds[iu], yaws[iy], pt.yawed.pitch, k.pitch_speed);
      const double et = fabs(tq / t3 - 1.0);
      worst_t = et > worst_t ? et : worst_t;
      if (!(et <= 1e-9))
        fail_msg("%g m/s, yaw %g: torque %.17g at the pitch found (%.12f deg), %.2e from the "
                 "region-3 torque %.17g",
                 winds[iu], yaws[iy], tq, pt.yawed.pitch / DEG, et, t3);
      n++;
    }
    ys_case_destroy(c);
  }
  print_message("region 3: %d states, torque within %.2e of the region-3 torque\n", n, worst_t);
  assert_true(n >= 10);
  fixture_fini(&f);
}

/* A region-3 cell's bits do not depend on what its case solved before: the
 * same yaws taken right after the case is made (yaw 0 first, on the field
 * and yaw cache the aligned reference's NLopt solve left, which must not
 * be reused), in reverse, and one by one in fresh cases. The kept element solutions that start the
 * refinement come from the bracket's nodes and the refinement itself, never from whatever nodes an
 * earlier search visited. */
static void region3_any_order(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  static const double yaws[] = {0.0, 7.0, -12.0, 25.0, -30.0};
  const size_t ny = sizeof(yaws) / sizeof(yaws[0]);
  ys_point fwd[5], rev[5];
  int rc;
  ys_case *c = case_at(&f, 15.0, 0, &rc);
  assert_non_null(c);
  for (size_t i = 0; i < ny; i++)
    fwd[i] = point_ok(c, yaws[i], f.t.k0);
  ys_case_destroy(c);
  c = case_at(&f, 15.0, 0, &rc);
  assert_non_null(c);
  (void)point_ok(c, 3.0, f.t.k0);
  for (size_t i = ny; i-- > 0;)
    rev[i] = point_ok(c, yaws[i], f.t.k0);
  ys_case_destroy(c);
  int r3 = 0;
  for (size_t i = 0; i < ny; i++) {
    c = case_at(&f, 15.0, 0, &rc);
    assert_non_null(c);
    if (yaws[i] == 0.0)
      (void)point_ok(c, 5.0, f.t.k0); /* yaw 0 after another yaw, not from the reference */
    const ys_point one = point_ok(c, yaws[i], f.t.k0);
    ys_case_destroy(c);
    const ys_state *st[3] = {&fwd[i].yawed, &rev[i].yawed, &one.yawed};
    for (int q = 1; q < 3; q++)
      if (memcmp(&st[0]->pitch, &st[q]->pitch, sizeof(double)) != 0 ||
          memcmp(&st[0]->thrust, &st[q]->thrust, sizeof(double)) != 0 ||
          memcmp(&st[0]->induction, &st[q]->induction, sizeof(double)) != 0 ||
          memcmp(&st[0]->torque, &st[q]->torque, sizeof(double)) != 0)
        fail_msg("yaw %g: pitch %.17g thrust %.17g in order, %.17g %.17g %s", yaws[i], st[0]->pitch,
                 st[0]->thrust, st[q]->pitch, st[q]->thrust, q == 1 ? "in reverse" : "alone");
    r3 += fwd[i].yawed.region == YS_REGION_3;
  }
  assert_true(r3 >= 4);
  fixture_fini(&f);
}

/* Pitch rises with the wind speed in region 3, aligned and yawed. */
static void pitch_rises(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  double last[2] = {-1.0, -1.0};
  for (double u = 12.0; u <= 25.0; u += 1.0) {
    int rc;
    ys_case *c = case_at(&f, u, 1, &rc);
    assert_non_null(c);
    const ys_point pt = point_ok(c, 15.0, f.t.k0);
    const double p[2] = {pt.aligned.pitch, pt.yawed.pitch};
    for (int i = 0; i < 2; i++) {
      if (!(p[i] > last[i]))
        fail_msg("%s pitch %.4f deg at %g m/s, not above %.4f deg", i ? "yawed" : "aligned",
                 p[i] / DEG, u, last[i] / DEG);
      last[i] = p[i];
    }
    ys_case_destroy(c);
  }
  fixture_fini(&f);
}

/* Region 2 under the full controller is the region-2 law, bit for bit;
 * region 1.5 holds the minimum speed exactly, region 2.5 the rated speed. */
static void regions_below_rated(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  static const double yaws[] = {-30.0, -10.0, 0.0, 15.0, 30.0};
  static const double gains[] = {0.8, 1.0, 1.2};
  const ys_profile p = ys_profile_power_law(0.2, 10.0 * DEG);
  ys_model m2 = f.m;
  m2.controller = YS_CONTROLLER_REGION2;
  m2.u_hub = 8.0;
  ys_model mf = m2;
  mf.controller = YS_CONTROLLER_FULL;
  ys_case *c2 = NULL, *cf = NULL;
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &m2, &p, &c2, NULL), YS_OK);
  assert_int_equal(ys_case_create(f.rotor, f.t.k0, &mf, &p, &cf, NULL), YS_OK);
  for (size_t i = 0; i < sizeof(yaws) / sizeof(yaws[0]); i++)
    for (size_t j = 0; j < sizeof(gains) / sizeof(gains[0]); j++) {
      ys_point a, b;
      assert_int_equal(ys_case_point(c2, yaws[i] * DEG, gains[j] * f.t.k0, &a), YS_OK);
      assert_int_equal(ys_case_point(cf, yaws[i] * DEG, gains[j] * f.t.k0, &b), YS_OK);
      assert_int_equal(b.yawed.region, YS_REGION_2);
      assert_memory_equal(&a.power_ratio, &b.power_ratio, sizeof(double));
      assert_memory_equal(&a.rotor_speed_ratio, &b.rotor_speed_ratio, sizeof(double));
      assert_memory_equal(&a.thrust_ratio, &b.thrust_ratio, sizeof(double));
      assert_memory_equal(&a.yawed.omega, &b.yawed.omega, sizeof(double));
      assert_memory_equal(&a.yawed.power, &b.yawed.power, sizeof(double));
    }
  ys_case_destroy(c2);
  ys_case_destroy(cf);

  /* 4 m/s: the aligned rotor at its minimum speed, the torque below K Omega^2 there. */
  int rc;
  ys_case *c = case_at(&f, 4.0, 0, &rc);
  assert_non_null(c);
  const ys_state *a = ys_case_aligned(c);
  assert_int_equal(a->region, YS_REGION_1_5);
  assert_true(a->omega == k.min_speed);
  assert_true(a->torque < f.t.k0 * a->omega * a->omega);
  ys_case_destroy(c);
  /* Region 2.5 where the aligned rotor is at its rated speed below rated torque. */
  int found = 0;
  for (double u = 9.5; u <= 12.0 && !found; u += 0.1) {
    c = case_at(&f, u, 0, &rc);
    assert_non_null(c);
    a = ys_case_aligned(c);
    if (a->region == YS_REGION_2_5) {
      ys_assert_near(a->omega, k.rated_speed, 1e-9 * k.rated_speed);
      assert_true(a->torque <= k.rated_torque * (1.0 + 1e-9));
      assert_true(a->torque >= f.t.k0 * k.rated_speed * k.rated_speed * (1.0 - 1e-9));
      found = 1;
    }
    ys_case_destroy(c);
  }
  assert_true(found);
  fixture_fini(&f);
}

/* The cuts and the pitch limit. */
static void cuts_and_limits(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, NR, NA);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  int rc;
  /* 2 m/s: no torque holds the aligned rotor at its minimum speed. */
  assert_null(case_at(&f, 2.0, 1, &rc));
  assert_int_equal(rc, YS_ERR_NO_POWER);
  /* just above cut-in, a yaw of 80 deg leaves the rotor no power: zero,
   * flagged, and still a solved point (the ratio is the answer: 0). */
  ys_case *c = case_at(&f, 2.8, 1, &rc);
  assert_non_null(c);
  assert_int_equal(ys_case_aligned(c)->region, YS_REGION_1_5);
  ys_point pt = point_ok(c, 80.0, f.t.k0);
  assert_int_equal(pt.yawed.region, YS_REGION_1);
  assert_true(pt.power_ratio == 0.0 && pt.yawed.power == 0.0);
  assert_true(pt.flags & YS_FLAG_BELOW_CUT_IN);
  ys_case_destroy(c);
  /* above cut-out: computed (the rotor would be stopped) and flagged, both states */
  assert_true(k.cut_out > 0.0);
  c = case_at(&f, k.cut_out + 1.0, 1, &rc);
  assert_non_null(c);
  assert_true(ys_case_aligned_flags(c) & YS_FLAG_ABOVE_CUT_OUT);
  pt = point_ok(c, 10.0, f.t.k0);
  assert_true(pt.flags & YS_FLAG_ABOVE_CUT_OUT);
  ys_case_destroy(c);
  /* A maximum pitch of fine + 2 deg cannot hold rated torque at 20 m/s. */
  fixture g;
  fixture_init(&g, T_BUILTIN, NR, NA);
  g.t.max_pitch = g.t.pitch + 2.0 * DEG;
  ys_rotor_destroy(g.rotor);
  assert_int_equal(ys_rotor_create(&g.t, NR, NA, &g.rotor), YS_OK);
  c = case_at(&g, 20.0, 0, &rc);
  if (c != NULL) {
    assert_true(ys_case_aligned_flags(c) & YS_FLAG_PITCH_UNSOLVED);
    ys_case_destroy(c);
  } else {
    assert_true(rc != YS_OK);
  }
  fixture_fini(&g);
  fixture_fini(&f);
}

/* The NREL 5 MW's published definition (Jonkman et al. 2009, NREL/TP-500-38060):
 * rated at 11.4 m/s, 12.1 rpm, 5 MW electrical (94.4 % efficiency), and the
 * blade pitch of its steady power curve (table 9-1) at 12, 14, 18 m/s, without
 * the minimum-pitch schedule its original controller did not have. */
static void nrel_power_curve(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_NREL, 40, 16);
  ys_controller k;
  ys_turbine_controller(&f.t, &k);
  ys_assert_near(k.rated_speed * 30.0 / M_PI, 12.1, 0.05);
  /* the first wind speed (0.1 m/s steps) where the aligned rotor is in region 3 */
  double u_rated = NAN;
  for (double u = 10.5; u <= 12.5 && isnan(u_rated); u += 0.1) {
    int rc;
    ys_case *c = case_at(&f, u, 0, &rc);
    assert_non_null(c);
    if (ys_case_aligned(c)->region == YS_REGION_3)
      u_rated = u;
    ys_case_destroy(c);
  }
  ys_assert_near(u_rated, 11.4, 0.3);
  static const struct {
    double u, pitch_deg;
  } pub[] = {{12.0, 3.83}, {14.0, 8.70}, {18.0, 14.92}};
  for (size_t i = 0; i < sizeof(pub) / sizeof(pub[0]); i++) {
    int rc;
    ys_case *c = case_at(&f, pub[i].u, 0, &rc);
    assert_non_null(c);
    const ys_state *a = ys_case_aligned(c);
    assert_int_equal(a->region, YS_REGION_3);
    ys_assert_near(a->power_el, 5.0e6, 0.005 * 5.0e6);
    ys_assert_near(a->omega * 30.0 / M_PI, 12.1, 0.05);
    /* within 0.5 deg of the published pitch (another BEM, other polars'
     * extrapolation) */
    ys_assert_near(a->pitch / DEG, pub[i].pitch_deg, 0.5);
    ys_case_destroy(c);
  }
  fixture_fini(&f);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(power_continuous),
    cmocka_unit_test(region3_keeps_rated),
    cmocka_unit_test(region3_pitch_balances),
    cmocka_unit_test(region3_any_order),
    cmocka_unit_test(pitch_rises),
    cmocka_unit_test(regions_below_rated),
    cmocka_unit_test(cuts_and_limits),
    cmocka_unit_test(nrel_power_curve),
};

YS_TEST_MAIN(tests)
