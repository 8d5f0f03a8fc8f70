/* test_geometry.c: shaft tilt and precone in the blade-element kinematics
 * (docs/model.md, "Rotor geometry"), on the built-in turbine given a tilt
 * and a cone of its own (it has neither), so that none of this needs the
 * reference data:
 * - flat is the flat model's bits: a tilted, coned rotor under
 *   `geometry: flat` is bit for bit the same rotor without tilt and cone
 *   under `geometry: full`;
 * - a tilted rotor in uniform inflow keeps P_r(gamma) = P_r(-gamma) under
 *   the models without a skewed-wake redistribution (the element at
 *   pi - theta for -gamma sees what the element at theta sees for +gamma);
 * - at zero yaw in uniform inflow, a rotor tilted by t is the flat rotor
 *   yawed by t (its shaft turned by t about the vertical instead of the
 *   cross-wind axis: every element a quarter turn on), for the default
 *   model and the paper's;
 * - a cone k scales the paper model's rotor (constant induction, no yaw,
 *   uniform inflow) at a fixed speed by cos^3(k) in torque and thrust, and
 *   C_p is of the swept area pi (R cos k)^2. */
#include <math.h>
#include <string.h>

#include "yawsweep/inflow.h"
#include "yawsweep/solve.h"
#include "yawsweep/turbine.h"
#include "ys__rotor.h" /* the stations' geometry, for curved_stations_are_ccblade */
#include "ys_test.h"
#include "ys_test_model.h"

#define NR 24
#define NA 24 /* a multiple of 4: the quarter turn maps the azimuths onto each other */

/* The built-in turbine with ElastoDyn's tilt and cone (negative: the rotor
 * tilted up, the blades coned upwind), resolved for model wm with geometry
 * geo. */
static void geo_fixture(fixture *f, which_model wm, double tilt_deg, double cone_deg,
                        ys_geometry_kind geo)
{
  memset(f, 0, sizeof(*f));
  load_turbine(T_BUILTIN, &f->t);
  f->t.tilt = tilt_deg * DEG;
  f->t.precone = cone_deg * DEG;
  ys_model_default(&f->m);
  set_model(&f->m, wm);
  f->m.n_radial = NR;
  f->m.n_azimuth = NA;
  f->m.geometry = geo;
  f->m.controller = YS_CONTROLLER_REGION2;
  ys_diag d, note;
  assert_int_equal(ys_turbine_resolve(&f->t, &f->m, &d, &note), YS_OK);
  assert_int_equal(ys_rotor_create(&f->t, NR, NA, &f->rotor), YS_OK);
}

static ys_case *open_case(const fixture *f, double shear, double veer_deg)
{
  const ys_profile p = ys_profile_power_law(shear, veer_deg * DEG);
  ys_case *c = NULL;
  ys_solve_info info;
  const int rc = ys_case_create(f->rotor, f->t.k0, &f->m, &p, &c, &info);
  if (rc != YS_OK)
    fail_msg("aligned reference: %s (%s)", info.reason, ys_strerror(rc));
  return c;
}

static ys_point point(ys_case *c, double yaw_deg, double gain)
{
  ys_point pt;
  const int rc = ys_case_point(c, yaw_deg * DEG, gain, &pt);
  if (rc != YS_OK)
    fail_msg("yaw %g: %s (%s)", yaw_deg, pt.info.reason, ys_strerror(rc));
  return pt;
}

static void flat_is_flat(void **s)
{
  (void)s;
  static const which_model models[] = {M_DEFAULT, M_PAPER, M_GLAUERT};
  for (size_t im = 0; im < sizeof(models) / sizeof(models[0]); im++) {
    fixture a, b;
    geo_fixture(&a, models[im], -6.0, -4.0, YS_GEOMETRY_FLAT);
    geo_fixture(&b, models[im], 0.0, 0.0, YS_GEOMETRY_FULL);
    assert_true(a.t.k0 == b.t.k0);
    ys_case *ca = open_case(&a, 0.2, 10.0), *cb = open_case(&b, 0.2, 10.0);
    for (double yaw = -30.0; yaw <= 30.0; yaw += 15.0) {
      const ys_point pa = point(ca, yaw, 1.1 * a.t.k0), pb = point(cb, yaw, 1.1 * b.t.k0);
      assert_memory_equal(&pa.power_ratio, &pb.power_ratio, sizeof(double));
      assert_memory_equal(&pa.thrust_ratio, &pb.thrust_ratio, sizeof(double));
      assert_memory_equal(&pa.yawed, &pb.yawed, sizeof(ys_state));
      assert_memory_equal(&pa.aligned, &pb.aligned, sizeof(ys_state));
    }
    ys_case_destroy(ca);
    ys_case_destroy(cb);
    fixture_fini(&a);
    fixture_fini(&b);
  }
}

