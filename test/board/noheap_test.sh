#!/usr/bin/env bash
# Shows that both halves of the no-heap/no-exceptions proof catch a planted violation, for both
# targets, and that the real images pass:
#  1. a planted `new` (the pointer escapes, so GCC cannot elide it) fails the wrapped link;
#  2. the same object linked without the wraps is flagged by mk/check_noheap.sh (nm);
#  3. the real firmware ELF and the card's project objects pass the nm check.
# The symbol lists are mk/cross-rules.mk's, exported by make; the test fails without them (run
# it through make, or first: eval "$(make -s noheap-env)").
# Prints "N passed, N failed".
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
cd "$here"
B=${GCMSC_BUILD:-build}
. "$here/test/lib/noheap.sh"
need_lists NOHEAP_C_SYMS NOHEAP_EXC_SYMS NOHEAP_NEW_SYMS_A64 NOHEAP_NEW_SYMS_CM7
wrap() { local s out=""; for s in "$@"; do out+=",--wrap=$s"; done; echo "-Wl${out}"; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }

cat >"$tmp/planted.cpp" <<'CPP'
// A heap allocation whose pointer escapes through a volatile global.
int* volatile g_escape;
int main() { g_escape = new int(42); return *g_escape == 42 ? 0 : 1; }
extern "C" void Reset_Handler() { main(); for (;;) {} }
CPP
CM7_ARCH="-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
# shellcheck disable=SC2086
arm-none-eabi-g++ $CM7_ARCH -O2 -fno-exceptions -fno-rtti -c "$tmp/planted.cpp" -o "$tmp/p_cm7.o"
# shellcheck disable=SC2086
if arm-none-eabi-g++ $CM7_ARCH -nostartfiles --specs=nano.specs -T board/firmware/mps2_an500.ld \
   $(wrap $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_CM7) -o "$tmp/p_cm7.elf" "$tmp/p_cm7.o" \
   >"$tmp/link.log" 2>&1; then
  bad "cortex-m7: wrapped link of a planted new succeeded"
elif grep -q "undefined reference to \`__wrap_" "$tmp/link.log"; then
  ok "cortex-m7: wrapped link fails on a planted new ($(grep -o "__wrap_[A-Za-z_0-9]*" "$tmp/link.log" | sort -u | tr '\n' ' '))"
else
  bad "cortex-m7: link failed for another reason"; cat "$tmp/link.log"
fi
# shellcheck disable=SC2086
arm-none-eabi-g++ $CM7_ARCH -nostartfiles --specs=nano.specs --specs=nosys.specs \
  -T board/firmware/mps2_an500.ld -Wl,--defsym=end=__bss_end -o "$tmp/p_cm7_nowrap.elf" "$tmp/p_cm7.o" >"$tmp/link2.log" 2>&1 \
  || { bad "cortex-m7: unwrapped link failed"; cat "$tmp/link2.log"; }
# shellcheck disable=SC2086
out=$(bash mk/check_noheap.sh --nm arm-none-eabi-nm "$tmp/p_cm7_nowrap.elf" \
      $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_CM7 2>&1); rc=$?
if [ "$rc" = 1 ]; then  # 1 = forbidden symbols found (2 would be a usage or file error)
  ok "cortex-m7: nm check flags the planted ELF: ${out#*holds: }"
else
  bad "cortex-m7: nm check did not flag the planted ELF (rc=$rc): $out"
fi

aarch64-linux-gnu-g++ -O2 -fno-exceptions -fno-rtti -c "$tmp/planted.cpp" -o "$tmp/p_a64.o"
# shellcheck disable=SC2086
if aarch64-linux-gnu-g++ -static $(wrap $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_A64) -o "$tmp/p_a64" \
   "$tmp/p_a64.o" >"$tmp/link3.log" 2>&1; then
  bad "aarch64: wrapped link of a planted new succeeded"
elif grep -q "undefined reference to \`__wrap__Znwm" "$tmp/link3.log"; then
  ok "aarch64: wrapped link fails on a planted new"
else
  bad "aarch64: link failed for another reason"; cat "$tmp/link3.log"
fi
# shellcheck disable=SC2086
out=$(bash mk/check_noheap.sh --nm aarch64-linux-gnu-nm "$tmp/p_a64.o" \
      $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_A64 2>&1); rc=$?
if [ "$rc" = 1 ]; then
  ok "aarch64: nm check flags the planted object: ${out#*holds: }"
else
  bad "aarch64: nm check did not flag the planted object (rc=$rc): $out"
fi
# A planted malloc in C style is caught too (newlib's _malloc_r path on the firmware).
printf '#include <cstdlib>\nvoid* volatile g;\nint main(){ g = std::malloc(8); return 0; }\nextern "C" void Reset_Handler(){ main(); for(;;){} }\n' >"$tmp/m.cpp"
# shellcheck disable=SC2086
arm-none-eabi-g++ $CM7_ARCH -O2 -fno-exceptions -c "$tmp/m.cpp" -o "$tmp/m.o"
# shellcheck disable=SC2086
if arm-none-eabi-g++ $CM7_ARCH -nostartfiles --specs=nano.specs -T board/firmware/mps2_an500.ld \
   $(wrap $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_CM7) -o "$tmp/m.elf" "$tmp/m.o" >"$tmp/link4.log" 2>&1; then
  bad "cortex-m7: wrapped link of a planted malloc succeeded"
elif grep -qE "undefined reference to \`__wrap_(_)?malloc(_r)?'" "$tmp/link4.log"; then
  ok "cortex-m7: wrapped link fails on a planted malloc ($(grep -oE "__wrap_[A-Za-z_0-9]*" "$tmp/link4.log" | sort -u | tr '\n' ' '))"
else
  bad "cortex-m7: link of a planted malloc failed for another reason"; cat "$tmp/link4.log"
fi

# The real images.
fw=$B/cortex-m7/bin/gcmsc-fw-selftest.elf
# shellcheck disable=SC2086
if [ -f "$fw" ] && bash mk/check_noheap.sh --nm arm-none-eabi-nm "$fw" \
   $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_CM7 >/dev/null; then
  ok "cortex-m7: the firmware ELF has none of the symbols"
else
  bad "cortex-m7: the firmware ELF $fw is missing or holds a forbidden symbol"
fi
# Every project object the card links (its own objects, and whole archives of every library
# but core, whose objects enter as the link needs them): the relocatable link the build makes
# for its own check (board/linux/module.mk), checked here again.
a64rel=$B/aarch64/noheap/board-objs.o
if [ -f "$a64rel" ]; then
  # shellcheck disable=SC2086
  if bash mk/check_noheap.sh --nm aarch64-linux-gnu-nm "$a64rel" \
     $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_A64 >/dev/null; then
    ok "aarch64: the card's objects reference none of the symbols"
  else
    bad "aarch64: the card's objects reference a forbidden symbol"
    bash mk/check_noheap.sh --nm aarch64-linux-gnu-nm "$a64rel" \
      $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_NEW_SYMS_A64
  fi
else
  bad "aarch64: no $a64rel (run make cross)"
fi
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
