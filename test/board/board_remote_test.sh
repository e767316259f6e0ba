#!/usr/bin/env bash
# gcmsc-board as the uplink's remote site (the same core RemoteSite as gcmsc-sim
# --remote): the cross-built card executive under qemu-user, `--uplink PORT --key1 FILE`, on its
# perfect plant (zero wrench, the kinematic plant's home posture). gcmsc-umi sends the quick
# sequence over UDP loopback with 5 % loss; the card's result codes and cycle counts must equal
# `gcmsc-umi simulate --plant kinematic` (host x86-64 vs aarch64, same core).
# The remote site's work per frame is bounded (core/uplink/remote_site.hpp); with the
# instruction-count plugin (tools/wcet/insn_plugin.c, built by make test / make wcet) the card's
# uplink work per frame (one datagram, then the tick; markers in board/linux/uplink_tasks.cpp) is
# counted in aarch64 instructions and must stay within 150,000 (the 300 us uplink command budget
# at 0.5 instructions/ns), whatever arrived when.
# 100 ms frames (FRAME_US to change): qemu-user runs on the host's wall clock, and on the shared
# 2-core VM even an idle card (no uplink, SCHED_FIFO) is released up to 6.6 ms late at 1 ms
# frames and faults on its watchdog (docs/uplink.md, "Remote site timing"); that is the VM, not
# the uplink's work, which is bounded in instructions here and in uplink_a64_insn_test.sh. The
# primitives step once per Cartesian cycle, so cycle counts compare, only slower (~20 s).
# Needs build/aarch64/bin/gcmsc-board (make cross) and qemu-aarch64; reports 0 tests otherwise.
set -u
. "$(dirname "$0")/../lib/uplink.sh"
board=$O/aarch64/bin/gcmsc-board
if [ ! -x "$board" ] || ! command -v qemu-aarch64 >/dev/null; then
  echo "did not run: $board (make cross) or qemu-aarch64 missing"
  echo "0 passed, 1 failed"
  exit 1
fi
w=$(mktemp -d)
bpid=""
cleanup() { [ -n "$bpid" ] && kill "$bpid" 2>/dev/null; rm -rf "$w"; }
trap cleanup EXIT
seq=tools/umi/examples/quick.toml
$umi keygen "$w/k" >/dev/null
$umi simulate $seq --plant kinematic >"$w/pred" 2>&1
sed -nE 's/^predict ([0-9]+) ([^:]+): ([a-z_]+) after .*\((.*) cycles\)/\2 \3 \4/p' "$w/pred" >"$w/p"

port=$((23000 + $$ % 20000))
plugin=$O/host/lib/gcmsc_insn_plugin.so
marks=""
for m in b_rx e_rx b_tick e_tick b_frame e_frame; do
  a=$(aarch64-linux-gnu-nm "$board" 2>/dev/null | awk -v n="gcmsc_uplink_$m" '$3 == n {print $1}')
  marks+="${marks:+:}$a"
done
qplug=()
[ -f "$plugin" ] && qplug=(-plugin "$plugin,marks=$marks" -d plugin)
qemu-aarch64 "${qplug[@]}" "$board" --no-rt --frame-us ${FRAME_US:-100000} --uplink $port --key1 "$w/k" --udp $((port + 1)) \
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
if [ ${#qplug[@]} -gt 0 ]; then
  # Pairs: 0 onDatagram, 1 tick, 2 the frame's whole uplink work.
  frames=$(awk '$1 == "task" && $2 == "command" {print $4}' "$w/board.log")
  read -r n2 max2 < <(awk '$1 == "insn" && $3 == 2 {print $5, $9}' "$w/board.log")
  max0=$(awk '$1 == "insn" && $3 == 0 {print $9}' "$w/board.log")
  echo "uplink work per frame: max ${max2:-?} aarch64 instructions over ${n2:-?} frames (onDatagram max ${max0:-?})"
  check "every frame's uplink work counted" "[ -n '${n2:-}' ] && [ '${n2:-}' = '${frames:-x}' ]"
  check "uplink work per frame <= 150,000 instructions" "[ -n '${max2:-}' ] && [ '${max2:-0}' -le 150000 ]"
fi
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
