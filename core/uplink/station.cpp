// Local-site end of the uplink (see station.hpp).
#include "core/uplink/station.hpp"

namespace gcmsc::uplink {

Station::Station(std::uint8_t id, const MacPort& key, const LinkConfig& cfg,
                 std::uint64_t first_packet)
    : link_(id, kRemote, key, cfg, first_packet) {}

SendStatus Station::sendPrimitive(MsgType type, const PrimitiveCommand& c, double now,
                                  DatagramPort& port) {
  if (type != MsgType::kStart && type != MsgType::kQueue) return SendStatus::kNotReliable;
  if (link_.windowFull()) return SendStatus::kWindowFull;
  const std::size_t n = encode(c, enc_.data(), enc_.size());
  if (n == 0) return SendStatus::kTooLarge;
  return link_.sendReliable(type, enc_.data(), n, now, port);
}

SendStatus Station::sendSimple(MsgType type, const SimpleCommand& c, double now,
                               DatagramPort& port) {
  if (type != MsgType::kStop && type != MsgType::kAbort && type != MsgType::kStatusRequest &&
      type != MsgType::kAuthorityRequest && type != MsgType::kAuthorityRelease) {
    return SendStatus::kNotReliable;
  }
  if (link_.windowFull()) return SendStatus::kWindowFull;
  const std::size_t n = encode(c, enc_.data(), enc_.size());
  if (n == 0) return SendStatus::kTooLarge;
  return link_.sendReliable(type, enc_.data(), n, now, port);
}

SendStatus Station::sendGripper(const GripperOrder& g, double now, DatagramPort& port) {
  if (link_.windowFull()) return SendStatus::kWindowFull;
  const std::size_t n = encode(g, enc_.data(), enc_.size());
  if (n == 0) return SendStatus::kTooLarge;
  return link_.sendReliable(MsgType::kGripper, enc_.data(), n, now, port);
}

}  // namespace gcmsc::uplink
