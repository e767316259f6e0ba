// A Monte-Carlo campaign as one Slurm job array (gcmsc-umi campaign submit ... --slurm): each
// array task runs its range of samples with the same simulate command a local run uses
// (--range A:B) into the campaign directory, which every node must share; `campaign collect DIR`
// merges them. docs/cluster.md.
#pragma once

#include <string>

#include "tools/umi/montecarlo.hpp"

namespace gcmsc::umi {

struct SlurmOptions {
  int tasks = 0;          ///< array tasks (0: ceil(N / 50))
  int cpus_per_task = 1;  ///< each task's --cpus-per-task and simulate --jobs
  std::string partition;
  std::string time_limit = "1:00:00";
  std::string sbatch = "sbatch";
  bool wait = false;     ///< sbatch --wait
  bool dry_run = false;  ///< write DIR/slurm/array.sh only
};

/// Writes DIR/slurm/array.sh and submits it; exit code (sbatch's, 2 if it cannot be written).
int submitSlurm(const Campaign& c, const SlurmOptions& o);

}  // namespace gcmsc::umi
