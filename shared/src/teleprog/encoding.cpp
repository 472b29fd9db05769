#include <fmt/format.h>
#include <jig/teleprog/encoding.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace jig::teleprog {

namespace {

// Flags of a command's second header byte.
constexpr std::uint8_t kHasDirection = 1 << 0;
constexpr std::uint8_t kHasContactRange = 1 << 1;
// The force mask byte follows (bounded axes, and the verification bit 0x80).
constexpr std::uint8_t kHasForce = 1 << 2;
constexpr std::uint8_t kHasGripper = 1 << 3;
// Ack flags.
constexpr std::uint8_t kAckHasContact = 1 << 0;
constexpr std::uint8_t kAckHasFailure = 1 << 1;
constexpr std::uint8_t kSamplePaused = 1 << 0;

class Writer {
 public:
  void U8(std::uint8_t v) { out_.push_back(v); }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v));
    U8(static_cast<std::uint8_t>(v >> 8));
  }
  void U32(std::uint32_t v) {
    U16(static_cast<std::uint16_t>(v));
    U16(static_cast<std::uint16_t>(v >> 16));
  }
  void I16(std::int16_t v) { U16(static_cast<std::uint16_t>(v)); }
  void F32(double v) {
    const float f = static_cast<float>(v);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    U32(bits);
  }
  void Vec(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) F32(v[i]);
  }
  std::vector<std::uint8_t> Take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

class Reader {
 public:
  Reader(const std::vector<std::uint8_t>& bytes, const char* what) : bytes_(bytes), what_(what) {}
  std::uint8_t U8() {
    Need(1);
    return bytes_[at_++];
  }
  std::uint16_t U16() {
    Need(2);
    const std::uint16_t lo = U8();
    return static_cast<std::uint16_t>(lo | (U8() << 8));
  }
  std::uint32_t U32() {
    Need(4);
    const std::uint32_t lo = U16();
    return lo | (static_cast<std::uint32_t>(U16()) << 16);
  }
  std::int16_t I16() { return static_cast<std::int16_t>(U16()); }
  double F32() {
    const std::uint32_t bits = U32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    if (!std::isfinite(f)) Fail(at_ - 4, "a non-finite number");
    return f;
  }
  Eigen::Vector3d Vec() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = F32();
    return v;
  }
  void End() {
    if (at_ != bytes_.size()) {
      Fail(at_, fmt::format("{} bytes past the end", bytes_.size() - at_));
    }
  }
  [[noreturn]] void Fail(std::size_t offset, const std::string& why) const {
    throw std::invalid_argument(
        fmt::format("{} bytes: {} at offset {} (of {})", what_, why, offset, bytes_.size()));
  }
  std::size_t at() const { return at_; }

 private:
  void Need(std::size_t n) const {
    if (at_ + n > bytes_.size()) Fail(at_, "truncated");
  }
  const std::vector<std::uint8_t>& bytes_;
  const char* what_;
  std::size_t at_ = 0;
};

// Fixed point with saturation; the extremes stand for the unbounded sides.
std::int16_t ToI16(double v, double scale) {
  if (v == -std::numeric_limits<double>::infinity())
    return std::numeric_limits<std::int16_t>::min();
  if (v == std::numeric_limits<double>::infinity()) return std::numeric_limits<std::int16_t>::max();
  const double s = std::round(v * scale);
  return static_cast<std::int16_t>(std::clamp(s, -32767.0, 32766.0));
}
double FromI16(std::int16_t v, double scale) {
  if (v == std::numeric_limits<std::int16_t>::min())
    return -std::numeric_limits<double>::infinity();
  if (v == std::numeric_limits<std::int16_t>::max()) return std::numeric_limits<double>::infinity();
  return v / scale;
}
std::uint16_t ToU16(double v, double scale) {
  if (v == std::numeric_limits<double>::infinity()) return 65535;
  return static_cast<std::uint16_t>(std::clamp(std::round(v * scale), 0.0, 65534.0));
}
double FromU16(std::uint16_t v, double scale) {
  return v == 65535 ? std::numeric_limits<double>::infinity() : v / scale;
}

