#include "protocol/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sample_messages.hpp"

namespace forcelink::protocol {
namespace {

// Decodes a single whole frame.
DecodeResult decode_frame(const std::vector<std::uint8_t>& frame, FrameHeader* header_out = nullptr) {
  FrameDecoder d;
  EXPECT_EQ(d.feed(frame), frame.size());
  EXPECT_EQ(d.status(), FrameDecoder::Status::kFrameReady) << describe(d.error());
  if (header_out) *header_out = d.header();
  return decode(d.header(), d.payload());
}

TEST(Codec, EveryMessageTypeRoundTripsFieldByField) {
  for (const Message& m : testing::every_message_type()) {
    FrameHeader h;
    const DecodeResult r = decode_frame(encode(m, {77, 555, 0}), &h);
    ASSERT_TRUE(r.ok()) << "type " << int(type_of(m)) << ": " << describe(r.error) << " " << r.detail;
    EXPECT_EQ(r.message, m) << "type " << int(type_of(m));
    EXPECT_EQ(h.sequence, 77u);
    EXPECT_EQ(h.timestamp_ns, 555u);
    EXPECT_EQ(h.type, static_cast<std::uint8_t>(type_of(m)));
    EXPECT_EQ(h.version, (ProtocolVersion{kVersionMajor, kVersionMinor}));
  }
}

TEST(Codec, ForceDemandHasTheDocumentedByteLayout) {
  // docs/PROTOCOL.md: header 28 bytes + 10 little-endian doubles = 108 bytes; F_s.x starts at byte 28, the
  // energy (since 1.4) at 100; to a 1.3 peer the first 9 only.
  const auto frame = encode(ForceDemand{{1.0, 0, 0}, {}, {}, 2.0}, {0x01020304u, 0, 0});
  ASSERT_EQ(frame.size(), 28u + 80u);
  EXPECT_EQ(frame[28 + 72 + 7], 0x40);  // 2.0 is 0x4000000000000000
  EXPECT_EQ(encode(ForceDemand{{1.0, 0, 0}, {}, {}, 2.0}, {0x01020304u, 0, 0, 3}).size(), 28u + 72u);
  EXPECT_EQ(frame[0], 'F');
  EXPECT_EQ(frame[3], 'K');
  EXPECT_EQ(frame[6], 4);     // type ForceDemand
  EXPECT_EQ(frame[8], 0x04);  // sequence, least significant byte first
  EXPECT_EQ(frame[11], 0x01);
  EXPECT_EQ(frame[20], 80);  // payload length
  // 1.0 as IEEE-754 binary64 is 0x3FF0000000000000: little-endian, the last byte is 0x3F.
  EXPECT_EQ(frame[28 + 7], 0x3F);
  EXPECT_EQ(frame[28 + 6], 0xF0);
}

TEST(Codec, EnvFeedbackHasTheDocumentedSize) {
  EXPECT_EQ(encode(EnvFeedback{}, {}).size(), 28u + 72u + 1u + 8u + 8u + 4u + 8u + 16u);  // 1.4: energies
  EXPECT_EQ(encode(EnvFeedback{}, {0, 0, 0, 3}).size(), 28u + 72u + 1u + 8u + 8u + 4u + 8u);
}

TEST(Codec, RefusesToEncodeAnOverlongName) {
  Hello h;
  h.client_name.assign(kMaxNameBytes + 1, 'x');
  EXPECT_TRUE(encode(h, {}).empty());
}

TEST(Codec, RefusesToEncodeIntoATooSmallBuffer) {
  std::vector<std::uint8_t> small(40);
  EXPECT_EQ(encode(ForceDemand{}, {}, small), 0u);
}

}  // namespace
}  // namespace forcelink::protocol
