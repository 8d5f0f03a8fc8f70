/* test_table.c: tables (yawsweep/table.h): a table survives a NetCDF round
 * trip bit for bit, the files are written atomically and read by ncdump,
 * the CSV has its header and one row per point, and a table's cells do not
 * depend on the order in which pairs are computed. Job files are tested in
 * test_job.c. */
#define _GNU_SOURCE /* nftw's FTW_DEPTH | FTW_PHYS */
#include <dirent.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <netcdf.h>

#include "yawsweep/job.h"
#include "yawsweep/lut.h"
#include "yawsweep/summary.h"
#include "yawsweep/sweep.h"
#include "yawsweep/table.h"
#include "ys__cell.h"
#include "ys_test.h"
#include "ys_test_dir.h"

/* k = 1 gives P_r = Omega_r^3 exactly in the continuous and the discrete
 * equations; what is left is the torque balance's residual (xtol_rel 1e-10
 * on Omega), far inside this. */
#define K1_TOL 1e-9

/* ---- tables ----------------------------------------------------------- */

/* A small job that computes in well under a second: 2 shear x 2 veer x 2
 * wind speed x 4 yaw x 2 gain points at a coarse resolution: 8 pairs of 8
 * cells. */
static ys_job small_job(void)
{
  write_file("small.yaml", "name: small\nturbine: builtin\n"
                           "model:\n  resolution: {radial: 16, azimuth: 12}\n"
                           "grid:\n  shear: [0.0, 0.2]\n  veer_deg: [0, 20]\n"
                           "  wind_speed: [8, 10]\n"
                           "  yaw_deg: [-20, 0, 10, 25]\n  gain: [0.9, 1.0]\n");
  return load_ok("small.yaml");
}

static void table_local(ys_table *t, const ys_job *job)
{
  assert_int_equal(ys_table_init(t, job), YS_OK);
  assert_int_equal(ys_table_compute_local(t, job), YS_OK);
  assert_int_equal(ys_table_filled_count(t), ys_table_points(t));
}

