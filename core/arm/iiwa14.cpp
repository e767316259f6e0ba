#include "core/arm/iiwa14.hpp"

namespace gcmsc::iiwa14 {

namespace {

// URDF link frame i in DH frame i (see iiwa14.hpp for the DH placement). At q = 0 the DH frame
// axes in the base frame are: frames 2, 4, 6, 7 aligned with the base; frames 1 and 5 with
// x = x0, y = -z0, z = y0; frame 3 with x = x0, y = z0, z = -y0. [DRAKE]'s link frames at q = 0
// follow from the joint origins' rpy (Rz(yaw) Ry(pitch) Rx(roll)): links 1, 3, 7 aligned with
// the base; link 2 and 6 (rpy (pi/2, 0, pi) after an aligned parent, or (pi/2, 0, 0) after a
// frame turned by pi about z): x = -x0, y = z0, z = y0; link 4: x = x0, y = z0, z = -y0; link 5
// (rpy (-pi/2, pi, 0) after link 4): x = -x0, y = -y0, z = z0. Origins along the column: link 1
// at 0.1575 m (DH frame 1 at 0.36), link 3 at 0.5645 (frame 3 at 0.78), link 5 at 0.9645 (frame
// 5 at 1.18), link 7 at 1.261 (frame 7 at 1.306); links 2, 4, 6 coincide with frames 2, 4, 6.
// clang-format off
constexpr std::array<LinkFrameMap, kJoints> kUrdfInDh = {{
    {{{{1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}}}, {0.0, 0.2025, 0.0}},
    {{{{-1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}}}, {0.0, 0.0, 0.0}},
    {{{{1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, -1.0, 0.0}}}, {0.0, -0.2155, 0.0}},
    {{{{1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}}}, {0.0, 0.0, 0.0}},
    {{{{-1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, {0.0, -1.0, 0.0}}}, {0.0, 0.2155, 0.0}},
    {{{{-1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}}}, {0.0, 0.0, 0.0}},
    {{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}}, {0.0, 0.0, -0.045}},
}};
// clang-format on

/// A published URDF inertial carried into DH frame i: com' = R com + t, I' = R I R^T.
void carryInertial(const UrdfInertial& u, const LinkFrameMap& m, LinkDynamics& d) {
  Mat3 r;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      r(row, col) = m.rot[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    }
  }
  const Vec3 com = r * Vec3(u.com[0], u.com[1], u.com[2]) + Vec3(m.t[0], m.t[1], m.t[2]);
  const Mat3 in = r * Vec3(u.diag[0], u.diag[1], u.diag[2]).asDiagonal() * r.transpose();
  d.mass = u.mass;
  d.r = {com.x(), com.y(), com.z()};
  d.inertia = {in(0, 0), in(1, 1), in(2, 2), in(0, 1), in(1, 2), in(0, 2)};
}

}  // namespace

const std::array<LinkFrameMap, kJoints>& urdfInDh() {
  return kUrdfInDh;
}

ArmModel<kJoints> model() {
  ArmModel<kJoints> m{};
  // clang-format off
  // Joint ranges [SPEC] +-170 +-120 +-170 +-120 +-170 +-120 +-175 deg, as in [DRAKE]'s
  // <limit lower/upper> (2.96705972839 = 170 deg, ...) and [MENAG]'s ranges.
  //        a    alpha     d    offset  q_min          q_max          source
  m.dh[0] = {0.0, -kPi / 2, kD1, 0.0, -170.0 * kDeg, 170.0 * kDeg};  // [DRAKE] J1, J2 origins
  m.dh[1] = {0.0, kPi / 2,  0.0, 0.0, -120.0 * kDeg, 120.0 * kDeg};  // [DRAKE] J2, J3
  m.dh[2] = {0.0, kPi / 2,  kD3, 0.0, -170.0 * kDeg, 170.0 * kDeg};  // [DRAKE] J3, J4
  m.dh[3] = {0.0, -kPi / 2, 0.0, 0.0, -120.0 * kDeg, 120.0 * kDeg};  // [DRAKE] J4, J5
  m.dh[4] = {0.0, -kPi / 2, kD5, 0.0, -170.0 * kDeg, 170.0 * kDeg};  // [DRAKE] J5, J6
  m.dh[5] = {0.0, kPi / 2,  0.0, 0.0, -120.0 * kDeg, 120.0 * kDeg};  // [DRAKE] J6, J7
  m.dh[6] = {0.0, 0.0,      kD7, 0.0, -175.0 * kDeg, 175.0 * kDeg};  // [DRAKE] J7, ee

  // Drive train: ASSUMED, NOT PUBLISHED (KUKA gives no motor, gear or friction data).
  //  - gear G = 160 on every axis: harmonic drives of the order used in this arm class (the
  //    DLR light-weight robot the iiwa descends from); the sign is taken positive.
  //  - jm: chosen so that the reflected armature G^2 Jm (0.51 0.51 0.31 0.31 0.15 0.05 0.05
  //    kg m^2) is a fifth to a third of the link-side inertia M_ii of joints 1-4 at homeQ()
  //    and larger than that of the light wrist joints 5-7, as is usual behind high-ratio
  //    gears.
  //  - viscous B = 0.5 / G^2: reflected, G^2 B = 0.5 N m s/rad, the joint damping [DRAKE]
  //    and IFL-CAMP/iiwa_stack's iiwa_description/urdf/iiwa14.xacro (commit
  //    325f5bf60331a38df7b5c0bd6bb5dfa9e3c240c3) give every joint: a simulation value, not a
  //    measurement.
  //  - Coulomb Tc: reflected |G| Tc = 1 % of the joint's peak torque, symmetric (+-).
  //  - torque_limit: [SPEC] maximum torque per axis.
  //   Jm [kg m^2], G, B [N m s/rad], Tc+ = -Tc- [N m] (motor side), torque_limit [N m]
  constexpr double kB = 0.5 / (160.0 * 160.0);
  const double drive[kJoints][5] = {
      {2.0e-5, 160.0, kB, 0.02,   320.0},
      {2.0e-5, 160.0, kB, 0.02,   320.0},
      {1.2e-5, 160.0, kB, 0.011,  176.0},
      {1.2e-5, 160.0, kB, 0.011,  176.0},
      {0.6e-5, 160.0, kB, 0.006875, 110.0},
      {0.2e-5, 160.0, kB, 0.0025, 40.0},
      {0.2e-5, 160.0, kB, 0.0025, 40.0},
  };
  // clang-format on
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    LinkDynamics& d = m.dyn[k];
    carryInertial(kUrdfInertials[k], kUrdfInDh[k], d);
    d.jm = drive[k][0];
    d.gear = drive[k][1];
    d.viscous = drive[k][2];
    d.coulomb_pos = drive[k][3];
    d.coulomb_neg = -drive[k][3];
    d.torque_limit = drive[k][4];
  }
  return m;
}

}  // namespace gcmsc::iiwa14
