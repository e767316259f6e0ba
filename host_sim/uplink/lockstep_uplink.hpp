// An in-process uplink between one station and core's RemoteSite, stepped in lockstep with a
// simulated plant: the station's datagrams go through one link emulator (host_sim/linkemu) to the
// remote, the remote's to that station through another, both in the link's time (the plant's
// simulated time since the run started). No socket, no wall clock: a run is a pure function of
// its inputs and the emulators' seeds. Used where a campaign needs the uplink's own state
// machines in the outcome: gcmsc-faults' uplink classes (tools/campaign/uplink_faults.cpp) and
// gcmsc-umi's Monte-Carlo samples with link.* draws (tools/umi/predict_uplink.cpp).
//
// Order of one servo cycle, after the plant's tick at link time now (the card's command task
// runs after the frame's primitive and servo):
//   remoteCycle(now, site, host): the uplink datagrams due by now to site.onDatagram, then
//     site.tick(now, host, ...): its sends enter the downlink;
//   then the station: popDown(now, ...) for what is due to it, its own sends via stationPort(now).
#pragma once

#include <cstdint>
#include <vector>

#include "core/uplink/remote_site.hpp"
#include "host_sim/linkemu/link_emu.hpp"

namespace gcmsc::uplink::host {

class LockstepUplink {
 public:
  /// @param up the station -> remote direction; @param down remote -> station; @param station
  /// the station's id (the remote's datagrams to any other station are not carried)
  LockstepUplink(const linkemu::LinkEmuConfig& up, const linkemu::LinkEmuConfig& down,
                 std::uint8_t station = kStation1);

  /// The station's DatagramPort for sends at link time now [s].
  DatagramPort& stationPort(double now);
  /// The uplink datagrams due by now to site, then site's tick with host (its sends go down).
  void remoteCycle(double now, RemoteSite& site, PrimitiveHost& host);
  /// The next downlink datagram due by now for the station.
  bool popDown(double now, std::vector<std::uint8_t>& out);

  /// A cut link (a loss of signal both ways): while set, nothing is sent into either direction
  /// and what falls due is dropped, on top of the emulators' own impairments.
  bool cut = false;

  [[nodiscard]] const linkemu::LinkEmuCounters& upCounters() const { return up_.counters(); }
  [[nodiscard]] const linkemu::LinkEmuCounters& downCounters() const { return down_.counters(); }

 private:
  struct Port final : DatagramPort {
    LockstepUplink* self = nullptr;
    linkemu::LinkEmu* emu = nullptr;
    std::uint8_t only = 0;  ///< 0: every destination; else only this one
    double now = 0.0;
    void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override;
  };
  linkemu::LinkEmu up_, down_;
  Port up_port_, down_port_;
  std::vector<std::uint8_t> b_;
};

}  // namespace gcmsc::uplink::host
