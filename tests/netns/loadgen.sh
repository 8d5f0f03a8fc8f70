# loadgen.sh: scripts/loadgen.sh, the measurement of a coordinator against
# simulated workers on hosts made of network namespaces, runs end to end on
# a small case (2 load hosts, 4 workers, 100 results a second offered, one
# and 30 points a result): a row per run with every figure, every item
# answered, and no namespace left behind. (The figures themselves are the
# machine's: docs/performance.md; this checks the tool, not the speed.)
# ctest-timeout: 120
. "$(dirname "$0")/../service/common.sh"
[ "$(id -u)" -eq 0 ] || { echo "SKIP (netns): needs root to create network namespaces"; exit 77; }
command -v ip >/dev/null 2>&1 || { echo "SKIP (netns): needs the ip command (iproute2)"; exit 77; }
ip netns add "ys$$-probe" 2>probe.err || { echo "SKIP (netns): cannot create a network namespace: $(cat probe.err)"; exit 77; }
ip netns del "ys$$-probe"
before=$(ip netns list | wc -l)
YS_EXE="$YS_EXE" "$YS_SOURCE/scripts/loadgen.sh" --hosts 2 --workers 4 --rates 100 --points "1 30" \
  --seconds 1 --out "$YS_WORK/rows.txt" >run.out 2>run.err || fail "loadgen.sh exited $? ($(tail -5 run.err))"
[ "$(ip netns list | wc -l)" -eq "$before" ] || fail "namespaces left behind: $(ip netns list)"
/usr/bin/python3 - rows.txt <<'PY' || fail "the rows: $(cat rows.txt)"
import math, sys
rows = [l.split() for l in open(sys.argv[1])][1:]
assert len(rows) == 2, rows
for r, points in zip(rows, (1, 30)):
    assert int(r[0]) == 4 and int(r[1]) == points and float(r[2]) == 100, r
    items, achieved = int(r[3]), float(r[4])
    assert items >= 100 and 0 < achieved <= 100 * 1.2, r
    assert r[6].endswith("%") and r[7].endswith("us"), r
    for v in r[8:]:
        assert math.isfinite(float(v)) and float(v) >= 0, r
PY
echo "2 runs on 2 namespace hosts, every figure present"
echo "ok"
