#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "protocol/codec.hpp"
#include "protocol/crc32c.hpp"
#include "protocol/wire_io.hpp"
#include "sample_messages.hpp"

namespace forcelink::protocol {
namespace {

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::vector<Message> messages;
};

Stream recorded_stream() {
  Stream s;
  std::uint32_t seq = 0;
  for (int round = 0; round < 3; ++round)
    for (const Message& m : testing::every_message_type()) {
      const auto f = encode(m, {seq++, 1000u * seq, 0});
      s.bytes.insert(s.bytes.end(), f.begin(), f.end());
      s.messages.push_back(m);
    }
  return s;
}

// Feeds `bytes` in chunks of `chunk` and returns every decoded message.
std::vector<Message> decode_all(const std::vector<std::uint8_t>& bytes, std::size_t chunk, FrameDecoder& d) {
  std::vector<Message> out;
  std::span<const std::uint8_t> in(bytes);
  while (!in.empty() && d.status() != FrameDecoder::Status::kError) {
    in = in.subspan(d.feed(in.first(std::min(chunk, in.size()))));
    if (d.status() == FrameDecoder::Status::kFrameReady) {
      const DecodeResult r = decode(d.header(), d.payload());
      EXPECT_TRUE(r.ok()) << describe(r.error) << " " << r.detail;
      out.push_back(r.message);
      d.next();
    }
  }
  return out;
}

TEST(FrameDecoder, YieldsTheSameMessagesForEveryChunking) {
  const Stream s = recorded_stream();
  for (std::size_t chunk :
       {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}, std::size_t{27}, std::size_t{28},
        std::size_t{29}, std::size_t{100}, std::size_t{4096}, s.bytes.size()}) {
    FrameDecoder d;
    EXPECT_EQ(decode_all(s.bytes, chunk, d), s.messages) << "chunk size " << chunk;
    EXPECT_EQ(d.status(), FrameDecoder::Status::kNeedMore);
  }
}

TEST(FrameDecoder, YieldsTheSameMessagesForRandomChunkings) {
  const Stream s = recorded_stream();
  std::uint32_t state = 12345;  // a fixed LCG seed, so a failure reproduces
  for (int trial = 0; trial < 50; ++trial) {
    FrameDecoder d;
    std::vector<Message> got;
    std::span<const std::uint8_t> in(s.bytes);
    while (!in.empty()) {
      state = state * 1664525u + 1013904223u;
      const std::size_t n = std::min<std::size_t>(1 + (state >> 24) % 90, in.size());
      in = in.subspan(d.feed(in.first(n)));
      if (d.status() == FrameDecoder::Status::kFrameReady) {
        got.push_back(decode(d.header(), d.payload()).message);
        d.next();
      }
    }
    ASSERT_EQ(got, s.messages) << "trial " << trial << " (LCG seed 12345)";
  }
}

// Helpers that build malformed frames.
std::vector<std::uint8_t> frame_of(const Message& m) {
  return encode(m, {1, 2, 0});
}

void reseal(std::vector<std::uint8_t>& frame) {
  FrameHeader h;
  WireReader r(std::span<const std::uint8_t>(frame).first(kHeaderSize));
  for (int i = 0; i < 4; ++i) r.u8();
  h.version.major = r.u8();
  h.version.minor = r.u8();
  h.type = r.u8();
  h.flags = r.u8();
  h.sequence = r.u32();
  h.timestamp_ns = r.u64();
  h.payload_length = static_cast<std::uint32_t>(frame.size() - kHeaderSize);
  seal_frame(h, frame);
}

ProtocolError frame_error(const std::vector<std::uint8_t>& bytes) {
  FrameDecoder d;
  d.feed(bytes);
  return d.error();
}

DecodeResult decode_one(const std::vector<std::uint8_t>& frame) {
  FrameDecoder d;
  d.feed(frame);
  EXPECT_EQ(d.status(), FrameDecoder::Status::kFrameReady) << describe(d.error());
  return decode(d.header(), d.payload());
}

TEST(FrameDecoder, RefusesBadMagicAtTheFirstWrongByte) {
  FrameDecoder d;
  const std::uint8_t g = 'G';
  EXPECT_EQ(d.feed(std::span<const std::uint8_t>(&g, 1)), 1u);
  EXPECT_EQ(d.error(), ProtocolError::kBadMagic);
}

TEST(FrameDecoder, RefusesAnotherMajorVersionAndReportsIt) {
  auto f = frame_of(Hello{});
  f[4] = 2;
  f[5] = 7;
  FrameDecoder d;
  d.feed(f);
  EXPECT_EQ(d.error(), ProtocolError::kIncompatibleMajor);
  EXPECT_EQ(d.header().version, (ProtocolVersion{2, 7}));
}

TEST(FrameDecoder, AcceptsANewerMinorVersion) {
  auto f = frame_of(Heartbeat{});
  f[5] = 9;
  reseal(f);
  EXPECT_EQ(frame_error(f), ProtocolError::kNone);
}

TEST(FrameDecoder, RefusesBadCrc) {
  auto f = frame_of(ForceDemand{});
  f[40] ^= 0x10;
  EXPECT_EQ(frame_error(f), ProtocolError::kBadCrc);
}

