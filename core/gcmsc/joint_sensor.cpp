#include "core/gcmsc/joint_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "core/arm/puma560_singularity.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {

namespace {

/// eq. 7 term for one limit; x = theta_actual - theta_limit.
double pushAway(double rate, double dt, double x) {
  // At (numerically) zero distance the direction is ambiguous; a tiny signed floor keeps it
  // finite (jSafetyLimit stops the motion long before, and maxJointSensorVel can cap it).
  constexpr double kMin = 1e-9;
  const double xs = std::abs(x) < kMin ? std::copysign(kMin, x) : x;
  return rate * dt / xs;
}

template <int N>
void consider(const JointVec<N>& jSafetyLimit, int joint, double distance, JointLimitDistance& n) {
  const double lim = jSafetyLimit(joint);
  if (!(lim > 0.0)) return;
  const double ratio = distance > 0.0 ? lim / distance : 1e9;
  if (ratio > n.ratio) {
    n.ratio = ratio;
    n.joint = joint;
    n.distance = distance;
  }
}

}  // namespace

// Paper IV.E: "Joint angle perturbations for all the joints are computed" with eq. 7, where
// "theta_limit is the limit that the joint is approaching, either as a joint limit or
// singularity": for each joint the nearest of its two limits and the singularities it governs.
template <int N>
void jointSensor(const JointSensorParamsT<N>& p, const JointVec<N>& rate,
                 const JointVec<N>& jSafetyLimit, const ArmModel<N>& arm, const JointVec<N>& q,
                 SingularApproaches singular, const Jacobian<N>& j_tn, const Mat3& r_base_tn,
                 const Transform& trNom, double dt, bool compute_motion, JointSensorOutT<N>& out) {
  out.dtheta.setZero();
  out.nearest = JointLimitDistance{};
  double nearest_dist[N];
  double nearest_limit[N];
  for (int i = 0; i < N; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    const double d_lo = q(i) - l.q_min;
    const double d_hi = l.q_max - q(i);
    consider<N>(jSafetyLimit, i, std::max(0.0, std::min(d_lo, d_hi)), out.nearest);
    nearest_dist[i] = d_lo <= d_hi ? d_lo : d_hi;
    nearest_limit[i] = d_lo <= d_hi ? l.q_min : l.q_max;
  }
  if (p.singularities) {
    for (int k = 0; k < singular.count; ++k) {
      const SingularApproach& a = singular.items[k];
      if (a.joint < 0 || a.joint >= N) continue;
      consider<N>(jSafetyLimit, a.joint, a.distance, out.nearest);
      const auto j = static_cast<std::size_t>(a.joint);
      if (a.distance < nearest_dist[j]) {
        nearest_dist[j] = a.distance;
        nearest_limit[j] = a.theta_limit;
      }
    }
  }
  if (!compute_motion) {
    out.d_nom.setZero();
    return;
  }
  for (int i = 0; i < N; ++i) {
    // Extensions, off at 0 (the paper's law): act only within jointSensorZone of the limit;
    // limit the rate to maxJointSensorVel.
    const double zone = p.jointSensorZone(i);
    if (zone > 0.0 && !(nearest_dist[i] < zone)) continue;
    out.dtheta(i) = pushAway(rate(i), dt, q(i) - nearest_limit[i]);
    const double lim = p.maxJointSensorVel(i) * dt;
    if (lim > 0.0) out.dtheta(i) = std::clamp(out.dtheta(i), -lim, lim);
  }
  const Vec6 d_base = j_tn * out.dtheta;
  Vec6 d_tn;  // Paul's ^T d: TN's motion about its own origin, in TN axes
  d_tn.head<3>() = r_base_tn.transpose() * d_base.head<3>();
  d_tn.tail<3>() = r_base_tn.transpose() * d_base.tail<3>();
  out.d_nom = diffToFrame(trNom, d_tn);
}

template void jointSensor<6>(const JointSensorParamsT<6>&, const JointVec<6>&, const JointVec<6>&,
                             const ArmModel<6>&, const JointVec<6>&, SingularApproaches,
                             const Jacobian<6>&, const Mat3&, const Transform&, double, bool,
                             JointSensorOutT<6>&);
template void jointSensor<7>(const JointSensorParamsT<7>&, const JointVec<7>&, const JointVec<7>&,
                             const ArmModel<7>&, const JointVec<7>&, SingularApproaches,
                             const Jacobian<7>&, const Mat3&, const Transform&, double, bool,
                             JointSensorOutT<7>&);

void jointSensor(const JointSensorParams& p, const Vec6& rate, const Vec6& jSafetyLimit,
                 const ArmModel<6>& arm, const JointVec<6>& q, const Jacobian<6>& j_tn,
                 const Mat3& r_base_tn, const Transform& trNom, double dt, bool compute_motion,
                 JointSensorOut& out) {
  std::array<SingularApproach, puma560::kNumSingularities> a{};
  SingularApproaches singular;
  if (p.singularities) {
    a = puma560::singularApproaches(q);
    singular = SingularApproaches{a.data(), static_cast<int>(a.size())};
  }
  jointSensor<6>(p, rate, jSafetyLimit, arm, q, singular, j_tn, r_base_tn, trNom, dt,
                 compute_motion, out);
}

}  // namespace gcmsc
