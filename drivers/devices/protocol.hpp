// The GCMSC CAN protocol as data (STYLE.md rule 13). docs/can/gcmsc.dbc is the readable
// description; test/drivers/dbc_test.cpp checks that every message and signal below matches it.
// See docs/can/protocol.md for the reasoning (CANopen conventions, bus layout, timing).
//
// Byte order: little endian (CANopen, DBC "@1"). start_bit is the LSB position, bit 0 = LSB of
// byte 0. Physical value = raw * scale + offset.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/config.hpp"

namespace gcmsc::can::protocol {

inline constexpr int kJoints = config::kArmJoints;
inline constexpr int kHcJoints = config::kHandControllerJoints;
static_assert(kJoints == 6 && kHcJoints == 6, "the message layouts carry six axes");

// ---- CANopen node ids and COB-ids (CiA 301 predefined connection set, function code + node)
inline constexpr std::uint8_t kMasterNode = 0x01;
inline constexpr std::uint8_t kEncoderNodeBase = 0x10;    // joint j (0-based) -> 0x11 + j
inline constexpr std::uint8_t kAmplifierNodeBase = 0x20;  // joint j -> 0x21 + j
inline constexpr std::uint8_t kForceSensorNode = 0x30;
inline constexpr std::uint8_t kHandControllerNode = 0x40;
inline constexpr std::uint8_t kGripperNode = 0x50;

inline constexpr std::uint32_t kFnEmcy = 0x080;  // EMCY = 0x080 + node (SYNC is 0x080 itself)
inline constexpr std::uint32_t kFnTpdo1 = 0x180;
inline constexpr std::uint32_t kFnRpdo1 = 0x200;
inline constexpr std::uint32_t kFnHeartbeat = 0x700;

inline constexpr std::uint32_t kSyncId = 0x080;
[[nodiscard]] constexpr std::uint32_t encoderNode(int j) {
  return kEncoderNodeBase + 1u + static_cast<std::uint32_t>(j);
}
[[nodiscard]] constexpr std::uint32_t amplifierNode(int j) {
  return kAmplifierNodeBase + 1u + static_cast<std::uint32_t>(j);
}
[[nodiscard]] constexpr std::uint32_t encoderTpdoId(int j) {
  return kFnTpdo1 + encoderNode(j);
}
[[nodiscard]] constexpr std::uint32_t amplifierTpdoId(int j) {
  return kFnTpdo1 + amplifierNode(j);
}
[[nodiscard]] constexpr std::uint32_t amplifierRpdoId(int j) {
  return kFnRpdo1 + amplifierNode(j);
}
inline constexpr std::uint32_t kForceTpdoId = kFnTpdo1 + kForceSensorNode;
inline constexpr std::uint32_t kHandTpdoId = kFnTpdo1 + kHandControllerNode;
inline constexpr std::uint32_t kHandRpdoId = kFnRpdo1 + kHandControllerNode;
/// Hand-controller TPDO Buttons bit 0: the operator's end button (ends a teleoperating
/// primitive normally: GcmscInputs::operator_end).
inline constexpr std::uint8_t kHandButtonEnd = 0x01;
inline constexpr std::uint32_t kGripperTpdoId = kFnTpdo1 + kGripperNode;
inline constexpr std::uint32_t kGripperRpdoId = kFnRpdo1 + kGripperNode;
[[nodiscard]] constexpr std::uint32_t emcyId(std::uint32_t node) {
  return kFnEmcy + node;
}
[[nodiscard]] constexpr std::uint32_t heartbeatId(std::uint32_t node) {
  return kFnHeartbeat + node;
}

// ---- Timing (CiA 301 objects 0x1006 communication cycle, 0x1017 heartbeat, 0x1015 inhibit)
inline constexpr std::uint32_t kCyclePeriodUs = 1000;        // SYNC period = servo period
inline constexpr std::uint32_t kHeartbeatPeriodUs = 20000;   // producer heartbeat time
inline constexpr std::uint32_t kHeartbeatTimeoutUs = 50000;  // consumer heartbeat time
inline constexpr std::uint32_t kEmcyInhibitUs = 10000;       // min interval between EMCYs of a node
/// SYNC counter runs 1..kSyncCounterOverflow (CiA 301 object 0x1019).
inline constexpr std::uint8_t kSyncCounterOverflow = 240;

// ---- CiA 402 (drive profile) values used on the amplifiers
inline constexpr std::int8_t kModeCyclicSyncTorque = 10;  // 0x6060 "cyclic synchronous torque"
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kSwWarning = 1u << 7;

// ---- NMT states carried by the heartbeat (CiA 301)
inline constexpr std::uint8_t kNmtBootUp = 0x00;
inline constexpr std::uint8_t kNmtStopped = 0x04;
inline constexpr std::uint8_t kNmtOperational = 0x05;
inline constexpr std::uint8_t kNmtPreOperational = 0x7F;

// ---- The servoed parallel gripper (paper Sec. VII): modes of its RPDO, states of its TPDO
inline constexpr std::uint8_t kGripModeDisable = 0;  ///< drive off, fingers free
inline constexpr std::uint8_t kGripModePosition =
    1;                                             ///< move to TargetWidth at Speed, force capped
inline constexpr std::uint8_t kGripModeGrasp = 2;  ///< close at Speed until ForceLimit is reached
inline constexpr std::uint8_t kGripModeHold = 3;   ///< stop where the fingers are, keep the force
inline constexpr std::uint8_t kGripStateDisabled = 0;
inline constexpr std::uint8_t kGripStateAtWidth = 1;  ///< position mode, at the target width
inline constexpr std::uint8_t kGripStateMoving = 2;   ///< fingers moving
inline constexpr std::uint8_t kGripStateHolding = 3;  ///< stopped on an object at the force limit
inline constexpr std::uint8_t kGripStateClosedEmpty =
    4;                                                ///< fully closed, nothing between the fingers
inline constexpr std::uint8_t kGripStateStopped = 5;  ///< hold mode: stopped where it was
inline constexpr std::uint8_t kGripStateFault = 6;    ///< drive fault (its EMCY gives the code)
inline constexpr double kGripperMaxWidthM = 0.1;      ///< finger opening range 0..100 mm
inline constexpr double kGripperMaxForceN = 200.0;    ///< grip force range
inline constexpr double kGripperMaxSpeedMS = 0.1;     ///< finger speed range [m/s]

// ---- Signal and message descriptions
struct Signal {
  const char* name;
  std::uint16_t start_bit;
  std::uint8_t bit_len;
  bool is_signed;
  double scale;
  double offset;
  double min;  ///< physical range; a decoded value outside it is rejected
  double max;
  const char* unit;
};

enum class Kind : std::uint8_t {
  kSync,
  kEncoderTpdo,
  kAmpTpdo,
  kAmpRpdo,
  kForceTpdo,
  kHandTpdo,
  kHandRpdo,
  kGripperTpdo,
  kGripperRpdo,
  kEmcy,
  kHeartbeat
};

struct Message {
  const char* name;
  std::uint32_t id;
  std::uint8_t len;  ///< exact payload length [bytes]
  bool fd;           ///< sent as CAN FD with bit-rate switch
  Kind kind;
  std::uint32_t period_us;            ///< cyclic period; 0 = sporadic
  std::uint32_t min_interarrival_us;  ///< sporadic messages: worst-case minimum spacing
  const char* sender;
  const Signal* signals;
  std::uint8_t n_signals;
  int axis;  ///< joint index for per-joint messages, -1 otherwise
};

inline constexpr double kPi = 3.14159265358979323846;
/// Joint encoders: 20-bit single-turn resolution at the joint output, multi-turn count in int32.
inline constexpr double kEncoderCountsPerRev = 1048576.0;
inline constexpr double kEncoderScale = 2.0 * kPi / kEncoderCountsPerRev;  // [rad/count]

inline constexpr Signal kSyncSignals[] = {
    {"SyncCounter", 0, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kHeartbeatSignals[] = {
    {"NmtState", 0, 8, false, 1.0, 0.0, 0.0, 127.0, ""},
};
inline constexpr Signal kEmcySignals[] = {
    {"ErrorCode", 0, 16, false, 1.0, 0.0, 0.0, 65535.0, ""},
    {"ErrorRegister", 16, 8, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"VendorCode", 24, 8, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"VendorDetail", 32, 32, false, 1.0, 0.0, 0.0, 4294967295.0, ""},
};
inline constexpr Signal kEncoderSignals[] = {
    {"Position", 0, 32, true, kEncoderScale, 0.0, -12.566370614359172, 12.566370614359172, "rad"},
    {"Velocity", 32, 16, true, 0.001, 0.0, -32.767, 32.767, "rad/s"},
    {"PosValid", 48, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"Warning", 49, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"Error", 50, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"SyncCounter", 56, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kAmpTpdoSignals[] = {
    {"Statusword", 0, 16, false, 1.0, 0.0, 0.0, 65535.0, ""},
    {"TorqueActual", 16, 16, true, 0.01, 0.0, -327.68, 327.67, "N.m"},
    {"CurrentActual", 32, 16, true, 0.01, 0.0, -327.68, 327.67, "A"},
    {"ModeDisplay", 48, 8, true, 1.0, 0.0, -128.0, 127.0, ""},
    {"SyncCounter", 56, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kAmpRpdoSignals[] = {
    {"Controlword", 0, 16, false, 1.0, 0.0, 0.0, 65535.0, ""},
    {"TargetTorque", 16, 16, true, 0.01, 0.0, -327.68, 327.67, "N.m"},
    {"ModeOfOperation", 32, 8, true, 1.0, 0.0, -128.0, 127.0, ""},
    {"SyncCounter", 40, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kForceSignals[] = {
    {"Gauge0", 0, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Gauge1", 16, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Gauge2", 32, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Gauge3", 48, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Gauge4", 64, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Gauge5", 80, 16, true, 1.0, 0.0, -32768.0, 32767.0, "count"},
    {"Saturation", 96, 6, false, 1.0, 0.0, 0.0, 63.0, ""},
    {"Error", 102, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"SyncCounter", 104, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kHandTpdoSignals[] = {
    {"Angle0", 0, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"Angle1", 16, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"Angle2", 32, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"Angle3", 48, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"Angle4", 64, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"Angle5", 80, 16, true, 0.0001, 0.0, -3.2768, 3.2767, "rad"},
    {"DeadMan", 96, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"Buttons", 97, 7, false, 1.0, 0.0, 0.0, 127.0, ""},
    {"Error", 104, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"SyncCounter", 112, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kHandRpdoSignals[] = {
    {"Torque0", 0, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Torque1", 16, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Torque2", 32, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Torque3", 48, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Torque4", 64, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Torque5", 80, 16, true, 0.001, 0.0, -32.768, 32.767, "N.m"},
    {"Enable", 96, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"SyncCounter", 104, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};

inline constexpr Signal kGripperTpdoSignals[] = {
    {"Width", 0, 16, false, 0.00001, 0.0, 0.0, kGripperMaxWidthM, "m"},
    {"FingerForce", 16, 16, true, 0.01, 0.0, -327.68, 327.67, "N"},
    {"State", 32, 4, false, 1.0, 0.0, 0.0, 6.0, ""},
    {"Error", 36, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"SyncCounter", 56, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};
inline constexpr Signal kGripperRpdoSignals[] = {
    {"Mode", 0, 4, false, 1.0, 0.0, 0.0, 3.0, ""},
    {"FaultReset", 4, 1, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"TargetWidth", 8, 16, false, 0.00001, 0.0, 0.0, kGripperMaxWidthM, "m"},
    {"ForceLimit", 24, 16, false, 0.01, 0.0, 0.0, kGripperMaxForceN, "N"},
    {"Speed", 40, 16, false, 0.00001, 0.0, 0.0, kGripperMaxSpeedMS, "m/s"},
    {"SyncCounter", 56, 8, false, 1.0, 0.0, 1.0, 240.0, ""},
};

template <std::size_t N>
constexpr std::uint8_t count(const Signal (&)[N]) {
  return static_cast<std::uint8_t>(N);
}

#define GCMSC_CAN_SIGS(a) a, count(a)
// clang-format off
inline constexpr Message kMessages[] = {
    {"SYNC", kSyncId, 1, false, Kind::kSync, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kSyncSignals), -1},
    {"MASTER_HB", heartbeatId(kMasterNode), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "Master", GCMSC_CAN_SIGS(kHeartbeatSignals), -1},
    {"ENC1_TPDO1", encoderTpdoId(0), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC1", GCMSC_CAN_SIGS(kEncoderSignals), 0},
    {"ENC2_TPDO1", encoderTpdoId(1), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC2", GCMSC_CAN_SIGS(kEncoderSignals), 1},
    {"ENC3_TPDO1", encoderTpdoId(2), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC3", GCMSC_CAN_SIGS(kEncoderSignals), 2},
    {"ENC4_TPDO1", encoderTpdoId(3), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC4", GCMSC_CAN_SIGS(kEncoderSignals), 3},
    {"ENC5_TPDO1", encoderTpdoId(4), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC5", GCMSC_CAN_SIGS(kEncoderSignals), 4},
    {"ENC6_TPDO1", encoderTpdoId(5), 8, true, Kind::kEncoderTpdo, kCyclePeriodUs, 0, "ENC6", GCMSC_CAN_SIGS(kEncoderSignals), 5},
    {"AMP1_TPDO1", amplifierTpdoId(0), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP1", GCMSC_CAN_SIGS(kAmpTpdoSignals), 0},
    {"AMP2_TPDO1", amplifierTpdoId(1), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP2", GCMSC_CAN_SIGS(kAmpTpdoSignals), 1},
    {"AMP3_TPDO1", amplifierTpdoId(2), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP3", GCMSC_CAN_SIGS(kAmpTpdoSignals), 2},
    {"AMP4_TPDO1", amplifierTpdoId(3), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP4", GCMSC_CAN_SIGS(kAmpTpdoSignals), 3},
    {"AMP5_TPDO1", amplifierTpdoId(4), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP5", GCMSC_CAN_SIGS(kAmpTpdoSignals), 4},
    {"AMP6_TPDO1", amplifierTpdoId(5), 8, true, Kind::kAmpTpdo, kCyclePeriodUs, 0, "AMP6", GCMSC_CAN_SIGS(kAmpTpdoSignals), 5},
    {"AMP1_RPDO1", amplifierRpdoId(0), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 0},
    {"AMP2_RPDO1", amplifierRpdoId(1), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 1},
    {"AMP3_RPDO1", amplifierRpdoId(2), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 2},
    {"AMP4_RPDO1", amplifierRpdoId(3), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 3},
    {"AMP5_RPDO1", amplifierRpdoId(4), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 4},
    {"AMP6_RPDO1", amplifierRpdoId(5), 6, true, Kind::kAmpRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kAmpRpdoSignals), 5},
    {"FTS_TPDO1", kForceTpdoId, 16, true, Kind::kForceTpdo, kCyclePeriodUs, 0, "FTS", GCMSC_CAN_SIGS(kForceSignals), -1},
    {"HC_TPDO1", kHandTpdoId, 16, true, Kind::kHandTpdo, kCyclePeriodUs, 0, "HC", GCMSC_CAN_SIGS(kHandTpdoSignals), -1},
    {"HC_RPDO1", kHandRpdoId, 16, true, Kind::kHandRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kHandRpdoSignals), -1},
    {"GRIP_TPDO1", kGripperTpdoId, 8, true, Kind::kGripperTpdo, kCyclePeriodUs, 0, "GRIP", GCMSC_CAN_SIGS(kGripperTpdoSignals), -1},
    {"GRIP_RPDO1", kGripperRpdoId, 8, true, Kind::kGripperRpdo, kCyclePeriodUs, 0, "Master", GCMSC_CAN_SIGS(kGripperRpdoSignals), -1},
    {"ENC1_EMCY", emcyId(encoderNode(0)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC1", GCMSC_CAN_SIGS(kEmcySignals), 0},
    {"ENC2_EMCY", emcyId(encoderNode(1)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC2", GCMSC_CAN_SIGS(kEmcySignals), 1},
    {"ENC3_EMCY", emcyId(encoderNode(2)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC3", GCMSC_CAN_SIGS(kEmcySignals), 2},
    {"ENC4_EMCY", emcyId(encoderNode(3)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC4", GCMSC_CAN_SIGS(kEmcySignals), 3},
    {"ENC5_EMCY", emcyId(encoderNode(4)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC5", GCMSC_CAN_SIGS(kEmcySignals), 4},
    {"ENC6_EMCY", emcyId(encoderNode(5)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "ENC6", GCMSC_CAN_SIGS(kEmcySignals), 5},
    {"AMP1_EMCY", emcyId(amplifierNode(0)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP1", GCMSC_CAN_SIGS(kEmcySignals), 0},
    {"AMP2_EMCY", emcyId(amplifierNode(1)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP2", GCMSC_CAN_SIGS(kEmcySignals), 1},
    {"AMP3_EMCY", emcyId(amplifierNode(2)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP3", GCMSC_CAN_SIGS(kEmcySignals), 2},
    {"AMP4_EMCY", emcyId(amplifierNode(3)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP4", GCMSC_CAN_SIGS(kEmcySignals), 3},
    {"AMP5_EMCY", emcyId(amplifierNode(4)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP5", GCMSC_CAN_SIGS(kEmcySignals), 4},
    {"AMP6_EMCY", emcyId(amplifierNode(5)), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "AMP6", GCMSC_CAN_SIGS(kEmcySignals), 5},
    {"FTS_EMCY", emcyId(kForceSensorNode), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "FTS", GCMSC_CAN_SIGS(kEmcySignals), -1},
    {"HC_EMCY", emcyId(kHandControllerNode), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "HC", GCMSC_CAN_SIGS(kEmcySignals), -1},
    {"GRIP_EMCY", emcyId(kGripperNode), 8, true, Kind::kEmcy, 0, kEmcyInhibitUs, "GRIP", GCMSC_CAN_SIGS(kEmcySignals), -1},
    {"ENC1_HB", heartbeatId(encoderNode(0)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC1", GCMSC_CAN_SIGS(kHeartbeatSignals), 0},
    {"ENC2_HB", heartbeatId(encoderNode(1)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC2", GCMSC_CAN_SIGS(kHeartbeatSignals), 1},
    {"ENC3_HB", heartbeatId(encoderNode(2)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC3", GCMSC_CAN_SIGS(kHeartbeatSignals), 2},
    {"ENC4_HB", heartbeatId(encoderNode(3)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC4", GCMSC_CAN_SIGS(kHeartbeatSignals), 3},
    {"ENC5_HB", heartbeatId(encoderNode(4)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC5", GCMSC_CAN_SIGS(kHeartbeatSignals), 4},
    {"ENC6_HB", heartbeatId(encoderNode(5)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "ENC6", GCMSC_CAN_SIGS(kHeartbeatSignals), 5},
    {"AMP1_HB", heartbeatId(amplifierNode(0)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP1", GCMSC_CAN_SIGS(kHeartbeatSignals), 0},
    {"AMP2_HB", heartbeatId(amplifierNode(1)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP2", GCMSC_CAN_SIGS(kHeartbeatSignals), 1},
    {"AMP3_HB", heartbeatId(amplifierNode(2)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP3", GCMSC_CAN_SIGS(kHeartbeatSignals), 2},
    {"AMP4_HB", heartbeatId(amplifierNode(3)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP4", GCMSC_CAN_SIGS(kHeartbeatSignals), 3},
    {"AMP5_HB", heartbeatId(amplifierNode(4)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP5", GCMSC_CAN_SIGS(kHeartbeatSignals), 4},
    {"AMP6_HB", heartbeatId(amplifierNode(5)), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "AMP6", GCMSC_CAN_SIGS(kHeartbeatSignals), 5},
    {"FTS_HB", heartbeatId(kForceSensorNode), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "FTS", GCMSC_CAN_SIGS(kHeartbeatSignals), -1},
    {"HC_HB", heartbeatId(kHandControllerNode), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "HC", GCMSC_CAN_SIGS(kHeartbeatSignals), -1},
    {"GRIP_HB", heartbeatId(kGripperNode), 1, false, Kind::kHeartbeat, kHeartbeatPeriodUs, 0, "GRIP", GCMSC_CAN_SIGS(kHeartbeatSignals), -1},
};
// clang-format on
#undef GCMSC_CAN_SIGS
inline constexpr std::size_t kMessageCount = sizeof(kMessages) / sizeof(kMessages[0]);

/// kMessages' index of each standard identifier (kNoMessage: none), so that a frame's message is
/// found in one look-up (every frame, on the card and in host_sim).
inline constexpr std::uint8_t kNoMessage = 0xFF;
struct MessageIndex {
  std::uint8_t of[0x800];
};
[[nodiscard]] constexpr MessageIndex makeMessageIndex() noexcept {
  static_assert(kMessageCount < kNoMessage, "message indices fit in a byte");
  MessageIndex x{};
  for (auto& v : x.of) v = kNoMessage;
  for (std::size_t i = kMessageCount; i-- > 0;) {  // the first of equal ids wins, as a search
    if (kMessages[i].id < 0x800u) x.of[kMessages[i].id] = static_cast<std::uint8_t>(i);
  }
  return x;
}
inline constexpr MessageIndex kMessageIndex = makeMessageIndex();

/// The message with this id, or nullptr.
[[nodiscard]] constexpr const Message* findMessage(std::uint32_t id) noexcept {
  if (id >= 0x800u || kMessageIndex.of[id] == kNoMessage) return nullptr;
  return &kMessages[kMessageIndex.of[id]];
}

// ---- Bus layout: three CAN FD buses at 1 Mbit/s arbitration, 5 Mbit/s data (docs/can/protocol.md)
inline constexpr int kBusCount = 3;
inline constexpr std::uint32_t kNominalBitrate = 1000000;
inline constexpr std::uint32_t kDataBitrate = 5000000;
/// Bus of each node. The master is on every bus and sends a SYNC on each.
inline constexpr std::uint8_t kEncoderBus[kJoints] = {0, 0, 0, 1, 1, 1};
inline constexpr std::uint8_t kAmplifierBus[kJoints] = {0, 0, 0, 1, 1, 1};
inline constexpr std::uint8_t kForceSensorBus = 2;
inline constexpr std::uint8_t kHandControllerBus = 2;
/// The gripper sits at the wrist beside the F/T sensor: on their bus.
inline constexpr std::uint8_t kGripperBus = 2;

/// Which bus a message of the chosen layout travels on; -1 for SYNC and the master heartbeat
/// (they travel on every bus).
[[nodiscard]] constexpr int busOf(const Message& m) noexcept {
  if (m.axis >= 0 && m.sender[0] == 'E') return kEncoderBus[m.axis];
  if (m.axis >= 0) return kAmplifierBus[m.axis];  // AMPn_* and their RPDOs
  if (m.id == kForceTpdoId || m.id == emcyId(kForceSensorNode) ||
      m.id == heartbeatId(kForceSensorNode))
    return kForceSensorBus;
  if (m.sender[0] == 'H' || m.id == kHandRpdoId) return kHandControllerBus;
  if (m.sender[0] == 'G' || m.id == kGripperRpdoId) return kGripperBus;
  return -1;
}

}  // namespace gcmsc::can::protocol
