/* yawsweep/turbine.h: a turbine's rotor geometry, airfoils and the nominal
 * Region-2 torque gain; the built-in default and the YAML/OpenFAST loaders. */
#ifndef YAWSWEEP_TURBINE_H
#define YAWSWEEP_TURBINE_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/polar.h"
#include "yawsweep/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A file a turbine was read from: the path as the loader opened it (an
 * OpenFAST deck's files joined to the folder of the file naming them) and
 * the SHA-256 of the bytes it read, 64 lowercase hex digits, as sha256sum
 * prints it. */
#define YS_SOURCE_PATH_LEN 512
typedef struct ys_source {
  char path[YS_SOURCE_PATH_LEN];
  char sha256[65];
} ys_source;
/* At most this many files for one turbine (an OpenFAST deck with one
 * airfoil file per station is below 100). */
#define YS_SOURCES_MAX 1024

/* Checks one source: a path of 1 to YS_SOURCE_PATH_LEN - 1 bytes with no
 * control character, and 64 lowercase hex digits. `where` names the input,
 * `field` the list it is in.
 * @retval YS_OK, YS_ERR_INVAL (d names the entry and what is wrong) */
int ys_source_check(const ys_source *s, size_t index, const char *where, const char *field,
                    ys_diag *d);

/* A turbine as the model needs it. Plain value struct owning its arrays;
 * release with ys_turbine_free(). SI units, angles in radians.
 *
 * Blade data sit at `n_nodes` radial nodes r[i] measured from the rotor apex
 * (AeroDyn: r = HubRad + BlSpn). Between nodes chord and twist are linear in r;
 * C_L, C_D at a radius between two nodes are the r-weighted blend of the two
 * nodes' polars at the same angle of attack. */
typedef struct ys_turbine {
  char name[128];
  char source[512];     /* where it came from: "builtin" or the YAML path */
  int n_blades;         /* B */
  double r_tip;         /* R, m, apex to tip */
  double r_hub;         /* R_hub, m, apex to blade root */
  double z_hub;         /* hub height above ground, m */
  double rho;           /* air density, kg/m^3 */
  double gearbox_ratio; /* N, -, informational (K is already low-speed side) */
  double k0;            /* nominal Region-2 gain K_0, low-speed shaft,
                           N m/(rad/s)^2: T_c = K_0 Omega^2 */
  double pitch;         /* blade pitch below rated, rad */
  double precone;       /* rad, read but not used by the model (the paper's
                           model has no cone or tilt) */
  double tilt;          /* rad, read but not used */
  /* Operating envelope, 0 where unknown (then the flags that need it are
   * never raised). Low-speed shaft, aerodynamic side. */
  double rated_power; /* W: rotor power at rated (generator input), > 0 */
  double rated_speed; /* rad/s: rotor speed at rated, the top of region 2 */
  double min_speed;   /* rad/s: the bottom of region 2 (region 1.5 below) */
  double tsr_opt;     /* the design (power-optimal) tip-speed ratio, > 0 */
  /* The rest of the steady-state controller, for regions 1.5 to 3
   * (docs/model.md, "The turbine's controller"); low-speed shaft, SI; 0
   * where unknown (ys_turbine_controller says what follows from the rest). */
  double gen_efficiency; /* electrical over mechanical power, (0, 1] (VS_GenEff) */
  double rated_torque;   /* N m: the generator torque at rated (VS_RtTq x N) */
  double pitch_speed;    /* rad/s: the pitch controller's reference speed (PC_RefSpd / N) */
  double max_pitch;      /* rad: the highest pitch (PC_MaxPit); 0 = 90 deg */
  int const_power;       /* above rated: 1 constant power, 0 constant torque (VS_ConstPower) */
  double cut_out;        /* m/s: hub wind speed above which the turbine stops */
  /* The minimum-pitch schedule over the hub wind speed (ROSCO's peak
   * shaving, PS_WindSpeeds and PS_BldPitchMin), ps_n points, wind speeds
   * strictly increasing; ps_n = 0: none. */
  size_t ps_n;
#define YS_PS_MAX 128
  double ps_wind[YS_PS_MAX];  /* m/s */
  double ps_pitch[YS_PS_MAX]; /* rad */
  /* K_0 from the optimal tip-speed ratio instead of a given gain: set by
   * the loader when the controller tracks a tip-speed ratio (ROSCO
   * VS_ControlMode 2) or the YAML says gain: from_tsr; ys_turbine_resolve()
   * then sets K_0 = 1/2 rho pi R^5 C_p(lambda*) / lambda*^3 at the rotor's
   * optimum lambda* with the model's C_p there, sets tsr_opt = lambda*, and
   * clears it. */
  int k0_from_tsr;
  char k0_source[256]; /* where K_0 came from, "file:line: key" or a sentence */
  char notice[512];    /* a note for the user about the loaded data ("" = none),
                          "file:line: key: message", e.g. a controller mode */
  size_t n_nodes;
  double *node_r;     /* m, strictly increasing, within [r_hub, r_tip] */
  double *node_chord; /* m, > 0 */
  double *node_twist; /* rad, positive towards feather */
  size_t *node_polar; /* index into polars */
  /* The blade's curvature (docs/model.md, "Rotor geometry"): the offsets of
   * its aerodynamic centre from the straight pitch axis at each node, m,
   * linear between nodes; 0 for a straight blade. node_prebend is out of
   * the rotor plane, positive downwind (AeroDyn BlCrvAC, windIO
   * reference_axis.x, CCBlade precurve); node_sweep in the plane, positive
   * opposite the direction of rotation (BlSwpAC, reference_axis.y,
   * presweep). Allocated with the nodes (zeros). */
  double *node_prebend;
  double *node_sweep;
  /* The local curvature angle the file states at each node, rad, positive
   * with the tip downwind (AeroDyn BlCrvAng): NULL for the rule of CCBlade
   * (windIO, the YAML rows), where the element's lean follows the
   * prebend's slope and the loads run along the curved axis; given, the
   * lean is this angle and the loads run along the straight span, as
   * AeroDyn has them. */
  double *node_crvang;
  size_t n_polars;
  ys_polar *polars;
  /* The files it was read from, in the order the loader read them (the
   * file named first), each once; 0 and NULL for the built-in turbine.
   * Owned. Not part of ys_turbine_hash(): the same numbers from files
   * elsewhere are the same turbine. */
  size_t n_sources;
  ys_source *sources;
} ys_turbine;

