#!/usr/bin/env bash
# Runs the Cortex-M7 self-test image (make firmware) on qemu-system-arm -M mps2-an500 with a
# deterministic instruction clock (-icount shift=0,sleep=off) and checks the semihosting exit code:
#   plain run     -> 0 and "self-test: PASS" (kinematics within 1e-12 of the host; the executive
#                    ran 200 frames of servo + Gcmsc::step on the all-sources scenario, every
#                    q_cmd within 1e-9 rad of the host's and every result code equal; orderly
#                    safe stop into idle)
#   "perturb"     -> 1 (one expected value moved by 1e-9: the comparison can fail)
#   "miss"        -> 2, a deadline miss by the Cartesian task, and the primitive ended with
#                    deadline_missed (the stop path works on target)
#   plain run, CAN  -> "can: ok": the executive's CAN tasks (SYNC, device answers, drain +
#                    supervise + servo + RPDOs) through the firmware's loopback CAN port (mps2 has
#                    no CAN controller), amplifiers enabled over CAN, encoders and wrench as sent
#   "canmute"     -> 5 (amplifier 2's emulator silent: never all enabled, typed faults)
#   plain run, door -> "door: ok": door_open_auto's first 300 Cartesian cycles on inputs
#                    recorded from host_sim (MuJoCo, 1 ms), every q_cmd within 1e-9 rad of
#                    host_sim's, every result code equal and every servo torque within 1e-6 N m
#                    of the host build of core's
#   "doorgain"    -> 6 (one force gain 1 % off: the comparison can fail)
#   "doortau"     -> 6 (one expected servo torque moved by 1e-5 N m: the torque check can fail)
#   plain run, gripper -> "gripper: ok": the gripper command on its driver through the loopback,
#                    the gripper emulator at the far end: closed_on_object at 30 mm and 20 N, and
#                    an injected EMCY 0x2310 ends a close with gripper_fault and a hold
#   "gripfault"   -> 7 (no fault injected: the fault check can fail)
# Prints "N passed, N failed".
set -u
elf=${GCMSC_BUILD:-build}/cortex-m7/bin/gcmsc-fw-selftest.elf
pass=0; fail=0
check() {  # name, expected rc, grep pattern, qemu -append text[, second pattern]
  local name=$1 want=$2 pat=$3 arg=$4 pat2=${5:-.} out rc
  out=$(timeout 60 qemu-system-arm -M mps2-an500 -nographic -semihosting -monitor none \
        -icount shift=0,sleep=off -kernel "$elf" -append "$arg" 2>&1 </dev/null); rc=$?
  if [ "$rc" = "$want" ] && grep -qE "$pat" <<<"$out" && grep -qE "$pat2" <<<"$out"; then
    pass=$((pass + 1)); echo "ok   $name (rc=$rc)"
  else
    fail=$((fail + 1)); echo "FAIL $name: rc=$rc (want $want), pattern '$pat'"; echo "$out" | tail -15
  fi
  [ "$name" = selftest ] && echo "$out"
}
if [ ! -f "$elf" ]; then echo "no $elf (run make firmware)"; echo "0 passed, 1 failed"; exit 1; fi
file "$elf" | grep -q 'ARM, EABI5' || { echo "$elf is not an ARM ELF"; echo "0 passed, 1 failed"; exit 1; }
check selftest 0 'self-test: PASS' "" 'gripper: ok'
check perturbed-expectation 1 'kinematics: FAIL' "perturb"
check planted-deadline-miss 2 'deadline missed by task 1' "miss" 'primitive: deadline_missed after 50 '
check planted-can-mute 5 'can: FAIL' "canmute" 'amplifiers enabled at frame 0,'
check planted-door-gain 6 'door: FAIL' "doorgain"
check planted-door-torque 6 'door: FAIL' "doortau" 'servo torques differ from cycle 150'
check planted-gripper-no-fault 7 'gripper: FAIL' "gripfault" 'closed_on_object at 30.00 mm'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
