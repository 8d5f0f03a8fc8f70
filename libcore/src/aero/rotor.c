/* rotor.c: discretisation of the blade and the blade-element integrals of
 * docs/model.md (Howland et al., "Power production model with shear and veer",
 * after Kragh & Hansen 2014). */
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ys__kcache.h"
#include "ys__kresid.h"
#include "ys__rotor.h"

void ys__station_coeffs(const ys_rotor *rotor, const ys__station *s, double aoa, double *cl,
                        double *cd)
{
  (void)rotor;
  ys__kp_eval(&s->kp, aoa, cl, cd);
}

void ys__station_kernel(const ys__station *s, double pitch, ys__kstation *out)
{
  out->pol = &s->kp;
  out->psi = s->twist + pitch;
  out->sigma = s->sigma;
  out->f_tip = s->f_tip;
  out->f_hub = s->f_hub;
}

static int same_cfg(const ys__kcfg *a, const ys__kcfg *b)
{
  return a->drag == b->drag && a->tangential == b->tangential && a->tip_loss == b->tip_loss &&
         a->hub_loss == b->hub_loss && a->momentum == b->momentum;
}

/* The slot of (pitch, cfg), made when first asked for; NULL when out of
 * memory or every slot is taken. Under the rotor's lock. */
static const ys__rotor_tables *slot_get(ys_rotor *rt, double pitch, const ys__kcfg *cfg)
{
  for (size_t i = 0; i < rt->n_tables; i++) {
    const ys__rotor_tables *t = &rt->tables[i];
    if (t->pitch == pitch && same_cfg(&t->cfg, cfg))
      return t;
  }
  if (rt->n_tables >= YS__ROTOR_TABLE_SLOTS)
    return NULL;
  ys__kcfg c = *cfg;
  c.s2 = 0.0;
  int rc = YS_OK;
  ys__rotor_tables slot = {.pitch = pitch, .cfg = c};
  const int family = c.momentum != YS_MOMENTUM_NORMAL;
  {
    /* the host-shared store of the slot's chunks, when the process uses one */
    ys__kstation *ks = malloc(rt->n_radial * sizeof(*ks));
    if (ks) {
      for (size_t j = 0; j < rt->n_radial; j++)
        ys__station_kernel(&rt->st[j], pitch, &ks[j]);
      slot.cache = ys__kcache_open(ks, rt->n_radial, &c, family, &rt->polar_key);
      free(ks);
    }
  }
  const size_t per = (size_t)YS__KSKEW_N + 1;
  if (family) {
    /* a family per station, each skew node made when first needed */
    slot.fam = calloc(rt->n_radial, sizeof(*slot.fam));
    rc = slot.fam ? YS_OK : YS_ERR_NOMEM;
    size_t j = 0;
    for (; j < rt->n_radial && rc == YS_OK; j++) {
      ys__kstation ks;
      ys__station_kernel(&rt->st[j], pitch, &ks);
      rc = ys__kfamily_init(&slot.fam[j], ys__kernel(), &ks, &c, slot.cache, j * per);
    }
    if (rc != YS_OK) {
      for (size_t i = 0; slot.fam && i + 1 < j; i++)
        ys__kfamily_free(&slot.fam[i]);
      free(slot.fam);
      ys__kcache_close(slot.cache);
      return NULL;
    }
  } else {
    /* One block for every station's table, of pages mapped only where
     * nodes are built. */
    const size_t each = ys__ktable_bytes();
    slot.tab = calloc(rt->n_radial, sizeof(*slot.tab));
    unsigned char *mem =
        rt->n_radial <= SIZE_MAX / each ? ys__kpages_alloc(rt->n_radial * each) : NULL;
    slot.mem = mem;
    rc = slot.tab && mem ? YS_OK : YS_ERR_NOMEM;
    for (size_t j = 0; j < rt->n_radial && rc == YS_OK; j++) {
      ys__kstation ks;
      ys__station_kernel(&rt->st[j], pitch, &ks);
      rc = ys__ktable_build(&slot.tab[j], ys__kernel(), &ks, &c, mem + j * each, slot.cache, j);
    }
    if (rc != YS_OK) {
      if (slot.tab)
        for (size_t j = 0; j < rt->n_radial; j++)
          ys__ktable_free(&slot.tab[j]);
      free(slot.tab);
      ys__kpages_free(mem, rt->n_radial * each);
      ys__kcache_close(slot.cache);
      return NULL;
    }
  }
  rt->tables[rt->n_tables] = slot;
  return &rt->tables[rt->n_tables++];
}

