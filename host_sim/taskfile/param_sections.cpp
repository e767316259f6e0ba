// The parameter set's sections of a task file: [system], [fusion], [trajectory], [sensor.*],
// [monitor], converted to SI (units.hpp) into Task::params.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/config.hpp"
#include "core/enum_names.hpp"
#include "host_sim/taskfile/loader.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::taskfile::detail {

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

}  // namespace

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
  if (auto v = s.boolean("field", Need::kOptional)) f.field = *v;  // not one of the paper's six
  s.finish();
}

// trTnDest is the paper's destination of TN in BASE (Sec. III); trTnDestRelative is this
// schema's extension (the motion of NOM from where it starts, destIsRelative). One of them is
// required when the trajectory is on; both is an error.
void Loader::readDestination(Section& s, bool trajectory_on, TrajectoryParams& p) {
  const std::vector<std::string> keys = s.keys();
  auto given = [&](const char* k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); };
  const bool absolute = given("trTnDest");
  const bool relative = given("trTnDestRelative");
  if (absolute && relative) {
    (void)s.transform("trTnDest", Need::kOptional);
    (void)s.transform("trTnDestRelative", Need::kOptional);
    s.error("trTnDestRelative",
            "give trTnDest (the paper's destination of TN in BASE) or trTnDestRelative (extension: "
            "the motion of NOM from its start, in NOM), not both");
    return;
  }
  if (!absolute && !relative) {
    if (trajectory_on) {
      s.error("trTnDest",
              "missing: with fusion.trajectory on give trTnDest (the paper's destination of TN "
              "in BASE) or the extension trTnDestRelative (the motion of NOM from its start)");
    }
    return;
  }
  if (auto r = s.transform(relative ? "trTnDestRelative" : "trTnDest", Need::kRequired)) {
    p.trTnDest = toTransform(*r);
    p.destIsRelative = relative;
  }
}

void Loader::readTrajectory(Section& s, bool trajectory_on) {
  auto& p = task.params.trajectory;
  readTransform(s, "trNom", Need::kRequired, p.trNom);
  readDestination(s, trajectory_on, p);
  (void)readEnum(s, "timeVelSel", Need::kRequired, p.timeVelSel);
  const bool velocity = p.timeVelSel == TimeVelSel::kVelocity;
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
  (void)readEnum(s, "ditherWave", Need::kOptional, p.ditherWave);
  s.finish();
}

void Loader::readTeleop(Section& s) {
  auto& p = task.params.teleop;
  (void)readEnum(s, "teleMode", Need::kRequired, p.teleMode);
  const bool camera = p.teleMode == TeleMode::kCamera;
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
  // Extensions, not paper parameters: absent (or 0) leaves eq. 7 as the paper gives it.
  if (s.numbers("jointSensorZone", Need::kOptional, 6, nonNegative("deg"), v)) {
    for (int i = 0; i < 6; ++i) p.jointSensorZone(i) = degToRad(v[i]);
  }
  if (s.numbers("maxJointSensorVel", Need::kOptional, 6, nonNegative("deg/s"), v)) {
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
  // The paper: "a moving average of data sampled each 200 ms over a window of testTime ms".
  // The window holds the samples of the last testTime ms: floor(testTime / 200) of them (a
  // testTime that is not a multiple of 200 ms is rounded down to whole samples); below 200 ms
  // it would hold none.
  if (auto v = s.number("testTime", select ? Need::kRequired : Need::kOptional, positive("ms"))) {
    constexpr double kSampleMs = config::kMonitorSamplePeriodS * 1000.0;
    if (*v < kSampleMs) {
      char b[160];
      std::snprintf(b, sizeof b,
                    "%g ms gives an empty window: the termination conditions are sampled every "
                    "200 ms, so testTime must be at least 200 ms",
                    *v);
      s.error("testTime", b);
    } else {
      p.testTime = msToS(*v);
    }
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

}  // namespace gcmsc::taskfile::detail
