#!/bin/sh
# loadgen.sh: one coordinator against many simulated workers, on hosts made
# of network namespaces: how many results a second it sustains, how long an
# assignment takes, its CPU and memory, against the number of workers
# (docs/performance.md, "A coordinator for a thousand cores").
#
#   scripts/loadgen.sh [--hosts H] [--workers "10 50 100 200 500"]
#                      [--rates "250 1000 2000"] [--points "1"] [--seconds S]
#                      [--out FILE]
#
# For every number of workers K, offered rate R (results a second: each
# worker's items take K/R seconds) and item size P (points a result), a job
# of about R x S items of P points (the paper's model at 8 x 8 elements, so
# the computation after each sleep is small) runs on a coordinator in
# namespace "c" while H load generators (yawsweep loadgen), one a namespace,
# hold the K workers between them. Prints a row per run and writes them to
# FILE (default loadgen-results.txt) as a table. The coordinator hands out
# its first item only when all K workers are reachable (--expect-workers K,
# --start-wait 60), so discovery is not in the measured time; the "reach"
# column says how many compute threads it had then. "achieved" is the
# coordinator's own figure (items accepted over the time from its first
# assignment to its last result). Needs root (ip netns); all traffic stays
# inside the namespaces, on 10.213.79.0/24, which exist only there. Each
# run is bounded (180 s); the whole default sweep takes about 15 minutes on
# 2 cores (the 500-worker runs hit the bound).
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
hosts=4
workers="10 50 100 200 500"
rates="250 1000 2000"
points="1"
seconds=6
out=$root/loadgen-results.txt
while [ $# -gt 0 ]; do
  case $1 in
    --hosts) hosts=$2; shift 2 ;;
    --workers) workers=$2; shift 2 ;;
    --rates) rates=$2; shift 2 ;;
    --points) points=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h | --help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "loadgen.sh: unknown argument '$1' (--help)" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "loadgen.sh: needs root (network namespaces)" >&2; exit 2; }
command -v ip >/dev/null 2>&1 || { echo "loadgen.sh: needs ip (iproute2)" >&2; exit 2; }
Y=${YS_EXE:-$root/build/cli/yawsweep}
[ -x "$Y" ] || { echo "loadgen.sh: no $Y (cmake --build build first)" >&2; exit 2; }
PY=/usr/bin/python3

work=$(mktemp -d /tmp/yawsweep-loadgen.XXXXXX)
NET=10.213.79
TAG=lg$$
NS_SW=$TAG-sw
created=""
# Stops what is still running: TERM, then KILL after 10 s (a wait without a
# bound would hang on a process that does not stop). The pids are kept in
# $running: dash's "jobs -p" in a command substitution lists nothing.
running=""
cleanup() {
  left=$running
  for p in $left; do kill -TERM "$p" 2>/dev/null || true; done
  n=0
  while [ $n -lt 20 ]; do
    alive=""
    for p in $left; do kill -0 "$p" 2>/dev/null && alive="$alive $p"; done
    [ -z "$alive" ] && break
    sleep 0.5
    n=$((n + 1))
  done
  for p in $alive; do kill -KILL "$p" 2>/dev/null || true; done
  for p in $left; do wait "$p" 2>/dev/null || true; done
  for ns in $created; do ip netns del "$ns" 2>/dev/null || true; done
  rm -rf "$work"
}
# (dash runs an INT or TERM trap and goes on: exit there, the EXIT trap cleans)
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# The LAN: a bridge in its own namespace, a veth pair to each host.
echo "loadgen.sh: hosts in the network namespaces $TAG-*"
ip netns add "$NS_SW"
created=$NS_SW
ip -n "$NS_SW" link set lo up
ip -n "$NS_SW" link add br0 type bridge
ip -n "$NS_SW" link set br0 up
names="c"
i=1
while [ $i -le "$hosts" ]; do names="$names h$i"; i=$((i + 1)); done
i=1
peers=""
for n in $names; do
  ns=$TAG-$n
  ip netns add "$ns"
  created="$created $ns"
  ip -n "$ns" link set lo up
  ip -n "$ns" link add eth0 type veth peer name port$i netns "$NS_SW"
  ip -n "$ns" addr add "$NET.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$NS_SW" link set port$i master br0
  ip -n "$NS_SW" link set port$i up
  peers="$peers        <Peer address=\"$NET.$i\"/>
"
  i=$((i + 1))
done
# The deployment's unicast configuration (deploy/cyclonedds-unicast-peers.xml)
# with these hosts as the peers.
cat >"$work/cyclone.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="eth0"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <Peers>
$peers      </Peers>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <LeaseDuration>5s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
DDS="--domain 79 --dds-config $work/cyclone.xml --dds-tag $TAG"

