// The arm as the GCMSC primitive sees it (core/gcmsc/gcmsc.hpp: GcmscT<Arm>). An Arm type is
// a small value with static sizes:
//   static constexpr int kJoints;           N, 1 .. config::kMaxArmJoints
//   static constexpr int kSingularities;    entries of singularApproaches()
//   using IkStatus = ...;  static bool ikOk(IkStatus);
//   const ArmModel<N>& model() const;       DH chain, joint limits (FK and Jacobian from it)
//   IkStatus ik(const Transform& t0n, const JointVec<N>& q_prev, IkUse use,
//               JointVec<N>& q_out) const;  inverse kinematics of the last DH frame, from q_prev
//   std::array<SingularApproach, kSingularities>
//       singularApproaches(const JointVec<N>& q, const std::array<Transform, N + 1>& f) const;
//                                           the joint sensor's singularity distances at q
//                                           (f: the DH frames at q)
// Two arms implement it:
//   PumaArm        the PUMA 560 with its closed-form IK (puma560_ik.hpp) and its analytic
//                  wrist, elbow and shoulder singularities (puma560_singularity.hpp);
//   GeneralArm<N>  any DH arm: damped least-squares IK (dls_ik.hpp) and the manipulability
//                  estimate of the singularities (manipulability.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "core/arm/dls_ik.hpp"
#include "core/arm/jacobian_svd.hpp"
#include "core/arm/manipulability.hpp"
#include "core/arm/puma560_ik.hpp"
#include "core/arm/puma560_singularity.hpp"
#include "core/arm/singularity.hpp"
#include "core/config.hpp"

namespace gcmsc {

/// What an IK call is for: kTrack follows the setpoint of the previous cycle (a small motion);
/// kReach checks at start() that the destination can be reached from the current joints (a
/// large one). A closed-form IK treats both alike; an iterative one bounds them differently.
enum class IkUse : std::uint8_t { kTrack, kReach };

class PumaArm {
 public:
  static constexpr int kJoints = 6;
  static constexpr int kSingularities = puma560::kNumSingularities;
  using IkStatus = puma560::IkStatus;

  /// @param arm a PUMA 560 model (puma560::model() or a calibrated copy, puma560::ik's terms)
  explicit PumaArm(const ArmModel<6>& arm) : model_(arm) {}
  [[nodiscard]] const ArmModel<6>& model() const { return model_; }
  [[nodiscard]] static bool ikOk(IkStatus s) { return s == IkStatus::kOk; }
  /// Closed form: the branch of q_prev, continuous with it (puma560::ik).
  [[nodiscard]] IkStatus ik(const Transform& t06, const JointVec<6>& q_prev, IkUse /*use*/,
                            JointVec<6>& q_out) const {
    return puma560::ik(model_, t06, q_prev, q_out);
  }
  /// Wrist, elbow, shoulder (puma560::singularApproaches; the frames are not needed).
  [[nodiscard]] std::array<SingularApproach, kSingularities> singularApproaches(
      const JointVec<6>& q, const std::array<Transform, 7>& /*frames*/) const {
    return puma560::singularApproaches(q);
  }

 private:
  ArmModel<6> model_;
};

/// The iteration bounds GeneralArm uses: a tracking step starts next to its solution (Gauss-
/// Newton converges in a few iterations); a reach check may start far away.
inline constexpr DlsParams kDlsTrack{20, 1e-10, 1e-10, 0.01, 0.02, 0.2};
inline constexpr DlsParams kDlsReach{200, 1e-10, 1e-10, 0.01, 0.02, 0.2};

template <int N>
class GeneralArm {
 public:
  static_assert(N >= 6 && N <= config::kMaxArmJoints, "a GCMSC arm has 6 .. kMaxArmJoints joints");
  static constexpr int kJoints = N;
  static constexpr int kSingularities = N;
  using IkStatus = DlsStatus;

  explicit GeneralArm(const ArmModel<N>& arm, const DlsParams& track = kDlsTrack,
                      const DlsParams& reach = kDlsReach)
      : model_(arm), track_(track), reach_(reach) {}
  [[nodiscard]] const ArmModel<N>& model() const { return model_; }
  [[nodiscard]] static bool ikOk(IkStatus s) { return s == IkStatus::kConverged; }
  /// Damped least squares from q_prev (dls_ik.hpp), bounded by kDlsTrack or kDlsReach.
  [[nodiscard]] IkStatus ik(const Transform& t0n, const JointVec<N>& q_prev, IkUse use,
                            JointVec<N>& q_out) const {
    JointVec<N> q;
    const DlsResult r = dlsIk(model_, t0n, q_prev, use == IkUse::kTrack ? track_ : reach_, q);
    if (r.status == DlsStatus::kConverged) q_out = q;
    return r.status;
  }
  /// One per joint: Newton's estimate from the manipulability (manipulability.hpp).
  [[nodiscard]] std::array<SingularApproach, N> singularApproaches(
      const JointVec<N>& q, const std::array<Transform, N + 1>& frames) const {
    return singularApproachesFromManipulability<N>(q, manipulability<N>(frames));
  }

 private:
  ArmModel<N> model_;
  DlsParams track_;
  DlsParams reach_;
};

/// (I - J+ J) v: v without its part that moves the end effector (the Moore-Penrose inverse
/// J+ from the SVD; singular values below 1e-12 of the largest count as zero, so at a
/// singularity the lost direction belongs to the null space as well).
template <int N>
JointVec<N> nullSpaceProjection(const Jacobian<N>& j, const JointVec<N>& v) {
  const JacobianSvd<N> svd(j, Eigen::ComputeFullV);
  JointVec<N> out = v;
  for (int k = 0; k < 6; ++k) {
    if (!(svd.sigma(k) > 1e-12 * svd.sigma(0))) continue;
    const JointVec<N> vk = svd.v(k);
    out -= vk.dot(v) * vk;
  }
  return out;
}

}  // namespace gcmsc
