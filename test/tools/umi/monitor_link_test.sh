#!/usr/bin/env bash
# gcmsc-umi monitor over an emulated ground link, and its session log, on real UDP loopback:
#  1. a handover between a send station and a monitor station, both through the link emulator
#     at the paper's 8 s round trip (--delay 4, jitter, 5 % loss, both directions) to
#     `gcmsc-sim SCENE.toml --remote --key1 --key2` (the MuJoCo door): monitor B (station 2)
#     watches; `send --handover 2` (A, station 1) takes authority, opens the door and hands the
#     authority over to B; B's request while A held it was refused (authority_held) and A was
#     told; B then closes the door, asks for status and releases;
#  2. B's JSON session log: every line is a JSON record, `gcmsc-umi replay --verify` replays it
#     (exit 0, its logged start decodes and validates), it has every command B sent (status
#     request x2, authority request, start, authority release), a reply to each, the results of
#     A's and B's primitives, the authority notices and the status telemetry, and the reply to
#     B's request came at least the emulated round trip after it was sent;
#  3. the log is complete when the session ends otherwise: SIGINT (monitor and send: exit 130,
#     end record) and end of input after the remote disappeared (link lost, exit 4, end record).
# Both stations and the remote run K = $SPEED times faster than the wall clock. About 15 s of
# wall time.
set -u
WAITFOR_S=30
. "$(dirname "$0")/../../lib/uplink.sh"
kin=$O/host/bin/gcmsc-uplink-remote
w=$(mktemp -d)
rpid=""; apid=""; bpid=""; cpid=""; dpid=""; kpid=""
cleanup() {
  exec 4>&- 5>&- 6>&- 2>/dev/null
  for p in $apid $bpid $cpid $dpid $rpid $kpid; do kill "$p" 2>/dev/null; done
  rm -rf "$w"
}
trap cleanup EXIT
$umi keygen "$w/k1" >/dev/null
$umi keygen "$w/k2" >/dev/null
for s in open:door_open_auto close:door_close; do
  cat >"$w/${s%%:*}.toml" <<T
[sequence]
name = "${s%%:*}"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "${s#*:}.toml"
name = "${s%%:*}"
T
done
link="--delay 4 --jitter 0.2 --loss 0.05 --time-scale $SPEED"

$umi monitor --key "$w/k1" --loss 2 >/dev/null 2>"$w/e"; rc=$?
check "monitor refuses a bad link emulation parameter" "[ $rc = 2 ] && grep -q 'link emulation: loss' '$w/e'"
$umi monitor --key "$w/k1" --delay x >/dev/null 2>"$w/e"; rc=$?
check "monitor --delay takes a number" "[ $rc = 2 ] && grep -q 'not a number' '$w/e'"
$umi send "$w/open.toml" --key "$w/k1" --station 1 --handover 1 >/dev/null 2>"$w/e"; rc=$?
check "send --handover to itself refused" "[ $rc = 2 ] && grep -q 'handover names the other station' '$w/e'"

# 1. handover between a send station and a monitor station over the 8 s round-trip link
port=$((26000 + $$ % 20000))
$sim tasks/paper/door_open_auto.toml --remote --listen 127.0.0.1:$port --key1 "$w/k1" \
  --key2 "$w/k2" --speed $SPEED >"$w/remote.log" 2>&1 &
rpid=$!
waitfor "$w/remote.log" listening
mkfifo "$w/b.in"
timeout 90 $umi monitor --remote 127.0.0.1:$port --key "$w/k2" $link --seed 3 --log "$w/b.jsonl" \
  <"$w/b.in" >"$w/b.out" 2>&1 &
bpid=$!
exec 4>"$w/b.in"
waitfor "$w/b.out" "status idle .*authority=none"
check "B (monitor, station 2) sees the remote through the emulated link" \
  "grep -q 'as station 2 through link emulation delay 4 s jitter 0.2 s loss 0.05' '$w/b.out'"
timeout 90 $umi send "$w/open.toml" --remote 127.0.0.1:$port --key "$w/k1" --station 1 $link \
  --seed 5 --handover 2 --log "$w/a.jsonl" --quiet &
