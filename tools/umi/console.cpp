// The operator console (see session.hpp, runConsole): one station's long-lived session with a
// remote site for dual local sites. It shows the remote's telemetry without holding control
// authority and takes operator commands on stdin: request / release [N] / send SEQ.toml / stop /
// abort / status / quit. One process is one session: the link's packet numbers and stream seqs
// are this process's (docs/uplink.md, "Known limit"), so a station that monitors, takes
// authority, commands and hands over does it all in one console.
#include <poll.h>
#include <unistd.h>

#include <csignal>
#include <deque>
#include <map>
#include <optional>
#include <sstream>

#include "tools/umi/session.hpp"
#include "tools/umi/station_link.hpp"

namespace gcmsc::umi {
namespace {

using namespace gcmsc::uplink;

std::string holderText(std::uint8_t h) {
  return h ? "station " + std::to_string(h) : std::string("none");
}

/// A command waiting for the link's window, in the operator's order.
struct Pending {
  bool primitive = false;
  MsgType type = MsgType::kQueue;
  PrimitiveCommand pc;  ///< primitive
  SimpleCommand sc;     ///< otherwise
};

class Console {
 public:
  Console(const SendOptions& opt, StationLink& sl)
      : opt_(opt),
        sl_(sl),
        st_(sl.station()),
        me_("station " + std::to_string(opt.station)),
        // Results go to both stations and carry only the command id: each station numbers its
        // commands in its own range (station N: N*100000 + 1, ...) so that ids never collide.
        next_id_(opt.station * 100000u + 1) {}

  int run() {
    sl_.sayStart("\"mode\":\"monitor\"",
                 "console: monitoring, no control authority (commands on stdin: request, release "
                 "[1|2], send SEQ.toml, stop, abort, status, quit)",
                 true);
    // Monitoring starts with a status request: the remote learns this station's address and
    // sends it status reports from then on (open to both stations, no authority needed).
    queueSimple(MsgType::kStatusRequest, 0, "status");
    while (true) {
      const double t = sl_.now();
      if (const std::optional<int> code = endEarly(t)) return *code;
      probeIfDue();
      readInput(t);
      sendPending(t);
      if (const std::optional<int> code = endOfQuit(t)) return *code;
      sl_.exchange(t, 0.002, [&](const Message& m) { dispatchMessage(t, m, *this); });
      sl_.poll(t);
      (void)sl_.takeRestart();  // says so; the operator decides what to send again
    }
  }

 private:
  void say(double t, const char* event, const std::string& fields, const std::string& text) {
    sl_.say(t, event, fields, text);
  }
  void note(double t, const std::string& text) { say(t, "console", "", text); }

  void queueSimple(MsgType t, std::uint8_t handover, const std::string& what) {
    Pending p;
    p.type = t;
    p.sc = SimpleCommand{next_id_++, handover};
    names_[p.sc.command_id] = what;
    pending_.push_back(p);
  }

  // After a refusal the sequence's unsent steps are dropped (they would be refused too or run
  // out of order); the operator's other commands stay queued.
  void dropPrimitives() {
    std::deque<Pending> rest;
    std::size_t dropped = 0;
    for (auto& p : pending_) {
      if (p.primitive)
        ++dropped;
      else
        rest.push_back(p);
    }
    pending_.swap(rest);
    if (dropped) note(sl_.now(), "console: " + std::to_string(dropped) + " unsent step(s) dropped");
  }

  std::string outstanding() const {
    return std::to_string(st_.link().unacked()) + " command(s) unacknowledged, " +
           std::to_string(pending_.size()) + " unsent";
  }

