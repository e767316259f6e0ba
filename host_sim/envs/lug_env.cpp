// Grapple lug with a servoed parallel gripper (paper Sec. VIII, compliant grasp and ungrasp).
// Parameters and why: host_sim/envs/lug.md.
//
// The gripper of the common tool gets a palm pad and two fingers (ToolSpec::payload_xml): MuJoCo
// bodies on slide joints along SENSOR y, coupled by a joint equality (one rack: both fingers move
// the same amount, as a single-motor parallel gripper does), driven by a force-limited position
// servo whose target ramps closed or open from start() (the [task] gripper action; on the CAN
// path the gripper device drives it instead: driveFingers, its opening and grip force). The lug is
// a fixed block in front of the gripper; palm, fingers and lug are MuJoCo contact geoms, so the
// contact forces of a misaligned lug reach the wrist sensor through the fingers and the grasp
// compliance. [scene] keys set the misalignment and the start state.
//
// Frames, in T6 at the start posture (T6 z forward, T6 x down): the palm face is at
// kLugPalmZ along T6 z, the fingertip centre (the tasks' FORCE frame) at kLugForceZ; the fingers
// close along T6 y. env = lug centre minus gripper centre along the finger axis [mm] (the
// centring error), measured at the fingertip centre.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kLugPalmZ = 0.17;   ///< palm face along T6 z
constexpr double kLugForceZ = 0.20;  ///< fingertip centre along T6 z (trForce of the tasks)

struct LugSpec {
  // Lug: a block, its top facing the palm.
  double half_width_m = 0.015;  ///< along the finger axis (T6 y)
  double half_depth_m = 0.015;  ///< along T6 x
  double length_m = 0.08;       ///< along T6 z, from its top
  // Misalignment and start state ([scene] keys).
  double offset_m = 0.0;  ///< lug_offset_mm: lug centre along T6 y from the gripper centre
  double tilt_deg = 0.0;  ///< lug_tilt_deg: lug rotated about T6 x through the FORCE point
  double gap_m = 0.0;     ///< lug_gap_mm: palm face to lug top along T6 z
  bool closed = false;    ///< fingers_closed: start with the fingers on the lug
  // Gripper.
  double open_half_m = 0.035;  ///< finger inner faces at +-this when open
  double finger_mass_kg = 0.05;
  double travel_max_m = 0.030;  ///< closing travel of each finger (joint range)
  double speed_m_s = 0.010;     ///< target ramp
  double kp_n_m = 10000.0;      ///< finger servo
  double kd_ns_m = 50.0;
  double force_max_n = 20.0;  ///< per finger (drive force limit = grip force)
  double squeeze_m = 0.0005;  ///< fingers_closed: start this far into the lug
  // Contacts.
  double friction = 0.5;
  double grasp_damping_ns_m = 100.0;  ///< grasp compliance damping (common tool: 300)
};

class LugEnv : public TaskEnv {
 public:
  LugEnv(const LugSpec& s, const std::string& action) : spec_(s), action_(action) {}
  const char* name() const override { return "grapple_lug"; }
  const char* envUnit() const override { return "mm"; }

  /// Start T6: 0.55 m in front of the shoulder, level with it, T6 z forward, T6 x down
  /// (q5 about 48 deg, as the ORU's neighbourhood).
  static Transform startT6() {
    Transform t = Transform::Identity();
    t.linear().col(0) = Vec3(0.0, 0.0, -1.0);
    t.linear().col(1) = Vec3(0.0, 1.0, 0.0);
    t.linear().col(2) = Vec3(1.0, 0.0, 0.0);
    t.translation() = Vec3(0.55, -0.15005, 0.0);
    return t;
  }
  /// Lug frame in T6: origin at the centre of its top face, z along the lug (away from the palm).
  Transform lugInT6() const {
    return trans(0.0, spec_.offset_m, kLugForceZ) * rotX(spec_.tilt_deg * kDeg) *
           trans(0.0, 0.0, kLugPalmZ + spec_.gap_m - kLugForceZ);
  }
  /// Finger travel at which the inner faces touch the (aligned) lug.
  double contactTravel() const { return spec_.open_half_m - spec_.half_width_m; }

