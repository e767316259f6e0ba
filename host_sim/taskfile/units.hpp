// The one place where task-file units (the paper's, Sec. VIII) become SI units (core's).
// Every conversion a task file needs is a named constexpr function here, and the parser
// calls each exactly once, at the boundary; nothing below the parser sees mm or degrees.
//
// Paper units (Sec. VIII): distances mm, forces N, torques N-mm, angles deg,
// forceGains mm/N (translation) and deg/N-mm (orientation), maxForceVel/maxTelVel/
// maxSpringVel mm/s and deg/s, springGains mm/mm and deg/deg; times s.
#pragma once

namespace gcmsc::taskfile::units {

inline constexpr double kPi = 3.14159265358979323846;

/// [mm] -> [m]
constexpr double mmToM(double mm) {
  return mm * 1e-3;
}
/// [deg] -> [rad]
constexpr double degToRad(double deg) {
  return deg * (kPi / 180.0);
}
/// [N] -> [N] (forces are already SI; kept so that every field goes through one call)
constexpr double newtonToNewton(double n) {
  return n;
}
/// [N-mm] -> [N m]
constexpr double nmmToNm(double nmm) {
  return nmm * 1e-3;
}
/// forceGains translation [mm/N] -> [m/N]
constexpr double mmPerNToMPerN(double g) {
  return g * 1e-3;
}
/// forceGains orientation [deg/(N-mm)] -> [rad/(N m)]: deg->rad and 1/(N mm) = 1000/(N m)
constexpr double degPerNmmToRadPerNm(double g) {
  return g * (kPi / 180.0) * 1e3;
}
/// maxForceVel, maxTelVel, maxSpringVel translation, endTransVel [mm/s] -> [m/s]
constexpr double mmPerSToMPerS(double v) {
  return v * 1e-3;
}
/// maxForceVel, maxTelVel, maxSpringVel orientation, endAngVel [deg/s] -> [rad/s]
constexpr double degPerSToRadPerS(double v) {
  return v * (kPi / 180.0);
}
/// springGains translation [mm/mm] -> [m/m] (dimensionless, unchanged)
constexpr double mmPerMmToMPerM(double k) {
  return k;
}
/// springGains orientation [deg/deg] -> [rad/rad] (dimensionless, unchanged)
constexpr double degPerDegToRadPerRad(double k) {
  return k;
}
/// endForceVel [N/s] -> [N/s]
constexpr double newtonPerSToNewtonPerS(double v) {
  return v;
}
/// endTorqueVel [N-mm/s] -> [N m/s]
constexpr double nmmPerSToNmPerS(double v) {
  return v * 1e-3;
}
/// jointSensorGain K_theta of eq. 7 [deg^2 per paper-sample] -> [rad^2 per paper-sample]
constexpr double degSqToRadSq(double k) {
  return k * (kPi / 180.0) * (kPi / 180.0);
}
/// fieldGain K of the virtual force field [mm^2 per paper-sample] -> [m^2 per paper-sample]
constexpr double mmSqToMSq(double k) {
  return k * 1e-6;
}
/// testTime [ms] (the paper's unit for it: "a window of testTime ms") -> [s]
constexpr double msToS(double ms) {
  return ms * 1e-3;
}
/// times [s] -> [s]
constexpr double secondToSecond(double s) {
  return s;
}
/// hand-controller reflection gains, teleGains: dimensionless, unchanged
constexpr double unitless(double k) {
  return k;
}
/// mass [kg] -> [kg]
constexpr double kgToKg(double kg) {
  return kg;
}

}  // namespace gcmsc::taskfile::units