static void assert_same_table(const ys_table *a, const ys_table *b)
{
#define SAME_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  assert_int_equal(a->n_##name, b->n_##name);                                                      \
  assert_memory_equal(a->name, b->name, a->n_##name * sizeof(double));
  YS_AXIS_MAP(SAME_AXIS)
#undef SAME_AXIS
  const size_t n = ys_table_points(a), n2 = ys_table_pairs(a);
  assert_memory_equal(a->cells, b->cells, n * sizeof(ys_cell));
  assert_memory_equal(a->filled, b->filled, n);
  /* The references whole, flags too: a round trip that lost one of a
   * reference's values fails here. */
  assert_memory_equal(a->ref, b->ref, n2 * sizeof(ys_cell));
  /* and what made it */
  assert_string_equal(a->momentum, b->momentum);
  assert_string_equal(a->controller, b->controller);
  assert_string_equal(a->geometry, b->geometry);
}

static void netcdf_roundtrip(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table t;
  assert_int_equal(ys_table_init(&t, &job), YS_OK);
  /* All pairs but (shear 1, veer 0, wind 1): a table written while results
   * still arrive. */
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  ys_cell cells[8], ref;
  const size_t missing = ys_table_pair_index(&t, 1, 0, 1);
  assert_int_equal(missing, 5);
  for (size_t p = 0; p < ys_table_pairs(&t); p++) {
    if (p == missing)
      continue;
    assert_int_equal(ys_sweep_pair(rotor, &job, p, cells, &ref), YS_OK);
    assert_int_equal(ys_table_set_pair(&t, p, cells, &ref), YS_OK);
  }
  ys_rotor_destroy(rotor);
  assert_int_equal(ys_table_filled_count(&t), 56);

  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  ys_table r;
  if (ys_table_read_netcdf("t.nc", &r, &d) != YS_OK) {
    char buf[1400];
    fail_msg("%s", ys_diag_format(&d, buf, sizeof(buf)));
  }
  assert_same_table(&t, &r);
  assert_int_equal(r.gain_relative, 1);
  assert_int_equal(r.cells[ys_table_index(&r, 1, 0, 1, 2, 1)].status, YS_CELL_NOT_COMPUTED);
  assert_int_equal(r.cells[ys_table_index(&r, 1, 0, 0, 2, 1)].status, YS_OK);
  assert_int_equal(r.ref[missing].status, YS_CELL_NOT_COMPUTED);
  assert_string_equal(r.job_name, "small");
  assert_string_equal(r.turbine_name, t.turbine_name);
  assert_true(r.turbine_hash == t.turbine_hash && r.turbine_hash == ys_turbine_hash(&job.turbine));
  assert_true(r.job_hash == t.job_hash && r.job_hash == ys_job_hash(&job));
  char desc[64];
  assert_string_equal(r.induction, ys_induction_describe(&job.model, desc, sizeof(desc)));
  assert_string_equal(r.rotor_speed, "torque");
  assert_int_equal(r.n_radial, 16);
  assert_int_equal(r.n_azimuth, 12);
  assert_int_equal(r.n_wind_speed, 2);
  assert_true(r.wind_speed[0] == 8.0 && r.wind_speed[1] == 10.0);
  /* The turbine, as the job's turbine holds it. */
  assert_true(r.rotor_diameter == 2.0 * job.turbine.r_tip);
  assert_true(r.hub_height == job.turbine.z_hub);
  assert_true(job.turbine.rated_power > 0 && r.rated_power == job.turbine.rated_power);
  assert_true(r.gearbox_ratio == job.turbine.gearbox_ratio);
  assert_true(r.tilt == job.turbine.tilt && r.cone == job.turbine.precone);
  assert_true(r.k0 == job.turbine.k0);
  assert_true(r.pitch == t.pitch);
  assert_true(r.xtol_rel == 1e-10);
  assert_int_equal(r.maxeval, 200);
  assert_string_equal(r.software_version, ys_version());
  assert_int_equal(strlen(r.created), 20); /* 2024-01-02T03:04:05Z */
  assert_int_equal(r.created[19], 'Z');

  /* The attributes a person or xarray reads, and the coordinates in
   * degrees as the job wrote them. */
  int ncid, varid;
  assert_int_equal(nc_open("t.nc", NC_NOWRITE, &ncid), NC_NOERR);
  static const char *const global[] = {
      "Conventions", "title",        "turbine_name",     "turbine_hash",     "job_name",
      "job_hash",    "induction",    "rotor_speed",      "resolution",       "gain_kind",
      "history",     "date_created", "sign_conventions", "software_version", "rotor_diameter",
      "hub_height",  "rated_power",  "gearbox_ratio",    "tilt_deg",         "cone_deg"};
  for (size_t i = 0; i < sizeof(global) / sizeof(global[0]); i++)
    if (nc_inq_att(ncid, NC_GLOBAL, global[i], NULL, NULL) != NC_NOERR)
      fail_msg("global attribute %s missing", global[i]);
  /* u_hub only says the wind speed of a table of one. */
  assert_int_not_equal(nc_inq_att(ncid, NC_GLOBAL, "u_hub", NULL, NULL), NC_NOERR);
  double rd = 0.0;
  assert_int_equal(nc_get_att_double(ncid, NC_GLOBAL, "rotor_diameter", &rd), NC_NOERR);
  assert_true(rd == 2.0 * job.turbine.r_tip);
  char text[64] = "";
  assert_int_equal(nc_get_att_text(ncid, NC_GLOBAL, "Conventions", text), NC_NOERR);
  assert_memory_equal(text, "CF-1.8", 6);
  assert_int_equal(nc_inq_varid(ncid, "yaw", &varid), NC_NOERR);
  double yaw_deg[4];
  assert_int_equal(nc_get_var_double(ncid, varid, yaw_deg), NC_NOERR);
  assert_true(yaw_deg[0] == -20.0 && yaw_deg[1] == 0.0 && yaw_deg[2] == 10.0 && yaw_deg[3] == 25.0);
  memset(text, 0, sizeof(text));
  assert_int_equal(nc_get_att_text(ncid, varid, "units", text), NC_NOERR);
  assert_string_equal(text, "degree");
  assert_int_equal(nc_inq_varid(ncid, "status", &varid), NC_NOERR);
  assert_int_equal(nc_inq_att(ncid, varid, "flag_values", NULL, NULL), NC_NOERR);
  assert_int_equal(nc_inq_att(ncid, varid, "flag_meanings", NULL, NULL), NC_NOERR);
  assert_int_equal(nc_inq_varid(ncid, "power_ratio", &varid), NC_NOERR);
  double fill = 0.0;
  assert_int_equal(nc_get_att_double(ncid, varid, "_FillValue", &fill), NC_NOERR);
  assert_true(isnan(fill));
  nc_close(ncid);

  ys_table_free(&r);
  ys_table_free(&t);
  ys_job_free(&job);
}

static void netcdf_absolute_gain(void **state)
{
  (void)state;
  write_file("abs.yaml", "name: abs\nturbine: builtin\n"
                         "model:\n  resolution: {radial: 8, azimuth: 8}\n"
                         "grid:\n  shear: [0.1]\n  veer_deg: [5]\n"
                         "  yaw_deg: [-10, 10]\n  gain_abs: [1.5e6, 2.5e6]\n");
  ys_job job = load_ok("abs.yaml");
  ys_table t, r;
  table_local(&t, &job);
  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "abs.nc", &d), YS_OK);
  assert_int_equal(ys_table_read_netcdf("abs.nc", &r, &d), YS_OK);
  assert_int_equal(r.gain_relative, 0);
  assert_same_table(&t, &r);
  ys_table_free(&r);
  ys_table_free(&t);
  ys_job_free(&job);
}