  // ---- the session's ends
  std::optional<int> endEarly(double t) {
    if (const int sig = StationLink::interrupted())
      return sl_.sayEnd(128 + sig, std::string("interrupted by ") +
                                       (sig == SIGINT ? "SIGINT" : "SIGTERM") + "; " +
                                       outstanding());
    if (t > opt_.timeout) return sl_.sayEnd(4, "timeout after " + num(opt_.timeout) + " s");
    // A console keeps monitoring through a link loss (its default reconnect wait is
    // unbounded): see runConsole in session.hpp for why; --reconnect-wait S bounds it.
    if (sl_.gaveUp(t)) return sl_.sayEnd(4, sl_.downText(t) + ": giving up; " + outstanding());
    return std::nullopt;
  }

  // After quit or the end of input: done once everything sent is acknowledged.
  std::optional<int> endOfQuit(double t) {
    if (!quitting_) return std::nullopt;
    const char* why = stdin_open_ ? "quit" : "end of input";
    if (pending_.empty() && st_.link().unacked() == 0) return sl_.sayEnd(0, why);
    // Nothing more can be delivered: the link is down (lost, or back without the remote's
    // stream resumed), or the remote never answered within the link timeout of the quit.
    if (sl_.linkDown() || t - quit_at_ > sl_.linkTimeout())
      return sl_.sayEnd(4, std::string(why) +
                               (sl_.linkLost()   ? " with the link lost; "
                                : sl_.linkDown() ? " with the link back but the remote's stream "
                                                   "not resumed; "
                                                 : " and no acknowledgement within the link "
                                                   "timeout; ") +
                               outstanding());
    return std::nullopt;
  }

  void quit(double t) {
    if (!quitting_) quit_at_ = t;
    quitting_ = true;
  }

  // ---- what goes out
  void probeIfDue() {
    if (!sl_.probeDue() || st_.link().windowFull()) return;
    // The remote is heard again: a status request (a live remote's reply resumes the
    // stream), ahead of the operator's commands still waiting.
    Pending p;
    p.type = MsgType::kStatusRequest;
    p.sc = SimpleCommand{next_id_++, 0};
    names_[p.sc.command_id] = "status (link probe)";
    pending_.push_front(p);
    sl_.probed();
  }

  // Commands, in order, as the window allows.
  void sendPending(double t) {
    while (!st_.link().windowFull() && !pending_.empty()) {
      const Pending& p = pending_.front();
      const std::uint32_t id = p.primitive ? p.pc.command_id : p.sc.command_id;
      const SendStatus s = p.primitive ? st_.sendPrimitive(p.type, p.pc, t, sl_.port(t))
                                       : st_.sendSimple(p.type, p.sc, t, sl_.port(t));
      if (s != SendStatus::kOk) break;
      std::string text =
          std::string("tx ") + toString(p.type) + " #" + std::to_string(id) + " " + names_[id];
      if (p.primitive) text += " (accept " + acceptNames(p.pc.accept_mask) + ")";
      say(t, "tx",
          txFields(p.type, id, p.primitive ? &p.pc : nullptr, p.primitive ? nullptr : &p.sc,
                   names_[id]),
          text);
      pending_.pop_front();
    }
  }

  // ---- operator input
  // Operator input (non-blocking): each whole line is a command.
  void readInput(double t) {
    if (!stdin_open_) return;
    pollfd pfd{0, POLLIN, 0};
    while (poll(&pfd, 1, 0) > 0 && (pfd.revents & (POLLIN | POLLHUP))) {
      char c[512];
      const ssize_t n = read(0, c, sizeof c);
      if (n <= 0) {
        stdin_open_ = false;
        quit(t);  // end of input: quit once everything sent is acknowledged
        break;
      }
      inbuf_.append(c, static_cast<std::size_t>(n));
      for (std::size_t p; (p = inbuf_.find('\n')) != std::string::npos;) {
        const std::string l = inbuf_.substr(0, p);
        inbuf_.erase(0, p + 1);
        command(l);
      }
    }
  }