  JointVec<6> startJoints() const override { return startJointsAt(startT6()); }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    s.tool.c_trans_ns_m = spec_.grasp_damping_ns_m;
    const double palm = kLugPalmZ - kSensorOffset;  // SENSOR frame
    const double fl = 0.06;                         // finger length
    const std::string contact = "contype=\"2\" conaffinity=\"0\" friction=\"" +
                                num(spec_.friction) + " 0.005 0.0001\" condim=\"3\"";
    std::ostringstream p;
    p << "      <geom name=\"palm\" type=\"box\" size=\"0.025 0.03 0.005\" pos=\"0 0 "
      << num(palm - 0.005) << "\" mass=\"0\" " << contact << " rgba=\"0.25 0.25 0.3 1\"/>\n";
    const double y0 = spec_.open_half_m + 0.005;
    const char* names[2] = {"finger_a", "finger_b"};
    for (int i = 0; i < 2; ++i) {
      const double sgn = i == 0 ? 1.0 : -1.0;
      p << "      <body name=\"" << names[i] << "\" pos=\"0 " << num(sgn * y0) << " "
        << num(palm + fl / 2) << "\">\n"
        << "        <joint name=\"" << names[i] << "\" type=\"slide\" axis=\"0 " << num(-sgn)
        << " 0\" limited=\"true\" range=\"0 " << num(spec_.travel_max_m)
        << "\" armature=\"0.01\" damping=\"2\"/>\n"
        << "        <inertial pos=\"0 0 0\" mass=\"" << num(spec_.finger_mass_kg)
        << "\" diaginertia=\"2e-5 2e-5 1e-5\"/>\n"
        << "        <geom type=\"box\" size=\"0.015 0.005 " << num(fl / 2) << "\" mass=\"0\" "
        << contact << " rgba=\"0.35 0.35 0.4 1\"/>\n"
        << "      </body>\n";
    }
    s.tool.payload_xml = p.str();
    const Transform lug = startT6() * lugInT6();
    std::ostringstream w;
    w << "    <body name=\"lug\" " << posQuat(lug) << ">\n"
      << "      <geom type=\"box\" size=\"" << num(spec_.half_depth_m) << " "
      << num(spec_.half_width_m) << " " << num(spec_.length_m / 2) << "\" pos=\"0 0 "
      << num(spec_.length_m / 2) << "\" contype=\"0\" conaffinity=\"2\" friction=\""
      << num(spec_.friction) << " 0.005 0.0001\" condim=\"3\" rgba=\"0.7 0.6 0.2 1\"/>\n"
      << "      <site name=\"lug_mid\" pos=\"0 0 " << num(kLugForceZ - kLugPalmZ)
      << "\" size=\"0.005\"/>\n"
      << "    </body>\n";
    s.worldbody_xml = w.str();
    s.equality_xml =
        "    <joint name=\"finger_coupling\" joint1=\"finger_a\" joint2=\"finger_b\" "
        "polycoef=\"0 1 0 0 0\" solref=\"0.005 1\"/>\n";
    return s;
  }

  double loadMass(const ArmModel<6>& arm) const override {
    return TaskEnv::loadMass(arm) + 2.0 * spec_.finger_mass_kg;
  }
  Vec3 loadCom(const ArmModel<6>& arm) const override {
    const double mg = TaskEnv::loadMass(arm), mf = 2.0 * spec_.finger_mass_kg;
    const Vec3 fingers(0.0, 0.0, kLugPalmZ + 0.03);
    return (TaskEnv::loadCom(arm) * mg + fingers * mf) / (mg + mf);
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    const char* names[2] = {"finger_a", "finger_b"};
    for (int i = 0; i < 2; ++i) {
      const int j = sim.jointId(names[i]);
      if (j < 0) {
        if (error) *error = std::string("grapple_lug scene lacks ") + names[i];
        return false;
      }
      adr_[i] = sim.jointQposAdr(j);
      dof_[i] = sim.jointDofAdr(j);
    }
    gripper_ = sim.bodyId("gripper");
    mid_ = sim.siteId("lug_mid");
    if (gripper_ < 0 || mid_ < 0) {
      if (error) *error = "grapple_lug scene lacks the gripper body or the lug_mid site";
      return false;
    }
    return true;
  }

  void setInitialState(MujocoSim& sim) override {
    const double q = spec_.closed ? contactTravel() + spec_.squeeze_m : 0.0;
    for (int i = 0; i < 2; ++i) sim.qpos()[adr_[i]] = q;
    target_ = q;
  }

  void beginHold(MujocoSim& sim) override {
    for (int i = 0; i < 2; ++i) held_[i] = sim.qpos()[adr_[i]];
    driving_ = false;
  }
  void hold(MujocoSim& sim) override {
    for (int i = 0; i < 2; ++i) {
      sim.qpos()[adr_[i]] = held_[i];
      sim.qvel()[dof_[i]] = 0.0;
    }
  }

  void setGripper(const std::string& action) override { action_ = action; }
  bool hasFingers() const override { return true; }
  std::string gripperAction() const override { return action_; }
  double fingerWidth() const override {
    const double q = spec_.closed ? contactTravel() + spec_.squeeze_m : 0.0;
    return 2.0 * (spec_.open_half_m - q);
  }
  void fingerLimits(double* open_m, double* force_n, double* speed_m_s) const override {
    *open_m = 2.0 * spec_.open_half_m;
    *force_n = spec_.force_max_n;
    *speed_m_s = 2.0 * spec_.speed_m_s;  // both fingers move: the opening changes twice as fast
  }
  bool fingerObject(double* width_m) const override {
    *width_m = 2.0 * spec_.half_width_m;  // the lug is always between the fingers
    return true;
  }
  void driveFingers(double width_m, double force_n, bool enabled) override {
    device_ = true;
    device_on_ = enabled;
    // The device's opening as each finger's travel, pressed in by force / kp where it grips:
    // the finger servo then pushes with the device's grip force.
    device_target_ = spec_.open_half_m - 0.5 * width_m + force_n / spec_.kp_n_m;
  }

  void start(MujocoSim& sim) override {
    t0_ = sim.time();
    q0_ = sim.qpos()[adr_[0]];
    target_ = q0_;
    driving_ = true;
  }

  void applyForces(MujocoSim& sim) override {
    double f = 0.0;
    if (device_) {
      if (device_on_) {
        const double q = sim.qpos()[adr_[0]];
        const double v = sim.qvel()[dof_[0]];
        f = std::clamp(spec_.kp_n_m * (device_target_ - q) - spec_.kd_ns_m * v, -spec_.force_max_n,
                       spec_.force_max_n);
      }
    } else if (driving_) {
      const double ramp = spec_.speed_m_s * (sim.time() - t0_);
      if (action_ == "close") target_ = std::min(spec_.travel_max_m, q0_ + ramp);
      if (action_ == "open") target_ = std::max(0.0, q0_ - ramp);
      const double q = sim.qpos()[adr_[0]];
      const double v = sim.qvel()[dof_[0]];
      f = std::clamp(spec_.kp_n_m * (target_ - q) - spec_.kd_ns_m * v, -spec_.force_max_n,
                     spec_.force_max_n);
    }
    for (int i = 0; i < 2; ++i) sim.qfrcApplied()[dof_[i]] = f;
  }

  double env(const MujocoSim& sim) const override {
    const Vec3 mid = sim.sitePose(mid_).translation();
    return (sim.bodyPose(gripper_).inverse() * mid).y() * 1000.0;
  }

 private:
  LugSpec spec_;
  std::string action_;
  int adr_[2] = {0, 0};
  int dof_[2] = {0, 0};
  int gripper_ = -1, mid_ = -1;
  double held_[2] = {0.0, 0.0};
  double t0_ = 0.0, q0_ = 0.0, target_ = 0.0;
  bool driving_ = false;
  bool device_ = false;     ///< the CAN gripper drives the fingers (driveFingers)
  bool device_on_ = false;  ///< its drive is on
  double device_target_ = 0.0;
};

}  // namespace

