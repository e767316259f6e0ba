// A bolt under a socket on the tool (paper Sec. VIII: bolt seating, unscrew, screw). Geometry as
// tasks/paper/bolt_*.toml state it: the socket tool along T6 z, its mouth 200 mm from T6 (TELEOP
// on the socket shaft), its top at 150 mm (FORCE, "above the socket"); the bolt axis vertical
// (WORLD Z) under the socket, so T6 z points down. The bolt is a MuJoCo body on a hinge about its
// axis with a dry friction whose break-away torque grows as the bolt is tightened (DryFriction);
// the thread couples its turn to its height (h = pitch x turn / 2 pi, kinematically: a thread is
// axially rigid). The socket meets the bolt head through a force law: a 6 mm deep hex recess
// that slips over the head only when its flats line up (hex symmetry, 60 deg); once on, it turns
// the bolt through a torsional spring, centres on it laterally and bears on the head top; off
// the hex, its rim rests on the head top. env = bolt angle [deg], + = unscrewing (counter-
// clockwise from above), 0 = tight. Parameters and why: README.md.
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "core/arm/puma560.hpp"
#include "core/arm/puma560_ik.hpp"
#include "core/assert.hpp"
#include "core/geometry/geometry.hpp"
#include "host_sim/envs/dry_friction.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct BoltSpec {
  double floor_z_m = 0.195;       ///< socket recess floor along T6 z (mouth at 0.200)
  double recess_m = 0.005;        ///< recess depth: the head is fully on at lift 0
  double head_height_m = 0.0055;  ///< M8 hex head
  double pitch_m = 0.00125;       ///< M8 coarse thread
  double run_nm = 1.5;            ///< thread + head friction of a loose bolt
  double snug_deg = 3.0;          ///< below this angle the head bears on the part ...
  double tight_nm_per_deg = 1.0;  ///< ... and the break-away torque rises by this per deg
  double stick_k_nm_rad = 500.0;  ///< DryFriction stick stiffness
  double stick_c_nms_rad = 2.0;
  double armature_kgm2 = 5e-3;  ///< bolt hinge armature (numerical, see README)
  double hex_k_nm_rad = 100.0;  ///< socket-on-hex torsional stiffness
  double hex_c_nms_rad = 0.5;
  double align_tol_deg = 2.0;    ///< the socket slips over the head within this of a flat
  double axial_k_n_m = 20000.0;  ///< socket floor on the head top / rim on the head top
  double axial_c_ns_m = 150.0;
  double lateral_k_n_m = 20000.0;  ///< recess walls centring the socket on the head
  double lateral_c_ns_m = 150.0;
  double tool_c_ns_m = 50.0;  ///< tool damping in translation (common tool: 300), see README
  double initial_angle_deg = 0.0;
  double initial_lift_m = 0.0;    ///< socket above its fully-on position at the start
  double initial_turn_deg = 0.0;  ///< socket turned from the hex flats at the start
};

/// Wraps an angle to the hex's period (60 deg), into [-30, 30) deg [rad].
double wrapHex(double a) {
  const double p = kPi / 3.0;
  return a - p * std::floor(a / p + 0.5);
}

class BoltEnv : public TaskEnv {
 public:
  /// The head's pose is computed from headRef() (world) in the force law, not read from MuJoCo.
  bool placeableAtArm() const override { return false; }
  explicit BoltEnv(const BoltSpec& s) : spec_(s) {
    friction_.k = s.stick_k_nm_rad;
    friction_.c = s.stick_c_nms_rad;
    gripper_com_ = baseScene().tool.gripper_com_m;
  }
  const char* name() const override { return "bolt"; }
  const char* envUnit() const override { return "deg"; }

  /// T6 with the socket fully on a tight bolt (angle 0): T6 z down, x = WORLD -X (q6 starts
  /// near 0, so 90 deg either way stays inside its +-266 deg).
  static Transform t6Ref() {
    Transform t = Transform::Identity();
    t.linear().col(0) = Vec3(-1.0, 0.0, 0.0);
    t.linear().col(1) = Vec3(0.0, 1.0, 0.0);
    t.linear().col(2) = Vec3(0.0, 0.0, -1.0);
    t.translation() = Vec3(0.45, -0.15005, 0.0);
    return t;
  }
  /// Head-top frame of the tight bolt in WORLD (z up along the bolt axis, x = WORLD +X).
  Transform headRef() const {
    Transform h = Transform::Identity();
    h.translation() = t6Ref() * Vec3(0.0, 0.0, spec_.floor_z_m);
    return h;
  }
  double liftOf(double angle_rad) const { return spec_.pitch_m * angle_rad / (2.0 * kPi); }

