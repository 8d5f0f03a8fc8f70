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
 * a state at wind speed U from it wherever the controller is in region 2 at
 * U for that state (the aligned one, a yawed one: each on its own; a yawed
 * state of an aligned state past region 2 after the region-3 test at U);
 * everywhere else it solves at U. Which of the two holds is decided from
 * the canonical solution (and that test) alone, so a cell's bits depend
 * only on its own coordinates. */
#ifndef YS__SCALE_H
#define YS__SCALE_H

#include <stdint.h>

#include "yawsweep/solve.h"

/* The wind speed of the canonical case, m/s. Under the full controller a
 * model at this speed takes its region-2 points from the canonical case
 * too (s = 1: the same bits as its own solve, which the canonical case's
 * balance is); under the region-2 controller it is the canonical case. */
#define YS__CANON_WIND_SPEED 8.0

/* 1 if the points of model m (at its u_hub) may come from the canonical
 * case: the torque law (not a prescribed speed), and under the region-2
 * controller a wind speed other than the canonical one, under the full
 * controller the fine pitch as the lowest pitch at u_hub (the minimum-pitch
 * schedule does not raise it). */
int ys__canon_applies(const ys_rotor *rt, const ys_model *m);

/* The speed (rad/s) at which the canonical aligned torque decides region 3
 * at m's wind speed (the pitch loop's speed over U / U_c), or NAN where
 * no such test is made (not the full controller, or a pitch loop at a
 * speed other than the torque loop's). */
double ys__canon_pc_speed(const ys_rotor *rt, const ys_model *m);

/* Where the canonical solve puts a state at m's wind speed, by the tests
 * the controller makes there (section 6.1 of docs/model.md): */
enum {
  YS__CANON_OTHER = 0,   /* not decided (region 3 by the aligned test, a failure): solve it */
  YS__CANON_REGION2 = 1, /* on the region-2 law: scaled */
  YS__CANON_BELOW = 2,   /* below the minimum speed: held there (region 1.5) or stopped */
  YS__CANON_ABOVE = 3    /* above the region-2 law's speed (min(rated, sqrt(T_rated / K))):
                          * region 2.5 or 3, solved at the wind speed without the balance */
};

/* The aligned state at m's wind speed from the canonical aligned state ca
 * (with `unsolved` elements, and the canonical torque t_pc at
 * ys__canon_pc_speed(), NAN if not evaluated): YS__CANON_REGION2 (then *a
 * and *flags hold it as a solve at that speed would), YS__CANON_BELOW,
 * YS__CANON_ABOVE or YS__CANON_OTHER (region 3 by t_pc). */
int ys__canon_aligned(const ys_rotor *rt, const ys_model *m, double k0, const ys_state *ca,
                      size_t unsolved, double t_pc, ys_state *a, uint32_t *flags);

/* A point at m's wind speed from the canonical point cp (ys_case_point()
 * of the canonical case, status st) with absolute gain `gain`: where its
 * yawed state is (YS__CANON_*; OTHER if st is a failure). On
 * YS__CANON_REGION2 with the aligned state a at m's wind speed (and its
 * flags) given, *out holds the point: the yawed state scaled, the ratios
 * the canonical point's where a is scaled too (a_scaled: the same bits),
 * else taken against a; a NULL: nothing written. */
int ys__canon_point(const ys_rotor *rt, const ys_model *m, int st, const ys_point *cp, double gain,
                    const ys_state *a, int a_scaled, uint32_t a_flags, ys_point *out);

/* A point's ratios (P_r, Omega_r, T_r, F_r) from its yawed and aligned
 * states, as every solve takes them. */
void ys__point_ratios(ys_point *p);

/* The canonical case of model m and profile p (case.c): m at
 * YS__CANON_WIND_SPEED under T = K Omega^2 at the fine pitch, its aligned
 * reference solved. @retval as ys_case_create() */
int ys__canon_case(const ys_rotor *rt, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out);

/* ys_case_state_flags() for a state of the rotor `rt`, under the full
 * controller or not. */
uint32_t ys__state_flags(const ys_rotor *rt, int full, const ys_state *s, size_t unsolved);

#endif
