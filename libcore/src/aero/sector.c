/* sector.c: the sector BEM. Momentum is solved at every blade element and
 * every azimuth for the inflow that element sees, at every rotor speed, yaw
 * and profile, nothing held over, with the momentum closure of the
 * element's own skew (ys__kmom.h); AeroDyn's Pitt-Peters redistribution is
 * an option on top. The equations, their
 * sources and the conventions are written out in docs/model.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ys__bem.h"
#include "ys__kresid.h"

struct ys_sector_work {
  ys__bem_scratch bem;
  size_t n;             /* n_radial * n_azimuth */
  double *a, *ap, *phi; /* the last evaluation's solution per element */
  double *drho;         /* and the slope each element's solve started from */
  size_t n_eval;        /* residual evaluations since creation */
  size_t n_solved;      /* element solves since creation */
  size_t n_bracketed;   /* of which by bracketing, outside the kernels */
  /* one ring's scratch, n_azimuth each */
  double *vx, *vy, *t, *x;
  int32_t *todo, *iters;
  ys__kring_state *state;
  /* n_radial * BOUNDS_WAYS: what each ring's root tables have built for
   * it, one slot per table by its id (a region-3 solve moves among the
   * pitch nodes' tables, each evaluation on another) */
  ys__kbounds *bounds;
  uint8_t *bounds_next; /* n_radial: the slot each ring hands over next */
  /* a skewed closure's element constants, made from the skews in km_s2 */
  ys__kmom *km;
  double *km_s2;
  int km_valid;
  /* the brake test's bracket-end parts per element (ys__kring.ends), kept
   * while the skews (km), the pitch and the element options stay */
  double *ends;
  uint8_t *ends_ok;
  double ends_pitch;
  ys__kcfg ends_cfg;
  uint64_t ends_rotor; /* ys__rotor_serial of the rotor they are for */
};

/* Slots of bounds per ring: a table's own, else the ring's slots in turn
 * (the oldest handed over). The bounds only say which nodes are built, so
 * a slot another table took costs a scan of the ring, never a different
 * answer. */
#define BOUNDS_WAYS 8

static ys__kbounds *ring_bounds(ys_sector_work *w, size_t j, uint64_t id)
{
  ys__kbounds *b = &w->bounds[j * BOUNDS_WAYS];
  for (size_t k = 0; k < BOUNDS_WAYS; k++)
    if (b[k].tab_id == id)
      return &b[k];
  const size_t k = w->bounds_next[j];
  w->bounds_next[j] = (uint8_t)((k + 1) % BOUNDS_WAYS);
  return &b[k];
}

int ys_sector_work_create(const ys_rotor *rt, ys_sector_work **out)
{
  *out = NULL;
  ys_sector_work *w = calloc(1, sizeof(*w));
  if (w == NULL)
    return YS_ERR_NOMEM;
  w->n = rt->n_radial * rt->n_azimuth;
  w->a = malloc(w->n * sizeof(double));
  w->ap = malloc(w->n * sizeof(double));
  w->phi = malloc(w->n * sizeof(double));
  w->drho = malloc(w->n * sizeof(double));
  const size_t nt = rt->n_azimuth;
  w->vx = malloc(nt * sizeof(double));
  w->vy = malloc(nt * sizeof(double));
  w->t = malloc(nt * sizeof(double));
  w->x = malloc(nt * sizeof(double));
  w->todo = malloc(nt * sizeof(int32_t));
  w->iters = malloc(nt * sizeof(int32_t));
  w->state = malloc(nt * sizeof(*w->state));
  w->bounds = calloc(rt->n_radial * BOUNDS_WAYS, sizeof(*w->bounds));
  w->bounds_next = calloc(rt->n_radial, 1);
  w->km = malloc(w->n * sizeof(*w->km));
  w->km_s2 = malloc(w->n * sizeof(double));
  w->ends = malloc(w->n * YS__KENDS * sizeof(double));
  w->ends_ok = calloc(w->n, 1);
  if (!w->ends || !w->ends_ok || !w->a || !w->ap || !w->phi || !w->drho || !w->vx || !w->vy ||
      !w->t || !w->x || !w->todo || !w->iters || !w->state || !w->bounds || !w->bounds_next ||
      !w->km || !w->km_s2 || ys__bem_scratch_init(&w->bem) != YS_OK) {
    ys_sector_work_destroy(w);
    return YS_ERR_NOMEM;
  }
  *out = w;
  return YS_OK;
}

