#!/usr/bin/env bash
# Gripper steps of gcmsc-umi sequences (tools/umi/README.md, "Gripper steps"): bad steps are
# refused with the file, line and key before anything is sent; a close and an open are predicted
# on the MuJoCo plant (the CAN gripper of the grapple_lug scene) and then sent over UDP loopback
# with emulated delay and loss to `gcmsc-sim SCENE.toml --remote`, whose gripper results must come
# back over the link equal to the prediction, logged in the session log. A few seconds of wall
# time.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
rpid=""
cleanup() { [ -n "$rpid" ] && kill "$rpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
scene=tasks/paper/compliant_grasp.toml

# Bad gripper steps: the message names the file, the line and the key.
bad_step() {  # NAME BODY EXPECTED-REGEX
  printf '[sequence]\nname = "bad"\ntask_dir = "%s/tasks/paper"\n[[step]]\n%b\n' "$PWD" "$2" >"$w/bad.toml"
  $umi check "$w/bad.toml" >/dev/null 2>"$w/e"; local rc=$?
  check "$1" "[ $rc = 2 ] && grep -qE '$3' '$w/e'"
}
bad_step "unknown gripper operation refused" 'gripper = "squeeze"' 'bad.toml:5:.*gripper: must be "open", "close" or "move_to"'
bad_step "close without force_n refused" 'gripper = "close"' 'close needs force_n'
bad_step "move_to without width_mm refused" 'gripper = "move_to"' 'move_to needs width_mm'
bad_step "width outside the device's range refused, naming width_mm" 'gripper = "move_to"\nwidth_mm = 150' 'bad.toml:6:.*width_mm: width outside 0..100 mm'
bad_step "close at 0 N refused, naming force_n" 'gripper = "close"\nforce_n = 0' 'bad.toml:6:.*force_n: force limit'
bad_step "speed 0 refused, naming speed_mm_s" 'gripper = "open"\nspeed_mm_s = 0' 'bad.toml:6:.*speed_mm_s: speed outside'
bad_step "timeout above 600 s refused, naming timeout_ms" 'gripper = "open"\ntimeout_ms = 700000' 'bad.toml:6:.*timeout_ms: timeout outside'
bad_step "a primitive result name in a gripper step's accept refused" 'gripper = "open"\naccept = ["end_time"]' 'bad.toml:6:.*not a gripper result name'
bad_step "a task key in a gripper step refused" 'gripper = "open"\noverride = { monitor = { endTime = 1 } }' 'bad.toml:6:.*gripper step: unknown key .override.'
bad_step "gripper and task together refused" 'gripper = "open"\ntask = "oru_removal.toml"' 'exclusive'

grip=$(dirname "$0")/fixtures/grip.toml   # grasp (close, 20 N), release (open)
$umi check "$grip" >"$w/c" 2>&1; rc=$?
check "check shows the gripper steps in the paper's units" "[ $rc = 0 ] && grep -q 'grasp .*gripper close .*force=20.0 N .*timeout=10000 ms  accept=closed_on_object' '$w/c'"

$umi simulate "$grip" --scene $scene --out "$w/pred" --no-plot >"$w/p.txt" 2>&1; prc=$?
sed -nE 's/^predict ([0-9]+) ([^:]+): gripper ([a-z_]+) after .*/\2 \3/p' "$w/p.txt" >"$w/p"
check "prediction: the fingers close on the lug, then open fully" "[ $prc = 0 ] && printf 'grasp closed_on_object\nrelease reached_width\n' | diff - '$w/p' >/dev/null"

port=$((47400 + RANDOM % 500))
$umi keygen "$w/k" >/dev/null
$sim $scene --remote --listen 127.0.0.1:$port --key1 "$w/k" --speed $SPEED >"$w/remote.log" 2>&1 &
rpid=$!
waitfor "$w/remote.log" listening
timeout 120 $umi send "$grip" --remote 127.0.0.1:$port --key "$w/k" --delay 0.5 --loss 0.05 \
  --seed 3 --time-scale $SPEED --timeout 300 --log "$w/s.jsonl" >"$w/send.txt" 2>&1; src=$?
kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
sed -nE 's/.*gripper result #[0-9]+ ([^:]+): ([a-z_]+) after .*/\1 \2/p' "$w/send.txt" >"$w/r"
check "send: both gripper steps accepted (exit 0)" "[ $src = 0 ]"
check "the remote's gripper results came over the link and equal the prediction" "[ -s '$w/r' ] && diff '$w/p' '$w/r' >/dev/null"
check "the remote drove its CAN gripper (its own result lines)" "grep -c 'gripper result: ' '$w/remote.log' | grep -qx 2"
check "session log: the sent orders with payloads and the gripper results" \
  "grep -c '\"type\":\"gripper\".*payload_hex' '$w/s.jsonl' | grep -qx 2 && grep -q '\"event\":\"gripper_result\".*\"code\":\"closed_on_object\".*\"force_n\":20' '$w/s.jsonl'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
