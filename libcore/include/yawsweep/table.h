/* yawsweep/table.h: the lookup table a sweep produces, dimensions shear x veer
 * x wind speed x yaw x gain (yawsweep/axes.h), computed pair by pair, written
 * as NetCDF-4 (and CSV). */
#ifndef YAWSWEEP_TABLE_H
#define YAWSWEEP_TABLE_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/axes.h"
#include "yawsweep/cell.h"
#include "yawsweep/job.h"
#include "yawsweep/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The axes of a table, n_<name> values at <name> each, in YS_AXIS_MAP's
 * order (SI, rad; the gain relative or absolute as gain_relative says). */
#define YS__TABLE_AXIS_MEMBER(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)          \
  size_t n_##name;                                                                                 \
  double *name;

/* The whole table, row-major in YS_AXIS_MAP's order: index =
 * (((is * n_veer + iv) * n_wind_speed + iw) * n_yaw + iy) * n_gain + ig.
 * A pair is one inflow, (shear, veer) at one wind speed, flat index
 * p = (is * n_veer + iv) * n_wind_speed + iw: its n_yaw * n_gain cells
 * start at p * n_yaw * n_gain, and its aligned reference is ref[p]. */
typedef struct ys_table {
  YS_AXIS_MAP(YS__TABLE_AXIS_MEMBER)
  int gain_relative;
  ys_cell *cells;  /* n_points */
  uint8_t *filled; /* 1 where the cell has been computed */
  /* The aligned reference of each pair, index p as above: its state as a
   * cell (ratios 1 when solved, no values when not). */
  ys_cell *ref;
  /* metadata for the file attributes */
  char job_name[128];
  char turbine_name[128];
  uint64_t turbine_hash, job_hash;
  char induction[64], rotor_speed[64];
  char model_name[32]; /* ys_model_name: "default", "paper" or "custom" */
  char skew[64];       /* ys_skew_describe */
  char momentum[32];   /* ys_momentum_describe: the momentum closure */
  char
      controller[16]; /* ys_controller_describe: "full", "full:no_ps" (schedule off) or "region2" */
  char geometry[8];   /* ys_geometry_describe: "full" or "flat" */
  char bem[64];       /* ys_bem_describe */
  size_t n_radial, n_azimuth;
  /* added after the first draft: more of the model, for the attributes */
  double k0;                 /* turbine's nominal gain K_0, N m/(rad/s)^2 */
  double pitch;              /* blade pitch used, rad (the model's or the turbine's) */
  double xtol_rel;           /* torque-balance tolerance */
  int maxeval;               /* torque-balance evaluation limit */
  char created[32];          /* ISO 8601 UTC; set by read, "" for a table in memory */
  char software_version[32]; /* yawsweep version that wrote it; set by read */
  /* Cell values the file it was read from did not have (a table from
   * before they were added: blade pitch, region, electrical power, C_p,
   * C_t, axial induction), one bit per value in YS_CELL_MAP's order: NaN
   * in every cell, not written again, not checked. 0 for a new table. */
  uint32_t absent;
  /* The turbine, for whoever checks that a table is the turbine they model
   * (ys_turbine's values; NaN where unknown: a table from before these were
   * kept, or a rated power the turbine file does not give). */
  double rotor_diameter; /* m, 2 R */
  double hub_height;     /* m */
  double rated_power;    /* W, rotor (aerodynamic) power at rated */
  double gearbox_ratio;  /* - */
  double tilt;           /* rad, shaft tilt */
  double cone;           /* rad, precone */
  /* The files the turbine was read from with their SHA-256 (ys_turbine's
   * sources; none for the built-in turbine or a table from before they
   * were kept). Owned. */
  size_t n_sources;
  ys_source *sources;
} ys_table;

static inline size_t ys_table_pairs(const ys_table *t)
{
  return t->n_shear * t->n_veer * t->n_wind_speed;
}

static inline size_t ys_table_pair_index(const ys_table *t, size_t is, size_t iv, size_t iw)
{
  return (is * t->n_veer + iv) * t->n_wind_speed + iw;
}

static inline size_t ys_table_index(const ys_table *t, size_t is, size_t iv, size_t iw, size_t iy,
                                    size_t ig)
{
  return (ys_table_pair_index(t, is, iv, iw) * t->n_yaw + iy) * t->n_gain + ig;
}

