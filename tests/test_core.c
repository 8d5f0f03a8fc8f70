/* test_core.c: the model against the exact identities of docs/model.md
 * (k = 1, uniform veer, the mirror, zero yaw), the paper's qualitative
 * results, the inflow fields written out by hand, prescribed speeds, power
 * at fixed speed, the gain axis, the envelope flags and the skew
 * corrections. Runs on the built-in turbine and on the NREL 5 MW read from
 * ../shared/reference. The solvers are test_solve.c, the kernels
 * test_kernel.c, the momentum closures test_momentum.c. */
#include <math.h>
#include <stdlib.h>

#include "ys_test.h"
#include "ys_test_model.h"

#include "yawsweep/flags.h"
#include "yawsweep/inflow.h"
#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"

/* The torque balance holds to RESID_TOL = 1e-7 relative (solve.c), so
 * T_r = Omega_r^2 holds to about 2e-7 and P_r = Omega_r^3 to about 3e-7;
 * measured residuals are ~1e-15. */
#define TOL_BALANCE 1e-6
/* Identities that map the discrete azimuth grid onto itself hold to
 * rounding and solver tolerance. */
#define TOL_SYMMETRY 1e-9

/* One point, asserting that the reference and the point both solve. */
static ys_point solve(const fixture *f, const ys_profile *p, double yaw_deg, double k)
{
  ys_case *c = NULL;
  ys_solve_info ri;
  int rc = ys_case_create(f->rotor, f->t.k0, &f->m, p, &c, &ri);
  if (rc != YS_OK)
    fail_msg("reference failed: %s", ri.reason);
  ys_point pt;
  rc = ys_case_point(c, yaw_deg * DEG, k * f->t.k0, &pt);
  if (rc != YS_OK)
    fail_msg("point at yaw %g failed: %s", yaw_deg, pt.info.reason);
  ys_case_destroy(c);
  return pt;
}

/* A measured profile from explicit gates, heights in m, directions in deg. */
static ys_profile measured(size_t n, const double *z, const double *u, const double *dir_deg)
{
  ys_profile p = {0};
  p.kind = YS_PROFILE_MEASURED;
  p.n = n;
  p.z = malloc(n * sizeof(double));
  p.speed = malloc(n * sizeof(double));
  p.dir = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    p.z[i] = z[i];
    p.speed[i] = u[i];
    p.dir[i] = dir_deg[i] * DEG;
  }
  snprintf(p.source, sizeof(p.source), "test");
  return p;
}

/* The identities hold for every model here: they follow from T = K Omega^2
 * in both states and from the geometry of the inflow, not from how the
 * induction is found. */
static const which_model IDENTITY_MODELS[] = {M_PAPER, M_DEFAULT, M_GLAUERT, M_NORMAL, M_HECK};
#define N_IDENTITY_MODELS (sizeof(IDENTITY_MODELS) / sizeof(IDENTITY_MODELS[0]))

/* docs/model.md: with k = 1, T_r = Omega_r^2 and P_r = Omega_r^3. */
static void check_k1(which_turbine w)
{
  for (size_t im = 0; im < N_IDENTITY_MODELS; im++) {
    fixture f;
    fixture_init_model(&f, w, 0, 0, IDENTITY_MODELS[im]);
    const double prof[][2] = {{0.0, 0.0}, {0.3, 30.0}, {-0.3, 30.0}, {0.2, -15.0}};
    for (size_t i = 0; i < 4; i++) {
      ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
      points q = points_open(&f, &p);
      for (double yaw = -30.0; yaw <= 30.0; yaw += 15.0) {
        ys_point pt = point_at(&q, yaw, 1.0);
        const double o = pt.rotor_speed_ratio;
        ys_assert_near(pt.torque_ratio, o * o, TOL_BALANCE);
        ys_assert_near(pt.power_ratio, o * o * o, TOL_BALANCE);
      }
      points_close(&q);
    }
    fixture_fini(&f);
  }
}

static void identity_k1_builtin(void **s)
{
  (void)s;
  check_k1(T_BUILTIN);
}
static void identity_k1_nrel(void **s)
{
  (void)s;
  check_k1(T_NREL);
}

/* docs/model.md: uniform speed with linear veer gives P_r(gamma) = P_r(-gamma).
 * The element at theta + pi for -gamma sees what the element at theta sees
 * for +gamma; the sector BEM's chains map onto each other the same way. */
