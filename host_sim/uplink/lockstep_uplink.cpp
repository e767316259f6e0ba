// The in-process lockstep uplink (see lockstep_uplink.hpp).
#include "host_sim/uplink/lockstep_uplink.hpp"

namespace gcmsc::uplink::host {

LockstepUplink::LockstepUplink(const linkemu::LinkEmuConfig& up, const linkemu::LinkEmuConfig& down,
                               std::uint8_t station)
    : up_(up), down_(down) {
  up_port_.self = this;
  up_port_.emu = &up_;
  down_port_.self = this;
  down_port_.emu = &down_;
  down_port_.only = station;
}

void LockstepUplink::Port::send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) {
  if ((only == 0 || dst == only) && !self->cut) emu->push(now, d, n);
}

DatagramPort& LockstepUplink::stationPort(double now) {
  up_port_.now = now;
  return up_port_;
}

void LockstepUplink::remoteCycle(double now, RemoteSite& site, PrimitiveHost& host) {
  while (up_.pop(now, b_)) {
    if (cut) continue;
    std::uint8_t src = 0;
    (void)site.onDatagram(b_.data(), b_.size(), now, src);
  }
  down_port_.now = now;
  site.tick(now, host, down_port_);
}

bool LockstepUplink::popDown(double now, std::vector<std::uint8_t>& out) {
  while (down_.pop(now, out))
    if (!cut) return true;
  return false;
}

}  // namespace gcmsc::uplink::host
