// `gcmsc-umi send`: a sequence on a remote site (session.hpp, sendSequence). The station takes
// control authority, queues the steps as the link's window allows, follows the remote's
// replies, results and status reports, and releases (or hands over) the authority at the end.
#include <csignal>
#include <cstdio>
#include <optional>
#include <sstream>

#include "tools/umi/session.hpp"
#include "tools/umi/station_link.hpp"

namespace gcmsc::umi {
namespace {

using namespace gcmsc::uplink;

// Command ids: 1 = authority request, 2.. = steps, then the release (and, if a handover is
// refused, a plain release after it), then the status requests sent as link probes when the
// remote is heard again after a loss.
constexpr std::uint32_t kAuthId = 1;
constexpr std::uint32_t kFirstStepId = kFirstStepCommandId;

class SendSession {
 public:
  SendSession(const Sequence& seq, const SendOptions& opt, StationLink& sl)
      : seq_(seq),
        opt_(opt),
        sl_(sl),
        st_(sl.station()),
        release_id_(kFirstStepId + static_cast<std::uint32_t>(seq.steps.size())),
        plain_release_id_(release_id_ + 1),
        next_probe_id_(plain_release_id_ + 1) {}

  int run() {
    if (!begin()) return 2;
    for (;;)
      if (const std::optional<int> code = step(sl_.now(), 0.002)) return *code;
  }

  /// The session record and the authority request; false if it could not be sent.
  bool begin() {
    sayStart();
    SimpleCommand req{kAuthId, 0};
    return sendCommand(MsgType::kAuthorityRequest, kAuthId, nullptr, &req);
  }

  /// One turn at station time t: the ways to end, the commands due, then up to wait_s for the
  /// remote's datagrams and the link's own work. The exit code once the session has ended.
  std::optional<int> step(double t, double wait_s) {
    if (const std::optional<int> code = endEarly(t)) return code;
    if (sl_.takeRestart())
      if (const std::optional<int> code = onRestart(t)) return code;
    probeIfDue();
    sendSteps();
    sendReleases();
    if (((released_ || refused_) && st_.link().unacked() == 0) || refused_)
      return sl_.sayEnd(exit_code_, exit_code_ == 0     ? "every step accepted"
                                    : fail_why_.empty() ? "done"
                                                        : fail_why_);
    sl_.exchange(t, wait_s, [&](const Message& m) { dispatchMessage(t, m, *this); });
    sl_.poll(t);
    return std::nullopt;
  }

 private:
  void say(double t, const char* event, const std::string& fields, const std::string& text) {
    sl_.say(t, event, fields, text, !opt_.quiet);
  }

  void sayStart() {
    std::ostringstream e;
    e << "\"mode\":\"send\",\"sequence\":\"" << jsonEscape(seq_.name) << "\",\"file\":\""
      << jsonEscape(seq_.file) << "\",\"steps\":" << seq_.steps.size();
    sl_.sayStart(
        e.str(),
        "session: sequence '" + seq_.name + "' (" + std::to_string(seq_.steps.size()) + " steps)",
        !opt_.quiet);
  }

  std::string stepName(std::uint32_t id) const {
    if (id >= kFirstStepId && id < release_id_) return seq_.steps[id - kFirstStepId].label;
    if (id == kAuthId) return "authority";
    if (id == release_id_)
      return opt_.handover ? "handover to station " + std::to_string(opt_.handover) : "release";
    if (id == plain_release_id_) return "release";
    if (id > plain_release_id_ && id < next_probe_id_) return "status request (link probe)";
    return "?";
  }

  bool sendCommand(MsgType t, std::uint32_t id, const PrimitiveCommand* pc,
                   const SimpleCommand* sc) {
    const double tx = sl_.now();
    const SendStatus s =
        pc ? st_.sendPrimitive(t, *pc, tx, sl_.port(tx)) : st_.sendSimple(t, *sc, tx, sl_.port(tx));
    if (s != SendStatus::kOk) return false;
    std::string text =
        std::string("tx ") + toString(t) + " #" + std::to_string(id) + " " + stepName(id);
    if (pc) text += " (accept " + acceptNames(pc->accept_mask) + ")";
    say(tx, "tx", txFields(t, id, pc, sc, stepName(id)), text);
    return true;
  }