// A failed command's detection, behavioural state and cause, as an ack and a site
// report's record both carry them: 1 kind, 1 axis and sign, 4 value, 4 expected, 1 state,
// 1 cause.
void PutFailure(Writer& w, const Ack& a) {
  w.U8(static_cast<std::uint8_t>(a.detection.kind));
  w.U8(static_cast<std::uint8_t>(a.detection.axis | (a.detection.sign < 0 ? 0x80 : 0)));
  w.F32(a.detection.value);
  w.F32(std::isfinite(a.detection.expected) ? a.detection.expected : 0.0);
  w.U8(static_cast<std::uint8_t>(a.state));
  w.U8(a.cause);
}
void GetFailure(Reader& r, Ack* out) {
  Ack& a = *out;
  const std::size_t kind_at = r.at();
  const std::uint8_t kind = r.U8();
  if (kind > 8) r.Fail(kind_at, fmt::format("unknown error kind {}", kind));
  a.detection.kind = static_cast<ErrorKind>(kind);
  const std::uint8_t axis = r.U8();
  a.detection.axis = axis & 0x3;
  a.detection.sign = (axis & 0x80) ? -1 : 1;
  a.detection.value = r.F32();
  a.detection.expected = r.F32();
  const std::size_t state_at = r.at();
  const std::uint8_t state = r.U8();
  if (state > 8) r.Fail(state_at, fmt::format("unknown behavioural state {}", state));
  a.state = static_cast<BehaviourState>(state);
  a.cause = r.U8();
}

}  // namespace

namespace {

// A command's body after its id and sequence number; `compact` writes the target as
// 3 int16 at 0.1 mm (the batch format) instead of 3 float32.
void PutBody(Writer& w, const Command& c, bool compact) {
  w.U8(static_cast<std::uint8_t>(c.type));
  std::uint8_t mask = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (c.expect.force[axis].bounded()) mask |= static_cast<std::uint8_t>(1 << axis);
  }
  std::uint8_t flags = static_cast<std::uint8_t>(c.expect.contact) |
                       static_cast<std::uint8_t>(static_cast<std::uint8_t>(c.frame.kind) << 2);
  std::uint8_t blocks = 0;
  if (HasDirection(c.type)) blocks |= kHasDirection | kHasContactRange;
  if (mask != 0 || c.verification) blocks |= kHasForce;
  if (c.expect.gripper.bounded()) blocks |= kHasGripper;
  // One byte: contact expectation, label kind and which optional blocks follow.
  w.U8(static_cast<std::uint8_t>(flags | (blocks << 4)));
  switch (c.frame.kind) {
    case LabelRef::Kind::kWorld:
      break;
    case LabelRef::Kind::kFixture:
      w.U8(static_cast<std::uint8_t>(c.frame.name.size()));
      for (char ch : c.frame.name) w.U8(static_cast<std::uint8_t>(ch));
      break;
    case LabelRef::Kind::kContact:
      w.U32(c.frame.contact);
      break;
  }
  if (compact) {
    for (int i = 0; i < 3; ++i) w.I16(ToI16(c.target[i], 1e4));
  } else {
    w.Vec(c.target);
  }
  if (blocks & kHasDirection) {
    const Eigen::Vector3d d = c.direction.normalized();
    for (int i = 0; i < 3; ++i) w.I16(ToI16(d[i], 32767.0 / 1.0001));
  }
  if (blocks & kHasContactRange) {
    w.U16(ToU16(c.contact.min, 1e4));
    w.U16(ToU16(c.contact.max, 1e4));
  }
  if (blocks & kHasForce) {
    w.U8(static_cast<std::uint8_t>(mask | (c.verification ? 0x80 : 0)));
    for (int axis = 0; axis < 3; ++axis) {
      if (!(mask & (1 << axis))) continue;
      w.I16(ToI16(c.expect.force[axis].min, 10));
      w.I16(ToI16(c.expect.force[axis].max, 10));
    }
  }
  if (blocks & kHasGripper) {
    w.U16(ToU16(std::max(0.0, c.expect.gripper.min), 1e5));
    w.U16(ToU16(c.expect.gripper.max, 1e5));
  }
  w.U16(
      static_cast<std::uint16_t>(std::clamp(std::round(c.expect.duration_s * 1e3), 1.0, 65535.0)));
}