static void check_uniform_veer(which_turbine w)
{
  for (size_t im = 0; im < N_IDENTITY_MODELS; im++) {
    fixture f;
    fixture_init_model(&f, w, 0, 0, IDENTITY_MODELS[im]);
    /* the identity of a flat rotor (the NREL 5 MW's tilt and cone break it:
     * test_geometry.c has the tilted rotor's own) */
    f.m.geometry = YS_GEOMETRY_FLAT;
    const double veers[] = {30.0, -20.0, 0.0};
    for (size_t i = 0; i < 3; i++) {
      ys_profile p = ys_profile_power_law(0.0, veers[i] * DEG);
      points q = points_open(&f, &p);
      for (double yaw = 10.0; yaw <= 30.0; yaw += 10.0) {
        for (double k = 0.8; k <= 1.21; k += 0.4) {
          ys_point a = point_at(&q, yaw, k), b = point_at(&q, -yaw, k);
          ys_assert_near(a.power_ratio, b.power_ratio, TOL_SYMMETRY);
          ys_assert_near(a.rotor_speed_ratio, b.rotor_speed_ratio, TOL_SYMMETRY);
          ys_assert_near(a.thrust_ratio, b.thrust_ratio, TOL_SYMMETRY);
        }
      }
      points_close(&q);
    }
    fixture_fini(&f);
  }
}

static void identity_uniform_veer_builtin(void **s)
{
  (void)s;
  check_uniform_veer(T_BUILTIN);
}
static void identity_uniform_veer_nrel(void **s)
{
  (void)s;
  check_uniform_veer(T_NREL);
}

/* docs/model.md mirror: P(gamma; u, alpha) = P(-gamma; u mirrored about hub
 * height, -alpha mirrored). Gates symmetric about the hub make the mirrored
 * profile exactly representable. Compared on absolute power, so the aligned
 * states (gamma = 0 of each profile) must agree too. */
static void check_mirror(which_turbine w)
{
  for (size_t im = 0; im < N_IDENTITY_MODELS; im++) {
    fixture f;
    fixture_init_model(&f, w, 0, 0, IDENTITY_MODELS[im]);
    /* the identity of a flat rotor (the NREL 5 MW's tilt and cone break it:
     * test_geometry.c has the tilted rotor's own) */
    f.m.geometry = YS_GEOMETRY_FLAT;
    const double zh = f.t.z_hub;
    const double d[] = {-70.0, -45.0, -20.0, 0.0, 20.0, 45.0, 70.0};
    const double u[] = {6.1, 6.9, 7.6, 8.0, 8.7, 9.1, 9.8};      /* sheared, not a power law */
    const double a[] = {-11.0, -8.0, -2.0, 0.0, 5.0, 9.0, 17.0}; /* veering, not linear */
    double z[7], um[7], am[7];
    for (size_t i = 0; i < 7; i++) {
      z[i] = zh + d[i];
      um[i] = u[6 - i];
      am[i] = -a[6 - i];
    }
    ys_profile p = measured(7, z, u, a), pm = measured(7, z, um, am);
    points qp = points_open(&f, &p), qm = points_open(&f, &pm);
    for (double k = 0.9; k <= 1.11; k += 0.2) {
      for (double yaw = -25.0; yaw <= 25.0; yaw += 12.5) {
        ys_point x = point_at(&qp, yaw, k), y = point_at(&qm, -yaw, k);
        ys_assert_near(x.yawed.power / y.yawed.power, 1.0, TOL_SYMMETRY);
        ys_assert_near(x.power_ratio, y.power_ratio, TOL_SYMMETRY);
        ys_assert_near(x.thrust_ratio, y.thrust_ratio, TOL_SYMMETRY);
      }
    }
    points_close(&qp);
    points_close(&qm);
    /* Shear alone (no veer) is not symmetric in yaw. */
    ys_profile sh = ys_profile_power_law(0.3, 0.0);
    points qs = points_open(&f, &sh);
    ys_point plus = point_at(&qs, 20.0, 1.0), minus = point_at(&qs, -20.0, 1.0);
    print_message("%s: shear 0.3 alone: P_r(+20) %.6f, P_r(-20) %.6f\n",
                  MODEL_NAME[IDENTITY_MODELS[im]], plus.power_ratio, minus.power_ratio);
    /* In the paper's model (docs/model.md) the difference is of order 1e-2. The
     * momentum models carry the same cross-flow term but let the induction
     * answer it, which leaves a smaller asymmetry whose size and sign depend
     * on the rotor; it is printed, not asserted. */
    if (IDENTITY_MODELS[im] == M_PAPER)
      assert_true(fabs(plus.power_ratio - minus.power_ratio) > 1e-3);
    points_close(&qs);
    ys_profile_free(&p);
    ys_profile_free(&pm);
    fixture_fini(&f);
  }
}

static void identity_mirror_builtin(void **s)
{
  (void)s;
  check_mirror(T_BUILTIN);
}
static void identity_mirror_nrel(void **s)
{
  (void)s;
  check_mirror(T_NREL);
}

