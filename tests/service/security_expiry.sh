# security_expiry.sh: a worker whose certificate expires mid-job under DDS
# Security. Its identity ("short", issued by `yawsweep security issue`) gets
# a certificate of the same key and subject, signed by the farm's CA with
# openssl, that is valid for only EXPIRY s from now. A secured coordinator
# runs a job on it and on a worker with a long-lived identity. When the
# certificate expires, Cyclone's authentication plugin revokes the identity:
# the coordinator's side drops that participant, so the coordinator loses
# the worker (its DDS liveliness ends) and reassigns its items; the
# expired worker cannot join again; the job finishes on the other worker
# with the same table, bit for bit, as an in-process computation. A
# secured hot standby (--standby) follows the job throughout. Prints
# when the worker was lost, counted from the certificate's end. Skips (77)
# without the openssl command.
# ctest-timeout: 120
. "$(dirname "$0")/common.sh"
command -v openssl >/dev/null 2>&1 || { echo "SKIP: needs the openssl command"; exit 77; }
EXPIRY=14

"$YS_EXE" security init sec -q || fail "security init"
"$YS_EXE" security issue sec short --role worker -q || fail "security issue"
cat >ca.cnf <<CNF
[ ca ]
default_ca = short
[ short ]
dir = .
database = index.txt
new_certs_dir = newcerts
serial = serial
default_md = sha256
policy = pol
unique_subject = no
x509_extensions = ext
[ pol ]
organizationName = supplied
organizationalUnitName = supplied
commonName = supplied
[ ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
CNF
mkdir newcerts
: >index.txt
echo 1000 >serial
openssl req -new -key sec/short/key.pem -subj "/O=yawsweep/OU=worker/CN=short" -out short.csr ||
  fail "openssl req"
END_S=$(( $(date +%s) + EXPIRY ))
openssl ca -batch -config ca.cnf -cert sec/ca.pem -keyfile sec/ca.key -in short.csr \
  -out sec/short/cert.pem -notext -startdate "$(date -u -d "@$(( END_S - 120 ))" +%Y%m%d%H%M%SZ)" \
  -enddate "$(date -u -d "@$END_S" +%Y%m%d%H%M%SZ)" >openssl-ca.log 2>&1 || fail "openssl ca: $(cat openssl-ca.log)"
openssl x509 -in sec/short/cert.pem -noout -subject -enddate

local_table "$YS_DATA/many.yaml" local.nc
SEC="--security sec"
start wl "$YS_EXE" worker $DDS $SEC --id long-lived --item-delay 0.6
start ws "$YS_EXE" worker $DDS $SEC --identity short --id short-lived --item-delay 0.6
WS=$LAST_PID
"$YS_EXE" status $DDS $SEC --workers 2 --wait 20 >status0.log 2>&1 || fail "the two workers did not join"
# A secured hot standby too: the coordinator identity may read Job and
# Assignment; it follows, and ends with the job.
start sb "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output standby.nc --no-progress --standby \
  --id secured-standby $DDS $SEC
SB=$LAST_PID
wait_for_line sb.log "standby: job many: following" 20
start c "$YS_EXE" coordinator "$YS_DATA/many.yaml" --output t.nc --no-progress --yaws-per-item 1 \
  -v --id secured-active $DDS $SEC
C=$LAST_PID
wait_for_line sb.log "standby: following coordinator secured-active for job many" 20
wait_for_line c.log "item .* from short-lived" 20
[ "$(date +%s)" -lt "$END_S" ] || fail "the certificate expired before the job got going"
wait_line_ms c.log "worker short-lived lost" $((EXPIRY + 20))
LOST_MS=$((SEEN_MS - END_S * 1000))
expect_line c.log "worker short-lived lost .*; [1-9][0-9]* items? reassigned"
# Results are counted where the coordinator takes them in (the journal
# group's receipt line): a result received before the loss is journaled
# and acknowledged when its group commits, which may log after the loss.
RECEIPT="item [0-9]+ from short-lived: accepted into the open journal group"
BEFORE=$(count_lines c.log "$RECEIPT")
[ "$BEFORE" -ge 1 ] || fail "no result of the short-lived worker was taken in before it was lost"
wait_exit $C 90
[ "$EXIT_CODE" -eq 0 ] || fail "the coordinator exited $EXIT_CODE"
grep -E "short-lived (lost|rejoined)|reassigned" c.log
grep -q "worker short-lived rejoined" c.log && fail "the worker with the expired certificate rejoined"
AFTER=$(count_lines c.log "$RECEIPT")
[ "$AFTER" -eq "$BEFORE" ] || fail "results of the expired worker were accepted after it was lost"
same_table local.nc t.nc
wait_exit $SB 20
[ "$EXIT_CODE" -eq 0 ] || fail "the secured standby exited $EXIT_CODE"
expect_line sb.log "job many: finished by .*; this coordinator writes no table"
echo "certificate expired mid-job: worker lost $LOST_MS ms after its certificate's end, $BEFORE items from it before, its items reassigned; table identical"
kill -0 $WS 2>/dev/null && echo "the expired worker is still running (it cannot talk to anyone)"
echo "ok"