  JointVec<6> startJoints() const override {
    JointVec<6> q;
    // The socket sits on the flats of a bolt at any angle: T6 turns by the angle modulo the hex
    // period (60 deg), so q6 starts within 30 deg of its tight-bolt value.
    const double a = spec_.initial_angle_deg * kDeg;
    const Transform t6 = trans(0.0, 0.0, liftOf(a) + spec_.initial_lift_m) * headRef() *
                         rotZ(wrapHex(a) + spec_.initial_turn_deg * kDeg) * headRef().inverse() *
                         t6Ref();
    // T6 z points down, more steeply than the forearm: the no-flip branch would need q4 = 180
    // deg (beyond its 170 deg limit), so the bolt scene starts on the flipped wrist
    // (right arm, elbow up, q4 and q6 near 0, q5 near -34 deg).
    JointVec<6> qn;
    qn << 0.0, 45.0 * kDeg, -180.0 * kDeg, 0.0, -45.0 * kDeg, 0.0;
    const bool ok = puma560::ik(puma560::model(), t6, qn, q) == puma560::IkStatus::kOk;
    GCMSC_ASSERT(ok);
    return q;
  }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    s.tool.c_trans_ns_m = spec_.tool_c_ns_m;
    // The socket tool (visual): shaft from FORCE (150 mm) to the mouth (200 mm), in SENSOR.
    const double sz = spec_.floor_z_m - kSensorOffset;
    s.tool.payload_xml = "      <geom type=\"cylinder\" size=\"0.011 0.025\" pos=\"0 0 " +
                         num(sz + spec_.recess_m - 0.025) +
                         "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.7 0.7 0.75 1\"/>\n"
                         "      <site name=\"socket_floor\" pos=\"0 0 " +
                         num(sz) + "\" size=\"0.004\"/>\n";
    const Transform h = headRef();
    std::ostringstream w;
    w << "    <body name=\"bolt\" " << posQuat(h) << ">\n"
      << "      <joint name=\"bolt_turn\" type=\"hinge\" axis=\"0 0 1\" armature=\""
      << num(spec_.armature_kgm2) << "\"/>\n"
      << "      <inertial pos=\"0 0 -0.01\" mass=\"0.02\" diaginertia=\"2e-6 2e-6 5e-7\"/>\n"
      << "      <geom type=\"cylinder\" size=\"0.0075 " << num(0.5 * spec_.head_height_m)
      << "\" pos=\"0 0 " << num(-0.5 * spec_.head_height_m)
      << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.4 0.4 0.45 1\"/>\n"
      << "      <geom type=\"box\" size=\"0.0075 0.001 0.001\" pos=\"0 0 0.0005\" mass=\"0\""
      << " contype=\"0\" conaffinity=\"0\" rgba=\"0.9 0.2 0.2 1\"/>\n"
      << "    </body>\n"
      << "    <body name=\"bolt_part\" pos=\"" << num(h.translation().x()) << " "
      << num(h.translation().y()) << " " << num(h.translation().z() - spec_.head_height_m - 0.005)
      << "\">\n"
      << "      <geom type=\"box\" size=\"0.06 0.06 0.005\" mass=\"0\" contype=\"0\""
      << " conaffinity=\"0\" rgba=\"0.5 0.5 0.55 1\"/>\n"
      << "    </body>\n";
    s.worldbody_xml = w.str();
    return s;
  }

  void setInitialState(MujocoSim& sim) override {
    sim.qpos()[adr_] = spec_.initial_angle_deg * kDeg;
    friction_.reset();
    on_ = spec_.initial_lift_m < spec_.recess_m;
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    const int j = sim.jointId("bolt_turn");
    gripper_ = sim.bodyId("gripper");
    if (j < 0 || gripper_ < 0) {
      if (error) *error = "bolt scene lacks bolt_turn or the gripper";
      return false;
    }
    adr_ = sim.jointQposAdr(j);
    dof_ = sim.jointDofAdr(j);
    return true;
  }

  /// Break-away torque of the bolt at angle a [rad].
  double level(double a) const {
    const double below = spec_.snug_deg - a / kDeg;
    return spec_.run_nm + (below > 0.0 ? spec_.tight_nm_per_deg * below : 0.0);
  }

  void applyForces(MujocoSim& sim) override {
    const double a = sim.qpos()[adr_];
    const double w_bolt = sim.qvel()[dof_];
    // Head top of the bolt now (it rises with the thread), z up.
    const Transform head = trans(0.0, 0.0, liftOf(a)) * headRef() * rotZ(a);
    const Transform grip = sim.bodyPose(gripper_);
    const Transform socket = grip * trans(0.0, 0.0, spec_.floor_z_m - kSensorOffset);
    // Socket state in the head frame: lift of the floor above the head top, lateral offset,
    // turn from the flats (socket x in the head's xy plane).
    const Vec3 p = head.inverse() * socket.translation();
    const double lift = p.z();
    const Vec3 xs = head.linear().transpose() * socket.linear().col(0);
    const double turn = wrapHex(std::atan2(xs.y(), xs.x()));
    // Velocities of the socket point (for damping): finite difference of the pose per step.
    const double dt = sim.timestep();
    Vec3 v = Vec3::Zero();
    double w_sock = 0.0;
    if (have_prev_) {
      v = (p - prev_p_) / dt;
      w_sock = wrapHex(turn - prev_turn_) / dt + w_bolt;
    }
    prev_p_ = p;
    prev_turn_ = turn;
    have_prev_ = true;

    if (lift >= spec_.recess_m) {
      on_ = false;  // clear of the head
    } else if (!on_ && std::abs(turn) < spec_.align_tol_deg * kDeg &&
               lift > spec_.recess_m - 0.001) {
      on_ = true;  // the flats line up at the rim: the recess slips over the head
    }
    Vec3 f = Vec3::Zero();  // force on the socket, head frame
    double tau = 0.0;       // torque on the bolt about its axis
    if (on_) {
      if (lift < 0.0) f.z() = std::max(0.0, -spec_.axial_k_n_m * lift - spec_.axial_c_ns_m * v.z());
      f.x() = -spec_.lateral_k_n_m * p.x() - spec_.lateral_c_ns_m * v.x();
      f.y() = -spec_.lateral_k_n_m * p.y() - spec_.lateral_c_ns_m * v.y();
      tau = spec_.hex_k_nm_rad * turn + spec_.hex_c_nms_rad * (w_sock - w_bolt);
    } else if (lift < spec_.recess_m) {
      const double pen = spec_.recess_m - lift;  // rim below the head top
      f.z() = std::max(0.0, spec_.axial_k_n_m * pen - spec_.axial_c_ns_m * v.z());
    }
    // On the gripper body: force at the socket floor, as a wrench at its COM in WORLD; the
    // torque about the bolt axis acts back on the socket.
    const Vec3 fw = head.linear() * f;
    const Vec3 axis = head.linear().col(2);
    const Vec3 com = grip * gripper_com_;
    const Vec3 tw = (socket.translation() - com).cross(fw) - tau * axis;
    double* x = sim.xfrcApplied(gripper_);
    for (int i = 0; i < 3; ++i) {
      x[i] = fw(i);
      x[3 + i] = tw(i);
    }
    // On the bolt: the hex torque and the thread's friction (the axial load goes into the part).
    // (The level is taken where the thread last slipped, as for the card.)
    sim.qfrcApplied()[dof_] = tau + friction_.step(w_bolt, level(a - friction_.z), dt);
  }

  double env(const MujocoSim& sim) const override {
    return const_cast<MujocoSim&>(sim).qpos()[adr_] / kDeg;
  }
  void beginHold(MujocoSim& sim) override { held_ = sim.qpos()[adr_]; }
  void hold(MujocoSim& sim) override {
    sim.qpos()[adr_] = held_;
    sim.qvel()[dof_] = 0.0;
    friction_.reset();
  }

 private:
  BoltSpec spec_;
  DryFriction friction_;
  Vec3 gripper_com_ = Vec3::Zero();  ///< in the gripper body (SENSOR) frame
  int adr_ = 0, dof_ = 0, gripper_ = -1;
  double held_ = 0.0;
  bool on_ = false;
  bool have_prev_ = false;
  Vec3 prev_p_ = Vec3::Zero();
  double prev_turn_ = 0.0;
};