/* docs/model.md: gamma = 0, k = 1 gives P_r = Omega_r = T_r = 1 for every profile.
 * The yawed point is solved afresh (not copied from the reference). */
static void check_zero_yaw(which_turbine w)
{
  for (size_t im = 0; im < N_IDENTITY_MODELS; im++) {
    fixture f;
    fixture_init_model(&f, w, 0, 0, IDENTITY_MODELS[im]);
    const double z[] = {40, 60, 80, 100, 120, 140, 160, 180, 200};
    const double u[] = {5.0, 6.2, 7.1, 7.8, 8.5, 9.4, 9.9, 9.6, 9.0};
    const double a[] = {200, 204, 209, 213, 219, 226, 231, 233, 234};
    ys_profile ps[] = {ys_profile_power_law(0.3, 30 * DEG), ys_profile_power_law(-0.3, 30 * DEG),
                       ys_profile_ekman(0.0, NAN), measured(9, z, u, a)};
    for (size_t i = 0; i < 4; i++) {
      points q = points_open(&f, &ps[i]);
      ys_point pt = point_at(&q, 0.0, 1.0);
      ys_assert_near(pt.power_ratio, 1.0, TOL_BALANCE);
      ys_assert_near(pt.rotor_speed_ratio, 1.0, TOL_BALANCE);
      ys_assert_near(pt.torque_ratio, 1.0, TOL_BALANCE);
      ys_assert_near(pt.thrust_ratio, 1.0, TOL_BALANCE);
      points_close(&q);
    }
    ys_profile_free(&ps[3]);
    fixture_fini(&f);
  }
}

static void identity_zero_yaw_builtin(void **s)
{
  (void)s;
  check_zero_yaw(T_BUILTIN);
}
static void identity_zero_yaw_nrel(void **s)
{
  (void)s;
  check_zero_yaw(T_NREL);
}

/* The paper's qualitative results (docs/model.md) on the NREL 5 MW, with the
 * paper's model and with the default. */
static void check_paper_qualitative(which_model wm)
{
  fixture f;
  fixture_init_model(&f, T_NREL, 0, 0, wm);
  ys_profile pos = ys_profile_power_law(0.3, 30 * DEG), neg = ys_profile_power_law(-0.3, 30 * DEG);
  points qp = points_open(&f, &pos), qn = points_open(&f, &neg);
  for (double yaw = 10.0; yaw <= 30.0; yaw += 10.0) {
    ys_point pm = point_at(&qp, -yaw, 1.0), pp = point_at(&qp, yaw, 1.0);
    ys_point nm = point_at(&qn, -yaw, 1.0), np = point_at(&qn, yaw, 1.0);
    print_message("%s: |yaw| %2.0f: +0.3/+30: P_r(-) %.4f P_r(+) %.4f; -0.3/+30: P_r(-) %.4f "
                  "P_r(+) %.4f\n",
                  MODEL_NAME[wm], yaw, pm.power_ratio, pp.power_ratio, nm.power_ratio,
                  np.power_ratio);
    assert_true(pm.power_ratio > pp.power_ratio);
    assert_true(pm.rotor_speed_ratio > pp.rotor_speed_ratio);
    assert_true(nm.power_ratio < np.power_ratio);
    assert_true(nm.rotor_speed_ratio < np.rotor_speed_ratio);
  }
  /* With torque control P_r is no single cos^Pp: the effective exponent
   * ln P_r / ln cos gamma differs between +-20 deg under shear and veer. */
  ys_point a = point_at(&qp, -20.0, 1.0), b = point_at(&qp, 20.0, 1.0);
  const double lc = log(cos(20.0 * DEG));
  const double pa = log(a.power_ratio) / lc, pb = log(b.power_ratio) / lc;
  print_message("%s: effective Pp at -20: %.3f, at +20: %.3f\n", MODEL_NAME[wm], pa, pb);
  assert_true(fabs(pa - pb) > 0.3);
  points_close(&qp);
  points_close(&qn);
  /* With Omega_r = cos(gamma) prescribed, P_r follows cos^3 closely for all
   * profiles up to 30 deg: within 0.03 in the paper's model; the sector
   * BEM with the normal closure keeps uniform inflow within 0.01 and departs
   * by up to 0.04 under shear 0.3 with veer 30 deg, where the induction
   * follows the uneven loading that a constant a ignores. The skewed
   * closures do not: at the same rotor-normal tip-speed ratio a skewed disk
   * induces less, so it keeps more than cos^3 (Heck et al. 2023: "always
   * greater than a cos^3 model suggests"), in uniform inflow by 0.1 to 0.15
   * at 30 deg. */
  f.m.speed_mode = YS_SPEED_COS;
  const int skewed = f.m.induction == YS_INDUCTION_SECTOR && f.m.bem.momentum != YS_MOMENTUM_NORMAL;
  ys_profile all[] = {ys_profile_power_law(0.0, 0.0), pos, neg};
  double worst = 0.0, least = INFINITY;
  for (size_t i = 0; i < 3; i++) {
    points q = points_open(&f, &all[i]);
    for (double yaw = -30.0; yaw <= 30.0; yaw += 10.0) {
      ys_point pt = point_at(&q, yaw, 1.0);
      const double c = cos(yaw * DEG);
      worst = fmax(worst, fabs(pt.power_ratio - c * c * c));
      if (i == 0 && yaw != 0.0)
        least = fmin(least, (pt.power_ratio - c * c * c) / (1.0 - c * c * c));
    }
    points_close(&q);
    if (i == 0) {
      print_message("%s: uniform inflow: max |P_r - cos^3| with Omega_r = cos gamma: %.4f; least "
                    "(P_r - cos^3) / (1 - cos^3): %.3f\n",
                    MODEL_NAME[wm], worst, least);
      if (skewed)
        assert_true(least > 0.2);
      else
        assert_true(worst < (wm == M_PAPER ? 0.03 : 0.01));
    }
  }
  print_message("%s: max |P_r - cos^3| with Omega_r = cos gamma: %.4f\n", MODEL_NAME[wm], worst);
  if (!skewed)
    assert_true(worst < (wm == M_PAPER ? 0.03 : 0.05));
  fixture_fini(&f);
}

