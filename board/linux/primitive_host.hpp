// The card's primitive behind the uplink's remote site (docs/uplink.md): BoardPrimitiveHost is
// core's PrimitiveHost over the card's Gcmsc and executive. start() arms the primitive
// (Gcmsc::start from the current joints) and asks the executive to start as soon as it is idle
// (after a previous primitive the executive spends a few frames stopping); abort() ends the
// primitive with its cause and stops the executive (the arm holds). The uplink's socket and MAC
// are the Linux port's (drivers/uplink). No heap: a static instance in main.cpp.
#pragma once

#include <cstdint>

#include "executive/executive.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/remote_site.hpp"

namespace gcmsc::board {

class BoardPrimitiveHost final : public uplink::PrimitiveHost {
 public:
  BoardPrimitiveHost(Gcmsc& prim, const JointVec<6>& q) : prim_(prim), q_(q) {}
  void setExecutive(Executive* e) { exec_ = e; }
  /// A pending start waits while gate(ctx) is false (CAN mode: until the devices have settled
  /// after boot, as --autostart waits); none: no wait.
  void setStartGate(bool (*gate)(void*), void* ctx) {
    gate_ = gate;
    gate_ctx_ = ctx;
  }
  [[nodiscard]] ValidationError start(const GcmscParams& p) override;
  void abort(GcmscResult cause) override;
  [[nodiscard]] const GcmscStatus& status() const override { return prim_.status(); }
  /// Each frame, before the remote's tick: a pending start goes to the executive once it is no
  /// longer stopping and the start gate is open; a start the executive refuses (e.g. in fault) ends
  /// the primitive with kAborted.
  void poll();
  /// A started primitive waits for the executive.
  bool pending() const { return pending_; }
  std::uint32_t refusedStarts() const { return refused_; }

 private:
  Gcmsc& prim_;
  const JointVec<6>& q_;
  Executive* exec_ = nullptr;
  bool (*gate_)(void*) = nullptr;
  void* gate_ctx_ = nullptr;
  bool pending_ = false;
  std::uint32_t refused_ = 0;
};

}  // namespace gcmsc::board
