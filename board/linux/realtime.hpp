// The card's real-time set-up: memory locked (mlockall), SCHED_FIFO at --prio, pinned to --cpu.
#pragma once

#include "board/linux/options.hpp"

namespace gcmsc::board {

/// Nothing with --no-rt; false (after a message on stderr) if a step is refused.
bool realtimeSetup(const Options& o);

}  // namespace gcmsc::board
