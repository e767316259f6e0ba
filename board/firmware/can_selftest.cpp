// The firmware self-test's CAN stage: the executive's CAN tasks through the firmware's CAN port
// (board/firmware/loopback_can.hpp: MPS2 AN500 has no CAN controller, so the port is the
// documented in-memory loopback). On three loopback networks laid out as the arm's buses: the
// drivers' CanMaster and CanSupervisor (port 0 of each bus) and host_sim's fourteen device
// emulators (drivers/emu/devices.cpp, compiled for the Cortex-M7 as the far end of the loopback:
// test equipment, not card code). Executive tasks on the SysTick tick: "sync" (SYNC k at the
// frame start), "devices" (the far end answers: TPDOs, heartbeats; RPDOs latched), "servo"
// (drain, supervise, joint servo with gravity compensation, amplifier RPDOs with the CiA 402
// enable sequence). Checks over kCanFrames frames: all six amplifiers reach Operation enabled
// over CAN, no typed fault after that, the encoder angles and the calibrated wrench equal the
// emulated plant's, no frame rejected or dropped, no deadline miss.
#include <cmath>

#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/safety_latch.hpp"
#include "board/firmware/can_selftest.hpp"
#include "board/firmware/loopback_can.hpp"
#include "executive/scenario.hpp"
#include "board/firmware/semihosting.hpp"
#include "board/firmware/systick.hpp"
#include "core/arm/puma560.hpp"
#include "core/servo/joint_servo.hpp"
#include "drivers/devices/can_master.hpp"
#include "drivers/emu/devices.hpp"

