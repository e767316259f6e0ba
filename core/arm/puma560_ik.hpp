// Closed-form inverse kinematics of the PUMA 560 (standard DH as in core/arm/puma560.cpp:
// a2, a3, d3, d4, alpha = (pi/2, 0, -pi/2, pi/2, -pi/2, 0), d1 = 0, no base transform,
// TN = T6 at the wrist centre). All 8 branches; a tracking choice that keeps the arm
// configuration and stays continuous with the previous solution; clear failure codes.
//
// Derivation (by hand from the DH chain; the same decoupling as Paul and Zhang, IJRR 5(2) 1986,
// the source of RTB's ikine6s):
//   Wrist centre p = T6 origin = T4 origin (a4 = a5 = d5 = d6 = 0), so p depends on q1..q3 only:
//     u  = a2 c2 + a3 c23 - d4 s23          (reach of p in the arm plane, from the joint-2 axis)
//     pz = a2 s2 + a3 s23 + d4 c23
//     (px, py) = Rz(q1) (u, -d3)            hence px^2 + py^2 = u^2 + d3^2.
//   q1 = atan2(py u + px d3, px u - py d3)  with u = +-sqrt(px^2 + py^2 - d3^2).
//   In the arm plane the shoulder (joint-2 axis), elbow (joint-3 axis) and wrist centre form a
//   triangle with sides a2, L3 = sqrt(a3^2 + d4^2) and D = sqrt(u^2 + pz^2); the forearm makes the
//   angle beta = q3 + phi with the upper arm, phi = atan2(d4, a3), and
//     cos(beta) = (D^2 - a2^2 - L3^2) / (2 a2 L3),   q3 = atan2(sin beta, cos beta) - phi.
//   With g = (a2 + L3 cos beta, L3 sin beta) (p in the upper-arm frame), (u, pz) = R(q2) g:
//     q2 = atan2(pz g1 - u g2, u g1 + pz g2).
//   Orientation: R36 = R03^T R06 = Rz(q4) Ry(-q5) Rz(q6), so with a = R36 e_z, n = R36 e_x:
//     a = (-c4 s5, -s4 s5, c5): q4 = atan2(-sigma a_y, -sigma a_x), sigma = sign(s5);
//     s5 = -(c4 a_x + s4 a_y), c5 = a_z, q5 = atan2(s5, c5);
//     Ry(q5) Rz(-q4) R36 = Rz(q6): q6 = atan2(-s4 n_x + c4 n_y, c5 (c4 n_x + s4 n_y) + s5 n_z).
//   q5 and q6 are computed from the q4 actually chosen, so a solution reproduces the pose even
//   where q4 is ill-conditioned (near the wrist singularity).
#pragma once

#include <array>
#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "core/enum_names.hpp"

