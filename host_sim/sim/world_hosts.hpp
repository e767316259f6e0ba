// What core's RemoteSite needs from a WorldRunner (world.hpp): its primitive (PrimitiveHost) and
// the live scene's CAN gripper (GripperHost). Shared by gcmsc-sim --remote (remote.cpp, over UDP)
// and gcmsc-umi's Monte-Carlo samples with link draws (tools/umi/predict_uplink.cpp, in lockstep),
// so that both remotes start, stop and report the same way.
#pragma once

#include <string>

#include "core/uplink/remote_site.hpp"
#include "host_sim/sim/world.hpp"

namespace gcmsc::sim {

/// The remote's PrimitiveHost: the world runner's primitive on the MuJoCo plant.
class WorldPrimitiveHost final : public uplink::PrimitiveHost {
 public:
  explicit WorldPrimitiveHost(WorldRunner& r) : r_(r) {}
  [[nodiscard]] ValidationError start(const GcmscParams& p) override;
  void abort(GcmscResult cause) override { r_.abort(cause); }
  [[nodiscard]] const GcmscStatus& status() const override { return r_.status(); }
  /// The scene change of the last start (for the caller to print), then cleared.
  std::string takeChange();
  /// The status of the primitive that ended last: the one before a start() during the tick
  /// (until clearStarted()), else the current one.
  const GcmscStatus& ended() const { return started_ ? prev_ : r_.status(); }
  /// Its environment value and unit (the scene may have changed since).
  double endedEnv() const { return started_ ? prev_env_ : r_.envValue(); }
  const std::string& endedUnit() const { return started_ ? prev_unit_ : r_.progress().env_unit; }
  void clearStarted() { started_ = false; }

 private:
  WorldRunner& r_;
  GcmscStatus prev_;
  double prev_env_ = 0.0;
  std::string prev_unit_;
  std::string change_;
  bool started_ = false;
};

/// The remote's GripperHost: the executive's gripper command on the live scene's CAN gripper
/// (none on the direct path or in a scene without fingers: kNoGripper).
class WorldGripperHost final : public uplink::GripperHost {
 public:
  explicit WorldGripperHost(WorldRunner& r) : r_(r) {}
  [[nodiscard]] uplink::ReplyCode start(const uplink::GripperOrder& o) override;
  void abort() override { r_.runner().abortGripper(); }
  [[nodiscard]] uplink::GripperReport report() const override;

 private:
  WorldRunner& r_;
};

}  // namespace gcmsc::sim
