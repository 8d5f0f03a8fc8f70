/* sweep.c: computing table cells with libcore. The unit of work is one
 * pair (a (shear, veer) pair at one wind speed), or a run of its yaws
 * (yawsweep/sweep.h): its case is made at the pair's wind speed, its aligned
 * reference solved once (or given), each yaw's inflow field once for all
 * gains, and nothing carries over from one yaw or pair to the next, so a
 * cell's bits do not depend on which process computed it, in which order, or
 * how the pair was cut: a table filled by many workers is the table one
 * process would fill. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/sweep.h"
#include "yawsweep/table.h"
#include "ys__case_ref.h"
#include "ys__cell.h"
#include "ys__rotor.h"
#include "ys__scale.h"

/* The state columns of a cell (ys__cell_set_failed() zeroes it first, so
 * that padding is the same in every process: tables compare cells as bytes). */
static void cell_state(ys_cell *c, const ys_state *s)
{
  c->omega = s->omega;
  c->power = s->power;
  c->torque = s->torque;
  c->thrust = s->thrust;
  c->pitch = s->pitch;
  c->region = (double)s->region / 10.0;
  c->electrical_power = s->power_el;
  c->cp = s->cp;
  c->ct = s->ct;
  c->axial_induction = s->induction;
}

/* The canonical solves of one (job, shear, veer) for every yaw and gain,
 * kept for the pairs of that profile at other wind speeds
 * (yawsweep/sweep.h). */
struct ys_sweep_memo {
  int keyed;
  uint64_t job_hash, rotor_serial;
  size_t is, iv, n_yaw, n_gain;
  int have_case;
  ys_case *cc;
  /* n_yaw * n_gain, yaw-major, or NULL: nothing kept */
  struct memo_point {
    int have, st; /* st: ys_case_point()'s status */
    ys_point pt;
  } * kept;
  ys_sweep_memo_stats stats;
};

int ys_sweep_memo_create(ys_sweep_memo **out)
{
  if (out == NULL)
    return YS_ERR_INVAL;
  *out = calloc(1, sizeof(**out));
  return *out == NULL ? YS_ERR_NOMEM : YS_OK;
}

static void memo_forget(ys_sweep_memo *mo)
{
  ys_case_destroy(mo->cc);
  free(mo->kept);
  mo->cc = NULL;
  mo->kept = NULL;
  mo->have_case = 0;
  mo->keyed = 0;
}

void ys_sweep_memo_destroy(ys_sweep_memo *mo)
{
  if (mo == NULL)
    return;
  memo_forget(mo);
  free(mo);
}

void ys_sweep_memo_get_stats(const ys_sweep_memo *mo, ys_sweep_memo_stats *st)
{
  if (mo != NULL && st != NULL)
    *st = mo->stats;
}

/* What a memo keeps is at most this many bytes a thread (a larger grid
 * solves each canonical point where it is needed, with the same bits). */
#define MEMO_MAX_BYTES (64u << 20)

/* Keys the memo to (job, rotor, is, iv), forgetting what it kept for any
 * other. The rotor by its serial: a freed rotor's address can come back
 * for another. `keep` 0: a memo of one call, which keeps no points. */
static void memo_key(ys_sweep_memo *mo, const ys_rotor *rotor, const ys_job *job, size_t is,
                     size_t iv, int keep)
{
  const uint64_t h = ys_job_hash(job), serial = ys__rotor_serial(rotor);
  if (mo->keyed && mo->job_hash == h && mo->rotor_serial == serial && mo->is == is &&
      mo->iv == iv && mo->n_yaw == job->yaw.n && mo->n_gain == job->gain.n)
    return;
  memo_forget(mo);
  mo->keyed = 1;
  mo->job_hash = h;
  mo->rotor_serial = serial;
  mo->is = is;
  mo->iv = iv;
  mo->n_yaw = job->yaw.n;
  mo->n_gain = job->gain.n;
  const size_t n = mo->n_yaw * mo->n_gain;
  /* out of memory here keeps nothing: the same cells, solved again */
  if (keep && n <= MEMO_MAX_BYTES / sizeof(*mo->kept))
    mo->kept = calloc(n, sizeof(*mo->kept));
}

