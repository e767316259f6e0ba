#include "host_sim/taskfile/taskfile.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "host_sim/taskfile/toml_reader.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::taskfile {

const std::vector<std::string> kEnvironments = {"grapple_lug", "oru",  "bolt", "card",
                                                "dome",        "door", "free"};

std::string LoadResult::errorText() const {
  std::string s;
  for (const auto& e : errors) s += e.toString() + "\n";
  return s;
}

Vec6 OperatorScript::offsetAt(double t) const {
  Vec6 off = Vec6::Zero();
  for (const auto& s : segments) {
    if (t <= s.t0) continue;
    double f = t >= s.t1 ? 1.0 : (t - s.t0) / (s.t1 - s.t0);
    off(s.joint) += f * s.delta;
  }
  return off;
}

namespace {

using namespace units;

const std::vector<std::string> kSelectNames = {"endTransErr", "endAngErr",   "endTransVel",
                                               "endAngVel",   "endForceErr", "endTorqueErr",
                                               "endForceVel", "endTorqueVel"};

Transform toTransform(const RawTransform& r) {
  Transform t = Transform::Identity();
  if (r.has_rpy) {
    t.linear() = (Eigen::AngleAxisd(degToRad(r.rpy_deg[2]), Vec3::UnitZ()) *
                  Eigen::AngleAxisd(degToRad(r.rpy_deg[1]), Vec3::UnitY()) *
                  Eigen::AngleAxisd(degToRad(r.rpy_deg[0]), Vec3::UnitX()))
                     .toRotationMatrix();
  } else {
    t.linear() = Eigen::AngleAxisd(degToRad(r.angle_deg), Vec3(r.axis[0], r.axis[1], r.axis[2]))
                     .toRotationMatrix();
  }
  t.translation() =
      Vec3(mmToM(r.translation_mm[0]), mmToM(r.translation_mm[1]), mmToM(r.translation_mm[2]));
  return t;
}

/// Reads an optional transform key into out (unchanged when absent); returns true if present.
bool readTransform(Section& s, std::string_view key, Need need, Transform& out) {
  if (auto r = s.transform(key, need)) {
    out = toTransform(*r);
    return true;
  }
  return false;
}

/// Three translational then three rotational elements, each range-checked in file units.
std::vector<Range> split6(const Range& t, const Range& r) {
  return {t, t, t, r, r, r};
}

/// A 6-vector: elements 0-2 through ft, 3-5 through fr.
template <typename Ft, typename Fr>
bool read6(Section& s, std::string_view key, Need need, const Range& rt, const Range& rr, Ft ft,
           Fr fr, Vec6& out) {
  double v[6];
  if (!s.numbers(key, need, 6, rt, v, split6(rt, rr))) return false;
  for (int i = 0; i < 3; ++i) out(i) = ft(v[i]);
  for (int i = 3; i < 6; ++i) out(i) = fr(v[i]);
  return true;
}

bool readSel(Section& s, std::string_view key, Need need, SelVect& out) {
  bool b[6];
  if (!s.selection(key, need, 6, b)) return false;
  for (int i = 0; i < 6; ++i) out[static_cast<size_t>(i)] = b[i];
  return true;
}

struct Loader {
  std::string file;
  Errors errors;
  SourceMap map;
  Task task;

