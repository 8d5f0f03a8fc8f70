# common.sh: sourced by the controller tests (no DDS): a clean work folder,
# fail(), and the test table made once per test.
set -u
: "${YS_EXE:?}" "${YS_TOOL:?}" "${YS_SOURCE:?}" "${YS_WORK:?}"
TEST_NAME=$(basename "$0" .sh)
rm -rf "$YS_WORK"
mkdir -p "$YS_WORK"
cd "$YS_WORK" || exit 1
# the workers' shared root tables in a folder of this test's own
YAWSWEEP_TABLE_CACHE="$YS_WORK/table-cache"
export YAWSWEEP_TABLE_CACHE
JOB=$YS_SOURCE/tests/data/controllers/small-paper.yaml

fail() {
  echo "FAIL ($TEST_NAME): $*" >&2
  exit 1
}

# make_table OUT: the table of $JOB, computed in this process.
make_table() {
  "$YS_TOOL" local "$JOB" "$1" || fail "computing $JOB failed"
}
