// ORU (orbital replacement unit) with its pin in a passive connector (paper Sec. VIII, figs 2
// and 3). Parameters and why: host_sim/envs/oru.md.
//
// Geometry: the arm holds the ORU in front of it with T6 z horizontal, pointing forward (world
// +x), T6 x down; the ORU extends beyond the gripper, its pin at the far end, kOruPinZ along T6 z
// (where the task files' trForce puts the FORCE frame); the passive connector is a horizontal
// bore in front of it. Removal pulls the ORU back towards the arm, along -T6 z (the core's
// convention: a +15 N setpoint along FORCE Z moves NOM along -Z);
// insertion pushes it forward. env = ORU travel [mm] out of the connector along the pull
// direction, 0 = seated.
//
// The ORU is rigidly grasped: a body inside the gripper (ToolSpec::payload_xml, so the wrist
// sensor measures its weight and everything acting on it, with no weld in between; the common
// grasp compliance sits between the sensor and the gripper). The passive connector is a force
// law applied at the pin tip (xfrc_applied, applyForces), active while the pin is in the bore
// (travel < pin length): lateral and tilt springs (the bore guides the pin), axial stick-slip
// friction (the holding friction until the pin breaks free, then sliding friction), and the
// seat (a stiff spring below travel 0). The bore's axis is the pin's axis when the primitive
// starts (start()): the connector carries nothing at the start, so the ORU's whole weight is on
// the sensor when the runner biases it, as massProp expects.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kOruPinZ = 0.40;  ///< pin tip along T6 z (tasks' trForce: 400 mm along T6 Z)

struct OruSpec {
  // The paper's load (Sec. VIII): 4.87 kg at (-90.3, -4.5, 336.6) mm relative to T6.
  double mass_kg = 4.87;
  Vec3 com_t6_m = Vec3(-0.0903, -0.0045, 0.3366);
  Vec3 inertia = Vec3(0.041, 0.051, 0.037);  ///< 240 x 180 x 260 mm box [kg m^2]
  double pin_length_m = 0.030;               ///< engagement: the pin is in the bore below this
  double hold_n = 10.0;                      ///< holding (break-free) friction of the seated pin
  double slide_n = 3.0;                      ///< sliding friction of the pin in the bore
  double seated_m = 0.001;                   ///< the latch holds within this of the seat
  double bristle_n_m = 50000.0;              ///< stiffness of the stuck friction contact
  double bristle_ns_m = 200.0;
  double lateral_n_m = 50000.0;  ///< bore guiding the pin, per lateral axis
  double lateral_ns_m = 300.0;
  double tilt_nm_rad = 100.0;  ///< bore resisting a tilt (and the key a twist), per axis
  double tilt_nms_rad = 1.0;
  double seat_n_m = 100000.0;  ///< seat (bottom of the bore)
  double seat_ns_m = 500.0;
  /// Grasp compliance damping (ToolSpec default 300 N s/m). With the heavy ORU hanging on the
  /// compliance, the compliance is what the arm pushes against within a 10 ms cycle, and its
  /// damping feeds the cycle's velocity back as force: gain x damping / period = 0.02 mm/N x
  /// 300 N s/m / 10 ms = 0.6, and the 400 mm FORCE lever adds the rotational loop's share, so the
  /// 10 ms run locked into a period-2 limit cycle (+-15 N along T6 x, sampled in phase as a
  /// steady 14 N). Measured rms of the cycle-to-cycle change of Fx after the pin is out
  /// (1 ms run: 1.0 N): 300 -> 18 N, 100 -> 12 N, 50 -> 1.7 N, 30 -> 1.5 N.
  double grasp_damping_ns_m = 50.0;
  double handover_s = 0.25;  ///< settle: the ORU's weight passes to the gripper (see above)
  /// Settle before the sensor bias (TaskEnv::settleSeconds; the runner's default is 0.5 s):
  /// after the weight hand-over the heavy ORU on the grasp compliance and the servoed arm ring
  /// slowly and lightly damped, and the bias (the settle's last 40 % averaged) took in part of
  /// it. Error left along T6 x at rest (a position-controlled probe move, --direct): 0.5 s
  /// -1.06 N, 0.8 s +0.38 N, 1.0 s -0.27 N, 1.5 s -0.08 N. Force control follows such an error:
  /// with 0.5 s the free pull drifted 13 mm down over 160 mm (1.5 s: 2.9 mm).
  double settle_s = 1.5;
  double start_travel_m = 0.0;  ///< [scene] oru_travel_mm
};

class OruEnv : public TaskEnv {
 public:
  explicit OruEnv(const OruSpec& s) : spec_(s) {}
  const char* name() const override { return "oru"; }
  const char* envUnit() const override { return "mm"; }
  double settleSeconds() const override { return spec_.settle_s; }

