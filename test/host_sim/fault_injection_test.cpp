// Faults at the executive: every typed driver fault and a deadline overrun,
// injected mid-task through gcmsc-sim's CAN path, end the primitive through the cyclic
// executive (executive/) within 3 servo cycles, each with its own result code; the arm is
// held (servo setpoint frozen, joint rates decay), log.csv and result.json are complete.
// Cycles are counted (hook calls), never wall time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "drivers/devices/protocol.hpp"
#include "executive/executive.hpp"
#include "host_sim/can/can_rig.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {
namespace {

namespace p = can::protocol;

constexpr double kTFault = 2.0;  // plant time of the injection: 0.5 s settle + 1.5 s of the task

SimTask loadTask(const char* path) {
  const auto l = taskfile::loadFile(path);
  EXPECT_TRUE(l.ok()) << l.errorText();
  return l.ok() ? *simTaskOf(l) : SimTask{};
}

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// log.csv rows all have the header's columns, one per Cartesian cycle; result.json names the
/// result and the executive's stop cause.
void expectFilesComplete(const std::string& dir, const RunResult& r) {
  std::ifstream log(dir + "/log.csv");
  ASSERT_TRUE(log.good());
  std::string header;
  ASSERT_TRUE(static_cast<bool>(std::getline(log, header)));
  const auto cols = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  for (std::string s; std::getline(log, s); ++rows)
    ASSERT_EQ(std::count(s.begin(), s.end(), ','), cols) << s;
  EXPECT_EQ(rows, static_cast<int>(r.cycles));
  EXPECT_GE(rows, 149);  // 1.5 s of the task at 10 ms
  const std::string js = readAll(dir + "/result.json");
  EXPECT_NE(js.find("\"result\": \"" + r.result + "\""), std::string::npos) << js;
  EXPECT_NE(js.find("\"stop_cause\": \"" + r.stop_cause + "\""), std::string::npos) << js;
  EXPECT_NE(js.find("\"path\": \"can\""), std::string::npos);
  ASSERT_FALSE(js.empty());
  EXPECT_EQ(js.back(), '\n');
}

struct Injection {
  std::string name;
  const char* task = "tasks/paper/door_open_auto.toml";
  std::function<void(hostsim::CanRig&)> inject;
  GcmscResult code;
  const char* result;
  const char* stop_cause;
  const char* can_fault;  ///< a name in RunResult::can_fault
};

/// Runs the task with the fault injected at the first CAN cycle at or after kTFault, then holds
/// for 50 more servo ticks. Returns the servo cycles from the injection cycle to the stop (1 =
/// stopped in that cycle); held = the servo's reference did not move during the hold.
int runWithFault(const Injection& inj, RunResult& r, std::string& dir, bool& held) {
  const SimTask task = loadTask(inj.task);
  RunOptions o;
  dir = ::testing::TempDir() + "gcmsc_fault_" + inj.name;
  std::remove((dir + "/log.csv").c_str());
  std::remove((dir + "/result.json").c_str());
  o.out_dir = dir;
  int calls = 0, at_injection = -1;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    ++calls;
    if (t >= kTFault && at_injection < 0) {
      at_injection = calls;
      inj.inject(rig);
    }
  };
  SimRunner sim(task, o);
  EXPECT_TRUE(sim.setup());
  EXPECT_TRUE(sim.start(task.task.params).ok());
  while (sim.running()) (void)sim.tick();
  const int at_stop = calls;
  const JointVec<6> ref = sim.servoReference();
  for (int k = 0; k < 50; ++k) (void)sim.tick();
  held = sim.servoReference() == ref;
  r = sim.finish();
  EXPECT_GE(at_injection, 0);
  return at_injection < 0 ? -1 : at_stop - at_injection + 1;
}

