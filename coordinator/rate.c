/* rate.c: points per second over a moving window of events (ys__rate.h). */
#include <math.h>
#include <string.h>

#include "ys__rate.h"

/* Below this span (s) a rate is noise, not a measurement. */
#define MIN_SPAN 1e-3

void ys__rate_reset(rate_window *r)
{
  memset(r, 0, sizeof(*r));
}

static void push(rate_window *r, double t)
{
  r->t[r->head] = t;
  r->total[r->head] = r->points;
  r->head = (r->head + 1) % YS__RATE_EVENTS;
  if (r->n < YS__RATE_EVENTS)
    r->n++;
}

void ys__rate_start(rate_window *r, double t)
{
  if (r->n == 0)
    push(r, t);
}

void ys__rate_add(rate_window *r, double t, uint64_t points)
{
  if (r->n == 0)
    push(r, t);
  r->points += points;
  push(r, t);
}

double ys__rate_get(const rate_window *r, double now)
{
  if (r->n < 2)
    return NAN;
  /* From the newest event back: every event in the window, and at least
   * YS__RATE_MIN_EVENTS of them whatever their age. */
  size_t a = (r->head + YS__RATE_EVENTS - 1) % YS__RATE_EVENTS;
  for (size_t taken = 0; taken + 1 < r->n; taken++) {
    const size_t prev = (a + YS__RATE_EVENTS - 1) % YS__RATE_EVENTS;
    if (now - r->t[prev] > YS__RATE_WINDOW && taken >= YS__RATE_MIN_EVENTS)
      break;
    a = prev;
  }
  const double span = now - r->t[a];
  const uint64_t done = r->points - r->total[a];
  if (done == 0 || !(span >= MIN_SPAN))
    return NAN;
  return (double)done / span;
}

double ys__rate_eta(const rate_window *r, double now, uint64_t remaining)
{
  if (remaining == 0)
    return 0.0;
  const double rate = ys__rate_get(r, now);
  return rate > 0 ? (double)remaining / rate : NAN;
}
