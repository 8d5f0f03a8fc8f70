/* yawsweep/rotor.h: the blade-element integrals of docs/model.md on a discretised
 * rotor: inflow components per element, torque and thrust at a rotor speed,
 * and the aligned-rotor momentum (BEM) induction. */
#ifndef YAWSWEEP_ROTOR_H
#define YAWSWEEP_ROTOR_H

#include <stddef.h>

#include "yawsweep/inflow.h"
#include "yawsweep/status.h"
#include "yawsweep/turbine.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default resolution (docs/performance.md, "Accuracy"): n_radial stations
 * of the midpoint rule in s with r = R_hub + (R - R_hub)(1 - cos(pi s))/2
 * (dense at hub and tip), periodic trapezoid rule with n_azimuth
 * equally spaced azimuths. */
#define YS_DEFAULT_N_RADIAL  56
#define YS_DEFAULT_N_AZIMUTH 24
#define YS_MAX_N_RADIAL      4096
#define YS_MAX_N_AZIMUTH     4096

/* A turbine discretised for the integrals: opaque, immutable once created,
 * safe to share between threads. */
typedef struct ys_rotor ys_rotor;

/* Discretises `t` (which must pass ys_turbine_check) at the given resolution.
 * The rotor keeps its own copy of everything it needs.
 * @retval YS_OK, YS_ERR_INVAL (resolution outside [2, YS_MAX_*]),
 *         YS_ERR_NOMEM */
int ys_rotor_create(const ys_turbine *t, size_t n_radial, size_t n_azimuth, ys_rotor **out);

/* The same at the turbine's own blade nodes, as AeroDyn and CCBlade evaluate
 * a blade: loads at every node strictly inside (R_hub, R) (nodes within
 * 1e-3 R of either end are dropped), integrated by the trapezoid rule with
 * zero load at R_hub and R (Ning 2014, CCBlade). This is the convention of
 * the published C_p of such codes; it converges to the integral only as
 * the nodes get dense. @retval YS_OK, YS_ERR_INVAL (fewer than 2 inner
 * nodes), YS_ERR_NOMEM */
int ys_rotor_create_at_nodes(const ys_turbine *t, size_t n_azimuth, ys_rotor **out);

void ys_rotor_destroy(ys_rotor *rotor);

size_t ys_rotor_n_radial(const ys_rotor *rotor);
size_t ys_rotor_n_azimuth(const ys_rotor *rotor);
/* The station radii (m), n_radial values. */
const double *ys_rotor_radii(const ys_rotor *rotor);
double ys_rotor_tip_radius(const ys_rotor *rotor);
double ys_rotor_hub_height(const ys_rotor *rotor);
/* Rotor swept area pi R^2, m^2, and air density, kg/m^3. */
double ys_rotor_area(const ys_rotor *rotor);
double ys_rotor_density(const ys_rotor *rotor);
/* The turbine's below-rated pitch (rad) and nominal gain K_0 (N m/(rad/s)^2). */
double ys_rotor_pitch(const ys_rotor *rotor);
double ys_rotor_gain(const ys_rotor *rotor);
/* The turbine's steady-state controller as the rotor keeps it. */
const ys_controller *ys_rotor_controller(const ys_rotor *rotor);
/* The turbine's operating envelope as the rotor keeps it (0 = unknown):
 * rotor power at rated (W), rated and region-2 minimum rotor speeds (rad/s),
 * design tip-speed ratio. */
void ys_rotor_envelope(const ys_rotor *rotor, double *rated_power, double *rated_speed,
                       double *min_speed, double *tsr_opt);

/* Number of doubles of a field buffer: 3 * n_radial * n_azimuth. */
size_t ys_rotor_field_len(const ys_rotor *rotor);

/* Fills `field` (ys_rotor_field_len doubles, caller-provided) with the
 * normalised inflow of docs/model.md at every element for hub-height yaw
 * misalignment `yaw` (rad) in profile `p`:
 *   ax = (u(z)/u_h) cos(gamma_z sin theta) cos(gamma_z cos theta)
 *   tg = (u(z)/u_h) cos(gamma_z sin theta) sin(gamma_z cos theta)
 * with gamma_z = yaw + alpha(z) - alpha(z_h), z = z_h + r cos theta. These do
 * not depend on rotor speed, so one field serves every speed and gain.
 * @retval YS_OK, YS_ERR_NONFINITE (the profile gave a non-finite value) */
