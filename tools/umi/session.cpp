// The operator station's session (see session.hpp).
#include "tools/umi/session.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "host_sim/uplink/kinematic_plant.hpp"
#include "tools/umi/station_link.hpp"

namespace gcmsc::umi {

using namespace gcmsc::uplink;

std::string hex(const std::uint8_t* d, std::size_t n) {
  static const char* x = "0123456789abcdef";
  std::string s;
  s.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    s += x[d[i] >> 4];
    s += x[d[i] & 15];
  }
  return s;
}

std::string txFields(MsgType t, std::uint32_t id, const PrimitiveCommand* pc,
                     const SimpleCommand* sc, const std::string& name) {
  std::ostringstream e;
  e << "\"type\":\"" << toString(t) << "\",\"command_id\":" << id;
  if (pc) {
    std::uint8_t p[kMaxPayload];
    const std::size_t n = encode(*pc, p, sizeof p);
    e << ",\"step\":\"" << jsonEscape(name) << "\",\"accept\":\"" << acceptNames(pc->accept_mask)
      << "\",\"payload_hex\":\"" << hex(p, n) << "\"";
  } else {
    e << ",\"what\":\"" << jsonEscape(name) << "\"";
    if (sc && sc->handover_to) e << ",\"handover_to\":" << int(sc->handover_to);
  }
  return e.str();
}

int parseStationOption(int argc, char** argv, int& i, SendOptions& opt) {
  const std::string a = argv[i];
  static const char* const kOptions[] = {
      "--remote", "--bind",    "--key",        "--log",    "--station",
      "--delay",  "--jitter",  "--loss",       "--dup",    "--reorder",
      "--seed",   "--timeout", "--time-scale", "--outage", "--reconnect-wait"};
  if (a == "--quiet") {
    opt.quiet = true;
    return 1;
  }
  bool known = false;
  for (const char* o : kOptions) known = known || a == o;
  if (!known) return 0;
  if (i + 1 >= argc) {
    std::fprintf(stderr, "gcmsc-umi: %s needs a value\n", a.c_str());
    return -1;
  }
  const char* v = argv[++i];
  if (a == "--remote") {
    opt.remote = v;
    return 1;
  }
  if (a == "--bind") {
    opt.bind = v;
    return 1;
  }
  if (a == "--key") {
    opt.key_file = v;
    return 1;
  }
  if (a == "--log") {
    opt.log_file = v;
    return 1;
  }
  if (a == "--outage") {
    // START:LENGTH [station s]: the emulated link carries nothing sent in that interval.
    char* end = nullptr;
    const double t0 = std::strtod(v, &end);
    const bool colon = end != v && *end == ':';
    char* end2 = nullptr;
    const double len = colon ? std::strtod(end + 1, &end2) : 0;
    if (!colon || end2 == end + 1 || *end2 != '\0' || !(t0 >= 0) || !(len > 0) ||
        !std::isfinite(t0) || !std::isfinite(len)) {
      std::fprintf(stderr,
                   "gcmsc-umi: --outage is START:LENGTH in seconds (START >= 0, LENGTH > 0), "
                   "not '%s'\n",
                   v);
      return -1;
    }
    opt.emu.outage_start = t0;
    opt.emu.outage_length = len;
    return 1;
  }
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0') {
    std::fprintf(stderr, "gcmsc-umi: %s: not a number: '%s'\n", a.c_str(), v);
    return -1;
  }
  if (a == "--station") {
    if (x != 1 && x != 2) {
      std::fprintf(stderr, "gcmsc-umi: --station is 1 or 2\n");
      return -1;
    }
    opt.station = static_cast<std::uint8_t>(x);
  } else if (a == "--delay") {
    opt.emu.delay = x;
  } else if (a == "--jitter") {
    opt.emu.jitter = x;
  } else if (a == "--loss") {
    opt.emu.loss = x;
  } else if (a == "--dup") {
    opt.emu.dup = x;
  } else if (a == "--reorder") {
    opt.emu.reorder = x;
  } else if (a == "--seed") {
    if (!(x >= 0) || x != std::floor(x)) {
      std::fprintf(stderr, "gcmsc-umi: --seed is a whole number >= 0\n");
      return -1;
    }
    opt.emu.seed = static_cast<std::uint64_t>(x);
  } else if (a == "--timeout") {
    opt.timeout = x;
  } else if (a == "--reconnect-wait") {
    if (!(x >= 0)) {
      std::fprintf(stderr,
                   "gcmsc-umi: --reconnect-wait is a number of seconds >= 0 (inf: never)\n");
      return -1;
    }
    opt.reconnect_wait = x;
  } else {  // --time-scale
    if (!(x > 0)) {
      std::fprintf(stderr, "gcmsc-umi: --time-scale must be > 0\n");
      return -1;
    }
    opt.time_scale = x;
  }
  return 1;
}