static void paper_qualitative_nrel(void **s)
{
  (void)s;
  check_paper_qualitative(M_PAPER);
  check_paper_qualitative(M_DEFAULT);
  check_paper_qualitative(M_NORMAL);
}

/* Prescribed and measured rotor speeds give the speed asked for. */
static void prescribed_speeds(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, 0, 0);
  ys_profile p = ys_profile_power_law(0.2, 10 * DEG);
  f.m.speed_mode = YS_SPEED_COS;
  ys_point a = solve(&f, &p, 25.0, 1.0);
  ys_assert_near(a.rotor_speed_ratio, cos(25 * DEG), 1e-15);
  f.m.speed_mode = YS_SPEED_RATIO;
  f.m.speed_value = 0.93;
  a = solve(&f, &p, -15.0, 1.0);
  ys_assert_near(a.rotor_speed_ratio, 0.93, 1e-15);
  /* The ratio is of the states the point reports: the yawed rotor turns at
   * 0.93 of the aligned one, and the yawed torque is the yawed state's own
   * (T = P / Omega of that state, not of the aligned one). */
  ys_assert_near(a.yawed.omega, 0.93 * a.aligned.omega, 1e-12 * a.aligned.omega);
  ys_assert_near(a.yawed.torque, a.yawed.power / a.yawed.omega, 1e-9 * fabs(a.yawed.torque));
  f.m.speed_mode = YS_SPEED_MEASURED;
  f.m.speed_value = 0.9;
  a = solve(&f, &p, 5.0, 1.0);
  ys_assert_near(a.yawed.omega, 0.9, 1e-15);
  fixture_fini(&f);
}

/* The inflow field against the formulas of docs/model.md written out by hand for
 * single elements: pins the azimuth convention (theta = 0 blade up, z = z_h +
 * r cos theta) and the sign of U_tg, which the symmetry identities cannot
 * see (flipping both gamma_z signs keeps every identity). */
static void field_known_answer(void **s)
{
  (void)s;
  fixture f;
  fixture_init(&f, T_BUILTIN, 8, 4); /* azimuths 0, 90, 180, 270 deg */
  const double shear = 0.25, veer = 20 * DEG, yaw = 15 * DEG;
  ys_profile p = ys_profile_power_law(shear, veer);
  const size_t nr = 8, nt = 4;
  double *field = malloc(ys_rotor_field_len(f.rotor) * sizeof(double));
  assert_int_equal(ys_rotor_field(f.rotor, &p, yaw, field), YS_OK);
  const double *r = ys_rotor_radii(f.rotor);
  const double zh = f.t.z_hub, R = f.t.r_tip;
  for (size_t j = 0; j < nr; j += 7) {
    for (size_t k = 0; k < nt; k++) {
      const double th = (double)k * M_PI / 2;
      const double z = zh + r[j] * cos(th);
      const double sr = pow(z / zh, shear);
      const double gz = yaw + veer * (z - zh) / (2 * R);
      const double ax = sr * cos(gz * sin(th)) * cos(gz * cos(th));
      const double tg = sr * cos(gz * sin(th)) * sin(gz * cos(th));
      ys_assert_near(field[j * nt + k], ax, 1e-14);
      ys_assert_near(field[nr * nt + j * nt + k], tg, 1e-14);
    }
  }
  /* Blade up (k = 0) at the outer station sees the faster, more misaligned
   * wind above the hub: U_tg > 0 there for positive yaw and veer. */
  assert_true(field[nr * nt + 7 * nt + 0] > field[nr * nt + 7 * nt + 2]);
  free(field);
  fixture_fini(&f);
}