apid=$!
# B asks while A's opening runs (its status reports say so; the reliable notice of the grant
# may come later, after a retransmission over the lossy link).
waitfor "$w/b.out" "status running #2 authority=station 1"
echo request >&4
waitfor "$w/b.out" "authority request: authority_held"
check "B's request while A holds authority: authority_held" "grep -q 'reply #200002 authority request: authority_held' '$w/b.out'"
wait "$apid"; arc=$?; apid=""
check "A (send, station 1) opened the door and exited 0" "[ $arc = 0 ] && grep -qE '\"event\":\"result\".*\"command_id\":2,\"kind\":\"executed\",\"code\":\"end_conditions_met\"' '$w/a.jsonl'"
check "A was told B asked for authority" "grep -q '\"why\":\"requested\",\"by\":2' '$w/a.jsonl'"
check "A's handover to B accepted" "grep -q 'reply #3 handover to station 2: authority_released' '$w/a.jsonl'"
waitfor "$w/b.out" "authority: handed_over by station 1, holder now station 2"
check "B holds authority after A's handover" "grep -q 'authority: handed_over by station 1, holder now station 2' '$w/b.out'"
echo "send $w/close.toml" >&4
waitfor "$w/b.out" "result #200003 close/close: "
check "B's close ran on the remote (accepted result)" "grep -qE 'result #200003 close/close: end_conditions_met ' '$w/b.out'"
echo status >&4
echo release >&4
waitfor "$w/b.out" "authority release: "
check "B released authority" "grep -q 'reply #200005 authority release: authority_released' '$w/b.out'"
# The remote's authority notice follows its reply on the same lossy stream: quit once it is in
# (quitting on the reply alone lost the notice when the link dropped it once).
waitfor "$w/b.out" "authority: released by station 2"
echo quit >&4
wait "$bpid"; brc=$?; bpid=""
exec 4>&-
check "B quit cleanly (exit 0)" "[ $brc = 0 ]"
sleep 0.3
kill -TERM "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
check "the remote ran A's open and B's close, counted per station (A 3 commands, B 5)" \
  "grep -q 'station 1: 3 commands, .*; station 2: 5 commands, .* 2 primitives run, 2 results, 0 flushed' '$w/remote.log'"

# 2. B's session log
python3 - "$w/b.jsonl" >"$w/b.check" 2>&1 <<'PY'
import json, sys
recs = [json.loads(l) for l in open(sys.argv[1])]
ev = lambda e: [r for r in recs if r["event"] == e]
tx = {r["command_id"]: r for r in ev("tx")}
want = {200001: "status_request", 200002: "authority_request", 200003: "start",
        200004: "status_request", 200005: "authority_release"}
