// The primitive's result codes, segments and threshold monitors, each declared once with its
// stable name (core/enum_names.hpp). The names appear in logs, result.json, CSV and the
// uplink's session logs; the values are on the wire (messages.hpp): append, never reorder.
#pragma once

#include <cstdint>

#include "core/enum_names.hpp"

namespace gcmsc {

/// Why the primitive stopped (paper VI: one unique code per cause). kRunning while active,
/// kIdle before the first start(). The codes after kAborted are set by the executive through
/// abort() when a typed driver fault stops the arm (executive/driver_faults.hpp maps
/// can::FaultSet to them).
#define GCMSC_RESULTS(X)                                                                      \
  X(kIdle, "idle")                        /* never started */                                 \
  X(kRunning, "running")                  /* active */                                        \
  X(kPosThreshold, "pos_threshold")       /* |trDel p| > posThreshold */                      \
  X(kOrientThreshold, "orient_threshold") /* equivalent angle of trDel > orientThreshold */   \
  X(kForceThreshold, "force_threshold")   /* |contact force| in FORCE > forceThreshold */     \
  X(kTorqueThreshold, "torque_threshold") /* |contact torque| in FORCE > torqueThreshold */   \
  /* a joint within jSafetyLimit of a joint limit or singularity */                           \
  X(kJointSafetyLimit, "joint_safety_limit")                                                  \
  /* all selected termination conditions satisfied in the ending segment */                   \
  X(kEndConditionsMet, "end_conditions_met")                                                  \
  X(kEndTime, "end_time")           /* ending segment ran endTime without meeting them */     \
  X(kOperatorStop, "operator_stop") /* operator stop (input flag or stop()) */                \
  X(kInvalidParameters, "invalid_parameters") /* start() rejected the set (nothing moved) */  \
  X(kIkFailure, "ik_failure")     /* commanded trTn unreachable or beyond a joint limit */    \
  X(kSensorFault, "sensor_fault") /* a needed sample invalid, too old, non-finite, flagged */ \
  X(kDeadlineMissed, "deadline_missed") /* set by the executive through abort() */            \
  X(kLinkLoss, "link_loss")             /* set by the executive/uplink through abort() */     \
  X(kAborted, "aborted")                /* any other external abort */                        \
  /* an encoder, amplifier or F/T sample missed its servo cycle */                            \
  X(kSensorStale, "sensor_stale")                                                             \
  /* an amplifier reported a fault (statusword fault bit or EMCY) */                          \
  X(kAmplifierFault, "amplifier_fault")                                                       \
  /* a node's heartbeat missed its consumer time, or it left operational */                   \
  X(kHeartbeatLost, "heartbeat_lost")                                                         \
  X(kBusOff, "bus_off") /* a CAN controller went bus-off */                                   \
  /* hand-controller samples missing (this cycle, or for 5 cycles) */                         \
  X(kHandControllerLost, "hand_controller_lost")                                              \
  /* the tool came nearer an obstacle than safetyDistance (virtual force field monitor) */    \
  X(kObstacleDistance, "obstacle_distance")                                                   \
  /* the operator ended a teleoperating primitive (the hand controller's end button): a */    \
  /* normal end, the motion stays where the operator left it */                               \
  X(kOperatorEnd, "operator_end")

enum class GcmscResult : std::uint8_t { GCMSC_RESULTS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(GcmscResult, GCMSC_RESULTS)
/// The highest GcmscResult value (for range checks of decoded codes and loops over them).
inline constexpr GcmscResult kLastGcmscResult = GcmscResult::kOperatorEnd;
static_assert(static_cast<std::size_t>(kLastGcmscResult) + 1 == enumCount<GcmscResult>(),
              "kLastGcmscResult is the last result code");
// toString(GcmscResult): "pos_threshold", "end_conditions_met", ...

#define GCMSC_SEGMENTS(X) \
  X(kIdle, "idle")        \
  X(kNominal, "nominal")  \
  X(kEnding, "ending")    \
  X(kStopped, "stopped")

enum class GcmscSegment : std::uint8_t { GCMSC_SEGMENTS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(GcmscSegment, GCMSC_SEGMENTS)

/// Threshold monitors, for "the monitor nearest to firing".
#define GCMSC_MONITORS(X)                    \
  X(kNone, "none")                           \
  X(kPosThreshold, "pos_threshold")          \
  X(kOrientThreshold, "orient_threshold")    \
  X(kForceThreshold, "force_threshold")      \
  X(kTorqueThreshold, "torque_threshold")    \
  X(kJointSafetyLimit, "joint_safety_limit") \
  X(kObstacleDistance, "obstacle_distance")

enum class GcmscMonitor : std::uint8_t { GCMSC_MONITORS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(GcmscMonitor, GCMSC_MONITORS)

}  // namespace gcmsc
