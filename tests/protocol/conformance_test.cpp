// docs/PROTOCOL.md's examples byte by byte: frames written out by hand from the byte tables (worked out
// independently of protocol/, with the CRC-32C of the spec), decoded and re-encoded. The codec's own
// round-trip tests cannot catch a codec and a spec that disagree; these can.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "protocol/codec.hpp"

namespace forcelink::protocol {
namespace {

std::vector<std::uint8_t> hex(const std::string& h) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
  return out;
}

struct Decoded {
  FrameHeader header;
  DecodeResult result;
};

Decoded decode_vector(const std::vector<std::uint8_t>& bytes) {
  FrameDecoder d;
  EXPECT_EQ(d.feed(bytes), bytes.size());
  EXPECT_EQ(d.status(), FrameDecoder::Status::kFrameReady) << describe(d.error());
  return {d.header(), decode(d.header(), d.payload())};
}

void expect_reencodes(const Decoded& d, const std::vector<std::uint8_t>& bytes) {
  EXPECT_EQ(encode(d.result.message, {d.header.sequence, d.header.timestamp_ns, d.header.flags}), bytes);
}

std::vector<std::uint8_t> payload_of(const std::vector<std::uint8_t>& frame) {
  return {frame.begin() + kHeaderSize, frame.end()};
}

// Hello: controller, lockstep, 1000 Hz, name "m", proposing 1.1, in a 1.8 header; sequence 0, timestamp
// 1000 ns.
const std::string kHello =
    "464c4e4b"
    "0108"
    "01"
    "00"
    "00000000"
    "e803000000000000"
    "0f000000"
    "6fe11160"
    "01"
    "01"
    "01"
    "02"
    "0000000000408f40"
    "0100"
    "6d";
// ForceDemand F_s = (1.5, -2, 0.25), p_m = (0.01, 0, 0), v_m = (0, 0, -0.5), W_in = 0.75 J (since 1.4);
// sequence 1, timestamp 2000 ns.
const std::string kDemand =
    "464c4e4b"
    "0108"
    "04"
    "00"
    "01000000"
    "d007000000000000"
    "50000000"
    "ee263750"
    "000000000000f83f"
    "00000000000000c0"
    "000000000000d03f"
    "7b14ae47e17a843f"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "000000000000e0bf"
    "000000000000e83f";
// The same demand from a 1.6 master, engaged (the flags byte after W_in: bit 0, a flags byte; bit 1, engaged).
const std::string kDemandEngaged =
    "464c4e4b"
    "0108"
    "04"
    "00"
    "01000000"
    "d007000000000000"
    "51000000"
    "2c2c025c"
    "000000000000f83f"
    "00000000000000c0"
    "000000000000d03f"
    "7b14ae47e17a843f"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "000000000000e0bf"
    "000000000000e83f"
    "03";

// EnvFeedback F_e = (0.5, 0, 0), position (1, 2, -3) mm, at rest, in contact and zeroed, depth 4 mm,
// tick 42, echo sequence 1 and timestamp 2000 ns, W_in 0.125 J and W_out 0.0625 J (flag bit 4, since 1.4);
// its own sequence 7, timestamp 3000 ns.
const std::string kFeedback =
    "464c4e4b"
    "0108"
    "05"
    "00"
    "07000000"
    "b80b000000000000"
    "75000000"
    "88f5e319"
    "000000000000e03f"
    "0000000000000000"
    "0000000000000000"
    "fca9f1d24d62503f"
    "fca9f1d24d62603f"
    "fa7e6abc749368bf"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "13"
    "fca9f1d24d62703f"
    "2a00000000000000"
    "01000000"
    "d007000000000000"
    "000000000000c03f"
    "000000000000b03f";
// The same feedback from a real-time slave (flag bit 5, since 1.5): the demand it echoes waited 250 µs
// between its arrival and the tick that applied it.
const std::string kFeedbackWithWait =
    "464c4e4b"
    "0108"
    "05"
    "00"
    "07000000"
    "b80b000000000000"
    "79000000"
    "0afcb6da"
    "000000000000e03f"
    "0000000000000000"
    "0000000000000000"
    "fca9f1d24d62503f"
    "fca9f1d24d62603f"
    "fa7e6abc749368bf"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "33"
    "fca9f1d24d62703f"
    "2a00000000000000"
    "01000000"
    "d007000000000000"
    "000000000000c03f"
    "000000000000b03f"
    "90d00300";
// The same feedback with the contact detail (flag bit 3, since 1.3): obstacle 2 at (0.3, 0.04, 0.1) m.
const std::string kFeedbackWithContact =
    "464c4e4b"
    "0108"
    "05"
    "00"
    "07000000"
    "b80b000000000000"
    "8f000000"
    "8b155095"
    "000000000000e03f"
    "0000000000000000"
    "0000000000000000"
    "fca9f1d24d62503f"
    "fca9f1d24d62603f"
    "fa7e6abc749368bf"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "1b"
    "fca9f1d24d62703f"
    "2a00000000000000"
    "01000000"
    "d007000000000000"
    "0200"
    "333333333333d33f"
    "7b14ae47e17aa43f"
    "9a9999999999b93f"
    "000000000000c03f"
    "000000000000b03f";
// Reject 6 "server full".
const std::string kReject =
    "464c4e4b"
    "0108"
    "03"
    "00"
    "00000000"
    "0500000000000000"
    "0f000000"
    "d23b1531"
    "0600"
    "0b00"
    "7365727665722066756c6c";
// The demand and the feedback (without the energies) as a 1.3 peer sends them: a 1.4 peer reads both.
const std::string kDemand13 =
    "464c4e4b"
    "0103"
    "04"
    "00"
    "01000000"
    "d007000000000000"
    "48000000"
    "7c0ee7a2"
    "000000000000f83f"
    "00000000000000c0"
    "000000000000d03f"
    "7b14ae47e17a843f"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "000000000000e0bf";
// The feedback of a 1.3 slave to a 1.3 peer (no energies).
const std::string kFeedback13 =
    "464c4e4b"
    "0103"
    "05"
    "00"
    "07000000"
    "b80b000000000000"
    "65000000"
    "5a798d58"
    "000000000000e03f"
    "0000000000000000"
    "0000000000000000"
    "fca9f1d24d62503f"
    "fca9f1d24d62603f"
    "fa7e6abc749368bf"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "03"
    "fca9f1d24d62703f"
    "2a00000000000000"
    "01000000"
    "d007000000000000";
std::string strip(std::string s) {
  std::erase(s, ' ');
  return s;
}

// KeepAlive (since 1.7): position (0.1, 0, -0.002) m, velocity (0, 0.5, 0) m/s, W_in 1.25 J, W_out 0.5 J,
// slave tick 42, echo sequence 7, echo timestamp 123000 ns, held 30 ticks, the slave's TDPA damped 5 ticks;
// sequence 3, timestamp 5000 ns.
const std::string kKeepAlive =
    "464c4e4b"
    "0108"
    "08"
    "00"
    "03000000"
    "8813000000000000"
    "5c000000"
    "374fcfc1"
    "9a9999999999b93f0000000000000000fca9f1d24d6260bf"  // position
    "0000000000000000000000000000e03f0000000000000000"  // velocity
    "000000000000f43f"  // W_in
    "000000000000e03f"  // W_out
    "2a00000000000000"  // slave tick
    "07000000"  // echo sequence
    "78e0010000000000"  // echo timestamp
    "1e000000"  // held ticks
    "05000000";  // the slave's damped ticks

TEST(Conformance, AKeepAliveAsTheSpecWritesIt) {
  const auto bytes = hex(kKeepAlive);
  ASSERT_EQ(bytes.size(), 28u + 92u);
  const Decoded d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& k = std::get<KeepAlive>(d.result.message);
  EXPECT_EQ(k.position_m, (Vec3{0.1, 0, -0.002}));
  EXPECT_EQ(k.velocity_mps, (Vec3{0, 0.5, 0}));
  EXPECT_EQ(k.energy_in_j, 1.25);
  EXPECT_EQ(k.energy_out_j, 0.5);
  EXPECT_EQ(k.slave_tick, 42u);
  EXPECT_EQ(k.echo_sequence, 7u);
  EXPECT_EQ(k.echo_timestamp_ns, 123000u);
  EXPECT_EQ(k.held_ticks, 30u);
  EXPECT_EQ(k.passivity_ticks, 5u);
  expect_reencodes(d, bytes);
}

// The same keep-alive from a 1.8 slave, carrying the sample it holds (since 1.8, after the 1.7 fields): F_e
// (0.5, 0, -2) N, flags in contact (bit 0), depth 0.0625 m, obstacle 2 at (0.5, 0, -0.0625) m.
const std::string kKeepAliveWithSample =
    "464c4e4b"
    "0108"
    "08"
    "00"
    "03000000"
    "8813000000000000"
    "97000000"
    "0dede435"
    "9a9999999999b93f0000000000000000fca9f1d24d6260bf"  // position
    "0000000000000000000000000000e03f0000000000000000"  // velocity
    "000000000000f43f"  // W_in
    "000000000000e03f"  // W_out
    "2a00000000000000"  // slave tick
    "07000000"  // echo sequence
    "78e0010000000000"  // echo timestamp
    "1e000000"  // held ticks
    "05000000"  // the slave's damped ticks
    "000000000000e03f000000000000000000000000000000c0"  // held value F_e
    "01"  // held flags: in contact
    "000000000000b03f"  // held depth
    "0200"  // held contact obstacle
    "000000000000e03f0000000000000000000000000000b0bf";  // held contact point
// A 1.8 master's keep-alive: p_m, v_m and W_in as above, held 30 ticks, its held demand F_s (0.5, 0, -2) N,
// engaged (held flags bits 3 and 4), no obstacle (0xFFFF); sequence 4, timestamp 5000 ns.
const std::string kMasterKeepAliveWithSample =
    "464c4e4b"
    "0108"
    "08"
    "00"
    "04000000"
    "8813000000000000"
    "97000000"
    "b298cf69"
    "9a9999999999b93f0000000000000000fca9f1d24d6260bf"  // position
    "0000000000000000000000000000e03f0000000000000000"  // velocity
    "000000000000f43f"  // W_in
    "0000000000000000"  // W_out
    "0000000000000000"  // slave tick
    "00000000"  // echo sequence
    "0000000000000000"  // echo timestamp
    "1e000000"  // held ticks
    "00000000"  // damped ticks
    "000000000000e03f000000000000000000000000000000c0"  // held value F_s
    "18"  // held flags: engagement known, engaged
    "0000000000000000"  // held depth
    "ffff"  // no contact obstacle
    "000000000000000000000000000000000000000000000000";  // held contact point

TEST(Conformance, A18KeepAliveCarriesTheHeldSampleAsTheSpecWritesIt) {
  const auto bytes = hex(kKeepAliveWithSample);
  ASSERT_EQ(bytes.size(), 28u + 151u);
  const Decoded d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& k = std::get<KeepAlive>(d.result.message);
  EXPECT_EQ(k.held_ticks, 30u);
  ASSERT_TRUE(k.sample.has_value());
  EXPECT_EQ(k.sample->value, (Vec3{0.5, 0, -2}));
  EXPECT_TRUE(k.sample->in_contact);
  EXPECT_FALSE(k.sample->demand_zeroed);
  EXPECT_FALSE(k.sample->model_fault);
  EXPECT_FALSE(k.sample->engaged.has_value());
  EXPECT_EQ(k.sample->depth_m, 0.0625);
  EXPECT_EQ(k.sample->contact_obstacle, 2u);
  EXPECT_EQ(k.sample->contact_point_m, (Vec3{0.5, 0, -0.0625}));
  expect_reencodes(d, bytes);
  // A 1.7 peer gets the 1.7 keep-alive, byte for byte: its decoder would refuse the bytes after the 92.
  EXPECT_EQ(payload_of(encode(d.result.message, {3, 5000, 0, 7})), payload_of(hex(kKeepAlive)));

  const auto master_bytes = hex(kMasterKeepAliveWithSample);
  const Decoded m = decode_vector(master_bytes);
  ASSERT_TRUE(m.result.ok()) << m.result.detail;
  const auto& mk = std::get<KeepAlive>(m.result.message);
  ASSERT_TRUE(mk.sample.has_value());
  EXPECT_EQ(mk.sample->engaged, std::optional<bool>(true));
  EXPECT_FALSE(mk.sample->in_contact);
  EXPECT_EQ(mk.sample->contact_obstacle, kNoObstacle);
  expect_reencodes(m, master_bytes);
}

TEST(Conformance, A18KeepAlivesHeldSampleIsValidatedLikeTheMessagesItStandsFor) {
  const auto bytes = hex(kKeepAliveWithSample);
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kKeepAlive);
  const std::vector<std::uint8_t> good(bytes.begin() + kHeaderSize, bytes.end());
  constexpr std::size_t kFlags = 92 + 24, kDepth = kFlags + 1, kObstacle = kDepth + 8;
  auto with = [&](std::size_t at, std::uint8_t byte) {
    auto p = good;
    p[at] = byte;
    return decode(h, p).error;
  };
  EXPECT_EQ(with(kFlags, 0x21), ProtocolError::kInvalidEnum) << "a reserved held flag";
  EXPECT_EQ(with(kFlags, 0x11), ProtocolError::kInvalidEnum) << "engaged without engagement known";
  EXPECT_EQ(with(kFlags, 0x00), ProtocolError::kInvalidEnum) << "an obstacle without contact";
  EXPECT_EQ(with(kDepth + 7, 0xbf), ProtocolError::kValueOutOfRange) << "a negative depth";
  auto nan_depth = good;  // 0x7FF8… : a quiet NaN
  nan_depth[kObstacle - 2] = 0xf8;
  nan_depth[kObstacle - 1] = 0x7f;
  EXPECT_EQ(decode(h, nan_depth).error, ProtocolError::kNonFiniteValue) << "a NaN depth";
  EXPECT_EQ(with(92 + 7, 0x7f), ProtocolError::kValueOutOfRange) << "a held value beyond 10^6";
  std::span<const std::uint8_t> short_by_one(good.data(), good.size() - 1);
  EXPECT_EQ(decode(h, short_by_one).error, ProtocolError::kTruncatedPayload);
}