void GetBody(Reader& r, Command* out, bool compact) {
  Command& c = *out;
  const std::size_t type_at = r.at();
  const std::uint8_t type = r.U8();
  if (type < 1 || type > 9) r.Fail(type_at, fmt::format("unknown command type {}", type));
  c.type = static_cast<CommandType>(type);
  const std::size_t flags_at = r.at();
  const std::uint8_t flags = r.U8();
  c.expect.contact = static_cast<Expectations::Contact>(flags & 0x3);
  const std::uint8_t kind = (flags >> 2) & 0x3;
  if (kind > 2) r.Fail(flags_at, fmt::format("unknown label kind {}", kind));
  const std::uint8_t blocks = flags >> 4;
  c.frame.kind = static_cast<LabelRef::Kind>(kind);
  if (c.frame.kind == LabelRef::Kind::kFixture) {
    const std::size_t len_at = r.at();
    const std::uint8_t len = r.U8();
    if (len == 0 || len > kMaxLabelName) {
      r.Fail(len_at, fmt::format("label name length {} (1 to {})", len, kMaxLabelName));
    }
    for (int i = 0; i < len; ++i) c.frame.name.push_back(static_cast<char>(r.U8()));
  } else if (c.frame.kind == LabelRef::Kind::kContact) {
    c.frame.contact = r.U32();
  }
  if (compact) {
    for (int i = 0; i < 3; ++i) c.target[i] = r.I16() / 1e4;
  } else {
    c.target = r.Vec();
  }
  if (blocks & kHasDirection) {
    for (int i = 0; i < 3; ++i) c.direction[i] = r.I16() / (32767.0 / 1.0001);
    c.direction.normalize();
  }
  if (blocks & kHasContactRange) {
    c.contact.min = FromU16(r.U16(), 1e4);
    c.contact.max = FromU16(r.U16(), 1e4);
  }
  if (blocks & kHasForce) {
    const std::uint8_t mask = r.U8();
    c.verification = (mask & 0x80) != 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (!(mask & (1 << axis))) continue;
      c.expect.force[axis].min = FromI16(r.I16(), 10);
      c.expect.force[axis].max = FromI16(r.I16(), 10);
    }
  }
  if (blocks & kHasGripper) {
    c.expect.gripper.min = FromU16(r.U16(), 1e5);
    c.expect.gripper.max = FromU16(r.U16(), 1e5);
  }
  c.expect.duration_s = r.U16() / 1e3;
}

}  // namespace

std::vector<std::uint8_t> EncodeCommand(const Command& c) {
  Writer w;
  w.U32(c.id);
  w.U16(c.seq);
  PutBody(w, c, false);
  return w.Take();
}

Command DecodeCommand(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes, "command");
  if (bytes.size() > kMaxCommandBytes) r.Fail(0, fmt::format("over {} bytes", kMaxCommandBytes));
  Command c;
  c.id = r.U32();
  c.seq = r.U16();
  GetBody(r, &c, false);
  r.End();
  return c;
}

std::vector<std::uint8_t> EncodeCommandBatch(const std::vector<Command>& commands) {
  if (commands.empty()) throw std::invalid_argument("command batch: no command");
  Writer w;
  w.U32(commands.front().id);
  w.U16(commands.front().seq);
  std::uint32_t id = commands.front().id;
  std::uint16_t seq = commands.front().seq;
  for (const Command& c : commands) {
    if (c.id < id || c.id - id > 255 || static_cast<std::uint16_t>(c.seq - seq) > 255) {
      throw std::invalid_argument(fmt::format(
          "command batch: command {} (sequence number {}) does not follow command {} ({}) "
          "within 255",
          c.id, c.seq, id, seq));
    }
    if (std::max(std::abs(c.target.minCoeff()), std::abs(c.target.maxCoeff())) > kMaxTargetM) {
      throw std::invalid_argument(fmt::format(
          "command batch: command {}'s target is over {} m from its label", c.id, kMaxTargetM));
    }
    Writer body;
    PutBody(body, c, true);
    std::vector<std::uint8_t> b = body.Take();
    w.U8(static_cast<std::uint8_t>(b.size()));
    w.U8(static_cast<std::uint8_t>(c.id - id));
    w.U8(static_cast<std::uint8_t>(c.seq - seq));
    for (std::uint8_t byte : b) w.U8(byte);
    id = c.id;
    seq = c.seq;
  }
  std::vector<std::uint8_t> out = w.Take();
  if (out.size() > kMaxBatchBytes) {
    throw std::invalid_argument(fmt::format("command batch: {} commands take {} bytes (at most {})",
                                            commands.size(), out.size(), kMaxBatchBytes));
  }
  return out;
}