void expectStop(const Injection& inj) {
  RunResult r;
  std::string dir;
  bool held = false;
  const int cycles = runWithFault(inj, r, dir, held);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.code, inj.code) << r.result;
  EXPECT_EQ(r.result, inj.result);
  EXPECT_EQ(r.stop_cause, inj.stop_cause);
  EXPECT_NE(r.can_fault.find(inj.can_fault), std::string::npos) << r.can_fault;
  EXPECT_GE(cycles, 1);
  EXPECT_LE(cycles, 3) << "servo cycles from the injection to the stop";
  EXPECT_TRUE(held) << "the servo setpoint moved after the stop";
  EXPECT_EQ(r.exec_state, "stopping");  // the executive's safe stop is under way (52 frames)
  EXPECT_NEAR(r.t_end_s, kTFault - 0.5, 0.011);
  expectFilesComplete(dir, r);
}

TEST(FaultInjection, MutedEncoderStopsWithSensorStale) {
  expectStop({"mute_encoder", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().encoder(2).faults.mute = true; },
              GcmscResult::kSensorStale, "sensor_stale", "sensor_stale", "encoder_stale"});
}

TEST(FaultInjection, MutedForceSensorStopsWithSensorStale) {
  expectStop({"mute_fts", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().forceSensor().faults.mute = true; },
              GcmscResult::kSensorStale, "sensor_stale", "sensor_stale", "force_stale"});
}

TEST(FaultInjection, AmplifierFaultStopsWithAmplifierFault) {
  expectStop({"amp_fault", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().amplifier(4).injectFault(0x2310); },
              GcmscResult::kAmplifierFault, "amplifier_fault", "amplifier_fault",
              "amplifier_fault"});
}

TEST(FaultInjection, BusOffStopsWithBusOff) {
  // Bus 0 carries joints 1-3: its samples go stale too; the root cause wins.
  expectStop({"bus_off", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) {
                hostsim::FaultRule f;
                f.kind = hostsim::FaultKind::kBusOff;
                f.port = 0;  // the controller's port on bus 0
                ASSERT_TRUE(rig.bus(0).addFault(f));
              },
              GcmscResult::kBusOff, "bus_off", "bus_off", "bus_off"});
}

TEST(FaultInjection, HandControllerLossStopsTheTeleopDoorWithHandControllerLost) {
  expectStop({"hc_loss", "tasks/paper/door_open_teleop.toml",
              [](hostsim::CanRig& rig) { rig.devices().handController().faults.mute = true; },
              GcmscResult::kHandControllerLost, "hand_controller_lost", "hand_controller_lost",
              "hand_controller_stale"});
}

// An autonomous task does not read the hand controller: losing it (samples and, 50 ms later,
// its heartbeat) is counted but must not stop the arm; the door still opens to the same end.
TEST(FaultInjection, HandControllerLossDoesNotStopAnAutonomousTask) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  ASSERT_FALSE(task.task.params.fusion.teleop);
  RunOptions o;
  bool injected = false;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    if (t >= kTFault && !injected) {
      injected = true;
      rig.devices().handController().faults.mute = true;
    }
  };
  const RunResult r = runTask(task, o);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_TRUE(injected);
  EXPECT_EQ(r.result, "end_conditions_met") << r.error;
  EXPECT_EQ(r.can_fault, "");
  EXPECT_GT(r.env_final, 29.0);
}

// Heartbeat loss is only knowable once the consumer time (protocol kHeartbeatTimeoutUs) has
// passed since the node's last heartbeat: the stop must come within 3 cycles of that instant,
// and not before it.
TEST(FaultInjection, HeartbeatLossStopsWithHeartbeatLostAfterTheConsumerTime) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  struct HbSink final : hostsim::FrameSink {
    std::uint32_t id = p::heartbeatId(p::encoderNode(1));
    std::int64_t last = -1;
    void onFrame(int, const can::Frame& f) override {
      if (f.id == id) last = f.timestamp_ns;
    }
  } sink;
  RunOptions o;
  const std::string dir = ::testing::TempDir() + "gcmsc_fault_heartbeat";
  o.out_dir = dir;
  bool injected = false;
  std::int64_t last_sync = 0;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    if (!injected) rig.setSink(&sink);
    if (t >= kTFault && !injected) {
      injected = true;
      rig.devices().encoder(1).faults.no_heartbeat = true;
    }
    last_sync = rig.now();  // the SYNC time of the cycle about to run
  };
  const RunResult r = runTask(task, o);
  ASSERT_TRUE(r.started) << r.error;
  ASSERT_TRUE(injected);
  ASSERT_GE(sink.last, 0);
  EXPECT_EQ(r.code, GcmscResult::kHeartbeatLost) << r.result;
  EXPECT_EQ(r.stop_cause, "heartbeat_lost");
  EXPECT_NE(r.can_fault.find("heartbeat_missing"), std::string::npos) << r.can_fault;
  const std::int64_t known = sink.last + std::int64_t{p::kHeartbeatTimeoutUs} * 1000;
  EXPECT_GT(last_sync + hostsim::CanRig::kSensorWindowNs, known) << "stopped before the timeout";
  EXPECT_LE(last_sync - known, 3 * hostsim::CanRig::kPeriodNs) << "more than 3 cycles late";
  expectFilesComplete(dir, r);
}

