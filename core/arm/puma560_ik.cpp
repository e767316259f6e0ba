// Closed-form PUMA 560 inverse kinematics; the derivation is in puma560_ik.hpp.
#include "core/arm/puma560_ik.hpp"

#include <cmath>

#include "core/arm/puma560.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::puma560 {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

/// The four lengths the closed form uses [m].
struct Geometry {
  double a2, a3, d3, d4;
};

constexpr Geometry kNominal{kA2, kA3, kD3, kD4};

/// Joint angles q1..q3 of one arm/elbow branch for wrist centre p. False if p is out of reach
/// by more than kReachTol.
bool solveArm(const Geometry& g, const Vec3& p, bool left, bool down, double& q1, double& q2,
              double& q3) {
  const double px = p.x(), py = p.y(), pz = p.z();
  // Shoulder: (px, py) = Rz(q1) (u, -d3), so u^2 = px^2 + py^2 - d3^2.
  const double r2 = px * px + py * py;
  const double u2 = r2 - g.d3 * g.d3;
  if (u2 < 0.0 && std::sqrt(r2) < g.d3 - kReachTol) {
    return false;  // inside the d3 cylinder about the joint-1 axis
  }
  const double s_arm = left ? -1.0 : 1.0;
  const double u = s_arm * std::sqrt(u2 > 0.0 ? u2 : 0.0);
  // r2 >= (d3 - kReachTol)^2 > 0, so the atan2 arguments never both vanish.
  q1 = std::atan2(py * u + px * g.d3, px * u - py * g.d3);

  // Elbow: triangle a2, L3, D in the arm plane.
  const double l3sq = g.a3 * g.a3 + g.d4 * g.d4;
  const double l3 = std::sqrt(l3sq);
  const double d2 = u * u + pz * pz;
  const double dist = std::sqrt(d2);
  if (dist > g.a2 + l3 + kReachTol || dist < std::abs(g.a2 - l3) - kReachTol) {
    return false;  // beyond full stretch, or inside the hole left by the folded elbow
  }
  double cb = (d2 - g.a2 * g.a2 - l3sq) / (2.0 * g.a2 * l3);
  cb = cb > 1.0 ? 1.0 : (cb < -1.0 ? -1.0 : cb);  // within kReachTol: clamp, never NaN
  const double sb_mag = std::sqrt(1.0 - cb * cb);
  // Elbow down <=> sign(u) sin(beta) > 0 (puma560_ik.hpp).
  const double sb = (down ? s_arm : -s_arm) * sb_mag;
  q3 = std::atan2(sb, cb) - std::atan2(g.d4, g.a3);

  // Shoulder pitch: (u, pz) = R(q2) (g1, g2). |(g1, g2)| = dist >= |a2 - L3| - tol > 0.
  const double g1 = g.a2 + l3 * cb;
  const double g2 = l3 * sb;
  q2 = std::atan2(pz * g1 - u * g2, u * g1 + pz * g2);
  return true;
}

/// Wrist angles q4..q6 for the arm angles q1..q3 and target rotation r06. `flip` picks the sign
/// of sin(q5); q4_hold is used for q4 at the wrist singularity.
void solveWrist(double q1, double q2, double q3, const Mat3& r06, bool flip, double q4_hold,
                double& q4, double& q5, double& q6) {
  const double c1 = std::cos(q1), s1 = std::sin(q1);
  const double c23 = std::cos(q2 + q3), s23 = std::sin(q2 + q3);
  // Columns of R03 (derived from A1 A2 A3; see the header).
  const Vec3 x3(c1 * c23, s1 * c23, s23);
  const Vec3 y3(-s1, c1, 0.0);
  const Vec3 z3(-c1 * s23, -s1 * s23, c23);
  const Vec3 n = r06.col(0), a = r06.col(2);
  // R36 = R03^T R06: entries are dot products of R03's columns with R06's.
  const double ax = x3.dot(a), ay = y3.dot(a), az = z3.dot(a);
  const double nx = x3.dot(n), ny = y3.dot(n), nz = z3.dot(n);
  const double sigma = flip ? -1.0 : 1.0;
  if (std::sqrt(ax * ax + ay * ay) < kWristSingularTol) {
    q4 = q4_hold;  // z3 and z5 aligned: only q4 + q6 (or q4 - q6) is defined
  } else {
    q4 = std::atan2(-sigma * ay, -sigma * ax);
  }
  const double c4 = std::cos(q4), s4 = std::sin(q4);
  const double s5 = -(c4 * ax + s4 * ay);
  const double c5 = az;
  q5 = std::atan2(s5, c5);
  q6 = std::atan2(-s4 * nx + c4 * ny, c5 * (c4 * nx + s4 * ny) + s5 * nz);
}

