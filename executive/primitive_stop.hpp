// How an executive stop ends the GCMSC primitive: each executive cause maps to the primitive's
// own result code, given to Gcmsc::abort() by the stop hook of the task that owns the primitive.
#pragma once

#include "executive/executive.hpp"
#include "core/gcmsc/gcmsc.hpp"

namespace gcmsc::board {

/// The primitive's result code for an executive stop cause.
constexpr GcmscResult primitiveResultFor(StopCause cause) {
  switch (cause) {
    case StopCause::kDeadlineMissed:
    case StopCause::kWatchdogExpired:
      return GcmscResult::kDeadlineMissed;
    case StopCause::kStopRequested:
      return GcmscResult::kOperatorStop;
    case StopCause::kTaskFault:
      return GcmscResult::kSensorFault;
    case StopCause::kSensorStale:
      return GcmscResult::kSensorStale;
    case StopCause::kAmplifierFault:
      return GcmscResult::kAmplifierFault;
    case StopCause::kHeartbeatLost:
      return GcmscResult::kHeartbeatLost;
    case StopCause::kBusOff:
      return GcmscResult::kBusOff;
    case StopCause::kHandControllerLost:
      return GcmscResult::kHandControllerLost;
    case StopCause::kPrimitiveEnded:
    case StopCause::kNone:
      break;
  }
  return GcmscResult::kAborted;
}

/// Stop hook for Executive::setStopHook with a Gcmsc as context (ignored when not running).
inline void abortPrimitiveOnStop(void* gcmsc, StopCause cause) {
  if (cause == StopCause::kPrimitiveEnded) return;  // it already ended with its own code
  static_cast<Gcmsc*>(gcmsc)->abort(primitiveResultFor(cause));
}

}  // namespace gcmsc::board
