// Electronics card in a chassis slot with a backplane connector (paper Sec. VIII, figs 4, 6-8).
// Geometry as tasks/paper/card_*.toml state it: the gripper holds the card's front edge, the
// card's centre (FORCE, TELEOP) 250 mm along T6 z, the slot along T6 z = WORLD +X. The card is a
// body on one slide joint along the slot (the guides hold it laterally and in orientation; the
// grasp compliance of the common tool takes up any misfit), welded to the gripper. Forces along
// the slot: dry friction in the guides plus the connector's pin friction and seating detent
// (DryFriction with a level that depends on the insertion depth), and the backplane as a hard
// stop at the seated depth. env = insertion depth [mm]. Parameters and why: README.md.
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "core/geometry/geometry.hpp"
#include "host_sim/envs/dry_friction.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

struct CardSpec {
  double card_mass_kg = 0.15;   ///< a 100 x 160 mm card with parts
  double grip_z_m = 0.20;       ///< front edge (grasped) along T6 z
  double depth_m = 0.10;        ///< card depth along the slot: centre at 250 mm, leading edge 300
  double slot_m = 0.10;         ///< guide length: seated depth (leading edge on the backplane)
  double pins_m = 0.006;        ///< connector engagement: pins touch at slot - pins
  double detent_m = 0.001;      ///< last part of the engagement: the seating detent
  double guide_n = 0.8;         ///< sliding friction in the guides
  double pins_start_n = 25.0;   ///< connector friction where the pins touch
  double pins_end_n = 40.0;     ///< ... where the detent begins (more contacts engaged)
  double detent_n = 55.0;       ///< connector friction in the detent (seating / break-free)
  double stick_k_n_m = 2.0e5;   ///< DryFriction stick stiffness
  double stick_c_ns_m = 300.0;  ///< DryFriction stick damping
  double armature_kg = 0.3;     ///< slide armature (numerical: keeps the stick spring stable)
  /// Play of the card in its guides (clearance plus the board's flex), about the card's centre:
  /// spring-dampers across the slot and in rotation.
  double play_k_n_m = 5000.0;  ///< across the slot (T6 x, y)
  double play_c_ns_m = 30.0;
  double play_k_nm_rad = 20.0;  ///< rotations (T6 x, y, z)
  double play_c_nms_rad = 0.08;
  double grip_c_ns_m = 50.0;  ///< grasp damping in translation (common tool: 300), see README
  double initial_depth_m = 0.01;
};

/// T6 with the card at depth 0 (leading edge at the guide entrance): T6 x down, z = WORLD +X.
/// At the seated depth T6 is at (520, -150.05, 50) mm in BASE (see README.md).
Transform t6AtDepthZero(const CardSpec& s) {
  Transform t = Transform::Identity();
  t.linear().col(0) = Vec3(0.0, 0.0, -1.0);
  t.linear().col(1) = Vec3(0.0, 1.0, 0.0);
  t.linear().col(2) = Vec3(1.0, 0.0, 0.0);
  t.translation() = Vec3(0.52 - s.slot_m, -0.15005, 0.05);
  return t;
}

class CardEnv : public TaskEnv {
 public:
  explicit CardEnv(const CardSpec& s) : spec_(s) {
    friction_.k = s.stick_k_n_m;
    friction_.c = s.stick_c_ns_m;
  }
  const char* name() const override { return "card"; }
  const char* envUnit() const override { return "mm"; }

  JointVec<6> startJoints() const override {
    return startJointsAt(trans(spec_.initial_depth_m, 0.0, 0.0) * t6AtDepthZero(spec_));
  }

