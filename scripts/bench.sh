#!/bin/sh
# The benchmark: one run prints every figure of docs/performance.md on this machine.
#   scripts/bench.sh            kernel, fast vs reference path, peak memory, DDS
#                               Security, then the service figures
#   scripts/bench.sh --service  the service figures only (4-5 minutes here): 2 workers
#                               against 1 on the demo jobs and on a 16-item job (the median
#                               of alternating repeats, with their spread), the share of
#                               worker wall time outside computation and idle at the tail,
#                               and the cost per point at 10^4, 10^5 and 10^6 points
#   scripts/bench.sh --million  also a 999,180-point table with the default model and
#                               with the paper model
#   scripts/bench.sh --journal  the journal only (about a minute): its time per result
#                               committed one by one against in groups, sync normal and full
#   scripts/bench.sh --winds    the wind-speed axis only (about 2 minutes): a 5-axis table
#                               with the region-2 solves kept across wind speeds and without
#                               (yawsweep run --no-speed-reuse), alternating, 2 repeats each
#   scripts/bench.sh --tables   the root tables shared by a host's workers only (about 6
#                               minutes): the same 5-axis table with each worker building
#                               its own (--no-table-cache), sharing a cold cache folder,
#                               and on the warm folder a cold run left, 2 repeats each
#   scripts/bench.sh --five-axis  issue 22's target only (about 4 minutes): the 5-axis
#                               table of 21 shear x 26 veer x 61 yaws x 10 gains x 12 wind
#                               speeds (3,996,720 points), default model, yawsweep run on
#                               the machine's cores, a fresh shared root-table folder, once
# The service section's runs share their workers' root tables as by default, each in a
# cache folder of its own, removed after it; every other section but --tables runs with
# the shared root-table cache off (YAWSWEEP_TABLE_CACHE=off). Either way no run reads what
# an earlier one left.
# Everything runs on the loopback Cyclone configuration with private domain ids.
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
million=0
service_only=0
journal_only=0
winds_only=0
tables_only=0
five_only=0
for a in "$@"; do
  case $a in
    --million) million=1 ;;
    --service) service_only=1 ;;
    --journal) journal_only=1 ;;
    --winds) winds_only=1 ;;
    --tables) tables_only=1 ;;
    --five-axis) five_only=1 ;;
    *)
      echo "usage: scripts/bench.sh [--service] [--million] [--journal] [--winds] [--tables]" \
        "[--five-axis]" >&2
      exit 2
      ;;
  esac
done

./scripts/install-deps.sh >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DYS_BUILD_TESTS=OFF >/dev/null
cmake --build build-bench -j "$jobs" >/dev/null
ys=$root/build-bench/cli/yawsweep
cfg=$root/deploy/cyclonedds-loopback.xml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
domain=$((150 + $$ % 80))
YAWSWEEP_TABLE_CACHE=off
export YAWSWEEP_TABLE_CACHE

echo "== machine"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores," \
  "$(grep -o -w -m1 avx512f /proc/cpuinfo >/dev/null && echo 'AVX-512 present,') kernel $("$ys" --version | sed -n 's/^kernel \([a-z0-9]*\).*/\1/p') of the runtime dispatch (generic SSE2, AVX2, AVX-512; no FMA contraction on any)"
echo
# summary FILE: points/s and the share of the workers' wall time spent outside
# computation, from the coordinator's summary line.
summary() {
  line=$(grep -h 'done:' "$1" | tail -n 1)
  pps=$(printf '%s\n' "$line" | sed -n 's/.*s, \([0-9.]*\) points\/s.*/\1/p')
  busy=$(printf '%s\n' "$line" | sed -n 's/.*(\([0-9.]*\)% of their wall time).*/\1/p')
  printf '%s points/s, %s%% of worker wall time computing\n' "$pps" "$busy"
}

grid() { # grid NAME SHEAR VEER YAW GAIN MODEL: a job file
  cat >"$work/$1.yaml" <<YAML
name: $1
turbine: builtin
model: $6
grid:
  shear: "$2"
  veer_deg: "$3"
  yaw_deg: "$4"
  gain: "$5"
YAML
}

