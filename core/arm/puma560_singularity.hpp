// Singularities of the PUMA 560 (model as in core/arm/puma560.cpp) with distances in joint space,
// in the form the paper's joint sensor (eq. 7, Delta theta = K_theta (theta_actual -
// theta_limit)^-1) and its jSafetyLimit monitor use: for each singularity, the joint whose motion
// approaches it, the value of that joint (the others held) at which the arm is singular, and the
// distance to it.
//
// Derivation (by hand; the same quantities as in puma560_ik.hpp). With the geometric Jacobian
// taken at the wrist centre, the three wrist joints do not move that point, so J is block
// lower-triangular and det J = det(J_pos, joints 1-3) * det(J_rot, joints 4-6):
//  - Wrist: the rotation block has columns z3, z4, z5; z5 = z3 when sin q5 = 0, so
//    det(J_rot) = -sin q5 (up to sign). Singular at q5 = 0 (and q5 = +-pi, outside the PUMA's
//    limits). Joint 4 (0-based), theta_limit = the multiple of pi nearest q5.
//  - Elbow: joints 2 and 3 move the wrist centre in the arm plane; their columns are parallel
//    when shoulder, elbow and wrist centre are collinear, i.e. sin(beta) = 0 with
//    beta = q3 + atan2(d4, a3) the forearm-to-upper-arm angle: the arm fully stretched
//    (q3 = -atan2(d4, a3) = -87.31 deg) or fully folded (q3 = pi - atan2(d4, a3) = 92.69 deg,
//    outside the limits). Joint 2 (0-based), theta_limit = the nearest of -atan2(d4, a3) + k pi.
//  - Shoulder: joint 1's column z0 x p is perpendicular to the arm plane unless the wrist centre
//    lies on the line of the arm plane closest to the joint-1 axis, where it falls into that
//    plane: u = 0, i.e. px^2 + py^2 = d3^2 (the wrist centre on the d3 cylinder about the
//    joint-1 axis). u depends on q2 and q3 only: u = a2 c2 + a3 c23 - d4 s23 = c2 g1 - s2 g2
//    = |g| cos(q2 + psi) with g1 = a2 + a3 c3 - d4 s3, g2 = a3 s3 + d4 c3, psi = atan2(g2, g1).
//    We use joint 1 (0-based, q2): u = 0 at q2 = pi/2 - psi + k pi. Such an angle always exists
//    because |g| (the shoulder-to-wrist distance in the arm plane) is at least
//    |a2 - sqrt(a3^2 + d4^2)| = 0.48 mm > 0 for the PUMA; for a degenerate geometry with |g| = 0
//    the code would report theta_limit = q2 and distance = kNoSingularityDistance.
//  Altogether det J = +-a2 L3 u sin(beta) sin(q5) with L3 = sqrt(a3^2 + d4^2) (tested).
#pragma once

#include <array>
#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "core/arm/singularity.hpp"

namespace gcmsc::puma560 {

enum class Singularity : std::uint8_t { kWrist = 0, kElbow = 1, kShoulder = 2 };
inline constexpr int kNumSingularities = 3;

using gcmsc::kNoSingularityDistance;
using gcmsc::SingularApproach;

/// Distances to the wrist, elbow and shoulder singularities, indexed by Singularity. q are the
/// joint angles of puma560::model() [rad] (zero offsets). No heap; any finite q.
std::array<SingularApproach, 3> singularApproaches(const JointVec<6>& q);

}  // namespace gcmsc::puma560