void ys_sector_work_destroy(ys_sector_work *w)
{
  if (w == NULL)
    return;
  ys__bem_scratch_free(&w->bem);
  free(w->a);
  free(w->ap);
  free(w->phi);
  free(w->drho);
  free(w->vx);
  free(w->vy);
  free(w->t);
  free(w->x);
  free(w->todo);
  free(w->iters);
  free(w->state);
  free(w->bounds);
  free(w->bounds_next);
  free(w->km);
  free(w->km_s2);
  free(w->ends);
  free(w->ends_ok);
  free(w);
}

const double *ys_sector_work_induction(const ys_sector_work *w, const double **ap)
{
  if (ap)
    *ap = w->ap;
  return w->a;
}

void ys__sector_work_solution(const ys_sector_work *w, const double **phi, const double **drho)
{
  *phi = w->phi;
  *drho = w->drho;
}

size_t ys_sector_work_evaluations(const ys_sector_work *w)
{
  return w->n_eval;
}

size_t ys_sector_work_bracketed(const ys_sector_work *w, size_t *solved)
{
  if (solved)
    *solved = w->n_solved;
  return w->n_bracketed;
}

/* The sector BEM's field of ring j from its profile samples u, dalpha
 * (nt): the normal and in-plane speeds and the skew sin^2(gamma_z) of every
 * element; gives the ring's sums of the axial and cross-flow speeds. */
static int field_ring(const ys_rotor *rt, size_t j, const double *u, const double *dalpha,
                      double yaw, double *field, double *row_x, double *row_y)
{
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  double *vx = field + j * nt, *vy = field + nr * nt + j * nt, *s2 = field + 2 * nr * nt + j * nt;
  double sx = 0.0, sy = 0.0;
  for (size_t k = 0; k < nt; k++) {
    /* gamma_z = gamma + alpha(z) - alpha(z_h). The wind resolved normal to
     * the rotor and along the blade's motion; the radial component, which
     * the momentum balance of an annulus does not see, is dropped. */
    const double gz = yaw + dalpha[k];
    double sg, cg;
    km_sincos(gz, &sg, &cg);
    const double cx = u[k] * cg, cy = u[k] * sg;
    if (!isfinite(cx) || !isfinite(cy))
      return YS_ERR_NONFINITE;
    vx[k] = cx;
    vy[k] = cy * rt->cos_th[k];
    s2[k] = sg * sg;
    sx += cx;
    sy += cy;
  }
  *row_x = sx;
  *row_y = sy;
  return YS_OK;
}

/* The same with the geometry (docs/model.md, "Rotor geometry"): the
 * horizontal wind u (cos gamma_z, sin gamma_z, 0) resolved on the tilted
 * shaft (x_s downwind along it, y_s across, z_s up the rotor plane), then
 * on the element: radial e_r = sin(theta) y_s + cos(theta) z_s, motion e_t
 * = cos(theta) y_s - sin(theta) z_s, the coned blade's normal n = cos(cone)
 * x_s + sin(cone) e_r and its span b = cos(cone) e_r - sin(cone) x_s. V_x is
 * the wind along n, V_y's cross-flow along e_t; the skew is the in-plane
 * part, sin^2 = ((W.b)^2 + (W.e_t)^2) / u^2. The ring's sums are of the
 * wind on the shaft's axes (x, y, z). */
