#!/usr/bin/env bash
# gcmsc-sim --live with an SDL virtual joystick (SDL_JoystickAttachVirtual: no hardware, no
# display; SDL's joystick subsystem needs no video driver): the scripted axis and buttons drive
# door_open_teleop through the hand-controller model, emulator, CAN bus and driver until the
# door opens by >= 10 deg; the released deadman holds the grip still; the end button ends the
# primitive with operator_end; the stop and abort buttons give operator_stop and aborted; the
# recorded session (--record-operator) replays as a scripted task with a byte-identical log.csv
# and a result.json equal but for its wall-clock fields. --live-speed runs it faster than the
# wall clock.
set -u
default=build/host/bin/gcmsc-sim
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin/gcmsc-sim
bin=${GCMSC_SIM:-$default}
[ -x "$bin" ] || { echo "no gcmsc-sim binary"; echo "0 passed, 1 failed"; exit 1; }
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
result_of() { sed -n 's/^  "result": "\(.*\)",$/\1/p' "$1/result.json"; }
export SDL_VIDEODRIVER=dummy SDL_AUDIODRIVER=dummy
task=tasks/paper/door_open_teleop.toml
live() { "$bin" "$@" --live --live-speed 1000 --live-no-keys --live-quiet --live-rot 5 </dev/null; }

# 1. The door opens, the deadman holds the grip, the end button ends it (CAN path).
live "$task" --live-virtual "$here/door_open.virtual" --out "$tmp/live" \
  --record-operator "$tmp/rec.toml" >"$tmp/live.json" 2>"$tmp/live.err"; rc=$?
check "live run exits 0" '[ $rc = 0 ]'
check "the device is the virtual joystick" 'grep -q "SDL joystick .gcmsc virtual 6-axis" "$tmp/live.err"'
# The force-reflection cue: the door's contact force reaches the device's rumble.
check "rumble sent, scaled to the contact force" \
  'grep -qE "rumble: [1-9][0-9]* commands, max 0\.[0-9]*[1-9]" "$tmp/live.err"'
# One python3 run reads result.json and log.csv: the door turns while the deadman is held
# (0.5..3.5 s) and not after its release (4.3..5.0 s, beyond the one-cycle lag and the arm's
# settling).
python3 - "$tmp/live" >"$tmp/vals" <<'EOF'
import csv, json, sys
r = json.load(open(sys.argv[1] + "/result.json"))
rows = list(csv.DictReader(open(sys.argv[1] + "/log.csv")))
env = lambda t: float(min(rows, key=lambda x: abs(float(x["t"]) - t))["env"])
print(f"result={r['result']} path={r['path']}")
print(f"t_end_ok={int(5.0 <= r['t_end_s'] <= 5.05)} opened={int(r['env_max'] >= 10)}")
print(f"held={int(env(3.5) - env(0.5) >= 5)} still={int(abs(env(5.0) - env(4.3)) < 0.3)}")
EOF
. "$tmp/vals"
check "result operator_end" '[ "$result" = operator_end ]'
check "CAN path" '[ "$path" = can ]'
check "ended at the end button (5.0 s)" '[ "$t_end_ok" = 1 ]'
check "door opened >= 10 deg" '[ "$opened" = 1 ]'
check "door turns while engaged (>= 5 deg in 3 s)" '[ "$held" = 1 ]'
check "door holds while released (< 0.3 deg)" '[ "$still" = 1 ]'
# The recorded script has no hand-controller motion after the release at 4.0 s.
check "no recorded motion after the deadman's release" \
  '! grep -E "t0_s = (4\.[0-9]|5\.)" "$tmp/rec.toml" | grep -q . && grep -q "t0_s = 3\.9" "$tmp/rec.toml"'
check "recorded end_s" 'grep -qE "^end_s = 5(\.0)?$" "$tmp/rec.toml"'

# 2. The recorded session replays as a scripted task: the same log.csv, the same result.
"$bin" "$tmp/rec.toml" --out "$tmp/replay" >/dev/null 2>"$tmp/replay.err"; rc=$?
check "replay exits 0" '[ $rc = 0 ]'
check "replayed log.csv byte-identical" 'cmp -s "$tmp/live/log.csv" "$tmp/replay/log.csv"'
grep -vE '"(wall_s|speed_x_real_time)"' "$tmp/live/result.json" >"$tmp/a.json"
grep -vE '"(wall_s|speed_x_real_time)"' "$tmp/replay/result.json" >"$tmp/b.json"
check "replayed result.json equal but for wall-clock fields" 'cmp -s "$tmp/a.json" "$tmp/b.json"'

