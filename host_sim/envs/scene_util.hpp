// Small MJCF text helpers shared by the scenes (host code).
#pragma once

#include <cstdio>
#include <string>

#include "core/eigen.hpp"
#include "host_sim/plant/arm_mjcf.hpp"
#include "host_sim/plant/mujoco_sim.hpp"

namespace gcmsc::sim {

inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.15g", v);
  return b;
}
inline std::string quatText(const Mat3& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
inline std::string posQuat(const Transform& t) {
  const Vec3 p = t.translation();
  return "pos=\"" + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\" quat=\"" +
         quatText(t.linear()) + "\"";
}
/// relpose text of a weld: pose of body2 (b2, world) in body1's frame (b1, world).
inline std::string relPose(const Transform& b1, const Transform& b2) {
  const Transform r = b1.inverse() * b2;
  const Vec3 p = r.translation();
  return num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + " " + quatText(r.linear());
}
/// The common scene: the paper's tool (sensor at kSensorOffset on T6, compliant grasp).
SceneSpec baseScene();
/// The equality XML of the grasp: a weld between the gripper and handle_body, written with T6 at
/// t6 and the handle where the gripper holds it then (the plant starts both where the same
/// relative pose holds).
std::string graspWeldXml(const Transform& t6, const char* handle_body);
/// A scene's joint: its qpos and dof addresses into *qpos_adr and *dof_adr and its id as the
/// result; -1 with *error = "<scene> scene lacks <joint>" when the model has no such joint.
int bindJoint(MujocoSim& sim, const char* scene, const char* joint, int* qpos_adr, int* dof_adr,
              std::string* error);

}  // namespace gcmsc::sim
