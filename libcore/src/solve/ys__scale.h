/* ys__scale.h: region-2 states scaled from one wind speed to another
 * (scale.c, docs/model.md "One solve for every wind speed of region 2").
 * Not part of the public API.
 *
 * Under T = K Omega^2 at a fixed pitch the torque balance has no wind speed
 * in it once the speeds are divided by U: the aerodynamic torque is
 * U^2 f(Omega R / U), the generator's K Omega^2, so the tip-speed ratio of
 * the balance, C_p, C_t, the induction and every ratio of a point are the
 * same at every U (the model has no Reynolds number), and the speed scales
 * as U, torque and thrust as U^2, power as U^3. A sweep therefore solves the
 * region-2 law once, at YS__CANON_WIND_SPEED (the canonical case), and takes
 * a point's cells at wind speed U from it wherever the point's controller is
 * in region 2 at U (both its aligned and its yawed state); everywhere else
 * it solves at U. Which of the two holds is decided from the canonical
 * solution alone, so a cell's bits depend only on its own coordinates. */
#ifndef YS__SCALE_H
#define YS__SCALE_H

#include <stdint.h>

#include "yawsweep/solve.h"

/* The wind speed of the canonical case, m/s. A model at exactly this speed
 * is solved directly (the canonical case is that solve). */
#define YS__CANON_WIND_SPEED 8.0

/* 1 if the points of model m (at its u_hub) may come from the canonical
 * case: the torque law (not a prescribed speed), a wind speed other than
 * the canonical one, and under the full controller the fine pitch as the
 * lowest pitch at u_hub (the minimum-pitch schedule does not raise it). */
int ys__canon_applies(const ys_rotor *rt, const ys_model *m);

/* The canonical case of model m and profile p: m at YS__CANON_WIND_SPEED
 * under T = K Omega^2 at the fine pitch, its aligned reference solved.
 * @retval as ys_case_create() */
int ys__canon_case(const ys_rotor *rt, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out);

/* The aligned state at m's wind speed from the canonical case cc: 1 if it
 * is in region 2 there (then *a and *flags hold it as a solve at that speed
 * would), else 0. May evaluate cc's loads (the region-3 test at the pitch
 * loop's speed). */
int ys__canon_aligned(ys_case *cc, const ys_model *m, double k0, ys_state *a, uint32_t *flags);

/* A point at m's wind speed from the canonical point cp (ys_case_point()
 * of cc, status st) with absolute gain `gain`, given the aligned state a
 * and its flags from ys__canon_aligned(): 1 if its yawed state is in
 * region 2 there (then *out holds it), else 0. */
int ys__canon_point(const ys_case *cc, const ys_model *m, int st, const ys_point *cp, double gain,
                    const ys_state *a, uint32_t a_flags, ys_point *out);

#endif