/* Regression guard on the rotation sense: with shear alone the paper's model
 * gives P_r(-20) > P_r(+20) on the NREL 5 MW (the sign flips if U_tg or the
 * azimuth origin is flipped). The sector BEM gives the opposite sign here
 * (identity_mirror prints both); its own convention is pinned by
 * sector_field_known_answer. */
static void shear_asymmetry_sign_nrel(void **s)
{
  (void)s;
  fixture f;
  fixture_init_model(&f, T_NREL, 0, 0, M_PAPER);
  ys_profile p = ys_profile_power_law(0.3, 0.0);
  ys_point m = solve(&f, &p, -20.0, 1.0), q = solve(&f, &p, 20.0, 1.0);
  assert_true(m.power_ratio - q.power_ratio > 5e-3);
  fixture_fini(&f);
}

/* A blade whose data stop well short of the tip is rejected by the check. */
static void blade_short_of_tip(void **s)
{
  (void)s;
  ys_turbine t;
  assert_int_equal(ys_turbine_builtin(&t), YS_OK);
  ys_diag d;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_OK);
  t.n_nodes = t.n_nodes / 2;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "blade.r");
  t.n_nodes *= 2; /* ys_turbine_free frees by pointer; keep the count honest */
  ys_turbine_free(&t);
}

/* At fixed rotor speed the power falls with |gamma| for every momentum
 * model: the loading rises in yaw (the effective tip-speed ratio is
 * lambda / cos gamma) but the normal wind falls faster. In uniform inflow
 * from gamma = 0 on; under veer (+-10 deg across the rotor here) the
 * skewed closures see the veer's own skew at gamma = 0, and a few degrees of
 * yaw that skew one half of the rotor less and the other more can lower the
 * induction by more than they cost (Glauert's closure: +0.04 % at 5 deg), so
 * there from |gamma| = 10 deg on, and below P(0) from 15 deg. */
static void check_power_falls_fixed_speed(which_turbine w)
{
  const which_model models[] = {M_SECTOR, M_DEFAULT, M_GLAUERT, M_NORMAL, M_HECK, M_PAPER};
  for (size_t im = 0; im < sizeof(models) / sizeof(models[0]); im++) {
    fixture f;
    fixture_init_model(&f, w, 0, 0, models[im]);
    const double prof[][2] = {{0.0, 0.0}, {0.2, 20.0}};
    for (size_t i = 0; i < 2; i++) {
      ys_profile p = ys_profile_power_law(prof[i][0], prof[i][1] * DEG);
      points q = points_open(&f, &p);
      const double om = ys_case_aligned(q.c)->omega;
      const double from = prof[i][1] != 0.0 ? 10.0 : 0.0;
      for (int sign = -1; sign <= 1; sign += 2) {
        double prev = HUGE_VAL, p0 = NAN;
        for (double g = 0.0; g <= 60.0; g += 5.0) {
          ys_state st;
          assert_int_equal(ys_case_eval(q.c, sign * g * DEG, om, &st), YS_OK);
          if (g == 0.0)
            p0 = st.power;
          if (g > from && !(st.power < prev))
            fail_msg("%s, profile %g/%g: P(%g deg) = %.6g is not below P(%g deg) = %.6g",
                     MODEL_NAME[models[im]], prof[i][0], prof[i][1], sign * g, st.power,
                     sign * (g - 5.0), prev);
          if (g >= 15.0 && !(st.power < p0))
            fail_msg("%s, profile %g/%g: P(%g deg) = %.6g is not below P(0) = %.6g",
                     MODEL_NAME[models[im]], prof[i][0], prof[i][1], sign * g, st.power, p0);
          prev = st.power;
        }
      }
      points_close(&q);
    }
    fixture_fini(&f);
  }
}

static void power_falls_fixed_speed_builtin(void **s)
{
  (void)s;
  check_power_falls_fixed_speed(T_BUILTIN);
}
static void power_falls_fixed_speed_nrel(void **s)
{
  (void)s;
  check_power_falls_fixed_speed(T_NREL);
}