static void cell_point(ys_cell *cell, int st, const ys_point *pt)
{
  ys__cell_set_failed(cell, st);
  if (st != YS_OK)
    return;
  cell->power_ratio = pt->power_ratio;
  cell->rotor_speed_ratio = pt->rotor_speed_ratio;
  cell->torque_ratio = pt->torque_ratio;
  cell->thrust_ratio = pt->thrust_ratio;
  cell->flags = pt->flags;
  cell_state(cell, &pt->yawed);
}

static void cells_failed(ys_cell *cells, size_t n, ys_cell *ref, int rc)
{
  ys__cell_set_failed(ref, rc);
  for (size_t i = 0; i < n; i++)
    ys__cell_set_failed(&cells[i], rc);
}

int ys_sweep_yaws_memo(const ys_rotor *rotor, const ys_job *job, size_t pair, size_t yaw_begin,
                       size_t yaw_end, const ys_cell *ref_in, ys_sweep_memo *memo, ys_cell *cells,
                       ys_cell *ref)
{
  if (rotor == NULL || job == NULL || cells == NULL || ref == NULL)
    return YS_ERR_INVAL;
  if (pair >= ys_job_pairs(job) || yaw_begin >= yaw_end || yaw_end > job->yaw.n)
    return YS_ERR_RANGE;
  size_t is, iv, iw;
  ys_job_pair_split(job, pair, &is, &iv, &iw);
  (void)iw;
  /* The model at the pair's own wind speed: the model's hub wind speed
   * is the one input that differs between the pairs of one profile. */
  const ys_model m = ys_job_pair_model(job, pair);
  const size_t ny = yaw_end - yaw_begin, ng = job->gain.n;
  int rc;
  if (ref_in != NULL && ref_in->status != YS_OK) {
    /* The pair's reference did not solve: no point of it can. */
    rc = ref_in->status;
    *ref = *ref_in;
    for (size_t i = 0; i < ny * ng; i++)
      ys__cell_set_failed(&cells[i], rc);
    return rc;
  }
  const ys_profile p = ys_profile_power_law(job->shear.v[is], job->veer.v[iv]);
  /* A worker gets its job over the bus, not from ys_job_load_yaml(), so the
   * profile is checked here too; the case checks the model. */
  rc = ys_profile_check(&p, NULL, NULL);
  if (rc == YS_OK)
    rc = ys_model_check(&m, NULL, NULL);
  if (rc != YS_OK) {
    cells_failed(cells, ny * ng, ref, rc);
    return rc;
  }
  /* Region 2 at another wind speed from the canonical case (ys__scale.h),
   * kept in the memo for the profile's other wind speeds. Without a memo
   * of the caller's, one for this call: the same solves, kept for less
   * long. */
  ys_sweep_memo local, *mo = NULL;
  const int canon = ys__canon_applies(rotor, &m);
  if (canon) {
    mo = memo;
    if (mo == NULL) {
      memset(&local, 0, sizeof(local));
      mo = &local;
    }
    memo_key(mo, rotor, job, is, iv, mo != &local);
    if (!mo->have_case) {
      /* A canonical case that cannot be made (no balance at 8 m/s, say)
       * leaves every point to its own wind speed; out of memory fails the
       * call (the rule must not depend on the memory a process has). */
      rc = ys__canon_case(rotor, job->turbine.k0, &m, &p, &mo->cc);
      if (rc == YS_ERR_NOMEM) {
        mo->cc = NULL;
        cells_failed(cells, ny * ng, ref, rc);
        goto out;
      }
      if (rc != YS_OK)
        mo->cc = NULL;
      mo->have_case = 1;
    }
  }
  ys_case *c = NULL;
  rc = ys__case_create_canon(rotor, job->turbine.k0, &m, &p, canon ? mo->cc : NULL, ref_in, &c,
                             NULL);
  if (rc != YS_OK) {
    cells_failed(cells, ny * ng, ref, rc);
    goto out;
  }
  const int scaled = ys__case_scaled(c), from_cc = ys__case_canon(c);
  if (canon && scaled)
    mo->stats.pairs_scaled++;
  else if (canon)
    mo->stats.pairs_direct++;
  if (ref_in != NULL && !scaled) {
    *ref = *ref_in;
  } else {
    /* Solved, or scaled (a given one was made by the same rule: the same
     * bits). */
    ys__cell_set_failed(ref, YS_OK);
    cell_state(ref, ys_case_aligned(c));
    ref->flags = ys_case_aligned_flags(c);
    ys__cell_as_reference(ref);
  }
  /* Yaw outer, gain inner: the case keeps the last yaw's inflow field, so
   * each field is computed once per yaw. */
  for (size_t k = 0; k < ny; k++)
    for (size_t ig = 0; ig < ng; ig++) {
      const double yaw = job->yaw.v[yaw_begin + k], gain = ys_job_gain_abs(job, ig);
      ys_point pt;
      int st;
      if (from_cc && ys__case_point_own(c, yaw, gain, &pt, &st)) {
        /* decided at this wind speed (region 3), no canonical point */
        mo->stats.points_direct++;
      } else if (from_cc) {
        const size_t idx = (yaw_begin + k) * ng + ig;
        ys_point cp;
        int cst, from_canon;
        struct memo_point *kp = mo->kept != NULL ? &mo->kept[idx] : NULL;
        if (kp != NULL && kp->have) {
          cst = kp->st;
          cp = kp->pt;
          mo->stats.points_kept++;
        } else {
          cst = ys_case_point(mo->cc, yaw, gain, &cp);
          mo->stats.points_solved++;
          if (kp != NULL && cst != YS_ERR_NOMEM)
            *kp = (struct memo_point){.have = 1, .st = cst, .pt = cp};
        }
        st = ys__case_point_from(c, yaw, gain, cst, &cp, &pt, &from_canon);
        if (from_canon)
          mo->stats.points_scaled++;
        else
          mo->stats.points_direct++;
      } else {
        st = ys_case_point(c, yaw, gain, &pt);
      }
      cell_point(&cells[k * ng + ig], st, &pt);
    }
  ys_case_destroy(c);
  rc = YS_OK;
out:
  if (mo == &local)
    memo_forget(mo);
  return rc;
}