  SceneSpec scene(const ArmModel<6>& arm) const override {
    (void)arm;
    SceneSpec s = baseScene();
    s.tool.c_trans_ns_m = spec_.grip_c_ns_m;
    const Transform t6 = t6AtDepthZero(spec_);
    const double lead = spec_.grip_z_m + spec_.depth_m;  // leading edge along T6 z
    std::ostringstream w;
    // The card body moves with the slide (qpos = depth [m]); its frame is T6 at depth 0.
    w << "    <body name=\"card\" " << posQuat(t6) << ">\n"
      << "      <joint name=\"card_slide\" type=\"slide\" axis=\"0 0 1\" limited=\"true\" range=\""
      << num(0.0) << " " << num(spec_.slot_m) << "\" armature=\"" << num(spec_.armature_kg)
      << "\" solreflimit=\"0.004 1\"/>\n";
    const char* ax[3] = {"1 0 0", "0 1 0", "0 0 1"};
    const std::string centre = "0 0 " + num(spec_.grip_z_m + 0.5 * spec_.depth_m);
    for (int a = 0; a < 2; ++a) {
      w << "      <joint name=\"card_play_t" << a << "\" type=\"slide\" axis=\"" << ax[a]
        << "\" stiffness=\"" << num(spec_.play_k_n_m) << "\" damping=\"" << num(spec_.play_c_ns_m)
        << "\"/>\n";
    }
    for (int a = 0; a < 3; ++a) {
      w << "      <joint name=\"card_play_r" << a << "\" type=\"hinge\" pos=\"" << centre
        << "\" axis=\"" << ax[a] << "\" stiffness=\"" << num(spec_.play_k_nm_rad) << "\" damping=\""
        << num(spec_.play_c_nms_rad) << "\"/>\n";
    }
    w << "      <inertial pos=\"0 0 " << num(spec_.grip_z_m + 0.5 * spec_.depth_m) << "\" mass=\""
      << num(spec_.card_mass_kg) << "\" diaginertia=\"1.25e-4 4.45e-4 3.2e-4\"/>\n"
      << "      <geom type=\"box\" size=\"0.08 0.0008 " << num(0.5 * spec_.depth_m)
      << "\" pos=\"0 0 " << num(spec_.grip_z_m + 0.5 * spec_.depth_m)
      << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.1 0.5 0.2 1\"/>\n"
      << "      <site name=\"card_edge\" pos=\"0 0 " << num(lead)
      << "\" size=\"0.005\"/>\n"
      // The grasped handle at the gripper's pose (see the door: a weld's force acts at body2's
      // origin, so the anchor must be at the gripper).
      << "      <body name=\"card_handle\" pos=\"0 0 " << num(kSensorOffset) << "\">\n"
      << "        <inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n"
      << "      </body>\n"
      << "    </body>\n";
    // The chassis (visual only): guides from the entrance (leading edge at depth 0) to the
    // backplane at the seated depth.
    const Transform entrance = t6 * trans(0.0, 0.0, lead + 0.5 * spec_.slot_m);
    const Transform backplane = t6 * trans(0.0, 0.0, lead + spec_.slot_m + 0.005);
    w << "    <body name=\"chassis\" " << posQuat(entrance) << ">\n"
      << "      <geom type=\"box\" size=\"0.085 0.004 " << num(0.5 * spec_.slot_m)
      << "\" pos=\"0 0.006 0\" mass=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.5 0.5 0.55 "
         "1\"/>\n"
      << "      <geom type=\"box\" size=\"0.085 0.004 " << num(0.5 * spec_.slot_m)
      << "\" pos=\"0 -0.006 0\" mass=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.5 0.5 0.55 "
         "1\"/>\n"
      << "    </body>\n"
      << "    <body name=\"backplane\" " << posQuat(backplane) << ">\n"
      << "      <geom type=\"box\" size=\"0.1 0.1 0.005\" mass=\"0\" contype=\"0\" "
         "conaffinity=\"0\""
      << " rgba=\"0.3 0.25 0.2 1\"/>\n"
      << "    </body>\n";
    s.worldbody_xml = w.str();
    // Written at depth 0 with T6 there; the plant starts card and arm at initial_depth, where the
    // same relative pose holds.
    s.equality_xml = graspWeldXml(t6, "card_handle");
    return s;
  }

  void setInitialState(MujocoSim& sim) override {
    sim.qpos()[adr_] = spec_.initial_depth_m;
    friction_.reset();
  }

  bool bind(MujocoSim& sim, std::string* error) override {
    return bindJoint(sim, "card", "card_slide", &adr_, &dof_, error) >= 0;
  }

  /// Break-away level of the friction along the slot at depth d [m].
  double level(double d) const {
    const double touch = spec_.slot_m - spec_.pins_m;
    const double detent = spec_.slot_m - spec_.detent_m;
    double f = spec_.guide_n;
    if (d >= detent) {
      f += spec_.detent_n;
    } else if (d >= touch) {
      f += spec_.pins_start_n +
           (spec_.pins_end_n - spec_.pins_start_n) * (d - touch) / (detent - touch);
    }
    return f;
  }

  void applyForces(MujocoSim& sim) override {
    const double d = sim.qpos()[adr_];
    const double v = sim.qvel()[dof_];
    // The level is taken where the contact last slipped (d less the stick spring's deflection),
    // so that the elastic give of a stuck card does not lower its own break-away level.
    sim.qfrcApplied()[dof_] = friction_.step(v, level(d - friction_.z), sim.timestep());
  }

  double env(const MujocoSim& sim) const override {
    return const_cast<MujocoSim&>(sim).qpos()[adr_] * 1000.0;
  }
  void beginHold(MujocoSim& sim) override { held_ = sim.qpos()[adr_]; }
  void hold(MujocoSim& sim) override {
    sim.qpos()[adr_] = held_;
    sim.qvel()[dof_] = 0.0;
    friction_.reset();
  }

 private:
  CardSpec spec_;
  DryFriction friction_;
  int adr_ = 0;
  int dof_ = 0;
  double held_ = 0.0;
};

}  // namespace

std::unique_ptr<TaskEnv> makeCardEnv(const EnvOptions& o, std::string* error) {
  if (!sceneKeysKnown("card", o.scene,
                      {"card_travel_mm", "card_guide_friction_n", "card_seating_force_n"}, error))
    return nullptr;
  CardSpec c;
  const auto it = o.scene.find("card_travel_mm");
  if (it != o.scene.end()) {
    const double max_mm = c.slot_m * 1000.0;
    if (!(it->second >= 0.0 && it->second <= max_mm)) {
      if (error) *error = "scene.card_travel_mm: must be within 0 .. " + num(max_mm) + " mm";
      return nullptr;
    }
    c.initial_depth_m = it->second / 1000.0;
  }
  // The physical parameters (card.md, "Physical parameters"): the seating force is the detent's
  // friction; the pins' friction ramp keeps its shape (25 -> 40 N for 55 N) scaled with it.
  double seat_n = c.detent_n;
  if (!sceneValueIn(o.scene, "card_guide_friction_n", 0.0, 5.0, "N", &c.guide_n, error) ||
      !sceneValueIn(o.scene, "card_seating_force_n", 20.0, 100.0, "N", &seat_n, error))
    return nullptr;
  c.pins_start_n *= seat_n / c.detent_n;
  c.pins_end_n *= seat_n / c.detent_n;
  c.detent_n = seat_n;
  return std::make_unique<CardEnv>(c);
}

}  // namespace gcmsc::sim