namespace gcmsc::puma560 {

#define GCMSC_IK_STATUSES(X)     \
  X(kOk, "ok")                   \
  X(kOutOfReach, "out of reach") \
  X(kJointLimit, "joint limit")  \
  X(kInvalidPose, "invalid pose")
enum class IkStatus : std::uint8_t { GCMSC_IK_STATUSES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(IkStatus, GCMSC_IK_STATUSES)
// toString(IkStatus): the stable lower-case name ("ok", "out of reach", "joint limit", ...).

/// Arm configuration bits (geometric definitions; they reproduce the labels of Corke's book,
/// "Robotics, Vision and Control" Sec. 7.3, where ikine6s(fkine(qn), 'ru') returns
/// qn = (0, pi/4, pi, 0, pi/4, 0), i.e. qn is right-up-noflip here too):
///  bit0 (kLeftArm) set = left shoulder: u < 0, with u = a2 c2 + a3 c23 - d4 s23 the signed reach
///    of the wrist centre from the joint-2 axis in the arm plane. u > 0 (right arm) means the
///    wrist centre is in front of the shoulder when the shoulder offset d3 is on one's right
///    (Paul's / Lee's RIGHT arm: a positive q2 raises the wrist when q3 is held). u = 0 is the
///    shoulder singularity; it counts as right.
///  bit1 (kElbowDown) set = elbow down: the elbow lies below the shoulder-to-wrist line in the
///    arm plane, i.e. sign(u) * sin(beta) > 0 with sin(beta) L3 = a3 s3 + d4 c3. sin(beta) = 0
///    is the elbow singularity; it counts as up.
///  bit2 (kWristFlip) set = wrist flipped: sin(q5) < 0. The flipped twin of (q4, q5, q6) is
///    (q4 + pi, -q5, q6 + pi). sin(q5) = 0 is the wrist singularity; it counts as not flipped.
using ArmConfig = std::uint8_t;
inline constexpr ArmConfig kLeftArm = 1;
inline constexpr ArmConfig kElbowDown = 2;
inline constexpr ArmConfig kWristFlip = 4;
inline constexpr int kNumConfigs = 8;

/// Tolerances of the solver (documented so that callers and tests agree on them).
/// A wrist-centre position this close outside the reachable set (beyond full stretch, inside the
/// folded-elbow hole, or inside the d3 cylinder about the joint-1 axis) is clamped onto its
/// boundary instead of being rejected [m]; FK(solution) then misses the target by at most this.
inline constexpr double kReachTol = 1e-10;
/// Rotation part orthonormal (|R^T R - I|, |det R - 1|) and bottom row (0 0 0 1) within this.
inline constexpr double kPoseTol = 1e-9;
/// Below this |sin q5| the wrist is treated as exactly singular: q4 is held (at q_prev's value in
/// ik(), 0 or pi in ikAll()) and the combined rotation q4 + q6 goes into q6. FK(solution) then
/// misses the target orientation by at most about 2 * kWristSingularTol [rad].
inline constexpr double kWristSingularTol = 1e-10;

/// The configuration bits of a joint vector (definitions above).
ArmConfig configOf(const JointVec<6>& q);
/// "right-up-noflip", "left-down-flip", ...; "invalid" for c >= 8.
const char* configName(ArmConfig c);

/// All 8 solutions, indexed by ArmConfig; valid[k] false where that branch does not exist (out
/// of reach, or an invalid pose: then all are false). Angles wrapped to (-pi, pi]; joint limits
/// are not applied. At an exact wrist singularity (|sin q5| < kWristSingularTol) the flip and
/// noflip entries are the same set of poses and configOf() of the flip entry may read noflip.
/// Returns the number of valid entries: 0 or 8 (all four arm/elbow branches share the reach
/// conditions; on a shoulder or elbow singularity two branches coincide but both are filled).
int ikAll(const Transform& t06, std::array<JointVec<6>, 8>& sols, std::array<bool, 8>& valid);

/// The solution that keeps q_prev's configuration (configOf(q_prev)) and is continuous with it.
/// Each joint angle is the representative q + 2 pi k that lies within the arm's joint limits and,
/// among those, is nearest to q_prev (only joint 6, whose range exceeds 2 pi, can have two; for
/// the others it is unique). A step is therefore continuous whenever the continuous value is
/// within limits; where it would leave a joint's range, the value 2 pi away inside the range is
/// returned (joint 6 unwinding a turn): the joint sensor and jSafetyLimit keep a tracking arm
/// away from that case. A value within 1e-12 rad outside a limit (rounding of a + 2 pi k for an
/// angle exactly on the limit) is put onto the limit. Wrist singularity: q4 is held at
/// q_prev(3), q6 takes the combined rotation.
/// @param arm  a PUMA 560 model (puma560::model() or a calibrated copy: a2, a3, d3, d4, the
///             offsets and the joint limits are read from it; the other DH entries must be zero)
/// @param t06  target ^0T_6 [m]
/// @param q_prev previous / seed joint angles [rad]
/// @return kOk; kOutOfReach if the wrist centre is not reachable; kJointLimit if the branch's
///         solution has no representative within the limits; kInvalidPose for a non-finite or
///         non-rigid t06 (kPoseTol) or a non-finite q_prev. q_out untouched unless kOk.
[[nodiscard]] IkStatus ik(const ArmModel<6>& arm, const Transform& t06, const JointVec<6>& q_prev,
                          JointVec<6>& q_out);

/// Angle wrapped to (-pi, pi] [rad].
double wrapToPi(double a);

}  // namespace gcmsc::puma560
