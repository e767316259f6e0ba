// Gripper stage (gripper_selftest.hpp). One 1 ms cycle: SYNC, the emulator's servo and TPDO, the
// master's poll, the driver's faults, the command's step, the gripper RPDO. Checks: a close on a
// 30 mm object ends closed_on_object at 30 mm and 20 N within 1 s; a close with an overcurrent
// fault (EMCY 0x2310) injected after 100 ms ends gripper_fault with the emulator's code, the
// command holding (mode hold).
#include <cmath>

#include "board/firmware/gripper_selftest.hpp"
#include "board/firmware/loopback_can.hpp"
#include "board/firmware/semihosting.hpp"
#include "drivers/devices/gripper.hpp"
#include "drivers/emu/gripper.hpp"
#include "executive/gripper_command.hpp"

namespace gcmsc::board {
namespace {

namespace p = can::protocol;
namespace sh = semihost;

LoopbackCanNet g_gnet[p::kBusCount];
can::Bus* const g_gports[p::kBusCount] = {&g_gnet[0].port(0), &g_gnet[1].port(0),
                                          &g_gnet[2].port(0)};
can::CanMaster g_gmaster{g_gports, can::exampleForceCalibration(), 0};
can::GripperDriver g_gdriver{g_gmaster, 0};
hostsim::GripperEmu g_gemu{g_gnet[p::kGripperBus].port(1), 0.07};
GripperCommand g_gcmd;
std::int64_t g_gt = 0;

GripperResult gripperCycle(const hostsim::GripperPlant& plant) {
  for (LoopbackCanNet& n : g_gnet) n.setTime(g_gt);
  g_gmaster.beginCycle(g_gt);
  g_gemu.step(g_gt, plant);
  g_gmaster.poll(g_gt);
  const GripperResult r = g_gcmd.step(g_gdriver.status(), g_gdriver.check(g_gt), 0.001);
  g_gdriver.command(g_gcmd.output());
  g_gdriver.send();
  g_gt += std::int64_t{p::kCyclePeriodUs} * 1000;
  return r;
}

// Cycles until the command ends or after max_cycles; the result and the cycles taken.
GripperResult runUntilDone(const hostsim::GripperPlant& plant, int max_cycles, int* cycles,
                           int inject_at, std::uint16_t code) {
  GripperResult r = GripperResult::kRunning;
  int n = 0;
  for (; n < max_cycles && r == GripperResult::kRunning; ++n) {
    if (n == inject_at) g_gemu.injectFault(code);
    r = gripperCycle(plant);
  }
  *cycles = n;
  return r;
}

}  // namespace

int runGripperSelfTest(bool no_fault) {
  GripperRequest close;
  close.op = GripperOp::kClose;
  close.force_limit_n = 20.0;
  close.speed_m_s = 0.05;
  close.timeout_s = 1.0;
  hostsim::GripperPlant obj;
  obj.object = true;
  obj.object_width_m = 0.03;
  int n1 = 0, n2 = 0;
  const bool started1 = g_gcmd.start(close) == GripperRequestError::kOk;
  const GripperResult r1 = runUntilDone(obj, 2000, &n1, -1, 0);
  const double w1 = g_gcmd.finalWidth(), f1 = g_gcmd.finalForce();
  GripperRequest open;
  open.op = GripperOp::kOpen;
  open.width_m = 0.07;
  open.speed_m_s = 0.05;
  const bool started2 = g_gcmd.start(open) == GripperRequestError::kOk;
  (void)runUntilDone(obj, 2000, &n2, -1, 0);
  const bool started3 = g_gcmd.start(close) == GripperRequestError::kOk;
  const GripperResult r3 = runUntilDone(obj, 2000, &n2, no_fault ? -1 : 100, 0x2310);
  const std::uint16_t code = g_gdriver.emcyCode();
  sh::write("gripper: close on 30 mm: ");
  sh::write(toString(r1));
  sh::write(" at ");
  sh::writeFixed(w1 * 1000.0, 2);
  sh::write(" mm, ");
  sh::writeFixed(f1, 1);
  sh::write(" N after ");
  sh::writeUint(static_cast<std::uint32_t>(n1));
  sh::write(" ms; close with EMCY 0x2310 at 100 ms: ");
  sh::write(toString(r3));
  sh::write(", EMCY ");
  sh::writeUint(code);
  sh::write(", mode ");
  sh::writeUint(g_gcmd.output().mode);
  sh::write("\n");
  const bool ok = started1 && started2 && started3 && r1 == GripperResult::kClosedOnObject &&
                  std::fabs(w1 - 0.03) <= 1e-5 && std::fabs(f1 - 20.0) <= 0.01 && n1 <= 1000 &&
                  r3 == GripperResult::kFault && code == 0x2310 &&
                  g_gcmd.output().mode == p::kGripModeHold;
  if (!ok) {
    sh::write("gripper: FAIL\n");
    return 7;
  }
  sh::write("gripper: ok\n");
  return 0;
}

}  // namespace gcmsc::board
