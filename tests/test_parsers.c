/* test_parsers.c: the turbine file readers (openfast.c, openfast_text.c,
 * turbine_yaml.c). They read small fixtures of our own in tests/data/parsers
 * (deck/ is a complete OpenFAST deck with a ROSCO DISCON.IN) and, where the
 * numbers are compared with NREL's, the NREL 5 MW reference deck (via
 * examples/turbines/nrel5mw.yaml; skipped when it is absent). The malformed
 * inputs are rows of one table (bad_cases): each copies the test deck or an
 * inline YAML into a mkdtemp() folder, edits a line or removes a file, loads,
 * and must give the row's status and name its file, line and field. */
#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "ys_test.h"

#include "yawsweep/polar.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys__openfast.h"

#ifndef YS_SOURCE_DIR
#define YS_SOURCE_DIR YS_TEST_DATA "/../.."
#endif
#define NREL_YAML YS_SOURCE_DIR "/examples/turbines/nrel5mw.yaml"
#define FIXTURES  YS_TEST_DATA "/parsers"

#define DEG (M_PI / 180.0)

/* The test deck (tests/data/parsers/deck): a 40 m rotor, hub radius 2 m,
 * gearbox 50, three airfoils, six blade nodes, a ROSCO TSR-tracking
 * controller (VS_Rgn2K 1.68 N m/(rad/s)^2) and a ServoDyn that leaves the
 * torque to the DLL. */
#define DECK_DIR FIXTURES "/deck"
#define AD       "AeroDyn15.dat"
#define BL       "blade.dat"
#define ED       "ElastoDyn.dat"
#define SD       "ServoDyn.dat"
#define DC       "DISCON.IN"
#define THIN     "Airfoils/Thin.dat"
static const char *const deck_airfoils[3] = {"Cylinder", "Thick", "Thin"};
#define DECK_RGN2K 1.68
#define DECK_GB    50.0

/* AFNames order in the NREL AeroDyn file, and BlAFID of its 19 nodes. */
static const char *const nrel_airfoils[8] = {"Cylinder1", "Cylinder2", "DU40_A17", "DU35_A17",
                                             "DU30_A17",  "DU25_A17",  "DU21_A17", "NACA64_A17"};
static const int nrel_afid[19] = {1, 1, 1, 2, 3, 4, 4, 5, 6, 6, 7, 7, 8, 8, 8, 8, 8, 8, 8};
/* NumAlf of each, in the same order (reference README). */
static const size_t nrel_numalf[8] = {3, 3, 136, 135, 143, 140, 142, 127};

/* The deck's YAML: line 1 aerodyn, 2 elastodyn, 3 discon. */
static const char deck_yaml[] = "aerodyn: " AD "\nelastodyn: " ED "\ndiscon: " DC "\n";

#define assert_rel(a, b, tol) ys_assert_near(a, b, (tol)*fabs(b))

#include "test_parsers_files.h"

/* ------------------------------------------------------ good: NREL 5 MW */

static void nrel5mw_example(void **state)
{
  (void)state;
  YS_REQUIRE_REF();
  ys_turbine t;
  load_ok(NREL_YAML, &t);
  assert_string_equal(t.name, "NREL 5MW");
  assert_string_equal(t.source, NREL_YAML);
  assert_int_equal(t.n_blades, 3);
  assert_true(t.r_tip == 63.0);
  assert_true(t.r_hub == 1.5);
  /* ElastoDyn: 87.6 + 1.96256 + (-5.0191) sin(-5 deg) = 90.0000034 m. */
  ys_assert_near(t.z_hub, 90.0, 1e-4);
  ys_assert_near(t.z_hub, 87.6 + 1.96256 + 5.0191 * sin(5.0 * DEG), 1e-12);
  assert_true(t.rho == 1.225);
  assert_true(t.gearbox_ratio == 97.0);
  /* ROSCO's VS_ControlMode 2 tracks the optimal tip-speed ratio: K_0 comes
   * from VS_TSRopt and the model's C_p (ys_turbine_resolve), and the loader
   * says why. */
  assert_int_equal(t.k0_from_tsr, 1);
  assert_true(t.k0 == 0.0);
  assert_true(t.tsr_opt == 7.5);
  assert_non_null(strstr(t.notice, "VS_ControlMode"));
  assert_non_null(strstr(t.notice, "DISCON.IN:13"));
  /* The envelope from DISCON: rotor power at rated VS_RtPwr / VS_GenEff,
   * speeds on the generator side divided by N. */
  assert_rel(t.rated_power, 5.0e6 / 0.944, 1e-12);
  assert_rel(t.rated_speed, 122.90967 / 97.0, 1e-12);
  assert_rel(t.min_speed, 34.64286 / 97.0, 1e-12);
  ys_model m;
  ys_model_default(&m);
  char why[64];
  assert_int_equal(ys_model_preset(&m, "paper", why, sizeof(why)), YS_OK);
  ys_diag d, note;
  /* The rotor's optimum, found with momentum theory whatever the model. */
  ys_model mb = m;
  assert_int_equal(ys_model_set_induction(&mb, "bem", why, sizeof(why)), YS_OK);
  double tsr_star, cp_star;
  assert_int_equal(ys_turbine_optimum(&t, &mb, &tsr_star, &cp_star), YS_OK);
  assert_int_equal(ys_turbine_resolve(&t, &m, &d, &note), YS_OK);
  assert_int_equal(t.k0_from_tsr, 0);
  assert_true(t.tsr_opt == tsr_star);
  double cp;
  assert_int_equal(ys_turbine_cp_at(&t, &m, tsr_star, &cp), YS_OK);
  assert_rel(t.k0, 0.5 * 1.225 * M_PI * pow(63.0, 5) * cp / (tsr_star * tsr_star * tsr_star),
             1e-12);
  assert_string_equal(note.msg, ""); /* a plausible operating point */
  print_message("NREL 5MW, paper model: optimum TSR %.4f (C_p %.4f with momentum), the paper's "
                "C_p there %.4f: K_0 %.6e (VS_Rgn2K N^3: %.6e); %s\n",
                tsr_star, cp_star, cp, t.k0, 2.31055 * 97.0 * 97.0 * 97.0, t.k0_source);
  ys_assert_near(t.precone, -2.5 * DEG, 1e-15);
  ys_assert_near(t.tilt, -5.0 * DEG, 1e-15);
  assert_true(t.pitch == 0.0);

  assert_int_equal(t.n_nodes, 19);
  assert_int_equal(t.n_polars, 8);
  for (size_t i = 0; i < 8; i++) {
    assert_string_equal(t.polars[i].name, nrel_airfoils[i]);
    assert_int_equal(t.polars[i].n, nrel_numalf[i]);
  }
  assert_int_equal(t.polars[7].n, 127);
  for (size_t i = 0; i < 19; i++)
    assert_int_equal(t.node_polar[i], nrel_afid[i] - 1);
  /* r = HubRad + BlSpn; node 19 is the 61.4999 row, not the trailing 61.5. */
  ys_assert_near(t.node_r[0], 1.5, 1e-15);
  ys_assert_near(t.node_r[17], 1.5 + 60.1333, 1e-12);
  ys_assert_near(t.node_r[18], 1.5 + 61.4999, 1e-12);
  ys_assert_near(t.node_twist[0] / DEG, 13.308, 1e-12);
  ys_assert_near(t.node_twist[18] / DEG, 0.106, 1e-12);
  ys_assert_near(t.node_chord[0], 3.542, 1e-15);
  ys_assert_near(t.node_chord[18], 1.419, 1e-15);
  print_message("NREL 5MW: B=%d R=%.4f R_hub=%.4f z_hub=%.7f rho=%.4f N=%.1f K_0=%.6e "
                "nodes=%zu polars=%zu twist19=%.4f deg r19=%.4f\n",
                t.n_blades, t.r_tip, t.r_hub, t.z_hub, t.rho, t.gearbox_ratio, t.k0, t.n_nodes,
                t.n_polars, t.node_twist[18] / DEG, t.node_r[18]);
  ys_turbine_free(&t);
}

static void nrel_polars(void **state)
{
  (void)state;
  YS_REQUIRE_REF();
  for (size_t i = 0; i < 8; i++) {
    char path[768];
    snprintf(path, sizeof(path), "%s/Airfoils/%s.dat", YS_REF_DIR, nrel_airfoils[i]);
    ys_polar p;
    ys_diag d;
    if (load_polar(path, &p, &d) != YS_OK)
      show("polar", &d), fail();
    assert_string_equal(p.name, nrel_airfoils[i]);
    assert_int_equal(p.n, nrel_numalf[i]);
    ys_assert_near(p.alpha[0], -M_PI, 1e-15);
    ys_assert_near(p.alpha[p.n - 1], M_PI, 1e-15);
    if (i == 7) {
      /* NACA64_A17 rows 1 and 2: -180 0.000 0.0198, -175 0.374 0.0341. */
      assert_true(p.cl[0] == 0.0 && p.cd[0] == 0.0198);
      ys_assert_near(p.alpha[1], -175.0 * DEG, 1e-15);
      assert_true(p.cl[1] == 0.374 && p.cd[1] == 0.0341);
    }
    if (i < 2)
      assert_true(p.cd[1] == (i == 0 ? 0.5 : 0.35));
    ys_polar_free(&p);
  }
}

