#!/usr/bin/env bash
# gcmsc-sim --view under Xvfb (started here, stopped by the trap, also on failure): the window
# opens on the X screen, the task runs to its result, the window's own picture (glReadPixels)
# and the X server's screen (xwd) both show the scene (pixels.py: not blank, the arm's colour),
# log.csv is the same as a run without the view, and the pause, step, restart and quit keys work.
set -u
default=build/host/bin
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin
bin=${GCMSC_BIN_DIR:-$default}/gcmsc-sim
here=$(cd "$(dirname "$0")" && pwd)
[ -x "$bin" ] || { echo "no $bin"; echo "0 passed, 1 failed"; exit 1; }
command -v Xvfb >/dev/null || { echo "no Xvfb (mk/deps-sim.txt: xvfb)"; echo "0 passed, 1 failed"; exit 1; }
tmp=$(mktemp -d)
xpid="" spid=""
cleanup() {
  [ -n "$spid" ] && kill "$spid" 2>/dev/null
  [ -n "$xpid" ] && kill "$xpid" 2>/dev/null
  wait 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
Xvfb -displayfd 3 -screen 0 1024x768x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
xpid=$!
for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.1; done
check "Xvfb started" '[ -s "$tmp/display" ]'
export DISPLAY=:$(head -1 "$tmp/display")
task=tasks/paper/card_slide.toml
# No --view-close: the window stays on the screen with the result until SIGTERM closes it.
"$bin" $task --out "$tmp/w" --view --view-speed 20 --view-size 480x360 \
  --view-screenshot "$tmp/win.ppm" >"$tmp/out" 2>"$tmp/err" &
spid=$!
for _ in $(seq 600); do [ -s "$tmp/w/result.json" ] && break; sleep 0.1; done
check "the task ran to its end in the window" '[ -s "$tmp/w/result.json" ]'
sleep 0.3
check "a gcmsc-sim window is on the X screen" \
  'xwininfo -root -tree 2>/dev/null | grep -q "gcmsc-sim card_slide"'
xwd -root -silent >"$tmp/screen.xwd" 2>/dev/null
ffmpeg -loglevel error -y -i "$tmp/screen.xwd" -pix_fmt rgb24 "$tmp/screen.ppm" 2>/dev/null
check "the X screen shows the scene" 'python3 "$here/pixels.py" "$tmp/screen.ppm" --min-arm 1000'
kill -TERM "$spid"; wait "$spid"; rc=$?; spid=""
check "SIGTERM closes the window: exit 0 ($(tail -1 "$tmp/err"))" '[ $rc = 0 ]'
check "the window's picture shows the scene" 'python3 "$here/pixels.py" "$tmp/win.ppm" --min-arm 1000'
"$bin" $task --out "$tmp/plain" >/dev/null 2>&1
check "log.csv the same with the view" 'cmp -s "$tmp/plain/log.csv" "$tmp/w/log.csv"'
check "the result the same with the view" \
  '[ "$(grep "\"result\"" "$tmp/plain/result.json")" = "$(grep "\"result\"" "$tmp/w/result.json")" ]'
# The keys, sent with xdotool: space pauses (the picture and the progress stop), the right arrow
# steps one Cartesian cycle (the picture changes once), R restarts (the primitive's clock starts
# again: a second "t=  0.01 s" progress line), Q quits (operator_stop).
shot() { xwd -root -silent 2>/dev/null | md5sum | cut -d' ' -f1; }
# gcmsc-sim's progress lines end in \r: one a second of the primitive's time.
starts() { tr '\r' '\n' <"$tmp/kerr" | grep -c "t=  0.01 s"; }
"$bin" $task --out "$tmp/k" --view --view-size 480x360 >"$tmp/kout" 2>"$tmp/kerr" &
spid=$!
for _ in $(seq 300); do tr '\r' '\n' <"$tmp/kerr" | grep -q "t=  1.00 s" && break; sleep 0.1; done
win=$(xdotool search --name "gcmsc-sim card_slide" | head -1)
key() { xdotool key --window "$win" "$1"; sleep 0.4; }
key space
a=$(shot); bytes=$(wc -c <"$tmp/kerr"); sleep 1.2; b=$(shot)
check "space pauses: the picture stands still" '[ -n "$win" ] && [ "$a" = "$b" ]'
check "space pauses: the run stands still" '[ "$(wc -c <"$tmp/kerr")" = "$bytes" ]'
key Right
c=$(shot); sleep 0.8; d=$(shot)
check "right arrow: one step, then paused again" '[ "$c" != "$b" ] && [ "$c" = "$d" ]'
key space
key r
for _ in $(seq 100); do [ "$(starts)" -ge 2 ] && break; sleep 0.1; done
check "R restarts the task" '[ "$(starts)" -ge 2 ]'
key q
wait "$spid"; rc=$?; spid=""
check "Q quits: exit 0, the run ends with operator_stop" \
  '[ $rc = 0 ] && grep -q "\"result\": \"operator_stop\"" "$tmp/k/result.json"'
# --live with --view: an SDL virtual joystick (no hardware) drives door_open_teleop over CAN in
# the window; the door opens by at least 10 deg, the end button ends it, the window shows it.
SDL_VIDEODRIVER=dummy SDL_AUDIODRIVER=dummy "$bin" tasks/paper/door_open_teleop.toml --live \
  --live-virtual "$here/../live/door_open.virtual" --live-speed 10 --live-no-keys --live-quiet \
  --live-rot 5 --view --view-size 480x360 --view-screenshot "$tmp/live.ppm" --out "$tmp/lv" \
  </dev/null >"$tmp/lv.json" 2>"$tmp/lv.err"; rc=$?
check "live in the window: exit 0 ($(tail -1 "$tmp/lv.err"))" '[ $rc = 0 ]'
check "live in the window: result operator_end" \
  'grep -q "\"result\": \"operator_end\"" "$tmp/lv/result.json"'
check "live in the window: the door opened >= 10 deg" \
  'python3 -c "import json,sys; sys.exit(0 if json.load(open(\"$tmp/lv/result.json\"))[\"env_max\"] >= 10 else 1)"'
check "live in the window: the picture shows the scene" \
  'python3 "$here/pixels.py" "$tmp/live.ppm" --min-arm 1000'

DISPLAY=:999 "$bin" $task --view --view-close --out "$tmp/nd" >/dev/null 2>"$tmp/e"; rc=$?
check "no display: exit 4 with the reason, nothing run" \
  '[ $rc = 4 ] && grep -q "view:.*display" "$tmp/e" && [ ! -e "$tmp/nd" ]'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]

