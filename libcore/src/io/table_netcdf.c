/* table_netcdf.c: the table as NetCDF-4 (CF-1.8 style, read by ncdump,
 * xarray and the `serve` verb): written under a temporary name and renamed
 * into place, and read back with every variable, attribute and axis
 * checked; a table of the layout before the wind-speed axis reads as a
 * table of one wind speed. The layout is documented in docs/files.md. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <netcdf.h>

#include "yawsweep/table.h"
#include "ys__axis.h"
#include "ys__cell.h"
#include "ys__file.h"
#include "ys__table.h"
#include "ys__util.h"

/* deflate level for the 4-D variables: level 1 with shuffle gets most of the
 * gain (smooth ratios, NaN-filled gaps) at little CPU. */
#define DEFLATE_LEVEL 1

static const char SIGN_CONVENTIONS[] =
    "Heights z above ground. Azimuth theta = 0 with the blade pointing up "
    "(element at z = z_h + r cos theta). Wind direction alpha(z) in degrees, "
    "0 = north, clockwise positive (meteorological). yaw = gamma = alpha(z_h) - beta "
    "(beta: nacelle position); positive gamma is a counter-clockwise nacelle offset "
    "seen from above. veer = alpha(z_h + R) - alpha(z_h - R), linear in z; positive "
    "= veering (clockwise with height, northern-hemisphere Ekman sense), negative = "
    "backing. shear: u(z) = u_h (z / z_h)^shear. Ratios are yawed over aligned "
    "(gamma = 0, nominal gain K_0, same profile).";

/* The status variable's flags: every value a cell can hold (the status
 * names come from YS_STATUS_MAP). */
#define YS__STATUS_FLAG(sym, value, name, msg) {YS_##sym, name},
static const struct {
  int value;
  const char *meaning;
} STATUS_FLAGS[] = {{YS_CELL_NOT_COMPUTED, "not_computed"}, YS_STATUS_MAP(YS__STATUS_FLAG)};
#undef YS__STATUS_FLAG
#define N_STATUS_FLAGS (sizeof(STATUS_FLAGS) / sizeof(STATUS_FLAGS[0]))

/* The dimensions and coordinate variables: YS_AXIS_MAP's. */
static const struct {
  const char *name, *units, *long_name, *comment;
  int angle;
} AXES[YS_N_AXES] = {
#define AXIS_ROW(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                       \
  {#name, units, ln, cm, angle},
    YS_AXIS_MAP(AXIS_ROW)
#undef AXIS_ROW
};
static const char GAIN_UNITS_REL[] = "1";
static const char GAIN_UNITS_ABS[] = "N m s2 rad-2";
static const char GAIN_LONG_NAME_ABS[] =
    "yawed generator torque gain K_gamma, low-speed shaft, T = K Omega^2";
/* The dimensions of a pair's values (the aligned references): the axes
 * before the yaw. */
#define N_PAIR_DIMS YS_AXIS_ID_yaw

/* The variables of a cell's values (YS_CELL_MAP, ys__cell.h), in the
 * file's order: the values and statuses of the yawed points, then of the
 * aligned references, then the bit fields of both (CF readers meet the
 * flags after the values they qualify). Pass 0 is everything but the bit
 * fields, pass 1 the bit fields; each pass the yawed variable of every
 * value, then the aligned one where the reference has it. */
typedef struct cell_var {
  const ys__cell_field *f;
  int aligned;
} cell_var;
#define MAX_CELL_VARS (2 * YS__CELL_N_FIELDS)

static size_t cell_vars(cell_var *v /* out, MAX_CELL_VARS */)
{
  size_t n = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int aligned = 0; aligned < 2; aligned++)
      for (size_t k = 0; k < YS__CELL_N_FIELDS; k++) {
        const ys__cell_field *f = &ys__cell_fields[k];
        if ((f->kind == YS__CELL_FLAGS) == pass && (!aligned || f->ref >= 0))
          v[n++] = (cell_var){f, aligned};
      }
  return n;
}

static const char *var_name(const cell_var *v)
{
  return v->aligned ? v->f->aligned_name : v->f->name;
}

static nc_type var_type(const ys__cell_field *f)
{
  return f->kind == YS__CELL_DOUBLE ? NC_DOUBLE : f->kind == YS__CELL_STATUS ? NC_INT : NC_UINT;
}

/* The CF attributes of the status and flags variables, made once. */
typedef struct cf_flags {
  int status_values[N_STATUS_FLAGS];
  char status_meanings[512];
  unsigned masks[32];
  char names[512], comment[2048];
  size_t n_flags;
} cf_flags;

