#!/usr/bin/env bash
# The remote site's work per call on aarch64, in instructions (the card's uplink
# in a 1 ms frame). build/aarch64/bin/gcmsc-uplink-a64 (tools/wcet/uplink_a64.cpp: core's
# RemoteSite with the card's libsodium MAC) under qemu-aarch64 with the instruction-count plugin
# (tools/wcet/insn_plugin.c), twice. Deterministic: instructions, not cycles, never a clock.
# Asserts the bounds of core/uplink/remote_site.hpp on the worst sequence (16 parameter-set
# commands at once, a stop flushing 15 to two stations), one datagram per frame as on the card:
#  * the counts repeat exactly;
#  * onDatagram of a start frame is its MAC verify plus under 3,000 instructions (no decode,
#    validate or reply in it: those cost about 52,000);
#  * the worst tick and the worst frame (datagram + tick) are at most 150,000 instructions (the
#    card's uplink command budget of 300 us, executive/frame_plan.hpp kUplink, at 0.5 instructions/ns).
# Skipped (0 tests) without the program (make cross), the plugin or qemu-aarch64.
set -u
B=${GCMSC_BUILD:-build}
prog=$B/aarch64/bin/gcmsc-uplink-a64
plugin=$B/host/lib/gcmsc_insn_plugin.so
if [ ! -x "$prog" ] || [ ! -f "$plugin" ] || ! command -v qemu-aarch64 >/dev/null; then
  echo "did not run: $prog, $plugin or qemu-aarch64 missing"
  echo "0 passed, 1 failed"
  exit 1
fi
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
names="verify decodeframe decodecmd validate start reply status result rs_rx rs_tick rs_frame"
marks=""
for m in $names; do
  for be in b e; do
    a=$(aarch64-linux-gnu-nm "$prog" | awk -v n="gcmsc_ua_${be}_$m" '$3 == n {print $1}')
    [ -n "$a" ] || { bad "marker gcmsc_ua_${be}_$m in $prog"; echo "$pass passed, $fail failed"; exit 1; }
    marks+="${marks:+:}$a"
  done
done
run() { timeout 120 qemu-aarch64 -plugin "$plugin,marks=$marks" -d plugin "$prog" 2>&1; }
r1=$(run); rc=$?
r2=$(run)
[ $rc = 0 ] && grep -q "gcmsc-uplink-a64: .* ok" <<<"$r1" && ok "the sequence ran as planned" || { bad "gcmsc-uplink-a64 (rc $rc)"; echo "$r1"; }
[ "$(grep '^insn' <<<"$r1")" = "$(grep '^insn' <<<"$r2")" ] && ok "instruction counts repeat exactly" || bad "counts differ between runs"
max() { awk -v p="$1" '$1 == "insn" && $3 == p {print $9}' <<<"$r1"; }
i=0
echo "aarch64 instructions (max over the runs):"
for m in $names; do
  printf '  %-12s %s\n' "$m" "$(max $i)"
  eval "n_$m=\$(max $i)"
  i=$((i + 1))
done
for v in "$n_verify" "$n_rs_rx" "$n_rs_tick" "$n_rs_frame"; do
  [ -n "$v" ] && [ "$v" -gt 0 ] || { bad "a pair was not measured"; echo "$r1"; break; }
done
[ -n "$n_rs_rx" ] && [ "$n_rs_rx" -le $((n_verify + 3000)) ] && ok "onDatagram = MAC verify + $((n_rs_rx - n_verify)) (link layer only)" || bad "onDatagram $n_rs_rx vs verify $n_verify"
[ -n "$n_rs_tick" ] && [ "$n_rs_tick" -le 150000 ] && ok "worst tick $n_rs_tick <= 150,000" || bad "worst tick $n_rs_tick > 150,000"
[ -n "$n_rs_frame" ] && [ "$n_rs_frame" -le 150000 ] && ok "worst frame $n_rs_frame <= 150,000" || bad "worst frame $n_rs_frame > 150,000"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
