// gcmsc-board: the arm controller card's executive on aarch64 Linux (one place wires the target:
// every object is a static instance here). Real-time set-up (mlockall, SCHED_FIFO, CPU affinity),
// the minor frame paced by clock_nanosleep(TIMER_ABSTIME) on CLOCK_MONOTONIC, a UDP endpoint for
// commands ("start", "stop", "clear") and telemetry (one status line per telemetry period to the
// last command sender, or to --telemetry).
//
// Two arms:
//  - --can IF0,IF1,IF2: the arm over CAN (board/linux/can_arm.hpp): the three SocketCAN buses of
//    the layout, the drivers' CanMaster/CanSupervisor; task "sync" sends SYNC at the frame start,
//    task "servo" reads the encoders and the F/T sensor after the sensor window (45 % of the
//    frame), supervises (a typed fault stops the arm with its own cause and the primitive with its
//    own result code, executive/driver_faults.hpp), runs the joint servo and sends the
//    amplifier RPDOs (CiA 402 enable sequence while the executive has the amplifiers enabled,
//    Shutdown otherwise); the Cartesian task runs the card's guarded move
//    (board/linux/move_task.hpp) on the encoders' angles and the calibrated wrench. Run against the
//    device emulators (gcmsc-can-emu) on vcan under qemu-system-aarch64 by
//    test/board/board_vcan_test.sh.
//  - without --can: a perfect plant (measured = commanded) with the firmware's all-sources
//    scenario (executive/scenario.hpp), for qemu-user (no AF_CAN there).
//
//  - --uplink PORT --key1 FILE [--key2 FILE] (without --can): the remote site of the uplink
//    (board/linux/primitive_host.hpp, docs/uplink.md): core's RemoteSite, the same code as in
//    gcmsc-sim --remote, serves the stations' authenticated commands in the command task; the
//    primitives they start run on the perfect plant with a zero, valid wrench and a still hand
//    controller from the kinematic plant's home posture (host_sim/uplink/kinematic_plant.hpp),
//    each stepped once per its Cartesian period.
//
//   gcmsc-board [--frames N] [--frame-us U] [--prio P] [--cpu C] [--no-rt]
//               [--udp PORT] [--telemetry PORT] [--can IF0,IF1,IF2] [--autostart]
//               [--uplink PORT --key1 FILE [--key2 FILE]]
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "executive/driver_faults.hpp"
#include "executive/executive.hpp"
#include "executive/primitive_stop.hpp"
#include "executive/scenario.hpp"
#include "board/linux/can_arm.hpp"
#include "board/linux/move_task.hpp"
#include "board/linux/primitive_host.hpp"
#include "board/linux/port/emergency.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/servo/joint_servo.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"

