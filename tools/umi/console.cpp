// The operator console (see session.hpp, runConsole): one station's long-lived session with a
// remote site for dual local sites (issue 7 item 3). It shows the remote's telemetry without
// holding control authority and takes operator commands on stdin: request / release [N] /
// send SEQ.toml / stop / abort / status / quit. One process is one session: the link's packet
// numbers and stream seqs are this process's (docs/uplink.md, "Known limit"), so a station that
// monitors, takes authority, commands and hands over does it all in one console.
#include <poll.h>
#include <unistd.h>

#include <csignal>
#include <deque>
#include <map>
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

}  // namespace

int runConsole(const SendOptions& opt) {
  StationLink sl;
  if (!sl.open(opt)) return 2;
  Station& st = sl.station();
  auto now = [&] { return sl.now(); };
  auto say = [&](double t, const char* event, const std::string& fields, const std::string& text) {
    sl.say(t, event, fields, text);
  };
  const std::string me = "station " + std::to_string(opt.station);
  sl.sayStart("\"mode\":\"monitor\"",
              "console: monitoring, no control authority (commands on stdin: request, release "
              "[1|2], send SEQ.toml, stop, abort, status, quit)",
              true);
  auto note = [&](double t, const std::string& text) { say(t, "console", "", text); };

  // Results go to both stations and carry only the command id: each station numbers its
  // commands in its own range (station N: N*100000 + 1, ...) so that ids never collide.
  std::uint32_t next_id = opt.station * 100000u + 1;
  std::map<std::uint32_t, std::string> names;  // command id -> what it was
  std::deque<Pending> pending;
  std::uint8_t holder = 0;  // as last reported by the remote
  bool holder_known = false;
  bool quitting = false, stdin_open = true;
  double last_progress = -1e9;
  double quit_at = 0;  // when quit or end of input came [station s]
  std::string inbuf;

  auto sendSimple = [&](MsgType t, std::uint8_t handover, const std::string& what) {
    Pending p;
    p.type = t;
    p.sc = SimpleCommand{next_id++, handover};
    names[p.sc.command_id] = what;
    pending.push_back(p);
  };
  // Monitoring starts with a status request: the remote learns this station's address and
  // sends it status reports from then on (open to both stations, no authority needed).
  sendSimple(MsgType::kStatusRequest, 0, "status");

  // After a refusal the sequence's unsent steps are dropped (they would be refused too or run
  // out of order); the operator's other commands stay queued.
  auto dropPrimitives = [&] {
    std::deque<Pending> rest;
    std::size_t dropped = 0;
    for (auto& p : pending) {
      if (p.primitive)
        ++dropped;
      else
        rest.push_back(p);
    }
    pending.swap(rest);
    if (dropped) note(now(), "console: " + std::to_string(dropped) + " unsent step(s) dropped");
  };
  auto command = [&](const std::string& line) {
    std::istringstream in(line);
    std::string verb, arg;
    in >> verb;
    if (verb.empty() || verb[0] == '#') return;
    std::getline(in >> std::ws, arg);
    const double t = now();
    sl.say(t, "operator", "\"line\":\"" + jsonEscape(line) + "\"", "> " + line, false);
    if (verb == "request") {
      sendSimple(MsgType::kAuthorityRequest, 0, "authority request");
    } else if (verb == "release") {
      if (arg.empty()) {
        sendSimple(MsgType::kAuthorityRelease, 0, "authority release");
      } else if (arg == "1" || arg == "2") {
        sendSimple(MsgType::kAuthorityRelease, static_cast<std::uint8_t>(arg[0] - '0'),
                   "handover to station " + arg);
      } else {
        note(t,
             "console: release takes no argument or the station to hand over to (1 or 2), "
             "not '" +
                 arg + "'; nothing sent");
      }
    } else if (verb == "stop" || verb == "abort") {
      sendSimple(verb == "stop" ? MsgType::kStop : MsgType::kAbort, 0, verb);
    } else if (verb == "status") {
      sendSimple(MsgType::kStatusRequest, 0, "status");
    } else if (verb == "quit") {
      if (!quitting) quit_at = t;
      quitting = true;
    } else if (verb == "send") {
      if (arg.empty()) {
        note(t, "console: send needs a sequence file; nothing sent");
        return;
      }
      const auto r = loadSequence(arg);
      if (!r.ok) {
        std::fprintf(stderr, "%s", r.errorText().c_str());
        note(t, "console: " + arg + ": " + std::to_string(r.errors.size()) +
                    " error(s); nothing sent");
        return;
      }
      if (holder_known && holder != opt.station)
        note(t, "console: note: " + me + " does not hold control authority (holder " +
                    holderText(holder) + "); sending anyway, the remote decides");
      for (std::size_t i = 0; i < r.sequence.steps.size(); ++i) {
        Pending p;
        p.primitive = true;
        p.type = i == 0 ? MsgType::kStart : MsgType::kQueue;
        p.pc.command_id = next_id++;
        p.pc.accept_mask = r.sequence.steps[i].accept_mask;
        p.pc.params = r.sequence.steps[i].task.params;
        names[p.pc.command_id] = r.sequence.name + "/" + r.sequence.steps[i].label;
        pending.push_back(p);
      }
    } else {
      note(t, "console: unknown command '" + verb +
                  "' (request, release [1|2], send SEQ.toml, stop, abort, status, quit)");
    }
  };

  auto onMessage = [&](double t, const Message& m) {
    StatusReport sr;
    CommandReply cr;
    ResultReport rr;
    AuthorityNotice an;
    if (m.header.type == MsgType::kStatus && decode(m, sr)) {
      holder = sr.authority;
      holder_known = true;
      // Every report goes to the log; one a progress period is printed (none with --quiet).
      const bool print = !opt.quiet && t - last_progress >= opt.progress_period;
      if (print) last_progress = t;
      const auto& s = sr.status;
      char l[320];
      std::snprintf(l, sizeof l,
                    "status %s #%u authority=%s seg=%s t=%.2f s |trDel p|=%.1f mm |F|=%.1f N "
                    "nearest=%s %.2f queue=%u",
                    toString(sr.state), unsigned(sr.command_id), holderText(sr.authority).c_str(),
                    toString(s.segment), s.time, s.trDel.translation().norm() * 1e3,
                    s.contact_force.head<3>().norm(), toString(s.nearest_monitor), s.nearest_ratio,
                    unsigned(sr.queue_depth));
      sl.say(t, "status", statusReportJson(sr), l, print);
    } else if (decode(m, cr)) {
      const auto it = names.find(cr.command_id);
      const std::string what = it != names.end() ? it->second : "?";
      std::string txt =
          "reply #" + std::to_string(cr.command_id) + " " + what + ": " + toString(cr.code);
      switch (cr.code) {
        case ReplyCode::kNoAuthority:
          txt += " -- REFUSED: " + me + " does not hold control authority (holder " +
                 holderText(holder) + "); nothing was queued or changed. Use 'request'.";
          // The rest of that sequence would be refused alike: not sent.
          dropPrimitives();
          break;
        case ReplyCode::kAuthorityHeld:
          txt += " -- refused: " + holderText(holder) +
                 " holds control authority and has been told of the request";
          break;
        case ReplyCode::kNotHolder:
          txt += " -- refused: " + me + " does not hold control authority";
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
    } else if (decode(m, rr)) {
      const auto it = names.find(rr.command_id);
      // Results go to both stations: the other station's commands are not named here.
      const std::string what =
          it != names.end() ? it->second : std::string("(the other station's command)");
      std::string txt = "result #" + std::to_string(rr.command_id) + " " + what + ": ";
      if (rr.kind == ResultKind::kExecuted) {
        char l[128];
        std::snprintf(l, sizeof l, "%s after %.2f s (%u cycles)", toString(rr.result),
                      rr.status.time, unsigned(rr.status.cycle));
        txt += l;
      } else {
        txt += toString(rr.kind);
      }
      say(t, "result", resultJson(rr), txt);
    } else if (decode(m, an)) {
      holder = an.holder;
      holder_known = true;
      say(t, "authority", authorityJson(an),
          std::string("authority: ") + toString(an.event) + " by station " + std::to_string(an.by) +
              ", holder now " + holderText(an.holder) +
              (an.event == AuthorityEvent::kRequested && an.holder == opt.station
                   ? " (the other station asks for it: 'release " + std::to_string(an.by) +
                         "' hands it over)"
                   : ""));
    }
  };
  auto outstanding = [&] {
    return std::to_string(st.link().unacked()) + " command(s) unacknowledged, " +
           std::to_string(pending.size()) + " unsent";
  };

  while (true) {
    const double t = now();
    if (const int sig = StationLink::interrupted())
      return sl.sayEnd(128 + sig, std::string("interrupted by ") +
                                      (sig == SIGINT ? "SIGINT" : "SIGTERM") + "; " +
                                      outstanding());
    if (t > opt.timeout) return sl.sayEnd(4, "timeout after " + num(opt.timeout) + " s");
    // A console keeps monitoring through a link loss (its default reconnect wait is
    // unbounded): see runConsole in session.hpp for why; --reconnect-wait S bounds it.
    if (sl.gaveUp(t)) return sl.sayEnd(4, sl.downText(t) + ": giving up; " + outstanding());
    if (sl.probeDue() && !st.link().windowFull()) {
      // The remote is heard again: a status request (a live remote's reply resumes the
      // stream), ahead of the operator's commands still waiting.
      Pending p;
      p.type = MsgType::kStatusRequest;
      p.sc = SimpleCommand{next_id++, 0};
      names[p.sc.command_id] = "status (link probe)";
      pending.push_front(p);
      sl.probed();
    }
    // Operator input (non-blocking).
    if (stdin_open) {
      pollfd pfd{0, POLLIN, 0};
      while (poll(&pfd, 1, 0) > 0 && (pfd.revents & (POLLIN | POLLHUP))) {
        char c[512];
        const ssize_t n = read(0, c, sizeof c);
        if (n <= 0) {
          stdin_open = false;
          if (!quitting) quit_at = t;
          quitting = true;  // end of input: quit once everything sent is acknowledged
          break;
        }
        inbuf.append(c, static_cast<std::size_t>(n));
        for (std::size_t p; (p = inbuf.find('\n')) != std::string::npos;) {
          const std::string l = inbuf.substr(0, p);
          inbuf.erase(0, p + 1);
          command(l);
        }
      }
    }
    // Commands, in order, as the window allows.
    while (!st.link().windowFull() && !pending.empty()) {
      const Pending& p = pending.front();
      const std::uint32_t id = p.primitive ? p.pc.command_id : p.sc.command_id;
      const SendStatus s = p.primitive ? st.sendPrimitive(p.type, p.pc, t, sl.port(t))
                                       : st.sendSimple(p.type, p.sc, t, sl.port(t));
      if (s != SendStatus::kOk) break;
      std::string text =
          std::string("tx ") + toString(p.type) + " #" + std::to_string(id) + " " + names[id];
      if (p.primitive) text += " (accept " + acceptNames(p.pc.accept_mask) + ")";
      say(t, "tx",
          txFields(p.type, id, p.primitive ? &p.pc : nullptr, p.primitive ? nullptr : &p.sc,
                   names[id]),
          text);
      pending.pop_front();
    }
    if (quitting) {
      const char* why = stdin_open ? "quit" : "end of input";
      if (pending.empty() && st.link().unacked() == 0) return sl.sayEnd(0, why);
      // Nothing more can be delivered: the link is down (lost, or back without the remote's
      // stream resumed), or the remote never answered within the link timeout of the quit.
      if (sl.linkDown() || t - quit_at > sl.linkTimeout())
        return sl.sayEnd(4, std::string(why) +
                                (sl.linkLost()   ? " with the link lost; "
                                 : sl.linkDown() ? " with the link back but the remote's stream "
                                                   "not resumed; "
                                                 : " and no acknowledgement within the link "
                                                   "timeout; ") +
                                outstanding());
    }
    sl.exchange(t, 0.002, [&](const Message& m) { onMessage(t, m); });
    sl.poll(t);
  }
}

}  // namespace gcmsc::umi
