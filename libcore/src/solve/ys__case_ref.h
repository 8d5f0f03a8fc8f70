/* ys__case_ref.h: a ys_case whose aligned reference is given instead of
 * solved (case_ref.c), for sweeps of a yaw sub-range (sweep.c,
 * yawsweep/sweep.h). Not part of the public API. */
#ifndef YS__CASE_REF_H
#define YS__CASE_REF_H

#include "yawsweep/solve.h"
#include "yawsweep/table.h"

/* Sets the aligned reference of c (fresh from ys__case_new()) from `ref`
 * (a solved reference cell as a sweep made it: omega, power, torque,
 * thrust and flags) instead of solving it, exactly where ys_case_create()
 * puts a solved one: the yawed points it computes are bit for bit those of
 * a case that solved the same reference.
 * @retval YS_OK, YS_ERR_INVAL (ref not solved, or its speed or loads are not
 *         finite, or the speed is not positive) */
int ys__case_set_reference(ys_case *c, const ys_cell *ref);

/* The case ys_case_create() makes, with the canonical case cc of the same
 * profile (ys__scale.h; borrowed, must outlive it; NULL: none) and the
 * reference `ref` (NULL: none): the aligned state scaled from cc where it
 * is in region 2 at m's wind speed (ref is then not read: a sweep made it
 * by this rule, the same bits), else taken from ref, else solved.
 * @retval as ys_case_create(), YS_ERR_INVAL (a bad ref) */
int ys__case_create_canon(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                          ys_case *cc, const ys_cell *ref, ys_case **out, ys_solve_info *ref_info);

/* 1 if c's aligned state, and its points where they stay in region 2, are
 * scaled from its canonical case. */
int ys__case_scaled(const ys_case *c);

/* 1 if c's yawed points are decided from its canonical case: its yawed
 * states in region 2 scaled from it, the others held where it puts them
 * (after ys__case_point_own()). */
int ys__case_canon(const ys_case *c);

/* ys_case_point() of a case with ys__case_canon(), the part made at c's
 * own wind speed before any canonical point: 1 (*rc and *out set) where
 * the point is decided there (region 3 by the torque at the pitch loop's
 * speed where the aligned state is past region 2, the test
 * ys__control_state() makes first; a bad yaw or gain; a failure of that
 * test), 0 where the canonical point decides (ys__case_point_from()). */
int ys__case_point_own(ys_case *c, double yaw, double gain, ys_point *out, int *rc);

/* ys_case_point() of a case with ys__case_canon() where
 * ys__case_point_own() gave 0, given the canonical point cp of (yaw, gain)
 * (ys_case_point() of the canonical case, status cst): the yawed state
 * scaled where the canonical solve puts it in region 2 at c's wind speed
 * (*scaled = 1; the ratios the canonical point's where the aligned state
 * is scaled too, else taken against c's own), else solved at c's wind
 * speed (held below or above the law without a search for the balance
 * where the canonical solve puts it there). */
int ys__case_point_from(ys_case *c, double yaw, double gain, int cst, const ys_point *cp,
                        ys_point *out, int *scaled);

#endif
