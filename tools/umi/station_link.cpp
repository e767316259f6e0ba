// What gcmsc-umi send and monitor share (see station_link.hpp).
#include "tools/umi/station_link.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "host_sim/uplink/port_text.hpp"
#include "tools/umi/station_options.hpp"

namespace gcmsc::umi {
namespace {

using namespace gcmsc::uplink;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) {
  g_signal = sig;
}

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

StationLink::StationLink() {
  port_.self = this;
}
StationLink::~StationLink() = default;

void StationLink::makeStation(const SendOptions& opt, std::uint64_t first_packet) {
  // Retransmit above the emulated round trip; declare the link lost well above it.
  LinkConfig lc;
  const auto& e = opt.emu;
  const double rtt = 2 * (e.delay + e.jitter + e.reorder * e.reorder_hold);
  lc.rto = std::max(0.3, 1.25 * rtt + 0.2);
  lc.link_timeout = std::max(20.0, 3 * rtt);
  link_timeout_ = lc.link_timeout;
  // Reconnect wait (default): the link timeout again (max(20 s, 3 round trips)) for the link
  // to come back, plus one retransmission timeout and one round trip for a live remote's
  // retransmitted results to arrive (the remote retransmits on its own timer, the same
  // estimator as this station's, and does not know when the link returns): 44 s at the 8 s
  // ground round trip, 20.3 s on loopback. By then the remote's own link timeout (20 s by
  // default) has ended a running primitive with link_loss and it holds; a longer wait mostly
  // waits for a link that is not coming back.
  reconnect_wait_ = opt.reconnect_wait >= 0 ? opt.reconnect_wait : link_timeout_ + lc.rto + rtt;
  st_ = std::make_unique<Station>(opt.station, *mac_, lc, first_packet);
}

bool StationLink::openLockstep(const SendOptions& opt, const Key& key,
                               uplink::host::LockstepUplink& net) {
  opt_ = &opt;
  if (const std::string e = linkemu::check(opt.emu); !e.empty()) {
    std::fprintf(stderr, "gcmsc-umi: link emulation: %s\n", e.c_str());
    return false;
  }
  if (!log_.open(opt.log_file)) {
    std::fprintf(stderr, "gcmsc-umi: cannot write session log %s\n", opt.log_file.c_str());
    return false;
  }
  mac_ = std::make_unique<SodiumMac>(key);
  makeStation(opt, 1);
  net_ = &net;
  emulate_ = true;
  return true;
}

void StationLink::EmuPort::send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) {
  if (self->emulate_)
    self->up_->push(now, d, n);
  else
    self->direct_->send(dst, d, n);
}

bool StationLink::open(const SendOptions& opt) {
  opt_ = &opt;
  std::string err;
  if (!sodiumInit()) {
    std::fprintf(stderr, "gcmsc-umi: libsodium cannot be initialised\n");
    return false;
  }
  const auto key = host::loadKeyFile(opt.key_file, err);
  if (!key) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return false;
  }
  const auto remote = host::parseAddress(opt.remote, err);
  const auto bind = remote ? host::parseAddress(opt.bind, err) : std::nullopt;
  if (!remote || !bind) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return false;
  }
  if (const std::string e = linkemu::check(opt.emu); !e.empty()) {
    std::fprintf(stderr, "gcmsc-umi: link emulation: %s\n", e.c_str());
    return false;
  }
  sock_ = std::make_unique<UdpSocket>();
  if (!host::openSocket(*sock_, *bind, err)) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return false;
  }
  if (!log_.open(opt.log_file)) {
    std::fprintf(stderr, "gcmsc-umi: cannot write session log %s\n", opt.log_file.c_str());
    return false;
  }
  mac_ = std::make_unique<SodiumMac>(*key);
  // Packet numbers continue above any earlier session under the same key (replay window).
  const auto first_packet =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  makeStation(opt, first_packet);
  direct_ = std::make_unique<UdpStationPort>(*sock_, *remote);
  const auto& e = opt.emu;
  emulate_ = linkemu::impairs(e);
  linkemu::LinkEmuConfig upc = e, downc = e;
  downc.seed = downlinkSeed(e.seed);  // each direction its own random stream
  up_ = std::make_unique<linkemu::LinkEmu>(upc);
  down_ = std::make_unique<linkemu::LinkEmu>(downc);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  t0_ = wallNow();
  return true;
}

