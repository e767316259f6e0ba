// Link emulation for the uplink: one direction of a datagram link with delay, jitter, loss,
// duplication, reordering and bit corruption, in whatever time base the caller passes (the
// tests drive it with a virtual clock, gcmsc-umi with the wall clock). Host-only.
//
//   delay     one-way latency [s]  (the paper's 8 s ground round trip = delay 4 each way)
//   jitter    each datagram's latency is delay + U(-jitter, +jitter), at least 0 [s]
//   loss      probability a datagram is dropped
//   dup       probability a second copy is delivered (with its own latency)
//   reorder   probability a datagram is held back an extra U(0, reorder_hold) [s]
//   corrupt   probability one random bit of the datagram is flipped
//   outage    nothing that enters the link in [outage_start, outage_start + outage_length) gets
//             through (a loss of signal, e.g. a relay satellite's zone of exclusion) [s]
// Deterministic for a given seed.
#pragma once

#include <cstdint>
#include <queue>
#include <random>
#include <string>
#include <vector>

namespace gcmsc::linkemu {

struct LinkEmuConfig {
  double delay = 0.0;
  double jitter = 0.0;
  double loss = 0.0;
  double dup = 0.0;
  double reorder = 0.0;
  double reorder_hold = 1.0;
  double corrupt = 0.0;
  double outage_start = 0.0;   ///< [s] in the caller's time base
  double outage_length = 0.0;  ///< [s]; 0 = no outage
  std::uint64_t seed = 1;
};

/// Empty if c is usable, else what is wrong ("loss must be in [0, 1]").
std::string check(const LinkEmuConfig& c);
/// True if c changes anything (delay, jitter, loss, duplication, reordering, corruption or an
/// outage): a perfect link needs no emulator.
bool impairs(const LinkEmuConfig& c);

struct LinkEmuCounters {
  std::uint64_t pushed = 0, dropped = 0, duplicated = 0, reordered = 0, corrupted = 0,
                delivered = 0;
  std::uint64_t outage = 0;  ///< of dropped: entered during the outage
};

class LinkEmu {
 public:
  explicit LinkEmu(const LinkEmuConfig& c);
  /// A datagram enters the link at time now [s].
  void push(double now, const std::uint8_t* data, std::size_t len);
  /// The next datagram due at or before now, in order of arrival time (ties: push order).
  bool pop(double now, std::vector<std::uint8_t>& out);
  /// Arrival time of the next datagram in flight, or +inf.
  double nextDue() const;
  std::size_t inFlight() const { return q_.size(); }
  const LinkEmuCounters& counters() const { return n_; }

 private:
  struct Item {
    double due;
    std::uint64_t order;
    std::vector<std::uint8_t> bytes;
    bool operator>(const Item& o) const { return due != o.due ? due > o.due : order > o.order; }
  };
  double latency();
  void enqueue(double now, std::vector<std::uint8_t> bytes);

  LinkEmuConfig c_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q_;
  std::uint64_t order_ = 0;
  LinkEmuCounters n_;
};

}  // namespace gcmsc::linkemu
