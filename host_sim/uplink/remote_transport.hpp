// The remote site's host end of the uplink, shared by gcmsc-sim --remote (MuJoCo plant) and
// gcmsc-uplink-remote (kinematic plant): the two station keys, the UDP socket, core's RemoteSite
// and the downlink's link emulation (one emulator per station; the stations emulate their own
// uplink). The caller owns the loop: it feeds receive() while it waits, and calls flush() and
// site().tick(now, host, port()) once per Cartesian cycle.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/uplink/remote_site.hpp"
#include "host_sim/linkemu/link_emu.hpp"

namespace gcmsc::uplink::host {

struct RemoteTransportConfig {
  std::string listen = "127.0.0.1:4610";
  std::string key1, key2;  ///< key files of stations 1 and 2; without key2 station 2 cannot talk
  RemoteConfig remote;
  linkemu::LinkEmuConfig emu;  ///< downlink emulation (station 2's emulator: seed + 1)
};

class RemoteTransport {
 public:
  RemoteTransport();
  ~RemoteTransport();
  RemoteTransport(const RemoteTransport&) = delete;
  RemoteTransport& operator=(const RemoteTransport&) = delete;

  /// Checks the emulation, loads the keys, binds the socket and makes the remote site (packet
  /// numbers from the wall clock in microseconds: docs/uplink.md, "Known limit"). False: *err.
  bool open(const RemoteTransportConfig& c, std::string& err);
  [[nodiscard]] std::string address() const;  ///< "127.0.0.1:4610"

  RemoteSite& site() { return *site_; }
  /// The remote's DatagramPort: through the station's emulator, or straight to its address.
  DatagramPort& port();

  /// Waits up to timeout_wall [s] for one datagram and hands it to the remote site at time now;
  /// a station's address is learned from a frame that authenticated; rejected datagrams are
  /// logged at most one line a second (RejectLog: counts per reason). False if none came.
  bool receive(double now, double timeout_wall);
  /// At time now: the downlink emulators' due datagrams go out, port() stamps with now, and a
  /// due summary of rejected datagrams is printed.
  void flush(double now);
  /// Prints the summary of rejected datagrams not printed yet (at the end of service).
  void flushRejectLog();
  /// "station 1: N commands, R frames rejected, T retransmissions, D messages dropped (outbox
  /// full); station 2: ..."
  [[nodiscard]] std::string stationSummary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<RemoteSite> site_;
};

/// SIGINT and SIGTERM set a flag that stopRequested() reads (the remotes' loops end on it).
void installStopSignals();
bool stopRequested();
/// Monotonic wall clock [s].
double wallNow();

}  // namespace gcmsc::uplink::host
