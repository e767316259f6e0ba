// The firmware self-test's CAN stage: the executive's CAN tasks through the firmware's CAN port
// (the mps2 loopback, board/firmware/loopback_can.hpp). Returns 0 on pass, 5 on failure.
// mute_amplifier: amplifier 2's emulator sends nothing (a planted fault: the part must fail).
#pragma once

namespace gcmsc::board {
int runCanSelfTest(bool mute_amplifier);
}
