# speed_reuse.sh: the region-2 solves kept across wind speeds
# (yawsweep/sweep.h, ys_sweep_memo). A job of 32 profiles ((shear, veer)
# pairs) at 4 wind speeds across regions 1.5 to 3 on two workers: the
# coordinator cuts it into items of one profile at every wind speed (32
# items, at least 16 profiles per worker), the workers scale region-2
# points from their canonical solves and keep them for the other wind
# speeds (their -v totals say how many), and the table is the in-process
# one bit for bit. The same job on one worker with --no-speed-reuse and
# items of one pair (128 items): nothing scaled from a kept solve, the same
# table.
# ctest-timeout: 120
. "$(dirname "$0")/common.sh"
cat >winds.yaml <<'YAML'
name: winds
turbine: builtin
model:
  resolution: {radial: 12, azimuth: 8}
grid:
  shear: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35]
  veer_deg: [0, 5, 10, 15]
  wind_speed: [5, 7, 9, 14]
  yaw_deg: [-25, 0, 20]
  gain: [0.9, 1.1]
YAML
local_table winds.yaml local.nc

start wa "$YS_EXE" worker $DDS --id reuse-a -v
WA=$LAST_PID
start wb "$YS_EXE" worker $DDS --id reuse-b -v
WB=$LAST_PID
"$YS_EXE" status $DDS --workers 2 --wait 20 >status.log 2>&1 || fail "the workers did not join"
start c1 "$YS_EXE" coordinator winds.yaml --output two.nc --no-progress -v $DDS
wait_exit $LAST_PID 60
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator (2 workers) exited $EXIT_CODE"
expect_line c1.log "job winds: items of 4 pairs \(one profile at every wind speed\)"
expect_line c1.log "points in 32 items, table"
kill -TERM $WA $WB
wait_exit $WA 15
wait_exit $WB 15
# "wind speeds: P pairs and N points scaled ..., canonical points S solved, K kept"
sum() { sed -n "s/.*wind speeds: $1.*/\1/p" wa.log wb.log | awk '{s += $1} END {print s + 0}'; }
SCALED=$(sum '[0-9]* pairs and \([0-9]*\) points scaled')
DIRECT=$(sum '.*scaled from the canonical solves, [0-9]* pairs and \([0-9]*\) points solved')
KEPT=$(sum '.*solved, \([0-9]*\) kept')
echo "2 workers: $SCALED points scaled, $DIRECT solved at their own speed, $KEPT canonical points kept"
[ "$SCALED" -gt 0 ] || fail "no point was scaled from a canonical solve: $(grep 'wind speeds' wa.log wb.log)"
[ "$DIRECT" -gt 0 ] || fail "no point outside region 2 was solved at its own speed"
[ "$KEPT" -gt 0 ] || fail "no canonical solve was kept for another wind speed"
same_table local.nc two.nc

start wc "$YS_EXE" worker $DDS --id reuse-off --no-speed-reuse -v
WC=$LAST_PID
"$YS_EXE" status $DDS --workers 1 --wait 20 >status-off.log 2>&1 || fail "the worker did not join"
start c2 "$YS_EXE" coordinator winds.yaml --output off.nc --pairs-per-item 1 --no-progress $DDS
wait_exit $LAST_PID 90
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator (--no-speed-reuse) exited $EXIT_CODE"
expect_line c2.log "points in 128 items, table"
kill -TERM $WC
wait_exit $WC 15
expect_line wc.log "canonical points 0 solved, 0 kept"
same_table local.nc off.nc
echo "ok"