bool readKey(const EnvOptions& o, const char* key, double lo, double hi, const char* unit,
             double* out, std::string* error) {
  const auto it = o.scene.find(key);
  if (it == o.scene.end()) return true;
  if (!(it->second >= lo && it->second <= hi)) {
    if (error) {
      *error = std::string("scene.") + key + ": must be within " + num(lo) + " .. " + num(hi) +
               " " + unit;
    }
    return false;
  }
  *out = it->second;
  return true;
}

}  // namespace

std::unique_ptr<TaskEnv> makeBoltEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown("bolt", o.scene, {"bolt_angle_deg", "socket_lift_mm", "socket_turn_deg"},
                      error)) {
    return nullptr;
  }
  BoltSpec b;
  double lift_mm = 0.0;
  if (!readKey(o, "bolt_angle_deg", 0.0, 720.0, "deg", &b.initial_angle_deg, error) ||
      !readKey(o, "socket_lift_mm", 0.0, 50.0, "mm", &lift_mm, error) ||
      !readKey(o, "socket_turn_deg", -30.0, 30.0, "deg", &b.initial_turn_deg, error)) {
    return nullptr;
  }
  b.initial_lift_m = lift_mm / 1000.0;
  if (b.initial_lift_m < b.recess_m && b.initial_turn_deg != 0.0) {
    if (error) {
      *error = "scene.socket_turn_deg: must be 0 with socket_lift_mm below " +
               num(b.recess_m * 1000.0) + " mm (the socket is on the hex)";
    }
    return nullptr;
  }
  return std::make_unique<BoltEnv>(b);
}

}  // namespace gcmsc::sim
