// The independent oracle: an Orocos KDL chain built from the same ArmModel parameters, and
// conversions between KDL and Eigen types. KDL computes kinematics and dynamics with its own
// code (spatial algebra, segment tip frames), so agreement to 1e-9 checks our RNE, FK and
// Jacobian, and also our reading of the parameter conventions (DH order, COM, inertia order).
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <random>

#include "core/arm/arm_model.hpp"

namespace gcmsc::oracle {

/// One KDL segment per DH link: Rz(q) * DH(a, alpha, d, offset), the inertia in the segment's
/// tip frame (= DH frame i), its COM as the reference-to-cog vector and its COM inertia.
/// Note KDL's RotationalInertia argument order (Ixx Iyy Izz Ixy Ixz Iyz) differs from
/// LinkDynamics (Ixx Iyy Izz Ixy Iyz Ixz).
template <int N>
KDL::Chain kdlChain(const ArmModel<N>& arm) {
  KDL::Chain chain;
  for (int i = 0; i < N; ++i) {
    const auto& l = arm.dh[static_cast<std::size_t>(i)];
    const auto& d = arm.dyn[static_cast<std::size_t>(i)];
    const auto& in = d.inertia;
    const KDL::RigidBodyInertia inertia(
        d.mass, KDL::Vector(d.r[0], d.r[1], d.r[2]),
        KDL::RotationalInertia(in[0], in[1], in[2], in[3], in[5], in[4]));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(l.a, l.alpha, l.d, l.offset), inertia));
  }
  return chain;
}

template <int N>
KDL::JntArray toKdl(const JointVec<N>& q) {
  KDL::JntArray a(N);
  for (int i = 0; i < N; ++i) {
    a(static_cast<unsigned>(i)) = q(i);
  }
  return a;
}

inline Eigen::Matrix4d fromKdl(const KDL::Frame& f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      m(r, c) = f.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    }
    m(r, 3) = f.p(static_cast<unsigned>(r));
  }
  return m;
}

template <int N>
Jacobian<N> fromKdl(const KDL::Jacobian& j) {
  Jacobian<N> m;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < N; ++c) {
      m(r, c) = j(static_cast<unsigned>(r), static_cast<unsigned>(c));
    }
  }
  return m;
}

template <int N>
JointVec<N> fromKdl(const KDL::JntArray& a) {
  JointVec<N> v;
  for (int i = 0; i < N; ++i) {
    v(i) = a(static_cast<unsigned>(i));
  }
  return v;
}

template <int N>
Eigen::Matrix<double, N, N> fromKdl(const KDL::JntSpaceInertiaMatrix& m) {
  Eigen::Matrix<double, N, N> e;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) {
      e(r, c) = m(static_cast<unsigned>(r), static_cast<unsigned>(c));
    }
  }
  return e;
}

/// Uniform random joint vector in [lo, hi]^N.
template <int N>
JointVec<N> randomJoints(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  JointVec<N> q;
  for (int i = 0; i < N; ++i) {
    q(i) = u(rng);
  }
  return q;
}

/// Uniform random joint vector inside the arm's joint limits (each q_i in [q_min, q_max]).
template <int N>
JointVec<N> randomWithinLimits(std::mt19937& rng, const ArmModel<N>& arm) {
  JointVec<N> q;
  for (int i = 0; i < N; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    q(i) = std::uniform_real_distribution<double>(l.q_min, l.q_max)(rng);
  }
  return q;
}

/// A random arm that exercises every parameter the PUMA 560 leaves at zero: non-zero a, d and
/// offsets on every link, arbitrary twists, COM off every axis and a full COM inertia tensor
/// (a random rotation of positive principal moments that satisfy the triangle inequality).
template <int N>
ArmModel<N> randomArm(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.05, 1.0);
  ArmModel<N> arm{};
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    arm.dh[k] = {0.5 * u(rng), 3.0 * u(rng), 0.4 * u(rng), 0.5 * u(rng), -3.0, 3.0};
    LinkDynamics& d = arm.dyn[k];
    d.mass = 10.0 * pos(rng);
    d.r = {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
    const double p1 = pos(rng), p2 = pos(rng);
    const double p3 = std::abs(p1 - p2) + (p1 + p2 - std::abs(p1 - p2)) * 0.5 * (1.0 + u(rng));
    const Eigen::Matrix3d rot =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Matrix3d ic = rot * Eigen::Vector3d(p1, p2, p3).asDiagonal() * rot.transpose();
    d.inertia = {ic(0, 0), ic(1, 1), ic(2, 2), ic(0, 1), ic(1, 2), ic(0, 2)};
    d.jm = 1e-4 * pos(rng);
    d.gear = 100.0 * u(rng);
    d.viscous = 1e-3 * pos(rng);
    d.coulomb_pos = 0.1 * pos(rng);
    d.coulomb_neg = -0.1 * pos(rng);
    d.torque_limit = 100.0;
  }
  return arm;
}

}  // namespace gcmsc::oracle