int ys_rotor_field(const ys_rotor *rotor, const ys_profile *p, double yaw, double *field);

/* Rotor loads summed over the blades and averaged over azimuth. */
typedef struct ys_loads {
  double torque;    /* aerodynamic torque about the shaft, N m */
  double thrust;    /* axial force, N */
  double power;     /* torque * omega, W */
  size_t unsolved;  /* sector BEM: elements without a momentum solution, which
                       took their undisturbed inflow (0 for the other models) */
  double induction; /* rotor-averaged axial induction: the area-weighted mean
                       of a over the elements (the induction model's, after
                       any skew redistribution) */
} ys_loads;

/* Loads at rotor speed `omega` (rad/s) and blade pitch `pitch` (rad) for hub
 * speed `u_hub` (m/s), from a field of ys_rotor_field(): U = u(z) (1 - a(r));
 * the tangential speed of an element is omega r (1 + a'(r)) when `ap` is
 * given (BEM mode), omega r otherwise (the paper neglects tangential
 * induction). Never allocates.
 * @retval YS_OK, YS_ERR_NONFINITE */
int ys_rotor_loads(const ys_rotor *rotor, const double *field, double u_hub, double omega,
                   double pitch, const double *a /* n_radial */,
                   const double *ap /* n_radial, NULL if not needed */, ys_loads *out);

/* The momentum balance of a blade element (docs/model.md, section 5.2): how
 * the induction answers the element's loading when its inflow is skewed to
 * the rotor axis by the local misalignment gamma_z. Every closure is applied
 * element by element with the element's own skew; with no skew the first
 * three are the same axial balance, the unified model is not. */
typedef enum ys_momentum_kind {
  YS_MOMENTUM_NORMAL = 0,  /* axial momentum of the rotor-normal inflow, Buhl's branch above
                              a = 0.4 (CCBlade; AeroDyn without its skewed-momentum correction) */
  YS_MOMENTUM_GLAUERT = 1, /* Glauert's skewed momentum k (1-a)^2 = a sqrt((1-a)^2 + tan^2 gamma_z)
                              with AeroDyn's high-thrust continuation (SkewMomCorr) */
  YS_MOMENTUM_HECK = 2,    /* the yaw-misaligned actuator disk of Heck, Johlas and Howland
                              (J. Fluid Mech. 2023): C_T = 4a(1-a)/(1 + (1-a)^2 sin^2 gamma_z/4),
                              continued above a = 0.4 as Buhl's branch */
  YS_MOMENTUM_UNIFIED = 3  /* the unified momentum model of Liew, Heck and Howland (Nature
                              Communications 2024): the yawed disk with the near-wake pressure,
                              valid from negative to very high thrust */
} ys_momentum_kind;
#define YS_MOMENTUM_COUNT 4

/* Switches of the blade-element momentum solution (both BEM models). */
typedef struct ys_bem_options {
  int drag;       /* 1: C_D enters the induction (CCBlade's useCd); default 1 */
  int tip_loss;   /* 1: Prandtl tip loss; default 1 */
  int hub_loss;   /* 1: Prandtl hub loss; default 1 */
  int tangential; /* 1: tangential induction a' (wake rotation); default 1 */
  int momentum;   /* ys_momentum_kind; default YS_MOMENTUM_NORMAL */
} ys_bem_options;

/* The name of a closure: "normal", "glauert", "heck", "unified"; NULL for
 * any other value. */
const char *ys_momentum_name(int kind);
/* The closure of that name, or -1. */
int ys_momentum_by_name(const char *name);

/* The momentum balance of a uniform actuator disk with the closure `kind`,
 * no tip or hub loss: the rotor-normal induction a (the normal velocity at
 * the disk is (1 - a) U cos(yaw)) for the disk's own thrust coefficient
 * ct_prime = T / (1/2 rho A [(1 - a) U cos(yaw)]^2), and the thrust
 * coefficient on the free stream ct = ct_prime (1 - a)^2 cos^2(yaw). This is
 * what the sector BEM applies at every element, with 4 k = ct_prime (Ning's
 * loading k, docs/model.md 5.1) and yaw the element's own misalignment. For
 * the unified model `exact` = 1 solves its five equations (Liew et al. 2024)
 * for this point; 0 gives the interpolated form the elements use.
 * @retval YS_OK, YS_ERR_INVAL (unknown kind, ct_prime < 0 or not finite, |yaw| >= 90 deg),
 *         YS_ERR_SOLVER (the unified model's equations did not converge) */