# ---- the journal: each result in its own transaction against groups ----
# A coordinator and 2 workers started by hand (yawsweep run does not take the
# journal's options), paper model, whole pairs: 273 results of 1 + 61 x 30
# cells (73 kB each, the 16-item job's size). The coordinator's summary says
# how long it spent in the journal (adding and committing) per result.
if [ $journal_only -eq 1 ]; then
  echo "== the journal: time per result (273 results of 73 kB, 2 workers, paper model)"
  grid jbench "-0.2:0.4:0.05" "-10:40:2.5" "-30:30:1" "0.71:1.3:0.02" "{preset: paper}"
  jdom=$((domain + 1))
  jdds="--domain $jdom --dds-config $cfg"
  CYCLONEDDS_URI="file://$cfg" "$ys" worker $jdds --id jb1 >"$work/jw1.log" 2>&1 &
  jw1=$!
  CYCLONEDDS_URI="file://$cfg" "$ys" worker $jdds --id jb2 >"$work/jw2.log" 2>&1 &
  jw2=$!
  trap 'kill $jw1 $jw2 2>/dev/null; rm -rf "$work"' EXIT INT TERM
  "$ys" status $jdds --workers 2 --wait 20 >/dev/null 2>&1
  for mode in "1 normal" "64 normal" "1 full" "64 full"; do
    set -- $mode
    (cd "$work" && CYCLONEDDS_URI="file://$cfg" "$ys" coordinator "$work/jbench.yaml" \
      --output "$work/jb.nc" --yaws-per-item off --journal-group "$1" --journal-sync "$2" \
      --no-progress $jdds >"$work/jb_$1_$2.log" 2>&1)
    line=$(sed -n 's/.*: journal \([0-9]*\) results in \([0-9]*\) groups\{0,1\} ([0-9.]* a group), \([0-9.]*\) ms a result (CPU \([0-9.]*\) ms.*/\1 \2 \3 \4/p' "$work/jb_$1_$2.log")
    echo "$1 $2 $line" >>"$work/jb.txt"
    cpu=$(sed -n "s/.*coordinator CPU \\([0-9.]* s ([0-9.]*%\\).*/\\1/p" "$work/jb_$1_$2.log")
    printf 'groups of up to %2s, sync %-6s: %s\n' "$1" "$2" \
      "$(echo "$line" | awk '{ printf "%d results in %d groups, %s ms a result in the journal (CPU %s ms)", $1, $2, $3, $4 }'); coordinator CPU $cpu of the job's wall time)"
  done
  awk '{ t[$1 " " $2] = $5; u[$1 " " $2] = $6 } END {
    printf "groups of 64 against one transaction a result: journal time a result %.2fx less (CPU %.2fx) with sync normal, %.2fx less (CPU %.2fx) with sync full\n",
      t["1 normal"] / t["64 normal"], u["1 normal"] / u["64 normal"], t["1 full"] / t["64 full"], u["1 full"] / u["64 full"] }' "$work/jb.txt"
  exit 0
fi

# ---- the 5-axis table of the --winds and --tables sections ----
# five_axis_job FILE NAME: 6 shear x 6 veer x 12 wind speeds (regions 1.5 to
# 3 of the built-in turbine) x 61 yaws x 10 gains = 263,520 points.
five_axis_job() {
  cat >"$1" <<YAML
name: $2
turbine: builtin
grid:
  shear: "0:0.3:0.06"
  veer_deg: "0:25:5"
  wind_speed: [4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 17, 20]
  yaw_deg: "-30:30:1"
  gain: "0.775:1.225:0.05"
YAML
}
# timed_run NAME MODE REP OPTIONS...: `yawsweep run` of $work/NAME.yaml on
# $jobs workers into $work/NAME_MODE.nc; its wall time into $work/NAME.txt
timed_run() {
  _name=$1 _mode=$2 _rep=$3
  shift 3
  _start=$(date +%s.%N)
  (cd "$work" && "$ys" run "$work/$_name.yaml" --workers "$jobs" --no-progress "$@" \
    --output "$work/${_name}_$_mode.nc" >"$work/${_name}_${_mode}_$_rep.log" 2>&1)
  _wall=$(echo "$(date +%s.%N) - $_start" | bc)
  echo "$_mode $_rep $_wall" >>"$work/$_name.txt"
  printf '%-5s (run %d): wall %.1f s (the whole command); %s\n' "$_mode" "$_rep" "$_wall" \
    "$(summary "$work/${_name}_${_mode}_$_rep.log")"
}
# same_tables A B: every variable of the two NetCDF tables bit for bit equal
same_tables() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import os, sys, netCDF4
a, b = netCDF4.Dataset(sys.argv[1]), netCDF4.Dataset(sys.argv[2])
for name, v in a.variables.items():
    if v[:].tobytes() != b.variables[name][:].tobytes():
        sys.exit("%s and %s differ in %s" % (sys.argv[1], sys.argv[2], name))
