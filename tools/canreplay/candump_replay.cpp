// The candump log reader of gcmsc-canreplay (candump_replay.hpp).
#include "tools/canreplay/candump_replay.hpp"

#include <cstring>

#include "drivers/emu/devices.hpp"
#include "host_sim/can/candump_log.hpp"

namespace gcmsc::canreplay {

can::RecvStatus ReplayPort::receive(can::Frame& f) noexcept {
  if (!full_) return can::RecvStatus::kNoFrame;
  f = frame_;
  full_ = false;
  ++counters_.rx_frames;
  return can::RecvStatus::kFrame;
}

CandumpReplay::CandumpReplay(std::FILE* faults)
    : faults_(faults),
      buses_{&ports_[0], &ports_[1], &ports_[2]},
      master_(buses_, hostsim::exampleForceCalibration(), 0) {}

void CandumpReplay::closeCycle(std::int64_t t) {
  const can::FaultSet f = sup_.check(master_, t);
  if (!f.any()) return;
  ++t_.faulty;
  if (faults_ != nullptr)
    std::fprintf(faults_, "cycle %ld (SYNC %u): faults 0x%04X enc_stale 0x%02X amp_fault 0x%02X\n",
                 t_.cycles, master_.syncCounter(), f.bits, f.encoder_stale, f.amplifier_fault);
}

bool CandumpReplay::feed(const char* line, const char* name, char* err, int err_size) {
  const long lineno = t_.lines + 1;
  if (line[0] == '\n' || line[0] == '\0' || line[0] == '#') {
    t_.lines = lineno;
    return true;
  }
  can::Frame f;
  int bus = 0;
  if (!hostsim::parseCandumpLine(line, f, bus)) {
    const std::size_t n = std::strcspn(line, "\n");
    std::snprintf(err, static_cast<std::size_t>(err_size), "%s:%ld: not a candump log line: %.*s",
                  name, lineno, static_cast<int>(n > 200 ? 200 : n), line);
    return false;
  }
  if (bus < 0 || bus >= can::protocol::kBusCount) {
    std::snprintf(err, static_cast<std::size_t>(err_size),
                  "%s:%ld: bus %d outside the layout (0..%d)", name, lineno, bus,
                  can::protocol::kBusCount - 1);
    return false;
  }
  t_.lines = lineno;
  ++t_.frames;
  last_t_ = f.timestamp_ns;
  std::uint8_t k = 0;
  if (f.id == can::protocol::kSyncId) {
    if (bus == 0 && can::decodeSync(f, k) == can::DecodeStatus::kOk) {
      if (in_cycle_) closeCycle(f.timestamp_ns);
      master_.observeSync(k);
      in_cycle_ = true;
      ++t_.cycles;
    }
    return true;  // the master never consumes SYNC
  }
  const can::protocol::Message* m = can::protocol::findMessage(f.id);
  if (m != nullptr && std::strcmp(m->sender, "Master") == 0) {
    ++t_.master_frames;  // the controller's own RPDOs and heartbeat: not consumed by it
    return true;
  }
  ports_[bus].push(f);
  ++t_.polled;
  master_.poll(f.timestamp_ns);
  return true;
}

void CandumpReplay::finish() {
  if (in_cycle_) closeCycle(last_t_);
  in_cycle_ = false;
}

}  // namespace gcmsc::canreplay
