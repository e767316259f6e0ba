// The session log's records (session_log.hpp).
#include "tools/umi/session_log.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace gcmsc::umi {

using namespace gcmsc::uplink;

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
  if (!std::isfinite(v)) return "null";  // the log is JSON: no nan/inf literals
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

bool SessionLog::open(const std::string& path) {
  if (path.empty()) return true;
  f_.open(path);
  return static_cast<bool>(f_);
}

void SessionLog::record(double t, const char* event, const std::string& fields,
                        const std::string& text) {
  if (!f_) return;
  f_ << "{\"t\":" << num(t) << ",\"event\":\"" << event << "\"";
  if (!fields.empty()) f_ << "," << fields;
  f_ << ",\"text\":\"" << jsonEscape(text) << "\"}\n";
  f_.flush();
}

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

std::string statusReportJson(const StatusReport& r) {
  std::ostringstream e;
  e << "\"state\":\"" << toString(r.state) << "\",\"command_id\":" << r.command_id
    << ",\"authority\":" << int(r.authority) << ",\"queue\":" << int(r.queue_depth)
    << ",\"links_alive\":" << int(r.links_alive) << "," << statusJson(r.status);
  return e.str();
}

std::string replyJson(const CommandReply& r) {
  std::ostringstream e;
  e << "\"command_id\":" << r.command_id << ",\"command\":\"" << toString(r.command)
    << "\",\"code\":\"" << toString(r.code) << "\"";
  if (r.code == ReplyCode::kInvalidParameters)
    e << ",\"field\":\"" << toString(r.error.field) << "\",\"reason\":\""
      << toString(r.error.reason) << "\"";
  return e.str();
}

std::string resultJson(const ResultReport& r) {
  std::ostringstream e;
  e << "\"command_id\":" << r.command_id << ",\"kind\":\"" << toString(r.kind) << "\",\"code\":\""
    << toString(r.result) << "\"," << statusJson(r.status);
  return e.str();
}

std::string gripperResultJson(const GripperReport& g) {
  std::ostringstream e;
  e << "\"command_id\":" << g.command_id << ",\"kind\":\"gripper\",\"code\":\""
    << toString(g.result) << "\",\"width_mm\":" << 1e3 * g.width_m << ",\"force_n\":" << g.force_n
    << ",\"elapsed_ms\":" << 1e3 * g.elapsed_s << ",\"faults\":" << g.faults;
  return e.str();
}

std::string gripperTxFields(const GripperOrder& g, const std::string& name) {
  std::uint8_t p[kGripperOrderSize];
  const std::size_t n = encode(g, p, sizeof p);
  std::ostringstream e;
  e << "\"type\":\"gripper\",\"command_id\":" << g.command_id << ",\"step\":\"" << jsonEscape(name)
    << "\",\"op\":\"" << toString(g.op) << "\",\"width_mm\":" << 1e3 * g.width_m
    << ",\"force_n\":" << g.force_limit_n << ",\"speed_mm_s\":" << 1e3 * g.speed_m_s
    << ",\"timeout_ms\":" << 1e3 * g.timeout_s << ",\"payload_hex\":\"" << hex(p, n) << "\"";
  return e.str();
}

std::string authorityJson(const AuthorityNotice& a) {
  std::ostringstream e;
  e << "\"holder\":" << int(a.holder) << ",\"why\":\"" << toString(a.event)
    << "\",\"by\":" << int(a.by);
  return e.str();
}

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

}  // namespace gcmsc::umi
