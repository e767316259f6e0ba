#!/usr/bin/env bash
# gcmsc-uplink-remote attacked on the loopback (docs/uplink.md, "Threat model"): a flood of
# forged 2 KB start frames claiming station 1 (250 a second, 4 Mbit/s) while the operator sends
# the quick sequence. The sequence runs in its normal time with the predicted results, every
# forged frame is rejected and counted, and the remote's log stays one line a second.
# Wall time: about 8 s.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
forge="python3 $(dirname "$0")/../../lib/uplink_forge.py"
w=$(mktemp -d)
rpid=""; fpid=""
cleanup() { for p in $rpid $fpid; do kill "$p" 2>/dev/null; done; rm -rf "$w"; }
trap cleanup EXIT
ex=tools/umi/examples
port=$((20000 + ($$ + 7) % 20000))
RATE=${FLOOD_RATE:-250}  # forged 2 KB datagrams a second (4 Mbit/s)

$umi keygen "$w/k1" >/dev/null
$umi simulate $ex/quick.toml --plant kinematic >"$w/pred" 2>&1; prc=$?
$uplink_remote --listen 127.0.0.1:$port --key1 "$w/k1" --rto 0.5 >"$w/remote.log" 2>&1 &
rpid=$!
sleep 0.3
# the same sequence without the flood: its wall time is the reference
t0=$(date +%s.%N)
timeout 60 $umi send $ex/quick.toml --remote 127.0.0.1:$port --key "$w/k1" --quiet \
  --log "$w/quiet.jsonl"; qrc=$?
t1=$(date +%s.%N)
# a fresh remote for the second station session (a station session cannot restart against a
# running remote: docs/uplink.md)
kill "$rpid"; wait "$rpid" 2>/dev/null
$uplink_remote --listen 127.0.0.1:$port --key1 "$w/k1" --rto 0.5 >"$w/remote.log" 2>&1 &
rpid=$!
sleep 0.3
t1=$(date +%s.%N)
$forge flood 127.0.0.1:$port $RATE 7 >"$w/flood" 2>&1 &
fpid=$!
sleep 1
timeout 60 $umi send $ex/quick.toml --remote 127.0.0.1:$port --key "$w/k1" --quiet \
  --log "$w/flood.jsonl"; frc=$?
t2=$(date +%s.%N)
wait "$fpid"; fpid=""
sleep 1.2
kill "$rpid"; wait "$rpid" 2>/dev/null; rpid=""
quiet_s=$(echo "$t1 - $t0" | bc); flood_s=$(echo "$t2 - $t1 - 1" | bc)
echo "quick sequence: ${quiet_s} s quiet, ${flood_s} s under the flood"
grep '^predict [0-9]' "$w/pred" | sed -E 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*\((.*) cycles\)/\2 \3 \4/' >"$w/p"
grep '"event":"result"' "$w/flood.jsonl" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*\(([0-9]+) cycles\).*/\1 \2 \3/' >"$w/r"
check "quiet send completes as predicted ($prc)" "[ $qrc = $prc ]"
check "send under the forged flood completes as predicted" "[ $frc = $prc ] && [ -s '$w/p' ] && diff '$w/p' '$w/r' >/dev/null"
# the longest wait for a command reply in a session log [s]
latency() {
  python3 -c '
import json, sys
tx, worst = {}, 0.0
for line in open(sys.argv[1]):
    e = json.loads(line)
    if e["event"] == "tx" and "command_id" in e: tx.setdefault(e["command_id"], e["t"])
    if e["event"] == "reply" and e["command_id"] in tx: worst = max(worst, e["t"] - tx[e["command_id"]])
print("%.3f" % worst)' "$1"
}
ql=$(latency "$w/quiet.jsonl"); fl=$(latency "$w/flood.jsonl")
echo "longest reply wait: ${ql} s quiet, ${fl} s under the flood"
check "under the flood the sequence takes at most 1 s longer" "[ \$(echo '$flood_s < $quiet_s + 1' | bc) = 1 ]"
check "under the flood every reply within 0.5 s (normal: a few ticks)" "[ \$(echo '$fl < 0.5' | bc) = 1 ]"
sent=$(grep -oE '^sent [0-9]+' "$w/flood" | cut -d' ' -f2)
rej=$(grep -oE 'station 1: [0-9]+ commands, [0-9]+ frames rejected' "$w/remote.log" | grep -oE '[0-9]+ frames' | cut -d' ' -f1)
echo "forged datagrams: ${sent:-?} sent, ${rej:-?} rejected on station 1's link"
check "every forged datagram rejected (bad_mac) and counted" "[ -n '$sent' ] && [ '$sent' -gt $((RATE * 5)) ] && [ '${rej:-0}' -ge '$sent' ]"
check "the remote reports the messages it dropped: none" "grep -q 'station 1: .* 0 messages dropped (outbox full)' '$w/remote.log'"
check "exactly the 2 legitimate primitives ran" "grep -q '2 primitives run' '$w/remote.log'"
lines=$(grep -c 'rejected' "$w/remote.log")
summed=$(grep -oE '(rejected datagram from .*: bad_mac|bad_mac [0-9]+)' "$w/remote.log" | sed -E 's/.*bad_mac ?//; s/^$/1/' | paste -sd+ | bc)
echo "remote log: $lines lines about rejected datagrams, counting ${summed:-0} bad_mac"
check "rejections logged at most one line a second (7 s flood)" "[ $lines -le 10 ]"
check "the summary lines count every forged datagram" "[ '${summed:-0}' = '$sent' ]"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
