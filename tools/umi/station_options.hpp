// The options of one station's session, shared by `gcmsc-umi send` and `gcmsc-umi monitor`:
// the remote and this station's address, key, station number, link emulation, log, timeouts.
#pragma once

#include <cstdint>
#include <string>

#include "core/uplink/wire.hpp"
#include "host_sim/linkemu/link_emu.hpp"

namespace gcmsc::umi {

struct SendOptions {
  std::string remote = "127.0.0.1:4610";
  std::string bind = "127.0.0.1:0";
  std::string key_file;
  std::uint8_t station = uplink::kStation1;
  linkemu::LinkEmuConfig emu;  ///< applied to both directions (each its own seed)
  std::string log_file;
  double timeout = 900.0;  ///< give up after this long [s]
  /// After the link is lost, give up (exit 4) if the remote's reliable stream has not resumed
  /// within this long [s]. Negative: the default, the station's link timeout (max(20 s, 3 round
  /// trips)) + its retransmission timeout + one round trip (station_link.cpp says why);
  /// infinity: never (monitor's default).
  double reconnect_wait = -1.0;
  double progress_period = 1.0;  ///< one progress line per this many seconds [s]
  bool quiet = false;
  /// Station seconds per wall-clock second: with a remote paced likewise (gcmsc-sim --remote
  /// --speed K), delays, timeouts and the link's timers all run K times faster.
  double time_scale = 1.0;
  /// send only: at the end hand control authority over to this station (0: release it). If
  /// that station is not there (bad_handover_target) the authority is released instead.
  std::uint8_t handover = 0;
  /// send only: when the remote restarts mid-sequence (a new session epoch), take authority
  /// again and send the sequence again from the step cut short. Without it the session ends
  /// (exit 6) and nothing is re-sent: the operator decides.
  bool resend_after_restart = false;
};

/// Parses one option both `send` and `monitor` take (--remote --bind --key --log --station
/// --delay --jitter --loss --dup --reorder --seed --outage START:LENGTH --timeout
/// --reconnect-wait --time-scale --quiet) at argv[i],
/// advancing i past its value. Returns 1 if it was one (opt set), 0 if argv[i] is not one of
/// them, -1 if it was one with a bad or missing value (the message is printed; exit 2).
int parseStationOption(int argc, char** argv, int& i, SendOptions& opt);

}  // namespace gcmsc::umi
