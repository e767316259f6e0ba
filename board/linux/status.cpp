#include <sys/socket.h>

#include <cstdio>

#include "board/linux/app.hpp"
#include "board/linux/uplink_tasks.hpp"
#include "executive/driver_faults.hpp"

namespace gcmsc::board {
namespace {

std::uint32_t misses(const Executive& e) {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < e.taskCount(); ++i) n += e.stats(i).deadline_misses;
  return n;
}

}  // namespace

int statusLine(const App& a, char* buf, std::size_t n) {
  const Executive& e = *a.exec;
  return std::snprintf(
      buf, n,
      "state=%s cause=%s primitive=%s step=%d frames=%llu skipped=%llu servo_max_ns=%u "
      "cart_max_ns=%u frame_busy_max_ns=%u misses=%u amps=%d commands=%u rejected=%u "
      "can_rx=%u can_tx=%u can_cycles=%u can_fault_cycles=%u can_first_fault=0x%X "
      "can_enabled_cycles=%u can_accepted=%u can_stale=%u can_bad=%u\n",
      board::toString(e.state()), board::toString(e.stopCause()), toString(a.prim.result()), a.step,
      static_cast<unsigned long long>(e.framesRun()),
      static_cast<unsigned long long>(e.framesSkipped()), e.stats(a.servo_task).max_ns,
      e.stats(a.cart_task).max_ns, e.maxFrameBusyNs(), misses(e), a.arm.enabled ? 1 : 0,
      a.udp.commands, a.udp.rejected, a.can.rxFrames(), a.can.txFrames(), a.can.counters().cycles,
      a.can.counters().fault_cycles, a.can.counters().first_fault, a.can.counters().enabled_cycles,
      a.can.master().counters().accepted, a.can.master().counters().stale,
      a.can.master().counters().wrong_length + a.can.master().counters().wrong_format +
          a.can.master().counters().out_of_range + a.can.master().counters().unknown_id +
          a.can.master().counters().tx_failures);
}

void telemetryTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (a->udp.fd < 0 || !a->udp.have_peer) return;
  char buf[512];
  const int n = statusLine(*a, buf, sizeof buf);
  if (n > 0) {
    (void)sendto(a->udp.fd, buf, static_cast<std::size_t>(n), MSG_DONTWAIT,
                 reinterpret_cast<const sockaddr*>(&a->udp.peer), sizeof a->udp.peer);
  }
}

void printSummary(const App& a, const TaskSpec* tasks, std::size_t n_tasks) {
  char buf[512];
  if (statusLine(a, buf, sizeof buf) > 0) std::fputs(buf, stdout);
  if (a.uplink != nullptr) printUplinkSummary(*a.uplink);
  if (a.can_mode && a.tn_end_set) {
    std::printf("move: tn_end_mm=%.3f,%.3f,%.3f (encoders, start TN frame)\n", a.tn_end_mm.x(),
                a.tn_end_mm.y(), a.tn_end_mm.z());
  }
  for (std::size_t i = 0; i < n_tasks; ++i) {
    const TaskStats& st = a.exec->stats(i);
    std::printf("task %s runs %u max_ns %u mean_ns %llu late_max_ns %u overruns %u misses %u\n",
                tasks[i].name, st.runs, st.max_ns,
                static_cast<unsigned long long>(st.runs > 0 ? st.total_ns / st.runs : 0),
                st.max_release_lateness_ns, st.overruns, st.deadline_misses);
  }
}

}  // namespace gcmsc::board