static void netcdf_ncdump(void **state)
{
  (void)state;
  if (system("command -v ncdump >/dev/null 2>&1") != 0) {
    fprintf(stderr, "SKIP: ncdump not found (package netcdf-bin)\n");
    exit(YS_SKIP_CODE);
  }
  ys_job job = small_job();
  ys_table t;
  table_local(&t, &job);
  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(system("ncdump -h t.nc > header.txt 2>&1"), 0);
  assert_int_equal(system("ncdump t.nc > /dev/null 2>&1"), 0);
  FILE *f = fopen("header.txt", "r");
  assert_non_null(f);
  static char text[65536];
  const size_t len = fread(text, 1, sizeof(text) - 1, f);
  text[len] = '\0';
  fclose(f);
  static const char *const want[] = {
      "shear = 2 ;",
      "veer = 2 ;",
      "wind_speed = 2 ;",
      "yaw = 4 ;",
      "gain = 2 ;",
      "double power_ratio(shear, veer, wind_speed, yaw, gain) ;",
      "double rotor_speed_ratio(shear, veer, wind_speed, yaw, gain) ;",
      "double torque_ratio(shear, veer, wind_speed, yaw, gain) ;",
      "double thrust_ratio(shear, veer, wind_speed, yaw, gain) ;",
      "int status(shear, veer, wind_speed, yaw, gain) ;",
      "double aligned_power(shear, veer, wind_speed) ;",
      "yaw:units = \"degree\" ;",
      "wind_speed:units = \"m s-1\" ;",
      "wind_speed:standard_name = \"wind_speed\" ;",
      ":Conventions = \"CF-1.8\" ;",
      ":job_name = \"small\" ;",
  };
  for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++)
    if (strstr(text, want[i]) == NULL)
      fail_msg("ncdump -h lacks '%s':\n%s", want[i], text);
  ys_table_free(&t);
  ys_job_free(&job);
}

/* Names in the current folder that contain ".tmp.". */
static int count_tmp(void)
{
  DIR *dir = opendir(".");
  assert_non_null(dir);
  int n = 0;
  for (struct dirent *e; (e = readdir(dir)) != NULL;)
    n += strstr(e->d_name, ".tmp.") != NULL;
  closedir(dir);
  return n;
}

static void netcdf_atomic_write(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table t;
  table_local(&t, &job);
  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(count_tmp(), 0);
  /* Replacing an existing table. */
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(count_tmp(), 0);
  assert_int_equal(ys_table_write_csv(&t, "t.csv", &d), YS_OK);
  assert_int_equal(count_tmp(), 0);
  /* A folder that does not exist: an error, and nothing left behind. */
  assert_int_equal(ys_table_write_netcdf(&t, "nodir/t.nc", &d), YS_ERR_IO);
  assert_int_equal(ys_table_write_csv(&t, "nodir/t.csv", &d), YS_ERR_IO);
  /* The rename fails (a folder holds the name): the temporary is removed
   * and the folder untouched. */
  assert_int_equal(mkdir("taken.nc", 0755), 0);
  assert_int_equal(ys_table_write_netcdf(&t, "taken.nc", &d), YS_ERR_IO);
  char buf[1400];
  printf("    -> %s\n", ys_diag_format(&d, buf, sizeof(buf)));
  assert_int_equal(count_tmp(), 0);
  struct stat st;
  assert_int_equal(stat("taken.nc", &st), 0);
  assert_true(S_ISDIR(st.st_mode));
  ys_table_free(&t);
  ys_job_free(&job);
}