std::unique_ptr<TaskEnv> makeLugEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown("grapple_lug", o.scene,
                      {"lug_offset_mm", "lug_tilt_deg", "lug_gap_mm", "fingers_closed"}, error)) {
    return nullptr;
  }
  LugSpec s;
  auto get = [&](const char* key, double lo, double hi, double* out) {
    const auto it = o.scene.find(key);
    if (it == o.scene.end()) return true;
    if (!(it->second >= lo && it->second <= hi)) {
      if (error) {
        *error = std::string("scene.") + key + ": must be within " + num(lo) + " .. " + num(hi);
      }
      return false;
    }
    *out = it->second;
    return true;
  };
  double off = 0.0, tilt = 0.0, gap = 0.0, closed = 0.0;
  // Limits: the open fingers clear the lug by 20 mm a side; a tilt beyond 5 deg or a gap
  // beyond 10 mm is not a compliant grasp's job.
  if (!get("lug_offset_mm", -10.0, 10.0, &off) || !get("lug_tilt_deg", -5.0, 5.0, &tilt) ||
      !get("lug_gap_mm", 0.0, 10.0, &gap) || !get("fingers_closed", 0.0, 1.0, &closed)) {
    return nullptr;
  }
  if (closed != 0.0 && closed != 1.0) {
    if (error) *error = "scene.fingers_closed: must be 0 or 1";
    return nullptr;
  }
  if (closed == 1.0 && (off != 0.0 || tilt != 0.0)) {
    if (error) *error = "scene.fingers_closed: the fingers start closed only on an aligned lug";
    return nullptr;
  }
  s.offset_m = off / 1000.0;
  s.tilt_deg = tilt;
  s.gap_m = gap / 1000.0;
  s.closed = closed == 1.0;
  return std::make_unique<LugEnv>(s, o.gripper);
}

}  // namespace gcmsc::sim
