/* ys__case.h: the inside of a ys_case, shared by case.c (inflow, points),
 * curve.c (loads, the speed grid and the root rule), solve_nlopt.c (the
 * NLopt torque balance) and solve_fast.c (the cached torque curve). Not
 * part of the public API. */
#ifndef YS__CASE_H
#define YS__CASE_H

#include <math.h>
#include <stdint.h>

#include "yawsweep/solve.h"
#include "ys__rotor.h"

/* The speed grid. Nodes Omega_i = base * YS__GRID_RATIO^i for the i whose
 * tip-speed ratio lies in [YS__TSR_MIN, YS__TSR_MAX]; every solver brackets
 * its root on these nodes by the same rule (ys__bracket), so all of them
 * answer with the same root. */
#define YS__TSR_MIN    0.2
#define YS__TSR_MAX    40.0
#define YS__GRID_RATIO 1.03
/* Coarse scan: every YS__GRID_COARSE-th node, 27 % apart in speed. */
#define YS__GRID_COARSE 8
/* A sign change of the residual across less than this (relative) without
 * a zero: the torque curve jumps there, and both solvers report no root. */
#define YS__JUMP_WIDTH 1e-6
/* ln(40 / 0.2) / ln(1.03) = 179.2, so 181 nodes at most. */
#define YS__GRID_MAX 192

/* The pitch grid of the region-3 solves (solve/pitch.c): nodes at whole
 * multiples of YS__PITCH_NODE (1 deg) from -90 to 90 deg, whose root
 * tables every state of the rotor shares. */
#define YS__PITCH_NODE  (M_PI / 180.0)
#define YS__PITCH_NODES 181 /* -90 .. 90 deg */
#define YS__PITCH_NODE0 90  /* index of 0 deg */

/* Why ys__bracket found no root. */
enum { YS__NO_ROOT_NONE = 0, YS__NO_ROOT_RUNAWAY = 1, YS__NO_ROOT_STOP = 2 };

/* An operating state as the controller makes it (solve/control.c). */
typedef struct ys__op {
  double omega;   /* rad/s */
  double pitch;   /* rad */
  ys_loads l;     /* at (omega, pitch); torque the generator's where it holds a setpoint */
  int region;     /* YS_REGION_* */
  uint32_t flags; /* the controller's YS_FLAG_* (cut-in, cut-out, pitch unsolved) */
} ys__op;

/* What the controller's solves of one yaw share across gains: loads at
 * the fixed speeds at the lowest pitch, and the region-3 state (which no
 * gain changes). Forgotten with the yaw. */
#define YS__PS_NODES   12
#define YS__PS_BRACKET 4
#define YS__PS_REFINE  4
#define YS__PS_SLOTS   (YS__PS_NODES + YS__PS_BRACKET + YS__PS_REFINE)
typedef struct ys__ycache {
  int have_min, have_ref, have_pc, have_r3;
  ys_loads at_min, at_ref, at_pc;
  ys__op r3;
  ys_solve_info r3_info;
  /* the pitch nodes at the pitch loop's speed: torque and thrust */
  double pt[YS__PITCH_NODES], pf[YS__PITCH_NODES], pa[YS__PITCH_NODES];
  unsigned char pok[YS__PITCH_NODES];
  /* The sector BEM's element solutions of this yaw's pitch solve, kept in
   * the case's ys__pstore (pitch.c): node slot k holds node ps_node[k] - 1
   * (0: empty), the last YS__PS_NODES nodes evaluated; the bracket's slots
   * its nodes ps_bnode[0 .. ps_nb) once the refinement starts; the
   * refinement's slots its evaluations at pitches ps_rx, the latest ps_nr. */
  int ps_node[YS__PS_NODES];
  int ps_nn, ps_nb, ps_nr;
  int ps_bnode[YS__PS_BRACKET];
  double ps_rx[YS__PS_REFINE];
} ys__ycache;
/* The slots' arrays: phi and the starting slope per element, n each
 * (slot k at k * n: the node slots, then the bracket's, then the
 * refinement's), and the guesses made from them. */
typedef struct ys__pstore {
  size_t n;
  double *phi, *drho; /* YS__PS_SLOTS * n */
  double *g, *gd;
} ys__pstore;