/* ------------------------------------------------- good: own fixtures */

static void inline_yaml(void **state)
{
  (void)state;
  ys_turbine t;
  load_ok(FIXTURES "/inline.yaml", &t);
  assert_string_equal(t.name, "Inline Test");
  assert_string_equal(t.source, FIXTURES "/inline.yaml");
  assert_int_equal(t.n_blades, 3);
  assert_true(t.r_tip == 40.0 && t.r_hub == 2.0 && t.z_hub == 60.0 && t.rho == 1.2);
  assert_true(t.gearbox_ratio == 50.0);
  assert_true(t.k0 == 4.0 * 50 * 50 * 50);
  ys_assert_near(t.pitch, 1.5 * DEG, 1e-15);
  ys_assert_near(t.precone, -2.0 * DEG, 1e-15);
  ys_assert_near(t.tilt, -4.0 * DEG, 1e-15);
  assert_int_equal(t.n_polars, 2);
  assert_string_equal(t.polars[0].name, "round");
  assert_int_equal(t.polars[0].n, 3);
  assert_string_equal(t.polars[1].name, "flat");
  assert_int_equal(t.polars[1].n, 7);
  ys_assert_near(t.polars[1].alpha[2], -10.0 * DEG, 1e-15);
  assert_true(t.polars[1].cl[2] == -0.8 && t.polars[1].cd[2] == 0.015);
  assert_int_equal(t.n_nodes, 3);
  const double r[3] = {2, 20, 40}, c[3] = {2.5, 2.0, 1.0}, tw[3] = {10, 5, 0};
  const size_t af[3] = {0, 1, 1};
  for (size_t i = 0; i < 3; i++) {
    assert_true(t.node_r[i] == r[i] && t.node_chord[i] == c[i]);
    ys_assert_near(t.node_twist[i], tw[i] * DEG, 1e-15);
    assert_int_equal(t.node_polar[i], af[i]);
  }
  ys_turbine_free(&t);
}

/* A deck of our own: ServoDyn with VSContrl = 1, trailing blade columns,
 * non-default tilt and overhang. */
static void mini_deck(void **state)
{
  (void)state;
  ys_turbine t;
  load_ok(FIXTURES "/mini.yaml", &t);
  assert_string_equal(t.name, "mini");
  assert_int_equal(t.n_blades, 3);
  assert_true(t.r_tip == 40.0 && t.r_hub == 2.0 && t.rho == 1.19 && t.gearbox_ratio == 50.0);
  ys_assert_near(t.z_hub, 70.0 + 2.0 + (-4.0) * sin(-6.0 * DEG), 1e-12);
  /* ServoDyn: 0.05 N m/rpm^2 -> 0.05 (30/pi)^2 N m/(rad/s)^2, times 50^3. */
  assert_rel(t.k0, 0.05 * (30.0 / M_PI) * (30.0 / M_PI) * 50.0 * 50.0 * 50.0, 1e-12);
  ys_assert_near(t.precone, -3.0 * DEG, 1e-15);
  ys_assert_near(t.tilt, -6.0 * DEG, 1e-15);
  assert_int_equal(t.n_polars, 2);
  assert_string_equal(t.polars[0].name, "round");
  assert_string_equal(t.polars[1].name, "flat");
  assert_int_equal(t.n_nodes, 3);
  assert_true(t.node_r[0] == 2.0 && t.node_r[1] == 20.0 && t.node_r[2] == 40.0);
  ys_assert_near(t.node_twist[0], 12.0 * DEG, 1e-15);
  assert_int_equal(t.node_polar[0], 0);
  assert_int_equal(t.node_polar[2], 1);
  ys_turbine_free(&t);
}

/* --------------------------------------------- good: the test deck */

/* The deck as it is: every value from its files, K_0 from the TSR-tracking
 * controller left for the model. */
/* A gain on the generator side given as the rotor's (the DISCON's
 * VS_Rgn2K, 1.68 N m/(rad/s)^2, where the rotor's is that times N^3 = 210,000):
 * the turbine still loads, and resolving it warns, naming the file and the
 * key, with the tip-speed ratio it would run at against the optimum. */
static void generator_gain_warns(void **state)
{
  scratch *s = *state;
  char yaml[512];
  snprintf(yaml, sizeof(yaml), "%sgain: %g\n", deck_yaml, DECK_RGN2K);
  spit_text(in(s, "turbine.yaml"), yaml);
  ys_turbine t = {0};
  ys_diag d, note;
  ys_diag_clear(&d);
  assert_int_equal(ys_turbine_load_yaml(in(s, "turbine.yaml"), &t, &d), YS_OK);
  ys_model m;
  ys_model_default(&m);
  assert_int_equal(ys_turbine_resolve(&t, &m, &d, &note), YS_OK);
  print_message("%s\n", note.msg);
  assert_non_null(strstr(note.msg, "turbine.yaml:4: gain"));
  assert_non_null(strstr(note.msg, "generator-side gain"));
  assert_non_null(strstr(note.msg, "far from the model's optimum"));
  ys_turbine_free(&t);
  /* The rotor-side gain is plausible: no warning. */
  snprintf(yaml, sizeof(yaml), "%sgain: %g\n", deck_yaml, DECK_RGN2K * DECK_GB * DECK_GB * DECK_GB);
  spit_text(in(s, "turbine.yaml"), yaml);
  assert_int_equal(ys_turbine_load_yaml(in(s, "turbine.yaml"), &t, &d), YS_OK);
  assert_int_equal(ys_turbine_resolve(&t, &m, &d, &note), YS_OK);
  assert_string_equal(note.msg, "");
  ys_turbine_free(&t);
}

static void deck_as_is(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  load_ok(in(s, "turbine.yaml"), &t);
  assert_int_equal(t.n_blades, 3);
  assert_true(t.r_tip == 40.0 && t.r_hub == 2.0 && t.rho == 1.225 && t.gearbox_ratio == DECK_GB);
  ys_assert_near(t.z_hub, 60.0 + 1.5 + 4.0 * sin(5.0 * DEG), 1e-12);
  assert_int_equal(t.k0_from_tsr, 1);
  assert_true(t.tsr_opt == 7.5);
  assert_non_null(strstr(t.notice, "VS_ControlMode"));
  assert_rel(t.rated_power, 1.5e6 / 0.944, 1e-12);
  assert_rel(t.rated_speed, 103.0 / DECK_GB, 1e-12);
  assert_rel(t.min_speed, 30.0 / DECK_GB, 1e-12);
  assert_int_equal(t.n_polars, 3);
  for (size_t i = 0; i < 3; i++)
    assert_string_equal(t.polars[i].name, deck_airfoils[i]);
  assert_int_equal(t.polars[2].n, 13);
  /* Six nodes: the stray row after the table's comment is not one. */
  assert_int_equal(t.n_nodes, 6);
  ys_assert_near(t.node_r[5], 2.0 + 37.9999, 1e-12);
  ys_assert_near(t.node_twist[0], 12.0 * DEG, 1e-15);
  assert_true(t.node_chord[1] == 3.0);
  const size_t af[6] = {0, 0, 1, 1, 2, 2};
  for (size_t i = 0; i < 6; i++)
    assert_int_equal(t.node_polar[i], af[i]);
  ys_turbine_free(&t);
}

static void inline_override(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  ys_diag d;
  int rc = load_deck_with(s,
                          "blades: 2\ntip_radius: 41\nhub_radius: 2.5\nhub_height: 100\n"
                          "air_density: 1.2\ngain: 2.0e6\ngearbox_ratio: 90\npitch_deg: 2\n"
                          "precone_deg: 0\ntilt_deg: 0\nname: override\n",
                          &t, &d);
  if (rc != YS_OK)
    show("inline_override", &d), fail();
  assert_string_equal(t.name, "override");
  assert_int_equal(t.n_blades, 2);
  assert_true(t.r_tip == 41.0 && t.r_hub == 2.5 && t.z_hub == 100.0 && t.rho == 1.2);
  assert_true(t.k0 == 2.0e6 && t.gearbox_ratio == 90.0);
  ys_assert_near(t.pitch, 2.0 * DEG, 1e-15);
  assert_true(t.precone == 0.0 && t.tilt == 0.0);
  /* BlSpn is measured from the root, so the YAML hub radius moves it. */
  ys_assert_near(t.node_r[0], 2.5, 1e-15);
  ys_assert_near(t.node_r[5], 2.5 + 37.9999, 1e-12);
  ys_turbine_free(&t);
}

/* The scratch DISCON as a K omega^2 controller (VS_ControlMode 1), so that
 * K_0 is VS_Rgn2K N^3. */
static void discon_k_omega2(const scratch *s)
{
  set_token(in(s, DC), find_line(in(s, DC), "! VS_ControlMode"), 1, "1");
}

/* An inline gearbox ratio overrides ElastoDyn's and is the one cubed, even
 * though DISCON's WE_GearboxRatio then disagrees with it. */
