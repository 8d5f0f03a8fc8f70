/* yawsweep/sweep.h: computing part of one pair (a (shear, veer) pair at one
 * wind speed, yawsweep/table.h), a run of its yaws, with the aligned
 * reference solved here or given. Every point of a pair is computed at the
 * pair's wind speed (the model's u_hub set to it, ys_job_pair_model()), or,
 * in region 2, scaled to it from the canonical wind speed (ys_sweep_memo
 * below). A sweep service
 * cuts a pair into such yaw sub-ranges when a job has too few pairs to keep
 * every core busy; the reference is solved by whoever computes the pair
 * first and handed to the others, so it is not solved again for each
 * sub-range.
 *
 * Why a sub-range gives the bits of the whole pair: the cells of one yaw
 * depend only on the rotor, the model (with the pair's wind speed), the
 * profile, the aligned reference
 * (its omega, power, torque, thrust and flags, all of which a ys_cell
 * carries) and that yaw's gains. Nothing carries over from one yaw to the
 * next (the inflow field and the cached torque curve are made again for
 * each yaw), so where a run of yaws starts does not change them. Whoever
 * changes the solvers keeps it so (warm starts within one yaw only);
 * test_sweep.c checks it for every model. */
#ifndef YAWSWEEP_SWEEP_H
#define YAWSWEEP_SWEEP_H

#include <stddef.h>

#include "yawsweep/job.h"
#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "yawsweep/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Computes yaws yaw_begin <= iy < yaw_end of pair `pair` (flat index
 * (is * n_veer + iv) * n_wind_speed + iw, ys_job_pair_split()), every gain:
 * (yaw_end - yaw_begin) * n_gain cells, yaw-major then gain, into `cells`.
 * `ref_in` NULL: the aligned reference is solved here, as ys_sweep_pair()
 * does. Otherwise it is the pair's reference as a sweep made it (a ys_cell
 * with the aligned omega, power, torque, thrust, flags and status, e.g. from
 * another process's ys_sweep_yaws or ys_sweep_pair): it is not solved again.
 * A reference with a failure status fails every cell with that status, as
 * a failed solve does. *ref gets the reference used (a copy of *ref_in, or
 * the solved one). The cells are bit for bit those ys_sweep_pair() writes
 * for these yaws, whatever the range and wherever the reference came from.
 * @retval YS_OK (per-cell failures are in the cells' status)
 * @retval the reference's failure (every cell has it)
 * @retval YS_ERR_RANGE   an index outside the job, or an empty yaw range
 * @retval YS_ERR_INVAL   NULL argument, or a solved ref_in with a speed
 *                        that is not positive and finite or non-finite loads
 * @retval YS_ERR_NOMEM */
int ys_sweep_yaws(const ys_rotor *rotor, const ys_job *job, size_t pair, size_t yaw_begin,
                  size_t yaw_end, const ys_cell *ref_in /* NULL: solve it */,
                  ys_cell *cells /* out, (yaw_end - yaw_begin) * n_gain */, ys_cell *ref /* out */);

/* What a memo saved (ys_sweep_yaws_memo()). */
typedef struct ys_sweep_memo_stats {
  unsigned long long pairs_scaled;  /* pairs whose aligned state came from the canonical case */
  unsigned long long pairs_direct;  /* pairs solved at their own wind speed */
  unsigned long long points_solved; /* canonical points solved */
  unsigned long long points_kept;   /* canonical points taken from the memo */
  unsigned long long points_scaled; /* cells scaled from a canonical point */
  unsigned long long points_direct; /* cells solved at their pair's wind speed */
} ys_sweep_memo_stats;

/* The region-2 solves of one profile kept across its wind speeds: under
 * T = K Omega^2 at the fine pitch a point's ratios, tip-speed ratio, C_p
 * and C_t do not depend on the wind speed, so a sweep solves that law once,
 * at a fixed canonical wind speed (8 m/s), and scales speed, torque, thrust
 * and power to the pair's wind speed wherever the controller is in region
 * 2 there, for the aligned and for each yawed state on its own (docs/model.md,
 * "One solve for every wind speed of region 2"; a state the canonical solve
 * puts below the minimum speed or above the region-2 law is held there
 * without a search, and above rated a yaw in region 3 at its own speed asks
 * for no canonical solve). A memo keeps those canonical solves of the last
 * (job, rotor, shear, veer) it saw for every yaw and gain (at most 64 MB;
 * a larger grid solves them where needed), so the next pair of the same
 * profile at another wind speed reuses them. The cells are the same bits
 * with a memo, without one, and whatever the memo held before. One per
 * thread; it may outlive the rotors and jobs it saw. */
typedef struct ys_sweep_memo ys_sweep_memo;

/* @retval YS_OK, YS_ERR_INVAL, YS_ERR_NOMEM */
int ys_sweep_memo_create(ys_sweep_memo **out);
void ys_sweep_memo_destroy(ys_sweep_memo *memo);
void ys_sweep_memo_get_stats(const ys_sweep_memo *memo, ys_sweep_memo_stats *stats);

/* ys_sweep_yaws() with a memo (NULL: none; the same cells). */
int ys_sweep_yaws_memo(const ys_rotor *rotor, const ys_job *job, size_t pair, size_t yaw_begin,
                       size_t yaw_end, const ys_cell *ref_in, ys_sweep_memo *memo,
                       ys_cell *cells /* out */, ys_cell *ref /* out */);

/* Computes the cells of one pair, every yaw and gain, with
 * libcore: the aligned reference once, then each yaw's inflow once for all
 * gains. `rotor` must be made from job->turbine at the job's resolution.
 * Writes n_yaw * n_gain cells to `cells` (yaw-major) and the reference to
 * *ref. Deterministic: the same inputs give the same bits whatever else was
 * computed before. @retval YS_OK (per-cell failures are in cell status),
 * YS_ERR_NOMEM, or the reference's failure (then every cell has it). */
int ys_sweep_pair(const ys_rotor *rotor, const ys_job *job, size_t pair,
                  ys_cell *cells /* out, n_yaw * n_gain */, ys_cell *ref /* out */);

/* Fills the whole table in this process (no DDS): the reference for the
 * determinism tests and the service tests' `ys_table_tool local` (the
 * table a sweep over DDS must equal). `t` must come from
 * ys_table_init(t, job). A pair whose reference fails is not an error of the
 * table: its cells carry the status.
 * @retval YS_OK, YS_ERR_NOMEM, YS_ERR_INVAL, YS_ERR_MISMATCH (t is not
 *         shaped like the job), or ys_rotor_create()'s failure */
int ys_table_compute_local(ys_table *t, const ys_job *job);

#ifdef __cplusplus
}
#endif
#endif