/* The element at pi - theta for -gamma sees what the element at theta sees
 * for +gamma on a tilted rotor without cone: the normal speed and the
 * in-plane cross-flow are the same, the radial part (which a flat element
 * drops) flips. So the models without a skewed-wake redistribution keep
 * the symmetry; Pitt-Peters' first harmonic, whose direction follows the
 * disk's cross-flow (up and to the side), and a cone, which takes the
 * radial part into the normal speed, break it, as on a real rotor. */
static void tilted_symmetric_in_yaw(void **s)
{
  (void)s;
  static const which_model models[] = {M_PAPER, M_SECTOR};
  for (size_t im = 0; im < sizeof(models) / sizeof(models[0]); im++) {
    fixture f, ff;
    geo_fixture(&f, models[im], -6.0, 0.0, YS_GEOMETRY_FULL);
    geo_fixture(&ff, models[im], -6.0, 0.0, YS_GEOMETRY_FLAT);
    ys_case *c = open_case(&f, 0.0, 0.0), *cf = open_case(&ff, 0.0, 0.0);
    for (double yaw = 10.0; yaw <= 30.0; yaw += 10.0) {
      const ys_point a = point(c, yaw, f.t.k0), b = point(c, -yaw, f.t.k0);
      ys_assert_near(a.power_ratio, b.power_ratio, 1e-9);
      ys_assert_near(a.rotor_speed_ratio, b.rotor_speed_ratio, 1e-9);
      ys_assert_near(a.thrust_ratio, b.thrust_ratio, 1e-9);
      /* and the tilt is felt: against the same rotor taken flat */
      const ys_point p = point(cf, yaw, ff.t.k0);
      if (!(fabs(a.power_ratio - p.power_ratio) > 1e-4))
        fail_msg("%s, yaw %g: tilted P_r %.9f, flat %.9f", MODEL_NAME[models[im]], yaw,
                 a.power_ratio, p.power_ratio);
    }
    ys_case_destroy(c);
    ys_case_destroy(cf);
    fixture_fini(&f);
    fixture_fini(&ff);
  }
}

static void tilt_is_a_turned_shaft(void **s)
{
  (void)s;
  static const which_model models[] = {M_DEFAULT, M_PAPER, M_HECK};
  static const double tilts[] = {5.0, 12.0};
  for (size_t im = 0; im < sizeof(models) / sizeof(models[0]); im++)
    for (size_t it = 0; it < 2; it++) {
      fixture ft, ff;
      /* ElastoDyn's sign: -t tilts the rotor up by t */
      geo_fixture(&ft, models[im], -tilts[it], 0.0, YS_GEOMETRY_FULL);
      geo_fixture(&ff, models[im], 0.0, 0.0, YS_GEOMETRY_FULL);
      /* the same gain for both: the flat rotor's K_0 */
      ft.t.k0 = ff.t.k0;
      ys_case *ct = open_case(&ft, 0.0, 0.0), *cf = open_case(&ff, 0.0, 0.0);
      const ys_state *t = ys_case_aligned(ct);
      const ys_point p = point(cf, tilts[it], ff.t.k0);
      const ys_state *y = &p.yawed;
      ys_assert_near(t->omega, y->omega, 1e-9 * y->omega);
      ys_assert_near(t->power, y->power, 1e-8 * y->power);
      ys_assert_near(t->thrust, y->thrust, 1e-8 * y->thrust);
      ys_assert_near(t->induction, y->induction, 1e-8);
      /* a turned shaft loses power */
      assert_true(t->power < ys_case_aligned(cf)->power);
      ys_case_destroy(ct);
      ys_case_destroy(cf);
      fixture_fini(&ft);
      fixture_fini(&ff);
    }
}