const ys__ktable *ys__rotor_tables_get(const ys_rotor *crt, double pitch, const ys__kcfg *cfg)
{
  /* The tables are a cache: the rotor is logically const. */
  ys_rotor *rt = (ys_rotor *)crt;
  if (!rt->lock_ok || cfg->momentum != YS_MOMENTUM_NORMAL)
    return NULL;
  pthread_mutex_lock(&rt->lock);
  const ys__rotor_tables *t = slot_get(rt, pitch, cfg);
  pthread_mutex_unlock(&rt->lock);
  return t ? t->tab : NULL;
}

const ys__kfamily *ys__rotor_families_get(const ys_rotor *crt, double pitch, const ys__kcfg *cfg)
{
  ys_rotor *rt = (ys_rotor *)crt;
  if (!rt->lock_ok || cfg->momentum == YS_MOMENTUM_NORMAL)
    return NULL;
  pthread_mutex_lock(&rt->lock);
  const ys__rotor_tables *t = slot_get(rt, pitch, cfg);
  pthread_mutex_unlock(&rt->lock);
  return t ? t->fam : NULL;
}

/* Blade properties at radius r: chord and twist linear between nodes, the
 * polar blend weight likewise; held at the end nodes outside their span. */
static void blade_at(const ys_turbine *t, double r, ys__station *s)
{
  const size_t n = t->n_nodes;
  if (r <= t->node_r[0]) {
    s->chord = t->node_chord[0];
    s->twist = t->node_twist[0];
    s->pa = s->pb = t->node_polar[0];
    s->w = 0.0;
    return;
  }
  if (r >= t->node_r[n - 1]) {
    s->chord = t->node_chord[n - 1];
    s->twist = t->node_twist[n - 1];
    s->pa = s->pb = t->node_polar[n - 1];
    s->w = 0.0;
    return;
  }
  size_t i = 0;
  while (i + 2 < n && t->node_r[i + 1] <= r)
    i++;
  const double w = (r - t->node_r[i]) / (t->node_r[i + 1] - t->node_r[i]);
  s->chord = t->node_chord[i] + w * (t->node_chord[i + 1] - t->node_chord[i]);
  s->twist = t->node_twist[i] + w * (t->node_twist[i + 1] - t->node_twist[i]);
  s->pa = t->node_polar[i];
  s->pb = t->node_polar[i + 1];
  s->w = s->pa == s->pb ? 0.0 : w;
}

/* An offset of the blade's axis at r (linear between nodes, held beyond
 * the end nodes) and its slope d/dr there (the segment's; 0 beyond the
 * ends). */
static void offset_at(const ys_turbine *t, const double *v, double r, double *x, double *slope)
{
  const size_t n = t->n_nodes;
  if (r <= t->node_r[0] || r >= t->node_r[n - 1]) {
    *x = r <= t->node_r[0] ? v[0] : v[n - 1];
    *slope = 0.0;
    return;
  }
  size_t i = 0;
  while (i + 2 < n && t->node_r[i + 1] <= r)
    i++;
  const double h = t->node_r[i + 1] - t->node_r[i];
  *slope = (v[i + 1] - v[i]) / h;
  *x = v[i] + (r - t->node_r[i]) * *slope;
}

/* A curved blade's stations on the full geometry (CCBlade's
 * definecurvature, with the project's cone sign): the element at r with
 * prebend x and sweep y sits at x_a = -r sin(c) + x cos(c) along the shaft,
 * z_a = r cos(c) + x sin(c) from it and y_a = y across; its axis leans by
 * the local cone c - atan(dx/dr), and dr becomes ds = dr sqrt(1 + x'^2 +
 * y'^2) along it. An AeroDyn blade states its lean (BlCrvAng): then the
 * local cone is c - BlCrvAng, as AeroDyn has it. */
