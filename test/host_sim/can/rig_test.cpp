// CanMaster + CanSupervisor against the device emulators over the simulated three-bus layout:
// nominal servo cycles, bad-frame counting, and every typed fault within one cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "host_sim/can/can_rig.hpp"

#include <vector>

using namespace gcmsc;
using can::FaultBit;
using hostsim::CanPlantState;
using hostsim::CanRig;
namespace p = can::protocol;

namespace {

struct Harness {
  CanRig rig{hostsim::exampleForceCalibration()};
  CanPlantState plant;
  can::AmplifierCommand amps[6];
  can::HandCommand hand;
  std::int64_t t = 0;
  double torque[6] = {1.5, -2.25, 10.0, 0.5, -0.75, 0.01};

  Harness() {
    for (int j = 0; j < 6; ++j) {
      plant.q[j] = 0.2 * j - 0.5;
      plant.qd[j] = 0.1 * j;
      plant.hc_q[j] = -0.05 * j;
    }
    const double w[6] = {12.0, -30.0, 55.5, 1.2, -0.8, 0.3};
    for (int i = 0; i < 6; ++i) plant.wrench_sensor[i] = w[i];
  }
  // One servo cycle with the executive's usual logic: enable sequence, then torque.
  void cycle() {
    rig.beginCycle(t, plant);
    for (int j = 0; j < 6; ++j) {
      amps[j].controlword = can::enableControlword(rig.master().amplifier(j).statusword);
      amps[j].torque_nm = torque[j];
    }
    hand.enable = true;
    for (int i = 0; i < 6; ++i) hand.torques_nm[i] = 0.1 * (i + 1);
    rig.endCycle(amps, hand);
    t += CanRig::kPeriodNs;
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) cycle();
  }
};

}  // namespace

TEST(CanRig, NominalCyclesDeliverThePlantAndApplyTheCommands) {
  Harness h;
  h.run(10);
  const auto& m = h.rig.master();
  EXPECT_FALSE(h.rig.faults().any()) << std::hex << h.rig.faults().bits;
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(m.encoder(j).angle_rad, h.plant.q[j], p::kEncoderScale);
    EXPECT_NEAR(m.encoder(j).velocity_rad_s, h.plant.qd[j], 0.0005);
    EXPECT_EQ(m.encoder(j).sync_counter, m.syncCounter());
    EXPECT_GT(m.encoder(j).t_ns, h.t - CanRig::kPeriodNs);  // stamped in this cycle
    EXPECT_TRUE(m.amplifier(j).enabled());
    EXPECT_NEAR(m.amplifier(j).torque_nm, h.torque[j], 0.005);
    EXPECT_NEAR(h.rig.actuation().joint_torque_nm[j], h.torque[j], 0.005);
    EXPECT_NEAR(m.hand().angles_rad[j], h.plant.hc_q[j], 0.0001);
    EXPECT_NEAR(h.rig.actuation().hc_torque_nm[j], 0.1 * (j + 1), 0.0005);
  }
  // The wrench through counts and the dense calibration matrix, to count resolution.
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(m.force().wrench[i], h.plant.wrench_sensor[i], i < 3 ? 0.1 : 0.002) << i;
  EXPECT_TRUE(h.rig.actuation().hc_enabled);
  const auto& c = m.counters();
  EXPECT_EQ(c.unknown_id + c.wrong_length + c.wrong_format + c.out_of_range + c.stale +
                c.duplicate + c.wrong_bus,
            0u);
  EXPECT_EQ(c.tx_failures, 0u);
}

TEST(CanRig, DeadManReleaseStopsForceReflection) {
  Harness h;
  h.run(5);
  h.plant.hc_dead_man = false;
  h.run(2);
  EXPECT_FALSE(h.rig.master().hand().dead_man);
  EXPECT_FALSE(h.rig.actuation().hc_enabled);
  EXPECT_EQ(h.rig.actuation().hc_torque_nm[3], 0.0);
}

