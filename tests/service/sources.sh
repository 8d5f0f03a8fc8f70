# sources.sh: a table names the files its turbine was read from, with
# their SHA-256, wherever it goes. A job on a copy of the project's OpenFAST
# deck fixture runs on a coordinator and a worker over DDS (the worker gets
# the turbine, sources included, from the Job sample); the table file's
# turbine_sources attribute is sha256sum's format and `sha256sum -c` checks
# every file of the deck against it; `yawsweep turbine` and `yawsweep
# lookup` (file, and from the bus after `yawsweep serve`) list the same
# files; `yawsweep listen` saves them into the file it writes. One airfoil
# file changed afterwards: sha256sum -c names exactly that file.
# ctest-timeout: 90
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
wait_for_line serve.log "serving table sources" 20
"$YS_EXE" lookup --bus sources $DDS --timeout 20 --shear 0.1 --veer 0 --yaw 5 --gain 1 \
  >bus.txt || fail "lookup --bus exited $?"
sed -n 's/^# turbine source: //p' bus.txt >bus.sha256
cmp -s want.sha256 bus.sha256 || fail "lookup --bus's sources differ: $(diff want.sha256 bus.sha256 | head -4)"
"$YS_EXE" listen $DDS --count 1 --output heard.nc --timeout 20 >listen.out 2>listen.err ||
  fail "listen exited $? ($(cat listen.err))"
[ "$(ncdump -h t.nc | grep ':turbine_sources = ')" = "$(ncdump -h heard.nc | grep ':turbine_sources = ')" ] ||
  fail "the listener's file has other sources"

# A file changed after the table was made: sha256sum -c names it alone.
echo "! changed after the table was made" >>deck/Shared/Airfoils/Thin.dat
sha256sum -c file.sha256 >check.out 2>&1 && fail "sha256sum -c passed after a file changed"
grep -c ": FAILED$" check.out | grep -qx 1 || fail "sha256sum -c: $(cat check.out)"
grep -q "Airfoils/Thin.dat: FAILED$" check.out || fail "sha256sum -c: $(cat check.out)"
echo "9 source files recorded; the file, lookup, lookup --bus and listen agree; a changed file is named"
echo "ok"
