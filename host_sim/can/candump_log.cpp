#include "host_sim/can/candump_log.hpp"

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace gcmsc::hostsim {

int formatCandumpLine(char* out, int size, const can::Frame& f, const char* ifname) noexcept {
  const long long sec = f.timestamp_ns / 1000000000;
  const long long usec = (f.timestamp_ns % 1000000000) / 1000;
  int n = std::snprintf(out, static_cast<std::size_t>(size), "(%lld.%06lld) %s %03X#", sec, usec,
                        ifname, f.id);
  if (n < 0 || n >= size) return 0;
  if (f.isFd()) {
    const unsigned flags =
        ((f.flags & can::kFlagBrs) ? 1u : 0u) | ((f.flags & can::kFlagEsi) ? 2u : 0u);
    const int m = std::snprintf(out + n, static_cast<std::size_t>(size - n), "#%X", flags);
    if (m < 0 || n + m >= size) return 0;
    n += m;
  }
  for (int i = 0; i < f.len; ++i) {
    const int m = std::snprintf(out + n, static_cast<std::size_t>(size - n), "%02X", f.data[i]);
    if (m < 0 || n + m >= size) return 0;
    n += m;
  }
  return n;
}

void CandumpLogger::onFrame(int bus, const can::Frame& f) {
  char name[16];
  std::snprintf(name, sizeof name, "%s%d", prefix_, bus);
  char line[192];
  if (formatCandumpLine(line, sizeof line, f, name) > 0) {
    std::fprintf(out_, "%s\n", line);
    ++lines_;
  }
}

namespace {
int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parseCandumpLine(const char* line, can::Frame& f, int& bus) noexcept {
  const char* p = line;
  if (*p != '(') return false;
  char* end = nullptr;
  // Seconds and microseconds are digits only; the seconds so few that the time in ns fits an
  // int64 (about 292 years).
  constexpr long long kMaxSec = std::numeric_limits<std::int64_t>::max() / 1000000000 - 1;
  if (!std::isdigit(static_cast<unsigned char>(p[1]))) return false;
  const long long sec = std::strtoll(p + 1, &end, 10);
  if (*end != '.' || sec > kMaxSec) return false;
  const char* us = end + 1;
  if (!std::isdigit(static_cast<unsigned char>(*us))) return false;
  const long long usec = std::strtoll(us, &end, 10);
  if (end - us != 6 || *end != ')') return false;
  p = end + 1;
  if (*p != ' ') return false;
  ++p;
  const char* name = p;
  while (*p != '\0' && *p != ' ') ++p;
  if (*p != ' ' || p == name) return false;
  const char* digits = p;
  while (digits > name && std::isdigit(static_cast<unsigned char>(digits[-1]))) --digits;
  if (digits == p || p - digits > 4) return false;  // a bus number of 1..4 digits
  bus = std::atoi(digits);
  ++p;
  can::Frame out;
  unsigned id = 0;
  int id_len = 0;
  for (; hexval(*p) >= 0 && id_len < 9; ++p, ++id_len)
    id = id * 16u + static_cast<unsigned>(hexval(*p));
  if (id_len != 3 || *p != '#') return false;  // 11-bit ids only in this protocol
  ++p;
  out.id = id;
  if (*p == '#') {
    const int fl = hexval(p[1]);
    if (fl < 0) return false;
    out.flags = static_cast<std::uint8_t>(can::kFlagFd | ((fl & 1) ? can::kFlagBrs : 0) |
                                          ((fl & 2) ? can::kFlagEsi : 0));
    p += 2;
  } else if (*p == 'R') {
    return false;  // remote frames are not part of the protocol
  }
  int len = 0;
  const int max =
      out.isFd() ? static_cast<int>(can::kMaxFdLen) : static_cast<int>(can::kMaxClassicalLen);
  while (hexval(p[0]) >= 0) {
    if (hexval(p[1]) < 0 || len >= max) return false;
    out.data[len++] = static_cast<std::uint8_t>(hexval(p[0]) * 16 + hexval(p[1]));
    p += 2;
  }
  if (*p != '\0' && *p != '\n' && *p != '\r' && *p != ' ') return false;
  out.len = static_cast<std::uint8_t>(len);
  if (!can::isWellFormed(out)) return false;
  out.timestamp_ns = sec * 1000000000 + usec * 1000;
  f = out;
  return true;
}

}  // namespace gcmsc::hostsim
