// What `gcmsc-umi send` (session.cpp) and `gcmsc-umi monitor` (console.cpp) share, so that both
// stations run the same code for it: one station's link to a remote site over UDP, through the
// link emulator (host_sim/linkemu) in both directions when the options ask for any impairment
// (--delay --jitter --loss --dup --reorder --seed), the link's timers derived from the emulated
// round trip, the session log (JSON lines; `gcmsc-umi replay` prints it back) with the same
// fields for every command and telemetry message, link-loss notes, and Ctrl-C/SIGTERM turned
// into a flag so that an interrupted session still ends its log with an "end" record. The same
// session runs in lockstep with a simulated remote (openLockstep: a Monte-Carlo sample's link,
// tools/umi/predict_uplink.cpp): the link is then an in-process LockstepUplink and the clock the
// caller's.
#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/uplink/messages.hpp"
#include "core/uplink/station.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"
#include "host_sim/linkemu/link_emu.hpp"
#include "host_sim/uplink/lockstep_uplink.hpp"
#include "tools/umi/session_log.hpp"

namespace gcmsc::umi {

struct SendOptions;

/// The downlink emulator's seed of a station link emulated with seed: each direction its own
/// random stream (the uplink's is seed).
inline std::uint64_t downlinkSeed(std::uint64_t seed) {
  return seed + 7919;
}

/// Hands m, decoded, to h.onStatus(t, StatusReport), h.onReply(t, CommandReply),
/// h.onResult(t, ResultReport) or h.onAuthority(t, AuthorityNotice): the remote's messages that
/// both stations follow. A message of none of these kinds is dropped.
template <class Handler>
void dispatchMessage(double t, const uplink::Message& m, Handler& h) {
  uplink::StatusReport sr;
  uplink::CommandReply cr;
  uplink::ResultReport rr;
  uplink::AuthorityNotice an;
  uplink::GripperReport gr;
  if (m.header.type == uplink::MsgType::kStatus && uplink::decode(m, sr))
    h.onStatus(t, sr);
  else if (uplink::decode(m, cr))
    h.onReply(t, cr);
  else if (uplink::decode(m, rr))
    h.onResult(t, rr);
  else if (uplink::decode(m, an))
    h.onAuthority(t, an);
  else if (uplink::decode(m, gr))
    h.onGripperResult(t, gr);
}

/// One station's session transport: socket, station endpoint, link emulation, log.
class StationLink {
 public:
  StationLink();
  ~StationLink();
  StationLink(const StationLink&) = delete;
  StationLink& operator=(const StationLink&) = delete;

  /// Key, addresses, emulation parameters, socket and log from opt. On failure prints why
  /// (gcmsc-umi: ...) and returns false: the caller exits 2 with nothing sent. Installs the
  /// SIGINT/SIGTERM handler (interrupted()).
  bool open(const SendOptions& opt);
  /// The session over net (opt.emu is the emulation net's emulators apply; it sets the link's
  /// timers as for open()), with key, log from opt.log_file, packet numbers from 1, the clock
  /// set by the caller (setNow), no socket and no signal handlers. False (printed) for a bad
  /// emulation or log.
  bool openLockstep(const SendOptions& opt, const uplink::Key& key,
                    uplink::host::LockstepUplink& net);
  /// Lockstep: the station's time from now on [s].
  void setNow(double t) { lockstep_now_ = t; }

  /// Station seconds since open() (opt.time_scale times the wall clock); lockstep: setNow's.
  [[nodiscard]] double now() const;
  uplink::Station& station() { return *st_; }
  /// The port for the station's sends at time t: the emulated uplink, or the socket.
  uplink::DatagramPort& port(double t);
  [[nodiscard]] bool emulating() const { return emulate_; }