  void run(const toml::table& root);
  void readTask(Section& s);
  void readSystem(Section& s);
  void readTrajectory(Section& s, bool trajectory_on);
  void readFusion(Section& s);
  void readForce(Section& s);
  void readDither(Section& s);
  void readTeleop(Section& s);
  void readJoint(Section& s);
  void readSprings(Section& s);
  void readMonitor(Section& s);
  void readOperator(Section& s);
  void readScene(Section& s);
};

void Loader::readScene(Section& s) {
  for (const std::string& k : s.keys()) {
    if (auto v = s.number(k, Need::kRequired, anyFinite("scene unit"))) {
      const auto w = s.where(k);
      task.scene[k] = SceneValue{*v, w.first, w.second};
    }
  }
  s.finish();
}

void Loader::readTask(Section& s) {
  if (auto v = s.string("name", Need::kRequired)) {
    if (v->empty()) s.error("name", "must not be empty");
    task.name = *v;
  }
  if (auto v = s.string("env", Need::kRequired, kEnvironments)) task.env = *v;
  if (auto v = s.string("notes", Need::kOptional)) task.notes = *v;
  if (auto v = s.string("gripper", Need::kOptional, {"none", "close", "open"})) task.gripper = *v;
  s.finish();
}

void Loader::readSystem(Section& s) {
  auto& p = task.params.system;
  readTransform(s, "trBase", Need::kOptional, p.trBase);
  if (auto v = s.number("cartesianPeriod", Need::kOptional, between(0.001, 0.1, "s"))) {
    p.cartesianPeriod = secondToSecond(*v);
  }
  readTransform(s, "trTool", Need::kOptional, p.trTool);
  readTransform(s, "trSensor", Need::kOptional, p.trSensor);
  if (auto v = s.number("maxSensorAge", Need::kOptional, positive("s"))) {
    p.maxSensorAge = secondToSecond(*v);
  }
  s.finish();
}

void Loader::readFusion(Section& s) {
  auto& f = task.params.fusion;
  if (auto v = s.boolean("trajectory", Need::kRequired)) f.trajectory = *v;
  if (auto v = s.boolean("force", Need::kRequired)) f.force = *v;
  if (auto v = s.boolean("dither", Need::kRequired)) f.dither = *v;
  if (auto v = s.boolean("teleop", Need::kRequired)) f.teleop = *v;
  if (auto v = s.boolean("jointSensor", Need::kRequired)) f.jointSensor = *v;
  if (auto v = s.boolean("springs", Need::kRequired)) f.springs = *v;
  s.finish();
}

void Loader::readTrajectory(Section& s, bool trajectory_on) {
  auto& p = task.params.trajectory;
  readTransform(s, "trNom", Need::kRequired, p.trNom);
  if (auto r = s.transform("trTnDest", trajectory_on ? Need::kRequired : Need::kOptional,
                           /*allow_relative=*/true)) {
    p.trTnDest = toTransform(*r);
    p.destIsRelative = r->relative;
  }
  bool velocity = false;
  if (auto v = s.string("timeVelSel", Need::kRequired, {"time", "velocity"})) {
    velocity = *v == "velocity";
    p.timeVelSel = velocity ? TimeVelSel::kVelocity : TimeVelSel::kTime;
  }
  if (auto v = s.number("timeVelVal", Need::kRequired, positive(velocity ? "mm/s" : "s"))) {
    p.timeVelVal = velocity ? mmPerSToMPerS(*v) : secondToSecond(*v);
  }
  if (auto v = s.number("timeVelAngVal", velocity ? Need::kRequired : Need::kOptional,
                        positive("deg/s"))) {
    p.timeVelAngVal = degPerSToRadPerS(*v);
  }
  if (auto v = s.number("accTime", Need::kOptional, nonNegative("s"))) {
    p.accTime = secondToSecond(*v);
  }
  s.finish();
}

void Loader::readForce(Section& s) {
  auto& p = task.params.force;
  bool have_force = readTransform(s, "trForce", Need::kRequired, p.trForce);
  // The paper: "The FORCE and SENSE frames will usually coincide": trSense defaults to trForce.
  if (!readTransform(s, "trSense", Need::kOptional, p.trSense) && have_force) {
    p.trSense = p.trForce;
  }
  Section m = s.table("massProp", Need::kOptional);
  if (m.present()) {
    if (auto v = m.number("mass_kg", Need::kRequired, nonNegative("kg"))) {
      p.massProp.mass = kgToKg(*v);
    }
    double c[3];
    if (m.numbers("com_mm", Need::kRequired, 3, anyFinite("mm"), c)) {
      p.massProp.com = Vec3(mmToM(c[0]), mmToM(c[1]), mmToM(c[2]));
    }
    m.finish();
  }
  read6(s, "deadZone", Need::kOptional, nonNegative("N"), nonNegative("N-mm"), newtonToNewton,
        nmmToNm, p.deadZone);
  readSel(s, "selVectFc", Need::kRequired, p.selVectFc);
  read6(s, "forceSetpoints", Need::kRequired, anyFinite("N"), anyFinite("N-mm"), newtonToNewton,
        nmmToNm, p.forceSetpoints);
  read6(s, "forceGains", Need::kRequired, nonNegative("mm/N"), nonNegative("deg/N-mm"),
        mmPerNToMPerN, degPerNmmToRadPerNm, p.forceGains);
  read6(s, "maxForceVel", Need::kRequired, nonNegative("mm/s"), nonNegative("deg/s"), mmPerSToMPerS,
        degPerSToRadPerS, p.maxForceVel);
  s.finish();
}

void Loader::readDither(Section& s) {
  auto& p = task.params.dither;
  readTransform(s, "trDither", Need::kRequired, p.trDither);
  read6(s, "ditherMag", Need::kRequired, nonNegative("mm"), nonNegative("deg"), mmToM, degToRad,
        p.ditherMag);
  read6(s, "ditherPeriod", Need::kRequired, positive("s"), positive("s"), secondToSecond,
        secondToSecond, p.ditherPeriod);
  if (auto v = s.string("ditherWave", Need::kOptional, {"triangle", "sine", "square"})) {
    p.ditherWave = *v == "sine"     ? DitherWave::kSine
                   : *v == "square" ? DitherWave::kSquare
                                    : DitherWave::kTriangle;
  }
  s.finish();
}

void Loader::readTeleop(Section& s) {
  auto& p = task.params.teleop;
  bool camera = false;
  if (auto v = s.string("teleMode", Need::kRequired, {"tool", "world", "camera"})) {
    camera = *v == "camera";
    p.teleMode = *v == "tool" ? TeleMode::kTool : camera ? TeleMode::kCamera : TeleMode::kWorld;
  }
  readTransform(s, "trTeleop", Need::kRequired, p.trTeleop);
  readTransform(s, "trCamera", camera ? Need::kRequired : Need::kOptional, p.trCamera);
  readSel(s, "selVectTp", Need::kRequired, p.selVectTp);
  read6(s, "teleGains", Need::kRequired, nonNegative(""), nonNegative(""), unitless, unitless,
        p.teleGains);
  read6(s, "maxTelVel", Need::kRequired, nonNegative("mm/s"), nonNegative("deg/s"), mmPerSToMPerS,
        degPerSToRadPerS, p.maxTelVel);
  if (auto v = s.boolean("forceReflection", Need::kOptional)) p.forceReflection = *v;
  Need refl = p.forceReflection ? Need::kRequired : Need::kOptional;
  read6(s, "reflectGains", refl, nonNegative(""), nonNegative(""), unitless, unitless,
        p.reflectGains);
  double t[6];
  if (s.numbers("maxReflectTorque", refl, 6, nonNegative("N-mm"), t)) {
    for (int i = 0; i < 6; ++i) p.maxReflectTorque(i) = nmmToNm(t[i]);
  }
  s.finish();
}

void Loader::readJoint(Section& s) {
  auto& p = task.params.jointSensor;
  double v[6];
  if (s.numbers("jointSensorGain", Need::kRequired, 6, nonNegative("deg^2"), v)) {
    for (int i = 0; i < 6; ++i) p.jointSensorGain(i) = degSqToRadSq(v[i]);
  }
  if (s.numbers("jointSensorZone", Need::kRequired, 6, nonNegative("deg"), v)) {
    for (int i = 0; i < 6; ++i) p.jointSensorZone(i) = degToRad(v[i]);
  }
  if (s.numbers("maxJointSensorVel", Need::kRequired, 6, nonNegative("deg/s"), v)) {
    for (int i = 0; i < 6; ++i) p.maxJointSensorVel(i) = degPerSToRadPerS(v[i]);
  }
  if (auto b = s.boolean("singularities", Need::kOptional)) p.singularities = *b;
  s.finish();
}

void Loader::readSprings(Section& s) {
  auto& p = task.params.springs;
  readSel(s, "selVectSp", Need::kRequired, p.selVectSp);
  double v[4];
  Range k{0.0, 1.0, false, "per sample"};
  // A gain of 1 would remove all of trDel in one sample; core requires k < 1.
  if (s.numbers("springGains", Need::kRequired, 4, k, v)) {
    for (int i = 0; i < 3; ++i) p.springGains(i) = mmPerMmToMPerM(v[i]);
    p.springGains(3) = degPerDegToRadPerRad(v[3]);
    for (int i = 0; i < 4; ++i) {
      if (v[i] >= 1.0) {
        s.error("springGains[" + std::to_string(i) + "]", "must be < 1 (fraction per sample)");
      }
    }
  }
  if (s.numbers(
          "maxSpringVel", Need::kRequired, 4, nonNegative(""), v,
          {nonNegative("mm/s"), nonNegative("mm/s"), nonNegative("mm/s"), nonNegative("deg/s")})) {
    for (int i = 0; i < 3; ++i) p.maxSpringVel(i) = mmPerSToMPerS(v[i]);
    p.maxSpringVel(3) = degPerSToRadPerS(v[3]);
  }
  s.finish();
}

void Loader::readMonitor(Section& s) {
  auto& p = task.params.monitor;
  // A threshold monitor is on exactly when its threshold is given.
  if (auto v = s.number("posThreshold", Need::kOptional, positive("mm"))) {
    p.posMonitor = true;
    p.posThreshold = mmToM(*v);
  }
  if (auto v = s.number("orientThreshold", Need::kOptional, Range{0.0, 180.0, true, "deg"})) {
    p.orientMonitor = true;
    p.orientThreshold = degToRad(*v);
  }
  if (auto v = s.number("forceThreshold", Need::kOptional, positive("N"))) {
    p.forceMonitor = true;
    p.forceThreshold = newtonToNewton(*v);
  }
  if (auto v = s.number("torqueThreshold", Need::kOptional, positive("N-mm"))) {
    p.torqueMonitor = true;
    p.torqueThreshold = nmmToNm(*v);
  }
  double j[6];
  if (s.numbers("jSafetyLimit", Need::kOptional, 6, nonNegative("deg"), j)) {
    p.jSafetyMonitor = true;
    for (int i = 0; i < 6; ++i) p.jSafetyLimit(i) = degToRad(j[i]);
  }
  std::uint8_t select = 0;
  if (auto names = s.names("select", Need::kRequired, kSelectNames)) {
    for (const auto& n : *names) {
      for (size_t b = 0; b < kSelectNames.size(); ++b) {
        if (kSelectNames[b] == n) select = static_cast<std::uint8_t>(select | (1u << b));
      }
    }
  }
  p.select = select;
  if (auto v = s.number("endTime", Need::kRequired, nonNegative("s"))) {
    p.endTime = secondToSecond(*v);
  }
  auto need = [&](std::uint8_t bit) { return (select & bit) ? Need::kRequired : Need::kOptional; };
  if (auto v = s.number("testTime", select ? Need::kRequired : Need::kOptional, positive("s"))) {
    p.testTime = secondToSecond(*v);
  }
  namespace sb = select_bit;
  if (auto v = s.number("endTransErr", need(sb::kEndTransErr), positive("mm"))) {
    p.endTransErr = mmToM(*v);
  }
  if (auto v = s.number("endAngErr", need(sb::kEndAngErr), positive("deg"))) {
    p.endAngErr = degToRad(*v);
  }
  if (auto v = s.number("endTransVel", need(sb::kEndTransVel), positive("mm/s"))) {
    p.endTransVel = mmPerSToMPerS(*v);
  }
  if (auto v = s.number("endAngVel", need(sb::kEndAngVel), positive("deg/s"))) {
    p.endAngVel = degPerSToRadPerS(*v);
  }
  if (auto v = s.number("endForceErr", need(sb::kEndForceErr), positive("N"))) {
    p.endForceErr = newtonToNewton(*v);
  }
  if (auto v = s.number("endTorqueErr", need(sb::kEndTorqueErr), positive("N-mm"))) {
    p.endTorqueErr = nmmToNm(*v);
  }
  if (auto v = s.number("endForceVel", need(sb::kEndForceVel), positive("N/s"))) {
    p.endForceVel = newtonPerSToNewtonPerS(*v);
  }
  if (auto v = s.number("endTorqueVel", need(sb::kEndTorqueVel), positive("N-mm/s"))) {
    p.endTorqueVel = nmmPerSToNmPerS(*v);
  }
  s.finish();
}

void Loader::readOperator(Section& s) {
  auto& o = task.operator_script;
  for (auto& seg : s.tables("segments", Need::kOptional)) {
    OperatorSegment out;
    auto t0 = seg.number("t0_s", Need::kRequired, nonNegative("s"));
    auto t1 = seg.number("t1_s", Need::kRequired, nonNegative("s"));
    auto j = seg.integer("joint", Need::kRequired, 1, 6);
    auto d = seg.number("delta_deg", Need::kRequired, between(-360, 360, "deg"));
    seg.finish();
    if (!t0 || !t1 || !j || !d) continue;
    if (*t1 <= *t0) {
      seg.error("t1_s", "must be later than t0_s");
      continue;
    }
    out.t0 = secondToSecond(*t0);
    out.t1 = secondToSecond(*t1);
    out.joint = static_cast<int>(*j - 1);
    out.delta = degToRad(*d);
    o.segments.push_back(out);
  }
  if (auto v = s.number("stop_s", Need::kOptional, nonNegative("s"))) {
    o.stop_time = secondToSecond(*v);
  }
  s.finish();
}

void Loader::run(const toml::table& root) {
  Section top(&root, "", file, errors, map, {1, 1});
  Section t = top.table("task", Need::kRequired);
  if (t.present()) readTask(t);
  Section sys = top.table("system", Need::kOptional);
  if (sys.present()) readSystem(sys);
  Section fus = top.table("fusion", Need::kRequired);
  if (fus.present()) readFusion(fus);
  const auto& f = task.params.fusion;
  Section traj = top.table("trajectory", Need::kRequired);
  if (traj.present()) readTrajectory(traj, f.trajectory);

  Section sensor = top.table("sensor", Need::kOptional);
  struct Src {
    const char* name;
    bool on;
    const char* fusion_key;
    void (Loader::*read)(Section&);
  };
  const Src srcs[] = {{"force", f.force, "force", &Loader::readForce},
                      {"dither", f.dither, "dither", &Loader::readDither},
                      {"teleop", f.teleop, "teleop", &Loader::readTeleop},
                      {"joint", f.jointSensor, "jointSensor", &Loader::readJoint},
                      {"springs", f.springs, "springs", &Loader::readSprings}};
  for (const auto& src : srcs) {
    Section sec = sensor.table(src.name, Need::kOptional);
    if (sec.present()) {
      (this->*src.read)(sec);
    } else if (src.on && fus.present()) {
      fus.error(src.fusion_key,
                std::string("source is on but section [sensor.") + src.name + "] is missing");
    }
  }
  sensor.finish();
  Section mon = top.table("monitor", Need::kRequired);
  if (mon.present()) readMonitor(mon);
  Section op = top.table("operator", Need::kOptional);
  if (op.present()) readOperator(op);
  Section scene = top.table("scene", Need::kOptional);
  if (scene.present()) readScene(scene);
  top.finish();
}

LoadResult finishLoad(Loader& l) {
  LoadResult r;
  if (l.errors.empty()) {
    ValidationError v = validate(l.task.params);
    if (!v.ok()) {
      std::string key = keyFor(v.field);
      std::string shown = key;
      if (v.index >= 0) shown += "[" + std::to_string(v.index) + "]";
      auto p = l.map.find(shown);
      l.errors.push_back({l.file, p.first, p.second, shown,
                          std::string("rejected by validate(): ") + toString(v.reason) + " (" +
                              toString(v.field) + ")"});
    }
  }
  if (l.errors.empty()) {
    l.task.file = l.file;
    r.task = std::move(l.task);
  }
  r.errors = std::move(l.errors);
  return r;
}

}  // namespace

LoadResult loadString(std::string_view text, const std::string& file) {
  Loader l;
  l.file = file;
  l.map.file = file;
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    LoadResult r;
    const auto& b = e.source().begin;
    r.errors.push_back({file, static_cast<int>(b.line), static_cast<int>(b.column), "",
                        std::string("TOML syntax error: ") + std::string(e.description())});
    return r;
  }
  l.run(root);
  return finishLoad(l);
}

LoadResult loadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult r;
    r.errors.push_back({path, 0, 0, "", "cannot open file"});
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadString(ss.str(), path);
}

std::string keyFor(ParamField f) {
  // The third column of core's ParamField list (core/gcmsc/params.hpp).
#define GCMSC_TASKFILE_KEY(id, name, key) key,
  static constexpr const char* kKeys[] = {GCMSC_PARAM_FIELDS(GCMSC_TASKFILE_KEY)};
#undef GCMSC_TASKFILE_KEY
  static_assert(std::size(kKeys) == enumCount<ParamField>(), "one key per ParamField");
  const auto i = static_cast<std::size_t>(f);
  return i < std::size(kKeys) ? kKeys[i] : "";
}

}  // namespace gcmsc::taskfile
