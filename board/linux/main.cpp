// gcmsc-board: the arm controller card's executive on aarch64 Linux. This file wires the target:
// every object is a static instance here, handed to its users by reference. Real-time set-up
// (realtime.hpp: mlockall, SCHED_FIFO, CPU affinity), the minor frame paced by
// clock_nanosleep(TIMER_ABSTIME) on CLOCK_MONOTONIC (clock.hpp), a UDP endpoint for commands and
// telemetry (command_port.hpp, commands.cpp, status.cpp), and one of four task sets (app.hpp):
// plain (a perfect plant with the firmware's all-sources scenario), --can (the arm over CAN),
// --uplink (the uplink's remote site, its primitives on the perfect plant) or both (the uplink's
// primitives on the arm over CAN). Options: options.hpp.
#include <cstdio>

#include "board/linux/app.hpp"
#include "board/linux/port/emergency.hpp"
#include "board/linux/realtime.hpp"
#include "board/linux/uplink_tasks.hpp"
#include "executive/primitive_stop.hpp"

namespace gcmsc::board {
namespace {

App g_app;  // the card's one application instance (static, no heap)
UplinkSite g_uplink{g_app.prim, g_app.q};
TaskSpec g_tasks[kMaxTasks];
const StartCheck g_checks[] = {
    {"amplifiers disabled before start", ampsDisabledBeforeStart, &g_app},
    {"primitive started with a valid parameter set", primitiveArmed, &g_app},
    {"CAN devices fresh, no typed fault, amplifiers disabled", canHealthy, &g_app},
};

void emergencyOff(void* p) {
  static_cast<App*>(p)->arm.setAmplifiersEnabled(false);
}

// The plan's budgets and deadlines are for the 1 ms frame: scaled with --frame-us.
void scaleToFrame(TaskSpec* tasks, std::size_t n, long frame_us) {
  const auto scale = static_cast<std::uint32_t>(frame_us);  // us per frame / 1000 us
  for (std::size_t i = 0; i < n; ++i) {
    TaskSpec& t = tasks[i];
    t.offset_ns = t.offset_ns / 1000u * scale;
    t.budget_ns = t.budget_ns / 1000u * scale;
    t.deadline_ns = t.deadline_ns / 1000u * scale;
  }
}

bool openCan(App& a) {
  if (a.opt.can == nullptr) return true;
  const char* const names[can::protocol::kBusCount] = {a.opt.can_if[0], a.opt.can_if[1],
                                                       a.opt.can_if[2]};
  if (!a.can.open(names)) return false;
  a.can.disableAmplifiers();  // before the first SYNC: nothing a dead card left enabled runs on
  return true;
}

void runFrames(App& a, std::uint32_t frame_ns) {
  const std::uint64_t t0 = a.clock.nowNs() + frame_ns;
  std::uint64_t frame = 0;
  while (!a.quit && (a.opt.frames == 0 || frame < static_cast<std::uint64_t>(a.opt.frames))) {
    const std::uint64_t start = t0 + frame * frame_ns;
    a.clock.waitUntilNs(start);
    a.frame = frame;
    a.exec->runFrame(frame, start);
    ++frame;
  }
}

}  // namespace
}  // namespace gcmsc::board

int main(int argc, char** argv) {
  using namespace gcmsc::board;
  App& a = g_app;
  if (!parseArgs(argc, argv, a.opt)) return 2;
  if (a.opt.help) {
    printUsage(stdout);
    return 0;
  }
  ExecConfig cfg = kDefaultExecConfig;
  cfg.frame_ns = static_cast<std::uint32_t>(a.opt.frame_us) * 1000u;
  cfg.watchdog_timeout_ns = 3u * cfg.frame_ns;
  a.can_mode = a.opt.can != nullptr;
  const bool uplink_mode = a.opt.uplink_port != 0;
  const std::size_t n_tasks = a.can_mode && uplink_mode ? canUplinkTasks(a, g_tasks)
                              : a.can_mode  ? canTasks(a, frame_plan::kCan, commandTask, g_tasks)
                              : uplink_mode ? uplinkTasks(a, g_tasks)
                                            : plainTasks(a, g_tasks);
  scaleToFrame(g_tasks, n_tasks, a.opt.frame_us);
  static Executive exec{cfg, g_tasks, n_tasks, g_checks, 3, a.clock, a.arm, nullptr};
  a.exec = &exec;
  exec.setStopHook(abortPrimitiveOnStop, &a.prim);
  setEmergencyStop(emergencyOff, &a);
  if (exec.init() != ExecStatus::kOk) {
    std::fprintf(stderr, "gcmsc-board: task table refused (config error %u)\n",
                 static_cast<unsigned>(exec.configError()));
    return 1;
  }
  if (!realtimeSetup(a.opt) || !openUdp(a.opt, a.udp) || !openCan(a)) return 1;
  if (a.can_mode) {
    warmUpCan(a);
  } else {
    warmUpPlain(a);
  }
  a.autostart_pending = a.opt.autostart;
  if (uplink_mode && !openUplink(a, g_uplink)) return 1;
  std::fflush(stdout);
  runFrames(a, cfg.frame_ns);
  a.arm.setAmplifiersEnabled(false);
  if (a.can_mode) a.can.command(gcmsc::JointVec<6>::Zero(), false);  // Shutdown to every amplifier
  printSummary(a, g_tasks, n_tasks);
  return 0;
}
