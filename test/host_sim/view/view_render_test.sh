#!/usr/bin/env bash
# The video path of make sim on one task: gcmsc-sim --states leaves log.csv and result.json as
# they are without it and writes states.csv + scene.xml; gcmsc-render draws a few of its rows
# offscreen (EGL surfaceless, no display) into an H.264 yuv420p MP4 and a still that shows the
# scene (pixels.py: not blank, the arm's colour); bad input is refused with its reason.
set -u
default=build/host/bin
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin
bin=${GCMSC_BIN_DIR:-$default}
here=$(cd "$(dirname "$0")" && pwd)
for b in gcmsc-sim gcmsc-render; do
  [ -x "$bin/$b" ] || { echo "no $bin/$b"; echo "0 passed, 1 failed"; exit 1; }
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
unset DISPLAY
task=tasks/paper/card_slide.toml
"$bin/gcmsc-sim" $task --out "$tmp/a" >/dev/null 2>&1
"$bin/gcmsc-sim" $task --out "$tmp/b" --states --states-fps 25 >/dev/null 2>&1
check "log.csv the same with --states" 'cmp -s "$tmp/a/log.csv" "$tmp/b/log.csv"'
check "result.json the same with --states" \
  'cmp -s <(grep -vE "wall_s|speed_x" "$tmp/a/result.json") <(grep -vE "wall_s|speed_x" "$tmp/b/result.json")'
check "no states.csv without --states" '[ ! -e "$tmp/a/states.csv" ]'
# One row per 40 ms of simulated time from the primitive's start, plus the final state.
t_end=$(sed -nE 's/.*"t_end_s": ([0-9.]+).*/\1/p' "$tmp/b/result.json")
rows=$(($(wc -l <"$tmp/b/states.csv") - 1))
check "states.csv: a row per 40 ms ($rows rows for $t_end s)" \
  "awk -v r=$rows -v t=$t_end 'BEGIN { e = t / 0.04; exit !(r >= e - 2 && r <= e + 3) }'"
check "states.csv: the last row is the result" \
  'tail -1 "$tmp/b/states.csv" | cut -d, -f6 | grep -qx "$(sed -nE "s/.*\"result\": \"([^\"]*)\".*/\1/p" "$tmp/b/result.json")"'
"$bin/gcmsc-render" "$tmp/b" --frames 12 --hold 0.2 --out "$tmp/v.mp4" --still "$tmp/s.ppm" \
  >"$tmp/r" 2>&1; rc=$?
check "gcmsc-render exits 0 ($(cat "$tmp/r"))" '[ $rc = 0 ]'
check "rendered by Mesa's software rasterizer through EGL" 'grep -q llvmpipe "$tmp/r"'
probe=$(ffprobe -v error -select_streams v:0 -count_frames \
  -show_entries stream=codec_name,pix_fmt,width,height,nb_read_frames -of csv=p=0 "$tmp/v.mp4")
check "MP4: h264 yuv420p 640x480, 12 + 5 frames ($probe)" '[ "$probe" = "h264,640,480,yuv420p,17" ]'
check "the still shows the scene" 'python3 "$here/pixels.py" "$tmp/s.ppm"'
# A picture of the arm only, no scene: the check must see a blank one as blank.
head -c 15 "$tmp/s.ppm" >/dev/null
python3 -c "open('$tmp/blank.ppm','wb').write(b'P6\n64 48\n255\n' + bytes([90,90,90]) * 64 * 48)"
check "a uniform picture fails the pixel check" '! python3 "$here/pixels.py" "$tmp/blank.ppm" >/dev/null'
# Bad input: the reason, exit 2, nothing written.
"$bin/gcmsc-render" "$tmp/a" --out "$tmp/none.mp4" >/dev/null 2>"$tmp/e"; rc=$?
check "no scene.xml: exit 2, named" '[ $rc = 2 ] && grep -q "scene.xml" "$tmp/e" && [ ! -e "$tmp/none.mp4" ]'
cp -r "$tmp/b" "$tmp/c"
sed -i '3s/,[^,]*$/,oops/' "$tmp/c/states.csv"
"$bin/gcmsc-render" "$tmp/c" --out "$tmp/none.mp4" >/dev/null 2>"$tmp/e"; rc=$?
check "malformed row: exit 2, file:line and column" \
  '[ $rc = 2 ] && grep -q "states.csv:3: column q[0-9]*: not a number" "$tmp/e" && [ ! -e "$tmp/none.mp4" ]'
"$bin/gcmsc-render" "$tmp/b" --size 641x480 >/dev/null 2>"$tmp/e"; rc=$?
check "odd size refused" '[ $rc = 2 ] && grep -q -- "--size" "$tmp/e"'
"$bin/gcmsc-sim" $task --states >/dev/null 2>"$tmp/e"; rc=$?
check "--states without --out refused" '[ $rc = 2 ] && grep -q -- "--states needs --out" "$tmp/e"'
"$bin/gcmsc-sim" $task --remote --states >/dev/null 2>"$tmp/e"; rc=$?
check "--states with --remote refused" '[ $rc = 2 ] && grep -q "not --remote" "$tmp/e"'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
