/* lut.c: lookups in a finished table (yawsweep/lut.h): locating a point on
 * each axis, multilinear and tensor-product Steffen interpolation with the
 * failed/flagged-cell rule. The slot that swaps tables under readers is
 * lut_slot.c. */
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include "yawsweep/lut.h"
#include "yawsweep/summary.h"
#include "ys__axis.h"
#include "ys__gsl.h"
#include "ys__lut.h"

/* The values a lookup interpolates: a cell's ratios (check RATIO in
 * YS_CELL_MAP), in the map's order (P_r, Omega_r, T_r, F_r), each at its
 * offset in ys_cell and in ys_lut_result, which names them alike. */
#define LUT_IF_RATIO(x) x,
#define LUT_IF_POSITIVE(x)
#define LUT_IF_POSITIVE_ALIGNED(x)
#define LUT_IF_FINITE(x)
#define LUT_IF_NONE(x)
#define LUT_CELL_OFF(name, kind, ref, csv, check, units, ln, aln)                                  \
  LUT_IF_##check(offsetof(ys_cell, name))
#define LUT_RESULT_OFF(name, kind, ref, csv, check, units, ln, aln)                                \
  LUT_IF_##check(offsetof(ys_lut_result, name))
static const size_t RATIO_CELL[] = {YS_CELL_MAP(LUT_CELL_OFF)};
static const size_t RATIO_RESULT[] = {YS_CELL_MAP(LUT_RESULT_OFF)};
#define N_RATIOS (sizeof(RATIO_CELL) / sizeof(RATIO_CELL[0]))

static double cell_ratio(const ys_cell *c, size_t q)
{
  return *(const double *)((const char *)c + RATIO_CELL[q]);
}

static double *result_ratio(ys_lut_result *out, size_t q)
{
  return (double *)((char *)out + RATIO_RESULT[q]);
}

/* One grid point as a lookup needs it: the ratios side by side, so that
 * one cell is one read (40 bytes for four). */
typedef struct lut_cell {
  double v[N_RATIOS];
  int32_t status;
  uint32_t flags;
} lut_cell;

/* The axes in the table's order (YS_AXIS_MAP), A of them; a query's
 * coordinates come in the API's order (YS_LUT_AXIS_*), API_AXIS maps one to
 * the other. */
#define A YS_N_AXES
static const int API_AXIS[YS_LUT_N_AXES] = {YS_AXIS_ID_shear, YS_AXIS_ID_veer, YS_AXIS_ID_yaw,
                                            YS_AXIS_ID_gain, YS_AXIS_ID_wind_speed};

struct ys_lut {
  ys_lut_info info;
  size_t n[A], stride[A];
  double *axis[A];
  double inv_h[A];       /* 1 / spacing of a uniform axis, 0 otherwise */
  unsigned clamp_bit[A]; /* YS_LUT_CLAMPED_* of each axis */
  lut_cell *cells;
  size_t n_cells; /* cells allocated: the product of n[] once finished */
  int finished;   /* ys_lut_build_finish() accepted it */
  ys_summary summary;
  int have_summary;
};

/* A uniform axis is located by one division; "uniform" means every node
 * within 1e-9 spacings of x0 + i h, which a FROM:TO:STEP axis always is. */
#define UNIFORM_TOL 1e-9

static const char *const AXIS_NAMES[A] = {
#define AXIS_NAME(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm) #name,
    YS_AXIS_MAP(AXIS_NAME)
#undef AXIS_NAME
};

void ys_lut_destroy(ys_lut *lut)
{
  if (lut == NULL)
    return;
  for (int a = 0; a < A; a++)
    free(lut->axis[a]);
  free(lut->cells);
  free((void *)lut->info.sources);
  if (lut->have_summary)
    ys_summary_free(&lut->summary);
  free(lut);
}

