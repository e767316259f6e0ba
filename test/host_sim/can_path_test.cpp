// gcmsc-sim's CAN path (issue 5, items 3 and 8): the door task through device emulators,
// simulated buses and drivers ends like the direct path, and typed CAN faults injected during
// a run stop the primitive with kSensorFault within one servo cycle, keeping log.csv and
// result.json complete.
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
#include "tools/taskfile/taskfile.hpp"

namespace gcmsc::sim {
namespace {

taskfile::Task doorTask() {
  const auto l = taskfile::loadFile("tasks/paper/door_open_auto.toml");
  EXPECT_TRUE(l.ok()) << l.errorText();
  return l.ok() ? *l.task : taskfile::Task{};
}

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(CanPath, DoorOpenAutoEndsLikeTheDirectPath) {
  const taskfile::Task task = doorTask();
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
  EXPECT_EQ(c.cycles, d.cycles);
  EXPECT_GE(c.can_cycles, static_cast<std::uint32_t>(std::lround(c.sim_s / 0.001)));
  // Tolerance. Quantization on the wire (drivers/devices/protocol.hpp): encoder 2 pi / 2^20
  // rad (half LSB 3.0e-6 rad per joint; six joints at <= 1 m from the knob: <= 18 um at the
  // knob, 0.002 deg at the door's 0.5 m radius); F/T 1/32 N per count (half a count through
  // the dense calibration: < 0.03 N; the run's compliance, about 0.5 mm of trDel per N, makes
  // that < 0.015 mm, 0.002 deg); torque 0.01 N m (the servo's position error from 0.005 N m
  // is below the encoder LSB). Quantization alone thus justifies ~0.005 deg. The CAN path also
  // applies each torque one servo period later (CiA 402 cyclic synchronous torque), which is
  // a dynamics change, not quantization; measured difference 0.02 deg (door 29.81 vs 29.79,
  // with the earlier door values).
  // 0.1 deg bounds both with margin and is 5x tighter than the 0.5 deg.
  EXPECT_NEAR(c.env_final, d.env_final, 0.1);
  EXPECT_NEAR(c.env_max, d.env_max, 0.1);
}

/// Runs the door task with a fault injected at plant time t_fault; checks the controlled stop.
void expectFaultStop(const std::string& name, const std::function<void(hostsim::CanRig&)>& inject,
                     const std::string& fault_name) {
  const taskfile::Task task = doorTask();
  RunOptions o;
  o.out_dir = ::testing::TempDir() + "gcmsc_can_" + name;
  std::remove((o.out_dir + "/log.csv").c_str());
  std::remove((o.out_dir + "/result.json").c_str());
  const double t_fault = 2.0;  // plant time (0.5 s settle + 1.5 s of the primitive)
  double t_injected = -1.0;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    if (t >= t_fault && t_injected < 0.0) {
      t_injected = t;
      inject(rig);
    }
  };
  const RunResult r = runTask(task, o);
  ASSERT_TRUE(r.started) << r.error;
  ASSERT_GE(t_injected, 0.0);
  EXPECT_EQ(r.code, GcmscResult::kSensorFault);
  EXPECT_EQ(r.result, "sensor_fault");
  EXPECT_NE(r.can_fault.find(fault_name), std::string::npos) << r.can_fault;
  // Within one servo cycle: the plant did not tick past the cycle of the injection.
  EXPECT_LE(r.sim_s - t_injected, 0.001 + 1e-9);
  EXPECT_NEAR(r.t_end_s, t_fault - 0.5, 0.011);
  // Files complete: every log row has the header's columns, result.json names the fault.
  std::ifstream log(o.out_dir + "/log.csv");
  ASSERT_TRUE(log.good());
  std::string header;
  ASSERT_TRUE(static_cast<bool>(std::getline(log, header)));
  const auto cols = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  for (std::string s; std::getline(log, s); ++rows)
    ASSERT_EQ(std::count(s.begin(), s.end(), ','), cols);
  EXPECT_EQ(rows, static_cast<int>(r.cycles));
  EXPECT_GE(rows, 149);  // 1.5 s at 10 ms
  const std::string js = readAll(o.out_dir + "/result.json");
  EXPECT_NE(js.find("\"result\": \"sensor_fault\""), std::string::npos) << js;
  EXPECT_NE(js.find("\"path\": \"can\""), std::string::npos);
  EXPECT_NE(js.find("\"can_fault\": \"" + r.can_fault + "\""), std::string::npos);
  EXPECT_EQ(js.back(), '\n');
}

TEST(CanPath, ForcedBusOffStopsThePrimitiveWithSensorFault) {
  expectFaultStop(
      "busoff",
      [](hostsim::CanRig& rig) {
        hostsim::FaultRule f;
        f.kind = hostsim::FaultKind::kBusOff;
        f.port = 0;  // the controller's port on bus 0 (encoders and amplifiers of joints 1-3)
        ASSERT_TRUE(rig.bus(0).addFault(f));
      },
      "bus_off");
}

TEST(CanPath, AmplifierFaultStopsThePrimitiveWithSensorFault) {
  expectFaultStop(
      "ampfault", [](hostsim::CanRig& rig) { rig.devices().amplifier(4).injectFault(0x2310); },
      "amplifier_fault");
}

TEST(CanPath, FaultNamesListEveryBit) {
  EXPECT_EQ(canFaultNames(0), "");
  EXPECT_EQ(canFaultNames(can::kFaultBusOff | can::kFaultEncoderStale), "encoder_stale+bus_off");
}

}  // namespace
}  // namespace gcmsc::sim
