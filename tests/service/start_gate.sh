# start_gate.sh: with --expect-workers N a job's first item waits until the
# workers whose readers of the job and of its assignments have matched the
# coordinator's writers bring N compute threads, so that every expected
# worker starts with the job at hand. Two workers expected, the second
# joining a second after the first: nothing is assigned before it joins,
# then both compute and the table is the in-process one. Then two expected
# and only one there: the job starts --start-wait s after that worker
# matched, and says so.
# ctest-timeout: 90
. "$(dirname "$0")/common.sh"
local_table "$YS_DATA/many.yaml" local.nc

start w1 "$YS_EXE" worker $DDS --id w1 --item-delay 0.05
W1=$LAST_PID
start coord "$YS_EXE" coordinator "$YS_DATA/many.yaml" --expect-workers 2 --start-wait 30 \
  --output gate.nc --no-progress -v -v $DDS
COORD=$LAST_PID
wait_for_line coord.log "worker w1 joined" 20
sleep 1
grep -q "first assignment" coord.log && fail "an item was assigned before the second worker joined"
grep -q "job many item" coord.log && fail "a result came before the second worker joined"
start w2 "$YS_EXE" worker $DDS --id w2 --item-delay 0.05
W2=$LAST_PID
wait_exit $COORD 40
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator exited $EXIT_CODE"
expect_line coord.log "job many: first assignment .* s after publication, 2 compute threads reachable"
grep -Eq "worker w1: [1-9][0-9]* items" coord.log || fail "w1 got no work"
grep -Eq "worker w2: [1-9][0-9]* items" coord.log || fail "w2 got no work"
same_table local.nc gate.nc

# Two expected, one there: the second worker leaves first.
kill -TERM $W2
wait_exit $W2 20
start coord2 "$YS_EXE" coordinator "$YS_DATA/many.yaml" --expect-workers 2 --start-wait 1 \
  --output gate2.nc --no-progress -v $DDS
wait_exit $LAST_PID 40
[ "$EXIT_CODE" -eq 0 ] || fail "second coordinator exited $EXIT_CODE"
expect_line coord2.log "job many: starting with 1 of the 2 compute threads expected \(waited [1-9]\.[0-9] s\)"
grep -Eq "worker w1: [1-9][0-9]* items" coord2.log || fail "w1 got no work from the second coordinator"
same_table local.nc gate2.nc
kill -TERM $W1
echo "ok"