/* The steady-state controller the model runs (docs/model.md, "The
 * turbine's controller"), derived from a turbine: every speed and torque
 * on the low-speed shaft. `full` is 1 when the turbine gives what regions
 * 1.5 to 3 need (a rated speed and a rated torque or power); the values
 * are 0 where neither the turbine nor a rule gives them. */
typedef struct ys_controller {
  int full;
  double min_speed;      /* rad/s, region 1.5 holds it (0: no region 1.5) */
  double rated_speed;    /* rad/s, the torque loop's reference speed (region 2.5) */
  double pitch_speed;    /* rad/s, the pitch loop's (region 3); rated_speed when not given */
  double rated_torque;   /* N m; rated_power / rated_speed when not given */
  double rated_power;    /* W mechanical; rated_torque x rated_speed when not given */
  double gen_efficiency; /* 1 when not given */
  double fine_pitch;     /* rad, the below-rated pitch (the turbine's pitch) */
  double max_pitch;      /* rad, 90 deg when not given */
  int const_power;
  double cut_out; /* m/s, 0: none given */
  size_t ps_n;
  const double *ps_wind, *ps_pitch; /* the turbine's arrays (or the rotor's copy) */
} ys_controller;

/* The controller of a turbine (pointers into *t, which must outlive it). */
void ys_turbine_controller(const ys_turbine *t, ys_controller *out);

/* The lowest pitch the controller commands at hub wind speed u: the fine
 * pitch, or the minimum-pitch schedule where it is higher (linear between
 * its points, held beyond its ends) when `peak_shaving` is on. */
double ys_controller_min_pitch(const ys_controller *c, double u, int peak_shaving);

/* The torque the generator holds in region 3 at the pitch loop's speed:
 * rated torque, or rated power over that speed with constant power. */
double ys_controller_region3_torque(const ys_controller *c);

/* Allocates the node arrays (n_nodes) and the polar array (n_polars, each
 * polar empty). @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL */
int ys_turbine_alloc(ys_turbine *t, size_t n_nodes, size_t n_polars);

/* Frees everything and zeroes the struct; NULL is allowed. */
void ys_turbine_free(ys_turbine *t);

/* Deep copy. @retval YS_OK, YS_ERR_NOMEM */
int ys_turbine_copy(ys_turbine *dst, const ys_turbine *src);

/* 1 when the blade has prebend, sweep or a curvature angle at some node. */
int ys_turbine_curved(const ys_turbine *t);

/* The swept radius, m: R without the full geometry; with it, the tip's
 * distance from the shaft, R cos(cone) + x(R) sin(cone) (cone with the
 * tips upwind, x the prebend at R; docs/model.md, "Rotor geometry"). */
double ys_turbine_swept_radius(const ys_turbine *t, int full_geometry);

/* Checks every field: finite, B >= 1, 0 <= r_hub < r_tip, z_hub > r_tip,
 * rho > 0, k0 > 0, nodes strictly increasing inside [r_hub, r_tip], chord > 0,
 * polar indices valid, each polar valid. `where` names the input.
 * @retval YS_OK, YS_ERR_RANGE, YS_ERR_NONFINITE, YS_ERR_INVAL */
int ys_turbine_check(const ys_turbine *t, const char *where, ys_diag *d);

/* FNV-1a 64-bit hash of every number the model uses (geometry, gain, polars),
 * so that tables and journals can tell two turbines apart. */
uint64_t ys_turbine_hash(const ys_turbine *t);

