#!/usr/bin/env bash
# gcmsc-board as the uplink's remote site (issue 7: the same core RemoteSite as gcmsc-sim
# --remote): the cross-built card executive under qemu-user, `--uplink PORT --key1 FILE`, on its
# perfect plant (zero wrench, the kinematic plant's home posture). gcmsc-umi sends the quick
# sequence over UDP loopback with 5 % loss; the card's result codes and cycle counts must equal
# `gcmsc-umi simulate --plant kinematic` (host x86-64 vs aarch64, same core).
# 100 ms frames: under qemu-user the remote's frame processing (up to ~4 ms on the first start
# command) does not fit the command task's slot of a 1 ms frame (see docs/uplink.md); the
# primitives still step once per Cartesian cycle, so cycle counts compare, only slower (~12 s).
# Needs build/aarch64/bin/gcmsc-board (make cross) and qemu-aarch64; reports 0 tests otherwise.
set -u
O=${TEST_LOG_DIR:-build/test-logs}
O=${O%/test-logs}
umi=$O/host/bin/gcmsc-umi
board=$O/aarch64/bin/gcmsc-board
if [ ! -x "$board" ] || ! command -v qemu-aarch64 >/dev/null; then
  echo "skipped: $board (make cross) or qemu-aarch64 missing"
  echo "0 passed, 0 failed"
  exit 0
fi
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
w=$(mktemp -d)
bpid=""
cleanup() { [ -n "$bpid" ] && kill "$bpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
seq=tools/umi/examples/quick.toml
$umi keygen "$w/k" >/dev/null
$umi simulate $seq --plant kinematic >"$w/pred" 2>&1
sed -nE 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*\((.*) cycles\)/\2 \3 \4/p' "$w/pred" >"$w/p"

port=$((23000 + $$ % 20000))
qemu-aarch64 "$board" --no-rt --frame-us 100000 --uplink $port --key1 "$w/k" --udp $((port + 1)) \
  >"$w/board.log" 2>&1 &
bpid=$!
sleep 1
timeout 90 $umi send $seq --remote 127.0.0.1:$port --key "$w/k" --delay 0.05 --loss 0.05 --seed 6 \
  --timeout 60 --log "$w/session.jsonl" --quiet; src=$?
echo quit >/dev/udp/127.0.0.1/$((port + 1))
wait "$bpid"; bpid=""
cat "$w/board.log"
grep '"event":"result"' "$w/session.jsonl" | sed -E 's/.*"text":"result #[0-9]+ ([^:]+): ([a-z_]+) after .*\(([0-9]+) cycles\).*/\1 \2 \3/' >"$w/r"
echo "predicted (host, kinematic plant):"; cat "$w/p"; echo "gcmsc-board (aarch64, qemu-user):"; cat "$w/r"
check "send to gcmsc-board completes (exit 0)" "[ $src = 0 ]"
check "card results and cycle counts equal the kinematic prediction" "[ -s '$w/p' ] && diff '$w/p' '$w/r'"
check "the card ran both primitives through its RemoteSite" "grep -q 'uplink: .* 2 primitives run, 2 results, 0 flushed' '$w/board.log'"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
