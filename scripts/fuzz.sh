#!/bin/sh
# Builds the libFuzzer targets (clang, -DYS_FUZZ=ON: ASan + UBSan + coverage)
# in build-fuzz/ and runs each for a bounded time over its seed corpus in
# fuzz/corpus/<target>/, then prints executions and crashes per target.
# Exits non-zero if any target crashed, leaked, tripped UBSan, timed out or
# ran out of memory; the reproducer is kept in build-fuzz/fuzz-artifacts/.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    (default: 30 s, all)
#   scripts/fuzz.sh --runs N [SECONDS_CAP] [TARGET...]
#
# --runs N runs each target for N executions (libFuzzer's -runs), or until
# SECONDS_CAP (default 14400) if that comes first; the summary says which.
# YS_FUZZ_PARALLEL=K runs K targets at once (default 1); YS_FUZZ_PROCS=P runs
# P processes of each target over its shared corpus, with N / P executions
# each (default 1: one process, the count libFuzzer prints; 2 on this
# machine's 2 cores reaches 10^7 in about 40 min for the slowest target).
#
# Environment: YS_FUZZ_BUILD_DIR (default build-fuzz), CC (default clang),
# YS_FUZZ_TIMEOUT (seconds one input may take, default 10), YS_FUZZ_TMP
# (the targets' scratch folder, default /dev/shm).
# Reproduce a finding: build-fuzz/fuzz/<target> <artifact file>, with
# YS_FUZZ_VERBOSE=1 to see the parser's status and diagnostic.
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)

runs=""
if [ "${1:-}" = "--runs" ]; then
  runs=${2:-}
  case $runs in
    '' | *[!0-9]*) echo "fuzz.sh: --runs needs a whole number, got '$runs'" >&2; exit 2 ;;
  esac
  shift 2
  seconds=${1:-14400}
else
  seconds=${1:-30}
fi
[ $# -gt 0 ] && shift
case $seconds in
  '' | *[!0-9]*) echo "fuzz.sh: SECONDS_PER_TARGET must be a whole number, got '$seconds'" >&2; exit 2 ;;
esac
build=${YS_FUZZ_BUILD_DIR:-$root/build-fuzz}
timeout=${YS_FUZZ_TIMEOUT:-10}
jobs=$(nproc 2>/dev/null || echo 2)

./scripts/install-deps.sh
CC=${CC:-clang}
export CC
if ! command -v "$CC" >/dev/null 2>&1; then
  echo "fuzz.sh: $CC not found; libFuzzer needs clang (scripts/install-deps.sh)" >&2
  exit 2
fi
cmake -S . -B "$build" -DYS_FUZZ=ON -DYS_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs" >/dev/null

if [ $# -gt 0 ]; then
  targets=$*
else
  targets=$(cat "$build/fuzz/targets.txt")
fi

# Scratch files of the targets go to a TMPDIR of our own, removed at the end
# even when a crash left a target's folder behind: in memory (/dev/shm) when
# there is one, since the file parsers' targets write every input to a
# file (YS_FUZZ_TMP chooses another place).
if [ -n "${YS_FUZZ_TMP:-}" ]; then
  tmp="$YS_FUZZ_TMP/yawsweep-fuzz-$$"
elif [ -d /dev/shm ] && [ -w /dev/shm ]; then
  tmp="/dev/shm/yawsweep-fuzz-$$"
else
  tmp="$build/fuzz-tmp"
fi
rm -rf "$tmp"
mkdir -p "$tmp" "$build/fuzz-logs"
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

# Leaks are findings; UBSan stops at its first report (the build also says
# so), and ASan's own report is enough (no core dumps).
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:disable_coredump=1}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS UBSAN_OPTIONS

parallel=${YS_FUZZ_PARALLEL:-1}
procs=${YS_FUZZ_PROCS:-1}
case $procs in
  '' | *[!0-9]* | 0) echo "fuzz.sh: YS_FUZZ_PROCS must be a whole number >= 1, got '$procs'" >&2; exit 2 ;;
