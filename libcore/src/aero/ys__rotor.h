/* ys__rotor.h: the rotor's internal layout, shared by rotor.c (integrals),
 * bem.c and sector.c (momentum solutions). Not part of the public API. */
#ifndef YS__ROTOR_H
#define YS__ROTOR_H

#include <pthread.h>

#include "yawsweep/rotor.h"
#include "ys__kcache.h"
#include "ys__kernel.h"

/* One radial station: midpoint of an element of width dr. C_L and C_D are the
 * blend (1 - w) * polar[pa] + w * polar[pb] at the same angle of attack. */
typedef struct ys__station {
  double r;     /* m */
  double dr;    /* m */
  double chord; /* m */
  double twist; /* rad */
  double w;     /* blend weight of polar pb */
  size_t pa, pb;
  double kload; /* 1/2 rho c dr B / n_azimuth: force per unit W^2 coefficient */
  /* Momentum theory (bem.c): local solidity sigma' = B c / (2 pi r) and the
   * Prandtl exponents without their 1/|sin phi|: B (R - r) / (2 r) and
   * B (r - R_hub) / (2 R_hub) (0 when R_hub = 0). */
  double sigma, f_tip, f_hub;
  double r_over_R; /* r / R */
  ys__kpolar kp;   /* the blended polar, as the kernels read it */
} ys__station;

/* A curved blade's station on the full geometry (docs/model.md, "Rotor
 * geometry"; CCBlade's definecurvature): the element's place in the rotor's
 * frame and the local cone of its axis. For a straight blade: cos_k and
 * sin_k of the precone, za = r cos(cone), xa = -r sin(cone), ya = 0, kds 1. */
typedef struct ys__gstation {
  double cos_k, sin_k; /* of the local cone, tips upwind: the precone less the
                          slope of the prebend, atan(dx/dr) */
  double za;           /* m, from the shaft along the rotor's radial axis (CCBlade z_az) */
  double xa;           /* m, along the shaft, downwind (x_az) */
  double ya;           /* m, in the rotor plane, against the rotation (y_az: the sweep) */
  double kds;          /* ds/dr, the curved axis' length per unit r (both rules) */
  double vxr;          /* -ya sin(cone): the rotation's wind along the element's
                          normal, per unit Omega (CCBlade's Vrot_x) */
} ys__gstation;

/* The sector BEM's solution tables of every station for one pitch and one
 * set of momentum options, built on first use and kept by the rotor. */
typedef struct ys__rotor_tables {
  double pitch;
  ys__kcfg cfg;
  ys__ktable *tab;          /* n_radial, the axial balance's (cfg.momentum normal) */
  void *mem;                /* their storage, n_radial x ys__ktable_bytes() (ys__kpages_alloc) */
  ys__kfamily *fam;         /* n_radial, a skewed closure's */
  struct ys__kcache *cache; /* the host's store of their chunks, or NULL */
} ys__rotor_tables;
/* Slots: the below-rated pitch and the 181 nodes of the pitch grid
 * (solve/pitch.c, one degree apart) for one set of options, and a few more
 * (solve/curve.c picks the tables so that one model never needs more). */
#define YS__ROTOR_TABLE_SLOTS 192

