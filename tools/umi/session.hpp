// The operator station's sessions: `send` (a sequence) and `monitor` (the console), each one
// station's link to a remote site over UDP through the same transport, link emulation and
// session log (tools/umi/station_link.hpp: JSON lines, one record per command and per telemetry
// message; `gcmsc-umi replay` prints either station's log back), with the command bookkeeping
// and live progress lines of each.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/uplink/messages.hpp"
#include "core/uplink/station.hpp"
#include "host_sim/linkemu/link_emu.hpp"
#include "tools/umi/sequence.hpp"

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
};

/// Parses one option both `send` and `monitor` take (--remote --bind --key --log --station
/// --delay --jitter --loss --dup --reorder --seed --outage START:LENGTH --timeout
/// --reconnect-wait --time-scale --quiet) at argv[i],
/// advancing i past its value. Returns 1 if it was one (opt set), 0 if argv[i] is not one of
/// them, -1 if it was one with a bad or missing value (the message is printed; exit 2).
int parseStationOption(int argc, char** argv, int& i, SendOptions& opt);

/// Runs a sequence on a remote site. Returns the process exit code: 0 every step ran and ended
/// with an accepted result; 1 a step ended otherwise (the rest were flushed); 2 bad options;
/// 3 the remote refused (authority, parameters); 4 timeout or link lost; 128 + the signal on
/// SIGINT/SIGTERM. Every way out ends the session log with an "end" record. On link loss it
/// keeps the reliable stream alive (retransmissions, a status request as a probe when the
/// remote is heard again) for opt.reconnect_wait: if the stream resumes, the remote's results
/// (link_loss, flushed) end it as usual (1); otherwise it ends with 4 at the end of that wait.
int sendSequence(const Sequence& seq, const SendOptions& opt);

/// The operator console for dual local sites (tools/umi/console.cpp): one station's session
/// that shows the remote's telemetry, results and authority changes without holding control
/// authority, and sends what the operator types on stdin (request, release [1|2] = release or
/// hand over, send SEQ.toml, stop, abort, status, quit). A refusal is printed with its reply code
/// (no_authority for a command from a station without authority). Uses remote, bind, key_file,
/// station, emu (link emulation, as send), log_file (the same JSON session log as send: every
/// command sent, every reply, result, authority notice and status report received, ended by an
/// "end" record also on link loss, end of input and Ctrl-C), timeout, progress_period, quiet (no
/// status lines printed; they are still logged), time_scale. Returns 0 after quit or end of input
/// once everything sent is acknowledged; 4 timeout, or quit/end of input while the link is lost
/// with commands unacknowledged (after waiting link_timeout for it); 128 + the signal on
/// SIGINT/SIGTERM; 2 bad options.
///
/// Link loss: reported at once (with what the remote does about it), and the console keeps
/// monitoring and retransmitting, printing "link back" and "link resumed" when the remote's
/// stream returns (a status request probes it). It does not end by itself by default
/// (reconnect_wait infinity) because it is an operator's session for a whole shift, attended,
/// that cannot be restarted against the running remote (docs/uplink.md, Known limit): ending it
/// on a loss would lose this station's link to the remote for good, while the operator can
/// quit at any time (quit with the link down ends at once, 4). An explicit --reconnect-wait S
/// ends it with 4 after S without the stream resumed (for an unattended console).
int runConsole(const SendOptions& opt);

/// Runs the sequence in order on the kinematic plant (host_sim/uplink/kinematic_plant.hpp),
/// chaining the arm's pose from step to step as the remote does, and prints one line per step
/// ("predict N label: result after T s (C cycles)"). Exit code: 0 all accepted, 1 otherwise.
int simulateKinematic(const Sequence& seq);

/// The primitives a session log sent (its "tx" start/queue records, in order: parameter sets
/// and accept masks decoded from the logged payloads and validated again) as a sequence that
/// sendSequence() can send again: only those the remote accepted (a logged reply "accepted";
/// each one left out is described in skipped, file:line), or with all every one. False and
/// err (file:line) if none is left or one is bad (then nothing is sent).
bool loadLoggedSequence(const std::string& path, bool all, Sequence& seq,
                        std::vector<std::string>& skipped, std::string& err);

/// Prints a session log back (every record's text, with its time). Exit code as above.
int replayLog(const std::string& path, bool verify);

std::string hex(const std::uint8_t* d, std::size_t n);
/// A "tx" record's fields: type, command_id, and the encoded payload (payload_hex, step,
/// accept) of a primitive or the name (what, handover_to) of a simple command.
std::string txFields(uplink::MsgType t, std::uint32_t id, const uplink::PrimitiveCommand* pc,
                     const uplink::SimpleCommand* sc, const std::string& name);

}  // namespace gcmsc::umi