esac
failed=0
summary=""
# run_target T: fuzzes one target; its summary line goes to
# fuzz-logs/T.summary, and fuzz-logs/T.failed exists when it crashed.
run_target() {
  t=$1
  exe="$build/fuzz/$t"
  seeds="$root/fuzz/corpus/$t"
  # New inputs go to the build's corpus; the seeds in the repository are
  # read, never written.
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  start="$build/fuzz-logs/$t.start"
  touch "$start"
  dict=""
  [ -f "$root/fuzz/dict/$t.dict" ] && dict="-dict=$root/fuzz/dict/$t.dict"
  log="$build/fuzz-logs/$t.log"
  if [ -n "$runs" ]; then
    echo "fuzz.sh: $t for $runs executions, at most ${seconds} s (log: $log)"
  else
    echo "fuzz.sh: $t for ${seconds} s (log: $log)"
  fi
  # stdin from /dev/null: a fuzzed path naming /dev/stdin must not wait for
  # a terminal. Each target has a scratch TMPDIR of its own.
  # YS_FUZZ_PROCS processes of the target share its corpus (each picks up
  # the others' new inputs), each with its share of --runs; the counts add.
  rc=0
  runs_opt=""
  [ -n "$runs" ] && runs_opt="-runs=$(((runs + procs - 1) / procs))"
  i=1
  pids=""
  while [ $i -le "$procs" ]; do
    mkdir -p "$tmp/$t/$i"
    TMPDIR="$tmp/$t/$i" "$exe" -max_total_time="$seconds" $runs_opt -timeout="$timeout" \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" $dict "$corpus" \
      "$seeds" </dev/null >"$log.$i" 2>&1 &
    pids="$pids $!"
    i=$((i + 1))
  done
  for p in $pids; do wait "$p" || rc=$?; done
  execs=0
  rate=0
  i=1
  while [ $i -le "$procs" ]; do
    e=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log.$i" | tail -n 1)
    [ -n "$e" ] || e=$(sed -n 's/^#\([0-9][0-9]*\).*/\1/p' "$log.$i" | tail -n 1)
    r=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log.$i" | tail -n 1)
    execs=$((execs + ${e:-0}))
    rate=$((rate + ${r:-0}))
    i=$((i + 1))
  done
  cat "$log".[0-9]* >"$log"
  rm -f "$log".[0-9]*
  crashes=$(find "$artifacts" -type f -newer "$start" | wc -l)
  # A non-zero exit without an artifact (e.g. the target failed to start)
  # is a failure too.
  if [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ]; then
    crashes=1
  fi
  rm -f "$build/fuzz-logs/$t.failed"
  [ "$crashes" -eq 0 ] || : >"$build/fuzz-logs/$t.failed"
  took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | sort -n | tail -n 1)
  printf '%-20s %8s s %12s execs %8s exec/s %6s inputs %4s crashes\n' \
    "$t" "${took:-$seconds}" "${execs:-?}" "${rate:-?}" "$(find "$corpus" -type f | wc -l)" "$crashes" \
    >"$build/fuzz-logs/$t.summary"
  if [ "$crashes" -ne 0 ]; then
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|yawsweep fuzz: contract)' "$log" | head -n 5 >&2 || true
    find "$artifacts" -type f -newer "$start" | sed 's/^/  reproducer: /' >&2
  fi
}

for t in $targets; do
  if [ ! -x "$build/fuzz/$t" ] || [ ! -d "$root/fuzz/corpus/$t" ]; then
    echo "fuzz.sh: no target '$t' (or no fuzz/corpus/$t/)" >&2
    exit 2
  fi
done
# A pool of $parallel: a target starts as soon as one ends.
pool=""
for t in $targets; do
  while [ "$(echo $pool | wc -w)" -ge "$parallel" ]; do
    sleep 1
    alive=""
    for p in $pool; do
      if kill -0 "$p" 2>/dev/null; then alive="$alive $p"; else wait "$p" 2>/dev/null || true; fi
    done
    pool=$alive
  done
  run_target "$t" &
  pool="$pool $!"
done
wait
for t in $targets; do
  summary="$summary$(cat "$build/fuzz-logs/$t.summary" 2>/dev/null || echo "$t: no summary")
"
  [ ! -e "$build/fuzz-logs/$t.failed" ] || failed=1
done

echo
if [ -n "$runs" ]; then
  echo "fuzz.sh: results ($runs executions per target, at most ${seconds} s each)"
else
  echo "fuzz.sh: results (${seconds} s per target)"
fi
printf '%s' "$summary"
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: FAILED: at least one target crashed (see the logs and reproducers above)" >&2
  exit 1
fi
echo "fuzz.sh: no crashes"
