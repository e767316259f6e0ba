// The card's end of the uplink (issue 7; docs/uplink.md): core's RemoteSite (the same object as
// in gcmsc-sim --remote) over a UDP socket, with libsodium's crypto_auth (HMAC-SHA512-256) as the
// MAC. No heap: fixed buffers, static instances in main.cpp.
//
//  * BoardMac: MacPort over crypto_auth / crypto_auth_verify with a key read from a key file of
//    64 hex digits (gcmsc-umi keygen).
//  * BoardUdpPort: the DatagramPort of the remote; a station's address is learned only from a
//    frame that authenticated; what is sent before that (the replies to that frame) is held in
//    a few fixed slots and sent when it is learned.
//  * BoardPrimitiveHost: PrimitiveHost over the card's Gcmsc and executive. start() arms the
//    primitive (Gcmsc::start from the current joints) and asks the executive to start as soon
//    as it is idle (after a previous primitive the executive spends a few frames stopping);
//    abort() ends the primitive with its cause and stops the executive (the arm holds).
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>

#include "executive/executive.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/remote_site.hpp"
#include "core/uplink/wire.hpp"

namespace gcmsc::board {

class BoardMac final : public uplink::MacPort {
 public:
  static constexpr std::size_t kKeyBytes = 32;
  /// Reads 64 hex digits (optionally followed by a newline) from path. False: *why says why.
  bool loadKeyFile(const char* path, const char** why);
  /// A random key nobody knows (for a station without a key file: it cannot talk).
  void randomKey();
  void compute(const std::uint8_t* data, std::size_t len,
               std::uint8_t mac[uplink::kMacSize]) const override;
  [[nodiscard]] bool verify(const std::uint8_t* data, std::size_t len,
                            const std::uint8_t mac[uplink::kMacSize]) const override;

 private:
  std::uint8_t key_[kKeyBytes] = {};
};

/// libsodium's one-time set-up; false if it fails.
bool sodiumReady();

class BoardUdpPort final : public uplink::DatagramPort {
 public:
  static constexpr std::size_t kHeld = 4;
  /// Binds a non-blocking socket on 127.0.0.1:port. False: errno says why.
  bool open(int port);
  int fd() const { return fd_; }
  void learn(std::uint8_t station, const sockaddr_in& from);
  void send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) override;
  std::uint32_t unroutable() const { return unroutable_; }

 private:
  struct Held {
    std::uint16_t len = 0;
    std::uint8_t bytes[uplink::kMaxFrame];
  };
  int fd_ = -1;
  sockaddr_in addr_[uplink::kMaxStations] = {};
  bool known_[uplink::kMaxStations] = {};
  Held held_[uplink::kMaxStations][kHeld];
  std::size_t n_held_[uplink::kMaxStations] = {};
  std::uint32_t unroutable_ = 0;
};

class BoardPrimitiveHost final : public uplink::PrimitiveHost {
 public:
  BoardPrimitiveHost(Gcmsc& prim, const JointVec<6>& q) : prim_(prim), q_(q) {}
  void setExecutive(Executive* e) { exec_ = e; }
  [[nodiscard]] ValidationError start(const GcmscParams& p) override;
  void abort(GcmscResult cause) override;
  [[nodiscard]] const GcmscStatus& status() const override { return prim_.status(); }
  /// Each frame, before the remote's tick: a pending start goes to the executive once it is no
  /// longer stopping; a start the executive refuses (e.g. in fault) ends the primitive with
  /// kAborted.
  void poll();
  /// A started primitive waits for the executive.
  bool pending() const { return pending_; }
  std::uint32_t refusedStarts() const { return refused_; }

 private:
  Gcmsc& prim_;
  const JointVec<6>& q_;
  Executive* exec_ = nullptr;
  bool pending_ = false;
  std::uint32_t refused_ = 0;
};

}  // namespace gcmsc::board