static int curve_stations(const ys_turbine *t, ys_rotor *rt)
{
  if ((rt->gst = calloc(rt->n_radial, sizeof(*rt->gst))) == NULL)
    return YS_ERR_NOMEM;
  const double cc = cos(rt->cone_up), sc = sin(rt->cone_up);
  for (size_t j = 0; j < rt->n_radial; j++) {
    const double r = rt->st[j].r;
    double x, xs, y, ys;
    offset_at(t, t->node_prebend, r, &x, &xs);
    offset_at(t, t->node_sweep, r, &y, &ys);
    ys__gstation *g = &rt->gst[j];
    g->za = r * cc + x * sc;
    g->xa = -r * sc + x * cc;
    g->ya = y;
    if (t->node_crvang) {
      /* AeroDyn's rule: the file's curvature angle leans the element */
      double a, as;
      offset_at(t, t->node_crvang, r, &a, &as);
      g->cos_k = cos(rt->cone_up - a);
      g->sin_k = sin(rt->cone_up - a);
    } else {
      const double q = sqrt(1.0 + xs * xs);
      g->cos_k = (cc + xs * sc) / q;
      g->sin_k = (sc - xs * cc) / q;
    }
    /* both integrate along the curved axis (AeroDyn's line mesh through
     * the offset nodes, CCBlade's path length) */
    g->kds = sqrt(1.0 + xs * xs + ys * ys);
    g->vxr = -y * g->sin_k;
  }
  rt->r_swept_curved = ys_turbine_swept_radius(t, 1);
  return YS_OK;
}

/* Stations at the given radii with the given integration weights (m). */
static int rotor_new(const ys_turbine *t, size_t n_radial, size_t n_azimuth, const double *r,
                     const double *weight, ys_rotor **out)
{
  *out = NULL;
  ys_rotor *rt = calloc(1, sizeof(*rt));
  if (rt == NULL)
    return YS_ERR_NOMEM;
  static _Atomic uint64_t next_serial = 1;
  rt->serial = atomic_fetch_add(&next_serial, 1);
  rt->n_blades = t->n_blades;
  rt->r_tip = t->r_tip;
  rt->r_hub = t->r_hub;
  rt->z_hub = t->z_hub;
  rt->rho = t->rho;
  rt->pitch = t->pitch;
  rt->k0 = t->k0;
  rt->tilt_up = -t->tilt;
  rt->cone_up = -t->precone;
  rt->rated_power = t->rated_power;
  rt->rated_speed = t->rated_speed;
  rt->min_speed = t->min_speed;
  rt->tsr_opt = t->tsr_opt;
  ys_turbine_controller(t, &rt->ctrl);
  memcpy(rt->ps_wind, t->ps_wind, sizeof(rt->ps_wind));
  memcpy(rt->ps_pitch, t->ps_pitch, sizeof(rt->ps_pitch));
  rt->ctrl.ps_wind = rt->ps_wind;
  rt->ctrl.ps_pitch = rt->ps_pitch;
  rt->n_radial = n_radial;
  rt->n_azimuth = n_azimuth;
  rt->lock_ok = pthread_mutex_init(&rt->lock, NULL) == 0;
  rt->st = calloc(n_radial, sizeof(*rt->st));
  rt->radii = calloc(n_radial, sizeof(double));
  rt->cos_th = calloc(n_azimuth, sizeof(double));
  rt->sin_th = calloc(n_azimuth, sizeof(double));
  rt->polars = calloc(t->n_polars, sizeof(ys_polar));
  if (!rt->st || !rt->radii || !rt->cos_th || !rt->sin_th || !rt->polars)
    goto err_alloc;
  for (size_t i = 0; i < t->n_polars; i++) {
    if (ys_polar_copy(&rt->polars[i], &t->polars[i]) != YS_OK)
      goto err_alloc;
    rt->n_polars = i + 1;
  }

  for (size_t j = 0; j < n_radial; j++) {
    ys__station *s = &rt->st[j];
    s->r = r[j];
    s->dr = weight[j];
    blade_at(t, s->r, s);
    s->kload = 0.5 * t->rho * s->chord * s->dr * (double)t->n_blades / (double)n_azimuth;
    const double B = (double)t->n_blades;
    s->sigma = B * s->chord / (2.0 * M_PI * s->r);
    s->f_tip = B / 2.0 * (t->r_tip - s->r) / s->r;
    s->f_hub = t->r_hub > 0.0 ? B / 2.0 * (s->r - t->r_hub) / t->r_hub : 0.0;
    s->r_over_R = s->r / t->r_tip;
    rt->radii[j] = s->r;
    const ys_polar *pa = &t->polars[s->pa], *pb = &t->polars[s->pb];
    if (ys__kpolar_blend(&s->kp, pa->alpha, pa->cl, pa->cd, pa->n, s->w > 0.0 ? pb->alpha : NULL,
                         pb->cl, pb->cd, pb->n, s->w) != YS_OK)
      goto err_alloc;
  }
  if (ys_turbine_curved(t) && curve_stations(t, rt) != YS_OK)
    goto err_alloc;
  /* theta = 0 with the blade pointing up (docs/model.md), equal spacing: the
   * trapezoid rule of a periodic integrand. */
  for (size_t k = 0; k < n_azimuth; k++) {
    const double th = 2.0 * M_PI * (double)k / (double)n_azimuth;
    km_sincos(th, &rt->sin_th[k], &rt->cos_th[k]);
  }
  *out = rt;
  return YS_OK;

err_alloc:
  ys_rotor_destroy(rt);
  return YS_ERR_NOMEM;
}

