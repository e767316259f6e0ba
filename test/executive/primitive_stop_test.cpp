// The executive's stop hook ends a running GCMSC primitive with the matching result code.
#include "executive/primitive_stop.hpp"
#include "executive/driver_faults.hpp"

#include <gtest/gtest.h>

#include "core/arm/puma560.hpp"

namespace gcmsc::board {
namespace {

GcmscParams holdParams() {
  GcmscParams p;
  p.system.cartesianPeriod = 0.001;
  p.fusion.trajectory = false;
  p.trajectory.timeVelSel = TimeVelSel::kTime;
  p.trajectory.timeVelVal = 1.0;
  p.monitor.endTime = 10.0;
  return p;
}

TEST(PrimitiveStop, EachCauseHasItsResultCode) {
  EXPECT_EQ(primitiveResultFor(StopCause::kDeadlineMissed), GcmscResult::kDeadlineMissed);
  EXPECT_EQ(primitiveResultFor(StopCause::kWatchdogExpired), GcmscResult::kDeadlineMissed);
  EXPECT_EQ(primitiveResultFor(StopCause::kStopRequested), GcmscResult::kOperatorStop);
  EXPECT_EQ(primitiveResultFor(StopCause::kTaskFault), GcmscResult::kSensorFault);
  EXPECT_EQ(primitiveResultFor(StopCause::kSensorStale), GcmscResult::kSensorStale);
  EXPECT_EQ(primitiveResultFor(StopCause::kAmplifierFault), GcmscResult::kAmplifierFault);
  EXPECT_EQ(primitiveResultFor(StopCause::kHeartbeatLost), GcmscResult::kHeartbeatLost);
  EXPECT_EQ(primitiveResultFor(StopCause::kBusOff), GcmscResult::kBusOff);
  EXPECT_EQ(primitiveResultFor(StopCause::kHandControllerLost), GcmscResult::kHandControllerLost);
}

// Each typed driver fault alone, and the root cause when a cycle reports several.
TEST(DriverFaults, EachFaultBitHasItsStopCause) {
  EXPECT_EQ(stopCauseForFaults(0), StopCause::kNone);
  EXPECT_EQ(stopCauseForFaults(can::kFaultEncoderStale), StopCause::kSensorStale);
  EXPECT_EQ(stopCauseForFaults(can::kFaultAmplifierStale), StopCause::kSensorStale);
  EXPECT_EQ(stopCauseForFaults(can::kFaultForceStale), StopCause::kSensorStale);
  EXPECT_EQ(stopCauseForFaults(can::kFaultAmplifierFault), StopCause::kAmplifierFault);
  EXPECT_EQ(stopCauseForFaults(can::kFaultHeartbeatMissing), StopCause::kHeartbeatLost);
  EXPECT_EQ(stopCauseForFaults(can::kFaultNodeNotOperational), StopCause::kHeartbeatLost);
  EXPECT_EQ(stopCauseForFaults(can::kFaultBusOff), StopCause::kBusOff);
  EXPECT_EQ(stopCauseForFaults(can::kFaultHandControllerStale), StopCause::kHandControllerLost);
  EXPECT_EQ(stopCauseForFaults(can::kFaultHandControllerLost), StopCause::kHandControllerLost);
  EXPECT_EQ(stopCauseForFaults(can::kFaultForceSaturated), StopCause::kTaskFault);
  EXPECT_EQ(stopCauseForFaults(can::kFaultDeviceEmcy), StopCause::kTaskFault);
  // A bus-off makes the bus's samples stale and its nodes silent: bus-off is the cause.
  EXPECT_EQ(stopCauseForFaults(can::kFaultBusOff | can::kFaultEncoderStale |
                               can::kFaultHeartbeatMissing | can::kFaultHandControllerStale),
            StopCause::kBusOff);
  EXPECT_EQ(stopCauseForFaults(can::kFaultAmplifierFault | can::kFaultAmplifierStale),
            StopCause::kAmplifierFault);
  EXPECT_EQ(stopCauseForFaults(can::kFaultEncoderStale | can::kFaultHandControllerStale),
            StopCause::kSensorStale);
  EXPECT_STREQ(toString(StopCause::kHandControllerLost), "hand_controller_lost");
  EXPECT_STREQ(toString(ExecState::kStopping), "stopping");
}

TEST(DriverFaults, HandControllerFaultsConcernOnlyATeleoperatingPrimitive) {
  can::FaultSet f;
  f.bits =
      can::kFaultHandControllerStale | can::kFaultHandControllerLost | can::kFaultHeartbeatMissing;
  f.heartbeat_missing = static_cast<std::uint16_t>(1u << can::kHandNodeIndex);
  EXPECT_EQ(stopCauseForFaults(relevantFaults(f, true).bits), StopCause::kHeartbeatLost);
  EXPECT_EQ(relevantFaults(f, false).bits, 0u);
  EXPECT_EQ(stopCauseForFaults(relevantFaults(f, false).bits), StopCause::kNone);
  // Another node's heartbeat and every other fault are kept.
  f.heartbeat_missing =
      static_cast<std::uint16_t>(f.heartbeat_missing | (1u << can::kForceNodeIndex));
  f.bits |= can::kFaultEncoderStale;
  const can::FaultSet r = relevantFaults(f, false);
  EXPECT_EQ(r.bits, can::kFaultHeartbeatMissing | can::kFaultEncoderStale);
  EXPECT_EQ(r.heartbeat_missing, 1u << can::kForceNodeIndex);
  EXPECT_EQ(stopCauseForFaults(r.bits), StopCause::kHeartbeatLost);
}

// The hand controller's EMCY concerns only a teleoperating primitive; another sensor's EMCY
// stops every primitive (gcmsc-faults seed 489 draws a hand-controller EMCY on the autonomous
// door_close, which must carry on).
TEST(DriverFaults, HandControllerEmcyConcernsOnlyATeleoperatingPrimitive) {
  can::FaultSet f;
  f.bits = can::kFaultDeviceEmcy;
  f.sensor_emcy = static_cast<std::uint16_t>(1u << can::kHandNodeIndex);
  EXPECT_EQ(stopCauseForFaults(relevantFaults(f, true).bits), StopCause::kTaskFault);
  EXPECT_EQ(relevantFaults(f, false).bits, 0u);
  f.sensor_emcy = static_cast<std::uint16_t>(f.sensor_emcy | (1u << can::kForceNodeIndex));
  const can::FaultSet r = relevantFaults(f, false);
  EXPECT_EQ(r.bits, can::kFaultDeviceEmcy);
  EXPECT_EQ(r.sensor_emcy, 1u << can::kForceNodeIndex);
  EXPECT_EQ(stopCauseForFaults(r.bits), StopCause::kTaskFault);
}

TEST(PrimitiveStop, HookAbortsARunningPrimitiveWithDeadlineMissed) {
  static Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(holdParams(), puma560::homeQ()).ok());
  GcmscInputs in;
  in.q = puma560::homeQ();
  in.wrench_valid = true;
  in.hand_valid = true;
  GcmscOutputs out;
  ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
  abortPrimitiveOnStop(&g, StopCause::kDeadlineMissed);
  EXPECT_EQ(g.step(in, out), GcmscResult::kDeadlineMissed);
  EXPECT_EQ(g.result(), GcmscResult::kDeadlineMissed);
  // A later cause does not overwrite the first.
  abortPrimitiveOnStop(&g, StopCause::kTaskFault);
  EXPECT_EQ(g.result(), GcmscResult::kDeadlineMissed);
}

}  // namespace
}  // namespace gcmsc::board
