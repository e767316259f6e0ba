// What a run of gcmsc-faults is and what it gives (faults.cpp runs the CAN-path classes,
// uplink_faults.cpp the uplink classes): a task's standalone run, one run's outcome.
#pragma once

#include <string>
#include <vector>

#include "host_sim/sim/runner.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/fault_plan.hpp"

namespace gcmsc::campaign {

/// A task's standalone run: its result and when the primitive ran (plant time).
struct Standalone {
  sim::RunResult r;
  double t_start = 0.0;  ///< plant time of the primitive's start [s]
};

/// One run's outcome (a line of runs.tsv).
struct Outcome {
  Draw d;
  std::string task, klass, device, expected, result, stop_cause;
  double t_inject = 0.0;
  bool concerns = true;  ///< false: the task must carry on
  int cycles = -1;       ///< servo cycles from the first cycle the fault can be known to the stop
  bool ok = false;
  std::string note;
};

/// Servo cycles after the stop in which nothing may move (past the executive's 52-frame safe
/// stop), and the most cycles a stop may take.
inline constexpr int kHoldTicks = 80;
inline constexpr int kMaxStopCycles = 3;

/// The verdict every class shares, appended to why: a fault that concerns the task stopped it
/// with the class's result and stop cause 1 to kMaxStopCycles servo cycles after known_tick
/// (out.cycles set; -1 if it was never known); one that does not, the task carried on to its
/// standalone result and env_final within env_tol of max(|standalone env range|, 5).
void judgeEnd(const FaultClass& c, const sim::RunResult& r, const Standalone& s, int known_tick,
              int stop_tick, double env_tol, Outcome& out, std::vector<std::string>& why);

/// The run of an uplink class's draw d on task t (standalone s): the task's primitive sent as a
/// sequence by a station over an in-process link to a RemoteSite on the runner (uplink_faults.cpp).
Outcome runUplinkDraw(const Draw& d, const NamedTask& t, const Standalone& s,
                      const std::string& dir, double env_tol);

}  // namespace gcmsc::campaign