print("%s and %s: identical (%d variables)" % (os.path.basename(sys.argv[1]),
                                               os.path.basename(sys.argv[2]), len(a.variables)))
PY
}

# ---- the wind-speed axis: region-2 solves kept across wind speeds ----
# The 5-axis table, default model, on 2 workers: items of one profile at
# every wind speed, the region-2 points solved once (at the canonical 8 m/s)
# and scaled, against every wind speed solved anew. The tables must be
# identical.
if [ $winds_only -eq 1 ]; then
  echo "== the wind-speed axis: 6 shear x 6 veer x 12 wind speeds x 61 yaws x 10 gains (263,520 points), default model, yawsweep run on $jobs workers"
  five_axis_job "$work/winds.yaml" winds
  for rep in 1 2; do
    timed_run winds reuse $rep
    timed_run winds anew $rep --no-speed-reuse
  done
  same_tables "$work/winds_reuse.nc" "$work/winds_anew.nc"
  awk '{ w[$1] += $3; n[$1]++ } END { printf "kept across wind speeds against solved anew: %.2fx faster (mean wall of %d runs each)\n", (w["anew"] / n["anew"]) / (w["reuse"] / n["reuse"]), n["reuse"] }' "$work/winds.txt"
  exit 0
fi
# ---- the root tables shared by a host's workers ----
# The same 5-axis table (dozens of pitch nodes), default model, yawsweep run
# on 2 workers: each worker building its own root tables, both sharing a
# fresh cache folder, and again on the folder the cold run filled. The
# tables must be identical.
if [ $tables_only -eq 1 ]; then
  echo "== root tables shared by the workers: 6 shear x 6 veer x 12 wind speeds x 61 yaws x 10 gains (263,520 points), default model, yawsweep run on $jobs workers"
  five_axis_job "$work/tables.yaml" tables
  # in /dev/shm as by default (host memory), a folder of the benchmark's own
  tcache=$(mktemp -d /dev/shm/yawsweep-bench-XXXXXX)
  trap 'rm -rf "$work" "$tcache"' EXIT INT TERM
  for rep in 1 2; do
    rm -rf "$tcache"
    timed_run tables own $rep --no-table-cache
    timed_run tables cold $rep --table-cache "$tcache"
    timed_run tables warm $rep --table-cache "$tcache"
    echo "the cache folder after run $rep: $(du -sm "$tcache" | cut -f1) MB in $(ls "$tcache" | grep -c '\.kt$') slot files"
  done
  same_tables "$work/tables_own.nc" "$work/tables_cold.nc"
  same_tables "$work/tables_own.nc" "$work/tables_warm.nc"
  awk '{ w[$1] += $3; n[$1]++ } END { printf "a cold shared folder against each worker its own: %.2fx faster; a warm folder: %.2fx (mean wall of %d runs each)\n", (w["own"] / n["own"]) / (w["cold"] / n["cold"]), (w["own"] / n["own"]) / (w["warm"] / n["warm"]), n["own"] }' "$work/tables.txt"
  exit 0
fi
# ---- issue 22's target: the 4 M-point 5-axis table ----
# 21 shear x 26 veer x 12 wind speeds x 61 yaws x 10 gains, default model,
# yawsweep run on $jobs workers sharing a fresh root-table folder (the
# first use of the tables included, as a new host pays it), once.
if [ $five_only -eq 1 ]; then
  echo "== the 5-axis target: 21 shear x 26 veer x 12 wind speeds x 61 yaws x 10 gains (3,996,720 points), default model, yawsweep run on $jobs workers"
  cat >"$work/five.yaml" <<YAML
name: five
turbine: builtin
grid:
  shear: "-0.1:0.3:0.02"
  veer_deg: "0:25:1"
  wind_speed: [4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 17, 20]
  yaw_deg: "-30:30:1"
  gain: "0.775:1.225:0.05"
YAML
  tcache=$(mktemp -d /dev/shm/yawsweep-bench-XXXXXX)
  trap 'rm -rf "$work" "$tcache"' EXIT INT TERM
  timed_run five cold 1 --table-cache "$tcache"
  exit 0
