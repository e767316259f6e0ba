#!/usr/bin/env bash
# make sim's page on one short task (tools/plot/make_sim.sh, videos at 5 frames/s to keep it
# short): REPORT.md and index.html are written, the page links its figures and video relatively,
# and headless Chromium (started here; it ends with its command, the trap cleans up) loads them
# all: the page's own script sets <body data-media="ok"> only when every img is complete with a
# natural width and every video has readyState >= 2; its screenshot is not blank. The same page
# with its video missing must not be marked ok.
set -u
default=build/host/bin
[ -n "${TEST_LOG_DIR:-}" ] && default=${TEST_LOG_DIR%/test-logs}/host/bin
bin=${GCMSC_BIN_DIR:-$default}
root=$(cd "$(dirname "$0")/../../.." && pwd)
for b in gcmsc-sim gcmsc-render; do
  [ -x "$bin/$b" ] || { echo "no $bin/$b"; echo "0 passed, 1 failed"; exit 1; }
done
command -v chromium >/dev/null || { echo "no chromium (mk/deps-sim.txt)"; echo "0 passed, 1 failed"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
mkdir -p "$tmp/tasks"
cp "$root/tasks/paper/card_slide.toml" "$tmp/tasks/"
SIM_JOBS=1 SIM_FPS=5 bash "$root/tools/plot/make_sim.sh" "$bin/gcmsc-sim" "$tmp/out" "$tmp/tasks" \
  >"$tmp/log" 2>&1; rc=$?
check "make_sim.sh exits 0" '[ $rc = 0 ]'
check "a progress line for the task and the total wall time" \
  'grep -q "^make sim: card_slide " "$tmp/log" && grep -q "^make sim: total wall time" "$tmp/log"'
check "the video was made" '[ -s "$tmp/out/card_slide/video.mp4" ]'
check "index.html links its media relatively" \
  'grep -q "src=\"card_slide/video.mp4\"" "$tmp/out/index.html" && grep -q "<img src=\"fig6_card_slide.png\"" "$tmp/out/index.html" && ! grep -q "src=\"/" "$tmp/out/index.html"'
check "the page has the result code and the paper's value" \
  'grep -q "end_conditions_met\|pos_threshold\|end_time" "$tmp/out/index.html" && grep -q "slides to the backplane" "$tmp/out/index.html"'
browse() { # FILE ARGS...: headless Chromium, no profile left behind
  local f=$1; shift
  timeout 90 chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$tmp/profile" --virtual-time-budget=15000 "$@" "file://$f" 2>>"$tmp/chromium.log"
}
browse "$tmp/out/index.html" --dump-dom >"$tmp/dom.html"
check "Chromium: every figure and video loaded ($(grep -o 'data-images="[^"]*" data-videos="[^"]*"' "$tmp/dom.html"))" \
  'grep -q "<body data-media=\"ok\"" "$tmp/dom.html"'
browse "$tmp/out/index.html" --screenshot="$tmp/page.png" --window-size=1100,1400 >/dev/null
ffmpeg -loglevel error -y -i "$tmp/page.png" -pix_fmt rgb24 "$tmp/page.ppm" 2>/dev/null
check "the screenshot is not blank" \
  'python3 "$root/test/host_sim/view/pixels.py" "$tmp/page.ppm" --min-arm 0 --min-colours 40'
mv "$tmp/out/card_slide/video.mp4" "$tmp/out/card_slide/gone.mp4"
browse "$tmp/out/index.html" --dump-dom >"$tmp/dom2.html"
check "a missing video is not marked loaded" \
  'grep -q "<body data-media=\"wait\"" "$tmp/dom2.html"'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