int ys_lut_build_create(size_t n_points, ys_lut **out)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  *out = NULL;
  if (n_points == 0 || n_points > SIZE_MAX / sizeof(lut_cell))
    return YS_ERR_INVAL;
  ys_lut *l = calloc(1, sizeof(*l));
  if (l == NULL)
    return YS_ERR_NOMEM;
  l->cells = malloc(n_points * sizeof(lut_cell));
  if (l->cells == NULL) {
    free(l);
    return YS_ERR_NOMEM;
  }
  /* Cells nobody sets stay "not computed": a lookup never reads garbage. */
  for (size_t i = 0; i < n_points; i++) {
    lut_cell *o = &l->cells[i];
    for (size_t q = 0; q < N_RATIOS; q++)
      o->v[q] = NAN;
    o->status = YS_CELL_NOT_COMPUTED;
    o->flags = 0;
  }
  l->n_cells = n_points;
  *out = l;
  return YS_OK;
}

/* One cell as a lookup keeps it. A cell that claims success with a
 * non-finite ratio is treated as failed: NaN must never enter a sum. */
static void put_cell(lut_cell *o, const double *v, int32_t status, uint32_t flags)
{
  int finite = 1;
  for (size_t q = 0; q < N_RATIOS; q++) {
    o->v[q] = v[q];
    finite = finite && isfinite(v[q]);
  }
  o->status = status;
  if (o->status == YS_OK && !finite)
    o->status = YS_ERR_NONFINITE;
  o->flags = o->status == YS_OK ? flags : 0;
}

int ys_lut_build_cells(ys_lut *lut, size_t first, size_t n, const double *power_ratio,
                       const double *rotor_speed_ratio, const double *torque_ratio,
                       const double *thrust_ratio, const int32_t *status, const uint32_t *flags)
{
  if (lut == NULL || lut->finished || first > lut->n_cells || n > lut->n_cells - first ||
      (n > 0 && (power_ratio == NULL || rotor_speed_ratio == NULL || torque_ratio == NULL ||
                 thrust_ratio == NULL || status == NULL || flags == NULL)))
    return YS_ERR_INVAL;
  /* the API's arrays, one per ratio in YS_CELL_MAP's order */
  _Static_assert(N_RATIOS == 4, "ys_lut_build_cells takes one array per ratio");
  const double *src[N_RATIOS] = {power_ratio, rotor_speed_ratio, torque_ratio, thrust_ratio};
  for (size_t k = 0; k < n; k++) {
    double v[N_RATIOS];
    for (size_t q = 0; q < N_RATIOS; q++)
      v[q] = src[q][k];
    put_cell(&lut->cells[first + k], v, status[k], flags[k]);
  }
  return YS_OK;
}

