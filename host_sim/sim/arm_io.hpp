// How the runner reaches the simulated arm's sensors and amplifiers: directly (the plant's
// outputs copied into the core's inputs, the servo torques straight to the plant) or over the
// simulated CAN buses (host_sim/can CanRig: device emulators -> buses -> CanMaster, torque
// RPDOs -> amplifier emulators -> plant; CiA 402 cyclic synchronous torque: a command sent in
// cycle k is applied from SYNC k+1, one servo period later than on the direct path).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/gcmsc/gcmsc.hpp"
#include "drivers/devices/can_master.hpp"
#include "host_sim/plant/arm_plant.hpp"

namespace gcmsc::hostsim {
class CanRig;
}

namespace gcmsc::sim {

/// One servo cycle's sensor samples.
struct Sample {
  JointVec<6> q = JointVec<6>::Zero();
  Vec6 ft = Vec6::Zero();
  bool ft_ok = false;
  double ft_age = 0.0;
  JointVec<6> hand = JointVec<6>::Zero();
  bool hand_ok = false;
  double hand_age = 0.0;
  std::uint8_t hand_buttons = 0;  ///< the hand controller's buttons (can::protocol::kHandButton*)
};

class ArmIo {
 public:
  virtual ~ArmIo() = default;
  /// The sensors of one servo cycle, the operator's hand controller at hand_q [rad] with
  /// hand_buttons pressed. CAN path: SYNC, the devices sample the plant, the drivers decode.
  virtual void sense(const JointVec<6>& hand_q, std::uint8_t hand_buttons, Sample& smp) = 0;
  /// The torque commands of this cycle [N m] and the hand controller's force-reflection torques
  /// [N m] (reflect: enabled); returns the torques applied to the plant. CAN path: RPDOs to the
  /// amplifiers (enable sequence in the controlword) and to the hand controller, the bus runs
  /// to the next SYNC.
  virtual JointVec<6> command(const JointVec<6>& tau, const JointVec<6>& hand_torque,
                              bool reflect) = 0;
  /// The force-reflection torques the hand controller applies to the operator's hand now [N m]
  /// (CAN path: while its RPDO is fresh, enabled and the dead-man switch held).
  [[nodiscard]] virtual JointVec<6> handTorques() const = 0;
  /// The measured joints a primitive starts from [rad].
  [[nodiscard]] virtual JointVec<6> joints() const = 0;
  /// Every device is enabled (the direct path: always).
  [[nodiscard]] virtual bool devicesReady() const = 0;
  /// The bus supervisor's typed faults of this cycle (the direct path: none).
  [[nodiscard]] virtual const can::FaultSet& busFaults() const = 0;
  /// Servo cycles on the bus so far (one SYNC per bus each; the direct path: 0).
  [[nodiscard]] virtual std::uint32_t busCycles() const = 0;
  /// Closes the candump log; the frames written to it.
  virtual unsigned long closeLog() = 0;
  /// The CAN rig (its gripper device); nullptr on the direct path.
  [[nodiscard]] virtual hostsim::CanRig* rig() { return nullptr; }
};

/// The direct path on plant.
std::unique_ptr<ArmIo> makeDirectArmIo(ArmPlant& plant);

/// The CAN path on plant; can_log: candump log of every frame ("": none). on_tick: called every
/// servo cycle before the SYNC with the plant time [s]. Null with *error set when the log
/// cannot be written.
std::unique_ptr<ArmIo> makeCanArmIo(ArmPlant& plant, const std::string& can_log,
                                    std::function<void(hostsim::CanRig&, double t)> on_tick,
                                    std::string* error);

}  // namespace gcmsc::sim