TEST(Conformance, AKeepAliveWithANegativeEnergyOrAByteShortIsRefused) {
  KeepAlive k;
  k.energy_out_j = -1;
  const auto bad = encode(k);
  FrameDecoder dec;
  dec.feed(bad);
  EXPECT_EQ(decode(dec.header(), dec.payload()).error, ProtocolError::kValueOutOfRange);
  auto bytes = hex(kKeepAlive);
  FrameHeader h;
  h.type = 8;
  h.payload_length = 91;
  std::span<const std::uint8_t> payload(bytes.data() + 28, 91);
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kTruncatedPayload);
}

TEST(Conformance, HelloAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kHello));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& h = std::get<Hello>(d.result.message);
  EXPECT_EQ(h.version, (ProtocolVersion{1, 1}));  // a 1.1 client's proposal, in a 1.8 header
  EXPECT_EQ(h.role, Role::kController);
  EXPECT_EQ(h.mode, Mode::kLockstep);
  EXPECT_EQ(h.requested_rate_hz, 1000.0);
  EXPECT_EQ(h.client_name, "m");
  EXPECT_EQ(d.header.timestamp_ns, 1000u);
  expect_reencodes(d, bytes);
}

TEST(Conformance, ForceDemandAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kDemand));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<ForceDemand>(d.result.message);
  EXPECT_EQ(m.force_n, (Vec3{1.5, -2.0, 0.25}));
  EXPECT_EQ(m.master_position_m, (Vec3{0.01, 0, 0}));
  EXPECT_EQ(m.master_velocity_mps, (Vec3{0, 0, -0.5}));
  EXPECT_EQ(m.energy_in_j, 0.75);
  EXPECT_EQ(d.header.sequence, 1u);
  expect_reencodes(d, bytes);
}