static void cf_flags_make(cf_flags *cf)
{
  cf->status_meanings[0] = '\0';
  for (size_t k = 0; k < N_STATUS_FLAGS; k++) {
    cf->status_values[k] = STATUS_FLAGS[k].value;
    if (k)
      strcat(cf->status_meanings, " ");
    strcat(cf->status_meanings, STATUS_FLAGS[k].meaning);
  }
  /* The envelope flags as a CF bit field: flag_masks and flag_meanings from
   * yawsweep/flags.h, the explanations in the comment. */
  cf->names[0] = cf->comment[0] = '\0';
  cf->n_flags = ys_flag_count();
  for (size_t k = 0; k < cf->n_flags; k++) {
    cf->masks[k] = ys_flag_bit(k);
    const size_t un = strlen(cf->names), uc = strlen(cf->comment);
    snprintf(cf->names + un, sizeof(cf->names) - un, "%s%s", k ? " " : "", ys_flag_name(k));
    snprintf(cf->comment + uc, sizeof(cf->comment) - uc, "%s%s: %s", k ? "; " : "", ys_flag_name(k),
             ys_flag_meaning(k));
  }
}

/* ---- NetCDF writer ---------------------------------------------------- */

#define NC_TRY(call, what)                                                                         \
  do {                                                                                             \
    const int e_ = (call);                                                                         \
    if (e_ != NC_NOERR) {                                                                          \
      rc = ys_diag_set(d, YS_ERR_IO, path, 0, (what), "NetCDF: %s", nc_strerror(e_));              \
      goto fail_nc;                                                                                \
    }                                                                                              \
  } while (0)

static int put_text(int ncid, int varid, const char *name, const char *value)
{
  return nc_put_att_text(ncid, varid, name, strlen(value), value);
}

/* NetCDF's error e as the status of writing `what` of path. */
static int nc_fail(int e, const char *path, const char *what, ys_diag *d)
{
  return ys_diag_set(d, YS_ERR_IO, path, 0, what, "NetCDF: %s", nc_strerror(e));
}

#define NC_CHECK(call)                                                                             \
  do {                                                                                             \
    const int e_ = (call);                                                                         \
    if (e_ != NC_NOERR)                                                                            \
      return nc_fail(e_, path, nm, d);                                                             \
  } while (0)

/* Defines one cell variable and its attributes by its kind: a value has a
 * NaN fill and units, a status the CF flag_values of every status, a bit
 * field the flag_masks (and, on the yawed variable, what each bit means).
 * The 4-D variables are deflated. No _FillValue on the status variables:
 * every value is written, and xarray would otherwise mask "not computed"
 * and turn the ints into floats. */
static int def_cell_var(int ncid, const cell_var *v, const int *dim, const cf_flags *cf, int *varid,
                        const char *path, ys_diag *d)
{
  const ys__cell_field *f = v->f;
  const char *nm = var_name(v);
  const double nan = NAN;
  NC_CHECK(nc_def_var(ncid, nm, var_type(f), v->aligned ? N_PAIR_DIMS : YS_N_AXES, dim, varid));
  if (!v->aligned)
    NC_CHECK(nc_def_var_deflate(ncid, *varid, 1, 1, DEFLATE_LEVEL));
  if (f->kind == YS__CELL_DOUBLE)
    NC_CHECK(nc_def_var_fill(ncid, *varid, 0, &nan));
  NC_CHECK(put_text(ncid, *varid, "long_name", v->aligned ? f->aligned_long_name : f->long_name));
  switch (f->kind) {
  case YS__CELL_DOUBLE: NC_CHECK(put_text(ncid, *varid, "units", f->units)); break;
  case YS__CELL_STATUS:
    NC_CHECK(
        nc_put_att_int(ncid, *varid, "flag_values", NC_INT, N_STATUS_FLAGS, cf->status_values));
    NC_CHECK(put_text(ncid, *varid, "flag_meanings", cf->status_meanings));
    break;
  case YS__CELL_FLAGS:
    NC_CHECK(nc_put_att_uint(ncid, *varid, "flag_masks", NC_UINT, cf->n_flags, cf->masks));
    NC_CHECK(put_text(ncid, *varid, "flag_meanings", cf->names));
    if (!v->aligned)
      NC_CHECK(put_text(ncid, *varid, "comment", cf->comment));
    break;
  }
  return YS_OK;
}

/* Writes one cell variable's values; a cell nobody computed is written as
 * NaN, YS_CELL_NOT_COMPUTED and no flags whatever it holds. buf and ibuf
 * hold a value per point. */
static int put_cell_var(int ncid, int varid, const cell_var *v, const ys_table *t, double *buf,
                        int *ibuf, const char *path, ys_diag *d)
{
  const ys__cell_field *f = v->f;
  const char *nm = var_name(v);
  const size_t n = v->aligned ? ys_table_pairs(t) : ys_table_points(t);
  const ys_cell *cells = v->aligned ? t->ref : t->cells;
  const uint8_t *filled = v->aligned ? NULL : t->filled;
  unsigned *ubuf = (unsigned *)ibuf;
  for (size_t i = 0; i < n; i++) {
    const int have = filled == NULL || filled[i];
    const ys_cell *c = &cells[i];
    switch (f->kind) {
    case YS__CELL_DOUBLE: buf[i] = have ? ys__cell_f64(c, f) : NAN; break;
    case YS__CELL_STATUS: ibuf[i] = have ? c->status : YS_CELL_NOT_COMPUTED; break;
    case YS__CELL_FLAGS: ubuf[i] = have ? c->flags : 0u; break;
    }
  }
  if (f->kind == YS__CELL_DOUBLE)
    NC_CHECK(nc_put_var_double(ncid, varid, buf));
  else if (f->kind == YS__CELL_STATUS)
    NC_CHECK(nc_put_var_int(ncid, varid, ibuf));
  else
    NC_CHECK(nc_put_var_uint(ncid, varid, ubuf));
  return YS_OK;
}

