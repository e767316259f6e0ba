// The operator station's session (see session.hpp).
#include "tools/umi/session.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "host_sim/uplink/kinematic_plant.hpp"

namespace gcmsc::umi {
namespace {

using namespace gcmsc::uplink;

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

class Log {
 public:
  bool open(const std::string& path) {
    if (path.empty()) return true;
    f_.open(path);
    return static_cast<bool>(f_);
  }
  /// One record: {"t":..,"event":..,<extra>,"text":..}
  void record(double t, const char* event, const std::string& extra, const std::string& text) {
    if (!f_) return;
    f_ << "{\"t\":" << num(t) << ",\"event\":\"" << event << "\"";
    if (!extra.empty()) f_ << "," << extra;
    f_ << ",\"text\":\"" << jsonEscape(text) << "\"}\n";
    f_.flush();
  }

 private:
  std::ofstream f_;
};

std::string statusJson(const StatusBlock& s) {
  std::ostringstream o;
  o << "\"segment\":\"" << toString(s.segment) << "\",\"result\":\"" << toString(s.result)
    << "\",\"cycle\":" << s.cycle << ",\"time\":" << num(s.time)
    << ",\"segment_time\":" << num(s.segment_time) << ",\"nearest_monitor\":\""
    << toString(s.nearest_monitor) << "\",\"nearest_ratio\":" << num(s.nearest_ratio)
    << ",\"trdel_p_mm\":[" << num(s.trDel.translation().x() * 1e3) << ","
    << num(s.trDel.translation().y() * 1e3) << "," << num(s.trDel.translation().z() * 1e3)
    << "],\"contact_force\":[";
  for (int i = 0; i < 6; ++i) o << (i ? "," : "") << num(s.contact_force(i));
  o << "],\"q\":[";
  for (int i = 0; i < 6; ++i) o << (i ? "," : "") << num(s.q(i));
  o << "]";
  return o.str();
}

struct EmuPort final : DatagramPort {
  linkemu::LinkEmu* emu = nullptr;
  host::UdpStationPort* direct = nullptr;
  double now = 0;
  void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override {
    if (emu)
      emu->push(now, d, n);
    else
      direct->send(dst, d, n);
  }
};

}  // namespace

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

int sendSequence(const Sequence& seq, const SendOptions& opt) {
  std::string err;
  if (!host::sodiumInit()) {
    std::fprintf(stderr, "gcmsc-umi: libsodium cannot be initialised\n");
    return 2;
  }
  const auto key = host::loadKeyFile(opt.key_file, err);
  if (!key) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return 2;
  }
  const auto remote = host::parseAddress(opt.remote, err);
  const auto bind = remote ? host::parseAddress(opt.bind, err) : std::nullopt;
  if (!remote || !bind) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return 2;
  }
  if (const std::string e = linkemu::check(opt.emu); !e.empty()) {
    std::fprintf(stderr, "gcmsc-umi: link emulation: %s\n", e.c_str());
    return 2;
  }
  host::UdpSocket sock;
  if (!sock.open(*bind, err)) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return 2;
  }
  Log log;
  if (!log.open(opt.log_file)) {
    std::fprintf(stderr, "gcmsc-umi: cannot write session log %s\n", opt.log_file.c_str());
    return 2;
  }
  host::SodiumMac mac(*key);
  LinkConfig lc;
  const double rtt = 2 * (opt.emu.delay + opt.emu.jitter + opt.emu.reorder * opt.emu.reorder_hold);
  lc.rto = std::max(0.3, 1.25 * rtt + 0.2);
  lc.link_timeout = std::max(20.0, 3 * rtt);
  // Packet numbers continue above any earlier session under the same key (replay window).
  const auto first_packet =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  auto st = std::make_unique<Station>(opt.station, mac, lc, first_packet);
  host::UdpStationPort direct(sock, *remote);
  const bool emulate = opt.emu.delay > 0 || opt.emu.jitter > 0 || opt.emu.loss > 0 ||
                       opt.emu.dup > 0 || opt.emu.reorder > 0 || opt.emu.corrupt > 0;
  linkemu::LinkEmuConfig upc = opt.emu, downc = opt.emu;
  downc.seed = opt.emu.seed + 7919;
  linkemu::LinkEmu up(upc), down(downc);
  EmuPort port;
  port.direct = &direct;
  port.emu = emulate ? &up : nullptr;

  const double t0 = wallNow();
  auto now = [&] { return (wallNow() - t0) * opt.time_scale; };
  auto say = [&](double t, const char* event, const std::string& extra, const std::string& text) {
    if (!opt.quiet) std::printf("[%8.2f s] %s\n", t, text.c_str());
    std::fflush(stdout);
    log.record(t, event, extra, text);
  };
  {
    std::ostringstream e;
    e << "\"sequence\":\"" << jsonEscape(seq.name) << "\",\"file\":\"" << jsonEscape(seq.file)
      << "\",\"station\":" << int(opt.station) << ",\"remote\":\"" << opt.remote
      << "\",\"delay\":" << num(opt.emu.delay) << ",\"jitter\":" << num(opt.emu.jitter)
      << ",\"loss\":" << num(opt.emu.loss) << ",\"steps\":" << seq.steps.size();
    say(0, "session", e.str(),
        "session: sequence '" + seq.name + "' (" + std::to_string(seq.steps.size()) +
            " steps) to " + opt.remote + " as station " + std::to_string(opt.station) +
            (emulate ? " through link emulation delay " + num(opt.emu.delay) + " s jitter " +
                           num(opt.emu.jitter) + " s loss " + num(opt.emu.loss)
                     : ""));
  }

  // Command ids: 1 = authority request, 2.. = steps, then the release.
  const std::uint32_t kAuthId = 1;
  const std::uint32_t first_step_id = 2;
  const std::uint32_t release_id = first_step_id + static_cast<std::uint32_t>(seq.steps.size());
  std::size_t next_step = 0;
  bool granted = false, refused = false, released = false, release_sent = false;
  std::size_t results = 0;
  int exit_code = 0;
  bool failed_step = false;
  double last_progress = -1e9;
  std::uint8_t buf[kMaxFrame + 64];
  sockaddr_in from{};

  auto stepName = [&](std::uint32_t id) -> std::string {
    if (id >= first_step_id && id < release_id) return seq.steps[id - first_step_id].label;
    if (id == kAuthId) return "authority";
    if (id == release_id) return "release";
    return "?";
  };
  auto sendCommand = [&](MsgType t, std::uint32_t id, const PrimitiveCommand* pc,
                         const SimpleCommand* sc) {
    port.now = now();
    const SendStatus s =
        pc ? st->sendPrimitive(t, *pc, port.now, port) : st->sendSimple(t, *sc, port.now, port);
    if (s != SendStatus::kOk) return false;
    std::ostringstream e;
    e << "\"type\":\"" << toString(t) << "\",\"command_id\":" << id;
    std::string text =
        std::string("tx ") + toString(t) + " #" + std::to_string(id) + " " + stepName(id);
    if (pc) {
      std::uint8_t p[kMaxPayload];
      const std::size_t n = encode(*pc, p, sizeof p);
      e << ",\"step\":\"" << jsonEscape(stepName(id)) << "\",\"accept\":\""
        << acceptNames(pc->accept_mask) << "\",\"payload_hex\":\"" << hex(p, n) << "\"";
      text += " (accept " + acceptNames(pc->accept_mask) + ")";
    }
    say(port.now, "tx", e.str(), text);
    return true;
  };

  SimpleCommand req{kAuthId, 0};
  if (!sendCommand(MsgType::kAuthorityRequest, kAuthId, nullptr, &req)) return 2;

  std::vector<std::uint8_t> b;
  while (true) {
    const double t = now();
    if (t > opt.timeout) {
      say(t, "timeout", "",
          "timeout after " + num(opt.timeout) + " s: giving up (the remote keeps its state)");
      return 4;
    }
    port.now = t;
    // Queue the steps as the window allows (after the authority was granted).
    while (granted && !failed_step && next_step < seq.steps.size() && !st->link().windowFull()) {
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
      SimpleCommand rel{release_id, 0};
      release_sent = sendCommand(MsgType::kAuthorityRelease, release_id, nullptr, &rel);
    }
    if ((released || refused) && st->link().unacked() == 0) break;
    if (refused) break;
    // Network.
    if (emulate) {
      while (up.pop(t, b)) direct.send(kRemote, b.data(), b.size());
    }
    const long n = sock.recvFrom(buf, sizeof buf, from, 0.002);
    if (n >= 0) {
      if (emulate)
        down.push(t, buf, static_cast<std::size_t>(n));
      else {
        b.assign(buf, buf + n);
      }
    }
    auto handle = [&](const std::vector<std::uint8_t>& d) {
      Message m;
      bool got = false;
      const DecodeStatus ds = st->onDatagram(d.data(), d.size(), t, m, got);
      if (ds != DecodeStatus::kOk && ds != DecodeStatus::kDuplicate &&
          ds != DecodeStatus::kReplayed) {
        say(t, "rejected", std::string("\"reason\":\"") + toString(ds) + "\"",
            std::string("rx rejected: ") + toString(ds));
      }
      if (got) {
        StatusReport sr;
        if (decode(m, sr) && t - last_progress >= opt.progress_period) {
          last_progress = t;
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
          std::ostringstream e;
          e << "\"state\":\"" << toString(sr.state) << "\",\"command_id\":" << sr.command_id
            << ",\"authority\":" << int(sr.authority) << ",\"queue\":" << int(sr.queue_depth) << ","
            << statusJson(s);
          say(t, "status", e.str(), txt.str());
        }
      }
      while (st->popDelivered(m)) {
        CommandReply cr;
        ResultReport rr;
        AuthorityNotice an;
        if (decode(m, cr)) {
          std::ostringstream e;
          e << "\"command_id\":" << cr.command_id << ",\"command\":\"" << toString(cr.command)
            << "\",\"code\":\"" << toString(cr.code) << "\"";
          std::string txt = std::string("reply #") + std::to_string(cr.command_id) + " " +
                            stepName(cr.command_id) + ": " + toString(cr.code);
          if (cr.code == ReplyCode::kInvalidParameters) {
            txt += std::string(" (") + toString(cr.error.field) + ": " + toString(cr.error.reason) +
                   ")";
            e << ",\"field\":\"" << toString(cr.error.field) << "\",\"reason\":\""
              << toString(cr.error.reason) << "\"";
          }
          say(t, "reply", e.str(), txt);
          if (cr.command_id == kAuthId) {
            granted = cr.code == ReplyCode::kAuthorityGranted;
            refused = !granted;
            if (refused) exit_code = 3;
          } else if (cr.command_id == release_id) {
            released = true;
          } else if (cr.code != ReplyCode::kAccepted) {
            exit_code = 3;
            failed_step = true;
            // Nothing further will run: the remaining steps are not sent.
            results = seq.steps.size();
          }
        } else if (decode(m, rr)) {
          std::ostringstream e;
          e << "\"command_id\":" << rr.command_id << ",\"kind\":\"" << toString(rr.kind)
            << "\",\"code\":\"" << toString(rr.result) << "\"," << statusJson(rr.status);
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
              failed_step = true;
              if (exit_code == 0) exit_code = 1;
            }
          } else {
            txt += toString(rr.kind);
            if (rr.kind == ResultKind::kStartRefused)
              txt += std::string(" (") + toString(rr.error.field) + ": " +
                     toString(rr.error.reason) + ")";
            failed_step = true;
            if (exit_code == 0) exit_code = 1;
          }
          say(t, "result", e.str(), txt);
          if (rr.command_id >= first_step_id && rr.command_id < release_id) ++results;
          if (failed_step && next_step < seq.steps.size()) {
            // Steps never sent count as not run.
            results += seq.steps.size() - next_step;
            next_step = seq.steps.size();
          }
        } else if (decode(m, an)) {
          std::ostringstream e;
          e << "\"holder\":" << int(an.holder) << ",\"why\":\"" << toString(an.event)
            << "\",\"by\":" << int(an.by);
          say(t, "authority", e.str(),
              std::string("authority: ") + toString(an.event) + " by station " +
                  std::to_string(an.by) + ", holder now " +
                  (an.holder ? "station " + std::to_string(an.holder) : std::string("none")));
        }
      }
    };
    if (emulate) {
      while (down.pop(t, b)) handle(b);
    } else if (n >= 0) {
      handle(b);
    }
    st->poll(t, port);
  }
  const auto& c = st->link().counters();
  std::ostringstream e;
  e << "\"tx_frames\":" << c.tx_frames << ",\"retransmissions\":" << c.retransmissions
    << ",\"rx_rejected\":" << c.rx.rejected() << ",\"emu_dropped_up\":" << up.counters().dropped
    << ",\"emu_dropped_down\":" << down.counters().dropped << ",\"exit\":" << exit_code;
  say(now(), "end", e.str(),
      "end: exit " + std::to_string(exit_code) + ", " + std::to_string(c.tx_frames) +
          " frames sent, " + std::to_string(c.retransmissions) + " retransmissions, " +
          std::to_string(c.rx.rejected()) + " received frames rejected");
  return exit_code;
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
  auto field = logField;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = field(line, "t"), text = field(line, "text");
    if (t.empty()) {
      std::fprintf(stderr, "%s:%d: not a session-log record\n", path.c_str(), lineno);
      ++bad;
      continue;
    }
    std::printf("[%8.2f s] %s\n", std::atof(t.c_str()), text.c_str());
    if (field(line, "event") == "end") exit_code = std::atoi(field(line, "exit").c_str());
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
  if (bad) return 2;
  return exit_code;
}

bool loadLoggedSequence(const std::string& path, Sequence& seq, std::string& err) {
  std::ifstream f(path);
  if (!f) {
    err = "cannot open session log " + path;
    return false;
  }
  seq = Sequence{};
  seq.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string ev = logField(line, "event");
    if (ev == "session") {
      seq.name = logField(line, "sequence") + " (re-sent from " + path + ")";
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
    s.task_path = path + ":" + std::to_string(lineno);
    s.accept_mask = pc.accept_mask;
    s.task.params = pc.params;
    seq.steps.push_back(s);
  }
  if (seq.steps.empty()) {
    err = path + ": no logged start or queue command to re-send";
    return false;
  }
  return true;
}

}  // namespace gcmsc::umi
