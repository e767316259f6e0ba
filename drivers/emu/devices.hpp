// Device emulators: the joint encoders, amplifiers (CiA 402 cyclic synchronous torque), wrist
// F/T sensor and hand controller, speaking the GCMSC CAN protocol from a plant-state struct
// (STYLE.md rule 3). Each device is its own CAN node with its own bus port.
//
// API for the plant (host_sim/plant, gcmsc-sim): fill CanPlantState each step, call step() of
// every emulator (DeviceEmulators::step does all), read CanActuation for the torques the
// amplifiers apply and the force reflection the hand controller applies.
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/devices/can_master.hpp"
#include "drivers/devices/codec.hpp"

namespace gcmsc::hostsim {

/// What the devices measure: the plant's state at the SYNC instant.
struct CanPlantState {
  double q[6] = {};              ///< joint angles [rad]
  double qd[6] = {};             ///< joint rates [rad/s]
  double wrench_sensor[6] = {};  ///< wrench at the F/T sensor, sensor frame [N, N m]
  double hc_q[6] = {};           ///< hand-controller joint angles [rad]
  bool hc_dead_man = true;       ///< operator holds the dead-man switch
  std::uint8_t hc_buttons = 0;
};

/// What the devices apply to the plant.
struct CanActuation {
  double joint_torque_nm[6] = {};  ///< torque each amplifier applies now (0 unless enabled)
  bool amp_enabled[6] = {};
  double hc_torque_nm[6] = {};  ///< force-reflection torques at the hand controller
  bool hc_enabled = false;
};

/// Fault switches every emulator has (for fault-injection tests).
struct NodeFaults {
  bool mute = false;          ///< sends nothing (dead node)
  bool no_heartbeat = false;  ///< PDOs but no heartbeat
  int counter_offset = 0;     ///< PDO carries SYNC counter + offset (stale data)
  bool invalid = false;       ///< device flags its value invalid (encoder PosValid=0, error bits)
  bool frozen = false;        ///< repeats the PDO it sent when frozen was set (value and counter)
  bool not_operational = false;  ///< heartbeats report NMT pre-operational
  std::uint16_t emcy = 0;        ///< non-zero: sends one EMCY with this error code
};

class NodeEmu {
 public:
  NodeFaults faults;
  [[nodiscard]] std::uint32_t node() const noexcept { return node_; }
  [[nodiscard]] std::uint32_t syncsSeen() const noexcept { return syncs_; }
  /// Earliest step() time at which this node sends a heartbeat (INT64_MAX: none while muted).
  /// With an empty RX queue and now < heartbeatDueNs(), step() does nothing.
  [[nodiscard]] std::int64_t heartbeatDueNs() const noexcept;

 protected:
  NodeEmu(can::Bus& port, std::uint32_t node) noexcept : port_(&port), node_(node) {}
  /// Heartbeat when due; returns the counter to put in a PDO.
  void heartbeat(std::int64_t now_ns) noexcept;
  [[nodiscard]] std::uint8_t pdoCounter(std::uint8_t sync) const noexcept;
  void send(const can::Frame& f) noexcept;
  /// An EMCY with this error code (error register 1, or 0 for the 0x0000 error reset).
  void sendEmcy(std::uint16_t code) noexcept;
  /// A process data object: sent as is, or while faults.frozen the one sent before (the first
  /// PDO after frozen was set is kept).
  void sendPdo(const can::Frame& f) noexcept;
  can::Bus* port_;
  std::uint32_t node_;
  std::int64_t next_hb_ns_ = 0;
  std::uint32_t syncs_ = 0;
  can::Frame frozen_pdo_{};
  bool have_frozen_pdo_ = false;
  bool emcy_sent_ = false;
};

class EncoderEmu : public NodeEmu {
 public:
  EncoderEmu(can::Bus& port, int joint) noexcept;
  void step(std::int64_t now_ns, const CanPlantState& plant) noexcept;

 private:
  int joint_;
};

class AmplifierEmu : public NodeEmu {
 public:
  enum class State : std::uint8_t {
    kSwitchOnDisabled,
    kReadyToSwitchOn,
    kSwitchedOn,
    kOperationEnabled,
    kFault
  };
  static constexpr double kTorqueLimitNm = 300.0;  ///< peak torque the amplifier applies
  static constexpr double kTorquePerAmp = 2.0;     ///< joint-side torque constant [N m/A]
  static constexpr int kRpdoTimeoutSyncs = 3;      ///< missing RPDOs before the fault 0x8250

  AmplifierEmu(can::Bus& port, int joint) noexcept;
  void step(std::int64_t now_ns, const CanPlantState& plant) noexcept;
  /// Enters the fault state and sends an EMCY with this CiA 402 error code (e.g. 0x2310).
  void injectFault(std::uint16_t error_code) noexcept;
  [[nodiscard]] State state() const noexcept { return state_; }
  [[nodiscard]] double appliedTorque() const noexcept { return applied_nm_; }

