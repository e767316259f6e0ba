// Controller side of the GCMSC CAN protocol: the CANopen SYNC producer and PDO consumer for all
// devices on all buses, and the supervisor the executive polls once per servo cycle.
//
// One servo cycle, driven by the executive (see docs/can/protocol.md, "Cycle"):
//   1. beginCycle(t)      SYNC with counter k on every bus (devices sample at SYNC)
//   2. poll(t')           drain every bus; accept only PDOs that carry counter k
//   3. supervisor.check() typed faults for cycle k (stale, fault, heartbeat, bus-off, HC loss)
//   4. sendCommands(...)  amplifier RPDOs and force reflection, tagged k; applied at SYNC k+1
// Everything is fixed size; the buses are ports handed in by reference (STYLE.md rule 12).
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/devices/codec.hpp"
#include "drivers/devices/protocol.hpp"

namespace gcmsc::can {

inline constexpr int kNodeCount = 14;  ///< 6 encoders, 6 amplifiers, force sensor, hand controller
[[nodiscard]] constexpr int encoderNodeIndex(int j) {
  return j;
}
[[nodiscard]] constexpr int amplifierNodeIndex(int j) {
  return 6 + j;
}
inline constexpr int kForceNodeIndex = 12;
inline constexpr int kHandNodeIndex = 13;

/// What the master last received from the gripper (drivers/devices/gripper.hpp supervises it:
/// the gripper is an optional tool, so its faults are not the arm's FaultSet).
struct GripperRx {
  GripperStatus status;
  std::uint8_t counter = 0;  ///< SYNC counter of the last accepted TPDO (0 = none yet)
  std::uint16_t emcy = 0;    ///< last EMCY error code (0 = none or reset)
  std::int64_t last_heartbeat_ns = 0;
  std::uint8_t nmt_state = protocol::kNmtBootUp;
  bool heard = false;  ///< any heartbeat received yet
};

/// Frames received and what became of them (STYLE.md rule 9). Only increase.
struct RxCounters {
  std::uint32_t accepted = 0;
  std::uint32_t unknown_id = 0;  ///< id not in the protocol, or not one the master consumes
  std::uint32_t wrong_length = 0;
  std::uint32_t wrong_format = 0;  ///< classical/FD mismatch
  std::uint32_t out_of_range = 0;
  std::uint32_t invalid = 0;        ///< device marked its own value invalid
  std::uint32_t stale = 0;          ///< PDO carrying another cycle's SYNC counter
  std::uint32_t duplicate = 0;      ///< second PDO for the same cycle
  std::uint32_t wrong_bus = 0;      ///< a node's frame on a bus it is not configured on
  std::uint32_t rx_limit_hits = 0;  ///< poll() stopped at kMaxRxPerPoll with frames pending
  std::uint32_t tx_failures = 0;    ///< send() returned anything but kOk
};

/// F/T calibration: wrench = matrix * (gauges - bias) [N, N, N, N m, N m, N m], sensor frame.
struct ForceCalibration {
  double matrix[6][6] = {};  ///< [N/count] rows 0-2, [N m/count] rows 3-5
  double bias[6] = {};       ///< [count]
};

/// The example F/T calibration the card, its device emulators (host_sim, gcmsc-can-emu) and the
/// firmware self-test share, one source so that both ends of the bus agree: 1/32 N (1/24 N on z)
/// and 1/2000 N m (1/2500 on z) per count on the diagonal with 3 % alternating cross-coupling, as
/// a gauge bridge shows; well conditioned. Not a real sensor's: a real card loads its sensor's.
[[nodiscard]] ForceCalibration exampleForceCalibration() noexcept;

struct ForceSample {
  double wrench[6] = {};  ///< fx fy fz [N], tx ty tz [N m] in the sensor frame
  ForceRaw raw;
  [[nodiscard]] bool saturated() const noexcept { return raw.saturation != 0; }
};

/// Typed faults, a bitset the executive reads each cycle (STYLE.md rule 8: reported, not asserted).
enum FaultBit : std::uint32_t {
  kFaultEncoderStale = 1u << 0,      ///< an encoder sample for this cycle is missing
  kFaultAmplifierStale = 1u << 1,    ///< an amplifier status for this cycle is missing
  kFaultAmplifierFault = 1u << 2,    ///< statusword fault bit or an EMCY from an amplifier
  kFaultForceStale = 1u << 3,        ///< the F/T sample for this cycle is missing
  kFaultForceSaturated = 1u << 4,    ///< a strain gauge is saturated: the wrench is not valid
  kFaultHeartbeatMissing = 1u << 5,  ///< no heartbeat within the consumer time
  kFaultNodeNotOperational = 1u << 6,
  kFaultBusOff = 1u << 7,
  kFaultHandControllerLost = 1u << 8,   ///< HC samples missing for kHandLossCycles cycles
  kFaultHandControllerStale = 1u << 9,  ///< the HC sample for this cycle is missing
  kFaultDeviceEmcy = 1u << 10,          ///< an EMCY from a sensor (encoder, F/T, HC)
};

struct FaultSet {
  std::uint32_t bits = 0;
  std::uint8_t encoder_stale = 0;  ///< bit j: joint j
  std::uint8_t amplifier_stale = 0;
  std::uint8_t amplifier_fault = 0;
  std::uint16_t heartbeat_missing = 0;  ///< bit = node index (encoderNodeIndex, ...)
  std::uint16_t not_operational = 0;
  std::uint8_t bus_off = 0;              ///< bit b: bus b
  std::uint16_t amplifier_emcy[6] = {};  ///< last EMCY error code of each amplifier (0 = none)
  std::uint16_t sensor_emcy = 0;  ///< bit = node index of a sensor with an EMCY (kFaultDeviceEmcy)
  [[nodiscard]] bool any() const noexcept { return bits != 0; }
  [[nodiscard]] bool has(FaultBit b) const noexcept { return (bits & b) != 0; }
};

class CanMaster {
 public:
  static constexpr int kMaxRxPerPoll = 128;  ///< per bus and poll; bounds the drain loop
  static constexpr int kHandLossCycles = 5;  ///< consecutive missing HC samples -> lost

