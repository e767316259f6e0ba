// A simulated CAN / CAN FD bus with frame timing, for host_sim and the tests.
//
// Why host_sim/can/ and not drivers/: it implements the bus port for the simulated target only
// (STYLE.md rule 2, like ArduPilot's SITL CAN); the board never links it. It has no OS headers,
// no heap and no clock: time is whatever the caller passes to advanceTo() (lockstep with the
// plant).
//
// Model: every node has its own port with a TX queue (the node sends its lowest identifier
// first, like a controller with priority mailboxes) and an RX ring. When the bus is idle, the
// frames ready at that instant arbitrate; the lowest identifier wins and occupies the bus for its
// worst-case bit-stuffed duration (drivers/can/frame_timing.hpp). At the end of the frame it is
// delivered, time-stamped, to every other port whose acceptance filter takes its identifier
// (SimPort::setAcceptance; by default a port takes every frame). Latency = end of frame - time it
// became ready.
//
// Fault injection (FaultRule): drop (sent, delivered to nobody), corrupt (error frame, the sender
// retransmits, TEC += 8; 32 in a row -> bus-off as in ISO 11898-1), delay (ready later),
// bus-off (forced), babble (a port floods one identifier).
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/frame_timing.hpp"

namespace gcmsc::hostsim {

inline constexpr int kSimMaxPorts = 8;
inline constexpr int kSimTxDepth = 32;
inline constexpr int kSimRxDepth = 64;
inline constexpr int kSimMaxFaultRules = 8;
inline constexpr int kSimMaxFilterIds = 4;
inline constexpr std::uint32_t kAnyId = 0xFFFFFFFFu;

enum class FaultKind : std::uint8_t { kNone, kDrop, kCorrupt, kDelay, kBusOff, kBabble };

struct FaultRule {
  FaultKind kind = FaultKind::kNone;
  std::uint32_t id = kAnyId;  ///< frames this applies to (kAnyId: all); the babbled id for kBabble
  int port = -1;            ///< sending port it applies to (-1: any; required for kBusOff/kBabble)
  std::uint32_t count = 1;  ///< how many frames it affects; 0 = forever
  std::int64_t delay_ns = 0;  ///< kDelay: extra time before the frame is ready
  std::uint8_t babble_len = 8;
};

/// Receives every frame that completes on the bus (candump logger, tests).
class FrameSink {
 public:
  virtual void onFrame(int bus, const can::Frame& f) = 0;  // f.timestamp_ns = end of frame

 protected:
  ~FrameSink() = default;
};

class SimBus;

class SimPort final : public can::Bus {
 public:
  [[nodiscard]] can::SendStatus send(const can::Frame& frame) noexcept override;
  [[nodiscard]] can::RecvStatus receive(can::Frame& frame) noexcept override;
  [[nodiscard]] can::BusState state() const noexcept override;
  [[nodiscard]] const can::BusCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] can::RestartStatus restart() noexcept override;
  [[nodiscard]] bool fdEnabled() const noexcept override;
  [[nodiscard]] int txPending() const noexcept { return tx_count_; }
  [[nodiscard]] int rxPending() const noexcept { return rx_count_; }
  /// Acceptance filter, as a CAN controller's: only frames with one of ids[0..n) are queued for
  /// receive (the others are neither queued nor counted). n = 0: every frame (the default).
  /// False (nothing changes) if n is outside 0..kSimMaxFilterIds.
  bool setAcceptance(const std::uint32_t* ids, int n) noexcept;
  [[nodiscard]] bool accepts(std::uint32_t id) const noexcept;

 private:
  friend class SimBus;
  struct TxEntry {
    can::Frame frame;
    std::int64_t ready_ns;
  };
  SimBus* bus_ = nullptr;
  int index_ = 0;
  TxEntry tx_[kSimTxDepth] = {};
  int tx_count_ = 0;
  can::Frame rx_[kSimRxDepth] = {};
  int rx_head_ = 0, rx_count_ = 0;
  std::uint32_t filter_[kSimMaxFilterIds] = {};
  int n_filter_ = 0;
  int tec_ = 0;  ///< transmit error counter
  bool bus_off_ = false;
  can::BusCounters counters_;
};