/* The gain axis is physical with the default model: at gamma = 0 no gain
 * beats K_0, whose aligned rotor sits at the C_p optimum (to the
 * discretisation, 1e-4), and C_p never passes Betz. The paper's model has no
 * momentum limit: lower gains keep giving more, past Betz, and the flag
 * says so. */
static void check_gain_axis(which_turbine w)
{
  fixture f;
  fixture_init_model(&f, w, 0, 0, M_DEFAULT);
  ys_profile p = ys_profile_power_law(0.0, 0.0);
  points q = points_open(&f, &p);
  double best = 0.0, best_k = 0.0;
  for (double lk = log(0.02); lk <= log(5.0) + 1e-9; lk += log(5.0 / 0.02) / 40.0) {
    const double k = exp(lk);
    ys_point pt;
    if (ys_case_point(q.c, 0.0, k * f.t.k0, &pt) != YS_OK)
      continue;
    assert_true(pt.power_ratio <= 1.0 + 1e-4);
    assert_true(pt.yawed.cp <= 16.0 / 27.0);
    assert_false(pt.flags & YS_FLAG_CP_ABOVE_BETZ);
    if (pt.power_ratio > best) {
      best = pt.power_ratio;
      best_k = k;
    }
  }
  print_message("default model: best P_r at yaw 0 is %.6f at k = %.3f\n", best, best_k);
  assert_true(best_k > 0.8 && best_k < 1.25);
  points_close(&q);
  fixture_fini(&f);

  fixture g;
  fixture_init_model(&g, w, 0, 0, M_PAPER);
  q = points_open(&g, &p);
  ys_point lo = point_at(&q, 0.0, 0.1);
  print_message("paper's model: k = 0.1 at yaw 0 gives P_r %.3f, C_p %.3f\n", lo.power_ratio,
                lo.yawed.cp);
  assert_true(lo.power_ratio > 1.0);
  assert_true(lo.yawed.cp > 16.0 / 27.0);
  assert_true(lo.flags & YS_FLAG_CP_ABOVE_BETZ);
  points_close(&q);
  fixture_fini(&g);
}

static void gain_axis_physical_builtin(void **s)
{
  (void)s;
  check_gain_axis(T_BUILTIN);
}
static void gain_axis_physical_nrel(void **s)
{
  (void)s;
  check_gain_axis(T_NREL);
}

/* The envelope flags, raised exactly where the state says: each bit is
 * recomputed here from the state and the turbine's limits and compared,
 * over wind speeds from 3 to 25 m/s (below region 2, inside it, above rated
 * speed and power) and gains from 0.1 to 8 (runaway to deep stall). */
static void flags_where_expected(void **s)
{
  (void)s;
  fixture f;
  fixture_init_model(&f, T_BUILTIN, 32, 16, M_DEFAULT);
  /* the flags of the region-2 law (the full controller's: test_envelope.c) */
  f.m.controller = YS_CONTROLLER_REGION2;
  const double rated_power = f.t.rated_power, rated_speed = f.t.rated_speed,
               min_speed = f.t.min_speed, tsr_opt = f.t.tsr_opt;
  assert_true(rated_power > 0.0 && rated_speed > 0.0 && min_speed > 0.0 && tsr_opt > 0.0);
  const double winds[] = {3.0, 8.0, 11.0, 25.0};
  const double ks[] = {0.1, 1.0, 3.0, 8.0};
  uint32_t seen = 0;
  for (size_t iw = 0; iw < 4; iw++) {
    f.m.u_hub = winds[iw];
    ys_profile p = ys_profile_power_law(0.1, 10.0 * DEG);
    ys_case *c;
    assert_int_equal(ys_case_create(f.rotor, f.t.k0, &f.m, &p, &c, NULL), YS_OK);
    const ys_state *a = ys_case_aligned(c);
    for (size_t ik = 0; ik < 4; ik++) {
      ys_point pt;
      if (ys_case_point(c, 20.0 * DEG, ks[ik] * f.t.k0, &pt) != YS_OK) {
        assert_int_equal(pt.flags, 0);
        continue;
      }
      uint32_t want = 0;
      const ys_state *st[2] = {&pt.yawed, a};
      for (int which = 0; which < 2; which++) {
        const ys_state *x = st[which];
        uint32_t fl = 0;
        if (x->cp > 16.0 / 27.0)
          fl |= YS_FLAG_CP_ABOVE_BETZ;
        if (x->omega > rated_speed)
          fl |= YS_FLAG_ABOVE_RATED_SPEED | YS_FLAG_OUTSIDE_REGION2;
        if (x->power > rated_power)
          fl |= YS_FLAG_ABOVE_RATED_POWER;
        if (x->tsr < YS_STALL_TSR_FRACTION * tsr_opt)
          fl |= YS_FLAG_STALLED;
        if (x->omega < min_speed)
          fl |= YS_FLAG_OUTSIDE_REGION2;
        if (which == 0)
          want |= fl;
        else if (fl)
          want |= YS_FLAG_REFERENCE_FLAGGED;
      }
      want |= pt.flags & YS_FLAG_MOMENTUM_UNSOLVED; /* element-level, checked elsewhere */
      if (pt.flags != want) {
        char got_s[256], want_s[256];
        fail_msg("u %g m/s, k %g: flags %s, expected %s (omega %g, tsr %g, power %g)", winds[iw],
                 ks[ik], ys_flags_describe(pt.flags, got_s, sizeof(got_s)),
                 ys_flags_describe(want, want_s, sizeof(want_s)), pt.yawed.omega, pt.yawed.tsr,
                 pt.yawed.power);
      }
      seen |= pt.flags;
    }
    ys_case_destroy(c);
  }
  char buf[256];
  print_message("flags seen: %s\n", ys_flags_describe(seen, buf, sizeof(buf)));
  /* The sweep reaches every envelope flag a momentum model can raise. */
  const uint32_t expect_seen = YS_FLAG_ABOVE_RATED_SPEED | YS_FLAG_ABOVE_RATED_POWER |
                               YS_FLAG_STALLED | YS_FLAG_OUTSIDE_REGION2 |
                               YS_FLAG_REFERENCE_FLAGGED;
  assert_int_equal(seen & expect_seen, expect_seen);
  fixture_fini(&f);
}