  /// T6 with the ORU seated: 0.6 m in front of the shoulder, level with it, T6 z forward, T6 x
  /// down: q = (0, 46, -179, 0, 43, 0) deg, and the 160 mm pull stays reachable with q5 far from
  /// the wrist singularity (a tool-down posture put q5 within 10 deg of it).
  static Transform seatedT6() {
    Transform t = Transform::Identity();
    t.linear().col(0) = Vec3(0.0, 0.0, -1.0);
    t.linear().col(1) = Vec3(0.0, 1.0, 0.0);
    t.linear().col(2) = Vec3(1.0, 0.0, 0.0);
    t.translation() = Vec3(0.60, -0.15005, 0.0);
    return t;
  }
  /// Connector frame (world): at the seated pin tip, axes of T6 (z forward, into the bore).
  static Transform connector() { return seatedT6() * trans(0.0, 0.0, kOruPinZ); }
  Transform startT6() const { return seatedT6() * trans(0.0, 0.0, -spec_.start_travel_m); }

  JointVec<6> startJoints() const override { return startJointsAt(startT6()); }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    s.tool.c_trans_ns_m = spec_.grasp_damping_ns_m;
    // ORU frame = SENSOR frame (the gripper's), T6 axes; COM and pin tip from T6 values.
    const Vec3 com = spec_.com_t6_m - Vec3(0.0, 0.0, kSensorOffset);
    const double tip = kOruPinZ - kSensorOffset;
    std::ostringstream p;
    p << "      <body name=\"oru\">\n"
      << "        <inertial pos=\"" << num(com.x()) << " " << num(com.y()) << " " << num(com.z())
      << "\" mass=\"" << num(spec_.mass_kg) << "\" diaginertia=\"" << num(spec_.inertia.x()) << " "
      << num(spec_.inertia.y()) << " " << num(spec_.inertia.z()) << "\"/>\n"
      << "        <geom type=\"box\" size=\"0.12 0.09 0.12\" pos=\"-0.09 0 " << num(tip - 0.15)
      << "\" mass=\"0\" rgba=\"0.8 0.75 0.5 1\"/>\n"
      << "        <geom type=\"cylinder\" size=\"0.01 0.015\" pos=\"0 0 " << num(tip - 0.015)
      << "\" mass=\"0\" rgba=\"0.5 0.5 0.5 1\"/>\n"
      << "        <site name=\"oru_pin\" pos=\"0 0 " << num(tip) << "\" size=\"0.008\"/>\n"
      << "      </body>\n";
    s.tool.payload_xml = p.str();
    std::ostringstream w;
    w << "    <body name=\"connector\" " << posQuat(connector()) << ">\n"
      << "      <geom type=\"cylinder\" size=\"0.03 0.02\" pos=\"0 0 0.02\" mass=\"0\""
      << " rgba=\"0.2 0.2 0.2 1\"/>\n"
      << "    </body>\n";
    s.worldbody_xml = w.str();
    return s;
  }

  double loadMass(const ArmModel<6>& arm) const override {
    return TaskEnv::loadMass(arm) + spec_.mass_kg;
  }
  Vec3 loadCom(const ArmModel<6>& arm) const override {
    const double mg = TaskEnv::loadMass(arm);
    return (TaskEnv::loadCom(arm) * mg + spec_.com_t6_m * spec_.mass_kg) / (mg + spec_.mass_kg);
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    body_ = sim.bodyId("oru");
    pin_ = sim.siteId("oru_pin");
    if (body_ < 0 || pin_ < 0) {
      if (error) *error = "oru scene lacks the oru body or its oru_pin site";
      return false;
    }
    com_local_ = spec_.com_t6_m - Vec3(0.0, 0.0, kSensorOffset);
    return true;
  }

  /// The settle: the connector is slack, the ORU hangs on the gripper (see the top).
  void beginHold(MujocoSim& sim) override {
    (void)sim;
    engaged_ = false;
  }

  void start(MujocoSim& sim) override {
    // Later primitives on the same plant (a remote site's sequence: removal, move, insertion)
    // find the connector where the first one engaged it, with its friction state.
    if (engaged_) return;
    // The bore is where the pin is now (connector frame C: z into the bore).
    const Transform pin = sim.sitePose(pin_);
    rest_ = pin;
    anchor_ = spec_.start_travel_m;
    prev_s_ = spec_.start_travel_m;
    prev_e_ = Vec3::Zero();
    prev_t_ = sim.time();
    latched_ = spec_.start_travel_m <= spec_.seated_m;
    engaged_ = true;
  }

  /// Pin tip relative to the rest pose, in the rest frame: travel s (out = -z), lateral e,
  /// small rotation theta.
  void pinState(const MujocoSim& sim, double& s, Vec3& e, Vec3& theta) const {
    const Transform pin = sim.sitePose(pin_);
    const Transform rel = rest_.inverse() * pin;
    e = rel.translation();
    s = spec_.start_travel_m - e.z();
    theta = rotationVector(rel.linear());
  }

  void applyForces(MujocoSim& sim) override {
    double* x = sim.xfrcApplied(body_);
    for (int i = 0; i < 6; ++i) x[i] = 0.0;
    if (!engaged_) {
      // Settle: the ORU's weight is handed over to the gripper smoothly (a support at its COM
      // fading out over handover_s), so that the compliant grasp does not ring into the F/T
      // sensor's 20 N m range (a sudden load overshoots to about 30 N m).
      const double u = std::min(1.0, sim.time() / spec_.handover_s);
      const double w = 1.0 - u * u * (3.0 - 2.0 * u);
      x[2] = w * spec_.mass_kg * 9.81;
      return;
    }
    double s;
    Vec3 e, th;
    pinState(sim, s, e, th);
    const double dt = sim.time() - prev_t_;
    const double sd = dt > 0.0 ? (s - prev_s_) / dt : 0.0;
    const Vec3 ed = dt > 0.0 ? Vec3((e - prev_e_) / dt) : Vec3::Zero();
    const Vec3 thd = dt > 0.0 ? Vec3((th - prev_th_) / dt) : Vec3::Zero();
    prev_s_ = s;
    prev_e_ = e;
    prev_th_ = th;
    prev_t_ = sim.time();
    Vec3 f = Vec3::Zero(), m = Vec3::Zero();  // on the ORU at the pin tip, rest frame
    if (s < spec_.pin_length_m) {
      f.x() = -spec_.lateral_n_m * e.x() - spec_.lateral_ns_m * ed.x();
      f.y() = -spec_.lateral_n_m * e.y() - spec_.lateral_ns_m * ed.y();
      m = -spec_.tilt_nm_rad * th - spec_.tilt_nms_rad * thd;
      // Axial stick-slip friction: a stiff contact spring to an anchor that slips when the
      // spring force exceeds the friction level (holding while latched, then sliding).
      const double lim = latched_ ? spec_.hold_n : spec_.slide_n;
      double stretch = s - anchor_;
      if (std::abs(stretch) * spec_.bristle_n_m > lim) {
        anchor_ = s - std::copysign(lim / spec_.bristle_n_m, stretch);
        stretch = s - anchor_;
        if (latched_ && s > spec_.seated_m) latched_ = false;  // broken free
      }
      double fa = std::clamp(-spec_.bristle_n_m * stretch - spec_.bristle_ns_m * sd, -lim, lim);
      if (s < 0.0) fa += std::max(0.0, -spec_.seat_n_m * s - spec_.seat_ns_m * sd);
      f.z() = -fa;  // travel is along -z
    } else {
      anchor_ = s;  // out of the bore: the friction contact follows the pin
    }
    const Mat3 r = rest_.linear();
    const Vec3 fw = r * f;
    const Vec3 tip = sim.sitePose(pin_).translation();
    const Vec3 com = sim.bodyPose(body_) * com_local_;
    const Vec3 mw = r * m + (tip - com).cross(fw);
    for (int i = 0; i < 3; ++i) {
      x[i] = fw(i);
      x[3 + i] = mw(i);
    }
  }

  double env(const MujocoSim& sim) const override {
    if (!engaged_) return spec_.start_travel_m * 1000.0;
    double s;
    Vec3 e, th;
    pinState(sim, s, e, th);
    return s * 1000.0;
  }

 private:
  OruSpec spec_;
  int body_ = -1;
  int pin_ = -1;
  Vec3 com_local_ = Vec3::Zero();
  Transform rest_ = Transform::Identity();  ///< pin tip pose at the start (the bore)
  double anchor_ = 0.0;
  double prev_s_ = 0.0, prev_t_ = 0.0;
  Vec3 prev_e_ = Vec3::Zero(), prev_th_ = Vec3::Zero();
  bool latched_ = false;
  bool engaged_ = false;
};

}  // namespace