TEST(Conformance, AnEngagedDemandAsTheSpecWritesItAndA15PeerGetsTheDemandWithoutTheFlag) {
  const auto bytes = hex(strip(kDemandEngaged));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<ForceDemand>(d.result.message);
  EXPECT_EQ(m.engaged, std::optional<bool>(true));
  EXPECT_EQ(m.energy_in_j, 0.75);
  expect_reencodes(d, bytes);
  // A 1.5 slave's strict decoder refuses trailing bytes: it gets the 1.5 demand, byte for byte.
  EXPECT_EQ(encode(m, {d.header.sequence, d.header.timestamp_ns, d.header.flags, 5}), hex(strip(kDemand)));
  // And the 1.5 demand (no flags byte) reads as "not said", which leaves the slave to the old rule.
  EXPECT_EQ(std::get<ForceDemand>(decode_vector(hex(strip(kDemand))).result.message).engaged, std::nullopt);
}

TEST(Conformance, ADemandFlagsByteWithAReservedBitIsRefused) {
  auto bytes = hex(strip(kDemandEngaged));
  ForceDemand m = std::get<ForceDemand>(decode_vector(bytes).result.message);
  bytes = encode(m, {1, 2000, 0});
  bytes.back() = 0x05;  // bit 0, a flags byte; bit 2: reserved
  // The CRC covers the payload: seal the frame again so that only the flags byte is wrong.
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kForceDemand);
  h.sequence = 1;
  h.timestamp_ns = 2000;
  h.payload_length = static_cast<std::uint32_t>(bytes.size() - kHeaderSize);
  seal_frame(h, bytes);
  const auto d = decode_vector(bytes);
  EXPECT_EQ(d.result.error, ProtocolError::kInvalidEnum) << d.result.detail;
  EXPECT_NE(d.result.detail.find("demand flags"), std::string::npos) << d.result.detail;
}


