// The card's end of the uplink (see uplink.hpp).
#include "board/linux/uplink.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

// libsodium (Debian libsodium-dev:arm64, linked statically): the three functions used, with the
// prototypes of <sodium/crypto_auth.h>, <sodium/core.h> and <sodium/randombytes.h>; declared
// here so that the cross build needs no host include directory. crypto_auth is
// HMAC-SHA512-256: 32-byte key, 32-byte tag (crypto_auth_KEYBYTES, crypto_auth_BYTES).
extern "C" {
int sodium_init(void);
int crypto_auth(unsigned char* out, const unsigned char* in, unsigned long long inlen,
                const unsigned char* k);
int crypto_auth_verify(const unsigned char* h, const unsigned char* in, unsigned long long inlen,
                       const unsigned char* k);
void randombytes_buf(void* buf, std::size_t size);
}

namespace gcmsc::board {

static_assert(uplink::kMacSize == 32, "crypto_auth_BYTES");

bool sodiumReady() {
  return sodium_init() >= 0;
}

bool BoardMac::loadKeyFile(const char* path, const char** why) {
  const int fd = ::open(path, O_RDONLY);
  if (fd < 0) {
    *why = "cannot open the key file";
    return false;
  }
  char buf[80];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  ::close(fd);
  std::size_t len = n > 0 ? static_cast<std::size_t>(n) : 0;
  while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) --len;
  if (len != 2 * kKeyBytes) {
    *why = "a key file holds 64 hex digits";
    return false;
  }
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::uint8_t k[kKeyBytes];
  for (std::size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = hex(buf[2 * i]), lo = hex(buf[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      *why = "a key file holds 64 hex digits";
      return false;
    }
    k[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  std::memcpy(key_, k, kKeyBytes);
  return true;
}

void BoardMac::randomKey() {
  randombytes_buf(key_, kKeyBytes);
}

void BoardMac::compute(const std::uint8_t* data, std::size_t len,
                       std::uint8_t mac[uplink::kMacSize]) const {
  (void)crypto_auth(mac, data, len, key_);
}

bool BoardMac::verify(const std::uint8_t* data, std::size_t len,
                      const std::uint8_t mac[uplink::kMacSize]) const {
  return crypto_auth_verify(mac, data, len, key_) == 0;
}

bool BoardUdpPort::open(int port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
}

void BoardUdpPort::learn(std::uint8_t station, const sockaddr_in& from) {
  if (station < 1 || station > uplink::kMaxStations) return;
  const std::size_t s = station - 1u;
  addr_[s] = from;
  known_[s] = true;
  for (std::size_t i = 0; i < n_held_[s]; ++i) {
    (void)::sendto(fd_, held_[s][i].bytes, held_[s][i].len, MSG_DONTWAIT,
                   reinterpret_cast<const sockaddr*>(&addr_[s]), sizeof addr_[s]);
  }
  n_held_[s] = 0;
}

void BoardUdpPort::send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) {
  if (dst < 1 || dst > uplink::kMaxStations || len > uplink::kMaxFrame) {
    ++unroutable_;
    return;
  }
  const std::size_t s = dst - 1u;
  if (!known_[s]) {
    if (n_held_[s] >= kHeld) {
      ++unroutable_;
      return;
    }
    Held& h = held_[s][n_held_[s]++];
    h.len = static_cast<std::uint16_t>(len);
    std::memcpy(h.bytes, data, len);
    return;
  }
  (void)::sendto(fd_, data, len, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&addr_[s]),
                 sizeof addr_[s]);
}

ValidationError BoardPrimitiveHost::start(const GcmscParams& p) {
  const ValidationError e = prim_.start(p, q_);
  if (e.ok()) pending_ = true;
  return e;
}

void BoardPrimitiveHost::abort(GcmscResult cause) {
  pending_ = false;
  prim_.abort(cause);
  if (exec_ != nullptr && exec_->state() == ExecState::kRunning) (void)exec_->requestStop();
}

void BoardPrimitiveHost::poll() {
  if (!pending_ || exec_ == nullptr) return;
  if (!prim_.running()) {
    pending_ = false;
    return;
  }
  // Still stopping the previous primitive. A fault is not cleared from here: requestStart()
  // refuses, and the station gets kAborted.
  if (exec_->state() == ExecState::kStopping) return;
  pending_ = false;
  if (exec_->requestStart() != ExecStatus::kOk) {
    ++refused_;
    prim_.abort(GcmscResult::kAborted);
  }
}

}  // namespace gcmsc::board
