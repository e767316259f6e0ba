// Payload codecs of the uplink (see messages.hpp and docs/uplink.md).
#include "core/uplink/messages.hpp"

namespace gcmsc::uplink {
namespace {

// One field order for both directions: visit() is instantiated with a writer and a reader,
// so the encoder and the decoder cannot drift apart.
struct Out {
  ByteWriter& w;
  void d(double v) { w.f64(v); }
  void b(bool v) { w.u8(v ? 1 : 0); }
  void u8(std::uint8_t v) { w.u8(v); }
  template <class E>
  void e(E v) {
    w.u8(static_cast<std::uint8_t>(v));
  }
  template <int N>
  void v(const Eigen::Matrix<double, N, 1>& x) {
    for (int i = 0; i < N; ++i) w.f64(x(i));
  }
  void t(const Transform& x) {
    // 3x3 rotation column-major, then the translation: 12 binary64 values.
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) w.f64(x.linear()(r, c));
    for (int r = 0; r < 3; ++r) w.f64(x.translation()(r));
  }
  void sel(const SelVect& s) {
    std::uint8_t bits = 0;
    for (std::size_t i = 0; i < 6; ++i)
      if (s[i]) bits = static_cast<std::uint8_t>(bits | (1u << i));
    w.u8(bits);
  }
};

struct In {
  ByteReader& r;
  void d(double& v) { v = r.f64(); }
  void b(bool& v) { v = r.boolean(); }
  void u8(std::uint8_t& v) { v = r.u8(); }
  template <class E>
  void e(E& v) {
    // Any byte is representable (fixed underlying type); validate() rejects unknown values.
    v = static_cast<E>(r.u8());
  }
  template <int N>
  void v(Eigen::Matrix<double, N, 1>& x) {
    for (int i = 0; i < N; ++i) x(i) = r.f64();
  }
  void t(Transform& x) {
    x = Transform::Identity();
    for (int c = 0; c < 3; ++c)
      for (int rr = 0; rr < 3; ++rr) x.linear()(rr, c) = r.f64();
    for (int rr = 0; rr < 3; ++rr) x.translation()(rr) = r.f64();
  }
  void sel(SelVect& s) {
    const std::uint8_t bits = r.u8();
    if (bits & 0xC0u) r.fail();  // two reserved bits
    for (std::size_t i = 0; i < 6; ++i) s[i] = ((bits >> i) & 1u) != 0;
  }
};

// The parameter set in params.hpp declaration order, a few parameter groups per visitor.
template <class IO, class P>
void visitSystemTrajectory(IO& io, P& p) {
  auto& s = p.system;
  io.t(s.trBase);
  io.d(s.cartesianPeriod);
  io.t(s.trTool);
  io.t(s.trSensor);
  io.d(s.maxSensorAge);
  auto& tr = p.trajectory;
  io.t(tr.trNom);
  io.t(tr.trTnDest);
  io.b(tr.destIsRelative);
  io.e(tr.timeVelSel);
  io.d(tr.timeVelVal);
  io.d(tr.timeVelAngVal);
  io.d(tr.accTime);
  auto& fu = p.fusion;
  io.b(fu.trajectory);
  io.b(fu.force);
  io.b(fu.dither);
  io.b(fu.teleop);
  io.b(fu.jointSensor);
  io.b(fu.springs);
}

template <class IO, class P>
void visitForceDither(IO& io, P& p) {
  auto& f = p.force;
  io.d(f.massProp.mass);
  io.v(f.massProp.com);
  io.t(f.trSense);
  io.t(f.trForce);
  io.v(f.deadZone);
  io.sel(f.selVectFc);
  io.v(f.forceSetpoints);
  io.v(f.forceGains);
  io.v(f.maxForceVel);
  auto& di = p.dither;
  io.t(di.trDither);
  io.v(di.ditherMag);
  io.v(di.ditherPeriod);
  io.e(di.ditherWave);
}

template <class IO, class P>
void visitTeleopJointSprings(IO& io, P& p) {
  auto& te = p.teleop;
  io.e(te.teleMode);
  io.t(te.trTeleop);
  io.t(te.trCamera);
  io.sel(te.selVectTp);
  io.v(te.teleGains);
  io.v(te.maxTelVel);
  io.b(te.forceReflection);
  io.v(te.reflectGains);
  io.v(te.maxReflectTorque);
  auto& js = p.jointSensor;
  io.v(js.jointSensorGain);
  io.v(js.jointSensorZone);
  io.v(js.maxJointSensorVel);
  io.b(js.singularities);
  auto& sp = p.springs;
  io.sel(sp.selVectSp);
  io.v(sp.springGains);
  io.v(sp.maxSpringVel);
}

template <class IO, class P>
void visitMonitor(IO& io, P& p) {
  auto& m = p.monitor;
  io.b(m.posMonitor);
  io.d(m.posThreshold);
  io.b(m.orientMonitor);
  io.d(m.orientThreshold);
  io.b(m.forceMonitor);
  io.d(m.forceThreshold);
  io.b(m.torqueMonitor);
  io.d(m.torqueThreshold);
  io.b(m.jSafetyMonitor);
  io.v(m.jSafetyLimit);
  io.u8(m.select);
  io.d(m.endTime);
  io.d(m.testTime);
  io.d(m.endTransErr);
  io.d(m.endAngErr);
  io.d(m.endTransVel);
  io.d(m.endAngVel);
  io.d(m.endForceErr);
  io.d(m.endTorqueErr);
  io.d(m.endForceVel);
  io.d(m.endTorqueVel);
}

template <class IO, class P>
void visit(IO& io, P& p) {
  visitSystemTrajectory(io, p);
  visitForceDither(io, p);
  visitTeleopJointSprings(io, p);
  visitMonitor(io, p);
}

template <class IO, class B>
void visitBlock(IO& io, B& s) {
  io.e(s.segment);
  io.e(s.result);
  io.e(s.nearest_monitor);
  io.u8(s.conditions_met);
  io.b(s.window_full);
}

void writeBlock(ByteWriter& w, const StatusBlock& s) {
  Out o{w};
  visitBlock(o, s);
  w.u32(s.cycle);
  w.f64(s.time);
  w.f64(s.segment_time);
  w.f64(s.nearest_ratio);
  o.t(s.trDel);
  o.t(s.trTn);
  o.v(s.contact_force);
  o.v(s.q);
  o.v(s.q_cmd);
}

bool readBlock(ByteReader& r, StatusBlock& s) {
  In in{r};
  visitBlock(in, s);
  if (!enumDeclared(s.segment) || !enumDeclared(s.result) || !enumDeclared(s.nearest_monitor)) {
    r.fail();
  }
  s.cycle = r.u32();
  s.time = r.f64();
  s.segment_time = r.f64();
  s.nearest_ratio = r.f64();
  in.t(s.trDel);
  in.t(s.trTn);
  in.v(s.contact_force);
  in.v(s.q);
  in.v(s.q_cmd);
  return r.ok();
}

void writeError(ByteWriter& w, const ValidationError& e) {
  w.u8(static_cast<std::uint8_t>(e.field));
  w.u8(static_cast<std::uint8_t>(e.reason));
  w.i8(static_cast<std::int8_t>(e.index));
}

void readError(ByteReader& r, ValidationError& e) {
  const std::uint8_t f = r.u8();
  const std::uint8_t re = r.u8();
  const std::int8_t idx = r.i8();
  if (!enumDeclared<ParamField>(f) || !enumDeclared<ParamReason>(re) || idx < -1 || idx > 5) {
    r.fail();
    return;
  }
  e.field = static_cast<ParamField>(f);
  e.reason = static_cast<ParamReason>(re);
  e.index = idx;
}

/// The payload is exactly `size` bytes and of one of the given types.
bool shaped(const Message& m, std::size_t size) {
  return m.header.payload_len == size;
}

std::size_t finish(const ByteWriter& w, std::size_t expect) {
  return (w.ok() && w.size() == expect) ? w.size() : 0;
}

}  // namespace