struct ys_rotor {
  uint64_t serial; /* unique in the process, never reused (ys__rotor_serial) */
  int n_blades;
  double r_tip, r_hub, z_hub, rho;
  double pitch, k0; /* the turbine's below-rated pitch (rad) and gain K_0 */
  /* rad, the project's signs: the shaft's upwind end up (tilt_up > 0) and
   * the blades' tips upwind (cone_up > 0), OpenFAST's -ShftTilt and
   * -PreCone (docs/model.md, "Rotor geometry") */
  double tilt_up, cone_up;
  /* the turbine's operating envelope (0 = unknown) */
  double rated_power, rated_speed, min_speed, tsr_opt;
  /* the controller beyond region 2, its schedule pointing at ps_* below */
  ys_controller ctrl;
  double ps_wind[YS_PS_MAX], ps_pitch[YS_PS_MAX];
  size_t n_radial, n_azimuth;
  ys__station *st;
  /* A curved blade (prebend or sweep): each station's place on the full
   * geometry (NULL for a straight blade), and the swept radius there, the
   * tip's distance from the shaft. */
  ys__gstation *gst;
  double r_swept_curved;
  double *radii;  /* copy of st[].r for ys_rotor_radii() */
  double *cos_th; /* cos(theta_k), n_azimuth */
  double *sin_th; /* sin(theta_k) */
  size_t n_polars;
  ys_polar *polars; /* owned copies */
  /* the solution tables (ys__rotor_tables_get), guarded by the lock */
  pthread_mutex_t lock;
  int lock_ok;
  ys__rotor_tables tables[YS__ROTOR_TABLE_SLOTS];
  size_t n_tables;
  /* the digest of the stations' polars for the root-table cache's keys
   * (ys__kcache.h), under the lock */
  ys__kpolar_key polar_key;
};

/* The station's kernel constants for a pitch. */
void ys__station_kernel(const ys__station *s, double pitch, ys__kstation *out);

/* The rotor's geometry as a case applies it (docs/model.md, "Rotor
 * geometry"): `on` when the model asks for the full geometry and the rotor
 * has a tilt, a cone or a curved blade; otherwise every function below takes the flat
 * rotor's path, whose bits are the flat model's. */
typedef struct ys__geom {
  int on;
  double cos_t, sin_t; /* of the tilt, upwind end up */
  double cos_k, sin_k; /* of the cone, tips upwind */
  /* A curved blade's stations (the rotor's gst; NULL for a straight
   * blade, whose stations all take cos_k and sin_k above). */
  const ys__gstation *st;
} ys__geom;
void ys__rotor_geom(const ys_rotor *rt, int full, ys__geom *g);
/* A ring's torque arm (the element's distance from the shaft) and its
 * share of the torque and thrust from the sums of its elements' tangential
 * and normal force coefficients, on the geometry g (NULL or off: flat).
 * A curved station c (g's st[j], else NULL) integrates along its axis
 * (kds), takes the normal force along the shaft by its local cone and adds
 * that force's moment on a swept element, y_a sin(kappa_e) F_n (power is F
 * . v with the rotation's normal wind in V_x); a straight one is the coned
 * or flat rotor's, bit for bit as before curved blades. */
static inline double ys__ring_arm(const ys__station *s, const ys__geom *g, const ys__gstation *c)
{
  return c ? c->za : g != NULL && g->on ? s->r * g->cos_k : s->r;
}
static inline void ys__ring_loads_add(const ys__station *s, const ys__geom *g,
                                      const ys__gstation *c, double rs, double sum_t, double sum_x,
                                      double *torque, double *thrust)
{
  if (c) {
    *torque += s->kload * c->kds * (rs * sum_t - c->vxr * sum_x);
    *thrust += s->kload * c->kds * c->cos_k * sum_x;
  } else {
    *torque += s->kload * rs * sum_t;
    *thrust += g != NULL && g->on ? s->kload * g->cos_k * sum_x : s->kload * sum_x;
  }
}

/* ys_rotor_bem() on the geometry g (NULL: the flat rotor): a curved
 * blade's elements solve their own speeds. */
int ys__rotor_bem_g(const ys_rotor *rt, const ys__geom *g, double tsr, double pitch,
                    const ys_bem_options *opt, double *a, double *ap);

/* The swept area: pi (R cos(cone))^2 with the geometry (a curved blade:
 * pi z_a(R)^2, the tip's distance from the shaft), pi R^2 without. */
double ys__rotor_swept_area(const ys_rotor *rt, const ys__geom *g);

/* The solution tables for the pitch and options: built on the first call
 * (thread-safe), kept until the rotor is destroyed.
 * @retval NULL when out of memory or every slot is taken (the caller then
 *         solves by bracketing) */
const ys__ktable *ys__rotor_tables_get(const ys_rotor *rt, double pitch, const ys__kcfg *cfg);
/* The same for a skewed closure (cfg->momentum not normal): every station's
 * family of tables over the skew. */