// A task that overruns its frame (the executive's deadline) stops with deadline_missed in that
// frame; afterwards the servo holds the frozen setpoint and the arm comes to rest.
TEST(FaultInjection, DeadlineOverrunStopsWithDeadlineMissedAndTheArmIsHeld) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  RunOptions o;
  int calls = 0, at_injection = -1;
  o.extra_task_ns = [&](double t) -> std::uint32_t {
    ++calls;
    if (t >= kTFault && at_injection < 0) {
      at_injection = calls;
      return 1'500'000;  // 1.5 ms in a 1 ms frame
    }
    return 0;
  };
  std::vector<double> rates;  // max |joint rate| per tick after the stop [rad/s]
  double last_q_err = 0.0;    // max |q - servo reference| at the last tick [rad]
  bool stopped = false;
  JointVec<6> ref = JointVec<6>::Zero();
  o.on_tick = [&](ArmPlant& plant, double) {
    if (!stopped) return;
    rates.push_back(plant.trueRates().cwiseAbs().maxCoeff());
    last_q_err = (plant.trueJoints() - ref).cwiseAbs().maxCoeff();
  };
  SimRunner sim(task, o);
  ASSERT_TRUE(sim.setup());
  ASSERT_TRUE(sim.start(task.task.params).ok());
  while (sim.running()) (void)sim.tick();
  ASSERT_GE(at_injection, 0);
  EXPECT_LE(calls - at_injection + 1, 3);
  EXPECT_EQ(sim.primitive().result(), GcmscResult::kDeadlineMissed);
  EXPECT_EQ(sim.progress().stop_cause, "deadline_missed");
  // Controlled stop: hold for 300 ms; the servo's reference stays where the stop froze it (it
  // was ramping towards the next setpoint), and the joints come to rest.
  stopped = true;
  ref = sim.servoReference();
  for (int k = 0; k < 300; ++k) (void)sim.tick();
  EXPECT_EQ(sim.servoReference(), ref);
  ASSERT_EQ(rates.size(), 300u);
  // The arm was moving (the door opening) when stopped; 200 ms later what is left is the
  // servo's small limit cycle against friction and encoder steps (measured: 0.09 rad/s at the
  // stop, mean 0.0035 rad/s with peaks of 0.012 in the last 100 ms, 0.4 mrad from the reference).
  double tail = 0.0;
  for (std::size_t k = 200; k < rates.size(); ++k) tail += rates[k] / 100.0;
  EXPECT_GT(rates.front(), 0.01);
  EXPECT_LT(tail, 0.1 * rates.front()) << "mean rad/s in the last 100 ms of the hold";
  EXPECT_LT(last_q_err, 2e-3) << "rad from the frozen setpoint";
  EXPECT_EQ(sim.progress().exec_state, "fault");  // the safe stop ended in the fault state
  const RunResult r = sim.finish();
  EXPECT_EQ(r.result, "deadline_missed");
}

TEST(FaultInjection, FrozenEncoderStopsWithSensorStale) {
  // The encoder repeats one PDO, value and SYNC counter: the counter check finds it stale.
  expectStop({"frozen_encoder", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().encoder(1).faults.frozen = true; },
              GcmscResult::kSensorStale, "sensor_stale", "sensor_stale", "encoder_stale"});
}

TEST(FaultInjection, ForceSpikeBeyondTheGaugesStopsWithSensorFault) {
  expectStop({"force_spike", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().forceSensor().spike[2] = 5000.0; },
              GcmscResult::kSensorFault, "sensor_fault", "task_fault", "force_saturated"});
}

