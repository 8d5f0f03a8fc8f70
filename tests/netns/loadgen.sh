# loadgen.sh: scripts/loadgen.sh, the measurement of a coordinator against
# simulated workers on hosts made of network namespaces, runs end to end on
# a small case (2 load hosts, 4 workers, 100 results a second offered, one
# and 30 points a result): a row per run with every figure, all 4 workers
# reachable at the first assignment, and no namespace left behind; a
# SIGTERM mid-sweep stops it (exit 143) and removes its namespaces too. (The figures themselves are the
# machine's: docs/performance.md; this checks the tool, not the speed.)
# ctest-timeout: 180
. "$(dirname "$0")/../service/common.sh"
[ "$(id -u)" -eq 0 ] || { echo "SKIP (netns): needs root to create network namespaces"; exit 77; }
command -v ip >/dev/null 2>&1 || { echo "SKIP (netns): needs the ip command (iproute2)"; exit 77; }
ip netns add "ys$$-probe" 2>probe.err || { echo "SKIP (netns): cannot create a network namespace: $(cat probe.err)"; exit 77; }
ip netns del "ys$$-probe"
# ours: the namespaces the script says it made (other tests make their own)
left() { ip netns list | grep -c "^$(sed -n 's/^loadgen.sh: hosts in the network namespaces \(lg[0-9]*\)-\*$/\1/p' "$1")-" ; }
YS_EXE="$YS_EXE" "$YS_SOURCE/scripts/loadgen.sh" --hosts 2 --workers 4 --rates 100 --points "1 30" \
  --seconds 1 --out "$YS_WORK/rows.txt" >run.out 2>run.err || fail "loadgen.sh exited $? ($(tail -5 run.err))"
grep -q "^loadgen.sh: hosts in the network namespaces lg[0-9]*-\*$" run.out || fail "no namespace line: $(head -3 run.out)"
[ "$(left run.out)" -eq 0 ] || fail "namespaces left behind: $(ip netns list)"
/usr/bin/python3 - rows.txt <<'PY' || fail "the rows: $(cat rows.txt)"
import math, sys
rows = [l.split() for l in open(sys.argv[1])][1:]
assert len(rows) == 2, rows
for r, points in zip(rows, (1, 30)):
    assert int(r[0]) == 4 and int(r[1]) == points and float(r[2]) == 100, r
    items, reach, achieved = int(r[3]), int(r[4]), float(r[5])
    # all 4 workers were there at the first assignment
    assert items >= 100 and reach == 4 and 0 < achieved <= 100 * 1.2, r
    assert r[7].endswith("%") and r[8].endswith("us"), r
    for v in r[9:]:
        assert math.isfinite(float(v)) and float(v) >= 0, r
PY
# Stopped in the middle: it exits (does not go on with the next run) and
# leaves nothing behind.
YS_EXE="$YS_EXE" "$YS_SOURCE/scripts/loadgen.sh" --hosts 2 --workers 4 --rates "50 50 50" \
  --seconds 4 --out "$YS_WORK/stopped.txt" >stop.out 2>stop.err &
LG=$!
wait_for_line stopped.txt "^4 " 60
kill -TERM $LG
# (what is still running if it does not stop: in the test's output)
_t=$(( $(date +%s) + 60 ))
while kill -0 $LG 2>/dev/null && [ "$(date +%s)" -lt $_t ]; do sleep 0.2; done
kill -0 $LG 2>/dev/null && fail "loadgen.sh still running 60 s after SIGTERM: $(ps -ef --forest | grep -v grep | grep -A8 "loadgen.sh --hosts 2 --workers 4 --rates" | cut -c1-200); $(tail -3 stop.err)"
wait_exit $LG 5
[ "$EXIT_CODE" -eq 143 ] || fail "loadgen.sh exited $EXIT_CODE on SIGTERM, not 143"
[ "$(wc -l <stopped.txt)" -le 3 ] || fail "loadgen.sh went on after SIGTERM: $(cat stopped.txt)"
[ "$(left stop.out)" -eq 0 ] || fail "namespaces left behind after SIGTERM: $(ip netns list)"
echo "2 runs on 2 namespace hosts, every figure present; SIGTERM stops it cleanly"
echo "ok"