/* Pitt-Peters in AeroDyn's form puts more induction on the side the wake
 * skews toward (theta = +90 deg, where the blade is seen from upwind on the
 * right, for gamma > 0) and less on the other, by 15 pi/32 (r/R) tan(chi/2).
 * Glauert's skewed momentum lowers the induction in yaw; at zero skew both
 * corrections vanish and the sector BEM is unchanged (Pitt-Peters bit for
 * bit, Glauert's balance to the element tolerance: its elements may take
 * their last step without a residual at its end, the axial balance's do
 * not, ys__kernel.h YS__KTAKE). */
static void skew_corrections(void **s)
{
  (void)s;
  fixture f;
  fixture_init_model(&f, T_BUILTIN, 0, 0, M_NORMAL);
  f.m.skew = YS_SKEW_NONE;
  const size_t nr = ys_rotor_n_radial(f.rotor), nt = ys_rotor_n_azimuth(f.rotor);
  double *field = malloc(ys_rotor_field_len(f.rotor) * sizeof(double));
  ys_profile p = ys_profile_power_law(0.0, 0.0);
  ys_sector_work *sw;
  assert_int_equal(ys_sector_work_create(f.rotor, &sw), YS_OK);
  const double pitch = ys_rotor_pitch(f.rotor), u = 8.0, om = 7.5 * u / f.t.r_tip;
  double *a0 = malloc(nr * nt * sizeof(double)), *a1 = malloc(nr * nt * sizeof(double));
  /* Zero skew: Pitt-Peters the same bits, Glauert's balance the axial one. */
  double skew;
  ys_bem_options bg = f.m.bem;
  bg.momentum = YS_MOMENTUM_GLAUERT;
  assert_int_equal(ys_rotor_field_sector(f.rotor, &p, 0.0, field, &skew), YS_OK);
  ys_loads l0, l1;
  assert_int_equal(
      ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &f.m.bem, YS_SKEW_NONE, sw, &l0),
      YS_OK);
  assert_int_equal(ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &f.m.bem,
                                         YS_SKEW_PITT_PETERS, sw, &l1),
                   YS_OK);
  assert_memory_equal(&l0.torque, &l1.torque, sizeof(double));
  assert_int_equal(
      ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &bg, YS_SKEW_PITT_PETERS, sw, &l1),
      YS_OK);
  ys_assert_near(l1.torque / l0.torque, 1.0, 1e-11);
  /* 30 deg of yaw. */
  assert_int_equal(ys_rotor_field_sector(f.rotor, &p, 30.0 * DEG, field, &skew), YS_OK);
  ys_assert_near(skew, 30.0 * DEG, 1e-12);
  assert_int_equal(
      ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &f.m.bem, YS_SKEW_NONE, sw, &l0),
      YS_OK);
  memcpy(a0, ys_sector_work_induction(sw, NULL), nr * nt * sizeof(double));
  assert_int_equal(ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &f.m.bem,
                                         YS_SKEW_PITT_PETERS, sw, &l1),
                   YS_OK);
  memcpy(a1, ys_sector_work_induction(sw, NULL), nr * nt * sizeof(double));
  const size_t j = (size_t)(0.75 * (double)nr), k90 = nt / 4, k270 = 3 * nt / 4;
  const double r_over_R = ys_rotor_radii(f.rotor)[j] / f.t.r_tip;
  /* theta = 90 and 270 deg see the same inflow without the correction. */
  ys_assert_near(a0[j * nt + k90], a0[j * nt + k270], 1e-12);
  assert_true(a1[j * nt + k90] > a0[j * nt + k90]);
  assert_true(a1[j * nt + k270] < a0[j * nt + k270]);
  const double chi = (0.6 * a0[j * nt + k90] + 1.0) * skew;
  ys_assert_near(a1[j * nt + k90] / a0[j * nt + k90],
                 1.0 + 15.0 * M_PI / 32.0 * r_over_R * tan(0.5 * chi), 1e-12);
  /* Glauert: less induction on average. */
  assert_int_equal(
      ys_rotor_loads_sector(f.rotor, field, skew, u, om, pitch, &bg, YS_SKEW_NONE, sw, &l1), YS_OK);
  const double *ag = ys_sector_work_induction(sw, NULL);
  double m0 = 0.0, mg = 0.0;
  for (size_t e = 0; e < nr * nt; e++) {
    m0 += a0[e];
    mg += ag[e];
  }
  print_message("yaw 30, TSR 7.5: mean a without correction %.4f, Glauert %.4f; "
                "Pitt-Peters at r/R %.2f: a(90) %.4f a(270) %.4f (uncorrected %.4f)\n",
                m0 / (double)(nr * nt), mg / (double)(nr * nt), r_over_R, a1[j * nt + k90],
                a1[j * nt + k270], a0[j * nt + k90]);
  assert_true(mg < m0);
  ys_sector_work_destroy(sw);
  free(field);
  free(a0);
  free(a1);
  fixture_fini(&f);
}

