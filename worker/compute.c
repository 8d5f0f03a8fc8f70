/* compute.c: the worker's compute threads: each takes a queued item,
 * computes its pairs (or its run of one pair's yaws) with libcore, with the
 * pair's aligned reference given, kept or solved, and publishes the Result;
 * the main thread (worker.c) does all DDS reading and the heartbeat, so a
 * long item never delays the heartbeat. */
#include <stdlib.h>
#include <string.h>

#include "ys__cell.h"
#include "ys__worker_state.h"

/* ---- computing ---- */

/* Pair k of the item into refs[k] and its ppp cells. A yaw run takes its
 * pair's reference from the assignment, else from an earlier run of the
 * pair on this worker, else solves it (and keeps it for the next run);
 * whole pairs always solve their own. @retval YS_OK, YS_ERR_NOMEM,
 * YS_ERR_INVAL (the item is refused) */
static int32_t compute_pair(worker *w, witem *it, ys_sweep_memo *memo, uint32_t k, size_t ppp,
                            ys_cell *tmp, yawsweep_Cell *cells, yawsweep_Cell *refs,
                            int *given_used)
{
  wjob *j = it->job;
  const ys_job *job = &j->job;
  int32_t status = YS_OK;
  uint32_t p = it->pair_begin + k;
  /* A yaw run takes its pair's reference from the assignment, else from
   * an earlier run of the pair on this worker, else solves it (and
   * keeps it for the next run). Whole pairs always solve their own. */
  const int run = j->ref_known != NULL;
  ys_cell given, ref;
  int have = 0, kept = 0;
  if (run) {
    pthread_mutex_lock(&w->lock);
    if (it->have_ref) {
      ys__cell_from_sample(&it->ref, &given);
      have = 1;
    } else if (j->ref_known[p]) {
      ys__cell_from_sample(&j->ref[p], &given);
      have = kept = 1;
    }
    pthread_mutex_unlock(&w->lock);
  }
  memset(&ref, 0, sizeof(ref));
  int rc = ys_sweep_yaws_memo(j->rotor, job, p, it->yaw_begin, it->yaw_end, have ? &given : NULL,
                              memo, tmp, &ref);
  if (rc == YS_ERR_INVAL && have) {
    /* A reference no sweep could have made (a speed that is not
     * positive): solve the pair's own instead. */
    have = 0;
    rc = ys_sweep_yaws_memo(j->rotor, job, p, it->yaw_begin, it->yaw_end, NULL, memo, tmp, &ref);
  }
  if (rc == YS_ERR_NOMEM || rc == YS_ERR_INVAL) {
    status = YS_ERR_NOMEM == rc ? rc : YS_ERR_INVAL;
    return status;
  }
  ys__cell_to_sample(&ref, &refs[k]);
  if (run) {
    pthread_mutex_lock(&w->lock);
    if (!have) {
      w->refs_solved++;
      if (!j->ref_known[p]) {
        j->ref[p] = refs[k];
        j->ref_known[p] = 1;
      }
    } else {
      w->refs_kept += kept;
      w->refs_given += !kept;
      *given_used |= !kept;
    }
    pthread_mutex_unlock(&w->lock);
  }
  for (size_t q = 0; q < ppp; q++)
    ys__cell_to_sample(&tmp[q], &cells[(size_t)k * ppp + q]);
  return status;
}

/* The item's Result: the values, or (no memory) a refusal, so that the
 * coordinator gives the item to another worker. @retval dds_write's, *ih
 * the instance registered */
static dds_return_t publish_result(worker *w, witem *it, int32_t status, double dt, int given_used,
                                   uint32_t npairs, size_t ppp, yawsweep_Cell *cells,
                                   yawsweep_Cell *refs, dds_instance_handle_t *ih_out)
{
  /* The item may have been assigned to us again meanwhile: answer the
   * latest assignment. */
  pthread_mutex_lock(&w->lock);
  const uint64_t seq = it->seq;
  pthread_mutex_unlock(&w->lock);
  yawsweep_Result r;
  ys__w_result_init(w, it, seq, status, &r);
  r.compute_seconds = dt;
  r.reference_given = given_used != 0;
  if (status == YS_OK) {
    r.reference._buffer = refs;
    r.reference._length = r.reference._maximum = npairs;
    r.cells._buffer = cells;
    r.cells._length = r.cells._maximum = (uint32_t)((size_t)npairs * ppp);
  } else {
    /* No memory for the answer: a refusal (no values), so the coordinator
     * gives the item to another worker. */
    ys__err(WHO, "item %u of %s: %s", (unsigned)it->item, it->job_id, ys_strerror(status));
  }
  dds_instance_handle_t ih = 0;
  dds_return_t ret = dds_register_instance(w->w_result, &ih, &r);
  if (ret >= 0)
    ret = dds_write(w->w_result, &r);
  if (ret < 0)
    ys__err(WHO, "publishing item %u of %s: %s", (unsigned)it->item, it->job_id,
            dds_strretcode(ret));
  *ih_out = ih;
  return ret;
}

