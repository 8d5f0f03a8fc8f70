# sources.sh: a table names the files its turbine was read from, with
# their SHA-256, wherever it goes. A job on a copy of the project's OpenFAST
# deck fixture runs on a coordinator and a worker over DDS (the worker gets
# the turbine from the Job sample); the table file's
# turbine_sources attribute is sha256sum's format and `sha256sum -c` checks
# every file of the deck against it; `yawsweep turbine` and `yawsweep
# lookup` (file, and from the bus after `yawsweep serve`) list the same
# files; `yawsweep listen` saves them into the file it writes; a standby
# coordinator that takes the job over writes the lead's list; a file name
# that is not UTF-8 leaves the JSON JSON. One airfoil file changed
# afterwards: sha256sum -c names exactly that file.
# ctest-timeout: 120
. "$(dirname "$0")/common.sh"
command -v sha256sum >/dev/null 2>&1 || { echo "SKIP: needs sha256sum"; exit 77; }
command -v ncdump >/dev/null 2>&1 || { echo "SKIP: needs ncdump (netcdf-bin)"; exit 77; }
cp -r "$YS_SOURCE/tests/data/parsers/fst" deck
cat >job.yaml <<'YAML'
name: sources
turbine: deck/Turbine/Turbine.fst
model:
  preset: paper
  resolution: {radial: 16, azimuth: 12}
grid:
  shear: [0.0, 0.2]
  veer_deg: [0]
  yaw_deg: [-10, 0, 10]
  gain: [1.0]
YAML

# What the turbine's loader read: nine files, the .fst first.
"$YS_EXE" turbine deck/Turbine/Turbine.fst >turbine.txt || fail "yawsweep turbine exited $?"
sed -n '/^files read/,/^quantity/p' turbine.txt | grep -E '^  [0-9a-f]{64}  ' | cut -c3- >want.sha256
[ "$(wc -l <want.sha256)" -eq 9 ] || fail "yawsweep turbine lists $(wc -l <want.sha256) files, not 9"
head -n 1 want.sha256 | grep -q "  deck/Turbine/Turbine.fst$" || fail "the .fst is not first"
sha256sum -c --quiet want.sha256 || fail "sha256sum -c of yawsweep turbine's list"

start w "$YS_EXE" worker $DDS --id w1
W1=$LAST_PID
start c "$YS_EXE" coordinator job.yaml --output t.nc --no-progress $DDS
C=$LAST_PID
wait_exit $C 60
[ "$EXIT_CODE" -eq 0 ] || fail "the coordinator exited $EXIT_CODE"

# The file's attribute: the same list, in sha256sum's format.
ncdump -h t.nc | sed -n 's/^.*:turbine_sources = "\(.*\)" ;$/\1/p' | sed 's/\\n/\n/g' |
  sed '/^$/d' >file.sha256
cmp -s want.sha256 file.sha256 || fail "turbine_sources differs from yawsweep turbine: $(diff want.sha256 file.sha256 | head -4)"
sha256sum -c --quiet file.sha256 || fail "sha256sum -c of the table's turbine_sources"

# lookup from the file, text and JSON.
"$YS_EXE" lookup t.nc --shear 0.1 --veer 0 --yaw 5 --gain 1 >look.txt || fail "lookup exited $?"
sed -n 's/^# turbine source: //p' look.txt >look.sha256
cmp -s want.sha256 look.sha256 || fail "lookup's sources differ: $(diff want.sha256 look.sha256 | head -4)"
"$YS_EXE" lookup t.nc --shear 0.1 --veer 0 --yaw 5 --gain 1 --format json >look.json ||
  fail "lookup --format json exited $?"
/usr/bin/python3 - look.json want.sha256 <<'PY' || fail "lookup's JSON sources"
import json, sys
got = json.load(open(sys.argv[1]))["turbine"]["sources"]
want = [l.rstrip("\n").split("  ", 1) for l in open(sys.argv[2])]
assert [[s["sha256"], s["path"]] for s in got] == want, (got, want)
PY