  /// Sends due emulated uplink datagrams, waits up to wait_s for a datagram from the remote,
  /// and gives every message due at t to on(): the status report of an unreliable frame and
  /// each reliable message released in order. Rejected frames are logged ("rejected").
  void exchange(double t, double wait_s, const std::function<void(const uplink::Message&)>& on);
  /// The station's retransmissions, acks, heartbeats; notes link loss, its return and the
  /// resumption of the remote's reliable stream ("link" records, printed).
  ///
  /// Link loss: nothing authenticated from the remote for the link timeout (since the session
  /// started, if the remote was never heard). The link is *down* from then until the remote's
  /// stream resumes: the remote is heard again (link back) *and* a reliable message from it is
  /// delivered in order after that. A restarted remote is heard (fresh packet numbers) but its
  /// stream starts again at seq 1, which this station drops as duplicates, so it never
  /// resumes (docs/uplink.md, "Known limit"). When the link comes back, probeDue() asks the
  /// caller for a status request: a live remote answers it (a delivered reply) even when it
  /// has nothing else to send.
  void poll(double t);
  [[nodiscard]] bool linkLost() const { return lost_; }
  /// Lost, or back without the stream resumed.
  [[nodiscard]] bool linkDown() const { return down_since_ >= 0; }
  /// The link has been down for longer than the reconnect wait: time to give up.
  [[nodiscard]] bool gaveUp(double t) const {
    return down_since_ >= 0 && t - down_since_ > reconnect_wait_;
  }
  /// Why the link is down, for the end record ("link lost at 39.2 s and not back within ...").
  [[nodiscard]] std::string downText(double t) const;
  [[nodiscard]] bool probeDue() const { return probe_due_; }
  /// The remote restarted (the station adopted a new session epoch) since the last call: true
  /// once per restart, after a "restart" record.
  bool takeRestart();
  void probed() { probe_due_ = false; }
  [[nodiscard]] double linkTimeout() const { return link_timeout_; }
  [[nodiscard]] double reconnectWait() const { return reconnect_wait_; }

  /// A log record, printed as "[   t s] text" on stdout when print is set.
  void say(double t, const char* event, const std::string& fields, const std::string& text,
           bool print = true);
  /// The "session" record: fields and text of the caller's, plus station, remote and link.
  void sayStart(const std::string& fields, const std::string& text, bool print);
  /// The "end" record with the link's counters; returns exit_code.
  int sayEnd(int exit_code, const std::string& why);
  /// The reason of the end record ("" before sayEnd).
  [[nodiscard]] const std::string& endWhy() const { return end_why_; }
  /// The signal (SIGINT, SIGTERM) that asked this process to stop, or 0.
  [[nodiscard]] static int interrupted();

 private:
  /// The link's timers from the emulated round trip, the reconnect wait, the station.
  void makeStation(const SendOptions& opt, std::uint64_t first_packet);

  const SendOptions* opt_ = nullptr;
  std::unique_ptr<uplink::SodiumMac> mac_;
  std::unique_ptr<uplink::UdpSocket> sock_;
  std::unique_ptr<uplink::UdpStationPort> direct_;
  std::unique_ptr<uplink::Station> st_;
  std::unique_ptr<linkemu::LinkEmu> up_, down_;
  uplink::host::LockstepUplink* net_ = nullptr;  ///< lockstep: the link (else null)
  double lockstep_now_ = 0;
  std::string end_why_;
  struct EmuPort final : uplink::DatagramPort {
    StationLink* self = nullptr;
    double now = 0;
    void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override;
  } port_;
  SessionLog log_;
  bool emulate_ = false;
  bool lost_ = false;
  double link_timeout_ = 0;
  double reconnect_wait_ = 0;
  double down_since_ = -1;            ///< when the link was lost (down until resumed), or -1
  std::uint32_t delivered_mark_ = 0;  ///< the link's delivered count when it was lost
  bool probe_due_ = false;
  std::uint32_t restarts_seen_ = 0;
  double t0_ = 0;
  std::vector<std::uint8_t> b_;
};

}  // namespace gcmsc::umi
