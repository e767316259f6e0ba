// Monte-Carlo campaign: loading, the campaign directory, sample files, forked workers (see
// montecarlo.hpp). The report: mc_report.cpp.
#include "tools/umi/montecarlo.hpp"

#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <toml++/toml.h>

#include "tools/umi/mc_files.hpp"

namespace gcmsc::umi {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string fingerprintOf(const CampaignSpec& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the files' text
  for (const std::string& f : {s.sequence, s.uncertainty, s.scene_file, s.world_file}) {
    for (unsigned char ch : f.empty() ? std::string() : readText(f) + "\x1f")
      h = (h ^ ch) * 1099511628211ull;
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string absolute(const std::string& p) {
  return p.empty() ? p : fs::absolute(p).lexically_normal().string();
}

/// A sample's prediction: over the drawn link when it has one (simulateUplink), else the steps
/// back to back (simulateMujoco); send_end: how the link's send session ended ("" without one).
int predictSample(const Sequence& seq, const PredictOptions& po, std::vector<StepOutcome>& steps,
                  std::string& send_end) {
  return po.link ? simulateUplink(seq, po, &steps, &send_end) : simulateMujoco(seq, po, &steps);
}

/// Runs sample k of c with stdout (the printed prediction) to log; fills r.
void runOne(const Campaign& c, int k, SampleRecord& r) {
  r.k = k;
  r.seed = sampleSeed(c.spec.seed, static_cast<std::uint64_t>(k));
  r.values = c.unc.draw(r.seed);
  PredictOptions po = c.base;
  c.unc.apply(r.values, r.seed, po);
  po.write_csv = false;
  po.plot = false;
  std::string send_end;
  r.exit_code = predictSample(c.seq, po, r.steps, send_end);
  r.success = r.exit_code == 0;
  r.cause.clear();
  if (r.success) return;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const StepOutcome& s = r.steps[i];
    if (s.ran && !s.accepted) {
      r.cause = "step " + std::to_string(i + 1) + " " + s.label + ": " +
                (s.result.empty() ? "did not end" : s.result);
      return;
    }
  }
  if (r.exit_code == 4)
    r.cause = "the scene could not be built or the plant diverged";
  else if (!send_end.empty())
    r.cause = "not every step ran: send ended with exit " + send_end;
  else
    r.cause = "exit " + std::to_string(r.exit_code);
}

/// The sample's files: its log while it runs, then its record (renamed into place).
void runAndWrite(const Campaign& c, int k) {
  const std::string log = samplePath(c.dir, k, ".log");
  std::fflush(stdout);
  const int saved = dup(1);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    ::close(fd);
  }
  SampleRecord r;
  runOne(c, k, r);
  std::fflush(stdout);
  dup2(saved, 1);
  ::close(saved);
  writeSample(c.dir, r);
}

int countDone(const Campaign& c, int from, int to) {
  int n = 0;
  for (int k = from; k < to; ++k) n += fs::exists(samplePath(c.dir, k, ".toml")) ? 1 : 0;
  return n;
}

/// The progress bar: redrawn in place on a terminal; elsewhere (a log, a batch job's output) a
/// line at each tenth and at the end.
void progressBar(int done, int total, double secs, int* last_tenth) {
  if (!isatty(2)) {
    const int tenth = total ? done * 10 / total : 10;
    if (tenth == *last_tenth) return;
    *last_tenth = tenth;
    std::fprintf(stderr, "%d/%d samples  %.1f s  %.2f samples/s\n", done, total, secs,
                 secs > 0 ? done / secs : 0.0);
    return;
  }
  const int width = 40;
  const int fill = total ? done * width / total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d samples  %.1f s  %.2f samples/s ",
               std::string(static_cast<std::size_t>(fill), '#').c_str(),
               std::string(static_cast<std::size_t>(width - fill), '.').c_str(), done, total, secs,
               secs > 0 ? done / secs : 0.0);
  std::fflush(stderr);
}

}  // namespace

int coreCount() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