TEST(Conformance, A13PeersFramesAreReadAndA13PeerGetsTheirLayoutByteForByte) {
  // Read: the 1.3 demand has no energy (W_in 0), the 1.3 feedback no flag bit 4.
  const auto demand = decode_vector(hex(strip(kDemand13)));
  ASSERT_TRUE(demand.result.ok()) << demand.result.detail;
  EXPECT_EQ(std::get<ForceDemand>(demand.result.message).energy_in_j, 0.0);
  const auto feedback = decode_vector(hex(strip(kFeedback13)));
  ASSERT_TRUE(feedback.result.ok()) << feedback.result.detail;
  EXPECT_EQ(std::get<EnvFeedback>(feedback.result.message).energy_out_j, 0.0);
  // Written for a 1.3 peer, the 1.4 examples lose exactly their energies: the 1.3 payloads, byte for byte
  // (the header's minor stays the sender's own, 4: informational, docs/PROTOCOL.md).
  const auto d = decode_vector(hex(strip(kDemand)));
  EXPECT_EQ(payload_of(encode(d.result.message, {1, 2000, 0, 3})), payload_of(hex(strip(kDemand13))));
  const auto f = decode_vector(hex(strip(kFeedback)));
  EXPECT_EQ(payload_of(encode(f.result.message, {7, 3000, 0, 3})), payload_of(hex(strip(kFeedback13))));
}