typedef struct ys__grid {
  double base;      /* rad/s: Omega_0 for the yawed points, u_h / R for the reference */
  int i_min, i_max; /* node indices */
  /* T(Omega_i) / Omega_i^2 and thrust / Omega_i^2 at node i (index i - i_min),
   * valid where ok is set; the values depend only on (case, yaw, i). */
  double q[YS__GRID_MAX], f[YS__GRID_MAX];
  double ai[YS__GRID_MAX]; /* rotor-averaged axial induction at node i */
  unsigned char ok[YS__GRID_MAX];
} ys__grid;

struct ys_case {
  const ys_rotor *rt;
  ys_model m;
  ys_profile p;
  double k0, pitch, radius;
  double *prof_s, *prof_da; /* the profile at every element (ys__rotor_samples) */
  double *field;            /* inflow of the yaw in field_yaw (paper or sector layout) */
  double field_yaw;
  int field_valid;
  double skew; /* sector BEM: wake skew angle chi_0 of the field, rad */
  /* The rotor's geometry as the model applies it (ys__rotor_geom), the
   * swept area, and with the geometry the sector BEM's Pitt-Peters
   * directions of the field (ys__rotor_field_sector_at). */
  ys__geom geom;
  double area;
  double pp_dir[YS_MAX_N_AZIMUTH];
  double *a, *ap;      /* axisymmetric BEM, and the constant a: induction per station */
  double bem_tsr;      /* tsr the BEM arrays hold, NAN if none */
  double bem_pitch;    /* and the pitch */
  ys_sector_work *sec; /* sector BEM scratch */
  ys__pstore *ps;      /* with it, the pitch solve's kept solutions (pitch.c), or NULL */
  /* The controller (full: the model asks for it, the turbine gives it and
   * the speed comes from the torque balance). pitch above is the lowest
   * pitch at this wind speed (fine pitch, or the minimum-pitch schedule). */
  const ys_controller *ctrl;
  int full;
  double fine_pitch; /* the below-rated pitch (the model's or the turbine's) */
  ys__ycache yc;
  int no_root; /* YS__NO_ROOT_* of the last ys__bracket */
  /* Region 2 from the canonical case (ys__scale.h): cc, owned by a case
   * ys_case_create() made, borrowed by a sweep's; `scaled` when the aligned
   * state was scaled from it. */
  ys_case *cc;
  int cc_owned, scaled;
  int canon;        /* cc decides the yawed points (whatever the aligned state's region) */
  int pending_eval; /* evaluations of ys__case_point_own() for the next canonical point */
  ys_state aligned;
  ys__op aligned_op;
  ys_solve_info aligned_info;
  size_t aligned_unsolved;
  uint32_t aligned_flags;
  int n_eval;
  size_t unsolved; /* elements without a momentum solution in the last loads */
  ys__grid grid;
};

/* A case without its aligned reference (for ys_case_eval only): what
 * ys_case_create() does before it solves the reference.
 * @retval YS_OK, YS_ERR_INVAL, YS_ERR_RANGE, YS_ERR_MISMATCH, YS_ERR_NOMEM */
int ys__case_new(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                 ys_case **out);

/* Loads at omega (rad/s) for the current field at the case's pitch, or at
 * any pitch (rad); counts an evaluation.
 * @retval YS_OK, YS_ERR_NONFINITE, YS_ERR_NO_ROOT (axisymmetric BEM), YS_ERR_MAXEVAL */
int ys__loads_at(ys_case *c, double omega, ys_loads *l);
int ys__loads_pitch(ys_case *c, double omega, double pitch, ys_loads *l);
/* ys__loads_pitch with the sector BEM's elements started from guess[e],
 * with slopes guess_drho[e] (ys__rotor_loads_sector_g), where both are
 * given; else as ys__loads_pitch. */
int ys__loads_pitch_g(ys_case *c, double omega, double pitch, const double *guess,
                      const double *guess_drho, ys_loads *l);
/* Frees a case's kept pitch-solve solutions (NULL: nothing). */
void ys__pstore_free(ys__pstore *ps);

