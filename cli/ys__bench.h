/* ys__bench.h: what the files of `yawsweep bench` share. bench.c is the
 * verb (its options, the blade-element timings and the work item of the
 * fast and the reference paths), bench_models.c the model comparison and
 * the evidence table, bench_accuracy.c the accuracy study, bench_lookup.c
 * the table lookups. Every figure is printed to stdout. */
#ifndef YS__BENCH_H
#define YS__BENCH_H

#include <stddef.h>

#include "yawsweep/rotor.h"
#include "yawsweep/solve.h"
#include "yawsweep/status.h"
#include "yawsweep/turbine.h"

/* One work item: one (shear, veer) pair (0.2, 20 deg), n_yaw yaws over
 * -30 .. 30 deg x n_gain gains over 0.7 .. 1.3. With `alone`, every point is
 * solved on its own as the paper did: a new case (inflow field, aligned
 * reference solve) per point, nothing reused. The times include the case's
 * aligned reference. @retval YS_OK, or the status of the case that failed */
int ys__bench_item(const ys_turbine *t, ys_rotor *r, const ys_model *model, ys_solver_method method,
                   int alone, size_t n_yaw, size_t n_gain, double *us_per_point /* out */,
                   double *evals_per_point /* out */, double *pr /* out, n_yaw * n_gain */);

/* The turbine `spec` (a path or "builtin") as the model resolves it (its own
 * K_0 where the turbine derives it from the design point), and a rotor at
 * the model's resolution. On failure *t is freed, *r is NULL and d says why.
 * @retval YS_OK, or the status of the step that failed */
int ys__bench_rotor(const char *spec, const ys_model *m, ys_turbine *t /* out */,
                    ys_rotor **r /* out */, ys_diag *d /* out */);

/* ns per blade element of the sector BEM of model m (its closure, its skew
 * correction) over the rotor at shear 0.2, veer and yaw 20 deg, 8 m/s, after
 * a first untimed call that builds the root-table nodes it reads; the
 * residuals evaluated per element in *evals, the fraction of the elements
 * the root tables left to bracketing in *bracketed. NAN if it could not
 * run. */
double ys__bench_element(const ys_turbine *t, ys_rotor *r, const ys_model *m,
                         double *evals /* out */, double *bracketed /* out */);

/* --models: docs/model.md's comparison of the models (bench_models.c). */
void ys__bench_models(const char *spec);
/* --evidence: docs/model.md's evidence table (bench_models.c). */
void ys__bench_evidence(const char *spec);
/* --accuracy: P_r against resolution and solver tolerance (bench_accuracy.c). */
void ys__bench_accuracy(const ys_turbine *t);
/* ns per table lookup, multilinear and cubic, small and million-point
 * tables (bench_lookup.c). */
void ys__bench_lookup(void);

#endif