  void command(const std::string& line) {
    std::istringstream in(line);
    std::string verb, arg;
    in >> verb;
    if (verb.empty() || verb[0] == '#') return;
    std::getline(in >> std::ws, arg);
    const double t = sl_.now();
    sl_.say(t, "operator", "\"line\":\"" + jsonEscape(line) + "\"", "> " + line, false);
    if (verb == "request") {
      queueSimple(MsgType::kAuthorityRequest, 0, "authority request");
    } else if (verb == "release") {
      commandRelease(t, arg);
    } else if (verb == "stop" || verb == "abort") {
      queueSimple(verb == "stop" ? MsgType::kStop : MsgType::kAbort, 0, verb);
    } else if (verb == "status") {
      queueSimple(MsgType::kStatusRequest, 0, "status");
    } else if (verb == "quit") {
      quit(t);
    } else if (verb == "send") {
      commandSend(t, arg);
    } else {
      note(t, "console: unknown command '" + verb +
                  "' (request, release [1|2], send SEQ.toml, stop, abort, status, quit)");
    }
  }

  void commandRelease(double t, const std::string& arg) {
    if (arg.empty()) {
      queueSimple(MsgType::kAuthorityRelease, 0, "authority release");
    } else if (arg == "1" || arg == "2") {
      queueSimple(MsgType::kAuthorityRelease, static_cast<std::uint8_t>(arg[0] - '0'),
                  "handover to station " + arg);
    } else {
      note(t,
           "console: release takes no argument or the station to hand over to (1 or 2), "
           "not '" +
               arg + "'; nothing sent");
    }
  }

  void commandSend(double t, const std::string& arg) {
    if (arg.empty()) {
      note(t, "console: send needs a sequence file; nothing sent");
      return;
    }
    const auto r = loadSequence(arg);
    if (!r.ok) {
      std::fprintf(stderr, "%s", r.errorText().c_str());
      note(t,
           "console: " + arg + ": " + std::to_string(r.errors.size()) + " error(s); nothing sent");
      return;
    }
    if (holder_known_ && holder_ != opt_.station)
      note(t, "console: note: " + me_ + " does not hold control authority (holder " +
                  holderText(holder_) + "); sending anyway, the remote decides");
    for (const Step& s : r.sequence.steps) {
      if (s.is_gripper) {
        // Not done: the console queues primitives only; gripper steps go by `gcmsc-umi send`.
        note(t, "console: " + arg + ": step '" + s.label +
                    "' is a gripper step; the console does not send gripper steps (use "
                    "`gcmsc-umi send`); nothing sent");
        return;
      }
    }
    for (std::size_t i = 0; i < r.sequence.steps.size(); ++i) {
      Pending p;
      p.primitive = true;
      p.type = i == 0 ? MsgType::kStart : MsgType::kQueue;
      p.pc.command_id = next_id_++;
      p.pc.accept_mask = r.sequence.steps[i].accept_mask;
      p.pc.params = r.sequence.steps[i].task.params;
      names_[p.pc.command_id] = r.sequence.name + "/" + r.sequence.steps[i].label;
      pending_.push_back(p);
    }
  }

 public:
  // ---- what comes in (dispatchMessage)
  void onStatus(double t, const StatusReport& sr) {
    holder_ = sr.authority;
    holder_known_ = true;
    // Every report goes to the log; one a progress period is printed (none with --quiet).
    const bool print = !opt_.quiet && t - last_progress_ >= opt_.progress_period;
    if (print) last_progress_ = t;
    const auto& s = sr.status;
    char l[320];
    std::snprintf(l, sizeof l,
                  "status %s #%u authority=%s seg=%s t=%.2f s |trDel p|=%.1f mm |F|=%.1f N "
                  "nearest=%s %.2f queue=%u",
                  toString(sr.state), unsigned(sr.command_id), holderText(sr.authority).c_str(),
                  toString(s.segment), s.time, s.trDel.translation().norm() * 1e3,
                  s.contact_force.head<3>().norm(), toString(s.nearest_monitor), s.nearest_ratio,
                  unsigned(sr.queue_depth));
    sl_.say(t, "status", statusReportJson(sr), l, print);
  }