/* The radial rule (docs/model.md, "Discretisation"): the midpoint rule in
 * s on [0, 1] with r(s) = R_hub + (R - R_hub) (1 - cos(pi s)) / 2, weights
 * dr/ds = (R - R_hub) (pi / 2) sin(pi s) per unit s. Prandtl's loss factor
 * makes the loads of a momentum model go like sqrt(R - r) at the tip (and
 * like sqrt(r - R_hub) at the hub), where equal elements converge only as
 * h^1.5; in s they are smooth, and the rule is second order again. The
 * accuracy study (docs/performance.md) chose it over equal elements, over
 * other gradings and over Gauss-Legendre panels between the blade nodes. */
static void radial_rule(const ys_turbine *t, size_t n, double *r, double *w)
{
  const double span = t->r_tip - t->r_hub, h = 1.0 / (double)n;
  for (size_t j = 0; j < n; j++) {
    const double s = ((double)j + 0.5) * h;
    double sn, cs;
    km_sincos(KM_PI * s, &sn, &cs);
    r[j] = t->r_hub + span * 0.5 * (1.0 - cs);
    w[j] = span * 0.5 * KM_PI * sn * h;
  }
}

int ys_rotor_create(const ys_turbine *t, size_t n_radial, size_t n_azimuth, ys_rotor **out)
{
  *out = NULL;
  if (t == NULL || n_radial < 2 || n_radial > YS_MAX_N_RADIAL || n_azimuth < 2 ||
      n_azimuth > YS_MAX_N_AZIMUTH)
    return YS_ERR_INVAL;
  double *r = malloc(n_radial * sizeof(double)), *w = malloc(n_radial * sizeof(double));
  int rc = YS_ERR_NOMEM;
  if (r && w) {
    radial_rule(t, n_radial, r, w);
    rc = rotor_new(t, n_radial, n_azimuth, r, w, out);
  }
  free(r);
  free(w);
  return rc;
}

/* Nodes this close to either end of the blade (fraction of R) are the ends. */
#define NODE_END_FRACTION 1e-3

int ys_rotor_create_at_nodes(const ys_turbine *t, size_t n_azimuth, ys_rotor **out)
{
  *out = NULL;
  if (t == NULL || n_azimuth < 2 || n_azimuth > YS_MAX_N_AZIMUTH)
    return YS_ERR_INVAL;
  const double tol = NODE_END_FRACTION * t->r_tip;
  double *r = malloc((t->n_nodes + 2) * sizeof(double));
  double *w = malloc((t->n_nodes + 2) * sizeof(double));
  int rc = YS_ERR_NOMEM;
  if (r == NULL || w == NULL)
    goto out;
  /* r[0] = R_hub, r[1..n] the inner nodes, r[n+1] = R; the end loads are
   * zero, so the trapezoid weight of inner node i is (r[i+1] - r[i-1]) / 2. */
  size_t n = 0;
  r[0] = t->r_hub;
  for (size_t i = 0; i < t->n_nodes; i++)
    if (t->node_r[i] > t->r_hub + tol && t->node_r[i] < t->r_tip - tol)
      r[++n] = t->node_r[i];
  r[n + 1] = t->r_tip;
  rc = YS_ERR_INVAL;
  if (n < 2)
    goto out;
  for (size_t i = 1; i <= n; i++)
    w[i] = 0.5 * (r[i + 1] - r[i - 1]);
  rc = rotor_new(t, n, n_azimuth, r + 1, w + 1, out);
out:
  free(r);
  free(w);
  return rc;
}