std::vector<Command> DecodeCommandBatch(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes, "command batch");
  if (bytes.size() > kMaxBatchBytes) r.Fail(0, fmt::format("over {} bytes", kMaxBatchBytes));
  std::uint32_t id = r.U32();
  std::uint16_t seq = r.U16();
  std::vector<Command> out;
  while (r.at() < bytes.size()) {
    const std::size_t len_at = r.at();
    const std::uint8_t len = r.U8();
    id += r.U8();
    seq = static_cast<std::uint16_t>(seq + r.U8());
    Command c;
    c.id = id;
    c.seq = seq;
    const std::size_t body_at = r.at();
    GetBody(r, &c, true);
    if (r.at() - body_at != len) {
      r.Fail(len_at, fmt::format("command {} is {} bytes, not the {} its length says", c.id,
                                 r.at() - body_at, len));
    }
    out.push_back(std::move(c));
  }
  if (out.empty()) r.Fail(r.at(), "no command");
  return out;
}

std::vector<std::vector<Command>> SplitIntoBatches(const std::vector<Command>& commands) {
  std::vector<std::vector<Command>> out;
  std::size_t bytes = 0;
  for (const Command& c : commands) {
    Writer body;
    PutBody(body, c, true);
    const std::size_t size = body.Take().size() + 3;
    bool fits = !out.empty() && bytes + size <= kMaxBatchBytes;
    if (fits) {
      const Command& last = out.back().back();
      fits = c.id >= last.id && c.id - last.id <= 255 &&
             static_cast<std::uint16_t>(c.seq - last.seq) <= 255;
    }
    if (!fits) {
      out.emplace_back();
      bytes = 6;
    }
    out.back().push_back(c);
    bytes += size;
  }
  return out;
}

std::vector<std::uint8_t> EncodeAck(const Ack& a) {
  Writer w;
  w.U32(a.id);
  w.U8(static_cast<std::uint8_t>(a.status));
  const bool failure = a.status == Ack::Status::kFailed;
  w.U8(static_cast<std::uint8_t>((a.has_contact ? kAckHasContact : 0) |
                                 (failure ? kAckHasFailure : 0)));
  w.Vec(a.actual);
  w.U16(static_cast<std::uint16_t>(static_cast<long long>(std::llround(a.remote_time_s * 10)) &
                                   0xFFFF));
  if (a.has_contact) w.Vec(a.contact);
  if (failure) {
    PutFailure(w, a);
    w.Vec(a.before);
    w.Vec(a.after);
  }
  return w.Take();
}

Ack DecodeAck(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes, "ack");
  Ack a;
  a.id = r.U32();
  const std::size_t status_at = r.at();
  const std::uint8_t status = r.U8();
  if (status < 1 || status > 4) r.Fail(status_at, fmt::format("unknown status {}", status));
  a.status = static_cast<Ack::Status>(status);
  const std::uint8_t flags = r.U8();
  a.actual = r.Vec();
  a.remote_time_s = r.U16() / 10.0;
  a.has_contact = flags & kAckHasContact;
  if (a.has_contact) a.contact = r.Vec();
  if (flags & kAckHasFailure) {
    GetFailure(r, &a);
    a.before = r.Vec();
    a.after = r.Vec();
  }
  r.End();
  return a;
}

std::vector<std::uint8_t> EncodeSample(const ActualSample& s) {
  Writer w;
  w.U32(s.command);
  w.U32(static_cast<std::uint32_t>(std::llround(std::max(0.0, s.time_s) * 1e3)));
  w.Vec(s.position);
  for (int i = 0; i < 3; ++i) w.I16(ToI16(s.force[i], 10));
  w.U8(s.paused ? kSamplePaused : 0);
  return w.Take();
}

ActualSample DecodeSample(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes, "sample");
  ActualSample s;
  s.command = r.U32();
  s.time_s = r.U32() / 1e3;
  s.position = r.Vec();
  for (int i = 0; i < 3; ++i) s.force[i] = FromI16(r.I16(), 10);
  s.paused = r.U8() & kSamplePaused;
  r.End();
  return s;
}

namespace {

// A record of a site report: 4 id, 1 status with the contact and failure bits, 6 actual
// (3 int16, 0.1 mm), 6 contact, and a failure's 1 kind, 1 axis and sign, 4 value, 4
// expected, 1 state, 1 cause, 6 before, 6 after.
constexpr std::uint8_t kRecordContact = 0x10;
constexpr std::uint8_t kRecordFailure = 0x20;
constexpr std::uint8_t kSampleHasAcks = 1 << 1;

void PutPosition(Writer& w, const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) w.I16(ToI16(p[i], 1e4));
}
Eigen::Vector3d GetPosition(Reader& r) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = r.I16() / 1e4;
  return p;
}

