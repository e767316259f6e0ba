#!/usr/bin/env bash
# Dual local sites end to end (issue 7, item 3) on real UDP loopback: two operator consoles
# (gcmsc-umi monitor, one process = one station session) on one remote, `gcmsc-sim SCENE.toml
# --remote --key1 --key2` (core's RemoteSite on the MuJoCo door plant):
#  1. station B (2) monitors: it sees the remote's telemetry without holding authority;
#  2. station A (1) requests authority and sends the door sequence (open, close); B sees the
#     running telemetry and both results;
#  3. B's command while A holds authority is refused with its own code (no_authority) and
#     nothing of it executes;
#  4. A releases, B requests and is granted, B's one-step sequence (open) executes;
#  5. A's command is now refused (no_authority); the remote ran exactly 3 primitives;
#  6. A's release while B holds authority is refused (not_holder); B hands it over to A.
# Both ends run K = $SPEED times faster than the wall clock. About 10 s of wall time.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
rpid=""; apid=""; bpid=""
cleanup() {
  exec 3>&- 4>&- 2>/dev/null
  for p in $apid $bpid $rpid; do kill "$p" 2>/dev/null; done
  rm -rf "$w"
}
trap cleanup EXIT
scene=tasks/paper/door_open_auto.toml
$umi keygen "$w/k1" >/dev/null
$umi keygen "$w/k2" >/dev/null
cat >"$w/open.toml" <<T
[sequence]
name = "open"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "door_open_auto.toml"
name = "open"
T

$umi monitor --remote 127.0.0.1:9 >/dev/null 2>"$w/e"; rc=$?
check "monitor without --key refused" "[ $rc = 2 ] && grep -q 'needs --key' '$w/e'"
$umi monitor --key "$w/k1" --station 3 >/dev/null 2>"$w/e"; rc=$?
check "monitor --station 3 refused" "[ $rc = 2 ] && grep -q 'station is 1 or 2' '$w/e'"

port=$((23000 + $$ % 20000))
$sim $scene --remote --listen 127.0.0.1:$port --key1 "$w/k1" --key2 "$w/k2" --speed $SPEED \
  >"$w/remote.log" 2>&1 &
rpid=$!
waitfor "$w/remote.log" listening
mkfifo "$w/a.in" "$w/b.in"
timeout 60 $umi monitor --remote 127.0.0.1:$port --key "$w/k1" --station 1 --time-scale $SPEED \
  <"$w/a.in" >"$w/a.out" 2>&1 &
apid=$!
exec 3>"$w/a.in"
timeout 60 $umi monitor --remote 127.0.0.1:$port --key "$w/k2" --time-scale $SPEED \
  <"$w/b.in" >"$w/b.out" 2>&1 &
bpid=$!
exec 4>"$w/b.in"

# 1. B monitors
waitfor "$w/b.out" "status idle .*authority=none"
check "B (station 2) sees the remote's telemetry without authority" "grep -qE 'status idle #0 authority=none' '$w/b.out'"

# 2. A takes authority and sends the door sequence
echo request >&3
waitfor "$w/a.out" "authority request: authority_granted"
check "A (station 1) is granted authority" "grep -q 'reply #100002 authority request: authority_granted' '$w/a.out'"
waitfor "$w/b.out" "authority: granted by station 1"
check "B is told A holds authority" "grep -q 'authority: granted by station 1, holder now station 1' '$w/b.out'"
echo "send tools/umi/examples/door.toml" >&3
waitfor "$w/b.out" "status running #100003 authority=station 1"

# 3. B's command while A holds authority: refused with no_authority
echo "send $w/open.toml" >&4
waitfor "$w/b.out" "reply #200002 open/open: no_authority"
check "B's start refused with no_authority (its own code), told who holds it" \
  "grep -q 'reply #200002 open/open: no_authority -- REFUSED: station 2 does not hold control authority (holder station 1)' '$w/b.out'"
