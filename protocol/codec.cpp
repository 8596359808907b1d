#include "protocol/codec.hpp"

#include <cmath>
#include <type_traits>

#include "protocol/wire_io.hpp"

namespace forcelink::protocol {
namespace {

/// ForceDemand's flags byte (since 1.6): bit 0 set in every flags byte (a byte without it is no flags byte
/// but a byte too many, as a 1.5 decoder sees it), bit 1 engaged; the others reserved, 0.
constexpr std::uint8_t kDemandFlags = 1u, kDemandEngaged = 2u;
/// The held sample's flags byte (a KeepAlive's, since 1.8): a slave's EnvFeedback bits 0–2, a master's
/// engagement in bits 3–4; bits 5–7 reserved, 0.
constexpr std::uint8_t kHeldContact = 1u, kHeldZeroed = 2u, kHeldFault = 4u, kHeldEngagementKnown = 8u,
                       kHeldEngaged = 16u;

void put_vec(WireWriter& w, const Vec3& v) {
  for (double x : v) w.f64(x);
}

struct PayloadWriter {
  WireWriter& w;
  std::uint8_t peer_minor;
  bool texts_fit = true;

  void text(const std::string& s, std::size_t max) {
    if (s.size() > max) texts_fit = false;
    w.text(s);
  }
  void operator()(const Hello& m) {
    w.u8(m.version.major);
    w.u8(m.version.minor);
    w.u8(static_cast<std::uint8_t>(m.role));
    w.u8(static_cast<std::uint8_t>(m.mode));
    w.f64(m.requested_rate_hz);
    text(m.client_name, kMaxNameBytes);
  }
  void operator()(const Welcome& m) {
    w.u8(m.version.major);
    w.u8(m.version.minor);
    w.u64(m.session_id);
    w.u64(m.control_period_ns);
    text(m.environment_name, kMaxNameBytes);
    if (m.parameters.size() > kMaxParameters) texts_fit = false;
    w.u16(static_cast<std::uint16_t>(m.parameters.size()));
    for (const auto& [name, value] : m.parameters) {
      text(name, kMaxNameBytes);
      w.f64(value);
    }
  }
  void operator()(const Reject& m) {
    w.u16(static_cast<std::uint16_t>(m.code));
    text(m.reason, kMaxReasonBytes);
  }
  void operator()(const ForceDemand& m) {
    put_vec(w, m.force_n);
    put_vec(w, m.master_position_m);
    put_vec(w, m.master_velocity_mps);
    if (peer_minor >= 4) w.f64(m.energy_in_j);
    if (peer_minor >= 6 && m.engaged) w.u8(*m.engaged ? kDemandFlags | kDemandEngaged : kDemandFlags);
  }
  void operator()(const EnvFeedback& m) {
    const bool detail = m.in_contact && m.contact_obstacle != kNoObstacle && peer_minor >= 3;
    const bool energies = peer_minor >= 4;
    const bool wait = m.demand_wait_ns != kNoDemandWait && peer_minor >= 5;
    const bool damped = m.passivity_ticks != 0 && peer_minor >= 7;
    put_vec(w, m.env_force_n);
    put_vec(w, m.slave_position_m);
    put_vec(w, m.slave_velocity_mps);
    w.u8(static_cast<std::uint8_t>((m.in_contact ? 1u : 0u) | (m.demand_zeroed ? 2u : 0u) |
                                   (m.model_fault ? 4u : 0u) | (detail ? 8u : 0u) | (energies ? 16u : 0u) |
                                   (wait ? 32u : 0u) | (damped ? 64u : 0u)));
    w.f64(m.depth_m);
    w.u64(m.slave_tick);
    w.u32(m.echo_sequence);
    w.u64(m.echo_timestamp_ns);
    if (detail) {
      w.u16(m.contact_obstacle);
      put_vec(w, m.contact_point_m);
    }
    if (energies) {
      w.f64(m.energy_in_j);
      w.f64(m.energy_out_j);
    }
    if (wait) w.u32(m.demand_wait_ns);
    if (damped) w.u32(m.passivity_ticks);
  }
  void operator()(const Heartbeat&) {}
  void operator()(const Bye& m) { text(m.reason, kMaxReasonBytes); }
  void operator()(const KeepAlive& m) {
    put_vec(w, m.position_m);
    put_vec(w, m.velocity_mps);
    w.f64(m.energy_in_j);
    w.f64(m.energy_out_j);
    w.u64(m.slave_tick);
    w.u32(m.echo_sequence);
    w.u64(m.echo_timestamp_ns);
    w.u32(m.held_ticks);
    w.u32(m.passivity_ticks);
    if (m.sample && peer_minor >= 8) {
      const HeldSample& h = *m.sample;
      put_vec(w, h.value);
      w.u8(static_cast<std::uint8_t>((h.in_contact ? kHeldContact : 0u) | (h.demand_zeroed ? kHeldZeroed : 0u) |
                                     (h.model_fault ? kHeldFault : 0u) | (h.engaged ? kHeldEngagementKnown : 0u) |
                                     (h.engaged.value_or(false) ? kHeldEngaged : 0u)));
      w.f64(h.depth_m);
      w.u16(h.contact_obstacle);
      put_vec(w, h.contact_point_m);
    }
  }
};

/// Reads fields and records the first validation failure with the field's name.
class PayloadReader {
 public:
  explicit PayloadReader(std::span<const std::uint8_t> payload) : r_(payload) {}

