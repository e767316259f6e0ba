#include "drivers/devices/gripper.hpp"

namespace gcmsc::can {

std::uint32_t GripperDriver::check(std::int64_t now_ns) const noexcept {
  const GripperRx& g = master_->gripper();
  std::uint32_t f = 0;
  if (master_->bus(protocol::kGripperBus).state() == BusState::kBusOff) f |= kGripperBusOff;
  if (g.counter != master_->syncCounter()) f |= kGripperStale;
  if (g.emcy != 0) f |= kGripperEmcy;
  const std::int64_t last = g.heard ? g.last_heartbeat_ns : fitted_ns_;
  const bool not_operational =
      g.nmt_state != protocol::kNmtOperational && g.nmt_state != protocol::kNmtBootUp;
  if (now_ns - last > std::int64_t{protocol::kHeartbeatTimeoutUs} * 1000 || not_operational)
    f |= kGripperHeartbeat;
  if ((f & kGripperStale) == 0 && (g.status.state == protocol::kGripStateFault || g.status.error)) {
    f |= kGripperDevice;
  }
  return f;
}

}  // namespace gcmsc::can