void PutRecord(Writer& w, const Ack& a) {
  const bool failure = a.status == Ack::Status::kFailed;
  w.U32(a.id);
  w.U8(static_cast<std::uint8_t>(static_cast<std::uint8_t>(a.status) |
                                 (a.has_contact ? kRecordContact : 0) |
                                 (failure ? kRecordFailure : 0)));
  PutPosition(w, a.actual);
  if (a.has_contact) PutPosition(w, a.contact);
  if (failure) {
    PutFailure(w, a);
    PutPosition(w, a.before);
    PutPosition(w, a.after);
  }
}

Ack GetRecord(Reader& r) {
  Ack a;
  a.id = r.U32();
  const std::size_t status_at = r.at();
  const std::uint8_t status = r.U8();
  const std::uint8_t code = status & 0x0f;
  if (code < 1 || code > 4 || (status & 0xc0) != 0) {
    r.Fail(status_at, fmt::format("unknown status {}", status));
  }
  a.status = static_cast<Ack::Status>(code);
  a.actual = GetPosition(r);
  a.has_contact = status & kRecordContact;
  if (a.has_contact) a.contact = GetPosition(r);
  if (status & kRecordFailure) {
    GetFailure(r, &a);
    a.before = GetPosition(r);
    a.after = GetPosition(r);
  }
  return a;
}

}  // namespace

bool SiteReport::Received(std::uint32_t id) const {
  if (!has_acks || id > received_top) return false;
  if (id == received_top) return true;
  const std::uint32_t back = received_top - id;
  return back <= 16 && (received_mask >> (back - 1) & 1) != 0;
}

void SiteReport::MarkReceived(std::uint32_t id) {
  has_acks = true;
  if (id > received_top) {
    const std::uint32_t shift = id - received_top;
    const std::uint32_t mask = shift > 16 ? 0
                                          : ((static_cast<std::uint32_t>(received_mask) << shift) |
                                             (received_top > 0 ? 1u << (shift - 1) : 0u));
    received_mask = static_cast<std::uint16_t>(mask);
    received_top = id;
  } else if (id < received_top && received_top - id <= 16) {
    received_mask = static_cast<std::uint16_t>(received_mask | (1u << (received_top - id - 1)));
  }
}

std::size_t RecordBytes(const Ack& ack) {
  Writer w;
  PutRecord(w, ack);
  return w.Take().size();
}

std::vector<std::uint8_t> EncodeSiteReport(const SiteReport& report) {
  if (report.acks.size() > 255) {
    throw std::invalid_argument(
        fmt::format("site report: {} acknowledgements (at most 255)", report.acks.size()));
  }
  Writer w;
  const ActualSample& s = report.sample;
  w.U32(s.command);
  w.U32(static_cast<std::uint32_t>(std::llround(std::max(0.0, s.time_s) * 1e3)));
  w.Vec(s.position);
  for (int i = 0; i < 3; ++i) w.I16(ToI16(s.force[i], 10));
  w.U8(static_cast<std::uint8_t>((s.paused ? kSamplePaused : 0) |
                                 (report.has_acks ? kSampleHasAcks : 0)));
  if (report.has_acks) {
    w.U32(report.received_top);
    w.U16(report.received_mask);
    w.U8(static_cast<std::uint8_t>(report.acks.size()));
    for (const Ack& a : report.acks) PutRecord(w, a);
  }
  return w.Take();
}

SiteReport DecodeSiteReport(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes, "site report");
  SiteReport report;
  ActualSample& s = report.sample;
  s.command = r.U32();
  s.time_s = r.U32() / 1e3;
  s.position = r.Vec();
  for (int i = 0; i < 3; ++i) s.force[i] = FromI16(r.I16(), 10);
  const std::uint8_t flags = r.U8();
  s.paused = flags & kSamplePaused;
  report.has_acks = flags & kSampleHasAcks;
  if (report.has_acks) {
    report.received_top = r.U32();
    report.received_mask = r.U16();
    const std::uint8_t n = r.U8();
    for (int i = 0; i < n; ++i) {
      report.acks.push_back(GetRecord(r));
      report.acks.back().remote_time_s = s.time_s;
    }
  }
  r.End();
  return report;
}

}  // namespace jig::teleprog
