// The GCMSC input parameter set (paper Sec. II), grouped as the paper groups it: system,
// trajectory, fusion (which sources are merged), sensor (one group per motion source) and
// monitor. Member names are the paper's parameter names, verbatim.
//
// Interface stability: other layers (task files, host_sim, the board executive) code against
// this header. Changes are additive only.
//
// UNITS AND THE GAIN CONVENTION
//  * Every value is SI: m, rad, N, N m, s (the task-file layer converts the paper's mm, deg,
//    N-mm once).
//  * The paper's per-sample gains are kept *as the paper defines them*: per sample of the
//    paper's 10 ms Cartesian interval (config::kPaperCartesianPeriodS), but in SI units:
//      forceGains        translation [m/N per paper-sample], rotation [rad/(N m) per paper-sample]
//                        (paper (0.02 mm/N, 0.00001 deg/N-mm) = (2e-5 m/N, 1.745e-4 rad/(N m)))
//      springGains       dimensionless fraction of trDel removed per paper-sample, 0 <= k < 1
//                        (paper "mm/mm" and "deg/deg")
//      jointSensorGain   K_theta of eq. 7 [rad^2 per paper-sample]
//    Gcmsc::start() turns them into rates once (force: gain / 0.01 s; springs: -ln(1-k)/0.01 s;
//    joint sensor: K / 0.01 s), so the same parameter set gives the same motion at any
//    cartesianPeriod. teleGains are weights on hand-controller increments (not rates); dither is
//    defined in time.
//  * Velocity limits (maxForceVel, maxTelVel, maxSpringVel, maxJointSensorVel) are rates
//    [m/s, rad/s]; the primitive multiplies them by cartesianPeriod.
//
// FRAMES (paper Sec. III): WORLD -trBase-> BASE -trTn-> TN -trNom-> NOM; from NOM: trSense ->
// SENSE, trForce -> FORCE, trDither -> DITHER, trTeleop -> TELEOP. TN -trSensor-> SENSOR (the
// F/T sensor's own frame). T6 -trTool-> TN (identity for the paper's PUMA, whose TN is T6).
// Gravity acts along -z of WORLD.
#pragma once

#include <array>
#include <cstdint>

#include "core/config.hpp"
#include "core/eigen.hpp"
#include "core/enum_names.hpp"