/* Reads one cell variable into the table's cells or references. A status
 * sets filled (a yawed one), a bit field must hold only known bits. */
static int get_cell_var(int ncid, int varid, const cell_var *v, ys_table *t, double *buf, int *ibuf,
                        const char *path, ys_diag *d)
{
  const ys__cell_field *f = v->f;
  const char *nm = var_name(v);
  const size_t n = v->aligned ? ys_table_pairs(t) : ys_table_points(t);
  ys_cell *cells = v->aligned ? t->ref : t->cells;
  unsigned *ubuf = (unsigned *)ibuf;
  if (f->kind == YS__CELL_DOUBLE)
    NC_CHECK(nc_get_var_double(ncid, varid, buf));
  else if (f->kind == YS__CELL_STATUS)
    NC_CHECK(nc_get_var_int(ncid, varid, ibuf));
  else
    NC_CHECK(nc_get_var_uint(ncid, varid, ubuf));
  for (size_t i = 0; i < n; i++) {
    ys_cell *c = &cells[i];
    switch (f->kind) {
    case YS__CELL_DOUBLE: *ys__cell_f64p(c, f) = buf[i]; break;
    case YS__CELL_STATUS:
      c->status = ibuf[i];
      if (!v->aligned)
        t->filled[i] = ibuf[i] != YS_CELL_NOT_COMPUTED;
      break;
    case YS__CELL_FLAGS:
      /* Only the bits this version knows. */
      if (ubuf[i] & ~YS_FLAGS_KNOWN)
        return ys_diag_set(d, YS_ERR_RANGE, path, 0, nm, "value %zu holds unknown flag bits %#x",
                           i + 1, ubuf[i] & ~YS_FLAGS_KNOWN);
      c->flags = ubuf[i];
      break;
    }
  }
  return YS_OK;
}
#undef NC_CHECK

/* NC_TRY for the helpers: returns the status instead of unwinding. */
#define NC_RET(call, what)                                                                         \
  do {                                                                                             \
    const int e_ = (call);                                                                         \
    if (e_ != NC_NOERR)                                                                            \
      return ys_diag_set(d, YS_ERR_IO, path, 0, (what), "NetCDF: %s", nc_strerror(e_));            \
  } while (0)

/* The dimensions and their coordinate variables with CF attributes. */
static int def_axes(int ncid, const ys_table *t, const size_t lens[YS_N_AXES], int dim[YS_N_AXES],
                    int coord[YS_N_AXES], const char *path, ys_diag *d)
{
  for (int i = 0; i < YS_N_AXES; i++) {
    const char *nm = AXES[i].name;
    NC_RET(nc_def_dim(ncid, nm, lens[i], &dim[i]), nm);
    NC_RET(nc_def_var(ncid, nm, NC_DOUBLE, 1, &dim[i], &coord[i]), nm);
    const int abs_gain = i == YS_AXIS_ID_gain && !t->gain_relative;
    NC_RET(put_text(ncid, coord[i], "units", abs_gain ? GAIN_UNITS_ABS : AXES[i].units), nm);
    NC_RET(put_text(ncid, coord[i], "long_name", abs_gain ? GAIN_LONG_NAME_ABS : AXES[i].long_name),
           nm);
    if (AXES[i].comment != NULL)
      NC_RET(put_text(ncid, coord[i], "comment", AXES[i].comment), nm);
  }
  /* CF's name for the wind speed, so that tools know the axis. */
  NC_RET(put_text(ncid, coord[YS_AXIS_ID_wind_speed], "standard_name", "wind_speed"), "wind_speed");
  return YS_OK;
}

/* The global attributes: what made the table, so a controller can tell two
 * tables apart and a person can reproduce one. */