# The job of a run: about R x S items of P points (yaw runs of Y yaws at G
# gains, 60 yaws a pair, 10 veers, as many shears as needed).
make_job() { # ITEMS P FILE
  $PY - "$1" "$2" "$3" <<'PY'
import math, sys
items, p, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
if p <= 30:
    gains, yaws_per_item = p, 1
else:
    gains, yaws_per_item = 30, max(1, p // 30)
runs = math.ceil(60 / yaws_per_item)
pairs = max(1, math.ceil(items / runs))
nshear = max(1, math.ceil(pairs / 10))
gain = [round(0.7 + 0.6 * k / max(1, gains - 1), 6) for k in range(gains)] if gains > 1 else [1.0]
with open(path, "w") as f:
    f.write("name: load\nturbine: builtin\nmodel:\n  preset: paper\n"
            "  resolution: {radial: 8, azimuth: 8}\ngrid:\n")
    f.write("  shear: [%s]\n" % ", ".join("%.3f" % (0.005 * k) for k in range(nshear)))
    f.write("  veer_deg: [%s]\n" % ", ".join(str(k) for k in range(10)))
    f.write('  yaw_deg: "-30:29:1"\n')
    f.write("  gain: [%s]\n" % ", ".join(repr(g) for g in gain))
print(yaws_per_item, nshear * 10 * runs)
PY
}

printf '%-7s %-6s %-6s %-8s %-6s %-8s %-10s %-7s %-9s %-9s %-9s %-9s %-8s %-9s %-9s\n' \
  workers points offer items reach achieved "achv/offr" coordCPU "cpu/res" "gap50" "gap99" \
  "deliv50" "deliv99" "RSS_MB" "lgCPU" | tee "$out"
for P in $points; do
  for K in $workers; do
    for R in $rates; do
      T=$($PY -c "print('%.6f' % ($K / $R))")
      set -- $(make_job "$($PY -c "print(int($R * $seconds))")" "$P" "$work/job.yaml")
      ypi=$1
      nitems=$2
      rm -f "$work"/lg-*.out "$work"/lg-*.samples "$work"/t.nc* "$work"/coord.*
      # The workers, spread over the hosts.
      h=1
      left=$K
      pids=""
      while [ $h -le "$hosts" ]; do
        k=$(( (left + hosts - h) / (hosts - h + 1) ))
        left=$((left - k))
        if [ $k -gt 0 ]; then
          ip netns exec "$TAG-h$h" "$Y" loadgen --workers $k --item-seconds "$T" --id-prefix "h$h" \
            --samples "$work/lg-$h.samples" $DDS >"$work/lg-$h.out" 2>"$work/lg-$h.err" &
          pids="$pids $!"
          running="$running $!"
        fi
        h=$((h + 1))
      done
      # The coordinator waits for all K to match before the first item.
      ip netns exec "$TAG-c" timeout 180 /usr/bin/time -f 'time %M %U %S %e' -o "$work/coord.time" \
        "$Y" coordinator "$work/job.yaml" --output "$work/t.nc" --no-progress --yaws-per-item "$ypi" \
        --expect-workers "$K" --start-wait 60 -v $DDS >"$work/coord.out" 2>"$work/coord.err" &
      # In the background and waited for: the shell runs a TERM or INT trap
      # at once during a wait, only after a command run in the foreground.
      running="$running $!"
      wait $! || {
        echo "run K=$K R=$R P=$P: the coordinator failed:" >&2
        tail -5 "$work/coord.err" >&2
      }
      for p in $pids; do kill -TERM "$p" 2>/dev/null || true; done
      for p in $pids; do wait "$p" 2>/dev/null || true; done
      running=""
      $PY - "$work" "$K" "$P" "$R" "$nitems" <<'PY' | tee -a "$out"
import glob, re, sys
work, K, P, R, nitems = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
res, t0, t1, lgcpu = 0, None, None, 0.0
for path in glob.glob(work + "/lg-*.out"):
    for line in open(path):
        if line.startswith("loadgen:"):
            f = line.split()[1:]
            kv = dict(zip(f[0::2], f[1::2]))
            n = int(kv["results"])
            res += n
            lgcpu += float(kv["cpu_s"])
            if n > 0:
                a, b = float(kv["t_first"]), float(kv["t_last"])
                t0 = a if t0 is None else min(t0, a)
                t1 = b if t1 is None else max(t1, b)
gap, dl = [], []
for path in glob.glob(work + "/lg-*.samples"):
    for line in open(path):
        k, v = line.split()
        (gap if k == "gap" else dl).append(float(v))
def q(v, x):
    if not v:
        return float("nan")
    v = sorted(v)
    return v[min(len(v) - 1, max(0, int(-(-x * len(v) // 1)) - 1))]
cpu = pct = float("nan")
rss = rate = float("nan")
reach = -1
try:
    err = open(work + "/coord.err").read()
    m = re.search(r"first assignment [0-9.]+ s after publication, ([0-9]+) compute threads reachable", err)
    if m:
        reach = int(m.group(1))
    m = re.search(r"done: ([0-9]+) points .* in ([0-9.]+) s, ", err)
    if m and float(m.group(2)) > 0:
        rate = nitems / float(m.group(2))
    m = re.search(r"coordinator CPU ([0-9.]+) s \(([0-9.]+)% of the job's wall time\)", err)
    if m:
        cpu, pct = float(m.group(1)), float(m.group(2))
    tm = open(work + "/coord.time").read().split()
    rss = int(tm[tm.index("time") + 1]) / 1024
except (OSError, ValueError, IndexError):
    pass
print("%-7d %-6d %-6.0f %-8d %-6d %-8.0f %-10.3f %-7s %-9s %-9.3f %-9.3f %-9.3f %-9.3f %-8.1f %-9.2f" % (
    K, P, R, nitems, reach, rate, rate / R, "%.1f%%" % pct, "%.1fus" % (1e6 * cpu / max(1, res)),
    1e3 * q(gap, 0.5), 1e3 * q(gap, 0.99), 1e3 * q(dl, 0.5), 1e3 * q(dl, 0.99), rss, lgcpu))
PY
    done
  done
done
echo "(offer and achieved: results a second, achieved by the coordinator's clock; reach: compute threads"
echo " reachable at its first assignment; coordCPU: its CPU from the first assignment to the last result"
echo " over that time;"
echo " cpu/res: its CPU a result; gap: ms a worker's compute slot waited for its next item, p50/p99;"
echo " deliv: ms from the coordinator's write of an assignment to its receipt; RSS: the coordinator's peak;"
echo " lgCPU: CPU seconds of all load generators)"
