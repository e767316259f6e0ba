#include "host_sim/plant/arm_plant.hpp"

#include <cstdio>

#include "core/arm/kinematics.hpp"

namespace gcmsc::sim {

PlantSpec defaultPlantSpec() {
  PlantSpec s;
  // Assumed JR3-class sensor (the paper does not name it): +-200 N, +-20 N m, 1 kHz, small
  // noise, a bias the runner tares at start (as an operator biases the sensor before a task).
  s.ft.range << 200, 200, 400, 20, 20, 20;
  s.ft.noise_std << 0.05, 0.05, 0.08, 0.003, 0.003, 0.003;
  s.ft.bias << 0.8, -0.5, 1.2, 0.04, -0.03, 0.02;
  s.ft.sample_period_s = 0.001;
  return s;
}

double TaskEnv::loadMass(const ArmModel<6>& arm) const {
  const ToolSpec t = scene(arm).tool;
  return t.present ? t.gripper_mass_kg : 0.0;
}

Vec3 TaskEnv::loadCom(const ArmModel<6>& arm) const {
  const ToolSpec t = scene(arm).tool;
  return Vec3(0.0, 0.0, t.sensor_offset_m) + t.gripper_com_m;
}

namespace {

/// The arm whose drive trains have spec's friction factors (the model's where they are 1).
ArmModel<6> variedArm(const ArmModel<6>& arm, const ArmVariation& v) {
  ArmModel<6> a = arm;
  for (std::size_t i = 0; i < 6; ++i) {
    if (v.friction_scale[i] == 1.0) continue;
    LinkDynamics& d = a.dyn[i];
    d.coulomb_pos *= v.friction_scale[i];
    d.coulomb_neg *= v.friction_scale[i];
    d.viscous *= v.friction_scale[i];
  }
  return a;
}

/// The scene with v's payload in the gripper: a body without geoms, rigid with it.
SceneSpec sceneWithPayload(SceneSpec scene, const ArmVariation& v) {
  if (v.payload_mass_kg <= 0.0 || !scene.tool.present) return scene;
  const Vec3 c = scene.tool.gripper_com_m + v.payload_com_m;
  char b[240];
  std::snprintf(b, sizeof b,
                "      <body name=\"payload\" pos=\"%.17g %.17g %.17g\"><inertial pos=\"0 0 0\" "
                "mass=\"%.17g\" diaginertia=\"1e-5 1e-5 1e-5\"/></body>\n",
                c.x(), c.y(), c.z(), v.payload_mass_kg);
  scene.tool.payload_xml += b;
  return scene;
}

}  // namespace

std::unique_ptr<ArmPlant> ArmPlant::create(const ArmModel<6>& arm, TaskEnv& env,
                                           const PlantSpec& spec, std::string* error) {
  std::unique_ptr<ArmPlant> p(new ArmPlant(env));
  SceneSpec scene = env.scene(arm);
  scene.timestep_s = spec.servo_period_s / spec.substeps;
  p->mjcf_ = armMjcf(variedArm(arm, spec.arm), sceneWithPayload(scene, spec.arm));
  p->sim_ = MujocoSim::fromXml(p->mjcf_, error);
  if (!p->sim_) return nullptr;
  p->spec_ = spec;
  MujocoSim& s = *p->sim_;
  const JointVec<6> q0 = env.startJoints();
  for (int i = 0; i < 6; ++i) {
    const std::string jn = "j" + std::to_string(i + 1);
    const int j = s.jointId(jn.c_str());
    if (j < 0) {
      if (error) *error = "model has no joint " + jn;
      return nullptr;
    }
    p->qadr_[static_cast<std::size_t>(i)] = s.jointQposAdr(j);
    p->dadr_[static_cast<std::size_t>(i)] = s.jointDofAdr(j);
    s.qpos()[p->qadr_[static_cast<std::size_t>(i)]] = q0(i);
    const LinkDynamics& d = arm.dyn[static_cast<std::size_t>(i)];
    p->enc_[static_cast<std::size_t>(i)] = EncoderModel({spec.counts_per_motor_rev, d.gear});
    p->amp_[static_cast<std::size_t>(i)] =
        AmplifierModel({spec.amplifier_bandwidth_hz, d.torque_limit});
  }
  p->s_force_ = s.sensorId("ft_force");
  p->s_torque_ = s.sensorId("ft_torque");
  p->site_tn_ = s.siteId("TN");
  p->site_sensor_ = s.siteId("SENSOR");
  if (p->s_force_ < 0 || p->s_torque_ < 0 || p->site_sensor_ < 0) {
    if (error) *error = "model has no wrist force-torque sensor";
    return nullptr;
  }
  if (!env.bind(s, error)) return nullptr;
  env.setInitialState(s);
  s.forward();
  p->ft_ = FtSensorModel(spec.ft);
  (void)p->ft_.update(s.time(), p->ftTruth());
  // Amplifiers start delivering the gravity load of the start posture, as they would after a
  // brake release under a holding servo; the runner settles the arm before the task anyway.
  return p;
}

Vec6 ArmPlant::ftTruth() const {
  Vec6 w;
  const double* f = sim_->sensorData(s_force_);
  const double* t = sim_->sensorData(s_torque_);
  double fix[3];  // MuJoCo 2.2.2 misreads a weld's torque (MujocoSim::weldTorqueCorrection)
  sim_->weldTorqueCorrection(site_sensor_, fix);
  for (int i = 0; i < 3; ++i) {
    w(i) = -f[i];
    w(3 + i) = -(t[i] + fix[i]);
  }
  return w;
}

SimFault ArmPlant::tick(const JointVec<6>& tau_cmd) {
  const double dt = sim_->timestep();
  for (int k = 0; k < spec_.substeps; ++k) {
    for (int i = 0; i < 6; ++i) {
      sim_->ctrl()[i] = amp_[static_cast<std::size_t>(i)].step(tau_cmd(i), dt);
    }
    env_.applyForces(*sim_);
    const SimFault f = sim_->step();
    if (f != SimFault::kNone) return f;
  }
  // mj_step leaves sensordata (and poses) of the state before its last integration, i.e. one
  // plant timestep old: the F/T sample is stamped with that time, so its age says so. (An extra
  // mj_forward per tick would remove the latency and double the cost.)
  (void)ft_.update(sim_->time() - dt, ftTruth());
  return SimFault::kNone;
}

JointVec<6> ArmPlant::trueJoints() const {
  JointVec<6> q;
  MujocoSim& s = const_cast<MujocoSim&>(*sim_);
  for (int i = 0; i < 6; ++i) q(i) = s.qpos()[qadr_[static_cast<std::size_t>(i)]];
  return q;
}

JointVec<6> ArmPlant::trueRates() const {
  JointVec<6> v;
  MujocoSim& s = const_cast<MujocoSim&>(*sim_);
  for (int i = 0; i < 6; ++i) v(i) = s.qvel()[dadr_[static_cast<std::size_t>(i)]];
  return v;
}

JointVec<6> ArmPlant::measuredJoints() const {
  const JointVec<6> q = trueJoints();
  JointVec<6> m;
  for (int i = 0; i < 6; ++i) m(i) = enc_[static_cast<std::size_t>(i)].measure(q(i));
  return m;
}

JointVec<6> ArmPlant::deliveredTorques() const {
  JointVec<6> t;
  for (int i = 0; i < 6; ++i) t(i) = amp_[static_cast<std::size_t>(i)].output();
  return t;
}

Transform ArmPlant::tnPose() const {
  return sim_->sitePose(site_tn_);
}
Transform ArmPlant::sensorPose() const {
  return sim_->sitePose(site_sensor_);
}
Transform ArmPlant::trSensor() const {
  return tnPose().inverse() * sensorPose();
}

}  // namespace gcmsc::sim
