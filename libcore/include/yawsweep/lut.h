/* yawsweep/lut.h: lookups in a finished table for controllers: P_r, Omega_r,
 * T_r and F_r at any (shear, veer, yaw, gain, wind speed) by multilinear or monotone
 * cubic (Steffen) interpolation, with a rule for every point the grid cannot
 * answer cleanly, and a slot that swaps in a new table while other threads
 * keep reading.
 *
 * A ys_lut is made from a ys_table (read from NetCDF with
 * ys_table_read_netcdf(), or received on the bus and converted by the bus
 * library) and is immutable: any number of threads may query one at once.
 * Queries never allocate; the cubic method needs a ys_lut_work per thread.
 *
 * The rule for points the grid does not answer cleanly (every query says
 * which applied in ys_lut_result.where):
 *  - Outside an axis' range: YS_ERR_RANGE with NaN values, unless the query
 *    asks for YS_LUT_CLAMP; then the coordinate is moved to the nearest end
 *    of its axis, the values are those there, and the axis' YS_LUT_CLAMPED_*
 *    bit is set. An axis of one value has that value as its range.
 *  - A cell is "used" when its interpolation weight is not zero: a query on
 *    a grid node uses that node alone along that axis, so a node's value
 *    comes back exactly and a failed neighbour does not matter there.
 *  - A used cell that failed (status < 0) or was never computed: the values
 *    are NaN, never a mix of numbers and missing cells; YS_LUT_FAILED is set,
 *    cell_status is that cell's status, and the call returns it (or
 *    YS_ERR_NOT_FOUND for a cell not computed).
 *  - The cubic method needs the two neighbours beyond the bracketing nodes
 *    of each axis. When one of those failed but the bracketing cells did
 *    not, the result is the multilinear one and YS_LUT_LINEAR_FALLBACK is
 *    set.
 *  - A used cell with operating-envelope flags (yawsweep/flags.h): the values
 *    are returned as computed, YS_LUT_FLAGGED is set and `flags` is the OR of
 *    the used cells' flags.
 * Every axis follows these rules, the wind speed too: a table of one wind
 * speed answers at that wind speed only (or clamps to it).
 * Units: shear exponent (-), veer and yaw in rad, gain in the table's own
 * kind (relative k = K_gamma / K_0, or absolute N m/(rad/s)^2; see
 * ys_lut_info.gain_relative), wind speed in m/s. */
#ifndef YAWSWEEP_LUT_H
#define YAWSWEEP_LUT_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/status.h"
#include "yawsweep/summary.h"
#include "yawsweep/table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ys_lut ys_lut;

/* The axes of a lookup in the order ys_lut_eval() takes their coordinates
 * and ys_lut_info lists them: the four of the tables before the wind-speed
 * axis, then the wind speed (the table itself stores them in
 * yawsweep/axes.h's order). */
enum {
  YS_LUT_AXIS_SHEAR = 0,
  YS_LUT_AXIS_VEER = 1,
  YS_LUT_AXIS_YAW = 2,
  YS_LUT_AXIS_GAIN = 3,
  YS_LUT_AXIS_WIND_SPEED = 4,
  YS_LUT_N_AXES = 5
};

typedef enum ys_lut_method {
  YS_LUT_LINEAR = 0, /* multilinear over the 2^5 bracketing cells */
  YS_LUT_CUBIC = 1   /* tensor product of Steffen's monotone cubic (GSL
                        gsl_interp_steffen) per axis, on up to 4 nodes per
                        axis; linear along an axis of two nodes */
} ys_lut_method;

/* Query options. */
enum {
  YS_LUT_CLAMP = 1 /* clamp coordinates outside the grid instead of failing */
};

/* ys_lut_result.where bits. 0 means inside the grid, every used cell solved
 * and unflagged. */
enum {
  YS_LUT_CLAMPED_SHEAR = 1u << 0,
  YS_LUT_CLAMPED_VEER = 1u << 1,
  YS_LUT_CLAMPED_YAW = 1u << 2,
  YS_LUT_CLAMPED_GAIN = 1u << 3,
  YS_LUT_CLAMPED_WIND_SPEED = 1u << 8, /* after the bits below, which keep their values */
  YS_LUT_CLAMPED = 0x10fu,
  YS_LUT_OUTSIDE = 1u << 4,         /* outside the grid without YS_LUT_CLAMP: values NaN */
  YS_LUT_FLAGGED = 1u << 5,         /* a used cell has envelope flags (see flags) */
  YS_LUT_FAILED = 1u << 6,          /* a used cell failed or was not computed: values NaN */
  YS_LUT_LINEAR_FALLBACK = 1u << 7, /* cubic asked, answered multilinear (see above) */
};

