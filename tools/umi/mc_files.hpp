// The files of a Monte-Carlo campaign directory (montecarlo.hpp): campaign.toml and one
// samples/NNNNNN.toml per sample, written with toml++ and read back by it.
#pragma once

#include <string>

#include "tools/umi/montecarlo.hpp"

namespace gcmsc::umi {

/// dir/samples/NNNNNN<ext> (six digits, zero-padded).
std::string samplePath(const std::string& dir, int k, const char* ext);

bool writeCampaignSpec(const std::string& dir, const CampaignSpec& s);
/// False with err if dir/campaign.toml is absent or not a campaign file.
bool readCampaignSpec(const std::string& dir, CampaignSpec& s, std::string& err);

/// Writes the record to a temporary file, then renames it to its place.
bool writeSample(const std::string& dir, const SampleRecord& r);
/// False with err if the file is not a complete sample record.
bool readSample(const std::string& path, SampleRecord& r, std::string& err);

}  // namespace gcmsc::umi
