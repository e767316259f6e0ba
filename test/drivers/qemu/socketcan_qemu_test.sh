#!/usr/bin/env bash
# Real-kernel SocketCAN tests: boots Debian's generic amd64 kernel under qemu-system-x86_64 (TCG),
# with a busybox initramfs holding the static test program and can-utils, on vcan0..2:
#   1. the adapter's unit checks (classical + FD frames, filters, overflow counting, error frames)
#   2. a servo-cycle exchange: device emulators in a second process, the master in another
#   3. candump/canplayer interop: candump logs the exchange, canplayer replays the log
# Facts behind this: ../shared/notes/socketcan-under-qemu.md. The kernel .deb is fetched once
# (apt-get download) into a cache. timeout + one retry on a hung boot; clear message on failure.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
O=${GCMSC_BUILD_DIR:-$(dirname "${TEST_LOG_DIR:-$root/build/test-logs}")}
case "$O" in /*) ;; *) O="$root/$O" ;; esac
guest="$O/host/test/gcmsc-socketcan-guest"
fail() { echo "socketcan-qemu: FAILED: $*"; echo "0 passed, 1 failed"; exit 1; }
[ -x "$guest" ] || fail "guest program $guest not built (make O=... test builds it)"
for t in qemu-system-x86_64 busybox cpio xz dpkg-deb apt-get candump canplayer; do
  command -v "$t" >/dev/null || fail "'$t' missing: run make deps (mk/deps-can.txt lists the packages)"
done
cache=/var/cache/gcmsc-can
mkdir -p "$cache" 2>/dev/null && [ -w "$cache" ] || { cache="$O/qemu-can/cache"; mkdir -p "$cache"; }
work="$O/qemu-can"
mkdir -p "$work"

# ---- kernel: Debian's generic amd64 image (the cloud kernel has no CONFIG_CAN)
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
[ -n "$pkg" ] || fail "apt-cache cannot resolve linux-image-amd64 (apt-get update?)"
kdir="$cache/$pkg"
if [ ! -f "$kdir/vmlinux" ]; then
  deb=$(ls "$cache"/"${pkg}"_*.deb 2>/dev/null | head -1)
  if [ -z "$deb" ]; then
    (cd "$cache" && apt-get download "$pkg" >"$cache/download.log" 2>&1) || fail "apt-get download $pkg failed (see $cache/download.log)"
    deb=$(ls "$cache"/"${pkg}"_*.deb | head -1)
  fi
  rm -rf "$kdir.tmp" && mkdir -p "$kdir.tmp"
  dpkg-deb -x "$deb" "$kdir.tmp/x" || fail "dpkg-deb -x $deb failed"
  vmlinuz=$(ls "$kdir.tmp"/x/boot/vmlinuz-* | head -1)
  # The bzImage is XZ-compressed; decompressing it under TCG costs seconds. Boot the ELF inside.
  off=$(LC_ALL=C grep -obUaP '\xfd\x37\x7a\x58\x5a\x00' "$vmlinuz" | head -1 | cut -d: -f1)
  [ -n "$off" ] || fail "no XZ payload in $vmlinuz"
  tail -c +$((off + 1)) "$vmlinuz" | xz -dc 2>/dev/null >"$kdir.tmp/vmlinux"
  [ -s "$kdir.tmp/vmlinux" ] || fail "could not extract vmlinux from $vmlinuz"
  mkdir -p "$kdir.tmp/mods"
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    f=$(ls "$kdir.tmp"/x/lib/modules/*/kernel/$m* 2>/dev/null | head -1)
    [ -n "$f" ] || fail "module $m not in $pkg"
    case "$f" in *.xz) xz -dc "$f" >"$kdir.tmp/mods/$(basename "${m}")" ;; *) cp "$f" "$kdir.tmp/mods/" ;; esac
  done
  rm -rf "$kdir.tmp/x" "$kdir" && mv "$kdir.tmp" "$kdir"
fi

