// The firmware self-test's door stage: the door task's servo and Cartesian loops on inputs recorded
// from host_sim, against the host's outputs (q_cmd, result codes, servo torques). 0 pass, 6 fail.
// perturb: a 1 % different force gain; plant_tau: one expected servo torque moved by 1e-5 N m
// (10x the tolerance). Either comparison must then fail.
#pragma once

namespace gcmsc::board {
int runDoorSelfTest(bool perturb, bool plant_tau);
}
