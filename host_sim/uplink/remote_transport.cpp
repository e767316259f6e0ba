// The remote site's host end of the uplink (remote_transport.hpp).
#include "host_sim/uplink/remote_transport.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>

#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"
#include "host_sim/uplink/port_text.hpp"
#include "host_sim/uplink/reject_log.hpp"

namespace gcmsc::uplink::host {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

void printLine(const std::string& line) {
  if (line.empty()) return;
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

/// Downlink: to the stations directly, or through a link emulator per station.
struct DownPort final : DatagramPort {
  UdpRemotePort& direct;
  linkemu::LinkEmu* emu[kMaxStations] = {nullptr, nullptr};
  double now = 0;
  explicit DownPort(UdpRemotePort& d) : direct(d) {}
  void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override {
    if (dst >= 1 && dst <= kMaxStations && emu[dst - 1])
      emu[dst - 1]->push(now, d, n);
    else
      direct.send(dst, d, n);
  }
};

}  // namespace

struct RemoteTransport::Impl {
  sockaddr_in addr{};
  UdpSocket sock;
  std::optional<SodiumMac> m1, m2;
  std::optional<UdpRemotePort> rport;
  std::optional<DownPort> port;
  std::optional<linkemu::LinkEmu> emu[kMaxStations];
  std::uint8_t buf[kMaxFrame + 64] = {};
  std::vector<std::uint8_t> out;
  RejectLog rejects;
};

RemoteTransport::RemoteTransport() : impl_(std::make_unique<Impl>()) {}
RemoteTransport::~RemoteTransport() = default;

bool RemoteTransport::open(const RemoteTransportConfig& c, std::string& err) {
  if (err = linkemu::check(c.emu); !err.empty()) return false;
  if (c.key1.empty()) {
    err = "--key1 FILE is required";
    return false;
  }
  if (!sodiumInit()) {
    err = "libsodium cannot be initialised";
    return false;
  }
  const auto k1 = loadKeyFile(c.key1, err);
  if (!k1) return false;
  // Without a second station key, station 2 gets a random key nobody knows (it cannot talk).
  const std::optional<Key> k2 =
      c.key2.empty() ? std::optional<Key>(randomKey()) : loadKeyFile(c.key2, err);
  if (!k2) return false;
  const auto addr = parseAddress(c.listen, err);
  if (!addr || !openSocket(impl_->sock, *addr, err)) return false;
  impl_->addr = *addr;
  impl_->m1.emplace(*k1);
  impl_->m2.emplace(*k2);
  const auto first_packet =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  site_ =
      std::make_unique<RemoteSite>(*impl_->m1, *impl_->m2, c.remote, randomEpoch(), first_packet);
  impl_->rport.emplace(impl_->sock);
  impl_->port.emplace(*impl_->rport);
  if (linkemu::impairs(c.emu)) {
    linkemu::LinkEmuConfig e2 = c.emu;
    e2.seed = c.emu.seed + 1;
    impl_->emu[0].emplace(c.emu);
    impl_->emu[1].emplace(e2);
    for (int i = 0; i < kMaxStations; ++i) impl_->port->emu[i] = &*impl_->emu[i];
  }
  return true;
}

std::string RemoteTransport::address() const {
  return toString(impl_->addr);
}

DatagramPort& RemoteTransport::port() {
  return *impl_->port;
}

bool RemoteTransport::receive(double now, double timeout_wall) {
  sockaddr_in from{};
  const long n = impl_->sock.receive(impl_->buf, sizeof impl_->buf, from, timeout_wall);
  if (n < 0) return false;
  std::uint8_t src = 0;
  impl_->port->now = now;
  const DecodeStatus s = site_->onDatagram(impl_->buf, static_cast<std::size_t>(n), now, src);
  impl_->rport->received(s, src, impl_->buf, static_cast<std::size_t>(n), from);
  if (s != DecodeStatus::kOk && s != DecodeStatus::kDuplicate)
    printLine(impl_->rejects.add(now, s, toString(from)));
  return true;
}

void RemoteTransport::flush(double now) {
  impl_->port->now = now;
  printLine(impl_->rejects.due(now));
  for (int i = 0; i < kMaxStations; ++i) {
    if (!impl_->emu[i]) continue;
    while (impl_->emu[i]->pop(now, impl_->out))
      impl_->rport->send(static_cast<std::uint8_t>(i + 1), impl_->out.data(), impl_->out.size());
  }
}

void RemoteTransport::flushRejectLog() {
  printLine(impl_->rejects.due(impl_->port->now, true));
}

std::string RemoteTransport::stationSummary() const {
  std::string s;
  for (std::uint8_t st = kStation1; st <= kStation2; ++st) {
    const auto& c = site_->link(st).counters();
    char b[200];
    std::snprintf(b, sizeof b,
                  "%sstation %u: %u commands, %u frames rejected, %u retransmissions, %u messages "
                  "dropped (outbox full)",
                  s.empty() ? "" : "; ", unsigned(st), site_->counters().commandsFrom(st),
                  c.rx.rejected(), c.retransmissions, site_->counters().outboxOverflow(st));
    s += b;
  }
  return s;
}

void installStopSignals() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() {
  return g_stop != 0;
}

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace gcmsc::uplink::host
