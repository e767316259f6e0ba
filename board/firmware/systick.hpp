// The firmware's hardware-timer tick and time source: SysTick at the minor-frame rate from the
// 25 MHz system clock of the MPS2 board. Under qemu with -icount shift=0 one instruction is 1 ns
// of virtual time, so the nanoseconds below are then exact instruction counts (resolution one
// SysTick count = 40 instructions): instructions, not cycles.
#pragma once

#include <cstdint>

#include "executive/executive.hpp"

namespace gcmsc::board {

inline constexpr std::uint32_t kSysClockHz = 25'000'000u;
inline constexpr std::uint32_t kNsPerSysTickCount = 1'000'000'000u / kSysClockHz;  // 40

class SysTickTime final : public TimeSource {
 public:
  /// Starts SysTick with a period of frame_ns [ns] and its interrupt.
  void start(std::uint32_t frame_ns);
  std::uint64_t nowNs() override;
  void waitUntilNs(std::uint64_t t_ns) override;
  /// Number of completed ticks (frames).
  std::uint64_t ticks() const;
  /// Sleeps (WFI) until tick count reaches `tick`.
  void waitForTick(std::uint64_t tick);
  /// Called from SysTick_Handler after the count advanced (the executive's watchdog check).
  void setTickHook(void (*fn)(void*, std::uint64_t now_ns), void* ctx);

  // Used by SysTick_Handler only.
  void onTick();

 private:
  std::uint32_t reload_ = 0;
  std::uint32_t frame_ns_ = 0;
  volatile std::uint64_t ticks_ = 0;
  void (*hook_)(void*, std::uint64_t) = nullptr;
  void* hook_ctx_ = nullptr;
};

/// The one SysTick of the core (SysTick_Handler calls its onTick()).
SysTickTime& sysTick();

}  // namespace gcmsc::board
