// Link emulation (see link_emu.hpp).
#include "host_sim/linkemu/link_emu.hpp"

#include <cmath>
#include <limits>

namespace gcmsc::linkemu {

bool impairs(const LinkEmuConfig& c) {
  return c.delay > 0 || c.jitter > 0 || c.loss > 0 || c.dup > 0 || c.reorder > 0 || c.corrupt > 0 ||
         c.outage_length > 0;
}

std::string check(const LinkEmuConfig& c) {
  auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(c.delay) || c.delay < 0) return "delay must be a finite number of seconds >= 0";
  if (bad(c.jitter) || c.jitter < 0) return "jitter must be a finite number of seconds >= 0";
  if (bad(c.reorder_hold) || c.reorder_hold < 0) return "reorder hold must be >= 0 s";
  if (bad(c.outage_start) || c.outage_start < 0) return "outage start must be >= 0 s";
  if (bad(c.outage_length) || c.outage_length < 0) return "outage length must be >= 0 s";
  const std::pair<const char*, double> probs[] = {
      {"loss", c.loss}, {"dup", c.dup}, {"reorder", c.reorder}, {"corrupt", c.corrupt}};
  for (const auto& [name, p] : probs) {
    if (bad(p) || p < 0 || p > 1) return std::string(name) + " must be a probability in [0, 1]";
  }
  return "";
}

LinkEmu::LinkEmu(const LinkEmuConfig& c) : c_(c), rng_(c.seed) {}

double LinkEmu::latency() {
  double d = c_.delay + (2.0 * u_(rng_) - 1.0) * c_.jitter;
  if (u_(rng_) < c_.reorder) {
    d += u_(rng_) * c_.reorder_hold;
    ++n_.reordered;
  }
  return d < 0 ? 0 : d;
}

void LinkEmu::enqueue(double now, std::vector<std::uint8_t> bytes) {
  if (!bytes.empty() && u_(rng_) < c_.corrupt) {
    const std::size_t bit = static_cast<std::size_t>(u_(rng_) * 8.0 * double(bytes.size()));
    bytes[std::min(bit / 8, bytes.size() - 1)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    ++n_.corrupted;
  }
  q_.push(Item{now + latency(), order_++, std::move(bytes)});
}

void LinkEmu::push(double now, const std::uint8_t* data, std::size_t len) {
  ++n_.pushed;
  if (c_.outage_length > 0 && now >= c_.outage_start && now < c_.outage_start + c_.outage_length) {
    ++n_.dropped;
    ++n_.outage;
    return;
  }
  if (u_(rng_) < c_.loss) {
    ++n_.dropped;
    return;
  }
  std::vector<std::uint8_t> b(data, data + len);
  if (u_(rng_) < c_.dup) {
    ++n_.duplicated;
    enqueue(now, b);
  }
  enqueue(now, std::move(b));
}

bool LinkEmu::pop(double now, std::vector<std::uint8_t>& out) {
  if (q_.empty() || q_.top().due > now) return false;
  out = q_.top().bytes;
  q_.pop();
  ++n_.delivered;
  return true;
}

double LinkEmu::nextDue() const {
  return q_.empty() ? std::numeric_limits<double>::infinity() : q_.top().due;
}

}  // namespace gcmsc::linkemu