  // The ways a session ends before its last reply: a signal, the timeout, a link that stayed
  // down, or a remote that says it is idle while step results are still due.
  std::optional<int> endEarly(double t) {
    if (const int sig = StationLink::interrupted())
      return sl_.sayEnd(128 + sig, std::string("interrupted by ") +
                                       (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                       " (the remote keeps its state)");
    if (t > opt_.timeout)
      return sl_.sayEnd(
          4, "timeout after " + num(opt_.timeout) + " s: giving up (the remote keeps its state)");
    if (sl_.gaveUp(t)) {
      const std::size_t due = results_ < seq_.steps.size() ? seq_.steps.size() - results_ : 0;
      return sl_.sayEnd(4, sl_.downText(t) + ": giving up with " +
                               std::to_string(st_.link().unacked()) +
                               " command(s) unacknowledged and " + std::to_string(due) +
                               " step result(s) not received; the remote ends a running "
                               "primitive with link_loss and holds (docs/uplink.md, Link loss)");
    }
    // Results due from a remote that says it is idle, for as long as a link loss may last.
    if (!granted_ || results_ >= seq_.steps.size() || next_step_ == 0 || st_.link().unacked() > 0)
      idle_since_ = -1;
    if (idle_since_ >= 0 && t - idle_since_ > sl_.reconnectWait())
      return sl_.sayEnd(4, "the remote reports it runs and queues nothing since " +
                               num(idle_since_) + " s, but " +
                               std::to_string(seq_.steps.size() - results_) +
                               " step result(s) never arrived: giving up (a restarted remote? "
                               "its stream does not resynchronise: docs/uplink.md, Known limit)");
    return std::nullopt;
  }

  // The remote restarted mid-sequence (docs/uplink.md, "Sessions"): the step whose result is
  // due next was running or queued and is cut short; those after it never ran. Nothing is
  // re-sent unless --resend-after-restart: then authority is asked for again and the sequence
  // goes on from the step cut short (a start, as on an idle remote).
  std::optional<int> onRestart(double t) {
    const std::size_t cut = results_;
    std::string what = "nothing was running";
    if (granted_ && cut < next_step_)
      what = "step #" + std::to_string(kFirstStepId + cut) + " " + seq_.steps[cut].label +
             " was cut short (sent, no result)";
    else if (cut < seq_.steps.size())
      what = "no step was running; " + std::to_string(seq_.steps.size() - cut) +
             " step(s) not run yet";
    if (failed_step_ || cut >= seq_.steps.size() || !opt_.resend_after_restart) {
      say(t, "restart", "\"resend\":false",
          "remote restarted: " + what + "; not re-sent (--resend-after-restart re-sends it)");
      return sl_.sayEnd(
          6, "the remote restarted: " + what + "; nothing re-sent (--resend-after-restart)");
    }
    say(t, "restart", "\"resend\":true",
        "remote restarted: " + what +
            "; --resend-after-restart: asking for authority again and "
            "re-sending from step #" +
            std::to_string(kFirstStepId + cut));
    granted_ = false;
    next_step_ = cut;
    first_of_grant_ = true;
    idle_since_ = -1;
    SimpleCommand req{kAuthId, 0};
    if (!sendCommand(MsgType::kAuthorityRequest, kAuthId, nullptr, &req))
      return sl_.sayEnd(2, "the remote restarted and the authority request could not be sent");
    return std::nullopt;
  }

  void probeIfDue() {
    if (!sl_.probeDue()) return;
    // The remote is heard again: a status request that a live remote answers (its reply
    // resumes the stream) even when it has nothing else to send.
    SimpleCommand probe{next_probe_id_, 0};
    ++next_probe_id_;
    if (sendCommand(MsgType::kStatusRequest, probe.command_id, nullptr, &probe))
      sl_.probed();
    else
      --next_probe_id_;  // window full: the unacknowledged commands probe already
  }

  // Queue the steps as the window allows (after the authority was granted). A gripper step
  // waits until every step before it has its result (the remote takes a gripper command only
  // when idle); the primitives after it are queued behind it (they start once it succeeded).
  void sendSteps() {
    while (granted_ && !failed_step_ && next_step_ < seq_.steps.size() &&
           !st_.link().windowFull()) {
      const Step& step = seq_.steps[next_step_];
      if (step.is_gripper) {
        if (results_ < next_step_) break;
        GripperOrder g = step.grip;
        g.command_id = kFirstStepId + static_cast<std::uint32_t>(next_step_);
        const double tx = sl_.now();
        if (st_.sendGripper(g, tx, sl_.port(tx)) != SendStatus::kOk) break;
        say(tx, "tx", gripperTxFields(g, step.label),
            "tx gripper #" + std::to_string(g.command_id) + " " + step.label + " (" +
                toString(g.op) + ", accept " + stepAcceptNames(step) + ")");
        first_of_grant_ = false;
        ++next_step_;
        continue;
      }
      PrimitiveCommand pc;
      pc.command_id = kFirstStepId + static_cast<std::uint32_t>(next_step_);
      pc.accept_mask = seq_.steps[next_step_].accept_mask;
      pc.params = seq_.steps[next_step_].task.params;
      // The first step after the grant is a start; after a gripper step the remote runs it, so a
      // queue.
      if (!sendCommand(first_of_grant_ ? MsgType::kStart : MsgType::kQueue, pc.command_id, &pc,
                       nullptr))
        break;
      first_of_grant_ = false;
      ++next_step_;
    }
  }

  void sendReleases() {
    if (granted_ && !release_sent_ && results_ >= seq_.steps.size()) {
      SimpleCommand rel{release_id_, opt_.handover};
      release_sent_ = sendCommand(MsgType::kAuthorityRelease, release_id_, nullptr, &rel);
    }
    if (plain_release_due_) {
      SimpleCommand rel{plain_release_id_, 0};
      plain_release_due_ =
          !sendCommand(MsgType::kAuthorityRelease, plain_release_id_, nullptr, &rel);
    }
  }

  void stepFailed() {
    failed_step_ = true;
    if (exit_code_ == 0) exit_code_ = 1;
  }

 public:
  // The remote's messages (dispatchMessage).
  void onStatus(double t, const StatusReport& sr) {
    if (sr.state == RemoteState::kRunning || sr.queue_depth > 0)
      idle_since_ = -1;
    else if (idle_since_ < 0)
      idle_since_ = t;
    // Every report goes to the log; one a progress period is printed.
    const bool print = t - last_progress_ >= opt_.progress_period;
    if (print) last_progress_ = t;
    std::ostringstream txt;
    const auto& s = sr.status;
    const double f = s.contact_force.head<3>().norm();
    txt << "status " << toString(sr.state);
    if (sr.command_id) txt << " #" << sr.command_id << " " << stepName(sr.command_id);
    char line[256];
    std::snprintf(line, sizeof line,
                  " seg=%s t=%.2f s |trDel p|=%.1f mm |F|=%.1f N nearest=%s %.2f queue=%u",
                  toString(s.segment), s.time, s.trDel.translation().norm() * 1e3, f,
                  toString(s.nearest_monitor), s.nearest_ratio, unsigned(sr.queue_depth));
    txt << line;
    sl_.say(t, "status", statusReportJson(sr), txt.str(), print && !opt_.quiet);
  }

  void onReply(double t, const CommandReply& cr) {
    std::string txt = std::string("reply #") + std::to_string(cr.command_id) + " " +
                      stepName(cr.command_id) + ": " + toString(cr.code);
    if (cr.code == ReplyCode::kInvalidParameters)
      txt += std::string(" (") + toString(cr.error.field) + ": " + toString(cr.error.reason) + ")";
    say(t, "reply", replyJson(cr), txt);
    if (cr.command_id == kAuthId) {
      granted_ = cr.code == ReplyCode::kAuthorityGranted;
      refused_ = !granted_;
      if (refused_) exit_code_ = 3;
    } else if (cr.command_id == release_id_ && cr.code == ReplyCode::kBadHandoverTarget) {
      // The other station is not there: release instead of keeping the authority.
      plain_release_due_ = true;
    } else if (cr.command_id == release_id_ || cr.command_id == plain_release_id_) {
      released_ = true;
    } else if (cr.code != ReplyCode::kAccepted) {
      // A refusal is the outcome (3) unless a step already failed (e.g. ended with link_loss)
      // and this is the remote refusing what came after it (holding).
      if (!failed_step_) {
        exit_code_ = 3;
        fail_why_ = stepName(cr.command_id) + " refused: " + toString(cr.code);
      }
      failed_step_ = true;
      // Nothing further will run: the remaining steps are not sent.
      results_ = seq_.steps.size();
    }
  }

  void onResult(double t, const ResultReport& rr) {
    std::string txt =
        "result #" + std::to_string(rr.command_id) + " " + stepName(rr.command_id) + ": ";
    if (rr.kind == ResultKind::kExecuted) {
      char l[128];
      std::snprintf(l, sizeof l, "%s after %.2f s (%u cycles)", toString(rr.result), rr.status.time,
                    unsigned(rr.status.cycle));
      txt += l;
      const std::uint32_t idx = rr.command_id - kFirstStepId;
      if (idx < seq_.steps.size() && !(seq_.steps[idx].accept_mask & resultBit(rr.result))) {
        txt += " -- not accepted: the remote flushed the rest and holds";
        if (fail_why_.empty())
          fail_why_ = "step " + stepName(rr.command_id) + " ended with " + toString(rr.result) +
                      ", not accepted: the remote flushed the rest and holds";
        stepFailed();
      }
    } else {
      txt += toString(rr.kind);
      if (rr.kind == ResultKind::kStartRefused)
        txt +=
            std::string(" (") + toString(rr.error.field) + ": " + toString(rr.error.reason) + ")";
      if (fail_why_.empty())
        fail_why_ = "step " + stepName(rr.command_id) + " " + toString(rr.kind);
      stepFailed();
    }
    say(t, "result", resultJson(rr), txt);
    idle_since_ = -1;
    if (rr.command_id >= kFirstStepId && rr.command_id < release_id_) ++results_;
    if (failed_step_ && next_step_ < seq_.steps.size()) {
      // Steps never sent count as not run.
      results_ += seq_.steps.size() - next_step_;
      next_step_ = seq_.steps.size();
    }
  }

  void onGripperResult(double t, const GripperReport& g) {
    char l[160];
    std::snprintf(l, sizeof l, "%s after %.2f s, width %.1f mm, force %.1f N", toString(g.result),
                  g.elapsed_s, 1e3 * g.width_m, g.force_n);
    std::string txt =
        "gripper result #" + std::to_string(g.command_id) + " " + stepName(g.command_id) + ": " + l;
    const std::uint32_t idx = g.command_id - kFirstStepId;
    const bool mine = g.command_id >= kFirstStepId && g.command_id < release_id_;
    if (mine && !(seq_.steps[idx].grip.accept_mask & gripperResultBit(g.result))) {
      txt += " -- not accepted: the remote flushed the rest and holds";
      if (fail_why_.empty())
        fail_why_ = "step " + stepName(g.command_id) + " ended with " + toString(g.result) +
                    ", not accepted: the remote flushed the rest and holds";
      stepFailed();
    }
    say(t, "gripper_result", gripperResultJson(g), txt);
    idle_since_ = -1;
    if (mine) ++results_;
    if (failed_step_ && next_step_ < seq_.steps.size()) {
      results_ += seq_.steps.size() - next_step_;
      next_step_ = seq_.steps.size();
    }
  }

  void onAuthority(double t, const AuthorityNotice& an) {
    say(t, "authority", authorityJson(an),
        std::string("authority: ") + toString(an.event) + " by station " + std::to_string(an.by) +
            ", holder now " +
            (an.holder ? "station " + std::to_string(an.holder) : std::string("none")));
  }

 private:
  const Sequence& seq_;
  const SendOptions& opt_;
  StationLink& sl_;
  Station& st_;
  const std::uint32_t release_id_;
  const std::uint32_t plain_release_id_;
  std::uint32_t next_probe_id_;
  std::string fail_why_;  // the first step that ended without an accepted result, and how
  // Since when the remote's status reports say it runs and queues nothing while results are
  // due and every command of ours is acknowledged (-1: not so). A live remote sends a step's
  // result when the step ends and retransmits it until acknowledged; a restarted one (its
  // stream does not resynchronise, docs/uplink.md Known limit) never will.
  double idle_since_ = -1;
  std::size_t next_step_ = 0;
  bool first_of_grant_ = true;  ///< the next step sent is a start (the first, or after a restart)
  bool granted_ = false, refused_ = false, released_ = false, release_sent_ = false;
  bool plain_release_due_ = false;
  std::size_t results_ = 0;
  int exit_code_ = 0;
  bool failed_step_ = false;
  double last_progress_ = -1e9;
};

}  // namespace

int sendSequence(const Sequence& seq, const SendOptions& opt) {
  StationLink sl;
  if (!sl.open(opt)) return 2;
  return SendSession(seq, opt, sl).run();
}

struct SendStepper::Impl {
  SendSession s;
};

SendStepper::SendStepper(const Sequence& seq, const SendOptions& opt, StationLink& sl)
    : impl_(std::make_unique<Impl>(Impl{SendSession(seq, opt, sl)})) {}
SendStepper::~SendStepper() = default;

bool SendStepper::begin() {
  return impl_->s.begin();
}

std::optional<int> SendStepper::step(double t) {
  return impl_->s.step(t, 0.0);
}

}  // namespace gcmsc::umi