TEST(FrameDecoder, RefusesOversizeLengthFromTheHeaderAlone) {
  auto f = frame_of(Heartbeat{});
  const std::uint32_t huge = 0xFFFFFFF0u;
  for (int i = 0; i < 4; ++i) f[20 + i] = static_cast<std::uint8_t>(huge >> (8 * i));
  FrameDecoder d;
  EXPECT_EQ(d.feed(std::span<const std::uint8_t>(f).first(kHeaderSize)), kHeaderSize);
  EXPECT_EQ(d.error(), ProtocolError::kPayloadTooLarge);
}

TEST(FrameDecoder, WaitsForATruncatedFrame) {
  const auto f = frame_of(ForceDemand{});
  FrameDecoder d;
  d.feed(std::span<const std::uint8_t>(f).first(f.size() - 1));
  EXPECT_EQ(d.status(), FrameDecoder::Status::kNeedMore);
}

TEST(FrameDecoder, StaysInErrorAfterAnError) {
  auto f = frame_of(ForceDemand{});
  f[0] = 'X';
  FrameDecoder d;
  d.feed(f);
  d.next();
  const auto good = frame_of(Heartbeat{});
  EXPECT_EQ(d.feed(good), 0u);
  EXPECT_EQ(d.error(), ProtocolError::kBadMagic);
}

TEST(Decode, RefusesATruncatedPayload) {
  auto f = frame_of(ForceDemand{});
  f.resize(f.size() - 4);  // half the 1.4 energy (without all of it, it is a 1.3 demand)
  reseal(f);
  EXPECT_EQ(decode_one(f).error, ProtocolError::kTruncatedPayload);
}

TEST(Decode, TakesA13DemandWithoutItsEnergyAndRefusesANegativeEnergy) {
  const auto old = encode(ForceDemand{{1, 0, 0}, {}, {}, 5.0}, {1, 2, 0, 3});  // a 1.3 peer's layout
  const auto d = decode_one(old);
  ASSERT_EQ(d.error, ProtocolError::kNone);
  EXPECT_EQ(std::get<ForceDemand>(d.message).energy_in_j, 0.0);
  EXPECT_EQ(decode_one(frame_of(ForceDemand{{}, {}, {}, -1e-3})).error, ProtocolError::kValueOutOfRange);
  EnvFeedback fb;
  fb.energy_out_j = -1.0;
  const auto bad = decode_one(frame_of(fb));
  EXPECT_EQ(bad.error, ProtocolError::kValueOutOfRange);
  EXPECT_NE(bad.detail.find("energy_out_j"), std::string::npos) << bad.detail;
}

TEST(Decode, RefusesAnOverlongPayload) {
  auto f = frame_of(ForceDemand{});
  f.push_back(0);
  reseal(f);
  EXPECT_EQ(decode_one(f).error, ProtocolError::kTrailingBytes);
}

TEST(Decode, RefusesNonFiniteForces) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const DecodeResult r = decode_one(frame_of(ForceDemand{{0, bad, 0}, {}, {}}));
    EXPECT_EQ(r.error, ProtocolError::kNonFiniteValue) << bad;
    EXPECT_NE(r.detail.find("force_n"), std::string::npos) << r.detail;
  }
}

TEST(Decode, RefusesHugeForces) {
  EXPECT_EQ(decode_one(frame_of(ForceDemand{{0, 0, 1e7}, {}, {}})).error, ProtocolError::kValueOutOfRange);
}

TEST(Decode, RefusesAnUnknownRole) {
  auto f = frame_of(Hello{});
  f[kHeaderSize + 2] = 9;  // role byte
  reseal(f);
  const DecodeResult r = decode_one(f);
  EXPECT_EQ(r.error, ProtocolError::kInvalidEnum);
  EXPECT_NE(r.detail.find("role"), std::string::npos);
}

TEST(Decode, RefusesAnUnknownTypeWithoutTheMayIgnoreFlag) {
  auto f = frame_of(Heartbeat{});
  f[6] = 200;
  reseal(f);
  EXPECT_EQ(decode_one(f).error, ProtocolError::kUnknownMessageType);
}

TEST(Decode, SkipsAnUnknownTypeWithTheMayIgnoreFlag) {
  auto f = frame_of(Heartbeat{});
  f[6] = 200;
  f[7] = kFlagMayIgnore;
  reseal(f);
  const DecodeResult r = decode_one(f);
  EXPECT_EQ(r.error, ProtocolError::kNone);
  EXPECT_TRUE(r.ignored);
}

TEST(Decode, RefusesAnOverlongString) {
  // Hand-build a Bye whose reason is one byte over the maximum.
  std::vector<std::uint8_t> f(kHeaderSize + 2 + kMaxReasonBytes + 1, 'a');
  f[kHeaderSize] = static_cast<std::uint8_t>((kMaxReasonBytes + 1) & 0xFF);
  f[kHeaderSize + 1] = static_cast<std::uint8_t>((kMaxReasonBytes + 1) >> 8);
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(MessageType::kBye);
  h.payload_length = static_cast<std::uint32_t>(f.size() - kHeaderSize);
  seal_frame(h, f);
  EXPECT_EQ(decode_one(f).error, ProtocolError::kStringTooLong);
}

TEST(Decode, ErrorsHaveDistinctDescriptions) {
  std::set<std::string_view> seen;
  for (int e = 0; e <= static_cast<int>(ProtocolError::kStringTooLong); ++e)
    EXPECT_TRUE(seen.insert(describe(static_cast<ProtocolError>(e))).second) << e;
}

}  // namespace
}  // namespace forcelink::protocol
