/* test_progress.c: what the coordinator's progress bar and Progress samples
 * say (coordinator/rate.c, progress.c), on made-up clocks: points per second
 * over a moving window that always spans the last few results, so that a job
 * whose items take longer than the window shows a rate and an ETA instead of
 * "0.0 points/s ETA --:--"; a resumed job's rate counts only the points
 * computed now (the journal's never enter); and the bar line's text. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ys__coord.h"
#include "ys__rate.h"
#include "ys_test.h"

/* Nothing computed yet: no rate, no ETA; the first result gives a rate over
 * the time since computing started. */
static void rate_unknown_then_first_result(void **state)
{
  (void)state;
  rate_window r;
  ys__rate_reset(&r);
  assert_true(isnan(ys__rate_get(&r, 5.0)));
  ys__rate_start(&r, 10.0);
  assert_true(isnan(ys__rate_get(&r, 12.0)));
  assert_true(isnan(ys__rate_eta(&r, 12.0, 100)));
  ys__rate_add(&r, 12.0, 50);
  ys_assert_near(ys__rate_get(&r, 12.0), 25.0, 1e-12);
  ys_assert_near(ys__rate_get(&r, 15.0), 10.0, 1e-12); /* the pace since the start */
  ys_assert_near(ys__rate_eta(&r, 15.0, 100), 10.0, 1e-12);
  assert_true(ys__rate_eta(&r, 15.0, 0) == 0.0);
}

/* Items that take longer than the window (here 30 s each, 60 points): the
 * old bar's 10 s window held no result and showed 0.0 points/s and no ETA
 * between results; now the rate is the last results' pace. */
static void rate_long_items(void **state)
{
  (void)state;
  rate_window r;
  ys__rate_reset(&r);
  ys__rate_start(&r, 0.0);
  for (int k = 1; k <= 6; k++)
    ys__rate_add(&r, 30.0 * k, 60);
  /* 66 % of a 540-point job, 20 s after the last result. */
  const double now = 200.0;
  const double rate = ys__rate_get(&r, now);
  printf("    rate %.3f points/s, ETA %.0f s\n", rate, ys__rate_eta(&r, now, 180));
  assert_true(rate > 0);
  /* Over the last YS__RATE_MIN_EVENTS results: 4 x 60 points since the
   * event before them (t = 60), 140 s ago. */
  ys_assert_near(rate, 240.0 / 140.0, 1e-12);
  assert_true(isfinite(ys__rate_eta(&r, now, 180)));
}

/* Many quick results: only the last YS__RATE_WINDOW seconds count, so a
 * change of pace shows within the window. */
static void rate_window_follows_pace(void **state)
{
  (void)state;
  rate_window r;
  ys__rate_reset(&r);
  ys__rate_start(&r, 0.0);
  double t = 0;
  for (int k = 0; k < 100; k++) /* 10 points/s for 100 s */
    ys__rate_add(&r, t += 1.0, 10);
  ys_assert_near(ys__rate_get(&r, t), 10.0, 1e-9);
  for (int k = 0; k < 40; k++) /* then 40 points/s */
    ys__rate_add(&r, t += 0.25, 10);
  ys_assert_near(ys__rate_get(&r, t), 40.0, 1e-9);
  /* More events than the ring holds: still the window's rate. */
  for (int k = 0; k < 3 * YS__RATE_EVENTS; k++)
    ys__rate_add(&r, t += 0.01, 1);
  ys_assert_near(ys__rate_get(&r, t), 100.0, 1e-6);
}

/* A resumed job: 900 of 1000 points came from the journal and are never
 * added; the rate is that of the points computed now. */
static void rate_resumed_counts_only_computed(void **state)
{
  (void)state;
  rate_window r;
  ys__rate_reset(&r);
  ys__rate_start(&r, 100.0);
  ys__rate_add(&r, 102.0, 20);
  ys__rate_add(&r, 104.0, 20);
  ys_assert_near(ys__rate_get(&r, 104.0), 10.0, 1e-12);
  ys_assert_near(ys__rate_eta(&r, 104.0, 1000 - 900 - 40), 6.0, 1e-12);
  /* A rate before any start event: the first result starts it. */
  rate_window s;
  ys__rate_reset(&s);
  ys__rate_add(&s, 7.0, 5);
  assert_true(isnan(ys__rate_get(&s, 7.0)));
  ys__rate_add(&s, 8.0, 5);
  ys_assert_near(ys__rate_get(&s, 8.0), 10.0, 1e-12);
}

/* The bar line: a known rate and ETA are printed, unknown ones as "--" and
 * "--:--", never as 0.0. */
static void bar_line_text(void **state)
{
  (void)state;
  char line[256];
  ys__progress_line(line, sizeof(line), 380, 837, 830.14, 0.55, 2, 0);
  printf("    %s\n", line);
  assert_string_equal(
      line, "[##########--------------]  45% 380/837 points  830.1 points/s  ETA 0:00  2 workers");
  ys__progress_line(line, sizeof(line), 360, 540, 1.714, 105.0, 1, 3);
  assert_string_equal(line, "[################--------]  66% 360/540 points  1.7 points/s  ETA "
                            "1:45  1 worker  3 rejected");
  ys__progress_line(line, sizeof(line), 0, 540, NAN, NAN, 0, 0);
  assert_string_equal(
      line, "[------------------------]   0% 0/540 points  -- points/s  ETA --:--  0 workers "
            "(waiting for workers)");
  ys__progress_line(line, sizeof(line), 10, 540, 2.0, 4000.0, 1, 0);
  assert_non_null(strstr(line, "ETA 1:06:40"));
  /* A short buffer is cut, not overrun. */
  char small[16];
  ys__progress_line(small, sizeof(small), 10, 540, 2.0, 4000.0, 1, 7);
  assert_int_equal(strlen(small), sizeof(small) - 1);
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rate_unknown_then_first_result),
      cmocka_unit_test(rate_long_items),
      cmocka_unit_test(rate_window_follows_pace),
      cmocka_unit_test(rate_resumed_counts_only_computed),
      cmocka_unit_test(bar_line_text),
  };
  return ys_test_main(tests, sizeof(tests) / sizeof(tests[0]), argc, argv);
}