TEST(Conformance, EnvFeedbackAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kFeedback));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<EnvFeedback>(d.result.message);
  EXPECT_EQ(m.env_force_n, (Vec3{0.5, 0, 0}));
  EXPECT_EQ(m.slave_position_m, (Vec3{0.001, 0.002, -0.003}));
  EXPECT_TRUE(m.in_contact);
  EXPECT_TRUE(m.demand_zeroed);
  EXPECT_EQ(m.depth_m, 0.004);
  EXPECT_EQ(m.slave_tick, 42u);
  EXPECT_EQ(m.echo_sequence, 1u);
  EXPECT_EQ(m.echo_timestamp_ns, 2000u);
  EXPECT_EQ(m.energy_in_j, 0.125);
  EXPECT_EQ(m.energy_out_j, 0.0625);
  expect_reencodes(d, bytes);
}

TEST(Conformance, EnvFeedbackWithTheDemandsWaitAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kFeedbackWithWait));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<EnvFeedback>(d.result.message);
  EXPECT_EQ(m.demand_wait_ns, 250'000u);
  EXPECT_EQ(m.energy_out_j, 0.0625);
  expect_reencodes(d, bytes);
  // A 1.4 peer gets the 1.4 feedback, byte for byte: its strict decoder would refuse bit 5.
  EXPECT_EQ(payload_of(encode(d.result.message, {7, 3000, 0, 4})), payload_of(hex(strip(kFeedback))));
  // Without a wait to say (a tick that applied no new demand) the bit is clear, for a 1.5 peer too.
  EnvFeedback none = m;
  none.demand_wait_ns = kNoDemandWait;
  EXPECT_EQ(encode(none, {7, 3000, 0}), hex(strip(kFeedback)));
  // The absent value cannot be sent as a value.
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kEnvFeedback);
  std::vector<std::uint8_t> payload(bytes.begin() + kHeaderSize, bytes.end());
  std::fill(payload.end() - 4, payload.end(), 0xff);
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kValueOutOfRange);
  payload.resize(payload.size() - 2);
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kTruncatedPayload);
}