typedef struct ys_lut_result {
  double power_ratio;       /* P_r */
  double rotor_speed_ratio; /* Omega_r */
  double torque_ratio;      /* T_r */
  double thrust_ratio;      /* F_r */
  unsigned where;           /* YS_LUT_* bits */
  uint32_t flags;           /* OR of the used cells' YS_FLAG_* */
  int32_t cell_status;      /* status of a failed used cell, else 0 */
} ys_lut_result;

/* What a lookup table holds, for logs and for checking that it is the
 * table a controller expects. Strings are copies of the table's. */
typedef struct ys_lut_info {
  char job_name[128];
  char turbine_name[128];
  uint64_t job_hash, turbine_hash;
  char model_name[32], induction[64], created[32];
  int gain_relative;
  double k0; /* N m/(rad/s)^2, low-speed shaft */
  /* The axes in YS_LUT_AXIS_* order: shear, veer, yaw, gain, wind speed. */
  size_t n[YS_LUT_N_AXES];
  double lo[YS_LUT_N_AXES], hi[YS_LUT_N_AXES]; /* axis ranges, SI/rad (wind speed m/s) */
  /* The turbine that made the table (ys_table's; NaN where unknown). */
  double rotor_diameter, hub_height; /* m */
  double rated_power;                /* W, rotor power at rated */
  double gearbox_ratio;              /* - */
  double tilt, cone;                 /* rad */
  /* The files the turbine was read from, with their SHA-256, in the order
   * read (none for the built-in turbine or an older table). The array
   * belongs to the lookup table and lives as long as it. */
  size_t n_sources;
  const ys_source *sources;
  size_t n_failed;     /* cells that failed or were not computed */
  size_t n_flagged;    /* solved cells with envelope flags */
  uint64_t generation; /* set by ys_lut_slot_publish (0 before) */
} ys_lut_info;

/* Builds a lookup table from a table (copies what it needs; `t` may be freed
 * afterwards). Checks that every axis is finite and strictly increasing.
 * @retval YS_OK, YS_ERR_INVAL (NULL, empty table), YS_ERR_RANGE (an axis not
 *         increasing; d names it), YS_ERR_NONFINITE, YS_ERR_NOMEM */
int ys_lut_from_table(const ys_table *t, ys_lut **out, ys_diag *d);

/* ys_table_read_netcdf() then ys_lut_from_table(), and the summaries
 * (ys_summary_read_netcdf()) when the file has them. NetCDF is not
 * thread-safe: serialise this with other NetCDF calls.
 * @retval as ys_table_read_netcdf(), ys_lut_from_table() and
 *         ys_summary_read_netcdf() (except YS_ERR_NOT_FOUND: no summaries is
 *         no error) */
int ys_lut_open_netcdf(const char *path, ys_lut **out, ys_diag *d);

/* Building a lookup table from pieces, for a receiver that gets a table in
 * chunks (the bus library reassembles yawsweep/TableChunk samples straight
 * into the lookup table, with no full ys_table in between):
 *  1. ys_lut_build_create(n_points): the cells, every one "not computed";
 *  2. ys_lut_build_cells() for each piece, in any order (cells are
 *     ys_table_index(), as in a table; a
 *     solved cell with a non-finite ratio is kept as failed);
 *  3. ys_lut_build_finish() with the axes and metadata, which checks the
 *     axes as ys_lut_from_table() does and makes the table usable.
 * Until then ys_lut_eval() refuses it (YS_ERR_INVAL); afterwards it is
 * immutable like any other. Destroy with ys_lut_destroy() at any step.
 * @retval YS_OK, YS_ERR_INVAL (no points, a range outside the table, NULL
 *         arrays, already finished), YS_ERR_NOMEM; finish also
 *         YS_ERR_MISMATCH (the axes make another number of points; d says so),
 *         YS_ERR_RANGE, YS_ERR_NONFINITE (an axis; d names it) */
int ys_lut_build_create(size_t n_points, ys_lut **out);
int ys_lut_build_cells(ys_lut *lut, size_t first, size_t n, const double *power_ratio,
                       const double *rotor_speed_ratio, const double *torque_ratio,
                       const double *thrust_ratio, const int32_t *status, const uint32_t *flags);
int ys_lut_build_finish(ys_lut *lut, const ys_table *meta /* axes and metadata; cells unused */,
                        ys_diag *d);