/* Allocates an empty table shaped and labelled after the job: every cell
 * NAN with status YS_CELL_NOT_COMPUTED and filled 0, every reference NAN
 * with status YS_CELL_NOT_COMPUTED. On failure *t owns nothing.
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL (NULL or an axis empty) */
int ys_table_init(ys_table *t, const ys_job *job);
/* Frees the arrays and zeroes the struct; NULL allowed. */
void ys_table_free(ys_table *t);
/* Replaces the table's list of source files with a copy of src[0..n).
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL (NULL, more than YS_SOURCES_MAX) */
int ys_table_set_sources(ys_table *t, const ys_source *src, size_t n);
size_t ys_table_points(const ys_table *t);

/* Stores pair p as ys_sweep_pair() (yawsweep/sweep.h) made it: n_yaw * n_gain
 * cells, yaw-major, and the aligned reference; marks the cells filled.
 * @retval YS_OK, YS_ERR_RANGE (index outside the table), YS_ERR_INVAL */
int ys_table_set_pair(ys_table *t, size_t p, const ys_cell *cells /* n_yaw*n_gain */,
                      const ys_cell *ref);

/* Number of cells with filled set. */
size_t ys_table_filled_count(const ys_table *t);

/* Stores yaws yaw_begin <= iy < yaw_end of pair p as ys_sweep_yaws()
 * (yawsweep/sweep.h) made them, and the pair's reference; marks those cells
 * filled. Storing every sub-range of a pair gives the table
 * ys_table_set_pair() gives.
 * @retval YS_OK, YS_ERR_RANGE (outside the table, or an empty range),
 *         YS_ERR_INVAL */
int ys_table_set_yaws(ys_table *t, size_t p, size_t yaw_begin, size_t yaw_end,
                      const ys_cell *cells /* (yaw_end - yaw_begin) * n_gain */,
                      const ys_cell *ref);

/* Writes NetCDF-4 (dimensions shear, veer, wind_speed, yaw, gain; variables
 * power_ratio, rotor_speed_ratio, torque_ratio, thrust_ratio, status, ...;
 * attributes with conventions, turbine name, hash and dimensions, model,
 * version, time) to a temporary name beside `path` and renames it into
 * place.
 * The caller serialises NetCDF calls: HDF5 is not thread-safe as packaged.
 * @retval YS_OK, YS_ERR_IO (d names the path and NetCDF's message),
 *         YS_ERR_NOMEM, YS_ERR_INVAL */
int ys_table_write_netcdf(const ys_table *t, const char *path, ys_diag *d);

/* Reads a table written by ys_table_write_netcdf(): checks that the five
 * dimensions and every variable exist with the right dimensions (d names the
 * missing or wrong one in `field`), that the axes are finite and strictly
 * increasing, and reads the identifying attributes back. Cells whose status
 * is YS_CELL_NOT_COMPUTED come back with filled 0. A table of the layout
 * before the wind-speed axis (four dimensions, no wind_speed) is read as one
 * of one wind speed, its global attribute u_hub (which must then be a wind
 * speed in (0, 100] m/s). On failure *t owns nothing. @retval YS_OK, YS_ERR_INVAL, YS_ERR_IO
 * (cannot open or read), YS_ERR_PARSE (dimension, variable or attribute missing or misshapen),
 * YS_ERR_RANGE (axis not increasing, table too large), YS_ERR_NONFINITE, YS_ERR_NOMEM */
int ys_table_read_netcdf(const char *path, ys_table *t, ys_diag *d);

/* One row per point, in the table's order, with the header
 * shear,veer_deg,wind_speed,yaw_deg,gain (the axes' csv columns),
 * power_ratio,rotor_speed_ratio,torque_ratio,thrust_ratio,omega,power,status,
 * flags (the cell's), status_name and the model; numbers as %.17g (NaN as "nan"),
 * angles in degrees, flags as names joined by "|" ("-" for none). Written beside `path` and renamed
 * into place like the NetCDF.
 * @retval YS_OK, YS_ERR_IO, YS_ERR_NOMEM, YS_ERR_INVAL */
int ys_table_write_csv(const ys_table *t, const char *path, ys_diag *d);

#ifdef __cplusplus
}
#endif
#endif