int ys_sweep_yaws(const ys_rotor *rotor, const ys_job *job, size_t pair, size_t yaw_begin,
                  size_t yaw_end, const ys_cell *ref_in, ys_cell *cells, ys_cell *ref)
{
  return ys_sweep_yaws_memo(rotor, job, pair, yaw_begin, yaw_end, ref_in, NULL, cells, ref);
}

int ys_sweep_pair(const ys_rotor *rotor, const ys_job *job, size_t pair, ys_cell *cells,
                  ys_cell *ref)
{
  if (job == NULL)
    return YS_ERR_INVAL;
  return ys_sweep_yaws(rotor, job, pair, 0, job->yaw.n, NULL, cells, ref);
}

int ys_table_compute_local(ys_table *t, const ys_job *job)
{
  if (t == NULL || job == NULL || t->cells == NULL)
    return YS_ERR_INVAL;
#define SAME_LEN(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                       \
  if (t->n_##name != job->name.n)                                                                  \
    return YS_ERR_MISMATCH;
  YS_AXIS_MAP(SAME_LEN)
#undef SAME_LEN
  ys_rotor *rotor;
  int rc = ys_rotor_create(&job->turbine, job->model.n_radial, job->model.n_azimuth, &rotor);
  if (rc != YS_OK)
    return rc;
  ys_sweep_memo *memo;
  if ((rc = ys_sweep_memo_create(&memo)) != YS_OK) {
    ys_rotor_destroy(rotor);
    return rc;
  }
  for (size_t p = 0; p < ys_table_pairs(t); p++) {
    const size_t i0 = p * t->n_yaw * t->n_gain;
    ys_cell ref;
    rc = ys_sweep_yaws_memo(rotor, job, p, 0, job->yaw.n, NULL, memo, &t->cells[i0], &ref);
    /* A failed reference is a property of the inflow, kept in the cells;
     * running out of memory is a failure of this run. */
    if (rc == YS_ERR_NOMEM || rc == YS_ERR_INVAL)
      goto out;
    rc = ys_table_set_pair(t, p, &t->cells[i0], &ref);
    if (rc != YS_OK)
      goto out;
  }
  rc = YS_OK;
out:
  ys_sweep_memo_destroy(memo);
  ys_rotor_destroy(rotor);
  return rc;
}