struct SimBusStats {
  std::int64_t busy_ns = 0;    ///< time the bus carried frames (incl. error frames)
  std::int64_t window_ns = 0;  ///< time since resetStats()
  std::uint32_t frames = 0;    ///< completed frames
  std::uint32_t error_frames = 0;
  std::uint32_t dropped = 0;                               ///< by a drop rule
  std::int64_t worst_latency_ns[can::kMaxStdId + 1] = {};  ///< per identifier
  std::uint32_t count[can::kMaxStdId + 1] = {};
  [[nodiscard]] double load() const noexcept {
    return window_ns > 0 ? static_cast<double>(busy_ns) / static_cast<double>(window_ns) : 0.0;
  }
};

class SimBus {
 public:
  /// @param bus_index name in logs (can<bus_index>)  @param fd carries CAN FD frames
  SimBus(int bus_index, can::timing::Bitrates rates, bool fd) noexcept;
  SimBus(const SimBus&) = delete;
  SimBus& operator=(const SimBus&) = delete;

  /// Port i (0..kSimMaxPorts-1); each node uses its own.
  [[nodiscard]] SimPort& port(int i) noexcept;
  /// Runs the bus until t_ns: arbitration, transmission, delivery. t_ns >= now().
  void advanceTo(std::int64_t t_ns) noexcept;
  [[nodiscard]] std::int64_t now() const noexcept { return now_; }
  [[nodiscard]] bool idle() const noexcept { return !busy_; }
  /// Lower bound of the next instant a frame can complete on this bus (end of the frame on the
  /// wire, else the earliest instant a queued frame can start; INT64_MAX: nothing queued). Lets
  /// CanRig skip servo-grid steps in which no device can receive anything.
  [[nodiscard]] std::int64_t nextEventNs() const noexcept;

  /// Adds a fault rule; false if the table is full (kSimMaxFaultRules).
  [[nodiscard]] bool addFault(const FaultRule& r) noexcept;
  void clearFaults() noexcept;
  void setSink(FrameSink* sink) noexcept { sink_ = sink; }
  [[nodiscard]] const SimBusStats& stats() const noexcept { return stats_; }
  void resetStats() noexcept;
  [[nodiscard]] can::timing::Bitrates rates() const noexcept { return rates_; }
  [[nodiscard]] bool fd() const noexcept { return fd_; }
  [[nodiscard]] int index() const noexcept { return index_; }

 private:
  friend class SimPort;
  [[nodiscard]] std::int64_t durationNs(const can::Frame& f) const noexcept;
  [[nodiscard]] FaultRule* matchRule(FaultKind k, const can::Frame& f, int port) noexcept;
  void consume(FaultRule& r) noexcept;
  [[nodiscard]] bool startNext(std::int64_t limit_ns) noexcept;
  void updateAcceptance(int port) noexcept;
  void finish() noexcept;

  int index_;
  can::timing::Bitrates rates_;
  bool fd_;
  /// frameNs() of each payload length 0..kMaxFdLen: classical, FD, FD with BRS (durationNs()
  /// looks it up instead of dividing for every frame).
  std::int64_t frame_ns_[3][can::kMaxFdLen + 1] = {};
  std::int64_t now_ = 0;
  std::int64_t idle_since_ = 0;
  SimPort ports_[kSimMaxPorts];
  FaultRule rules_[kSimMaxFaultRules] = {};
  int n_rules_ = 0;  ///< slots of rules_ in use (0: the per-frame rule searches are skipped)
  /// Bit i: port i has a frame queued (a port that is bus-off has none), so that arbitration and
  /// nextEventNs() look only at those ports, in index order.
  std::uint32_t tx_ports_ = 0;
  /// Bit i of accept_[id]: port i's acceptance filter takes id (SimPort::accepts), so that a
  /// frame's delivery visits only the ports that queue it.
  std::uint8_t accept_[can::kMaxStdId + 1] = {};
  static_assert(kSimMaxPorts <= 8, "accept_ holds a bit per port");
  FrameSink* sink_ = nullptr;
  SimBusStats stats_;
  std::int64_t stats_start_ = 0;
  // Frame on the wire
  bool busy_ = false;
  bool current_error_ = false;
  bool current_drop_ = false;
  bool current_babble_ = false;
  int current_port_ = -1;
  int current_slot_ = -1;
  can::Frame current_;
  std::int64_t current_ready_ = 0;
  std::int64_t current_end_ = 0;
};

}  // namespace gcmsc::hostsim
