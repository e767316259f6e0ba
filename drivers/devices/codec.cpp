#include "drivers/devices/codec.hpp"

#include <cmath>

#include "core/assert.hpp"

namespace gcmsc::can {

using protocol::Message;
using protocol::Signal;

// Little-endian (Intel) signals: bit i of the raw value is bit start_bit + i of the payload.
// The signal's bytes (at most 9 for 64 bits) are gathered into one word, shifted and masked once;
// the same bits as bit by bit. A signal within 4 bytes is read and written as one 32-bit word
// (the Cortex-M7's width; the word's other bits written back unchanged); a longer one is read as
// a 64-bit word where the 8 bytes from its first lie inside the kMaxFdLen-byte payload, and
// written byte by byte. The byte-wise shifts below compile to single loads and stores on a
// little-endian target.
namespace {
struct RawSpan {
  std::uint32_t first;   ///< first payload byte
  std::uint32_t off;     ///< bit offset in it
  std::uint32_t nbytes;  ///< bytes touched, 1..9
  std::uint64_t mask;    ///< bit_len low bits set
};
RawSpan spanOf(const Signal& s) {
  const std::uint32_t off = s.start_bit % 8u;
  const std::uint32_t len = s.bit_len;
  return RawSpan{s.start_bit / 8u, off, (off + len + 7u) / 8u,
                 len < 64u ? (std::uint64_t{1} << len) - 1u : ~std::uint64_t{0}};
}
std::uint64_t load8(const std::uint8_t* d) {
  return std::uint64_t{d[0]} | std::uint64_t{d[1]} << 8u | std::uint64_t{d[2]} << 16u |
         std::uint64_t{d[3]} << 24u | std::uint64_t{d[4]} << 32u | std::uint64_t{d[5]} << 40u |
         std::uint64_t{d[6]} << 48u | std::uint64_t{d[7]} << 56u;
}
std::uint32_t load4(const std::uint8_t* d) {
  return std::uint32_t{d[0]} | std::uint32_t{d[1]} << 8u | std::uint32_t{d[2]} << 16u |
         std::uint32_t{d[3]} << 24u;
}
void store4(std::uint8_t* d, std::uint32_t w) {
  for (std::uint32_t b = 0; b < 4u; ++b) d[b] = static_cast<std::uint8_t>(w >> (8u * b));
}
}  // namespace

std::uint64_t extractRaw(const std::uint8_t* data, const Signal& s) noexcept {
  if (s.bit_len == 0) return 0;
  const RawSpan r = spanOf(s);
  if (r.nbytes <= 4u && r.first + 4u <= kMaxFdLen) {
    return (load4(data + r.first) >> r.off) & static_cast<std::uint32_t>(r.mask);
  }
  std::uint64_t w = 0;
  if (r.first + 8u <= kMaxFdLen) {
    w = load8(data + r.first);
  } else {
    const std::uint32_t nb = r.nbytes < 8u ? r.nbytes : 8u;
    for (std::uint32_t b = 0; b < nb; ++b) w |= std::uint64_t{data[r.first + b]} << (8u * b);
  }
  std::uint64_t raw = w >> r.off;
  if (r.nbytes == 9u) raw |= std::uint64_t{data[r.first + 8u]} << (64u - r.off);  // off > 0
  return raw & r.mask;
}

void insertRaw(std::uint8_t* data, const Signal& s, std::uint64_t raw) noexcept {
  if (s.bit_len == 0) return;
  const RawSpan r = spanOf(s);
  const std::uint64_t m = r.mask << r.off;
  const std::uint64_t v = (raw & r.mask) << r.off;
  if (r.nbytes <= 4u && r.first + 4u <= kMaxFdLen) {
    const auto m4 = static_cast<std::uint32_t>(m);
    store4(data + r.first, (load4(data + r.first) & ~m4) | static_cast<std::uint32_t>(v));
  } else {
    const std::uint32_t nb = r.nbytes < 8u ? r.nbytes : 8u;
    for (std::uint32_t b = 0; b < nb; ++b) {
      const auto mb = static_cast<std::uint8_t>(m >> (8u * b));
      const auto vb = static_cast<std::uint8_t>(v >> (8u * b));
      data[r.first + b] = static_cast<std::uint8_t>((data[r.first + b] & ~mb) | vb);
    }
  }
  if (r.nbytes == 9u) {  // off > 0: the bits above 64 - off
    const auto mb = static_cast<std::uint8_t>(r.mask >> (64u - r.off));
    const auto vb = static_cast<std::uint8_t>((raw & r.mask) >> (64u - r.off));
    data[r.first + 8u] = static_cast<std::uint8_t>((data[r.first + 8u] & ~mb) | vb);
  }
}

namespace {

std::int64_t signExtend(std::uint64_t raw, std::uint32_t bits) {
  if (bits < 64u && ((raw >> (bits - 1u)) & 1u)) raw |= ~std::uint64_t{0} << bits;
  return static_cast<std::int64_t>(raw);
}

const Message& messageById(std::uint32_t id) {
  const Message* m = protocol::findMessage(id);
  GCMSC_ASSERT(m != nullptr);
  return *m;
}

void setHeader(Frame& f, const Message& m) {
  f.id = m.id;
  f.len = m.len;
  f.flags = m.fd ? static_cast<std::uint8_t>(kFlagFd | kFlagBrs) : std::uint8_t{0};
}

// Writes every value of a message in one go: all ranges are checked before any byte changes.
template <int N>
EncodeStatus encodeAll(const Message& m, const double (&values)[N], Frame& f) {
  GCMSC_ASSERT(N == m.n_signals);
  Frame tmp;  // zero
  setHeader(tmp, m);
  for (int i = 0; i < N; ++i) {
    if (setPhysical(tmp.data, m.signals[i], values[i]) != EncodeStatus::kOk)
      return EncodeStatus::kOutOfRange;
  }
  f = tmp;
  return EncodeStatus::kOk;
}

// std::ldexp(1.0, k) without the libm call for the usual k = 0..63 (exact either way).
double pow2(int k) {
  return k >= 0 && k < 64 ? static_cast<double>(std::uint64_t{1} << k) : std::ldexp(1.0, k);
}

DecodeStatus checkHeader(const Frame& f, const Message& m) {
  if (f.id != m.id) return DecodeStatus::kWrongId;
  if (f.isFd() != m.fd) return DecodeStatus::kWrongFormat;
  if (f.len != m.len) return DecodeStatus::kWrongLength;
  return DecodeStatus::kOk;
}

}  // namespace

namespace {

double physicalOf(std::uint64_t raw, const Signal& s) {
  const double v =
      s.is_signed ? static_cast<double>(signExtend(raw, s.bit_len)) : static_cast<double>(raw);
  return v * s.scale + s.offset;
}

// The largest signal count of any message (10: the hand controller TPDO).
constexpr std::uint8_t maxSignals() {
  std::uint8_t n = 0;
  for (const Message& m : protocol::kMessages) n = m.n_signals > n ? m.n_signals : n;
  return n;
}
constexpr std::uint8_t kMaxSignals = maxSignals();

// validate() that keeps what it read: each signal is extracted once into raw[i], and the
// decoders below take it from there instead of reading the payload a second time (same bits,
// same arithmetic).
DecodeStatus validateInto(const Frame& f, const Message& m, std::uint64_t (&raw)[kMaxSignals]) {
  const DecodeStatus h = checkHeader(f, m);
  if (h != DecodeStatus::kOk) return h;
  GCMSC_ASSERT(m.n_signals <= kMaxSignals);
  for (std::uint8_t i = 0; i < m.n_signals; ++i) {
    const Signal& s = m.signals[i];
    raw[i] = extractRaw(f.data, s);
    const double v = physicalOf(raw[i], s);
    if (v < s.min - 1e-9 * std::fabs(s.min) || v > s.max + 1e-9 * std::fabs(s.max))
      return DecodeStatus::kOutOfRange;
  }
  return DecodeStatus::kOk;
}

// validateInto() for a decoder of one kind of message: kWrongId for any other kind.
DecodeStatus validateKind(const Frame& f, const Message& m, protocol::Kind kind,
                          std::uint64_t (&raw)[kMaxSignals]) {
  if (m.kind != kind) return DecodeStatus::kWrongId;  // not this decoder's message
  return validateInto(f, m, raw);
}

// Raw and physical value of signal i (which the message must have) from validateInto's raw[].
std::uint64_t at(const Message& m, const std::uint64_t (&raw)[kMaxSignals], std::uint8_t i) {
  GCMSC_ASSERT(i < m.n_signals);
  return raw[i];
}
double phys(const Message& m, const std::uint64_t (&raw)[kMaxSignals], std::uint8_t i) {
  GCMSC_ASSERT(i < m.n_signals);
  return physicalOf(raw[i], m.signals[i]);
}

}  // namespace

double physical(const std::uint8_t* data, const Signal& s) noexcept {
  return physicalOf(extractRaw(data, s), s);
}

EncodeStatus setPhysical(std::uint8_t* data, const Signal& s, double value) noexcept {
  // NaN fails both comparisons' negations below.
  if (!(value >= s.min - 1e-12 * std::fabs(s.min) - 1e-12) ||
      !(value <= s.max + 1e-12 * std::fabs(s.max) + 1e-12)) {
    return EncodeStatus::kOutOfRange;
  }
  const double r = std::nearbyint((value - s.offset) / s.scale);
  const double lo = s.is_signed ? -pow2(s.bit_len - 1) : 0.0;
  const double hi = s.is_signed ? pow2(s.bit_len - 1) - 1.0 : pow2(s.bit_len) - 1.0;
  if (r < lo || r > hi) return EncodeStatus::kOutOfRange;
  const std::uint64_t raw = s.is_signed ? static_cast<std::uint64_t>(static_cast<std::int64_t>(r))
                                        : static_cast<std::uint64_t>(r);
  insertRaw(data, s, raw);
  return EncodeStatus::kOk;
}

void initFrame(Frame& f, const Message& m) noexcept {
  f = Frame{};
  setHeader(f, m);
}

DecodeStatus validate(const Frame& f, const Message& m) noexcept {
  std::uint64_t raw[kMaxSignals];
  return validateInto(f, m, raw);
}

DecodeStatus decodeSync(const Frame& f, std::uint8_t& counter) noexcept {
  const Message& m = messageById(protocol::kSyncId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  counter = static_cast<std::uint8_t>(at(m, raw, 0));
  return DecodeStatus::kOk;
}

DecodeStatus decodeHeartbeat(const Frame& f, const Message& m, std::uint8_t& state) noexcept {
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateKind(f, m, protocol::Kind::kHeartbeat, raw);
  if (st != DecodeStatus::kOk) return st;
  state = static_cast<std::uint8_t>(at(m, raw, 0));
  return DecodeStatus::kOk;
}

DecodeStatus decodeEmcy(const Frame& f, const Message& m, Emcy& out) noexcept {
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateKind(f, m, protocol::Kind::kEmcy, raw);
  if (st != DecodeStatus::kOk) return st;
  out.error_code = static_cast<std::uint16_t>(at(m, raw, 0));
  out.error_register = static_cast<std::uint8_t>(at(m, raw, 1));
  out.vendor_code = static_cast<std::uint8_t>(at(m, raw, 2));
  out.vendor_detail = static_cast<std::uint32_t>(at(m, raw, 3));
  return DecodeStatus::kOk;
}

DecodeStatus decodeEncoder(const Frame& f, const Message& m, EncoderSample& out) noexcept {
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateKind(f, m, protocol::Kind::kEncoderTpdo, raw);
  if (st != DecodeStatus::kOk) return st;
  if (at(m, raw, 2) == 0u || at(m, raw, 4) != 0u) return DecodeStatus::kInvalid;
  EncoderSample s;
  s.angle_rad = phys(m, raw, 0);
  s.velocity_rad_s = phys(m, raw, 1);
  s.warning = at(m, raw, 3) != 0u;
  s.sync_counter = static_cast<std::uint8_t>(at(m, raw, 5));
  s.t_ns = f.timestamp_ns;
  out = s;
  return DecodeStatus::kOk;
}

DecodeStatus decodeAmpStatus(const Frame& f, const Message& m, AmplifierStatus& out) noexcept {
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateKind(f, m, protocol::Kind::kAmpTpdo, raw);
  if (st != DecodeStatus::kOk) return st;
  AmplifierStatus s;
  s.statusword = static_cast<std::uint16_t>(at(m, raw, 0));
  s.torque_nm = phys(m, raw, 1);
  s.current_a = phys(m, raw, 2);
  s.mode = static_cast<std::int8_t>(phys(m, raw, 3));
  s.sync_counter = static_cast<std::uint8_t>(at(m, raw, 4));
  s.t_ns = f.timestamp_ns;
  out = s;
  return DecodeStatus::kOk;
}

DecodeStatus decodeAmpCommand(const Frame& f, const Message& m, AmplifierCommand& out) noexcept {
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateKind(f, m, protocol::Kind::kAmpRpdo, raw);
  if (st != DecodeStatus::kOk) return st;
  AmplifierCommand c;
  c.controlword = static_cast<std::uint16_t>(at(m, raw, 0));
  c.torque_nm = phys(m, raw, 1);
  c.mode = static_cast<std::int8_t>(phys(m, raw, 2));
  c.sync_counter = static_cast<std::uint8_t>(at(m, raw, 3));
  out = c;
  return DecodeStatus::kOk;
}

DecodeStatus decodeForce(const Frame& f, ForceRaw& out) noexcept {
  const Message& m = messageById(protocol::kForceTpdoId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  if (at(m, raw, 7) != 0u) return DecodeStatus::kInvalid;
  ForceRaw s;
  for (std::uint8_t i = 0; i < 6; ++i) s.gauges[i] = static_cast<std::int16_t>(phys(m, raw, i));
  s.saturation = static_cast<std::uint8_t>(at(m, raw, 6));
  s.error = at(m, raw, 7) != 0u;
  s.sync_counter = static_cast<std::uint8_t>(at(m, raw, 8));
  s.t_ns = f.timestamp_ns;
  out = s;
  return DecodeStatus::kOk;
}

DecodeStatus decodeHand(const Frame& f, HandSample& out) noexcept {
  const Message& m = messageById(protocol::kHandTpdoId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  if (at(m, raw, 8) != 0u) return DecodeStatus::kInvalid;
  HandSample s;
  for (std::uint8_t i = 0; i < 6; ++i) s.angles_rad[i] = phys(m, raw, i);
  s.dead_man = at(m, raw, 6) != 0u;
  s.buttons = static_cast<std::uint8_t>(at(m, raw, 7));
  s.error = at(m, raw, 8) != 0u;
  s.sync_counter = static_cast<std::uint8_t>(at(m, raw, 9));
  s.t_ns = f.timestamp_ns;
  out = s;
  return DecodeStatus::kOk;
}

DecodeStatus decodeHandCommand(const Frame& f, HandCommand& out) noexcept {
  const Message& m = messageById(protocol::kHandRpdoId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  HandCommand c;
  for (std::uint8_t i = 0; i < 6; ++i) c.torques_nm[i] = phys(m, raw, i);
  c.enable = at(m, raw, 6) != 0u;
  c.sync_counter = static_cast<std::uint8_t>(at(m, raw, 7));
  out = c;
  return DecodeStatus::kOk;
}

DecodeStatus decodeGripper(const Frame& f, GripperStatus& out) noexcept {
  const Message& m = messageById(protocol::kGripperTpdoId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  GripperStatus s;
  s.width_m = phys(m, raw, 0);
  s.finger_force_n = phys(m, raw, 1);
  s.state = static_cast<std::uint8_t>(at(m, raw, 2));
  s.error = at(m, raw, 3) != 0u;
  s.sync_counter = static_cast<std::uint8_t>(at(m, raw, 4));
  s.t_ns = f.timestamp_ns;
  out = s;
  return DecodeStatus::kOk;
}

DecodeStatus decodeGripperCommand(const Frame& f, GripperCommand& out) noexcept {
  const Message& m = messageById(protocol::kGripperRpdoId);
  std::uint64_t raw[kMaxSignals];
  const DecodeStatus st = validateInto(f, m, raw);
  if (st != DecodeStatus::kOk) return st;
  GripperCommand c;
  c.mode = static_cast<std::uint8_t>(at(m, raw, 0));
  c.fault_reset = at(m, raw, 1) != 0u;
  c.target_width_m = phys(m, raw, 2);
  c.force_limit_n = phys(m, raw, 3);
  c.speed_m_s = phys(m, raw, 4);
  c.sync_counter = static_cast<std::uint8_t>(at(m, raw, 5));
  out = c;
  return DecodeStatus::kOk;
}

EncodeStatus encodeSync(std::uint8_t counter, Frame& f) noexcept {
  const double v[1] = {static_cast<double>(counter)};
  return encodeAll(messageById(protocol::kSyncId), v, f);
}

EncodeStatus encodeHeartbeat(std::uint32_t node, std::uint8_t state, Frame& f) noexcept {
  const double v[1] = {static_cast<double>(state)};
  return encodeAll(messageById(protocol::heartbeatId(node)), v, f);
}

EncodeStatus encodeEmcy(std::uint32_t node, const Emcy& e, Frame& f) noexcept {
  const double v[4] = {static_cast<double>(e.error_code), static_cast<double>(e.error_register),
                       static_cast<double>(e.vendor_code), static_cast<double>(e.vendor_detail)};
  return encodeAll(messageById(protocol::emcyId(node)), v, f);
}

EncodeStatus encodeEncoder(int joint, const EncoderSample& s, bool valid, Frame& f) noexcept {
  const double v[6] = {s.angle_rad,
                       s.velocity_rad_s,
                       valid ? 1.0 : 0.0,
                       s.warning ? 1.0 : 0.0,
                       0.0,
                       static_cast<double>(s.sync_counter)};
  return encodeAll(messageById(protocol::encoderTpdoId(joint)), v, f);
}

EncodeStatus encodeAmpStatus(int joint, const AmplifierStatus& s, Frame& f) noexcept {
  const double v[5] = {static_cast<double>(s.statusword), s.torque_nm, s.current_a,
                       static_cast<double>(s.mode), static_cast<double>(s.sync_counter)};
  return encodeAll(messageById(protocol::amplifierTpdoId(joint)), v, f);
}

EncodeStatus encodeAmpCommand(int joint, const AmplifierCommand& c, Frame& f) noexcept {
  const double v[4] = {static_cast<double>(c.controlword), c.torque_nm, static_cast<double>(c.mode),
                       static_cast<double>(c.sync_counter)};
  return encodeAll(messageById(protocol::amplifierRpdoId(joint)), v, f);
}

EncodeStatus encodeForce(const ForceRaw& s, Frame& f) noexcept {
  double v[9] = {};
  for (int i = 0; i < 6; ++i) v[i] = static_cast<double>(s.gauges[i]);
  v[6] = static_cast<double>(s.saturation & 0x3Fu);
  v[7] = s.error ? 1.0 : 0.0;
  v[8] = static_cast<double>(s.sync_counter);
  return encodeAll(messageById(protocol::kForceTpdoId), v, f);
}

EncodeStatus encodeHand(const HandSample& s, Frame& f) noexcept {
  double v[10] = {};
  for (int i = 0; i < 6; ++i) v[i] = s.angles_rad[i];
  v[6] = s.dead_man ? 1.0 : 0.0;
  v[7] = static_cast<double>(s.buttons & 0x7Fu);
  v[8] = s.error ? 1.0 : 0.0;
  v[9] = static_cast<double>(s.sync_counter);
  return encodeAll(messageById(protocol::kHandTpdoId), v, f);
}

EncodeStatus encodeHandCommand(const HandCommand& c, Frame& f) noexcept {
  double v[8] = {};
  for (int i = 0; i < 6; ++i) v[i] = c.torques_nm[i];
  v[6] = c.enable ? 1.0 : 0.0;
  v[7] = static_cast<double>(c.sync_counter);
  return encodeAll(messageById(protocol::kHandRpdoId), v, f);
}

EncodeStatus encodeGripper(const GripperStatus& s, Frame& f) noexcept {
  const double v[5] = {s.width_m, s.finger_force_n, static_cast<double>(s.state),
                       s.error ? 1.0 : 0.0, static_cast<double>(s.sync_counter)};
  return encodeAll(messageById(protocol::kGripperTpdoId), v, f);
}

EncodeStatus encodeGripperCommand(const GripperCommand& c, Frame& f) noexcept {
  const double v[6] = {static_cast<double>(c.mode),
                       c.fault_reset ? 1.0 : 0.0,
                       c.target_width_m,
                       c.force_limit_n,
                       c.speed_m_s,
                       static_cast<double>(c.sync_counter)};
  return encodeAll(messageById(protocol::kGripperRpdoId), v, f);
}

}  // namespace gcmsc::can