void ys_rotor_destroy(ys_rotor *rt)
{
  if (rt == NULL)
    return;
  if (rt->polars)
    for (size_t i = 0; i < rt->n_polars; i++)
      ys_polar_free(&rt->polars[i]);
  free(rt->polars);
  for (size_t i = 0; i < rt->n_tables; i++) {
    for (size_t j = 0; j < rt->n_radial; j++) {
      if (rt->tables[i].tab)
        ys__ktable_free(&rt->tables[i].tab[j]);
      if (rt->tables[i].fam)
        ys__kfamily_free(&rt->tables[i].fam[j]);
    }
    free(rt->tables[i].tab);
    free(rt->tables[i].fam);
    ys__kpages_free(rt->tables[i].mem, rt->n_radial * ys__ktable_bytes());
    ys__kcache_close(rt->tables[i].cache);
  }
  if (rt->lock_ok)
    pthread_mutex_destroy(&rt->lock);
  if (rt->st)
    for (size_t j = 0; j < rt->n_radial; j++)
      ys__kpolar_free(&rt->st[j].kp);
  free(rt->st);
  free(rt->gst);
  free(rt->radii);
  free(rt->cos_th);
  free(rt->sin_th);
  free(rt);
}

uint64_t ys__rotor_serial(const ys_rotor *rt)
{
  return rt->serial;
}

size_t ys_rotor_n_radial(const ys_rotor *rt)
{
  return rt->n_radial;
}
size_t ys_rotor_n_azimuth(const ys_rotor *rt)
{
  return rt->n_azimuth;
}
const double *ys_rotor_radii(const ys_rotor *rt)
{
  return rt->radii;
}
double ys_rotor_tip_radius(const ys_rotor *rt)
{
  return rt->r_tip;
}
double ys_rotor_hub_height(const ys_rotor *rt)
{
  return rt->z_hub;
}
double ys_rotor_area(const ys_rotor *rt)
{
  return M_PI * rt->r_tip * rt->r_tip;
}
void ys__rotor_geom(const ys_rotor *rt, int full, ys__geom *g)
{
  memset(g, 0, sizeof(*g));
  g->cos_t = g->cos_k = 1.0;
  g->on = full && (rt->tilt_up != 0.0 || rt->cone_up != 0.0 || rt->gst != NULL);
  if (!g->on)
    return;
  g->st = rt->gst;
  g->cos_t = cos(rt->tilt_up);
  g->sin_t = sin(rt->tilt_up);
  g->cos_k = cos(rt->cone_up);
  g->sin_k = sin(rt->cone_up);
}

double ys__rotor_swept_area(const ys_rotor *rt, const ys__geom *g)
{
  if (g == NULL || !g->on)
    return ys_rotor_area(rt);
  const double r = g->st ? rt->r_swept_curved : rt->r_tip * g->cos_k;
  return M_PI * r * r;
}

double ys_rotor_density(const ys_rotor *rt)
{
  return rt->rho;
}
double ys_rotor_pitch(const ys_rotor *rt)
{
  return rt->pitch;
}
const ys_controller *ys_rotor_controller(const ys_rotor *rt)
{
  return &rt->ctrl;
}
double ys_rotor_gain(const ys_rotor *rt)
{
  return rt->k0;
}
void ys_rotor_envelope(const ys_rotor *rt, double *rated_power, double *rated_speed,
                       double *min_speed, double *tsr_opt)
{
  *rated_power = rt->rated_power;
  *rated_speed = rt->rated_speed;
  *min_speed = rt->min_speed;
  *tsr_opt = rt->tsr_opt;
}
size_t ys_rotor_field_len(const ys_rotor *rt)
{
  return 3 * rt->n_radial * rt->n_azimuth;
}

