// The Slurm job array of a campaign (see slurm.hpp).
#include "tools/umi/slurm.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace gcmsc::umi {
namespace {

/// s in single quotes for the shell.
std::string quote(const std::string& s) {
  std::string o = "'";
  for (char ch : s) o += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return o + "'";
}

std::string selfExe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("gcmsc-umi") : p.string();
}

}  // namespace

int submitSlurm(const Campaign& c, const SlurmOptions& o) {
  const int n = c.spec.samples;
  const int tasks = std::min(n, o.tasks > 0 ? o.tasks : (n + 49) / 50);
  const int per = (n + tasks - 1) / tasks;
  const std::string dir = std::filesystem::absolute(c.dir).lexically_normal().string();
  std::error_code ec;
  std::filesystem::create_directories(dir + "/slurm", ec);
  const std::string script = dir + "/slurm/array.sh";
  std::string cmd = quote(selfExe()) + " simulate " + quote(c.spec.sequence) + " --samples " +
                    std::to_string(n) + " --uncertainty " + quote(c.spec.uncertainty) + " --seed " +
                    std::to_string(c.spec.seed) + " --out " + quote(dir) + " --jobs " +
                    std::to_string(o.cpus_per_task);
  if (!c.spec.scene_file.empty()) cmd += " --scene " + quote(c.spec.scene_file);
  if (!c.spec.world_file.empty()) cmd += " --world " + quote(c.spec.world_file);
  if (c.spec.direct) cmd += " --direct";
  {
    std::ofstream f(script);
    f << "#!/bin/bash\n"
      << "# gcmsc-umi campaign submit: " << c.seq.name << ", " << n << " samples in " << tasks
      << " array tasks of " << per << "\n"
      << "#SBATCH --job-name=gcmsc-mc-" << c.seq.name << "\n"
      << "#SBATCH --array=0-" << tasks - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
      << "#SBATCH --time=" << o.time_limit << "\n"
      << "#SBATCH --output=" << dir << "/slurm/task-%a.out\n";
    if (!o.partition.empty()) f << "#SBATCH --partition=" << o.partition << "\n";
    f << "set -eu\n"
      << "a=$((SLURM_ARRAY_TASK_ID * " << per << "))\n"
      << "b=$((a + " << per << ")); [ \"$b\" -le " << n << " ] || b=" << n << "\n"
      << "cd " << quote(std::filesystem::current_path().string()) << "\n"
      << "exec " << cmd << " --range \"$a:$b\"\n";
    if (!f) {
      std::fprintf(stderr, "gcmsc-umi: cannot write %s\n", script.c_str());
      return 2;
    }
  }
  std::printf("campaign %s: %d samples in %d array tasks of %d (%s)\n", dir.c_str(), n, tasks, per,
              script.c_str());
  if (o.dry_run) {
    std::printf("dry run: nothing submitted\n");
    return 0;
  }
  const std::string sb = quote(o.sbatch) + (o.wait ? " --wait " : " ") + quote(script);
  std::printf("submitting: %s\n", sb.c_str());
  std::fflush(stdout);
  const int rc = std::system(sb.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "gcmsc-umi: sbatch failed (status %d)\n", rc);
    return 4;
  }
  std::printf("then: gcmsc-umi campaign collect %s\n", dir.c_str());
  return 0;
}

}  // namespace gcmsc::umi