int ys_lut_build_finish(ys_lut *l, const ys_table *meta, ys_diag *d)
{
  if (l == NULL || meta == NULL || l->finished)
    return YS_ERR_INVAL;
  const double *src[A];
  size_t n[A], np = 1;
  for (int a = 0; a < A; a++) {
    src[a] = ys__table_axis(meta, a, &n[a]);
    if (src[a] == NULL || n[a] == 0)
      return ys_diag_set(d, YS_ERR_INVAL, "<table>", 0, AXIS_NAMES[a], "axis '%s' is empty",
                         AXIS_NAMES[a]);
    np = np <= SIZE_MAX / n[a] ? np * n[a] : SIZE_MAX;
  }
  if (np != l->n_cells)
    return ys_diag_set(d, YS_ERR_MISMATCH, "<table>", 0, "points",
                       "the axes make %zu points, the lookup table holds %zu", np, l->n_cells);
  for (int a = 0; a < A; a++) {
    free(l->axis[a]);
    l->axis[a] = NULL;
  }
  for (int a = 0; a < A; a++) {
    l->n[a] = n[a];
    l->axis[a] = malloc(n[a] * sizeof(double));
    if (l->axis[a] == NULL)
      return YS_ERR_NOMEM;
    memcpy(l->axis[a], src[a], n[a] * sizeof(double));
    char why[160];
    const int rc = ys__axis_check(AXIS_NAMES[a], n[a], src[a], why, sizeof(why));
    if (rc != YS_OK)
      return ys_diag_set(d, rc, "<table>", 0, AXIS_NAMES[a], "%s", why);
    l->inv_h[a] = 0.0;
    if (n[a] >= 2) {
      const double h = (src[a][n[a] - 1] - src[a][0]) / (double)(n[a] - 1);
      int uniform = 1;
      for (size_t j = 0; j < n[a] && uniform; j++)
        uniform = fabs(src[a][j] - (src[a][0] + (double)j * h)) <= UNIFORM_TOL * h;
      l->inv_h[a] = uniform ? 1.0 / h : 0.0;
    }
  }
  for (int q = 0; q < YS_LUT_N_AXES; q++) {
    const int a = API_AXIS[q];
    l->clamp_bit[a] = q == YS_LUT_AXIS_WIND_SPEED ? YS_LUT_CLAMPED_WIND_SPEED : 1u << q;
    l->info.n[q] = n[a];
    l->info.lo[q] = src[a][0];
    l->info.hi[q] = src[a][n[a] - 1];
  }
  l->stride[A - 1] = 1;
  for (int a = A - 2; a >= 0; a--)
    l->stride[a] = l->stride[a + 1] * n[a + 1];
  ys_lut_info *in = &l->info;
  in->n_failed = in->n_flagged = 0;
  for (size_t i = 0; i < np; i++) {
    in->n_failed += l->cells[i].status != YS_OK;
    in->n_flagged += l->cells[i].flags != 0;
  }
  snprintf(in->job_name, sizeof(in->job_name), "%s", meta->job_name);
  snprintf(in->turbine_name, sizeof(in->turbine_name), "%s", meta->turbine_name);
  snprintf(in->model_name, sizeof(in->model_name), "%s", meta->model_name);
  snprintf(in->induction, sizeof(in->induction), "%s", meta->induction);
  snprintf(in->created, sizeof(in->created), "%s", meta->created);
  in->job_hash = meta->job_hash;
  in->turbine_hash = meta->turbine_hash;
  in->gain_relative = meta->gain_relative;
  in->k0 = meta->k0;
  in->rotor_diameter = meta->rotor_diameter;
  in->hub_height = meta->hub_height;
  in->rated_power = meta->rated_power;
  in->gearbox_ratio = meta->gearbox_ratio;
  in->tilt = meta->tilt;
  in->cone = meta->cone;
  if (meta->n_sources > 0) {
    if (meta->n_sources > YS_SOURCES_MAX || meta->sources == NULL)
      return ys_diag_set(d, YS_ERR_INVAL, "<table>", 0, "turbine_sources",
                         "%zu source files (at most %d, and a list to go with them)",
                         meta->n_sources, YS_SOURCES_MAX);
    ys_source *v = malloc(meta->n_sources * sizeof(*v));
    if (v == NULL)
      return YS_ERR_NOMEM;
    memcpy(v, meta->sources, meta->n_sources * sizeof(*v));
    in->sources = v;
    in->n_sources = meta->n_sources;
  }
  l->finished = 1;
  return YS_OK;
}

int ys_lut_from_table(const ys_table *t, ys_lut **out, ys_diag *d)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  *out = NULL;
  if (t == NULL || t->cells == NULL || ys_table_points(t) == 0)
    return ys_diag_set(d, YS_ERR_INVAL, "<table>", 0, "", "the table is empty");
  ys_lut *l = NULL;
  const size_t np = ys_table_points(t);
  int rc = ys_lut_build_create(np, &l);
  if (rc != YS_OK)
    return rc;
  for (size_t i = 0; i < np; i++) {
    const ys_cell *c = &t->cells[i];
    const int32_t status = (t->filled != NULL && !t->filled[i]) ? YS_CELL_NOT_COMPUTED : c->status;
    double v[N_RATIOS];
    for (size_t q = 0; q < N_RATIOS; q++)
      v[q] = cell_ratio(c, q);
    put_cell(&l->cells[i], v, status, c->flags);
  }
  if ((rc = ys_lut_build_finish(l, t, d)) != YS_OK) {
    ys_lut_destroy(l);
    return rc;
  }
  *out = l;
  return YS_OK;
}

