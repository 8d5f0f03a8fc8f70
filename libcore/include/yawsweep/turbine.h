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
  size_t n_nodes;
  double *node_r;     /* m, strictly increasing, within [r_hub, r_tip] */
  double *node_chord; /* m, > 0 */
  double *node_twist; /* rad, positive towards feather */
  size_t *node_polar; /* index into polars */
  size_t n_polars;
  ys_polar *polars;
} ys_turbine;

/* Allocates the node arrays (n_nodes) and the polar array (n_polars, each
 * polar empty). @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL */
int ys_turbine_alloc(ys_turbine *t, size_t n_nodes, size_t n_polars);

/* Frees everything and zeroes the struct; NULL is allowed. */
void ys_turbine_free(ys_turbine *t);

/* Deep copy. @retval YS_OK, YS_ERR_NOMEM */
int ys_turbine_copy(ys_turbine *dst, const ys_turbine *src);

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

/* Loads a turbine YAML file (see README "Turbine files"): inline data, or
 * paths relative to the YAML to OpenFAST files (aerodyn:, elastodyn:,
 * discon: or servodyn:); inline keys override file values. The result is
 * checked with ys_turbine_check().
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM, YS_ERR_UNSUPPORTED (ServoDyn VSContrl != 1, AeroDyn
 *         InCol_* other than 1, 2, 3), YS_ERR_MISMATCH (ElastoDyn GBRatio
 *         against DISCON WE_GearboxRatio), YS_ERR_NOT_FOUND (unknown airfoil
 *         name); `d` names file, line and field. */
int ys_turbine_load_yaml(const char *path, ys_turbine *out, ys_diag *d);

/* "builtin" gives the built-in turbine, anything else is a YAML path. */
int ys_turbine_load(const char *spec, ys_turbine *out, ys_diag *d);

#ifdef __cplusplus
}
#endif
#endif
