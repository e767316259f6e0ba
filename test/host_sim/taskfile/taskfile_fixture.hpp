// The task-file tests' fixture: a valid file that turns every source and monitor on, and the
// helpers that edit it and check the loader's errors.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/gcmsc/gcmsc.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/taskfile/units.hpp"

namespace taskfile_test {

using gcmsc::ParamField;
using gcmsc::taskfile::loadFile;
using gcmsc::taskfile::LoadResult;
using gcmsc::taskfile::loadString;
namespace units = gcmsc::taskfile::units;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// A valid file that turns every source and monitor on, so every key is exercised.
inline const std::string kFull = R"([task]
name = "full"
env = "free"
notes = "every key"
gripper = "none"

[system]
cartesianPeriod = 0.010
maxSensorAge = 0.004
trBase = { translation_mm = [0, 0, 0], rpy_deg = [0, 0, 0] }

[fusion]
trajectory = true
force = true
dither = true
teleop = true
jointSensor = true
springs = true

[trajectory]
trNom = { translation_mm = [10, 20, 30], rpy_deg = [0, 0, 90] }
trTnDestRelative = { translation_mm = [0, 0, 50], rpy_deg = [0, 0, 0] }
timeVelSel = "time"
timeVelVal = 2.0
accTime = 0.5

[sensor.force]
massProp = { mass_kg = 4.87, com_mm = [-90.3, -4.5, 336.6] }
trForce = { translation_mm = [0, 0, 400], rpy_deg = [0, 0, 0] }
deadZone = [1, 2, 3, 100, 200, 300]
selVectFc = [1, 1, 1, 1, 1, 1]
forceSetpoints = [0, 0, 15, 0, 0, 6000]
forceGains = [0.02, 0.02, 0.02, 0.00001, 0.00001, 0.00003]
maxForceVel = [30, 30, 30, 5, 5, 5]

[sensor.dither]
trDither = { translation_mm = [0, 0, 0], axis = [0, 0, 1], angle_deg = 0 }
ditherMag = [1, 0, 0, 2, 0, 0]
ditherPeriod = [0.5, 1, 1, 2, 1, 1]
ditherWave = "sine"

[sensor.teleop]
teleMode = "camera"
trTeleop = { translation_mm = [0, 0, 290], rpy_deg = [0, 0, 0] }
trCamera = { translation_mm = [-1000, 0, 800], rpy_deg = [-90, 0, -90] }
selVectTp = [1, 1, 0, 0, 0, 1]
teleGains = [1, 1, 1, 1, 1, 0.5]
maxTelVel = [30, 30, 30, 10, 10, 10]
forceReflection = true
reflectGains = [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
maxReflectTorque = [500, 500, 500, 100, 100, 100]

[sensor.joint]
jointSensorGain = [1, 1, 1, 1, 2, 1]
jointSensorZone = [10, 10, 10, 10, 10, 10]
maxJointSensorVel = [5, 5, 5, 5, 5, 5]
singularities = false

[sensor.springs]
selVectSp = [1, 1, 1, 1, 1, 1]
springGains = [0.007, 0.007, 0.007, 0.015]
maxSpringVel = [10, 10, 10, 5]

[monitor]
posThreshold = 160
orientThreshold = 90
forceThreshold = 100
torqueThreshold = 10000
jSafetyLimit = [1, 1, 1, 1, 2, 1]
select = ["endTransErr", "endAngErr", "endTransVel", "endAngVel", "endForceErr", "endTorqueErr", "endForceVel", "endTorqueVel"]
testTime = 1000
endTransErr = 2
endAngErr = 0.1
endTransVel = 1
endAngVel = 0.1
endForceErr = 2
endTorqueErr = 500
endForceVel = 3
endTorqueVel = 400
endTime = 20

[operator]
segments = [
  { t0_s = 1.0, t1_s = 3.0, joint = 6, delta_deg = 30.0 },
  { t0_s = 2.0, t1_s = 4.0, joint = 1, delta_deg = -10.0 },
]
stop_s = 25
)";

/// Replaces the whole line that starts with `key` (the first one from `after`) by `line`.
inline std::string setLine(std::string text, const std::string& key, const std::string& line,
                           const std::string& after = "") {
  size_t from = after.empty() ? 0 : text.find(after);
  EXPECT_NE(from, std::string::npos) << after;
  size_t p = text.find("\n" + key, from);
  EXPECT_NE(p, std::string::npos) << key;
  size_t e = text.find('\n', p + 1);
  return text.substr(0, p + 1) + line + text.substr(e);
}
inline std::string dropLine(const std::string& text, const std::string& key,
                            const std::string& after = "") {
  std::string t = setLine(text, key, "", after);
  return t;
}
/// 1-based line of the first occurrence of s in text.
inline int lineOf(const std::string& text, const std::string& s) {
  size_t p = text.find(s);
  EXPECT_NE(p, std::string::npos) << s;
  int line = 1;
  for (size_t i = 0; i < p; ++i) line += text[i] == '\n';
  return line;
}

/// A copy, so that `const auto& p = params(loadString(...))` holds the set after the load's
/// result (a temporary) is gone.
inline gcmsc::GcmscParams params(const LoadResult& r) {
  EXPECT_TRUE(r.ok()) << r.errorText();
  return r.ok() ? r.task->params : gcmsc::GcmscParams{};
}

/// Expects exactly one error, on `key` at `line`, whose message contains `what`.
inline void expectOneError(const LoadResult& r, const std::string& key, int line,
                           const std::string& what) {
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
  EXPECT_EQ(r.errors[0].file, "t.toml");
  EXPECT_EQ(r.errors[0].key, key) << r.errorText();
  EXPECT_EQ(r.errors[0].line, line) << r.errorText();
  EXPECT_NE(r.errors[0].message.find(what), std::string::npos) << r.errorText();
}

}  // namespace taskfile_test
