// The minor-frame plan of the arm controller: every task's period, phase, release offset,
// budget, deadline and states for the 1 ms frame, once. The card (board/linux), the firmware
// self-test (board/firmware), the WCET programs (tools/wcet) and the executive's tests build
// their task tables from these rows with task(): the bodies are theirs, the timing is this
// file's, so what the WCET harness measures is the card's table.
#pragma once

#include <cstdint>

#include "executive/executive.hpp"

namespace gcmsc::board::frame_plan {

/// One row of a task table without its body.
struct TaskTiming {
  const char* name;
  std::uint32_t period_frames;  ///< runs every period_frames minor frames
  std::uint32_t phase_frames;   ///< ... in the frames where frame % period_frames == phase_frames
  std::uint32_t offset_ns;      ///< release offset from the minor frame's start [ns]
  std::uint32_t budget_ns;      ///< execution-time budget [ns]
  std::uint32_t deadline_ns;    ///< must finish by frame start + deadline_ns [ns]
  std::uint8_t states;          ///< bitmask of stateBit(): the states the task runs in
};

/// The row with its body and context.
constexpr TaskSpec task(const TaskTiming& t, void (*fn)(void*), void* ctx) {
  return TaskSpec{t.name,      t.period_frames, t.phase_frames, t.offset_ns,
                  t.budget_ns, t.deadline_ns,   t.states,       fn,
                  ctx};
}

inline constexpr std::uint32_t kUs = 1000;
inline constexpr std::uint8_t kRunningOnly = stateBit(ExecState::kRunning);

/// The arm on a perfect plant: the servo and the primitive's Cartesian cycle every frame, the
/// command task every frame, telemetry every 10 frames, housekeeping every 100 frames in its own
/// phase.
struct ArmPlan {
  TaskTiming servo, cartesian, command, telemetry, housekeeping;
};

/// gcmsc-board without --can, the firmware self-test, the WCET programs.
inline constexpr ArmPlan kPlain{
    {"servo", 1, 0, 0, 150 * kUs, 200 * kUs, kActiveStates},
    {"cartesian", 1, 0, 200 * kUs, 400 * kUs, 700 * kUs, kRunningOnly},
    {"command", 1, 0, 700 * kUs, 50 * kUs, 800 * kUs, kAlwaysStates},
    {"telemetry", 10, 0, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates},
    {"housekeeping", 100, 5, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates},
};

/// gcmsc-board --uplink: the command task serves the uplink's remote site. Its work per frame
/// is bounded by design (at most one datagram, one MAC verify, one parameter-set decode or
/// start, two MAC'd frames: core/uplink/remote_site.hpp) and counted in aarch64 instructions by
/// test/board/uplink_a64_insn_test.sh (at most 150,000), so it gets 300 us, which needs 0.5
/// instructions/ns (a Cortex-A53 at 1.2 GHz retires more). The Cartesian task's budget shrinks
/// to 300 us for it.
inline constexpr ArmPlan kUplink{
    kPlain.servo,
    {"cartesian", 1, 0, 200 * kUs, 300 * kUs, 500 * kUs, kRunningOnly},
    {"command", 1, 0, 500 * kUs, 300 * kUs, 800 * kUs, kAlwaysStates},
    kPlain.telemetry,
    kPlain.housekeeping,
};

/// gcmsc-board --can: SYNC at the frame start, the servo after a 450 us sensor window (the
/// devices answer within it; host_sim's CanRig polls at 600 us), the Cartesian cycle right after
/// it. The servo task's budget holds its socket calls (drain three buses, eight RPDOs: six
/// amplifiers, the hand controller, the gripper) and the gripper command's step on an emulated
/// Cortex-A53 including the kernel's CAN stack.
struct CanArmPlan {
  TaskTiming sync, servo, cartesian, command, telemetry, housekeeping;
};
inline constexpr CanArmPlan kCan{
    {"sync", 1, 0, 0, 60 * kUs, 100 * kUs, kAlwaysStates},
    {"servo", 1, 0, 450 * kUs, 250 * kUs, 750 * kUs, kAlwaysStates},
    {"cartesian", 1, 0, 750 * kUs, 150 * kUs, 920 * kUs, kRunningOnly},
    {"command", 1, 0, 920 * kUs, 20 * kUs, 950 * kUs, kAlwaysStates},
    {"telemetry", 10, 0, 950 * kUs, 25 * kUs, 1000 * kUs, kAlwaysStates},
    {"housekeeping", 100, 5, 950 * kUs, 25 * kUs, 1000 * kUs, kAlwaysStates},
};

/// gcmsc-board --can with --uplink: the arm over CAN with the uplink's remote site in the command
/// task. The command task takes the uplink's 300 us (kUplink) in the sensor window, between the
/// SYNC and the servo: the devices answer on their own buses meanwhile and the controller's
/// receive queues hold their PDOs until the servo drains them at 450 us. The other rows are
/// kCan's.
inline constexpr CanArmPlan kCanUplink{
    kCan.sync,      kCan.servo,
    kCan.cartesian, {"command", 1, 0, 100 * kUs, 300 * kUs, 430 * kUs, kAlwaysStates},
    kCan.telemetry, kCan.housekeeping,
};

/// The firmware's CAN self-test through the in-memory loopback (board/firmware/can_selftest.cpp):
/// SYNC, the device emulators at the far end answering, then the servo on their answers.
struct LoopbackPlan {
  TaskTiming sync, devices, servo;
};
inline constexpr LoopbackPlan kLoopback{
    {"sync", 1, 0, 0, 100 * kUs, 200 * kUs, kAlwaysStates},
    {"devices", 1, 0, 200 * kUs, 300 * kUs, 600 * kUs, kAlwaysStates},
    {"servo", 1, 0, 600 * kUs, 300 * kUs, 950 * kUs, kAlwaysStates},
};

/// host_sim's executive (host_sim/sim/runner.cpp): one task per frame, the whole simulated servo
/// cycle (plant, devices, servo and the primitive), given the whole frame.
inline constexpr TaskTiming kSimServo{"servo", 1, 0, 0, 1000 * kUs, 1000 * kUs, kAlwaysStates};

}  // namespace gcmsc::board::frame_plan
