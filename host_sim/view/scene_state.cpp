#include "host_sim/view/scene_state.hpp"

#include "core/geometry/geometry.hpp"
#include "host_sim/sim/runner.hpp"

namespace gcmsc::view {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}

SceneState sampleState(const sim::SimRunner& r, const std::string& task_name) {
  SceneState s;
  Overlays& o = s.ov;
  o.task = task_name;
  const sim::ArmPlant* plant = r.plant();
  if (!plant) return s;
  const sim::MujocoSim& m = plant->sim();
  s.sim_t = plant->time();
  s.qpos.assign(m.qpos(), m.qpos() + m.nq());
  o.env = r.envValue();
  o.env_unit = r.progress().env_unit;
  const GcmscStatus& st = r.status();
  o.t = st.time;
  o.segment = toString(st.segment);
  o.result = toString(st.result);
  o.monitor = toString(st.nearest_monitor);
  o.ratio = st.nearest_ratio;
  o.trdel_mm = st.trDel.translation().norm() * 1000.0;
  o.trdel_deg = equivalentAxisAngle(st.trDel.linear()).angle * kRadToDeg;
  if (st.segment == GcmscSegment::kIdle && st.cycle == 0) return s;
  const GcmscParams& p = r.primitive().params();
  const Transform tn = plant->tnPose();
  const Transform nom = tn * p.trajectory.trNom;
  const Transform force = nom * p.force.trForce;
  o.frame[static_cast<int>(FrameId::kTn)] = tn;
  o.frame[static_cast<int>(FrameId::kNom)] = nom;
  o.frame[static_cast<int>(FrameId::kForce)] = force;
  o.frame[static_cast<int>(FrameId::kTeleop)] = nom * p.teleop.trTeleop;
  o.force_world = force.linear() * st.contact_force.head<3>();
  o.torque_world = force.linear() * st.contact_force.tail<3>();
  o.frames_valid = true;
  return s;
}

}  // namespace gcmsc::view