static int put_globals(int ncid, const ys_table *t, size_t n, const char *path, ys_diag *d)
{
  /* Global attributes: what made the table, so a controller can tell two
   * tables apart and a person can reproduce one. */
  char created[32], text[1024];
  /* A table read from a file or received keeps its own creation time
   * (listen --output, serve): only a new table gets the current time. */
  if (t->created[0] != '\0')
    snprintf(created, sizeof(created), "%s", t->created);
  else
    ys__utc_time(time(NULL), 1, created, sizeof(created));
  const int G = NC_GLOBAL;
  NC_RET(put_text(ncid, G, "Conventions", "CF-1.8"), "Conventions");
  NC_RET(put_text(ncid, G, "title", "yawsweep power-ratio table of a yawed wind turbine"), "title");
  NC_RET(put_text(ncid, G, "source",
                  "blade-element model with shear and veer (Howland et al., Influence of "
                  "atmospheric conditions on the power production of utility-scale wind "
                  "turbines in yaw misalignment)"),
         "source");
  NC_RET(put_text(ncid, G, "job_name", t->job_name), "job_name");
  snprintf(text, sizeof(text), "%016" PRIx64, t->job_hash);
  NC_RET(put_text(ncid, G, "job_hash", text), "job_hash");
  NC_RET(put_text(ncid, G, "turbine_name", t->turbine_name), "turbine_name");
  snprintf(text, sizeof(text), "%016" PRIx64, t->turbine_hash);
  NC_RET(put_text(ncid, G, "turbine_hash", text), "turbine_hash");
  NC_RET(nc_put_att_double(ncid, G, "turbine_k0", NC_DOUBLE, 1, &t->k0), "turbine_k0");
  NC_RET(put_text(ncid, G, "model", t->model_name), "model");
  NC_RET(put_text(ncid, G, "induction", t->induction), "induction");
  NC_RET(put_text(ncid, G, "skew_correction", t->skew), "skew_correction");
  NC_RET(put_text(ncid, G, "momentum_closure", t->momentum), "momentum_closure");
  NC_RET(put_text(ncid, G, "controller", t->controller[0] ? t->controller : "region2"),
         "controller");
  NC_RET(put_text(ncid, G, "geometry", t->geometry[0] ? t->geometry : "flat"), "geometry");
  NC_RET(put_text(ncid, G, "bem_options", t->bem), "bem_options");
  NC_RET(put_text(ncid, G, "rotor_speed", t->rotor_speed), "rotor_speed");
  NC_RET(put_text(ncid, G, "gain_kind", t->gain_relative ? "relative" : "absolute"), "gain_kind");
  /* A table of one wind speed says it the way a table of the layout before
   * the wind-speed axis did, for readers of that layout. */
  if (t->n_wind_speed == 1)
    NC_RET(nc_put_att_double(ncid, G, "u_hub", NC_DOUBLE, 1, &t->wind_speed[0]), "u_hub");
  /* The turbine, to check a table against the turbine a user models; a value
   * the turbine file does not give is left out. */
  const struct {
    const char *name;
    double v;
  } turbine[] = {{"rotor_diameter", t->rotor_diameter}, {"hub_height", t->hub_height},
                 {"rated_power", t->rated_power},       {"gearbox_ratio", t->gearbox_ratio},
                 {"tilt_deg", ys_angle_deg(t->tilt)},   {"cone_deg", ys_angle_deg(t->cone)}};
  for (size_t k = 0; k < sizeof(turbine) / sizeof(turbine[0]); k++)
    if (isfinite(turbine[k].v))
      NC_RET(nc_put_att_double(ncid, G, turbine[k].name, NC_DOUBLE, 1, &turbine[k].v),
             turbine[k].name);
  /* The files the turbine was read from, as sha256sum prints them (left
   * out for the built-in turbine). */
  if (t->n_sources > 0) {
    char *m = ys__sources_format(t->sources, t->n_sources);
    if (m == NULL)
      return YS_ERR_NOMEM;
    const int e = put_text(ncid, G, "turbine_sources", m);
    free(m);
    NC_RET(e, "turbine_sources");
  }
  snprintf(text, sizeof(text), "radial=%zu azimuth=%zu", t->n_radial, t->n_azimuth);
  NC_RET(put_text(ncid, G, "resolution", text), "resolution");
  const int res[2] = {(int)t->n_radial, (int)t->n_azimuth};
  NC_RET(nc_put_att_int(ncid, G, "n_radial", NC_INT, 1, &res[0]), "n_radial");
  NC_RET(nc_put_att_int(ncid, G, "n_azimuth", NC_INT, 1, &res[1]), "n_azimuth");
  const double pitch_deg = ys_angle_deg(t->pitch);
  NC_RET(nc_put_att_double(ncid, G, "pitch_deg", NC_DOUBLE, 1, &pitch_deg), "pitch_deg");
  NC_RET(nc_put_att_double(ncid, G, "solver_xtol_rel", NC_DOUBLE, 1, &t->xtol_rel),
         "solver_xtol_rel");
  NC_RET(nc_put_att_int(ncid, G, "solver_maxeval", NC_INT, 1, &t->maxeval), "solver_maxeval");
  NC_RET(put_text(ncid, G, "sign_conventions", SIGN_CONVENTIONS), "sign_conventions");
  NC_RET(put_text(ncid, G, "units_note",
                  "u_hub (the one wind speed of a table of one) in m s-1, turbine_k0 in N m s2 "
                  "rad-2 (low-speed shaft), pitch_deg in degree; the turbine: rotor_diameter and "
                  "hub_height in m, rated_power in W (rotor power at rated, absent when the "
                  "turbine file gives none), gearbox_ratio 1, tilt_deg (shaft tilt) and cone_deg "
                  "(precone) in degree"),
         "units_note");
  NC_RET(put_text(ncid, G, "software_version", ys_version()), "software_version");
  NC_RET(put_text(ncid, G, "date_created", created), "date_created");
  snprintf(text, sizeof(text), "%s: yawsweep %s wrote job '%s', %zu of %zu points computed",
           created, ys_version(), t->job_name, ys_table_filled_count(t), n);
  NC_RET(put_text(ncid, G, "history", text), "history");
  return YS_OK;
}

