// The session log read back: replay and resend (session_log.hpp).
#include "tools/umi/session_log.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>

namespace gcmsc::umi {

using namespace gcmsc::uplink;

namespace {

/// The value of "key" in one session-log record (a JSON line written by SessionLog): a string
/// unescaped, or a number's text; "" if absent.
std::string logField(const std::string& l, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto p = l.find(k);
  if (p == std::string::npos) return "";
  std::size_t i = p + k.size();
  if (i < l.size() && l[i] == '"') {
    // Copied a run at a time up to the next quote or escape (a payload is kilobytes of hex).
    std::string out;
    for (++i;;) {
      const std::size_t e = std::min(l.find_first_of("\"\\", i), l.size());
      out.append(l, i, e - i);
      if (e == l.size() || l[e] == '"') break;
      if (e + 1 == l.size()) {  // a backslash that ends the line is kept
        out += '\\';
        break;
      }
      out += l[e + 1] == 'n' ? '\n' : l[e + 1];
      i = e + 2;
    }
    return out;
  }
  const auto e = l.find_first_of(",}", i);
  return l.substr(i, e - i);
}

/// A logged command's payload (hex) back to a PrimitiveCommand; false if it does not decode.
bool decodeLogged(const std::string& type, const std::string& ph, PrimitiveCommand& pc) {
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

}  // namespace

int replayLog(const std::string& path, bool verify, std::FILE* out, std::FILE* err) {
  std::ifstream f(path);
  if (!f) {
    std::fprintf(err, "gcmsc-umi: cannot open session log %s\n", path.c_str());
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
      std::fprintf(err, "%s:%d: not a session-log record\n", path.c_str(), lineno);
      ++bad;
      continue;
    }
    const std::string ev = field(line, "event");
    ++events[ev];
    std::fprintf(out, "[%8.2f s] %s\n", std::atof(t.c_str()), text.c_str());
    if (ev == "end") {
      ended = true;
      exit_code = std::atoi(field(line, "exit").c_str());
    }
    const std::string ph = field(line, "payload_hex");
    if (verify && !ph.empty()) {
      // The logged command decodes and validates again: the log can be re-sent as it was.
      PrimitiveCommand pc;
      if (!decodeLogged(field(line, "type"), ph, pc) || !validate(pc.params).ok()) {
        std::fprintf(err, "%s:%d: logged command does not decode and validate\n", path.c_str(),
                     lineno);
        ++bad;
      } else {
        std::fprintf(out, "           verified: command #%u decodes, parameter set valid\n",
                     pc.command_id);
      }
    }
  }
  std::fprintf(out, "replay: %d records:", lineno - bad);
  for (const auto& [ev, n] : events) std::fprintf(out, " %s %d", ev.c_str(), n);
  std::fprintf(out, "\n");
  if (!ended) {
    // Both stations write the end record on every way out short of being killed (SIGKILL).
    std::fprintf(out, "replay: no end record: the session log is incomplete\n");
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
  // Built aside: a log that is refused leaves seq as it was.
  Sequence out;
  out.file = path;
  std::vector<std::string> left_out;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string ev = logField(line, "event");
    if (ev == "session") {
      const std::string name = logField(line, "sequence");
      out.name = (name.empty() ? logField(line, "mode") + " session" : name) + " (re-sent from " +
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
    if (pc.accept_mask == 0) {
      // A sequence step accepts at least one result (the sequence reader refuses an empty
      // accept list): with none, the remote would hold after it whatever it ended with.
      err = path + ":" + std::to_string(lineno) +
            ": logged command accepts no result (accept mask 0; the sequence could never continue)";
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
        left_out.push_back(path + ":" + std::to_string(lineno) + ": " + logField(line, "type") +
                           " #" + std::to_string(pc.command_id) + " " + s.label + ": " +
                           (r == reply_code.end() ? std::string("no reply logged")
                                                  : "refused (" + r->second + ")"));
        continue;
      }
    }
    s.task_path = path + ":" + std::to_string(lineno);
    s.accept_mask = pc.accept_mask;
    s.task.params = pc.params;
    out.steps.push_back(s);
  }
  skipped = std::move(left_out);
  if (out.steps.empty()) {
    err = skipped.empty() ? path + ": no logged start or queue command to re-send"
                          : path + ": no logged start or queue command the remote accepted (" +
                                std::to_string(skipped.size()) +
                                " refused or unanswered; --all re-sends them too)";
    return false;
  }
  seq = std::move(out);
  return true;
}

}  // namespace gcmsc::umi