TEST(CanRig, MalformedFramesAreCountedAndDropped) {
  Harness h;
  h.run(5);
  const double before = h.rig.master().encoder(0).angle_rad;
  auto& rogue = h.rig.bus(0).port(7);
  can::Frame f;
  can::EncoderSample s;
  s.angle_rad = 1.0;
  s.sync_counter = 1;
  ASSERT_EQ(can::encodeEncoder(0, s, true, f), can::EncodeStatus::kOk);
  can::Frame bad_len = f;
  bad_len.len = 6;
  can::Frame unknown = f;
  unknown.id = 0x555;
  can::Frame classical = f;
  classical.flags = 0;
  can::Frame range = f;
  range.data[3] = 0x7F;  // position ~ +2048 turns
  can::Frame stale = f;  // SYNC counter 1: not the current cycle's
  can::Frame wrong_bus;
  ASSERT_EQ(can::encodeEncoder(4, s, true, wrong_bus),
            can::EncodeStatus::kOk);  // joint 5 lives on bus 1
  h.rig.beginCycle(h.t,
                   h.plant);  // frames below arrive after the poll: next cycle's poll sees them
  for (const can::Frame* x : {&bad_len, &unknown, &classical, &range, &stale, &wrong_bus})
    ASSERT_EQ(rogue.send(*x), can::SendStatus::kOk);
  h.rig.endCycle(h.amps, h.hand);
  h.t += CanRig::kPeriodNs;
  h.cycle();
  const auto& c = h.rig.master().counters();
  EXPECT_EQ(c.wrong_length, 1u);
  EXPECT_EQ(c.unknown_id, 1u);
  EXPECT_EQ(c.wrong_format, 1u);
  EXPECT_EQ(c.out_of_range, 1u);
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.wrong_bus, 1u);
  EXPECT_NEAR(h.rig.master().encoder(0).angle_rad, before, p::kEncoderScale);
}

TEST(CanRig, StaleEncoderDetectedInTheSameCycle) {
  Harness h;
  h.run(5);
  h.rig.devices().encoder(2).faults.mute = true;
  h.cycle();
  const auto& f = h.rig.faults();
  EXPECT_TRUE(f.has(can::kFaultEncoderStale));
  EXPECT_EQ(f.encoder_stale, 1u << 2);
  h.rig.devices().encoder(2).faults.mute = false;
  h.cycle();
  EXPECT_FALSE(h.rig.faults().has(can::kFaultEncoderStale));
}

TEST(CanRig, RepeatedOldCounterIsStaleNotFresh) {
  Harness h;
  h.run(5);
  h.rig.devices().forceSensor().faults.counter_offset = -1;  // sends last cycle's counter
  h.cycle();
  EXPECT_TRUE(h.rig.faults().has(can::kFaultForceStale));
  EXPECT_GE(h.rig.master().counters().stale, 1u);
}

TEST(CanRig, AmplifierFaultReachesTheSupervisorWithItsCode) {
  Harness h;
  h.run(6);
  h.rig.devices().amplifier(4).injectFault(0x2310);  // CiA 402 overcurrent
  h.cycle();
  const auto& f = h.rig.faults();
  EXPECT_TRUE(f.has(can::kFaultAmplifierFault));
  EXPECT_EQ(f.amplifier_fault, 1u << 4);
  EXPECT_EQ(f.amplifier_emcy[4], 0x2310);
  EXPECT_EQ(h.rig.actuation().joint_torque_nm[4], 0.0);
}

TEST(CanRig, AmplifierFaultsOnRpdoTimeout) {
  Harness h;
  h.run(6);
  can::AmplifierCommand none[6];
  for (int k = 0; k < 5; ++k) {
    h.rig.beginCycle(h.t, h.plant);
    // The executive stops sending (e.g. overrun): send only the hand command via a bogus amp id
    // set.
    h.t += CanRig::kPeriodNs;
    h.rig.beginCycle(h.t, h.plant);
    h.rig.endCycle(h.amps, h.hand);
    h.t += CanRig::kPeriodNs;
    (void)none;
  }
  // Every second cycle had no RPDO: never more than 1 missing in a row -> still enabled.
  EXPECT_FALSE(h.rig.faults().has(can::kFaultAmplifierFault));
  for (int k = 0; k < 4; ++k) {
    h.rig.beginCycle(h.t, h.plant);
    h.t += CanRig::kPeriodNs;
  }
  h.rig.beginCycle(h.t, h.plant);
  EXPECT_TRUE(h.rig.faults().has(can::kFaultAmplifierFault));
  EXPECT_EQ(h.rig.faults().amplifier_emcy[0], 0x8250);
}