static void cone_scales(void **s)
{
  (void)s;
  const double cone = 5.0 * DEG;
  fixture fc, ff;
  geo_fixture(&fc, M_PAPER, 0.0, -5.0, YS_GEOMETRY_FULL);
  geo_fixture(&ff, M_PAPER, 0.0, 0.0, YS_GEOMETRY_FULL);
  ys_case *cc = open_case(&fc, 0.0, 0.0), *cf = open_case(&ff, 0.0, 0.0);
  const double c3 = pow(cos(cone), 3.0);
  for (double omega = 0.6; omega <= 1.4; omega += 0.4) {
    ys_state a, b;
    assert_int_equal(ys_case_eval(cc, 0.0, omega, &a), YS_OK);
    assert_int_equal(ys_case_eval(cf, 0.0, omega, &b), YS_OK);
    ys_assert_near(a.torque, c3 * b.torque, 1e-12 * fabs(b.torque));
    ys_assert_near(a.thrust, c3 * b.thrust, 1e-12 * fabs(b.thrust));
    /* C_p of the swept area */
    const double r = fc.t.r_tip * cos(cone), u = fc.m.u_hub;
    ys_assert_near(a.cp, a.power / (0.5 * fc.t.rho * M_PI * r * r * u * u * u), 1e-12 * a.cp);
  }
  ys_case_destroy(cc);
  ys_case_destroy(cf);
  fixture_fini(&fc);
  fixture_fini(&ff);
}

/* The built-in turbine scaled by f in the radius (hub, tip and nodes;
 * the chords and twists stay with their nodes), given a prebend of
 * slope m (x = m r at every node) and a sweep y0, and the tilt and cone
 * (ElastoDyn's signs), resolved for model wm. */
static void curved_fixture(fixture *f, which_model wm, double scale, double slope, double y0,
                           double tilt_deg, double cone_deg, ys_geometry_kind geo)
{
  memset(f, 0, sizeof(*f));
  load_turbine(T_BUILTIN, &f->t);
  f->t.r_tip *= scale;
  f->t.r_hub *= scale;
  for (size_t i = 0; i < f->t.n_nodes; i++) {
    f->t.node_r[i] *= scale;
    f->t.node_prebend[i] = slope * f->t.node_r[i];
    f->t.node_sweep[i] = y0;
  }
  f->t.tilt = tilt_deg * DEG;
  f->t.precone = cone_deg * DEG;
  ys_model_default(&f->m);
  set_model(&f->m, wm);
  f->m.n_radial = NR;
  f->m.n_azimuth = NA;
  f->m.geometry = geo;
  f->m.controller = YS_CONTROLLER_REGION2;
  ys_diag d, note;
  if (ys_turbine_check(&f->t, "curved", &d) != YS_OK)
    fail_msg("curved turbine: %s: %s", d.field, d.msg);
  assert_int_equal(ys_turbine_resolve(&f->t, &f->m, &d, &note), YS_OK);
  assert_int_equal(ys_rotor_create(&f->t, NR, NA, &f->rotor), YS_OK);
}

/* A straight blade coned upwind by k is, element for element, a blade on
 * a flat hub whose axis leans by k: stations at r cos(k) (the radii
 * scaled by cos(k)) with the prebend x = -tan(k) r. Same place (x_a, z_a)
 * = (-r sin k, r cos k), same local cone, ds = dr' / cos(k) = dr, same
 * distance from the shaft and swept radius. With constant induction (the
 * paper's model: nothing else depends on r) the loads at a fixed rotor
 * speed are the same to rounding, with tilt, shear and yaw. And the
 * prebend is felt: against the straight, unconed rotor of the same radii. */