  std::uint8_t u8() { return r_.u8(); }
  std::uint16_t u16() { return r_.u16(); }
  std::uint32_t u32() { return r_.u32(); }
  std::uint64_t u64() { return r_.u64(); }

  /// A physical quantity: finite and within ±max.
  double quantity(const char* field, double max = kMaxMagnitude) {
    const double v = r_.f64();
    if (!r_.ok()) return 0.0;
    if (!std::isfinite(v))
      fail(ProtocolError::kNonFiniteValue, field);
    else if (std::fabs(v) > max)
      fail(ProtocolError::kValueOutOfRange, field);
    return v;
  }
  /// An energy an observer integrated: finite, ≥ 0, within ±max.
  double energy(const char* field) {
    const double v = quantity(field);
    if (r_.ok() && v < 0) fail(ProtocolError::kValueOutOfRange, field);
    return v;
  }
  [[nodiscard]] std::size_t remaining() const { return r_.remaining(); }
  Vec3 vec(const char* field) {
    Vec3 v{};
    for (double& x : v) x = quantity(field);
    return v;
  }
  std::string text(const char* field, std::size_t max) {
    std::string s = r_.text();
    if (r_.ok() && s.size() > max) fail(ProtocolError::kStringTooLong, field);
    return s;
  }
  template <class E>
  E enumerator(const char* field, std::initializer_list<E> allowed, std::uint64_t raw) {
    for (E e : allowed)
      if (static_cast<std::uint64_t>(e) == raw) return e;
    if (r_.ok()) fail(ProtocolError::kInvalidEnum, field);
    return *allowed.begin();
  }
  void fail(ProtocolError e, const char* field) {
    if (error_ != ProtocolError::kNone) return;
    error_ = e;
    detail_ = field;
  }

  /// The final verdict: field errors first, then truncation, then trailing bytes.
  ProtocolError finish(std::string& detail) {
    if (!r_.ok()) {
      detail = "payload ends before its last field";
      return ProtocolError::kTruncatedPayload;
    }
    if (error_ != ProtocolError::kNone) {
      detail = "field '" + detail_ + "'";
      return error_;
    }
    if (r_.remaining() != 0) {
      detail = std::to_string(r_.remaining()) + " bytes after the last field";
      return ProtocolError::kTrailingBytes;
    }
    return ProtocolError::kNone;
  }

