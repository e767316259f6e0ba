#!/usr/bin/env bash
# gcmsc-umi on link loss (a link loss in the middle of a task ends it safely with its result
# code; docs/uplink.md "Link loss"), on real UDP loopback to `gcmsc-sim SCENE.toml --remote`
# (the MuJoCo door) over the emulated 8 s round trip (--delay 4, jitter, 5 % loss):
#  A. the link comes back: send's emulated link (no random loss here) has an outage
#     (--outage 18:34, station s: one round trip after the session began, since a session opens with the remote's epoch) in the middle of the opening; the remote (--link-timeout 4)
#     ends it with link_loss, flushes the queued close and holds (a remote lagging the station's
#     clock on a loaded machine may end the close instead); the station reports "link lost",
#     keeps its stream alive, and when the link returns receives the link_loss result (and the
#     flushed close) and exits 1 (a step ended with a result it does not accept), log complete;
#  B. the link does not come back: the remote is killed mid-opening; send reports the loss and
#     exits 4 after the default reconnect wait (link timeout + retransmission timeout + a round
#     trip = 44.3 s here), its log ended;
#  C. a restarted remote (docs/uplink.md, Sessions: a new epoch), killed and started again on
#     the same port at once: the station sees the restart, names the step cut short and ends
#     with exit 6, re-sending nothing; C2. the same restarted after the station declared the
#     loss;
#  D. monitor through an outage: reports the loss, keeps monitoring, the stream resumes, quit
#     ends it with 0;
#  E. monitor --reconnect-wait 10 with the remote gone: exit 4 with an end record.
# Each log is replayed with `gcmsc-umi replay --verify`. No run may get near send's 900 s
# default --timeout: that is asserted on the logged station time (not on wall time), and each
# run is capped at 60 s of wall time (= 600 station s) so that a hang fails fast. Stations and
# remotes run K = $SPEED times faster than the wall clock; about 25 s of wall time.
set -u
WAITFOR_S=30
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
pids=""
cleanup() {
  exec 4>&- 5>&- 2>/dev/null
  for p in $pids; do kill "$p" 2>/dev/null; done
  [ -n "${KEEP:-}" ] && echo "kept $w" || rm -rf "$w"
}
trap cleanup EXIT
$umi keygen "$w/k1" >/dev/null
$umi keygen "$w/k2" >/dev/null
cat >"$w/door.toml" <<T
[sequence]
name = "door"
task_dir = "$PWD/tasks/paper"
[[step]]
task = "door_open_auto.toml"
name = "open"
[[step]]
task = "door_close.toml"
name = "close"
T
link="--delay 4 --jitter 0.2 --loss 0.05 --time-scale $SPEED"
remote() {  # PORT LOG [extra options]: a door remote on PORT; its pid in $rp
  local port=$1 log=$2
  shift 2
  $sim tasks/paper/door_open_auto.toml --remote --listen 127.0.0.1:$port --key1 "$w/k1" \
    --key2 "$w/k2" --speed $SPEED "$@" >"$log" 2>&1 &
  rp=$!
  pids="$pids $rp"
}
# python3 LOG: the checks of a session log common to every case (JSON lines, session record
# first, end record last with the exit code, the end's station time under half of 900 s).
logcheck() {
  python3 - "$@" <<'PY'
import json, sys
path, want_exit = sys.argv[1], int(sys.argv[2])
recs = [json.loads(l) for l in open(path)]
ok = recs[0]["event"] == "session" and recs[-1]["event"] == "end" \
    and recs[-1]["exit"] == want_exit and recs[-1]["t"] < 450
print("%s: %d records, end at %.1f s station time, exit %s" % (path.split("/")[-1], len(recs),
      recs[-1]["t"], recs[-1].get("exit")))
sys.exit(0 if ok else 1)
PY
}
# t of the first record of LOG whose line matches REGEX
tof() { grep -m1 -E "$2" "$1" | python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["t"])'; }

$umi send "$w/door.toml" --key "$w/k1" --outage 14 >/dev/null 2>"$w/e"; rc=$?
check "--outage takes START:LENGTH" "[ $rc = 2 ] && grep -q 'outage is START:LENGTH' '$w/e'"
$umi monitor --key "$w/k1" --reconnect-wait -1 >/dev/null 2>"$w/e"; rc=$?
check "--reconnect-wait takes seconds >= 0" "[ $rc = 2 ] && grep -q 'reconnect-wait is a number' '$w/e'"