static int field_ring_geom(const ys_rotor *rt, const ys__geom *g, size_t j, const double *u,
                           const double *dalpha, double yaw, double *field, double sum[3])
{
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  double *vx = field + j * nt, *vy = field + nr * nt + j * nt, *s2 = field + 2 * nr * nt + j * nt;
  /* a curved blade's station leans by its own cone */
  const double cos_k = g->st ? g->st[j].cos_k : g->cos_k, sin_k = g->st ? g->st[j].sin_k : g->sin_k;
  for (size_t k = 0; k < nt; k++) {
    const double gz = yaw + dalpha[k];
    double sg, cg;
    km_sincos(gz, &sg, &cg);
    const double wx = u[k] * cg * g->cos_t, wy = u[k] * sg, wz = u[k] * cg * g->sin_t;
    const double wr = rt->sin_th[k] * wy + rt->cos_th[k] * wz;
    const double wt = rt->cos_th[k] * wy - rt->sin_th[k] * wz;
    const double wn = cos_k * wx + sin_k * wr, wb = cos_k * wr - sin_k * wx;
    if (!isfinite(wn) || !isfinite(wt) || !isfinite(wb))
      return YS_ERR_NONFINITE;
    vx[k] = wn;
    vy[k] = wt;
    const double uu = u[k] * u[k];
    const double q = uu > 0.0 ? (wb * wb + wt * wt) / uu : 0.0;
    s2[k] = q < 1.0 ? q : 1.0;
    sum[0] += wx;
    sum[1] += wy;
    sum[2] += wz;
  }
  return YS_OK;
}

/* The wake skew angle chi_0 of the rotor: the angle between the rotor axis
 * and the disk-averaged wind (area weights r dr), signed like gamma
 * (positive when the cross-flow runs toward theta = +90 deg). */
static double skew_of(double sum_x, double sum_y)
{
  return km_atan2(sum_y, sum_x);
}

int ys__rotor_field_sector_at(const ys_rotor *rt, const double *u, const double *dalpha, double yaw,
                              const ys__geom *g, double *field, double *skew, double *pp_dir)
{
  const size_t nt = rt->n_azimuth;
  if (g != NULL && g->on) {
    /* The disk-averaged wind on the shaft's axes (area weights r dr): its
     * angle from the shaft is the skew, and its in-plane part points to
     * the azimuth theta_c, from which Pitt-Peters' first harmonic runs. */
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (size_t j = 0; j < rt->n_radial; j++) {
      double row[3] = {0.0, 0.0, 0.0};
      const int rc = field_ring_geom(rt, g, j, u + j * nt, dalpha + j * nt, yaw, field, row);
      if (rc != YS_OK)
        return rc;
      const double w = rt->st[j].r * rt->st[j].dr;
      sx += w * row[0];
      sy += w * row[1];
      sz += w * row[2];
    }
    const double cross = sqrt(sy * sy + sz * sz);
    if (skew)
      *skew = km_atan2(cross, sx);
    if (pp_dir) {
      const double cy = cross > 0.0 ? sy / cross : 0.0, cz = cross > 0.0 ? sz / cross : 0.0;
      for (size_t k = 0; k < nt; k++)
        pp_dir[k] = rt->sin_th[k] * cy + rt->cos_th[k] * cz; /* cos(theta - theta_c) */
    }
    return YS_OK;
  }
  double sum_x = 0.0, sum_y = 0.0;
  for (size_t j = 0; j < rt->n_radial; j++) {
    double row_x, row_y;
    const int rc = field_ring(rt, j, u + j * nt, dalpha + j * nt, yaw, field, &row_x, &row_y);
    if (rc != YS_OK)
      return rc;
    sum_x += rt->st[j].r * rt->st[j].dr * row_x;
    sum_y += rt->st[j].r * rt->st[j].dr * row_y;
  }
  if (skew)
    *skew = skew_of(sum_x, sum_y);
  return YS_OK;
}

