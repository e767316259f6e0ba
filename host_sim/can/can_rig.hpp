// The whole simulated CAN side of host_sim in one object: the three buses of the layout, the
// controller's CanMaster and CanSupervisor on port 0 of each bus, the fourteen device
// emulators on their own ports, and the gripper's emulator and driver (bus 2, kGripperPort).
// gcmsc-sim (host_sim/plant) drives it once per servo cycle:
//
//   rig.beginCycle(t, plant_state);          // SYNC, devices sample and answer, master polls
//   const auto& m = rig.master();            // encoder, amplifier, F/T, HC samples for cycle k
//   can::FaultSet f = rig.faults();          // typed faults for cycle k
//   rig.endCycle(amp_cmds, hand_cmd);        // RPDOs; the bus runs to t + period
//   rig.actuation();                          // torques the amplifiers apply from the next SYNC
//
// Time is simulated: the buses advance in steps of kStepNs, and each device answers at the
// first step after a frame reaches it (device latency <= kStepNs). Steps in which no device can
// act (no frame completes on any bus, no RX queue holds a frame, no heartbeat is due) are
// skipped: the devices would do nothing in them, so the frames and their times are the same as
// when every step is taken, at a fraction of the cost (docs/performance.md). Each device port
// has an acceptance filter for the identifiers its emulator acts on, so a frame is queued only
// where it is used (setDeviceFilters; same frames at the same times).
#pragma once

#include <cstdint>

#include "drivers/devices/can_master.hpp"
#include "drivers/devices/gripper.hpp"
#include "drivers/emu/devices.hpp"
#include "drivers/emu/gripper.hpp"
#include "host_sim/can/sim_bus.hpp"

namespace gcmsc::hostsim {

class CanRig {
 public:
  static constexpr std::int64_t kPeriodNs = std::int64_t{can::protocol::kCyclePeriodUs} * 1000;
  static constexpr std::int64_t kSensorWindowNs = 600000;  ///< poll TPDOs this long after SYNC
  static constexpr std::int64_t kStepNs = 2000;

  explicit CanRig(const can::ForceCalibration& cal) noexcept;
  CanRig(const CanRig&) = delete;
  CanRig& operator=(const CanRig&) = delete;

  /// SYNC at t_ns, run the buses and devices to t_ns + kSensorWindowNs, poll, supervise.
  void beginCycle(std::int64_t t_ns, const CanPlantState& plant) noexcept;
  /// Send the commands of this cycle (and the gripper driver's command) and run to the end of
  /// the cycle.
  void endCycle(const can::AmplifierCommand (&amps)[6], const can::HandCommand& hand) noexcept;
  /// The gripper on bus 2 (port kGripperPort): its driver (command, status, faults), its
  /// emulator, and what lies between its fingers. Without a command it stays disabled.
  [[nodiscard]] can::GripperDriver& gripper() noexcept { return gripper_; }
  [[nodiscard]] GripperEmu& gripperEmu() noexcept { return gripper_emu_; }
  void setGripperPlant(const GripperPlant& g) noexcept { gripper_plant_ = g; }
  /// The gripper driver's faults of this cycle (after beginCycle).
  [[nodiscard]] std::uint32_t gripperFaults() const noexcept { return gripper_faults_; }

  [[nodiscard]] const can::CanMaster& master() const noexcept { return master_; }
  [[nodiscard]] const can::FaultSet& faults() const noexcept { return faults_; }
  [[nodiscard]] CanActuation actuation() const noexcept { return devices_.actuation(); }
  [[nodiscard]] SimBus& bus(int b) noexcept;
  [[nodiscard]] DeviceEmulators& devices() noexcept { return devices_; }
  /// Frames of every bus go to sink (the candump logger); nullptr to stop.
  void setSink(FrameSink* sink) noexcept;
  [[nodiscard]] std::int64_t now() const noexcept { return now_; }
  /// false: take every kStepNs step (the reference the skipping is tested against).
  void setSkipIdleSteps(bool skip) noexcept { skip_idle_ = skip; }
  /// true (the default): each device port's acceptance filter takes only the identifiers its
  /// emulator acts on; false: every port takes every frame (the reference for the filter test).
  void setDeviceFilters(bool on) noexcept;

 private:
  void runTo(std::int64_t t_ns) noexcept;
  SimBus buses_[can::protocol::kBusCount];
  can::Bus* master_ports_[can::protocol::kBusCount];
  can::Bus* enc_ports_[6];
  can::Bus* amp_ports_[6];
  SimPort*
      device_ports_[DeviceEmulators::kNodes];  ///< every device's port (RX pending => step next)
  DeviceEmulators devices_;
  GripperEmu gripper_emu_;
  GripperPlant gripper_plant_;
  can::CanMaster master_;
  can::GripperDriver gripper_;
  std::uint32_t gripper_faults_ = 0;
  can::CanSupervisor supervisor_;
  can::FaultSet faults_;
  CanPlantState plant_;
  std::int64_t now_ = 0;
  std::int64_t cycle_start_ = 0;
  bool skip_idle_ = true;
};

/// Port numbers on each bus: 0 = master; joints' encoders 1..3 and amplifiers 4..6 on buses
/// 0 and 1 (in joint order), F/T 1 and HC 2 on bus 2.
[[nodiscard]] int encoderPortOf(int joint) noexcept;
[[nodiscard]] int amplifierPortOf(int joint) noexcept;
inline constexpr int kForcePort = 1;
inline constexpr int kHandPort = 2;
inline constexpr int kGripperPort = 3;
/// The gripper's opening when the rig starts [m].
inline constexpr double kGripperStartWidthM = 0.07;

}  // namespace gcmsc::hostsim