int sendSequence(const Sequence& seq, const SendOptions& opt) {
  StationLink sl;
  if (!sl.open(opt)) return 2;
  Station& st = sl.station();
  auto say = [&](double t, const char* event, const std::string& fields, const std::string& text) {
    sl.say(t, event, fields, text, !opt.quiet);
  };
  {
    std::ostringstream e;
    e << "\"mode\":\"send\",\"sequence\":\"" << jsonEscape(seq.name) << "\",\"file\":\""
      << jsonEscape(seq.file) << "\",\"steps\":" << seq.steps.size();
    sl.sayStart(
        e.str(),
        "session: sequence '" + seq.name + "' (" + std::to_string(seq.steps.size()) + " steps)",
        !opt.quiet);
  }

  // Command ids: 1 = authority request, 2.. = steps, then the release (and, if a handover is
  // refused, a plain release after it).
  const std::uint32_t kAuthId = 1;
  const std::uint32_t first_step_id = 2;
  const std::uint32_t release_id = first_step_id + static_cast<std::uint32_t>(seq.steps.size());
  const std::uint32_t plain_release_id = release_id + 1;
  // Status requests sent as link probes when the remote is heard again after a loss.
  std::uint32_t next_probe_id = plain_release_id + 1;
  std::string fail_why;  // the first step that ended without an accepted result, and how
  // Since when the remote's status reports say it runs and queues nothing while results are
  // due and every command of ours is acknowledged (-1: not so). A live remote sends a step's
  // result when the step ends and retransmits it until acknowledged; a restarted one (its
  // stream does not resynchronise, docs/uplink.md Known limit) never will.
  double idle_since = -1;
  std::size_t next_step = 0;
  bool granted = false, refused = false, released = false, release_sent = false;
  bool plain_release_due = false;
  std::size_t results = 0;
  int exit_code = 0;
  bool failed_step = false;
  double last_progress = -1e9;

  auto stepName = [&](std::uint32_t id) -> std::string {
    if (id >= first_step_id && id < release_id) return seq.steps[id - first_step_id].label;
    if (id == kAuthId) return "authority";
    if (id == release_id)
      return opt.handover ? "handover to station " + std::to_string(opt.handover) : "release";
    if (id == plain_release_id) return "release";
    if (id > plain_release_id && id < next_probe_id) return "status request (link probe)";
    return "?";
  };
  auto sendCommand = [&](MsgType t, std::uint32_t id, const PrimitiveCommand* pc,
                         const SimpleCommand* sc) {
    const double tx = sl.now();
    const SendStatus s =
        pc ? st.sendPrimitive(t, *pc, tx, sl.port(tx)) : st.sendSimple(t, *sc, tx, sl.port(tx));
    if (s != SendStatus::kOk) return false;
    std::string text =
        std::string("tx ") + toString(t) + " #" + std::to_string(id) + " " + stepName(id);
    if (pc) text += " (accept " + acceptNames(pc->accept_mask) + ")";
    say(tx, "tx", txFields(t, id, pc, sc, stepName(id)), text);
    return true;
  };

  SimpleCommand req{kAuthId, 0};
  if (!sendCommand(MsgType::kAuthorityRequest, kAuthId, nullptr, &req)) return 2;

  auto onMessage = [&](double t, const Message& m) {
    StatusReport sr;
    CommandReply cr;
    ResultReport rr;
    AuthorityNotice an;
    if (m.header.type == MsgType::kStatus && decode(m, sr)) {
      if (sr.state == RemoteState::kRunning || sr.queue_depth > 0)
        idle_since = -1;
      else if (idle_since < 0)
        idle_since = t;
      // Every report goes to the log; one a progress period is printed.
      const bool print = t - last_progress >= opt.progress_period;
      if (print) last_progress = t;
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
      sl.say(t, "status", statusReportJson(sr), txt.str(), print && !opt.quiet);
    } else if (decode(m, cr)) {
      std::string txt = std::string("reply #") + std::to_string(cr.command_id) + " " +
                        stepName(cr.command_id) + ": " + toString(cr.code);
      if (cr.code == ReplyCode::kInvalidParameters)
        txt +=
            std::string(" (") + toString(cr.error.field) + ": " + toString(cr.error.reason) + ")";
      say(t, "reply", replyJson(cr), txt);
      if (cr.command_id == kAuthId) {
        granted = cr.code == ReplyCode::kAuthorityGranted;
        refused = !granted;
        if (refused) exit_code = 3;
      } else if (cr.command_id == release_id && cr.code == ReplyCode::kBadHandoverTarget) {
        // The other station is not there: release instead of keeping the authority.
        plain_release_due = true;
      } else if (cr.command_id == release_id || cr.command_id == plain_release_id) {
        released = true;
      } else if (cr.code != ReplyCode::kAccepted) {
        // A refusal is the outcome (3) unless a step already failed (e.g. ended with link_loss)
        // and this is the remote refusing what came after it (holding).
        if (!failed_step) {
          exit_code = 3;
          fail_why = stepName(cr.command_id) + " refused: " + toString(cr.code);
        }
        failed_step = true;
        // Nothing further will run: the remaining steps are not sent.
        results = seq.steps.size();
      }
    } else if (decode(m, rr)) {
      std::string txt =
          "result #" + std::to_string(rr.command_id) + " " + stepName(rr.command_id) + ": ";
      if (rr.kind == ResultKind::kExecuted) {
        char l[128];
        std::snprintf(l, sizeof l, "%s after %.2f s (%u cycles)", toString(rr.result),
                      rr.status.time, unsigned(rr.status.cycle));
        txt += l;
        const std::uint32_t idx = rr.command_id - first_step_id;
        if (idx < seq.steps.size() && !(seq.steps[idx].accept_mask & resultBit(rr.result))) {
          txt += " -- not accepted: the remote flushed the rest and holds";
          if (fail_why.empty())
            fail_why = "step " + stepName(rr.command_id) + " ended with " + toString(rr.result) +
                       ", not accepted: the remote flushed the rest and holds";
          failed_step = true;
          if (exit_code == 0) exit_code = 1;
        }
      } else {
        txt += toString(rr.kind);
        if (rr.kind == ResultKind::kStartRefused)
          txt +=
              std::string(" (") + toString(rr.error.field) + ": " + toString(rr.error.reason) + ")";
        if (fail_why.empty())
          fail_why = "step " + stepName(rr.command_id) + " " + toString(rr.kind);
        failed_step = true;
        if (exit_code == 0) exit_code = 1;
      }
      say(t, "result", resultJson(rr), txt);
      idle_since = -1;
      if (rr.command_id >= first_step_id && rr.command_id < release_id) ++results;
      if (failed_step && next_step < seq.steps.size()) {
        // Steps never sent count as not run.
        results += seq.steps.size() - next_step;
        next_step = seq.steps.size();
      }
    } else if (decode(m, an)) {
      say(t, "authority", authorityJson(an),
          std::string("authority: ") + toString(an.event) + " by station " + std::to_string(an.by) +
              ", holder now " +
              (an.holder ? "station " + std::to_string(an.holder) : std::string("none")));
    }
  };

  while (true) {
    const double t = sl.now();
    if (const int sig = StationLink::interrupted())
      return sl.sayEnd(128 + sig, std::string("interrupted by ") +
                                      (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                      " (the remote keeps its state)");
    if (t > opt.timeout)
      return sl.sayEnd(
          4, "timeout after " + num(opt.timeout) + " s: giving up (the remote keeps its state)");
    if (sl.gaveUp(t)) {
      const std::size_t due = results < seq.steps.size() ? seq.steps.size() - results : 0;
      return sl.sayEnd(4, sl.downText(t) + ": giving up with " +
                              std::to_string(st.link().unacked()) +
                              " command(s) unacknowledged and " + std::to_string(due) +
                              " step result(s) not received; the remote ends a running "
                              "primitive with link_loss and holds (docs/uplink.md, Link loss)");
    }
    // Results due from a remote that says it is idle, for as long as a link loss may last.
    if (!granted || results >= seq.steps.size() || next_step == 0 || st.link().unacked() > 0)
      idle_since = -1;
    if (idle_since >= 0 && t - idle_since > sl.reconnectWait())
      return sl.sayEnd(4, "the remote reports it runs and queues nothing since " + num(idle_since) +
                              " s, but " + std::to_string(seq.steps.size() - results) +
                              " step result(s) never arrived: giving up (a restarted remote? "
                              "its stream does not resynchronise: docs/uplink.md, Known limit)");
    if (sl.probeDue()) {
      // The remote is heard again: a status request that a live remote answers (its reply
      // resumes the stream) even when it has nothing else to send.
      SimpleCommand probe{next_probe_id, 0};
      ++next_probe_id;
      if (sendCommand(MsgType::kStatusRequest, probe.command_id, nullptr, &probe))
        sl.probed();
      else
        --next_probe_id;  // window full: the unacknowledged commands probe already
    }
    // Queue the steps as the window allows (after the authority was granted).
    while (granted && !failed_step && next_step < seq.steps.size() && !st.link().windowFull()) {
      PrimitiveCommand pc;
      pc.command_id = first_step_id + static_cast<std::uint32_t>(next_step);
      pc.accept_mask = seq.steps[next_step].accept_mask;
      pc.params = seq.steps[next_step].task.params;
      if (!sendCommand(next_step == 0 ? MsgType::kStart : MsgType::kQueue, pc.command_id, &pc,
                       nullptr))
        break;
      ++next_step;
    }
    if (granted && !release_sent && results >= seq.steps.size()) {
      SimpleCommand rel{release_id, opt.handover};
      release_sent = sendCommand(MsgType::kAuthorityRelease, release_id, nullptr, &rel);
    }
    if (plain_release_due) {
      SimpleCommand rel{plain_release_id, 0};
      plain_release_due = !sendCommand(MsgType::kAuthorityRelease, plain_release_id, nullptr, &rel);
    }
    if ((released || refused) && st.link().unacked() == 0) break;
    if (refused) break;
    sl.exchange(t, 0.002, [&](const Message& m) { onMessage(t, m); });
    sl.poll(t);
  }
  return sl.sayEnd(exit_code, exit_code == 0     ? "every step accepted"
                              : fail_why.empty() ? "done"
                                                 : fail_why);
}

int simulateKinematic(const Sequence& seq) {
  host::KinematicPlant plant;
  int i = 0;
  for (const auto& s : seq.steps) {
    ++i;
    const ValidationError e = plant.host().start(s.task.params);
    if (!e.ok()) {
      std::printf("predict %d %s: start refused (%s: %s); the rest would be flushed\n", i,
                  s.label.c_str(), toString(e.field), toString(e.reason));
      return 1;
    }
    const double dt = s.task.params.system.cartesianPeriod;
    const long max_steps = static_cast<long>(3600.0 / dt);
    for (long k = 0; k < max_steps && plant.primitive().running(); ++k) (void)plant.step();
    const auto& st = plant.primitive().status();
    std::printf("predict %d %s: %s after %.2f s (%u cycles)\n", i, s.label.c_str(),
                toString(st.result), st.time, unsigned(st.cycle));
    if (!(s.accept_mask & resultBit(st.result))) {
      std::printf(
          "predict: step %d's result is not accepted: the remote would flush the rest "
          "and hold\n",
          i);
      return 1;
    }
  }
  return 0;
}

/// The value of "key" in one session-log record (a JSON line written by Log): a string
/// unescaped, or a number's text; "" if absent.
static std::string logField(const std::string& l, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto p = l.find(k);
  if (p == std::string::npos) return "";
  std::size_t i = p + k.size();
  if (i < l.size() && l[i] == '"') {
    std::string out;
    for (++i; i < l.size() && l[i] != '"'; ++i) {
      if (l[i] == '\\' && i + 1 < l.size()) {
        ++i;
        out += l[i] == 'n' ? '\n' : l[i];
      } else {
        out += l[i];
      }
    }
    return out;
  }
  const auto e = l.find_first_of(",}", i);
  return l.substr(i, e - i);
}

/// A logged command's payload (hex) back to a PrimitiveCommand; false if it does not decode.
static bool decodeLogged(const std::string& type, const std::string& ph, PrimitiveCommand& pc) {
  Message m;
  m.header.type = type == "start" ? MsgType::kStart : MsgType::kQueue;
  const std::size_t n = ph.size() / 2;
  if (n > kMaxPayload || ph.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto hexval = [](char c) -> int {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      return -1;
    };
    const int hi = hexval(ph[2 * i]), lo = hexval(ph[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    m.payload[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  m.header.payload_len = static_cast<std::uint16_t>(n);
  return decode(m, pc);
}

int replayLog(const std::string& path, bool verify) {
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "gcmsc-umi: cannot open session log %s\n", path.c_str());
    return 2;
  }
  std::string line;
  int lineno = 0, exit_code = 0, bad = 0;
  bool ended = false;
  std::map<std::string, int> events;  // records per event
  auto field = logField;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = field(line, "t"), text = field(line, "text");
    if (t.empty()) {
      std::fprintf(stderr, "%s:%d: not a session-log record\n", path.c_str(), lineno);
      ++bad;
      continue;
    }
    const std::string ev = field(line, "event");
    ++events[ev];
    std::printf("[%8.2f s] %s\n", std::atof(t.c_str()), text.c_str());
    if (ev == "end") {
      ended = true;
      exit_code = std::atoi(field(line, "exit").c_str());
    }
    const std::string ph = field(line, "payload_hex");
    if (verify && !ph.empty()) {
      // The logged command decodes and validates again: the log can be re-sent as it was.
      PrimitiveCommand pc;
      if (!decodeLogged(field(line, "type"), ph, pc) || !validate(pc.params).ok()) {
        std::fprintf(stderr, "%s:%d: logged command does not decode and validate\n", path.c_str(),
                     lineno);
        ++bad;
      } else {
        std::printf("           verified: command #%u decodes, parameter set valid\n",
                    pc.command_id);
      }
    }
  }
  std::printf("replay: %d records:", lineno - bad);
  for (const auto& [ev, n] : events) std::printf(" %s %d", ev.c_str(), n);
  std::printf("\n");
  if (!ended) {
    // Both stations write the end record on every way out short of being killed (SIGKILL).
    std::printf("replay: no end record: the session log is incomplete\n");
    if (verify) ++bad;
  }
  if (bad) return 2;
  return exit_code;
}

bool loadLoggedSequence(const std::string& path, bool all, Sequence& seq,
                        std::vector<std::string>& skipped, std::string& err) {
  std::ifstream f(path);
  if (!f) {
    err = "cannot open session log " + path;
    return false;
  }
  // First pass: the remote's reply to each command (one each; command ids are unique within a
  // session, and each station numbers its own).
  std::map<std::string, std::string> reply_code;  // command_id -> reply code
  std::string line;
  while (std::getline(f, line)) {
    if (logField(line, "event") == "reply")
      reply_code.emplace(logField(line, "command_id"), logField(line, "code"));
  }
  f.clear();
  f.seekg(0);
  seq = Sequence{};
  seq.file = path;
  skipped.clear();
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string ev = logField(line, "event");
    if (ev == "session") {
      const std::string name = logField(line, "sequence");
      seq.name = (name.empty() ? logField(line, "mode") + " session" : name) + " (re-sent from " +
                 path + ")";
      continue;
    }
    const std::string ph = logField(line, "payload_hex");
    if (ev != "tx" || ph.empty()) continue;
    PrimitiveCommand pc;
    if (!decodeLogged(logField(line, "type"), ph, pc)) {
      err = path + ":" + std::to_string(lineno) + ": logged command does not decode";
      return false;
    }
    const ValidationError e = validate(pc.params);
    if (!e.ok()) {
      err = path + ":" + std::to_string(lineno) +
            ": logged parameter set invalid: " + toString(e.field) + ": " + toString(e.reason);
      return false;
    }
    Step s;
    s.label = logField(line, "step");
    if (s.label.empty()) s.label = "command " + std::to_string(pc.command_id);
    if (!all) {
      // Only what the remote accepted: a refused command (no_authority, invalid_parameters,
      // busy, holding, queue_full, bad_payload) or one never answered was not part of what
      // the remote ran or planned to run.
      const auto r = reply_code.find(logField(line, "command_id"));
      if (r == reply_code.end() || r->second != "accepted") {
        skipped.push_back(path + ":" + std::to_string(lineno) + ": " + logField(line, "type") +
                          " #" + std::to_string(pc.command_id) + " " + s.label + ": " +
                          (r == reply_code.end() ? std::string("no reply logged")
                                                 : "refused (" + r->second + ")"));
        continue;
      }
    }
    s.task_path = path + ":" + std::to_string(lineno);
    s.accept_mask = pc.accept_mask;
    s.task.params = pc.params;
    seq.steps.push_back(s);
  }
  if (seq.steps.empty()) {
    err = skipped.empty() ? path + ": no logged start or queue command to re-send"
                          : path + ": no logged start or queue command the remote accepted (" +
                                std::to_string(skipped.size()) +
                                " refused or unanswered; --all re-sends them too)";
    return false;
  }
  return true;
}

}  // namespace gcmsc::umi
