#!/usr/bin/env bash
# The card binary (make cross: build/aarch64/bin/gcmsc-board) under qemu-aarch64: option errors,
# the real-time set-up (mlockall, SCHED_FIFO, affinity; root here), and the UDP endpoint: a
# "start" then a "stop" command (SCHED_FIFO 10), telemetry lines back, and a coherent final state. Timing is not
# asserted: on this shared non-RT VM under qemu-user a frame can overrun, and then the run must
# end in the controlled deadline-miss stop instead (fault, primitive deadline_missed, amplifiers
# off). SocketCAN on vcan needs a guest kernel (qemu-system-aarch64): not run here.
# The run lasts 200 frames of 40 ms (8 s): start at ~0.8 s, stop at ~2.3 s, and the safe stop
# (hold 2 + ramp 50 frames = 2.1 s) must finish inside the run on an idle machine too.
# Prints "N passed, N failed".
set -u
bin=${GCMSC_BUILD:-build}/aarch64/bin/gcmsc-board
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
if [ ! -f "$bin" ]; then echo "no $bin (make cross)"; echo "0 passed, 1 failed"; exit 1; fi
file "$bin" | grep -q 'ARM aarch64.*statically linked' && ok "static aarch64 ELF" || bad "not a static aarch64 ELF"

out=$(timeout 30 qemu-aarch64 "$bin" --frames 5 --bogus 2>&1); rc=$?
[ "$rc" = 2 ] && grep -q "unknown or incomplete option '--bogus'" <<<"$out" \
  && ok "bad option refused (rc=2)" || bad "bad option: rc=$rc $out"
out=$(timeout 30 qemu-aarch64 "$bin" --help 2>&1); rc=$?
missing=""
for o in --help --frames --frame-us --prio --cpu --no-rt --udp --telemetry --can --autostart \
  --uplink --key1 --key2; do
  grep -qE "^  $o( |$)" <<<"$out" || missing="$missing $o"
done
# every option the parser takes is in the text (a new one without its line shows here)
taken=$(grep -oE 'strcmp\(a, "--[a-z0-9-]+"\)' board/linux/options.cpp | grep -oE -- '--[a-z0-9-]+' | sort -u)
for o in $taken; do grep -qE "^  $o( |$)" <<<"$out" || missing="$missing $o"; done
[ "$rc" = 0 ] && [ -z "$missing" ] && ok "--help: exit 0, a line for each option" \
  || bad "--help: rc=$rc, not explained:$missing"
out=$(timeout 30 qemu-aarch64 "$bin" --frames 5 --frame-us 10 2>&1); rc=$?
[ "$rc" = 2 ] && grep -q "out of range" <<<"$out" && ok "bad frame period refused" || bad "frame-us: rc=$rc $out"

out=$(timeout 60 qemu-aarch64 "$bin" --frames 20 --frame-us 10000 --prio 10 --cpu 0 2>&1); rc=$?
[ "$rc" = 0 ] && grep -q "rt: mlockall, SCHED_FIFO 10, cpu 0" <<<"$out" && grep -q "state=idle" <<<"$out" \
  && ok "real-time set-up and 20 idle frames" || bad "rt run: rc=$rc $out"

port=$((20000 + RANDOM % 20000))
res=$(timeout 120 python3 - "$bin" "$port" <<'PY'
import socket, subprocess, sys, time
binary, port = sys.argv[1], int(sys.argv[2])
p = subprocess.Popen(["qemu-aarch64", binary, "--prio", "10", "--frames", "200", "--frame-us", "40000",
                      "--udp", str(port)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.settimeout(0.2)
time.sleep(0.8)
lines = []
def drain(t):
    end = time.time() + t
    while time.time() < end:
        try:
            lines.append(s.recv(512).decode())
        except socket.timeout:
            pass
s.sendto(b"start", ("127.0.0.1", port)); drain(1.5)
s.sendto(b"stop", ("127.0.0.1", port)); drain(1.0)
out, _ = p.communicate(timeout=60)
print("TELEMETRY", len(lines))
print("RUNNING_SEEN", any("state=running" in l for l in lines))
print("RC", p.returncode)
finals = [l for l in out.splitlines() if l.startswith("state=")]
print("FINAL", finals[-1] if finals else "")
print("TASKLINES", sum(1 for l in out.splitlines() if l.startswith("task ")))
PY
)
echo "$res"
grep -q '^RC 0' <<<"$res" && ok "UDP run exits 0" || bad "UDP run rc"
n=$(grep -oE '^TELEMETRY [0-9]+' <<<"$res" | awk '{print $2}')
[ "${n:-0}" -ge 3 ] && ok "telemetry lines received ($n)" || bad "telemetry lines: ${n:-0}"
final=$(grep '^FINAL' <<<"$res")
# The start took: a telemetry line reported state=running, or (the run cut short by a deadline
# miss before a telemetry period passed) the primitive had stepped when it stopped.
if grep -q '^RUNNING_SEEN True' <<<"$res" ||
   grep -qE 'state=fault cause=deadline_missed primitive=deadline_missed step=[1-9]' <<<"$final"; then
  ok "the card reached running after start"
else
  bad "the card never reported running: $(grep '^RUNNING_SEEN' <<<"$res"), $final"
fi
if grep -q "commands=2 " <<<"$final" && grep -q "amps=0" <<<"$final" && {
     { grep -q "state=idle cause=stop_requested primitive=operator_stop step=[1-9]" <<<"$final"; } ||
     { grep -q "state=fault cause=deadline_missed primitive=deadline_missed" <<<"$final"; }; }; then
  ok "start/stop over UDP: $(grep -oE 'state=[a-z]+ cause=[a-z_]+ primitive=[a-z_]+' <<<"$final")"
else
  bad "final state incoherent: $final"
fi
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