int ys_table_write_netcdf(const ys_table *t, const char *path, ys_diag *d)
{
  if (t == NULL || path == NULL || t->cells == NULL)
    return YS_ERR_INVAL;
  char tmp[YS__PATH_LEN + YS__TMP_SUFFIX_LEN];
  if (!ys__tmp_name(path, tmp, sizeof(tmp)))
    return ys_diag_set(d, YS_ERR_IO, path, 0, "", "path too long");
  const size_t n = ys_table_points(t);
  size_t nbuf = n, lens[YS_N_AXES];
  for (int i = 0; i < YS_N_AXES; i++) {
    (void)ys__table_axis(t, i, &lens[i]);
    if (lens[i] > nbuf)
      nbuf = lens[i];
  }
  double *buf = malloc(nbuf * sizeof(double));
  int *ibuf = malloc(n * sizeof(int));
  int rc = YS_OK;
  if (buf == NULL || ibuf == NULL) {
    rc = YS_ERR_NOMEM;
    goto fail_alloc;
  }

  int ncid, is_open = 0;
  NC_TRY(nc_create(tmp, NC_NETCDF4 | NC_CLOBBER, &ncid), "");
  is_open = 1;

  int dim[YS_N_AXES], coord[YS_N_AXES];
  if ((rc = def_axes(ncid, t, lens, dim, coord, path, d)) != YS_OK)
    goto fail_nc;

  cf_flags cf;
  cf_flags_make(&cf);
  cell_var vars[MAX_CELL_VARS];
  const size_t n_vars = cell_vars(vars);
  int varid[MAX_CELL_VARS];
  /* A table read from an older file keeps lacking what it lacked. */
  for (size_t k = 0; k < n_vars; k++)
    if (!(t->absent & ys__cell_bit(vars[k].f)) &&
        (rc = def_cell_var(ncid, &vars[k], dim, &cf, &varid[k], path, d)) != YS_OK)
      goto fail_nc;

  if ((rc = put_globals(ncid, t, n, path, d)) != YS_OK)
    goto fail_nc;
  NC_TRY(nc_enddef(ncid), "");

  /* Coordinates in file units: angles in degrees as the job gave them. */
  for (int i = 0; i < YS_N_AXES; i++) {
    size_t len;
    const double *ax = ys__table_axis(t, i, &len);
    for (size_t j = 0; j < len; j++)
      buf[j] = AXES[i].angle ? ys_angle_deg(ax[j]) : ax[j];
    NC_TRY(nc_put_var_double(ncid, coord[i], buf), AXES[i].name);
  }
  for (size_t k = 0; k < n_vars; k++)
    if (!(t->absent & ys__cell_bit(vars[k].f)) &&
        (rc = put_cell_var(ncid, varid[k], &vars[k], t, buf, ibuf, path, d)) != YS_OK)
      goto fail_nc;
  is_open = 0;
  NC_TRY(nc_close(ncid), "");

  rc = ys__commit_tmp(tmp, path, d);
  free(buf);
  free(ibuf);
  return rc;

fail_nc:
  if (is_open)
    nc_close(ncid);
  unlink(tmp);
fail_alloc:
  free(buf);
  free(ibuf);
  return rc;
}

/* ---- NetCDF reader ---------------------------------------------------- */

/* The variable `name` must exist, be numeric and have exactly dims[0..nd). */
static int need_var(int ncid, const char *path, const char *name, int nd, const int *dims,
                    int *varid, ys_diag *d)
{
  if (nc_inq_varid(ncid, name, varid) != NC_NOERR)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, name, "variable '%s' is missing", name);
  int ndims, dimids[NC_MAX_VAR_DIMS];
  nc_type type;
  if (nc_inq_var(ncid, *varid, NULL, &type, &ndims, dimids, NULL) != NC_NOERR)
    return ys_diag_set(d, YS_ERR_IO, path, 0, name, "cannot inquire variable '%s'", name);
  if (type == NC_CHAR || type == NC_STRING)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, name, "variable '%s' is not numeric", name);
  int ok = ndims == nd;
  for (int i = 0; ok && i < nd; i++)
    ok = dimids[i] == dims[i];
  if (!ok) {
    char want[128] = "";
    for (int i = 0; i < nd; i++) {
      char dn[NC_MAX_NAME + 1] = "?";
      nc_inq_dimname(ncid, dims[i], dn);
      const size_t u = strlen(want);
      snprintf(want + u, sizeof(want) - u, "%s%s", i ? ", " : "", dn);
    }
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, name,
                       "variable '%s' must have the dimensions (%s)", name, want);
  }
  return YS_OK;
}