static void netcdf_read_missing(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table t, r;
  table_local(&t, &job);
  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  int ncid, varid, dimid;
  assert_int_equal(nc_open("t.nc", NC_WRITE, &ncid), NC_NOERR);
  assert_int_equal(nc_inq_varid(ncid, "thrust_ratio", &varid), NC_NOERR);
  assert_int_equal(nc_redef(ncid), NC_NOERR);
  assert_int_equal(nc_rename_var(ncid, varid, "thrust_ratio_old"), NC_NOERR);
  assert_int_equal(nc_close(ncid), NC_NOERR);
  assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_ERR_PARSE);
  assert_string_equal(d.field, "thrust_ratio");
  assert_null(r.cells);

  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(nc_open("t.nc", NC_WRITE, &ncid), NC_NOERR);
  assert_int_equal(nc_inq_dimid(ncid, "gain", &dimid), NC_NOERR);
  assert_int_equal(nc_redef(ncid), NC_NOERR);
  assert_int_equal(nc_rename_dim(ncid, dimid, "k"), NC_NOERR);
  assert_int_equal(nc_close(ncid), NC_NOERR);
  assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_ERR_PARSE);
  assert_string_equal(d.field, "gain");

  /* Without its wind_speed dimension a table is of the layout before the
   * axis, and then needs u_hub for its one wind speed: this one has two. */
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(nc_open("t.nc", NC_WRITE, &ncid), NC_NOERR);
  assert_int_equal(nc_inq_dimid(ncid, "wind_speed", &dimid), NC_NOERR);
  assert_int_equal(nc_redef(ncid), NC_NOERR);
  assert_int_equal(nc_rename_dim(ncid, dimid, "u"), NC_NOERR);
  assert_int_equal(nc_close(ncid), NC_NOERR);
  assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_ERR_PARSE);
  assert_string_equal(d.field, "wind_speed");
  char buf[1400];
  printf("    -> %s\n", ys_diag_format(&d, buf, sizeof(buf)));

  write_file("not.nc", "hello\n");
  assert_int_equal(ys_table_read_netcdf("not.nc", &r, &d), YS_ERR_IO);
  assert_int_equal(ys_table_read_netcdf("absent.nc", &r, &d), YS_ERR_IO);
  ys_table_free(&t);
  ys_job_free(&job);
}

/* Two sources, as a loader records them. */
static void put_sources(ys_table *t)
{
  ys_source v[2];
  memset(v, 0, sizeof(v));
  snprintf(v[0].path, sizeof(v[0].path), "deck/t.fst");
  snprintf(v[1].path, sizeof(v[1].path), "deck/Airfoils/thin airfoil.dat");
  for (int i = 0; i < 64; i++) {
    v[0].sha256[i] = "0123456789abcdef"[(i * 7) % 16];
    v[1].sha256[i] = "0123456789abcdef"[(i * 5 + 3) % 16];
  }
  assert_int_equal(ys_table_set_sources(t, v, 2), YS_OK);
}

/* The turbine's source files survive the file as they were; an
 * attribute that is not such a list is an error naming it; a table
 * without one (the built-in turbine, an older table) has none. */
static void netcdf_sources(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table t, r;
  table_local(&t, &job);
  ys_diag d;
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_OK);
  assert_int_equal(r.n_sources, 0);
  ys_table_free(&r);
  put_sources(&t);
  assert_int_equal(ys_table_write_netcdf(&t, "t.nc", &d), YS_OK);
  assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_OK);
  assert_int_equal(r.n_sources, 2);
  assert_memory_equal(r.sources, t.sources, 2 * sizeof(ys_source));
  ys_lut *lut = NULL;
  assert_int_equal(ys_lut_from_table(&r, &lut, &d), YS_OK);
  ys_table_free(&r);
  const ys_lut_info *li = ys_lut_get_info(lut);
  assert_int_equal(li->n_sources, 2);
  assert_string_equal(li->sources[1].path, "deck/Airfoils/thin airfoil.dat");
  ys_lut_destroy(lut);
  static const char *const bad[] = {
      "0123  deck/t.fst\n",
      "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef deck/t.fst\n",
      "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef  \n",
      "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef  a\n\n",
      "0123456789ABCDEF0123456789abcdef0123456789abcdef0123456789abcdef  a\n"};
  for (size_t k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
    int ncid;
    assert_int_equal(nc_open("t.nc", NC_WRITE, &ncid), NC_NOERR);
    assert_int_equal(nc_redef(ncid), NC_NOERR);
    assert_int_equal(nc_put_att_text(ncid, NC_GLOBAL, "turbine_sources", strlen(bad[k]), bad[k]),
                     NC_NOERR);
    assert_int_equal(nc_close(ncid), NC_NOERR);
    ys_diag_clear(&d);
    assert_int_equal(ys_table_read_netcdf("t.nc", &r, &d), YS_ERR_PARSE);
    char buf[1400];
    printf("    -> %s\n", ys_diag_format(&d, buf, sizeof(buf)));
    assert_non_null(strstr(d.field, "turbine_sources line "));
    assert_null(r.cells);
  }
  ys_table_free(&t);
  ys_job_free(&job);
}

/* The status of row `row` of the CSV (table order: row i is cell i). */
static int c_status_of(const ys_table *t, size_t row)
{
  return t->cells[row].status;
}

