// gcmsc-soak: the paper's tasks back to back on the CAN path, round after round, until at least
// --cycles servo cycles have run, with the F/T sensor's noise seeded anew each round; every run
// checked (README.md). Exit 0: every check held; 1: a check failed (listed); 2: bad options.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "executive/driver_faults.hpp"
#include "host_sim/can/can_rig.hpp"
#include "tools/campaign/campaign.hpp"

using namespace gcmsc;

namespace {

// The smallest environment range the tolerance is a fraction of [mm or deg]: the F/T noise of
// another seed moves a compliant task's end by a fraction of a millimetre.
constexpr double kMinSpan = 5.0;

struct Options {
  std::uint64_t cycles = 10'000'000;
  std::string tasks_dir = "tasks/paper";
  std::vector<std::string> files;
  std::string out = "build/soak";
  long rss_slack_kb = 2048;
  double env_tol = 0.05;
  bool verbose = false;
};

void help() {
  std::printf(
      "usage: gcmsc-soak [--cycles N] [--tasks DIR] [--task FILE]... [--out DIR]\n"
      "                  [--rss-slack-kb K] [--env-tol F] [--verbose]\n"
      "Runs the task files back to back on the CAN path (sensor noise, the buses' timing), one\n"
      "round of every task after another, until at least N executive servo cycles have run.\n"
      "First each task alone (its standalone run, noise seed 1), then round r with noise seed\n"
      "r + 1. Checked throughout: every number the primitive reads, outputs and reports is finite\n"
      "(every Cartesian cycle); no deadline miss, overrun or skipped frame in the executive's\n"
      "accounting; its frame and run counters equal the runner's frames; the CAN master's error\n"
      "counters stay 0 and its accepted frames per bus cycle equal the standalone run's; resident\n"
      "memory after the first round stays within K kB; each run's result code is its standalone\n"
      "run's (round 0 bit for bit, later rounds the code and the environment's final value within\n"
      "F of max(its standalone range, 5 mm or deg)); log.csv and result.json complete and "
      "parseable.\n"
      "  --cycles N        servo cycles to run at least (default 10000000; at least 2 rounds run)\n"
      "  --tasks DIR       the task files' folder (default tasks/paper)\n"
      "  --task FILE       one task file (repeatable; instead of --tasks)\n"
      "  --out DIR         each task's log.csv and result.json, rewritten every round, and\n"
      "                    summary.txt (default build/soak)\n"
      "  --rss-slack-kb K  allowed growth of resident memory after round 0 (default 2048)\n"
      "  --env-tol F       env_final tolerance, fraction of max(|env range|, 5) (default 0.05)\n"
      "  --verbose         one line per run\n");
}

bool parse(int argc, char** argv, Options& o, int& rc) {
  char* end = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    end = nullptr;
    if (a == "-h" || a == "--help") {
      help();
      rc = 0;
      return false;
    } else if (a == "--cycles" && has) {
      o.cycles = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0' || o.cycles == 0) break;
      end = nullptr;
    } else if (a == "--tasks" && has) {
      o.tasks_dir = argv[++i];
    } else if (a == "--task" && has) {
      o.files.push_back(argv[++i]);
    } else if (a == "--out" && has) {
      o.out = argv[++i];
    } else if (a == "--rss-slack-kb" && has) {
      o.rss_slack_kb = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || o.rss_slack_kb < 0) break;
      end = nullptr;
    } else if (a == "--env-tol" && has) {
      o.env_tol = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(o.env_tol >= 0)) break;
      end = nullptr;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      std::fprintf(stderr, "gcmsc-soak: unknown argument or missing value '%s' (--help)\n",
                   a.c_str());
      rc = 2;
      return false;
    }
  }
  if (end != nullptr) {
    std::fprintf(stderr, "gcmsc-soak: bad number (--help)\n");
    rc = 2;
    return false;
  }
  return true;
}

/// What one run left: its result and the counters checked against the standalone run.
struct Run {
  sim::RunResult r;
  std::uint64_t frames = 0;
  std::uint32_t setup_cycles = 0;  ///< bus cycles before the executive's first frame
  std::uint32_t accepted = 0;      ///< frames the CAN master accepted
  std::vector<std::string> problems;
};

