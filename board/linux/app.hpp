// gcmsc-board's application state and the parts its files share. main.cpp holds the one static
// instance and wires it; each mode's task set lives in its own file:
//  - plain_tasks.cpp: without --can, a perfect plant (measured = commanded) with the firmware's
//    all-sources scenario (executive/scenario.hpp), for qemu-user (no AF_CAN there);
//  - can_tasks.cpp: --can IF0,IF1,IF2, the arm over CAN (can_arm.hpp) running the card's guarded
//    move (move_task.hpp);
//  - uplink_tasks.cpp: --uplink, the uplink's remote site in the command task, its primitives on
//    the perfect plant, or with --can on the arm over CAN (can_tasks.cpp's servo and Cartesian
//    tasks).
// The command task (commands.cpp) and the status line (status.cpp) are the same in every mode.
// Every task's timing comes from executive/frame_plan.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/linux/can_arm.hpp"
#include "board/linux/clock.hpp"
#include "board/linux/command_port.hpp"
#include "board/linux/move_task.hpp"
#include "board/linux/options.hpp"
#include "core/arm/arm_model.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/servo/joint_servo.hpp"
#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/safety_latch.hpp"
#include "executive/scenario.hpp"

namespace gcmsc::board {

struct UplinkSite;  // uplink_tasks.hpp

// CAN mode: frames after which --autostart starts the move (heartbeats seen, samples fresh).
constexpr std::uint64_t kCanSettleFrames = 60;
// CAN mode: sample age at the servo task (sampled at SYNC, read after the sensor window) [s].
constexpr double kCanSampleAge = 0.00045;
constexpr std::int64_t kProtocolCycleNs = std::int64_t{can::protocol::kCyclePeriodUs} * 1000;

struct App {
  Options opt;
  MonotonicClock clock;
  SafetyLatch arm;  // hold: the servo task latches the measured angles as its setpoint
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
  UplinkSite* uplink = nullptr;  // --uplink: the remote site
};

// ---- commands.cpp: the command task, the motion start and the start checks.
void commandTask(void* app);
void startMotion(App* a);
bool ampsDisabledBeforeStart(void* app);
/// True in the frames the primitive's Cartesian cycle runs: one per its period (in frames; in
/// CAN mode in protocol cycles of 1 ms, whatever --frame-us).
bool cartesianDue(const App& a);
bool primitiveArmed(void* app);

// ---- status.cpp: the status line, sent by the telemetry task and printed at the end.
void telemetryTask(void* app);
int statusLine(const App& a, char* buf, std::size_t n);
/// The final status line, the CAN move's displacement and every task's statistics.
void printSummary(const App& a, const TaskSpec* tasks, std::size_t n_tasks);

// ---- The modes' task sets: each fills t with its tasks, sets the status line's servo and
// Cartesian task indices and returns the number of tasks.
std::size_t plainTasks(App& a, TaskSpec (&t)[kMaxTasks]);
std::size_t uplinkTasks(App& a, TaskSpec (&t)[kMaxTasks]);
/// The arm over CAN with the plan's rows and this command body (commandTask for --can,
/// the uplink's for --can with --uplink: canUplinkTasks).
std::size_t canTasks(App& a, const frame_plan::CanArmPlan& plan, void (*command)(void*),
                     TaskSpec (&t)[kMaxTasks]);
std::size_t canUplinkTasks(App& a, TaskSpec (&t)[kMaxTasks]);

/// The perfect plant's table of the plain and uplink modes: the plan's rows with the servo, the
/// mode's Cartesian and command bodies, telemetry and housekeeping.
std::size_t perfectPlantTasks(App& a, const frame_plan::ArmPlan& plan, void (*cartesian)(void*),
                              void (*command)(void*), TaskSpec (&t)[kMaxTasks]);

// ---- plain_tasks.cpp, can_tasks.cpp
void servoTask(void* app);  // the perfect plant's servo (plain and uplink modes)
void housekeepingTask(void* app);
bool canHealthy(void* app);
/// CAN mode: kCanSettleFrames have run since boot (heartbeats seen, samples fresh).
bool canSettled(void* app);
/// Runs the mode's servo and one primitive cycle once before the first frame (then resets
/// them), so that first-touch page faults and (under qemu) code translation do not land in
/// frame 0.
void warmUpPlain(App& a);
void warmUpCan(App& a);

}  // namespace gcmsc::board
