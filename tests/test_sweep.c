/* test_sweep.c: yaw sub-ranges of a pair ((shear, veer) at one wind speed,
 * yawsweep/sweep.h).
 * The sweep service cuts a pair into runs of yaws when a job has too few
 * pairs for its workers, and solves the pair's aligned reference only once:
 * the cells must be bit for bit those of the whole pair whatever the cut and
 * wherever the reference came from, for every model and solver (a solver
 * that carried state from one yaw to the next would break this), and a
 * table stored in pieces must be the table stored whole. */
#define _GNU_SOURCE /* nftw's FTW_DEPTH | FTW_PHYS */
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "yawsweep/job.h"
#include "yawsweep/solve.h"
#include "yawsweep/sweep.h"
#include "yawsweep/table.h"
#include "ys__case_ref.h"
#include "ys__scale.h"
#include "ys_test.h"

static char g_dir[64];
static char g_old_cwd[4096];

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(path);
}

static int setup_dir(void **state)
{
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/ys_sweep_XXXXXX");
  if (mkdtemp(g_dir) == NULL || getcwd(g_old_cwd, sizeof(g_old_cwd)) == NULL || chdir(g_dir) != 0)
    return -1;
  return 0;
}

static int teardown_dir(void **state)
{
  (void)state;
  if (chdir(g_old_cwd) != 0)
    return -1;
  return nftw(g_dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* A job of 2 x 2 (shear, veer) at the given wind speeds, 7 yaws (0 among
 * them, so that a sub-range can start at the aligned yaw) and the gains,
 * with the given model lines. */
static ys_job job_winds(const char *model, const char *gains, const char *winds)
{
  char text[1024];
  snprintf(text, sizeof(text),
           "name: sub\nturbine: builtin\nmodel:\n  resolution: {radial: 16, azimuth: 12}\n%s"
           "grid:\n  shear: [-0.1, 0.25]\n  veer_deg: [0, 25]\n  wind_speed: %s\n"
           "  yaw_deg: [-30, -15, -5, 0, 5, 20, 35]\n  gain: %s\n",
           model, winds, gains);
  FILE *f = fopen("sub.yaml", "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
  ys_job job;
  ys_diag d;
  int rc = ys_job_load_yaml("sub.yaml", &job, &d);
  if (rc != YS_OK) {
    char buf[1400];
    fail_msg("sub.yaml: %s", ys_diag_format(&d, buf, sizeof(buf)));
  }
  return job;
}

static ys_job job_gains(const char *model, const char *gains)
{
  return job_winds(model, gains, "[8]");
}

static ys_job job_with(const char *model)
{
  return job_gains(model, "[0.85, 1.0, 1.2]");
}

/* Every cut of every pair into runs of `len` yaws (and every start), with
 * the reference solved per run and given from the whole pair's solve,
 * against the whole pair; returns how many cells were compared. */
static size_t check_cuts(const ys_job *job)
{
  ys_rotor *rotor;
  assert_int_equal(
      ys_rotor_create(&job->turbine, job->model.n_radial, job->model.n_azimuth, &rotor), YS_OK);
  const size_t ny = job->yaw.n, ng = job->gain.n;
  ys_cell *whole = calloc(ny * ng, sizeof(ys_cell)), *part = calloc(ny * ng, sizeof(ys_cell));
  assert_non_null(whole);
  assert_non_null(part);
  size_t compared = 0;
  for (size_t p = 0; p < ys_job_pairs(job); p++) {
    ys_cell ref_whole, ref;
    const int rc_whole = ys_sweep_pair(rotor, job, p, whole, &ref_whole);
    for (size_t len = 1; len <= ny; len++)
      for (size_t b = 0; b < ny; b += len) {
        const size_t e = b + len < ny ? b + len : ny;
        for (int given = 0; given < 2; given++) {
          memset(part, 0xa5, (e - b) * ng * sizeof(ys_cell));
          memset(&ref, 0x5a, sizeof(ref));
          const int rc = ys_sweep_yaws(rotor, job, p, b, e, given ? &ref_whole : NULL, part, &ref);
          assert_int_equal(rc, rc_whole);
          assert_memory_equal(&ref, &ref_whole, sizeof(ref));
          if (memcmp(part, &whole[b * ng], (e - b) * ng * sizeof(ys_cell)) != 0)
            fail_msg("pair %zu, yaws %zu..%zu, reference %s: cells differ from the whole "
                     "pair's",
                     p, b, e, given ? "given" : "solved");
          compared += (e - b) * ng;
        }
      }
  }
  free(whole);
  free(part);
  ys_rotor_destroy(rotor);
  return compared;
}

static void sub_ranges_paper(void **state)
{
  (void)state;
  /* Two wind speeds: the pairs of each, cut and given their references. */
  ys_job job = job_winds("  preset: paper\n", "[0.85, 1.0, 1.2]", "[7, 10]");
  assert_int_equal(ys_job_pairs(&job), 8);
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_job_free(&job);
}

static void sub_ranges_default(void **state)
{
  (void)state;
  ys_job job = job_winds("  preset: default\n", "[0.85, 1.0, 1.2]", "[7, 10]");
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_job_free(&job);
}

static void sub_ranges_bem(void **state)
{
  (void)state;
  ys_job job = job_with("  induction: bem\n");
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_job_free(&job);
}

static void sub_ranges_reference_solver(void **state)
{
  (void)state;
  ys_job job = job_with("  preset: paper\n  solver: {method: reference}\n");
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_job_free(&job);
}

static void sub_ranges_prescribed_speed(void **state)
{
  (void)state;
  ys_job job = job_gains("  preset: paper\n  rotor_speed: cos\n", "[1.0]");
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_job_free(&job);
}

/* A reference that does not solve fails every cell of every sub-range with
 * its status, given or solved again. */
static void sub_ranges_failed_reference(void **state)
{
  (void)state;
  ys_job job = job_with("  preset: paper\n");
  job.turbine.k0 *= 1000.0; /* no torque balance for the aligned rotor */
  printf("    %zu cells compared\n", check_cuts(&job));
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  ys_cell cells[21], ref;
  const int rc = ys_sweep_yaws(rotor, &job, 0, 2, 5, NULL, cells, &ref);
  assert_true(rc < 0);
  assert_int_equal(ref.status, rc);
  for (size_t i = 0; i < 9; i++) {
    assert_int_equal(cells[i].status, rc);
    assert_true(isnan(cells[i].power_ratio));
  }
  ys_rotor_destroy(rotor);
  ys_job_free(&job);
}

/* A table stored in sub-ranges, in any order, is the table computed whole
 * (two wind speeds: a pair's reference given to the runs of that pair
 * only). */
static void table_in_pieces(void **state)
{
  (void)state;
  ys_job job = job_winds("  preset: paper\n", "[0.85, 1.0, 1.2]", "[7, 10]");
  ys_table whole, pieces;
  assert_int_equal(ys_table_init(&whole, &job), YS_OK);
  assert_int_equal(ys_table_compute_local(&whole, &job), YS_OK);
  assert_int_equal(ys_table_init(&pieces, &job), YS_OK);
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  /* Runs of 3 yaws (the last one a single yaw), last pair first, the
   * reference solved by the first run of each pair and given to the rest. */
  const size_t ny = job.yaw.n, ng = job.gain.n;
  ys_cell cells[3 * 3], ref;
  for (size_t p = ys_job_pairs(&job); p-- > 0;) {
    for (size_t b = 0; b < ny; b += 3) {
      const size_t e = b + 3 < ny ? b + 3 : ny;
      ys_cell given = ref;
      assert_int_equal(ys_sweep_yaws(rotor, &job, p, b, e, b == 0 ? NULL : &given, cells, &ref),
                       YS_OK);
      assert_int_equal(ys_table_set_yaws(&pieces, p, b, e, cells, &ref), YS_OK);
    }
  }
  const size_t n = ys_table_points(&whole), n2 = ys_table_pairs(&whole);
  assert_int_equal(ys_table_filled_count(&pieces), n);
  assert_memory_equal(whole.cells, pieces.cells, n * sizeof(ys_cell));
  assert_memory_equal(whole.filled, pieces.filled, n);
  assert_memory_equal(whole.ref, pieces.ref, n2 * sizeof(ys_cell));
  (void)ng;
  ys_rotor_destroy(rotor);
  ys_table_free(&whole);
  ys_table_free(&pieces);
  ys_job_free(&job);
}

/* Bad arguments: each with its status, nothing computed. */
static void sub_ranges_bad_input(void **state)
{
  (void)state;
  ys_job job = job_with("  preset: paper\n");
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  ys_cell cells[21], ref, bad;
  const size_t np = ys_job_pairs(&job);
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 3, 3, NULL, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 5, 8, NULL, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_sweep_yaws(rotor, &job, np, 0, 1, NULL, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 0, 1, NULL, NULL, &ref), YS_ERR_INVAL);
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 0, 1, NULL, cells, &ref), YS_OK);
  bad = ref;
  bad.omega = NAN;
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 0, 1, &bad, cells, &ref), YS_ERR_INVAL);
  bad.omega = -1.0;
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 0, 1, &bad, cells, &ref), YS_ERR_INVAL);
  /* A worker's job comes from the bus: a wind speed the model refuses
   * fails the pair's points with the model check's status, no crash. */
  job.wind_speed.v[0] = 150.0;
  assert_int_equal(ys_sweep_yaws(rotor, &job, 0, 0, 1, NULL, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(cells[0].status, YS_ERR_RANGE);
  job.wind_speed.v[0] = 8.0;
  ys_table t;
  assert_int_equal(ys_table_init(&t, &job), YS_OK);
  assert_int_equal(ys_table_set_yaws(&t, 0, 4, 4, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_table_set_yaws(&t, 0, 6, 8, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_table_set_yaws(&t, np, 0, 1, cells, &ref), YS_ERR_RANGE);
  assert_int_equal(ys_table_set_yaws(&t, 0, 0, 1, NULL, &ref), YS_ERR_INVAL);
  assert_int_equal(ys_table_filled_count(&t), 0);
  ys_table_free(&t);
  ys_rotor_destroy(rotor);
  ys_job_free(&job);
}

/* The region-2 solves kept across wind speeds (ys_sweep_memo): a table over
 * regions 1.5 to 3 is the same bits with a memo, without one, in any pair
 * order and cut into yaw runs; the memo is used (canonical points kept,
 * cells scaled, the rest solved at their own speed); each cell agrees with
 * a solve at its own wind speed (the old path: ys_case_create() at the
 * pair's model) to 1e-8 in every ratio and relative in every load where
 * the aligned state is scaled (3e-7 where it is not, the grids differing),
 * with the same status, region and flags; ys_case_point() of a case from
 * ys_case_create() gives the table's bits; and the ratios of a region-2 point are
 * the same bits at every wind speed that scales it. Returns the stats of
 * the forward memo. */
/* Every column of a cell that a point gives, bit for bit. */
static int same_cell_point(const ys_cell *x, const ys_point *p)
{
  const double a[] = {x->power_ratio,
                      x->rotor_speed_ratio,
                      x->torque_ratio,
                      x->thrust_ratio,
                      x->omega,
                      x->power,
                      x->torque,
                      x->thrust,
                      x->pitch,
                      x->region,
                      x->cp,
                      x->ct,
                      x->electrical_power,
                      x->axial_induction};
  const double b[] = {p->power_ratio,    p->rotor_speed_ratio,
                      p->torque_ratio,   p->thrust_ratio,
                      p->yawed.omega,    p->yawed.power,
                      p->yawed.torque,   p->yawed.thrust,
                      p->yawed.pitch,    (double)p->yawed.region / 10.0,
                      p->yawed.cp,       p->yawed.ct,
                      p->yawed.power_el, p->yawed.induction};
  return memcmp(a, b, sizeof(a)) == 0 && x->flags == p->flags;
}

static ys_sweep_memo_stats check_reuse(const char *model, size_t *canon_scaled, size_t *held,
                                       size_t *scaled_alone)
{
  size_t n_canon_scaled = 0;
  ys_job job = job_winds(model, "[0.75, 1.0, 1.25]", "[4, 5, 6.5, 8, 10, 11, 12, 14, 20]");
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  const size_t ny = job.yaw.n, ng = job.gain.n, ppp = ny * ng, np = ys_job_pairs(&job);
  ys_cell *a = calloc(np * ppp, sizeof(ys_cell)), *b = calloc(np * ppp, sizeof(ys_cell));
  ys_cell *ra = calloc(np, sizeof(ys_cell)), *rb = calloc(np, sizeof(ys_cell));
  assert_true(a && b && ra && rb);
  /* Without a memo. */
  for (size_t p = 0; p < np; p++)
    assert_int_equal(ys_sweep_yaws(rotor, &job, p, 0, ny, NULL, &a[p * ppp], &ra[p]), YS_OK);
  /* With one, in order. */
  ys_sweep_memo *memo;
  assert_int_equal(ys_sweep_memo_create(&memo), YS_OK);
  for (size_t p = 0; p < np; p++)
    assert_int_equal(ys_sweep_yaws_memo(rotor, &job, p, 0, ny, NULL, memo, &b[p * ppp], &rb[p]),
                     YS_OK);
  ys_sweep_memo_stats st;
  ys_sweep_memo_get_stats(memo, &st);
  ys_sweep_memo_destroy(memo);
  assert_memory_equal(a, b, np * ppp * sizeof(ys_cell));
  assert_memory_equal(ra, rb, np * sizeof(ys_cell));
  /* Backwards, in runs of 2 yaws, the reference given to the later runs. */
  memset(b, 0xa5, np * ppp * sizeof(ys_cell));
  assert_int_equal(ys_sweep_memo_create(&memo), YS_OK);
  for (size_t p = np; p-- > 0;)
    for (size_t y0 = 0; y0 < ny; y0 += 2) {
      const size_t y1 = y0 + 2 < ny ? y0 + 2 : ny;
      ys_cell ref;
      assert_int_equal(ys_sweep_yaws_memo(rotor, &job, p, y0, y1, y0 ? &ra[p] : NULL, memo,
                                          &b[p * ppp + y0 * ng], &ref),
                       YS_OK);
      assert_memory_equal(&ref, &ra[p], sizeof(ref));
    }
  ys_sweep_memo_destroy(memo);
  assert_memory_equal(a, b, np * ppp * sizeof(ys_cell));

  /* Against a solve at each pair's own wind speed. */
  const ys_profile prof[2][2] = {{ys_profile_power_law(job.shear.v[0], job.veer.v[0]),
                                  ys_profile_power_law(job.shear.v[0], job.veer.v[1])},
                                 {ys_profile_power_law(job.shear.v[1], job.veer.v[0]),
                                  ys_profile_power_law(job.shear.v[1], job.veer.v[1])}};
  size_t region2 = 0, other = 0, held_above = 0, yawed_scaled = 0;
  double worst_r = 0.0, worst_pr = 0.0;
  for (size_t p = 0; p < np; p++) {
    size_t is, iv, iw;
    ys_job_pair_split(&job, p, &is, &iv, &iw);
    const ys_model m = ys_job_pair_model(&job, p);
    /* ys_case_create() (yawsweep point, lookup --check) makes the table's
     * bits; without the canonical case (cc NULL) a case solves every point
     * at its own wind speed. */
    ys_case *pc, *c, *cc;
    assert_int_equal(ys_case_create(rotor, job.turbine.k0, &m, &prof[is][iv], &pc, NULL), YS_OK);
    assert_int_equal(ys__canon_case(rotor, job.turbine.k0, &m, &prof[is][iv], &cc), YS_OK);
    assert_int_equal(
        ys__case_create_canon(rotor, job.turbine.k0, &m, &prof[is][iv], NULL, NULL, &c, NULL),
        YS_OK);
    ys_assert_near(ra[p].power / ys_case_aligned(c)->power, 1.0, 1e-8);
    if (m.u_hub == 8.0) {
      /* the reference too, bit for bit */
      const ys_state *al = ys_case_aligned(c);
      const double ar[] = {ra[p].omega,          ra[p].power, ra[p].torque, ra[p].thrust,
                           ra[p].pitch,          ra[p].cp,    ra[p].ct,     ra[p].electrical_power,
                           ra[p].axial_induction};
      const double br[] = {al->omega, al->power, al->torque,   al->thrust,   al->pitch,
                           al->cp,    al->ct,    al->power_el, al->induction};
      assert_memory_equal(ar, br, sizeof(ar));
      assert_int_equal(ra[p].flags, ys_case_aligned_flags(c));
      n_canon_scaled += (size_t)ys__case_scaled(pc);
    }
    assert_memory_equal(&ra[p].power, &ys_case_aligned(pc)->power, sizeof(double));
    assert_true(fabs(ra[p].region * 10.0 - ys_case_aligned(c)->region) < 1e-9);
    assert_int_equal(ra[p].flags, ys_case_aligned_flags(c));
    for (size_t k = 0; k < ppp; k++) {
      ys_point pt, pp;
      const int rc = ys_case_point(c, job.yaw.v[k / ng], ys_job_gain_abs(&job, k % ng), &pt);
      const int prc = ys_case_point(pc, job.yaw.v[k / ng], ys_job_gain_abs(&job, k % ng), &pp);
      const ys_cell *x = &a[p * ppp + k];
      assert_int_equal(x->status, rc);
      assert_int_equal(prc, rc);
      if (rc == YS_OK &&
          (memcmp(&x->power_ratio, &pp.power_ratio, sizeof(double)) != 0 ||
           memcmp(&x->power, &pp.yawed.power, sizeof(double)) != 0 || x->flags != pp.flags))
        fail_msg("pair %zu point %zu: the table is not ys_case_point()'s bits", p, k);
      if (rc != YS_OK)
        continue;
      /* At the canonical wind speed itself a scaled cell (s = 1) is the
       * solve at its own speed, bit for bit. */
      if (m.u_hub == 8.0 && !same_cell_point(x, &pt))
        fail_msg("pair %zu (8 m/s) point %zu: P_r %.17g against %.17g solved at 8 m/s", p, k,
                 x->power_ratio, pt.power_ratio);
      /* Two fast solves of the same balance (the canonical one scaled, and
       * one at this speed). Where the aligned state is scaled too, both
       * grids start from the same aligned tip-speed ratio: within 1e-8.
       * Where it is not, the grids differ, and each solve takes its inverse
       * quadratic step unverified: at this test's coarse resolution their
       * torque residuals, evaluated afresh, reach 7.5e-8; the speed moves
       * by r / |d ln q / d ln Omega| and the power, K Omega^3, by three
       * times that. */
      const double tol = ys__case_scaled(pc) ? 1e-8 : 3e-7,
                   tol_w = ys__case_scaled(pc) ? 1e-8 : 1e-7;
      if (fabs(x->power_ratio - pt.power_ratio) > tol ||
          fabs(x->rotor_speed_ratio - pt.rotor_speed_ratio) > tol_w ||
          fabs(x->thrust_ratio - pt.thrust_ratio) > tol ||
          fabs(x->power / pt.yawed.power - 1.0) > tol ||
          fabs(x->thrust / pt.yawed.thrust - 1.0) > tol ||
          fabs(x->region * 10.0 - pt.yawed.region) > 1e-9 || x->flags != pt.flags)
        fail_msg("pair %zu (%g m/s) point %zu: P_r %.12g against %.12g at its own speed, region "
                 "%g against %d, flags %#x against %#x",
                 p, m.u_hub, k, x->power_ratio, pt.power_ratio, x->region * 10.0, pt.yawed.region,
                 (unsigned)x->flags, (unsigned)pt.flags);
      /* A pair whose aligned state is solved at its own speed (regions 1.5
       * to 3): a cell whose yawed state is in region 2 is the canonical
       * state scaled, bit for bit, and a balance at its own wind speed
       * (T = K Omega^2 there, evaluated afresh); every other cell is the
       * solve at that speed bit for bit. */
      if (!ys__case_scaled(pc) && x->region == 2.0 && m.u_hub != 8.0) {
        ys_point cpt;
        assert_int_equal(ys_case_point(cc, job.yaw.v[k / ng], ys_job_gain_abs(&job, k % ng), &cpt),
                         YS_OK);
        const double s = m.u_hub / 8.0;
        const double sa[] = {cpt.yawed.omega * s, cpt.yawed.power * (s * s * s),
                             cpt.yawed.thrust * (s * s)};
        const double sb[] = {x->omega, x->power, x->thrust};
        if (memcmp(sa, sb, sizeof(sa)) != 0)
          fail_msg("pair %zu (%g m/s, aligned not scaled) point %zu in region 2: not the "
                   "canonical state scaled",
                   p, m.u_hub, k);
        /* The balance holds at this wind speed as it held at the canonical
         * one: the torque residual of the state, evaluated afresh at each
         * speed, is the same to rounding (the model has no Reynolds
         * number), and within the fast path's tolerance (its inverse
         * quadratic step is taken unverified: up to 7.5e-8 at this test's
         * coarse resolution, whose torque curve has more kinks between the
         * nodes; the thrust is interpolated there too). */
        ys_state ev, ec;
        assert_int_equal(ys_case_eval(c, job.yaw.v[k / ng], x->omega, &ev), YS_OK);
        assert_int_equal(ys_case_eval(cc, job.yaw.v[k / ng], cpt.yawed.omega, &ec), YS_OK);
        const double gk = ys_job_gain_abs(&job, k % ng);
        const double r_u = ev.torque / (gk * x->omega * x->omega) - 1.0;
        const double r_c = ec.torque / (gk * cpt.yawed.omega * cpt.yawed.omega) - 1.0;
        if (fabs(r_u - r_c) > 1e-12 || fabs(r_u) > 2e-7 || fabs(ev.thrust / x->thrust - 1.0) > 2e-7)
          fail_msg("pair %zu (%g m/s) point %zu: the scaled state's torque residual %.3e there, "
                   "%.3e at the canonical speed (thrust %.17g against %.17g)",
                   p, m.u_hub, k, r_u, r_c, ev.thrust, x->thrust);
        worst_r = fmax(worst_r, fabs(r_u));
        worst_pr = fmax(worst_pr, fabs(x->power_ratio - pt.power_ratio));
        yawed_scaled++;
      } else if (!ys__case_scaled(pc) && !same_cell_point(x, &pt)) {
        fail_msg("pair %zu (%g m/s, aligned not scaled) point %zu: P_r %.17g against %.17g "
                 "solved at its speed (region %g, %d; omega %.17g, %.17g; %s / %s)",
                 p, m.u_hub, k, x->power_ratio, pt.power_ratio, x->region * 10, pt.yawed.region,
                 x->omega, pt.yawed.omega, pp.info.reason, pt.info.reason);
      }
      /* A point the canonical solve puts above the region-2 law, made
       * without the balance's search at its speed (fewer evaluations): its
       * state is the solve's at that speed bit for bit (its ratios are to
       * the scaled reference). */
      if (pp.yawed.region >= YS_REGION_2_5 && pp.info.n_eval < pt.info.n_eval) {
        const double a[] = {x->omega, x->power, x->torque, x->thrust, x->pitch, x->electrical_power,
                            x->cp,    x->ct};
        const double b[] = {pt.yawed.omega, pt.yawed.power,    pt.yawed.torque, pt.yawed.thrust,
                            pt.yawed.pitch, pt.yawed.power_el, pt.yawed.cp,     pt.yawed.ct};
        if (memcmp(a, b, sizeof(a)) != 0)
          fail_msg("pair %zu (%g m/s) point %zu held above the region-2 law: power %.17g "
                   "against %.17g solved at its speed",
                   p, m.u_hub, k, x->power, pt.yawed.power);
        held_above++;
      }
      if (pt.yawed.region == YS_REGION_2 && ys_case_aligned(c)->region == YS_REGION_2)
        region2++;
      else
        other++;
    }
    ys_case_destroy(c);
    ys_case_destroy(pc);
    ys_case_destroy(cc);
  }
  assert_true(region2 > 0);
  /* A region-2 point's ratios: the same bits at every scaled wind speed
   * (region 2.0 in a cell: the region over 10). */
  size_t same_ratio = 0;
  for (size_t p = 0; p < np; p++)
    for (size_t q = p + 1; q < np; q++) {
      size_t is, iv, iw, js, jv, jw;
      ys_job_pair_split(&job, p, &is, &iv, &iw);
      ys_job_pair_split(&job, q, &js, &jv, &jw);
      if (is != js || iv != jv || job.wind_speed.v[iw] == 8.0 || job.wind_speed.v[jw] == 8.0 ||
          ra[p].region != 2.0 || ra[q].region != 2.0)
        continue;
      for (size_t k = 0; k < ppp; k++) {
        const ys_cell *x = &a[p * ppp + k], *y = &a[q * ppp + k];
        if (x->status == YS_OK && y->status == YS_OK && x->region == 2.0 && y->region == 2.0) {
          assert_memory_equal(&x->power_ratio, &y->power_ratio, sizeof(double));
          same_ratio++;
        }
      }
    }
  assert_true(same_ratio > 0);
  (void)other;
  print_message("    %zu yawed states in region 2 scaled where the aligned state is not (torque "
                "residual at most %.1e, P_r within %.1e of the solve at their speed)\n",
                yawed_scaled, worst_r, worst_pr);
  *canon_scaled = n_canon_scaled;
  *scaled_alone = yawed_scaled;
  *held = held_above;
  free(a);
  free(b);
  free(ra);
  free(rb);
  ys_rotor_destroy(rotor);
  ys_job_free(&job);
  return st;
}

static void wind_speeds_default(void **state)
{
  (void)state;
  size_t canon_scaled, held, scaled_alone;
  const ys_sweep_memo_stats st = check_reuse("", &canon_scaled, &held, &scaled_alone);
  print_message("    pairs %llu scaled, %llu solved; points %llu scaled, %llu solved at their "
                "speed; canonical points %llu solved, %llu kept\n",
                st.pairs_scaled, st.pairs_direct, st.points_scaled, st.points_direct,
                st.points_solved, st.points_kept);
  /* 4 (shear, veer) x 9 wind speeds: regions 1.5 to 3 of the built-in
   * turbine under its controller, so some pairs and points are scaled and
   * some solved at their own speed. */
  assert_true(st.pairs_scaled > 0 && st.pairs_direct > 0);
  assert_true(st.points_kept > 0 && st.points_scaled > 0 && st.points_direct > 0);
  assert_true(st.points_solved <= 4 * 7 * 3);
  /* Under the full controller the pairs at 8 m/s are scaled too (s = 1,
   * the canonical solves kept): all 4 profiles are in region 2 there. */
  assert_int_equal(canon_scaled, 4);
  /* points of scaled pairs above the region-2 law at their speed (a low
   * gain past rated speed), from the canonical solve without the balance
   * at their speed */
  print_message("    %zu points held above the region-2 law\n", held);
  assert_true(held > 0);
  /* yawed states in region 2 at 11 m/s (aligned in region 2.5) and at 14
   * m/s (aligned in region 3, a large yaw below rated), scaled */
  assert_true(scaled_alone > 0);
}

static void wind_speeds_paper(void **state)
{
  (void)state;
  size_t canon_scaled, held, scaled_alone;
  const ys_sweep_memo_stats st =
      check_reuse("  preset: paper\n  controller: region2\n", &canon_scaled, &held, &scaled_alone);
  /* T = K Omega^2 everywhere: every pair but 8 m/s's is scaled (at 8 m/s
   * the case is the canonical one itself), and each canonical point is
   * solved once. */
  assert_int_equal(canon_scaled, 0);
  assert_int_equal(held, 0);
  assert_int_equal(scaled_alone, 0);
  /* 4 profiles x 9 wind speeds, 7 yaws x 3 gains */
  assert_int_equal(st.pairs_scaled, 4 * 8);
  assert_int_equal(st.points_solved, 4 * 7 * 3);
  assert_int_equal(st.points_kept, 4 * 7 * 7 * 3);
  assert_int_equal(st.points_direct, 0);
}

/* Above rated, a yaw whose torque at the pitch loop's speed is above the
 * region-3 torque is region 3 at its own wind speed before any canonical
 * point is asked for: a job at 14 and 20 m/s asks for no canonical point
 * for such yaws, and at 12 m/s only the points that leave region 3 take
 * one. A bad yaw or gain of such a pair fails as it fails at any speed. */
static void region3_no_canonical(void **state)
{
  (void)state;
  ys_job job = job_winds("", "[0.75, 1.0, 1.25]", "[12, 14, 20]");
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  const size_t ny = job.yaw.n, ng = job.gain.n, ppp = ny * ng, np = ys_job_pairs(&job);
  ys_cell *a = calloc(ppp, sizeof(ys_cell));
  assert_non_null(a);
  size_t r3 = 0, off_r3_12 = 0;
  for (size_t p = 0; p < np; p++) {
    size_t is, iv, iw;
    ys_job_pair_split(&job, p, &is, &iv, &iw);
    ys_sweep_memo *memo;
    assert_int_equal(ys_sweep_memo_create(&memo), YS_OK);
    ys_cell ref;
    assert_int_equal(ys_sweep_yaws_memo(rotor, &job, p, 0, ny, NULL, memo, a, &ref), YS_OK);
    ys_sweep_memo_stats st;
    ys_sweep_memo_get_stats(memo, &st);
    ys_sweep_memo_destroy(memo);
    size_t n3 = 0;
    for (size_t k = 0; k < ppp; k++) {
      assert_int_equal(a[k].status, YS_OK);
      n3 += a[k].region == 3.0;
    }
    r3 += n3;
    if (job.wind_speed.v[iw] == 12.0)
      off_r3_12 += ppp - n3;
    /* every point not in region 3 took its canonical point, the others
     * none (a yaw's gains share its region-3 test) */
    if (st.points_solved != ppp - n3)
      fail_msg("pair %zu (%g m/s): %llu canonical points solved for %zu points off region 3", p,
               job.wind_speed.v[iw], (unsigned long long)st.points_solved, ppp - n3);
  }
  print_message("    %zu points in region 3, %zu off it at 12 m/s\n", r3, off_r3_12);
  assert_true(r3 > 0 && off_r3_12 > 0);
  /* bad input on a pair above rated: the statuses and reasons of any
   * speed, no number */
  ys_model m = ys_job_pair_model(&job, np - 1);
  const ys_profile pr = ys_profile_power_law(job.shear.v[0], job.veer.v[0]);
  ys_case *c;
  assert_int_equal(ys_case_create(rotor, job.turbine.k0, &m, &pr, &c, NULL), YS_OK);
  /* the case of an aligned state past region 2 that consults its
   * canonical case */
  assert_true(ys__case_canon(c) && !ys__case_scaled(c));
  const double bad[][2] = {{ys_angle_rad(95.0), 1.0}, {NAN, 1.0}, {0.1, -1.0}, {0.1, NAN}};
  const int want[] = {YS_ERR_RANGE, YS_ERR_NONFINITE, YS_ERR_RANGE, YS_ERR_NONFINITE};
  for (size_t i = 0; i < 4; i++) {
    ys_point pt;
    assert_int_equal(ys_case_point(c, bad[i][0], bad[i][1] * job.turbine.k0, &pt), want[i]);
    assert_int_equal(pt.info.status, want[i]);
    assert_true(isnan(pt.power_ratio) && isnan(pt.yawed.power));
    assert_int_equal(pt.info.n_eval, 0); /* failed before any evaluation */
    assert_non_null(strstr(pt.info.reason, bad[i][1] > 0.0 ? "yaw" : "gain"));
  }
  ys_case_destroy(c);
  free(a);
  ys_rotor_destroy(rotor);
  ys_job_free(&job);
}

/* A memo outlives the rotor it was used with: a new rotor of the same job
 * (perhaps at the freed one's address) gets no canonical solve made on the
 * old one (the memo keys rotors by serial; under ASan a stale solve would
 * read freed memory), and its cells are those of a sweep without a memo. */
static void memo_outlives_rotor(void **state)
{
  (void)state;
  ys_job job = job_winds("", "[1.0]", "[6, 7]");
  const size_t ppp = job.yaw.n * job.gain.n;
  ys_cell *a = calloc(ppp, sizeof(ys_cell)), *b = calloc(ppp, sizeof(ys_cell)), ra, rb;
  assert_true(a && b);
  ys_sweep_memo *memo;
  assert_int_equal(ys_sweep_memo_create(&memo), YS_OK);
  ys_rotor *r1, *r2;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &r1),
                   YS_OK);
  assert_int_equal(ys_sweep_yaws_memo(r1, &job, 0, 0, job.yaw.n, NULL, memo, a, &ra), YS_OK);
  ys_rotor_destroy(r1);
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &r2),
                   YS_OK);
  assert_int_equal(ys_sweep_yaws_memo(r2, &job, 1, 0, job.yaw.n, NULL, memo, a, &ra), YS_OK);
  ys_sweep_memo_stats st;
  ys_sweep_memo_get_stats(memo, &st);
  assert_int_equal(st.points_kept, 0);
  assert_int_equal(ys_sweep_yaws(r2, &job, 1, 0, job.yaw.n, NULL, b, &rb), YS_OK);
  assert_memory_equal(a, b, ppp * sizeof(ys_cell));
  assert_memory_equal(&ra, &rb, sizeof(ys_cell));
  ys_sweep_memo_destroy(memo);
  ys_rotor_destroy(r2);
  free(a);
  free(b);
  ys_job_free(&job);
}

int main(int argc, char **argv)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup_dir, teardown_dir)
  const struct CMUnitTest tests[] = {
      T(sub_ranges_paper),
      T(sub_ranges_default),
      T(sub_ranges_bem),
      T(sub_ranges_reference_solver),
      T(sub_ranges_prescribed_speed),
      T(sub_ranges_failed_reference),
      T(table_in_pieces),
      T(sub_ranges_bad_input),
      T(wind_speeds_default),
      T(wind_speeds_paper),
      T(region3_no_canonical),
      T(memo_outlives_rotor),
  };
#undef T
  return ys_test_main(tests, sizeof(tests) / sizeof(tests[0]), argc, argv);
}
