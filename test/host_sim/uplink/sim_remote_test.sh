#!/usr/bin/env bash
# End to end on real UDP loopback against host_sim's MuJoCo plant:
#  1. gcmsc-umi simulate predicts a sequence on the MuJoCo plant through gcmsc-sim's runner:
#     the door (tools/umi/examples/door.toml: open the door 30 deg, close it) and the card
#     (examples/card.toml: slide, seat, unseat);
#  2. gcmsc-umi send --predict sends it over an 8 s round trip (4 s each way) with 5 % loss in
#     both directions (host_sim/linkemu inside gcmsc-umi) to `gcmsc-sim SCENE.toml --remote`;
#     the remote's result codes must equal the prediction's;
#  3. link loss in the middle of a task: the station disappears while the door opens; the remote
#     must end the primitive with link_loss, flush the queued close, hold, and keep the door
#     where it stopped;
#  4. the remote's own world (gcmsc-sim --remote --world, host_sim/sim/world.hpp), predicted
#     with the same world file (gcmsc-umi simulate --world): the ORU change-out
#     (examples/oru_changeout.toml: grasp, remove, move, insert, ungrasp over the grapple_lug and
#     oru scenes, the arm carried over at each scene change) and a shared-control task
#     (examples/card_teleop.toml: card_insertion by the scripted operator at the remote's hand
#     controller, then card_slide), both over the same 8 s round trip with 5 % loss; result codes
#     equal the prediction and the env values are the physical outcomes (ORU pulled 160 mm out and
#     seated again; the card pushed about 40 mm in by the remote's operator script).
# Both ends run K = $SPEED times faster than the wall clock (gcmsc-sim --speed, gcmsc-umi
# --time-scale): the remote's clock is the plant's simulated time, so what is compared does not
# depend on the machine's speed (a slow machine only makes the link look longer to the station).
# The door and card scenes each hold a whole sequence of paper tasks; the ORU change-out spans
# two scenes (grapple_lug, oru): the remote runs it from a world file. About 45 s of wall time.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
rpid=""
cleanup() { [ -n "$rpid" ] && kill "$rpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
seq=tools/umi/examples/door.toml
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
owld=tools/umi/examples/oru_changeout.world.toml
$umi simulate tools/umi/examples/door.toml --world $owld --out "$w/x" >/dev/null 2>"$w/e"; rc=$?
check "simulate --world refuses a sequence that does not fit the world" "[ $rc = 2 ] && grep -q 'does not fit' '$w/e'"
$umi check tools/umi/examples/oru_changeout.toml --world $owld >"$w/c" 2>&1; rc=$?
check "check --world: the change-out fits its world (two scenes over five parts)" "[ $rc = 0 ] && grep -q 'every step fits' '$w/c' && grep -c 'arm carried over' '$w/c' | grep -qx 2"
$sim $scene --remote --world $owld --key1 "$w/k" >/dev/null 2>"$w/e"; rc=$?
check "--world with a SCENE.toml as well refused" "[ $rc = 2 ] && grep -q 'no SCENE.toml as well' '$w/e'"
printf '[world]\nname = "bad"\ntask_dir = "%s/tasks/paper"\n[[part]]\nscene = "oru_removal.toml"\n[[part]]\nscene = "bolt_unscrew.toml"\nopertor = "x.toml"\n' "$PWD" >"$w/bad.world.toml"
$sim --remote --world "$w/bad.world.toml" --key1 "$w/k" >/dev/null 2>"$w/e"; rc=$?
check "a bad world file is refused naming its errors (unknown key; a bolt scene after another)" "[ $rc = 2 ] && grep -q \"unknown key 'opertor'\" '$w/e'"
sed -i '/opertor/d' "$w/bad.world.toml"
$sim --remote --world "$w/bad.world.toml" --key1 "$w/k" >/dev/null 2>"$w/e"; rc=$?
check "a world refuses the bolt scene after another (world-fixed force law)" "[ $rc = 2 ] && grep -q 'cannot follow another scene' '$w/e'"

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
# run_sequence SEQ SCENE|WORLD NSTEPS [NPRIM]: SCENE a task file (gcmsc-sim SCENE --remote), or
# a world file *.world.toml (gcmsc-sim --remote --world WORLD; the prediction with --world WORLD);
# NPRIM of the NSTEPS are primitives (default all; the others are gripper steps).
run_sequence() {
  local seq=$1 scene=$2 nsteps=$3 nprim=${4:-$3} tag rscene pworld
  tag=$(basename "$seq" .toml)
  rscene=$scene; pworld=""
  case $scene in *.world.toml) rscene="--world $scene"; pworld="--world $scene";; esac
  $umi simulate $seq $pworld --out "$w/pred-$tag" >"$w/pred-$tag.txt" 2>&1; prc=$?
  cat "$w/pred-$tag.txt"
  check "$tag prediction: $nsteps steps predicted" "grep -c '^predict [0-9]' '$w/pred-$tag.txt' | grep -qx $nsteps"
  check "$tag prediction: per-cycle csv and a PNG plot" "[ \$(wc -l <'$w/pred-$tag/predict.csv') -gt 500 ] && file '$w/pred-$tag/predict.png' | grep -q PNG"
  sed -nE 's/^predict ([0-9]+) ([^:]+): (gripper )?([a-z_]+) after .*/\2 \4/p' "$w/pred-$tag.txt" >"$w/p-$tag"
  port=$((port + 1))
  $sim $rscene --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED >"$w/remote-$tag.log" 2>&1 &
  rpid=$!
  waitfor "$w/remote-$tag.log" listening
  local start wall
  start=$(date +%s.%N)
  timeout 120 $umi send $seq --remote 127.0.0.1:$port --key "$w/k" --delay 4 --loss 0.05 --seed 11 \
    --time-scale $SPEED --timeout 600 --log "$w/session-$tag.jsonl" --quiet --predict $pworld \
    --out "$w/pred2-$tag" >"$w/send-$tag.txt"; src=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
  cat "$w/remote-$tag.log"
  grep -E '"event":"(gripper_)?result"' "$w/session-$tag.jsonl" | sed -E 's/.*"text":"(gripper )?result #[0-9]+ ([^:]+): ([a-z_]+) after .*/\2 \3/' >"$w/r-$tag"
  echo "predicted:"; cat "$w/p-$tag"; echo "remote:"; cat "$w/r-$tag"
  echo "$tag: send took ${wall} s wall at ${SPEED}x"
  check "$tag: send over 8 s RTT, 5 % loss ends with the predicted exit code ($prc)" "[ $src = $prc ]"
  check "$tag: send --predict predicted first, as simulate" "diff <(grep '^predict [0-9]' '$w/pred-$tag.txt') <(grep '^predict [0-9]' '$w/send-$tag.txt')"
  check "$tag: remote result codes equal the prediction" "[ -s '$w/p-$tag' ] && diff '$w/p-$tag' '$w/r-$tag'"
  check "$tag: the remote ran every primitive on the MuJoCo plant" "grep -q 'MuJoCo plant' '$w/remote-$tag.log' && grep -q '$nprim primitives run, $nprim results' '$w/remote-$tag.log'"
  local drops
  drops=$(sed -nE 's/.*"emu_dropped_up":([0-9]+),"emu_dropped_down":([0-9]+).*/\1 + \2/p' "$w/session-$tag.jsonl" | bc)
  echo "$tag: the link emulation dropped ${drops:-?} datagrams"
  check "$tag: the link emulation dropped datagrams" "[ ${drops:-0} -gt 0 ]"
}
run_sequence tools/umi/examples/door.toml tasks/paper/door_open_auto.toml 2
run_sequence tools/umi/examples/card.toml tasks/paper/card_slide.toml 3

