# loadgen.sh: `yawsweep loadgen`, the simulated workers that measure a
# coordinator (docs/performance.md). Two load generators of 8 workers each
# serve a coordinator's job of 240 one-point items: the coordinator sees 16
# workers and hands items to all of them, each load generator reports the
# results its workers published (240 together, and any duplicate or rejected
# one the coordinator counted)
# and as many waits between items and deliveries as it measured, and the
# table is bit for bit the in-process one. Once the job is over, a late
# Result reader finds none of the workers' results still registered. A load generator whose worker
# cannot join the bus (a --dds-config that does not exist) says so and
# exits 1.
# ctest-timeout: 90
. "$(dirname "$0")/common.sh"
cat >job.yaml <<'YAML'
name: load
turbine: builtin
model:
  preset: paper
  resolution: {radial: 8, azimuth: 8}
grid:
  shear: [0.0, 0.1]
  veer_deg: [0, 5]
  yaw_deg: "-30:29:1"
  gain: [1.0]
YAML
start lg1 "$YS_EXE" loadgen --workers 8 --item-seconds 0.02 --id-prefix a --samples a.samples $DDS
LG1=$LAST_PID
start lg2 "$YS_EXE" loadgen --workers 8 --item-seconds 0.02 --id-prefix b --samples b.samples $DDS
LG2=$LAST_PID
wait_for_line lg1.log "8 simulated workers" 30
wait_for_line lg2.log "8 simulated workers" 30
start c "$YS_EXE" coordinator job.yaml --output t.nc --no-progress --yaws-per-item 1 \
  --expect-workers 16 $DDS
C=$LAST_PID
wait_exit $C 60
[ "$EXIT_CODE" -eq 0 ] || fail "the coordinator exited $EXIT_CODE"
expect_line c.log "240 points in 240 items"
[ "$(grep -c 'worker [ab]-[0-7] joined' c.log)" -eq 16 ] || fail "the coordinator saw $(grep -c 'worker [ab]-[0-7] joined' c.log) of the 16 workers"
[ "$(grep -Ec 'worker [ab]-[0-7]: [1-9][0-9]* items' c.log)" -eq 16 ] ||
  fail "not every worker computed: $(grep -E 'worker [ab]-[0-7]: ' c.log | head -20)"
# The job is over: every worker unregistered its results (by key), so a
# late reader finds none of them alive, though it matches all 16 writers.
"$YS_HOSTILE" --job load --count-results --timeout 2 $DDS >alive.out ||
  fail "hostile --count-results exited $?"
grep -Eq "^alive results of load: 0 \(from (1[6-9]|[2-9][0-9]) result writers\)$" alive.out ||
  fail "results still registered after the job ended: $(cat alive.out)"
kill -TERM $LG1 $LG2
wait_exit $LG1 20
[ "$EXIT_CODE" -eq 0 ] || fail "load generator a exited $EXIT_CODE"
wait_exit $LG2 20
[ "$EXIT_CODE" -eq 0 ] || fail "load generator b exited $EXIT_CODE"
# What they measured: one line each, the results adding up to the items.
dup=$(sed -n 's/^.* done: .* \([0-9][0-9]*\) duplicate, \([0-9][0-9]*\) rejected.*$/\1 \2/p' c.log)
[ -n "$dup" ] || fail "no summary line in c.log"
/usr/bin/python3 - lg1.log lg2.log a.samples b.samples $dup <<'PY' || fail "the load generators' reports"
import math, sys
tot = 0
extra = int(sys.argv[5]) + int(sys.argv[6])  # results the coordinator did not use
for log, samples in ((sys.argv[1], sys.argv[3]), (sys.argv[2], sys.argv[4])):
    lines = [l for l in open(log) if l.startswith("loadgen: ")]
    assert len(lines) == 1, (log, lines)
    f = lines[0].split()[1:]
    kv = dict(zip(f[0::2], f[1::2]))
    assert kv["workers"] == "8" and kv["threads"] == "1" and kv["item_seconds"] == "0.02", kv
    n = int(kv["results"])
    tot += n
    # Each worker measured a wait before each item but its first, and a
    # delivery for each assignment.
    gaps = int(kv["gaps"])
    assert n - 8 <= gaps <= n, (n, gaps)
    assert int(kv["deliveries"]) >= n, kv
    # an assignment takes some time on the bus, and not a second on loopback
    assert 0 < float(kv["delivery_p50_ms"]) < 1000, kv
    for k in ("gap_p50_ms", "gap_p99_ms", "delivery_p50_ms", "delivery_p99_ms", "results_per_s"):
        v = float(kv[k])
        assert math.isfinite(v) and v >= 0, (k, v)
    assert float(kv["gap_p50_ms"]) <= float(kv["gap_p99_ms"]), kv
    # Up to 8 / 0.02 = 400 results a second per load generator.
    assert 0 < float(kv["results_per_s"]) <= 400 * 1.05, kv
    got = [l.split() for l in open(samples)]
    assert sum(1 for k, v in got if k == "gap") == gaps, samples
    assert sum(1 for k, v in got if k == "delivery") == int(kv["deliveries"]), samples
    assert all(float(v) >= 0 for k, v in got), samples
assert tot == 240 + extra, (tot, extra)
PY
local_table job.yaml local.nc
same_table local.nc t.nc

# A worker that cannot join: said, exit 1, no report of numbers made up.
"$YS_EXE" loadgen --workers 2 --domain "$YS_DOMAIN" --dds-config /nonexistent/cyclone.xml \
  >bad.out 2>bad.err && fail "a load generator without a bus exited 0"
grep -q "/nonexistent/cyclone.xml" bad.err || fail "the error does not name the file: $(cat bad.err)"
grep -q "could not join the bus" bad.err || fail "the error: $(cat bad.err)"
[ ! -s bad.out ] || fail "a load generator without a bus reported: $(cat bad.out)"
echo "16 simulated workers on 2 load generators; 240 results; the table is the in-process one"
echo "ok"
