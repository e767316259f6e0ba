// gcmsc-replay's engine: the primitive run open-loop on recorded inputs, one CSV row per
// Cartesian cycle (format in tasks/README.md, "gcmsc-replay").
#pragma once

#include <iosfwd>
#include <string>

#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::replay {

/// Exit codes of gcmsc-replay.
enum ExitCode : int {
  kOk = 0,             ///< ran to a stop or to the end of the input
  kBadInput = 1,       ///< INPUT.csv malformed (nothing written to out)
  kUsage = 2,          ///< wrong command line
  kBadTask = 3,        ///< task file rejected (nothing written to out)
  kStartRejected = 4,  ///< Gcmsc::start() rejected the set at the first row's joints
};

/// The input and output column names, in order.
extern const char* const kInputColumns[19];
extern const char* const kOutputColumns[27];

/// Reads every row of `in` first (a malformed row: one error on err naming
/// input_name:line, nothing on out, kBadInput); then starts the primitive at the first row's
/// joint angles and steps it once per row, writing one output row per step, up to and
/// including the step on which it stops.
int run(const taskfile::Task& task, std::istream& in, const std::string& input_name,
        std::ostream& out, std::ostream& err);

}  // namespace gcmsc::replay