// The same feedback from a 1.7 slave whose passivity controller has damped F_s on 17 ticks (flag bit 6).
const std::string kFeedbackDamped =
    "464c4e4b"
    "0108"
    "05"
    "00"
    "07000000"
    "b80b000000000000"
    "7d000000"
    "fa255986"
    "000000000000e03f"
    "0000000000000000"
    "0000000000000000"
    "fca9f1d24d62503f"
    "fca9f1d24d62603f"
    "fa7e6abc749368bf"
    "0000000000000000"
    "0000000000000000"
    "0000000000000000"
    "73"
    "fca9f1d24d62703f"
    "2a00000000000000"
    "01000000"
    "d007000000000000"
    "000000000000c03f"
    "000000000000b03f"
    "90d00300"
    "11000000";

TEST(Conformance, EnvFeedbackWithTheSlavesTdpaCountAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kFeedbackDamped));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<EnvFeedback>(d.result.message);
  EXPECT_EQ(m.passivity_ticks, 17u);
  EXPECT_EQ(m.demand_wait_ns, 250'000u);
  expect_reencodes(d, bytes);
  // A 1.6 peer gets the 1.6 feedback, byte for byte: its strict decoder would refuse bit 6.
  EXPECT_EQ(payload_of(encode(d.result.message, {7, 3000, 0, 6})), payload_of(hex(strip(kFeedbackWithWait))));
  // None damped: the bit is clear, for a 1.7 peer too.
  EnvFeedback none = m;
  none.passivity_ticks = 0;
  EXPECT_EQ(encode(none, {7, 3000, 0}), hex(strip(kFeedbackWithWait)));
  // A count of more ticks than the slave has taken, or an announced zero, is no count.
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kEnvFeedback);
  std::vector<std::uint8_t> payload(bytes.begin() + kHeaderSize, bytes.end());
  payload[payload.size() - 4] = 43;  // slave tick 42
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kValueOutOfRange);
  payload[payload.size() - 4] = 0;
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kValueOutOfRange);
}

TEST(Conformance, EnvFeedbackWithTheContactDetailAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kFeedbackWithContact));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<EnvFeedback>(d.result.message);
  EXPECT_TRUE(m.in_contact);
  EXPECT_EQ(m.contact_obstacle, 2);
  EXPECT_EQ(m.contact_point_m, (Vec3{0.3, 0.04, 0.1}));
  expect_reencodes(d, bytes);
  // To a 1.2 peer the same feedback goes without the detail and the energies: exactly the 1.2 payload,
  // which its strict decoder reads (a reserved flag bit or a trailing byte would make it close).
  EXPECT_EQ(
      payload_of(encode(d.result.message, {d.header.sequence, d.header.timestamp_ns, d.header.flags, 2})),
      payload_of(hex(strip(kFeedback13))));
}

TEST(Conformance, AContactDetailWithoutContactOrWithoutItsBytesIsRefused) {
  auto bytes = hex(strip(kFeedbackWithContact));
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kEnvFeedback);
  std::vector<std::uint8_t> payload(bytes.begin() + kHeaderSize, bytes.end());
  payload[72] = 0x0a;  // the detail's bit without the contact's
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kInvalidEnum);
  payload[72] = 0x0b;
  payload.resize(payload.size() - 26);  // the bit, not the bytes
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kTruncatedPayload);
  payload.resize(payload.size() + 26, 0);
  payload[101] = payload[102] = 0xff;  // obstacle 0xFFFF: "none" cannot be a detail
  EXPECT_EQ(decode(h, payload).error, ProtocolError::kValueOutOfRange);
}

TEST(Conformance, RejectServerFullAsTheSpecWritesIt) {
  const auto bytes = hex(strip(kReject));
  const auto d = decode_vector(bytes);
  ASSERT_TRUE(d.result.ok()) << d.result.detail;
  const auto& m = std::get<Reject>(d.result.message);
  EXPECT_EQ(m.code, RejectCode::kServerFull);
  EXPECT_EQ(m.reason, "server full");
  expect_reencodes(d, bytes);
}

TEST(Conformance, AReservedHeaderFlagIsRefused) {
  // A Heartbeat with flag bit 7 set; the CRC is right, so only the flag is wrong.
  const auto d = decode_vector(hex("464c4e4b01010680030000000900000000000000000000009583cd40"));
  EXPECT_EQ(d.result.error, ProtocolError::kReservedFlags);
}

}  // namespace
}  // namespace forcelink::protocol
