// The Monte-Carlo commands of gcmsc-umi (CLI11): simulate --samples, campaign submit|collect,
// and the campaign of send --require-success (mc_cli.hpp).
#include "tools/umi/mc_cli.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "tools/umi/montecarlo.hpp"
#include "tools/umi/slurm.hpp"

namespace gcmsc::umi {
namespace {

/// The options every campaign command shares.
struct McArgs {
  std::string sequence, uncertainty, out, scene, world, range;
  int samples = 0, jobs = 0, sample = -1;
  std::uint64_t seed = 1;
  bool direct = false, no_plot = false;
};

void addCampaignOptions(CLI::App& app, McArgs& a) {
  app.add_option("SEQ", a.sequence, "the sequence file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--samples", a.samples, "N: samples of the campaign (samples 0 .. N-1)")
      ->required()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--uncertainty", a.uncertainty,
                 "the uncertainty file (TOML: [scene.KEY], [sensor.KEY], [operator.KEY], "
                 "[arm.KEY], [link.KEY] distributions; a link key sends each sample over the "
                 "drawn link to a simulated remote site; tools/umi/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seed", a.seed,
                 "campaign seed S (default 1); sample k's seed derives from S, k");
  app.add_option("--out", a.out,
                 "the campaign directory (default <sequence name>-mc): campaign.toml, samples/, "
                 "report.json, report.md, PNGs; samples already in it are not run again");
  auto* sc = app.add_option("--scene", a.scene, "the remote's scene (a task file), as simulate");
  auto* wo = app.add_option("--world", a.world, "the remote's world file, as simulate");
  sc->excludes(wo);
  app.add_flag("--direct", a.direct, "the direct path (as gcmsc-sim --direct; default CAN)");
}

CampaignSpec specOf(const McArgs& a) {
  CampaignSpec s;
  s.sequence = a.sequence;
  s.uncertainty = a.uncertainty;
  s.scene_file = a.scene;
  s.world_file = a.world;
  s.direct = a.direct;
  s.seed = a.seed;
  s.samples = a.samples;
  return s;
}

/// Loads the campaign into its directory (created or checked); exit code.
int open(const McArgs& a, Campaign& c) {
  std::string dir = a.out;
  if (dir.empty()) {
    const auto r = loadSequence(a.sequence);
    dir = (r.ok ? r.sequence.name : std::string("sequence")) + "-mc";
  }
  if (const int rc = loadCampaign(specOf(a), dir, c)) return rc;
  return prepareDir(c);
}

bool parseRange(const std::string& s, int n, int& from, int& to) {
  if (s.empty()) {
    from = 0;
    to = n;
    return true;
  }
  const auto colon = s.find(':');
  if (colon == std::string::npos) return false;
  try {
    from = std::stoi(s.substr(0, colon));
    to = std::stoi(s.substr(colon + 1));
  } catch (...) {
    return false;
  }
  to = std::min(to, n);
  return from >= 0 && from <= to;
}

int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? -1 : 2;
  }
  return 0;
}

}  // namespace

bool isMonteCarloSimulate(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" || a.rfind("--samples=", 0) == 0 || a == "--uncertainty" ||
        a.rfind("--uncertainty=", 0) == 0)
      return true;
  }
  return false;
}

int monteCarloSimulate(int argc, char** argv) {
  CLI::App app{
      "gcmsc-umi simulate SEQ --samples N --uncertainty FILE: the Monte-Carlo prediction. Each "
      "sample runs the whole sequence on the MuJoCo plant (as simulate) in a world drawn from "
      "the uncertainty file with its own seed (with [link.KEY] draws: sent as send sends it, "
      "over the drawn link, to core's remote site on that plant); the report gives P(every step "
      "ended with an "
      "accepted result) with its 95 % Wilson score interval, per-step histograms, the failing "
      "samples and a Spearman sensitivity of each uncertain variable.",
      "gcmsc-umi simulate"};
  McArgs a;
  addCampaignOptions(app, a);
  a.jobs = coreCount();
  app.add_option("--jobs", a.jobs, "worker processes (default: the core count)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--sample", a.sample,
                 "K: rerun sample K alone, its prediction printed, predict.csv and predict.png "
                 "in DIR/sample-K")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--range", a.range,
                 "A:B: run only samples A .. B-1 into DIR, no report (a Slurm array task's "
                 "share; gcmsc-umi campaign collect DIR reports)");
  app.add_flag("--no-plot", a.no_plot, "no PNGs");
  // argv[1] is "simulate": CLI11 parses from it on.
  if (const int rc = parse(app, argc - 1, argv + 1)) return rc < 0 ? 0 : rc;
  Campaign c;
  if (const int rc = open(a, c)) return rc;
  if (a.sample >= 0) {
    if (a.sample >= a.samples) {
      std::fprintf(stderr, "gcmsc-umi: --sample %d is not below --samples %d\n", a.sample,
                   a.samples);
      return 2;
    }
    return rerunSample(c, a.sample);
  }
  int from = 0, to = 0;
  if (!parseRange(a.range, a.samples, from, to)) {
    std::fprintf(stderr, "gcmsc-umi: --range is A:B with 0 <= A <= B\n");
    return 2;
  }
  std::printf("campaign %s: %s, %d samples, seed %llu, %d jobs, %s path\n%s", c.dir.c_str(),
              c.seq.name.c_str(), a.samples, static_cast<unsigned long long>(a.seed), a.jobs,
              a.direct ? "direct" : "CAN", c.unc.describe().c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  if (const int rc = runSamples(c, from, to, a.jobs, true)) return rc;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("ran samples %d..%d in %.1f s wall\n", from, to - 1, secs);
  if (!a.range.empty()) return 0;
  return collectCampaign(c.dir, !a.no_plot);
}