static void prebend_is_a_cone(void **s)
{
  (void)s;
  const double k = 6.0 * DEG;
  fixture fc, fb, fs;
  geo_fixture(&fc, M_PAPER, -5.0, -6.0, YS_GEOMETRY_FULL);
  curved_fixture(&fb, M_PAPER, cos(k), -tan(k), 0.0, -5.0, 0.0, YS_GEOMETRY_FULL);
  curved_fixture(&fs, M_PAPER, cos(k), 0.0, 0.0, -5.0, 0.0, YS_GEOMETRY_FULL);
  assert_int_equal(ys_turbine_curved(&fb.t), 1);
  /* no veer: the profile gives it over the rotor's diameter, and the two
   * rotors' tip radii differ */
  ys_case *cc = open_case(&fc, 0.2, 0.0), *cb = open_case(&fb, 0.2, 0.0),
          *cs = open_case(&fs, 0.2, 0.0);
  for (double yaw = -20.0; yaw <= 20.0; yaw += 20.0)
    for (double omega = 0.7; omega <= 1.3; omega += 0.3) {
      ys_state a, b, c;
      assert_int_equal(ys_case_eval(cc, yaw * DEG, omega, &a), YS_OK);
      assert_int_equal(ys_case_eval(cb, yaw * DEG, omega, &b), YS_OK);
      assert_int_equal(ys_case_eval(cs, yaw * DEG, omega, &c), YS_OK);
      ys_assert_near(b.torque, a.torque, 1e-12 * fabs(a.torque));
      ys_assert_near(b.thrust, a.thrust, 1e-12 * fabs(a.thrust));
      ys_assert_near(b.cp, a.cp, 1e-12 * fabs(a.cp));
      if (!(fabs(b.torque - c.torque) > 3e-4 * fabs(c.torque)))
        fail_msg("yaw %g, omega %g: prebent torque %.9g, straight %.9g", yaw, omega, b.torque,
                 c.torque);
    }
  ys_case_destroy(cc);
  ys_case_destroy(cb);
  ys_case_destroy(cs);
  fixture_fini(&fc);
  fixture_fini(&fb);
  fixture_fini(&fs);
}

/* Offsets without slope on a flat hub and shaft, in uniform inflow: the
 * elements move (downwind by x0, across by y0) but lean no more, sweep no
 * wind and feel the same wind: every model gives the straight blade's
 * state to rounding. Under geometry flat a curved blade is the flat
 * model's bits. */
static void offsets_without_slope(void **s)
{
  (void)s;
  static const which_model models[] = {M_DEFAULT, M_PAPER};
  for (size_t im = 0; im < sizeof(models) / sizeof(models[0]); im++) {
    fixture fo, fs, ff;
    curved_fixture(&fo, models[im], 1.0, 0.0, 0.0, 0.0, 0.0, YS_GEOMETRY_FULL);
    for (size_t i = 0; i < fo.t.n_nodes; i++)
      fo.t.node_prebend[i] = -2.0;
    fixture_fini(&fo);
    memset(&fo, 0, sizeof(fo));
    curved_fixture(&fo, models[im], 1.0, 0.0, 1.5, 0.0, 0.0, YS_GEOMETRY_FULL);
    curved_fixture(&fs, models[im], 1.0, 0.0, 0.0, 0.0, 0.0, YS_GEOMETRY_FULL);
    curved_fixture(&ff, models[im], 1.0, -0.05, 1.5, -6.0, -4.0, YS_GEOMETRY_FLAT);
    assert_int_equal(ys_turbine_curved(&fo.t), 1);
    /* one K_0 for both (the design point solves each to its tolerance) */
    fo.t.k0 = fs.t.k0;
    ys_case *co = open_case(&fo, 0.0, 0.0), *cs = open_case(&fs, 0.0, 0.0);
    for (double yaw = 0.0; yaw <= 30.0; yaw += 15.0) {
      const ys_point a = point(co, yaw, fo.t.k0), b = point(cs, yaw, fs.t.k0);
      ys_assert_near(a.power_ratio, b.power_ratio, 1e-10);
      ys_assert_near(a.yawed.power, b.yawed.power, 1e-10 * b.yawed.power);
      ys_assert_near(a.yawed.thrust, b.yawed.thrust, 1e-10 * b.yawed.thrust);
    }
    ys_case_destroy(co);
    ys_case_destroy(cs);
    /* flat: the curved, tilted, coned rotor is the straight one's bits */
    ys_case *cf = open_case(&ff, 0.2, 10.0), *c0 = open_case(&fs, 0.2, 10.0);
    for (double yaw = -30.0; yaw <= 30.0; yaw += 30.0) {
      const ys_point a = point(cf, yaw, 1.1 * ff.t.k0), b = point(c0, yaw, 1.1 * fs.t.k0);
      assert_memory_equal(&a.yawed, &b.yawed, sizeof(ys_state));
      assert_memory_equal(&a.aligned, &b.aligned, sizeof(ys_state));
    }
    ys_case_destroy(cf);
    ys_case_destroy(c0);
    fixture_fini(&fo);
    fixture_fini(&fs);
    fixture_fini(&ff);
  }
}

/* A sweep y on a coned rotor turns the rotation's wind into the blade's
 * normal, -Omega y sin(k) (CCBlade's Vrot_x), beside the wind's U cos(k):
 * in uniform inflow without yaw, a blade swept by y0 at wind U is the
 * straight blade at U' = U - Omega y0 tan(k), element for element (the
 * heights it moves to do not matter there): the same thrust, and the
 * torque with the normal force's moment on the swept elements, y0 sin(k)
 * F_n = y0 tan(k) T, so that the power is F . v. */
