// A remote site's primitive on an ideal kinematic plant: a real gcmsc::Gcmsc (the same core as
// the board) whose measured joints are its last setpoints (a perfect servo), with a valid,
// zero F/T reading and a still hand controller. No contact forces exist, so force-controlled
// tasks move at their velocity limits until a monitor or a time limit ends them.
//
// This is NOT host_sim's MuJoCo plant (host_sim/sim, gcmsc-sim): it is what the uplink tests and
// the standalone gcmsc-uplink-remote use to exercise the link with the real primitive. The same
// object runs both sides of a comparison (local prediction and remote execution), so identical
// result codes and cycle counts show that the parameter sets arrived intact and ran the same.
#pragma once

#include <memory>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/remote_site.hpp"

namespace gcmsc::uplink::host {

class KinematicPlant {
 public:
  /// A well-conditioned PUMA posture (as the core tests' nominalQ).
  static JointVec<6> homeQ() { return puma560::homeQ(); }

  KinematicPlant() : prim_(std::make_unique<Gcmsc>(puma560::model())), host_(*prim_) {
    host_.setMeasuredJoints(q_);
  }
  /// One Cartesian cycle of the primitive (no-op when it is not running).
  GcmscResult step() {
    GcmscInputs in;
    in.q = q_;
    in.wrench_valid = true;
    in.hand_valid = true;
    GcmscOutputs out;
    const GcmscResult r = prim_->step(in, out);
    if (r == GcmscResult::kRunning) q_ = out.q_cmd;
    host_.setMeasuredJoints(q_);
    return r;
  }
  PrimitiveHost& host() { return host_; }
  Gcmsc& primitive() { return *prim_; }
  const JointVec<6>& q() const { return q_; }

 private:
  JointVec<6> q_ = homeQ();
  std::unique_ptr<Gcmsc> prim_;
  GcmscHost host_;
};

}  // namespace gcmsc::uplink::host
