// Host tests of the cyclic executive with a fake time source and fake tasks: each fake task
// logs its id and consumes a programmed execution time on the fake clock.
#include "executive/executive.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "executive/frame_plan.hpp"

namespace gcmsc::board {
namespace {

constexpr std::uint32_t kUs = 1000;
constexpr std::uint32_t kMs = 1000 * kUs;

struct FakeTime final : TimeSource {
  std::uint64_t now = 0;
  std::uint64_t nowNs() override { return now; }
  void waitUntilNs(std::uint64_t t) override {
    ++waits;
    if (t > now) now = t;
  }
  int waits = 0;
};

struct FakeSafety final : ArmSafetyPort {
  bool enabled = false;
  int enable_calls = 0;
  int hold_calls = 0;
  std::vector<double> scales;
  void setAmplifiersEnabled(bool on) override {
    enabled = on;
    if (on) ++enable_calls;
  }
  void holdPosition() override { ++hold_calls; }
  void setTorqueScale(double s) override { scales.push_back(s); }
};

struct FakeWatchdog final : WatchdogPort {
  int kicks = 0;
  void kick() override { ++kicks; }
};

struct Log {
  std::vector<int> ids;
  std::vector<std::uint64_t> starts;
};

struct FakeTask {
  int id;
  FakeTime* time;
  Log* log;
  std::uint32_t exec_ns;
  static void run(void* p) {
    auto* t = static_cast<FakeTask*>(p);
    t->log->ids.push_back(t->id);
    t->log->starts.push_back(t->time->now);
    t->time->now += t->exec_ns;
  }
};

struct Check {
  bool pass = true;
  int calls = 0;
  static bool run(void* p) {
    auto* c = static_cast<Check*>(p);
    ++c->calls;
    return c->pass;
  }
};

// The product's table: servo and Cartesian every 1 ms, command every 1 ms, telemetry every
// 10 ms, housekeeping every 100 ms in its own phase.
struct Fixture : ::testing::Test {
  FakeTime time;
  FakeSafety safety;
  FakeWatchdog wd;
  Log log;
  FakeTask servo{0, &time, &log, 100 * kUs};
  FakeTask cart{1, &time, &log, 300 * kUs};
  FakeTask cmd{2, &time, &log, 50 * kUs};
  FakeTask telem{3, &time, &log, 80 * kUs};
  FakeTask house{4, &time, &log, 60 * kUs};
  Check checks_state[3];
  StartCheck checks[3] = {{"encoders fresh", Check::run, &checks_state[0]},
                          {"amplifiers ready", Check::run, &checks_state[1]},
                          {"joints within limits", Check::run, &checks_state[2]}};
  // The product's plan (executive/frame_plan.hpp), listed out of offset order on purpose: the
  // executive sorts by offset.
  TaskSpec table[5] = {
      frame_plan::task(frame_plan::kPlain.cartesian, FakeTask::run, &cart),
      frame_plan::task(frame_plan::kPlain.servo, FakeTask::run, &servo),
      frame_plan::task(frame_plan::kPlain.command, FakeTask::run, &cmd),
      frame_plan::task(frame_plan::kPlain.telemetry, FakeTask::run, &telem),
      frame_plan::task(frame_plan::kPlain.housekeeping, FakeTask::run, &house),
  };
  ExecConfig cfg = kDefaultExecConfig;
  std::uint64_t frame = 0;

