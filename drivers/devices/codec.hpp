// Codecs for every GCMSC CAN message: frames <-> typed values, driven by the tables in
// protocol.hpp. Decoders validate strictly (exact length, format, physical range) and change
// nothing on failure. Used by the controller-side drivers and by the device emulators.
#pragma once

#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "drivers/devices/protocol.hpp"

namespace gcmsc::can {

enum class DecodeStatus : std::uint8_t {
  kOk,
  kWrongLength,  ///< payload length differs from the message's
  kWrongFormat,  ///< classical where FD is specified or the reverse
  kWrongId,      ///< frame id is not the message's
  kOutOfRange,   ///< a signal outside its physical range
  kInvalid,      ///< device flags the value itself as invalid
};

enum class EncodeStatus : std::uint8_t { kOk, kOutOfRange };

// ---- Generic signal access (little endian, start bit = LSB); data: a payload of kMaxFdLen
// bytes (Frame::data)
[[nodiscard]] std::uint64_t extractRaw(const std::uint8_t* data,
                                       const protocol::Signal& s) noexcept;
void insertRaw(std::uint8_t* data, const protocol::Signal& s, std::uint64_t raw) noexcept;
/// Physical value of a signal in a payload.
[[nodiscard]] double physical(const std::uint8_t* data, const protocol::Signal& s) noexcept;
/// Raw value for a physical value (rounded to nearest); kOutOfRange if outside [min, max]
/// or outside what the bit field holds. Leaves data unchanged on failure.
[[nodiscard]] EncodeStatus setPhysical(std::uint8_t* data, const protocol::Signal& s,
                                       double value) noexcept;
/// Prepares frame header (id, length, FD+BRS flags) for a message, payload zeroed.
void initFrame(Frame& f, const protocol::Message& m) noexcept;
/// Length, format and id check, then every signal's range.
[[nodiscard]] DecodeStatus validate(const Frame& f, const protocol::Message& m) noexcept;

// ---- Typed values (SI units)
struct EncoderSample {
  double angle_rad = 0;
  double velocity_rad_s = 0;
  bool warning = false;
  std::uint8_t sync_counter = 0;
  std::int64_t t_ns = 0;  ///< receive timestamp from the bus port
};
struct AmplifierStatus {
  std::uint16_t statusword = 0;
  double torque_nm = 0;  ///< torque the amplifier applies (CiA 402 0x6077)
  double current_a = 0;
  std::int8_t mode = 0;
  std::uint8_t sync_counter = 0;
  std::int64_t t_ns = 0;
  [[nodiscard]] bool fault() const noexcept { return (statusword & protocol::kSwFault) != 0; }
  [[nodiscard]] bool enabled() const noexcept {
    return (statusword & protocol::kSwOperationEnabled) != 0;
  }
};
struct AmplifierCommand {
  std::uint16_t controlword = protocol::kCwShutdown;
  double torque_nm = 0;  ///< target torque (CiA 402 0x6071, in 0.01 N m units on the wire)
  std::int8_t mode = protocol::kModeCyclicSyncTorque;
  std::uint8_t sync_counter = 1;
};
struct ForceRaw {
  std::int16_t gauges[6] = {};
  std::uint8_t saturation = 0;  ///< bit i: gauge i saturated
  bool error = false;
  std::uint8_t sync_counter = 0;
  std::int64_t t_ns = 0;
};
struct HandSample {
  double angles_rad[6] = {};
  bool dead_man = false;  ///< true while the operator holds the dead-man switch
  std::uint8_t buttons = 0;
  bool error = false;
  std::uint8_t sync_counter = 0;
  std::int64_t t_ns = 0;
};
struct HandCommand {
  double torques_nm[6] = {};  ///< force-reflection torques at the hand controller's joints
  bool enable = false;
  std::uint8_t sync_counter = 1;
};
/// The gripper's TPDO: finger opening, grip force, its state (protocol::kGripState*).
struct GripperStatus {
  double width_m = 0;         ///< distance between the finger faces [m]
  double finger_force_n = 0;  ///< grip force the fingers exert [N] (> 0 squeezing)
  std::uint8_t state = protocol::kGripStateDisabled;
  bool error = false;  ///< the device flags a fault (state kGripStateFault)
  std::uint8_t sync_counter = 0;
  std::int64_t t_ns = 0;
};
/// The gripper's RPDO: what the fingers do from the next SYNC on.
struct GripperCommand {
  std::uint8_t mode = protocol::kGripModeDisable;  ///< protocol::kGripMode*
  bool fault_reset = false;                        ///< rising edge leaves the fault state
  double target_width_m = 0;                       ///< position mode's width [m]
  double force_limit_n = 0;                        ///< grasp force; position mode's force cap [N]
  double speed_m_s = 0;                            ///< finger closing/opening speed [m/s]
  std::uint8_t sync_counter = 1;
};
struct Emcy {
  std::uint16_t error_code = 0;  ///< CiA 301/402 error code, 0 = error reset
  std::uint8_t error_register = 0;
  std::uint8_t vendor_code = 0;
  std::uint32_t vendor_detail = 0;
};

// Decoders: m is the message the frame is expected to be (its table entry).
[[nodiscard]] DecodeStatus decodeSync(const Frame& f, std::uint8_t& counter) noexcept;
[[nodiscard]] DecodeStatus decodeHeartbeat(const Frame& f, const protocol::Message& m,
                                           std::uint8_t& state) noexcept;
[[nodiscard]] DecodeStatus decodeEmcy(const Frame& f, const protocol::Message& m,
                                      Emcy& out) noexcept;
[[nodiscard]] DecodeStatus decodeEncoder(const Frame& f, const protocol::Message& m,
                                         EncoderSample& out) noexcept;
[[nodiscard]] DecodeStatus decodeAmpStatus(const Frame& f, const protocol::Message& m,
                                           AmplifierStatus& out) noexcept;
[[nodiscard]] DecodeStatus decodeAmpCommand(const Frame& f, const protocol::Message& m,
                                            AmplifierCommand& out) noexcept;
[[nodiscard]] DecodeStatus decodeForce(const Frame& f, ForceRaw& out) noexcept;
[[nodiscard]] DecodeStatus decodeHand(const Frame& f, HandSample& out) noexcept;
[[nodiscard]] DecodeStatus decodeHandCommand(const Frame& f, HandCommand& out) noexcept;
/// A set Error flag is carried in the sample, not rejected: the driver reports it as a fault.
[[nodiscard]] DecodeStatus decodeGripper(const Frame& f, GripperStatus& out) noexcept;
[[nodiscard]] DecodeStatus decodeGripperCommand(const Frame& f, GripperCommand& out) noexcept;

// Encoders: write a complete frame; kOutOfRange leaves f unchanged.
[[nodiscard]] EncodeStatus encodeSync(std::uint8_t counter, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeHeartbeat(std::uint32_t node, std::uint8_t state,
                                           Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeEmcy(std::uint32_t node, const Emcy& e, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeEncoder(int joint, const EncoderSample& s, bool valid,
                                         Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeAmpStatus(int joint, const AmplifierStatus& s, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeAmpCommand(int joint, const AmplifierCommand& c,
                                            Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeForce(const ForceRaw& s, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeHand(const HandSample& s, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeHandCommand(const HandCommand& c, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeGripper(const GripperStatus& s, Frame& f) noexcept;
[[nodiscard]] EncodeStatus encodeGripperCommand(const GripperCommand& c, Frame& f) noexcept;

/// CiA 402: the controlword that moves a drive with this statusword one step towards
/// "operation enabled" (switch on disabled -> ready -> switched on -> enabled). A drive in fault
/// gets "disable voltage": leaving a fault is a separate, deliberate fault reset.
[[nodiscard]] constexpr std::uint16_t enableControlword(std::uint16_t statusword) noexcept {
  if ((statusword & protocol::kSwFault) != 0) return protocol::kCwDisableVoltage;
  if ((statusword & 0x004Fu) == 0x0040u) return protocol::kCwShutdown;  // switch on disabled
  if ((statusword & 0x006Fu) == 0x0021u) return protocol::kCwSwitchOn;  // ready to switch on
  return protocol::kCwEnableOperation;                                  // switched on / enabled
}

/// One amplifier's command of a cycle. While `enable`: the controlword of the CiA 402 enable
/// sequence for its statusword, and the torque clamped to +-limit_nm (within the amplifier's
/// limit and TargetTorque's wire range). Otherwise Shutdown and zero torque.
/// @param torque_nm wanted torque [N m]; @param limit_nm the amplifier's peak torque [N m]
[[nodiscard]] constexpr AmplifierCommand amplifierCommand(std::uint16_t statusword,
                                                          double torque_nm, bool enable,
                                                          double limit_nm) noexcept {
  AmplifierCommand c;
  if (!enable) return c;  // Shutdown, zero torque
  c.controlword = enableControlword(statusword);
  c.torque_nm = torque_nm > limit_nm ? limit_nm : (torque_nm < -limit_nm ? -limit_nm : torque_nm);
  return c;
}

/// Next SYNC counter value (1..kSyncCounterOverflow, wrapping).
[[nodiscard]] constexpr std::uint8_t nextSyncCounter(std::uint8_t c) noexcept {
  return c >= protocol::kSyncCounterOverflow ? std::uint8_t{1} : static_cast<std::uint8_t>(c + 1u);
}

}  // namespace gcmsc::can