waitfor "$w/a.out" "result #100004 door/close: "
check "A's door sequence ran: open then close, each accepted" \
  "grep -qE 'result #100003 door/open: (end_conditions_met|end_time) ' '$w/a.out' && grep -qE 'result #100004 door/close: (end_conditions_met|end_time) ' '$w/a.out'"
waitfor "$w/b.out" "result #100004 \(the other station's command\)"
check "B saw A's running telemetry (trDel, force) and both results" \
  "grep -qE 'status running #100003 authority=station 1 seg=[a-z_]+ t=[0-9.]+ s \|trDel p\|=[0-9.]+ mm \|F\|=[0-9.]+ N' '$w/b.out' && [ \$(grep -c \"result #10000[34] (the other station's command)\" '$w/b.out') = 2 ]"
check "nothing of B's refused command executed (no result for it)" "! grep -q 'result #200002 open/open' '$w/b.out'"

# 4. handover: A releases, B requests and sends
echo release >&3
waitfor "$w/a.out" "authority release: authority_released"
check "A released authority" "grep -q 'reply #100005 authority release: authority_released' '$w/a.out'"
echo request >&4
waitfor "$w/b.out" "authority request: authority_granted"
check "B requests and is granted authority" "grep -q 'reply #200003 authority request: authority_granted' '$w/b.out'"
waitfor "$w/a.out" "authority: granted by station 2"
check "A is told B holds authority now" "grep -q 'authority: granted by station 2, holder now station 2' '$w/a.out'"
echo "send $w/open.toml" >&4
waitfor "$w/b.out" "result #200004 open/open: "
check "B's command executes (open accepted)" "grep -qE 'reply #200004 open/open: accepted' '$w/b.out' && grep -qE 'result #200004 open/open: (end_conditions_met|end_time) ' '$w/b.out'"

# 5. A's command now refused
echo "send $w/open.toml" >&3
waitfor "$w/a.out" "reply #100006 open/open: no_authority"
check "A's subsequent command refused with no_authority" \
  "grep -q 'reply #100006 open/open: no_authority -- REFUSED: station 1 does not hold control authority (holder station 2)' '$w/a.out'"

# 6. A release from the non-holder is refused (not_holder); B hands authority over to A.
echo release >&3
waitfor "$w/a.out" "reply #100007 authority release: "
check "A's release while B holds it: not_holder" "grep -q 'reply #100007 authority release: not_holder' '$w/a.out'"
echo "release 1" >&4
waitfor "$w/a.out" "authority: handed_over by station 2"
check "B hands authority over to A; both are told" \
  "grep -q 'reply #200005 handover to station 1: authority_released' '$w/b.out' && grep -q 'authority: handed_over by station 2, holder now station 1' '$w/a.out' && grep -q 'authority: handed_over by station 2, holder now station 1' '$w/b.out'"

echo quit >&3
echo quit >&4
wait "$apid"; arc=$?; apid=""
wait "$bpid"; brc=$?; bpid=""
sleep 0.5
kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
echo "--- station A"; cat "$w/a.out"
echo "--- station B"; cat "$w/b.out"
echo "--- remote"; cat "$w/remote.log"
check "both consoles quit cleanly (exit 0)" "[ $arc = 0 ] && [ $brc = 0 ]"
check "the remote ran exactly 3 primitives (A's open, close; B's open), none flushed" \
  "grep -q '3 primitives run, 3 results, 0 flushed' '$w/remote.log'"
check "the remote counted each station's commands apart (A: status, request, start, queue, release, start, release; B: status, start, request, start, handover)" \
  "grep -q 'station 1: 7 commands, .*; station 2: 5 commands, ' '$w/remote.log'"
check "B's refused command never ran on the remote" "! grep -q 'command 200002' '$w/remote.log'"
check "the remote ran B's command with B holding authority" "grep -q 'remote running (command 200004, authority 2' '$w/remote.log'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