  void onReply(double t, const CommandReply& cr) {
    const auto it = names_.find(cr.command_id);
    const std::string what = it != names_.end() ? it->second : "?";
    std::string txt =
        "reply #" + std::to_string(cr.command_id) + " " + what + ": " + toString(cr.code);
    switch (cr.code) {
      case ReplyCode::kNoAuthority:
        txt += " -- REFUSED: " + me_ + " does not hold control authority (holder " +
               holderText(holder_) + "); nothing was queued or changed. Use 'request'.";
        // The rest of that sequence would be refused alike: not sent.
        dropPrimitives();
        break;
      case ReplyCode::kAuthorityHeld:
        txt += " -- refused: " + holderText(holder_) +
               " holds control authority and has been told of the request";
        break;
      case ReplyCode::kNotHolder:
        txt += " -- refused: " + me_ + " does not hold control authority";
        break;
      case ReplyCode::kBadHandoverTarget:
        txt += " -- refused: the target station is unknown, silent or this one";
        break;
      case ReplyCode::kInvalidParameters:
        txt +=
            std::string(" (") + toString(cr.error.field) + ": " + toString(cr.error.reason) + ")";
        dropPrimitives();
        break;
      case ReplyCode::kBusy:
      case ReplyCode::kHolding:
      case ReplyCode::kQueueFull:
      case ReplyCode::kBadPayload:
        dropPrimitives();
        break;
      default:
        break;
    }
    say(t, "reply", replyJson(cr), txt);
  }

  void onResult(double t, const ResultReport& rr) {
    const auto it = names_.find(rr.command_id);
    // Results go to both stations: the other station's commands are not named here.
    const std::string what =
        it != names_.end() ? it->second : std::string("(the other station's command)");
    std::string txt = "result #" + std::to_string(rr.command_id) + " " + what + ": ";
    if (rr.kind == ResultKind::kExecuted) {
      char l[128];
      std::snprintf(l, sizeof l, "%s after %.2f s (%u cycles)", toString(rr.result), rr.status.time,
                    unsigned(rr.status.cycle));
      txt += l;
    } else {
      txt += toString(rr.kind);
    }
    say(t, "result", resultJson(rr), txt);
  }

  void onGripperResult(double t, const GripperReport& g) {
    char l[160];
    std::snprintf(l, sizeof l, "gripper result #%u: %s after %.2f s, width %.1f mm, force %.1f N",
                  unsigned(g.command_id), toString(g.result), g.elapsed_s, 1e3 * g.width_m,
                  g.force_n);
    say(t, "gripper_result", gripperResultJson(g), l);
  }

  void onAuthority(double t, const AuthorityNotice& an) {
    holder_ = an.holder;
    holder_known_ = true;
    say(t, "authority", authorityJson(an),
        std::string("authority: ") + toString(an.event) + " by station " + std::to_string(an.by) +
            ", holder now " + holderText(an.holder) +
            (an.event == AuthorityEvent::kRequested && an.holder == opt_.station
                 ? " (the other station asks for it: 'release " + std::to_string(an.by) +
                       "' hands it over)"
                 : ""));
  }

 private:
  const SendOptions& opt_;
  StationLink& sl_;
  Station& st_;
  const std::string me_;
  std::uint32_t next_id_;
  std::map<std::uint32_t, std::string> names_;  // command id -> what it was
  std::deque<Pending> pending_;
  std::uint8_t holder_ = 0;  // as last reported by the remote
  bool holder_known_ = false;
  bool quitting_ = false, stdin_open_ = true;
  double last_progress_ = -1e9;
  double quit_at_ = 0;  // when quit or end of input came [station s]
  std::string inbuf_;
};

}  // namespace

int runConsole(const SendOptions& opt) {
  StationLink sl;
  if (!sl.open(opt)) return 2;
  return Console(opt, sl).run();
}

}  // namespace gcmsc::umi