  /// The command watchdog in time, as a real amplifier's: the RPDO timeout above counts SYNCs,
  /// so an amplifier whose master died (no SYNC, no RPDO) would hold its last torque for ever.
  /// timeout_ns > 0 arms it, 0 (the default) disarms it. Nothing calls watchdog() unless its
  /// user does (gcmsc-can-emu does; host_sim's rig and the firmware self-test do not).
  void setCommandWatchdog(std::int64_t timeout_ns) noexcept { wd_timeout_ns_ = timeout_ns; }
  /// Checks the watchdog at now_ns of the caller's own clock (not the SYNC schedule), as often
  /// as the caller likes; an RPDO received by step() since the previous call restarts it. In
  /// Operation enabled with no RPDO for longer than the timeout the amplifier disables itself
  /// (CiA 402 abort-connection reaction "disable voltage"): Switch on disabled, zero torque, no
  /// latched fault, so a master starts its enable sequence from there. True at the call that
  /// disables.
  bool watchdog(std::int64_t now_ns) noexcept;
  /// The caller's time of the last RPDO the watchdog saw [ns], and how often it disabled.
  [[nodiscard]] std::int64_t lastCommandNs() const noexcept { return wd_last_ns_; }
  [[nodiscard]] std::uint32_t watchdogTrips() const noexcept { return wd_trips_; }
  [[nodiscard]] std::uint16_t statusword() const noexcept;

 private:
  void onCommand(const can::AmplifierCommand& c) noexcept;
  void enterFault(std::uint16_t code) noexcept;
  int joint_;
  State state_ = State::kSwitchOnDisabled;
  can::AmplifierCommand latest_;
  bool have_command_ = false;
  int syncs_without_command_ = 0;
  std::uint16_t prev_cw_ = 0;
  double applied_nm_ = 0;
  std::int8_t mode_ = 0;
  std::uint16_t pending_emcy_ = 0;
  bool emcy_pending_ = false;
  std::uint32_t commands_ = 0;  // RPDOs received
  std::uint32_t wd_seen_ = 0;   // commands_ at the watchdog's previous call
  std::int64_t wd_timeout_ns_ = 0;
  std::int64_t wd_last_ns_ = 0;
  bool wd_started_ = false;
  std::uint32_t wd_trips_ = 0;
};

class ForceSensorEmu : public NodeEmu {
 public:
  /// @param cal the calibration the driver uses; the emulator inverts it to make counts
  ForceSensorEmu(can::Bus& port, const can::ForceCalibration& cal) noexcept;
  void step(std::int64_t now_ns, const CanPlantState& plant) noexcept;
  /// Added to the wrench of every sample while set (a spike, for fault injection) [N, N m].
  double spike[6] = {};

 private:
  double inv_[6][6] = {};
  double bias_[6] = {};
};

class HandControllerEmu : public NodeEmu {
 public:
  static constexpr int kRpdoTimeoutSyncs = 3;
  explicit HandControllerEmu(can::Bus& port) noexcept;
  void step(std::int64_t now_ns, const CanPlantState& plant) noexcept;
  [[nodiscard]] const double* torques() const noexcept { return applied_; }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }

 private:
  can::HandCommand latest_;
  bool have_command_ = false;
  int syncs_without_command_ = 0;
  double applied_[6] = {};
  bool enabled_ = false;
};

/// All fourteen devices on the layout's buses.
class DeviceEmulators {
 public:
  /// ports: encoder j, amplifier j, F/T, HC ports (each a distinct node port on its bus).
  DeviceEmulators(can::Bus* const (&enc_ports)[6], can::Bus* const (&amp_ports)[6],
                  can::Bus& fts_port, can::Bus& hc_port, const can::ForceCalibration& cal) noexcept;
  void step(std::int64_t now_ns, const CanPlantState& plant) noexcept;
  [[nodiscard]] CanActuation actuation() const noexcept;
  /// Earliest heartbeatDueNs() of the fourteen nodes.
  [[nodiscard]] std::int64_t heartbeatDueNs() const noexcept;
  /// Node i of the fourteen in step() order (encoders 0-5, amplifiers 6-11, F/T 12, HC 13):
  /// its step alone, and its heartbeatDueNs(). With nothing received and no heartbeat due a
  /// node's step does nothing, so the rig steps only the nodes that have something.
  static constexpr int kNodes = 14;
  void stepNode(int i, std::int64_t now_ns, const CanPlantState& plant) noexcept;
  [[nodiscard]] std::int64_t heartbeatDueNs(int i) const noexcept;
  EncoderEmu& encoder(int j) noexcept { return enc_[j]; }
  AmplifierEmu& amplifier(int j) noexcept { return amp_[j]; }
  ForceSensorEmu& forceSensor() noexcept { return fts_; }
  HandControllerEmu& handController() noexcept { return hc_; }

 private:
  EncoderEmu enc_[6];
  AmplifierEmu amp_[6];
  ForceSensorEmu fts_;
  HandControllerEmu hc_;
};

/// The example F/T calibration (one definition, drivers/devices: can::exampleForceCalibration).
using can::exampleForceCalibration;

}  // namespace gcmsc::hostsim