int loadCampaign(CampaignSpec spec, const std::string& dir, Campaign& c) {
  spec.sequence = absolute(spec.sequence);
  spec.uncertainty = absolute(spec.uncertainty);
  spec.scene_file = absolute(spec.scene_file);
  spec.world_file = absolute(spec.world_file);
  const auto r = loadSequence(spec.sequence);
  if (!r.ok) {
    std::fprintf(stderr, "%sgcmsc-umi: %s: %zu error(s); nothing simulated\n",
                 r.errorText().c_str(), spec.sequence.c_str(), r.errors.size());
    return 2;
  }
  c.seq = r.sequence;
  c.base = PredictOptions{};
  c.base.scene_file = spec.scene_file;
  c.base.world_file = spec.world_file;
  c.base.direct = spec.direct;
  const auto world = predictionWorld(c.seq, c.base);
  if (!world) return 2;
  auto u = loadUncertainty(spec.uncertainty, *world);
  if (!u.ok()) {
    std::fprintf(stderr, "%sgcmsc-umi: %s: %zu error(s); nothing simulated\n",
                 u.errorText().c_str(), spec.uncertainty.c_str(), u.errors.size());
    return 2;
  }
  c.unc = u.u;
  spec.fingerprint = fingerprintOf(spec);
  c.spec = spec;
  c.dir = dir;
  return 0;
}

int prepareDir(const Campaign& c) {
  std::error_code ec;
  fs::create_directories(c.dir + "/samples", ec);
  if (!fs::is_directory(c.dir + "/samples")) {
    std::fprintf(stderr, "gcmsc-umi: cannot create %s/samples\n", c.dir.c_str());
    return 2;
  }
  CampaignSpec there;
  std::string err;
  if (readCampaignSpec(c.dir, there, err)) {
    if (there.fingerprint != c.spec.fingerprint || there.seed != c.spec.seed ||
        there.samples != c.spec.samples || there.direct != c.spec.direct) {
      std::fprintf(stderr,
                   "gcmsc-umi: %s holds another campaign (other files, seed, sample count or "
                   "path: %s); give another --out or remove it\n",
                   c.dir.c_str(), (c.dir + "/campaign.toml").c_str());
      return 2;
    }
    return 0;
  }
  return writeCampaignSpec(c.dir, c.spec) ? 0 : 2;
}

int runSamples(const Campaign& c, int from, int to, int jobs, bool progress) {
  std::vector<int> todo;
  for (int k = from; k < to; ++k)
    if (!fs::exists(samplePath(c.dir, k, ".toml"))) todo.push_back(k);
  const int already = (to - from) - static_cast<int>(todo.size());
  if (already > 0)
    std::fprintf(stderr, "gcmsc-umi: %d of samples %d..%d already done (not run again)\n", already,
                 from, to - 1);
  if (todo.empty()) return 0;
  jobs = std::max(1, std::min(jobs, static_cast<int>(todo.size())));
  std::fflush(stdout);
  std::fflush(stderr);
  std::vector<pid_t> pids;
  for (int j = 0; j < jobs; ++j) {
    const pid_t pid = fork();
    if (pid == 0) {
      for (std::size_t i = static_cast<std::size_t>(j); i < todo.size();
           i += static_cast<std::size_t>(jobs))
        runAndWrite(c, todo[i]);
      std::fflush(nullptr);
      _exit(0);
    }
    if (pid < 0) {
      std::perror("gcmsc-umi: fork");
      break;
    }
    pids.push_back(pid);
  }
  const auto t0 = std::chrono::steady_clock::now();
  int bad = 0, tenth = -1;
  std::size_t left = pids.size();
  while (left > 0) {
    for (pid_t& p : pids) {
      if (p <= 0) continue;
      int st = 0;
      if (waitpid(p, &st, WNOHANG) == p) {
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) ++bad;
        p = 0;
        --left;
      }
    }
    if (progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progressBar(countDone(c, from, to) - already, static_cast<int>(todo.size()), s, &tenth);
    }
    if (left > 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (progress && isatty(2)) std::fprintf(stderr, "\n");
  if (bad) std::fprintf(stderr, "gcmsc-umi: %d worker(s) did not end cleanly\n", bad);
  return bad ? 4 : 0;
}

int rerunSample(const Campaign& c, int k) {
  SampleRecord r;
  r.k = k;
  r.seed = sampleSeed(c.spec.seed, static_cast<std::uint64_t>(k));
  r.values = c.unc.draw(r.seed);
  const auto names = c.unc.variables();
  std::printf("sample %d (seed %016llx) of campaign seed %llu:\n", k,
              static_cast<unsigned long long>(r.seed),
              static_cast<unsigned long long>(c.spec.seed));
  for (std::size_t i = 0; i < names.size(); ++i)
    std::printf("  %s = %.6g\n", names[i].c_str(), r.values[i]);
  PredictOptions po = c.base;
  c.unc.apply(r.values, r.seed, po);
  po.out_dir = c.dir + "/sample-" + std::to_string(k);
  std::string send_end;
  return predictSample(c.seq, po, r.steps, send_end);
}

}  // namespace gcmsc::umi