static void override_gearbox(void **state)
{
  const scratch *s = *state;
  discon_k_omega2(s);
  ys_turbine t;
  ys_diag d;
  int rc = load_deck_with(s, "gearbox_ratio: 90\n", &t, &d);
  if (rc != YS_OK)
    show("override_gearbox", &d), fail();
  assert_true(t.gearbox_ratio == 90.0);
  assert_rel(t.k0, DECK_RGN2K * 90.0 * 90.0 * 90.0, 1e-12);
  ys_turbine_free(&t);
}

/* Without ElastoDyn or gearbox_ratio, DISCON's WE_GearboxRatio is used. */
static void discon_gearbox_fallback(void **state)
{
  const scratch *s = *state;
  discon_k_omega2(s);
  ys_turbine t;
  ys_diag d;
  int rc = load_text(s, "turbine.yaml",
                     "aerodyn: " AD "\ndiscon: " DC "\nblades: 3\ntip_radius: 40\n"
                     "hub_radius: 2\nhub_height: 60\n",
                     &t, &d);
  if (rc != YS_OK)
    show("discon_gearbox_fallback", &d), fail();
  assert_true(t.gearbox_ratio == DECK_GB);
  assert_rel(t.k0, DECK_RGN2K * DECK_GB * DECK_GB * DECK_GB, 1e-12);
  assert_true(t.precone == 0.0 && t.tilt == 0.0);
  ys_turbine_free(&t);
}

/* An inline blade replaces the blade file (which then is not even read)
 * and may name AeroDyn's airfoils by file stem. */
static void inline_blade_with_aerodyn(void **state)
{
  const scratch *s = *state;
  unlink(in(s, BL));
  ys_turbine t;
  ys_diag d;
  int rc = load_deck_with(s,
                          "blade:\n  - [2, 3.5, 13.3, Cylinder]\n  - [20, 2.5, 3.0, 2]\n  - "
                          "[40, 1.4, 0.1, Thin]\n",
                          &t, &d);
  if (rc != YS_OK)
    show("inline_blade_with_aerodyn", &d), fail();
  assert_int_equal(t.n_nodes, 3);
  assert_int_equal(t.n_polars, 3);
  assert_int_equal(t.node_polar[0], 0);
  assert_int_equal(t.node_polar[1], 1);
  assert_int_equal(t.node_polar[2], 2);
  assert_true(t.node_r[2] == 40.0);
  ys_turbine_free(&t);
}

/* Inline airfoils replace AFNames (which then is not read: a broken
 * NumAFfiles does not matter) and BlAFID indexes them. */
static void inline_airfoils_with_aerodyn(void **state)
{
  const scratch *s = *state;
  set_token(in(s, AD), key_line(in(s, AD), "NumAFfiles"), 1, "three");
  char extra[2048] = "airfoils:\n";
  for (int i = 1; i <= 3; i++) {
    char item[128];
    snprintf(item, sizeof(item), "  - {name: a%d, table: [[-180, 0, 0.%d], [180, 0, 0.%d]]}\n", i,
             i, i);
    strcat(extra, item);
  }
  ys_turbine t;
  ys_diag d;
  int rc = load_deck_with(s, extra, &t, &d);
  if (rc != YS_OK)
    show("inline_airfoils_with_aerodyn", &d), fail();
  assert_int_equal(t.n_polars, 3);
  assert_string_equal(t.polars[2].name, "a3");
  assert_true(t.polars[2].cd[0] == 0.3);
  assert_int_equal(t.node_polar[5], 2);
  ys_turbine_free(&t);
}

/* AirDens "default" leaves the density to the YAML. */
static void aerodyn_default_density(void **state)
{
  const scratch *s = *state;
  set_token(in(s, AD), key_line(in(s, AD), "AirDens"), 1, "\"default\"");
  ys_turbine t;
  ys_diag d;
  int rc = load_deck_with(s, "air_density: 1.2\n", &t, &d);
  if (rc != YS_OK)
    show("aerodyn_default_density", &d), fail();
  assert_true(t.rho == 1.2);
  ys_turbine_free(&t);
}

/* ------------------------------------------------------------ ServoDyn */

static void servodyn_vscontrl1(void **state)
{
  const scratch *s = *state;
  set_token(in(s, SD), key_line(in(s, SD), "VSContrl"), 1, "1");
  set_token(in(s, SD), key_line(in(s, SD), "VS_Rgn2K"), 1, "0.0255764");
  ys_turbine t;
  ys_diag d;
  int rc = load_text(s, "turbine.yaml", "aerodyn: " AD "\nelastodyn: " ED "\nservodyn: " SD "\n",
                     &t, &d);
  if (rc != YS_OK)
    show("servodyn_vscontrl1", &d), fail();
  /* N m/rpm^2 -> N m/(rad/s)^2 is (30/pi)^2, then N^3 to the low-speed shaft. */
  const double k = 0.0255764 * (30.0 / M_PI) * (30.0 / M_PI) * DECK_GB * DECK_GB * DECK_GB;
  assert_rel(t.k0, k, 1e-12);
  print_message("ServoDyn 0.0255764 N m/rpm^2 -> K_0 = %.6e N m/(rad/s)^2\n", t.k0);
  ys_turbine_free(&t);
}

static void servodyn_with_inline_gain(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  ys_diag d;
  int rc = load_text(s, "turbine.yaml",
                     "aerodyn: " AD "\nelastodyn: " ED "\nservodyn: " SD "\ngain: 2.1e6\n", &t, &d);
  if (rc != YS_OK)
    show("servodyn_with_inline_gain", &d), fail();
  assert_true(t.k0 == 2.1e6);
  ys_turbine_free(&t);
}

/* A valid inline turbine; the bad-YAML cases edit one line of it. */
static const char inline_ok[] = "blades: 3\n"                                               /* 1 */
                                "tip_radius: 40\n"                                          /* 2 */
                                "hub_radius: 2\n"                                           /* 3 */
                                "hub_height: 60\n"                                          /* 4 */
                                "air_density: 1.2\n"                                        /* 5 */
                                "gain: 5.0e5\n"                                             /* 6 */
                                "airfoils:\n"                                               /* 7 */
                                "  - name: round\n"                                         /* 8 */
                                "    table: [[-180, 0, 0.5], [0, 0, 0.5], [180, 0, 0.5]]\n" /* 9 */
                                "blade:\n"                                                  /* 10 */
                                "  - [2, 2.5, 10, 1]\n"                                     /* 11 */
                                "  - [20, 2.0, 5, 1]\n"                                     /* 12 */
                                "  - [40, 1.0, 0, round]\n";                                /* 13 */

static void yaml_inline_base_ok(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  ys_diag d;
  if (load_text(s, "ok.yaml", inline_ok, &t, &d) != YS_OK)
    show("inline_ok", &d), fail();
  assert_string_equal(t.name, "ok");
  assert_true(t.gearbox_ratio == 1.0); /* low-speed gain given: N defaults to 1 */
  ys_turbine_free(&t);
  /* Two blade rows are enough. */
  char *text = text_set_line(inline_ok, 12, NULL);
  assert_int_equal(load_text(s, "ok2.yaml", text, &t, &d), YS_OK);
  assert_int_equal(t.n_nodes, 2);
  free(text);
  ys_turbine_free(&t);
}

/* ------------------------------------------------ OpenFAST deck (.fst) */

/* The deck of tests/data/parsers/fst in the OpenFAST 4 layout: Turbine.fst
 * names ElastoDyn beside it, AeroDyn in ../Shared (its airfoils and blade
 * relative to that folder) and ServoDyn, whose DLL_InFile is
 * ServoData/DISCON.IN relative to the ServoDyn file; AeroDyn's AirDens is
 * "default", the .fst's AirDens 1.2. equivalent.yaml names the same files
 * one by one with air_density: 1.2. */
#define FST_DIR  FIXTURES "/fst/Turbine"
#define FST      FST_DIR "/Turbine.fst"
#define FST_YAML FST_DIR "/equivalent.yaml"

