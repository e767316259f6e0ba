#!/usr/bin/env bash
# The card binary on an emulated card: Debian's arm64 kernel under qemu-system-aarch64 (-M virt,
# Cortex-A53, TCG) with vcan0..2, gcmsc-board --can vcan0,vcan1,vcan2 (SCHED_FIFO, mlockall,
# clock_nanosleep) against gcmsc-can-emu (host_sim's 14 device emulators in front of a
# rigid-body plant, test/board/emu/) as a second process. The board's tasks drive the CAN
# drivers: SYNC, encoder/amplifier/F-T/hand-controller TPDOs, supervision, CiA 402 enable,
# torque RPDOs, the plant moves. Six runs in one boot:
#   move      the card's guarded move (board/linux/move_task.hpp) -> state idle, cause
#             primitive_ended, primitive end_conditions_met, no CAN fault, every cycle's PDOs
#             accepted, the plant's TN moved by the commanded 20/0/10 mm (within 1 mm)
#   ampfault  the same with amplifier 2 faulting (EMCY 0x2310) mid-move -> controlled stop:
#             state fault, cause amplifier_fault, primitive amplifier_fault (executive/
#             driver_faults.hpp), amplifier_fault in the first fault bits, amplifiers off
#   uplink    gcmsc-board --uplink at 1 ms frames with gcmsc-uplink-station
#             (test/board/station/: core's Station over UDP loopback in the guest) sending a
#             start and a queued command: both results and cycle counts equal the station's
#             prediction on the card's perfect plant, no deadline miss, and the command task
#             (datagram + RemoteSite tick, kernel socket calls included) within its 300 us
#             uplink budget in virtual time (1 ns = 1 instruction)
#   restart   the card restarted mid-primitive, with its arm over CAN: gcmsc-board --uplink
#             --can against the emulated devices, killed (SIGKILL, as a power loss ends it) while
#             gcmsc-uplink-station --cut --can's primitive (the card's guarded move slowed to 1 s)
#             moves the emulated plant, and booted again: the new card has a new session epoch;
#             from its first SYNC no amplifier is enabled and none applies a torque (it disabled
#             them before that SYNC); it comes back idle, never enables them, runs no Cartesian
#             cycle nor primitive, and the emulated plant gets no SYNC under torque after the kill
#             (SIGUSR1 mark) and does not move; the station sees the restart, reports command 1
#             cut short and does not re-send it (exit 6)
#   watchdog  gcmsc-can-emu's amplifiers with their command watchdog in time (20 ms; off in
#             restart and resend): gcmsc-board --can killed 0.5 s into its guarded move, no card
#             restarted: all six amplifiers disable themselves 20..25 ms after their last RPDO;
#             no watchdog fires in the runs where the card lives
#   resend    the same with --resend-after-restart: the station re-sends command 1 to the new
#             card, which runs it through the CAN devices to end_conditions_met (TN moved by the
#             commanded 20/0/10 mm from where the cut left it, measured by the encoders)
# qemu runs with -icount shift=0,sleep=off: guest time is virtual (1 instruction = 1 ns, idle
# time skipped), so the 1 ms frames keep their deadlines whatever the host's load, and the run
# takes seconds. These are virtual-time deadlines of an emulated CPU, not the card's timing.
# Facts: ../shared/notes/socketcan-under-qemu.md. The kernel and busybox .debs are fetched once
# from the Debian archive (apt-get download, arm64 added as a foreign architecture if missing).
# Prints "N passed, N failed".
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
B=${GCMSC_BUILD:-build}
case "$B" in /*) ;; *) B="$here/$B" ;; esac
board=$B/aarch64/bin/gcmsc-board
emu=$B/aarch64/bin/gcmsc-can-emu
station=$B/aarch64/bin/gcmsc-uplink-station
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
die() { echo "board-vcan: FAILED: $*"; echo "$pass passed, $((fail + 1)) failed"; exit 1; }
for f in "$board" "$emu" "$station"; do [ -f "$f" ] || die "no $f (make cross)"; done
for t in qemu-system-aarch64 cpio gzip dpkg-deb apt-get; do
  command -v "$t" >/dev/null || die "'$t' missing (make deps)"
done

cache=/var/cache/gcmsc-can
mkdir -p "$cache" 2>/dev/null && [ -w "$cache" ] || { cache="$B/qemu-board/cache"; mkdir -p "$cache"; }
work=$B/qemu-board
mkdir -p "$work"

# ---- kernel and busybox for arm64, from the Debian archive
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  [ "$(id -u)" = 0 ] || die "arm64 is not a dpkg foreign architecture: run 'dpkg --add-architecture arm64 && apt-get update' as root"
  dpkg --add-architecture arm64 && apt-get update -qq >"$cache/apt-update.log" 2>&1 \
    || die "dpkg --add-architecture arm64 / apt-get update failed (see $cache/apt-update.log)"
fi
pkg=$(apt-cache depends linux-image-arm64:arm64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
pkg=${pkg%:arm64}
[ -n "$pkg" ] || die "apt-cache cannot resolve linux-image-arm64:arm64 (apt-get update?)"
kdir=$cache/$pkg
if [ ! -f "$kdir/Image" ] || [ ! -f "$kdir/busybox" ]; then
  for want in "$pkg" busybox-static; do
    ls "$cache"/"${want}"_*_arm64.deb >/dev/null 2>&1 && continue
    (cd "$cache" && apt-get download "$want:arm64" >"$cache/download-$want.log" 2>&1) \
      || die "apt-get download $want:arm64 failed (see $cache/download-$want.log)"
  done
  rm -rf "$kdir.tmp" && mkdir -p "$kdir.tmp/mods"
  dpkg-deb -x "$(ls "$cache"/"${pkg}"_*_arm64.deb | head -1)" "$kdir.tmp/x" || die "dpkg-deb -x $pkg"
  dpkg-deb -x "$(ls "$cache"/busybox-static_*_arm64.deb | head -1)" "$kdir.tmp/bb" || die "dpkg-deb -x busybox-static"
  cp "$(ls "$kdir.tmp"/x/boot/vmlinuz-* | head -1)" "$kdir.tmp/Image"  # arm64: an uncompressed Image
  cp "$kdir.tmp/bb/bin/busybox" "$kdir.tmp/busybox"
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    f=$(ls "$kdir.tmp"/x/lib/modules/*/kernel/$m* 2>/dev/null | head -1)
    [ -n "$f" ] || die "module $m not in $pkg"
    case "$f" in *.xz) xz -dc "$f" >"$kdir.tmp/mods/$(basename "$m")" ;; *) cp "$f" "$kdir.tmp/mods/" ;; esac
  done
  rm -rf "$kdir.tmp/x" "$kdir.tmp/bb" "$kdir" && mv "$kdir.tmp" "$kdir"
