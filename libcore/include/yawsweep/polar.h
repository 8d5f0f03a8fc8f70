/* yawsweep/polar.h: airfoil lift and drag tables, C_L(aoa) and C_D(aoa). */
#ifndef YAWSWEEP_POLAR_H
#define YAWSWEEP_POLAR_H

#include <stddef.h>

#include "yawsweep/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One static polar. Angles in radians inside the library (files hold degrees).
 * `alpha` is strictly increasing and finite; a full polar covers [-pi, pi].
 * Between table points C_L and C_D are linear in alpha (as AeroDyn's
 * InterpOrd=1). Outside the table the end values are held: a table that does
 * not span [-pi, pi] is accepted only if the loader was told so. */
typedef struct ys_polar {
  char name[64];
  size_t n;
  double *alpha; /* rad, n values */
  double *cl;    /* -, n values */
  double *cd;    /* -, n values */
} ys_polar;

/* Allocates the three arrays of length n (zeroed). p->name is left as is.
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL (n < 2) */
int ys_polar_alloc(ys_polar *p, size_t n);

/* Frees the arrays and zeroes the struct; NULL is allowed. */
void ys_polar_free(ys_polar *p);

/* Deep copy. @retval YS_OK, YS_ERR_NOMEM */
int ys_polar_copy(ys_polar *dst, const ys_polar *src);

/* Checks n >= 2, every value finite, alpha strictly increasing, cd >= 0.
 * `where` names the input in the diagnostic.
 * @retval YS_OK, YS_ERR_RANGE, YS_ERR_NONFINITE */
int ys_polar_check(const ys_polar *p, const char *where, ys_diag *d);

/* Reads an OpenFAST AirfoilInfo v1.x file (first table only; NumAlf rows of
 * alpha(deg) Cl Cd [Cm ...]). Lines starting with '!' are comments, the
 * '@"coords" NumCoords' line is skipped.
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM; `d` names file, line and field. */
int ys_polar_load_airfoilinfo(const char *path, ys_polar *out, ys_diag *d);

/* C_L and C_D at aoa (rad), linear between points, end values held outside. */
void ys_polar_eval(const ys_polar *p, double aoa, double *cl, double *cd);

#ifdef __cplusplus
}
#endif
#endif
