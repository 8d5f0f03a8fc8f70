# security.sh: a farm secured with DDS Security (yawsweep security init;
# Cyclone's authentication, access control and cryptography plugins), on
# loopback:
#  - a secured coordinator and two secured workers make the same table, bit
#    for bit, as an in-process computation; so does a secured `yawsweep run`;
#  - an unsecured worker, a worker with an identity of another CA and a
#    worker with an expired certificate never join: the coordinator never
#    counts them, they never get the job;
#  - an unsecured publisher that sends statuses, results, a job and a table
#    for the job's id reaches nobody: the coordinator rejects nothing because
#    it receives nothing, and an unsecured `status` and `listen` see nothing;
#  - a worker identity that tries to write Job, Assignment, Table or TableChunk is
#    refused by DDS Security (NOT_ALLOWED_BY_SECURITY) and the job goes on;
#  - a secured `serve` and `listen` (server and controller identities) pass
#    the table on bit for bit.
# ctest-timeout: 120
. "$(dirname "$0")/common.sh"
: "${YS_HOSTILE:?}"

"$YS_EXE" security init sec -q || fail "security init"
"$YS_EXE" security init other -q || fail "security init of another CA"
"$YS_EXE" security issue sec old --role worker --valid-from-days -10 --days 1 -q ||
  fail "issuing an expired identity"
for f in ca.pem governance.p7s worker/cert.pem worker/key.pem worker/permissions.p7s \
  controller/permissions.p7s server/permissions.p7s coordinator/permissions.p7s; do
  [ -s "sec/$f" ] || fail "security init made no sec/$f"
done
[ "$(stat -c %a sec/ca.key)" = 600 ] || fail "the CA key is not private"
# The documents are S/MIME signed by the CA, as `openssl smime -sign` makes them.
if command -v openssl >/dev/null 2>&1; then
  openssl smime -verify -in sec/governance.p7s -CAfile sec/ca.pem -text -out gov.xml 2>/dev/null ||
    fail "governance.p7s does not verify against ca.pem"
  grep -q "<data_protection_kind>ENCRYPT</data_protection_kind>" gov.xml ||
    fail "payloads are not encrypted by default"
  openssl verify -CAfile sec/ca.pem sec/worker/cert.pem >/dev/null || fail "worker cert does not verify"
fi
"$YS_EXE" security init sec -q 2>init2.log && fail "a second init over the CA succeeded"
expect_line init2.log "already holds a CA"

local_table "$YS_DATA/many.yaml" local.nc
SEC="--security sec"
start w1 "$YS_EXE" worker $DDS $SEC --id sec-1
start w2 "$YS_EXE" worker $DDS $SEC --id sec-2
start u1 "$YS_EXE" worker $DDS --id plain-1
start o1 "$YS_EXE" worker $DDS --security other --id other-ca-1
start x1 "$YS_EXE" worker $DDS $SEC --identity old --id expired-1
X1=$LAST_PID
"$YS_EXE" status $DDS $SEC --workers 2 --wait 30 >status0.log 2>&1 ||
  fail "the two secured workers did not join"
sleep 2 # time for the others to try
"$YS_EXE" status $DDS $SEC --wait 1 >status1.log 2>&1 || fail "secured status failed"
expect_line status1.log "^2 live workers"
for id in plain-1 other-ca-1 expired-1; do
  grep -q "^$id " status1.log && fail "$id is visible on the secured bus"
done
# The unsecured view of the same domain: nothing (its own plain worker only).
"$YS_EXE" status $DDS --wait 1 >status-plain.log 2>&1
grep -q "^sec-" status-plain.log && fail "an unsecured status sees the secured workers"
# The expired identity cannot even make its participant.
wait_exit $X1 10
[ "$EXIT_CODE" -ne 0 ] || fail "the worker with an expired certificate exited 0"
expect_line x1.log "DDS Security refused the identity"

start blind "$YS_HOSTILE" --blind --domain "$YS_DOMAIN" --dds-config "$YS_DDS_CONFIG" \
  --dds-tag "$TAG" --job many --timeout 8
BLIND=$LAST_PID
start c "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output many.nc --no-progress \
  --worker-timeout 5 $DDS $SEC
COORD=$LAST_PID
wait_for_line c.log "job many: " 20
# A worker identity tries to publish a Job, an Assignment and a Table.
"$YS_HOSTILE" --forge --domain "$YS_DOMAIN" --dds-config "$YS_DDS_CONFIG" --dds-tag "$TAG" \
  --job many --security sec --identity worker >forge.log 2>&1 ||
  fail "a worker identity was allowed to write what only coordinators and servers may: $(cat forge.log)"
expect_line forge.log "Job writer refused: .*Not Allowed By Security"
expect_line forge.log "Table writer refused: .*Not Allowed By Security"
expect_line forge.log "TableChunk writer refused: .*Not Allowed By Security"
wait_exit $COORD 60
[ "$EXIT_CODE" -eq 0 ] || fail "the secured coordinator exited $EXIT_CODE"
wait_exit $BLIND 20
[ "$EXIT_CODE" -eq 0 ] || fail "the blind publisher exited $EXIT_CODE"
expect_line blind.log "blind: sent [1-9][0-9]* rounds"
same_table local.nc many.nc
expect_line c.log "job many done: 60 points .* 0 duplicate, 0 rejected"
grep -q "rejected status" c.log && fail "the coordinator received a forged status"
grep -Eq "worker (plain-1|other-ca-1|expired-1|blind/1) " c.log && fail "a foreign worker joined"
# (The unsecured worker does see the blind publisher's forged job, and
# refuses it: unsecured peers meet each other, never the secured farm.)
for l in u1.log o1.log; do
  grep -q "job many from .* points, turbine" "$l" && fail "$l: an unauthorised worker got the job"
done
C_ITEMS=$(sed -n 's/.*  worker sec-[12]: \([0-9]*\) items.*/\1/p' c.log | awk '{s += $1} END {print s + 0}')
N_ITEMS=$(sed -n 's/.* points in \([0-9]*\) items.*/\1/p' c.log)
[ "$C_ITEMS" -eq "$N_ITEMS" ] || fail "the secured workers computed $C_ITEMS of $N_ITEMS items"

# Tables: a secured server and controller; an unsecured controller gets nothing.
start serve "$YS_EXE" serve many.nc $DDS $SEC
wait_for_line serve.log "serving table many" 20
"$YS_EXE" listen $DDS $SEC --count 1 --output heard.nc --timeout 30 >listen.log 2>&1 ||
  fail "the secured listen got no table"
same_table local.nc heard.nc
if "$YS_EXE" listen $DDS --count 1 --output plain.nc --timeout 3 >listen-plain.log 2>&1; then
  fail "an unsecured listen received a table from the secured bus"
fi
[ -e plain.nc ] && fail "an unsecured listen wrote a table"

# `yawsweep run --security`: its coordinator and workers join with their roles.
"$YS_EXE" run "$YS_DATA/small.yaml" --workers 2 --output run.nc --no-progress $SEC >run.log 2>&1 ||
  fail "secured run failed: $(tail -5 run.log)"
local_table "$YS_DATA/small.yaml" small.nc
same_table small.nc run.nc
echo "ok"
