#include "host_sim/view/states_csv.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace gcmsc::view {

namespace {

constexpr int kFixedColumns = 12 + 7 * kFrameCount + 6;  // before q0

std::string header(int nq) {
  std::string h =
      "task,env_unit,sim_t,t,segment,result,monitor,ratio,trdel_mm,trdel_deg,env,"
      "frames_valid";
  for (int f = 0; f < kFrameCount; ++f) {
    const std::string n = frameName(static_cast<FrameId>(f));
    for (const char* c : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) h += "," + n + "_" + c;
  }
  h += ",fx,fy,fz,tx,ty,tz";
  for (int i = 0; i < nq; ++i) h += ",q" + std::to_string(i);
  return h;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno == 0;
}

}  // namespace

bool StatesWriter::open(const std::string& dir, const std::string& mjcf, double fps,
                        std::string* error) {
  const std::string xml = dir + "/scene.xml";
  std::FILE* x = std::fopen(xml.c_str(), "w");
  if (!x || std::fwrite(mjcf.data(), 1, mjcf.size(), x) != mjcf.size() || std::fclose(x) != 0) {
    if (error) *error = "cannot write " + xml + ": " + std::strerror(errno);
    return false;
  }
  const std::string path = dir + "/states.csv";
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  period_ = 1.0 / fps;
  return true;
}

StatesWriter::~StatesWriter() {
  close();
}

void StatesWriter::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

void StatesWriter::sample(const SceneState& s, bool last) {
  if (!f_ || (!last && !due(s.sim_t))) return;
  next_ = next_ < 0.0 ? s.sim_t + period_ : next_ + period_;
  if (nq_ < 0) {
    nq_ = static_cast<int>(s.qpos.size());
    std::fprintf(f_, "%s\n", header(nq_).c_str());
  }
  const Overlays& o = s.ov;
  std::fprintf(f_, "%s,%s,%.6f,%.6f,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%d", o.task.c_str(),
               o.env_unit.c_str(), s.sim_t, o.t, o.segment.c_str(), o.result.c_str(),
               o.monitor.c_str(), o.ratio, o.trdel_mm, o.trdel_deg, o.env, o.frames_valid ? 1 : 0);
  for (const auto& T : o.frame) {
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d p = T.translation();
    std::fprintf(f_, ",%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g", p.x(), p.y(), p.z(), q.w(), q.x(),
                 q.y(), q.z());
  }
  std::fprintf(f_, ",%.5g,%.5g,%.5g,%.5g,%.5g,%.5g", o.force_world.x(), o.force_world.y(),
               o.force_world.z(), o.torque_world.x(), o.torque_world.y(), o.torque_world.z());
  for (int i = 0; i < nq_ && i < static_cast<int>(s.qpos.size()); ++i)
    std::fprintf(f_, ",%.9g", s.qpos[static_cast<std::size_t>(i)]);
  std::fprintf(f_, "\n");
}

bool readStates(const std::string& path, std::vector<SceneState>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error) *error = path + ": cannot open";
    return false;
  }
  std::string line;
  int lineno = 1;
  auto fail = [&](const std::string& why) {
    if (error) *error = path + ":" + std::to_string(lineno) + ": " + why;
    return false;
  };
  if (!std::getline(in, line)) return fail("empty file (no header)");
  const std::vector<std::string> head = split(line);
  const int nq = static_cast<int>(head.size()) - kFixedColumns;
  if (nq < 1 || header(nq) != line) return fail("not a states.csv header");
  out->clear();
  while (std::getline(in, line)) {
    ++lineno;
    const std::vector<std::string> c = split(line);
    if (static_cast<int>(c.size()) != kFixedColumns + nq)
      return fail(std::to_string(c.size()) + " columns, the header has " +
                  std::to_string(kFixedColumns + nq));
    std::vector<double> v(c.size(), 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const bool text = i < 2 || (i >= 4 && i <= 6);
      if (!text && !number(c[i], &v[i])) return fail("column " + head[i] + ": not a number");
    }
    SceneState s;
    Overlays& o = s.ov;
    o.task = c[0];
    o.env_unit = c[1];
    s.sim_t = v[2];
    o.t = v[3];
    o.segment = c[4];
    o.result = c[5];
    o.monitor = c[6];
    o.ratio = v[7];
    o.trdel_mm = v[8];
    o.trdel_deg = v[9];
    o.env = v[10];
    o.frames_valid = v[11] != 0.0;
    std::size_t k = 12;
    for (auto& T : o.frame) {
      const Eigen::Vector3d p(v[k], v[k + 1], v[k + 2]);
      Eigen::Quaterniond q(v[k + 3], v[k + 4], v[k + 5], v[k + 6]);
      if (q.norm() < 1e-9) return fail("a frame's quaternion is zero");
      T = Eigen::Isometry3d::Identity();
      T.linear() = q.normalized().toRotationMatrix();
      T.translation() = p;
      k += 7;
    }
    o.force_world = Eigen::Vector3d(v[k], v[k + 1], v[k + 2]);
    o.torque_world = Eigen::Vector3d(v[k + 3], v[k + 4], v[k + 5]);
    k += 6;
    s.qpos.assign(v.begin() + static_cast<long>(k), v.end());
    out->push_back(std::move(s));
  }
  return true;
}

}  // namespace gcmsc::view