base=$((27000 + $$ % 20000))
pa=$base; pb=$((base + 1)); pd=$((base + 2)); pe=$((base + 3)); pc2=$((base + 4))
# Phase 1: A, B, D and E side by side, each on its own remote.
remote $pa "$w/ra.log" --link-timeout 4; ra=$rp
remote $pb "$w/rb.log"; rb=$rp
remote $pd "$w/rd.log"; rd=$rp
remote $pe "$w/re.log"; re=$rp
for f in ra rb rd re; do waitfor "$w/$f.log" listening; done
# A has no random loss so that its outage (from 10 s) surely falls inside the opening: the
# grant arrives at about 8 s and the start and queue go out at once (before the outage), the
# opening runs from about 12 s for 14 s and the remote hears nothing sent after 10 s (its
# link_loss about 18 s, 8 s before the opening would end); loss is the other tests' business.
timeout 60 $umi send "$w/door.toml" --remote 127.0.0.1:$pa --key "$w/k1" --delay 4 --jitter 0.2 \
  --time-scale $SPEED --outage 18:34 --log "$w/a.jsonl" --quiet >"$w/a.out" 2>&1 &
apid=$!; pids="$pids $apid"
timeout 60 $umi send "$w/door.toml" --remote 127.0.0.1:$pb --key "$w/k1" $link --seed 6 \
  --log "$w/b.jsonl" --quiet >"$w/b.out" 2>&1 &
bpid=$!; pids="$pids $bpid"
mkfifo "$w/d.in" "$w/e.in"
timeout 60 $umi monitor --remote 127.0.0.1:$pd --key "$w/k2" $link --seed 8 --outage 10:40 \
  --log "$w/d.jsonl" <"$w/d.in" >"$w/d.out" 2>&1 &
dpid=$!; pids="$pids $dpid"
exec 4>"$w/d.in"
timeout 60 $umi monitor --remote 127.0.0.1:$pe --key "$w/k1" --station 1 --time-scale $SPEED \
  --reconnect-wait 10 --log "$w/e.jsonl" <"$w/e.in" >"$w/e.out" 2>&1 &
epid=$!; pids="$pids $epid"
exec 5>"$w/e.in"
waitfor "$w/rb.log" "remote running \(command 2"
sleep 0.3
kill -KILL "$rb"; wait "$rb" 2>/dev/null
waitfor "$w/e.out" "status idle"
kill -KILL "$re"; wait "$re" 2>/dev/null

wait "$apid"; arc=$?
check "A: exit 1 (a step ended with link_loss, not accepted)" "[ $arc = 1 ]"
check "A: link lost reported, then back, then the stream resumed" \
  "grep -q '\"event\":\"link\",\"alive\":false,\"heard\":true' '$w/a.jsonl' && grep -q 'link back: the remote is heard again' '$w/a.jsonl' && grep -q '\"resumed\":true' '$w/a.jsonl'"
# Which step the remote ends with link_loss depends on how its clock keeps up with the
# station's (docs/uplink.md, Time): normally the opening, with the close flushed; a remote
# lagging on a loaded machine may finish the opening first and end the close.
python3 - "$w/a.jsonl" >"$w/a.check" 2>&1 <<'PY'
import json, sys
res = [r for r in map(json.loads, open(sys.argv[1])) if r["event"] == "result"]
codes = [(r["command_id"], r["kind"], r["code"]) for r in res]
print("A's results:", codes)
i = [k for k, c in enumerate(codes) if c[1] == "executed" and c[2] == "link_loss"]
ok = len(i) == 1 and [c[0] for c in codes] == [2, 3] \
    and all(c[1] == "flushed" for c in codes[i[0] + 1:]) \
    and all(c[2] in ("end_conditions_met", "end_time") for c in codes[:i[0]])
sys.exit(0 if ok else 1)
PY
prc=$?
cat "$w/a.check"
check "A: one step's result is link_loss, the steps after it flushed" "[ $prc = 0 ]"
check "A: a status request probed the returned link" \
  "grep -q '\"type\":\"status_request\",\"command_id\":6,\"what\":\"status request (link probe)\"' '$w/a.jsonl'"
check "A: the end record names the link_loss step" \
  "tail -1 '$w/a.jsonl' | grep -qE '\"exit\":1,\"why\":\"step (open|close) ended with link_loss'"
check "A: log complete, ended well below 900 s" "logcheck '$w/a.jsonl' 1"
$umi replay "$w/a.jsonl" --verify >"$w/a.replay" 2>&1; rrc=$?
check "A: replay --verify accepts the log (exit 1 as logged, both starts verified)" \
  "[ $rrc = 1 ] && [ \$(grep -c 'verified: command' '$w/a.replay') = 2 ] && ! grep -q 'no end record' '$w/a.replay'"
sleep 0.3
kill -TERM "$ra"; wait "$ra" 2>/dev/null
check "A: the remote ended a step with link_loss (and flushed what was queued)" \
  "grep -qE 'result #[23]: link_loss' '$w/ra.log' && grep -qE '([12]) primitives run, \\1 results, ([01]) flushed, 1 link-loss stops' '$w/ra.log'"

waitfor "$w/d.out" "link resumed"
waitfor "$w/d.out" "status idle .* queue=0$"
echo quit >&4
exec 4>&-
wait "$dpid"; drc=$?
check "D: monitor reported the loss, kept monitoring, resumed, quit with 0" \
  "[ $drc = 0 ] && grep -q 'link lost: .*still listening and retransmitting until quit' '$w/d.out' && grep -q 'link resumed' '$w/d.out' && logcheck '$w/d.jsonl' 0"
