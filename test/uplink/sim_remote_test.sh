#!/usr/bin/env bash
# End to end on real UDP loopback against host_sim's MuJoCo plant (issue 7, item 4):
#  1. gcmsc-umi simulate predicts a sequence on the MuJoCo plant through gcmsc-sim's runner:
#     the door (tools/umi/examples/door.toml: open the door 30 deg, close it) and the card
#     (examples/card.toml: slide, seat, unseat);
#  2. gcmsc-umi send --predict sends it over an 8 s round trip (4 s each way) with 5 % loss in
#     both directions (tools/linkemu inside gcmsc-umi) to `gcmsc-sim SCENE.toml --remote`;
#     the remote's result codes must equal the prediction's;
#  3. link loss in the middle of a task: the station disappears while the door opens; the remote
#     must end the primitive with link_loss, flush the queued close, hold, and keep the door
#     where it stopped.
# Both ends run K = $SPEED times faster than the wall clock (gcmsc-sim --speed, gcmsc-umi
# --time-scale): the remote's clock is the plant's simulated time, so what is compared does not
# depend on the machine's speed (a slow machine only makes the link look longer to the station).
# The door and card scenes each hold a whole sequence of paper tasks; the ORU change-out spans
# two scenes (grapple_lug, oru), which one remote cannot have yet. About 30 s of wall time.
set -u
O=${TEST_LOG_DIR:-build/test-logs}
O=${O%/test-logs}
umi=$O/host/bin/gcmsc-umi
sim=$O/host/bin/gcmsc-sim
SPEED=${SPEED:-10}
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
# Waits (up to 20 s wall) until file $1 has a line matching $2.
waitfor() { local i; for i in $(seq 200); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
w=$(mktemp -d)
rpid=""
cleanup() { [ -n "$rpid" ] && kill "$rpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
seq=tools/umi/examples/door.toml      # part 3
scene=tasks/paper/door_open_auto.toml
$umi keygen "$w/k" >/dev/null

# 0. bad remote-mode arguments: refused before anything runs
$sim $scene --listen 127.0.0.1:1 --key1 "$w/k" >/dev/null 2>"$w/e"; rc=$?
check "remote options without --remote refused" "[ $rc = 2 ] && grep -q 'need --remote' '$w/e'"
$sim $scene --remote >/dev/null 2>"$w/e"; rc=$?
check "--remote without --key1 refused" "[ $rc = 2 ] && grep -q 'key1' '$w/e'"
$sim $scene --remote --key1 "$w/nokey" >/dev/null 2>"$w/e"; rc=$?
check "--remote with a missing key file refused" "[ $rc = 2 ]"
$sim $scene --remote --key1 "$w/k" --speed 0 >/dev/null 2>"$w/e"; rc=$?
check "--speed 0 refused" "[ $rc = 2 ]"
$umi simulate tools/umi/examples/oru_changeout.toml --out "$w/x" >/dev/null 2>"$w/e"; rc=$?
check "simulate refuses a sequence over two scenes (one remote, one scene)" "[ $rc = 2 ] && grep -q 'one remote site has one scene' '$w/e'"

cat >"$w/noaccept.toml" <<T
[sequence]
name = "noaccept"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "door_open_auto.toml"
accept = ["pos_threshold"]
T
$umi send "$w/noaccept.toml" --remote 127.0.0.1:9 --key "$w/k" --predict --out "$w/na" --quiet >/dev/null 2>"$w/e"; rc=$?
check "send --predict: a step predicted not accepted: nothing sent (exit 1)" "[ $rc = 1 ] && grep -q 'nothing sent' '$w/e'"

# 1.+2. for each sequence (file, scene, steps): the prediction on the MuJoCo plant with its plot,
# then the same sequence over an 8 s round trip with 5 % loss to gcmsc-sim SCENE --remote
port=$((21000 + $$ % 20000))
run_sequence() {
  local seq=$1 scene=$2 nsteps=$3 tag
  tag=$(basename "$seq" .toml)
  $umi simulate $seq --out "$w/pred-$tag" >"$w/pred-$tag.txt" 2>&1; prc=$?
  cat "$w/pred-$tag.txt"
  check "$tag prediction: $nsteps steps predicted" "grep -c '^predict [0-9]' '$w/pred-$tag.txt' | grep -qx $nsteps"
  check "$tag prediction: per-cycle csv and a PNG plot" "[ \$(wc -l <'$w/pred-$tag/predict.csv') -gt 500 ] && file '$w/pred-$tag/predict.png' | grep -q PNG"
  sed -nE 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*/\2 \3/p' "$w/pred-$tag.txt" >"$w/p-$tag"
  port=$((port + 1))
  $sim $scene --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED >"$w/remote-$tag.log" 2>&1 &
  rpid=$!
  waitfor "$w/remote-$tag.log" listening
  local start wall
  start=$(date +%s.%N)
  timeout 120 $umi send $seq --remote 127.0.0.1:$port --key "$w/k" --delay 4 --loss 0.05 --seed 11 \
    --time-scale $SPEED --timeout 600 --log "$w/session-$tag.jsonl" --quiet --predict \
    --out "$w/pred2-$tag" >"$w/send-$tag.txt"; src=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
  cat "$w/remote-$tag.log"
  grep '"event":"result"' "$w/session-$tag.jsonl" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*/\1 \2/' >"$w/r-$tag"
  echo "predicted:"; cat "$w/p-$tag"; echo "remote:"; cat "$w/r-$tag"
  echo "$tag: send took ${wall} s wall at ${SPEED}x"
  check "$tag: send over 8 s RTT, 5 % loss ends with the predicted exit code ($prc)" "[ $src = $prc ]"
  check "$tag: send --predict predicted first, as simulate" "diff <(grep '^predict [0-9]' '$w/pred-$tag.txt') <(grep '^predict [0-9]' '$w/send-$tag.txt')"
  check "$tag: remote result codes equal the prediction" "[ -s '$w/p-$tag' ] && diff '$w/p-$tag' '$w/r-$tag'"
  check "$tag: the remote ran every primitive on the MuJoCo plant" "grep -q 'MuJoCo plant' '$w/remote-$tag.log' && grep -q '$nsteps primitives run, $nsteps results' '$w/remote-$tag.log'"
  local drops
  drops=$(sed -nE 's/.*"emu_dropped_up":([0-9]+),"emu_dropped_down":([0-9]+).*/\1 + \2/p' "$w/session-$tag.jsonl" | bc)
  echo "$tag: the link emulation dropped ${drops:-?} datagrams"
  check "$tag: the link emulation dropped datagrams" "[ ${drops:-0} -gt 0 ]"
}
run_sequence tools/umi/examples/door.toml tasks/paper/door_open_auto.toml 2
run_sequence tools/umi/examples/card.toml tasks/paper/card_slide.toml 3

# 3. link loss in the middle of the opening. The start reaches the remote about 12 s into the
# session (authority 8 s round trip, then 4 s); the opening's trajectory takes 10 s. The station
# gives up (exit 4) 14 s into its session, taking its link emulator's frames in flight with it:
# its last frames reach the remote at about 14 s, and 4 s of silence is link loss
# (--link-timeout 4; the station's heartbeat is 1 s): about 6 s into the opening, between 4 and
# 6 s even if the remote runs slower than the station's clock.
port=$((port + 1))
$sim $scene --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED --link-timeout 4 >"$w/remote2.log" 2>&1 &
rpid=$!
waitfor "$w/remote2.log" listening
timeout 60 $umi send $seq --remote 127.0.0.1:$port --key "$w/k" --delay 4 --time-scale $SPEED \
  --timeout 14 --quiet; lrc=$?
waitfor "$w/remote2.log" "result #2"
# 20 s of simulated time holding after it.
sleep $(echo "20 / $SPEED" | bc -l)
kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
cat "$w/remote2.log"
check "station gave up mid-task (timeout exit 4)" "[ $lrc = 4 ]"
check "remote ended the running opening with link_loss" "grep -qE 'result #2: link_loss after [0-9.]+ s' '$w/remote2.log'"
check "the queued close was flushed, never run; one link-loss stop" "grep -q '1 primitives run, 1 results, 1 flushed, 1 link-loss stops' '$w/remote2.log'"
check "the remote holds after the link loss" "grep -q 'remote holding' '$w/remote2.log'"
at_loss=$(sed -nE 's/.*result #2: link_loss after ([0-9.]+) s.*env (-?[0-9.]+) deg/\2/p' "$w/remote2.log")
t_loss=$(sed -nE 's/.*result #2: link_loss after ([0-9.]+) s.*/\1/p' "$w/remote2.log")
at_end=$(sed -nE 's/.*stopped at .* env (-?[0-9.]+) deg.*/\1/p' "$w/remote2.log")
echo "link loss at ${t_loss:-?} s into the opening, door ${at_loss:-?} deg; ${at_end:-?} deg at the end"
check "stopped mid-task: door partly open (5..28 deg)" "[ -n '$at_loss' ] && echo '$at_loss > 5 && $at_loss < 28' | bc | grep -qx 1"
check "the door stays where it stopped (within 1 deg)" "[ -n '$at_end' ] && echo 'd = $at_end - $at_loss; d < 1 && d > -1' | bc | grep -qx 1"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