 private:
  WireReader r_;
  ProtocolError error_ = ProtocolError::kNone;
  std::string detail_;
};

// One reader per message, each the mirror of its PayloadWriter operator: the fields in wire order, each
// checked as it is read (the first failure is the one reported).

Hello read_hello(PayloadReader& r) {
  Hello m;
  m.version.major = r.u8();
  m.version.minor = r.u8();
  m.role = r.enumerator("role", {Role::kController, Role::kObserver}, r.u8());
  m.mode = r.enumerator("mode", {Mode::kRealtime, Mode::kLockstep}, r.u8());
  m.requested_rate_hz = r.quantity("requested_rate_hz", 100000.0);
  if (m.requested_rate_hz < 0) r.fail(ProtocolError::kValueOutOfRange, "requested_rate_hz");
  m.client_name = r.text("client_name", kMaxNameBytes);
  return m;
}

Welcome read_welcome(PayloadReader& r) {
  Welcome m;
  m.version.major = r.u8();
  m.version.minor = r.u8();
  m.session_id = r.u64();
  m.control_period_ns = r.u64();
  m.environment_name = r.text("environment_name", kMaxNameBytes);
  const std::size_t n = r.u16();
  if (n > kMaxParameters) {
    r.fail(ProtocolError::kValueOutOfRange, "parameter count");
    return m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::string name = r.text("parameter name", kMaxNameBytes);
    const double value = r.quantity("parameter value", 1e12);
    m.parameters.emplace_back(std::move(name), value);
  }
  return m;
}

Reject read_reject(PayloadReader& r) {
  Reject m;
  const std::uint16_t code = r.u16();
  m.code =
      r.enumerator("code",
                   {RejectCode::kIncompatibleVersion, RejectCode::kControllerBusy, RejectCode::kBadHandshake,
                    RejectCode::kUnsupported, RejectCode::kShuttingDown, RejectCode::kServerFull},
                   code);
  m.reason = r.text("reason", kMaxReasonBytes);
  return m;
}

ForceDemand read_force_demand(PayloadReader& r) {
  ForceDemand m;
  m.force_n = r.vec("force_n");
  m.master_position_m = r.vec("master_position_m");
  m.master_velocity_mps = r.vec("master_velocity_mps");
  // 72 bytes up to 1.3; a 1.4 peer adds W_in, a 1.6 one may add the flags after it: each optional field
  // follows the one before, so the length says which are there.
  if (r.remaining() > 0) m.energy_in_j = r.energy("energy_in_j");
  if (r.remaining() > 0) {
    const std::uint8_t flags = r.u8();
    if (!(flags & kDemandFlags)) r.fail(ProtocolError::kTrailingBytes, "demand flags");
    if (flags & ~(kDemandFlags | kDemandEngaged)) r.fail(ProtocolError::kInvalidEnum, "demand flags");
    m.engaged = (flags & kDemandEngaged) != 0;
  }
  return m;
}

EnvFeedback read_env_feedback(PayloadReader& r) {
  EnvFeedback m;
  m.env_force_n = r.vec("env_force_n");
  m.slave_position_m = r.vec("slave_position_m");
  m.slave_velocity_mps = r.vec("slave_velocity_mps");
  const std::uint8_t flags = r.u8();
  if (flags & ~0x7Fu) r.fail(ProtocolError::kInvalidEnum, "feedback flags");
  if ((flags & 8u) && !(flags & 1u)) r.fail(ProtocolError::kInvalidEnum, "contact detail without contact");
  m.in_contact = (flags & 1u) != 0;
  m.demand_zeroed = (flags & 2u) != 0;
  m.model_fault = (flags & 4u) != 0;
  m.depth_m = r.quantity("depth_m");
  if (m.depth_m < 0) r.fail(ProtocolError::kValueOutOfRange, "depth_m");
  m.slave_tick = r.u64();
  m.echo_sequence = r.u32();
  m.echo_timestamp_ns = r.u64();
  // The optional groups, each announced by its flag bit (a sender of an older minor never sets it).
  if (flags & 8u) {
    m.contact_obstacle = r.u16();
    if (m.contact_obstacle == kNoObstacle) r.fail(ProtocolError::kValueOutOfRange, "contact_obstacle");
    m.contact_point_m = r.vec("contact_point_m");
  }
  if (flags & 16u) {
    m.energy_in_j = r.energy("energy_in_j");
    m.energy_out_j = r.energy("energy_out_j");
  }
  if (flags & 32u) {
    m.demand_wait_ns = r.u32();
    if (m.demand_wait_ns == kNoDemandWait) r.fail(ProtocolError::kValueOutOfRange, "demand_wait_ns");
  }
  if (flags & 64u) {
    m.passivity_ticks = r.u32();
    if (m.passivity_ticks == 0 || m.passivity_ticks > m.slave_tick)
      r.fail(ProtocolError::kValueOutOfRange, "passivity_ticks");
  }
  return m;
}

HeldSample read_held_sample(PayloadReader& r) {
  HeldSample h;
  h.value = r.vec("held value");
  const std::uint8_t flags = r.u8();
  if (flags & ~0x1Fu) r.fail(ProtocolError::kInvalidEnum, "held flags");
  if ((flags & kHeldEngaged) && !(flags & kHeldEngagementKnown)) r.fail(ProtocolError::kInvalidEnum, "held flags");
  h.in_contact = (flags & kHeldContact) != 0;
  h.demand_zeroed = (flags & kHeldZeroed) != 0;
  h.model_fault = (flags & kHeldFault) != 0;
  if (flags & kHeldEngagementKnown) h.engaged = (flags & kHeldEngaged) != 0;
  h.depth_m = r.quantity("held depth_m");
  if (h.depth_m < 0) r.fail(ProtocolError::kValueOutOfRange, "held depth_m");
  h.contact_obstacle = r.u16();
  if (h.contact_obstacle != kNoObstacle && !h.in_contact)
    r.fail(ProtocolError::kInvalidEnum, "held contact obstacle without contact");
  h.contact_point_m = r.vec("held contact_point_m");
  return h;
}

KeepAlive read_keep_alive(PayloadReader& r) {
  KeepAlive m;
  m.position_m = r.vec("position_m");
  m.velocity_mps = r.vec("velocity_mps");
  m.energy_in_j = r.energy("energy_in_j");
  m.energy_out_j = r.energy("energy_out_j");
  m.slave_tick = r.u64();
  m.echo_sequence = r.u32();
  m.echo_timestamp_ns = r.u64();
  m.held_ticks = r.u32();
  m.passivity_ticks = r.u32();
  if (m.passivity_ticks > m.slave_tick) r.fail(ProtocolError::kValueOutOfRange, "passivity_ticks");
  if (r.remaining() > 0) m.sample = read_held_sample(r);  // 1.8: 92 bytes before, 151 since
  return m;
}

Message read_message(MessageType type, PayloadReader& r) {
  switch (type) {
    case MessageType::kHello:
      return read_hello(r);
    case MessageType::kWelcome:
      return read_welcome(r);
    case MessageType::kReject:
      return read_reject(r);
    case MessageType::kForceDemand:
      return read_force_demand(r);
    case MessageType::kEnvFeedback:
      return read_env_feedback(r);
    case MessageType::kHeartbeat:
      return Heartbeat{};
    case MessageType::kBye:
      return Bye{r.text("reason", kMaxReasonBytes)};
    case MessageType::kKeepAlive:
      return read_keep_alive(r);
  }
  return Heartbeat{};
}

bool is_known(std::uint8_t type) {
  return type >= static_cast<std::uint8_t>(MessageType::kHello) &&
         type <= static_cast<std::uint8_t>(MessageType::kKeepAlive);
}

}  // namespace

MessageType type_of(const Message& m) noexcept {
  return static_cast<MessageType>(m.index() + 1);  // the variant's order is the type numbering
}

std::size_t encode(const Message& message, const FrameMeta& meta, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kHeaderSize) return 0;
  WireWriter w(out.subspan(kHeaderSize, std::min(out.size() - kHeaderSize, kMaxPayload)));
  PayloadWriter pw{w, meta.peer_minor};
  std::visit(pw, message);
  if (!w.ok() || !pw.texts_fit) return 0;
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(type_of(message));
  h.flags = meta.flags;
  h.sequence = meta.sequence;
  h.timestamp_ns = meta.timestamp_ns;
  h.payload_length = static_cast<std::uint32_t>(w.size());
  return seal_frame(h, out);
}

std::vector<std::uint8_t> encode(const Message& message, const FrameMeta& meta) {
  std::vector<std::uint8_t> out(kMaxFrameSize);
  out.resize(encode(message, meta, std::span<std::uint8_t>(out)));
  return out;
}

DecodeResult decode(const FrameHeader& header, std::span<const std::uint8_t> payload) {
  DecodeResult result;
  if (header.flags & ~kFlagMayIgnore) {
    result.error = ProtocolError::kReservedFlags;
    result.detail = "flags 0x" + std::string(1, "0123456789ABCDEF"[header.flags >> 4]) +
                    std::string(1, "0123456789ABCDEF"[header.flags & 15]);
    return result;
  }
  if (!is_known(header.type)) {
    if (header.flags & kFlagMayIgnore) {
      result.ignored = true;
    } else {
      result.error = ProtocolError::kUnknownMessageType;
      result.detail = "type " + std::to_string(header.type);
    }
    return result;
  }
  PayloadReader r(payload);
  result.message = read_message(static_cast<MessageType>(header.type), r);
  result.error = r.finish(result.detail);
  return result;
}

}  // namespace forcelink::protocol
