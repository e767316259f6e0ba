// The simulated arm as the controller sees it: MuJoCo physics of the arm and a task
// environment, behind the device models. One tick() is one servo period: the amplifiers turn the
// torque commands into delivered torques, the plant integrates (substeps of its own timestep),
// then encoders and the F/T sensor sample.
//
// The controller side reaches the plant only through ArmPort (plant_port.hpp): today's direct
// path copies device outputs straight into the core's inputs; the simulated CAN path plugs in
// there instead.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "core/arm/arm_model.hpp"
#include "host_sim/plant/devices.hpp"
#include "host_sim/plant/mujoco_sim.hpp"
#include "host_sim/plant/task_env.hpp"

namespace gcmsc::sim {

/// What the real arm carries and how its joints drag beyond the model that the controller, the
/// task file and the scene know (a Monte-Carlo sample's draw: tools/umi/uncertainty.hpp). The
/// defaults change nothing.
struct ArmVariation {
  /// A point mass fixed to the gripper (so the wrist sensor measures its weight and inertia; no
  /// massProp, scene or servo load model includes it) [kg]; 0: none.
  double payload_mass_kg = 0.0;
  /// Its centre relative to the gripper's centre of mass (ToolSpec::gripper_com_m), SENSOR
  /// axes [m].
  Vec3 payload_com_m = Vec3::Zero();
  /// Factor on each joint's dry (frictionloss) and viscous (damping) friction of the drive
  /// train (arm_mjcf.hpp); 1: the arm model's.
  std::array<double, 6> friction_scale{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

struct PlantSpec {
  double servo_period_s = 0.001;         ///< one tick()
  int substeps = 1;                      ///< MuJoCo steps per tick (timestep = period / substeps)
  double counts_per_motor_rev = 1000.0;  ///< encoder resolution (250 lines x4 quadrature)
  double amplifier_bandwidth_hz = 500.0;
  FtSensorSpec ft;   ///< range/noise/bias/rate of the wrist sensor
  ArmVariation arm;  ///< payload and joint friction beyond the models
};

/// Defaults used by gcmsc-sim: a JR3-class 6-axis sensor (assumed values, see README).
PlantSpec defaultPlantSpec();

class ArmPlant {
 public:
  /// Builds the MJCF of arm + env, compiles it, puts the arm at env.startJoints().
  static std::unique_ptr<ArmPlant> create(const ArmModel<6>& arm, TaskEnv& env,
                                          const PlantSpec& spec, std::string* error);

  /// One servo period with joint torque commands tau_cmd [N m].
  [[nodiscard]] SimFault tick(const JointVec<6>& tau_cmd);

  double time() const { return sim_->time(); }
  /// Encoder readings [rad] (quantized).
  JointVec<6> measuredJoints() const;
  /// True joint angles and rates [rad, rad/s].
  JointVec<6> trueJoints() const;
  JointVec<6> trueRates() const;
  /// Torques the amplifiers deliver [N m].
  JointVec<6> deliveredTorques() const;
  /// F/T reading in SENSOR: the wrench the load exerts on the sensor [N, N m] (the core's
  /// convention; MuJoCo's force sensor gives the opposite).
  const Vec6& ftReading() const { return ft_.reading(); }
  double ftAge() const { return time() - ft_.sampleTime(); }
  bool ftSaturated() const { return ft_.saturated(); }
  /// The noise-free wrench the load exerts on the sensor, SENSOR frame.
  Vec6 ftTruth() const;
  /// True BASE -> TN (site TN) and BASE -> SENSOR.
  Transform tnPose() const;
  Transform sensorPose() const;
  /// TN -> SENSOR of the model (constant).
  Transform trSensor() const;
  double env() const { return env_.env(*sim_); }
  const TaskEnv& taskEnv() const { return env_; }
  MujocoSim& sim() { return *sim_; }
  const MujocoSim& sim() const { return *sim_; }
  const std::string& lastMessage() const { return sim_->lastMessage(); }
  const std::string& mjcf() const { return mjcf_; }

 private:
  ArmPlant(TaskEnv& env) : env_(env) {}
  TaskEnv& env_;
  std::unique_ptr<MujocoSim> sim_;
  std::string mjcf_;
  PlantSpec spec_;
  std::array<int, 6> qadr_{}, dadr_{};
  std::array<EncoderModel, 6> enc_;
  std::array<AmplifierModel, 6> amp_;
  FtSensorModel ft_{FtSensorSpec()};
  int s_force_ = -1, s_torque_ = -1, site_tn_ = -1, site_sensor_ = -1;
};

}  // namespace gcmsc::sim