double StationLink::now() const {
  return net_ ? lockstep_now_ : (wallNow() - t0_) * opt_->time_scale;
}

DatagramPort& StationLink::port(double t) {
  if (net_) return net_->stationPort(t);
  port_.now = t;
  return port_;
}

void StationLink::exchange(double t, double wait_s, const std::function<void(const Message&)>& on) {
  auto handle = [&](const std::uint8_t* d, std::size_t len) {
    Message m;
    bool got = false;
    const DecodeStatus ds = st_->onDatagram(d, len, t, m, got);
    if (ds != DecodeStatus::kOk && ds != DecodeStatus::kDuplicate && ds != DecodeStatus::kReplayed)
      say(t, "rejected", std::string("\"reason\":\"") + toString(ds) + "\"",
          std::string("rx rejected: ") + toString(ds));
    if (got) on(m);
    while (st_->popDelivered(m)) on(m);
  };
  if (net_) {
    while (net_->popDown(t, b_)) handle(b_.data(), b_.size());
    return;
  }
  if (emulate_) {
    while (up_->pop(t, b_)) direct_->send(kRemote, b_.data(), b_.size());
  }
  std::uint8_t buf[kMaxFrame + 64];
  sockaddr_in from{};
  const long n = sock_->receive(buf, sizeof buf, from, wait_s);
  if (emulate_) {
    if (n >= 0) down_->push(t, buf, static_cast<std::size_t>(n));
    while (down_->pop(t, b_)) handle(b_.data(), b_.size());
  } else if (n >= 0) {
    handle(buf, static_cast<std::size_t>(n));
  }
}

void StationLink::poll(double t) {
  st_->poll(t, port(t));
  const Link& l = st_->link();
  const bool heard = l.everHeard();
  // Never heard: the session's start counts as the last time the remote was heard.
  const bool lost = heard ? !l.alive(t) : t > link_timeout_;
  if (lost && !lost_) {
    lost_ = true;
    if (down_since_ < 0) {
      down_since_ = t;
      delivered_mark_ = l.counters().delivered;
    }
    const std::string wait =
        std::isfinite(reconnect_wait_)
            ? "waiting up to " + num(reconnect_wait_) +
                  " s for it to come back (--reconnect-wait), retransmitting"
            : "still listening and retransmitting until quit (--reconnect-wait S gives up)";
    say(t, "link",
        "\"alive\":false,\"heard\":" + std::string(heard ? "true" : "false") +
            ",\"reconnect_wait\":" + num(reconnect_wait_),
        "link lost: nothing authenticated from the remote " +
            (heard ? "for " + num(link_timeout_) + " s"
                   : "since the session started (" + num(link_timeout_) + " s)") +
            "; the remote ends a primitive this station supervises with link_loss once its own "
            "link timeout passes, flushes its queue and holds (docs/uplink.md, Link loss); " +
            wait);
  } else if (!lost && lost_) {
    lost_ = false;
    probe_due_ = true;
    say(t, "link", "\"alive\":true",
        "link back: the remote is heard again; waiting for its reliable stream to resume");
  }
  if (down_since_ >= 0 && !lost_ && l.counters().delivered > delivered_mark_) {
    say(t, "link", "\"alive\":true,\"resumed\":true",
        "link resumed: the remote's messages are delivered again, " + num(t - down_since_) +
            " s after the loss");
    down_since_ = -1;
    probe_due_ = false;
  }
}