int ys_rotor_field_sector(const ys_rotor *rt, const ys_profile *p, double yaw, double *field,
                          double *skew)
{
  const size_t nt = rt->n_azimuth;
  double u[YS_MAX_N_AZIMUTH], dalpha[YS_MAX_N_AZIMUTH];
  double sum_x = 0.0, sum_y = 0.0;
  for (size_t j = 0; j < rt->n_radial; j++) {
    const ys__station *s = &rt->st[j];
    for (size_t k = 0; k < nt; k++)
      ys_profile_eval(p, rt->z_hub, rt->r_tip, rt->z_hub + s->r * rt->cos_th[k], &u[k], &dalpha[k]);
    double row_x, row_y;
    const int rc = field_ring(rt, j, u, dalpha, yaw, field, &row_x, &row_y);
    if (rc != YS_OK)
      return rc;
    sum_x += s->r * s->dr * row_x;
    sum_y += s->r * s->dr * row_y;
  }
  if (skew)
    *skew = skew_of(sum_x, sum_y);
  return YS_OK;
}

int ys_rotor_loads_sector(const ys_rotor *rt, const double *field, double skew, double u_hub,
                          double omega, double pitch, const ys_bem_options *opt, int skew_model,
                          ys_sector_work *w, ys_loads *out)
{
  return ys__rotor_loads_sector_tp(rt, field, skew, u_hub, omega, pitch, pitch, opt, skew_model, w,
                                   out);
}

int ys__rotor_loads_sector_tp(const ys_rotor *rt, const double *field, double skew, double u_hub,
                              double omega, double pitch, double table_pitch,
                              const ys_bem_options *opt, int skew_model, ys_sector_work *w,
                              ys_loads *out)
{
  return ys__rotor_loads_sector_g(rt, NULL, NULL, field, skew, u_hub, omega, pitch, table_pitch,
                                  NULL, NULL, opt, skew_model, w, out);
}

/* The axial balance's root tables (kcfg->momentum normal) or a skewed
 * closure's families of them, each NULL if it cannot be had. */
static void tables_get(const ys_rotor *rt, double table_pitch, const ys__kcfg *kcfg,
                       const double *fs2, ys_sector_work *w, const ys__ktable **tabs,
                       const ys__kfamily **fams)
{
  if (kcfg->momentum == YS_MOMENTUM_NORMAL)
    *tabs = ys__rotor_tables_get(rt, table_pitch, kcfg);
  else {
    *fams = ys__rotor_families_get(rt, table_pitch, kcfg);
    /* The elements' closure constants depend on their skews alone: made
     * again only when the field's skews change. */
    const size_t n = rt->n_radial * rt->n_azimuth;
    if (!w->km_valid || memcmp(w->km_s2, fs2, n * sizeof(double)) != 0) {
      for (size_t e = 0; e < n; e++)
        ys__kmom_prep(fs2[e], &w->km[e]);
      memcpy(w->km_s2, fs2, n * sizeof(double));
      w->km_valid = 1;
      memset(w->ends_ok, 0, n);
    }
  }
}

const double *ys__sector_work_ends(const ys_sector_work *w, const uint8_t **ok)
{
  *ok = w->ends_ok;
  return w->ends;
}

/* The kept bracket-end parts hold for this rotor, pitch and these element
 * options (and, ys__kmom, these skews), else they are dropped. */
static void ends_check(ys_sector_work *w, const ys_rotor *rt, double pitch, const ys__kcfg *kcfg)
{
  const uint64_t serial = ys__rotor_serial(rt);
  if (w->ends_rotor != serial || memcmp(&w->ends_pitch, &pitch, sizeof(pitch)) != 0 ||
      w->ends_cfg.drag != kcfg->drag || w->ends_cfg.tangential != kcfg->tangential ||
      w->ends_cfg.tip_loss != kcfg->tip_loss || w->ends_cfg.hub_loss != kcfg->hub_loss ||
      w->ends_cfg.momentum != kcfg->momentum) {
    memset(w->ends_ok, 0, w->n);
    w->ends_pitch = pitch;
    w->ends_cfg = *kcfg;
    w->ends_rotor = serial;
  }
}