/// configOf() for DH angles theta of an arm with geometry g.
ArmConfig configOfGeometry(const Geometry& g, const JointVec<6>& th) {
  const double c2 = std::cos(th(1));
  const double c3 = std::cos(th(2)), s3 = std::sin(th(2));
  const double c23 = std::cos(th(1) + th(2)), s23 = std::sin(th(1) + th(2));
  const double u = g.a2 * c2 + g.a3 * c23 - g.d4 * s23;
  const double sb = g.a3 * s3 + g.d4 * c3;  // L3 sin(beta)
  ArmConfig c = 0;
  const bool left = u < 0.0;
  if (left) {
    c = static_cast<ArmConfig>(c | kLeftArm);
  }
  if (left ? sb < 0.0 : sb > 0.0) {
    c = static_cast<ArmConfig>(c | kElbowDown);
  }
  if (std::sin(th(4)) < 0.0) {
    c = static_cast<ArmConfig>(c | kWristFlip);
  }
  return c;
}

bool validPose(const Transform& t) {
  return isRigidTransform(t.matrix(), kPoseTol);
}

/// Slack at a joint limit [rad]: a + 2 pi k can miss a limit the true angle sits on by a few ulps.
constexpr double kLimitSlack = 1e-12;

/// The representative of angle a (+ 2 pi k) within [lo, hi] nearest to ref; false if none.
bool pickInLimits(double a, double lo, double hi, double ref, double& out) {
  const double k_min = std::ceil((lo - kLimitSlack - a) / kTwoPi);
  const double k_max = std::floor((hi + kLimitSlack - a) / kTwoPi);
  if (k_min > k_max) {
    return false;
  }
  double k = std::round((ref - a) / kTwoPi);
  k = k < k_min ? k_min : (k > k_max ? k_max : k);
  const double v = a + kTwoPi * k;
  out = v < lo ? lo : (v > hi ? hi : v);  // moves v by at most kLimitSlack + rounding
  return true;
}

}  // namespace

double wrapToPi(double a) {
  double r = std::remainder(a, kTwoPi);  // [-pi, pi]
  if (r <= -kPi) {
    r += kTwoPi;
  }
  return r;
}

ArmConfig configOf(const JointVec<6>& q) {
  return configOfGeometry(kNominal, q);
}

const char* configName(ArmConfig c) {
  static constexpr const char* kNames[kNumConfigs] = {
      "right-up-noflip", "left-up-noflip", "right-down-noflip", "left-down-noflip",
      "right-up-flip",   "left-up-flip",   "right-down-flip",   "left-down-flip"};
  return c < kNumConfigs ? kNames[c] : "invalid";
}

int ikAll(const Transform& t06, std::array<JointVec<6>, 8>& sols, std::array<bool, 8>& valid) {
  valid.fill(false);
  if (!validPose(t06)) {
    return 0;
  }
  const Vec3 p = t06.translation();
  const Mat3 r = t06.linear();
  int count = 0;
  for (int arm_elbow = 0; arm_elbow < 4; ++arm_elbow) {
    const bool left = (arm_elbow & kLeftArm) != 0;
    const bool down = (arm_elbow & kElbowDown) != 0;
    double q1 = 0.0, q2 = 0.0, q3 = 0.0;
    if (!solveArm(kNominal, p, left, down, q1, q2, q3)) {
      continue;
    }
    for (int flip = 0; flip < 2; ++flip) {
      const auto k = static_cast<std::size_t>(arm_elbow | (flip ? kWristFlip : 0));
      double q4 = 0.0, q5 = 0.0, q6 = 0.0;
      solveWrist(q1, q2, q3, r, flip != 0, flip ? kPi : 0.0, q4, q5, q6);
      JointVec<6>& q = sols[k];
      q << wrapToPi(q1), wrapToPi(q2), wrapToPi(q3), wrapToPi(q4), wrapToPi(q5), wrapToPi(q6);
      valid[k] = true;
      ++count;
    }
  }
  return count;
}

IkStatus ik(const ArmModel<6>& arm, const Transform& t06, const JointVec<6>& q_prev,
            JointVec<6>& q_out) {
  if (!validPose(t06) || !q_prev.allFinite()) {
    return IkStatus::kInvalidPose;
  }
  const Geometry g{arm.dh[1].a, arm.dh[2].a, arm.dh[2].d, arm.dh[3].d};
  // DH angles theta = q + offset; the closed form works in theta.
  JointVec<6> th_prev;
  for (int i = 0; i < 6; ++i) {
    th_prev(i) = q_prev(i) + arm.dh[static_cast<std::size_t>(i)].offset;
  }
  const ArmConfig cfg = configOfGeometry(g, th_prev);
  double th[6];
  if (!solveArm(g, t06.translation(), (cfg & kLeftArm) != 0, (cfg & kElbowDown) != 0, th[0], th[1],
                th[2])) {
    return IkStatus::kOutOfReach;
  }
  solveWrist(th[0], th[1], th[2], t06.linear(), (cfg & kWristFlip) != 0, th_prev(3), th[3], th[4],
             th[5]);
  JointVec<6> q;
  for (int i = 0; i < 6; ++i) {
    const auto& l = arm.dh[static_cast<std::size_t>(i)];
    if (!pickInLimits(th[i] - l.offset, l.q_min, l.q_max, q_prev(i), q(i))) {
      return IkStatus::kJointLimit;
    }
  }
  q_out = q;
  return IkStatus::kOk;
}

}  // namespace gcmsc::puma560