static void fst_deck_is_its_yaml(void **state)
{
  (void)state;
  ys_turbine a = {0}, b = {0};
  ys_turbine_origins from;
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys_turbine_load_traced(FST, &a, &from, &d);
  if (rc != YS_OK)
    show("fst", &d), fail();
  load_ok(FST_YAML, &b);
  assert_true(ys_turbine_hash(&a) == ys_turbine_hash(&b));
  assert_string_equal(a.name, "Turbine");
  assert_true(a.rho == 1.2);
  assert_true(a.r_tip == 40.0 && a.r_hub == 2.0 && a.gearbox_ratio == DECK_GB);
  /* VS_ControlMode 1: K_0 = VS_Rgn2K N^3, and the rest of the DISCON. */
  assert_int_equal(a.k0_from_tsr, 0);
  assert_rel(a.k0, DECK_RGN2K * DECK_GB * DECK_GB * DECK_GB, 1e-12);
  assert_rel(a.rated_torque, 15426.0 * DECK_GB, 1e-12);
  assert_true(a.const_power == 1 && a.max_pitch == 1.57);
  /* Every scalar the model reads, not only the hashed ones. */
  const double fa[] = {
      a.z_hub,     a.tilt,         a.precone,         a.rated_power,     a.rated_speed,
      a.min_speed, a.tsr_opt,      a.gen_efficiency,  a.pitch_speed,     a.pitch,
      a.cut_out,   (double)a.ps_n, (double)a.n_nodes, (double)a.n_polars};
  const double fb[] = {
      b.z_hub,     b.tilt,         b.precone,         b.rated_power,     b.rated_speed,
      b.min_speed, b.tsr_opt,      b.gen_efficiency,  b.pitch_speed,     b.pitch,
      b.cut_out,   (double)b.ps_n, (double)b.n_nodes, (double)b.n_polars};
  for (size_t i = 0; i < sizeof(fa) / sizeof(fa[0]); i++)
    assert_true(fa[i] == fb[i]);
  /* Where they came from: the .fst's AirDens for AeroDyn's "default", the
   * DISCON named by ServoDyn's DLL_InFile. */
  const char *o = ys_turbine_origin(&from, "air_density");
  assert_non_null(o);
  assert_non_null(strstr(o, "Turbine.fst:29: AirDens"));
  o = ys_turbine_origin(&from, "discon");
  assert_non_null(o);
  assert_non_null(strstr(o, "ServoData/DISCON.IN (named at " FST_DIR "/Turbine_ServoDyn.dat:"));
  assert_non_null(strstr(o, "DLL_InFile"));
  o = ys_turbine_origin(&from, "aerodyn");
  assert_non_null(o);
  assert_non_null(strstr(o, "Shared/AeroDyn.dat (named at " FST ":43: AeroFile)"));
  assert_non_null(strstr(ys_turbine_origin(&from, "gain"), "VS_Rgn2K"));
  assert_null(ys_turbine_origin(&from, "cut_out_wind_speed"));
  ys_turbine_free(&a);
  ys_turbine_free(&b);
}

/* fst: in a YAML: the deck, with the YAML's keys over it. */
static void fst_key_with_overrides(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  ys_diag d;
  int rc = load_text(s, "turbine.yaml", "fst: " FST "\ntip_radius: 41\nair_density: 1.1\n", &t, &d);
  if (rc != YS_OK)
    show("fst_key_with_overrides", &d), fail();
  assert_true(t.r_tip == 41.0 && t.rho == 1.1 && t.r_hub == 2.0);
  assert_string_equal(t.name, "turbine");
  ys_turbine_free(&t);
}

/* A .fst of our own in the scratch folder, naming the fixture's files. */
static void write_fst(const scratch *s, const char *ed, const char *extra)
{
  char text[2048];
  snprintf(text, sizeof(text),
           "------- OpenFAST INPUT FILE ----\nscratch deck\n%s"
           "\"%s\"    EDFile          - ElastoDyn\n"
           "\"" FST_DIR "/../Shared/AeroDyn.dat\"    AeroFile        - AeroDyn\n"
           "\"" FST_DIR "/Turbine_ServoDyn.dat\"    ServoFile       - ServoDyn\n",
           extra, ed);
  spit_text(in(s, "deck.fst"), text);
}

/* AirDens "default" and a .fst without AirDens (OpenFAST 2's layout): the
 * error is at AeroDyn's line and names both files and the fixes. */
static void fst_default_unresolved(void **state)
{
  const scratch *s = *state;
  write_fst(s, FST_DIR "/Turbine_ElastoDyn.dat", "");
  ys_turbine t;
  ys_diag d;
  ys_diag_clear(&d);
  CHECK_DIAG(ys_turbine_load(in(s, "deck.fst"), &t, &d), &d, YS_ERR_PARSE,
             FST_DIR "/../Shared/AeroDyn.dat", 7, "AirDens");
  assert_msg_has(&d, in(s, "deck.fst"));
  assert_msg_has(&d, "has no line with the key 'AirDens'");
  assert_msg_has(&d, "air_density:");
  /* With AirDens in the .fst it loads, with that density. */
  write_fst(s, FST_DIR "/Turbine_ElastoDyn.dat", "      1.1   AirDens   - Air density (kg/m^3)\n");
  assert_int_equal(ys_turbine_load(in(s, "deck.fst"), &t, &d), YS_OK);
  assert_true(t.rho == 1.1);
  ys_turbine_free(&t);
}

/* A file the .fst names that is not there: at the .fst's line. */
static void fst_missing_file(void **state)
{
  const scratch *s = *state;
  write_fst(s, "nope_ElastoDyn.dat", "");
  ys_turbine t;
  ys_diag d;
  ys_diag_clear(&d);
  CHECK_DIAG(ys_turbine_load(in(s, "deck.fst"), &t, &d), &d, YS_ERR_IO, in(s, "deck.fst"), 3,
             "EDFile");
  assert_msg_has(&d, in(s, "nope_ElastoDyn.dat"));
  /* A text file called .fst is not a deck. */
  spit_text(in(s, "text.fst"), "just text\n");
  CHECK_DIAG(ys_turbine_load(in(s, "text.fst"), &t, &d), &d, YS_ERR_PARSE, in(s, "text.fst"), 0,
             "");
  assert_msg_has(&d, "not an OpenFAST primary input file");
}

/* ------------------------------------------------------------- windIO */

/* tests/data/parsers/windio: the turbine of the .fst deck above written as
 * a windIO ontology, v1 (turbine_v1.yaml) and v2 (turbine_v2.yaml, with
 * with_density.yaml giving the deck's density, which v2 leaves out). */
/* sha256sum's digest of a file: an implementation other than the one
 * under test (OpenSSL's). */
static void sha256sum_of(const char *path, char hex[65])
{
  char cmd[1200];
  snprintf(cmd, sizeof(cmd), "sha256sum '%s'", path);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  assert_int_equal(fscanf(p, "%64s", hex), 1);
  assert_int_equal(pclose(p), 0);
}

/* The files a turbine is read from, each once in the order read, with
 * the SHA-256 of its bytes: the deck's nine (the .fst first), the same
 * files named by a turbine YAML (the YAML first), none for the built-in;
 * they survive a copy and not a second load. */
