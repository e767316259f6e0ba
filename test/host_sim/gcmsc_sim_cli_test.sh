#!/usr/bin/env bash
# gcmsc-sim's command line: an invalid task file gives a field-level error and simulates
# nothing (no output directory); bad options are refused.
set -u
# make test sets TEST_LOG_DIR=$(O)/test-logs: the binary is $(O)/host/bin/gcmsc-sim.
default=build/host/bin/gcmsc-sim
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin/gcmsc-sim
bin=${GCMSC_SIM:-$default}
[ -x "$bin" ] || { echo "no gcmsc-sim binary"; echo "0 passed, 1 failed"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
sed 's/^forceGains = .*/forceGains = [0.015, 0.015, -1, 0.00002, 0.00002, 0.00002]/' \
  tasks/paper/door_open_auto.toml >"$tmp/bad.toml"
"$bin" "$tmp/bad.toml" --out "$tmp/out" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "invalid file exits 2" '[ $rc = 2 ]'
check "error names the field" 'grep -q "forceGains" "$tmp/e"'
check "nothing simulated" '[ ! -e "$tmp/out" ]'
"$bin" tasks/paper/door_open_auto.toml --cartesian-period-ms 2.5 >/dev/null 2>"$tmp/e"; rc=$?
check "fractional period refused" '[ $rc = 2 ] && grep -q "cartesian-period-ms" "$tmp/e"'
"$bin" "$tmp/missing.toml" >/dev/null 2>&1; rc=$?
check "missing file exits 2" '[ $rc = 2 ]'
# A [scene] value out of range is an invalid task file too: exit 2, file:line:col and the key.
sed 's/^door_open_deg = .*/door_open_deg = 500/' tasks/paper/door_close.toml >"$tmp/scene.toml"
line=$(grep -n '^door_open_deg' "$tmp/scene.toml" | cut -d: -f1)
"$bin" "$tmp/scene.toml" --out "$tmp/sc" >/dev/null 2>"$tmp/e"; rc=$?
check "bad [scene] value exits 2" '[ $rc = 2 ]'
check "bad [scene] value named with its place" \
  'grep -q "^$tmp/scene.toml:$line:17: scene.door_open_deg: must be within 0 .. 50" "$tmp/e"'
check "bad [scene] value: nothing simulated" '[ ! -e "$tmp/sc" ]'
# --set: checked like the file (exit 2, the override named), and it changes the run.
"$bin" tasks/paper/door_close.toml --set scene.door_open_deg=500 --out "$tmp/s1" >/dev/null 2>"$tmp/e"; rc=$?
check "--set bad [scene] value exits 2, named" \
  '[ $rc = 2 ] && grep -q "^--set scene.door_open_deg: scene.door_open_deg: must be within" "$tmp/e" && [ ! -e "$tmp/s1" ]'
"$bin" tasks/paper/door_close.toml --set monitor.posThreshold=-3 >/dev/null 2>"$tmp/e"; rc=$?
check "--set out-of-range value exits 2, named" \
  '[ $rc = 2 ] && grep -q "^--set monitor.posThreshold: monitor.posThreshold: value -3 out of range" "$tmp/e"'
"$bin" tasks/paper/door_close.toml --set monitor.posThreshlod=3 >/dev/null 2>"$tmp/e"; rc=$?
check "--set unknown key exits 2" '[ $rc = 2 ] && grep -q "monitor.posThreshlod: unknown key" "$tmp/e"'
"$bin" tasks/paper/door_close.toml --set monitor.posThreshold >/dev/null 2>"$tmp/e"; rc=$?
check "--set without =value exits 2" '[ $rc = 2 ] && grep -q "expected --set section.key=value" "$tmp/e"'
"$bin" tasks/paper/door_close.toml --set 'sensor.force.forceGains=[0.015, 0.015' >/dev/null 2>"$tmp/e"; rc=$?
check "--set malformed TOML exits 2" '[ $rc = 2 ] && grep -q "not a TOML value" "$tmp/e"'
"$bin" tasks/paper/door_close.toml --set task.name.x=1 >/dev/null 2>"$tmp/e"; rc=$?
check "--set through a value exits 2" '[ $rc = 2 ] && grep -q "is a value, not a section" "$tmp/e"'
"$bin" tasks/paper/door_close.toml --direct --out "$tmp/s2" --set scene.door_open_deg=12 \
  --set 'trajectory.trTnDestRelative={ translation_mm = [0, 0, 0], rpy_deg = [0, 0, -14] }' \
  >/dev/null 2>&1; rc=$?
check "--set values are used" \
  '[ $rc = 0 ] && grep -qE "\"env_start\": 1[12]\.9|\"env_start\": 12\.0" "$tmp/s2/result.json"'
"$bin" --help >"$tmp/h"; rc=$?
check "--help documents --set" '[ $rc = 0 ] && grep -q -- "--set SECTION.KEY=VALUE" "$tmp/h"'
echo "$pass passed, $fail failed"
[ $fail = 0 ]
# --- CAN path: the default path, --direct, --can-log in candump format
# with one SYNC (id 080) per bus and servo cycle, readable by gcmsc-canreplay. The summary
# above counts the checks so far; the line below is the script's final one.
replay=${bin%/gcmsc-sim}/gcmsc-canreplay
"$bin" tasks/paper/door_open_auto.toml --direct --can-log "$tmp/x.log" >/dev/null 2>"$tmp/e"; rc=$?
check "--direct with --can-log refused" '[ $rc = 2 ] && grep -q "can-log" "$tmp/e" && [ ! -e "$tmp/x.log" ]'
"$bin" tasks/paper/door_open_auto.toml --can-log "$tmp/nodir/can.log" >/dev/null 2>&1; rc=$?
check "unwritable --can-log does not start" '[ $rc = 4 ]'
"$bin" tasks/paper/door_open_auto.toml --out "$tmp/can" --can-log "$tmp/can.log" >/dev/null 2>&1; rc=$?
check "CAN run exits 0" '[ $rc = 0 ]'
check "result.json says path can" 'grep -q "\"path\": \"can\"" "$tmp/can/result.json"'
check "no CAN fault" 'grep -q "\"can_fault\": \"\"" "$tmp/can/result.json"'
cycles=$(sed -n 's/.*"can_cycles": \([0-9]*\).*/\1/p' "$tmp/can/result.json")
frames=$(sed -n 's/.*"can_frames": \([0-9]*\).*/\1/p' "$tmp/can/result.json")
sim_ms=$(sed -n 's/.*"sim_s": \([0-9]*\)\.\([0-9]*\).*/\1\2/p' "$tmp/can/result.json")
check "can_cycles covers the simulated time (one per ms)" \
  '[ -n "$cycles" ] && [ -n "$sim_ms" ] && [ "$sim_ms" -gt 10000 ] && [ "$cycles" -ge "$sim_ms" ]'
check "every line in candump format" \
  '! grep -qvE "^\([0-9]+\.[0-9]{6}\) can[0-2] [0-9A-F]{3}#(#[0-9A-F])?([0-9A-F]{2})*$" "$tmp/can.log"'
check "frame count = can_frames" '[ "$(wc -l <"$tmp/can.log")" = "$frames" ]'
check "one SYNC per bus and cycle" '[ "$(grep -c " 080#" "$tmp/can.log")" = $((3 * cycles)) ]'
check "FD frames use ##" 'grep -qE " [0-9A-F]{3}##[0-9A-F]" "$tmp/can.log"'
if [ -x "$replay" ]; then
  "$replay" "$tmp/can.log" --quiet >"$tmp/r" 2>&1; rc=$?
  check "gcmsc-canreplay parses the log" '[ $rc = 0 ] && grep -q "replayed $frames frames" "$tmp/r"'
  check "replay sees every cycle, none faulted" 'grep -q " $cycles cycles, 0 cycles with faults" "$tmp/r"'
else
  check "gcmsc-canreplay built" 'false'
fi
"$bin" tasks/paper/door_open_auto.toml --direct --out "$tmp/direct" >/dev/null 2>&1; rc=$?
check "direct run exits 0, path direct" '[ $rc = 0 ] && grep -q "\"path\": \"direct\"" "$tmp/direct/result.json"'
check "same result code both ways" \
  '[ "$(grep "\"result\"" "$tmp/can/result.json")" = "$(grep "\"result\"" "$tmp/direct/result.json")" ]'
echo "$pass passed, $fail failed"
[ $fail = 0 ]