# 4. The remote's own world. env of each result, in order, from the remote's log.
envs() { sed -nE 's/.*result #[0-9]+: [a-z_]+ after .*, env (-?[0-9.]+) mm.*/\1/p' "$1"; }
within() { echo "$1 >= $2 && $1 <= $3" | bc | grep -qx 1; }
run_sequence tools/umi/examples/oru_changeout.toml $owld 7 5
check "change-out: the grasp and the ungrasp came over the link as gripper results" \
  "grep -q '\"event\":\"gripper_result\".*grasp/close: closed_on_object' '$w/session-oru_changeout.jsonl' && grep -q '\"event\":\"gripper_result\".*ungrasp/open: reached_width' '$w/session-oru_changeout.jsonl'"
check "change-out: the remote's CAN gripper ran both (closed on the lug at 20 N, then fully open)" \
  "grep -q 'gripper result: closed_on_object after .*force 20.0 N' '$w/remote-oru_changeout.log' && grep -q 'gripper result: reached_width after .*width 100.0 mm' '$w/remote-oru_changeout.log'"
mapfile -t e < <(envs "$w/remote-oru_changeout.log")
echo "ORU change-out at the remote: env (mm) ${e[*]:-none}"
check "change-out: two scene changes at the remote (parts 2 and 5, the arm carried over)" "grep -q 'world part 2 remove: new scene .oru.' '$w/remote-oru_changeout.log' && grep -q 'world part 5 ungrasp: new scene .grapple_lug.' '$w/remote-oru_changeout.log'"
check "change-out: the grasp centred the lug (|error| < 0.5 mm)" "[ \${#e[@]} = 5 ] && within ${e[0]:-99} -0.5 0.5"
check "change-out: the ORU was pulled out 150..165 mm" "within ${e[1]:-0} 150 165"
check "change-out: the move brought it back to 50..70 mm" "within ${e[2]:-0} 50 70"
check "change-out: the insertion seated it (travel within 1 mm of 0)" "within ${e[3]:-99} -1 1"
check "change-out: the ungrasp ended centred (|error| < 1 mm)" "within ${e[4]:-99} -1 1"
cwld=tools/umi/examples/card_teleop.world.toml
run_sequence tools/umi/examples/card_teleop.toml $cwld 2
mapfile -t e < <(envs "$w/remote-card_teleop.log")
echo "card_teleop at the remote: card travel (mm) ${e[*]:-none}"
check "shared control: the remote's scripted operator pushed the card from 10 to 40..60 mm" "[ \${#e[@]} = 2 ] && within ${e[0]:-0} 40 60"
check "shared control: then the slide stopped at the pins (93..95 mm)" "within ${e[1]:-0} 93 95"
# Without the world's operator script (a SCENE.toml remote's hand controller rests) the card
# would stay where it started: the script is what moved it.
$umi simulate tools/umi/examples/card_teleop.toml --no-plot --out "$w/pred-noop" >"$w/pred-noop.txt" 2>&1
noop=$(sed -nE 's/^predict 1 .* env (-?[0-9.]+) mm/\1/p' "$w/pred-noop.txt")
check "shared control: without the script the insertion leaves the card at 10 mm (${noop:-?})" "within ${noop:-0} 9 11"

# 3. link loss in the middle of the opening. The start reaches the remote about 20 s into the
# session (the session's epoch 8 s round trip, authority 8 s, then 4 s); the opening's trajectory
# takes 10 s. The station gives up (exit 4) 22 s into its session, taking its link emulator's
# frames in flight with it: its last frames reach the remote at about 22 s, and 4 s of silence
# is link loss
# (--link-timeout 4; the station's heartbeat is 1 s): about 6 s into the opening, between 4 and
# 6 s even if the remote runs slower than the station's clock.
port=$((port + 1))
$sim $scene --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED --link-timeout 4 >"$w/remote2.log" 2>&1 &
rpid=$!
waitfor "$w/remote2.log" listening
timeout 60 $umi send $seq --remote 127.0.0.1:$port --key "$w/k" --delay 4 --time-scale $SPEED \
  --timeout 22 --quiet; lrc=$?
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