static void turbine_sources_recorded(void **state)
{
  (void)state;
  ys_turbine a = {0}, b = {0}, c = {0};
  ys_diag d;
  ys_diag_clear(&d);
  if (ys_turbine_load(FST, &a, &d) != YS_OK)
    show("fst", &d), fail();
  static const char *const deck[] = {"/Turbine.fst",
                                     "/Turbine_ElastoDyn.dat",
                                     "/../Shared/AeroDyn.dat",
                                     "/../Shared/Airfoils/Cylinder.dat",
                                     "/../Shared/Airfoils/Thick.dat",
                                     "/../Shared/Airfoils/Thin.dat",
                                     "/../Shared/blade.dat",
                                     "/Turbine_ServoDyn.dat",
                                     "/ServoData/DISCON.IN"};
  const size_t n_deck = sizeof(deck) / sizeof(deck[0]);
  assert_int_equal(a.n_sources, n_deck);
  for (size_t i = 0; i < n_deck; i++) {
    char want[600], hex[65];
    snprintf(want, sizeof(want), "%s%s", FST_DIR, deck[i]);
    assert_string_equal(a.sources[i].path, want);
    sha256sum_of(a.sources[i].path, hex);
    assert_string_equal(a.sources[i].sha256, hex);
    assert_int_equal(ys_source_check(&a.sources[i], i, "t", "sources", &d), YS_OK);
  }
  /* The YAML naming the deck's files: the YAML, then the same files but
   * the .fst and ServoDyn (it names the DISCON itself). */
  load_ok(FST_YAML, &b);
  assert_string_equal(b.sources[0].path, FST_YAML);
  assert_true(b.n_sources == n_deck - 1);
  for (size_t i = 1; i < b.n_sources; i++) {
    int found = 0;
    for (size_t k = 0; k < a.n_sources; k++)
      found += strcmp(b.sources[i].path, a.sources[k].path) == 0 &&
               strcmp(b.sources[i].sha256, a.sources[k].sha256) == 0;
    if (found != 1)
      fail_msg("%s is not among the deck's sources once", b.sources[i].path);
  }
  /* A deep copy, and a turbine loaded after another starts afresh. */
  assert_int_equal(ys_turbine_copy(&c, &a), YS_OK);
  assert_true(c.sources != a.sources);
  ys_turbine_free(&a);
  assert_int_equal(c.n_sources, n_deck);
  assert_string_equal(c.sources[8].path, FST_DIR "/ServoData/DISCON.IN");
  ys_turbine_free(&b);
  load_ok(FIXTURES "/windio/turbine_v1.yaml", &b);
  assert_int_equal(b.n_sources, 1);
  assert_string_equal(b.sources[0].path, FIXTURES "/windio/turbine_v1.yaml");
  ys_turbine_free(&b);
  assert_int_equal(ys_turbine_load("builtin", &b, &d), YS_OK);
  assert_int_equal(b.n_sources, 0);
  assert_null(b.sources);
  /* The check refuses what a table could not hold. */
  ys_source bad = c.sources[0];
  bad.sha256[10] = 'A';
  assert_int_equal(ys_source_check(&bad, 3, "t", "sources", &d), YS_ERR_INVAL);
  assert_string_equal(d.field, "sources[3].sha256");
  bad = c.sources[0];
  bad.path[2] = '\t';
  assert_int_equal(ys_source_check(&bad, 0, "t", "sources", &d), YS_ERR_INVAL);
  assert_string_equal(d.field, "sources[0].path");
  bad.path[0] = '\0';
  assert_int_equal(ys_source_check(&bad, 0, "t", "sources", &d), YS_ERR_INVAL);
  /* a turbine's name is one line of text */
  c.name[3] = '\n';
  assert_int_equal(ys_turbine_check(&c, "t", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "name");
  ys_turbine_free(&b);
  ys_turbine_free(&c);
}

/* A file whose path is longer than a list entry holds still loads (a
 * turbine YAML whose path fits names a windIO file two folders down):
 * the entry keeps the path's end (the file's name) behind "...", with the
 * file's digest. */
static void sources_long_path(void **state)
{
  const scratch *s = *state;
  char dir[1200];
  snprintf(dir, sizeof(dir), "%s", in(s, "a"));
  assert_int_equal(mkdir(dir, 0700), 0);
  while (strlen(dir) < 440) {
    strcat(dir, "/a_rather_long_folder_name");
    assert_int_equal(mkdir(dir, 0700), 0);
  }
  static const char sub[] = "another_long_folder_name_for_the_windio_file_of_the_turbine";
  char wdir[1400], wpath[1500], ypath[1300];
  snprintf(wdir, sizeof(wdir), "%s/%s", dir, sub);
  assert_int_equal(mkdir(wdir, 0700), 0);
  snprintf(wpath, sizeof(wpath), "%s/turbine_v1.yaml", wdir);
  copy_file(FIXTURES "/windio/turbine_v1.yaml", wpath);
  snprintf(ypath, sizeof(ypath), "%s/t.yaml", dir);
  char yaml[200];
  snprintf(yaml, sizeof(yaml), "windio: %s/turbine_v1.yaml\n", sub);
  spit_text(ypath, yaml);
  assert_true(strlen(ypath) < YS_SOURCE_PATH_LEN && strlen(wpath) >= YS_SOURCE_PATH_LEN);
  ys_turbine t = {0};
  load_ok(ypath, &t);
  assert_int_equal(t.n_sources, 2);
  assert_string_equal(t.sources[0].path, ypath);
  const char *e = t.sources[1].path;
  assert_int_equal(strlen(e), YS_SOURCE_PATH_LEN - 1);
  assert_int_equal(strncmp(e, "...", 3), 0);
  assert_string_equal(e + strlen(e) - 23, "turbine/turbine_v1.yaml");
  char hex[65];
  sha256sum_of(wpath, hex);
  assert_string_equal(t.sources[1].sha256, hex);
  ys_turbine_free(&t);
}

#define WINDIO_DIR   FIXTURES "/windio"
#define WINDIO_V1    WINDIO_DIR "/turbine_v1.yaml"
#define WINDIO_V2    WINDIO_DIR "/turbine_v2.yaml"
#define WINDIO_V2RHO WINDIO_DIR "/with_density.yaml"

/* The windIO turbine is the deck's, value by value. The one difference by
 * construction: windIO's blade grid ends at the tip (z = 38 m), the deck's
 * last node is at BlSpn 37.9999 m. Angles are written in rad (v1) or deg
 * (v2) and converted here, so they agree to a few ulp, not bit for bit. */
static void same_rotor(const ys_turbine *a /* the deck */, const ys_turbine *b)
{
  assert_int_equal(a->n_blades, b->n_blades);
  assert_true(a->r_tip == b->r_tip && a->r_hub == b->r_hub);
  ys_assert_near(b->z_hub, a->z_hub, 1e-12);
  ys_assert_near(b->tilt, a->tilt, 1e-15);
  ys_assert_near(b->precone, a->precone, 1e-15);
  assert_true(a->gearbox_ratio == b->gearbox_ratio && a->pitch == b->pitch);
  assert_rel(b->rated_speed, a->rated_speed, 1e-12);
  assert_rel(b->min_speed, a->min_speed, 1e-12);
  assert_true(a->tsr_opt == b->tsr_opt && a->max_pitch == b->max_pitch);
  assert_int_equal(a->n_nodes, b->n_nodes);
  for (size_t i = 0; i < a->n_nodes; i++) {
    ys_assert_near(b->node_r[i], a->node_r[i], i + 1 == a->n_nodes ? 1.1e-4 : 1e-12);
    ys_assert_near(b->node_chord[i], a->node_chord[i], 1e-12);
    ys_assert_near(b->node_twist[i], a->node_twist[i], 1e-15);
    const ys_polar *pa = &a->polars[a->node_polar[i]], *pb = &b->polars[b->node_polar[i]];
    assert_string_equal(pa->name, pb->name);
    assert_int_equal(pa->n, pb->n);
    for (size_t k = 0; k < pa->n; k++) {
      ys_assert_near(pb->alpha[k], pa->alpha[k], 1e-15);
      assert_true(pb->cl[k] == pa->cl[k] && pb->cd[k] == pa->cd[k]);
    }
  }
}

/* The aligned rotor's C_p of two turbines at the deck's design tip-speed
 * ratio and at the deck's optimum, with the default model. */
static void same_cp(const ys_turbine *a, const ys_turbine *b, const char *what)
{
  ys_model m;
  ys_model_default(&m);
  double tsr_a, cp_opt_a, cp_a[2], cp_b[2];
  assert_int_equal(ys_turbine_optimum(a, &m, &tsr_a, &cp_opt_a), YS_OK);
  const double tsr[2] = {7.5, tsr_a};
  for (int i = 0; i < 2; i++) {
    assert_int_equal(ys_turbine_cp_at(a, &m, tsr[i], &cp_a[i]), YS_OK);
    assert_int_equal(ys_turbine_cp_at(b, &m, tsr[i], &cp_b[i]), YS_OK);
    print_message("%s: C_p at TSR %.4f: deck %.9f, windIO %.9f (relative difference %.2e)\n", what,
                  tsr[i], cp_a[i], cp_b[i], fabs(cp_b[i] / cp_a[i] - 1.0));
    /* The 0.1 mm of blade at the tip, where the tip loss takes the load to
     * nothing, is worth far less than 1e-6 of C_p; anything else that
     * differed (a twist, a polar, the cone's sign) would show at 1e-3. */
    assert_rel(cp_b[i], cp_a[i], 1e-6);
  }
}

static void windio_v1_is_the_deck(void **state)
{
  (void)state;
  ys_turbine a = {0}, b = {0};
  ys_turbine_origins from;
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys_turbine_load(FST, &a, &d), YS_OK);
  /* A windIO file given as the turbine is recognised by its root keys. */
  int rc = ys_turbine_load_traced(WINDIO_V1, &b, &from, &d);
  if (rc != YS_OK)
    show("windio v1", &d), fail();
  same_rotor(&a, &b);
  assert_true(b.rho == a.rho);
  /* Thin has polars at Re 1e6 (lift halved) and 6e6; its first station's
   * design Re, rho Omega_rated r c / mu = 1.2 * 2.06 * 32 * 1.4 / 1.81e-5
   * = 6.1e6, takes the 6e6 one, the deck's (same_rotor compared C_L). */
  assert_true(b.rated_power == 1.5e6);
  /* No torque gain in windIO v1: K_0 from the rotor's optimum, said so. */
  assert_int_equal(b.k0_from_tsr, 1);
  assert_non_null(strstr(b.k0_source, "turbine_v1.yaml:94"));
  /* Prebend and sweep (none here), with where they came from. */
  assert_int_equal(ys_turbine_curved(&b), 0);
  const char *o = ys_turbine_origin(&from, "prebend");
  assert_non_null(o);
  assert_non_null(strstr(o, "components.blade.outer_shape_bem.reference_axis.x"));
  o = ys_turbine_origin(&from, "precone_deg");
  assert_non_null(o);
  assert_non_null(strstr(o, "turbine_v1.yaml:40: components.hub.cone_angle"));
  assert_non_null(ys_turbine_origin(&from, "windio"));
  same_cp(&a, &b, "v1");
  ys_turbine_free(&a);
  ys_turbine_free(&b);
}

static void windio_v2_is_the_deck(void **state)
{
  (void)state;
  ys_turbine a = {0}, b = {0}, c = {0};
  ys_turbine_origins from;
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys_turbine_load(FST, &a, &d), YS_OK);
  int rc = ys_turbine_load_traced(WINDIO_V2RHO, &b, &from, &d);
  if (rc != YS_OK)
    show("windio v2", &d), fail();
  same_rotor(&a, &b);
  assert_true(b.rho == 1.2);
  assert_non_null(strstr(ys_turbine_origin(&from, "air_density"), "with_density.yaml:4"));
  /* region2_k, generator N m per rotor rpm^2, is the deck's VS_Rgn2K. */
  assert_int_equal(b.k0_from_tsr, 0);
  assert_rel(b.k0, a.k0, 1e-12);
  assert_int_equal(ys_turbine_curved(&b), 0);
  assert_true(b.cut_out == 25.0 && b.const_power == 1);
  same_cp(&a, &b, "v2");
  /* Without a density anywhere: sea-level air, and the origin says so. */
  rc = ys_turbine_load_traced(WINDIO_V2, &c, &from, &d);
  if (rc != YS_OK)
    show("windio v2 alone", &d), fail();
  assert_true(c.rho == 1.225);
  assert_non_null(strstr(ys_turbine_origin(&from, "air_density"), "default 1.225"));
  ys_turbine_free(&a);
  ys_turbine_free(&b);
  ys_turbine_free(&c);
}

