# hostile.sh: a hostile publisher on the same domain (ys_hostile, hostile.c)
# sends garbage results (other job, wrong hash, item out of range, wrong pair
# or yaw range, unknown worker, assignments never made, stale sequence
# number, wrong lengths, NaN, infinity, unknown status codes, a reference one
# bit off the pair's, an answer computed with a reference its assignment did
# not carry, replays) and fake worker
# statuses (implausible values, an id of a live worker, and a ghost that takes
# items and never answers), and an assignment outside the grid to a real
# worker (ignored by it). The table is the same bits as a clean
# computation, and every rejection is counted: the coordinator's summary and
# `yawsweep status` show exactly the counts of what was sent. The job is cut
# into yaw runs (--yaws-per-item 2: 9 pairs x 3 runs = 27 items), so that the
# yaw range and the pair's reference are checked too.
# ctest-timeout: 60
. "$(dirname "$0")/common.sh"
: "${YS_HOSTILE:?}"
local_table "$YS_DATA/small.yaml" local.nc

start hostile "$YS_HOSTILE" --domain "$YS_DOMAIN" --dds-config "$YS_DDS_CONFIG" --dds-tag "$TAG" \
  --job small --timeout 30
HOSTILE=$LAST_PID
start w1 "$YS_EXE" worker $DDS --id honest-1 --item-delay 0.3
start w2 "$YS_EXE" worker $DDS --id honest-2 --item-delay 0.3
"$YS_EXE" status $DDS --workers 3 --wait 20 >status0.log 2>&1 || fail "the workers (and the ghost) did not join"
start coord "$YS_EXE" coordinator "$YS_DATA/small.yaml" --output hostile.nc --no-progress \
  --item-timeout 3 --yaws-per-item 2 --serve $DDS
COORD=$LAST_PID
wait_for_line coord.log "job small done" 40
wait_exit $HOSTILE 30
[ "$EXIT_CODE" -eq 0 ] || fail "the hostile publisher exited $EXIT_CODE"
grep -q "all acknowledged" hostile.log || fail "the hostile publisher did not get everything out"
same_table local.nc hostile.nc

# While the coordinator serves the table, its last Progress carries the counts.
"$YS_EXE" status $DDS --wait 2 >status.log 2>&1 || fail "status failed"
kill -TERM $COORD
wait_exit $COORD 20
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator exited $EXIT_CODE"
cat coord.log
cat status.log

# check LOG COUNT REASON: the summary line in the coordinator log (results)
check_result() {
  _s=s
  [ "$1" -eq 1 ] && _s=
  expect_line coord.log "job small: rejected $1 result$_s: $2\$"
  expect_line status.log "^  rejected $1 result: $2\$"
}
check_status() {
  _s=es
  [ "$1" -eq 1 ] && _s=
  expect_line coord.log "  rejected $1 worker status$_s: $2\$"
  expect_line status.log "^  rejected $1 status: $2\$"
}
check_result 1 "job hash differs from the job's"
check_result 1 "item out of range"
check_result 1 "pair range does not match the item"
check_result 1 "yaw range does not match the item"
check_result 1 "reference differs from the pair's, bit for bit"
check_result 1 "computed with a reference the assignment did not carry"
check_result 1 "from an unknown worker"
check_result 2 "item was not assigned to that worker"
check_result 1 "answers an assignment older than this coordinator"
check_result 1 "reference length does not match the pairs"
check_result 1 "cell count does not match the pairs x yaw x gain"
check_result 1 "item status neither 0 nor a refusal"
check_result 1 "compute time not finite or negative"
check_result 1 "reference neither finite nor an explicit failure"
check_result 1 "a cell has an unknown status code"
check_result 1 "a cell is neither finite nor an explicit failure"
expect_line coord.log "points in 27 items \(each pair in 3 runs of up to 2 yaws\)"
expect_line coord.log "; [0-9]+ duplicate, 17 rejected; table"
expect_line status.log ", 17 rejected, [0-9]+ duplicate"
DUP=$(sed -n 's/.*; \([0-9][0-9]*\) duplicate, .*/\1/p' coord.log | tail -n 1)
[ "${DUP:-0}" -ge 2 ] || fail "the two replays were not both counted as duplicates ($DUP)"
expect_line coord.log "  1 result for jobs of other coordinators ignored"
expect_line status.log ", 1 result for other jobs"

check_status 1 "protocol version differs"
check_status 1 "worker id empty or not printable"
check_status 1 "pid not positive"
check_status 1 "version or host not printable"
check_status 1 "unknown state"
check_status 2 "capacity outside 1..256"
check_status 1 "load or queue implausible"
check_status 1 "heartbeat period outside \(0, 60\] s"
check_status 1 "heartbeat counter zero"
check_status 1 "totals not finite or negative"
check_status 1 "heartbeat counter went backwards"
check_status 1 "worker id in use by another live process"
expect_line status.log ", 13 statuses rejected"
# The ghost took items and never answered: the item timeout took them back.
expect_line coord.log "worker ghost/1: item [0-9]+ of small without a result for .* \(item timeout\)"
expect_line coord.log "job small: [0-9]+ items? reassigned \([1-9][0-9]* after the item timeout\)"
# The real worker ignored the assignment outside the grid (and lived on).
VICTIM=$(sed -n 's/^hostile: assignment to \([^ ]*\) for item.*/\1/p' hostile.log)
case $VICTIM in honest-1) VLOG=w1.log ;; honest-2) VLOG=w2.log ;; *) fail "no bad assignment sent ($VICTIM)" ;; esac
expect_line "$VLOG" "ignoring an assignment that does not fit job small \(item 30, pairs 0\.\.4000000000, yaws "
# The escape sequence in a fake id never reached the log.
if grep -q "$(printf '\033')" coord.log; then fail "an escape sequence reached the log"; fi
REJ=$(sed -n 's/.*; [0-9]* duplicate, \([0-9]*\) rejected; table.*/\1/p' coord.log)
echo "rejections counted: $REJ results, 13 statuses, 1 result for another job, $DUP duplicates"
echo "ok"
