// The local-site end of the uplink: encodes commands onto a reliable Link to the remote site
// and hands back what the remote sends (replies, results, authority notices in stream order;
// status reports as they come). Core code so the operator station, host_sim and the tests
// share one implementation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/uplink/link.hpp"
#include "core/uplink/messages.hpp"

namespace gcmsc::uplink {

class Station {
 public:
  /// @param id kStation1 or kStation2; @param key shared with the remote
  Station(std::uint8_t id, const MacPort& key, const LinkConfig& cfg,
          std::uint64_t first_packet = 1);

  /// kStart (type == kStart) or kQueue a primitive.
  [[nodiscard]] SendStatus sendPrimitive(MsgType type, const PrimitiveCommand& c, double now,
                                         DatagramPort& port);
  /// kStop, kAbort, kStatusRequest, kAuthorityRequest, kAuthorityRelease.
  [[nodiscard]] SendStatus sendSimple(MsgType type, const SimpleCommand& c, double now,
                                      DatagramPort& port);
  /// kGripper: a gripper command.
  [[nodiscard]] SendStatus sendGripper(const GripperOrder& g, double now, DatagramPort& port);

  /// One datagram from the remote. A status report lands in `status` (got_status set);
  /// reliable messages wait for popDelivered().
  [[nodiscard]] DecodeStatus onDatagram(const std::uint8_t* data, std::size_t len, double now,
                                        Message& status, bool& got_status) {
    return link_.onDatagram(data, len, now, status, got_status);
  }
  [[nodiscard]] bool popDelivered(Message& out) { return link_.popDelivered(out); }
  void poll(double now, DatagramPort& port) { link_.poll(now, port); }

  [[nodiscard]] Link& link() { return link_; }
  [[nodiscard]] const Link& link() const { return link_; }
  [[nodiscard]] std::uint8_t id() const { return link_.self(); }

 private:
  Link link_;
  std::array<std::uint8_t, kMaxPayload> enc_{};
};

}  // namespace gcmsc::uplink
