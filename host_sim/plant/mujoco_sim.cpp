#include "host_sim/plant/mujoco_sim.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <mutex>

namespace gcmsc::sim {

namespace {

// MuJoCo's default handlers print and exit(); ours record the text so that the step reports a
// fault and the caller keeps its log. The record is per thread (MuJoCo calls back on the caller).
thread_local std::string t_last_error;
thread_local std::string t_last_warning;
thread_local int t_errors = 0;
thread_local int t_warnings = 0;

void onError(const char* msg) {
  t_last_error = msg;
  ++t_errors;
}
void onWarning(const char* msg) {
  t_last_warning = msg;
  ++t_warnings;
}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onError;
    mju_user_warning = onWarning;
  });
}

}  // namespace

const char* simFaultName(SimFault f) {
  switch (f) {
    case SimFault::kNone:
      return "none";
    case SimFault::kNonFinite:
      return "nonFinite";
    case SimFault::kWarning:
      return "mujocoWarning";
    case SimFault::kError:
      return "mujocoError";
  }
  return "?";
}

struct MujocoSim::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

mjModel* loadMjcf(const std::string& xml, std::string* error) {
  installHandlers();
  // 2.2.2 has no mj_addBufferVFS: make an empty file in a VFS and copy the text into it. The VFS
  // is ~2 MB, so it lives on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "gcmsc_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    if (error) *error = "cannot create the in-memory MJCF file";
    return nullptr;
  }
  const int idx = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(kName, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (m == nullptr && error) *error = std::string("MJCF rejected by MuJoCo: ") + err;
  return m;
}

std::unique_ptr<MujocoSim> MujocoSim::fromXml(const std::string& xml, std::string* error) {
  mjModel* m = loadMjcf(xml, error);
  if (m == nullptr) return nullptr;
  // No geom can ever touch another (every contype/conaffinity 0, no explicit pair; the arm's
  // scenes so far): collision detection would find nothing each step, so it is switched off.
  // Same state, fewer cycles (host_sim/sim/README.md, speed).
  int contype = 0, conaffinity = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    contype |= m->geom_contype[g];
    conaffinity |= m->geom_conaffinity[g];
  }
  if (m->npair == 0 && (contype == 0 || conaffinity == 0)) m->opt.disableflags |= mjDSBL_CONTACT;
  std::unique_ptr<MujocoSim> s(new MujocoSim());
  s->impl_ = new Impl{m, mj_makeData(m)};
  mj_forward(m, s->impl_->d);
  return s;
}

MujocoSim::~MujocoSim() {
  if (impl_) {
    mj_deleteData(impl_->d);
    mj_deleteModel(impl_->m);
    delete impl_;
  }
}

double MujocoSim::timestep() const {
  return impl_->m->opt.timestep;
}
double MujocoSim::time() const {
  return impl_->d->time;
}
int MujocoSim::nq() const {
  return impl_->m->nq;
}
int MujocoSim::nv() const {
  return impl_->m->nv;
}
int MujocoSim::nu() const {
  return impl_->m->nu;
}
int MujocoSim::jointId(const char* n) const {
  return mj_name2id(impl_->m, mjOBJ_JOINT, n);
}
int MujocoSim::bodyId(const char* n) const {
  return mj_name2id(impl_->m, mjOBJ_BODY, n);
}
int MujocoSim::siteId(const char* n) const {
  return mj_name2id(impl_->m, mjOBJ_SITE, n);
}
int MujocoSim::sensorId(const char* n) const {
  return mj_name2id(impl_->m, mjOBJ_SENSOR, n);
}
int MujocoSim::equalityId(const char* n) const {
  return mj_name2id(impl_->m, mjOBJ_EQUALITY, n);
}
int MujocoSim::jointQposAdr(int j) const {
  return impl_->m->jnt_qposadr[j];
}
int MujocoSim::jointDofAdr(int j) const {
  return impl_->m->jnt_dofadr[j];
}
double MujocoSim::dofArmature(int d) const {
  return impl_->m->dof_armature[d];
}
double MujocoSim::dofDamping(int d) const {
  return impl_->m->dof_damping[d];
}
double MujocoSim::dofFrictionLoss(int d) const {
  return impl_->m->dof_frictionloss[d];
}
void MujocoSim::jointRange(int j, double out[2]) const {
  out[0] = impl_->m->jnt_range[2 * j];
  out[1] = impl_->m->jnt_range[2 * j + 1];
}
void MujocoSim::actuatorCtrlRange(int a, double out[2]) const {
  out[0] = impl_->m->actuator_ctrlrange[2 * a];
  out[1] = impl_->m->actuator_ctrlrange[2 * a + 1];
}
double* MujocoSim::qpos() {
  return impl_->d->qpos;
}
const double* MujocoSim::qpos() const {
  return impl_->d->qpos;
}
double* MujocoSim::qvel() {
  return impl_->d->qvel;
}
const double* MujocoSim::qacc() const {
  return impl_->d->qacc;
}
double* MujocoSim::ctrl() {
  return impl_->d->ctrl;
}
double* MujocoSim::qfrcApplied() {
  return impl_->d->qfrc_applied;
}
double* MujocoSim::xfrcApplied(int b) {
  return impl_->d->xfrc_applied + 6 * b;
}
const double* MujocoSim::qfrcBias() const {
  return impl_->d->qfrc_bias;
}
const double* MujocoSim::qfrcPassive() const {
  return impl_->d->qfrc_passive;
}
void MujocoSim::fullMassMatrix(double* out) const {
  mj_fullM(impl_->m, out, impl_->d->qM);
}
const double* MujocoSim::sensorData(int s) const {
  return impl_->d->sensordata + impl_->m->sensor_adr[s];
}
namespace {
bool inSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return root == 0;
}
}  // namespace