static void csv_header_rows(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table t;
  table_local(&t, &job);
  ys_diag d;
  put_sources(&t);
  /* a name with a line break (a table from the bus) keeps to its line */
  snprintf(t.turbine_name, sizeof(t.turbine_name), "tur\nbine");
  assert_int_equal(ys_table_write_csv(&t, "t.csv", &d), YS_OK);
  FILE *f = fopen("t.csv", "r");
  assert_non_null(f);
  char line[1024];
  /* What made it and the turbine, as '#' lines before the header row. */
  assert_non_null(fgets(line, sizeof(line), f));
  assert_int_equal(strncmp(line, "# yawsweep table: job small (job_hash ", 38), 0);
  assert_non_null(strstr(line, "turbine tur?bine (turbine_hash "));
  assert_non_null(fgets(line, sizeof(line), f));
  char want[1024];
  snprintf(want, sizeof(want), "# turbine: rotor_diameter_m %.17g, hub_height_m %.17g,",
           t.rotor_diameter, t.hub_height);
  assert_int_equal(strncmp(line, want, strlen(want)), 0);
  for (int i = 0; i < 2; i++) {
    assert_non_null(fgets(line, sizeof(line), f));
    snprintf(want, sizeof(want), "# turbine_source: %s  %s\n", t.sources[i].sha256,
             t.sources[i].path);
    assert_string_equal(line, want);
  }
  assert_non_null(fgets(line, sizeof(line), f));
  assert_string_equal(line, "shear,veer_deg,wind_speed,yaw_deg,gain,power_ratio,rotor_speed_ratio,"
                            "torque_ratio,thrust_ratio,omega,power,pitch,region,electrical_power,"
                            "cp,ct,axial_induction,status,flags,status_name,model,"
                            "induction,skew_correction,bem_options,momentum_closure,controller\n");
  size_t rows = 0;
  while (fgets(line, sizeof(line), f)) {
    double v[17];
    int st;
    char fl[128], sn[64], mo[64], in[64], sk[64], bo[64], mc[32], ct[16];
    assert_int_equal(
        sscanf(line,
               "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%127[^,],"
               "%63[^,],%63[^,],%63[^,],%63[^,],%63[^,],%31[^,],%15s",
               &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11],
               &v[12], &v[13], &v[14], &v[15], &v[16], &st, fl, sn, mo, in, sk, bo, mc, ct),
        26);
    assert_string_equal(ct, t.controller);
    assert_string_equal(mc, t.momentum);
    /* the status by name and the model on every row */
    assert_string_equal(sn, ys_status_name(c_status_of(&t, rows)));
    assert_string_equal(mo, t.model_name);
    assert_string_equal(in, t.induction);
    assert_string_equal(sk, t.skew);
    assert_true(strchr(bo, ',') == NULL && bo[0] != '\0');
    /* Row order is the table's: shear, veer, wind speed, yaw, gain, gain
     * fastest. */
    const size_t ig = rows % 2, iy = rows / 2 % 4, iw = rows / 8 % 2, iv = rows / 16 % 2,
                 is = rows / 32;
    const ys_cell *c = &t.cells[ys_table_index(&t, is, iv, iw, iy, ig)];
    assert_true(v[0] == t.shear[is]);
    assert_true(v[1] == ys_angle_deg(t.veer[iv]));
    assert_true(v[2] == t.wind_speed[iw]);
    assert_true(v[3] == ys_angle_deg(t.yaw[iy]));
    assert_true(v[4] == t.gain[ig]);
    assert_true(v[5] == c->power_ratio); /* %.17g reads back exactly */
    assert_true(v[10] == c->power);
    assert_int_equal(st, c->status);
    char want[128];
    ys_flags_describe(c->flags, want, sizeof(want));
    for (char *ch = want; *ch; ch++)
      if (*ch == ',')
        *ch = '|';
    assert_string_equal(fl, want);
    rows++;
  }
  fclose(f);
  assert_int_equal(rows, ys_table_points(&t));
  ys_table_free(&t);
  ys_job_free(&job);
}

/* Determinism, in-process side: a cell's bits do not depend on the run or
 * on the order in which pairs are computed (the service side is
 * service.determinism and its kin). */
static void determinism_order(void **state)
{
  (void)state;
  ys_job job = small_job();
  ys_table a, b, c;
  table_local(&a, &job);
  table_local(&b, &job);
  assert_same_table(&a, &b);

  /* Pairs in reverse order with a fresh rotor, each pair's yaws computed
   * after another pair's. */
  assert_int_equal(ys_table_init(&c, &job), YS_OK);
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  ys_cell cells[8], ref;
  for (size_t p = ys_table_pairs(&c); p-- > 0;) {
    assert_int_equal(ys_sweep_pair(rotor, &job, p, cells, &ref), YS_OK);
    assert_int_equal(ys_table_set_pair(&c, p, cells, &ref), YS_OK);
  }
  ys_rotor_destroy(rotor);
  assert_same_table(&a, &c);
  for (size_t i = 0; i < ys_table_points(&a); i++)
    assert_int_equal(a.cells[i].status, YS_OK);
  ys_table_free(&a);
  ys_table_free(&b);
  ys_table_free(&c);
  ys_job_free(&job);
}