TEST(CanRig, HandControllerLossAfterFiveCycles) {
  Harness h;
  h.run(5);
  h.rig.devices().handController().faults.mute = true;
  for (int k = 1; k <= 5; ++k) {
    h.cycle();
    EXPECT_TRUE(h.rig.faults().has(can::kFaultHandControllerStale));
    EXPECT_EQ(h.rig.faults().has(can::kFaultHandControllerLost),
              k >= can::CanMaster::kHandLossCycles)
        << k;
  }
}

TEST(CanRig, MissingHeartbeatAfterConsumerTime) {
  Harness h;
  h.run(5);
  h.rig.devices().amplifier(1).faults.no_heartbeat = true;
  int first = -1;
  for (int k = 0; k < 80 && first < 0; ++k) {
    h.cycle();
    if (h.rig.faults().has(can::kFaultHeartbeatMissing)) first = k;
  }
  ASSERT_GE(first, 0);
  EXPECT_EQ(h.rig.faults().heartbeat_missing, 1u << can::amplifierNodeIndex(1));
  // Last heartbeat at most one producer period before the switch; consumer time 50 ms.
  EXPECT_GE(first, 50 - 20 - 1);
  EXPECT_LE(first, 51);
}

TEST(CanRig, BusOffOfTheMasterPortIsAFault) {
  Harness h;
  h.run(5);
  hostsim::FaultRule off;
  off.kind = hostsim::FaultKind::kBusOff;
  off.port = 0;
  ASSERT_TRUE(h.rig.bus(1).addFault(off));
  h.cycle();
  const auto& f = h.rig.faults();
  EXPECT_TRUE(f.has(can::kFaultBusOff));
  EXPECT_EQ(f.bus_off, 1u << 1);
  EXPECT_TRUE(f.has(can::kFaultEncoderStale));  // joints 4-6 got no SYNC
  EXPECT_EQ(f.encoder_stale, 0x38u);
}

namespace {
struct FrameRecord final : hostsim::FrameSink {
  struct Entry {
    int bus;
    can::Frame f;
  };
  std::vector<Entry> frames;
  void onFrame(int bus, const can::Frame& f) override { frames.push_back({bus, f}); }
};

// Frames on every bus over n cycles, with an amplifier fault, a muted encoder and a forced
// bus-off of an amplifier port on the way (idle stretches, EMCY, heartbeats, bus-off).
std::vector<FrameRecord::Entry> recordRun(bool skip, int n, bool filters = true) {
  Harness h;
  FrameRecord rec;
  h.rig.setSkipIdleSteps(skip);
  h.rig.setDeviceFilters(filters);
  h.rig.setSink(&rec);
  for (int k = 0; k < n; ++k) {
    if (k == 120) h.rig.devices().amplifier(2).injectFault(0x2310);
    if (k == 150) h.rig.devices().encoder(4).faults.mute = true;
    if (k == 170) {
      hostsim::FaultRule r;
      r.kind = hostsim::FaultKind::kBusOff;
      r.port = hostsim::amplifierPortOf(1);
      EXPECT_TRUE(h.rig.bus(p::kAmplifierBus[1]).addFault(r));
    }
    h.plant.q[0] += 1e-4;
    h.cycle();
  }
  h.rig.setSink(nullptr);
  return rec.frames;
}

void expectSameFrames(const std::vector<FrameRecord::Entry>& ref,
                      const std::vector<FrameRecord::Entry>& fast) {
  ASSERT_GT(ref.size(), 260u * 20u);  // ~24 frames a cycle
  ASSERT_EQ(ref.size(), fast.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ASSERT_EQ(ref[i].bus, fast[i].bus) << i;
    ASSERT_EQ(ref[i].f.id, fast[i].f.id) << i;
    ASSERT_EQ(ref[i].f.timestamp_ns, fast[i].f.timestamp_ns) << i;
    ASSERT_EQ(ref[i].f.len, fast[i].f.len) << i;
    for (int b = 0; b < ref[i].f.len; ++b) ASSERT_EQ(ref[i].f.data[b], fast[i].f.data[b]) << i;
  }
}
}  // namespace

TEST(CanRig, SkippingIdleStepsGivesTheSameFramesAtTheSameTimes) {
  expectSameFrames(recordRun(false, 260), recordRun(true, 260));
}

// The device ports' acceptance filters only spare the emulators frames they skipped anyway.
TEST(CanRig, DeviceFiltersGiveTheSameFramesAtTheSameTimes) {
  expectSameFrames(recordRun(false, 260, false), recordRun(true, 260, true));
}