static void sweep_is_a_slower_wind(void **s)
{
  (void)s;
  const double k = 5.0 * DEG, y0 = 2.0, omega = 1.1;
  /* the BEM's too: each element solves its own V_x and V_y */
  static const which_model models[] = {M_PAPER, M_DEFAULT};
  for (size_t im = 0; im < 2; im++) {
    fixture fw, fs;
    curved_fixture(&fw, models[im], 1.0, 0.0, y0, 0.0, -5.0, YS_GEOMETRY_FULL);
    curved_fixture(&fs, models[im], 1.0, 0.0, 0.0, 0.0, -5.0, YS_GEOMETRY_FULL);
    fs.m.u_hub = fw.m.u_hub - omega * y0 * tan(k);
    ys_case *cw = open_case(&fw, 0.0, 0.0), *cs = open_case(&fs, 0.0, 0.0);
    ys_state a, b;
    assert_int_equal(ys_case_eval(cw, 0.0, omega, &a), YS_OK);
    assert_int_equal(ys_case_eval(cs, 0.0, omega, &b), YS_OK);
    ys_assert_near(a.torque, b.torque + y0 * tan(k) * b.thrust, 1e-9 * fabs(b.torque));
    ys_assert_near(a.thrust, b.thrust, 1e-9 * fabs(b.thrust));
    ys_case_destroy(cw);
    ys_case_destroy(cs);
    fixture_fini(&fw);
    fixture_fini(&fs);
  }
}

/* The stations of a curved blade (prebend -3.5 (r/R)^2 m, sweep 0.8 r/R
 * m) on a rotor tilted 5 deg and coned 4 deg, against CCBlade's
 * definecurvature written out here: the place (x_a, z_a, y_a), the local
 * cone atan2(-dx_a, dz_a) of the segment, ds/dr and -y sin(cone); the
 * heights the profile is sampled at (a linear profile returns them), and
 * the normal wind of both models' fields at zero yaw, with the local cone. */
static void curved_stations_are_ccblade(void **s)
{
  (void)s;
  fixture f;
  curved_fixture(&f, M_DEFAULT, 1.0, 0.0, 0.0, -5.0, -4.0, YS_GEOMETRY_FULL);
  const double R = f.t.r_tip;
  for (size_t i = 0; i < f.t.n_nodes; i++) {
    const double q = f.t.node_r[i] / R;
    f.t.node_prebend[i] = -3.5 * q * q;
    f.t.node_sweep[i] = 0.8 * q;
  }
  ys_rotor_destroy(f.rotor);
  assert_int_equal(ys_rotor_create(&f.t, NR, NA, &f.rotor), YS_OK);
  ys__geom g;
  ys__rotor_geom(f.rotor, 1, &g);
  assert_true(g.on && g.st != NULL);
  const double pc = 4.0 * DEG, tau = 5.0 * DEG, zh = f.t.z_hub;
  const double *rr = ys_rotor_radii(f.rotor);
  double sm[NR * NA], da[NR * NA], field[3 * NR * NA], pfield[2 * NR * NA], skew, pp[NA];
  const ys_profile lin = ys_profile_power_law(1.0, 0.0), flat = ys_profile_power_law(0.0, 0.0);
  ys__rotor_samples(f.rotor, &lin, &g, sm, da);
  for (size_t j = 0; j < NR; j++) {
    const double r = rr[j];
    size_t i = 0;
    while (i + 2 < f.t.n_nodes && f.t.node_r[i + 1] <= r)
      i++;
    const double h = f.t.node_r[i + 1] - f.t.node_r[i], w = (r - f.t.node_r[i]) / h;
    const double x = f.t.node_prebend[i] + w * (f.t.node_prebend[i + 1] - f.t.node_prebend[i]);
    const double y = f.t.node_sweep[i] + w * (f.t.node_sweep[i + 1] - f.t.node_sweep[i]);
    const double xs = (f.t.node_prebend[i + 1] - f.t.node_prebend[i]) / h;
    const double ys = (f.t.node_sweep[i + 1] - f.t.node_sweep[i]) / h;
    const double x_az = -r * sin(pc) + x * cos(pc), z_az = r * cos(pc) + x * sin(pc);
    const double cone = atan2(-(-sin(pc) + xs * cos(pc)), cos(pc) + xs * sin(pc));
    const ys__gstation *c = &g.st[j];
    ys_assert_near(c->xa, x_az, 1e-12);
    ys_assert_near(c->za, z_az, 1e-12);
    ys_assert_near(c->ya, y, 1e-12);
    ys_assert_near(c->cos_k, cos(cone), 1e-14);
    ys_assert_near(c->sin_k, sin(cone), 1e-14);
    ys_assert_near(c->kds, sqrt(1.0 + xs * xs + ys * ys), 1e-14);
    ys_assert_near(c->vxr, -y * sin(cone), 1e-14);
    for (size_t k = 0; k < NA; k++) {
      const double th = 2.0 * M_PI * (double)k / NA;
      const double z = zh + (y * sin(th) + z_az * cos(th)) * cos(tau) - x_az * sin(tau);
      ys_assert_near(sm[j * NA + k] * zh, z, 1e-9);
    }
  }
  /* the normal wind at zero yaw in uniform inflow: W = (cos tau, 0, sin tau) */
  ys__rotor_samples(f.rotor, &flat, &g, sm, da);
  assert_int_equal(ys__rotor_field_sector_at(f.rotor, sm, da, 0.0, &g, field, &skew, pp), YS_OK);
  assert_int_equal(ys__rotor_field_at(f.rotor, sm, da, 0.0, &g, pfield), YS_OK);
  for (size_t j = 0; j < NR; j++)
    for (size_t k = 0; k < NA; k++) {
      const double th = 2.0 * M_PI * (double)k / NA;
      const double ck = g.st[j].cos_k, sk = g.st[j].sin_k;
      ys_assert_near(field[j * NA + k], ck * cos(tau) + sk * cos(th) * sin(tau), 1e-12);
      const double a = tau * cos(th), b = -tau * sin(th);
      ys_assert_near(pfield[j * NA + k], ck * cos(a) * cos(b) + sk * sin(a), 1e-12);
    }
  fixture_fini(&f);
}

