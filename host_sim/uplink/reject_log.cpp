// Rate-limited log of rejected datagrams (reject_log.hpp).
#include "host_sim/uplink/reject_log.hpp"

#include <cstdio>

namespace gcmsc::uplink::host {

namespace {
std::string stamp(double now) {
  char b[32];
  std::snprintf(b, sizeof b, "[%8.2f s] ", now);
  return b;
}
}  // namespace

std::string RejectLog::add(double now, DecodeStatus s, const std::string& from) {
  ++total_;
  if (n_pending_ == 0 && now - last_line_ >= period_) {
    last_line_ = now;
    ++lines_;
    return stamp(now) + "rejected datagram from " + from + ": " + toString(s);
  }
  ++pending_[static_cast<std::size_t>(s)];
  ++n_pending_;
  last_from_ = from;
  return due(now);
}

std::string RejectLog::due(double now, bool force) {
  if (n_pending_ == 0 || (!force && now - last_line_ < period_)) return "";
  std::string line = stamp(now) + "rejected " + std::to_string(n_pending_) + " more datagram" +
                     (n_pending_ == 1 ? "" : "s") + " since the last line:";
  const char* sep = " ";
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (pending_[i] == 0) continue;
    line += sep + std::string(toString(static_cast<DecodeStatus>(i))) + " " +
            std::to_string(pending_[i]);
    sep = ", ";
  }
  line += " (the last from " + last_from_ + ")";
  pending_.fill(0);
  n_pending_ = 0;
  last_line_ = now;
  ++lines_;
  return line;
}

}  // namespace gcmsc::uplink::host