int ys_momentum_disk(int kind, double ct_prime, double yaw /* rad */, int exact,
                     double *a /* out */, double *ct /* out, NULL if not needed */);

void ys_bem_options_default(ys_bem_options *o);

/* Classic blade-element momentum solution of the aligned rotor in uniform
 * inflow at tip-speed ratio `tsr` and pitch `pitch` (rad): one residual in the
 * inflow angle per station (Ning 2014, the CCBlade method), Prandtl tip and
 * hub loss, Buhl's high-induction correction, drag included, each as `opt`
 * says (NULL: all on). a (out): axial induction per station; ap (out, NULL
 * if not needed): tangential induction.
 * @retval YS_OK, YS_ERR_INVAL, YS_ERR_NO_ROOT, YS_ERR_NONFINITE, YS_ERR_NOMEM */
int ys_rotor_bem(const ys_rotor *rotor, double tsr, double pitch,
                 const ys_bem_options *opt /* NULL: defaults */, double *a /* out */,
                 double *ap /* out, NULL if not needed */);

/* Skewed-wake corrections of the sector BEM, combinable as bits. The skewed
 * momentum balances are the closures above (ys_bem_options.momentum). */
typedef enum ys_skew_model {
  YS_SKEW_NONE = 0,
  YS_SKEW_PITT_PETERS = 1 /* AeroDyn v15 Skew_Mod = 1: Pitt-Peters redistribution of a
                             over azimuth, a <- a [1 + 15 pi/32 (r/R) tan(chi/2) sin theta] */
} ys_skew_model;

/* Fills `field` (ys_rotor_field_len doubles) with the inflow the sector BEM
 * needs, normalised by u_h, at every element for hub-height yaw `yaw` (rad):
 *   x = (u(z)/u_h) cos(gamma_z)               (normal to the rotor)
 *   y = (u(z)/u_h) sin(gamma_z) cos(theta)    (cross-flow along the blade's motion)
 *   s = sin^2(gamma_z)                        (the element's skew, for the closures)
 * so that V_x = u_h x and V_y = Omega r - u_h y. `skew` (out, NULL if not
 * needed) gets the wake skew angle chi_0, rad: the angle between the rotor
 * axis and the area-averaged wind, atan2(<u sin gamma_z>, <u cos gamma_z>).
 * @retval YS_OK, YS_ERR_NONFINITE */
int ys_rotor_field_sector(const ys_rotor *rotor, const ys_profile *p, double yaw, double *field,
                          double *skew /* out, NULL if not needed */);

/* Scratch of the sector BEM (one per thread): the root solver and the last
 * solution per element. */
typedef struct ys_sector_work ys_sector_work;
/* @retval YS_OK, YS_ERR_NOMEM */
int ys_sector_work_create(const ys_rotor *rotor, ys_sector_work **out);
void ys_sector_work_destroy(ys_sector_work *w);
/* The axial (and, via ap, tangential) induction of every element in the
 * last ys_rotor_loads_sector() call, index j * n_azimuth + k, after the
 * skew redistribution. */
const double *ys_sector_work_induction(const ys_sector_work *w,
                                       const double **ap /* out, NULL if not needed */);
/* Residual evaluations of the momentum solves since creation. */
size_t ys_sector_work_evaluations(const ys_sector_work *w);
/* Element solves since creation (*solved) and how many of them the
 * kernels left to the bracketing solver (the return value). */
size_t ys_sector_work_bracketed(const ys_sector_work *w,
                                size_t *solved /* out, NULL if not needed */);

/* Loads of the sector BEM at rotor speed `omega` (rad/s) and pitch (rad) for
 * a field of ys_rotor_field_sector() and its skew angle: at every element and
 * azimuth, Ning's residual with V_x, V_y of that element, the skew model's
 * corrections, then W and phi from the induced velocities. The first call
 * for a pitch and set of options builds the rotor's solution tables (kept by
 * the rotor, shared by every thread); later calls never allocate.
 * @retval YS_OK, YS_ERR_NONFINITE, YS_ERR_MAXEVAL */
