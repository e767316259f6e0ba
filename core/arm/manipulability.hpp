// A singularity measure of a general serial arm from its geometric Jacobian, with its gradient
// with respect to the joint angles, and the joint-space singularity distances the joint sensor
// (paper IV.E, eq. 7) takes from it. Header-only templates; fixed sizes, no heap.
//
// Measure: Yoshikawa's manipulability w = sqrt(det(J J^T)) = prod_k sigma_k (the singular
// values of the 6 x N Jacobian J; zero exactly at a singularity). Two properties make it usable
// as a joint-space distance:
//  - w does not depend on the point J is taken at: J_p = [I -[r]x; 0 I] J_o and that block
//    matrix has determinant 1. The last DH frame's origin is used.
//  - Scaling the rows of J (metres against radians) by a diagonal D scales w by |det D|, a
//    constant: the ratio w / (dw/dq_i) below has the unit of q_i and does not depend on the
//    length unit.
// Gradient (distinct or repeated singular values alike): d sigma_k / d q_i = u_k^T (dJ/dq_i) v_k,
// so dw/dq_i = sum_k (prod_{m != k} sigma_m) u_k^T (dJ/dq_i) v_k, which stays finite at a
// singularity (no division by a singular value). dJ/dq_i of the geometric Jacobian of revolute
// joints (column j = [z_j x (p_e - p_j); z_j], z_j and p_j of DH frame j, joint i turning every
// frame after frame i):
//    i <  j:  d z_j = z_i x z_j,  d(p_e - p_j) = z_i x (p_e - p_j)
//    i >= j:  d z_j = 0,          d(p_e - p_j) = z_i x (p_e - p_i)
// Distance: the joint sensor needs, per joint, the value theta_limit at which the arm would be
// singular with the other joints held. Newton's estimate from the measure,
//    theta_limit_i = q_i - w / (dw/dq_i),   distance_i = |w / (dw/dq_i)|,
// is exact where w is linear in q_i and agrees to first order with the PUMA's closed-form
// distances near its singularities (for the wrist, w ~ |sin q5| gives |tan q5| ~ |q5|; tested).
// A joint that does not change w (the base joint, which turns the whole arm) has no singularity
// along it: distance kNoSingularityDistance.
#pragma once

#include <array>
#include <cmath>

#include "core/arm/arm_model.hpp"
#include "core/arm/jacobian_svd.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/singularity.hpp"

namespace gcmsc {

/// dJ/dq_i of jacobianAtLastFrame (formula at the top).
template <int N>
Jacobian<N> jacobianDerivative(const std::array<Transform, N + 1>& frames, int i) {
  const Vec3 pe = frames[N].translation();
  const auto ui = static_cast<std::size_t>(i);
  const Vec3 zi = frames[ui].linear().col(2);
  const Vec3 vi = zi.cross(pe - frames[ui].translation());  // d p_e / d q_i
  Jacobian<N> dj;
  for (int j = 0; j < N; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    const Vec3 zj = frames[uj].linear().col(2);
    if (i < j) {
      const Vec3 r = pe - frames[uj].translation();
      const Vec3 dz = zi.cross(zj);
      dj.template block<3, 1>(0, j) = dz.cross(r) + zj.cross(zi.cross(r));
      dj.template block<3, 1>(3, j) = dz;
    } else {
      dj.template block<3, 1>(0, j) = zj.cross(vi);
      dj.template block<3, 1>(3, j).setZero();
    }
  }
  return dj;
}

template <int N>
struct Manipulability {
  double w = 0.0;                          ///< sqrt(det(J J^T)) (units: see the top)
  JointVec<N> grad = JointVec<N>::Zero();  ///< dw/dq [w per rad]
  double sigma_min = 0.0;                  ///< smallest singular value of J
};

/// w, its gradient and the smallest singular value at the pose of frames (^0T_0..^0T_N).
template <int N>
Manipulability<N> manipulability(const std::array<Transform, N + 1>& frames) {
  static_assert(N >= 6, "the measure needs a full-rank 6 x N Jacobian to be non-zero");
  const Jacobian<N> j = jacobianAtLastFrame<N>(frames);
  const JacobianSvd<N> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec6 s;
  for (int k = 0; k < 6; ++k) s(k) = svd.sigma(k);
  Manipulability<N> m;
  m.w = s.prod();
  m.sigma_min = s(5);
  Vec6 others;  // prod_{m != k} sigma_m, without a division
  for (int k = 0; k < 6; ++k) {
    double p = 1.0;
    for (int l = 0; l < 6; ++l) p *= (l == k) ? 1.0 : s(l);
    others(k) = p;
  }
  for (int i = 0; i < N; ++i) {
    const Jacobian<N> dj = jacobianDerivative<N>(frames, i);
    double g = 0.0;
    for (int k = 0; k < 6; ++k) {
      g += others(k) * svd.u(k).dot(dj * svd.v(k));
    }
    m.grad(i) = g;
  }
  return m;
}

/// Newton's estimate of the singular value of each joint (top of file), indexed by joint.
/// @param q joint angles [rad]; @param m manipulability(frames at q)
template <int N>
std::array<SingularApproach, N> singularApproachesFromManipulability(const JointArg<N>& q,
                                                                     const Manipulability<N>& m) {
  std::array<SingularApproach, N> out{};
  for (int i = 0; i < N; ++i) {
    const double g = m.grad(i);
    const bool none = !(std::abs(g) * kNoSingularityDistance > m.w);
    const double step = none ? 0.0 : m.w / g;
    out[static_cast<std::size_t>(i)] =
        SingularApproach{i, q(i) - step, none ? kNoSingularityDistance : std::abs(step)};
  }
  return out;
}

}  // namespace gcmsc
