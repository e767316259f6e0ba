// The gripper end to end below the targets: GripperEmu (drivers/emu) on a test bus, CanMaster and
// GripperDriver (drivers/devices), GripperCommand (executive). Each cycle: SYNC, the emulator's
// servo and TPDO, poll, the driver's faults, the command's step, the RPDO.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/devices/gripper.hpp"
#include "drivers/emu/gripper.hpp"
#include "executive/gripper_command.hpp"
#include "test/drivers/fake_can_net.hpp"

namespace p = gcmsc::can::protocol;
using gcmsc::board::GripperCommand;
using gcmsc::board::GripperOp;
using gcmsc::board::GripperRequest;
using gcmsc::board::GripperRequestError;
using gcmsc::board::GripperResult;
using gcmsc::hostsim::GripperEmu;
using gcmsc::hostsim::GripperPlant;

namespace {

constexpr std::int64_t kMs = 1000000;

struct Rig {
  gcmsc::test::FakeCanNet net[3];
  gcmsc::can::Bus* ports[3] = {&net[0].port(0), &net[1].port(0), &net[2].port(0)};
  gcmsc::can::CanMaster master{ports, gcmsc::can::exampleForceCalibration(), 0};
  gcmsc::can::GripperDriver driver{master, 0};
  GripperEmu emu{net[2].port(1), 0.06};
  GripperCommand cmd;
  GripperPlant plant;
  std::int64_t t = 0;
  std::uint32_t faults = 0;
  bool send = true;

  /// One 1 ms cycle; returns the command's result after it.
  GripperResult cycle() {
    for (auto& n : net) n.now_ns = t;
    master.beginCycle(t);
    emu.step(t, plant);
    master.poll(t + kMs / 2);
    faults = driver.check(t + kMs / 2);
    const GripperResult r = cmd.step(driver.status(), faults, 1e-3);
    driver.command(cmd.output());
    if (send) driver.send();
    t += kMs;
    return r;
  }
  /// Cycles until the command ends (at most n); returns its result.
  GripperResult runUntilDone(int n) {
    GripperResult r = GripperResult::kRunning;
    for (int i = 0; i < n && r == GripperResult::kRunning; ++i) r = cycle();
    return r;
  }
};

GripperRequest closeReq(double force_n) {
  GripperRequest r;
  r.op = GripperOp::kClose;
  r.force_limit_n = force_n;
  r.speed_m_s = 0.05;
  r.timeout_s = 3.0;
  return r;
}

}  // namespace

TEST(GripperCommand, ClosesOnAnObjectAtTheForceLimit) {
  Rig g;
  g.plant.object = true;
  g.plant.object_width_m = 0.03;
  for (int i = 0; i < 5; ++i) g.cycle();  // heartbeats, first samples
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  EXPECT_EQ(g.runUntilDone(3000), GripperResult::kClosedOnObject);
  EXPECT_NEAR(g.cmd.finalWidth(), 0.03, 1e-5);
  EXPECT_NEAR(g.cmd.finalForce(), 20.0, 0.01);
  EXPECT_TRUE(g.emu.holding());
  // 30 mm at 50 mm/s, then 20 N at 400 N/s, plus a cycle or two of bus latency.
  EXPECT_NEAR(g.cmd.elapsed(), 0.6 + 0.05, 0.005);
  EXPECT_EQ(g.faults, 0u);
}

TEST(GripperCommand, ClosesEmptyWithNothingBetweenTheFingers) {
  Rig g;
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  EXPECT_EQ(g.runUntilDone(3000), GripperResult::kClosedEmpty);
  EXPECT_NEAR(g.cmd.finalWidth(), 0.0, 1e-5);
  EXPECT_EQ(g.cmd.finalForce(), 0.0);
  EXPECT_FALSE(g.emu.holding());
}

TEST(GripperCommand, OpensFromAGraspAndMovesToAWidth) {
  Rig g;
  g.plant.object = true;
  g.plant.object_width_m = 0.03;
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  ASSERT_EQ(g.runUntilDone(3000), GripperResult::kClosedOnObject);
  GripperRequest open;
  open.op = GripperOp::kOpen;  // width 0: fully open
  open.speed_m_s = 0.05;
  ASSERT_EQ(g.cmd.start(open), GripperRequestError::kOk);
  // The holding state left from the grasp is not this command's result.
  EXPECT_EQ(g.cycle(), GripperResult::kRunning);
  EXPECT_EQ(g.runUntilDone(3000), GripperResult::kReachedWidth);
  EXPECT_NEAR(g.cmd.finalWidth(), p::kGripperMaxWidthM, 2e-4);
  GripperRequest move;
  move.op = GripperOp::kMoveTo;
  move.width_m = 0.045;
  move.force_limit_n = 10;
  ASSERT_EQ(g.cmd.start(move), GripperRequestError::kOk);
  EXPECT_EQ(g.runUntilDone(5000), GripperResult::kReachedWidth);
  EXPECT_NEAR(g.emu.width(), 0.045, 1e-5);
  move.width_m = 0.02;  // narrower than the object: stopped on it
  ASSERT_EQ(g.cmd.start(move), GripperRequestError::kOk);
  EXPECT_EQ(g.runUntilDone(5000), GripperResult::kBlocked);
  EXPECT_NEAR(g.cmd.finalWidth(), 0.03, 1e-5);
  EXPECT_NEAR(g.cmd.finalForce(), 10.0, 0.01);
}

