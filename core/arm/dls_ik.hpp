// Differential inverse kinematics of a general serial arm by damped least squares (for an arm
// without a closed-form solution; the PUMA 560 keeps its own, puma560_ik.hpp). Header-only
// templates; fixed sizes, no heap, a visible iteration bound.
//
// Each iteration, at the current q (starting from the seed, clamped into the joint limits):
//   e   = (p_target - p, rotationVector(R_target R^T))   pose error of the last DH frame, BASE
//   J   = U S V^T                                         geometric Jacobian there, its SVD
//   dq  = sum_k sigma_k / (sigma_k^2 + lambda^2) v_k u_k^T e
//       = J^T (J J^T + lambda^2 I)^-1 e                   (the damped least-squares step)
//   dq scaled down so that max_i |dq_i| <= maxStep; q = clamp(q + dq, q_min, q_max).
// Damping law (Nakamura and Hanafusa, ASME J. Dyn. Sys. 108(3), 1986; in the form of Chiaverini,
// Siciliano and Egeland, IEEE TCST 2(2), 1994): with sigma_min the smallest singular value,
//   lambda^2 = 0                                        if sigma_min >= epsilon,
//   lambda^2 = lambdaMax^2 (1 - (sigma_min / epsilon)^2) otherwise,
// so away from singularities the step is the exact (minimum-norm, for N > 6) Gauss-Newton step
// and converges quadratically, and at a singularity it stays bounded by sigma / lambda^2.
// sigma is in the Jacobian's mixed units (rows in m and rad); epsilon and lambdaMax are too.
// The pose error converges when |e_p| <= posTol and |e_r| <= rotTol. A target the clamped
// joints cannot reach ends with kJointLimit (a joint sits on its limit in the last iteration),
// otherwise kIterationLimit; q_out holds the last iterate either way (finite, within limits).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "core/arm/jacobian_svd.hpp"
#include "core/arm/kinematics.hpp"
#include "core/enum_names.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {

#define GCMSC_DLS_STATUSES(X)           \
  X(kConverged, "converged")            \
  X(kIterationLimit, "iteration limit") \
  X(kJointLimit, "joint limit")         \
  X(kInvalidInput, "invalid input")
enum class DlsStatus : std::uint8_t { GCMSC_DLS_STATUSES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(DlsStatus, GCMSC_DLS_STATUSES)

struct DlsParams {
  int maxIterations = 20;  ///< bound of the loop, >= 1
  double posTol = 1e-10;   ///< convergence: position error [m]
  double rotTol = 1e-10;   ///< convergence: orientation error [rad]
  /// Damping starts below this smallest singular value. The PUMA's sigma_min is about 0.03
  /// at |sin q5| = 0.3 (the wrist block's columns are unit axes): 0.01 damps only the last
  /// few degrees before a singularity, where convergence becomes linear.
  double epsilon = 0.01;
  double lambdaMax = 0.02;  ///< damping at sigma_min = 0 (the step is at most sigma / lambda^2)
  double maxStep = 0.2;     ///< largest joint change of one iteration [rad]
};

struct DlsResult {
  DlsStatus status = DlsStatus::kInvalidInput;
  int iterations = 0;      ///< steps taken
  double pos_err = 0.0;    ///< final |e_p| [m]
  double rot_err = 0.0;    ///< final |e_r| [rad]
  double sigma_min = 0.0;  ///< smallest singular value at the last step
  double lambda = 0.0;     ///< damping of the last step
};

/// Damping of the law above for a smallest singular value sigma_min.
inline double dlsLambdaSquared(double sigma_min, const DlsParams& p) {
  if (!(sigma_min < p.epsilon)) return 0.0;
  const double r = sigma_min / p.epsilon;
  return p.lambdaMax * p.lambdaMax * (1.0 - r * r);
}

/// One damped least-squares step for the pose error e at Jacobian j (before the step limit).
template <int N>
JointVec<N> dlsStep(const Jacobian<N>& j, const Vec6& e, const DlsParams& p, DlsResult& r) {
  const JacobianSvd<N> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  r.sigma_min = svd.sigma(5);
  const double l2 = dlsLambdaSquared(r.sigma_min, p);
  r.lambda = std::sqrt(l2);
  JointVec<N> dq = JointVec<N>::Zero();
  for (int k = 0; k < 6; ++k) {
    const double s = svd.sigma(k);
    const double den = s * s + l2;
    if (!(den > 0.0)) continue;  // sigma = 0 undamped: that direction gets no motion
    dq += (s / den) * svd.u(k).dot(e) * svd.v(k);
  }
  return dq;
}

/// Solves FK(q_out) = target (the last DH frame in BASE) from seed; see the top.
template <int N>
DlsResult dlsIk(const ArmModel<N>& arm, const Transform& target, const JointArg<N>& seed,
                const DlsParams& p, JointVec<N>& q_out) {
  DlsResult r;
  if (!target.matrix().allFinite() || !seed.allFinite() || p.maxIterations < 1) return r;
  JointVec<N> q = seed;
  for (int i = 0; i < N; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    q(i) = std::clamp(q(i), l.q_min, l.q_max);
  }
  bool at_limit = false;
  std::array<Transform, N + 1> f;
  for (int it = 0; it <= p.maxIterations; ++it) {
    forwardKinematicsAll(arm, q, f);
    Vec6 e;
    e.head<3>() = target.translation() - f[N].translation();
    e.tail<3>() = rotationVector(target.linear() * f[N].linear().transpose());
    r.pos_err = e.head<3>().norm();
    r.rot_err = e.tail<3>().norm();
    r.iterations = it;
    q_out = q;
    if (r.pos_err <= p.posTol && r.rot_err <= p.rotTol) {
      r.status = DlsStatus::kConverged;
      return r;
    }
    if (it == p.maxIterations) {
      r.status = at_limit ? DlsStatus::kJointLimit : DlsStatus::kIterationLimit;
      return r;
    }
    JointVec<N> dq = dlsStep<N>(jacobianAtLastFrame<N>(f), e, p, r);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > p.maxStep) dq *= p.maxStep / big;
    at_limit = false;
    for (int i = 0; i < N; ++i) {
      const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
      const double v = q(i) + dq(i);
      q(i) = std::clamp(v, l.q_min, l.q_max);
      if (q(i) != v) at_limit = true;
    }
  }
  return r;  // not reached: the last pass returns
}

}  // namespace gcmsc