int ys_lut_set_summary(ys_lut *lut, const ys_summary *s, ys_diag *d)
{
  if (lut == NULL || !lut->finished)
    return YS_ERR_INVAL;
  ys_summary copy;
  int rc = YS_OK;
  if (s != NULL) {
    /* The summaries' axes are the table's but the gain. */
    static const int axes[4] = {YS_AXIS_ID_shear, YS_AXIS_ID_veer, YS_AXIS_ID_wind_speed,
                                YS_AXIS_ID_yaw};
    const size_t m[4] = {s->n_shear, s->n_veer, s->n_wind_speed, s->n_yaw};
    const double *const b[4] = {s->shear, s->veer, s->wind_speed, s->yaw};
    for (int k = 0; k < 4; k++) {
      const int a = axes[k];
      if (lut->n[a] != m[k] || memcmp(lut->axis[a], b[k], m[k] * sizeof(double)) != 0)
        return ys_diag_set(d, YS_ERR_MISMATCH, "<table>", 0, AXIS_NAMES[a],
                           "the summaries' %s axis is not the table's", AXIS_NAMES[a]);
    }
    if ((rc = ys_summary_copy(&copy, s)) != YS_OK)
      return rc;
  }
  if (lut->have_summary)
    ys_summary_free(&lut->summary);
  lut->have_summary = s != NULL;
  if (s != NULL)
    lut->summary = copy;
  return YS_OK;
}

const ys_summary *ys_lut_get_summary(const ys_lut *lut)
{
  return lut != NULL && lut->have_summary ? &lut->summary : NULL;
}

int ys_lut_summary_at(const ys_lut *lut, double shear, double veer, double yaw, double wind_speed,
                      ys_summary_point *out)
{
  if (lut == NULL || out == NULL)
    return YS_ERR_INVAL;
  if (!lut->have_summary) {
    out->pp_neg = out->pp_pos = out->pp_all = out->yaw_max = out->power_ratio_max = NAN;
    out->asymmetry = out->gain_opt = out->power_gain_opt = NAN;
    return YS_ERR_NOT_FOUND;
  }
  ys_summary_at(&lut->summary, shear, veer, yaw, wind_speed, out);
  return YS_OK;
}

const ys_lut_info *ys_lut_get_info(const ys_lut *lut)
{
  return lut ? &lut->info : NULL;
}

/* ---- locating a coordinate ---------------------------------------------- */

/* Node i and fraction t in [0, 1) of x on axis a: x = axis[i] + t (axis[i+1]
 * - axis[i]). t == 0 means the node alone (also at the last node). Outside
 * the axis: clamps and sets *clamped, or returns 0 when not allowed. */
static int locate(const ys_lut *l, int a, double x, int clamp, size_t *i_out, double *t_out,
                  unsigned *where)
{
  const double *ax = l->axis[a];
  const size_t n = l->n[a];
  if (x < ax[0] || x > ax[n - 1]) {
    if (!clamp)
      return 0;
    *where |= l->clamp_bit[a];
    x = x < ax[0] ? ax[0] : ax[n - 1];
  }
  if (n == 1) {
    *i_out = 0;
    *t_out = 0.0;
    return 1;
  }
  size_t i;
  if (l->inv_h[a] > 0.0) {
    const double u = (x - ax[0]) * l->inv_h[a];
    i = u <= 0.0 ? 0 : (size_t)u;
    if (i > n - 2)
      i = n - 2;
    /* The division may land one node off near a node; the nodes decide. */
    while (i > 0 && x < ax[i])
      i--;
    while (i < n - 2 && x >= ax[i + 1])
      i++;
  } else {
    i = gsl_interp_bsearch(ax, x, 0, n - 1); /* ax[i] <= x < ax[i + 1], x finite */
  }
  double t = (x - ax[i]) / (ax[i + 1] - ax[i]);
  if (t >= 1.0) { /* x on the upper node (the last one) */
    i++;
    t = 0.0;
  }
  *i_out = i;
  *t_out = t < 0.0 ? 0.0 : t;
  return 1;
}