  Executive make() { return Executive(cfg, table, 5, checks, 3, time, safety, &wd); }
  // Runs one frame at its nominal start (the fake clock jumps there if it is earlier).
  void run(Executive& e) {
    const std::uint64_t start = frame * cfg.frame_ns;
    if (time.now < start) time.now = start;
    e.runFrame(frame, start);
    ++frame;
  }
};

TEST_F(Fixture, InitValidatesAndKeepsAmplifiersDisabled) {
  Executive e = make();
  EXPECT_EQ(e.state(), ExecState::kInit);
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  EXPECT_EQ(e.state(), ExecState::kIdle);
  EXPECT_FALSE(e.amplifiersEnabled());
  EXPECT_FALSE(safety.enabled);
  EXPECT_EQ(e.init(), ExecStatus::kWrongState);
}

TEST_F(Fixture, RunsDueTasksInOffsetOrderReleasedAtTheirOffsets) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  EXPECT_EQ(e.order(0), 1u);  // servo (offset 0)
  EXPECT_EQ(e.order(1), 0u);  // cartesian (200 us)
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);  // frame 0: servo, cartesian, command, telemetry
  EXPECT_EQ(log.ids, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(log.starts, (std::vector<std::uint64_t>{0, 200 * kUs, 700 * kUs, 800 * kUs}));
  log = {};
  run(e);  // frame 1: no telemetry
  EXPECT_EQ(log.ids, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(log.starts[0], 1 * kMs);
  EXPECT_EQ(log.starts[1], 1 * kMs + 200 * kUs);
  for (int i = 0; i < 3; ++i) run(e);
  log = {};
  run(e);  // frame 5: housekeeping (phase 5 of 100) and no telemetry
  EXPECT_EQ(log.ids, (std::vector<int>{0, 1, 2, 4}));
  EXPECT_EQ(e.state(), ExecState::kRunning);
  EXPECT_EQ(e.stats(3).runs, 1u);
  EXPECT_EQ(e.stats(4).runs, 1u);
  EXPECT_EQ(e.stats(1).runs, 6u);
}

TEST_F(Fixture, IdleRunsOnlyTheAlwaysTasks) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  run(e);
  EXPECT_EQ(log.ids, (std::vector<int>{2, 3}));
  EXPECT_EQ(e.stats(1).runs, 0u);
}

TEST_F(Fixture, RecordsExecutionTimeHighWaterMarkAndOverruns) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  cart.exec_ns = 450 * kUs;  // over its 400 us budget but before its 700 us deadline
  run(e);
  cart.exec_ns = 250 * kUs;
  run(e);
  const TaskStats& s = e.stats(0);
  EXPECT_EQ(s.runs, 3u);
  EXPECT_EQ(s.last_ns, 250 * kUs);
  EXPECT_EQ(s.max_ns, 450 * kUs);
  EXPECT_EQ(s.total_ns, (300 + 450 + 250) * std::uint64_t{kUs});
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.deadline_misses, 0u);
  EXPECT_EQ(e.state(), ExecState::kRunning);  // an overrun alone does not stop the arm
  EXPECT_EQ(e.stats(1).overruns, 0u);
}

TEST_F(Fixture, ReleaseLatenessIsRecorded) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  servo.exec_ns = 190 * kUs;  // within deadline 200; then cartesian starts on time at 200
  run(e);
  EXPECT_EQ(e.stats(0).max_release_lateness_ns, 0u);
  time.now = 1 * kMs + 30 * kUs;  // the frame itself woke 30 us late
  e.runFrame(frame, 1 * kMs);
  EXPECT_EQ(e.stats(1).max_release_lateness_ns, 30 * kUs);
}

TEST_F(Fixture, DeadlineMissStopsTheArmWithItsOwnCauseAndSafeStop) {
  cfg.hold_frames = 2;
  cfg.ramp_frames = 4;
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  EXPECT_TRUE(safety.enabled);
  const int holds_before = safety.hold_calls;
  run(e);
  cart.exec_ns = 600 * kUs;  // starts at 200 us, ends at 800 us > 700 us deadline
  run(e);
  EXPECT_EQ(e.state(), ExecState::kStopping);
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
  EXPECT_EQ(e.deadlineTask(), 0u);
  EXPECT_EQ(e.stats(0).deadline_misses, 1u);
  EXPECT_EQ(safety.hold_calls, holds_before + 1);
  EXPECT_TRUE(safety.enabled);  // controlled: hold first, amplifiers still on
  cart.exec_ns = 300 * kUs;
  log = {};
  run(e);
  // Cartesian no longer runs while stopping; the servo holds.
  EXPECT_EQ(log.ids, (std::vector<int>{0, 2}));
  safety.scales.clear();
  for (int i = 0; i < 5 && e.state() == ExecState::kStopping; ++i) run(e);
  EXPECT_EQ(e.state(), ExecState::kFault);
  EXPECT_FALSE(safety.enabled);
  EXPECT_FALSE(e.amplifiersEnabled());
  // The torque scale ramped down monotonically to zero.
  ASSERT_FALSE(safety.scales.empty());
  for (std::size_t i = 1; i < safety.scales.size(); ++i) {
    EXPECT_LT(safety.scales[i], safety.scales[i - 1]);
  }
  EXPECT_EQ(safety.scales.back(), 0.0);
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
  // Restart is refused until the fault is cleared.
  EXPECT_EQ(e.requestStart(), ExecStatus::kWrongState);
  EXPECT_EQ(e.clearFault(), ExecStatus::kOk);
  EXPECT_EQ(e.state(), ExecState::kIdle);
  EXPECT_EQ(e.requestStart(), ExecStatus::kOk);
  EXPECT_EQ(e.stopCause(), StopCause::kNone);
}

