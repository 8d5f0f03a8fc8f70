# table_cache.sh: the root tables shared by the workers of a host
# (yawsweep/rotor.h, ys_table_cache_use; docs/performance.md). A job across
# regions 1.5 to 3 (several pitch nodes) on two workers sharing a cold
# cache folder: they write what they build, and the table is the
# in-process one bit for bit, and between them they build each chunk once
# (what one worker alone builds). Two new workers on the warm folder build
# nothing (every chunk read). A worker with --no-table-cache, and
# `yawsweep run` with a budget too small for the job (4 MiB), make the same table;
# a worker given a folder it must refuse says why and computes anyway.
# ctest-timeout: 150
. "$(dirname "$0")/common.sh"
cat >tc.yaml <<'YAML'
name: tc
turbine: builtin
model:
  resolution: {radial: 12, azimuth: 8}
grid:
  shear: [0.0, 0.15, 0.3]
  veer_deg: [0, 10]
  wind_speed: [5, 9, 13, 17]
  yaw_deg: [-25, 0, 20]
  gain: [0.9, 1.1]
YAML
local_table tc.yaml local.nc
CACHE=$YS_WORK/tc-cache

# field N: the Nth number of the workers' "root tables:" line, summed over logs
field() {
  _n=$1
  shift
  sed -n 's/.*root tables: \(.*\)/\1/p' "$@" | tr -c '0-9\n' ' ' |
    awk -v n="$_n" '{s += $n} END {print s + 0}'
}

# run_workers TAG N ARGS...: N workers with ARGS, the job, the table TAG.nc
run_workers() {
  _tag=$1
  _n=$2
  shift 2
  _pids=""
  _logs=""
  for _i in $(seq 1 "$_n"); do
    start "$_tag-w$_i" "$YS_EXE" worker $DDS --id "$_tag-$_i" -v "$@"
    _pids="$_pids $LAST_PID"
    _logs="$_logs $_tag-w$_i.log"
  done
  "$YS_EXE" status $DDS --workers "$_n" --wait 20 >"status-$_tag.log" 2>&1 ||
    fail "the $_tag workers did not join"
  start "c-$_tag" "$YS_EXE" coordinator tc.yaml --output "$_tag.nc" --no-progress $DDS
  wait_exit $LAST_PID 90
  [ "$EXIT_CODE" -eq 0 ] || fail "coordinator ($_tag) exited $EXIT_CODE"
  kill -TERM $_pids
  for _p in $_pids; do
    wait_exit "$_p" 15
  done
  LOGS=$_logs
  # "N chunks built, R read from the host's cache, W written to it, X rejected, F not written"
  BUILT=$(field 1 $LOGS)
  READ=$(field 2 $LOGS)
  WRITTEN=$(field 3 $LOGS)
  REJECTED=$(field 4 $LOGS)
  echo "$_tag: $BUILT chunks built, $READ read, $WRITTEN written, $REJECTED rejected"
  same_table local.nc "$_tag.nc"
}

run_workers cold 2 --table-cache "$CACHE"
[ "$BUILT" -gt 0 ] || fail "the cold workers built nothing"
[ "$WRITTEN" -gt 0 ] || fail "the cold workers wrote nothing to the cache"
[ "$REJECTED" -eq 0 ] || fail "chunks rejected in a fresh folder"
COLD_BUILT=$BUILT
[ "$(stat -c %a "$CACHE")" = 700 ] || fail "the cache folder is not mode 0700"

run_workers warm 2 --table-cache "$CACHE"
[ "$BUILT" -eq 0 ] || fail "the warm workers built $BUILT chunks"
[ "$READ" -gt 0 ] || fail "the warm workers read nothing from the cache"

run_workers off 1 --no-table-cache
[ "$READ" -eq 0 ] || fail "--no-table-cache read from the cache"
[ "$BUILT" -gt 0 ] || fail "--no-table-cache built nothing"
expect_line off-w1.log "cache off"
echo "one worker alone built $BUILT chunks, two sharing a cold folder $COLD_BUILT"
# Each chunk is built once on the host: a worker leaves a chunk another is
# building (its claim) and reads it when written. The union of the chunks
# is the job's, so two workers build what one builds alone (5 % slack for
# a claim given up under load).
[ "$COLD_BUILT" -le $((BUILT * 105 / 100)) ] ||
  fail "two workers on a cold folder built $COLD_BUILT chunks, one alone $BUILT"

# a folder others can write: refused with its name, the table still made
mkdir -m 777 open-dir
chmod 777 open-dir
run_workers open 1 --table-cache "$YS_WORK/open-dir"
expect_line open-w1.log "table cache folder '$YS_WORK/open-dir': writable by other users"
[ "$READ" -eq 0 ] || fail "a refused folder was read"

# yawsweep run: the options reach its workers; a 4 MiB budget (two slot files' marks)
"$YS_EXE" run tc.yaml -n 2 --output run.nc --no-progress --table-cache "$YS_WORK/run-cache" \
  --table-cache-max 4M $DDS >run.log 2>&1 || fail "yawsweep run failed: $(tail -5 run.log)"
same_table local.nc run.nc
# the files' allocated blocks (du counts the folder itself too, and a disk
# file system's extent blocks: an eighth more allowed)
USED=$(find "$YS_WORK/run-cache" -type f -exec stat -c %b {} + | awk '{s += $1} END {print int(s / 2)}')
echo "yawsweep run with a 4 MiB budget: the files take $USED KiB"
[ "$USED" -gt 0 ] && [ "$USED" -le 4608 ] || fail "the files take $USED KiB of a 4 MiB budget"
echo "ok"
