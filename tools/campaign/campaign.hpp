// What the soak (gcmsc-soak) and the fault campaign (gcmsc-faults) share: the paper's task
// files, the checks of a run's files (log.csv, result.json) and of the primitive's numbers, and
// the process's resident memory.
#pragma once

#include <string>
#include <vector>

#include "core/gcmsc/gcmsc.hpp"
#include "host_sim/sim/runner.hpp"

namespace gcmsc::campaign {

struct NamedTask {
  std::string file;  ///< the task file's path
  std::string name;  ///< its file name without .toml
  sim::SimTask task;
};

/// Every *.toml of dir, sorted by name (or the given files). Empty with *error set if one does
/// not load (the loader's field-level messages) or dir has none.
std::vector<NamedTask> loadTasks(const std::string& dir, const std::vector<std::string>& files,
                                 std::string* error);

/// Checks the run's files in dir: log.csv has its header and one row of as many numeric fields
/// (the segment column named) per Cartesian cycle, r.cycles rows, with time rising; result.json
/// is one balanced object ending in a newline naming r.result and r.cycles. "" if complete, else
/// what is wrong.
std::string checkRunFiles(const std::string& dir, const sim::RunResult& r);

/// Every number of a Cartesian cycle is finite: the inputs the primitive read, its outputs and
/// its status. "" if so, else the first field that is not.
std::string nonFinite(const GcmscInputs& in, const GcmscOutputs& out, const GcmscStatus& st);

/// Resident set size of this process [kB] (/proc/self/status VmRSS, after malloc_trim: the heap's
/// free pages returned; 0 if unreadable).
long residentKb();

}  // namespace gcmsc::campaign