void MujocoSim::weldTorqueCorrection(int site, double out[3]) const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  out[0] = out[1] = out[2] = 0.0;
  const int root = m->site_bodyid[site];
  double delta[3] = {0.0, 0.0, 0.0};  // world torque: true minus what 2.2.2 put on the subtree
  // The equality rows come first in efc, in equality order (as mj_rnePostConstraint walks them).
  int i = 0;
  while (i < d->ne) {
    const int id = d->efc_id[i];
    const int type = m->eq_type[id];
    if (type == mjEQ_CONNECT) {
      i += 3;
      continue;
    }
    if (type != mjEQ_WELD) {
      ++i;
      continue;
    }
    const double* data = m->eq_data + mjNEQDATA * id;
    const int b1 = m->eq_obj1id[id];
    const int b2 = m->eq_obj2id[id];
    const double* f = d->efc_force + i + 3;  // the rotational rows
    // J_rot = torquescale/2 * imag(neg(q2) * (0, w) * q1 * relpose) as a matrix of w.
    mjtNum q[4], q2n[4];
    mju_mulQuat(q, d->xquat + 4 * b1, data + 6);
    mju_negQuat(q2n, d->xquat + 4 * b2);
    mjtNum jr[9];
    for (int c = 0; c < 3; ++c) {
      mjtNum ax[3] = {0.0, 0.0, 0.0};
      ax[c] = 1.0;
      mjtNum t2[4], t3[4];
      mju_mulQuatAxis(t2, q2n, ax);
      mju_mulQuat(t3, t2, q);
      for (int r = 0; r < 3; ++r) jr[3 * r + c] = 0.5 * data[10] * t3[r + 1];
    }
    mjtNum tau[3];  // the torque the weld applies to body1 (body2 gets -tau)
    mju_mulMatTVec(tau, jr, f, 3, 3);
    // 2.2.2 applied +f to body1 and -f to body2 as world torques.
    const bool in1 = b1 > 0 && inSubtree(m, b1, root);
    const bool in2 = b2 > 0 && inSubtree(m, b2, root);
    for (int k = 0; k < 3; ++k) {
      const double err = tau[k] - f[k];
      if (in1) delta[k] += err;
      if (in2) delta[k] -= err;
    }
    i += 6;
  }
  // A torque sensor reads the subtree's cfrc_int, which counts cfrc_ext with a minus sign.
  mjtNum dl[3];
  mju_mulMatTVec(dl, d->site_xmat + 9 * site, delta, 3, 3);
  for (int k = 0; k < 3; ++k) out[k] = -dl[k];
}

int MujocoSim::sensorDim(int s) const {
  return impl_->m->sensor_dim[s];
}

Eigen::Isometry3d MujocoSim::bodyPose(int b) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const double* r = impl_->d->xmat + 9 * b;  // row-major 3x3
  const double* p = impl_->d->xpos + 3 * b;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.matrix()(i, j) = r[3 * i + j];
    t.matrix()(i, 3) = p[i];
  }
  return t;
}

Eigen::Isometry3d MujocoSim::sitePose(int s) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const double* r = impl_->d->site_xmat + 9 * s;
  const double* p = impl_->d->site_xpos + 3 * s;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.matrix()(i, j) = r[3 * i + j];
    t.matrix()(i, 3) = p[i];
  }
  return t;
}

// 2.2.2 keeps eq_active in mjModel (3.x moved it to mjData).
void MujocoSim::setEqualityActive(int eq, bool a) {
  impl_->m->eq_active[eq] = a ? 1 : 0;
}
bool MujocoSim::equalityActive(int eq) const {
  return impl_->m->eq_active[eq] != 0;
}

void MujocoSim::forward() {
  mj_forward(impl_->m, impl_->d);
}

void MujocoSim::resetToQpos0() {
  mj_resetData(impl_->m, impl_->d);
  mj_forward(impl_->m, impl_->d);
}

SimFault MujocoSim::step() {
  const int errors_before = t_errors;
  const int warnings_before = t_warnings;
  mjData* d = impl_->d;
  int warn_count_before = 0;
  for (int i = 0; i < mjNWARNING; ++i) warn_count_before += d->warning[i].number;
  mj_step(impl_->m, d);
  if (t_errors != errors_before) {
    message_ = t_last_error;
    return SimFault::kError;
  }
  int warn_count = 0;
  for (int i = 0; i < mjNWARNING; ++i) warn_count += d->warning[i].number;
  if (warn_count != warn_count_before || t_warnings != warnings_before) {
    message_ = t_warnings != warnings_before ? t_last_warning : std::string("MuJoCo warning");
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number > 0) {
        static const char* kNames[mjNWARNING] = {"inertia", "contactfull", "cnstrfull", "vgeomfull",
                                                 "badqpos", "badqvel",     "badqacc",   "badctrl"};
        message_ += std::string(" [") + kNames[i] + "]";
      }
    }
    return SimFault::kWarning;
  }
  const mjModel* m = impl_->m;
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) {
      message_ = "non-finite qpos";
      return SimFault::kNonFinite;
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i]) || !std::isfinite(d->qacc[i])) {
      message_ = "non-finite qvel/qacc";
      return SimFault::kNonFinite;
    }
  }
  return SimFault::kNone;
}

}  // namespace gcmsc::sim
