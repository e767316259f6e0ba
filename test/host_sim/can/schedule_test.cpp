// The bus schedule: worst-case arithmetic (gcmsc-busload) for the chosen layout and the
// alternatives, and the simulated bus running the real exchange agrees with it.
#include <gtest/gtest.h>

#include "host_sim/can/bus_schedule.hpp"
#include "host_sim/can/can_rig.hpp"

using namespace gcmsc;
using namespace gcmsc::hostsim;
namespace p = can::protocol;

TEST(Schedule, ChosenLayoutIsAtMost70PercentAndMeetsTheBudget) {
  const LayoutFigures lf = analyse(LayoutKind::kChosen);
  ASSERT_EQ(lf.buses, 3);
  for (int b = 0; b < lf.buses; ++b) {
    EXPECT_LE(lf.bus[b].load_worst, 0.70) << "can" << b;
    EXPECT_GE(lf.bus[b].load_worst, lf.bus[b].load_cyclic);
  }
  EXPECT_TRUE(lf.meetsBudget());
  // Hand arithmetic for can0: SYNC (classical, 1 B) 65 us + 6 x 56.6 us TPDO + 3 x 52.6 us RPDO.
  EXPECT_EQ(lf.bus[0].cyclic_ns_per_cycle, 65000 + 6 * 56600 + 3 * 52600);
  EXPECT_EQ(lf.bus[0].frames_per_cycle, 10);
  // can2: SYNC + F/T, HC TPDOs and HC RPDO (16 B FD, 72.6 us) + gripper TPDO and RPDO (8 B).
  EXPECT_EQ(lf.bus[2].cyclic_ns_per_cycle, 65000 + 3 * 72600 + 2 * 56600);
  EXPECT_EQ(lf.bus[2].frames_per_cycle, 6);
  EXPECT_EQ(lf.bus[2].nodes, 3);
}

TEST(Schedule, RejectedAlternativesReallyDoNotFit) {
  EXPECT_GT(analyse(LayoutKind::kSingleFd).worstLoad(), 1.0);
  EXPECT_GT(analyse(LayoutKind::kClassicalTwoJoints).worstLoad(), 0.70);
  // The classical layout splits 16-byte messages into two frames.
  int frames = 0;
  EXPECT_EQ(messageNs(*p::findMessage(p::kForceTpdoId), false, {1000000, 1000000}, &frames),
            2 * 135000);
  EXPECT_EQ(frames, 2);
}

namespace {
// Latest end of frame, relative to its cycle start, per bus and phase.
struct PhaseSink : FrameSink {
  std::int64_t sensor_end[3] = {}, command_end[3] = {};
  void onFrame(int bus, const can::Frame& f) override {
    const p::Message* m = p::findMessage(f.id);
    if (m == nullptr) return;
    const std::int64_t rel = f.timestamp_ns % CanRig::kPeriodNs;
    if (m->kind == p::Kind::kAmpRpdo || m->kind == p::Kind::kHandRpdo ||
        m->kind == p::Kind::kGripperRpdo) {
      if (rel > command_end[bus]) command_end[bus] = rel;
    } else if (m->period_us == p::kCyclePeriodUs) {
      if (rel > sensor_end[bus]) sensor_end[bus] = rel;
    }
  }
};
}  // namespace

TEST(Schedule, SimulatedBusMeasuresTheAnalysedLoadAndLatency) {
  CanRig rig(exampleForceCalibration());
  PhaseSink sink;
  rig.setSink(&sink);
  CanPlantState plant;
  can::AmplifierCommand amps[6];
  can::HandCommand hand;
  const int cycles = 100;  // 100 ms: exactly five heartbeat periods
  for (int k = 0; k < cycles; ++k) {
    rig.beginCycle(k * CanRig::kPeriodNs, plant);
    for (int j = 0; j < 6; ++j)
      amps[j].controlword = can::enableControlword(rig.master().amplifier(j).statusword);
    rig.endCycle(amps, hand);
  }
  EXPECT_FALSE(rig.faults().any());
  const LayoutFigures lf = analyse(LayoutKind::kChosen);
  for (int b = 0; b < 3; ++b) {
    SCOPED_TRACE(b);
    const SimBusStats& st = rig.bus(b).stats();
    EXPECT_EQ(st.window_ns, cycles * CanRig::kPeriodNs);
    EXPECT_EQ(st.error_frames, 0u);
    // No EMCY in a fault-free run: the measured load is the cyclic + heartbeat arithmetic.
    EXPECT_NEAR(st.load(), lf.bus[b].load_cyclic, 1e-9);
    EXPECT_LE(st.load(), lf.bus[b].load_worst);
    // The TPDO burst starts when the devices have seen SYNC (<= one rig step later).
    EXPECT_GE(sink.sensor_end[b], lf.bus[b].sensor_phase_nominal_ns);
    EXPECT_LE(sink.sensor_end[b], lf.bus[b].sensor_phase_worst_ns + CanRig::kStepNs);
    EXPECT_LE(sink.sensor_end[b], kSensorDeadlineNs);
    EXPECT_GE(sink.command_end[b] - CanRig::kSensorWindowNs, lf.bus[b].command_phase_nominal_ns);
    EXPECT_LE(sink.command_end[b] - CanRig::kSensorWindowNs, lf.bus[b].command_phase_worst_ns);
    for (const auto& m : p::kMessages) {
      if (m.kind == p::Kind::kAmpRpdo && p::busOf(m) == b) {
        EXPECT_LE(st.worst_latency_ns[m.id], lf.bus[b].command_phase_worst_ns);
      }
    }
  }
}