int ys_rotor_loads_sector(const ys_rotor *rotor, const double *field, double skew, double u_hub,
                          double omega, double pitch, const ys_bem_options *opt,
                          int skew_model /* YS_SKEW_* bits */, ys_sector_work *w, ys_loads *out);

/* The blade-element kernel this process runs: "generic", "avx2" or
 * "avx512" (the widest the CPU has, or $YAWSWEEP_KERNEL). Every kernel gives
 * the same bits. */
const char *ys_kernel_name(void);
/* 1 when this CPU runs the kernel `name` ("generic" always). */
int ys_kernel_available(const char *name);
/* Makes the process use the kernel `name` from now on (benchmarks and tests
 * compare them; every kernel gives the same bits). Not to be called while
 * other threads compute.
 * @retval YS_OK, YS_ERR_INVAL (not a kernel this CPU runs) */
int ys_kernel_use(const char *name);
/* The value of $YAWSWEEP_KERNEL when this CPU does not run that kernel (the
 * process then runs "generic"), for the program to say so; NULL when
 * the variable is unset or names a kernel this CPU runs. */
const char *ys_kernel_refused(void);

/* ---- The host-shared cache of the sector BEM's root tables ----
 * (docs/performance.md, "Root tables shared by a host's workers"). Off
 * unless turned on: then every rotor slot (a pitch and a set of momentum
 * options) the process builds reads the chunks of its tables that another
 * process of the host, or an earlier run, built, from one file per slot in
 * `dir`, and writes those it builds. A file is named by the SHA-256 of
 * everything the chunks' bits depend on (the stations' constants and
 * polars, the options, the closure's table, the floating-point
 * environment, the table's layout and this library's binary); its header
 * is verified when it is opened and every chunk's checksum when the
 * process first uses it, so a stale, foreign or damaged file is not used.
 * The tables are the arrays of the files' shared mappings; they are the
 * same bits with and without the cache. */

/* What the cache did in this process (every field counts chunks of
 * YS__KCHUNK nodes of one station's table, unless said). */
typedef struct ys_table_cache_stats {
  uint64_t built;      /* chunks this process built (with the cache on or off) */
  uint64_t read;       /* chunks read from the cache instead */
  uint64_t written;    /* chunks built here and written to the cache */
  uint64_t rejected;   /* chunks there that failed their check (then built) */
  uint64_t full;       /* chunks not written: the budget or the file system is full */
  uint64_t files;      /* slot files opened */
  uint64_t replaced;   /* slot files found stale or foreign, replaced */
  uint64_t evicted;    /* slot files removed to stay within the budget */
  uint64_t refused;    /* slots built without the cache (a file could not be used) */
  uint64_t deferred;   /* chunks left for later: another process was building them */
  uint64_t privatized; /* slots that became this process's own (the file or budget full) */
} ys_table_cache_stats;

/* Turns the cache on in `dir` (made with its parents, mode 0700, if missing; it must be a
 * directory owned by this user that no one else can write), at most
 * `max_bytes` of files (0: a quarter of the file system);
 * dir NULL turns it off. Rotor slots made from now on follow the setting.
 * @retval YS_OK, YS_ERR_IO (dir unusable: the cache stays off; why says
 *         why, when why_size > 0), YS_ERR_INVAL */
int ys_table_cache_use(const char *dir, uint64_t max_bytes, char *why, size_t why_size);
/* The default folder into buf: $YAWSWEEP_TABLE_CACHE when set, else
 * /dev/shm/yawsweep-UID (host memory, gone at reboot); NULL when
 * $YAWSWEEP_TABLE_CACHE is "off" (the programs then leave the cache off). */
const char *ys_table_cache_default_dir(char *buf, size_t n);
/* The process's totals since it started. */
void ys_table_cache_get_stats(ys_table_cache_stats *out);
/* The budget now in use: the folder ("" when off) and its bytes. */
uint64_t ys_table_cache_budget(char *dir, size_t n);

#ifdef __cplusplus
}
#endif
#endif
