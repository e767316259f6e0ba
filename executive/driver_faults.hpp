// Which executive stop a set of typed driver faults (can::CanSupervisor, every servo cycle)
// causes. One cause per stop: when a cycle reports several faults, the root cause wins
// (a bus-off also makes every sample on that bus stale; a muted node is stale long before its
// heartbeat times out):
//   bus_off                                   -> kBusOff
//   amplifier_fault                           -> kAmplifierFault
//   heartbeat_missing, node_not_operational   -> kHeartbeatLost
//   encoder/amplifier/force stale             -> kSensorStale
//   hand_controller_stale, hand_controller_lost -> kHandControllerLost (a missing hand-controller
//                                                sample ends the primitive as a loss at once;
//                                                the supervisor's 5-cycle "lost" maps the same)
//   force_saturated, device_emcy              -> kTaskFault (the primitive's kSensorFault; the
//                                                hand controller's EMCY only while teleoperating)
// Header-only, no heap: the same code on the board, the firmware and in host_sim.
#pragma once

#include <cstdint>

#include "executive/executive.hpp"
#include "drivers/devices/can_master.hpp"

namespace gcmsc::board {

/// Stable names (logs, result.json).
constexpr const char* toString(StopCause c) {
  switch (c) {
    case StopCause::kNone:
      return "none";
    case StopCause::kStopRequested:
      return "stop_requested";
    case StopCause::kDeadlineMissed:
      return "deadline_missed";
    case StopCause::kWatchdogExpired:
      return "watchdog_expired";
    case StopCause::kTaskFault:
      return "task_fault";
    case StopCause::kPrimitiveEnded:
      return "primitive_ended";
    case StopCause::kSensorStale:
      return "sensor_stale";
    case StopCause::kAmplifierFault:
      return "amplifier_fault";
    case StopCause::kHeartbeatLost:
      return "heartbeat_lost";
    case StopCause::kBusOff:
      return "bus_off";
    case StopCause::kHandControllerLost:
      return "hand_controller_lost";
  }
  return "?";
}

constexpr const char* toString(ExecState s) {
  switch (s) {
    case ExecState::kInit:
      return "init";
    case ExecState::kIdle:
      return "idle";
    case ExecState::kRunning:
      return "running";
    case ExecState::kStopping:
      return "stopping";
    case ExecState::kFault:
      return "fault";
  }
  return "?";
}

/// The stop cause of a FaultSet::bits value (kNone for 0).
constexpr StopCause stopCauseForFaults(std::uint32_t bits) {
  if (bits == 0) return StopCause::kNone;
  if (bits & can::kFaultBusOff) return StopCause::kBusOff;
  if (bits & can::kFaultAmplifierFault) return StopCause::kAmplifierFault;
  if (bits & (can::kFaultHeartbeatMissing | can::kFaultNodeNotOperational)) {
    return StopCause::kHeartbeatLost;
  }
  if (bits & (can::kFaultEncoderStale | can::kFaultAmplifierStale | can::kFaultForceStale)) {
    return StopCause::kSensorStale;
  }
  if (bits & (can::kFaultHandControllerStale | can::kFaultHandControllerLost)) {
    return StopCause::kHandControllerLost;
  }
  return StopCause::kTaskFault;
}

/// The faults that concern the running primitive. With teleoperation off nothing reads the hand
/// controller (core checks its samples only when fusion.teleop is on), so its stale and lost
/// samples, its EMCY and its node's heartbeat and NMT state are left out: the supervisor still
/// counts them, but an operator unplugging the hand controller does not stop an autonomous task.
/// Every other fault is kept.
inline can::FaultSet relevantFaults(const can::FaultSet& f, bool hand_controller_in_use) {
  if (hand_controller_in_use) return f;
  can::FaultSet r = f;
  const auto hc = static_cast<std::uint16_t>(1u << can::kHandNodeIndex);
  r.heartbeat_missing = static_cast<std::uint16_t>(r.heartbeat_missing & ~hc);
  r.not_operational = static_cast<std::uint16_t>(r.not_operational & ~hc);
  r.sensor_emcy = static_cast<std::uint16_t>(r.sensor_emcy & ~hc);
  r.bits &= ~(can::kFaultHandControllerStale | can::kFaultHandControllerLost |
              can::kFaultHeartbeatMissing | can::kFaultNodeNotOperational | can::kFaultDeviceEmcy);
  if (r.heartbeat_missing != 0) r.bits |= can::kFaultHeartbeatMissing;
  if (r.not_operational != 0) r.bits |= can::kFaultNodeNotOperational;
  if (r.sensor_emcy != 0) r.bits |= can::kFaultDeviceEmcy;
  return r;
}

/// Reports this cycle's driver faults to the executive (nothing if there are none). Returns
/// the cause reported. f: the faults that concern the primitive (relevantFaults).
inline StopCause reportDriverFaults(Executive& exec, const can::FaultSet& f) {
  const StopCause c = stopCauseForFaults(f.bits);
  if (c != StopCause::kNone) exec.reportFault(c, f.bits);
  return c;
}

}  // namespace gcmsc::board