bool StationLink::takeRestart() {
  const Link& l = st_->link();
  if (l.restarts() == restarts_seen_) return false;
  restarts_seen_ = l.restarts();
  char epoch[24];
  std::snprintf(epoch, sizeof epoch, "%016llx", static_cast<unsigned long long>(l.epoch()));
  const double t = now();
  say(t, "restart",
      std::string("\"epoch\":\"") + epoch +
          "\",\"dropped\":" + std::to_string(l.droppedAtRestart()),
      std::string("remote restarted: new session epoch ") + epoch + "; " +
          std::to_string(l.droppedAtRestart()) +
          " unacknowledged command(s) dropped, not re-sent; a restarted remote holds nothing: "
          "no authority, no queue, nothing running");
  // The link is up again: the remote is heard in its new session.
  lost_ = false;
  down_since_ = -1;
  probe_due_ = false;
  return true;
}

std::string StationLink::downText(double t) const {
  if (down_since_ < 0) return "link up";
  const Link& l = st_->link();
  std::string s = "link lost at " + num(down_since_) + " s (" +
                  (l.everHeard() ? "remote last heard at " + num(l.lastHeard()) + " s"
                                 : std::string("remote never heard")) +
                  ")";
  if (lost_)
    s += " and not back within " + num(t - down_since_) + " s";
  else
    s += "; the remote is heard again but its reliable stream did not resume within " +
         num(t - down_since_) +
         " s (a restarted remote? its stream does not resynchronise: docs/uplink.md, Known "
         "limit)";
  return s;
}

void StationLink::say(double t, const char* event, const std::string& fields,
                      const std::string& text, bool print) {
  if (print) {
    std::printf("[%8.2f s] %s\n", t, text.c_str());
    std::fflush(stdout);
  }
  log_.record(t, event, fields, text);
}

void StationLink::sayStart(const std::string& fields, const std::string& text, bool print) {
  const auto& e = opt_->emu;
  std::ostringstream f;
  f << fields << (fields.empty() ? "" : ",") << "\"station\":" << int(opt_->station)
    << ",\"remote\":\"" << jsonEscape(opt_->remote) << "\",\"delay\":" << num(e.delay)
    << ",\"jitter\":" << num(e.jitter) << ",\"loss\":" << num(e.loss) << ",\"dup\":" << num(e.dup)
    << ",\"reorder\":" << num(e.reorder) << ",\"seed\":" << e.seed
    << ",\"outage_start\":" << num(e.outage_start) << ",\"outage_length\":" << num(e.outage_length)
    << ",\"link_timeout\":" << num(link_timeout_) << ",\"reconnect_wait\":" << num(reconnect_wait_)
    << ",\"time_scale\":" << num(opt_->time_scale);
  std::string t = text + " to " + opt_->remote + " as station " + std::to_string(opt_->station);
  if (emulate_)
    t += " through link emulation delay " + num(e.delay) + " s jitter " + num(e.jitter) +
         " s loss " + num(e.loss);
  if (e.outage_length > 0)
    t += " outage " + num(e.outage_start) + " s for " + num(e.outage_length) + " s";
  say(0, "session", f.str(), t, print);
}

int StationLink::sayEnd(int exit_code, const std::string& why) {
  end_why_ = why;
  const auto& c = st_->link().counters();
  const linkemu::LinkEmuCounters& up = net_ ? net_->upCounters() : up_->counters();
  const linkemu::LinkEmuCounters& down = net_ ? net_->downCounters() : down_->counters();
  std::ostringstream e;
  e << "\"tx_frames\":" << c.tx_frames << ",\"retransmissions\":" << c.retransmissions
    << ",\"rx_rejected\":" << c.rx.rejected() << ",\"emu_dropped_up\":" << up.dropped
    << ",\"emu_dropped_down\":" << down.dropped << ",\"emu_outage_up\":" << up.outage
    << ",\"emu_outage_down\":" << down.outage << ",\"exit\":" << exit_code << ",\"why\":\""
    << jsonEscape(why) << "\"";
  say(now(), "end", e.str(),
      "end: " + why + ", exit " + std::to_string(exit_code) + ", " + std::to_string(c.tx_frames) +
          " frames sent, " + std::to_string(c.retransmissions) + " retransmissions, " +
          std::to_string(c.rx.rejected()) + " received frames rejected");
  return exit_code;
}

int StationLink::interrupted() {
  return static_cast<int>(g_signal);
}

}  // namespace gcmsc::umi
