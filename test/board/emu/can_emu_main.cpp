// gcmsc-can-emu: the fourteen CAN device emulators of drivers/emu (encoders, CiA 402 amplifiers,
// wrist F/T sensor, hand controller) on three SocketCAN interfaces, in front of a rigid-body
// plant of the PUMA 560 with the card's payload (board/linux/move_task.hpp). Cross-built for
// aarch64 beside gcmsc-board (make cross) and run next to it in the emulated card's kernel
// (test/board/board_vcan_test.sh), so the board's tasks drive the CAN drivers, the amplifiers
// and a plant instead of an ideal one.
//
// The plant advances one protocol cycle (1 ms) per SYNC the devices have all seen, in four
// substeps of semi-implicit Euler on M(q) qdd = tau - (C qd + g) - G^2 B qd, with M from core's
// RNE plus the motors' armature G^2 Jm (Coulomb friction left out: it would need a stiction
// model). Devices sample the state at the SYNC; the amplifiers apply the torque of the last RPDO
// from that SYNC on. While any amplifier is not Operation enabled the brakes hold the whole arm
// (the plant does not move), as host_sim's CAN path freezes the plant during the enable sequence.
// The F/T sensor measures the payload's weight (statics only: its inertial force is not
// modelled, < 0.1 N for this move). The hand controller reports its home angles, dead-man held.
// Device time (heartbeats) is protocol time, SYNCs x 1 ms, as on the board.
//
//   gcmsc-can-emu IF0,IF1,IF2 [SECONDS] [--prio P] [--amp-fault-at N] [--amp-watchdog-ms MS]
// runs until SIGTERM/SIGINT or SECONDS (default 600) and prints "emu: ..." counters and the TN
// displacement at the end. --amp-fault-at N: amplifier 2 enters its fault state with an EMCY
// (0x2310, continuous over-current) at the N-th SYNC the devices answered, to show that the
// board stops the arm on a driver fault through the real kernel's CAN stack. --prio P: SCHED_FIFO
// P (below the board's, so the emulator answers as soon as the board's task sleeps). SIGUSR1
// prints an "emu: mark ..." line with the counters and joints at that moment, and at the first
// SYNC after it an "emu: first SYNC after the mark ..." line: how many amplifiers are enabled
// and the largest torque they apply from that SYNC on (the card restart runs: a restarted card
// has disabled them before its first SYNC, and the end's counters equal the mark's unless a
// primitive ran). torque_syncs counts the SYNCs from which any amplifier is enabled or applies a
// torque; enabled_syncs those with all six enabled (the plant moves). --amp-watchdog-ms MS (20
// unless given; 0: off): each amplifier's command watchdog in time (drivers/emu
// AmplifierEmu::watchdog, on CLOCK_MONOTONIC, checked every loop, at least every 2 ms): an
// enabled amplifier that gets no RPDO for MS disables itself, and an "emu: amplifier watchdog"
// line says how many, how long after their last command and at which SYNC. 20 ms is a chosen
// value (20 protocol cycles), not a device's datasheet figure.
#include <sched.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "board/linux/can_arm.hpp"
#include "board/linux/move_task.hpp"
#include "core/arm/dynamics.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/force_control.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/geometry/geometry.hpp"
#include "core/servo/joint_servo.hpp"
#include "drivers/socketcan/socketcan_bus.hpp"
#include "drivers/emu/devices.hpp"

