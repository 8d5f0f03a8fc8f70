#!/bin/sh
# expect_fail.sh REGEX CMD ARGS...: passes when CMD exits non-zero (but is not
# killed by a signal) and its stderr matches the extended regex REGEX.
regex=$1
shift
err=$("$@" 2>&1 >/dev/null)
rc=$?
if [ "$rc" -eq 0 ]; then
  echo "expected a non-zero exit from: $*" >&2
  exit 1
fi
if [ "$rc" -ge 128 ]; then
  echo "killed by a signal ($rc): $*" >&2
  printf '%s\n' "$err" >&2
  exit 1
fi
if ! printf '%s\n' "$err" | grep -Eq -- "$regex"; then
  echo "stderr did not match /$regex/:" >&2
  printf '%s\n' "$err" >&2
  exit 1
fi
printf '%s\n' "$err"
exit 0