# From the bus: served, looked up and saved by a listener.
start serve "$YS_EXE" serve t.nc $DDS
SERVE=$LAST_PID
wait_for_line serve.log "serving table sources" 20
"$YS_EXE" lookup --bus sources $DDS --timeout 20 --shear 0.1 --veer 0 --yaw 5 --gain 1 \
  >bus.txt || fail "lookup --bus exited $?"
sed -n 's/^# turbine source: //p' bus.txt >bus.sha256
cmp -s want.sha256 bus.sha256 || fail "lookup --bus's sources differ: $(diff want.sha256 bus.sha256 | head -4)"
"$YS_EXE" listen $DDS --count 1 --output heard.nc --timeout 20 >listen.out 2>listen.err ||
  fail "listen exited $? ($(cat listen.err))"
[ "$(ncdump -h t.nc | grep ':turbine_sources = ')" = "$(ncdump -h heard.nc | grep ':turbine_sources = ')" ] ||
  fail "the listener's file has other sources"

# A standby coordinator started with the job's absolute path takes the
# job over from a lead that named it relatively: its table names the files
# as the lead did (the lead's list from the Job sample), not as it did.
# (the server goes first: a job whose table is on the bus is finished;
# and the fast worker w1: only the slow w2 is left, so the lead cannot
# finish the job before the standby has seen it)
kill $SERVE $W1
wait $SERVE $W1 2>/dev/null
start w2 "$YS_EXE" worker $DDS --id w2 --item-delay 0.4
W2=$LAST_PID
start sb "$YS_EXE" coordinator "$(pwd)/job.yaml" --output standby.nc --no-progress --standby \
  --id sb -v $DDS
SB=$LAST_PID
wait_for_line sb.log "standby: job sources: following" 20
start lead "$YS_EXE" coordinator job.yaml --output lead.nc --no-progress --yaws-per-item 1 \
  --id lead -v $DDS
LEAD=$LAST_PID
wait_for_line sb.log "standby: following coordinator lead for job sources" 20
expect_line sb.log "the table takes the lead's list"
wait_count lead.log 'journaled and accepted' 1 30 "the lead accepted no item"
kill -KILL $LEAD
wait $LEAD 2>/dev/null
wait_exit $SB 60
[ "$EXIT_CODE" -eq 0 ] || fail "the standby exited $EXIT_CODE"
same_table t.nc standby.nc
ncdump -h standby.nc | sed -n 's/^.*:turbine_sources = "\(.*\)" ;$/\1/p' | sed 's/\\n/\n/g' |
  sed '/^$/d' >standby.sha256
cmp -s want.sha256 standby.sha256 || fail "the standby's table names other files: $(diff want.sha256 standby.sha256 | head -4)"

# JSON stays JSON for a file name that is not UTF-8.
cp "$YS_SOURCE/tests/data/parsers/windio/turbine_v1.yaml" "$(printf 'caf\351.yaml')"
"$YS_EXE" turbine "$(printf 'caf\351.yaml')" --format json >latin1.json || fail "turbine on a Latin-1 name exited $?"
/usr/bin/python3 -c 'import json, sys; d = json.loads(open(sys.argv[1], "rb").read().decode("utf-8")); assert d["sources"][0]["path"] == "caf?.yaml", d["sources"]' latin1.json ||
  fail "the JSON of a Latin-1 file name: $(cat latin1.json | head -c 300)"

# A file changed after the table was made: sha256sum -c names it alone.
echo "! changed after the table was made" >>deck/Shared/Airfoils/Thin.dat
sha256sum -c file.sha256 >check.out 2>&1 && fail "sha256sum -c passed after a file changed"
grep -c ": FAILED$" check.out | grep -qx 1 || fail "sha256sum -c: $(cat check.out)"
grep -q "Airfoils/Thin.dat: FAILED$" check.out || fail "sha256sum -c: $(cat check.out)"
echo "9 source files recorded; the file, lookup, lookup --bus and listen agree; a changed file is named"
echo "ok"