fi
if [ $service_only -eq 0 ]; then
echo "== in-process (yawsweep bench: model, then table lookups)"
"$ys" bench
echo

echo "== peak memory (demo job, coordinator and one worker as separate processes)"
domain=$((domain + 1))
/usr/bin/time -f '%M' -o "$work/wmem" "$ys" worker --domain $domain --dds-config "$cfg" \
  --dds-tag bench$$ -q >/dev/null 2>&1 &
wpid=$!
/usr/bin/time -f '%M' -o "$work/cmem" "$ys" coordinator --demo --domain $domain \
  --dds-config "$cfg" --dds-tag bench$$ --no-progress -q --output "$work/mem.nc" >/dev/null 2>&1
pkill -TERM -P $wpid 2>/dev/null || true # the worker is /usr/bin/time's child
wait $wpid 2>/dev/null || true
echo "coordinator $(tail -n 1 "$work/cmem") KiB, worker $(tail -n 1 "$work/wmem") KiB (max RSS)"
echo

echo "== DDS Security: the same job secured (encrypted payloads) and unsecured, $jobs workers"
"$ys" security init "$work/sec" -q
"$ys" security init "$work/sec-sign" --sign-only -q
# A cheap model (constant induction, 16 x 16) so that the messages, not the
# physics, set the pace: 4 x 7 pairs x 241 yaws x 5 gains = 33,740 points.
cat >"$work/secbench.yaml" <<YAML
name: secbench
turbine: builtin
model: {induction: "constant:0.3333333333333333", resolution: {radial: 16, azimuth: 16}}
grid: {shear: "0:0.3:0.1", veer_deg: "0:30:5", yaw_deg: "-30:30:0.25", gain: "0.8:1.2:0.1"}
YAML
for mode in unsecured encrypted signed unsecured encrypted signed; do
  case $mode in
    unsecured) sec="" ;;
    encrypted) sec="--security $work/sec" ;;
    signed) sec="--security $work/sec-sign" ;;
  esac
  (cd "$work" && "$ys" run "$work/secbench.yaml" --workers "$jobs" --no-progress $sec \
    --output "$work/sec_$mode.nc" >"$work/sec_$mode.log" 2>&1)
  printf '%-10s %s\n' "$mode:" "$(summary "$work/sec_$mode.log")"
done
echo

fi

# ---- the service: scaling over workers, its own share, cost against size ----
# run_job NAME JOB N [ARGS...]: one `yawsweep run` of JOB on N workers, log in NAME.log,
# with the workers sharing their root tables as they do by default, in a cache folder of
# its own that is removed after it (so that no run reads what an earlier one built, and
# 2 workers build each table once between them, as on a fresh host).
run_job() { # (JOB "" is the built-in demo)
  _name=$1 _job=$2 _n=$3
  shift 3
  [ -n "$_job" ] && set -- "$_job" "$@"
  _tc=$(mktemp -d "${TMPDIR:-/dev/shm}/ys-bench-tables-XXXXXX" 2>/dev/null ||
    mktemp -d "$work/tables-XXXXXX")
  (cd "$work" && "$ys" run "$@" --workers "$_n" --no-progress --table-cache "$_tc" \
    --output "$work/$_name.nc" >"$work/$_name.log" 2>&1)
  _rc=$?
  rm -rf "$_tc"
  return $_rc
}

# fields LOG: points/s, % of worker wall time computing, % idle at the tail, compute
# seconds, points, items, job seconds, from the coordinator's lines.
fields() {
  _l=$(grep -h ' done: ' "$1" | tail -n 1)
  _pps=$(printf '%s\n' "$_l" | sed -n 's/.* s, \([0-9.]*\) points\/s;.*/\1/p')
  _busy=$(printf '%s\n' "$_l" | sed -n 's/.*(\([0-9.]*\)% of their wall time).*/\1/p')
  _comp=$(printf '%s\n' "$_l" | sed -n 's/.*; compute \([0-9.]*\) s on.*/\1/p')
  _pts=$(printf '%s\n' "$_l" | sed -n 's/.* done: \([0-9]*\) points.*/\1/p')
  _secs=$(printf '%s\n' "$_l" | sed -n 's/.* in \([0-9.]*\) s, .*/\1/p')
  _tail=$(sed -n 's/.*idle at the tail .* worker-s, \([0-9.]*\)%.*/\1/p' "$1" | tail -n 1)
  _items=$(sed -n 's/.* points in \([0-9]*\) items.*/\1/p' "$1" | tail -n 1)
  _ccpu=$(sed -n "s/.*coordinator CPU .* (\([0-9.]*\)% of the job's wall time).*/\1/p" "$1" | tail -n 1)
  echo "${_pps:-0} ${_busy:-0} ${_tail:-0} ${_comp:-0} ${_pts:-1} ${_items:-0} ${_secs:-0} ${_ccpu:-0}"
}