/* windio: in a turbine YAML, its inline keys over the file; not with an
 * OpenFAST rotor file. */
static void windio_key_with_overrides(void **state)
{
  const scratch *s = *state;
  ys_turbine t;
  ys_diag d;
  int rc = load_text(s, "turbine.yaml", "windio: " WINDIO_V1 "\ntip_radius: 41\nair_density: 1.1\n",
                     &t, &d);
  if (rc != YS_OK)
    show("windio_key_with_overrides", &d), fail();
  assert_true(t.r_tip == 41.0 && t.rho == 1.1 && t.r_hub == 2.0 && t.n_nodes == 6);
  assert_string_equal(t.name, "turbine");
  ys_turbine_free(&t);
  CHECK_DIAG(
      load_text(s, "both.yaml", "windio: " WINDIO_V1 "\naerodyn: " FST_DIR "/x.dat\n", &t, &d), &d,
      YS_ERR_PARSE, in(s, "both.yaml"), 2, "aerodyn");
  assert_msg_has(&d, "give windio: or aerodyn:, not both");
  CHECK_DIAG(load_text(s, "ref.yaml", "windio: nope.yaml\n", &t, &d), &d, YS_ERR_IO,
             in(s, "ref.yaml"), 1, "windio");
}

/* A copy of `src` with the first `old` replaced by `new`, as dir/name;
 * returns the line of the edit. */
static long edit_copy(const scratch *s, const char *src, const char *name, const char *old,
                      const char *new)
{
  size_t n;
  char *b = slurp(src, &n);
  char *at = strstr(b, old);
  if (at == NULL)
    fail_msg("'%s' is not in %s", old, src);
  long line = 1;
  for (const char *c = b; c < at; c++)
    line += *c == '\n';
  const size_t lo = strlen(old), ln = strlen(new);
  char *out = malloc(n - lo + ln + 1);
  assert_non_null(out);
  memcpy(out, b, (size_t)(at - b));
  memcpy(out + (at - b), new, ln);
  memcpy(out + (at - b) + ln, at + lo, n - (size_t)(at - b) - lo + 1);
  spit_text(in(s, name), out);
  free(out);
  free(b);
  return line;
}

/* Malformed windIO files: each error names the file, the line and the
 * windIO path; nothing is loaded. */
static void windio_malformed(void **state)
{
  const scratch *s = *state;
  static const struct {
    const char *src, *old, *new;
    int status;
    const char *field, *msg;
  } rows[] = {
      {WINDIO_V1, "values: [2.5, 3.0, 2.8, 2.0, 1.4, 1.0]", "values: [2.5, 3.0, 2.8, 2.0, 1.4]",
       YS_ERR_RANGE, "components.blade.outer_shape_bem.chord.values", "5 values, grid has 6"},
      {WINDIO_V1, "values: [0.20943951023931956", "values: [.nan", YS_ERR_NONFINITE,
       "components.blade.outer_shape_bem.twist.values", "not a finite number"},
      {WINDIO_V1, "values: [2.5, 3.0, 2.8", "values: [2.5, -3.0, 2.8", YS_ERR_RANGE,
       "components.blade.outer_shape_bem.chord.values", "not positive"},
      {WINDIO_V1, "labels: [Cylinder, Cylinder, Thick", "labels: [Cylinder, Cylinder, Thik",
       YS_ERR_NOT_FOUND, "components.blade.outer_shape_bem.airfoil_position.labels",
       "no airfoil named 'Thik'"},
      {WINDIO_V1, "diameter: 4.0", "diameter: '4.0'", YS_ERR_PARSE, "components.hub.diameter",
       "quoted"},
      {WINDIO_V1, "number_of_blades: 3", "number_of_blades: 2.5", YS_ERR_PARSE,
       "assembly.number_of_blades", "integer"},
      {WINDIO_V1, "grid: [0.0, 0.10526315789473684", "grid: [0.1, 0.10526315789473684",
       YS_ERR_RANGE, "components.blade.outer_shape_bem.airfoil_position.grid", "run from"},
      {WINDIO_V1, "grid: [-3.141592653589793, 0.0, 3.141592653589793]",
       "grid: [-2.0, 0.0, 3.141592653589793]", YS_ERR_RANGE, "airfoils.polars.c_l.grid",
       "must cover [-180, 180] deg"},
      {WINDIO_V1, "outer_shape_bem:", "outer_shape_xyz:", YS_ERR_PARSE,
       "components.blade.outer_shape_bem", "missing"},
      {WINDIO_V2, "weight: [1.0]", "weight: [0.5, 0.5]", YS_ERR_RANGE,
       "components.blade.outer_shape.airfoils.weight", "2 weights for 1 configurations"},
      {WINDIO_V2, "uptilt: 5.0", "uptilt: [5.0]", YS_ERR_PARSE,
       "components.drivetrain.outer_shape.uptilt", "expected a number"},
      {WINDIO_V2, "configuration: [default]", "configuration: [clean]", YS_ERR_NOT_FOUND,
       "components.blade.outer_shape.airfoils.configuration", "no polar set 'clean'"},
  };
  for (size_t i = 0; i < sizeof(rows) / sizeof(rows[0]); i++) {
    char name[32];
    snprintf(name, sizeof(name), "bad%zu.yaml", i);
    const long line = edit_copy(s, rows[i].src, name, rows[i].old, rows[i].new);
    ys_turbine t;
    ys_diag d;
    const int rc = load(in(s, name), &t, &d);
    /* The line of the edit, or of the mapping or list that holds it. */
    char buf[1400];
    ys_diag_format(&d, buf, sizeof(buf));
    if (rc != rows[i].status || strcmp(d.file, in(s, name)) != 0 || d.line <= 0 || d.line > line ||
        line - d.line > 3 || strcmp(d.field, rows[i].field) != 0 ||
        strstr(d.msg, rows[i].msg) == NULL)
      fail_msg("row %zu: got %d \"%s\"; want %d at line %ld of %s, field %s, \"%s\"", i, rc, buf,
               rows[i].status, line, name, rows[i].field, rows[i].msg);
    print_message("row %zu: %s\n", i, buf);
  }
}

/* A node between two stations of different airfoils gets their blend:
 * here a chord node at z = 25 m between Thick (last at 20 m) and Thin
 * (first at 30 m). The model blends two nodes' polars linearly in r and
 * interpolates chord and twist linearly, so the rotor is the deck's, whose
 * nodes at 22 and 32 m are those stations: the same C_p. */
static void windio_blend_between_airfoils(void **state)
{
  const scratch *s = *state;
  edit_copy(s, WINDIO_V1, "blend.yaml",
            "grid: [0.0, 0.10526315789473684, 0.2631578947368421, 0.5263157894736842, "
            "0.7894736842105263, 1.0]\n                values: [2.5, 3.0, 2.8, 2.0, 1.4, 1.0]",
            "grid: [0.0, 0.10526315789473684, 0.2631578947368421, 0.5263157894736842, "
            "0.6578947368421053, 0.7894736842105263, 1.0]\n                values: [2.5, 3.0, "
            "2.8, 2.0, 1.7, 1.4, 1.0]");
  ys_turbine a = {0}, b = {0};
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys_turbine_load(FST, &a, &d), YS_OK);
  load_ok(in(s, "blend.yaml"), &b);
  assert_int_equal(b.n_nodes, 7);
  assert_int_equal(b.n_polars, 4);
  ys_assert_near(b.node_r[4], 27.0, 1e-12);
  const ys_polar *p = &b.polars[b.node_polar[4]];
  double cl, cd;
  ys_polar_eval(p, 0.0, &cl, &cd);
  ys_assert_near(cl, 0.5 * 0.3 + 0.5 * 0.4, 1e-12);
  ys_assert_near(cd, 0.5 * 0.015 + 0.5 * 0.0065, 1e-12);
  same_cp(&a, &b, "blend");
  ys_turbine_free(&a);
  ys_turbine_free(&b);
}

/* A curved blade from each kind of file: the AeroDyn blade file's BlCrvAC
 * and BlSwpAC columns, a windIO reference axis' x and y (on the node grid),
 * the YAML rows' fifth and sixth values; the deck and the windIO file of
 * the same curved blade give the same C_p, which the curvature moves. */
