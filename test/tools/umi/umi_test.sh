#!/usr/bin/env bash
# gcmsc-umi end to end on real UDP loopback: keygen, sequence checks (macros, overrides, and
# that bad files are refused with the file, line and key), a kinematic prediction, a send to
# gcmsc-uplink-remote through emulated delay and loss whose results must equal the prediction,
# and the session log's replay. Wall time: a few seconds.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
remote=$uplink_remote
w=$(mktemp -d)
rpid=""
cleanup() { [ -n "$rpid" ] && kill "$rpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
ex=tools/umi/examples

# keys
$umi keygen "$w/k1" >/dev/null; check "keygen writes a key" "grep -qE '^[0-9a-f]{64}$' '$w/k1'"
$umi keygen "$w/k1" 2>"$w/e"; rc=$?
check "keygen refuses to overwrite" "[ $rc = 2 ] && grep -q exists '$w/e'"

# sequence files
$umi check $ex/oru_changeout.toml >"$w/c" 2>&1; rc=$?
check "check: paper ORU change-out sequence" "[ $rc = 0 ] && grep -c 'tasks/paper' '$w/c' | grep -qx 5"
check "check: macro labels and overrides shown" "grep -q 'move/move' '$w/c' && grep -q 'override trajectory.timeVelVal = 4' '$w/c'"
cat >"$w/bad1.toml" <<'T'
[sequence]
name = "bad"
task_dir = "TASKS"
[[step]]
use = "nosuch"
T
sed -i "s|TASKS|$PWD/tasks/paper|" "$w/bad1.toml"
$umi check "$w/bad1.toml" 2>"$w/e"; rc=$?
check "unknown macro refused with file:line" "[ $rc = 2 ] && grep -q 'bad1.toml:5:.*unknown macro' '$w/e'"
cat >"$w/bad2.toml" <<T
[sequence]
name = "bad"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "oru_removal.toml"
override = { monitor = { posThreshold = -5.0 } }
T
$umi check "$w/bad2.toml" 2>"$w/e"; rc=$?
check "bad override refused, naming the key" "[ $rc = 2 ] && grep -q 'posThreshold' '$w/e' && grep -q 'after its overrides' '$w/e'"
# a step's name labels its results: empty or not a string is refused where it is written
cat >"$w/noname.toml" <<T
[sequence]
name = "bad"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "oru_removal.toml"
name = ""
[[step]]
gripper = "open"
name = 7
T
$umi check "$w/noname.toml" 2>"$w/e"; rc=$?
check "an empty or non-string step name refused with file:line:column" \
  "[ $rc = 2 ] && grep -q 'noname.toml:6:8: name: must be a string that is not empty' '$w/e' && grep -q 'noname.toml:9:8: name: must be' '$w/e'"
cat >"$w/bad3.toml" <<T
[sequence]
name = "bad"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "oru_removal.toml"
accept = ["finished"]
T
$umi check "$w/bad3.toml" 2>"$w/e"; rc=$?
check "unknown result name refused" "[ $rc = 2 ] && grep -q 'bad3.toml:6:.*not a result code name' '$w/e'"
cat >"$w/field.toml" <<T
[sequence]
name = "field"
task_dir = "$PWD/tasks/field"
[[step]]
task = "card_teleop_field.toml"
T
$umi check "$w/field.toml" 2>"$w/e"; rc=$?
check "a step with the virtual force field is refused (not on the uplink)" "[ $rc = 2 ] && grep -q 'field.toml:4:.*not carried by the uplink' '$w/e'"

# simulate before send (kinematic plant), then send over loopback with delay and loss
$umi simulate $ex/quick.toml --plant kinematic >"$w/pred" 2>&1; prc=$?
check "kinematic prediction runs" "grep -c '^predict [0-9]' '$w/pred' | grep -qx 2"
port=$((20000 + $$ % 20000))
$remote --listen 127.0.0.1:$port --key1 "$w/k1" --rto 0.5 --delay 0.05 --loss 0.05 --seed 4 >"$w/remote.log" 2>&1 &
rpid=$!
sleep 0.3
timeout 60 $umi send $ex/quick.toml --remote 127.0.0.1:$port --key "$w/k1" --delay 0.05 --jitter 0.01 \
  --loss 0.05 --seed 9 --log "$w/session.jsonl" --quiet; src=$?
check "send completes with the predicted exit code ($prc)" "[ $src = $prc ]"
grep '^predict [0-9]' "$w/pred" | sed -E 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*\((.*) cycles\)/\2 \3 \4/' >"$w/p"
grep '"event":"result"' "$w/session.jsonl" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*\(([0-9]+) cycles\).*/\1 \2 \3/' >"$w/r"
check "remote results and cycle counts equal the prediction" "[ -s '$w/p' ] && diff '$w/p' '$w/r' >/dev/null"
check "session log has commands with payloads and telemetry" "grep -q payload_hex '$w/session.jsonl' && grep -q '\"event\":\"status\"' '$w/session.jsonl'"
$umi replay "$w/session.jsonl" --verify >"$w/replay" 2>&1; rrc=$?
check "replay prints the session and verifies its commands" "[ $rrc = $src ] && grep -c 'verified: command' '$w/replay' | grep -qx 2"

# re-send the saved session's commands (decoded from the log) to a fresh remote: same results
$remote --listen 127.0.0.1:$((port + 1)) --key1 "$w/k1" --rto 0.5 >"$w/remote2.log" 2>&1 &
r2pid=$!
sleep 0.3
timeout 60 $umi resend "$w/session.jsonl" --remote 127.0.0.1:$((port + 1)) --key "$w/k1" \
  --delay 0.05 --loss 0.05 --seed 3 --log "$w/session2.jsonl" --quiet; rsrc=$?
kill "$r2pid"; wait "$r2pid" 2>/dev/null
grep '"event":"result"' "$w/session2.jsonl" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*\(([0-9]+) cycles\).*/\1 \2 \3/' >"$w/r2"
check "resend of the session log: same exit code, results and cycle counts" "[ $rsrc = $src ] && [ -s '$w/r2' ] && diff '$w/r' '$w/r2' >/dev/null"
check "resend sent the logged payloads unchanged" "diff <(grep -o 'payload_hex\":\"[0-9a-f]*' '$w/session.jsonl' | sed 's/^payload_hex...//') <(grep -o 'payload_hex\":\"[0-9a-f]*' '$w/session2.jsonl' | sed 's/^payload_hex...//') >/dev/null"
# resend re-sends only what the remote accepted (an operator re-running a saved session re-runs
# what ran or was planned to run, not what the remote refused); --all re-sends every logged one.
# The session log, edited as if the remote had refused the queued step (holding) ...
sed -E 's/("event":"reply","command_id":3,"command":"queue","code":)"accepted"/\1"holding"/' \
  "$w/session.jsonl" >"$w/refused.jsonl"
# ... and as if the start's reply had never come (the session ended first).
grep -v '"event":"reply","command_id":2,' "$w/session.jsonl" >"$w/noreply.jsonl"
timeout 30 $umi resend "$w/refused.jsonl" --remote 127.0.0.1:1 --key "$w/k1" --timeout 0.3 \
  --quiet >"$w/rs1" 2>&1; rc=$?
check "resend leaves out a refused command, saying so" \
  "[ $rc = 4 ] && grep -qE 'resend: not re-sent: .*refused.jsonl:[0-9]+: queue #3 short_pull/oru_removal: refused \\(holding\\)' '$w/rs1' && grep -q ': 1 steps$' '$w/rs1'"
timeout 30 $umi resend "$w/noreply.jsonl" --remote 127.0.0.1:1 --key "$w/k1" --timeout 0.3 \
  --quiet >"$w/rs2" 2>&1; rc=$?
check "resend leaves out a command with no logged reply" \
  "[ $rc = 4 ] && grep -qE 'not re-sent: .*: start #2 grasp/compliant_grasp: no reply logged' '$w/rs2' && grep -q ': 1 steps$' '$w/rs2'"
timeout 30 $umi resend "$w/refused.jsonl" --all --remote 127.0.0.1:1 --key "$w/k1" --timeout 0.3 \
  --quiet >"$w/rs3" 2>&1; rc=$?
check "resend --all re-sends the refused one too" \
  "[ $rc = 4 ] && ! grep -q 'not re-sent' '$w/rs3' && grep -q ': 2 steps$' '$w/rs3'"
sed -E 's/("event":"reply","command_id":2,"command":"start","code":)"accepted"/\1"no_authority"/' \
  "$w/refused.jsonl" >"$w/allrefused.jsonl"
$umi resend "$w/allrefused.jsonl" --remote 127.0.0.1:1 --key "$w/k1" >"$w/rs4" 2>&1; rc=$?
check "resend with nothing accepted: exit 2, nothing sent" \
  "[ $rc = 2 ] && grep -q 'no logged start or queue command the remote accepted (2 refused or unanswered; --all re-sends them too); nothing sent' '$w/rs4'"
# the refused-queue log re-sent to a fresh remote: only the grasp runs
$remote --listen 127.0.0.1:$((port + 2)) --key1 "$w/k1" --rto 0.5 >"$w/remote3.log" 2>&1 &
r3pid=$!
sleep 0.3
timeout 60 $umi resend "$w/refused.jsonl" --remote 127.0.0.1:$((port + 2)) --key "$w/k1" \
  --log "$w/session3.jsonl" --quiet >/dev/null 2>&1; rsrc=$?
kill "$r3pid"; wait "$r3pid" 2>/dev/null
check "resend of the edited log runs the accepted step only" \
  "[ $rsrc = 0 ] && [ \$(grep -c '\"event\":\"tx\",\"type\":\"\(start\|queue\)\"' '$w/session3.jsonl') = 1 ] && grep -q '1 primitives run' '$w/remote3.log'"
# the queued command's accept mask (payload bytes 4..7) set to 0: a step that accepts nothing
sed -E 's/("type":"queue","command_id":3,.*"payload_hex":"03000000)[0-9a-f]{8}/\100000000/' \
  "$w/session.jsonl" >"$w/nomask.jsonl"
$umi resend "$w/nomask.jsonl" --remote 127.0.0.1:1 --key "$w/k1" >"$w/rs5" 2>&1; rc=$?
check "resend refuses a logged command that accepts no result, naming its line" \
  "! cmp -s '$w/session.jsonl' '$w/nomask.jsonl' && [ $rc = 2 ] && grep -qE 'nomask.jsonl:[0-9]+: logged command accepts no result' '$w/rs5'"
printf '{"t":0,"event":"tx","type":"start","payload_hex":"00ff","text":"x"}\n' >"$w/badlog.jsonl"
$umi resend "$w/badlog.jsonl" --remote 127.0.0.1:1 --key "$w/k1" 2>"$w/e"; brc=$?
check "resend refuses a log whose command does not decode" "[ $brc = 2 ] && grep -q 'badlog.jsonl:1: logged command does not decode' '$w/e'"

# a forged key: the remote rejects and counts, nothing runs, the station gives up
$umi keygen "$w/k2" >/dev/null
timeout 30 $umi send $ex/quick.toml --remote 127.0.0.1:$port --key "$w/k2" --timeout 1.5 --quiet; frc=$?
check "wrong key: nothing accepted (timeout exit 4)" "[ $frc = 4 ]"
kill "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
check "remote counted the forged frames" "grep -q 'rejected datagram .*bad_mac' '$w/remote.log'"
check "remote ran exactly the 2 steps" "grep -q '2 primitives run' '$w/remote.log'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
