// Helpers of the PUMA 560 inverse-kinematics tests: residuals, angle differences, random
// postures.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/arm/puma560_ik.hpp"
#include "core/arm/puma560_singularity.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::puma560::ik_test {

using Q = JointVec<6>;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Max abs difference of the top 3x4 entries (rotation and position).
inline double residual(const Transform& a, const Transform& b) {
  return (a.matrix().topRows<3>() - b.matrix().topRows<3>()).cwiseAbs().maxCoeff();
}

/// Max over joints of the angle difference modulo 2 pi.
inline double angleDiff(const Q& a, const Q& b) {
  double m = 0.0;
  for (int i = 0; i < 6; ++i) {
    m = std::max(m, std::abs(wrapToPi(a(i) - b(i))));
  }
  return m;
}

inline Q uniformQ(std::mt19937& g, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Q q;
  for (int i = 0; i < 6; ++i) q(i) = d(g);
  return q;
}

inline Q inLimitsQ(std::mt19937& g, const ArmModel<6>& arm) {
  Q q;
  for (int i = 0; i < 6; ++i) {
    const auto& l = arm.dh[static_cast<std::size_t>(i)];
    q(i) = std::uniform_real_distribution<double>(l.q_min, l.q_max)(g);
  }
  return q;
}

inline double minSingularDistance(const Q& q) {
  const auto s = singularApproaches(q);
  return std::min({s[0].distance, s[1].distance, s[2].distance});
}

}  // namespace gcmsc::puma560::ik_test