static void result_nan(ys_lut_result *out)
{
  for (size_t q = 0; q < N_RATIOS; q++)
    *result_ratio(out, q) = NAN;
}

/* Status a failed used cell makes the call return. */
static int failed_rc(int32_t status)
{
  return status == YS_CELL_NOT_COMPUTED || status >= 0 ? YS_ERR_NOT_FOUND : status;
}

/* ---- multilinear ----------------------------------------------------------- */

#if defined(__GNUC__)
#define YS_PREFETCH(p) __builtin_prefetch(p)
#else
#define YS_PREFETCH(p) ((void)(p))
#endif

static int eval_linear(const ys_lut *l, const size_t *i, const double *t, ys_lut_result *out)
{
  size_t off[A][2];
  double wt[A][2];
  int m[A];
  for (int a = 0; a < A; a++) {
    off[a][0] = i[a] * l->stride[a];
    wt[a][0] = 1.0 - t[a];
    m[a] = t[a] > 0.0 ? 2 : 1;
    off[a][1] = off[a][0] + l->stride[a];
    wt[a][1] = t[a];
  }
  _Static_assert(A == 5, "eval_linear's loops are the five axes of YS_AXIS_MAP");
  /* Every corner's cache line requested before the first is used: in a
   * large table each is a miss, and they overlap instead of queueing. */
  for (int b0 = 0; b0 < m[0]; b0++)
    for (int b1 = 0; b1 < m[1]; b1++)
      for (int b2 = 0; b2 < m[2]; b2++)
        for (int b3 = 0; b3 < m[3]; b3++) {
          const lut_cell *c =
              &l->cells[off[0][b0] + off[1][b1] + off[2][b2] + off[3][b3] + off[4][0]];
          YS_PREFETCH(c);
          YS_PREFETCH(c + m[4] - 1);
        }
  /* The weights multiplied axis by axis in the table's order: along an
   * axis on a node the weight is exactly 1, so a table of one wind speed
   * gives the bits of the same table without the axis. */
  double v[N_RATIOS] = {0.0};
  uint32_t flags = 0;
  int32_t bad = 0;
  for (int b0 = 0; b0 < m[0]; b0++)
    for (int b1 = 0; b1 < m[1]; b1++) {
      const double w01 = wt[0][b0] * wt[1][b1];
      const size_t o01 = off[0][b0] + off[1][b1];
      for (int b2 = 0; b2 < m[2]; b2++) {
        const double w012 = w01 * wt[2][b2];
        const size_t o012 = o01 + off[2][b2];
        for (int b3 = 0; b3 < m[3]; b3++) {
          const double w0123 = w012 * wt[3][b3];
          const size_t o0123 = o012 + off[3][b3];
          for (int b4 = 0; b4 < m[4]; b4++) {
            const lut_cell *c = &l->cells[o0123 + off[4][b4]];
            const double w = w0123 * wt[4][b4];
            if (c->status != YS_OK) {
              bad = c->status;
              continue;
            }
            flags |= c->flags;
            for (size_t q = 0; q < N_RATIOS; q++)
              v[q] += w * c->v[q];
          }
        }
      }
    }
  out->flags = flags;
  if (flags)
    out->where |= YS_LUT_FLAGGED;
  if (bad != 0) {
    out->where |= YS_LUT_FAILED;
    out->cell_status = bad;
    result_nan(out);
    return failed_rc(bad);
  }
  for (size_t q = 0; q < N_RATIOS; q++)
    *result_ratio(out, q) = v[q];
  return YS_OK;
}

/* ---- monotone cubic (Steffen) ------------------------------------------------- */

#define STENCIL_MAX 1024 /* 4 nodes per axis, 4^A */

struct ys_lut_work {
  gsl_interp *steffen[2]; /* on 3 and 4 nodes */
  double buf[2][STENCIL_MAX];
};

