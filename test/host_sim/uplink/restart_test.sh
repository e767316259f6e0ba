#!/usr/bin/env bash
# A restart of gcmsc-uplink-remote between capture and replay (docs/uplink.md, "Sessions"):
#  1. a station's whole session is recorded through a relay (an eavesdropper on the path);
#  2. the remote restarts (a new session epoch) and every recorded frame is replayed to it:
#     all rejected as stale_epoch, nothing runs, no authority taken;
#  3. the operator's next real session runs as predicted (not dropped as duplicates);
#  4. a remote restarted mid-primitive: gcmsc-umi send reports the step cut short and ends with
#     exit 6, re-sending nothing; with --resend-after-restart it re-sends from that step.
# Wall time: about 15 s.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
forge="python3 $(dirname "$0")/../../lib/uplink_forge.py"
w=$(mktemp -d)
rpid=""; cpid=""
cleanup() { for p in $rpid $cpid; do kill "$p" 2>/dev/null; done; [ -n "${KEEP:-}" ] && echo "kept $w" || rm -rf "$w"; }
trap cleanup EXIT
ex=tools/umi/examples
port=$((20000 + ($$ + 13) % 20000))
rport=$((port + 1))
startRemote() {
  $uplink_remote --listen 127.0.0.1:$rport --key1 "$w/k1" --rto 0.5 >"$1" 2>&1 &
  rpid=$!
  sleep 0.3
}
stopRemote() { kill "$rpid"; wait "$rpid" 2>/dev/null; rpid=""; }

$umi keygen "$w/k1" >/dev/null
$umi simulate $ex/quick.toml --plant kinematic >"$w/pred" 2>&1; prc=$?
grep '^predict [0-9]' "$w/pred" | sed -E 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*\((.*) cycles\)/\2 \3 \4/' >"$w/p"
results() { grep '"event":"result"' "$1" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*\(([0-9]+) cycles\).*/\1 \2 \3/'; }

# 1. the recorded session
startRemote "$w/r1.log"
$forge capture 127.0.0.1:$port 127.0.0.1:$rport "$w/captured" 8 &
cpid=$!
sleep 0.3
timeout 60 $umi send $ex/quick.toml --remote 127.0.0.1:$port --key "$w/k1" --quiet --log "$w/s1.jsonl"; s1=$?
kill "$cpid" 2>/dev/null; wait "$cpid" 2>/dev/null; cpid=""
stopRemote
results "$w/s1.jsonl" >"$w/r1"
check "the recorded session ran as predicted" "[ $s1 = $prc ] && [ -s '$w/p' ] && diff '$w/p' '$w/r1' >/dev/null"
n=$(wc -l <"$w/captured")
check "the eavesdropper recorded the session ($n datagrams)" "[ $n -ge 8 ]"

# 2. restart, then the replay
startRemote "$w/r2.log"
$forge replay 127.0.0.1:$rport "$w/captured" >/dev/null
sleep 0.5
# 3. the operator's next real session, against the same restarted remote
timeout 60 $umi send $ex/quick.toml --remote 127.0.0.1:$rport --key "$w/k1" --quiet --log "$w/s2.jsonl"; s2=$?
stopRemote
results "$w/s2.jsonl" >"$w/r2"
stale=$(grep -oE 'stale_epoch( [0-9]+)?' "$w/r2.log" | sed -E 's/stale_epoch ?//; s/^$/1/' | paste -sd+ | bc)
echo "restarted remote: ${stale:-0} datagrams rejected as stale_epoch of $n replayed"
check "every replayed datagram rejected as stale_epoch" "[ '${stale:-0}' -ge $n ]"
check "the replay ran nothing: only the operator's 2 primitives ran" "grep -q '2 primitives run' '$w/r2.log'"
check "the operator's next session ran as predicted" "[ $s2 = $prc ] && diff '$w/p' '$w/r2' >/dev/null"
check "its commands were not dropped as duplicates" "grep -q 'station 1: 4 commands' '$w/r2.log'"

# 4. a restart mid-primitive: a 3 s step
cat >"$w/long.toml" <<T
[sequence]
name = "long"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "compliant_grasp.toml"
accept = ["end_conditions_met", "end_time", "pos_threshold"]
override = { trajectory = { timeVelVal = 3.0 }, monitor = { endTime = 2.9 } }
[[step]]
task = "compliant_grasp.toml"
name = "second"
accept = ["end_conditions_met", "end_time", "pos_threshold"]
override = { trajectory = { timeVelVal = 0.5 }, monitor = { endTime = 0.4 } }
T
for mode in refuse resend; do
  startRemote "$w/r3-$mode.log"
  extra=""; [ $mode = resend ] && extra=--resend-after-restart
  timeout 60 $umi send "$w/long.toml" --remote 127.0.0.1:$rport --key "$w/k1" $extra \
    --log "$w/s3-$mode.jsonl" >"$w/o3-$mode" 2>&1 &
  spid=$!
  sleep 1.5
  stopRemote
  startRemote "$w/r4-$mode.log"
  wait "$spid"; rc=$?
  stopRemote
  if [ $mode = refuse ]; then
    check "restart mid-primitive: reported, the step cut short named, exit 6" \
      "[ $rc = 6 ] && grep -q 'remote restarted: step #2 .* was cut short' '$w/o3-refuse'"
    check "... nothing re-sent to the restarted remote" "grep -q '0 primitives run' '$w/r4-refuse.log'"
  else
    check "--resend-after-restart: re-sent from the step cut short, both steps end" \
      "[ $rc = 0 ] && grep -q '2 primitives run' '$w/r4-resend.log' && [ \$(grep -c '\"event\":\"result\"' '$w/s3-resend.jsonl') = 2 ]"
  fi
done
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
