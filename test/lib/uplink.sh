# Shared by the uplink shell tests (sourced after `set -u`; not a test itself: run.sh runs
# *_test.sh only): the build's paths, the pass/fail counters and their helpers.
#   O      build folder (from TEST_LOG_DIR=<O>/test-logs, as make test sets it; default build)
#   umi, sim, uplink_remote   the host programs
#   SPEED  how much faster than the wall clock stations and remotes run (default 10)
#   ok NAME / bad NAME / check NAME EXPR    count and print a check
#   waitfor FILE REGEX   wait until FILE has a line matching the extended REGEX, up to
#                        WAITFOR_S seconds of wall time (default 20); says so if it times out
O=${TEST_LOG_DIR:-build/test-logs}
O=${O%/test-logs}
umi=$O/host/bin/gcmsc-umi
sim=$O/host/bin/gcmsc-sim
uplink_remote=$O/host/bin/gcmsc-uplink-remote
SPEED=${SPEED:-10}
WAITFOR_S=${WAITFOR_S:-20}
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
waitfor() {
  local i
  for i in $(seq $((WAITFOR_S * 10))); do
    grep -qE "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "(timed out waiting for '$2' in $1)"
  return 1
}
