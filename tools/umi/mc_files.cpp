// Campaign and sample files (see mc_files.hpp).
#include "tools/umi/mc_files.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include <toml++/toml.h>

namespace gcmsc::umi {
namespace {

std::string hex(std::uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

bool unhex(const std::string& s, std::uint64_t& v) {
  if (s.size() != 16) return false;
  char* end = nullptr;
  v = std::strtoull(s.c_str(), &end, 16);
  return *end == '\0';
}

/// Writes t to path through a temporary file in the same folder (complete or absent).
bool writeTable(const std::string& path, const toml::table& t) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp);
    if (!f) return false;
    f << t << "\n";
    if (!f) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

/// Parses path into t; false with err if it does not parse.
bool parseFile(const std::string& path, toml::table& t, std::string& err) {
  try {
    t = toml::parse_file(path);
    return true;
  } catch (const toml::parse_error& e) {
    err = path + ": " + std::string(e.description());
    return false;
  }
}

}  // namespace

std::string samplePath(const std::string& dir, int k, const char* ext) {
  char b[32];
  std::snprintf(b, sizeof b, "/samples/%06d", k);
  return dir + b + ext;
}

bool writeCampaignSpec(const std::string& dir, const CampaignSpec& s) {
  toml::table t{{"sequence", s.sequence}, {"uncertainty", s.uncertainty}, {"scene", s.scene_file},
                {"world", s.world_file},  {"direct", s.direct},           {"seed", hex(s.seed)},
                {"samples", s.samples},   {"fingerprint", s.fingerprint}};
  if (writeTable(dir + "/campaign.toml", t)) return true;
  std::fprintf(stderr, "gcmsc-umi: cannot write %s/campaign.toml\n", dir.c_str());
  return false;
}

bool readCampaignSpec(const std::string& dir, CampaignSpec& s, std::string& err) {
  const std::string path = dir + "/campaign.toml";
  toml::table t;
  if (!parseFile(path, t, err)) return false;
  auto str = [&](const char* k) { return t[k].value<std::string>(); };
  const auto seed = str("seed");
  const auto n = t["samples"].value<int>();
  const auto d = t["direct"].value<bool>();
  if (!str("sequence") || !str("uncertainty") || !seed || !n || !d || !str("fingerprint") ||
      !unhex(*seed, s.seed)) {
    err = path +
          ": not a campaign file (sequence, uncertainty, seed, samples, direct, "
          "fingerprint)";
    return false;
  }
  s.sequence = *str("sequence");
  s.uncertainty = *str("uncertainty");
  s.scene_file = str("scene").value_or("");
  s.world_file = str("world").value_or("");
  s.direct = *d;
  s.samples = *n;
  s.fingerprint = *str("fingerprint");
  return true;
}

bool writeSample(const std::string& dir, const SampleRecord& r) {
  toml::array values, steps;
  for (double v : r.values) values.push_back(v);
  for (const StepOutcome& s : r.steps) {
    toml::table st{{"label", s.label},
                   {"ran", s.ran},
                   {"result", s.result},
                   {"accepted", s.accepted},
                   {"time_s", s.time_s},
                   {"env", s.env},
                   {"peak_force_n", s.peak_force_n}};
    if (s.wait_s) st.insert("wait_s", *s.wait_s);  // a sample over the link
    steps.push_back(st);
  }
  toml::table t{
      {"k", r.k},         {"seed", hex(r.seed)}, {"exit", r.exit_code}, {"success", r.success},
      {"cause", r.cause}, {"values", values},    {"step", steps}};
  return writeTable(samplePath(dir, r.k, ".toml"), t);
}

bool readSample(const std::string& path, SampleRecord& r, std::string& err) {
  toml::table t;
  if (!parseFile(path, t, err)) return false;
  const auto k = t["k"].value<int>();
  const auto seed = t["seed"].value<std::string>();
  const auto ex = t["exit"].value<int>();
  const auto ok = t["success"].value<bool>();
  const auto* values = t["values"].as_array();
  const auto* steps = t["step"].as_array();
  if (!k || !seed || !unhex(*seed, r.seed) || !ex || !ok || !values || !steps) {
    err = path + ": not a complete sample record";
    return false;
  }
  r.k = *k;
  r.exit_code = *ex;
  r.success = *ok;
  r.cause = t["cause"].value_or(std::string());
  r.values.clear();
  for (const auto& v : *values) r.values.push_back(v.value_or(0.0));
  r.steps.clear();
  for (const auto& n : *steps) {
    const auto* s = n.as_table();
    if (!s) continue;
    StepOutcome o;
    o.label = (*s)["label"].value_or(std::string());
    o.ran = (*s)["ran"].value_or(false);
    o.result = (*s)["result"].value_or(std::string());
    o.accepted = (*s)["accepted"].value_or(false);
    o.time_s = (*s)["time_s"].value_or(0.0);
    o.env = (*s)["env"].value_or(0.0);
    o.peak_force_n = (*s)["peak_force_n"].value_or(0.0);
    o.wait_s = (*s)["wait_s"].value<double>();
    r.steps.push_back(o);
  }
  return true;
}

}  // namespace gcmsc::umi
