// gcmsc-canreplay: feeds a candump log (candump -L, or gcmsc-sim --can-log) through the GCMSC
// drivers in listen-only mode: every SYNC on can0 opens a cycle, the frames of all buses go to
// the CanMaster, and the CanSupervisor judges each cycle as the executive would.
//   gcmsc-canreplay LOG [--quiet]
// Prints per-cycle faults (unless --quiet), then totals. Exit 0 if the log parsed, 1 on bad
// input (unreadable file, malformed line: reported with its line number), 2 on usage errors.
#include <cstdio>
#include <cstring>

#include "drivers/devices/can_master.hpp"
#include "host_sim/can/candump_log.hpp"
#include "drivers/emu/devices.hpp"

using namespace gcmsc;

namespace {

// A bus port holding one frame: the replay pushes, the master's poll() takes it.
class ReplayPort final : public can::Bus {
 public:
  void push(const can::Frame& f) {
    frame_ = f;
    full_ = true;
  }
  can::SendStatus send(const can::Frame&) noexcept override {
    return can::SendStatus::kOk;
  }  // listen-only
  can::RecvStatus receive(can::Frame& f) noexcept override {
    if (!full_) return can::RecvStatus::kNoFrame;
    f = frame_;
    full_ = false;
    ++counters_.rx_frames;
    return can::RecvStatus::kFrame;
  }
  can::BusState state() const noexcept override { return can::BusState::kErrorActive; }
  const can::BusCounters& counters() const noexcept override { return counters_; }
  can::RestartStatus restart() noexcept override { return can::RestartStatus::kNotBusOff; }
  bool fdEnabled() const noexcept override { return true; }

 private:
  can::Frame frame_;
  bool full_ = false;
  can::BusCounters counters_;
};

}  // namespace

int main(int argc, char** argv) {
  const char* path = nullptr;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if (path == nullptr && argv[i][0] != '-') {
      path = argv[i];
    } else {
      std::fprintf(stderr,
                   "gcmsc-canreplay: unknown argument '%s'\nusage: gcmsc-canreplay LOG [--quiet]\n",
                   argv[i]);
      return 2;
    }
  }
  if (path == nullptr) {
    std::fprintf(stderr, "usage: gcmsc-canreplay LOG [--quiet]\n");
    return 2;
  }
  std::FILE* in = std::fopen(path, "r");
  if (in == nullptr) {
    std::fprintf(stderr, "gcmsc-canreplay: cannot open '%s'\n", path);
    return 1;
  }
  static ReplayPort ports[can::protocol::kBusCount];
  can::Bus* buses[can::protocol::kBusCount] = {&ports[0], &ports[1], &ports[2]};
  static can::CanMaster master(buses, hostsim::exampleForceCalibration(), 0);
  can::CanSupervisor sup;
  char line[512];
  long lineno = 0, frames = 0, cycles = 0, faulty = 0, master_frames = 0;
  bool in_cycle = false;
  std::int64_t last_t = 0;
  const auto closeCycle = [&](std::int64_t t) {
    const can::FaultSet f = sup.check(master, t);
    if (f.any()) {
      ++faulty;
      if (!quiet)
        std::printf("cycle %ld (SYNC %u): faults 0x%04X enc_stale 0x%02X amp_fault 0x%02X\n",
                    cycles, master.syncCounter(), f.bits, f.encoder_stale, f.amplifier_fault);
    }
  };
  while (std::fgets(line, sizeof line, in) != nullptr) {
    ++lineno;
    if (line[0] == '\n' || line[0] == '#') continue;
    can::Frame f;
    int bus = 0;
    if (!hostsim::parseCandumpLine(line, f, bus)) {
      std::fprintf(stderr, "gcmsc-canreplay: %s:%ld: not a candump log line: %s", path, lineno,
                   line);
      std::fclose(in);
      return 1;
    }
    if (bus < 0 || bus >= can::protocol::kBusCount) {
      std::fprintf(stderr, "gcmsc-canreplay: %s:%ld: bus %d outside the layout (0..%d)\n", path,
                   lineno, bus, can::protocol::kBusCount - 1);
      std::fclose(in);
      return 1;
    }
    ++frames;
    last_t = f.timestamp_ns;
    std::uint8_t k = 0;
    if (f.id == can::protocol::kSyncId) {
      if (bus == 0 && can::decodeSync(f, k) == can::DecodeStatus::kOk) {
        if (in_cycle) closeCycle(f.timestamp_ns);
        master.observeSync(k);
        in_cycle = true;
        ++cycles;
      }
      continue;  // the master never consumes SYNC
    }
    const can::protocol::Message* m = can::protocol::findMessage(f.id);
    if (m != nullptr && std::strcmp(m->sender, "Master") == 0) {
      ++master_frames;  // the controller's own RPDOs and heartbeat: not consumed by it
      continue;
    }
    ports[bus].push(f);
    master.poll(f.timestamp_ns);
  }
  std::fclose(in);
  if (in_cycle) closeCycle(last_t);
  const auto& c = master.counters();
  std::printf("replayed %ld frames (%ld sent by the master), %ld cycles, %ld cycles with faults\n",
              frames, master_frames, cycles, faulty);
  std::printf(
      "rx: accepted %u unknown_id %u wrong_length %u wrong_format %u out_of_range %u invalid %u "
      "stale %u duplicate %u wrong_bus %u\n",
      c.accepted, c.unknown_id, c.wrong_length, c.wrong_format, c.out_of_range, c.invalid, c.stale,
      c.duplicate, c.wrong_bus);
  return 0;
}
