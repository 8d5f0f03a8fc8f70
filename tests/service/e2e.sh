# e2e.sh: `yawsweep run` end to end on a small job with two workers: the
# table it writes equals the in-process one bit for bit, and a controller
# (`yawsweep listen`) subscribed during the run receives the same table.
# run passes the journal's options on to its coordinator (--journal-group 1:
# a group for every result).
# ctest-timeout: 40
. "$(dirname "$0")/common.sh"
local_table "$YS_DATA/small.yaml" local.nc

start listen "$YS_EXE" listen $DDS --count 1 --output heard.nc --timeout 30
LISTEN=$LAST_PID
start run "$YS_EXE" run "$YS_DATA/small.yaml" --workers 2 --output run.nc --journal-group 1 $DDS
RUN=$LAST_PID
wait_exit $RUN 30
[ "$EXIT_CODE" -eq 0 ] || fail "yawsweep run exited $EXIT_CODE"
grep -Eq "^table: /.*/run.nc$" run.log || fail "run did not say where the table is"
grep -q "job small done: 90 points (0 failed, [0-9]* flagged" run.log || fail "no completion summary"
same_table local.nc run.nc
grep -Eq "job small: journal ([0-9]+) results in [0-9]+ groups? \(1\.0 a group\)" run.log ||
  fail "the coordinator did not take --journal-group 1: $(grep 'journal .* results in' run.log)"

wait_exit $LISTEN 20
[ "$EXIT_CODE" -eq 0 ] || fail "listen exited $EXIT_CODE"
grep -q "^table small: " listen.log || fail "listen printed no summary"
same_table run.nc heard.nc
echo "ok"