namespace gcmsc::board {
namespace {

namespace p = can::protocol;
namespace sh = semihost;

constexpr std::uint32_t kCanFrames = 100;

LoopbackCanNet g_net[p::kBusCount];
int g_next_port[p::kBusCount] = {1, 1, 1};  // port 0 of each bus: the master
can::Bus* portOn(int bus) {
  return &g_net[bus].port(g_next_port[bus]++);
}

struct Rig {
  can::Bus* master_ports[p::kBusCount];
  can::Bus* enc[6];
  can::Bus* amp[6];
  can::Bus* fts;
  can::Bus* hc;
  Rig() {
    for (int b = 0; b < p::kBusCount; ++b) master_ports[b] = &g_net[b].port(0);
    for (int j = 0; j < 6; ++j) enc[j] = portOn(p::kEncoderBus[j]);
    for (int j = 0; j < 6; ++j) amp[j] = portOn(p::kAmplifierBus[j]);
    fts = portOn(p::kForceSensorBus);
    hc = portOn(p::kForceSensorBus);
  }
};

Rig g_rig;
can::CanMaster g_master{g_rig.master_ports, hostsim::exampleForceCalibration(), 0};
can::CanSupervisor g_sup;
hostsim::DeviceEmulators g_dev{g_rig.enc, g_rig.amp, *g_rig.fts, *g_rig.hc,
                               hostsim::exampleForceCalibration()};
const ArmModel<6> g_can_model = puma560::model();
JointServo<6> g_can_servo{
    g_can_model, servoGainsForBandwidth(g_can_model, scenario::startQ(), 10.0, 1.0), 0.001};
SafetyLatch g_can_arm;

struct CanState {
  std::uint64_t frame = 0;
  hostsim::CanPlantState plant;
  std::uint32_t enabled_frame = 0;  // first frame with all amplifiers enabled (0: none)
  std::uint32_t faults_after_enable = 0;
  double max_q_err = 0.0;
  double max_f_err = 0.0;
  bool servo_started = false;
};
CanState g_cs;

std::int64_t tNs() {
  return static_cast<std::int64_t>(g_cs.frame) * p::kCyclePeriodUs * 1000;
}

void syncTask(void*) {
  for (LoopbackCanNet& n : g_net) n.setTime(tNs());
  g_master.beginCycle(tNs());
}

void devicesTask(void*) {
  g_dev.step(tNs(), g_cs.plant);
}

void canServoTask(void*) {
  g_master.poll(tNs());
  const can::FaultSet f = g_sup.check(g_master, tNs());
  JointVec<6> q;
  for (int j = 0; j < 6; ++j) q(j) = g_master.encoder(j).angle_rad;
  bool all = true;
  for (int j = 0; j < 6; ++j) all = all && g_master.amplifier(j).enabled();
  if (all && g_cs.enabled_frame == 0) g_cs.enabled_frame = static_cast<std::uint32_t>(g_cs.frame);
  if (g_cs.enabled_frame != 0) {
    if (f.any()) ++g_cs.faults_after_enable;
    for (int j = 0; j < 6; ++j) {
      const double e = std::fabs(q(j) - g_cs.plant.q[j]);
      if (!(e <= g_cs.max_q_err)) g_cs.max_q_err = e;
    }
    for (int i = 0; i < 6; ++i) {
      const double e = std::fabs(g_master.force().wrench[i] - g_cs.plant.wrench_sensor[i]);
      if (!(e <= g_cs.max_f_err)) g_cs.max_f_err = e;
    }
  }
  if (!g_cs.servo_started) {
    g_can_servo.reset(q);
    g_cs.servo_started = true;
  }
  JointVec<6> tau;
  (void)g_can_servo.step(q, tau);
  can::AmplifierCommand amps[6];
  for (int j = 0; j < 6; ++j) {
    amps[j].controlword = g_can_arm.enabled
                              ? can::enableControlword(g_master.amplifier(j).statusword)
                              : p::kCwShutdown;
    amps[j].torque_nm = g_can_arm.enabled ? tau(j) * g_can_arm.scale : 0.0;
  }
  can::HandCommand hand;
  g_master.sendCommands(amps, hand);
}

bool ampsOff(void*) {
  return !g_can_arm.enabled;
}

const TaskSpec g_can_tasks[] = {
    frame_plan::task(frame_plan::kLoopback.sync, syncTask, nullptr),
    frame_plan::task(frame_plan::kLoopback.devices, devicesTask, nullptr),
    frame_plan::task(frame_plan::kLoopback.servo, canServoTask, nullptr),
};
const StartCheck g_can_checks[] = {{"amplifiers disabled before start", ampsOff, nullptr}};
Executive g_can_exec{kDefaultExecConfig, g_can_tasks, 3,      g_can_checks, 1,
                     sysTick(),          g_can_arm,   nullptr};

}  // namespace

int runCanSelfTest(bool mute_amplifier) {
  g_dev.amplifier(2).faults.mute = mute_amplifier;
  for (int j = 0; j < 6; ++j) g_cs.plant.q[j] = scenario::startQ()(j);
  const double w[6] = {1.5, -2.0, 12.0, 0.1, -0.05, 0.02};
  for (int i = 0; i < 6; ++i) g_cs.plant.wrench_sensor[i] = w[i];
  g_cs.plant.hc_dead_man = true;
  if (g_can_exec.init() != ExecStatus::kOk || g_can_exec.requestStart() != ExecStatus::kOk) {
    sh::write("can: executive refused the CAN task table or the start\n");
    return 5;
  }
  SysTickTime& st = sysTick();
  const std::uint64_t first = st.ticks() + 1;
  for (g_cs.frame = 0; g_cs.frame < kCanFrames; ++g_cs.frame) {
    st.waitForTick(first + g_cs.frame);
    g_can_exec.runFrame(g_cs.frame, (first + g_cs.frame) * kDefaultExecConfig.frame_ns);
  }
  std::uint32_t dropped = 0, rejected = 0;
  for (LoopbackCanNet& n : g_net) {
    for (int i = 0; i < kLoopbackMaxPorts; ++i) {
      dropped += n.port(i).counters().rx_overflow;
      rejected += n.port(i).counters().tx_rejected;
    }
  }
  const can::RxCounters& rc = g_master.counters();
  const std::uint32_t bad =
      rc.wrong_length + rc.wrong_format + rc.out_of_range + rc.stale + rc.tx_failures;
  std::uint32_t misses = 0;
  for (std::size_t i = 0; i < g_can_exec.taskCount(); ++i) {
    misses += g_can_exec.stats(i).deadline_misses;
    sh::write("can task ");
    sh::write(g_can_tasks[i].name);
    sh::write(" max_ns ");
    sh::writeUint(g_can_exec.stats(i).max_ns);
    sh::write("\n");
  }
  sh::write("can: loopback port (no CAN controller on mps2-an500), ");
  sh::writeUint(kCanFrames);
  sh::write(" frames, amplifiers enabled at frame ");
  sh::writeUint(g_cs.enabled_frame);
  sh::write(", accepted ");
  sh::writeUint(rc.accepted);
  sh::write(", bad ");
  sh::writeUint(bad);
  sh::write(", dropped ");
  sh::writeUint(dropped + rejected);
  sh::write(", faults after enable ");
  sh::writeUint(g_cs.faults_after_enable);
  sh::write(", max |q - plant| ");
  sh::writeFixed(g_cs.max_q_err * 1e9, 1);
  sh::write("e-9 rad, max |wrench - plant| ");
  sh::writeFixed(g_cs.max_f_err * 1e3, 1);
  sh::write("e-3\n");
  const bool ok = g_cs.enabled_frame != 0 && g_cs.enabled_frame <= 6 &&
                  g_cs.faults_after_enable == 0 && bad == 0 && dropped + rejected == 0 &&
                  misses == 0 && rc.accepted >= 14 * (kCanFrames - 1) && g_cs.max_q_err <= 1e-5 &&
                  g_cs.max_f_err <= 0.05;
  g_can_arm.setAmplifiersEnabled(false);
  if (!ok) {
    sh::write("can: FAIL\n");
    return 5;
  }
  sh::write("can: ok\n");
  return 0;
}

}  // namespace gcmsc::board
