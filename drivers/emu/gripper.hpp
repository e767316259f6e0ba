// The gripper's emulator: a servoed parallel gripper (paper Sec. VII) speaking GRIP_RPDO1 /
// GRIP_TPDO1 (docs/can/protocol.md). Its local servo, once per SYNC:
//   position mode: the fingers move towards TargetWidth at Speed; an object between them stops
//     them at its width, where the force rises to at most ForceLimit (state holding);
//   grasp mode: the fingers close at Speed; on an object the force rises at kForceRateNs to
//     ForceLimit (state holding once reached), with nothing between them they close fully
//     (state closed empty);
//   hold mode: the fingers stay where they are with the force they have;
//   disable: drive off, the force drops to zero.
// Enabled (any mode but disable) it faults with EMCY 0x8250 after kRpdoTimeoutSyncs SYNCs
// without a command, as the amplifiers do; injectFault() enters the fault state with an EMCY of
// the given code (the drive switches off: no force); a FaultReset rising edge leaves it.
#pragma once

#include <cstdint>

#include "drivers/emu/devices.hpp"

namespace gcmsc::hostsim {

/// What is between the fingers (the plant's side).
struct GripperPlant {
  bool object = false;        ///< an object lies between the fingers
  double object_width_m = 0;  ///< its width along the finger axis [m]
};

class GripperEmu : public NodeEmu {
 public:
  static constexpr int kRpdoTimeoutSyncs = 3;
  static constexpr double kForceRateNPerS = 400.0;      ///< force build-up on contact [N/s]
  static constexpr double kAtWidthToleranceM = 0.0001;  ///< "at width" within 0.1 mm

  /// @param width_m the fingers' opening at power-up [m]
  GripperEmu(can::Bus& port, double width_m) noexcept;
  void step(std::int64_t now_ns, const GripperPlant& plant) noexcept;
  /// Enters the fault state and sends an EMCY with this error code (e.g. 0x2310 overcurrent).
  void injectFault(std::uint16_t error_code) noexcept;
  /// Puts the fingers at this opening (a simulated plant's start state) [m].
  void place(double width_m) noexcept;
  [[nodiscard]] double width() const noexcept { return width_m_; }
  [[nodiscard]] double force() const noexcept { return force_n_; }
  [[nodiscard]] std::uint8_t state() const noexcept { return state_; }
  /// The fingers hold an object with at least this fraction of the force limit (a grasp).
  [[nodiscard]] bool holding() const noexcept {
    return state_ == can::protocol::kGripStateHolding ||
           (state_ == can::protocol::kGripStateStopped && force_n_ > 0.0);
  }

 private:
  void onCommand(const can::GripperCommand& c) noexcept;
  void servo(const GripperPlant& plant) noexcept;
  can::GripperCommand latest_;
  bool have_command_ = false;
  bool prev_reset_ = false;
  int syncs_without_command_ = 0;
  double width_m_;
  double force_n_ = 0;
  std::uint8_t state_ = can::protocol::kGripStateDisabled;
  std::uint16_t pending_emcy_ = 0;
  bool emcy_pending_ = false;
};

}  // namespace gcmsc::hostsim