# ---- initramfs
ird="$work/initramfs"
rm -rf "$ird" && mkdir -p "$ird"/{bin,sbin,dev,proc,sys,tmp,lib,lib64,mods}
cp "$(command -v busybox)" "$ird/bin/busybox"
for a in sh mount insmod ip sleep cat echo poweroff grep wc kill head tail; do ln -s busybox "$ird/bin/$a"; done
cp "$kdir"/mods/*.ko "$ird/mods/"
cp "$guest" "$ird/bin/guest"
for t in candump canplayer; do
  cp "$(command -v $t)" "$ird/bin/"
  for l in $(ldd "$(command -v $t)" | grep -oE '/[^ ]+'); do mkdir -p "$ird$(dirname "$l")"; cp -L "$l" "$ird$l"; done
done
cat >"$ird/init" <<'INIT'
#!/bin/sh
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev 2>/dev/null
for m in can can-raw can-dev vcan; do insmod /mods/$m.ko || echo "insmod $m failed"; done
for i in 0 1 2; do ip link add dev vcan$i type vcan; ip link set vcan$i mtu 72; ip link set vcan$i up; done
ip link add dev vcan9 type vcan; ip link set vcan9 mtu 16; ip link set vcan9 up
echo "== unit"; /bin/guest tests; echo "stage unit rc=$?"
echo "== exchange"
candump -L -r 4194304 -T 3000 vcan0 vcan1 vcan2 > /tmp/exchange.log 2>/dev/null &
dump=$!
/bin/guest devices 200 > /tmp/devices.out 2>&1 &
dev=$!
sleep 1
/bin/guest master 200; echo "stage master rc=$?"
wait $dev; echo "stage devices rc=$?"; wait $dump
echo "== interop"
n=$(wc -l < /tmp/exchange.log)
echo "candump logged $n frames"
head -3 /tmp/exchange.log
# canplayer replays the log onto vcan0 (all three buses mapped to it) while candump listens.
candump -L -r 4194304 -T 3000 vcan0 > /tmp/replay.log 2>/dev/null &
dump=$!
sleep 1
canplayer -I /tmp/exchange.log vcan0=vcan0 vcan0=vcan1 vcan0=vcan2
wait $dump
m=$(wc -l < /tmp/replay.log)
fd=$(grep -c '##' /tmp/replay.log)
echo "canplayer replayed: $m frames, $fd FD"
if [ "$n" -gt 2000 ] && [ "$m" -eq "$n" ] && [ "$fd" -gt 0 ]; then echo "interop: 1 passed, 0 failed"; else echo "interop: 0 passed, 1 failed"; fi
echo "stage interop rc=0"
echo "GCMSC-GUEST-DONE"
poweroff -f
INIT
chmod +x "$ird/init"
(cd "$ird" && find . | cpio -o -H newc 2>/dev/null | gzip -1 >"$work/initrd.gz")

# ---- boot, one retry on a hung boot
log="$work/console.log"
for attempt in 1 2; do
  timeout 420 qemu-system-x86_64 -M q35 -accel tcg -cpu max -m 512 -smp 1 -nographic -no-reboot -net none \
    -kernel "$kdir/vmlinux" -initrd "$work/initrd.gz" -append "console=ttyS0 quiet panic=-1" >"$log" 2>&1 </dev/null
  grep -q GCMSC-GUEST-DONE "$log" && break
  echo "socketcan-qemu: attempt $attempt: no exit marker (hung or crashed boot); console in $log"
  tail -5 "$log"
  [ "$attempt" = 2 ] && fail "guest did not finish twice; see $log"
done
tr -d '\r' <"$log" | grep -vE '^\[ *[0-9]+\.[0-9]+\]' | sed -n '/== unit/,/GCMSC-GUEST-DONE/p'
# Every stage must have reported: its own "N passed, N failed" line (unit, exchange, interop) and
# its exit code (the devices stage has no line of its own: the master checks what it answered).
# A stage that crashed before printing fails the test.
out=$(tr -d '\r' <"$log")
pass=0; failn=0
for stage in "socketcan unit" "socketcan exchange" "interop"; do
  line=$(grep -oE "^$stage: [0-9]+ passed, [0-9]+ failed" <<<"$out" | tail -1)
  [ -n "$line" ] || { echo "FAIL stage '$stage' printed no result line"; failn=$((failn + 1)); continue; }
  read -r a _ b _ <<<"${line#*: }"
  pass=$((pass + a)); failn=$((failn + b))
done
for stage in unit master devices interop; do
  grep -qE "^stage $stage rc=0$" <<<"$out" ||
    { echo "FAIL guest stage $stage: $(grep -E "^stage $stage rc=" <<<"$out" || echo 'no exit code (crashed or hung)')"; failn=$((failn + 1)); }
done
echo "$pass passed, $failn failed"
[ "$failn" = 0 ]
