#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/arm/puma560_ik.hpp"
#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"
#include "core/assert.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// The widest door the arm reaches with its knob grasped (IK at this start pose holds within the
// joint limits; a few degrees more leave the knob out of reach).
constexpr double kMaxOpenDeg = 50.0;

class DoorEnv : public TaskEnv {
 public:
  /// T6 with the door closed: 0.42 m in front of the shoulder, level with it, T6 z forward and
  /// tilted up by tilt_deg, T6 x down (the hinge direction): gravity then closes the door.
  Transform closedT6() const {
    const double b = spec_.tilt_deg * kDeg;
    Transform t = Transform::Identity();
    t.linear().col(0) = Vec3(std::sin(b), 0.0, -std::cos(b));
    t.linear().col(1) = Vec3(0.0, 1.0, 0.0);
    t.linear().col(2) = Vec3(std::cos(b), 0.0, std::sin(b));
    t.translation() = Vec3(0.40, -0.15005, 0.05);
    return t;
  }
  /// Hinge frame in WORLD: z along the hinge axis (T6 x), origin level with the knob.
  Transform hingeWorld() const {
    return closedT6() * trans(0.0, -kDoorHingeOffset, kDoorKnobZ) * rotY(90.0 * kDeg);
  }

  explicit DoorEnv(const DoorSpec& s) : spec_(s) {}
  const char* name() const override { return "door"; }
  const char* envUnit() const override { return "deg"; }

  JointVec<6> startJoints() const override {
    return startJointsAt(hingeWorld() * rotZ(spec_.initial_open_deg * kDeg) *
                         hingeWorld().inverse() * closedT6());
  }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    const Transform h = hingeWorld();
    const Transform t6 = closedT6();
    const Transform knob_in_h = h.inverse() * t6 * trans(0.0, 0.0, kDoorKnobZ);
    std::ostringstream w;
    w << "    <body name=\"door\" " << posQuat(h) << ">\n"
      << "      <joint name=\"door_hinge\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\""
      << num(-spec_.seal_travel_deg * kDeg) << " " << num(spec_.open_limit_deg * kDeg)
      << "\" frictionloss=\"" << num(spec_.friction_nm) << "\" damping=\"" << num(spec_.damping_nms)
      << "\" armature=\"0.01\""
      << " solreflimit=\"0.01 1\" ref=\"0\"/>\n"
      << "      <inertial pos=\"0 " << num(spec_.com_radius_m) << " 0\" mass=\""
      << num(spec_.mass_kg) << "\" diaginertia=\"0.1 0.02 0.12\"/>\n"
      << "      <geom type=\"box\" size=\"0.01 0.3 0.3\" pos=\"0.03 0.3 0\" mass=\"0\""
      << " rgba=\"0.6 0.45 0.3 1\"/>\n"
      << "      <site name=\"knob\" " << posQuat(knob_in_h)
      << " size=\"0.015\"/>\n"
      // The grasped handle: a body at the gripper's pose, so that the weld's anchor is the
      // gripper origin (MuJoCo 2.2.2 puts a weld's force where body2's origin is; a far anchor
      // would show up as a spurious moment in the wrist sensor).
      << "      <body name=\"door_handle\" "
      << posQuat(h.inverse() * t6 * trans(0.0, 0.0, kSensorOffset))
      << ">\n        <inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n"
      << "      </body>\n"
      << "    </body>\n"
      << "    <body name=\"door_frame\" " << posQuat(h) << ">\n"
      << "      <geom type=\"cylinder\" size=\"0.012 0.35\" mass=\"0\" rgba=\"0.2 0.2 0.2 1\"/>\n"
      << "    </body>\n";
    s.worldbody_xml = w.str();
    // The weld is written for the closed door at the closed-door T6; the plant starts both at
    // initial_open_deg, where the same relative pose holds.
    s.equality_xml = graspWeldXml(t6, "door_handle");
    return s;
  }

  void setInitialState(MujocoSim& sim) override {
    sim.qpos()[sim.jointQposAdr(sim.jointId("door_hinge"))] = spec_.initial_open_deg * kDeg;
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    hinge_ = bindJoint(sim, "door", "door_hinge", &adr_, &dof_, error);
    return hinge_ >= 0;
  }

  void applyForces(MujocoSim& sim) override {
    const double q = sim.qpos()[adr_];
    const double v = sim.qvel()[dof_];
    double tau = 0.0;
    if (q < 0.0) tau = -spec_.seal_stiffness_nm_rad * q - spec_.seal_damping_nms_rad * v;
    if (tau < 0.0) tau = 0.0;  // the seal pushes, never pulls
    // While the runner settles the arm and biases the sensor, the door floats on its hinge with
    // its weight cancelled: it follows the gripper's settling instead of storing it in the weld
    // (and so in the bias), as a door held by nothing but the grasp would.
    if (floating_) tau += sim.qfrcBias()[dof_];
    sim.qfrcApplied()[dof_] = tau;
  }

  double env(const MujocoSim& sim) const override {
    return const_cast<MujocoSim&>(sim).qpos()[adr_] / kDeg;
  }
  void beginHold(MujocoSim& sim) override {
    (void)sim;
    floating_ = true;
  }
  void start(MujocoSim& sim) override {
    (void)sim;
    floating_ = false;
  }

 private:
  DoorSpec spec_;
  int hinge_ = -1;
  int adr_ = 0;
  int dof_ = 0;
  bool floating_ = false;
};

}  // namespace

JointVec<6> startJointsAt(const Transform& t6) {
  JointVec<6> qn;
  qn << 0.0, 45.0 * kDeg, -180.0 * kDeg, 0.0, 45.0 * kDeg, 0.0;  // Corke's qn, q3 in limits
  JointVec<6> q;
  const bool ok = puma560::ik(puma560::model(), t6, qn, q) == puma560::IkStatus::kOk;
  GCMSC_ASSERT(ok);
  return q;
}

std::unique_ptr<TaskEnv> makeDoorEnv(const DoorSpec& spec) {
  return std::make_unique<DoorEnv>(spec);
}

std::unique_ptr<TaskEnv> makeDoorSceneEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown("door", o.scene,
                      {"door_open_deg", "door_mass_kg", "door_hinge_tilt_deg",
                       "door_hinge_friction_nm", "door_hinge_damping_nms"},
                      error))
    return nullptr;
  DoorSpec d;
  const auto it = o.scene.find("door_open_deg");
  if (it != o.scene.end()) {
    if (!(it->second >= 0.0 && it->second <= kMaxOpenDeg)) {
      if (error) *error = "scene.door_open_deg: must be within 0 .. 50 deg (the arm's reach)";
      return nullptr;
    }
    d.initial_open_deg = it->second;
  }
  // The physical parameters (door.md, "Physical parameters"): ranges of a plausible small door.
  if (!sceneValueIn(o.scene, "door_mass_kg", 0.5, 10.0, "kg", &d.mass_kg, error) ||
      !sceneValueIn(o.scene, "door_hinge_tilt_deg", 0.0, 10.0, "deg", &d.tilt_deg, error) ||
      !sceneValueIn(o.scene, "door_hinge_friction_nm", 0.0, 1.0, "N m", &d.friction_nm, error) ||
      !sceneValueIn(o.scene, "door_hinge_damping_nms", 5.0, 200.0, "N m s/rad", &d.damping_nms,
                    error))
    return nullptr;
  return makeDoorEnv(d);
}

}  // namespace gcmsc::sim
