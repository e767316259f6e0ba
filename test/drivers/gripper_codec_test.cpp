// The gripper's messages (GRIP_TPDO1, GRIP_RPDO1, its EMCY and heartbeat): codec round trips
// against the DBC, malformed frames rejected by the codec and counted and dropped by CanMaster.
#include <gtest/gtest.h>

#include <cstring>

#include "drivers/devices/can_master.hpp"
#include "drivers/devices/codec.hpp"
#include "test/drivers/dbc_parser.hpp"
#include "test/drivers/fake_can_net.hpp"

namespace p = gcmsc::can::protocol;
using namespace gcmsc::can;

TEST(GripperCodec, StatusRoundTripQuantisedAndDecodedByTheDbc) {
  GripperStatus s;
  s.width_m = 0.0312345;  // 31.2345 mm -> 0.01 mm steps
  s.finger_force_n = -12.346;
  s.state = p::kGripStateHolding;
  s.sync_counter = 201;
  Frame f;
  ASSERT_EQ(encodeGripper(s, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x1D0u);
  EXPECT_EQ(f.len, 8);
  EXPECT_TRUE(f.isFd());
  GripperStatus o;
  ASSERT_EQ(decodeGripper(f, o), DecodeStatus::kOk);
  EXPECT_NEAR(o.width_m, 0.03123, 1e-12);
  EXPECT_NEAR(o.finger_force_n, -12.35, 1e-9);  // 0.01 N steps, rounded to nearest
  EXPECT_EQ(o.state, p::kGripStateHolding);
  EXPECT_FALSE(o.error);
  EXPECT_EQ(o.sync_counter, 201);

  const dbc::File d = dbc::parse(std::string(GCMSC_SOURCE_DIR) + "/docs/can/gcmsc.dbc");
  ASSERT_EQ(d.error, "");
  const dbc::Message* m = d.find(p::kGripperTpdoId);
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(dbc::decode(m->signals[0], f.data), 0.03123, 1e-12);
  EXPECT_NEAR(dbc::decode(m->signals[1], f.data), -12.35, 1e-9);
  EXPECT_EQ(dbc::decode(m->signals[2], f.data), 3.0);
  EXPECT_EQ(dbc::decode(m->signals[4], f.data), 201.0);
}

TEST(GripperCodec, CommandRoundTripAndDbc) {
  GripperCommand c;
  c.mode = p::kGripModeGrasp;
  c.fault_reset = true;
  c.target_width_m = 0.0805;
  c.force_limit_n = 35.5;
  c.speed_m_s = 0.025;
  c.sync_counter = 17;
  Frame f;
  ASSERT_EQ(encodeGripperCommand(c, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x250u);
  GripperCommand o;
  ASSERT_EQ(decodeGripperCommand(f, o), DecodeStatus::kOk);
  EXPECT_EQ(o.mode, p::kGripModeGrasp);
  EXPECT_TRUE(o.fault_reset);
  EXPECT_NEAR(o.target_width_m, 0.0805, 1e-12);
  EXPECT_NEAR(o.force_limit_n, 35.5, 1e-12);
  EXPECT_NEAR(o.speed_m_s, 0.025, 1e-12);
  EXPECT_EQ(o.sync_counter, 17);
  const dbc::File d = dbc::parse(std::string(GCMSC_SOURCE_DIR) + "/docs/can/gcmsc.dbc");
  const dbc::Message* m = d.find(p::kGripperRpdoId);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(dbc::decode(m->signals[0], f.data), 2.0);
  EXPECT_EQ(dbc::decode(m->signals[1], f.data), 1.0);
  EXPECT_NEAR(dbc::decode(m->signals[3], f.data), 35.5, 1e-9);
}

TEST(GripperCodec, OutOfRangeEncodeLeavesFrameAndMalformedDecodeLeavesOutput) {
  GripperCommand c;
  c.mode = p::kGripModePosition;
  c.target_width_m = 0.05;
  c.speed_m_s = 0.01;
  Frame good;
  ASSERT_EQ(encodeGripperCommand(c, good), EncodeStatus::kOk);
  Frame f = good;
  GripperCommand bad = c;
  bad.target_width_m = 0.101;  // beyond the 100 mm stroke
  EXPECT_EQ(encodeGripperCommand(bad, f), EncodeStatus::kOutOfRange);
  bad = c;
  bad.force_limit_n = -1.0;
  EXPECT_EQ(encodeGripperCommand(bad, f), EncodeStatus::kOutOfRange);
  bad = c;
  bad.mode = 4;  // no such mode
  EXPECT_EQ(encodeGripperCommand(bad, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(std::memcmp(f.data, good.data, 8), 0);

  GripperStatus s;
  s.width_m = 0.02;
  s.sync_counter = 5;
  Frame gs;
  ASSERT_EQ(encodeGripper(s, gs), EncodeStatus::kOk);
  GripperStatus out;
  out.width_m = 9.0;
  Frame x = gs;
  x.len = 6;
  EXPECT_EQ(decodeGripper(x, out), DecodeStatus::kWrongLength);
  x = gs;
  x.flags = 0;
  EXPECT_EQ(decodeGripper(x, out), DecodeStatus::kWrongFormat);
  x = gs;
  x.data[4] = 0x07;  // State 7: not a state
  EXPECT_EQ(decodeGripper(x, out), DecodeStatus::kOutOfRange);
  x = gs;
  x.data[0] = 0xFF;  // width 655.35 mm: beyond the stroke
  x.data[1] = 0xFF;
  EXPECT_EQ(decodeGripper(x, out), DecodeStatus::kOutOfRange);
  x = gs;
  x.data[7] = 0;  // SYNC counter 0
  EXPECT_EQ(decodeGripper(x, out), DecodeStatus::kOutOfRange);
  EXPECT_EQ(out.width_m, 9.0);
  Frame y = good;
  y.data[0] = 0x0E;  // mode 14
  GripperCommand oc;
  oc.target_width_m = 7.0;
  EXPECT_EQ(decodeGripperCommand(y, oc), DecodeStatus::kOutOfRange);
  EXPECT_EQ(oc.target_width_m, 7.0);
}

TEST(GripperCodec, ErrorFlagIsCarriedNotDropped) {
  GripperStatus s;
  s.state = p::kGripStateFault;
  s.error = true;
  s.sync_counter = 9;
  Frame f;
  ASSERT_EQ(encodeGripper(s, f), EncodeStatus::kOk);
  GripperStatus o;
  ASSERT_EQ(decodeGripper(f, o), DecodeStatus::kOk);
  EXPECT_TRUE(o.error);
  EXPECT_EQ(o.state, p::kGripStateFault);
}

namespace {

struct Master {
  gcmsc::test::FakeCanNet net[3];
  Bus* ports[3] = {&net[0].port(0), &net[1].port(0), &net[2].port(0)};
  CanMaster master{ports, exampleForceCalibration(), 0};
};

}  // namespace

TEST(GripperMaster, AcceptsTheCyclesTpdoAndCountsAndDropsMalformedOnes) {
  Master m;
  m.master.beginCycle(0);
  const std::uint8_t k = m.master.syncCounter();
  GripperStatus s;
  s.width_m = 0.04;
  s.state = p::kGripStateAtWidth;
  s.sync_counter = k;
  Frame good;
  ASSERT_EQ(encodeGripper(s, good), EncodeStatus::kOk);
  Bus& dev = m.net[2].port(1);
  Bus& wrong_bus = m.net[0].port(1);

  Frame x = good;
  x.len = 12;  // a valid FD length, not the message's
  ASSERT_EQ(dev.send(x), SendStatus::kOk);
  x = good;
  x.data[4] = 0x0F;  // State 15
  ASSERT_EQ(dev.send(x), SendStatus::kOk);
  ASSERT_EQ(wrong_bus.send(good), SendStatus::kOk);  // the gripper's TPDO on the joints' bus
  GripperStatus old = s;
  old.sync_counter = static_cast<std::uint8_t>(k + 1);  // another cycle's counter
  ASSERT_EQ(encodeGripper(old, x), EncodeStatus::kOk);
  ASSERT_EQ(dev.send(x), SendStatus::kOk);
  m.master.poll(100);
  EXPECT_EQ(m.master.counters().wrong_length, 1u);
  EXPECT_EQ(m.master.counters().out_of_range, 1u);
  EXPECT_EQ(m.master.counters().wrong_bus, 1u);
  EXPECT_EQ(m.master.counters().stale, 1u);
  EXPECT_EQ(m.master.counters().accepted, 0u);
  EXPECT_EQ(m.master.gripper().counter, 0);  // nothing accepted: no sample changed
  EXPECT_EQ(m.master.gripper().status.width_m, 0.0);

  ASSERT_EQ(dev.send(good), SendStatus::kOk);
  ASSERT_EQ(dev.send(good), SendStatus::kOk);  // a repeat in the same cycle
  m.master.poll(200);
  EXPECT_EQ(m.master.counters().accepted, 1u);
  EXPECT_EQ(m.master.counters().duplicate, 1u);
  EXPECT_EQ(m.master.gripper().counter, k);
  EXPECT_DOUBLE_EQ(m.master.gripper().status.width_m, 0.04);

  // The master's own RPDO echoed back is not something it consumes.
  GripperCommand c;
  c.sync_counter = k;
  ASSERT_EQ(encodeGripperCommand(c, x), EncodeStatus::kOk);
  ASSERT_EQ(dev.send(x), SendStatus::kOk);
  m.master.poll(300);
  EXPECT_EQ(m.master.counters().unknown_id, 1u);
}

TEST(GripperMaster, SendGripperTagsTheCycleAndRefusesOutOfRange) {
  Master m;
  m.master.beginCycle(0);
  m.master.beginCycle(1000000);
  Frame f;
  Bus& dev = m.net[2].port(1);
  while (dev.receive(f) == RecvStatus::kFrame) {
  }
  GripperCommand c;
  c.mode = p::kGripModeGrasp;
  c.force_limit_n = 20;
  c.speed_m_s = 0.02;
  m.master.sendGripper(c);
  ASSERT_EQ(dev.receive(f), RecvStatus::kFrame);
  GripperCommand o;
  ASSERT_EQ(decodeGripperCommand(f, o), DecodeStatus::kOk);
  EXPECT_EQ(o.sync_counter, m.master.syncCounter());
  EXPECT_EQ(o.mode, p::kGripModeGrasp);
  c.force_limit_n = 500;  // beyond the protocol's range
  m.master.sendGripper(c);
  EXPECT_EQ(dev.receive(f), RecvStatus::kNoFrame);
  EXPECT_EQ(m.master.counters().tx_failures, 1u);
}
