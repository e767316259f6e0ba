#include "core/gcmsc/monitors.hpp"

#include <cmath>

#include "core/geometry/geometry.hpp"

namespace gcmsc {

MonitoredValues monitoredValues(const Transform& trDel, const Vec6& contact_force,
                                bool with_angle) {
  MonitoredValues v;
  v.pos = trDel.translation().norm();
  v.ang = with_angle ? equivalentAxisAngle(trDel.linear()).angle : 0.0;
  v.force = contact_force.head<3>().norm();
  v.torque = contact_force.tail<3>().norm();
  return v;
}

MonitorVerdict thresholdMonitors(const MonitorCommonParams& p, const MonitoredValues& v,
                                 const JointLimitDistance& joint) {
  struct Check {
    bool on;
    double value;
    double threshold;
    GcmscMonitor id;
    GcmscResult result;
  };
  const Check checks[] = {
      {p.posMonitor, v.pos, p.posThreshold, GcmscMonitor::kPosThreshold,
       GcmscResult::kPosThreshold},
      {p.orientMonitor, v.ang, p.orientThreshold, GcmscMonitor::kOrientThreshold,
       GcmscResult::kOrientThreshold},
      {p.forceMonitor, v.force, p.forceThreshold, GcmscMonitor::kForceThreshold,
       GcmscResult::kForceThreshold},
      {p.torqueMonitor, v.torque, p.torqueThreshold, GcmscMonitor::kTorqueThreshold,
       GcmscResult::kTorqueThreshold},
  };
  MonitorVerdict out;
  for (const Check& c : checks) {
    if (!c.on) continue;
    const double ratio = c.value / c.threshold;
    if (ratio > out.nearest_ratio) {
      out.nearest_ratio = ratio;
      out.nearest = c.id;
    }
    if (out.fired == GcmscResult::kRunning && c.value > c.threshold) out.fired = c.result;
  }
  if (p.jSafetyMonitor && joint.joint >= 0) {
    if (joint.ratio > out.nearest_ratio) {
      out.nearest_ratio = joint.ratio;
      out.nearest = GcmscMonitor::kJointSafetyLimit;
    }
    if (out.fired == GcmscResult::kRunning && joint.ratio > 1.0) {
      out.fired = GcmscResult::kJointSafetyLimit;
    }
  }
  return out;
}

double positionDofError(const Vec3& p, const Mat3& r_nom_force, const SelVect& selVectFc,
                        bool force_on) {
  const Vec3 p_force = r_nom_force.transpose() * p;
  double sq = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!force_on || !selVectFc[static_cast<std::size_t>(i)]) sq += p_force(i) * p_force(i);
  }
  return std::sqrt(sq);
}

std::size_t monitorWindowSamples(double testTime) {
  constexpr double kMax = static_cast<double>(config::kMaxMonitorWindowSamples + 1);
  const double n = std::floor(testTime / config::kMonitorSamplePeriodS + 1e-6);
  if (!(n >= 1.0)) return 0;  // also NaN
  return n >= kMax ? config::kMaxMonitorWindowSamples + 1 : static_cast<std::size_t>(n);
}

void TerminationMonitor::reset(int window, std::uint8_t select) {
  GCMSC_ASSERT(window >= 1 && static_cast<std::size_t>(window) <= config::kMaxMonitorWindowSamples);
  window_ = static_cast<std::size_t>(window);
  select_ = select;
  head_ = 0;
  count_ = 0;
  means_ = {};
}

bool TerminationMonitor::full() const {
  constexpr std::uint8_t kVel = select_bit::kEndTransVel | select_bit::kEndAngVel |
                                select_bit::kEndForceVel | select_bit::kEndTorqueVel;
  const std::size_t need = (select_ & kVel) != 0 ? window_ + 1 : window_;
  return count_ >= need;
}

// Paper Sec. V: "Each termination condition is calculated as a moving average of data sampled
// each 200 ms over a window of testTime ms" and "The endTransVel and endAngVel parameters are
// the rate of change of the endTransErr and endAngErr conditions" (likewise endForceVel,
// endTorqueVel). The error condition is A_k = mean of the newest n samples; its rate of change
// is (A_k - A_{k-1}) / 0.2 s = (c_k - c_{k-n}) / (n 0.2 s), compared by magnitude.
std::uint8_t TerminationMonitor::add(const TerminationSample& s, const MonitorCommonParams& p) {
  buf_[head_] = s;
  head_ = (head_ + 1) % kCapacity;
  if (count_ < kCapacity) ++count_;
  auto at = [&](std::size_t back) -> const TerminationSample& {  // back = 0: the newest
    return buf_[(head_ + kCapacity - 1 - back) % kCapacity];
  };
  double e[4] = {0.0, 0.0, 0.0, 0.0};
  const std::size_t ne = count_ < window_ ? count_ : window_;
  for (std::size_t k = 0; k < ne; ++k) {  // bounded by window_ <= 64
    const TerminationSample& c = at(k);
    e[0] += c.trans_err;
    e[1] += c.ang_err;
    e[2] += c.force_err;
    e[3] += c.torque_err;
  }
  const double dn = ne > 0 ? static_cast<double>(ne) : 1.0;
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  if (count_ > window_) {  // A_{k-1} exists: the sample that left the window is still held
    const TerminationSample& c = at(0);
    const TerminationSample& b = at(window_);
    const double dt = static_cast<double>(window_) * config::kMonitorSamplePeriodS;
    v[0] = std::abs(c.trans_err - b.trans_err) / dt;
    v[1] = std::abs(c.ang_err - b.ang_err) / dt;
    v[2] = std::abs(c.force_err - b.force_err) / dt;
    v[3] = std::abs(c.torque_err - b.torque_err) / dt;
  }
  means_ = {e[0] / dn, e[1] / dn, v[0], v[1], e[2] / dn, e[3] / dn, v[2], v[3]};
  if (!full()) return 0;
  const double limits[8] = {p.endTransErr, p.endAngErr,    p.endTransVel, p.endAngVel,
                            p.endForceErr, p.endTorqueErr, p.endForceVel, p.endTorqueVel};
  std::uint8_t met = 0;
  for (int b = 0; b < select_bit::kCount; ++b) {
    const auto bit = static_cast<std::uint8_t>(1u << b);
    if ((select_ & bit) != 0 && means_[static_cast<std::size_t>(b)] < limits[b]) met |= bit;
  }
  return met;
}

}  // namespace gcmsc