void ys__rotor_samples(const ys_rotor *rt, const ys_profile *p, const ys__geom *g, double *s,
                       double *dalpha)
{
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  const int geo = g != NULL && g->on;
  for (size_t j = 0; j < nr; j++)
    for (size_t k = 0; k < nt; k++) {
      /* The element at r along the coned blade, azimuth theta, on the tilted
       * shaft: r (cos(cone) e_r - sin(cone) x_s), whose height above the
       * apex is r (cos(cone) cos(theta) cos(tilt) + sin(cone) sin(tilt)). */
      const double r = rt->st[j].r;
      const ys__gstation *c = geo && g->st ? &g->st[j] : NULL;
      /* a curved blade's element: (y_a sin(theta) + z_a cos(theta)) cos(tilt)
       * - x_a sin(tilt) above the apex (CCBlade's heightFromHub) */
      const double z =
          c ? rt->z_hub + (c->ya * rt->sin_th[k] + c->za * rt->cos_th[k]) * g->cos_t -
                  c->xa * g->sin_t
          : geo ? rt->z_hub + r * (g->cos_k * rt->cos_th[k] * g->cos_t + g->sin_k * g->sin_t)
                : rt->z_hub + r * rt->cos_th[k];
      ys_profile_eval(p, rt->z_hub, rt->r_tip, z, &s[j * nt + k], &dalpha[j * nt + k]);
    }
}

/* The paper's field of ring j from its profile samples s, dalpha (nt). */
static int field_ring(const ys_rotor *rt, size_t j, const double *s, const double *dalpha,
                      double yaw, double *field)
{
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  double *ax = field + j * nt, *tg = field + nr * nt + j * nt;
  for (size_t k = 0; k < nt; k++) {
    /* Local misalignment gamma_z = alpha(z) - beta = gamma + (alpha(z) -
     * alpha(z_h)); wind vector of Kragh & Hansen (2014) / the paper's
     * Eq. for v_wind, without tilt. */
    const double gz = yaw + dalpha[k];
    double s1, c1, s2, c2;
    km_sincos(gz * rt->sin_th[k], &s1, &c1);
    km_sincos(gz * rt->cos_th[k], &s2, &c2);
    const double vax = s[k] * c1 * c2;
    const double vtg = s[k] * c1 * s2;
    if (!isfinite(vax) || !isfinite(vtg))
      return YS_ERR_NONFINITE;
    ax[k] = vax;
    tg[k] = vtg;
  }
  return YS_OK;
}

/* The same with the geometry: the paper's wind vector with the shaft's
 * tilt as a misalignment about the cross-wind axis beside the yaw's about
 * the vertical, both resolved on the blade's radial (a) and tangential (b)
 * axes, U_ax = s cos(a) cos(b), U_tg = s cos(a) sin(b), U_rad = s sin(a),
 * and the axial speed normal to the coned element,
 * cos(cone) U_ax + sin(cone) U_rad. With no tilt and no cone: the flat
 * field's values (a = gamma_z sin(theta), b = gamma_z cos(theta)). */
static int field_ring_geom(const ys_rotor *rt, const ys__geom *g, size_t j, const double *s,
                           const double *dalpha, double yaw, double *field)
{
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  double *ax = field + j * nt, *tg = field + nr * nt + j * nt;
  const double tilt = rt->tilt_up;
  const double cos_k = g->st ? g->st[j].cos_k : g->cos_k, sin_k = g->st ? g->st[j].sin_k : g->sin_k;
  for (size_t k = 0; k < nt; k++) {
    const double gz = yaw + dalpha[k];
    const double a = gz * rt->sin_th[k] + tilt * rt->cos_th[k];
    const double b = gz * rt->cos_th[k] - tilt * rt->sin_th[k];
    double s1, c1, s2, c2;
    km_sincos(a, &s1, &c1);
    km_sincos(b, &s2, &c2);
    const double vax = s[k] * (cos_k * c1 * c2 + sin_k * s1);
    const double vtg = s[k] * c1 * s2;
    if (!isfinite(vax) || !isfinite(vtg))
      return YS_ERR_NONFINITE;
    ax[k] = vax;
    tg[k] = vtg;
  }
  return YS_OK;
}

