// Joint sensor (paper IV.E, eq. 7): keeps the arm out of joint limits and singularities.
// "Joint angle perturbations for all the joints are computed": for every joint i, with
// theta_limit "the limit that the joint is approaching, either as a joint limit or
// singularity" taken as the nearest of the arm model's q_min, q_max and (if enabled) the
// singularity values governed by joint i that the arm reports (core/arm/arm_interface.hpp: the
// PUMA's wrist, elbow and shoulder, puma560::singularApproaches(); a general arm's
// manipulability estimate, one per joint):
//     dtheta_i = rate_i * dt / (theta_actual - theta_limit),  rate_i = K_i / 0.01 s,
// which pushes away from that limit and grows as it nears. Two named extensions, both off at 0
// so that the default is the paper's law: jointSensorZone_i > 0 applies the term only while the
// distance to that limit is below it; maxJointSensorVel_i > 0 limits dtheta_i to
// maxJointSensorVel_i * dt. The joint motion is mapped by the arm Jacobian (at TN) to TN's
// differential motion, moved to NOM (Paul's ^T d, then diffToFrame(trNom)), and entered into
// trDel's merged perturbation as -d because a perturbation d on trDel moves the arm by -d. The
// distances to every limit and singularity feed the jSafetyLimit monitor (nearest).
#pragma once

#include "core/arm/arm_model.hpp"
#include "core/arm/singularity.hpp"
#include "core/gcmsc/params.hpp"

namespace gcmsc {

/// The closest approach of any joint to a joint limit or singularity, relative to jSafetyLimit.
struct JointLimitDistance {
  int joint = -1;         ///< -1: nothing monitored
  double distance = 1e6;  ///< [rad]
  double ratio = 0.0;     ///< jSafetyLimit / distance of the worst (>= 1 fires)
};

template <int N>
struct JointSensorOutT {
  JointVec<N> dtheta = JointVec<N>::Zero();  ///< [rad] this cycle
  Vec6 d_nom = Vec6::Zero();                 ///< TN motion dtheta causes, in NOM
  JointLimitDistance nearest;                ///< for the jSafetyLimit monitor
};
using JointSensorOut = JointSensorOutT<6>;

/// The singularities the joint sensor pushes from (none: count 0).
struct SingularApproaches {
  const SingularApproach* items = nullptr;
  int count = 0;
};

/// @param q measured joints [rad]; @param j_tn arm Jacobian at TN in BASE axes
/// @param r_base_tn TN orientation in BASE; @param rate jointSensorGain / 0.01 s
/// @param singular the arm's singularity distances at q (used when p.singularities)
/// @param compute_motion false: only the distances (joint sensor disabled, monitor on)
template <int N>
void jointSensor(const JointSensorParamsT<N>& p, const JointVec<N>& rate,
                 const JointVec<N>& jSafetyLimit, const ArmModel<N>& arm, const JointVec<N>& q,
                 SingularApproaches singular, const Jacobian<N>& j_tn, const Mat3& r_base_tn,
                 const Transform& trNom, double dt, bool compute_motion, JointSensorOutT<N>& out);

/// The PUMA 560: singularities from puma560::singularApproaches(q) when p.singularities.
void jointSensor(const JointSensorParams& p, const Vec6& rate, const Vec6& jSafetyLimit,
                 const ArmModel<6>& arm, const JointVec<6>& q, const Jacobian<6>& j_tn,
                 const Mat3& r_base_tn, const Transform& trNom, double dt, bool compute_motion,
                 JointSensorOut& out);

}  // namespace gcmsc
