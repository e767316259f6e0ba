// Monte-Carlo prediction of a sequence's success (gcmsc-umi simulate SEQ --samples N
// --uncertainty FILE): N samples, each the whole sequence on the MuJoCo plant (simulateMujoco,
// CAN path by default) in a world drawn from the uncertainty file with the sample's own seed.
//
// A campaign lives in one directory: campaign.toml (what it runs: files, seed, N, path), one
// samples/NNNNNN.toml per sample done (written whole, then renamed into place, so a sample file
// is complete or absent) with its printed prediction in samples/NNNNNN.log. Samples already
// there are not run again (resume), and a range of samples may be run by another process on
// another machine into the same directory (a Slurm array task: slurm.hpp). collectCampaign reads
// whatever samples are there and writes the report (report.json, report.md, PNGs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/umi/predict.hpp"
#include "tools/umi/uncertainty.hpp"

namespace gcmsc::umi {

struct CampaignSpec {
  std::string sequence;     ///< sequence file (absolute)
  std::string uncertainty;  ///< uncertainty file (absolute)
  std::string scene_file;   ///< --scene (absolute, or "")
  std::string world_file;   ///< --world (absolute, or "")
  bool direct = false;
  std::uint64_t seed = 1;
  int samples = 0;
  /// Hash of the sequence, uncertainty and scene/world files' text: a directory is resumed only
  /// by the campaign that made it.
  std::string fingerprint;
};

struct SampleRecord {
  int k = 0;
  std::uint64_t seed = 0;
  int exit_code = 0;           ///< simulateMujoco's
  bool success = false;        ///< every step ended with an accepted result
  std::string cause;           ///< why not ("step 2 close: end_time"), "" on success
  std::vector<double> values;  ///< the uncertain variables, in Uncertainty::variables() order
  std::vector<StepOutcome> steps;
};

/// Everything a campaign needs, loaded and checked (the sequence, its world, the uncertainty).
struct Campaign {
  CampaignSpec spec;
  std::string dir;
  Sequence seq;
  Uncertainty unc;
  PredictOptions base;  ///< scene/world file, path
};

/// Loads the files of spec, fills spec.fingerprint; errors on stderr (exit code 2).
int loadCampaign(CampaignSpec spec, const std::string& dir, Campaign& c);

/// Writes dir/campaign.toml, or checks that the one there is this campaign's; exit code (2 if
/// the directory holds another campaign).
int prepareDir(const Campaign& c);

/// Runs samples [from, to) not yet in the directory on `jobs` forked workers; progress bar on
/// stderr. 0, or 4 if a worker did not end cleanly.
int runSamples(const Campaign& c, int from, int to, int jobs, bool progress);

/// Runs sample k alone with its full output: its prediction printed, predict.csv and
/// predict.png in dir/sample-K (simulate --sample K).
int rerunSample(const Campaign& c, int k);

struct CampaignReport {
  int planned = 0, done = 0, successes = 0;
  double p = 0, lo = 0, hi = 0;  ///< success fraction and its 95 % Wilson score interval
  [[nodiscard]] bool partial() const { return done < planned; }
};

/// Reads dir (campaign.toml and every sample file), writes report.json, report.md and the PNGs
/// (unless plot is false), prints the summary. Exit code 2 if dir is not a campaign.
int collectCampaign(const std::string& dir, bool plot, CampaignReport* out = nullptr);

/// The 95 % Wilson score interval of k successes in n trials.
void wilson95(int k, int n, double* lo, double* hi);

/// Spearman's rank correlation of x and y (average ranks for ties); NaN if either is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

/// The number of processors online (the default of --jobs).
int coreCount();

}  // namespace gcmsc::umi