static void curved_blade_read(void **state)
{
  const scratch *s = *state;
  /* the deck: x = -0.5 m z / 38 m out of plane, y = 0.1 m z / 38 m */
  static const double span[6] = {0.0, 4.0, 10.0, 20.0, 30.0, 37.9999};
  for (int k = 0; k < 6; k++) {
    char v[32];
    snprintf(v, sizeof(v), "%.17g", -0.5 * span[k] / 38.0);
    set_token(in(s, BL), 7 + k, 2, v);
    snprintf(v, sizeof(v), "%.17g", 0.1 * span[k] / 38.0);
    set_token(in(s, BL), 7 + k, 3, v);
    /* a consistent file: BlCrvAng is the prebend's slope */
    snprintf(v, sizeof(v), "%.17g", atan(-0.5 / 38.0) * 180.0 / M_PI);
    set_token(in(s, BL), 7 + k, 4, v);
  }
  ys_turbine a = {0}, b = {0}, c = {0}, straight = {0};
  load_ok(in(s, "turbine.yaml"), &a);
  assert_int_equal(ys_turbine_curved(&a), 1);
  for (size_t k = 0; k < a.n_nodes; k++) {
    ys_assert_near(a.node_prebend[k], -0.5 * span[k] / 38.0, 1e-15);
    ys_assert_near(a.node_sweep[k], 0.1 * span[k] / 38.0, 1e-15);
  }
  /* windIO v1 with the same axis */
  edit_copy(s, WINDIO_V1, "curved1.yaml",
            "x:\n                    grid: [0.0, 1.0]\n                    values: [0.0, 0.0]",
            "x:\n                    grid: [0.0, 1.0]\n                    values: [0.0, -0.5]");
  edit_copy(s, in(s, "curved1.yaml"), "curved.yaml",
            "y:\n                    grid: [0.0, 1.0]\n                    values: [0.0, 0.0]",
            "y:\n                    grid: [0.0, 1.0]\n                    values: [0.0, 0.1]");
  ys_turbine_origins from;
  ys_diag d;
  ys_diag_clear(&d);
  if (ys_turbine_load_traced(in(s, "curved.yaml"), &b, &from, &d) != YS_OK)
    show("curved windIO", &d), fail();
  assert_int_equal(b.n_nodes, a.n_nodes);
  for (size_t k = 0; k < b.n_nodes; k++) {
    const double z = b.node_r[k] - b.r_hub;
    ys_assert_near(b.node_prebend[k], -0.5 * z / 38.0, 1e-14);
    ys_assert_near(b.node_sweep[k], 0.1 * z / 38.0, 1e-14);
  }
  assert_non_null(strstr(ys_turbine_origin(&from, "prebend"), "reference_axis.x"));
  /* The same lean, the deck's stated (BlCrvAng, AeroDyn's rule), the
   * windIO file's from the slope (CCBlade's), and both along the curved
   * axis: the same C_p. */
  assert_non_null(a.node_crvang);
  assert_null(b.node_crvang);
  ys_model m;
  ys_model_default(&m);
  same_cp(&a, &b, "curved");
  /* the stated angle is the one used: BlCrvAng 0 leans no element */
  ys_turbine a0 = {0};
  assert_int_equal(ys_turbine_copy(&a0, &a), YS_OK);
  for (size_t k = 0; k < a0.n_nodes; k++)
    a0.node_crvang[k] = 0.0;
  double cp_0, cp_1;
  assert_int_equal(ys_turbine_cp_at(&a0, &m, 7.5, &cp_0), YS_OK);
  assert_int_equal(ys_turbine_cp_at(&a, &m, 7.5, &cp_1), YS_OK);
  print_message("C_p at TSR 7.5: BlCrvAng as the slope %.9f, BlCrvAng 0 %.9f\n", cp_1, cp_0);
  assert_true(fabs(cp_0 / cp_1 - 1.0) > 1e-5);
  ys_turbine_free(&a0);
  /* and the curvature is felt: against the straight deck */
  assert_int_equal(ys_turbine_load(FST, &straight, &d), YS_OK);
  double cp_c, cp_s;
  assert_int_equal(ys_turbine_cp_at(&a, &m, 7.5, &cp_c), YS_OK);
  assert_int_equal(ys_turbine_cp_at(&straight, &m, 7.5, &cp_s), YS_OK);
  print_message("C_p at TSR 7.5: curved %.9f, straight %.9f (%.2e)\n", cp_c, cp_s,
                cp_c / cp_s - 1.0);
  assert_true(fabs(cp_c / cp_s - 1.0) > 1e-4);
  /* YAML rows of six: r, chord, twist, airfoil, prebend, sweep */
  copy_file(FIXTURES "/flat.dat", in(s, "flat.dat"));
  copy_file(FIXTURES "/round.dat", in(s, "round.dat"));
  edit_copy(s, FIXTURES "/inline.yaml", "rows6.yaml",
            "  - [2.0, 2.5, 10.0, round]\n  - [20.0, 2.0, 5.0, 2]\n  - [40.0, 1.0, 0.0, \"flat\"]",
            "  - [2.0, 2.5, 10.0, round, 0.0, 0.0]\n  - [20.0, 2.0, 5.0, 2, -0.4, 0.1]\n"
            "  - [40.0, 1.0, 0.0, \"flat\", -1.2, 0.0]");
  load_ok(in(s, "rows6.yaml"), &c);
  assert_true(c.node_prebend[1] == -0.4 && c.node_prebend[2] == -1.2 && c.node_sweep[1] == 0.1);
  ys_turbine_free(&c);
  edit_copy(s, FIXTURES "/inline.yaml", "rows5.yaml", "  - [20.0, 2.0, 5.0, 2]",
            "  - [20.0, 2.0, 5.0, 2, -0.4, 0.0]");
  CHECK_DIAG(load(in(s, "rows5.yaml"), &c, &d), &d, YS_ERR_PARSE, in(s, "rows5.yaml"), 20, "blade");
  assert_msg_has(&d, "every row gives the same");
  ys_turbine_free(&a);
  ys_turbine_free(&b);
  ys_turbine_free(&straight);
}

/* discon: or servodyn: naming a file with none of their keys (the shape of
 * /etc/passwd): refused, naming the file and the YAML line. */
static void controller_file_not_a_controller(void **state)
{
  (void)state;
  ys_turbine t;
  ys_diag d;
  const char *yaml = YS_TEST_DATA "/cli/not_a_discon.yaml";
  const char *txt = YS_TEST_DATA "/cli/not_a_controller.txt";
  CHECK_DIAG(load(yaml, &t, &d), &d, YS_ERR_PARSE, txt, 0, "");
  assert_msg_has(&d, "not a ROSCO DISCON.IN file");
  assert_msg_has(&d, "(named at " YS_TEST_DATA "/cli/not_a_discon.yaml:6: discon)");
  ys__lines l;
  assert_int_equal(ys__lines_read(txt, NULL, &l, &d), YS_OK);
  ys__servodyn sd;
  CHECK_DIAG(ys__servodyn_parse(&l, txt, &sd, &d), &d, YS_ERR_PARSE, txt, 0, "");
  assert_msg_has(&d, "not an OpenFAST ServoDyn file");
  ys__lines_free(&l);
}

#include "test_parsers_cases.h"

#define N_BAD_CASES (sizeof(bad_cases) / sizeof(bad_cases[0]))

static long at_resolve(const scratch *s, const char *file, const at *a, long edited)
{
  switch (a->kind) {
  case AT_NONE: return 0;
  case AT_LINE: return a->off;
  case AT_KEY: return key_line(in(s, file), a->text) + a->off;
  case AT_FIND: return find_line(in(s, file), a->text) + a->off;
  case AT_EDIT: return edited;
  }
  return -1;
}

/* A row's scratch folder holds the deck (or nothing); the row is found by
 * its name, which the case array passes as the initial state. */
typedef struct bad_state {
  scratch s;
  const bad_case *row;
} bad_state;

static int bad_setup(void **state)
{
  const char *name = *state;
  const bad_case *row = NULL;
  for (size_t i = 0; i < N_BAD_CASES && !row; i++)
    if (strcmp(bad_cases[i].name, name) == 0)
      row = &bad_cases[i];
  if (row == NULL) {
    fprintf(stderr, "no row '%s' in bad_cases\n", name);
    return -1;
  }
  void *sp;
  if (scratch_setup(&sp) != 0)
    return -1;
  bad_state *b = realloc(sp, sizeof(*b));
  if (b == NULL)
    return -1;
  b->row = row;
  *state = b;
  return deck_copy(&b->s);
}

static void run_bad(void **state)
{
  const bad_state *b = *state;
  const scratch *s = &b->s;
  const bad_case *r = b->row;
  if (r->k_omega2)
    discon_k_omega2(s);
  long edited = 0;
  const char *file = r->file;
  char *yaml = NULL;
  if (r->on == ON_INLINE) {
    edited = r->where.off;
    yaml = text_set_line(inline_ok, edited, r->repl);
    file = "bad.yaml";
    spit_text(in(s, file), yaml);
    free(yaml);
  } else if (r->on == ON_TEXT) {
    if (r->text)
      spit_text(in(s, file), r->text);
  } else if (r->op != E_NONE) {
    if (r->op == E_UNLINK) {
      assert_int_equal(unlink(in(s, file)), 0);
    } else {
      edited = at_resolve(s, file, &r->where, 0);
      if (r->op == E_TOKEN)
        set_token(in(s, file), edited, r->col, r->repl);
      else
        set_line(in(s, file), edited, r->repl);
    }
  }
  ys_diag d;
  int rc;
  if (r->on == ON_POLAR || r->on == ON_FIXTURE) {
    ys_polar p;
    char path[768];
    snprintf(path, sizeof(path), "%s/%s", r->on == ON_FIXTURE ? FIXTURES : s->dir, file);
    rc = load_polar(path, &p, &d);
    if (rc == YS_OK)
      ys_polar_free(&p);
    check_diag(r->name, rc, &d, r->status, path, at_resolve(s, file, &r->at_line, edited),
               r->field);
  } else {
    ys_turbine t;
    const char *yaml_file = r->on == ON_DECK ? "turbine.yaml" : file;
    if (r->on == ON_DECK && r->text) {
      char text[4096];
      snprintf(text, sizeof(text), "%s%s", deck_yaml, r->text);
      spit_text(in(s, "turbine.yaml"), text);
    }
    rc = load(in(s, yaml_file), &t, &d);
    if (rc == YS_OK)
      ys_turbine_free(&t);
    const char *at_file = r->at_file ? r->at_file : file;
    check_diag(r->name, rc, &d, r->status, in(s, at_file),
               at_resolve(s, at_file, &r->at_line, edited), r->field);
  }
  if (r->msg) {
    const char *needle = r->msg[0] == '@' ? in(s, r->msg + 1) : r->msg;
    assert_msg_has(&d, needle);
  }
}

