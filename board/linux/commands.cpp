#include <sys/socket.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "board/linux/app.hpp"

namespace gcmsc::board {

void startMotion(App* a) {
  if (a->exec->state() != ExecState::kIdle) return;
  a->step = 0;
  if (a->can_mode) {
    a->servo_load.reset(a->q);
  } else {
    a->servo.reset(a->q);
  }
  const GcmscParams params = a->can_mode ? move_task::params() : scenario::params();
  if (!a->prim.start(params, a->q).ok()) {
    ++a->udp.rejected;
    return;
  }
  if (a->exec->requestStart() != ExecStatus::kOk) {
    a->prim.abort(GcmscResult::kAborted);
    ++a->udp.rejected;
  }
}

// Text commands from the UDP endpoint, and --autostart (CAN mode: once the devices have
// settled).
void commandTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (a->autostart_pending && (!a->can_mode || a->frame >= kCanSettleFrames)) {
    a->autostart_pending = false;
    startMotion(a);
  }
  if (a->udp.fd < 0) return;
  for (int i = 0; i < 4; ++i) {  // bounded: at most 4 commands per frame
    char buf[64];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        recvfrom(a->udp.fd, buf, sizeof buf - 1, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return;  // EAGAIN: no command
    buf[n] = '\0';
    a->udp.peer = from;
    a->udp.have_peer = true;
    ++a->udp.commands;
    if (std::strncmp(buf, "start", 5) == 0) {
      startMotion(a);
    } else if (std::strncmp(buf, "stop", 4) == 0) {
      if (a->exec->requestStop() != ExecStatus::kOk) ++a->udp.rejected;
    } else if (std::strncmp(buf, "clear", 5) == 0) {
      if (a->exec->clearFault() != ExecStatus::kOk) ++a->udp.rejected;
    } else if (std::strncmp(buf, "quit", 4) == 0) {
      a->quit = true;
    } else {
      ++a->udp.rejected;
    }
  }
}

bool cartesianDue(const App& a) {
  const double frame_us =
      a.can_mode ? double{can::protocol::kCyclePeriodUs} : static_cast<double>(a.opt.frame_us);
  const long div =
      std::max(1L, std::lround(a.prim.params().system.cartesianPeriod * 1e6 / frame_us));
  return a.frame % static_cast<std::uint64_t>(div) == 0;
}

bool ampsDisabledBeforeStart(void* p) {
  return !static_cast<App*>(p)->arm.enabled;
}
bool primitiveArmed(void* p) {
  return static_cast<App*>(p)->prim.running();
}

}  // namespace gcmsc::board