/* The sector BEM's inflow against its formulas written out by hand:
 * V_x = u cos(gamma_z), cross-flow u sin(gamma_z) cos(theta), and the skew
 * angle of the area-averaged wind. */
static void sector_field_known_answer(void **s)
{
  (void)s;
  fixture f;
  fixture_init_model(&f, T_BUILTIN, 8, 4, M_SECTOR);
  const double shear = 0.25, veer = 20 * DEG, yaw = 15 * DEG;
  ys_profile p = ys_profile_power_law(shear, veer);
  const size_t nr = 8, nt = 4;
  double *field = malloc(ys_rotor_field_len(f.rotor) * sizeof(double)), skew;
  assert_int_equal(ys_rotor_field_sector(f.rotor, &p, yaw, field, &skew), YS_OK);
  const double *r = ys_rotor_radii(f.rotor);
  const double zh = f.t.z_hub, R = f.t.r_tip;
  for (size_t j = 0; j < nr; j++)
    for (size_t k = 0; k < nt; k++) {
      const double th = (double)k * M_PI / 2;
      const double z = zh + r[j] * cos(th);
      const double sr = pow(z / zh, shear);
      const double gz = yaw + veer * (z - zh) / (2 * R);
      ys_assert_near(field[j * nt + k], sr * cos(gz), 1e-14);
      ys_assert_near(field[nr * nt + j * nt + k], sr * sin(gz) * cos(th), 1e-14);
    }
  assert_true(skew > 0.0 && fabs(skew - yaw) < 2 * DEG);
  free(field);
  fixture_fini(&f);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(power_falls_fixed_speed_builtin),
    cmocka_unit_test(power_falls_fixed_speed_nrel),
    cmocka_unit_test(gain_axis_physical_builtin),
    cmocka_unit_test(gain_axis_physical_nrel),
    cmocka_unit_test(flags_where_expected),
    cmocka_unit_test(skew_corrections),
    cmocka_unit_test(sector_field_known_answer),
    cmocka_unit_test(field_known_answer),
    cmocka_unit_test(shear_asymmetry_sign_nrel),
    cmocka_unit_test(blade_short_of_tip),
    cmocka_unit_test(identity_k1_builtin),
    cmocka_unit_test(identity_k1_nrel),
    cmocka_unit_test(identity_uniform_veer_builtin),
    cmocka_unit_test(identity_uniform_veer_nrel),
    cmocka_unit_test(identity_mirror_builtin),
    cmocka_unit_test(identity_mirror_nrel),
    cmocka_unit_test(identity_zero_yaw_builtin),
    cmocka_unit_test(identity_zero_yaw_nrel),
    cmocka_unit_test(paper_qualitative_nrel),
    cmocka_unit_test(prescribed_speeds),
};

YS_TEST_MAIN(tests)