std::uint32_t rxErrors(const can::RxCounters& c) {
  return c.unknown_id + c.wrong_length + c.wrong_format + c.out_of_range + c.invalid + c.stale +
         c.duplicate + c.wrong_bus + c.rx_limit_hits + c.tx_failures;
}

Run runOnce(const campaign::NamedTask& t, std::uint32_t seed, const std::string& dir) {
  Run run;
  sim::RunOptions o;
  o.out_dir = dir;
  o.noise_seed = seed;
  const sim::SimRunner* runner = nullptr;
  std::string nan_field;
  std::uint32_t nan_cycle = 0;
  o.on_cartesian = [&](const GcmscInputs& in, const GcmscOutputs& out, GcmscResult) {
    if (!nan_field.empty() || runner == nullptr) return;
    nan_field = campaign::nonFinite(in, out, runner->status());
    nan_cycle = runner->status().cycle;
  };
  can::RxCounters rx;
  o.on_can_tick = [&](hostsim::CanRig& rig, double) { rx = rig.master().counters(); };
  sim::SimRunner sim(t.task, o);
  runner = &sim;
  if (!sim.setup() || !sim.start(t.task.task.params).ok()) {
    run.problems.push_back("did not start: " + sim.progress().error);
    return run;
  }
  run.setup_cycles = sim.progress().can_cycles;
  while (sim.running()) (void)sim.tick();
  run.r = sim.finish();
  run.frames = sim.frames();
  run.accepted = rx.accepted;
  auto bad = [&](const std::string& s) { run.problems.push_back(s); };
  if (!nan_field.empty())
    bad("not finite: " + nan_field + " at cycle " + std::to_string(nan_cycle));
  const board::Executive& ex = sim.executive();
  const board::TaskStats& ts = ex.stats(0);
  if (ts.deadline_misses != 0 || ts.overruns != 0 || ex.framesSkipped() != 0)
    bad("executive: " + std::to_string(ts.deadline_misses) + " deadline misses, " +
        std::to_string(ts.overruns) + " overruns, " + std::to_string(ex.framesSkipped()) +
        " skipped frames");
  if (ex.framesRun() != run.frames || ts.runs != run.frames)
    bad("executive counted " + std::to_string(ex.framesRun()) + " frames, " +
        std::to_string(ts.runs) + " task runs; the runner " + std::to_string(run.frames));
  if (run.r.status.cycle != run.r.cycles) bad("primitive cycle counter != Cartesian cycles");
  if (run.r.can_cycles != run.setup_cycles + run.frames)
    bad("bus cycles " + std::to_string(run.r.can_cycles) + " != setup " +
        std::to_string(run.setup_cycles) + " + frames " + std::to_string(run.frames));
  if (rxErrors(rx) != 0) bad("CAN master error counters: " + std::to_string(rxErrors(rx)));
  const std::string files = campaign::checkRunFiles(dir, run.r);
  if (!files.empty()) bad(files);
  return run;
}