fi

# ---- initramfs
ird=$work/initramfs
rm -rf "$ird" && mkdir -p "$ird"/{bin,dev,proc,sys,tmp,mods}
cp "$kdir/busybox" "$ird/bin/busybox"
for a in sh mount insmod ip sleep cat echo poweroff kill grep; do ln -s busybox "$ird/bin/$a"; done
cp "$kdir"/mods/*.ko "$ird/mods/"
cp "$board" "$ird/bin/gcmsc-board"
cp "$emu" "$ird/bin/gcmsc-can-emu"
cp "$station" "$ird/bin/gcmsc-uplink-station"
# A fixed test key for the uplink run (64 hex digits; any key works).
echo 00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff >"$ird/key1"
cat >"$ird/init" <<'INIT'
#!/bin/sh
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev 2>/dev/null
for m in can can-raw can-dev vcan; do insmod /mods/$m.ko || echo "insmod $m failed"; done
for i in 0 1 2; do ip link add dev vcan$i type vcan; ip link set vcan$i mtu 72; ip link set vcan$i up; done
run() {  # name, emulator options
  echo "== $1"
  /bin/gcmsc-can-emu vcan0,vcan1,vcan2 60 --prio 70 $2 > /tmp/emu.out 2>&1 &
  emu=$!
  sleep 1
  /bin/gcmsc-board --can vcan0,vcan1,vcan2 --autostart --frames 900 --prio 80 --cpu 0 > /tmp/board.out 2>&1
  echo "board rc=$?"
  kill $emu; wait $emu
  cat /tmp/board.out /tmp/emu.out
}
run move ""
run ampfault "--amp-fault-at 300"
echo "== uplink"
ip link set lo up
/bin/gcmsc-board --uplink 24000 --key1 /key1 --udp 24001 --prio 80 --cpu 0 > /tmp/board.out 2>&1 &
board=$!
sleep 1
/bin/gcmsc-uplink-station /key1 24000 24001 > /tmp/station.out 2>&1
echo "station rc=$?"
wait $board
echo "board rc=$?"
cat /tmp/board.out /tmp/station.out
cut() {  # name, station options: the card over CAN killed under a running primitive, booted again
  echo "== $1"
  # The amplifiers' own watchdog off: what keeps them off is the restarted card's doing.
  /bin/gcmsc-can-emu vcan0,vcan1,vcan2 60 --prio 70 --amp-watchdog-ms 0 > /tmp/emu.out 2>&1 &
  emu=$!
  sleep 1
  card="/bin/gcmsc-board --uplink 24000 --key1 /key1 --udp 24001 --can vcan0,vcan1,vcan2 --prio 80 --cpu 0"
  $card > /tmp/b1.out 2>&1 &
  b1=$!
  i=0
  while ! grep -q 'remote site on' /tmp/b1.out 2>/dev/null && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
  /bin/gcmsc-uplink-station --cut --can $2 /key1 24000 24001 > /tmp/st.out 2>&1 &
  st=$!
  i=0
  while ! grep -q 'command 1 running' /tmp/st.out 2>/dev/null && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
  sleep 0.3
  kill -9 $b1; wait $b1
  echo "card killed rc=$?"
  sleep 0.1
  kill -USR1 $emu
  sleep 0.1
  $card > /tmp/b2.out 2>&1 &
  b2=$!
  wait $st
  echo "station rc=$?"
  wait $b2
  echo "board rc=$?"
  kill $emu; wait $emu
  echo "-- first card"; cat /tmp/b1.out
  echo "-- restarted card"; cat /tmp/b2.out
  echo "-- station"; cat /tmp/st.out
  echo "-- emulator"; cat /tmp/emu.out
}
cut restart ""
cut resend --resend-after-restart
echo "== watchdog"
/bin/gcmsc-can-emu vcan0,vcan1,vcan2 60 --prio 70 > /tmp/emu.out 2>&1 &
emu=$!
sleep 1
/bin/gcmsc-board --can vcan0,vcan1,vcan2 --autostart --frames 900 --prio 80 --cpu 0 > /tmp/b1.out 2>&1 &
b1=$!
sleep 0.5
kill -9 $b1; wait $b1
echo "card killed rc=$?"
sleep 0.2
kill $emu; wait $emu
cat /tmp/emu.out
echo "GCMSC-GUEST-DONE"
poweroff -f
INIT
chmod +x "$ird/init"
(cd "$ird" && find . | cpio -o -H newc 2>/dev/null | gzip -1 >"$work/initrd.gz")

# ---- boot (one retry on a hung boot)
log=$work/console.log
start=$(date +%s)
for attempt in 1 2; do
  timeout 300 qemu-system-aarch64 -M virt -cpu cortex-a53 -m 512 -smp 1 -nographic -no-reboot \
    -net none -icount shift=0,sleep=off -kernel "$kdir/Image" -initrd "$work/initrd.gz" \
    -append "console=ttyAMA0 quiet panic=-1" >"$log" 2>&1 </dev/null
  grep -q GCMSC-GUEST-DONE "$log" && break
  echo "board-vcan: attempt $attempt: no exit marker (hung or crashed boot); console in $log"
  tail -5 "$log"
  [ "$attempt" = 2 ] && die "guest did not finish twice; see $log"
done
echo "guest run: $(( $(date +%s) - start )) s wall"
out=$(tr -d '\r' <"$log" | grep -vE '^\[ *[0-9]+\.[0-9]+\]' | sed -n '/== move/,/GCMSC-GUEST-DONE/p')
echo "$out"
section() { sed -n "/^== $1\$/,/^== \|GCMSC-GUEST-DONE/p" <<<"$out"; }
field() { grep -oE "(^| )$2=[^ ]+" <<<"$1" | head -1 | sed 's/^ //; s/^[^=]*=//'; }

# ---- move
m=$(section move)
final=$(grep '^state=' <<<"$m" | tail -1)
em=$(grep '^emu: syncs=' <<<"$m" | tail -1)
grep -q 'rt: mlockall, SCHED_FIFO 80, cpu 0' <<<"$m" && ok "move: real-time set-up in the guest" || bad "move: no rt set-up line"
grep -q '^board rc=0' <<<"$m" && ok "move: gcmsc-board exits 0" || bad "move: board rc: $(grep '^board rc' <<<"$m")"
if [ "$(field "$final" state)" = idle ] && [ "$(field "$final" cause)" = primitive_ended ] &&
   [ "$(field "$final" primitive)" = end_conditions_met ] && [ "$(field "$final" amps)" = 0 ]; then
  ok "move: result code end_conditions_met, orderly stop, amplifiers off"
else
  bad "move: final state: $final"
fi
cyc=$(field "$final" can_cycles); acc=$(field "$final" can_accepted)
if [ "${cyc:-0}" -ge 900 ] && [ "$(field "$final" can_fault_cycles)" = 0 ] && [ "$(field "$final" can_bad)" = 0 ] &&
   [ "$(field "$final" can_stale)" = 0 ] && [ "$(field "$final" misses)" = 0 ] && [ "${acc:-0}" -ge $((14 * (cyc - 1))) ]; then
  ok "move: exchange: $cyc SYNC cycles, $acc PDOs accepted, no fault, no stale/bad frame, no deadline miss"
else
  bad "move: exchange: $final"
fi
en=$(field "$final" can_enabled_cycles)
[ "${en:-0}" -ge 500 ] && ok "move: amplifiers enabled over CAN for $en cycles" || bad "move: enabled cycles ${en:-none}"
near() {  # "x,y,z" tolerance: within tolerance of the commanded 20,0,10 mm
  python3 -c "
import sys; x, y, z = map(float, '$1'.split(','))
sys.exit(0 if abs(x - 20) < $2 and abs(y) < $2 and abs(z - 10) < $2 else 1)" 2>/dev/null
}
end_mm=$(grep -oE 'tn_end_mm=[-0-9.,]+' <<<"$m" | cut -d= -f2)
near "${end_mm:-x}" 1.0 && ok "move: TN at the primitive's end (encoders over CAN): $end_mm mm (commanded 20,0,10)" \
  || bad "move: TN at the end '${end_mm:-none}' mm, commanded 20,0,10"
# After the end the safe stop ramps the torque to 0 over 50 frames before the amplifiers are
# disabled and the brakes hold: the plant sags a little under gravity (reported, loose bound).
mv_mm=$(field "$em" tn_move_mm)
near "${mv_mm:-x}" 3.0 && ok "move: the plant's TN moved $mv_mm mm (after the safe stop's torque ramp)" \
  || bad "move: plant TN displacement '${mv_mm:-none}' mm, commanded 20,0,10 ($em)"

# ---- ampfault
f=$(section ampfault)
final=$(grep '^state=' <<<"$f" | tail -1)
ff=$(field "$final" can_first_fault)
if grep -q 'amplifier 2 fault 0x2310 injected' <<<"$f" && [ "$(field "$final" state)" = fault ] &&
   [ "$(field "$final" cause)" = amplifier_fault ] && [ "$(field "$final" primitive)" = amplifier_fault ] &&
   [ "$(field "$final" amps)" = 0 ] && [ $(( ${ff:-0} & 4 )) = 4 ]; then
  ok "ampfault: controlled stop: fault/amplifier_fault/amplifier_fault, first fault bits $ff"
else
  bad "ampfault: final state: $final"
fi
# The fault is injected after SYNC 300; the move started at frame 60 (kCanSettleFrames), so 239
# Cartesian cycles ran before the fault's cycle: the stop must come within 3 servo cycles.
st=$(field "$final" step)
[ "${st:-0}" -ge 237 ] && [ "${st:-0}" -le 242 ] && ok "ampfault: stopped after $st Cartesian cycles (fault at 240)" \
  || bad "ampfault: stopped after ${st:-?} Cartesian cycles, expected 237..242"
# ---- uplink
u=$(section uplink)
final=$(grep '^state=' <<<"$u" | tail -1)
grep -q '^station rc=0' <<<"$u" && grep -q 'station: 2 of 2 results .* all as predicted' <<<"$u" \
  && ok "uplink: both results and cycle counts as predicted ($(grep -c '^station: command' <<<"$u") commands)" \
  || bad "uplink: station: $(grep -E '^station' <<<"$u" | tr '\n' ';')"
grep -q 'uplink: .* 2 primitives run, 2 results, 0 flushed' <<<"$u" && ok "uplink: the card ran both through its RemoteSite" \
  || bad "uplink: $(grep '^uplink:' <<<"$u" | tail -1)"
[ "$(field "$final" misses)" = 0 ] && [ -n "$final" ] && ok "uplink: 1 ms frames, no deadline miss" || bad "uplink: final state: $final"
cmd=$(grep '^task command ' <<<"$u" | tail -1)
cmax=$(awk '{print $6}' <<<"$cmd")
echo "uplink: $cmd"
[ -n "$cmax" ] && [ "$cmax" -le 300000 ] && ok "uplink: command task at most $cmax ns virtual (budget 300 us)" \
  || bad "uplink: command task max ${cmax:-?} ns > 300 us"
# ---- restart, resend: the card over CAN cut under a primitive from the station
same_q() {  # two "a,b,c,d,e,f" joint lists within 1e-5 rad (printed to 5 decimals)
  python3 -c "
import sys; a = [float(x) for x in '$1'.split(',')]; b = [float(x) for x in '$2'.split(',')]
sys.exit(0 if len(a) == 6 and len(b) == 6 and max(abs(x - y) for x, y in zip(a, b)) < 1e-5 else 1)" 2>/dev/null
}
for run in restart resend; do
  r=$(section $run)
  b1=$(sed -n '/^-- first card/,/^-- restarted card/p' <<<"$r")
  b2=$(sed -n '/^-- restarted card/,/^-- station/p' <<<"$r")
  em=$(sed -n '/^-- emulator/,$p' <<<"$r")
  e1=$(grep -oE 'session epoch [0-9a-f]+' <<<"$b1" | awk '{print $3}')
  e2=$(grep -oE 'session epoch [0-9a-f]+' <<<"$b2" | awk '{print $3}')
  mark=$(grep '^emu: mark' <<<"$em")
  first=$(grep '^emu: first SYNC after the mark' <<<"$em")
  endl=$(grep '^emu: syncs=' <<<"$em" | tail -1)
  me=$(field "$mark" enabled_syncs)
  [ -n "$e1" ] && [ -n "$e2" ] && [ "$e1" != "$e2" ] && grep -q '^station: command 1 running' <<<"$r" &&
    [ "${me:-0}" -ge 50 ] \
    && ok "$run: the card killed while command 1 moved the plant over CAN ($me SYNCs under torque), booted again with a new epoch ($e1 -> $e2)" \
    || bad "$run: epochs '${e1:-?}' '${e2:-?}', ${mark:-no mark}, $(grep '^station' <<<"$r" | head -2 | tr '\n' ';')"
  grep -q '^station: remote restarted: command 1 was cut short' <<<"$r" \
    && ok "$run: the station reports command 1 cut short by the restart" \
    || bad "$run: no cut-short report: $(grep '^station' <<<"$r" | tr '\n' ';')"
  # The restarted card's first frames disable every amplifier with zero torque before its first
  # SYNC: from that SYNC on no amplifier is enabled and none applies a torque.
  [ "$(field "$first" amplifiers_enabled)" = 0 ] && [ "$(field "$first" max_tau_nm)" = 0.000 ] \
    && ok "$run: at the restarted card's first SYNC no amplifier enabled, no torque" \
    || bad "$run: first SYNC after the restart: ${first:-none}"
  final=$(grep '^state=' <<<"$b2" | tail -1)
  [ "$(field "$final" misses)" = 0 ] && [ "${final:+x}" = x ] \
    && ok "$run: the restarted card (uplink and CAN, frame_plan::kCanUplink): no deadline miss" \
    || bad "$run: restarted card: ${final:-no status}"
  if [ $run = restart ]; then
    if grep -q '^station rc=6' <<<"$r" && grep -q '^station: command 1 not re-sent' <<<"$r" &&
       ! grep -q 're-sent after the restart' <<<"$r"; then
      ok "restart: the station does not re-send without --resend-after-restart (exit 6)"
    else
      bad "restart: $(grep '^station' <<<"$r" | tr '\n' ';')"
    fi
    st=$(grep '^station: card after the restart' <<<"$r")
    # (primitive= is the boot's warm-up of the command path: step=0 and "0 primitives run" say
    # that nothing ran on the arm; the one command is the station's status request.)
    cyc=$(field "$final" can_cycles)
    if [ "$(field "$final" state)" = idle ] && [ "$(field "$final" amps)" = 0 ] &&
       [ "$(field "$final" step)" = 0 ] && [ "$(field "$final" can_enabled_cycles)" = 0 ] &&
       [ "${cyc:-0}" -gt 0 ] && grep -q 'uplink: 1 commands .* 0 primitives run' <<<"$b2" &&
       grep -qE 'state idle, command 0,' <<<"$st"; then
      ok "restart: the card came back idle over CAN ($cyc SYNCs), amplifiers never enabled, no primitive run"
    else
      bad "restart: restarted card: $final; $(grep '^uplink: [0-9]' <<<"$b2"); ${st:-no status at the station}"
    fi
    mt=$(field "$mark" torque_syncs); et=$(field "$endl" torque_syncs)
    if [ -n "$mt" ] && [ "$mt" = "$et" ] && same_q "$(field "$mark" q)" "$(field "$endl" q_final)"; then
      ok "restart: the emulated plant got no SYNC under torque after the kill ($mt before), joints unchanged"
    else
      bad "restart: mark: ${mark:-none}; end: ${endl:-none}"
    fi
  else
    end_mm=$(grep -oE 'tn_end_mm=[-0-9.,]+' <<<"$b2" | cut -d= -f2)
    if grep -q '^station rc=0' <<<"$r" && grep -q 'command 1 re-sent after the restart' <<<"$r" &&
       grep -q '^station: command 1 result end_conditions_met .*(after the restart)' <<<"$r" &&
       grep -q 'uplink: 2 commands .* 1 primitives run, 1 results' <<<"$b2" &&
       [ "$(field "$final" amps)" = 0 ] && [ "$(field "$final" primitive)" = end_conditions_met ]; then
      ok "resend: with --resend-after-restart the restarted card runs command 1 to end_conditions_met"
    else
      bad "resend: $(grep '^station' <<<"$r" | tr '\n' ';') $(grep '^uplink: [0-9]' <<<"$b2"); $final"
    fi
    en=$(field "$final" can_enabled_cycles)
    if [ "${en:-0}" -ge 500 ] && near "${end_mm:-x}" 1.0; then
      ok "resend: through the CAN devices: amplifiers enabled $en cycles, TN moved $end_mm mm (encoders; commanded 20,0,10)"
    else
      bad "resend: enabled cycles ${en:-none}, TN ${end_mm:-none} mm; $final"
    fi
  fi
done
# ---- watchdog
w=$(section watchdog)
wl=$(grep '^emu: amplifier watchdog' <<<"$w")
wa=$(field "$wl" after_ms); we=$(field "$wl" enabled_syncs)
if [ "$(grep -c '^emu: amplifier watchdog' <<<"$w")" = 1 ] && [ "$(field "$wl" disabled)" = 6 ] &&
   [ "${we:-0}" -ge 50 ] && python3 -c "import sys; sys.exit(0 if 20 <= ${wa:-0} <= 25 else 1)"; then
  ok "watchdog: the dead card's six amplifiers disabled themselves $wa ms after its last command ($we SYNCs under torque before)"
else
  bad "watchdog: ${wl:-no watchdog line}"
fi
n=$(sed -n '/^== move$/,/^== watchdog$/p' <<<"$out" | grep -c '^emu: amplifier watchdog')
[ "$n" = 0 ] && ok "watchdog: none fired while a card was alive (move, ampfault)" || bad "watchdog: $n fired with a live card"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
