#include "host_sim/plant/arm_mjcf.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/arm/kinematics.hpp"

namespace gcmsc::sim {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", std::abs(v) < 1e-300 ? 0.0 : v);
  return b;
}
std::string vec(const Vec3& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}
std::string quat(const Mat3& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string posQuat(const Transform& t) {
  return "pos=\"" + vec(t.translation()) + "\" quat=\"" + quat(t.linear()) + "\"";
}

/// P_i = Tz(d) Tx(a) Rx(alpha): from the joint-rotated frame to DH frame i.
Transform dhFixed(const DhLink& l) {
  Transform t = Transform::Identity();
  t.translation() = Vec3(l.a, 0.0, l.d);
  t.linear() = Eigen::AngleAxisd(l.alpha, Vec3::UnitX()).toRotationMatrix();
  return t;
}

struct PhysicalInertia {
  double mass;
  Mat3 inertia;  // link frame, about COM
  std::string note;
};

PhysicalInertia physical(const LinkDynamics& d, int index) {
  PhysicalInertia p;
  p.mass = d.mass;
  const auto& I = d.inertia;  // Ixx Iyy Izz Ixy Iyz Ixz
  p.inertia << I[0], I[3], I[5], I[3], I[1], I[4], I[5], I[4], I[2];
  if (p.mass < kMinLinkMass) {
    p.note += "link" + std::to_string(index) + ": mass " + num(d.mass) + " kg -> " +
              num(kMinLinkMass) + " kg (MuJoCo needs a positive mass). ";
    p.mass = kMinLinkMass;
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(p.inertia);
  Vec3 ev = es.eigenvalues();  // ascending
  const double deficit = ev(2) - ev(0) - ev(1);
  if (deficit > 0.0) {
    Vec3 fixed = ev + Vec3(deficit / 2, deficit / 2, 0.0);
    p.inertia = es.eigenvectors() * fixed.asDiagonal() * es.eigenvectors().transpose();
    p.note += "link" + std::to_string(index) + ": principal inertia (" + vec(ev) + ") -> (" +
              vec(fixed) + ") kg m^2 (triangle inequality A+B>=C). ";
  }
  // A tiny floor keeps every principal moment positive.
  Eigen::SelfAdjointEigenSolver<Mat3> es2(p.inertia);
  if (es2.eigenvalues()(0) < 1e-9) {
    p.inertia += Mat3::Identity() * 1e-9;
  }
  return p;
}

std::string fullInertia(const Mat3& m) {
  // MuJoCo order: M11 M22 M33 M12 M13 M23.
  return num(m(0, 0)) + " " + num(m(1, 1)) + " " + num(m(2, 2)) + " " + num(m(0, 1)) + " " +
         num(m(0, 2)) + " " + num(m(1, 2));
}

}  // namespace

template <int N>
std::vector<std::string> inertiaAdjustments(const ArmModel<N>& arm) {
  std::vector<std::string> out;
  for (int i = 0; i < N; ++i) {
    auto p = physical(arm.dyn[static_cast<std::size_t>(i)], i + 1);
    if (!p.note.empty()) out.push_back(p.note);
  }
  return out;
}

template <int N>
std::string armMjcf(const ArmModel<N>& arm, const SceneSpec& scene) {
  std::ostringstream x;
  x << "<mujoco model=\"gcmsc_arm\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << num(scene.timestep_s) << "\" gravity=\"0 0 -9.81\" integrator=\""
    << scene.integrator << "\"/>\n"
    << "  <size njmax=\"500\" nconmax=\"200\"/>\n"
    << "  <default><geom contype=\"0\" conaffinity=\"0\" rgba=\"0.7 0.7 0.75 1\"/></default>\n"
    << scene.extra_xml << "  <worldbody>\n";
  std::string indent = "    ";
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const DhLink& l = arm.dh[k];
    Transform place = i == 0 ? Transform::Identity() : dhFixed(arm.dh[k - 1]);
    place = place * Transform(Eigen::AngleAxisd(l.offset, Vec3::UnitZ()));
    const LinkDynamics& dy = arm.dyn[k];
    const PhysicalInertia pi = physical(dy, i + 1);
    const Transform fix = dhFixed(l);
    const Mat3 r = fix.linear();
    const Vec3 com = fix * Vec3(dy.r[0], dy.r[1], dy.r[2]);
    const double g2 = dy.gear * dy.gear;
    const double frictionloss = std::abs(dy.gear) * (dy.coulomb_pos - dy.coulomb_neg) / 2.0;
    x << indent << "<body name=\"link" << i + 1 << "\" " << posQuat(place) << ">\n";
    x << indent << "  <joint name=\"j" << i + 1
      << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\""
      << " range=\"" << num(l.q_min) << " " << num(l.q_max) << "\" armature=\"" << num(g2 * dy.jm)
      << "\" damping=\"" << num(g2 * dy.viscous) << "\" frictionloss=\"" << num(frictionloss)
      << "\"/>\n";
    x << indent << "  <inertial pos=\"" << vec(com) << "\" mass=\"" << num(pi.mass)
      << "\" fullinertia=\"" << fullInertia(r * pi.inertia * r.transpose()) << "\"/>\n";
    // Visual only: a capsule along the link's a and d (no collisions with the arm itself).
    const Vec3 end = fix.translation();
    if (end.norm() > 1e-6) {
      x << indent << "  <geom type=\"capsule\" size=\"0.04\" fromto=\"0 0 0 " << vec(end)
        << "\" mass=\"0\"/>\n";
    }
    x << indent << "  <site name=\"T" << i + 1 << "\" " << posQuat(fix) << " size=\"0.01\"/>\n";
    indent += "  ";
  }
  // Tool on the last link: frame TN = body * P_N.
  const Transform tn = dhFixed(arm.dh[N - 1]);
  x << indent << "<site name=\"TN\" " << posQuat(tn) << " size=\"0.012\"/>\n";
  const ToolSpec& t = scene.tool;
  if (t.present) {
    Transform s = tn * Transform(Eigen::Translation3d(0.0, 0.0, t.sensor_offset_m));
    x << indent << "<body name=\"ft_sensor\" " << posQuat(s) << ">\n"
      << indent << "  <inertial pos=\"0 0 -0.01\" mass=\"" << num(t.sensor_mass_kg)
      << "\" diaginertia=\"3e-4 3e-4 3e-4\"/>\n"
      << indent << "  <geom type=\"cylinder\" size=\"0.04 0.015\" mass=\"0\"/>\n"
      << indent << "  <site name=\"SENSOR\" size=\"0.01\"/>\n"
      << indent << "  <body name=\"gripper\">\n";
    const char* ax[3] = {"1 0 0", "0 1 0", "0 0 1"};
    const char* nm[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      x << indent << "    <joint name=\"grip_t" << nm[a] << "\" type=\"slide\" axis=\"" << ax[a]
        << "\" stiffness=\"" << num(t.k_trans_n_m) << "\" damping=\"" << num(t.c_trans_ns_m)
        << "\" armature=\"0.01\"/>\n";
    }
    for (int a = 0; a < 3; ++a) {
      x << indent << "    <joint name=\"grip_r" << nm[a] << "\" type=\"hinge\" axis=\"" << ax[a]
        << "\" stiffness=\"" << num(t.k_rot_nm_rad) << "\" damping=\"" << num(t.c_rot_nms_rad)
        << "\" armature=\"1e-4\"/>\n";
    }
    x << indent << "    <inertial pos=\"" << vec(t.gripper_com_m) << "\" mass=\""
      << num(t.gripper_mass_kg) << "\" diaginertia=\"" << vec(t.gripper_inertia) << "\"/>\n"
      << indent << "    <geom type=\"box\" size=\"0.04 0.06 0.05\" pos=\"0 0 0.065\" mass=\"0\" "
      << "rgba=\"0.3 0.3 0.35 1\"/>\n"
      << t.payload_xml << indent << "  </body>\n"
      << indent << "</body>\n";
  }
  for (int i = N - 1; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << scene.worldbody_xml << "  </worldbody>\n";
  if (!scene.equality_xml.empty()) x << "  <equality>\n" << scene.equality_xml << "  </equality>\n";
  x << "  <actuator>\n";
  for (int i = 0; i < N; ++i) {
    const double lim = arm.dyn[static_cast<std::size_t>(i)].torque_limit;
    x << "    <motor name=\"m" << i + 1 << "\" joint=\"j" << i + 1 << "\" gear=\"1\""
      << " ctrllimited=\"true\" ctrlrange=\"" << num(-lim) << " " << num(lim) << "\"/>\n";
  }
  x << "  </actuator>\n  <sensor>\n";
  if (t.present) {
    x << "    <force name=\"ft_force\" site=\"SENSOR\"/>\n"
      << "    <torque name=\"ft_torque\" site=\"SENSOR\"/>\n";
  }
  x << scene.sensor_xml << "  </sensor>\n</mujoco>\n";
  return x.str();
}

template std::string armMjcf<6>(const ArmModel<6>&, const SceneSpec&);
template std::vector<std::string> inertiaAdjustments<6>(const ArmModel<6>&);
template std::string armMjcf<7>(const ArmModel<7>&, const SceneSpec&);
template std::vector<std::string> inertiaAdjustments<7>(const ArmModel<7>&);

}  // namespace gcmsc::sim