/* A text attribute into buf; 0 if it is absent (buf ""), -1 if it is not
 * text or does not fit. */
static int get_text(int ncid, int varid, const char *name, char *buf, size_t n)
{
  buf[0] = '\0';
  nc_type type;
  size_t len;
  if (nc_inq_att(ncid, varid, name, &type, &len) != NC_NOERR)
    return 0;
  if (type != NC_CHAR || len >= n)
    return -1;
  if (nc_get_att_text(ncid, varid, name, buf) != NC_NOERR)
    return -1;
  buf[len] = '\0';
  return 1;
}

static int get_hex(int ncid, const char *path, const char *name, uint64_t *out, ys_diag *d)
{
  char buf[64];
  const int r = get_text(ncid, NC_GLOBAL, name, buf, sizeof(buf));
  char *end = buf;
  if (r == 1) {
    errno = 0;
    *out = strtoull(buf, &end, 16);
  }
  if (r != 1 || end == buf || *end != '\0' || errno == ERANGE)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, name,
                       "global attribute '%s' must be a hexadecimal hash", name);
  return YS_OK;
}

#define NC_READ(call, what)                                                                        \
  do {                                                                                             \
    const int e_ = (call);                                                                         \
    if (e_ != NC_NOERR) {                                                                          \
      rc = ys_diag_set(d, YS_ERR_IO, path, 0, (what), "NetCDF: %s", nc_strerror(e_));              \
      goto fail;                                                                                   \
    }                                                                                              \
  } while (0)

/* The turbine's source files (turbine_sources; none when absent). */
static int get_sources(int ncid, ys_table *t, const char *path, ys_diag *d)
{
  static const char nm[] = "turbine_sources";
  nc_type type;
  size_t len;
  if (nc_inq_att(ncid, NC_GLOBAL, nm, &type, &len) != NC_NOERR)
    return YS_OK;
  if (type != NC_CHAR || len > (size_t)YS_SOURCES_MAX * (YS_SOURCE_PATH_LEN + 67))
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, nm,
                       "global attribute '%s' is not text or longer than a list of %d files", nm,
                       YS_SOURCES_MAX);
  char *buf = malloc(len + 1);
  if (buf == NULL)
    return YS_ERR_NOMEM;
  int rc = YS_OK;
  if (nc_get_att_text(ncid, NC_GLOBAL, nm, buf) != NC_NOERR) {
    rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, nm, "global attribute '%s' cannot be read", nm);
  } else {
    buf[len] = '\0';
    if (strlen(buf) != len)
      rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, nm, "holds a NUL byte");
    else
      rc = ys__sources_parse(buf, &t->sources, &t->n_sources, path, nm, d);
  }
  free(buf);
  return rc;
}

/* The global attributes a table is known by (job, turbine, hashes), and the
 * descriptive rest when present. */