namespace {

using namespace gcmsc;
namespace p = gcmsc::can::protocol;

volatile sig_atomic_t g_stop = 0;
volatile sig_atomic_t g_mark = 0;
void onSignal(int) {
  g_stop = 1;
}
void onMark(int) {
  g_mark = 1;
}

double wallS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Plant {
  ArmModel<6> arm =
      withPayload(puma560::model(), board::move_task::kLoadMassKg, board::move_task::loadComTn());
  JointVec<6> q = board::move_task::startQ();
  JointVec<6> qd = JointVec<6>::Zero();

  void step(const JointVec<6>& tau, double dt) {
    constexpr int kSub = 4;
    const double h = dt / kSub;
    for (int s = 0; s < kSub; ++s) {
      Eigen::Matrix<double, 6, 6> m = inertiaMatrix(arm, q);
      JointVec<6> bias = inverseDynamics(arm, q, qd, JointVec<6>::Zero());
      for (int i = 0; i < 6; ++i) {
        const LinkDynamics& d = arm.dyn[static_cast<std::size_t>(i)];
        m(i, i) += d.gear * d.gear * d.jm;
        bias(i) += d.gear * d.gear * d.viscous * qd(i);
      }
      const JointVec<6> qdd = m.ldlt().solve(tau - bias);
      qd += h * qdd;
      q += h * qd;
    }
  }

  // The payload's weight on the sensor, in SENSOR axes at the SENSOR origin.
  void sensorWrench(double (&w)[6]) const {
    MassProp load;
    load.mass = board::move_task::kLoadMassKg;
    load.com = board::move_task::loadComTn();
    const Vec6 ws = wrenchToFrame(board::move_task::trSensor(),
                                  gravityWrenchTn(load, forwardKinematics(arm, q).linear()));
    for (int i = 0; i < 6; ++i) w[i] = ws(i);
  }
};

bool splitIf(const char* s, char (&out)[p::kBusCount][16]) {
  for (int b = 0; b < p::kBusCount; ++b) {
    std::size_t n = 0;
    while (s[n] != '\0' && s[n] != ',') ++n;
    if (n == 0 || n >= sizeof out[b]) return false;
    std::memcpy(out[b], s, n);
    out[b][n] = '\0';
    s += n;
    if (b + 1 < p::kBusCount) {
      if (*s != ',') return false;
      ++s;
    }
  }
  return *s == '\0';
}

can::SocketCanBus g_ports[14];
// A bus per interface that receives only SYNC: waiting on these wakes the emulator the moment a
// SYNC arrives (the devices' own ports are drained by every step). At most kMaxWakeDrain SYNCs
// are dropped per wake-up; more wake the next wait at once.
can::SocketCanBus g_wake[p::kBusCount];
constexpr int kMaxWakeDrain = 64;

bool openPort(can::SocketCanBus& port, const char* ifname, const std::uint32_t* ids, int n,
              bool fd = true) {
  can::SocketCanConfig c;
  c.ifname = ifname;
  c.filter_ids = ids;
  c.n_filters = n;
  c.fd = fd;
  const can::OpenStatus s = port.open(c);
  if (s != can::OpenStatus::kOk) {
    std::fprintf(stderr, "gcmsc-can-emu: open %s failed (status %u)\n", ifname,
                 static_cast<unsigned>(s));
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  char ifs[p::kBusCount][16] = {};
  if (argc < 2 || !splitIf(argv[1], ifs)) {
    std::fprintf(stderr, "usage: gcmsc-can-emu IF0,IF1,IF2 [SECONDS]\n");
    return 2;
  }
  double limit_s = 600.0;
  long fault_at = -1;
  long watchdog_ms = 20;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--amp-fault-at") == 0 && i + 1 < argc) {
      fault_at = std::strtol(argv[++i], nullptr, 10);
    } else if (std::strcmp(argv[i], "--amp-watchdog-ms") == 0 && i + 1 < argc) {
      watchdog_ms = std::strtol(argv[++i], nullptr, 10);
      if (watchdog_ms < 0) {
        std::fprintf(stderr, "gcmsc-can-emu: --amp-watchdog-ms must be >= 0\n");
        return 2;
      }
    } else if (std::strcmp(argv[i], "--prio") == 0 && i + 1 < argc) {
      sched_param sp{};
      sp.sched_priority = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        std::fprintf(stderr, "gcmsc-can-emu: SCHED_FIFO %d failed\n", sp.sched_priority);
        return 1;
      }
    } else {
      limit_s = std::atof(argv[i]);
    }
  }
  signal(SIGTERM, onSignal);
  signal(SIGINT, onSignal);
  signal(SIGUSR1, onMark);
  for (int j = 0; j < 6; ++j) {
    const std::uint32_t enc_ids[] = {p::kSyncId};
    const std::uint32_t amp_ids[] = {p::kSyncId, p::amplifierRpdoId(j)};
    if (!openPort(g_ports[j], ifs[p::kEncoderBus[j]], enc_ids, 1) ||
        !openPort(g_ports[6 + j], ifs[p::kAmplifierBus[j]], amp_ids, 2)) {
      return 1;
    }
  }
  const std::uint32_t fts_ids[] = {p::kSyncId};
  const std::uint32_t hc_ids[] = {p::kSyncId, p::kHandRpdoId};
  if (!openPort(g_ports[12], ifs[p::kForceSensorBus], fts_ids, 1) ||
      !openPort(g_ports[13], ifs[p::kForceSensorBus], hc_ids, 2)) {
    return 1;
  }
  can::Bus* enc[6] = {&g_ports[0], &g_ports[1], &g_ports[2], &g_ports[3], &g_ports[4], &g_ports[5]};
  can::Bus* amp[6] = {&g_ports[6], &g_ports[7],  &g_ports[8],
                      &g_ports[9], &g_ports[10], &g_ports[11]};
  static hostsim::DeviceEmulators dev(enc, amp, g_ports[12], g_ports[13],
                                      board::cardForceCalibration());
  static Plant plant;
  const std::uint32_t sync_ids[] = {p::kSyncId};
  const can::SocketCanBus* wake[p::kBusCount];
  for (int b = 0; b < p::kBusCount; ++b) {
    if (!openPort(g_wake[b], ifs[b], sync_ids, 1, false)) return 1;
    wake[b] = &g_wake[b];
  }
  for (int j = 0; j < 6; ++j) dev.amplifier(j).setCommandWatchdog(watchdog_ms * 1000000);
  const JointVec<6> hc_home = handControllerHome();
  const Transform tn0 = forwardKinematics(plant.arm, plant.q);
  std::printf("emu: ready on %s,%s,%s\n", ifs[0], ifs[1], ifs[2]);
  std::fflush(stdout);

  const auto minSeen = [] {
    std::uint32_t seen = dev.forceSensor().syncsSeen();
    for (int j = 0; j < 6; ++j)
      seen = std::min(seen, std::min(dev.encoder(j).syncsSeen(), dev.amplifier(j).syncsSeen()));
    return std::min(seen, dev.handController().syncsSeen());
  };
  std::uint32_t integrated = 0, enabled_syncs = 0, braked_syncs = 0, torque_syncs = 0;
  std::uint32_t injected_at = 0;
  bool after_mark = false;
  double max_tau = 0.0;
  const double t_end = wallS() + limit_s;
  while (g_stop == 0 && wallS() < t_end) {
    if (g_mark != 0) {
      g_mark = 0;
      std::printf(
          "emu: mark syncs=%u enabled_syncs=%u braked_syncs=%u torque_syncs=%u "
          "q=%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
          integrated, enabled_syncs, braked_syncs, torque_syncs, plant.q(0), plant.q(1), plant.q(2),
          plant.q(3), plant.q(4), plant.q(5));
      std::fflush(stdout);
      after_mark = true;
    }
    hostsim::CanPlantState ps;
    double w[6];
    plant.sensorWrench(w);
    for (int i = 0; i < 6; ++i) {
      ps.q[i] = plant.q(i);
      ps.qd[i] = plant.qd(i);
      ps.wrench_sensor[i] = w[i];
      ps.hc_q[i] = hc_home(i);
    }
    ps.hc_dead_man = true;
    dev.step(static_cast<std::int64_t>(integrated) * p::kCyclePeriodUs * 1000, ps);
    const auto wall_ns = static_cast<std::int64_t>(wallS() * 1e9);
    int tripped = 0;
    std::int64_t last_cmd_ns = 0;
    for (int j = 0; j < 6; ++j) {
      if (dev.amplifier(j).watchdog(wall_ns)) {
        ++tripped;
        last_cmd_ns = std::max(last_cmd_ns, dev.amplifier(j).lastCommandNs());
      }
    }
    if (tripped > 0) {
      std::printf(
          "emu: amplifier watchdog: disabled=%d after_ms=%.1f at_sync=%u enabled_syncs=%u\n",
          tripped, 1e-6 * static_cast<double>(wall_ns - last_cmd_ns), integrated, enabled_syncs);
      std::fflush(stdout);
    }
    const std::uint32_t seen = minSeen();
    bool advanced = false;
    while (integrated < seen) {  // one plant cycle per SYNC all devices answered
      const hostsim::CanActuation a = dev.actuation();
      bool all_on = true;
      int n_on = 0;
      JointVec<6> tau;
      for (int j = 0; j < 6; ++j) {
        all_on = all_on && a.amp_enabled[j];
        n_on += a.amp_enabled[j] ? 1 : 0;
        tau(j) = a.joint_torque_nm[j];
        max_tau = std::max(max_tau, std::fabs(tau(j)));
      }
      const double sync_tau = tau.cwiseAbs().maxCoeff();
      if (n_on > 0 || sync_tau != 0.0) ++torque_syncs;
      if (after_mark) {
        after_mark = false;
        std::printf("emu: first SYNC after the mark: amplifiers_enabled=%d max_tau_nm=%.3f\n", n_on,
                    sync_tau);
        std::fflush(stdout);
      }
      if (all_on) {
        plant.step(tau, 1e-6 * p::kCyclePeriodUs);
        ++enabled_syncs;
      } else {
        plant.qd.setZero();  // brakes on
        ++braked_syncs;
      }
      ++integrated;
      advanced = true;
      if (fault_at >= 0 && integrated == static_cast<std::uint32_t>(fault_at)) {
        dev.amplifier(2).injectFault(0x2310);
        injected_at = integrated;
      }
    }
    if (!advanced) {  // wait for the next SYNC on any bus (2 ms: re-check the stop flag)
      if (can::SocketCanBus::waitReadable(wake, p::kBusCount, 2)) {
        can::Frame f;
        for (can::SocketCanBus& b : g_wake) {
          for (int k = 0; k < kMaxWakeDrain && b.receive(f) == can::RecvStatus::kFrame; ++k) {
          }
        }
      }
    }
  }
  if (injected_at != 0)
    std::printf("emu: amplifier 2 fault 0x2310 injected at SYNC %u\n", injected_at);
  const Transform tn = forwardKinematics(plant.arm, plant.q);
  const Vec3 d = tn0.inverse() * tn.translation();  // TN displacement in the start TN frame
  std::printf(
      "emu: syncs=%u enabled_syncs=%u braked_syncs=%u torque_syncs=%u max_tau_nm=%.3f "
      "tn_move_mm=%.3f,%.3f,%.3f tn_rot_deg=%.3f q_final=%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
      integrated, enabled_syncs, braked_syncs, torque_syncs, max_tau, 1000.0 * d.x(),
      1000.0 * d.y(), 1000.0 * d.z(),
      180.0 / 3.14159265358979323846 *
          std::atan2(tn0.linear().col(0).cross(tn.linear().col(0)).dot(tn0.linear().col(2)),
                     tn0.linear().col(0).dot(tn.linear().col(0))),
      plant.q(0), plant.q(1), plant.q(2), plant.q(3), plant.q(4), plant.q(5));
  return 0;
}
