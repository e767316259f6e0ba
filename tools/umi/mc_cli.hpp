// The Monte-Carlo commands of gcmsc-umi (mc_cli.cpp; the campaign: montecarlo.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "tools/umi/predict.hpp"

namespace gcmsc::umi {

/// simulate's arguments ask for a Monte-Carlo campaign (--samples or --uncertainty).
bool isMonteCarloSimulate(int argc, char** argv);
/// gcmsc-umi simulate SEQ --samples N --uncertainty FILE [...] (argv[1] == "simulate").
int monteCarloSimulate(int argc, char** argv);
/// gcmsc-umi campaign submit ... --slurm | campaign collect DIR (argv[1] == "campaign").
int campaignCommand(int argc, char** argv);

/// send --require-success P: the campaign's settings.
struct RequireSuccess {
  double p = -1.0;  ///< < 0: not asked
  int samples = 200;
  std::string uncertainty;
  std::uint64_t seed = 1;
  int jobs = 0;     ///< 0: the core count
  std::string out;  ///< "" : <sequence name>-mc
};

/// Runs (or, samples already there, reads) the campaign of the sequence under po's scene or
/// world and path; 0 if the 95 % Wilson interval's lower bound is at least rq.p, else 1 with
/// the refusal printed (2 bad files, 4 a worker failed).
int requireSuccess(const RequireSuccess& rq, const std::string& sequence, const PredictOptions& po);

}  // namespace gcmsc::umi
