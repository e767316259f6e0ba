// The card's arm over CAN: the three SocketCAN buses of the layout (docs/can/protocol.md), the
// drivers' CanMaster (SYNC producer, PDO consumer) and CanSupervisor (typed faults), and the
// amplifier commands with the CiA 402 enable sequence. gcmsc-board's servo tasks call it once
// per minor frame (board/linux/can_tasks.cpp):
//
//   sync(t)            task "sync" at the frame start: SYNC k on every bus
//   sense(t, faults)   task "servo" after the sensor window: drain, decode, supervise cycle k
//   command(tau, on)   the same task: amplifier RPDOs (enable sequence or shutdown), the
//                      hand-controller RPDO and the gripper RPDO, applied by the devices at
//                      SYNC k+1
//
// The gripper command (executive/gripper_command.hpp) is stepped in sense() on the gripper's
// status and faults of the cycle; its output is the gripper RPDO command() sends.
//
// Time given to the drivers is the protocol time of the SYNC schedule (frame number x 1 ms), not
// the wall clock: on the card they are the same; when the frame is stretched (--frame-us under
// qemu TCG) the heartbeat and EMCY timers stay in cycles of the protocol. No heap: everything
// lives in the one static instance main.cpp owns.
#pragma once

#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "drivers/devices/can_master.hpp"
#include "drivers/devices/gripper.hpp"
#include "executive/gripper_command.hpp"
#include "drivers/socketcan/socketcan_bus.hpp"

namespace gcmsc::board {

/// The F/T calibration of the card's sensor: can::exampleForceCalibration (drivers/devices),
/// the same the device emulator program (test/board/emu/) inverts to make gauge counts.
inline can::ForceCalibration cardForceCalibration() noexcept {
  return can::exampleForceCalibration();
}

/// Per-run counts of the CAN side, for the status line.
struct CanArmCounters {
  std::uint32_t cycles = 0;          ///< SYNCs sent (sync() calls)
  std::uint32_t fault_cycles = 0;    ///< cycles with any typed fault
  std::uint32_t first_fault = 0;     ///< FaultSet bits of the first faulty cycle (0: none)
  std::uint32_t enabled_cycles = 0;  ///< cycles in which all six amplifiers reported enabled
};

class CanArm {
 public:
  CanArm() noexcept;
  CanArm(const CanArm&) = delete;
  CanArm& operator=(const CanArm&) = delete;

  /// Opens bus b on ifnames[b] (CAN FD, MTU 72). Prints the failing interface; false on error.
  bool open(const char* const (&ifnames)[can::protocol::kBusCount]) noexcept;
  [[nodiscard]] bool isOpen() const noexcept { return open_; }

  /// SYNC of this cycle on every bus. @param t_ns protocol time [ns]
  void sync(std::int64_t t_ns) noexcept;
  /// Drains every bus and supervises the cycle; the faults of this cycle. @param t_ns [ns]
  [[nodiscard]] const can::FaultSet& sense(std::int64_t t_ns) noexcept;
  /// Encoder angles of this cycle [rad].
  [[nodiscard]] JointVec<6> jointAngles() const noexcept;
  /// The calibrated wrench of this cycle in SENSOR [N, N m].
  [[nodiscard]] Vec6 wrench() const noexcept;
  [[nodiscard]] bool wrenchValid() const noexcept;
  /// Sends the RPDOs: with `enable` the CiA 402 enable sequence (from each statusword) and the
  /// torques (clamped to +-kTorqueLimitNm); without it Shutdown and zero torque.
  void command(const JointVec<6>& tau, bool enable) noexcept;
  /// The card's first frames at boot, before its first SYNC: every amplifier commanded disabled
  /// with zero torque. An amplifier left enabled by a card that died (power loss, reset) holds
  /// its last torque command; this takes effect before the SYNC that would apply it again. The
  /// frames carry SYNC counter 240, the cycle before SYNC 1 (the first beginCycle sends 1).
  void disableAmplifiers() noexcept {
    master_.observeSync(can::protocol::kSyncCounterOverflow);
    command(JointVec<6>::Zero(), false);
  }
  /// True when all six amplifiers report Operation enabled.
  [[nodiscard]] bool allEnabled() const noexcept;
  /// True when no amplifier reports a fault and every one is disabled (safe-start check).
  [[nodiscard]] bool allDisabledNoFault() const noexcept;

  /// Starts a gripper command (checked whole first; a bad request changes nothing).
  [[nodiscard]] GripperRequestError startGripper(const GripperRequest& r) noexcept {
    return grip_cmd_.start(r);
  }
  [[nodiscard]] const GripperCommand& gripperCommand() const noexcept { return grip_cmd_; }
  [[nodiscard]] std::uint32_t gripperFaults() const noexcept { return grip_faults_; }

  [[nodiscard]] const can::CanMaster& master() const noexcept { return master_; }
  [[nodiscard]] const can::FaultSet& faults() const noexcept { return faults_; }
  [[nodiscard]] const CanArmCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::uint32_t txFrames() const noexcept;
  [[nodiscard]] std::uint32_t rxFrames() const noexcept;

  /// Largest torque the card commands [N m] (inside TargetTorque's wire range).
  static constexpr double kTorqueLimitNm = 300.0;

 private:
  can::SocketCanBus buses_[can::protocol::kBusCount];
  can::Bus* const ports_[can::protocol::kBusCount];
  can::CanMaster master_;
  can::CanSupervisor supervisor_;
  can::FaultSet faults_;
  can::GripperDriver gripper_;
  GripperCommand grip_cmd_;
  std::uint32_t grip_faults_ = 0;
  CanArmCounters counters_;
  bool open_ = false;
};

}  // namespace gcmsc::board