static void k1_power_is_speed_cubed(void **state)
{
  (void)state;
  write_file("k1.yaml", "name: k1\nturbine: builtin\n"
                        "grid:\n  shear: [-0.3, 0.0, 0.3]\n  veer_deg: [0, 30]\n"
                        "  yaw_deg: \"-30:30:10\"\n  gain: [0.8, 1.0]\n");
  ys_job job = load_ok("k1.yaml");
  ys_table t;
  table_local(&t, &job);
  size_t checked = 0;
  for (size_t is = 0; is < t.n_shear; is++)
    for (size_t iv = 0; iv < t.n_veer; iv++)
      for (size_t iy = 0; iy < t.n_yaw; iy++) {
        const ys_cell *c = &t.cells[ys_table_index(&t, is, iv, 0, iy, 1)];
        assert_int_equal(c->status, YS_OK);
        const double w = c->rotor_speed_ratio;
        ys_assert_near(c->power_ratio, w * w * w, K1_TOL);
        ys_assert_near(c->torque_ratio, w * w, K1_TOL);
        if (t.yaw[iy] == 0.0)
          ys_assert_near(c->power_ratio, 1.0, K1_TOL);
        checked++;
      }
  assert_int_equal(checked, 3 * 2 * 7);
  ys_table_free(&t);
  ys_job_free(&job);
}

/* A reference that cannot be solved fails every cell of its pair with its
 * own status, and the table run goes on. */
static void sweep_reference_failure(void **state)
{
  (void)state;
  ys_job job = small_job();
  /* A gain a thousand times too high: no torque balance in the searched
   * tip-speed ratios, for the aligned rotor as for every yawed one (on the
   * region-2 law; the full controller would hold the rotor at its minimum
   * speed). */
  job.turbine.k0 *= 1000.0;
  job.model.controller = YS_CONTROLLER_REGION2;
  ys_rotor *rotor;
  assert_int_equal(ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &rotor),
                   YS_OK);
  ys_cell cells[8], ref;
  const int rc = ys_sweep_pair(rotor, &job, 0, cells, &ref);
  printf("    reference: %s\n", ys_strerror(rc));
  assert_true(rc < 0);
  assert_int_equal(ref.status, rc);
  for (size_t i = 0; i < 8; i++) {
    assert_int_equal(cells[i].status, rc);
    assert_true(isnan(cells[i].power_ratio));
  }
  assert_int_equal(ys_sweep_pair(rotor, &job, ys_job_pairs(&job), cells, &ref), YS_ERR_RANGE);
  ys_rotor_destroy(rotor);
  ys_table t;
  assert_int_equal(ys_table_init(&t, &job), YS_OK);
  assert_int_equal(ys_table_compute_local(&t, &job), YS_OK);
  for (size_t i = 0; i < ys_table_points(&t); i++)
    assert_int_equal(t.cells[i].status, rc);
  ys_table_free(&t);
  ys_job_free(&job);
}

/* ---- the wind speed axis -------------------------------------------------- */

/* Every pair is computed at its own wind speed: a table over three wind
 * speeds holds at the first the bits of a table of that wind speed alone
 * (at the others too, but for K_0: the built-in turbine's K_0 comes from
 * its optimal tip-speed ratio, solved at the job's first wind speed, which
 * moves it by 1e-12). Under the region-2 law T = K Omega^2 with polars that do not
 * depend on the Reynolds number the model has no speed scale but u_h, so
 * the tip-speed ratio of every state is the same at every wind speed: the
 * aligned power goes as u_h^3, its rotor speed as u_h, and the ratios do
 * not change (to the torque balance's tolerance). A controller that leaves
 * region 2 (rated power, pitch) makes them differ, through u_h alone. */
#define WIND_JOB(winds)                                                                            \
  "name: winds\nturbine: builtin\n"                                                                \
  "model:\n  resolution: {radial: 16, azimuth: 12}\n"                                              \
  "grid:\n  shear: [0.2]\n  veer_deg: [0, 10]\n  wind_speed: " winds "\n"                          \
  "  yaw_deg: [-25, 0, 20]\n  gain: [0.9, 1.1]\n"