TEST_F(Fixture, SkippedFrameIsADeadlineMiss) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  run(e);
  ++frame;  // frame 2 never ran
  run(e);
  EXPECT_EQ(e.framesSkipped(), 1u);
  EXPECT_EQ(e.state(), ExecState::kStopping);
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
  EXPECT_EQ(e.deadlineTask(), kMaxTasks);
}

TEST_F(Fixture, OrderlyStopEndsInIdleWithinTheRamp) {
  cfg.hold_frames = 1;
  cfg.ramp_frames = 3;
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  EXPECT_EQ(e.requestStop(), ExecStatus::kWrongState);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  ASSERT_EQ(e.requestStop(), ExecStatus::kOk);
  EXPECT_EQ(e.state(), ExecState::kStopping);
  int frames = 0;
  while (e.state() == ExecState::kStopping && frames < 100) {
    run(e);
    ++frames;
  }
  EXPECT_EQ(frames, 1 + 3);  // hold 1 frame, ramp 3 frames (the last disables)
  EXPECT_EQ(e.state(), ExecState::kIdle);
  EXPECT_FALSE(safety.enabled);
  EXPECT_EQ(e.stopCause(), StopCause::kStopRequested);
}

TEST_F(Fixture, ReportedFaultStopsWithinThreeServoCyclesWhenRampIsShort) {
  cfg.hold_frames = 1;
  cfg.ramp_frames = 1;
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  e.reportFault(StopCause::kTaskFault, 42);
  EXPECT_EQ(e.state(), ExecState::kStopping);
  run(e);
  run(e);
  EXPECT_EQ(e.state(), ExecState::kFault);
  EXPECT_FALSE(safety.enabled);
  EXPECT_EQ(e.stopCause(), StopCause::kTaskFault);
  EXPECT_EQ(e.stopDetail(), 42u);
}

TEST_F(Fixture, SafeStartRefusesWhenAnyCheckFails) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  checks_state[1].pass = false;
  EXPECT_EQ(e.requestStart(), ExecStatus::kCheckFailed);
  EXPECT_EQ(e.failedCheck(), 1u);
  EXPECT_EQ(e.state(), ExecState::kIdle);
  EXPECT_FALSE(safety.enabled);
  EXPECT_EQ(safety.enable_calls, 0);
  EXPECT_EQ(checks_state[2].calls, 0);  // stops at the first failure
  run(e);
  EXPECT_EQ(e.stats(1).runs, 0u);  // servo does not run while idle
  checks_state[1].pass = true;
  EXPECT_EQ(e.requestStart(), ExecStatus::kOk);
  EXPECT_TRUE(safety.enabled);
  EXPECT_EQ(safety.enable_calls, 1);
  for (const Check& c : checks_state) EXPECT_GE(c.calls, 1);
}

TEST_F(Fixture, WatchdogTripsWhenFramesStopArriving) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  EXPECT_FALSE(e.watchdogCheck(time.now));  // not armed before the first frame
  run(e);
  run(e);
  EXPECT_EQ(wd.kicks, 2);
  const std::uint64_t last = time.now;
  EXPECT_FALSE(e.watchdogCheck(last + cfg.watchdog_timeout_ns));
  // The timer interrupt sees no healthy frame for longer than the timeout: amplifiers off now.
  EXPECT_TRUE(e.watchdogCheck(last + cfg.watchdog_timeout_ns + 1));
  EXPECT_FALSE(safety.enabled);
  time.now = last + cfg.watchdog_timeout_ns + 1;
  e.runFrame(frame, time.now);
  ++frame;
  EXPECT_EQ(e.state(), ExecState::kFault);
  EXPECT_EQ(e.stopCause(), StopCause::kWatchdogExpired);
  EXPECT_EQ(wd.kicks, 2);  // the hardware watchdog is no longer kicked
  EXPECT_EQ(e.clearFault(), ExecStatus::kOk);
  EXPECT_EQ(e.state(), ExecState::kIdle);
}

TEST_F(Fixture, WatchdogTripsWhenATaskHangsBeyondTheTimeout) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  cart.exec_ns = 5 * kMs;  // a hang: the frame finishes 5 ms late, not healthy
  run(e);
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
  EXPECT_EQ(wd.kicks, 1);
  run(e);  // next frame finds no healthy frame for > 3 ms
  EXPECT_EQ(e.state(), ExecState::kFault);
  EXPECT_FALSE(safety.enabled);
  // The first cause stays latched.
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
}

