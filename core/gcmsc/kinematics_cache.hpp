// Forward kinematics and the geometric Jacobian with the DH twist sines/cosines computed once
// (core/arm/kinematics.hpp recomputes them every call; on the Cartesian path that is a third of
// the trigonometry). Results are identical to forwardKinematicsAll()/jacobian() (tested).
#pragma once

#include <array>
#include <cmath>

#include "core/arm/arm_model.hpp"

namespace gcmsc {

template <int N>
struct DhCacheT {
  static constexpr auto kN = static_cast<std::size_t>(N);
  std::array<double, kN> a{}, d{}, ca{}, sa{}, offset{};
  DhCacheT() = default;
  explicit DhCacheT(const ArmModel<N>& arm) {
    for (std::size_t i = 0; i < kN; ++i) {
      a[i] = arm.dh[i].a;
      d[i] = arm.dh[i].d;
      ca[i] = std::cos(arm.dh[i].alpha);
      sa[i] = std::sin(arm.dh[i].alpha);
      offset[i] = arm.dh[i].offset;
    }
  }
  /// frames[i] = ^0T_i, i = 0..N. Column recurrence of T_i = T_{i-1} A_i with
  /// A_i = Rz(th) Tz(d) Tx(a) Rx(alpha): n' = ct n + st o, o' = ca (ct o - st n) + sa a,
  /// a' = ca a - sa (ct o - st n), p' = p + d a + a_len n' (about 40 flops instead of a 4x4
  /// product).
  void forwardAll(const JointVec<N>& q, std::array<Transform, kN + 1>& frames) const {
    frames[0] = Transform::Identity();
    for (std::size_t i = 0; i < kN; ++i) {
      const double th = q(static_cast<Eigen::Index>(i)) + offset[i];
      const double ct = std::cos(th), st = std::sin(th);
      const Transform& f = frames[i];
      const Vec3 n = f.linear().col(0), o = f.linear().col(1), az = f.linear().col(2);
      const Vec3 n1 = ct * n + st * o;
      const Vec3 m = ct * o - st * n;
      Transform& g = frames[i + 1];
      g.linear().col(0) = n1;
      g.linear().col(1) = ca[i] * m + sa[i] * az;
      g.linear().col(2) = ca[i] * az - sa[i] * m;
      g.translation() = f.translation() + d[i] * az + a[i] * n1;
      g.makeAffine();
    }
  }
};

using DhCache = DhCacheT<6>;

/// Geometric Jacobian in base axes at the point tool_point (given in the last frame).
template <std::size_t M>
void jacobianFromFrames(const std::array<Transform, M>& f, const Vec3& tool_point,
                        Jacobian<static_cast<int>(M) - 1>& j) {
  const Vec3 pe = f[M - 1] * tool_point;
  for (std::size_t k = 0; k + 1 < M; ++k) {
    const Vec3 z = f[k].linear().col(2);
    const Vec3 o = f[k].translation();
    const auto i = static_cast<Eigen::Index>(k);
    j.template block<3, 1>(0, i) = z.cross(pe - o);
    j.template block<3, 1>(3, i) = z;
  }
}

}  // namespace gcmsc