ok = True
def need(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
need(recs[0]["event"] == "session" and recs[0]["mode"] == "monitor" and recs[0]["delay"] == 4,
     "session record first: monitor, delay 4")
need({i: r["type"] for i, r in tx.items()} == want, "tx: every command B sent, once each")
need(len(tx[200003].get("payload_hex", "")) == 2 * 1909, "the start carries its encoded parameter set")
replies = {r["command_id"]: r["code"] for r in ev("reply")}
need(all(i in replies for i in want), "a reply to every command")
need(replies.get(200002) == "authority_held" and replies.get(200005) == "authority_released",
     "reply codes logged")
res = {r["command_id"]: r["kind"] for r in ev("result")}
need(res.get(2) == "executed" and res.get(200003) == "executed", "both results (A's #2, B's #200003)")
need({r["why"] for r in ev("authority")} >= {"granted", "handed_over", "released"},
     "authority notices: granted, handed_over, released")
st = ev("status")
need(len(st) >= 20 and any(s["state"] == "running" and s["command_id"] == 200003 for s in st)
     and all(len(s["contact_force"]) == 6 and len(s["q"]) == 6 for s in st),
     "status telemetry, running B's close included (%d reports)" % len(st))
rtt = min(r["t"] for r in ev("reply") if r["command_id"] == 200002) - tx[200002]["t"]
need(rtt >= 7.6, "the request's reply came after the emulated round trip (%.2f s >= 7.6 s)" % rtt)
need(recs[-1]["event"] == "end" and recs[-1]["exit"] == 0, "end record last, exit 0")
sys.exit(0 if ok else 1)
PY
prc=$?
cat "$w/b.check"
check "B's session log is JSON lines with every command and the telemetry" "[ $prc = 0 ]"
$umi replay "$w/b.jsonl" --verify >"$w/b.replay" 2>&1; rrc=$?
check "replay --verify replays B's log (exit 0, its start verified)" \
  "[ $rrc = 0 ] && [ \$(grep -c 'verified: command #200003' '$w/b.replay') = 1 ] && grep -q 'reply #200005 authority release: authority_released' '$w/b.replay' && grep -qE '^replay: [0-9]+ records:.* tx 5$' '$w/b.replay'"

# 3. complete logs on SIGINT and on end of input after link loss (kinematic remote, no delay
# needed: the point is how the session ends)
kport=$((port + 1))
$kin --listen 127.0.0.1:$kport --key1 "$w/k1" --key2 "$w/k2" >"$w/kin.log" 2>&1 &
kpid=$!
sleep 0.3
mkfifo "$w/c.in" "$w/d.in"
$umi monitor --remote 127.0.0.1:$kport --key "$w/k1" --station 1 --delay 0.2 --time-scale $SPEED \
  --log "$w/c.jsonl" <"$w/c.in" >"$w/c.out" 2>&1 &
cpid=$!
exec 5>"$w/c.in"
timeout 60 $umi monitor --remote 127.0.0.1:$kport --key "$w/k2" --delay 0.2 --time-scale $SPEED \
  --log "$w/d.jsonl" <"$w/d.in" >"$w/d.out" 2>&1 &
dpid=$!
exec 6>"$w/d.in"
waitfor "$w/c.out" "status idle"
waitfor "$w/d.out" "status idle"
kill -INT "$cpid"; wait "$cpid"; crc=$?; cpid=""
check "SIGINT: the monitor ends with 130 and an end record" \
  "[ $crc = 130 ] && tail -1 '$w/c.jsonl' | grep -q '\"event\":\"end\".*\"exit\":130,\"why\":\"interrupted by SIGINT'"
# send ends its log the same way (its request is never answered here: station 1's stream
# restarted against a running remote, "Known limit" in docs/uplink.md; it waits)
$umi send "$w/open.toml" --remote 127.0.0.1:$kport --key "$w/k1" --station 1 --delay 0.2 \
  --time-scale $SPEED --log "$w/e.jsonl" --quiet &
epid=$!
waitfor "$w/e.jsonl" '"event":"tx"'
kill -INT "$epid"; wait "$epid"; erc=$?
check "SIGINT: send ends with 130 and an end record" \
  "[ $erc = 130 ] && tail -1 '$w/e.jsonl' | grep -q '\"event\":\"end\".*\"exit\":130,\"why\":\"interrupted by SIGINT'"
kill -KILL "$kpid"; wait "$kpid" 2>/dev/null; kpid=""
waitfor "$w/d.out" "link lost"
echo status >&6
exec 6>&-
wait "$dpid"; drc=$?; dpid=""
check "link lost, then end of input: exit 4 and an end record naming the unacknowledged command" \
  "[ $drc = 4 ] && grep -q '\"event\":\"link\",\"alive\":false' '$w/d.jsonl' && tail -1 '$w/d.jsonl' | grep -q '\"exit\":4,\"why\":\"end of input with the link lost; 1 command(s) unacknowledged'"
$umi replay "$w/d.jsonl" >"$w/d.replay" 2>&1; rrc=$?
check "replay of the link-loss log: exit 4 as logged, no incompleteness note" \
  "[ $rrc = 4 ] && grep -q 'link lost' '$w/d.replay' && ! grep -q 'no end record' '$w/d.replay'"
head -n 3 "$w/d.jsonl" >"$w/cut.jsonl"
$umi replay "$w/cut.jsonl" --verify >"$w/cut.replay" 2>&1; rrc=$?
check "replay --verify flags a log without its end record" "[ $rrc = 2 ] && grep -q 'no end record' '$w/cut.replay'"

echo "--- station B"; cat "$w/b.out"
echo "--- remote"; cat "$w/remote.log"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
