// gcmsc-board --uplink PORT --key1 FILE [--key2 FILE]: the remote site of the uplink
// (docs/uplink.md) over the Linux uplink port (drivers/uplink: UDP socket, libsodium MAC): core's
// RemoteSite, the same code as in gcmsc-sim --remote, serves the stations' authenticated commands
// in the command task. Without --can the primitives they start run on the perfect plant with a
// zero, valid wrench and a still hand controller from the kinematic plant's home posture
// (puma560::homeQ(), as host_sim/uplink/kinematic_plant.hpp), each stepped once per its
// Cartesian period; the task timing is frame_plan::kUplink. With --can they run on the arm over
// CAN (can_tasks.cpp: encoders, F/T sensor, amplifiers), a start waiting until the devices have
// settled after boot; the task timing is frame_plan::kCanUplink.
#pragma once

#include <cstdint>

#include "board/linux/app.hpp"
#include "board/linux/primitive_host.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"
#include "core/uplink/remote_site.hpp"

namespace gcmsc::board {

/// The uplink's parts on the card (one static instance in main.cpp).
struct UplinkSite {
  UplinkSite(Gcmsc& prim, const JointVec<6>& q) : host(prim, q) {}
  uplink::SodiumMac mac1, mac2;
  uplink::UdpSocket socket;
  uplink::UdpRemotePort port{socket};
  BoardPrimitiveHost host;
  // The remote site's static storage (about 200 kB): constructed once for the warm-up,
  // destroyed, then constructed again for service (placement new: no heap).
  alignas(uplink::RemoteSite) unsigned char storage[sizeof(uplink::RemoteSite)];
  uplink::RemoteSite* remote = nullptr;
  std::uint64_t t0_ns = 0;  // CLOCK_MONOTONIC at the start of service [ns]
};

/// Loads the keys, opens the port, runs the command path once on a throwaway instance and
/// constructs the remote site for service; sets a.uplink and the joints to the home posture.
/// False (after a message on stderr) if a step fails.
bool openUplink(App& a, UplinkSite& u);

/// The remote site's counters, one line.
void printUplinkSummary(const UplinkSite& u);

}  // namespace gcmsc::board