static int get_globals(int ncid, ys_table *t, const char *path, ys_diag *d)
{
  /* Identity: which job and turbine made the table. The descriptive rest is
   * read when present. */
  static const char *const required[] = {"job_name", "turbine_name"};
  char *const req_buf[] = {t->job_name, t->turbine_name};
  const size_t req_len[] = {sizeof(t->job_name), sizeof(t->turbine_name)};
  for (size_t k = 0; k < 2; k++)
    if (get_text(ncid, NC_GLOBAL, required[k], req_buf[k], req_len[k]) != 1) {
      return ys_diag_set(d, YS_ERR_PARSE, path, 0, required[k],
                         "global text attribute '%s' is missing or too long", required[k]);
    }
  int rc;
  if ((rc = get_hex(ncid, path, "job_hash", &t->job_hash, d)) != YS_OK ||
      (rc = get_hex(ncid, path, "turbine_hash", &t->turbine_hash, d)) != YS_OK)
    return rc;
  get_text(ncid, NC_GLOBAL, "induction", t->induction, sizeof(t->induction));
  get_text(ncid, NC_GLOBAL, "model", t->model_name, sizeof(t->model_name));
  get_text(ncid, NC_GLOBAL, "skew_correction", t->skew, sizeof(t->skew));
  /* tables written before the controller had a choice used region 2's law */
  /* tables written before the geometry had a choice were of a flat rotor */
  if (get_text(ncid, NC_GLOBAL, "geometry", t->geometry, sizeof(t->geometry)) != 1 ||
      !t->geometry[0])
    snprintf(t->geometry, sizeof(t->geometry), "flat");
  if (get_text(ncid, NC_GLOBAL, "controller", t->controller, sizeof(t->controller)) != 1 ||
      !t->controller[0])
    snprintf(t->controller, sizeof(t->controller), "region2");
  /* tables written before the closures had a choice used the normal one */
  if (get_text(ncid, NC_GLOBAL, "momentum_closure", t->momentum, sizeof(t->momentum)) != 1 ||
      !t->momentum[0])
    snprintf(t->momentum, sizeof(t->momentum), "%s",
             strcmp(t->induction, "none") == 0 || strncmp(t->induction, "constant", 8) == 0
                 ? "-"
                 : "normal");
  get_text(ncid, NC_GLOBAL, "bem_options", t->bem, sizeof(t->bem));
  get_text(ncid, NC_GLOBAL, "rotor_speed", t->rotor_speed, sizeof(t->rotor_speed));
  get_text(ncid, NC_GLOBAL, "date_created", t->created, sizeof(t->created));
  get_text(ncid, NC_GLOBAL, "software_version", t->software_version, sizeof(t->software_version));
  int iv;
  double dv;
  t->k0 = nc_get_att_double(ncid, NC_GLOBAL, "turbine_k0", &dv) == NC_NOERR ? dv : NAN;
  t->pitch =
      nc_get_att_double(ncid, NC_GLOBAL, "pitch_deg", &dv) == NC_NOERR ? ys_angle_rad(dv) : NAN;
  t->xtol_rel = nc_get_att_double(ncid, NC_GLOBAL, "solver_xtol_rel", &dv) == NC_NOERR ? dv : NAN;
  t->maxeval = nc_get_att_int(ncid, NC_GLOBAL, "solver_maxeval", &iv) == NC_NOERR ? iv : 0;
  t->n_radial =
      nc_get_att_int(ncid, NC_GLOBAL, "n_radial", &iv) == NC_NOERR && iv > 0 ? (size_t)iv : 0;
  t->n_azimuth =
      nc_get_att_int(ncid, NC_GLOBAL, "n_azimuth", &iv) == NC_NOERR && iv > 0 ? (size_t)iv : 0;
  /* The turbine; NaN when absent (a table from before they were kept). */
  struct {
    const char *name;
    double *dst;
    int angle;
  } turbine[] = {{"rotor_diameter", &t->rotor_diameter, 0},
                 {"hub_height", &t->hub_height, 0},
                 {"rated_power", &t->rated_power, 0},
                 {"gearbox_ratio", &t->gearbox_ratio, 0},
                 {"tilt_deg", &t->tilt, 1},
                 {"cone_deg", &t->cone, 1}};
  for (size_t k = 0; k < sizeof(turbine) / sizeof(turbine[0]); k++) {
    *turbine[k].dst =
        nc_get_att_double(ncid, NC_GLOBAL, turbine[k].name, &dv) == NC_NOERR ? dv : NAN;
    if (turbine[k].angle)
      *turbine[k].dst = ys_angle_rad(*turbine[k].dst);
  }
  return get_sources(ncid, t, path, d);
}

/* The dimensions: every axis, except that a table of the layout before
 * the wind-speed axis has none for it (then its one wind speed is the
 * u_hub attribute). dim[] of the missing one stays -1, and the variables
 * are looked up with the dimensions the file has. */
static int read_dims(int ncid, const char *path, int *dim, size_t *len, int *vdim, int *n_vdim,
                     int *n_pair_vdim, size_t *n, ys_diag *d)
{
  int rc;
  for (int i = 0; i < YS_N_AXES; i++) {
    const char *nm = AXES[i].name;
    if (nc_inq_dimid(ncid, nm, &dim[i]) != NC_NOERR) {
      if (i == YS_AXIS_ID_wind_speed) {
        dim[i] = -1;
        len[i] = 1;
        continue;
      }
      rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, nm, "dimension '%s' is missing", nm);
      goto fail;
    }
    NC_READ(nc_inq_dimlen(ncid, dim[i], &len[i]), nm);
    if (len[i] == 0 || len[i] > YS_MAX_AXIS_LEN || *n > YS_JOB_MAX_POINTS / len[i]) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, 0, nm,
                       "dimension '%s' has length %zu; tables hold 1 to %d values per axis "
                       "and at most %d points",
                       nm, len[i], YS_MAX_AXIS_LEN, YS_JOB_MAX_POINTS);
      goto fail;
    }
    *n *= len[i];
    vdim[(*n_vdim)++] = dim[i];
    if (i < N_PAIR_DIMS)
      (*n_pair_vdim)++;
  }
  return YS_OK;

fail:
  return rc;
}