/* The project's own built-in 5 MW-class turbine (see builtin.c for how it was
 * designed; docs/builtin-turbine.md). @retval YS_OK, YS_ERR_NOMEM,
 * YS_ERR_INVAL (out is NULL) */
int ys_turbine_builtin(ys_turbine *out);

/* Loads a turbine YAML file (see docs/files.md): inline data, or
 * paths relative to the YAML to OpenFAST files (aerodyn:, elastodyn:,
 * discon: or servodyn:); inline keys override file values. The result is
 * checked with ys_turbine_check().
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM, YS_ERR_UNSUPPORTED (ServoDyn VSContrl != 1, AeroDyn
 *         InCol_* other than 1, 2, 3), YS_ERR_MISMATCH (ElastoDyn GBRatio
 *         against DISCON WE_GearboxRatio), YS_ERR_NOT_FOUND (unknown airfoil
 *         name); `d` names file, line and field. */
int ys_turbine_load_yaml(const char *path, ys_turbine *out, ys_diag *d);

/* Loads a turbine from an OpenFAST deck's primary input file (the .fst,
 * OpenFAST 3.x and 4.x): ElastoDyn (EDFile), AeroDyn (AeroFile, when
 * CompAero is 2), ServoDyn (ServoFile, when CompServo is 1) and, when
 * ServoDyn's VSContrl is 5, the controller's DLL_InFile as a ROSCO
 * DISCON.IN; every path relative to the file that names it, as OpenFAST
 * reads them. AeroDyn's AirDens "default" is the .fst's AirDens. The same
 * as a turbine YAML holding only `fst: path` (docs/files.md).
 * @retval as ys_turbine_load_yaml() */
int ys_turbine_load_fst(const char *path, ys_turbine *out, ys_diag *d);

/* Where a loaded turbine's values came from: one row per turbine YAML key
 * (the names of docs/files.md: "tip_radius", "gain", ...) that a file or
 * the YAML gave, "file:line: key" in `from`; and one row per file read
 * ("fst", "elastodyn", "aerodyn", "servodyn", "discon") with its path and
 * who named it. Keys without a row took the model's default or were not
 * given. */
#define YS_TURBINE_ORIGINS_MAX 48
typedef struct ys_turbine_origins {
  size_t n;
  struct ys_turbine_origin {
    char key[32];
    char from[640];
  } row[YS_TURBINE_ORIGINS_MAX];
} ys_turbine_origins;

/* The row of `key`, or NULL. */
const char *ys_turbine_origin(const ys_turbine_origins *o, const char *key);

/* "builtin" gives the built-in turbine, a path ending in ".fst" (any case)
 * an OpenFAST deck (ys_turbine_load_fst), anything else a turbine YAML. */
int ys_turbine_load(const char *spec, ys_turbine *out, ys_diag *d);

/* ys_turbine_load() that also says where each value came from (`from`
 * NULL if not needed; the built-in turbine has no rows). */
int ys_turbine_load_traced(const char *spec, ys_turbine *out, ys_turbine_origins *from, ys_diag *d);

/* A rotor's power-optimal operating point in uniform aligned inflow with the
 * model's induction and the turbine's (or the model's) pitch: the tip-speed
 * ratio in [1, 25] that maximises C_p (a scan in steps of 0.25, refined with
 * NLopt), and that C_p. Also C_p at a given tip-speed ratio. The rotor
 * needs only a few azimuths (the inflow is axisymmetric).
 * @retval YS_OK, YS_ERR_NONFINITE, YS_ERR_NO_ROOT, YS_ERR_NOMEM, YS_ERR_SOLVER */
struct ys_model;
int ys_turbine_optimum(const ys_turbine *t, const struct ys_model *m, double *tsr_opt /* out */,
                       double *cp_opt /* out */);
int ys_turbine_cp_at(const ys_turbine *t, const struct ys_model *m, double tsr,
                     double *cp /* out */);

/* Completes a loaded turbine for a model: K_0 from the rotor's optimal
 * tip-speed ratio lambda* when k0_from_tsr is set (C_p is the model's, so the
 * model's aligned rotor runs at lambda* in uniform inflow); tsr_opt from
 * lambda* when unknown; and a plausibility check of the model's aligned
 * operating point in uniform inflow at K_0 against that optimum.
 * The optimum is always found with momentum theory (the axisymmetric BEM
 * with the model's switches), since a model without momentum has none. `notice` (NULL if not
 * needed) gets a warning, naming the file and key K_0 came from, when the
 * aligned tip-speed ratio is more than 30 % from the optimum or its C_p
 * below 85 % of the optimum's (e.g. a generator-side gain given as K_0); its
 * msg is "" otherwise. @retval YS_OK, YS_ERR_RANGE (no C_p at lambda*; d
 * says so), or ys_turbine_optimum's failures */
int ys_turbine_resolve(ys_turbine *t, const struct ys_model *m, ys_diag *d,
                       ys_diag *notice /* NULL if not needed */);

#ifdef __cplusplus
}
#endif
#endif