TEST_F(Fixture, ServoKeepsRunningAcrossAThousandFrames) {
  Executive e = make();
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  for (int i = 0; i < 1000; ++i) run(e);
  EXPECT_EQ(e.state(), ExecState::kRunning);
  EXPECT_EQ(e.stats(1).runs, 1000u);
  EXPECT_EQ(e.stats(3).runs, 100u);
  EXPECT_EQ(e.stats(4).runs, 10u);
  EXPECT_EQ(e.framesRun(), 1000u);
  EXPECT_EQ(e.stats(1).max_ns, 100 * kUs);
  // Busiest frames: servo 100 + cartesian 300 + command 50 + telemetry 80 (housekeeping's
  // phase 5 never meets telemetry's phase 0).
  EXPECT_EQ(e.maxFrameBusyNs(), 530 * kUs);
  EXPECT_EQ(e.lastFrameBusyNs(), 450 * kUs);  // frame 999: servo, cartesian, command
}

TEST_F(Fixture, BadConfigurationsAreRejectedAndNamed) {
  auto expectBad = [&](ConfigError want) {
    Executive e = make();
    EXPECT_EQ(e.init(), ExecStatus::kBadConfig);
    EXPECT_EQ(e.configError(), want);
    EXPECT_EQ(e.state(), ExecState::kFault);
    EXPECT_FALSE(safety.enabled);
    EXPECT_EQ(e.requestStart(), ExecStatus::kWrongState);
    EXPECT_EQ(e.clearFault(), ExecStatus::kWrongState);  // a config fault is not clearable
  };
  const TaskSpec good = table[0];
  table[0].period_frames = 0;
  expectBad(ConfigError::kBadPeriod);
  table[0] = good;
  table[0].phase_frames = 1;
  expectBad(ConfigError::kBadPhase);
  table[0] = good;
  table[0].deadline_ns = 2 * kMs;
  expectBad(ConfigError::kBadWindow);
  table[0] = good;
  table[0].budget_ns = 600 * kUs;  // 200 + 600 > 700
  expectBad(ConfigError::kBadWindow);
  table[0] = good;
  table[0].fn = nullptr;
  expectBad(ConfigError::kNullTask);
  table[0] = good;
  // Budgets of one frame over 1 ms: servo 150 + cart 400 + cmd 50 + telem 100 + this 350.
  table[4] = {"heavy", 10, 0, 0, 350 * kUs, 900 * kUs, kAlwaysStates, FakeTask::run, &house};
  expectBad(ConfigError::kFrameOverload);
  table[4].phase_frames = 1;  // moved to a frame without telemetry: 1050 - 100 fits
  Executive ok = make();
  EXPECT_EQ(ok.init(), ExecStatus::kOk);
  // Period 997, phase 3 meets telemetry (period 10, phase 0) only in frame 1000 of the 9970-frame
  // hyperperiod: a check over the longest period alone would miss it.
  table[4].period_frames = 997;
  table[4].phase_frames = 3;
  expectBad(ConfigError::kFrameOverload);
  table[4].budget_ns = 250 * kUs;  // 950 us in that frame: fits
  Executive ok2 = make();
  EXPECT_EQ(ok2.init(), ExecStatus::kOk);
  table[3].period_frames = 991;
  table[3].phase_frames = 0;
  expectBad(ConfigError::kBadPeriod);  // hyperperiod 991 * 997 too long
}

struct StopLog {
  std::vector<StopCause> causes;
  static void hook(void* p, StopCause c) { static_cast<StopLog*>(p)->causes.push_back(c); }
};

TEST_F(Fixture, StopHookSeesEachStopOnceWithItsCause) {
  Executive e = make();
  StopLog sl;
  e.setStopHook(StopLog::hook, &sl);
  ASSERT_EQ(e.init(), ExecStatus::kOk);
  ASSERT_EQ(e.requestStart(), ExecStatus::kOk);
  run(e);
  cart.exec_ns = 600 * kUs;
  run(e);  // deadline miss
  cart.exec_ns = 300 * kUs;
  e.reportFault(StopCause::kTaskFault, 1);  // while stopping: latched cause unchanged
  for (int i = 0; i < 100 && e.state() == ExecState::kStopping; ++i) run(e);
  EXPECT_EQ(sl.causes, (std::vector<StopCause>{StopCause::kDeadlineMissed}));
  EXPECT_EQ(e.stopCause(), StopCause::kDeadlineMissed);
  EXPECT_EQ(e.state(), ExecState::kFault);
}

}  // namespace
}  // namespace gcmsc::board