/* Puts the grid on `base` (rad/s) and forgets every node. */
void ys__grid_set(ys_case *c, double base);
/* Forgets every node (new yaw, or a solver that shares nothing). */
void ys__grid_forget(ys_case *c);
double ys__node_omega(const ys_case *c, int i);
/* q_i = T(Omega_i)/Omega_i^2, evaluated once per yaw. @retval as ys__loads_at */
int ys__node_q(ys_case *c, int i, double *q);

/* The root rule, the same for every solver: scanning down from the top of
 * the grid on every YS__GRID_COARSE-th node, the first node with q > K ends
 * the scan; in that coarse interval the highest node i with q_i > K gives
 * the bracket [Omega_i, Omega_{i+1}], where q_i > K >= q_{i+1}: the
 * residual T - K Omega^2 falls through zero with rising speed there (a
 * stable balance). So the answer is the highest-speed stable balance, the
 * operating branch a turbine reaches from normal operation. `why` gets the
 * reason on failure. @retval YS_OK, YS_ERR_NO_ROOT, or a loads failure */
int ys__bracket(ys_case *c, double gain, int *i_lo, char *why, size_t n);

/* Refines the root in the bracket [i, i+1] with NLopt (BOBYQA, or Nelder-Mead
 * for YS_SOLVER_NELDERMEAD), minimising the squared relative residual.
 * info gets status, NLopt result, residual and reason (n_eval is the
 * caller's). @retval info->status */
int ys__solve_nlopt(ys_case *c, double gain, int i, double *omega, ys_solve_info *info);

/* Refines the root in the bracket [i, i+1] on the cached torque curve: inverse
 * cubic interpolation through nodes i-1 .. i+2, then one exact evaluation
 * and an inverse quadratic step, or a safeguarded secant. The loads at the
 * answer come back in *l. @retval info->status */
int ys__solve_fast(ys_case *c, double gain, int i, double *omega, ys_loads *l, ys_solve_info *info);

/* The torque balance T_aero = K Omega^2 at the case's pitch for the
 * current field: bracket by the rule, then the model's solver (fast: the
 * cached torque curve; else NLopt). info->n_eval counts everything.
 * @retval info->status */
int ys__balance(ys_case *c, double gain, int fast, double *omega, ys_loads *l, ys_solve_info *info);

/* The state under the turbine's full controller for the current field
 * and gain K (solve/control.c). @retval info->status */
int ys__control_state(ys_case *c, double gain, int fast, ys__op *op, ys_solve_info *info);

/* The state off the region-2 law for the current field, as
 * ys__control_state() gives it where its balance falls there (the
 * canonical solve said so: ys__scale.h), without that search: above_law 0,
 * below the minimum speed (held there, region 1.5, or no power); 1, above
 * min(rated speed, sqrt(T_rated / K)) or running away (region 2.5 or 3).
 * @retval info->status */
int ys__control_held(ys_case *c, int above_law, double gain, int fast, ys__op *op,
                     ys_solve_info *info);
/* ys__control_state()'s first test for the current field: where the
 * aligned state is past region 2 (or being solved) and the pitch loop runs
 * at the torque loop's speed, *region3 = 1 when the aerodynamic torque at
 * that speed is above the region-3 torque (the state is region 3 without a
 * balance), else 0; 0 where the test is not made. The loads are kept for
 * the yaw (ys__ycache). @retval YS_OK, or the loads' failure */
int ys__control_region3_first(ys_case *c, int *region3);
/* Region 3: the smallest pitch at or above the case's pitch at which the
 * aerodynamic torque at speed omega falls to `target` (solve/pitch.c);
 * `hint` (rad, NAN: none) is where to start looking. On success op holds
 * the state, its torque the target. @retval info->status */
int ys__solve_pitch(ys_case *c, double omega, double target, double hint, int fast, ys__op *op,
                    ys_solve_info *info);

/* A root of r(x) in [lo, hi] (r(lo) > 0 > r(hi), both given) by NLopt:
 * the derivative-free minimisation of r^2 that the speed balance uses
 * (solve_nlopt.c). r is relative; converged when |r| <= 1e-7 (or the
 * limit said). @retval info->status, *x the best point */
typedef int (*ys__resid_fn)(ys_case *c, double x, void *data, double *r);
int ys__nlopt_root(ys_case *c, double lo, double hi, double r_lo, double r_hi, ys__resid_fn fn,
                   void *data, double *x, ys_solve_info *info);

#endif
