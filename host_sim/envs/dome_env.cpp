// Dome cleaning (paper Sec. VIII, fig 9): a polishing pad on the tool pressed onto a dome (a
// sphere with surface friction) by force control, moved by the scripted operator in two
// tangential DOFs and one about the surface normal. The pad is a flat box in the gripper
// (ToolSpec::payload_xml, so the wrist sensor measures it) whose face centre is the paper's
// TELEOP = FORCE frame, 290 mm along T6 z; the dome is a MuJoCo sphere geom. A flat face on a
// sphere touches at one point, where the sphere's normal is the pad's normal: when the pad is
// tilted from the local surface normal that point lies off the pad centre and the 20 N make a
// moment, which force control nulls by turning the pad back (the paper's mechanism).
// env = the pad's angle from the local surface normal [deg] (pad z against the sphere's radius
// through the pad centre). Parameters and why: host_sim/envs/dome.md.
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

class DomeEnv : public TaskEnv {
 public:
  explicit DomeEnv(const DomeSpec& s) : spec_(s) {}
  const char* name() const override { return "dome"; }
  const char* envUnit() const override { return "deg"; }

  /// T6 at the start: in front of the shoulder, the tool pointing forward and down, 30 deg
  /// below horizontal (straight down is beyond the IK branch's wrist range here).
  /// q = (0, 45.3, -202.8, 0, 37.5, 180) deg.
  Transform startT6() const {
    Transform t = Transform::Identity();
    t.linear() = rotY(-60.0 * kDeg).linear() * rotX(180.0 * kDeg).linear();
    t.translation() = Vec3(0.45, -0.15, -0.10);
    return t;
  }
  /// Pad face centre (TELEOP = FORCE) in WORLD at the start.
  Vec3 padStart() const { return startT6() * Vec3(0.0, 0.0, kDomePadZ); }
  /// Sphere centre: (radius + gap) beyond the pad centre along the start surface normal, which
  /// is the pad's z turned by pad_tilt_deg about T6 x.
  Vec3 domeCentre() const {
    const Vec3 n = startT6().linear() * rotX(spec_.pad_tilt_deg * kDeg).linear() * Vec3::UnitZ();
    return padStart() + (spec_.radius_m + spec_.gap_m) * n;
  }

  JointVec<6> startJoints() const override { return startJointsAt(startT6()); }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    s.tool.c_trans_ns_m = spec_.grasp_c_trans_ns_m;
    s.tool.c_rot_nms_rad = spec_.grasp_c_rot_nms_rad;
    s.tool.k_trans_n_m = spec_.grasp_k_trans_n_m;
    s.tool.k_rot_nm_rad = spec_.grasp_k_rot_nm_rad;
    // Contact softness as stiffness and damping (MuJoCo's negative solref): the foam pad.
    const std::string contact = "condim=\"3\" friction=\"" + num(spec_.friction) +
                                " 0.005 0.0001\" solref=\"" + num(-spec_.pad_stiffness_n_m) + " " +
                                num(-spec_.pad_damping_ns_m) + "\" solimp=\"0.99 0.99 0.001\"";
    // The pad in the gripper (SENSOR frame): face at kDomePadZ - kSensorOffset along z.
    const double face = kDomePadZ - kSensorOffset;
    std::ostringstream p;
    p << "      <geom name=\"pad\" type=\"box\" size=\"" << num(spec_.pad_half_m) << " "
      << num(spec_.pad_half_m) << " " << num(spec_.pad_half_thick_m) << "\" pos=\"0 0 "
      << num(face - spec_.pad_half_thick_m) << "\" mass=\"" << num(spec_.pad_mass_kg)
      << "\" contype=\"4\" conaffinity=\"0\" " << contact << " rgba=\"0.9 0.9 0.3 1\"/>\n"
      << "      <geom type=\"cylinder\" size=\"0.012 " << num((face - 0.12) / 2) << "\" pos=\"0 0 "
      << num(0.12 + (face - 0.12) / 2) << "\" mass=\"0\" rgba=\"0.4 0.4 0.4 1\"/>\n";
    s.tool.payload_xml = p.str();
    const Vec3 c = domeCentre();
    std::ostringstream w;
    w << "    <body name=\"dome\" pos=\"" << num(c.x()) << " " << num(c.y()) << " " << num(c.z())
      << "\">\n      <geom name=\"dome\" type=\"sphere\" size=\"" << num(spec_.radius_m)
      << "\" contype=\"0\" conaffinity=\"4\" " << contact
      << " rgba=\"0.6 0.8 0.9 0.6\"/>\n    </body>\n";
    s.worldbody_xml = w.str();
    return s;
  }

  double loadMass(const ArmModel<6>& arm) const override {
    return TaskEnv::loadMass(arm) + spec_.pad_mass_kg;
  }
  Vec3 loadCom(const ArmModel<6>& arm) const override {
    const double mg = TaskEnv::loadMass(arm);
    const Vec3 pad(0.0, 0.0, kDomePadZ - spec_.pad_half_thick_m);
    return (TaskEnv::loadCom(arm) * mg + pad * spec_.pad_mass_kg) / (mg + spec_.pad_mass_kg);
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    sensor_site_ = sim.siteId("SENSOR");
    gripper_ = sim.bodyId("gripper");
    if (sensor_site_ < 0 || gripper_ < 0) {
      if (error) *error = "dome scene lacks the SENSOR site or the gripper body";
      return false;
    }
    centre_ = domeCentre();
    return true;
  }

  /// Angle between the pad's normal (gripper z) and the dome's radius through the pad centre.
  double env(const MujocoSim& sim) const override {
    const Transform g = sim.bodyPose(gripper_);
    const Vec3 pad = g * Vec3(0.0, 0.0, kDomePadZ - kSensorOffset);
    const Vec3 radial = (centre_ - pad).normalized();
    const Vec3 z = g.linear().col(2);
    return std::atan2(z.cross(radial).norm(), z.dot(radial)) / kDeg;
  }

 private:
  DomeSpec spec_;
  int sensor_site_ = -1;
  int gripper_ = -1;
  Vec3 centre_ = Vec3::Zero();
};

}  // namespace

std::unique_ptr<TaskEnv> makeDomeEnvFromSpec(const DomeSpec& spec) {
  return std::make_unique<DomeEnv>(spec);
}

std::unique_ptr<TaskEnv> makeDomeEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown("dome", o.scene, {"pad_tilt_deg", "gap_mm"}, error)) return nullptr;
  DomeSpec d;
  auto it = o.scene.find("pad_tilt_deg");
  if (it != o.scene.end()) {
    if (!(it->second >= -10.0 && it->second <= 10.0)) {
      if (error) *error = "scene.pad_tilt_deg: must be within -10 .. 10 deg";
      return nullptr;
    }
    d.pad_tilt_deg = it->second;
  }
  it = o.scene.find("gap_mm");
  if (it != o.scene.end()) {
    if (!(it->second >= 0.0 && it->second <= 20.0)) {
      if (error) *error = "scene.gap_mm: must be within 0 .. 20 mm";
      return nullptr;
    }
    d.gap_m = it->second / 1000.0;
  }
  return makeDomeEnvFromSpec(d);
}

}  // namespace gcmsc::sim