int ys_lut_work_create(ys_lut_work **out)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  /* GSL's default handler aborts on an error (gsl_interp_alloc reports a
   * failed allocation through it): off, as every GSL user in libcore does. */
  ys__gsl_handler_off();
  ys_lut_work *w = calloc(1, sizeof(*w));
  if (w == NULL)
    return YS_ERR_NOMEM;
  w->steffen[0] = gsl_interp_alloc(gsl_interp_steffen, 3);
  w->steffen[1] = gsl_interp_alloc(gsl_interp_steffen, 4);
  if (w->steffen[0] == NULL || w->steffen[1] == NULL) {
    ys_lut_work_destroy(w);
    return YS_ERR_NOMEM;
  }
  *out = w;
  return YS_OK;
}

void ys_lut_work_destroy(ys_lut_work *w)
{
  if (w == NULL)
    return;
  for (int k = 0; k < 2; k++)
    if (w->steffen[k] != NULL)
      gsl_interp_free(w->steffen[k]);
  free(w);
}

/* One value at x from m nodes xs[0..m): the node itself, linear between
 * two, Steffen's monotone cubic (GSL) on three or four. x lies in
 * [xs[0], xs[m-1]] by construction, and the nodes increase strictly (checked
 * when the lut was made), so GSL has nothing to complain about; its _e
 * variant is used all the same so that no error handler is ever called. */
static double interp1(ys_lut_work *w, int m, const double *xs, const double *ys, double x)
{
  if (m == 1)
    return ys[0];
  if (m == 2) {
    const double t = (x - xs[0]) / (xs[1] - xs[0]);
    return (1.0 - t) * ys[0] + t * ys[1];
  }
  gsl_interp *ip = w->steffen[m - 3];
  double y = NAN;
  if (gsl_interp_init(ip, xs, ys, (size_t)m) != GSL_SUCCESS ||
      gsl_interp_eval_e(ip, xs, ys, x, NULL, &y) != GSL_SUCCESS)
    return NAN;
  return y;
}

/* The cell at j0 + k (stencil offsets k) of the stencil starting at j0. */
static const lut_cell *stencil_cell(const ys_lut *l, const size_t *j0, const int *k)
{
  size_t o = 0;
  for (int a = 0; a < A; a++)
    o += (j0[a] + (size_t)k[a]) * l->stride[a];
  return &l->cells[o];
}

/* The next offsets k in the stencil of m[] nodes per axis, the last axis
 * fastest; 0 after the last. */
static int stencil_next(const int *m, int *k)
{
  for (int a = A - 1; a >= 0; a--) {
    if (++k[a] < m[a])
      return 1;
    k[a] = 0;
  }
  return 0;
}

static int eval_cubic(const ys_lut *l, const size_t *i, const double *t, const double *x,
                      ys_lut_work *w, ys_lut_result *out)
{
  size_t j0[A];
  int m[A];
  for (int a = 0; a < A; a++) {
    if (t[a] == 0.0) {
      j0[a] = i[a];
      m[a] = 1;
      continue;
    }
    const size_t lo = i[a] > 0 ? i[a] - 1 : i[a];
    const size_t hi = i[a] + 2 < l->n[a] ? i[a] + 2 : i[a] + 1;
    j0[a] = lo;
    m[a] = (int)(hi - lo + 1);
  }
  /* Every cell of the stencil must have solved; otherwise the multilinear
   * answer on the bracketing cells, if those are clean. */
  uint32_t flags = 0;
  int k[A] = {0};
  do {
    const lut_cell *c = stencil_cell(l, j0, k);
    if (c->status != YS_OK) {
      const int rc = eval_linear(l, i, t, out);
      if (rc == YS_OK)
        out->where |= YS_LUT_LINEAR_FALLBACK;
      return rc;
    }
    flags |= c->flags;
  } while (stencil_next(m, k));
  out->flags = flags;
  if (flags)
    out->where |= YS_LUT_FLAGGED;
  for (size_t q = 0; q < N_RATIOS; q++) {
    /* Gather, then reduce one axis at a time, the last (contiguous) first. */
    double *b = w->buf[0], *nb = w->buf[1];
    size_t n = 0;
    memset(k, 0, sizeof(k));
    do
      b[n++] = stencil_cell(l, j0, k)->v[q];
    while (stencil_next(m, k));
    for (int a = A - 1; a >= 0; a--) {
      const size_t rows = n / (size_t)m[a];
      for (size_t r = 0; r < rows; r++)
        nb[r] = interp1(w, m[a], l->axis[a] + j0[a], b + r * (size_t)m[a], x[a]);
      n = rows;
      double *tmp = b;
      b = nb;
      nb = tmp;
    }
    if (!isfinite(b[0])) {
      out->where |= YS_LUT_FAILED;
      out->cell_status = YS_ERR_NONFINITE;
      result_nan(out);
      return YS_ERR_NONFINITE;
    }
    *result_ratio(out, q) = b[0];
  }
  return YS_OK;
}