TEST(GripperCommand, TimeoutIsAControlledStopThatHoldsWhereTheFingersAre) {
  Rig g;
  GripperRequest r = closeReq(20.0);
  r.speed_m_s = 0.01;  // 60 mm at 10 mm/s: 6 s
  r.timeout_s = 0.5;
  ASSERT_EQ(g.cmd.start(r), GripperRequestError::kOk);
  EXPECT_EQ(g.runUntilDone(3000), GripperResult::kTimeout);
  EXPECT_NEAR(g.cmd.elapsed(), 0.5, 1e-9);
  EXPECT_EQ(g.cmd.output().mode, p::kGripModeHold);
  const double w = g.emu.width();
  EXPECT_GT(w, 0.05);
  for (int i = 0; i < 100; ++i) g.cycle();
  EXPECT_EQ(g.emu.state(), p::kGripStateStopped);
  EXPECT_NEAR(g.emu.width(), w, 1e-4);  // at most the cycle in flight
  EXPECT_EQ(g.cmd.result(), GripperResult::kTimeout);
}

TEST(GripperCommand, DeviceFaultEndsTheCommandWithItsCodeAndHolds) {
  Rig g;
  g.plant.object = true;
  g.plant.object_width_m = 0.03;
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(g.cycle(), GripperResult::kRunning);
  g.emu.injectFault(0x2310);  // overcurrent
  EXPECT_EQ(g.runUntilDone(10), GripperResult::kFault);
  EXPECT_NE(g.cmd.faults() & gcmsc::can::kGripperDevice, 0u);
  EXPECT_NE(g.cmd.faults() & gcmsc::can::kGripperEmcy, 0u);
  EXPECT_EQ(g.driver.emcyCode(), 0x2310);
  EXPECT_EQ(g.cmd.output().mode, p::kGripModeHold);
  // Fault reset: EMCY 0x0000, the gripper leaves the fault, the driver reports no fault.
  gcmsc::can::GripperCommand reset;
  reset.fault_reset = true;
  g.driver.command(reset);
  g.cmd = GripperCommand{};
  for (int i = 0; i < 3; ++i) {
    for (auto& n : g.net) n.now_ns = g.t;
    g.master.beginCycle(g.t);
    g.emu.step(g.t, g.plant);
    g.master.poll(g.t);
    g.faults = g.driver.check(g.t);
    g.driver.send();
    g.t += kMs;
  }
  EXPECT_EQ(g.emu.state(), p::kGripStateDisabled);
  EXPECT_EQ(g.driver.emcyCode(), 0);
  EXPECT_EQ(g.faults, 0u);
}

TEST(GripperCommand, LostCommandsFaultTheGripperAndAMuteGripperIsStaleThenSilent) {
  Rig g;
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  for (int i = 0; i < 20; ++i) g.cycle();
  g.send = false;  // the master stops sending RPDOs: the gripper's RPDO timeout
  EXPECT_EQ(g.runUntilDone(10), GripperResult::kFault);
  EXPECT_EQ(g.driver.emcyCode(), 0x8250);

  Rig m;
  ASSERT_EQ(m.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  for (int i = 0; i < 20; ++i) m.cycle();
  m.emu.faults.mute = true;
  EXPECT_EQ(m.runUntilDone(2), GripperResult::kFault);
  EXPECT_EQ(m.cmd.faults(), gcmsc::can::kGripperStale);
  for (int i = 0; i < 60; ++i) m.cycle();
  EXPECT_NE(m.faults & gcmsc::can::kGripperHeartbeat, 0u);  // 50 ms without a heartbeat
}

TEST(GripperCommand, BusOffIsAFault) {
  Rig g;
  ASSERT_EQ(g.cmd.start(closeReq(20.0)), GripperRequestError::kOk);
  for (int i = 0; i < 10; ++i) g.cycle();
  g.net[2].port(0).state_ = gcmsc::can::BusState::kBusOff;
  EXPECT_EQ(g.runUntilDone(2), GripperResult::kFault);
  EXPECT_NE(g.cmd.faults() & gcmsc::can::kGripperBusOff, 0u);
}

TEST(GripperCommand, BadRequestsNameTheirFieldAndChangeNothing) {
  GripperCommand c;
  GripperRequest r = closeReq(20.0);
  r.force_limit_n = 0.0;  // a grasp needs a force
  EXPECT_EQ(c.start(r), GripperRequestError::kForceLimit);
  EXPECT_STREQ(gcmsc::board::fieldOf(GripperRequestError::kForceLimit), "force_limit");
  r = closeReq(201.0);
  EXPECT_EQ(c.start(r), GripperRequestError::kForceLimit);
  r = closeReq(20.0);
  r.width_m = -0.001;
  EXPECT_EQ(c.start(r), GripperRequestError::kWidth);
  r.width_m = 0.1001;
  EXPECT_EQ(c.start(r), GripperRequestError::kWidth);
  r = closeReq(20.0);
  r.speed_m_s = 0.0;
  EXPECT_EQ(c.start(r), GripperRequestError::kSpeed);
  r.speed_m_s = std::nan("");
  EXPECT_EQ(c.start(r), GripperRequestError::kSpeed);
  r = closeReq(20.0);
  r.timeout_s = 0.0;
  EXPECT_EQ(c.start(r), GripperRequestError::kTimeout);
  EXPECT_EQ(c.result(), GripperResult::kNone);
  EXPECT_EQ(c.output().mode, p::kGripModeDisable);  // nothing commanded
  ASSERT_EQ(c.start(closeReq(20.0)), GripperRequestError::kOk);
  EXPECT_EQ(c.start(closeReq(30.0)), GripperRequestError::kBusy);
  EXPECT_EQ(c.output().force_limit_n, 20.0);
  c.abort();
  EXPECT_EQ(c.result(), GripperResult::kAborted);
  EXPECT_EQ(c.output().mode, p::kGripModeHold);
}