/* On the aligned rotor in uniform inflow the axisymmetric BEM and the
 * sector BEM solve the same elements (rotor-normal closure, no skew
 * model, no tilt), a curved blade's too: each element's own speeds in
 * both, so the design point (TSR*, C_p*, K_0), which the axisymmetric BEM
 * finds, is the sector BEM's. And K_0 from the design point is of the
 * curved swept area: the aligned rotor runs at TSR*. */
static void curved_bem_is_sector(void **s)
{
  (void)s;
  fixture fb, fs;
  curved_fixture(&fb, M_BEM, 1.0, -0.05, 1.5, 0.0, -4.0, YS_GEOMETRY_FULL);
  curved_fixture(&fs, M_SECTOR, 1.0, -0.05, 1.5, 0.0, -4.0, YS_GEOMETRY_FULL);
  fb.m.bem.momentum = fs.m.bem.momentum = YS_MOMENTUM_NORMAL;
  ys_case *cb = open_case(&fb, 0.0, 0.0), *cs = open_case(&fs, 0.0, 0.0);
  for (double omega = 0.8; omega <= 1.4; omega += 0.3) {
    ys_state a, b;
    assert_int_equal(ys_case_eval(cb, 0.0, omega, &a), YS_OK);
    assert_int_equal(ys_case_eval(cs, 0.0, omega, &b), YS_OK);
    ys_assert_near(a.torque, b.torque, 1e-9 * fabs(b.torque));
    ys_assert_near(a.thrust, b.thrust, 1e-9 * fabs(b.thrust));
  }
  ys_case_destroy(cb);
  ys_case_destroy(cs);
  fixture_fini(&fb);
  fixture_fini(&fs);
  /* the design point of a curved, coned rotor */
  fixture fk;
  memset(&fk, 0, sizeof(fk));
  load_turbine(T_BUILTIN, &fk.t);
  fk.t.precone = -4.0 * DEG;
  for (size_t i = 0; i < fk.t.n_nodes; i++)
    fk.t.node_prebend[i] = -3.0 * pow(fk.t.node_r[i] / fk.t.r_tip, 2.0);
  fk.t.k0_from_tsr = 1;
  ys_model_default(&fk.m);
  set_model(&fk.m, M_BEM);
  fk.m.n_radial = NR;
  fk.m.n_azimuth = NA;
  fk.m.controller = YS_CONTROLLER_REGION2;
  ys_diag d, note;
  assert_int_equal(ys_turbine_resolve(&fk.t, &fk.m, &d, &note), YS_OK);
  assert_int_equal(ys_rotor_create(&fk.t, NR, NA, &fk.rotor), YS_OK);
  ys_case *ck = open_case(&fk, 0.0, 0.0);
  const ys_state *al = ys_case_aligned(ck);
  const double tsr = al->omega * fk.t.r_tip / fk.m.u_hub;
  print_message("curved design point: TSR* %.6f, the aligned rotor's %.6f\n", fk.t.tsr_opt, tsr);
  ys_assert_near(tsr, fk.t.tsr_opt, 1e-6 * fk.t.tsr_opt);
  ys_case_destroy(ck);
  fixture_fini(&fk);
}

