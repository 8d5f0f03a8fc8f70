# worker_kill.sh: a worker killed (SIGKILL) in the middle of an item is
# noticed by the coordinator within 3 s (DDS liveliness of its status, 1 s
# lease), its items go to the other worker, and the table is the same bits as
# a clean in-process computation. Then the same with the job's pairs cut into
# runs of one yaw (the killed worker held runs, maybe a reference it had
# solved itself): the same bits again. Prints the measured detection time.
# ctest-timeout: 60
. "$(dirname "$0")/common.sh"
local_table "$YS_DATA/many.yaml" local.nc

# Slow items, so that the victim is always in the middle of one.
start victim "$YS_EXE" worker $DDS --id victim --item-delay 0.6
VICTIM=$LAST_PID
start survivor "$YS_EXE" worker $DDS --id survivor --item-delay 0.1
"$YS_EXE" status $DDS --workers 2 --wait 20 >status.log 2>&1 || fail "the workers did not join"
start coord "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output kill.nc --no-progress $DDS
COORD=$LAST_PID
wait_for_line coord.log "worker victim joined" 20
sleep 1
grep -q "job many done" coord.log && fail "the job finished before the kill"
T0=$(now_ms)
kill -KILL $VICTIM
wait_line_ms coord.log "worker victim lost" 10
DT=$((SEEN_MS - T0))
echo "detection: SIGKILLed worker noticed after $DT ms"
grep "worker victim lost" coord.log
[ "$DT" -lt 3000 ] || fail "the killed worker was noticed only after $DT ms"
expect_line coord.log "worker victim lost \(no longer alive\) .*; [1-9][0-9]* items? reassigned"
wait_exit $COORD 30
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator exited $EXIT_CODE"
same_table local.nc kill.nc

# Yaw runs: 20 pairs x 3 runs of 1 yaw = 60 items; a fresh victim.
start victim2 "$YS_EXE" worker $DDS --id victim2 --item-delay 0.3
VICTIM2=$LAST_PID
"$YS_EXE" status $DDS --workers 2 --wait 20 >status2.log 2>&1 || fail "the second victim did not join"
start coord2 "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output kill-runs.nc --yaws-per-item 1 \
  --no-progress $DDS
COORD2=$LAST_PID
wait_for_line coord2.log "points in 60 items \(each pair in 3 runs of up to 1 yaws\)" 20
wait_for_line coord2.log "worker victim2 joined" 20
sleep 1
grep -q "job many done" coord2.log && fail "the job of yaw runs finished before the kill"
kill -KILL $VICTIM2
wait_for_line coord2.log "worker victim2 lost" 10
expect_line coord2.log "worker victim2 lost \(no longer alive\) .*; [1-9][0-9]* items? reassigned"
wait_exit $COORD2 40
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator (yaw runs) exited $EXIT_CODE"
grep -q "rejected result" coord2.log && fail "a result was rejected: $(grep "rejected result" coord2.log)"
same_table local.nc kill-runs.nc
echo "ok"
