#include "tools/campaign/campaign.hpp"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::campaign {

std::vector<NamedTask> loadTasks(const std::string& dir, const std::vector<std::string>& files,
                                 std::string* error) {
  std::vector<std::string> paths = files;
  if (paths.empty()) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().extension() == ".toml") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
  }
  std::vector<NamedTask> out;
  if (paths.empty()) {
    *error = "no task files in " + dir;
    return out;
  }
  for (const auto& p : paths) {
    const auto l = taskfile::loadFile(p);
    if (!l.ok()) {
      *error = l.errorText();
      return {};
    }
    out.push_back({p, std::filesystem::path(p).stem().string(), *sim::simTaskOf(l)});
  }
  return out;
}

namespace {

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// One log.csv row: as many fields as the header, numeric and finite except the segment.
std::string checkRow(const std::string& line, const std::vector<std::string>& cols, double& t) {
  std::stringstream ss(line);
  std::string field;
  std::size_t k = 0;
  for (; std::getline(ss, field, ','); ++k) {
    if (k >= cols.size()) return "more fields than the header";
    if (cols[k] == "segment") {
      if (field != "nominal" && field != "ending" && field != "stopped" && field != "idle")
        return "segment '" + field + "'";
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(v))
      return cols[k] + " '" + field + "' is not a finite number";
    if (k == 0) t = v;
  }
  if (k != cols.size()) return "fewer fields than the header";
  return "";
}

std::string checkLog(const std::string& path, std::uint32_t cycles) {
  std::ifstream log(path);
  std::string header;
  if (!log.good() || !std::getline(log, header)) return path + ": missing or empty";
  std::vector<std::string> cols;
  {
    std::stringstream ss(header);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  }
  if (cols.empty() || cols[0] != "t") return path + ": header does not start with t";
  std::uint32_t rows = 0;
  double t_prev = -1.0;
  for (std::string s; std::getline(log, s); ++rows) {
    double t = 0.0;
    const std::string e = checkRow(s, cols, t);
    if (!e.empty()) return path + ": row " + std::to_string(rows + 1) + ": " + e;
    if (!(t > t_prev)) return path + ": row " + std::to_string(rows + 1) + ": time not rising";
    t_prev = t;
  }
  if (rows != cycles)
    return path + ": " + std::to_string(rows) + " rows for " + std::to_string(cycles) + " cycles";
  return "";
}

std::string checkResultJson(const std::string& path, const sim::RunResult& r) {
  const std::string js = readAll(path);
  if (js.size() < 3 || js.front() != '{' || js.compare(js.size() - 2, 2, "}\n") != 0)
    return path + ": not one object ending in a newline";
  int depth = 0;
  bool in_str = false;
  for (std::size_t i = 0; i < js.size(); ++i) {
    const char c = js[i];
    if (in_str) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_str = false;
    } else if (c == '"') {
      in_str = true;
    } else if (c == '{') {
      ++depth;
    } else if (c == '}') {
      if (--depth < 0) return path + ": unbalanced braces";
    }
  }
  if (depth != 0 || in_str) return path + ": unbalanced braces or string";
  if (js.find("\"result\": \"" + r.result + "\"") == std::string::npos)
    return path + ": result is not " + r.result;
  if (js.find("\"cycles\": " + std::to_string(r.cycles) + ",") == std::string::npos)
    return path + ": cycles is not " + std::to_string(r.cycles);
  return "";
}

bool finiteT(const Transform& t) {
  return t.matrix().allFinite();
}

}  // namespace

std::string checkRunFiles(const std::string& dir, const sim::RunResult& r) {
  std::string e = checkLog(dir + "/log.csv", r.cycles);
  if (e.empty()) e = checkResultJson(dir + "/result.json", r);
  return e;
}

std::string nonFinite(const GcmscInputs& in, const GcmscOutputs& out, const GcmscStatus& st) {
  if (!in.q.allFinite()) return "inputs.q";
  if (!in.wrench.allFinite()) return "inputs.wrench";
  if (!in.hand.allFinite()) return "inputs.hand";
  if (!out.q_cmd.allFinite()) return "outputs.q_cmd";
  if (!finiteT(out.trTn) || !finiteT(out.trDel) || !finiteT(out.trDrive))
    return "outputs.trTn/trDel/trDrive";
  if (!out.contact_force.allFinite() || !out.sense_force.allFinite())
    return "outputs.contact_force/sense_force";
  if (!out.hand_torque.allFinite() || !std::isfinite(out.segment_time))
    return "outputs.hand_torque/segment_time";
  if (!std::isfinite(st.time) || !std::isfinite(st.segment_time) ||
      !std::isfinite(st.nearest_ratio))
    return "status.time/segment_time/nearest_ratio";
  if (!finiteT(st.trDel) || !finiteT(st.trTn)) return "status.trDel/trTn";
  if (!st.contact_force.allFinite() || !st.q.allFinite() || !st.q_cmd.allFinite())
    return "status.contact_force/q/q_cmd";
  return "";
}

long residentKb() {
  // What the heap holds free goes back to the system first: freed MuJoCo models leave pages
  // that would otherwise count as resident, more or less of them by the last scene's sizes.
  (void)malloc_trim(0);
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return 0;
}

}  // namespace gcmsc::campaign