int ys__rotor_field_at(const ys_rotor *rt, const double *s, const double *dalpha, double yaw,
                       const ys__geom *g, double *field)
{
  const size_t nt = rt->n_azimuth;
  for (size_t j = 0; j < rt->n_radial; j++) {
    const int rc = g != NULL && g->on
                       ? field_ring_geom(rt, g, j, s + j * nt, dalpha + j * nt, yaw, field)
                       : field_ring(rt, j, s + j * nt, dalpha + j * nt, yaw, field);
    if (rc != YS_OK)
      return rc;
  }
  return YS_OK;
}

int ys_rotor_field(const ys_rotor *rt, const ys_profile *p, double yaw, double *field)
{
  const size_t nt = rt->n_azimuth;
  double s[YS_MAX_N_AZIMUTH], dalpha[YS_MAX_N_AZIMUTH];
  for (size_t j = 0; j < rt->n_radial; j++) {
    for (size_t k = 0; k < nt; k++)
      ys_profile_eval(p, rt->z_hub, rt->r_tip, rt->z_hub + rt->st[j].r * rt->cos_th[k], &s[k],
                      &dalpha[k]);
    const int rc = field_ring(rt, j, s, dalpha, yaw, field);
    if (rc != YS_OK)
      return rc;
  }
  return YS_OK;
}

int ys_rotor_loads(const ys_rotor *rt, const double *field, double u_hub, double omega,
                   double pitch, const double *a, const double *ap, ys_loads *out)
{
  return ys__rotor_loads_g(rt, NULL, field, u_hub, omega, pitch, a, ap, out);
}

int ys__rotor_loads_g(const ys_rotor *rt, const ys__geom *g, const double *field, double u_hub,
                      double omega, double pitch, const double *a, const double *ap, ys_loads *out)
{
  const int geo = g != NULL && g->on;
  const size_t nr = rt->n_radial, nt = rt->n_azimuth;
  const double *ax = field, *tg = field + nr * nt;
  const ys__kernel_ops *kern = ys__kernel();
  double t[YS_MAX_N_AZIMUTH], x[YS_MAX_N_AZIMUTH];
  double torque = 0.0, thrust = 0.0, sum_a = 0.0, sum_w = 0.0;
  for (size_t j = 0; j < nr; j++) {
    const ys__station *s = &rt->st[j];
    ys__kstation ks;
    ys__station_kernel(s, pitch, &ks);
    /* U_ax = u ax, U_t = Omega r (1 + a') - u tg: W^2 [C_L sin(phi) -
     * C_D cos(phi)] with W sin(phi) = U_ax and W cos(phi) = U_t, so no
     * trigonometry is needed beyond phi itself. */
    /* the element's distance from the shaft */
    const ys__gstation *c = geo && g->st ? &g->st[j] : NULL;
    const double rs = ys__ring_arm(s, g, c);
    /* A swept element's normal wind from the rotation, -Omega y_a
     * sin(cone) (CCBlade's Vrot_x), joins the wind's before the induction
     * acts on both. */
    double axw[YS_MAX_N_AZIMUTH];
    const double *axj = ax + j * nt;
    if (c && c->vxr != 0.0) {
      for (size_t k = 0; k < nt; k++)
        axw[k] = axj[k] + omega * c->vxr / u_hub;
      axj = axw;
    }
    const ys__kfrozen f = {.st = &ks,
                           .nt = nt,
                           .u = u_hub * (1.0 - a[j]),
                           .vrot = omega * rs * (ap ? 1.0 + ap[j] : 1.0),
                           .ax = axj,
                           .tg = tg + j * nt,
                           .t = t,
                           .x = x};
    kern->ring_frozen(&f);
    double sum_t = 0.0, sum_x = 0.0;
    for (size_t k = 0; k < nt; k++) {
      sum_t += t[k];
      sum_x += x[k];
    }
    ys__ring_loads_add(s, g, c, rs, sum_t, sum_x, &torque, &thrust);
    sum_a += s->r * s->dr * a[j];
    sum_w += s->r * s->dr;
  }
  if (!isfinite(torque) || !isfinite(thrust))
    return YS_ERR_NONFINITE;
  out->torque = torque;
  out->thrust = thrust;
  out->power = torque * omega;
  out->unsolved = 0;
  out->induction = sum_a / sum_w;
  return YS_OK;
}