int campaignCommand(int argc, char** argv) {
  CLI::App app{"gcmsc-umi campaign: a Monte-Carlo campaign on a batch engine (Slurm)",
               "gcmsc-umi campaign"};
  app.require_subcommand(1);
  McArgs a;
  SlurmOptions so;
  auto* submit = app.add_subcommand(
      "submit",
      "write a Slurm job array for the campaign (DIR/slurm/array.sh) and submit it with sbatch: "
      "each array task runs its range of samples with simulate --range into DIR (which must be "
      "on a filesystem every node shares); collect DIR afterwards");
  addCampaignOptions(*submit, a);
  bool slurm = false;
  submit->add_flag("--slurm", slurm, "submit to Slurm (the one batch engine supported)")
      ->required();
  submit->add_option("--tasks", so.tasks, "array tasks (default: ceil(N / 50))")
      ->check(CLI::Range(1, 100000));
  submit
      ->add_option("--cpus-per-task", so.cpus_per_task,
                   "CPUs per array task (its simulate --jobs; default 1)")
      ->check(CLI::Range(1, 1024));
  submit->add_option("--partition", so.partition, "sbatch --partition");
  submit->add_option("--time", so.time_limit, "sbatch --time of each array task (default 1:00:00)");
  submit->add_option("--sbatch", so.sbatch, "the sbatch program (default sbatch)");
  submit->add_flag("--wait", so.wait, "sbatch --wait: return when every array task has ended");
  submit->add_flag("--dry-run", so.dry_run, "write the script, submit nothing");
  std::string dir;
  bool no_plot = false;
  auto* collect = app.add_subcommand(
      "collect",
      "merge the samples in DIR into its report (report.json, report.md, PNGs); a "
      "campaign with samples missing is reported as PARTIAL (exit 1)");
  collect->add_option("DIR", dir, "the campaign directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  collect->add_flag("--no-plot", no_plot, "no PNGs");
  if (const int rc = parse(app, argc - 1, argv + 1)) return rc < 0 ? 0 : rc;
  if (collect->parsed()) {
    CampaignReport r;
    if (const int rc = collectCampaign(dir, !no_plot, &r)) return rc;
    return r.partial() ? 1 : 0;
  }
  Campaign c;
  if (const int rc = open(a, c)) return rc;
  return submitSlurm(c, so);
}

int requireSuccess(const RequireSuccess& rq, const std::string& sequence,
                   const PredictOptions& po) {
  McArgs a;
  a.sequence = sequence;
  a.uncertainty = rq.uncertainty;
  a.samples = rq.samples;
  a.seed = rq.seed;
  a.out = rq.out;
  a.scene = po.scene_file;
  a.world = po.world_file;
  a.direct = po.direct;
  Campaign c;
  if (const int rc = open(a, c)) return rc;
  if (const int rc = runSamples(c, 0, rq.samples, rq.jobs > 0 ? rq.jobs : coreCount(), true))
    return rc;
  CampaignReport r;
  if (const int rc = collectCampaign(c.dir, true, &r)) return rc;
  if (r.lo < rq.p) {
    std::fprintf(stderr,
                 "gcmsc-umi send --require-success %.3f: REFUSED: the 95 %% interval's lower "
                 "bound %.3f (P = %.3f, %d of %d samples) is below %.3f; nothing sent "
                 "(report: %s/report.md)\n",
                 rq.p, r.lo, r.p, r.successes, r.done, rq.p, c.dir.c_str());
    return 1;
  }
  std::printf(
      "send --require-success %.3f: lower bound %.3f (P = %.3f, %d of %d samples): "
      "sending\n",
      rq.p, r.lo, r.p, r.successes, r.done);
  return 0;
}

}  // namespace gcmsc::umi