static void wind_speed_each_pair(void **state)
{
  (void)state;
  /* 6, 7 and 8 m/s: region 2 of the built-in turbine, aligned and yawed,
   * where the controller's K Omega^2 law makes the state scale with U. */
  write_file("winds.yaml", WIND_JOB("[6, 7, 8]"));
  write_file("eight.yaml", WIND_JOB("[8]"));
  ys_job job = load_ok("winds.yaml"), eight = load_ok("eight.yaml");
  assert_true(job.model.u_hub == 6.0 && eight.model.u_hub == 8.0);
  ys_table t, e;
  table_local(&t, &job);
  table_local(&e, &eight);
  assert_int_equal(ys_table_pairs(&t), 6);
  const size_t ppp = t.n_yaw * t.n_gain;
  for (size_t iv = 0; iv < t.n_veer; iv++) {
    /* The 8 m/s slice is the 8 m/s table, bit for bit. */
    const size_t p = ys_table_pair_index(&t, 0, iv, 2), q = ys_table_pair_index(&e, 0, iv, 0);
    assert_memory_equal(&t.cells[p * ppp], &e.cells[q * ppp], ppp * sizeof(ys_cell));
    assert_memory_equal(&t.ref[p], &e.ref[q], sizeof(ys_cell));
    /* The dimensional identity at 6 and 7 m/s against 8. */
    for (size_t iw = 0; iw < 2; iw++) {
      const size_t pw = ys_table_pair_index(&t, 0, iv, iw);
      const double u = t.wind_speed[iw] / 8.0;
      const ys_cell *rw = &t.ref[pw], *r8 = &t.ref[p];
      assert_int_equal(rw->status, YS_OK);
      ys_assert_near(rw->power / r8->power, u * u * u, 1e-8 * u * u * u);
      ys_assert_near(rw->omega / r8->omega, u, 1e-8 * u);
      ys_assert_near(rw->thrust / r8->thrust, u * u, 1e-8 * u * u);
      for (size_t k = 0; k < ppp; k++) {
        const ys_cell *a = &t.cells[pw * ppp + k], *b = &t.cells[p * ppp + k];
        assert_int_equal(a->status, YS_OK);
        ys_assert_near(a->power_ratio, b->power_ratio, 1e-8);
        ys_assert_near(a->rotor_speed_ratio, b->rotor_speed_ratio, 1e-8);
        ys_assert_near(a->thrust_ratio, b->thrust_ratio, 1e-8);
        ys_assert_near(a->power / b->power, u * u * u, 1e-8 * u * u * u);
      }
    }
  }
  ys_table_free(&t);
  ys_table_free(&e);
  ys_job_free(&job);
  ys_job_free(&eight);
}

/* A table written before the wind-speed axis (tests/data/tables/four-axis.nc,
 * by the version of commit 38088ee, as its job file says) opens as a table
 * of one wind speed, its u_hub; this version computes its job to the same
 * bits; it goes through the new layout and back unchanged; and its
 * summaries read as those of that one wind speed. */