# compare LABEL JOB REPS [ARGS...]: JOB on 1 and on 2 workers, REPS times alternating,
# one line: the median of each figure over the repeats, with the spread of the ratio.
compare() {
  _label=$1 _job=$2 _reps=$3
  shift 3
  : >"$work/cmp.txt"
  _i=0
  while [ $_i -lt "$_reps" ]; do
    run_job "c1_$_i" "$_job" 1 "$@"
    run_job "c2_$_i" "$_job" 2 "$@"
    echo "$(fields "$work/c1_$_i.log") $(fields "$work/c2_$_i.log")" >>"$work/cmp.txt"
    _i=$((_i + 1))
  done
  awk -v label="$_label" '
    function med(a, n,   i, j, t) {
      for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    {
      n++
      ratio[n] = $9 / $1; lo = (n == 1 || ratio[n] < lo) ? ratio[n] : lo; hi = (n == 1 || ratio[n] > hi) ? ratio[n] : hi
      busy1[n] = $2; busy2[n] = $10; tail2[n] = $11; pps1[n] = $1; ccpu2[n] = $16
      infl[n] = ($12 / $13) / ($4 / $5); items1 = $6; items2 = $14; pts = $5
    }
    END {
      r = med(ratio, n); b1 = med(busy1, n); b2 = med(busy2, n); t2 = med(tail2, n); f = med(infl, n)
      printf "%s (%d points; %d items on 1 worker, %d on 2): 2 workers %.2fx one (median of %d: %.2f-%.2f; 1 worker %.0f points/s)\n", label, pts, items1, items2, r, n, lo, hi, med(pps1, n)
      printf "    ~ 2 x %.3f (worker wall time computing: 2 workers %.1f%%, 1 worker %.1f%%; idle at the tail %.1f%%) / %.3f (compute time per point, 2 workers against 1); coordinator CPU %.1f%% of the wall time\n", b2 / b1, b2, b1, t2, f, med(ccpu2, n)
    }' "$work/cmp.txt"
}


# probe: how much slower one in-process computation gets when a second one runs beside it
# (no DDS, no coordinator): what this machine, and whoever else uses it now, leaves of 2 cores.
probe() {
  _t0=$(date +%s.%N)
  "$ys" curve --yaw -30:30:1 >/dev/null
  _t1=$(date +%s.%N)
  "$ys" curve --yaw -30:30:1 >/dev/null &
  _p=$!
  "$ys" curve --yaw -30:30:1 >/dev/null
  wait $_p
  _t2=$(date +%s.%N)
  echo "machine now: two in-process computations at once take $(echo "scale=3; ($_t2 - $_t1) / ($_t1 - $_t0)" | bc)x the time of one (1.000 = two free cores); load average $(cut -d' ' -f1-3 /proc/loadavg)"
}

echo "== the service: 2 workers against 1 (yawsweep run; 2 cores shared with the coordinator,"
echo "   DDS and whatever else runs here, so each figure is the median of alternating repeats)"
probe
compare "demo job examples/jobs/demo.yaml, default model" "$root/examples/jobs/demo.yaml" 3
compare "  the same, whole pairs (--yaws-per-item off)" "$root/examples/jobs/demo.yaml" 3 \
  --yaws-per-item off
compare "built-in demo job (yawsweep run), default model" "" 3
compare "  the same, whole pairs (--yaws-per-item off)" "" 3 --yaws-per-item off
grid item16 "0:0.3:0.1" "0:30:10" "-30:30:6" "0.8:1.2:0.2" "{preset: default}"
compare "16-item job (4 x 4 pairs x 11 yaws x 3 gains), default model" "$work/item16.yaml" 3
compare "  the same, each worker building its own tables (--no-table-cache)" "$work/item16.yaml" 3 \
  --no-table-cache
grid item16p "0:0.3:0.1" "0:30:10" "-30:30:1" "0.71:1.3:0.02" "{preset: paper}"
compare "16-item job (4 x 4 pairs x 61 yaws x 30 gains), paper model" "$work/item16p.yaml" 3

probe
echo

echo "== cost per point against the number of points (yawsweep run, 2 workers, paper model:"
echo "   the cheapest model, so that the service's own share shows most)"
: >"$work/lin.txt"
# The same (shear, veer) rectangle, sampled more densely, and 61 yaws x 30 gains per pair at
# every size: the points cost the same on average, so what changes is the service's share.
for size in "6 -0.2:0.4:0.3 -10:40:50" "55 -0.2:0.4:0.15 -10:40:5" "546 -0.2:0.4:0.03 -10:40:2"; do
  set -- $size
  grid "lin$1" "$2" "$3" "-30:30:1" "0.71:1.3:0.02" "{preset: paper}"
  probe
  for rep in 1 2 3; do
    start=$(date +%s.%N)
    run_job "lin$1_$rep" "$work/lin$1.yaml" 2
    end=$(date +%s.%N)
    echo "$(fields "$work/lin$1_$rep.log") $(echo "$end - $start" | bc)" >>"$work/lin.txt"
  done
done
probe
# Per size, the repeat whose job clock is the median of the three.
awk '
  {
    k = $5; if (!(k in m)) { order[++n] = k }
    i = ++m[k]; line[k, i] = $0; secs[k, i] = $7
  }
  END {
    for (s = 1; s <= n; s++) {
      k = order[s]; c = m[k]
      for (i = 1; i <= c; i++) idx[i] = i
      for (i = 2; i <= c; i++) for (j = i; j > 1 && secs[k, idx[j - 1]] > secs[k, idx[j]]; j--) { t = idx[j]; idx[j] = idx[j - 1]; idx[j - 1] = t }
      split(line[k, idx[int((c + 1) / 2)]], f, " ")
      pts[s] = f[5]; sec[s] = f[7]; whole[s] = f[9]; out[s] = 100 - f[2]; tail[s] = f[3]; items[s] = f[6]; comp[s] = f[4]
      lo[s] = secs[k, idx[1]]; hi[s] = secs[k, idx[c]]; reps[s] = c
    }
    ref = sec[n] / pts[n]; cref = comp[n] / pts[n]
    for (i = 1; i <= n; i++) {
      printf "%8d points, %4d items: %7.2f s (median of %d: %.2f-%.2f), %6.1f us per point (%.3fx the largest); compute %6.1f us per point (%.3fx);\n", pts[i], items[i], sec[i], reps[i], lo[i], hi[i], 1e6 * sec[i] / pts[i], (sec[i] / pts[i]) / ref, 1e6 * comp[i] / pts[i], (comp[i] / pts[i]) / cref
      printf "                        %.1f%% of worker wall time outside computation (tail %.1f%%); whole command %.2f s (%.1f us per point)\n", out[i], tail[i], whole[i], 1e6 * whole[i] / pts[i]
    }
  }' "$work/lin.txt"
echo "(us per point: the job clock, first assignment to the last result, over 2 workers; compute:"
echo " the workers' summed compute time per point, which the machine's load moves (the probes);"
echo " the whole command adds starting the processes, DDS discovery and writing the table)"

if [ $million -eq 1 ]; then
  for preset in default paper; do
    echo
    echo "== a 999,180-point table (21 shear x 26 veer x 61 yaw x 30 gains), $preset model, through yawsweep run on $jobs workers"
    cat >"$work/million_$preset.yaml" <<YAML
name: million_$preset
turbine: builtin
model: {preset: $preset}
grid:
  shear: "-0.2:0.4:0.03"
  veer_deg: "-10:40:2"
  yaw_deg: "-30:30:1"
  gain: "0.71:1.3:0.02"
output:
  table: million_$preset.nc
YAML
    probe
    start=$(date +%s.%N)
    (cd "$work" && "$ys" run "$work/million_$preset.yaml" --workers "$jobs" --no-progress \
      >"$work/million_$preset.log" 2>&1)
    end=$(date +%s.%N)
    printf 'wall %.1f s (the whole command); %s\n' "$(echo "$end - $start" | bc)" \
      "$(summary "$work/million_$preset.log")"
  done
fi