/* The elements of ring e0 .. e0 + nt the root tables left to do (w->todo):
 * Ning's brackets in order (reversed in-plane flow first where V_y < 0),
 * Brent in each. An element without a momentum solution counts in
 * *unsolved and keeps its undisturbed inflow. */
static int ring_bracket(const ys_rotor *rt, const ys__station *s, ys__bem_cfg *cfg, size_t e0,
                        size_t nt, double *phi, double *a, double *ap, ys_sector_work *w,
                        size_t *unsolved)
{
  w->n_solved += nt;
  for (size_t k = 0; k < nt; k++) {
    if (!w->todo[k]) {
      w->n_eval += (size_t)w->iters[k];
      continue;
    }
    w->n_bracketed++;
    if (cfg->momentum != YS_MOMENTUM_NORMAL)
      cfg->km = w->km[e0 + k];
    ys__bem_sol sol;
    const int rc = ys__bem_element(rt, s, cfg, NULL, w->vx[k], w->vy[k], NAN, 0.0, &w->bem, &sol);
    w->n_eval += (size_t)sol.n_eval;
    if (rc == YS_ERR_NO_ROOT) {
      /* No momentum solution (e.g. reversed flow at large local
       * misalignment): the element sees its undisturbed inflow. */
      (*unsolved)++;
    } else if (rc != YS_OK) {
      return rc;
    }
    phi[k] = sol.phi;
    a[k] = sol.a;
    ap[k] = sol.ap;
  }
  return YS_OK;
}