TEST(FaultInjection, ForceSensorEmcyStopsWithSensorFault) {
  expectStop({"fts_emcy", "tasks/paper/door_open_auto.toml",
              [](hostsim::CanRig& rig) { rig.devices().forceSensor().faults.emcy = 0x5000; },
              GcmscResult::kSensorFault, "sensor_fault", "task_fault", "device_emcy"});
}

// A hand-controller EMCY does not concern an autonomous task: the door opens to the same end.
TEST(FaultInjection, HandControllerEmcyDoesNotStopAnAutonomousTask) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  RunOptions o;
  bool injected = false;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    if (t >= kTFault && !injected) {
      injected = true;
      rig.devices().handController().faults.emcy = 0x5000;
    }
  };
  const RunResult r = runTask(task, o);
  ASSERT_TRUE(injected);
  EXPECT_EQ(r.result, "end_conditions_met") << r.error;
  EXPECT_GT(r.env_final, 29.0);
}

// A joint sample that is not finite stops the primitive in the servo cycle that reads it, even
// between the primitive's 10 ms steps, and the servo never sees it.
TEST(FaultInjection, NonFiniteJointSampleStopsInItsServoCycle) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  RunOptions o;
  int calls = 0, at_injection = -1;
  o.on_sensed = [&](JointVec<6>& q, double t) {
    ++calls;
    if (t >= kTFault + 0.0034 && at_injection < 0) {  // not on a Cartesian cycle
      at_injection = calls;
      q(3) = std::nan("");
    }
  };
  bool finite = true;
  o.on_tick = [&](ArmPlant& plant, double) { finite = finite && plant.trueJoints().allFinite(); };
  SimRunner sim(task, o);
  ASSERT_TRUE(sim.setup());
  ASSERT_TRUE(sim.start(task.task.params).ok());
  while (sim.running()) (void)sim.tick();
  ASSERT_GE(at_injection, 0);
  EXPECT_EQ(calls - at_injection + 1, 1);
  const JointVec<6> ref = sim.servoReference();
  for (int k = 0; k < 80; ++k) (void)sim.tick();
  EXPECT_TRUE(ref.allFinite());
  EXPECT_EQ(sim.servoReference(), ref);
  EXPECT_TRUE(finite);
  EXPECT_FALSE(sim.executive().amplifiersEnabled());
  const RunResult r = sim.finish();
  EXPECT_EQ(r.result, "sensor_fault");
  EXPECT_EQ(r.stop_cause, "task_fault");
}

// A card restart mid-primitive: the executive comes back idle with the amplifiers disabled, no
// primitive runs and the servo holds where the arm is; nothing moves it afterwards.
TEST(FaultInjection, CardRestartComesBackIdleWithAmplifiersOffAndNoMotion) {
  const SimTask task = loadTask("tasks/paper/door_open_auto.toml");
  RunOptions o;
  const std::string dir = ::testing::TempDir() + "gcmsc_fault_card_restart";
  o.out_dir = dir;
  SimRunner sim(task, o);
  ASSERT_TRUE(sim.setup());
  ASSERT_TRUE(sim.start(task.task.params).ok());
  while (sim.running() && sim.time() < kTFault) (void)sim.tick();
  ASSERT_TRUE(sim.running());
  ASSERT_TRUE(sim.executive().amplifiersEnabled());
  sim.restartCard();
  EXPECT_FALSE(sim.running());
  EXPECT_FALSE(sim.primitive().running());
  EXPECT_EQ(sim.executive().state(), board::ExecState::kIdle);
  EXPECT_FALSE(sim.executive().amplifiersEnabled());
  const JointVec<6> ref = sim.servoReference();
  for (int k = 0; k < 200; ++k) (void)sim.tick();
  EXPECT_EQ(sim.servoReference(), ref);
  EXPECT_EQ(sim.executive().state(), board::ExecState::kIdle);
  EXPECT_FALSE(sim.primitive().running());
  const RunResult r = sim.finish();
  EXPECT_EQ(r.result, "card_restart");
  expectFilesComplete(dir, r);
}

}  // namespace
}  // namespace gcmsc::sim
