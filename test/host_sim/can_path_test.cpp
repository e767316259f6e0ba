// gcmsc-sim's CAN path: the door task through device emulators, simulated buses and drivers
// ends like the direct path. Typed CAN faults injected during a run are tested in
// fault_injection_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "drivers/devices/protocol.hpp"
#include "host_sim/can/can_rig.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {
namespace {

SimTask doorTask() {
  const auto l = taskfile::loadFile("tasks/paper/door_open_auto.toml");
  EXPECT_TRUE(l.ok()) << l.errorText();
  return l.ok() ? *simTaskOf(l) : SimTask{};
}

TEST(CanPath, DoorOpenAutoEndsLikeTheDirectPath) {
  const SimTask task = doorTask();
  RunOptions can_opt;
  const RunResult c = runTask(task, can_opt);
  RunOptions direct_opt;
  direct_opt.direct = true;
  const RunResult d = runTask(task, direct_opt);
  ASSERT_TRUE(c.started) << c.error;
  ASSERT_TRUE(d.started) << d.error;
  EXPECT_EQ(c.path, "can");
  EXPECT_EQ(d.path, "direct");
  EXPECT_EQ(c.result, d.result);
  EXPECT_EQ(c.code, d.code);
  EXPECT_TRUE(c.can_fault.empty()) << c.can_fault;
  // Same schedule: the CAN path runs one bus cycle per servo tick plus the enable sequence.
  // The stop comes when trDel's angle falls below endAngErr (0.1 deg) on its way down to about
  // 0.06 deg at rest (the door's weight moment through the springs, host_sim/envs/door.md);
  // the CAN path's one-period torque delay can move that crossing by a sample or two of the
  // 200 ms monitor. 50 cycles (0.5 s of 12 s) bounds that.
  EXPECT_NEAR(static_cast<double>(c.cycles), static_cast<double>(d.cycles), 50.0);
  EXPECT_GE(c.can_cycles, static_cast<std::uint32_t>(std::lround(c.sim_s / 0.001)));
  // Tolerance. Quantization on the wire (drivers/devices/protocol.hpp): encoder 2 pi / 2^20
  // rad (half LSB 3.0e-6 rad per joint; six joints at <= 1 m from the knob: <= 18 um at the
  // knob, 0.002 deg at the door's 0.5 m radius); F/T 1/32 N per count (half a count through
  // the dense calibration: < 0.03 N; the run's compliance, about 0.5 mm of trDel per N, makes
  // that < 0.015 mm, 0.002 deg); torque 0.01 N m (the servo's position error from 0.005 N m
  // is below the encoder LSB). Quantization alone thus justifies ~0.005 deg. The CAN path also
  // applies each torque one servo period later (CiA 402 cyclic synchronous torque), which is
  // a dynamics change, not quantization, of a few hundredths of a degree. 0.1 deg bounds both
  // with margin.
  EXPECT_NEAR(c.env_final, d.env_final, 0.1);
  EXPECT_NEAR(c.env_max, d.env_max, 0.1);
}

// Typed faults injected during a run: test/host_sim/fault_injection_test.cpp.

TEST(CanPath, FaultNamesListEveryBit) {
  EXPECT_EQ(canFaultNames(0), "");
  EXPECT_EQ(canFaultNames(can::kFaultBusOff | can::kFaultEncoderStale), "encoder_stale+bus_off");
}

}  // namespace
}  // namespace gcmsc::sim