/// The run against the task's standalone run (ref): bit for bit for round 0 (same seed), else
/// the result code, env_final within tol and the master's accepted frames per bus cycle.
void compare(const Run& ref, Run& run, int round, double env_tol) {
  auto bad = [&](const std::string& s) { run.problems.push_back(s); };
  const sim::RunResult &a = ref.r, &b = run.r;
  if (a.result != b.result) bad("result " + b.result + ", standalone " + a.result);
  if (round == 0) {
    if (a.cycles != b.cycles || a.env_final != b.env_final || a.t_end_s != b.t_end_s ||
        a.max_abs_force_z_n != b.max_abs_force_z_n || ref.accepted != run.accepted)
      bad("round 0 (the standalone seed) differs from the standalone run");
    return;
  }
  const double span = std::fmax(kMinSpan, std::fabs(a.env_max - a.env_min));
  if (std::fabs(a.env_final - b.env_final) > env_tol * span)
    bad("env_final " + std::to_string(b.env_final) + ", standalone " + std::to_string(a.env_final));
  const double ra = static_cast<double>(ref.accepted) / a.can_cycles;
  const double rb = static_cast<double>(run.accepted) / b.can_cycles;
  if (std::fabs(ra - rb) > 1e-3 * ra) bad("accepted frames per bus cycle drifted");
  if (ref.setup_cycles != run.setup_cycles) bad("setup took a different number of bus cycles");
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// In the ASan build (SAN=1) freed blocks go back to the allocator at once instead of into
// ASan's quarantine (256 MB by default), which would otherwise show as resident memory growing
// round after round and fail the soak's flat-memory check for what is ASan's own bookkeeping.
// ASAN_OPTIONS given at run time still apply after this default.
extern "C" const char* __asan_default_options() {
  return "quarantine_size_mb=0";
}
#endif

int main(int argc, char** argv) {
  Options o;
  int rc = 0;
  if (!parse(argc, argv, o, rc)) return rc;
  std::string err;
  const auto tasks = campaign::loadTasks(o.tasks_dir, o.files, &err);
  if (tasks.empty()) {
    std::fprintf(stderr, "%sgcmsc-soak: no tasks\n", err.c_str());
    return 2;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  std::vector<Run> ref;
  std::vector<double> worst(tasks.size(), 0.0);
  int failures = 0;
  auto report = [&](const campaign::NamedTask& t, const Run& run, int round) {
    for (const auto& p : run.problems)
      std::printf("FAIL round %d %s: %s\n", round, t.name.c_str(), p.c_str());
    failures += run.problems.empty() ? 0 : 1;
    if (o.verbose)
      std::printf("round %d %-26s %-20s cycles %6u frames %7llu env_final %10.4f\n", round,
                  t.name.c_str(), run.r.result.c_str(), run.r.cycles,
                  static_cast<unsigned long long>(run.frames), run.r.env_final);
  };
  for (const auto& t : tasks) {
    ref.push_back(runOnce(t, 1, o.out + "/" + t.name));
    report(t, ref.back(), -1);
  }
  std::uint64_t frames = 0, can_cycles = 0, runs = 0;
  long rss_warm = 0, rss_max = 0;
  int round = 0;
  for (; round < 2 || frames < o.cycles; ++round) {
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      Run run =
          runOnce(tasks[i], static_cast<std::uint32_t>(round + 1), o.out + "/" + tasks[i].name);
      compare(ref[i], run, round, o.env_tol);
      worst[i] = std::fmax(worst[i], std::fabs(run.r.env_final - ref[i].r.env_final));
      report(tasks[i], run, round);
      frames += run.frames;
      can_cycles += run.r.can_cycles;
      ++runs;
    }
    const long rss = campaign::residentKb();
    if (round == 0) rss_warm = rss;
    rss_max = std::max(rss_max, rss);
    std::printf("round %3d: %11llu servo cycles, %9.0f s simulated, RSS %6ld kB, %7.0f s wall\n",
                round, static_cast<unsigned long long>(frames), static_cast<double>(frames) * 1e-3,
                rss, wall());
    std::fflush(stdout);
  }
  const bool rss_ok = rss_max - rss_warm <= o.rss_slack_kb;
  if (!rss_ok) {
    std::printf("FAIL resident memory grew %ld kB after round 0 (allowed %ld)\n",
                rss_max - rss_warm, o.rss_slack_kb);
    ++failures;
  }
  char summary[512];
  std::snprintf(
      summary, sizeof summary,
      "soak: %d tasks, %d rounds, %llu runs, %llu servo cycles (%.0f s simulated), %llu bus "
      "cycles, RSS after round 0 %ld kB, max %ld kB, %.0f s wall: %d failed\n",
      static_cast<int>(tasks.size()), round, static_cast<unsigned long long>(runs),
      static_cast<unsigned long long>(frames), static_cast<double>(frames) * 1e-3,
      static_cast<unsigned long long>(can_cycles), rss_warm, rss_max, wall(), failures);
  std::printf("%s", summary);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    std::printf("  %-26s %-20s env_final %10.4f, max |deviation| over the rounds %.4f %s\n",
                tasks[i].name.c_str(), ref[i].r.result.c_str(), ref[i].r.env_final, worst[i],
                ref[i].r.env_unit.c_str());
  if (std::FILE* f = std::fopen((o.out + "/summary.txt").c_str(), "w")) {
    std::fputs(summary, f);
    std::fclose(f);
  }
  return failures == 0 ? 0 : 1;
}