int ys__rotor_loads_sector_g(const ys_rotor *rt, const ys__geom *g, const double *pp_dir,
                             const double *field, double skew, double u_hub, double omega,
                             double pitch, double table_pitch, const double *guess,
                             const double *guess_drho, const ys_bem_options *opt, int skew_model,
                             ys_sector_work *w, ys_loads *out)
{
  const int geo = g != NULL && g->on;
  if (geo && pp_dir == NULL)
    return YS_ERR_INVAL; /* the skew is a magnitude there: Pitt-Peters needs its directions */
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  const double *fx = field, *fy = field + nr * nt, *fs2 = field + 2 * nr * nt;
  const int pitt_peters = (skew_model & YS_SKEW_PITT_PETERS) != 0;
  const int mom = opt->momentum;
  ys__bem_cfg cfg = {.pitch = pitch,
                     .drag = opt->drag,
                     .tip_loss = opt->tip_loss,
                     .hub_loss = opt->hub_loss,
                     .tangential = opt->tangential,
                     .momentum = mom};
  if (mom == YS_MOMENTUM_UNIFIED && (cfg.umm = ys__kclosure_table(mom)) == NULL)
    return YS_ERR_SOLVER;
  const ys__kcfg kcfg = {.drag = opt->drag,
                         .tangential = opt->tangential,
                         .tip_loss = opt->tip_loss,
                         .hub_loss = opt->hub_loss,
                         .momentum = mom};
  /* The axial balance's root tables, or a skewed closure's families of
   * them (NULL if they cannot be had: then every element is bracketed). */
  const ys__ktable *tabs = NULL;
  const ys__kfamily *fams = NULL;
  tables_get(rt, table_pitch, &kcfg, fs2, w, &tabs, &fams);
  ends_check(w, rt, pitch, &kcfg);
  const ys__kernel_ops *kern = ys__kernel();
  double torque = 0.0, thrust = 0.0, sum_a = 0.0, sum_w = 0.0;
  size_t unsolved = 0;
  for (size_t j = 0; j < nr; j++) {
    const ys__station *s = &rt->st[j];
    ys__kstation ks;
    ys__station_kernel(s, pitch, &ks);
    const size_t e0 = j * nt;
    /* the element's distance from the shaft */
    const ys__gstation *c = geo && g->st ? &g->st[j] : NULL;
    const double rs = ys__ring_arm(s, g, c);
    for (size_t k = 0; k < nt; k++) {
      w->vx[k] = u_hub * fx[e0 + k];
      w->vy[k] = omega * rs - u_hub * fy[e0 + k];
    }
    /* A swept element's normal wind from the rotation (CCBlade's Vrot_x). */
    if (c && c->vxr != 0.0)
      for (size_t k = 0; k < nt; k++)
        w->vx[k] += omega * c->vxr;
    double *phi = w->phi + e0, *a = w->a + e0, *ap = w->ap + e0;
    /* NaN unless the kernel's phase one starts the element (it may return
     * before, when a table cannot be had) */
    for (size_t k = 0; k < nt; k++)
      w->drho[e0 + k] = NAN;
    if (tabs || fams) {
      const ys__kring ring = {.st = &ks,
                              .tab = tabs ? &tabs[j] : NULL,
                              .fam = fams ? &fams[j] : NULL,
                              .km = fams ? w->km + e0 : NULL,
                              .s2 = fs2 + e0,
                              .umm = cfg.umm,
                              .bounds = ring_bounds(w, j, tabs ? tabs[j].id : fams[j].id),
                              .guess = guess ? guess + e0 : NULL,
                              .guess_drho = guess ? guess_drho + e0 : NULL,
                              .drho_out = w->drho + e0,
                              .cfg = &kcfg,
                              .tol = YS__KTOL,
                              .state = w->state,
                              .nt = nt,
                              .vx = w->vx,
                              .vy = w->vy,
                              .phi = phi,
                              .a = a,
                              .ap = ap,
                              .todo = w->todo,
                              .iters = w->iters,
                              .ends = w->ends + YS__KENDS * e0,
                              .ends_ok = w->ends_ok + e0};
      kern->ring_solve(&ring);
    } else {
      for (size_t k = 0; k < nt; k++)
        w->todo[k] = 1;
    }
    /* what the tables do not cover */
    const int rc = ring_bracket(rt, s, &cfg, e0, nt, phi, a, ap, w, &unsolved);
    if (rc != YS_OK)
      return rc;
    /* Pitt-Peters, then the loads from W^2 = [V_x (1 - a)]^2 +
     * [V_y (1 + a')]^2 and phi = atan2(V_x (1 - a), V_y (1 + a')). */
    const ys__kloads ld = {.st = &ks,
                           .nt = nt,
                           .pitt_peters = pitt_peters,
                           .skew = skew,
                           .r_over_R = s->r_over_R,
                           .sin_th = geo ? pp_dir : rt->sin_th,
                           .vx = w->vx,
                           .vy = w->vy,
                           .ap = ap,
                           .a = a,
                           .t = w->t,
                           .x = w->x};
    kern->ring_loads(&ld);
    double sum_t = 0.0, sum_x = 0.0;
    for (size_t k = 0; k < nt; k++) {
      sum_t += w->t[k];
      sum_x += w->x[k];
    }
    ys__ring_loads_add(s, g, c, rs, sum_t, sum_x, &torque, &thrust);
    double ring_a = 0.0;
    for (size_t k = 0; k < nt; k++)
      ring_a += a[k];
    sum_a += s->r * s->dr * ring_a;
    sum_w += s->r * s->dr * (double)nt;
  }
  if (!isfinite(torque) || !isfinite(thrust))
    return YS_ERR_NONFINITE;
  out->torque = torque;
  out->thrust = thrust;
  out->power = torque * omega;
  out->unsolved = unsolved;
  out->induction = sum_a / sum_w;
  return YS_OK;
}