namespace gcmsc::board {
namespace {

struct Options {
  long frames = 0;  // 0: run until a "quit" command
  long frame_us = 1000;
  int prio = 80;
  int cpu = -1;
  bool rt = true;
  int udp_port = 0;
  int telemetry_port = 0;
  const char* can = nullptr;  // "IF0,IF1,IF2": the arm over CAN
  char can_if[can::protocol::kBusCount][16] = {};
  bool autostart = false;
  int uplink_port = 0;  // the uplink's remote site (needs --key1)
  const char* key1 = nullptr;
  const char* key2 = nullptr;
};

class ClockTime final : public TimeSource {
 public:
  std::uint64_t nowNs() override {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
           static_cast<std::uint64_t>(ts.tv_nsec);
  }
  void waitUntilNs(std::uint64_t t) override {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t / 1'000'000'000u);
    ts.tv_nsec = static_cast<long>(t % 1'000'000'000u);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
};

struct Arm final : ArmSafetyPort {
  bool enabled = false;
  double scale = 0.0;
  bool hold = false;  // the servo task latches the measured angles as its setpoint
  void setAmplifiersEnabled(bool on) override { enabled = on; }
  void holdPosition() override { hold = true; }
  void setTorqueScale(double s) override { scale = s; }
};

struct Udp {
  int fd = -1;
  sockaddr_in peer{};
  bool have_peer = false;
  std::uint32_t commands = 0;
  std::uint32_t rejected = 0;
};

// CAN mode: frames after which --autostart starts the move (heartbeats seen, samples fresh).
constexpr std::uint64_t kCanSettleFrames = 60;
// CAN mode: sample age at the servo task (sampled at SYNC, read after the sensor window) [s].
constexpr double kCanSampleAge = 0.00045;
constexpr std::int64_t kProtocolCycleNs = std::int64_t{can::protocol::kCyclePeriodUs} * 1000;

struct App {
  Options opt;
  ClockTime clock;
  Arm arm;
  Udp udp;
  CanArm can;
  bool can_mode = false;
  ArmModel<6> model = puma560::model();
  // CAN mode: the servo's gravity compensation includes the move's payload.
  ArmModel<6> model_load =
      withPayload(puma560::model(), move_task::kLoadMassKg, move_task::loadComTn());
  JointServo<6> servo{model, servoGainsForBandwidth(model, scenario::startQ(), 10.0, 1.0), 0.001};
  JointServo<6> servo_load{
      model_load, servoGainsForBandwidth(model_load, move_task::startQ(), 10.0, 1.0), 0.001};
  Gcmsc prim{model};
  JointVec<6> q = scenario::startQ();
  JointVec<6> tau = JointVec<6>::Zero();
  int step = 0;
  bool quit = false;
  bool autostart_pending = false;
  std::uint64_t frame = 0;
  Transform tn_start = Transform::Identity();  // CAN mode: TN at the start of the move
  Vec3 tn_end_mm = Vec3::Zero();  // ... and its displacement when the primitive ended [mm]
  bool tn_end_set = false;
  std::size_t servo_task = 0;  // task-table indices for the status line
  std::size_t cart_task = 1;
  Executive* exec = nullptr;
  // Uplink mode (--uplink).
  uplink::RemoteSite* remote = nullptr;
  std::uint64_t uplink_t0_ns = 0;
};

App g_app;  // the card's one application instance (static, no heap)
uplink::SodiumMac g_mac1, g_mac2;
uplink::UdpSocket g_uplink_socket;
uplink::UdpRemotePort g_uplink_port{g_uplink_socket};
BoardPrimitiveHost g_uplink_host{g_app.prim, g_app.q};
// The remote site's static storage (about 200 kB): constructed once for the warm-up, destroyed,
// then constructed again for service (placement new: no heap).
alignas(uplink::RemoteSite) unsigned char g_remote_storage[sizeof(uplink::RemoteSite)];

}  // namespace
}  // namespace gcmsc::board

// Instruction-count markers around the uplink's work (test/board/board_remote_test.sh runs the
// card under qemu-aarch64 with tools/wcet/insn_plugin.c on their addresses, as make wcet does):
// distinct bodies (no identical-code folding), never inlined, a few instructions each.
volatile int g_uplink_mark;
extern "C" {
__attribute__((noinline)) void gcmsc_uplink_b_rx() {
  g_uplink_mark = 1;
}
__attribute__((noinline)) void gcmsc_uplink_e_rx() {
  g_uplink_mark = 2;
}
__attribute__((noinline)) void gcmsc_uplink_b_tick() {
  g_uplink_mark = 3;
}
__attribute__((noinline)) void gcmsc_uplink_e_tick() {
  g_uplink_mark = 4;
}
__attribute__((noinline)) void gcmsc_uplink_b_frame() {
  g_uplink_mark = 5;
}
__attribute__((noinline)) void gcmsc_uplink_e_frame() {
  g_uplink_mark = 6;
}
}

namespace gcmsc::board {
namespace {

// The kinematic plant's home posture (host_sim/uplink/kinematic_plant.hpp KinematicPlant::homeQ),
// so that the card's results can be compared with gcmsc-umi simulate --plant kinematic.
JointVec<6> uplinkHomeQ() {
  JointVec<6> q;
  q << 0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0;
  return q;
}

void servoTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (a->arm.hold) {
    a->servo.reset(a->q);
    a->arm.hold = false;
  }
  (void)a->servo.step(a->q, a->tau);
  a->tau *= a->arm.scale;
}

// ---- CAN mode tasks
std::int64_t protocolTime(const App& a) {
  return static_cast<std::int64_t>(a.frame) * kProtocolCycleNs;
}

void syncTask(void* p) {
  auto* a = static_cast<App*>(p);
  a->can.sync(protocolTime(*a));
}

// Sensors of this cycle, supervision, the joint servo and the amplifier commands.
void canServoTask(void* p) {
  auto* a = static_cast<App*>(p);
  const can::FaultSet& f = a->can.sense(protocolTime(*a));
  a->q = a->can.jointAngles();
  const ExecState st = a->exec->state();
  const bool active = st == ExecState::kRunning || st == ExecState::kStopping;
  // One cause per stop, the root cause; hand-controller faults only while teleoperation is on.
  if (active) (void)reportDriverFaults(*a->exec, relevantFaults(f, a->prim.params().fusion.teleop));
  if (a->arm.hold) {
    a->servo_load.reset(a->q);
    a->arm.hold = false;
  }
  a->tau.setZero();
  if (active) {
    (void)a->servo_load.step(a->q, a->tau);
    a->tau *= a->arm.scale;
  }
  a->can.command(a->tau, a->arm.enabled);
}

void canCartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running()) return;
  GcmscInputs in;
  in.q = a->q;
  in.wrench = a->can.wrench();
  in.wrench_valid = a->can.wrenchValid();
  in.wrench_age = kCanSampleAge;
  in.hand_valid = false;
  in.sensor_fault = a->can.faults().any();
  GcmscOutputs out;
  const GcmscResult r = a->prim.step(in, out);
  a->servo_load.setTarget(out.q_cmd, 0.001);
  ++a->step;
  if (!a->prim.running()) {
    // Measured (encoders over CAN), in the start TN frame.
    a->tn_end_mm =
        1000.0 * (a->tn_start.inverse() * forwardKinematics(a->model, a->q).translation());
    a->tn_end_set = true;
  }
  if (r != GcmscResult::kRunning) {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

// Uplink mode: one Cartesian cycle per the primitive's period, on the perfect plant with a zero,
// valid wrench and a still hand controller (as the kinematic plant).
void uplinkCartesian(App* a) {
  const double period_us = a->prim.params().system.cartesianPeriod * 1e6;
  const long div = std::max(1L, std::lround(period_us / static_cast<double>(a->opt.frame_us)));
  if (a->frame % static_cast<std::uint64_t>(div) != 0) return;
  GcmscInputs in;
  in.q = a->q;
  in.wrench_valid = true;
  in.hand_valid = true;
  GcmscOutputs out;
  const GcmscResult r = a->prim.step(in, out);
  ++a->step;
  if (r == GcmscResult::kRunning) {
    a->servo.setTarget(out.q_cmd, period_us * 1e-6);
    a->q = out.q_cmd;
  } else {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

void cartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running()) return;
  if (a->remote != nullptr) {
    uplinkCartesian(a);
    return;
  }
  GcmscInputs in;
  in.q = a->q;
  scenario::inputs(a->step < scenario::kSteps ? a->step : scenario::kSteps - 1, in);
  GcmscOutputs out;
  const GcmscResult r = a->prim.step(in, out);
  a->servo.setTarget(out.q_cmd, 0.001);
  a->q = out.q_cmd;
  ++a->step;
  if (r != GcmscResult::kRunning) {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

void startMotion(App* a) {
  if (a->exec->state() != ExecState::kIdle) return;
  a->step = 0;
  if (a->can_mode) {
    a->servo_load.reset(a->q);
    a->tn_start = forwardKinematics(a->model, a->q);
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

// Uplink mode: at most kUplinkDatagramsPerFrame datagrams into the remote site (one MAC
// verify each), then its tick (at most one command, one parameter-set job and two frames per
// station: core/uplink/remote_site.hpp), after the Cartesian task of the frame. More datagrams
// wait in the socket's receive buffer for the next frames (1000 a second at 1 ms).
constexpr int kUplinkDatagramsPerFrame = 1;
void uplinkCommands(App* a) {
  gcmsc_uplink_b_frame();
  const double now =
      static_cast<double>(a->clock.nowNs() - a->uplink_t0_ns) * 1e-9;  // [s] since start-up
  g_uplink_host.poll();
  static std::uint8_t buf[uplink::kMaxFrame + 64];
  for (int i = 0; i < kUplinkDatagramsPerFrame; ++i) {
    sockaddr_in from{};
    const long n = g_uplink_socket.receive(buf, sizeof buf, from, 0.0);
    if (n < 0) break;
    gcmsc_uplink_b_rx();
    std::uint8_t src = 0;
    (void)a->remote->onDatagram(buf, static_cast<std::size_t>(n), now, src);
    gcmsc_uplink_e_rx();
    if (src != 0) g_uplink_port.learn(src, from);
  }
  gcmsc_uplink_b_tick();
  a->remote->tick(now, g_uplink_host, g_uplink_port);
  gcmsc_uplink_e_tick();
  gcmsc_uplink_e_frame();
}

struct DiscardPort final : uplink::DatagramPort {
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override {}
};

// Runs the remote site's command path once before the first frame (as warmUp() does for the
// tasks), on a throwaway instance in the service instance's storage: a start and a queue of the
// all-sources parameter set from the home posture, status, a stop that flushes. So first-touch
// page faults and, under qemu, the translation of that code do not land in a frame.
void warmUpUplink(App& a, const uplink::RemoteConfig& rc) {
  auto* rs = new (g_remote_storage) uplink::RemoteSite(g_mac1, g_mac2, rc, 1);
  uplink::GcmscHost host(a.prim);
  host.setMeasuredJoints(uplinkHomeQ());
  DiscardPort port;
  static uplink::PrimitiveCommand cmd;
  cmd.command_id = 1;
  cmd.accept_mask = uplink::resultBit(GcmscResult::kEndConditionsMet);
  cmd.params = scenario::params();
  static std::uint8_t payload[uplink::kPrimitiveCommandSize];
  static std::uint8_t frame[uplink::kMaxFrame];
  const std::size_t n_cmd = uplink::encode(cmd, payload, sizeof payload);
  const std::uint8_t simple[uplink::kSimpleCommandSize] = {1, 0, 0, 0, 0};
  const uplink::MsgType seq[] = {uplink::MsgType::kAuthorityRequest, uplink::MsgType::kStart,
                                 uplink::MsgType::kQueue, uplink::MsgType::kStatusRequest,
                                 uplink::MsgType::kStop};
  double now = 0.0;
  std::uint32_t k = 0;
  for (const uplink::MsgType t : seq) {
    uplink::Header h;
    h.type = t;
    h.src = uplink::kStation1;
    h.dst = uplink::kRemote;
    const bool prim = t == uplink::MsgType::kStart || t == uplink::MsgType::kQueue;
    h.payload_len = static_cast<std::uint16_t>(prim ? n_cmd : sizeof simple);
    h.packet = ++k;
    h.seq = k;
    const std::size_t n =
        uplink::encodeFrame(h, prim ? payload : simple, g_mac1, frame, sizeof frame);
    std::uint8_t src = 0;
    (void)rs->onDatagram(frame, n, now, src);
    for (int i = 0; i < 4; ++i) rs->tick(now += 0.001, host, port);
  }
  a.prim.abort(GcmscResult::kAborted);
  rs->~RemoteSite();
}

void commandTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (a->remote != nullptr) uplinkCommands(a);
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

std::uint32_t misses(const Executive& e) {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < e.taskCount(); ++i) n += e.stats(i).deadline_misses;
  return n;
}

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

// CAN mode: a bus that went bus-off is restarted here, only while the arm is not moving
// (idle or fault); a moving arm has already been stopped by the kFaultBusOff fault.
void housekeepingTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->can_mode) return;
  const ExecState st = a->exec->state();
  if (st != ExecState::kIdle && st != ExecState::kFault) return;
  for (int b = 0; b < can::protocol::kBusCount; ++b) {
    can::Bus& bus = a->can.master().bus(b);
    if (bus.state() == can::BusState::kBusOff) (void)bus.restart();
  }
}

bool ampsDisabledBeforeStart(void* p) {
  return !static_cast<App*>(p)->arm.enabled;
}
bool primitiveArmed(void* p) {
  return static_cast<App*>(p)->prim.running();
}
// CAN mode: every device answered this cycle without a typed fault, and every amplifier is
// disabled and not in fault (so the enable sequence starts from a known state).
bool canHealthy(void* p) {
  const App* a = static_cast<App*>(p);
  return !a->can_mode ||
         (a->can.counters().cycles > 0 && !a->can.faults().any() && a->can.allDisabledNoFault());
}

void emergencyOff(void* p) {
  static_cast<App*>(p)->arm.setAmplifiersEnabled(false);
}

constexpr std::uint32_t kUs = 1000;
// Budgets/deadlines for the 1 ms frame; scaled with --frame-us by main().
// CAN mode: SYNC at the frame start, the servo after a 450 us sensor window (the devices answer
// within it; host_sim's CanRig polls at 600 us), the Cartesian cycle right after it. The servo
// task's budget holds its ~25 socket calls (drain three buses, seven RPDOs): about 145,000
// instructions of an emulated Cortex-A53 including the kernel's CAN stack (qemu -icount).
TaskSpec g_can_tasks[] = {
    {"sync", 1, 0, 0, 60 * kUs, 100 * kUs, kAlwaysStates, syncTask, &g_app},
    {"servo", 1, 0, 450 * kUs, 250 * kUs, 750 * kUs, kAlwaysStates, canServoTask, &g_app},
    {"cartesian", 1, 0, 750 * kUs, 150 * kUs, 920 * kUs, stateBit(ExecState::kRunning),
     canCartesianTask, &g_app},
    {"command", 1, 0, 920 * kUs, 20 * kUs, 950 * kUs, kAlwaysStates, commandTask, &g_app},
    {"telemetry", 10, 0, 950 * kUs, 25 * kUs, 1000 * kUs, kAlwaysStates, telemetryTask, &g_app},
    {"housekeeping", 100, 5, 950 * kUs, 25 * kUs, 1000 * kUs, kAlwaysStates, housekeepingTask,
     &g_app},
};
TaskSpec g_tasks[] = {
    {"servo", 1, 0, 0, 150 * kUs, 200 * kUs, kActiveStates, servoTask, &g_app},
    {"cartesian", 1, 0, 200 * kUs, 400 * kUs, 700 * kUs, stateBit(ExecState::kRunning),
     cartesianTask, &g_app},
    {"command", 1, 0, 700 * kUs, 50 * kUs, 800 * kUs, kAlwaysStates, commandTask, &g_app},
    {"telemetry", 10, 0, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, telemetryTask, &g_app},
    {"housekeeping", 100, 5, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, housekeepingTask,
     &g_app},
};
// Uplink mode (--uplink): the command task serves the remote site. Its work per frame is bounded
// by design (at most one datagram, one MAC verify, one parameter-set decode or start, two MAC'd
// frames: core/uplink/remote_site.hpp); measured at most 119,836 aarch64 instructions
// (tools/wcet/uplink_a64.cpp, test/board/uplink_a64_insn_test.sh asserts <= 150,000), so it gets
// a 300 us budget, which needs 0.5 instructions/ns (a Cortex-A53 at 1.2 GHz retires more). The
// Cartesian task's budget shrinks to 300 us for it (its worst is 16,806 instructions).
TaskSpec g_uplink_tasks[] = {
    {"servo", 1, 0, 0, 150 * kUs, 200 * kUs, kActiveStates, servoTask, &g_app},
    {"cartesian", 1, 0, 200 * kUs, 300 * kUs, 500 * kUs, stateBit(ExecState::kRunning),
     cartesianTask, &g_app},
    {"command", 1, 0, 500 * kUs, 300 * kUs, 800 * kUs, kAlwaysStates, commandTask, &g_app},
    {"telemetry", 10, 0, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, telemetryTask, &g_app},
    {"housekeeping", 100, 5, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, housekeepingTask,
     &g_app},
};
const StartCheck g_checks[] = {
    {"amplifiers disabled before start", ampsDisabledBeforeStart, &g_app},
    {"primitive started with a valid parameter set", primitiveArmed, &g_app},
    {"CAN devices fresh, no typed fault, amplifiers disabled", canHealthy, &g_app},
};

// "IF0,IF1,IF2" -> opt.can_if; false unless exactly three names of 1..15 characters.
bool splitCanInterfaces(Options& o) {
  const char* s = o.can;
  for (int b = 0; b < can::protocol::kBusCount; ++b) {
    std::size_t n = 0;
    while (s[n] != '\0' && s[n] != ',') ++n;
    if (n == 0 || n >= sizeof o.can_if[b]) return false;
    std::memcpy(o.can_if[b], s, n);
    o.can_if[b][n] = '\0';
    s += n;
    if (b + 1 < can::protocol::kBusCount) {
      if (*s != ',') return false;
      ++s;
    }
  }
  return *s == '\0';
}

bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_val = i + 1 < argc;
    if (std::strcmp(a, "--no-rt") == 0) {
      o.rt = false;
    } else if (std::strcmp(a, "--autostart") == 0) {
      o.autostart = true;
    } else if (has_val && std::strcmp(a, "--frames") == 0) {
      o.frames = std::strtol(argv[++i], nullptr, 10);
    } else if (has_val && std::strcmp(a, "--frame-us") == 0) {
      o.frame_us = std::strtol(argv[++i], nullptr, 10);
    } else if (has_val && std::strcmp(a, "--prio") == 0) {
      o.prio = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--cpu") == 0) {
      o.cpu = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--udp") == 0) {
      o.udp_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--telemetry") == 0) {
      o.telemetry_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--uplink") == 0) {
      o.uplink_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--key1") == 0) {
      o.key1 = argv[++i];
    } else if (has_val && std::strcmp(a, "--key2") == 0) {
      o.key2 = argv[++i];
    } else if (has_val && std::strcmp(a, "--can") == 0) {
      o.can = argv[++i];
    } else {
      std::fprintf(stderr, "gcmsc-board: unknown or incomplete option '%s'\n", a);
      return false;
    }
  }
  if (o.can != nullptr && !splitCanInterfaces(o)) {
    std::fprintf(stderr, "gcmsc-board: --can takes three interface names: IF0,IF1,IF2\n");
    return false;
  }
  if (o.uplink_port != 0 && (o.key1 == nullptr || o.can != nullptr || o.autostart)) {
    std::fprintf(stderr, "gcmsc-board: --uplink needs --key1, and not --can or --autostart\n");
    return false;
  }
  if (o.frames < 0 || o.frame_us < 1000 || o.frame_us > 100000 || o.prio < 1 || o.prio > 99 ||
      o.udp_port < 0 || o.udp_port > 65535 || o.telemetry_port < 0 || o.telemetry_port > 65535 ||
      o.uplink_port < 0 || o.uplink_port > 65535) {
    std::fprintf(stderr,
                 "gcmsc-board: out of range (frames >= 0, 1000 <= frame-us <= 100000, "
                 "1 <= prio <= 99, ports 0..65535)\n");
    return false;
  }
  return true;
}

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

bool openUdp(App& a) {
  if (a.opt.udp_port == 0) return true;
  a.udp.fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(a.opt.udp_port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (a.udp.fd < 0 || bind(a.udp.fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "gcmsc-board: udp port %d: %s\n", a.opt.udp_port, std::strerror(errno));
    return false;
  }
  if (a.opt.telemetry_port != 0) {
    a.udp.peer = addr;
    a.udp.peer.sin_port = htons(static_cast<std::uint16_t>(a.opt.telemetry_port));
    a.udp.have_peer = true;
  }
  return true;
}

bool openCan(App& a) {
  if (a.opt.can == nullptr) return true;
  const char* const names[can::protocol::kBusCount] = {a.opt.can_if[0], a.opt.can_if[1],
                                                       a.opt.can_if[2]};
  return a.can.open(names);
}

// Runs the servo and one primitive cycle once before the first frame (then resets them), so
// that first-touch page faults and (under qemu) code translation do not land in frame 0.
void warmUp(App& a) {
  if (a.can_mode) {  // the same for the CAN tasks' servo and parameter set
    a.q = move_task::startQ();
    a.servo_load.reset(a.q);
    (void)a.servo_load.step(a.q, a.tau);
    if (a.prim.start(move_task::params(), a.q).ok()) {
      GcmscInputs in;
      in.q = a.q;
      in.wrench_valid = true;
      GcmscOutputs out;
      (void)a.prim.step(in, out);
      a.prim.abort(GcmscResult::kAborted);
    }
    a.tau.setZero();  // a.q is replaced by the encoders' angles from the first cycle on
    return;
  }
  a.servo.reset(a.q);
  (void)a.servo.step(a.q, a.tau);
  if (a.prim.start(scenario::params(), a.q).ok()) {
    GcmscInputs in;
    in.q = a.q;
    scenario::inputs(0, in);
    GcmscOutputs out;
    (void)a.prim.step(in, out);
    a.prim.abort(GcmscResult::kAborted);
  }
  a.q = scenario::startQ();
  a.tau.setZero();
  a.servo.reset(a.q);
}

}  // namespace
}  // namespace gcmsc::board

int main(int argc, char** argv) {
  using namespace gcmsc::board;
  App& a = g_app;
  if (!parseArgs(argc, argv, a.opt)) return 2;
  const auto scale = static_cast<std::uint32_t>(a.opt.frame_us);  // us per frame / 1000 us
  gcmsc::board::ExecConfig cfg = kDefaultExecConfig;
  cfg.frame_ns = static_cast<std::uint32_t>(a.opt.frame_us) * 1000u;
  cfg.watchdog_timeout_ns = 3u * cfg.frame_ns;
  a.can_mode = a.opt.can != nullptr;
  const bool uplink_mode = a.opt.uplink_port != 0;
  TaskSpec* tasks = a.can_mode ? g_can_tasks : (uplink_mode ? g_uplink_tasks : g_tasks);
  const std::size_t n_tasks = a.can_mode    ? sizeof g_can_tasks / sizeof g_can_tasks[0]
                              : uplink_mode ? sizeof g_uplink_tasks / sizeof g_uplink_tasks[0]
                                            : sizeof g_tasks / sizeof g_tasks[0];
  for (std::size_t i = 0; i < n_tasks; ++i) {
    TaskSpec& t = tasks[i];
    t.offset_ns = t.offset_ns / 1000u * scale;
    t.budget_ns = t.budget_ns / 1000u * scale;
    t.deadline_ns = t.deadline_ns / 1000u * scale;
  }
  static Executive exec{cfg, tasks, n_tasks, g_checks, 3, a.clock, a.arm, nullptr};
  a.servo_task = a.can_mode ? 1 : 0;
  a.cart_task = a.can_mode ? 2 : 1;
  a.exec = &exec;
  exec.setStopHook(abortPrimitiveOnStop, &a.prim);
  setEmergencyStop(emergencyOff, &a);
  if (exec.init() != ExecStatus::kOk) {
    std::fprintf(stderr, "gcmsc-board: task table refused (config error %u)\n",
                 static_cast<unsigned>(exec.configError()));
    return 1;
  }
  if (!realtimeSetup(a.opt) || !openUdp(a) || !openCan(a)) return 1;
  warmUp(a);
  a.autostart_pending = a.opt.autostart;
  if (a.opt.uplink_port != 0) {
    // The remote site (about 200 kB, static). Packet numbers start above anything sent before
    // under the same keys: the wall clock in microseconds (docs/uplink.md, "Known limit").
    if (!gcmsc::uplink::sodiumInit()) {
      std::fprintf(stderr, "gcmsc-board: libsodium cannot be initialised\n");
      return 1;
    }
    if (const gcmsc::uplink::KeyResult k = g_mac1.loadKeyFile(a.opt.key1); !k.ok()) {
      std::fprintf(stderr, "gcmsc-board: --key1 %s: %s\n", a.opt.key1,
                   gcmsc::uplink::toString(k.status));
      return 1;
    }
    if (a.opt.key2 == nullptr) {
      g_mac2.setKey(gcmsc::uplink::randomKey());  // station 2 cannot talk
    } else if (const gcmsc::uplink::KeyResult k = g_mac2.loadKeyFile(a.opt.key2); !k.ok()) {
      std::fprintf(stderr, "gcmsc-board: --key2 %s: %s\n", a.opt.key2,
                   gcmsc::uplink::toString(k.status));
      return 1;
    }
    if (g_uplink_socket.open(gcmsc::uplink::loopbackAddress(
            static_cast<std::uint16_t>(a.opt.uplink_port))) != gcmsc::uplink::UdpStatus::kOk) {
      std::fprintf(stderr, "gcmsc-board: uplink port %d: %s\n", a.opt.uplink_port,
                   std::strerror(errno));
      return 1;
    }
    timespec rt{};
    clock_gettime(CLOCK_REALTIME, &rt);
    const std::uint64_t first_packet = static_cast<std::uint64_t>(rt.tv_sec) * 1000000u +
                                       static_cast<std::uint64_t>(rt.tv_nsec / 1000);
    static const gcmsc::uplink::RemoteConfig rc{};
    warmUpUplink(a, rc);
    a.remote = new (g_remote_storage) gcmsc::uplink::RemoteSite(g_mac1, g_mac2, rc, first_packet);
    gcmsc::uplink::RemoteSite& remote = *a.remote;
    a.uplink_t0_ns = a.clock.nowNs();
    a.q = uplinkHomeQ();
    a.servo.reset(a.q);
    g_uplink_host.setExecutive(&exec);
    remote.tick(0.0, g_uplink_host, g_uplink_port);
    std::printf("uplink: remote site on 127.0.0.1:%d\n", a.opt.uplink_port);
  }
  std::fflush(stdout);
  const std::uint64_t t0 = a.clock.nowNs() + cfg.frame_ns;
  std::uint64_t frame = 0;
  while (!a.quit && (a.opt.frames == 0 || frame < static_cast<std::uint64_t>(a.opt.frames))) {
    const std::uint64_t start = t0 + frame * cfg.frame_ns;
    a.clock.waitUntilNs(start);
    a.frame = frame;
    exec.runFrame(frame, start);
    ++frame;
  }
  a.arm.setAmplifiersEnabled(false);
  if (a.can_mode) a.can.command(gcmsc::JointVec<6>::Zero(), false);  // Shutdown to every amplifier
  char buf[512];
  if (statusLine(a, buf, sizeof buf) > 0) std::fputs(buf, stdout);
  if (a.remote != nullptr) {
    const gcmsc::uplink::RemoteCounters& c = a.remote->counters();
    std::printf(
        "uplink: %u commands (station 1: %u, station 2: %u), %u primitives run, %u results, "
        "%u flushed, %u link-loss stops, %u refused by the executive, station 1: %u frames "
        "rejected\n",
        c.commands, c.commandsFrom(gcmsc::uplink::kStation1),
        c.commandsFrom(gcmsc::uplink::kStation2), c.started, c.results, c.flushed,
        c.link_loss_stops, g_uplink_host.refusedStarts(),
        a.remote->link(gcmsc::uplink::kStation1).counters().rx.rejected());
  }
  if (a.can_mode && a.tn_end_set) {
    std::printf("move: tn_end_mm=%.3f,%.3f,%.3f (encoders, start TN frame)\n", a.tn_end_mm.x(),
                a.tn_end_mm.y(), a.tn_end_mm.z());
  }
  for (std::size_t i = 0; i < n_tasks; ++i) {
    const TaskStats& st = exec.stats(i);
    std::printf("task %s runs %u max_ns %u mean_ns %llu late_max_ns %u overruns %u misses %u\n",
                tasks[i].name, st.runs, st.max_ns,
                static_cast<unsigned long long>(st.runs > 0 ? st.total_ns / st.runs : 0),
                st.max_release_lateness_ns, st.overruns, st.deadline_misses);
  }
  return 0;
}