int ys_table_read_netcdf(const char *path, ys_table *t, ys_diag *d)
{
  if (path == NULL || t == NULL)
    return YS_ERR_INVAL;
  memset(t, 0, sizeof(*t));
  ys_diag_clear(d);
  int ncid, rc;
  const int e = nc_open(path, NC_NOWRITE, &ncid);
  if (e != NC_NOERR)
    return ys_diag_set(d, YS_ERR_IO, path, 0, "", "cannot open as NetCDF: %s", nc_strerror(e));
  double *buf = NULL;
  int *ibuf = NULL;

  /* the dimensions the file has (dim[] -1 for a missing wind-speed axis) */
  int dim[YS_N_AXES], vdim[YS_N_AXES], n_vdim = 0, n_pair_vdim = 0;
  size_t len[YS_N_AXES], n = 1;
  if ((rc = read_dims(ncid, path, dim, len, vdim, &n_vdim, &n_pair_vdim, &n, d)) != YS_OK)
    goto fail;
  const int four_axes = dim[YS_AXIS_ID_wind_speed] < 0;
  double u_hub = NAN;
  if (four_axes && (nc_get_att_double(ncid, NC_GLOBAL, "u_hub", &u_hub) != NC_NOERR ||
                    !(isfinite(u_hub) && u_hub > 0.0 && u_hub <= 100.0))) {
    rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, "wind_speed",
                     "dimension 'wind_speed' is missing, and no global attribute u_hub in "
                     "(0, 100] m/s gives the table's one wind speed");
    goto fail;
  }
  /* Every variable is checked before anything is allocated or read, so a
   * foreign file is named for its first missing piece. */
  int coord[YS_N_AXES];
  for (int i = 0; i < YS_N_AXES; i++)
    if (dim[i] >= 0 && (rc = need_var(ncid, path, AXES[i].name, 1, &dim[i], &coord[i], d)) != YS_OK)
      goto fail;
  cell_var vars[MAX_CELL_VARS];
  const size_t n_vars = cell_vars(vars);
  int varid[MAX_CELL_VARS];
  uint32_t absent = 0;
  for (size_t k = 0; k < n_vars; k++) {
    varid[k] = -1;
    if (ys__cell_optional(vars[k].f) &&
        nc_inq_varid(ncid, var_name(&vars[k]), &varid[k]) != NC_NOERR) {
      /* a table from before the value was added */
      absent |= ys__cell_bit(vars[k].f);
      varid[k] = -1;
      continue;
    }
    if ((rc = need_var(ncid, path, var_name(&vars[k]), vars[k].aligned ? n_pair_vdim : n_vdim, vdim,
                       &varid[k], d)) != YS_OK)
      goto fail;
  }

  char units[64];
  const int ur = get_text(ncid, coord[YS_AXIS_ID_gain], "units", units, sizeof(units));
  if (ur == 1 && strcmp(units, GAIN_UNITS_REL) == 0)
    t->gain_relative = 1;
  else if (ur == 1 && strcmp(units, GAIN_UNITS_ABS) == 0)
    t->gain_relative = 0;
  else {
    rc = ys_diag_set(d, YS_ERR_PARSE, path, 0, "gain",
                     "the gain variable's units must be \"%s\" (relative) or \"%s\" (absolute)",
                     GAIN_UNITS_REL, GAIN_UNITS_ABS);
    goto fail;
  }
  const int gain_relative = t->gain_relative;
  if ((rc = ys__table_alloc(t, len)) != YS_OK)
    goto fail;
  t->gain_relative = gain_relative;
  buf = malloc(n * sizeof(double));
  ibuf = malloc(n * sizeof(int));
  if (buf == NULL || ibuf == NULL) {
    rc = YS_ERR_NOMEM;
    goto fail;
  }

  /* Axes: finite and strictly increasing (STYLE 7), angles back to rad. */
  for (int i = 0; i < YS_N_AXES; i++) {
    size_t na;
    double *ax = ys__table_axis(t, i, &na);
    if (dim[i] < 0) {
      ax[0] = u_hub;
      continue;
    }
    NC_READ(nc_get_var_double(ncid, coord[i], ax), AXES[i].name);
    char why[160];
    if ((rc = ys__axis_check(AXES[i].name, len[i], ax, why, sizeof(why))) != YS_OK) {
      rc = ys_diag_set(d, rc, path, 0, AXES[i].name, "%s", why);
      goto fail;
    }
    if (AXES[i].angle)
      for (size_t j = 0; j < len[i]; j++)
        ax[j] = ys_angle_rad(ax[j]);
  }
  t->absent = absent;
  for (size_t k = 0; k < n_vars; k++)
    if (!(absent & ys__cell_bit(vars[k].f)) &&
        (rc = get_cell_var(ncid, varid[k], &vars[k], t, buf, ibuf, path, d)) != YS_OK)
      goto fail;
  for (size_t i = 0; i < ys_table_pairs(t); i++)
    ys__cell_as_reference(&t->ref[i]);

  if ((rc = get_globals(ncid, t, path, d)) != YS_OK)
    goto fail;
  free(buf);
  free(ibuf);
  nc_close(ncid);
  return YS_OK;

fail:
  free(buf);
  free(ibuf);
  ys_table_free(t);
  nc_close(ncid);
  return rc;
}
