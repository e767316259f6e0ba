// Payload layouts of the uplink messages (docs/uplink.md has the tables). Each decoder accepts
// exactly its layout: a wrong length, a bool that is not 0/1, an enum byte outside its values
// or a reserved bit set yields false and leaves nothing half-applied (the caller counts
// kBadPayload). Parameter sets are written field by field in params.hpp declaration order;
// nothing is memcpy'd from a struct.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/gcmsc/gcmsc.hpp"
#include "core/gcmsc/params.hpp"
#include "core/uplink/wire.hpp"

namespace gcmsc::uplink {

/// Size of an encoded GcmscParams [bytes].
inline constexpr std::size_t kParamsWireSize = 1901;

/// Encodes p into buf; returns the bytes written (kParamsWireSize) or 0 if cap is too small.
[[nodiscard]] std::size_t encodeParams(const GcmscParams& p, std::uint8_t* buf, std::size_t cap);
/// Reads a parameter set from r (structure only; gcmsc::validate() judges the values).
[[nodiscard]] bool decodeParams(ByteReader& r, GcmscParams& p);

/// kStart / kQueue payload.
struct PrimitiveCommand {
  std::uint32_t command_id = 0;
  /// Bit r (1 << GcmscResult r): results that let the queue continue. Any other result
  /// flushes the queue and makes the remote hold.
  std::uint32_t accept_mask = 0;
  GcmscParams params;
};
inline constexpr std::size_t kPrimitiveCommandSize = 8 + kParamsWireSize;
[[nodiscard]] constexpr std::uint32_t resultBit(GcmscResult r) {
  return std::uint32_t{1} << static_cast<unsigned>(r);
}
[[nodiscard]] std::size_t encode(const PrimitiveCommand& c, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, PrimitiveCommand& c);

/// kStop / kAbort / kStatusRequest / kAuthorityRequest / kAuthorityRelease payload.
struct SimpleCommand {
  std::uint32_t command_id = 0;
  /// kAuthorityRelease only: 0 = release, kStation1/kStation2 = hand over to that station.
  std::uint8_t handover_to = 0;
};
inline constexpr std::size_t kSimpleCommandSize = 5;
[[nodiscard]] std::size_t encode(const SimpleCommand& c, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, SimpleCommand& c);

/// The remote's answer to every command (kCommandReply).
#define GCMSC_REPLY_CODES(X)                                                                   \
  X(kAccepted, "accepted")        /* start/queue queued, stop/abort done, status sent */       \
  X(kNoAuthority, "no_authority") /* the sending station does not hold control authority */    \
  /* validate() refused the set (field/reason/index say why) */                                \
  X(kInvalidParameters, "invalid_parameters")                                                  \
  X(kQueueFull, "queue_full")                                                                  \
  X(kBusy, "busy")       /* start while a primitive runs or the queue is not empty */          \
  X(kHolding, "holding") /* queue while the remote holds after a failure, stop or link loss */ \
  X(kBadPayload, "bad_payload") /* authenticated but malformed */                              \
  X(kAuthorityGranted, "authority_granted")                                                    \
  /* the other station holds it (it has been told of the request) */                           \
  X(kAuthorityHeld, "authority_held")                                                          \
  X(kAuthorityReleased, "authority_released")                                                  \
  X(kNotHolder, "not_holder") /* release from a station that does not hold authority */        \
  /* handover to an unknown, silent or the same station */                                     \
  X(kBadHandoverTarget, "bad_handover_target")                                                 \
  /* kGripper refusals (nothing moved): no gripper fitted, then the field the check named */   \
  X(kNoGripper, "no_gripper")                                                                  \
  X(kBadGripperWidth, "bad_gripper_width")                                                     \
  X(kBadGripperForceLimit, "bad_gripper_force_limit")                                          \
  X(kBadGripperSpeed, "bad_gripper_speed")                                                     \
  X(kBadGripperTimeout, "bad_gripper_timeout")

/// kCount is the number of codes (counter arrays), not a code.
enum class ReplyCode : std::uint8_t { GCMSC_REPLY_CODES(GCMSC_ENUMERATOR) kCount };
GCMSC_ENUM_NAMES(ReplyCode, GCMSC_REPLY_CODES)

struct CommandReply {
  std::uint32_t command_id = 0;
  MsgType command = MsgType::kStart;
  ReplyCode code = ReplyCode::kAccepted;
  ValidationError error;  ///< kInvalidParameters only
  std::uint8_t queue_depth = 0;
};
inline constexpr std::size_t kCommandReplySize = 10;
[[nodiscard]] std::size_t encode(const CommandReply& c, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, CommandReply& c);

/// The primitive's state as carried by status reports and results.
struct StatusBlock {
  GcmscSegment segment = GcmscSegment::kIdle;
  GcmscResult result = GcmscResult::kIdle;
  GcmscMonitor nearest_monitor = GcmscMonitor::kNone;
  std::uint8_t conditions_met = 0;
  bool window_full = false;
  std::uint32_t cycle = 0;
  double time = 0.0;          ///< [s]
  double segment_time = 0.0;  ///< [s]
  double nearest_ratio = 0.0;
  Transform trDel = Transform::Identity();
  Transform trTn = Transform::Identity();
  Vec6 contact_force = Vec6::Zero();  ///< [N, N m]
  JointVec<6> q = JointVec<6>::Zero();
  JointVec<6> q_cmd = JointVec<6>::Zero();
};
inline constexpr std::size_t kStatusBlockSize = 5 + 4 + 3 * 8 + 2 * 96 + 3 * 48;
StatusBlock toBlock(const GcmscStatus& s);

#define GCMSC_REMOTE_STATES(X) X(kIdle, "idle") X(kRunning, "running") X(kHolding, "holding")
enum class RemoteState : std::uint8_t { GCMSC_REMOTE_STATES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(RemoteState, GCMSC_REMOTE_STATES)

/// kStatus: decimated while running, on request, and at the heartbeat rate when idle.
struct StatusReport {
  std::uint32_t command_id = 0;  ///< running command, 0 if none
  RemoteState state = RemoteState::kIdle;
  std::uint8_t authority = 0;  ///< holder, 0 if none
  std::uint8_t queue_depth = 0;
  std::uint8_t links_alive = 0;  ///< bit (station-1): an authenticated frame within the timeout
  StatusBlock status;
};
inline constexpr std::size_t kStatusReportSize = 8 + kStatusBlockSize;
[[nodiscard]] std::size_t encode(const StatusReport& s, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, StatusReport& s);

/// kResult: how a primitive ended, or that it never ran (flushed, or start() refused it).
#define GCMSC_RESULT_KINDS(X) \
  X(kExecuted, "executed") X(kFlushed, "flushed") X(kStartRefused, "start_refused")
enum class ResultKind : std::uint8_t { GCMSC_RESULT_KINDS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(ResultKind, GCMSC_RESULT_KINDS)
struct ResultReport {
  std::uint32_t command_id = 0;
  ResultKind kind = ResultKind::kExecuted;
  GcmscResult result = GcmscResult::kIdle;
  ValidationError error;  ///< kStartRefused: what start() refused
  StatusBlock status;     ///< final status
};
inline constexpr std::size_t kResultReportSize = 9 + kStatusBlockSize;
[[nodiscard]] std::size_t encode(const ResultReport& r, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, ResultReport& r);

/// kAuthority: sent to both stations whenever the holder changes or is asked to give it up.
#define GCMSC_AUTHORITY_EVENTS(X) \
  X(kGranted, "granted")          \
  X(kReleased, "released")        \
  X(kHandedOver, "handed_over")   \
  X(kLinkLost, "link_lost")       \
  X(kRequested, "requested")
enum class AuthorityEvent : std::uint8_t { GCMSC_AUTHORITY_EVENTS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(AuthorityEvent, GCMSC_AUTHORITY_EVENTS)
struct AuthorityNotice {
  std::uint8_t holder = 0;  ///< 0 if none
  AuthorityEvent event = AuthorityEvent::kGranted;
  std::uint8_t by = 0;  ///< the station that caused the change (or asked)
};
inline constexpr std::size_t kAuthorityNoticeSize = 3;
[[nodiscard]] std::size_t encode(const AuthorityNotice& a, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, AuthorityNotice& a);

/// kGripper: a gripper command (executive/gripper_command.hpp runs it on the remote). SI units;
/// the remote's gripper checks the values (ranges of the device) before anything moves.
#define GCMSC_GRIPPER_OPS(X) X(kOpen, "open") X(kClose, "close") X(kMoveTo, "move_to")
enum class GripperOp : std::uint8_t { GCMSC_GRIPPER_OPS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(GripperOp, GCMSC_GRIPPER_OPS)

/// How a gripper command ended (same values and names as board::GripperResult).
#define GCMSC_GRIPPER_RESULTS(X)         \
  X(kNone, "none")                       \
  X(kRunning, "running")                 \
  X(kReachedWidth, "reached_width")      \
  X(kClosedOnObject, "closed_on_object") \
  X(kClosedEmpty, "closed_empty")        \
  X(kBlocked, "blocked")                 \
  X(kTimeout, "gripper_timeout")         \
  X(kFault, "gripper_fault")             \
  X(kAborted, "gripper_aborted")
enum class GripperResultCode : std::uint8_t { GCMSC_GRIPPER_RESULTS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(GripperResultCode, GCMSC_GRIPPER_RESULTS)
inline constexpr GripperResultCode kLastGripperResult = GripperResultCode::kAborted;
[[nodiscard]] constexpr std::uint32_t gripperResultBit(GripperResultCode r) {
  return std::uint32_t{1} << static_cast<unsigned>(r);
}

struct GripperOrder {
  std::uint32_t command_id = 0;
  /// Bit r (gripperResultBit): results that let the station's sequence go on; any other result
  /// makes the remote hold (as a primitive's unaccepted result does).
  std::uint32_t accept_mask = 0;
  GripperOp op = GripperOp::kOpen;
  double width_m = 0.0;        ///< open / move_to: target width (open with 0: fully open) [m]
  double force_limit_n = 0.0;  ///< close: grasp force; open / move_to: force cap [N]
  double speed_m_s = 0.02;     ///< finger speed [m/s]
  double timeout_s = 5.0;      ///< [s]
};
inline constexpr std::size_t kGripperOrderSize = 4 + 4 + 1 + 4 * 8;
[[nodiscard]] std::size_t encode(const GripperOrder& g, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, GripperOrder& g);

/// kGripperResult: how a gripper command ended, sent to both stations.
struct GripperReport {
  std::uint32_t command_id = 0;
  GripperResultCode result = GripperResultCode::kNone;
  std::uint32_t faults = 0;  ///< can::GripperFaultBit set when it ended (kFault)
  double width_m = 0.0;      ///< finger opening when it ended [m]
  double force_n = 0.0;      ///< grip force when it ended [N]
  double elapsed_s = 0.0;    ///< [s]
};
inline constexpr std::size_t kGripperReportSize = 4 + 1 + 4 + 3 * 8;
[[nodiscard]] std::size_t encode(const GripperReport& g, std::uint8_t* buf, std::size_t cap);
[[nodiscard]] bool decode(const Message& m, GripperReport& g);

}  // namespace gcmsc::uplink
