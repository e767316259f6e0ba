// The remote site's hosts on a WorldRunner (see world_hosts.hpp).
#include "host_sim/sim/world_hosts.hpp"

#include <utility>

namespace gcmsc::sim {

using uplink::ReplyCode;

ValidationError WorldPrimitiveHost::start(const GcmscParams& p) {
  // The previous primitive's final status, for the result line printed after this tick.
  prev_ = r_.status();
  prev_env_ = r_.envValue();
  prev_unit_ = r_.progress().env_unit;
  started_ = true;
  const ValidationError e = r_.start(p);
  if (!r_.lastChange().empty()) change_ = r_.lastChange();
  return e;
}

std::string WorldPrimitiveHost::takeChange() {
  return std::exchange(change_, std::string());
}

ReplyCode WorldGripperHost::start(const uplink::GripperOrder& o) {
  SimRunner& s = r_.runner();
  if (!s.gripperFitted()) return ReplyCode::kNoGripper;
  switch (s.startGripper(gripperRequestOf(o))) {
    case board::GripperRequestError::kOk:
      return ReplyCode::kAccepted;
    case board::GripperRequestError::kWidth:
      return ReplyCode::kBadGripperWidth;
    case board::GripperRequestError::kForceLimit:
      return ReplyCode::kBadGripperForceLimit;
    case board::GripperRequestError::kSpeed:
      return ReplyCode::kBadGripperSpeed;
    case board::GripperRequestError::kTimeout:
      return ReplyCode::kBadGripperTimeout;
    case board::GripperRequestError::kBusy:
      break;
  }
  return ReplyCode::kBusy;
}

uplink::GripperReport WorldGripperHost::report() const {
  const board::GripperCommand& g = r_.runner().gripper();
  uplink::GripperReport rep;
  rep.result = gripperResultCodeOf(g.result());
  rep.faults = g.faults();
  rep.width_m = g.finalWidth();
  rep.force_n = g.finalForce();
  rep.elapsed_s = g.elapsed();
  return rep;
}

}  // namespace gcmsc::sim