  using BusArray = Bus* const[protocol::kBusCount];

  /// @param buses one port per bus of the layout (protocol::kBusCount), not null
  /// @param now_ns start time; heartbeat consumer timers start here [ns]
  CanMaster(BusArray& buses, const ForceCalibration& cal, std::int64_t now_ns) noexcept;

  /// Sends SYNC k+1 on every bus (and the master heartbeat when due).
  /// @param now_ns current time [ns]
  void beginCycle(std::int64_t now_ns) noexcept;
  /// Listen-only use (log replay, bus monitor): adopt a SYNC counter seen on the bus instead of
  /// sending SYNC. @param counter 1..kSyncCounterOverflow
  void observeSync(std::uint8_t counter) noexcept { sync_counter_ = counter; }
  /// Drains every bus (bounded) and dispatches the frames. @param now_ns current time [ns]
  void poll(std::int64_t now_ns) noexcept;
  /// Sends the amplifier RPDOs and the hand-controller RPDO for the current cycle.
  /// Commands whose values are out of the protocol's range are not sent (counted as tx_failures).
  void sendCommands(const AmplifierCommand (&amps)[protocol::kJoints],
                    const HandCommand& hand) noexcept;
  /// Sends the gripper RPDO for the current cycle (tagged with its SYNC counter).
  void sendGripper(const GripperCommand& c) noexcept;

  [[nodiscard]] std::uint8_t syncCounter() const noexcept { return sync_counter_; }
  [[nodiscard]] const EncoderSample& encoder(int j) const noexcept;
  [[nodiscard]] const AmplifierStatus& amplifier(int j) const noexcept;
  [[nodiscard]] const ForceSample& force() const noexcept { return force_; }
  [[nodiscard]] const HandSample& hand() const noexcept { return hand_; }
  [[nodiscard]] const GripperRx& gripper() const noexcept { return grip_; }
  [[nodiscard]] const RxCounters& counters() const noexcept { return rx_; }
  [[nodiscard]] Bus& bus(int b) const noexcept;

 private:
  friend class CanSupervisor;
  void dispatch(int bus_index, const Frame& f, std::int64_t now_ns) noexcept;
  void count(DecodeStatus st) noexcept;
  [[nodiscard]] DecodeStatus dispatchGripper(const Frame& f, const protocol::Message& m,
                                             std::int64_t now_ns, bool& accepted) noexcept;
  [[nodiscard]] bool acceptCounter(std::uint8_t counter, std::uint8_t& last_counter) noexcept;

  Bus* buses_[protocol::kBusCount];
  ForceCalibration cal_;
  std::uint8_t sync_counter_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  EncoderSample enc_[protocol::kJoints];
  AmplifierStatus amp_[protocol::kJoints];
  ForceSample force_;
  HandSample hand_;
  GripperRx grip_;
  // SYNC counter of the last accepted PDO of each device (0 = none yet).
  std::uint8_t enc_counter_[protocol::kJoints] = {};
  std::uint8_t amp_counter_[protocol::kJoints] = {};
  std::uint8_t force_counter_ = 0;
  std::uint8_t hand_counter_ = 0;
  std::uint16_t amp_emcy_[protocol::kJoints] = {};
  std::uint16_t sensor_emcy_[kNodeCount] = {};
  std::int64_t last_heartbeat_ns_[kNodeCount] = {};
  std::uint8_t nmt_state_[kNodeCount] = {};
  RxCounters rx_;
};

/// The driver-level supervisor: turns the master's per-cycle state into typed faults.
class CanSupervisor {
 public:
  /// Call once per servo cycle, after CanMaster::poll(). Detects a missing PDO in the same
  /// cycle. @param now_ns current time [ns]
  [[nodiscard]] FaultSet check(const CanMaster& m, std::int64_t now_ns) noexcept;
  [[nodiscard]] int handMissingCycles() const noexcept { return hand_missing_; }

 private:
  int hand_missing_ = 0;
};

}  // namespace gcmsc::can
