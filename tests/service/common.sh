# common.sh: sourced by the service tests. Sets up a clean work directory,
# the DDS options every process gets (the loopback configuration, this
# test's domain id and a discovery tag unique to this invocation), and
# helpers to start processes, wait for them with a timeout and clean up.
# Processes are only ever signalled by the PIDs this script started.
set -u

: "${YS_EXE:?}" "${YS_TOOL:?}" "${YS_DOMAIN:?}" "${YS_DDS_CONFIG:?}" "${YS_DATA:?}" "${YS_WORK:?}"

TEST_NAME=$(basename "$0" .sh)
rm -rf "$YS_WORK"
mkdir -p "$YS_WORK"
cd "$YS_WORK" || exit 1

TAG="ystest-$TEST_NAME-$$-$(date +%s)"
DDS="--domain $YS_DOMAIN --dds-config $YS_DDS_CONFIG --dds-tag $TAG"
# The workers' shared root tables (yawsweep/rotor.h): a folder of this
# test's own, so that no test reads what another left (the tables are the
# same bits either way) and nothing is left in /dev/shm.
YAWSWEEP_TABLE_CACHE="$YS_WORK/table-cache"
export YAWSWEEP_TABLE_CACHE
# Belt and braces: nothing in a test may fall back to Cyclone's default.
CYCLONEDDS_URI="file://$YS_DDS_CONFIG"
export CYCLONEDDS_URI

PIDS=""

# start NAME CMD ARGS...: runs CMD in the background, output in NAME.log;
# its PID is in $LAST_PID and remembered for the cleanup.
start() {
  _name=$1
  shift
  "$@" >"$YS_WORK/$_name.log" 2>&1 &
  LAST_PID=$!
  PIDS="$PIDS $LAST_PID"
}

# wait_exit PID SECONDS: waits for PID to exit; its status in $EXIT_CODE.
# Fails the test when it is still running after SECONDS.
wait_exit() {
  _pid=$1
  _deadline=$(( $(date +%s) + $2 ))
  while kill -0 "$_pid" 2>/dev/null; do
    if [ "$(date +%s)" -ge "$_deadline" ]; then
      fail "process $_pid still running after $2 s"
    fi
    sleep 0.1
  done
  wait "$_pid"
  EXIT_CODE=$?
}

# wait_for_line FILE REGEX SECONDS: waits until FILE has a line matching REGEX.
wait_for_line() {
  _deadline=$(( $(date +%s) + $3 ))
  while ! grep -Eq -- "$2" "$1" 2>/dev/null; do
    if [ "$(date +%s)" -ge "$_deadline" ]; then
      fail "no line matching /$2/ in $1 after $3 s"
    fi
    sleep 0.1
  done
}

# now_ms: wall-clock milliseconds.
now_ms() {
  echo $(( $(date +%s%N) / 1000000 ))
}

# wait_line_ms FILE REGEX SECONDS: like wait_for_line, polling every 20 ms;
# sets SEEN_MS to the wall-clock milliseconds at which the line was seen.
wait_line_ms() {
  _deadline=$(( $(date +%s) + $3 ))
  while ! grep -Eq -- "$2" "$1" 2>/dev/null; do
    if [ "$(date +%s)" -ge "$_deadline" ]; then
      fail "no line matching /$2/ in $1 after $3 s"
    fi
    sleep 0.02
  done
  SEEN_MS=$(now_ms)
}

# count_lines FILE REGEX: number of lines matching.
count_lines() {
  grep -Ec -- "$2" "$1" 2>/dev/null || true
}

# wait_count FILE REGEX N SECONDS WHY: waits until FILE has at least N lines
# matching REGEX, polling every 20 ms; after SECONDS it fails saying WHY.
wait_count() {
  _deadline=$(( $(date +%s) + $4 ))
  while [ "$(count_lines "$1" "$2")" -lt "$3" ]; do
    [ "$(date +%s)" -lt "$_deadline" ] || fail "$5"
    sleep 0.02
  done
}

# expect_line FILE REGEX: fails unless FILE has a line matching REGEX.
expect_line() {
  grep -Eq -- "$2" "$1" || fail "no line matching /$2/ in $1"
}

dump_logs() {
  for _f in "$YS_WORK"/*.log; do
    [ -f "$_f" ] || continue
    echo "---- $(basename "$_f")" >&2
    tail -n 40 "$_f" >&2
  done
}

fail() {
  echo "FAIL ($TEST_NAME): $*" >&2
  dump_logs
  exit 1
}

cleanup() {
  for _p in $PIDS; do
    kill -TERM "$_p" 2>/dev/null
  done
  _deadline=$(( $(date +%s) + 5 ))
  for _p in $PIDS; do
    while kill -0 "$_p" 2>/dev/null && [ "$(date +%s)" -lt "$_deadline" ]; do
      sleep 0.1
    done
    kill -KILL "$_p" 2>/dev/null
  done
  wait 2>/dev/null
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# same_table A B: values bit for bit equal.
same_table() {
  "$YS_TOOL" compare "$1" "$2" || fail "tables $1 and $2 differ"
}

# local_table JOB OUT: the in-process reference.
local_table() {
  "$YS_TOOL" local "$1" "$2" || fail "local computation of $1 failed"
}
