#!/usr/bin/env bash
# Brief libFuzzer run of every reader's target of mk/fuzz.mk (the long one is `make fuzz`):
# each first runs its whole seed corpus ($O/host/fuzz/NAME-seed: the tree's files it reads and
# the regression inputs of test/fuzz/regressions/NAME), then mutates from it, a fixed seed, at
# most FUZZ_BRIEF_RUNS runs or FUZZ_BRIEF_SECONDS s each. A crash, sanitizer report or broken
# property (the harnesses' fail()) fails the target. One case per target.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
O=${TEST_LOG_DIR:-build/test-logs}
O=${O%/test-logs}
case "$O" in /*) ;; *) O="$root/$O" ;; esac
runs=${FUZZ_BRIEF_RUNS:-5000}
secs=${FUZZ_BRIEF_SECONDS:-15}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
fail=0
for name in taskfile_fuzz world_fuzz sequence_fuzz session_log_fuzz replay_csv_fuzz canreplay_fuzz; do
  fz="$O/host/fuzz/$name"
  seed="$O/host/fuzz/$name-seed"
  if [ ! -x "$fz" ] || [ ! -f "$seed/.stamp" ]; then
    echo "FAIL $name: not built ($fz, $seed)"
    fail=$((fail + 1))
    continue
  fi
  mkdir -p "$work/$name"
  if (cd "$work" && "$fz" -seed=1 -runs="$runs" -max_total_time="$secs" \
    -artifact_prefix="$work/$name-" "$work/$name" "$seed" >"$work/$name.log" 2>&1); then
    echo "ok   $name: $(grep -oE '^Done [0-9]+ runs in [0-9]+ second' "$work/$name.log" | tail -1)"
    pass=$((pass + 1))
  else
    echo "FAIL $name:"
    tail -30 "$work/$name.log"
    fail=$((fail + 1))
  fi
done
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
