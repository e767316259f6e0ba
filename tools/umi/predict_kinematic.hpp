// `gcmsc-umi simulate --plant kinematic`: the sequence on the ideal kinematic plant
// (host_sim/uplink/kinematic_plant.hpp), the prediction for gcmsc-uplink-remote.
#pragma once

#include "tools/umi/sequence.hpp"

namespace gcmsc::umi {

/// Runs the sequence in order on the kinematic plant (host_sim/uplink/kinematic_plant.hpp),
/// chaining the arm's pose from step to step as the remote does, and prints one line per step
/// ("predict N label: result after T s (C cycles)"). Exit code: 0 all accepted, 1 otherwise.
int simulateKinematic(const Sequence& seq);

}  // namespace gcmsc::umi