int ys_lut_eval(const ys_lut *lut, ys_lut_method method, int options, double shear, double veer,
                double yaw, double gain, double wind_speed, ys_lut_work *w, ys_lut_result *out)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  memset(out, 0, sizeof(*out));
  result_nan(out);
  if (lut == NULL || !lut->finished || (method != YS_LUT_LINEAR && method != YS_LUT_CUBIC) ||
      (method == YS_LUT_CUBIC && w == NULL))
    return YS_ERR_INVAL;
  /* The coordinates checked in the API's order (the first that is not
   * finite or outside decides), placed in the table's. */
  const double q[YS_LUT_N_AXES] = {shear, veer, yaw, gain, wind_speed};
  double x[A];
  size_t i[A];
  double t[A];
  for (int k = 0; k < YS_LUT_N_AXES; k++) {
    const int a = API_AXIS[k];
    x[a] = q[k];
    if (!isfinite(x[a]))
      return YS_ERR_NONFINITE;
    if (!locate(lut, a, x[a], options & YS_LUT_CLAMP, &i[a], &t[a], &out->where)) {
      out->where |= YS_LUT_OUTSIDE;
      return YS_ERR_RANGE;
    }
    if (x[a] < lut->info.lo[k])
      x[a] = lut->info.lo[k];
    else if (x[a] > lut->info.hi[k])
      x[a] = lut->info.hi[k];
  }
  return method == YS_LUT_LINEAR ? eval_linear(lut, i, t, out) : eval_cubic(lut, i, t, x, w, out);
}

const char *ys_lut_where_describe(unsigned where, char *buf, size_t n)
{
  if (n == 0)
    return buf;
  buf[0] = '\0';
  if (where == 0) {
    snprintf(buf, n, "inside");
    return buf;
  }
  size_t k = 0;
#define APPEND(...)                                                                                \
  do {                                                                                             \
    if (k < n)                                                                                     \
      k += (size_t)snprintf(buf + k, n - k, __VA_ARGS__);                                          \
  } while (0)
  if (where & YS_LUT_CLAMPED) {
    APPEND("clamped:");
    int first = 1;
    for (int q = 0; q < YS_LUT_N_AXES; q++) {
      const unsigned bit = q == YS_LUT_AXIS_WIND_SPEED ? YS_LUT_CLAMPED_WIND_SPEED : 1u << q;
      if (where & bit) {
        APPEND("%s%s", first ? "" : "+", AXIS_NAMES[API_AXIS[q]]);
        first = 0;
      }
    }
  }
  static const struct {
    unsigned bit;
    const char *word;
  } words[] = {{YS_LUT_OUTSIDE, "outside"},
               {YS_LUT_FAILED, "failed"},
               {YS_LUT_LINEAR_FALLBACK, "linear_fallback"},
               {YS_LUT_FLAGGED, "flagged"}};
  for (size_t j = 0; j < sizeof(words) / sizeof(words[0]); j++)
    if (where & words[j].bit)
      APPEND("%s%s", k ? "," : "", words[j].word);
#undef APPEND
  return buf;
}

void ys__lut_set_generation(ys_lut *lut, uint64_t generation)
{
  lut->info.generation = generation;
}
