#include "board/linux/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace gcmsc::board {

bool realtimeSetup(const Options& o) {
  if (!o.rt) return true;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "gcmsc-board: mlockall: %s\n", std::strerror(errno));
    return false;
  }
  sched_param sp{};
  sp.sched_priority = o.prio;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    std::fprintf(stderr, "gcmsc-board: SCHED_FIFO %d: %s\n", o.prio, std::strerror(errno));
    return false;
  }
  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      std::fprintf(stderr, "gcmsc-board: affinity cpu %d: %s\n", o.cpu, std::strerror(errno));
      return false;
    }
  }
  std::printf("rt: mlockall, SCHED_FIFO %d, cpu %d\n", o.prio, o.cpu);
  return true;
}

}  // namespace gcmsc::board
