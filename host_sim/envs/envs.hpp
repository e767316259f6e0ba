// The task environments of the paper's Sec. VIII as MuJoCo scenes. Every scene is placed in the
// T6 frame of the arm at its start posture, so a task file's frames (trNom, trForce, ...) given
// in T6 match the scene without knowing where the arm stands. Parameters and why they were
// chosen: host_sim/envs/README.md.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host_sim/plant/task_env.hpp"

namespace gcmsc::sim {

/// Geometry shared by all scenes, in T6 at the start posture [m].
inline constexpr double kSensorOffset = 0.10;  ///< T6 -> SENSOR along T6 z (trSensor)

/// Door on a tilted hinge whose weight closes it onto a closed stop (figs 10-15), geometry as
/// tasks/paper/door_*.toml state it: the gripper holds the knob kDoorKnobZ along T6 z; the hinge
/// axis is parallel to T6 x through the point kDoorHingeOffset along -T6 y from the knob; a
/// positive rotation about +T6 x opens the door (trNom = trans(0, -500, 200 mm) rot(y, 90 deg)
/// puts NOM z on it). env = door angle [deg], 0 = closed on its stop.
inline constexpr double kDoorKnobZ = 0.20;
inline constexpr double kDoorHingeOffset = 0.50;

struct DoorSpec {
  double mass_kg = 3.0;        ///< panel
  double com_radius_m = 0.30;  ///< COM distance from the hinge axis
  /// Hinge axis tilt from vertical, hinge dry friction and viscous damping (a damped hinge):
  /// chosen so that the paper's door outcomes hold together with its gains (why:
  /// host_sim/envs/door.md): a small load at rest (weight at most 0.39 N m, friction
  /// 0.05 N m), because springs and force control leave trDel's angle proportional to it; a large
  /// load while opening (2.6 N m of damping at 3 deg/s), so that without springs the door lags.
  double tilt_deg = 2.5;
  double friction_nm = 0.05;
  double damping_nms = 50.0;
  double open_limit_deg = 100.0;
  /// Rubber seal of the closed stop: below 0 deg the door meets a spring-damper about the hinge
  /// (a rigid stop would let the paper's 2 deg of extra closing motion build up large forces);
  /// a hard limit backs it at -seal_travel_deg.
  double seal_stiffness_nm_rad = 200.0;
  double seal_damping_nms_rad = 5.0;
  double seal_travel_deg = 4.0;
  double initial_open_deg = 0.0;  ///< door (and arm) start opened by this much
};

std::unique_ptr<TaskEnv> makeDoorEnv(const DoorSpec& spec = DoorSpec());

/// Dome cleaning (fig 9): a polishing pad whose face centre (TELEOP = FORCE, the paper's
/// trTeleop) is kDomePadZ along T6 z, pressed on a dome (a sphere with surface friction).
/// env = the pad's angle from the local surface normal [deg].
inline constexpr double kDomePadZ = 0.29;

struct DomeSpec {
  double radius_m = 0.25;              ///< dome (sphere) radius
  double friction = 0.05;              ///< pad on the dome, sliding (a wet polishing pad)
  double pad_half_m = 0.04;            ///< square pad, 80 mm
  double pad_half_thick_m = 0.005;     ///< 10 mm thick
  double pad_mass_kg = 0.2;            ///< pad and its holder
  double pad_stiffness_n_m = 10000.0;  ///< foam: 2 mm at 20 N
  double pad_damping_ns_m = 20.0;
  /// The pad's mount (the common tool's grasp compliance, softer for this scene): the paper's
  /// rotational gain 0.00012 deg/N-mm is 4-6x the other tasks'; with the common 20 N/mm and
  /// 300 N m/rad the rotation loop locks into a 50 Hz limit cycle (host_sim/envs/dome.md).
  double grasp_k_trans_n_m = 5000.0;
  double grasp_k_rot_nm_rad = 100.0;
  double grasp_c_trans_ns_m = 50.0;
  double grasp_c_rot_nms_rad = 0.5;
  double pad_tilt_deg = 0.0;  ///< start: pad normal from the surface normal, about T6 x
  double gap_m = 0.002;       ///< start: pad centre this far off the dome along the normal
};

std::unique_ptr<TaskEnv> makeDomeEnvFromSpec(const DomeSpec& spec = DomeSpec());

/// What a task asks of its scene beyond the primitive: the task name, the gripper action
/// ([task] gripper: "none", "close", "open") and the [scene] table (start state and scene
/// parameters, each scene's keys in host_sim/envs/README.md). A scene rejects a key it does not
/// know, naming it, so that a typo cannot silently run the default.
struct EnvOptions {
  std::string task;
  std::string gripper = "none";
  std::map<std::string, double> scene;
};

/// Takes the scene's known keys out of o.scene (helper for the factories): returns false with
/// *error = "scene.<key>: unknown for scene '<name>' (known: ...)" if any key is left.
bool sceneKeysKnown(const std::string& name, const std::map<std::string, double>& scene,
                    const std::vector<std::string>& known, std::string* error);

/// Reads o.scene's key into *out if it is there (helper for the factories): false with
/// *error = "scene.<key>: must be within LO .. HI UNIT" if it is outside [lo, hi].
bool sceneValueIn(const std::map<std::string, double>& scene, const std::string& key, double lo,
                  double hi, const char* unit, double* out, std::string* error);

/// An environment by scene name ("door", "oru", "card", "bolt", "dome", "grapple_lug");
/// nullptr and *error if unknown, not built, or given a bad [scene] key or value.
std::unique_ptr<TaskEnv> makeEnv(const std::string& name, const EnvOptions& o, std::string* error);

/// The scenes, one file each (host_sim/envs/<scene>_env.cpp).
std::unique_ptr<TaskEnv> makeDoorSceneEnv(const EnvOptions& o, std::string* error);
std::unique_ptr<TaskEnv> makeOruEnv(const EnvOptions& o, std::string* error);
std::unique_ptr<TaskEnv> makeCardEnv(const EnvOptions& o, std::string* error);
std::unique_ptr<TaskEnv> makeBoltEnv(const EnvOptions& o, std::string* error);
std::unique_ptr<TaskEnv> makeDomeEnv(const EnvOptions& o, std::string* error);
std::unique_ptr<TaskEnv> makeLugEnv(const EnvOptions& o, std::string* error);

/// A scene's start joint angles for a T6 pose [rad]: the right-arm, elbow-up, no-flip branch
/// nearest to Corke's qn. The pose must be reachable within the joint limits (each scene's
/// [scene] ranges keep it so); it asserts otherwise.
JointVec<6> startJointsAt(const Transform& t6);

}  // namespace gcmsc::sim