static int bad_teardown(void **state)
{
  return scratch_teardown(state);
}

/* ----------------------------------------------------- internal helpers */

static void internal_helpers(void **state)
{
  (void)state;
  double v = 0;
  assert_int_equal(ys__parse_number("1.5D+01", 7, &v), 0);
  assert_true(v == 15.0);
  assert_int_equal(ys__parse_number("2.31055e+00", 11, &v), 0);
  assert_true(v == 2.31055);
  assert_int_equal(ys__parse_number("NaN", 3, &v), YS__NUM_NONFINITE);
  assert_int_equal(ys__parse_number("1e999", 5, &v), YS__NUM_NONFINITE);
  assert_int_equal(ys__parse_number("12abc", 5, &v), YS__NUM_SYNTAX);
  assert_int_equal(ys__parse_number(" 1", 2, &v), YS__NUM_SYNTAX);
  assert_int_equal(ys__parse_number("", 0, &v), YS__NUM_SYNTAX);
  char *p = ys__path_resolve("/a/b/turbine.yaml", "Airfoils\\x.dat");
  assert_string_equal(p, "/a/b/Airfoils/x.dat");
  free(p);
  p = ys__path_resolve("turbine.yaml", "x.dat");
  assert_string_equal(p, "x.dat");
  free(p);
  p = ys__path_resolve("/a/t.yaml", "/abs/x.dat");
  assert_string_equal(p, "/abs/x.dat");
  free(p);
  char stem[8];
  ys__path_stem("dir.d/NACA64_A17.dat", stem, sizeof(stem));
  assert_string_equal(stem, "NACA64_");
  /* Lines from memory: CRLF cut, last line without newline kept, NUL
   * refused with its line. */
  ys__lines l;
  ys_diag d;
  assert_int_equal(ys__lines_parse("a\r\nb\nc", 6, "mem", &l, &d), YS_OK);
  assert_int_equal(l.n, 3);
  assert_string_equal(l.line[0], "a");
  assert_string_equal(l.line[2], "c");
  ys__lines_free(&l);
  ys_diag_clear(&d);
  CHECK_DIAG(ys__lines_parse("a\nb\0c\n", 6, "mem", &l, &d), &d, YS_ERR_PARSE, "mem", 2, "");
}

#define DECK(f)    cmocka_unit_test_setup_teardown(f, deck_setup, scratch_teardown)
#define SCRATCH(f) cmocka_unit_test_setup_teardown(f, scratch_setup, scratch_teardown)
/* A row of bad_cases, run as its own case under its own name. */
#define BAD(name)                                                                                  \
  {                                                                                                \
#name, run_bad, bad_setup, bad_teardown, (void *)#name                                         \
  }

static void bad_cases_all_registered(void **state);

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(nrel5mw_example),
    cmocka_unit_test(nrel_polars),
    cmocka_unit_test(inline_yaml),
    cmocka_unit_test(mini_deck),
    cmocka_unit_test(internal_helpers),
    cmocka_unit_test(bad_cases_all_registered),
    DECK(deck_as_is),
    DECK(generator_gain_warns),
    DECK(inline_override),
    DECK(override_gearbox),
    DECK(discon_gearbox_fallback),
    DECK(inline_blade_with_aerodyn),
    DECK(inline_airfoils_with_aerodyn),
    DECK(aerodyn_default_density),
    DECK(servodyn_vscontrl1),
    DECK(servodyn_with_inline_gain),
    cmocka_unit_test(fst_deck_is_its_yaml),
    cmocka_unit_test(turbine_sources_recorded),
    SCRATCH(sources_long_path),
    cmocka_unit_test(controller_file_not_a_controller),
    cmocka_unit_test(windio_v1_is_the_deck),
    cmocka_unit_test(windio_v2_is_the_deck),
    SCRATCH(windio_key_with_overrides),
    SCRATCH(windio_malformed),
    SCRATCH(windio_blend_between_airfoils),
    DECK(curved_blade_read),
    SCRATCH(fst_key_with_overrides),
    SCRATCH(fst_default_unresolved),
    SCRATCH(fst_missing_file),
    SCRATCH(yaml_inline_base_ok),
    BAD(yaml_missing_file),
    BAD(yaml_missing_referenced_file),
    BAD(yaml_missing_polar_file),
    BAD(yaml_unknown_key),
    BAD(yaml_unknown_airfoil_key),
    BAD(yaml_duplicate_key),
    BAD(yaml_nan),
    BAD(yaml_nan_plain),
    BAD(yaml_minus_inf),
    BAD(yaml_nan_in_table),
    BAD(yaml_overflow_in_blade),
    BAD(yaml_bad_number),
    BAD(yaml_quoted_number),
    BAD(yaml_fractional_count),
    BAD(yaml_list_for_number),
    BAD(yaml_syntax),
    BAD(yaml_two_documents),
    BAD(yaml_no_document),
    BAD(yaml_blade_row_short),
    BAD(yaml_polar_row_short),
    BAD(yaml_one_blade_row),
    BAD(yaml_alpha_nonmonotonic),
    BAD(yaml_r_nonmonotonic),
    BAD(yaml_negative_chord),
    BAD(yaml_negative_cd),
    BAD(yaml_unknown_airfoil_name),
    BAD(yaml_airfoil_index_range),
    BAD(yaml_missing_tip_radius),
    BAD(yaml_generator_gain_without_gearbox),
    BAD(yaml_missing_gain),
    BAD(yaml_gain_twice),
    BAD(yaml_span_short),
    BAD(polar_span_short),
    BAD(check_names_inline_line),
    BAD(check_names_origin_file),
    BAD(aerodyn_missing_file),
    BAD(aerodyn_afnames_missing_file),
    BAD(aerodyn_row_count),
    BAD(aerodyn_nan),
    BAD(aerodyn_negative_density),
    BAD(aerodyn_bad_number),
    BAD(aerodyn_default_density_unset),
    BAD(aerodyn_missing_key),
    BAD(aerodyn_incol_unsupported),
    BAD(blade_missing_file),
    BAD(blade_row_count),
    BAD(blade_row_not_numbers),
    BAD(blade_row_short),
    BAD(blade_nonmonotonic),
    BAD(blade_nan),
    BAD(blade_negative_chord),
    BAD(blade_zero_chord),
    BAD(blade_afid_above),
    BAD(blade_afid_zero),
    BAD(blade_missing_key),
    BAD(blade_columns_reordered),
    BAD(polar_missing_file),
    BAD(polar_fewer_rows),
    BAD(polar_more_rows),
    BAD(polar_row_not_numbers),
    BAD(polar_row_short),
    BAD(polar_nonmonotonic),
    BAD(polar_repeated_alpha),
    BAD(polar_nan),
    BAD(polar_negative_cd),
    BAD(polar_negative_cd_via_yaml),
    BAD(polar_missing_key),
    BAD(elastodyn_missing_file),
    BAD(elastodyn_nan),
    BAD(elastodyn_fractional_blades),
    BAD(elastodyn_negative_tip),
    BAD(elastodyn_hub_beyond_tip),
    BAD(elastodyn_missing_key),
    BAD(elastodyn_missing_key_inline_hub),
    BAD(servodyn_rejected),
    BAD(discon_missing_file),
    BAD(discon_nan),
    BAD(discon_negative_gain),
    BAD(discon_two_values),
    BAD(discon_missing_key),
    BAD(discon_gearbox_mismatch),
};

/* Every row of bad_cases is a case of the array, once: a row left out would
 * never run. */
static void bad_cases_all_registered(void **state)
{
  (void)state;
  for (size_t i = 0; i < N_BAD_CASES; i++) {
    size_t found = 0;
    for (size_t k = 0; k < sizeof(tests) / sizeof(tests[0]); k++)
      found += strcmp(tests[k].name, bad_cases[i].name) == 0 && tests[k].test_func == run_bad;
    if (found != 1)
      fail_msg("bad_cases row '%s' is in the case array %zu times", bad_cases[i].name, found);
  }
}

YS_TEST_MAIN(tests)
