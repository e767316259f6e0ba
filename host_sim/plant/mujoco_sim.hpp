// The one place host_sim touches MuJoCo (Debian libmujoco-dev 2.2.2). Everything else in host_sim
// talks to this small adapter, so that a move to MuJoCo 3.x (whose API differs: eq_active moved to
// mjData, mj_addBufferVFS exists) changes this file pair only.
//
// Units are MuJoCo's SI units. Poses are returned as Eigen isometries in the world frame.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>

struct mjModel_;

namespace gcmsc::sim {

/// Compiles an MJCF document held in memory into a new MuJoCo model (the caller owns it:
/// mj_deleteModel), with this adapter's error and warning handlers installed. nullptr on failure,
/// *error set. For a second MuJoCo user beside the plant (host_sim/view draws its own copy of the
/// plant's model); everything that steps physics goes through MujocoSim.
mjModel_* loadMjcf(const std::string& xml, std::string* error);

/// Why a step could not be taken (a diverging simulation is a fault, not a crash).
enum class SimFault {
  kNone,
  kNonFinite,  ///< NaN or Inf in qpos, qvel or qacc after the step
  kWarning,    ///< MuJoCo raised a warning (bad qacc, singular inertia, too many contacts, ...)
  kError,      ///< MuJoCo reported an error through mju_user_error
};
const char* simFaultName(SimFault f);

class MujocoSim {
 public:
  /// Compiles an MJCF document held in memory. On failure returns nullptr and sets *error.
  static std::unique_ptr<MujocoSim> fromXml(const std::string& xml, std::string* error);
  ~MujocoSim();
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  double timestep() const;
  double time() const;
  int nq() const;
  int nv() const;
  int nu() const;

  /// Ids by name (-1 when absent).
  int jointId(const char* name) const;
  int bodyId(const char* name) const;
  int siteId(const char* name) const;
  int sensorId(const char* name) const;
  int equalityId(const char* name) const;
  /// Address of a joint's first position / velocity coordinate.
  int jointQposAdr(int joint) const;
  int jointDofAdr(int joint) const;
  /// The compiled model's drive-train terms of a dof and limits of a joint or actuator
  /// (MuJoCo's dof_armature, dof_damping, dof_frictionloss, jnt_range, actuator_ctrlrange).
  double dofArmature(int dof) const;
  double dofDamping(int dof) const;
  double dofFrictionLoss(int dof) const;
  void jointRange(int joint, double out[2]) const;
  void actuatorCtrlRange(int actuator, double out[2]) const;

  double* qpos();
  const double* qpos() const;
  double* qvel();
  const double* qacc() const;
  double* ctrl();
  /// Generalized forces added by the caller every step (cleared by nobody: the caller owns it).
  double* qfrcApplied();
  /// Cartesian wrench (force, torque; world frame, at the body's COM) applied to body b.
  double* xfrcApplied(int body);
  /// Coriolis, centrifugal and gravity generalized forces (mjData.qfrc_bias) of the last forward.
  const double* qfrcBias() const;
  const double* qfrcPassive() const;
  /// The joint-space inertia matrix of the last forward, armature included (MuJoCo's qM
  /// expanded by mj_fullM): nv x nv, row-major, into `out` (nv * nv doubles).
  void fullMassMatrix(double* out) const;

  /// Sensor data of sensor id s (dimension from the model).
  const double* sensorData(int s) const;
  /// What a torque sensor at `site` misreads because of MuJoCo 2.2.2's weld bug, to be added to
  /// its reading (site frame) [N m]: mj_rnePostConstraint puts a weld's three rotational
  /// constraint forces into cfrc_ext as if they were a world torque, but the weld's rotational
  /// Jacobian is torquescale/2 times the angular-velocity difference rotated into body2's frame
  /// (engine_core_constraint.c), so the torque the weld really applies is J_rot^T f. A torque
  /// sensor whose subtree holds one end of a weld thus reads that weld's torque doubled and
  /// rotated (probe: test/host_sim/weld_sensor_test.cpp). Exact for the same forward's
  /// efc_force and poses; zero without active welds. (Fixed upstream after 2.2.2; Debian 12
  /// ships 2.2.2.)
  void weldTorqueCorrection(int site, double out[3]) const;
  int sensorDim(int s) const;

  Eigen::Isometry3d bodyPose(int body) const;
  Eigen::Isometry3d sitePose(int site) const;

  void setEqualityActive(int eq, bool active);
  bool equalityActive(int eq) const;

  /// Recomputes positions, velocities, forces and sensors without advancing time.
  void forward();
  /// Advances one timestep. Returns the first fault seen (and then the state must not be trusted).
  [[nodiscard]] SimFault step();
  /// Text of the last MuJoCo warning or error (empty if none).
  const std::string& lastMessage() const { return message_; }
  void resetToQpos0();

 private:
  MujocoSim() = default;
  struct Impl;
  Impl* impl_ = nullptr;
  std::string message_;
  int warnings_seen_ = 0;
};

}  // namespace gcmsc::sim
