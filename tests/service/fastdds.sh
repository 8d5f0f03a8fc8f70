# fastdds.sh: another vendor on the bus. A subscriber that an outside
# integrator would write with eProsima Fast DDS 2.9 (Debian), built from
# idl/yawsweep.idl with plain `fastddsgen` (tests/interop/fastdds_sub.cpp),
# joins on loopback only (tests/interop/fastdds-loopback.xml: 127.0.0.1, no
# multicast) with the QoS docs/dds.md gives every subscriber (RELIABLE,
# TRANSIENT_LOCAL, KEEP_LAST 1). As a late joiner it receives a table that
# `yawsweep serve` published before it existed (a Table header and five
# TableChunk samples, put together and checked by their hash chain as
# docs/dds.md describes), with every value equal to the file's; then, during a run, every Result (each of the job's items,
# though the workers' instances end when the job does) and the Progress
# stream to its final DONE sample. Skips when Fast DDS is not installed.
# Cyclone's discovery tag is a Cyclone extension: this test keeps to its
# own domain id instead.
# ctest-timeout: 90
. "$(dirname "$0")/common.sh"
if [ -z "${YS_FASTDDS_SUB:-}" ] || [ ! -x "$YS_FASTDDS_SUB" ]; then
  echo "skipped: Fast DDS 2.9 is not installed (Debian packages fastddsgen and libfastrtps-dev;" \
    "scripts/install-deps.sh installs them), so there is no Fast DDS subscriber to build"
  exit 77
fi
PROFILE="$YS_SOURCE/tests/interop/fastdds-loopback.xml"
NOTAG="--domain $YS_DOMAIN --dds-config $YS_DDS_CONFIG"
local_table "$YS_DATA/small.yaml" small.nc
"$YS_TOOL" dump small.nc small.expect || fail "dumping small.nc"

# In chunks of 20 records (90 cells and 9 references: 5 chunks), so that the
# subscriber puts a table together from several TableChunk samples.
start serve "$YS_EXE" serve small.nc $NOTAG --chunk-records 20
wait_for_line serve.log "serving table small \(90 points in 5 chunks\)" 20
sleep 1 # the table is published well before the subscriber exists
# Under the sanitizers, libfastrtps 2.9 itself trips ASan's new/delete size
# check when its readers are deleted (~RTPSReader, eProsima's code): that
# one check is off for this process only.
ASAN_OPTIONS="${ASAN_OPTIONS:-}:new_delete_type_mismatch=0" \
  start sub "$YS_FASTDDS_SUB" "$PROFILE" "$YS_DOMAIN" "$YS_WORK" 60 1
SUB=$LAST_PID
wait_for_line sub.log "^table small [0-9a-f]{16} 90 5$" 30
grep -q "^bad-" sub.log && fail "the subscriber refused a chunk or table: $(grep '^bad-' sub.log)"
cmp -s small.dump small.expect || fail "the table Fast DDS received differs from the file: $(diff small.dump small.expect | head -5)"

start w1 "$YS_EXE" worker $NOTAG --id fd1 --item-delay 0.1
start w2 "$YS_EXE" worker $NOTAG --id fd2 --item-delay 0.1
"$YS_EXE" status $NOTAG --workers 2 --wait 20 >status.log 2>&1 || fail "the workers did not join"
# Whole pairs (20 items of 3 points), as the checks below count them.
start c "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output many.nc --yaws-per-item off \
  --no-progress $NOTAG
wait_exit $LAST_PID 60
[ "$EXIT_CODE" -eq 0 ] || fail "the coordinator exited $EXIT_CODE"
wait_exit $SUB 30
[ "$EXIT_CODE" -eq 0 ] || fail "the Fast DDS subscriber exited $EXIT_CODE"
ITEMS=$(sed -n 's/^result many \([0-9]*\) 0 3$/\1/p' sub.log | sort -un | wc -l)
[ "$ITEMS" -eq 20 ] || fail "Fast DDS received results of $ITEMS of the 20 items"
grep -Eq "^result many [0-9]+ -?[0-9]+ [0-9]+$" sub.log || fail "no result line"
grep "^result many" sub.log | grep -vq " 0 3$" && fail "a result with a failure status or the wrong cell count"
expect_line sub.log "^progress many 1 20 20 60 60$"
NP=$(count_lines sub.log "^progress many ")
[ "$NP" -ge 2 ] || fail "only $NP Progress samples reached Fast DDS"
# items_done never goes back.
sed -n 's/^progress many [0-9]* \([0-9]*\) .*/\1/p' sub.log | awk 'NR > 1 && $1 < last {bad = 1} {last = $1} END {exit bad}' ||
  fail "Progress went backwards at Fast DDS"
echo "Fast DDS received the served table as a late joiner (values equal), $ITEMS of 20 results and $NP Progress samples"
echo "ok"