/* C_p is of the swept area pi z_a(R)^2: a cone k and a tip prebend x_R
 * make the tip R cos(k) + x_R sin(k) from the shaft (CCBlade's rotor
 * radius), here with k = 4 deg upwind and the tip 3.5 m upwind. */
static void swept_radius_with_prebend(void **s)
{
  (void)s;
  fixture f;
  curved_fixture(&f, M_PAPER, 1.0, 0.0, 0.0, 0.0, -4.0, YS_GEOMETRY_FULL);
  const double xr = -3.5;
  for (size_t i = 0; i < f.t.n_nodes; i++)
    f.t.node_prebend[i] = xr * pow(f.t.node_r[i] / f.t.r_tip, 2.0);
  ys_rotor_destroy(f.rotor);
  assert_int_equal(ys_rotor_create(&f.t, NR, NA, &f.rotor), YS_OK);
  ys_case *c = open_case(&f, 0.0, 0.0);
  ys_state a;
  assert_int_equal(ys_case_eval(c, 0.0, 1.0, &a), YS_OK);
  const double k = 4.0 * DEG, r = f.t.r_tip * cos(k) + xr * sin(k), u = f.m.u_hub;
  ys_assert_near(a.cp, a.power / (0.5 * f.t.rho * M_PI * r * r * u * u * u), 1e-12 * a.cp);
  ys_case_destroy(c);
  fixture_fini(&f);
}

/* Bad geometry: a tilt or cone outside (-90, 90) deg is refused naming it. */
static void geometry_checked(void **s)
{
  (void)s;
  ys_turbine t = {0};
  load_turbine(T_BUILTIN, &t);
  ys_diag d;
  t.tilt = 95.0 * DEG;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "tilt_deg");
  t.tilt = NAN;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_NONFINITE);
  t.tilt = 0.0;
  t.precone = -91.0 * DEG;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "precone_deg");
  t.precone = 0.0;
  /* A curved blade: offsets finite, within R / 4, at most 45 deg off. */
  t.node_prebend[3] = NAN;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_NONFINITE);
  assert_string_equal(d.field, "blade.prebend");
  t.node_prebend[3] = 0.3 * t.r_tip;
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "blade.prebend");
  t.node_prebend[3] = 0.0;
  t.node_sweep[5] = 1.01 * (t.node_r[5] - t.node_r[4]);
  assert_int_equal(ys_turbine_check(&t, "builtin", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "blade.sweep");
  printf("    -> %s: %s\n", d.field, d.msg);
  ys_turbine_free(&t);
  ys_model m;
  ys_model_default(&m);
  char why[128];
  assert_int_equal(ys_model_set_geometry(&m, "bent", why, sizeof(why)), YS_ERR_PARSE);
  assert_non_null(strstr(why, "full, flat"));
  m.geometry = (ys_geometry_kind)7;
  assert_int_equal(ys_model_check(&m, "job", &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "geometry");
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(flat_is_flat),           cmocka_unit_test(tilted_symmetric_in_yaw),
    cmocka_unit_test(tilt_is_a_turned_shaft), cmocka_unit_test(cone_scales),
    cmocka_unit_test(geometry_checked),       cmocka_unit_test(prebend_is_a_cone),
    cmocka_unit_test(offsets_without_slope),  cmocka_unit_test(swept_radius_with_prebend),
    cmocka_unit_test(sweep_is_a_slower_wind), cmocka_unit_test(curved_stations_are_ccblade),
    cmocka_unit_test(curved_bem_is_sector),
};

YS_TEST_MAIN(tests)