static void four_axis_fixture(void **state)
{
  (void)state;
  const char *old = YS_TEST_DATA "/tables/four-axis.nc";
  ys_table o;
  ys_diag d;
  char buf[1400];
  if (ys_table_read_netcdf(old, &o, &d) != YS_OK)
    fail_msg("%s", ys_diag_format(&d, buf, sizeof(buf)));
  assert_int_equal(o.n_shear, 2);
  assert_int_equal(o.n_veer, 2);
  assert_int_equal(o.n_wind_speed, 1);
  assert_true(o.wind_speed[0] == 9.0);
  assert_int_equal(o.n_yaw, 5);
  assert_int_equal(o.n_gain, 2);
  assert_int_equal(ys_table_filled_count(&o), ys_table_points(&o));
  assert_string_equal(o.job_name, "four-axis");
  /* It kept no turbine dimensions (but the gearbox ratio its summaries
   * wrote). */
  assert_true(isnan(o.rotor_diameter) && isnan(o.hub_height) && isnan(o.rated_power) &&
              isnan(o.tilt) && isnan(o.cone));

  /* The values it has are those of the blade pitch, region, electrical
   * power, C_p, C_t and induction it lacks: absent, NaN. */
  uint32_t want_absent = 0;
  for (size_t k = 0; k < YS__CELL_N_FIELDS; k++)
    if (ys__cell_optional(&ys__cell_fields[k]))
      want_absent |= ys__cell_bit(&ys__cell_fields[k]);
  assert_true(want_absent != 0);
  assert_int_equal(o.absent, want_absent);

  /* The same job now: the same status and flags, the values it has within
   * 1e-8 (the turbine's design point, K_0, is now solved at 8 m/s rather
   * than at the job's 9: the same optimum to the solver's tolerance), and
   * the values it lacks finite in the new table. */
  FILE *f = fopen(YS_TEST_DATA "/tables/four-axis.yaml", "r");
  assert_non_null(f);
  static char text[4096];
  text[fread(text, 1, sizeof(text) - 1, f)] = '\0';
  fclose(f);
  write_file("four-axis.yaml", text);
  ys_job job = load_ok("four-axis.yaml");
  ys_table t;
  table_local(&t, &job);
  assert_int_equal(ys_table_points(&t), ys_table_points(&o));
  for (size_t i = 0; i < ys_table_points(&t) + ys_table_pairs(&t); i++) {
    const int is_ref = i >= ys_table_points(&t);
    const size_t j = is_ref ? i - ys_table_points(&t) : i;
    const ys_cell *a = is_ref ? &t.ref[j] : &t.cells[j], *b = is_ref ? &o.ref[j] : &o.cells[j];
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->flags, b->flags);
    for (size_t k = 0; k < YS__CELL_N_FIELDS; k++) {
      const ys__cell_field *fd = &ys__cell_fields[k];
      if (fd->kind != YS__CELL_DOUBLE || (is_ref && fd->ref < 0))
        continue;
      const double x = ys__cell_f64(a, fd), y = ys__cell_f64(b, fd);
      if (o.absent & ys__cell_bit(fd)) {
        assert_true(isnan(y));
        assert_true(isfinite(x));
      } else {
        ys_assert_near(x, y, 1e-8 * fabs(y));
      }
    }
  }
  assert_true(t.job_hash != o.job_hash);
  /* Both hashes cover more since (the wind-speed axis, the controller and its
   * limits): an old table is never taken for a new one. */
  assert_true(t.turbine_hash != o.turbine_hash);
  assert_true(o.gearbox_ratio == job.turbine.gearbox_ratio);

  /* Old layout -> new layout -> the same table. */
  ys_table r;
  assert_int_equal(ys_table_write_netcdf(&o, "new.nc", &d), YS_OK);
  assert_int_equal(ys_table_read_netcdf("new.nc", &r, &d), YS_OK);
  assert_same_table(&o, &r);
  assert_string_equal(r.created, o.created);
  ys_table_free(&r);

  /* Its summaries: those of its one wind speed; written back into a copy of
   * the old file (which has no wind_speed dimension) they read the same. */
  ys_summary s, s2;
  if (ys_summary_read_netcdf(old, &s, &d) != YS_OK)
    fail_msg("%s", ys_diag_format(&d, buf, sizeof(buf)));
  assert_int_equal(s.n_wind_speed, 1);
  assert_true(s.wind_speed[0] == 9.0);
  assert_int_equal(s.n_yaw, 5);
  assert_int_equal(s.n_yaw_abs, 2);
  assert_true(isfinite(s.pp_all[3]));
  char cmd[1024];
  snprintf(cmd, sizeof(cmd), "cp '%s' copy.nc", old);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(ys_summary_write_netcdf(&s, "copy.nc", &d), YS_OK);
  assert_int_equal(ys_summary_read_netcdf("copy.nc", &s2, &d), YS_OK);
  assert_memory_equal(s.pp_all, s2.pp_all, 4 * sizeof(double));
  assert_memory_equal(s.gain_opt, s2.gain_opt, 4 * 5 * sizeof(double));
  ys_summary_free(&s2);
  assert_int_equal(ys_table_read_netcdf("copy.nc", &r, &d), YS_OK);
  assert_int_equal(r.n_wind_speed, 1);
  ys_table_free(&r);
  /* A summary of two wind speeds does not go into a file of the old layout. */
  ys_summary two;
  assert_int_equal(ys_summary_init(&two, 2, 2, 2, 5, 2), YS_OK);
  memcpy(two.shear, s.shear, 2 * sizeof(double));
  memcpy(two.veer, s.veer, 2 * sizeof(double));
  memcpy(two.yaw, s.yaw, 5 * sizeof(double));
  two.wind_speed[0] = 9.0;
  two.wind_speed[1] = 10.0;
  assert_int_equal(ys_summary_write_netcdf(&two, "copy.nc", &d), YS_ERR_MISMATCH);
  ys_summary_free(&two);
  ys_summary_free(&s);

  ys_table_free(&t);
  ys_table_free(&o);
  ys_job_free(&job);
}

#include "test_table_cell.h"

int main(int argc, char **argv)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup_dir, teardown_dir)
  const struct CMUnitTest tests[] = {
      T(netcdf_roundtrip),
      T(netcdf_absolute_gain),
      T(netcdf_ncdump),
      T(netcdf_atomic_write),
      T(netcdf_read_missing),
      T(netcdf_sources),
      T(csv_header_rows),
      T(determinism_order),
      T(k1_power_is_speed_cubed),
      T(sweep_reference_failure),
      T(wind_speed_each_pair),
      T(four_axis_fixture),
      T(cell_list),
  };
#undef T
  return ys_test_main(tests, sizeof(tests) / sizeof(tests[0]), argc, argv);
}
