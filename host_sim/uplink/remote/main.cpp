// gcmsc-uplink-remote: a remote site over UDP for the uplink, running core's RemoteSite with the
// real gcmsc::Gcmsc on the ideal kinematic plant (host_sim/uplink/kinematic_plant.hpp), paced by
// the wall clock. It is not a physics simulation: `gcmsc-sim SCENE.toml --remote` hosts the same
// RemoteSite on host_sim's MuJoCo plant.
//
//   gcmsc-uplink-remote --listen HOST:PORT --key1 FILE [--key2 FILE] [--status-period S]
//       [--link-timeout S] [--delay S] [--jitter S] [--loss P] [--seed N] [--exit-after S]
// --delay/--jitter/--loss emulate the downlink (remote -> stations); the stations emulate
// their uplink themselves (gcmsc-umi send --delay ...).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/uplink/remote_site.hpp"
#include "host_sim/uplink/kinematic_plant.hpp"
#include "host_sim/uplink/sodium_mac.hpp"
#include "host_sim/uplink/udp.hpp"
#include "tools/linkemu/link_emu.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

using namespace gcmsc::uplink;

struct DownPort final : DatagramPort {
  host::UdpRemotePort& direct;
  gcmsc::linkemu::LinkEmu* emu[kMaxStations] = {nullptr, nullptr};
  double now = 0;
  explicit DownPort(host::UdpRemotePort& d) : direct(d) {}
  void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override {
    if (dst >= 1 && dst <= kMaxStations && emu[dst - 1])
      emu[dst - 1]->push(now, d, n);
    else
      direct.send(dst, d, n);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:4610", key1, key2;
  RemoteConfig rc;
  gcmsc::linkemu::LinkEmuConfig emu;
  double exit_after = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    auto num = [&](double& out) {
      const char* v = val();
      char* end = nullptr;
      if (!v) return false;
      out = std::strtod(v, &end);
      return *end == '\0' && end != v;
    };
    bool ok = true;
    double seed = 1;
    if (a == "--listen") {
      const char* v = val();
      ok = v;
      if (v) listen = v;
    } else if (a == "--key1") {
      const char* v = val();
      ok = v;
      if (v) key1 = v;
    } else if (a == "--key2") {
      const char* v = val();
      ok = v;
      if (v) key2 = v;
    } else if (a == "--status-period")
      ok = num(rc.status_period) && rc.status_period > 0;
    else if (a == "--link-timeout")
      ok = num(rc.link.link_timeout) && rc.link.link_timeout > 0;
    else if (a == "--rto")
      ok = num(rc.link.rto) && rc.link.rto > 0;
    else if (a == "--delay")
      ok = num(emu.delay);
    else if (a == "--jitter")
      ok = num(emu.jitter);
    else if (a == "--loss")
      ok = num(emu.loss);
    else if (a == "--seed") {
      ok = num(seed);
      emu.seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--exit-after")
      ok = num(exit_after);
    else
      ok = false;
    if (!ok) {
      std::fprintf(stderr, "gcmsc-uplink-remote: bad or incomplete argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (const std::string e = gcmsc::linkemu::check(emu); !e.empty()) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", e.c_str());
    return 2;
  }
  if (key1.empty()) {
    std::fprintf(stderr, "gcmsc-uplink-remote: --key1 FILE is required\n");
    return 2;
  }
  std::string err;
  if (!host::sodiumInit()) return 2;
  const auto k1 = host::loadKeyFile(key1, err);
  if (!k1) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", err.c_str());
    return 2;
  }
  // Without a second station key, station 2 gets a random key nobody knows (it cannot talk).
  std::optional<host::Key> k2 =
      key2.empty() ? std::optional<host::Key>(host::generateKey()) : host::loadKeyFile(key2, err);
  if (!k2) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", err.c_str());
    return 2;
  }
  const auto addr = host::parseAddress(listen, err);
  host::UdpSocket sock;
  if (!addr || !sock.open(*addr, err)) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", err.c_str());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  host::SodiumMac m1(*k1), m2(*k2);
  const auto first_packet =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  auto remote = std::make_unique<RemoteSite>(m1, m2, rc, first_packet);
  host::KinematicPlant plant;
  host::UdpRemotePort rport(sock);
  DownPort port(rport);
  const bool emulate = emu.delay > 0 || emu.jitter > 0 || emu.loss > 0;
  gcmsc::linkemu::LinkEmuConfig e2 = emu;
  e2.seed = emu.seed + 1;
  gcmsc::linkemu::LinkEmu d1(emu), d2(e2);
  if (emulate) {
    port.emu[0] = &d1;
    port.emu[1] = &d2;
  }
  std::printf("gcmsc-uplink-remote: listening on %s (kinematic plant, real gcmsc core)\n",
              host::toString(*addr).c_str());
  std::fflush(stdout);
  const double t0 = wallNow();
  double next_tick = 0;
  std::uint8_t buf[kMaxFrame + 64];
  sockaddr_in from{};
  std::vector<std::uint8_t> b;
  RemoteState last_state = RemoteState::kIdle;
  while (!g_stop) {
    const double now = wallNow() - t0;
    if (exit_after > 0 && now > exit_after) break;
    port.now = now;
    const long n = sock.recvFrom(buf, sizeof buf, from, std::max(0.0, next_tick - now));
    if (n >= 0) {
      std::uint8_t src = 0;
      const DecodeStatus s = remote->onDatagram(buf, static_cast<std::size_t>(n), now, src);
      if (src) rport.learn(src, from);
      if (s != DecodeStatus::kOk && s != DecodeStatus::kDuplicate)
        std::printf("[%8.2f s] rejected datagram from %s: %s\n", now, host::toString(from).c_str(),
                    toString(s));
    }
    for (int i = 0; i < 2; ++i) {
      auto& e = i ? d2 : d1;
      while (e.pop(now, b)) rport.send(static_cast<std::uint8_t>(i + 1), b.data(), b.size());
    }
    if (now >= next_tick) {
      const double period =
          plant.primitive().running() ? plant.primitive().params().system.cartesianPeriod : 0.01;
      next_tick += period;
      if (next_tick < now) next_tick = now + period;  // overrun: do not try to catch up
      (void)plant.step();
      remote->tick(now, plant.host(), port);
      if (remote->state() != last_state) {
        last_state = remote->state();
        std::printf("[%8.2f s] remote %s (command %u, authority %u, queue %zu)\n", now,
                    toString(last_state), remote->currentCommand(), unsigned(remote->authority()),
                    remote->queueDepth());
        std::fflush(stdout);
      }
    }
  }
  const auto& c1 = remote->link(kStation1).counters();
  const auto& c2 = remote->link(kStation2).counters();
  const RemoteCounters& n = remote->counters();
  std::printf(
      "gcmsc-uplink-remote: stopped; station 1: %u commands, %u frames rejected, %u "
      "retransmissions; station 2: %u commands, %u frames rejected, %u retransmissions; %u "
      "primitives run, %u link-loss stops\n",
      n.commandsFrom(kStation1), c1.rx.rejected(), c1.retransmissions, n.commandsFrom(kStation2),
      c2.rx.rejected(), c2.retransmissions, n.started, n.link_loss_stops);
  return 0;
}