kill -TERM "$rd"; wait "$rd" 2>/dev/null
wait "$epid"; erc=$?
exec 5>&-
check "E: monitor --reconnect-wait 10, remote gone: exit 4, log ended" \
  "[ $erc = 4 ] && tail -1 '$w/e.jsonl' | grep -q '\"exit\":4,\"why\":\"link lost at .* and not back within .*: giving up' && logcheck '$w/e.jsonl' 4"

wait "$bpid"; brc=$?
check "B: exit 4 (the link did not come back)" "[ $brc = 4 ]"
check "B: the default reconnect wait is the link timeout + rto + a round trip (25.2 + 10.7 + 8.4 s)" \
  "head -1 '$w/b.jsonl' | grep -q '\"link_timeout\":25.2,\"reconnect_wait\":44.3'"
lost=$(tof "$w/b.jsonl" '"event":"link","alive":false')
end=$(tof "$w/b.jsonl" '"event":"end"')
check "B: ended 44.3 s (station time) after the loss ($lost s -> $end s)" \
  "python3 -c 'import sys; d = $end - $lost; sys.exit(0 if 44.3 <= d < 45.5 else 1)'"
check "B: the end record says the link did not come back" \
  "tail -1 '$w/b.jsonl' | grep -q '\"exit\":4,\"why\":\"link lost at [0-9.]* s (remote last heard at [0-9.]* s) and not back within'"
check "B: log complete, ended well below 900 s" "logcheck '$w/b.jsonl' 4"
$umi replay "$w/b.jsonl" --verify >"$w/b.replay" 2>&1; rrc=$?
check "B: replay --verify accepts the log (exit 4 as logged)" "[ $rrc = 4 ]"

# Phase 2: C. a remote restarted at once (within the link timeout: the station never sees a
# loss) and C2. one restarted after the station declared the link lost; side by side
remote $pb "$w/rc.log"; rc_=$rp
remote $pc2 "$w/rc2.log"; rc2=$rp
waitfor "$w/rc.log" listening
waitfor "$w/rc2.log" listening
timeout 60 $umi send "$w/door.toml" --remote 127.0.0.1:$pb --key "$w/k1" $link --seed 7 \
  --reconnect-wait 15 --log "$w/c.jsonl" --quiet >"$w/c.out" 2>&1 &
cpid=$!; pids="$pids $cpid"
timeout 60 $umi send "$w/door.toml" --remote 127.0.0.1:$pc2 --key "$w/k1" $link --seed 9 \
  --reconnect-wait 30 --log "$w/c2.jsonl" --quiet >"$w/c2.out" 2>&1 &
c2pid=$!; pids="$pids $c2pid"
waitfor "$w/rc.log" "remote running \(command 2"
kill -KILL "$rc_"; wait "$rc_" 2>/dev/null
remote $pb "$w/rc.2.log"; rc_=$rp
waitfor "$w/rc2.log" "remote running \(command 2"
kill -KILL "$rc2"; wait "$rc2" 2>/dev/null
waitfor "$w/c2.jsonl" '"event":"link","alive":false'
remote $pc2 "$w/rc2.2.log"; rc2=$rp
wait "$cpid"; crc=$?
check "C: remote restarted at once: seen, the step cut short named, exit 6, nothing re-sent" \
  "[ $crc = 6 ] && ! grep -q '\"event\":\"result\"' '$w/c.jsonl' && tail -1 '$w/c.jsonl' | grep -q 'the remote restarted: step #2 .* was cut short' && grep -q '0 primitives run' <(kill -TERM $rc_; wait $rc_ 2>/dev/null; cat '$w/rc.2.log')"
check "C: log complete, replay --verify accepts it" "logcheck '$w/c.jsonl' 6 && { $umi replay '$w/c.jsonl' --verify >/dev/null 2>&1; [ \$? = 6 ]; }"
wait "$c2pid"; c2rc=$?
check "C2: remote restarted after the loss: seen, the step cut short named, exit 6" \
  "[ $c2rc = 6 ] && grep -q '\"event\":\"link\",\"alive\":false' '$w/c2.jsonl' && tail -1 '$w/c2.jsonl' | grep -q 'the remote restarted: step #2 .* was cut short'"
check "C2: log complete, replay --verify accepts it" "logcheck '$w/c2.jsonl' 6 && { $umi replay '$w/c2.jsonl' --verify >/dev/null 2>&1; [ \$? = 6 ]; }"
kill -TERM "$rc_" "$rc2"; wait "$rc_" "$rc2" 2>/dev/null

echo "--- A"; grep -v '^\[.*status ' "$w/a.out"
echo "--- B"; cat "$w/b.out"
echo "--- C"; cat "$w/c.out"
echo "--- D"; grep -v ' status ' "$w/d.out"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