# --paced (the task's own script, paced as a live run, what a view of a scripted task uses): the
# same log as the plain run.
"$bin" "$task" --paced --live-speed 1000 --out "$tmp/paced" >/dev/null 2>"$tmp/paced.err"; rc=$?
"$bin" "$task" --out "$tmp/plain" >/dev/null 2>&1
check "--paced: exit 0, the scripted run's log.csv" \
  '[ $rc = 0 ] && cmp -s "$tmp/paced/log.csv" "$tmp/plain/log.csv" && grep -q "^paced: .*result end_time" "$tmp/paced.err"'

# 3. Stop and abort buttons, direct path.
live "$task" --direct --live-virtual "$here/stop.virtual" --out "$tmp/stop" >/dev/null 2>&1
check "stop button: operator_stop" '[ "$(result_of "$tmp/stop")" = operator_stop ]'
live "$task" --direct --live-virtual "$here/abort.virtual" --out "$tmp/abort" >/dev/null 2>&1
check "abort button: aborted" '[ "$(result_of "$tmp/abort")" = aborted ]'

# 4. Camera and world mode (card_insertion, camera in the file): the device's x push moves the
# card (the slot guides it) and the end button ends the step.
for m in camera world; do
  live tasks/paper/card_insertion.toml --set "sensor.teleop.teleMode=\"$m\"" \
    --live-virtual "$here/push_x.virtual" --out "$tmp/$m" >/dev/null 2>&1
  mm=$(sed -n 's/^    "trdel_p_mm": \([0-9]*\).*/\1/p' "$tmp/$m/result.json")
  check "$m mode: operator_end after a push of >= 10 mm" \
    '[ "$(result_of "$tmp/$m")" = operator_end ] && [ "${mm:-0}" -ge 10 ]'
done

# 5. Force reflection on: the primitive's hand-controller torques go to the hand controller in
# its RPDO (0x240) over CAN, and the cue follows the torques its emulator applies.
# Hand-controller RPDOs (candump: FD flags, then Torque0..5, 2 bytes each) with a torque not zero.
torques() { sed -n 's/.* 240##1\(.\{24\}\).*/\1/p' "$1" | grep -vc '^0*$'; }
live "$task" --live-virtual "$here/stop.virtual" --can-log "$tmp/plain.can" >/dev/null 2>&1
live "$task" --set sensor.teleop.forceReflection=true --set 'sensor.teleop.reflectGains=[1,1,1,1,1,1]' \
  --set 'sensor.teleop.maxReflectTorque=[500,500,500,500,500,500]' --can-log "$tmp/refl.can" \
  --live-virtual "$here/door_open.virtual" --out "$tmp/refl" >/dev/null 2>"$tmp/refl.err"
check "reflection: torques in the hand controller's RPDO" \
  '[ "$(torques "$tmp/refl.can")" -ge 100 ]'
check "no reflection: the RPDO's torques stay zero" '[ "$(torques "$tmp/plain.can")" = 0 ]'
check "reflection: the cue follows the applied torques" \
  'grep -qE "rumble: [1-9][0-9]* commands, max (0\.[5-9]|1\.00)" "$tmp/refl.err"'

# 6. The terminal's keys (no device; a pseudo-terminal from script(1)): Tab engages the deadman,
# "ee" sets half a deflection about rz, Enter ends. Keys arrive on the wall clock, so only what
# any pace gives is checked: the door moved and the end key ended the step.
( sleep 1; printf '\tee'; sleep 2.5; printf '\n'; sleep 3 ) |
  timeout 60 script -qfec "$bin $task --live --live-speed 4 --out $tmp/keys" /dev/null >/dev/null 2>&1
mm=$(sed -n 's/^  "env_max": \([0-9]*\).*/\1/p' "$tmp/keys/result.json" 2>/dev/null)
check "keys: operator_end after the door moved >= 3 deg" \
  '[ "$(result_of "$tmp/keys")" = operator_end ] && [ "${mm:-0}" -ge 3 ]'

# 7. Refusals: live options without --live; no input at all; a bad axis map.
"$bin" "$task" --live-speed 2 >/dev/null 2>"$tmp/e"; rc=$?
check "--live-speed without --live refused" '[ $rc = 2 ] && grep -q "need --live" "$tmp/e"'
"$bin" "$task" --live --live-no-keys </dev/null >/dev/null 2>"$tmp/e"; rc=$?
check "no device: exit 2, says why" '[ $rc = 2 ] && grep -q "no input" "$tmp/e"'
live "$task" --live-virtual "$here/stop.virtual" --live-axes 'rz=q5' >/dev/null 2>"$tmp/e"; rc=$?
check "bad axis map refused" '[ $rc = 2 ] && grep -q -- "--live-axes" "$tmp/e"'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