static void compute_item(worker *w, witem *it, ys_sweep_memo *memo)
{
  wjob *j = it->job;
  const ys_job *job = &j->job;
  const size_t ppp = (size_t)(it->yaw_end - it->yaw_begin) * job->gain.n;
  uint32_t npairs = it->pair_end - it->pair_begin;
  yawsweep_Cell *cells = calloc((size_t)npairs * ppp, sizeof(*cells));
  yawsweep_Cell *refs = calloc(npairs ? npairs : 1, sizeof(*refs));
  ys_cell *tmp = calloc(ppp, sizeof(*tmp));
  int32_t status = YS_OK;
  int given_used = 0; /* a yaw run computed with its assignment's reference */

  if (w->o->item_delay > 0)
    ys__sleep(w->o->item_delay);
  double t0 = ys__now();
  if (cells == NULL || refs == NULL || tmp == NULL) {
    status = YS_ERR_NOMEM;
  } else {
    for (uint32_t k = 0; k < npairs && status == YS_OK; k++)
      status = compute_pair(w, it, memo, k, ppp, tmp, cells, refs, &given_used);
  }
  double dt = ys__now() - t0;

  dds_instance_handle_t ih = 0;
  const dds_return_t ret =
      publish_result(w, it, status, dt, given_used, npairs, ppp, cells, refs, &ih);
  free(cells);
  free(refs);
  free(tmp);
  ys__wembed *e = w->o->embed;
  if (e != NULL && ret >= 0) {
    pthread_mutex_lock(&e->lock);
    const double now = ys__now();
    if (e->results++ == 0)
      e->t_first = now;
    e->t_last = now;
    pthread_mutex_unlock(&e->lock);
  }

  pthread_mutex_lock(&w->lock);
  w->items_done++;
  w->points_done += (uint64_t)npairs * ppp;
  w->compute += dt;
  w->running--;
  j->refs--;
  if (it->rerun) {
    /* Assigned again meanwhile under another cut: compute that next. */
    it->rerun = 0;
    it->pair_begin = it->again.pair_begin;
    it->pair_end = it->again.pair_end;
    it->yaw_begin = it->again.yaw_begin;
    it->yaw_end = it->again.yaw_end;
    it->seq = it->again.seq;
    it->have_ref = it->again.have_ref;
    it->ref = it->again.ref;
    it->withdrawn = 0;
    if (ret >= 0 && ih != 0)
      it->result_ih = ih;
    if (!ys__w_item_place(w, it))
      ys__w_assignment_drop(w, it, 1);
    pthread_cond_broadcast(&w->cond);
  } else if (j->gone || ret < 0) {
    /* The job is over (or the result never went out). */
    if (ret >= 0 && ih != 0) {
      it->result_ih = ih;
      ys__w_result_unregister(w, it);
    }
    ys__w_item_unlink_free(w, it);
  } else {
    /* Withdrawn while computing: nobody waits for it, but it stays
     * registered until the job ends like every other result. */
    it->state = it->withdrawn ? WI_SETTLED : WI_PUBLISHED;
    it->result_ih = ih;
  }
  ys__w_jobs_reap(w);
  pthread_mutex_unlock(&w->lock);
}

void *ys__w_compute_main(void *arg)
{
  worker *w = arg;
  double idle_since = -1; /* the end of this slot's last item (measured when embedded) */
  /* The region-2 solves of the last profile this thread computed, for its
   * pairs at other wind speeds (yawsweep/sweep.h): none when switched off
   * or out of memory (the same cells either way). */
  ys_sweep_memo *memo = NULL;
  if (!w->o->no_speed_reuse && ys_sweep_memo_create(&memo) != YS_OK)
    memo = NULL;
  pthread_mutex_lock(&w->lock);
  while (!w->quit) {
    witem *it = NULL;
    if (!w->stopping)
      for (witem *x = w->items; x != NULL; x = x->next)
        if (x->state == WI_QUEUED) {
          it = x;
          break;
        }
    if (it == NULL) {
      pthread_cond_wait(&w->cond, &w->lock);
      continue;
    }
    it->state = WI_RUNNING;
    it->job->refs++;
    w->running++;
    pthread_mutex_unlock(&w->lock);
    if (w->o->embed != NULL && idle_since >= 0)
      ys__wembed_add(w->o->embed, &w->o->embed->gap, ys__now() - idle_since);
    compute_item(w, it, memo);
    idle_since = ys__now();
    pthread_mutex_lock(&w->lock);
  }
  if (memo != NULL) {
    ys_sweep_memo_stats st;
    ys_sweep_memo_get_stats(memo, &st);
    ys_sweep_memo_stats *r = &w->reuse;
    r->pairs_scaled += st.pairs_scaled;
    r->pairs_direct += st.pairs_direct;
    r->points_solved += st.points_solved;
    r->points_kept += st.points_kept;
    r->points_scaled += st.points_scaled;
    r->points_direct += st.points_direct;
  }
  pthread_mutex_unlock(&w->lock);
  ys_sweep_memo_destroy(memo);
  return NULL;
}