namespace gcmsc {

/// A selection vector over six DOFs (x, y, z, rot x, rot y, rot z): the paper's (1,1,0,0,0,1).
using SelVect = std::array<bool, 6>;
using Vec4 = Eigen::Vector4d;

// The three enumerated parameters, with their names in task files.
/// timeVelSel: finish the nominal motion in a given time or at a given velocity (IV.A).
#define GCMSC_TIME_VEL_SELS(X) X(kTime, "time") X(kVelocity, "velocity")
enum class TimeVelSel : std::uint8_t { GCMSC_TIME_VEL_SELS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(TimeVelSel, GCMSC_TIME_VEL_SELS)
/// ditherWave: the paper's triangle and the sine and square it announces (IV.C).
#define GCMSC_DITHER_WAVES(X) X(kTriangle, "triangle") X(kSine, "sine") X(kSquare, "square")
enum class DitherWave : std::uint8_t { GCMSC_DITHER_WAVES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(DitherWave, GCMSC_DITHER_WAVES)
/// teleMode (IV.D): tool = motion w.r.t. the hand-controller grip, applied in TELEOP axes;
/// world = motion w.r.t. the hand-controller base, taken as WORLD axes; camera = the same
/// but taken in the operator's viewing axes trCamera.
#define GCMSC_TELE_MODES(X) X(kTool, "tool") X(kWorld, "world") X(kCamera, "camera")
enum class TeleMode : std::uint8_t { GCMSC_TELE_MODES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(TeleMode, GCMSC_TELE_MODES)

/// Obstacle shapes of the virtual force field: a ball, a box (axis-aligned in its frame), a
/// half-space (everything behind a plane).
#define GCMSC_OBSTACLE_SHAPES(X) X(kSphere, "sphere") X(kBox, "box") X(kPlane, "plane")
enum class ObstacleShape : std::uint8_t { GCMSC_OBSTACLE_SHAPES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(ObstacleShape, GCMSC_OBSTACLE_SHAPES)
/// The frame an obstacle is declared in: WORLD, or NOM as it stands at start() (trTnInit trNom,
/// fixed for the motion: obstacles placed relative to where the task begins).
#define GCMSC_OBSTACLE_FRAMES(X) X(kWorld, "world") X(kNom, "nom")
enum class ObstacleFrame : std::uint8_t { GCMSC_OBSTACLE_FRAMES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(ObstacleFrame, GCMSC_OBSTACLE_FRAMES)

/// Termination-condition bits of MonitorParams::select, in the order the paper lists them (V).
namespace select_bit {
inline constexpr std::uint8_t kEndTransErr = 1u << 0;
inline constexpr std::uint8_t kEndAngErr = 1u << 1;
inline constexpr std::uint8_t kEndTransVel = 1u << 2;
inline constexpr std::uint8_t kEndAngVel = 1u << 3;
inline constexpr std::uint8_t kEndForceErr = 1u << 4;
inline constexpr std::uint8_t kEndTorqueErr = 1u << 5;
inline constexpr std::uint8_t kEndForceVel = 1u << 6;
inline constexpr std::uint8_t kEndTorqueVel = 1u << 7;
inline constexpr int kCount = 8;
}  // namespace select_bit

struct SystemParams {
  Transform trBase = Transform::Identity();  ///< WORLD -> BASE
  /// Cartesian sample interval [s]: a whole number of ms, 1 ms .. 100 ms.
  double cartesianPeriod = config::kPaperCartesianPeriodS;
  Transform trTool = Transform::Identity();    ///< T6 -> TN (the arm's tool/flange transform)
  Transform trSensor = Transform::Identity();  ///< TN -> SENSOR (F/T sensor mounting)
  double maxSensorAge = 0.005;  ///< oldest F/T or hand-controller sample accepted [s]
};

struct TrajectoryParams {
  Transform trNom = Transform::Identity();  ///< TN -> NOM (frame of interpolated motion)
  /// The paper's trTnDest: the nominal destination of TN in BASE (Sec. III).
  Transform trTnDest = Transform::Identity();
  /// Extension: trTnDest is the motion of NOM relative to its initial pose,
  /// trTnDest_abs = trTnInit * trNom * trTnDest * trNom^-1; false is the paper's absolute
  /// trTnDest. Task files give the two as different keys (trTnDest, trTnDestRelative). The C++
  /// default is true so that a default-constructed set (trTnDest identity) holds NOM still
  /// instead of commanding TN to BASE's origin.
  bool destIsRelative = true;
  TimeVelSel timeVelSel = TimeVelSel::kTime;
  /// kTime: duration of the nominal motion [s]; kVelocity: translational speed [m/s].
  double timeVelVal = 1.0;
  /// kVelocity only: rotational speed [rad/s] (the paper's RCCL generator has one; the duration
  /// is the longer of the translation and rotation at their speeds).
  double timeVelAngVal = 0.1;
  double accTime = 0.0;  ///< ramp time to full velocity (and back down) [s]
};

/// Which of the six motion sources are merged (paper III: "used individually or
/// simultaneously"). Disabled sources contribute nothing and need no sensor input.
struct FusionParams {
  bool trajectory = true;  ///< off: trDrive stays identity; the nominal segment lasts timeVelVal
  bool force = false;
  bool dither = false;
  bool teleop = false;
  bool jointSensor = false;
  bool springs = false;
  bool field =
      false;  ///< virtual force field around obstacles (FieldParams; not in the paper's tasks)
};

struct MassProp {
  double mass = 0.0;        ///< load beyond the sensor [kg]
  Vec3 com = Vec3::Zero();  ///< its centre of mass in TN [m]
};

/// Force control (IV.B). The F/T reading is the wrench the load exerts on the sensor, in SENSOR;
/// after removing the load's weight it is the wrench the environment exerts on the tool.
/// forceSetpoints are in that convention (the paper's -15 N along Z pushes along +Z).
struct ForceParams {
  MassProp massProp;
  Transform trSense = Transform::Identity();  ///< NOM -> SENSE
  Transform trForce = Transform::Identity();  ///< NOM -> FORCE
  Vec6 deadZone = Vec6::Zero();               ///< [N, N m], >= 0
  SelVect selVectFc{};
  Vec6 forceSetpoints = Vec6::Zero();  ///< [N, N m]
  Vec6 forceGains = Vec6::Zero();      ///< [m/N, rad/(N m)] per paper-sample (see top)
  Vec6 maxForceVel = Vec6::Zero();     ///< [m/s, rad/s]
};

/// Dither (IV.C): the accumulated dither displacement in DITHER follows a periodic wave of
/// amplitude ditherMag and period ditherPeriod in each DOF (zero-mean, starting at zero).
struct DitherParams {
  Transform trDither = Transform::Identity();  ///< NOM -> DITHER
  Vec6 ditherMag = Vec6::Zero();               ///< [m, rad], >= 0
  Vec6 ditherPeriod = Vec6::Ones();            ///< [s], > 0
  DitherWave ditherWave = DitherWave::kTriangle;
};

/// Teleoperation (IV.D) and force reflection, with the hand controller of hand_controller.hpp.
struct TeleopParams {
  TeleMode teleMode = TeleMode::kTool;
  Transform trTeleop = Transform::Identity();  ///< NOM -> TELEOP
  Transform trCamera = Transform::Identity();  ///< WORLD -> CAMERA (operator viewing axes)
  SelVect selVectTp{};
  Vec6 teleGains = Vec6::Ones();  ///< weights on hand-controller motion (dimensionless)
  Vec6 maxTelVel = Vec6::Zero();  ///< [m/s, rad/s]
  bool forceReflection = false;
  /// Contact wrench (FORCE) to the wrench rendered at the grip, per DOF (dimensionless).
  Vec6 reflectGains = Vec6::Zero();
  Vec6 maxReflectTorque = Vec6::Zero();  ///< per hand-controller joint [N m], >= 0
};

/// Joint sensor (IV.E, eq. 7): Δθ = K (θ_actual − θ_limit)^-1 for every joint, θ_limit the
/// nearest of its joint limits and (if singularities) the singularities it governs (the PUMA's
/// wrist, elbow and shoulder; for a general arm the manipulability estimate of
/// core/arm/manipulability.hpp). jointSensorZone and maxJointSensorVel are extensions (not paper
/// parameters); 0 switches each off, leaving the paper's law. One entry per joint of the arm.
template <int N>
struct JointSensorParamsT {
  using JVec = Eigen::Matrix<double, N, 1>;
  JVec jointSensorGain = JVec::Zero();  ///< K_theta [rad^2 per paper-sample], >= 0
  /// Extension: act only within this distance of the limit [rad], >= 0; 0: everywhere (paper).
  JVec jointSensorZone = JVec::Zero();
  /// Extension: rate limit [rad/s], >= 0; 0: no limit (paper).
  JVec maxJointSensorVel = JVec::Zero();
  bool singularities = true;
};
using JointSensorParams = JointSensorParamsT<config::kArmJoints>;

/// Redundancy resolution (paper Sec. IX, an extension; only an arm with more than six joints
/// has a null space): each cycle the previous joint setpoint moves by (I - J+ J) dq0 before the
/// inverse kinematics, dq0 = the joint sensor's eq. 7 perturbation (jointSensorGain, zone,
/// rate limit, limits and singularities of JointSensorParamsT) plus
/// armAngleGain * (armAngleSetpoint - q[armAngleJoint]) * dt on the chosen joint. The Cartesian
/// pose is that of the ring equation either way: the null-space motion only moves the arm
/// inside its self-motion manifold. Off by default; enabling it on a 6-joint arm is rejected
/// (not_redundant). The task-file layer does not read this group.
struct RedundancyParams {
  bool nullSpace = false;
  /// The joint whose angle is driven to armAngleSetpoint (0-based; -1: none). On a 7-joint
  /// S-R-S arm (the iiwa) joint 2 swings the elbow about the shoulder-wrist line, so its
  /// setpoint stands for the arm angle.
  int armAngleJoint = -1;
  double armAngleSetpoint = 0.0;  ///< [rad], within that joint's limits (checked at start)
  double armAngleGain = 0.0;      ///< [1/s], 0 .. 100
  /// The null-space step is scaled down so that no joint moves faster than this [rad/s];
  /// > 0 when nullSpace is on, <= 3.2.
  double maxNullSpaceVel = 0.5;
};

/// Virtual restoration springs (IV.F, eq. 8). selVectSp: x, y, z, then orientation DOFs
/// (none: no orientation spring; one: align that NOM axis; two: restore the rotation about
/// those two axes only; three: the equivalent axis of trDel).
struct SpringParams {
  SelVect selVectSp{};
  Vec4 springGains = Vec4::Zero();   ///< 3 translational + 1 orientational, per paper-sample
  Vec4 maxSpringVel = Vec4::Zero();  ///< [m/s] x3, [rad/s]
};

/// One obstacle of the virtual force field (static: its pose and size do not change).
struct Obstacle {
  ObstacleShape shape = ObstacleShape::kSphere;
  ObstacleFrame frame = ObstacleFrame::kWorld;
  Vec3 center = Vec3::Zero();    ///< sphere or box centre, or a point of the plane, in frame [m]
  double radius = 0.0;           ///< sphere [m], >= 0
  Vec3 halfSize = Vec3::Zero();  ///< box half extents along the frame's axes [m], >= 0
  Vec3 normal = Vec3::UnitZ();   ///< plane: towards the free side, in frame (any length > 0)
};

/// Virtual force field (paper Sec. I: "keep the robot away from joint limits and objects"; the
/// joint sensor of IV.E is its model, force_field.hpp the law). The tool is the sphere of
/// toolRadius about toolPoint (in TN); its distance to each obstacle's surface is rho.
struct FieldParams {
  std::uint8_t count = 0;  ///< obstacles in use, 0 .. config::kMaxFieldObstacles
  std::array<Obstacle, config::kMaxFieldObstacles> obstacles{};
  Vec3 toolPoint = Vec3::Zero();    ///< the tool sphere's centre in TN [m]
  double toolRadius = 0.0;          ///< [m], >= 0
  double fieldGain = 0.0;           ///< K [m^2 per paper-sample], >= 0
  double maxFieldVel = 0.0;         ///< largest speed of the field's motion [m/s], >= 0
  double influenceDistance = 0.05;  ///< rho0: the field acts where rho < rho0 [m], > 0
  bool fieldMonitor = false;        ///< stop with kObstacleDistance when rho < safetyDistance
  double safetyDistance = 0.01;     ///< [m], >= 0 and < influenceDistance
};

/// Monitors (V). Each threshold monitor has an enable flag; thresholds must be > 0.
struct MonitorCommonParams {
  bool posMonitor = false;
  double posThreshold = 0.1;  ///< |trDel p| [m]
  bool orientMonitor = false;
  double orientThreshold = 0.5;  ///< equivalent angle of trDel [rad]
  bool forceMonitor = false;
  double forceThreshold = 100.0;  ///< |contact force| in FORCE [N]
  bool torqueMonitor = false;
  double torqueThreshold = 10.0;  ///< |contact torque| in FORCE [N m]
  bool jSafetyMonitor = false;
  std::uint8_t select = 0;  ///< termination conditions tested in the ending segment (select_bit)
  double endTime = 0.0;     ///< longest ending segment [s]
  /// Moving-average window [s] (the paper gives it in ms): it holds floor(testTime / 200 ms)
  /// samples, 1 .. config::kMaxMonitorWindowSamples.
  double testTime = 1.0;
  double endTransErr = 0.001;  ///< [m]
  double endAngErr = 0.01;     ///< [rad]
  double endTransVel = 0.001;  ///< [m/s]
  double endAngVel = 0.01;     ///< [rad/s]
  double endForceErr = 1.0;    ///< [N]
  double endTorqueErr = 0.1;   ///< [N m]
  double endForceVel = 1.0;    ///< [N/s]
  double endTorqueVel = 0.1;   ///< [N m/s]
};

/// The monitors with jSafetyLimit, one entry per joint of the arm.
template <int N>
struct MonitorParamsT : MonitorCommonParams {
  using JVec = Eigen::Matrix<double, N, 1>;
  JVec jSafetyLimit = JVec::Zero();  ///< distance to a joint limit or singularity [rad], >= 0
};
using MonitorParams = MonitorParamsT<config::kArmJoints>;

/// The parameter set of a primitive over an arm of N joints; GcmscParams is the PUMA's (N = 6).
template <int N>
struct GcmscParamsT {
  static_assert(N >= 1 && N <= config::kMaxArmJoints, "joint count beyond config::kMaxArmJoints");
  static constexpr int kJoints = N;
  SystemParams system;
  TrajectoryParams trajectory;
  FusionParams fusion;
  ForceParams force;
  DitherParams dither;
  TeleopParams teleop;
  JointSensorParamsT<N> jointSensor;
  SpringParams springs;
  MonitorParamsT<N> monitor;
  FieldParams field;
  RedundancyParams redundancy;
};
using GcmscParams = GcmscParamsT<config::kArmJoints>;

/// The parameter (or start() argument) a ValidationError names: X(enumerator, stable name (the
/// paper's parameter name, used in logs and JSON), task-file key (host_sim/taskfile's dotted key
/// of that parameter; empty for kNone)).
#define GCMSC_PARAM_FIELDS(X)                                                  \
  X(kNone, "none", "")                                                         \
  /* system */                                                                 \
  X(kTrBase, "trBase", "system.trBase")                                        \
  X(kCartesianPeriod, "cartesianPeriod", "system.cartesianPeriod")             \
  X(kTrTool, "trTool", "system.trTool")                                        \
  X(kTrSensor, "trSensor", "system.trSensor")                                  \
  X(kMaxSensorAge, "maxSensorAge", "system.maxSensorAge")                      \
  /* trajectory */                                                             \
  X(kTrNom, "trNom", "trajectory.trNom")                                       \
  X(kTrTnDest, "trTnDest", "trajectory.trTnDest")                              \
  X(kTimeVelSel, "timeVelSel", "trajectory.timeVelSel")                        \
  X(kTimeVelVal, "timeVelVal", "trajectory.timeVelVal")                        \
  X(kTimeVelAngVal, "timeVelAngVal", "trajectory.timeVelAngVal")               \
  X(kAccTime, "accTime", "trajectory.accTime")                                 \
  /* force */                                                                  \
  X(kMassPropMass, "massProp.mass", "sensor.force.massProp.mass_kg")           \
  X(kMassPropCom, "massProp.com", "sensor.force.massProp.com_mm")              \
  X(kTrSense, "trSense", "sensor.force.trSense")                               \
  X(kTrForce, "trForce", "sensor.force.trForce")                               \
  X(kDeadZone, "deadZone", "sensor.force.deadZone")                            \
  X(kSelVectFc, "selVectFc", "sensor.force.selVectFc")                         \
  X(kForceSetpoints, "forceSetpoints", "sensor.force.forceSetpoints")          \
  X(kForceGains, "forceGains", "sensor.force.forceGains")                      \
  X(kMaxForceVel, "maxForceVel", "sensor.force.maxForceVel")                   \
  /* dither */                                                                 \
  X(kTrDither, "trDither", "sensor.dither.trDither")                           \
  X(kDitherMag, "ditherMag", "sensor.dither.ditherMag")                        \
  X(kDitherPeriod, "ditherPeriod", "sensor.dither.ditherPeriod")               \
  X(kDitherWave, "ditherWave", "sensor.dither.ditherWave")                     \
  /* teleoperation */                                                          \
  X(kTeleMode, "teleMode", "sensor.teleop.teleMode")                           \
  X(kTrTeleop, "trTeleop", "sensor.teleop.trTeleop")                           \
  X(kTrCamera, "trCamera", "sensor.teleop.trCamera")                           \
  X(kSelVectTp, "selVectTp", "sensor.teleop.selVectTp")                        \
  X(kTeleGains, "teleGains", "sensor.teleop.teleGains")                        \
  X(kMaxTelVel, "maxTelVel", "sensor.teleop.maxTelVel")                        \
  X(kReflectGains, "reflectGains", "sensor.teleop.reflectGains")               \
  X(kMaxReflectTorque, "maxReflectTorque", "sensor.teleop.maxReflectTorque")   \
  /* joint sensor */                                                           \
  X(kJointSensorGain, "jointSensorGain", "sensor.joint.jointSensorGain")       \
  X(kJointSensorZone, "jointSensorZone", "sensor.joint.jointSensorZone")       \
  X(kMaxJointSensorVel, "maxJointSensorVel", "sensor.joint.maxJointSensorVel") \
  /* springs */                                                                \
  X(kSelVectSp, "selVectSp", "sensor.springs.selVectSp")                       \
  X(kSpringGains, "springGains", "sensor.springs.springGains")                 \
  X(kMaxSpringVel, "maxSpringVel", "sensor.springs.maxSpringVel")              \
  /* monitors */                                                               \
  X(kPosThreshold, "posThreshold", "monitor.posThreshold")                     \
  X(kOrientThreshold, "orientThreshold", "monitor.orientThreshold")            \
  X(kForceThreshold, "forceThreshold", "monitor.forceThreshold")               \
  X(kTorqueThreshold, "torqueThreshold", "monitor.torqueThreshold")            \
  X(kJSafetyLimit, "jSafetyLimit", "monitor.jSafetyLimit")                     \
  X(kSelect, "select", "monitor.select")                                       \
  X(kEndTime, "endTime", "monitor.endTime")                                    \
  X(kTestTime, "testTime", "monitor.testTime")                                 \
  X(kEndTransErr, "endTransErr", "monitor.endTransErr")                        \
  X(kEndAngErr, "endAngErr", "monitor.endAngErr")                              \
  X(kEndTransVel, "endTransVel", "monitor.endTransVel")                        \
  X(kEndAngVel, "endAngVel", "monitor.endAngVel")                              \
  X(kEndForceErr, "endForceErr", "monitor.endForceErr")                        \
  X(kEndTorqueErr, "endTorqueErr", "monitor.endTorqueErr")                     \
  X(kEndForceVel, "endForceVel", "monitor.endForceVel")                        \
  X(kEndTorqueVel, "endTorqueVel", "monitor.endTorqueVel")                     \
  /* start() arguments */                                                      \
  X(kInitialJoints, "initialJoints", "(initial joint angles)")                 \
  /* virtual force field (index: the obstacle, or the vector element) */       \
  X(kFieldCount, "field.count", "sensor.field.obstacle")                       \
  X(kObstacleShape, "obstacle.shape", "sensor.field.obstacle")                 \
  X(kObstacleFrame, "obstacle.frame", "sensor.field.obstacle")                 \
  X(kObstacleCenter, "obstacle.center", "sensor.field.obstacle")               \
  X(kObstacleRadius, "obstacle.radius", "sensor.field.obstacle")               \
  X(kObstacleHalfSize, "obstacle.halfSize", "sensor.field.obstacle")           \
  X(kObstacleNormal, "obstacle.normal", "sensor.field.obstacle")               \
  X(kToolPoint, "toolPoint", "sensor.field.toolPoint")                         \
  X(kToolRadius, "toolRadius", "sensor.field.toolRadius")                      \
  X(kFieldGain, "fieldGain", "sensor.field.fieldGain")                         \
  X(kMaxFieldVel, "maxFieldVel", "sensor.field.maxFieldVel")                   \
  X(kInfluenceDistance, "influenceDistance", "sensor.field.influenceDistance") \
  X(kSafetyDistance, "safetyDistance", "sensor.field.safetyDistance")          \
  /* redundancy (C++ only: no task-file key) */                                \
  X(kNullSpace, "nullSpace", "(redundancy.nullSpace)")                         \
  X(kArmAngleJoint, "armAngleJoint", "(redundancy.armAngleJoint)")             \
  X(kArmAngleSetpoint, "armAngleSetpoint", "(redundancy.armAngleSetpoint)")    \
  X(kArmAngleGain, "armAngleGain", "(redundancy.armAngleGain)")                \
  X(kMaxNullSpaceVel, "maxNullSpaceVel", "(redundancy.maxNullSpaceVel)")
enum class ParamField : std::uint8_t { GCMSC_PARAM_FIELDS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(ParamField, GCMSC_PARAM_FIELDS)

/// Why the field was rejected (stable snake-case names).
#define GCMSC_PARAM_REASONS(X)                                                                 \
  X(kOk, "ok")                                                                                 \
  X(kNotFinite, "not_finite")     /* NaN or infinite */                                        \
  X(kNegative, "negative")        /* must be >= 0 */                                           \
  X(kNotPositive, "not_positive") /* must be > 0 */                                            \
  X(kOutOfRange, "out_of_range")  /* outside its documented range */                           \
  X(kNotRigid, "not_rigid")       /* transform not orthonormal with det +1 (tolerance 1e-9) */ \
  X(kNotWholeMs, "not_whole_ms")  /* cartesianPeriod is not a whole number of milliseconds */  \
  X(kBadEnum, "bad_enum")         /* enum value outside its declared values */                 \
  /* a selected DOF has a zero gain or a zero velocity limit */                                \
  X(kSelectedZeroGain, "selected_zero_gain")                                                   \
  /* testTime needs more samples than config::kMaxMonitorWindowSamples */                      \
  X(kWindowTooLong, "window_too_long")                                                         \
  /* testTime is shorter than one 200 ms sample: the window would hold no sample */            \
  X(kEmptyWindow, "empty_window")                                                              \
  X(kProfileTooShort, "profile_too_short") /* time mode: 2 * accTime > timeVelVal */           \
  /* start(): destination has no IK solution from the current joints */                        \
  X(kUnreachable, "unreachable")                                                               \
  /* start(): current joints outside the arm's limits */                                       \
  X(kOutsideJointLimits, "outside_joint_limits")                                               \
  /* force control, teleoperation or the field enabled with nothing selected (no obstacle) */  \
  X(kNothingSelected, "nothing_selected")                                                      \
  /* redundancy resolution asked of an arm without a null space (six joints or fewer) */       \
  X(kNotRedundant, "not_redundant")

enum class ParamReason : std::uint8_t { GCMSC_PARAM_REASONS(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(ParamReason, GCMSC_PARAM_REASONS)

/// First failing field (index: vector element, or -1). ok() when the set is valid.
struct ValidationError {
  ParamField field = ParamField::kNone;
  ParamReason reason = ParamReason::kOk;
  int index = -1;
  [[nodiscard]] constexpr bool ok() const { return reason == ParamReason::kOk; }
};

// toString(ParamField) is the paper's parameter name ("forceGains"), toString(ParamReason) a
// snake-case reason ("not_finite"); both stable (logs, JSON).

/// Checks every field of p (each is checked, whether or not its source is enabled): finite,
/// in range, rotations orthonormal, selections consistent (a selected force or teleoperation
/// DOF needs a non-zero gain and a non-zero velocity limit, and an enabled force or teleoperation
/// source needs a selected DOF; a selected spring DOF may have a zero gain or limit, which disables
/// it, as in the paper's door test without springs), testTime fits its window,
/// cartesianPeriod 1..100 ms whole ms, the redundancy group consistent with N. Returns the first
/// failure in declaration order. Instantiated for N = 6 and N = 7 (validate.cpp).
template <int N>
[[nodiscard]] ValidationError validate(const GcmscParamsT<N>& p);

}  // namespace gcmsc
