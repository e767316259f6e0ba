// Part 4 of the firmware self-test: the door task's servo and Cartesian loops on inputs recorded
// from host_sim, against the host's outputs. 0 pass, 6 fail. perturb: a 1 % different force gain
// (the comparison must fail).
#pragma once

namespace gcmsc::board {
int runDoorSelfTest(bool perturb);
}