std::unique_ptr<TaskEnv> makeOruEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown(
          "oru", o.scene,
          {"oru_travel_mm", "oru_mass_kg", "oru_hold_friction_n", "oru_slide_friction_n"}, error))
    return nullptr;
  OruSpec s;
  const auto it = o.scene.find("oru_travel_mm");
  if (it != o.scene.end()) {
    if (!(it->second >= 0.0 && it->second <= 100.0)) {
      if (error) *error = "scene.oru_travel_mm: must be within 0 .. 100 mm";
      return nullptr;
    }
    s.start_travel_m = it->second / 1000.0;
  }
  // The physical parameters (oru.md, "Physical parameters").
  if (!sceneValueIn(o.scene, "oru_mass_kg", 1.0, 10.0, "kg", &s.mass_kg, error) ||
      !sceneValueIn(o.scene, "oru_hold_friction_n", 0.0, 40.0, "N", &s.hold_n, error) ||
      !sceneValueIn(o.scene, "oru_slide_friction_n", 0.0, 40.0, "N", &s.slide_n, error))
    return nullptr;
  if (s.slide_n > s.hold_n) {
    if (error)
      *error =
          "scene.oru_slide_friction_n: must not exceed the holding friction "
          "(scene.oru_hold_friction_n)";
    return nullptr;
  }
  return std::make_unique<OruEnv>(s);
}

}  // namespace gcmsc::sim
