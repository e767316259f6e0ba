// The firmware self-test's gripper stage: the gripper command (executive/gripper_command.hpp) on
// the gripper's thin driver (drivers/devices/gripper.hpp) through the firmware's CAN port (the
// mps2 loopback), the gripper emulator (drivers/emu/gripper.hpp) at the far end. Returns 0 on
// pass, 7 on failure. gripfault: the emulator's fault is not injected (a planted failure: the
// stage must fail).
#pragma once

namespace gcmsc::board {
int runGripperSelfTest(bool no_fault);
}