/* The summaries that travel with a table (yawsweep/summary.h): a deep copy
 * of `s` becomes the lookup table's (NULL drops them). Call it before the
 * table is shared (ys_lut_slot_publish): a ys_lut is immutable afterwards.
 * @retval YS_OK, YS_ERR_INVAL (NULL lut or not finished), YS_ERR_MISMATCH
 *         (the summaries' shear, veer, wind-speed or yaw axis is not the table's; d names
 *         it), YS_ERR_NOMEM */
int ys_lut_set_summary(ys_lut *lut, const ys_summary *s, ys_diag *d);

/* The table's summaries, NULL when it has none. */
const ys_summary *ys_lut_get_summary(const ys_lut *lut);

/* The summaries at (shear, veer [rad], yaw [rad], wind speed [m/s]) as
 * ys_summary_at() gives them. Allocation-free.
 * @retval YS_OK, YS_ERR_NOT_FOUND (the table has no summaries: every value
 *         NaN), YS_ERR_INVAL */
int ys_lut_summary_at(const ys_lut *lut, double shear, double veer, double yaw, double wind_speed,
                      ys_summary_point *out);

void ys_lut_destroy(ys_lut *lut);

const ys_lut_info *ys_lut_get_info(const ys_lut *lut);

/* Scratch of the cubic method (one per thread): GSL Steffen interpolators on
 * 3 and 4 nodes and the stencil's values. @retval YS_OK, YS_ERR_NOMEM */
typedef struct ys_lut_work ys_lut_work;
int ys_lut_work_create(ys_lut_work **out);
void ys_lut_work_destroy(ys_lut_work *w);

/* The ratios at (shear, veer [rad], yaw [rad], gain [table units], wind
 * speed [m/s]) by
 * `method`, with `options` YS_LUT_* (0 or YS_LUT_CLAMP). `w` may be NULL for
 * YS_LUT_LINEAR and must be given for YS_LUT_CUBIC. Never allocates; safe to
 * call from many threads on one lut (each with its own w).
 * @retval YS_OK               values finite (where may still say clamped or flagged)
 * @retval YS_ERR_INVAL        NULL lut/out, cubic without w, unknown method
 * @retval YS_ERR_NONFINITE    a coordinate is NaN or infinite
 * @retval YS_ERR_RANGE        outside the grid without YS_LUT_CLAMP
 * @retval YS_ERR_NOT_FOUND    a used cell was never computed
 * @retval <0                  a used cell's own failure status (e.g. YS_ERR_NO_ROOT) */
int ys_lut_eval(const ys_lut *lut, ys_lut_method method, int options, double shear, double veer,
                double yaw, double gain, double wind_speed, ys_lut_work *w /* NULL for linear */,
                ys_lut_result *out);

/* "inside", or the where bits as words: "clamped:yaw+gain+wind_speed,flagged". Returns
 * buf (always NUL-terminated). */
const char *ys_lut_where_describe(unsigned where, char *buf, size_t n);

/* ---- swapping tables under readers -------------------------------------
 *
 * A slot holds the current lookup table. Readers acquire it, query, and
 * release it; a publisher swaps in a new one at any time. Readers never
 * block and never see a half-built table: the table they acquired stays
 * valid until they release it, and the one after the swap is complete
 * before it becomes visible (C11 sequentially consistent atomics). The
 * publisher waits until the readers of the old table have released it, then
 * destroys it (a grace period, as in RCU). Two tables at most are alive. */
typedef struct ys_lut_slot ys_lut_slot;

/* @retval YS_OK, YS_ERR_NOMEM */
int ys_lut_slot_create(ys_lut_slot **out);
/* Destroys the slot and its table; no reader may hold it. NULL allowed. */
void ys_lut_slot_destroy(ys_lut_slot *slot);

/* Makes `lut` the current table (the slot takes ownership; NULL empties the
 * slot), numbers it with the next generation (1, 2, ...) and destroys the
 * previous one once no reader holds it. Publishers are serialised with each
 * other. Returns the new generation (0 for NULL). */
uint64_t ys_lut_slot_publish(ys_lut_slot *slot, ys_lut *lut);

/* The current table (NULL when empty) and a token for the release; hold it
 * for as short a time as a control step needs. Lock-free. */
const ys_lut *ys_lut_slot_acquire(ys_lut_slot *slot, unsigned *token /* out */);
void ys_lut_slot_release(ys_lut_slot *slot, unsigned token);

#ifdef __cplusplus
}
#endif
#endif
