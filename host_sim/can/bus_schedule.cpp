#include "host_sim/can/bus_schedule.hpp"

namespace gcmsc::hostsim {

namespace p = can::protocol;
using p::Kind;

namespace {
constexpr can::timing::Bitrates kFdRates{p::kNominalBitrate, p::kDataBitrate};
constexpr can::timing::Bitrates kClassicalRates{1000000, 1000000};

bool isCyclicTpdo(Kind k) {
  return k == Kind::kEncoderTpdo || k == Kind::kAmpTpdo || k == Kind::kForceTpdo ||
         k == Kind::kHandTpdo || k == Kind::kGripperTpdo;
}
bool isRpdo(Kind k) {
  return k == Kind::kAmpRpdo || k == Kind::kHandRpdo || k == Kind::kGripperRpdo;
}
}  // namespace

std::int64_t messageNs(const p::Message& m, bool fd_bus, can::timing::Bitrates r,
                       int* frames) noexcept {
  if (fd_bus) {
    if (frames != nullptr) *frames = 1;
    return can::timing::frameNs(can::dlcToLen(can::lenToDlc(m.len)), m.fd, m.fd, r);
  }
  const int n = (m.len + 7) / 8 > 0 ? (m.len + 7) / 8 : 1;
  std::int64_t total = 0;
  for (int i = 0; i < n; ++i) {
    const int bytes = i + 1 < n ? 8 : m.len - 8 * (n - 1);
    total += can::timing::frameNs(static_cast<std::uint32_t>(bytes), false, false, r);
  }
  if (frames != nullptr) *frames = n;
  return total;
}

int busOf(LayoutKind k, const p::Message& m) noexcept {
  switch (k) {
    case LayoutKind::kChosen:
      return p::busOf(m);
    case LayoutKind::kSingleFd:
      return (m.kind == Kind::kSync || (m.kind == Kind::kHeartbeat && m.sender[0] == 'M')) ? -1 : 0;
    case LayoutKind::kClassicalTwoJoints: {
      const int b = p::busOf(m);
      if (b < 0) return -1;
      if (m.axis >= 0 && b != 2) return m.axis / 2;  // joints 1-2, 3-4, 5-6
      return 3;                                      // F/T and hand controller
    }
  }
  return 0;
}

double LayoutFigures::worstLoad() const noexcept {
  double w = 0;
  for (int b = 0; b < buses; ++b) w = bus[b].load_worst > w ? bus[b].load_worst : w;
  return w;
}

bool LayoutFigures::meetsBudget() const noexcept {
  for (int b = 0; b < buses; ++b) {
    if (bus[b].sensor_phase_worst_ns > kSensorDeadlineNs) return false;
    if (kCommandReleaseNs + bus[b].command_phase_worst_ns > std::int64_t{p::kCyclePeriodUs} * 1000)
      return false;
  }
  return true;
}

LayoutFigures analyse(LayoutKind k) noexcept {
  LayoutFigures lf{};
  lf.kind = k;
  const bool fd = k != LayoutKind::kClassicalTwoJoints;
  switch (k) {
    case LayoutKind::kChosen:
      lf.name = "chosen: 3 x CAN FD 1/5 Mbit/s";
      lf.buses = p::kBusCount;
      break;
    case LayoutKind::kSingleFd:
      lf.name = "alternative: 1 x CAN FD 1/5 Mbit/s";
      lf.buses = 1;
      break;
    case LayoutKind::kClassicalTwoJoints:
      lf.name = "alternative: 4 x classical CAN 1 Mbit/s (2 joints/bus)";
      lf.buses = 4;
      break;
  }
  const double period_ns = static_cast<double>(p::kCyclePeriodUs) * 1000.0;
  for (int b = 0; b < lf.buses; ++b) {
    BusFigures& bf = lf.bus[b];
    bf.fd = fd;
    bf.rates = fd ? kFdRates : kClassicalRates;
    double load_cyclic = 0, load_sporadic = 0;
    std::int64_t emcy_sum = 0;
    std::uint32_t lowest_tpdo_id = 0;  // for blocking and EMCY priority
    for (const auto& m : p::kMessages) {
      const int mb = busOf(k, m);
      if (mb != b && mb != -1) continue;
      int frames = 0;
      const std::int64_t c = messageNs(m, fd, bf.rates, &frames);
      if (c > bf.longest_frame_ns) bf.longest_frame_ns = c;
      if (m.kind == Kind::kHeartbeat && m.sender[0] != 'M') ++bf.nodes;
      if (m.period_us != 0) {
        load_cyclic += static_cast<double>(c) / (static_cast<double>(m.period_us) * 1000.0);
      } else {
        load_sporadic +=
            static_cast<double>(c) / (static_cast<double>(m.min_interarrival_us) * 1000.0);
        emcy_sum += c;
      }
      if (m.period_us == p::kCyclePeriodUs) {
        bf.cyclic_ns_per_cycle += c;
        bf.frames_per_cycle += frames;
        if (m.kind == Kind::kSync || isCyclicTpdo(m.kind)) bf.sensor_phase_nominal_ns += c;
        if (isRpdo(m.kind)) bf.command_phase_nominal_ns += c;
        if (isCyclicTpdo(m.kind) && m.id > lowest_tpdo_id) lowest_tpdo_id = m.id;
      }
    }
    (void)lowest_tpdo_id;  // every EMCY id (0x09x..0x0Cx) is below every TPDO id: all interfere
    bf.load_cyclic = load_cyclic;
    bf.load_worst = load_cyclic + load_sporadic;
    // A frame already on the wire when the phase starts blocks it once (non-preemptive).
    bf.sensor_phase_worst_ns = bf.longest_frame_ns + bf.sensor_phase_nominal_ns;
    bf.command_phase_worst_ns = bf.longest_frame_ns + bf.command_phase_nominal_ns;
    bf.sensor_phase_emcy_ns = bf.sensor_phase_worst_ns + emcy_sum;
    bf.command_phase_emcy_ns = bf.command_phase_worst_ns + emcy_sum;
  }
  (void)period_ns;
  return lf;
}

}  // namespace gcmsc::hostsim
