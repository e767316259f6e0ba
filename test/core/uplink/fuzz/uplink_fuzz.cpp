// libFuzzer target of the uplink decoder. Built with
// clang++ -fsanitize=fuzzer,address,undefined by test/core/module.mk; a brief run is part of
// make test (test/core/uplink/fuzz_brief_test.sh), a long one is `make fuzz-uplink`.
//
// The first input byte picks what the rest is:
//   0  raw datagrams (u16 length, bytes)... fed to a remote site. Without the key nothing can
//      authenticate, so nothing may ever start: the oracle traps if the primitive starts.
//   1  frames without their MAC (u16 length, bytes)...; the harness appends a valid MAC under
//      station 1's key, so the fuzzer reaches header semantics, the replay window, the reliable
//      stream's reorder buffer, the payload decoders and the command handling. The oracle:
//      every parameter set that reaches start() passes validate(), and the queue never exceeds
//      its bound.
//   2  one payload (type byte, bytes) given straight to every payload decoder.
//   3  as 1 but remote -> station frames given to a Station.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "core/uplink/messages.hpp"
#include "core/uplink/remote_site.hpp"
#include "core/uplink/station.hpp"
#include "drivers/uplink/sodium_mac.hpp"

using namespace gcmsc;
using namespace gcmsc::uplink;

namespace {

Key key(std::uint8_t salt) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 13 + salt);
  return k;
}

struct CheckingHost final : PrimitiveHost {
  bool allow_start = true;
  GcmscStatus st;
  ValidationError start(const GcmscParams& p) override {
    if (!allow_start) __builtin_trap();       // something unauthenticated started a motion
    if (!validate(p).ok()) __builtin_trap();  // an invalid set reached the primitive
    st = GcmscStatus{};
    st.result = GcmscResult::kRunning;
    return ValidationError{};
  }
  void abort(GcmscResult c) override {
    if (st.result == GcmscResult::kRunning) st.result = c;
  }
  const GcmscStatus& status() const override { return st; }
};

struct Null final : DatagramPort {
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override {}
};

/// Splits (u16 len, bytes)... into chunks.
std::vector<std::vector<std::uint8_t>> chunks(const std::uint8_t* d, std::size_t n) {
  std::vector<std::vector<std::uint8_t>> out;
  std::size_t i = 0;
  while (i + 2 <= n && out.size() < 64) {
    std::size_t len = d[i] | (std::size_t{d[i + 1]} << 8);
    i += 2;
    if (len > n - i) len = n - i;
    out.emplace_back(d + i, d + i + len);
    i += len;
  }
  return out;
}

void sign(std::vector<std::uint8_t>& f, const MacPort& mac) {
  f.resize(f.size() + kMacSize);
  mac.compute(f.data(), f.size() - kMacSize, f.data() + f.size() - kMacSize);
}

template <class T>
void tryDecode(const Message& m) {
  T t;
  (void)decode(m, t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool init = sodiumInit();
  if (!init || size < 1) return 0;
  static SodiumMac k1(key(1)), k2(key(2));
  // A fresh remote or station for every input, built in place in storage kept across inputs:
  // a RemoteSite is over 200 KB, and a new one on the heap each time costs an mmap, page faults
  // and an munmap per input for no more checking.
  static std::optional<RemoteSite> remote;
  static std::optional<Station> st;
  const std::uint8_t mode = data[0] % 4;
  const auto parts = chunks(data + 1, size - 1);
  Null port;
  double now = 0;
  if (mode == 0 || mode == 1) {
    remote.emplace(k1, k2, RemoteConfig{}, 0x5e55);
    CheckingHost host;
    host.allow_start = mode == 1;
    for (const auto& p : parts) {
      auto f = p;
      if (mode == 1) sign(f, k1);
      std::uint8_t src = 0;
      (void)remote->onDatagram(f.data(), f.size(), now, src);
      remote->tick(now, host, port);
      if (remote->queueDepth() > RemoteSite::kQueueDepth) __builtin_trap();
      now += 0.5;
      if (host.st.result == GcmscResult::kRunning && (now > 3))
        host.st.result = GcmscResult::kEndTime;
    }
    if (mode == 0 && remote->counters().commands != 0) __builtin_trap();
  } else if (mode == 2) {
    if (size < 2) return 0;
    Message m;
    m.header.type = static_cast<MsgType>(data[1]);
    const std::size_t n = std::min(size - 2, kMaxPayload);
    m.header.payload_len = static_cast<std::uint16_t>(n);
    std::memcpy(m.payload.data(), data + 2, n);
    tryDecode<PrimitiveCommand>(m);
    tryDecode<SimpleCommand>(m);
    tryDecode<CommandReply>(m);
    tryDecode<StatusReport>(m);
    tryDecode<ResultReport>(m);
    tryDecode<AuthorityNotice>(m);
  } else {
    st.emplace(kStation1, k1, LinkConfig{});
    for (const auto& p : parts) {
      auto f = p;
      sign(f, k1);
      Message m;
      bool got = false;
      (void)st->onDatagram(f.data(), f.size(), now, m, got);
      if (got) tryDecode<StatusReport>(m);
      while (st->popDelivered(m)) {
        tryDecode<CommandReply>(m);
        tryDecode<ResultReport>(m);
        tryDecode<AuthorityNotice>(m);
      }
      st->poll(now, port);
      now += 0.5;
    }
  }
  return 0;
}
