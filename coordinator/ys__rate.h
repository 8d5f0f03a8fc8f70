/* ys__rate.h: points per second over a moving window (rate.c), for the
 * progress bar, the Progress samples and the ETA. The coordinator records an
 * event when computing starts (the first assignment) and one per accepted
 * result with the points that result computed; points taken from a journal
 * never enter, so a resumed job's rate is that of the points computed now.
 *
 * The window is the last YS__RATE_WINDOW seconds (or the last
 * YS__RATE_EVENTS results, when more than 400 a second come), but always
 * reaches back over at least YS__RATE_MIN_EVENTS events: when items take longer than the
 * window, the rate is measured over the last few results instead of falling
 * to zero between them (the old bar showed "0.0 points/s ETA --:--" at 66 %
 * of a job whose items took more than its 10 s window). */
#ifndef YS__RATE_H
#define YS__RATE_H

#include <stddef.h>
#include <stdint.h>

#define YS__RATE_EVENTS     4096 /* events kept */
#define YS__RATE_WINDOW     10.0 /* s */
#define YS__RATE_MIN_EVENTS 4    /* events the window always spans */

typedef struct rate_window {
  double t[YS__RATE_EVENTS];       /* s, when */
  uint64_t total[YS__RATE_EVENTS]; /* points computed up to then */
  size_t head, n;                  /* next slot, events kept */
  uint64_t points;                 /* points computed so far */
} rate_window;

/* Forgets everything. */
void ys__rate_reset(rate_window *r);
/* Computing starts at t (s): the first event, with no points; later calls
 * do nothing. */
void ys__rate_start(rate_window *r, double t);
/* `points` more were computed at t (s, not before the last event). Starts
 * the window at t when it was not started. */
void ys__rate_add(rate_window *r, double t, uint64_t points);
/* Points per second at `now`: points computed since the window's first
 * event over the time since it. NaN while unknown (nothing computed yet). */
double ys__rate_get(const rate_window *r, double now);
/* Seconds until `remaining` more points at that rate; NaN while the rate is
 * unknown, 0 when nothing remains. */
double ys__rate_eta(const rate_window *r, double now, uint64_t remaining);

#endif