std::size_t encodeParams(const GcmscParams& p, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  Out o{w};
  visit(o, p);
  return finish(w, kParamsWireSize);
}

bool decodeParams(ByteReader& r, GcmscParams& p) {
  In in{r};
  visit(in, p);
  return r.ok();
}

std::size_t encode(const PrimitiveCommand& c, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(c.command_id);
  w.u32(c.accept_mask);
  if (!w.ok() || encodeParams(c.params, buf + 8, cap - 8) == 0) return 0;
  return kPrimitiveCommandSize;
}

bool decode(const Message& m, PrimitiveCommand& c) {
  if (m.header.type != MsgType::kStart && m.header.type != MsgType::kQueue) return false;
  if (!shaped(m, kPrimitiveCommandSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  PrimitiveCommand tmp;
  tmp.command_id = r.u32();
  tmp.accept_mask = r.u32();
  // Only real result codes may be accepted (bits above kLastGcmscResult are reserved).
  if (tmp.accept_mask >> (static_cast<unsigned>(kLastGcmscResult) + 1)) return false;
  if (!decodeParams(r, tmp.params) || !r.atEnd()) return false;
  c = tmp;
  return true;
}

std::size_t encode(const SimpleCommand& c, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(c.command_id);
  w.u8(c.handover_to);
  return finish(w, kSimpleCommandSize);
}

bool decode(const Message& m, SimpleCommand& c) {
  const MsgType t = m.header.type;
  if (t != MsgType::kStop && t != MsgType::kAbort && t != MsgType::kStatusRequest &&
      t != MsgType::kAuthorityRequest && t != MsgType::kAuthorityRelease) {
    return false;
  }
  if (!shaped(m, kSimpleCommandSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  SimpleCommand tmp;
  tmp.command_id = r.u32();
  tmp.handover_to = r.u8();
  if (tmp.handover_to > kMaxStations) return false;
  if (t != MsgType::kAuthorityRelease && tmp.handover_to != 0) return false;
  if (!r.ok()) return false;
  c = tmp;
  return true;
}

std::size_t encode(const CommandReply& c, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(c.command_id);
  w.u8(static_cast<std::uint8_t>(c.command));
  w.u8(static_cast<std::uint8_t>(c.code));
  writeError(w, c.error);
  w.u8(c.queue_depth);
  return finish(w, kCommandReplySize);
}

bool decode(const Message& m, CommandReply& c) {
  if (m.header.type != MsgType::kCommandReply || !shaped(m, kCommandReplySize)) return false;
  ByteReader r(m.payload.data(), m.size());
  CommandReply tmp;
  tmp.command_id = r.u32();
  const std::uint8_t cmd = r.u8();
  const std::uint8_t code = r.u8();
  readError(r, tmp.error);
  tmp.queue_depth = r.u8();
  if (!r.ok() || !knownType(cmd) || !stationToRemote(static_cast<MsgType>(cmd)) ||
      !enumDeclared<ReplyCode>(code)) {
    return false;
  }
  tmp.command = static_cast<MsgType>(cmd);
  tmp.code = static_cast<ReplyCode>(code);
  c = tmp;
  return true;
}

StatusBlock toBlock(const GcmscStatus& s) {
  StatusBlock b;
  b.segment = s.segment;
  b.result = s.result;
  b.nearest_monitor = s.nearest_monitor;
  b.conditions_met = s.conditions_met;
  b.window_full = s.window_full;
  b.cycle = s.cycle;
  b.time = s.time;
  b.segment_time = s.segment_time;
  b.nearest_ratio = s.nearest_ratio;
  b.trDel = s.trDel;
  b.trTn = s.trTn;
  b.contact_force = s.contact_force;
  b.q = s.q;
  b.q_cmd = s.q_cmd;
  return b;
}

std::size_t encode(const StatusReport& s, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(s.command_id);
  w.u8(static_cast<std::uint8_t>(s.state));
  w.u8(s.authority);
  w.u8(s.queue_depth);
  w.u8(s.links_alive);
  writeBlock(w, s.status);
  return finish(w, kStatusReportSize);
}

bool decode(const Message& m, StatusReport& s) {
  if (m.header.type != MsgType::kStatus || !shaped(m, kStatusReportSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  StatusReport tmp;
  tmp.command_id = r.u32();
  const std::uint8_t st = r.u8();
  tmp.authority = r.u8();
  tmp.queue_depth = r.u8();
  tmp.links_alive = r.u8();
  if (!enumDeclared<RemoteState>(st) || tmp.authority > kMaxStations ||
      (tmp.links_alive >> kMaxStations) != 0) {
    return false;
  }
  tmp.state = static_cast<RemoteState>(st);
  if (!readBlock(r, tmp.status) || !r.atEnd()) return false;
  s = tmp;
  return true;
}

std::size_t encode(const ResultReport& rr, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(rr.command_id);
  w.u8(static_cast<std::uint8_t>(rr.kind));
  w.u8(static_cast<std::uint8_t>(rr.result));
  writeError(w, rr.error);
  writeBlock(w, rr.status);
  return finish(w, kResultReportSize);
}

bool decode(const Message& m, ResultReport& rr) {
  if (m.header.type != MsgType::kResult || !shaped(m, kResultReportSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  ResultReport tmp;
  tmp.command_id = r.u32();
  const std::uint8_t kind = r.u8();
  const std::uint8_t res = r.u8();
  readError(r, tmp.error);
  if (!enumDeclared<ResultKind>(kind) || !enumDeclared<GcmscResult>(res)) {
    return false;
  }
  tmp.kind = static_cast<ResultKind>(kind);
  tmp.result = static_cast<GcmscResult>(res);
  if (!readBlock(r, tmp.status) || !r.atEnd()) return false;
  rr = tmp;
  return true;
}

std::size_t encode(const AuthorityNotice& a, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u8(a.holder);
  w.u8(static_cast<std::uint8_t>(a.event));
  w.u8(a.by);
  return finish(w, kAuthorityNoticeSize);
}

bool decode(const Message& m, AuthorityNotice& a) {
  if (m.header.type != MsgType::kAuthority || !shaped(m, kAuthorityNoticeSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  AuthorityNotice tmp;
  tmp.holder = r.u8();
  const std::uint8_t ev = r.u8();
  tmp.by = r.u8();
  if (!r.ok() || tmp.holder > kMaxStations || tmp.by > kMaxStations ||
      !enumDeclared<AuthorityEvent>(ev)) {
    return false;
  }
  tmp.event = static_cast<AuthorityEvent>(ev);
  a = tmp;
  return true;
}

std::size_t encode(const GripperOrder& g, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(g.command_id);
  w.u32(g.accept_mask);
  w.u8(static_cast<std::uint8_t>(g.op));
  w.f64(g.width_m);
  w.f64(g.force_limit_n);
  w.f64(g.speed_m_s);
  w.f64(g.timeout_s);
  return finish(w, kGripperOrderSize);
}

bool decode(const Message& m, GripperOrder& g) {
  if (m.header.type != MsgType::kGripper || !shaped(m, kGripperOrderSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  GripperOrder tmp;
  tmp.command_id = r.u32();
  tmp.accept_mask = r.u32();
  const std::uint8_t op = r.u8();
  tmp.width_m = r.f64();
  tmp.force_limit_n = r.f64();
  tmp.speed_m_s = r.f64();
  tmp.timeout_s = r.f64();
  // Only end results may be accepted (none, running and the bits above are reserved).
  const std::uint32_t ends = (gripperResultBit(kLastGripperResult) << 1) -
                             gripperResultBit(GripperResultCode::kReachedWidth);
  if (!r.ok() || !enumDeclared<GripperOp>(op) || (tmp.accept_mask & ~ends) != 0) return false;
  tmp.op = static_cast<GripperOp>(op);
  g = tmp;
  return true;
}

std::size_t encode(const GripperReport& g, std::uint8_t* buf, std::size_t cap) {
  ByteWriter w(buf, cap);
  w.u32(g.command_id);
  w.u8(static_cast<std::uint8_t>(g.result));
  w.u32(g.faults);
  w.f64(g.width_m);
  w.f64(g.force_n);
  w.f64(g.elapsed_s);
  return finish(w, kGripperReportSize);
}

bool decode(const Message& m, GripperReport& g) {
  if (m.header.type != MsgType::kGripperResult || !shaped(m, kGripperReportSize)) return false;
  ByteReader r(m.payload.data(), m.size());
  GripperReport tmp;
  tmp.command_id = r.u32();
  const std::uint8_t res = r.u8();
  tmp.faults = r.u32();
  tmp.width_m = r.f64();
  tmp.force_n = r.f64();
  tmp.elapsed_s = r.f64();
  if (!r.ok() || !enumDeclared<GripperResultCode>(res)) return false;
  tmp.result = static_cast<GripperResultCode>(res);
  g = tmp;
  return true;
}

}  // namespace gcmsc::uplink
