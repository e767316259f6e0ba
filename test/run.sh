#!/usr/bin/env bash
# Runs every test binary (GoogleTest) and test script given on the command line,
# two at a time, and prints one closing line "tests: N passed, N failed".
# A GoogleTest binary contributes its test count; a script contributes the
# counts of its own "N passed, N failed" line (cases, not checks), or 1 by its
# exit code. A test that ran nothing counts as failed.
set -u
logdir=${TEST_LOG_DIR:-build/test-logs}
mkdir -p "$logdir"
jobs=${TEST_JOBS:-2}
run_one() {
  local t=$1 name log rc start
  name=$(basename "$t")
  log="$logdir/$name.log"
  start=$(date +%s)
  case "$t" in
    *.sh) timeout "${TEST_TIMEOUT:-900}" bash "$t" >"$log" 2>&1 ;;
    *) timeout "${TEST_TIMEOUT:-900}" "$t" --gtest_brief=1 >"$log" 2>&1 ;;
  esac
  rc=$?
  echo "$rc $(( $(date +%s) - start ))" >"$log.rc"
}
export -f run_one
export logdir
printf '%s\n' "$@" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {}
pass=0; fail=0; bad=()
for t in "$@"; do
  name=$(basename "$t"); log="$logdir/$name.log"
  read -r rc secs <"$log.rc"
  p=$(grep -oE '^\[  PASSED  \] [0-9]+' "$log" | awk '{s+=$4} END{print s+0}')
  f=$(grep -oE '^\[  FAILED  \] [0-9]+ test' "$log" | awk '{s+=$4} END{print s+0}')
  if [ "$p" = 0 ] && [ "$f" = 0 ]; then
    line=$(grep -oE '[0-9]+ passed, [0-9]+ failed' "$log" | tail -1)
    if [ -n "$line" ]; then
      p=$(echo "$line" | awk '{print $1}'); f=$(echo "$line" | awk '{print $3}')
    elif [ "$rc" = 0 ]; then p=1; else f=1; fi
  fi
  # A binary that crashed or timed out after some passes is still a failure, and so is a test
  # that ran nothing: a script whose line reads "0 passed, 0 failed" or a binary with no cases.
  if [ "$rc" != 0 ] && [ "$f" = 0 ]; then f=1; fi
  norun=0
  if [ "$p" = 0 ] && [ "$f" = 0 ]; then f=1; norun=1; fi
  if grep -qE '^\[==========\] 0 tests' "$log"; then p=0; f=1; norun=1; fi
  pass=$((pass + p)); fail=$((fail + f))
  status=ok; [ "$rc" = 0 ] || { status="FAIL (rc=$rc)"; bad+=("$t"); }
  [ "$norun" = 1 ] && [ "$rc" = 0 ] && { status="FAIL (ran nothing)"; bad+=("$t"); }
  printf '%-40s %5s passed %3s failed %4ss  %s\n' "$name" "$p" "$f" "$secs" "$status"
done
for t in "${bad[@]}"; do
  echo "---- $(basename "$t") (last 40 lines of $logdir/$(basename "$t").log)"
  tail -40 "$logdir/$(basename "$t").log"
done
echo "tests: $pass passed, $fail failed"
[ "$fail" = 0 ] && [ ${#bad[@]} = 0 ]
