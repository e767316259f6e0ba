// The operator station's sessions: `send` (a sequence, send.cpp) and `monitor` (the console,
// console.cpp), each one station's link to a remote site over UDP through the same transport and
// link emulation (station_link.hpp) and session log (session_log.hpp: JSON lines, one record per
// command and per telemetry message; `gcmsc-umi replay` prints either station's log back), with
// the command bookkeeping and live progress lines of each.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "tools/umi/sequence.hpp"
#include "tools/umi/station_options.hpp"

namespace gcmsc::umi {

class StationLink;

/// The command id send gives step i (0-based) of its sequence: kFirstStepCommandId + i (1 is its
/// authority request).
inline constexpr std::uint32_t kFirstStepCommandId = 2;

/// Runs a sequence on a remote site. Returns the process exit code: 0 every step ran and ended
/// with an accepted result; 1 a step ended otherwise (the rest were flushed); 2 bad options;
/// 3 the remote refused (authority, parameters); 4 timeout or link lost; 128 + the signal on
/// SIGINT/SIGTERM. Every way out ends the session log with an "end" record. On link loss it
/// keeps the reliable stream alive (retransmissions, a status request as a probe when the
/// remote is heard again) for opt.reconnect_wait: if the stream resumes, the remote's results
/// (link_loss, flushed) end it as usual (1); otherwise it ends with 4 at the end of that wait.
int sendSequence(const Sequence& seq, const SendOptions& opt);

/// sendSequence's session stepped by its caller, over a link the caller opened (a prediction in
/// lockstep with a simulated remote: StationLink::openLockstep, tools/umi/predict_uplink.cpp).
/// The same commands, order, waits, timers and exit codes as sendSequence; the end record's
/// reason is StationLink::endWhy().
class SendStepper {
 public:
  SendStepper(const Sequence& seq, const SendOptions& opt, StationLink& sl);
  ~SendStepper();
  SendStepper(const SendStepper&) = delete;
  SendStepper& operator=(const SendStepper&) = delete;
  /// The session record and the authority request; false if it could not be sent (exit 2).
  bool begin();
  /// One turn at station time t (what is due, then the datagrams due by t, not waiting): the
  /// exit code once the session has ended.
  std::optional<int> step(double t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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

}  // namespace gcmsc::umi