const ys__kfamily *ys__rotor_families_get(const ys_rotor *rt, double pitch, const ys__kcfg *cfg);

/* The inflow profile at every element (index j * n_azimuth + k): speed
 * ratio u(z)/u(z_h) in s and veer alpha(z) - alpha(z_h) in dalpha, each
 * n_radial * n_azimuth. They do not depend on the yaw, so a case samples
 * its profile once and builds every yaw's field from them. */
void ys__rotor_samples(const ys_rotor *rt, const ys_profile *p, const ys__geom *g, double *s,
                       double *dalpha);
/* ys_rotor_field() and ys_rotor_field_sector() from samples of
 * ys__rotor_samples(): the same values when g is flat (NULL or off). With
 * the geometry the sector BEM's rotor skew is its magnitude and pp_dir
 * (n_azimuth) the cosine of each azimuth from the direction the disk's
 * cross-flow points to, for Pitt-Peters (flat: the signed skew and
 * sin(theta), pp_dir untouched).
 * @retval YS_OK, YS_ERR_NONFINITE */
int ys__rotor_field_at(const ys_rotor *rt, const double *s, const double *dalpha, double yaw,
                       const ys__geom *g, double *field);
int ys__rotor_field_sector_at(const ys_rotor *rt, const double *s, const double *dalpha, double yaw,
                              const ys__geom *g, double *field, double *skew, double *pp_dir);
/* ys_rotor_loads() with the geometry g (NULL: flat): the rotational speed
 * and torque arm of an element Omega r cos(cone), its normal force along
 * the shaft times cos(cone). */
int ys__rotor_loads_g(const ys_rotor *rt, const ys__geom *g, const double *field, double u_hub,
                      double omega, double pitch, const double *a, const double *ap, ys_loads *out);

/* C_L, C_D of station s at angle of attack aoa (rad, any value: wrapped to
 * [-pi, pi) first). */
void ys__station_coeffs(const ys_rotor *rotor, const ys__station *s, double aoa, double *cl,
                        double *cd);

/* ys_rotor_loads_sector with the guesses of the root tables built for
 * `table_pitch` (a node of a pitch grid) while the elements are solved at
 * `pitch`: the tables only start each element's solve, so any table gives
 * the same roots to the solve's tolerance; which one is used decides the
 * last bits, so the caller picks it by a fixed rule. */
int ys__rotor_loads_sector_tp(const ys_rotor *rt, const double *field, double skew, double u_hub,
                              double omega, double pitch, double table_pitch,
                              const ys_bem_options *opt, int skew_model, ys_sector_work *w,
                              ys_loads *out);
/* The same with the geometry g (NULL: flat) and, with it (required then:
 * YS_ERR_INVAL without), the Pitt-Peters
 * directions of ys__rotor_field_sector_at; and, where guess is not NULL,
 * every element's solve started from guess[e] with the slope
 * guess_drho[e] (d phi / d (V_x/V_y)) instead of the root tables'. */
int ys__rotor_loads_sector_g(const ys_rotor *rt, const ys__geom *g, const double *pp_dir,
                             const double *field, double skew, double u_hub, double omega,
                             double pitch, double table_pitch, const double *guess,
                             const double *guess_drho, const ys_bem_options *opt, int skew_model,
                             ys_sector_work *w, ys_loads *out);

/* The last evaluation's root per element (phi, rad) and the slope the
 * kernel's phase one started its solve from (ys__kring.drho_out: the
 * table's or the guess's; NaN where phase one did not run, no table could
 * be had): n_radial * n_azimuth each, ring by ring. */
void ys__sector_work_solution(const ys_sector_work *w, const double **phi, const double **drho);

/* What a sector work keeps of the propeller-brake test (ys__kring.ends):
 * YS__KENDS doubles per element, set where *ok is (for tests). */
const double *ys__sector_work_ends(const ys_sector_work *w, const uint8_t **ok);

/* The rotor's serial: unique among the rotors this process ever made (a
 * key that outlives the rotor without being reused, unlike its address). */
uint64_t ys__rotor_serial(const ys_rotor *rt);

#endif
