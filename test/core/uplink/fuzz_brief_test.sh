#!/usr/bin/env bash
# Brief libFuzzer run of the uplink decoder (the long one is `make fuzz-uplink`): a fixed seed,
# at most 30000 runs or 10 s (UPLINK_FUZZ_RUNS, UPLINK_FUZZ_SECONDS), so it stays brief on a
# loaded machine. Fails on any crash, sanitizer report or oracle trap (see
# test/core/uplink/fuzz/uplink_fuzz.cpp).
set -u
O=${TEST_LOG_DIR:-build/test-logs}
O=${O%/test-logs}
fuzz=${UPLINK_FUZZ:-$O/host/fuzz/uplink_fuzz}
[ -x "$fuzz" ] || { echo "missing $fuzz"; echo "0 passed, 1 failed"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if "$fuzz" -seed=1 -runs="${UPLINK_FUZZ_RUNS:-30000}" -max_total_time="${UPLINK_FUZZ_SECONDS:-10}" -max_len=4096 "$work" >"$work/log" 2>&1; then
  grep -E '^Done|stat::number_of_executed_units' "$work/log" | tail -2
  echo "1 passed, 0 failed"
else
  tail -40 "$work/log"
  echo "0 passed, 1 failed"
  exit 1
fi
