/* yawsweep/inflow.h: vertical profiles of wind speed and direction over the
 * rotor: power-law shear with linear veer, the Ekman layer, and measured
 * (e.g. profiling LiDAR) profiles interpolated in height. */
#ifndef YAWSWEEP_INFLOW_H
#define YAWSWEEP_INFLOW_H

#include <stddef.h>

#include "yawsweep/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ys_profile_kind {
  YS_PROFILE_POWER_LAW = 0, /* u = u_h (z/z_h)^shear, linear veer */
  YS_PROFILE_EKMAN = 1,     /* neutral Ekman layer, constant eddy viscosity */
  YS_PROFILE_MEASURED = 2   /* table of (z, speed, direction) */
} ys_profile_kind;

/* A profile. Plain value struct; a measured profile owns its arrays (release
 * with ys_profile_free()). Evaluation gives speed relative to hub height and
 * direction relative to hub height, so the profile is independent of the hub
 * wind speed, which the model settings carry.
 *
 * Conventions (MODEL.md): direction alpha in the meteorological sense (0 =
 * north, clockwise positive); veer = alpha(z_h + R) - alpha(z_h - R) > 0 is
 * veering (clockwise with height). */
typedef struct ys_profile {
  ys_profile_kind kind;
  /* power law */
  double shear; /* alpha_v, - */
  double veer;  /* Delta_alpha across the rotor diameter, rad, linear in z */
  /* Ekman: u = G (1 - e^{-z/d} cos(z/d)), v = G e^{-z/d} sin(z/d),
   * d = sqrt(2 nu_t / f_c), f_c = 2 Omega_earth sin(latitude). */
  double ekman_nu_t;     /* eddy viscosity, m^2/s (paper: 2) */
  double ekman_latitude; /* rad (paper: 25 deg N; negative = southern) */
  /* measured: n gates, z strictly increasing; direction unwrapped so that
   * consecutive gates differ by the shortest rotation */
  size_t n;
  double *z;     /* m above ground */
  double *speed; /* m/s, > 0 */
  double *dir;   /* rad, meteorological */
  char source[512]; /* file it came from */
} ys_profile;

/* Rule outside the measured range (documented in README): speed and direction
 * are held at the nearest gate's value (constant extrapolation). */

/* Power-law shear with linear veer. veer in rad. */
ys_profile ys_profile_power_law(double shear, double veer);

/* Ekman layer with the paper's defaults when nu_t <= 0 (2 m^2/s) or
 * latitude == 0 is passed explicitly as NAN (25 deg N). */
ys_profile ys_profile_ekman(double nu_t, double latitude);

/* Frees a measured profile's arrays; other kinds hold none. NULL allowed. */
void ys_profile_free(ys_profile *p);

/* Deep copy. @retval YS_OK, YS_ERR_NOMEM */
int ys_profile_copy(ys_profile *dst, const ys_profile *src);

/* Loads a CSV with a header row naming the columns height (m), speed (m/s)
 * and direction (deg) in any order (extra columns ignored; '#' comments).
 * Rows must be finite, speeds positive, heights strictly increasing after
 * sorting is NOT done: they must be given in increasing order.
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM; `d` names file, line and column. */
int ys_profile_load_csv(const char *path, ys_profile *out, ys_diag *d);

/* Checks a profile's parameters (finite, speed > 0, |veer| < pi, ...).
 * @retval YS_OK, YS_ERR_RANGE, YS_ERR_NONFINITE */
int ys_profile_check(const ys_profile *p, const char *where, ys_diag *d);

/* At height z (m): speed ratio u(z)/u(z_h) and direction offset
 * alpha(z) - alpha(z_h) (rad), for a rotor of radius `radius` at hub height
 * z_hub (the linear veer is defined across z_hub +- radius). */
void ys_profile_eval(const ys_profile *p, double z_hub, double radius, double z,
                     double *speed_ratio, double *dir_offset);

/* Shear exponent by least squares of log u against log z over the rotor
 * heights [z_hub - radius, z_hub + radius] (the paper's definition). For a
 * measured profile the gates inside that range are used (at least 2 needed);
 * other kinds are sampled at 21 heights.
 * @retval YS_OK, YS_ERR_RANGE (fewer than 2 gates in range) */
int ys_profile_fit_shear(const ys_profile *p, double z_hub, double radius,
                         double *shear /* out */);

/* Veer across the rotor alpha(z_h + R) - alpha(z_h - R), rad, shortest
 * rotation (the paper's Eq. for Delta alpha). */
double ys_profile_veer(const ys_profile *p, double z_hub, double radius);

#ifdef __cplusplus
}
#endif
#endif
